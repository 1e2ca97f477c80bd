"""``teleop-gym reproduce human``: each analysis recovers a known figure from a synthetic
signal, and the experiments run on a short config and report every figure."""

import math

import numpy as np
import pytest

from teleop_gym.papers import human_analysis as analysis


def test_fitts_recovers_the_slope_intercept_and_throughput():
    d = np.array([0.1, 0.2, 0.4, 0.8, 0.1, 0.4])
    w = np.array([0.05, 0.05, 0.05, 0.05, 0.01, 0.01])
    ide = np.log2(d / w + 1)
    fit = analysis.fitts(d, w, 0.2 + 0.15 * ide)
    assert fit["a_s"] == pytest.approx(0.2) and fit["b_s_per_bit"] == pytest.approx(0.15)
    assert fit["r2"] == pytest.approx(1.0)
    assert fit["throughput_bits_s"] == pytest.approx(np.mean(ide / (0.2 + 0.15 * ide)))
    noisy = analysis.fitts(d, w, 0.2 + 0.15 * ide + np.array([0.3, -0.3, 0.3, -0.3, 0.3, -0.3]))
    assert noisy["r2"] < 0.9
    with pytest.raises(ValueError, match="fewer than 3"):
        analysis.fitts([0.1, 0.2], [0.01, 0.01], [1.0, 1.0])


def test_the_effective_width_is_4_133_standard_deviations():
    ends = np.random.default_rng(0).normal(0.0, 0.002, 20000)
    assert analysis.effective_width(ends) == pytest.approx(4.133 * 0.002, rel=0.02)


def test_the_crossover_model_is_recovered_from_its_own_open_loop():
    t = np.arange(0, 80.0, 1e-3)
    frequencies = np.array([2, 3, 5, 7, 11, 17, 27, 41, 63, 97]) / 40.0
    wc, tau = 4.0, 0.2
    w = 2 * math.pi * frequencies
    loop = wc * np.exp(-1j * w * tau) / (1j * w)
    # signals with that loop: e a sum of sines, y its image through the loop
    e = sum(np.sin(wk * t + k) for k, wk in enumerate(w))
    y = sum(
        abs(gain) * np.sin(wk * t + k + np.angle(gain))
        for k, (wk, gain) in enumerate(zip(w, loop, strict=True))
    )
    measured = analysis.describing_function(t, e, y, frequencies)
    assert np.allclose(measured, loop, rtol=1e-6)
    figures = analysis.crossover(frequencies, measured)
    assert figures["tau_s"] == pytest.approx(tau, rel=1e-6)
    assert figures["crossover_rad_s"] == pytest.approx(wc, rel=0.05)
    assert figures["phase_margin_deg"] == pytest.approx(90 - math.degrees(wc * tau), abs=3)
    # a lowest frequency whose phase came out on the other side of -180 deg (as a
    # measured one can, where the loop's gain is high and the error small): the branch
    # is the crossover's, so the margin and the delay are still the model's
    shifted = measured.copy()
    shifted[0] = abs(shifted[0]) * np.exp(1j * math.radians(142.0))
    again = analysis.crossover(frequencies, shifted)
    assert again["phase_margin_deg"] == pytest.approx(figures["phase_margin_deg"])
    assert again["tau_s"] == pytest.approx(tau, rel=0.02)
    assert -360.0 < again["phase_deg"][-1] <= 0.0


def test_tremor_finds_the_peak_its_band_rms_and_the_slow_share():
    rate = 1000.0
    t = np.arange(0, 30.0, 1 / rate)
    rng = np.random.default_rng(1)
    slow = 1e-3 * np.sin(2 * math.pi * 0.5 * t)
    shake = 50e-6 * math.sqrt(2) * np.sin(2 * math.pi * 9.0 * t)  # 50 um RMS at 9 Hz
    figures = analysis.tremor(slow + shake + 1e-7 * rng.normal(size=t.size), rate)
    assert figures["peak_hz"] == pytest.approx(9.0, abs=0.5)
    assert figures["rms"] == pytest.approx(50e-6, rel=0.05)
    assert figures["voluntary_share"] > 0.99  # 1 mm at 0.5 Hz against 50 um
    both = analysis.tremor(np.stack([shake, shake], axis=1), rate)
    assert both["rms"] == pytest.approx(math.sqrt(2) * 50e-6, rel=0.05)


def test_onset_finds_a_known_delay():
    t = np.arange(0, 1.0, 1e-3)
    delay = 0.22
    move = np.where(t > delay, 0.1 * (1 - np.exp(-(t - delay) / 0.05)), 0.0)
    assert analysis.onset(t, move, 0.0) == pytest.approx(delay, abs=0.005)
    assert analysis.onset(t, -move, 0.0) != pytest.approx(delay, abs=0.005)  # away: no
    assert math.isnan(analysis.onset(t, np.zeros_like(t), 0.0))


