"""The native vector environment: N copies stepped together equal N single
environments bit for bit, with Gymnasium's autoreset; the SB3 adapter."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import teleop_gym
from teleop_gym.envs.vector import TeleopVectorEnv, stack_infos, unstack_infos
from teleop_gym.operators.base import intent_holder

CASES = [
    ("TeleopGym/ContourFollowing-v2", {"episode_length": 0.3}, True),
    ("TeleopGym/ContourFollowing-v2", {"controller": "umif", "episode_length": 0.3}, True),
    (
        "TeleopGym/ContourFollowing-v2",
        {"controller": "spsd", "world": {"type": "paper_spring"}, "episode_length": 0.3},
        True,
    ),
    ("TeleopGym/AssistedIntent-v1", {"episode_length": 0.3}, True),  # a scripted human
    ("TeleopGym/ContourFollowingGroove-v2", {"episode_length": 0.2}, False),  # pymunk
]


@pytest.mark.parametrize("env_id, config, batched", CASES)
def test_the_vector_env_equals_single_envs_with_next_step_autoreset(env_id, config, batched):
    n, steps = 2, 24
    mode = "vector_entry_point"
    vector = gym.make_vec(env_id, num_envs=n, vectorization_mode=mode, config=config)
    assert isinstance(vector, TeleopVectorEnv) and vector.batched == batched
    singles = [gym.make(env_id, config=config) for _ in range(n)]
    observations, _ = vector.reset(seed=7)
    expected = [env.reset(seed=7 + i)[0] for i, env in enumerate(singles)]
    assert np.array_equal(observations, np.stack(expected))
    rng = np.random.default_rng(0)
    size = vector.single_action_space.shape[0]
    restart, ends = np.zeros(n, dtype=bool), 0
    for _ in range(steps):
        actions = rng.uniform(-1, 1, (n, size)).astype(np.float32)
        observations, rewards, terminated, truncated, info = vector.step(actions)
        for i, env in enumerate(singles):
            if restart[i]:  # next-step autoreset: this step only resets
                expected, reward, term, trunc = env.reset()[0], 0.0, False, False
            else:
                expected, reward, term, trunc, single_info = env.step(actions[i])
                assert info["t"][i] == single_info["t"] and info["_t"][i]
            assert np.array_equal(observations[i], expected)
            assert (rewards[i], terminated[i], truncated[i]) == (reward, term, trunc)
        restart = terminated | truncated
        ends += int(restart.sum())
    assert ends >= n  # every copy ended an episode at least once and went on
    vector.close()


def test_same_step_autoreset_hands_over_the_last_observation():
    config = {"episode_length": 0.1}  # 5 steps
    vector = TeleopVectorEnv(
        "TeleopGym/ContourFollowing-v2", 2, autoreset_mode=AutoresetMode.SAME_STEP, config=config
    )
    single = gym.make("TeleopGym/ContourFollowing-v2", config=config)
    vector.reset(seed=0)
    single.reset(seed=0)
    for _ in range(5):
        observations, _, _, truncated, info = vector.step(np.zeros((2, 2), np.float32))
        last, *_ = single.step(np.zeros(2, np.float32))
    assert truncated.all() and info["_final_obs"].all()
    assert np.array_equal(info["final_obs"][0], last)
    assert info["final_info"]["termination_reason"][0] == "time_limit"
    assert np.array_equal(observations[0], single.reset()[0])  # already the next episode
    with pytest.raises(ValueError, match="autoreset_mode"):
        TeleopVectorEnv("TeleopGym/ContourFollowing-v2", 2, autoreset_mode="Sometimes")
    with pytest.raises(ValueError, match="num_envs = 0"):
        TeleopVectorEnv("TeleopGym/ContourFollowing-v2", 0)


@pytest.mark.parametrize("alike", [False, True])
def test_stacked_infos_are_gymnasiums(alike):
    vector = TeleopVectorEnv("TeleopGym/ContourFollowing-v2", 3)
    vector.reset(seed=0)
    infos = [env.step(np.zeros(2))[4] for env in vector.envs]
    infos[2]["ticks"] = 7.5  # a float where the first environment has an int
    if not alike:  # the general path (else: every key in every info, the fast one)
        del infos[1]["ticks"]  # a key one environment lacks
    reference: dict = {}
    for i, info in enumerate(infos):
        reference = vector._add_info(reference, info, i)
    mine = stack_infos(infos, 3)

    def same(a, b):
        assert set(a) == set(b)
        for key in a:
            if isinstance(a[key], dict):
                same(a[key], b[key])
            else:
                assert a[key].dtype == b[key].dtype and a[key].shape == b[key].shape, key
                assert all(np.array_equal(x, y) for x, y in zip(a[key], b[key], strict=True))

    same(reference, mine)
    assert mine["_ticks"][1] == alike and mine["_ticks"][0]
    for info, back in zip(infos, unstack_infos(mine, 3), strict=True):  # and back
        assert set(back) == set(info) and set(back["metrics"]) == set(info["metrics"])
        assert all(np.array_equal(back["metrics"][k], v) for k, v in info["metrics"].items())
        assert ("ticks" in back) == ("ticks" in info)
        if "ticks" in info:  # an int, as the first environment's (7.5 became 7)
            assert back["ticks"] == int(info["ticks"])
    assert mine["ticks"][2] == 7  # cast to the first environment's type, as Gymnasium does


def test_every_current_id_has_the_native_vector_entry_point():
    for env_id in teleop_gym.ENV_IDS:
        assert gym.spec(env_id).vector_entry_point is not None
    retired = set(teleop_gym._RETIRED_WITH_VECTOR)  # kept it when the field's ids moved on
    assert retired <= set(teleop_gym.LEGACY_ENV_IDS)
    for env_id in teleop_gym.LEGACY_ENV_IDS:
        assert (gym.spec(env_id).vector_entry_point is not None) == (env_id in retired)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)  # an earlier version
        envs = gym.make_vec(
            "TeleopGym/AssistedIntent-v1", 2, vectorization_mode="vector_entry_point"
        )
    envs.reset(seed=0)
    assert np.all(np.isfinite(envs.step(np.zeros((2, 4), np.float32))[0]))
    envs.close()


@pytest.mark.slow
def test_sb3_trains_on_the_native_vector_env():
    import torch
    from stable_baselines3 import PPO

    from teleop_gym.learning.sb3vec import make_sb3_vec_env

    torch.set_num_threads(1)
    venv = make_sb3_vec_env("TeleopGym/ContourFollowing-v2", 4, {"episode_length": 0.5}, seed=3)
    observations = venv.reset()
    assert observations.shape == (4, 17)
    ended = 0
    for k in range(60):
        actions = np.random.default_rng(k).uniform(-1, 1, (4, 2)).astype(np.float32)
        observations, _, dones, infos = venv.step(actions)
        for i in np.nonzero(dones)[0]:
            assert infos[i]["terminal_observation"].shape == (17,) and "episode" in infos[i]
            ended += 1
    assert ended >= 4
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, seed=0)
    model.learn(512)
    assert model.num_timesteps >= 512


def test_a_reset_that_changes_the_world_changes_how_it_advances():
    vector = TeleopVectorEnv("TeleopGym/ContourFollowing-v2", 2, config={"episode_length": 0.2})
    vector.reset(seed=0)
    assert vector.batched
    vector.reset(seed=0, options={"config": {"world": {"type": "groove"}}})
    assert not vector.batched  # a pymunk scene reacts every tick: advanced one by one
    observations, *_ = vector.step(np.zeros((2, 2), np.float32))
    assert np.all(np.isfinite(observations))


def _same(a, b, where="info"):
    """Equal vector infos: the same keys, and per key the same dtype, shape and values."""
    assert set(a) == set(b), where
    for key in a:
        x, y = a[key], b[key]
        if isinstance(x, dict):
            _same(x, y, f"{where}[{key}]")
            continue
        assert x.dtype == y.dtype and x.shape == y.shape, f"{where}[{key}]"
        if x.dtype == object:
            for u, v in zip(x, y, strict=True):
                if isinstance(u, dict):
                    _same(u, v, f"{where}[{key}]")
                else:
                    assert np.array_equal(u, v) if isinstance(u, np.ndarray) else u == v
        else:
            assert np.array_equal(x, y), f"{where}[{key}]"


# compiled, both modes in the README's first pass; as plain Python (the kernels' pass)
# one mode, the kernels being the same in both: MIF's in the README's pass, UMIF's after
# it (.ci/run: -m "kernels and slow")
@pytest.mark.parametrize(
    "mode, controller",
    [
        (AutoresetMode.NEXT_STEP, "mif"),
        (AutoresetMode.NEXT_STEP, "umif"),
        pytest.param(AutoresetMode.SAME_STEP, "mif", marks=pytest.mark.kernels),
        pytest.param(
            AutoresetMode.SAME_STEP, "umif", marks=[pytest.mark.kernels, pytest.mark.slow]
        ),
    ],
)
def test_the_batched_operator_step_equals_the_copy_by_copy_step(mode, controller):
    """The operator ids' batched step (task, reward, observation, info over all copies
    at once) returns exactly what finishing each copy's step does, through clipped
    actions, terminations (leaving the contour), truncations and both autoresets."""
    config = {
        "controller": controller,
        "episode_length": 0.6,  # 30 steps: truncations
        "termination": {"max_contour_error": 0.05},  # strong pushes leave the contour
        "randomize": {"offset": 0.01},
    }
    fast = TeleopVectorEnv("TeleopGym/ContourFollowing-v2", 3, mode, config=config)
    slow = TeleopVectorEnv("TeleopGym/ContourFollowing-v2", 3, mode, config=config)
    slow._operators_batched = lambda: False  # every step copy by copy
    assert fast._operators_batched()
    _same(fast.reset(seed=5)[1], slow.reset(seed=5)[1])
    batched_steps = []
    step_operators = fast._step_operators

    def counted(actions):
        result = step_operators(actions)
        batched_steps.append(result is not None)
        return result

    fast._step_operators = counted
    rng = np.random.default_rng(1)
    terminations = truncations = clipped = 0
    for step in range(90):
        scale = 1.6 if step % 20 > 14 else 0.4  # out of the box now and then: clipped
        actions = rng.uniform(-scale, scale, (3, 2)).astype(np.float32)
        a, b = fast.step(actions), slow.step(actions)
        for x, y in zip(a[:4], b[:4], strict=True):
            assert x.dtype == y.dtype and np.array_equal(x, y), step
        _same(a[4], b[4], f"step {step}")
        terminations, truncations = terminations + a[2].sum(), truncations + a[3].sum()
        clipped = max(clipped, int(a[4]["clipped_actions"].max()))
    assert terminations >= 1 and truncations >= 1 and clipped >= 1
    assert sum(batched_steps) > 45  # most steps took the batched path


ASSIST_CASES = [
    ("TeleopGym/AssistedIntent-v1", {}),  # the preset mix (expert, novice, fatigued)
    ("TeleopGym/AssistedIntent-v1", {"controller": "umif"}),
    ("TeleopGym/AssistedIntent-v1", {"controller": "spsd"}),
    (
        "TeleopGym/AssistedIntent-v1",  # changes of mind, pauses, lapses, fatigue
        {"operator": {"human": {"change_rate": 0.5, "lapse_rate": 0.3, "fatigue_time": 2.0}}},
    ),
    ("TeleopGym/AssistedIntent-v1", {"operator": {"pilot": {"type": "laggy"}}}),
    ("TeleopGym/AssistedIntent-v1", {"operator": {"pilot": {"type": "noisy", "probability": 0.3}}}),
    ("TeleopGym/AssistedIntent-v1", {"human_presets": ["distracted", "tremor"]}),
    ("TeleopGym/AssistedContour-v2", {}),
    ("TeleopGym/AssistedGoal-v1", {}),
    ("TeleopGym/AssistedGoal-v1", {"controller": "umif"}),
    (  # a human drawn from a population per episode, through a pilot
        "TeleopGym/AssistedGoal-v2",
        {"operator": {"population": "train", "pilot": {"type": "noisy"}}},
    ),
    ("TeleopGym/AssistedIntentDelay-v0", {}),  # at the master site, the slave seen late
    ("TeleopGym/AssistedIntentDelay-v0", {"info_level": "lean", "controller": "umif"}),
]


# The kernels' pass without the compiler (NUMBA_DISABLE_JIT=1) takes one autoreset mode:
# the kernels stepped are the same in both, the modes differ in the vector env's Python.
# As plain Python each case costs 12-18 s, so the README's pass takes two: the intent
# id's preset mix (the contour task's levers and terms) and a population through a pilot
# (the goal task's); the others run as plain Python after the README's command
# (.ci/run: -m "kernels and slow") and compiled in the slow tier. Every case runs
# compiled in NEXT_STEP mode in the README's first pass.
PLAIN_PYTHON_IN_README_PASS = {0, 10}  # indices into ASSIST_CASES


def _assist_params():
    for mode in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP):
        for index, (env_id, extra) in enumerate(ASSIST_CASES):
            marks = []
            if mode is AutoresetMode.SAME_STEP:
                marks = [pytest.mark.kernels]
                if index not in PLAIN_PYTHON_IN_README_PASS:
                    marks.append(pytest.mark.slow)
            yield pytest.param(env_id, extra, mode, marks=marks, id=f"{env_id}-extra{index}-{mode}")


def _assist_actions(rng, step: int, observations) -> np.ndarray:
    """Three copies' assist actions that reach every end: out of the box now and then
    (clipped), and for a while no pull with the target force outward (failures)."""
    scale = 1.6 if step % 20 > 14 else 1.0
    actions = rng.uniform(-scale, scale, (3, 4)).astype(np.float32)
    if step % 75 > 40:
        actions[:, 0], actions[:, 2:4] = -1.0, observations[:, 3:5]  # phase cos, sin
    return actions


@pytest.mark.parametrize("env_id, extra, mode", list(_assist_params()))
def test_the_batched_assist_step_equals_the_copy_by_copy_step(env_id, extra, mode):
    """The assist ids' batched step (levers, humans, ticks, task, terms, reward,
    observation, info over all copies at once) returns exactly what stepping each copy
    does, through clipped actions, failures (leaving a tight contour band), time
    limits and both autoresets, with every preset and pilot."""
    config = {
        "episode_length": 1.0,  # 50 steps: time limits
        "termination": {"max_contour_error": 0.015},  # pushed away, it leaves the band
        "randomize": {"offset": 0.005},
        **extra,
    }
    fast = TeleopVectorEnv(env_id, 3, mode, config=config)
    fast.compiled_step = False  # its batched Python step (the compiled one: below)
    slow = TeleopVectorEnv(env_id, 3, mode, config=config)
    slow._assists_batched = lambda: False  # every step copy by copy
    observations, info = fast.reset(seed=3)
    _same(info, slow.reset(seed=3)[1])
    assert fast._assists_batched()
    import teleop_gym.envs.vector as vector_module

    batched, step_assistants = [], vector_module.step_assistants

    def counted(venv, actions):
        result = step_assistants(venv, actions)
        batched.append(result is not None and venv is fast)
        return result

    vector_module.step_assistants = counted
    try:
        rng = np.random.default_rng(2)
        ends = clipped = failures = 0
        for step in range(150):
            actions = _assist_actions(rng, step, observations)
            a, b = fast.step(actions), slow.step(actions)
            observations = a[0]
            for x, y in zip(a[:4], b[:4], strict=True):
                assert x.dtype == y.dtype and np.array_equal(x, y), step
            _same(a[4], b[4], f"step {step}")
            ends += int(a[2].sum() + a[3].sum())
            failures += int(a[2].sum())
            clipped = max(clipped, *(e.clipped_actions for e in fast.envs))  # (lean: no info)
    finally:
        vector_module.step_assistants = step_assistants
    assert ends >= 3 and failures >= 1 and clipped >= 1
    assert sum(batched) > 100  # most steps took the batched path
    for fast_env, slow_env in zip(fast.envs, slow.envs, strict=True):  # the humans too
        human, twin = intent_holder(fast_env.sim.operator), intent_holder(slow_env.sim.operator)
        assert human.events == twin.events
        assert np.array_equal(
            fast_env.sim.operator.rng.random(3), slow_env.sim.operator.rng.random(3)
        )
    pilot = extra.get("operator", {}).get("pilot")
    if pilot:  # the wrapper was stepped through its own hand_vector
        assert all(pilot["type"] in e.sim.operator.name for e in fast.envs)


# the compiled assist step over all copies (vector_step) with the lean info: the
# goal and the intent ids, every controller, a population with its rings of different
# lengths, changes of mind; against the copy-by-copy step and the batched Python step
COMPILED_CASES = [  # (compiled only: without the compiler the human has no pointers)
    ("TeleopGym/AssistedIntent-v3", {}),
    ("TeleopGym/AssistedIntent-v3", {"controller": "umif"}),
    ("TeleopGym/AssistedIntent-v3", {"controller": "spsd"}),
    (
        "TeleopGym/AssistedIntent-v3",
        {"operator": {"human": {"change_rate": 0.5, "lapse_rate": 0.3, "fatigue_time": 2.0}}},
    ),
    ("TeleopGym/AssistedContour-v4", {}),
    ("TeleopGym/AssistedGoal-v2", {"operator": {"population": "train"}}),
    ("TeleopGym/AssistedGoal-v3", {"controller": "umif"}),  # the held-out population
    ("TeleopGym/AssistedIntentDelay-v2", {}),  # at the master site: the slave seen late
    ("TeleopGym/AssistedIntentDelay-v2", {"controller": "umif", "channel": {"loss": 0.2}}),
]


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
@pytest.mark.parametrize("env_id, extra", COMPILED_CASES)
def test_the_compiled_assist_step_equals_the_copy_by_copy_step(env_id, extra, mode):
    """With the lean info the assist copies step in one compiled call over all copies
    (teleop_gym.envs.vector_step); it returns exactly what stepping each copy
    does and what the batched Python step does, through clipped actions, failures, time
    limits and both autoresets, and leaves the humans' events and generators alike."""
    import teleop_gym.envs.vector as vector_module

    config = {
        "episode_length": 1.0,  # 50 steps: time limits
        "termination": {"max_contour_error": 0.015},  # pushed away, it leaves the band
        "randomize": {"offset": 0.005},
        "info_level": "lean",
        **extra,
    }
    fast, batched, slow = (TeleopVectorEnv(env_id, 3, mode, config=config) for _ in range(3))
    batched.compiled_step = False  # the batched Python step (vector_assist)
    slow._assists_batched = lambda: False  # every step copy by copy
    observations, _ = fast.reset(seed=4)
    for v in (batched, slow):
        v.reset(seed=4)
    assert fast._compiled_kind() == "assist" and not batched.compiled_step
    compiled, step_compiled = [], vector_module.step_assistants_compiled

    def counted(venv, actions):
        result = step_compiled(venv, actions)
        compiled.append(result is not None)
        return result

    vector_module.step_assistants_compiled = counted
    try:
        rng = np.random.default_rng(5)
        ends = failures = clipped = 0
        for step in range(150):
            actions = _assist_actions(rng, step, observations)
            a, b, c = fast.step(actions), batched.step(actions), slow.step(actions)
            observations = a[0]
            for other in (b, c):
                for x, y in zip(a[:4], other[:4], strict=True):
                    assert x.dtype == y.dtype and np.array_equal(x, y), step
                _same(a[4], other[4], f"step {step}")
            ends += int(a[2].sum() + a[3].sum())
            failures += int(a[2].sum())
            counts = [[e.clipped_actions for e in v.envs] for v in (fast, batched, slow)]
            assert counts[0] == counts[1] == counts[2], step  # (lean: no info)
            clipped = max(clipped, *counts[0])
    finally:
        vector_module.step_assistants_compiled = step_compiled
    assert ends >= 3 and failures >= 1 and clipped >= 1
    assert sum(compiled) > 100  # most steps took the compiled path
    for envs in zip(fast.envs, batched.envs, slow.envs, strict=True):
        humans = [e.sim.operator for e in envs]  # the humans too
        assert humans[0].events == humans[1].events == humans[2].events
        for h in humans[1:]:
            assert np.array_equal(humans[0].state, h.state, equal_nan=True)
        draws = [h.rng.random(3) for h in humans]
        assert np.array_equal(draws[0], draws[1]) and np.array_equal(draws[0], draws[2])


