"""Granular media for the 3D resistive force theory (Agarwal, Goldman & Kamrin, PNAS 2023; docs/rft3d.md).

The generic response alpha_gen = f1 n_p + f2 v_hat + f3 g_hat has three cubic fits f_i(x1, x2, x3), 20
coefficients each, in the monomial order of :data:`rftcore.kernels.rft3d.MONOMIALS`.  The table below is the
supplement's coefficient table (SI Table S3 of arXiv 2205.14920v3) as transcribed by the public implementations
compared in docs/rft3d.md; where they disagree the entries here are decided there:

- f2, 17th coefficient (x3 x2^2): 0.18519 (Newton's RFT solver, which cites SI Table S3, and jnskkmhr/IsaacLab,
  two independent transcriptions) against 0.18589 (KKKobefeng/3D-RFT and its Python port Hanneszz/3dRFT-py,
  one lineage);
- f3, 16th coefficient (x2 x3^2): -0.02730 (KKKobefeng, Hanneszz, Newton) against -0.20770 (jnskkmhr/IsaacLab),
  which makes a horizontal plate pulled straight up feel a force along its motion.

The material scaling (SI Fig. S4) is xi_n = rho_c g (894 mu^3 - 386 mu^2 + 89 mu), for mu_int in [0, 0.9], and
the interface friction mu_surf may not exceed mu_int.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rftcore.kernels.rft3d import generic_response
from rftcore.model.media import GENERIC_SAND, Medium
from rftcore.model.units import EARTH_GRAVITY
from rftcore.model.validation import check_finite

#: The fits' coefficients c_ik, rows f1, f2, f3 (SI Table S3, docs/rft3d.md for the two disputed entries).
COEFFICIENTS = np.array(
    [
        [0.00212, -0.02320, -0.20890, -0.43083, -0.00259, 0.48872, -0.00415, 0.07204, -0.02750, -0.08772,
         0.01992, -0.45961, 0.40799, -0.10107, -0.06576, 0.05664, -0.09269, 0.01892, 0.01033, 0.15120],
        [-0.06796, -0.10941, 0.04725, -0.06914, -0.05835, -0.65880, -0.11985, -0.25739, -0.26834, 0.02692,
         -0.00736, 0.63758, 0.08997, 0.21069, 0.04748, 0.20406, 0.18519, 0.04934, 0.13527, -0.33207],
        [-0.02634, -0.03436, 0.45256, 0.00835, 0.02553, -1.31290, -0.05532, 0.06790, -0.16404, 0.02287,
         0.02927, 0.95406, -0.00131, -0.11028, 0.01487, -0.02730, 0.10911, -0.04097, 0.07881, -0.27519],
    ]
)  # fmt: skip
COEFFICIENTS.setflags(write=False)
COEFFICIENTS_SOURCE = (
    "Agarwal, Goldman & Kamrin, PNAS 120 (2023) e2214017120, arXiv 2205.14920v3 SI Table S3, as transcribed by "
    "Milad-Rakhsha-NV/newton newton/_src/solvers/rft/kernels.py; disputed entries decided in docs/rft3d.md"
)

#: The disputed entries: (row, 0-based column) -> (value adopted, the rejected transcription).
DISPUTED = {(1, 16): (0.18519, 0.18589), (2, 15): (-0.02730, -0.20770)}

#: mu_int range of the material-scaling fit (SI Fig. S4).
MU_INT_RANGE = (0.0, 0.9)


def xi_hat(mu_int: float) -> float:
    """894 mu^3 - 386 mu^2 + 89 mu (SI Fig. S4): xi_n / (rho_c g), dimensionless."""
    return 894.0 * mu_int**3 - 386.0 * mu_int**2 + 89.0 * mu_int


@dataclass(frozen=True)
class Medium3D:
    """A dry granular medium for the 3D law: internal friction mu_int, interface friction mu_surf, density rho_c
    (kg/m^3).  ``coefficients`` float64[3, 20] defaults to :data:`COEFFICIENTS`.  :meth:`matched` gives the
    default medium of the API and CLI: the one matched to the thesis' sand."""

    mu_int: float
    mu_surf: float
    density: float
    coefficients: np.ndarray = field(default_factory=lambda: COEFFICIENTS)
    name: str = "3D-RFT generic"

    def __post_init__(self):
        check_finite("mu_int", self.mu_int, *MU_INT_RANGE, low_open=True)
        check_finite("mu_surf", self.mu_surf, 0.0)
        if self.mu_surf > self.mu_int:
            raise ValueError(
                f"mu_surf = {self.mu_surf!r}: must be <= mu_int = {self.mu_int!r} (the interface cannot be "
                "rougher than the medium's own friction, SI Fig. S4)"
            )
        check_finite("density", self.density, 0.0, low_open=True, unit="kg/m^3")
        c = np.array(self.coefficients, dtype=np.float64)
        if c.shape != (3, 20) or not np.all(np.isfinite(c)):
            raise ValueError(f"coefficients: must be a finite (3, 20) array, got shape {c.shape}")
        c.setflags(write=False)
        object.__setattr__(self, "coefficients", c)

    def xi_n(self, gravity: float = EARTH_GRAVITY) -> float:
        """xi_n = rho_c g (894 mu^3 - 386 mu^2 + 89 mu), N/m^3."""
        return self.density * gravity * xi_hat(self.mu_int)

    def kernel_coefficients(self) -> np.ndarray:
        return np.ascontiguousarray(self.coefficients)

    def plate_response(self) -> float:
        """alpha_gen_z of a horizontal plate intruding straight down (dimensionless; 0.87574 for the table)."""
        return generic_response(0.0, 0.0, -1.0, 0.0, 0.0, -1.0, self.kernel_coefficients())[2]

    @classmethod
    def from_settings(cls, mu_int: float, mu_surf: float, density: float | None, medium: Medium = GENERIC_SAND):
        """The medium of a config section or the CLI's flags: ``density`` in kg/m^3, or None for :meth:`matched` to
        the 2D ``medium``."""
        if density is None:
            return cls.matched(medium, float(mu_int), float(mu_surf))
        return cls(float(mu_int), float(mu_surf), float(density))

    @classmethod
    def matched(cls, medium: Medium = GENERIC_SAND, mu_int: float = 0.4, mu_surf: float = 0.4) -> "Medium3D":
        """The 3D medium whose horizontal plate, intruding straight down, meets the stress per depth of the 2D
        ``medium`` (alpha_z(beta = 0, gamma = pi/2) of eqs. 1.3-1.4): rho_c = alpha_z / (g xi_hat(mu) alpha_gen_z).
        Both laws scale with g, so the match holds at any gravity.  mu_int = mu_surf = 0.4 by default, the values
        of jnskkmhr/IsaacLab's 3D-RFT media config (docs/rft3d.md: a reading, not a calibration)."""
        probe = cls(mu_int, mu_surf, 1.0)
        target = float(medium.alpha(0.0, 0.5 * np.pi, EARTH_GRAVITY)[1])
        density = target / (EARTH_GRAVITY * xi_hat(mu_int) * probe.plate_response())
        return cls(mu_int, mu_surf, density, name=f"3D-RFT matched to {medium.name}")
