"""A distributed spring k(ξ) (a Winkler foundation) enters every solver through the operator:
on a uniform beam (B = M = 1) it shifts every eigenvalue by k, Λ² = Λ0² + k, with the same
shapes, so each solver can be checked against the closed form of the beam without it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pretwist import Beam, Ends, InvalidInputError, natural_frequencies
from pretwist.model.excitation import Excitation, HarmonicLoads, HarmonicPoint, InitialConditions
from pretwist.responses.harmonic import harmonic_response
from pretwist.responses.transient import transient_response

K = 37.0


@pytest.mark.parametrize("restraints", [("hinged", "hinged"), ("clamped", "free"), ("free", "free")])
@pytest.mark.parametrize("method", ["galerkin", "transfer"])
def test_modes_on_a_foundation_shift_by_k(restraints: tuple[str, str], method: str) -> None:
    """Free-free ends have no rigid modes on a foundation: their zeros become sqrt(k)."""
    ends = Ends.from_restraints(left=restraints[0], right=restraints[1])
    bare = natural_frequencies(Beam.uniform(), ends, 6, method=method)
    on = natural_frequencies(Beam.uniform().with_foundation(K), ends, 6, method=method)
    expected = np.sqrt(bare.frequencies**2 + K)
    assert on.rigid_body_modes == 0
    assert np.all(np.abs(on.frequencies - expected) <= on.error_estimate + bare.error_estimate + 1e-13 * expected)
    x = np.linspace(0.0, 1.0, 9)
    elastic = slice(bare.rigid_body_modes, 6)  # the same shapes (up to the rigid ones' basis)
    np.testing.assert_allclose(np.abs(on.shapes(x).W[elastic]), np.abs(bare.shapes(x).W[elastic]), atol=1e-8)


@pytest.mark.parametrize("method", ["direct", "modal"])
def test_harmonic_response_on_a_foundation_is_the_bare_one_at_a_lower_frequency(method: str) -> None:
    """(B W'''' + k W − ϖ² M W = P) is the bare beam at ϖ'² = ϖ² − k."""
    ends = Ends.from_restraints(left="clamped", right="free")
    loads = HarmonicLoads.of(P="0.1*(1 + xi)", points=(HarmonicPoint(at=0.4, P=0.01, Q=0.003),))
    x = np.linspace(0.0, 1.0, 11)
    omega = 9.0
    on = harmonic_response(Beam.uniform().with_foundation(K), ends, omega, loads, method=method)
    bare = harmonic_response(Beam.uniform(), ends, math.sqrt(omega**2 - K), loads, method=method)
    (w1, v1), (w0, v0) = on.amplitudes(x), bare.amplitudes(x)
    peak = max(np.max(np.abs(w0)), np.max(np.abs(v0)))
    assert max(np.max(np.abs(w1 - w0)), np.max(np.abs(v1 - v0))) <= 1e-9 * peak


def test_transient_free_vibration_on_a_foundation_has_the_shifted_frequency() -> None:
    """Hinged-hinged, W0 = sin(pi xi): W = sin(pi xi) cos(sqrt(pi^4 + k) tau), the closed form."""
    ends = Ends.from_restraints(left="hinged", right="hinged")
    tau = np.linspace(0.0, 2.0, 41)
    result = transient_response(
        Beam.uniform().with_foundation(K), ends, Excitation(), tau, initial=InitialConditions.of(W0="sin(pi*xi)"),
        modes=12, tolerance=1e-9,
    )  # fmt: skip
    w, v = result.displacements([0.5])
    np.testing.assert_allclose(w[:, 0], np.cos(math.sqrt(math.pi**4 + K) * tau), atol=1e-9)
    np.testing.assert_allclose(v, 0.0, atol=1e-12)


def test_a_negative_foundation_is_refused_by_name() -> None:
    """Shifting functions and boundary inputs on a foundation take the general static path
    (tests/model/test_operator.py checks them against the closed form); a negative k is refused."""
    with pytest.raises(InvalidInputError, match="beam.foundation"):
        Beam.uniform().with_foundation("-1 + xi")


def test_a_problem_file_takes_a_foundation(tmp_path, capsys) -> None:
    import json

    from pretwist.cli import main

    path = tmp_path / "f.toml"
    path.write_text(
        '[beam]\nByy = 1.0\nBzz = 1.0\nM = 1.0\nfoundation = 37.0\n[ends]\nleft = "hinged"\nright = "hinged"\n'
    )
    assert main(["modes", str(path), "--count", "2", "--json"]) == 0
    frequencies = json.loads(capsys.readouterr().out)["frequencies"]
    np.testing.assert_allclose(frequencies, [math.sqrt(math.pi**4 + K)] * 2, rtol=1e-11)


@pytest.mark.parametrize(
    "ends",
    [Ends.from_betas([1e8, 1e-8, 3.0, math.inf, 0, 0, 0, 0]), Ends.from_restraints(left="clamped", right="free")],
    ids=["springs 1e-8..1e8, free tip", "clamped-free"],
)
def test_a_tabled_foundation_with_a_kink_on_an_adversarial_beam_two_methods_agree(ends: Ends) -> None:
    """B2/B1 = 1e4, three turns of twist, a foundation table with a kink at 0.3.  The foundation's
    stations were not element edges: Galerkin integrated across the kink (4e-7 off, estimate 3e-12)
    and the transfer method refused.  Galerkin and transfer share no code: they agree within both
    estimates, and the direct and modal harmonic responses within the modal estimate."""
    beam = Beam.principal(
        B1="0.5*(1 - 0.4*xi)", B2="5000*(1 - 0.4*xi)", twist="3*pi*xi", M="1 - 0.5*xi",
        foundation={"xi": [0, 0.3, 1], "value": [2, 0.5, 0.1]},
    )  # fmt: skip
    assert 0.3 in beam.breakpoints
    galerkin = natural_frequencies(beam, ends, 4)
    transfer = natural_frequencies(beam, ends, 4, method="transfer")
    assert np.all(
        np.abs(galerkin.frequencies - transfer.frequencies) <= galerkin.error_estimate + transfer.error_estimate
    )
    loads = HarmonicLoads.of(P="0.1", points=(HarmonicPoint(at=0.6, P=0.01, Q=0.005),))
    omega = 0.5 * float(galerkin.frequencies[0])
    x = np.linspace(0.0, 1.0, 21)
    direct = harmonic_response(beam, ends, omega, loads)
    modal = harmonic_response(beam, ends, omega, loads, method="modal")
    (dw, dv), (mw, mv) = direct.amplitudes(x), modal.amplitudes(x)
    assert (
        max(np.max(np.abs(mw - dw)), np.max(np.abs(mv - dv))) <= modal.truncation_estimate + direct.truncation_estimate
    )
