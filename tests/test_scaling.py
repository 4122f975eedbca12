"""The scaling law of eqs. 2.12-2.15 for random scale factors and designs."""

import math

import numpy as np
import pytest
from conftest import DEG

from rftcore import Conditions, SolverSettings, four_spoke, superball
from rftcore.api.similarity import ScaleFactors, similar_conditions, similar_pair

rng = np.random.default_rng(2015)


def test_scale_factors_reproduce_table_2_3():
    f = ScaleFactors(gravity=2.644, length=5.0, mass=8.0)
    c = similar_conditions(Conditions(omega=25 * DEG, mass=50.0, width=0.2, gravity=3.71, drawbar=0.5), f)
    assert round(c.omega / DEG, 2) == 18.18
    assert round(c.drawbar, 2) == 10.58
    assert round(c.width, 3) == 0.064
    assert c.mass == 400.0 and round(c.gravity, 2) == 9.81


def pair(geometry, conditions, factors, solver):
    # similar_pair maps the solver too: duration like time, contact smoothing (a velocity) like sqrt(A B)
    p = similar_pair(geometry, conditions, factors, solver)
    assert p.ok
    return abs(p.v_rel_error), abs(p.power_rel_error)


@pytest.mark.parametrize("k", range(4))
def test_four_spoke_collapse_at_thesis_tolerances(k):
    f = ScaleFactors(*rng.uniform(0.3, 3.0, 3))
    theta = rng.uniform(100, 260) * DEG
    c = Conditions(omega=25 * DEG, mass=50.0, width=0.2, gravity=3.71, drawbar=0.5)
    err_v, err_p = pair(four_spoke(theta, 0.1), c, f, SolverSettings())
    assert err_v < 1e-3 and err_p < 1e-3


@pytest.mark.parametrize("k", range(4))
def test_four_spoke_collapse_at_tight_tolerances(k):
    """Exact mode at rtol 1e-9; the force direction is regularised (eps = 1e-3 m/s, scaled by sqrt(A B) for the twin):
    the thesis' direction jump at zero segment velocity costs 1e6 steps per run at this tolerance."""
    f = ScaleFactors(*rng.uniform(0.3, 3.0, 3))
    theta = rng.uniform(100, 260) * DEG
    c = Conditions(omega=25 * DEG, mass=50.0, width=0.2, gravity=3.71, drawbar=rng.uniform(-2, 4))
    solver = SolverSettings(
        averaging="exact", rtol=1e-9, atol=1e-12, exact_turns=4.0, steady_rtol=0.99, direction_smoothing=1e-3
    )
    err_v, err_p = pair(four_spoke(theta, 0.1), c, f, solver)
    assert err_v < 1e-8 and err_p < 1e-8


@pytest.mark.parametrize("k", range(5))
def test_superball_collapse_at_tight_tolerances(k):
    f = ScaleFactors(*rng.uniform(0.3, 3.0, 3))
    chi = rng.uniform(0.4, 2.5)
    c = Conditions(omega=1.0, mass=5.0, width=0.15, drawbar=rng.uniform(-2, 2))
    # the law maps whole trajectories, settled or not: the periodicity check is relaxed to compare any window
    solver = SolverSettings(
        averaging="exact", rtol=1e-9, atol=1e-12, duration=6 * 2 * math.pi, contact_smoothing=1e-3, steady_rtol=0.99
    )
    err_v, err_p = pair(superball(chi, 0.1, 120), c, f, solver)
    assert err_v < 1e-8 and err_p < 1e-8


def test_scale_factor_validation():
    with pytest.raises(ValueError, match="mass"):
        ScaleFactors(1.0, 1.0, 0.0)


def test_a_pair_with_a_failed_run_is_not_comparable():
    from dataclasses import replace

    from rftcore.api.similarity import SimilarPair
    from rftcore.model.status import Status

    c = Conditions(omega=25 * DEG, mass=50.0, width=0.2, gravity=3.71, drawbar=0.5)
    p = similar_pair(four_spoke(150 * DEG, 0.1), c, ScaleFactors(2.0, 1.5, 0.8), SolverSettings())
    assert p.ok
    for status in (Status.SANK, Status.NO_STEADY_STATE):  # either run failed: nothing to compare
        assert not SimilarPair(p.factors, replace(p.base, status=status), p.twin).ok
        assert not SimilarPair(p.factors, p.base, replace(p.twin, status=status)).ok
