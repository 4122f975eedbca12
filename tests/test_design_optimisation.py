"""Design optimisation (issue 20): the optimiser beats the thesis' grids in few simulations, its Pareto fronts are
non-dominated by the grid, failed designs are infeasible, and the searches are deterministic."""

import math
import re
from dataclasses import replace

import numpy as np
import pytest
from test_config import SCHEMA

from rftcore.analysis.design_optimisation import (
    DesignProblem,
    Evaluator,
    default_budget,
    dominated_by,
    first_population,
    non_dominated,
    optimise,
    pareto_front,
    spec_problem,
)
from rftcore.api.cubes import run_chunk
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.config import grid, validate_config
from rftcore.model.media import GENERIC_SAND
from rftcore.studies.sweep_cubes import sweep_spec

DEG = math.pi / 180
CONFIG = validate_config({}, SCHEMA)  # the defaults: the four_spoke and length_study cubes of the workflow
THETA = (45 * DEG, 315 * DEG)


def grid_designs(*axes):
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.column_stack([m.ravel() for m in mesh])


def test_evaluations_equal_the_cube_points():
    spec = sweep_spec("four_spoke", CONFIG)
    index = 23 * 22 + 11  # bend angle 155 deg, omega 5.2 rad/s
    point = spec.point(index)
    row = Evaluator(spec_problem(spec, {"bend_angle": THETA}, omega=point["omega"]))([[point["bend_angle"]]])[0]
    chunk = run_chunk(spec, index, index + 1, progress=False)
    assert row["v_avg"] == float(chunk["v_avg"][0]) and row["power_avg"] == float(chunk["power_avg"][0])


@pytest.mark.parametrize("omega_index", [0, 11, 22])
def test_one_angle_beats_the_55_grid_angles_in_20_simulations(omega_index):
    spec = sweep_spec("four_spoke", CONFIG)
    omega = float(spec.dims["omega"][omega_index])
    problem = spec_problem(spec, {"bend_angle": THETA}, omega=omega)
    angles = spec.dims["bend_angle"]
    assert angles.size == 55
    grid_best = max(r["v_avg"] for r in Evaluator(problem)(angles[:, None]))
    found = optimise(problem, "v", budget=20)
    assert found.n_evaluations <= 20 and found.history.sizes["evaluation"] == found.n_evaluations
    assert found.value >= grid_best
    assert found.row["status"] == "ok" and THETA[0] <= found.x["bend_angle"] <= THETA[1]


def test_angle_and_length_beat_the_330_grid_points_in_60_simulations():
    spec = sweep_spec("length_study", CONFIG)
    omega = float(spec.dims["omega"][11])
    lengths = spec.dims["length"]
    bounds = {"bend_angle": THETA, "length": (lengths.min(), lengths.max())}
    problem = spec_problem(spec, bounds, omega=omega)
    designs = grid_designs(spec.dims["bend_angle"], lengths)
    assert len(designs) == 330
    grid_best = max(r["v_avg"] for r in Evaluator(problem)(designs))
    found = optimise(problem, "v", budget=60)
    assert found.n_evaluations <= 60
    assert found.value >= grid_best


@pytest.mark.parametrize("objectives", [("v", "power"), ("v", "cost_of_transport")])
def test_pareto_front_is_not_dominated_by_any_grid_point(objectives, monkeypatch):
    from rftcore.analysis import design_optimisation as dopt

    spec = sweep_spec("four_spoke", CONFIG)
    problem = spec_problem(spec, {"bend_angle": THETA}, omega=float(spec.dims["omega"][11]))
    made = []
    monkeypatch.setattr(dopt, "Evaluator", type("Kept", (Evaluator,), {"__init__": lambda self, *a, **k: (
        made.append(self), Evaluator.__init__(self, *a, **k))[1]}))  # fmt: skip
    front = pareto_front(problem, objectives, population=20, generations=10, seed=3)
    (evaluator,) = made
    # no feasible design the search evaluated (the polish's neighbours too) dominates a front point (it kept up to 16)
    feasible = [r for r in evaluator.history if r["feasible"]]
    history_f = np.column_stack([evaluator.scores(feasible, o) for o in objectives])
    front_scores = np.column_stack([evaluator.scores([r for r in feasible if r["evaluation"] in set(
        front["evaluation"].values)], o) for o in objectives])  # fmt: skip
    assert len(front_scores) == front.sizes["front"] and not dominated_by(front_scores, history_f).any()
    fields = [("v_avg", -1), ("power_avg" if objectives[1] == "power" else "cost_of_transport", 1)]
    rows = Evaluator(problem)(spec.dims["bend_angle"][:, None])
    grid_f = np.array([[s * r[f] for f, s in fields] for r in rows])
    front_f = np.column_stack([s * front[f].values for f, s in fields])
    assert len(front_f) >= 10
    # strictly: no grid point is at least as good in both objectives and better in one; beyond the steady-state
    # tolerance (the averages' own resolution, steady_rtol): none would be if its values were that much worse
    rtol = spec.solver.steady_rtol
    strict = [bool((np.all(grid_f <= f, axis=1) & np.any(grid_f < f, axis=1)).any()) for f in front_f]
    worse = [grid_f + rtol * abs(f) for f in front_f]
    beyond = [bool((np.all(g <= f, axis=1) & np.any(g < f, axis=1)).any()) for g, f in zip(worse, front_f)]
    assert not any(beyond) and sum(strict) <= 1
    np.testing.assert_array_equal(dominated_by(front_f, grid_f), strict)
    np.testing.assert_array_equal(dominated_by(front_f, grid_f, rtol), beyond)
    # and the front spans the trade-off: its fastest point is at least as fast as the grid's fastest
    assert front["v_avg"].max() >= -grid_f[:, 0].min()


