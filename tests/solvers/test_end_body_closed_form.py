"""A uniform cantilever carrying a rigid tip body with offsets and a full inertia tensor: both
solvers against the exact frequency equation.

The reference (tests/reference/tip_body.py, no pretwist code) solves the uniform beam's ODEs
exactly (flap B_y ≠ lag B_z, torsion G with polar inertia J_p, extension A) and closes them at
the tip by Newton–Euler for a cloud of point masses moved by d + ϑ × ρ; its 12 × 12 (8 × 8 in
bending only) boundary determinant has no poles, and its roots agree with a 30-digit mpmath
solution to ≤ 4e-16.  pretwist gets the body as an EndMass with the cloud's mass, centre,
inertias and products.
"""

import dataclasses
import functools

import numpy as np
import pytest

from pretwist import Beam, CoupledSection, Ends, natural_frequencies
from pretwist.model.rotation import EndMass
from reference import tip_body

FLAP, LAG, TORSION, AXIAL = 1.3, 7.0, 0.4, 900.0  # B_y (W), B_z (V), G, A
FLAP_INERTIA, EDGE_INERTIA = 1e-3, 2e-3  # J_p = their sum
COUNT = 8
CANTILEVER = Ends.from_restraints(left="clamped", right="free")  # twist and axial held at the root

TENSOR = np.array([[0.02, -0.004, 0.002], [-0.004, 0.015, -0.003], [0.002, -0.003, 0.025]])
CASES = {
    # an axial offset only: W with W', V with V'
    "axial": (True, tip_body.cloud_from(0.8, (0.12, 0.0, 0.0), np.diag([0.012, 0.02, 0.03]))),
    # a lateral offset r_y: W with Φ; then r_z as well: V with Φ
    "lateral_y": (True, tip_body.cloud_from(0.6, (0.0, 0.07, 0.0), np.diag([0.01, 0.006, 0.008]))),
    "lateral_yz": (True, tip_body.cloud_from(1.5, (0.0, 0.04, -0.05), np.diag([0.01, 0.006, 0.008]))),
    # products and every offset
    "full": (True, tip_body.cloud_from(0.4, (0.15, -0.06, 0.08), TENSOR)),
    # a bending-only beam (no Φ, U) with an axial offset
    "bending": (False, tip_body.cloud_from(1.5, (0.15, 0.0, 0.0), np.diag([0.012, 0.02, 0.03]))),
}


def reference_beam(coupled: bool) -> tip_body.UniformBeam:
    if coupled:
        return tip_body.UniformBeam(FLAP, LAG, TORSION, FLAP_INERTIA + EDGE_INERTIA, AXIAL)
    return tip_body.UniformBeam(FLAP, LAG)


def pretwist_beam(coupled: bool, cloud: tip_body.Cloud) -> Beam:
    beam = Beam.principal(B1=FLAP, B2=LAG, twist="0", M="1")  # B1 = Byy (W), B2 = Bzz (V) untwisted
    if coupled:
        section = CoupledSection.of(
            torsion=TORSION, axial=AXIAL, flap_inertia=FLAP_INERTIA, edge_inertia=EDGE_INERTIA
        )  # fmt: skip
        beam = beam.with_coupling(section)
    return dataclasses.replace(beam, end_masses=(EndMass(at=1.0, **cloud.end_mass_keywords()),))


@functools.cache
def exact(case: str) -> np.ndarray:
    coupled, cloud = CASES[case]
    return tip_body.frequencies(reference_beam(coupled), cloud, COUNT, ratio=1.001)


@pytest.mark.parametrize("method", ["galerkin", "transfer"])
@pytest.mark.parametrize("case", list(CASES))
def test_both_solvers_give_the_exact_frequencies(case, method):
    coupled, cloud = CASES[case]
    modes = natural_frequencies(pretwist_beam(coupled, cloud), CANTILEVER, COUNT, method=method)
    reference = exact(case)
    difference = np.abs(modes.frequencies - reference)
    allowed = modes.error_estimate + 1e-11 * reference
    assert np.all(difference <= allowed), (case, method, difference / reference)


def test_the_cases_couple_what_they_say():
    """The bodies really have the offsets and products the cases name (and the full one all)."""
    full = CASES["full"][1].end_mass_keywords()
    assert all(abs(v) > 1e-3 for v in full["products"]) and all(abs(v) > 0.05 for v in full["offset"])
    assert CASES["axial"][1].end_mass_keywords()["offset"] == pytest.approx((0.12, 0.0, 0.0), abs=1e-15)
    assert not np.any(np.abs(CASES["axial"][1].products) > 1e-15)


def test_the_two_formulations_of_the_reference_agree():
    """The general solution's 12 × 12 determinant and the clamped root's 6 × 6 one."""
    coupled, cloud = CASES["full"]
    clamped = tip_body.frequencies(reference_beam(coupled), cloud, COUNT, formulation="clamped", ratio=1.001)
    assert np.allclose(clamped, exact("full"), rtol=2e-14, atol=0)


