"""Chapter 3: the sand-bed experiments of Slonaker (2015) against RFT predictions (computations).

The measured tables (3.5, 3.6) and the wheel and test parameters (Tables 3.1-3.4)
live as commented CSV files in ``data/experiments/``; the loaders here return
SI numbers (xarray Datasets with ``units`` attributes, or frozen dataclasses).

Predictions come from :func:`rftcore.sweep`, one batched call per line set, for
two descriptions of the test rig:

* ``thesis``: the wheel's inertial mass is load / g (what the thesis' scaling
  used; section 3.2.1 says the spring "did not change the inertial mass").
* ``rig``: the rig's 15 lb spring (A.1: ``Fspring = 6.80389`` kg) carries part of
  the assembly's weight, so the sand carries only the load while the whole
  assembly accelerates: inertial mass load / g + 6.80389 kg, with
  ``Conditions.spring_mass`` lifting the spring's share off the sand.

Each can run with the thesis' sand (zeta_hat = 2.576 / 9.81, A.1) or with a
zeta fitted to the small four-spoke wheel (:func:`fit_zeta`), validated on the
large one.  Cylinders (Table 3.1) are run as open rims: see
:func:`rftcore.model.geometry.open_rim_cylinder` and docs/experiments.md for why.

:func:`experiment_predictions` runs the whole chapter; the study
(:mod:`rftcore.studies.experiments`) writes ``predictions.nc``, the metrics table
and the figures (:mod:`rftcore.output.figures.experiments`).
"""

from __future__ import annotations

import csv
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.similarity import ScaleFactors
from rftcore.api.simulation import parallel_map, sweep
from rftcore.api.trajectory import trajectory_dataset
from rftcore.model.geometry import WheelGeometry, cylinder, four_spoke, open_rim_cylinder
from rftcore.model.media import GENERIC_SAND, THESIS_ZETA_HAT, Medium
from rftcore.model.status import Status, status_summary
from rftcore.model.units import DEG, LBF_IN_N

#: The rig's spring (A.1 ``Fspring = 6.80389`` kg; section 3.1 "a 15 pound spring": 15 * 0.45359237 kg).
SPRING_MASS = 6.80389

#: Scaling constants of section 3.3 (four-spoke) and 3.2 (cylinders).
FOUR_SPOKE_SCALE = ScaleFactors(gravity=1.0, length=1.2, mass=1.44)
CYLINDER_SCALE = ScaleFactors(gravity=1.0, length=1.55, mass=2.4)

#: Polygon edges of the cylinders: v and P change by < 5e-4 relative from 100 to 400 edges (docs/experiments.md).
CYLINDER_SEGMENTS = 200

#: Cylinders settle in power only after about one turn (a crossing-3..6 window would sit in the transient and
#: bias P by ~4%), so they are averaged in exact mode over two turns (three give the same digits); rtol 1e-3 gives
#: the same averages as A.1's 1e-4 to 1e-8 and 5x fewer steps near zero slip.  Settled points need at most 84,036
#: steps (the 315 ok points of the eight default lines); at zero slip the lowest segments stick (the force direction
#: flips with their velocity), the step collapses and the budget ends the point as step_budget instead of spending
#: minutes on it.  Those 16 points spent 42% of the lines' steps at a 150,000 budget, hence 100,000.
CYLINDER_SOLVER = SolverSettings(averaging="exact", exact_turns=2.0, rtol=1e-3, max_steps=100_000)

MASS_MODELS = ("thesis", "rig")
MODELS = ("thesis", "rig", "thesis_fitted_zeta", "rig_fitted_zeta")
MODEL_LONG_NAMES = {
    "thesis": "inertial mass = load / g, thesis sand",
    "rig": "inertial mass = load / g + spring mass, thesis sand",
    "thesis_fitted_zeta": "inertial mass = load / g, zeta fitted to the small four-spoke wheel",
    "rig_fitted_zeta": "inertial mass = load / g + spring mass, zeta fitted to the small four-spoke wheel",
}
WHEELS = ("four_spoke_small", "four_spoke_large", "cylinder_small", "cylinder_large")
MEASURED_WHEELS = {
    "four_spoke_small": "table_3_5_small_four_spoke.csv",
    "four_spoke_large": "table_3_6_large_four_spoke.csv",
}


