"""p-version Galerkin discretisation of the free-vibration problem (38)–(40).

Each element [a, b] carries, per bending plane, the four Hermite cubics of its
end values and slopes, and bubbles bₙ (n = 2..p−2) whose second derivatives
are Legendre polynomials Pₙ(t): since Pₙ ⟂ {1, t} for n ≥ 2, the bubbles
vanish with their slopes at both ends, and for a uniform section their
bending stiffness matrix is diagonal.  The end values and slopes are global
degrees of freedom, so each spring βi of Eqs. (29)–(36) adds to one diagonal
entry (a stiff spring stays a componentwise-local perturbation) and each
rigid restraint removes one degree of freedom.

The weak form of (38) is the operator's (:mod:`pretwist.model.operator`)::

    K = ∫ [W'' V''] B [W'' V'']ᵀ + T (W'² + V'²) + kW W² + kV V² dξ + Σᵢ βᵢ qᵢ²
    M = ∫ M(ξ) (W² + V²) dξ

with qᵢ the boundary quantity i (W'(0), W(0), ...).  Its terms are taken from
:func:`~pretwist.model.operator.stiffness_terms` and :func:`~pretwist.model.operator.mass_terms`,
so a term added there enters here.  Integrals use Gauss–Legendre quadrature on
each element.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..model.beam import Beam
from ..model.ends import BOUNDARY_QUANTITIES, Ends
from ..model.operator import (
    BeamOperator,
    BodyCoupling,
    Coefficients,
    CoupledCoefficients,
    PointTerms,
    mass_terms,
    stiffness_terms,
)
from ..model.structure import Structure

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int_]
Matrix = Any  # a dense FloatArray or a scipy.sparse matrix (scipy ships no type stubs)


def legendre_table(t: FloatArray, degree: int) -> FloatArray:
    """P₀..P_degree at ``t``; shape (degree + 1, n)."""
    table = np.empty((degree + 1, t.size))
    table[0] = 1.0
    if degree >= 1:
        table[1] = t
    for n in range(1, degree):
        table[n + 1] = ((2 * n + 1) * t * table[n] - n * table[n - 1]) / (n + 1)
    return table


def local_basis(t: FloatArray, p: int, h: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Values, ξ-slopes and ξ-curvatures of the p + 1 local functions at ``t`` ∈ [−1, 1].

    Order: H(W(a)), H(W'(a)), H(W(b)), H(W'(b)), then bubbles n = 2..p−2,
    each scaled so that ∫ (bₙ'')² dξ = 1 on the element.  Shapes (p + 1, n).
    """
    j = 2.0 / h  # dt/dξ
    nb = p + 1
    val = np.empty((nb, t.size))
    d1 = np.empty_like(val)
    d2 = np.empty_like(val)
    half = 0.5 * h
    val[0] = (1 - t) ** 2 * (2 + t) / 4
    val[1] = half * (1 - t) ** 2 * (1 + t) / 4
    val[2] = (1 + t) ** 2 * (2 - t) / 4
    val[3] = half * (1 + t) ** 2 * (t - 1) / 4
    d1[0] = j * (3 * t**2 - 3) / 4
    d1[1] = (3 * t**2 - 2 * t - 1) / 4
    d1[2] = -d1[0]
    d1[3] = (3 * t**2 + 2 * t - 1) / 4
    d2[0] = j**2 * 1.5 * t
    d2[1] = j * (3 * t - 1) / 2
    d2[2] = -d2[0]
    d2[3] = j * (3 * t + 1) / 2
    if p >= 4:
        P = legendre_table(t, p)
        n = np.arange(2, p - 1)[:, None]
        scale = np.sqrt((2 * n + 1) / h)  # ∫(scale·Pₙ)² dξ = scale² h/(2n+1) = 1
        # ∫∫Pₙ = [(P_{n+2} − Pₙ)/(2n+3) − (Pₙ − P_{n−2})/(2n−1)]/(2n+1), ∫Pₙ = (P_{n+1} − P_{n−1})/(2n+1)
        pn, pp1, pm1, pp2, pm2 = P[2 : p - 1], P[3:p], P[1 : p - 2], P[4 : p + 1], P[0 : p - 3]
        val[4:] = scale / j**2 * ((pp2 - pn) / (2 * n + 3) - (pn - pm2) / (2 * n - 1)) / (2 * n + 1)
        d1[4:] = scale / j * (pp1 - pm1) / (2 * n + 1)
        d2[4:] = scale * pn
    return val, d1, d2


def lobatto_basis(t: FloatArray, p: int, h: float) -> tuple[FloatArray, FloatArray]:
    """Values and ξ-slopes of the p + 1 local C⁰ functions (twist Φ, axial U) at ``t`` ∈ [−1, 1].

    Order: the hats of the left and right nodes, then the integrated-Legendre (Lobatto) bubbles
    of degrees k = 2..p, ∫ Pₖ₋₁ dt, which vanish at both ends; each scaled so that
    ∫ (bₖ')² dξ = 1 on the element (their stiffness under a uniform G is the identity).
    Truncating the degree keeps the first slots: the models of lower degree are nested, as
    the bending family's.  Shapes (p + 1, n).
    """
    j = 2.0 / h
    val = np.empty((p + 1, t.size))
    d1 = np.empty_like(val)
    val[0], val[1] = (1 - t) / 2, (1 + t) / 2
    d1[0], d1[1] = -j / 2, j / 2
    if p >= 2:
        P = legendre_table(t, p)
        k = np.arange(2, p + 1)[:, None]
        # ∫₋₁ᵗ Pₖ₋₁ = (Pₖ − Pₖ₋₂)/(2k − 1); ∫ (d/dξ)² dξ = j ∫ P²ₖ₋₁ dt = 2j/(2k − 1)
        scale = np.sqrt((2 * k - 1) / (2 * j))
        val[2:] = scale * (P[2 : p + 1] - P[0 : p - 1]) / (2 * k - 1)
        d1[2:] = scale * j * P[1:p]
    return val, d1


