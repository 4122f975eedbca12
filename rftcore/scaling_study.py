"""Section 2.3 study: the global scaling law checked every way we can (Tables 2.3-2.4, Figs. 2-14/2-15, beyond).

:func:`write_scaling_study` writes into ``outdir``:

- ``table_2_3.csv/.md``: the inputs of the Mars and Earth wheels (A = 2.644 as printed and A = 9.81/3.71),
  the thesis' printed values beside (:func:`rftcore.checks.table_2_3_rows`);
- ``table_2_4.csv/.md``: Mars, expected Earth (eqs. 2.14-2.15), Earth and the residual, at the thesis'
  settings and at tight tolerance (exact averaging), for both A (:func:`rftcore.checks.table_2_4_check`);
- ``fig_2_14_position_scaling`` and ``fig_2_15_velocity_scaling`` (PNG + PDF): the Earth wheel's x, z and
  v_x, v_z mapped back by eqs. 2.16-2.17 onto the Mars wheel's, with the differences below;
- ``collapse.csv/.md`` (largest errors) and ``collapse_pairs.csv/.md`` (every pair), ``fig_scaling_collapse``:
  random (A, B, C) and random designs, each wheel and its twin simulated, at thesis and tight tolerance;
- ``fig_cylinder_stiff_bed``: section 2.3.4's cylinder on ever stiffer beds (v -> omega R, P -> 0), with a
  scaled twin per zeta; the cylinder is :func:`rftcore.experiments.open_rim_cylinder` (the solid rule gives a
  polygonal cylinder no traction: docs/experiments.md, docs/scaling.md);
- ``scaling.nc``: collapse, cylinder and trajectory data; ``summary.md``: the headline numbers.

Configuration: :data:`DEFAULT_SECTION` (every key documented there); ``section`` overrides any of them.
"""

from __future__ import annotations

import math
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import xarray as xr

from rftcore import __version__
from rftcore.checks import EXACT_SCALE_A, SCALE_A, SCALE_B, SCALE_C, table_2_3_rows, table_2_3_wheels, table_2_4_check
from rftcore.experiments import open_rim_cylinder
from rftcore.geometry import four_spoke, superball
from rftcore.io import format_value, markdown_table, write_log, write_netcdf, write_table, write_text
from rftcore.media import GENERIC_SAND
from rftcore.plotting import new_figure, save_figure
from rftcore.scaling import ScaleFactors, SimilarPair, dimensionless_groups, similar_conditions, similar_system
from rftcore.simulate import Conditions, SolverSettings, simulate
from rftcore.status import Status, flag_meanings
from rftcore.trajectory import trajectory_dataset

DEG = math.pi / 180.0

DEFAULT_SECTION = {
    # Table 2.4 at tight tolerance: exact averaging (root-located crossings, last 4 intervals). rtol 1e-9 costs
    # about 60 s per four-spoke run of 4 turns (1.6e6 steps per turn); 1e-8 costs about 6 s.
    "tight_rtol": 1e-8,
    "tight_atol": 1e-11,
    "tight_turns": 4.0,  # simulated turns in exact mode (4 crossings per turn: 16 crossings, 9 needed)
    # Figs. 2-14/2-15: trajectories at the thesis' settings; a third difference curve at this tolerance
    "figure_rtol": 1e-7,
    "figure_points": 4000,  # uniform times the trajectories are interpolated onto (cubic Hermite)
    # collapse test: n_random pairs; even k four-spoke, odd k superball
    "n_random": 12,
    "seed": 2015,
    "factor_range": [0.2, 5.0],  # A, B, C each log-uniform in this range
    "bend_angle_deg": [90.0, 270.0],  # four-spoke theta, uniform
    "chi": [0.5, 2.5],  # superball chi, uniform
    "drawbar_fraction": [-0.01, 0.02],  # drawbar / (m g) of the base wheel, uniform
    # four-spoke base wheel: Table 2.3's Mars wheel (theta and drawbar drawn)
    "four_spoke_length": 0.1,
    "four_spoke_omega_deg_s": 25.0,
    "four_spoke_mass": 50.0,
    "four_spoke_width": 0.2,
    "four_spoke_gravity": 3.71,
    # superball base wheel (chi and drawbar drawn); solid rule smoothed by a ramp of this width (m/s),
    # scaled by sqrt(A B) for the twin (similar_solver)
    "superball_radius": 0.1,
    "superball_segments": 120,
    "superball_omega": 1.0,  # rad/s
    "superball_mass": 5.0,
    "superball_width": 0.15,
    "superball_gravity": 9.81,
    "superball_smoothing": 1e-3,
    "superball_turns": 6.0,  # near chi = 1 the v_z crossings are sparse: two turns may not reach crossing 6
    # tight tolerance of the collapse (exact averaging; atol = rtol * tight_atol_ratio). Under the thesis' model a
    # four-spoke segment passing through zero velocity flips its force direction (a jump the step control must
    # bracket): at 1e-8 one run can take 1e6 steps. The tight four-spoke pairs therefore take gamma from
    # v / sqrt(|v|^2 + eps^2), eps scaled by sqrt(A B) for the twin; thesis-tolerance pairs keep the thesis' model.
    "collapse_tight_rtol_four_spoke": 1e-9,
    "four_spoke_direction_smoothing": 1e-3,
    "collapse_tight_rtol_superball": 1e-9,
    "tight_atol_ratio": 1e-3,
    # section 2.3.4: open-rim cylinder on ever stiffer beds (zeta_hat x factor); Chapter 3's small cylinder
    # (R = 8.08 cm, D = 15 cm, 54 N) at Chapter 2's omega = 5 rad/s
    "zeta_factors": [0.1, 1.0, 10.0, 100.0, 1000.0],
    "cylinder_radius": 0.0808,
    "cylinder_mass": 54.0 / 9.81,
    "cylinder_width": 0.15,
    "cylinder_omega": 5.0,  # rad/s; at 30 deg/s the contact sticks (step budget) from zeta x 30 on
    "cylinder_gravity": 9.81,
    "cylinder_segments": 1600,  # contact patch resolution: at zeta x 1000 P moves 1.3% from 1600 to 3200
    "cylinder_turns": 3.0,
    "cylinder_rtol": 1e-5,  # twin agreement ~1e-6 (1e-3: 4e-4 in P at zeta x 1000), for the same cost
    "cylinder_atol": 1e-9,
    "cylinder_factors": [3.71 / 9.81, 0.2, 0.125],  # the twin: Table 2.3 backwards (Earth to Mars, A exact)
}


