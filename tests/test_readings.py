"""Issue 21's readings of the marked thesis numbers (rftcore.analysis.readings; docs/studies.md, "Readings")."""

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from rftcore.analysis import readings as r
from rftcore.analysis import variational as v
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.simulation import sweep
from rftcore.config import load_yaml, validate_config
from rftcore.model.geometry import four_spoke, superball, triangle_wheel
from rftcore.model.media import GENERIC_SAND, Medium
from rftcore.model.units import EARTH_GRAVITY

H, W, D = 1.0, 0.1771, 0.07


def alpha_x(beta):
    return float(GENERIC_SAND.alpha(np.array([beta]), 0.0, EARTH_GRAVITY)[0][0])


# --- hypothesis 1 --------------------------------------------------------------------------------


def test_far_end_depth_is_the_distance_from_the_tip():
    wheel = triangle_wheel(0.3, 0.8, 0.1)
    vertex, tip = wheel.outline[0][1], wheel.outline[0][2]  # tread 0: axle -> vertex -> tip along +x
    assert r.from_far_end(0.3, 0.8) == pytest.approx(tip[0] - vertex[0], abs=1e-15)


# --- hypotheses 2-3: the pulled tread --------------------------------------------------------------


def test_closing_bar_adds_a_vertical_plate():
    # A vertical bar 0..H: F_x = alpha(pi/2) D H^2 / 2; tau = alpha D H^3 / 3 (+ the midpoint correction per bar).
    n = 45
    base = v.pulled_segment_loads(v.pulled_tread_segments(H, W, 0.4, "none", n), D)
    closed = v.pulled_segment_loads(v.pulled_tread_segments(H, W, 0.4, "closing", n), D)
    a = alpha_x(math.pi / 2)
    assert closed[0] - base[0] == pytest.approx(a * D * H**2 / 2, rel=1e-12)
    # the spoke is two bars of n segments each, of length H/2: midpoint rule error a D L dz^2 / (12 n^2) per bar
    corr = 2 * a * D * (H / 2) * (H / 2) ** 2 / (12 * n**2)
    assert closed[1] - base[1] == pytest.approx(a * D * H**3 / 3 - corr, rel=1e-12)


@pytest.mark.parametrize("width", [W, -W])
def test_strut_is_a_horizontal_plate_at_the_vertex_depth(width):
    depth = 0.37
    base = v.pulled_segment_loads(v.pulled_tread_segments(H, width, depth, "none"), D)
    strut = v.pulled_segment_loads(v.pulled_tread_segments(H, width, depth, "strut"), D)
    fx = alpha_x(0.0) * abs(width) * D * depth  # every segment at the same depth
    assert strut[0] - base[0] == pytest.approx(fx, rel=1e-12)
    assert strut[1] - base[1] == pytest.approx(fx * depth, rel=1e-12)
    seg = v.pulled_tread_segments(H, width, depth, "strut")
    added = slice(seg["x"].size - 90, None)
    assert np.all(np.sign(seg["x"][added]) == np.sign(width))
    np.testing.assert_allclose(seg["z"][added], -depth, atol=1e-15)


def test_third_bar_choice_is_checked():
    with pytest.raises(ValueError, match="third_bar"):
        v.pulled_tread_segments(H, W, 0.5, "diagonal")


def test_two_bar_optimum_is_the_studys():
    ds = v.pulled_triangle_dataset(H, W, D)
    best, ratio = v.pulled_tread_optimum(H, W, "none", tread_width=D)
    assert best == pytest.approx(ds.attrs["optimum_vertex_depth_fraction"], abs=1e-6)
    assert ratio == pytest.approx(ds.attrs["optimum_ratio"], rel=1e-9)


def test_medium_without_d10_has_mirror_symmetric_optimum():
    # Without the sin 2 beta term, the vertex on the leading side is the mirror image: the same optimum, any bar.
    sym = Medium("symmetric", GENERIC_SAND.A, GENERIC_SAND.B, GENERIC_SAND.C, np.zeros((3, 2)))
    for bar in v.THIRD_BARS:
        plus = v.pulled_tread_optimum(H, W, bar, medium=sym, depths=np.linspace(0.05, 0.95, 19))[0]
        minus = v.pulled_tread_optimum(H, -W, bar, medium=sym, depths=np.linspace(0.05, 0.95, 19))[0]
        assert plus == pytest.approx(minus, abs=1e-5)
    # with the generic sand's D_{1,0} the two sides differ (the reading matters)
    assert v.pulled_tread_optimum(H, W)[0] - v.pulled_tread_optimum(H, -W)[0] > 0.5


