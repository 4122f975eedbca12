"""Granular media: the RFT fit coefficients and the material scale factor.

The stress per unit depth on a plate element (thesis eqs. 1.3-1.4, Li et al. 2013) is

    alpha_z(beta, gamma) = zeta * sum_{m=-1..1, n=0..1} A_mn cos(2 m beta + n gamma) + B_mn sin(...)
    alpha_x(beta, gamma) = zeta * sum_{m=-1..1, n=0..1} C_mn cos(2 m beta + n gamma) + D_mn sin(...)

with generic coefficients in N/cm^3 (thesis Table 1.1) and a dimensionless
material scale factor zeta.  The thesis writes zeta = rho g zeta_hat (eq. 2.9);
its code uses ``scaleFactor = 2.576 * (g / 9.81)`` (A.1), i.e. rho = 1 and
zeta_hat = 2.576 / 9.81 = 0.262589..., which Table 2.3 prints as 0.2626.
Because zeta carries g, a wheel on Mars meets weaker sand: this is what makes
the scaling law of eqs. 2.14-2.15 exact in this model.
"""

from __future__ import annotations

import json
import math
import tomllib
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from rftcore.kernels.forces import alpha_grid
from rftcore.model.units import EARTH_GRAVITY, N_PER_CM3

#: The thesis' sand factor is quoted at Earth gravity (A.1: scaleFactor = 2.576*(g/9.81)).
#: zeta_hat of the thesis code: 2.576 / 9.81 (A.1); Table 2.3 rounds it to 0.2626.
THESIS_ZETA_HAT = 2.576 / EARTH_GRAVITY


def _table(entries: dict[tuple[int, int], float]) -> np.ndarray:
    """(3, 2) array indexed [m + 1, n] from {(m, n): value}."""
    out = np.zeros((3, 2))
    for (m, n), value in entries.items():
        if m not in (-1, 0, 1) or n not in (0, 1):
            raise ValueError(f"Fourier index (m={m}, n={n}) outside m in -1..1, n in 0..1")
        out[m + 1, n] = value
    return out


