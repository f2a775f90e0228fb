"""The transfer-matrix method for Eq. (38), made robust at any frequency.

The paper obtains its eigensolutions from Lin's transfer-matrix method: the
state y = (W, W', Mw, Sw, V, V', Mv, Sv) obeys y' = A(ξ; λ) y with::

    W'' = Czz Mw + Cyz Mv,  Mw' = Sw,  Sw' = λ M W      (and the y twins)

(C = B⁻¹, λ = Λ²), and the frequency determinant comes from the transfer
matrix across the span.  One transfer matrix over [0, 1] is hopelessly
ill-conditioned at high frequency (its entries grow like e^{√Λ}), so here:

1. The span is cut into sub-elements short enough that each one's
   clamped–clamped frequency exceeds the trial one (a rigorous bound from the
   Rayleigh quotient: Λcc ≥ 4.730²/h² · √(min eig B / max M)).
2. Each sub-element's transfer matrix is computed by Chebyshev collocation of
   the state equation (spectrally accurate), and turned into its exact
   dynamic stiffness matrix, which relates the end displacements
   (W, W', V, V') to the conjugate end forces (Sw, −Mw, Sv, −Mv at the left,
   −Sw, Mw, −Sv, Mv at the right).
3. The sub-elements are assembled with the end springs into the global
   dynamic stiffness K(λ), symmetric, whose negative eigenvalues count the
   natural frequencies below Λ (Wittrick–Williams; no sub-element has a
   clamped–clamped frequency below Λ by step 1).  Bisection on that count
   brackets every root, of any multiplicity, so none can be missed; each
   bracket is then closed by Brent's method on the eigenvalue branch of K(λ)
   that crosses zero there.
4. Each root is refined by the Rayleigh quotient of the method's own mode
   states, after two steps of inverse iteration, with the energies summed by
   quadrature (relative accuracy where the branch root has only ε‖K‖
   absolute: near-rigid modes of soft springs, stiff springs).  Three times
   the spread of two refinement passes and of the difference from a finer
   collocation, plus a round-off floor of 2e-11, make the error estimate
   (typically 1e-11 to 1e-10 relative on Λ: the collocation states carry
   that much round-off); a root whose estimate exceeds both the tolerance
   and 1e-9 raises :class:`~pretwist.errors.ConvergenceError` rather than
   return it.

Sub-elements are cut at least as fine as :attr:`Beam.coefficient_panels`, so
that fast-varying laws are resolved.  This module shares no numerical code
with the Galerkin solver.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg
import scipy.optimize
from numpy.typing import NDArray

from ._modal import _SIGN_GRID, Modes, ModeShapes, _same_frequency, _Shapes
from .beam import Beam
from .ends import BOUNDARY_QUANTITIES, Ends, Plane, QuantityKind, end_quantities
from .errors import ConvergenceError, UnstableError
from .operator import STATE_INDEX, BeamOperator, PointTerms, mass_product, state_matrix, stiffness_terms

if TYPE_CHECKING:
    from .harmonic import HarmonicLoads

__all__ = ["transfer_modes", "count_below", "TransferModel"]

FloatArray = NDArray[np.float64]

_EPS = np.finfo(float).eps
_COLLOCATION = 18
_CHECK_COLLOCATION = 26
_BETA1_CC = 4.730040744862704  # first clamped-clamped root, β1 (β1⁴ = 500.56)
_MARGIN = 1.5
_HARMONIC_PASSES = 6  # halvings of the direct harmonic solver's sub-elements before it gives up
_REFUSAL = 1e-9  # a transfer root whose relative estimate (on Λ) exceeds this raises ConvergenceError
_ROUNDOFF = 2e-11  # relative floor of a transfer root's error estimate (see _rayleigh_refined)
# the quantities of each end in the order of a node's nodal values (W, W', V, V')
_NODAL = tuple(sorted(BOUNDARY_QUANTITIES[:4], key=lambda q: q.nodal)), tuple(
    sorted(BOUNDARY_QUANTITIES[4:], key=lambda q: q.nodal)
)
# the state rows of a node's nodal values (W, W', V, V')
_DISPLACEMENT = np.array([q.state for q in _NODAL[0]])


@lru_cache(maxsize=8)
def _chebyshev(n: int) -> tuple[FloatArray, FloatArray, FloatArray]:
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
class TransferModel:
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

    def stations(self) -> FloatArray:
        """Collocation stations of every sub-element; shape (n_sub, points)."""
        x, _, _ = _chebyshev(self.points)
        a, b = self.edges[:-1, None], self.edges[1:, None]
        return np.asarray(a + 0.5 * (b - a) * (x[None, :] + 1), dtype=float)

    def fundamental(self, lam: float) -> FloatArray:
        """Y(ξ) with y(ξ) = Y(ξ) y(a) at the collocation stations; shape (n_sub, points, 8, 8)."""
        return _fundamental(self, lam)

    @cached_property
    def pencil(self) -> tuple[FloatArray, NDArray[np.int_], FloatArray]:
        """The λ-independent collocation pencil, formed once per model and kept on it."""
        return _collocation_pencil(self)


def _collocation_pencil(model: TransferModel) -> tuple[FloatArray, NDArray[np.int_], FloatArray]:
    """The collocation matrix L(λ) = L0 − λ L1 of the state equation on every sub-element.

    Rows of node j ≥ 1 read (2/h) Σₖ D[j,k] Yₖ − A(ξⱼ; λ) Yⱼ = 0 and node 0 reads
    Y₀ = I.  A = A0 + λ A1, and A1 has only the two entries M(ξ) of Sw' and Sv',
    so L1 is returned as flat indices into L and their values.  Shapes: L0
    (n_sub, 8n, 8n); indices (k,) into the flattened L0; values (k,).
    """
    n = model.points
    _, D, _ = _chebyshev(n)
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


def _fundamental(model: TransferModel, lam: float) -> FloatArray:
    return _collocation_solve(model, lam, None)[0]


def _collocation_solve(
    model: TransferModel, lam: float, forcing: FloatArray | None
) -> tuple[FloatArray, FloatArray | None]:
    """Fundamental matrices and, for k ``forcing`` columns f (n_sub, points, 8, k), the
    particular solutions of y' = A y + f with y(a) = 0 on each sub-element.

    Returns Y (n_sub, points, 8, 8) and y_p (n_sub, points, 8, k), or None.
    """
    L0, flat, values = model.pencil
    n_sub, size, _ = L0.shape
    L = L0.copy()
    L.reshape(-1)[flat] -= lam * values
    loads = 0 if forcing is None else forcing.shape[-1]
    rhs = np.zeros((n_sub, size, 8 + loads))
    rhs[:, :8, :8] = np.eye(8)
    if forcing is not None:
        f = forcing.copy()
        f[:, 0] = 0.0  # node 0 carries y(a) = 0
        rhs[:, :, 8:] = f.reshape(n_sub, size, loads)
    solution = np.linalg.solve(L, rhs)
    Y = np.asarray(solution[:, :, :8].reshape(n_sub, model.points, 8, 8), dtype=float)
    if forcing is None:
        return Y, None
    return Y, np.asarray(solution[:, :, 8:].reshape(n_sub, model.points, 8, loads), dtype=float)


def _element_stiffness(T: FloatArray) -> FloatArray:
    """Dynamic stiffness of each sub-element from its transfer matrix T; (n_sub, 8, 8).

    Order of the end displacements: (W, W', V, V') at the left, then at the right.
    """
    n_sub = T.shape[0]
    eye = np.eye(8)
    G = np.concatenate([np.broadcast_to(eye[_DISPLACEMENT], (n_sub, 4, 8)), T[:, _DISPLACEMENT, :]], axis=1)
    # the conjugate end forces with the signs of Eqs. (5)–(12): Sw, −Mw, Sv, −Mv at the left,
    # −Sw, Mw, −Sv, Mv at the right
    left, right = np.zeros((4, 8)), np.zeros((4, 8))
    for forces, quantities in ((left, _NODAL[0]), (right, _NODAL[1])):
        for q in quantities:
            forces[q.nodal, q.conjugate] = q.sign
    F = np.concatenate([np.broadcast_to(left, (n_sub, 4, 8)), right @ T], axis=1)
    Dyn = F @ np.linalg.inv(G)
    return np.asarray(0.5 * (Dyn + np.swapaxes(Dyn, 1, 2)), dtype=float)


def _global_stiffness(model: TransferModel, ends: Ends, lam: float) -> FloatArray:
    """S K(λ) S: the assembled dynamic stiffness (springs added, rigid dofs removed),
    congruence-scaled by a fixed diagonal S.

    S = diag(K_static)^(-1/2) of the free sub-elements balances the mixed
    displacement/slope scales (entries ~B/h³ against ~B/h).  A fixed congruence
    keeps the inertia (Sylvester) and the monotone eigenvalue branches, and makes
    the branch that crosses zero far less sensitive to round-off.
    """
    K, _ = _assembled(model.fundamental(lam), BeamOperator.of(model.beam).point_terms(ends), lam, model.elements + 1)
    scale = _static_scale(model, ends)
    return np.asarray(K * scale[:, None] * scale[None, :], dtype=float)


def _static_scale(model: TransferModel, ends: Ends) -> FloatArray:
    """The congruence scale S of :func:`_global_stiffness`, kept on the model per ends."""
    hit = model.cache.get(("static scale", ends.beta))
    if hit is not None:
        return hit
    free = PointTerms.of(Ends(beta=(0.0,) * 8), np.zeros(8), np.zeros(8))
    K, _ = _assembled(model.fundamental(0.0), free, 0.0, model.elements + 1)
    keep = np.ones(K.shape[0], dtype=bool)
    keep[_boundary_dofs(model.elements + 1)[np.isinf(ends.beta)]] = False
    scale = 1.0 / np.sqrt(np.abs(np.diag(K))[keep])
    model.cache[("static scale", ends.beta)] = scale
    return scale


def _assembled(Y: FloatArray, terms: PointTerms, lam: float, n_nodes: int) -> tuple[FloatArray, NDArray[np.bool_]]:
    """The global dynamic stiffness at λ with the point terms on the boundary quantities (the
    springs and the end bodies' k − λm), held dofs removed."""
    k = _element_stiffness(Y[:, -1])
    K = np.zeros((4 * n_nodes, 4 * n_nodes))
    for e in range(n_nodes - 1):
        s = slice(4 * e, 4 * e + 8)
        K[s, s] += k[e]
    dofs = _boundary_dofs(n_nodes)
    K[dofs, dofs] += terms.dynamic(lam)
    keep = np.ones(K.shape[0], dtype=bool)
    keep[dofs[terms.held]] = False
    return K[np.ix_(keep, keep)], keep


def _end_point_terms(beam: Beam, lam: float) -> FloatArray | None:
    """k − λ m on the boundary quantities of the beam's end bodies (None without them)."""
    if not beam.end_masses:
        return None
    stiffness, mass = BeamOperator.of(beam).end_terms()
    return np.asarray(stiffness - lam * mass, dtype=float)


def _boundary_dofs(n_nodes: int) -> NDArray[np.int_]:
    """Global index of each boundary quantity i = 1..8: the end node's nodal value (W, W', V, V')."""
    node = (0, n_nodes - 1)
    return np.array([4 * node[q.end] + q.nodal for q in BOUNDARY_QUANTITIES])


def model_for(beam: Beam, lam_max: float, points: int = _COLLOCATION) -> TransferModel:
    """Sub-elements short enough that none has a clamped–clamped eigenvalue below ``lam_max``.

    Comparison with the uniform beam (Rayleigh quotient) gives, for a
    sub-element of length h, Λcc ≥ β1²/h² · √(bmin/mmax); we ask for
    Λcc ≥ MARGIN · √lam_max.  They are also no longer than 4 decay lengths of a tension's
    or a spring's boundary layer (:attr:`BeamOperator.boundary_layer`), which the collocation
    resolves to rounding.  Sub-elements never straddle a breakpoint.
    """
    bmin, _, _, mmax = beam.rigidity_bounds
    h_max = min(0.5, 4.0 * BeamOperator.of(beam).boundary_layer)
    if lam_max > 0:
        h_max = min(h_max, _BETA1_CC * (bmin / mmax) ** 0.25 / np.sqrt(_MARGIN * np.sqrt(lam_max)))
    panels = sorted({0.0, 1.0, *beam.breakpoints, *beam.coefficient_panels})
    if len(panels) + 1.0 / h_max > MAX_SUBELEMENTS:
        raise ConvergenceError(
            f"the frequency {np.sqrt(max(lam_max, 0.0)):.3g} needs sub-elements of {h_max:.2g} of the span, more "
            f"than {MAX_SUBELEMENTS}: it lies beyond the transfer method's reach on this beam"
        )
    edges = [0.0]
    for a, b in zip(panels[:-1], panels[1:], strict=True):
        pieces = max(1, int(np.ceil((b - a) / h_max)))
        edges.extend(list(a + (b - a) * np.arange(1, pieces + 1) / pieces))
    return TransferModel(beam, np.array(edges), points)


#: The most sub-elements a transfer model may have (the multiple-shooting system is dense: 8 rows
#: a sub-element, 1.2 GB at the cap); a frequency that needs more is out of reach.
MAX_SUBELEMENTS = 1_500


def highest_frequency(beam: Beam) -> float:
    """The largest ϖ (or Λ) whose transfer model stays within :data:`MAX_SUBELEMENTS`
    sub-elements (the inverse of :func:`model_for`'s length rule)."""
    bmin, _, _, mmax = beam.rigidity_bounds
    h = 1.0 / MAX_SUBELEMENTS
    return float((_BETA1_CC * (bmin / mmax) ** 0.25 / h) ** 2 / _MARGIN)


def count_below(beam: Beam, ends: Ends, frequency: float) -> int:
    """Number of natural frequencies strictly below ``frequency`` (Wittrick–Williams).

    Parameters
    ----------
    beam, ends
        The beam and its end restraints.
    frequency
        Λ.

    Returns
    -------
    int
        The number of natural frequencies below Λ (Wittrick–Williams).

    Examples
    --------
    >>> count_below(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), 10.0)  # 3.516 twice
    2
    """
    lam = float(frequency) ** 2
    if lam == 0:
        return 0
    model = model_for(beam, lam)
    return _negative_count(_global_stiffness(model, ends, lam))


def count_below_zero(beam: Beam, ends: Ends) -> int:
    """Number of modes with Λ² < 0 (Wittrick–Williams at λ = 0: the static stiffness's negative
    eigenvalues; no sub-element has a clamped–clamped mode below 0)."""
    model = model_for(beam, 1.0)
    K, _ = _assembled(model.fundamental(0.0), BeamOperator.of(beam).point_terms(ends), 0.0, model.elements + 1)
    scale = _static_scale(model, ends)
    values = np.linalg.eigvalsh(K * scale[:, None] * scale[None, :])
    return int(np.sum(values < -1e-10 * np.max(np.abs(values))))  # zero modes' round-off is not negative


def _negative_count(K: FloatArray) -> int:
    return int(np.sum(np.linalg.eigvalsh(K) < 0))


def _upper_bound(beam: Beam, count: int) -> float:
    """λ_count ≤ (bmax/mmin) λ_⌈count/2⌉ of a uniform clamped–clamped beam (min–max comparison)."""
    _, bmax, mmin, _ = beam.rigidity_bounds
    k = -(-count // 2)
    return float((bmax / mmin) * ((k + 0.6) * np.pi) ** 4)


def transfer_roots(beam: Beam, ends: Ends, count: int) -> tuple[FloatArray, TransferModel]:
    """The first ``count`` eigenvalues λ = Λ² on their branches of K(λ), and the model used.

    Their accuracy is that of the branch (ε‖K‖ absolute); :func:`_rayleigh_refined`
    turns them into the returned roots and gives their error estimates.

    One sub-element model, valid up to a rigorous upper bound of λ_count,
    serves every root.  The count is bisected (geometrically towards 0, where
    soft springs put roots of 1e-8) until each bracket holds one root, or
    holds a cluster narrower than 1e-13 relative (an exact degeneracy).
    """
    rigid = BeamOperator.of(beam).rigid_count(ends)
    hi = _upper_bound(beam, count)
    if count_below(beam, ends, np.sqrt(hi)) < count:
        raise ConvergenceError(f"transfer-matrix count found fewer than {count} modes below the bound {hi:g}")
    # tighten the bound (each count uses a model valid at its own λ), so fewer sub-elements serve
    while hi > 0 and count_below(beam, ends, np.sqrt(hi / 2)) >= count:
        hi /= 2
    model = model_for(beam, hi)

    def counted(lam: float) -> int:
        return _negative_count(_global_stiffness(model, ends, lam))

    n_hi = counted(hi)
    stack = [(0.0, hi, rigid, n_hi)]
    brackets: list[tuple[float, float, int, int]] = []
    while stack:
        lo, up, n_lo, n_up = stack.pop()
        if n_up <= n_lo or n_lo >= count:
            continue
        if n_up - n_lo == 1 or up - lo <= 1e-13 * up:
            brackets.append((lo, up, n_lo, n_up))
            continue
        if lo == 0.0:
            mid = up / 8
        elif up / lo > 4:
            mid = float(np.sqrt(lo * up))
        else:
            mid = 0.5 * (lo + up)
        n_mid = counted(mid)
        stack.append((mid, up, n_mid, n_up))
        stack.append((lo, mid, n_lo, n_mid))
    values = [0.0] * rigid
    for lo, up, n_lo, n_up in sorted(brackets):
        values += [_close_bracket(model, ends, lo, up, n_lo)] * (n_up - n_lo)
    return np.array(values[:count]), model


def _branch(model: TransferModel, ends: Ends, lam: float, index: int) -> float:
    """The index-th smallest eigenvalue of K(λ): continuous and decreasing in λ
    (dK/dλ is negative definite), so it crosses zero exactly at the index-th root."""
    return float(np.linalg.eigvalsh(_global_stiffness(model, ends, lam))[index])


def _close_bracket(model: TransferModel, ends: Ends, lo: float, up: float, index: int) -> float:
    """The root of the index-th branch in (lo, up), which the count says holds it.

    Where round-off makes the count and the branch disagree (the branch does not
    change sign: a root within the noise of K, e.g. near-rigid modes of soft
    springs), the bracket's geometric middle is returned; the Rayleigh refinement
    of :func:`_rayleigh_refined` then finds the root from the states there.
    """
    if lo == 0.0:
        lo = up * 1e-14  # K(0) is singular when rigid motions exist; the root is above this

    def branch(lam: float) -> float:
        return _branch(model, ends, lam, index)

    f_lo, f_up = branch(lo), branch(up)
    if f_lo * f_up > 0:
        return float(np.sqrt(lo * up))
    return float(scipy.optimize.brentq(branch, lo, up, xtol=1e-300, rtol=4 * _EPS, maxiter=200))


def transfer_modes(beam: Beam, ends: Ends, count: int, tolerance: float) -> Modes:
    """:func:`~pretwist.modes.natural_frequencies` with ``method="transfer"``.

    ``tolerance`` is not a resolution knob here: roots are closed to machine
    precision and the collocation is fixed; the error estimate says what was reached.

    Parameters
    ----------
    beam, ends
        The beam and its end restraints.
    count
        Number of modes.
    tolerance
        The largest relative error estimate accepted.

    Returns
    -------
    Modes

    Examples
    --------
    >>> modes = transfer_modes(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), 2, 1e-11)
    >>> np.round(modes.frequencies, 8)
    array([3.51601527, 3.51601527])
    """
    rigid = BeamOperator.of(beam).rigid_count(ends)
    if beam.is_rotating and count_below_zero(beam, ends) > 0:  # only spin softening can make it indefinite
        raise UnstableError(
            "the beam is statically unstable: its dynamic stiffness at Lambda = 0 has a negative eigenvalue "
            "(spin softening or the end masses' softening exceed the stiffness); it has no natural frequency "
            "at these conditions"
        )
    lam, model = transfer_roots(beam, ends, count)
    lam, lam_error = _rayleigh_refined(model, ends, lam, rigid)
    relative = lam_error / (2 * np.maximum(lam, np.finfo(float).tiny))  # on Λ, not Λ²
    if np.any(relative[rigid:] > max(tolerance, _REFUSAL)):
        worst = int(np.argmax(relative))
        raise ConvergenceError(
            f"the transfer-matrix method reached only {relative[worst]:.2g} relative on "
            f"Lambda^2 = {lam[worst]:.6g} (mode {worst + 1}), above the tolerance {tolerance:g}; "
            "use method='galerkin'"
        )
    freq = np.sqrt(np.maximum(lam, 0.0))
    error = np.zeros_like(freq)
    positive = freq > 0
    error[positive] = lam_error[positive] / (2 * freq[positive])
    return Modes(
        beam=beam,
        ends=ends,
        frequencies=np.asarray(freq, dtype=float),
        error_estimate=np.asarray(error, dtype=float),
        rigid_body_modes=rigid,
        method="transfer",
        resolution=f"{model.elements} sub-elements, {model.points} collocation points each",
        _shapes=transfer_shapes(ends, lam, error, model, rigid),
    )


def _rayleigh_refined(model: TransferModel, ends: Ends, lam: FloatArray, rigid: int) -> tuple[FloatArray, FloatArray]:
    """Roots refined by the Rayleigh quotient of the method's own mode shapes, with honest errors.

    A root closed on an eigenvalue branch of K(λ) carries the absolute round-off
    of K (ε‖K‖, amplified by the collocation solve), which is large relative to
    a near-rigid root of soft springs (λ ~ 1e-8) or to the O(1/β) share of a
    stiff spring.  The Rayleigh quotient of the null state at the root, with
    the energies summed by quadrature of positive terms (∫ mᵀ C m + Σ βᵢ qᵢ²
    over ∫ M (W² + V²)), has relative accuracy, and its error is second order
    in the state's.  Groups of close roots are refined together (Rayleigh–Ritz).
    One pass from the branch roots, then two from the refined roots: three times
    the changes of those two plus the difference from the finer-collocation model,
    plus a round-off floor, make the error estimate.
    """
    lam = lam.copy()
    check = TransferModel(model.beam, model.edges, _CHECK_COLLOCATION)
    lam[rigid:] = _rayleigh_ritz(model, ends, lam[rigid:])  # from the branch roots
    change = np.zeros_like(lam)
    for _ in range(2):  # from the states at the refined roots: their spread is part of the error
        previous = lam.copy()
        lam[rigid:] = _rayleigh_ritz(model, ends, lam[rigid:])
        change += np.abs(lam - previous)
    fine = lam.copy()
    fine[rigid:] = _rayleigh_ritz(check, ends, lam[rigid:])
    change += np.abs(fine - lam)
    # three times the measured scatter (the true error is one more draw of the same noise: the
    # sweep, benchmarks/adversarial.py, found it up to 1.1 times one measure), plus the floor of
    # the collocation states' round-off (G⁻¹ and the solve amplify ε)
    estimate = 3.0 * change + _ROUNDOFF * np.abs(lam)
    estimate[:rigid] = 0.0
    return lam, estimate


def _rayleigh_ritz(model: TransferModel, ends: Ends, lam: FloatArray) -> FloatArray:
    """Rayleigh–Ritz values of the null states at ``lam`` (ascending, > 0), group by group."""
    out = lam.copy()
    xi = model.stations()
    weight = quadrature_weights(model)
    coefficients = BeamOperator.of(model.beam).at(xi)
    m_xi = coefficients.M
    # the energies of the operator (its weak form in the state's fields), summed by quadrature
    strain_terms = [
        (weight * c, STATE_INDEX[a], STATE_INDEX[b]) for c, a, b in stiffness_terms(coefficients, bending="moment")
    ]
    terms = BeamOperator.of(model.beam).point_terms(ends)
    weighted_mass = (weight * m_xi).ravel()
    bmin, _, _, mmax = model.beam.rigidity_bounds
    near_rigid = 5.0 * bmin / mmax  # 1% of the free-free beam's first elastic λ (≥ 500 bmin/mmax)
    motions = BeamOperator.of(model.beam).rigid_motions(ends)
    rigid = rigid_states(model, motions) if any(m.shape[0] for m in motions.values()) else np.zeros((0,))


    def mass_product(a: FloatArray, b: FloatArray) -> FloatArray:
        """Eq. (44)'s product of states (m, n_sub, points, 8); (m_a, m_b)."""
        return _state_mass_product(a, b, weighted_mass, terms)

    if rigid.shape[0]:
        rigid_inverse_gram = np.linalg.inv(mass_product(rigid, rigid))
    start = 0
    while start < lam.size:
        stop = start + 1
        # group close roots, and all near-rigid ones (λ ≪ the first free-free elastic one) together
        while stop < lam.size and lam[stop] + near_rigid <= 1.01 * (lam[stop - 1] + near_rigid):
            stop += 1
        at = float(np.mean(lam[start:stop]))
        states = null_states(model, ends, at, stop - start)
        # a lone root: shift at it; a group: just below it, so no member dominates the block
        shift = at if stop - start == 1 else 0.99 * float(lam[start])
        for step in range(3):
            if rigid.shape[0]:  # the exact rigid modes are eigenvectors: project them out (mass product)
                overlap = mass_product(states, rigid) @ rigid_inverse_gram
                states = states - np.einsum("ij,jspk->ispk", overlap, rigid)
            if step == 2:
                break
            # one step of shifted inverse iteration on the continuous problem, (L − σM) y₁ = M y₀:
            # it damps the round-off that the null vector of K(λ) leaves in near-null directions
            forcing = np.zeros(xi.shape + (8, stop - start))
            forcing[..., 3, :] = np.moveaxis(states[..., 0] * m_xi, 0, -1)
            forcing[..., 7, :] = np.moveaxis(states[..., 4] * m_xi, 0, -1)
            # an end mass's share of M y₀ is an end force mᵢ qᵢ(y₀), seen through its spring (Eq. 13)
            end_forces = (ends.gamma2 * terms.mass)[:, None] * _end_quantities(states).T
            try:
                point = terms.stiffness - shift * terms.mass
                states = _shooting_solve(model, ends, shift, forcing, end_forces, point=point)
            except np.linalg.LinAlgError:  # the shift is a root of the discrete model to the last bit
                nudged = shift * (1.0 - 1e-9)  # (inverse iteration still amplifies the mode 1e9-fold)
                point = terms.stiffness - nudged * terms.mass
                states = _shooting_solve(model, ends, nudged, forcing, end_forces, point=point)
            orthonormal = np.linalg.inv(np.linalg.cholesky(mass_product(states, states)))
            states = np.einsum("ij,jspk->ispk", orthonormal, states)
        ends_q = _end_quantities(states)  # (m, 8)
        strain = _energy_gram(strain_terms, states, states) + terms.strain(ends_q, ends_q)
        kinetic = mass_product(states, states)
        if stop - start == 1:
            out[start] = strain[0, 0] / kinetic[0, 0]
        else:
            out[start:stop] = np.sort(scipy.linalg.eigh(strain, kinetic, eigvals_only=True))
        start = stop
    return out


def _energy_gram(terms: Sequence[tuple[FloatArray, int, int]], a: FloatArray, b: FloatArray) -> FloatArray:
    """Σ over the terms (weight, i, j) of Σ weight yₐ[i] y_b[j] for states (m, n_sub, points, 8)."""
    out = np.zeros((a.shape[0], b.shape[0]))
    for weight, i, j in terms:
        out += np.einsum("isp,jsp,sp->ij", a[..., i], b[..., j], weight)
    return out


def _end_quantities(states: FloatArray) -> FloatArray:
    """The boundary quantities i = 1..8 of states (m, n_sub, points, 8); (m, 8)."""
    return end_quantities(states[:, 0, 0], states[:, -1, -1])


def _state_mass_product(a: FloatArray, b: FloatArray, weighted_mass: FloatArray, terms: PointTerms) -> FloatArray:
    """The mass product of Eq. (44) (:func:`pretwist.operator.mass_product`) of states
    (m, n_sub, points, 8) at the collocation stations, with M times the weights (n_sub·points,)."""

    def fields(y: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        flat = y.reshape(y.shape[0], -1, 8)
        return flat[..., 0], flat[..., 4], _end_quantities(y)

    return mass_product(fields(a), fields(b), weighted_mass, np.where(terms.held, 0.0, terms.mass))


def null_states(model: TransferModel, ends: Ends, lam: float, multiplicity: int) -> FloatArray:
    """States y at the collocation stations of the modes at ``lam``; (m, n_sub, points, 8)."""
    Y = model.fundamental(lam)
    n_nodes = model.elements + 1
    reduced, keep = _assembled(Y, BeamOperator.of(model.beam).point_terms(ends), lam, n_nodes)
    # null vectors of the scaled S K S (balanced, so "smallest eigenvalue" means "null"), d = S u
    scale = _static_scale(model, ends)
    w, v = np.linalg.eigh(reduced * scale[:, None] * scale[None, :])
    order = np.argsort(np.abs(w))[:multiplicity]
    full = np.zeros((multiplicity, 4 * n_nodes))
    full[:, keep] = (v[:, order] * scale[:, None]).T
    states = np.empty((multiplicity, model.elements, model.points, 8))
    eye = np.eye(8)
    for e in range(model.elements):
        T = Y[e, -1]
        G = np.concatenate([eye[_DISPLACEMENT], T[_DISPLACEMENT]], axis=0)
        d = full[:, 4 * e : 4 * e + 8]  # (m, 8): left (W, W', V, V'), right
        y0 = np.linalg.solve(G, d.T).T  # (m, 8)
        states[:, e] = np.einsum("pij,mj->mpi", Y[e], y0)
    return states


def rigid_states(model: TransferModel, motions: dict[Plane, FloatArray]) -> FloatArray:
    """States of the rigid motions a + bξ; (n_rigid, n_sub, points, 8)."""
    xi = model.stations()
    rows = []
    for plane in (Plane.Z, Plane.Y):
        offset = 4 * plane.index  # the plane's (value, slope) rows of the state
        basis = motions[plane]
        for a, b in basis if basis.shape[0] < 2 else np.eye(2):
            y = np.zeros(xi.shape + (8,))
            y[..., offset] = a + b * xi
            y[..., offset + 1] = b
            rows.append(y)
    return np.array(rows).reshape((len(rows),) + xi.shape + (8,))


def quadrature_weights(model: TransferModel) -> FloatArray:
    """Clenshaw–Curtis weights of the collocation stations over [0, 1]; (n_sub, points)."""
    _, _, w = _chebyshev(model.points)
    h = np.diff(model.edges)
    return np.asarray(0.5 * h[:, None] * w[None, :], dtype=float)


def interpolate(model: TransferModel, values: FloatArray, xi: FloatArray) -> FloatArray:
    """Barycentric interpolation of collocation values (…, n_sub, points) to ``xi``."""
    x, _, _ = _chebyshev(model.points)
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
    beam: Beam, ends: Ends, lam: float, boundary: FloatArray, loads: HarmonicLoads, tolerance: float
) -> tuple[Callable[[FloatArray], tuple[FloatArray, FloatArray]], float]:
    """The steady harmonic solution at λ = ϖ², without modal truncation, and its error estimate.

    Solves y' = A(ξ; λ) y + f, f = (0, 0, 0, P̂, 0, 0, 0, Q̂), with B0 y(0) + B1 y(1) = F̂ (the
    conditions 5–12 at amplitude level), by multiple shooting: the unknowns are the
    states at the start of every sub-element and at ξ = 1, linked by the sub-element
    transfer matrices and particular solutions, and by the shear jumps P̂ₖ, Q̂ₖ at point
    loads.  The sub-elements are those of :func:`model_for` (short against ϖ and
    against the variation of the laws), cut at point loads.  Each pass solves at
    two collocation degrees; if they differ by more than ``tolerance`` times the
    peak |Ŵ|, |V̂| on a check grid, every sub-element is halved.  The finer
    solution is returned with that difference plus a round-off floor of 1024 ε
    times the peak as its estimate.
    Returns a function ξ ↦ (Ŵ, V̂) and the estimate of its max-norm error.
    """
    rhs_boundary, jumps = _point_loads(ends, boundary, [(p.at, p.P, p.Q) for p in loads.points])
    edges = np.concatenate([model_for(beam, max(lam, 1.0)).edges, [at for at, _, _ in jumps]])
    states, estimate, _ = _converged_states(beam, ends, lam, rhs_boundary[:, None], loads, jumps, tolerance, edges)

    def evaluate(x: FloatArray) -> tuple[FloatArray, FloatArray]:
        values = states(x)
        return values[0, 0], values[0, 4]

    return evaluate, float(estimate[0])


def boundary_states(
    beam: Beam, ends: Ends, lam: float, boundary: FloatArray, tolerance: float
) -> tuple[Callable[[FloatArray], FloatArray], float]:
    """The field with boundary values ``boundary`` (F̂, 8) that satisfies the state equation at
    λ (no loads), by the multiple shooting of :func:`harmonic_state`: at λ = 0 it is Σᵢ gᵢ F̂ᵢ,
    the shifting functions' combination; at λ = −σ² < 0 their shifted twin, which exists for
    every beam (K + σ²M is positive definite).  Returns ξ ↦ the eight states (8, n_xi) and the
    max-norm error estimate of W and V."""
    edges = model_for(beam, max(abs(lam), 1.0)).edges
    states, estimate, _ = _converged_states(
        beam, ends, lam, np.asarray(boundary, dtype=float)[:, None], None, [], tolerance, edges
    )

    def evaluate(x: FloatArray) -> FloatArray:
        return np.asarray(states(x)[0])

    return evaluate, float(estimate[0])


def _point_loads(
    ends: Ends, boundary: FloatArray, points: Sequence[tuple[float, float, float]]
) -> tuple[FloatArray, list[tuple[float, float, float]]]:
    """Point loads (at, P, Q) as boundary values and shear jumps: a load at an end is the end
    force F*, so F̄ gains γ2 times it (Eq. 13); the others are jumps of Sw, Sv at ``at``."""
    rhs_boundary = np.asarray(boundary, dtype=float).copy()
    g2 = ends.gamma2
    jumps = []
    for at, p_w, q_v in points:
        if at in (0.0, 1.0):  # the end forces: F* on the translations W(end), V(end)
            for q in BOUNDARY_QUANTITIES:
                if q.end == at and q.kind is QuantityKind.TRANSLATION:
                    i = q.index - 1
                    rhs_boundary[i] += g2[i] * (p_w if q.plane is Plane.Z else q_v)
        else:
            jumps.append((at, p_w, q_v))
    return rhs_boundary, jumps


def static_point_states(
    beam: Beam, ends: Ends, points: Sequence[tuple[float, float, float]], tolerance: float
) -> tuple[Callable[[FloatArray], FloatArray], FloatArray]:
    """The static states under each point load (at, P, Q) alone, by the general path of
    :func:`static_states` with the load's shear jump (or end force).

    Returns a function ξ ↦ states (k, 8, n_xi) for the k loads, and each one's max-norm
    error estimate of W and V (k,).
    """
    solutions = []
    for point in points:
        rhs_boundary, jumps = _point_loads(ends, np.zeros(8), [point])
        edges = np.concatenate([model_for(beam, 1.0).edges, [at for at, _, _ in jumps]])
        advice = "the laws, tension or springs vary too fast for the static solver"
        solutions.append(
            _converged_states(beam, ends, 0.0, rhs_boundary[:, None], None, jumps, tolerance, edges, advice)[:2]
        )

    def evaluate(x: FloatArray) -> FloatArray:
        return np.concatenate([states(x) for states, _ in solutions], axis=0)

    return evaluate, np.concatenate([estimate for _, estimate in solutions])


def static_states(
    beam: Beam, ends: Ends, rhs_boundary: FloatArray, tolerance: float
) -> tuple[Callable[[FloatArray], FloatArray], FloatArray, FloatArray]:
    """The static states for k sets of boundary values, by the general boundary-value path.

    Solves the operator's state equation at λ = 0 (:func:`pretwist.operator.state_matrix`,
    with its tension and springs) with B0 y(0) + B1 y(1) = F̂ for each column of
    ``rhs_boundary`` (8, k), by the multiple shooting of :func:`harmonic_state`, refined
    until two collocation degrees agree to ``tolerance`` of each column's peak.
    Returns a function ξ ↦ states (k, 8, n_xi), the max-norm error estimate of each
    column's W and V (k,), and error estimates of the end states (k, 8, 2).
    """
    edges = model_for(beam, 1.0).edges
    advice = "the laws, tension or springs vary too fast for the static solver"
    return _converged_states(beam, ends, 0.0, rhs_boundary, None, [], tolerance, edges, advice)


def _converged_states(
    beam: Beam,
    ends: Ends,
    lam: float,
    rhs_boundary: FloatArray,
    loads: HarmonicLoads | None,
    jumps: Sequence[tuple[float, float, float]],
    tolerance: float,
    edges: FloatArray,
    advice: str = "use method='modal' or a looser tolerance",
) -> tuple[Callable[[FloatArray], FloatArray], FloatArray, FloatArray]:
    """Multiple shooting at two collocation degrees, halving every sub-element until they agree.

    If the two differ by more than ``tolerance`` times a column's peak |W|, |V| on a
    check grid, every sub-element is halved (at most :data:`_HARMONIC_PASSES` times).
    The finer solution is returned, with that difference plus a round-off floor of
    1024 ε times the peak as each column's estimate; the same for every component of
    the end states y(0), y(1) (k, 8, 2).
    """
    edges = np.unique(edges)
    check = np.linspace(0.0, 1.0, 201)
    for _ in range(_HARMONIC_PASSES):
        coarse = _harmonic_solve(TransferModel(beam, edges, _COLLOCATION), ends, lam, rhs_boundary, loads, jumps)
        fine = _harmonic_solve(TransferModel(beam, edges, _CHECK_COLLOCATION), ends, lam, rhs_boundary, loads, jumps)
        yc, yf = coarse(check)[:, [0, 4]], fine(check)[:, [0, 4]]  # (k, 2, n)
        peak = np.maximum(np.max(np.abs(yf), axis=(1, 2)), np.finfo(float).tiny)
        difference = np.max(np.abs(yc - yf), axis=(1, 2))
        # the floor: at round-off level the two solutions are two draws of the same noise, and the
        # sweep (benchmarks/adversarial.py) found errors up to 1.0 times their difference there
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
    model: TransferModel,
    ends: Ends,
    lam: float,
    rhs_boundary: FloatArray,
    loads: HarmonicLoads | None,
    jumps: Sequence[tuple[float, float, float]],
) -> Callable[[FloatArray], FloatArray]:
    """One multiple-shooting solve of :func:`harmonic_state` on ``model``, for the columns of
    ``rhs_boundary`` (8, k) under the same loads; returns ξ ↦ states (k, 8, n_xi)."""
    xi = model.stations()
    columns = rhs_boundary.shape[1]
    forcing = np.zeros(xi.shape + (8, columns))
    if loads is not None:
        forcing[..., 3, :] = loads.P(xi)[..., None]
        forcing[..., 7, :] = loads.Q(xi)[..., None]
    point = _end_point_terms(model.beam, lam)  # end masses: k − λ m on their quantities
    states = _shooting_solve(model, ends, lam, forcing, rhs_boundary, jumps, point=point)  # (k, n_sub, points, 8)

    def evaluate(x: FloatArray) -> FloatArray:
        return interpolate(model, np.moveaxis(states, -1, 1), x)

    return evaluate


def _shooting_solve(
    model: TransferModel,
    ends: Ends,
    lam: float,
    forcing: FloatArray,
    rhs_boundary: FloatArray,
    jumps: Sequence[tuple[float, float, float]] = (),
    point: FloatArray | None = None,
) -> FloatArray:
    """Solve y' = A(ξ; λ) y + f with B0 y(0) + B1 y(1) = F̂ by multiple shooting, for k columns.

    ``forcing`` (n_sub, points, 8, k), ``rhs_boundary`` (8, k); ``jumps`` are shear jumps
    (at, P, Q) at interior edges, added to every column.  The unknowns are the states at
    every edge, linked by the sub-element transfer matrices and particular solutions.
    Returns the states (k, n_sub, points, 8).
    """
    edges = model.edges
    Y, particular = _collocation_solve(model, lam, forcing)
    assert particular is not None  # (n_sub, points, 8, k)
    n = model.elements
    k_cols = forcing.shape[-1]
    size = 8 * (n + 1)
    A = np.zeros((size, size))
    b = np.zeros((size, k_cols))
    eye = np.eye(8)
    for k in range(n):
        rows = slice(8 * k, 8 * k + 8)
        A[rows, 8 * (k + 1) : 8 * (k + 2)] = eye
        A[rows, 8 * k : 8 * k + 8] = -Y[k, -1]
        b[rows] = particular[k, -1]
        if k + 1 < n:
            for at, p_w, q_v in jumps:
                if at == edges[k + 1]:
                    b[8 * k + 3] += p_w
                    b[8 * k + 7] += q_v
    b0, b1 = ends.boundary_matrices()
    if point is not None:  # a point stiffness on quantity i joins its spring: γ1 q + γ2 k q − γ2 force
        b0, b1 = b0.copy(), b1.copy()
        g2 = ends.gamma2
        for q in BOUNDARY_QUANTITIES:
            (b0, b1)[q.end][q.index - 1, q.state] += g2[q.index - 1] * point[q.index - 1]
    rows = slice(8 * n, 8 * n + 8)
    A[rows, 0:8] = b0
    A[rows, 8 * n : 8 * n + 8] = b1
    b[rows] = rhs_boundary
    # balance the rows before solving (transfer and boundary rows have different scales)
    scale = 1.0 / np.maximum(np.max(np.abs(A), axis=1), np.finfo(float).tiny)
    starts = np.linalg.solve(A * scale[:, None], b * scale[:, None]).reshape(n + 1, 8, k_cols)
    states = np.einsum("spij,sjk->kspi", Y, starts[:n]) + np.moveaxis(particular, -1, 0)
    return np.asarray(states, dtype=float)


# --- mode shapes, under the conventions of the Galerkin ones --------------------------------------


def transfer_shapes(ends: Ends, lam: FloatArray, error: FloatArray, model: TransferModel, rigid: int) -> _Shapes:
    """Mode shapes of :mod:`pretwist.transfer`, under the same conventions as the Galerkin ones."""
    blocks: list[FloatArray] = []
    clusters: list[tuple[int, int]] = []
    if rigid:
        blocks.append(rigid_states(model, BeamOperator.of(model.beam).rigid_motions(ends)))
    freq = np.sqrt(np.maximum(lam, 0.0))
    i = rigid
    while i < lam.size:
        j = i + 1
        while j < lam.size and _same_frequency(freq[i], freq[j], error[i], error[j]):
            j += 1
        blocks.append(null_states(model, ends, float(np.mean(lam[i:j])), j - i))
        if j - i > 1:
            clusters.append((i, j))
        i = j
    states = np.concatenate(blocks, axis=0)  # (n, n_sub, points, 8)
    # the mass product of the operator (Eq. 44), at the collocation stations
    operator = BeamOperator.of(model.beam)
    weighted_mass = (quadrature_weights(model) * operator.at(model.stations()).M).ravel()
    terms = operator.point_terms(ends)

    def mass_gram(block: FloatArray) -> FloatArray:  # with the end masses' terms (Eq. 44 with them)
        return _state_mass_product(block, block, weighted_mass, terms)

    def share_w(block: FloatArray) -> FloatArray:  # ∫ M Wₐ W_b: the W plane's share
        w = block.reshape(block.shape[0], -1, 8)[..., 0]
        return np.asarray((w * weighted_mass) @ w.T, dtype=float)

    # mass-orthonormalise: rigid motions among themselves, each cluster among itself, scale the rest
    groups = ([(0, rigid)] if rigid else []) + clusters
    grouped = {k for a, b in groups for k in range(a, b)}
    groups += [(k, k + 1) for k in range(lam.size) if k not in grouped]
    for a, b in groups:
        chol = np.linalg.cholesky(mass_gram(states[a:b]))
        states[a:b] = np.einsum("ij,j...->i...", np.linalg.inv(chol), states[a:b])
    for a, b in clusters:
        share = share_w(states[a:b])
        _, rotation = np.linalg.eigh(share)
        states[a:b] = np.einsum("ji,j...->i...", rotation[:, ::-1], states[a:b])
    shapes = _TransferShapes(model, states)
    s = shapes(_SIGN_GRID)
    amplitude = s.W**2 + s.V**2
    for n in range(states.shape[0]):
        k = int(np.argmax(amplitude[n] >= (1 - 1e-9) * amplitude[n].max()))
        dominant = s.W[n, k] if abs(s.W[n, k]) >= abs(s.V[n, k]) else s.V[n, k]
        if dominant < 0:
            states[n] = -states[n]
    return _TransferShapes(model, states)


@dataclass(frozen=True)
class _TransferShapes:
    model: TransferModel
    states: FloatArray  # (n_modes, n_sub, points, 8)

    def __call__(self, xi: FloatArray, derived: bool = True) -> ModeShapes:
        values = interpolate(self.model, np.moveaxis(self.states, -1, 0), xi)
        return ModeShapes(
            W=values[0], V=values[4], slope_W=values[1], slope_V=values[5],
            moment_W=values[2], moment_V=values[6], shear_W=values[3], shear_V=values[7],
        )  # fmt: skip
