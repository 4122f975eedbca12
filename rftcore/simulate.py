"""Python API: validate inputs, pack them for the kernels, unpack results.

:func:`simulate` runs one wheel at one condition; :func:`sweep` runs many in
one batched kernel call, on threads.  Inputs are SI (rad, rad/s, m, kg, N);
degrees appear only in the CLI and config layers.
"""

from __future__ import annotations

import math
import sys
import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field
from typing import Sequence

import numpy as np

from rftcore import engine
from rftcore.forces import (N_PARAMS, P_DIRECTION_SMOOTHING, P_DRAWBAR, P_GRAVITY, P_MASS, P_OMEGA, P_SMOOTHING,
                            P_SPRING_MASS, P_WIDTH)
from rftcore.geometry import WheelGeometry
from rftcore.integrator import (N_SOLVER, S_ATOL, S_MAX_STEP, S_MAX_STEPS, S_REFINE, S_RTOL, S_STOP_AFTER, S_T_END,
                                S_Z_FLOOR)
from rftcore.media import EARTH_GRAVITY, GENERIC_SAND, Medium
from rftcore.status import Status
from rftcore.steady import MODE_EXACT, MODE_THESIS

AVERAGING_MODES = {"thesis": MODE_THESIS, "exact": MODE_EXACT}


def _finite(name, value, low=None, high=None, low_open=False, high_open=False, unit=""):
    """Raise ValueError naming ``name`` unless value is a finite number in the range."""
    ok = isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, bool) and math.isfinite(value)
    if ok and low is not None:
        ok = value > low if low_open else value >= low
    if ok and high is not None:
        ok = value < high if high_open else value <= high
    if not ok:
        lo = "-inf" if low is None else f"{low}"
        hi = "inf" if high is None else f"{high}"
        rng = f"{'(' if low_open or low is None else '['}{lo}, {hi}{')' if high_open or high is None else ']'}"
        raise ValueError(f"{name} = {value!r}{(' ' + unit) if unit else ''}: must be a finite number in {rng}")


@dataclass(frozen=True)
class Conditions:
    """Operating conditions of one wheel (SI).

    ``omega`` is positive clockwise (the wheel drives to +x).  ``drawbar`` is
    a constant force opposing +x motion (eq. 1.16).  ``spring_mass`` is the
    rig spring of A.1/A.2 (Fspring, in kg): it lifts ``spring_mass * g`` off
    the wheel without changing its inertia.
    """

    omega: float
    mass: float
    width: float
    gravity: float = EARTH_GRAVITY
    drawbar: float = 0.0
    spring_mass: float = 0.0
    medium: Medium = GENERIC_SAND
    initial_axle_height: float = 0.0  # A.1: the axle starts at the sand surface, at rest

    def validate(self):
        _finite("omega", self.omega, 0.0, low_open=True, unit="rad/s")
        _finite("mass", self.mass, 0.0, low_open=True, unit="kg")
        _finite("width", self.width, 0.0, low_open=True, unit="m")
        _finite("gravity", self.gravity, 0.0, low_open=True, unit="m/s^2")
        _finite("drawbar", self.drawbar, unit="N")
        _finite("spring_mass", self.spring_mass, 0.0, unit="kg")
        if self.spring_mass >= self.mass:  # the sand must carry a positive load
            raise ValueError(f"spring_mass = {self.spring_mass!r} kg: must be < mass = {self.mass!r} kg")
        _finite("initial_axle_height", self.initial_axle_height, unit="m")
        if not isinstance(self.medium, Medium):
            raise ValueError(f"medium = {self.medium!r}: must be a rftcore.Medium")
        return self


