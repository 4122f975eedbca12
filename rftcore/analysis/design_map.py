"""The condition-to-design map of a shape-changing four-spoke wheel, and the regret of a fixed one (issue 20).

For every condition of a grid (omega, mass, drawbar as a fraction of the weight, gravity) the best bend angle by
max v and by min cost of transport (:func:`rftcore.analysis.design_optimisation.optimise`), and the thesis' one
design (160 deg, section 2.1.1) at the same condition.  The regret is what the fixed wheel loses against the
adaptive one: 1 - v_fixed / v_best, and CoT_fixed / CoT_best - 1.  The adaptive wheel may also choose the fixed
angle, so its best is the better of the search's and the fixed design's (the regret is never negative).

The drawbar is a fraction of the weight m g, and zeta carries g (eq. 2.9): by the scaling law (eqs. 2.12-2.15,
A = g'/g, B = C = 1) a condition at gravity g' and rate omega is similar to one at g and omega sqrt(g / g'), so
the best angles and regrets depend on omega and g through omega / sqrt(g) (tests/test_design_map.py checks it).
"""

from __future__ import annotations

import math
from itertools import product

import numpy as np
import xarray as xr

from rftcore.analysis.design_optimisation import DesignProblem, Evaluator, optimise
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.simulation import parallel_map
from rftcore.model.media import GENERIC_SAND, Medium
from rftcore.model.units import DEG, EARTH_GRAVITY, MARS_GRAVITY, MOON_GRAVITY

#: Condition dimensions of the map: name -> (units, long_name), in cube order.
CONDITION_DIMS = {
    "omega": ("rad s-1", "rotation rate (clockwise)"),
    "mass": ("kg", "wheel mass"),
    "drawbar_fraction": ("1", "drawbar force / weight m g"),
    "gravity": ("m s-2", "gravitational acceleration"),
}
#: Names of the map's gravities where they are a body's (the rest print as numbers).
GRAVITY_NAMES = {EARTH_GRAVITY: "Earth", MARS_GRAVITY: "Mars", MOON_GRAVITY: "Moon"}


def gravity_name(g: float) -> str:
    return GRAVITY_NAMES.get(round(float(g), 2), f"g = {g:g} m/s2")


def _one_condition(args):
    omega, mass, fraction, gravity, bounds, fixed, fixed_angle, solver, medium, budget = args
    conditions = Conditions(
        omega=omega,
        mass=mass,
        width=fixed["tread_width"],
        gravity=gravity,
        drawbar=fraction * mass * gravity,
        medium=medium,
    )
    design = {k: v for k, v in fixed.items() if k != "tread_width"}
    problem = DesignProblem("four-spoke", {"bend_angle": bounds}, conditions, design, solver)
    by_v = optimise(problem, "v", budget)
    by_cot = optimise(problem, "cost_of_transport", budget)
    base = Evaluator(problem, ("v", "cost_of_transport"))([[fixed_angle]])[0]
    return by_v, by_cot, base


def design_map(
    omegas,
    masses,
    drawbar_fractions,
    gravities,
    *,
    bounds=(45 * DEG, 315 * DEG),
    fixed_angle: float = 160 * DEG,
    length: float = 0.25,
    tread_width: float = 0.01,
    segments_per_bar: int = 45,
    solver: SolverSettings = SolverSettings(averaging="exact"),
    medium: Medium = GENERIC_SAND,
    budget: int = 20,
    threads: int = 1,
) -> xr.Dataset:
    """The map as a Dataset over (omega, mass, drawbar_fraction, gravity): best angles, their v and CoT, the fixed
    design's, the regrets, statuses and simulation counts (conditions run on ``threads`` threads; the numbers do
    not depend on it)."""
    axes = {
        "omega": np.asarray(omegas, float),
        "mass": np.asarray(masses, float),
        "drawbar_fraction": np.asarray(drawbar_fractions, float),
        "gravity": np.asarray(gravities, float),
    }
    for name, values in axes.items():
        if values.ndim != 1 or values.size == 0 or not np.all(np.isfinite(values)):
            raise ValueError(f"{name} = {values.tolist()!r}: must be a non-empty list of finite numbers")
    fixed = {"length": length, "tread_width": tread_width, "segments_per_bar": segments_per_bar}
    jobs = [
        (*c, tuple(bounds), fixed, fixed_angle, solver, medium, budget)
        for c in product(*(v.tolist() for v in axes.values()))
    ]
    results = parallel_map(_one_condition, jobs, threads)
    shape = tuple(v.size for v in axes.values())
    out = {k: np.full(len(results), np.nan) for k in VARIABLES}
    fixed_status = []
    for i, (by_v, by_cot, base) in enumerate(results):
        fixed_status.append(base["status"])
        fixed_v = base["v_avg"] if base["feasible"] else math.nan
        fixed_cot = base["cost_of_transport"] if base["feasible"] else math.nan
        best_v, angle_v = by_v.value, by_v.x["bend_angle"] if by_v.x else math.nan
        if not best_v >= fixed_v and math.isfinite(fixed_v):  # the adaptive wheel may keep the fixed angle
            best_v, angle_v = fixed_v, fixed_angle
        best_cot, angle_cot = by_cot.value, by_cot.x["bend_angle"] if by_cot.x else math.nan
        if not best_cot <= fixed_cot and math.isfinite(fixed_cot):
            best_cot, angle_cot = fixed_cot, fixed_angle
        out["best_bend_angle_v"][i] = angle_v
        out["best_v"][i] = best_v
        out["best_bend_angle_cot"][i] = angle_cot
        out["best_cost_of_transport"][i] = best_cot
        out["fixed_v"][i] = fixed_v
        out["fixed_cost_of_transport"][i] = fixed_cot
        out["regret_v"][i] = 1.0 - fixed_v / best_v
        out["regret_cost_of_transport"][i] = fixed_cot / best_cot - 1.0
        out["simulations"][i] = by_v.n_evaluations + by_cot.n_evaluations + 1
        out["infeasible_v"][i] = by_v.n_infeasible
        out["infeasible_cot"][i] = by_cot.n_infeasible
    dims = tuple(axes)
    data = {}
    for name, (units, long_name) in VARIABLES.items():
        values = out[name].reshape(shape)
        data[name] = (
            dims,
            values.astype(np.int64) if name in COUNTS else values,
            {"units": units, "long_name": long_name},
        )
    data["fixed_status"] = (dims, np.array(fixed_status).reshape(shape), {"long_name": "status of the fixed design"})
    coords = {n: (n, v, {"units": CONDITION_DIMS[n][0], "long_name": CONDITION_DIMS[n][1]}) for n, v in axes.items()}
    coords["gravity_name"] = ("gravity", [gravity_name(g) for g in axes["gravity"]], {"long_name": "body"})
    ds = xr.Dataset(data, coords=coords)
    for name in ("best_bend_angle_v", "best_bend_angle_cot"):
        ds[f"{name}_deg"] = ds[name] / DEG
        ds[f"{name}_deg"].attrs = {"units": "degree", "long_name": ds[name].attrs["long_name"] + " (degrees)"}
    ds.attrs.update(
        title="condition-to-design map of the four-spoke wheel",
        fixed_bend_angle_deg=fixed_angle / DEG,
        length_m=length,
        tread_width_m=tread_width,
        bounds_deg=f"{bounds[0] / DEG:g}..{bounds[1] / DEG:g}",
        search=f"rftcore.analysis.design_optimisation.optimise, at most {budget} simulations per objective",
        medium=medium.name,
        averaging=solver.averaging,
    )
    return ds


