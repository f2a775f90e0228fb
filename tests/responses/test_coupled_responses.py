"""Harmonic, frequency and transient responses of coupled blades (flap, lag, twist, extension with
cg and tension-centre offsets), against an independent finite-element model.

The reference, tests/reference/coupled_fe.py, shares no code with pretwist: Hermite-cubic
bending and cubic-Lagrange twist and axial elements summed from the section's energies, its
boundary inputs applied as prescribed degrees of freedom and spring loads, the harmonic system
solved in extended precision and the transient summed in the model's complete set of modes.
The laws are given once, as formula text, which pretwist parses with its own parser and the
reference evaluates with Python's ``eval``.  Each reference is Richardson-extrapolated at the
elements' h⁴ rate over meshes of 20, 40, 80 and 160 elements (the successive changes fall by
15 to 17 per halving: the rate holds), and its error bound is the change of that
extrapolation from the coarser meshes; every comparison allows the reference's bound (twice)
plus pretwist's own error estimate, so that the estimates are checked to bound the error.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from pretwist import Beam, Ends, harmonic_response, transient_response
from pretwist.errors import ResonanceError, StaticallySingularError
from pretwist.model.coupling import CoupledSection
from pretwist.model.excitation import Excitation, HarmonicLoads, HarmonicPoint, PointLoad
from pretwist.model.timefunctions import as_time_function
from pretwist.responses.control import control
from pretwist.responses.harmonic import frequency_response
from pretwist.solvers.frequencies import natural_frequencies
from reference.coupled_fe import CoupledFE, CoupledSectionLaws, Restraints, converged

INF = math.inf
STATIONS = np.linspace(0.0, 1.0, 6)
MESHES = (20, 40, 80, 160)
FIELDS = ("W", "V", "Phi", "U")

#: the tapered, twisted blade with both offsets and an axial field (non-unit root values)
TAPERED = {
    "B1": "1.3*(1 - 0.3*xi)", "B2": "6*(1 - 0.2*xi)", "twist": "0.3 + 0.9*xi", "M": "1.2*(1 + 0.3*xi)",
    "G": "0.45*(1 + 0.2*xi)", "A": "2e3*(1 + 0.2*xi)", "flap_inertia": "2e-3*(1 - 0.2*xi)", "edge_inertia": "6e-3",
    "cg_offset": "0.04 + 0.02*xi", "tension_offset": "0.015 + 0.01*xi",
}  # fmt: skip
#: a uniform inextensible blade with a cg offset and a linear twist
UNIFORM = {
    "B1": "0.8", "B2": "3.5", "twist": "0.6*xi", "M": "1.1", "G": "0.3", "A": None, "flap_inertia": "1.5e-3",
    "edge_inertia": "4e-3", "cg_offset": "0.05", "tension_offset": None,
}  # fmt: skip

CLAMPED_FREE = Ends.from_restraints(left="clamped", right="free")
HINGED = Ends.from_restraints(left="hinged", right="hinged")
#: the root on springs (W(0): β2 = 40, V(0): β4 = 25), its slopes held, the tip free; the twist and
#: the axial motion held at the root (the translations are not both held there)
ROOT_SPRINGS = Ends(beta=(INF, 40.0, INF, 25.0, 0.0, 0.0, 0.0, 0.0), torsion=(INF, 0.0), axial=(INF, 0.0))


def pretwist_beam(laws: dict[str, str | None]) -> Beam:
    section = CoupledSection.of(
        torsion=laws["G"], axial=laws["A"], flap_inertia=laws["flap_inertia"], edge_inertia=laws["edge_inertia"],
        cg_offset=laws["cg_offset"], tension_offset=laws["tension_offset"],
    )  # fmt: skip
    return Beam.principal(B1=laws["B1"], B2=laws["B2"], twist=laws["twist"], M=laws["M"]).with_coupling(section)


def _evaluated(text: str | None) -> object:
    """The formula as a function of ξ for the reference (Python's eval, not pretwist's parser)."""
    if text is None:
        return None
    return lambda x, text=text: np.asarray(eval(text, {"xi": x}), dtype=x.dtype) + 0 * x  # noqa: S307


def reference_laws(laws: dict[str, str | None]) -> CoupledSectionLaws:
    f = {name: _evaluated(text) for name, text in laws.items()}
    zero = _evaluated("0.0")
    return CoupledSectionLaws(
        B1=f["B1"], B2=f["B2"], twist=f["twist"], M=f["M"], G=f["G"], A=f["A"], flap_inertia=f["flap_inertia"],
        edge_inertia=f["edge_inertia"], cg_offset=f["cg_offset"] or zero, tension_offset=f["tension_offset"] or zero,
    )  # type: ignore[arg-type]  # fmt: skip


def restraints(ends: Ends) -> Restraints:
    """The ends as the reference takes them (the twist and axial springs as the ends resolve them)."""
    return Restraints(beta=ends.beta, torsion=ends.torsion_springs, axial=ends.axial_springs)


# --- the cases ------------------------------------------------------------------------------------

#: (laws, ends, ϖ (between two natural frequencies), distributed p, q, point loads, F, F*)
CASES = {
    # loads on W and V, a point load, and the tip force through β6 = 0 and F*6
    "tapered clamped-free, loads and a tip force": (
        TAPERED, CLAMPED_FREE, 4.3, "1 + xi", "0.3", ((0.6, 0.4, -0.2),), {}, {6: 0.7},
    ),
    # a boundary input alone: the root displaced through its springs (F2, F4) and its slope prescribed (F1)
    "tapered root on springs, root motion": (
        TAPERED, ROOT_SPRINGS, 3.3, None, None, (), {1: 0.01, 2: 0.05, 4: -0.03}, {},
    ),
    # an inextensible beam, hinged-hinged: the right hinge moved (F6, β6 = ∞) and a lag load
    "uniform hinged, hinge motion and a lag load": (
        UNIFORM, HINGED, 12.0, None, "0.8 - xi", (), {6: 0.02}, {},
    ),
}  # fmt: skip


def pretwist_loads(case: tuple) -> HarmonicLoads:  # type: ignore[type-arg]
    _, _, _, p, q, points, F, Fstar = case
    return HarmonicLoads.of(
        P=p or 0.0, Q=q or 0.0, points=tuple(HarmonicPoint(at=a, P=b, Q=c) for a, b, c in points), F=F, Fstar=Fstar
    )


@functools.lru_cache(maxsize=8)
def fe_harmonic(name: str) -> tuple[dict[str, np.ndarray], float]:
    """The reference's W, V, Φ, U at :data:`STATIONS` and its error bound."""
    laws, ends, omega, p, q, points, F, Fstar = CASES[name]

    def solve(elements: int) -> dict[str, np.ndarray]:
        fe = CoupledFE(reference_laws(laws), restraints(ends), elements)
        f, values = fe.load_vector(p=_evaluated(p) or 0.0, q=_evaluated(q) or 0.0, points=points, F=F, Fstar=Fstar)
        return fe.fields_at_nodes(fe.harmonic(omega, f, values), STATIONS)

    return converged(solve, MESHES)


