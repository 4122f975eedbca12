"""Chapter 3 experiments: data files, unit conversion, predictions, rig model, cylinder treatment, outputs."""

import math

import numpy as np
import pytest
import xarray as xr
from conftest import DEG

from rftcore import Conditions, SolverSettings, cylinder, four_spoke, simulate
from rftcore.analysis import experiments as ex
from rftcore.model.geometry import open_rim_cylinder
from rftcore.model.media import GENERIC_SAND, THESIS_ZETA_HAT
from rftcore.model.units import LBF_IN_N
from rftcore.output.figures.experiments import line_figure, scaled_figure
from rftcore.output.netcdf import provenance, write_netcdf
from rftcore.studies import experiments as study


@pytest.fixture(scope="module")
def wheels():
    return ex.load_wheels()


@pytest.fixture(scope="module")
def tables():
    return {w: ex.load_results(w) for w in ex.MEASURED_WHEELS}


# ----------------------------------------------------------------- units and data files


def test_lbf_to_newton():
    assert ex.lbf_to_newton(1.0) == 4.4482216152605
    assert LBF_IN_N == pytest.approx(0.45359237 * 9.80665, rel=1e-15)  # the definition of the pound-force
    assert ex.lbf_to_newton(-4.39) == pytest.approx(-19.5276929, abs=1e-6)
    assert ex.lbf_to_newton(6.32) == pytest.approx(28.1127606, abs=1e-6)
    arr = ex.lbf_to_newton([0.0, 1.74, 2.5])
    assert isinstance(arr, np.ndarray) and arr[2] == pytest.approx(11.1205540, abs=1e-6)
    assert ex.newton_to_lbf(ex.lbf_to_newton(4.391)) == pytest.approx(4.391, rel=1e-15)
    assert ex.SPRING_MASS == pytest.approx(15 * 0.45359237, abs=1e-5)  # A.1 Fspring is the "15 pound spring"


def test_table_3_5_printed_values(tables):
    t = tables["four_spoke_small"]
    assert t.sizes["point"] == 15
    assert t["velocity"].attrs["units"] == "m s-1" and t["power"].attrs["units"] == "W"
    assert t["drawbar"].attrs["units"] == "N"
    first = t.isel(point=0)  # 48.61 N, -4.39 lbs, 82.72 +- 1.97 mm/s, 0.99 +- 0.09 W
    assert (float(first["load"]), float(first.drawbar_lbf)) == (48.61, -4.39)
    assert float(first.velocity) == pytest.approx(0.08272) and float(first.velocity_spread) == pytest.approx(0.00197)
    assert (float(first.power), float(first.power_spread)) == (0.99, 0.09)
    row = t.isel(point=9)  # 54.16 N, 4.39 lbs, 24.21 +- 8.42 mm/s, 3.26 +- 0.50 W
    assert float(row["load"]) == 54.16 and float(row.velocity) == pytest.approx(0.02421) and float(row.power) == 3.26
    assert float(row.velocity_spread) == pytest.approx(0.00842) and float(row.power_spread) == 0.50
    np.testing.assert_allclose(t["drawbar"].values, t["drawbar_lbf"].values * LBF_IN_N, rtol=1e-15)
    last = t.isel(point=14)  # 59.72 N, 4.39 lbs, 21.16 +- 2.90 mm/s, 3.94 +- 0.26 W
    assert float(last.velocity) == pytest.approx(0.02116) and float(last.power) == 3.94


def test_table_3_6_printed_values(tables):
    t = tables["four_spoke_large"]
    assert t.sizes["point"] == 15
    assert sorted(set(t["load"].values)) == [70.0, 78.0, 86.0]
    assert sorted(set(t["drawbar_lbf"].values)) == [-6.32, -2.5, 0.0, 2.5, 6.32]
    row = t.isel(point=9)  # 78 N, 6.32 lbs, 32.94 +- 11.60 mm/s, 5.58 +- 0.14 W
    assert float(row.velocity) == pytest.approx(0.03294) and float(row.velocity_spread) == pytest.approx(0.0116)
    assert (float(row.power), float(row.power_spread)) == (5.58, 0.14)
    assert float(t.isel(point=0).velocity) == pytest.approx(0.09046)  # 70 N, -6.32 lbs: 90.46 +- 1.00 mm/s
    assert "doubtful" in str(t["note"].values[12])  # 86 N, 0 lbs: 68.91 mm/s, flagged in the file header


