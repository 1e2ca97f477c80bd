"""The assist step in compiled code. The scripted human
(teleop_gym/operators/human_kernel.py) against the Python human it replaced
(tests/human_reference.py): bit for bit, step by step, in episodes of the ids that use
it, through every preset, goals with signal and release, changes of intent, lapses,
fatigue and a late view over a channel; the role's arithmetic against numpy's."""

from __future__ import annotations

import copy

import gymnasium as gym
import numba
import numpy as np
import pytest
from human_reference import ReferenceHuman

import teleop_gym  # noqa: F401
from teleop_gym.core.jit import kernel
from teleop_gym.core.rng import POINTERS, generator_from, generator_pointers
from teleop_gym.operators.base import Operator
from teleop_gym.operators.human import HumanOperator

pytestmark = pytest.mark.kernels  # the README's second pass runs the kernel as Python
COMPILED = not numba.config.DISABLE_JIT
STEPS = 1200 if COMPILED else 100  # as Python the ticks are slow: a shorter run


class Twin(Operator):
    """The compiled human acting, the reference fed the same views from a copy of the
    same generator; every hand vector and the intent compared as they are made."""

    def __init__(self, human: HumanOperator):
        self.inner = human
        self.reference = ReferenceHuman(human.preset, **human.options)
        self.steps = 0

    def reset(self, rng, task) -> None:
        twin = copy.deepcopy(rng)  # the same state, drawn apart
        self.inner.reset(rng, task)
        self.reference.reset(twin, task)

    def hand_vector(self, view):
        vector = self.inner.hand_vector(view)
        expected = self.reference.hand_vector(view)
        assert vector.tobytes() == expected.tobytes(), (view.t, vector, expected)
        human, reference = self.inner, self.reference
        for name in ("direction", "pace", "phase", "goal", "goal_phase", "station", "released"):
            assert getattr(human, name) == getattr(reference, name), (name, view.t)
        assert human.pause_until == reference.pause_until
        assert human.events == reference.events
        assert human.rng.bit_generator.state == reference.rng.bit_generator.state
        self.steps += 1
        return vector


def _twinned(env) -> list[Twin]:
    twins = {name: Twin(human) for name, human in env.humans.items()}
    env.humans.update(twins)
    if not twins:  # one human for every episode
        env.sim.operator = Twin(env.sim.operator)
        twins = {"": env.sim.operator}
    return list(twins.values())


CASES = [
    ("TeleopGym/AssistedIntent-v1", {}),  # the presets, drawn per episode
    ("TeleopGym/AssistedIntent-v1", {"human_presets": ["tremor", "distracted"]}),
    (
        "TeleopGym/AssistedIntent-v1",
        {"operator": {"human": {"change_rate": 0.8, "lapse_rate": 0.5, "fatigue_time": 3.0}}},
    ),
    ("TeleopGym/AssistedGoal-v1", {}),  # goals, signal and release, changes of mind
    ("TeleopGym/AssistedGoal-v1", {"controller": "spsd", "operator": {"human": {"delay": 0.0}}}),
    ("TeleopGym/AssistedIntentDelay-v0", {}),  # the slave seen late over the channel
    (  # the population's behaviours: reversals to a station, late and pulsed signals, fights
        "TeleopGym/AssistedGoal-v1",
        {
            "human_presets": ["novice"],
            "operator": {
                "human": {
                    "change_rate": 0.5,
                    "reversal_goal": 1,
                    "signal_delay": 0.4,
                    "goal_reaction": 0.2,
                    "signal_pulse": 0.15,
                    "goal_release": 0.6,
                    "release_gain": 0.2,
                    "takeover_gain": 2.0,
                    "stiffness_ratio": 3.0,  # an elongated arm
                    "stiffness_angle": 60.0,
                    "goal_approach": 0.3,  # trips by iterative corrections
                    "goal_width": 0.05,  # aimed within a target's width
                }
            },
        },
    ),
]


@pytest.mark.parametrize(
    ("env_id", "config"), CASES, ids=[f"{e}-{i}" for i, (e, _) in enumerate(CASES)]
)
def test_the_compiled_human_steps_as_the_python_human_did_bit_for_bit(env_id, config):
    env = gym.make(env_id, config=config).unwrapped
    twins = _twinned(env)
    rng = np.random.default_rng(7)
    space = env.action_space
    env.reset(seed=3)
    events = 0
    for _ in range(STEPS):
        action = (space.low + (space.high - space.low) * rng.random(space.shape)).astype(
            space.dtype
        )
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            events += sum(len(getattr(t.inner, "events", ())) for t in twins)
            env.reset()
    events += sum(len(getattr(t.inner, "events", ())) for t in twins)
    assert sum(t.steps for t in twins) >= 0.8 * STEPS  # every step compared
    if COMPILED and (env_id == "TeleopGym/AssistedGoal-v1" or "change_rate" in str(config)):
        assert events > 5  # the intent changed, and its events were compared


