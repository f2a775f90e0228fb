"""The modal harmonic series is honest with near-rigid modes and near resonance (issue 21, items 2-3).

Near-rigid modes (springs of 1e-8) made the static response of the mode-acceleration form ~1e8
times the answer, which the series then had to cancel: the issue's case was 26% off with an
estimate of 5.5e-6. The exact parts are now taken at λ = −σ² (K + σ²M positive definite), and
near a resonance both estimates carry the amplification of round-off and of Λn's own error.
Each case is checked against the direct solution, which is itself checked against the
independent multiple-shooting reference of the tests (no code shared with the package).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pretwist import Beam, Ends, natural_frequencies
from pretwist.model.excitation import HarmonicLoads, HarmonicPoint
from pretwist.responses.harmonic import harmonic_response
from reference.shooting_reference import solve_states

XI = np.linspace(0.0, 1.0, 41)
ISSUE_BEAM = Beam.principal(
    B1="2.0279307*exp(-3.7556006*xi)", B2="756.10066*2.0279307*exp(-3.7556006*xi)",
    twist="0.41691504*sin(3*pi*xi)", M="exp(-1.4598687*xi)",
)  # fmt: skip
ISSUE_LOADS = HarmonicLoads.of(
    F={6: 0.01}, Fstar={2: 0.02}, P="0.3*(1 + xi)", Q="0.2*cos(pi*xi)",
    points=(HarmonicPoint(at=0.41, P=0.01, Q=-0.02),),
)


def _both(beam: Beam, ends: Ends, omega: float, loads: HarmonicLoads) -> tuple[float, float, float, float]:
    """|modal − direct| (max over ξ, both planes), the two estimates, and the peak."""
    direct = harmonic_response(beam, ends, omega, loads, method="direct")
    modal = harmonic_response(beam, ends, omega, loads, method="modal")
    wd, vd = direct.amplitudes(XI)
    wm, vm = modal.amplitudes(XI)
    difference = float(max(np.max(np.abs(wd - wm)), np.max(np.abs(vd - vm))))
    peak = float(max(np.max(np.abs(wd)), np.max(np.abs(vd))))
    return difference, modal.truncation_estimate, direct.truncation_estimate, peak


def test_the_issues_near_rigid_case_is_right_and_its_estimate_honest() -> None:
    """All eight springs 1e-8 (four near-rigid modes), ϖ midway between the first two elastic modes."""
    ends = Ends.from_betas([1e-8] * 8)
    modes = natural_frequencies(ISSUE_BEAM, ends, 6)
    assert np.all(modes.frequencies[:4] < 1e-3)  # the four near-rigid modes
    omega = 31.47247566032797
    assert modes.frequencies[4] < omega < modes.frequencies[5]
    difference, modal_estimate, direct_estimate, peak = _both(ISSUE_BEAM, ends, omega, ISSUE_LOADS)
    assert difference <= modal_estimate + direct_estimate  # was 7.2e-4 against 5.5e-6
    assert difference <= 1e-8 * peak  # and right: measured 3.6e-14 of a 2.8e-3 peak
    # the direct solution against the independent shooting reference
    points = [(p.at, p.P, p.Q) for p in ISSUE_LOADS.points]
    edges, states = solve_states(
        ISSUE_BEAM, ends.beta, omega**2, ISSUE_LOADS.boundary_amplitudes(ends), P=ISSUE_LOADS.P, Q=ISSUE_LOADS.Q,
        points=points,
    )  # fmt: skip
    w, v = harmonic_response(ISSUE_BEAM, ends, omega, ISSUE_LOADS, method="direct").amplitudes(edges)
    assert max(np.max(np.abs(w.real - states[:, 0, 0])), np.max(np.abs(v.real - states[:, 4, 0]))) <= 1e-11 * peak


def _random_case(rng: np.random.Generator) -> tuple[Beam, Ends, HarmonicLoads]:
    taper, ratio = rng.uniform(0.1, 0.8), 10 ** rng.uniform(0.0, 3.0)
    beam = Beam.principal(
        B1=f"{rng.uniform(0.5, 3):.6f}*(1 - {taper:.6f}*xi)**2", B2=f"{ratio:.6f}*(1 - {taper:.6f}*xi)**2",
        twist=f"{rng.uniform(-2, 2):.6f}*xi", M=f"1 - {rng.uniform(0, 0.8):.6f}*xi",
    )  # fmt: skip
    soft = rng.choice(["left", "right", "both"])
    stiff = [10 ** rng.uniform(2, 8) for _ in range(8)]
    betas = [1e-8 if (soft == "both" or (soft == "left") == (i < 4)) else stiff[i] for i in range(8)]
    if rng.uniform() < 0.5:
        beam = beam.with_end_mass(1.0 if soft != "right" else 0.0, rng.uniform(0.01, 0.3),
                                  inertia_W=rng.uniform(0, 0.02), inertia_V=rng.uniform(0, 0.02))  # fmt: skip
    loads = HarmonicLoads.of(
        F={int(rng.integers(1, 9)): 0.01}, Fstar={int(rng.integers(1, 9)): 0.02}, P="0.3*(1 + xi)",
        Q="0.2*cos(pi*xi)", points=(HarmonicPoint(at=float(rng.uniform(0.1, 0.9)), P=0.01, Q=-0.02),),
    )  # fmt: skip
    return beam, Ends.from_betas(betas), loads


@pytest.mark.parametrize("seed", range(6))
def test_near_rigid_families_never_exceed_their_estimates(seed: int) -> None:
    """Soft springs at either end or both, with or without end masses, ϖ between two elastic modes."""
    rng = np.random.default_rng(2100 + seed)
    beam, ends, loads = _random_case(rng)
    modes = natural_frequencies(beam, ends, 8)
    elastic = modes.frequencies[modes.frequencies > 1e-2]
    omega = float(0.5 * (elastic[0] + elastic[1]))
    difference, modal_estimate, direct_estimate, peak = _both(beam, ends, omega, loads)
    assert difference <= modal_estimate + direct_estimate, (difference, modal_estimate, direct_estimate)
    assert modal_estimate <= 1e-6 * peak  # honest and still useful


@pytest.mark.parametrize(("seed", "side"), [(s, d) for s in range(4) for d in (-1, 1)])
def test_near_resonance_the_two_methods_agree_within_their_estimates(seed: int, side: int) -> None:
    """ϖ = Λn(1 ± 1e-6) on random clamped–free and soft-spring beams: the answers are ~1e6 times
    the static one, and their difference stays within the summed estimates."""
    rng = np.random.default_rng(2200 + seed)
    beam, soft, loads = _random_case(rng)
    ends = soft
    if seed % 2 == 0:  # clamped–free: the root is moved (F2, W(0)) and the tip pushed (F*6)
        ends = Ends.from_restraints(left="clamped", right="free")
        loads = HarmonicLoads.of(F={2: 0.01}, Fstar={6: 0.02}, P=loads.P, Q=loads.Q, points=loads.points)
    modes = natural_frequencies(beam, ends, 8)
    elastic = modes.frequencies[modes.frequencies > 1e-2]
    omega = float(elastic[seed % 2] * (1 + side * 1e-6))
    difference, modal_estimate, direct_estimate, peak = _both(beam, ends, omega, loads)
    assert difference <= modal_estimate + direct_estimate, (difference, modal_estimate, direct_estimate)
    assert max(modal_estimate, direct_estimate) <= 1e-3 * peak
    assert math.isfinite(peak) and peak > 0