# the compiled operator step over all copies (vector_step) with the lean info
COMPILED_OPERATOR_CASES = [
    ("TeleopGym/ContourFollowing-v2", {}),
    ("TeleopGym/ContourFollowing-v2", {"controller": "umif", "world": {"type": "paper_spring"}}),
    ("TeleopGym/ContourFollowing-v2", {"controller": "spsd"}),
    (  # the field holds it near the contour: a tighter band
        "TeleopGym/ContourFollowingAssisted-v4",
        {"termination": {"max_contour_error": 0.015}, "randomize": {"offset": 0.005}},
    ),
    ("TeleopGym/ContourFollowingPaper-v3", {}),
    ("TeleopGym/ContourFollowingDelay-v0", {}),  # at the master site: the slave seen late
    (
        "TeleopGym/ContourFollowingDelay-v0",
        {
            "controller": "umif",
            "channel": {"loss": 0.2},
            "termination": {"max_contour_error": 0.025},
        },
    ),
]


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
@pytest.mark.parametrize("env_id, extra", COMPILED_OPERATOR_CASES)
def test_the_compiled_operator_step_equals_the_copy_by_copy_step(env_id, extra, mode):
    """With the lean info the operator copies in a static world step in one compiled
    call over all copies (teleop_gym.envs.vector_step); it returns exactly what the
    batched step and stepping each copy do, through clipped actions, terminations,
    truncations and both autoresets."""
    import teleop_gym.envs.vector as vector_module

    config = {
        "episode_length": 0.6,  # 30 steps: truncations
        "termination": {"max_contour_error": 0.05},  # strong pushes leave the contour
        "randomize": {"offset": 0.01},
        "info_level": "lean",
        **extra,
    }
    fast, batched, slow = (TeleopVectorEnv(env_id, 3, mode, config=config) for _ in range(3))
    batched.compiled_step = False
    slow.compiled_step, slow._operators_batched = False, lambda: False  # copy by copy
    for v in (fast, batched, slow):
        v.reset(seed=5)
    assert fast._compiled_kind() == "operator"
    compiled, step_compiled = [], vector_module.step_operators_compiled

    def counted(venv, actions):
        result = step_compiled(venv, actions)
        compiled.append(result is not None)
        return result

    vector_module.step_operators_compiled = counted
    try:
        rng = np.random.default_rng(1)
        terminations = truncations = clipped = 0
        for step in range(90):
            scale = 1.6 if step % 20 > 14 else 0.4  # out of the box now and then: clipped
            actions = rng.uniform(-scale, scale, (3, 2)).astype(np.float32)
            if 40 <= step < 60:  # a sustained push two ways: it leaves the band
                actions[:] = (1.0, -1.0) if step < 50 else (-1.0, -1.0)
            a, b, c = fast.step(actions), batched.step(actions), slow.step(actions)
            for other in (b, c):
                for x, y in zip(a[:4], other[:4], strict=True):
                    assert x.dtype == y.dtype and np.array_equal(x, y), step
                _same(a[4], other[4], f"step {step}")
            terminations, truncations = terminations + a[2].sum(), truncations + a[3].sum()
            counts = [[e.clipped_actions for e in v.envs] for v in (fast, batched, slow)]
            assert counts[0] == counts[1] == counts[2], step
            clipped = max(clipped, *counts[0])
    finally:
        vector_module.step_operators_compiled = step_compiled
    assert terminations >= 1 and truncations >= 1 and clipped >= 1
    assert sum(compiled) > 45  # most steps took the compiled path
    for envs in zip(fast.envs, batched.envs, slow.envs, strict=True):
        states = [np.concatenate([e.sim.y, e.sim.cstate]) for e in envs]
        assert np.array_equal(states[0], states[1]) and np.array_equal(states[0], states[2])


