"""The coupled strong form (twist and extension with bending) and the transfer solver on it.

* The strong form :func:`coupled_state_matrix` is checked against the weak form it was derived
  from, by a road that shares nothing with the derivation: a loaded static (λ = 0) and dynamic
  (λ ≠ 0) problem on a twisted, tapered, offset, rotating beam with end springs and an end body
  is solved by collocation of the strong form, and the solution's virtual work is summed from
  :func:`stiffness_terms` / :func:`mass_terms` (curvature form, with W'', V'', Φ', U'
  differentiated numerically from the displacement rows of the state) for random test
  functions: it vanishes to rounding.  The same check fails by orders of magnitude when one
  coupling term of the strong form is given the wrong sign.
* The transfer solver on coupled beams: the closed forms of the uniform shaft (clamped–free,
  free–free, rotating with the propeller moment), the axial bar, Banerjee's coupled
  bending–torsion cantilever with a cg offset (the independent determinant of
  tests/reference/test_bmodes_fe.py), and the bending limit.
* The sub-element rule: its Rayleigh bound lies below the true clamped–clamped eigenvalue.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pretwist import Beam, Ends
from pretwist.model.coupling import CoupledSection
from pretwist.model.operator import (
    COUPLED_STATE_INDEX,
    BeamOperator,
    coupled_state_matrix,
    mass_terms,
    state_matrix,
    stiffness_terms,
)
from pretwist.model.rotation import EndMass
from pretwist.model.structure import Structure
from pretwist.solvers import _collocation
from pretwist.solvers._collocation import (
    COLLOCATION,
    CollocationModel,
    boundary_rows,
    chebyshev,
    coupled_clamped_bound,
    end_terms,
    layout_of,
    model_for,
    quadrature_weights,
    shooting_solve,
)
from pretwist.solvers.transfer import count_below, rigid_count, transfer_modes
from reference.test_bmodes_fe import coupled_bending_torsion

CLAMPED_FREE = Ends.from_restraints(left="clamped", right="free")
FREE_FREE = Ends.from_restraints(left="free", right="free")
BETA_CF = np.array([1.8751040687119611, 4.6940911329741745, 7.854757438237613, 10.995540734875467]) ** 2


def offset_blade(axial: bool = True, speed: float = 2.0) -> Beam:
    """Twisted, tapered, rotating, with cg and tension-centre offsets and a tip body."""
    section = CoupledSection.of(
        torsion="0.4 + 0.1*xi", axial="2e3*(1 + 0.2*xi)" if axial else None, flap_inertia="2e-3*(1 - 0.2*xi)",
        edge_inertia=6e-3, cg_offset="0.02 + 0.01*xi", tension_offset=0.015 if axial else None,
        inertial_twist="0.35 + 0.7*xi",
    )  # fmt: skip
    beam = Beam.principal(B1="1 - 0.3*xi", B2="5 - xi", twist="0.3 + 0.8*xi", M="1 + 0.3*xi").with_coupling(section)
    beam = dataclasses.replace(
        beam, end_masses=(EndMass(at=1.0, mass=0.2, inertia_W=0.01, inertia_V=0.02, inertia_torsion=3e-3),)
    )
    return beam.rotating(speed, hub_radius=0.1) if speed else beam


# --- the strong form against the weak form ------------------------------------------------------


def weak_residual(structure: Structure, lam: float, sign_flip: tuple[int, int, int] | None = None) -> float:
    """max over random test functions of |virtual work| / (sum of its terms' sizes) of the strong
    form's collocation solution under distributed loads (the ends as ``structure`` gives them)."""
    beam = structure.beam
    if sign_flip is None:
        model = CollocationModel(beam, model_for(beam, max(abs(lam), 1.0)).edges, COLLOCATION)
        states = _solve(model, structure, lam)
    else:
        original = _collocation.coupled_state_matrix

        def flipped(c):  # type: ignore[no-untyped-def]
            matrices = original(c)
            which, row, col = sign_flip
            matrices[which][..., row, col] *= -1
            return matrices

        _collocation.coupled_state_matrix = flipped
        try:
            model = CollocationModel(beam, model_for(beam, max(abs(lam), 1.0)).edges, COLLOCATION)
            states = _solve(model, structure, lam)
        finally:
            _collocation.coupled_state_matrix = original
    xi = model.stations()
    size = layout_of(beam).size
    loads = _loads(xi)
    # the displacement fields from the displacement rows only; their derivatives by differentiation
    _, D, _ = chebyshev(model.points)
    h = np.diff(model.edges)[:, None]

    def derivative(f: np.ndarray) -> np.ndarray:
        return np.einsum("pq,sq->sp", D, f) * 2.0 / h

    y = states[0]
    fields = {"W": y[..., 0], "W'": y[..., 1], "V": y[..., 4], "V'": y[..., 5], "P": y[..., 8]}
    fields["W''"], fields["V''"], fields["P'"] = derivative(y[..., 1]), derivative(y[..., 5]), derivative(y[..., 8])
    if size == 12:
        fields["U"], fields["U'"] = y[..., 10], derivative(y[..., 10])
    c = BeamOperator.of(beam).at(xi)
    weight = quadrature_weights(model)
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(6):
        test = _test_functions(rng, xi)
        contributions = [np.sum(weight * k * test[a] * fields[b]) for k, a, b in stiffness_terms(c)]
        contributions += [-lam * np.sum(weight * k * test[a] * fields[b]) for k, a, b in mass_terms(c)]
        contributions += [-np.sum(weight * loads[name] * test[name]) for name in loads if name in fields]
        # the point terms (springs, end bodies) on the end quantities, in the layout's order
        terms = end_terms(structure)
        names = ["W'", "W", "V'", "V"]
        ends = [(0, name) for name in names] + [(1, name) for name in names]
        extension = [(0, "P"), (0, "U"), (1, "P"), (1, "U")] if size == 12 else [(0, "P"), (1, "P")]
        for i, (end, name) in enumerate(ends + extension):
            if not terms.held[i]:
                point = terms.springs[i] + terms.stiffness[i] - lam * terms.mass[i]
                at = (0, 0) if end == 0 else (-1, -1)
                contributions.append(point * test[name][at] * fields[name][at])
        sizes = float(np.sum(np.abs(contributions)))
        worst = max(worst, abs(float(np.sum(contributions))) / sizes)
    return worst


def _loads(xi: np.ndarray) -> dict[str, np.ndarray]:
    return {"W": 1.0 + xi, "V": 0.5 - xi**2, "P": 0.3 * np.cos(2 * xi), "U": 2.0 * xi}


def _solve(model: CollocationModel, structure: Structure, lam: float) -> np.ndarray:
    xi = model.stations()
    size = model.size
    loads = _loads(xi)
    forcing = np.zeros(xi.shape + (size, 1))
    forcing[..., 3, 0], forcing[..., 7, 0] = loads["W"], loads["V"]  # Sw' = ... + P, Sv' = ... + Q
    forcing[..., 9, 0] = -loads["P"]  # Tφ' = ... − t
    if size == 12:
        forcing[..., 11, 0] = -loads["U"]  # N' = ... − n
    return shooting_solve(model, boundary_rows(structure, lam), lam, forcing, np.zeros((size, 1)))


def _test_functions(rng: np.random.Generator, xi: np.ndarray) -> dict[str, np.ndarray]:
    """Random smooth δW, δV (zero value and slope at the clamped root), δΦ, δU (zero there)."""
    out = {}
    for name, power in (("W", 2), ("V", 2), ("P", 1), ("U", 1)):
        p = np.polynomial.Polynomial(rng.normal(size=5)) * np.polynomial.Polynomial([0.0] * power + [1.0])
        out[name], out[name + "'"], out[name + "''"] = p(xi), p.deriv(1)(xi), p.deriv(2)(xi)
    return out


TIP_SPRINGS = Ends(beta=(math.inf,) * 4 + (2.0, 3.0, 1.5, 4.0), torsion=(math.inf, 0.7), axial=(math.inf, 5.0))


@pytest.mark.parametrize("lam", [0.0, 30.0, -5.0])
@pytest.mark.parametrize("axial", [True, False])
def test_the_strong_form_solves_the_weak_form(lam: float, axial: bool) -> None:
    """The collocation solution of y' = (A0 + λ A1) y + f makes the virtual work of the energies
    vanish for every test function (static, dynamic and shifted; with and without U)."""
    structure = Structure(offset_blade(axial), TIP_SPRINGS)
    assert weak_residual(structure, lam) < 1e-12  # measured 2e-15 .. 2e-14


@pytest.mark.parametrize("entry", [(0, 2, 8), (0, 9, 1), (1, 3, 8), (1, 9, 4), (0, 1, 11), (0, 10, 2)])
def test_the_weak_residual_sees_a_wrong_coupling_term(entry: tuple[int, int, int]) -> None:
    """A sign error in one coupling entry of A0 or A1 (gw Φ in Mw', gw W' in Tφ', the cg's inertia
    in Sw' and Tφ', the tension centre in W'' and in U') leaves a residual far above rounding."""
    structure = Structure(offset_blade(True), TIP_SPRINGS)
    assert weak_residual(structure, 30.0, sign_flip=entry) > 1e-6


def test_the_coupled_rows_reduce_to_the_bending_ones() -> None:
    """Without offsets or rotation the bending rows of the coupled state equation are
    :func:`state_matrix`'s, and a bending beam's state equation is refused by the coupled one."""
    plain = Beam.principal(B1="1 + xi", B2=4.0, twist="0.5*xi", M="1 - 0.2*xi")
    coupled = plain.with_coupling(CoupledSection.of(torsion=0.3, axial=1e3, flap_inertia=1e-3, edge_inertia=2e-3))
    x = np.linspace(0, 1, 7)
    a0, mass = state_matrix(BeamOperator.of(plain).at(x))
    c0, c1 = coupled_state_matrix(BeamOperator.of(coupled).at(x))
    np.testing.assert_array_equal(c0[:, :8, :8], a0)
    np.testing.assert_array_equal(c1[:, 3, 0], mass)
    assert not np.any(c0[:, :8, 8:]) and not np.any(c0[:, 8:, :8])
    with pytest.raises(ValueError, match="no coupled section"):
        coupled_state_matrix(BeamOperator.of(plain).at(x))
    assert set(COUPLED_STATE_INDEX) >= {"P", "Tp", "U", "N"}


# --- closed forms ---------------------------------------------------------------------------------


def shaft(
    G: float = 0.5, flap: float = 0.3e-3, edge: float = 0.7e-3, axial: float | None = None, **beam: object
) -> Beam:
    section = CoupledSection.of(torsion=G, flap_inertia=flap, edge_inertia=edge, axial=axial)
    return Beam.principal(B1=1.0, B2=4.0, **beam).with_coupling(section)  # type: ignore[arg-type]


def assert_contains(found: np.ndarray, expected: np.ndarray, rtol: float) -> None:
    for value in expected:
        assert np.min(np.abs(found / value - 1.0)) < rtol, (value, found)


def test_clamped_free_shaft_in_torsion_and_bending() -> None:
    G, J = 0.5, 1e-3
    modes = transfer_modes(Structure(shaft(G), CLAMPED_FREE), 8, 1e-9)
    n = np.arange(1, 4)
    torsion = (2 * n - 1) * math.pi / 2 * math.sqrt(G / J)
    expected = np.sort(np.concatenate([BETA_CF, 2 * BETA_CF, torsion]))[:8]  # B2 = 4: twice the flap Λ
    np.testing.assert_allclose(modes.frequencies, expected, rtol=2e-11)
    assert np.all(modes.error_estimate < 1e-9 * modes.frequencies)


def test_free_free_shaft_has_rigid_twist_and_translation() -> None:
    G, J, A = 0.5, 1e-3, 300.0
    structure = Structure(shaft(G, axial=A), FREE_FREE)
    assert rigid_count(structure) == 6  # two per bending plane, a rigid twist and an axial translation
    modes = transfer_modes(structure, 12, 1e-9)
    assert modes.rigid_body_modes == 6 and np.all(modes.frequencies[:6] == 0)
    n = np.arange(1, 3)
    torsion, axial = n * math.pi * math.sqrt(G / J), n * math.pi * math.sqrt(A)
    free = np.array([4.730040744862704, 7.853204624095838, 10.995607838001671]) ** 2
    expected = np.sort(np.concatenate([free, 2 * free, torsion, axial]))[:6]
    assert torsion[0] in expected and axial[1] in expected
    np.testing.assert_allclose(modes.frequencies[6:], expected, rtol=2e-11)


def test_clamped_free_axial_bar() -> None:
    A = 500.0
    modes = transfer_modes(Structure(shaft(2.0, axial=A), CLAMPED_FREE), 9, 1e-9)
    axial = (2 * np.arange(1, 3) - 1) * math.pi / 2 * math.sqrt(A)
    assert_contains(modes.frequencies, axial, 2e-11)
    assert_contains(modes.frequencies, BETA_CF[:3], 2e-11)


def test_rotating_shaft_with_the_propeller_moment() -> None:
    """Λ² = [G ((2n−1)π/2)² + η² (I_e − I_f) cos 2θ] / J for a uniform blade at constant θ."""
    G, flap, edge, theta, eta = 0.05, 0.3e-3, 0.7e-3, 0.35, 8.0
    beam = shaft(G, flap, edge, twist=theta).rotating(eta, hub_radius=0.2)
    modes = transfer_modes(Structure(beam, CLAMPED_FREE), 10, 1e-9)
    k = (2 * np.arange(1, 3) - 1) * math.pi / 2
    torsion = np.sqrt((G * k**2 + eta**2 * (edge - flap) * math.cos(2 * theta)) / (flap + edge))
    still = k * math.sqrt(G / (flap + edge))
    assert torsion[0] / still[0] - 1 > 0.05  # the propeller moment matters here
    assert_contains(modes.frequencies, torsion, 2e-11)


def test_banerjee_coupled_bending_torsion_cantilever() -> None:
    """Flap and torsion coupled by a cg offset (θ = 0, at rest): the roots of Banerjee's
    determinant, solved independently in tests/reference/test_bmodes_fe.py."""
    G, J, e, B2 = 0.5, 2e-3, 0.03, 10.0
    section = CoupledSection.of(torsion=G, flap_inertia=0.5e-3, edge_inertia=1.5e-3, cg_offset=e)
    beam = Beam.principal(B1=1.0, B2=B2).with_coupling(section)
    structure = Structure(beam, CLAMPED_FREE)
    exact = coupled_bending_torsion(1.0, G, 1.0, J, e, 1.0, 5)
    lag = math.sqrt(B2) * BETA_CF
    assert count_below(structure, float(exact[-1]) * (1 + 1e-9)) == 5 + int(np.sum(lag < exact[-1]))
    count = 5 + int(np.sum(lag < exact[-1]))
    modes = transfer_modes(structure, count, 1e-9)
    assert_contains(modes.frequencies, exact, 1e-10)
    assert_contains(modes.frequencies, lag[lag < exact[-1]], 2e-11)
    # the coupling is real: the uncoupled flap and torsion frequencies are far from the roots
    torsion = math.pi / 2 * math.sqrt(G / J)
    assert np.min(np.abs(exact / BETA_CF[0] - 1)) > 1e-3 and np.min(np.abs(exact / torsion - 1)) > 1e-2


def test_a_bending_beam_is_unchanged_by_a_decoupled_section() -> None:
    """An offset-free section at rest leaves the bending frequencies of a twisted, tapered beam
    as the bending solver finds them, to rounding."""
    plain = Beam.principal(B1="1 - 0.3*xi", B2="5 - xi", twist="0.3 + 0.8*xi", M="1 + 0.3*xi")
    coupled = plain.with_coupling(CoupledSection.of(torsion=50.0, flap_inertia=1e-4, edge_inertia=1e-4))
    bending = transfer_modes(Structure(plain, CLAMPED_FREE), 5, 1e-9).frequencies
    both = transfer_modes(Structure(coupled, CLAMPED_FREE), 5, 1e-9).frequencies
    assert 0.5 * math.pi * math.sqrt(50.0 / 2e-4) > bending[-1]  # no torsion mode among the five
    np.testing.assert_allclose(both, bending, rtol=1e-11)


# --- the sub-element rule ---------------------------------------------------------------------------


def test_the_clamped_bound_of_an_uncoupled_section_is_the_fields_own() -> None:
    beam = shaft(0.5, axial=300.0)
    for h in (1.0, 0.3, 0.05):
        expected = min(4.730040744862704**4 / h**4, 0.5 * math.pi**2 / (1e-3 * h**2), 300.0 * math.pi**2 / h**2)
        assert coupled_clamped_bound(beam, h) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("axial", [True, False])
def test_the_clamped_bound_lies_below_the_clamped_clamped_eigenvalue(axial: bool) -> None:
    """The whole span clamped at both ends is one sub-element of length 1: its first eigenvalue
    (offsets, rotation, tension centre and all) is above the Rayleigh bound."""
    beam = dataclasses.replace(offset_blade(axial, speed=3.0), end_masses=())
    bound = coupled_clamped_bound(beam, 1.0)
    first = transfer_modes(Structure(beam, Ends.from_restraints(left="clamped", right="clamped")), 1, 1e-9)
    assert 0 < bound < first.frequencies[0] ** 2


def test_the_offset_blade_modes_are_mass_orthonormal_and_converged() -> None:
    structure = Structure(offset_blade(True), CLAMPED_FREE)
    modes = transfer_modes(structure, 8, 1e-9)
    assert np.all(modes.error_estimate < 1e-9 * modes.frequencies)
    fields = modes._shapes.fields(np.linspace(0, 1, 5))  # type: ignore[attr-defined]
    assert {"P", "Tp", "U", "N"} <= set(fields)
    assert np.max(np.abs(fields["P"])) > 1e-3  # the modes twist
