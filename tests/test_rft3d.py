"""The 3D resistive force law (rftcore.kernels.rft3d, rftcore.model.media3d, rftcore.model.mesh, rftcore.api.rft3d):
its numbers, symmetries and limits against NumPy twins written here from the formulas of docs/rft3d.md."""

import json
import math

import numpy as np
import pytest
import trimesh

from rftcore import GENERIC_SAND, cylinder, four_spoke, superball
from rftcore.api import rft3d
from rftcore.api.interaction import EquilibriumStatus
from rftcore.cli import main
from rftcore.kernels.rft3d import (
    L3_CONTACT,
    L3_FX,
    L3_FZ,
    L3_MX,
    L3_MZ,
    L3_TORQUE,
    N_LOAD3,
    alpha_angles,
    generic_response_grid,
    mesh_loads,
    stress_grid,
)
from rftcore.model.media3d import COEFFICIENTS, DISPUTED, Medium3D, xi_hat
from rftcore.model.mesh import extruded, from_stl
from rftcore.model.outlines import grousered

rng = np.random.default_rng(19)
MEDIUM = Medium3D(0.4, 0.3, 1500.0)


# ---------------------------------------------------------------- NumPy twins (from the formulas, not the kernel)
def twin_terms(x1, x2, x3):
    """The 20 monomials in the table's order: 1, x1, x2, x3, x1^2, x2^2, x3^2, x1x2, x2x3, x3x1, x1^3, x2^3, x3^3,
    x1x2^2, x2x1^2, x2x3^2, x3x2^2, x3x1^2, x1x3^2, x1x2x3."""
    one = np.ones_like(x1)
    return np.stack(
        [one, x1, x2, x3, x1**2, x2**2, x3**2, x1 * x2, x2 * x3, x3 * x1, x1**3, x2**3, x3**3, x1 * x2**2,
         x2 * x1**2, x2 * x3**2, x3 * x2**2, x3 * x1**2, x1 * x3**2, x1 * x2 * x3],
        axis=-1,
    )  # fmt: skip


def twin_generic(n, u, c=COEFFICIENTS):
    """Vector form: alpha_gen = f1 n_p + f2 u + f3 g, g = -z, n_p = n turned downward."""
    g = np.array([0.0, 0.0, -1.0])
    n_p = np.where((n @ g)[..., None] > 0, n, -n)
    t = twin_terms(u @ g, n_p @ g, np.sum(n_p * u, axis=-1))
    f = t @ np.asarray(c).T
    return f[..., :1] * n_p + f[..., 1:2] * u + f[..., 2:3] * g


def twin_angle_form(n, u, c=COEFFICIENTS):
    """Angle form in the local frame (z up, r the horizontal direction of u, theta = z x r) with the quadrant
    rules for beta, gamma = acos(u.r) (negative when u.z > 0) and psi = atan(n_h.theta / n_h.r)."""
    z = np.array([0.0, 0.0, 1.0])
    uh = u - np.outer(u @ z, z)
    r = uh / np.linalg.norm(uh, axis=1, keepdims=True)
    theta = np.cross(z, r)
    nr, nz = np.sum(n * r, axis=1), n @ z
    up = nz >= 0
    beta = np.where(nr >= 0, np.where(up, -np.arccos(nz), np.pi - np.arccos(nz)), np.where(up, 1, -1) * np.arccos(nz))
    beta = np.where((nr < 0) & ~up, beta - np.pi + 2 * np.arccos(nz), beta)
    gamma = np.arccos(np.clip(np.sum(u * r, axis=1), -1, 1)) * np.where(u @ z > 0, -1.0, 1.0)
    nh = n - np.outer(nz, z)
    psi = np.arctan(np.sum(nh * theta, axis=1) / np.sum(nh * r, axis=1))
    ar, at, az = alpha_angles(beta, gamma, psi, np.asarray(c))
    return ar[:, None] * r + at[:, None] * theta + az[:, None] * z, (beta, gamma, psi)


