"""Thesis Table 2.4: the Mars and Earth wheels of Table 2.3 in thesis averaging mode."""

import math

import pytest

from rftcore import SolverSettings, simulate

# Table 2.4 as printed
MARS_V, MARS_P = 0.07331, 7.91
EARTH_V, EARTH_P = 0.26655, 608.64
EXPECTED_EARTH_P = 608.59


def test_table_2_4_mars_and_earth(mars_earth):
    (gm, cm), (ge, ce) = mars_earth
    mars = simulate(gm, cm)
    earth = simulate(ge, ce)
    assert mars.status == 0 and earth.status == 0
    # within 0.1% ...
    assert mars.v_avg == pytest.approx(MARS_V, rel=1e-3)
    assert mars.power_avg == pytest.approx(MARS_P, rel=1e-3)
    assert earth.v_avg == pytest.approx(EARTH_V, rel=1e-3)
    assert earth.power_avg == pytest.approx(EARTH_P, rel=1e-3)
    # ... and at every printed digit
    assert round(mars.v_avg, 5) == MARS_V and round(mars.power_avg, 2) == MARS_P
    assert round(earth.v_avg, 5) == EARTH_V and round(earth.power_avg, 2) == EARTH_P
    # the "expected Earth output" column: C A sqrt(A B) P_mars with A = 2.644, B = 5, C = 8
    a, b, c = 2.644, 5.0, 8.0
    assert round(math.sqrt(a * b) * mars.v_avg, 5) == EARTH_V
    assert round(c * a * math.sqrt(a * b) * mars.power_avg, 2) == EXPECTED_EARTH_P


def test_table_2_4_does_not_depend_on_duration(mars_earth):
    # the thesis does not state its duration; A.1 uses 25 s. MaxStep = 0.1 duration never binds here.
    (gm, cm), _ = mars_earth
    a = simulate(gm, cm, SolverSettings(duration=25.0))
    b = simulate(gm, cm, SolverSettings(duration=60.0))
    assert a.v_avg == b.v_avg and a.power_avg == b.power_avg


def test_engine_check_uses_the_table_2_3_inputs(mars_earth):
    from rftcore.analysis.engine_tables import table_2_3

    wheels = table_2_3()
    for name, (g, c) in zip(("mars", "earth"), mars_earth):
        lg, lc = wheels[name]
        assert lg.parameters == g.parameters
        for key in ("omega", "mass", "width", "gravity", "drawbar", "spring_mass"):
            assert getattr(lc, key) == pytest.approx(getattr(c, key), rel=1e-14)
