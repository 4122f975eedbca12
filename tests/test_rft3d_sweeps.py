"""Sweeps and free-wheel slip curves under the 3D law: rftcore.api.rft3d.sweep and dynamic_slip_curve,
api.cubes.condition_cube with a mesh, and the CLI's ``rft sweep --model rft3d`` and ``rft slip-curve --model rft3d
--dynamic`` (docs/rft3d.md)."""

import json
import math
import re
from dataclasses import replace

import numpy as np
import pytest
import xarray as xr

from rftcore import Conditions, four_spoke
from rftcore.api import rft3d
from rftcore.api.cubes import condition_cube
from rftcore.api.settings import SolverSettings
from rftcore.cli import main
from rftcore.kernels import rft3d as k3d
from rftcore.model.media3d import Medium3D
from rftcore.model.mesh import extruded
from rftcore.model.status import Status

MEDIUM = Medium3D(0.4, 0.3, 1500.0)
BEND = 150 * math.pi / 180
#: A coarse Table 2.3 four-spoke (576 facets): a run of 4 turns takes about 0.1 s.
MESH = extruded(four_spoke(BEND, 0.1, segments_per_bar=4), 0.2, plate_thickness=0.004)
CONDITIONS = Conditions(omega=0.8, mass=20.0, width=0.2, gravity=3.71)
SOLVER = SolverSettings(averaging="exact", exact_turns=4, steady_rtol=0.05)


def alone(conditions, angle, solver=SOLVER, medium=MEDIUM):
    return rft3d.simulate(MESH, conditions, solver, medium=medium, slip_angle=angle)


def test_sweep_on_two_threads_is_each_point_run_alone_bit_for_bit():
    conds = [CONDITIONS, Conditions(omega=1.2, mass=12.0, width=0.2, gravity=3.71, drawbar=2.0), CONDITIONS]
    angles = [0.0, 0.15, -0.3]
    swept = rft3d.sweep(MESH, conds, SOLVER, medium=MEDIUM, slip_angle=angles, threads=2)
    for i, (c, a) in enumerate(zip(conds, angles)):
        ref = alone(c, a)
        for key in rft3d.FIELD_ATTRS:
            assert swept[key][i] == pytest.approx(float(ref[key]), rel=0, abs=0), key
    assert swept["fy_avg"][1] < 0 < swept["fy_avg"][2]  # the sand resists the lateral motion, either way
    ds = rft3d.sweep(MESH, conds[:1], SOLVER, medium=MEDIUM, as_dataset=True)
    assert list(ds.data_vars) == list(rft3d.FIELD_ATTRS)
    assert ds["fy_avg"].attrs["units"] == "N" and "flag_meanings" in ds["status"].attrs


