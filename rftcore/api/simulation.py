"""Python API: validate inputs, pack them for the kernels, unpack results.

:func:`simulate` runs one wheel at one condition; :func:`sweep` runs many in
one batched kernel call, on threads (a dict of arrays, or with ``as_dataset`` an
xarray Dataset over ``point`` whose variables carry ``units`` and ``long_name``
from :data:`FIELD_ATTRS`).  Inputs are SI (rad, rad/s, m, kg, N); degrees
appear only in the CLI and config layers.  An argument of the wrong type raises
TypeError naming it and the type expected.
"""

from __future__ import annotations

import math
import reprlib
import sys
import threading
import time
from collections.abc import Iterable, Mapping
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import xarray as xr

from rftcore.api.packing import COLUMNS, INTEGER_FIELDS, SWEEP_FIELDS, derived, pack
from rftcore.api.settings import Conditions, Result, SolverSettings
from rftcore.api.trajectory import trajectory_dataset
from rftcore.kernels import batch, layout
from rftcore.model.geometry import WheelGeometry
from rftcore.model.status import Status, flag_attrs

__all__ = ["FIELD_ATTRS", "Conditions", "Result", "SolverSettings", "SWEEP_FIELDS", "simulate", "sweep"]

#: Every field of a sweep: name -> (units, long_name), in ``SWEEP_FIELDS`` order.  The one statement of them:
#: ``sweep(..., as_dataset=True)`` uses it, and so should ``api.cubes.VARIABLES`` (cubes imports this module).
FIELD_ATTRS = {
    "status": ("1", "simulation status"),
    "v_avg": ("m s-1", "mean forward axle speed"),
    "power_avg": ("W", "mean power dissipated (omega x torque)"),
    "slip": ("1", "slip 1 - v_avg / (omega R_outer)"),
    "cost_of_transport": ("1", "cost of transport P / (m g v)"),
    "axle_height_avg": ("m", "mean axle height above the surface"),
    "sinkage_avg": ("m", "mean depth of the lowest body point below the surface"),
    "v_spread": ("m s-1", "max - min of single-interval mean speeds in the window"),
    "power_spread": ("W", "max - min of single-interval mean powers in the window"),
    "v_drift": ("m s-1", "last window minus the window before (thesis mode: thesis window minus settled)"),
    "power_drift": ("W", "last window minus the window before (thesis mode: thesis window minus settled)"),
    "n_markers": ("1", "upward v_z crossings found (period markers)"),
    "t_first": ("s", "averaging window start"),
    "t_last": ("s", "averaging window end"),
    "n_steps": ("1", "integrator steps"),
    "n_rhs": ("1", "right-hand-side evaluations"),
    "t_reached": ("s", "simulated time reached"),
    "thesis_status": ("1", "status of the thesis window (crossings U..V, eqs. 1.21-1.22)"),
    "thesis_v_avg": ("m s-1", "mean forward axle speed between crossings U and V (thesis, eq. 1.21)"),
    "thesis_power_avg": ("W", "mean power between crossings U and V (thesis, eq. 1.22)"),
}
#: The status codes, stored as CF flag variables (``flag_values``/``flag_meanings``; no ``units``).
FLAG_FIELDS = ("status", "thesis_status")


def _type_error(name, value, expected):
    return TypeError(f"{name} = {reprlib.repr(value)}: must be {expected}, not {type(value).__name__}")


def _items(name, value, kind, what):
    """``value`` as a list of ``kind``: one of them, or a sequence of them (TypeError naming ``name``)."""
    if isinstance(value, kind):
        return [value]
    if isinstance(value, Mapping):
        raise _type_error(name, value, f"a {what} or a list of them ({what}(**mapping) builds one from a mapping)")
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise _type_error(name, value, f"a {what} or a list of them")
    items = list(value)
    for i, item in enumerate(items):
        if not isinstance(item, kind):
            raise _type_error(f"{name}[{i}]", item, f"a {what}")
    return items


def _check_solver(solver):
    if not isinstance(solver, SolverSettings):
        raise _type_error("solver", solver, "a rftcore.SolverSettings")
    return solver.validate()


