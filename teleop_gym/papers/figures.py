"""Figures of the papers' kind, from run logs (matplotlib, imported lazily).

Every function takes run results and a path and writes one PNG: the desired path
in the plane ([TMDB] Figs. 1, 2, 9), signals over time in one panel per axis
(Figs. 3-8, 10-16), and the joint errors and torques of [ZAS] Figs. 2-3.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> None:
    """Write atomically: a temporary file in the same folder, then a rename."""
    path = Path(path)
    handle, tmp = tempfile.mkstemp(suffix=".png", dir=path.parent)
    os.close(handle)
    os.chmod(tmp, 0o644)  # mkstemp makes it private; a figure is for everyone
    try:
        fig.savefig(tmp, dpi=110)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    fig.clf()
    _pyplot().close(fig)


def path_figure(
    runs: list[tuple[str, object]], title: str, path: Path, limit: float = 2.0, contour=None
) -> None:
    """Desired end-effector path xi_d in the plane, start and end points marked."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5.6, 5.6))
    if contour is not None:
        pts = contour.points()
        ax.plot(pts[:, 0], pts[:, 1], color="0.8", lw=4, label="task contour", zorder=0)
    for label, result in runs:
        xi = result.pair("xid")
        (line,) = ax.plot(xi[:, 0], xi[:, 1], lw=1.2, label=label)
        ax.plot(*xi[0], "o", color=line.get_color(), ms=7)
        ax.plot(*xi[-1], "s", color=line.get_color(), ms=7)
        ax.annotate("start", xi[0], textcoords="offset points", xytext=(6, 6), fontsize=8)
        ending = "end" if result.reason == "ok" else f"{result.reason}, t = {result.t_end:.2f} s"
        ax.annotate(ending, xi[-1], textcoords="offset points", xytext=(6, -12), fontsize=8)
    ax.set_xlim(-limit, limit)
    ax.set_ylim(-limit, limit)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    _save(fig, path)


def time_figure(
    result, columns: list[str], labels: list[str], unit: str, title: str, path: Path
) -> None:
    """One panel per column over time, as the papers plot vector signals."""
    plt = _pyplot()
    fig, axes = plt.subplots(
        len(columns), 1, figsize=(6.4, 1.9 * len(columns) + 0.8), sharex=True, squeeze=False
    )
    t = result.t
    for ax, column, label in zip(axes[:, 0], columns, labels, strict=True):
        ax.plot(t, result[column], lw=0.9)
        ax.set_ylabel(f"{label} [{unit}]")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    if result.reason != "ok":
        # the last ticks before a stop can dwarf the run: scale to the first 98 %
        keep = max(2, int(0.98 * len(t)))
        for ax, column in zip(axes[:, 0], columns, strict=True):
            head = result[column][:keep]
            low, high = float(head.min()), float(head.max())
            pad = 0.15 * (high - low) + 1e-9
            ax.set_ylim(low - pad, high + pad)
            ax.axvline(result.t_end, color="r", ls="--", lw=0.8)
        axes[0, 0].text(
            result.t_end,
            axes[0, 0].get_ylim()[1],
            f"stopped: {result.reason} (axes scaled to the first 98 %) ",
            color="r",
            fontsize=8,
            va="top",
            ha="right",
        )
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    _save(fig, path)


def tracking_figure(runs: list[tuple[str, np.ndarray]], kind: str, title: str, path: Path) -> None:
    """[ZAS] Fig. 2 (kind ``error``: q - q_d [deg]) or Fig. 3 (``torque`` [N m])."""
    plt = _pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(6.4, 4.8), sharex=True)
    for label, log in runs:
        t = log[:, 0]
        for joint, ax in enumerate(axes):
            if kind == "error":
                values = np.degrees(log[:, 1 + joint] - log[:, 3 + joint])
            else:
                values = log[:, 5 + joint]
            ax.plot(t, values, lw=0.9, label=label)
    unit = "deg" if kind == "error" else "N m"
    symbol = "q~" if kind == "error" else "tau"
    for joint, ax in enumerate(axes):
        ax.set_ylabel(f"{symbol}_{joint + 1} [{unit}]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    _save(fig, path)