# --------------------------------------------------------------------------- units


def lbf_to_newton(force_lbf):
    """Pound-force to newton (the thesis prints drawbars in "lbs"); scalars stay floats."""
    return np.asarray(force_lbf, dtype=float) * LBF_IN_N if np.ndim(force_lbf) else float(force_lbf) * LBF_IN_N


def newton_to_lbf(force_n):
    """Newton to pound-force; scalars stay floats."""
    return np.asarray(force_n, dtype=float) / LBF_IN_N if np.ndim(force_n) else float(force_n) / LBF_IN_N


# --------------------------------------------------------------------------- data


def default_data_dir() -> Path:
    """``data/experiments`` of the repository this module sits in."""
    return Path(__file__).resolve().parents[2] / "data" / "experiments"


def read_commented_csv(path) -> list[dict]:
    """Rows of a CSV whose leading ``#`` lines are comments (the files' header blocks)."""
    with open(path, newline="") as fh:
        lines = [line for line in fh if not line.lstrip().startswith("#") and line.strip()]
    return list(csv.DictReader(lines))


def _num(text: str) -> float:
    return float(text) if text.strip() else math.nan


@dataclass(frozen=True)
class ExperimentWheel:
    """One test wheel of Chapter 3 with its test matrix (SI: rad/s, m, N)."""

    name: str
    design: str  # "four-spoke" or "cylinder"
    source: str
    scale: ScaleFactors  # relative to the small wheel of its pair (eq. 2.12)
    omega: float
    length: float  # L (four-spoke) or R (cylinder)
    bend_angle: float  # theta (four-spoke), NaN for cylinders
    chi: float  # 1 for cylinders, NaN for four-spoke
    width: float
    gravity: float
    loads: tuple  # N
    drawbars: tuple  # N, the tested levels (four-spoke, Table 3.4); empty for cylinders
    drawbar_range: tuple  # (min, max) N

    def geometry(self, n_segments: int = CYLINDER_SEGMENTS) -> WheelGeometry:
        if self.design == "four-spoke":
            return four_spoke(self.bend_angle, self.length)  # 45 segments per bar (A.1)
        return open_rim_cylinder(self.length, n_segments)

    def conditions(
        self,
        load: float,
        drawbar: float,
        mass_model: str = "thesis",
        medium: Medium = GENERIC_SAND,
        spring_mass: float = SPRING_MASS,
    ) -> Conditions:
        """Conditions for one test: the sand carries ``load`` (N) under either description of the rig."""
        if mass_model not in MASS_MODELS:
            raise ValueError(f"mass_model = {mass_model!r}: must be one of {MASS_MODELS}")
        if not (math.isfinite(load) and load > 0):
            raise ValueError(f"load = {load!r} N: must be finite and > 0")
        spring = spring_mass if mass_model == "rig" else 0.0
        return Conditions(
            omega=self.omega,
            mass=load / self.gravity + spring,
            width=self.width,
            gravity=self.gravity,
            drawbar=float(drawbar),
            spring_mass=spring,
            medium=medium,
        )


def load_wheels(directory=None) -> dict:
    """{name: ExperimentWheel} from ``wheels.csv`` (Tables 3.1-3.2) and ``test_matrix.csv`` (3.3-3.4, section 3.2)."""
    directory = Path(directory) if directory is not None else default_data_dir()
    matrix = read_commented_csv(directory / "test_matrix.csv")
    wheels = {}
    for row in read_commented_csv(directory / "wheels.csv"):
        name = row["wheel"]
        mine = [r for r in matrix if r["wheel"] == name]
        loads = tuple(float(r["value_SI"]) for r in mine if r["quantity"] == "load")
        drawbars = tuple(float(r["value_SI"]) for r in mine if r["quantity"] == "drawbar")
        lo = [float(r["value_SI"]) for r in mine if r["quantity"] == "drawbar_min"]
        hi = [float(r["value_SI"]) for r in mine if r["quantity"] == "drawbar_max"]
        rng = (lo[0], hi[0]) if lo and hi else (min(drawbars), max(drawbars))
        wheels[name] = ExperimentWheel(
            name=name,
            design=row["design"],
            source=row["source"],
            scale=ScaleFactors(float(row["scale_A"]), float(row["scale_B"]), float(row["scale_C"])),
            omega=float(row["omega_deg_per_s"]) * DEG,
            length=float(row["length_cm"]) / 100.0,
            bend_angle=_num(row["bend_angle_deg"]) * DEG,
            chi=_num(row["chi"]),
            width=float(row["width_cm"]) / 100.0,
            gravity=float(row["gravity_m_per_s2"]),
            loads=loads,
            drawbars=drawbars,
            drawbar_range=rng,
        )
    return wheels


