"""Chapter 3: the sand-bed experiments of Slonaker (2015) against RFT predictions.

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
:func:`open_rim_cylinder` and docs/experiments.md for why.

:func:`write_experiments` writes ``predictions.nc``, the figures and the
metrics table.
"""

from __future__ import annotations

import csv
import datetime as _dt
import json
import math
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import xarray as xr

from rftcore import __version__
from rftcore.geometry import WheelGeometry, cylinder, four_spoke
from rftcore.io import csv_text, format_value, markdown_table, write_netcdf, write_text
from rftcore.media import GENERIC_SAND, THESIS_ZETA_HAT, Medium
from rftcore.scaling import ScaleFactors
from rftcore.simulate import Conditions, SolverSettings, sweep
from rftcore.status import Status, flag_meanings, status_summary

#: N per lbf (international pound-force: 0.45359237 kg * 9.80665 m/s^2, exact).
LBF_IN_N = 4.4482216152605

#: The rig's spring (A.1 ``Fspring = 6.80389`` kg; section 3.1 "a 15 pound spring": 15 * 0.45359237 kg).
SPRING_MASS = 6.80389

#: Scaling constants of section 3.3 (four-spoke) and 3.2 (cylinders).
FOUR_SPOKE_SCALE = ScaleFactors(gravity=1.0, length=1.2, mass=1.44)
CYLINDER_SCALE = ScaleFactors(gravity=1.0, length=1.55, mass=2.4)

#: Polygon edges of the cylinders: v and P change by < 5e-4 relative from 100 to 400 edges (docs/experiments.md).
CYLINDER_SEGMENTS = 200

#: Cylinders settle in power only after about one turn (a crossing-3..6 window would sit in the transient and
#: bias P by ~4%), so they are averaged in exact mode over two turns (three give the same digits); rtol 1e-3 gives
#: the same averages as A.1's 1e-4 to 1e-8 and 5x fewer steps near zero slip.  Settled points need < 9e4 steps;
#: at zero slip the lowest segments stick (the force direction flips with their velocity), the step collapses and
#: the budget ends the point as step_budget instead of spending minutes on it.
CYLINDER_SOLVER = SolverSettings(averaging="exact", exact_turns=2.0, rtol=1e-3, max_steps=150_000)

MASS_MODELS = ("thesis", "rig")
MODELS = ("thesis", "rig", "thesis_fitted_zeta", "rig_fitted_zeta")
MODEL_LONG_NAMES = {
    "thesis": "inertial mass = load / g, thesis sand",
    "rig": "inertial mass = load / g + spring mass, thesis sand",
    "thesis_fitted_zeta": "inertial mass = load / g, zeta fitted to the small four-spoke wheel",
    "rig_fitted_zeta": "inertial mass = load / g + spring mass, zeta fitted to the small four-spoke wheel",
}
WHEELS = ("four_spoke_small", "four_spoke_large", "cylinder_small", "cylinder_large")
MEASURED_WHEELS = {"four_spoke_small": "table_3_5_small_four_spoke.csv", "four_spoke_large": "table_3_6_large_four_spoke.csv"}

DEG = math.pi / 180.0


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
    return Path(__file__).resolve().parent.parent / "data" / "experiments"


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

    def conditions(self, load: float, drawbar: float, mass_model: str = "thesis", medium: Medium = GENERIC_SAND,
                   spring_mass: float = SPRING_MASS) -> Conditions:
        """Conditions for one test: the sand carries ``load`` (N) under either description of the rig."""
        if mass_model not in MASS_MODELS:
            raise ValueError(f"mass_model = {mass_model!r}: must be one of {MASS_MODELS}")
        if not (math.isfinite(load) and load > 0):
            raise ValueError(f"load = {load!r} N: must be finite and > 0")
        spring = spring_mass if mass_model == "rig" else 0.0
        return Conditions(omega=self.omega, mass=load / self.gravity + spring, width=self.width, gravity=self.gravity,
                          drawbar=float(drawbar), spring_mass=spring, medium=medium)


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
            name=name, design=row["design"], source=row["source"],
            scale=ScaleFactors(float(row["scale_A"]), float(row["scale_B"]), float(row["scale_C"])),
            omega=float(row["omega_deg_per_s"]) * DEG, length=float(row["length_cm"]) / 100.0,
            bend_angle=_num(row["bend_angle_deg"]) * DEG, chi=_num(row["chi"]), width=float(row["width_cm"]) / 100.0,
            gravity=float(row["gravity_m_per_s2"]), loads=loads, drawbars=drawbars, drawbar_range=rng)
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
        attrs={"wheel": wheel, "source": f"Slonaker 2015, Table {'3.5' if wheel.endswith('small') else '3.6'}",
               "file": MEASURED_WHEELS[wheel]},
    )


# --------------------------------------------------------------------------- the cylinder treatment


