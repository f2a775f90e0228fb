"""The beam operator, written once: its coefficients, its energies, its state equation.

Every solver of pretwist discretises the same operator (Eqs. 3–4 with the terms
that rotation and foundations add)::

    (Byy W'' + Byz V'')'' − (T W')' + kW W + M Ẅ = P
    (Bzz V'' + Byz W'')'' − (T V')' + kV V + M V̈ = Q

with the rigidity matrix B(ξ) = [[Byy, Byz], [Byz, Bzz]], the mass M(ξ), an axial
tension T(ξ) ≥ 0 and a distributed spring k(ξ) ≥ 0 in each plane (a Winkler
foundation, or the spin softening of a rotating blade with the opposite sign).
This module states it as small functions of ξ, and the two forms the solvers
need come from here:

* **the weak form** (the energies, for the Galerkin and Rayleigh–Ritz solvers):
  :func:`stiffness_terms` and :func:`mass_terms`, lists of bilinear terms
  (coefficient, field, field) that a solver sums with its own quadrature::

      2U = ∫ [W'' V''] B [W'' V'']ᵀ + T (W'² + V'²) + kW W² + kV V² dξ + Σ βᵢ qᵢ²
      2T = ∫ M (Ẇ² + V̇²) dξ

* **the strong form** (the first-order state equation, for the transfer and
  direct solvers): :func:`state_matrix`, for y = (W, W', Mw, Sw, V, V', Mv, Sv)
  of :data:`~pretwist.model.ends.STATE_NAMES`::

      W'' = Czz Mw + Cyz Mv,   Mw' = Sw + T W',   Sw' = λ M W − kW W

  and the twins in y (C = B⁻¹, λ = Λ²).  The shear is **Sw = Mw' − T W'**
  (:func:`shears`), the force conjugate to W at an end, so the boundary rows
  (5)–(12) of :meth:`~pretwist.model.ends.Ends.boundary_matrices`, which act on the
  state, carry the tension without change.

Adding a term here changes every solver at once: the Winkler foundation
(``beam.foundation``) and the tension (``beam.tension``) enter only through
:class:`Coefficients`.  The closed forms (A9)–(A13) of :mod:`pretwist.solvers.statics`
hold for T = 0 and k = 0 (:attr:`BeamOperator.is_classical`); otherwise the
static solutions come from the general boundary-value path of
:func:`pretwist.solvers._collocation.static_states`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError
from .beam import Beam
from .ends import QUANTITY_NAMES, Ends, Plane

__all__ = [
    "BeamOperator", "BodyCoupling", "Coefficients", "CoupledCoefficients", "PointTerms", "mass_product",
    "stiffness_terms", "mass_terms", "state_matrix", "shears",
]  # fmt: skip

FloatArray = NDArray[np.float64]

_TENSION_POINTS = 48  # Gauss points of the centrifugal tension on each piece (M smooth there)

#: Field names of the bilinear terms: values, slopes and curvatures in each plane, and for a
#: coupled beam (:mod:`pretwist.model.coupling`) the twist Φ ("P", "P'") and the axial U ("U", "U'").
FIELDS: tuple[str, ...] = ("W", "V", "W'", "V'", "W''", "V''", "P", "P'", "U", "U'")


class CoupledCoefficients(NamedTuple):
    """The coefficients of torsion, extension and the offsets (:mod:`pretwist.model.coupling`).

    Each is an array over the stations.  ``c``, ``s`` are cos θ, sin θ of the structural twist;
    ``G``, ``A`` the torsional and axial rigidities (A = 0 without an axial field); ``J`` the polar
    inertia; ``Mcg`` = M e_g and ``Aet`` = A e_t the offsets' moments; ``propeller`` =
    η² cos²βp (I_e − I_f) cos 2θᵢ − η² sin βp r M e_g sin θ, the whole coefficient of Φ², with
    r = δ + ξ cos βp the axis's distance from the rotation axis; ``spin_cg`` = η² M e_g and
    ``radius`` = r cos βp (δ + ξ unconed: the centrifugal terms of the offset centre of mass);
    ``axial_softening`` = −η² M cos²βp.  The coned blade's further terms (each 2·k·a·b in 2U,
    zero at βp = 0; docs/theory_coupled.md, section 0): ``twist_axial`` = η² sin βp cos βp M e_g cos θ
    on UΦ, ``twist_flap`` = −η² sin²βp M e_g cos θ on WΦ, ``axial_flap`` = η² sin βp cos βp M on
    UW, and the section's second moments on the slopes, ``inertia_slope_V`` = η² sin βp cos βp I_zz on
    V'Φ and ``inertia_slope_W`` = −η² sin βp cos βp I_yz on W'Φ (I_zz = I_e sin²θᵢ + I_f cos²θᵢ,
    I_yz = (I_e − I_f) sin θᵢ cos θᵢ).

    Examples
    --------
    >>> from pretwist.model.coupling import CoupledSection
    >>> blade = Beam.principal(B1=1.0, B2=9.0, twist=0.2).with_coupling(
    ...     CoupledSection.of(torsion=0.5, flap_inertia=1e-4, edge_inertia=3e-4, cg_offset=0.02))
    >>> k = BeamOperator.of(blade).at(np.array([0.5])).coupled
    >>> float(k.G[0]), round(float(k.J[0]), 12), float(k.Mcg[0])
    (0.5, 0.0004, 0.02)
    """

    c: FloatArray
    s: FloatArray
    G: FloatArray
    A: FloatArray
    J: FloatArray
    Mcg: FloatArray
    Aet: FloatArray
    propeller: FloatArray
    spin_cg: FloatArray
    radius: FloatArray
    axial_softening: FloatArray
    twist_axial: FloatArray
    twist_flap: FloatArray
    axial_flap: FloatArray
    inertia_slope_V: FloatArray
    inertia_slope_W: FloatArray


class Coefficients(NamedTuple):
    """The operator's coefficient functions at an array of stations (each of its shape).

    ``Czz, Cyz, Cyy`` is B⁻¹, formed as :meth:`Beam.compliance` forms it (exact to
    rounding for principal beams however stiff B2/B1 is).

    Examples
    --------
    >>> c = BeamOperator.of(Beam.principal(B1=1.0, B2=4.0)).at(np.array([0.5]))
    >>> float(c.Byy[0]), float(c.Czz[0])
    (1.0, 1.0)
    """

    Byy: FloatArray
    Bzz: FloatArray
    Byz: FloatArray
    Czz: FloatArray
    Cyz: FloatArray
    Cyy: FloatArray
    M: FloatArray
    T: FloatArray
    kW: FloatArray
    kV: FloatArray
    #: torsion, extension and offsets, for a coupled beam (None: bending only)
    coupled: CoupledCoefficients | None = None


#: The end quantities of the end bodies' matrices (:attr:`BeamOperator.end_bodies`): the eight
#: bending ones in the paper's order, then the twist and the axial motion at each end.
END_QUANTITIES: tuple[str, ...] = (*QUANTITY_NAMES, "Phi(0)", "U(0)", "Phi(1)", "U(1)")

#: Where an end's body quantities (W', W, V', V, Φ, U; :data:`BODY_QUANTITIES
#: <pretwist.model.rotation.BODY_QUANTITIES>`) sit among :data:`END_QUANTITIES`, per end.
_BODY_SLOTS: tuple[list[int], list[int]] = ([0, 1, 2, 3, 8, 9], [4, 5, 6, 7, 10, 11])


@dataclass(frozen=True)
class BeamOperator:
    """The operator of a beam: its coefficient functions and what they imply.

    Examples
    --------
    >>> c = BeamOperator.of(Beam.uniform().rotating(2.0)).at(np.array([0.0, 1.0]))
    >>> c.T, c.kV  # T = η²(1 − ξ²)/2, spin softening −η² M in plane
    (array([2., 0.]), array([-4., -4.]))
    """

    beam: Beam

    @staticmethod
    def of(beam: Beam) -> BeamOperator:
        """The operator of ``beam``, one per beam value (its derived scales are kept on it)."""
        return _operator_of(beam)

    def at(self, xi: ArrayLike) -> Coefficients:
        """All coefficients at the stations ``xi`` (any shape)."""
        x = np.asarray(xi, dtype=float)
        section = self.beam.section(x)
        czz, cyz, cyy = self.beam.compliance(x)
        k = self.beam.foundation_stiffness(x)
        tension = self.beam.tension_force(x)
        kW, kV = k, k
        rotation = self.beam.rotation
        if rotation is not None and not rotation.is_zero:
            # centrifugal tension, and spin softening: −η² M V in plane, −η² M sin²βp W out of it
            eta2, sin2 = rotation.speed**2, math.sin(rotation.precone) ** 2
            tension = tension + self.centrifugal_tension(x)
            if rotation.precone != 0 and self.beam.coupled is not None and self.beam.coupled.cg_offset is not None:
                tension = tension + self._coned_offset_tension(x)
            kW, kV = k - eta2 * sin2 * section.M, k - eta2 * section.M
        coupled = self._coupled_at(x, section.M)
        byy, bzz, byz = section.Byy, section.Bzz, section.Byz
        if coupled is not None and self._bmodes and np.any(coupled.Aet != 0):
            # BModes's energy has no A e_t² κ² (its rigidities act about the elastic axis): the full
            # square A (U' − e_t κ)² with B − A e_t² κκᵀ is that energy exactly, for both solvers
            byy, bzz, byz, czz, cyz, cyy = _without_offset_bending(byy, bzz, byz, coupled)
        return Coefficients(
            Byy=byy, Bzz=bzz, Byz=byz, Czz=czz, Cyz=cyz, Cyy=cyy,
            M=section.M, T=tension, kW=kW, kV=kV, coupled=coupled,
        )  # fmt: skip

    @property
    def _bmodes(self) -> bool:
        """BModes v3.00's energy (``CoupledSection.bmodes``, ``--bmodes-compat``)."""
        return self.beam.coupled is not None and self.beam.coupled.bmodes

    def _coupled_at(self, x: FloatArray, mass: FloatArray) -> CoupledCoefficients | None:
        """The coupled section's coefficients at ``x`` (:class:`CoupledCoefficients`), or None."""
        section = self.beam.coupled
        if section is None:
            return None
        assert self.beam.twist is not None  # a coupled beam is principal (Beam.__post_init__)
        theta = self.beam.twist(x)
        theta_i = theta if section.inertial_twist is None else section.inertial_twist(x)
        zero = np.zeros_like(x)
        axial = zero if section.axial is None else section.axial(x)
        rotation = self.beam.rotation
        eta2 = 0.0 if rotation is None else rotation.speed**2
        cos2 = 1.0 if rotation is None else math.cos(rotation.precone) ** 2
        delta = 0.0 if rotation is None else rotation.hub_radius
        difference = section.edge_inertia(x) - section.flap_inertia(x)
        c, s = np.cos(theta), np.sin(theta)
        e_g = section.offset("cg_offset", x)
        propeller = eta2 * cos2 * difference * np.cos(2 * theta_i)
        radius = delta + x
        extensible = section.axial is not None and not section.bmodes
        names = ("twist_axial", "twist_flap", "axial_flap", "inertia_slope_V", "inertia_slope_W")
        cone = {name: zero for name in names}
        if rotation is not None and rotation.precone != 0 and not section.bmodes:
            # the coned blade (docs/theory_coupled.md, section 0): −½η² Σ m [(δ + cβ x − sβ z)² + y²]
            # of the section's particles, (x, y, z) in the blade's frame, to second order; r = δ + ξ cβ
            # is the axis's distance from the rotation axis, and r cβ the lever of the cg's W'Φ, V'Φ
            cb, sb = math.cos(rotation.precone), math.sin(rotation.precone)
            r = delta + x * cb
            radius = r * cb
            propeller = propeller - eta2 * sb * r * mass * e_g * s  # the twisted cg drops toward the axis
            flap, edge, si, ci = section.flap_inertia(x), section.edge_inertia(x), np.sin(theta_i), np.cos(theta_i)
            cone["twist_flap"] = -eta2 * sb**2 * mass * e_g * c  # (cβ U − sβ W) against the cg's −sβ e_g c Φ
            cone["inertia_slope_V"] = eta2 * sb * cb * (edge * si**2 + flap * ci**2)  # I_zz V'Φ
            cone["inertia_slope_W"] = -eta2 * sb * cb * (edge - flap) * si * ci  # −I_yz W'Φ
            if extensible:
                cone["twist_axial"] = eta2 * sb * cb * mass * e_g * c
                cone["axial_flap"] = eta2 * sb * cb * mass  # −η² M (cβ U − sβ W)²'s cross term
        return CoupledCoefficients(
            c=c, s=s, G=section.torsion(x), A=axial, J=section.polar_inertia(x),
            Mcg=mass * e_g, Aet=axial * section.offset("tension_offset", x),
            propeller=propeller, spin_cg=eta2 * mass * e_g, radius=radius,
            axial_softening=(-eta2 * cos2 * mass) if extensible else zero, **cone,
        )  # fmt: skip

    def _coned_offset_tension(self, x: FloatArray) -> FloatArray:
        """ΔT(ξ) = −η² sin βp cos βp ∫ξ¹ M e_g sin θ ds: a coned blade's section particles sit at
        r − sβ z from the rotation axis (z = e_g sin θ for the centre of mass), so the offset
        centre of mass pulls on the span with less (βp e_g sin θ > 0) or more than M r cos βp.
        Gauss–Legendre on the panels between the beam's breakpoints, as the tension's."""
        rotation, section, twist = self.beam.rotation, self.beam.coupled, self.beam.twist
        assert rotation is not None and section is not None and twist is not None
        cb, sb = math.cos(rotation.precone), math.sin(rotation.precone)

        def density(s: FloatArray) -> FloatArray:
            return np.asarray(self.beam.M(s) * section.offset("cg_offset", s) * np.sin(twist(s)), dtype=float)

        edges = np.array([0.0, *self.beam.breakpoints, 1.0])
        return -(rotation.speed**2) * sb * cb * _outboard_integral(density, x, edges)

    def centrifugal_tension(self, xi: ArrayLike) -> FloatArray:
        """T(ξ) = η² ∫ξ¹ M(s) (δ + s cos βp) cos βp ds + the tip bodies' pull (μ η² (δ + cos βp) cos βp
        for a point mass μ; :meth:`EndMass.axial_pull <pretwist.model.rotation.EndMass.axial_pull>`).

        Gauss–Legendre on [ξ, b] inside the panel of ξ (between the beam's breakpoints, where M
        is smooth) plus the panels' exact sums beyond it: rounding-level for smooth M."""
        x = np.asarray(xi, dtype=float)
        rotation = self.beam.rotation
        if rotation is None or rotation.is_zero:
            return np.zeros_like(x)
        c, delta = math.cos(rotation.precone), rotation.hub_radius
        t, w = np.polynomial.legendre.leggauss(_TENSION_POINTS)

        def integral(a: FloatArray, b: FloatArray) -> FloatArray:
            s = 0.5 * (a + b)[..., None] + 0.5 * (b - a)[..., None] * t
            integrand = self.beam.M(s) * (delta + s * c) * c
            return np.asarray(0.5 * (b - a) * (integrand @ w), dtype=float)

        edges = np.array([0.0, *self.beam.breakpoints, 1.0])
        panels = integral(edges[:-1], edges[1:])

        beyond = np.concatenate([np.cumsum(panels[::-1])[::-1], [0.0]])  # ∫ from edge j to 1
        flat = x.ravel()
        j = np.clip(np.searchsorted(edges, flat, side="right") - 1, 0, edges.size - 2)
        # a tip mass pulls on the whole span (BModes leaves its rotation out: CoupledSection.bmodes)
        pull = 0.0 if self._bmodes else sum(m.axial_pull(rotation) for m in self.beam.end_masses if m.at == 1)
        out = integral(flat, edges[j + 1]) + beyond[j + 1] + pull
        return np.asarray(rotation.speed**2 * out.reshape(x.shape), dtype=float)

    @property
    def has_tension(self) -> bool:
        return self.beam.has_tension

    @property
    def has_springs(self) -> bool:
        return self.beam.has_foundation or self.beam.is_rotating

    @property
    def is_classical(self) -> bool:
        """T = 0 and k = 0: the operator of Eqs. (3)–(4), for which (A9)–(A13) are exact."""
        return not (self.has_tension or self.has_springs)

    @cached_property
    def boundary_layer(self) -> float:
        """The shortest length on which a static solution varies, ≤ 1: √(Bmin/Tmax) for a
        tension and (Bmin/kmax)^(1/4) for a spring (the decay lengths of their boundary
        layers); 1 without either.  Collocation solvers cut their sub-elements against it."""
        bmin, _, _, _ = self.beam.rigidity_bounds
        x = np.linspace(0.0, 1.0, 2001)
        c = self.at(np.unique(np.concatenate([x, self.beam.breakpoints])))
        scale = 1.0
        tmax = float(np.max(c.T))
        kmax = float(max(np.max(np.abs(c.kW)), np.max(np.abs(c.kV))))
        if tmax > 0:
            scale = min(scale, float(np.sqrt(bmin / tmax)))
        if kmax > 0:
            scale = min(scale, float((bmin / kmax) ** 0.25))
        return scale

    @cached_property
    def end_bodies(self) -> tuple[FloatArray, FloatArray]:
        """The end bodies' stiffness and mass on every end quantity: (K, M), each (12, 12), in
        the order of :data:`END_QUANTITIES` (the eight bending ones i = 1..8, then Φ(0), U(0),
        Φ(1), U(1)); each body's :meth:`EndMass.mass_matrix <pretwist.model.rotation.EndMass.mass_matrix>`
        and, rotating, its :meth:`~pretwist.model.rotation.EndMass.centrifugal_stiffness`, on its
        end's six.  BModes's energy (``CoupledSection.bmodes``) leaves the bodies' rotation out.
        The rows of a field the beam lacks (Φ, U of a bending beam) are there and unused: the
        field is held at zero."""
        stiffness, mass = np.zeros((12, 12)), np.zeros((12, 12))
        rotation = None if self._bmodes else self.beam.rotation
        for body in self.beam.end_masses:
            at = _BODY_SLOTS[int(body.at)]
            mass[np.ix_(at, at)] += body.mass_matrix()
            stiffness[np.ix_(at, at)] += body.centrifugal_stiffness(rotation)
        stiffness.flags.writeable = False
        mass.flags.writeable = False
        return stiffness, mass

    def end_terms(self) -> tuple[FloatArray, FloatArray]:
        """Point terms of the beam's end bodies on the boundary quantities i = 1..8: the diagonals
        of :attr:`end_bodies` there (a point mass's spin softening −η² μ on V and −η² μ sin²βp
        on W; its mass μ and rotary inertias j); two arrays of shape (8,).  With the springs of
        some ends they make :meth:`point_terms`; the off-diagonal rest of the bodies is
        :attr:`Structure.body_coupling <pretwist.model.structure.Structure.body_coupling>`."""
        stiffness, mass = self.end_bodies
        return np.diag(stiffness)[:8].copy(), np.diag(mass)[:8].copy()

    def point_terms(self, ends: Ends) -> PointTerms:
        """The boundary terms of this beam with ``ends``: Σ βᵢ qᵢ² with the end bodies (Eq. 44)."""
        stiffness, mass = self.end_terms()
        return PointTerms.of(ends, stiffness, mass)

    def rigid_motions(self, ends: Ends) -> dict[Plane, FloatArray]:
        """The rigid motions a + bξ of this beam with ``ends``, per plane: rows (a, b) of shape (k, 2).

        Those the ends allow (:meth:`Ends.rigid_body_motions`), none on a foundation (it resists
        every motion), and only translations under a tension (it resists every rotation: its
        energy ½∫ T b² dξ is positive).  A rotating beam must be held at the root; for a rotor
        without hub radius or precone a lag rotation about the root costs exactly what the spin
        softening returns (∫ T b² = η² ∫ M ξ² b²): a zero-frequency mode, as rigid as any.
        Computed once per (beam, ends)."""
        return {plane: basis.copy() for plane, basis in _rigid_motions(self.beam, ends).items()}

    def rigid_count(self, ends: Ends) -> int:
        """How many rigid motions the beam has with ``ends`` (the leading zero-frequency modes)."""
        return sum(basis.shape[0] for basis in _rigid_motions(self.beam, ends).values())