def pretwist_fields(response: object, x: np.ndarray) -> dict[str, np.ndarray]:
    w, v = response.amplitudes(x)  # type: ignore[attr-defined]
    phi, u = response.extension(x)  # type: ignore[attr-defined]
    return {"W": w, "V": v, "Phi": phi, "U": u}


#: the modal series at 1e-7 (its default 1e-8 asks for 192 modes, 6 s, on the root motion)
MODAL_TOLERANCE = 1e-7


@pytest.mark.parametrize(
    "name, method",
    [(name, "direct") for name in CASES] + [(name, "modal") for name in CASES if not name.startswith("uniform")],
)
def test_a_coupled_harmonic_response_is_the_finite_element_one(name: str, method: str) -> None:
    """W, V, Φ and U of the steady response, direct and modal, against the extrapolated FE model,
    within twice its bound plus pretwist's estimate (measured: direct 4e-12 to 8e-12 of errors
    against bounds of 9e-12 and less; modal at 1e-7 within its estimates of 5e-9 to 9e-9)."""
    laws, ends, omega, *_ = CASES[name]
    reference, bound = fe_harmonic(name)
    peak = max(float(np.max(np.abs(reference[k]))) for k in FIELDS)
    assert bound < 1e-9 * peak  # the reference is converged far below what is compared
    options = {"tolerance": MODAL_TOLERANCE} if method == "modal" else {}
    r = harmonic_response(pretwist_beam(laws), ends, omega, pretwist_loads(CASES[name]), method=method, **options)
    got = pretwist_fields(r, STATIONS)
    error = max(float(np.max(np.abs(got[k].real - reference[k]))) for k in FIELDS)
    assert max(float(np.max(np.abs(got[k].imag))) for k in FIELDS) == 0.0  # undamped: real
    assert error <= r.truncation_estimate + 2 * bound
    assert error <= (1e-10 if method == "direct" else 1e-8) * peak
    if laws["cg_offset"] is not None:  # the twist is driven through the coupling, not by a load
        assert float(np.max(np.abs(reference["Phi"]))) > 1e-3 * peak


