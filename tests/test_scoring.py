"""Episode metrics on hand-made logs, the score's order, the wrapper."""

import math

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import teleop_gym  # noqa: F401
from teleop_gym.model.contour_task import ContourTask
from teleop_gym.model.contours import make_contour
from teleop_gym.model.loop import BASE_COLUMNS
from teleop_gym.scoring import SCORE_VERSION, EpisodeScore, episode_metrics, score, score_config

DT = 1e-3
COLUMN = {name: i for i, name in enumerate(BASE_COLUMNS)}


def handmade(seconds=4.0, radius=1.01, speed=0.25, hand=(3.0, 4.0), e12=(0.003, 0.004)):
    """The slave on a circle of ``radius`` at ``speed``, a constant hand force and e12."""
    t = np.arange(int(round(seconds / DT))) * DT
    log = np.zeros((len(t), len(BASE_COLUMNS)))
    angle = speed * t / radius
    log[:, COLUMN["t"]] = t
    log[:, COLUMN["xs_x"]], log[:, COLUMN["xs_y"]] = radius * np.cos(angle), radius * np.sin(angle)
    log[:, [COLUMN["FH_x"], COLUMN["FH_y"]]] = hand
    log[:, [COLUMN["e12_x"], COLUMN["e12_y"]]] = e12
    log[:, [COLUMN["FE_x"], COLUMN["FE_y"]]] = (0.6, 0.8)
    log[:, [COLUMN["tau_m1"], COLUMN["tau_m2"]]] = (2.0, -5.0)
    log[:, COLUMN["P"]] = -0.5 * t
    return log


TASK = ContourTask(make_contour("circle"), 1.0, 0.25)


def test_every_metric_on_a_handmade_log_equals_the_value_by_hand():
    m = episode_metrics(handmade(), BASE_COLUMNS, TASK, DT, assist_off=True)
    assert m["score_version"] == SCORE_VERSION
    assert m["contour_error_rms_m"] == pytest.approx(0.01, abs=1e-12)
    assert m["contour_error_max_m"] == pytest.approx(0.01, abs=1e-12)
    assert m["coordination_error_rms_m"] == pytest.approx(0.005, abs=1e-12)
    assert m["tracking_error_rms_m"] == 0.0
    # 0.25 m/s at r = 1.01 for 4 s is an arc of 1 m / 1.01 on the unit circle
    assert m["progress_laps"] == pytest.approx((1.0 - 0.25e-3) / 1.01 / (2 * math.pi), rel=2e-3)
    assert m["pace_fraction"] == pytest.approx(1 / 1.01, rel=2e-3)
    assert m["lap_time_s"] is None
    assert m["effort_N2s"] == pytest.approx(25.0 * 4.0, rel=1e-12)
    assert m["effort_per_second_N2"] == pytest.approx(25.0)
    assert m["contact_force_peak_N"] == pytest.approx(1.0) and m[
        "contact_force_rms_N"
    ] == pytest.approx(1.0)
    assert m["peak_tau_master_Nm"] == [2.0, 5.0]
    assert m["torque_bound_fraction"] is None
    assert m["passivity_min"] == pytest.approx(-0.5 * (4.0 - DT))
    assert m["passivity_violated"] is True
    assert m["chatter_rms_N"] == 0.0


def test_a_lap_has_its_time_and_a_torque_bound_its_fraction():
    log = handmade(seconds=30.0, radius=1.0)
    m = episode_metrics(log, BASE_COLUMNS, TASK, DT, torque_bounds=(40.0, 5.0))
    assert m["lap_time_s"] == pytest.approx(2 * math.pi / 0.25, abs=0.02)
    assert m["torque_bound_fraction"] == 1.0  # |tau_m2| = 5 sits at its bound
    assert m["passivity_violated"] is None  # the assist was not declared off


