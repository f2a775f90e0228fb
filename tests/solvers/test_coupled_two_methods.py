"""Two methods that share no code agree on coupled blades: the Galerkin p-FEM of the operator's
weak form against the transfer method on its strong form (collocation, dynamic stiffness,
Wittrick–Williams), on random twisted, tapered, offset blades, with springs and rotation."""

import math

import numpy as np
import pytest

from pretwist import Beam, CoupledSection, Ends, natural_frequencies


def random_blade(seed: int) -> tuple[Beam, Ends]:
    rng = np.random.default_rng(seed)
    taper = rng.uniform(0.2, 0.6)
    b2 = 10 ** rng.uniform(0.5, 2.0)
    beam = Beam.principal(
        B1=f"1 - {taper:.4f}*xi", B2=f"{b2:.4f}*(1 - {taper:.4f}*xi)", twist=f"{rng.uniform(-1.5, 1.5):.4f}*xi",
        M=f"1 - {0.5 * taper:.4f}*xi",
    )  # fmt: skip
    ratio = 10 ** rng.uniform(-3, 1)  # GJ/EI
    section = CoupledSection.of(
        torsion=f"{ratio:.6g}*(1 - {taper:.4f}*xi)", axial=f"{10 ** rng.uniform(3, 5):.6g}",
        flap_inertia=f"{rng.uniform(1e-4, 5e-4):.6g}", edge_inertia=f"{rng.uniform(1e-3, 4e-3):.6g}",
        cg_offset=f"{rng.uniform(-0.03, 0.03):.5f}*(1 - xi/2)", tension_offset=f"{rng.uniform(-0.02, 0.02):.5f}",
        inertial_twist=f"{rng.uniform(-1.5, 1.5):.4f}*xi",
    )  # fmt: skip
    beam = beam.with_coupling(section)
    if rng.uniform() < 0.7:
        beam = beam.rotating(rng.uniform(0.5, 4.0), hub_radius=rng.uniform(0.0, 0.2))
    beta = [math.inf] * 4 + [0.0] * 4
    if rng.uniform() < 0.5:  # soft or stiff root springs
        beta[0], beta[2] = 10 ** rng.uniform(-8, 8), 10 ** rng.uniform(-2, 8)
    twist_root = 10 ** rng.uniform(-2, 8) if rng.uniform() < 0.5 else math.inf
    return beam, Ends(beta=tuple(beta), torsion=(twist_root, 0.0))


@pytest.mark.parametrize("seed", [1, 3, 8, 9, 11])  # rotating or not, soft and stiff springs (seed 11: 1.6e-6)
def test_galerkin_and_transfer_agree_on_random_coupled_blades(seed):
    beam, ends = random_blade(seed)
    galerkin = natural_frequencies(beam, ends, 6)
    transfer = natural_frequencies(beam, ends, 6, method="transfer")
    difference = np.abs(galerkin.frequencies - transfer.frequencies)
    allowed = galerkin.error_estimate + transfer.error_estimate + 1e-12 * galerkin.frequencies
    assert np.all(difference <= allowed), (seed, difference / galerkin.frequencies)
    assert np.all(difference <= 1e-9 * galerkin.frequencies)


@pytest.mark.parametrize("seed", [1, 8])
def test_the_two_methods_give_the_same_twist_and_axial_shapes(seed):
    """Φ̂ and Û of the normalised modes (εn = 1 with J Φ² and M U² in the kinetic energy) from the
    Galerkin fields and from the transfer method's states: the same to 1e-8 of the largest field."""
    beam, ends = random_blade(seed)
    x = np.linspace(0.0, 1.0, 17)
    galerkin = natural_frequencies(beam, ends, 6)
    transfer = natural_frequencies(beam, ends, 6, method="transfer")
    g, t = galerkin.shapes(x), transfer.shapes(x)
    (g_phi, g_u), (t_phi, t_u) = galerkin.extension(x), transfer.extension(x)
    assert np.max(np.abs(t_phi)) > 0.1  # the transfer modes twist (they once gave zeros)
    for n in range(6):
        sign = math.copysign(1.0, float(g.W[n] @ t.W[n] + g.V[n] @ t.V[n] + g_phi[n] @ t_phi[n]))
        scale = max(np.max(np.abs(f[n])) for f in (g.W, g.V, g_phi, g_u))
        for a, b in ((g_phi, t_phi), (g_u, t_u), (g.W, t.W), (g.V, t.V)):
            assert np.max(np.abs(a[n] - sign * b[n])) < 1e-8 * scale, (seed, n)


def test_the_flap_and_edge_shares_of_a_coupled_mode_split_its_bending_energy():
    """field_shares: flap + edge is the bending share, and each is its part of the bending
    energy (the flap fraction was taken of the whole kinetic energy, then scaled by the bending
    share again: a twisting mode's edge share came out as the bending share itself)."""
    from pretwist import Beam, CoupledSection, Ends
    from pretwist.solvers.identification import field_shares

    beam = Beam.principal(B1=1.0, B2=5.0, twist="0.6*xi").with_coupling(
        CoupledSection.of(torsion=0.15, flap_inertia=0.01, edge_inertia=0.02, cg_offset=0.03)
    )
    modes = natural_frequencies(beam, Ends.from_restraints(left="clamped", right="free"), 6)
    shares = field_shares(modes)
    x = np.linspace(0.0, 1.0, 2001)
    s = modes.shapes(x)
    theta = 0.6 * x
    flap, edge = s.W * np.cos(theta) - s.V * np.sin(theta), s.W * np.sin(theta) + s.V * np.cos(theta)
    ratio = np.trapezoid(flap**2, x, axis=1) / np.trapezoid(flap**2 + edge**2, x, axis=1)
    np.testing.assert_allclose(shares[:, 0] / (shares[:, 0] + shares[:, 1]), ratio, rtol=1e-5)
