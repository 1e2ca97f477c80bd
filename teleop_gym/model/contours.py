"""Closed contours given implicitly by f(p) = 0 (docs/model.md 3a).

All shapes are one family, the superellipse about a centre c with half-axes a, b
and exponent n >= 2:

    f(p) = a b ( |dx / a|^n + |dy / b|^n - 1 ),   d = p - c          [m^2]

n = 2 is the ellipse, a = b = r with n = 2 is the paper circle
``f = px^2 + py^2 - r_o^2`` of [TMDB] (188) exactly, and n = 4 a rounded
rectangle.  The factor a b keeps the circle's scaling, so the field parameters of
the paper (``eps`` in m^3, ``mu`` in 1/m) mean the same for every shape.
Kernels take the vector ``[cx, cy, a, b, n]``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from teleop_gym.core.jit import kernel


@kernel(inline=True)
def contour_value_xy(contour, px, py):
    """f at (px, py) [m^2]."""
    a, b, n = contour[2], contour[3], contour[4]
    u = abs((px - contour[0]) / a)
    v = abs((py - contour[1]) / b)
    return a * b * (u**n + v**n - 1.0)


@kernel(inline=True)
def contour_gradient_xy(contour, px, py):
    """grad f at (px, py) as a pair [m].

    For the ellipse (n = 2) ``|d| ** (n - 1)`` is ``|d|``: C's ``pow(x, 1)`` is x
    exactly, so the branch gives the same bits without the two calls (about 30 ns
    each, of the 165 ns of a field velocity; tests/test_contours.py checks the bits).
    The value's ``|d| ** 2`` keeps ``pow``: ``d * d`` differs from it in the last bit
    for some d (docs/reports/2026-12-24-goal-step.md)."""
    a, b, n = contour[2], contour[3], contour[4]
    dx = (px - contour[0]) / a
    dy = (py - contour[1]) / b
    ex = abs(dx) if n == 2.0 else abs(dx) ** (n - 1.0)
    ey = abs(dy) if n == 2.0 else abs(dy) ** (n - 1.0)
    return a * b * n * ex * np.sign(dx) / a, a * b * n * ey * np.sign(dy) / b


@kernel
def contour_value(contour, p):
    """f(p) [m^2]."""
    return contour_value_xy(contour, p[0], p[1])


@kernel
def contour_gradient(contour, p):
    """grad f(p) [m]."""
    g = np.empty(2)
    g[0], g[1] = contour_gradient_xy(contour, p[0], p[1])
    return g


@kernel
def contour_hessian(contour, p):
    """Hessian of f(p) [1] (diagonal for this family)."""
    a, b, n = contour[2], contour[3], contour[4]
    dx = (p[0] - contour[0]) / a
    dy = (p[1] - contour[1]) / b
    h = np.zeros((2, 2))
    # the ellipse's |d| ** 0 is 1: C's pow(x, 0) is 1 for every x (the same bits)
    ex = 1.0 if n == 2.0 else abs(dx) ** (n - 2.0)
    ey = 1.0 if n == 2.0 else abs(dy) ** (n - 2.0)
    h[0, 0] = a * b * n * (n - 1.0) * ex / (a * a)
    h[1, 1] = a * b * n * (n - 1.0) * ey / (b * b)
    return h


@kernel
def _newton_projection(contour, p):
    """Newton steps on f along grad f: the radial projection for a circle."""
    x = p.copy()
    for _ in range(30):
        f = contour_value(contour, x)
        g = contour_gradient(contour, x)
        g2 = g[0] * g[0] + g[1] * g[1]
        if g2 < 1e-18:
            break
        step = f / g2
        x[0] -= step * g[0]
        x[1] -= step * g[1]
        if abs(f) < 1e-14:
            break
    return x


@kernel
def polar_point(contour, theta):
    """The contour's point at polar angle ``theta`` about its centre."""
    c, s = np.cos(theta), np.sin(theta)
    n = contour[4]
    rho = (abs(c / contour[2]) ** n + abs(s / contour[3]) ** n) ** (-1.0 / n)
    x = np.empty(2)
    x[0] = contour[0] + rho * c
    x[1] = contour[1] + rho * s
    return x


SEARCH_SAMPLES = 180  # polar angles of the coarse search of closest_point
GOLDEN = 0.6180339887498949


@kernel
def _distance2(contour, p, theta):
    x = polar_point(contour, theta)
    return (p[0] - x[0]) ** 2 + (p[1] - x[1]) ** 2