def test_a_moving_hinge_drives_the_twist_through_the_cg_and_the_modal_series_says_how_slowly() -> None:
    """The hinge motion of the uniform case, by the modal series with a fixed count: the boundary
    field is static, so the cg's inertia M e_g cos θ ϖ² W_field drives the twist modes with
    projections ~1/n over Λn² ~ n² (torsion), and the twist's series falls like N⁻²–N⁻³ (the
    bending series like N⁻⁵).  Measured against the FE model: 7.4e-6, 9.5e-7, 1.9e-7 of a peak of
    0.03 with 40, 80, 160 modes, under estimates of 4.7e-5, 6.6e-6, 8.0e-7 (the default 1e-8 is
    out of the 500 modes' reach: it raises; the direct method is exact).  The estimates bound the
    error at every count."""
    name = "uniform hinged, hinge motion and a lag load"
    laws, ends, omega, *_ = CASES[name]
    reference, bound = fe_harmonic(name)
    errors = []
    for count in (40, 80):
        loads = pretwist_loads(CASES[name])
        r = harmonic_response(pretwist_beam(laws), ends, omega, loads, method="modal", modes=count)
        got = pretwist_fields(r, STATIONS)
        errors.append(max(float(np.max(np.abs(got[k].real - reference[k]))) for k in FIELDS))
        assert errors[-1] <= r.truncation_estimate + 2 * bound
    assert 4 < errors[0] / errors[1] < 16  # between N^-2 and N^-4


def test_the_twist_and_axial_fields_are_reported_beside_w_and_v() -> None:
    """to_dict and to_table carry Phi (and U for an axial field); a bending beam's keep W, V only."""
    name = "tapered clamped-free, loads and a tip force"
    laws, ends, omega, *_ = CASES[name]
    r = harmonic_response(pretwist_beam(laws), ends, omega, pretwist_loads(CASES[name]))
    assert r.fields == ("W", "V", "Phi", "U")
    data = r.to_dict(STATIONS)
    np.testing.assert_array_equal(data["Phi"], r.extension(STATIONS)[0].real)
    assert "Phi" in r.to_table(STATIONS).splitlines()[2] and "U" in r.to_table(STATIONS).splitlines()[2]
    inextensible = harmonic_response(pretwist_beam(UNIFORM), HINGED, 12.0, pretwist_loads(CASES[next(
        k for k in CASES if k.startswith("uniform"))]))  # fmt: skip
    assert inextensible.fields == ("W", "V", "Phi") and "U" not in inextensible.to_dict(STATIONS)
    plain = harmonic_response(Beam.uniform(), CLAMPED_FREE, 1.0, HarmonicLoads.of(Fstar={6: 1.0}))
    assert plain.fields == ("W", "V") and set(plain.to_dict(STATIONS)) == {"omega", "xi", "W", "V", "method",
                                                                          "error_estimate"}  # fmt: skip


