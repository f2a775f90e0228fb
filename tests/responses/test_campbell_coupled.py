"""A Campbell diagram of a coupled blade (torsion, extension, offsets): every speed equals a
converged solve at that speed, and its columns are labelled by their energy shares."""

import numpy as np

from pretwist import Beam, CoupledSection, Ends, campbell_diagram, natural_frequencies
from pretwist.solvers.identification import family_labels, field_shares


def test_a_coupled_blade_s_diagram_is_its_solves_at_every_speed():
    section = CoupledSection.of(
        torsion=0.05, axial=3e4, flap_inertia=2e-4, edge_inertia=6e-4, cg_offset=0.03, tension_offset=0.01
    )
    blade = Beam.principal(B1="1 - 0.4*xi", B2="30*(1 - 0.4*xi)", twist="0.8*xi", M="1 - 0.3*xi").with_coupling(section)
    cantilever = Ends.from_restraints(left="clamped", right="free")
    speeds = np.linspace(0.0, 6.0, 4)
    diagram = campbell_diagram(blade, cantilever, speeds, 5)
    for k, speed in enumerate(speeds):
        solved = natural_frequencies(blade.rotating(float(speed)), cantilever, 5).frequencies
        np.testing.assert_allclose(np.sort(diagram.frequencies[k]), solved, rtol=1e-12)
    at_rest = natural_frequencies(blade, cantilever, 5)
    assert diagram.labels == tuple(family_labels(field_shares(at_rest)))
    assert any(label.startswith("torsion") for label in diagram.labels)


def test_a_coupled_diagram_reports_the_flap_share_the_modes_command_does():
    """Campbell's flap_fraction of a coupled blade is the flap share of the whole kinetic energy
    (field_shares), as `modes --json` reports it: a torsion mode's is small, not 1."""
    import numpy as np

    from pretwist import Beam, CoupledSection, Ends, natural_frequencies
    from pretwist.responses.campbell import campbell_diagram
    from pretwist.solvers.identification import field_shares

    beam = Beam.principal(B1=1.0, B2=5.0, twist="0.5*xi").with_coupling(
        CoupledSection.of(torsion=0.2, flap_inertia=0.01, edge_inertia=0.02, cg_offset=0.02)
    )
    ends = Ends.from_restraints(left="clamped", right="free")
    diagram = campbell_diagram(beam.rotating(0.0), ends, np.array([0.0, 2.0]), 4)
    shares = field_shares(natural_frequencies(beam, ends, 4))
    np.testing.assert_allclose(diagram.flap_fraction[0], shares[:, 0], rtol=1e-9, atol=1e-12)
    assert diagram.labels[1] == "torsion 1" and diagram.flap_fraction[0, 1] < 0.5
