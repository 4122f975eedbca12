"""Uncertainty from chi = 1.26 +- 0.14 (eq. 1.5): the nodes, the bands, zeta as the one thing varied, and the scaling
law staying exact for any zeta (issue 20)."""

import math
from dataclasses import replace
from statistics import NormalDist

import numpy as np
import pytest

from rftcore.analysis.engine_tables import EXACT_SCALE_A, table_2_4
from rftcore.analysis.scaling import tight_solver
from rftcore.analysis.uncertainty import CHI, CHI_SD, band, chapter_3_bands, chi_nodes, zeta_factors
from rftcore.api.interaction import loads
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.simulation import simulate
from rftcore.model.geometry import four_spoke
from rftcore.model.media import GENERIC_SAND
from rftcore.model.units import DEG


def test_nodes_are_the_normal_quantiles_of_eq_1_5():
    p = (0.025, 0.16, 0.5, 0.84, 0.975)
    twin = [NormalDist(1.26, 0.14).inv_cdf(q) for q in p]
    np.testing.assert_allclose(chi_nodes(p), twin, rtol=1e-12)
    assert (CHI, CHI_SD) == (1.26, 0.14)
    factors = zeta_factors(p)
    assert factors[2] == 1.0 and np.all(np.diff(factors) < 0)  # zeta = alpha_z / chi (eq. 1.6)
    assert 1 - 1 / factors[1] == pytest.approx(0.14 * NormalDist().inv_cdf(0.84) / 1.26, rel=1e-9)  # ~11%
    with pytest.raises(ValueError, match="including 0.5"):
        chi_nodes((0.1, 0.9))


def test_band_of_a_monotone_output_is_its_quantile_range():
    p = (0.025, 0.16, 0.5, 0.84, 0.975)
    b = band([5.0, 4.0, 3.0, 2.0, 1.0], p)
    assert b == {"nominal": 3.0, "low_68": 2.0, "high_68": 4.0, "low_95": 1.0, "high_95": 5.0, "monotone": True}
    assert not band([1.0, 3.0, 2.0, 4.0, 5.0], p)["monotone"]
    assert math.isnan(band([1.0, math.nan, 2.0, 3.0, 4.0], p)["low_95"])


def test_a_band_whose_edges_are_not_nodes_is_nan_not_a_narrower_band():
    """Nodes (0.1, 0.5, 0.9) gave a '68%' band of zero width and an 80% band called 95%; (0.16, 0.5, 0.84) a '95%'
    band that was the 68% one. A band needs its two edge probabilities among the nodes."""
    b = band([3.0, 2.0, 1.0], (0.1, 0.5, 0.9))
    assert b["nominal"] == 2.0 and all(math.isnan(b[k]) for k in ("low_68", "high_68", "low_95", "high_95"))
    b = band([3.0, 2.0, 1.0], (0.16, 0.5, 0.84))
    assert (b["low_68"], b["high_68"]) == (1.0, 3.0) and math.isnan(b["low_95"]) and math.isnan(b["high_95"])
    nine = (0.025, 0.05, 0.16, 0.3, 0.5, 0.7, 0.84, 0.95, 0.975)  # config/design_cluster.yaml's nodes
    b = band(list(range(9, 0, -1)), nine)
    assert (b["low_68"], b["high_68"], b["low_95"], b["high_95"]) == (3.0, 7.0, 1.0, 9.0)


def test_config_refuses_nodes_without_the_68_percent_band():
    from pathlib import Path

    from rftcore.config import ConfigError, validate_config

    schema = Path(__file__).resolve().parents[1] / "workflow/schemas/config.schema.yaml"
    with pytest.raises(ConfigError, match=r"must include 0.16, 0.5 and 0.84"):
        validate_config({"uncertainty": {"probabilities": [0.1, 0.5, 0.9]}}, schema)
    assert validate_config({"uncertainty": {"probabilities": [0.16, 0.5, 0.84]}}, schema)


