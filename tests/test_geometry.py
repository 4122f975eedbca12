"""Wheel geometries: the A.1 construction, eq. 2.1 and the triangle tread."""

import math

import numpy as np
import pytest
from conftest import DEG

from rftcore.model.geometry import cylinder, four_spoke, superball, superball_radius, triangle_wheel


def test_four_spoke_matches_appendix_a1_construction():
    theta, length, n = 150 * DEG, 0.085, 45
    g = four_spoke(theta, length, n)
    assert g.n_segments == 4 * 2 * n and not g.solid
    # A.1: startingx(i) = (j(i) / (2 NumSegs/2)) L, j = 1, 3, ..., then the bent bar from (L, 0)
    s = (np.arange(1, 2 * n, 2) / (2 * n)) * length
    np.testing.assert_allclose(g.x[:n], s)
    np.testing.assert_allclose(g.z[:n], 0.0)
    np.testing.assert_allclose(g.x[n : 2 * n], s * math.cos(math.pi - theta) + length)
    np.testing.assert_allclose(g.z[n : 2 * n], s * math.sin(math.pi - theta))
    # A.1 betainit: 0 on the first bar, -atan(z_end / (x_end - L)) on the second (equal mod pi)
    assert np.allclose(g.beta[:n], 0.0)
    b2 = -math.atan(g.z[2 * n - 1] / (g.x[2 * n - 1] - length))
    assert np.allclose(np.sin(2 * g.beta[n : 2 * n]), math.sin(2 * b2)) and np.allclose(
        np.cos(2 * g.beta[n : 2 * n]), math.cos(2 * b2)
    )
    # A.1: tread j is rotated clockwise by j pi / 2 (tread 1 points straight down)
    np.testing.assert_allclose(g.x[2 * n : 2 * n + n], 0.0, atol=1e-15)
    np.testing.assert_allclose(g.z[2 * n : 2 * n + n], -s)
    np.testing.assert_allclose(g.length, 2 * length / (2 * n))  # SegLength = L (elbows+1) / NumSegs
    assert g.outer_radius == pytest.approx(2 * length * math.cos((math.pi - theta) / 2))


def test_straight_spoke_has_outer_radius_2L():
    g = four_spoke(math.pi, 0.25)
    assert g.outer_radius == pytest.approx(0.5)
    assert np.ptp(np.cos(2 * g.beta[:90])) < 1e-12  # one straight bar: one attack angle


@pytest.mark.parametrize("chi", [0.3, 0.5, 1.0, 2.0, 3.0])
def test_superball_vertices_on_curve_and_normals_outward(chi):
    g = superball(chi, 0.2, 200)
    v = g.vertices[:-1]
    lhs = np.abs(v[:, 0] / 0.2) ** (2 * chi) + np.abs(v[:, 1] / 0.2) ** (2 * chi)
    np.testing.assert_allclose(lhs, 1.0, rtol=1e-12)
    # outward normals of a CCW polygon point away from the interior: n . midpoint > 0 for star-shaped bodies
    assert np.all(g.normal_x * g.x + g.normal_z * g.z > 0)
    np.testing.assert_allclose(np.hypot(g.normal_x, g.normal_z), 1.0)
    # the normal is perpendicular to the segment (beta is minus its direction angle)
    np.testing.assert_allclose(g.normal_x * np.cos(-g.beta) + g.normal_z * np.sin(-g.beta), 0.0, atol=1e-12)
    assert g.solid


def test_cylinder_perimeter_and_radius():
    g = cylinder(0.125, 400)
    assert g.design == "cylinder"
    assert g.length.sum() == pytest.approx(2 * math.pi * 0.125, rel=1e-4)
    np.testing.assert_allclose(superball_radius(np.linspace(0, 6, 7), 1.0, 0.125), 0.125)


def test_triangle_wheel_has_stated_height_and_width():
    g = triangle_wheel(vertex_depth=0.35, height=1.0, width=0.15, segments_per_bar=30)
    tread = g.outline[0]
    np.testing.assert_allclose(tread, [[0, 0], [0.35, 0.15], [1.0, 0.0]])
    assert g.outer_radius == pytest.approx(1.0)
    n = 2 * 30
    assert g.z[:n].max() < 0.15 and g.x[:n].max() < 1.0
    assert g.length[:30].sum() == pytest.approx(math.hypot(0.35, 0.15))


def test_scaled_geometry_scales_lengths_only():
    g = four_spoke(2.0, 0.1)
    h = g.scaled(3.0)
    np.testing.assert_allclose(h.x, 3 * g.x)
    np.testing.assert_allclose(h.length, 3 * g.length)
    np.testing.assert_array_equal(h.beta, g.beta)
    assert h.parameters["length"] == pytest.approx(0.3) and h.parameters["bend_angle"] == 2.0


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda: four_spoke(0.0, 0.1), "bend_angle"),
        (lambda: four_spoke(7.0, 0.1), "bend_angle"),
        (lambda: four_spoke(2.0, -0.1), "length"),
        (lambda: four_spoke(2.0, float("nan")), "length"),
        (lambda: superball(0.0, 0.1), "chi"),
        (lambda: superball(1.0, 0.1, 30), "n_segments"),
        (lambda: triangle_wheel(1.2, 1.0, 0.1), "vertex_depth"),
    ],
)
def test_bad_design_parameters_name_the_field(call, field):
    with pytest.raises(ValueError, match=field):
        call()
