"""Section 2.4.1-2.4.2: the optimum pulled curve (two solvers, two measures) and the pulled triangle."""

import math

import numpy as np
import pytest
import xarray as xr

from rftcore.analysis import variational as v
from rftcore.model.media import GENERIC_SAND, Medium
from rftcore.model.units import EARTH_GRAVITY
from rftcore.studies.triangle_pulled import write_triangle_pulled

H = 1.0
D = 0.07
N_DIRECT = 40  # direct-solver cells: dz = H / 40 sets the tolerances below


def alpha_x(beta):
    """alpha_x(beta, gamma = 0) straight from the medium (N/m^3)."""
    return GENERIC_SAND.alpha(np.asarray(beta, float), 0.0, EARTH_GRAVITY)[0]


def beta_of_slope(p):
    """Attack angle of an element of slope dpsi/dz going down: minus the direction angle of (p, -1)."""
    return -np.arctan2(-1.0, np.asarray(p, float))


@pytest.fixture(scope="module")
def el():
    return {m: v.euler_lagrange_curve(H, D, m) for m in v.MEASURES}


@pytest.fixture(scope="module")
def direct():
    return {m: v.direct_curve(H, D, m, n_cells=N_DIRECT) for m in v.MEASURES}


# --- the drag function -------------------------------------------------------------------------


def test_pulled_drag_matches_medium_and_its_derivatives():
    drag = v.pulled_drag()
    p = np.concatenate([np.linspace(-12, 12, 241), [0.0, 1e-3, -7.5]])
    np.testing.assert_allclose(drag.alpha(p), alpha_x(beta_of_slope(p)), rtol=1e-13)
    # A vertical plate dragged sideways: beta = pi/2.
    assert drag.alpha(0.0) == pytest.approx(float(alpha_x(math.pi / 2)), rel=1e-14)
    h = 1e-6
    for measure, w in (("dz", lambda q: 1.0), ("ds", lambda q: np.sqrt(1 + q * q))):
        fd = (alpha_x(beta_of_slope(p + h)) * w(p + h) - alpha_x(beta_of_slope(p - h)) * w(p - h)) / (2 * h)
        np.testing.assert_allclose(drag.dintegrand(p, measure), fd, rtol=1e-6, atol=1e-6 * drag.a0)
        np.testing.assert_allclose(drag.integrand(p, measure), alpha_x(beta_of_slope(p)) * w(p), rtol=1e-13)


def test_resisting_force_is_positive_for_every_orientation():
    # gamma = 0 is motion toward -x (eq. 1.13): the sand pushes back toward +x whatever the plate's angle.
    assert np.all(alpha_x(np.linspace(-math.pi, math.pi, 721)) > 0)


# --- solver 1: Euler-Lagrange ------------------------------------------------------------------


@pytest.mark.parametrize("measure", v.MEASURES)
def test_euler_lagrange_residual_and_legendre(el, measure):
    curve = el[measure]
    r = v.euler_lagrange_residual(curve)
    free = ~curve.bound_active
    assert free.sum() > 0.3 * free.size
    assert np.nanmax(np.abs(r[free])) < 1e-12
    assert np.all(v.legendre_second_variation(curve)[free] > 0)  # a minimum, not a maximum, of the pointwise Lagrangian
    # Where the bound is active it must hold the slope back: L decreases toward the bound.
    mid = 0.5 * (curve.depth[1:] + curve.depth[:-1])
    k = mid * (mid - curve.multiplier)
    dl = k * curve.drag.dintegrand(curve.slope, measure)
    assert np.all(dl[curve.bound_active] * np.sign(curve.slope[curve.bound_active]) < 0)


@pytest.mark.parametrize("measure", v.MEASURES)
def test_max_ratio_optimum_is_self_consistent(el, measure):
    curve = el[measure]
    assert curve.multiplier == pytest.approx(curve.torque / curve.force_x, rel=1e-11)  # lambda = centre of pressure
    # the corner sits at z = lambda
    assert curve.vertex_depth_fraction * H == pytest.approx(curve.multiplier, abs=1e-12)
    F, tau = v.polygon_loads(curve.depth, curve.psi, D, curve.drag, measure)
    assert (F, tau) == pytest.approx((curve.force_x, curve.torque), rel=1e-12)


def test_dz_optimum_slopes_are_the_extremes_of_the_medium_drag(el):
    # Brute force over the medium itself: the upper arm takes the slope of largest alpha_x, the lower arm the smallest.
    p = np.linspace(-10, 10, 2_000_001)
    a = alpha_x(beta_of_slope(p))
    curve = el["dz"]
    above = curve.depth[1:] <= curve.multiplier
    assert np.all(np.abs(curve.slope[above] - p[np.argmax(a)]) < 2e-5)
    assert np.all(np.abs(curve.slope[~above] - p[np.argmin(a)]) < 2e-5)


