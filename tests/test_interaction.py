"""Quasi-static loads at prescribed states, sinkage equilibria and slip curves (rftcore.api.interaction)."""

import json
import math

import numpy as np
import pytest
from conftest import DEG
from reference import alpha_numpy, segment_forces_numpy
from scipy.integrate import quad
from test_config import SCHEMA

from rftcore import GENERIC_SAND, Conditions, cylinder, four_spoke, superball, triangle_wheel
from rftcore.api.interaction import (
    EquilibriumStatus,
    dynamic_slip_curve,
    loads,
    sinkage_equilibrium,
    slip_curve,
    tread_period,
)
from rftcore.api.settings import SolverSettings
from rftcore.config import ConfigError, validate_config
from rftcore.output.files import read_csv

R, W = 0.13, 0.16  # the cylinder of Agarwal et al. 2019
rng = np.random.default_rng(16)


def twin_loads(geometry, h, vx, vz, omega, phase, width, smoothing=0.0):
    """NumPy twin: tests/reference.py's literal eqs. 1.9-1.15 at t = phase / omega, torque (r x f)_z."""
    conditions = Conditions(omega=omega, mass=1.0, width=width)
    z_axle = geometry.outer_radius - h
    state = np.array([vx, vz, 0.0, z_axle, 0.0])
    x, z, fx, fz = segment_forces_numpy(phase / omega, state, geometry, conditions, smoothing)
    return fx.sum(), fz.sum(), np.sum(x * fz - (z - z_axle) * fx), np.count_nonzero((fx != 0) | (fz != 0)), fx, fz


@pytest.mark.parametrize(
    "geometry, smoothing",
    [
        (four_spoke(150 * DEG, 0.1), 0.0),
        (triangle_wheel(0.4, 1.0, 0.15), 0.0),
        (superball(2.0, 0.2, 120), 1e-3),
        (cylinder(R, 400), 0.0),
    ],
)
def test_kernel_matches_the_numpy_twin_segment_by_segment(geometry, smoothing):
    r = geometry.outer_radius
    n = 6
    h = rng.uniform(0.05, 0.6, n) * r
    vx, vz = rng.uniform(-0.05, 0.2, n), rng.uniform(-0.05, 0.05, n)
    omega, phase = rng.uniform(0.2, 2.0, n), rng.uniform(0.0, 2 * math.pi, n)
    got = loads(
        geometry, h, vx, vz=vz, omega=omega, phase=phase, width=0.1, contact_smoothing=smoothing, per_segment=True
    )
    for j in range(n):
        fx, fz, tq, nc, sfx, sfz = twin_loads(geometry, h[j], vx[j], vz[j], omega[j], phase[j], 0.1, smoothing)
        scale = abs(fx) + abs(fz) + 1e-12
        assert got["fx"][j] == pytest.approx(fx, abs=1e-11 * scale)
        assert got["fz"][j] == pytest.approx(fz, abs=1e-11 * scale)
        assert got["torque"][j] == pytest.approx(tq, abs=1e-11 * scale * r)
        assert got["n_contact"][j] == nc
        np.testing.assert_allclose(got["segment_fx"][j], sfx, rtol=1e-11, atol=1e-12 * scale)
        np.testing.assert_allclose(got["segment_fz"][j], sfz, rtol=1e-11, atol=1e-12 * scale)


def test_phase_average_is_the_mean_over_one_tread_period():
    g = four_spoke(160 * DEG, 0.1)
    assert tread_period(g) == pytest.approx(math.pi / 2)
    assert tread_period(cylinder(R, 200)) == pytest.approx(2 * math.pi / 200)
    phases = 0.3 + np.arange(5) * (math.pi / 2) / 5
    each = loads(g, 0.05, 0.05, omega=1.0, phase=phases, width=0.1)
    avg = loads(g, 0.05, 0.05, omega=1.0, phase=0.3, width=0.1, phase_average=5)
    for key in ("fx", "fz", "torque", "n_contact"):
        assert avg[key] == pytest.approx(each[key].mean(), rel=1e-12)


