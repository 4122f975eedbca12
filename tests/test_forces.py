"""The Numba right-hand side against the NumPy twin of eqs. 1.9-1.16, and the force limits."""

import math
from dataclasses import replace

import numpy as np
import pytest
from conftest import DEG
from reference import rhs_numpy, segment_forces_numpy

from rftcore import Conditions, cylinder, four_spoke, superball, triangle_wheel
from rftcore.api.packing import pack
from rftcore.api.settings import SolverSettings
from rftcore.kernels.forces import CHUNK_MAX, CHUNK_MIN, segment_chunks, segment_forces, wheel_rhs

rng = np.random.default_rng(7)
KERNEL_KEYS = ("seg_x", "seg_z", "seg_cos2b", "seg_sin2b", "seg_len", "seg_nx", "seg_nz")


def kernel_args(geometry, conditions, smoothing=0.0, direction_smoothing=0.0):
    a = pack(
        [geometry], [conditions], SolverSettings(contact_smoothing=smoothing, direction_smoothing=direction_smoothing)
    )
    return tuple(a[k] for k in KERNEL_KEYS) + (a["solid"][0], a["params"][0], a["coeffs"][0])


def numba_rhs(t, state, args):
    out = np.empty(5)
    wheel_rhs(t, state, out, *args[:7], *segment_chunks(*args[:5]), *args[7:])
    return out


def uneven_bars():
    """The four-spoke with one straight bar split into segments of two lengths (as an outline's edge may be): the
    chunk is then not straight, and each segment's own length must enter its force."""
    g = four_spoke(200 * DEG, 0.25)
    length = g.length.copy()
    length[:45] *= np.where(np.arange(45) % 2 == 0, 1.2, 0.8)  # bar 0: 45 segments of one attack angle
    return replace(g, design="uneven bars", length=length)


CASES = [
    (four_spoke(150 * DEG, 0.1), Conditions(omega=25 * DEG, mass=50.0, width=0.2, gravity=3.71, drawbar=0.5)),
    (four_spoke(250 * DEG, 0.25), Conditions(omega=5.0, mass=68.0, width=0.05, drawbar=-3.0, spring_mass=2.0)),
    (triangle_wheel(0.4, 1.0, 0.15), Conditions(omega=4.0, mass=68.0, width=0.05)),
    (superball(0.5, 0.2, 120), Conditions(omega=2.0, mass=20.0, width=0.1)),
    (superball(2.5, 0.2, 120), Conditions(omega=2.0, mass=20.0, width=0.1, gravity=1.62)),
    (uneven_bars(), Conditions(omega=5.0, mass=68.0, width=0.05)),
]


@pytest.mark.parametrize("geometry, conditions", CASES, ids=lambda v: getattr(v, "design", ""))
def test_rhs_matches_numpy_twin(geometry, conditions):
    args = kernel_args(geometry, conditions)
    r = geometry.outer_radius
    for _ in range(25):
        t = rng.uniform(0, 20)
        state = np.array(
            [rng.normal(0, 0.3), rng.normal(0, 0.1), rng.uniform(-1, 1), rng.uniform(-r, r), rng.uniform(0, 50)]
        )
        ours = numba_rhs(t, state, args)
        ref = rhs_numpy(t, state, geometry, conditions)
        scale = np.array([abs(ref[0]) + 1, abs(ref[1]) + 1, 1, 1, abs(ref[4]) + 1])
        np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-12 * scale.max())


@pytest.mark.parametrize("geometry, conditions", CASES, ids=lambda v: getattr(v, "design", ""))
def test_rhs_matches_numpy_twin_at_the_surface(geometry, conditions):
    """Axle heights where only the lowest few segments touch: the chunk skip must not drop them."""
    args = kernel_args(geometry, conditions)
    touching = 0
    for _ in range(40):
        t = rng.uniform(0, 20)
        c, s = math.cos(conditions.omega * t), math.sin(conditions.omega * t)
        lowest = np.min(-s * geometry.x + c * geometry.z)
        state = np.array(
            [rng.normal(0, 0.3), rng.normal(0, 0.1), 0.0, -lowest - rng.uniform(0, 0.02) * geometry.outer_radius, 0.0]
        )
        ours = numba_rhs(t, state, args)
        ref = rhs_numpy(t, state, geometry, conditions)
        touching += np.any(segment_forces_numpy(t, state, geometry, conditions)[3] != 0)
        scale = np.array([abs(ref[0]) + 1, abs(ref[1]) + 1, 1, 1, abs(ref[4]) + 1])
        np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-12 * scale.max())
    assert touching >= 20