# -- actions: exactly the space's shape and real numbers; a failed step changes nothing --
@pytest.mark.parametrize(
    "bad",
    [
        0.5,
        None,
        np.zeros((4, 2, 1)),
        np.zeros((2, 4)),
        [["0.5", "1"]] * 4,
        np.zeros((4, 2), complex),
    ],
    ids=["scalar", "none", "extra-axis", "transposed", "strings", "complex"],
)
def test_a_bad_vector_action_is_refused_with_the_shapes(bad):
    vector = gym.make_vec(
        "TeleopGym/ContourFollowing-v2", 4, vectorization_mode="vector_entry_point"
    )
    vector.reset(seed=0)
    with pytest.raises(ValueError, match=r"expected shape \(4, 2\) of real numbers"):
        vector.step(bad)


@pytest.mark.parametrize("bad", [np.zeros((2, 1)), np.zeros((1, 2)), ["0.5", "1"], [1 + 0j, 0]])
def test_a_bad_single_action_is_refused_with_the_shapes(bad):
    env = gym.make("TeleopGym/ContourFollowing-v2")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"expected shape \(2,\) of real numbers"):
        env.step(bad)


@pytest.mark.parametrize(
    "env_id, config",
    [
        ("TeleopGym/AssistedContour-v2", {}),  # the copy-by-copy step (scripted humans)
        ("TeleopGym/ContourFollowing-v2", {"episode_length": 0.04}),  # ends, then autoresets
    ],
)
def test_a_vector_step_that_raises_changes_no_copy(env_id, config):
    """NaN in one copy's action: the step raises before any copy moves or autoresets;
    the next steps equal those of a vector env that never saw the bad call."""

    def make():
        v = gym.make_vec(env_id, 6, vectorization_mode="vector_entry_point", config=config)
        v.reset(seed=0)
        return v

    hit, clean = make(), make()
    size = hit.single_action_space.shape[0]
    good = np.full((6, size), 0.3, np.float32)
    for v in (hit, clean):  # with 0.04 s episodes every copy ends here: autoreset next
        v.step(good)
        v.step(good)
    bad = good.copy()
    bad[5, 0] = np.nan
    with pytest.raises(ValueError, match=r"copies \[5\] are not finite"):
        hit.step(bad)
    for _ in range(3):
        a, b = hit.step(good), clean.step(good)
        assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
        assert np.array_equal(a[2], b[2]) and np.array_equal(a[3], b[3])