def arc_integral(h, vx, omega, radius=R, width=W):
    """Loads on a circle of radius R (the limit of the polygon) with v_z = 0 and v_x > 0, by quadrature.

    The solid rule loads the front half (n . v = v_x sin psi > 0: rotation is tangential), buried where
    R cos psi > z_axle; psi from the lowest point, forward.  Point R (sin psi, -cos psi), tangent (cos psi, sin psi):
    beta = -psi.  Independent of the kernels: alpha from tests/reference.py's literal Fourier sums.
    """
    z_axle = radius - h
    top = math.acos(z_axle / radius)

    def integrand(psi, which):
        rx, rz = radius * math.sin(psi), -radius * math.cos(psi)
        vpx, vpz = vx + omega * rz, -omega * rx
        gamma = math.atan2(-vpz, -vpx)
        ax, az = alpha_numpy(-psi, gamma)
        f = np.array([ax, az]) * width * (-(z_axle + rz)) * radius
        return (f[0], f[1], rx * f[1] - rz * f[0])[which]

    return [quad(integrand, 0.0, top, args=(k,), epsabs=0, epsrel=1e-13, limit=200)[0] for k in range(3)]


def test_cylinder_loads_converge_to_the_arc_integral():
    h, vx, omega = 0.03, 0.08, 1.0  # slip 0.385
    exact = np.array(arc_integral(h, vx, omega))
    counts = [250 * 2**k for k in range(4)]  # 250 .. 2000
    errors = []
    for n in counts:
        n4 = n - n % 4
        got = loads(cylinder(R, n4), h, vx, omega=omega, width=W)
        errors.append(np.abs(np.array([got["fx"], got["fz"], got["torque"]]) - exact) / np.abs(exact))
    errors = np.array(errors)
    worst = errors.max(axis=1)
    order = -np.polyfit(np.log(counts), np.log(worst), 1)[0]  # least squares: the surface cut makes it uneven
    print(f"relative errors {worst} at {counts} segments, observed order {order:.2f}")
    assert worst[-1] < 3e-5  # 2000 segments: 1.1e-5
    assert 1.6 < order < 2.4  # second order: midpoints of a polygon, midpoint rule on the arc


def test_a_wheel_above_the_sand_feels_nothing():
    for g in (cylinder(R, 200), four_spoke(160 * DEG, 0.1)):
        got = loads(g, [-0.01, 0.0], 0.1, vz=-0.05, omega=1.0, phase=0.2, width=W)
        for key in ("fx", "fz", "torque", "n_contact"):
            assert np.all(got[key] == 0.0)


def test_loads_are_linear_in_width_and_zeta():
    g = four_spoke(160 * DEG, 0.1)
    args = dict(sinkage=0.04, vx=0.05, vz=-0.01, omega=1.2, phase=0.4)
    base = loads(g, **args, width=0.1)
    wide = loads(g, **args, width=0.3)
    strong = loads(g, **args, width=0.1, medium=GENERIC_SAND.with_zeta_hat(3 * GENERIC_SAND.zeta_hat))
    mars = loads(g, **args, width=0.1, gravity=3.71)  # zeta = rho g zeta_hat (eq. 2.9): the loads carry g
    for key in ("fx", "fz", "torque"):
        assert wide[key] == pytest.approx(3 * base[key], rel=1e-13)
        assert strong[key] == pytest.approx(3 * base[key], rel=1e-13)
        assert mars[key] == pytest.approx(3.71 / 9.81 * base[key], rel=1e-13)
    assert wide["n_contact"] == base["n_contact"] == strong["n_contact"] == mars["n_contact"]


def test_vertical_intrusion_of_a_cylinder_has_no_thrust_and_no_torque():
    got = loads(cylinder(R, 400), [0.01, 0.05, 0.2], 0.0, vz=-0.1, omega=0.0, width=W)
    assert np.all(got["fz"] > 0)
    assert np.all(np.abs(got["fx"]) < 1e-12 * got["fz"])
    assert np.all(np.abs(got["torque"]) < 1e-12 * got["fz"] * R)