def test_wheel_parameters_tables_3_1_to_3_4(wheels):
    small, large = wheels["four_spoke_small"], wheels["four_spoke_large"]
    assert small.omega == pytest.approx(29.6 * DEG) and large.omega == pytest.approx(27.0 * DEG)
    assert (small.length, large.length) == (0.0708, 0.085)
    assert small.bend_angle == pytest.approx(150 * DEG) and small.width == 0.07 == large.width
    assert small.loads == (48.61, 54.16, 59.72) and large.loads == (70.0, 78.0, 86.0)
    assert small.drawbars[0] == pytest.approx(-4.391 * LBF_IN_N)
    assert large.drawbars[-1] == pytest.approx(6.32 * LBF_IN_N)
    f = large.scale  # Table 3.2's large wheel is the small one under A = 1, B = 1.2, C = 1.44, as printed
    assert (f.gravity, f.length, f.mass) == (1.0, 1.2, 1.44)
    assert large.length == pytest.approx(f.length * small.length, rel=1e-3)
    assert large.omega == pytest.approx(f.omega * small.omega, rel=2e-3)
    np.testing.assert_allclose(large.loads, np.array(small.loads) * f.drawbar, rtol=2e-4)
    cs, cl = wheels["cylinder_small"], wheels["cylinder_large"]
    assert (cs.length, cl.length, cs.width, cl.width) == (0.0808, 0.125, 0.15, 0.15)
    assert cs.omega == pytest.approx(30 * DEG) and cl.omega == pytest.approx(24.1 * DEG)
    assert cs.loads == (41.0, 54.0, 66.67) and cl.loads == (100.0, 130.0, 160.0)
    assert cs.drawbar_range == (-30.0, 12.0) and cl.drawbar_range == (-50.0, 30.0)
    assert cl.scale == ex.CYLINDER_SCALE and large.scale == ex.FOUR_SPOKE_SCALE and cl.chi == 1.0


def test_tables_pair_under_the_scale_factors(tables):
    c = ex.scaled_collapse(tables["four_spoke_small"], tables["four_spoke_large"])
    assert c["velocity"][0] == pytest.approx(0.08272 * math.sqrt(1.2))  # eq. 2.14
    assert c["power"][0] == pytest.approx(0.99 * 1.44 * math.sqrt(1.2))  # eq. 2.15
    np.testing.assert_allclose(c["load"], tables["four_spoke_large"]["load"].values, rtol=1e-3)
    with pytest.raises(ValueError, match="pair"):
        ex.scaled_collapse(tables["four_spoke_small"], tables["four_spoke_large"].isel(point=slice(None, None, -1)))


# ----------------------------------------------------------------- predictions


def test_batched_prediction_equals_direct_simulate(wheels):
    small = wheels["four_spoke_small"]
    out = ex.predict_lines(small, [54.16], [0.0, ex.lbf_to_newton(1.74)], threads=2)
    assert out["v_avg"].shape == (1, 2)
    direct = simulate(
        four_spoke(150 * DEG, 0.0708),
        Conditions(omega=29.6 * DEG, mass=54.16 / 9.81, width=0.07, drawbar=1.74 * 4.4482216152605),
    )
    assert out["status"][0, 1] == 0 and direct.status == 0
    assert out["v_avg"][0, 1] == pytest.approx(direct.v_avg, rel=1e-12)
    assert out["power_avg"][0, 1] == pytest.approx(direct.power_avg, rel=1e-12)
    assert 0.02 < direct.v_avg < 0.1 and 0.5 < direct.power_avg < 5  # the size of Table 3.5's numbers


