"""The command-line contracts of `pretwist harmonic` and `pretwist control`."""

import json
from pathlib import Path

import numpy as np
import pytest

from conftest import assert_cli_rejects
from pretwist.cli import main
from pretwist.io.paper import fig2_beam_toml

EXAMPLE3 = (
    fig2_beam_toml()
    + """
[ends]
left = "clamped"
right = "free"
[harmonic]
omega = 1.0
F = { }
Fstar = { }
[[harmonic.point]]
at = 0.5
P = 0.003
Q = 0.0
"""
)


@pytest.fixture
def example3(tmp_path: Path) -> Path:
    path = tmp_path / "e3.toml"
    path.write_text(EXAMPLE3)
    return path


def run_json(capsys, *args):
    assert main([str(a) for a in args]) == 0
    return json.loads(capsys.readouterr().out)


def test_harmonic_json_contract(capsys, example3):
    data = run_json(capsys, "harmonic", example3, "--xi", "0.5,1", "--json")
    assert {"omega", "xi", "W", "V"} <= set(data)
    assert data["omega"] == 1.0 and data["xi"] == [0.5, 1.0] and len(data["W"]) == 2
    modal = run_json(capsys, "harmonic", example3, "--xi", "0.5,1", "--method", "modal", "--json")
    np.testing.assert_allclose(modal["W"], data["W"], rtol=1e-7)


def test_harmonic_modes_and_tolerance_options(capsys, example3):
    fixed = run_json(capsys, "harmonic", example3, "--xi", "1", "--method", "modal", "--modes", "30", "--json")
    auto = run_json(capsys, "harmonic", example3, "--xi", "1", "--method", "modal", "--tolerance", "1e-6", "--json")
    np.testing.assert_allclose(fixed["W"], auto["W"], rtol=1e-4)
    assert fixed["error_estimate"] > 0 and auto["error_estimate"] > 0
    assert_cli_rejects(["harmonic", str(example3), "--modes", "0"], "--modes")
    assert_cli_rejects(["harmonic", str(example3), "--tolerance", "2"], "--tolerance")


def test_band_sweep_and_plot(capsys, example3, tmp_path):
    png = tmp_path / "frf.png"
    data = run_json(capsys, "harmonic", example3, "--xi", "1", "--band", "0.1:2:0.1", "--plot", png, "--json")
    assert np.shape(data["W"]) == (20, 1) and len(data["omega"]) == 20
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_control_json_contract(capsys, example3):
    data = run_json(capsys, "control", example3, "--zero-at", "1.0", "--inputs", "2,4", "--json", "--xi", "0,0.5,1")
    assert {"inputs", "condition_number", "xi", "W", "V"} <= set(data)
    assert set(data["inputs"]) == {"2", "4"}
    assert abs(data["W"][-1]) < 1e-16 and abs(data["V"][-1]) < 1e-16
    two = run_json(capsys, "control", example3, "--zero-at", "0.3,1.0", "--inputs", "1,2,3,4", "--json",
                   "--xi", "0.3,1")  # fmt: skip
    assert set(two["inputs"]) == {"1", "2", "3", "4"} and np.max(np.abs(two["W"])) < 1e-16


def test_control_minimum_norm_is_said(capsys, example3):
    data = run_json(capsys, "control", example3, "--zero-at", "1.0", "--inputs", "1,2,3,4", "--json")
    assert data["kind"] == "minimum-norm" and "minimum-norm" in data["note"]


def test_control_search(capsys, example3):
    data = run_json(capsys, "control", example3, "--zero-at", "1.0", "--search", "--json")
    efforts = [r["effort"] for r in data["ranking"]]
    norms = [float(np.linalg.norm(list(r["inputs"].values()))) for r in data["ranking"]]
    np.testing.assert_allclose(efforts, norms, rtol=1e-14)  # the effort is the reported inputs' norm
    assert norms == sorted(norms) and set(data["ranking"][0]["inputs"]) == {"2", "4"}


@pytest.mark.parametrize(
    "args, field",
    [
        (["--zero-at", "1.5", "--inputs", "2,4"], "--zero-at"),
        (["--zero-at", "-0.1", "--inputs", "2,4"], "--zero-at"),
        (["--zero-at", "0.5,0.5", "--inputs", "1,2,3,4"], "--zero-at"),
        (["--zero-at", "1.0", "--inputs", "2,2"], "inputs"),
        (["--zero-at", "1.0", "--inputs", "2,9"], "inputs"),
        (["--zero-at", "1.0", "--inputs", "a,b"], "--inputs"),
        (["--zero-at", "1.0"], "--inputs"),
    ],
)
def test_bad_control_arguments(example3, args, field):
    assert_cli_rejects(["control", str(example3), *args, "--json"], field)


@pytest.mark.parametrize(
    "replace, field",
    [
        ("omega = 1.0", "omega = -1.0"),
        ("omega = 1.0", 'omega = "fast"'),
        ("F = { }", "F = { 9 = 1.0 }"),
        ("F = { }", "F = { 2 = nan }"),
        ("Fstar = { }", "Fstar = { 2 = 1.0 }"),
        ("at = 0.5", "at = 1.5"),
    ],
)
def test_bad_harmonic_tables(tmp_path, replace, field):
    path = tmp_path / "bad.toml"
    path.write_text(EXAMPLE3.replace(replace, field))
    assert_cli_rejects(["harmonic", str(path), "--json"], "harmonic")


def test_resonance_is_an_error_line(tmp_path, capsys, example3):
    data = run_json(capsys, "modes", example3, "--count", "1", "--json")
    path = tmp_path / "res.toml"
    path.write_text(EXAMPLE3.replace("omega = 1.0", f"omega = {data['frequencies'][0]!r}"))
    assert_cli_rejects(["harmonic", str(path), "--json"], "natural frequency")


def test_damped_harmonic_gives_complex_parts(tmp_path, capsys):
    path = tmp_path / "d.toml"
    path.write_text(EXAMPLE3 + "[damping]\nzeta = 0.02\n")
    data = run_json(capsys, "harmonic", path, "--xi", "1", "--json")
    assert data["method"] == "modal" and "W_cos" in data


def test_modal_commands_take_the_eigen_solver_options(capsys, example3):
    """harmonic --eigensolver/--mode-tolerance: the same 20-mode series from the transfer method's
    modes; control --method modal --modes: the inputs of the exact (direct) control."""
    galerkin = run_json(capsys, "harmonic", example3, "--xi", "0.5,1", "--method", "modal", "--modes", "20", "--json")
    transfer = run_json(
        capsys, "harmonic", example3, "--xi", "0.5,1", "--method", "modal", "--modes", "20",
        "--eigensolver", "transfer", "--mode-tolerance", "1e-8", "--json",
    )  # fmt: skip
    np.testing.assert_allclose(transfer["W"], galerkin["W"], rtol=1e-7)  # the same series, other modes
    exact = run_json(capsys, "control", example3, "--zero-at", "1", "--inputs", "2,4", "--xi", "1", "--json")
    modal = run_json(
        capsys, "control", example3, "--zero-at", "1", "--inputs", "2,4", "--xi", "1", "--method", "modal",
        "--modes", "40", "--json",
    )  # fmt: skip
    for i in ("2", "4"):
        assert abs(modal["inputs"][i] - exact["inputs"][i]) <= 1e-6 * abs(exact["inputs"][i])
    assert_cli_rejects(["harmonic", str(example3), "--mode-tolerance", "0"], "--mode-tolerance")
    assert_cli_rejects(["control", str(example3), "--zero-at", "1", "--inputs", "2,4", "--modes", "x"], "--modes")