@dataclass(frozen=True)
class SolverSettings:
    """Integration and averaging settings.

    ``duration`` None means two full turns (4 pi / omega; A.1 runs 25 s at
    27 deg/s, 1.9 turns) in thesis mode and ``exact_turns`` turns in exact
    mode.  ``max_step`` None is MATLAB's 0.1 * duration.  ``sink_limit`` None
    is 10 outer radii below the surface.
    """

    averaging: str = "thesis"
    crossings: tuple = (3, 6)  # A.1: startavg = 3, endavg = 6
    periods: int = 4  # exact mode: marker intervals per window (a full turn of a four-fold wheel)
    steady_rtol: float = 1e-3
    rtol: float = 1e-4  # A.1
    atol: float = 1e-7  # A.1
    duration: float | None = None
    exact_turns: float = 8.0
    max_step: float | None = None
    refine: int = 4  # MATLAB ode45 default
    max_steps: int = 2_000_000
    sink_limit: float | None = None
    contact_smoothing: float = 0.0  # m/s; 0 is the thesis' step rule for solid wheels
    direction_smoothing: float = 0.0  # m/s; gamma from v / sqrt(|v|^2 + this^2); 0 is the thesis
    marker_capacity: int = 4096

    def validate(self):
        if self.averaging not in AVERAGING_MODES:
            raise ValueError(f"averaging = {self.averaging!r}: must be one of {sorted(AVERAGING_MODES)}")
        u, v = self.crossings if len(self.crossings) == 2 else (None, None)
        if not (isinstance(u, (int, np.integer)) and isinstance(v, (int, np.integer)) and 1 <= u < v):
            raise ValueError(f"crossings = {self.crossings!r}: must be two integers U, V with 1 <= U < V")
        if v > self.marker_capacity:
            raise ValueError(f"crossings = {self.crossings!r}: V must be <= marker_capacity = {self.marker_capacity}")
        if not (isinstance(self.periods, (int, np.integer)) and 1 <= self.periods and 2 * self.periods + 1 <= self.marker_capacity):
            raise ValueError(f"periods = {self.periods!r}: must be an integer in [1, (marker_capacity - 1) / 2]")
        _finite("steady_rtol", self.steady_rtol, 0.0, 1.0, low_open=True, high_open=True)
        _finite("rtol", self.rtol, 0.0, 1.0, low_open=True, high_open=True)
        _finite("atol", self.atol, 0.0, low_open=True)
        if self.duration is not None:
            _finite("duration", self.duration, 0.0, low_open=True, unit="s")
        _finite("exact_turns", self.exact_turns, 0.0, low_open=True)
        if self.max_step is not None:
            _finite("max_step", self.max_step, 0.0, low_open=True, unit="s")
        if not (isinstance(self.refine, (int, np.integer)) and self.refine >= 1):
            raise ValueError(f"refine = {self.refine!r}: must be an integer >= 1")
        if not (isinstance(self.max_steps, (int, np.integer)) and self.max_steps >= 1):
            raise ValueError(f"max_steps = {self.max_steps!r}: must be an integer >= 1")
        if self.sink_limit is not None:
            _finite("sink_limit", self.sink_limit, 0.0, low_open=True, unit="m")
        _finite("contact_smoothing", self.contact_smoothing, 0.0, unit="m/s")
        _finite("direction_smoothing", self.direction_smoothing, 0.0, unit="m/s")
        if not (isinstance(self.marker_capacity, (int, np.integer)) and self.marker_capacity >= 3):
            raise ValueError(f"marker_capacity = {self.marker_capacity!r}: must be an integer >= 3")
        return self

    def resolved_duration(self, omega: float) -> float:
        if self.duration is not None:
            return float(self.duration)
        turns = 2.0 if self.averaging == "thesis" else self.exact_turns
        return turns * 2.0 * math.pi / omega


@dataclass
class Result:
    """Steady-state outputs of one simulated point (NaN where the status is not OK)."""

    status: Status
    v_avg: float  # m/s, mean forward axle speed
    power_avg: float  # W, mean power dissipated (omega * torque)
    slip: float  # 1 - v_avg / (omega * outer_radius)
    cost_of_transport: float  # P / (load * v); NaN where v_avg <= 0
    axle_height_avg: float  # m, mean axle height above the surface
    sinkage_avg: float  # m, mean depth of the lowest body point
    v_spread: float  # m/s, max - min of single-interval averages in the window
    power_spread: float  # W
    v_drift: float  # m/s, exact mode: last window minus the one before
    power_drift: float  # W
    n_markers: int  # upward v_z crossings found
    t_first: float  # s, window start
    t_last: float  # s, window end
    n_steps: int
    n_rhs: int
    t_reached: float
    thesis_status: int  # the thesis' crossing window (eqs. 1.21-1.22), taken from the same run
    thesis_v_avg: float
    thesis_power_avg: float
    averaging: str
    trajectory: object = field(default=None, repr=False)  # xarray.Dataset when requested

    def to_dict(self) -> dict:
        d = {k: v for k, v in asdict(self).items() if k != "trajectory"}
        d["status"] = self.status.name.lower()
        d["status_code"] = int(self.status)
        return d