def _broadcast(geometry, conditions):
    geoms = _items("geometries", geometry, WheelGeometry, "rftcore.WheelGeometry")
    conds = _items("conditions", conditions, Conditions, "rftcore.Conditions")
    if len(geoms) == 1 and len(conds) > 1:
        geoms = geoms * len(conds)
    if len(conds) == 1 and len(geoms) > 1:
        conds = conds * len(geoms)
    if len(geoms) != len(conds):
        raise ValueError(
            f"{len(geoms)} geometries and {len(conds)} conditions: give one of each per point, or one to share"
        )
    for c in conds:
        c.validate()
    return geoms, conds


def point_dataset(result: dict, solver: SolverSettings, field_attrs: dict = FIELD_ATTRS) -> xr.Dataset:
    """The fields of a sweep as a Dataset over ``point``, with units and long names from ``field_attrs`` (name ->
    (units, long_name), in its order; the statuses as CF flags)."""
    data = {}
    for name, (units, long_name) in field_attrs.items():
        attrs = {"units": units, "long_name": long_name}
        if name in FLAG_FIELDS:
            del attrs["units"]
            attrs.update(flag_attrs())
        data[name] = ("point", result[name], attrs)
    n = len(result["status"])
    point = ("point", np.arange(n, dtype=np.int64), {"long_name": "point index (order of the inputs)"})
    return xr.Dataset(data, coords={"point": point}, attrs={"averaging": solver.averaging})


class ProgressCounter:
    """``rftcore: k/n points`` on stderr as points finish (thread-safe); silent unless ``shown``."""

    def __init__(self, n: int, shown: bool = True):
        self.n, self.shown, self.done = n, shown, 0
        self._lock = threading.Lock()

    def add(self, k: int) -> None:
        if not self.shown:
            return
        with self._lock:
            self.done += k
            end = "" if self.done < self.n else "\n"
            print(f"\rrftcore: {self.done}/{self.n} points", end=end, file=sys.stderr, flush=True)


