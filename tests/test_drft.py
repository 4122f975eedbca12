"""Dynamic RFT (Agarwal, Karsai, Goldman & Kamrin 2021, eq. 4): the two terms, their limits, the NumPy twin."""

import math

import numpy as np
import pytest
from reference import dynamic_segment_forces_numpy, segment_forces_numpy

from rftcore.api.packing import pack
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.kernels.forces import dynamic_wheel_loads, rft_wheel_loads, segment_chunks, wheel_loads, wheel_rhs
from rftcore.kernels.layout import (
    N_PARAMS,
    P_DRAWBAR,
    P_DRFT_INERTIA,
    P_DRFT_RADIUS,
    P_DRFT_SURFACE_DROP,
    P_GRAVITY,
    P_MASS,
    P_OMEGA,
    P_SPRING_MASS,
    P_WIDTH,
)
from rftcore.model.geometry import cylinder, four_spoke
from rftcore.model.media import GENERIC_SAND, MEDIA

rng = np.random.default_rng(2021)


def _plate(n=40, length=0.04):
    """A horizontal thin bar (beta = 0) of ``length`` m centred on the axle, as kernel arrays."""
    x = (np.arange(n) + 0.5) / n * length - length / 2
    return dict(
        seg_x=x,
        seg_z=np.zeros(n),
        seg_cos2b=np.ones(n),
        seg_sin2b=np.zeros(n),
        seg_len=np.full(n, length / n),
        seg_nx=np.zeros(n),
        seg_nz=np.zeros(n),
        solid=False,
    )


def _params(omega=0.0, width=0.02, inertia=0.0, drop=0.0, radius=0.1, gravity=9.81):
    p = np.zeros(N_PARAMS)
    p[[P_OMEGA, P_WIDTH, P_GRAVITY, P_DRFT_INERTIA, P_DRFT_SURFACE_DROP, P_DRFT_RADIUS]] = (
        omega,
        width,
        gravity,
        inertia,
        drop,
        radius,
    )
    return p


def _loads(arrays, state, params, t=0.0):
    edges, bounds = segment_chunks(
        arrays["seg_x"], arrays["seg_z"], arrays["seg_cos2b"], arrays["seg_sin2b"], arrays["seg_len"]
    )
    coeffs = GENERIC_SAND.kernel_coefficients(params[P_GRAVITY])
    a = arrays
    return np.array(
        wheel_loads(
            t,
            state,
            a["seg_x"],
            a["seg_z"],
            a["seg_cos2b"],
            a["seg_sin2b"],
            a["seg_len"],
            a["seg_nx"],
            a["seg_nz"],
            edges,
            bounds,
            a["solid"],
            params,
            coeffs,
        )
    )


def test_inertial_term_alone_scales_as_normal_speed_squared():
    # a plate intruding straight down at fixed depth: the RFT part is rate independent, the added force
    # lambda rho v^2 A quadruples when the speed doubles, and it pushes up (against the intrusion)
    plate, depth, lam_rho, width = _plate(), 0.03, 1.1 * 638.0, 0.02
    added = []
    for v in (0.2, 0.4, 0.8):
        state = np.array([0.0, -v, 0.0, -depth, 0.0])
        quasi = _loads(plate, state, _params(width=width))
        dyn = _loads(plate, state, _params(width=width, inertia=lam_rho))
        added.append(dyn - quasi)
    added = np.array(added)
    np.testing.assert_allclose(added[1, 1] / added[0, 1], 4.0, rtol=1e-9)  # a difference of two loads
    np.testing.assert_allclose(added[2, 1] / added[1, 1], 4.0, rtol=1e-9)
    np.testing.assert_allclose(added[0, 1], lam_rho * 0.2**2 * 0.04 * width, rtol=1e-9)
    assert np.all(np.abs(added[:, 0]) < 1e-12 * added[:, 1])  # along the normal only


def test_inertial_term_acts_only_below_the_surface_and_into_the_sand():
    plate = _plate()
    p = _params(inertia=1000.0)
    above = _loads(plate, np.array([0.0, -0.5, 0.0, 0.01, 0.0]), p)  # plate 1 cm above the sand
    assert np.all(above == 0.0)
    _, arrays = _cylinder_arrays(0.1, 64)
    rising = np.array([0.0, 0.5, 0.0, 0.1 - 0.02, 0.0])  # a solid wheel pulled up: no face leads, no force
    assert np.all(_loads(arrays, rising, _params(inertia=1000.0)) == 0.0)


