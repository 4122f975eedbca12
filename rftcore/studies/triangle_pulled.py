"""Workflow target ``triangle_pulled``: thesis sections 2.4.1-2.4.2 (Figs. 2-17, 2-19, 2-20).

The optimum horizontally pulled curve of both solvers and both measures and
the pulled triangle against its vertex depth, computed by
:mod:`rftcore.analysis.variational` and written here: ``pulled.nc``,
``optimum_curve.nc`` (with the run's provenance), the comparison with the
thesis as ``summary.csv`` / ``summary.md`` (the Markdown also goes to the
log), and the three figures of :mod:`rftcore.output.figures.triangle`.
See docs/variational.md.
"""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from rftcore.analysis.readings import pulled_reading_rows
from rftcore.analysis.variational import (
    DEFAULT_DIRECT_CELLS,
    DEFAULT_EL_CELLS,
    DEFAULT_HEIGHT,
    DEFAULT_MAX_SLOPE,
    DEFAULT_SEGMENTS_PER_BAR,
    DEFAULT_TREAD_WIDTH,
    MEASURES,
    SOLVERS,
    summary_rows,
    triangle_pulled_datasets,
)
from rftcore.model import media
from rftcore.model.media import GENERIC_SAND, Medium
from rftcore.model.units import EARTH_GRAVITY
from rftcore.output.figures import triangle as figs
from rftcore.output.figures.style import figure_files
from rftcore.output.files import markdown_table, write_log, write_table, write_text
from rftcore.output.netcdf import provenance, write_netcdf
from rftcore.studies import section_record

FOLDER = "triangle_pulled"


def products(config: dict) -> list[str]:
    """The files under ``results/triangle_pulled/`` (the same for every config)."""
    return [
        "pulled.nc",
        "optimum_curve.nc",
        "summary.csv",
        "summary.md",
        *figure_files(*figs.STEMS.values()),
        "readings.csv",
        "readings.md",
    ]


def summary_markdown(rows: list[dict], curves: xr.Dataset, pulled: xr.Dataset) -> str:
    """summary.md: the run's settings, the table of :func:`rftcore.analysis.variational.summary_rows`, bound shares."""
    lines = [
        "# Section 2.4.1-2.4.2: optimum pulled curve and pulled triangle",
        "",
        f"Height {curves.attrs['height']:g} m, tread width {curves.attrs['tread_width']:g} m, objective: "
        f"{curves.attrs['objective']}, slope bound |psi'| <= {curves.attrs['max_slope']:g}; triangle width "
        f"{pulled.attrs['width']:.4g} m. Fractions of the height. See docs/variational.md.",
        "",
    ]
    lines += markdown_table(
        ["quantity", "solver", "measure", "ours", "thesis", "ours - thesis"],
        [
            [
                r["quantity"],
                r["solver"],
                r["measure"],
                f"{r['ours']:.4f}",
                f"{r['thesis']:.2f}",
                f"{r['difference']:+.4f}",
            ]
            for r in rows
        ],
    )
    bound = [f"{s} {m}: {curves.attrs[f'bound_fraction_{s}_{m}']:.3f}" for s in SOLVERS for m in MEASURES]
    lines += [
        "",
        "Share of the depth where the slope bound is active (the ds optimum exists only with a bound): "
        + ", ".join(bound)
        + ".",
    ]
    return "\n".join(lines) + "\n"


def _write(files: dict, datasets: dict, medium: Medium, attrs: dict | None, log=None) -> dict:
    """Write every product to ``files`` ({product name: path}); returns {key: path} (figures: the PNG).
    ``medium``: the one ``datasets`` were made in (the readings make a few more pulled-tread optima in it)."""
    curves, pulled = datasets["optimum_curve"], datasets["pulled"]
    paths = {"pulled": files["pulled.nc"], "optimum_curve": files["optimum_curve.nc"]}
    write_netcdf(pulled, paths["pulled"], attrs)
    write_netcdf(curves, paths["optimum_curve"], attrs)
    for key, draw, ds in (
        ("fig_2_17", figs.figure_2_17, curves),
        ("fig_2_19", figs.figure_2_19, pulled),
        ("fig_2_20", figs.figure_2_20, pulled),
    ):
        paths[key] = draw(ds, files[f"{figs.STEMS[key]}.png"])[0]  # save_figure writes every FIGURE_FORMATS beside it
    rows = summary_rows(curves, pulled, datasets["pulled_thesis_width"])
    paths["summary_csv"], paths["summary_md"] = files["summary.csv"], files["summary.md"]
    write_table(rows, paths["summary_csv"])
    text = summary_markdown(rows, curves, pulled)
    write_text(paths["summary_md"], text)
    # issue 21's readings of the marked numbers (docs/studies.md, "Readings"): a few pulled-tread optima
    paths["readings_csv"], paths["readings_md"] = files["readings.csv"], files["readings.md"]
    write_table(pulled_reading_rows(curves, pulled, medium), paths["readings_csv"], paths["readings_md"], fmt=".4g")
    write_log(log, text + paths["readings_md"].read_text())
    return paths


def write_triangle_pulled(
    outdir,
    height: float = DEFAULT_HEIGHT,
    width: float | None = None,
    tread_width: float = DEFAULT_TREAD_WIDTH,
    n_depths: int = 99,
    segments_per_bar: int = DEFAULT_SEGMENTS_PER_BAR,
    medium: Medium = GENERIC_SAND,
    gravity: float = EARTH_GRAVITY,
    max_slope: float = DEFAULT_MAX_SLOPE,
    n_cells_el: int = DEFAULT_EL_CELLS,
    n_cells_direct: int = DEFAULT_DIRECT_CELLS,
    force_target: float | None = None,
    config: dict | None = None,
    log=None,
) -> dict:
    """Sections 2.4.1-2.4.2 into ``outdir``: :func:`products`, from any parameters (tests, exploration).

    ``width`` (m) of the triangle: None takes the dz-measure variational
    optimum of this run (:func:`rftcore.analysis.variational.triangle_pulled_datasets`).
    ``config`` goes into the NetCDF provenance.  Returns {name: path}.
    """
    datasets = triangle_pulled_datasets(
        height,
        width,
        tread_width,
        n_depths,
        segments_per_bar,
        medium,
        gravity,
        max_slope,
        n_cells_el,
        n_cells_direct,
        force_target,
    )
    outdir = Path(outdir)
    files = {name: outdir / name for name in products({})}
    return _write(files, datasets, medium, provenance(config), log)


def run(config: dict, inputs: list, outputs: list, threads: int = 1, log=None) -> dict:
    """The workflow target from ``config["triangle_pulled"]`` and ``config["medium"]``; outputs as :func:`products`.

    ``inputs`` is unused (nothing upstream) and so is ``threads`` (one core).  The summary goes to ``log``.
    """
    names = products(config)
    if len(outputs) != len(names):
        raise ValueError(f"outputs: {len(outputs)} paths for the {len(names)} products {names}")
    section = config[FOLDER]
    sand = media.medium(config["medium"])
    datasets = triangle_pulled_datasets(
        height=float(section["height"]),
        width=float(section["width"]),
        tread_width=float(section["tread_width"]),
        n_depths=int(section["n_depths"]),
        segments_per_bar=int(section["segments_per_bar"]),
        medium=sand,
    )
    return _write(dict(zip(names, map(Path, outputs))), datasets, sand, provenance(section_record(config, FOLDER)), log)
