"""The Galerkin eigen-solver on coupled beams: bending with torsion Φ and extension U.

Closed forms at non-unit parameters (torsion clamped–free and free–free with its rigid twist,
the axial bar, the rotating blade's propeller moment, Banerjee's coupled bending–torsion
cantilever), the bending-only limit, and the independent BModes-type finite element
(tests/reference/bmodes_fe.py) on a twisted, tapered, offset, rotating blade, refined and
Richardson-extrapolated.  Every closed-form case also checks that the error estimate bounds
the error.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pretwist import Beam, Ends, natural_frequencies
from pretwist.model.coupling import CoupledSection
from pretwist.model.operator import BeamOperator, mass_terms
from pretwist.model.structure import Structure
from pretwist.solvers._galerkin import Discretisation, SampledBeam, assemble
from reference.bmodes_fe import BMODES, Sections, bmodes_frequencies
from reference.test_bmodes_fe import coupled_bending_torsion

CANTILEVER = Ends.from_restraints(left="clamped", right="free")
FREE = Ends.from_restraints(left="free", right="free")
TOLERANCE = 1e-12

# a torsion shaft at non-unit parameters: G = GJ/EI_ref, J = (I_f + I_e)/(m_ref L^2)
G, I_F, I_E = 0.37, 0.8e-3, 1.5e-3
J = I_F + I_E


def shares(modes, points: int = 80) -> dict[str, np.ndarray]:
    """Each mode's kinetic energy share per field: ∫ M W², ∫ M V², ∫ J Φ², ∫ M U² (cross terms aside)."""
    t, w = np.polynomial.legendre.leggauss(points)
    x, w = 0.5 * (t + 1), 0.5 * w
    W, V = modes.displacements(x)
    P, U = modes.extension(x)
    c = BeamOperator.of(modes.beam).at(x)
    assert c.coupled is not None
    return {"W": (W**2 * c.M) @ w, "V": (V**2 * c.M) @ w, "P": (P**2 * c.coupled.J) @ w, "U": (U**2 * c.M) @ w}


def check_estimates(modes, exact: np.ndarray, picked: np.ndarray, rtol: float) -> None:
    """The picked modes equal ``exact`` to ``rtol`` and their error estimates bound the errors."""
    error = np.abs(modes.frequencies[picked] - exact)
    assert np.all(error <= rtol * exact), error / exact
    assert np.all(modes.error_estimate[picked] >= error), (modes.error_estimate[picked], error)


def shaft(axial: float | None = None, mass: float = 1.0, **changes: object) -> Beam:
    section = CoupledSection.of(torsion=G, flap_inertia=I_F, edge_inertia=I_E, axial=axial, **changes)
    return Beam.principal(B1=40.0, B2=90.0, M=mass).with_coupling(section)


def test_torsion_of_a_clamped_free_shaft():
    modes = natural_frequencies(shaft(), CANTILEVER, 8, tolerance=TOLERANCE)
    picked = np.flatnonzero(shares(modes)["P"] > 0.999)[:3]
    n = np.arange(1, 4)
    exact = (2 * n - 1) * math.pi / 2 * math.sqrt(G / J)
    check_estimates(modes, exact, picked, 1e-12)
    np.testing.assert_allclose(modes.norms(), 1.0, rtol=1e-12)  # εn with the full coupled mass
    bending = np.flatnonzero(shares(modes)["P"] < 1e-20)[:2]
    beta = 1.8751040687119611**2
    check_estimates(modes, beta * np.sqrt([40.0, 90.0]), bending, 1e-12)


def test_torsion_of_a_free_free_shaft_with_its_rigid_twist():
    modes = natural_frequencies(shaft(), FREE, 8, tolerance=TOLERANCE)
    assert modes.rigid_body_modes == 5  # four bending motions a + bξ and the twist Φ = const
    assert np.all(modes.frequencies[:5] == 0.0)
    s = shares(modes)
    x = np.linspace(0.0, 1.0, 7)
    twist = modes.extension(x)[0]
    rigid_twist = [k for k in range(5) if s["P"][k] > 0.5]
    assert len(rigid_twist) == 1
    np.testing.assert_allclose(twist[rigid_twist[0]], 1.0 / math.sqrt(J), rtol=1e-12)  # ∫ J Φ² = 1
    picked = np.flatnonzero((s["P"] > 0.999) & (modes.frequencies > 0))[:2]
    exact = np.arange(1, 3) * math.pi * math.sqrt(G / J)
    check_estimates(modes, exact, picked, 1e-12)


