"""The operator interface: at each agent step, a hand force from what the hand feels."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class OperatorView:
    """What an operator perceives at an agent step (the master is in their hand)."""

    t: float  # [s]
    dt: float  # [s] the agent period: the force is held over it
    xm: np.ndarray  # master end effector [m]
    xm_dot: np.ndarray  # [m/s]
    felt_force: np.ndarray  # the environment force the master reflects [N]
    task: object  # the task (contour, pace, direction)


class Operator:
    """Supplies F_H; ``reset`` receives the episode's random generator."""

    name = "operator"

    def reset(self, rng: np.random.Generator, task) -> None:
        self.rng = rng

    def force(self, view: OperatorView) -> np.ndarray:
        raise NotImplementedError


OPERATORS: dict[str, type[Operator]] = {}


def register_operator(cls):
    OPERATORS[cls.name] = cls
    return cls


def make_operator(name: str, **options) -> Operator:
    """Operator by name; an unknown name lists the known ones."""
    if name not in OPERATORS:
        raise ValueError(f"unknown operator {name!r}; known operators: {sorted(OPERATORS)}")
    return OPERATORS[name](**options)