def _log(message: str, t0: float | None = None):
    stamp = f" [{time.perf_counter() - t0:.1f} s]" if t0 is not None else ""
    print(f"rftcore.scaling_study: {message}{stamp}", file=sys.stderr, flush=True)


def resolve_section(section: dict | None) -> dict:
    """DEFAULT_SECTION overridden by ``section``; unknown keys are an error (typos would be silently ignored)."""
    section = dict(section or {})
    unknown = sorted(set(section) - set(DEFAULT_SECTION))
    if unknown:
        raise ValueError(f"scaling study: unknown section keys {unknown} (known: {sorted(DEFAULT_SECTION)})")
    out = {**DEFAULT_SECTION, **section}
    if not (isinstance(out["n_random"], int) and out["n_random"] >= 1):
        raise ValueError(f"n_random = {out['n_random']!r}: must be an integer >= 1")
    lo, hi = out["factor_range"]
    if not (0 < lo <= hi):
        raise ValueError(f"factor_range = {out['factor_range']!r}: must be 0 < low <= high")
    if not out["zeta_factors"] or min(out["zeta_factors"]) <= 0:
        raise ValueError(f"zeta_factors = {out['zeta_factors']!r}: must be a non-empty list of numbers > 0")
    return out


def _timed(task, group: str, cpu: dict, lock: threading.Lock):
    """``task`` adding its thread CPU time to cpu[group] (wall time is shared with whatever else runs)."""
    def run():
        t0 = time.thread_time()
        out = task()
        with lock:
            cpu[group] = cpu.get(group, 0.0) + time.thread_time() - t0
        return out
    return run


def _parallel(tasks: list, threads: int) -> list:
    """Run zero-argument callables on ``threads`` threads (the kernels release the GIL); results in order."""
    if threads <= 1 or len(tasks) <= 1:
        return [task() for task in tasks]
    with ThreadPoolExecutor(max_workers=threads) as pool:
        futures = [pool.submit(task) for task in tasks]
        return [f.result() for f in futures]


# --------------------------------------------------------------------------- solver settings


def tight_solver(rtol: float, atol: float, turns: float, **extra) -> SolverSettings:
    """Exact averaging at a tight tolerance; the periodicity check is relaxed to compare any window.

    The law maps whole trajectories, settled or not, and the crossings (v_z roots)
    map with them: both twins average the same window.
    """
    return SolverSettings(averaging="exact", rtol=rtol, atol=atol, exact_turns=turns, steady_rtol=0.99,
                          max_steps=20_000_000, **extra)


def _table_tight_solver(sec) -> SolverSettings:
    return SolverSettings(averaging="exact", rtol=sec["tight_rtol"], atol=sec["tight_atol"], exact_turns=sec["tight_turns"],
                          max_steps=20_000_000)


# --------------------------------------------------------------------------- collapse test


def random_cases(sec: dict) -> list[dict]:
    """The collapse test's cases: factors, design and base conditions (seeded; five draws per case)."""
    rng = np.random.default_rng(sec["seed"])
    lo, hi = np.log(sec["factor_range"])
    cases = []
    for k in range(sec["n_random"]):
        a, b, c = np.exp(rng.uniform(lo, hi, 3))
        u = rng.uniform()
        drawbar_fraction = rng.uniform(*sec["drawbar_fraction"])
        factors = ScaleFactors(float(a), float(b), float(c))
        if k % 2 == 0:
            lo_t, hi_t = sec["bend_angle_deg"]
            theta = (lo_t + u * (hi_t - lo_t)) * DEG
            geometry = four_spoke(theta, sec["four_spoke_length"])
            m, g = sec["four_spoke_mass"], sec["four_spoke_gravity"]
            conditions = Conditions(omega=sec["four_spoke_omega_deg_s"] * DEG, mass=m, width=sec["four_spoke_width"],
                                    gravity=g, drawbar=drawbar_fraction * m * g)
            cases.append(dict(k=k, design="four-spoke", parameter=theta, parameter_name="bend_angle", factors=factors,
                              geometry=geometry, conditions=conditions, smoothing=0.0,
                              direction_smoothing=sec["four_spoke_direction_smoothing"]))
        else:
            lo_c, hi_c = sec["chi"]
            chi = lo_c + u * (hi_c - lo_c)
            geometry = superball(chi, sec["superball_radius"], sec["superball_segments"])
            m, g = sec["superball_mass"], sec["superball_gravity"]
            conditions = Conditions(omega=sec["superball_omega"], mass=m, width=sec["superball_width"], gravity=g,
                                    drawbar=drawbar_fraction * m * g)
            cases.append(dict(k=k, design="superball", parameter=chi, parameter_name="chi", factors=factors,
                              geometry=geometry, conditions=conditions, smoothing=sec["superball_smoothing"],
                              direction_smoothing=0.0))
    return cases


