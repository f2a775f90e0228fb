"""An independent reference for every solver: multiple shooting with DOP853 on short segments.

Shares no numerical code with pretwist.  Only the beam's laws (``Beam.section``
and, for principal beams, ``B1``, ``B2``, ``twist``) are read from the package:
they define the problem.  Everything else (the first-order state equation, the
boundary rows, the point-load jumps, the determinant) is typed here from the
governing equations (3)-(12)::

    y = (W, W', Mw, Sw, V, V', Mv, Sv)
    W'' = cww Mw + cwv Mv,  Mw' = Sw,  Sw' = lam M W + P      (and the V twins)

with [[cww, cwv], [cwv, cvv]] the inverse of [[Byy, Byz], [Byz, Bzz]], lam = omega^2
(0 for statics) and the boundary conditions derived from the energy
1/2 beta q^2 of each end spring (natural conditions of the variation):

    xi = 0:  g1 W' - g2 Mw = F1,  g1 W + g2 Sw = F2   (V: Mv, Sv for i = 3, 4)
    xi = 1:  g1 W' + g2 Mw = F5,  g1 W - g2 Sw = F6   (V: i = 7, 8)

with g1 = beta/(1 + beta), g2 = 1/(1 + beta).

All segments and all values of lam are integrated at once, as one system in the
local coordinate s in [0, 1] of each segment, by DOP853 at rtol 1e-13.  The
segment ends are the output stations, so the states there come straight out of
the block solve.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.integrate

from pretwist import Beam

Law = Callable[[np.ndarray], np.ndarray]


def _compliance(beam: Beam, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    if beam.B1 is not None and beam.B2 is not None and beam.twist is not None:
        f1, f2, th = 1.0 / beam.B1(x), 1.0 / beam.B2(x), beam.twist(x)
        c, s = np.cos(th), np.sin(th)
        return f1 * c * c + f2 * s * s, (f2 - f1) * s * c, f1 * s * s + f2 * c * c
    sec = beam.section(x)
    det = sec.Byy * sec.Bzz - sec.Byz**2
    return sec.Bzz / det, -sec.Byz / det, sec.Byy / det


def boundary_rows(beta: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """(L, R): condition i reads L[i] y(0) + R[i] y(1) = F_i."""
    b = np.asarray(beta, dtype=float)
    with np.errstate(invalid="ignore"):
        g1 = np.where(np.isinf(b), 1.0, b / (1.0 + b))
    g2 = np.where(np.isinf(b), 0.0, 1.0 / (1.0 + b))
    L = np.zeros((8, 8))
    R = np.zeros((8, 8))
    for plane in (0, 1):
        o = 4 * plane  # state offset: W block or V block
        i = 2 * plane  # condition offset: 0, 1 (W) or 2, 3 (V)
        L[i, o + 1], L[i, o + 2] = g1[i], -g2[i]
        L[i + 1, o + 0], L[i + 1, o + 3] = g1[i + 1], g2[i + 1]
        R[i + 4, o + 1], R[i + 4, o + 2] = g1[i + 4], g2[i + 4]
        R[i + 5, o + 0], R[i + 5, o + 3] = g1[i + 5], -g2[i + 5]
    return L, R


@dataclass(frozen=True)
class Segments:
    """Segment edges (the output stations) and the transfer data for each lam.

    T: (n_lam, n_seg, 8, 8) transfer matrices; p: (n_lam, n_seg, 8) particular
    solutions (zero start) of the loads P, Q.
    """

    edges: np.ndarray
    T: np.ndarray
    p: np.ndarray


def integrate(
    beam: Beam,
    edges: np.ndarray,
    lams: np.ndarray,
    P: Law | None = None,
    Q: Law | None = None,
    rtol: float = 1e-13,
) -> Segments:
    """Transfer matrices and load particular solutions of every segment, for every lam."""
    a, h = edges[:-1], np.diff(edges)
    n_seg, n_lam = h.size, lams.size
    lam = lams[:, None]  # (n_lam, 1) against segments

    def rhs(s: float, y: np.ndarray) -> np.ndarray:
        x = a + h * s
        cww, cwv, cvv = _compliance(beam, x)
        m = beam.section(x).M
        Y = y.reshape(n_lam, n_seg, 8, 9)
        d = np.empty_like(Y)
        d[:, :, 0] = Y[:, :, 1]
        d[:, :, 1] = cww[None, :, None] * Y[:, :, 2] + cwv[None, :, None] * Y[:, :, 6]
        d[:, :, 2] = Y[:, :, 3]
        d[:, :, 3] = (lam * m)[:, :, None] * Y[:, :, 0]
        d[:, :, 4] = Y[:, :, 5]
        d[:, :, 5] = cwv[None, :, None] * Y[:, :, 2] + cvv[None, :, None] * Y[:, :, 6]
        d[:, :, 6] = Y[:, :, 7]
        d[:, :, 7] = (lam * m)[:, :, None] * Y[:, :, 4]
        if P is not None:
            d[:, :, 3, 8] += np.asarray(P(x), dtype=float)[None, :]
        if Q is not None:
            d[:, :, 7, 8] += np.asarray(Q(x), dtype=float)[None, :]
        return (d * h[None, :, None, None]).ravel()

    y0 = np.zeros((n_lam, n_seg, 8, 9))
    y0[..., :8] = np.eye(8)
    sol = scipy.integrate.solve_ivp(rhs, (0.0, 1.0), y0.ravel(), method="DOP853", rtol=rtol, atol=1e-14)
    assert sol.success, sol.message
    end = sol.y[:, -1].reshape(n_lam, n_seg, 8, 9)
    return Segments(edges, end[..., :8], end[..., 8])


def _block_matrix(seg: Segments, k: int, L: np.ndarray, R: np.ndarray) -> np.ndarray:
    n = seg.edges.size - 1
    size = 8 * (n + 1)
    A = np.zeros((size, size))
    eye = np.eye(8)
    for j in range(n):
        A[8 * j : 8 * j + 8, 8 * (j + 1) : 8 * (j + 2)] = eye
        A[8 * j : 8 * j + 8, 8 * j : 8 * j + 8] = -seg.T[k, j]
    A[8 * n :, :8] = L
    A[8 * n :, 8 * n :] = R
    return A


def stations(breaks: Sequence[float] = (), count: int = 41) -> np.ndarray:
    """Output stations: a uniform grid with the breakpoints (table stations, point loads) added."""
    return np.unique(np.concatenate([np.linspace(0.0, 1.0, count), np.asarray(breaks, dtype=float)]))


def solve_states(
    beam: Beam,
    beta: Sequence[float],
    lam: float,
    boundary: np.ndarray,
    *,
    P: Law | None = None,
    Q: Law | None = None,
    points: Sequence[tuple[float, float, float]] = (),
    edges: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """States at the edges for boundary inputs ``boundary`` (8,) or (8, k), loads, and
    point loads (at, P, Q) at interior edges.  Returns (edges, states (n_edges, 8, k))."""
    if edges is None:
        edges = stations([*(p[0] for p in points), *beam.breakpoints])
    seg = integrate(beam, edges, np.array([lam]), P, Q)
    L, R = boundary_rows(beta)
    A = _block_matrix(seg, 0, L, R)
    rhs_b = np.atleast_2d(np.asarray(boundary, dtype=float).T).T  # (8, k)
    k = rhs_b.shape[1]
    n = edges.size - 1
    b = np.zeros((8 * (n + 1), k))
    for j in range(n):
        b[8 * j : 8 * j + 8] = seg.p[0, j][:, None]
    for at, p_w, q_v in points:
        j = int(np.argmin(np.abs(edges - at)))
        assert abs(edges[j] - at) < 1e-14 and 0 < j < n, "point loads sit on interior edges"
        b[8 * (j - 1) + 3] += p_w  # shear jump Sw(at+) - Sw(at-) = P
        b[8 * (j - 1) + 7] += q_v
    b[8 * n :] = rhs_b
    scale = 1.0 / np.max(np.abs(A), axis=1)
    z = np.linalg.solve(A * scale[:, None], b * scale[:, None])
    return edges, z.reshape(n + 1, 8, k)


def static_states(beam: Beam, beta: Sequence[float], edges: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The eight shifting functions' states: (edges, (n_edges, 8 state, 8 input))."""
    return solve_states(beam, beta, 0.0, np.eye(8), edges=edges)