def test_a_mirrored_body_does_not_pass():
    """The comparison sees the kinematic signs: the body mirrored along the span (r_x → −r_x,
    as a wrong sign of W' ↔ −ϑ_y would make it) gives other frequencies."""
    coupled, cloud = CASES["axial"]
    mirrored = tip_body.Cloud(masses=cloud.masses, positions=cloud.positions * np.array([-1.0, 1.0, 1.0]))
    wrong = tip_body.frequencies(reference_beam(coupled), mirrored, 4, ratio=1.001)
    modes = natural_frequencies(pretwist_beam(coupled, cloud), CANTILEVER, 4)
    assert np.max(np.abs(modes.frequencies - wrong) / wrong) > 1e-3


def _kinetic_gram(modes, cloud: tip_body.Cloud) -> np.ndarray:
    """∫ (W_m W_n + V_m V_n + U_m U_n + J_p Φ_m Φ_n) dξ + q_mᵀ M_body q_n, M_body the cloud's."""
    x, w = np.polynomial.legendre.leggauss(80)
    x, w = 0.5 * (x + 1), 0.5 * w
    flap, lag = modes.displacements(x)
    twist, axial = modes.extension(x)
    tip = modes.shapes(np.array([1.0]))
    twist1, axial1 = modes.extension(np.array([1.0]))
    q = np.stack([tip.slope_W[:, 0], tip.W[:, 0], tip.slope_V[:, 0], tip.V[:, 0], twist1[:, 0], axial1[:, 0]], 1)
    span = (flap * w) @ flap.T + (lag * w) @ lag.T + (axial * w) @ axial.T
    span += (FLAP_INERTIA + EDGE_INERTIA) * (twist * w) @ twist.T
    return np.asarray(span + q @ tip_body.kinetic_hessian(cloud) @ q.T)


# the transfer solver gives no twist and axial shapes of a coupled beam (Modes.extension: zeros)
@pytest.mark.parametrize(("case", "method"), [("full", "galerkin"), ("bending", "galerkin"), ("bending", "transfer")])
def test_the_modes_are_orthonormal_in_the_bodys_full_kinetic_energy(case, method):
    coupled, cloud = CASES[case]
    modes = natural_frequencies(pretwist_beam(coupled, cloud), CANTILEVER, 6, method=method)
    assert np.allclose(_kinetic_gram(modes, cloud), np.eye(6), rtol=0, atol=1e-8)


def test_the_modal_norms_of_an_offset_body_are_one():
    coupled, cloud = CASES["full"]
    modes = natural_frequencies(pretwist_beam(coupled, cloud), CANTILEVER, 6)
    assert np.allclose(modes.norms(), 1.0, rtol=0, atol=1e-8)


def test_flap_shares_of_an_offset_body_stay_fractions():
    """An offset tip body's flap fraction is of the bending energy with the same diagonal end
    terms: in [0, 1] without clipping, continuous as the offset vanishes (it once exceeded the
    total, 2.95 and 6.0, and was clipped to 1, mislabelling an edge mode as flap)."""
    import dataclasses as dc

    from pretwist import Beam
    from pretwist.model.rotation import EndMass
    from pretwist.solvers.identification import flap_fractions

    beam = Beam.principal(B1=1.0, B2=10.0, twist="0.7*(1 - xi)", M="1")  # a heavy tip body, 10x the blade
    fractions = []
    for offset in (0.0, 1e-7, 0.05):
        body = EndMass(at=1.0, mass=10.0, inertia_W=0.01, inertia_V=0.02, offset=(offset, 0.0, 0.0))
        modes = natural_frequencies(dc.replace(beam, end_masses=(body,)), CANTILEVER, 6)
        fractions.append(flap_fractions(modes))
    np.testing.assert_allclose(fractions[1], fractions[0], atol=1e-5)
    assert np.all((fractions[2] > 0.05) & (fractions[2] < 0.99)), fractions[2]  # none pinned at a bound


def test_rigid_motions_are_labelled_rigid():
    """A free-free beam's four zero-frequency modes are ``rigid 1..4`` and its elastic modes are
    numbered from 1 (they were flap 1, flap 2, edge 1, edge 2, so the first bending mode was
    "flap 3"); a coupled free-free blade's six likewise."""
    from pretwist import Beam, CoupledSection, Ends
    from pretwist.io.polynomials import modal_report

    free = Ends.from_restraints(left="free", right="free")
    report = modal_report(natural_frequencies(Beam.principal(B1=1.0, B2=4.0), free, 6), None)
    assert report["labels"] == ["rigid 1", "rigid 2", "rigid 3", "rigid 4", "flap 1", "edge 1"]
    blade = Beam.principal(B1=1.0, B2=4.0).with_coupling(
        CoupledSection.of(torsion=2.0, axial=500.0, flap_inertia=0.01, edge_inertia=0.01)
    )
    report = modal_report(natural_frequencies(blade, free, 7), None)
    assert report["labels"][:6] == [f"rigid {k}" for k in range(1, 7)] and report["labels"][6] == "flap 1"
