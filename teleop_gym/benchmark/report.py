"""A suite's summary (``summary.csv``, ``summary.md``) and plots from its rows.

A *cell* is a group, env id, controller, assist, operator and world; its seeds are
its samples. Each metric's mean and the half-width of its 95% confidence interval
(Student's t over the seeds) are reported; a cell of one seed has no interval.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from teleop_gym.benchmark.suites import AXES
from teleop_gym.learning.evaluation import mean_ci
from teleop_gym.papers.reproduce import write_atomic

CELL_FIELDS = ("suite", "group", "env_id", *AXES)
METRICS = (  # (metric, factor to the unit shown, unit, digits)
    ("score", 1.0, "", 1),
    ("return", 1.0, "", 0),
    ("normalised", 1.0, "", 1),  # the assist ids' normalised score (docs/scoring.md)
    ("contour_error_rms_m", 1e3, "mm", 2),
    ("coordination_error_rms_m", 1e3, "mm", 3),
    ("pace_fraction", 1.0, "", 3),
    ("effort_per_second_N2", 1.0, "N^2", 2),
)


def cells(rows: list[dict]) -> dict[tuple, list[dict]]:
    """Rows grouped by cell, in the order of their first row."""
    out: dict[tuple, list[dict]] = {}
    for row in rows:
        out.setdefault(tuple(row[f] for f in CELL_FIELDS), []).append(row)
    return out


def summary(rows: list[dict]) -> list[dict]:
    """One entry per cell: its labels, the episode count, each metric's mean and CI,
    the failure rate."""
    table = []
    for key, members in cells(rows).items():
        entry = dict(zip(CELL_FIELDS, key, strict=True))
        entry["episodes"] = len(members)
        for metric, factor, _unit, _digits in METRICS:
            values = [r[metric] for r in members if r.get(metric) is not None]
            mean, ci = mean_ci(factor * np.asarray(values, dtype=float))
            entry[metric] = mean
            entry[f"{metric}_ci95"] = ci
        failed = [r["termination_reason"] != "time_limit" for r in members]
        entry["failure_rate"] = float(np.mean(failed))
        table.append(entry)
    return ranked(table)


def ranked(table: list[dict]) -> list[dict]:
    """The cells in the order of their suite, group and id; within those, by the
    normalised score where the cells have references (the assist ids' scale: the
    generic score grades contour following, not the assist), best first."""
    blocks = list(dict.fromkeys((e["suite"], e["group"], e["env_id"]) for e in table))

    def key(entry):
        value = entry.get("normalised")
        known = value is not None and np.isfinite(value)
        return (
            blocks.index((entry["suite"], entry["group"], entry["env_id"])),
            0 if known else 1,
            -value if known else 0.0,
        )

    return sorted(table, key=key)


def _number(value, digits: int) -> str:
    return "" if value is None or not np.isfinite(value) else f"{value:.{digits}f}"


def _cell(value):
    return f"{value:.6g}" if isinstance(value, float) else value


def summary_csv(table: list[dict]) -> str:
    stream = io.StringIO()
    if table:
        writer = csv.DictWriter(stream, fieldnames=list(table[0]), lineterminator="\n")
        writer.writeheader()
        for entry in table:
            writer.writerow({k: _cell(v) for k, v in entry.items()})
    return stream.getvalue()


def summary_markdown(name: str, table: list[dict]) -> str:
    head = ["group", *AXES, "n"]
    for metric, _factor, unit, _digits in METRICS:
        label = metric.replace("_m", "").replace("_N2", "")
        head.append(label + (f" [{unit}]" if unit else ""))
    head.append("failures")
    lines = [f"## Suite `{name}`: mean +- 95% CI over the seeds", ""]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for entry in table:
        cellv = [entry["group"], *(str(entry[a]) for a in AXES), str(entry["episodes"])]
        for metric, _factor, _unit, digits in METRICS:
            mean, ci = entry[metric], entry[f"{metric}_ci95"]
            text = _number(mean, digits)
            if np.isfinite(ci):
                text += f" +- {_number(ci, digits)}"
            cellv.append(text)
        cellv.append(f"{entry['failure_rate']:.0%}")
        lines.append("| " + " | ".join(cellv) + " |")
    return "\n".join(lines) + "\n"


def pivot_markdown(rows: list[dict], metric: str = "score", digits: int = 1) -> str:
    """A compact view per group: ``metric`` per operator (rows) and controller x assist
    (columns), mean +- 95% CI over every world and seed of the cell."""
    parts = []
    for group in dict.fromkeys(r["group"] for r in rows):
        members = [r for r in rows if r["group"] == group]
        columns = list(dict.fromkeys((r["controller"], r["assist"]) for r in members))
        operators = list(dict.fromkeys(r["operator"] for r in members))
        head = ["operator", *(f"{c} / {a}" for c, a in columns)]
        lines = [
            f"### {group}: {metric} per operator, controller / assist (over worlds and seeds)",
            "",
            "| " + " | ".join(head) + " |",
            "|" + "---|" * len(head),
        ]
        for operator in operators:
            cellv = [str(operator)]
            for controller, assist in columns:
                values = [
                    r[metric]
                    for r in members
                    if (r["operator"], r["controller"], r["assist"])
                    == (operator, controller, assist)
                    and r.get(metric) is not None
                ]
                mean, ci = mean_ci(values)
                text = _number(mean, digits) if values else ""
                if values and np.isfinite(ci):
                    text += f" +- {_number(ci, digits)}"
                cellv.append(text)
            lines.append("| " + " | ".join(cellv) + " |")
        parts.append("\n".join(lines) + "\n")
    return "\n".join(parts)


def write_reports(name: str, rows: list[dict], out: Path, plots: bool = True) -> str:
    table = summary(rows)
    write_atomic(out / "summary.csv", summary_csv(table))
    normalised = any(r.get("normalised") is not None for r in rows)
    pivots = pivot_markdown(rows, "normalised") + "\n" if normalised else ""
    text = summary_markdown(name, table) + "\n" + pivots + pivot_markdown(rows)
    write_atomic(out / "summary.md", text)
    if plots and rows:
        from teleop_gym.benchmark import plots as figures

        figures.bench_score_figure(rows, out / "score_by_controller_assist.png", name)
        figures.bench_error_figure(rows, out / "contour_error_distribution.png", name)
    return text
