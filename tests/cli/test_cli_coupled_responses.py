"""The CLI's responses of an SI blade that twists and stretches (GJ, EA, the mass inertias, the cg
and tension-centre offsets): ``harmonic``, ``harmonic --band`` and ``response`` accept it and
print the twist Phi (radians) and the axial U (metres) beside W and V.

The numbers are checked against the independent FE model of tests/reference/coupled_fe.py, built
from the dimensionless laws of the loaded problem (GJ/EI_ref, EA L²/EI_ref, ... read as values,
the only thing taken from pretwist) and converted back to metres here.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from pretwist.cli import main
from pretwist.io.problem_file import load_problem
from reference.coupled_fe import CoupledFE, CoupledSectionLaws, Restraints, converged

LENGTH, EI1, EI2, MASS, GJ, EA, IF, IE, CG, TC = 7.3, 2.3e6, 9.1e6, 41.0, 3.7e5, 5.3e8, 1.2, 2.5, 0.09, 0.04
TIP_FORCE, HZ = 250.0, 2.0

BLADE = f"""
[beam]
units = "SI"
length = {LENGTH}
EI1 = {EI1}
EI2 = {EI2}
mass = {MASS}
twist_deg = "12*x/{LENGTH}"
GJ = {GJ}
EA = {EA}
flap_inertia = {IF}
edge_inertia = {IE}
cg_offset = {CG}
tension_offset = {TC}
[ends]
left = "clamped"
right = "free"
"""
HARMONIC = BLADE + f"""
[harmonic]
frequency_hz = {HZ}
[[harmonic.point]]
at = {LENGTH}
P = {TIP_FORCE}
"""
STATIONS = np.array([0.5, 1.0])  # of the span


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "blade.toml"
    path.write_text(text)
    return path


def fe_reference(path: Path, omega: float) -> tuple[dict[str, np.ndarray], float]:
    """The FE model's dimensionless W, V, Φ, U at :data:`STATIONS` under the unit-scaled tip force."""
    problem = load_problem(str(path))
    beam, scaling = problem.beam, problem.scaling
    assert beam.coupled is not None and beam.B1 is not None and beam.B2 is not None and beam.twist is not None
    section = beam.coupled

    def value(law: object) -> object:
        return lambda x: np.asarray(law(np.asarray(x, dtype=float)), dtype=x.dtype)  # type: ignore[operator]

    laws = CoupledSectionLaws(
        B1=value(beam.B1), B2=value(beam.B2), twist=value(beam.twist), M=value(beam.M), G=value(section.torsion),
        A=value(section.axial), flap_inertia=value(section.flap_inertia), edge_inertia=value(section.edge_inertia),
        cg_offset=value(section.cg_offset), tension_offset=value(section.tension_offset),
    )  # type: ignore[arg-type]  # fmt: skip
    force = problem.harmonic.points[0].P  # the tip force in the beam's units

    def solve(elements: int) -> dict[str, np.ndarray]:
        fe = CoupledFE(laws, Restraints(beta=(math.inf,) * 4 + (0.0,) * 4, torsion=(math.inf, 0.0),
                                         axial=(math.inf, 0.0)), elements)  # fmt: skip
        f, values = fe.load_vector(Fstar={6: force})
        return fe.fields_at_nodes(fe.harmonic(omega, f, values), STATIONS)

    assert scaling is not None
    return converged(solve, (20, 40, 80, 160))