@dataclass(frozen=True)
class BodyCoupling:
    """The end bodies' off-diagonal stiffness and mass on a structure's end quantities
    (:attr:`Structure.end_quantities`): 2U ⊃ qᵀ K q, 2T/λ ⊃ qᵀ M q beside the diagonal point
    terms; rows and columns of held quantities are zero.

    Examples
    --------
    >>> c = BodyCoupling(np.zeros((8, 8)), np.eye(8)[::-1])
    >>> float(c.kinetic(np.ones((1, 8)), np.ones((1, 8)))[0, 0]), c.dynamic(2.0)[0, 7]
    (8.0, np.float64(-2.0))
    """

    stiffness: FloatArray
    mass: FloatArray

    def dynamic(self, lam: float) -> FloatArray:
        """K − λ M; (n, n)."""
        return np.asarray(self.stiffness - lam * self.mass, dtype=float)

    def strain(self, qa: FloatArray, qb: FloatArray) -> FloatArray:
        """qa K qbᵀ of end quantities (n_a, n), (n_b, n); (n_a, n_b)."""
        return np.asarray(qa @ self.stiffness @ qb.T, dtype=float)

    def kinetic(self, qa: FloatArray, qb: FloatArray) -> FloatArray:
        """qa M qbᵀ: the bodies' off-diagonal share of the mass product; (n_a, n_b)."""
        return np.asarray(qa @ self.mass @ qb.T, dtype=float)


