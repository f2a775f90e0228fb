"""A point term on a boundary quantity enters every solver through the operator, once.

The span's terms have this test in tests/model/test_foundation.py; this is its twin for the ends.
:meth:`BeamOperator.end_terms <pretwist.model.operator.BeamOperator.end_terms>` is the one place
that gives the end bodies' stiffness and mass on the quantities i = 1..8 (today the spin softening
and the masses of end bodies; a tower's top body and its springs will join it).  Here it is made
to add a stiffness k on W(1) of a free tip, which is exactly a translational tip spring β6 = k:
every solver (both eigen-solvers, the direct and the modal harmonic responses, the transient
with its static point-load shapes) must then give what it gives for the ends with β6 = k, which
reach it by the other road (the boundary conditions 5–12 of :class:`Ends`).
"""

from __future__ import annotations

import numpy as np
import pytest

from pretwist import Beam, Ends, natural_frequencies
from pretwist.model.excitation import Excitation, HarmonicLoads, HarmonicPoint, PointLoad
from pretwist.model.operator import BeamOperator
from pretwist.model.timefunctions import as_time_function
from pretwist.responses.harmonic import harmonic_response
from pretwist.responses.transient import transient_response

K = 7.3  # the tip stiffness, on W(1): i = 6
BEAM = Beam.fixed_frame(Byy="1.3 - 0.5*xi", Bzz="4.1 - 2*xi", M="0.8 - 0.3*xi")
FREE = Ends.from_restraints(left="clamped", right="free")
SPRUNG = FREE.with_spring(6, K)
LOADS = HarmonicLoads.of(P="0.2*xi", points=(HarmonicPoint(at=0.6, P=0.05, Q=0.02),))
XI = np.linspace(0.0, 1.0, 11)


@pytest.fixture
def tip_spring_in_the_operator(monkeypatch: pytest.MonkeyPatch) -> None:
    original = BeamOperator.end_terms

    def with_spring(self: BeamOperator) -> tuple[np.ndarray, np.ndarray]:
        stiffness, mass = original(self)
        stiffness = stiffness.copy()
        stiffness[5] += K
        return stiffness, mass

    monkeypatch.setattr(BeamOperator, "end_terms", with_spring)


@pytest.mark.parametrize("method", ["galerkin", "transfer"])
def test_both_eigen_solvers_see_the_point_term(method: str, request: pytest.FixtureRequest) -> None:
    reference = natural_frequencies(BEAM, SPRUNG, 5, method=method)
    bare = natural_frequencies(BEAM, FREE, 5, method=method)
    request.getfixturevalue("tip_spring_in_the_operator")
    moved = natural_frequencies(BEAM, FREE, 5, method=method)
    assert abs(moved.frequencies[0] - bare.frequencies[0]) > 0.1 * bare.frequencies[0]  # it did move (flap 1)
    tolerance = moved.error_estimate + reference.error_estimate + 1e-13 * reference.frequencies
    assert np.all(np.abs(moved.frequencies - reference.frequencies) <= tolerance)
    # the same model either way (measured: identical for Galerkin, 5e-12 for the transfer states)
    np.testing.assert_allclose(moved.shapes(XI).W, reference.shapes(XI).W, atol=1e-10)


@pytest.mark.parametrize("method", ["direct", "modal"])
def test_both_harmonic_methods_see_the_point_term(method: str, request: pytest.FixtureRequest) -> None:
    omega = 7.0  # off every resonance of both beams (undamped: the direct method is undamped)
    reference = harmonic_response(BEAM, SPRUNG, omega, LOADS, method=method)
    request.getfixturevalue("tip_spring_in_the_operator")
    moved = harmonic_response(BEAM, FREE, omega, LOADS, method=method)
    (w, v), (w_ref, v_ref) = moved.amplitudes(XI), reference.amplitudes(XI)
    bound = moved.truncation_estimate + reference.truncation_estimate + 1e-12 * float(np.max(np.abs(w_ref)))
    assert np.max(np.abs(w - w_ref)) <= bound and np.max(np.abs(v - v_ref)) <= bound


def test_the_transient_and_its_static_point_shapes_see_the_point_term(request: pytest.FixtureRequest) -> None:
    load = PointLoad(at=0.6, P=as_time_function("0.05*sin(2*tau)", field_name="P"))
    excitation = Excitation.of(points=(load,), P="0.3*sin(2*tau)*xi")
    tau = np.linspace(0.0, 3.0, 31)
    reference = transient_response(BEAM, SPRUNG, excitation, tau, modes=16, damping=0.01)
    request.getfixturevalue("tip_spring_in_the_operator")
    moved = transient_response(BEAM, FREE, excitation, tau, modes=16, damping=0.01)
    (w, _), (w_ref, _) = moved.displacements(XI), reference.displacements(XI)
    # the same Galerkin modes and static shapes either way: equal to round-off (measured: identical)
    assert np.max(np.abs(w - w_ref)) <= 1e-12 * float(np.max(np.abs(w_ref)))
