"""Sweeps: C-order points, chunk runs equal direct simulations, merged cubes with units and provenance."""

import json
import math
from dataclasses import replace

import numpy as np
import pytest
import xarray as xr
from test_config import SCHEMA

from rftcore import Conditions, SolverSettings, four_spoke, simulate, superball
from rftcore.api.cubes import merge_chunks, point_inputs, run_chunk, transient_bias
from rftcore.config import validate_config
from rftcore.model.status import Status
from rftcore.output.netcdf import write_netcdf
from rftcore.studies.sweep_cubes import points_json, sweep_spec, write_chunk, write_cube

DEG = math.pi / 180


@pytest.fixture(scope="module")
def tiny():
    return validate_config(
        {
            "solver": {"exact_turns": 6},
            "four_spoke": {"bend_angle_deg": [150, 230], "omega": [4.0, 6.0], "length": [0.2, 0.3], "mass": 30.0},
            "superball": {"chi": [0.7, 2.0], "omega": [5.0], "radius": 0.2, "n_segments": 40},
        },
        SCHEMA,
    )


def test_dimensions_follow_the_config(tiny):
    spec = sweep_spec("four_spoke", tiny)
    assert list(spec.dims) == ["length", "bend_angle", "omega"] and spec.shape == (2, 2, 2)
    np.testing.assert_allclose(spec.dims["bend_angle"], [150 * DEG, 230 * DEG])
    assert spec.fixed["mass"] == 30.0 and spec.n_points == 8
    # C order: the last dimension varies fastest
    assert spec.point(1) == {**spec.fixed, "length": 0.2, "bend_angle": 150 * DEG, "omega": 6.0}
    assert spec.point(4)["length"] == 0.3
    assert spec.chunks(3) == [(0, 3), (3, 6), (6, 8)]


def test_chunk_equals_direct_simulation(tiny):
    spec = sweep_spec("four_spoke", tiny)
    chunk = run_chunk(spec, 2, 5, progress=False)
    for index in (2, 4):
        p = spec.point(index)
        direct = simulate(
            four_spoke(p["bend_angle"], p["length"]), Conditions(omega=p["omega"], mass=30.0, width=0.01), spec.solver
        )
        row = chunk.sel(point=index)
        assert int(row["status"]) == direct.status
        assert float(row["v_avg"]) == direct.v_avg and float(row["power_avg"]) == direct.power_avg
        assert float(row["thesis_v_avg"]) == direct.thesis_v_avg


def test_points_json_holds_what_the_points_depend_on_and_nothing_read_later(tiny):
    def variant(study, section=None, solver=None):
        changed = {**tiny, study: {**tiny[study], **(section or {})}, "solver": {**tiny["solver"], **(solver or {})}}
        return points_json(study, validate_config(changed, SCHEMA))

    base = points_json("four_spoke", tiny)
    record = json.loads(base)
    assert record["dims"]["length"] == [0.2, 0.3] and record["fixed"]["mass"] == 30.0
    assert record["solver"]["averaging"] == "exact" and record["gravity"] == tiny["gravity"]
    # read only after the sweep (optima, validity window): the chunks need not rerun
    assert variant("four_spoke", {"tangency_threshold": 0.2}) == base
    assert variant("four_spoke", {"validity_deg": [100, 260]}) == base
    # what the points' numbers depend on
    for changed in (
        variant("four_spoke", {"mass": 31.0}),
        variant("four_spoke", {"omega": [4.0, 6.5]}),
        variant("four_spoke", {"segments_per_bar": 9}),
        variant("four_spoke", solver={"rtol": 1e-5}),
        variant("four_spoke", solver={"transient_flag": 0.02}),
    ):
        assert changed != base
    assert variant("superball", {"contact_smoothing": 2e-4}) != points_json("superball", tiny)


def test_superball_points_use_the_section_values(tiny):
    spec = sweep_spec("superball", tiny)
    geometry, conditions = point_inputs(spec, 1)
    assert geometry.design == "superball" and geometry.n_segments == 40
    assert geometry.parameters["chi"] == 2.0 and conditions.omega == 5.0
    assert spec.solver.contact_smoothing == tiny["superball"]["contact_smoothing"]
    expected = superball(2.0, 0.2, n_segments=40)
    np.testing.assert_array_equal(geometry.x, expected.x)


