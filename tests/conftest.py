"""Shared fixtures: the paper's beams, and independent reference solvers."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate

from pretwist import Beam
from pretwist.io.paper import fig2_blade as paper_fig2_blade


@pytest.fixture
def fig2_blade() -> Beam:
    """The tapered blade of Figs. 2-3 with theta = pi*xi (M = 1 - 0.1 xi, see the seed README)."""
    return paper_fig2_blade()


@pytest.fixture
def odd_blade() -> Beam:
    """Twisted and tapered, with non-unit scales everywhere, and a non-linear twist law."""
    return Beam.principal(
        B1="2.5*(1 - 0.4*xi)**2", B2="37*(1 - 0.3*xi)**3", twist="1.3*xi*(2 - xi) + 0.2", M="3.1*(1 - 0.5*xi)"
    )


def shoot_static(beam: Beam, ends_beta: np.ndarray, xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """g, gbar of shape (8, n_xi) from :func:`shoot_static_states`."""
    states = shoot_static_states(beam, ends_beta, xi)
    return states[0], states[4]


def shoot_static_states(beam: Beam, ends_beta: np.ndarray, xi: np.ndarray) -> np.ndarray:
    """Shifting functions by shooting: integrate the first-order static system with DOP853.

    Shares no code with pretwist.solvers.statics: the state (W, W', Mw, Sw, V, V', Mv, Sv)
    obeys W'' = (Bzz Mw - Byz Mv)/D, Mw' = Sw, Sw' = 0 (and the y twins), and the
    eight boundary conditions (18)-(25) are imposed on the propagated fundamental
    matrix.  Returns the states (W, W', Mw, Sw, V, V', Mv, Sv) of each g_i: (8, 8, n_xi).
    """

    def rhs(x: float, y: np.ndarray) -> np.ndarray:
        s = beam.section(np.array([x]))
        byy, bzz, byz = s.Byy[0], s.Bzz[0], s.Byz[0]
        d = byy * bzz - byz**2
        Y = y.reshape(8, 8)
        out = np.zeros_like(Y)
        out[0] = Y[1]
        out[1] = (bzz * Y[2] - byz * Y[6]) / d
        out[2] = Y[3]
        out[4] = Y[5]
        out[5] = (byy * Y[6] - byz * Y[2]) / d
        out[6] = Y[7]
        return out.ravel()

    sol = scipy.integrate.solve_ivp(
        rhs,
        (0.0, 1.0),
        np.eye(8).ravel(),
        method="DOP853",
        rtol=1e-13,
        atol=1e-15,
        dense_output=True,
        t_eval=None,
    )
    assert sol.success
    beta = np.asarray(ends_beta, dtype=float)
    with np.errstate(invalid="ignore"):
        g1 = np.where(np.isinf(beta), 1.0, beta / (1 + beta))
    g2 = 1 / (1 + beta)
    # boundary operator rows in state coordinates, independently typed from Eqs. (18)-(25)
    L = np.zeros((8, 8))
    R = np.zeros((8, 8))
    L[0, 1], L[0, 2] = g1[0], -g2[0]
    L[1, 0], L[1, 3] = g1[1], g2[1]
    L[2, 5], L[2, 6] = g1[2], -g2[2]
    L[3, 4], L[3, 7] = g1[3], g2[3]
    R[4, 1], R[4, 2] = g1[4], g2[4]
    R[5, 0], R[5, 3] = g1[5], -g2[5]
    R[6, 5], R[6, 6] = g1[6], g2[6]
    R[7, 4], R[7, 7] = g1[7], -g2[7]
    phi1 = sol.y[:, -1].reshape(8, 8)
    initial = np.linalg.solve(L + R @ phi1, np.eye(8))  # columns: y(0) for each unit input
    return np.stack([sol.sol(x).reshape(8, 8) @ initial for x in xi], axis=-1)  # (8, 8, n)


def assert_cli_rejects(args: list[str], field: str, *, cwd: Path | None = None) -> None:
    """Run ``pretwist ARGS`` in a fresh process: status 2, nothing on stdout, and exactly
    one stderr line that starts with ``error:`` and names ``field``; no traceback."""
    proc = subprocess.run([sys.executable, "-m", "pretwist.cli", *args], capture_output=True, text=True, cwd=cwd)
    assert proc.returncode == 2, proc.stderr
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:") and field in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr


def as_from_a_terminal() -> None:
    """``preexec_fn`` of a child that a test interrupts with SIGINT: SIGINT at its default, as a
    shell starts a foreground job.  (A suite run as a background job, ``make test &``, has SIGINT
    ignored, and its children would inherit that: Ctrl-C could never reach them.)"""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)
