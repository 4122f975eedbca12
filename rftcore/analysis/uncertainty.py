"""Uncertainty bands from the sand's scale factor (issue 20; docs/design.md, "Uncertainty").

Eq. 1.5: the ratio of measured to fitted maximum vertical stress is chi = 1.26 +- 0.14 across materials, and
eq. 1.6 infers zeta = alpha_z(0, pi/2) / chi from one measurement: zeta is known to 0.14 / 1.26 = 11%.  We take
chi normal, N(1.26, 0.14), and zeta proportional to 1 / chi, so that a sand measured as the thesis' sand has
zeta_hat = 2.576 / 9.81 x 1.26 / chi.

Method (deterministic, no random numbers): the outputs are evaluated at the chi quantiles of ``probabilities``
(default 2.5, 16, 50, 84, 97.5%: five simulations per output).  For an output monotone in zeta the output's
quantiles are the outputs at those nodes, so the 68% band is the range over the nodes from 16 to 84% and the
95% band the range over all five; where an output is not monotone the range over the nodes is what is reported
(``monotone`` says which).  The nominal is the 50% node (chi = 1.26: the thesis' sand).
"""

from __future__ import annotations

import math
from dataclasses import replace
from itertools import product

import numpy as np

from rftcore.analysis.design_optimisation import DesignProblem, optimise
from rftcore.analysis.engine_tables import EXACT_SCALE_A, SCALE_A, THESIS, table_2_4
from rftcore.analysis.experiments import load_results, load_wheels, predict_points
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.simulation import parallel_map
from rftcore.model.media import GENERIC_SAND
from rftcore.model.status import Status
from rftcore.model.units import DEG

#: Eq. 1.5: chi = 1.26 +- 0.14.
CHI, CHI_SD = 1.26, 0.14
DEFAULT_PROBABILITIES = (0.025, 0.16, 0.5, 0.84, 0.975)


def chi_nodes(probabilities=DEFAULT_PROBABILITIES, chi: float = CHI, sd: float = CHI_SD) -> np.ndarray:
    """chi at the normal quantiles ``probabilities`` (which must include 0.5, the nominal, and lie in (0, 1))."""
    from scipy.stats import norm

    p = np.asarray(probabilities, dtype=float)
    if p.ndim != 1 or not np.all((p > 0) & (p < 1)) or not np.any(p == 0.5) or np.any(np.diff(p) <= 0):
        raise ValueError(f"probabilities = {p.tolist()!r}: increasing, in (0, 1), including 0.5")
    nodes = norm.ppf(p, loc=chi, scale=sd)
    if np.any(nodes <= 0):
        raise ValueError(f"probabilities = {p.tolist()!r}: chi must stay > 0 (nodes {nodes.tolist()})")
    return nodes


def zeta_factors(probabilities=DEFAULT_PROBABILITIES, chi: float = CHI, sd: float = CHI_SD) -> np.ndarray:
    """zeta / zeta_nominal at the nodes: chi_nominal / chi (eq. 1.6)."""
    return chi / chi_nodes(probabilities, chi, sd)


#: The nodes that bound each band: a band is the range over the nodes from its low to its high edge, and NaN where
#: either edge is not a node (then it would be a narrower band under a wider band's name).
BAND_EDGES = {"68": (0.16, 0.84), "95": (0.025, 0.975)}


def band(values, probabilities=DEFAULT_PROBABILITIES) -> dict:
    """Nominal (50% node), 68% and 95% bands of one output over the nodes, and whether it is monotone."""
    v = np.asarray(values, dtype=float)
    p = np.asarray(probabilities, dtype=float)
    d = np.diff(v)
    finite = np.all(np.isfinite(v))
    out = {"nominal": float(v[np.flatnonzero(p == 0.5)[0]])}
    for name, (low, high) in BAND_EDGES.items():
        inside = (p >= low - 1e-12) & (p <= high + 1e-12)
        edges = np.isclose(p, low, rtol=0, atol=1e-12).any() and np.isclose(p, high, rtol=0, atol=1e-12).any()
        out[f"low_{name}"] = float(np.min(v[inside])) if finite and edges else math.nan
        out[f"high_{name}"] = float(np.max(v[inside])) if finite and edges else math.nan
    out["monotone"] = bool(finite and (np.all(d >= 0) or np.all(d <= 0)))
    return out