def test_a_changed_period_keeps_the_newest_views_as_the_python_human_did():
    """The ring of perceived views resized when the period changes (a rare call)."""
    from teleop_gym.operators.base import OperatorView

    task = gym.make("TeleopGym/AssistedIntent-v1").unwrapped.task
    human, reference = HumanOperator(delay=0.1), ReferenceHuman(delay=0.1)
    human.reset(np.random.default_rng(1), task)
    reference.reset(np.random.default_rng(1), task)
    rng = np.random.default_rng(2)
    t = 0.0
    for k in range(40):
        dt = 0.02 if k < 20 else 0.01
        xm, v = np.array([0.5, 0.05]) + 0.01 * rng.normal(size=2), 0.1 * rng.normal(size=2)
        view = OperatorView(t, dt, xm, v, np.zeros(2), task, xm + 0.002, v)
        assert human.hand_vector(view).tobytes() == reference.hand_vector(view).tobytes(), k
        t += dt


def test_the_human_stepped_from_a_log_row_is_the_human_stepped_from_its_view():
    """HumanOperator.hand_vector_from (what the environments call with no channel, in
    one environment and in the vector env's batched step) against hand_vector of
    Simulation.operator_view: bit for bit, every hand vector, event and draw."""
    human = {"change_rate": 1.0, "lapse_rate": 0.5, "tremor": 0.5}  # events, tremor
    config = {"human_presets": [], "operator": {"human": human}}
    env = gym.make("TeleopGym/AssistedIntent-v1", config=config).unwrapped
    env.reset(seed=4)
    sim = env.sim
    row_human = copy.deepcopy(sim.operator)  # two twins outside the environment:
    view_human = copy.deepcopy(row_human)  # the same state and generator, apart
    rng = np.random.default_rng(5)
    for k in range(200):
        env.step(rng.uniform(-1, 1, 4).astype(np.float32))  # rows and times to see
        view = sim.operator_view()
        got = row_human.hand_vector_from(sim.last_row, env._human_view_columns, sim.t, view.dt)
        assert got.tobytes() == view_human.hand_vector(view).tobytes(), k
    assert row_human.events == view_human.events and len(row_human.events) > 0
    assert row_human.rng.random() == view_human.rng.random()


@kernel
def _draws(pointers, out):
    rng = generator_from(pointers)
    for i in range(0, out.size, 5):
        out[i] = rng.random()
        out[i + 1] = rng.uniform(0.5, 1.5)
        pair = rng.normal(0.0, 1.0, 2)
        out[i + 2], out[i + 3] = pair[0], pair[1]
        out[i + 4] = rng.integers(0, 5)


@pytest.mark.skipif(not POINTERS, reason="no compiled code to pass pointers to")
def test_a_generator_rebuilt_from_its_pointers_draws_numpys_numbers_from_its_state():
    rng, twin = np.random.default_rng(11), np.random.default_rng(11)
    out = np.zeros(5000)
    _draws(generator_pointers(rng), out)
    expected = np.zeros(5000)
    for i in range(0, 5000, 5):
        expected[i], expected[i + 1] = twin.random(), twin.uniform(0.5, 1.5)
        expected[i + 2 : i + 4] = twin.normal(size=2)
        expected[i + 4] = twin.integers(5)
    assert out.tobytes() == expected.tobytes()
    assert rng.bit_generator.state == twin.bit_generator.state  # the Python object drew them
    assert rng.random() == twin.random()


def test_the_roles_mean_square_is_numpys_bit_for_bit():
    """roles.mean_square (the human's effort over a step's ticks) against numpy's mean
    of the row-wise squares, over every length up to past numpy's pairwise block."""
    from teleop_gym.envs.roles import mean_square

    rng = np.random.default_rng(0)
    for n in [*range(0, 140), 200, 300]:
        rows = rng.normal(size=(n, 6)) * 10 ** rng.uniform(-3, 2)
        hand = rows[:, [2, 3]]
        expected = float(np.mean(np.einsum("ij,ij->i", hand, hand))) if n else 0.0
        assert mean_square(rows, 2) == expected, n


def test_a_copied_human_draws_from_its_own_generator():
    """A pickled or deep-copied human mid-episode steps as the original would, and
    never from the original's generator (the compiled step takes pointers into one)."""
    import pickle

    from teleop_gym.operators.base import OperatorView

    task = gym.make("TeleopGym/AssistedIntent-v1").unwrapped.task
    human = HumanOperator(change_rate=1.0)
    human.reset(np.random.default_rng(4), task)
    views = []
    for k in range(30):
        xm = np.array([0.5, 0.05 + 0.001 * k])
        views.append(OperatorView(0.02 * k, 0.02, xm, np.zeros(2), np.zeros(2), task, xm, None))
    for view in views[:10]:
        human.hand_vector(view)
    for copy_of in (pickle.loads(pickle.dumps(human)), copy.deepcopy(human)):
        state = human.rng.bit_generator.state
        steps = [copy_of.hand_vector(view).tobytes() for view in views[10:]]
        assert human.rng.bit_generator.state == state  # the original's draws untouched
        original = copy.deepcopy(human)
        assert steps == [original.hand_vector(view).tobytes() for view in views[10:]]
