"""The Galerkin eigen-solver: the driver of :class:`~pretwist.solvers.frequencies.GalerkinSolver` (Eqs. 38–44).

It solves the hierarchical p-version model of :mod:`pretwist.solvers._galerkin` in inverse form,
M x = μ (K + σM) x with μ = 1/(Λ² + σ), so the low modes keep near machine precision instead of
suffering the ε·λmax round-off floor of K x = λ M x; raises the resolution until two nested
resolutions agree to the tolerance (their difference, with a round-off floor, is the error
estimate); checks that no mode was missed by a Sturm count of the final pencil; and returns the
modes under the conventions of :mod:`pretwist.solvers.frequencies`.  Campbell diagrams reuse its pieces on one
model assembled for every speed.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NoReturn

import numpy as np
import numpy.polynomial.chebyshev as cheb
from numpy.typing import NDArray

from ..errors import ConvergenceError, UnstableError
from ..model.beam import Beam
from ..model.ends import Plane
from ..model.operator import BeamOperator, shears, twist_slope_terms
from ..model.operator import moments as operator_moments
from ..model.structure import Structure
from ._galerkin import (
    SPARSE_ELEMENTS,
    Discretisation,
    IntArray,
    Matrix,
    SampledBeam,
    _scaling_powers,
    assemble,
    element_edges,
    lobatto_basis,
    local_basis,
    projected_matrices,
)
from .modes import (
    EPS,
    MAX_MODES,
    SIGN_GRID,
    Modes,
    ModeShapes,
    first_modes,
    same_frequency,
)

__all__ = [
    "galerkin_modes", "eigen_shift", "nested_estimate", "stable_modes", "sturm_missed", "full_mass",
    "canonical_degenerate", "GalerkinShapes",
]  # fmt: skip

FloatArray = NDArray[np.float64]


def eigen_shift(beam: Beam) -> float:
    """The shift σ of the pencil M x = μ (K + σM) x: about the first free-free elastic
    eigenvalue (4.730⁴ B/M), it keeps μ = 1/(λ + σ) bounded when the ends allow rigid or
    near-rigid (soft-spring) motions.  A coupled beam takes the least of that and the first
    free-free eigenvalues of its torsion and extension (π² G/J, π² A/M)."""
    bmin, _, _, mmax = beam.rigidity_bounds
    sigma = 500.0 * bmin / mmax
    section = beam.coupled
    if section is not None:
        x = np.unique(np.concatenate([np.linspace(0.0, 1.0, 201), np.array(beam.breakpoints, dtype=float)]))
        sigma = min(sigma, 10.0 * float(np.min(section.torsion(x)) / np.max(section.polar_inertia(x))))
        if section.axial is not None:
            sigma = min(sigma, 10.0 * float(np.min(section.axial(x))) / mmax)
    return sigma


def _initial_degree(count: int, elements: int) -> int:
    """The coarse degree of the first convergence check: about 2·count + 8 degrees of freedom
    per plane over the span, with a floor (12 up to four elements, 9 for tables of 5 to 50
    stations, which then converge in one pass at 1e-11 instead of climbing in several, the faster
    way, see benchmarks/DESIGN_MEASUREMENTS.md; from 50 elements on, degree 4 with steps of 2)."""
    if elements > 50:  # short elements: a few bubbles each already reach round-off
        return max(4, -(-(2 * count + 8) // elements) + 3)
    if elements > 4:  # a table (say the NREL blade, 48): degree 9, so levels 9-13-17 converge at once
        return max(6, -(-(2 * count + 8) // elements) + 8)
    return max(12, -(-(2 * count + 8) // elements) + (0 if elements == 1 else 6))


def galerkin_modes(
    structure: Structure,
    count: int,
    tolerance: float,
    start_degree: int = 0,
    *,
    max_unknowns: int = 2_000_000,
    edges: FloatArray | None = None,
) -> Modes:
    """The Galerkin solve; ``start_degree``, the finest degree that served fewer modes, makes
    the first convergence check use it (more modes never need less).  ``edges`` (default: the
    breakpoints, :func:`element_edges`) are the elements; where the degree their convergence
    needs has a round-off floor above the tolerance, every element is halved and the solve
    starts again (up to :data:`_MAX_BISECTED` elements)."""
    beam = structure.beam
    if edges is None:
        edges = element_edges(beam.breakpoints)
    elements = edges.size - 1
    rigid = structure.rigid_motions()
    # the field families (2: Φ, 3: U) whose constant is a rigid motion
    extension = tuple(plane for plane, rigid in zip((2, 3), structure.extension_rigid, strict=True) if rigid)
    n_rigid = sum(m.shape[0] for m in rigid.values()) + len(extension)
    if count <= n_rigid:  # the estimate needs an elastic mode: solve for one more, keep the rigid ones
        more = galerkin_modes(structure, n_rigid + 1, tolerance, start_degree, max_unknowns=max_unknowns, edges=edges)
        return first_modes(more, count)
    sigma = eigen_shift(beam)
    p_low = _initial_degree(count, elements)
    step = 8 if elements <= SPARSE_ELEMENTS else (4 if elements <= 50 else 2)
    if elements > SPARSE_ELEMENTS:  # (dense models double their step: keep their ladder)
        p_low = max(p_low, start_degree - 2 * step)
    # dense models are held whole (size² floats); sparse ones grow linearly, so only memory caps them
    max_size = 6000 if elements <= SPARSE_ELEMENTS else max_unknowns
    history: list[float] = []
    while True:
        # three nested degrees p_low < p_mid < p1 on one model: the two differences give the
        # convergence rate of each mode, and so an estimate of the finest one's own error
        p_mid, p1 = p_low + step, p_low + 2 * step
        disc = Discretisation.of(beam, edges, p1)
        if disc.size > max_size:
            raise ConvergenceError(
                f"natural frequencies did not converge to {tolerance:g} within {max_size} unknowns "
                f"({elements} elements, p = {p1} needs {disc.size}); pass a looser tolerance (e.g. tolerance=1e-8, "
                "--tolerance 1e-8)" + ("" if elements <= SPARSE_ELEMENTS else ", or GalerkinSolver(max_unknowns=...)")
            )
        # relative dofs on clusters of short elements (close table stations) keep K conditioned
        sampled = SampledBeam.of(structure, disc, relative=True)
        K, M, free = assemble(sampled)
        if K.shape[0] < count + 4:
            p_low += step
            continue
        lam1, full1 = stable_modes(beam, sampled, K, M, free, count, sigma, n_rigid)
        freq1, difference, last, before, floor = nested_estimate(sampled, full1, lam1, step, sigma, n_rigid)
        if np.all(difference[n_rigid:] <= np.maximum(tolerance * freq1, 2 * floor)[n_rigid:]):
            # converged to the round-off floor; a floor above the tolerance is no answer to it
            over = (difference > tolerance * np.maximum(freq1, np.finfo(float).tiny))[n_rigid:]
            if np.any(over) and elements < _MAX_BISECTED:  # a lower degree on halved elements
                halved = np.sort(np.concatenate([edges, 0.5 * (edges[:-1] + edges[1:])]))
                return galerkin_modes(structure, count, tolerance, max_unknowns=max_unknowns, edges=halved)
            if np.any(over):
                worst = float(np.max((difference / np.maximum(freq1, np.finfo(float).tiny))[n_rigid:]))
                raise ConvergenceError(
                    f"natural frequencies reached only {worst:.2g} relative (tolerance {tolerance:g}) with "
                    f"{elements} elements, p = {p1}: the round-off of this model is above the tolerance; "
                    "pass a looser tolerance"
                )
            break
        worst = float(np.max((difference / np.maximum(freq1, np.finfo(float).tiny))[n_rigid:], initial=0.0))
        history.append(worst)
        if len(history) >= 4 and min(history[-3:]) > 0.5 * history[-4]:
            raise ConvergenceError(
                f"natural frequencies stopped converging at {worst:.2g} relative (tolerance {tolerance:g}) "
                f"with {elements} elements, p = {p1}; the shortest element is "
                f"{float(np.min(np.diff(edges))):.2g} of the span: merge table stations that close, "
                "or pass a looser tolerance"
            )
        p_low = p_mid + step * (_steps_needed(last, before, difference, tolerance * freq1, floor, n_rigid) - 1)
        step = step if elements > SPARSE_ELEMENTS else 2 * step
    missed = sturm_missed(K, M, freq1, difference)
    if missed:  # Lanczos skipped a mode (a cluster); the count is exact, so ask for enough
        more = galerkin_modes(
            structure, min(count + missed + 2, MAX_MODES), tolerance, p1, max_unknowns=max_unknowns, edges=edges
        )
        return first_modes(more, count)
    full = sampled.to_nodal(full1)  # the shapes read nodal values and slopes
    full[:n_rigid] = _rigid_coefficients(rigid, disc, extension)
    freq1[:n_rigid] = 0.0
    error = np.where(np.arange(count) < n_rigid, 0.0, difference)
    if sampled.is_relative:  # the mass matrix in the nodal basis too
        _, M, free = assemble(SampledBeam.of(structure, disc))
    mass = full_mass(M, free, disc.size)
    full = _normalise(full, mass, n_rigid)
    full = canonical_degenerate(full, freq1, error, mass, disc, n_rigid)
    shapes = GalerkinShapes(beam, disc, full, step)
    full = _fix_signs(full, shapes)
    shapes = GalerkinShapes(beam, disc, full, step)
    resolution = f"{elements} element{'s' if elements > 1 else ''}, p = {p1} ({disc.size} unknowns)"
    return Modes(
        beam=beam,
        ends=structure.ends,
        frequencies=freq1,
        error_estimate=error,
        rigid_body_modes=n_rigid,
        method="galerkin",
        resolution=resolution,
        _shapes=shapes,
    )


#: Elements below which a model whose round-off floor exceeds the tolerance is solved again
#: with every element halved (the floor grows like p², the degree falls with the elements).
_MAX_BISECTED = 64


def nested_estimate(
    sampled: SampledBeam, full: FloatArray, lam: FloatArray, step: int, sigma: float, n_rigid: int
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Λ of the degree-p model's modes (rows ``full``, eigenvalues ``lam``) and each one's error estimate.

    The modes truncated to the nested degrees p − ``step`` and p − 2·``step`` give two
    differences, hence a convergence rate and the finest model's own error
    (:func:`_rate_factor`), plus the round-off floor.  Returns Λ, the estimate, the two
    differences and the floor.
    """
    p1 = sampled.disc.p
    lam_mid = _truncated_ritz(sampled, full, lam, p1 - step, sigma, n_rigid)
    lam_low = _truncated_ritz(sampled, full, lam, p1 - 2 * step, sigma, n_rigid)
    freq = _frequencies(lam)
    last = np.abs(freq - _frequencies(lam_mid))
    before = np.abs(_frequencies(lam_mid) - _frequencies(lam_low))
    floor = _roundoff_floor(freq, p1, sampled.disc.elements)
    return freq, last * _rate_factor(last, before, floor) + floor, last, before, floor


