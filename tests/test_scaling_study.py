"""Section 2.3: the scaling functions (eqs. 2.4-2.17) and the scaling study driver."""

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from conftest import DEG

from rftcore import Conditions, SolverSettings, four_spoke, simulate, superball
from rftcore.analysis.engine_tables import EXACT_SCALE_A, SCALE_A, table_2_3, table_2_4_check, table_2_4_rows
from rftcore.analysis.scaling import case_solver, random_cases, trajectory_comparison
from rftcore.api.similarity import (
    ScaleFactors,
    dimensionless_groups,
    dimensionless_outputs,
    plasticity_groups,
    similar_pair,
    similar_solver,
    similar_system,
)
from rftcore.config import ConfigError, load_yaml, validate_config
from rftcore.model.geometry import open_rim_cylinder
from rftcore.model.media import GENERIC_SAND
from rftcore.studies import products
from rftcore.studies import scaling as scaling_study

SCHEMA = Path(__file__).resolve().parents[1] / "workflow/schemas/config.schema.yaml"


def config_with(**section) -> dict:
    """A validated config whose ``scaling`` section overrides the schema's defaults with ``section``."""
    return validate_config({"scaling": section}, SCHEMA)


def scaling_section(**section) -> dict:
    return config_with(**section)["scaling"]


MARS = Conditions(omega=25 * DEG, mass=50.0, width=0.2, gravity=3.71, drawbar=0.5)
rng = np.random.default_rng(23)


def test_similar_system_matches_table_2_3_by_hand():
    sim = similar_system(MARS, (2.644, 5.0, 8.0), four_spoke(150 * DEG, 0.1))
    c = sim.conditions
    # Table 2.3: sqrt(2.644 / 5) 25 deg/s = 18.18 deg/s, 8 x 2.644 x 0.5 N = 10.576 N, 8 / 25 x 0.2 m = 0.064 m
    assert round(c.omega / DEG, 2) == 18.18
    assert round(c.drawbar, 2) == 10.58 and c.drawbar == pytest.approx(10.576, rel=1e-12)
    assert c.width == pytest.approx(0.064, rel=1e-12)
    assert c.mass == 400.0 and c.gravity == pytest.approx(9.80924, rel=1e-12)
    assert sim.geometry.characteristic_length == pytest.approx(0.5, rel=1e-12)
    # eqs. 2.14-2.15: sqrt(13.22) = 3.63593 and 8 x 2.644 x 3.63593 = 76.907
    assert sim.predicted_v(1.0) == pytest.approx(3.635932, rel=1e-6)
    assert sim.predicted_power(1.0) == pytest.approx(76.90723, rel=1e-6)
    # Table 2.4's expected Earth column from the printed Mars values
    assert sim.predicted_v(0.07331) == pytest.approx(0.26655, abs=1e-5)


def test_maps_of_eqs_2_16_2_17_invert():
    for _ in range(5):
        f = ScaleFactors(*np.exp(rng.uniform(-1.5, 1.5, 3)))
        sim = similar_system(MARS, f)
        t, x, v = rng.uniform(0, 30, 7), rng.normal(size=7), rng.normal(size=7)
        assert np.allclose(sim.time_back(sim.time(t)), t, rtol=1e-14, atol=0)
        assert np.allclose(sim.position_back(sim.position(x)), x, rtol=1e-14, atol=0)
        assert np.allclose(sim.velocity_back(sim.velocity(v)), v, rtol=1e-14, atol=0)
        # v = dx/dt must map consistently: sqrt(A B) = B / sqrt(B / A)
        assert f.velocity == pytest.approx(f.length / f.time, rel=1e-14)
        assert f.power == pytest.approx(f.energy / f.time, rel=1e-14)
        # the inverse factors undo the conditions and the solver
        back = similar_system(sim.conditions, f.inverse())
        for key in ("omega", "mass", "width", "gravity", "drawbar"):
            assert getattr(back.conditions, key) == pytest.approx(getattr(MARS, key), rel=1e-13)
        s = SolverSettings(
            duration=12.0, max_step=0.5, contact_smoothing=1e-3, direction_smoothing=2e-3, sink_limit=1.0
        )
        ss = similar_solver(s, f)
        assert ss.contact_smoothing == pytest.approx(1e-3 * math.sqrt(f.gravity * f.length), rel=1e-14)
        assert ss.direction_smoothing == pytest.approx(2e-3 * math.sqrt(f.gravity * f.length), rel=1e-14)
        assert ss.duration == pytest.approx(12.0 * math.sqrt(f.length / f.gravity), rel=1e-14)
        rr = similar_solver(ss, f.inverse())
        assert (rr.duration, rr.max_step, rr.contact_smoothing, rr.direction_smoothing, rr.sink_limit) == pytest.approx(
            (12.0, 0.5, 1e-3, 2e-3, 1.0), rel=1e-13
        )


