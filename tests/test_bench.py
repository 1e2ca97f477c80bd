"""Benchmark suites: validation, the rows, resuming after a kill, the backends agree."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from teleop_gym.benchmark.report import summary, summary_markdown
from teleop_gym.benchmark.runner import append_row, policy_path, read_rows, run_suite
from teleop_gym.benchmark.suites import episodes, load_suite, suite_names
from teleop_gym.core.config import ConfigError
from teleop_gym.learning.evaluation import mean_ci
from teleop_gym.scoring import SCORE_VERSION

SMALL = """
version: 1
groups:
  - name: g
    env: TeleopGym/ContourFollowing-v2
    config: {episode_length: 0.4}
    seeds: 2
    axes:
      controller: [mif, spsd]
      operator: [expert]
"""


def write(tmp_path, text, name="suite.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_the_shipped_suites_load_and_expand():
    assert {"smoke", "paper", "operators", "policies"} <= set(suite_names())
    sizes = {name: len(episodes(*load_suite(name))) for name in suite_names()}
    # controllers x assist x operators x worlds x seeds, then the three delay groups
    groups = {}
    for e in episodes(*load_suite("operators")):
        groups[e.group] = groups.get(e.group, 0) + 1
    assert groups == {
        "operators": 3 * 3 * 7 * 2 * 5,
        "delay_operator": 3 * 2 * 5,  # controllers x operators x seeds
        "delay_tools": 3 * 2 * 5,  # passivity tools x operators x seeds
        "delay_assist": 3 * 3 * 2 * 5,  # controllers x assists x operators x seeds
        "goal": 3 * 7 * 5 * 5,  # controllers x assists x operators x seeds
    }
    assert sizes["operators"] == sum(groups.values())
    for e in episodes(*load_suite("operators")):
        assert set(e.labels) == {"controller", "assist", "operator", "world"}
    policies = {}
    for e in episodes(*load_suite("policies")):
        policies[e.group] = policies.get(e.group, 0) + 1
    assert policies["goal"] == 3 * 10 * 5 and policies["goal_pilots"] == 2 * 10 * 5
    paper = episodes(*load_suite("paper"))
    assert len({e.key for e in paper}) == len(paper) == 5


@pytest.mark.parametrize(
    "change, message",
    [
        (("version: 1", "version: 1\nsize: 3"), r"unknown key\(s\) \['size'\]"),
        (("    seeds: 2", "    seeds: 2\n    repeat: 4"), r"unknown key\(s\) \['repeat'\]"),
        (("      operator: [expert]", "      pilot: [laggy]"), r"unknown key\(s\) \['pilot'\]"),
        (("seeds: 2", "seeds: -1"), "seeds = -1"),
        (("seeds: 2", "seeds: [1, 1]"), "distinct"),
        (("seeds: 2", "seeds: 2.5"), "seeds = 2.5"),
        (("ContourFollowing-v2", "ContourFollowing-v9"), "ContourFollowing-v9"),
        (("[mif, spsd]", "{off: {policy: zero}}"), "quote them"),
        (("[mif, spsd]", "{a: {policy: zero, gain: 2}}"), r"unknown key\(s\) \['gain'\]"),
        (("version: 1", "version: 7"), "version = 7"),
    ],
)
def test_a_bad_suite_fails_naming_the_key_or_value(tmp_path, change, message):
    path = write(tmp_path, SMALL.replace(*change))
    with pytest.raises(ConfigError, match=message):
        episodes(*load_suite(path))


def test_unknown_suites_policies_and_runs_are_named(tmp_path):
    with pytest.raises(ConfigError, match="unknown suite 'nope'; known:"):
        load_suite("nope")
    with pytest.raises(ConfigError, match="agents/policies/nope/model.zip"):
        policy_path("policy:nope")
    tracking = "version: 1\ngroups:\n  - {name: p, kind: reproduction, runs: [spsd]}\n"
    with pytest.raises(ConfigError, match="teleoperator reproductions"):
        load_suite(write(tmp_path, tracking))
    with pytest.raises(ConfigError, match="backend 'spark'"):
        run_suite(write(tmp_path, SMALL), tmp_path / "o", backend="spark")


def test_every_row_names_its_cell_and_carries_metrics_and_score(tmp_path):
    run_suite(write(tmp_path, SMALL), tmp_path / "out", progress=False, plots=False)
    rows = read_rows(tmp_path / "out" / "results.jsonl")
    assert [(r["controller"], r["seed"]) for r in rows] == [
        ("mif", 0),
        ("mif", 1),
        ("spsd", 0),
        ("spsd", 1),
    ]
    for r in rows:
        assert r["suite"] == "suite" and r["env_id"] == "TeleopGym/ContourFollowing-v2"
        assert r["operator"] == "expert" and r["world"] == "free" and r["policy"] == "human:expert"
        assert r["score_version"] == SCORE_VERSION and 0.0 <= r["score"] <= 100.0
        assert r["steps"] == 20 and r["termination_reason"] == "time_limit"
        for key in ("contour_error_rms_m", "coordination_error_rms_m", "effort_N2s"):
            assert np.isfinite(r[key]) and np.isfinite(r["chatter_rms_N"])
    assert rows[2]["torque_bound_fraction"] is not None  # SP-SD+ has torque bounds
    assert rows[0]["torque_bound_fraction"] is None
    csv = (tmp_path / "out" / "summary.csv").read_text().splitlines()
    assert len(csv) == 3 and csv[0].startswith("suite,group,env_id,controller")


@pytest.mark.parametrize(
    "name, env_id",
    [
        ("legacy/assist_goal_dagger", "TeleopGym/AssistedGoal-v0"),
        ("legacy/assist_goal_v1_dagger", "TeleopGym/AssistedGoal-v1"),
        ("legacy/assist_goal_v1_station_ensemble", "TeleopGym/AssistedGoal-v1"),
    ],
)
def test_a_shipped_model_runs_behind_the_wrapper_its_card_names(tmp_path, name, env_id):
    """policy:legacy/assist_goal_dagger (card: wrapper goal_direct),
    policy:legacy/assist_goal_v1_dagger (goal_blend_residual) and
    policy:legacy/assist_goal_v1_station_ensemble (goal_station_choice) see the goal
    filter's belief in the suite as in `teleop-gym evaluate`: the same return, seed for
    seed."""
    from teleop_gym.learning.evaluation import evaluate_policy

    suite = write(
        tmp_path,
        f"""version: 1