@dataclass(frozen=True)
class Medium:
    """A granular medium: Fourier coefficients (N/cm^3) of the RFT fits and zeta_hat.

    ``A``/``B`` are the cos/sin coefficients of alpha_z, ``C``/``D`` those of
    alpha_x, each a (3, 2) array indexed ``[m + 1, n]`` (eqs. 1.3-1.4).
    """

    name: str
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    zeta_hat: float = THESIS_ZETA_HAT
    density: float = 1.0  # rho of eq. 2.9, relative to the thesis' sand (1 in Table 2.3)
    reference: str = ""
    bulk_density: float | None = None  # kg/m^3, rho of the inertial term of dynamic RFT (Agarwal et al. 2021 eq. 4)
    verified: bool = True  # False: the coefficients could not be checked against their source
    checked: str = ""  # what was checked, and where

    def __post_init__(self):
        for key in "ABCD":
            arr = np.array(getattr(self, key), dtype=float)
            if arr.shape != (3, 2):
                raise ValueError(f"Medium.{key} must have shape (3, 2) [m+1, n], got {arr.shape}")
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"Medium.{key} must be finite, got {arr.tolist()}")
            arr.setflags(write=False)
            object.__setattr__(self, key, arr)
        for key in ("zeta_hat", "density"):
            value = getattr(self, key)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"Medium.{key} = {value!r}: must be finite and > 0")
        if self.bulk_density is not None and not (np.isfinite(self.bulk_density) and self.bulk_density > 0):
            raise ValueError(f"Medium.bulk_density = {self.bulk_density!r} kg/m^3: must be finite and > 0 (or None)")
        # A horizontal plate pushed straight down (beta = 0, gamma = pi/2: eq. 1.3's arguments are n pi/2) must meet
        # upward resistance; a sum <= 0 is a dropped sign or a wrong coefficient order, sand that pulls wheels down.
        straight_down = float(self.A[:, 0].sum() + self.B[:, 1].sum())
        if not straight_down > 0:
            raise ValueError(
                f"Medium {self.name!r}: alpha_z(beta = 0, gamma = 90 deg) / zeta = A00 + A10 + B01 + B11 + B-11 = "
                f"{straight_down:.6g} N/cm^3: must be > 0 (sand resists a plate pushed straight down)"
            )

    def zeta(self, gravity: float) -> float:
        """Material scale factor zeta = rho g zeta_hat (eq. 2.9)."""
        return self.density * gravity * self.zeta_hat

    def with_zeta_hat(self, zeta_hat: float) -> "Medium":
        return replace(self, zeta_hat=zeta_hat)

    def with_bulk_density(self, bulk_density: float) -> "Medium":
        return replace(self, bulk_density=float(bulk_density))

    def record(self) -> dict:
        """The medium as plain data (coefficients in N/cm^3 by term name): the provenance record of a result."""
        return {
            "name": self.name,
            "coefficient_order": list(COEFFICIENT_ORDER),
            "coefficients": [float(getattr(self, t[0])[_term_index(t)]) for t in COEFFICIENT_ORDER],
            "zeta_hat": self.zeta_hat,
            "density": self.density,
            "bulk_density_kg_m3": self.bulk_density,
            "source": self.reference,
            "verified": self.verified,
            "checked": self.checked,
        }

    def kernel_coefficients(self, gravity: float) -> np.ndarray:
        """Flat float64[24] of zeta-scaled coefficients in N/m^3 for the kernels.

        Order: A, B, C, D, each as [m+1, n] flattened row-major.
        """
        scale = self.zeta(gravity) * N_PER_CM3
        return np.ascontiguousarray(
            np.concatenate([self.A.ravel(), self.B.ravel(), self.C.ravel(), self.D.ravel()]) * scale
        )

    def alpha(self, beta, gamma, gravity: float = EARTH_GRAVITY):
        """(alpha_x, alpha_z) in N/m^3 at attack angle beta and intrusion angle gamma (rad)."""
        beta, gamma = np.broadcast_arrays(np.asarray(beta, float), np.asarray(gamma, float))
        ax, az = alpha_grid(
            np.ascontiguousarray(beta.ravel()), np.ascontiguousarray(gamma.ravel()), self.kernel_coefficients(gravity)
        )
        return ax.reshape(beta.shape), az.reshape(beta.shape)


#: The nine Fourier terms of Li et al.'s fits (thesis eqs. 1.3-1.4, Table 1.1): letter A/B (cos/sin terms of
#: alpha_z), C/D (of alpha_x), then m in -1..1 and n in 0..1.  A catalogue file lists its coefficients in this order.
COEFFICIENT_ORDER = ("A00", "A10", "B11", "B01", "B-11", "C11", "C01", "C-11", "D10")
#: Where the catalogue's files live (one TOML file per medium; docs/media.md describes the format).
MEDIA_DIR = Path(__file__).resolve().parents[2] / "data" / "media"
_REQUIRED = ("name", "coefficient_order", "coefficients", "source")
_OPTIONAL = (
    "title",
    "scale_factor",
    "scale_gravity",
    "zeta_hat",
    "density",
    "bulk_density_kg_m3",
    "verified",
    "checked",
)


def _term_index(term: str) -> tuple[int, int]:
    """[m + 1, n] of a term name such as "B-11" (m = -1, n = 1)."""
    return int(term[1:-1]) + 1, int(term[-1])


