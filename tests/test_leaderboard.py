"""`teleop-gym leaderboard` (teleop_gym/benchmark/leaderboard.py): its statistics on
scores of known answer, and a short run end to end; the station hopper baseline."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym  # noqa: F401
from teleop_gym.benchmark.leaderboard import (
    aggregate,
    markdown,
    probability_of_improvement,
    run_leaderboard,
    write,
)
from teleop_gym.core.config import ConfigError
from teleop_gym.envs.task import FORCE_SCALE
from teleop_gym.learning.evaluation import evaluate_policy, make_policy

V2 = "TeleopGym/AssistedGoal-v2"


def test_the_probability_of_improvement_counts_pairs_and_ties_half():
    x = np.array([[1.0, 2.0, 3.0]])
    y = np.array([[2.0, 2.0, 0.0]])
    # pairs x > y: 1>0, 2>0, 3>2, 3>2, 3>0 = 5; ties: 2=2 twice = 1 => 6 / 9
    assert probability_of_improvement(x, y) == pytest.approx(6 / 9)
    assert probability_of_improvement(y, y) == pytest.approx(0.5)


def test_the_aggregates_of_known_scores():
    rng = np.random.default_rng(0)
    cells = ["a", "b"]
    base = rng.normal(50, 10, (2, 40))
    better = base + 20.0  # paired: +20 exactly on every episode
    table = aggregate({"base": base, "better": better}, cells, ["base"])
    sorted_all = np.sort(better.ravel())
    assert table["better"]["iqm"] == pytest.approx(sorted_all[20:60].mean())
    low, high = table["better"]["iqm_ci95"]
    assert low < table["better"]["iqm"] < high
    for cell in cells:
        paired = table["better"]["paired"]["base"][cell]
        assert paired["mean"] == pytest.approx(20.0) and paired["beyond"]
    assert table["better"]["improvement"]["base"]["p"] > 0.8
    assert table["base"]["paired"] == {}  # a baseline is not compared with itself
    profile = table["better"]["profile"]
    assert all(a >= b for a, b in zip(profile, profile[1:], strict=False))  # falls with tau


def test_a_short_leaderboard_run_writes_its_files_and_agrees_with_evaluate(tmp_path):
    cells = {"mif heldout": {"operator": {"population": "heldout"}}}
    result = run_leaderboard(
        ["station_hopper"], V2, 3, 1, ["no_assist"], cells=cells, progress=False
    )
    paths = write(result, tmp_path)
    assert [p.name for p in paths] == ["leaderboard.json", "leaderboard.md", "profile.png"]
    data = json.loads(paths[0].read_text())
    expected = evaluate_policy("station_hopper", V2, cells["mif heldout"], 3)["summary"]
    got = data["table"]["station_hopper"]["cells"]["mif heldout"]["mean"]
    assert got == pytest.approx(expected["normalised"])
    assert "| `station_hopper` |" in paths[1].read_text()
    assert markdown(result) == paths[1].read_text()
    assert paths[2].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_leaderboard_run_again_takes_its_finished_cells_from_its_cache(tmp_path, monkeypatch):
    """Each (policy, cell) is kept as it comes back; a second run into the same cache
    (a killed one, or one that waited for references) runs no episode again and
    gives the same numbers."""
    import teleop_gym.benchmark.leaderboard as board

    cells = {"mif train": {"operator": {"population": "train"}}}
    cache = tmp_path / "cells.jsonl"
    first = run_leaderboard(
        [], V2, 2, 1, ["no_assist", "station_hopper"], cells=cells, progress=False, cache=cache
    )
    assert len(cache.read_text().splitlines()) == 2

    def never(job):
        raise AssertionError(f"ran {job[0]} again")

    monkeypatch.setattr(board, "_cell_scores", never)
    again = run_leaderboard(
        [], V2, 2, 1, ["no_assist", "station_hopper"], cells=cells, progress=False, cache=cache
    )
    assert again["table"]["station_hopper"]["cells"] == first["table"]["station_hopper"]["cells"]


def test_a_model_changed_at_the_same_path_is_run_again_not_taken_from_the_cache(
    tmp_path, monkeypatch
):
    """The cache knows a model on disk by its zip and its card, not by its path alone:
    the same files again are taken from it, a new card (a hand-over, say) or a new zip
    at the same path runs its cells again."""
    import teleop_gym.benchmark.leaderboard as board

    model = tmp_path / "policy" / "model.zip"
    model.parent.mkdir()
    model.write_bytes(b"a model")
    (model.parent / "card.json").write_text("{}")
    ran = []

    def episodes(job):
        ran.append(job[0])
        return {"returns": [100.0 * len(ran), 50.0], "failures": 0, "humans": [None, None]}

    monkeypatch.setattr(board, "_cell_scores", episodes)
    cells = {"mif train": {"operator": {"population": "train"}}}
    cache = tmp_path / "cells.jsonl"

    def run():
        board.run_leaderboard([str(model)], V2, 2, 1, [], cells=cells, progress=False, cache=cache)

    run()
    run()
    assert len(ran) == 1  # the same zip and card: from the cache
    (model.parent / "card.json").write_text('{"arbitration": {"low": 0.5, "high": 0.8}}')
    run()
    assert len(ran) == 2
    model.write_bytes(b"another model")
    run()
    run()
    assert len(ran) == 3


@pytest.mark.slow
def test_the_ray_backend_gives_the_local_runs_numbers(tmp_path):
    """--backend ray: each (policy, cell) a Ray task on a local instance; the same
    episodes, so the same table, as the worker processes."""
    pytest.importorskip("ray")
    cells = {"umif train": {"controller": "umif", "operator": {"population": "train"}}}
    args = ([], V2, 2, 2, ["no_assist", "station_hopper"])
    local = run_leaderboard(*args, cells=cells, progress=False)
    remote = run_leaderboard(*args, cells=cells, progress=False, backend="ray")
    for name in ("no_assist", "station_hopper"):
        assert remote["table"][name]["cells"] == local["table"][name]["cells"]
    with pytest.raises(ConfigError, match="backend 'slurm'"):
        run_leaderboard(*args, cells=cells, progress=False, backend="slurm")


def test_a_leaderboard_needs_references_and_two_episodes():
    with pytest.raises(ConfigError, match="at least 2"):
        run_leaderboard([], V2, 1, progress=False)
    with pytest.raises(ConfigError, match="no references"):
        run_leaderboard([], "TeleopGym/ContourFollowing-v2", 2, progress=False)


def test_a_users_policy_by_module_and_class(tmp_path, monkeypatch):
    (tmp_path / "my_assist.py").write_text(
        "import numpy as np\n"
        "class Hold:\n"
        "    def __init__(self, env):\n"
        "        self.size = env.action_space.shape[0]\n"
        "    def predict(self, observation, state=None, episode_start=None, deterministic=True):\n"
        "        return np.zeros(self.size, np.float32), state\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    env = gym.make(V2).unwrapped
    policy = make_policy("my_assist:Hold", env)
    action, _ = policy.predict(env.reset(seed=0)[0])
    assert action.shape == (4,)
    with pytest.raises(ConfigError, match="has no 'Missing'"):
        make_policy("my_assist:Missing", env)
    with pytest.raises(ConfigError, match="cannot import"):
        make_policy("no_such_module_here:Hold", env)


def test_the_station_hopper_hops_the_way_the_hand_pushes_and_holds_when_it_stops():
    """Fed observations of a hand pushing along the task for 0.5 s from station 0,
    then resting: it targets station 1 (the nearest ahead), holds it, and after a
    push the other way from there targets station 0."""
    env = gym.make(V2).unwrapped
    observation, _ = env.reset(seed=0)
    hopper = make_policy("station_hopper", env)
    names = env.observation_names()
    fx, fy = names.index("FH_x"), names.index("FH_y")
    tangent = observation[1:3].astype(np.float64)

    def push(observation, force):
        o = observation.copy()
        o[names.index("time_left")] = 0.9
        o[fx], o[fy] = np.tanh(force * tangent / FORCE_SCALE)
        return o

    for _ in range(25):  # 0.5 s at 4 N along the task: 2 N s
        hopper.predict(push(observation, 4.0))
    assert hopper.target == 1
    for _ in range(100):
        hopper.predict(push(observation, 0.0))
    assert hopper.target == 1  # it holds where the push stopped
    for _ in range(25):
        hopper.predict(push(observation, -4.0))
    assert hopper.target == env.config["operator"]["human"]["goals"] - 1  # the other way
    with pytest.raises(ConfigError, match="impulse"):
        make_policy("station_hopper:-1", env)
    with pytest.raises(ConfigError, match="goal stations"):
        make_policy("station_hopper", gym.make("TeleopGym/AssistedIntent-v1").unwrapped)