def test_merged_cube_has_units_provenance_and_status_flags(tiny, tmp_path):
    spec = sweep_spec("four_spoke", tiny)
    paths = []
    for i, (a, b) in enumerate(spec.chunks(5)):
        paths.append(tmp_path / f"{i}.nc")
        write_chunk(spec, a, b, paths[-1])
    write_cube("four_spoke", tiny, paths[::-1], tmp_path / "merged.nc", git_rev="abc123")  # any order of the files
    cube = xr.load_dataset(tmp_path / "merged.nc")
    assert cube["v_avg"].dims == ("length", "bend_angle", "omega")
    for name in ("length", "bend_angle", "omega"):
        assert cube[name].attrs["units"] and cube[name].attrs["long_name"]
    np.testing.assert_allclose(cube["bend_angle_deg"], [150, 230])
    assert cube.attrs["Conventions"] == "CF-1.10" and cube.attrs["git_revision"] == "abc123"
    assert json.loads(cube.attrs["config_json"])["four_spoke"]["mass"] == 30.0
    assert cube["status"].attrs["flag_meanings"].split()[0] == "ok"
    ok = cube["status"] == Status.OK
    assert bool(ok.any())
    assert bool(np.isfinite(cube["v_avg"].where(ok)).sum() == ok.sum())
    assert bool(cube["v_avg"].where(~ok).isnull().all())
    # the flattened chunk values land at their grid positions
    direct = run_chunk(spec, 7, 8, progress=False)
    assert float(cube["power_avg"].isel(length=1, bend_angle=1, omega=1)) == float(direct["power_avg"][0])
    path = tmp_path / "cube.nc"
    write_netcdf(cube, path)
    with xr.open_dataset(path) as ds:
        assert ds["v_avg"].encoding["zlib"] is True
        xr.testing.assert_identical(ds.load(), cube)


def test_missing_or_repeated_chunk_is_an_error(tiny, tmp_path):
    spec = sweep_spec("four_spoke", tiny)
    a, b = tmp_path / "a.nc", tmp_path / "b.nc"
    write_chunk(spec, 0, 4, a)
    write_chunk(spec, 3, 8, b)
    with pytest.raises(ValueError, match="expected 0..7 once each"):
        merge_chunks(spec, [xr.load_dataset(a)])
    with pytest.raises(ValueError, match="once each"):
        merge_chunks(spec, [xr.load_dataset(p) for p in (a, b)])


def test_transient_flag_compares_the_two_averages():
    cube = xr.Dataset(
        {
            "status": ("x", [0, 0, 0, 1]),
            "thesis_status": ("x", [0, 0, 0, 0]),
            "v_avg": ("x", [1.0, 1.0, 1.0, np.nan]),
            "thesis_v_avg": ("x", [1.005, 1.02, 1.0, 1.0]),
            "power_avg": ("x", [10.0, 10.0, 10.0, np.nan]),
            "thesis_power_avg": ("x", [10.0, 10.0, 10.5, 10.0]),
        }
    )
    assert transient_bias(cube, 0.01).values.tolist() == [0, 1, 1, 0]


@pytest.mark.parametrize("bend_angle_deg, omega", [(150, 25 * DEG), (270, 5.0), (160, 3.0)])
def test_exact_runs_carry_the_thesis_window_digit_for_digit(bend_angle_deg, omega):
    """The thesis window taken from a long exact-mode run equals a thesis-mode run (same steps to crossing 6)."""
    from rftcore import SolverSettings

    wheel = four_spoke(bend_angle_deg * DEG, 0.25)
    conditions = Conditions(omega=omega, mass=68.0, width=0.01)
    thesis = simulate(wheel, conditions, SolverSettings(averaging="thesis"))
    exact = simulate(wheel, conditions, SolverSettings(averaging="exact"))
    assert thesis.status == Status.OK and exact.thesis_status == Status.OK
    assert exact.thesis_v_avg == thesis.v_avg and exact.thesis_power_avg == thesis.power_avg