def test_sweep_checks_every_input_before_any_point_runs(monkeypatch):
    ran = []
    monkeypatch.setattr(rft3d, "_run_packed", lambda *a: ran.append(a))
    with pytest.raises(ValueError, match="slip_angle.*-90 to 90"):
        rft3d.sweep(MESH, [CONDITIONS, CONDITIONS], SOLVER, slip_angle=[0.1, 1.6])
    with pytest.raises(ValueError, match="slip_angle: 3 angles for 2 conditions"):
        rft3d.sweep(MESH, [CONDITIONS, CONDITIONS], SOLVER, slip_angle=[0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="mass"):
        rft3d.sweep(MESH, [CONDITIONS, Conditions(omega=1.0, mass=-1.0, width=0.2)], SOLVER)
    with pytest.raises(ValueError, match="threads"):
        rft3d.sweep(MESH, [CONDITIONS], SOLVER, threads=0)
    assert ran == []


def test_a_window_longer_than_the_stored_trajectory_is_a_failed_point_not_an_exception(monkeypatch):
    monkeypatch.setattr(rft3d, "TRAJECTORY_CAPACITY", 200)  # fewer rows than the window's steps
    r = rft3d.sweep(MESH, [CONDITIONS], SOLVER, medium=MEDIUM)
    assert r["status"][0] == Status.STEP_BUDGET and np.isnan(r["v_avg"][0])


def test_side_slip_to_either_side_mirrors_the_lateral_loads():
    """A wheel symmetric about its mid-plane: +a and -a give the same v, P and height and opposite F_y, M_x, M_z
    (to the integrator's step-control noise: the mirrored runs take a few different steps)."""
    r = rft3d.sweep(MESH, [CONDITIONS, CONDITIONS], SOLVER, medium=MEDIUM, slip_angle=[0.25, -0.25], threads=2)
    assert np.all(r["status"] == 0)
    for key in ("v_avg", "power_avg", "axle_height_avg"):
        assert r[key][1] == pytest.approx(r[key][0], rel=5e-4)
    for key in ("fy_avg", "mx_avg", "mz_avg"):
        assert abs(r[key][0]) > 1e-3
        assert r[key][1] == pytest.approx(-r[key][0], rel=5e-4)


def test_condition_cube_under_the_3d_law_sweeps_the_side_slip_angle():
    geometry = four_spoke(BEND, 0.1, segments_per_bar=4)
    grids = {"omega": [0.8, 1.2], "slip_angle": [0.0, 0.2], "mass": [20.0]}
    cube = condition_cube(geometry, CONDITIONS, SOLVER, grids, threads=2, mesh=MESH, medium3d=MEDIUM)
    assert cube["v_avg"].dims == ("omega", "slip_angle")
    assert cube.attrs["force_law"] == "rft3d" and cube.attrs["mu_surf"] == 0.3 and cube.attrs["n_facets"] == 576
    np.testing.assert_allclose(cube["slip_angle_deg"], [0.0, 0.2 / (math.pi / 180)])
    assert float(cube["mass"]) == 20.0 and float(cube["tread_width"]) == MESH.width
    for omega in grids["omega"]:
        for angle in grids["slip_angle"]:
            ref = alone(Conditions(omega=omega, mass=20.0, width=0.2, gravity=3.71), angle)
            point = cube.sel(omega=omega, slip_angle=angle)
            for key in ("v_avg", "power_avg", "fy_avg", "mz_avg", "n_steps"):
                assert float(point[key]) == float(ref[key]), key
    one = condition_cube(geometry, CONDITIONS, SOLVER, {"slip_angle": [0.2]}, mesh=MESH, medium3d=MEDIUM)
    assert one["v_avg"].dims == ("slip_angle",) and float(one["fy_avg"][0]) == alone(CONDITIONS, 0.2)["fy_avg"]


def test_condition_cube_refuses_a_side_slip_angle_without_a_mesh_or_out_of_range():
    geometry = four_spoke(BEND, 0.1, segments_per_bar=4)
    with pytest.raises(ValueError, match="slip_angle: the 3D law's"):
        condition_cube(geometry, CONDITIONS, SOLVER, {"slip_angle": [0.1]})
    with pytest.raises(ValueError, match="slip_angle = 2.0 rad"):
        condition_cube(geometry, CONDITIONS, SOLVER, {"omega": [1.0], "slip_angle": [0.0, 2.0]}, mesh=MESH)


def test_dynamic_slip_curve_is_the_free_run_at_each_drawbar():
    drawbars = [0.0, 3.0]
    curve = rft3d.dynamic_slip_curve(
        MESH, drawbars, 20.0, omega=0.8, slip_angle=0.1, medium=MEDIUM, gravity=3.71, solver=SOLVER, threads=2
    )
    for i, d in enumerate(drawbars):
        c = Conditions(omega=0.8, mass=20.0, width=0.2, gravity=3.71, drawbar=d, initial_axle_height=MESH.outer_radius)
        ref = alone(c, 0.1)
        assert curve["slip"][i] == ref["slip"] and curve["lateral_force"][i] == ref["fy_avg"]
        assert curve["sinkage"][i] == MESH.outer_radius - ref["axle_height_avg"]
        assert curve["torque"][i] == ref["power_avg"] / 0.8
    assert curve["slip"][1] > curve["slip"][0]  # a harder pull, more slip
    assert curve["efficiency"][1] == pytest.approx(3.0 * curve["vx"][1] / curve["power"][1])


FOUR_SPOKE_3D = [
    "four-spoke", "--bend-angle-deg", "150", "--length", "0.1", "--segments", "4", "--tread-width", "0.2",
    "--gravity", "3.71", "--model", "rft3d", "--mu-int", "0.4", "--mu-surf", "0.3", "--density", "1500",
    "--plate-thickness", "0.004",
]  # fmt: skip


def test_cli_sweep_under_the_3d_law_writes_the_cube_of_condition_cube(tmp_path, capsys):
    out = tmp_path / "cube.nc"
    argv = ["sweep", *FOUR_SPOKE_3D, "--mass", "20", "--omega", "0.8", "--slip-angle-deg", "-10,0,10"]
    argv += ["--duration", str(4 * 2 * math.pi / 0.8), "--steady-rtol", "0.05", "--threads", "2", "-o", str(out)]
    assert main(argv) == 0
    assert "slip_angle 3; ok 3" in capsys.readouterr().out
    cube = xr.open_dataset(out)
    ref = condition_cube(
        four_spoke(BEND, 0.1, segments_per_bar=4),
        CONDITIONS,
        SolverSettings(averaging="exact", duration=4 * 2 * math.pi / 0.8, steady_rtol=0.05),
        {"slip_angle": np.array([-10.0, 0.0, 10.0]) * math.pi / 180},
        mesh=MESH,
        medium3d=MEDIUM,
    )
    for key in ("v_avg", "fy_avg", "mz_avg", "status"):
        np.testing.assert_array_equal(cube[key].values, ref[key].values)
    assert cube.attrs["force_law"] == "rft3d"
    assert json.loads(cube.attrs["config_json"])["command"][-1] == str(out)


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--model", "rft3d", "--plate-thickness", "0.004", "--slip-angle-deg", "0,95"], "--slip-angle-deg = 95 deg"),
        (["--slip-angle-deg", "10"], "--slip-angle-deg: applies to --model rft3d only"),
    ],
)
def test_cli_sweep_refuses_bad_3d_flags_before_running(tmp_path, capsys, extra, message):
    out = tmp_path / "c.nc"
    with pytest.raises(SystemExit) as exc:
        main(
            [
                "sweep",
                "four-spoke",
                "--bend-angle-deg",
                "150",
                "--length",
                "0.1",
                "--tread-width",
                "0.2",
                "--mass",
                "20",
                "--omega",
                "1,2",
                *extra,
                "-o",
                str(out),
            ]
        )
    assert exc.value.code == 2 and message in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize(
    "command, extra, message",
    [
        ("simulate", ["--averaging", "thesis"], "--averaging thesis: applies to --model rft2d only"),
        ("simulate", ["--crossings", "2,5"], "--crossings 2,5: applies to --model rft2d only"),
        ("simulate", ["--periods", "7"], "--periods 7: applies to --model rft2d only"),
        ("simulate", ["--drft-surface-drop", "1"], "--drft-surface-drop: applies to --model rft2d only"),
        ("sweep", ["--averaging", "thesis", "-o", "c.nc"], "--averaging thesis: applies to --model rft2d only"),
    ],
)
def test_cli_refuses_the_2d_laws_averaging_flags_under_the_3d_law(
    tmp_path, monkeypatch, capsys, command, extra, message
):
    """The 3D law averages whole tread periods (exact mode): a 2D window asked for is refused, not replaced."""
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exc:
        main([command, *FOUR_SPOKE_3D, "--mass", "20", "--omega", "0.8", *extra])
    assert exc.value.code == 2 and message in capsys.readouterr().err
    assert not (tmp_path / "c.nc").exists()