def test_symmetric_medium_gives_no_width():
    # Without the sin(2 beta) term (D = 0) alpha_x is even in the slope: the upper arm is vertical.
    sym = Medium("symmetric", GENERIC_SAND.A, GENERIC_SAND.B, GENERIC_SAND.C, np.zeros((3, 2)))
    curve = v.euler_lagrange_curve(H, D, "dz", medium=sym, n_cells=50)
    above = curve.depth[1:] <= curve.multiplier
    assert np.all(np.abs(curve.slope[above]) < 1e-9)


@pytest.mark.parametrize("measure", v.MEASURES)
def test_no_random_curve_beats_the_euler_lagrange_ratio(el, measure):
    rng = np.random.default_rng(3)
    best = el[measure].ratio
    drag = el[measure].drag
    z = np.linspace(0, H, 31)
    for _ in range(300):
        slopes = np.tan(rng.uniform(-math.atan(v.DEFAULT_MAX_SLOPE), math.atan(v.DEFAULT_MAX_SLOPE), 30))
        psi = np.concatenate([[0.0], np.cumsum(slopes * np.diff(z))])
        F, tau = v.polygon_loads(z, psi, D, drag, measure)
        assert F / tau <= best * (1 + 1e-12)
    # Perturbing the optimum itself lowers the ratio too.
    curve = el[measure]
    for _ in range(100):
        s = np.clip(curve.slope + rng.normal(0, 0.05, curve.slope.size), -v.DEFAULT_MAX_SLOPE, v.DEFAULT_MAX_SLOPE)
        psi = np.concatenate([[0.0], np.cumsum(s * np.diff(curve.depth))])
        F, tau = v.polygon_loads(curve.depth, psi, D, drag, measure)
        assert F / tau <= best * (1 + 1e-12)


# --- solver 2 against solver 1 ------------------------------------------------------------------


@pytest.mark.parametrize("measure", v.MEASURES)
def test_direct_and_euler_lagrange_agree(el, direct, measure):
    a, b = el[measure], direct[measure]
    dz = H / N_DIRECT
    assert b.converged, b.message
    # b is an admissible curve with exact loads, so it cannot beat the continuous optimum.  Its deficit
    # J = tau - lambda F >= 0 is at most that of the optimum with its corner moved to the nearest node:
    # int_0^{dz/2} (lambda + dz/2) u (g_max - g_min) du D = D (g_max - g_min) (lambda + dz/2) dz^2 / 8.
    lam = a.multiplier
    assert b.ratio <= a.ratio * (1 + 1e-12)
    g = a.drag.integrand(np.tan(np.linspace(-math.atan(a.max_slope), math.atan(a.max_slope), 2001)), measure)
    deficit = b.torque - lam * b.force_x
    assert -1e-9 * a.torque <= deficit <= D * (g.max() - g.min()) * (lam + dz / 2) * dz**2 / 8
    # The discrete corner sits at a node next to lambda; psi differs by the misplaced part of one cell.
    assert abs(b.vertex_depth_fraction - a.vertex_depth_fraction) <= dz / H + 1e-12
    p_top = a.slope[0]
    assert abs(b.width_fraction - a.width_fraction) <= (abs(p_top) * dz + 1e-3) / H
    jump = np.ptp(a.slope)
    assert np.max(np.abs(b.psi - a.sample(b.depth))) <= jump * dz + 1e-3 * H
    # Away from the corner cell every slope is the Euler-Lagrange one (SLSQP stops within its tolerance).
    clear = (b.depth[1:] < lam - dz) | (b.depth[:-1] > lam + dz)
    expected = (a.sample(b.depth[1:]) - a.sample(b.depth[:-1])) / dz
    np.testing.assert_allclose(b.slope[clear], expected[clear], atol=1e-3 * (1 + abs(p_top)))


