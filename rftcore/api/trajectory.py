"""Trajectories as xarray Datasets with units (the ode45 output of A.1, plus loads)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from rftcore import __version__
from rftcore.api.packing import pack
from rftcore.kernels import batch
from rftcore.kernels.forces import loads_along, segment_forces
from rftcore.kernels.layout import M_T, S_STOP_AFTER
from rftcore.model.media import medium_json


def run_path(geometry, conditions, solver, capacity: int = 200_000):
    """Integrate one point keeping every output point; grows the buffer until it fits.

    Integration is deterministic, so a rerun with a bigger buffer repeats the
    same steps.  Returns (times, states, kernel args, lin markers, ev markers, status code); the markers are
    float64[n, N_MARKER] rows (``layout.M_*`` columns), oldest first.
    """
    args = pack([geometry], [conditions], solver)
    seg = {k: args[k] for k in ("seg_x", "seg_z", "seg_cos2b", "seg_sin2b", "seg_len", "seg_nx", "seg_nz")}
    settings = args["solver_rows"][0].copy()
    settings[S_STOP_AFTER] = 0  # keep the whole duration, not just up to the averaging window
    while True:
        code, n, t, y, lin, n_lin, ev, n_ev = batch.run_trajectory(
            args["y0"][0],
            settings,
            args["body_x"],
            args["body_z"],
            **seg,
            solid=args["solid"][0],
            params=args["params"][0],
            coeffs=args["coeffs"][0],
            marker_capacity=args["marker_capacity"],
            capacity=capacity,
        )
        if n < capacity:
            break
        capacity *= 4
    kernel = dict(seg, solid=args["solid"][0], params=args["params"][0], coeffs=args["coeffs"][0])
    return t[:n].copy(), y[:n].copy(), kernel, _ordered(lin, n_lin), _ordered(ev, n_ev), code


def segments_along(times, states, kernel) -> np.ndarray:
    """Every segment's position, velocity and force at each (time, state) of a path: float64[n, n_seg, 6].

    Columns x, z (absolute), v_x, v_z, f_x, f_z of
    :func:`rftcore.kernels.forces.segment_forces` (the integrator's force law);
    ``kernel`` is the kernel-argument dict that :func:`run_path` returns.
    """
    return np.stack([segment_forces(t, state, **kernel) for t, state in zip(times, states)])


def _ordered(markers, n):
    """The markers still held by a ring buffer (the latest ones), oldest first."""
    cap = markers.shape[0]
    return markers[np.arange(max(0, n - cap), n) % cap]


def trajectory_dataset(geometry, conditions, solver, result=None) -> xr.Dataset:
    """The wheel's path: axle state, energy, loads and the period markers, with units."""
    t, y, kernel, lin, ev, code = run_path(geometry, conditions, solver)
    lin_t, ev_t = lin[:, M_T], ev[:, M_T]
    loads = loads_along(t, y, **kernel)
    ds = xr.Dataset(
        {
            "v_x": ("time", y[:, 0], {"units": "m s-1", "long_name": "axle horizontal velocity"}),
            "v_z": ("time", y[:, 1], {"units": "m s-1", "long_name": "axle vertical velocity"}),
            "x": ("time", y[:, 2], {"units": "m", "long_name": "axle horizontal position"}),
            "z": ("time", y[:, 3], {"units": "m", "long_name": "axle height above the sand surface"}),
            "energy": ("time", y[:, 4], {"units": "J", "long_name": "energy dissipated in the sand"}),
            "force_x": ("time", loads[:, 0], {"units": "N", "long_name": "resistive force, horizontal"}),
            "force_z": ("time", loads[:, 1], {"units": "N", "long_name": "resistive force, vertical"}),
            "torque": (
                "time",
                loads[:, 2],
                {"units": "N m", "long_name": "resistive torque about the axle (CCW positive)"},
            ),
            "power": (
                "time",
                conditions.omega * loads[:, 2],
                {"units": "W", "long_name": "power dissipated (omega torque)"},
            ),
            "crossing_time_thesis": (
                "crossing_thesis",
                lin_t,
                {"units": "s", "long_name": "upward v_z crossings, linear interpolation (eqs. 1.17-1.18)"},
            ),
            "crossing_time_exact": (
                "crossing_exact",
                ev_t,
                {"units": "s", "long_name": "upward v_z crossings, event roots on the dense output"},
            ),
        },
        coords={"time": ("time", t, {"units": "s", "long_name": "time"})},
        attrs={
            "Conventions": "CF-1.10",
            "title": f"RFT {geometry.design} wheel trajectory",
            "source": f"rftcore {__version__}",
            "references": "Slonaker 2015, MIT BSc thesis; Li, Zhang & Goldman, Science 339 (2013) 1408",
            "design": geometry.design,
            "integration_status": int(code),
            **{f"design_{k}": v for k, v in geometry.parameters.items()},
            **{
                f"condition_{k}": getattr(conditions, k)
                for k in ("omega", "mass", "width", "gravity", "drawbar", "spring_mass")
            },
            "solver_rtol": solver.rtol,
            "solver_atol": solver.atol,
            # the sand, in full: a trajectory read alone says which medium it ran in
            "medium": conditions.medium.name,
            "medium_json": medium_json(conditions.medium),
            **{f"condition_{k}": getattr(conditions, k) for k in ("drft_lambda", "drft_surface_drop")},
        },
    )
    if result is not None:
        ds.attrs.update(status=result.status.name.lower(), v_avg=result.v_avg, power_avg=result.power_avg)
    return ds