def run_blocks(n: int, threads: int, work, block: int | None = None) -> list[float]:
    """Run ``work(start, stop)`` over the ranges of points 0 .. n - 1 on ``threads`` threads; each thread's finish
    time (s, ``time.perf_counter``).

    Threads take the next range as they become free.  ``block`` None sizes the ranges as guided scheduling does:
    a share of what is left (at most 16 points, at least one), so the last ranges are single points and the threads
    finish within about one point of each other however unequal the points' costs; an int is a fixed range size.
    """
    next_start = [0]
    lock = threading.Lock()
    stopped = threading.Event()  # set when the caller is interrupted (Ctrl-C): no thread takes another range

    def take():
        with lock:
            if stopped.is_set():
                return n, n
            start = next_start[0]
            left = n - start
            size = block or max(1, min(16, left // (4 * threads)))
            next_start[0] = min(n, start + size)
            return start, next_start[0]

    def worker():
        while True:
            start, stop = take()
            if start >= stop:
                return time.perf_counter()
            work(start, stop)

    if threads == 1:
        return [worker()]
    with ThreadPoolExecutor(max_workers=threads) as pool:
        futures = [pool.submit(worker) for _ in range(threads)]
        try:
            return [f.result() for f in futures]
        except BaseException:  # KeyboardInterrupt in this thread: the others end with the range they run
            stopped.set()
            raise


def parallel_map(function, items, threads: int) -> list:
    """``[function(item) for item in items]`` on ``threads`` threads (the kernels release the GIL), in order.

    For a handful of whole runs (trajectories, tables) rather than the points of one sweep (:func:`run_blocks`);
    the results do not depend on ``threads``.
    """
    items = list(items)
    if threads <= 1 or len(items) <= 1:
        return [function(item) for item in items]
    with ThreadPoolExecutor(max_workers=min(threads, len(items))) as pool:
        return list(pool.map(function, items))


def sweep(
    geometries,
    conditions,
    solver: SolverSettings = SolverSettings(),
    threads: int = 1,
    progress: bool = False,
    chunk: int | None = None,
    as_dataset: bool = False,
) -> dict | xr.Dataset:
    """Simulate paired (geometry, conditions) points; returns {field: array} (see ``SWEEP_FIELDS``).

    ``geometries`` and ``conditions`` are each one ``WheelGeometry``/``Conditions`` (shared by every point) or
    a list of them (one per point).  With ``as_dataset`` the result is an ``xarray.Dataset`` over ``point``:
    every field with ``units`` and ``long_name`` (:data:`FIELD_ATTRS`), the statuses as CF flag variables.
    Points run on ``threads`` threads in ranges of ``chunk`` points (None: shrinking ranges, :func:`run_blocks`);
    each point's numbers do not depend on the thread count.  ``progress`` prints a counter to stderr.
    """
    geoms, conds = _broadcast(geometries, conditions)
    _check_solver(solver)
    if not (isinstance(threads, (int, np.integer)) and not isinstance(threads, bool) and threads >= 1):
        raise ValueError(f"threads = {threads!r}: must be an integer >= 1")
    n = len(conds)
    args = pack(geoms, conds, solver)
    out = np.full((n, layout.N_OUT), np.nan)
    counter = ProgressCounter(n, progress)

    def work(start, stop):
        batch.run_points(start, stop, out=out, **args)
        counter.add(stop - start)

    run_blocks(n, threads, work, chunk)
    result = {}
    for name, col in COLUMNS.items():
        result[name] = out[:, col].astype(np.int64) if name in INTEGER_FIELDS else out[:, col].copy()
    result["slip"], result["cost_of_transport"] = derived(out, geoms, conds)
    result = {k: result[k] for k in SWEEP_FIELDS}
    return point_dataset(result, solver) if as_dataset else result


def whole_period_crossings(
    geometry: WheelGeometry, omega: float, solver: SolverSettings, n_markers, t_reached
) -> int | None:
    """The crossings per settled window (exact mode) that span whole periods of the wheel where ``solver.periods``
    do not.

    A wheel that repeats itself only every m > 1 upward v_z crossings (lobes that are not exact copies: an
    asymmetric scan, a hand-drawn outline) has successive windows of ``periods`` crossings that cover different
    parts of its period unless m divides ``periods``; they then disagree and the point ends ``NO_STEADY_STATE``
    (docs/outlines.md).  m is read from the run (``n_markers`` crossings in ``t_reached`` s) against the wheel's
    period 2 pi / (omega symmetry), and must be a whole number to within a quarter crossing per period (else the
    motion is not locked to the wheel and no window of whole periods exists).  Returns the smallest multiple of m
    >= ``periods``, or None where ``periods`` already spans whole periods, the run cannot tell (a round wheel, no
    crossings), the motion is not locked, or the window would not fit ``solver.marker_capacity``."""
    if not n_markers or geometry.symmetry == 0 or not (math.isfinite(t_reached) and t_reached > 0.0):
        return None
    period = 2.0 * math.pi / (omega * (geometry.symmetry or 1))
    ratio = n_markers * period / t_reached
    per_period = max(1, round(ratio))
    periods = solver.periods
    if periods % per_period == 0 or abs(ratio - per_period) > 0.25:
        return None
    widened = per_period * math.ceil(periods / per_period)
    return widened if 2 * widened + 1 <= solver.marker_capacity else None


def simulate(
    geometry: WheelGeometry, conditions: Conditions, solver: SolverSettings = SolverSettings(), trajectory: bool = False
) -> Result:
    """Simulate one wheel at one condition; with ``trajectory`` attach the path as an xarray Dataset."""
    if not isinstance(geometry, WheelGeometry):
        raise _type_error("geometry", geometry, "a rftcore.WheelGeometry (rftcore.four_spoke(...), ...)")
    if not isinstance(conditions, Conditions):
        raise _type_error(
            "conditions", conditions, "a rftcore.Conditions (rftcore.Conditions(omega=..., mass=..., width=...))"
        )
    row = sweep(geometry, conditions, solver)
    fields = {k: (row[k][0].item()) for k in SWEEP_FIELDS}
    fields["status"] = Status(fields["status"])
    result = Result(averaging=solver.averaging, **fields)
    if trajectory:
        result.trajectory = trajectory_dataset(geometry, conditions, solver, result)
    return result