def test_cli_dynamic_slip_curve_under_the_3d_law(capsys):
    argv = ["slip-curve", *FOUR_SPOKE_3D, "--mass", "20", "--omega", "0.8", "--slip-angle-deg", "10"]
    assert main([*argv, "--slips", "0.2:0.4:0.2", "--dynamic", "--json"]) in (0, 1)
    out, err = capsys.readouterr()
    doc = json.loads(out)
    assert err.endswith("rftcore: 2/2 points\n")  # the free runs' counter (stdout stays the JSON)
    qs, dyn = doc["quasi_static"], doc["dynamic"]
    assert "lateral_force" in dyn and len(dyn["slip"]) == 2
    ref = rft3d.dynamic_slip_curve(
        MESH, qs["drawbar_pull"], 20.0, omega=0.8, slip_angle=10 * math.pi / 180, medium=MEDIUM, gravity=3.71
    )
    np.testing.assert_array_equal(np.array(dyn["slip"], dtype=float), ref["slip"])
    np.testing.assert_array_equal(np.array(dyn["lateral_force"], dtype=float), ref["lateral_force"])
    main([*argv, "--slips", "0.2:0.4:0.2", "--dynamic", "--json", "--quiet"])
    assert capsys.readouterr().err == ""


def test_condition_cube_matches_the_3d_medium_to_the_conditions_sand():
    from rftcore.model.media import medium

    mars = replace(CONDITIONS, medium=medium("mars_mms"))
    cube = condition_cube(four_spoke(BEND, 0.1, segments_per_bar=4), mars, SOLVER, {"slip_angle": [0.1]}, mesh=MESH)
    want = Medium3D.matched(mars.medium)
    assert cube.attrs["medium"] == want.name and cube.attrs["density_kg_m3"] == want.density
    assert float(cube["v_avg"][0]) == alone(mars, 0.1, medium=want)["v_avg"]