description: "the goal policy"
groups:
  - name: goal
    env: {env_id}
    config: {{episode_length: 1.0}}
    seeds: 2
    axes:
      controller: [mif]
      assist:
        policy: {{policy: "policy:{name}"}}
      operator:
        mix: {{config: {{}}}}
""",
    )
    run_suite(suite, tmp_path / "out", progress=False, plots=False)
    rows = read_rows(tmp_path / "out" / "results.jsonl")
    model = policy_path(f"policy:{name}")
    direct = evaluate_policy(model, env_id, {"episode_length": 1.0}, 2, 0)
    assert [r["return"] for r in rows] == [e["return"] for e in direct["episodes"]]


def test_the_summary_is_the_mean_and_t_interval_of_each_cell():
    rows = [
        {
            "suite": "s",
            "group": "g",
            "env_id": "E",
            "controller": c,
            "assist": "off",
            "operator": "o",
            "world": "free",
            "seed": k,
            "score": 10.0 * k + (c == "b"),
            "contour_error_rms_m": 0.001 * (k + 1),
            "coordination_error_rms_m": 0.0,
            "pace_fraction": 1.0,
            "effort_per_second_N2": 2.0,
            "termination_reason": "time_limit" if k else "left_contour",
        }
        for c in ("a", "b")
        for k in range(3)
    ]
    table = summary(rows)
    assert [t["controller"] for t in table] == ["a", "b"]
    mean, ci = mean_ci([0.0, 10.0, 20.0])
    assert table[0]["score"] == pytest.approx(mean) and table[0]["score_ci95"] == pytest.approx(ci)
    assert table[1]["score"] == pytest.approx(mean + 1)
    assert table[0]["contour_error_rms_m"] == pytest.approx(2.0)  # in mm
    assert table[0]["failure_rate"] == pytest.approx(1 / 3)
    text = summary_markdown("s", table)
    assert f"| g | a | off | o | free | 3 | {mean:.1f} +- {ci:.1f} |" in text


def test_a_cut_off_line_is_dropped_and_rows_append_whole(tmp_path):
    path = tmp_path / "results.jsonl"
    append_row(path, {"a": 1})
    with open(path, "a") as f:
        f.write('{"a": 2, "b"')  # killed within a write
    assert read_rows(path) == [{"a": 1}]
    append_row(path, {"a": 3})
    assert read_rows(path) == [{"a": 1}, {"a": 3}]
    with pytest.raises(ValueError):
        append_row(path, {"a": float("nan")})


def test_a_resumed_run_equals_an_uninterrupted_one(tmp_path):
    suite = write(tmp_path, SMALL)
    run_suite(suite, tmp_path / "whole", progress=False, plots=False)
    run_suite(suite, tmp_path / "part", progress=False, plots=False, limit=1)
    with open(tmp_path / "part" / "results.jsonl", "a") as f:
        f.write('{"suite": "suite", "gro')  # and the kill came mid-write
    text = run_suite(suite, tmp_path / "part", progress=False, plots=False)
    assert "3 of 4 episode(s) run" in text and "1 already done" in text
    whole = (tmp_path / "whole" / "results.jsonl").read_bytes()
    assert (tmp_path / "part" / "results.jsonl").read_bytes() == whole
    again = run_suite(suite, tmp_path / "part", progress=False, plots=False)
    assert "0 of 4 episode(s) run" in again and "4 already done" in again
    assert (tmp_path / "part" / "results.jsonl").read_bytes() == whole


def test_rows_of_another_suite_are_refused(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    row = {"suite": "other", "group": "g", "env_id": "e", "seed": 0}
    row.update({axis: "a" for axis in ("controller", "assist", "operator", "world")})
    (out / "results.jsonl").write_text(json.dumps(row) + "\n")
    with pytest.raises(ConfigError, match=r"rows of suite\(s\) \['other'\]"):
        run_suite(write(tmp_path, SMALL), out, progress=False, plots=False)


@pytest.mark.slow
def test_a_killed_bench_resumes_to_the_same_file(tmp_path):
    """SIGKILL a real ``teleop-gym bench smoke`` run after its first rows, resume it."""
    run_suite("smoke", tmp_path / "whole", progress=False, plots=False)
    out = tmp_path / "killed"
    command = [sys.executable, "-m", "teleop_gym.app.cli", "bench", "smoke", "--out", str(out)]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    results = out / "results.jsonl"
    deadline = time.time() + 300
    while time.time() < deadline:
        if results.exists() and results.read_text().count("\n") >= 2:
            break
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    kept = len(read_rows(results))
    assert 2 <= kept < 8, kept  # it was killed mid-suite
    run_suite("smoke", out, progress=False, plots=False)
    assert results.read_bytes() == (tmp_path / "whole" / "results.jsonl").read_bytes()


@pytest.mark.slow
def test_jobs_and_the_ray_backend_agree_row_for_row(tmp_path):
    """--jobs 1, --jobs 2 and Ray (a local instance with two workers) on ``smoke``."""
    import ray  # the test extra installs it: CI runs this

    outputs = {}
    for label, kwargs in {
        "jobs1": {"jobs": 1},
        "jobs2": {"jobs": 2},
        "ray": {"jobs": 2, "backend": "ray"},
    }.items():
        run_suite("smoke", tmp_path / label, progress=False, plots=label == "jobs2", **kwargs)
        outputs[label] = (tmp_path / label / "results.jsonl").read_bytes()
    assert not ray.is_initialized()  # the instance it started is shut down
    assert outputs["jobs2"] == outputs["jobs1"]
    assert outputs["ray"] == outputs["jobs1"]
    assert len(outputs["jobs1"].splitlines()) == 8
    for figure in ("score_by_controller_assist.png", "contour_error_distribution.png"):
        assert (tmp_path / "jobs2" / figure).stat().st_size > 10_000


@pytest.mark.parametrize(
    "damage, what",
    [
        ('{"suite": "suite", "group": "g", "env_id"\n', "not a JSON row"),  # cut, then ended
        ("garbage{\n", "not a JSON row"),
        ("[1, 2]\n", "a list, not a row"),
        ('{"suite": "suite"}\n', "a row without ['group'"),
    ],
    ids=["cut-line", "garbage", "list", "no-group"],
)
def test_a_damaged_results_file_names_its_file_and_line_and_the_way_out(tmp_path, damage, what):
    suite = write(tmp_path, SMALL)
    out = tmp_path / "out"
    run_suite(suite, out, progress=False, plots=False, limit=1)
    results = out / "results.jsonl"
    with open(results, "a") as f:
        f.write(damage)
    with pytest.raises(ConfigError) as raised:
        run_suite(suite, out, progress=False, plots=False)
    message = str(raised.value)
    assert f"{results}, line 2: {what}" in message and "move the damaged line(s) aside" in message
    # doing what it says recovers: the damaged line moved aside, the run resumes
    lines = results.read_text().splitlines(keepends=True)
    results.write_text(lines[0])
    text = run_suite(suite, out, progress=False, plots=False)
    assert "3 of 4 episode(s) run" in text


def test_the_cli_says_it_in_one_line(tmp_path, capsys):
    from teleop_gym.app.cli import main

    out = tmp_path / "out"
    out.mkdir()
    (out / "results.jsonl").write_text("garbage{\n")
    assert main(["bench", "smoke", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "results.jsonl, line 1: not a JSON row" in err[0]


HOLD = """
import sys, time
from teleop_gym.core.lock import FolderLock
with FolderLock(sys.argv[1], "bench"):
    print("held", flush=True)
    time.sleep(120)
