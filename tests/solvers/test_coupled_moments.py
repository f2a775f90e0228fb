"""A coupled beam's mode-shape moments and shears are its end forces: the Galerkin modes'
(from the curvatures, the axial strain at the tension centre and the cg's centrifugal terms)
equal the transfer method's, which are rows of its 12-state solution (Mw, Sw, Mv, Sv)."""

import math

import numpy as np
import pytest

from pretwist import Beam, CoupledSection, Ends, natural_frequencies

X = np.linspace(0.0, 1.0, 23)


def _blade(rotating: bool) -> Beam:
    beam = Beam.principal(B1="1.4*(1 - 0.5*xi)", B2="9.0*(1 - 0.5*xi)", twist="0.9*xi", M="1 - 0.4*xi")
    section = CoupledSection.of(
        torsion="0.6*(1 - 0.5*xi)", axial="400*(1 - 0.3*xi)", flap_inertia=4e-4, edge_inertia=3e-3,
        cg_offset="0.03*(1 - xi/2)", tension_offset="0.025",
    )  # fmt: skip
    beam = beam.with_coupling(section)
    return beam.rotating(3.0, hub_radius=0.15) if rotating else beam


@pytest.mark.parametrize("rotating", [False, True])
def test_galerkin_moments_and_shears_are_the_transfer_states(rotating: bool) -> None:
    """With a tension-centre offset (Mw = Byy W'' + Byz V'' − e_t s N, N = A (U' − e_t κ)) and,
    rotating, the cg's centrifugal terms (Sw = Mw' − T W' − gw Φ): the two methods' fields agree
    to 5e-9 of their largest value (the moments are second derivatives of the Galerkin fields)."""
    beam, ends = _blade(rotating), Ends.from_restraints(left="clamped", right="free")
    galerkin = natural_frequencies(beam, ends, 6)
    transfer = natural_frequencies(beam, ends, 6, method="transfer")
    np.testing.assert_allclose(galerkin.frequencies, transfer.frequencies, rtol=1e-9)
    g, t = galerkin.shapes(X), transfer.shapes(X)
    for n in range(6):
        sign = math.copysign(1.0, float(np.dot(g.W[n], t.W[n]) + np.dot(g.V[n], t.V[n])))
        for name in ("moment_W", "moment_V", "shear_W", "shear_V"):
            a, b = getattr(g, name)[n], sign * getattr(t, name)[n]
            scale = max(np.max(np.abs(getattr(g, f)[n])) for f in ("moment_W", "moment_V", "shear_W", "shear_V"))
            # the transfer states' round-off (measured 5.9e-10; 4.7e-6 without the coupled terms)
            assert np.max(np.abs(a - b)) < 5e-9 * scale, (n, name, np.max(np.abs(a - b)) / scale)
    # the free tip carries no moment and no shear
    tip = galerkin.shapes(np.array([1.0]))
    for name in ("moment_W", "moment_V", "shear_W", "shear_V"):
        assert np.max(np.abs(getattr(tip, name))) < 1e-9 * np.max(np.abs(g.moment_W))  # measured 4.4e-11
