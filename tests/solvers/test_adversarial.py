"""Adversarial cases through every solver, against the independent multiple-shooting reference.

The cases (tests/reference/adversarial.py) are random smooth beams with B2/B1 up to 1e4,
pretwist up to 3 pi (some varying as sin 2 pi xi), tip masses down to 0.05 and
springs from 1e-8 to 1e8 mixed with 0 and inf, with a fixed seed.  The
reference (tests/reference/shooting_reference.py) shares no numerical code with pretwist;
its own accuracy, DOP853 at rtol 1e-13 on short segments, is about 1e-13
relative, so "true error" below means the difference from it less that floor.
The larger sweep is benchmarks/adversarial.py.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from pretwist import (
    Beam,
    ConvergenceError,
    Ends,
    HarmonicLoads,
    HarmonicPoint,
    ResonanceError,
    StaticallySingularError,
    harmonic_response,
    natural_frequencies,
    shifting_functions,
)
from pretwist.model._chebyshev import PiecewiseChebyshev, standard_chop
from reference.adversarial import case
from reference.shooting_reference import refine_roots, sign_pattern, solve_states, static_states

REFERENCE_FLOOR = 2e-14  # the reference moves by < 1e-15 between rtol 1e-12 and 3e-14 (measured); 20x that
SEEDS = list(range(2000, 2008))
inf = math.inf


def _elastic_case(seed: int):  # noqa: ANN202 - a test helper
    c = case(seed)
    modes = natural_frequencies(c.beam, c.ends, 7)
    return c, modes


@pytest.mark.parametrize("seed", SEEDS)
def test_galerkin_frequencies_and_estimates_against_shooting(seed: int) -> None:
    c, modes = _elastic_case(seed)
    k = modes.rigid_body_modes
    lam = modes.frequencies[k:]
    roots, bracketed = refine_roots(c.beam, c.ends.beta, lam**2)
    assert bracketed.all(), c.text  # each Galerkin value is within 1e-7 of a root of the determinant
    reference = np.sqrt(roots)
    error = np.abs(lam - reference)
    assert np.all(error <= 1e-11 * reference), c.text
    # the estimate is never below the true error (beyond the reference's own accuracy)
    assert np.all(error <= modes.error_estimate[k:] + REFERENCE_FLOOR * reference), c.text
    # no missed root: the determinant changes sign once between consecutive frequencies
    if np.all(np.diff(roots) > 1e-6 * roots[1:]):
        signs = sign_pattern(c.beam, c.ends.beta, roots)
        assert np.all(signs[1:] == -signs[:-1]), c.text


@pytest.mark.parametrize("seed", SEEDS[:5])
def test_transfer_frequencies_are_right_or_refused(seed: int) -> None:
    c, modes = _elastic_case(seed)
    try:
        transfer = natural_frequencies(c.beam, c.ends, 7, method="transfer")
    except ConvergenceError as refusal:  # it may say it cannot reach 1e-10; it must not be wrong
        assert "reached only" in str(refusal)
        return
    k = modes.rigid_body_modes
    roots, _ = refine_roots(c.beam, c.ends.beta, modes.frequencies[k:] ** 2)
    reference = np.sqrt(roots)
    error = np.abs(transfer.frequencies[k:] - reference)
    assert np.all(error <= 1e-10 * reference), c.text
    assert np.all(error <= transfer.error_estimate[k:] + REFERENCE_FLOOR * reference), c.text


def test_transfer_soft_and_stiff_springs_is_right_or_refused() -> None:
    """The case that returned 1.012e-4 and 2.417e-4 (estimates 3e-13) for Lambda = 1.7320508e-4."""
    beam = Beam.fixed_frame(Byy=1, Bzz=10)
    ends = Ends.from_betas([0, 0, 0, 0, 1e-8, 1e8, 1e-8, 1e8])
    galerkin = natural_frequencies(beam, ends, 4)
    np.testing.assert_allclose(galerkin.frequencies[:2], math.sqrt(3e-8), rtol=1e-8)  # 3 beta / (int xi^2)
    try:
        transfer = natural_frequencies(beam, ends, 4, method="transfer")
    except ConvergenceError:
        return
    error = np.abs(transfer.frequencies - galerkin.frequencies)
    assert np.all(error <= transfer.error_estimate + galerkin.error_estimate)


@pytest.mark.parametrize("seed", SEEDS)
def test_shifting_functions_against_shooting(seed: int) -> None:
    c = case(seed)
    try:
        sf = shifting_functions(c.beam, c.ends)
    except StaticallySingularError:
        assert any(m.shape[0] for m in c.ends.rigid_body_motions().values())
        return
    edges, states = static_states(c.beam, c.ends.beta)
    values = sf.evaluate(edges)
    mine = np.stack([values.g, values.slope, values.moment, values.shear, values.gbar, values.slope_bar])
    theirs = np.stack([states[:, j, :].T for j in (0, 1, 2, 3, 4, 5)])  # (quantity, input, station)
    size = np.max(np.abs(theirs), axis=(0, 2))  # each shifting function's size
    error = np.max(np.abs(mine - theirs), axis=(0, 2))
    assert np.all(error <= 1e-9 * size), c.text
    assert np.all(np.max(np.abs(values.g - theirs[0]), axis=1) <= sf.error_estimate + 1e-12 * size), c.text


@pytest.mark.parametrize("ratio", [1e3, 1e4])
@pytest.mark.parametrize("turns", [0.5, 3.0])
def test_statics_of_strongly_coupled_beams(ratio: float, turns: float) -> None:
    """B2/B1 = 1e3 and 1e4 crashed (a Chebyshev column lost a trailing zero); several turns too."""
    beam = Beam.principal(B1=1, B2=ratio, twist=f"{2 * turns}*pi*xi")
    ends = Ends.from_restraints(left="clamped", right="free")
    sf = shifting_functions(beam, ends)
    edges, states = static_states(beam, ends.beta)
    g = sf.evaluate(edges)
    for mine, j in ((g.g, 0), (g.gbar, 4), (g.moment, 2)):
        theirs = states[:, j, :].T
        size = np.max(np.abs(theirs), axis=1)
        assert np.all(np.max(np.abs(mine - theirs), axis=1) <= 1e-9 * np.maximum(size, 1e-300))
    assert sf.error_estimate < 1e-11


def test_times_x_keeps_every_column_when_a_coefficient_is_zero() -> None:
    coef = np.array([[1.0, 2.0], [0.5, 0.0], [0.25, 0.0]])  # column 2 ends in exact zeros
    series = PiecewiseChebyshev(np.array([0.0, 1.0]), coef[None], np.zeros(2))
    x = np.linspace(0, 1, 7)
    np.testing.assert_allclose(series.times_x()(x), series(x) * x, atol=1e-15)


def test_standard_chop_accepts_a_noise_plateau_and_refuses_an_unresolved_series() -> None:
    n = np.arange(64)
    rng = np.random.default_rng(1)
    resolved = 0.5**n + 1e-13 * rng.standard_normal(64)  # geometric decay into noise at 1e-13
    cut = standard_chop(resolved, 1e-12)
    assert 30 < cut < 50  # 0.5^40 = 1e-12: kept up to where the decay meets the noise
    assert standard_chop(1.0 / (1.0 + n), 1e-12) == 64  # algebraic decay: not resolved at 64


# --- harmonic ------------------------------------------------------------------------------------

FAST_TWIST = Beam.principal(
    B1="0.4*(1 + 0.4*sin(2*pi*xi))", B2="9*(1 + 0.4*sin(2*pi*xi))", twist="3*pi*sin(2*pi*xi)", M="exp(-2.9*xi)"
)
HINGED_SOFT = Ends.from_betas([1e-8, inf, 1e-8, inf, 1e-8, inf, 1e-8, inf])
LOADS = HarmonicLoads.of(
    F={6: 0.01, 1: 0.02},
    Fstar={3: 0.01},
    P="0.1*(1 + xi)",
    Q="0.05*sin(pi*xi)",
    points=(HarmonicPoint(at=0.37, P=0.01, Q=-0.02),),
)


def _reference_harmonic(beam: Beam, ends: Ends, omega: float, loads: HarmonicLoads) -> tuple[np.ndarray, ...]:
    points = [(p.at, p.P, p.Q) for p in loads.points]
    edges, states = solve_states(
        beam, ends.beta, omega**2, loads.boundary_amplitudes(ends), P=loads.P, Q=loads.Q, points=points
    )
    return edges, states[:, 0, 0], states[:, 4, 0]


@pytest.mark.parametrize(("fraction", "allowed"), [(0.3, 1e-7), (1 - 1e-6, 1e-6), (1 + 1e-6, 1e-6)])
def test_harmonic_fast_twist_both_methods_against_shooting(fraction: float, allowed: float) -> None:
    """The direct solver was off by 3.7e-4 here with an estimate of 0.0, and ~100% at 1e-6 from Lambda1."""
    lam1 = natural_frequencies(FAST_TWIST, HINGED_SOFT, 1).frequencies[0]
    omega = fraction * lam1
    edges, W, V = _reference_harmonic(FAST_TWIST, HINGED_SOFT, omega, LOADS)
    peak = max(np.max(np.abs(W)), np.max(np.abs(V)))
    for method in ("direct", "modal"):
        r = harmonic_response(FAST_TWIST, HINGED_SOFT, omega, LOADS, method=method)
        w, v = r.amplitudes(edges)
        error = max(np.max(np.abs(w.real - W)), np.max(np.abs(v.real - V)))
        assert error <= allowed * peak, method
        assert r.truncation_estimate > 0.0, method  # a real estimate, never 0.0
        # honest: the estimate covers the difference, up to the reference's accuracy near resonance
        assert error <= r.truncation_estimate + 1e-9 * peak, method


@pytest.mark.parametrize("method", ["direct", "modal"])
def test_resonance_window_is_relative_and_exact_on_both_sides(method: str) -> None:
    for beam, ends in ((FAST_TWIST, HINGED_SOFT), (case(2003).beam, case(2003).ends)):
        modes = natural_frequencies(beam, ends, 6)
        lam = modes.frequencies[modes.rigid_body_modes]
        loads = HarmonicLoads.of(P="1 + xi")
        for side in (-1, 1):
            with pytest.raises(ResonanceError):
                harmonic_response(beam, ends, lam * (1 + side * 1e-10), loads, method=method)
            harmonic_response(beam, ends, lam * (1 + side * 1e-6), loads, method=method)  # not refused


@pytest.mark.parametrize("seed", [2001, 2004, 2006])
def test_harmonic_random_beams_against_shooting(seed: int) -> None:
    c = case(seed)
    modes = natural_frequencies(c.beam, c.ends, 3)
    omega = 0.5 * modes.frequencies[modes.rigid_body_modes] + 0.01
    loads = HarmonicLoads.of(P="1 - 0.5*xi", Q="0.3", points=(HarmonicPoint(at=0.625, P=0.2, Q=0.1),))
    edges, W, V = _reference_harmonic(c.beam, c.ends, omega, loads)
    peak = max(np.max(np.abs(W)), np.max(np.abs(V)))
    for method in ("direct", "modal"):
        r = harmonic_response(c.beam, c.ends, omega, loads, method=method)
        w, v = r.amplitudes(edges)
        error = max(np.max(np.abs(w.real - W)), np.max(np.abs(v.real - V)))
        assert error <= 1e-7 * peak, (method, c.text)
        assert error <= r.truncation_estimate + 1e-11 * peak, (method, c.text)


# --- transient -----------------------------------------------------------------------------------


@pytest.mark.parametrize("forcing", ["0.01*tau**2", "0.01*sin(7.3*tau)*exp(-0.1*tau)"])
def test_transient_integration_meets_its_tolerance_or_raises(forcing: str) -> None:
    """It reported 2e-5 of the peak at tolerance 1e-8 without raising (the target is 1e-2 * tolerance)."""
    from pretwist import Excitation, transient_response

    ends = Ends.from_restraints(left="clamped", right="hinged")
    tolerance = 1e-8
    try:
        r = transient_response(
            FAST_TWIST, ends, Excitation.of(F={6: forcing}), np.linspace(0, 20, 81), tolerance=tolerance, modes=24
        )
    except ConvergenceError:
        return
    w, v = r.displacements(np.linspace(0, 1, 41))
    scale = max(np.max(np.abs(w)), np.max(np.abs(v)))
    assert r.integration_estimate <= 1e-2 * tolerance * scale


def test_transfer_result_does_not_depend_on_the_blas_thread_count_beyond_its_estimate() -> None:
    """It did (1.7e-6 against 4.6e-6 on one case).  Two fresh processes, 1 and 2 BLAS threads."""
    import json
    import os
    import subprocess
    import sys

    script = (
        f"import json, sys; sys.path.insert(0, {str(Path(__file__).parents[1])!r}); "
        "from reference.adversarial import case; "
        "from pretwist import natural_frequencies; c = case(1017); "
        "m = natural_frequencies(c.beam, c.ends, 6, method='transfer'); "
        "print(json.dumps([m.frequencies.tolist(), m.error_estimate.tolist()]))"
    )
    results = []
    for threads in ("1", "2"):
        env = {**os.environ, "OPENBLAS_NUM_THREADS": threads, "OMP_NUM_THREADS": threads, "MKL_NUM_THREADS": threads}
        proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env, check=True)
        results.append([np.array(v) for v in json.loads(proc.stdout)])
    (f1, e1), (f2, e2) = results
    assert np.all(np.abs(f1 - f2) <= np.minimum(e1, e2))


def test_stiff_ratio_three_turns_free_tip_through_every_solver() -> None:
    """B2/B1 = 1e4, θ = 3πξ, springs 1e-8 to 1e8 and a free tip: every solver against shooting.

    The modal harmonic series measured 1.2e-12 of the peak here against a truncation estimate of
    1.7e-14 (the projections' quadrature); its estimate now has a floor of 1e-10 of the peak."""
    beam = Beam.principal(B1="1 - 0.3*xi", B2="1e4*(1 - 0.3*xi)", twist="3*pi*xi", M="exp(-2*xi)")
    ends = Ends.from_betas([1e8, 1e-8, 1e3, inf, 0, 0, 0, 0])
    galerkin = natural_frequencies(beam, ends, 8)
    roots, bracketed = refine_roots(beam, ends.beta, galerkin.frequencies**2)
    assert bracketed.all()
    reference = np.sqrt(roots)
    for modes in (galerkin, natural_frequencies(beam, ends, 8, method="transfer")):
        error = np.abs(modes.frequencies - reference)
        assert np.all(error <= 1e-10 * reference)
        assert np.all(error <= modes.error_estimate + REFERENCE_FLOOR * reference)
    loads = HarmonicLoads.of(F={2: 0.01}, P="0.1", points=(HarmonicPoint(at=0.4, P=0.01, Q=0.02),))
    omega = 0.5 * galerkin.frequencies[0]
    edges, W, V = _reference_harmonic(beam, ends, omega, loads)
    peak = max(np.max(np.abs(W)), np.max(np.abs(V)))
    for method in ("direct", "modal"):
        r = harmonic_response(beam, ends, omega, loads, method=method)
        w, v = r.amplitudes(edges)
        error = max(np.max(np.abs(w.real - W)), np.max(np.abs(v.real - V)))
        assert error <= 1e-8 * peak and error <= r.truncation_estimate, method
