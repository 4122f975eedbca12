"""Workflow target ``slip_curves`` (issue 16): drawbar pull, torque, sinkage and efficiency against slip.

A cube design x load x slip of quasi-static slip curves (:mod:`rftcore.analysis.slip_curves`; a point without
equilibrium is NaN with its status), the dynamic points (free-wheel runs under the quasi-static drawbar pulls) as
a second Dataset, a summary table, and one figure per design (DP, sinkage and torque against slip, the dynamic
points overlaid; :mod:`rftcore.output.figures.slip_curves`). See docs/interaction.md.

Config section (``config["slip_curves"]``)::

    slip_curves:
      loads_N: [80, 130, 150, 190]            # Agarwal et al. 2019
      slip: {start: -0.5, stop: 0.9, step: 0.025}
      omega: 1.0                              # rad/s (sets only the power's scale)
      phase_average: 8
      contact_smoothing: 0.0                  # m/s, quasi-static curves (0: the thesis' rule)
      dynamic_slips: [-0.3, 0.0, 0.2, 0.4, 0.6, 0.8]   # [] for none
      dynamic_contact_smoothing: 0.001        # m/s, the dynamic runs and their quasi-static reference
      designs:
        - {name: cylinder, design: cylinder, radius: 0.13, n_segments: 200, tread_width: 0.16}
        - {name: four_spoke_160, design: four-spoke, bend_angle_deg: 160, length: 0.066, tread_width: 0.16}
        - {name: superball_chi2, design: superball, chi: 2.0, radius: 0.13, n_segments: 200, tread_width: 0.16}

plus ``config["medium"]`` (a catalogue name or a medium file: :func:`rftcore.model.media.medium`) and
``config["gravity"]``. Every key and default is in ``workflow/schemas/config.schema.yaml``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from rftcore.analysis.slip_curves import as_curves, design_slip_curves
from rftcore.config import config_key, grid
from rftcore.model import media, outlines
from rftcore.output.figures.slip_curves import slip_curve_figure
from rftcore.output.figures.style import figure_files
from rftcore.output.files import write_log, write_table
from rftcore.output.netcdf import provenance, write_netcdf
from rftcore.studies import section_record

FOLDER = "slip_curves"


def products(config: dict) -> list[str]:
    """``cube.nc``, ``dynamic.nc``, ``summary.csv`` and one figure per design (``<name>_slip_curves``)."""
    names = [d["name"] for d in config[FOLDER]["designs"]]
    return ["cube.nc", "dynamic.nc", "summary.csv", *figure_files(*(f"{n}_slip_curves" for n in names))]


def design_geometry(spec: dict, where: str = f"{FOLDER}.designs"):
    """The geometry of one entry of ``designs`` (any design, the user's own outlines too); errors name ``where``."""
    return outlines.design_geometry(spec, where)


def compute(config: dict, threads: int = 1) -> dict:
    """{"cube": Dataset (design, load, slip), "dynamic": Dataset (design, load, point) or None, "groups": per
    design the figure's curves}."""
    section = config[FOLDER]
    medium = media.medium(config["medium"])
    slips = grid(section["slip"])
    loads = np.asarray(section["loads_N"], dtype=np.float64)
    dynamic_slips = list(section["dynamic_slips"])
    cubes, dyns, groups, radii = [], [], {}, []
    for i, spec in enumerate(section["designs"]):
        g = design_geometry(spec, config_key((FOLDER, "designs", i)))
        res = design_slip_curves(
            g,
            loads,
            slips,
            width=float(spec["tread_width"]),
            omega=float(section["omega"]),
            gravity=float(config["gravity"]),
            medium=medium,
            contact_smoothing=float(section["contact_smoothing"]),
            phase_average=int(section["phase_average"]),
            dynamic_slips=dynamic_slips,
            dynamic_contact_smoothing=float(section["dynamic_contact_smoothing"]),
            threads=threads,
        )
        cubes.append(res["quasi_static"])
        radii.append(g.outer_radius)
        if res["dynamic"] is not None:
            dyns.append(res["dynamic"])
        groups[spec["name"]] = (
            g,
            [
                dict(
                    label=f"{w:g} N",
                    quasi_static=as_curves(res["quasi_static"], i),
                    **(
                        dict(
                            reference=as_curves(res["reference"], i),
                            reference_label=f"dashed: quasi-static, contact ramp "
                            f"{section['dynamic_contact_smoothing']:g} m/s",
                            dynamic=as_curves(res["dynamic"], i),
                        )
                        if res["dynamic"] is not None
                        else {}
                    ),
                )
                for i, w in enumerate(loads)
            ],
        )
    names = [d["name"] for d in section["designs"]]
    design = ("design", names, {"long_name": "design entry of config slip_curves.designs"})
    cube = _stacked(cubes, design)
    cube["outer_radius"] = ("design", radii, {"units": "m", "long_name": "outer radius of the design"})
    cube.attrs.update(contact_smoothing_m_s=float(section["contact_smoothing"]), phase_average=section["phase_average"])
    dyn = _stacked(dyns, design) if dyns else None
    return {"cube": cube, "dynamic": dyn, "groups": groups}


def _stacked(cubes: list[xr.Dataset], design: tuple) -> xr.Dataset:
    """The designs' curves along ``design``: each variable keeps its units and long name (the first design's,
    which every design shares); the per-design global attributes (the design, its width) are dropped."""
    cube = xr.concat(cubes, dim="design", combine_attrs="override").assign_coords(design=design)
    cube.attrs = {}
    return cube


def summary_rows(cube: xr.Dataset) -> list[dict]:
    """Per design and load: the peak drawbar pull and its slip, the sinkage at zero slip, the best efficiency."""
    rows = []
    for d in cube["design"].values:
        for w in cube["load"].values:
            one = cube.sel(design=d, load=w)
            dp = one["drawbar_pull"].values
            eff = one["efficiency"].values
            ok = np.isfinite(dp)
            k = int(np.nanargmax(dp)) if ok.any() else None
            at_zero = one["sinkage"].values[np.argmin(np.abs(one["slip"].values))]
            rows.append(
                {
                    "design": str(d),
                    "load_N": float(w),
                    "peak_drawbar_pull_N": float(dp[k]) if k is not None else float("nan"),
                    "slip_at_peak": float(one["slip"].values[k]) if k is not None else float("nan"),
                    "sinkage_at_zero_slip_m": float(at_zero),
                    "best_efficiency": float(np.nanmax(eff)) if np.isfinite(eff).any() else float("nan"),
                    "points_ok": int(np.count_nonzero(one["status"].values == 0)),
                    "points": int(one["status"].size),
                }
            )
    return rows


def run(config: dict, inputs: list, outputs: list, threads: int = 1, log=None) -> dict:
    """The workflow target from ``config["slip_curves"]`` and ``config["medium"]``; outputs as :func:`products`.

    ``inputs`` is unused (nothing upstream); ``threads`` run the dynamic points.  The summary goes to ``log``.
    """
    names = products(config)
    if len(outputs) != len(names):
        raise ValueError(f"outputs: {len(outputs)} paths for the {len(names)} products {names}")
    files = dict(zip(names, map(Path, outputs)))
    result = compute(config, threads)
    attrs = provenance(section_record(config, FOLDER))
    write_netcdf(result["cube"], files["cube.nc"], attrs)
    dyn = result["dynamic"]
    if dyn is None:  # an empty Dataset keeps the product list fixed
        dyn = xr.Dataset(attrs={"comment": "no dynamic points (slip_curves.dynamic_slips is empty)"})
    write_netcdf(dyn, files["dynamic.nc"], attrs)
    rows = summary_rows(result["cube"])
    write_table(rows, files["summary.csv"])
    paths = {"cube": files["cube.nc"], "dynamic": files["dynamic.nc"], "summary": files["summary.csv"]}
    for name, (g, groups) in result["groups"].items():
        png = files[f"{name}_slip_curves.png"]
        title = f"{name}: {g.design}, R_out = {g.outer_radius:.3g} m"
        paths[name] = slip_curve_figure(groups, png, title=title)[0]
    write_log(log, "\n".join(str(r) for r in rows))
    return paths
