"""The command-line contract of `pretwist response`."""

import json
from pathlib import Path

import numpy as np
import pytest

from conftest import assert_cli_rejects
from pretwist.cli import main
from pretwist.io.paper import fig2_beam_toml

TABLE1 = """
[beam]
Byy = 1
Bzz = 1
[ends]
left = "clamped"
right = "hinged"
[excitation]
F = { 6 = "0.01*tau**2" }
"""

BLADE = (
    fig2_beam_toml()
    + """
[ends]
left = "clamped"
right = "free"
[excitation]
P = "0"
[[excitation.point]]
at = 0.5
P = "0.003*sin(tau)"
Q = "0"
[initial]
W0 = "0"
V0_rate = "0"
[damping]
zeta = 0.01
"""
)


def write(tmp_path: Path, text: str, name: str = "p.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_response_json_contract(capsys, tmp_path):
    path = write(tmp_path, TABLE1)
    assert main(["response", str(path), "--xi", "0.5,1", "--tau", "0:5:0.01", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) == {"xi", "tau", "W", "V", "damping"} and data["damping"] == 0.0
    assert data["xi"] == [0.5, 1.0] and len(data["tau"]) == 501
    assert data["tau"][0] == 0.0 and data["tau"][-1] == pytest.approx(5.0)
    assert np.shape(data["W"]) == (501, 2) and np.shape(data["V"]) == (501, 2)
    np.testing.assert_allclose(np.array(data["W"])[:, 1], 0.01 * np.array(data["tau"]) ** 2, atol=1e-15)


def test_response_with_point_load_damping_and_initial_table(capsys, tmp_path):
    path = write(tmp_path, BLADE)
    assert main(["response", str(path), "--xi", "1", "--tau", "0,2,4", "--modes", "20", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert np.max(np.abs(data["W"])) > 1e-5 and data["W"][0] == [0.0]


def test_response_csv_and_plot(tmp_path):
    path = write(tmp_path, TABLE1)
    csv_path, png = tmp_path / "out.csv", tmp_path / "r.png"
    args = ["--xi", "0,1", "--tau", "0,1,2", "--csv", str(csv_path), "--plot", str(png)]
    assert main(["response", str(path), *args]) == 0
    rows = csv_path.read_text().strip().splitlines()
    assert rows[0] == "tau,xi,W,V,W_quasi_static,V_quasi_static" and len(rows) == 1 + 3 * 2
    last = [float(v) for v in rows[-1].split(",")]
    assert last[:2] == [2.0, 1.0] and last[2] == pytest.approx(0.04) and last[4] == pytest.approx(0.04)
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_sampled_csv_series_through_the_cli(capsys, tmp_path):
    samples = np.linspace(0, 3, 31)
    (tmp_path / "motion.csv").write_text("tau,value\n" + "\n".join(f"{t},{0.01 * t}" for t in samples))
    text = TABLE1.replace('F = { 6 = "0.01*tau**2" }', 'F = { 6 = { csv = "motion.csv" } }')
    sampled = write(tmp_path, text, "s.toml")
    exact = write(tmp_path, TABLE1.replace('"0.01*tau**2"', '"0.01*tau"'), "e.toml")
    outputs = []
    for path in (sampled, exact):
        assert main(["response", str(path), "--xi", "0.5", "--tau", "0:3:0.5", "--modes", "12", "--json"]) == 0
        outputs.append(json.loads(capsys.readouterr().out)["W"])
    np.testing.assert_allclose(outputs[0], outputs[1], atol=1e-14)


@pytest.mark.parametrize(
    "replace, field",
    [
        ('F = { 9 = "tau" }', "excitation.F"),
        ('F = { 0 = "tau" }', "excitation.F"),
        ('Fstar = { 6 = "tau" }', "excitation.Fstar.6"),
        ('F = { 6 = "sin(t)" }', "excitation.F.6"),
        ("F = { 6 = \"__import__('os')\" }", "excitation.F.6"),
        ("F = { 6 = { tau = [0, 2, 1], value = [0, 1, 2] } }", "excitation.F.6"),
        ("F = { 6 = { tau = [0, 1, 2], value = [0, nan, 2] } }", "excitation.F.6"),
        ('F = { 6 = { csv = "missing.csv" } }', "excitation.F.6"),
        ('F = { 6 = "tau" }\nG = 1', "excitation.G"),
    ],
)
def test_bad_excitations(tmp_path, replace, field):
    path = write(tmp_path, TABLE1.replace('F = { 6 = "0.01*tau**2" }', replace))
    assert_cli_rejects(["response", str(path), "--json"], field)


def test_bad_csv_series(tmp_path):
    (tmp_path / "bad.csv").write_text("tau,value\n0,0\n1,nan\n2,1\n")
    (tmp_path / "back.csv").write_text("0,0\n2,1\n1,2\n")
    for name in ("bad.csv", "back.csv"):
        path = write(tmp_path, TABLE1.replace('"0.01*tau**2"', f'{{ csv = "{name}" }}'))
        assert_cli_rejects(["response", str(path), "--json"], "excitation.F.6")


@pytest.mark.parametrize(
    "args, field",
    [
        (["--tau=-1,2"], "--tau"),  # with '=': as a separate word argparse would refuse it first
        (["--tau", "2,1"], "--tau"),
        (["--tau", ""], "--tau"),
        (["--xi", "2"], "--xi"),
        (["--modes", "0"], "--modes"),
        (["--tolerance", "2"], "--tolerance"),
    ],
)
def test_bad_response_arguments(tmp_path, args, field):
    path = write(tmp_path, TABLE1)
    csv_path = tmp_path / "never.csv"
    assert_cli_rejects(["response", str(path), *args, "--csv", str(csv_path)], field)
    assert not csv_path.exists()


def test_bad_initial_and_damping(tmp_path):
    path = write(tmp_path, TABLE1 + '[initial]\nW0 = "tau"\n')
    assert_cli_rejects(["response", str(path)], "initial.W0")
    path = write(tmp_path, TABLE1 + "[damping]\nzeta = 1.5\n")
    assert_cli_rejects(["response", str(path)], "damping.zeta")
