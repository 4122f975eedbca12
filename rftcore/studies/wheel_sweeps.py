"""Target ``wheel_sweeps``: your own wheels over the conditions, each a cube as ``rft sweep`` writes it.

Every entry of ``config["wheel_sweeps"]["sweeps"]`` names a wheel (any design of
:func:`rftcore.model.outlines.design_geometry`: an outline file, a polar formula, a grousered rim or a built-in
design), its tread width and grids of omega and mass (and optionally drawbar); the config's medium, gravity and
solver settings apply. Each becomes ``<name>.nc`` (:func:`rftcore.api.cubes.condition_cube`: one dimension per
condition with more than one value, failed points NaN with their status) and a figure ``<name>`` (v and P), and
``summary.{csv,md}`` has a row per wheel. docs/outlines.md.  An entry with ``model: rft3d`` runs each point under
the 3D law (``rft sweep --model rft3d``): the wheel extruded over its tread width, the ``rft3d`` section's medium,
and ``slip_angle_deg`` a grid of side-slip angles; its figure adds the lateral force (docs/rft3d.md).

Config section::

    wheel_sweeps:
      sweeps:
        - name: grousered_rim
          wheel: {design: outline, file: data/wheels/grousered_rim.csv}
          tread_width: 0.1
          omega: [1.0, 2.0, 3.0, 4.0]
          mass: [5.0, 10.0, 20.0]
        - name: grousered_rim_3d
          wheel: {design: grousered, radius: 0.1, n_grousers: 12, grouser_height: 0.01, grouser_thickness: 0.005}
          tread_width: 0.1
          omega: 2.0
          mass: 10.0
          model: rft3d
          slip_angle_deg: [0.0, 10.0, 20.0]
"""

from __future__ import annotations

from dataclasses import replace

from rftcore.api.cubes import condition_cube
from rftcore.api.settings import SOLID_CONTACT_SMOOTHING, Conditions, solver_from_config
from rftcore.config import config_key, grid
from rftcore.model import media, outlines
from rftcore.model.media3d import Medium3D
from rftcore.model.mesh import extruded
from rftcore.model.status import Status, status_summary
from rftcore.model.units import DEG
from rftcore.output.figures.style import figure_files
from rftcore.output.figures.wheel_sweeps import wheel_sweep_figure
from rftcore.output.files import write_log, write_table
from rftcore.output.netcdf import provenance, write_netcdf
from rftcore.studies import output_paths

FOLDER = "wheel_sweeps"


def products(config: dict) -> list[str]:
    names = [s["name"] for s in config[FOLDER]["sweeps"]]
    return [*(f"{n}.nc" for n in names), *figure_files(*names), "summary.csv", "summary.md"]


def sweep_cube(entry: dict, config: dict, threads: int = 1):
    """The cube of one entry of ``sweeps``."""
    where = config_key((FOLDER, "sweeps", config[FOLDER]["sweeps"].index(entry), "wheel"))
    geometry = outlines.design_geometry(entry["wheel"], where)
    solver = solver_from_config(config["solver"])
    smoothing = entry.get("contact_smoothing", SOLID_CONTACT_SMOOTHING if geometry.solid else 0.0)
    periods = entry["periods"]  # auto: whole periods of the wheel where solver.periods are not
    solver = replace(solver, contact_smoothing=float(smoothing)).validate()
    if periods != "auto":
        solver = replace(solver, periods=int(periods)).validate()
    grids = {"omega": grid(entry["omega"]), "mass": grid(entry["mass"]), "drawbar": grid(entry["drawbar"])}
    base = Conditions(
        omega=float(grids["omega"][0]),
        mass=float(grids["mass"][0]),
        width=float(entry["tread_width"]),
        gravity=float(config["gravity"]),
        medium=media.medium(config["medium"]),
    )
    law3d = {}
    if entry["model"] == "rft3d":  # as rft sweep --model rft3d: free runs of the extruded wheel
        s = config["rft3d"]
        law3d["mesh"] = extruded(geometry, base.width, plate_thickness=entry.get("plate_thickness"))
        law3d["medium3d"] = Medium3D.from_settings(s["mu_int"], s["mu_surf"], s["density"], base.medium)
        grids["slip_angle"] = grid(entry.get("slip_angle_deg", 0.0)) * DEG
        solver = replace(solver, averaging="exact")
    auto = periods == "auto" and not law3d  # the 3D law averages whole tread periods itself
    return condition_cube(geometry, base, solver, grids, threads=threads, whole_periods=auto, **law3d)


def summary_row(name: str, cube) -> dict:
    ok = cube["status"].values == Status.OK
    v, p = cube["v_avg"].values[ok], cube["power_avg"].values[ok]
    return {
        "name": name,
        "design": cube.attrs["design"],
        "force_law": cube.attrs["force_law"],
        "dims": " x ".join(f"{d} {n}" for d, n in cube.sizes.items()),
        "points": int(ok.size),
        "ok": int(ok.sum()),
        "v_min_m_s": float(v.min()) if v.size else float("nan"),
        "v_max_m_s": float(v.max()) if v.size else float("nan"),
        "power_min_W": float(p.min()) if p.size else float("nan"),
        "power_max_W": float(p.max()) if p.size else float("nan"),
        "statuses": status_summary(cube["status"].values),
    }


def run(config: dict, inputs, outputs, threads: int = 1, log=None):
    """Each entry's cube and figure, and the summary table."""
    path = output_paths(products(config), outputs)
    rows = []
    for entry in config[FOLDER]["sweeps"]:
        cube = sweep_cube(entry, config, threads)
        write_netcdf(cube, path[f"{entry['name']}.nc"], provenance(config))
        title = f"{entry['name']}: {cube.attrs['design']}, tread width {float(entry['tread_width']):g} m"
        wheel_sweep_figure(cube, path[f"{entry['name']}.png"], title)
        rows.append(summary_row(entry["name"], cube))
    write_table(rows, path["summary.csv"], path["summary.md"], fmt=".4g")
    write_log(log, path["summary.md"].read_text())
