"""The command-line contract of `pretwist shifting` and `pretwist stiffness`."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import assert_cli_rejects
from pretwist import Beam, Ends, shifting_functions, stiffness_matrix
from pretwist.cli import main
from pretwist.io.paper import fig2_beam_toml, fig2_blade

FIG2 = (
    fig2_beam_toml()
    + """
[ends]
beta = [inf, inf, inf, inf, 0, 0, 0, 0]
"""
)


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def fig2_file(tmp_path: Path) -> Path:
    path = tmp_path / "fig2.toml"
    path.write_text(FIG2)
    return path


def test_shifting_json_contract(capsys, fig2_file):
    code, out, err = run(capsys, "shifting", fig2_file, "--xi", "0,0.5,1", "--json")
    assert code == 0 and err == ""
    data = json.loads(out)
    assert set(data) == {"xi", "g", "gbar"}
    assert data["xi"] == [0.0, 0.5, 1.0]
    assert np.shape(data["g"]) == (8, 3) and np.shape(data["gbar"]) == (8, 3)
    beam = fig2_blade()
    sf = shifting_functions(beam, Ends.from_restraints(left="clamped", right="free"))
    np.testing.assert_allclose(data["g"], sf.g(np.array([0, 0.5, 1.0])), rtol=1e-15)


def test_shifting_accepts_ranges_and_presets(capsys, tmp_path):
    path = tmp_path / "p.toml"
    path.write_text('[beam]\nByy = 2\nBzz = 3\n[ends]\nleft = "clamped"\nright = { z = "hinged", y = "free" }\n')
    code, out, _ = run(capsys, "shifting", path, "--xi", "0:1:0.25", "--json")
    assert code == 0
    data = json.loads(out)
    assert data["xi"] == [0.0, 0.25, 0.5, 0.75, 1.0]
    np.testing.assert_allclose(data["g"][5], [1.5 * x**2 - 0.5 * x**3 for x in data["xi"]], atol=1e-15)


def test_stiffness_json_contract_ignores_ends(capsys, tmp_path):
    path = tmp_path / "k.toml"
    path.write_text('[beam]\nByy = 1\nBzz = 1\n[ends]\nbeta = "this is ignored"\n')
    code, out, err = run(capsys, "stiffness", path, "--json")
    assert code == 0, err
    data = json.loads(out)
    assert set(data) == {"matrix", "symmetric", "dofs"}
    assert data["dofs"] == ["W(0)", "W'(0)", "W(1)", "W'(1)", "V(0)", "V'(0)", "V(1)", "V'(1)"]
    np.testing.assert_allclose(
        np.array(data["symmetric"])[:4, :4],
        [[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]],
        rtol=1e-13,
    )
    np.testing.assert_allclose(data["matrix"], stiffness_matrix(Beam.uniform()).paper, rtol=1e-15)


def test_readable_tables(capsys, fig2_file):
    code, out, _ = run(capsys, "shifting", fig2_file, "--xi", "0,1")
    assert code == 0 and "gbar8" in out and "condition number" in out
    code, out, _ = run(capsys, "stiffness", fig2_file)
    assert code == 0 and "symmetric" in out and "-Qz(0)" in out


BAD = [
    ('[beam]\nB1 = 1\nB2 = 1\nM = "1 - 2*xi"\n[ends]\nleft="clamped"\nright="free"\n', "beam.M"),
    ('[beam]\nByy = "xi - 0.5"\nBzz = 1\n[ends]\nleft="clamped"\nright="free"\n', "beam.Byy"),
    ('[beam]\nByy = 1\nBzz = 0\n[ends]\nleft="clamped"\nright="free"\n', "beam.Bzz"),
    ('[beam]\nByy = 1\nBzz = 1\nByz = 1\n[ends]\nleft="clamped"\nright="free"\n', "beam.Byz"),
    ('[beam]\nByy = "1/xi"\nBzz = 1\n[ends]\nleft="clamped"\nright="free"\n', "beam.Byy"),
    (
        '[beam]\nB1 = "__import__(\'os\').system(\'touch PWNED\')"\nB2 = 1\n[ends]\nleft="clamped"\nright="free"\n',
        "beam.B1",
    ),
    ('[beam]\nB1 = "xi.__class__"\nB2 = 1\n[ends]\nleft="clamped"\nright="free"\n', "beam.B1"),
    ('[beam]\nB1 = 1\nB2 = 1\ntwsit = "xi"\n[ends]\nleft="clamped"\nright="free"\n', "beam.twsit"),
    ("[beem]\nB1 = 1\n", "beem"),
    ('[beam]\nB1 = 1\nB2 = 1\n[ends]\nleft="clamped"\nrigth="free"\n', "ends.rigth"),
    ('[beam]\nB1 = 1\nB2 = 1\n[ends]\nleft="welded"\nright="free"\n', "ends.left"),
    ("[beam]\nB1 = 1\nB2 = 1\n[ends]\nbeta=[1,1,1,1,1,1,1]\n", "ends.beta"),
    ("[beam]\nB1 = 1\nB2 = 1\n[ends]\nbeta=[1,1,1,1,1,1,1,-3]\n", "ends.beta[8]"),
    ("[beam]\nB1 = 1\nB2 = 1\n[ends]\nbeta=[1,1,1,1,1,1,1,nan]\n", "ends.beta[8]"),
    ('[beam]\nB1 = 1\nB2 = 1\nByy = 1\n[ends]\nleft="clamped"\nright="free"\n', "beam"),
    (
        '[beam]\nB1 = 1\nB2 = { xi = [0, 0.5], value = [1, 2] }\n[ends]\nleft="clamped"\nright="free"\n',
        "beam.B2",
    ),
    ('[beam]\nB1 = 1\nB2 = 1\n[ends]\nleft="free"\nright="free"\n', "statically singular"),
    ('[beam]\nB1 = 1\nB2 = 1\n[ends]\nleft="hinged"\nright="free"\n', "statically singular"),
    ("this is [not toml", "valid TOML"),
]


@pytest.mark.parametrize("text, field", BAD)
def test_bad_input_is_one_error_line_and_status_2(tmp_path, text, field):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    assert_cli_rejects(["shifting", str(path), "--json"], field, cwd=tmp_path)
    assert not (tmp_path / "PWNED").exists()


@pytest.mark.parametrize(
    "args, field",
    [
        (["--xi", "0,1.5"], "--xi"),
        (["--xi", ""], "--xi"),
        (["--xi", "a,b"], "--xi"),
        (["--xi", "1:0:0.1"], "--xi"),
        (["--xi", "0:1:0"], "--xi"),
        (["--xi", "-0.1"], "--xi"),
        (["--bogus"], "unrecognized"),
    ],
)
def test_bad_arguments(capsys, fig2_file, args, field):
    with pytest.raises(SystemExit) as info:
        code = main(["shifting", str(fig2_file), *args])
        raise SystemExit(code)
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error:") and field in err[0]


def test_missing_file(capsys, tmp_path):
    code, _, err = run(capsys, "stiffness", tmp_path / "nope.toml")
    assert code == 2 and err.startswith("error: problem =") and "no such file" in err


def test_installed_entry_point_runs(fig2_file):
    proc = subprocess.run(
        [str(Path(sys.executable).parent / "pretwist"), "stiffness", str(fig2_file), "--json"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0
    assert math.isfinite(json.loads(proc.stdout)["matrix"][0][0])