def test_axial_modes_of_a_uniform_bar():
    A, mass = 3.7e3, 1.6
    modes = natural_frequencies(shaft(axial=A, mass=mass), CANTILEVER, 14, tolerance=TOLERANCE)
    picked = np.flatnonzero(shares(modes)["U"] > 0.999)[:2]
    assert picked.size == 2
    exact = (2 * np.arange(1, 3) - 1) * math.pi / 2 * math.sqrt(A / mass)
    check_estimates(modes, exact, picked, 1e-12)


def test_free_axial_motion_is_rigid():
    modes = natural_frequencies(shaft(axial=3.7e3), FREE, 8, tolerance=TOLERANCE)
    assert modes.rigid_body_modes == 6
    u = modes.extension(np.linspace(0.0, 1.0, 5))[1]
    assert sum(bool(np.ptp(u[k]) < 1e-12 and abs(u[k, 0]) > 0.1) for k in range(6)) == 1


@pytest.mark.parametrize("theta, speed", [(0.3, 2.7), (1.2, 3.4)])  # cos 2θ > 0 and < 0: the moment both ways
def test_the_propeller_moment_of_a_rotating_blade(theta, speed):
    """Λn² = [G ((2n − 1)π/2)² + η² (I_e − I_f) cos 2θ]/J for constant θ and no offsets."""
    section = CoupledSection.of(torsion=G, flap_inertia=I_F, edge_inertia=I_E)
    beam = Beam.principal(B1=40.0, B2=90.0, twist=theta).with_coupling(section).rotating(speed, hub_radius=0.13)
    modes = natural_frequencies(beam, CANTILEVER, 8, tolerance=TOLERANCE)
    picked = np.flatnonzero(shares(modes)["P"] > 0.999)[:3]
    k = (2 * np.arange(1, 4) - 1) * math.pi / 2
    exact = np.sqrt((G * k**2 + speed**2 * (I_E - I_F) * math.cos(2 * theta)) / J)
    check_estimates(modes, exact, picked, 1e-12)


def test_a_cantilever_with_a_cg_offset_against_banerjees_determinant():
    """Flap bending and torsion coupled by the cg offset (θ = 0, no rotation; lag apart)."""
    B1, mass, g, j, e = 1.3, 1.7, 0.9, 0.011, 0.04
    section = CoupledSection.of(torsion=g, flap_inertia=0.3 * j, edge_inertia=0.7 * j, cg_offset=e)
    beam = Beam.principal(B1=B1, B2=1e4, M=mass).with_coupling(section)
    modes = natural_frequencies(beam, CANTILEVER, 9, tolerance=TOLERANCE)
    s = shares(modes)
    picked = np.flatnonzero(s["V"] < 1e-20)[:5]
    assert np.all(s["P"][picked] > 1e-4) and np.all(s["W"][picked] > 1e-4)  # coupled modes
    exact = coupled_bending_torsion(B1, g, mass, j, e, 1.0, 5)
    assert exact[-1] < modes.frequencies[picked][-1] * 1.01
    check_estimates(modes, exact, picked, 1e-10)


def test_the_bending_only_limit():
    """Without offsets the fields decouple: a coupled beam's bending modes are the bending-only
    beam's (rotating, twisted), and the bending-only model has no Φ or U dofs."""
    bending = Beam.principal(B1="1 - 0.4*xi", B2="6 - 3*xi", twist="0.5*(1 - xi)", M="1 - 0.5*xi").rotating(
        2.2, hub_radius=0.1
    )
    section = CoupledSection.of(torsion=0.8, flap_inertia="1e-3*(1 - 0.5*xi)", edge_inertia=4e-3, axial=2e4)
    coupled = bending.with_coupling(section)
    plain = natural_frequencies(bending, CANTILEVER, 6, tolerance=TOLERANCE)
    both = natural_frequencies(coupled, CANTILEVER, 12, tolerance=TOLERANCE)
    s = shares(both)
    picked = np.flatnonzero((s["P"] + s["U"]) < 1e-20)[:6]
    assert picked.size == 6
    np.testing.assert_allclose(both.frequencies[picked], plain.frequencies, rtol=1e-12)
    disc = Discretisation.of(bending, np.array([0.0, 1.0]), 9)
    assert disc.planes == (0, 1) and disc.size == 2 * disc.per_plane
    assert np.all(plain.extension(np.linspace(0, 1, 5))[0] == 0.0)