VARIABLES = {
    "best_bend_angle_v": ("rad", "bend angle of max v"),
    "best_v": ("m s-1", "max v over the bend angle"),
    "best_bend_angle_cot": ("rad", "bend angle of min cost of transport"),
    "best_cost_of_transport": ("1", "min cost of transport over the bend angle"),
    "fixed_v": ("m s-1", "v of the fixed design"),
    "fixed_cost_of_transport": ("1", "cost of transport of the fixed design"),
    "regret_v": ("1", "v lost by the fixed design: 1 - v_fixed / v_best"),
    "regret_cost_of_transport": ("1", "cost of transport added by the fixed design: CoT_fixed / CoT_best - 1"),
    "simulations": ("1", "simulations spent on the condition"),
    "infeasible_v": ("1", "infeasible designs met by the max-v search"),
    "infeasible_cot": ("1", "infeasible designs met by the min-CoT search"),
}
#: The integer variables of the map.
COUNTS = ("simulations", "infeasible_v", "infeasible_cot")
#: A condition's best angles are unsure where its two searches found more than this share of their designs
#: infeasible: the feasible angles are then fragmented, and a 7-point grid with a local search can miss the best
#: one.  In the default map the searches of the 54 conditions that met at most one infeasible design agree with a
#: 2.5 deg scan to 0.1%; the 8 that miss by more met 7-38 in about 41 (docs/design.md, "Known limits").
UNSURE_INFEASIBLE_SHARE = 0.1


def unsure(ds: xr.Dataset) -> xr.DataArray:
    """Where the condition's best angles are unsure (:data:`UNSURE_INFEASIBLE_SHARE`)."""
    share = (ds["infeasible_v"] + ds["infeasible_cot"]) / ds["simulations"]
    return share > UNSURE_INFEASIBLE_SHARE


def regret_rows(ds: xr.Dataset, threshold: float = 0.1) -> list[dict]:
    """One row per condition: the best angles, the fixed design's regrets (percent) and whether either exceeds
    ``threshold`` (False where the fixed design has no steady state: its status says so)."""
    rows = []
    for idx in product(*(range(ds.sizes[d]) for d in CONDITION_DIMS)):
        one = ds.isel(dict(zip(CONDITION_DIMS, idx)))
        rv, rc = float(one["regret_v"]), float(one["regret_cost_of_transport"])
        rows.append(
            {
                "gravity": str(one["gravity_name"].values),
                "omega_rad_s": float(one["omega"]),
                "mass_kg": float(one["mass"]),
                "drawbar_fraction": float(one["drawbar_fraction"]),
                "best_angle_v_deg": float(one["best_bend_angle_v_deg"]),
                "best_v_m_s": float(one["best_v"]),
                "fixed_v_m_s": float(one["fixed_v"]),
                "regret_v_percent": 100.0 * rv,
                "best_angle_cot_deg": float(one["best_bend_angle_cot_deg"]),
                "best_cot": float(one["best_cost_of_transport"]),
                "fixed_cot": float(one["fixed_cost_of_transport"]),
                "regret_cot_percent": 100.0 * rc,
                "fixed_status": str(one["fixed_status"].values),
                "searches_infeasible": int(one["infeasible_v"]) + int(one["infeasible_cot"]),
                "best_angles_unsure": bool(unsure(one)),
                "fixed_loses_more_than_threshold": bool(rv > threshold or rc > threshold),
            }
        )
    return rows
