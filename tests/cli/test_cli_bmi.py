"""`pretwist modes --bmi` and `pretwist campbell --bmi`: a BModes blade deck on the command line.

Every mistake in a deck is one ``error:`` line naming the file and the line (exit 2); a tower deck
is refused; the options that a deck sets itself, and the other sources, are refused beside it.
The end-to-end runs check the JSON's structure once the coupled solve works, and skip (saying so)
while natural_frequencies still refuses a coupled beam."""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import assert_cli_rejects
from pretwist.cli import main

DATA = Path(__file__).resolve().parents[1] / "data" / "bmodes" / "certtest"
TEST01 = DATA / "Test01_nonunif_blade.bmi"
TEST02 = DATA / "Test02_blade_with_tip_mass.bmi"
TEST03 = DATA / "Test03_tower.bmi"
SECTIONS = "blade_sec_props.dat"
#: Test01's flexible length radius - hub_rad, m
LENGTH = 35.0 - 1.75
#: BModes's first frequency of Test01 (Test01_nonunif_blade.out, its 12-element mesh), Hz
BMODES_FIRST_HZ = 0.17517e01



def _rejects(args: list[str], *needles: str) -> str:
    """``pretwist ARGS`` in a fresh process: status 2, nothing on stdout, one ``error:`` line on
    stderr holding every needle, no traceback; the line."""
    proc = subprocess.run([sys.executable, "-m", "pretwist.cli", *args], capture_output=True, text=True)
    assert proc.returncode == 2, proc.stderr
    assert proc.stdout == "" and "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:"), proc.stderr
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])
    return lines[0]


def _damaged(tmp_path: Path) -> tuple[Path, Path]:
    """Copies of Test01 and its section file in tmp_path, to be damaged: (deck, section file as the
    reader names it, resolved)."""
    shutil.copy(TEST01, tmp_path / TEST01.name)
    shutil.copy(DATA / SECTIONS, tmp_path / SECTIONS)
    return tmp_path / TEST01.name, (tmp_path / SECTIONS).resolve()


def _replace(path: Path, line: int, old: str, new: str) -> None:
    lines = path.read_text(encoding="utf-8").split("\n")
    assert old in lines[line - 1], (old, lines[line - 1])
    lines[line - 1] = lines[line - 1].replace(old, new, 1)
    path.write_text("\n".join(lines), encoding="utf-8")


# --- mistakes in a deck: the file and the line ---------------------------------------------------------


def test_a_truncated_deck(tmp_path: Path) -> None:
    bmi, _ = _damaged(tmp_path)
    bmi.write_text("\n".join(bmi.read_text(encoding="utf-8").split("\n")[:30]) + "\n", encoding="utf-8")
    _rejects(["modes", "--bmi", str(bmi)], f"{bmi}:30", "end of file", "sec_props_file")


def test_a_section_row_of_12_columns(tmp_path: Path) -> None:
    bmi, section = _damaged(tmp_path)
    _replace(section, 8, "-0.005    0.0", "-0.005")  # the row of sec_loc 0.05263 loses tc_offst
    _rejects(["modes", "--bmi", str(bmi)], f"{section}:8", "= 12", "tc_offst")


def test_span_stations_that_do_not_increase(tmp_path: Path) -> None:
    bmi, section = _damaged(tmp_path)
    _replace(section, 8, "0.05263", "0.01000")  # below the 0.02105 of the row above
    _rejects(["modes", "--bmi", str(bmi)], f"{section}:8", "= 0.01", "sec_loc", "increase")


def test_a_negative_torsion_stiffness(tmp_path: Path) -> None:
    bmi, section = _damaged(tmp_path)
    _replace(section, 8, " 343.81E+06", "-343.81E+06")
    _rejects(["campbell", "--bmi", str(bmi)], f"{section}:8", "= -343810000.0", "tor_stff", "positive")


def test_an_offset_larger_than_the_span(tmp_path: Path) -> None:
    bmi, section = _damaged(tmp_path)
    _replace(section, 8, "0.032    -0.005", "40.0     -0.005")  # the cg 40 m off a 33.25-m blade
    _rejects(["modes", "--bmi", str(bmi)], f"{section}:8", "= 40.0", "cg_offst", "33.25")


def test_an_unknown_hub_conn(tmp_path: Path) -> None:
    bmi, _ = _damaged(tmp_path)
    _replace(bmi, 13, "1         hub_conn", "7         hub_conn")
    _rejects(["modes", "--bmi", str(bmi)], f"{bmi}:13", "= 7", "hub_conn")