def test_sinkage_equilibrium_carries_the_load_or_says_it_sank():
    g = cylinder(R, 400)
    mass = 130 / 9.81
    eq = sinkage_equilibrium(g, mass, slip=[0.0, 0.3], omega=1.0, width=W, contact_smoothing=0.01)
    assert np.all(eq["status"] == EquilibriumStatus.OK)
    np.testing.assert_allclose(eq["fz"], 130.0, rtol=1e-9)
    assert np.all((eq["sinkage"] > 0) & (eq["sinkage"] < R))
    # a spring carrying part of the weight (the rig of A.2): the sand carries (m - m_spring) g, on Mars too
    sprung = sinkage_equilibrium(g, mass, slip=0.3, omega=1.0, width=W, spring_mass=0.25 * mass, gravity=3.71)
    assert sprung["status"] == EquilibriumStatus.OK
    np.testing.assert_allclose(sprung["fz"], 0.75 * mass * 3.71, rtol=1e-9)
    sank = sinkage_equilibrium(g, 1e5, slip=0.3, omega=1.0, width=W)
    assert sank["status"] == EquilibriumStatus.SANK and np.isnan(sank["sinkage"]) and np.isnan(sank["fx"])


def test_sinkage_equilibrium_inverts_the_loads_down_to_the_axle():
    g = cylinder(R, 400)
    for fraction in (0.1, 0.5, 0.98, 1.0):  # the deepest: roots in the scan's last cell and at max_sinkage itself
        h = fraction * R
        fz = float(loads(g, h, 0.0, vz=-0.01, width=W)["fz"])
        eq = sinkage_equilibrium(g, fz / 9.81, vx=0.0, vz=-0.01, width=W)
        assert eq["status"] == EquilibriumStatus.OK
        assert float(eq["sinkage"]) == pytest.approx(h, rel=1e-9)


def test_the_equilibrium_sinkage_of_a_mass_does_not_depend_on_gravity():
    # zeta carries g (eq. 2.9) as the weight does, so g cancels (eqs. 2.10-2.11): Mars and Earth sink alike
    g = four_spoke(160 * DEG, 0.1)
    args = dict(slip=[0.1, 0.4], omega=1.0, phase=0.3, width=W)
    earth = sinkage_equilibrium(g, 5.0, **args)
    mars = sinkage_equilibrium(g, 5.0, **args, gravity=3.71)
    assert np.all(earth["status"] == EquilibriumStatus.OK) and np.all(mars["status"] == EquilibriumStatus.OK)
    np.testing.assert_allclose(mars["sinkage"], earth["sinkage"], rtol=1e-9)
    np.testing.assert_allclose(mars["fx"], 3.71 / 9.81 * earth["fx"], rtol=1e-8)


def test_a_three_tread_wheel_looks_the_same_after_a_third_of_a_turn():
    g = four_spoke(150 * DEG, 0.1, n_treads=3)
    phase = np.linspace(0.0, 2 * math.pi / 3, 12, endpoint=False)  # over one tread period, every tread in the sand
    a = loads(g, 0.12, 0.05, vz=-0.02, omega=1.0, phase=phase, width=W)
    b = loads(g, 0.12, 0.05, vz=-0.02, omega=1.0, phase=phase + 2 * math.pi / 3, width=W)
    assert np.all(a["n_contact"] > 0)
    for key in ("fx", "fz", "torque"):
        np.testing.assert_allclose(b[key], a[key], rtol=1e-9, atol=1e-9 * np.abs(a["fz"]).max())


def test_slip_curve_fields():
    g = cylinder(R, 400)
    slips = np.append(np.linspace(-0.5, 0.9, 8), 0.0)  # s = 0: driven (P > 0) yet pulled back (DP < 0)
    c = slip_curve(g, slips, 130 / 9.81, omega=2.0, width=W, contact_smoothing=0.01)
    assert np.all(c["status"] == 0)
    np.testing.assert_allclose(c["vx"], (1 - c["slip"]) * 2.0 * R)
    np.testing.assert_allclose(c["power"], 2.0 * c["torque"])
    useful = (c["power"] > 0) & (c["drawbar_pull"] * c["vx"] > 0)  # driven and delivering drawbar power
    np.testing.assert_allclose(
        c["efficiency"][useful], c["drawbar_pull"][useful] * c["vx"][useful] / c["power"][useful]
    )
    assert np.isnan(c["efficiency"][~useful]).all()
    towed = (c["power"] > 0) & (c["drawbar_pull"] < 0)  # driven but pulled back: no efficiency, not a negative one
    assert towed.any() and useful.any()
    assert np.all(np.diff(c["drawbar_pull"][:-3]) > 0)  # DP grows with slip up to its peak