def test_harmonic_of_a_coupled_si_blade_prints_its_twist_and_axial_motion(tmp_path, capsys) -> None:
    """``harmonic --json``: W, V, U in metres and Phi in radians, the FE model's to 1e-9 of the peak;
    the text table has the columns Phi (rad) and U (m)."""
    path = write(tmp_path, HARMONIC)
    assert main(["harmonic", str(path), "--xi", "0.5,1", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    scaling = load_problem(str(path)).scaling
    assert scaling is not None
    reference, bound = fe_reference(path, float(scaling.frequency(np.array([HZ]))[0]))
    metres = {"W": LENGTH, "V": LENGTH, "U": LENGTH, "Phi": 1.0}
    peak = max(float(np.max(np.abs(reference[k]) * metres[k])) for k in reference)
    for key in ("W", "V", "Phi", "U"):
        allowed = 1e-9 * peak + 2 * bound * LENGTH
        np.testing.assert_allclose(data[key], reference[key] * metres[key], rtol=0, atol=allowed)
    assert abs(data["Phi"][1]) > 1e-3 * peak  # the cg offset twists the blade
    assert data["units"] == "SI (m, rad)" and data["x"] == [3.65, 7.3]
    assert main(["harmonic", str(path), "--xi", "1"]) == 0
    header = capsys.readouterr().out.splitlines()[2].split()
    assert header == ["x", "(m)", "W", "(m)", "V", "(m)", "Phi", "(rad)", "U", "(m)"]


def test_a_band_of_a_coupled_si_blade_has_phi_and_u(tmp_path, capsys) -> None:
    """``harmonic --band --json``: Phi and U (n_omega, n_xi) beside W and V; at the problem's
    frequency they equal the single-frequency command's within the modal estimate."""
    path = write(tmp_path, HARMONIC)
    assert main(["harmonic", str(path), "--xi", "1", "--band", f"1.0,{HZ}", "--json", "--tolerance", "1e-7"]) == 0
    band = json.loads(capsys.readouterr().out)
    assert main(["harmonic", str(path), "--xi", "1", "--json"]) == 0
    single = json.loads(capsys.readouterr().out)
    assert np.array(band["Phi"]).shape == np.array(band["U"]).shape == (2, 1)
    for key in ("W", "V", "Phi", "U"):
        assert band[key][1][0] == pytest.approx(single[key][0], rel=1e-6)
    assert band["units"] == "SI (Hz, m, rad)"
    assert main(["harmonic", str(path), "--xi", "1", "--band", f"1.0,{HZ}", "--tolerance", "1e-7"]) == 0
    assert "|Phi| (rad)" in capsys.readouterr().out


def test_response_of_a_coupled_si_blade_prints_phi_and_u(tmp_path, capsys) -> None:
    """``response``: a tip force 250 (1 − cos 2πt) N from rest; JSON, text and CSV carry Phi (rad)
    and U (m), the library's transient (checked against the FE model in
    tests/responses/test_coupled_responses.py) in the problem's units."""
    text = BLADE + f'[excitation]\nFstar = {{ 6 = "{TIP_FORCE}*(1 - cos(2*pi*t))" }}\n'
    path = write(tmp_path, text)
    csv_path = tmp_path / "r.csv"
    seconds = np.array([0.0, 0.25, 0.5])
    args = ["response", str(path), "--xi", "1", "--tau", "0:0.5:0.25", "--tolerance", "1e-6"]
    assert main([*args, "--json", "--csv", str(csv_path)]) == 0
    data = json.loads(capsys.readouterr().out)
    problem = load_problem(str(path))
    assert problem.scaling is not None
    tau = problem.scaling.tau(seconds)
    r = problem.transient_problem(tuple(tau.tolist()), tolerance=1e-6).solve()
    phi, u = r.extension([1.0])
    np.testing.assert_allclose(data["Phi"], phi, rtol=1e-13, atol=0)
    np.testing.assert_allclose(data["U"], u * LENGTH, rtol=1e-13, atol=0)
    np.testing.assert_allclose(data["W"], r.displacements([1.0])[0] * LENGTH, rtol=1e-13, atol=0)
    assert data["units"] == "SI (s, m, rad)" and data["Phi"][0] == [0.0]
    assert abs(data["Phi"][2][0]) > 1e-3 * abs(data["W"][2][0]) / LENGTH  # the cg offset twists the blade
    with csv_path.open() as f:
        rows = list(csv.DictReader(f))
    assert {"Phi", "U"} <= set(rows[0]) and float(rows[2]["U"]) == pytest.approx(data["U"][2][0], rel=1e-12)
    assert main(args) == 0
    assert "Phi (rad)" in capsys.readouterr().out