def open_rim_cylinder(radius: float, n_segments: int = CYLINDER_SEGMENTS) -> WheelGeometry:
    """A cylinder whose buried rim segments all feel RFT stresses (no n.v > 0 rule).

    Under the thesis' solid-wheel rule a polygon turning about its centre has
    n.v independent of the rotation at every edge midpoint, so the spinning
    cylinder gets no drive and stays put; a smoothed rule only leaks force in
    proportion to its ramp width (docs/experiments.md).  While the axle is above
    the surface every buried rim segment faces down into the bed (n_z < 0): the
    arc a loaded wheel presses on whatever its velocity.  Counting all of it is
    the treatment; it over-counts the arc behind the lowest point, which a real
    wheel partly leaves.
    """
    g = cylinder(radius, n_segments)
    return replace(g, solid=False, parameters={**g.parameters, "contact": "open rim"})


# --------------------------------------------------------------------------- predictions


def default_solver(wheel: ExperimentWheel) -> SolverSettings:
    """A.1's settings and the thesis' crossing-3..6 average for four-spoke wheels; CYLINDER_SOLVER for cylinders."""
    return SolverSettings() if wheel.design == "four-spoke" else CYLINDER_SOLVER


def _log(message: str):
    print(f"rftcore.experiments: {message}", file=sys.stderr, flush=True)


def predict_points(wheel: ExperimentWheel, loads, drawbars, mass_model: str = "thesis", medium: Medium = GENERIC_SAND,
                   solver: SolverSettings | None = None, threads: int = 1, label: str | None = None,
                   n_segments: int = CYLINDER_SEGMENTS) -> dict:
    """Steady state at paired (load, drawbar) points (N), one batched sweep; {field: array} as ``sweep``."""
    loads = np.atleast_1d(np.asarray(loads, dtype=float))
    drawbars = np.atleast_1d(np.asarray(drawbars, dtype=float))
    loads, drawbars = np.broadcast_arrays(loads, drawbars)
    solver = solver or default_solver(wheel)
    conds = [wheel.conditions(float(l), float(d), mass_model, medium) for l, d in zip(loads.ravel(), drawbars.ravel())]
    t0 = time.perf_counter()
    out = sweep(wheel.geometry(n_segments), conds, solver, threads=threads)
    if label is not None:
        _log(f"{label}: {len(conds)} points in {time.perf_counter() - t0:.1f} s ({status_summary(out['status'])})")
    return {k: v.reshape(loads.shape) for k, v in out.items()}


def predict_lines(wheel: ExperimentWheel, loads, drawbars, mass_model: str = "thesis", medium: Medium = GENERIC_SAND,
                  solver: SolverSettings | None = None, threads: int = 1, label: str | None = None,
                  n_segments: int = CYLINDER_SEGMENTS) -> dict:
    """Prediction lines: every load with every drawbar, arrays of shape (n_load, n_drawbar)."""
    l, d = np.meshgrid(np.asarray(loads, float), np.asarray(drawbars, float), indexing="ij")
    return predict_points(wheel, l, d, mass_model, medium, solver, threads, label, n_segments)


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

    @property
    def medium(self) -> Medium:
        return GENERIC_SAND.with_zeta_hat(self.zeta_hat)


def fit_zeta(wheel: ExperimentWheel, measured: xr.Dataset, mass_model: str = "rig", bounds=(0.03, 3.0), n_scan: int = 9,
             xatol: float = 0.01, solver: SolverSettings | None = None, threads: int = 1, verbose: bool = False) -> ZetaFit:
    """Fit a multiplier k on the thesis' zeta_hat to one wheel's table (:func:`misfit`).

    The objective is not smooth in k (the gait of a four-spoke wheel changes
    with sinkage), so a log-spaced scan of ``n_scan`` values over ``bounds``
    brackets the best one and a bounded Brent search (``xatol`` in ln k) refines
    it between the scan's neighbours.  Each evaluation is one batched sweep.
    """
    from scipy.optimize import minimize_scalar

    lo, hi = bounds
    if not (0 < lo < 1 < hi):
        raise ValueError(f"bounds = {bounds!r}: need 0 < low < 1 < high (the thesis' sand inside)")
    loads, drawbars = measured["load"].values, measured["drawbar"].values
    cache = {}

    def objective(u):
        k = math.exp(u)
        if k not in cache:
            t0 = time.perf_counter()
            out = predict_points(wheel, loads, drawbars, mass_model, GENERIC_SAND.with_zeta_hat(k * THESIS_ZETA_HAT), solver, threads)
            cache[k] = misfit(measured, out["v_avg"], out["power_avg"])
            if verbose:
                _log(f"fit zeta ({wheel.name}, {mass_model} mass model): k = {k:.4f}, {loads.size} points in "
                     f"{time.perf_counter() - t0:.1f} s ({status_summary(out['status'])}), objective {cache[k]:.5f}")
        return cache[k]

    scan = np.linspace(math.log(lo), math.log(hi), n_scan)
    values = np.array([objective(u) for u in scan])
    best = int(np.argmin(values))
    a, b = scan[max(best - 1, 0)], scan[min(best + 1, n_scan - 1)]
    res = minimize_scalar(objective, bounds=(a, b), method="bounded", options={"xatol": xatol})
    u_best = res.x if res.fun <= values[best] else scan[best]
    k = math.exp(u_best)
    return ZetaFit(wheel=wheel.name, mass_model=mass_model, multiplier=k, zeta_hat=k * THESIS_ZETA_HAT,
                   objective=float(objective(u_best)), objective_at_thesis_zeta=float(objective(0.0)),
                   n_evaluations=len(cache), scan_multipliers=tuple(np.exp(scan)), scan_objectives=tuple(values))


