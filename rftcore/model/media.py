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

from dataclasses import dataclass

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

    def zeta(self, gravity: float) -> float:
        """Material scale factor zeta = rho g zeta_hat (eq. 2.9)."""
        return self.density * gravity * self.zeta_hat

    def with_zeta_hat(self, zeta_hat: float) -> "Medium":
        return Medium(self.name, self.A, self.B, self.C, self.D, zeta_hat, self.density, self.reference)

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


#: Generic coefficients of thesis Table 1.1 (Li et al. 2013, Science 339, 1408), N/cm^3.
GENERIC_SAND = Medium(
    name="generic",
    A=_table({(0, 0): 0.206, (1, 0): 0.169}),
    B=_table({(1, 1): 0.212, (0, 1): 0.358, (-1, 1): 0.055}),
    C=_table({(1, 1): -0.124, (0, 1): 0.253, (-1, 1): 0.007}),
    D=_table({(1, 0): 0.088}),
    reference="Slonaker 2015 Table 1.1; Li, Zhang & Goldman, Science 339 (2013) 1408",
)

MEDIA = {"generic": GENERIC_SAND}