def sturm_missed(K: Matrix, M: Matrix, freq: FloatArray, error: FloatArray) -> int:
    """How many eigenvalues of the sparse model lie below the last computed one but were not
    found (0 for dense models, whose LAPACK solve finds them all).

    Sylvester's law of inertia: the number of negative pivots of an LDLᵀ of
    K − λM is the number of eigenvalues below λ.  The dofs are ordered along
    the span, which makes K − λM banded, so the LU (without pivoting, which for
    a symmetric matrix is LDLᵀ) costs O(n) and takes milliseconds.
    """
    import scipy.sparse

    if not scipy.sparse.issparse(K):
        return 0
    import scipy.sparse.linalg

    top = float(freq[-1]) + 10 * float(error[-1]) + 1e-9 * float(freq[-1])

    def factor(shift: float) -> Any:
        # assemble ordered the dofs along the span: natural order, no pivoting, is a banded LDLᵀ
        return scipy.sparse.linalg.splu(
            (K - shift * M).tocsc(), permc_spec="NATURAL", diag_pivot_thresh=0.0, options={"SymmetricMode": True}
        )

    try:
        lu = factor(top**2)
    except RuntimeError:  # an exactly zero pivot: λ on an eigenvalue of a leading block; move off it
        lu = factor(top**2 * (1 + 1e-9))
    below = int(np.sum(lu.U.diagonal() < 0))
    return max(0, below - int(np.sum(freq <= top)))


