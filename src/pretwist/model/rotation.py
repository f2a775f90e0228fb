"""Rotation about an axis parallel to z: speed, hub radius and precone (the operating condition).

The rotor plane is x–y, so V (in y) is in-plane (edge, lag) and W (in z) out-of-plane (flap).
The root lies at the hub radius δ = R/L from the axis and the blade is coned by βp out of the
rotor plane.  The speed is η = Ω √(ρA(0) L⁴ / E(0)I(0)), Ω in the paper's τ units.  Rotation
enters the operator (:mod:`pretwist.model.operator`) as

* the centrifugal tension T(ξ) = η² ∫ξ¹ M(s) (δ + s cos βp) cos βp ds, in −(T W')' and −(T V')'
  and in the shears Sw − T W', with the tip bodies' pull (:meth:`EndMass.axial_pull`) and, for
  a coned coupled blade with an offset centre of mass, its correction (docs/theory_coupled.md §0);
* spin softening: −η² M V in the in-plane equation and −η² M sin²βp W in the out-of-plane one.

Coriolis coupling is neglected, as in BModes.

In SI (:class:`~pretwist.units.Scaling`): η = 2π rpm/60 · t_ref, δ = R/L with R in metres, and
an end body's mass μ = m/(m_ref L), inertias j = J/(m_ref L³) and offsets r/L (m in kg, J in
kg m², r in m; :class:`EndMass`); a beam that carries its
scaling takes them directly (``Beam.rotating(rpm=..., hub_radius_m=..., precone_deg=...)``,
``Beam.with_end_mass("tip", mass_kg=..., inertia_kg_m2=...)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from .._numbers import MAX_SQUARABLE
from ..errors import InvalidInputError
from .ends import BOUNDARY_QUANTITIES

__all__ = ["Rotation", "EndMass", "MAX_SPEED", "BODY_QUANTITIES"]

FloatArray = NDArray[np.float64]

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
    """A rigid body at an end: μ = m/(ρA(0)L), its centre of mass at ``offset`` r/L from the end
    of the beam axis, and its inertia tensor about that centre over ρA(0)L³.

    The axes are the beam's: x along the span (ξ), y along V (lag), z along W (flap).  The
    end's small motion is the translation d = (U, V, W) and the rotation ϑ = (Φ, −W', V')
    (a slope W' turns the section about −y, V' about z), so the centre moves by
    d + ϑ × r.  The body's kinetic energy, ½ μ |ḋ + ϑ̇ × r|² + ½ ϑ̇ᵀ J ϑ̇, is the quadratic form
    of :meth:`mass_matrix` on the end's quantities :data:`BODY_QUANTITIES` (W', W, V', V, Φ, U);
    without an offset or products it is the diagonal (j_W, μ, j_V, μ, j_Φ, μ).  Rotating, its
    exact centrifugal potential to second order is :meth:`centrifugal_stiffness`, and its
    centrifugal force along the span pulls on the beam (:meth:`axial_pull`).

    Attributes
    ----------
    at
        The end: 0 (root) or 1 (tip).
    mass
        μ ≥ 0.
    inertia_W, inertia_V, inertia_torsion
        J_yy (about the axis of W'), J_zz (of V') and J_xx (of the twist Φ), about the centre of
        mass, over ρA(0)L³.
    offset
        (r_x, r_y, r_z)/L: the centre of mass from the end of the beam axis, along the span, V
        and W.
    products
        (J_xy, J_yz, J_zx) = (∫ x y, ∫ y z, ∫ z x) dm about the centre of mass, over ρA(0)L³;
        the tensor holds −J_xy, −J_yz, −J_zx off its diagonal.

    Examples
    --------
    >>> EndMass(at=1.0, mass=0.2, inertia_W=0.01).quantities()  # W'(1), W(1), V'(1), V(1)
    ((5, 0.01), (6, 0.2), (7, 0.0), (8, 0.2))
    >>> body = EndMass(at=1.0, mass=2.0, offset=(0.1, 0.0, 0.0))
    >>> body.mass_matrix()[:2, :2].round(12).tolist()  # W_cm = W + 0.1 W': (W', W) rows
    [[0.02, 0.2], [0.2, 2.0]]
    """

    at: float
    mass: float = 0.0
    inertia_W: float = 0.0
    inertia_V: float = 0.0
    #: its rotary inertia about the beam's axis, on the twist Φ of a coupled beam, over m_ref L³
    inertia_torsion: float = 0.0
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    products: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if isinstance(self.at, bool) or self.at not in (0, 1, 0.0, 1.0):
            raise InvalidInputError("ends.mass.at", self.at, "an end: 0 (root) or 1 (tip)")
        for name in ("mass", "inertia_W", "inertia_V", "inertia_torsion"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float) or not (0 <= value < math.inf):
                raise InvalidInputError(f"ends.mass.{name}", value, "a finite number >= 0")
        for name, limit, allowed in (
            ("offset", MAX_BODY_OFFSET, f"three numbers (x, y, z), each within +-{MAX_BODY_OFFSET:g} of the span"),
            ("products", math.inf, "three finite numbers (xy, yz, zx)"),
        ):
            value = getattr(self, name)
            if not (
                isinstance(value, tuple) and len(value) == 3
                and all(not isinstance(v, bool) and isinstance(v, int | float) and abs(v) <= limit and math.isfinite(v)
                        for v in value)
            ):  # fmt: skip
                raise InvalidInputError(f"ends.mass.{name}", value, allowed)
        if any(self.offset) and self.mass == 0:
            raise InvalidInputError("ends.mass.offset", self.offset, "zero for a body without mass")
        if any(self.products):
            tensor = self.inertia_tensor()
            if np.linalg.eigvalsh(tensor)[0] < -1e-12 * float(np.trace(tensor)):
                raise InvalidInputError(
                    "ends.mass.products", self.products,
                    "products that, with the inertias, make an inertia tensor (positive semi-definite)",
                )  # fmt: skip

    @property
    def is_point(self) -> bool:
        """No offset and no products: its mass matrix is diagonal (:meth:`quantities`)."""
        return not (any(self.offset) or any(self.products))

    def inertia_tensor(self) -> FloatArray:
        """J about the centre of mass in (x, y, z): the inertias on the diagonal, −products off it."""
        jxy, jyz, jzx = self.products
        return np.array(
            [[self.inertia_torsion, -jxy, -jzx], [-jxy, self.inertia_W, -jyz], [-jzx, -jyz, self.inertia_V]]
        )

    def quantities(self) -> tuple[tuple[int, float], ...]:
        """(paper index i of the boundary quantity, its mass): W'·j_W, W·μ, V'·j_V, V·μ at this end
        (a point body's; with an offset the diagonal of :meth:`mass_matrix`)."""
        diagonal = np.diag(self.mass_matrix())
        return tuple(
            (q.index, float(diagonal[k])) for k, q in enumerate(q for q in BOUNDARY_QUANTITIES if q.end == self.at)
        )

    def _motion(self) -> tuple[FloatArray, FloatArray]:
        """Sd, Sϑ (3, 6): the end's translation d = (U, V, W) and rotation ϑ = (Φ, −W', V') as maps
        of its quantities (W', W, V', V, Φ, U)."""
        sd = np.zeros((3, 6))
        st = np.zeros((3, 6))
        sd[0, 5], sd[1, 3], sd[2, 1] = 1.0, 1.0, 1.0
        st[0, 4], st[1, 0], st[2, 2] = 1.0, -1.0, 1.0
        return sd, st

    def mass_matrix(self) -> FloatArray:
        """The body's kinetic energy 2T/λ = qᵀ M q on (W', W, V', V, Φ, U) at its end; (6, 6).

        M = μ Cᵀ C + Sϑᵀ J Sϑ with C = Sd − [r]× Sϑ the motion of the centre (d + ϑ × r)."""
        sd, st = self._motion()
        centre = sd - _cross(np.array(self.offset, dtype=float)) @ st
        return np.asarray(self.mass * centre.T @ centre + st.T @ self.inertia_tensor() @ st, dtype=float)

    def centrifugal_stiffness(self, rotation: Rotation | None) -> FloatArray:
        """The body's centrifugal potential 2V = qᵀ K q to second order, on (W', W, V', V, Φ, U); (6, 6).

        The spin axis is â = (sin βp, 0, cos βp) in the beam's axes (the blade coned by βp
        towards +W), P = 1 − â âᵀ projects on the rotor plane, and a particle at ρ from the
        end (at X = (δ r̂ + ξ x̂), r̂ = (cos βp, 0, −sin βp)) moves by d + ϑ × ρ + ½ ϑ × (ϑ × ρ).
        With μ, the first moment μ r and the second moments S = μ r rᵀ + ½ tr J − J of the
        body, the second-order part of −½ η² Σ dm |P R|² is (without the end's own second-order
        axial motion, which the beam's tension carries)::

            2V = −η² [ μ dᵀ P d − 2 dᵀ P [μ r]× ϑ + ϑᵀ (Σₖₗ Sₖₗ Eₖᵀ P Eₗ) ϑ
                       + ϑᵀ sym(P X μ rᵀ + P S) ϑ − (μ Xᵀ P r + tr P S) |ϑ|² ]

        (Eₖ = [eₖ]×): the point mass's spin softening, the pendulum terms of the offset centre
        and the propeller moments of the inertia.  Zero without rotation."""
        if rotation is None or rotation.is_zero:
            return np.zeros((6, 6))
        beta, delta = rotation.precone, rotation.hub_radius
        spin = np.array([math.sin(beta), 0.0, math.cos(beta)])
        project = np.eye(3) - np.outer(spin, spin)
        end = delta * np.array([math.cos(beta), 0.0, -math.sin(beta)]) + np.array([float(self.at), 0.0, 0.0])
        r = np.array(self.offset, dtype=float)
        tensor = self.inertia_tensor()
        second = self.mass * np.outer(r, r) + 0.5 * np.trace(tensor) * np.eye(3) - tensor
        generators = [_cross(e) for e in np.eye(3)]
        spread = sum(second[k, l] * generators[k].T @ project @ generators[l] for k in range(3) for l in range(3))
        pull = project @ np.outer(end, self.mass * r) + project @ second
        arm = float(self.mass * end @ project @ r + np.trace(project @ second))
        sd, st = self._motion()
        d_d = self.mass * project
        d_t = -project @ _cross(self.mass * r)
        t_t = spread + 0.5 * (pull + pull.T) - arm * np.eye(3)
        quadratic = sd.T @ d_d @ sd + sd.T @ d_t @ st + st.T @ d_t.T @ sd + st.T @ t_t @ st
        return np.asarray(-rotation.speed**2 * quadratic, dtype=float)

    def axial_pull(self, rotation: Rotation | None) -> float:
        """The body's centrifugal force along the span, over η²: μ x̂ᵀ P (X + r), with X the end's
        position (a tip body's pull joins the beam's tension T(ξ) on the whole span)."""
        if rotation is None or rotation.is_zero:
            return 0.0
        beta, delta = rotation.precone, rotation.hub_radius
        c, s = math.cos(beta), math.sin(beta)
        rx, _, rz = self.offset
        return self.mass * ((delta + float(self.at) * c) * c + rx * c * c - rz * s * c)


#: The quantities of an end body's matrices, in their order: those of the bending quantities at
#: its end, in the paper's order, then the twist and the axial motion of a coupled beam.
BODY_QUANTITIES: tuple[str, ...] = ("W'", "W", "V'", "V", "Phi", "U")

#: An end body's centre may lie at most this far from the end (a fraction of the span).
MAX_BODY_OFFSET = 1.0


def _cross(r: FloatArray) -> FloatArray:
    """[r]×, the matrix of r × (·)."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