@lru_cache(maxsize=64)
def _gauss(q: int) -> tuple[FloatArray, FloatArray]:
    t, w = np.polynomial.legendre.leggauss(q)
    return t, w


@dataclass(frozen=True)
class Discretisation:
    """Elements, polynomial degree and the global numbering of degrees of freedom.

    Global order: for the z plane the nodal (W, W') pairs of nodes 0..n_el, then
    the bubbles element by element; then the same for the y plane.  A coupled beam's
    fields follow (``twist``: Φ, then ``axial``: U), each C⁰ (:func:`lobatto_basis`): the
    values at nodes 0..n_el, then the bubbles element by element.  The families are indexed
    as "planes" 0 (W), 1 (V), 2 (Φ), 3 (U).
    """

    edges: FloatArray
    p: int
    #: whether the twist Φ and the axial U are discretised (a coupled beam, :meth:`of`)
    twist: bool = False
    axial: bool = False

    @staticmethod
    def of(beam: Beam, edges: FloatArray, p: int) -> Discretisation:
        """The discretisation of ``beam``'s fields: bending, and Φ (and U) when it is coupled."""
        coupled = beam.coupled
        return Discretisation(edges, p, coupled is not None, coupled is not None and coupled.has_axial)

    @property
    def elements(self) -> int:
        return self.edges.size - 1

    @property
    def per_plane(self) -> int:
        return 2 * (self.elements + 1) + self.elements * (self.p - 3)

    @property
    def per_field(self) -> int:
        """The dofs of one C⁰ field (Φ or U): node values and p − 1 bubbles per element."""
        return self.elements * self.p + 1

    @property
    def planes(self) -> tuple[int, ...]:
        """The field families present: 0 (W), 1 (V), then 2 (Φ) and 3 (U) for a coupled beam."""
        return (0, 1) + ((2,) if self.twist else ()) + ((3,) if self.axial else ())

    @property
    def size(self) -> int:
        return 2 * self.per_plane + (self.per_field if self.twist else 0) + (self.per_field if self.axial else 0)

    def offset(self, plane: int) -> int:
        """The first global index of a field family."""
        if plane < 2:
            return plane * self.per_plane
        if plane == 3 and not self.axial or plane == 2 and not self.twist:
            raise ValueError(f"this discretisation has no field family {plane}")
        return 2 * self.per_plane + (self.per_field if plane == 3 and self.twist else 0)

    def element_dofs(self, plane: int) -> IntArray:
        """Global indices of each element's p + 1 local functions; shape (n_el, p + 1)."""
        if plane < 2:
            return _element_dofs(self.elements, self.p, plane)
        return _c0_element_dofs(self.elements, self.p, self.offset(plane))

    def boundary_dofs(self) -> IntArray:
        """Global index of each boundary quantity i = 1..8 (W'(0), W(0), V'(0), V(0), ...)."""
        node = (0, self.elements)  # the end nodes; each node holds (value, slope) of its plane
        return np.array(
            [q.plane.index * self.per_plane + 2 * node[q.end] + q.kind.derivative for q in BOUNDARY_QUANTITIES]
        )

    def extension_dofs(self) -> IntArray:
        """Global index of Φ(0), U(0), Φ(1), U(1) (the quantities of
        :attr:`Structure.extension_terms <pretwist.model.structure.Structure.extension_terms>`),
        −1 for a field the model does not have; (4,)."""
        out = np.full(4, -1)
        for k, (plane, node) in enumerate(((2, 0), (3, 0), (2, self.elements), (3, self.elements))):
            if plane in self.planes:
                out[k] = self.offset(plane) + node
        return out


@lru_cache(maxsize=128)
def _element_dofs(elements: int, p: int, plane: int) -> IntArray:
    per_plane = 2 * (elements + 1) + elements * (p - 3)
    e = np.arange(elements)
    offset = plane * per_plane
    nodal = np.stack([2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3], axis=1)
    first_bubble = 2 * (elements + 1)
    bubbles = first_bubble + e[:, None] * (p - 3) + np.arange(p - 3)[None, :]
    dofs = offset + np.concatenate([nodal, bubbles], axis=1)
    dofs.flags.writeable = False
    return dofs


@lru_cache(maxsize=128)
def _c0_element_dofs(elements: int, p: int, offset: int) -> IntArray:
    e = np.arange(elements)
    nodal = np.stack([e, e + 1], axis=1)
    bubbles = (elements + 1) + e[:, None] * (p - 1) + np.arange(p - 1)[None, :]
    dofs = offset + np.concatenate([nodal, bubbles], axis=1)
    dofs.flags.writeable = False
    return dofs