def _steps_needed(
    last: FloatArray, before: FloatArray, difference: FloatArray, wanted: FloatArray, floor: FloatArray, n_rigid: int
) -> int:
    """How many degree steps the finest level should rise: 1, or up to 4 when every mode
    converges at a measured rate r = last/before per step (so ``difference``·rˢ ≤ ``wanted``).

    A model with many modes (say 78 on the NREL blade) otherwise climbs one step at a
    time, each with a full eigensolution.
    """
    elastic = slice(n_rigid, None)
    resolved = (before > 10 * floor)[elastic]
    short = (difference > wanted)[elastic]
    if not np.any(short) or not np.all(resolved[short]):
        return 1
    rate = last[elastic][short] / np.maximum(before[elastic][short], np.finfo(float).tiny)
    if np.any(rate >= 0.5):
        return 1
    ratio = wanted[elastic][short] / difference[elastic][short]  # < 1: these modes are short of it
    steps = np.ceil(np.log(ratio) / np.log(np.maximum(rate, 1e-16)))
    return int(np.clip(np.max(steps), 1, 4))


def _rate_factor(last: FloatArray, before: FloatArray, floor: FloatArray) -> FloatArray:
    """How much of the last difference the finest model still carries, per mode.

    With geometric p-convergence at rate r = last/before, the finest model's
    error is last·r/(1 − r).  The factor is 10 r (a tenfold margin on the rate,
    so the estimate stays above the error when the rate varies), kept within
    [0.1, 1]: never more than tenfold below the last difference (clipped at 0.01
    instead, a real blade's estimate fell below its error: see
    benchmarks/DESIGN_MEASUREMENTS.md), and the whole difference when the rate is
    unknown (differences at round-off).
    """
    resolved = before > 10 * floor
    rate = np.where(resolved, last / np.maximum(before, np.finfo(float).tiny), 1.0)
    return np.asarray(np.clip(10.0 * rate, 0.1, 1.0), dtype=float)


def _scaled(A: Matrix, d: FloatArray) -> Matrix:
    """D A D for D = diag(d), scaling the entries of a CSC matrix in place of two products."""
    A = A.tocsc(copy=True)
    columns = np.repeat(np.arange(A.shape[1]), np.diff(A.indptr))
    A.data *= d[A.indices] * d[columns]
    return A


class _IndefinitePencilError(ArithmeticError):
    """K + σM is not positive definite: K has an eigenvalue λ < −σ (M is positive definite), so
    the operator is indefinite.  ``shift`` is σ."""

    def __init__(self, shift: float) -> None:
        super().__init__(f"K + {shift:g} M is indefinite")
        self.shift = shift


def _eig(
    K: Matrix, M: Matrix, count: int, sigma: float, softening: float = 0.0, widen: int = 0
) -> tuple[FloatArray, FloatArray]:
    """Lowest ``count`` eigenpairs of K x = λ M x via M x = μ (K + σM) x; λ ascending.

    The shift σ keeps K + σM positive definite only while K is semi-definite.  A softening
    operator (spin softening beyond the stiffness) makes K indefinite with λ < −σ; the pencil
    is then solved again with the shift σ + ``softening`` (:meth:`SampledBeam.softening`, which
    makes it definite), so the negative λ come out as they are and the caller can refuse them.
    A coupled beam's softening is only a bound of its diagonal terms (the cross terms of its offset
    centre of mass with the slopes have none that is local): ``widen`` more attempts multiply that
    shift by ten each.  Raises :class:`_IndefinitePencilError` if that does not help either."""
    try:
        mu, vec = _inverse_pencil(K, M, count, sigma)
    except _IndefinitePencilError:
        if not (softening > 0 or widen):
            raise
        sigma = sigma + softening
        for attempt in range(widen + 1):
            try:
                mu, vec = _inverse_pencil(K, M, count, sigma)
                break
            except _IndefinitePencilError:
                if attempt == widen:
                    raise
                sigma = 10.0 * sigma
    order = np.argsort(-mu)[:count]
    return np.asarray(1.0 / mu[order] - sigma, dtype=float), np.asarray(vec[:, order], dtype=float)