def test_zeta_enters_only_as_zeta_times_width():
    """RFT stresses are zeta x depth x (D ds): scaling zeta by k is scaling the tread width by k, exactly (the loads
    at any state; a whole run then differs only by the integrator's step choices, within its tolerance)."""
    k = zeta_factors()[0]
    g = four_spoke(150 * DEG, 0.2)
    states = dict(sinkage=np.linspace(0.01, 0.2, 7), slip=np.linspace(-0.3, 0.8, 7), omega=4.0, phase=0.3)
    stronger = loads(g, width=0.02, medium=GENERIC_SAND.with_zeta_hat(GENERIC_SAND.zeta_hat * k), **states)
    wider = loads(g, width=0.02 * k, **states)
    for key in ("fx", "fz", "torque"):
        np.testing.assert_allclose(stronger[key], wider[key], rtol=1e-12, atol=1e-12)
    base = Conditions(omega=4.0, mass=30.0, width=0.02)
    solver = SolverSettings(averaging="exact", exact_turns=4.0)
    run_k = simulate(g, replace(base, medium=GENERIC_SAND.with_zeta_hat(GENERIC_SAND.zeta_hat * k)), solver)
    run_d = simulate(g, replace(base, width=0.02 * k), solver)
    assert run_k.v_avg == pytest.approx(run_d.v_avg, rel=solver.steady_rtol)
    assert run_k.power_avg == pytest.approx(run_d.power_avg, rel=solver.steady_rtol)


def test_scaling_law_stays_exact_for_a_perturbed_zeta():
    tight = tight_solver(1e-7, 1e-10, 4.0)
    for k in (zeta_factors()[0], zeta_factors()[-1]):
        (r,) = table_2_4(tight, (EXACT_SCALE_A,), medium=GENERIC_SAND.with_zeta_hat(GENERIC_SAND.zeta_hat * k))
        assert r["status_mars"] == 0 and r["status_earth"] == 0
        assert abs(r["earth"][0] / r["expected_earth"][0] - 1) < 1e-7
        assert abs(r["earth"][1] / r["expected_earth"][1] - 1) < 1e-7


def test_chapter_3_bands_bracket_the_nominal_prediction():
    rows, curves = chapter_3_bands(wheels=("four_spoke_small",))
    (row,) = rows
    assert row["points"] == 15 and row["samples"] == 5
    # the points whose every node settles are banded (the strongest push's thesis windows in the weaker sands are
    # transient, with about twice the settled power: left out, not a band edge)
    assert 0 < row["points_banded"] < 15
    power = curves["four_spoke_small"]["power"]
    banded = np.all(np.isfinite(power), axis=0)
    assert banded.sum() == row["points_banded"]
    assert np.all(np.diff(power[:, banded], axis=0) > 0)  # stronger sand (low chi): less sinkage, less P
    for key in ("v_inside_95", "power_inside_95", "power_inside_95_with_spread"):
        assert 0.0 <= row[key] <= 1.0
    assert row["power_band_half_width_percent"] > row["v_band_half_width_percent"] > 0


def test_optimum_angle_bands_are_the_searches_at_each_node_with_their_failed_designs_counted():
    from rftcore.analysis.design_optimisation import DesignProblem, optimise
    from rftcore.analysis.uncertainty import optimum_angle_bands

    solver = SolverSettings(averaging="exact")
    rows = optimum_angle_bands("length", [1.0], length=0.25, mass=68.0, omegas=[5.0], solver=solver)
    assert [r["angle"] for r in rows] == ["max_velocity", "max_power"]
    for row, objective in zip(rows, ("v", "max_power")):
        angles, infeasible = [], 0
        for f in zeta_factors():
            sand = GENERIC_SAND.with_zeta_hat(GENERIC_SAND.zeta_hat * f)
            conditions = Conditions(omega=5.0, mass=68.0, width=0.01, medium=sand)
            bounds = {"bend_angle": (90 * DEG, 270 * DEG)}
            found = optimise(DesignProblem("four-spoke", bounds, conditions, {"length": 1.0}, solver), objective, 20)
            angles.append(found.x["bend_angle"] / DEG)
            infeasible += found.n_infeasible
        assert row["nominal_deg"] == angles[2]
        assert (row["low_95_deg"], row["high_95_deg"]) == (min(angles), max(angles))
        assert row["searches_infeasible"] == infeasible
    assert rows[0]["searches_infeasible"] > 0  # at L = 1 m the max-v searches meet designs without a steady state
