"""The closest-point solver against a dense sampling of every shape, inside and outside."""

import numpy as np
import pytest

from teleop_gym.model.contours import MAX_EXPONENT, contour_features, make_contour

# the kernels' own tests: the README's second pass runs them as plain Python
pytestmark = pytest.mark.kernels

SHAPES = [
    ("circle", {}),
    ("ellipse", {"a": 1.2, "b": 0.7}),
    ("superellipse", {"exponent": 4.0}),
    ("superellipse", {"a": 0.9, "b": 0.5, "exponent": 8.0}),
    ("superellipse", {"exponent": MAX_EXPONENT}),
]


def dense_points(contour, count=400_000) -> np.ndarray:
    """``count`` points of the contour, evenly by polar angle, as (count, 2)."""
    theta = np.linspace(0.0, 2.0 * np.pi, count, endpoint=False)
    c, s = np.cos(theta), np.sin(theta)
    n = contour.exponent
    rho = (np.abs(c / contour.a) ** n + np.abs(s / contour.b) ** n) ** (-1.0 / n)
    return np.stack([contour.center[0] + rho * c, contour.center[1] + rho * s], axis=1)


def dense_distance(points: np.ndarray, p) -> float:
    """|p - nearest of the dense ``points``|."""
    d = points - p
    return float(np.sqrt(np.min(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1])))


@pytest.mark.parametrize("shape, options", SHAPES)
def test_distance_matches_a_dense_sampling_inside_and_outside(shape, options):
    contour = make_contour(shape, (0.2, -0.1), 1.0, **options)
    rng = np.random.default_rng(0)
    points = rng.uniform(-1.6, 1.6, (40, 2)) + np.array([0.2, -0.1])
    points[0] = (0.2 + 0.01, -0.1)  # 1 cm from the centre
    dense = dense_points(contour)  # (made once: the sampling, not the kernel, costs here)
    for p in points:
        distance, tangent, _ = contour_features(contour.vector, p, 1.0)
        inside = contour.value(p) < 0
        assert (distance < 0) == inside
        # the dense sampling is an upper bound within its spacing (about 1.6e-5 m here)
        assert abs(abs(distance) - dense_distance(dense, p)) < 5e-5, (shape, p)
        assert abs(np.linalg.norm(tangent) - 1.0) < 1e-9


def test_the_reported_superellipse_cases():
    for exponent, p, expected in ((8.0, (0.1, 0.0), -0.9), (4.0, (0.01, 0.0), -0.99)):
        contour = make_contour("superellipse", (0, 0), 1.0, exponent=exponent)
        distance = contour_features(contour.vector, np.array(p), 1.0)[0]
        assert distance == pytest.approx(expected, abs=1e-9)


@pytest.mark.parametrize("exponent", [1.5, MAX_EXPONENT + 1, 400.0, float("nan")])
def test_the_exponent_is_bounded(exponent):
    with pytest.raises(ValueError, match="exponent must be in"):
        make_contour("superellipse", exponent=exponent)


@pytest.mark.parametrize("offset", [0.0, 1e-12, 1e-9, 1e-6, 1e-4])
def test_at_and_near_a_circles_centre_the_distance_is_minus_the_radius(offset):
    """At the centre every point of a circle is closest: the distance is -r, and near
    it -(r - rho), with a unit tangent (Newton's first step from there overshoots by
    r^2 / rho)."""
    contour = make_contour("circle", center=(0.3, -0.2), radius=0.5)
    p = np.array([0.3 + offset, -0.2 + 0.5 * offset])
    dist, tangent, _ = contour_features(contour.vector, p, 1.0)
    assert dist == pytest.approx(-(0.5 - np.hypot(offset, 0.5 * offset)), abs=1e-12)
    assert np.hypot(*tangent) == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize("name, extra", SHAPES)
def test_the_gradient_is_the_pow_formulas_bit_for_bit(name, extra):
    """contour_gradient_xy takes ``|d|`` for ``|d| ** (n - 1)`` on the ellipse (n = 2),
    contour_hessian 1 for ``|d| ** (n - 2)``: the same bits as C's ``pow``
    (``math.pow``), at points inside, on and outside the contour, at its centre and
    axes, and for every other exponent through pow itself."""
    import math

    from teleop_gym.model.contours import contour_gradient_xy, contour_hessian

    contour = make_contour(name, **extra)
    vector = contour.vector
    a, b, n = vector[2], vector[3], vector[4]
    rng = np.random.default_rng(3)
    points = rng.uniform(-2.0, 2.0, (3000, 2)) + vector[0:2]
    centre = vector[0:2]
    points = np.concatenate([points, [centre, centre + [a, 0.0], centre + [0.0, -b]]])
    for px, py in points.tolist():
        dx, dy = (px - vector[0]) / a, (py - vector[1]) / b
        expected = (
            a * b * n * math.pow(abs(dx), n - 1.0) * np.sign(dx) / a,
            a * b * n * math.pow(abs(dy), n - 1.0) * np.sign(dy) / b,
        )
        got = contour_gradient_xy(vector, px, py)
        assert got[0] == expected[0] and got[1] == expected[1], (px, py)
        h = contour_hessian(vector, np.array([px, py]))
        assert h[0, 0] == a * b * n * (n - 1.0) * math.pow(abs(dx), n - 2.0) / (a * a)
        assert h[1, 1] == a * b * n * (n - 1.0) * math.pow(abs(dy), n - 2.0) / (b * b)