def case_solver(case: dict, sec: dict, tolerance: str) -> SolverSettings:
    """The base wheel's solver at ``thesis`` (A.1's tolerances, crossings 3..6) or ``tight`` tolerance."""
    turns = None if case["design"] == "four-spoke" else sec["superball_turns"]
    if tolerance == "thesis":
        duration = None if turns is None else turns * 2 * math.pi / case["conditions"].omega
        return SolverSettings(duration=duration, contact_smoothing=case["smoothing"], max_steps=2_000_000)
    if case["design"] == "four-spoke":
        rtol = sec["collapse_tight_rtol_four_spoke"]
        turns = sec["tight_turns"]
    else:
        rtol = sec["collapse_tight_rtol_superball"]
    return tight_solver(rtol, rtol * sec["tight_atol_ratio"], turns, contact_smoothing=case["smoothing"],
                        direction_smoothing=case["direction_smoothing"])


def pair_tasks(geometry, conditions, factors, solver) -> tuple[list, callable]:
    """Two simulate calls (base, twin) as tasks, and a function assembling their results into a SimilarPair."""
    sim = similar_system(conditions, factors, geometry, solver)
    tasks = [lambda: simulate(geometry, conditions, solver), lambda: simulate(sim.geometry, sim.conditions, sim.solver)]
    return tasks, lambda base, twin: SimilarPair(sim.factors, base, twin)


def _pair_row(case: dict, tolerance: str, solver: SolverSettings, pair: SimilarPair) -> dict:
    f = pair.factors
    return {"k": case["k"], "design": case["design"], "parameter_name": case["parameter_name"],
            "parameter": case["parameter"], "A": f.gravity, "B": f.length, "C": f.mass,
            "drawbar_N": case["conditions"].drawbar, "tolerance": tolerance, "averaging": solver.averaging, "rtol": solver.rtol,
            "base_v_m_per_s": pair.base.v_avg, "predicted_v_m_per_s": pair.predicted_v, "twin_v_m_per_s": pair.twin.v_avg,
            "v_rel_error": pair.v_rel_error, "base_power_W": pair.base.power_avg, "predicted_power_W": pair.predicted_power,
            "twin_power_W": pair.twin.power_avg, "power_rel_error": pair.power_rel_error,
            "status_base": pair.base.status.name.lower(), "status_twin": pair.twin.status.name.lower(),
            "markers_base": pair.base.n_markers, "markers_twin": pair.twin.n_markers,
            "steps_base": pair.base.n_steps, "steps_twin": pair.twin.n_steps}


def collapse_summary(rows: list[dict]) -> list[dict]:
    """Largest |relative error| of eqs. 2.14-2.15 per tolerance and design (and over all designs)."""
    out = []
    for tol in dict.fromkeys(r["tolerance"] for r in rows):
        for design in ["all"] + list(dict.fromkeys(r["design"] for r in rows)):
            sel = [r for r in rows if r["tolerance"] == tol and (design == "all" or r["design"] == design)]
            ok = [r for r in sel if r["status_base"] == "ok" and r["status_twin"] == "ok"]
            worst = lambda key: max((abs(r[key]) for r in ok), default=math.nan)  # noqa: E731
            rtols = sorted({r["rtol"] for r in sel})
            out.append({"tolerance": tol, "design": design, "rtol": ", ".join(f"{x:g}" for x in rtols), "n_pairs": len(sel),
                        "n_ok": len(ok), "max_abs_v_rel_error": worst("v_rel_error"),
                        "max_abs_power_rel_error": worst("power_rel_error")})
    return out


# --------------------------------------------------------------------------- cylinder on a stiff bed


def cylinder_cases(sec: dict) -> list[dict]:
    """One open-rim cylinder per zeta factor (zeta_hat x factor, :meth:`Medium.with_zeta_hat`), axle on the surface."""
    geometry = open_rim_cylinder(sec["cylinder_radius"], sec["cylinder_segments"])
    cases = []
    for factor in sec["zeta_factors"]:
        medium = GENERIC_SAND.with_zeta_hat(GENERIC_SAND.zeta_hat * factor)
        conditions = Conditions(omega=sec["cylinder_omega"], mass=sec["cylinder_mass"], width=sec["cylinder_width"],
                                gravity=sec["cylinder_gravity"], medium=medium)
        cases.append(dict(zeta_factor=float(factor), geometry=geometry, conditions=conditions))
    return cases


def cylinder_solver(sec: dict) -> SolverSettings:
    return SolverSettings(averaging="exact", exact_turns=sec["cylinder_turns"], rtol=sec["cylinder_rtol"],
                          atol=sec["cylinder_atol"], max_steps=2_000_000)


