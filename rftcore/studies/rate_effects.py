"""Target ``rate_effects`` (issue 18): quasi-static RFT against dynamic RFT as the wheel spins faster.

A cylinder and the thesis' four-spoke at omega / omega_0 = ``omega_ratio`` (omega_0 = sqrt(g / l), l the
wheel's outer diameter, as Agarwal, Karsai, Goldman & Kamrin 2021 scale their Fig. 3), each run with RFT and
with dynamic RFT (eq. 4: the rear free-surface drop and the inertial term, ``drft_surface_drop`` and
``drft_lambda``); v, sinkage and P per point, and the first omega / omega_0 where the two models part by more
than ``part_rtol`` in v.  The paper finds its wheel quasi-static below omega / omega_0 = 0.46.  See
docs/media.md.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from rftcore.api.settings import Conditions, SolverSettings, solver_from_config
from rftcore.api.simulation import sweep
from rftcore.config import grid
from rftcore.model.geometry import cylinder, four_spoke
from rftcore.model.media import medium
from rftcore.model.status import Status, flag_attrs
from rftcore.model.units import DEG
from rftcore.output.figures.media import rate_effects_figure
from rftcore.output.figures.style import figure_files
from rftcore.output.files import write_log, write_table
from rftcore.output.netcdf import provenance, write_netcdf
from rftcore.studies import output_paths

FOLDER = "rate_effects"
FIGURE = "fig_rate_effects"
#: Agarwal et al. 2021, Fig. 3A: the wheel's v - omega line breaks above omega / omega_0 = 0.46 (30 RPM).
PAPER_QUASI_STATIC_RATIO = 0.46
VARIABLES = {
    "v_avg": ("m s-1", "mean forward axle speed"),
    "sinkage_avg": ("m", "mean depth of the lowest body point"),
    "power_avg": ("W", "mean power dissipated"),
}


def products(config: dict) -> list[str]:
    return ["cube.nc", "rate_effects.csv", "rate_effects.md", *figure_files(FIGURE)]


def designs(section: dict) -> dict:
    """{name: (geometry, mass kg, solver contact smoothing m/s)}: the cylinder and the four-spoke of the section."""
    return {
        "cylinder": (
            cylinder(float(section["cylinder_radius"]), int(section["n_segments"])),
            float(section["cylinder_mass"]),
            section["contact_smoothing"],
        ),
        "four_spoke": (
            four_spoke(
                float(section["bend_angle_deg"]) * DEG, float(section["length"]), int(section["segments_per_bar"])
            ),
            float(section["mass"]),
            0.0,
        ),
    }


def compute(config: dict, threads: int = 1) -> xr.Dataset:
    """The cube design x model (rft, drft) x omega_ratio."""
    section = config[FOLDER]
    ratios = grid(section["omega_ratio"])
    gravity = float(config["gravity"])
    sand = medium(config["medium"])
    if sand.bulk_density is None:  # the inertial term needs rho: the section's (Agarwal et al.'s poppy seeds)
        sand = sand.with_bulk_density(float(section["bulk_density_kg_m3"]))
    width = float(section["tread_width"])
    models = {"rft": (0.0, 0.0), "drft": (float(section["drft_lambda"]), float(section["drft_surface_drop"]))}
    base = solver_from_config(config["solver"])
    data = {name: np.full((2, len(models), ratios.size), np.nan) for name in VARIABLES}
    status = np.zeros((2, len(models), ratios.size), dtype=np.int64)
    diameters, masses = [], []
    for i, (geometry, mass, smoothing) in enumerate(designs(section).values()):
        diameter = 2.0 * geometry.outer_radius
        diameters.append(diameter)
        masses.append(mass)
        omega0 = math.sqrt(gravity / diameter)
        solver = SolverSettings(**{**base.__dict__, "contact_smoothing": float(smoothing)}).validate()
        for j, (lam, drop) in enumerate(models.values()):
            conds = [
                Conditions(
                    omega=float(r) * omega0,
                    mass=mass,
                    width=width,
                    gravity=gravity,
                    medium=sand,
                    drft_lambda=lam,
                    drft_surface_drop=drop,
                ).validate()
                for r in ratios
            ]
            out = sweep(geometry, conds, solver, threads=threads)
            for key in VARIABLES:
                data[key][i, j] = out[key]
            status[i, j] = out["status"]
    dims = ("design", "model", "omega_ratio")
    cube = xr.Dataset(
        {
            **{k: (dims, v, {"units": VARIABLES[k][0], "long_name": VARIABLES[k][1]}) for k, v in data.items()},
            "status": (dims, status, {"long_name": "point status (rftcore.Status)", **flag_attrs()}),
        },
        coords={
            "design": ("design", list(designs(section)), {"long_name": "wheel"}),
            "model": ("model", list(models), {"long_name": "rft: quasi-static; drft: dynamic RFT (eq. 4)"}),
            "omega_ratio": ("omega_ratio", ratios, {"units": "1", "long_name": "omega / omega_0, omega_0 = sqrt(g/l)"}),
            "diameter": ("design", np.array(diameters), {"units": "m", "long_name": "outer diameter l"}),
            "gravity": ((), gravity, {"units": "m s-2", "long_name": "gravity"}),
            "load": ("design", np.array(masses) * gravity, {"units": "N", "long_name": "wheel weight m g"}),
        },
    )
    cube["parting_ratio"] = ("design", parting_ratios(cube, float(section["part_rtol"])))
    cube["parting_ratio"].attrs = {
        "units": "1",
        "long_name": f"first omega / omega_0 where |v_drft / v_rft - 1| > {section['part_rtol']:g} (or a point fails)",
    }
    cube.attrs.update(
        title="Rate effects: RFT against dynamic RFT (Agarwal et al. 2021, eq. 4)",
        drft_lambda=models["drft"][0],
        drft_surface_drop=models["drft"][1],
        bulk_density_kg_m3=float(sand.bulk_density),
    )
    return cube


def parting_ratios(cube: xr.Dataset, rtol: float) -> np.ndarray:
    """Per design: the first omega / omega_0 where v differs by more than ``rtol`` or one model's point fails."""
    out = []
    for d in cube["design"].values:
        one = cube.sel(design=d)
        v_r, v_d = one["v_avg"].sel(model="rft").values, one["v_avg"].sel(model="drft").values
        ok = (one["status"].sel(model="rft").values == Status.OK) & (
            one["status"].sel(model="drft").values == Status.OK
        )
        with np.errstate(divide="ignore", invalid="ignore"):
            parted = ~ok | (np.abs(v_d / v_r - 1.0) > rtol)
        idx = np.flatnonzero(parted)
        out.append(float(one["omega_ratio"].values[idx[0]]) if idx.size else math.nan)
    return np.array(out)