def scaled_collapse(small: xr.Dataset, large: xr.Dataset, factors: ScaleFactors = FOUR_SPOKE_SCALE) -> dict:
    """The small wheel's measurements mapped to the large scale (eqs. 2.13-2.15), matched row by row.

    Rows pair by table order; the pairing is checked (loads and drawbars
    within 1%).  Returns scaled arrays and the differences scaled - large, also in
    units of the combined spread.
    """
    force = factors.mass * factors.gravity  # loads and drawbars (eq. 2.13)
    s_load, s_db = small["load"].values * force, small["drawbar"].values * force
    l_load, l_db = large["load"].values, large["drawbar"].values
    if s_load.shape != l_load.shape or not (np.allclose(s_load, l_load, rtol=1e-2)
                                            and np.allclose(s_db, l_db, rtol=1e-2, atol=1e-9)):
        raise ValueError("the small and large tables do not pair row by row under the scale factors")
    v, sv = small["velocity"].values * factors.velocity, small["velocity_spread"].values * factors.velocity
    p, sp = small["power"].values * factors.power, small["power_spread"].values * factors.power
    dv, dp = v - large["velocity"].values, p - large["power"].values
    cv, cp = np.hypot(sv, large["velocity_spread"].values), np.hypot(sp, large["power_spread"].values)
    return {
        "load": s_load, "drawbar": s_db, "velocity": v, "velocity_spread": sv, "power": p, "power_spread": sp,
        "dv": dv, "dp": dp, "dv_sigma": dv / cv, "dp_sigma": dp / cp,
        "v_rms": float(np.sqrt(np.mean(dv**2))), "v_bias": float(np.mean(dv)),
        "p_rms": float(np.sqrt(np.mean(dp**2))), "p_bias": float(np.mean(dp)),
        "v_within": float(np.mean(np.abs(dv) <= cv)), "p_within": float(np.mean(np.abs(dp) <= cp)),
    }


# --------------------------------------------------------------------------- cylinder treatments (evidence)


def cylinder_treatments(wheel: ExperimentWheel, load: float, drawbar: float = 0.0, smoothings=(3e-2, 1e-2),
                        n_segments: int = CYLINDER_SEGMENTS, duration: float | None = None) -> list[dict]:
    """Evidence for the cylinder treatment: one condition under each contact rule.

    ``thesis rule`` (solid, n.v > 0 step), ``ramp eps`` (solid, contact_smoothing
    eps m/s) and ``open rim``.  The ramps reach no periodic state with crossings,
    so every row is the mean over the second half of a ``duration`` run (two
    turns by default) from the trajectory: v = dx/dt, P = dE/dt.
    """
    from rftcore.trajectory import trajectory_dataset

    duration = duration or 4.0 * math.pi / wheel.omega
    solid = cylinder(wheel.length, n_segments)
    cases = [("thesis rule", solid, 0.0)] + [(f"ramp {eps:g} m/s", solid, eps) for eps in smoothings]
    cases.append(("open rim", open_rim_cylinder(wheel.length, n_segments), 0.0))
    rows = []
    for name, geometry, eps in cases:
        # the thesis rule chatters from the first millisecond: a small budget shows it as well as a large one
        budget = 50_000 if name == "thesis rule" else 400_000
        solver = SolverSettings(duration=duration, contact_smoothing=eps, max_steps=budget)
        t0 = time.perf_counter()
        tr = trajectory_dataset(geometry, wheel.conditions(load, drawbar), solver)
        t, x, e, z = (tr[k].values for k in ("time", "x", "energy", "z"))
        half = t >= 0.5 * t[-1]
        span = t[-1] - t[half][0] if half.sum() > 1 else math.nan
        rows.append({
            "treatment": name, "contact_smoothing": eps, "integration_status": Status(int(tr.attrs["integration_status"])).name.lower(),
            "t_reached": float(t[-1]), "v": float((x[-1] - x[half][0]) / span), "power": float((e[-1] - e[half][0]) / span),
            "axle_z_end": float(z[-1]), "axle_vz_second_half": float((z[-1] - z[half][0]) / span),
            "no_slip_speed": wheel.omega * wheel.length, "seconds": time.perf_counter() - t0,
        })
    return rows


# --------------------------------------------------------------------------- driver


def _model_medium(model: str, fits: dict) -> Medium:
    if model.endswith("fitted_zeta"):
        return fits[model.split("_")[0]].medium
    return GENERIC_SAND


def _mass_model(model: str) -> str:
    return model.split("_")[0]


def _inertial_mass(wheel: ExperimentWheel, load: float, model: str) -> float:
    return load / wheel.gravity + (SPRING_MASS if _mass_model(model) == "rig" else 0.0)


def _attrs_var(dims, values, units, long_name, **extra):
    return (dims, values, {"units": units, "long_name": long_name, **extra})