def test_one_batch_of_several_requests_equals_their_own_sweeps(wheels):
    """predict_many (the chapter's lines and the fit's scan in one sweep) gives each request what it gets alone."""
    small, large = wheels["four_spoke_small"], wheels["four_spoke_large"]
    soft = GENERIC_SAND.with_zeta_hat(0.5 * THESIS_ZETA_HAT)
    requests = [
        (small, [[small.loads[0]], [small.loads[-1]]], [0.0, 4.0], "thesis", GENERIC_SAND),
        (large, [large.loads[0]], [0.0], "rig", soft),
        (small, [small.loads[0]], [-3.0], "rig", soft),
    ]
    solver = SolverSettings()
    batched = ex.predict_many(requests, solver, threads=2)
    assert [b["v_avg"].shape for b in batched] == [(2, 2), (1,), (1,)]
    for request, together in zip(requests, batched):
        alone = ex.predict_points(*request, solver=solver, threads=1)
        assert set(alone) == set(together)
        for key in alone:
            np.testing.assert_array_equal(together[key], alone[key])
    assert np.all(batched[0]["status"] == 0) and batched[1]["v_avg"][0] > 0


def test_rig_model_sand_carries_the_load_not_the_spring(wheels):
    """Hand check of the rig model: over the averaging window the sand's mean force is (drawbar, load)."""
    small = wheels["four_spoke_small"]
    load, drawbar = 48.61, ex.lbf_to_newton(1.74)
    c = small.conditions(load, drawbar, "rig")
    assert c.mass == pytest.approx(load / 9.81 + 6.80389) and c.spring_mass == 6.80389
    r = simulate(small.geometry(), c, SolverSettings(averaging="exact"), trajectory=True)
    tr = r.trajectory.sel(time=slice(r.t_first, r.t_last))
    span = float(tr.time[-1] - tr.time[0])
    fz = float(np.trapezoid(tr.force_z.values, tr.time.values)) / span
    fx = float(np.trapezoid(tr.force_x.values, tr.time.values)) / span
    assert fz == pytest.approx(load, rel=2e-3)  # not (load / g + spring) g = 115 N
    assert fx == pytest.approx(drawbar, rel=5e-3)


def test_rig_model_moves_the_prediction_in_the_expected_direction(wheels):
    """In the thesis' sand more inertia damps the vaulting gait: the spokes plough more, v falls, P rises
    (docs/experiments.md); the spring adds relatively more inertia to the small wheel, so its change is larger."""
    small, large = wheels["four_spoke_small"], wheels["four_spoke_large"]
    rel = {}
    for wheel, load in ((small, 48.61), (large, 70.0)):
        th = ex.predict_points(wheel, [load], [0.0], "thesis", threads=2)
        rg = ex.predict_points(wheel, [load], [0.0], "rig", threads=2)
        assert th["status"][0] == 0 and rg["status"][0] == 0
        assert rg["v_avg"][0] < th["v_avg"][0] and rg["power_avg"][0] > th["power_avg"][0]
        rel[wheel.name] = (1 - rg["v_avg"][0] / th["v_avg"][0], rg["power_avg"][0] / th["power_avg"][0] - 1)
    assert rel["four_spoke_small"][0] > rel["four_spoke_large"][0] > 0
    assert rel["four_spoke_small"][1] > rel["four_spoke_large"][1] > 0
    assert rel["four_spoke_small"][1] < 0.05  # a small effect: the wheels are slow (docs)