def test_mixed_field_assembly_is_the_operator_energy():
    """xᵀ K x, xᵀ M x of the assembled model equal the operator's energies of the field x
    summed by quadrature, for a random x, with every coupling term present."""
    section = CoupledSection.of(torsion=0.6, flap_inertia=2e-3, edge_inertia=5e-3, axial=3e3,
                                cg_offset="0.02*(1 - xi)", tension_offset=0.01)  # fmt: skip
    beam = Beam.principal(B1=1.0, B2=5.0, twist="0.4*(1 - xi)").with_coupling(section).rotating(1.5, hub_radius=0.1)
    structure = Structure(beam, CANTILEVER)
    disc = Discretisation.of(beam, np.array([0.0, 0.3, 1.0]), 7)
    sampled = SampledBeam.of(structure, disc)
    K, M, free = assemble(sampled)
    x = np.random.default_rng(3).standard_normal(free.size)
    full = np.zeros(disc.size)
    full[free] = x
    from pretwist.solvers._galerkin import projected_matrices

    k, m = projected_matrices(sampled, full[None, :])
    np.testing.assert_allclose(x @ K @ x, k[0, 0], rtol=1e-12)
    np.testing.assert_allclose(x @ M @ x, m[0, 0], rtol=1e-12)
    assert np.allclose(K, K.T, rtol=0, atol=1e-13 * np.max(np.abs(K)))
    assert {(a, b) for _, a, b in mass_terms(BeamOperator.of(beam).at(np.array([0.5])))} >= {("W", "P"), ("P", "V")}


# ------------------------------------------------------------------------------------------------
# against the BModes-type finite element (tests/reference/bmodes_fe.py)

# a blade in SI: length, hub radius, and root values (tapered linearly to TAPER at the tip)
LENGTH, HUB, RPM, TAPER = 9.0, 1.2, 140.0, 0.55
ROOT = dict(mass=52.0, flap_inertia=0.9, edge_inertia=3.1, flap_stiffness=2.6e6, edge_stiffness=9.4e6,
            torsion_stiffness=4.1e5, axial_stiffness=2.0e7)  # fmt: skip
TWIST_DEG, CG, TC = 12.0, 0.09, 0.05  # root twist (to 0 at the tip), cg and tension-centre offsets (m)
PRETWIST_PHYSICS = dataclasses.replace(
    BMODES, tip_offset_read_into_cm_loc=False, cm_loc_negated_per_section=False, cg_referred_to_shear_centre=True,
    tip_mass_rotation=True, axial_spin_softening=True, bending_about_tension_centre=True,
    properties_at_gauss_points=True,
)  # fmt: skip


def reference_blade() -> Sections:
    span = np.array([0.0, 1.0])
    taper = 1 - (1 - TAPER) * span
    return Sections(
        span=span, structural_twist_deg=TWIST_DEG * (1 - span), inertial_twist_deg=TWIST_DEG * (1 - span),
        cg_offset=CG * taper, sc_offset=0 * span, tc_offset=TC * taper,
        **{name: value * taper for name, value in ROOT.items()},
    )  # fmt: skip


def pretwist_blade() -> tuple[Beam, float]:
    """The same blade in pretwist's units (L, EI_ref = the root flap EI, m_ref = the root mass),
    and its time scale t_ref."""
    ei, m, L = ROOT["flap_stiffness"], ROOT["mass"], LENGTH
    taper = f"(1 - {1 - TAPER!r}*xi)"

    def law(value: float) -> str:
        return f"{value!r}*{taper}"

    section = CoupledSection.of(
        torsion=law(ROOT["torsion_stiffness"] / ei), axial=law(ROOT["axial_stiffness"] * L**2 / ei),
        flap_inertia=law(ROOT["flap_inertia"] / (m * L**2)), edge_inertia=law(ROOT["edge_inertia"] / (m * L**2)),
        cg_offset=law(CG / L), tension_offset=law(TC / L),
    )  # fmt: skip
    t_ref = math.sqrt(m * L**4 / ei)
    beam = Beam.principal(
        B1=law(1.0), B2=law(ROOT["edge_stiffness"] / ei), M=law(1.0), twist=f"{math.radians(TWIST_DEG)!r}*(1 - xi)"
    ).with_coupling(section)
    return beam.rotating(RPM * math.pi / 30 * t_ref, hub_radius=HUB / L), t_ref