def _cylinder_row(case: dict, pair: SimilarPair) -> dict:
    c, g = case["conditions"], case["geometry"]
    no_slip = c.omega * g.outer_radius
    weight_speed = c.mass * c.gravity * no_slip
    return {"zeta_factor": case["zeta_factor"], "zeta": c.medium.zeta(c.gravity), "omega_R_m_per_s": no_slip,
            "m_g_omega_R_W": weight_speed,
            "zeta_d_tilde": dimensionless_groups(g, c)["zeta_d_tilde"],
            "v_m_per_s": pair.base.v_avg, "v_over_omega_R": pair.base.v_avg / no_slip, "slip": pair.base.slip,
            "power_W": pair.base.power_avg, "power_over_m_g_omega_R": pair.base.power_avg / weight_speed,
            "sinkage_m": pair.base.sinkage_avg, "twin_v_m_per_s": pair.twin.v_avg, "twin_power_W": pair.twin.power_avg,
            "v_rel_error": pair.v_rel_error, "power_rel_error": pair.power_rel_error,
            "status_base": pair.base.status.name.lower(), "status_twin": pair.twin.status.name.lower(),
            "steps_base": pair.base.n_steps, "steps_twin": pair.twin.n_steps}


# --------------------------------------------------------------------------- trajectories (Figs. 2-14, 2-15)


def _hermite(t, y, dydt, t_new):
    """Cubic Hermite interpolation of y(t) with its derivative (the trajectory's own slopes)."""
    from scipy.interpolate import CubicHermiteSpline

    t, keep = np.unique(t, return_index=True)
    return CubicHermiteSpline(t, y[keep], dydt[keep])(t_new)


def _accelerations(ds, conditions):
    """(a_x, a_z) along a trajectory from its loads (eq. 1.16)."""
    m, g = conditions.mass, conditions.gravity
    ax = (ds["force_x"].values - conditions.drawbar) / m
    az = (ds["force_z"].values - (m - conditions.spring_mass) * g) / m
    return ax, az


def _on_times(ds, conditions, t_new):
    """x, z, v_x, v_z of a trajectory at times t_new (Hermite: positions with velocities, velocities with accelerations)."""
    t = ds["time"].values
    ax, az = _accelerations(ds, conditions)
    return {"x": _hermite(t, ds["x"].values, ds["v_x"].values, t_new),
            "z": _hermite(t, ds["z"].values, ds["v_z"].values, t_new),
            "v_x": _hermite(t, ds["v_x"].values, ax, t_new),
            "v_z": _hermite(t, ds["v_z"].values, az, t_new)}


def trajectory_comparison(sec: dict, threads: int = 1) -> xr.Dataset:
    """Mars and Earth trajectories (Table 2.3) with the Earth's mapped back by eqs. 2.16-2.17, on common times.

    Variants: A = 2.644 (the thesis' case) and A = 9.81/3.71 at the thesis'
    settings, and A = 9.81/3.71 at rtol ``figure_rtol``.
    """
    thesis = SolverSettings()
    fine = SolverSettings(rtol=sec["figure_rtol"], atol=sec["figure_rtol"] * 1e-3)
    variants = [("A 2.644, thesis settings", SCALE_A, thesis), ("A 9.81/3.71, thesis settings", EXACT_SCALE_A, thesis),
                (f"A 9.81/3.71, rtol {sec['figure_rtol']:g}", EXACT_SCALE_A, fine)]
    mars_g, mars_c = table_2_3_wheels()["mars"]
    runs = {("mars", "thesis"): (mars_g, mars_c, thesis), ("mars", "fine"): (mars_g, mars_c, fine)}
    for name, a, solver in variants:
        eg, ec = table_2_3_wheels(a)["earth"]
        runs[("earth", name)] = (eg, ec, solver)
    keys = list(runs)
    data = dict(zip(keys, _parallel([lambda r=runs[k]: trajectory_dataset(*r) for k in keys], threads)))
    t_end = thesis.resolved_duration(mars_c.omega)
    times = np.linspace(0.0, t_end, sec["figure_points"])
    mars = {tol: _on_times(data[("mars", tol)], mars_c, times) for tol in ("thesis", "fine")}
    names = [v[0] for v in variants]
    out = {k: np.empty((len(names), times.size)) for k in ("x", "z", "v_x", "v_z")}
    mars_out = {k: np.empty((len(names), times.size)) for k in out}
    for i, (name, a, solver) in enumerate(variants):
        f = ScaleFactors(a, SCALE_B, SCALE_C)
        back_c = similar_conditions(runs[("earth", name)][1], f.inverse())  # the Earth wheel's Mars (g = 9.81 / A)
        mapped = _on_times(similar_system(back_c, f).trajectory_back(data[("earth", name)]), back_c, times)
        ref = mars["fine" if solver is fine else "thesis"]
        for k in out:
            out[k][i] = mapped[k]
            mars_out[k][i] = ref[k]
    units = {"x": "m", "z": "m", "v_x": "m s-1", "v_z": "m s-1"}
    long = {"x": "axle horizontal position", "z": "axle height above the sand surface", "v_x": "axle horizontal velocity",
            "v_z": "axle vertical velocity"}
    variables = {}
    for k in out:
        variables[f"mars_{k}"] = (("variant", "time"), mars_out[k], {"units": units[k], "long_name": f"Mars wheel: {long[k]}"})
        variables[f"earth_{k}_mapped"] = (("variant", "time"), out[k], {
            "units": units[k], "long_name": f"Earth wheel mapped back by eqs. 2.16-2.17: {long[k]}"})
        variables[f"diff_{k}"] = (("variant", "time"), out[k] - mars_out[k], {
            "units": units[k], "long_name": f"mapped Earth minus Mars: {long[k]}"})
    return xr.Dataset(variables, coords={
        "time": ("time", times, {"units": "s", "long_name": "Mars wheel time (Earth times mapped by sqrt(A/B))"}),
        "variant": ("variant", np.array(names, dtype=object), {"long_name": "scale factor A and solver settings"})})


