"""Section 2.3 study: the global scaling law checked every way we can (Tables 2.3-2.4, Figs. 2-14/2-15, beyond).

Writes into ``results/scaling``:

- ``table_2_3.csv/.md``: the inputs of the Mars and Earth wheels (A = 2.644 as printed and A = 9.81/3.71),
  the thesis' printed values beside (:func:`rftcore.analysis.engine_tables.table_2_3_rows`);
- ``table_2_4.csv/.md``: Mars, expected Earth (eqs. 2.14-2.15), Earth and the residual, at the thesis'
  settings and at tight tolerance (exact averaging), for both A (:func:`rftcore.analysis.engine_tables.table_2_4_check`,
  the engine check's recipe);
- ``fig_2_14_position_scaling`` and ``fig_2_15_velocity_scaling`` (PNG + PDF): the Earth wheel's x, z and
  v_x, v_z mapped back by eqs. 2.16-2.17 onto the Mars wheel's, with the differences below;
- ``collapse.csv/.md`` (largest errors) and ``collapse_pairs.csv/.md`` (every pair), ``fig_scaling_collapse``:
  random (A, B, C) and random designs, each wheel and its twin simulated, at thesis and tight tolerance;
- ``cylinder_stiff_bed.csv/.md``, ``fig_cylinder_stiff_bed``: section 2.3.4's cylinder on ever stiffer beds
  (v -> omega R, P -> 0), with a scaled twin per zeta; the cylinder is
  :func:`rftcore.model.geometry.open_rim_cylinder` (the solid rule gives a polygonal cylinder no traction:
  docs/experiments.md, docs/scaling.md);
- ``scaling.nc``: collapse, cylinder and trajectory data; ``summary.md``: the headline numbers.

The computations are :mod:`rftcore.analysis.scaling`, the figures
:mod:`rftcore.output.figures.scaling`.  Configuration: the ``scaling`` section of
the validated config (every key and default in ``workflow/schemas/config.schema.yaml``).
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
import xarray as xr

from rftcore.analysis.scaling import scaling_runs
from rftcore.model.status import Status, flag_attrs
from rftcore.output.figures.scaling import collapse_figure, cylinder_figure, trajectory_figure
from rftcore.output.figures.style import figure_files
from rftcore.output.files import format_value, markdown_table, write_log, write_table, write_text
from rftcore.output.netcdf import provenance, variable, write_netcdf

FOLDER = "scaling"
TABLES = ("table_2_3", "table_2_4", "collapse", "collapse_pairs", "cylinder_stiff_bed")
FIGURES = ("fig_2_14_position_scaling", "fig_2_15_velocity_scaling", "fig_scaling_collapse", "fig_cylinder_stiff_bed")
#: Markdown number format per table
TABLE_FORMATS = {
    "table_2_3": ".6g",
    "table_2_4": ".7g",
    "collapse": ".3g",
    "collapse_pairs": ".6g",
    "cylinder_stiff_bed": ".6g",
}


def products(config: dict) -> list[str]:
    """Tables (CSV + Markdown), ``scaling.nc``, ``summary.md`` and the figures (PNG + PDF)."""
    return [
        *(f"{t}.{ext}" for t in TABLES for ext in ("csv", "md")),
        "scaling.nc",
        "summary.md",
        *figure_files(*FIGURES),
    ]


# --------------------------------------------------------------------------- data set


def scaling_dataset(pair_rows: list[dict], cylinder_rows: list[dict], traj: xr.Dataset, sec: dict) -> xr.Dataset:
    """Collapse (pair x tolerance), cylinder (zeta_factor) and trajectory (variant x time) data with units."""
    tols = list(dict.fromkeys(r["tolerance"] for r in pair_rows))
    ks = sorted({r["k"] for r in pair_rows})
    grid = {(r["k"], r["tolerance"]): r for r in pair_rows}
    first = {k: grid[(k, tols[0])] for k in ks}
    per_pair = lambda key: [first[k][key] for k in ks]
    cube = lambda key: np.array([[grid[(k, t)][key] for t in tols] for k in ks])
    codes = lambda key: np.array([[int(Status[grid[(k, t)][key].upper()]) for t in tols] for k in ks])
    pt = ("pair", "tolerance")
    of_design = lambda d: [first[k]["parameter"] if first[k]["design"] == d else math.nan for k in ks]
    v = {
        "A": variable("pair", per_pair("A"), "1", "gravity scale factor A (eq. 2.12)"),
        "B": variable("pair", per_pair("B"), "1", "length scale factor B (eq. 2.12)"),
        "C": variable("pair", per_pair("C"), "1", "mass scale factor C (eq. 2.12)"),
        "design": variable("pair", np.array(per_pair("design"), dtype=object), None, "wheel design"),
        # one parameter per design, each in its own units (NaN for the other design)
        "bend_angle": variable("pair", of_design("four-spoke"), "rad", "four-spoke bend angle theta"),
        "chi": variable("pair", of_design("superball"), "1", "superball shape parameter chi"),
        "drawbar": variable("pair", per_pair("drawbar_N"), "N", "drawbar of the base wheel"),
        "rtol": variable(pt, cube("rtol"), "1", "integrator relative tolerance"),
        "base_v": variable(pt, cube("base_v_m_per_s"), "m s-1", "base wheel mean forward speed"),
        "twin_v": variable(pt, cube("twin_v_m_per_s"), "m s-1", "similar twin mean forward speed"),
        "predicted_v": variable(pt, cube("predicted_v_m_per_s"), "m s-1", "sqrt(A B) base v (eq. 2.14)"),
        "v_rel_error": variable(pt, cube("v_rel_error"), "1", "twin v / predicted v - 1"),
        "base_power": variable(pt, cube("base_power_W"), "W", "base wheel mean power"),
        "twin_power": variable(pt, cube("twin_power_W"), "W", "similar twin mean power"),
        "predicted_power": variable(pt, cube("predicted_power_W"), "W", "C A sqrt(A B) base P (eq. 2.15)"),
        "power_rel_error": variable(pt, cube("power_rel_error"), "1", "twin P / predicted P - 1"),
        "status_base": variable(pt, codes("status_base"), None, "base run status (rftcore.model.status)"),
        "status_twin": variable(pt, codes("status_twin"), None, "twin run status (rftcore.model.status)"),
    }
    cyl = lambda key: np.array([r[key] for r in cylinder_rows])
    cyl_codes = lambda key: [int(Status[s.upper()]) for s in cyl(key)]
    z = "zeta_factor"
    v.update(
        {
            "cylinder_zeta": variable(z, cyl("zeta"), "1", "material scale factor zeta = rho g zeta_hat (eq. 2.9)"),
            "cylinder_zeta_d_tilde": variable(z, cyl("zeta_d_tilde"), "1", "zeta D L^2 / (m g) (eq. 2.6)"),
            "cylinder_v": variable(z, cyl("v_m_per_s"), "m s-1", "cylinder mean forward speed"),
            "cylinder_v_over_omega_r": variable(z, cyl("v_over_omega_R"), "1", "v / (omega R)"),
            "cylinder_power": variable(z, cyl("power_W"), "W", "cylinder mean power"),
            "cylinder_power_tilde": variable(z, cyl("power_over_m_g_omega_R"), "1", "P / (m g omega R)"),
            "cylinder_sinkage": variable(z, cyl("sinkage_m"), "m", "mean depth of the lowest rim point"),
            "cylinder_twin_v": variable(z, cyl("twin_v_m_per_s"), "m s-1", "scaled twin mean forward speed"),
            "cylinder_twin_power": variable(z, cyl("twin_power_W"), "W", "scaled twin mean power"),
            "cylinder_v_rel_error": variable(z, cyl("v_rel_error"), "1", "twin v / (sqrt(A B) v) - 1"),
            "cylinder_power_rel_error": variable(z, cyl("power_rel_error"), "1", "twin P / (C A sqrt(A B) P) - 1"),
            "cylinder_status": variable(z, cyl_codes("status_base"), None, "base run status"),
            "cylinder_twin_status": variable(z, cyl_codes("status_twin"), None, "twin run status"),
        }
    )
    for name in v:
        if "status" in name:  # CF flags, as the sweep cubes
            v[name][2].update(flag_attrs())
    ds = xr.Dataset(
        v,
        coords={
            "pair": variable("pair", np.array(ks), "1", "collapse case index k"),
            "tolerance": variable("tolerance", np.array(tols, dtype=object), None, "thesis (A.1) or tight tolerance"),
            "zeta_factor": variable(z, cyl("zeta_factor"), "1", "zeta_hat over the thesis' 2.576/9.81"),
        },
    )
    ds = ds.merge(traj.rename({k: f"trajectory_{k}" for k in traj.data_vars}))
    ds.attrs.update(
        title="RFT global scaling law checks (Slonaker 2015, section 2.3)",
        references="Slonaker 2015, MIT BSc thesis, section 2.3",
        cylinder_factors=np.asarray(sec["cylinder_factors"], float),
        seed=int(sec["seed"]),
        cylinder_contact="open rim (rftcore.model.geometry.open_rim_cylinder)",
    )
    return ds


# --------------------------------------------------------------------------- summary


def summary_text(t24, collapse, cylinder_rows, traj, timings) -> str:
    """``summary.md``: Table 2.4, the collapse, the stiff-bed cylinder, the trajectory differences, run times."""
    f = format_value
    lines = ["# Scaling study (thesis section 2.3): headline numbers", ""]
    lines += ["## Table 2.4 (Mars 0.1 m four-spoke at 3.71 m/s^2, Earth twin B = 5, C = 8)", ""]
    lines += markdown_table(
        [
            "settings",
            "A",
            "quantity",
            "Mars",
            "expected Earth",
            "Earth",
            "Earth / expected - 1",
            "thesis: exp. / Earth",
        ],
        [
            [
                r["settings"],
                f(r["A"], ".10g"),
                r["quantity"],
                f(r["mars"], ".7g"),
                f(r["expected_earth"], ".7g"),
                f(r["earth"], ".7g"),
                f(r["scaling_rel_error"], ".2e"),
                f"{r['thesis_expected_earth']:g} / {r['thesis_earth']:g}",
            ]
            for r in t24
        ],
    )
    lines += ["", "## Collapse test (eqs. 2.14-2.15 for random A, B, C and designs)", ""]
    lines += markdown_table(
        ["tolerance", "design", "rtol", "pairs ok", "max abs v error", "max abs P error"],
        [
            [
                r["tolerance"],
                r["design"],
                str(r["rtol"]),
                f"{r['n_ok']}/{r['n_pairs']}",
                f(r["max_abs_v_rel_error"], ".2e"),
                f(r["max_abs_power_rel_error"], ".2e"),
            ]
            for r in collapse
        ],
    )
    lines += ["", "## Section 2.3.4: open-rim cylinder on ever stiffer beds", ""]
    lines += markdown_table(
        [
            "zeta x",
            "v/(omega R)",
            "slip",
            "P [W]",
            "P/(m g omega R)",
            "sinkage [m]",
            "twin v err",
            "twin P err",
            "status",
        ],
        [
            [
                f(r["zeta_factor"], "g"),
                f(r["v_over_omega_R"], ".6f"),
                f(r["slip"], ".3e"),
                f(r["power_W"], ".4g"),
                f(r["power_over_m_g_omega_R"], ".4g"),
                f(r["sinkage_m"], ".3e"),
                f(r["v_rel_error"], ".1e"),
                f(r["power_rel_error"], ".1e"),
                f"{r['status_base']}/{r['status_twin']}",
            ]
            for r in cylinder_rows
        ],
    )
    lines += ["", "## Figs. 2-14/2-15: Earth trajectory mapped back (eqs. 2.16-2.17) minus Mars, max abs", ""]
    diffs = [
        [name] + [float(np.max(np.abs(traj[f"diff_{k}"].values[i]))) for k in ("x", "z", "v_x", "v_z")]
        for i, name in enumerate(traj["variant"].values)
    ]
    lines += markdown_table(["variant", "x [m]", "z [m]", "v_x [m/s]", "v_z [m/s]"], diffs, spec=".2e")
    scale = {k: float(np.max(np.abs(traj[f"mars_{k}"].values[0]))) for k in ("x", "z", "v_x", "v_z")}
    lines.append("")
    lines.append("Signal scale (max abs, Mars): " + ", ".join(f"{k} {v:.3g}" for k, v in scale.items()) + ".")
    lines += ["", "## Run time", ""] + [f"- {k}: {v:.1f} s" for k, v in timings.items()]
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- driver


def run(config: dict, inputs: list, outputs: list, threads: int = 1, log=None) -> dict:
    """Run the section 2.3 study from ``config["scaling"]`` and write ``outputs`` (in the order of :func:`products`).

    ``log`` (a path) receives the summary.  Returns {"summary": text, "timings":
    {...}, "collapse": pair rows, "cylinder": rows, "table_2_4": rows}.
    """
    sec = config["scaling"]
    t_start = time.perf_counter()
    paths = dict(zip(products(config), map(Path, outputs)))
    out = scaling_runs(sec, threads)
    tables = {
        "table_2_3": out["table_2_3"],
        "table_2_4": out["table_2_4"],
        "collapse": out["collapse"],
        "collapse_pairs": out["pairs"],
        "cylinder_stiff_bed": out["cylinder"],
    }
    for name, rows in tables.items():
        write_table(rows, paths[f"{name}.csv"], paths[f"{name}.md"], fmt=TABLE_FORMATS[name])
    traj = out["trajectories"]
    trajectory_figure(traj, paths["fig_2_14_position_scaling.png"], "position")
    trajectory_figure(traj, paths["fig_2_15_velocity_scaling.png"], "velocity")
    collapse_figure(out["pairs"], paths["fig_scaling_collapse.png"])
    cylinder_figure(out["cylinder"], sec, paths["fig_cylinder_stiff_bed.png"])
    write_netcdf(scaling_dataset(out["pairs"], out["cylinder"], traj, sec), paths["scaling.nc"], provenance(sec))
    timings = {**out["timings"], "total, wall": time.perf_counter() - t_start}
    summary = summary_text(out["table_2_4"], out["collapse"], out["cylinder"], traj, timings)
    write_text(paths["summary.md"], summary)
    write_log(log, summary)
    return {
        "summary": summary,
        "timings": timings,
        "collapse": out["pairs"],
        "cylinder": out["cylinder"],
        "table_2_4": out["table_2_4"],
    }