def test_stiffness_recovers_a_known_ellipse():
    angle = math.radians(30)
    rotation = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    k = rotation @ np.diag([800.0, 200.0]) @ rotation.T
    dx = 0.002 * np.array([[math.cos(a), math.sin(a)] for a in np.arange(8) * math.pi / 4])
    figures = analysis.stiffness(dx, -dx @ k.T)
    assert figures["major_N_m"] == pytest.approx(800) and figures["minor_N_m"] == pytest.approx(200)
    assert figures["orientation_deg"] == pytest.approx(30)
    assert figures["ratio"] == pytest.approx(4) and figures["magnitude_N_m"] == pytest.approx(400)


def test_reproduce_human_on_a_short_config_reports_every_figure(tmp_path):
    from teleop_gym.core.config import load_yaml
    from teleop_gym.core.resources import config_dir
    from teleop_gym.papers.human_study import JUDGED, run_human

    spec = load_yaml(config_dir() / "paper" / "human.yaml")
    e = spec["experiments"]
    e["presets"] = ["default", "expert"]
    e["variants"] = {"default+fixes": e["variants"]["default+fixes"]}  # the short run's
    e["hold"] = {"seconds": 10.0, "settle": 2.0}
    e["reaches"].update(seconds=120.0, stations=6)
    e["tracking"].update(period=20.0, periods=1, run_in=5.0, harmonics=[2, 3, 5, 7, 11, 17, 27])
    result = run_human("human", spec, tmp_path)
    assert (tmp_path / "metrics.json").is_file()
    assert set(result["presets"]) == {"default", "expert", *e["variants"]}
    for preset in ("default", "expert"):
        m = result["presets"][preset]
        assert [row["figure"] for row in m["judged"]] == [name for _, name in JUDGED]
        # the arm's stiffness option is what the perturbations measure
        assert m["stiffness"]["magnitude_N_m"] == pytest.approx(
            {"default": 300.0, "expert": 500.0}[preset], rel=0.02
        )
        assert m["reaches"]["trips"] >= 5 and len(m["reaches"]["conditions"]) >= 3
        assert np.isfinite(m["tracking"]["tau_s"]) and m["hold"]["hold"]["reason"] == "ok"
        assert all(isinstance(row["in_range"], bool) for row in m["judged"])
    # the expert's tremor option is half the default's: so is its force in the band
    # while it follows the contour (the hold's own resonance aside)
    presets = result["presets"]
    moving = {p: presets[p]["hold"]["moving"]["force_tremor_rms_N"] for p in presets}
    assert moving["expert"] < moving["default"]
    # the fixes: the variant with goal_reaction reacts as people do, the current human
    # at once; its arm's ellipse is the option's (3 to 1, toward +y, the same size)
    low, high = e["published"]["reaction_time_s"]["range"]
    assert presets["default"]["reaches"]["reaction_time_s"] < 0.1
    fixed = presets["default+fixes"]
    assert low <= fixed["reaches"]["reaction_time_s"] <= high
    assert presets["default"]["stiffness"]["ratio"] < 1.1
    assert fixed["stiffness"]["ratio"] == pytest.approx(3.0, rel=0.03)
    assert fixed["stiffness"]["orientation_deg"] == pytest.approx(90.0, abs=2.0)
    assert fixed["stiffness"]["magnitude_N_m"] == pytest.approx(300.0, rel=0.02)
    low, high = e["published"]["stiffness_ratio"]["range"]
    assert low <= fixed["stiffness"]["ratio"] <= high
    # timed from the movement's onset, each condition's time is the goal-timed one less
    # that condition's reactions: shorter by about the reaction time for the human that
    # reacts, by under 0.1 s for the one that moves at once
    for name, most in (("default", 0.1), ("default+fixes", 0.35)):
        reaches = presets[name]["reaches"]
        for c in reaches["conditions"]:
            assert 0.0 < c["mt_s"] - c["mt_onset_s"] < most, (name, c)
        assert reaches["from_onset"]["throughput_bits_s"] > reaches["throughput_bits_s"]
    gap = [c["mt_s"] - c["mt_onset_s"] for c in fixed["reaches"]["conditions"]]
    assert np.mean(gap) == pytest.approx(fixed["reaches"]["reaction_time_s"], abs=0.06)
    # shown each width (goal_width, a block of trips each), the fixed human's endpoints
    # spread with the width, as people's do; a preset's, aiming at a point, do not
    assert fixed["reaches"]["widths_shown"] and not presets["default"]["reaches"]["widths_shown"]

    def spread(name, width):
        rows = presets[name]["reaches"]["conditions"]
        return np.mean([c["effective_width_m"] for c in rows if c["width_m"] == width])

    assert spread("default+fixes", 0.1) > 4 * spread("default+fixes", 0.01)
    assert spread("default", 0.1) < 2 * spread("default", 0.01)