def load_results(wheel: str, directory=None) -> xr.Dataset:
    """Table 3.5 (``four_spoke_small``) or 3.6 (``four_spoke_large``) over ``point``, in SI with units."""
    if wheel not in MEASURED_WHEELS:
        raise ValueError(f"wheel = {wheel!r}: measured tables exist for {sorted(MEASURED_WHEELS)}")
    directory = Path(directory) if directory is not None else default_data_dir()
    rows = read_commented_csv(directory / MEASURED_WHEELS[wheel])
    col = lambda key: np.array([float(r[key]) for r in rows])
    drawbar_lbf = col("drawbar_lbf")

    def var(values, units, long_name):
        return ("point", values, {"units": units, "long_name": long_name})

    return xr.Dataset(
        {
            "load": var(col("load_N"), "N", "vertical load on the sand"),
            "drawbar": var(lbf_to_newton(drawbar_lbf), "N", "drawbar force (positive opposes the motion)"),
            "drawbar_lbf": var(drawbar_lbf, "lbf", "drawbar force as printed"),
            "velocity": var(col("velocity_mean_mm_per_s") / 1e3, "m s-1", "measured mean forward velocity"),
            "velocity_spread": var(col("velocity_spread_mm_per_s") / 1e3, "m s-1", "printed +- of the velocity"),
            "power": var(col("power_mean_W"), "W", "measured mean power"),
            "power_spread": var(col("power_spread_W"), "W", "printed +- of the power"),
            "note": ("point", np.array([r["note"] for r in rows], dtype=object), {"long_name": "reading note"}),
        },
        coords={"point": ("point", np.arange(len(rows)), {"units": "1", "long_name": "table row"})},
        attrs={
            "wheel": wheel,
            "source": f"Slonaker 2015, Table {'3.5' if wheel.endswith('small') else '3.6'}",
            "file": MEASURED_WHEELS[wheel],
        },
    )


# --------------------------------------------------------------------------- predictions


def default_solver(wheel: ExperimentWheel) -> SolverSettings:
    """A.1's settings and the thesis' crossing-3..6 average for four-spoke wheels; CYLINDER_SOLVER for cylinders."""
    return SolverSettings() if wheel.design == "four-spoke" else CYLINDER_SOLVER


def _log(message: str):
    print(f"rftcore.analysis.experiments: {message}", file=sys.stderr, flush=True)


def predict_many(
    requests, solver: SolverSettings, threads: int = 1, label: str | None = None, n_segments: int = CYLINDER_SEGMENTS
) -> list[dict]:
    """Several :func:`predict_points` requests in one batched sweep (the threads stay busy to its end).

    ``requests``: (wheel, loads, drawbars, mass_model, medium) tuples, loads and drawbars (N) broadcast together.
    Returns one {field: array shaped like the broadcast loads} per request; a point's numbers do not depend on the
    batch it runs in.
    """
    geometries, conds, shapes, built = [], [], [], {}
    for wheel, loads, drawbars, mass_model, medium in requests:
        loads, drawbars = np.broadcast_arrays(
            np.atleast_1d(np.asarray(loads, dtype=float)), np.atleast_1d(np.asarray(drawbars, dtype=float))
        )
        if wheel.name not in built:  # one geometry object per wheel: the sweep packs it once
            built[wheel.name] = wheel.geometry(n_segments)
        conds += [
            wheel.conditions(float(f), float(d), mass_model, medium) for f, d in zip(loads.ravel(), drawbars.ravel())
        ]
        geometries += [built[wheel.name]] * loads.size
        shapes.append(loads.shape)
    t0 = time.perf_counter()
    out = sweep(geometries, conds, solver, threads=threads)
    if label is not None:
        _log(f"{label}: {len(conds)} points in {time.perf_counter() - t0:.1f} s ({status_summary(out['status'])})")
    results, start = [], 0
    for shape in shapes:
        stop = start + math.prod(shape)
        results.append({k: v[start:stop].reshape(shape) for k, v in out.items()})
        start = stop
    return results