def test_a_twisted_tapered_offset_rotating_blade_against_the_bmodes_type_fe():
    """The reference on 10..160 elements, Richardson-extrapolated per mode with its measured order
    from the triple (n, 2n, 4n) whose order is nearest its h⁴ (coarser triples are not yet
    asymptotic; on finer ones its dense SI pencil's round-off, 1e-8 and up from 80 elements on the
    lowest modes, spoils the differences).  Measured agreement: 6e-11 .. 5.5e-9 over 8 modes
    (flap, lag, torsion and the axial mode coupled through the tension-centre offset)."""
    count = 8
    beam, t_ref = pretwist_blade()
    modes = natural_frequencies(beam, CANTILEVER, count, tolerance=TOLERANCE)
    ours = modes.frequencies / t_ref  # rad/s
    meshes = (10, 20, 40, 80, 160)
    omega = []
    for n in meshes:
        edges = np.linspace(0, 1, n + 1)
        f, _ = bmodes_frequencies(reference_blade(), radius=LENGTH + HUB, hub_rad=HUB, rpm=RPM,
                                  element_edges=edges, count=count, fidelity=PRETWIST_PHYSICS)  # fmt: skip
        omega.append(2 * math.pi * f)
    best = np.full(count, np.inf)
    extrapolated = np.zeros(count)
    with np.errstate(invalid="ignore", divide="ignore"):
        for a, b, c in zip(omega[:-2], omega[1:-1], omega[2:], strict=True):
            order = np.log2((a - b) / (b - c))
            nearer = np.abs(order - 4.0) < best
            best = np.where(nearer, np.abs(order - 4.0), best)
            extrapolated = np.where(nearer, c + (c - b) / (2**order - 1), extrapolated)
    assert np.all(best < 0.2), best
    relative = np.abs(ours / extrapolated - 1)
    assert np.all(relative < 1e-8), relative
    assert np.all(modes.error_estimate / modes.frequencies < 1e-11)


def test_field_shares_of_a_bending_beam_are_its_flap_fractions_and_a_shaft_is_torsion_then_bending():
    """The label shares: a bending beam's rows are (φ_flap, 1 − φ_flap, 0, 0), exactly the flap
    fractions; a clamped–free shaft whose torsion lies below its bending is labelled torsion 1,
    and a coupled, twisted, offset blade's shares sum to 1 with both families present."""
    from pretwist.solvers.identification import family_labels, field_shares, flap_fractions

    cantilever = Ends.from_restraints(left="clamped", right="free")
    blade = Beam.principal(B1="1 - 0.4*xi", B2="30*(1 - 0.4*xi)", twist="0.8*xi", M="1 - 0.3*xi")
    modes = natural_frequencies(blade, cantilever, 6)
    shares = field_shares(modes)
    np.testing.assert_allclose(shares[:, 0], flap_fractions(modes), atol=1e-14)
    np.testing.assert_array_equal(shares[:, 2:], 0.0)
    section = CoupledSection.of(torsion=0.2, flap_inertia=0.01, edge_inertia=0.01)
    shaft = Beam.principal(B1=30.0, B2=80.0).with_coupling(section)
    labels = family_labels(field_shares(natural_frequencies(shaft, cantilever, 3)))
    assert labels == ["torsion 1", "torsion 2", "flap 1"]  # 4.97, 14.9, then 3.516 √30 = 19.3
    offset = blade.with_coupling(CoupledSection.of(torsion=0.05, flap_inertia=2e-4, edge_inertia=6e-4, cg_offset=0.03))
    coupled = field_shares(natural_frequencies(offset, cantilever, 6))
    np.testing.assert_allclose(coupled.sum(axis=1), 1.0, rtol=1e-14)
    assert np.max(coupled[:, 2]) > 0.5 and np.min(np.max(coupled, axis=1)) < 0.999  # a twist mode; coupling
