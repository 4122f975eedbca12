"""rftcore: Resistive Force Theory simulation of wheels in granular media.

A library with no knowledge of Snakemake: RFT stress fits (:mod:`rftcore.media`),
wheel geometries (:mod:`rftcore.geometry`), Numba kernels for the forces
(:mod:`rftcore.forces`) and the Dormand-Prince integrator
(:mod:`rftcore.integrator`), steady-state averages (:mod:`rftcore.steady`), and
the Python API that validates inputs and calls the kernels
(:mod:`rftcore.simulate`).
"""

__version__ = "0.1.0"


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
    for name in ("forces.py", "integrator.py", "steady.py", "engine.py"):
        digest.update((here / name).read_bytes())
    root = os.environ.get("NUMBA_CACHE_DIR") or str(here.parent / ".numba_cache")
    numba.config.CACHE_DIR = os.path.join(root, f"rftcore-{digest.hexdigest()[:12]}")


_use_source_keyed_numba_cache()

from rftcore.geometry import WheelGeometry, cylinder, four_spoke, superball, triangle_wheel
from rftcore.media import GENERIC_SAND, Medium
from rftcore.simulate import Conditions, Result, SolverSettings, simulate, sweep
from rftcore.status import Status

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