def _cylinder_arrays(radius=0.1, n=200):
    cyl = cylinder(radius, n_segments=n)
    return cyl, dict(
        seg_x=cyl.x,
        seg_z=cyl.z,
        seg_cos2b=np.cos(2 * cyl.beta),
        seg_sin2b=np.sin(2 * cyl.beta),
        seg_len=cyl.length,
        seg_nx=cyl.normal_x,
        seg_nz=cyl.normal_z,
        solid=True,
    )


def test_surface_drop_vanishes_as_omega_goes_to_zero():
    radius = 0.1
    _, arrays = _cylinder_arrays(radius)
    diffs = []
    for omega in (1.0, 0.1, 0.01):
        state = np.array([0.4 * omega * radius, 0.0, 0.0, radius - 0.02, 0.0])  # 2 cm sinkage, 60 % slip
        quasi = _loads(arrays, state, _params(omega=omega))
        drop = _loads(arrays, state, _params(omega=omega, drop=1.0, radius=radius))
        diffs.append(np.abs(drop - quasi).max() / np.abs(quasi).max())
    assert diffs[0] > 1e-3  # the term does something at omega / omega_0 = 0.14 ...
    assert diffs[1] < diffs[0] / 50 and diffs[2] < diffs[1] / 50  # ... and goes as omega^2 (dh = r^2 omega^2 / g)
    assert diffs[2] < 1e-5


def test_surface_drop_weakens_the_support():
    # the rear half of the contact zone loses depth: less lift at the same state (more sinkage, Fig. 5B)
    radius, omega = 0.1, 6.0
    _, arrays = _cylinder_arrays(radius)
    state = np.array([0.5 * omega * radius, 0.0, 0.0, radius - 0.03, 0.0])
    quasi = _loads(arrays, state, _params(omega=omega))
    drop = _loads(arrays, state, _params(omega=omega, drop=1.0, radius=radius))
    assert 0 < drop[1] < quasi[1]


@pytest.mark.parametrize("design", ["four_spoke", "cylinder"])
def test_dynamic_kernel_matches_numpy_twin(design):
    geometry = four_spoke(math.radians(150), 0.1, segments_per_bar=20) if design == "four_spoke" else None
    if geometry is None:
        geometry, _ = _cylinder_arrays(0.1, 120)
    conditions = Conditions(omega=7.0, mass=2.0, width=0.02)  # the twin knows Table 1.1 only
    smoothing = 1e-3 if geometry.solid else 0.0
    args = pack([geometry], [conditions], SolverSettings(contact_smoothing=smoothing))
    r = geometry.outer_radius
    for _ in range(6):
        t = rng.uniform(0, 1)
        state = np.array([rng.uniform(0, 0.5), rng.uniform(-0.2, 0.1), 0.0, r - rng.uniform(0.01, 0.05), 0.0])
        params = args["params"][0].copy()
        params[[P_DRFT_INERTIA, P_DRFT_SURFACE_DROP, P_DRFT_RADIUS]] = (900.0, 1.0, r)
        got = dynamic_wheel_loads(
            t,
            state,
            args["seg_x"],
            args["seg_z"],
            args["seg_cos2b"],
            args["seg_sin2b"],
            args["seg_len"],
            args["seg_nx"],
            args["seg_nz"],
            geometry.solid,
            params,
            args["coeffs"][0],
        )
        x, z, fx, fz = dynamic_segment_forces_numpy(t, state, geometry, conditions, r, 900.0, 1.0, smoothing)
        torque = np.sum((x - state[2]) * fz - (z - state[3]) * fx)
        scale = np.abs(fz).sum() + 1e-9
        np.testing.assert_allclose(got, [fx.sum(), fz.sum(), torque], rtol=0, atol=1e-9 * scale)