def _scaling_powers(p: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Powers of the element length h that scale :func:`local_basis` at h = 1 to any h.

    Values: H(W) ∝ 1, H(W') ∝ h, bubbles ∝ h^1.5; slopes one power lower, curvatures two.
    """
    val = np.array([0.0, 1.0, 0.0, 1.0] + [1.5] * (p - 3))
    return val, val - 1.0, val - 2.0


@dataclass(frozen=True)
class ElementGroup:
    """Elements that share one quadrature rule in the local coordinate t.

    ``elements`` (n_e,), the quadrature ``points`` ξ and ``weights`` (n_e, q) (Gauss
    weights times the Jacobian), the operator's ``coefficients`` (n_e, q), and the local
    functions there: ``val``, ``d1`` and ``d2`` (n_e, p + 1, q), values, ξ-slopes and
    ξ-curvatures.
    """

    elements: IntArray
    points: FloatArray
    weights: FloatArray
    coefficients: Coefficients
    val: FloatArray
    d1: FloatArray
    d2: FloatArray
    #: the global dofs of the local functions per plane, (n_e, slots), when they are not
    #: ``disc.element_dofs(plane)[elements]`` (a sampling with relative nodes, :func:`node_anchors`;
    #: bending planes only: Φ and U keep nodal dofs)
    dofs: tuple[IntArray, IntArray] | None = None
    #: the C⁰ local functions of Φ and U (:func:`lobatto_basis`), values and ξ-slopes
    #: (n_e, p + 1, q), for a coupled beam
    cval: FloatArray | None = None
    cd1: FloatArray | None = None

    def element_dofs(self, disc: Discretisation, plane: int) -> IntArray:
        """The global index of each local function of each element of the group, (n_e, slots)."""
        if self.dofs is None or plane >= len(self.dofs):
            return disc.element_dofs(plane)[self.elements]
        return self.dofs[plane]

    def basis(self, field: str) -> tuple[int, FloatArray]:
        """The family (0: W, 1: V, 2: Φ, 3: U) and local functions of an operator field (``"W''"``, ...)."""
        order = field.count("'")
        if field[0] in "WV":
            return (0 if field[0] == "W" else 1), (self.val, self.d1, self.d2)[order]
        if field[0] in "PU" and order <= 1:
            if self.cval is None or self.cd1 is None:
                raise ValueError(f"this sampling has no field {field!r}: a bending-only discretisation")
            return (2 if field[0] == "P" else 3), (self.cval, self.cd1)[order]
        raise ValueError(f"the Galerkin basis has no field {field!r}")

    def slots(self, plane: int) -> int:
        """How many local functions each element has in a field family."""
        return int((self.val if plane < 2 else self.cval).shape[1])  # type: ignore[union-attr]


@dataclass(frozen=True)
class SampledBeam:
    """The section and the local basis at the quadrature points of every element.

    One evaluation of the laws (vectorised over all elements) serves assembly and
    every Rayleigh–Ritz step.  An element that contains breakpoints of the laws
    (table stations merged into it, see :func:`element_edges`) is integrated by
    Gauss rules on each piece between them, so a kink inside it costs no
    accuracy; such elements form groups of their own.
    """

    disc: Discretisation
    groups: tuple[ElementGroup, ...]
    #: point stiffness and mass on the boundary quantities i = 1..8 (end masses, their spin softening)
    end_stiffness: FloatArray = field(default_factory=lambda: np.zeros(8))
    end_mass: FloatArray = field(default_factory=lambda: np.zeros(8))
    #: with ``relative``: each node's anchor node and its dofs' scales (see :func:`node_anchors`)
    anchor: IntArray | None = None
    node_scale: FloatArray | None = None
    #: the ends the model is solved with: their springs join the end terms (:meth:`point_terms`)
    ends: Ends | None = None
    #: a coupled beam's point terms on (Φ(0), U(0), Φ(1), U(1)) (:attr:`Structure.extension_terms`)
    extension: PointTerms | None = None
    #: the end bodies' off-diagonal terms (:attr:`Structure.body_coupling`) and the global dofs of
    #: the end quantities they are on (:attr:`Structure.end_quantities`)
    coupling: BodyCoupling | None = None
    coupling_dofs: IntArray | None = None

    @classmethod
    def of(cls, structure: Structure, disc: Discretisation, *, relative: bool = False) -> SampledBeam:
        """The sampling of the structure's beam, with its ends, on ``disc``.  With ``relative``
        the nodes of clusters of short elements carry dofs relative to an anchor node
        (:func:`node_anchors`): the coefficient vectors are then in that basis, and
        :meth:`to_nodal` turns them into nodal ones."""
        beam = structure.beam
        q = disc.p + _EXTRA_POINTS
        t, w = _gauss(q)
        edges = disc.edges
        a, h = edges[:-1], np.diff(edges)
        breaks = np.array(beam.breakpoints, dtype=float)
        # the breakpoints strictly inside each element (merged stations)
        first = np.searchsorted(breaks, a + 1e-14, side="right")
        last = np.searchsorted(breaks, edges[1:] - 1e-14, side="left")
        pieces = np.maximum(last - first, 0) + 1
        val_pow, d1_pow, d2_pow = _scaling_powers(disc.p)
        if disc.twist != beam.is_coupled or disc.axial != (beam.coupled is not None and beam.coupled.has_axial):
            raise ValueError("the discretisation's fields are not the beam's: Discretisation.of(beam, edges, p)")
        c0_pow = np.array([0.0, 0.0] + [0.5] * (disc.p - 1))
        operator = BeamOperator.of(beam)
        anchor, scale = node_anchors(edges) if relative else (None, None)
        groups = []
        for count in np.unique(pieces):
            elements = np.nonzero(pieces == count)[0]
            if count == 1:
                local_t = np.broadcast_to(t, (elements.size, q))
                local_w = np.broadcast_to(w, (elements.size, q))
            else:  # Gauss rules on the pieces between the inner breakpoints
                # each element of the group has count − 1 inner breakpoints, from its first on
                inner = breaks[first[elements][:, None] + np.arange(count - 1)]
                local = 2.0 * (inner - a[elements][:, None]) / h[elements][:, None] - 1.0
                ends = np.ones((elements.size, 1))
                cuts = np.concatenate([-ends, local, ends], axis=1)
                left, width = cuts[:, :-1, None], np.diff(cuts, axis=1)[:, :, None]
                local_t = (left + 0.5 * width * (t + 1)).reshape(elements.size, -1)
                local_w = (0.5 * width * w).reshape(elements.size, -1)
            he = h[elements][:, None]
            x = a[elements][:, None] + 0.5 * he * (local_t + 1)
            ref_val, ref_d1, ref_d2 = local_basis(local_t.ravel(), disc.p, 1.0)
            shape = (disc.p + 1, elements.size, local_t.shape[1])
            val = ref_val.reshape(shape).transpose(1, 0, 2) * (he**val_pow)[:, :, None]
            d1 = ref_d1.reshape(shape).transpose(1, 0, 2) * (he**d1_pow)[:, :, None]
            d2 = ref_d2.reshape(shape).transpose(1, 0, 2) * (he**d2_pow)[:, :, None]
            dofs = None
            if anchor is not None and scale is not None and np.any(anchor != np.arange(anchor.size)):
                val, d1, d2, dofs = _relative_slots(disc, elements, anchor, scale, x, val, d1, d2)
            cval = cd1 = None
            if disc.twist:
                ref_cval, ref_cd1 = lobatto_basis(local_t.ravel(), disc.p, 1.0)
                cval = ref_cval.reshape(shape).transpose(1, 0, 2) * (he**c0_pow)[:, :, None]
                cd1 = ref_cd1.reshape(shape).transpose(1, 0, 2) * (he ** (c0_pow - 1.0))[:, :, None]
            groups.append(
                ElementGroup(
                    elements=elements,
                    points=x,
                    weights=0.5 * he * local_w,
                    coefficients=operator.at(x),
                    val=val,
                    d1=d1,
                    d2=d2,
                    dofs=dofs,
                    cval=cval,
                    cd1=cd1,
                )
            )
        terms = structure.point_terms
        extension = structure.extension_terms
        coupling = structure.body_coupling
        at = None
        if coupling is not None:
            at = np.concatenate([disc.boundary_dofs(), disc.extension_dofs()])[structure.end_quantities]
        return cls(
            disc, tuple(groups), terms.stiffness, terms.mass, anchor, scale, structure.ends, extension, coupling, at
        )

    def point_terms(self) -> PointTerms:
        """The boundary terms of this model: its end bodies' terms with the springs of its ends."""
        if self.ends is None:
            raise ValueError("a sampling without ends has no boundary terms: SampledBeam.of(structure, disc)")
        return PointTerms.of(self.ends, self.end_stiffness, self.end_mass)

    @property
    def is_relative(self) -> bool:
        return self.anchor is not None and bool(np.any(self.anchor != np.arange(self.anchor.size)))

    def to_nodal(self, full: FloatArray) -> FloatArray:
        """Coefficient rows (n, size) of this sampling's basis as nodal ones (values and slopes
        at every node): W_k = W_A + (ξ_k − ξ_A) W'_A + s₀ δ₀, W'_k = W'_A + s₁ δ₁."""
        if self.anchor is None or self.node_scale is None or not self.is_relative:
            return full
        anchor, scale, x = self.anchor, self.node_scale, self.disc.edges
        k = np.nonzero(anchor != np.arange(anchor.size))[0]
        a = anchor[k]
        out = full.copy()
        for offset in (0, self.disc.per_plane):
            w, s = offset + 2 * a, offset + 2 * a + 1
            out[:, offset + 2 * k] = full[:, w] + (x[k] - x[a]) * full[:, s] + scale[k, 0] * full[:, offset + 2 * k]
            out[:, offset + 2 * k + 1] = full[:, s] + scale[k, 1] * full[:, offset + 2 * k + 1]
        return out

    def softening(self) -> float:
        """c ≥ 0 with K + c M ⪰ (bending, tension and springs) on this model: the largest −k/M
        at the quadrature points and −(end stiffness)/(end mass) at the ends (the spin softening,
        η² for a rotor).  The assembled K + (σ + c) M is then positive definite for any σ > 0:
        the negative terms of K are sums of w (k + c M) W² ≥ 0 with the same weights as M."""
        c = 0.0
        for g in self.groups:
            for k in (g.coefficients.kW, g.coefficients.kV):
                c = max(c, float(np.max(-k / g.coefficients.M, initial=0.0)))
            coupled = g.coefficients.coupled
            if coupled is not None:  # the axial spin softening and a negative propeller moment
                c = max(c, float(np.max(-coupled.axial_softening / g.coefficients.M, initial=0.0)))
                c = max(c, float(np.max(-coupled.propeller / coupled.J, initial=0.0)))
        held = self.end_mass > 0
        c = max(c, float(np.max(-self.end_stiffness[held] / self.end_mass[held], initial=0.0)))
        if self.extension is not None:
            moving = self.extension.mass > 0
            c = max(c, float(np.max(-self.extension.stiffness[moving] / self.extension.mass[moving], initial=0.0)))
        return c

    def coupled_point_dofs(self) -> tuple[FloatArray, FloatArray, IntArray] | None:
        """The end bodies' off-diagonal stiffness and mass with the global dofs they are on, or None."""
        if self.coupling is None or self.coupling_dofs is None:
            return None
        return self.coupling.stiffness, self.coupling.mass, self.coupling_dofs

    def blended(self, other: SampledBeam, fraction: float) -> SampledBeam:
        """The sampling whose coefficients are (1 − f)·``self`` + f·``other`` on the same discretisation.

        A rotating beam's operator is affine in η² (the centrifugal tension and the spin
        softening scale with it, nothing else moves), so the samplings at η = 0 and at the
        top speed give every speed of a Campbell diagram exactly, without the laws.
        """

        def mix(a: FloatArray, b: FloatArray) -> FloatArray:
            return np.asarray(a + fraction * (b - a), dtype=float)

        def coefficients(a: Coefficients, b: Coefficients) -> Coefficients:
            coupled = None
            if a.coupled is not None and b.coupled is not None:
                coupled = CoupledCoefficients(*(mix(x, y) for x, y in zip(a.coupled, b.coupled, strict=True)))
            mixed = {f: mix(getattr(a, f), getattr(b, f)) for f in a._fields if f != "coupled"}
            return a._replace(**mixed, coupled=coupled)

        groups = tuple(
            replace(g, coefficients=coefficients(g.coefficients, h.coefficients))
            for g, h in zip(self.groups, other.groups, strict=True)
        )
        extension = self.extension
        if extension is not None and other.extension is not None:
            extension = replace(
                extension,
                stiffness=mix(extension.stiffness, other.extension.stiffness),
                mass=mix(extension.mass, other.extension.mass),
            )
        coupling = self.coupling if self.coupling is not None else other.coupling
        if coupling is not None:  # a body's centrifugal terms vanish at rest: mix with zeros there
            zero = np.zeros_like(coupling.stiffness)
            a, b = (zero if c is None else c.stiffness for c in (self.coupling, other.coupling))
            coupling = BodyCoupling(mix(a, b), coupling.mass)
        return replace(
            self,
            groups=groups,
            end_stiffness=mix(self.end_stiffness, other.end_stiffness),
            end_mass=mix(self.end_mass, other.end_mass),
            extension=extension,
            coupling=coupling,
            coupling_dofs=self.coupling_dofs if self.coupling_dofs is not None else other.coupling_dofs,
        )


#: Gauss points per element beyond the degree p (more only adds round-off: see
#: benchmarks/DESIGN_MEASUREMENTS.md)
_EXTRA_POINTS = 12

#: Table stations closer than this (a fraction of the span) to the previous element edge are
#: merged into the element instead of ending one (a kink that close to an edge is below
#: round-off).  Every other station ends an element, however short: clusters of short
#: elements carry relative dofs (:func:`node_anchors`), which keep the model conditioned.
MIN_ELEMENT = 1e-12

#: An element shorter than this fraction of a neighbour is *short* (:func:`node_anchors`).
SHORT_RATIO = 1e-2
#: The most elements one anchor serves (its dofs widen the band by that many elements).
MAX_CLUSTER = 8


def node_anchors(edges: FloatArray) -> tuple[IntArray, FloatArray]:
    """Each node's anchor node and the scales (s₀, s₁) of its two dofs; shapes (n + 1,), (n + 1, 2).

    In the nodal Hermite basis an element of length h adds B·12/h³ (W_b − W_a − h W'_a)² to K:
    next to elements of O(1) that swamps the neighbours' stiffness at the shared nodes (at
    h = 1e-8, 1e24 against 1: K + σM is then numerically indefinite) and the curvature on it is
    a difference of values 1e16 times larger.  So each run of *short* elements (shorter than
    :data:`SHORT_RATIO` of a neighbour, at most :data:`MAX_CLUSTER` of them) has an anchor
    node A (its first node; the tip for a run that ends there, the boundary dofs stay nodal),
    and its other nodes k carry δ₀ = (W_k − W_A − (ξ_k − ξ_A) W'_A)/s₀ and δ₁ = (W'_k − W'_A)/s₁,
    with s₀ = h^1.5 and s₁ = h^0.5 for h the shortest element at k: every entry of K is then
    O(B) and no curvature is a difference of large numbers.  Anchors are absolute (anchor[A] = A).
    """
    h = np.diff(edges)
    n_el = h.size
    neighbour = np.maximum(np.concatenate([[0.0], h[:-1]]), np.concatenate([h[1:], [0.0]]))
    short = h < SHORT_RATIO * neighbour
    anchor = np.arange(n_el + 1)
    e = 0
    for start in np.nonzero(short)[0]:
        if start < e:  # inside the run already taken
            continue
        e = int(start)
        while e < n_el and short[e] and e - start < MAX_CLUSTER:
            e += 1
        anchor[start : e + 1] = n_el if e == n_el else start
        e += 1  # a run cut at MAX_CLUSTER leaves one short element between two anchors
    shortest = np.minimum(np.concatenate([[np.inf], h]), np.concatenate([h, [np.inf]]))
    scale = np.ones((n_el + 1, 2))
    relative = anchor != np.arange(n_el + 1)
    scale[relative, 0] = shortest[relative] ** 1.5
    scale[relative, 1] = shortest[relative] ** 0.5
    return anchor, scale


def _relative_slots(
    disc: Discretisation,
    elements: IntArray,
    anchor: IntArray,
    scale: FloatArray,
    x: FloatArray,
    val: FloatArray,
    d1: FloatArray,
    d2: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray, tuple[IntArray, IntArray]]:
    """The local functions of ``elements`` in the relative basis of :func:`node_anchors`.

    Slots 0..p are the nodal ones (H₀..H₃, scaled by the nodes' s) and the bubbles; slots
    p + 1, p + 2 carry the left node's anchor's (W_A, W'_A) and p + 3, p + 4 the right node's.
    Where both nodes hang on one anchor its functions are summed analytically (1 and ξ − ξ_A,
    whose curvature is exactly zero); unused slots are zero functions on the first dof.
    """
    p, edges = disc.p, disc.edges
    left, right = elements, elements + 1
    al, ar = anchor[left], anchor[right]
    slots = p + 5
    n_e, _, q = val.shape
    ext = [np.zeros((n_e, slots, q)) for _ in range(3)]
    for out, src in zip(ext, (val, d1, d2), strict=True):
        out[:, : p + 1] = src
    plain = [src[:, :4].copy() for src in (val, d1, d2)]  # H₀..H₃ unscaled
    own = np.stack([scale[left, 0], scale[left, 1], scale[right, 0], scale[right, 1]], axis=1)
    for out in ext:
        out[:, :4] *= own[:, :, None]
    a, b = edges[left][:, None], edges[right][:, None]

    def put(mask: NDArray[np.bool_], slot: int, v: FloatArray, s1: FloatArray, s2: FloatArray) -> None:
        for out, f in zip(ext, (v, s1, s2), strict=True):
            out[mask, slot] = f[mask]

    one, zero = np.ones_like(x), np.zeros_like(x)
    xa = edges[al][:, None]
    xb = edges[ar][:, None]
    r_on_l, l_on_r = ar == left, al == right
    shared = (al == ar) & (al != left) & (al != right)
    put(r_on_l, 0, one, zero, zero)  # W_l: H₀ + H₂ = 1
    put(r_on_l, 1, x - a, one, zero)  # W'_l: H₁ + h H₂ + H₃ = ξ − a
    put(l_on_r, 2, one, zero, zero)
    put(l_on_r, 3, x - b, one, zero)
    put(shared, p + 1, one, zero, zero)
    put(shared, p + 2, x - xa, one, zero)
    far_l = (al != left) & (al != right) & ~shared
    far_r = (ar != right) & (ar != left) & ~shared
    dl = (edges[left] - edges[al])[:, None]
    dr = (edges[right] - edges[ar])[:, None]
    put(far_l, p + 1, *(f[:, 0] for f in plain))
    put(far_l, p + 2, *(dl * f[:, 0] + f[:, 1] for f in plain))
    put(far_r, p + 3, *(f[:, 2] for f in plain))
    put(far_r, p + 4, *(dr * f[:, 2] + f[:, 3] for f in plain))
    del xb
    dofs = []
    for plane in (0, 1):
        base = disc.element_dofs(plane)[elements]
        offset = plane * disc.per_plane
        extra = np.repeat(base[:, :1], 4, axis=1)
        extra[shared | far_l, 0] = offset + 2 * al[shared | far_l]
        extra[shared | far_l, 1] = offset + 2 * al[shared | far_l] + 1
        extra[far_r, 2] = offset + 2 * ar[far_r]
        extra[far_r, 3] = offset + 2 * ar[far_r] + 1
        dofs.append(np.concatenate([base, extra], axis=1))
    return ext[0], ext[1], ext[2], (dofs[0], dofs[1])


#: Up to this many elements every breakpoint ends one.  A longer table (a smooth law sampled
#: at many stations) is merged into elements of at least 1/MAX_ELEMENTS of the span, whose
#: inner stations are integrated across: the round-off floor of the model grows with the
#: elements (6·n·ε, above 1e-11 from 7500 on), and a very long table on nodal elements makes K
#: numerically indefinite, while the merged model stays accurate and fast
#: (see benchmarks/DESIGN_MEASUREMENTS.md).
MAX_ELEMENTS = 1000


def element_edges(breakpoints: tuple[float, ...]) -> FloatArray:
    """Element edges at the breakpoints, skipping any closer than :data:`MIN_ELEMENT` (for more
    than :data:`MAX_ELEMENTS` breakpoints, 1/MAX_ELEMENTS) to the last edge kept and to ξ = 1;
    :class:`SampledBeam` integrates across the skipped ones.  Linear in the breakpoints."""
    gap = MIN_ELEMENT if len(breakpoints) < MAX_ELEMENTS else 1.0 / MAX_ELEMENTS
    kept = [0.0]
    for x in breakpoints:
        if x - kept[-1] >= gap and 1.0 - x >= gap:
            kept.append(float(x))
    kept.append(1.0)
    return np.array(kept)


#: Above this many elements the matrices are assembled sparse (CSC) and solved by Lanczos on
#: their banded Cholesky factor (:func:`~pretwist.solvers._galerkin_modes._banded_pencil`); below
#: it dense LAPACK is faster (see benchmarks/DESIGN_MEASUREMENTS.md).
SPARSE_ELEMENTS = 8


def span_key(disc: Discretisation) -> FloatArray:
    """A position along the span for every dof (nodes at even keys, bubbles between)."""
    key = np.zeros(disc.size)
    e = np.arange(disc.elements)[:, None]
    for plane in (0, 1):
        dofs = disc.element_dofs(plane)
        key[dofs[:, :2]] = 2 * e
        key[dofs[:, 2:4]] = 2 * e + 2
        key[dofs[:, 4:]] = 2 * e + 1
    for plane in disc.planes[2:]:
        dofs = disc.element_dofs(plane)
        key[dofs[:, :1]] = 2 * e
        key[dofs[:, 1:2]] = 2 * e + 2
        key[dofs[:, 2:]] = 2 * e + 1
    return key


def _element_blocks(group: ElementGroup, planes: tuple[int, ...] = (0, 1)) -> tuple[FloatArray, FloatArray]:
    """Stiffness and mass matrices of every element of ``group``, the field families ``planes``
    (W, V, then Φ, U) in blocks of their local functions; (n_e, n, n) for n the slots of all
    families, summed over the operator's terms (any two fields, of any families)."""
    n_e = group.val.shape[0]
    sizes = [group.slots(plane) for plane in planes]
    start = dict(zip(planes, np.concatenate([[0], np.cumsum(sizes)[:-1]]).tolist(), strict=True))
    width = dict(zip(planes, sizes, strict=True))
    total = int(sum(sizes))

    def blocks(terms: tuple[tuple[FloatArray, str, str], ...]) -> FloatArray:
        out = np.zeros((n_e, total, total))
        for coefficient, a, b in terms:
            (pa, fa), (pb, fb) = group.basis(a), group.basis(b)
            ra, rb = slice(start[pa], start[pa] + width[pa]), slice(start[pb], start[pb] + width[pb])
            out[:, ra, rb] += (fa * (group.weights * coefficient)[:, None, :]) @ fb.transpose(0, 2, 1)
        return out

    c = group.coefficients
    return blocks(stiffness_terms(c)), blocks(mass_terms(c))


def assemble(sampled: SampledBeam) -> tuple[Matrix, Matrix, IntArray]:
    """Stiffness and mass matrices restricted to the unconstrained degrees of freedom.

    Returns ``(K, M, free)`` with ``free`` the kept global indices.  The
    matrices are dense arrays for up to :data:`SPARSE_ELEMENTS` elements and
    :class:`scipy.sparse.csc_matrix` beyond: each element couples only its own
    p + 1 functions per plane, so K and M are block-banded, and their storage
    and assembly grow linearly with the number of elements.  The element
    matrices are formed for all elements at once.
    """
    disc = sampled.disc
    n = disc.size
    boundary = disc.boundary_dofs()
    keep = np.ones(n, dtype=bool)
    terms = sampled.point_terms()
    keep[boundary[terms.held]] = False
    extension, ext_dofs = sampled.extension, disc.extension_dofs()
    if extension is not None:
        keep[ext_dofs[extension.held & (ext_dofs >= 0)]] = False
    free = np.nonzero(keep)[0]
    sparse = disc.elements > SPARSE_ELEMENTS
    if sparse:
        # the kept dofs in order along the span: K and M are then banded, so every factor (the
        # eigensolver's banded Cholesky, the Sturm count's LU) has no fill beyond the band
        free = free[np.argsort(span_key(disc)[free], kind="stable")]
    position = np.full(n, -1)
    position[free] = np.arange(free.size)
    blocks = []
    for group in sampled.groups:
        block_k, block_m = _element_blocks(group, disc.planes)
        index = np.concatenate([group.element_dofs(disc, plane) for plane in disc.planes], axis=1)
        blocks.append((group.elements, position[index], block_k, block_m))
    # the end springs, and the end masses with their spin softening, on the boundary quantities
    stiffness = terms.total_stiffness
    moving = np.flatnonzero(~terms.held)
    springs = [(int(position[boundary[i]]), float(stiffness[i]), float(terms.mass[i])) for i in moving]
    if extension is not None:  # and the springs and end bodies on Φ and U
        ext_stiffness = extension.total_stiffness
        springs += [
            (int(position[ext_dofs[i]]), float(ext_stiffness[i]), float(extension.mass[i]))
            for i in np.flatnonzero(~extension.held & (ext_dofs >= 0))
        ]
    coupled = sampled.coupled_point_dofs()
    if coupled is not None:  # and the end bodies' off-diagonal terms (offsets, products of inertia)
        body_k, body_m, at_body = coupled
        rows, cols = np.nonzero((body_k != 0) | (body_m != 0))
        springs_off = [
            (int(position[at_body[i]]), int(position[at_body[j]]), float(body_k[i, j]), float(body_m[i, j]))
            for i, j in zip(rows, cols, strict=True)
            if position[at_body[i]] >= 0 and position[at_body[j]] >= 0
        ]
    else:
        springs_off = []
    entries = [(at_spring, at_spring, beta, point_mass) for at_spring, beta, point_mass in springs] + springs_off
    if sparse:
        return (*_banded_csc(blocks, entries, free.size), free)
    K = np.zeros((free.size, free.size))
    M = np.zeros((free.size, free.size))
    for _, at, block_k, block_m in blocks:
        r = np.broadcast_to(at[:, :, None], block_k.shape)
        c = np.broadcast_to(at[:, None, :], block_k.shape)
        kept = (r >= 0) & (c >= 0)
        np.add.at(K, (r[kept], c[kept]), block_k[kept])
        np.add.at(M, (r[kept], c[kept]), block_m[kept])
    for row, col, beta, point_mass in entries:
        K[row, col] += beta
        M[row, col] += point_mass
    return K, M, free


def _banded_csc(
    blocks: list[tuple[IntArray, IntArray, FloatArray, FloatArray]],
    springs: list[tuple[int, int, float, float]],
    size: int,
) -> tuple[Matrix, Matrix]:
    """K and M as CSC matrices of one sparsity pattern, summed into band storage first.

    In span order every element's entries lie within a band; one ``bincount``
    over (column, row − column) sums the elements' shared entries column by column,
    and the band's nonzero entries (of K or M) are the CSC arrays as they lie:
    faster than a COO build whose duplicates CSC conversion sums (see
    benchmarks/DESIGN_MEASUREMENTS.md), and K − λM keeps the pattern.  Entries of
    constrained dofs go to a dummy column that is dropped.
    """
    import scipy.sparse

    width = 0
    for _, at, _, _ in blocks:
        valid = at >= 0
        spread = np.where(valid, at, -1).max(axis=1) - np.where(valid, at, size).min(axis=1)
        width = max(width, int(np.max(spread, initial=0)))
    diagonals = 2 * width + 1  # a column's entries: rows j − width .. j + width
    dummy = size * diagonals  # the first entry of the dummy column
    flat, k_values, m_values = [], [], []
    for _, at, block_k, block_m in blocks:
        r, c = at[:, :, None], at[:, None, :]
        valid = (r >= 0) & (c >= 0)
        flat.append(np.where(valid, c * diagonals + (r - c + width), dummy).ravel())
        k_values.append(block_k.ravel())
        m_values.append(block_m.ravel())
    for row, col, beta, point_mass in springs:  # the point terms (row, column, k, m)
        if row >= 0 and col >= 0:
            flat.append(np.array([col * diagonals + (row - col + width)]))
            k_values.append(np.array([beta]))
            m_values.append(np.array([point_mass]))
    index = np.concatenate(flat)
    length = (size + 1) * diagonals
    K = np.bincount(index, np.concatenate(k_values), minlength=length)[:dummy].reshape(size, diagonals)
    M = np.bincount(index, np.concatenate(m_values), minlength=length)[:dummy].reshape(size, diagonals)
    # K[j, d] = A[j − width + d, j]: in each column the rows ascend with d, as CSC keeps them
    kept = (K != 0) | (M != 0)
    columns, offsets = np.nonzero(kept)
    rows = (columns + offsets - width).astype(np.int32)
    pointers = np.zeros(size + 1, dtype=np.int32)
    np.cumsum(np.count_nonzero(kept, axis=1), out=pointers[1:])
    Ks = scipy.sparse.csc_matrix((K[kept], rows, pointers), shape=(size, size))
    Ms = scipy.sparse.csc_matrix((M[kept], rows.copy(), pointers.copy()), shape=(size, size))
    Ks.has_sorted_indices = Ms.has_sorted_indices = True
    return Ks, Ms


def _summed_grams(
    fields: dict[str, FloatArray], weights: FloatArray, terms: tuple[tuple[FloatArray, str, str], ...]
) -> FloatArray:
    """Σ over the terms (c, a, b) of Σₑ Σ_q a[e, i, q] w[e, q] c[e, q] b[e, j, q], for the fields
    (n_e, n, q) at the points: the terms that share a left field a are weighted and summed at the
    points first, so one product per field a serves them all."""
    summed: dict[str, FloatArray] = {}
    for coefficient, a, b in terms:
        weighted = fields[b] * (weights * coefficient)[:, None, :]
        summed[a] = summed[a] + weighted if a in summed else weighted
    n = next(iter(fields.values())).shape[1]
    out = np.zeros((n, n))
    for a, right in summed.items():
        out += fields[a].transpose(1, 0, 2).reshape(n, -1) @ right.transpose(1, 0, 2).reshape(n, -1).T
    return out


def projected_matrices(sampled: SampledBeam, vectors: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Xᵀ K X and Xᵀ M X for the rows X of ``vectors`` (n, size), with energies summed by quadrature.

    The projected stiffness (G X)ᵀ B (G X) + … + Σ β qqᵀ is summed from the
    fields G X (curvatures, slopes, values) at the quadrature points instead of forming Xᵀ K X with the
    rounded matrix K.  That avoids the ε‖K‖ absolute floor: a near-rigid mode of
    soft springs keeps full relative accuracy (its exact spring energy
    dominates an O(β²) bending energy).  Shapes (n, n).
    """
    disc = sampled.disc
    n = vectors.shape[0]
    stiffness = np.zeros((n, n))
    mass = np.zeros((n, n))
    for group in sampled.groups:
        # element coefficients (n_e, n, slots) times the basis (n_e, slots, q): fields at the points
        coefficients = {plane: vectors[:, group.element_dofs(disc, plane)].transpose(1, 0, 2) for plane in disc.planes}
        c, w = group.coefficients, group.weights
        strain, kinetic = stiffness_terms(c), mass_terms(c)
        fields = {}
        for name in {name for _, a, b in (*strain, *kinetic) for name in (a, b)}:
            plane, basis = group.basis(name)
            fields[name] = coefficients[plane] @ basis
        stiffness += _summed_grams(fields, w, strain)
        mass += _summed_grams(fields, w, kinetic)
    # the point terms on the boundary quantities: springs, end bodies (their Σ qᵢ² terms, Eq. 44)
    terms, q = sampled.point_terms(), vectors[:, disc.boundary_dofs()]
    stiffness, mass = stiffness + terms.strain(q, q), mass + terms.kinetic(q, q)
    if sampled.extension is not None:  # and on Φ, U at the ends (a missing field is zero)
        at = disc.extension_dofs()
        qe = np.where(at >= 0, vectors[:, np.maximum(at, 0)], 0.0)
        stiffness = stiffness + sampled.extension.strain(qe, qe)
        mass = mass + sampled.extension.kinetic(qe, qe)
    if sampled.coupling is not None and sampled.coupling_dofs is not None:  # and the bodies' coupling
        qc = vectors[:, sampled.coupling_dofs]
        stiffness = stiffness + sampled.coupling.strain(qc, qc)
        mass = mass + sampled.coupling.kinetic(qc, qc)
    return stiffness, mass