@pytest.mark.slow
def test_docs_human_table_is_what_reproduce_human_writes(tmp_path):
    """docs/human.md's "model against published" table is the command's table.md."""
    from pathlib import Path

    from teleop_gym.papers.reproduce import reproduce

    metrics = reproduce("human", tmp_path)
    written = (tmp_path / "human" / "table.md").read_text()
    page = (Path(__file__).parent.parent / "docs" / "human.md").read_text()
    assert written in page
    # the fixed human (the variants): the default within every published range, each
    # other preset out only where its own trait puts it (docs/human.md, "What is out
    # of range"): the novice's noise, the expert's light tremor and stiff arm, the
    # enhanced tremor, the fatigued arm's slow reaches, the distracted one's wander
    expected = {
        "default+fixes": [],
        "novice+fixes": ["throughput_bits_s", "fitts_r2"],
        "expert+fixes": ["tremor_rms_moving_um", "crossover_rad_s"],
        "tremor+fixes": ["tremor_rms_hold_um", "fitts_r2"],
        "fatigued+fixes": ["throughput_bits_s"],
        "distracted+fixes": ["tremor_peak_hz"],
    }
    assert set(expected) == {p + "+fixes" for p in metrics["presets"] if "+" not in p}
    for variant, figures in expected.items():
        out = [r["figure"] for r in metrics["presets"][variant]["judged"] if not r["in_range"]]
        assert out == figures, (variant, out)


def test_a_wrong_key_in_the_study_config_is_refused_by_name(tmp_path):
    from teleop_gym.core.config import ConfigError, load_yaml
    from teleop_gym.core.resources import config_dir
    from teleop_gym.papers.human_study import run_human

    spec = load_yaml(config_dir() / "paper" / "human.yaml")
    spec["experiments"]["hold"]["secnds"] = 3.0
    with pytest.raises(ConfigError, match=r"experiments.hold: unknown key\(s\) \['secnds'\]"):
        run_human("human", spec, tmp_path)
    spec = load_yaml(config_dir() / "paper" / "human.yaml")
    del spec["experiments"]["published"]["tau_s"]
    with pytest.raises(ConfigError, match="experiments.published names"):
        run_human("human", spec, tmp_path)
    assert not (tmp_path / "metrics.json").exists()


@pytest.mark.parametrize("signal_delay", [0.0, 0.4])
def test_the_reaction_time_comes_first_and_the_signal_keeps_its_length(signal_delay):
    """goal_reaction r: a new goal's hold ends r (and a late signaller's delay) after it
    is drawn, and the signal that follows lasts goal_release, as without r."""
    import gymnasium as gym

    from teleop_gym.operators.base import intent_holder
    from teleop_gym.operators.human_kernel import S_PAUSE_UNTIL, S_SIGNAL_UNTIL

    human = {"goal_reaction": 0.2, "signal_delay": signal_delay, "goal_release": 0.6}
    env = gym.make(
        "TeleopGym/AssistedGoal-v1", config={"operator": {"human": human}, "human_presets": []}
    ).unwrapped
    env.reset(seed=1)
    op = intent_holder(env.sim.operator)
    for _ in range(3):
        env.step(np.zeros(4, np.float32))
    (drawn, kind), *_ = op.events
    assert kind.startswith("goal ")
    assert op.state[S_PAUSE_UNTIL] == pytest.approx(drawn + 0.2 + signal_delay)
    assert op.state[S_SIGNAL_UNTIL] - op.state[S_PAUSE_UNTIL] == pytest.approx(0.6)


def test_a_moving_target_is_seen_through_the_perception_delay():
    """show_contour: the human acts on the contour it was shown its perception delay
    ago (the tracking experiment's display), not on the one shown now."""
    import gymnasium as gym

    from teleop_gym.operators.base import intent_holder

    env = gym.make(
        "TeleopGym/AssistedIntent-v1",
        config={"human_presets": [], "operator": {"human": {"delay": 0.1}}},
    ).unwrapped
    env.reset(seed=2)
    human = intent_holder(env.sim.operator)
    before = human._contour.copy()
    moved = before.copy()
    moved[2:4] += 0.05  # the radius
    human.show_contour(moved, env.sim.t)
    shown_at, seen = env.sim.t, []
    for _ in range(8):  # 20 ms steps
        env.step(np.zeros(4, np.float32))
        seen.append((env.sim.t - shown_at, np.array_equal(human._contour, moved)))
    assert all(now == (age > 0.1 + 0.02 - 1e-9) for age, now in seen[:-1]), seen
    assert seen[-1][1] and not np.array_equal(human._contour, before)
    with pytest.raises(ValueError, match="shape"):
        human.show_contour(moved[:3], env.sim.t)