def test_pareto_front_over_two_variables_refines_its_ends_with_the_default_budget():
    # two variables: the ends' searches need more than their 7 x 3 initial grid (a budget of 20 could not run)
    problem = DesignProblem(
        "four-spoke",
        {"bend_angle": (90 * DEG, 270 * DEG), "length": (0.2, 0.4)},
        Conditions(omega=5.0, mass=68.0, width=0.01),
    )
    front = pareto_front(problem, ("v", "power"), population=8, generations=2)
    assert front.sizes["front"] >= 2 and "ends refined by 60 simulations each" in front.attrs["algorithm"]
    F = np.column_stack([-front["v_avg"].values, front["power_avg"].values])
    assert non_dominated(F).all()
    # the fastest end is the single-objective optimum's (or better): the refinement found it
    assert front["v_avg"].max() >= optimise(problem, "v", default_budget(2)).value - 1e-12


def test_the_first_pareto_population_holds_every_corner_of_the_box(monkeypatch):
    # two variables: a 7 x 3 initial grid, 21 points, one more than the default population of 20; the last grid
    # point is the corner at both upper bounds, which the grid's first 20 points left out
    low, high = np.array([90 * DEG, 0.2]), np.array([270 * DEG, 0.4])
    start = first_population(low, high, 20, seed=4)
    corners = grid_designs(*zip(low, high))
    assert start.shape == (20, 2) and all((start == c).all(axis=1).any() for c in corners)
    np.testing.assert_array_equal(start[:4], corners)  # the corners first, in the grid's order
    grid = grid_designs(np.linspace(low[0], high[0], 7), np.linspace(low[1], high[1], 3))
    rest = [x for x in grid if not any((x == c).all() for c in corners)]
    np.testing.assert_array_equal(start[4:], rest[:16])  # then the rest of the grid in its order, truncated
    # one variable: both bounds, the 5 inner grid points, then seeded uniform designs within the bounds
    one = first_population(low[:1], high[:1], 20, seed=4)
    np.testing.assert_array_equal(one[:7, 0], np.linspace(low[0], high[0], 7)[[0, 6, 1, 2, 3, 4, 5]])
    assert np.all((one[7:] >= low[0]) & (one[7:] <= high[0])) and len(np.unique(one)) == 20
    np.testing.assert_array_equal(one, first_population(low[:1], high[:1], 20, seed=4))  # deterministic
    assert not np.array_equal(one[7:], first_population(low[:1], high[:1], 20, seed=5)[7:])
    # more corners than the population: the first ones
    np.testing.assert_array_equal(
        first_population([0, 0, 0], [1, 1, 1], 4, 0), grid_designs([0, 1], [0, 1], [0, 1])[:4]
    )
    # and NSGA-II starts from it: the first batch simulated is this population
    batches = []
    simulate = Evaluator._simulate
    monkeypatch.setattr(Evaluator, "_simulate", lambda self, keys: batches.append(keys) or simulate(self, keys))
    bounds = {"bend_angle": (low[0], high[0]), "length": (low[1], high[1])}
    problem = DesignProblem("four-spoke", bounds, Conditions(omega=5.0, mass=68.0, width=0.01))
    pareto_front(problem, ("v", "power"), population=20, generations=1, seed=4, anchor_budget=0, polish_steps=())
    np.testing.assert_array_equal(np.array(batches[0]), start)


def test_non_dominated_against_a_brute_force_twin():
    rng = np.random.default_rng(7)
    F = rng.random((60, 2))
    twin = [not any((g <= f).all() and (g < f).any() for g in F) for f in F]
    np.testing.assert_array_equal(non_dominated(F), twin)


def test_searches_are_deterministic():
    spec = sweep_spec("four_spoke", CONFIG)
    problem = spec_problem(spec, {"bend_angle": THETA}, omega=4.0)
    a, b = optimise(problem, "cost_of_transport", 20), optimise(problem, "cost_of_transport", 20)
    assert a.x == b.x and a.value == b.value
    kwargs = dict(seed=5, generations=3, anchor_budget=0, polish_steps=())
    p, q = pareto_front(problem, **kwargs), pareto_front(problem, **kwargs)
    np.testing.assert_array_equal(p["bend_angle"].values, q["bend_angle"].values)


def test_failed_designs_are_infeasible_never_a_crash():
    conditions = Conditions(omega=5.0, mass=68.0, width=0.01)
    starved = SolverSettings(averaging="exact", max_steps=20)  # every run stops before it settles
    problem = DesignProblem("four-spoke", {"bend_angle": THETA}, conditions, solver=starved)
    found = optimise(problem, "v", 12)
    assert found.x is None and math.isnan(found.value)
    assert found.n_evaluations <= 12 and not found.history["feasible"].any()
    assert pareto_front(problem, population=6, generations=2).sizes["front"] == 0


def test_a_design_a_few_ulp_from_one_simulated_is_that_one():
    problem = DesignProblem("four-spoke", {"bend_angle": THETA}, Conditions(omega=5.0, mass=68.0, width=0.01))
    evaluator = Evaluator(problem)
    x = 160 * DEG
    (first,) = evaluator([[x]])
    nearby = [np.nextafter(x, math.inf), np.nextafter(np.nextafter(x, -math.inf), -math.inf), x * (1 + 4e-16)]
    assert all(r is first for r in evaluator(np.array(nearby)[:, None]))
    assert evaluator.n_evaluations == 1 and first["bend_angle"] == x
    (moved,) = evaluator([[x + 1e-9 * (THETA[1] - THETA[0])]])  # far above the rounding: a new design
    assert evaluator.n_evaluations == 2 and moved is not first


