"""The RFT stress fits over (beta, gamma) as a Dataset: thesis Figs. 1-3 and 1-5 (eqs. 1.3-1.4, Table 1.1)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from rftcore.model.media import Medium
from rftcore.model.units import EARTH_GRAVITY, N_PER_CM3


def stress_maps_dataset(medium: Medium, beta, gammas: dict) -> xr.Dataset:
    """alpha_z and alpha_x of the generic, zeta-free fit (N/cm^3, eq. 1.5) on beta x each gamma grid (rad).

    ``gammas`` maps a dimension name (``gamma``, ``gamma_extended``) to its grid;
    variables are ``alpha_z``/``alpha_x`` plus the dimension's suffix.
    """
    data, coords = {}, {"beta": ("beta", beta, {"units": "rad", "long_name": "attack angle beta"})}
    for dim, gamma in gammas.items():
        bb, gg = np.meshgrid(beta, gamma, indexing="ij")
        ax, az = medium.alpha(bb, gg, EARTH_GRAVITY)
        scale = medium.zeta(EARTH_GRAVITY) * N_PER_CM3  # back to the generic, zeta-free fit in N/cm^3 (eq. 1.5)
        suffix = dim[len("gamma") :]
        data[f"alpha_z{suffix}"] = (
            ("beta", dim),
            az / scale,
            {"units": "N cm-3", "long_name": "generic alpha_z (zeta = 1)"},
        )
        data[f"alpha_x{suffix}"] = (
            ("beta", dim),
            ax / scale,
            {"units": "N cm-3", "long_name": "generic alpha_x (zeta = 1)"},
        )
        coords[dim] = ((dim,), gamma, {"units": "rad", "long_name": "intrusion angle gamma"})
    return xr.Dataset(data, coords=coords)
