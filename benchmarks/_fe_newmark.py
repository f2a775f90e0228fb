"""The baseline of the response benchmark: Hermite-cubic FE with Newmark time stepping.

Prescribed boundary displacements are the conventional way: the restrained
degrees of freedom follow F(t), and their inertia and stiffness couplings move to
the right-hand side.  Newmark's average-acceleration rule (gamma = 1/2,
beta = 1/4: unconditionally stable, second order), with the effective stiffness
factorised once.  Shares no code with pretwist.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.sparse

from _fe_hermite import _hermite, matrices


def response(section, prescribed, tau_end, dt, stations, elements=40, outputs=None):
    """W, V at ``stations`` and the instants ``outputs`` (a subset of the step grid).

    ``prescribed``: {dof: (u(t), u''(t))}, vectorised callables; all other dofs free,
    the beam starting at rest.
    """
    K, M = matrices(section, elements)
    size = K.shape[0]
    pdofs = np.array(sorted(prescribed))
    fdofs = np.array([d for d in range(size) if d not in prescribed])
    Mff, Kff = M[np.ix_(fdofs, fdofs)], K[np.ix_(fdofs, fdofs)]
    Mfp, Kfp = M[np.ix_(fdofs, pdofs)], K[np.ix_(fdofs, pdofs)]
    steps = int(round(tau_end / dt))
    t = np.linspace(0.0, steps * dt, steps + 1)
    up = np.array([prescribed[d][0](t) for d in pdofs])  # (n_p, n_t)
    ap = np.array([prescribed[d][1](t) for d in pdofs])
    force = -(Mfp @ ap + Kfp @ up)  # (n_f, n_t)
    beta, gamma = 0.25, 0.5
    a0, a2, a3 = 1 / (beta * dt**2), 1 / (beta * dt), 1 / (2 * beta) - 1
    # the dofs (W, W', V, V' node by node) make K and M banded: a banded Cholesky and a sparse
    # M product per step, the strongest fair form of the scheme (dense LAPACK was 40x slower)
    A = Kff + a0 * Mff
    rows, cols = np.nonzero(A)
    band = int(np.max(np.abs(rows - cols)))
    lower = np.zeros((band + 1, A.shape[0]))
    for k in range(band + 1):
        lower[k, : A.shape[0] - k] = np.diag(A, -k)
    factor = scipy.linalg.cholesky_banded(lower, lower=True)
    Mff_sparse = scipy.sparse.csr_matrix(Mff)
    u = np.zeros(fdofs.size)
    v = np.zeros(fdofs.size)
    a = np.linalg.solve(Mff, force[:, 0])
    keep = np.searchsorted(t, outputs) if outputs is not None else np.arange(t.size)
    stored = np.zeros((fdofs.size, t.size))
    for n in range(steps):
        rhs = force[:, n + 1] + Mff_sparse @ (a0 * u + a2 * v + a3 * a)
        u_new = scipy.linalg.cho_solve_banded((factor, True), rhs)
        a_new = a0 * (u_new - u) - a2 * v - a3 * a
        v = v + dt * ((1 - gamma) * a + gamma * a_new)
        u, a = u_new, a_new
        stored[:, n + 1] = u
    full = np.zeros((size, keep.size))
    full[fdofs] = stored[:, keep]
    full[pdofs] = up[:, keep]
    h = 1.0 / elements
    W = np.zeros((keep.size, len(stations)))
    V = np.zeros_like(W)
    for j, x in enumerate(stations):
        e = min(int(x / h), elements - 1)
        n_, _ = _hermite(np.array([2 * (x - e * h) / h - 1]), h)
        dofs = np.array([0, 1, 4, 5]) + 4 * e
        W[:, j] = n_[:, 0] @ full[dofs]
        V[:, j] = n_[:, 0] @ full[dofs + 2]
    return W, V