def test_force_target_mode_both_solvers():
    drag = v.pulled_drag()
    top = v.euler_lagrange_curve(H, D, "dz", n_cells=50)
    g_top, g_bot = drag.integrand(top.slope[0], "dz"), drag.integrand(top.slope[-1], "dz")
    lam = 0.4 * H
    target = D * (g_top * lam**2 + g_bot * (H**2 - lam**2)) / 2  # the F_x that puts the corner at 0.4 H
    a = v.euler_lagrange_curve(H, D, "dz", force_target=target)
    b = v.direct_curve(H, D, "dz", force_target=target, n_cells=N_DIRECT)
    assert a.force_x == pytest.approx(target, rel=1e-12)
    assert a.multiplier == pytest.approx(lam, rel=1e-10)
    assert b.force_x == pytest.approx(target, rel=1e-9)
    assert b.torque >= a.torque * (1 - 1e-12)
    assert b.torque == pytest.approx(a.torque, rel=1e-3)
    assert abs(b.vertex_depth_fraction - 0.4) <= 1 / N_DIRECT + 1e-12
    assert abs(b.multiplier - a.multiplier) <= H / N_DIRECT  # only the corner cell pins lambda in the discrete problem
    with pytest.raises(ValueError, match="reach only"):
        v.euler_lagrange_curve(H, D, "dz", force_target=10 * target)


# --- the pulled triangle -------------------------------------------------------------------------


def _bars(width, depth):
    """(alpha, length, z-extent, depth of its ends) of the two bars, from the medium directly."""
    out = []
    for (x0, z0), (x1, z1) in (((0.0, 0.0), (width, depth)), ((width, depth), (0.0, H))):
        p = (x1 - x0) / (z1 - z0)
        out.append((float(alpha_x(beta_of_slope(p))), math.hypot(x1 - x0, z1 - z0), z1 - z0, z0, z1))
    return out


@pytest.mark.parametrize("width", [0.177, -0.3, 0.0])
@pytest.mark.parametrize("depth", [0.01, 0.3, 0.62, 0.99])
def test_pulled_triangle_segment_forces_match_closed_form(width, depth):
    n = 45
    F, tau = v.pulled_triangle_loads(H, width, D, depth, segments_per_bar=n)
    Fc, tauc = v.pulled_triangle_closed_form(H, width, D, depth, "ds")
    # Independent closed form of eqs. 2.18-2.19 with ds = (L / dz) dz on each straight bar.
    bars = _bars(width, depth)
    F_ref = sum(a * D * (L / dz) * (z1**2 - z0**2) / 2 for a, L, dz, z0, z1 in bars)
    tau_ref = sum(a * D * (L / dz) * (z1**3 - z0**3) / 3 for a, L, dz, z0, z1 in bars)
    assert (Fc, tauc) == pytest.approx((F_ref, tau_ref), rel=1e-13)
    assert F == pytest.approx(F_ref, rel=1e-12)  # the midpoint rule is exact for z
    # For z^2 each segment of z-extent h misses h^3/12: exactly alpha D L dz^2 / (12 n^2) per bar.
    tau_mid = tau_ref - sum(a * D * L * dz**2 / (12 * n**2) for a, L, dz, z0, z1 in bars)
    assert tau == pytest.approx(tau_mid, rel=1e-12)


def test_straight_vertical_bar_closed_form():
    a = float(alpha_x(math.pi / 2))
    F, tau = v.pulled_triangle_closed_form(H, 0.0, D, 0.37, "ds")
    assert (F, tau) == pytest.approx((a * D * H**2 / 2, a * D * H**3 / 3), rel=1e-13)
    assert F / tau == pytest.approx(1.5 / H, rel=1e-13)
    Fdz, taudz = v.pulled_triangle_closed_form(H, 0.0, D, 0.37, "dz")
    assert (Fdz, taudz) == pytest.approx((F, tau), rel=1e-13)  # ds = dz on a vertical line
    Fk, tauk = v.pulled_triangle_loads(H, 0.0, D, 0.5, segments_per_bar=200)
    assert Fk == pytest.approx(F, rel=1e-12)
    assert tauk == pytest.approx(tau, rel=1e-5)


def test_pulled_triangle_scaling_laws():
    F, tau = v.pulled_triangle_loads(H, 0.2, D, 0.4)
    F2, tau2 = v.pulled_triangle_loads(H, 0.2, 3 * D, 0.4)
    assert (F2, tau2) == pytest.approx((3 * F, 3 * tau), rel=1e-13)  # linear in the tread width
    Fs, taus = v.pulled_triangle_loads(2.5 * H, 0.5, D, 1.0)  # geometrically similar, B = 2.5
    assert (Fs, taus) == pytest.approx((2.5**2 * F, 2.5**3 * tau), rel=1e-12)
    Fm, taum = v.pulled_triangle_loads(H, 0.2, D, 0.4, gravity=3.71)
    assert (Fm, taum) == pytest.approx((F * 3.71 / EARTH_GRAVITY, tau * 3.71 / EARTH_GRAVITY), rel=1e-12)  # zeta ~ g