def _inverse_pencil(K: Matrix, M: Matrix, count: int, sigma: float) -> tuple[FloatArray, FloatArray]:
    """μ and vectors of M x = μ (K + σM) x.

    Small models use LAPACK's divide-and-conquer on the whole pencil (faster below a
    few hundred unknowns, see benchmarks/DESIGN_MEASUREMENTS.md); larger dense ones
    compute the largest ``count`` only.  Sparse ones (many elements) are banded in span
    order: :func:`_banded_pencil` factors K + σM once and runs Lanczos (ARPACK through
    :func:`scipy.sparse.linalg.eigsh`) on the symmetric U⁻ᵀ M U⁻¹; their cost and memory
    grow linearly with the number of elements.
    """
    n = K.shape[0]
    import scipy.sparse

    if scipy.sparse.issparse(K):
        # Jacobi scaling D K D, D M D (D = diag(K)^-1/2): the same eigenvalues, but elements of
        # very different lengths (table stations 1e-5 apart) no longer spoil the conditioning
        d = 1.0 / np.sqrt(np.abs(K.diagonal()) + sigma * np.abs(M.diagonal()))
        band = _upper_band((K + sigma * M).tocsc(), d)
        if band is not None:
            mu, vec = _banded_pencil(band, M, d, count, sigma)
        else:
            mu, vec = _profile_pencil(_scaled(K, d), _scaled(M, d), count, sigma)
        return mu, np.asarray(vec * d[:, None], dtype=float)

    A = K + sigma * M
    subset = {} if n <= 300 else {"subset_by_index": [n - count, n - 1]}
    driver = "gvd" if n <= 300 else "gvx"
    try:
        mu, vec = scipy.linalg.eigh(M, A, driver=driver, **subset)
    except np.linalg.LinAlgError:
        try:  # LAPACK's Cholesky of K + σM failed: an eigenvalue λ < −σ
            scipy.linalg.cholesky(A)
        except np.linalg.LinAlgError:
            raise _IndefinitePencilError(sigma) from None
        raise ConvergenceError(f"the dense eigensolver (LAPACK {driver}) did not converge on {n} unknowns") from None
    return np.asarray(mu, dtype=float), np.asarray(vec, dtype=float)


#: A sparse pencil is factored in LAPACK's band storage when that costs at most this many times
#: the flops of a factor confined to its envelope (:func:`_upper_band`): close table stations
#: on relative dofs (:func:`~pretwist.solvers._galerkin.node_anchors`) widen the band of a few
#: columns only, which a sparse LU of the envelope keeps local.
_BAND_EXCESS = 4.0


def _upper_band(A: Matrix, d: FloatArray) -> FloatArray | None:
    """The upper triangle of D A D (D = diag(``d``), ``A`` a symmetric CSC matrix) in LAPACK band
    storage, ``band[kd + i − j, j] = dᵢ A[i, j] dⱼ`` for i ≤ j, shape (kd + 1, n); None when the
    band costs more than :data:`_BAND_EXCESS` times the envelope to factor (n·kd² against Σⱼ hⱼ²,
    hⱼ the height of column j above the diagonal)."""
    A.sort_indices()
    n = A.shape[0]
    counts = np.diff(A.indptr)
    first = A.indices[np.minimum(A.indptr[:-1], A.nnz - 1)]  # each column's first row (sorted)
    height = np.where(counts > 0, np.maximum(np.arange(n) - first, 0), 0)
    kd = int(np.max(height, initial=0))
    if n * float(kd) ** 2 > _BAND_EXCESS * float(np.sum(height.astype(float) ** 2)) + n:
        return None
    columns = np.repeat(np.arange(n), counts)
    upper = A.indices <= columns
    rows, columns = A.indices[upper], columns[upper]
    band = np.zeros((kd + 1, n))
    band[kd + rows - columns, columns] = d[rows] * A.data[upper] * d[columns]
    return band


def _banded_pencil(
    band: FloatArray, M: Matrix, d: FloatArray, count: int, sigma: float
) -> tuple[FloatArray, FloatArray]:
    """The largest ``count`` μ of D M D x = μ D A D x and their (D M D)-normalised x, for
    D = diag(``d``) and D A D = UᵀU given in ``band`` (:func:`_upper_band`, A = K + σM): Lanczos
    on C = U⁻ᵀ D M D U⁻¹, whose eigenvalues are the μ and whose eigenvectors are U x.

    LAPACK's banded Cholesky (``dpbtrf``) and triangular solves (``dtbtrs``) cost less than half
    of a sparse LU and its solves on these models, and the standard symmetric problem needs no
    products with M for ARPACK's M-inner products.  A Cholesky that fails (a pivot ≤ 0) means
    A is not positive definite: an eigenvalue λ ≤ −σ (:class:`_IndefinitePencilError`)."""
    import scipy.linalg.lapack as lapack
    import scipy.sparse.linalg

    n = band.shape[1]
    factor, info = lapack.dpbtrf(band)
    if info != 0:
        raise _IndefinitePencilError(sigma)
    # D M D in CSR (M is symmetric: its CSR products are the faster ones), without the zeros an
    # assembly may store for K's entries
    rows = M.tocsr(copy=True)
    rows.eliminate_zeros()
    rows.data *= d[rows.indices] * np.repeat(d, np.diff(rows.indptr))

    def apply(x: FloatArray) -> FloatArray:
        y, _ = lapack.dtbtrs(factor, x.reshape(n, -1))
        z, _ = lapack.dtbtrs(factor, rows @ y, trans="T")
        return np.asarray(z.reshape(x.shape), dtype=float)

    operator = scipy.sparse.linalg.LinearOperator((n, n), matvec=apply, matmat=apply, dtype=float)
    start = np.ones(n)  # a fixed starting vector: the same answer on every run
    mu, y = scipy.sparse.linalg.eigsh(operator, k=min(count, n - 2), which="LA", v0=start, tol=0.0)
    x, _ = lapack.dtbtrs(factor, y)
    # xᵀ D A D x = 1, so xᵀ D M D x = μ
    return np.asarray(mu, dtype=float), np.asarray(x / np.sqrt(np.abs(mu)), dtype=float)


