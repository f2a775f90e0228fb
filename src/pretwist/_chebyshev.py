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
import scipy.fft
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
        One array per panel, shape (degree + 1, k).
    error
        Estimated max-norm error of each function, shape (k,).
    """

    edges: FloatArray
    coefficients: tuple[FloatArray, ...]
    error: FloatArray

    @property
    def count(self) -> int:
        return int(self.coefficients[0].shape[1])

    def __call__(self, x: ArrayLike) -> FloatArray:
        """Values at ``x`` (1-D), shape (k, n_x)."""
        xs = np.atleast_1d(np.asarray(x, dtype=float))
        out = np.empty((self.count, xs.size))
        panel = np.clip(np.searchsorted(self.edges, xs, side="right") - 1, 0, len(self.coefficients) - 1)
        for p in np.unique(panel):
            mask = panel == p
            a, b = self.edges[p], self.edges[p + 1]
            t = (2.0 * xs[mask] - (a + b)) / (b - a)
            out[:, mask] = cheb.chebval(t, self.coefficients[p])
        return out

    def integral(self) -> PiecewiseChebyshev:
        """The running integral ∫₀^ξ f, exact for the series; error grows by ≤ 1 (length of [0, 1])."""
        new: list[FloatArray] = []
        offset = np.zeros(self.count)
        for p, coef in enumerate(self.coefficients):
            half = 0.5 * (self.edges[p + 1] - self.edges[p])
            integ = cheb.chebint(coef, lbnd=-1.0, scl=half, axis=0)
            integ[0] += offset
            new.append(integ)
            offset = np.asarray(cheb.chebval(1.0, integ), dtype=float)
        return PiecewiseChebyshev(self.edges, tuple(new), self.error.copy())

    def times_x(self) -> PiecewiseChebyshev:
        """The series of ξ·f(ξ), exact."""
        new = []
        for p, coef in enumerate(self.coefficients):
            a, b = self.edges[p], self.edges[p + 1]
            # ξ = (a + b)/2 + (b − a)/2 · t on the panel
            xt = _times_t(coef)
            grown = np.zeros((coef.shape[0] + 1, coef.shape[1]))
            grown[:-1] = 0.5 * (a + b) * coef
            grown += 0.5 * (b - a) * xt
            new.append(grown)
        return PiecewiseChebyshev(self.edges, tuple(new), self.error.copy())

    def stack(self, other: PiecewiseChebyshev) -> PiecewiseChebyshev:
        """Both sets of functions on the same panels (edges must agree)."""
        assert np.array_equal(self.edges, other.edges)
        coefs = []
        for a, b in zip(self.coefficients, other.coefficients, strict=True):
            n = max(a.shape[0], b.shape[0])
            m = np.zeros((n, a.shape[1] + b.shape[1]))
            m[: a.shape[0], : a.shape[1]] = a
            m[: b.shape[0], a.shape[1] :] = b
            coefs.append(m)
        return PiecewiseChebyshev(self.edges, tuple(coefs), np.concatenate([self.error, other.error]))

    @property
    def degrees(self) -> tuple[int, ...]:
        return tuple(c.shape[0] - 1 for c in self.coefficients)


def fit(
    function: Callable[[FloatArray], FloatArray],
    *,
    breakpoints: Sequence[float] = (),
    tolerance: float = 4 * _EPS,
    max_points: int = _MAX_POINTS,
    max_panels: int = _MAX_PANELS,
) -> PiecewiseChebyshev:
    """Fit the k functions ``function(x) -> (k, n)`` on [0, 1] adaptively.

    Each panel's series is chopped by :func:`standard_chop` at ``tolerance``
    (relative to each function's size on the panel); a panel whose series is
    not resolved at ``max_points`` points (513 by default) is split.  The returned ``error``
    is the size of the discarded tail plus the sampling round-off; for a panel
    left unresolved (too many panels, or one shorter than 1e-6) it is the whole
    upper half of its series, so callers can refuse it.
    """
    edges_in = [0.0, *sorted(float(p) for p in breakpoints if 0.0 < p < 1.0), 1.0]
    pending = [(edges_in[i], edges_in[i + 1]) for i in range(len(edges_in) - 1)]
    done: list[tuple[float, float, FloatArray, FloatArray]] = []
    scale = None
    while pending:
        a, b = pending.pop(0)
        n = _MIN_POINTS
        while True:
            x = 0.5 * (a + b) + 0.5 * (b - a) * _points(n)
            values = np.atleast_2d(np.asarray(function(x), dtype=float)).T  # (n, k)
            if scale is None:
                scale = np.maximum(np.max(np.abs(values), axis=0), np.finfo(float).tiny)
            else:
                scale = np.maximum(scale, np.max(np.abs(values), axis=0))
            coef = _coefficients(values)
            keep = _chop_columns(coef, tolerance)
            if keep < n:
                error = np.sum(np.abs(coef[keep:]), axis=0) + n * _EPS * scale
                done.append((a, b, coef[:keep], error))
                break
            if n >= max_points:
                if len(done) + len(pending) + 2 > max_panels or (b - a) < 1e-6:
                    # unresolved: the whole upper half of the series is the (pessimistic) error,
                    # which the callers compare with their tolerance
                    done.append((a, b, coef, np.sum(np.abs(coef[n // 2 :]), axis=0)))
                    break
                mid = 0.5 * (a + b)
                pending[:0] = [(a, mid), (mid, b)]
                break
            n = 2 * n - 1
    done.sort(key=lambda item: item[0])
    edges = np.array([d[0] for d in done] + [done[-1][1]])
    error = np.max(np.array([d[3] for d in done]), axis=0)
    return PiecewiseChebyshev(edges, tuple(d[2] for d in done), error)


def _times_t(coef: FloatArray) -> FloatArray:
    """Coefficients of t·f(t) for the columns f of ``coef`` (n, k); shape (n + 1, k).

    t T₀ = T₁ and t Tⱼ = (Tⱼ₊₁ + Tⱼ₋₁)/2.  Written out rather than by
    :func:`numpy.polynomial.chebyshev.chebmulx`, which trims trailing zeros and so
    returns columns of different lengths when a coefficient is exactly zero.
    """
    n = coef.shape[0]
    out = np.zeros((n + 1,) + coef.shape[1:])
    out[1] = coef[0]
    if n > 1:
        out[2:] += 0.5 * coef[1:]
        out[:-2] += 0.5 * coef[1:]
    return out


def _chop_columns(coef: FloatArray, tolerance: float) -> int:
    """How many leading rows of ``coef`` (n, k) every column needs; n when some column is unresolved."""
    return max(standard_chop(coef[:, j], tolerance) for j in range(coef.shape[1]))


def standard_chop(coefficients: FloatArray, tolerance: float) -> int:
    """Aurentz and Trefethen's chopping rule ("Chopping a Chebyshev series", ACM TOMS 43, 2017).

    Returns how many leading coefficients to keep; ``len(coefficients)`` means
    the series is not resolved.  The rule looks for a plateau in the
    normalised, monotone envelope of |cₖ| (where round-off takes over), so a
    function sampled with noise above ε, such as a compliance whose
    determinant lost digits to cancellation, is accepted at its noise level
    instead of being refined for ever; then it keeps the coefficients up to
    the minimum of log₁₀ envelope plus a ramp of slope ⅓·|log₁₀ tol|.
    """
    n = coefficients.size
    if n < 17:
        return n
    envelope = np.maximum.accumulate(np.abs(coefficients)[::-1])[::-1]
    if envelope[0] == 0.0:
        return 1
    envelope = envelope / envelope[0]
    log_tol = np.log(tolerance)
    plateau = -1
    j2 = 0
    for j in range(1, n):  # 0-based j; the paper's j is j + 1
        j2 = int(np.floor(1.25 * (j + 1) + 5.5)) - 1  # MATLAB's round, half away from zero
        if j2 > n - 1:
            return n
        e1, e2 = envelope[j], envelope[j2]
        if e1 == 0.0 or e2 / e1 > 3.0 * (1.0 - np.log(e1) / log_tol):
            plateau = j - 1
            break
    if envelope[plateau] == 0.0:
        return plateau + 1
    floor = tolerance ** (7.0 / 6.0)
    j3 = int(np.sum(envelope >= floor))
    ramp_end = j2 + 1
    env = envelope.copy()
    if j3 < ramp_end:
        ramp_end = j3 + 1
        env[ramp_end - 1] = floor
    cc = np.log10(env[:ramp_end]) + np.linspace(0.0, -np.log10(tolerance) / 3.0, ramp_end)
    return max(int(np.argmin(cc)), 1)
