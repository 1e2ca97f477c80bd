"""docs/model.md 3a: contours and the velocity field."""

import numpy as np
import pytest

from teleop_gym.model.contours import contour_features, make_contour
from teleop_gym.model.velocity_field import VelocityField

# the kernels' own tests: the README's second pass runs them as plain Python
pytestmark = pytest.mark.kernels

CONTOURS = {
    "circle": make_contour("circle", radius=1.0),
    "ellipse": make_contour("ellipse", center=(0.1, -0.2), a=1.2, b=0.8),
    "superellipse": make_contour("superellipse", center=(0.0, 0.1), a=1.0, b=0.7, exponent=4.0),
}


@pytest.mark.parametrize("name", CONTOURS)
def test_jacobian_matches_central_differences(name, rng):
    field = VelocityField(CONTOURS[name])
    h = 1e-7
    for _ in range(40):
        p = rng.uniform(-1.6, 1.6, 2)
        numeric = np.stack(
            [(field(p + h * e) - field(p - h * e)) / (2 * h) for e in np.eye(2)], axis=1
        )
        scale = np.abs(numeric).max() + 1.0
        assert np.allclose(field.jacobian(p), numeric, atol=1e-5 * scale), p


@pytest.mark.parametrize("name", CONTOURS)
def test_on_the_contour_the_field_is_tangent_with_speed_c_o(name):
    contour = CONTOURS[name]
    field = VelocityField(contour, c_o=0.25)
    for p in contour.points(50)[:-1]:
        grad = contour.gradient(p)
        phi = field(p)
        assert abs(contour.value(p)) < 1e-9
        assert abs(phi @ grad) < 1e-8 * np.linalg.norm(grad)
        assert np.linalg.norm(phi) == pytest.approx(0.25, rel=1e-9)


@pytest.mark.parametrize("name", CONTOURS)
def test_off_the_contour_the_field_points_toward_it(name, rng):
    contour = CONTOURS[name]
    field = VelocityField(contour)
    for _ in range(100):
        p = rng.uniform(-2, 2, 2)
        f = contour.value(p)
        if abs(f) < 1e-3:
            continue
        assert np.sign(f) * (field(p) @ contour.gradient(p)) < 0


def test_the_circle_field_is_the_papers_188_189():
    field = VelocityField()
    for p in ([0.3, 0.4], [1.5, -0.2], [-0.9, -0.9]):
        p = np.asarray(p)
        f = p @ p - 1.0
        norm_grad = np.linalg.norm(2 * p)
        k = 3.0 / (abs(f) * norm_grad + 0.005)
        c = 0.25 * np.exp(-20 * abs(f)) / norm_grad
        expected = -2 * k * f * p + 2 * c * np.array([-p[1], p[0]])
        assert np.allclose(field(p), expected, rtol=1e-12)


def test_direction_reverses_the_tangential_part_and_centre_is_finite():
    ccw, cw = VelocityField(direction=1), VelocityField(direction=-1)
    assert np.allclose(ccw([1.0, 0.0]), [0, 0.25])
    assert np.allclose(cw([1.0, 0.0]), [0, -0.25])
    assert np.all(np.isfinite(ccw([0.0, 0.0])))
    assert np.all(np.isfinite(ccw.jacobian([0.0, 0.0])))


def test_contour_features_distance_tangent_phase():
    circle = make_contour("circle", radius=1.0)
    distance, tangent, phase = contour_features(circle.vector, np.array([0.0, 1.2]), 1.0)
    assert distance == pytest.approx(0.2)
    assert np.allclose(tangent, [-1, 0])
    assert phase == pytest.approx(np.pi / 2)
    distance, _, _ = contour_features(circle.vector, np.array([0.5, 0.0]), 1.0)
    assert distance == pytest.approx(-0.5)


def test_bad_contours_and_fields_are_refused():
    with pytest.raises(ValueError, match="radius|a must"):
        make_contour("circle", radius=-1)
    with pytest.raises(ValueError, match="exponent"):
        make_contour("superellipse", exponent=1.5)
    with pytest.raises(ValueError, match="known shapes"):
        make_contour("star")
    with pytest.raises(ValueError, match="direction"):
        VelocityField(direction=0.5)


@pytest.mark.parametrize("name", CONTOURS)
def test_the_fields_products_are_its_pow_within_a_few_ulp_and_only_on_an_ellipse(name, rng):
    """velocity_field.square: product (docs/model.md 3a): the same field and Jacobian as
    C's pow, a few ulp of f apart on an ellipse; a superellipse keeps pow, bit for bit."""
    contour = CONTOURS[name]
    by_pow, by_products = VelocityField(contour), VelocityField(contour, products=True)
    assert by_pow.vector[-1] == 0.0 and by_products.vector[-1] == 1.0
    differ = 0
    for _ in range(300):
        p = rng.uniform(-1.6, 1.6, 2)
        phi, phi_products = by_pow(p), by_products(p)
        jac, jac_products = by_pow.jacobian(p), by_products.jacobian(p)
        if contour.exponent != 2.0:
            assert np.array_equal(phi, phi_products) and np.array_equal(jac, jac_products)
            continue
        # near the contour f = a b (u^2 + v^2 - 1) cancels, so an ulp of u^2 is an ulp of
        # 1 in f: the pull k f grad f (k up to k_o / eps = 600 1/s m^-1) moves by 1e-13
        assert np.allclose(phi_products, phi, rtol=1e-12, atol=1e-12), p
        assert np.allclose(jac_products, jac, rtol=1e-12, atol=1e-8), p
        differ += not np.array_equal(phi, phi_products)
    # the products are taken: where a != b the gradient's arithmetic differs too, and the
    # two fields part in the last bits (on the unit circle pow(x, 2) is rarely not x x)
    assert name != "ellipse" or differ > 100