def _number(where: str, key: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{where}: {key} = {value!r}: must be a finite number")
    return float(value)


def medium_from_record(data: dict, where: str = "medium") -> Medium:
    """A :class:`Medium` from a catalogue record (a parsed file); errors name the file, the key and the value."""
    for key in _REQUIRED:
        if key not in data:
            raise ValueError(f"{where}: missing key {key!r} (required: {', '.join(_REQUIRED)})")
    unknown = sorted(set(data) - set(_REQUIRED) - set(_OPTIONAL))
    if unknown:
        raise ValueError(f"{where}: unknown keys {unknown} (allowed: {', '.join(_REQUIRED + _OPTIONAL)})")
    order, values = data["coefficient_order"], data["coefficients"]
    if not isinstance(order, list) or not isinstance(values, list):
        raise ValueError(f"{where}: coefficient_order and coefficients must be lists")
    for term in COEFFICIENT_ORDER:
        if term not in order:
            raise ValueError(
                f"{where}: coefficient {term} missing from coefficient_order (needs {list(COEFFICIENT_ORDER)})"
            )
    extra = [t for t in order if t not in COEFFICIENT_ORDER]
    if extra or len(order) != len(COEFFICIENT_ORDER):
        raise ValueError(f"{where}: coefficient_order = {order!r}: must list each of {list(COEFFICIENT_ORDER)} once")
    if len(values) != len(order):
        raise ValueError(f"{where}: {len(values)} coefficients for {len(order)} terms of coefficient_order")
    tables = {key: {} for key in "ABCD"}
    for term, value in zip(order, values):
        m, n = _term_index(term)
        tables[term[0]][(m - 1, n)] = _number(where, f"coefficient {term}", value)
    density = _number(where, "density", data.get("density", 1.0))
    if density <= 0:
        raise ValueError(f"{where}: density = {density!r}: must be a finite number > 0 (1 is the thesis' sand)")
    if ("zeta_hat" in data) == ("scale_factor" in data):
        raise ValueError(f"{where}: give exactly one of zeta_hat or scale_factor (with scale_gravity)")
    if "zeta_hat" in data:
        zeta_hat = _number(where, "zeta_hat", data["zeta_hat"])
    else:  # zeta = scale_factor at g = scale_gravity (eq. 2.9: zeta = rho g zeta_hat)
        gravity = _number(where, "scale_gravity", data.get("scale_gravity", EARTH_GRAVITY))
        if gravity <= 0:
            raise ValueError(f"{where}: scale_gravity = {gravity!r} m/s^2: must be > 0")
        scale = _number(where, "scale_factor", data["scale_factor"])
        if scale <= 0:
            raise ValueError(f"{where}: scale_factor = {scale!r}: must be a finite number > 0 (2.576 in the thesis)")
        zeta_hat = scale / gravity / density
    bulk = data.get("bulk_density_kg_m3")
    verified = data.get("verified", False)
    if not isinstance(verified, bool):
        raise ValueError(f"{where}: verified = {verified!r}: must be true or false")
    try:
        return Medium(
            name=str(data["name"]),
            A=_table(tables["A"]),
            B=_table(tables["B"]),
            C=_table(tables["C"]),
            D=_table(tables["D"]),
            zeta_hat=zeta_hat,
            density=density,
            reference=str(data["source"]),
            bulk_density=None if bulk is None else _number(where, "bulk_density_kg_m3", bulk),
            verified=verified,
            checked=str(data.get("checked", "")),
        )
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None


def load_medium(path) -> Medium:
    """A medium from a catalogue-format TOML file (``--medium-file``)."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except OSError as exc:
        raise ValueError(f"medium file {str(path)!r}: cannot be read ({exc.strerror})") from None
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"medium file {str(path)!r}: not valid TOML ({exc})") from None
    return medium_from_record(data, f"medium file {str(path)!r}")


def _catalogue() -> dict[str, Medium]:
    media = {}
    for path in sorted(MEDIA_DIR.glob("*.toml")):
        medium = load_medium(path)
        if medium.name != path.stem:
            raise ValueError(f"medium file {str(path)!r}: name {medium.name!r} must match the file name")
        media[medium.name] = medium
    return media


#: The catalogue of data/media/, by name; "generic" is thesis Table 1.1 at the thesis' zeta_hat.
MEDIA = _catalogue()
#: Generic coefficients of thesis Table 1.1 (Li et al. 2013, Science 339, 1408), N/cm^3, zeta_hat = 2.576 / 9.81.
GENERIC_SAND = MEDIA["generic"]


def medium(name_or_file: str) -> Medium:
    """A catalogue medium by name, or a medium file (a path ending in .toml): the config's ``medium`` key."""
    if name_or_file in MEDIA:
        return MEDIA[name_or_file]
    if str(name_or_file).endswith(".toml"):
        return load_medium(name_or_file)
    raise ValueError(f"medium = {name_or_file!r}: must be one of {sorted(MEDIA)} or a medium file ending in .toml")


def medium_json(m: Medium) -> str:
    """:meth:`Medium.record` as sorted JSON (a NetCDF attribute)."""
    return json.dumps(m.record(), sort_keys=True)
