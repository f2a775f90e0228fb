"""An independent transient solver: Hermite-cubic FE in space, Radau in time.

Shares no code with pretwist's response module.  Boundary inputs are applied
the conventional finite-element way: a rigid restraint (beta = inf) makes its
degree of freedom prescribed, u_p = F(t), moved to the right-hand side with
its inertia and stiffness couplings; a finite spring adds beta to the diagonal
and the load beta F(t) + F*(t) on the conjugate degree of freedom.  The
semi-discrete system is solved in its own complete set of FE modes (none
truncated), each advanced by the exact recurrence for piecewise-linear forcing
on a fine uniform step (error O(dt^2), ~1e-8 here): an implicit integrator
such as Radau crawls on the stiff FE spectrum excited by prescribed motions.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import scipy.linalg

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from _fe_hermite import _hermite, matrices  # noqa: E402


def boundary_dof(i: int, elements: int) -> int:
    """Global dof of boundary quantity i = 1..8 (node dofs W, W', V, V')."""
    last = 4 * elements
    return [1, 0, 3, 2, last + 1, last + 0, last + 3, last + 2][i - 1]


def shape_at(x: float, elements: int) -> tuple[np.ndarray, np.ndarray]:
    """Global dofs and Hermite values of the W-plane functions at station x."""
    h = 1.0 / elements
    e = min(int(x / h), elements - 1)
    t = 2 * (x - e * h) / h - 1
    n, _ = _hermite(np.array([t]), h)
    return np.array([0, 1, 4, 5]) + 4 * e, n[:, 0]


def _rotating_terms(K, M, elements, tension, spin_w, spin_v, tip_mass):
    """Add a geometric stiffness ∫ T N' N'ᵀ (both planes), springs ∫ k N Nᵀ per plane (spin
    softening is a negative k) and a tip mass, written here from the Hermite cubics' slopes."""
    gt, gw = np.polynomial.legendre.leggauss(8)
    h = 1.0 / elements
    j = 2 / h
    n, _ = _hermite(gt, h)
    d1 = np.stack([j * (3 * gt**2 - 3) / 4, (3 * gt**2 - 2 * gt - 1) / 4, -j * (3 * gt**2 - 3) / 4,
                   (3 * gt**2 + 2 * gt - 1) / 4])  # fmt: skip
    for e in range(elements):
        x = e * h + 0.5 * h * (gt + 1)
        w = 0.5 * h * gw
        iz = np.array([0, 1, 4, 5]) + 4 * e
        iy = iz + 2
        if tension is not None:
            kg = (d1 * w * tension(x)) @ d1.T
            K[np.ix_(iz, iz)] += kg
            K[np.ix_(iy, iy)] += kg
        if spin_w is not None:
            K[np.ix_(iz, iz)] += (n * w * spin_w(x)) @ n.T
        if spin_v is not None:
            K[np.ix_(iy, iy)] += (n * w * spin_v(x)) @ n.T
    if tip_mass:
        last = 4 * elements
        M[last, last] += tip_mass
        M[last + 2, last + 2] += tip_mass