@pytest.mark.parametrize(
    "geometry", [c[0] for c in CASES] + [four_spoke(200 * DEG, 0.1, segments_per_bar=7)], ids=lambda g: g.design
)
def test_segment_chunks_cover_the_wheel_and_bound_their_midpoints(geometry):
    a = pack([geometry], [Conditions(omega=1.0, mass=1.0, width=0.1)], SolverSettings())
    edges, bounds = segment_chunks(*(a[k] for k in KERNEL_KEYS[:5]))
    sizes = np.diff(edges)
    assert edges[0] == 0 and edges[-1] == geometry.n_segments and np.all(sizes > 0)
    assert np.all(sizes <= CHUNK_MAX)
    assert np.all(sizes[:-1] >= min(CHUNK_MIN, geometry.n_segments))
    for q in range(len(sizes)):
        x, z = geometry.x[edges[q] : edges[q + 1]], geometry.z[edges[q] : edges[q + 1]]
        assert np.all(np.hypot(x - bounds[q, 0], z - bounds[q, 1]) <= bounds[q, 2])
    if geometry.design == "uneven bars":  # one attack angle, two lengths: not a straight chunk
        uneven = edges[:-1] < 45
        assert np.all(bounds[uneven, 3] == 0.0) and np.all(bounds[~uneven, 3] == 1.0)
    elif geometry.design in ("four-spoke", "triangle") and geometry.parameters["segments_per_bar"] >= CHUNK_MIN:
        np.testing.assert_array_equal(sizes, geometry.parameters["segments_per_bar"])  # one chunk per bar


@pytest.mark.parametrize("geometry, conditions", CASES[:2] + CASES[3:4], ids=lambda v: getattr(v, "design", ""))
@pytest.mark.parametrize("eps", [1e-3, 0.05])
def test_direction_smoothing_matches_numpy_twin(geometry, conditions, eps):
    """gamma from v / sqrt(|v|^2 + eps^2).

    The twin weights the terms linear in cos/sin(gamma) by |v| / sqrt(|v|^2 + eps^2).
    """
    args = kernel_args(geometry, conditions, direction_smoothing=eps)
    plain = kernel_args(geometry, conditions)
    r = geometry.outer_radius
    changed = 0
    for _ in range(20):
        t = rng.uniform(0, 20)
        state = np.array([rng.normal(0, 0.1), rng.normal(0, 0.05), 0.0, rng.uniform(-r, 0.5 * r), 0.0])
        ours = numba_rhs(t, state, args)
        ref = rhs_numpy(t, state, geometry, conditions, direction_smoothing=eps)
        scale = np.array([abs(ref[0]) + 1, abs(ref[1]) + 1, 1, 1, abs(ref[4]) + 1])
        np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-12 * scale.max())
        changed += not np.allclose(ours, numba_rhs(t, state, plain), rtol=1e-9, atol=0)
    assert changed > 0  # the regularisation does act


@pytest.mark.parametrize("smoothing", [1e-3, 0.05])
def test_contact_smoothing_matches_numpy_twin(smoothing):
    geometry, conditions = cylinder(0.1, 80), Conditions(omega=0.5, mass=5.0, width=0.15)
    args = kernel_args(geometry, conditions, smoothing)
    for _ in range(20):
        t = rng.uniform(0, 5)
        state = np.array([rng.normal(0, 0.05), rng.normal(0, 0.05), 0.0, rng.uniform(-0.08, 0.0), 0.0])
        ours = numba_rhs(t, state, args)
        ref = rhs_numpy(t, state, geometry, conditions, smoothing)
        np.testing.assert_allclose(ours, ref, rtol=1e-11, atol=1e-9)


