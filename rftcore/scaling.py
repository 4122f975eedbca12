"""Global scaling law of RFT wheels (thesis section 2.3, eqs. 2.12-2.17).

With the wheel shape and the sand (zeta_hat, rho) fixed, scaling gravity by
A, lengths by B and mass by C (eq. 2.12) gives a similar system when omega,
drawbar and width scale as in eq. 2.13; then v scales by sqrt(A B) and P by
C A sqrt(A B) (eqs. 2.14-2.15), times by sqrt(B / A), positions by B and
velocities by sqrt(A B) (eqs. 2.16-2.17).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from rftcore.simulate import Conditions


@dataclass(frozen=True)
class ScaleFactors:
    gravity: float  # A
    length: float  # B
    mass: float  # C

    def __post_init__(self):
        for name in ("gravity", "length", "mass"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"scale factor {name} = {value!r}: must be finite and > 0")

    @property
    def omega(self) -> float:  # eq. 2.13
        return math.sqrt(self.gravity / self.length)

    @property
    def drawbar(self) -> float:  # eq. 2.13
        return self.mass * self.gravity

    @property
    def width(self) -> float:  # eq. 2.13
        return self.mass / self.length**2

    @property
    def velocity(self) -> float:  # eqs. 2.14, 2.17
        return math.sqrt(self.gravity * self.length)

    @property
    def power(self) -> float:  # eq. 2.15
        return self.mass * self.gravity * math.sqrt(self.gravity * self.length)

    @property
    def time(self) -> float:  # eqs. 2.16-2.17: t_scaled = t / sqrt(A / B)
        return math.sqrt(self.length / self.gravity)


def similar_conditions(conditions: Conditions, factors: ScaleFactors) -> Conditions:
    """Conditions of the similar wheel (eqs. 2.12-2.13); the geometry scales by ``factors.length``."""
    return replace(
        conditions,
        omega=conditions.omega * factors.omega,
        mass=conditions.mass * factors.mass,
        gravity=conditions.gravity * factors.gravity,
        drawbar=conditions.drawbar * factors.drawbar,
        width=conditions.width * factors.width,
        spring_mass=conditions.spring_mass * factors.mass,
        initial_axle_height=conditions.initial_axle_height * factors.length,
    )
