"""Chebyshev collocation and multiple shooting of the operator's state equation.

The strong form of the operator (:func:`pretwist.model.operator.state_matrix`), for the state
y = (W, W', Mw, Sw, V, V', Mv, Sv)::

    y' = (A0(ξ) + λ A1(ξ)) y + f(ξ)

is solved on sub-elements of the span (:class:`CollocationModel`, cut by :func:`model_for`
short against the frequency, the laws' panels and the boundary layers of a tension or a
spring) by Chebyshev collocation, spectrally accurate: each sub-element gives its
fundamental matrix and the particular solutions of its loads.  Multiple shooting then links
the sub-elements, with the boundary conditions (5)–(12) and the end bodies' point terms
(:meth:`Structure.boundary_rows <pretwist.model.structure.Structure.boundary_rows>`) and the
shear jumps of point loads, into one linear system: the
static states of the general boundary-value path (:func:`static_states`), the shifting
functions' twins at λ ≠ 0 (:func:`boundary_states`) and the direct steady harmonic solution
(:func:`harmonic_state`), each refined until two collocation degrees agree.  The transfer
eigen-solver (:mod:`pretwist.solvers.transfer`) builds its dynamic stiffness on the same sub-elements.

A coupled beam's state has n = 12 rows (10 without an axial field;
:func:`pretwist.model.operator.coupled_state_matrix`): the pencil, the fundamental matrices and
the shooting take any n, :func:`boundary_rows` adds the twist and axial conditions to the
bending ones (:class:`StateLayout` lists the end quantities), and :func:`model_for` cuts the
sub-elements by the coupled Rayleigh bound of :func:`coupled_clamped_bound`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property, lru_cache
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..errors import ConvergenceError, InvalidInputError
from ..model.beam import Beam
from ..model.ends import BOUNDARY_QUANTITIES
from ..model.operator import BeamOperator, PointTerms, coupled_state_matrix, state_matrix
from ..model.structure import Structure

if TYPE_CHECKING:
    from ..model.excitation import HarmonicLoads

__all__ = [
    "CollocationModel", "model_for", "highest_frequency", "quadrature_weights", "interpolate", "harmonic_state",
    "boundary_states", "static_states", "static_point_states", "MAX_SUBELEMENTS", "StateLayout", "layout_of",
    "end_terms", "boundary_rows", "coupled_clamped_bound",
]  # fmt: skip

FloatArray = NDArray[np.float64]

_EPS = np.finfo(float).eps


#: Chebyshev points per sub-element, and the finer degree that checks them
COLLOCATION = 18
CHECK_COLLOCATION = 26
_BETA1_CC = 4.730040744862704  # first clamped-clamped root, β1 (β1⁴ = 500.56)
_MARGIN = 1.5

_HARMONIC_PASSES = 6  # halvings of the direct harmonic solver's sub-elements before it gives up


@lru_cache(maxsize=8)
def chebyshev(n: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Ascending Chebyshev points on [−1, 1], their differentiation matrix and
    Clenshaw–Curtis weights."""
    j = np.arange(n)
    x = -np.cos(np.pi * j / (n - 1))
    c = np.where((j == 0) | (j == n - 1), 2.0, 1.0) * (-1.0) ** j
    dx = x[:, None] - x[None, :] + np.eye(n)
    D = np.outer(c, 1 / c) / dx
    D -= np.diag(D.sum(axis=1))
    # Clenshaw–Curtis weights (Trefethen, Spectral Methods in MATLAB, clencurt)
    theta = np.pi * j / (n - 1)
    w = np.zeros(n)
    v = np.ones(n - 2)
    m = n - 1
    if m % 2 == 0:
        w[0] = w[-1] = 1.0 / (m**2 - 1)
        for k in range(1, m // 2):
            v -= 2 * np.cos(2 * k * theta[1:-1]) / (4 * k**2 - 1)
        v -= np.cos(m * theta[1:-1]) / (m**2 - 1)
    else:
        w[0] = w[-1] = 1.0 / m**2
        for k in range(1, (m - 1) // 2 + 1):
            v -= 2 * np.cos(2 * k * theta[1:-1]) / (4 * k**2 - 1)
    w[1:-1] = 2 * v / m
    for a in (x, D, w):
        a.flags.writeable = False
    return x, D, w


@dataclass(frozen=True)
class CollocationModel:
    """The beam cut into sub-elements, with its coefficients at their collocation points.

    Examples
    --------
    >>> model = model_for(Beam.uniform(), 100.0)
    >>> model.elements >= 1, model.stations().shape[-1] == model.points
    (True, True)
    """

    beam: Beam
    edges: FloatArray  # (n_sub + 1,)
    points: int
    #: what solvers derive from the model and keep on it (its static scale per ends)
    cache: dict[object, FloatArray] = field(default_factory=dict, compare=False, repr=False)

    @property
    def elements(self) -> int:
        return self.edges.size - 1

    @property
    def clamped_bound(self) -> float:
        """A Λ below every sub-element's clamped–clamped frequencies (the Rayleigh bound of
        :func:`model_for`, β1²/h² · √(bmin/mmax) for the longest h): Wittrick–Williams counts on
        this model hold for frequencies up to it."""
        if self.beam.is_coupled:  # the coupled Rayleigh bound of :func:`coupled_clamped_bound`
            return float(np.sqrt(max(coupled_clamped_bound(self.beam, float(np.max(np.diff(self.edges)))), 0.0)))
        bmin, _, _, mmax = self.beam.rigidity_bounds
        return float(_BETA1_CC**2 / float(np.max(np.diff(self.edges))) ** 2 * np.sqrt(bmin / mmax))

    @property
    def size(self) -> int:
        """The length n of the state (8 bending, 10 with twist, 12 with twist and extension)."""
        return layout_of(self.beam).size

    def stations(self) -> FloatArray:
        """Collocation stations of every sub-element; shape (n_sub, points)."""
        x, _, _ = chebyshev(self.points)
        a, b = self.edges[:-1, None], self.edges[1:, None]
        return np.asarray(a + 0.5 * (b - a) * (x[None, :] + 1), dtype=float)

    def fundamental(self, lam: float) -> FloatArray:
        """Y(ξ) with y(ξ) = Y(ξ) y(a) at the collocation stations; shape (n_sub, points, n, n)."""
        return _fundamental(self, lam)

    @cached_property
    def pencil(self) -> tuple[FloatArray, NDArray[np.int_], FloatArray]:
        """The λ-independent collocation pencil, formed once per model and kept on it."""
        return _collocation_pencil(self)


def _collocation_pencil(model: CollocationModel) -> tuple[FloatArray, NDArray[np.int_], FloatArray]:
    if model.beam.is_coupled:
        return _coupled_pencil(model)
    return _bending_pencil(model)


def _coupled_pencil(model: CollocationModel) -> tuple[FloatArray, NDArray[np.int_], FloatArray]:
    """The pencil of :func:`_bending_pencil` for a coupled beam's n states
    (:func:`~pretwist.model.operator.coupled_state_matrix`): A1 has the entries of λ in
    Sw', Sv', Tφ' and N', its nonzero pattern the same at every station."""
    n = model.points
    _, D, _ = chebyshev(n)
    xi = model.stations()
    A0, A1 = coupled_state_matrix(BeamOperator.of(model.beam).at(xi))
    ns = A0.shape[-1]
    h = np.diff(model.edges)
    n_sub = h.size
    eye = np.eye(ns)
    L = (2.0 / h)[:, None, None, None, None] * D[None, :, None, :, None] * eye[None, None, :, None, :]
    idx = np.arange(n)
    L[:, idx, :, idx, :] -= np.transpose(A0, (1, 0, 2, 3))
    L[:, 0] = 0.0
    L[:, 0, :, 0, :] = eye
    size = ns * n
    pattern_rows, pattern_cols = np.nonzero(np.any(A1 != 0, axis=(0, 1)))
    e, j, k = np.meshgrid(np.arange(n_sub), np.arange(1, n), np.arange(pattern_rows.size), indexing="ij")
    rows = j * ns + pattern_rows[k]
    cols = j * ns + pattern_cols[k]
    flat = ((e * size + rows) * size + cols).ravel()
    values = A1[e, j, pattern_rows[k], pattern_cols[k]].ravel()
    L0 = np.ascontiguousarray(L.reshape(n_sub, size, size))
    for a in (L0, flat, values):
        a.flags.writeable = False
    return L0, flat, values


def _bending_pencil(model: CollocationModel) -> tuple[FloatArray, NDArray[np.int_], FloatArray]:
    """The collocation matrix L(λ) = L0 − λ L1 of the state equation on every sub-element.

    Rows of node j ≥ 1 read (2/h) Σₖ D[j,k] Yₖ − A(ξⱼ; λ) Yⱼ = 0 and node 0 reads
    Y₀ = I.  A = A0 + λ A1, and A1 has only the two entries M(ξ) of Sw' and Sv',
    so L1 is returned as flat indices into L and their values.  Shapes: L0
    (n_sub, 8n, 8n); indices (k,) into the flattened L0; values (k,).
    """
    n = model.points
    _, D, _ = chebyshev(n)
    xi = model.stations()
    A0, mass = state_matrix(BeamOperator.of(model.beam).at(xi))  # the strong form, written once
    h = np.diff(model.edges)
    n_sub = h.size
    eye = np.eye(8)
    L = (2.0 / h)[:, None, None, None, None] * D[None, :, None, :, None] * eye[None, None, :, None, :]
    idx = np.arange(n)
    L[:, idx, :, idx, :] -= np.transpose(A0, (1, 0, 2, 3))
    L[:, 0] = 0.0
    L[:, 0, :, 0, :] = eye
    # λ-dependent entries: row (j, 3) col (j, 0) and row (j, 7) col (j, 4), for j ≥ 1
    m = mass[:, 1:]  # (n_sub, n-1)
    e, j = np.meshgrid(np.arange(n_sub), np.arange(1, n), indexing="ij")
    size = 8 * n
    rows = np.concatenate([(j * 8 + 3).ravel(), (j * 8 + 7).ravel()])
    cols = np.concatenate([(j * 8 + 0).ravel(), (j * 8 + 4).ravel()])
    elems = np.concatenate([e.ravel(), e.ravel()])
    flat = (elems * size + rows) * size + cols
    values = np.concatenate([m.ravel(), m.ravel()])
    L0 = np.ascontiguousarray(L.reshape(n_sub, size, size))
    for a in (L0, flat, values):
        a.flags.writeable = False
    return L0, flat, values


def _fundamental(model: CollocationModel, lam: float) -> FloatArray:
    return collocation_solve(model, lam, None)[0]


def collocation_solve(
    model: CollocationModel, lam: float, forcing: FloatArray | None
) -> tuple[FloatArray, FloatArray | None]:
    """Fundamental matrices and, for k ``forcing`` columns f (n_sub, points, n, k), the
    particular solutions of y' = A y + f with y(a) = 0 on each sub-element.

    Returns Y (n_sub, points, n, n) and y_p (n_sub, points, n, k), or None (n = 8 for a bending
    beam, :attr:`CollocationModel.size` in general).
    """
    L0, flat, values = model.pencil
    n_sub, size, _ = L0.shape
    ns = size // model.points
    L = L0.copy()
    L.reshape(-1)[flat] -= lam * values
    loads = 0 if forcing is None else forcing.shape[-1]
    rhs = np.zeros((n_sub, size, ns + loads))
    rhs[:, :ns, :ns] = np.eye(ns)
    if forcing is not None:
        f = forcing.copy()
        f[:, 0] = 0.0  # node 0 carries y(a) = 0
        rhs[:, :, ns:] = f.reshape(n_sub, size, loads)
    solution = np.linalg.solve(L, rhs)
    Y = np.asarray(solution[:, :, :ns].reshape(n_sub, model.points, ns, ns), dtype=float)
    if forcing is None:
        return Y, None
    return Y, np.asarray(solution[:, :, ns:].reshape(n_sub, model.points, ns, loads), dtype=float)


def model_for(beam: Beam, lam_max: float, points: int = COLLOCATION) -> CollocationModel:
    """Sub-elements short enough that none has a clamped–clamped eigenvalue below ``lam_max``.

    Comparison with the uniform beam (Rayleigh quotient) gives, for a
    sub-element of length h, Λcc ≥ β1²/h² · √(bmin/mmax); we ask for
    Λcc ≥ MARGIN · √lam_max.  They are also no longer than 4 decay lengths of a tension's
    or a spring's boundary layer (:attr:`BeamOperator.boundary_layer`), which the collocation
    resolves to rounding.  Sub-elements never straddle a breakpoint.
    """
    bmin, _, _, mmax = beam.rigidity_bounds
    h_max = min(0.5, 4.0 * BeamOperator.of(beam).boundary_layer)
    if beam.is_coupled:
        h_max = _coupled_length(beam, lam_max, min(h_max, 4.0 * _coupled_bounds(beam).layer))
    elif lam_max > 0:
        h_max = min(h_max, _BETA1_CC * (bmin / mmax) ** 0.25 / np.sqrt(_MARGIN * np.sqrt(lam_max)))
    panels = sorted({0.0, 1.0, *beam.breakpoints, *beam.coefficient_panels, *_coupled_panels(beam)})
    if len(panels) + 1.0 / h_max > MAX_SUBELEMENTS:
        raise ConvergenceError(
            f"the frequency {np.sqrt(max(lam_max, 0.0)):.3g} needs sub-elements of {h_max:.2g} of the span, more "
            f"than {MAX_SUBELEMENTS}: it lies beyond the transfer method's reach on this beam"
        )
    edges = [0.0]
    for a, b in zip(panels[:-1], panels[1:], strict=True):
        pieces = max(1, int(np.ceil((b - a) / h_max)))
        edges.extend(list(a + (b - a) * np.arange(1, pieces + 1) / pieces))
    return CollocationModel(beam, np.array(edges), points)


#: The most sub-elements a transfer model may have (the multiple-shooting system is dense: 8 rows
#: a sub-element, 1.2 GB at the cap); a frequency that needs more is out of reach.
MAX_SUBELEMENTS = 1_500


def highest_frequency(beam: Beam) -> float:
    """The largest ϖ (or Λ) whose transfer model stays within :data:`MAX_SUBELEMENTS`
    sub-elements (the inverse of :func:`model_for`'s length rule)."""
    h = 1.0 / MAX_SUBELEMENTS
    if beam.is_coupled:
        return float(np.sqrt(max(coupled_clamped_bound(beam, h), 0.0)) / _MARGIN)
    bmin, _, _, mmax = beam.rigidity_bounds
    return float((_BETA1_CC * (bmin / mmax) ** 0.25 / h) ** 2 / _MARGIN)


# --- coupled beams: the sub-element rule, the state's layout and its boundary rows -------------


@dataclass(frozen=True)
class _CoupledBounds:
    """What :func:`coupled_clamped_bound` needs of a coupled beam, sampled on its check grid."""

    bmin: float
    gmin: float
    amin: float  # 0 without an axial field
    aet2: float  # max A e_t²
    potential: FloatArray  # (n_x, k, k): kW, kV, p, ka and hv on (W, V, Φ[, U])
    g2: FloatArray  # (n_x,): gw² + gv², the cg's centrifugal terms in W'Φ, V'Φ
    mass: FloatArray  # (n_x, k, k): the section's mass matrix on (W, V, Φ[, U])
    layer: float  # decay length of a propeller moment's or an axial softening's boundary layer


@lru_cache(maxsize=64)
def _coupled_bounds(beam: Beam) -> _CoupledBounds:
    x = np.unique(np.concatenate([np.linspace(0.0, 1.0, 2001), np.array(beam.breakpoints, dtype=float)]))
    c = BeamOperator.of(beam).at(x)
    k = c.coupled
    assert k is not None
    axial = bool(np.any(k.A != 0))
    size = 4 if axial else 3
    potential = np.zeros((x.size, size, size))
    mass = np.zeros((x.size, size, size))
    hv = k.spin_cg * k.s
    potential[:, 0, 0], potential[:, 1, 1], potential[:, 2, 2] = c.kW, c.kV, k.propeller
    potential[:, 1, 2] = potential[:, 2, 1] = hv
    potential[:, 0, 2] = potential[:, 2, 0] = k.twist_flap  # coned: the cg's W Φ (0 unconed)
    mass[:, 0, 0], mass[:, 1, 1], mass[:, 2, 2] = c.M, c.M, k.J
    mass[:, 0, 2] = mass[:, 2, 0] = k.Mcg * k.c
    mass[:, 1, 2] = mass[:, 2, 1] = -k.Mcg * k.s
    if axial:
        potential[:, 3, 3], mass[:, 3, 3] = k.axial_softening, c.M
        potential[:, 0, 3] = potential[:, 3, 0] = k.axial_flap  # coned: U W and the cg's U Φ
        potential[:, 2, 3] = potential[:, 3, 2] = k.twist_axial
    if np.any(np.linalg.eigvalsh(mass)[:, 0] <= 0):
        i = int(np.argmax(np.linalg.eigvalsh(mass)[:, 0] <= 0))
        raise InvalidInputError(
            "beam.flap_inertia + beam.edge_inertia", f"{float(k.J[i]):.6g} at xi = {x[i]:.6g}",
            f"more than M e_g^2 = {float(k.Mcg[i] ** 2 / c.M[i]):.6g}: the polar inertia about the elastic axis "
            "includes the centre of mass's own share (the section's mass matrix must be positive definite)",
        )  # fmt: skip
    bmin = beam.rigidity_bounds[0]
    gmin = float(np.min(k.G))
    amin = float(np.min(k.A)) if axial else 0.0
    aet2 = float(np.max(k.Aet**2 / np.where(k.A != 0, k.A, 1.0))) if axial else 0.0
    # gw² + gv²: the cg's slope terms η² M e_g r_c (c, −s) with the coned second moments'
    gw = k.spin_cg * k.radius * k.c + k.inertia_slope_W
    gv = -k.spin_cg * k.radius * k.s + k.inertia_slope_V
    g2 = gw**2 + gv**2
    softest = [1.0]
    if np.any(k.propeller != 0):
        softest.append(float(np.sqrt(gmin / np.max(np.abs(k.propeller)))))
    if axial and np.any(k.axial_softening != 0):
        softest.append(float(np.sqrt(amin / np.max(np.abs(k.axial_softening)))))
    return _CoupledBounds(bmin, gmin, amin, aet2, potential, g2, mass, min(softest))


def coupled_clamped_bound(beam: Beam, h: float) -> float:
    """A λ below every clamped–clamped eigenvalue of a coupled beam's sub-elements of length ≤ h.

    A sub-element held in all six end displacements (W, W', V, V', Φ, U at both ends) has the
    Rayleigh quotient 2U/(2T/λ) of :func:`~pretwist.model.operator.stiffness_terms` over
    :func:`~pretwist.model.operator.mass_terms`.  Its strain energy is bounded below, with
    bmin = min eig B, Gmin = min G, Amin = min A, by:

    * the tension centre, A (U' − e_t κ)² ≥ (1 − δ) A U'² − (1/δ − 1) A e_t² |κ|² (Young), with
      δ chosen so that (1/δ − 1) max A e_t² = bmin/4 (δ = 0 without an offset);
    * the cg's centrifugal terms 2Φ (gw W' + gv V') ≥ −ε (W'² + V'²) − (gw² + gv²) Φ²/ε, and
      ∫ W'² ≤ (h/π)² ∫ W''² for W' zero at both ends, with ε = (bmin/4)(π/h)²;
    * T (W'² + V'²) ≥ 0, and the clamped–clamped inequalities ∫ W''² ≥ (β1/h)⁴ ∫ W² (β1 = 4.730),
      ∫ Φ'² ≥ (π/h)² ∫ Φ², ∫ U'² ≥ (π/h)² ∫ U²;

    so 2U ≥ ∫ qᵀ (D + K0(ξ)) q for q = (W, V, Φ, U), with D = diag(f bmin β1⁴/h⁴ (twice),
    Gmin π²/h², (1 − δ) Amin π²/h²), f = 1 less 1/4 for each of the two terms present, and K0(ξ)
    the pointwise potential (the springs and spin softening kW, kV, the propeller moment p less
    4 h² (gw² + gv²)/(π² bmin), the axial softening, the cg's hv VΦ and, coned, the terms in WΦ,
    UΦ and UW; gw, gv then hold the second moments' slope terms too).  The kinetic energy is
    ∫ qᵀ M(ξ) q with the section's mass matrix M(ξ) (M, with M e_g (c, −s) coupling W, V to Φ,
    and J).  Hence λcc ≥ min over ξ of the least eigenvalue of the pencil (D + K0(ξ), M(ξ)):
    the largest eigenvalue of M(ξ) in the norm of D + K0(ξ), inverted.  The laws are sampled on
    2001 stations and the breakpoints, as :attr:`Beam.rigidity_bounds` samples B and M.  For an
    uncoupled section (no offsets, no rotation) this is min(bmin β1⁴/(mmax h⁴), Gmin π²/(Jmax h²),
    Amin π²/(mmax h²)): the bending beam's bound and the shaft's and the bar's.
    """
    b = _coupled_bounds(beam)
    f = 1.0 - (0.25 if b.aet2 > 0 else 0.0) - (0.25 if np.any(b.g2 > 0) else 0.0)
    delta = 0.0 if b.aet2 == 0 else 1.0 / (1.0 + b.bmin / (4.0 * b.aet2))
    size = b.mass.shape[-1]
    stiffness = b.potential.copy()
    bending = f * b.bmin * (_BETA1_CC / h) ** 4
    stiffness[:, 0, 0] += bending
    stiffness[:, 1, 1] += bending
    stiffness[:, 2, 2] += b.gmin * (math.pi / h) ** 2 - 4.0 * h**2 * b.g2 / (math.pi**2 * b.bmin)
    if size == 4:
        stiffness[:, 3, 3] += (1.0 - delta) * b.amin * (math.pi / h) ** 2
    # least eigenvalue of (K, M) at each station: eig of L⁻¹ K L⁻ᵀ, M = L Lᵀ
    chol_inv = np.linalg.inv(np.linalg.cholesky(b.mass))
    reduced = chol_inv @ stiffness @ np.swapaxes(chol_inv, -1, -2)
    return float(np.min(np.linalg.eigvalsh(0.5 * (reduced + np.swapaxes(reduced, -1, -2)))[:, 0]))


def _coupled_length(beam: Beam, lam_max: float, h_max: float) -> float:
    """The longest h ≤ ``h_max`` whose :func:`coupled_clamped_bound` exceeds MARGIN² · λ
    (and 0): the bound falls monotonically with h, so bisection finds it."""
    target = _MARGIN**2 * max(lam_max, 0.0)
    if coupled_clamped_bound(beam, h_max) > target:
        return h_max
    lo, hi = 0.0, h_max
    while hi - lo > 1e-3 * hi:
        mid = 0.5 * (lo + hi)
        if mid <= 0.5 / MAX_SUBELEMENTS:
            hi = mid
            break
        lo, hi = (mid, hi) if coupled_clamped_bound(beam, mid) > target else (lo, mid)
    if lo == 0.0:
        raise ConvergenceError(
            f"the frequency {np.sqrt(max(lam_max, 0.0)):.3g} needs sub-elements shorter than {hi:.2g} of the span, "
            f"more than {MAX_SUBELEMENTS}: it lies beyond the transfer method's reach on this beam"
        )
    return lo


@lru_cache(maxsize=64)
def _coupled_panels(beam: Beam) -> tuple[float, ...]:
    """Panels on which a coupled section's coefficients are resolved to about 1e-13, as
    :attr:`Beam.coefficient_panels` resolves the bending ones (none for a bending beam)."""
    if not beam.is_coupled:
        return ()
    from ..model._chebyshev import fit

    def coefficients(x: FloatArray) -> FloatArray:
        k = BeamOperator.of(beam).at(x).coupled
        assert k is not None
        coned = (k.twist_axial, k.twist_flap, k.axial_flap, k.inertia_slope_V, k.inertia_slope_W)
        return np.stack([1.0 / k.G, k.A, k.J, k.Mcg, k.Aet, k.propeller, k.spin_cg, k.radius, k.c, k.s, *coned])

    series = fit(coefficients, breakpoints=beam.breakpoints, tolerance=1e-13, max_points=33, max_panels=4096)
    return tuple(float(e) for e in series.edges)


@dataclass(frozen=True)
class EndQuantity:
    """A displacement at an end that a boundary condition acts on: its state row, the row of its
    conjugate force, the sign of that force in the condition (and in the end's virtual work),
    and its place among a node's displacements (W, W', V, V', Φ, U)."""

    end: int
    state: int
    conjugate: int
    sign: float
    nodal: int


@dataclass(frozen=True)
class StateLayout:
    """The state of a beam's strong form and its end quantities: the eight bending ones in the
    paper's order, then, for a coupled beam, Φ(0) [, U(0)], Φ(1) [, U(1)] (as
    :attr:`Structure.extension_terms <pretwist.model.structure.Structure.extension_terms>`
    orders them, without U when there is no axial field)."""

    size: int
    quantities: tuple[EndQuantity, ...]

    @property
    def nodal(self) -> int:
        """Displacements per node: 4 (W, W', V, V'), 5 with Φ, 6 with U."""
        return self.size // 2

    @cached_property
    def displacements(self) -> NDArray[np.int_]:
        """The state rows of a node's displacements, in their nodal order."""
        left = sorted((q for q in self.quantities if q.end == 0), key=lambda q: q.nodal)
        return np.array([q.state for q in left])

    def forces(self, end: int) -> FloatArray:
        """Rows (nodal, n): the end's conjugate forces with their signs, in the nodal order."""
        out = np.zeros((self.nodal, self.size))
        for q in self.quantities:
            if q.end == end:
                out[q.nodal, q.conjugate] = q.sign
        return out

    def end_values(self, left: FloatArray, right: FloatArray) -> FloatArray:
        """The end quantities of states at ξ = 0 and ξ = 1, (…, n) each; (…, n)."""
        rows = [(left if q.end == 0 else right)[..., q.state] for q in self.quantities]
        return np.stack(rows, axis=-1)


@lru_cache(maxsize=64)
def layout_of(beam: Beam) -> StateLayout:
    """The :class:`StateLayout` of ``beam``'s state (8, 10 or 12 rows)."""
    bending = tuple(EndQuantity(q.end, q.state, q.conjugate, q.sign, q.nodal) for q in BOUNDARY_QUANTITIES)
    if not beam.is_coupled:
        return StateLayout(8, bending)
    assert beam.coupled is not None
    axial = beam.coupled.has_axial
    extra: list[EndQuantity] = []
    for end in (0, 1):
        sign = 1.0 if end == 1 else -1.0  # [Tφ δΦ + N δU] from 0 to 1: the slopes' signs
        extra.append(EndQuantity(end, 8, 9, sign, 4))
        if axial:
            extra.append(EndQuantity(end, 10, 11, sign, 5))
    return StateLayout(12 if axial else 10, bending + tuple(extra))


def end_terms(structure: Structure) -> PointTerms:
    """The point terms on every end quantity of :func:`layout_of`: the bending ones' (8) then,
    for a coupled beam, those of :attr:`Structure.extension_terms` on Φ [and U], with the end
    bodies' coupling among them all (read from the structure each time: it keeps them)."""
    bending = structure.point_terms
    extension = structure.extension_terms
    if extension is None:
        return replace(bending, coupling=structure.body_coupling)
    assert structure.beam.coupled is not None
    pick = [0, 1, 2, 3] if structure.beam.coupled.has_axial else [0, 2]
    springs, stiffness, mass, held = (
        np.concatenate([getattr(bending, name), getattr(extension, name)[pick]])
        for name in ("springs", "stiffness", "mass", "held")
    )
    return PointTerms(springs, stiffness, mass, held, coupling=structure.body_coupling)


def boundary_rows(structure: Structure, lam: float) -> tuple[FloatArray, FloatArray]:
    """The boundary conditions at λ as rows (n, n) on y(0) and y(1): those of
    :meth:`Structure.boundary_rows` for a bending beam; for a coupled beam those rows on the
    bending states and, for each Φ [and U] end quantity q with spring β and end-body terms
    k − λm, the row γ1 q ± γ2 (Tφ or N) + γ2 (k − λm) q (γ1 = β/(1 + β), γ2 = 1/(1 + β)), with
    the end bodies' coupling γ2 Σⱼ (kᵢⱼ − λmᵢⱼ) qⱼ (:attr:`Structure.body_coupling`) in every row."""
    b0, b1 = structure.boundary_rows(lam)
    layout = layout_of(structure.beam)
    if layout.size == 8:
        return b0, b1
    rows = np.zeros((2, layout.size, layout.size))
    rows[0, :8, :8], rows[1, :8, :8] = b0, b1
    terms = end_terms(structure)
    for i, q in enumerate(layout.quantities[8:], start=8):
        held = bool(terms.held[i])
        g1 = 1.0 if held else terms.springs[i] / (1.0 + terms.springs[i])
        g2 = 0.0 if held else 1.0 / (1.0 + terms.springs[i])
        rows[q.end, i, q.state] = g1 + g2 * (terms.stiffness[i] - lam * terms.mass[i])
        rows[q.end, i, q.conjugate] = q.sign * g2
    coupling = structure.body_coupling
    if coupling is not None:  # the bodies' terms between bending and Φ, U (those among bending are in b0, b1)
        g2 = np.where(terms.held, 0.0, 1.0 / (1.0 + terms.springs))
        dynamic = coupling.dynamic(lam)
        for i, j in zip(*np.nonzero(dynamic), strict=True):
            if i >= 8 or j >= 8:
                q = layout.quantities[j]
                rows[q.end, i, q.state] += g2[i] * dynamic[i, j]
    return rows[0], rows[1]


def quadrature_weights(model: CollocationModel) -> FloatArray:
    """Clenshaw–Curtis weights of the collocation stations over [0, 1]; (n_sub, points)."""
    _, _, w = chebyshev(model.points)
    h = np.diff(model.edges)
    return np.asarray(0.5 * h[:, None] * w[None, :], dtype=float)


def interpolate(model: CollocationModel, values: FloatArray, xi: FloatArray) -> FloatArray:
    """Barycentric interpolation of collocation values (…, n_sub, points) to ``xi``."""
    x, _, _ = chebyshev(model.points)
    n = model.points
    weights = (-1.0) ** np.arange(n) * np.where((np.arange(n) == 0) | (np.arange(n) == n - 1), 0.5, 1.0)
    element = np.clip(np.searchsorted(model.edges, xi, side="right") - 1, 0, model.elements - 1)
    out = np.empty(values.shape[:-2] + (xi.size,))
    for e in np.unique(element):
        mask = element == e
        a, b = model.edges[e], model.edges[e + 1]
        t = (2 * xi[mask] - (a + b)) / (b - a)
        diff = t[:, None] - x[None, :]
        exact = np.isclose(diff, 0.0, atol=1e-15)
        diff[exact] = 1.0
        c = weights[None, :] / diff
        c = c / c.sum(axis=1, keepdims=True)
        rows, cols = np.nonzero(exact)
        c[rows] = 0.0
        c[rows, cols] = 1.0
        out[..., mask] = np.einsum("...p,qp->...q", values[..., e, :], c)
    return out


def harmonic_state(
    structure: Structure, lam: float, boundary: FloatArray, loads: HarmonicLoads, tolerance: float,
    model: CollocationModel | None = None,
) -> tuple[Callable[[FloatArray], FloatArray], float]:
    """The steady harmonic solution at λ = ϖ², without modal truncation, and its error estimate.

    Solves y' = A(ξ; λ) y + f, f = P̂ in the row of Sw' and Q̂ in the row of Sv' (rows 3 and 7 of
    the bending state and of a coupled beam's, :func:`~pretwist.model.operator.coupled_state_matrix`),
    with B0 y(0) + B1 y(1) = F̂ (the conditions 5–12 at amplitude level; a coupled beam's twist
    and axial conditions homogeneous), by multiple shooting: the unknowns are the
    states at the start of every sub-element and at ξ = 1, linked by the sub-element
    transfer matrices and particular solutions, and by the shear jumps P̂ₖ, Q̂ₖ at point
    loads.  The sub-elements are those of :func:`model_for` (short against ϖ and
    against the variation of the laws), cut at point loads.  Each pass solves at
    two collocation degrees; if they differ by more than ``tolerance`` times the
    peak displacement (|Ŵ|, |V̂|, and a coupled beam's |Φ̂|, |Û|) on a check grid, every
    sub-element is halved.  The finer solution is returned with that difference plus a
    round-off floor of 1024 ε times the peak as its estimate.  ``model`` is the solve's own
    :func:`model_for` at max(λ, 1), when the caller has built it (its guards count modes on it).
    Returns a function ξ ↦ the states (n, n_xi) (n of :func:`layout_of`: Ŵ is row 0, V̂ row 4,
    Φ̂ row 8, Û row 10) and the estimate of the displacements' max-norm error.
    """
    rhs_boundary, jumps = structure.end_forces(boundary, [(p.at, p.P, p.Q) for p in loads.points])
    model = model or model_for(structure.beam, max(lam, 1.0))
    edges = np.concatenate([model.edges, [at for at, _, _ in jumps]])
    states, estimate, _ = _converged_states(structure, lam, rhs_boundary[:, None], loads, jumps, tolerance, edges)

    def evaluate(x: FloatArray) -> FloatArray:
        return np.asarray(states(x)[0])

    return evaluate, float(estimate[0])


def boundary_states(
    structure: Structure, lam: float, boundary: FloatArray, tolerance: float
) -> tuple[Callable[[FloatArray], FloatArray], float]:
    """The field with boundary values ``boundary`` (F̂, 8) that satisfies the state equation at
    λ (no loads), by the multiple shooting of :func:`harmonic_state`: at λ = 0 it is Σᵢ gᵢ F̂ᵢ,
    the shifting functions' combination; at λ = −σ² < 0 their shifted twin, which exists for
    every beam (K + σ²M is positive definite).  A coupled beam's twist and axial conditions are
    homogeneous.  Returns ξ ↦ the states (n, n_xi) of :func:`layout_of` and the max-norm error
    estimate of the displacements (W, V, and a coupled beam's Φ, U)."""
    edges = model_for(structure.beam, max(abs(lam), 1.0)).edges
    states, estimate, _ = _converged_states(
        structure, lam, np.asarray(boundary, dtype=float)[:, None], None, [], tolerance, edges
    )

    def evaluate(x: FloatArray) -> FloatArray:
        return np.asarray(states(x)[0])

    return evaluate, float(estimate[0])


def static_point_states(
    structure: Structure, points: Sequence[tuple[float, float, float]], tolerance: float
) -> tuple[Callable[[FloatArray], FloatArray], FloatArray]:
    """The static states under each point load (at, P, Q) alone, by the general path of
    :func:`static_states` with the load's shear jump (or end force).

    Returns a function ξ ↦ states (k, n, n_xi) for the k loads (n of :func:`layout_of`), and
    each one's max-norm error estimate of the displacements (k,).
    """
    solutions = []
    for point in points:
        rhs_boundary, jumps = structure.end_forces(np.zeros(8), [point])
        edges = np.concatenate([model_for(structure.beam, 1.0).edges, [at for at, _, _ in jumps]])
        advice = "the laws, tension or springs vary too fast for the static solver"
        solutions.append(
            _converged_states(structure, 0.0, rhs_boundary[:, None], None, jumps, tolerance, edges, advice)[:2]
        )

    def evaluate(x: FloatArray) -> FloatArray:
        return np.concatenate([states(x) for states, _ in solutions], axis=0)

    return evaluate, np.concatenate([estimate for _, estimate in solutions])


def static_states(
    structure: Structure, rhs_boundary: FloatArray, tolerance: float
) -> tuple[Callable[[FloatArray], FloatArray], FloatArray, FloatArray]:
    """The static states for k sets of boundary values, by the general boundary-value path.

    Solves the operator's state equation at λ = 0 (:func:`pretwist.model.operator.state_matrix`,
    with its tension and springs; a coupled beam's
    :func:`~pretwist.model.operator.coupled_state_matrix`) with B0 y(0) + B1 y(1) = F̂ for each
    column of ``rhs_boundary`` (8, k; a coupled beam's twist and axial conditions homogeneous),
    by the multiple shooting of :func:`harmonic_state`, refined until two collocation degrees
    agree to ``tolerance`` of each column's peak.  Returns a function ξ ↦ states (k, n, n_xi)
    (n of :func:`layout_of`), the max-norm error estimate of each column's displacements (k,),
    and error estimates of the end states (k, n, 2).
    """
    edges = model_for(structure.beam, 1.0).edges
    advice = "the laws, tension or springs vary too fast for the static solver"
    return _converged_states(structure, 0.0, rhs_boundary, None, [], tolerance, edges, advice)


#: The state rows of the displacements W, V, Φ, U (those below the state's length are present).
_DISPLACEMENT_ROWS = (0, 4, 8, 10)


def _converged_states(
    structure: Structure,
    lam: float,
    rhs_boundary: FloatArray,
    loads: HarmonicLoads | None,
    jumps: Sequence[tuple[float, float, float]],
    tolerance: float,
    edges: FloatArray,
    advice: str = "use method='modal' or a looser tolerance",
) -> tuple[Callable[[FloatArray], FloatArray], FloatArray, FloatArray]:
    """Multiple shooting at two collocation degrees, halving every sub-element until they agree.

    If the two differ by more than ``tolerance`` times a column's peak displacement on a
    check grid (|W|, |V|, and a coupled beam's |Φ|, |U|: :data:`_DISPLACEMENT_ROWS`), every
    sub-element is halved (at most :data:`_HARMONIC_PASSES` times).  The finer solution is
    returned, with that difference plus a round-off floor of 1024 ε times the peak as each
    column's estimate; the same for every component of the end states y(0), y(1) (k, n, 2).
    """
    edges = np.unique(edges)
    check = np.linspace(0.0, 1.0, 201)
    rows = boundary_rows(structure, lam)
    size = layout_of(structure.beam).size
    displacements = [row for row in _DISPLACEMENT_ROWS if row < size]  # (0, 4) for a bending beam
    if rhs_boundary.shape[0] < size:  # the twist and axial conditions are homogeneous
        pad = np.zeros((size - rhs_boundary.shape[0],) + rhs_boundary.shape[1:])
        rhs_boundary = np.concatenate([rhs_boundary, pad])
    for _ in range(_HARMONIC_PASSES):
        coarse, fine = (
            _harmonic_solve(CollocationModel(structure.beam, edges, points), rows, lam, rhs_boundary, loads, jumps)
            for points in (COLLOCATION, CHECK_COLLOCATION)
        )
        yc, yf = coarse(check)[:, displacements], fine(check)[:, displacements]  # (k, fields, n)
        peak = np.maximum(np.max(np.abs(yf), axis=(1, 2)), np.finfo(float).tiny)
        difference = np.max(np.abs(yc - yf), axis=(1, 2))
        # the floor: at round-off level the two solutions are two draws of the same noise, so the
        # error there can be as large as their difference (see benchmarks/DESIGN_MEASUREMENTS.md)
        estimate = difference + 1024 * _EPS * peak
        if np.all(estimate <= tolerance * peak):
            ends_coarse, ends_fine = coarse(np.array([0.0, 1.0])), fine(np.array([0.0, 1.0]))
            floor = 1024 * _EPS * np.max(np.abs(ends_fine), axis=(1, 2))[:, None, None]
            end_error = np.abs(ends_coarse - ends_fine) + floor
            return fine, estimate, end_error
        edges = np.unique(np.concatenate([edges, 0.5 * (edges[:-1] + edges[1:])]))
    worst = float(np.max(estimate / peak))
    raise ConvergenceError(
        f"the direct boundary-value solution did not reach {tolerance:g} relative with {edges.size - 1} "
        f"sub-elements (estimate {worst:.3g}); {advice}"
    )


def _harmonic_solve(
    model: CollocationModel,
    rows: tuple[FloatArray, FloatArray],
    lam: float,
    rhs_boundary: FloatArray,
    loads: HarmonicLoads | None,
    jumps: Sequence[tuple[float, float, float]],
) -> Callable[[FloatArray], FloatArray]:
    """One multiple-shooting solve of :func:`harmonic_state` on ``model``, for the columns of
    ``rhs_boundary`` (n, k) under the same loads (P̂, Q̂ in the rows of Sw', Sv', 3 and 7 of any
    layout); returns ξ ↦ states (k, n, n_xi)."""
    xi = model.stations()
    columns = rhs_boundary.shape[1]
    forcing = np.zeros(xi.shape + (model.size, columns))
    if loads is not None:
        forcing[..., 3, :] = loads.P(xi)[..., None]
        forcing[..., 7, :] = loads.Q(xi)[..., None]
    states = shooting_solve(model, rows, lam, forcing, rhs_boundary, jumps)  # (k, n_sub, points, n)

    def evaluate(x: FloatArray) -> FloatArray:
        return interpolate(model, np.moveaxis(states, -1, 1), x)

    return evaluate


def shooting_solve(
    model: CollocationModel,
    rows: tuple[FloatArray, FloatArray],
    lam: float,
    forcing: FloatArray,
    rhs_boundary: FloatArray,
    jumps: Sequence[tuple[float, float, float]] = (),
) -> FloatArray:
    """Solve y' = A(ξ; λ) y + f with B0 y(0) + B1 y(1) = F̂ by multiple shooting, for k columns.

    ``rows`` are (B0, B1), the boundary rows at λ of :func:`boundary_rows`.
    ``forcing`` (n_sub, points, n, k), ``rhs_boundary`` (n, k) (n = 8 for a bending beam);
    ``jumps`` are shear jumps (at, P, Q) at interior edges, added to every column (rows 3 and 7,
    Sw and Sv, in every layout).  The unknowns
    are the states at every edge, linked by the sub-element transfer matrices and particular
    solutions.  Returns the states (k, n_sub, points, n).
    """
    edges = model.edges
    Y, particular = collocation_solve(model, lam, forcing)
    assert particular is not None  # (n_sub, points, n, k)
    n = model.elements
    ns = Y.shape[-1]
    k_cols = forcing.shape[-1]
    size = ns * (n + 1)
    A = np.zeros((size, size))
    b = np.zeros((size, k_cols))
    eye = np.eye(ns)
    for k in range(n):
        link = slice(ns * k, ns * k + ns)
        A[link, ns * (k + 1) : ns * (k + 2)] = eye
        A[link, ns * k : ns * k + ns] = -Y[k, -1]
        b[link] = particular[k, -1]
        if k + 1 < n:
            for at, p_w, q_v in jumps:
                if at == edges[k + 1]:
                    b[ns * k + 3] += p_w
                    b[ns * k + 7] += q_v
    b0, b1 = rows
    last = slice(ns * n, ns * n + ns)
    A[last, 0:ns] = b0
    A[last, ns * n : ns * n + ns] = b1
    b[last] = rhs_boundary
    # balance the rows before solving (transfer and boundary rows have different scales)
    scale = 1.0 / np.maximum(np.max(np.abs(A), axis=1), np.finfo(float).tiny)
    starts = np.linalg.solve(A * scale[:, None], b * scale[:, None]).reshape(n + 1, ns, k_cols)
    states = np.einsum("spij,sjk->kspi", Y, starts[:n]) + np.moveaxis(particular, -1, 0)
    return np.asarray(states, dtype=float)