def test_a_failed_design_beside_the_optimum_does_not_mislead_the_search():
    # L = 1 m at 84% of zeta (a chi node of the uncertainty study): Brent's third probe, 157.08 deg, has no steady
    # state while 157.08 + 0.002 deg is ok.  Scored as infeasible, it made Brent give up the faster side and stop
    # at 151.0 deg, v 8.6278 m/s, 0.72% below a 1 deg scan's best (161 deg, 8.6897 m/s).
    sand = GENERIC_SAND.with_zeta_hat(GENERIC_SAND.zeta_hat * 0.9004990670999377)
    conditions = Conditions(omega=5.0, mass=68.0, width=0.01, medium=sand)
    bounds = {"bend_angle": (90 * DEG, 270 * DEG)}
    problem = DesignProblem("four-spoke", bounds, conditions, {"length": 1.0}, SolverSettings(averaging="exact"))
    found = optimise(problem, "v", 20)
    history = found.history
    failed = np.flatnonzero(history["status"].values == "no_steady_state")
    local = failed[history["stage"].values[failed] == "v: local"]
    assert local.size and found.n_infeasible == failed.size
    for i in local[local + 1 < history.sizes["evaluation"]]:  # each probed again, a resolution step (xatol) on
        step = history["bend_angle"].values[i + 1] - history["bend_angle"].values[i]
        assert abs(step) == pytest.approx(1e-5 * 180 * DEG, rel=1e-6)
    scan = Evaluator(problem)(np.arange(155.0, 168.0, 1.0)[:, None] * DEG)
    scan_best = max(r["v_avg"] for r in scan if r["feasible"])
    assert found.value >= (1 - 1e-3) * scan_best and 155 * DEG < found.x["bend_angle"] < 168 * DEG


def test_an_initial_grid_without_a_feasible_design_is_refined():
    # a slip window that only angles between two grid points (150, 180 deg) meet: the search must still find it
    conditions = Conditions(omega=5.2, mass=68.0, width=0.01)
    bounds = {"bend_angle": (90 * DEG, 270 * DEG)}
    free = DesignProblem("four-spoke", bounds, conditions, solver=SolverSettings(averaging="exact"))
    edges = sorted(r["slip"] for r in Evaluator(free)([[160 * DEG], [170 * DEG]]))
    problem = replace(free, slip_bounds=tuple(edges))
    grid = Evaluator(problem)(np.linspace(90, 270, 7)[:, None] * DEG)
    assert not any(r["feasible"] for r in grid)
    found = optimise(problem, "v", 20)
    assert found.x is not None and 158 * DEG < found.x["bend_angle"] < 172 * DEG
    assert edges[0] <= found.row["slip"] <= edges[1]
    assert "v: grid refined" in set(found.history["stage"].values) and found.n_evaluations <= 20


def test_constraints_bound_the_optimum():
    conditions = Conditions(omega=5.0, mass=68.0, width=0.01)
    free = optimise(DesignProblem("four-spoke", {"bend_angle": THETA}, conditions), "v", 20)
    limit = 0.9 * free.row["sinkage_avg"]  # the fastest angles sink deepest (Fig. 2-2 conditions)
    bounded = optimise(DesignProblem("four-spoke", {"bend_angle": THETA}, conditions, max_sinkage=limit), "v", 20)
    assert bounded.row["sinkage_avg"] <= limit < free.row["sinkage_avg"] and bounded.value < free.value
    history = bounded.history
    assert not history["feasible"].values[history["sinkage_avg"].values > limit].any()


def test_drawbar_pull_at_a_slip_beats_the_grid():
    conditions = Conditions(omega=1.0, mass=10.0, width=0.16)
    problem = DesignProblem("four-spoke", {"bend_angle": THETA}, conditions, fixed={"length": 0.066}, drawbar_slip=0.3)
    rows = Evaluator(problem, ("drawbar_pull",))(grid(CONFIG["four_spoke"]["bend_angle_deg"])[:, None] * DEG)
    found = optimise(problem, "drawbar_pull", 20)
    assert found.value >= max(r["drawbar_pull"] for r in rows) and found.n_evaluations <= 20


@pytest.mark.parametrize(
    "change, message",
    [
        ({"bounds": {"chi": (0.5, 2.0)}}, "'chi' is not a variable of four-spoke"),
        ({"bounds": {"bend_angle": (3.0, 1.0)}}, "bounds['bend_angle']"),
        ({"max_sinkage": -1.0}, "max_sinkage = -1.0"),
        ({"design": "wagon"}, "design = 'wagon'"),
        # bounds reaching where the design gives no wheel, in SI
        ({"bounds": {"bend_angle": (-1.0, 3.0)}}, "bounds['bend_angle'] = (-1.0, 3.0): must lie in (0, 6.28319) rad"),
        ({"bounds": {"length": (-1.0, 1.0)}}, "bounds['length'] = (-1.0, 1.0): must lie in (0, inf) m"),
        ({"fixed": {"length": -0.2}}, "fixed['length'] = -0.2: must lie in (0, inf) m"),
        ({"fixed": {"bend_angle": 2.0}}, "fixed['bend_angle'] = 2.0: bend_angle is bounded"),
        ({"plate_thickness": 0.01}, "plate_thickness = 0.01: applies under force_law 'rft3d' only"),
    ],
)
def test_bad_problems_name_the_field(change, message):
    kwargs = dict(design="four-spoke", bounds={"bend_angle": THETA}, conditions=Conditions(omega=5, mass=1, width=1))
    with pytest.raises(ValueError, match=None) as err:
        Evaluator(DesignProblem(**{**kwargs, **change}))
    assert message in str(err.value)