@dataclass(frozen=True)
class PointTerms:
    """The operator's point terms on the boundary quantities i = 1..8, for one beam and its ends::

        2U ⊃ Σᵢ (βᵢ + kᵢ) qᵢ²,    2T/λ ⊃ Σᵢ mᵢ qᵢ²

    with βᵢ the end springs (Eqs. 5–12 in energy form; a held quantity, βᵢ = ∞, is removed
    instead), kᵢ the end bodies' spin softening and mᵢ their masses and rotary inertias.  Every
    solver adds its ends through this one value.

    Attributes
    ----------
    springs
        βᵢ where finite, 0 where the quantity is held; (8,).
    stiffness
        kᵢ, the end bodies' stiffness (spin softening); (8,).
    mass
        mᵢ, the end bodies' mass or rotary inertia on each quantity; (8,).
    held
        βᵢ = ∞: the quantity is prescribed and its degree of freedom removed; (8,).

    Examples
    --------
    >>> from pretwist.model.ends import Ends
    >>> terms = PointTerms.of(Ends.from_betas([1, 2, 3, 4, np.inf, 0, 0, 0]), np.zeros(8), np.ones(8))
    >>> terms.total_stiffness.tolist(), terms.dynamic(2.0)[:2].tolist()
    ([1.0, 2.0, 3.0, 4.0, 0.0, 0.0, 0.0, 0.0], [-1.0, 0.0])
    """

    springs: FloatArray
    stiffness: FloatArray
    mass: FloatArray
    held: NDArray[np.bool_]
    #: the end bodies' off-diagonal terms on the same quantities (an offset centre, products of
    #: inertia), or None (:attr:`Structure.body_coupling <pretwist.model.structure.Structure.body_coupling>`)
    coupling: BodyCoupling | None = None

    @staticmethod
    def of(ends: Ends, stiffness: FloatArray, mass: FloatArray) -> PointTerms:
        """The terms of ``ends``'s springs with the end bodies' ``stiffness`` and ``mass`` (8,)."""
        beta = np.array(ends.beta)
        held = np.isinf(beta)
        return PointTerms(np.where(held, 0.0, beta), np.asarray(stiffness, float), np.asarray(mass, float), held)

    @property
    def total_stiffness(self) -> FloatArray:
        """βᵢ + kᵢ on the quantities that move, 0 on the held ones; (8,)."""
        return np.asarray(np.where(self.held, 0.0, self.springs + self.stiffness), dtype=float)

    def dynamic(self, lam: float) -> FloatArray:
        """βᵢ + kᵢ − λ mᵢ on the quantities that move, 0 on the held ones; (8,)."""
        return np.asarray(np.where(self.held, 0.0, self.springs + self.stiffness - lam * self.mass), dtype=float)

    @property
    def has_mass(self) -> bool:
        return bool(np.any(self.mass))

    def strain(self, qa: FloatArray, qb: FloatArray) -> FloatArray:
        """Σᵢ (βᵢ + kᵢ) qᵢ(a) qᵢ(b) (+ the bodies' Σᵢⱼ kᵢⱼ qᵢ(a) qⱼ(b)) of end quantities (n_a, n), (n_b, n)."""
        out = (qa * self.total_stiffness) @ qb.T
        if self.coupling is not None:
            out = out + self.coupling.strain(qa, qb)
        return np.asarray(out, dtype=float)

    def kinetic(self, qa: FloatArray, qb: FloatArray) -> FloatArray:
        """Σᵢ mᵢ qᵢ(a) qᵢ(b) (+ Σᵢⱼ mᵢⱼ qᵢ(a) qⱼ(b)): the end bodies' share of the mass product (Eq. 44)."""
        out = (qa * np.where(self.held, 0.0, self.mass)) @ qb.T
        if self.coupling is not None:
            out = out + self.coupling.kinetic(qa, qb)
        return np.asarray(out, dtype=float)