@pytest.mark.parametrize(
    "change, status",
    [
        (dict(initial_axle_height=200.0), Status.RUNAWAY),  # falls through the air past the runaway speed
        (dict(drawbar=1000.0), Status.RUNAWAY),  # pulled backwards ever faster
    ],
)
def test_a_wheel_that_never_settles_in_the_sand_is_not_ok_and_has_no_averages(change, status):
    # the 2D law's statuses for the same runs, and no numbers stored for a motion that has not settled
    result = alone(replace(CONDITIONS, **change), 0.0, SolverSettings(averaging="exact", exact_turns=4))
    assert result["status"] == status
    # ended at the step where the axle passed the runaway speed (10 m/s), as the 2D integrator ends it: the fall
    # from 200 m once ran on through its landing at 38 m/s, 159,084 steps, to be judged from the stored rows
    assert result["n_steps"] < 50
    for key in ("v_avg", "power_avg", "slip", "axle_height_avg", "fy_avg"):
        assert math.isnan(result[key]), key
    assert rft3d.simulate(MESH, CONDITIONS, SOLVER, medium=MEDIUM)["status"] == Status.OK  # the same wheel settles


@pytest.mark.parametrize(
    "z, x, status",
    [
        (lambda t: -0.05 + 0.0 * t, lambda t: 0.1 * t, Status.OK),  # rolls at 0.1 m/s, steady height
        (lambda t: -0.05 - 2e-4 * t, lambda t: 0.1 * t, Status.NO_STEADY_STATE),  # sinks 2 mm per metre travelled
        (lambda t: 2.0 - 1.855 * t**2, lambda t: 0.0 * t, Status.NO_STEADY_STATE),  # falls through the air, v = 0
        (lambda t: -0.05 + 0.0 * t, lambda t: -0.01 * t**2, Status.RUNAWAY),  # backwards ever faster
        (lambda t: -0.05 + 0.0 * t, lambda t: 0.1 * t + 0.01 * t**2, Status.NO_STEADY_STATE),  # speeding up
    ],
)
def test_the_3d_window_is_settled_only_where_speed_power_and_height_are(z, x, status):
    # the rule on motions written here: v and P of the window's halves, and the axle's vertical drift
    t = np.linspace(0.0, 10.0, 2001)
    energy = 5.0 * t  # a steady 5 W
    v_floor, p_floor = 1e-4, 5e-3
    assert rft3d.window_status(t, x(t), z(t), energy, 5.0, 10.0, v_floor, p_floor, 1e-3) == status


