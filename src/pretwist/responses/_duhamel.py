"""Exact Duhamel integrals of piecewise-polynomial forcing (the time integration of Eq. 49).

For each mode, with λ = −ζΛ + iΛ_d, the integral I(τ) = ∫₀^τ e^{λ(τ−s)} G(s) ds is
accumulated over a grid 0 = s₀ < s₁ < … of intervals.  On each interval the
forcing is replaced by its degree-d interpolant at Chebyshev–Lobatto points,
G(s_j + θΔ) = Σₖ βₖ θᵏ, and integrated exactly against the exponential::

    ∫_{s_j}^{s_j+Δ} e^{λ(s_j+Δ−s)} G(s) ds = Δ Σₖ βₖ k! φ_{k+1}(λΔ),

with the φ-functions of exponential integrators (φ₀ = eᶻ, φ_{k+1} = (φₖ − 1/k!)/z,
by Taylor series for |z| < 4).  For d = 1 this is Nigam and Jennings'
exact integration of piecewise-linear excitation, so a sampled record with its
samples on the grid is integrated exactly.  The error is that of the
interpolant alone, whatever ΛΔ is; the size of the last Chebyshev coefficient
on each interval estimates it.  Intervals are then chained,
I(s_{j+1}) = e^{λΔ} I(s_j) + c_j, by cumulative sums in blocks short enough
that e^{ζΛs} cannot overflow.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from ..errors import ConvergenceError

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

DEGREE = 5
_TAYLOR_RADIUS = 4.0
_TAYLOR_TERMS = 32  # 4^32/(32+k)! < 1e-17
_BLOCK_GROWTH = 200.0  # largest ζΛ·(block length) before a block is closed


@lru_cache(maxsize=8)
def lobatto(d: int) -> tuple[FloatArray, FloatArray]:
    """Chebyshev–Lobatto points θ on [0, 1] (ascending) and the inverse Vandermonde of θᵏ."""
    theta = np.asarray(0.5 * (1 - np.cos(np.pi * np.arange(d + 1) / d)), dtype=float)
    inverse = np.asarray(np.linalg.inv(np.vander(theta, d + 1, increasing=True)), dtype=float)
    theta.flags.writeable = False
    inverse.flags.writeable = False
    return theta, inverse


def phi_functions(z: ComplexArray, count: int) -> ComplexArray:
    """φ₁..φ_count at z (any shape); result shape z.shape + (count,).

    For |z| < 4: φ_count by Horner's rule on its Taylor series, then the
    backward recurrence φₖ = z φₖ₊₁ + 1/k!, which only multiplies by small z
    (stable).  For |z| ≥ 4: the forward recurrence φₖ₊₁ = (φₖ − 1/k!)/z, which
    only divides by large z (stable).
    """
    z = np.asarray(z, dtype=complex)
    out = np.empty(z.shape + (count,), dtype=complex)
    small = np.abs(z) < _TAYLOR_RADIUS
    if np.any(small):
        zs = z[small]
        top = np.full(zs.shape, 1.0 / math.factorial(_TAYLOR_TERMS - 1 + count), dtype=complex)
        for m in range(_TAYLOR_TERMS - 2, -1, -1):
            top = top * zs + 1.0 / math.factorial(m + count)
        out[small, count - 1] = top
        for k in range(count - 1, 0, -1):
            out[small, k - 1] = zs * out[small, k] + 1.0 / math.factorial(k)
    if np.any(~small):
        zl = z[~small]
        current = np.exp(zl)  # φ₀
        for k in range(count):
            current = (current - 1.0 / math.factorial(k)) / zl
            out[~small, k] = current
    return out


def interval_integrals(
    lam: ComplexArray, grid: FloatArray, values: ComplexArray, d: int = DEGREE
) -> tuple[ComplexArray, FloatArray]:
    """c_j = ∫ over interval j of e^{λ(s_{j+1}−s)} G(s) ds, and each interval's error estimate.

    ``values``: G at the Lobatto nodes of every interval, shape (n_modes, n_int, d + 1).
    Returns c (n_modes, n_int) and an estimate of ∫|G − interpolant| over each
    interval, (n_modes, n_int).
    """
    _, inverse = lobatto(d)
    delta = np.diff(grid)  # (n_int,)
    beta = values @ inverse.T  # monomial coefficients, (n_modes, n_int, d+1)
    z = lam[:, None] * delta[None, :]
    phis = phi_functions(z, d + 1)  # (n_modes, n_int, d+1)
    factorials = np.array([float(math.factorial(k)) for k in range(d + 1)])
    c = delta[None, :] * np.sum(beta * factorials * phis, axis=-1)
    # a last coefficient at the round-off of the values (16ε of their size; the DCT sums d + 1
    # of them) is noise, not interpolation error: summed as if it were over thousands of
    # intervals it dwarfed the real error of the high modes, and no refinement of the grid
    # lowered it (see benchmarks/DESIGN_MEASUREMENTS.md)
    noise = 16 * np.finfo(float).eps * np.max(np.abs(values), axis=-1)
    tail = np.maximum(_interpolation_tail(values, d) - noise, 0.0)
    return c, np.asarray(tail * delta[None, :], dtype=float)


def accumulate(lam: ComplexArray, grid: FloatArray, c: ComplexArray) -> ComplexArray:
    """I at every grid point from I(0) = 0 and I(s_{j+1}) = e^{λΔ_j} I(s_j) + c_j; (n_modes, n_grid)."""
    n_modes, n_int = c.shape
    out = np.zeros((n_modes, n_int + 1), dtype=complex)
    growth = float(np.max(-lam.real)) if lam.size else 0.0
    start = 0
    carry = np.zeros(n_modes, dtype=complex)
    while start < n_int:
        if growth > 0:
            limit = grid[start] + _BLOCK_GROWTH / growth
            stop = int(np.searchsorted(grid, limit, side="right")) - 1
            stop = min(max(stop, start + 1), n_int)
        else:
            stop = n_int
        s0 = grid[start]
        offsets = grid[start + 1 : stop + 1] - s0  # (k,)
        # I(s_k) = e^{λ(s_k − s0)} [carry + Σ_{j<k} e^{−λ(s_{j+1} − s0)} c_j]
        scaled = np.exp(-lam[:, None] * offsets[None, :]) * c[:, start:stop]
        partial = carry[:, None] + np.cumsum(scaled, axis=1)
        out[:, start + 1 : stop + 1] = np.exp(lam[:, None] * offsets[None, :]) * partial
        carry = out[:, stop]
        start = stop
    return out


def polynomial_moments(grid: FloatArray, values: FloatArray, d: int = DEGREE) -> tuple[FloatArray, FloatArray]:
    """Running ∫₀^τ G and ∫₀^τ s G at the grid points, exact for the interpolants (rigid modes)."""
    _, inverse = lobatto(d)
    delta = np.diff(grid)
    beta = values @ inverse.T  # (n_modes, n_int, d+1)
    k = np.arange(d + 1)
    zeroth = delta * np.sum(beta / (k + 1), axis=-1)
    first = delta * np.sum(beta * (grid[:-1, None] / (k + 1) + delta[:, None] / (k + 2)), axis=-1)
    pad = np.zeros(values.shape[:1] + (1,))
    return np.concatenate([pad, np.cumsum(zeroth, axis=1)], axis=1), np.concatenate(
        [pad, np.cumsum(first, axis=1)], axis=1
    )


#: The most Lobatto nodes of an integration grid: the forcing of every mode is held at each
#: (complex, so 16 bytes a mode and node: 100 modes at the cap take 3.2 GB)
MAX_GRID_NODES = 2_000_000


def refine_grid(
    grid: FloatArray,
    forcing: Callable[[FloatArray], ComplexArray],
    tolerance: float,
    d: int = DEGREE,
    passes: int = 8,
) -> tuple[FloatArray, ComplexArray]:
    """Halve intervals whose interpolation error exceeds ``tolerance``·max|G|, up to ``passes`` times.

    Returns the grid and G at its Lobatto nodes, (n_modes, n_int, d+1).  The samples
    always belong to the grid returned; what the last pass leaves unresolved shows in
    the error estimate of :func:`interval_integrals`.
    """
    theta, _ = lobatto(d)
    for remaining in range(passes, -1, -1):
        delta = np.diff(grid)
        if delta.size * (d + 1) > MAX_GRID_NODES:
            raise ConvergenceError(
                f"the time integration needs more than {delta.size} intervals over tau = {grid[0]:g} to "
                f"{grid[-1]:g} (at most {MAX_GRID_NODES // (d + 1)}); shorten the span of the instants, or pass a "
                "looser tolerance"
            )
        nodes = grid[:-1, None] + delta[:, None] * theta[None, :]
        flat = forcing(nodes.ravel())
        values = flat.reshape(flat.shape[0], delta.size, d + 1)
        scale = np.maximum(np.max(np.abs(values), axis=(1, 2)), np.finfo(float).tiny)
        bad = np.any(_interpolation_tail(values, d) > tolerance * scale[:, None], axis=0)
        if remaining == 0 or not np.any(bad):
            break
        mids = 0.5 * (grid[:-1][bad] + grid[1:][bad])
        grid = np.sort(np.concatenate([grid, mids]))
    return grid, values


def _interpolation_tail(values: ComplexArray, d: int) -> FloatArray:
    """Half the last Chebyshev coefficient of each interval's interpolant (DCT-I of the Lobatto
    values): the size of the interpolation error; shape values.shape[:-1]."""
    import scipy.fft  # here, not at import: it is most of pretwist's import time

    real = scipy.fft.dct(values.real, type=1, axis=-1) / d
    imag = scipy.fft.dct(values.imag, type=1, axis=-1) / d
    return np.asarray(np.abs(real[..., -1] + 1j * imag[..., -1]) / 2, dtype=float)