def predict_points(
    wheel: ExperimentWheel,
    loads,
    drawbars,
    mass_model: str = "thesis",
    medium: Medium = GENERIC_SAND,
    solver: SolverSettings | None = None,
    threads: int = 1,
    label: str | None = None,
    n_segments: int = CYLINDER_SEGMENTS,
) -> dict:
    """Steady state at paired (load, drawbar) points (N), one batched sweep; {field: array} as ``sweep``."""
    solver = solver or default_solver(wheel)
    return predict_many([(wheel, loads, drawbars, mass_model, medium)], solver, threads, label, n_segments)[0]


def predict_lines(
    wheel: ExperimentWheel,
    loads,
    drawbars,
    mass_model: str = "thesis",
    medium: Medium = GENERIC_SAND,
    solver: SolverSettings | None = None,
    threads: int = 1,
    label: str | None = None,
    n_segments: int = CYLINDER_SEGMENTS,
) -> dict:
    """Prediction lines: every load with every drawbar, arrays of shape (n_load, n_drawbar)."""
    return predict_points(wheel, *line_grid(loads, drawbars), mass_model, medium, solver, threads, label, n_segments)


def line_grid(loads, drawbars) -> tuple[np.ndarray, np.ndarray]:
    """(loads, drawbars) of every load with every drawbar, each of shape (n_load, n_drawbar)."""
    return tuple(np.meshgrid(np.asarray(loads, float), np.asarray(drawbars, float), indexing="ij"))


def drawbar_grid(wheel: ExperimentWheel, n: int, small: ExperimentWheel | None = None) -> np.ndarray:
    """Drawbars for lines: the tested range; for a large four-spoke wheel, the small grid times C A (eq. 2.13)."""
    if n < 2:
        raise ValueError(f"n = {n!r}: need at least 2 drawbar values")
    if small is not None:
        return drawbar_grid(small, n) * wheel.scale.drawbar / small.scale.drawbar
    return np.linspace(wheel.drawbar_range[0], wheel.drawbar_range[1], n)


# --------------------------------------------------------------------------- metrics


def point_metrics(measured: xr.Dataset, v_pred, p_pred) -> dict:
    """Errors of predictions at the measured points.

    bias = mean(measured - predicted): positive means the measurements lie above
    the prediction (the thesis' wording).  ``within`` is the share of points
    whose measured mean lies within its printed spread of the prediction.
    """
    v, sv = measured["velocity"].values, measured["velocity_spread"].values
    p, sp = measured["power"].values, measured["power_spread"].values
    v_pred, p_pred = np.asarray(v_pred, float), np.asarray(p_pred, float)
    ok = np.isfinite(v_pred) & np.isfinite(p_pred)
    dv, dp = (v - v_pred)[ok], (p - p_pred)[ok]
    n = int(ok.sum())
    nan = math.nan
    return {
        "n_points": int(v.shape[0]),
        "n_predicted": n,
        "v_rmse": float(np.sqrt(np.mean(dv**2))) if n else nan,
        "v_bias": float(np.mean(dv)) if n else nan,
        "v_within_spread": float(np.mean(np.abs(dv) <= sv[ok])) if n else nan,
        "v_share_measured_above": float(np.mean(dv > 0)) if n else nan,
        "p_rmse": float(np.sqrt(np.mean(dp**2))) if n else nan,
        "p_bias": float(np.mean(dp)) if n else nan,
        "p_within_spread": float(np.mean(np.abs(dp) <= sp[ok])) if n else nan,
        "p_share_measured_below": float(np.mean(dp < 0)) if n else nan,
    }


def misfit(measured: xr.Dataset, v_pred, p_pred) -> float:
    """Fit objective: mean squared residual of v and of P, each over the RMS of its measurements."""
    v, p = measured["velocity"].values, measured["power"].values
    v_pred, p_pred = np.asarray(v_pred, float), np.asarray(p_pred, float)
    if not (np.all(np.isfinite(v_pred)) and np.all(np.isfinite(p_pred))):
        return 1e6  # a failed point: worse than any finite fit
    rv = (v_pred - v) / np.sqrt(np.mean(v**2))
    rp = (p_pred - p) / np.sqrt(np.mean(p**2))
    return float(np.mean(rv**2) + np.mean(rp**2))