@pytest.mark.parametrize("geometry, conditions", CASES, ids=lambda v: getattr(v, "design", ""))
def test_wheel_above_the_sand_feels_no_force(geometry, conditions):
    args = kernel_args(geometry, conditions)
    for t in rng.uniform(0, 10, 5):
        state = np.array([0.3, -0.2, 1.0, geometry.outer_radius + 1e-9, 7.0])
        d = numba_rhs(t, state, args)
        g, m = conditions.gravity, conditions.mass
        assert d[0] == -conditions.drawbar / m
        assert d[1] == pytest.approx(-g + conditions.spring_mass * g / m, rel=1e-15)
        assert d[4] == 0.0


def test_buried_wheel_feels_force():
    geometry, conditions = CASES[0]
    d = numba_rhs(0.0, np.array([0.0, -0.1, 0.0, -0.05, 0.0]), kernel_args(geometry, conditions))
    assert d[1] > 0  # sand pushes a sinking wheel up
    assert d[4] > 0  # and resists its rotation: energy is dissipated


def test_a_segment_at_rest_takes_gamma_pi():
    """|v| = 0 (a plate at rest, not turning): MATLAB's atan(0/0) is NaN, the kernel takes gamma = pi (the v_x >= 0
    branch of eq. 1.13 with atan(0) = 0), so the force is alpha(beta = 0, gamma = pi) L W depth."""
    from reference import alpha_numpy

    from rftcore.model.geometry import WheelGeometry

    one = np.array([0.0])
    plate = WheelGeometry("plate", one, one, one, np.array([0.05]), one, one, False, 0.05, 0.025)
    conditions = Conditions(omega=1e-300, mass=2.0, width=0.05)  # omega r underflows: the plate is at rest
    depth = 0.02
    out = numba_rhs(0.0, np.array([0.0, 0.0, 0.0, -depth, 0.0]), kernel_args(plate, conditions))
    ax, az = alpha_numpy(0.0, math.pi)
    area_depth = 0.05 * conditions.width * depth
    assert ax < 0 < az  # at rest the sand pushes the plate back and up: gamma = pi, not 0
    np.testing.assert_allclose(out[0] * conditions.mass, ax * area_depth, rtol=1e-12)
    np.testing.assert_allclose((out[1] + 9.81) * conditions.mass, az * area_depth, rtol=1e-12)


def test_superball_trailing_faces_feel_no_force():
    geometry = superball(1.5, 0.2, 160)
    conditions = Conditions(omega=1e-9, mass=10.0, width=0.1)  # near-pure translation
    args = kernel_args(geometry, conditions)
    state = np.array([0.2, -0.1, 0.0, 0.5, 0.0])  # moving right and down, deep enough to bury it all
    state[3] = -0.5
    per = segment_forces(0.0, state, *args)
    nv = geometry.normal_x * 0.2 + geometry.normal_z * -0.1
    force = np.hypot(per[:, 4], per[:, 5])
    assert np.all(force[nv <= 0] == 0.0)
    assert np.all(force[nv > 1e-6] > 0.0)
    assert 0.3 < np.mean(nv > 0) < 0.7  # about half the rim leads
    # and the same per-segment forces as the NumPy twin
    _, _, fx, fz = segment_forces_numpy(0.0, state, geometry, conditions)
    np.testing.assert_allclose(per[:, 4], fx, atol=1e-9)
    np.testing.assert_allclose(per[:, 5], fz, atol=1e-9)


def test_segment_forces_sum_to_the_rhs_totals():
    geometry, conditions = CASES[1]
    args = kernel_args(geometry, conditions)
    state = np.array([0.1, 0.05, 0.3, 0.1, 0.0])
    per = segment_forces(0.7, state, *args)
    d = numba_rhs(0.7, state, args)
    assert per[:, 4].sum() == pytest.approx(d[0] * conditions.mass + conditions.drawbar, rel=1e-12)
    torque = np.sum((per[:, 0] - 0.3) * per[:, 5] - (per[:, 1] - 0.1) * per[:, 4])
    assert conditions.omega * torque == pytest.approx(d[4], rel=1e-12)