def _profile_pencil(K: Matrix, M: Matrix, count: int, sigma: float) -> tuple[FloatArray, FloatArray]:
    """μ and vectors of M x = μ (K + σM) x by shift-invert Lanczos about −σ with one sparse LU of
    K + σM (ARPACK through :func:`scipy.sparse.linalg.eigsh`): for a band much wider than its
    envelope (:func:`_upper_band`), whose LU in span order keeps to the envelope."""
    import scipy.sparse.linalg

    n = K.shape[0]
    # K + σM in span order is banded: SuperLU in natural order, without pivoting (it is
    # positive definite), factors it with no fill beyond the envelope (faster than COLAMD)
    try:
        lu = scipy.sparse.linalg.splu(
            K + sigma * M, permc_spec="NATURAL", diag_pivot_thresh=0.0, options={"SymmetricMode": True}
        )
    except RuntimeError:  # an exactly zero pivot: K + σM is singular, so K is not semi-definite
        raise _IndefinitePencilError(sigma) from None
    # without pivoting the LU is an LDLᵀ: a pivot ≤ 0 means an eigenvalue λ ≤ −σ (Sylvester),
    # which Lanczos about −σ would not find (it would return the modes above it instead)
    if np.any(lu.U.diagonal() <= 0):
        raise _IndefinitePencilError(sigma)
    shift_invert = scipy.sparse.linalg.LinearOperator((n, n), matvec=lu.solve, dtype=float)
    start = np.ones(n)  # a fixed starting vector: the same answer on every run
    values, vec = scipy.sparse.linalg.eigsh(
        K, k=min(count, n - 2), M=M, sigma=-sigma, which="LM", v0=start, tol=0.0, OPinv=shift_invert
    )
    return 1.0 / (np.asarray(values, dtype=float) + sigma), np.asarray(vec, dtype=float)


def _refined_modes(
    sampled: SampledBeam,
    K: Matrix,
    M: Matrix,
    free: NDArray[np.int_],
    count: int,
    sigma: float,
    n_rigid: int,
) -> tuple[FloatArray, FloatArray]:
    """The lowest ``count`` eigenpairs of the model, refined by a quadrature Rayleigh–Ritz
    step on the elastic ones.

    Returns λ (count,) and coefficient rows in the numbering of ``disc`` (count, size).
    """
    widen = 3 if sampled.disc.twist or sampled.coupling is not None else 0  # bounds of the diagonal terms only
    lam, vec = _eig(K, M, count, sigma, sampled.softening(), widen)
    full = np.zeros((count, sampled.disc.size))
    full[:, free] = vec.T
    return _quadrature_refined(sampled, full, lam, sigma, n_rigid)


def _truncated_ritz(
    sampled: SampledBeam, full: FloatArray, lam: FloatArray, p: int, sigma: float, n_rigid: int
) -> FloatArray:
    """Ritz values, in the nested degree-``p`` model, of the finer model's vectors truncated to it.

    The bubbles are hierarchical, so dropping those above degree p puts a fine
    eigenvector into the nested model; by Courant–Fischer the Ritz values of
    such vectors bound that model's eigenvalues from above, and they exceed them
    by a steady factor (see benchmarks/DESIGN_MEASUREMENTS.md).  Their distance
    from the finer λ therefore bounds the nested difference from above without
    solving the nested model, at the cost of one quadrature Rayleigh–Ritz step.
    """
    disc = sampled.disc
    keep = np.zeros(disc.size, dtype=bool)
    for plane in disc.planes:  # every family's first p + 1 slots are its degree-p functions
        keep[disc.element_dofs(plane)[:, : p + 1].ravel()] = True
    truncated = np.where(keep[None, :], full, 0.0)
    values, _ = _quadrature_refined(sampled, truncated, lam.copy(), sigma, n_rigid)
    return values


def _quadrature_refined(
    sampled: SampledBeam, full: FloatArray, lam: FloatArray, sigma: float, n_rigid: int
) -> tuple[FloatArray, FloatArray]:
    """The elastic pairs (rows ``full``, in the numbering of the discretisation) refined by
    a quadrature Rayleigh–Ritz step within groups of close eigenvalues."""
    count = lam.size
    elastic = slice(n_rigid, count)
    # vectors with nearly equal μ may be mixed arbitrarily by the shifted solve, so they are
    # rotated together; if such a group spans a wide range of λ (near-rigid modes next to
    # slow elastic ones), a second pass re-splits it by λ so each eigenproblem stays narrow
    lam[elastic], full[elastic], wide = _rayleigh_ritz(
        sampled,
        full[elastic],
        lam[elastic],
        lambda a, b: b + sigma <= (1 + 1e-3) * (a + sigma) or b <= 1.01 * a,
    )
    if wide:
        lam[elastic], full[elastic], _ = _rayleigh_ritz(
            sampled, full[elastic], lam[elastic], lambda a, b: b <= 1.01 * a
        )
    return lam, full


def _rayleigh_ritz(
    sampled: SampledBeam,
    vectors: FloatArray,
    lam: FloatArray,
    close: Callable[[float, float], bool],
) -> tuple[FloatArray, FloatArray, bool]:
    """Rayleigh–Ritz within each group of consecutive ``close`` eigenvalues.

    Returns λ, the rotated rows, and whether some group spanned more than a decade of λ.

    A group's eigenproblem is solved alone: couplings between groups are
    second order in the vectors' small errors, while one dense eigensolve over
    λ from 1e-8 to 1e3 would carry an absolute error ε·1e3.
    """
    stiffness, mass = projected_matrices(sampled, vectors)
    lam = lam.copy()
    vectors = vectors.copy()
    wide = False
    start = 0
    while start < lam.size:
        stop = start + 1
        while stop < lam.size and close(float(lam[stop - 1]), float(lam[stop])):
            stop += 1
        g = slice(start, stop)
        if stop - start == 1:  # a lone vector: its Rayleigh quotient
            lam[start] = stiffness[start, start] / mass[start, start]
            vectors[start] /= np.sqrt(mass[start, start])
        else:
            chol_inv = np.linalg.inv(np.linalg.cholesky(mass[g, g]))
            values, rotation = np.linalg.eigh(chol_inv @ stiffness[g, g] @ chol_inv.T)
            lam[g] = values
            vectors[g] = (chol_inv.T @ rotation).T @ vectors[g]
            wide = wide or bool(values[-1] > 10 * max(values[0], 0.0))
        start = stop
    return lam, vectors, wide