@dataclass(frozen=True)
class ZetaFit:
    """A one-parameter fit of the sand: zeta_hat = multiplier * 2.576 / 9.81."""

    wheel: str
    mass_model: str
    multiplier: float
    zeta_hat: float
    objective: float
    objective_at_thesis_zeta: float
    n_evaluations: int
    scan_multipliers: tuple
    scan_objectives: tuple
    # multiplier -> the sweep at the measured points ({field: array}), kept so that they are not run again
    evaluations: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def medium(self) -> Medium:
        return GENERIC_SAND.with_zeta_hat(self.zeta_hat)


def fit_zeta(
    wheel: ExperimentWheel,
    measured: xr.Dataset,
    mass_model: str = "rig",
    bounds=(0.03, 3.0),
    n_scan: int = 9,
    xatol: float = 0.01,
    solver: SolverSettings | None = None,
    threads: int = 1,
    verbose: bool = False,
) -> ZetaFit:
    """Fit a multiplier k on the thesis' zeta_hat to one wheel's table (:func:`misfit`).

    The objective is not smooth in k (the gait of a four-spoke wheel changes
    with sinkage), so a log-spaced scan of ``n_scan`` values over ``bounds``
    brackets the best one and a bounded Brent search (``xatol`` in ln k) refines
    it between the scan's neighbours.  The scan and k = 1 (the thesis' sand, reported beside the fit) run as one
    batched sweep, each step of the search as one more.
    """
    from scipy.optimize import minimize_scalar

    lo, hi = bounds
    if not (0 < lo < 1 < hi):
        raise ValueError(f"bounds = {bounds!r}: need 0 < low < 1 < high (the thesis' sand inside)")
    loads, drawbars = measured["load"].values, measured["drawbar"].values
    cache, evaluations = {}, {}

    def sand(k):
        return GENERIC_SAND.with_zeta_hat(k * THESIS_ZETA_HAT)

    def record(k, out):
        evaluations[k] = out
        cache[k] = misfit(measured, out["v_avg"], out["power_avg"])

    def objective(u):
        k = math.exp(u)
        if k not in cache:
            t0 = time.perf_counter()
            record(k, predict_points(wheel, loads, drawbars, mass_model, sand(k), solver, threads))
            if verbose:
                _log(
                    f"fit zeta ({wheel.name}, {mass_model} mass model): k = {k:.4f}, {loads.size} points in "
                    f"{time.perf_counter() - t0:.1f} s ({status_summary(evaluations[k]['status'])}), "
                    f"objective {cache[k]:.5f}"
                )
        return cache[k]

    scan = np.linspace(math.log(lo), math.log(hi), n_scan)
    # the scan and the thesis' sand (k = 1) in one batched sweep; the search's points then one sweep each
    batch_k = [math.exp(u) for u in scan] + [1.0]
    t0 = time.perf_counter()
    requests = [(wheel, loads, drawbars, mass_model, sand(k)) for k in batch_k]
    for k, out in zip(batch_k, predict_many(requests, solver or default_solver(wheel), threads)):
        record(k, out)
    if verbose:
        _log(
            f"fit zeta ({wheel.name}, {mass_model} mass model): scan of {len(batch_k)} multipliers, "
            f"{len(requests) * loads.size} points in {time.perf_counter() - t0:.1f} s, best objective "
            f"{min(cache.values()):.5f}"
        )
    values = np.array([objective(u) for u in scan])
    best = int(np.argmin(values))
    a, b = scan[max(best - 1, 0)], scan[min(best + 1, n_scan - 1)]
    res = minimize_scalar(objective, bounds=(a, b), method="bounded", options={"xatol": xatol})
    u_best = res.x if res.fun <= values[best] else scan[best]
    k = math.exp(u_best)
    return ZetaFit(
        wheel=wheel.name,
        mass_model=mass_model,
        multiplier=k,
        zeta_hat=k * THESIS_ZETA_HAT,
        objective=float(objective(u_best)),
        objective_at_thesis_zeta=float(objective(0.0)),
        n_evaluations=len(cache),
        scan_multipliers=tuple(np.exp(scan)),
        scan_objectives=tuple(values),
        evaluations=evaluations,
    )


