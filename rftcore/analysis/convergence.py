"""The convergence study's computations (thesis section 2.5: "whether the simulation results become more accurate
as the segments are made smaller and smaller"): v and P against the segment count and the tolerance.

Every wheel is run (i) at each segment resolution n (segments per bar) at one tight reference tolerance and (ii)
at each rtol at the thesis' n = 45 (A.1), atol = ``atol_per_rtol`` x rtol as A.1's 1e-7 / 1e-4.  Each run is an
exact-mode run, so it gives both averaging modes: the settled window (``v_avg``) and the thesis window
(``thesis_v_avg``, crossings 3-6) of the same path, as every sweep cube of the workflow.  Errors are relative to
the finest run of each sweep; the observed order p is the least-squares slope of log |error| against log n (or
log rtol) over the runs at most half as fine as the reference (error ~ n^-p).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import xarray as xr

from rftcore.api.cubes import cube_spec, merge_chunks, run_chunk
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.simulation import parallel_map, sweep
from rftcore.model import media
from rftcore.model.outlines import design_geometry
from rftcore.model.status import Status, flag_attrs

#: The quantities compared: (averaging mode, velocity variable, power variable), as analysis.optima's modes.
MODES = (("exact", "v_avg", "power_avg"), ("thesis", "thesis_v_avg", "thesis_power_avg"))
FIELDS = ("status", "v_avg", "power_avg", "thesis_status", "thesis_v_avg", "thesis_power_avg", "n_steps")


def at_resolution(wheel: dict, n: int):
    """The wheel's geometry with n segments per bar: treaded designs ``segments_per_bar`` = n; solid ones 4 n
    segments around (a superball's four sides as bars, A.3), a grousered rim 4 n rim edges' length, an outline
    file segments of outer radius / (2 n) (a straight four-spoke's bar is half its outer radius)."""
    design = wheel["design"]
    if design in ("four-spoke", "triangle"):
        return design_geometry({**wheel, "segments_per_bar": n})
    if design in ("superball", "cylinder", "polar"):
        return design_geometry({**wheel, "n_segments": 4 * n})
    if design == "grousered":
        return design_geometry({**wheel, "segment_length": 2.0 * math.pi * float(wheel["radius"]) / (4 * n)})
    if design == "outline":
        outer = design_geometry({**wheel, "segment_length": math.inf}).outer_radius
        return design_geometry({**wheel, "segment_length": outer / (2 * n)})
    return design_geometry(wheel)  # raises naming the design


def wheel_conditions(entry: dict, medium: str, gravity: float) -> Conditions:
    """A ``convergence.wheels`` entry's conditions (its own gravity where given, else the config's)."""
    return Conditions(
        omega=float(entry["omega"]),
        mass=float(entry["mass"]),
        width=float(entry["tread_width"]),
        gravity=float(entry.get("gravity", gravity)),
        drawbar=float(entry.get("drawbar", 0.0)),
        medium=media.medium(medium),
    ).validate()


def tolerance(solver: SolverSettings, rtol: float, atol_per_rtol: float, smoothing: float) -> SolverSettings:
    return replace(solver, rtol=float(rtol), atol=float(rtol) * atol_per_rtol, contact_smoothing=smoothing).validate()


def run_sweeps(section: dict, solver: SolverSettings, medium: str, gravity: float, threads: int = 1) -> xr.Dataset:
    """The segment sweep (wheel x segments_per_bar, at ``reference_rtol``) and the tolerance sweep (wheel x rtol,
    at ``thesis_segments``) of every wheel, as one Dataset; its numbers do not depend on ``threads``."""
    wheels = section["wheels"]
    segments = [int(n) for n in section["segments_per_bar"]]
    rtols = [float(r) for r in section["rtol"]]
    ratio = float(section["atol_per_rtol"])
    solver = replace(solver, averaging="exact", max_steps=int(section["max_steps"]))
    runs = {}  # (wheel, n, rtol) -> (geometry, conditions, solver): the segment sweep's thesis-n run is shared
    cells = []  # (sweep, wheel index, column, run key)
    for w, entry in enumerate(wheels):
        cond = wheel_conditions(entry, medium, gravity)
        smoothing = float(entry.get("contact_smoothing", 0.0))
        for kind, values in (("segments", segments), ("rtol", rtols)):
            for k, value in enumerate(values):
                n = value if kind == "segments" else int(section["thesis_segments"])
                r = float(section["reference_rtol"]) if kind == "segments" else value
                key = (w, n, r)
                if key not in runs:
                    runs[key] = (at_resolution(entry["wheel"], n), cond, tolerance(solver, r, ratio, smoothing))
                cells.append((kind, w, k, key))
    # the longest runs first, so that the pool's threads end together
    order = sorted(runs, key=lambda key: -runs[key][0].n_segments / key[2] ** 0.2)
    results = dict(zip(order, parallel_map(lambda key: sweep(*runs[key]), order, threads)))
    names = [entry["name"] for entry in wheels]
    shapes = {"segments": (len(wheels), len(segments)), "rtol": (len(wheels), len(rtols))}
    data = {
        kind: {
            f: np.zeros(shape, dtype=np.int64 if f in ("status", "thesis_status", "n_steps") else np.float64)
            for f in FIELDS
        }  # fmt: skip
        for kind, shape in shapes.items()
    }
    n_segments = np.zeros(shapes["segments"], dtype=np.int64)
    for kind, w, k, key in cells:
        for f in FIELDS:
            data[kind][f][w, k] = results[key][f][0]
        if kind == "segments":
            n_segments[w, k] = runs[key][0].n_segments
    ds = xr.Dataset(
        coords={
            "wheel": ("wheel", names, {"long_name": "wheel entry of config convergence.wheels"}),
            "segments_per_bar": (
                "segments_per_bar",
                np.array(segments, dtype=np.int64),
                {"units": "1", "long_name": "segments per bar (solid wheels: a quarter of the rim's segments)"},
            ),
            "rtol": ("rtol", np.array(rtols), {"units": "1", "long_name": "relative tolerance of the integrator"}),
        }
    )
    units = {"v_avg": "m s-1", "thesis_v_avg": "m s-1", "power_avg": "W", "thesis_power_avg": "W"}
    for kind, dim in (("segments", "segments_per_bar"), ("rtol", "rtol")):
        at = (
            f"rtol = {section['reference_rtol']:g}"
            if kind == "segments"
            else f"segments_per_bar = {section['thesis_segments']}"
        )
        for f in FIELDS:
            attrs = {"long_name": f"{f} against {dim.replace('_', ' ')} at {at}"}
            attrs.update(flag_attrs() if "status" in f else {"units": units.get(f, "1")})
            ds[f"{f}_by_{kind}"] = (("wheel", dim), data[kind][f], attrs)
    ds["n_segments_by_segments"] = (
        ("wheel", "segments_per_bar"),
        n_segments,
        {"units": "1", "long_name": "segments of the wheel"},
    )
    ds.attrs.update(
        reference_rtol=float(section["reference_rtol"]),
        thesis_segments=int(section["thesis_segments"]),
        thesis_rtol=float(section["thesis_rtol"]),
        atol_per_rtol=ratio,
    )
    return ds


def relative_errors(values: np.ndarray, reference: float) -> np.ndarray:
    """|value - reference| / |reference| (NaN where either is missing)."""
    return np.abs(np.asarray(values, dtype=np.float64) - reference) / abs(reference)


def observed_order(x: np.ndarray, errors: np.ndarray, keep: np.ndarray) -> float:
    """p of error ~ x^-p: minus the least-squares slope of log error against log x over ``keep`` (needs 2 points
    with error > 0; NaN otherwise)."""
    ok = keep & np.isfinite(errors) & (errors > 0)
    if ok.sum() < 2:
        return math.nan
    slope = np.polyfit(np.log(np.asarray(x, dtype=np.float64)[ok]), np.log(errors[ok]), 1)[0]
    return float(-slope)


def summary_rows(ds: xr.Dataset) -> list[dict]:
    """Per wheel, averaging mode and quantity (v, P): the value at the thesis' settings (45 segments per bar,
    rtol 1e-4), its errors against the finest runs that settled (named in ``reference_segments`` and
    ``reference_rtol``), and the observed orders."""
    n = ds["segments_per_bar"].values
    rtol = ds["rtol"].values
    k45 = int(np.flatnonzero(n == ds.attrs["thesis_segments"])[0])
    k_thesis = int(np.flatnonzero(np.isclose(rtol, ds.attrs["thesis_rtol"], rtol=1e-9))[0])
    rows = []
    for w in ds["wheel"].values:
        for mode, v_name, p_name in MODES:
            status_name = "status" if mode == "exact" else "thesis_status"
            by_n_status = ds[f"{status_name}_by_segments"].sel(wheel=w).values
            by_r_status = ds[f"{status_name}_by_rtol"].sel(wheel=w).values
            for quantity, name in (("v", v_name), ("P", p_name)):
                by_n = ds[f"{name}_by_segments"].sel(wheel=w).values
                by_r = ds[f"{name}_by_rtol"].sel(wheel=w).values
                # the references: the finest runs that settled (a run that failed is NaN)
                n_ref = int(n[np.isfinite(by_n)].max()) if np.isfinite(by_n).any() else int(n.max())
                r_ref = float(rtol[np.isfinite(by_r)].min()) if np.isfinite(by_r).any() else float(rtol.min())
                best = by_n[n == n_ref][0]  # the finest segments at the reference rtol
                e_n = relative_errors(by_n, best)
                e_r = relative_errors(by_r, by_r[rtol == r_ref][0])
                rows.append(
                    {
                        "wheel": str(w),
                        "averaging": mode,
                        "quantity": quantity,
                        "thesis_settings_value": float(by_r[k_thesis]),
                        "reference_value": float(best),
                        "reference_segments": n_ref,
                        "reference_rtol": r_ref,
                        "error_segments_at_45": float(e_n[k45]),
                        "error_rtol_at_1e-4": float(e_r[k_thesis]),
                        "error_total_at_thesis_settings": float(relative_errors([by_r[k_thesis]], best)[0]),
                        "order_segments": observed_order(n, e_n, n <= n_ref / 2),
                        "order_rtol": -observed_order(rtol, e_r, rtol >= 2 * r_ref),
                        "runs_ok": int(np.sum(by_n_status == Status.OK) + np.sum(by_r_status == Status.OK)),
                        "runs": int(by_n_status.size + by_r_status.size),
                    }
                )
    return rows


def table_2_1_cube(length_cube: xr.Dataset, length: float, bend_angles, factor: int, threads: int = 1) -> xr.Dataset:
    """The length study's cube at L = ``length`` (bend angle x omega) run again with ``factor`` x its segments per
    bar over ``bend_angles`` (rad), with its solver, fixed parameters, medium and gravity (the cube's attributes)."""
    base = cube_spec(length_cube)
    spec = replace(
        base,
        study="convergence",
        dims={"bend_angle": np.asarray(bend_angles, dtype=np.float64), "omega": length_cube["omega"].values},
        fixed={
            **base.fixed,
            "length": float(length),
            "segments_per_bar": int(base.fixed["segments_per_bar"]) * int(factor),
        },
    )
    return merge_chunks(spec, [run_chunk(spec, 0, spec.n_points, threads=threads, progress=False)])


def optimum_moves(cubes: dict, within_rad, modes=("exact", "thesis")) -> list[dict]:
    """Per segment factor (beyond 1), mode and quantity: at how many omegas the bend angle of maximum v (or P)
    within the validity range differs from the 1x cube's, the largest move (deg), the grid cell (deg), and where it
    moved the largest relative difference at 1x between the two angles' values (how close a tie it was)."""
    from rftcore.analysis.optima import MODE_VARIABLES, extremum_coordinate
    from rftcore.model.units import DEG

    base = cubes[1]
    theta = base["bend_angle"].values
    cell = float(np.min(np.diff(theta))) / DEG
    rows = []
    for factor, cube in cubes.items():
        if factor == 1:
            continue
        for mode in modes:
            for quantity, name in zip(("v", "P"), MODE_VARIABLES[mode]):
                at_1 = extremum_coordinate(base[name], "bend_angle", "max", within_rad).values
                at_f = extremum_coordinate(cube[name], "bend_angle", "max", within_rad).values
                move = np.abs(at_f - at_1) / DEG
                # where the optimum moved: how far apart the two angles' values were at 1x (a near tie or not)
                gaps = [
                    abs(float(base[name].sel(bend_angle=b, omega=w) - base[name].sel(bend_angle=a, omega=w)))
                    / abs(float(base[name].sel(bend_angle=a, omega=w)))
                    for a, b, w, m in zip(at_1, at_f, base["omega"].values, move)
                    if m > 1e-9
                ]
                rows.append(
                    {
                        "segments_factor": int(factor),
                        "averaging": mode,
                        "quantity": quantity,
                        "omegas": int(np.isfinite(move).sum()),
                        "omegas_moved": int(np.sum(move > 1e-9)),
                        "largest_move_deg": float(np.nanmax(move)) if np.isfinite(move).any() else math.nan,
                        "grid_cell_deg": cell,
                        "largest_gap_at_1x": max(gaps) if gaps else math.nan,
                        "moved_at_omega_rad_s": " ".join(
                            f"{w:g}" for w, m in zip(base["omega"].values, move) if m > 1e-9
                        ),
                    }
                )
    return rows
