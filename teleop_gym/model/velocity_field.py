"""The velocity-field user assist of [TMDB] (188), (189), generalised (docs/model.md 3a).

    phi(p) = -K(p) f(p) grad f(p) + direction * c(p) R grad f(p)
    K(p)   = k_o / ( |f(p)| |grad f(p)| + eps )
    c(p)   = c_o exp(-mu |f(p)|) / |grad f(p)|

with R the rotation by +90 degrees.  For the circle ``f = |p|^2 - r_o^2`` this is
(188)-(189).  Kernels take the field vector
``[cx, cy, a, b, n, k_o, eps, c_o, mu, direction, products]`` (contour first,
docs/model.md 3a).  ``products`` (1) squares an ellipse's (n = 2) ``|d / a|`` by a
product instead of C's ``pow``: the same function a few ulp of f apart, an evaluation
about 50 ns faster (the field's ids' newest versions, docs/model.md 3a); 0 keeps
``pow``, the papers' runs' and the earlier ids' bits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from teleop_gym.core.jit import kernel
from teleop_gym.model.contours import (
    Contour,
    contour_gradient_xy,
    contour_hessian,
    contour_value_xy,
)
from teleop_gym.model.linalg import matvec

K_O, EPS, C_O, MU, DIRECTION, PRODUCTS = range(5, 11)
FIELD_SIZE = 11  # entries of the field vector
FIELD_SQUARES = ("pow", "product")  # velocity_field.square: products = 0 | 1
GRADIENT_FLOOR = 1e-9  # [m]: guards |grad f| -> 0 (the circle's centre), docs/model.md 3a


@kernel(inline=True)
def _field_value_gradient(field, px, py):
    """f and grad f at (px, py) for the field: by products on an ellipse where the field
    asks for them (``field[PRODUCTS]``), else by the contour's kernels (C's pow)."""
    if field[PRODUCTS] == 1.0 and field[4] == 2.0:
        a, b = field[2], field[3]
        dx = (px - field[0]) / a
        dy = (py - field[1]) / b
        return a * b * (dx * dx + dy * dy - 1.0), 2.0 * b * dx, 2.0 * a * dy
    f = contour_value_xy(field, px, py)
    g0, g1 = contour_gradient_xy(field, px, py)
    return f, g0, g1


@kernel(inline=True)
def velocity_field_xy(field, px, py):
    """phi at (px, py) as a pair [m/s] (no allocation), docs/model.md 3a / [TMDB] (188)."""
    f, g0, g1 = _field_value_gradient(field, px, py)
    gn = max(np.sqrt(g0 * g0 + g1 * g1), GRADIENT_FLOOR)
    k = field[K_O] / (abs(f) * gn + field[EPS])
    c = field[DIRECTION] * field[C_O] * np.exp(-field[MU] * abs(f)) / gn
    return -k * f * g0 - c * g1, -k * f * g1 + c * g0


@kernel
def velocity_field(field, p):
    """phi(p) [m/s], docs/model.md 3a / [TMDB] (188)."""
    out = np.empty(2)
    out[0], out[1] = velocity_field_xy(field, p[0], p[1])
    return out


@kernel
def field_velocity_rows(fields, gammas, points, out):
    """gamma phi(p) for N field vectors, blends and points into ``out`` (N, 2), each as
    one field's ``gamma * velocity_field(field, p)`` (zero where gamma is 0)."""
    for i in range(fields.shape[0]):
        if gammas[i] == 0.0:
            out[i, 0] = out[i, 1] = 0.0
            continue
        fx, fy = velocity_field_xy(fields[i], points[i, 0], points[i, 1])
        out[i, 0], out[i, 1] = gammas[i] * fx, gammas[i] * fy


@kernel
def velocity_field_jacobian(field, p):
    """D phi(p) = d phi / d p [1/s], analytic (docs/model.md 3a: never a time difference)."""
    f, g0, g1 = _field_value_gradient(field, p[0], p[1])
    g = np.empty(2)
    g[0], g[1] = g0, g1
    h = contour_hessian(field, p)
    gn_raw = np.sqrt(g[0] * g[0] + g[1] * g[1])
    gn = max(gn_raw, GRADIENT_FLOOR)
    sf = np.sign(f)
    # d|grad f|/dp = H g / |g| (zero where the floor is active)
    dgn = np.zeros(2)
    if gn_raw > GRADIENT_FLOOR:
        dgn = matvec(h, g) / gn_raw
    denominator = abs(f) * gn + field[EPS]
    k = field[K_O] / denominator
    dk = -field[K_O] / denominator**2 * (sf * gn * g + abs(f) * dgn)
    c = field[DIRECTION] * field[C_O] * np.exp(-field[MU] * abs(f)) / gn
    dc = c * (-field[MU] * sf * g - dgn / gn)
    # radial part: -(K f) g  ->  -(g (f dK + K g)^T + K f H)
    dkf = f * dk + k * g
    jac = np.empty((2, 2))
    rg0, rg1 = -g[1], g[0]  # R grad f
    for i in range(2):
        gi = g[i]
        rgi = rg0 if i == 0 else rg1
        for j in range(2):
            radial = -(gi * dkf[j] + k * f * h[i, j])
            # tangential part: c R g -> (R g) dc^T + c R H
            rh = -h[1, j] if i == 0 else h[0, j]
            jac[i, j] = radial + rgi * dc[j] + c * rh
    return jac


@dataclass(frozen=True)
class VelocityField:
    """The assist field phi of docs/model.md 3a around ``contour``; paper values by default."""

    contour: Contour = Contour()
    k_o: float = 3.0  # [m/s]
    eps: float = 0.005  # [m^3]
    c_o: float = 0.25  # [m/s]
    mu: float = 20.0  # [1/m]
    direction: float = 1.0  # +1 counter-clockwise for the circle, -1 clockwise
    products: bool = False  # an ellipse squared by products, not pow (the module docstring)

    def __post_init__(self):
        for name in ("eps", "mu"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"velocity field {name} must be positive, got {value!r}")
        for name in ("k_o", "c_o"):  # zero switches a part off (a fixture: c_o = 0)
            value = getattr(self, name)
            if not np.isfinite(value) or value < 0:
                raise ValueError(f"velocity field {name} must be >= 0, got {value!r}")
        if self.direction not in (1, -1, 1.0, -1.0):
            raise ValueError(f"velocity field direction must be +1 or -1, got {self.direction!r}")

    @property
    def vector(self) -> np.ndarray:
        return np.concatenate(
            [
                self.contour.vector,
                [self.k_o, self.eps, self.c_o, self.mu, float(self.direction)],
                [float(self.products)],
            ]
        )

    def __call__(self, p) -> np.ndarray:
        return velocity_field(self.vector, np.asarray(p, dtype=np.float64))

    def jacobian(self, p) -> np.ndarray:
        return velocity_field_jacobian(self.vector, np.asarray(p, dtype=np.float64))
