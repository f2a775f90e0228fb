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
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..errors import ConvergenceError
from ..model.beam import Beam
from ..model.operator import BeamOperator, state_matrix
from ..model.structure import Structure

if TYPE_CHECKING:
    from ..model.excitation import HarmonicLoads

__all__ = [
    "CollocationModel", "model_for", "highest_frequency", "quadrature_weights", "interpolate", "harmonic_state",
    "boundary_states", "static_states", "static_point_states", "MAX_SUBELEMENTS",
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
        bmin, _, _, mmax = self.beam.rigidity_bounds
        return float(_BETA1_CC**2 / float(np.max(np.diff(self.edges))) ** 2 * np.sqrt(bmin / mmax))

    def stations(self) -> FloatArray:
        """Collocation stations of every sub-element; shape (n_sub, points)."""
        x, _, _ = chebyshev(self.points)
        a, b = self.edges[:-1, None], self.edges[1:, None]
        return np.asarray(a + 0.5 * (b - a) * (x[None, :] + 1), dtype=float)

    def fundamental(self, lam: float) -> FloatArray:
        """Y(ξ) with y(ξ) = Y(ξ) y(a) at the collocation stations; shape (n_sub, points, 8, 8)."""
        return _fundamental(self, lam)

    @cached_property
    def pencil(self) -> tuple[FloatArray, NDArray[np.int_], FloatArray]:
        """The λ-independent collocation pencil, formed once per model and kept on it."""
        return _collocation_pencil(self)


def _collocation_pencil(model: CollocationModel) -> tuple[FloatArray, NDArray[np.int_], FloatArray]:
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
    return CollocationModel(beam, np.array(edges), points)


#: The most sub-elements a transfer model may have (the multiple-shooting system is dense: 8 rows
#: a sub-element, 1.2 GB at the cap); a frequency that needs more is out of reach.
MAX_SUBELEMENTS = 1_500


def highest_frequency(beam: Beam) -> float:
    """The largest ϖ (or Λ) whose transfer model stays within :data:`MAX_SUBELEMENTS`
    sub-elements (the inverse of :func:`model_for`'s length rule)."""
    bmin, _, _, mmax = beam.rigidity_bounds
    h = 1.0 / MAX_SUBELEMENTS
    return float((_BETA1_CC * (bmin / mmax) ** 0.25 / h) ** 2 / _MARGIN)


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
    times the peak as its estimate.  ``model`` is the solve's own :func:`model_for` at
    max(λ, 1), when the caller has built it (its guards count modes on it).
    Returns a function ξ ↦ (Ŵ, V̂) and the estimate of its max-norm error.
    """
    rhs_boundary, jumps = structure.end_forces(boundary, [(p.at, p.P, p.Q) for p in loads.points])
    model = model or model_for(structure.beam, max(lam, 1.0))
    edges = np.concatenate([model.edges, [at for at, _, _ in jumps]])
    states, estimate, _ = _converged_states(structure, lam, rhs_boundary[:, None], loads, jumps, tolerance, edges)

    def evaluate(x: FloatArray) -> tuple[FloatArray, FloatArray]:
        values = states(x)
        return values[0, 0], values[0, 4]

    return evaluate, float(estimate[0])


def boundary_states(
    structure: Structure, lam: float, boundary: FloatArray, tolerance: float
) -> tuple[Callable[[FloatArray], FloatArray], float]:
    """The field with boundary values ``boundary`` (F̂, 8) that satisfies the state equation at
    λ (no loads), by the multiple shooting of :func:`harmonic_state`: at λ = 0 it is Σᵢ gᵢ F̂ᵢ,
    the shifting functions' combination; at λ = −σ² < 0 their shifted twin, which exists for
    every beam (K + σ²M is positive definite).  Returns ξ ↦ the eight states (8, n_xi) and the
    max-norm error estimate of W and V."""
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

    Returns a function ξ ↦ states (k, 8, n_xi) for the k loads, and each one's max-norm
    error estimate of W and V (k,).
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
    with its tension and springs) with B0 y(0) + B1 y(1) = F̂ for each column of
    ``rhs_boundary`` (8, k), by the multiple shooting of :func:`harmonic_state`, refined
    until two collocation degrees agree to ``tolerance`` of each column's peak.
    Returns a function ξ ↦ states (k, 8, n_xi), the max-norm error estimate of each
    column's W and V (k,), and error estimates of the end states (k, 8, 2).
    """
    edges = model_for(structure.beam, 1.0).edges
    advice = "the laws, tension or springs vary too fast for the static solver"
    return _converged_states(structure, 0.0, rhs_boundary, None, [], tolerance, edges, advice)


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

    If the two differ by more than ``tolerance`` times a column's peak |W|, |V| on a
    check grid, every sub-element is halved (at most :data:`_HARMONIC_PASSES` times).
    The finer solution is returned, with that difference plus a round-off floor of
    1024 ε times the peak as each column's estimate; the same for every component of
    the end states y(0), y(1) (k, 8, 2).
    """
    edges = np.unique(edges)
    check = np.linspace(0.0, 1.0, 201)
    rows = structure.boundary_rows(lam)
    for _ in range(_HARMONIC_PASSES):
        coarse, fine = (
            _harmonic_solve(CollocationModel(structure.beam, edges, points), rows, lam, rhs_boundary, loads, jumps)
            for points in (COLLOCATION, CHECK_COLLOCATION)
        )
        yc, yf = coarse(check)[:, [0, 4]], fine(check)[:, [0, 4]]  # (k, 2, n)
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
    ``rhs_boundary`` (8, k) under the same loads; returns ξ ↦ states (k, 8, n_xi)."""
    xi = model.stations()
    columns = rhs_boundary.shape[1]
    forcing = np.zeros(xi.shape + (8, columns))
    if loads is not None:
        forcing[..., 3, :] = loads.P(xi)[..., None]
        forcing[..., 7, :] = loads.Q(xi)[..., None]
    states = shooting_solve(model, rows, lam, forcing, rhs_boundary, jumps)  # (k, n_sub, points, 8)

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

    ``rows`` are (B0, B1), the boundary rows at λ of :meth:`Structure.boundary_rows`.
    ``forcing`` (n_sub, points, 8, k), ``rhs_boundary`` (8, k); ``jumps`` are shear jumps
    (at, P, Q) at interior edges, added to every column.  The unknowns are the states at
    every edge, linked by the sub-element transfer matrices and particular solutions.
    Returns the states (k, n_sub, points, 8).
    """
    edges = model.edges
    Y, particular = collocation_solve(model, lam, forcing)
    assert particular is not None  # (n_sub, points, 8, k)
    n = model.elements
    k_cols = forcing.shape[-1]
    size = 8 * (n + 1)
    A = np.zeros((size, size))
    b = np.zeros((size, k_cols))
    eye = np.eye(8)
    for k in range(n):
        link = slice(8 * k, 8 * k + 8)
        A[link, 8 * (k + 1) : 8 * (k + 2)] = eye
        A[link, 8 * k : 8 * k + 8] = -Y[k, -1]
        b[link] = particular[k, -1]
        if k + 1 < n:
            for at, p_w, q_v in jumps:
                if at == edges[k + 1]:
                    b[8 * k + 3] += p_w
                    b[8 * k + 7] += q_v
    b0, b1 = rows
    last = slice(8 * n, 8 * n + 8)
    A[last, 0:8] = b0
    A[last, 8 * n : 8 * n + 8] = b1
    b[last] = rhs_boundary
    # balance the rows before solving (transfer and boundary rows have different scales)
    scale = 1.0 / np.maximum(np.max(np.abs(A), axis=1), np.finfo(float).tiny)
    starts = np.linalg.solve(A * scale[:, None], b * scale[:, None]).reshape(n + 1, 8, k_cols)
    states = np.einsum("spij,sjk->kspi", Y, starts[:n]) + np.moveaxis(particular, -1, 0)
    return np.asarray(states, dtype=float)