def test_what_the_3d_law_does_not_read_or_cannot_average_is_refused_before_any_step(monkeypatch):
    ran = []
    monkeypatch.setattr(rft3d, "integrate_planar", lambda *a: ran.append(a))
    cases = [
        (dict(conditions=replace(CONDITIONS, drft_surface_drop=1.0)), "conditions.drft_surface_drop = 1.0: the 3D"),
        (dict(solver=SolverSettings(averaging="exact", duration=1.0)), "duration = 1 s (solver duration"),
        (dict(slip_angle=math.nan), "slip_angle = nan rad: must be a finite number in (-pi/2, pi/2)"),
        (dict(slip_angle=np.array([0.1, 0.2])), "one angle (rad); sweep takes one per condition"),
    ]
    for change, message in cases:
        kwargs = {"conditions": CONDITIONS, "solver": SOLVER, "slip_angle": 0.0, **change}
        with pytest.raises(ValueError, match=re.escape(message)):
            rft3d.simulate(MESH, kwargs["conditions"], kwargs["solver"], medium=MEDIUM, slip_angle=kwargs["slip_angle"])
    with pytest.raises(ValueError, match=re.escape("conditions[1].drft_surface_drop = 1.0")):
        rft3d.sweep(MESH, [CONDITIONS, replace(CONDITIONS, drft_surface_drop=1.0)], SOLVER)
    with pytest.raises(TypeError, match="geometry = None: must be a rftcore.WheelGeometry"):
        condition_cube(None, CONDITIONS, SOLVER, {"omega": [0.8]}, mesh=MESH, medium3d=MEDIUM)
    with pytest.raises(ValueError, match=re.escape("slip_angle = [0.2, 0.1]: a grid must be strictly increasing")):
        condition_cube(four_spoke(BEND, 0.1, 4), CONDITIONS, SOLVER, {"slip_angle": [0.2, 0.1]}, mesh=MESH)
    with pytest.raises(ValueError, match="whole_periods = True: applies under the 2D law"):
        condition_cube(four_spoke(BEND, 0.1, 4), CONDITIONS, SOLVER, {"omega": [0.8]}, mesh=MESH, whole_periods=True)
    assert ran == []


@pytest.mark.parametrize(
    "z, x, status",
    [
        # stalled (held by a pull equal to its thrust): x creeps by nm, far under the floor 1e-3 omega R_out
        (lambda t: -0.05 + 0.0 * t, lambda t: 1e-9 * t**2, Status.OK),
        # sank 2 mm in the window's first half, then held: the window still holds the transient
        (lambda t: -0.05 - 8e-4 * np.clip(t - 5.0, 0.0, 2.5), lambda t: 0.1 * t, Status.NO_STEADY_STATE),
        # forward and slowing down, backward and slowing down: not settled, but not running away either
        (lambda t: -0.05 + 0.0 * t, lambda t: 0.1 * t - 1e-3 * t**2, Status.NO_STEADY_STATE),
        (lambda t: -0.05 + 0.0 * t, lambda t: -0.1 * t + 1e-3 * t**2, Status.NO_STEADY_STATE),
    ],
)
def test_the_3d_window_rule_at_rest_after_a_transient_and_while_slowing_down(z, x, status):
    # the rule of docs/rft3d.md on motions written here: the floors set the scale of a wheel at rest, the
    # vertical drift is that of the whole window, RUNAWAY only going backwards ever faster
    t = np.linspace(0.0, 10.0, 2001)
    energy = 5.0 * t
    assert rft3d.window_status(t, x(t), z(t), energy, 5.0, 10.0, 1e-4, 5e-3, 1e-3) == status


def _written_run(monkeypatch, capacity, duration=9.0, n_rows=1001, code=Status.OK):
    """simulate on a trajectory written here (linear in t, where the trapezoid rule is exact) in place of the
    integrator's, stored as the kernel stores it: row i at i % capacity."""
    v, p, h0, c = 0.05, 3.0, 0.07, 1e-3  # m/s, W, m, m/s (a slow rise, within steady_rtol of v)

    def write(y0, t_end, *args):
        traj = args[-1]
        for i, t in enumerate(np.linspace(0.0, t_end, n_rows)):
            row = np.zeros(k3d.N_TRAJ3)
            row[[k3d.T_T, k3d.T_VX, k3d.T_X, k3d.T_Z, k3d.T_E]] = t, v, v * t, h0 + c * t, p * t
            row[[k3d.T_FY, k3d.T_MX, k3d.T_MZ]] = 1.0 + 2.0 * t, 3.0 - t, 0.5 + 4.0 * t
            traj[i % traj.shape[0]] = row
        return int(code), n_rows, n_rows, t_end

    monkeypatch.setattr(rft3d, "integrate_planar", write)
    if capacity is not None:
        monkeypatch.setattr(rft3d, "TRAJECTORY_CAPACITY", capacity)
    solver = SolverSettings(averaging="exact", duration=duration, steady_rtol=0.05)
    return rft3d.simulate(MESH, CONDITIONS, solver, medium=MEDIUM), (v, p, h0, c)