def test_humans_drawn_from_a_population_are_measured_and_summarised(tmp_path):
    """configs/paper/human-population.yaml: human.yaml's experiments (its ``base``) on
    humans drawn from each population, each with its own physiology and the fixes."""
    from teleop_gym.operators.population import load_population
    from teleop_gym.papers.human_population import DRAWN_OPTIONS
    from teleop_gym.papers.human_study import JUDGED, run_human
    from teleop_gym.papers.reproduce import load_reproduction

    _, spec = load_reproduction("human-population")
    e = spec["experiments"]
    assert e["base"] == "human" and "published" not in e  # taken from human.yaml
    for draw in e["draws"]:
        draw["count"] = 1
    # a short run: a section given here replaces the base's whole
    b = load_reproduction("human")[1]["experiments"]
    e["hold"] = {"seconds": 10.0, "settle": 2.0}
    e["reaches"] = {**b["reaches"], "seconds": 120.0, "stations": 6}
    short = {"period": 20.0, "periods": 1, "run_in": 5.0, "harmonics": [2, 3, 5, 7, 11, 17, 27]}
    e["tracking"] = {**b["tracking"], **short}
    result = run_human("human-population", spec, tmp_path)
    assert set(result["presets"]) == {"default"}  # the base's variants replaced by none
    humans = result["draws"]["humans"]
    assert set(humans) == {"train 0", "heldout 0"}
    for label, human in humans.items():
        population = load_population(human["population"])
        kind = next(t for t in population.types if t.name == human["type"])
        options = human["human"]
        drawn = [key for key in DRAWN_OPTIONS if key in kind.ranges]
        assert len(drawn) == 7  # version 1 draws the physiology, not the arm's ellipse
        for key in drawn:  # its own draw, within its type's range
            low, high = kind.ranges[key]
            assert low <= options[key] <= high, (label, key)
        assert options["goal_reaction"] == max(options["delay"], 0.15)
        assert options["stiffness_ratio"] == 3.0 and options["goal_approach"] == 0.216
        assert [row["figure"] for row in human["judged"]] == [name for _, name in JUDGED]
        # the fixes act: a reaction time and an elongated arm, as measured
        rows = {row["figure"]: row["value"] for row in human["judged"]}
        assert rows["reaction_time_s"] > 0.15 and rows["stiffness_ratio"] > 2.5
        # the fit timed from each trip's onset is kept beside the judged one: with the
        # reaction left out of the time, a higher throughput
        assert human["from_onset"]["throughput_bits_s"] > rows["throughput_bits_s"]
    summary = result["draws"]["summary"]
    assert {p: s["humans"] for p, s in summary.items()} == {"train": 1, "heldout": 1}
    for population, row in summary.items():
        onset = row["from_onset_throughput_bits_s"]
        value = humans[f"{population} 0"]["from_onset"]["throughput_bits_s"]
        assert onset["humans"] == 1 and onset["median"] == value
        assert onset["in_range"] + onset["above"] + onset["below"] == 1
        assert onset["above"] == int(value > 4.9) and onset["below"] == int(value < 3.7)
    written = (tmp_path / "draws.md").read_text()
    assert "| throughput_bits_s | 3.7-4.9 |" in written and "heldout: in range" in written


@pytest.mark.parametrize(
    "change, message",
    [
        ({"base": "nothing"}, r"experiments\.base = 'nothing'"),
        ({"draws": [{"population": "crowd", "count": 1, "seed": 0}]}, r"population = 'crowd'"),
        ({"draws": [{"population": "train", "count": 0, "seed": 0}]}, r"count = 0"),
        ({"draws": [{"population": "train", "count": 1, "seed": 0, "size": 2}]}, r"\['size'\]"),
        ({"draws": [{"population": "train", "count": 1, "seed": 0.5}]}, r"seed = 0\.5"),
        (
            {"draws": [{"population": "train", "count": 1, "seed": 0, "reaction_floor": "x"}]},
            r"reaction_floor = 'x'",
        ),
    ],
)
def test_a_bad_base_or_draw_is_refused_by_name(tmp_path, change, message):
    from teleop_gym.core.config import ConfigError
    from teleop_gym.papers.human_study import run_human
    from teleop_gym.papers.reproduce import load_reproduction

    _, spec = load_reproduction("human-population")
    spec["experiments"].update(change)
    with pytest.raises(ConfigError, match=message):
        run_human("human-population", spec, tmp_path)