def solve(
    beam, betas, tau, *, F=None, Fstar=None, points=(), P=None, Q=None, elements=40, xi=(0.5, 1.0),
    tension=None, spin_w=None, spin_v=None, tip_mass=0.0, tip_spin=(0.0, 0.0),
):  # fmt: skip
    """W, V at stations ``xi`` and instants ``tau``; F, Fstar: {i: (f, f', f'')} callables of t.

    ``tension``, ``spin_w``, ``spin_v`` are functions of ξ (a rotating beam), ``tip_mass`` a
    concentrated mass at ξ = 1 and ``tip_spin`` its point springs on W(1), V(1)."""
    F = F or {}
    Fstar = Fstar or {}

    def section(x):
        s = beam.section(x)
        return s.Byy, s.Bzz, s.Byz, s.M

    K, M = matrices(section, elements)
    _rotating_terms(K, M, elements, tension, spin_w, spin_v, tip_mass)
    last = 4 * elements
    K[last, last] += tip_spin[0]
    K[last + 2, last + 2] += tip_spin[1]
    size = K.shape[0]
    prescribed = {}
    force_terms = []  # (dof, callable)
    for i in range(1, 9):
        d = boundary_dof(i, elements)
        beta = betas[i - 1]
        if math.isinf(beta):
            if i in F:
                prescribed[d] = F[i]
            else:
                prescribed[d] = (lambda t: 0.0, lambda t: 0.0, lambda t: 0.0)
        else:
            K[d, d] += beta
            if i in F:
                force_terms.append((d, lambda t, f=F[i][0], b=beta: b * f(t)))
            if i in Fstar:
                force_terms.append((d, Fstar[i][0]))
    pdofs = np.array(sorted(prescribed), dtype=int)
    fdofs = np.array([d for d in range(size) if d not in prescribed])
    Mff, Kff = M[np.ix_(fdofs, fdofs)], K[np.ix_(fdofs, fdofs)]
    Mfp, Kfp = M[np.ix_(fdofs, pdofs)], K[np.ix_(fdofs, pdofs)]
    # distributed loads: consistent nodal loads by 8-point Gauss per element
    gt, gw = np.polynomial.legendre.leggauss(8)
    h = 1.0 / elements
    nvals, _ = _hermite(gt, h)
    stations = [(e * h + 0.5 * h * (gt + 1), np.array([0, 1, 4, 5]) + 4 * e) for e in range(elements)]
    point_shapes = [(shape_at(p[0], elements), p[1], p[2]) for p in points]

    def load(t):
        f = np.zeros(size)
        for d, fn in force_terms:
            f[d] += fn(t)
        for x, dofs in stations:
            if P is not None:
                f[dofs] += nvals @ (0.5 * h * gw * P(x, t))
            if Q is not None:
                f[dofs + 2] += nvals @ (0.5 * h * gw * Q(x, t))
        for (dofs, n), pfun, qfun in point_shapes:
            if pfun is not None:
                f[dofs] += n * pfun(t)
            if qfun is not None:
                f[dofs + 2] += n * qfun(t)
        return f

    def motion(t, k):
        return np.array([prescribed[d][k](t) for d in pdofs])

    nf = fdofs.size
    # complete FE modal basis of the free dofs: Phi^T Mff Phi = I, Phi^T Kff Phi = diag(omega^2)
    omega2, Phi = scipy.linalg.eigh(Kff, Mff)
    omega = np.sqrt(omega2)
    dt = 5e-4
    steps = int(np.ceil(float(tau[-1]) / dt))
    grid = np.linspace(0.0, steps * dt, steps + 1)
    dt = grid[1] - grid[0]
    forcing = np.array([load(t)[fdofs] - Mfp @ motion(t, 2) - Kfp @ motion(t, 0) for t in grid])  # (n_t, nf)
    g = forcing @ Phi  # modal forcing (n_t, nf)
    c, s_ = np.cos(omega * dt), np.sin(omega * dt)
    q = np.zeros(nf)
    qd = np.zeros(nf)
    history = np.zeros((grid.size, nf))
    for j in range(steps):
        g0, g1 = g[j], g[j + 1]
        slope = (g1 - g0) / dt
        # exact solution of q'' + w^2 q = g0 + slope*s over one step (piecewise-linear forcing)
        q_new = q * c + qd * s_ / omega + g0 / omega2 * (1 - c) + slope / omega2 * (dt - s_ / omega)
        qd_new = -q * omega * s_ + qd * c + g0 / omega * s_ + slope / omega2 * (1 - c)
        q, qd = q_new, qd_new
        history[j + 1] = q
    u = np.array([np.interp(tau, grid, history[:, k]) for k in range(nf)])  # (nf, n_tau)
    sol_y = Phi @ u
    full = np.zeros((size, tau.size))
    full[fdofs] = sol_y
    for d in pdofs:
        full[d] = [prescribed[d][0](t) for t in tau]
    W = np.zeros((tau.size, len(xi)))
    V = np.zeros_like(W)
    for j, x in enumerate(xi):
        dofs, n = shape_at(x, elements)
        W[:, j] = n @ full[dofs]
        V[:, j] = n @ full[dofs + 2]
    return W, V
