"""The coupled section's energies (torsion, extension, offsets) against a section of point masses.

The operator writes the kinetic energy and the centrifugal potential of a twisting, offset
section as bilinear terms (:func:`stiffness_terms`, :func:`mass_terms`).  Here a section is made
of point masses at chordwise and normal coordinates (η, ζ), moved by the exact rigid-section
kinematics (a rotation by Φ about the elastic axis, the slopes' rotation of the section, the
translations), and its energies are differentiated numerically: an independent road to the
same quadratic forms, which fixes the signs of the offset terms and the inventory of what the
model leaves out.
"""

import math

import numpy as np
import pytest

from pretwist import Beam, Ends
from pretwist.errors import InvalidInputError
from pretwist.model.coupling import CoupledSection
from pretwist.model.operator import BeamOperator, mass_terms, stiffness_terms
from pretwist.model.structure import Structure

# the generalised coordinates at a station, and the operator fields that name them
FIELDS = ("U", "V", "W", "V'", "W'", "P")

RNG = np.random.default_rng(23)
# point masses on a thin chordwise strip with a little thickness, centre of mass off the axis
ETA = RNG.uniform(-0.03, 0.06, 9)
ZETA = RNG.uniform(-0.004, 0.004, 9)
MASS = RNG.uniform(0.05, 0.2, 9)
# put the centre of mass on the chord (Σ m ζ = 0) and make the chord a principal axis of the
# inertia about the elastic axis (Σ m η ζ = 0): ζ projected off span{1, η} in the m-weighted product
_BASIS = np.stack([np.ones_like(ETA), ETA], axis=1)
ZETA = ZETA - _BASIS @ np.linalg.solve(_BASIS.T @ (MASS[:, None] * _BASIS), _BASIS.T @ (MASS * ZETA))


def section_beam(theta: float, *, speed: float = 0.0, hub: float = 0.0) -> Beam:
    total = float(np.sum(MASS))
    coupled = CoupledSection.of(
        torsion=0.4, axial=3e4, flap_inertia=float(np.sum(MASS * ZETA**2)), edge_inertia=float(np.sum(MASS * ETA**2)),
        cg_offset=float(np.sum(MASS * ETA) / total),
    )  # fmt: skip
    beam = Beam.principal(B1=1.0, B2=7.0, twist=theta, M=total).with_coupling(coupled)
    return beam.rotating(speed, hub_radius=hub) if speed else beam


def quadratic_form(terms, xi_index: int = 0) -> np.ndarray:
    """The matrix S of Σ coef·a·b over the terms whose fields are among FIELDS (the rest are strains)."""
    S = np.zeros((len(FIELDS), len(FIELDS)))
    for coefficient, a, b in terms:
        if a in FIELDS and b in FIELDS:
            S[FIELDS.index(a), FIELDS.index(b)] += np.atleast_1d(coefficient)[xi_index]
    return S