def test_trajectory_back_divides_by_the_factor_of_each_unit():
    f = ScaleFactors(4.0, 9.0, 5.0)
    ds = xr.Dataset(
        {
            "x": ("time", [9.0, 18.0], {"units": "m"}),
            "v_x": ("time", [6.0, 12.0], {"units": "m s-1"}),
            "power": ("time", [120.0, 0.0], {"units": "W"}),
            "torque": ("time", [180.0, 0.0], {"units": "N m"}),
            "label": ("time", [1, 2]),
        },
        coords={"time": ("time", [0.0, 1.5], {"units": "s"})},
    )
    back = similar_system(MARS, f).trajectory_back(ds)
    assert np.allclose(back["x"], [1.0, 2.0])  # / B
    assert np.allclose(back["v_x"], [1.0, 2.0])  # / sqrt(A B) = 6
    assert np.allclose(back["power"], [1.0, 0.0])  # / C A sqrt(A B) = 120
    assert np.allclose(back["torque"], [1.0, 0.0])  # / C A B = 180
    assert np.allclose(back["time"], [0.0, 1.0])  # / sqrt(B / A) = 1.5
    assert back["label"].values.tolist() == [1, 2] and back["x"].attrs["units"] == "m"
    with pytest.raises(ValueError, match="units"):
        f.for_units("furlong")


def test_groups_of_table_2_3_by_hand():
    g = dimensionless_groups(four_spoke(150 * DEG, 0.1), MARS)
    assert g["g_tilde"] == pytest.approx(3.71 / (0.1 * (25 * DEG) ** 2), rel=1e-14)  # eq. 2.4: 194.87
    assert g["g_tilde"] == pytest.approx(194.867, rel=1e-5)
    assert g["drawbar_tilde"] == pytest.approx(371.0, rel=1e-14)  # eq. 2.5: 50 x 3.71 / 0.5
    # eq. 2.6 with zeta = rho g zeta_hat x 1e6 N/m^3 = 3.71 x 0.2625892 x 1e6: 974,206 x 0.2 x 0.01 / 185.5
    assert g["zeta_d_tilde"] == pytest.approx(3.71 * 2.576 / 9.81 * 1e6 * 0.2 * 0.01 / 185.5, rel=1e-13)
    p = plasticity_groups(four_spoke(150 * DEG, 0.1), MARS)
    assert p["rho_zeta_hat_d_tilde"] == pytest.approx(g["zeta_d_tilde"], rel=1e-13)  # eq. 2.9 makes g cancel
    assert p["shape_bend_angle"] == pytest.approx(150 * DEG) and p["shape_length"] == 1.0
    assert dimensionless_groups(four_spoke(150 * DEG, 0.1), Conditions(1.0, 1.0, 1.0))["drawbar_tilde"] == math.inf


@pytest.mark.parametrize(
    "geometry", [four_spoke(200 * DEG, 0.3), superball(1.7, 0.2, 40)], ids=["four-spoke", "superball"]
)
def test_groups_are_invariant_under_similar_conditions_only(geometry):
    for _ in range(5):
        f = ScaleFactors(*np.exp(rng.uniform(-1.5, 1.5, 3)))
        c = Conditions(
            omega=1.3, mass=7.0, width=0.1, gravity=9.81, drawbar=2.0, spring_mass=1.0, initial_axle_height=0.05
        )
        sim = similar_system(c, f, geometry)
        for groups in (dimensionless_groups, plasticity_groups):
            before, after = groups(geometry, c), groups(sim.geometry, sim.conditions)
            assert after == pytest.approx(before, rel=1e-12)
        # a wrong rule for one input (D scaled by C / B instead of C / B^2) breaks eq. 2.6
        wrong_width = {**sim.conditions.__dict__, "width": c.width * f.mass / f.length}
        wrong = dimensionless_groups(sim.geometry, Conditions(**wrong_width))
        expected = dimensionless_groups(geometry, c)["zeta_d_tilde"] * f.length
        assert wrong["zeta_d_tilde"] == pytest.approx(expected, rel=1e-12)


