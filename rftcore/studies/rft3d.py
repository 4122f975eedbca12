"""Workflow target ``rft3d`` (issue 19): the 3D resistive force law of Agarwal, Goldman & Kamrin (PNAS 2023) on
wheel meshes, beside the thesis' 2D law (docs/rft3d.md).

1. A grousered wheel (:func:`rftcore.model.outlines.grousered`, extruded): quasi-static drawbar pull, lateral
   force and sinkage against slip at each side-slip angle, at the sinkage that carries the load
   (:func:`rftcore.api.rft3d.slip_curve`): ``grousered_slip.nc`` (slip_angle x slip), its figure.
2. The four-spoke of Table 2.3 (the Mars wheel) driven to its steady state under both laws, and the same wheel
   made wide (width, mass and drawbar times ``wide_factor``: width >> radius), compared per unit width
   (:func:`rftcore.api.simulation.simulate`, :func:`rftcore.api.rft3d.simulate`): ``four_spoke_laws.csv``/``.md``.
3. The two laws' fits over (beta, gamma) at psi = 0, each normalised by its horizontal plate pushed straight
   down: ``alpha_fits.png``.

Config section (``config["rft3d"]``; every key and default in ``workflow/schemas/config.schema.yaml``)::

    rft3d:
      mu_int: 0.4                  # internal friction of the 3D medium
      mu_surf: 0.4                 # interface friction, <= mu_int
      density: null                # rho_c, kg/m^3; null: matched to config medium (Medium3D.matched)
      grousered: {radius: 0.1, n_grousers: 12, height: 0.01, thickness: 0.005, tread_width: 0.15, mass: 10.0}
      slip: {start: -0.2, stop: 0.8, step: 0.1}
      slip_angles_deg: [0.0, 10.0, 20.0]
      phase_average: 4
      four_spoke: {segments_per_bar: 15, plate_thickness: 0.002, turns: 4.0, wide_factor: 10.0}
      alpha_map_points: 61
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import xarray as xr

from rftcore.analysis.engine_tables import table_2_3
from rftcore.api import rft3d as rft3d_api
from rftcore.api.interaction import EquilibriumStatus
from rftcore.api.settings import SolverSettings
from rftcore.api.simulation import simulate
from rftcore.config import grid
from rftcore.kernels.rft3d import alpha_angles
from rftcore.model import media
from rftcore.model.geometry import four_spoke
from rftcore.model.media3d import Medium3D
from rftcore.model.mesh import extruded
from rftcore.model.outlines import grousered
from rftcore.model.status import flag_attrs
from rftcore.model.units import DEG
from rftcore.output.figures.rft3d import alpha_fits_figure, side_slip_figure
from rftcore.output.figures.style import figure_files
from rftcore.output.files import write_log, write_table
from rftcore.output.netcdf import provenance, variable, write_netcdf
from rftcore.studies import section_record

FOLDER = "rft3d"


def products(config: dict) -> list[str]:
    """``grousered_slip.nc``, ``four_spoke_laws.csv``/``.md`` and the two figures."""
    return [
        "grousered_slip.nc",
        "four_spoke_laws.csv",
        "four_spoke_laws.md",
        *figure_files("grousered_slip", "alpha_fits"),
    ]


def medium3d(config: dict) -> Medium3D:
    """The 3D medium of the section: given density, or matched to ``config["medium"]``."""
    s = config[FOLDER]
    return Medium3D.from_settings(s["mu_int"], s["mu_surf"], s["density"], media.medium(config["medium"]))


def grousered_slip(config: dict) -> xr.Dataset:
    """Quasi-static slip curves of the grousered wheel at each side-slip angle: a (slip_angle, slip) Dataset."""
    s = config[FOLDER]
    w = s["grousered"]
    wheel = grousered(float(w["radius"]), int(w["n_grousers"]), float(w["height"]), float(w["thickness"]))
    mesh = extruded(wheel, float(w["tread_width"]))
    medium = medium3d(config)
    slips = grid(s["slip"])
    angles = np.asarray(s["slip_angles_deg"], dtype=float)
    keys = ("sinkage", "drawbar_pull", "lateral_force", "torque", "mx", "mz", "status")
    rows = {k: [] for k in keys}
    for a in angles:
        c = rft3d_api.slip_curve(
            mesh,
            slips,
            float(w["mass"]),
            omega=1.0,
            slip_angle=a * DEG,
            medium=medium,
            gravity=float(config["gravity"]),
            phase_average=int(s["phase_average"]),
        )
        for k in keys:
            rows[k].append(c[k])
    dims = ("slip_angle", "slip")
    units = {
        "sinkage": ("m", "equilibrium sinkage of the lowest point"),
        "drawbar_pull": ("N", "drawbar pull F_x (+: thrust)"),
        "lateral_force": ("N", "lateral force F_y (+: along +y, the axle)"),
        "torque": ("N m", "drive torque"),
        "mx": ("N m", "moment about x through the axle"),
        "mz": ("N m", "moment about z through the axle"),
    }
    data = {k: variable(dims, np.array(rows[k]), u, n) for k, (u, n) in units.items()}
    data["status"] = variable(
        dims,
        np.array(rows["status"], dtype=np.int32),
        None,
        "sinkage solve status",
        **flag_attrs("int32", EquilibriumStatus),
    )
    coords = {
        "slip_angle": ("slip_angle", angles, {"units": "degree", "long_name": "side-slip angle of the axle velocity"}),
        "slip": ("slip", slips, {"units": "1", "long_name": "slip 1 - v_x / (omega R_out)"}),
    }
    attrs = {
        "wheel": f"grousered R = {w['radius']} m, {w['n_grousers']} grousers {w['height']} m x {w['thickness']} m",
        "tread_width_m": float(w["tread_width"]),
        "load_N": float(w["mass"]) * float(config["gravity"]),
        "n_facets": mesh.n_facets,
        "mu_int": medium.mu_int,
        "mu_surf": medium.mu_surf,
        "density_kg_m3": medium.density,
        "phase_average": int(s["phase_average"]),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def four_spoke_laws(config: dict) -> list[dict]:
    """The Table 2.3 Mars four-spoke under both laws, narrow (as printed) and wide, per unit width."""
    s = config[FOLDER]
    f = s["four_spoke"]
    medium = medium3d(config)
    _, base = table_2_3()["mars"]
    geometry = four_spoke(150 * DEG, 0.1, int(f["segments_per_bar"]))
    solver = SolverSettings(averaging="exact", exact_turns=float(f["turns"]))
    rows = []
    for case, k in (("table_2_3", 1.0), ("wide", float(f["wide_factor"]))):
        c = replace(base, width=base.width * k, mass=base.mass * k, drawbar=base.drawbar * k)
        mesh = extruded(geometry, c.width, plate_thickness=float(f["plate_thickness"]))
        two = simulate(geometry, c, solver)
        three = rft3d_api.simulate(mesh, c, solver, medium=medium)
        for law, r in (("rft2d", two.to_dict()), ("rft3d", three)):
            status = r["status"] if isinstance(r["status"], str) else r["status"].name.lower()
            rows.append(
                {
                    "case": case,
                    "law": law,
                    "width_m": c.width,
                    "width_over_radius": c.width / geometry.outer_radius,
                    "mass_kg": c.mass,
                    "status": status,
                    "v_avg_m_s": r["v_avg"],
                    "power_avg_W": r["power_avg"],
                    "power_per_width_W_m": r["power_avg"] / c.width,
                    "slip": r["slip"],
                    "axle_height_m": r["axle_height_avg"],
                }
            )
    return rows


def alpha_fits(config: dict):
    """beta, gamma (rad) and {label: (alpha_r, alpha_z)} of both fits at psi = 0, each over its plate value.

    The same plate and motion in both laws' angles: the 3D law's (beta, gamma) with r = +x give the 2D law's
    beta_2D = -beta (a segment's attack angle is minus its direction angle, model/geometry.py) and gamma_2D =
    pi - gamma (the direction angle of -v, kernels/forces.py); alpha_x of the 2D law is along r.
    """
    n = int(config[FOLDER]["alpha_map_points"])
    beta = np.linspace(-0.5 * math.pi, 0.5 * math.pi, n)
    gamma = np.linspace(-0.5 * math.pi, 0.5 * math.pi, n)
    b, g = np.meshgrid(beta, gamma)
    medium = medium3d(config)
    ar, _, az = alpha_angles(b.ravel(), g.ravel(), np.zeros(b.size), medium.kernel_coefficients())
    plate3 = medium.plate_response()
    two = media.medium(config["medium"])
    ax2, az2 = two.alpha(-b, math.pi - g)
    plate2 = float(two.alpha(0.0, 0.5 * math.pi)[1])
    fits = {
        "2D law (Table 1.1)": (ax2 / plate2, az2 / plate2),
        "3D law (Agarwal 2023)": (ar.reshape(b.shape) / plate3, az.reshape(b.shape) / plate3),
    }
    return beta, gamma, fits


def _markdown(rows: list[dict]) -> list[dict]:
    return [{k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()} for r in rows]


def run(config: dict, inputs: list, outputs: list, threads: int = 1, log=None) -> dict:
    """The workflow target from ``config["rft3d"]``, ``config["medium"]`` and ``config["gravity"]``; outputs as
    :func:`products` (``inputs`` unused; one thread)."""
    names = products(config)
    if len(outputs) != len(names):
        raise ValueError(f"outputs: {len(outputs)} paths for the {len(names)} products {names}")
    files = dict(zip(names, map(Path, outputs)))
    cube = grousered_slip(config)
    write_netcdf(cube, files["grousered_slip.nc"], provenance(section_record(config, FOLDER)))
    curves = {
        f"{a:g} deg": {k: cube[k].sel(slip_angle=a).values for k in ("drawbar_pull", "lateral_force", "sinkage")}
        | {"slip": cube["slip"].values}
        for a in cube["slip_angle"].values
    }
    title = f"{cube.attrs['wheel']}, {cube.attrs['tread_width_m']:g} m wide, load {cube.attrs['load_N']:.4g} N"
    side_slip_figure(curves, files["grousered_slip.png"], title=title)
    rows = four_spoke_laws(config)
    write_table(rows, files["four_spoke_laws.csv"])
    write_table(_markdown(rows), md_path=files["four_spoke_laws.md"])
    beta, gamma, fits = alpha_fits(config)
    alpha_fits_figure(beta, gamma, fits, files["alpha_fits.png"])
    write_log(log, "\n".join(str(r) for r in rows))
    return {name: files[name] for name in names}
