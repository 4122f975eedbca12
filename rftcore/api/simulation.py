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

import numpy as np

from rftcore.api.packing import COLUMNS, INTEGER_FIELDS, SWEEP_FIELDS, derived, pack
from rftcore.api.settings import Conditions, Result, SolverSettings
from rftcore.api.trajectory import trajectory_dataset
from rftcore.kernels import batch, layout
from rftcore.model.geometry import WheelGeometry
from rftcore.model.status import Status

__all__ = ["Conditions", "Result", "SolverSettings", "SWEEP_FIELDS", "simulate", "sweep"]


def _broadcast(geometry, conditions):
    geoms = [geometry] if isinstance(geometry, WheelGeometry) else list(geometry)
    conds = [conditions] if isinstance(conditions, Conditions) else list(conditions)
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
    for g in geoms:
        if not isinstance(g, WheelGeometry):
            raise ValueError(f"geometry = {g!r}: must be a rftcore.WheelGeometry")
    return geoms, conds


def sweep(
    geometries,
    conditions,
    solver: SolverSettings = SolverSettings(),
    threads: int = 1,
    progress: bool = False,
    chunk: int | None = None,
) -> dict:
    """Simulate paired (geometry, conditions) points; returns {field: array} (see ``SWEEP_FIELDS``).

    Points run on ``threads`` threads in chunks; each point's numbers do not
    depend on the thread count.  ``progress`` prints a counter to stderr.
    """
    solver.validate()
    if not (isinstance(threads, (int, np.integer)) and threads >= 1):
        raise ValueError(f"threads = {threads!r}: must be an integer >= 1")
    geoms, conds = _broadcast(geometries, conditions)
    n = len(conds)
    args = pack(geoms, conds, solver)
    out = np.full((n, layout.N_OUT), np.nan)
    chunk = chunk or max(1, min(16, math.ceil(n / (4 * threads))))
    starts = list(range(0, n, chunk))
    done = [0]
    lock = threading.Lock()

    def work(start):
        stop = min(n, start + chunk)
        batch.run_points(start, stop, out=out, **args)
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
    for name, col in COLUMNS.items():
        result[name] = out[:, col].astype(np.int64) if name in INTEGER_FIELDS else out[:, col].copy()
    result["slip"], result["cost_of_transport"] = derived(out, geoms, conds)
    return {k: result[k] for k in SWEEP_FIELDS}


def simulate(
    geometry: WheelGeometry, conditions: Conditions, solver: SolverSettings = SolverSettings(), trajectory: bool = False
) -> Result:
    """Simulate one wheel at one condition; with ``trajectory`` attach the path as an xarray Dataset."""
    row = sweep(geometry, conditions, solver)
    fields = {k: (row[k][0].item()) for k in SWEEP_FIELDS}
    fields["status"] = Status(fields["status"])
    result = Result(averaging=solver.averaging, **fields)
    if trajectory:
        result.trajectory = trajectory_dataset(geometry, conditions, solver, result)
    return result