def test_an_offset_from_the_shear_centre_longer_than_the_span(tmp_path: Path) -> None:
    bmi, section = _damaged(tmp_path)
    _replace(section, 8, "0.032    -0.005", "20.0     -20.0")  # each within 33.25 m, cg - sc = 40 m
    _rejects(["modes", "--bmi", str(bmi)], f"{section}:8", "cg_offst - sc_offst")


def test_a_rotating_deck_free_at_the_root(tmp_path: Path) -> None:
    bmi, _ = _damaged(tmp_path)
    _replace(bmi, 13, "1         hub_conn", "2         hub_conn")  # free-free at 60 rpm
    _rejects(["modes", "--bmi", str(bmi)], f"{bmi}:13", "= 2", "rot_rpm")


def test_a_tip_offset_beyond_the_span_names_its_own_line(tmp_path: Path) -> None:
    bmi, _ = _damaged(tmp_path)
    _replace(bmi, 21, "0.        cm_axial", "50.       cm_axial")
    _rejects(["modes", "--bmi", str(bmi)], f"{bmi}:21", "= 50.0", "cm_axial")


def test_a_missing_deck_names_the_option(tmp_path: Path) -> None:
    assert_cli_rejects(["modes", "--bmi", str(tmp_path / "none.bmi")], "--bmi")


# --- what the beam cannot be yet, and what it can ------------------------------------------------------


@pytest.mark.parametrize("command", ["modes", "campbell"])
def test_a_tower_deck_is_refused(command: str) -> None:
    _rejects([command, "--bmi", str(TEST03)], f"{TEST03}:6", "tower decks (2) are not read yet")


def test_a_tip_mass_off_the_axis_as_labelled(capsys: pytest.CaptureFixture[str]) -> None:
    """Test02's tip mass, 0.05 m off the axis as labelled (line 20): a rigid end body with that
    offset; BModes reads the cm_axial line (0) instead, so --bmodes-compat has it on the axis."""
    runs = {}
    for compat in (False, True):
        assert main(["modes", "--bmi", str(TEST02), "--count", "10", "--json"] + ["--bmodes-compat"] * compat) == 0
        runs[compat] = np.array(json.loads(capsys.readouterr().out)["frequencies_hz"])
    assert runs[False].size == runs[True].size == 10
    # the offset couples the tip's flap with its twist; the tip mass's rotation (labelled only) stiffens
    assert np.all(np.abs(runs[False] / runs[True] - 1) < 0.1) and np.any(np.abs(runs[False] / runs[True] - 1) > 1e-3)