def scaled_collapse(small: xr.Dataset, large: xr.Dataset, factors: ScaleFactors = FOUR_SPOKE_SCALE) -> dict:
    """The small wheel's measurements mapped to the large scale (eqs. 2.13-2.15), matched row by row.

    Rows pair by table order; the pairing is checked (loads and drawbars
    within 1%).  Returns scaled arrays and the differences scaled - large, also in
    units of the combined spread.
    """
    force = factors.mass * factors.gravity  # loads and drawbars (eq. 2.13)
    s_load, s_db = small["load"].values * force, small["drawbar"].values * force
    l_load, l_db = large["load"].values, large["drawbar"].values
    if s_load.shape != l_load.shape or not (
        np.allclose(s_load, l_load, rtol=1e-2) and np.allclose(s_db, l_db, rtol=1e-2, atol=1e-9)
    ):
        raise ValueError("the small and large tables do not pair row by row under the scale factors")
    v, sv = small["velocity"].values * factors.velocity, small["velocity_spread"].values * factors.velocity
    p, sp = small["power"].values * factors.power, small["power_spread"].values * factors.power
    dv, dp = v - large["velocity"].values, p - large["power"].values
    cv, cp = np.hypot(sv, large["velocity_spread"].values), np.hypot(sp, large["power_spread"].values)
    return {
        "load": s_load,
        "drawbar": s_db,
        "velocity": v,
        "velocity_spread": sv,
        "power": p,
        "power_spread": sp,
        "dv": dv,
        "dp": dp,
        "dv_sigma": dv / cv,
        "dp_sigma": dp / cp,
        "v_rms": float(np.sqrt(np.mean(dv**2))),
        "v_bias": float(np.mean(dv)),
        "p_rms": float(np.sqrt(np.mean(dp**2))),
        "p_bias": float(np.mean(dp)),
        "v_within": float(np.mean(np.abs(dv) <= cv)),
        "p_within": float(np.mean(np.abs(dp) <= cp)),
    }


# --------------------------------------------------------------------------- cylinder treatments (evidence)


def cylinder_treatments(
    wheel: ExperimentWheel,
    load: float,
    drawbar: float = 0.0,
    smoothings=(3e-2, 1e-2),
    n_segments: int = CYLINDER_SEGMENTS,
    duration: float | None = None,
    threads: int = 1,
) -> list[dict]:
    """Evidence for the cylinder treatment: one condition under each contact rule.

    ``thesis rule`` (solid, n.v > 0 step), ``ramp eps`` (solid, contact_smoothing
    eps m/s) and ``open rim``.  The ramps reach no periodic state with crossings,
    so every row is the mean over the second half of a ``duration`` run (two
    turns by default) from the trajectory: v = dx/dt, P = dE/dt.  The runs share
    ``threads`` threads; ``seconds`` is each run's own wall time.
    """
    duration = duration or 4.0 * math.pi / wheel.omega
    solid = cylinder(wheel.length, n_segments)
    cases = [("thesis rule", solid, 0.0)] + [(f"ramp {eps:g} m/s", solid, eps) for eps in smoothings]
    cases.append(("open rim", open_rim_cylinder(wheel.length, n_segments), 0.0))
    return parallel_map(lambda case: _treatment_row(wheel, load, drawbar, duration, *case), cases, threads)


def _treatment_row(wheel, load, drawbar, duration, name, geometry, eps) -> dict:
    """One row of :func:`cylinder_treatments`."""
    # the thesis rule chatters from the first millisecond: a small budget shows it as well as a large one
    budget = 50_000 if name == "thesis rule" else 400_000
    solver = SolverSettings(duration=duration, contact_smoothing=eps, max_steps=budget)
    t0 = time.perf_counter()
    tr = trajectory_dataset(geometry, wheel.conditions(load, drawbar), solver)
    t, x, e, z = (tr[k].values for k in ("time", "x", "energy", "z"))
    half = t >= 0.5 * t[-1]
    span = t[-1] - t[half][0] if half.sum() > 1 else math.nan
    status = Status(int(tr.attrs["integration_status"])).name.lower()
    return {
        "treatment": name,
        "contact_smoothing": eps,
        "integration_status": status,
        "t_reached": float(t[-1]),
        "v": float((x[-1] - x[half][0]) / span),
        "power": float((e[-1] - e[half][0]) / span),
        "axle_z_end": float(z[-1]),
        "axle_vz_second_half": float((z[-1] - z[half][0]) / span),
        "no_slip_speed": wheel.omega * wheel.length,
        "seconds": time.perf_counter() - t0,
    }


