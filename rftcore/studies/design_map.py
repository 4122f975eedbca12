"""Target ``design_map`` (issue 20): the four-spoke's best bend angle for every condition of a grid, and the
regret of keeping the thesis' one design (docs/design.md).

:func:`rftcore.analysis.design_map.design_map` over ``omega`` x ``mass`` x ``drawbar_fraction`` x ``gravity``
(the table a shape-changing wheel's controller would read), written as ``cube.nc``; every condition's row in
``regret.csv``/``.md``; the conditions where the fixed design loses more than ``regret_threshold`` (in v or in
cost of transport) in ``loses.md``; two figures (the best angles; the regrets).

Config section (``config["design_map"]``; keys and defaults in ``workflow/schemas/config.schema.yaml``)::

    design_map:
      omega: [3.0, 5.2, 7.4]           # rad/s: the four_spoke grid's ends and middle
      mass: [30.0, 68.0, 150.0]        # kg
      drawbar_fraction: [0.0, 0.05, 0.1]
      gravity: [9.81, 3.71, 1.62]      # Earth, Mars (Table 2.3), Moon
      bend_angle_deg: [45.0, 315.0]    # bounds of the search (the four_spoke grid's)
      fixed_bend_angle_deg: 160.0      # the thesis' design (section 2.1.1)
      length: 0.25
      tread_width: 0.01
      segments_per_bar: 45
      budget: 20
      regret_threshold: 0.1

plus ``config["solver"]`` and ``config["medium"]``.
"""

from __future__ import annotations

from rftcore.analysis.design_map import UNSURE_INFEASIBLE_SHARE, design_map, regret_rows, unsure
from rftcore.api.settings import solver_from_config
from rftcore.model import media
from rftcore.model.units import DEG
from rftcore.output.figures.design import design_map_figure, regret_figure
from rftcore.output.figures.style import figure_files
from rftcore.output.files import markdown_table, write_log, write_table, write_text
from rftcore.output.netcdf import provenance, write_netcdf
from rftcore.studies import output_paths

FOLDER = "design_map"
FIGURES = ("fig_design_map", "fig_regret")


def products(config: dict) -> list[str]:
    return ["cube.nc", "regret.csv", "regret.md", "loses.md", *figure_files(*FIGURES)]


def run(config: dict, inputs, outputs, threads: int = 1, log=None):
    section = config[FOLDER]
    path = output_paths(products(config), outputs)
    low, high = (float(a) * DEG for a in section["bend_angle_deg"])
    ds = design_map(
        section["omega"],
        section["mass"],
        section["drawbar_fraction"],
        section["gravity"],
        bounds=(low, high),
        fixed_angle=float(section["fixed_bend_angle_deg"]) * DEG,
        length=float(section["length"]),
        tread_width=float(section["tread_width"]),
        segments_per_bar=int(section["segments_per_bar"]),
        solver=solver_from_config(config["solver"]),
        medium=media.medium(config["medium"]),
        budget=int(section["budget"]),
        threads=threads,
    )
    write_netcdf(ds, path["cube.nc"], provenance(section))
    threshold = float(section["regret_threshold"])
    rows = regret_rows(ds, threshold)
    write_table(rows, path["regret.csv"], path["regret.md"], fmt=".4g")
    loses = [r for r in rows if r["fixed_loses_more_than_threshold"]]
    unsteady = [r for r in rows if r["fixed_status"] != "ok"]
    columns = ("gravity", "omega_rad_s", "mass_kg", "drawbar_fraction", "regret_v_percent", "regret_cot_percent")
    steady_v = [r["regret_v_percent"] for r in rows if r["fixed_status"] == "ok"]
    unsteady_text = "; ".join(
        f"{r['gravity']} omega {r['omega_rad_s']:g}, m {r['mass_kg']:g}, DB {r['drawbar_fraction']:g} "
        f"({r['fixed_status']})"
        for r in unsteady
    )
    lines = [
        f"# Where the fixed {section['fixed_bend_angle_deg']:g} deg design loses more than {100 * threshold:g}%",
        "",
        f"{len(loses)} of {len(rows)} conditions (v or cost of transport); the fixed design has no steady state in "
        f"{len(unsteady)}; its largest v regret where steady is {max(steady_v, default=float('nan')):.3g}%.",
        "",
        *markdown_table(columns, [[r[c] for c in columns] for r in loses], ".4g"),
        "",
        f"Conditions where the fixed design has no steady state (status): {unsteady_text or 'none'}.",
        "",
        f"Best angles unsure (the searches found more than {100 * UNSURE_INFEASIBLE_SHARE:g}% of their designs "
        f"infeasible, so the feasible angles are fragmented; `best_angles_unsure` in regret.csv): "
        f"{sum(r['best_angles_unsure'] for r in rows)} of {len(rows)} conditions.",
        "",
    ]
    write_text(path["loses.md"], "\n".join(lines))
    outdir = path["loses.md"].parent
    design_map_figure(ds, outdir / FIGURES[0], unsure(ds))
    regret_figure(ds, outdir / FIGURES[1], threshold)
    write_log(log, "\n".join(lines))
    return path