def test_mirror_symmetry_only_without_the_asymmetric_term():
    sym = Medium("symmetric", GENERIC_SAND.A, GENERIC_SAND.B, GENERIC_SAND.C, np.zeros((3, 2)))
    assert v.pulled_triangle_loads(H, 0.25, D, 0.4, medium=sym) == pytest.approx(
        v.pulled_triangle_loads(H, -0.25, D, 0.4, medium=sym), rel=1e-13
    )
    Fp, _ = v.pulled_triangle_loads(H, 0.25, D, 0.4)
    Fm, _ = v.pulled_triangle_loads(H, -0.25, D, 0.4)
    assert abs(Fp - Fm) > 1e-3 * Fp  # the generic sand's D_{1,0} term tells the two sides apart


def test_printed_beta_turns_every_element_by_90_degrees():
    F, _ = v.pulled_triangle_loads(H, 0.0, D, 0.5, beta_convention="printed")
    a_flat = float(alpha_x(0.0))  # eq. 2.20 as printed: a vertical bar is treated as a horizontal plate
    assert F == pytest.approx(a_flat * D * H**2 / 2, rel=1e-12)


def test_pulled_triangle_dataset():
    depths = np.linspace(0.1, 0.9, 9)
    ds = v.pulled_triangle_dataset(H, 0.18, D, depths, segments_per_bar=20)
    assert ds["F_x"].dims == ("vertex_depth_fraction",)
    for name in ("F_x", "tau", "ratio", "F_x_dz", "tau_dz", "ratio_dz", "vertex_depth"):
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
    np.testing.assert_allclose(ds["ratio"], ds["F_x"] / ds["tau"], rtol=1e-14)
    np.testing.assert_allclose(ds["vertex_depth"], depths * H)
    best = ds.attrs["optimum_vertex_depth_fraction"]
    i = int(np.argmax(ds["ratio"].values))
    assert depths[max(i - 1, 0)] <= best <= depths[min(i + 1, depths.size - 1)]
    assert ds.attrs["optimum_ratio"] >= float(ds["ratio"].max())
    F, tau = v.pulled_triangle_loads(H, 0.18, D, best * H, segments_per_bar=20)
    assert F / tau == pytest.approx(ds.attrs["optimum_ratio"], rel=1e-12)


def test_default_width_is_the_variational_result():
    ds = v.pulled_triangle_dataset(H, None, D, [0.3, 0.5], segments_per_bar=5)
    curve = v.euler_lagrange_curve(H, 1.0, "dz")
    assert ds.attrs["width"] == pytest.approx(curve.width_fraction * H, rel=1e-12)


# --- datasets, driver ----------------------------------------------------------------------------


def test_optimum_curve_dataset_and_driver(tmp_path):
    paths = write_triangle_pulled(tmp_path, n_depths=5, segments_per_bar=8, n_cells_el=60, n_cells_direct=16)
    for key in ("pulled", "optimum_curve", "fig_2_17", "fig_2_19", "fig_2_20", "summary_csv", "summary_md"):
        assert paths[key].exists() and paths[key].stat().st_size > 0
    for key in ("fig_2_17", "fig_2_19", "fig_2_20"):
        assert paths[key].with_suffix(".pdf").exists()
    assert not list(tmp_path.glob("*.part"))
    curves = xr.load_dataset(paths["optimum_curve"])
    pulled = xr.load_dataset(paths["pulled"])
    assert [str(s) for s in curves["measure_name"].values] == list(v.MEASURES)
    assert curves["psi_direct"].dims == ("measure", "depth") and curves["depth"].size == 17
    assert curves["psi_direct"].encoding.get("zlib") and pulled["F_x"].encoding.get("zlib")
    el_dz = v.euler_lagrange_curve(H, D, "dz", n_cells=60)
    np.testing.assert_allclose(
        curves["psi_euler_lagrange"].isel(measure=0), el_dz.sample(curves["depth"].values), atol=1e-12
    )
    assert curves.attrs["width_fraction_euler_lagrange_dz"] == pytest.approx(el_dz.width_fraction, rel=1e-12)
    assert pulled.attrs["width"] == pytest.approx(el_dz.width_fraction * H, rel=1e-12)
    lines = paths["summary_csv"].read_text().splitlines()
    assert lines[0] == "quantity,solver,measure,ours,thesis,difference"
    assert len(lines) == 1 + 8 + 4
    md = paths["summary_md"].read_text()
    assert "0.15" in md and "0.40" in md and "0.30" in md