def test_quasi_static_and_dynamic_cylinder_slip_agree():
    """Same wheel, same contact rule (ramp 0.01 m/s): the dynamic steady state (v_z = 0 on average, fz = m g,
    fx = drawbar) is the quasi-static equilibrium.  What is left is the bobbing of the 200-gon over one edge
    (the dynamic run averages loads along a rippling path, the quasi-static one over phases at a fixed depth)."""
    g = cylinder(R, 200)
    mass = 130 / 9.81
    solver = SolverSettings(averaging="exact", contact_smoothing=0.01, rtol=1e-8, atol=1e-10)
    omega = 2.0  # not 1: torque = P / omega
    dyn = dynamic_slip_curve(g, [-5.0, 0.0, 10.0, 15.0], mass, omega=omega, width=W, solver=solver, threads=2)
    assert np.all(dyn["status"] == 0)
    qs = slip_curve(g, dyn["slip"], mass, omega=omega, width=W, contact_smoothing=0.01, phase_average=8)
    assert np.all(qs["status"] == 0)
    np.testing.assert_allclose(qs["drawbar_pull"], dyn["drawbar_pull"], atol=1e-2)  # 8e-5 of the 130 N load
    np.testing.assert_allclose(qs["sinkage"], dyn["sinkage"], atol=2e-6)  # 1.5e-5 R
    for key in ("torque", "power", "vx"):
        np.testing.assert_allclose(qs[key], dyn[key], rtol=3e-4, err_msg=key)
    # efficiency DP v / P where the wheel delivers drawbar power (DP > 0 here at the two pulling points)
    useful = dyn["drawbar_pull"] > 0
    assert useful.sum() == 2 and np.isnan(dyn["efficiency"][~useful]).all()
    np.testing.assert_allclose(dyn["efficiency"][useful], qs["efficiency"][useful], rtol=1e-3)
    assert np.all((dyn["efficiency"][useful] > 0) & (dyn["efficiency"][useful] < 1))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(sinkage=np.nan, vx=0.1), "sinkage = nan"),
        (dict(sinkage=0.01, vx=[0.1, np.inf]), r"vx = inf m/s \(element 1\)"),
        (dict(sinkage=0.01, vx=0.1, width=-0.1), "width = -0.1"),
        (dict(sinkage=0.01, vx=0.1, omega=-1.0), "omega = -1.0"),
        (dict(sinkage=0.01, slip=0.2), "slip: needs omega > 0"),
        (dict(sinkage=0.01, vx=0.1, slip=0.2, omega=1.0), "exactly one of vx and slip"),
        (dict(sinkage=0.01, vx=0.1, phase_average=0), "phase_average = 0"),
        (dict(sinkage=0.01, vx=0.1, contact_smoothing=-1.0), "contact_smoothing = -1.0"),
    ],
)
def test_bad_input_names_the_argument(kwargs, match):
    args = {"width": W, **kwargs}
    with pytest.raises(ValueError, match=match):
        loads(cylinder(R, 200), **args)


def test_bad_geometry_and_mass():
    with pytest.raises(TypeError, match="geometry"):
        loads("cylinder", 0.01, 0.1, width=W)
    with pytest.raises(ValueError, match="mass = -1"):
        sinkage_equilibrium(cylinder(R, 200), -1.0, 0.1, width=W)
    with pytest.raises(ValueError, match="spring_mass"):
        sinkage_equilibrium(cylinder(R, 200), 1.0, 0.1, width=W, spring_mass=2.0)


# --- the command line: rft forces, rft slip-curve

CYL = ["cylinder", "--radius", str(R), "--width", str(W)]