def table_2_4_bands(
    solver: SolverSettings, tight: SolverSettings, probabilities=DEFAULT_PROBABILITIES, threads: int = 1
) -> tuple[list[dict], list[dict]]:
    """Table 2.4 with bands (A = 2.644 as printed), and the scaling residual Earth / expected - 1 at every node
    (A = 9.81 / 3.71 exactly, ``tight`` tolerances: it must stay at the integrator's error for every zeta)."""
    factors = zeta_factors(probabilities)
    media = [GENERIC_SAND.with_zeta_hat(GENERIC_SAND.zeta_hat * f) for f in factors]
    records = parallel_map(lambda m: table_2_4(solver, (SCALE_A,), medium=m)[0], media, threads)
    exact = parallel_map(lambda m: table_2_4(tight, (EXACT_SCALE_A,), medium=m)[0], media, threads)
    rows = []
    for case in ("mars", "expected_earth", "earth"):
        for idx, (quantity, unit) in enumerate((("v_avg", "m/s"), ("power_avg", "W"))):
            b = band([r[case][idx] for r in records], probabilities)
            rows.append({"case": case, "quantity": quantity, "unit": unit, "thesis": THESIS[case][idx], **b})
    residuals = []
    for f, chi, r in zip(factors, chi_nodes(probabilities), exact):
        residuals.append(
            {
                "chi": chi,
                "zeta_factor": f,
                "v_scaling_rel_error": r["earth"][0] / r["expected_earth"][0] - 1,
                "power_scaling_rel_error": r["earth"][1] / r["expected_earth"][1] - 1,
                "status_mars": r["status_mars"],
                "status_earth": r["status_earth"],
            }
        )
    return rows, residuals


def optimum_bands(
    problem: DesignProblem,
    objective: str = "v",
    budget: int | None = None,
    probabilities=DEFAULT_PROBABILITIES,
    progress: bool = False,
) -> dict:
    """A design optimum and how sure it is: :func:`optimise` at the zeta of each chi node (eq. 1.5; the problem's
    medium scaled by :func:`zeta_factors`), and :func:`band` of each variable and of the objective over the nodes.
    Under the 3D law the 3D medium's density is scaled by the same factor: its xi_n is proportional to the density,
    and the density matched to a 2D sand (:meth:`Medium3D.matched`) to that sand's zeta.

    The nominal node (chi = 1.26, zeta factor 1) is the problem itself, so its answer is ``optimise(problem)``'s.
    Returns {"objective", "probabilities", "nodes": [{chi, zeta_factor, x, value, n_evaluations, n_infeasible}],
    "bands": {variable or "value": band}}; a node without a feasible design gives NaN there (and NaN bands).
    """
    rows = []
    sand = problem.conditions.medium
    for chi, factor in zip(chi_nodes(probabilities), zeta_factors(probabilities)):
        conditions = replace(problem.conditions, medium=sand.with_zeta_hat(sand.zeta_hat * factor))
        node = replace(problem, conditions=conditions)
        if problem.force_law == "rft3d":
            medium3d = problem.law3d_medium
            node = replace(node, medium3d=replace(medium3d, density=medium3d.density * factor))
        found = optimise(node, objective, budget, progress=progress)
        x = found.x or {n: math.nan for n in problem.names}
        rows.append(
            {
                "chi": chi,
                "zeta_factor": factor,
                "x": x,
                "value": found.value,
                "n_evaluations": found.n_evaluations,
                "n_infeasible": found.n_infeasible,
            }
        )
    bands = {n: band([r["x"][n] for r in rows], probabilities) for n in problem.names}
    bands["value"] = band([r["value"] for r in rows], probabilities)
    return {"objective": objective, "probabilities": list(probabilities), "nodes": rows, "bands": bands}