def test_open_rim_cylinder_rolls_and_the_thesis_rule_does_not(wheels):
    cyl = wheels["cylinder_small"]
    no_slip = cyl.omega * cyl.length
    stiff = GENERIC_SAND.with_zeta_hat(10 * THESIS_ZETA_HAT)
    out = ex.predict_points(cyl, [54.0, 54.0], [0.0, 0.0], medium=stiff)
    assert open_rim_cylinder(0.0808).solid is False
    assert out["status"][0] == 0 and 0.95 * no_slip < out["v_avg"][0] < 1.001 * no_slip  # a stiff bed: almost no slip
    soft = ex.predict_points(cyl, [54.0, 54.0], [0.0, 6.0])  # the thesis' sand: it rolls, slower under drawbar
    assert np.all(soft["status"] == 0) and 0.5 * no_slip < soft["v_avg"][1] < soft["v_avg"][0] < out["v_avg"][0]
    assert soft["power_avg"][1] > soft["power_avg"][0] > 0
    # the thesis' solid-wheel rule on the same cylinder: it spins in place
    solid = simulate(
        cylinder(0.0808, ex.CYLINDER_SEGMENTS), cyl.conditions(54.0, 0.0), SolverSettings(max_steps=20_000)
    )
    assert not (solid.status == 0 and abs(solid.v_avg) > 1e-3 * no_slip)


# ----------------------------------------------------------------- fit and metrics


def test_point_metrics_by_hand():
    data = xr.Dataset(
        {
            "velocity": ("point", [0.05, 0.06]),
            "velocity_spread": ("point", [0.002, 0.001]),
            "power": ("point", [1.0, 2.0]),
            "power_spread": ("point", [0.1, 0.1]),
        }
    )
    m = ex.point_metrics(data, [0.049, 0.058], [1.2, 1.95])
    assert m["v_rmse"] == pytest.approx(math.sqrt((0.001**2 + 0.002**2) / 2))
    assert m["v_bias"] == pytest.approx(0.0015) and m["v_within_spread"] == 0.5 and m["v_share_measured_above"] == 1.0
    assert m["p_bias"] == pytest.approx(-0.075) and m["p_within_spread"] == 0.5 and m["p_share_measured_below"] == 0.5
    assert ex.point_metrics(data, [np.nan, 0.06], [1.0, 2.0])["n_predicted"] == 1
    assert ex.misfit(data, [0.05, 0.06], [1.0, 2.0]) == 0.0
    assert ex.misfit(data, [np.nan, 0.06], [1.0, 2.0]) == 1e6


def test_fit_zeta_recovers_a_known_multiplier(wheels, tables):
    """Synthetic 'measurements' made with zeta x 0.2 at six points are fitted back."""
    small = wheels["four_spoke_small"]
    t = tables["four_spoke_small"]
    sel = t.isel(point=[2, 3, 7, 8, 12, 13])  # drawbar 0 and 1.74 lbs at the three loads
    truth = ex.predict_points(
        small,
        sel["load"].values,
        sel["drawbar"].values,
        medium=GENERIC_SAND.with_zeta_hat(0.2 * THESIS_ZETA_HAT),
        threads=2,
    )
    fake = sel.assign(velocity=("point", truth["v_avg"]), power=("point", truth["power_avg"]))
    fit = ex.fit_zeta(small, fake, "thesis", bounds=(0.05, 2.0), n_scan=7, xatol=0.005, threads=2)
    assert fit.multiplier == pytest.approx(0.2, rel=0.02)
    assert fit.zeta_hat == pytest.approx(fit.multiplier * THESIS_ZETA_HAT)
    assert fit.objective < 1e-4 < fit.objective_at_thesis_zeta
    # the fit keeps its sweeps (the study's predictions at the measured points reuse them, issue 22)
    assert len(fit.evaluations) == fit.n_evaluations and {1.0, fit.multiplier} <= set(fit.evaluations)
    again = ex.predict_points(small, sel["load"].values, sel["drawbar"].values, medium=fit.medium, threads=1)
    for key in ("status", "v_avg", "power_avg"):
        np.testing.assert_array_equal(fit.evaluations[fit.multiplier][key], again[key])


# ----------------------------------------------------------------- outputs (synthetic lines, no simulation)