# --------------------------------------------------------------------------- the whole chapter


def model_medium(model: str, fits: dict) -> Medium:
    """The sand of a model: the fitted one (``*_fitted_zeta``) or the thesis' sand."""
    if model.endswith("fitted_zeta"):
        return fits[model.split("_")[0]].medium
    return GENERIC_SAND


def mass_model_of(model: str) -> str:
    """The mass model (``thesis`` or ``rig``) of a model name."""
    return model.split("_")[0]


def inertial_mass(wheel: ExperimentWheel, load: float, model: str) -> float:
    """The inertial mass (kg) of the wheel assembly at ``load`` (N) under a model."""
    return load / wheel.gravity + (SPRING_MASS if mass_model_of(model) == "rig" else 0.0)


METRIC_COLUMNS = (
    "wheel",
    "model",
    "role",
    "zeta_hat",
    "n_points",
    "n_predicted",
    "v_rmse_mm_per_s",
    "v_bias_mm_per_s",
    "v_within_spread",
    "v_share_measured_above",
    "p_rmse_W",
    "p_bias_W",
    "p_within_spread",
    "p_share_measured_below",
)


def metrics_rows(wheels, at_points, measured, fits) -> list[dict]:
    """One row per (measured wheel, model) of :func:`point_metrics` (mm/s for velocities), keys METRIC_COLUMNS."""
    rows = []
    for w in MEASURED_WHEELS:
        for m in MODELS:
            met = point_metrics(measured[w], at_points[(m, w)]["v_avg"], at_points[(m, w)]["power_avg"])
            fitted = m.endswith("fitted_zeta")
            role = "prediction" if not fitted else ("fit" if w == "four_spoke_small" else "validation")
            rows.append(
                {
                    "wheel": w,
                    "model": m,
                    "role": role,
                    "zeta_hat": model_medium(m, fits).zeta_hat,
                    "n_points": met["n_points"],
                    "n_predicted": met["n_predicted"],
                    "v_rmse_mm_per_s": met["v_rmse"] * 1e3,
                    "v_bias_mm_per_s": met["v_bias"] * 1e3,
                    "v_within_spread": met["v_within_spread"],
                    "v_share_measured_above": met["v_share_measured_above"],
                    "p_rmse_W": met["p_rmse"],
                    "p_bias_W": met["p_bias"],
                    "p_within_spread": met["p_within_spread"],
                    "p_share_measured_below": met["p_share_measured_below"],
                }
            )
    return rows