def _without_offset_bending(
    byy: FloatArray, bzz: FloatArray, byz: FloatArray, k: CoupledCoefficients
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """B − A e_t² κκᵀ (κ = c V'' + s W'') and its inverse, for BModes's energy; refused where it is
    not positive definite (BModes's energy is then not positive either)."""
    ae2 = k.Aet**2 / np.where(k.A != 0, k.A, 1.0)
    byy, bzz, byz = byy - ae2 * k.s**2, bzz - ae2 * k.c**2, byz - ae2 * k.c * k.s
    det = byy * bzz - byz**2
    if np.any(det <= 0) or np.any(byy <= 0):
        raise InvalidInputError(
            "beam.tension_offset", "A e_t^2 above the bending rigidity",
            "an energy that stays positive: BModes's model (--bmodes-compat) leaves A e_t^2 out of the bending "
            "rigidities, which then lose their positivity at this tension-centre offset",
        )  # fmt: skip
    return byy, bzz, byz, bzz / det, -byz / det, byy / det


def mass_product(
    a: tuple[FloatArray, FloatArray, FloatArray], b: tuple[FloatArray, FloatArray, FloatArray],
    weighted_mass: FloatArray, end_mass: FloatArray,
) -> FloatArray:  # fmt: skip
    """The mass inner product of Eq. (44), ∫ M (Wₐ W_b + Vₐ V_b) dξ + Σᵢ mᵢ qᵢ(a) qᵢ(b), written once.

    Parameters
    ----------
    a, b
        Fields (W, V, q): W and V at the quadrature points, (n, n_q) each, and the boundary
        quantities i = 1..8, (n, 8) (ignored without end masses).
    weighted_mass
        M times the quadrature weights at the points; (n_q,).
    end_mass
        The end bodies' masses and inertias on the quantities; (8,).

    Returns
    -------
    FloatArray
        The Gram matrix; (n_a, n_b).

    Examples
    --------
    >>> w = np.array([[1.0, 2.0]])
    >>> mass_product((w, 0 * w, np.zeros((1, 8))), (w, w, np.zeros((1, 8))), np.array([0.5, 0.5]), np.zeros(8))
    array([[2.5]])
    """
    wa, va, qa = a
    wb, vb, qb = b
    out = (wa * weighted_mass) @ wb.T + (va * weighted_mass) @ vb.T
    if np.any(end_mass):
        out = out + (qa * end_mass) @ qb.T
    return np.asarray(out, dtype=float)


@lru_cache(maxsize=256)
def _rigid_motions(beam: Beam, ends: Ends) -> dict[Plane, FloatArray]:
    motions = ends.rigid_body_motions()
    if beam.is_rotating:
        translating = [p for p, basis in motions.items() if _translations(basis).shape[0]]
        if translating:
            raise InvalidInputError(
                "ends", ends.describe(), "a rotating beam must be held at the root: these ends let it translate "
                f"rigidly in {', '.join(p.name for p in translating)}",
            )  # fmt: skip
        out = {plane: np.zeros((0, 2)) for plane in motions}
        assert beam.rotation is not None
        if beam.rotation.hub_radius == 0.0 and beam.rotation.precone == 0.0:
            basis = motions[Plane.Y]
            if basis.shape[0] == 2 or (basis.shape[0] == 1 and abs(basis[0, 0]) <= 1e-12 * abs(basis[0, 1])):
                out[Plane.Y] = np.array([[0.0, 1.0]])
        return out
    if beam.has_foundation:
        return {plane: np.zeros((0, 2)) for plane in motions}
    if beam.has_tension:
        return {plane: _translations(basis) for plane, basis in motions.items()}
    return motions


def _translations(basis: FloatArray) -> FloatArray:
    """The motions a + bξ in the span of ``basis`` (rows (a, b)) with b = 0: (0 or 1, 2)."""
    if basis.shape[0] == 2:
        return np.array([[1.0, 0.0]])
    if basis.shape[0] == 1 and abs(basis[0, 1]) <= 1e-12 * abs(basis[0, 0]):
        return np.array([[1.0, 0.0]])
    return np.zeros((0, 2))


def _outboard_integral(f: Callable[[FloatArray], FloatArray], xi: FloatArray, edges: FloatArray) -> FloatArray:
    """∫ξ¹ f(s) ds at every ``xi``, for f smooth between ``edges`` (0, the breakpoints, 1):
    Gauss–Legendre on [ξ, b] inside the panel of ξ plus the panels' sums beyond it."""
    x = np.asarray(xi, dtype=float)
    t, w = np.polynomial.legendre.leggauss(_TENSION_POINTS)

    def integral(a: FloatArray, b: FloatArray) -> FloatArray:
        s = 0.5 * (a + b)[..., None] + 0.5 * (b - a)[..., None] * t
        return np.asarray(0.5 * (b - a) * (f(s) @ w), dtype=float)

    beyond = np.concatenate([np.cumsum(integral(edges[:-1], edges[1:])[::-1])[::-1], [0.0]])
    flat = x.ravel()
    j = np.clip(np.searchsorted(edges, flat, side="right") - 1, 0, edges.size - 2)
    return np.asarray((integral(flat, edges[j + 1]) + beyond[j + 1]).reshape(x.shape), dtype=float)


@lru_cache(maxsize=32)
def _operator_of(beam: Beam) -> BeamOperator:
    return BeamOperator(beam)


def stiffness_terms(c: Coefficients, *, bending: str = "curvature") -> tuple[tuple[FloatArray, str, str], ...]:
    """The bilinear terms (coefficient, field a, field b) of 2U, the strain energy.

    ``bending="curvature"`` gives the bending energy as [W'' V''] B [W'' V'']ᵀ, in the
    curvatures (for displacement-based solvers); ``bending="moment"`` gives the same
    energy as [Mw Mv] B⁻¹ [Mw Mv]ᵀ in the moments of the state (its complementary form,
    for the state-based solvers; fields ``"Mw"``, ``"Mv"``).  The tension and spring
    terms follow in both cases; terms whose coefficient is zero everywhere are left out.

    Parameters
    ----------
    c
        The operator's coefficients at the quadrature points.
    bending
        ``"curvature"`` (in W'', V'') or ``"moment"`` (in the moments, with the compliances).

    Returns
    -------
    tuple of (coefficient, field, field)
        The strain energy as a sum of coefficient × field × field.

    Examples
    --------
    >>> c = BeamOperator.of(Beam.uniform()).at(np.array([0.5]))
    >>> [(a, b) for _, a, b in stiffness_terms(c)][:2]
    [("W''", "W''"), ("W''", "V''")]
    """
    if bending == "curvature":
        terms: list[tuple[FloatArray, str, str]] = [
            (c.Byy, "W''", "W''"), (c.Byz, "W''", "V''"), (c.Byz, "V''", "W''"), (c.Bzz, "V''", "V''"),
        ]  # fmt: skip
    elif bending == "moment":
        terms = [(c.Czz, "Mw", "Mw"), (c.Cyz, "Mw", "Mv"), (c.Cyz, "Mv", "Mw"), (c.Cyy, "Mv", "Mv")]
    else:
        raise ValueError(f"bending = {bending!r}: 'curvature' or 'moment'")
    for coefficient, a, b in ((c.T, "W'", "W'"), (c.T, "V'", "V'"), (c.kW, "W", "W"), (c.kV, "V", "V")):
        if np.any(coefficient != 0):
            terms.append((coefficient, a, b))
    if c.coupled is not None:
        if bending == "moment":
            raise ValueError("the moment form of a coupled beam's energy is the state solvers' (not yet written)")
        terms.extend(_coupled_stiffness_terms(c.coupled))
    return tuple(terms)


def _symmetric(coefficient: FloatArray, a: str, b: str) -> list[tuple[FloatArray, str, str]]:
    """A cross term 2·k·a·b of 2U or 2T as the bilinear pair (k, a, b), (k, b, a)."""
    return [(coefficient, a, b), (coefficient, b, a)]


def _coupled_stiffness_terms(k: CoupledCoefficients) -> list[tuple[FloatArray, str, str]]:
    """The coupled section's terms of 2U (:mod:`pretwist.model.coupling`)::

        G Φ'² + A (U' − e_t κ)²,  κ = cos θ V'' + sin θ W'' (bending about the tension centre)
        + η² cos²βp (I_e − I_f) cos 2θᵢ Φ²                      (the propeller moment)
        + 2 η² M e_g Φ [sin θ V + (δ + ξ)(cos θ W' − sin θ V')]   (the offset centre of mass)
        − η² cos²βp M U²                                         (axial spin softening)

    and, coned (βp ≠ 0; r = δ + ξ cos βp, cβ, sβ = cos βp, sin βp; the cg's lever δ + ξ above
    becomes r cβ)::

        + 2 η² sβ cβ M U W                                    (−η² M (cβ U − sβ W)²'s cross term)
        − η² sβ r M e_g sin θ Φ² + 2 η² sβ M e_g cos θ Φ (cβ U − sβ W)     (the offset cg)
        + 2 η² sβ cβ Φ (I_zz V' − I_yz W')                    (the section's second moments)
    """
    terms: list[tuple[FloatArray, str, str]] = [(k.G, "P'", "P'")]
    if np.any(k.A != 0):
        terms.append((k.A, "U'", "U'"))
        if np.any(k.Aet != 0):
            aet2 = k.Aet**2 / np.where(k.A != 0, k.A, 1.0)  # A e_t²
            terms += _symmetric(-k.Aet * k.c, "U'", "V''") + _symmetric(-k.Aet * k.s, "U'", "W''")
            terms += [(aet2 * k.c**2, "V''", "V''"), (aet2 * k.s**2, "W''", "W''")]
            terms += _symmetric(aet2 * k.c * k.s, "V''", "W''")
        if np.any(k.axial_softening != 0):
            terms.append((k.axial_softening, "U", "U"))
        for coefficient, a, b in ((k.axial_flap, "U", "W"), (k.twist_axial, "U", "P")):  # coned
            if np.any(coefficient != 0):
                terms += _symmetric(coefficient, a, b)
    if np.any(k.propeller != 0):
        terms.append((k.propeller, "P", "P"))
    if np.any(k.spin_cg != 0):
        terms += _symmetric(k.spin_cg * k.s, "V", "P")
        terms += _symmetric(k.spin_cg * k.radius * k.c, "W'", "P") + _symmetric(-k.spin_cg * k.radius * k.s, "V'", "P")
    for coefficient, a in ((k.twist_flap, "W"), (k.inertia_slope_V, "V'"), (k.inertia_slope_W, "W'")):  # coned
        if np.any(coefficient != 0):
            terms += _symmetric(coefficient, a, "P")
    return terms


def mass_terms(c: Coefficients) -> tuple[tuple[FloatArray, str, str], ...]:
    """The bilinear terms of 2T/λ, the kinetic energy: ∫ M (W² + V²) dξ (Eq. 44's product).

    Parameters
    ----------
    c
        The operator's coefficients at the quadrature points.

    Returns
    -------
    tuple of (coefficient, field, field)
        The kinetic energy's terms.

    Examples
    --------
    >>> c = BeamOperator.of(Beam.uniform()).at(np.array([0.5]))
    >>> [(a, b) for _, a, b in mass_terms(c)]
    [('W', 'W'), ('V', 'V')]
    """
    terms: list[tuple[FloatArray, str, str]] = [(c.M, "W", "W"), (c.M, "V", "V")]
    k = c.coupled
    if k is not None:  # M U² + 2 M e_g (cos θ W − sin θ V) Φ + J Φ²
        if np.any(k.A != 0):
            terms.append((c.M, "U", "U"))
        terms.append((k.J, "P", "P"))
        if np.any(k.Mcg != 0):
            terms += _symmetric(k.Mcg * k.c, "W", "P") + _symmetric(-k.Mcg * k.s, "V", "P")
    return tuple(terms)


#: Row and column in the state y of each field of :func:`stiffness_terms` with ``bending="moment"``.
STATE_INDEX = {"W": 0, "W'": 1, "Mw": 2, "Sw": 3, "V": 4, "V'": 5, "Mv": 6, "Sv": 7}


def state_matrix(c: Coefficients) -> tuple[FloatArray, FloatArray]:
    """The state equation y' = (A0 + λ A1) y; returns A0 (…, 8, 8) and the mass M (…) of A1.

    A1 has only the two entries A1[3, 0] = A1[7, 4] = M (Sw' and Sv' gain λ M W, λ M V).

    Parameters
    ----------
    c
        The operator's coefficients at the stations.

    Returns
    -------
    (A0, M)
        A0 (…, 8, 8) and the mass M (…) of A1.

    Examples
    --------
    >>> a0, mass = state_matrix(BeamOperator.of(Beam.uniform()).at(np.array([0.5])))
    >>> a0.shape, mass
    ((1, 8, 8), array([1.]))
    """
    if c.coupled is not None:
        raise ValueError("the state equation of a coupled beam (12 states) is not written yet")
    A0 = np.zeros(c.M.shape + (8, 8))
    A0[..., 0, 1] = 1.0
    A0[..., 1, 2], A0[..., 1, 6] = c.Czz, c.Cyz  # W'' = Czz Mw + Cyz Mv
    A0[..., 2, 3], A0[..., 2, 1] = 1.0, c.T  # Mw' = Sw + T W'
    A0[..., 3, 0] = -c.kW  # Sw' = λ M W − kW W
    A0[..., 4, 5] = 1.0
    A0[..., 5, 2], A0[..., 5, 6] = c.Cyz, c.Cyy  # V'' = Cyz Mw + Cyy Mv
    A0[..., 6, 7], A0[..., 6, 5] = 1.0, c.T  # Mv' = Sv + T V'
    A0[..., 7, 4] = -c.kV  # Sv' = λ M V − kV V
    return A0, c.M


#: Row of each field in the state y of a coupled beam (:func:`coupled_state_matrix`): the eight
#: bending states, the twist Φ ("P") and its torque Tφ = G Φ' ("Tp"), and, with an axial field,
#: U and the axial force N = A (U' − e_t κ).  Without one the state stops at "Tp" (10 states).
COUPLED_STATE_INDEX = {**STATE_INDEX, "P": 8, "Tp": 9, "U": 10, "N": 11}


def coupled_state_size(c: Coefficients) -> int:
    """The length of a coupled beam's state: 12 with an axial field, 10 without (8: bending only)."""
    if c.coupled is None:
        return 8
    return 12 if bool(np.any(c.coupled.A != 0)) else 10


def coupled_state_matrix(c: Coefficients) -> tuple[FloatArray, FloatArray]:
    """The state equation y' = (A0 + λ A1) y of a coupled beam; returns A0, A1 (…, n, n).

    The Euler–Lagrange equations of :func:`stiffness_terms` and :func:`mass_terms` (2U and 2T/λ
    of :mod:`pretwist.model.coupling`), for y = (W, W', Mw, Sw, V, V', Mv, Sv, Φ, Tφ, U, N) of
    :data:`COUPLED_STATE_INDEX` (n = 12; n = 10 without an axial field).  With κ = c V'' + s W''
    (c, s = cos θ, sin θ), the axial force N = A (U' − e_t κ) and the moments
    Mw = Byy W'' + Byz V'' − e_t s N, Mv = Byz W'' + Bzz V'' − e_t c N (the derivatives of the
    energy density with respect to W'', V'', U'), so that::

        W'' = Czz m̃w + Cyz m̃v,  V'' = Cyz m̃w + Cyy m̃v,   m̃ = (Mw + e_t s N, Mv + e_t c N)
        U'  = N / A + e_t (c V'' + s W'')
        Mw' = Sw + T W' + gw Φ,       Sw' = λ (M W + M e_g c Φ) − kW W − hw Φ − kuw U
        Mv' = Sv + T V' + gv Φ,       Sv' = λ (M V − M e_g s Φ) − kV V − hv Φ
        Φ'  = Tφ / G,                 Tφ' = p Φ + hv V + hw W + hu U + gw W' + gv V'
                                            − λ (J Φ + M e_g (c W − s V))
        N'  = ka U + kuw W + hu Φ − λ M U

    with the cg's centrifugal coefficients gw = η² M e_g (δ + ξ) c, gv = −η² M e_g (δ + ξ) s,
    hv = η² M e_g s, the propeller moment p and the axial spin softening ka
    (:class:`CoupledCoefficients`); coned, the lever δ + ξ is ``radius`` = r cos βp, gw and gv
    gain the second moments' ``inertia_slope_W`` and ``inertia_slope_V``, and hw = ``twist_flap``,
    hu = ``twist_axial``, kuw = ``axial_flap`` (0 unconed).  The shears Sw = Mw' − T W' − gw Φ
    and Sv = Mv' − T V' − gv Φ, the torque Tφ and N are the forces conjugate to W, V, Φ and U:
    the boundary terms of the first variation are [Mw δW' − Sw δW + Mv δV' − Sv δV + Tφ δΦ + N δU]
    from 0 to 1, so a twist or an axial end condition reads γ1 q ∓ γ2 (Tφ or N) = F̄ with the signs of a slope's
    (−Mw at ξ = 0, +Mw at ξ = 1).  The bending rows are :func:`state_matrix`'s when the
    section has no offsets.

    Parameters
    ----------
    c
        The operator's coefficients at the stations (``c.coupled`` not None).

    Returns
    -------
    (A0, A1)
        Each (…, n, n).

    Examples
    --------
    >>> from pretwist.model.coupling import CoupledSection
    >>> beam = Beam.principal(B1=1.0, B2=4.0).with_coupling(
    ...     CoupledSection.of(torsion=0.5, flap_inertia=1e-4, edge_inertia=3e-4, axial=1e4))
    >>> a0, a1 = coupled_state_matrix(BeamOperator.of(beam).at(np.array([0.5])))
    >>> a0.shape, float(a0[0, 8, 9]), float(a0[0, 10, 11]), round(float(a1[0, 9, 8]), 12)
    ((1, 12, 12), 2.0, 0.0001, -0.0004)
    """
    k = c.coupled
    if k is None:
        raise ValueError("coupled_state_matrix: the beam has no coupled section (use state_matrix)")
    n = coupled_state_size(c)
    shape = c.M.shape + (n, n)
    A0, A1 = np.zeros(shape), np.zeros(shape)
    gw, gv = twist_slope_terms(k)
    hv = k.spin_cg * k.s
    # bending: W'' = Czz m̃w + Cyz m̃v, V'' = Cyz m̃w + Cyy m̃v, with m̃ = (Mw + e_t s N, Mv + e_t c N)
    A0[..., 0, 1] = 1.0
    A0[..., 1, 2], A0[..., 1, 6] = c.Czz, c.Cyz
    A0[..., 2, 3], A0[..., 2, 1], A0[..., 2, 8] = 1.0, c.T, gw  # Mw' = Sw + T W' + gw Φ
    A0[..., 3, 0] = -c.kW  # Sw' = λ (M W + M e_g c Φ) − kW W
    A1[..., 3, 0], A1[..., 3, 8] = c.M, k.Mcg * k.c
    A0[..., 4, 5] = 1.0
    A0[..., 5, 2], A0[..., 5, 6] = c.Cyz, c.Cyy
    A0[..., 6, 7], A0[..., 6, 5], A0[..., 6, 8] = 1.0, c.T, gv  # Mv' = Sv + T V' + gv Φ
    A0[..., 7, 4], A0[..., 7, 8] = -c.kV, -hv  # Sv' = λ (M V − M e_g s Φ) − kV V − hv Φ
    A1[..., 7, 4], A1[..., 7, 8] = c.M, -k.Mcg * k.s
    # torsion: Φ' = Tφ/G, Tφ' = p Φ + hv V + gw W' + gv V' − λ (J Φ + M e_g (c W − s V))
    A0[..., 8, 9] = 1.0 / k.G
    A0[..., 9, 8], A0[..., 9, 4], A0[..., 9, 1], A0[..., 9, 5] = k.propeller, hv, gw, gv
    A1[..., 9, 8], A1[..., 9, 0], A1[..., 9, 4] = -k.J, -k.Mcg * k.c, k.Mcg * k.s
    if np.any(k.twist_flap != 0):  # coned: Sw' −= hw Φ, Tφ' += hw W
        A0[..., 3, 8], A0[..., 9, 0] = -k.twist_flap, k.twist_flap
    if n == 12:
        axial = np.where(k.A != 0, k.A, 1.0)
        e_t = k.Aet / axial
        # the tension centre: N enters the bending rows through m̃, and U' = N/A + e_t κ
        A0[..., 1, 11] = e_t * (k.s * c.Czz + k.c * c.Cyz)
        A0[..., 5, 11] = e_t * (k.s * c.Cyz + k.c * c.Cyy)
        for col in (2, 6, 11):  # U' = N/A + e_t (s W'' + c V''), W'' and V'' from their rows
            A0[..., 10, col] = e_t * (k.s * A0[..., 1, col] + k.c * A0[..., 5, col])
        A0[..., 10, 11] += 1.0 / axial
        A0[..., 11, 10] = k.axial_softening  # N' = ka U + kuw W + hu Φ − λ M U
        A1[..., 11, 10] = -c.M
        if np.any(k.axial_flap != 0) or np.any(k.twist_axial != 0):  # coned
            A0[..., 3, 10], A0[..., 11, 0] = -k.axial_flap, k.axial_flap  # Sw' −= kuw U
            A0[..., 9, 10], A0[..., 11, 8] = k.twist_axial, k.twist_axial  # Tφ' += hu U
    return A0, A1


def coupled_state_terms(c: Coefficients) -> tuple[tuple[FloatArray, str, str], ...]:
    """The bilinear terms of 2U for a coupled beam in the fields of its state (its moment form).

    The bending, axial and torsional energy in the forces of the state (the complementary form
    of :func:`stiffness_terms`' curvature terms, as ``bending="moment"`` gives for a bending
    beam)::

        m̃ᵀ B⁻¹ m̃ + N²/A + Tφ²/G,   m̃ = (Mw + e_t s N, Mv + e_t c N)

    and then :func:`stiffness_terms`' own terms in the values and slopes (tension, springs,
    propeller moment, the cg's centrifugal terms, axial softening), which are fields of the
    state.  Field names are keys of :data:`COUPLED_STATE_INDEX`.

    Examples
    --------
    >>> from pretwist.model.coupling import CoupledSection
    >>> beam = Beam.principal(B1=1.0, B2=4.0).with_coupling(
    ...     CoupledSection.of(torsion=0.5, flap_inertia=1e-4, edge_inertia=3e-4))
    >>> sorted({a for _, a, _ in coupled_state_terms(BeamOperator.of(beam).at(np.array([0.5])))})
    ['Mv', 'Mw', 'Tp']
    """
    k = c.coupled
    if k is None:
        raise ValueError("coupled_state_terms: the beam has no coupled section (use stiffness_terms)")
    terms: list[tuple[FloatArray, str, str]] = [
        (c.Czz, "Mw", "Mw"), (c.Cyz, "Mw", "Mv"), (c.Cyz, "Mv", "Mw"), (c.Cyy, "Mv", "Mv"), (1.0 / k.G, "Tp", "Tp"),
    ]  # fmt: skip
    if coupled_state_size(c) == 12:
        axial = np.where(k.A != 0, k.A, 1.0)
        e_t = k.Aet / axial
        mw_n, mv_n = e_t * (k.s * c.Czz + k.c * c.Cyz), e_t * (k.s * c.Cyz + k.c * c.Cyy)
        nn = e_t * (k.s * mw_n + k.c * mv_n) + 1.0 / axial
        terms += _symmetric(mw_n, "Mw", "N") + _symmetric(mv_n, "Mv", "N") + [(nn, "N", "N")]
    strains = {"W''", "V''", "P'", "U'"}
    for coefficient, a, b in stiffness_terms(c):
        if a not in strains and b not in strains:
            terms.append((coefficient, a, b))
    return tuple(terms)


def twist_slope_terms(k: CoupledCoefficients) -> tuple[FloatArray, FloatArray]:
    """gw, gv: the coefficients of the twist in Mw' = Sw + T W' + gw Φ and Mv' = Sv + T V' + gv Φ
    (:func:`coupled_state_matrix`): the offset cg's centrifugal terms η² M e_g r_c (c, −s) and,
    coned, the second moments' ``inertia_slope_W``, ``inertia_slope_V``."""
    gw, gv = k.spin_cg * k.radius * k.c, -k.spin_cg * k.radius * k.s
    if np.any(k.inertia_slope_W != 0) or np.any(k.inertia_slope_V != 0):  # coned: the second moments
        gw, gv = gw + k.inertia_slope_W, gv + k.inertia_slope_V
    return gw, gv


def moments(
    c: Coefficients, curvature_W: FloatArray, curvature_V: FloatArray, axial_strain: FloatArray | None = None
) -> tuple[FloatArray, FloatArray]:
    """Mw = Byy W'' + Byz V'' and Mv = Bzz V'' + Byz W'' (= −Mz, −My of A2, A4); for a coupled beam
    with an axial field (``axial_strain`` = U') and a tension-centre offset, the derivatives of its
    energy with respect to W'', V'': Mw − e_t s N, Mv − e_t c N with N = A (U' − e_t κ),
    κ = c V'' + s W'' (:func:`coupled_state_matrix`)."""
    mw, mv = c.Byy * curvature_W + c.Byz * curvature_V, c.Bzz * curvature_V + c.Byz * curvature_W
    k = c.coupled
    if k is None or axial_strain is None or not np.any(k.Aet != 0):
        return mw, mv
    offset = np.divide(k.Aet, k.A, out=np.zeros(np.broadcast(k.Aet, k.A).shape), where=k.A != 0)  # e_t
    force = k.A * axial_strain - k.Aet * (k.c * curvature_V + k.s * curvature_W)  # N
    return mw - offset * k.s * force, mv - offset * k.c * force


def shears(
    T: FloatArray, moment_slope_W: FloatArray, moment_slope_V: FloatArray, slope_W: FloatArray, slope_V: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Sw = Mw' − T W' and Sv = Mv' − T V': the end forces conjugate to W and V.

    Parameters
    ----------
    T
        The axial tension at the stations.
    moment_slope_W, moment_slope_V
        Mw', Mv'.
    slope_W, slope_V
        W', V'.

    Returns
    -------
    (Sw, Sv)
        Mw' − T W' and Mv' − T V'.

    Examples
    --------
    >>> shears(np.array([2.0]), np.array([1.0]), np.array([0.0]), np.array([0.5]), np.array([0.0]))
    (array([0.]), array([0.]))
    """
    return moment_slope_W - T * slope_W, moment_slope_V - T * slope_V