def twin_stress(n, u, xi_n, mu_surf, c=COEFFICIENTS, ramp=0.0):
    a = twin_generic(n, u, c)
    an = np.sum(a * n, axis=-1, keepdims=True)
    t = a - an * n
    tn = np.linalg.norm(t, axis=-1, keepdims=True)
    along = np.sum(t * u, axis=-1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        turn = np.clip(-along / (ramp * tn), -1, 1) if ramp > 0 else np.where(along > 0, -1.0, 1.0)
        share = np.where(tn > 0, np.minimum(mu_surf * np.abs(an) / tn, 1.0), 1.0)
    return xi_n * (-np.abs(an) * n + np.nan_to_num(turn) * share * t)


def twin_loads(mesh, state, medium, gravity=9.81, ramp=0.0):
    """Force (3), moment about the axle (3) and contacts of one state (h, vx, vy, vz, omega, phase)."""
    cx, cy, cz, nx, ny, nz, area = mesh.kernel_arrays()
    h, vx, vy, vz, om, ph = state
    c, s = math.cos(ph), math.sin(ph)
    r = np.column_stack([c * cx + s * cz, cy, -s * cx + c * cz])
    n = np.column_stack([c * nx + s * nz, ny, -s * nx + c * nz])
    depth = -(mesh.outer_radius - h + r[:, 2])
    v = np.column_stack([vx + om * r[:, 2], np.full_like(cx, vy), vz - om * r[:, 0]])
    u = v / np.linalg.norm(v, axis=1, keepdims=True)
    nu = np.sum(n * u, axis=1)
    weight = np.clip(0.5 + 0.5 * nu / ramp, 0, 1) if ramp > 0 else (nu >= -1e-9).astype(float)
    weight = np.where(depth > 0, weight, 0.0)
    f = twin_stress(n, u, medium.xi_n(gravity), medium.mu_surf, ramp=ramp) * (weight * depth * area)[:, None]
    return f.sum(axis=0), np.cross(r, f).sum(axis=0), np.count_nonzero(np.any(f != 0, axis=1))


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


# ---------------------------------------------------------------- the generic response and its table
def test_horizontal_plate_intruding_down_and_the_disputed_f2_entry():
    down = np.array([[0.0, 0.0, -1.0]])
    got = generic_response_grid(down, down, COEFFICIENTS)[0]
    assert got[2] == pytest.approx(0.87574, abs=1e-12)  # the number with f2[17] = 0.18519
    assert got[0] == 0.0 and got[1] == 0.0
    assert twin_generic(down, down)[0, 2] == pytest.approx(got[2], abs=1e-14)
    other = COEFFICIENTS.copy()
    other[1, 16] = DISPUTED[(1, 16)][1]
    assert generic_response_grid(down, down, other)[0, 2] == pytest.approx(0.87504, abs=1e-12)
    assert MEDIUM.plate_response() == got[2]


def test_plate_pulled_straight_up_is_resisted_and_the_rejected_f3_entry_would_pull_it_along():
    up = np.array([[0.0, 0.0, 1.0]])  # the top face leads
    assert generic_response_grid(up, up, COEFFICIENTS)[0, 2] < 0.0
    rejected = COEFFICIENTS.copy()
    rejected[2, 15] = DISPUTED[(2, 15)][1]
    assert generic_response_grid(up, up, rejected)[0, 2] > 0.0  # a force along the motion: unphysical


def test_angle_form_and_vector_form_agree_on_random_pairs():
    n = unit(rng.normal(size=(4000, 3)))
    u = unit(rng.normal(size=(4000, 3)))
    angle, (beta, gamma, psi) = twin_angle_form(n, u)
    vector = generic_response_grid(n, u, COEFFICIENTS)
    assert np.all(np.abs(beta) <= np.pi) and np.all(np.abs(gamma) <= np.pi / 2 + 1e-15)
    np.testing.assert_allclose(angle, vector, rtol=0, atol=1e-12)
    np.testing.assert_allclose(twin_generic(n, u), vector, rtol=0, atol=1e-13)


def test_interface_rule_normal_part_compressive_and_tangential_part_within_friction():
    n = unit(rng.normal(size=(4000, 3)))
    u = unit(rng.normal(size=(4000, 3)))
    lead = np.sum(n * u, axis=1) >= 0
    n, u = n[lead], u[lead]
    xi = MEDIUM.xi_n()
    a = stress_grid(n, u, COEFFICIENTS, xi, MEDIUM.mu_surf)
    np.testing.assert_allclose(a, twin_stress(n, u, xi, MEDIUM.mu_surf), rtol=0, atol=1e-9 * xi)
    normal = np.sum(a * n, axis=1)
    tangential = np.linalg.norm(a - normal[:, None] * n, axis=1)
    assert np.all(normal <= 0.0)
    assert np.all(tangential <= MEDIUM.mu_surf * np.abs(normal) * (1 + 1e-12) + 1e-12 * xi)
    assert np.all(np.sum((a - normal[:, None] * n) * u, axis=1) <= 1e-9 * xi)  # friction opposes the motion
    # a frictionless interface leaves the normal part only
    a0 = stress_grid(n, u, COEFFICIENTS, xi, 0.0)
    np.testing.assert_allclose(np.cross(a0, n), 0.0, atol=1e-9 * xi)


def test_material_scaling_and_its_checks():
    assert xi_hat(0.21) * 1310 * 9.81 == pytest.approx(1.278e5, rel=1e-3)  # Hanneszz/3dRFT-py main.m's value
    with pytest.raises(ValueError, match="mu_surf = 0.5: must be <= mu_int = 0.3"):
        Medium3D(0.3, 0.5, 1500.0)
    with pytest.raises(ValueError, match="mu_int"):
        Medium3D(1.2, 0.1, 1500.0)
    with pytest.raises(ValueError, match="density"):
        Medium3D(0.4, 0.4, -1.0)
    matched = Medium3D.matched()
    alpha_2d = GENERIC_SAND.alpha(0.0, math.pi / 2)[1]
    assert matched.xi_n() * matched.plate_response() == pytest.approx(alpha_2d, rel=1e-12)
    assert matched.xi_n(3.71) * matched.plate_response() == pytest.approx(GENERIC_SAND.alpha(0, math.pi / 2, 3.71)[1])


# ---------------------------------------------------------------- meshes
def test_extruded_meshes_are_closed_with_the_outline_volume():
    geometry = superball(2.0, 0.1, 80)
    mesh = extruded(geometry, 0.3)
    assert mesh.mesh.is_watertight and mesh.mesh.is_winding_consistent
    x, z = geometry.outline[0][:-1].T
    area = 0.5 * np.sum(x * np.roll(z, -1) - np.roll(x, -1) * z)
    assert mesh.mesh.volume == pytest.approx(area * 0.3, rel=1e-12)
    spokes = extruded(four_spoke(150 * math.pi / 180, 0.1), 0.2, plate_thickness=0.004)
    assert spokes.mesh.is_watertight
    assert spokes.mesh.volume == pytest.approx(8 * 0.1 * 0.004 * 0.2, rel=1e-9)
    wheel = grousered(0.1, 12, 0.01, 0.004)
    grousers = extruded(wheel, 0.2)
    x, z = wheel.outline[0][:-1].T
    area = 0.5 * np.sum(x * np.roll(z, -1) - np.roll(x, -1) * z)
    assert grousers.mesh.volume == pytest.approx(area * 0.2, rel=1e-9)
    assert grousers.outer_radius == pytest.approx(math.hypot(0.11, 0.002))
    rim = grousers.mesh.triangles_center[np.abs(grousers.mesh.face_normals[:, 1]) < 0.5]
    assert len(rim) == 4 * wheel.n_segments  # the rim at the 2D segments' resolution, four facets each
    with pytest.raises(ValueError, match="plate_thickness = None"):
        extruded(four_spoke(2.6, 0.1), 0.2)


def test_stl_files_units_and_watertightness(tmp_path):
    mesh = extruded(cylinder(0.1, 40), 0.2)
    in_mm = mesh.mesh.copy()
    in_mm.apply_scale(1000.0)
    path = tmp_path / "wheel.stl"
    in_mm.export(path)
    back = from_stl(path, "mm", symmetry=0)
    assert back.outer_radius == pytest.approx(mesh.outer_radius, rel=1e-6)
    args = dict(slip=0.2, omega=1.0, medium=MEDIUM)
    a, b = rft3d.loads(mesh, 0.02, **args), rft3d.loads(back, 0.02, **args)
    assert b["fz"] == pytest.approx(a["fz"], rel=1e-4)  # STL stores float32 vertices
    with pytest.raises(ValueError, match="units = 'furlong': must be one of"):
        from_stl(path, "furlong")
    holed = trimesh.Trimesh(in_mm.vertices, in_mm.faces[1:], process=False)
    holed_path = tmp_path / "holed.stl"
    holed.export(holed_path)
    with pytest.raises(ValueError, match="not watertight"):
        from_stl(holed_path, "mm")


def test_solid_outline_must_be_star_shaped_about_the_axle():
    from rftcore.model.mesh import _prism

    notch = np.array([[0.1, 0.0], [0.0, 0.1], [-0.1, 0.0], [0.0, -0.1], [0.05, -0.01], [-0.02, -0.05]])
    with pytest.raises(ValueError, match="star-shaped"):
        _prism(notch, 0.1, 1, 2)


# ---------------------------------------------------------------- loads on meshes
def random_states(n, radius):
    return np.column_stack(
        [
            rng.uniform(0.05, 0.6, n) * radius,
            rng.uniform(-0.1, 0.2, n),
            rng.uniform(-0.05, 0.05, n),
            rng.uniform(-0.05, 0.05, n),
            rng.uniform(0.0, 2.0, n),
            rng.uniform(0.0, 2 * math.pi, n),
        ]
    )


@pytest.mark.parametrize(
    "mesh",
    [
        extruded(superball(1.5, 0.1, 48), 0.12, n_width=2),
        extruded(four_spoke(150 * math.pi / 180, 0.08, segments_per_bar=6), 0.1, plate_thickness=0.005),
        extruded(grousered(0.1, 8, 0.012, 0.005, segment_length=0.006), 0.1),
    ],
    ids=["superball", "four-spoke", "grousered"],
)
@pytest.mark.parametrize("ramp", [0.0, 0.05])
def test_kernel_matches_the_numpy_twin(mesh, ramp):
    states = random_states(5, mesh.outer_radius)
    packed = rft3d.pack_mesh(mesh, MEDIUM, 9.81, lead_ramp=ramp)
    out = packed(states)
    for j in range(states.shape[0]):
        f, m, nc = twin_loads(mesh, states[j], MEDIUM, ramp=ramp)
        scale = np.abs(f).sum() + 1e-9
        np.testing.assert_allclose(out[j, :3], f, rtol=0, atol=1e-10 * scale)
        np.testing.assert_allclose(out[j, 3:6], m, rtol=0, atol=1e-10 * scale * mesh.outer_radius)
        assert out[j, L3_TORQUE] == -out[j, 4]
        assert out[j, L3_CONTACT] == nc


def test_loads_do_not_depend_on_speed_and_scale_as_l3_and_l4():
    mesh = extruded(grousered(0.1, 6, 0.015, 0.006, segment_length=0.008), 0.08)
    states = random_states(6, mesh.outer_radius)
    packed = rft3d.pack_mesh(mesh, MEDIUM, 9.81)
    base = packed(states)
    faster = states.copy()
    faster[:, 1:5] *= 7.5
    np.testing.assert_allclose(packed(faster), base, rtol=1e-11, atol=1e-11 * np.abs(base).max())
    k = 2.5
    big = rft3d.pack_mesh(mesh.scaled(k), MEDIUM, 9.81)
    scaled = states.copy()
    scaled[:, :4] *= k  # sinkage and axle velocity with the size; omega kept: every direction of motion the same
    out = big(scaled)
    tol = 1e-9 * np.abs(base).max()
    np.testing.assert_allclose(out[:, :3], k**3 * base[:, :3], rtol=1e-9, atol=k**3 * tol)
    np.testing.assert_allclose(out[:, 3:7], k**4 * base[:, 3:7], rtol=1e-9, atol=k**4 * tol)
    np.testing.assert_array_equal(out[:, L3_CONTACT], base[:, L3_CONTACT])


def test_side_slip_mirror_symmetry_and_lateral_resistance():
    mesh = extruded(cylinder(0.1, 120), 0.1)
    a = dict(slip=0.3, omega=1.0, medium=MEDIUM)
    straight = rft3d.loads(mesh, 0.02, slip_angle=0.0, **a)
    assert abs(straight["fy"]) < 1e-12 * straight["fz"]
    assert abs(straight["mx"]) < 1e-12 * straight["fz"] and abs(straight["mz"]) < 1e-12 * straight["fz"]
    left, right = (rft3d.loads(mesh, 0.02, slip_angle=s * 0.3, **a) for s in (1.0, -1.0))
    assert left["fy"] < 0.0  # the axle moves toward +y: the sand pushes back
    assert right["fy"] == pytest.approx(-left["fy"], rel=1e-9)
    assert right["fx"] == pytest.approx(left["fx"], rel=1e-9)
    assert right["fz"] == pytest.approx(left["fz"], rel=1e-9)
    assert right["mz"] == pytest.approx(-left["mz"], rel=1e-9)


def test_plate_load_equals_the_plate_response_times_depth_and_area():
    """A bare horizontal facet pair pushed straight down: F_z = xi_n 0.87574 depth A, no other component."""
    cx = np.array([0.0, 0.0])
    zeros = np.zeros(2)
    out = np.empty((1, N_LOAD3))
    state = np.array([[0.05, 0.0, 0.0, -0.3, 0.0, 0.0]])  # axle at z = -0.05 (outer radius 0), moving down
    mesh_loads(state, 0.0, cx, zeros, zeros, zeros, zeros, -np.ones(2), np.full(2, 0.01), COEFFICIENTS,
               MEDIUM.xi_n(), MEDIUM.mu_surf, 0.0, 1, 2 * math.pi, out)  # fmt: skip
    assert out[0, L3_FZ] == pytest.approx(MEDIUM.xi_n() * 0.87574 * 0.05 * 0.02, rel=1e-12)
    # no other component (to rounding: a phase of one whole tread period leaves sin(2 pi) ~ -2.4e-16 in the pose)
    assert max(abs(out[0, L3_FX]), abs(out[0, L3_MX]), abs(out[0, L3_MZ])) <= 1e-12 * abs(out[0, L3_FZ])


def test_wide_wheel_loads_are_linear_in_width():
    """The rim's loads grow with the width, the sidewalls' do not: F(W) = a W + b exactly."""
    geometry = cylinder(0.1, 80)
    f = [rft3d.loads(extruded(geometry, w), 0.03, slip=0.2, omega=1.0, medium=MEDIUM) for w in (0.2, 0.4, 0.6)]
    for key in ("fx", "fz", "torque"):
        assert f[2][key] - 2 * f[1][key] + f[0][key] == pytest.approx(0.0, abs=1e-9 * abs(f[2][key]))


def test_slip_curve_carries_the_load():
    mesh = extruded(cylinder(0.1, 80), 0.1)
    curve = rft3d.slip_curve(mesh, [0.1, 0.4], 5.0, slip_angle=0.2, medium=MEDIUM)
    assert np.all(curve["status"] == 0)
    back = rft3d.loads(mesh, curve["sinkage"], slip=curve["slip"], slip_angle=0.2, omega=1.0, medium=MEDIUM)
    np.testing.assert_allclose(back["fz"], 5.0 * 9.81, rtol=1e-9)
    assert np.all(curve["lateral_force"] < 0)
    with pytest.raises(ValueError, match="slip_angle"):
        rft3d.loads(mesh, 0.02, slip=0.1, omega=1.0, slip_angle=2.0)


def test_lead_ramp_makes_a_plate_continuous_through_edgewise_motion():
    """A thin plate whose motion turns through its own plane: the step rule jumps (the compressive normal part
    changes face), the ramp does not."""
    mesh = extruded(four_spoke(math.pi, 0.1, segments_per_bar=4), 0.1, plate_thickness=0.002)
    # spoke 0 lies along +x; at phase 90 deg it points down, buried 5 cm, and moves along -x +- a little z
    angles = np.array([-1e-6, 1e-6])
    h = 0.05
    kw = dict(vz=np.sin(angles), vx=-np.cos(angles), omega=0.0, phase=math.pi / 2, medium=MEDIUM)
    step = rft3d.loads(mesh, h, **kw)
    ramp = rft3d.loads(mesh, h, lead_ramp=0.02, **kw)
    assert abs(step["fx"][1] - step["fx"][0]) > 1e-3 * abs(step["fx"][0])
    assert ramp["fx"][1] == pytest.approx(ramp["fx"][0], rel=1e-4)
    assert ramp["fz"][1] == pytest.approx(ramp["fz"][0], rel=1e-4, abs=1e-4 * abs(ramp["fx"][0]))


def test_planar_dynamics_settles_and_reports_the_lateral_loads():
    from rftcore import Conditions
    from rftcore.api.settings import SolverSettings

    mesh = extruded(four_spoke(150 * math.pi / 180, 0.1, segments_per_bar=8), 0.2, plate_thickness=0.004)
    conditions = Conditions(omega=0.8, mass=20.0, width=0.2, gravity=3.71)
    solver = SolverSettings(averaging="exact", exact_turns=4, steady_rtol=0.05)
    straight = rft3d.simulate(mesh, conditions, solver, medium=MEDIUM)
    assert straight["status"] == 0 and straight["v_avg"] > 0 and straight["power_avg"] > 0
    assert abs(straight["fy_avg"]) < 1e-9 * conditions.mass * conditions.gravity
    slipping = rft3d.simulate(mesh, conditions, solver, medium=MEDIUM, slip_angle=0.2)
    assert slipping["fy_avg"] < 0.0  # the sand resists the lateral motion held at v_x tan a
    assert slipping["power_avg"] > straight["power_avg"]  # and the drive pays for it
    assert 0 < slipping["axle_height_avg"] < mesh.outer_radius
    both = rft3d.sweep(mesh, [conditions], solver, medium=MEDIUM, slip_angle=0.2)
    assert both["v_avg"][0] == slipping["v_avg"] and both["status"][0] == 0


def test_planar_rhs_and_integrator_against_numpy_and_scipy():
    """planar_rhs against the twin loads (eq. 1.16), and integrate_planar against scipy's RK45."""
    from scipy.integrate import solve_ivp

    from rftcore.kernels.rft3d import N_DPARAMS, T_T, T_X, integrate_planar, planar_rhs

    mesh = extruded(four_spoke(150 * math.pi / 180, 0.1, segments_per_bar=3), 0.1, plate_thickness=0.005)
    omega, mass, g, drawbar, tan_a = 1.2, 8.0, 3.71, 0.5, math.tan(0.1)
    params = np.zeros(N_DPARAMS)
    params[:] = omega, mass, g, drawbar, 1.0, tan_a, MEDIUM.xi_n(g), MEDIUM.mu_surf, 0.05, 0.0  # ramp, no v limit
    arrays = mesh.kernel_arrays()

    def twin_rhs(t, y):
        state = (mesh.outer_radius - y[3], y[0], y[0] * tan_a, y[1], omega, omega * t)
        f, m, _ = twin_loads(mesh, state, MEDIUM, g, ramp=0.05)
        return [(f[0] - drawbar) / mass, (f[2] - (mass - 1.0) * g) / mass, y[0], y[1], -omega * m[1]]

    out, acc = np.empty(5), np.empty(N_LOAD3)
    for y in ([0.05, -0.01, 0.0, 0.12, 0.0], [0.02, 0.003, 0.1, 0.15, 1.0]):
        planar_rhs(0.7, np.array(y), out, *arrays, COEFFICIENTS, params, acc)
        np.testing.assert_allclose(out, twin_rhs(0.7, y), rtol=1e-10, atol=1e-10)
    y0 = np.array([0.0, 0.0, 0.0, mesh.outer_radius - 0.01, 0.0])
    traj = np.empty((20000, 9))
    code, n, _, _ = integrate_planar(y0, 0.8, 1e-7, 1e-10, 0.0, 10**5, -1.0, *arrays, COEFFICIENTS, params, traj)
    assert code == 0 and traj[n - 1, T_T] == 0.8

    def kernel_rhs(t, y):  # checked against the twin above; scipy's RK45 is the independent integrator
        planar_rhs(t, np.asarray(y, dtype=float), out, *arrays, COEFFICIENTS, params, acc)
        return out.copy()

    ref = solve_ivp(kernel_rhs, (0.0, 0.8), y0, rtol=1e-7, atol=1e-10)
    np.testing.assert_allclose(traj[n - 1, 1:6], ref.y[:, -1], rtol=1e-4, atol=1e-7)
    assert traj[n - 1, T_X] > 0


# ---------------------------------------------------------------- the command line
def test_cli_rft3d_loads_an_stl_wheel_as_its_own_mesh(capsys):
    from pathlib import Path

    from rftcore.model.outlines import load_outline

    stl = Path(__file__).parent.parent / "data" / "wheels" / "crowned_lugged_wheel.stl"
    argv = f"forces outline --file {stl} --sinkage 0.01 --slip 0.2 --omega 1 --model rft3d --json".split()
    assert main(argv + ["--tread-width", "0.1"]) == 0
    got = json.loads(capsys.readouterr().out)
    medium = Medium3D.matched(GENERIC_SAND, 0.4, 0.4)
    want = rft3d.loads(from_stl(stl, "m"), 0.01, slip=0.2, omega=1.0, medium=medium)
    assert got["fx"] == pytest.approx(float(want["fx"]), rel=1e-12) and got["n_contact"] == int(want["n_contact"])
    # the crown and the lugs matter: the mid-plane section extruded over the width is another wheel
    section = rft3d.loads(extruded(load_outline(stl), 0.1), 0.01, slip=0.2, omega=1.0, medium=medium)
    assert float(section["fz"]) > 2.0 * got["fz"]
    for extra, message in (
        (["--tread-width", "0.2"], "--tread-width = 0.2 m: the 3D law loads the STL's own mesh, 0.1 m wide"),
        (["--tread-width", "0.1", "--scale", "0.002"], "--scale = 0.002: the 3D law reads an STL in m, cm, mm or in"),
    ):
        with pytest.raises(SystemExit) as exc:
            main(argv + extra)
        assert exc.value.code == 2 and message in capsys.readouterr().err


def test_cli_slip_curve_rft3d_with_side_slip(capsys):
    rim = "grousered --radius 0.1 --grousers 12 --grouser-height 0.01 --grouser-thickness 0.005 --tread-width 0.15"
    argv = f"slip-curve {rim} --mass 10 --slips 0:0.8:0.4 --model rft3d --slip-angle-deg 10 --json".split()
    assert main(argv) == 0
    got = json.loads(capsys.readouterr().out)["quasi_static"]
    mesh = extruded(grousered(0.1, 12, 0.01, thickness=0.005), 0.15)
    want = rft3d.slip_curve(mesh, [0.0, 0.4, 0.8], 10.0, slip_angle=10 * math.pi / 180,
                            medium=Medium3D.matched(GENERIC_SAND, 0.4, 0.4))  # fmt: skip
    for key in ("drawbar_pull", "lateral_force", "sinkage", "torque", "mx", "mz"):
        np.testing.assert_array_equal(got[key], want[key], err_msg=key)
    assert all(v < 0 for v in got["lateral_force"])  # the sand resists the axle's sideways motion
    for extra, message in (
        (["--slip-angle-deg", "95"], "--slip-angle-deg = 95 deg: must be a finite angle in (-90, 90)"),
    ):
        with pytest.raises(SystemExit) as exc:
            main(argv + extra)
        assert exc.value.code == 2 and message in capsys.readouterr().err


def test_cli_forces_rft3d_json(capsys):
    argv = "forces cylinder --radius 0.1 --tread-width 0.1 --sinkage 0.02 --slip 0.3 --omega 1 --model rft3d"
    assert main(argv.split() + ["--slip-angle-deg", "10", "--mu-int", "0.4", "--mu-surf", "0.3", "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert set(got) == {"fx", "fy", "fz", "torque", "mx", "mz", "n_contact"}
    want = rft3d.loads(extruded(cylinder(0.1), 0.1), 0.02, slip=0.3, omega=1.0, slip_angle=10 * math.pi / 180,
                       medium=Medium3D.matched(GENERIC_SAND, 0.4, 0.3))  # fmt: skip
    assert got["fy"] == pytest.approx(float(want["fy"]), rel=1e-12)
    with pytest.raises(SystemExit) as exc:
        main(argv.split() + ["--mu-int", "0.3", "--mu-surf", "0.5"])
    assert exc.value.code == 2
    assert "--mu-surf: mu_surf = 0.5: must be <= mu_int" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(argv.replace("--model rft3d", "").split() + ["--mu-int", "0.3"])
    assert "--mu-int: applies to --model rft3d only" in capsys.readouterr().err


def test_faces_of_one_plate_inside_another_carry_no_load():
    # where a spoke meets its tread (and the spokes meet at the hub) the boxes overlap: a face whose centroid is
    # inside another bar's box meets no sand; the rule written here as distances to each bar's mid-plane
    geometry = four_spoke(150 * math.pi / 180, 0.1, 15)
    width, thickness = 0.2, 0.002
    mesh = extruded(geometry, width, plate_thickness=thickness)
    centres = mesh.mesh.triangles_center
    bars = [(p, q) for line in geometry.outline for p, q in zip(line[:-1], line[1:])]
    faces_per_bar = mesh.n_facets // len(bars)
    inside_other = np.zeros(mesh.n_facets, dtype=bool)
    for i, (p, q) in enumerate(bars):
        d = (q - p) / np.hypot(*(q - p))
        rel = centres[:, [0, 2]] - p
        along, across = rel @ d, rel @ np.array([d[1], -d[0]])
        inside = (along > 1e-12) & (along < np.hypot(*(q - p)) - 1e-12) & (np.abs(across) < 0.5 * thickness - 1e-12)
        inside &= np.abs(centres[:, 1]) < 0.5 * width - 1e-12
        inside[i * faces_per_bar : (i + 1) * faces_per_bar] = False  # a box's own faces
        inside_other |= inside
    assert inside_other.sum() == 16 and np.array_equal(mesh.covered, inside_other)
    assert len(mesh.kernel_arrays()[6]) == mesh.n_facets - 16  # the loads' arrays leave them out
    assert extruded(superball(2.0, 0.1, 80), 0.3).covered is None  # a solid prism: every face on the surface
    assert np.array_equal(mesh.scaled(2.0).covered, mesh.covered)


def test_a_side_slip_angle_of_90_deg_is_refused():
    # tan(pi / 2) is 1.6e16 in floating point, not infinite: the open bound (-90, 90) deg must be checked as such
    mesh = extruded(cylinder(0.1, 40), 0.1)
    for angle in (0.5 * math.pi, -0.5 * math.pi):
        with pytest.raises(ValueError, match="slip_angle"):
            rft3d.loads(mesh, 0.02, slip=0.1, omega=1.0, slip_angle=angle, medium=MEDIUM)
        with pytest.raises(ValueError, match="slip_angle"):
            rft3d.slip_curve(mesh, [0.1], 5.0, slip_angle=angle, medium=MEDIUM)


def test_a_load_the_sand_cannot_carry_within_max_sinkage_has_no_loads():
    # two slips whose equilibria lie either side of max_sinkage: the deeper one sinks past it (NaN loads and
    # sinkage, status SANK), the other keeps its root and its loads
    mesh = extruded(cylinder(0.1, 80), 0.1)
    kw = dict(slip=np.array([0.1, 0.6]), omega=1.0, slip_angle=0.2, medium=MEDIUM)
    free = rft3d.sinkage_equilibrium(mesh, 5.0, **kw)
    assert np.all(free["status"] == EquilibriumStatus.OK)
    deep = int(np.argmax(free["sinkage"]))
    capped = rft3d.sinkage_equilibrium(mesh, 5.0, max_sinkage=float(np.mean(free["sinkage"])), **kw)
    assert capped["status"][deep] == EquilibriumStatus.SANK
    for key in ("sinkage", *rft3d.LOAD_KEYS):
        assert np.isnan(capped[key][deep]), key
        assert capped[key][1 - deep] == pytest.approx(free[key][1 - deep], rel=1e-9, abs=1e-12), key


def test_slip_curve_reports_the_phase_averaged_loads_at_its_equilibrium():
    # a grousered wheel (its loads depend on the phase): every column is the load of loads() at the curve's
    # sinkage, averaged over the same phases, and that load carries the weight
    mesh = extruded(grousered(0.1, 8, 0.012, 0.005, segment_length=0.006), 0.1)
    kw = dict(slip_angle=0.2, medium=MEDIUM, gravity=3.71, phase_average=4)
    curve = rft3d.slip_curve(mesh, [0.1, 0.4], 5.0, omega=1.0, **kw)
    assert np.all(curve["status"] == 0)
    back = rft3d.loads(mesh, curve["sinkage"], slip=curve["slip"], omega=1.0, **kw)
    np.testing.assert_allclose(back["fz"], 5.0 * 3.71, rtol=1e-9)
    names = dict(drawbar_pull="fx", lateral_force="fy", torque="torque", mx="mx", mz="mz", n_contact="n_contact")
    for column, key in names.items():
        np.testing.assert_allclose(curve[column], back[key], rtol=1e-12, atol=1e-12, err_msg=column)
    np.testing.assert_allclose(curve["power"], back["torque"] * 1.0, rtol=1e-12)
    assert np.all(np.abs(curve["mz"]) > 1e-6)  # side slip: a yaw moment, not just a rolling one