def test_a_coupled_frequency_response_is_the_harmonic_one_and_the_fe_one() -> None:
    """frequency_response(..., extension=True) over a band equals the modal harmonic response at
    each ϖ, and at the case's ϖ the FE reference."""
    name = "tapered clamped-free, loads and a tip force"
    laws, ends, omega, *_ = CASES[name]
    beam, loads = pretwist_beam(laws), pretwist_loads(CASES[name])
    band = np.array([1.7, omega])
    options = {"tolerance": MODAL_TOLERANCE}
    w, v, phi, u = frequency_response(beam, ends, band, loads, STATIONS, extension=True, **options)
    assert w.shape == phi.shape == (2, STATIONS.size)
    w2, v2 = frequency_response(beam, ends, band, loads, STATIONS, **options)
    np.testing.assert_array_equal(w2, w)
    np.testing.assert_array_equal(v2, v)
    r = harmonic_response(beam, ends, omega, loads, method="modal", **options)
    for mine, theirs in zip((w[1], v[1], phi[1], u[1]), pretwist_fields(r, STATIONS).values(), strict=True):
        # the band's series counts for both frequencies: the same terms, to the band's own estimate
        assert float(np.max(np.abs(mine - theirs))) <= 2 * r.truncation_estimate
    reference, bound = fe_harmonic(name)
    for got, key in zip((w[1], v[1], phi[1], u[1]), FIELDS, strict=True):
        assert float(np.max(np.abs(got.real - reference[key]))) <= r.truncation_estimate + 2 * bound


# --- the bending-only limit -----------------------------------------------------------------------

PLAIN = Beam.principal(B1="1.3*(1 - 0.3*xi)", B2="6*(1 - 0.2*xi)", twist="0.3 + 0.9*xi", M="1.2*(1 + 0.3*xi)")
NO_OFFSETS = PLAIN.with_coupling(
    CoupledSection.of(torsion="0.45*(1 + 0.2*xi)", axial="2e3*(1 + 0.2*xi)", flap_inertia="2e-3*(1 - 0.2*xi)",
                      edge_inertia=6e-3)
)  # fmt: skip
LIMIT_LOADS = HarmonicLoads.of(P="1 + xi", Q=0.3, points=(HarmonicPoint(at=0.6, P=0.4, Q=-0.2),), Fstar={6: 0.7})


def _bending_modes_of(coupled_modes: object) -> int:
    """How many of a coupled beam's modes (without offsets) are bending modes (no twist or axial
    motion): the uncoupled beam's modes below the same frequency."""
    phi, u = coupled_modes.extension(np.linspace(0, 1, 21))  # type: ignore[attr-defined]
    w, v = coupled_modes.displacements(np.linspace(0, 1, 21))  # type: ignore[attr-defined]
    bending = np.maximum(np.max(np.abs(w), axis=1), np.max(np.abs(v), axis=1)) > 1e-6
    twisting = np.maximum(np.max(np.abs(phi), axis=1), np.max(np.abs(u), axis=1)) > 1e-6
    assert not np.any(bending & twisting)  # the families decouple
    return int(np.sum(bending))


def test_without_offsets_the_coupled_harmonic_response_is_the_bending_one() -> None:
    """Zero offsets: the direct response's W, V are the bending solver's to 1e-12 (measured 5e-15),
    its twist and axial motion exactly zero; the modal series with the same bending modes
    (the coupled series' count holds its twist and axial modes too) to 1e-12 as well."""
    x = np.linspace(0, 1, 11)
    for method in ("direct", "modal"):
        coupled = harmonic_response(NO_OFFSETS, CLAMPED_FREE, 4.3, LIMIT_LOADS, method=method, modes=24)
        if method == "direct":
            plain = harmonic_response(PLAIN, CLAMPED_FREE, 4.3, LIMIT_LOADS)
        else:
            count = _bending_modes_of(coupled._evaluate.modes)  # type: ignore[attr-defined]
            plain = harmonic_response(PLAIN, CLAMPED_FREE, 4.3, LIMIT_LOADS, method="modal", modes=count)
        for a, b in zip(coupled.amplitudes(x), plain.amplitudes(x), strict=True):
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
        assert all(float(np.max(np.abs(f))) == 0.0 for f in coupled.extension(x))