def experiment_predictions(
    threads: int = 1,
    solver: SolverSettings | None = None,
    n_drawbar: int = 21,
    n_drawbar_cylinder: int = 15,
    cylinder_solver: SolverSettings | None = None,
    cylinder_segments: int = CYLINDER_SEGMENTS,
    fit: bool = True,
    fit_bounds=(0.03, 3.0),
    treatments: bool = True,
    data_dir=None,
) -> dict:
    """Chapter 3 end to end, computed: data, fits, prediction lines, predictions at the measured points, metrics.

    ``solver`` applies to the four-spoke sweeps (default: A.1 settings, thesis
    averaging), ``cylinder_solver`` to the cylinders (default CYLINDER_SOLVER).
    With ``fit`` False the fitted-zeta models reuse the thesis sand.  Returns
    {"wheels", "measured", "fits", "lines", "at_points", "collapse",
    "model_collapse", "treatments", "metrics", "four_spoke_solver", "cylinder_solver"}.
    """
    wheels = load_wheels(data_dir)
    measured = {w: load_results(w, data_dir) for w in MEASURED_WHEELS}
    fs_solver = solver or SolverSettings()
    cyl_solver = cylinder_solver or CYLINDER_SOLVER
    solver_of = lambda w: fs_solver if wheels[w].design == "four-spoke" else cyl_solver  # noqa: E731

    fits = {}
    fitted_wheel = "four_spoke_small"
    for mm in MASS_MODELS:
        if fit:
            t0 = time.perf_counter()
            fits[mm] = fit_zeta(
                wheels[fitted_wheel],
                measured[fitted_wheel],
                mm,
                fit_bounds,
                solver=fs_solver,
                threads=threads,
                verbose=True,
            )
            _log(
                f"fit zeta ({mm} mass model) on the small four-spoke wheel: k = {fits[mm].multiplier:.4g} "
                f"({fits[mm].n_evaluations} sweeps, {time.perf_counter() - t0:.1f} s)"
            )
        else:
            fits[mm] = ZetaFit("four_spoke_small", mm, 1.0, THESIS_ZETA_HAT, math.nan, math.nan, 0, (), ())

    grids = {
        "four_spoke_small": drawbar_grid(wheels["four_spoke_small"], n_drawbar),
        "four_spoke_large": drawbar_grid(wheels["four_spoke_large"], n_drawbar, small=wheels["four_spoke_small"]),
        "cylinder_small": drawbar_grid(wheels["cylinder_small"], n_drawbar_cylinder),
        "cylinder_large": drawbar_grid(wheels["cylinder_large"], n_drawbar_cylinder),
    }
    # Every line and measured point in one batched sweep per solver (four-spoke, cylinder); the small wheel's
    # measured points under the fits' sands are the fit's own evaluations, not run again.
    requests = {}  # (kind, model, wheel) -> (wheel spec, loads, drawbars, mass model, medium)
    for w in WHEELS:
        for m in MODELS:
            f, d = line_grid(wheels[w].loads, grids[w])
            requests[("lines", m, w)] = (wheels[w], f, d, mass_model_of(m), model_medium(m, fits))
            fitted_sand = m.endswith("fitted_zeta") or THESIS_ZETA_HAT == GENERIC_SAND.zeta_hat
            if w in measured and not (fit and w == fitted_wheel and fitted_sand):
                points = (measured[w]["load"].values, measured[w]["drawbar"].values)
                requests[("points", m, w)] = (wheels[w], *points, mass_model_of(m), model_medium(m, fits))
    results = {}
    for design in ("four-spoke", "cylinder"):
        keys = [k for k in requests if wheels[k[2]].design == design]
        solver_w = solver_of(next(k[2] for k in keys))
        outs = predict_many(
            [requests[k] for k in keys], solver_w, threads, f"lines and measured points, {design}", cylinder_segments
        )
        results.update(zip(keys, outs))
    lines, at_points = {}, {}
    for w in WHEELS:
        for m in MODELS:
            lines[(m, w)] = {**results[("lines", m, w)], "drawbar": grids[w]}
            _log(f"lines {w}, {m}: {status_summary(lines[(m, w)]['status'])}")
            if ("points", m, w) in results:
                at_points[(m, w)] = results[("points", m, w)]
            elif w in measured:  # the fit ran these very points (its multiplier 1 is the thesis' sand)
                fitted = fits[mass_model_of(m)]
                at_points[(m, w)] = fitted.evaluations[fitted.multiplier if m.endswith("fitted_zeta") else 1.0]

    collapse = scaled_collapse(measured["four_spoke_small"], measured["four_spoke_large"])
    model_collapse = {}
    f = FOUR_SPOKE_SCALE
    for m in MODELS:
        sm, lg = lines[(m, "four_spoke_small")], lines[(m, "four_spoke_large")]
        with np.errstate(invalid="ignore", divide="ignore"):
            model_collapse[m] = (
                float(np.nanmax(np.abs(sm["v_avg"] * f.velocity / lg["v_avg"] - 1))),
                float(np.nanmax(np.abs(sm["power_avg"] * f.power / lg["power_avg"] - 1))),
            )
    evidence = None
    if treatments:
        t0 = time.perf_counter()
        evidence = cylinder_treatments(
            wheels["cylinder_small"], 54.0, 0.0, n_segments=cylinder_segments, threads=threads
        )
        _log(f"cylinder treatments: {len(evidence)} runs in {time.perf_counter() - t0:.1f} s")

    return {
        "wheels": wheels,
        "measured": measured,
        "fits": fits,
        "lines": lines,
        "at_points": at_points,
        "collapse": collapse,
        "model_collapse": model_collapse,
        "treatments": evidence,
        "metrics": metrics_rows(wheels, at_points, measured, fits),
        "four_spoke_solver": fs_solver,
        "cylinder_solver": cyl_solver,
    }
