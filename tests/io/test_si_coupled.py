"""SI problem files for blades that twist and stretch: GJ, EA, the mass inertias and the offsets,
against the closed forms of a uniform clamped–free blade in Hz."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from conftest import assert_cli_rejects
from pretwist.cli import main

LENGTH, EI1, EI2, MASS, GJ, EA, IF, IE = 7.3, 2.3e6, 9.1e6, 41.0, 3.7e5, 5.3e8, 1.2, 2.5

BLADE = f"""
[beam]
units = "SI"
length = {LENGTH}
EI1 = {EI1}
EI2 = {EI2}
mass = {MASS}
GJ = {GJ}
EA = {EA}
flap_inertia = {IF}
edge_inertia = {IE}
[ends]
left = "clamped"
right = "free"
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "blade.toml"
    path.write_text(text)
    return path


def test_a_uniform_si_blade_twists_stretches_and_bends_at_its_closed_forms(tmp_path, capsys):
    assert main(["modes", str(write(tmp_path, BLADE)), "--count", "10", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    hz, labels = np.array(data["frequencies_hz"]), data["labels"]
    torsion = [(2 * n - 1) / (4 * LENGTH) * math.sqrt(GJ / (IF + IE)) for n in (1, 2, 3)]
    flap = [b**2 / (2 * math.pi * LENGTH**2) * math.sqrt(EI1 / MASS) for b in (1.8751040687, 4.6940911330)]
    edge = [b**2 / (2 * math.pi * LENGTH**2) * math.sqrt(EI2 / MASS) for b in (1.8751040687, 4.6940911330)]
    for family, exact in (("torsion", torsion), ("flap", flap), ("edge", edge)):
        got = [hz[k] for k, label in enumerate(labels) if label.startswith(family)][: len(exact)]
        np.testing.assert_allclose(got, exact, rtol=1e-9)  # the betas above to 11 digits
    assert "elastodyn" not in data  # no ElastoDyn polynomials for a blade that twists
    np.testing.assert_allclose(np.sum([data["energy_shares"][f] for f in data["energy_shares"]], axis=0), 1.0)


def test_the_axial_mode_of_a_softer_bar(tmp_path, capsys):
    soft = BLADE.replace(f"EA = {EA}", "EA = 2.0e6")
    assert main(["modes", str(write(tmp_path, soft)), "--count", "6", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    axial = [hz for hz, label in zip(data["frequencies_hz"], data["labels"], strict=True) if label.startswith("axial")]
    assert axial and axial[0] == pytest.approx(1 / (4 * LENGTH) * math.sqrt(2.0e6 / MASS), rel=1e-10)


@pytest.mark.parametrize(
    "change, field",
    [
        (("flap_inertia = 1.2\n", ""), "beam.flap_inertia"),
        ((f"GJ = {GJ}", "GJ = -3.7e5"), "beam.GJ"),
        (("mass = 41.0", "mass = 41.0\ncg_offset = 9.0"), "beam.cg_offset"),
    ],
)
def test_a_bad_coupled_law_is_refused_by_its_si_name(tmp_path, change, field):
    assert_cli_rejects(["modes", str(write(tmp_path, BLADE.replace(*change)))], field)


def test_a_response_of_a_blade_that_twists_gives_its_twist(tmp_path, capsys):
    """A flap load on the SI blade: the response runs and reports the twist beside W and V (its
    values are checked against an independent FE in tests/responses/test_coupled_responses.py)."""
    text = BLADE + '[excitation]\nP = "100*sin(t)"\n'
    assert main(["response", str(write(tmp_path, text)), "--tau", "0:1:0.5"]) == 0
    out = capsys.readouterr().out
    assert "Phi" in out and "rad" in out


def test_tip_springs_and_a_tip_body_on_the_twist_and_the_stretch_at_their_closed_forms(tmp_path, capsys):
    """A uniform bar clamped at the root with, at the tip, a torsion spring k_t [N m/rad], an axial
    spring k_a [N/m] and a body of mass m and polar inertia J: the twist's frequencies solve
    GJ β cos βL = (ω² J − k_t) sin βL with ω = β √(GJ/(I_f + I_e)), the stretch's
    EA β cos βL = (ω² m − k_a) sin βL with ω = β √(EA/mass); ``[ends] torsion = [inf, k_t]``,
    ``[ends.tip] axial = k_a`` and ``[[ends.mass]] inertia_torsion = J`` in SI."""
    from scipy.optimize import brentq

    k_t, k_a, body, polar = 4.0e4, 3.0e7, 15.0, 2.0
    text = BLADE.replace(f"EA = {EA}", "EA = 2.0e7") + (
        f"torsion = [inf, {k_t}]\n[ends.tip]\naxial = {k_a}\n"
        f'[[ends.mass]]\nat = "tip"\nmass = {body}\ninertia_torsion = {polar}\n'
    )
    assert main(["modes", str(write(tmp_path, text)), "--count", "12", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)

    def first(rigidity: float, inertia: float, spring: float, tip: float) -> float:
        def equation(b: float) -> float:
            omega2 = b**2 * rigidity / inertia
            return rigidity * b * math.cos(b * LENGTH) - (omega2 * tip - spring) * math.sin(b * LENGTH)

        beta = brentq(equation, 1e-9, math.pi / LENGTH, xtol=1e-15, rtol=1e-15)  # f > 0 near 0, f < 0 at π/L
        return beta * math.sqrt(rigidity / inertia) / (2 * math.pi)

    exact = {"torsion 1": first(GJ, IF + IE, k_t, polar), "axial 1": first(2.0e7, MASS, k_a, body)}
    for label, hz in exact.items():
        assert label in data["labels"], data["labels"]
        assert data["frequencies_hz"][data["labels"].index(label)] == pytest.approx(hz, rel=1e-9)