def stable_modes(
    beam: Beam,
    sampled: SampledBeam,
    K: Matrix,
    M: Matrix,
    free: NDArray[np.int_],
    count: int,
    sigma: float,
    n_rigid: int,
) -> tuple[FloatArray, FloatArray]:
    """:func:`_refined_modes` of the model of ``beam``, or UnstableError where its operator is
    indefinite (an elastic Λ² < 0), however far below zero."""
    try:
        lam, full = _refined_modes(sampled, K, M, free, count, sigma, n_rigid)
    except _IndefinitePencilError as exc:
        _raise_unstable(beam, f"Lambda^2 < {-exc.shift:.6g}")
    _refuse_unstable(beam, lam[n_rigid:])
    return lam, full


def _refuse_unstable(beam: Beam, lam: FloatArray) -> None:
    """Raise UnstableError for Λ² < 0 beyond round-off: an indefinite operator has no natural
    frequency there (clipping it to zero would be a silently wrong answer)."""
    scale = max(1.0, float(np.max(np.abs(lam), initial=0.0)))
    if lam.size and float(np.min(lam)) < -1e-9 * scale:
        _raise_unstable(beam, f"Lambda^2 = {float(np.min(lam)):.6g} < 0")


def _raise_unstable(beam: Beam, value: str) -> NoReturn:
    """The UnstableError of ``beam``: ``value`` (the negative Λ²), the cause, and the speed."""
    if beam.rotation is not None and beam.is_rotating:
        rotation = beam.rotation
        rpm = ""
        if beam.scaling is not None:  # an SI beam: the speed its user gave, in rpm
            rpm = f", {rotation.speed / beam.scaling.time * 60 / (2 * math.pi):.6g} rpm"
        where = (
            f" at speed eta = {rotation.speed:.6g}{rpm} (hub radius {rotation.hub_radius:.6g}, "
            f"precone {rotation.precone:.6g} rad)"
        )
        what = "the rotation's spin softening"
    else:
        where, what = "", "a negative spring"
    raise UnstableError(
        f"the beam is statically unstable{where}: {value} ({what} exceeds its stiffness); "
        "it has no natural frequency at these conditions"
    )


def _frequencies(lam: FloatArray) -> FloatArray:
    return np.asarray(np.sqrt(np.maximum(lam, 0.0)), dtype=float)


def _roundoff_floor(freq: FloatArray, p: int, elements: int = 1) -> FloatArray:
    """Round-off left in a quadrature Rayleigh quotient of degree-p shapes on ``elements``
    elements: max(16, p², 6·elements)·ε relative.

    The nested levels share their low-degree functions (and, since the estimate
    uses the fine vectors truncated, their round-off), so their differences
    cannot show it.  It grows like p² (the curvatures of degree-p polynomials)
    and with the number of elements (the energies are sums over them, and short
    elements' curvatures cancel larger Hermite terms): on a table of many
    elements the frequencies lie above an independent reference by more than
    p²ε and rise with p, which a discretisation error (an upper bound, falling
    with p) would not (see benchmarks/DESIGN_MEASUREMENTS.md).
    """
    return np.asarray(max(16.0, float(p) ** 2, 6.0 * elements) * EPS * freq, dtype=float)


def full_mass(M: Matrix, free: NDArray[np.int_], size: int) -> Matrix:
    """M embedded in all ``size`` dofs (zero rows and columns for the constrained ones)."""
    import scipy.sparse

    if scipy.sparse.issparse(M):
        # column free[j] of the result is column j of M, its rows renumbered: M's entries are
        # gathered column by column in the order of the columns they become
        M = M.tocsc()
        counts = np.diff(M.indptr)
        order = np.argsort(free)
        lengths = counts[order]
        offsets = np.cumsum(lengths) - lengths
        source = np.repeat(M.indptr[:-1][order] - offsets, lengths) + np.arange(int(lengths.sum()))
        pointers = np.zeros(size + 1, dtype=np.int64)
        pointers[1:][free] = counts
        np.cumsum(pointers, out=pointers)
        return scipy.sparse.csc_matrix((M.data[source], free[M.indices[source]], pointers), shape=(size, size))
    full = np.zeros((size, size))
    full[np.ix_(free, free)] = M
    return full


def _rigid_coefficients(
    rigid: dict[Plane, FloatArray], disc: Discretisation, extension: tuple[int, ...] = ()
) -> FloatArray:
    """Coefficient vectors of the allowed motions a + bξ; z plane first, translation first,
    then the constant twist and axial motions of the families ``extension`` (:attr:`Structure.extension_rigid`).

    A plane free of all restraint gets 1 and ξ (mass Gram–Schmidt in
    :func:`_normalise` then makes them orthonormal in that order); a plane
    with one allowed motion gets it as is.  Shape (n_rigid, size).
    """
    rows = []
    nodes = disc.edges
    for plane_index, plane in enumerate((Plane.Z, Plane.Y)):
        basis = rigid[plane]
        motions = basis if basis.shape[0] < 2 else np.eye(2)
        offset = plane_index * disc.per_plane
        for a, b in motions:
            v = np.zeros(disc.size)
            v[offset + 0 : offset + 2 * nodes.size : 2] = a + b * nodes
            v[offset + 1 : offset + 2 * nodes.size : 2] = b
            rows.append(v)
    for family in extension:  # Φ = 1 or U = 1: the hats' values, no bubbles
        v = np.zeros(disc.size)
        offset = disc.offset(family)
        v[offset : offset + nodes.size] = 1.0
        rows.append(v)
    return np.array(rows).reshape(len(rows), disc.size)


