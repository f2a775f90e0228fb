"""p-version Galerkin discretisation of the free-vibration problem (38)–(40).

Each element [a, b] carries, per bending plane, the four Hermite cubics of its
end values and slopes, and bubbles bₙ (n = 2..p−2) whose second derivatives
are Legendre polynomials Pₙ(t): since Pₙ ⟂ {1, t} for n ≥ 2, the bubbles
vanish with their slopes at both ends, and for a uniform section their
bending stiffness matrix is diagonal.  The end values and slopes are global
degrees of freedom, so each spring βi of Eqs. (29)–(36) adds to one diagonal
entry (a stiff spring stays a componentwise-local perturbation) and each
rigid restraint removes one degree of freedom.

The weak form of (38) is::

    K = ∫ [W'' V''] [[Byy, Byz], [Byz, Bzz]] [W'' V'']ᵀ dξ + Σᵢ βᵢ qᵢ²
    M = ∫ M(ξ) (W² + V²) dξ

with qᵢ the boundary quantity i (W'(0), W(0), ...).  Integrals use
Gauss–Legendre quadrature on each element.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .beam import Beam, Section
from .ends import Ends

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


@lru_cache(maxsize=64)
def _gauss(q: int) -> tuple[FloatArray, FloatArray]:
    t, w = np.polynomial.legendre.leggauss(q)
    return t, w


@lru_cache(maxsize=256)
def _quadrature_basis(p: int, q: int, h: float) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Gauss nodes and weights with the local basis there (beam-independent, so cached)."""
    t, w = _gauss(q)
    val, d1, d2 = local_basis(t, p, h)
    for array in (t, w, val, d1, d2):
        array.flags.writeable = False
    return t, w, val, d2


@dataclass(frozen=True)
class Discretisation:
    """Elements, polynomial degree and the global numbering of degrees of freedom.

    Global order: for the z plane the nodal (W, W') pairs of nodes 0..n_el, then
    the bubbles element by element; then the same for the y plane.
    """

    edges: FloatArray
    p: int

    @property
    def elements(self) -> int:
        return self.edges.size - 1

    @property
    def per_plane(self) -> int:
        return 2 * (self.elements + 1) + self.elements * (self.p - 3)

    @property
    def size(self) -> int:
        return 2 * self.per_plane

    def element_dofs(self, plane: int) -> IntArray:
        """Global indices of each element's p + 1 local functions; shape (n_el, p + 1)."""
        return _element_dofs(self.elements, self.p, plane)

    def boundary_dofs(self) -> IntArray:
        """Global index of each boundary quantity i = 1..8 (W'(0), W(0), V'(0), V(0), ...)."""
        last = 2 * self.elements
        z, y = 0, self.per_plane
        return np.array([z + 1, z + 0, y + 1, y + 0, z + last + 1, z + last, y + last + 1, y + last])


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


@lru_cache(maxsize=64)
def grid_basis(p: int, h: float, t: tuple[float, ...]) -> tuple[FloatArray, FloatArray, FloatArray]:
    """:func:`local_basis` at a fixed set of local points, cached (for fixed output grids)."""
    arrays = local_basis(np.array(t), p, h)
    for a in arrays:
        a.flags.writeable = False
    return arrays


