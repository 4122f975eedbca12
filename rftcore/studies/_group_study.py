"""What the length and mass studies share (sections 2.1.2, 2.1.3): the four-spoke cube with one more dimension.

Not a target: ``length_study`` and ``mass_study`` each state their group, files and thesis table, and call
:func:`run_group_study`.
"""

from __future__ import annotations

import xarray as xr

from rftcore.analysis.optima import table_rows
from rftcore.model.units import DEG
from rftcore.output.figures.contours import all_contours_figure, grid_figure
from rftcore.output.files import write_log, write_table
from rftcore.studies import output_paths


def run_group_study(config, inputs, outputs, log, *, study, products, group, figures, table, thesis_table, fixed_label):
    """Figures by ``group`` value and the table of optimum angles beside the thesis' (``thesis_table``: name, rows,
    overall row); ``fixed_label(cube)`` names the parameter held fixed, for the titles."""
    section = config[study]
    path = output_paths(products, outputs)
    outdir = path[f"{table}.md"].parent
    cube = xr.load_dataset(inputs[0])
    if group not in cube.dims:
        raise ValueError(f"{study}.{group} must be a list of values (found a single value)")
    within = tuple(a * DEG for a in section["validity_deg"])
    fixed = fixed_label(cube)
    grid_figure(
        cube, group, outdir / figures[0], within=within, title=f"four-spoke by {group}, {fixed} (thesis average)"
    )
    all_contours_figure(cube, group, outdir / figures[1], title=f"four-spoke contours for every {group}, {fixed}")
    name, reference, overall = thesis_table
    rows = table_rows(cube, group, section["validity_deg"], reference, overall)
    write_table(rows, path[f"{table}.csv"], path[f"{table}.md"], fmt=".2f")
    write_log(log, f"{name}\n" + path[f"{table}.md"].read_text())