def _trajectory_figure(ds: xr.Dataset, outdir: Path, kind: str) -> list[Path]:
    keys = ("x", "z") if kind == "position" else ("v_x", "v_z")
    unit = "m" if kind == "position" else "m/s"
    fig, axes = new_figure(2, 2, width=9.0, height=5.6, sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    t = ds["time"].values
    for j, k in enumerate(keys):
        top, bottom = axes[0, j], axes[1, j]
        top.plot(t, ds[f"mars_{k}"].values[0], color="C0", lw=1.4, label="Mars wheel")
        top.plot(t, ds[f"earth_{k}_mapped"].values[0], color="C1", lw=1.0, ls="--", label="Earth wheel, mapped back")
        top.set_ylabel(f"{k} [{unit}]")
        top.legend(loc="best")
        for i, name in enumerate(ds["variant"].values):
            bottom.plot(t, ds[f"diff_{k}"].values[i], lw=0.8, color=f"C{i + 2}", label=str(name))
        bottom.set_ylabel(f"difference [{unit}]")
        bottom.set_xlabel("Mars time t_m [s]")
        bottom.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
        bottom.legend(loc="best", fontsize=6)
    eq = "2.16" if kind == "position" else "2.17"
    fig.suptitle(f"Fig. 2-{14 if kind == 'position' else 15}: {kind} scaling (eq. {eq}, Table 2.3: A = 2.644, B = 5, C = 8)")
    stem = "fig_2_14_position_scaling" if kind == "position" else "fig_2_15_velocity_scaling"
    return save_figure(fig, outdir / stem)


# --------------------------------------------------------------------------- figures


def _plain_log_ticks(ax):
    """Minor log ticks labelled at 2 and 5 only (all of them crowd an axis spanning about a decade)."""
    from matplotlib.ticker import FuncFormatter

    def label(x, _):
        return f"{x:g}" if x > 0 and round(x / 10 ** math.floor(math.log10(x) + 1e-9)) in (2, 5) else ""

    ax.xaxis.set_minor_formatter(FuncFormatter(label))
    ax.yaxis.set_minor_formatter(FuncFormatter(label))


def _collapse_figure(rows: list[dict], outdir: Path) -> list[Path]:
    fig, axes = new_figure(2, 2, width=9.0, height=7.0)
    markers = {"four-spoke": "o", "superball": "s"}
    for j, (q, unit) in enumerate((("v", "m/s"), ("power", "W"))):
        pred, sim, err = (f"predicted_{q}_{'m_per_s' if q == 'v' else 'W'}", f"twin_{q}_{'m_per_s' if q == 'v' else 'W'}",
                          f"{q}_rel_error")
        ax = axes[0, j]
        values = []
        for design, mk in markers.items():
            for tol, fill in (("thesis", True), ("tight", False)):
                sel = [r for r in rows if r["design"] == design and r["tolerance"] == tol]
                x = np.abs([r[pred] for r in sel])
                y = np.abs([r[sim] for r in sel])
                values += list(x) + list(y)
                ax.loglog(x, y, mk, ms=7 if fill else 10, mfc=None if fill else "none", ls="none",
                          color="C0" if design == "four-spoke" else "C1", label=f"{design}, {tol} tolerance")
        finite = [v for v in values if np.isfinite(v) and v > 0]
        if finite:
            lim = (min(finite) / 1.5, max(finite) * 1.5)
            ax.loglog(lim, lim, "k-", lw=0.7, label="1:1")
        ax.set_xlabel(f"predicted by eq. {'2.14' if q == 'v' else '2.15'}: |{q}| [{unit}]")
        ax.set_ylabel(f"simulated twin |{q}| [{unit}]")
        _plain_log_ticks(ax)
        ax.legend(fontsize=6)
        ax = axes[1, j]
        for tol, mk in (("thesis", "o"), ("tight", "s")):
            sel = [r for r in rows if r["tolerance"] == tol]
            rtols = ", ".join(sorted({format(r["rtol"], "g") for r in sel}))
            ax.semilogy([r["k"] for r in sel], [max(abs(r[err]), 1e-17) for r in sel], mk, ls="none",
                        label=f"{tol} (rtol {rtols})")
        ax.set_xlabel("pair k (even: four-spoke, odd: superball)")
        ax.set_ylabel(f"|twin / predicted - 1| ({q})")
        ax.legend(fontsize=6)
    fig.suptitle("Scaling collapse: random (A, B, C) and designs, each wheel and its twin simulated")
    return save_figure(fig, outdir / "fig_scaling_collapse")


def _cylinder_figure(rows: list[dict], sec: dict, outdir: Path) -> list[Path]:
    fig, axes = new_figure(1, 3, width=11.0, height=3.6)
    zeta = np.array([r["zeta"] for r in rows])
    a, b, c = sec["cylinder_factors"]
    f = ScaleFactors(a, b, c)
    v = np.array([r["v_over_omega_R"] for r in rows])
    v_twin = np.array([r["twin_v_m_per_s"] / f.velocity / r["omega_R_m_per_s"] for r in rows])
    p = np.array([r["power_over_m_g_omega_R"] for r in rows])
    p_twin = np.array([r["twin_power_W"] / f.power / r["m_g_omega_R_W"] for r in rows])
    axes[0, 0].semilogx(zeta, v, "o-", label="cylinder")
    axes[0, 0].semilogx(zeta, v_twin, "x", ms=9, label="scaled twin, mapped back (eq. 2.14)")
    axes[0, 0].axhline(1.0, color="k", lw=0.6)
    axes[0, 0].set_ylabel("v / (omega R)")
    axes[0, 1].loglog(zeta, 1 - v, "o-", label="cylinder")
    axes[0, 1].loglog(zeta, 1 - v_twin, "x", ms=9, label="scaled twin")
    axes[0, 1].set_ylabel("slip 1 - v / (omega R)")
    axes[0, 2].loglog(zeta, p, "o-", label="cylinder")
    axes[0, 2].loglog(zeta, p_twin, "x", ms=9, label="scaled twin (eq. 2.15)")
    axes[0, 2].set_ylabel("P / (m g omega R)")
    for ax in axes[0]:
        _plain_log_ticks(ax)
        ax.set_xlabel("zeta = rho g zeta_hat (eq. 2.9)")
        ax.legend(fontsize=7)
    fig.suptitle(f"Section 2.3.4: open-rim cylinder on ever stiffer beds (R = {sec['cylinder_radius']:g} m, "
                 f"omega = {sec['cylinder_omega'] / DEG:.0f} deg/s, twin A, B, C = {a:.4g}, {b:g}, {c:g})")
    return save_figure(fig, outdir / "fig_cylinder_stiff_bed")


# --------------------------------------------------------------------------- data set


def _var(dims, values, units, long_name):
    attrs = {"long_name": long_name}
    if units is not None:
        attrs["units"] = units
    return (dims, np.asarray(values), attrs)


def scaling_dataset(pair_rows: list[dict], cylinder_rows: list[dict], traj: xr.Dataset, sec: dict) -> xr.Dataset:
    """Collapse (pair x tolerance), cylinder (zeta_factor) and trajectory (variant x time) data with units."""
    tols = list(dict.fromkeys(r["tolerance"] for r in pair_rows))
    ks = sorted({r["k"] for r in pair_rows})
    grid = {(r["k"], r["tolerance"]): r for r in pair_rows}
    first = {k: grid[(k, tols[0])] for k in ks}
    cube = lambda key: np.array([[grid[(k, t)][key] for t in tols] for k in ks])  # noqa: E731
    status_code = lambda key: np.array([[int(Status[grid[(k, t)][key].upper()]) for t in tols] for k in ks])  # noqa: E731
    v = {
        "A": _var("pair", [first[k]["A"] for k in ks], "1", "gravity scale factor A (eq. 2.12)"),
        "B": _var("pair", [first[k]["B"] for k in ks], "1", "length scale factor B (eq. 2.12)"),
        "C": _var("pair", [first[k]["C"] for k in ks], "1", "mass scale factor C (eq. 2.12)"),
        "design": _var("pair", np.array([first[k]["design"] for k in ks], dtype=object), None, "wheel design"),
        "design_parameter": _var("pair", [first[k]["parameter"] for k in ks], None,
                                 "four-spoke bend angle theta (rad) or superball chi (1)"),
        "drawbar": _var("pair", [first[k]["drawbar_N"] for k in ks], "N", "drawbar of the base wheel"),
        "rtol": _var(("pair", "tolerance"), cube("rtol"), "1", "integrator relative tolerance"),
        "base_v": _var(("pair", "tolerance"), cube("base_v_m_per_s"), "m s-1", "base wheel mean forward speed"),
        "twin_v": _var(("pair", "tolerance"), cube("twin_v_m_per_s"), "m s-1", "similar twin mean forward speed"),
        "predicted_v": _var(("pair", "tolerance"), cube("predicted_v_m_per_s"), "m s-1", "sqrt(A B) base v (eq. 2.14)"),
        "v_rel_error": _var(("pair", "tolerance"), cube("v_rel_error"), "1", "twin v / predicted v - 1"),
        "base_power": _var(("pair", "tolerance"), cube("base_power_W"), "W", "base wheel mean power"),
        "twin_power": _var(("pair", "tolerance"), cube("twin_power_W"), "W", "similar twin mean power"),
        "predicted_power": _var(("pair", "tolerance"), cube("predicted_power_W"), "W", "C A sqrt(A B) base P (eq. 2.15)"),
        "power_rel_error": _var(("pair", "tolerance"), cube("power_rel_error"), "1", "twin P / predicted P - 1"),
        "status_base": _var(("pair", "tolerance"), status_code("status_base"), None, "base run status (rftcore.status)"),
        "status_twin": _var(("pair", "tolerance"), status_code("status_twin"), None, "twin run status (rftcore.status)"),
    }
    cyl = lambda key: np.array([r[key] for r in cylinder_rows])  # noqa: E731
    v.update({
        "cylinder_zeta": _var("zeta_factor", cyl("zeta"), "1", "material scale factor zeta = rho g zeta_hat (eq. 2.9)"),
        "cylinder_zeta_d_tilde": _var("zeta_factor", cyl("zeta_d_tilde"), "1", "zeta D L^2 / (m g) (eq. 2.6)"),
        "cylinder_v": _var("zeta_factor", cyl("v_m_per_s"), "m s-1", "cylinder mean forward speed"),
        "cylinder_v_over_omega_r": _var("zeta_factor", cyl("v_over_omega_R"), "1", "v / (omega R)"),
        "cylinder_power": _var("zeta_factor", cyl("power_W"), "W", "cylinder mean power"),
        "cylinder_power_tilde": _var("zeta_factor", cyl("power_over_m_g_omega_R"), "1", "P / (m g omega R)"),
        "cylinder_sinkage": _var("zeta_factor", cyl("sinkage_m"), "m", "mean depth of the lowest rim point"),
        "cylinder_twin_v": _var("zeta_factor", cyl("twin_v_m_per_s"), "m s-1", "scaled twin mean forward speed"),
        "cylinder_twin_power": _var("zeta_factor", cyl("twin_power_W"), "W", "scaled twin mean power"),
        "cylinder_v_rel_error": _var("zeta_factor", cyl("v_rel_error"), "1", "twin v / (sqrt(A B) v) - 1"),
        "cylinder_power_rel_error": _var("zeta_factor", cyl("power_rel_error"), "1", "twin P / (C A sqrt(A B) P) - 1"),
        "cylinder_status": _var("zeta_factor", [int(Status[s.upper()]) for s in cyl("status_base")], None, "base run status"),
        "cylinder_twin_status": _var("zeta_factor", [int(Status[s.upper()]) for s in cyl("status_twin")], None, "twin run status"),
    })
    for name in v:
        if "status" in name:  # CF flags, as the sweep cubes
            v[name][2].update(flag_values=np.arange(len(Status), dtype=np.int64), flag_meanings=flag_meanings())
    ds = xr.Dataset(v, coords={
        "pair": ("pair", np.array(ks), {"units": "1", "long_name": "collapse case index k"}),
        "tolerance": ("tolerance", np.array(tols, dtype=object), {"long_name": "thesis (A.1) or tight tolerance"}),
        "zeta_factor": ("zeta_factor", cyl("zeta_factor"), {"units": "1", "long_name": "zeta_hat over the thesis' 2.576/9.81"}),
    })
    ds = ds.merge(traj.rename({k: f"trajectory_{k}" for k in traj.data_vars}))
    ds.attrs.update(Conventions="CF-1.10", title="RFT global scaling law checks (Slonaker 2015, section 2.3)",
                    source=f"rftcore {__version__}", references="Slonaker 2015, MIT BSc thesis, section 2.3",
                    cylinder_factors=np.asarray(sec["cylinder_factors"], float), seed=int(sec["seed"]),
                    cylinder_contact="open rim (rftcore.experiments.open_rim_cylinder)")
    return ds


# --------------------------------------------------------------------------- driver


def _summary(t23, t24, collapse, cylinder_rows, traj, sec, timings) -> str:
    f = format_value
    lines = ["# Scaling study (thesis section 2.3): headline numbers", ""]
    lines += ["## Table 2.4 (Mars 0.1 m four-spoke at 3.71 m/s^2, Earth twin B = 5, C = 8)", ""]
    lines += markdown_table(
        ["settings", "A", "quantity", "Mars", "expected Earth", "Earth", "Earth / expected - 1", "thesis: exp. / Earth"],
        [[r["settings"], f(r["A"], ".10g"), r["quantity"], f(r["mars"], ".7g"), f(r["expected_earth"], ".7g"), f(r["earth"], ".7g"),
          f(r["scaling_rel_error"], ".2e"), f"{r['thesis_expected_earth']:g} / {r['thesis_earth']:g}"] for r in t24])
    lines += ["", "## Collapse test (eqs. 2.14-2.15 for random A, B, C and designs)", ""]
    lines += markdown_table(
        ["tolerance", "design", "rtol", "pairs ok", "max abs v error", "max abs P error"],
        [[r["tolerance"], r["design"], str(r["rtol"]), f"{r['n_ok']}/{r['n_pairs']}", f(r["max_abs_v_rel_error"], ".2e"),
          f(r["max_abs_power_rel_error"], ".2e")] for r in collapse])
    lines += ["", "## Section 2.3.4: open-rim cylinder on ever stiffer beds", ""]
    lines += markdown_table(
        ["zeta x", "v/(omega R)", "slip", "P [W]", "P/(m g omega R)", "sinkage [m]", "twin v err", "twin P err", "status"],
        [[f(r["zeta_factor"], "g"), f(r["v_over_omega_R"], ".6f"), f(r["slip"], ".3e"), f(r["power_W"], ".4g"),
          f(r["power_over_m_g_omega_R"], ".4g"), f(r["sinkage_m"], ".3e"), f(r["v_rel_error"], ".1e"), f(r["power_rel_error"], ".1e"),
          f"{r['status_base']}/{r['status_twin']}"] for r in cylinder_rows])
    lines += ["", "## Figs. 2-14/2-15: Earth trajectory mapped back (eqs. 2.16-2.17) minus Mars, max abs", ""]
    diffs = [[name] + [float(np.max(np.abs(traj[f"diff_{k}"].values[i]))) for k in ("x", "z", "v_x", "v_z")]
             for i, name in enumerate(traj["variant"].values)]
    lines += markdown_table(["variant", "x [m]", "z [m]", "v_x [m/s]", "v_z [m/s]"], diffs, spec=".2e")
    scale = {k: float(np.max(np.abs(traj[f"mars_{k}"].values[0]))) for k in ("x", "z", "v_x", "v_z")}
    lines.append("")
    lines.append("Signal scale (max abs, Mars): " + ", ".join(f"{k} {v:.3g}" for k, v in scale.items()) + ".")
    lines += ["", "## Run time", ""] + [f"- {k}: {v:.1f} s" for k, v in timings.items()]
    return "\n".join(lines) + "\n"


def write_scaling_study(outdir, section: dict | None = None, threads: int = 1, log=None) -> dict:
    """Run the section 2.3 study and write its tables, figures, ``scaling.nc`` and ``summary.md`` into ``outdir``.

    ``section`` overrides :data:`DEFAULT_SECTION`; ``log`` (a path) receives the
    summary.  Returns {"summary": text, "timings": {...}, "collapse": rows, "cylinder": rows}.
    """
    sec = resolve_section(section)
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    timings = {}

    # one pool for every run, the slowest (tight four-spoke) first
    cases = random_cases(sec)
    tasks, assemble, slots = [], [], []
    table_solvers = [("thesis", SolverSettings()), ("tight", _table_tight_solver(sec))]
    for name, solver in reversed(table_solvers):
        tasks.append(lambda s=solver, n=name: table_2_4_check(s, settings=f"{n} (rtol {s.rtol:g}, {s.averaging} averaging)"))
    order = sorted(cases, key=lambda c: c["design"] != "four-spoke")
    pair_jobs = []
    for tol in ("tight", "thesis"):
        for case in order:
            solver = case_solver(case, sec, tol)
            t2, make = pair_tasks(case["geometry"], case["conditions"], case["factors"], solver)
            pair_jobs.append((case, tol, solver, make, len(tasks)))
            tasks += t2
    cyl_cases = cylinder_cases(sec)
    cyl_solver = cylinder_solver(sec)
    cyl_jobs = []
    for case in reversed(cyl_cases):  # stiffest (slowest) first
        t2, make = pair_tasks(case["geometry"], case["conditions"], sec["cylinder_factors"], cyl_solver)
        cyl_jobs.append((case, make, len(tasks)))
        tasks += t2
    cpu, lock = {}, threading.Lock()
    groups = ["Table 2.4"] * 2 + [f"collapse, {tol} tolerance" for _, tol, *_ in pair_jobs for _ in (0, 1)] + \
        ["cylinder"] * (2 * len(cyl_jobs))
    tasks = [_timed(task, group, cpu, lock) for task, group in zip(tasks, groups)]
    _log(f"{len(tasks)} runs on {threads} thread(s): Table 2.4 at two settings, {len(cases)} collapse pairs at two "
         f"tolerances, {len(cyl_cases)} cylinder pairs")
    t0 = time.perf_counter()
    results = _parallel(tasks, threads)
    timings["simulations (Table 2.4, collapse, cylinder), wall"] = time.perf_counter() - t0
    timings.update({f"{k}, CPU": v for k, v in cpu.items()})
    _log("simulations done", t_start)

    t24 = results[1] + results[0]  # thesis first
    pair_rows = []
    for case, tol, solver, make, i in pair_jobs:
        pair_rows.append(_pair_row(case, tol, solver, make(results[i], results[i + 1])))
    pair_rows.sort(key=lambda r: (r["tolerance"] != "thesis", r["k"]))
    cylinder_rows = sorted((_cylinder_row(case, make(results[i], results[i + 1])) for case, make, i in cyl_jobs),
                           key=lambda r: r["zeta_factor"])

    t0 = time.perf_counter()
    traj = trajectory_comparison(sec, threads)
    timings["trajectories (Figs. 2-14, 2-15), wall"] = time.perf_counter() - t0
    _log("trajectories done", t_start)

    t23 = table_2_3_rows()
    write_table(t23, outdir / "table_2_3.csv", outdir / "table_2_3.md", fmt=".6g")
    write_table(t24, outdir / "table_2_4.csv", outdir / "table_2_4.md", fmt=".7g")
    collapse = collapse_summary(pair_rows)
    write_table(collapse, outdir / "collapse.csv", outdir / "collapse.md", fmt=".3g")
    write_table(pair_rows, outdir / "collapse_pairs.csv", outdir / "collapse_pairs.md", fmt=".6g")
    write_table(cylinder_rows, outdir / "cylinder_stiff_bed.csv", outdir / "cylinder_stiff_bed.md", fmt=".6g")
    _trajectory_figure(traj, outdir, "position")
    _trajectory_figure(traj, outdir, "velocity")
    _collapse_figure(pair_rows, outdir)
    _cylinder_figure(cylinder_rows, sec, outdir)
    write_netcdf(scaling_dataset(pair_rows, cylinder_rows, traj, sec), outdir / "scaling.nc")
    timings["total, wall"] = time.perf_counter() - t_start
    summary = _summary(t23, t24, collapse, cylinder_rows, traj, sec, timings)
    write_text(outdir / "summary.md", summary)
    write_log(log, summary)
    _log(f"wrote {outdir}", t_start)
    return {"summary": summary, "timings": timings, "collapse": pair_rows, "cylinder": cylinder_rows, "table_2_4": t24}