def optimum_angle_bands(
    group: str,
    values,
    *,
    length: float,
    mass: float,
    omegas,
    within_deg=(90.0, 270.0),
    tread_width: float = 0.01,
    segments_per_bar: int = 45,
    solver: SolverSettings = SolverSettings(averaging="exact"),
    budget: int = 20,
    probabilities=DEFAULT_PROBABILITIES,
    thesis: dict | None = None,
    threads: int = 1,
) -> list[dict]:
    """The max-velocity and max-power angles of Tables 2.1 (``group`` "length") / 2.2 ("mass") with bands: at
    each node and value the continuous optimum (:func:`optimise`) within ``within_deg`` at each of ``omegas``,
    averaged over the omegas (the thesis averages the grid's argmax over its omegas); ``searches_infeasible``
    counts the infeasible designs the row's searches met (all nodes and omegas)."""
    if group not in ("length", "mass"):
        raise ValueError(f"group = {group!r}: must be 'length' or 'mass'")
    factors = zeta_factors(probabilities)
    bounds = {"bend_angle": (within_deg[0] * DEG, within_deg[1] * DEG)}

    def one(task):
        f, value, omega, objective = task
        problem = DesignProblem(
            "four-spoke",
            bounds,
            Conditions(
                omega=float(omega),
                mass=float(value if group == "mass" else mass),
                width=tread_width,
                medium=GENERIC_SAND.with_zeta_hat(GENERIC_SAND.zeta_hat * f),
            ),
            {"length": float(value if group == "length" else length), "segments_per_bar": segments_per_bar},
            solver,
        )
        found = optimise(problem, objective, budget)
        return (found.x["bend_angle"] if found.x else math.nan), found.n_infeasible

    objectives = ("v", "max_power")
    tasks = list(product(factors, values, omegas, objectives))
    found = np.array(parallel_map(one, tasks, threads)).reshape(len(factors), len(values), len(omegas), 2, 2)
    angles, infeasible = found[..., 0], found[..., 1]
    mean = np.nanmean(angles, axis=2) / DEG  # (node, value, objective)
    rows = []
    for j, value in enumerate(values):
        for k, (name, column) in enumerate((("max_velocity", 0), ("max_power", 1))):
            b = band(mean[:, j, k], probabilities)
            printed = (thesis or {}).get(float(value))
            rows.append(
                {
                    group: float(value),
                    "angle": name,
                    "thesis_deg": printed[column] if printed else math.nan,
                    **{f"{key}_deg" if key != "monotone" else key: v for key, v in b.items()},
                    "searches_infeasible": int(infeasible[:, j, :, k].sum()),
                }
            )
    return rows


def chapter_3_bands(
    probabilities=DEFAULT_PROBABILITIES, wheels=("four_spoke_small", "four_spoke_large"), threads: int = 1
) -> tuple[list[dict], dict]:
    """Chapter 3's predictions (the thesis' mass model and sand) at the measured points with bands; per wheel the
    share of measured means inside the 95% band, and inside it widened by the measurement's printed spread.

    Returns (rows, curves): curves[wheel] holds the measured Dataset and the predictions (node, point)."""
    factors = zeta_factors(probabilities)
    specs = load_wheels()
    rows, curves = [], {}
    for wheel in wheels:
        measured = load_results(wheel)
        loads, drawbars = measured["load"].values, measured["drawbar"].values

        def predict(f, wheel=wheel, loads=loads, drawbars=drawbars):
            medium = GENERIC_SAND.with_zeta_hat(GENERIC_SAND.zeta_hat * f)
            return predict_points(specs[wheel], loads, drawbars, "thesis", medium)

        out = parallel_map(predict, factors, threads)
        # a point is banded only where every node is ok: a transient thesis window (the start-up, at the strongest
        # push in the weaker sands) has about twice the settled power, and would set the band's edge
        settled = np.all(np.array([o["status"] for o in out]) == Status.OK, axis=0)
        v = np.array([np.where(settled, o["v_avg"], np.nan) for o in out])
        p = np.array([np.where(settled, o["power_avg"], np.nan) for o in out])
        curves[wheel] = {"measured": measured, "v": v, "power": p}
        row = {"wheel": wheel, "points": int(loads.size), "points_banded": int(settled.sum()), "samples": len(factors)}
        for name, pred, obs, spread in (
            ("v", v, measured["velocity"].values, measured["velocity_spread"].values),
            ("power", p, measured["power"].values, measured["power_spread"].values),
        ):
            b = [band(pred[:, i], probabilities) for i in range(loads.size)]
            lo = np.array([x["low_95"] for x in b])
            hi = np.array([x["high_95"] for x in b])
            nominal = np.array([x["nominal"] for x in b])
            has = np.isfinite(lo) & np.isfinite(hi)  # shares over the banded points (NaN without a 95% band)
            share = lambda inside, has=has: float(np.mean(inside[has])) if has.any() else math.nan  # noqa: E731
            row[f"{name}_inside_95"] = share((obs >= lo) & (obs <= hi))
            row[f"{name}_inside_95_with_spread"] = share((obs + spread >= lo) & (obs - spread <= hi))
            row[f"{name}_inside_nominal_with_spread"] = float(
                np.mean(np.abs(obs - nominal)[settled] <= spread[settled])
            )
            row[f"{name}_band_half_width_percent"] = (
                float(np.nanmedian(50.0 * (hi - lo)[has] / np.abs(nominal[has]))) if has.any() else math.nan
            )
            row[f"{name}_monotone_points"] = int(sum(x["monotone"] for x in b))
        rows.append(row)
    return rows, curves
