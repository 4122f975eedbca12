"""Packing of validated inputs into the kernels' arrays, and unpacking of their result rows."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from rftcore.api.settings import AVERAGING_MODES, Conditions, SolverSettings
from rftcore.kernels import layout
from rftcore.kernels.layout import (
    N_PARAMS,
    N_SOLVER,
    P_DIRECTION_SMOOTHING,
    P_DRAWBAR,
    P_DRFT_INERTIA,
    P_DRFT_RADIUS,
    P_DRFT_SURFACE_DROP,
    P_GRAVITY,
    P_MASS,
    P_OMEGA,
    P_SMOOTHING,
    P_SPRING_MASS,
    P_WIDTH,
    S_ATOL,
    S_MAX_STEP,
    S_MAX_STEPS,
    S_MIN_PERIOD,
    S_REFINE,
    S_RTOL,
    S_RUN_T_END,
    S_STOP_AFTER,
    S_STOP_EARLY,
    S_T_END,
    S_THESIS_T_END,
    S_TRANSIENT_RTOL,
    S_V_LIMIT,
    S_Z_FLOOR,
)
from rftcore.model.geometry import WheelGeometry


def min_period(geometry: WheelGeometry, omega: float, fraction: float) -> float:
    """Shortest interval (s) between period markers: ``fraction`` of the rotational period 2 pi / (omega n_sym).

    inf for a wheel with no rotational period (``symmetry`` 0: every crossing is contact chatter), 0 (keep all)
    where the symmetry is unknown (None).
    """
    if geometry.symmetry is None:
        return 0.0
    if geometry.symmetry == 0:
        return np.inf
    return fraction * 2.0 * np.pi / (omega * geometry.symmetry)


def steady_floors(outer_radius: float, conditions: Conditions) -> tuple[float, float]:
    """The absolute floors (m/s, W) of the steady-state test: |drift| <= steady_rtol (|v| + v_floor), and P alike;
    1e-3 of the rim speed omega R_out and of m g omega R_out, so that a wheel at rest is tested on a sensible scale."""
    c = conditions  # the products in this order: the engine's early stop reads them bit for bit
    return 1e-3 * c.omega * outer_radius, 1e-3 * c.omega * c.mass * c.gravity * outer_radius


def runaway_speed(geometry: WheelGeometry, conditions: Conditions, solver: SolverSettings) -> float:
    """Axle speed (m/s) that ends a run as RUNAWAY: 10 omega R_out + 10 sqrt(g R_out) unless set (``geometry``:
    anything with an ``outer_radius``, a 3D mesh too)."""
    if solver.runaway_speed is not None:
        return float(solver.runaway_speed)
    r = geometry.outer_radius
    return 10.0 * conditions.omega * r + 10.0 * np.sqrt(conditions.gravity * r)


def pack(geometries: Sequence[WheelGeometry], conditions: Sequence[Conditions], solver: SolverSettings):
    """Kernel input arrays for paired geometries and conditions.

    The keys are the keyword arguments of :func:`rftcore.kernels.batch.run_points`.
    """
    n = len(conditions)
    # Points that share a geometry object (a sweep's points at several conditions) share its packed arrays.
    unique, geometry_index, seen = [], np.empty(n, dtype=np.int64), {}
    for i, g in enumerate(geometries):
        if id(g) not in seen:
            seen[id(g)] = len(unique)
            unique.append(g)
        geometry_index[i] = seen[id(g)]
    counts = np.array([g.n_segments for g in unique], dtype=np.int64)
    seg_offset = np.zeros(len(unique) + 1, dtype=np.int64)
    np.cumsum(counts, out=seg_offset[1:])
    cat = lambda attr: np.ascontiguousarray(np.concatenate([getattr(g, attr) for g in unique]), dtype=np.float64)
    vertices = [g.vertices for g in unique]
    body_offset = np.zeros(len(unique) + 1, dtype=np.int64)
    np.cumsum([v.shape[0] for v in vertices], out=body_offset[1:])
    body = np.ascontiguousarray(np.concatenate(vertices), dtype=np.float64)
    beta = cat("beta")
    params = np.zeros((n, N_PARAMS))
    coeffs = np.zeros((n, 24))
    solver_rows = np.zeros((n, N_SOLVER))
    y0 = np.zeros((n, 5))
    v_floor = np.zeros(n)
    p_floor = np.zeros(n)
    for i, (g, c) in enumerate(zip(geometries, conditions)):
        params[
            i, [P_OMEGA, P_MASS, P_GRAVITY, P_WIDTH, P_DRAWBAR, P_SPRING_MASS, P_SMOOTHING, P_DIRECTION_SMOOTHING]
        ] = (
            c.omega,
            c.mass,
            c.gravity,
            c.width,
            c.drawbar,
            c.spring_mass,
            solver.contact_smoothing,
            solver.direction_smoothing,
        )
        params[i, [P_DRFT_INERTIA, P_DRFT_SURFACE_DROP, P_DRFT_RADIUS]] = (
            c.drft_inertia(),
            c.drft_surface_drop,
            g.outer_radius,
        )
        coeffs[i] = c.medium.kernel_coefficients(c.gravity)
        duration = solver.resolved_duration(c.omega)
        sink = solver.sink_limit if solver.sink_limit is not None else 10.0 * g.outer_radius
        solver_rows[i, [S_T_END, S_RTOL, S_ATOL, S_MAX_STEP, S_REFINE, S_MAX_STEPS, S_Z_FLOOR, S_STOP_AFTER]] = (
            duration,
            solver.rtol,
            solver.atol,
            solver.resolved_max_step(c.omega),
            solver.refine,
            solver.max_steps,
            -sink,
            0,
        )
        # batch.run_points goes on to run_duration (a trajectory keeps the mode's own duration)
        solver_rows[i, [S_MIN_PERIOD, S_V_LIMIT, S_THESIS_T_END, S_TRANSIENT_RTOL, S_RUN_T_END]] = (
            min_period(g, c.omega, solver.min_period_fraction),
            runaway_speed(g, c, solver),
            duration if solver.averaging == "thesis" else 0.0,
            solver.transient_rtol,
            solver.run_duration(c.omega),
        )
        solver_rows[i, S_STOP_EARLY] = 1.0 if solver.stop_early else 0.0  # batch.run_points only
        y0[i, 3] = c.initial_axle_height
        v_floor[i], p_floor[i] = steady_floors(g.outer_radius, c)
    ones = np.ones(n, dtype=np.int64)
    return dict(
        y0=y0,
        solver_rows=solver_rows,
        mode=ones * AVERAGING_MODES[solver.averaging],
        first=ones * solver.crossings[0],
        last=ones * solver.crossings[1],
        periods=ones * solver.periods,
        steady_rtol=np.full(n, solver.steady_rtol),
        v_floor=v_floor,
        p_floor=p_floor,
        geometry_index=geometry_index,
        body_offset=body_offset,
        body_x=np.ascontiguousarray(body[:, 0]),
        body_z=np.ascontiguousarray(body[:, 1]),
        seg_offset=seg_offset,
        seg_x=cat("x"),
        seg_z=cat("z"),
        seg_cos2b=np.cos(2.0 * beta),
        seg_sin2b=np.sin(2.0 * beta),
        seg_len=cat("length"),
        seg_nx=cat("normal_x"),
        seg_nz=cat("normal_z"),
        solid=np.array([g.solid for g in unique], dtype=np.bool_),
        params=params,
        coeffs=coeffs,
        marker_capacity=solver.marker_capacity,
    )


SWEEP_FIELDS = (
    "status",
    "v_avg",
    "power_avg",
    "slip",
    "cost_of_transport",
    "axle_height_avg",
    "sinkage_avg",
    "v_spread",
    "power_spread",
    "v_drift",
    "power_drift",
    "n_markers",
    "t_first",
    "t_last",
    "n_steps",
    "n_rhs",
    "t_reached",
    "thesis_status",
    "thesis_v_avg",
    "thesis_power_avg",
)
COLUMNS = {
    "status": layout.O_STATUS,
    "v_avg": layout.O_V_AVG,
    "power_avg": layout.O_POWER_AVG,
    "axle_height_avg": layout.O_AXLE_Z,
    "sinkage_avg": layout.O_SINKAGE,
    "v_spread": layout.O_V_SPREAD,
    "power_spread": layout.O_POWER_SPREAD,
    "v_drift": layout.O_V_DRIFT,
    "power_drift": layout.O_POWER_DRIFT,
    "n_markers": layout.O_N_MARKERS,
    "t_first": layout.O_T_FIRST,
    "t_last": layout.O_T_LAST,
    "n_steps": layout.O_N_STEPS,
    "n_rhs": layout.O_N_RHS,
    "t_reached": layout.O_T_REACHED,
    "thesis_status": layout.O_THESIS_STATUS,
    "thesis_v_avg": layout.O_THESIS_V,
    "thesis_power_avg": layout.O_THESIS_POWER,
}
INTEGER_FIELDS = {"status", "n_markers", "n_steps", "n_rhs", "thesis_status"}


def cost_of_transport(power, v_avg, conditions):
    """P / (load v), the load (m - spring mass) g of each of ``conditions``; NaN where v_avg <= 0."""
    load = np.array([(c.mass - c.spring_mass) * c.gravity for c in conditions])
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(v_avg > 0, power / (load * v_avg), np.nan)


def derived(out: np.ndarray, geometries, conditions):
    """slip and cost of transport from the kernel rows."""
    omega = np.array([c.omega for c in conditions])
    radius = np.array([g.outer_radius for g in geometries])
    v = out[:, layout.O_V_AVG]
    slip = 1.0 - v / (omega * radius)
    return slip, cost_of_transport(out[:, layout.O_POWER_AVG], v, conditions)