def signed_log_det(
    beam: Beam, beta: Sequence[float], lams: np.ndarray, edges: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """sign and log|det| of the multiple-shooting matrix at every lam (an entire function of lam)."""
    seg = integrate(beam, edges, np.asarray(lams, dtype=float))
    L, R = boundary_rows(beta)
    signs, logs = [], []
    for k in range(lams.size):
        A = _block_matrix(seg, k, L, R)
        sign, logdet = np.linalg.slogdet(A) if A.shape[0] <= _DENSE_LIMIT else _sparse_slogdet(A)
        signs.append(sign)
        logs.append(logdet)
    return np.array(signs), np.array(logs)


_DENSE_LIMIT = 2000  # beyond this the block-bidiagonal matrix is factored sparse (O(n), not O(n^3))


def _sparse_slogdet(A: np.ndarray) -> tuple[float, float]:
    """sign and log|det| by SuperLU with partial pivoting: det = sign(Pr) sign(Pc) prod U_ii."""
    import scipy.sparse
    import scipy.sparse.linalg

    lu = scipy.sparse.linalg.splu(scipy.sparse.csc_matrix(A), diag_pivot_thresh=1.0)
    u = lu.U.diagonal()
    sign = float(np.prod(np.sign(u))) * _parity(lu.perm_r) * _parity(lu.perm_c)
    return sign, float(np.sum(np.log(np.abs(u))))


def _parity(perm: np.ndarray) -> float:
    """+1 for an even permutation, -1 for an odd one (n minus the number of cycles)."""
    seen = np.zeros(perm.size, dtype=bool)
    cycles = 0
    for start in range(perm.size):
        if not seen[start]:
            cycles += 1
            j = start
            while not seen[j]:
                seen[j] = True
                j = perm[j]
    return 1.0 if (perm.size - cycles) % 2 == 0 else -1.0


def eigenvalue_edges(beam: Beam, lam_max: float) -> np.ndarray:
    """Segments short enough that the fundamental matrices stay moderate at lam_max."""
    bounds = beam.rigidity_bounds
    rate = (lam_max * bounds[3] / bounds[0]) ** 0.25  # the largest local wavenumber
    n = int(max(16, np.ceil(rate / 1.5)))
    # table stations are segment ends: DOP853 must not step across a kink of the laws
    return np.unique(np.concatenate([np.linspace(0.0, 1.0, n + 1), np.asarray(beam.breakpoints, dtype=float)]))


def refine_roots(
    beam: Beam, beta: Sequence[float], guesses: np.ndarray, relative: float = 1e-7
) -> tuple[np.ndarray, np.ndarray]:
    """Roots of the shooting determinant near each guess lam (> 0), and whether each bracket
    lam (1 +- relative) held a sign change.

    The determinant is sampled at lam (1 - relative), lam, lam (1 + relative); the root
    of the quadratic through the three samples (scaled by |det(lam)|) is returned.
    """
    g = np.asarray(guesses, dtype=float)
    edges = eigenvalue_edges(beam, float(np.max(g)) * 1.1)
    lams = np.concatenate([g * (1 - relative), g, g * (1 + relative)])
    sign, logdet = signed_log_det(beam, beta, lams, edges)
    n = g.size
    roots = np.empty(n)
    bracketed = np.empty(n, dtype=bool)
    for k in range(n):
        ref = max(logdet[k], logdet[n + k], logdet[2 * n + k])
        f = np.array([sign[j] * np.exp(logdet[j] - ref) for j in (k, n + k, 2 * n + k)])
        bracketed[k] = f[0] * f[2] < 0
        t = np.array([-relative, 0.0, relative])
        c2, c1, c0 = np.polyfit(t, f, 2)
        candidates = np.roots([c2, c1, c0]) if abs(c2) > 0 else np.array([-c0 / c1])
        candidates = candidates[np.isreal(candidates)].real
        best = candidates[np.argmin(np.abs(candidates))] if candidates.size else np.nan
        roots[k] = g[k] * (1 + best)
    return roots, bracketed


def sign_pattern(beam: Beam, beta: Sequence[float], roots: np.ndarray) -> np.ndarray:
    """Sign of the determinant at the midpoints between consecutive simple roots (sorted, > 0).

    One simple root between two midpoints flips the sign; a missed root (or an odd
    number of them) leaves two neighbours with the same sign.
    """
    r = np.sort(np.asarray(roots, dtype=float))
    mids = np.concatenate([[0.5 * r[0]], 0.5 * (r[:-1] + r[1:])])
    edges = eigenvalue_edges(beam, float(r[-1]) * 1.1)
    sign, _ = signed_log_det(beam, beta, mids, edges)
    return sign
