"""Rotation about an axis parallel to z: speed, hub radius and precone (the operating condition).

The rotor plane is x–y, so V (in y) is in-plane (edge, lag) and W (in z) out-of-plane (flap).
The root lies at the hub radius δ = R/L from the axis and the blade is coned by βp out of the
rotor plane.  The speed is η = Ω √(ρA(0) L⁴ / E(0)I(0)), Ω in the paper's τ units.  Rotation
enters the operator (:mod:`pretwist.model.operator`) as

* the centrifugal tension T(ξ) = η² ∫ξ¹ M(s) (δ + s cos βp) cos βp ds, in −(T W')' and −(T V')'
  and in the shears Sw − T W';
* spin softening: −η² M V in the in-plane equation and −η² M sin²βp W in the out-of-plane one.

Coriolis coupling is neglected, as in BModes.

In SI (:class:`~pretwist.units.Scaling`): η = 2π rpm/60 · t_ref, δ = R/L with R in metres, and
an end mass μ = m/(m_ref L), j = J/(m_ref L³) (m in kg, J in kg m²); a beam that carries its
scaling takes them directly (``Beam.rotating(rpm=..., hub_radius_m=..., precone_deg=...)``,
``Beam.with_end_mass("tip", mass_kg=..., inertia_kg_m2=...)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from .._numbers import MAX_SQUARABLE
from ..errors import InvalidInputError
from .ends import BOUNDARY_QUANTITIES, Plane, QuantityKind

__all__ = ["Rotation", "MAX_SPEED"]

#: The largest speed η: the operator takes η², which must stay a finite float (``1e300**2``
#: raises OverflowError).
MAX_SPEED = MAX_SQUARABLE


@dataclass(frozen=True, kw_only=True)
class Rotation:
    """η ≥ 0 (dimensionless speed), δ ≥ 0 (hub radius over L) and βp (precone, radians).

    Examples
    --------
    >>> Rotation(speed=2.0).is_zero, Rotation(speed=0.0).is_zero
    (False, True)
    """

    speed: float
    hub_radius: float = 0.0
    precone: float = 0.0

    def __post_init__(self) -> None:
        for name, low in (("speed", 0.0), ("hub_radius", 0.0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float) or not (low <= value < math.inf):
                raise InvalidInputError(f"rotation.{name}", value, f"a finite number >= {low:g}")
            if not value <= MAX_SPEED:  # its square (η², or the hub radius's in the tension) must stay finite
                raise InvalidInputError(f"rotation.{name}", value, f"a number from {low:g} to {MAX_SPEED:g}")
        p = self.precone
        if isinstance(p, bool) or not isinstance(p, int | float) or not (-math.pi / 2 <= p <= math.pi / 2):
            raise InvalidInputError("rotation.precone", p, "a precone angle in radians, in [-pi/2, pi/2]")

    @property
    def is_zero(self) -> bool:
        return self.speed == 0.0

    def at(self, speed: float) -> Rotation:
        """The same rotor (hub radius, precone) turning at η = ``speed``: a Campbell diagram's step.

        Examples
        --------
        >>> Rotation(speed=1.0, hub_radius=0.1).at(3.0)
        Rotation(speed=3.0, hub_radius=0.1, precone=0.0)
        """
        return replace(self, speed=float(speed))


@dataclass(frozen=True, kw_only=True)
class EndMass:
    """A concentrated mass at an end: μ = m/(ρA(0)L) and rotary inertias j = J/(ρA(0)L³) about
    the axes of W' and V'.  It enters the boundary equations (shear against μ Ẅ, moment against
    j Ẅ'), the mass product (μ Wm Wn + j W'm W'n end terms) and, when rotating, the centrifugal
    tension (μ η² (δ + cos βp) cos βp for a mass at the tip) and spin softening (−η² μ in plane,
    −η² μ sin²βp out of it).

    Examples
    --------
    >>> EndMass(at=1.0, mass=0.2, inertia_W=0.01).quantities()  # W'(1), W(1), V'(1), V(1)
    ((5, 0.01), (6, 0.2), (7, 0.0), (8, 0.2))
    """

    at: float
    mass: float = 0.0
    inertia_W: float = 0.0
    inertia_V: float = 0.0
    #: its rotary inertia about the beam's axis, on the twist Φ of a coupled beam, over m_ref L³
    inertia_torsion: float = 0.0

    def __post_init__(self) -> None:
        if isinstance(self.at, bool) or self.at not in (0, 1, 0.0, 1.0):
            raise InvalidInputError("ends.mass.at", self.at, "an end: 0 (root) or 1 (tip)")
        for name in ("mass", "inertia_W", "inertia_V", "inertia_torsion"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float) or not (0 <= value < math.inf):
                raise InvalidInputError(f"ends.mass.{name}", value, "a finite number >= 0")

    def quantities(self) -> tuple[tuple[int, float], ...]:
        """(paper index i of the boundary quantity, its mass): W'·j_W, W·μ, V'·j_V, V·μ at this end."""
        inertia = {Plane.Z: self.inertia_W, Plane.Y: self.inertia_V}
        return tuple(
            (q.index, inertia[q.plane] if q.kind is QuantityKind.ROTATION else self.mass)
            for q in BOUNDARY_QUANTITIES
            if q.end == self.at
        )