def test_both_terms_off_is_quasi_static_rft():
    # the dynamic law with both terms 0 is RFT (the NumPy twin of the thesis' law); wheel_loads takes its
    # unchanged quasi-static path then (bit-identity of every study: benchmarks/compare_results.py)
    geometry = four_spoke(math.radians(200), 0.1, segments_per_bar=20)
    conditions = Conditions(omega=5.0, mass=2.0, width=0.02)
    args = pack([geometry], [conditions], SolverSettings())
    state = np.array([0.2, -0.05, 0.0, 0.07, 0.0])
    params = args["params"][0]
    assert params[P_DRFT_INERTIA] == 0.0 and params[P_DRFT_SURFACE_DROP] == 0.0
    kernel = [args[k] for k in ("seg_x", "seg_z", "seg_cos2b", "seg_sin2b", "seg_len", "seg_nx", "seg_nz")]
    got = dynamic_wheel_loads(0.3, state, *kernel, False, params, args["coeffs"][0])
    x, z, fx, fz = segment_forces_numpy(0.3, state, geometry, conditions)
    torque = np.sum((x - state[2]) * fz - (z - state[3]) * fx)
    np.testing.assert_allclose(got, [fx.sum(), fz.sum(), torque], rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("terms", [(0.0, 0.0), (900.0, 0.0), (0.0, 1.0), (900.0, 1.0)])
def test_right_hand_side_and_wheel_loads_choose_the_same_law(terms):
    # wheel_rhs picks the law itself (a speed matter, docs/model.md "Speed"): it must pick what wheel_loads does
    geometry, _ = _cylinder_arrays(0.1, 120)
    args = pack([geometry], [Conditions(omega=6.0, mass=2.0, width=0.02, drawbar=0.3)], SolverSettings())
    params = args["params"][0].copy()
    params[[P_DRFT_INERTIA, P_DRFT_SURFACE_DROP, P_DRFT_RADIUS]] = (*terms, 0.1)
    kernel = [args[k] for k in ("seg_x", "seg_z", "seg_cos2b", "seg_sin2b", "seg_len", "seg_nx", "seg_nz")]
    chunks = segment_chunks(*kernel[:5])
    state = np.array([0.3, -0.05, 0.0, 0.07, 0.0])
    loads = wheel_loads(0.2, state, *kernel, *chunks, True, params, args["coeffs"][0])
    plain = rft_wheel_loads(0.2, state, *kernel, *chunks, True, params, args["coeffs"][0])
    dynamic = dynamic_wheel_loads(0.2, state, *kernel, True, params, args["coeffs"][0])
    assert loads == (plain if terms == (0.0, 0.0) else dynamic)
    assert terms == (0.0, 0.0) or not np.allclose(plain, dynamic, rtol=1e-6)  # the case tells the laws apart
    out = np.empty(5)
    wheel_rhs(0.2, state, out, *kernel, *chunks, True, params, args["coeffs"][0])
    mass, g = params[P_MASS], params[P_GRAVITY]
    expected = [
        (loads[0] - params[P_DRAWBAR]) / mass,
        (loads[1] - mass * g + params[P_SPRING_MASS] * g) / mass,
        state[0],
        state[1],
        params[P_OMEGA] * loads[2],
    ]
    np.testing.assert_array_equal(out, expected)


def test_conditions_reject_bad_dynamic_settings():
    with pytest.raises(ValueError, match="drft_lambda"):
        Conditions(omega=1.0, mass=1.0, width=0.1, drft_lambda=1.0).validate()  # generic: no bulk density
    with pytest.raises(ValueError, match="drft_surface_drop"):
        Conditions(omega=1.0, mass=1.0, width=0.1, drft_surface_drop=-1.0).validate()
    ok = Conditions(omega=1.0, mass=1.0, width=0.1, medium=MEDIA["poppy_lp"], drft_lambda=1.0).validate()
    assert ok.drft_inertia() == 638.0


@pytest.mark.parametrize("design", ["cylinder", "four_spoke"])
def test_per_segment_forces_are_the_simulated_loads_with_the_surface_drop_on(design):
    # segment_forces (animations, per-segment plots) under dynamic RFT: each segment's force as the NumPy twin
    # computes it, over the whole wheel's contact zone, so that they sum to what the simulation integrates
    from rftcore.kernels.forces import segment_forces

    geometry = four_spoke(math.radians(150), 0.1, segments_per_bar=20) if design == "four_spoke" else None
    if geometry is None:
        geometry, _ = _cylinder_arrays(0.1, 120)
    conditions = Conditions(omega=7.0, mass=2.0, width=0.02)
    smoothing = 1e-3 if geometry.solid else 0.0
    args = pack([geometry], [conditions], SolverSettings(contact_smoothing=smoothing))
    r = geometry.outer_radius
    params = args["params"][0].copy()
    params[[P_DRFT_INERTIA, P_DRFT_SURFACE_DROP, P_DRFT_RADIUS]] = (900.0, 1.0, r)
    kernel = [args[k] for k in ("seg_x", "seg_z", "seg_cos2b", "seg_sin2b", "seg_len", "seg_nx", "seg_nz")]
    t, state = 0.3, np.array([0.3, -0.05, 0.0, r - 0.03, 0.0])
    per = segment_forces(t, state, *kernel, geometry.solid, params, args["coeffs"][0])
    _, _, fx, fz = dynamic_segment_forces_numpy(t, state, geometry, conditions, r, 900.0, 1.0, smoothing)
    scale = np.abs(fz).sum()
    np.testing.assert_allclose(per[:, 4], fx, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(per[:, 5], fz, rtol=0, atol=1e-9 * scale)
    whole = dynamic_wheel_loads(t, state, *kernel, geometry.solid, params, args["coeffs"][0])
    np.testing.assert_allclose(per[:, 4:].sum(axis=0), whole[:2], rtol=1e-12)
