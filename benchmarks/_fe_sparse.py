"""The sparse Hermite-cubic finite-element baseline for table blades (a peer's method, done well).

Two-node Hermite-cubic elements, four degrees of freedom per node (W, W', V, V'), the
section rotated at four Gauss points per element, a consistent mass matrix, elements on
the table's stations (``per_interval`` of them between two stations), vectorised
assembly into CSC matrices, and shift-invert Lanczos (scipy's ``eigsh`` about 0 with a
sparse LU): the strongest fair form of what BModes-class codes do.  The section is
interpolated from the raw table here, piecewise linearly as ElastoDyn reads it; nothing
is shared with pretwist.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

_GAUSS_T, _GAUSS_W = np.polynomial.legendre.leggauss(4)


def mesh(stations: np.ndarray, per_interval: int) -> np.ndarray:
    """Element edges: each interval between stations split into ``per_interval`` equal ones."""
    parts = [np.linspace(a, b, per_interval + 1)[:-1] for a, b in zip(stations[:-1], stations[1:], strict=True)]
    return np.concatenate([*parts, stations[-1:]])


def section(table: dict[str, np.ndarray], x: np.ndarray) -> tuple[np.ndarray, ...]:
    """Byy, Bzz, Byz, M at ``x`` from a principal table (xi, B1, B2, twist [rad], M), read linearly."""
    b1, b2, theta, m = (np.interp(x, table["xi"], table[k]) for k in ("B1", "B2", "twist", "M"))
    c, s = np.cos(theta), np.sin(theta)
    return b1 * c**2 + b2 * s**2, b2 * c**2 + b1 * s**2, (b2 - b1) * s * c, m


def cantilever_frequencies(table: dict[str, np.ndarray], per_interval: int, count: int) -> np.ndarray:
    """First ``count`` Λ of the clamped-free blade, K x = Λ² M x."""
    edges = mesh(np.asarray(table["xi"], dtype=float), per_interval)
    h = np.diff(edges)[:, None]
    t = _GAUSS_T[None, :]
    x = edges[:-1, None] + 0.5 * h * (t + 1)  # (E, 4)
    byy, bzz, byz, m = section(table, x)
    w = 0.5 * h * _GAUSS_W
    tt = np.broadcast_to(t, x.shape)
    n = np.stack([(1 - tt) ** 2 * (2 + tt) / 4, h / 2 * (1 - tt) ** 2 * (1 + tt) / 4,
                  (1 + tt) ** 2 * (2 - tt) / 4, h / 2 * (1 + tt) ** 2 * (tt - 1) / 4], axis=1)  # fmt: skip
    j = 2 / h
    d2 = np.stack([j**2 * 1.5 * tt, j * (3 * tt - 1) / 2, -(j**2) * 1.5 * tt, j * (3 * tt + 1) / 2], axis=1)
    d2t, nt = d2.transpose(0, 2, 1), n.transpose(0, 2, 1)
    kzz = (d2 * (w * byy)[:, None, :]) @ d2t
    kyy = (d2 * (w * bzz)[:, None, :]) @ d2t
    kzy = (d2 * (w * byz)[:, None, :]) @ d2t
    mm = (n * (w * m)[:, None, :]) @ nt
    e = np.arange(edges.size - 1)[:, None]
    iz = np.array([0, 1, 4, 5])[None, :] + 4 * e  # W, W' at both nodes
    iy = iz + 2  # V, V'
    index = np.concatenate([iz, iy], axis=1)  # (E, 8)
    zero = np.zeros_like(mm)
    block_k = np.block([[kzz, kzy], [kzy.transpose(0, 2, 1), kyy]])
    block_m = np.block([[mm, zero], [zero, mm]])
    rows = np.broadcast_to(index[:, :, None], block_k.shape).ravel()
    cols = np.broadcast_to(index[:, None, :], block_k.shape).ravel()
    size = 4 * edges.size
    K = scipy.sparse.csc_matrix((block_k.ravel(), (rows, cols)), shape=(size, size))
    M = scipy.sparse.csc_matrix((block_m.ravel(), (rows, cols)), shape=(size, size))
    K, M = K[4:, 4:], M[4:, 4:]  # the clamped root
    lam = scipy.sparse.linalg.eigsh(K, k=count, M=M, sigma=0.0, which="LM", return_eigenvectors=False)
    return np.sqrt(np.sort(lam))