# A polar wheel (the outline issue's r(phi)): the optimiser's variables are its formula's parameters.
LOBED = "0.1*(1 + b*cos(8*phi))"
MARS_ROVER = dict(omega=3.0, mass=5.0, width=0.05, gravity=3.71)
SMOOTHED = SolverSettings(averaging="exact", contact_smoothing=1e-4)  # the CLI's default for solid wheels


def polar_problem(bounds=None, **fixed):
    fixed = {"r": LOBED, "n_segments": 64, **fixed}
    return DesignProblem("polar", bounds or {"b": (0.02, 0.2)}, Conditions(**MARS_ROVER), fixed, SMOOTHED)


def least_cost_beats_the_grid(problem, values):
    """The least cost of transport found in 20 simulations, checked against the grid ``values`` of the problem's one
    variable, whose best must lie inside the bounds (the search has something to find)."""
    rows = Evaluator(problem, ("cost_of_transport",))(np.asarray(values)[:, None])
    cot = np.array([r["cost_of_transport"] if r["feasible"] else np.inf for r in rows])
    best = int(np.argmin(cot))
    assert 0 < best < len(values) - 1
    found = optimise(problem, "cost_of_transport", 20)
    assert found.n_evaluations <= 20 and found.value <= cot[best]
    return found


def test_polar_lobe_depth_beats_the_grid_in_20_simulations():
    # cost of transport against the lobe depth b has an interior minimum (b about 0.07 here)
    problem = polar_problem()
    found = least_cost_beats_the_grid(problem, np.linspace(0.02, 0.2, 13))
    # the variables are the formula's own: the found wheel is the formula with b written in
    from rftcore.model.outlines import polar

    literal = polar(LOBED.replace("b", repr(found.x["b"])), 64)
    np.testing.assert_array_equal(problem.geometry([found.x["b"]]).x, literal.x)
    assert found.history["b"].attrs["long_name"].startswith("parameter b of the polar outline")


def test_polar_designs_without_a_wheel_are_infeasible_never_a_crash():
    problem = polar_problem({"b": (0.5, 1.5)})  # b > 1: r < 0 between the lobes
    rows = Evaluator(problem)([[0.6], [1.2]])
    assert rows[0]["feasible"] and rows[1]["status"] == "no_geometry" and not rows[1]["feasible"]
    assert "the radius must be a finite number > 0" in rows[1]["reason"]
    found = optimise(problem, "v", 12)
    assert found.x is not None and found.x["b"] <= 1.0


@pytest.mark.parametrize(
    "bounds, fixed, message",
    [
        ({"c": (0.0, 1.0)}, {}, "'c' is not a variable of polar"),
        ({"b": (0.0, 0.2)}, {"r": "a*(1 + b*cos(8*phi))"}, "the parameters ['a'] of r = 'a*(1 + b*cos(8*phi))' need"),
        ({"b": (0.0, 0.2)}, {"r": None}, "a polar design needs its formula"),
    ],
)
def test_bad_polar_problems_name_the_field(bounds, fixed, message):
    with pytest.raises(ValueError) as err:
        polar_problem(bounds, **fixed).validate()
    assert message in str(err.value)
    # a parameter may be fixed instead of bounded
    polar_problem({"b": (0.0, 0.2)}, r="a*(1 + b*cos(8*phi))", a=0.1).validate()


def test_cli_optimise_polar_matches_the_api(capsys):
    import json

    flags = ("--omega", "3", "--mass", "5", "--tread-width", "0.05", "--gravity", "3.71", "--segments", "64")
    code, out, _ = run_cli(
        capsys, "optimise", "polar", "--r", LOBED, "--bounds", "b=0.02:0.2", "--objective", "cost_of_transport", *flags,
        "--json",
    )  # fmt: skip
    found = optimise(polar_problem(), "cost_of_transport", 20)
    doc = json.loads(out)
    assert code == 0 and doc["x"] == found.x and doc["value"] == found.value
    for extra, message in (
        (("--bounds", "c=0:1"), "--bounds c: not a parameter of --r '0.1*(1 + b*cos(8*phi))' (its parameters: b)"),
        (("--bounds", "b=0:0.2", "--r", "a*(1 + b*cos(8*phi))"), "parameters ['a'] need --bounds"),
    ):
        code, _, err = run_cli(capsys, "optimise", "polar", "--r", LOBED, *extra, *flags)
        assert code == 2 and message in err, err


# A grousered rim (the outline issue's grousered(), the rft3d study's wheel): grouser height, thickness, radius.
GROUSERS = {"grouser_thickness": 0.004, "segment_length": 0.002}


def grouser_problem(bounds=None):
    conditions = Conditions(omega=2.0, mass=5.0, width=0.05, gravity=3.71)
    bounds = bounds or {"grouser_height": (0.002, 0.03)}
    fixed = {k: v for k, v in GROUSERS.items() if k not in bounds}
    return DesignProblem("grousered", bounds, conditions, fixed, SMOOTHED)


def test_grouser_height_beats_the_grid_in_20_simulations():
    # too short a grouser slips, too tall a one digs: the cost of transport has its least inside (about 8 mm)
    found = least_cost_beats_the_grid(grouser_problem(), np.linspace(0.002, 0.03, 15))
    assert found.history["grouser_height"].attrs == {"units": "m", "long_name": "grouser height above the rim"}


def test_grousers_wider_than_their_pitch_are_infeasible():
    problem = grouser_problem({"grouser_thickness": (0.01, 0.08)})  # 12 grousers on a 0.1 m rim: pitch 0.052 m
    rows = Evaluator(problem)([[0.02], [0.07]])
    assert rows[0]["feasible"] and rows[1]["status"] == "no_geometry" and "thickness" in rows[1]["reason"]


