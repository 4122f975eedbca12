"""Optima on cubes: extrema per omega, the Tables 2.1/2.2 definition, and the tangency test of v and P."""

import math

import numpy as np
import pytest
import xarray as xr

from rftcore.analysis.optima import extremum_coordinate, max_angle_rows, table_rows, tangency_crossings, tangency_sine

DEG = math.pi / 180


def synthetic_cube(peak_v_deg, peak_p_deg, lengths=(0.25, 0.5)):
    """v and P peaked in theta at given angles (per length and omega), both averaging modes alike."""
    theta = np.arange(45, 316, 5) * DEG
    omega = np.array([3.0, 5.0, 7.0])
    rng = np.random.default_rng(3)
    v = np.empty((len(lengths), theta.size, omega.size))
    p = np.empty_like(v)
    for i in range(len(lengths)):
        for k in range(omega.size):
            v[i, :, k] = omega[k] * np.exp(-(((theta - peak_v_deg[i][k] * DEG) / 0.4) ** 2)) + 0.01 * rng.random(
                theta.size
            )
            p[i, :, k] = omega[k] * np.exp(-(((theta - peak_p_deg[i][k] * DEG) / 0.4) ** 2))
    dims = ("length", "bend_angle", "omega")
    return xr.Dataset(
        {"v_avg": (dims, v), "power_avg": (dims, p), "thesis_v_avg": (dims, v), "thesis_power_avg": (dims, p)},
        coords={"length": ("length", list(lengths), {"units": "m"}), "bend_angle": theta, "omega": omega},
    )


def test_extremum_coordinate_matches_numpy_argmax():
    cube = synthetic_cube([[160, 165, 170], [150, 155, 160]], [[230, 230, 235], [220, 225, 230]])
    best = extremum_coordinate(cube["power_avg"], "bend_angle", "max")
    expected = cube["bend_angle"].values[np.argmax(cube["power_avg"].values, axis=1)]
    np.testing.assert_allclose(best.transpose("length", "omega").values, expected)


def test_validity_window_restricts_the_search():
    cube = synthetic_cube([[60, 60, 60], [60, 60, 60]], [[300, 300, 300], [300, 300, 300]])
    best = extremum_coordinate(cube["v_avg"], "bend_angle", "max", within=(90 * DEG, 270 * DEG))
    assert np.allclose(best.values, 90 * DEG)  # a peak outside the window is clipped to its edge


def test_all_nan_column_gives_nan():
    cube = synthetic_cube([[160] * 3, [160] * 3], [[230] * 3, [230] * 3])
    cube["v_avg"][0, :, 1] = np.nan
    best = extremum_coordinate(cube["v_avg"], "bend_angle", "max")
    assert np.isnan(best.values[0, 1]) and np.isfinite(best.values[1, 1])


def test_a_failed_cell_never_wins_and_the_validity_range_is_closed():
    cube = synthetic_cube([[160] * 3, [160] * 3], [[230] * 3, [230] * 3])
    v = cube["v_avg"].copy()
    v[0, 10, 1] = np.nan  # one failed point (NaN) in a column: the optimum is that of the finite cells
    for kind, pick in (("max", np.nanargmax), ("min", np.nanargmin)):
        best = extremum_coordinate(v, "bend_angle", kind)
        np.testing.assert_array_equal(best.values[0, 1], v["bend_angle"].values[pick(v.values[0, :, 1])])
    # peaks exactly on either end of the range (the default grid holds 90 and 270 deg) are found there
    for edge in (90.0, 270.0):
        peaked = synthetic_cube([[edge] * 3, [edge] * 3], [[230] * 3, [230] * 3])["v_avg"]
        best = extremum_coordinate(peaked, "bend_angle", "max", within=(90 * DEG, 270 * DEG))
        np.testing.assert_allclose(best.values, edge * DEG, rtol=1e-15)


def test_table_rows_are_means_over_omega_and_overall_is_the_mean_of_rows():
    peaks_v = [[160, 165, 170], [150, 155, 150]]
    peaks_p = [[230, 235, 240], [220, 225, 220]]
    rows = max_angle_rows(synthetic_cube(peaks_v, peaks_p), "length", (90, 270), modes=("exact",))
    assert [r["length"] for r in rows] == [0.25, 0.5, "overall"]
    assert rows[0]["max_velocity_deg"] == pytest.approx(165.0) and rows[1]["max_power_deg"] == pytest.approx(665 / 3)
    assert rows[2]["max_velocity_deg"] == pytest.approx((165.0 + 455 / 3) / 2)


def test_table_rows_count_the_cells_without_a_value_in_the_validity_range():
    """A settled cell that failed is skipped by the per-omega extrema; the row says how many were (outside 90-270 deg
    one is not counted), per averaging mode."""
    cube = synthetic_cube([[160, 165, 170], [150, 155, 150]], [[230, 235, 240], [220, 225, 220]])
    theta = cube["bend_angle"].values
    inside, outside = int(np.argmin(abs(theta - 200 * DEG))), int(np.argmin(abs(theta - 60 * DEG)))
    cube["v_avg"], cube["power_avg"] = cube["v_avg"].copy(), cube["power_avg"].copy()  # the modes share arrays
    cube["v_avg"][0, inside, 1] = np.nan
    cube["power_avg"][0, inside, 2] = np.nan
    cube["v_avg"][1, outside, 0] = np.nan
    cube["transient_bias"] = (cube["v_avg"].dims, np.zeros(cube["v_avg"].shape, dtype=np.int8))
    rows = table_rows(cube, "length", (90, 270), {0.25: (0.0, 0.0), 0.5: (0.0, 0.0)}, (0.0, 0.0))
    missing = {(r["averaging"], r["length_m"]): r["cells_without_value"] for r in rows}
    assert missing == {
        ("thesis", 0.25): 0,
        ("thesis", 0.5): 0,
        ("thesis", "overall"): 0,
        ("exact", 0.25): 2,
        ("exact", 0.5): 0,
        ("exact", "overall"): 2,
    }


def test_tangency_sine_of_analytic_fields():
    x = np.linspace(0, 1, 21)
    y = np.linspace(0, 2, 11)
    xx, yy = np.meshgrid(x, y, indexing="ij")
    coords = {"a": x, "b": y}
    v = xr.DataArray(xx + yy + 1.0, coords=coords, dims=("a", "b"))
    parallel = tangency_sine(v, v**2 + 3, "a", "b")  # P a function of v: gradients parallel everywhere
    np.testing.assert_allclose(parallel.values, 0.0, atol=1e-10)
    perpendicular = tangency_sine(
        xr.DataArray(xx, coords=coords, dims=("a", "b")), xr.DataArray(yy, coords=coords, dims=("a", "b")), "a", "b"
    )
    np.testing.assert_allclose(abs(perpendicular.values), 1.0)


def test_tangency_crossings_locate_the_sign_change():
    x = np.linspace(0, 1, 11)
    y = np.array([0.0, 1.0])
    sine = xr.DataArray(np.outer(x - 0.33, np.ones(2)), coords={"a": x, "b": y}, dims=("a", "b"))
    crossings = tangency_crossings(sine, "a", "b")
    assert len(crossings) == 2 and all(abs(c[0] - 0.33) < 1e-12 for c in crossings)