def test_collapse_at_tight_tolerance_superballs():
    # the study's own draws: odd k are superballs (chi in [0.5, 2.5], smoothing scaled by sqrt(A B))
    sec = scaling_section(n_random=10)
    cases = [c for c in random_cases(sec) if c["design"] == "superball"]
    assert len(cases) == 5
    for case in cases:
        solver = case_solver(case, sec, "tight")
        assert solver.averaging == "exact" and solver.rtol == 1e-9
        pair = similar_pair(case["geometry"], case["conditions"], case["factors"], solver)
        assert pair.ok
        assert abs(pair.v_rel_error) < 1e-8 and abs(pair.power_rel_error) < 1e-8
        # eqs. 2.7-2.8: the dimensionless outputs of the twins agree as well
        a = dimensionless_outputs(case["geometry"], case["conditions"], pair.base.v_avg, pair.base.power_avg)
        sim = similar_system(case["conditions"], case["factors"], case["geometry"])
        b = dimensionless_outputs(sim.geometry, sim.conditions, pair.twin.v_avg, pair.twin.power_avg)
        assert b == pytest.approx(a, rel=1e-8)


def test_unscaled_smoothing_breaks_the_collapse():
    # the ramp of the solid rule is a velocity: keeping it fixed while v scales by sqrt(A B) = 3 must show
    case = [c for c in random_cases(scaling_section(n_random=2)) if c["design"] == "superball"][0]
    f = ScaleFactors(1.0, 9.0, 1.0)
    solver = SolverSettings(
        averaging="exact", rtol=1e-7, atol=1e-10, exact_turns=6, steady_rtol=0.99, contact_smoothing=1e-2
    )
    good = similar_pair(case["geometry"], case["conditions"], f, solver)
    sim = similar_system(case["conditions"], f, case["geometry"], solver)
    bad = simulate(sim.geometry, sim.conditions, SolverSettings(**{**sim.solver.__dict__, "contact_smoothing": 1e-2}))
    assert abs(good.v_rel_error) < 1e-5
    assert abs(bad.v_avg / good.predicted_v - 1) > 10 * abs(good.v_rel_error) + 1e-4


def test_cylinder_on_a_stiff_bed_rolls_without_slip():
    # section 2.3.4: zeta -> infinity gives v -> omega R, P -> 0 (open rim: the solid rule gives no traction)
    R, omega = 0.0808, 5.0
    geometry = open_rim_cylinder(R, 400)
    solver = SolverSettings(averaging="exact", exact_turns=3.0, rtol=1e-5, atol=1e-9)
    slips, powers = [], []
    for factor in (1.0, 10.0, 100.0):
        medium = GENERIC_SAND.with_zeta_hat(GENERIC_SAND.zeta_hat * factor)
        c = Conditions(omega=omega, mass=54 / 9.81, width=0.15, medium=medium)
        pair = similar_pair(geometry, c, (0.4, 0.2, 0.125), solver)
        assert pair.ok
        assert abs(pair.v_rel_error) < 1e-5 and abs(pair.power_rel_error) < 1e-4  # the law at each zeta
        slips.append(1 - pair.base.v_avg / (omega * R))
        powers.append(pair.base.power_avg / (c.mass * c.gravity * omega * R))
    assert slips[0] > slips[1] > slips[2] > 0 and slips[2] < 2e-3 and slips[0] > 0.03
    assert powers[0] > powers[1] > powers[2] and powers[2] < 0.3 * powers[0]


def test_section_keys_are_checked():
    # the schema is the one statement of the section's keys and defaults (no second copy in the module)
    with pytest.raises(ConfigError, match=r"scaling\.n_randm: unknown key \(did you mean 'n_random'\?\)"):
        scaling_section(n_randm=3)
    with pytest.raises(ConfigError, match=r"scaling\.n_random = 0"):
        scaling_section(n_random=0)
    assert scaling_section()["n_random"] == 12
    assert scaling_section() == load_yaml(Path(__file__).resolve().parents[1] / "config/config.yaml")["scaling"]
    with pytest.raises(ValueError, match="factor_range"):
        random_cases(scaling_section(factor_range=[5.0, 0.2]))