def rows(cube: xr.Dataset) -> list[dict]:
    out = []
    for d in cube["design"].values:
        one = cube.sel(design=d)
        for r in cube["omega_ratio"].values:
            p = one.sel(omega_ratio=r)
            rft, drft = p.sel(model="rft"), p.sel(model="drft")
            out.append(
                {
                    "design": str(d),
                    "omega_ratio": float(r),
                    "v_rft": float(rft["v_avg"]),
                    "v_drft": float(drft["v_avg"]),
                    "sinkage_rft": float(rft["sinkage_avg"]),
                    "sinkage_drft": float(drft["sinkage_avg"]),
                    "power_rft": float(rft["power_avg"]),
                    "power_drft": float(drft["power_avg"]),
                    "v_ratio": float(drft["v_avg"] / rft["v_avg"]),
                    "status_rft": Status(int(rft["status"])).name.lower(),
                    "status_drft": Status(int(drft["status"])).name.lower(),
                    "parted": bool(r >= float(one["parting_ratio"])),
                }
            )
    return out


def run(config: dict, inputs, outputs, threads: int = 1, log=None):
    """The workflow target from ``config["rate_effects"]`` and ``config["medium"]``; outputs as :func:`products`."""
    paths = output_paths(products(config), outputs)
    cube = compute(config, threads)
    write_netcdf(cube, paths["cube.nc"], provenance(config))
    write_table(rows(cube), paths["rate_effects.csv"], paths["rate_effects.md"], fmt=".4g")
    rate_effects_figure(cube, paths[f"{FIGURE}.png"], PAPER_QUASI_STATIC_RATIO)
    parts = ", ".join(f"{d}: {p:g}" for d, p in zip(cube["design"].values, cube["parting_ratio"].values))
    write_log(log, f"rate_effects: RFT and DRFT part (omega / omega_0) at {parts}\n")