def test_cli_optimise_grousered_matches_the_api(capsys):
    import json

    flags = ("--radius", "0.1", "--grousers", "12", "--grouser-thickness", "0.004", "--segment-length", "0.002")
    code, out, _ = run_cli(
        capsys, "optimise", "grousered", *flags, "--bounds", "grouser_height=0.002:0.03", "--objective",
        "cost_of_transport", "--omega", "2", "--mass", "5", "--tread-width", "0.05", "--gravity", "3.71", "--json",
    )  # fmt: skip
    found = optimise(grouser_problem(), "cost_of_transport", 20)
    doc = json.loads(out)
    assert code == 0 and doc["x"] == found.x and doc["value"] == found.value
    # a counter of the simulations on stderr (stdout stays the JSON), silenced by --quiet
    args = ("optimise", "grousered", *flags, "--bounds", "grouser_height=0.002:0.03", "--budget", "9")
    run_args = ("--omega", "2", "--mass", "5", "--tread-width", "0.05", "--json")
    code, out, err = run_cli(capsys, *args, *run_args)
    assert code == 0 and err.endswith("\rrftcore: 9 simulations\n") and json.loads(out)["n_evaluations"] == 9
    assert run_cli(capsys, *args, *run_args, "--quiet")[2] == ""
    run = ("--omega", "2", "--mass", "5", "--tread-width", "0.05")
    bounds = ("--bounds", "grouser_height=0.002:0.03")
    code, _, err = run_cli(capsys, "optimise", "grousered", *flags, *bounds, "--pareto", "power", "--bands", *run)
    assert code == 2 and "--bands: applies to one objective" in err


def test_the_number_of_grousers_is_searched_over_every_count():
    """An integer variable: each count in the bounds is simulated once (one batch), and the answer is the best of
    the same wheels built and simulated here without the optimiser."""
    from rftcore.api.simulation import sweep
    from rftcore.model.outlines import grousered

    problem = grouser_problem({"n_grousers": (6, 12)})
    found = optimise(problem, "cost_of_transport")
    counts = list(range(6, 13))
    assert found.n_evaluations == len(counts) and sorted(found.history["n_grousers"].values) == counts
    wheels = [grousered(0.1, n, 0.01, thickness=0.004, segment_length=0.002) for n in counts]  # 0.01: the default
    cot = sweep(wheels, problem.conditions, SMOOTHED)["cost_of_transport"]
    assert found.x == {"n_grousers": counts[int(np.argmin(cot))]} and isinstance(found.x["n_grousers"], int)
    assert found.value == np.min(cot)
    assert 0 < int(np.argmin(cot)) < len(counts) - 1  # the least lies inside: too few slip, too many pack the sand


def test_a_count_and_a_height_together_are_the_best_of_one_search_per_count():
    problem = grouser_problem({"n_grousers": (8, 9), "grouser_height": (0.004, 0.02)})
    found = optimise(problem, "cost_of_transport", 12)
    heights = {"grouser_height": (0.004, 0.02)}
    alone = [
        optimise(DesignProblem("grousered", heights, problem.conditions, {**GROUSERS, "n_grousers": n}, SMOOTHED),
                 "cost_of_transport", 12)
        for n in (8, 9)
    ]  # fmt: skip
    best = min(alone, key=lambda f: f.value)
    assert found.value == best.value and found.n_evaluations == sum(f.n_evaluations for f in alone)
    assert found.x["grouser_height"] == best.x["grouser_height"] and found.x["n_grousers"] in (8, 9)


