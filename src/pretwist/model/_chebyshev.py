"""Piecewise Chebyshev series on [0, 1]: adaptive fits, exact integrals, evaluation.

A smooth function is sampled at Chebyshev points of a panel and its
Chebyshev coefficients are computed with a DCT; the degree doubles until the
trailing coefficients fall below a tolerance relative to the function's scale
(the "chopping" rule of Chebfun, simplified), and a panel that does not
converge by the maximum degree is split in two.  Panels always break at the
law's declared breakpoints (table stations), where it is only C¹.

Integration of a Chebyshev series is exact (:func:`numpy.polynomial.chebyshev.chebint`),
so the only error of an integral is the discarded tail, which is returned as
an error estimate.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.polynomial.chebyshev as cheb
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

_MIN_POINTS = 17
_MAX_POINTS = 513
_MAX_PANELS = 256
_EPS = np.finfo(float).eps


def _coefficients(values: FloatArray) -> FloatArray:
    """Chebyshev coefficients from values at Chebyshev points of the second kind.

    ``values`` has shape (n, k) at x_j = cos(π j/(n−1)), j = 0..n−1 (descending).
    """
    n = values.shape[0]
    import scipy.fft  # here, not at import: it is most of pretwist's import time

    c = scipy.fft.dct(values, type=1, axis=0) / (n - 1)
    c[0] /= 2
    c[-1] /= 2
    return np.asarray(c, dtype=float)


def _points(n: int) -> FloatArray:
    return np.cos(np.pi * np.arange(n) / (n - 1))


@dataclass(frozen=True)
class PiecewiseChebyshev:
    """k functions, each a Chebyshev series on every panel of [0, 1].

    Attributes
    ----------
    edges
        Panel edges, shape (n_panels + 1,), from 0 to 1.
    coefficients
        Shape (n_panels, n, k): the series of every panel, padded with zeros to
        the longest one (exact), so that every operation is one array operation
        over all panels.
    error
        Estimated max-norm error of each function, shape (k,).
    """

    edges: FloatArray
    coefficients: FloatArray
    error: FloatArray

    @property
    def count(self) -> int:
        return int(self.coefficients.shape[2])

    def __call__(self, x: ArrayLike) -> FloatArray:
        """Values at ``x`` (1-D), shape (k, n_x): Clenshaw's recurrence, vectorised over points."""
        xs = np.atleast_1d(np.asarray(x, dtype=float))
        panel = np.clip(np.searchsorted(self.edges, xs, side="right") - 1, 0, self.coefficients.shape[0] - 1)
        a, b = self.edges[panel], self.edges[panel + 1]
        t = ((2.0 * xs - (a + b)) / (b - a))[:, None]
        c = self.coefficients
        b1 = np.zeros((xs.size, self.count))
        b2 = np.zeros_like(b1)
        for j in range(c.shape[1] - 1, 0, -1):
            b1, b2 = 2.0 * t * b1 - b2 + c[panel, j], b1
        return np.asarray((t * b1 - b2 + c[panel, 0]).T, dtype=float)

    def integral(self) -> PiecewiseChebyshev:
        """The running integral ∫₀^ξ f, exact for the series; error grows by ≤ 1 (length of [0, 1])."""
        half = 0.5 * np.diff(self.edges)[:, None, None]
        integ = half * cheb.chebint(self.coefficients, lbnd=-1.0, axis=1)
        ends = np.sum(integ, axis=1)  # each panel's integral (the series at t = 1)
        integ[:, 0, :] += np.cumsum(ends, axis=0) - ends  # plus all the panels before it
        return PiecewiseChebyshev(self.edges, integ, self.error.copy())

    def times_x(self) -> PiecewiseChebyshev:
        """The series of ξ·f(ξ), exact: ξ = (a + b)/2 + (b − a)/2 · t on each panel."""
        a, b = self.edges[:-1, None, None], self.edges[1:, None, None]
        grown = 0.5 * (b - a) * _times_t(self.coefficients)
        grown[:, :-1] += 0.5 * (a + b) * self.coefficients
        return PiecewiseChebyshev(self.edges, grown, self.error.copy())

    def stack(self, other: PiecewiseChebyshev) -> PiecewiseChebyshev:
        """Both sets of functions on the same panels (edges must agree)."""
        assert np.array_equal(self.edges, other.edges)
        n = max(self.coefficients.shape[1], other.coefficients.shape[1])
        coefs = np.concatenate([_padded(self.coefficients, n), _padded(other.coefficients, n)], axis=2)
        return PiecewiseChebyshev(self.edges, coefs, np.concatenate([self.error, other.error]))

    def columns(self, order: Sequence[int]) -> PiecewiseChebyshev:
        """The functions ``order``, in that order."""
        index = list(order)
        return PiecewiseChebyshev(self.edges, self.coefficients[:, :, index], self.error[index])


