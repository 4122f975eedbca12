"""Design optima on sweep cubes: extrema per rotation rate, Tables 2.1/2.2, tangency of v and P.

Functions take the sweep cubes of :mod:`rftcore.api.cubes` (SI coordinates) and
return plain numbers or DataArrays; degrees appear only in table rows.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from rftcore.model.status import status_counts
from rftcore.model.units import DEG

# averaging mode -> (velocity variable, power variable) of a cube
MODE_VARIABLES = {"thesis": ("thesis_v_avg", "thesis_power_avg"), "exact": ("v_avg", "power_avg")}


def in_range(coord: xr.DataArray, within) -> xr.DataArray:
    """Where ``coord`` lies in the closed range ``within`` = (low, high), to 1e-12 (grid values built in degrees)."""
    return (coord >= within[0] - 1e-12) & (coord <= within[1] + 1e-12)


def extremum_coordinate(da: xr.DataArray, along: str, kind: str = "max", within=None) -> xr.DataArray:
    """The ``along`` coordinate of the max (or min) of ``da``, for every other index; NaN where all are NaN.

    ``within`` = (low, high) restricts the search to coordinates in that closed range (SI units).
    """
    if kind not in ("max", "min"):
        raise ValueError(f"kind = {kind!r}: must be 'max' or 'min'")
    if within is not None:
        da = da.where(in_range(da[along], within), drop=True)
    filled = da.fillna(-np.inf if kind == "max" else np.inf)
    index = filled.argmax(along) if kind == "max" else filled.argmin(along)
    best = da[along].isel({along: index})
    valid = da.notnull().any(along)
    return best.where(valid).drop_vars(along, errors="ignore")


def max_angle_rows(
    cube: xr.Dataset, group: str | None, within_deg=(90.0, 270.0), modes=("thesis", "exact")
) -> list[dict]:
    """Tables 2.1/2.2: per value of ``group``, the bend angles of maximum v and P, averaged over omega.

    As section 2.1.2 defines it: for each omega, the theta of the maximum within the RFT validity range;
    then the mean over omega.  The last row, ``overall``, is the mean of the rows.
    """
    within = (within_deg[0] * DEG, within_deg[1] * DEG)
    values = [None] if group is None else list(cube[group].values)
    rows = []
    for mode in modes:
        v_name, p_name = MODE_VARIABLES[mode]
        mode_rows = []
        for value in values:
            sub = cube if value is None else cube.sel({group: value})
            v_theta = extremum_coordinate(sub[v_name], "bend_angle", "max", within)
            p_theta = extremum_coordinate(sub[p_name], "bend_angle", "max", within)
            mode_rows.append(
                {
                    "averaging": mode,
                    group or "case": value,
                    "max_velocity_deg": float(v_theta.mean("omega")) / DEG,
                    "max_power_deg": float(p_theta.mean("omega")) / DEG,
                    "omega_count": int(v_theta.notnull().sum()),
                }
            )
        mode_rows.append(
            {
                "averaging": mode,
                group or "case": "overall",
                "max_velocity_deg": float(np.nanmean([r["max_velocity_deg"] for r in mode_rows])),
                "max_power_deg": float(np.nanmean([r["max_power_deg"] for r in mode_rows])),
                "omega_count": sum(r["omega_count"] for r in mode_rows),
            }
        )
        rows.extend(mode_rows)
    return rows


def _normalised_gradients(field: np.ndarray, x: np.ndarray, y: np.ndarray):
    """d/dx and d/dy of field[x, y] with both axes scaled to [0, 1] (the parallel test is then unit-free)."""
    if min(x.size, y.size) < 2:
        nan = np.full(field.shape, np.nan)
        return nan, nan
    xs = (x - x[0]) / (x[-1] - x[0])
    ys = (y - y[0]) / (y[-1] - y[0])
    # second-order edges where the grid allows (exact for quadratic fields)
    return np.gradient(field, xs, ys, edge_order=2 if min(x.size, y.size) >= 3 else 1)


def tangency_sine(v: xr.DataArray, p: xr.DataArray, x: str, y: str) -> xr.DataArray:
    """sin of the angle between grad v and grad P on the (x, y) grid (0 where the contours are tangent).

    Section 2.1.1: optima where the gradients are parallel, found from their cross product.
    """
    v = v.transpose(x, y)
    p = p.transpose(x, y)
    xv, yv = v[x].values, v[y].values
    vx, vy = _normalised_gradients(v.values, xv, yv)
    px, py = _normalised_gradients(p.values, xv, yv)
    with np.errstate(invalid="ignore", divide="ignore"):
        sine = (vx * py - vy * px) / (np.hypot(vx, vy) * np.hypot(px, py))
    out = xr.DataArray(sine, coords={x: v[x], y: v[y]}, dims=(x, y))
    out.attrs = {"units": "1", "long_name": "sin(angle between grad v and grad P)"}
    return out


def tangency_points(sine: xr.DataArray, x: str, threshold: float):
    """Grid points with |sine| < threshold (the thesis' blue dots): arrays of (x, y) coordinates."""
    mask = (abs(sine) < threshold).values
    xx, yy = np.meshgrid(sine[sine.dims[0]].values, sine[sine.dims[1]].values, indexing="ij")
    return xx[mask], yy[mask]


def tangency_crossings(sine: xr.DataArray, x: str, y: str) -> list[tuple[float, float]]:
    """Where the cross product changes sign along ``x`` for each ``y`` (linear interpolation): (x, y) pairs."""
    s = sine.transpose(x, y).values
    xv, yv = sine[x].values, sine[y].values
    out = []
    for j, yj in enumerate(yv):
        col = s[:, j]
        for i in range(len(xv) - 1):
            a, b = col[i], col[i + 1]
            if np.isfinite(a) and np.isfinite(b) and a * b < 0:
                out.append((xv[i] + (xv[i + 1] - xv[i]) * a / (a - b), yj))
    return out


def status_columns(cube: xr.Dataset) -> dict:
    """Point counts per status and of thesis windows biased by the transient, as summary-table columns."""
    out = {f"points_{name}": n for name, n in status_counts(cube["status"].values).items()}
    out["points_transient_biased"] = int(cube["transient_bias"].sum())
    return out


def per_omega_rows(cube: xr.Dataset, x: str, within=None) -> list[dict]:
    """Per omega and mode: the x of max and min velocity and power (x in degrees when an angle)."""
    scale = 1 / DEG if cube[x].attrs.get("units") == "rad" else 1.0
    suffix = "_deg" if scale != 1.0 else ""
    rows = []
    for mode, (v_name, p_name) in MODE_VARIABLES.items():
        found = {}
        for name, label in ((v_name, "velocity"), (p_name, "power")):
            for kind in ("max", "min"):
                found[f"{kind}_{label}_{x}{suffix}"] = extremum_coordinate(cube[name], x, kind, within).values * scale
        for j, omega in enumerate(cube["omega"].values):
            rows.append({"averaging": mode, "omega_rad_s": float(omega), **{k: float(v[j]) for k, v in found.items()}})
    return rows


def table_rows(cube: xr.Dataset, group: str, validity_deg, thesis_table: dict, thesis_overall) -> list[dict]:
    """Tables 2.1/2.2 rows, ours beside the thesis' and the difference, both averaging modes."""
    units = cube[group].attrs.get("units", "")
    out = []
    for row in max_angle_rows(cube, group, validity_deg):
        value = row[group]
        if value == "overall":
            ref = (
                thesis_overall
                if len(cube[group]) == len(thesis_table)
                and all(any(abs(float(v) - k) < 1e-9 for k in thesis_table) for v in cube[group].values)
                else (math.nan, math.nan)
            )
            sub = cube
        else:
            ref = next((t for k, t in thesis_table.items() if abs(k - float(value)) < 1e-9), (math.nan, math.nan))
            sub = cube.sel({group: value})
        valid = in_range(sub["bend_angle"], (validity_deg[0] * DEG, validity_deg[1] * DEG))
        biased = int(((sub["transient_bias"] == 1) & valid).sum())
        # the per-omega extrema skip cells without a value (failed, or not settled): say how many
        v_name, p_name = MODE_VARIABLES[row["averaging"]]
        missing = int(((sub[v_name].isnull() | sub[p_name].isnull()) & valid).sum())
        out.append(
            {
                "averaging": row["averaging"],
                f"{group}_{units}": value if value == "overall" else float(value),
                "max_velocity_deg": row["max_velocity_deg"],
                "thesis_max_velocity_deg": ref[0],
                "diff_velocity_deg": row["max_velocity_deg"] - ref[0],
                "max_power_deg": row["max_power_deg"],
                "thesis_max_power_deg": ref[1],
                "diff_power_deg": row["max_power_deg"] - ref[1],
                "omega_count": row["omega_count"],
                "transient_biased_points": biased,
                "cells_without_value": missing,
            }
        )
    return out