@pytest.mark.parametrize("length", [0.5, 1.0])
def test_thesis_mode_is_the_cubes_thesis_window_for_long_spokes(length):
    """Long spokes too: a thesis-mode run gives the window the cube stores, bit for bit, where its 6th crossing comes
    after two turns (140 deg, 0.5 m, 6 rad/s; 10 of these 51 points at 1 m), which thesis mode of two turns missed
    (it reported the settled average there), and where a max step of 0.1 x two turns bound (docs/model.md)."""
    from rftcore import SolverSettings
    from rftcore.api.simulation import sweep

    wheels = [four_spoke(theta * DEG, length) for theta in (140, *np.linspace(20, 340, 17))]
    pairs = [(w, Conditions(omega=omega, mass=68.0, width=0.01)) for w in wheels for omega in (1.0, 3.0, 6.0)]
    geometries, conditions = [p[0] for p in pairs], [p[1] for p in pairs]
    thesis = sweep(geometries, conditions, SolverSettings(averaging="thesis"), threads=2)
    exact = sweep(geometries, conditions, SolverSettings(averaging="exact"), threads=2)
    assert Status.TOO_FEW_CROSSINGS not in thesis["thesis_status"]
    window = np.isin(thesis["thesis_status"], [Status.OK, Status.TRANSIENT])
    assert window.all()
    # the same decision where the eight-turn run settles (thesis mode stops at its first passing check, so where the
    # long run drifts later it may say ok, or transient, where the cube says no_steady_state: docs/model.md)
    settled = exact["status"] == Status.OK
    np.testing.assert_array_equal(thesis["thesis_status"][settled], exact["thesis_status"][settled])
    np.testing.assert_array_equal(thesis["v_avg"][window], exact["thesis_v_avg"][window])
    np.testing.assert_array_equal(thesis["power_avg"][window], exact["thesis_power_avg"][window])


def test_condition_cube_of_any_wheel_is_its_points_simulated(tmp_path):
    from rftcore.api.cubes import condition_cube
    from rftcore.model.outlines import polar

    wheel = polar("0.1*(1 + 0.1*cos(6*phi))", 64)
    base = Conditions(omega=2.0, mass=3.0, width=0.05, gravity=3.71)
    solver = SolverSettings(averaging="exact", contact_smoothing=1e-4)
    cube = condition_cube(wheel, base, solver, {"mass": [2.0, 4.0], "omega": [1.0, 2.0, 3.0]})
    assert dict(cube.sizes) == {"mass": 2, "omega": 3} and cube["v_avg"].dims == ("mass", "omega")
    assert float(cube["gravity"]) == 3.71 and float(cube["drawbar"]) == 0.0 and float(cube["tread_width"]) == 0.05
    assert cube["omega"].attrs["units"] == "rad s-1" and "flag_meanings" in cube["status"].attrs
    for i, mass in enumerate((2.0, 4.0)):
        for j, omega in enumerate((1.0, 2.0, 3.0)):
            alone = simulate(wheel, Conditions(omega=omega, mass=mass, width=0.05, gravity=3.71), solver)
            point = cube.isel(mass=i, omega=j)
            assert int(point["status"]) == alone.status  # ok or not, as the point alone
            for name in ("v_avg", "power_avg", "thesis_v_avg"):  # NaN where it failed
                np.testing.assert_array_equal(point[name].values, getattr(alone, name))
    assert json.loads(cube.attrs["design_parameters_json"])["formula"] == "0.1*(1 + 0.1*cos(6*phi))"
    write_netcdf(cube, tmp_path / "cube.nc")  # CF types throughout: it writes and reads back
    xr.testing.assert_identical(xr.load_dataset(tmp_path / "cube.nc"), cube)
    # a grid of one value sets its condition; where none has more, the first grid stays a dimension
    one = condition_cube(wheel, base, solver, {"mass": [4.0], "omega": [1.0, 3.0]})
    assert dict(one.sizes) == {"omega": 2} and float(one["mass"]) == 4.0
    np.testing.assert_array_equal(one["v_avg"].values, cube["v_avg"].isel(mass=1, omega=[0, 2]).values)
    assert dict(condition_cube(wheel, base, solver, {"mass": [4.0], "omega": [3.0]}).sizes) == {"mass": 1}
    with pytest.raises(ValueError, match=r"mass = -1\.0 kg"):  # before anything runs
        condition_cube(wheel, base, solver, {"mass": [2.0, -1.0]})
    with pytest.raises(ValueError, match="give one or more of omega, mass, drawbar, gravity"):
        condition_cube(wheel, base, solver, {"width": [0.1]})


