"""The condition-to-design map (issue 20): the regret of the fixed design, and the map's similarity in omega / sqrt(g)
(eqs. 2.12-2.15 with A = g' / g, B = C = 1: drawbar as a fraction of the weight, zeta carrying g)."""

import math

import pytest

from rftcore.analysis.design_map import design_map, regret_rows, unsure
from rftcore.analysis.design_optimisation import DesignProblem, optimise
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.simulation import simulate
from rftcore.model.geometry import four_spoke
from rftcore.model.units import DEG

SOLVER = SolverSettings(averaging="exact")


@pytest.fixture(scope="module")
def moon_and_earth():
    """One condition on the Moon and its similar twin on Earth: omega x sqrt(9.81 / 1.62), same m, D, DB / (m g)."""
    moon = design_map([3.0], [68.0], [0.05], [1.62], solver=SOLVER)
    earth = design_map([3.0 * math.sqrt(9.81 / 1.62)], [68.0], [0.05], [9.81], solver=SOLVER)
    return moon, earth


def test_similar_conditions_have_the_same_best_angles_and_regrets(moon_and_earth):
    moon, earth = (ds.squeeze() for ds in moon_and_earth)
    for name in ("best_bend_angle_v", "best_bend_angle_cot"):
        # v is flat at its peak: the searches' paths part at the simulations' own error (tolerance 1e-4): within
        # 0.5 deg on one machine, 0.72 deg on another whose numpy rounds a few ulps differently
        assert float(moon[name]) == pytest.approx(float(earth[name]), abs=1.5 * DEG)
    for name in ("regret_v", "regret_cost_of_transport"):
        assert float(moon[name]) == pytest.approx(float(earth[name]), abs=2e-3)
    # v scales by sqrt(A) (eq. 2.14); the cost of transport P / (m g v) is invariant
    a = 1.62 / 9.81
    assert float(moon["best_v"]) == pytest.approx(math.sqrt(a) * float(earth["best_v"]), rel=1e-3)
    assert float(moon["fixed_v"]) == pytest.approx(math.sqrt(a) * float(earth["fixed_v"]), rel=1e-3)
    assert float(moon["fixed_cost_of_transport"]) == pytest.approx(float(earth["fixed_cost_of_transport"]), rel=1e-3)


def test_regret_is_the_fixed_design_against_the_best(moon_and_earth):
    earth = moon_and_earth[1].squeeze()
    c = Conditions(omega=float(earth["omega"]), mass=68.0, width=0.01, gravity=9.81, drawbar=0.05 * 68.0 * 9.81)
    fixed = simulate(four_spoke(160 * DEG, 0.25), c, SOLVER)
    assert float(earth["fixed_v"]) == fixed.v_avg and str(earth["fixed_status"].values) == "ok"
    assert float(earth["regret_v"]) == pytest.approx(1 - fixed.v_avg / float(earth["best_v"]), rel=1e-12)
    assert float(earth["regret_v"]) >= 0 and float(earth["regret_cost_of_transport"]) >= 0
    # the min-cost-of-transport angle is a different design from the max-v one (Fig. 2-3's efficient side)
    assert float(earth["best_bend_angle_cot"]) < float(earth["best_bend_angle_v"]) - 20 * DEG
    assert int(earth["simulations"]) <= 41


def test_regret_rows_flag_the_threshold(moon_and_earth):
    ds = moon_and_earth[1]
    (row,) = regret_rows(ds, threshold=0.1)
    assert row["gravity"] == "Earth"
    assert row["fixed_loses_more_than_threshold"] == (row["regret_v_percent"] > 10 or row["regret_cot_percent"] > 10)
    (strict,) = regret_rows(ds, threshold=1e-9)
    assert strict["fixed_loses_more_than_threshold"]


def test_conditions_whose_searches_meet_many_failed_designs_are_marked_unsure(moon_and_earth):
    # the Moon at 7.4 rad/s, 30 kg: the four-spoke hops, and most angles have no steady state
    ds = design_map([7.4], [30.0], [0.0], [1.62], solver=SOLVER)
    one = ds.squeeze()
    c = Conditions(omega=7.4, mass=30.0, width=0.01, gravity=1.62)
    problem = DesignProblem("four-spoke", {"bend_angle": (45 * DEG, 315 * DEG)}, c, {"length": 0.25}, SOLVER)
    for objective, name in (("v", "infeasible_v"), ("cost_of_transport", "infeasible_cot")):
        found = optimise(problem, objective, 20)
        assert int(one[name]) == found.n_infeasible == int((found.history["feasible"] == 0).sum())
    (row,) = regret_rows(ds)
    assert row["searches_infeasible"] == int(one["infeasible_v"]) + int(one["infeasible_cot"])
    assert row["searches_infeasible"] > 0.1 * int(one["simulations"]) and row["best_angles_unsure"]
    earth = moon_and_earth[1]
    assert not bool(unsure(earth).squeeze()) and not regret_rows(earth)[0]["best_angles_unsure"]


def test_bad_grid_names_the_field():
    with pytest.raises(ValueError, match="mass = \\[\\]"):
        design_map([3.0], [], [0.0], [9.81])