# --- hypothesis 4: the literal MATLAB tangency -------------------------------------------------------


def _fields():
    x = np.linspace(0.5, 5.0, 19)
    y = np.linspace(3.0, 7.0, 11)
    xx, yy = np.meshgrid(x, y, indexing="ij")
    v = xr.DataArray(np.sin(xx) * yy, coords={"a": x, "b": y}, dims=("a", "b"))
    p = xr.DataArray(xx**2 + 0.3 * xx * yy**2, coords={"a": x, "b": y}, dims=("a", "b"))
    return v, p


def test_matlab_cross_product_matches_a_loop_of_central_differences():
    v_, p_ = _fields()
    got = r.matlab_cross_product(v_, p_, "a", "b").values
    V, P = v_.values, p_.values
    nx, ny = V.shape

    def d(f, i, j, axis):  # MATLAB gradient, unit spacing: central inside, one-sided at the edges
        n = nx if axis == 0 else ny
        k = i if axis == 0 else j

        def at(m):
            return f[m, j] if axis == 0 else f[i, m]

        if k == 0:
            return at(1) - at(0)
        if k == n - 1:
            return at(n - 1) - at(n - 2)
        return (at(k + 1) - at(k - 1)) / 2

    want = np.array(
        [[d(V, i, j, 0) * d(P, i, j, 1) - d(V, i, j, 1) * d(P, i, j, 0) for j in range(ny)] for i in range(nx)]
    )
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)


def test_matlab_cross_product_vanishes_for_functions_of_each_other_and_marks_n_points():
    v_, _ = _fields()
    p_ = 3.0 * v_ + 2.0  # parallel gradients everywhere (linear, so the differences stay parallel)
    assert np.max(np.abs(r.matlab_cross_product(v_, p_, "a", "b").values)) < 1e-12
    _, p2 = _fields()
    cross = r.matlab_cross_product(v_, p2, "a", "b")
    xs, ys, threshold = r.matlab_tangency_points(cross, 17)
    assert xs.size == ys.size == 17
    assert np.sum(np.abs(cross.values) <= threshold) == 17


# --- hypothesis 5: the A.3 superball -----------------------------------------------------------------


def test_a3_polygon_as_printed_is_a_hexagon_on_the_curve():
    g = r.a3_superball(1.0, 1.0, 4)  # NumSegs = 4: linspace(0, pi, 4) mirrored
    assert g.n_segments == 6
    corners = g.outline[0][:-1]
    np.testing.assert_allclose(np.hypot(corners[:, 0], corners[:, 1]), 1.0, rtol=1e-14)
    np.testing.assert_allclose(np.degrees(np.arctan2(corners[:, 1], corners[:, 0])) % 360, [0, 60, 120, 180, 240, 300])
    assert np.sum(g.length) == pytest.approx(6.0, rel=1e-14)  # regular hexagon of circumradius 1
    assert np.all(g.x * g.normal_x + g.z * g.normal_z > 0)  # outward normals
    sq = r.a3_superball(0.5, 2.0, 4)  # chi = 0.5: |x| + |z| = R
    c = sq.outline[0]
    np.testing.assert_allclose(np.abs(c[:, 0]) + np.abs(c[:, 1]), 2.0, rtol=1e-14)


def test_a3_polygon_with_many_segments_agrees_with_the_superball():
    # 4k + 2 vertices from linspace(0, pi, 2k + 2); the perimeter converges to the same curve's.
    a3 = r.a3_superball(1.7, 0.5, 201)
    ours = superball(1.7, 0.5, 400)
    assert np.sum(a3.length) == pytest.approx(np.sum(ours.length), rel=1e-4)


def test_superball_statements_count_the_ones_that_hold():
    chi = np.round(np.arange(0.3, 1.45, 0.1), 6)
    omega = np.array([3.0, 5.0, 7.4])
    v_ = np.tile((chi - 0.3) ** 2, (3, 1)).T  # min at 0.3 for every omega
    v_[:, -1] = (chi - 1.1) ** 2  # high omega: min at 1.1
    p_ = np.tile(-((chi - 0.9) ** 2), (3, 1)).T  # max at 0.9
    ds = xr.Dataset(
        {"thesis_v_avg": (("x", "omega"), v_), "thesis_power_avg": (("x", "omega"), p_)},
        coords={"x": chi, "omega": omega},
    )
    found = r.superball_statements(ds)
    assert found[("low", "min_velocity_chi")] == pytest.approx(0.3)
    assert found[("high", "min_velocity_chi")] == pytest.approx(1.1)
    assert found[("high", "max_power_chi")] == pytest.approx(0.9)
    assert found["holding"] == 3  # all but the high-omega maximum power (0.9, thesis 0.7)


