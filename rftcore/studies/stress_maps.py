"""Target ``stress_maps``: the RFT stress fits over beta and gamma, thesis Figs. 1-3 and 1-5."""

from __future__ import annotations

from rftcore.analysis.stress_maps import stress_maps_dataset
from rftcore.config import grid
from rftcore.model import media
from rftcore.model.units import DEG
from rftcore.output.figures.contours import stress_map_figure
from rftcore.output.figures.style import figure_files
from rftcore.output.files import write_log
from rftcore.output.netcdf import provenance, write_netcdf
from rftcore.studies import output_paths

FOLDER = "stress_maps"
# gamma grid key -> (dimension, figure stem, title)
MAPS = {
    "gamma_deg": ("gamma", "fig_1_3_stress_maps", "Fig. 1-3: scalable stress per unit depth"),
    "gamma_extended_deg": (
        "gamma_extended",
        "fig_1_5_stress_maps_extended",
        "Fig. 1-5: extended stress per unit depth",
    ),
}


def products(config: dict) -> list[str]:
    return ["stress_maps.nc", *figure_files(*(stem for _, stem, _ in MAPS.values()))]


def run(config: dict, inputs, outputs, threads: int = 1, log=None):
    """Figs. 1-3 and 1-5: the generic stress fits (zeta = 1, N/cm^3) over beta and gamma, and their data."""
    section, medium = config["stress_maps"], config["medium"]
    path = output_paths(products(config), outputs)
    outdir = path["stress_maps.nc"].parent
    beta = grid(section["beta_deg"]) * DEG
    gammas = {dim: grid(section[key]) * DEG for key, (dim, _, _) in MAPS.items()}
    ds = stress_maps_dataset(media.medium(medium), beta, gammas)
    for dim, stem, title in MAPS.values():
        suffix = dim[len("gamma") :]
        stress_map_figure(
            beta, ds[dim].values, ds[f"alpha_z{suffix}"].values, ds[f"alpha_x{suffix}"].values, outdir / stem, title
        )
    ds.attrs.update(title="RFT stress per unit depth, eqs. 1.3-1.4, Table 1.1", medium=medium)
    write_netcdf(ds, path["stress_maps.nc"], provenance(section))
    write_log(
        log, f"stress maps: {beta.size} beta values, gamma grids {ds.sizes['gamma']} and {ds.sizes['gamma_extended']}\n"
    )