def section_points(theta: float, q: np.ndarray, r: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions (X, Y, Z) of the point masses for the coordinates q = (U, V, W, V', W', Φ)."""
    u, v, w, dv, dw, phi = q
    c, s = math.cos(theta), math.sin(theta)
    y0, z0 = ETA * c - ZETA * s, ETA * s + ZETA * c
    y, z = y0 * math.cos(phi) - z0 * math.sin(phi), y0 * math.sin(phi) + z0 * math.cos(phi)  # twisted by Φ
    # the slopes turn the section: a point at (y, z) moves axially by −V' y − W' z
    return r + u - dv * y - dw * z, v + y, w + z


def hessian(f, n: int, h: float = 1e-4) -> np.ndarray:
    """Central second differences of f at 0 (exact for quadratics up to rounding, h² otherwise)."""
    H = np.zeros((n, n))
    e = np.eye(n) * h
    for i in range(n):
        for j in range(n):
            H[i, j] = (f(e[i] + e[j]) - f(e[i] - e[j]) - f(-e[i] + e[j]) + f(-e[i] - e[j])) / (4 * h * h)
    return H


@pytest.mark.parametrize("theta", [0.0, 0.37, -1.1])
def test_the_kinetic_terms_are_the_point_masses_kinetic_energy(theta):
    """2T of the point masses moving with velocities q̇ (the section twisting at Φ̇ about the
    elastic axis) equals the operator's mass terms: M (U̇² + V̇² + Ẇ²) + 2 M e_g (c Ẇ − s V̇) Φ̇ + J Φ̇²."""
    beam = section_beam(theta)

    def kinetic(qdot: np.ndarray) -> float:  # the velocities of the points, to first order in q
        u, v, w, _, _, phi = qdot
        c, s = math.cos(theta), math.sin(theta)
        y0, z0 = ETA * c - ZETA * s, ETA * s + ZETA * c
        return float(np.sum(MASS * ((u) ** 2 + (v - phi * z0) ** 2 + (w + phi * y0) ** 2)))

    expected = hessian(kinetic, 6) / 2  # 2T = qᵀ S q, so S = Hess(2T)/2
    expected[[3, 4], :] = expected[:, [3, 4]] = 0.0  # slopes carry no inertia in the model (no rotary inertia)
    c = BeamOperator.of(beam).at(np.array([0.4]))
    np.testing.assert_allclose(quadratic_form(mass_terms(c)), expected, atol=1e-12 * np.max(np.abs(expected)))
    assert abs(expected[2, 5]) > 1e-3 * expected[5, 5]  # the cg coupling is there to be checked


@pytest.mark.parametrize("theta, speed, hub", [(0.0, 2.3, 0.0), (0.37, 3.1, 0.12), (-1.1, 1.7, 0.05)])
def test_the_centrifugal_terms_are_the_point_masses_potential_less_what_is_left_out(theta, speed, hub):
    """The second-order part of −½η² Σ m (X² + Y²) for the exact kinematics, less the tension's
    tension's term from the foreshortening (not in these kinematics), equals the operator's centrifugal terms on every
    entry the model keeps: spin softening −η² M V², axial softening −η² M U², the propeller moment,
    and the cg terms η² M e_g Φ [s V + (δ + ξ)(c W' − s V')].  The entries it leaves out are exactly
    those of docs/theory_coupled.md (section 2.3): U·V', U·W' and the slopes' own squares."""
    xi = 0.4
    beam = section_beam(theta, speed=speed, hub=hub)
    r = hub + xi

    def potential(q: np.ndarray) -> float:
        X, Y, _ = section_points(theta, q, r)
        return float(-0.5 * speed**2 * np.sum(MASS * (X**2 + Y**2)))

    exact = hessian(potential, 6)  # V = ½ qᵀ S q
    c = BeamOperator.of(beam).at(np.array([xi]))
    model = quadratic_form(stiffness_terms(c))
    model[3, 3] -= c.T[0]  # the tension T (V'² + W'²), from the foreshortening these kinematics omit
    model[4, 4] -= c.T[0]  # (it is checked against closed forms by the rotating-beam tests)
    kept = np.ones((6, 6), dtype=bool)
    left_out = [(0, 3), (0, 4), (3, 3), (3, 4), (4, 4)]  # U·V', U·W', V'², V'W', W'²
    for i, j in left_out:
        kept[i, j] = kept[j, i] = False
    scale = np.max(np.abs(exact))
    np.testing.assert_allclose(model[kept], exact[kept], atol=1e-7 * scale)
    assert np.all(model[~kept] == 0.0)
    assert np.max(np.abs(exact[~kept])) > 1e-6 * scale  # they are real terms, left out on purpose
    assert abs(exact[4, 5]) > 1e-4 * scale  # the cg term r c W'Φ is exercised


def test_the_tension_centre_offset_makes_the_axial_strain_a_square():
    """2U ⊃ A (U' − e_t (c V'' + s W''))²: the bending rigidities are about the tension centre."""
    theta, e_t = 0.3, 0.015
    coupled = CoupledSection.of(torsion=0.4, axial=2e4, flap_inertia=1e-4, edge_inertia=3e-4, tension_offset=e_t)
    beam = Beam.principal(B1=1.0, B2=7.0, twist=theta).with_coupling(coupled)
    terms = stiffness_terms(BeamOperator.of(beam).at(np.array([0.5])))
    names = ("U'", "V''", "W''")
    S = np.zeros((3, 3))
    for coefficient, a, b in terms:
        if a in names and b in names:
            S[names.index(a), names.index(b)] += coefficient[0]
    strain = np.array([1.0, -e_t * math.cos(theta), -e_t * math.sin(theta)])
    bending = np.zeros((3, 3))
    c, s = math.cos(theta), math.sin(theta)
    bending[1:, 1:] = [[1.0 * s**2 + 7.0 * c**2, (7.0 - 1.0) * s * c], [(7.0 - 1.0) * s * c, 1.0 * c**2 + 7.0 * s**2]]
    np.testing.assert_allclose(S, 2e4 * np.outer(strain, strain) + bending, rtol=1e-14, atol=1e-12)


def test_a_bending_beam_has_no_coupled_terms_and_refuses_none_of_its_solvers():
    beam = Beam.principal(B1=1.0, B2=7.0, twist=0.3)
    c = BeamOperator.of(beam).at(np.array([0.5]))
    assert c.coupled is None
    fields = {a for _, a, _ in stiffness_terms(c)} | {a for _, a, _ in mass_terms(c)}
    assert fields <= {"W", "V", "W'", "V'", "W''", "V''"}


def test_ends_hold_twist_and_extension_where_both_translations_are_held():
    assert Ends.from_restraints(left="clamped", right="free").torsion_springs == (math.inf, 0.0)
    assert Ends.from_restraints(left="free", right="free").axial_springs == (0.0, 0.0)
    assert Ends.from_restraints(left="hinged", right="hinged").torsion_springs == (math.inf, math.inf)
    given = Ends(beta=(math.inf,) * 4 + (0.0,) * 4, torsion=(2.5e3, 0.0))
    assert given.torsion_springs == (2.5e3, 0.0) and given.with_spring(5, 1.0).torsion == (2.5e3, 0.0)
    with pytest.raises(InvalidInputError, match="ends.axial"):
        Ends(beta=(math.inf,) * 8, axial=(-1.0, 0.0))


def test_the_structure_puts_the_end_bodies_on_twist_and_extension():
    beam = section_beam(0.2).with_end_mass(1.0, 0.3, inertia_W=0.01)
    beam = beam.rotating(2.0)
    terms = Structure(beam, Ends.from_restraints(left="clamped", right="free")).extension_terms
    assert terms is not None
    np.testing.assert_array_equal(terms.held, [True, True, False, False])
    np.testing.assert_allclose(terms.mass, [0.0, 0.0, 0.0, 0.3])
    # the body's propeller moment η² (J_zz − J_yy) on Φ(1) (J_yy = 0.01, J_zz = 0), its axial spin softening on U(1)
    np.testing.assert_allclose(terms.stiffness, [0.0, 0.0, 4.0 * (0.0 - 0.01), -4.0 * 0.3])


@pytest.mark.parametrize(
    "laws, field",
    [
        ({"torsion": 0.0}, "beam.torsion"),
        ({"axial": -3.0}, "beam.axial"),
        ({"cg_offset": 1.5}, "beam.cg_offset"),
        ({"flap_inertia": 0.0, "edge_inertia": 0.0}, "beam.flap_inertia + beam.edge_inertia"),
        ({"edge_inertia": "-1e-4 + 0*xi"}, "beam.edge_inertia"),
    ],
)
def test_a_bad_section_is_refused_naming_its_law(laws, field):
    given = {"torsion": 0.4, "flap_inertia": 1e-4, "edge_inertia": 3e-4, **laws}
    with pytest.raises(InvalidInputError, match=field.replace("+", r"\+")):
        CoupledSection.of(**given)


def test_a_coupled_beam_is_principal_and_only_bmodes_energy_refuses_a_coned_offset_centre_of_mass():
    """A coned blade's offset centre of mass is modelled (tests/model/test_precone_offsets.py);
    BModes's energy (--bmodes-compat) has no precone in its stiffness and refuses it."""
    coupled = CoupledSection.of(torsion=0.4, flap_inertia=1e-4, edge_inertia=3e-4, cg_offset=0.01)
    with pytest.raises(InvalidInputError, match="principal rigidities"):
        Beam.fixed_frame(Byy=1.0, Bzz=4.0).with_coupling(coupled)
    coned = Beam.principal(B1=1.0, B2=4.0).with_coupling(coupled).rotating(2.0, precone=0.05)
    assert np.any(BeamOperator.of(coned).at(np.array([0.5])).coupled.inertia_slope_V != 0)
    bmodes = CoupledSection.of(torsion=0.4, flap_inertia=1e-4, edge_inertia=3e-4, cg_offset=0.01, bmodes=True)
    with pytest.raises(InvalidInputError, match="precone"):
        Beam.principal(B1=1.0, B2=4.0).with_coupling(bmodes).rotating(2.0, precone=0.05)
