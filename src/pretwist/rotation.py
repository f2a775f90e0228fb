"""Rotation about an axis parallel to z: speed, hub radius and precone (the operating condition).

The rotor plane is x–y, so V (in y) is in-plane (edge, lag) and W (in z) out-of-plane (flap).
The root lies at the hub radius δ = R/L from the axis and the blade is coned by βp out of the
rotor plane.  The speed is η = Ω √(ρA(0) L⁴ / E(0)I(0)), Ω in the paper's τ units.  Rotation
enters the operator (:mod:`pretwist.operator`) as

* the centrifugal tension T(ξ) = η² ∫ξ¹ M(s) (δ + s cos βp) cos βp ds, in −(T W')' and −(T V')'
  and in the shears Sw − T W';
* spin softening: −η² M V in the in-plane equation and −η² M sin²βp W in the out-of-plane one.

Coriolis coupling is neglected, as in BModes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import InvalidInputError

__all__ = ["Rotation"]


@dataclass(frozen=True, kw_only=True)
class Rotation:
    """η ≥ 0 (dimensionless speed), δ ≥ 0 (hub radius over L) and βp (precone, radians)."""

    speed: float
    hub_radius: float = 0.0
    precone: float = 0.0

    def __post_init__(self) -> None:
        for name, low in (("speed", 0.0), ("hub_radius", 0.0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float) or not (low <= value < math.inf):
                raise InvalidInputError(f"rotation.{name}", value, f"a finite number >= {low:g}")
        p = self.precone
        if isinstance(p, bool) or not isinstance(p, int | float) or not (-math.pi / 2 <= p <= math.pi / 2):
            raise InvalidInputError("rotation.precone", p, "a precone angle in radians, in [-pi/2, pi/2]")

    @property
    def is_zero(self) -> bool:
        return self.speed == 0.0