@pytest.mark.parametrize(
    "bounds, message",
    [
        ({"n_grousers": (6.5, 12)}, "must be whole numbers >= 1 (n_grousers is a count)"),
        ({"n_grousers": (0, 12)}, "must be whole numbers >= 1"),
        ({"n_grousers": (1, 100)}, "100 combinations of n_grousers: at most 64"),
        ({"n_grousers": (1, 1e12)}, "1000000000000 combinations of n_grousers"),  # counted, not listed
        ({"grouser_height": (-0.01, 0.03)}, "bounds['grouser_height'] = (-0.01, 0.03): must lie in (0, inf) m"),
    ],
)
def test_bad_bounds_on_the_number_of_grousers_are_refused(bounds, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        grouser_problem(bounds).validate()


@pytest.mark.parametrize("count", [12.7, 0, math.nan])
def test_a_fixed_number_of_grousers_must_be_a_whole_count(count):
    problem = grouser_problem()
    with pytest.raises(ValueError, match=re.escape("must be a whole number >= 1 (n_grousers is a count)")):
        replace(problem, fixed={**problem.fixed, "n_grousers": count}).validate()


@pytest.mark.parametrize(
    "call, message",
    [
        # drawbar pull comes from a quasi-static curve: no v or P to trade it against
        (lambda p: pareto_front(p, ("drawbar_pull", "power")), "drawbar_pull is read from a quasi-static"),
        (lambda p: optimise(replace(p, slip_bounds=(0.3, 0.5)), "drawbar_pull"), "drawbar_slip = 0.2: outside"),
        (lambda p: pareto_front(p, ("v", "power"), anchor_budget=5), "anchor_budget = 5: must be an integer > the 7"),
        (lambda p: optimise(p, "v", budget=-5), "budget = -5"),
    ],
)
def test_searches_that_cannot_succeed_are_refused_before_any_simulation(call, message, capsys):
    with pytest.raises(ValueError, match=re.escape(message)):
        call(grouser_problem())
    assert "simulations" not in capsys.readouterr().err


def test_the_default_budget_fits_the_number_of_variables():
    # two continuous variables need their 21-point initial grid and more: the default is default_budget(2) = 60
    problem = grouser_problem({"grouser_height": (0.004, 0.012), "grouser_thickness": (0.003, 0.006)})
    found = optimise(problem, "cost_of_transport")
    assert found.x is not None and 21 < found.n_evaluations <= 60


def test_a_pareto_front_over_the_number_of_grousers_is_refused_before_any_simulation(capsys):
    with pytest.raises(ValueError, match="n_grousers takes whole numbers"):
        pareto_front(grouser_problem({"n_grousers": (6, 12)}), ("v", "power"))
    run = ("--omega", "2", "--mass", "5", "--tread-width", "0.05", "--bounds", "n_grousers=6:12")
    code, out, err = run_cli(capsys, "optimise", "grousered", "--pareto", "power", *run)
    assert code == 2 and "--pareto: n_grousers takes whole numbers" in err and out == ""


def test_cli_optimises_the_number_of_grousers(capsys):
    import json

    flags = ("--radius", "0.1", "--grouser-height", "0.01", "--grouser-thickness", "0.004", "--segment-length", "0.002")
    run = ("--omega", "2", "--mass", "5", "--tread-width", "0.05", "--gravity", "3.71", "--quiet", "--json")
    code, out, _ = run_cli(
        capsys, "optimise", "grousered", *flags, *run, "--bounds", "n_grousers=6:12", "--objective", "cost_of_transport"
    )
    doc = json.loads(out)
    found = optimise(grouser_problem({"n_grousers": (6, 12)}), "cost_of_transport")
    assert code == 0 and doc["x"] == found.x and doc["value"] == found.value and doc["n_evaluations"] == 7


def test_cli_json_gives_the_number_of_grousers_as_an_int_everywhere(capsys):
    import json

    flags = ("--radius", "0.1", "--grouser-height", "0.008", "--grouser-thickness", "0.004")
    run = ("--omega", "2", "--mass", "5", "--tread-width", "0.05", "--gravity", "3.71", "--quiet", "--json")
    code, out, _ = run_cli(capsys, "optimise", "grousered", *flags, *run, "--bounds", "n_grousers=11:13", "--bands")
    doc = json.loads(out)
    assert code == 0 and type(doc["x"]["n_grousers"]) is int and type(doc["result"]["n_grousers"]) is int
    assert doc["x"]["n_grousers"] == doc["result"]["n_grousers"] in (11, 12, 13)
    counts = doc["bands"]["n_grousers"]
    assert all(type(counts[k]) is int for k in ("nominal", "low_68", "high_68", "low_95", "high_95"))
    assert counts["nominal"] == doc["x"]["n_grousers"] and type(counts["monotone"]) is bool
    assert all(type(node["x"]["n_grousers"]) is int for node in doc["nodes"])
    assert type(doc["bands"]["value"]["nominal"]) is float  # the objective's band stays a number


def test_designs_under_the_3d_law_are_the_3d_runs_of_their_extruded_wheels():
    from rftcore.api import rft3d
    from rftcore.model.media3d import Medium3D
    from rftcore.model.mesh import extruded
    from rftcore.model.outlines import grousered

    medium = Medium3D(0.4, 0.3, 2000.0)
    solver = SolverSettings(averaging="exact", exact_turns=4)
    fixed = {"grouser_thickness": 0.005, "segment_length": 0.006}
    conditions = Conditions(omega=2.0, mass=5.0, width=0.05, gravity=3.71)
    law = dict(force_law="rft3d", medium3d=medium, slip_angle=0.15)
    problem = DesignProblem("grousered", {"grouser_height": (0.004, 0.02)}, conditions, fixed, solver, threads=2, **law)
    rows = Evaluator(problem, ("cost_of_transport",))([[0.009], [0.012], [0.006]])
    # 6 mm grousers slip hard and still drift by 1% in v after 8 turns: not settled in 4, so infeasible
    assert rows[2]["status"] == "no_steady_state" and not rows[2]["feasible"]
    for row, height in zip(rows[:2], (0.009, 0.012)):
        mesh = extruded(grousered(0.1, 12, height, thickness=0.005, segment_length=0.006), 0.05)
        ref = rft3d.simulate(mesh, conditions, solver, medium=medium, slip_angle=0.15)
        assert row["status"] == ref["status"].name.lower() == "ok" and row["v_avg"] == ref["v_avg"]
        assert row["cost_of_transport"] == ref["power_avg"] / (5.0 * 3.71 * ref["v_avg"])
        assert row["sinkage_avg"] == mesh.outer_radius - ref["axle_height_avg"]
    pull = Evaluator(problem, ("drawbar_pull",))([[0.012]])[0]
    q = rft3d.slip_curve(mesh, [0.2], 5.0, omega=2.0, gravity=3.71, phase_average=8, medium=medium, slip_angle=0.15)
    assert pull["drawbar_pull"] == q["drawbar_pull"][0] and pull["feasible"]
    plain = Evaluator(replace(problem, force_law="rft2d", medium3d=None, slip_angle=0.0), ("cost_of_transport",))(
        [[0.012]]
    )[0]
    assert plain["v_avg"] != rows[1]["v_avg"]  # the 2D law's run is another one
    for bad, message in (
        (dict(force_law="rft4d"), "force_law = 'rft4d': must be rft2d or rft3d"),
        (dict(slip_angle=1.6), "slip_angle"),
        (dict(force_law="rft2d"), "slip_angle = 0.15: applies under force_law 'rft3d' only"),  # not ignored
        (dict(plate_thickness=-0.01), "plate_thickness = -0.01 m: must be"),
    ):
        with pytest.raises(ValueError, match=re.escape(message)):
            replace(problem, **bad).validate()
    with pytest.raises(ValueError, match="plate_thickness = None"):
        DesignProblem("four-spoke", {"bend_angle": THETA}, conditions, force_law="rft3d").validate()


def test_optimum_bands_under_the_3d_law_scale_the_3d_sand_with_the_2d_one():
    from rftcore.analysis.uncertainty import optimum_bands, zeta_factors
    from rftcore.model.media3d import Medium3D

    p = (0.16, 0.5, 0.84)
    for factor in zeta_factors(p):  # the matched density follows zeta: scaling it is matching to the scaled sand
        scaled = GENERIC_SAND.with_zeta_hat(GENERIC_SAND.zeta_hat * factor)
        assert Medium3D.matched(scaled).density == pytest.approx(factor * Medium3D.matched().density, rel=1e-12)
    problem = DesignProblem(
        "grousered", {"grouser_height": (0.004, 0.02)}, Conditions(omega=2.0, mass=5.0, width=0.05, gravity=3.71),
        {"grouser_thickness": 0.005, "segment_length": 0.01}, SolverSettings(averaging="exact", exact_turns=4),
        force_law="rft3d", slip_angle=0.1, threads=2,
    )  # fmt: skip
    out = optimum_bands(problem, "v", 8, probabilities=p)
    matched = Medium3D.matched(problem.conditions.medium)
    weak = replace(problem, medium3d=replace(matched, density=matched.density * zeta_factors(p)[0]))
    alone = optimise(weak, "v", 8)
    assert out["nodes"][0]["x"] == alone.x and out["nodes"][0]["value"] == alone.value
    assert out["nodes"][0]["value"] != out["nodes"][2]["value"]  # the sand's strength moves the answer


def test_cli_optimise_under_the_3d_law_matches_the_api(capsys):
    import json

    from rftcore.model.media3d import Medium3D

    flags = ("--radius", "0.1", "--grousers", "12", "--grouser-thickness", "0.005", "--segment-length", "0.006")
    run = ("--omega", "2", "--mass", "5", "--tread-width", "0.05", "--gravity", "3.71", "--duration", str(4 * math.pi))
    law = ("--model", "rft3d", "--slip-angle-deg", "10", "--mu-int", "0.4", "--mu-surf", "0.3", "--density", "2000")
    bounds = ("--bounds", "grouser_height=0.004:0.02", "--budget", "9")
    code, out, _ = run_cli(capsys, "optimise", "grousered", *flags, *run, *law, *bounds, "--quiet", "--json")
    problem = DesignProblem(
        "grousered", {"grouser_height": (0.004, 0.02)}, Conditions(omega=2.0, mass=5.0, width=0.05, gravity=3.71),
        {"grouser_thickness": 0.005, "segment_length": 0.006},
        SolverSettings(averaging="exact", duration=4 * math.pi, contact_smoothing=1e-4),
        force_law="rft3d", medium3d=Medium3D(0.4, 0.3, 2000.0), slip_angle=10 * DEG,
    )  # fmt: skip
    found = optimise(problem, "v", 9)
    doc = json.loads(out)
    assert code == 0 and doc["x"] == found.x and doc["value"] == found.value
    code, _, err = run_cli(capsys, "optimise", "grousered", *flags, *run, *bounds, "--slip-angle-deg", "10")
    assert code == 2 and "--slip-angle-deg: applies to --model rft3d only" in err


def test_optimum_bands_search_at_each_chi_node():
    from rftcore.analysis.uncertainty import optimum_bands, zeta_factors

    problem, p = grouser_problem(), (0.16, 0.5, 0.84)
    out = optimum_bands(problem, "cost_of_transport", 12, probabilities=p)
    nominal = optimise(problem, "cost_of_transport", 12)  # chi = 1.26: the problem itself
    assert out["nodes"][1]["x"] == nominal.x and out["nodes"][1]["value"] == nominal.value
    for node, factor in zip(out["nodes"], zeta_factors(p)):  # each node: the search in that sand, on its own
        sand = GENERIC_SAND.with_zeta_hat(GENERIC_SAND.zeta_hat * factor)
        alone = optimise(replace(problem, conditions=replace(problem.conditions, medium=sand)), "cost_of_transport", 12)
        assert node["x"] == alone.x and node["n_evaluations"] == alone.n_evaluations <= 12
    b = out["bands"]["grouser_height"]
    heights = [n["x"]["grouser_height"] for n in out["nodes"]]
    assert b["nominal"] == nominal.x["grouser_height"] and (b["low_68"], b["high_68"]) == (min(heights), max(heights))
    assert set(out["bands"]) == {"grouser_height", "value"}


def run_cli(capsys, *argv):
    from rftcore.cli import main

    try:
        code = main(list(argv))
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


BASE = ("--omega", "5.2", "--mass", "68", "--tread-width", "0.01")


def test_cli_optimise_json_matches_the_api(capsys):
    import json

    code, out, _ = run_cli(capsys, "optimise", "four-spoke", "--bounds", "bend_angle_deg=45:315", *BASE, "--json")
    doc = json.loads(out)
    problem = DesignProblem("four-spoke", {"bend_angle": THETA}, Conditions(omega=5.2, mass=68.0, width=0.01))
    found = optimise(problem, "v", 20)
    assert code == 0 and doc["n_evaluations"] == found.n_evaluations <= 20
    assert doc["n_infeasible"] == found.n_infeasible == int((found.history["feasible"] == 0).sum())
    assert doc["x"]["bend_angle"] == pytest.approx(found.x["bend_angle"], rel=1e-12) and doc["value"] == found.value


@pytest.mark.parametrize(
    "extra, message",
    [
        (("--bounds", "chi=1:2"), "--bounds chi: must be one of bend_angle_deg, length"),
        (("--bounds", "bend_angle_deg=45"), "expected NAME=LOW:HIGH"),
        (("--bounds", "length=0.2:0.5", "--max-sinkage", "-1"), "--max-sinkage: max_sinkage = -1.0"),
        # each bound in the units typed, against where the design gives a wheel
        (("--bounds", "bend_angle_deg=300:400"), "--bounds bend_angle_deg = (300.0, 400.0): must lie in (0, 360) deg"),
        (("--bounds", "length=-1:1"), "--bounds length = (-1.0, 1.0): must lie in (0, inf) m"),
        (
            ("--bounds", "bend_angle_deg=315:45"),
            "--bounds bend_angle_deg=315:45: must be two finite numbers, low < high",
        ),
        (("--bounds", "length=0.2:0.5", "--bounds", "length=0.3:0.4"), "--bounds length: given twice"),
        (
            ("--bounds", "bend_angle_deg=45:315", "--bend-angle-deg", "160"),
            "--bend-angle-deg: not allowed with --bounds",
        ),
        (("--bounds", "length=0.2:0.5", "--pareto", "power", "--budget", "8"), "--budget: applies to one objective"),
        (
            ("--bounds", "length=0.2:0.5", "--objective", "drawbar_pull", "--pareto", "power"),
            "--objective: objectives: drawbar_pull is read from a quasi-static slip curve",
        ),
        (
            ("--bounds", "length=0.2:0.5", "--objective", "drawbar_pull", "--slip-bounds", "0.3:0.5"),
            "--drawbar-slip: drawbar_slip = 0.2: outside slip_bounds",
        ),
    ],
)
def test_cli_optimise_bad_flags_exit_2_naming_them(capsys, extra, message):
    code, _, err = run_cli(capsys, "optimise", "four-spoke", *extra, *BASE)
    assert code == 2 and message in err


def test_cube_spec_recovers_the_sweep():
    from rftcore.api.cubes import cube_spec, merge_chunks

    spec = sweep_spec("four_spoke", validate_config({"four_spoke": {"omega": [4.0, 5.0]}}, SCHEMA))
    small = type(spec)(**{**spec.__dict__, "dims": {"bend_angle": spec.dims["bend_angle"][:2], "omega": [4.0, 5.0]}})
    cube = merge_chunks(small, [run_chunk(small, 0, 4, progress=False)])
    again = cube_spec(cube)
    assert again.solver == spec.solver and again.fixed == spec.fixed and again.gravity == spec.gravity
    np.testing.assert_array_equal(again.dims["bend_angle"], small.dims["bend_angle"])


def test_cli_bands_as_json_give_null_where_a_node_has_no_feasible_design(capsys):
    import json

    flags = ("--radius", "0.1", "--grousers", "12", "--grouser-thickness", "0.004", "--segment-length", "0.002")
    code, out, _ = run_cli(
        capsys, "optimise", "grousered", *flags, "--bounds", "grouser_height=0.002:0.03", "--omega", "2", "--mass",
        "5", "--tread-width", "0.05", "--gravity", "3.71", "--max-sinkage", "1e-6", "--budget", "8", "--bands",
        "--json", "--quiet",
    )  # fmt: skip
    doc = json.loads(out)  # printed at all: the JSON is written with allow_nan=False
    assert code == 1 and doc["x"] is None
    assert all(node["x"]["grouser_height"] is None and node["value"] is None for node in doc["nodes"])


def test_cli_pareto_table_prints_the_typed_units_once_per_printed_row(capsys, monkeypatch):
    import json

    import xarray as xr

    from rftcore.analysis import design_optimisation

    args = ("optimise", "four-spoke", "--bounds", "bend_angle_deg=45:315", *BASE, "--pareto", "power", "--quiet")
    small = ("--population", "8", "--generations", "2")
    code, out, _ = run_cli(capsys, *args, *small)
    lines = out.splitlines()
    assert code == 0 and lines[1].split() == ["bend_angle", "(deg)", "v_avg", "(m", "s-1)", "power_avg", "(W)"]
    code, out, _ = run_cli(capsys, *args, *small, "--json")
    front = json.loads(out)["front"]
    table = [[float(v) for v in line.split()] for line in lines[2:]]
    assert len(table) == len(front) >= 2  # these points all print differently
    for row, point in zip(table, front):  # the angle in degrees, as typed in --bounds
        np.testing.assert_allclose(row, [point["bend_angle"] / DEG, point["v_avg"], point["power_avg"]], rtol=1e-5)
    # in radians where typed so
    code, out, _ = run_cli(capsys, *args[:3], "bend_angle=0.8:5.4", *args[4:], *small)
    assert code == 0 and out.splitlines()[1].split()[:2] == ["bend_angle", "(rad)"]
    # two designs 2.7e-6 rad apart print as one row; the JSON keeps both
    a = [2.34975, 2.34975 + 2.7e-6, 2.5]
    near = xr.Dataset(
        {"bend_angle": ("front", a), "v_avg": ("front", [1.744180, 1.7441801, 1.8]),
         "power_avg": ("front", [1006.04, 1006.0400001, 1100.0]), "evaluation": ("front", [3, 7, 9])},
        attrs={"design": "four-spoke", "objectives": "v,power", "algorithm": "stub", "n_evaluations": 10,
               "n_infeasible": 0},
    )  # fmt: skip
    monkeypatch.setattr(design_optimisation, "pareto_front", lambda *a, **k: near)
    code, out, _ = run_cli(capsys, *args)
    lines = out.splitlines()
    assert code == 0 and lines[0].startswith("Pareto front: 3 points, 10 simulations")
    assert [line.split() for line in lines[2:4]] == [["134.631", "1.74418", "1006.04"], ["143.239", "1.8", "1100"]]
    assert lines[4] == (
        "(1 of the 3 points print as a row above at 6 significant digits: not repeated; --json gives every point)"
    )
    assert len(lines) == 5
    code, out, _ = run_cli(capsys, *args, "--json")
    assert [p["bend_angle"] for p in json.loads(out)["front"]] == a