def test_without_offsets_the_coupled_transient_is_the_bending_one() -> None:
    """The transient under a tip force and a point load, with the same bending modes: W, V to 1e-12
    of the bending solver's, the twist and axial motion zero."""
    force = "0.7*sin(2.1*tau)"
    excitation = Excitation.of(
        Fstar={6: force}, points=(PointLoad(at=0.6, P=as_time_function("0.4*sin(2.1*tau)", field_name="P")),)
    )
    tau = np.linspace(0.0, 4.0, 9)
    modes = natural_frequencies(NO_OFFSETS, CLAMPED_FREE, 30)
    coupled = transient_response(NO_OFFSETS, CLAMPED_FREE, excitation, tau, modes=modes)
    plain = transient_response(PLAIN, CLAMPED_FREE, excitation, tau, modes=_bending_modes_of(modes))
    x = np.linspace(0, 1, 11)
    for a, b in zip(coupled.displacements(x), plain.displacements(x), strict=True):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
    assert all(float(np.max(np.abs(f))) == 0.0 for f in coupled.extension(x))


# --- transients -----------------------------------------------------------------------------------

TRANSIENTS = {
    # a tip force and a point load F0 (1 − cos ϖτ) from rest (a start without a jump in rate: with
    # F0 sin ϖτ the FE model's own transient converges like h³, its high modes' phase error)
    "tip force": (CLAMPED_FREE, {"Fstar": {6: 0.7}, "points": ((0.6, 0.4, -0.2),)}, "one_minus_cos"),
    # the root displaced through its springs, F2 = 0.05 (1 − cos ϖτ), F4 = −0.03 (1 − cos ϖτ)
    "root motion": (ROOT_SPRINGS, {"F": {2: 0.05, 4: -0.03}}, "one_minus_cos"),
}
TAU = np.linspace(0.0, 4.0, 9)
DRIVE = 2.1


def _time_function(amplitude: float, kind: str) -> str:
    return f"{amplitude}*sin({DRIVE}*tau)" if kind == "sin" else f"{amplitude}*(1 - cos({DRIVE}*tau))"


@pytest.mark.parametrize("name", list(TRANSIENTS))
def test_a_coupled_transient_is_the_finite_element_one(name: str) -> None:
    """W, V, Φ, U of the tapered blade's transient (tolerance 1e-7) against the FE model summed in
    its complete set of modes, within the estimates plus twice the reference's bound, and 2e-7
    of the peak.  The reference's modes are computed in double precision (LAPACK), whose
    round-off reached 3e-8 at 80 elements, so it is extrapolated from 10, 20 and 40 (the
    changes fall by 16 there): bounds of 8e-9 and 1.1e-8."""
    ends, inputs, kind = TRANSIENTS[name]
    fe_laws = reference_laws(TAPERED)

    def solve(elements: int) -> dict[str, np.ndarray]:
        fe = CoupledFE(fe_laws, restraints(ends), elements)
        f, _ = fe.load_vector(**inputs)
        return fe.fields_at_nodes(fe.transient(f, DRIVE, TAU, kind), STATIONS)

    reference, bound = converged(solve, (10, 20, 40))
    points = tuple(
        PointLoad(at=a, P=as_time_function(_time_function(p, kind), field_name="P"),
                  Q=as_time_function(_time_function(q, kind), field_name="Q"))
        for a, p, q in inputs.get("points", ())
    )  # fmt: skip
    excitation = Excitation.of(
        F={i: _time_function(value, kind) for i, value in inputs.get("F", {}).items()},
        Fstar={i: _time_function(value, kind) for i, value in inputs.get("Fstar", {}).items()},
        points=points,
    )
    r = transient_response(pretwist_beam(TAPERED), ends, excitation, TAU, tolerance=1e-7)
    w, v = r.displacements(STATIONS)
    phi, u = r.extension(STATIONS)
    got = {"W": w, "V": v, "Phi": phi, "U": u}
    peak = max(float(np.max(np.abs(reference[k]))) for k in FIELDS)
    error = max(float(np.max(np.abs(got[k] - reference[k]))) for k in FIELDS)
    assert bound < 1e-7 * peak
    assert error <= r.truncation_estimate + r.integration_estimate + 2 * bound
    assert error <= 2e-7 * peak
    assert float(np.max(np.abs(phi))) > 1e-3 * peak  # the twist takes part
    assert r.to_dict(STATIONS)["Phi"].shape == (TAU.size, STATIONS.size)  # type: ignore[union-attr]