@kernel
def closest_point(contour, p):
    """The point of f = 0 closest to p.

    A circle's is the radial projection (Newton steps on f, exact there).  Other
    shapes can have several local foot points (deep inside a rounded rectangle a
    gradient step overshoots by metres), so the distance is minimised over the
    polar angle: a coarse search of SEARCH_SAMPLES angles brackets the global
    minimum, a golden-section search refines it to about 1e-13 rad.
    """
    if contour[2] == contour[3] and contour[4] == 2.0:
        r = contour[2]
        dx, dy = p[0] - contour[0], p[1] - contour[1]
        rho = np.sqrt(dx * dx + dy * dy)
        if rho < 1e-3 * r:  # Newton's first step from near the centre overshoots by
            x = np.empty(2)  # r^2 / rho and 30 steps do not come back: project radially
            if rho == 0.0:  # the centre: every point is closest; take phase 0
                dx, rho = 1.0, 1.0
            x[0] = contour[0] + r * dx / rho
            x[1] = contour[1] + r * dy / rho
            return x
        return _newton_projection(contour, p)
    step = 2.0 * np.pi / SEARCH_SAMPLES
    best, best_theta = np.inf, 0.0
    for k in range(SEARCH_SAMPLES):
        theta = k * step
        d = _distance2(contour, p, theta)
        if d < best:
            best, best_theta = d, theta
    lo, hi = best_theta - step, best_theta + step
    c = hi - GOLDEN * (hi - lo)
    d = lo + GOLDEN * (hi - lo)
    fc, fd = _distance2(contour, p, c), _distance2(contour, p, d)
    for _ in range(64):
        if fc < fd:
            hi, d, fd = d, c, fc
            c = hi - GOLDEN * (hi - lo)
            fc = _distance2(contour, p, c)
        else:
            lo, c, fc = c, d, fd
            d = lo + GOLDEN * (hi - lo)
            fd = _distance2(contour, p, d)
    return polar_point(contour, 0.5 * (lo + hi))


@kernel
def contour_features(contour, p, direction):
    """(signed distance [m], unit tangent along ``direction``, phase [rad]) at p.

    The signed distance is positive outside (f > 0); the phase is the polar angle
    of p about the centre.
    """
    x = closest_point(contour, p)
    dist = np.sqrt((p[0] - x[0]) ** 2 + (p[1] - x[1]) ** 2)
    if contour_value(contour, p) < 0.0:
        dist = -dist
    g = contour_gradient(contour, x)
    norm = np.sqrt(g[0] * g[0] + g[1] * g[1]) + 1e-12
    tangent = np.empty(2)
    tangent[0] = -direction * g[1] / norm
    tangent[1] = direction * g[0] / norm
    phase = np.arctan2(p[1] - contour[1], p[0] - contour[0])
    return dist, tangent, phase


MAX_EXPONENT = 40.0  # a nearly square corner; (|d| / a)^40 stays finite for |d| / a < 1e7


@dataclass(frozen=True)
class Contour:
    """A closed task contour (docs/model.md 3a): centre [m], half-axes [m], exponent."""

    center: tuple[float, float] = (0.0, 0.0)
    a: float = 1.0
    b: float = 1.0
    exponent: float = 2.0

    def __post_init__(self):
        for name in ("a", "b"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"contour {name} must be a positive length [m], got {value!r}")
        if not np.isfinite(self.exponent) or not 2.0 <= self.exponent <= MAX_EXPONENT:
            raise ValueError(
                f"contour exponent must be in [2, {MAX_EXPONENT:g}] (f twice differentiable, "
                f"and |d/a|^n finite over the workspace), got {self.exponent!r}"
            )

    @property
    def vector(self) -> np.ndarray:
        return np.array([*self.center, self.a, self.b, self.exponent], dtype=np.float64)

    def value(self, p) -> float:
        return float(contour_value(self.vector, np.asarray(p, dtype=np.float64)))

    def gradient(self, p) -> np.ndarray:
        return contour_gradient(self.vector, np.asarray(p, dtype=np.float64))

    def points(self, count: int = 400) -> np.ndarray:
        """Points on the contour, for drawing: shape (count, 2)."""
        s = np.linspace(0.0, 2.0 * np.pi, count)
        e = 2.0 / self.exponent
        x = self.center[0] + self.a * np.sign(np.cos(s)) * np.abs(np.cos(s)) ** e
        y = self.center[1] + self.b * np.sign(np.sin(s)) * np.abs(np.sin(s)) ** e
        return np.stack([x, y], axis=1)


SHAPES = ("circle", "ellipse", "superellipse")


def make_contour(
    shape: str = "circle",
    center=(0.0, 0.0),
    radius: float = 1.0,
    a: float | None = None,
    b: float | None = None,
    exponent: float = 4.0,
) -> Contour:
    """Contour by shape name: ``circle`` (radius), ``ellipse`` (a, b),
    ``superellipse`` (a, b, exponent; a rounded rectangle for exponent 4)."""
    center = (float(center[0]), float(center[1]))
    if shape == "circle":
        return Contour(center, radius, radius, 2.0)
    if shape == "ellipse":
        return Contour(center, a if a is not None else radius, b if b is not None else radius, 2.0)
    if shape == "superellipse":
        return Contour(
            center, a if a is not None else radius, b if b is not None else radius, exponent
        )
    raise ValueError(f"unknown contour shape {shape!r}; known shapes: {list(SHAPES)}")


def contour_point(contour, phase: float, offset: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """The contour's point at polar angle ``phase`` about its centre, moved by ``offset``
    along the outward normal; returns (point, unit normal)."""
    c, s = math.cos(phase), math.sin(phase)
    n = contour.exponent
    rho = (abs(c / contour.a) ** n + abs(s / contour.b) ** n) ** (-1.0 / n)
    p = np.array([contour.center[0] + rho * c, contour.center[1] + rho * s])
    g = contour.gradient(p)
    normal = g / (np.linalg.norm(g) + 1e-12)
    return p + offset * normal, normal