@dataclass(frozen=True)
class SampledBeam:
    """The section at the quadrature points of every element of a discretisation.

    ``weights[e]`` are the quadrature weights times the Jacobian, ``section[e]``
    the Section there; one evaluation of the laws serves assembly and every
    Rayleigh–Ritz step.  An element that contains breakpoints of the laws (table
    stations merged into it, see :func:`element_edges`) is integrated by Gauss
    rules on each piece between them, so a kink inside it costs no accuracy;
    its basis at those points is kept in ``composite``.
    """

    disc: Discretisation
    weights: tuple[FloatArray, ...]
    section: tuple[Section, ...]
    composite: tuple[tuple[int, FloatArray, FloatArray], ...] = ()

    @classmethod
    def of(cls, beam: Beam, disc: Discretisation) -> SampledBeam:
        q = disc.p + _EXTRA_POINTS
        weights, sections, composite = [], [], []
        breaks = np.array(beam.breakpoints, dtype=float)
        for e in range(disc.elements):
            a, b = disc.edges[e], disc.edges[e + 1]
            h = float(b - a)
            t, w, _, _ = _quadrature_basis(disc.p, q, h)
            inner = breaks[(breaks > a + 1e-14) & (breaks < b - 1e-14)]
            if inner.size:
                cuts = np.concatenate([[-1.0], 2.0 * (inner - a) / h - 1.0, [1.0]])
                t = np.concatenate([c0 + 0.5 * (c1 - c0) * (t + 1) for c0, c1 in zip(cuts[:-1], cuts[1:], strict=True)])
                w = np.concatenate([0.5 * (c1 - c0) * w for c0, c1 in zip(cuts[:-1], cuts[1:], strict=True)])
                val, _, d2 = local_basis(t, disc.p, h)
                composite.append((e, val, d2))
            weights.append(0.5 * h * w)
            sections.append(beam.section(a + 0.5 * h * (t + 1)))
        return cls(disc, tuple(weights), tuple(sections), tuple(composite))

    def basis(self, e: int) -> tuple[FloatArray, FloatArray]:
        """Values and curvatures of element e's local functions at its quadrature points."""
        for index, val, d2 in self.composite:
            if index == e:
                return val, d2
        h = float(self.disc.edges[e + 1] - self.disc.edges[e])
        _, _, val, d2 = _quadrature_basis(self.disc.p, self.disc.p + _EXTRA_POINTS, h)
        return val, d2


_EXTRA_POINTS = 12  # Gauss points per element beyond the degree p (more only adds round-off: measured)

#: Table stations closer than this (a fraction of the span) to the previous element edge are
#: merged into the element instead of ending one: an element of 1e-5 has a stiffness ~1e15 times
#: the others', which spoils the eigensolution (measured: 7e-4 relative error, undetected).
MIN_ELEMENT = 1e-3


def element_edges(breakpoints: tuple[float, ...]) -> FloatArray:
    """Element edges at the breakpoints, skipping any closer than :data:`MIN_ELEMENT` to the
    last edge kept (and to ξ = 1); :class:`SampledBeam` integrates across the skipped ones."""
    kept = [0.0]
    for x in breakpoints:
        if x - kept[-1] >= MIN_ELEMENT and 1.0 - x >= MIN_ELEMENT:
            kept.append(float(x))
    kept.append(1.0)
    return np.array(kept)


#: Above this many elements the matrices are assembled sparse (CSC) and solved by
#: shift-invert Lanczos; below it dense LAPACK is faster (measured).
SPARSE_ELEMENTS = 8


def span_key(disc: Discretisation) -> FloatArray:
    """A position along the span for every dof (nodes at even keys, bubbles between)."""
    key = np.zeros(disc.size)
    for plane in (0, 1):
        dofs = disc.element_dofs(plane)
        e = np.arange(disc.elements)[:, None]
        key[dofs[:, :2]] = 2 * e
        key[dofs[:, 2:4]] = 2 * e + 2
        key[dofs[:, 4:]] = 2 * e + 1
    return key


