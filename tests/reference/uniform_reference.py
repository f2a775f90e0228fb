"""Closed-form frequencies of uniform, untwisted beams with any end springs.

Independent of pretwist: W = a1 cos kx + a2 sin kx + a3 exp(-kx) + a4 exp(-k(1-x))
with k^4 = lambda M/B, and the four boundary conditions of one plane (Eqs. 29-36
with Byz = 0) give a 4x4 determinant in k whose roots are the natural
frequencies Lambda = k^2 sqrt(B/M).  The exponential pair spans the same space
as cosh, sinh but stays bounded, so the determinant keeps full precision at
high k.  Roots are bracketed by a fine sign scan and closed with Brent's method
(checked against the tabulated clamped-clamped root 17.27875965739948).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.optimize


def _functions(k: float, x: float) -> np.ndarray:
    """Rows: W, W', W'', W''' of the four fundamental solutions at x."""
    c, s = math.cos(k * x), math.sin(k * x)
    d, u = math.exp(-k * x), math.exp(-k * (1 - x))
    return np.array(
        [
            [c, s, d, u],
            [-k * s, k * c, -k * d, k * u],
            [-(k**2) * c, -(k**2) * s, k**2 * d, k**2 * u],
            [k**3 * s, -(k**3) * c, -(k**3) * d, k**3 * u],
        ]
    )


def _condition_rows(k: float, rigidity: float, betas: tuple[float, float, float, float]) -> np.ndarray:
    """Rows of (29)-(36) for one plane: rotation and translation at 0, then at 1."""
    f0, f1 = _functions(k, 0.0), _functions(k, 1.0)
    rows = []
    conditions = (
        (betas[0], f0, "rot", -1),
        (betas[1], f0, "trans", -1),
        (betas[2], f1, "rot", 1),
        (betas[3], f1, "trans", 1),
    )
    for beta, f, kind, side in conditions:
        g1 = 1.0 if math.isinf(beta) else beta / (1 + beta)
        g2 = 0.0 if math.isinf(beta) else 1 / (1 + beta)
        if kind == "rot":  # left: g1 W' - g2 B W'' ; right: g1 W' + g2 B W''
            rows.append(g1 * f[1] + side * g2 * rigidity * f[2])
        else:  # left: g1 W + g2 B W''' ; right: g1 W - g2 B W'''
            rows.append(g1 * f[0] - side * g2 * rigidity * f[3])
    return np.array(rows)


def _scaled_det(k: float, rigidity: float, betas: tuple[float, float, float, float]) -> float:
    rows = _condition_rows(k, rigidity, betas)
    rows = rows / np.maximum(np.linalg.norm(rows, axis=1, keepdims=True), 1e-300)
    return float(np.linalg.det(rows))


def plane_frequencies(
    rigidity: float, mass: float, betas: tuple[float, float, float, float], count: int, k_max: float = 60.0
) -> list[float]:
    """First ``count`` nonzero Lambda of one plane (rigid-body zeros are not included)."""
    ks = np.linspace(1e-3, k_max, 4000)  # roots are ~pi apart in k
    values = np.array([_scaled_det(k, rigidity, betas) for k in ks])
    roots = []
    for a, b, fa, fb in zip(ks[:-1], ks[1:], values[:-1], values[1:], strict=True):
        if fa == 0.0:
            roots.append(a)
        elif fa * fb < 0:
            roots.append(scipy.optimize.brentq(_scaled_det, a, b, args=(rigidity, betas), xtol=1e-15, rtol=1e-15))
        if len(roots) == count:
            break
    return [k**2 * math.sqrt(rigidity / mass) for k in roots]