def _pack(geometries: Sequence[WheelGeometry], conditions: Sequence[Conditions], solver: SolverSettings):
    """Kernel input arrays for paired geometries and conditions."""
    n = len(conditions)
    counts = np.array([g.n_segments for g in geometries], dtype=np.int64)
    seg_offset = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts, out=seg_offset[1:])
    cat = lambda attr: np.ascontiguousarray(np.concatenate([getattr(g, attr) for g in geometries]), dtype=np.float64)
    vertices = [g.vertices for g in geometries]
    body_offset = np.zeros(n + 1, dtype=np.int64)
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
        params[i, [P_OMEGA, P_MASS, P_GRAVITY, P_WIDTH, P_DRAWBAR, P_SPRING_MASS, P_SMOOTHING, P_DIRECTION_SMOOTHING]] = (
            c.omega, c.mass, c.gravity, c.width, c.drawbar, c.spring_mass, solver.contact_smoothing, solver.direction_smoothing)
        coeffs[i] = c.medium.kernel_coefficients(c.gravity)
        duration = solver.resolved_duration(c.omega)
        sink = solver.sink_limit if solver.sink_limit is not None else 10.0 * g.outer_radius
        solver_rows[i, [S_T_END, S_RTOL, S_ATOL, S_MAX_STEP, S_REFINE, S_MAX_STEPS, S_Z_FLOOR, S_STOP_AFTER]] = (
            duration, solver.rtol, solver.atol, solver.max_step or 0.0, solver.refine, solver.max_steps, -sink, 0)
        y0[i, 3] = c.initial_axle_height
        v_floor[i] = 1e-3 * c.omega * g.outer_radius
        p_floor[i] = 1e-3 * c.omega * c.mass * c.gravity * g.outer_radius
    ones = np.ones(n, dtype=np.int64)
    return dict(
        y0=y0, solver=solver_rows,
        mode=ones * AVERAGING_MODES[solver.averaging],
        first=ones * solver.crossings[0], last=ones * solver.crossings[1], periods=ones * solver.periods,
        steady_rtol=np.full(n, solver.steady_rtol), v_floor=v_floor, p_floor=p_floor,
        body_offset=body_offset, body_x=np.ascontiguousarray(body[:, 0]), body_z=np.ascontiguousarray(body[:, 1]),
        seg_offset=seg_offset, seg_x=cat("x"), seg_z=cat("z"),
        seg_cos2b=np.cos(2.0 * beta), seg_sin2b=np.sin(2.0 * beta), seg_len=cat("length"),
        seg_nx=cat("normal_x"), seg_nz=cat("normal_z"),
        solid=np.array([g.solid for g in geometries], dtype=np.bool_),
        params=params, coeffs=coeffs, marker_capacity=solver.marker_capacity,
    )


def _derived(out: np.ndarray, geometries, conditions):
    """slip and cost of transport from the kernel rows."""
    omega = np.array([c.omega for c in conditions])
    radius = np.array([g.outer_radius for g in geometries])
    load = np.array([(c.mass - c.spring_mass) * c.gravity for c in conditions])
    v = out[:, engine.O_V_AVG]
    p = out[:, engine.O_POWER_AVG]
    slip = 1.0 - v / (omega * radius)
    with np.errstate(divide="ignore", invalid="ignore"):
        cot = np.where(v > 0, p / (load * v), np.nan)
    return slip, cot


def _broadcast(geometry, conditions):
    geoms = [geometry] if isinstance(geometry, WheelGeometry) else list(geometry)
    conds = [conditions] if isinstance(conditions, Conditions) else list(conditions)
    if len(geoms) == 1 and len(conds) > 1:
        geoms = geoms * len(conds)
    if len(conds) == 1 and len(geoms) > 1:
        conds = conds * len(geoms)
    if len(geoms) != len(conds):
        raise ValueError(f"{len(geoms)} geometries and {len(conds)} conditions: give one of each per point, or one to share")
    for c in conds:
        c.validate()
    for g in geoms:
        if not isinstance(g, WheelGeometry):
            raise ValueError(f"geometry = {g!r}: must be a rftcore.WheelGeometry")
    return geoms, conds


