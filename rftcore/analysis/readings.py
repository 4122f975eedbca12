"""Readings of the thesis tested against the numbers the scorecard marks (issue 21; docs/studies.md, "Readings").

Each function computes what one reading of the thesis gives for a marked number; nothing here changes a
study's default.  Sweeps run through :func:`rftcore.api.simulation.sweep` on small grids (seconds); the
four-spoke tangency works on the study's cube.  SI inside; degrees only in the returned table values.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import xarray as xr

from rftcore import thesis
from rftcore.analysis.optima import MODE_VARIABLES, extremum_coordinate, tangency_points, tangency_sine
from rftcore.analysis.variational import euler_lagrange_curve, pulled_tread_optimum
from rftcore.api.cubes import cube_spec
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.simulation import sweep
from rftcore.model import media
from rftcore.model.geometry import (
    WheelGeometry,
    four_spoke,
    solid_from_polygon,
    superball,
    superball_radius,
    triangle_wheel,
)
from rftcore.model.media import GENERIC_SAND, Medium
from rftcore.model.units import DEG, EARTH_GRAVITY
from rftcore.model.validation import check_count, check_positive

# ---------------------------------------------------------------------------------------------
# Hypothesis 1: depths measured from the tread's far end
# ---------------------------------------------------------------------------------------------


def from_far_end(depth, height: float = 1.0):
    """A vertex depth measured from the tip instead of the axle: H - depth (same units)."""
    return height - np.asarray(depth, float)


# ---------------------------------------------------------------------------------------------
# Hypothesis 4: the literal MATLAB tangency procedure
# ---------------------------------------------------------------------------------------------


def matlab_cross_product(v: xr.DataArray, p: xr.DataArray, x: str, y: str) -> xr.DataArray:
    """grad v x grad P as MATLAB's ``gradient`` on the matrices gives it (section 2.1.1, Fig. 2-3).

    ``[gx, gy] = gradient(V)`` without spacing arguments: central differences per grid cell (one-sided at the
    edges), x along the columns; the cross product ``gx_v gy_P - gy_v gx_P`` is not normalised, so it is also
    small where either gradient is small, not only where they are parallel.
    """
    vm = v.transpose(y, x).values
    pm = p.transpose(y, x).values
    if min(vm.shape) < 2:
        return xr.DataArray(np.full(vm.T.shape, np.nan), coords={x: v[x], y: v[y]}, dims=(x, y))
    vy, vx = np.gradient(vm)
    py, px = np.gradient(pm)
    cross = (vx * py - vy * px).T
    out = xr.DataArray(cross, coords={x: v[x], y: v[y]}, dims=(x, y))
    out.attrs = {"units": "W m s-1", "long_name": "unnormalised cross product of per-cell gradients of v and P"}
    return out


def matlab_tangency_points(cross: xr.DataArray, n_points: int):
    """The ``n_points`` grid points of smallest |cross| (an absolute threshold marking that many): (x, y, threshold)."""
    check_count("n_points", n_points, 1)
    a = np.abs(cross.values)
    finite = np.sort(a[np.isfinite(a)])
    if finite.size == 0:
        return np.array([]), np.array([]), math.nan
    threshold = float(finite[min(n_points, finite.size) - 1])
    mask = a <= threshold
    xx, yy = np.meshgrid(cross[cross.dims[0]].values, cross[cross.dims[1]].values, indexing="ij")
    return xx[mask], yy[mask], threshold


# ---------------------------------------------------------------------------------------------
# Triangle-wheel variants (hypotheses 1-3 on the rotating wheel of section 2.4.3)
# ---------------------------------------------------------------------------------------------

TRIANGLE_WHEEL_VARIANTS = ("two bars", "closing bar", "vertex leading")
#: The triangle wheel's width (over H) that section 2.4.3 does not state, read as twice 2.4.1's "about 15 %": with it
#: both of the wheel's depths agree (docs/studies.md, "Readings"); the config keeps the variational 0.1771 H.
WHEEL_WIDTH_READING_FRACTION = 0.30


def _joined(a: WheelGeometry, b: WheelGeometry, design: str) -> WheelGeometry:
    """One open wheel of the segments of two (same axle, same number of treads)."""
    return WheelGeometry(
        design,
        np.concatenate([a.x, b.x]),
        np.concatenate([a.z, b.z]),
        np.concatenate([a.beta, b.beta]),
        np.concatenate([a.length, b.length]),
        np.zeros(a.n_segments + b.n_segments),
        np.zeros(a.n_segments + b.n_segments),
        False,
        a.characteristic_length,
        max(a.outer_radius, b.outer_radius),
        a.outline + b.outline,
        {**a.parameters, "joined_with": b.design},
        a.symmetry,
    )


def triangle_wheel_variant(variant: str, vertex_depth: float, height: float, width: float, segments_per_bar=45):
    """The triangle wheel of section 2.4.3 as one reading builds it (:data:`TRIANGLE_WHEEL_VARIANTS`).

    ``two bars``: the study's wheel; ``closing bar``: each tread closed by a straight spoke from the axle to the
    tip (a third bar); ``vertex leading``: the vertex on the leading side (the width negated).
    """
    if variant not in TRIANGLE_WHEEL_VARIANTS:
        raise ValueError(f"variant = {variant!r}: must be one of {TRIANGLE_WHEEL_VARIANTS}")
    if variant == "vertex leading":
        return triangle_wheel(vertex_depth, height, -width, segments_per_bar)
    wheel = triangle_wheel(vertex_depth, height, width, segments_per_bar)
    if variant == "closing bar":
        wheel = _joined(wheel, four_spoke(math.pi, 0.5 * height, segments_per_bar), "triangle+closing bar")
    return wheel


def _sweep_grid(geometry_of, xs, omegas, conditions_of, solver, threads) -> xr.Dataset:
    """A (x, omega) grid simulated in one batched call: thesis and exact v and P, status."""
    geoms, conds = [], []
    for xv in xs:
        g = geometry_of(float(xv))
        for w in omegas:
            geoms.append(g)
            conds.append(conditions_of(float(w)))
    out = sweep(geoms, conds, solver, threads=threads)
    shape = (len(xs), len(omegas))
    names = ("thesis_v_avg", "thesis_power_avg", "v_avg", "power_avg", "thesis_status", "status", "n_markers")
    return xr.Dataset(
        {n: (("x", "omega"), np.asarray(out[n]).reshape(shape)) for n in names},
        coords={"x": ("x", np.asarray(xs, float)), "omega": ("omega", np.asarray(omegas, float), {"units": "rad s-1"})},
    )


def optimum_means(ds: xr.Dataset, mode: str = "thesis") -> dict:
    """x of minimum v and of maximum P for each omega, averaged over omega (Figs. 2-22 / 2-23's reading)."""
    prefix = "thesis_" if mode == "thesis" else ""
    v_x = extremum_coordinate(ds[f"{prefix}v_avg"], "x", "min")
    p_x = extremum_coordinate(ds[f"{prefix}power_avg"], "x", "max")
    return {"min_velocity_x": float(v_x.mean("omega")), "max_power_x": float(p_x.mean("omega"))}


def triangle_wheel_optima(
    variant: str,
    fractions,
    omegas,
    height: float = 1.0,
    width: float = 0.1771,
    mass: float = 68.0,
    tread_width: float = 0.01,
    segments_per_bar: int = 45,
    solver: SolverSettings = SolverSettings(),
    medium: Medium = GENERIC_SAND,
    gravity: float = EARTH_GRAVITY,
    threads: int = 1,
) -> dict:
    """Depths (m, from the axle) of minimum v and maximum P of one wheel variant, averaged over ``omegas``.

    The depths are read from the thesis window (Figs. 2-22 / 2-23), so the points run in thesis mode whatever
    ``solver.averaging`` says: a point stops once its window is known, and the window's numbers are those of an
    exact-mode run of the same settings bit for bit (the same steps up to crossing V; docs/model.md, "Early stop").
    """
    ds = _sweep_grid(
        lambda f: triangle_wheel_variant(variant, f * height, height, width, segments_per_bar),
        fractions,
        omegas,
        lambda w: Conditions(omega=w, mass=mass, width=tread_width, gravity=gravity, medium=medium),
        replace(solver, averaging="thesis"),
        threads,
    )
    means = optimum_means(ds)
    return {
        "min_velocity_depth_m": means["min_velocity_x"] * height,
        "max_power_depth_m": means["max_power_x"] * height,
        "points_not_ok": int((ds["thesis_status"] != 0).sum()),
    }


# ---------------------------------------------------------------------------------------------
# Hypothesis 5: the superball of A.3 as printed
# ---------------------------------------------------------------------------------------------


def a3_superball(chi: float, radius: float, num_segs: int) -> WheelGeometry:
    """The solid polygon of A.3's listing: polar angles ``linspace(0, pi, NumSegs)`` mirrored to the lower half.

    NumSegs = 4 (as printed) gives 6 vertices at 0, 60, ..., 300 deg on the curve of eq. 2.1: a hexagon whose
    two oblique pairs move with chi.  Edges, outward normals and betas as :func:`rftcore.model.geometry.superball`
    builds them (edges, not A.3's chords between edge midpoints: docs/model.md).
    """
    check_positive("chi", chi)
    check_positive("radius", radius)
    check_count("num_segs", num_segs, 3)
    upper = np.linspace(0.0, math.pi, num_segs)
    phi = np.concatenate([upper, 2.0 * math.pi - upper[-2:0:-1]])  # A.3: [theta, mirrored], the repeats dropped
    r = superball_radius(phi, chi, radius)
    r[np.isclose(np.abs(np.cos(phi)), 1.0)] = radius  # on the x axis exactly (eq. 2.1)
    polygon = np.column_stack([r * np.cos(phi), r * np.sin(phi)])
    params = {"chi": float(chi), "radius": float(radius), "num_segs": int(num_segs)}
    return solid_from_polygon("superball", polygon, radius, params, 2, np.max(r))  # 2: the same after half a turn


#: Section 2.2.1's four statements: (omega end, quantity) -> the thesis' chi.
SUPERBALL_STATEMENTS = {
    ("high", "min_velocity_chi"): 1.1,
    ("high", "max_power_chi"): 0.7,
    ("low", "min_velocity_chi"): 0.3,
    ("low", "max_power_chi"): 0.9,
}


def superball_statements(ds: xr.Dataset, mode: str = "thesis", tolerance: float = 0.1 + 1e-9) -> dict:
    """Chi of minimum v and maximum P at the lowest and highest omega of ``ds`` (dims x = chi, omega).

    Returns {(end, quantity): chi} and "holding": how many of :data:`SUPERBALL_STATEMENTS` hold within
    ``tolerance`` (one chi step of the thesis' grid).
    """
    prefix = "thesis_" if mode == "thesis" else ""
    v_chi = extremum_coordinate(ds[f"{prefix}v_avg"], "x", "min")
    p_chi = extremum_coordinate(ds[f"{prefix}power_avg"], "x", "max")
    out = {}
    for end, j in (("low", 0), ("high", -1)):
        out[(end, "min_velocity_chi")] = float(v_chi.isel(omega=j))
        out[(end, "max_power_chi")] = float(p_chi.isel(omega=j))
    out["holding"] = sum(abs(out[k] - ref) <= tolerance for k, ref in SUPERBALL_STATEMENTS.items())
    return out


def superball_reading(
    chis,
    omegas,
    radius: float,
    mass: float,
    tread_width: float,
    num_segs: int | None = None,
    n_segments: int = 200,
    solver: SolverSettings = SolverSettings(),
    medium: Medium = GENERIC_SAND,
    gravity: float = EARTH_GRAVITY,
    threads: int = 1,
) -> xr.Dataset:
    """A (chi, omega) grid of superballs under one reading: A.3's polygon when ``num_segs`` is given, else ours."""

    def geometry(chi):
        return a3_superball(chi, radius, num_segs) if num_segs else superball(chi, radius, n_segments)

    return _sweep_grid(
        geometry,
        chis,
        omegas,
        lambda w: Conditions(omega=w, mass=mass, width=tread_width, gravity=gravity, medium=medium),
        solver,
        threads,
    )


def degrees(value):
    """rad -> deg for table values."""
    return float(value) / DEG


# ---------------------------------------------------------------------------------------------
# The readings tables the studies write (hypotheses 1-4; the superball readings are in docs/studies.md)
# ---------------------------------------------------------------------------------------------

#: |ours - thesis| within which a reading reproduces a number (the scorecard's tolerances).
FRACTION_TOLERANCE = 0.05


def reading_row(hypothesis: str, quantity: str, reading: str, ours: float, thesis: float, tolerance: float) -> dict:
    """One row of a readings table: the number a reading gives beside the thesis' and whether it agrees."""
    diff = float(ours) - float(thesis)
    return {
        "hypothesis": hypothesis,
        "quantity": quantity,
        "reading": reading,
        "ours": float(ours),
        "thesis": float(thesis),
        "difference": diff,
        "tolerance": float(tolerance),
        "agrees": "yes" if math.isfinite(diff) and abs(diff) <= tolerance + 1e-12 else "no",
    }


def pulled_reading_rows(curves: xr.Dataset, pulled: xr.Dataset, medium: Medium) -> list[dict]:
    """Hypotheses 1-3 on sections 2.4.1-2.4.2, from the study's datasets plus a few pulled-tread optima (seconds).

    ``curves``/``pulled``: :func:`rftcore.analysis.variational.triangle_pulled_datasets`' "optimum_curve" and
    "pulled" (its width, height, tread width, segment count and gravity are reused), made in ``medium``.
    """
    gravity = float(pulled.attrs["gravity"])
    height, width = float(pulled.attrs["height"]), float(pulled.attrs["width"])
    common = dict(
        height=height,
        tread_width=float(pulled.attrs["tread_width"]),
        medium=medium,
        gravity=gravity,
        segments_per_bar=int(pulled.attrs["segments_per_bar"]),
    )
    tri, vertex = thesis.PULLED_TRIANGLE_OPTIMUM_FRACTION, thesis.VARIATIONAL_VERTEX_FRACTION
    tol = FRACTION_TOLERANCE
    best = float(pulled.attrs["optimum_vertex_depth_fraction"])
    el_vertex = float(curves.attrs["vertex_depth_fraction_euler_lagrange_dz"])
    rows = [
        reading_row("1", "2.4.2 pulled triangle best depth / H", "as now (from the axle)", best, tri, tol),
        reading_row("1", "2.4.2 pulled triangle best depth / H", "from the far end", 1 - best, tri, tol),
        reading_row("1", "2.4.1 vertex depth / H (dz)", "as now (from the axle)", el_vertex, vertex, tol),
        reading_row("1", "2.4.1 vertex depth / H (dz)", "from the far end", 1 - el_vertex, vertex, tol),
    ]
    for hyp, reading, bar, sign, convention in (
        ("2", "third bar: closing (tip to axle)", "closing", 1, "geometric"),
        ("2", "third bar: strut (axle line to vertex)", "strut", 1, "geometric"),
        ("3", "vertex leading (into the motion)", "none", -1, "geometric"),
        ("3", "eq. 2.20 as printed", "none", 1, "printed"),
        ("3", "eq. 2.20 as printed, vertex leading", "none", -1, "printed"),
        ("2+3", "printed, vertex leading, strut", "strut", -1, "printed"),
    ):
        f, _ = pulled_tread_optimum(width=sign * width, third_bar=bar, beta_convention=convention, **common)
        rows.append(reading_row(hyp, "2.4.2 pulled triangle best depth / H", reading, f, tri, tol))
    printed = euler_lagrange_curve(height, 1.0, "dz", None, medium, gravity, beta_convention="printed")
    rows.append(
        reading_row(
            "3", "2.4.1 vertex depth / H (dz)", "eq. 2.20 as printed", printed.vertex_depth_fraction, vertex, tol
        )
    )
    rows.append(
        reading_row(
            "3",
            "2.4.1 width / H (dz)",
            "eq. 2.20 as printed",
            printed.width_fraction,
            thesis.VARIATIONAL_WIDTH_FRACTION,
            tol,
        )
    )
    return rows


def triangle_wheel_reading_rows(cube: xr.Dataset, threads: int = 1) -> list[dict]:
    """Hypotheses 1-3 and 6 on section 2.4.3 from the study's cube: far-end depths, a closing bar, the vertex
    leading, the width :data:`WHEEL_WIDTH_READING_FRACTION` H.

    The variants are swept on the cube's own grid, fixed values, medium and solver settings, in thesis mode
    (:func:`triangle_wheel_optima`; seconds).
    """
    spec = cube_spec(cube)
    solver, medium, gravity, fixed = spec.solver, media.medium(spec.medium), spec.gravity, spec.fixed
    height = float(cube["height"])
    x = "vertex_depth_fraction"
    v_depth = height * float(extremum_coordinate(cube["thesis_v_avg"], x, "min").mean("omega"))
    p_depth = height * float(extremum_coordinate(cube["thesis_power_avg"], x, "max").mean("omega"))
    step = height * float(np.diff(cube[x].values[:2])[0]) if cube.sizes[x] > 1 else math.nan
    tv, tp = thesis.TRIANGLE_WHEEL_MIN_VELOCITY_DEPTH, thesis.TRIANGLE_WHEEL_MAX_POWER_DEPTH
    qv, qp = "2.4.3 depth of minimum velocity (m)", "2.4.3 depth of maximum power (m)"
    rows = [
        reading_row("1", qv, "as now (from the axle)", v_depth, tv, step),
        reading_row("1", qp, "as now (from the axle)", p_depth, tp, step),
        reading_row("1", qv, "from the far end", height - v_depth, tv, step),
        reading_row("1", qp, "from the far end", height - p_depth, tp, step),
    ]
    width = float(fixed["width"])
    for hyp, variant, w, label in (
        ("2", "closing bar", width, "closing bar"),
        ("3", "vertex leading", width, "vertex leading"),
        (
            "6",
            "two bars",
            WHEEL_WIDTH_READING_FRACTION * height,
            f"width {WHEEL_WIDTH_READING_FRACTION:g} H (not stated)",
        ),
    ):
        found = triangle_wheel_optima(
            variant,
            cube[x].values,
            cube["omega"].values,
            height=height,
            width=w,
            mass=float(cube["mass"]),
            tread_width=float(fixed["tread_width"]),
            segments_per_bar=int(fixed["segments_per_bar"]),
            solver=solver,
            medium=medium,
            gravity=gravity,
            threads=threads,
        )
        rows.append(reading_row(hyp, qv, label, found["min_velocity_depth_m"], tv, step))
        rows.append(reading_row(hyp, qp, label, found["max_power_depth_m"], tp, step))
    return rows


def tangency_reading_rows(cube: xr.Dataset, threshold: float, mode: str = "thesis") -> list[dict]:
    """Hypothesis 4: the mean bend angle (< 180 deg) of the dots of the literal MATLAB procedure, beside ours.

    The absolute threshold marks as many points as our normalised test does with ``threshold``, and also a
    half and twice as many.
    """
    v_name, p_name = MODE_VARIABLES[mode]
    sine = tangency_sine(cube[v_name], cube[p_name], "bend_angle", "omega")
    ours, _ = tangency_points(sine, "bend_angle", threshold)
    step = float(np.max(np.diff(cube["bend_angle"].values))) / DEG
    q = "2.1.1 tangency optima, mean of the dots below 180 deg (deg)"
    below = ours[ours < math.pi]
    rows = [
        reading_row(
            "4",
            q,
            f"ours: normalised, |sin| < {threshold:g} ({below.size} dots)",
            np.mean(below) / DEG if below.size else math.nan,
            thesis.FOUR_SPOKE_TANGENCY_DEG,
            step,
        )
    ]
    cross = matlab_cross_product(cube[v_name], cube[p_name], "bend_angle", "omega")
    for factor in (0.5, 1.0, 2.0):
        tx, _, _ = matlab_tangency_points(cross, max(1, round(factor * ours.size)))
        low = tx[tx < math.pi]
        rows.append(
            reading_row(
                "4",
                q,
                f"MATLAB gradient per cell, unnormalised, {tx.size} dots ({low.size} below 180)",
                np.mean(low) / DEG if low.size else math.nan,
                thesis.FOUR_SPOKE_TANGENCY_DEG,
                step,
            )
        )
    return rows


#: Section 2.2.1 readings (hypothesis 5): name -> superball_reading arguments and the averaging crossings.
SUPERBALL_READINGS = {
    "ours (R 0.25 m, 68 kg, D 0.01 m, 200 edges, crossings 3-6)": dict(radius=0.25, mass=68.0, tread_width=0.01),
    "ours, averaged over crossings 4-24 (A.3)": dict(radius=0.25, mass=68.0, tread_width=0.01, crossings=(4, 24)),
    "ours, A.3's hexagon (NumSegs = 4)": dict(radius=0.25, mass=68.0, tread_width=0.01, num_segs=4),
    "A.3 as printed: R 1 m, 1000 kg, D 15 m, hexagon, crossings 4-24": dict(
        radius=1.0, mass=1000.0, tread_width=15.0, num_segs=4, crossings=(4, 24)
    ),
    "A.3's R, mass, D, with 200 edges, crossings 4-24": dict(
        radius=1.0, mass=1000.0, tread_width=15.0, crossings=(4, 24)
    ),
    "A.3's R, mass, D = 0.15 m, 200 edges, crossings 4-24": dict(
        radius=1.0, mass=1000.0, tread_width=0.15, crossings=(4, 24)
    ),
}


def superball_reading_rows(
    names=None, chis=None, omegas=(3.0, 7.4), contact_smoothing: float = 1e-4, threads: int = 1
) -> list[dict]:
    """The four statements of section 2.2.1 under each of :data:`SUPERBALL_READINGS` (minutes for all six).

    Chi grid 0.3:0.1:3.0 and the default study's end omegas (3 and 7.4 rad/s); the rest of the solver as the
    superball study's (settled window of 8 turns, the thesis window beside it, contact ramp 1e-4 m/s).
    """
    chis = np.round(np.arange(0.3, 3.0 + 1e-9, 0.1), 6) if chis is None else np.asarray(chis, float)
    rows = []
    for name in names or SUPERBALL_READINGS:
        args = dict(SUPERBALL_READINGS[name])
        solver = SolverSettings(
            averaging="exact", crossings=args.pop("crossings", (3, 6)), contact_smoothing=contact_smoothing
        )
        ds = superball_reading(chis, np.asarray(omegas, float), solver=solver, threads=threads, **args)
        found = superball_statements(ds)
        row = {"reading": name}
        for end, quantity in SUPERBALL_STATEMENTS:
            row[f"{end} omega {quantity}"] = found[(end, quantity)]
        row["statements_holding"] = found["holding"]
        row["points_without_thesis_window"] = int(np.isnan(ds["thesis_v_avg"]).sum())
        row["points"] = int(ds["thesis_v_avg"].size)
        rows.append(row)
    return rows