def predictions_dataset(wheels: dict, lines: dict, at_points: dict, measured: dict, fits: dict, config: dict) -> xr.Dataset:
    """The NetCDF product: lines over (model, wheel, load, drawbar), and the measured points over (wheel, point)."""
    n_load = max(len(wheels[w].loads) for w in WHEELS)
    n_db = max(lines[(MODELS[0], w)]["v_avg"].shape[1] for w in WHEELS)
    n_pt = max(measured[w].sizes["point"] for w in MEASURED_WHEELS)
    shape = (len(MODELS), len(WHEELS), n_load, n_db)
    fields = {"v_avg": np.full(shape, np.nan), "power_avg": np.full(shape, np.nan), "slip": np.full(shape, np.nan),
              "sinkage_avg": np.full(shape, np.nan), "axle_height_avg": np.full(shape, np.nan)}
    status = np.full(shape, -1, dtype=np.int16)
    load = np.full((len(WHEELS), n_load), np.nan)
    drawbar = np.full((len(WHEELS), n_db), np.nan)
    mass = np.full((len(MODELS), len(WHEELS), n_load), np.nan)
    for j, w in enumerate(WHEELS):
        load[j, :len(wheels[w].loads)] = wheels[w].loads
        for i, m in enumerate(MODELS):
            out = lines[(m, w)]
            a, b = out["v_avg"].shape
            for k in fields:
                fields[k][i, j, :a, :b] = out[k]
            status[i, j, :a, :b] = out["status"]
            drawbar[j, :b] = out["drawbar"]
            mass[i, j, :a] = [_inertial_mass(wheels[w], l, m) for l in wheels[w].loads]
    mshape = (len(WHEELS), n_pt)
    meas = {k: np.full(mshape, np.nan) for k in ("load", "drawbar", "velocity", "velocity_spread", "power", "power_spread")}
    pv = np.full((len(MODELS), len(WHEELS), n_pt), np.nan)
    pp = np.full_like(pv, np.nan)
    for j, w in enumerate(WHEELS):
        if w not in measured:
            continue
        n = measured[w].sizes["point"]
        for k in meas:
            meas[k][j, :n] = measured[w][k].values
        for i, m in enumerate(MODELS):
            pv[i, j, :n] = at_points[(m, w)]["v_avg"]
            pp[i, j, :n] = at_points[(m, w)]["power_avg"]
    dims4 = ("model", "wheel", "load", "drawbar")
    zeta = np.array([_model_medium(m, fits).zeta_hat for m in MODELS])
    now = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    ds = xr.Dataset(
        {
            "velocity": _attrs_var(dims4, fields["v_avg"], "m s-1", "predicted mean forward axle velocity"),
            "power": _attrs_var(dims4, fields["power_avg"], "W", "predicted mean power dissipated (omega torque)"),
            "slip": _attrs_var(dims4, fields["slip"], "1", "slip, 1 - v / (omega R_outer)"),
            "sinkage": _attrs_var(dims4, fields["sinkage_avg"], "m", "mean depth of the lowest body point"),
            "axle_height": _attrs_var(dims4, fields["axle_height_avg"], "m", "mean axle height above the sand surface"),
            "status": _attrs_var(dims4, status, "1", "simulation status (-1: no such line)",
                                 flag_values=np.arange(len(Status), dtype=np.int16), flag_meanings=flag_meanings()),
            "inertial_mass": _attrs_var(("model", "wheel", "load"), mass, "kg", "inertial mass of the wheel assembly"),
            "zeta_hat": _attrs_var(("model",), zeta, "1", "sand scale factor zeta_hat (eq. 2.9, zeta = g zeta_hat)"),
            "measured_load": _attrs_var(("wheel", "point"), meas["load"], "N", "load of the measured point"),
            "measured_drawbar": _attrs_var(("wheel", "point"), meas["drawbar"], "N", "drawbar of the measured point"),
            "measured_velocity": _attrs_var(("wheel", "point"), meas["velocity"], "m s-1", "measured mean velocity (Tables 3.5-3.6)"),
            "measured_velocity_spread": _attrs_var(("wheel", "point"), meas["velocity_spread"], "m s-1", "printed +- of the measured velocity"),
            "measured_power": _attrs_var(("wheel", "point"), meas["power"], "W", "measured mean power (Tables 3.5-3.6)"),
            "measured_power_spread": _attrs_var(("wheel", "point"), meas["power_spread"], "W", "printed +- of the measured power"),
            "predicted_velocity_at_point": _attrs_var(("model", "wheel", "point"), pv, "m s-1", "predicted velocity at the measured point"),
            "predicted_power_at_point": _attrs_var(("model", "wheel", "point"), pp, "W", "predicted power at the measured point"),
        },
        coords={
            "model": ("model", np.arange(len(MODELS)), {"units": "1", "long_name": "rig model index"}),
            "model_name": ("model", np.array(MODELS, dtype=object), {"long_name": "rig model"}),
            "model_description": ("model", np.array([MODEL_LONG_NAMES[m] for m in MODELS], dtype=object), {"long_name": "rig model description"}),
            "wheel": ("wheel", np.arange(len(WHEELS)), {"units": "1", "long_name": "wheel index"}),
            "wheel_name": ("wheel", np.array(WHEELS, dtype=object), {"long_name": "wheel"}),
            "load": ("load", np.arange(n_load), {"units": "1", "long_name": "load index"}),
            "drawbar": ("drawbar", np.arange(n_db), {"units": "1", "long_name": "drawbar index"}),
            "point": ("point", np.arange(n_pt), {"units": "1", "long_name": "row of Table 3.5 / 3.6"}),
            "load_force": (("wheel", "load"), load, {"units": "N", "long_name": "vertical load on the sand"}),
            "drawbar_force": (("wheel", "drawbar"), drawbar, {"units": "N", "long_name": "drawbar force (positive opposes the motion)"}),
        },
        attrs={
            "Conventions": "CF-1.10",
            "title": "RFT predictions for the sand-bed experiments of Slonaker (2015), Chapter 3",
            "institution": "rftcore (open reproduction of Slonaker 2015, MIT)",
            "source": f"rftcore {__version__} (rftcore.experiments)",
            "history": f"{now} created by rftcore.experiments.write_experiments",
            "references": "C. Slonaker, Wheel Design Optimization for Locomotion in Granular Beds using RFT, MIT BSc thesis 2015 "
                          "(Tables 3.1-3.6, A.1); Li, Zhang & Goldman, Science 339 (2013) 1408",
            "comment": "Cylinders are open rims (every buried rim segment feels RFT stress); see docs/experiments.md. "
                       "Rig model: inertial mass load/g + spring mass (A.1 Fspring), the sand carries the load.",
            "spring_mass_kg": SPRING_MASS,
            "thesis_zeta_hat": THESIS_ZETA_HAT,
            **{f"fit_{name}_{k}": v for name, f in fits.items() for k, v in
               (("multiplier", f.multiplier), ("zeta_hat", f.zeta_hat), ("objective", f.objective),
                ("objective_at_thesis_zeta", f.objective_at_thesis_zeta), ("n_evaluations", f.n_evaluations))},
            "config_json": json.dumps(config, sort_keys=True),
        },
    )
    return ds


