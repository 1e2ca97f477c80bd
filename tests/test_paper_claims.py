"""The papers' claims in numbers, on the reproduction runs (docs/model.md 7)."""

import csv
import json

import numpy as np
import pytest

from teleop_gym.core.config import merge
from teleop_gym.papers.reproduce import (
    TRAJECTORY_COLUMNS,
    UMIF_COLUMNS,
    load_reproduction,
    reproduce,
)
from teleop_gym.simulation.build import resolve_config

pytestmark = pytest.mark.paper


def _run(name, override=None):
    from teleop_gym.simulation.build import build

    _, spec = load_reproduction(name)
    config = merge(resolve_config(spec["simulation"]), override or {})
    return build(config, warn=False).run(config["episode_length"])


def _window(result, start, stop):
    return (result.t >= start) & (result.t <= stop)


@pytest.fixture(scope="module")
def mif():
    return _run("mif")


def test_mif_with_assist_keeps_errors_below_1e_3_over_5_12_s_and_bounds_the_slip(mif):
    assert mif.reason == "ok"
    w = _window(mif, 5, 12)
    assert np.linalg.norm(mif.pair("e11")[w], axis=1).max() < 1e-3
    assert np.linalg.norm(mif.pair("e12")[w], axis=1).max() < 1e-3
    late = _window(mif, 12, 20)
    slip = np.linalg.norm(mif.pair("e11")[late], axis=1).max()
    assert 1e-3 < slip < 0.05  # docs/model.md 7: the slip near 14 s peaks at about 0.02 m
    assert np.linalg.norm(mif.pair("T1"), axis=1)[_window(mif, 5, 20)].max() < 25.0


def test_mif_without_assist_keeps_the_passivity_integral_bounded_below():
    result = _run("mif-noassist")
    assert result.reason == "ok"
    assert result["P"].min() > -1e-6


def test_umif_observer_error_stays_under_2_n_with_the_assist_on():
    for name in ("umif", "umif-reflect"):
        result = _run(name)
        assert result.reason == "ok", name
        fhat = result.columns(*UMIF_COLUMNS)
        fbar = result.columns(*(f"Fbar_{i}" for i in range(1, 5)))
        error = np.linalg.norm(fhat - fbar, axis=1)[_window(result, 10, 20)]
        assert error.max() < 2.0, name


def test_umif_without_assist_reports_the_workspace_boundary_near_3_s():
    result = _run("umif-noassist")
    assert result.reason == "workspace_boundary"
    assert 2.0 < result.t_end < 4.0
    assert np.all(np.isfinite(result.log))


def test_spsd_reproduction_beats_sk01_and_never_saturates(tmp_path):
    metrics = reproduce("spsd", tmp_path)
    spsd, sk01 = metrics["controllers"]["spsd"], metrics["controllers"]["sk01"]
    assert not spsd["reached_torque_bounds"]
    assert np.all(
        np.asarray(sk01["rms_error_10_20_rad"]) >= 5 * np.asarray(spsd["rms_error_10_20_rad"])
    )
    assert all(c.startswith("[ok]") for c in spsd["conditions"])
    for name in ("spsd.csv", "sk01.csv"):
        with open(tmp_path / "spsd" / name) as f:
            assert next(csv.reader(f)) == ["t", "q1", "q2", "qd1", "qd2", "tau1", "tau2"]


def test_reproduce_writes_metrics_trajectory_and_figures(tmp_path):
    reproduce("umif-noassist", tmp_path)
    folder = tmp_path / "umif-noassist"
    metrics = json.loads((folder / "metrics.json").read_text())
    assert metrics["main"]["reason"] == "workspace_boundary"
    assert 2.0 < metrics["main"]["t_end_s"] < 4.0
    with open(folder / "trajectory.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0] == list(TRAJECTORY_COLUMNS) + list(UMIF_COLUMNS)
    assert len(rows) - 1 == round(metrics["main"]["t_end_s"] / 1e-3)
    for name in metrics["figures"]:
        assert (folder / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_halving_the_tick_moves_the_mif_run_as_spec_7_reports():
    """docs/model.md 7: halving the tick moves xm by 1.4e-3 m at 5 s (the target drifts
    with F_E)."""
    from teleop_gym.simulation.build import build

    a = build({"episode_length": 5.0}, warn=False).run(5.0)
    b = build(
        {"episode_length": 5.0, "dt_control": 5e-4, "target_system": {"max_substep": 5e-5}},
        warn=False,
    ).run(5.0)
    same_times = b.pair("xm")[::2]  # b's ticks at a's instants
    assert np.allclose(b.t[::2], a.t)
    moved = np.linalg.norm(a.pair("xm")[-1] - same_times[-1])
    assert 0.7e-3 < moved < 3e-3


def test_without_matplotlib_a_reproduction_writes_its_metrics_and_says_so(
    tmp_path, monkeypatch, capsys
):
    """A wheel without the plot extra: metrics and CSV written, no figure, one hint."""
    import teleop_gym.papers.reproduce as reproduction
    from teleop_gym.app.cli import main

    monkeypatch.setattr(reproduction, "figures_possible", lambda: False)
    assert main(["reproduce", "umif-noassist", "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert "figures skipped" in err and "pip install 'teleop_gym[plot]'" in err
    folder = tmp_path / "umif-noassist"
    metrics = json.loads((folder / "metrics.json").read_text())
    assert metrics["figures"] == [] and "teleop_gym[plot]" in metrics["figures_skipped"]
    assert (folder / "trajectory.csv").stat().st_size > 0
    assert not list(folder.glob("*.png"))