# --- triangle-wheel variants and the sweep grid ------------------------------------------------------


def test_wheel_variants_geometry():
    base = triangle_wheel(0.4, H, W)
    closed = r.triangle_wheel_variant("closing bar", 0.4, H, W)
    assert closed.n_segments == base.n_segments + 4 * 90
    np.testing.assert_array_equal(closed.x[: base.n_segments], base.x)
    leading = r.triangle_wheel_variant("vertex leading", 0.4, H, W)
    np.testing.assert_allclose(leading.outline[0], base.outline[0] * [1, -1], atol=1e-15)
    with pytest.raises(ValueError, match="variant"):
        r.triangle_wheel_variant("three bars", 0.4, H, W)


def test_sweep_grid_is_x_major_and_matches_single_points():
    solver = SolverSettings(averaging="thesis")
    xs, omegas = [150.0, 200.0], [4.0, 6.0]
    ds = r._sweep_grid(
        lambda a: four_spoke(math.radians(a), 0.25, segments_per_bar=5),
        xs,
        omegas,
        lambda w: Conditions(omega=w, mass=68.0, width=0.01),
        solver,
        1,
    )
    one = sweep(
        four_spoke(math.radians(200.0), 0.25, segments_per_bar=5), Conditions(omega=4.0, mass=68.0, width=0.01), solver
    )
    assert ds["thesis_v_avg"].sel(x=200.0, omega=4.0) == pytest.approx(float(one["thesis_v_avg"][0]), rel=0, abs=0)
    means = r.optimum_means(ds)
    assert means["min_velocity_x"] in (150.0, 200.0)


def test_triangle_wheel_optima_stop_at_the_thesis_window_and_read_an_exact_runs_numbers():
    # The readings run their points in thesis mode, which stops each once its window is known; an exact-mode
    # sweep of the same settings steps the same way up to crossing V, so its thesis window is the same bit for bit.
    exact = SolverSettings(averaging="exact")
    fractions, omegas = [0.3, 0.5, 0.7], [3.0, 6.0]
    grid = [lambda f: r.triangle_wheel_variant("closing bar", f * H, H, W, 8), fractions, omegas]
    conditions = lambda w: Conditions(omega=w, mass=68.0, width=0.01)  # noqa: E731  (the optima's defaults)
    full = r._sweep_grid(*grid, conditions, exact, 1)
    short = r._sweep_grid(*grid, conditions, SolverSettings(averaging="thesis"), 1)
    assert (full["status"] == 0).all()
    for name in ("thesis_v_avg", "thesis_power_avg"):
        np.testing.assert_array_equal(short[name].values, full[name].values)
    found = r.triangle_wheel_optima(
        "closing bar", fractions, omegas, height=H, width=W, segments_per_bar=8, solver=exact
    )
    means = r.optimum_means(full)
    assert found["min_velocity_depth_m"] == means["min_velocity_x"] * H
    assert found["max_power_depth_m"] == means["max_power_x"] * H


def test_reading_row_agreement_uses_the_tolerance():
    assert r.reading_row("1", "q", "x", 0.34, 0.3, 0.05)["agrees"] == "yes"
    assert r.reading_row("1", "q", "x", 0.36, 0.3, 0.05)["agrees"] == "no"
    assert r.reading_row("1", "q", "x", math.nan, 0.3, 0.05)["agrees"] == "no"


def test_width_option_overlay_is_a_valid_config():
    root = Path(__file__).parents[1]
    config = load_yaml(root / "config/config.yaml")
    overlay = yaml.safe_load((root / "config/triangle_wheel_width.yaml").read_text())
    config["triangle_wheel"].update(overlay["triangle_wheel"])
    checked = validate_config(config, root / "workflow/schemas/config.schema.yaml")
    assert checked["triangle_wheel"]["width"] == pytest.approx(r.WHEEL_WIDTH_READING_FRACTION * 1.0)
    assert checked["triangle_wheel"]["height"] == 1.0