METRIC_COLUMNS = ("wheel", "model", "role", "zeta_hat", "n_points", "n_predicted", "v_rmse_mm_per_s", "v_bias_mm_per_s",
                  "v_within_spread", "v_share_measured_above", "p_rmse_W", "p_bias_W", "p_within_spread",
                  "p_share_measured_below")


def metrics_rows(wheels, at_points, measured, fits) -> list[dict]:
    rows = []
    for w in MEASURED_WHEELS:
        for m in MODELS:
            met = point_metrics(measured[w], at_points[(m, w)]["v_avg"], at_points[(m, w)]["power_avg"])
            role = "prediction" if not m.endswith("fitted_zeta") else ("fit" if w == "four_spoke_small" else "validation")
            rows.append({
                "wheel": w, "model": m, "role": role, "zeta_hat": _model_medium(m, fits).zeta_hat,
                "n_points": met["n_points"], "n_predicted": met["n_predicted"],
                "v_rmse_mm_per_s": met["v_rmse"] * 1e3, "v_bias_mm_per_s": met["v_bias"] * 1e3,
                "v_within_spread": met["v_within_spread"], "v_share_measured_above": met["v_share_measured_above"],
                "p_rmse_W": met["p_rmse"], "p_bias_W": met["p_bias"], "p_within_spread": met["p_within_spread"],
                "p_share_measured_below": met["p_share_measured_below"],
            })
    return rows


def metrics_csv(rows) -> str:
    return csv_text(METRIC_COLUMNS, rows)


def metrics_markdown(rows, collapse: dict, fits: dict, model_collapse: dict, treatments: list | None) -> str:
    head = ["wheel", "model", "role", "zeta_hat", "n", "v RMSE [mm/s]", "v bias [mm/s]", "v within", "v meas. above",
            "P RMSE [W]", "P bias [W]", "P within", "P meas. below"]
    keys = ["wheel", "model", "role", "zeta_hat", "n_predicted", "v_rmse_mm_per_s", "v_bias_mm_per_s", "v_within_spread",
            "v_share_measured_above", "p_rmse_W", "p_bias_W", "p_within_spread", "p_share_measured_below"]
    f = format_value
    out = ["# Chapter 3 experiments: RFT predictions against Tables 3.5-3.6", "",
           "bias = mean(measured - predicted) (positive: measurements above the prediction); \"within\": share of points whose",
           "measured mean lies within its printed spread of the prediction; \"meas. above/below\": share of points with the",
           "measured velocity above / measured power below the prediction (the thesis' observation, sections 3.2.1, 3.3.1).", ""]
    out += markdown_table(head, [[r[k] for k in keys] for r in rows], spec=".4g")
    out += ["", "## Fitted sand scale factor", ""]
    out += markdown_table(["mass model", "multiplier k", "zeta_hat", "objective (fit)", "objective at thesis zeta", "sweeps"],
                          [[n, fit.multiplier, fit.zeta_hat, fit.objective, fit.objective_at_thesis_zeta, fit.n_evaluations]
                           for n, fit in fits.items()], spec=".4g")
    out += ["", "## Scaled comparison (small wheel mapped with A = 1, B = 1.2, C = 1.44; eqs. 2.13-2.15)", "",
            "Measured: scaled small minus large, matched by row (15 pairs).", ""]
    out += markdown_table(["quantity", "RMS", "mean", "within combined spread"],
                          [["velocity [mm/s]", collapse["v_rms"] * 1e3, collapse["v_bias"] * 1e3, collapse["v_within"]],
                           ["power [W]", collapse["p_rms"], collapse["p_bias"], collapse["p_within"]]], spec=".3g")
    out += ["", "Predicted lines: max |scaled small / large - 1| over the lines (the thesis model obeys the law; the spring does not scale).", ""]
    out += markdown_table(["model", "velocity", "power"], [[m, v, p] for m, (v, p) in model_collapse.items()], spec=".3g")
    if treatments:
        out += ["", "## Cylinder contact treatments (small cylinder, 54 N, drawbar 0; mean over the second half of two turns)", ""]
        out += markdown_table(
            ["treatment", "integration", "t reached [s]", "v [mm/s]", "P [W]", "axle v_z [mm/s]", "no-slip speed [mm/s]"],
            [[r["treatment"], r["integration_status"], f(r["t_reached"], ".3g"), f(r["v"] * 1e3, ".4g"), f(r["power"], ".4g"),
              f(r["axle_vz_second_half"] * 1e3, ".3g"), f(r["no_slip_speed"] * 1e3, ".4g")] for r in treatments])
    return "\n".join(out) + "\n"


