"""NetCDF output: every Dataset the project writes goes through :func:`write_netcdf`.

One place states the CF-1.10 global attributes and the provenance record
(config, package version, git revision, software versions, time), and the
encoding (zlib, NaN fill values for failed points).
"""

from __future__ import annotations

import datetime as _dt
import json
import subprocess
import sys
from functools import lru_cache
from pathlib import Path

import numpy as np

from rftcore import __version__
from rftcore.model.media import medium, medium_json
from rftcore.output.files import atomic_path

INSTITUTION = "rftcore (open reproduction of Slonaker 2015, MIT)"
REFERENCES = (
    "C. Slonaker, Wheel Design Optimization for Locomotion in Granular Beds using RFT, MIT 2015; "
    "Li, Zhang & Goldman, Science 339 (2013) 1408"
)


def variable(dims, values, units, long_name, **attrs) -> tuple:
    """An xarray variable tuple with ``units`` (left out when None) and ``long_name``."""
    attrs = {"long_name": long_name, **attrs}
    if units is not None:
        attrs["units"] = units
    return (dims, np.asarray(values), attrs)


@lru_cache(maxsize=8)
def git_revision(root=None) -> str:
    """The git commit of ``root`` (default: this package's checkout), ``-dirty`` if modified, or ``unknown``."""
    root = Path(__file__).resolve().parents[2] if root is None else root
    try:
        rev = subprocess.run(
            ["git", "-C", str(root), "describe", "--always", "--dirty", "--abbrev=40"],
            capture_output=True,
            text=True,
            timeout=10,
        )
        return rev.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def host_numerics() -> dict:
    """What decides the last bits on this host: the machine, Numba's target CPU and numpy's active SIMD dispatch.

    Results are bit-identical between runs on one host; between hosts they are where these agree (docs/model.md,
    "The same numbers on another machine").
    """
    import os
    import platform

    import llvmlite.binding as llvm
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    return {
        "machine": platform.machine(),
        "numba_target_cpu": llvm.get_host_cpu_name(),
        "numpy_simd_dispatch": [name for name in __cpu_dispatch__ if __cpu_features__.get(name)],
        "NPY_DISABLE_CPU_FEATURES": os.environ.get("NPY_DISABLE_CPU_FEATURES", ""),
    }


def provenance(config: dict | None = None, git_rev: str | None = None) -> dict:
    """CF-1.10 global attributes and the provenance record (config as JSON, versions, revision, time)."""
    import netCDF4
    import numba
    import xarray as xr

    now = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    attrs = {
        "Conventions": "CF-1.10",
        "institution": INSTITUTION,
        "source": f"rftcore {__version__}: Resistive Force Theory wheel simulation (Numba Dormand-Prince integrator)",
        "references": REFERENCES,
        "history": f"{now} created by rftcore {__version__}",
        "rftcore_version": __version__,
        "git_revision": git_revision() if git_rev is None else git_rev,
        "software_versions": json.dumps(
            {
                "python": sys.version.split()[0],
                "numpy": np.__version__,
                "numba": numba.__version__,
                "xarray": xr.__version__,
                "netCDF4": netCDF4.__version__,
            },
            sort_keys=True,
        ),
        "host_numerics": json.dumps(host_numerics(), sort_keys=True),
        "date_created": now,
    }
    if config is not None:
        attrs["config_json"] = json.dumps(config, sort_keys=True)
        if "medium" in config:  # the medium in full (coefficients, scale, source), not only its name
            attrs["medium"] = str(config["medium"])
            attrs["medium_json"] = medium_json(medium(config["medium"]))
    return attrs


def write_netcdf(ds, path, attrs: dict | None = None):
    """Write a Dataset with zlib compression, atomically: the file exists whole or not at all.

    ``attrs`` (usually :func:`provenance`) go under the Dataset's own global
    attributes, which win where both set a key.  Without it the file has only
    the Dataset's attributes (sweep chunks: byte-identical across reruns).
    Float data variables get NaN as fill value (failed points); coordinates get none.
    """
    if attrs:
        ds = ds.copy()
        ds.attrs = {**attrs, **ds.attrs}
    encoding = {}
    for name, var in ds.data_vars.items():
        if var.dtype.kind in "fiub":  # strings are not compressed by netCDF4
            encoding[name] = {"zlib": True, "complevel": 4, "shuffle": True}
        if var.dtype.kind == "f":
            encoding[name]["_FillValue"] = np.nan
    for name, coord in ds.coords.items():
        if coord.dtype.kind in "fiu":
            encoding[name] = {"_FillValue": None}
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, format="NETCDF4", engine="netcdf4", encoding=encoding)