def _fake_results(wheels, tables):
    fits = {
        m: ex.ZetaFit("four_spoke_small", m, 0.5, 0.5 * THESIS_ZETA_HAT, 0.1, 0.2, 3, (0.1, 1.0), (0.3, 0.2))
        for m in ex.MASS_MODELS
    }
    lines, at_points = {}, {}
    rng = np.random.default_rng(3)
    for w in ex.WHEELS:
        grid = ex.drawbar_grid(wheels[w], 4)
        for m in ex.MODELS:
            shape = (len(wheels[w].loads), grid.size)
            out = {
                k: rng.uniform(0.01, 0.1, shape)
                for k in ("v_avg", "power_avg", "slip", "sinkage_avg", "axle_height_avg")
            }
            out["status"] = np.zeros(shape, dtype=np.int64)
            out["v_avg"][0, 0] = np.nan
            out["status"][0, 0] = 1
            out["drawbar"] = grid
            lines[(m, w)] = out
            if w in tables:
                at_points[(m, w)] = {
                    "v_avg": tables[w]["velocity"].values * 0.9,
                    "power_avg": tables[w]["power"].values * 1.1,
                }
    return fits, lines, at_points


def test_predictions_netcdf_layout(tmp_path, wheels, tables):
    fits, lines, at_points = _fake_results(wheels, tables)
    ds = study.predictions_dataset(wheels, lines, at_points, tables, fits)
    path = tmp_path / "predictions.nc"
    write_netcdf(ds, path, provenance({"test": True}))
    back = xr.load_dataset(path)
    assert dict(back.sizes) == {"model": 4, "wheel": 4, "load": 3, "drawbar": 4, "point": 15}
    assert list(back["model_name"].values) == list(ex.MODELS) and list(back["wheel_name"].values) == list(ex.WHEELS)
    for name in list(back.data_vars) + [c for c in back.coords if back[c].dtype.kind in "fiu"]:
        assert "units" in back[name].attrs and "long_name" in back[name].attrs, name
    assert back["velocity"].encoding.get("zlib") is True
    assert back["status"].sel(model=0, wheel=0).values[0, 0] == 1 and np.isnan(back["velocity"].values[0, 0, 0, 0])
    np.testing.assert_allclose(back["load_force"].sel(wheel=1).values, [70.0, 78.0, 86.0])
    assert back["inertial_mass"].sel(model=1, wheel=0).values[0] == pytest.approx(48.61 / 9.81 + ex.SPRING_MASS)
    assert back["inertial_mass"].sel(model=0, wheel=0).values[0] == pytest.approx(48.61 / 9.81)
    assert np.all(np.isnan(back["measured_velocity"].sel(wheel=2).values))
    assert back.attrs["fit_rig_multiplier"] == 0.5 and back.attrs["Conventions"] == "CF-1.10"


def test_metrics_table_and_figures(tmp_path, wheels, tables):
    fits, lines, at_points = _fake_results(wheels, tables)
    rows = ex.metrics_rows(wheels, at_points, tables, fits)
    assert len(rows) == 8 and {r["role"] for r in rows} == {"prediction", "fit", "validation"}
    csv_text = study.metrics_csv(rows)
    assert csv_text.splitlines()[0].split(",") == list(ex.METRIC_COLUMNS) and len(csv_text.splitlines()) == 9
    # predictions 10% low in v and 10% high in P: every measured v above, every P below
    assert rows[0]["v_share_measured_above"] == 1.0 and rows[0]["p_share_measured_below"] == 1.0
    collapse = ex.scaled_collapse(tables["four_spoke_small"], tables["four_spoke_large"])
    md = study.metrics_markdown(rows, collapse, fits, {m: (0.0, 0.0) for m in ex.MODELS}, None)
    assert md.count("| four_spoke_") == 8 and "Scaled comparison" in md
    paths = line_figure(tmp_path / "fig_3_5", wheels, lines, ["four_spoke_small", "four_spoke_large"], "v_avg", tables)
    paths += scaled_figure(tmp_path / "fig_scaled", wheels, lines, tables, collapse)
    assert [p.suffix for p in paths] == [".png", ".pdf", ".png", ".pdf"] and all(p.stat().st_size > 1000 for p in paths)