# --------------------------------------------------------------------------- figures

_MODEL_STYLE = {"thesis": "-", "rig": "--", "thesis_fitted_zeta": ":", "rig_fitted_zeta": "-."}
_LOAD_COLOURS = ("#1b9e77", "#d95f02", "#7570b3")


def _secondary_lbf(ax):
    sec = ax.secondary_xaxis("top", functions=(lambda f: f / LBF_IN_N, lambda f: f * LBF_IN_N))
    sec.set_xlabel("drawbar [lbf]")


def _line_figure(stem, wheels, lines, names, quantity, measured=None, models=MODELS, title=""):
    from rftcore.plotting import new_figure, save_figure

    fig, axes = new_figure(1, len(names), width=5.2 * len(names), height=4.0)
    scale, unit, label = (1e3, "mm/s", "velocity") if quantity == "v_avg" else (1.0, "W", "power")
    for ax, name in zip(axes[0], names):
        wheel = wheels[name]
        for m in models:
            out = lines[(m, name)]
            for il, load in enumerate(wheel.loads):
                tag = f"RFT {m}, {load:g} N" if m == models[0] else (f"RFT {m}" if il == 0 else None)
                ok = np.isfinite(out[quantity][il])  # failed points (runaway, stick) are left out, not drawn as zeros
                ax.plot(out["drawbar"][ok], out[quantity][il][ok] * scale, _MODEL_STYLE[m], color=_LOAD_COLOURS[il], lw=1.2,
                        label=tag)
        if measured is not None and name in measured:
            data = measured[name]
            key, spread = ("velocity", "velocity_spread") if quantity == "v_avg" else ("power", "power_spread")
            dodge = 0.012 * (wheel.drawbar_range[1] - wheel.drawbar_range[0])  # loads side by side, for legibility
            for il, load in enumerate(wheel.loads):
                sel = np.isclose(data["load"].values, load)
                ax.errorbar(data["drawbar"].values[sel] + (il - 1) * dodge, data[key].values[sel] * scale,
                            yerr=data[spread].values[sel] * scale, fmt="o", ms=4, capsize=2, color=_LOAD_COLOURS[il],
                            label=f"measured, {load:g} N")
        ax.set_xlabel("drawbar [N]")
        ax.set_ylabel(f"{label} [{unit}]")
        size = f"L = {wheel.length * 100:.3g} cm" if wheel.design == "four-spoke" else f"R = {wheel.length * 100:.3g} cm"
        ax.set_title(f"{name.replace('_', ' ')}: {size}, {wheel.omega / DEG:.3g} deg/s ({wheel.source})",
                     pad=24 if wheel.design == "four-spoke" else 6)
        ax.grid(alpha=0.3)
        if wheel.design == "four-spoke":
            _secondary_lbf(ax)
        ax.legend(fontsize=6, ncol=2)
    if title:
        fig.suptitle(title, y=1.15 if wheels[names[0]].design == "four-spoke" else 1.02)
    return save_figure(fig, stem)


