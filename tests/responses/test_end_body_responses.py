"""Responses of beams with an offset end body: the modal series (its mass products with the
body's full mass matrix, :attr:`ModalQuadrature.body`) against the direct solve (the body's
K − ϖ²M in the boundary rows), which share no projection code."""

import dataclasses
import math

import numpy as np
import pytest

from pretwist import Beam, CoupledSection, Ends, transient_response
from pretwist.model.excitation import Excitation, HarmonicLoads, HarmonicPoint
from pretwist.model.rotation import EndMass
from pretwist.responses.harmonic import harmonic_response

X = np.linspace(0.0, 1.0, 21)
CANTILEVER = Ends.from_restraints(left="clamped", right="free")
BODY = EndMass(at=1.0, mass=0.6, inertia_W=0.02, inertia_V=0.03, inertia_torsion=0.025,
               offset=(0.08, 0.03, -0.02), products=(0.002, -0.001, 0.003))  # fmt: skip


def _beams() -> dict[str, Beam]:
    bending = Beam.principal(B1="1.3*(1 - 0.4*xi)", B2="6.5*(1 - 0.4*xi)", twist="0.6*xi", M="1 - 0.3*xi")
    coupled = bending.with_coupling(
        CoupledSection.of(torsion=0.35, axial=900.0, flap_inertia=3e-4, edge_inertia=2e-3, cg_offset=0.015)
    )
    return {
        "bending": dataclasses.replace(
            bending, end_masses=(dataclasses.replace(BODY, inertia_torsion=0.0, products=(0.0, -0.001, 0.0)),)
        ),
        "coupled": dataclasses.replace(coupled, end_masses=(BODY,)),
        "coupled, rotating": dataclasses.replace(coupled, end_masses=(BODY,)).rotating(2.5, hub_radius=0.1),
    }


def _difference(a, b) -> float:
    fields_a, fields_b = np.array(a.amplitudes(X)), np.array(b.amplitudes(X))
    return float(np.max(np.abs(fields_a - fields_b)) / np.max(np.abs(fields_b)))


@pytest.mark.parametrize("name", ["bending", "coupled", "coupled, rotating"])
def test_modal_and_direct_agree_with_an_offset_body(name: str) -> None:
    """A lag point load mid-span, a flap load and a tip moment through β5 = 0, at ϖ between the
    first modes: with only the body's diagonal in the modal mass products they differ by 6e-2 .. 0.23."""
    beam = _beams()[name]
    loads = HarmonicLoads.of(points=(HarmonicPoint(at=0.45, P=0.02, Q=-0.01),), P="0.01*xi", Fstar={5: 0.004})
    direct = harmonic_response(beam, CANTILEVER, 2.9, loads)
    modal = harmonic_response(beam, CANTILEVER, 2.9, loads, method="modal", tolerance=1e-9)
    assert _difference(modal, direct) < 1e-9  # the series' tolerance (measured 5e-12 .. 1e-11)


def test_a_transient_settles_on_the_harmonic_response() -> None:
    """A tip force F0 sin(ϖτ) switched on with ζ = 0.2 on every mode: long after the start the
    transient (Duhamel's integral of the modal equations, from rest) is the damped steady state
    Im(Ŵ e^{iϖτ}) of the modal harmonic response (the direct solve is undamped; the first test
    ties the modal series to it)."""
    beam = _beams()["bending"]
    omega, zeta = 2.9, 0.2
    excitation = Excitation.of(Fstar={6: f"0.01*sin({omega}*tau)"})
    tau = np.array([80.0, 80.0 + 0.5 * math.pi / omega])
    result = transient_response(beam, CANTILEVER, excitation, tau, damping=zeta, tolerance=1e-9)
    tip = HarmonicLoads.of(Fstar={6: 0.01})
    steady = harmonic_response(beam, CANTILEVER, omega, tip, method="modal", damping=zeta, tolerance=1e-9)
    w, _ = steady.amplitudes(X)
    expected = np.imag(np.exp(1j * omega * tau)[:, None] * w[None, :])
    W, _ = result.displacements(X)
    assert np.max(np.abs(W - expected)) < 1e-9 * np.max(np.abs(expected))  # both at 1e-9 (measured 1e-13)


def test_a_harmonic_series_out_of_reach_says_so_early(tmp_path) -> None:
    """A coupled blade on springs of 1e-8 and 1e8 (B2/B1 = 1e4, a turn of twist) whose modal
    series falls like N^-2: it is refused after three counts with the count its rate needs
    (it once ran 500 modes, two minutes, before saying so); the direct method solves it."""
    from pretwist.errors import ConvergenceError
    from pretwist.io.problem_file import load_problem

    path = tmp_path / "stiff.toml"
    path.write_text(
        '[beam]\nB1 = 1.0\nB2 = 1.0e4\ntwist = "2*pi*xi"\ntorsion = 0.2\nflap_inertia = 1e-3\nedge_inertia = 4e-3\n'
        "axial = 1e4\ncg_offset = 0.02\ntension_offset = 0.01\n"
        "[ends]\nbeta = [1e8, 1e8, 1e-8, 1e8, 1e-8, 1e-8, 1e8, 1e-8]\ntorsion = [1e8, 1e-8]\naxial = [1e-8, 1e8]\n",
        encoding="utf-8",
    )
    problem = load_problem(path)
    loads = HarmonicLoads.of(F={2: 0.01}, Fstar={6: 0.001})
    with pytest.raises(ConvergenceError, match=r"with (12|24|48) modes .*would need about \d+ at its rate"):
        harmonic_response(problem.beam, problem.ends, 7.0, loads, method="modal")
    direct = harmonic_response(problem.beam, problem.ends, 7.0, loads)
    assert np.all(np.isfinite(np.array(direct.amplitudes(X))))
