"""The Dormand-Prince integrator against SciPy's RK45 and its own continuous extension."""

import math

import numpy as np
import pytest
from reference import average_scipy, rhs_numpy
from scipy.integrate import solve_ivp

from rftcore import Conditions, SolverSettings, simulate
from rftcore.api.packing import pack
from rftcore.api.trajectory import run_path
from rftcore.kernels.batch import run_trajectory
from rftcore.kernels.integrator import _A, _B, _BI, _C, _E, _error_norm, _lowest_depth
from rftcore.kernels.layout import (
    M_IDEPTH,
    M_IZ,
    M_T,
    N_SOLVER,
    S_ATOL,
    S_MAX_STEPS,
    S_REFINE,
    S_RTOL,
    S_T_END,
    S_Z_FLOOR,
)
from rftcore.model.geometry import WheelGeometry


def test_continuous_extension_ends_on_the_fifth_order_step():
    # ntrp45 at s = 1 must reproduce ynew = y + h sum b_j K_j
    b = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0])
    np.testing.assert_allclose(_BI.sum(axis=1), b, atol=1e-15)


def test_the_tableau_meets_the_dormand_prince_order_conditions():
    # Dormand & Prince (1980), the tableau of ode45: row sums give the nodes, the 5th-order weights integrate
    # c^k exactly for k <= 4 and (b . A c) = 1/6, and the 4th-order weights b - E (with the FSAL stage at c = 1)
    # integrate c^k for k <= 3, so E sums to 0
    A = np.zeros((7, 7))
    A[:6, :5] = _A
    A[6, :6] = _B  # the 7th stage is the step's end (first same as last)
    c = np.append(_C, 1.0)
    np.testing.assert_allclose(A.sum(axis=1), c, atol=1e-15)
    b5 = np.append(_B, 0.0)
    for k in range(5):
        assert b5 @ c**k == pytest.approx(1.0 / (k + 1), abs=1e-15)
    assert b5 @ (A @ c) == pytest.approx(1.0 / 6.0, abs=1e-15)
    assert b5 @ (A @ c**2) == pytest.approx(1.0 / 12.0, abs=1e-15)
    assert b5 @ (c * (A @ c)) == pytest.approx(1.0 / 8.0, abs=1e-15)
    b4 = b5 - _E
    for k in range(4):
        assert b4 @ c**k == pytest.approx(1.0 / (k + 1), abs=1e-15)
    assert _E.sum() == pytest.approx(0.0, abs=1e-16)


def test_error_norm_is_odes45_weighted_max_norm():
    rng = np.random.default_rng(45)
    for _ in range(200):
        y, ynew = rng.normal(0, 1, (2, 5)) * 10.0 ** rng.uniform(-8, 2, (2, 5))
        K = rng.normal(0, 1, (7, 5))
        threshold = 10.0 ** rng.uniform(-6, 0)
        twin = np.max(np.abs(_E @ K) / np.maximum(np.maximum(np.abs(y), np.abs(ynew)), threshold))
        assert _error_norm(y, ynew, K, threshold) == pytest.approx(twin, rel=1e-12)


@pytest.mark.parametrize("n_body", [1, 3, 4, 7, 12, 201])
def test_lowest_depth_matches_its_twin(n_body):
    # the depth of the lowest body vertex (the sinkage average's integrand), bit for bit: the kernel keeps four
    # running minima, the twin takes one
    rng = np.random.default_rng(n_body)
    for _ in range(50):
        x, z = rng.normal(0.0, 0.2, (2, n_body))
        t, omega, z_axle = rng.uniform(0, 10), rng.uniform(-8, 8), rng.uniform(-0.2, 0.3)
        c, s = math.cos(omega * t), math.sin(omega * t)
        twin = max(0.0, -(z_axle + np.min(-s * x + c * z)))
        assert _lowest_depth(t, np.array([0.0, 0.0, 0.0, z_axle, 0.0]), x, z, omega) == twin


def sliding_plate():
    """One horizontal plate, not rotating, dragged through the sand: a smooth ODE (v_x > 0 throughout)."""
    g = WheelGeometry(
        "plate",
        np.array([0.0]),
        np.array([0.0]),
        np.array([0.0]),
        np.array([0.05]),
        np.array([0.0]),
        np.array([0.0]),
        False,
        0.05,
        0.025,
    )
    c = Conditions(omega=1e-300, mass=2.0, width=0.05, gravity=9.81, initial_axle_height=-0.02)
    return g, c