@pytest.mark.parametrize("capacity", [None, 700])  # 700 rows: the ring buffer wraps, the window (437) still fits
def test_averages_over_whole_tread_periods_of_a_written_trajectory(monkeypatch, capacity):
    # 9 s at 0.8 rad/s: the second half (4.5 s) holds 2 whole tread periods (pi / 2 / 0.8 = 1.96 s), not 3
    r, (v, p, h0, c) = _written_run(monkeypatch, capacity)
    period = 0.5 * math.pi / CONDITIONS.omega
    t0, t1 = 9.0 - 2 * period, 9.0
    assert r["status"] == Status.OK
    assert r["t_first"] == pytest.approx(t0, rel=1e-12) and r["t_last"] == t1
    mid = 0.5 * (t0 + t1)  # the mean of a linear function over the window
    want = dict(v_avg=v, power_avg=p, axle_height_avg=h0 + c * mid, sinkage_avg=MESH.outer_radius - h0 - c * mid)
    want.update(fy_avg=1.0 + 2.0 * mid, mx_avg=3.0 - mid, mz_avg=0.5 + 4.0 * mid)
    want.update(slip=1.0 - v / (CONDITIONS.omega * MESH.outer_radius))
    for key, value in want.items():
        assert r[key] == pytest.approx(value, rel=1e-11), key


def test_a_failed_integration_keeps_its_status_and_has_no_averages(monkeypatch):
    # the integrator's own failure (here its step budget) over a motion that would have looked settled
    r, _ = _written_run(monkeypatch, None, code=Status.STEP_BUDGET)
    assert r["status"] == Status.STEP_BUDGET
    assert all(math.isnan(r[k]) for k in ("v_avg", "power_avg", "axle_height_avg", "fy_avg", "t_first"))
    # and the real integrator out of steps
    real = rft3d.simulate(MESH, CONDITIONS, SolverSettings(averaging="exact", exact_turns=4, max_steps=30))
    assert real["status"] == Status.STEP_BUDGET and math.isnan(real["v_avg"])


def test_a_run_shorter_than_two_tread_periods_is_refused():
    # 1.5 tread periods: the second half (0.75 of one) would hold no whole period to average
    period = 0.5 * math.pi / CONDITIONS.omega
    with pytest.raises(ValueError, match="must be >= 2 tread periods"):
        rft3d.simulate(MESH, CONDITIONS, SolverSettings(averaging="exact", duration=1.5 * period), medium=MEDIUM)


def test_the_rig_spring_lifts_the_wheel():
    # eq. 1.16: the spring carries spring_mass g of the weight, the sand the rest (the inertia stays the mass's)
    r = rft3d.sweep(MESH, [CONDITIONS, replace(CONDITIONS, spring_mass=10.0)], SOLVER, medium=MEDIUM)
    assert np.all(r["status"] == 0)
    assert r["sinkage_avg"][1] < 0.9 * r["sinkage_avg"][0]  # half the weight on the sand: a shallower ride


def test_a_sweep_over_two_gravities_runs_each_point_in_its_own_sand():
    # the mesh is packed once per gravity (xi_n scales with g): each point as it runs alone
    conds = [CONDITIONS, replace(CONDITIONS, gravity=9.81)]
    swept = rft3d.sweep(MESH, conds, SOLVER, medium=MEDIUM)
    for i, c in enumerate(conds):
        ref = alone(c, 0.0)
        for key in ("status", "v_avg", "power_avg", "axle_height_avg"):
            assert swept[key][i] == ref[key], key


def test_a_run_that_has_not_settled_to_the_stated_tolerance_has_no_averages():
    # the wheel that settles to 5% (SOLVER) has not to 1e-7 after 4 turns: its window's halves differ, so no
    # numbers are stored, and its status says why (not a runaway: it rolls forward at a steady pace)
    strict = SolverSettings(averaging="exact", exact_turns=4, steady_rtol=1e-7)
    assert alone(CONDITIONS, 0.0)["status"] == Status.OK
    r = alone(CONDITIONS, 0.0, solver=strict)
    assert r["status"] == Status.NO_STEADY_STATE
    assert all(math.isnan(r[k]) for k in ("v_avg", "power_avg", "slip", "axle_height_avg", "fy_avg", "mz_avg"))
    assert 0.5 * r["t_last"] <= r["t_first"] < r["t_last"]  # the window it tested (in the second half) is reported