def test_a_wheel_sweep_entry_sets_its_own_window(tmp_path):
    from test_cli_outlines import uneven_six_lobed_rim

    from rftcore.studies import wheel_sweeps

    rim = uneven_six_lobed_rim(tmp_path / "rim.csv")  # repeats itself every 6 crossings, not every 4
    entry = {"name": "rim", "wheel": {"design": "outline", "file": str(rim)}, "tread_width": 0.05}
    entry |= {"omega": 2.0, "mass": 3.0}
    statuses, cubes = {}, {}
    for periods in (4, 6, None):  # None: the default, auto
        e = entry if periods is None else {**entry, "periods": periods}
        config = validate_config({"gravity": 3.71, "wheel_sweeps": {"sweeps": [e]}}, SCHEMA)
        cube = wheel_sweeps.sweep_cube(config["wheel_sweeps"]["sweeps"][0], config)
        statuses[periods], cubes[periods] = Status(int(cube["status"].values[0])), cube
        assert json.loads(cube.attrs["solver_json"])["periods"] == (periods or 4)
    assert statuses == {4: Status.NO_STEADY_STATE, 6: Status.OK, None: Status.OK}
    assert cubes[None]["periods"].values.tolist() == [6] and "periods" not in cubes[6]
    for name in ("v_avg", "power_avg", "thesis_v_avg", "n_rhs"):  # auto's second run is the run with 6, bit for bit
        np.testing.assert_array_equal(cubes[None][name].values, cubes[6][name].values, err_msg=name)


def test_whole_periods_leave_a_wheel_whose_lobes_are_copies_alone():
    """A four-spoke (symmetry 4: one crossing per period) and a round wheel: nothing is run again, the numbers are
    those without the option, and every point's window is solver.periods."""
    from rftcore import cylinder, four_spoke
    from rftcore.api.cubes import condition_cube
    from rftcore.api.settings import Conditions, SolverSettings
    from rftcore.api.simulation import whole_period_crossings

    solver = SolverSettings(averaging="exact", contact_smoothing=1e-4)
    base = Conditions(omega=3.0, mass=20.0, width=0.05)
    # the cylinder spins in place (v ~ 4e-5 m/s): one turn is ok at both speeds and costs a quarter of eight turns'
    # 2.7 million stiff steps (the omega 1 point of eight turns ends as step_budget)
    cases = (
        (four_spoke(150 * math.pi / 180, 0.25, segments_per_bar=10), solver),
        (cylinder(0.2, n_segments=60), replace(solver, exact_turns=1.0)),
    )
    for wheel, run_solver in cases:
        plain = condition_cube(wheel, base, run_solver, {"omega": [1.0, 3.0]})
        auto = condition_cube(wheel, base, run_solver, {"omega": [1.0, 3.0]}, whole_periods=True)
        assert plain["status"].values.tolist() == [0, 0] and auto["periods"].values.tolist() == [4, 4]
        xr.testing.assert_identical(auto.drop_vars("periods"), plain)
    four = four_spoke(2.6, 0.25)
    turn = 2 * math.pi  # s at omega 1: four periods of the four-spoke
    assert whole_period_crossings(cylinder(0.2), 1.0, solver, 40, 10.0) is None  # round: no period to span
    assert whole_period_crossings(four, 1.0, solver, 12, 3 * turn) is None  # 1 per period
    assert whole_period_crossings(four, 1.0, solver, 0, 10.0) is None  # no crossings: cannot tell
    assert whole_period_crossings(four, 1.0, solver, 3 * 4 * 10, 10 * turn) == 6  # 3 per period: windows of 6
    assert whole_period_crossings(four, 1.0, solver, round(3.5 * 4 * 10), 10 * turn) is None  # not locked
    small = SolverSettings(averaging="exact", marker_capacity=11)
    assert whole_period_crossings(four, 1.0, small, 3 * 4 * 10, 10 * turn) is None  # 2 x 6 + 1 > 11 markers


def test_cost_of_transport_is_power_over_the_weight_the_sand_carries():
    # P / ((m - m_spring) g v): a spring (the rig of A.2) takes part of the weight off the sand
    c = Conditions(omega=5.2, mass=68.0, width=0.01, spring_mass=20.0, gravity=3.71)
    r = simulate(four_spoke(160 * math.pi / 180, 0.25), c, SolverSettings(averaging="exact"))
    assert r.status == Status.OK
    assert r.cost_of_transport == pytest.approx(r.power_avg / ((68.0 - 20.0) * 3.71 * r.v_avg), rel=1e-12)