def test_mapped_earth_trajectory_lies_on_the_mars_one():
    ds = trajectory_comparison(scaling_section(figure_points=800, figure_rtol=1e-6))
    scale = {k: float(np.abs(ds[f"mars_{k}"].values[0]).max()) for k in ("x", "z", "v_x", "v_z")}
    for k in scale:
        worst = np.abs(ds[f"diff_{k}"].values).max(axis=1) / scale[k]
        assert worst[0] < 3e-3  # the thesis' case "matches almost exactly"
        assert worst[2] < 2e-5  # exact A, rtol 1e-6: integration accuracy
    # the wheel moves: this is not a comparison of two constants
    assert scale["x"] > 1.0 and scale["z"] > 0.05


def test_driver_writes_every_output(tmp_path):
    section = dict(
        n_random=2,
        tight_rtol=1e-6,
        tight_atol=1e-9,
        tight_turns=3.0,
        collapse_tight_rtol_four_spoke=1e-5,
        collapse_tight_rtol_superball=1e-7,
        zeta_factors=[1.0, 10.0],
        cylinder_segments=200,
        figure_points=400,
        figure_rtol=1e-5,
    )
    config = config_with(**section)
    log = tmp_path / "log.txt"
    out = scaling_study.run(config, [], products("scaling", config, root=tmp_path), threads=2, log=log)
    outdir = tmp_path / "scaling"
    for stem in ("table_2_3", "table_2_4", "collapse", "collapse_pairs", "cylinder_stiff_bed"):
        assert (outdir / f"{stem}.csv").exists() and (outdir / f"{stem}.md").exists()
    for stem in (
        "fig_2_14_position_scaling",
        "fig_2_15_velocity_scaling",
        "fig_scaling_collapse",
        "fig_cylinder_stiff_bed",
    ):
        assert (outdir / f"{stem}.png").stat().st_size > 1000 and (outdir / f"{stem}.pdf").exists()
    assert (outdir / "summary.md").read_text() == log.read_text()
    ds = xr.load_dataset(outdir / "scaling.nc")
    for name in ("pair", "zeta_factor", "time"):
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
    assert ds.sizes["pair"] == 2 and ds.sizes["zeta_factor"] == 2 and ds["v_rel_error"].attrs["units"] == "1"
    # Table 2.4 at the thesis' settings: every printed digit, and the A rounding as the cause of 608.59 vs 608.64
    rows = {(r["settings"].split()[0], round(r["A"], 6), r["quantity"]): r for r in out["table_2_4"]}
    p = rows[("thesis", 2.644, "power_avg")]
    assert round(p["mars"], 2) == 7.91 and round(p["earth"], 2) == 608.64 and round(p["expected_earth"], 2) == 608.59
    assert round(rows[("thesis", 2.644, "v_avg")]["earth"], 5) == 0.26655
    exact = rows[("thesis", round(EXACT_SCALE_A, 6), "power_avg")]
    assert 5e-5 < p["scaling_rel_error"] < 1e-4 and abs(exact["scaling_rel_error"]) < 5e-6
    assert abs(rows[("tight", round(EXACT_SCALE_A, 6), "power_avg")]["scaling_rel_error"]) < 1e-6
    # a wheel and its twin share their fate (the law maps one run onto the other); at tight tolerance both settle,
    # while a thesis-tolerance window may lie in the start-up transient or this short run may not settle
    assert all(r["status_base"] == r["status_twin"] for r in out["collapse"])
    assert all(r["status_base"] == "ok" for r in out["collapse"] if r["tolerance"] == "tight")
    assert table_2_3()["earth"][1].drawbar == pytest.approx(10.576)  # the engine check's inputs are untouched


def test_engine_check_and_scaling_study_share_one_table_2_4():
    # one recipe, one Earth wheel: the engine check's thesis rows are the scaling study's at A = 2.644, bit for bit
    engine = {r["case"]: r for r in table_2_4_rows(modes=("thesis",))}
    scaling = {r["quantity"]: r for r in table_2_4_check(SolverSettings(), (SCALE_A,))}
    for case in ("mars", "expected_earth", "earth"):
        assert engine[case]["v_avg_m_per_s"] == scaling["v_avg"][case]
        assert engine[case]["power_avg_W"] == scaling["power_avg"][case]
    assert table_2_3()["earth"][1] == table_2_3(SCALE_A)["earth"][1]