def test_smooth_problem_matches_solve_ivp():
    g, c = sliding_plate()
    y0 = np.array([1.5, 0.0, 0.0, -0.02, 0.0])
    t_end = 0.05
    a = pack([g], [c], SolverSettings())
    solver = np.zeros(N_SOLVER)
    solver[[S_T_END, S_RTOL, S_ATOL, S_REFINE, S_MAX_STEPS, S_Z_FLOOR]] = (t_end, 1e-10, 1e-13, 4, 10**6, -10)
    code, n, t, y, *_ = run_trajectory(
        y0,
        solver,
        a["body_x"],
        a["body_z"],
        *(a[k] for k in ("seg_x", "seg_z", "seg_cos2b", "seg_sin2b", "seg_len", "seg_nx", "seg_nz")),
        a["solid"][0],
        a["params"][0],
        a["coeffs"][0],
        16,
        100000,
    )
    assert code == 0
    t, y = t[:n], y[:n]
    assert np.all(y[:, 0] > 0.1)  # stays on the smooth branch
    assert y[-1, 0] < 1.4 and abs(y[-1, 3] + 0.02) > 1e-4  # and really moves
    ref = solve_ivp(rhs_numpy, (0, t_end), y0, method="RK45", rtol=1e-12, atol=1e-14, dense_output=True, args=(g, c))
    np.testing.assert_allclose(y, ref.sol(t).T, rtol=1e-8, atol=1e-11)


def test_mars_wheel_agrees_with_scipy_rk45(mars_earth):
    (geometry, conditions), _ = mars_earth
    v_ref, p_ref, _ = average_scipy(geometry, conditions, duration=25.0, crossings=(3, 6))
    thesis = simulate(geometry, conditions, SolverSettings(duration=25.0))
    # different correct DP implementations agree to ~1e-5 here (model notes); allow 1e-4
    assert thesis.v_avg == pytest.approx(v_ref, rel=1e-4)
    assert thesis.power_avg == pytest.approx(p_ref, rel=1e-4)
    # the Mars wheel settles before the 3rd crossing, so the exact mode's late window agrees too
    exact = simulate(geometry, conditions, SolverSettings(averaging="exact"))
    assert exact.status == 0 and exact.n_markers >= 9
    assert exact.v_avg == pytest.approx(v_ref, rel=1e-4)
    assert exact.power_avg == pytest.approx(p_ref, rel=1e-4)


def test_trajectory_markers_are_upward_crossings(mars_earth):
    (geometry, conditions), _ = mars_earth
    t, y, _, lin, ev, code = run_path(geometry, conditions, SolverSettings(duration=25.0))
    lin_t, ev_t = lin[:, M_T], ev[:, M_T]
    assert code == 0 and len(lin_t) == len(ev_t) >= 6
    np.testing.assert_allclose(lin_t, ev_t, atol=0.05)
    vz_at = np.interp(ev_t, t, y[:, 1])
    assert np.all(np.abs(vz_at) < 1e-3)
    # one marker per quarter turn at theta = 150 deg (model notes)
    np.testing.assert_allclose(np.diff(ev_t)[2:], (math.pi / 2) / conditions.omega, rtol=1e-3)
    # the markers' integrals of the axle height and of the lowest point's depth (the sinkage averages, eqs.
    # 1.17-1.20 for z) are the trapezoid rule over the output points, read at the marker time
    depth = np.array(
        [_lowest_depth(ti, yi, geometry.vertices[:, 0].copy(), geometry.vertices[:, 1].copy(), conditions.omega)
         for ti, yi in zip(t, y)]
    )  # fmt: skip
    for column, f in ((M_IZ, y[:, 3]), (M_IDEPTH, depth)):
        integral = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(t) * (f[1:] + f[:-1]))])
        for markers in (lin, ev):
            scale = np.abs(integral).max()
            np.testing.assert_allclose(markers[:, column], np.interp(markers[:, M_T], t, integral), atol=1e-12 * scale)