def _padded(coefficients: FloatArray, n: int) -> FloatArray:
    """Coefficients (P, m, k) padded with zero rows to (P, n, k)."""
    out = np.zeros((coefficients.shape[0], n, coefficients.shape[2]))
    out[:, : coefficients.shape[1]] = coefficients
    return out


def fit(
    function: Callable[[FloatArray], FloatArray],
    *,
    breakpoints: Sequence[float] = (),
    tolerance: float = 4 * _EPS,
    max_points: int = _MAX_POINTS,
    max_panels: int = _MAX_PANELS,
) -> PiecewiseChebyshev:
    """Fit the k functions ``function(x) -> (k, n)`` on [0, 1] adaptively.

    Each panel's series is chopped at ``tolerance`` (relative to each function's
    size on the panel; :func:`standard_chop` decides where a quick test does not,
    see :func:`_chop`); a panel whose series is not resolved at ``max_points``
    points (513 by default) is split.  All panels at the same number of points
    are sampled by one call of ``function`` (a table of 1000 stations is fitted
    in a few array operations).  The returned ``error`` is the size of the
    discarded tail plus the sampling round-off; for a panel left unresolved (too
    many panels, or one shorter than 1e-6) it is the whole upper half of its
    series, so callers can refuse it.
    """
    edges_in = np.array([0.0, *sorted(float(p) for p in breakpoints if 0.0 < p < 1.0), 1.0])
    pending: dict[int, list[tuple[float, float]]] = {_MIN_POINTS: list(zip(edges_in[:-1], edges_in[1:], strict=True))}
    done: list[tuple[float, float, FloatArray, FloatArray]] = []
    scale: FloatArray | None = None
    while pending:
        n = min(pending)
        panels = np.array(pending.pop(n))
        a, b = panels[:, 0:1], panels[:, 1:2]
        x = 0.5 * (a + b) + 0.5 * (b - a) * _points(n)  # (P, n)
        values = np.asarray(function(x.ravel()), dtype=float).reshape(-1, *x.shape).transpose(2, 1, 0)  # (n, P, k)
        sampled = np.max(np.abs(values), axis=(0, 1))
        scale = np.maximum(sampled if scale is None else np.maximum(scale, sampled), np.finfo(float).tiny)
        coef = _coefficients(values.reshape(n, -1)).reshape(values.shape)
        keep = _chop(coef, tolerance)
        total = len(done) + sum(len(v) for v in pending.values()) + panels.shape[0]
        for i, (left, right) in enumerate(panels):
            if keep[i] < n:
                error = np.sum(np.abs(coef[keep[i] :, i]), axis=0) + n * _EPS * scale
                done.append((left, right, coef[: keep[i], i], error))
            elif n < max_points:
                pending.setdefault(2 * n - 1, []).append((left, right))
            elif total + 1 > max_panels or (right - left) < 1e-6:
                # unresolved: the whole upper half of the series is the (pessimistic) error,
                # which the callers compare with their tolerance
                done.append((left, right, coef[:, i], np.sum(np.abs(coef[n // 2 :, i]), axis=0)))
            else:
                mid = 0.5 * (left + right)
                pending.setdefault(_MIN_POINTS, []).extend([(left, mid), (mid, right)])
                total += 1
    done.sort(key=lambda item: item[0])
    edges = np.array([d[0] for d in done] + [done[-1][1]])
    width = max(d[2].shape[0] for d in done)
    coefficients = np.zeros((len(done), width, done[0][2].shape[1]))
    for i, d in enumerate(done):
        coefficients[i, : d[2].shape[0]] = d[2]
    error = np.max(np.array([d[3] for d in done]), axis=0)
    return PiecewiseChebyshev(edges, coefficients, error)


def _chop(coef: FloatArray, tolerance: float) -> NDArray[np.int_]:
    """How many leading coefficients each panel of ``coef`` (n, P, k) needs; n when some
    column is unresolved (:func:`standard_chop` of every column, at once)."""
    n, panels, k = coef.shape
    keep = standard_chop_columns(coef.reshape(n, panels * k), tolerance).reshape(panels, k)
    return np.asarray(np.max(keep, axis=1), dtype=int)


def standard_chop(coefficients: FloatArray, tolerance: float) -> int:
    """Aurentz and Trefethen's chopping rule for one series (see :func:`standard_chop_columns`)."""
    return int(standard_chop_columns(np.asarray(coefficients, dtype=float)[:, None], tolerance)[0])


def _times_t(coef: FloatArray) -> FloatArray:
    """Coefficients of t·f(t) for the columns f of ``coef`` (..., n, k); shape (..., n + 1, k).

    t T₀ = T₁ and t Tⱼ = (Tⱼ₊₁ + Tⱼ₋₁)/2.  Written out rather than by
    :func:`numpy.polynomial.chebyshev.chebmulx`, which trims trailing zeros and so
    returns columns of different lengths when a coefficient is exactly zero.
    """
    n = coef.shape[-2]
    out = np.zeros(coef.shape[:-2] + (n + 1, coef.shape[-1]))
    out[..., 1, :] = coef[..., 0, :]
    if n > 1:
        out[..., 2:, :] += 0.5 * coef[..., 1:, :]
        out[..., :-2, :] += 0.5 * coef[..., 1:, :]
    return out


def standard_chop_columns(coefficients: FloatArray, tolerance: float) -> NDArray[np.int_]:
    """Aurentz and Trefethen's chopping rule ("Chopping a Chebyshev series", ACM TOMS 43, 2017),
    for every column of ``coefficients`` (n, C) at once.

    Returns how many leading coefficients of each column to keep; n means the
    series is not resolved.  The rule looks for a plateau in the normalised,
    monotone envelope of |cₖ| (where round-off takes over), so a function
    sampled with noise above ε, such as a compliance whose determinant lost
    digits to cancellation, is accepted at its noise level instead of being
    refined for ever; then it keeps the coefficients up to the minimum of
    log₁₀ envelope plus a ramp of slope ⅓·|log₁₀ tol|.
    """
    n, columns = coefficients.shape
    if n < 17:
        return np.full(columns, n)
    envelope = np.maximum.accumulate(np.abs(coefficients)[::-1], axis=0)[::-1]
    zero = envelope[0] == 0.0
    envelope = envelope / np.where(zero, 1.0, envelope[0])
    log_tol = np.log(tolerance)
    # the plateau test at every j (0-based; the paper's j is j + 1) whose partner j2 is in range
    j = np.arange(1, n)
    j2 = np.floor(1.25 * (j + 1) + 5.5).astype(int) - 1  # MATLAB's round, half away from zero
    j, j2 = j[j2 <= n - 1], j2[j2 <= n - 1]
    e1, e2 = envelope[j], envelope[j2]
    with np.errstate(divide="ignore", invalid="ignore"):
        plateau_at = (e1 == 0.0) | (e2 / e1 > 3.0 * (1.0 - np.log(e1) / log_tol))
    found = np.any(plateau_at, axis=0)
    first = np.argmax(plateau_at, axis=0)
    plateau = j[first] - 1
    keep = np.full(columns, n)
    keep[zero] = 1
    index = np.arange(columns)
    at_plateau = envelope[plateau, index]
    exact = found & ~zero & (at_plateau == 0.0)
    keep[exact] = plateau[exact] + 1
    ramped = found & ~zero & ~exact
    floor = tolerance ** (7.0 / 6.0)
    j3 = np.sum(envelope >= floor, axis=0)
    ramp_end = j2[first] + 1
    short = j3 < ramp_end
    ramp_end = np.where(short, j3 + 1, ramp_end)
    rows = np.arange(n)[:, None]
    env = np.where(short & (rows == ramp_end - 1), floor, envelope)
    with np.errstate(divide="ignore"):
        slope = -np.log10(tolerance) / 3.0 / np.maximum(ramp_end - 1, 1)
        cc = np.where(rows < ramp_end, np.log10(env) + rows * slope, np.inf)
    keep[ramped] = np.maximum(np.argmin(cc, axis=0), 1)[ramped]
    return keep