"""


def test_a_second_run_into_a_folder_in_use_is_refused_and_a_killed_one_leaves_no_stale_lock(
    tmp_path,
):
    suite = write(tmp_path, SMALL)
    out = tmp_path / "out"
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLD, str(out)], stdout=subprocess.PIPE, text=True
    )
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(
            ConfigError, match=rf"in use by teleop-gym bench \(process {holder.pid}"
        ):
            run_suite(suite, out, progress=False, plots=False)
        assert not (out / "results.jsonl").exists()  # nothing written
    finally:
        holder.kill()  # as a kill -9 would: no cleanup runs
        holder.wait()
    assert (out / ".lock").exists()  # the file stays, the lock went with the process
    assert "4 of 4 episode(s) run" in run_suite(suite, out, progress=False, plots=False)


def test_train_holds_its_folder(tmp_path):
    from teleop_gym.core.lock import FolderLock
    from teleop_gym.learning.training import TRAIN_DEFAULTS, train

    config = {**TRAIN_DEFAULTS, "timesteps": 64}
    with FolderLock(tmp_path, "train"):
        with pytest.raises(ConfigError, match="in use by teleop-gym train"):
            train(config, tmp_path)


def test_a_shipped_policy_is_found_from_any_folder(tmp_path, monkeypatch):
    """``policy:NAME`` falls back to the repository's agents/policies/ (not the cwd's)."""
    monkeypatch.chdir(tmp_path)
    path = Path(policy_path("policy:operator_ppo"))
    assert path.is_file() and path.parts[-3:] == ("policies", "operator_ppo", "model.zip")


@pytest.mark.parametrize(
    "change, message",
    [  # a bad cell after a good one: nothing may run before the error
        (("[mif, spsd]", "[mif, pid]"), r"group 'g' \(controller=pid.*'controller' = 'pid'"),
        (
            (
                "    axes:",
                "    axes:\n      assist: {good: {config: {}},"
                " bad: {config: {gains: {mif: {ks: -1}}}}}",
            ),
            r"group 'g' \(controller=mif, assist=bad.*ks",
        ),
    ],
)
def test_every_cell_is_validated_before_the_first_episode(tmp_path, change, message):
    path = write(tmp_path, SMALL.replace(*change))
    with pytest.raises(ConfigError, match=message):
        run_suite(path, tmp_path / "out", progress=False, plots=False)
    assert not (tmp_path / "out" / "results.jsonl").exists()


def test_the_summary_ranks_assists_by_the_normalised_score_where_it_exists():
    """Cells with references come first within their block, the best normalised score
    first, whatever their generic score (which grades contour following: a weak
    assist once ranked above the blend by it); the markdown pivots on it too."""
    from teleop_gym.benchmark.report import pivot_markdown

    def row(assist, score, normalised, seed):
        return {
            "suite": "s",
            "group": "g",
            "env_id": "E",
            "controller": "mif",
            "assist": assist,
            "operator": "o",
            "world": "free",
            "seed": seed,
            "score": score,
            "normalised": normalised,
            "termination_reason": "time_limit",
        }

    rows = [
        row(a, s, n, k)
        for a, s, n in (("none", 5.1, 0.0), ("weak", 11.5, 83.1), ("blend", 9.6, 87.3))
        for k in range(2)
    ]
    rows += [row("other", 20.0, None, 0)]
    table = summary(rows)
    assert [t["assist"] for t in table] == ["blend", "weak", "none", "other"]
    assert "normalised per operator" in pivot_markdown(rows, "normalised")