@pytest.mark.parametrize("copy_with", ["pickle", "deepcopy"])
@pytest.mark.parametrize(
    "env_id, config",
    [
        ("TeleopGym/ContourFollowing-v2", {"controller": "mif", "episode_length": 0.2}),
        ("TeleopGym/AssistedIntent-v1", {"episode_length": 0.2}),
        ("TeleopGym/AssistedGoal-v2", {"episode_length": 0.2, "info_level": "lean"}),
    ],
)
def test_a_pickled_or_copied_vector_env_is_an_independent_exact_copy(copy_with, env_id, config):
    """The copy's simulations and tasks keep their arrays, not their being views of
    the stacks: it must rebuild its stacks, step like a fresh env through autoresets
    and leave the original alone."""
    import copy
    import pickle

    def make():
        return gym.make_vec(env_id, 2, vectorization_mode="vector_entry_point", config=config)

    size = make().single_action_space.shape[0]
    original = make()
    original.reset(seed=0)
    original.step(np.full((2, size), 0.5))
    if copy_with == "pickle":
        twin = pickle.loads(pickle.dumps(original))
    else:
        twin = copy.deepcopy(original)
    after = original.step(np.full((2, size), 0.25))[0]  # the original goes on as before
    reference = make()
    reference.reset(seed=0)
    reference.step(np.full((2, size), 0.5))
    assert np.array_equal(after, reference.step(np.full((2, size), 0.25))[0])
    fresh = make()
    twin.reset(seed=3)
    fresh.reset(seed=3)
    rng = np.random.default_rng(1)
    ends = 0
    for _ in range(25):  # 10-step episodes: two autoresets per copy
        a = rng.uniform(-1, 1, (2, size))
        got, want = twin.step(a), fresh.step(a)
        for x, y in zip(got[:4], want[:4], strict=True):
            assert np.array_equal(x, y)
        ends += int(got[2].sum() + got[3].sum())
    assert ends >= 4


@pytest.mark.parametrize("env_id", teleop_gym.ENV_IDS)
def test_the_vector_envs_copies_are_the_registered_id_with_its_preset(env_id):
    """TeleopVectorEnv(id) and make_sb3_vec_env build each copy as gym.make(id) does,
    with the id's preset under the user's config (they once took the class defaults:
    AssistedGoal-v1's copies had no signal and release)."""
    single = gym.make(env_id, config={"episode_length": 2.0}).unwrapped.config
    vector = TeleopVectorEnv(env_id, 2, config={"episode_length": 2.0})
    assert all(e.config == single for e in vector.envs)
