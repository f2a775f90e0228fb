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
            xt = cheb.chebmulx(coef) if coef.ndim == 1 else np.apply_along_axis(cheb.chebmulx, 0, coef)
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
) -> PiecewiseChebyshev:
    """Fit the k functions ``function(x) -> (k, n)`` on [0, 1] adaptively.

    The series of each panel is chopped where its coefficients have decayed to
    ``tolerance`` times the function's scale on [0, 1]; a panel whose series has
    not decayed at :data:`_MAX_POINTS` points is split.  The returned ``error``
    is the size of the discarded tail (a few times the last kept coefficients).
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
            tail = np.max(np.abs(coef[-3:]), axis=0)
            if np.all(tail <= tolerance * scale):
                keep = _chop(coef, tolerance * scale)
                error = np.sum(np.abs(coef[keep:]), axis=0) + n * _EPS * scale
                done.append((a, b, coef[:keep], error))
                break
            if n >= _MAX_POINTS:
                if len(done) + len(pending) + 2 > _MAX_PANELS or (b - a) < 1e-6:
                    done.append((a, b, coef, np.sum(np.abs(coef[-8:]), axis=0)))
                    break
                mid = 0.5 * (a + b)
                pending[:0] = [(a, mid), (mid, b)]
                break
            n = 2 * n - 1
    done.sort(key=lambda item: item[0])
    edges = np.array([d[0] for d in done] + [done[-1][1]])
    error = np.max(np.array([d[3] for d in done]), axis=0)
    return PiecewiseChebyshev(edges, tuple(d[2] for d in done), error)


def _chop(coef: FloatArray, threshold: FloatArray) -> int:
    """Number of leading coefficients to keep: all up to the last one above threshold."""
    above = np.any(np.abs(coef) > threshold, axis=1)
    idx = np.nonzero(above)[0]
    return int(idx[-1] + 1) if idx.size else 1