def _normalise(vectors: FloatArray, mass: Matrix, orthogonalise: int) -> FloatArray:
    """Scale rows to εn = 1 (Eq. 44); Gram–Schmidt the first ``orthogonalise`` rows in order, and
    the others against them.

    The eigensolver's vectors are already mass-orthogonal; the exact rigid
    motions that replace the leading ones are not, among themselves.
    """
    out = np.array(vectors, dtype=float)
    for i in range(orthogonalise):  # the few rigid motions, one after the other
        for j in range(i):
            out[i] -= (out[j] @ mass @ out[i]) * out[j]
        out[i] /= np.sqrt(out[i] @ mass @ out[i])
    rigid, elastic = out[:orthogonalise], out[orthogonalise:]
    if orthogonalise:
        elastic -= (elastic @ np.asarray(mass @ rigid.T)) @ rigid
    norms = np.einsum("ij,ji->i", elastic, np.asarray(mass @ elastic.T))
    out[orthogonalise:] = elastic / np.sqrt(norms)[:, None]
    return out


def canonical_degenerate(
    vectors: FloatArray,
    freq: FloatArray,
    error: FloatArray,
    mass: Matrix,
    disc: Discretisation,
    n_rigid: int,
) -> FloatArray:
    """Rotate each cluster of equal frequencies to diagonalise the z-plane share."""
    out = vectors.copy()
    z = np.zeros(disc.size)
    z[: disc.per_plane] = 1.0
    i = n_rigid
    while i < freq.size:
        j = i + 1
        while j < freq.size and same_frequency(freq[i], freq[j], error[i], error[j]):
            j += 1
        if j - i > 1:
            block = out[i:j]
            in_z = block * z
            share = in_z @ np.asarray(mass @ in_z.T)  # the z-plane share of the mass products
            _, rotation = np.linalg.eigh(share)
            out[i:j] = (block.T @ rotation[:, ::-1]).T
        i = j
    return out


def _fix_signs(vectors: FloatArray, shapes: GalerkinShapes) -> FloatArray:
    """Each mode's sign such that its largest field value on :data:`SIGN_GRID` (the first
    station within 1e-9 of the largest amplitude; W before V before Φ before U) is positive."""
    s = shapes.evaluate(SIGN_GRID, derived=False)
    fields = [s.W, s.V]
    if shapes.disc.twist:  # a coupled beam: the twist and axial motion count as well
        fields += list(shapes.extension(SIGN_GRID))
    amplitude = np.sum([f**2 for f in fields], axis=0)
    station = np.argmax(amplitude >= (1 - 1e-9) * amplitude.max(axis=1, keepdims=True), axis=1)
    modes = np.arange(vectors.shape[0])
    values = np.stack([f[modes, station] for f in fields], axis=1)
    dominant = values[modes, np.argmax(np.abs(values), axis=1)]  # the first of the largest
    return np.where((dominant < 0)[:, None], -vectors, vectors)


#: Chebyshev points per element beyond the degree p for the moments' interpolants
#: (:meth:`GalerkinShapes.evaluate`)
_MOMENT_POINTS = 24

#: The most floats of the per-station gathers of :class:`GalerkinShapes` (each station's element
#: coefficients of every mode) held at once: longer station grids are evaluated in chunks.
_GATHER_FLOATS = 1 << 21


