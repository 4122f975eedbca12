"""Slip curves of one design under several loads, quasi-static and dynamic, as xarray Datasets (docs/interaction.md).

:func:`design_slip_curves` gives two Datasets: ``quasi_static`` over (load, slip) from
:func:`rftcore.api.interaction.slip_curve` (a point without equilibrium is NaN with its status, never an error),
and ``dynamic`` over (load, point) from :func:`rftcore.api.interaction.dynamic_slip_curve`: free-wheel simulations
under the drawbar pulls that the quasi-static law gives at ``dynamic_slips`` with the dynamic run's contact rule.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from rftcore.api.interaction import STATUS_DESCRIPTIONS, EquilibriumStatus, dynamic_slip_curve, slip_curve
from rftcore.api.settings import SolverSettings
from rftcore.model.geometry import WheelGeometry
from rftcore.model.media import GENERIC_SAND, Medium
from rftcore.model.status import Status, flag_attrs
from rftcore.model.units import EARTH_GRAVITY

#: Variables of the quasi-static Dataset: name -> (units, long_name).
QS_VARIABLES = {
    "vx": ("m s-1", "axle velocity (1 - s) omega R_out"),
    "sinkage": ("m", "equilibrium sinkage: depth of the lowest point (R_out - axle height)"),
    "drawbar_pull": ("N", "drawbar pull: fx at the equilibrium sinkage"),
    "torque": ("N m", "drive torque (power = torque omega)"),
    "power": ("W", "power dissipated, torque omega"),
    "efficiency": ("1", "tractive efficiency DP v_x / (torque omega)"),
    "n_contact": ("1", "segments in contact (phase mean)"),
}
#: Variables of the dynamic Dataset.
DYN_VARIABLES = {
    "drawbar_pull": ("N", "drawbar force of the run (the steady drawbar pull)"),
    "slip": ("1", "steady slip 1 - v_avg / (omega R_out)"),
    "vx": ("m s-1", "mean axle speed"),
    "sinkage": ("m", "R_out - mean axle height"),
    "torque": ("N m", "mean power / omega"),
    "power": ("W", "mean power dissipated"),
    "efficiency": ("1", "tractive efficiency DP v / P"),
}


def _var(dims, values, attrs):
    units, long_name = attrs
    return dims, np.asarray(values, dtype=np.float64), {"units": units, "long_name": long_name}


def design_slip_curves(
    geometry: WheelGeometry,
    loads,
    slips,
    *,
    width: float,
    omega: float = 1.0,
    gravity: float = EARTH_GRAVITY,
    medium: Medium = GENERIC_SAND,
    contact_smoothing: float = 0.0,
    phase_average: int = 8,
    dynamic_slips=None,
    dynamic_contact_smoothing: float = 1e-3,
    solver: SolverSettings | None = None,
    threads: int = 1,
) -> dict:
    """{"quasi_static": Dataset (load, slip), "dynamic": Dataset (load, point) or None, "reference": Dataset or
    None}: ``loads`` in N (mass = load / g), ``slips`` the grid.  With ``dynamic_slips``, "reference" is the
    quasi-static curve with the dynamic run's contact rule (``dynamic_contact_smoothing``, m/s), which the
    dynamic points should lie on."""
    loads = np.asarray(loads, dtype=np.float64)
    slips = np.asarray(slips, dtype=np.float64)
    common = dict(omega=omega, width=width, gravity=gravity, medium=medium, phase_average=phase_average)

    def qs_dataset(smoothing):
        rows = [slip_curve(geometry, slips, w / gravity, contact_smoothing=smoothing, **common) for w in loads]
        data = {k: _var(("load", "slip"), [r[k] for r in rows], QS_VARIABLES[k]) for k in QS_VARIABLES}
        data["status"] = (
            ("load", "slip"),
            np.array([r["status"] for r in rows], dtype=np.int64),
            {
                "long_name": "sinkage solve status",
                **flag_attrs(codes=EquilibriumStatus),
                "comment": "; ".join(STATUS_DESCRIPTIONS[s] for s in EquilibriumStatus),
            },
        )
        coords = {
            "load": ("load", loads, {"units": "N", "long_name": "vertical load (m - m_spring) g"}),
            "slip": ("slip", slips, {"units": "1", "long_name": "slip 1 - v_x / (omega R_out)"}),
        }
        attrs = {"design": geometry.design, "width_m": float(width), "omega_rad_s": float(omega)}
        attrs["contact_smoothing_m_s"] = float(smoothing)
        return xr.Dataset(data, coords=coords, attrs=attrs)

    out = {"quasi_static": qs_dataset(contact_smoothing), "dynamic": None, "reference": None}
    if dynamic_slips is None or len(dynamic_slips) == 0:
        return out
    dyn_slips = np.asarray(dynamic_slips, dtype=np.float64)
    solver = solver or SolverSettings(averaging="exact", contact_smoothing=dynamic_contact_smoothing)
    ref = qs_dataset(dynamic_contact_smoothing)
    out["reference"] = ref
    rows = []
    for w in loads:
        target = slip_curve(geometry, dyn_slips, w / gravity, contact_smoothing=dynamic_contact_smoothing, **common)
        ok = np.isfinite(target["drawbar_pull"])  # no equilibrium, no run: NaN and NON_FINITE
        r = {k: np.full(dyn_slips.shape, np.nan) for k in DYN_VARIABLES}
        r["status"] = np.full(dyn_slips.shape, int(Status.NON_FINITE), dtype=np.int64)
        if not ok.any():
            rows.append(r)
            continue
        ran = dynamic_slip_curve(
            geometry,
            target["drawbar_pull"][ok],
            w / gravity,
            omega=omega,
            width=width,
            gravity=gravity,
            medium=medium,
            solver=solver,
            threads=threads,
        )
        for k in r:
            r[k][ok] = ran[k]
        rows.append(r)
    data = {k: _var(("load", "point"), [r[k] for r in rows], DYN_VARIABLES[k]) for k in DYN_VARIABLES}
    data["status"] = (
        ("load", "point"),
        np.array([r["status"] for r in rows], dtype=np.int64),
        {"long_name": "simulation status", **flag_attrs()},
    )
    coords = {
        "load": ("load", loads, {"units": "N", "long_name": "vertical load m g"}),
        "target_slip": ("point", dyn_slips, {"units": "1", "long_name": "slip whose quasi-static DP is the drawbar"}),
    }
    attrs = {"design": geometry.design, "contact_smoothing_m_s": float(dynamic_contact_smoothing)}
    out["dynamic"] = xr.Dataset(data, coords=coords, attrs=attrs)
    return out


def as_curves(ds: xr.Dataset, load_index: int) -> dict:
    """One load's curve of a Dataset from :func:`design_slip_curves` as a dict of arrays (for the figures)."""
    one = ds.isel(load=load_index)
    curve = {k: one[k].values for k in one.data_vars}
    if "slip" not in curve:
        curve["slip"] = one["slip"].values
    return curve
