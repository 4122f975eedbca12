"""rftcore: Resistive Force Theory simulation of wheels in granular media.

A layered library with no knowledge of Snakemake (docs/architecture.md), each
layer importing only from those below it: ``kernels`` (Numba), ``model``
(units, geometries, media, status), ``api`` (simulate, sweep, trajectories),
``analysis``, ``output`` (files, NetCDF, figures, report, archive),
``studies`` (one module per workflow target), ``cli``.  The names below are
the public API.
"""

__version__ = "0.1.0"

# numpy's AVX-512 code paths (SVML) for float64 arctan2, power, exp, log and others round a few ulps differently
# from the libm code that hosts without AVX-512 run; a geometry's attack angles, and through them every result,
# would then depend on the machine.  Unless the user chose otherwise, keep numpy, and every process this one starts
# (Snakemake's jobs), on the common code.  It takes effect where numpy is imported after this (docs/model.md,
# "The same numbers on another machine"); provenance records what was active.
NUMPY_CPU_FEATURES_OFF = "X86_V4 AVX512_ICL AVX512_SPR"  # numpy 2.4's names for the AVX-512 dispatch targets


def _keep_numpy_off_avx512():
    import os

    os.environ.setdefault("NPY_DISABLE_CPU_FEATURES", NUMPY_CPU_FEATURES_OFF)


_keep_numpy_off_avx512()


def _use_source_keyed_numba_cache():
    """Point Numba's cache at a folder keyed by the kernels' source.

    Numba invalidates a cached function only when its own file changes, not
    when a kernel it calls (in another file) does; a folder per source hash
    makes a stale cache impossible.  Set before any kernel is decorated.
    """
    import hashlib
    import os
    from pathlib import Path

    import numba

    here = Path(__file__).parent
    digest = hashlib.sha256()
    for path in sorted((here / "kernels").glob("*.py")):
        digest.update(path.read_bytes())
    root = os.environ.get("NUMBA_CACHE_DIR") or str(here.parent / ".numba_cache")
    numba.config.CACHE_DIR = os.path.join(root, f"rftcore-{digest.hexdigest()[:12]}")


_use_source_keyed_numba_cache()

# The public API; imported after the cache is set, which must precede any kernel definition.
from rftcore.api.settings import Conditions, Result, SolverSettings  # noqa: E402
from rftcore.api.simulation import simulate, sweep  # noqa: E402
from rftcore.model.geometry import WheelGeometry, cylinder, four_spoke, superball, triangle_wheel  # noqa: E402
from rftcore.model.media import GENERIC_SAND, Medium  # noqa: E402
from rftcore.model.status import Status  # noqa: E402

__all__ = [
    "Conditions",
    "GENERIC_SAND",
    "Medium",
    "Result",
    "SolverSettings",
    "Status",
    "WheelGeometry",
    "__version__",
    "cylinder",
    "four_spoke",
    "simulate",
    "superball",
    "sweep",
    "triangle_wheel",
]