def test_rft_forces_json_is_the_api(capsys):
    from rftcore.cli import main

    argv = ["forces", *CYL, "--sinkage", "0.012", "--slip", "0.2", "--omega", "1", "--contact-smoothing", "0.01"]
    assert main(argv + ["--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"fx", "fz", "torque", "n_contact"}
    api = loads(cylinder(R, 200), 0.012, slip=0.2, omega=1.0, width=W, contact_smoothing=0.01)
    for key in ("fx", "fz", "torque", "n_contact"):
        assert out[key] == pytest.approx(float(api[key]), rel=1e-14)
    assert main(argv) == 0 and "torque" in capsys.readouterr().out


def test_rft_slip_curve_json_csv_and_no_equilibrium(tmp_path, capsys):
    from rftcore.cli import main

    argv = ["slip-curve", *CYL, "--mass", "13.25", "--slips", "-0.5:0.9:0.35", "--contact-smoothing", "0.01"]
    assert main(argv + ["--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["quasi_static"]["slip"] == pytest.approx([-0.5, -0.15, 0.2, 0.55, 0.9])
    assert doc["quasi_static"]["status"] == ["ok"] * 5
    units = {"vx": "m/s", "sinkage": "m", "drawbar_pull": "N", "torque": "N m", "power": "W"}
    assert doc["units"] == units  # slip and efficiency are ratios
    path = tmp_path / "curve.csv"
    assert main(argv + ["--csv", str(path)]) == 0
    assert capsys.readouterr().out.startswith("wrote ")
    header = "method,slip,vx_m_per_s,sinkage_m,drawbar_pull_N,torque_N_m,power_W,efficiency,status"
    assert path.read_text().splitlines()[0] == header
    rows = read_csv(path)  # the file's numbers are the JSON's
    assert [float(r["drawbar_pull_N"]) for r in rows] == doc["quasi_static"]["drawbar_pull"]
    sank = ["slip-curve", *CYL, "--mass", "1e5", "--slips", "0:0.2:0.1", "--json"]
    assert main(sank) == 1  # no equilibrium: NaN (null) and a status, not a crash
    doc = json.loads(capsys.readouterr().out)
    assert doc["quasi_static"]["status"] == ["sank"] * 3 and doc["quasi_static"]["sinkage"] == [None] * 3


def test_rft_slip_curve_notes_a_drawbar_pull_beyond_the_weight(capsys):
    """The quasi-static four-spoke of the slip_curves target holds 2 x its weight at slip 0.9 (0.056 m deep): the
    numbers stay (they are the law's), with a note on stderr; the cylinder's stay below its weight, no note."""
    from rftcore.cli import main

    four_spoke = ["four-spoke", "--bend-angle-deg", "160", "--length", "0.066", "--width", str(W)]
    assert main(["slip-curve", *four_spoke, "--mass", "13.25", "--slips", "0.3:0.9:0.6", "--json"]) == 0
    out, err = capsys.readouterr()
    dp = json.loads(out)["quasi_static"]["drawbar_pull"]
    weight = 13.25 * 9.81
    assert max(dp) > 2 * weight
    assert f"reaches {max(dp):.4g} N, {max(dp) / weight:.3g} x the weight (130 N), at slip 0.9" in err
    assert main(["slip-curve", *CYL, "--mass", "13.25", "--slips", "0.3:0.9:0.6", "--json"]) == 0
    out, err = capsys.readouterr()
    assert max(json.loads(out)["quasi_static"]["drawbar_pull"]) < weight and "weight" not in err


def test_slip_curves_study_writes_its_products(tmp_path):
    import xarray as xr

    from rftcore.studies import slip_curves as study

    section = {
        "loads_N": [80.0, 1e5],  # the second has no equilibrium: NaN and a status in the cube
        "slip": {"start": 0.0, "stop": 0.6, "step": 0.3},
        "dynamic_slips": [0.3],
        "dynamic_contact_smoothing": 0.01,
        "designs": [{"name": "cyl", "design": "cylinder", "radius": R, "n_segments": 80, "tread_width": W}],
    }
    config = validate_config({"slip_curves": section}, SCHEMA)  # the schema fills the other keys
    names = study.products(config)
    assert names == ["cube.nc", "dynamic.nc", "summary.csv", "cyl_slip_curves.png", "cyl_slip_curves.pdf"]
    outputs = [tmp_path / n for n in names]
    study.run(config, [], outputs, threads=1)
    assert all(p.exists() for p in outputs)
    cube = xr.open_dataset(tmp_path / "cube.nc")
    assert dict(cube.sizes) == {"design": 1, "load": 2, "slip": 3}
    status = cube["status"].values[0]
    assert np.all(status[0] == EquilibriumStatus.OK) and np.all(status[1] == EquilibriumStatus.SANK)
    assert np.all(np.isnan(cube["drawbar_pull"].values[0, 1]))
    dyn = xr.open_dataset(tmp_path / "dynamic.nc")
    assert dyn["status"].values[0, 0, 0] == 0 and np.isnan(dyn["slip"].values[0, 1, 0])  # no equilibrium: no run
    with pytest.raises(ConfigError, match="slip_curves.slip.step"):
        validate_config({"slip_curves": {**section, "slip": {"start": 0.0, "stop": 1.0, "step": 0.0}}}, SCHEMA)
