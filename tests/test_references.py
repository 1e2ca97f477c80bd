"""The normalised score of the assist ids: references, the oracle, the cells."""

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym  # noqa: F401
from teleop_gym.core.config import ConfigError
from teleop_gym.learning.evaluation import OracleAssist, evaluate_policy, make_policy, mean_ci
from teleop_gym.learning.reference_runs import generate_references
from teleop_gym.learning.references import cell_key, load_references, normalised, reference

INTENT = "TeleopGym/AssistedIntent-v1"
SHORT = {"controller": "mif", "episode_length": 2.0}


@pytest.mark.parametrize("env_id", [INTENT, "TeleopGym/AssistedGoal-v0"])
def test_the_scale_is_0_for_no_assist_and_100_for_the_oracle_on_the_reference_seeds(
    tmp_path, monkeypatch, env_id
):
    (path,) = generate_references(
        [env_id],
        episodes=3,
        root=tmp_path,
        log=lambda *_: None,
        cells={"short": SHORT, "shorter": {**SHORT, "episode_length": 1.0}},
        selection=(500, 1),
        jobs=2,  # the process pool's path
    )
    monkeypatch.setenv("TELEOP_GYM_REFERENCES", str(tmp_path))
    cells = load_references(env_id)
    assert len(cells) == 2
    cell = cells[cell_key(gym.make(env_id, config=SHORT).unwrapped.config, env_id)]
    assert cell["oracle_variant"] in cell["selection"]
    for policy, expected in (("no_assist", 0.0), ("oracle_assist", 100.0)):
        summary = evaluate_policy(policy, env_id, SHORT, episodes=3, seed=0)["summary"]
        assert summary["normalised"] == pytest.approx(expected, abs=1e-9)
        assert summary["reference"]["cell"] == cell_key(
            gym.make(env_id, config=SHORT).unwrapped.config, env_id
        )
    scripted = evaluate_policy("scripted_assist", env_id, SHORT, episodes=3, seed=0)["summary"]
    assert np.isfinite(scripted["normalised"]) and scripted["normalised"] != 0.0
    assert path.read_text().startswith("# the reference returns")


def test_a_cell_is_its_axes_and_any_other_change_is_another_cell():
    env = gym.make(INTENT).unwrapped
    assert cell_key(env.config, INTENT) == "mif/expert+novice+fatigued/none/free"
    longer = gym.make(INTENT, config={"episode_length": 10.0}).unwrapped
    assert cell_key(longer.config, INTENT).startswith("mif/expert+novice+fatigued/none/free ")
    assert reference(INTENT, longer.config) is None  # no reference: no normalised score
    assert normalised(1.0, None) is None
    assert normalised(5.0, {"none": 3.0, "oracle": 3.0}) is None  # no gap: no scale
    noisy = {"none": 3.0, "oracle": 13.0, "none_ci95": 8.0, "oracle_ci95": 8.0}
    assert normalised(5.0, noisy) is None  # a gap within the intervals: no scale either
    assert normalised(5.0, {"none": 3.0, "oracle": 13.0}) == pytest.approx(20.0)


def test_the_oracle_reads_the_hidden_intent_and_only_assist_ids_have_it():
    env = gym.make(INTENT, config={"operator": {"human": {"reverse_start": 1.0}}}).unwrapped
    env.reset(seed=0)
    intent = env.hidden_intent()
    assert intent["direction"] == -1.0 and 0.6 * 0.25 <= intent["pace"] <= 1.4 * 0.25
    observation = env._observation(env.last_row)
    action, _ = OracleAssist(env).predict(observation)
    assert action[1] < 0  # the drive goes the human's way, against the task's
    operator = gym.make("TeleopGym/ContourFollowing-v2").unwrapped
    with pytest.raises(ConfigError, match="hidden intent"):
        make_policy("oracle_assist", operator)


@pytest.mark.slow
def test_on_a_headline_cell_the_oracle_beats_the_scripted_follower_beyond_the_ci():
    """Paired seed by seed (the same human, pace and direction in both)."""
    config = {"human_presets": ["novice"]}
    returns = {
        p: [
            e["return"]
            for e in evaluate_policy(p, INTENT, config, episodes=8, seed=2000)["episodes"]
        ]
        for p in ("scripted_assist", "oracle_assist")
    }
    gain, half = mean_ci(np.subtract(returns["oracle_assist"], returns["scripted_assist"]))
    assert gain - half > 0, (gain, half)


def test_a_population_ids_references_run_blocks_of_seeds_until_their_intervals_are_small(
    tmp_path, monkeypatch
):
    """AssistedGoal-v2's cells run further blocks of seeds while either interval is
    wider than TARGET_CI normalised points, up to MAX_REFERENCE_EPISODES; the file says
    how many each took, and the scale is 0 and 100 over all of them."""
    import teleop_gym.learning.reference_runs as runs

    env_id = "TeleopGym/AssistedGoal-v2"
    short = {"episode_length": 2.0, "operator": {"population": "train"}}
    monkeypatch.setattr(runs, "MAX_REFERENCE_EPISODES", 6)
    for target, expected in ((1e-9, 6), (1e9, 3)):  # never small enough / at once
        monkeypatch.setattr(runs, "TARGET_CI", target)
        root = tmp_path / str(expected)
        generate_references(
            [env_id],
            episodes=3,
            root=root,
            log=lambda *_: None,
            cells={"s": short},
            selection=(500, 1),
            progress=False,
        )
        monkeypatch.setenv("TELEOP_GYM_REFERENCES", str(root))
        (cell,) = load_references(env_id).values()
        assert cell["episodes"] == expected
        assert set(cell["ci95_points"]) == {"none", "oracle"}
        summary = evaluate_policy("no_assist", env_id, short, episodes=expected)["summary"]
        assert summary["normalised"] == pytest.approx(0.0, abs=1e-9)


def test_a_killed_reference_run_keeps_its_finished_cells(tmp_path, monkeypatch):
    """Each finished cell is kept in `<id>.partial.jsonl` as it comes back; a run
    started again takes those cells as they were and runs only the rest; the whole
    file, once written, replaces the partial one."""
    import teleop_gym.learning.reference_runs as runs

    cells = {"short": SHORT, "shorter": {**SHORT, "episode_length": 1.0}}
    calls = []
    real = runs._cell_returns

    def counted(job, on_episode=None):
        calls.append(job[1]["episode_length"])
        if len(calls) == 2:
            raise KeyboardInterrupt  # killed while the second cell runs
        return real(job, on_episode)

    monkeypatch.setattr(runs, "_cell_returns", counted)
    kwargs = dict(episodes=2, root=tmp_path, log=lambda *_: None, cells=cells, selection=(500, 1))
    with pytest.raises(KeyboardInterrupt):
        generate_references([INTENT], **kwargs)
    partial = tmp_path / "AssistedIntent-v1.partial.jsonl"
    assert len(partial.read_text().splitlines()) == 1  # the first cell, kept
    calls.clear()
    monkeypatch.setattr(runs, "_cell_returns", real)
    lines = []
    kwargs["log"] = lines.append
    (path,) = generate_references([INTENT], **kwargs)
    assert any("done before" in line for line in lines)
    assert not partial.exists()
    monkeypatch.setenv("TELEOP_GYM_REFERENCES", str(tmp_path))
    assert len(load_references(INTENT)) == 2