@dataclass(frozen=True)
class GalerkinShapes:
    """Evaluates Galerkin mode coefficient vectors at arbitrary stations."""

    beam: Beam
    disc: Discretisation
    coefficients: FloatArray  # (n_modes, size)
    step: int  # the degree step of the nested estimate that accepted this model

    def __call__(self, xi: FloatArray, derived: bool = True) -> ModeShapes:
        return self.evaluate(xi, derived=derived)

    def _local(self, xi: FloatArray) -> tuple[IntArray, FloatArray, FloatArray]:
        """The element of each station (the right one at an inner edge), its local t ∈ [−1, 1]
        and the element's length; (n_xi,) each."""
        edges = self.disc.edges
        element = np.clip(np.searchsorted(edges, xi, side="right") - 1, 0, self.disc.elements - 1)
        a, b = edges[element], edges[element + 1]
        return element, (2 * xi - (a + b)) / (b - a), b - a

    def _chunks(self, xi: FloatArray, derived: bool = False) -> list[FloatArray] | None:
        """``xi`` in pieces whose gathers stay within :data:`_GATHER_FLOATS`, or None if it is one:
        two planes' coefficients of every mode per station, and with ``derived`` the moments'
        Chebyshev coefficients and their derivatives."""
        modes, p = self.coefficients.shape[0], self.disc.p
        per_station = 2 * modes * (p + 1) + (4 * modes * (p + _MOMENT_POINTS) if derived else 0)
        step = max(1, _GATHER_FLOATS // per_station)
        return None if xi.size <= step else [xi[s : s + step] for s in range(0, xi.size, step)]

    def extension(self, xi: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The twist Φ and the axial U of the modes at ``xi``, (n_modes, n_xi) each; zeros for a
        field the model does not have (a bending-only beam, an inextensible one)."""
        n_modes = self.coefficients.shape[0]
        out = [np.zeros((n_modes, xi.size)), np.zeros((n_modes, xi.size))]
        planes = [plane for plane in (2, 3) if plane in self.disc.planes]
        if not planes or xi.size == 0:
            return out[0], out[1]
        chunks = self._chunks(xi)
        if chunks is not None:
            twist, axial = zip(*(self.extension(part) for part in chunks), strict=True)
            return np.concatenate(twist, axis=1), np.concatenate(axial, axis=1)
        element, t, h = self._local(xi)
        val, _ = lobatto_basis(t, self.disc.p, 1.0)
        val = val * h ** np.array([0.0, 0.0] + [0.5] * (self.disc.p - 1))[:, None]  # (slots, n_xi)
        for plane in planes:
            local = self.coefficients[:, self.disc.element_dofs(plane)[element]]  # (n_modes, n_xi, slots)
            out[plane - 2] = np.einsum("mxs,sx->mx", local, val)
        return out[0], out[1]

    def evaluate(self, xi: FloatArray, *, derived: bool) -> ModeShapes:
        """All fields; with ``derived=False`` the moments and shears are left as zeros."""
        n_modes = self.coefficients.shape[0]
        out = {k: np.zeros((n_modes, xi.size)) for k in ModeShapes._fields}
        if xi.size == 0:
            return ModeShapes(**out)
        chunks = self._chunks(xi, derived)
        if chunks is not None:
            parts = [self.evaluate(part, derived=derived) for part in chunks]
            return ModeShapes(*(np.concatenate(field, axis=1) for field in zip(*parts, strict=True)))
        element, t, h = self._local(xi)
        val_pow, d1_pow, _ = _scaling_powers(self.disc.p)
        val, d1, _ = local_basis(t, self.disc.p, 1.0)
        val, d1 = val * h ** val_pow[:, None], d1 * h ** d1_pow[:, None]  # (slots, n_xi)
        cz = self.coefficients[:, self.disc.element_dofs(0)[element]]  # (n_modes, n_xi, slots)
        cy = self.coefficients[:, self.disc.element_dofs(1)[element]]
        out["W"], out["V"] = np.einsum("mxs,sx->mx", cz, val), np.einsum("mxs,sx->mx", cy, val)
        out["slope_W"], out["slope_V"] = np.einsum("mxs,sx->mx", cz, d1), np.einsum("mxs,sx->mx", cy, d1)
        if derived:
            tension, moment_w, moment_v, slope_mw, slope_mv = self._moments(xi, element, t)
            out["moment_W"], out["moment_V"] = moment_w, moment_v
            # Sw = Mw' − T W' (− gw Φ), the operator's shear
            out["shear_W"], out["shear_V"] = shears(tension, slope_mw, slope_mv, out["slope_W"], out["slope_V"])
            twist = self._twist_in_shears(xi)
            if twist is not None:
                out["shear_W"], out["shear_V"] = out["shear_W"] - twist[0], out["shear_V"] - twist[1]
        return ModeShapes(**out)

    def _moments(
        self, xi: FloatArray, element: IntArray, t: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """The tension at ``xi``, the moments there and their slopes Mw', Mv' as derivatives of the
        moments' Chebyshev interpolants on each element (of stations ``element``, local ``t``).

        The moment Byy Ŵ'' + Byz V̂'' is smooth on an element, so its interpolant at p + 24
        first-kind Chebyshev points is spectrally accurate, and so is its derivative, the shear.
        The operator is evaluated once, at the stations and every element's points together.
        """
        p, edges = self.disc.p, self.disc.edges
        used = np.unique(element)  # the elements with stations, (n_e,)
        a, h = edges[used][:, None], np.diff(edges)[used][:, None]
        n = p + _MOMENT_POINTS
        nodes = np.cos(np.pi * (np.arange(n) + 0.5) / n)
        points = a + 0.5 * h * (nodes + 1)  # (n_e, n)
        c = BeamOperator.of(self.beam).at(np.concatenate([xi, points.ravel()]))
        _, _, d2_pow = _scaling_powers(p)
        _, _, d2 = local_basis(nodes, p, 1.0)
        d2 = d2[None, :, :] * h[:, :, None] ** d2_pow[None, :, None]  # (n_e, slots, n)
        cz = self.coefficients[:, self.disc.element_dofs(0)[used]].transpose(1, 0, 2)  # (n_e, n_modes, slots)
        cy = self.coefficients[:, self.disc.element_dofs(1)[used]].transpose(1, 0, 2)
        on_nodes = slice(xi.size, None)

        def on_points(values: FloatArray) -> FloatArray:
            return np.asarray(values)[on_nodes].reshape(used.size, 1, n)

        # the rigidities at the points, (n_e, 1, n): what moments() reads
        rigidity = c._replace(Byy=on_points(c.Byy), Bzz=on_points(c.Bzz), Byz=on_points(c.Byz))
        strain = None
        k = c.coupled
        if k is not None and 3 in self.disc.planes and np.any(k.Aet != 0):  # a tension-centre offset
            sampled = {name: on_points(getattr(k, name)) for name in ("A", "Aet", "c", "s")}
            rigidity = rigidity._replace(coupled=k._replace(**sampled))
            _, d1 = lobatto_basis(nodes, p, 1.0)
            d1 = d1[None, :, :] * h[:, :, None] ** (np.array([0.0, 0.0] + [0.5] * (p - 1)) - 1.0)[None, :, None]
            strain = self.coefficients[:, self.disc.element_dofs(3)[used]].transpose(1, 0, 2) @ d1  # U'
        moments = np.concatenate(operator_moments(rigidity, cz @ d2, cy @ d2, strain), axis=1)  # (n_e, 2 n_modes, n)
        import scipy.fft  # here, not at import: it is most of pretwist's import time

        coef = scipy.fft.dct(moments, type=2, axis=2) / n
        coef[:, :, 0] /= 2
        deriv = cheb.chebder(coef, axis=2) * (2.0 / h[:, :, None])
        at = np.searchsorted(used, element)  # each station's row among the used elements
        m = np.einsum("xmk,xk->mx", coef[at], cheb.chebvander(t, n - 1))
        q = np.einsum("xmk,xk->mx", deriv[at], cheb.chebvander(t, n - 2))
        count = self.coefficients.shape[0]
        tension = np.asarray(c.T)[: xi.size]
        return tension, m[:count], m[count:], q[:count], q[count:]

    def _twist_in_shears(self, xi: FloatArray) -> tuple[FloatArray, FloatArray] | None:
        """gw Φ and gv Φ at ``xi`` (:func:`~pretwist.model.operator.twist_slope_terms`): what the
        shears Sw = Mw' − T W' − gw Φ, Sv = Mv' − T V' − gv Φ of a rotating coupled beam with an
        offset cg or coned second moments subtract; None when they are zero."""
        k = BeamOperator.of(self.beam).at(xi).coupled
        if k is None:
            return None
        gw, gv = twist_slope_terms(k)
        if not (np.any(gw != 0) or np.any(gv != 0)):
            return None
        phi, _ = self.extension(xi)
        return gw * phi, gv * phi