def test_lower_error_gives_a_higher_score_and_a_failure_scores_zero():
    config = score_config()
    scores = [
        score(episode_metrics(handmade(radius=r), BASE_COLUMNS, TASK, DT), config)
        for r in (1.0005, 1.002, 1.01, 1.05)
    ]
    assert (
        all(a > b for a, b in zip(scores[:-1], scores[1:], strict=True))
        and 0 < scores[-1] < scores[0] <= 100
    )
    calm = score(episode_metrics(handmade(hand=(1.0, 0.0)), BASE_COLUMNS, TASK, DT), config)
    strained = score(episode_metrics(handmade(hand=(8.0, 0.0)), BASE_COLUMNS, TASK, DT), config)
    assert calm > strained
    failed = episode_metrics(handmade(), BASE_COLUMNS, TASK, DT, reason="left_contour")
    assert score(failed, config) == 0.0


def test_a_score_file_of_another_version_is_refused(tmp_path):
    path = tmp_path / "score.yaml"
    path.write_text("version: 7\n")
    with pytest.raises(ValueError, match="score.version = 7"):
        score_config(path)
    path.write_text("terms: {contour_error: {weight: 1}}\n")
    with pytest.raises(ValueError, match="terms.contour_error"):
        score_config(path)


def test_the_wrapper_scores_every_episode_it_sees():
    env = EpisodeScore(gym.make("TeleopGym/ContourFollowing-v1", config={"episode_length": 1.0}))
    env.reset(seed=0)
    for _ in range(50):
        *_, terminated, truncated, info = env.step(np.zeros(2, np.float32))
    assert truncated and "episode_score" in info
    m = info["episode_score"]
    assert m["duration_s"] == pytest.approx(1.0) and 0 <= m["score"] <= 100
    assert m["contour_error_rms_m"] == pytest.approx(
        info["metrics"]["contour_error_rms_m"], rel=0.5
    )


def test_progress_counts_along_the_intent_when_one_is_given():
    log = handmade()
    plain = episode_metrics(log, BASE_COLUMNS, TASK, DT)
    ticks = len(log)
    back = episode_metrics(log, BASE_COLUMNS, TASK, DT, intent=np.tile((-1.0, 0.25), (ticks, 1)))
    assert back["pace_fraction"] == pytest.approx(-plain["pace_fraction"])
    assert back["progress_laps"] == pytest.approx(-plain["progress_laps"])
    slow = episode_metrics(log, BASE_COLUMNS, TASK, DT, intent=np.tile((1.0, 0.125), (ticks, 1)))
    assert slow["pace_fraction"] == pytest.approx(2.0 * plain["pace_fraction"])


def test_an_assisted_human_going_the_other_way_is_scored_along_its_own_way():
    env = EpisodeScore(gym.make("TeleopGym/AssistedIntent-v1", config={"episode_length": 3.0}))
    reversed_seen = False
    for seed in range(6):
        env.reset(seed=seed)
        base = env.unwrapped
        reverse = base.sim.operator.direction != base.task.direction
        while True:  # no assist: the human alone, on the heavy device
            *_, terminated, truncated, info = env.step(np.array([-1.0, 0.0, 0.0, 0.0]))
            if terminated or truncated:
                break
        assert info["episode_score"]["pace_fraction"] > 0.3, (seed, reverse)
        reversed_seen |= reverse
    assert reversed_seen


TERMS = tuple(score_config()["terms"])


@settings(max_examples=200, deadline=None)
@given(
    base=st.lists(st.floats(0.0, 1.0), min_size=len(TERMS), max_size=len(TERMS)),
    term=st.sampled_from(TERMS),
    worse=st.floats(1e-6, 10.0),
)
def test_the_score_falls_as_any_term_worsens_and_stays_in_0_100(base, term, worse):
    """Score monotonicity: each term's value (an error, a deviation, an effort) made
    larger never raises the score; every score lies in [0, 100]."""
    config = score_config()
    scales = {name: config["terms"][name]["scale"] for name in TERMS}
    metrics = {name: v * scales[name] for name, v in zip(TERMS, base, strict=True)}
    metrics["termination_reason"] = "time_limit"
    before = score(metrics, config)
    metrics[term] += worse * scales[term]
    after = score(metrics, config)
    assert 0.0 <= after < before <= 100.0
