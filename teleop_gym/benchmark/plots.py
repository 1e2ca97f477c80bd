"""The benchmark's figures (matplotlib, imported lazily): a suite's score per
controller and assist, and the distribution of its contour errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from teleop_gym.papers.figures import _pyplot, _save


def _ordered(values) -> list:
    seen: list = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def bench_score_figure(rows: list[dict], path: Path, suite: str) -> None:
    """A suite's score per controller (groups of bars) and assist (bars), mean and 95%
    CI over every operator, world and seed of the cell."""
    from teleop_gym.learning.evaluation import mean_ci

    plt = _pyplot()
    controllers = _ordered(r["controller"] for r in rows)
    assists = _ordered(r["assist"] for r in rows)
    wide = max(6.4, 0.8 * len(controllers) * max(1, len(assists)))
    fig, ax = plt.subplots(figsize=(wide, 4.2))
    width = 0.8 / max(len(assists), 1)
    for j, assist in enumerate(assists):
        means, errors = [], []
        for controller in controllers:
            scores = [
                r["score"] for r in rows if r["controller"] == controller and r["assist"] == assist
            ]
            mean, ci = mean_ci(scores) if scores else (np.nan, np.nan)
            means.append(mean)
            errors.append(0.0 if not np.isfinite(ci) else ci)
        x = np.arange(len(controllers)) + (j - (len(assists) - 1) / 2) * width
        ax.bar(x, means, width, yerr=errors, capsize=3, label=str(assist))
    ax.set_xticks(np.arange(len(controllers)), [str(c) for c in controllers])
    ax.set_ylabel("score (0-100)")
    ax.set_ylim(0, 100)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(title="assist", fontsize=8, ncol=min(4, len(assists)))
    ax.set_title(f"suite {suite}: score per controller and assist (mean, 95% CI)", fontsize=10)
    fig.tight_layout()
    _save(fig, path)


def bench_error_figure(rows: list[dict], path: Path, suite: str) -> None:
    """Distributions of the contour error RMS per operator (one box per assist), one
    panel per controller, on a log scale."""
    plt = _pyplot()
    from matplotlib import ticker

    controllers = _ordered(r["controller"] for r in rows)
    operators = _ordered(r["operator"] for r in rows)
    assists = _ordered(r["assist"] for r in rows)
    fig, axes = plt.subplots(
        len(controllers),
        1,
        figsize=(min(14.0, max(6.4, 0.9 * len(operators) * len(assists))), 2.6 * len(controllers)),
        squeeze=False,
    )
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    width = 0.8 / max(len(assists), 1)
    for ax, controller in zip(axes[:, 0], controllers, strict=True):
        for j, assist in enumerate(assists):
            data, positions = [], []
            for i, operator in enumerate(operators):
                values = [
                    1e3 * r["contour_error_rms_m"]
                    for r in rows
                    if (r["controller"], r["assist"], r["operator"])
                    == (controller, assist, operator)
                    and r.get("contour_error_rms_m")
                ]
                if values:
                    data.append(values)
                    positions.append(i + (j - (len(assists) - 1) / 2) * width)
            if data:
                parts = ax.boxplot(data, positions=positions, widths=0.9 * width, patch_artist=True)
                for box in parts["boxes"]:
                    box.set_facecolor(colors[j % len(colors)])
                ax.plot([], [], "s", color=colors[j % len(colors)], label=str(assist))
        ax.set_yscale("log")
        ax.yaxis.set_major_locator(ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
        ax.yaxis.set_major_formatter(ticker.FormatStrFormatter("%g"))
        ax.yaxis.set_minor_formatter(ticker.NullFormatter())
        ax.set_xticks(np.arange(len(operators)), [str(o) for o in operators], fontsize=8)
        ax.set_ylabel(f"{controller}\ncontour RMS [mm]")
        ax.grid(axis="y", alpha=0.3, which="both")
    axes[0, 0].legend(title="assist", fontsize=8, ncol=min(4, len(assists)))
    axes[0, 0].set_title(f"suite {suite}: contour error per operator and assist", fontsize=10)
    fig.tight_layout()
    _save(fig, path)