SWEEP_FIELDS = ("status", "v_avg", "power_avg", "slip", "cost_of_transport", "axle_height_avg", "sinkage_avg",
                "v_spread", "power_spread", "v_drift", "power_drift", "n_markers", "t_first", "t_last",
                "n_steps", "n_rhs", "t_reached", "thesis_status", "thesis_v_avg", "thesis_power_avg")
_COLUMNS = {
    "status": engine.O_STATUS, "v_avg": engine.O_V_AVG, "power_avg": engine.O_POWER_AVG,
    "axle_height_avg": engine.O_AXLE_Z, "sinkage_avg": engine.O_SINKAGE, "v_spread": engine.O_V_SPREAD,
    "power_spread": engine.O_POWER_SPREAD, "v_drift": engine.O_V_DRIFT, "power_drift": engine.O_POWER_DRIFT,
    "n_markers": engine.O_N_MARKERS, "t_first": engine.O_T_FIRST, "t_last": engine.O_T_LAST,
    "n_steps": engine.O_N_STEPS, "n_rhs": engine.O_N_RHS, "t_reached": engine.O_T_REACHED,
    "thesis_status": engine.O_THESIS_STATUS, "thesis_v_avg": engine.O_THESIS_V, "thesis_power_avg": engine.O_THESIS_POWER,
}
_INTEGER_FIELDS = {"status", "n_markers", "n_steps", "n_rhs", "thesis_status"}


def sweep(geometries, conditions, solver: SolverSettings = SolverSettings(), threads: int = 1,
          progress: bool = False, chunk: int | None = None) -> dict:
    """Simulate paired (geometry, conditions) points; returns {field: array} (see ``SWEEP_FIELDS``).

    Points run on ``threads`` threads in chunks; each point's numbers do not
    depend on the thread count.  ``progress`` prints a counter to stderr.
    """
    solver.validate()
    if not (isinstance(threads, (int, np.integer)) and threads >= 1):
        raise ValueError(f"threads = {threads!r}: must be an integer >= 1")
    geoms, conds = _broadcast(geometries, conditions)
    n = len(conds)
    args = _pack(geoms, conds, solver)
    out = np.full((n, engine.N_OUT), np.nan)
    chunk = chunk or max(1, min(16, math.ceil(n / (4 * threads))))
    starts = list(range(0, n, chunk))
    done = [0]
    lock = threading.Lock()

    def work(start):
        stop = min(n, start + chunk)
        engine.run_points(start, stop, out=out, **args)
        if progress:
            with lock:
                done[0] += stop - start
                print(f"\rrftcore: {done[0]}/{n} points", end="" if done[0] < n else "\n", file=sys.stderr, flush=True)

    if threads == 1 or len(starts) == 1:
        for s in starts:
            work(s)
    else:
        with ThreadPoolExecutor(max_workers=threads) as pool:
            list(pool.map(work, starts))
    result = {}
    for name, col in _COLUMNS.items():
        result[name] = out[:, col].astype(np.int64) if name in _INTEGER_FIELDS else out[:, col].copy()
    result["slip"], result["cost_of_transport"] = _derived(out, geoms, conds)
    return {k: result[k] for k in SWEEP_FIELDS}


def simulate(geometry: WheelGeometry, conditions: Conditions, solver: SolverSettings = SolverSettings(),
             trajectory: bool = False) -> Result:
    """Simulate one wheel at one condition; with ``trajectory`` attach the path as an xarray Dataset."""
    row = sweep(geometry, conditions, solver)
    fields = {k: (row[k][0].item()) for k in SWEEP_FIELDS}
    fields["status"] = Status(fields["status"])
    result = Result(averaging=solver.averaging, **fields)
    if trajectory:
        from rftcore.trajectory import trajectory_dataset

        result.trajectory = trajectory_dataset(geometry, conditions, solver, result)
    return result