# --- control --------------------------------------------------------------------------------------


def test_a_coupled_blade_is_held_still_by_its_root_and_the_fe_model_agrees() -> None:
    """control() on the coupled blade: the root motions F1..F4 that hold W and V at ξ = 0.6 and 1
    under the loads; applied to the FE model, they leave W and V there at its own error level."""
    name = "tapered clamped-free, loads and a tip force"
    laws, ends, omega, p, q, points, _, Fstar = CASES[name]
    c = control(pretwist_beam(laws), ends, omega, pretwist_loads(CASES[name]), [0.6, 1.0], [1, 2, 3, 4])
    held = np.array([0.6, 1.0])
    assert c.residual < 1e-12 and set(c.to_dict(held)) >= {"Phi", "U"}

    def solve(elements: int) -> dict[str, np.ndarray]:
        fe = CoupledFE(reference_laws(laws), restraints(ends), elements)
        f, values = fe.load_vector(p=_evaluated(p), q=_evaluated(q), points=points, F=c.inputs, Fstar=Fstar)
        return fe.fields_at_nodes(fe.harmonic(omega, f, values), np.array([0.6, 0.8, 1.0]))

    reference, bound = converged(solve, MESHES)
    uncontrolled, _ = fe_harmonic(name)
    peak = max(float(np.max(np.abs(uncontrolled[k]))) for k in ("W", "V"))
    for key in ("W", "V"):
        assert float(np.max(np.abs(reference[key][[0, 2]]))) <= 2 * bound + 1e-10 * peak
    phi, _ = c.extension(np.array([0.8]))
    assert abs(phi[0] - reference["Phi"][1]) <= 2 * bound + 1e-10 * peak


# --- refusals -------------------------------------------------------------------------------------


def test_a_rigid_twist_refuses_a_static_field_and_a_static_load() -> None:
    """Root on springs with the twist free at both ends (the ends' default where the translations
    are not both held): a boundary input has no static field (StaticallySingularError naming the
    twist) and ϖ = 0 is a resonance (the rigid twist, Λ = 0); a load at ϖ > 0 is answered, the
    direct and modal solutions agreeing within their estimates."""
    free_twist = Ends(beta=ROOT_SPRINGS.beta)
    assert free_twist.torsion_springs == (0.0, 0.0)
    beam = pretwist_beam(TAPERED)
    with pytest.raises(StaticallySingularError, match="twist"):
        harmonic_response(beam, free_twist, 3.3, HarmonicLoads.of(F={2: 0.05}))
    with pytest.raises(StaticallySingularError, match="twist"):
        transient_response(beam, free_twist, Excitation.of(F={2: "0.05*sin(tau)"}), [1.0])
    loads = HarmonicLoads.of(P="1 + xi")
    with pytest.raises(ResonanceError):
        harmonic_response(beam, free_twist, 0.0, loads)
    direct = harmonic_response(beam, free_twist, 3.3, loads)
    modal = harmonic_response(beam, free_twist, 3.3, loads, method="modal")
    for a, b in zip(pretwist_fields(direct, STATIONS).values(), pretwist_fields(modal, STATIONS).values(), strict=True):
        assert float(np.max(np.abs(a - b))) <= direct.truncation_estimate + modal.truncation_estimate
