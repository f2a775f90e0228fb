"""A conventional finite-element model of the coupled bending problem (the baseline).

Two-node Hermite-cubic elements with four degrees of freedom per node
(W, W', V, V'), the section rotated at four Gauss points per element, and a
consistent mass matrix: the method of BModes-class blade codes.  Kept out of
the package on purpose; it shares no code with pretwist.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

_GAUSS_T, _GAUSS_W = np.polynomial.legendre.leggauss(4)


def _hermite(t: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Values and ξ-curvatures of the four cubics at t in [-1, 1]; (4, n) each."""
    n = np.stack([(1 - t) ** 2 * (2 + t) / 4, h / 2 * (1 - t) ** 2 * (1 + t) / 4,
                  (1 + t) ** 2 * (2 - t) / 4, h / 2 * (1 + t) ** 2 * (t - 1) / 4])  # fmt: skip
    j = 2 / h
    d2 = np.stack([j**2 * 1.5 * t, j * (3 * t - 1) / 2, -(j**2) * 1.5 * t, j * (3 * t + 1) / 2])
    return n, d2


def matrices(section, elements: int) -> tuple[np.ndarray, np.ndarray]:
    """Global K and M of ``elements`` equal elements; ``section(xi) -> (Byy, Bzz, Byz, M)``."""
    nodes = elements + 1
    size = 4 * nodes
    K = np.zeros((size, size))
    M = np.zeros((size, size))
    h = 1.0 / elements
    n, d2 = _hermite(_GAUSS_T, h)
    for e in range(elements):
        xi = e * h + 0.5 * h * (_GAUSS_T + 1)
        byy, bzz, byz, m = section(xi)
        w = 0.5 * h * _GAUSS_W
        kzz = (d2 * w * byy) @ d2.T
        kyy = (d2 * w * bzz) @ d2.T
        kzy = (d2 * w * byz) @ d2.T
        mm = (n * w * m) @ n.T
        iz = np.array([0, 1, 4, 5]) + 4 * e  # W, W' at both nodes
        iy = iz + 2  # V, V'
        K[np.ix_(iz, iz)] += kzz
        K[np.ix_(iy, iy)] += kyy
        K[np.ix_(iz, iy)] += kzy
        K[np.ix_(iy, iz)] += kzy.T
        M[np.ix_(iz, iz)] += mm
        M[np.ix_(iy, iy)] += mm
    return K, M


def cantilever_frequencies(section, elements: int, count: int) -> np.ndarray:
    """First ``count`` Λ of the clamped-free beam (root dofs removed), K x = Λ² M x."""
    K, M = matrices(section, elements)
    keep = np.arange(4, K.shape[0])
    lam = scipy.linalg.eigh(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], eigvals_only=True,
                            subset_by_index=[0, count - 1])  # fmt: skip
    return np.sqrt(lam)
