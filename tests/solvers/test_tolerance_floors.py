"""A tolerance the arithmetic cannot meet is refused at once, naming the floor (issue 21, item 8).

``response --tolerance 1e-16`` ran for more than 15 minutes and grew past 3 GiB; every solver
now states its smallest reachable relative tolerance and refuses anything below it.
"""

from __future__ import annotations

import pytest

from conftest import assert_cli_rejects
from pretwist import Beam, Ends, InvalidInputError, natural_frequencies
from pretwist.model.excitation import Excitation, HarmonicLoads
from pretwist.responses.harmonic import harmonic_response
from pretwist.responses.transient import transient_response

CANTILEVER = Ends.from_restraints(left="clamped", right="free")
PROBLEM = """[beam]
B1 = 1.3
B2 = 3.1
twist = "0.5*xi"
[ends]
left = "clamped"
right = "free"
[excitation]
F = { 2 = "0.01*(1 - cos(tau))" }
[harmonic]
omega = 2.0
P = 1.0
"""


@pytest.mark.parametrize(
    ("call", "floor"),
    [
        (lambda t: natural_frequencies(Beam.uniform(), CANTILEVER, 2, tolerance=t), "1e-13"),
        (lambda t: natural_frequencies(Beam.uniform(), CANTILEVER, 2, method="transfer", tolerance=t), "1e-11"),
        (lambda t: harmonic_response(Beam.uniform(), CANTILEVER, 2.0, HarmonicLoads.of(P=1.0), tolerance=t), "1e-12"),
        (lambda t: harmonic_response(Beam.uniform(), CANTILEVER, 2.0, HarmonicLoads.of(P=1.0), method="modal",
                                     tolerance=t), "1e-10"),  # fmt: skip
        (lambda t: transient_response(Beam.uniform(), CANTILEVER, Excitation.of(F={2: "0.01*tau**2"}), [1.0],
                                      tolerance=t), "1e-10"),  # fmt: skip
    ],
    ids=["galerkin", "transfer", "direct", "modal", "transient"],
)
def test_each_solver_refuses_a_tolerance_below_its_floor(call, floor) -> None:
    with pytest.raises(InvalidInputError, match=f"from {floor} to below 1"):
        call(1e-16)
    call(float(floor))  # the floor itself is met


@pytest.mark.parametrize(
    ("args", "field"),
    [
        (["modes", "--tolerance", "1e-16"], "--tolerance"),
        (["response", "--tolerance", "1e-16", "--xi", "1", "--tau", "0,1"], "--tolerance"),
        (["response", "--mode-tolerance", "1e-15", "--xi", "1", "--tau", "0,1"], "--mode-tolerance"),
        (["harmonic", "--tolerance", "1e-13", "--xi", "1"], "--tolerance"),
        (["harmonic", "--tolerance", "1e-11", "--method", "modal", "--xi", "1"], "--tolerance"),
    ],
)
def test_the_cli_refuses_at_once_naming_the_option_and_the_floor(tmp_path, args, field) -> None:
    path = tmp_path / "p.toml"
    path.write_text(PROBLEM)
    assert_cli_rejects([args[0], str(path), *args[1:]], field)
