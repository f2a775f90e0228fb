"""The exact interval integrals behind the transient solver (pretwist.responses._duhamel)."""

import math

import numpy as np
import pytest
import scipy.integrate

from pretwist.responses._duhamel import accumulate, interval_integrals, lobatto, phi_functions, refine_grid


@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")  # cannot prove 1e-14; is good to it
def test_phi_functions_match_quadrature_of_their_definition_on_both_branches():
    """phi_k(z) = int_0^1 e^{z(1-t)} t^(k-1)/(k-1)! dt, for |z| below and above the switch at 4."""
    z = np.array([1e-8, 0.3 + 0.2j, -1 + 3.9j, 3.99j, 4.01j, -3 + 10j, 50j, -0.5, -40.0])
    phi = phi_functions(z, 6)
    for k in range(1, 7):
        for zi, value in zip(z, phi[:, k - 1], strict=True):

            def part(t, f, zi=zi, k=k):
                return f(np.exp(zi * (1 - t)) * t ** (k - 1) / math.factorial(k - 1))

            re = scipy.integrate.quad(part, 0, 1, args=(np.real,), epsabs=1e-17, epsrel=1e-14, limit=400)[0]
            im = scipy.integrate.quad(part, 0, 1, args=(np.imag,), epsabs=1e-17, epsrel=1e-14, limit=400)[0]
            assert abs(value - (re + 1j * im)) <= 1e-13 * abs(re + 1j * im) + 1e-16, (zi, k)


def test_duhamel_integral_of_a_cosine_is_exact_at_any_frequency():
    """I(t) = int_0^t e^{lam(t-s)} cos(3s) ds in closed form, with lam*dt up to 15."""
    lam = np.array([-0.1 + 5j, 20j, -2 + 300j])
    grid = np.linspace(0, 5, 101)
    theta, _ = lobatto(5)
    nodes = grid[:-1, None] + np.diff(grid)[:, None] * theta
    values = np.broadcast_to(np.cos(3 * nodes), (3, *nodes.shape)).astype(complex)
    c, _ = interval_integrals(lam, grid, values)
    got = accumulate(lam, grid, c)
    for k, lk in enumerate(lam):
        up = np.exp(lk * grid) * (np.exp((3j - lk) * grid) - 1) / (3j - lk)
        down = np.exp(lk * grid) * (np.exp((-3j - lk) * grid) - 1) / (-3j - lk)
        np.testing.assert_allclose(got[k], 0.5 * (up + down), atol=1e-12)


def test_refined_grid_and_its_samples_always_match():
    """Even when the passes run out, the samples returned are those of the grid returned."""

    def forcing(s):
        return np.exp(40j * s)[None, :]

    for passes in (0, 1, 3):
        grid, values = refine_grid(np.linspace(0, 1, 3), forcing, 0.0, passes=passes)
        assert values.shape[1] == grid.size - 1