def test_a_coned_blade_with_an_offset_cg(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Test01 coned by 2.5 deg: its offset centre of mass's coned centrifugal terms are modelled
    (as labelled), and BModes ignores the precone (--bmodes-compat gives the unconed deck)."""
    bmi, _ = _damaged(tmp_path)
    _replace(bmi, 11, "0.        precone", "2.5       precone")
    runs = {}
    for deck in (bmi, TEST01):
        for compat in (False, True):
            assert main(["modes", "--bmi", str(deck), "--count", "6", "--json"] + ["--bmodes-compat"] * compat) == 0
            runs[deck, compat] = np.array(json.loads(capsys.readouterr().out)["frequencies_hz"])
    np.testing.assert_allclose(runs[bmi, True], runs[TEST01, True], rtol=1e-12)
    assert np.max(np.abs(runs[bmi, False] / runs[TEST01, False] - 1)) > 1e-5


# --- the options beside --bmi -----------------------------------------------------------------------


@pytest.mark.parametrize(
    "args, field",
    [
        (["modes", "--bmi", str(TEST01), "--elastodyn", "main.dat"], "modes"),
        (["modes", "--bmi", str(TEST01), "problem.toml"], "modes"),
        (["modes", "--bmi", str(TEST01), "--blade", "blade.dat"], "modes"),
        (["campbell", "--bmi", str(TEST01), "--elastodyn", "main.dat"], "campbell"),
        (["campbell", "--bmi", str(TEST01), "problem.toml"], "campbell"),
        (["modes", "--bmi", str(TEST01), "--rpm", "10"], "--rpm"),
        (["modes", "--bmi", str(TEST01), "--no-twist"], "--no-twist"),
        (["modes", "--bmi", str(TEST01), "--polynomials"], "--polynomials"),
        (["modes", "--bmodes-compat", "problem.toml"], "--bmodes-compat"),
        (["campbell", "--bmodes-compat", "--elastodyn", "main.dat"], "--bmodes-compat"),
        (["campbell", "--bmi", str(DATA.parent / "pybmodes" / "uniform_blade.bmi")], "--speeds"),  # rot_rpm 0
    ],
)
def test_options_that_do_not_go_with_a_deck(args: list[str], field: str) -> None:
    assert_cli_rejects(args, field)


# --- end to end -----------------------------------------------------------------------------------------


@pytest.mark.parametrize("compat", [False, True])
def test_modes_json(capsys: pytest.CaptureFixture[str], compat: bool) -> None:
    args = ["modes", "--bmi", str(TEST01), "--count", "4", "--xi", "0,0.5,1", "--json"]
    code = main(args + (["--bmodes-compat"] if compat else []))
    out, err = capsys.readouterr()
    assert code == 0 and err == "", err
    data = json.loads(out)
    keys = {"frequencies", "error_estimate", "frequencies_hz", "error_estimate_hz", "labels", "bmodes_compat"}
    assert keys | {"scaling"} <= set(data)
    assert data["bmodes_compat"] is compat
    families = {label.split()[0] for label in data["labels"]}  # flap 1, edge 1, flap 2, edge 2 (Test01)
    assert len(data["labels"]) == 4 and families <= {"flap", "edge", "torsion", "axial"}
    shares = np.array([data["energy_shares"][f] for f in ("flap", "edge", "torsion", "axial")])
    np.testing.assert_allclose(shares.sum(axis=0), 1.0, rtol=1e-12)
    assert np.shape(data["shapes_twist_axial"]["twist"]) == (4, 3)
    hz, error_hz = np.array(data["frequencies_hz"]), np.array(data["error_estimate_hz"])
    assert hz.shape == error_hz.shape == (4,) and np.all(np.diff(hz) >= 0)
    scaling = data["scaling"]
    assert scaling["length"] == LENGTH and scaling["rigidity"] == 7681.46e6 and scaling["mass"] == 1447.607
    t_ref = math.sqrt(1447.607 * LENGTH**4 / 7681.46e6)
    np.testing.assert_allclose(hz, np.array(data["frequencies"]) / (2 * math.pi * t_ref), rtol=1e-12)
    np.testing.assert_allclose(error_hz, np.array(data["error_estimate"]) / (2 * math.pi * t_ref), rtol=1e-12)
    assert np.all(error_hz >= 0) and np.all(error_hz < 1e-6 * hz)
    # BModes's 1.7517 Hz is of its 12-element mesh (1.8 % on mode 1, docs/theory_coupled.md §6.3): units, not digits
    assert hz[0] == pytest.approx(BMODES_FIRST_HZ, rel=0.03)
    assert np.shape(data["W"]) == (4, 3) and np.allclose(np.array(data["W"])[:, 0], 0.0)  # cantilevered


def test_modes_text(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["modes", "--bmi", str(TEST02), "--count", "3", "--bmodes-compat"])
    out, err = capsys.readouterr()
    assert code == 0 and err == "", err
    assert "f (Hz)" in out and str(TEST02) in out and "--bmodes-compat" in out and "60 rpm" in out
    # each mode's table has the twist and the axial motion beside W and V
    header = next(line for line in out.splitlines() if line.strip().startswith("x (m)"))
    assert header.split() == ["x", "(m)", "W", "V", "Phi", "U"]


def test_campbell_json(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["campbell", "--bmi", str(TEST01), "--speeds", "0,60", "--count", "3", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    data = json.loads(out)
    assert {"speeds", "frequencies", "error_estimate_hz", "labels", "bmodes_compat", "units"} <= set(data)
    assert len(data["labels"]) == 3 and data["bmodes_compat"] is False and data["speeds"] == [0.0, 60.0]
    hz = np.array(data["frequencies"])
    assert hz.shape == (2, 3) and np.all(hz[1, :2] > hz[0, :2])  # the first modes stiffen as the rotor turns
    assert main(["modes", "--bmi", str(TEST01), "--count", "3", "--json"]) == 0  # at the deck's 60 rpm
    at_rated = np.sort(json.loads(capsys.readouterr().out)["frequencies_hz"])
    np.testing.assert_allclose(np.sort(hz[1]), at_rated, rtol=1e-6)