def assemble(sampled: SampledBeam, ends: Ends) -> tuple[Matrix, Matrix, IntArray]:
    """Stiffness and mass matrices restricted to the unconstrained degrees of freedom.

    Returns ``(K, M, free)`` with ``free`` the kept global indices.  The
    matrices are dense arrays for up to :data:`SPARSE_ELEMENTS` elements and
    :class:`scipy.sparse.csc_matrix` beyond: each element couples only its own
    p + 1 functions per plane, so K and M are block-banded, and their storage
    and assembly grow linearly with the number of elements.
    """
    disc = sampled.disc
    n = disc.size
    dz, dy = disc.element_dofs(0), disc.element_dofs(1)
    rows, cols, k_values, m_values = [], [], [], []
    for e in range(disc.elements):
        val, d2 = sampled.basis(e)
        s = sampled.section[e]
        jw = sampled.weights[e]
        kzz = (d2 * (jw * s.Byy)) @ d2.T
        kyy = (d2 * (jw * s.Bzz)) @ d2.T
        kzy = (d2 * (jw * s.Byz)) @ d2.T
        mm = (val * (jw * s.M)) @ val.T
        iz, iy = dz[e], dy[e]
        index = np.concatenate([iz, iy])
        block_k = np.block([[kzz, kzy], [kzy.T, kyy]])
        block_m = np.block([[mm, np.zeros_like(mm)], [np.zeros_like(mm), mm]])
        r, c = np.meshgrid(index, index, indexing="ij")
        rows.append(r.ravel())
        cols.append(c.ravel())
        k_values.append(block_k.ravel())
        m_values.append(block_m.ravel())
    boundary = disc.boundary_dofs()
    keep = np.ones(n, dtype=bool)
    for i, beta in enumerate(ends.beta):
        if np.isinf(beta):
            keep[boundary[i]] = False
        else:
            rows.append(np.array([boundary[i]]))
            cols.append(np.array([boundary[i]]))
            k_values.append(np.array([beta]))
            m_values.append(np.array([0.0]))
    free = np.nonzero(keep)[0]
    r_all, c_all = np.concatenate(rows), np.concatenate(cols)
    if disc.elements <= SPARSE_ELEMENTS:
        K = np.zeros((n, n))
        M = np.zeros((n, n))
        np.add.at(K, (r_all, c_all), np.concatenate(k_values))
        np.add.at(M, (r_all, c_all), np.concatenate(m_values))
        return K[np.ix_(free, free)], M[np.ix_(free, free)], free
    import scipy.sparse

    # the kept dofs in order along the span: K and M are then banded, so every sparse LU
    # (Lanczos' shift-invert, the Sturm count) has no fill beyond the band
    free = free[np.argsort(span_key(disc)[free], kind="stable")]
    Ks = scipy.sparse.coo_matrix((np.concatenate(k_values), (r_all, c_all)), shape=(n, n)).tocsc()
    Ms = scipy.sparse.coo_matrix((np.concatenate(m_values), (r_all, c_all)), shape=(n, n)).tocsc()
    return Ks[free][:, free].tocsc(), Ms[free][:, free].tocsc(), free


def projected_matrices(sampled: SampledBeam, ends: Ends, vectors: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Xᵀ K X and Xᵀ M X for the rows X of ``vectors`` (n, size), with energies summed by quadrature.

    The projected stiffness (G X)ᵀ B (G X) + Σ β qqᵀ is summed from the
    curvatures G X at the quadrature points instead of forming Xᵀ K X with the
    rounded matrix K.  That avoids the ε‖K‖ absolute floor: a near-rigid mode of
    soft springs keeps full relative accuracy (its exact spring energy
    dominates an O(β²) bending energy).  Shapes (n, n).
    """
    disc = sampled.disc
    n = vectors.shape[0]
    stiffness = np.zeros((n, n))
    mass = np.zeros((n, n))
    dz, dy = disc.element_dofs(0), disc.element_dofs(1)
    for e in range(disc.elements):
        val, d2 = sampled.basis(e)
        s = sampled.section[e]
        jw = sampled.weights[e]
        cz, cy = vectors[:, dz[e]], vectors[:, dy[e]]
        kz, ky = cz @ d2, cy @ d2
        coupling = (kz * (jw * s.Byz)) @ ky.T
        stiffness += (kz * (jw * s.Byy)) @ kz.T + (ky * (jw * s.Bzz)) @ ky.T + coupling + coupling.T
        vz, vy = cz @ val, cy @ val
        mass += (vz * (jw * s.M)) @ vz.T + (vy * (jw * s.M)) @ vy.T
    boundary = disc.boundary_dofs()
    for i, beta in enumerate(ends.beta):
        if np.isfinite(beta) and beta > 0:
            qi = vectors[:, boundary[i]]
            stiffness += beta * np.outer(qi, qi)
    return stiffness, mass