def _scaled_figure(stem, wheels, lines, measured, collapse):
    from rftcore.plotting import new_figure, save_figure

    fig, axes = new_figure(2, 2, width=10.0, height=8.0)
    large = measured["four_spoke_large"]
    f = FOUR_SPOKE_SCALE
    for col, (key, spread, ckey, cspread, scale, unit, label, pkey) in enumerate((
            ("velocity", "velocity_spread", "velocity", "velocity_spread", 1e3, "mm/s", "velocity", "v_avg"),
            ("power", "power_spread", "power", "power_spread", 1.0, "W", "power", "power_avg"))):
        ax = axes[0, col]
        for il, load in enumerate(wheels["four_spoke_large"].loads):
            sel = np.isclose(large["load"].values, load)
            ax.errorbar(large["drawbar"].values[sel], large[key].values[sel] * scale, yerr=large[spread].values[sel] * scale,
                        fmt="o", ms=4, capsize=2, color=_LOAD_COLOURS[il], label=f"large, {load:g} N")
            ax.errorbar(collapse["drawbar"][sel], collapse[ckey][sel] * scale, yerr=collapse[cspread][sel] * scale,
                        fmt="s", mfc="none", ms=5, capsize=2, color=_LOAD_COLOURS[il], label=f"small scaled, {load / f.drawbar:.4g} N")
            for m in ("thesis", "rig"):
                sm, lg = lines[(m, "four_spoke_small")], lines[(m, "four_spoke_large")]
                factor = f.velocity if pkey == "v_avg" else f.power
                ax.plot(lg["drawbar"], lg[pkey][il] * scale, _MODEL_STYLE[m], color=_LOAD_COLOURS[il], lw=1.0,
                        label="RFT large" + (" (thesis)" if m == "thesis" else " (rig)") if il == 0 else None)
                if m == "rig":
                    ax.plot(sm["drawbar"] * f.drawbar, sm[pkey][il] * factor * scale, linestyle=(0, (1, 1)), color=_LOAD_COLOURS[il],
                            lw=1.0, label="RFT small scaled (rig)" if il == 0 else None)
        ax.set_xlabel("drawbar at the large scale [N]")
        ax.set_ylabel(f"{label} [{unit}]")
        ax.set_title(f"{label} at the large scale (A = 1, B = 1.2, C = 1.44)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
        ax = axes[1, col]
        x, y = collapse[ckey] * scale, large[key].values * scale
        ax.errorbar(y, x, xerr=large[spread].values * scale, yerr=collapse[cspread] * scale, fmt="o", ms=4, capsize=2, color="k")
        lim = [min(x.min(), y.min()) * 0.9, max(x.max(), y.max()) * 1.05]
        ax.plot(lim, lim, "-", color="0.5", lw=0.8, label="perfect collapse")
        ax.set_xlim(lim)
        ax.set_ylim(lim)
        ax.set_xlabel(f"large wheel, measured {label} [{unit}]")
        ax.set_ylabel(f"small wheel scaled, measured {label} [{unit}]")
        rms = collapse["v_rms"] * 1e3 if col == 0 else collapse["p_rms"]
        ax.set_title(f"collapse: RMS difference {rms:.3g} {unit}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return save_figure(fig, stem)


def _fit_figure(stem, fits):
    from rftcore.plotting import new_figure, save_figure

    fig, axes = new_figure(1, 1, width=5.0, height=3.6)
    ax = axes[0, 0]
    for name, fit in fits.items():
        ax.semilogx(fit.scan_multipliers, fit.scan_objectives, "o-" if name == "thesis" else "s--", ms=3,
                    label=f"{name} mass model: k = {fit.multiplier:.3g}")
    ax.axvline(1.0, color="0.5", lw=0.8)
    ax.set_xlabel("zeta multiplier k (1 = thesis sand, zeta_hat = 2.576 / 9.81)")
    ax.set_ylabel("misfit, small four-spoke wheel")
    ax.set_title("one-parameter fit of the sand scale factor")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    return save_figure(fig, stem)


def write_experiments(outdir, threads: int = 1, solver: SolverSettings | None = None, n_drawbar: int = 21,
                      n_drawbar_cylinder: int = 15, cylinder_solver: SolverSettings | None = None,
                      cylinder_segments: int = CYLINDER_SEGMENTS, fit: bool = True, fit_bounds=(0.03, 3.0),
                      treatments: bool = True, data_dir=None) -> dict:
    """Chapter 3 end to end: predictions.nc, figures (PNG + PDF), metrics.csv, metrics.md in ``outdir``.

    ``solver`` applies to the four-spoke sweeps (default: A.1 settings, thesis
    averaging), ``cylinder_solver`` to the cylinders (default CYLINDER_SOLVER).
    With ``fit`` False the fitted-zeta models reuse the thesis sand.  Returns a
    summary: paths, fits, metrics rows, seconds.
    """
    t_start = time.perf_counter()
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    wheels = load_wheels(data_dir)
    measured = {w: load_results(w, data_dir) for w in MEASURED_WHEELS}
    fs_solver = solver or SolverSettings()
    cyl_solver = cylinder_solver or CYLINDER_SOLVER
    solver_of = lambda w: fs_solver if wheels[w].design == "four-spoke" else cyl_solver

    fits = {}
    for mm in MASS_MODELS:
        if fit:
            t0 = time.perf_counter()
            fits[mm] = fit_zeta(wheels["four_spoke_small"], measured["four_spoke_small"], mm, fit_bounds, solver=fs_solver,
                                threads=threads, verbose=True)
            _log(f"fit zeta ({mm} mass model) on the small four-spoke wheel: k = {fits[mm].multiplier:.4g} "
                 f"({fits[mm].n_evaluations} sweeps, {time.perf_counter() - t0:.1f} s)")
        else:
            fits[mm] = ZetaFit("four_spoke_small", mm, 1.0, THESIS_ZETA_HAT, math.nan, math.nan, 0, (), ())

    grids = {
        "four_spoke_small": drawbar_grid(wheels["four_spoke_small"], n_drawbar),
        "four_spoke_large": drawbar_grid(wheels["four_spoke_large"], n_drawbar, small=wheels["four_spoke_small"]),
        "cylinder_small": drawbar_grid(wheels["cylinder_small"], n_drawbar_cylinder),
        "cylinder_large": drawbar_grid(wheels["cylinder_large"], n_drawbar_cylinder),
    }
    lines, at_points = {}, {}
    for w in WHEELS:
        for m in MODELS:
            medium = _model_medium(m, fits)
            out = predict_lines(wheels[w], wheels[w].loads, grids[w], _mass_model(m), medium, solver_of(w), threads,
                                label=f"lines {w}, {m}", n_segments=cylinder_segments)
            out["drawbar"] = grids[w]
            lines[(m, w)] = out
            if w in measured:
                at_points[(m, w)] = predict_points(wheels[w], measured[w]["load"].values, measured[w]["drawbar"].values,
                                                   _mass_model(m), medium, solver_of(w), threads, label=f"measured points {w}, {m}")

    collapse = scaled_collapse(measured["four_spoke_small"], measured["four_spoke_large"])
    model_collapse = {}
    f = FOUR_SPOKE_SCALE
    for m in MODELS:
        sm, lg = lines[(m, "four_spoke_small")], lines[(m, "four_spoke_large")]
        with np.errstate(invalid="ignore", divide="ignore"):
            model_collapse[m] = (float(np.nanmax(np.abs(sm["v_avg"] * f.velocity / lg["v_avg"] - 1))),
                                 float(np.nanmax(np.abs(sm["power_avg"] * f.power / lg["power_avg"] - 1))))
    evidence = None
    if treatments:
        t0 = time.perf_counter()
        evidence = cylinder_treatments(wheels["cylinder_small"], 54.0, 0.0, n_segments=cylinder_segments)
        _log(f"cylinder treatments: {len(evidence)} runs in {time.perf_counter() - t0:.1f} s")

    rows = metrics_rows(wheels, at_points, measured, fits)
    config = {"threads": threads, "n_drawbar": n_drawbar, "n_drawbar_cylinder": n_drawbar_cylinder,
              "cylinder_segments": cylinder_segments, "fit": fit, "fit_bounds": list(fit_bounds),
              "four_spoke_solver": fs_solver.__dict__, "cylinder_solver": cyl_solver.__dict__, "spring_mass": SPRING_MASS}
    ds = predictions_dataset(wheels, lines, at_points, measured, fits, config)
    paths = [outdir / "predictions.nc", outdir / "metrics.csv", outdir / "metrics.md"]
    write_netcdf(ds, paths[0])
    write_text(paths[1], metrics_csv(rows))
    write_text(paths[2], metrics_markdown(rows, collapse, fits, model_collapse, evidence))
    fs, cyl = ["four_spoke_small", "four_spoke_large"], ["cylinder_small", "cylinder_large"]
    paths += _line_figure(outdir / "fig_3_2_cylinder_velocity", wheels, lines, cyl, "v_avg",
                          title="Cylinders (Table 3.1), open-rim RFT: velocity (thesis Fig. 3-2; no tabulated data)")
    paths += _line_figure(outdir / "fig_3_3_cylinder_power", wheels, lines, cyl, "power_avg",
                          title="Cylinders (Table 3.1), open-rim RFT: power (thesis Fig. 3-3; no tabulated data)")
    paths += _line_figure(outdir / "fig_3_5_four_spoke_velocity", wheels, lines, fs, "v_avg", measured,
                          title="Four-spoke wheels: velocity, Tables 3.5-3.6 and RFT (thesis Fig. 3-5)")
    paths += _line_figure(outdir / "fig_3_6_four_spoke_power", wheels, lines, fs, "power_avg", measured,
                          title="Four-spoke wheels: power, Tables 3.5-3.6 and RFT (thesis Fig. 3-6)")
    paths += _scaled_figure(outdir / "fig_scaled_four_spoke", wheels, lines, measured, collapse)
    if fit:
        paths += _fit_figure(outdir / "fig_zeta_fit", fits)
    seconds = time.perf_counter() - t_start
    _log(f"wrote {len(paths)} files to {outdir} in {seconds:.1f} s")
    return {"paths": paths, "fits": fits, "metrics": rows, "collapse": collapse, "model_collapse": model_collapse,
            "treatments": evidence, "seconds": seconds}


def write_experiments_study(outdir, section: dict, threads: int = 1, log=None) -> dict:
    """The workflow's ``experiments`` study from its config section; the metrics table goes to ``log``."""
    from rftcore.io import write_log

    out = write_experiments(outdir, threads=threads, n_drawbar=int(section["n_drawbar"]),
                            n_drawbar_cylinder=int(section["n_drawbar_cylinder"]), fit=bool(section["fit_zeta"]),
                            treatments=bool(section["cylinder_treatments"]))
    write_log(log, Path(outdir, "metrics.md").read_text() + f"\n{out['seconds']:.1f} s\n")
    return out
