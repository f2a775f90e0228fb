"""What a user clones is the whole product (issue 20): the shipped decks, nothing read from
beside the repository, and the blade engineer's first hour with real decks.

The decks of other turbines (tests/data, IEA Wind Task 37, Apache-2.0) check the current
ElastoDyn spellings: ``BldFile1``, ``BldFlDmp1`` and a blade path with ``../``.
"""

from __future__ import annotations

import importlib
import io
import json
import math
import re
import subprocess
import sys
import zipfile
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import numpy as np
import pytest

from nrel_blade import DATA, MAIN
from pretwist.cli import main
from pretwist.datasets import copy_deck, nrel_5mw

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent
IEA_34 = HERE / "data" / "IEA-3.4-130-RWT" / "IEA-3.4-130-RWT_ElastoDyn.dat"
IEA_15 = HERE / "data" / "IEA-15-240-RWT" / "IEA-15-240-RWT-Monopile" / "IEA-15-240-RWT-Monopile_ElastoDyn.dat"


def _json(argv: list[str], capsys: pytest.CaptureFixture[str]) -> dict:
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def assert_cli_rejects(argv: list[str], field: str, allowed: str) -> None:
    """Status 2, nothing on stdout, one ``error:`` line naming ``field`` and saying ``allowed``."""
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        status = main(argv)
    lines = err.getvalue().strip().splitlines()
    assert status == 2 and out.getvalue() == "", err.getvalue()
    assert len(lines) == 1 and lines[0].startswith("error:") and field in lines[0] and allowed in lines[0], lines


def _main_value(path: Path, label: str) -> float:
    """A main file's value, read by hand (no reader of the package)."""
    for line in path.read_text().splitlines():
        tokens = line.split()
        if len(tokens) > 1 and tokens[1] == label:
            return float(tokens[0])
    raise AssertionError(f"{label} not in {path}")


# --- nothing reads the developers' folder beside the repository -----------------------------------


def test_nothing_in_the_product_reads_beside_the_repository() -> None:
    """src, tests, examples, benchmarks, the Makefile, .ci and the README name no path into the
    developers' folder beside the repository (spelt here in pieces, so this file does not match)."""
    word = "sha" + "red"
    pattern = re.compile("|".join([r"\.\./" + word, r"[\"']" + word + r"[\"']", r"/ \"" + word + '"']))
    places = [ROOT / "src", ROOT / "tests", ROOT / "examples", ROOT / "benchmarks", ROOT / ".ci"]
    generated = ("__pycache__", ".egg-info", ".pytest_cache", ".mypy_cache", ".ruff_cache")
    files = [
        p for place in places for p in place.rglob("*")
        if p.is_file() and p != Path(__file__).resolve() and not any(g in str(p) for g in generated)
    ]  # fmt: skip
    files += [ROOT / "Makefile", ROOT / "README.md"]
    hits = []
    for path in files:
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        lines = text.splitlines()
        hits += [f"{path.relative_to(ROOT)}:{k + 1}" for k, line in enumerate(lines) if pattern.search(line)]
    assert not hits, f"these read beside the repository, which a user's clone does not have: {hits}"


# --- the shipped decks ----------------------------------------------------------------------------


def test_the_shipped_deck_is_nrels_own_and_its_main_file_names_its_blade_and_tower() -> None:
    deck = nrel_5mw()
    assert all(p.is_file() for p in deck.files)
    from pretwist.io.elastodyn import read_main_file

    files = read_main_file(deck.main)
    assert Path(files.blade_file) == deck.blade.resolve() and Path(files.tower_file or "") == deck.tower.resolve()
    text = deck.blade.read_text()
    assert "PitchAxis" in text and "0.0622   BldFl1Sh(2)" in text  # NREL's original polynomials
    assert deck.blade.read_bytes().count(b"\r\n") == len(text.splitlines())  # r-test's CRLF, unchanged
    assert "Apache License" in (deck.folder / "LICENSE-Apache-2.0.txt").read_text()
    assert deck.blade == DATA and deck.main == MAIN  # the tests read the same files by hand


def test_datasets_lists_the_paths_and_copies_the_deck_without_overwriting(tmp_path, capsys) -> None:
    listed = _json(["datasets", "--json"], capsys)["datasets"]
    assert [d["name"] for d in listed] == ["nrel-5mw"] and Path(listed[0]["main"]) == nrel_5mw().main
    copied = _json(["datasets", "--copy", str(tmp_path), "--json"], capsys)["datasets"][0]
    assert Path(copied["main"]).read_bytes() == nrel_5mw().main.read_bytes()
    # the copy keeps the layout, so the main file's ../5MW_Baseline blade resolves inside it
    copy_main = copied["main"]
    frequencies = _json(["modes", "--elastodyn", copy_main, "--count", "2", "--json"], capsys)["frequencies_hz"]
    reference = _json(["modes", "--elastodyn", str(nrel_5mw().main), "--count", "2", "--json"], capsys)
    assert frequencies == reference["frequencies_hz"]
    assert_cli_rejects(["datasets", "--copy", str(tmp_path)], "--copy", "nothing is overwritten")
    with pytest.raises(Exception, match="a folder"):
        copy_deck(nrel_5mw(), Path(copied["main"]))


def test_the_wheel_carries_the_decks(tmp_path) -> None:
    """An installed wheel has the decks too: they are package data, not files beside the clone."""
    done = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(tmp_path),
         str(ROOT)],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    (wheel,) = tmp_path.glob("pretwist-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for path in nrel_5mw().files:
        assert f"pretwist/datasets/{path.relative_to(nrel_5mw().folder.parent).as_posix()}" in names


# --- current ElastoDyn spellings, two other turbines ------------------------------------------------


@pytest.mark.parametrize("deck", [IEA_34, IEA_15], ids=["IEA-3.4-130", "IEA-15-240"])
def test_a_main_file_spelling_bldfile1_gives_the_blade_alone_at_tiprad_minus_hubrad(deck, capsys) -> None:
    """--elastodyn MAIN (BldFile1, a ../ path for the 15 MW) equals --blade BLADE --length L."""
    text = deck.read_text()
    assert "BldFile1 " in text and "BldFile(1)" not in text
    (written,) = [line.split()[0].strip('"') for line in text.splitlines() if " BldFile1 " in f" {line} "]
    blade = (deck.parent / written).resolve()
    length = _main_value(deck, "TipRad") - _main_value(deck, "HubRad")
    from_main = _json(["modes", "--elastodyn", str(deck), "--count", "5", "--json"], capsys)
    alone = _json(["modes", "--blade", str(blade), "--length", repr(length), "--count", "5", "--json"], capsys)
    assert np.allclose(from_main["frequencies_hz"], alone["frequencies_hz"], rtol=1e-9, atol=0)
    assert from_main["rpm"] == 0.0 and from_main["labels"][:2] == ["flap 1", "edge 1"]


@pytest.mark.parametrize("deck", [MAIN, IEA_34], ids=["NREL-5MW", "IEA-3.4-130"])
def test_rated_speed_is_the_last_row_of_the_decks_campbell_diagram(deck, capsys) -> None:
    """--rpm rated solves at RotSpeed with HubRad and PreCone(1) of the main file; campbell
    --elastodyn runs from 0 to RotSpeed, and its last row is that solve to 1e-9."""
    rated = _main_value(deck, "RotSpeed")
    spinning = _json(["modes", "--elastodyn", str(deck), "--rpm", "rated", "--count", "4", "--json"], capsys)
    diagram = _json(["campbell", "--elastodyn", str(deck), "--count", "4", "--json"], capsys)
    assert spinning["rpm"] == rated and diagram["speeds"][0] == 0.0 and diagram["speeds"][-1] == rated
    assert np.allclose(diagram["frequencies"][-1], spinning["frequencies_hz"], rtol=1e-9, atol=0)
    # and by hand: the same blade spun through the Python API with the main file's values
    from pretwist import Beam, Ends, natural_frequencies  # noqa: F401
    from pretwist.io.elastodyn import blade_beam, read_blade_file, read_main_file

    files = read_main_file(deck)
    beam, scaling = blade_beam(read_blade_file(files.blade_file), files.length)
    eta = rated * 2 * math.pi / 60 * math.sqrt(scaling.mass * scaling.length**4 / scaling.rigidity)
    spun = beam.rotating(eta, hub_radius=files.hub_radius / files.length, precone=math.radians(files.precone_deg))
    cantilever = Ends.from_restraints(left="clamped", right="free")
    by_hand = scaling.hertz(natural_frequencies(spun, cantilever, 4).frequencies)
    assert np.allclose(by_hand, spinning["frequencies_hz"], rtol=1e-9, atol=0)


def test_the_speed_is_stated_and_checked(capsys) -> None:
    assert main(["modes", "--elastodyn", str(MAIN), "--count", "1", "--xi", "1"]) == 0
    assert "rotor speed 0 rpm (parked); the main file's RotSpeed is 12.1 rpm" in capsys.readouterr().out
    assert main(["modes", "--elastodyn", str(MAIN), "--count", "1", "--xi", "1", "--rpm", "6"]) == 0
    assert "rotor speed 6 rpm (hub radius 1.5 m, precone -2.5 deg" in capsys.readouterr().out
    blade_alone = ["modes", "--blade", str(DATA), "--length", "61.5"]
    assert_cli_rejects([*blade_alone, "--rpm", "rated"], "--rpm", "RotSpeed")
    assert_cli_rejects(["modes", "--elastodyn", str(MAIN), "--rpm", "fast"], "--rpm", "rotor speed in rpm")
    assert_cli_rejects(["modes", "--elastodyn", str(MAIN), "--rpm", "-1"], "--rpm", "0 or more")


def test_a_range_always_ends_at_its_stop(capsys) -> None:
    """--speeds 0:12.1:0.5 ends at 12.1 (the rated speed is on the diagram), last step 0.1."""
    argv = ["campbell", "--elastodyn", str(MAIN), "--count", "2", "--speeds", "0:12.1:0.5", "--json"]
    diagram = _json(argv, capsys)
    assert diagram["speeds"][-2:] == [12.0, 12.1] and len(diagram["speeds"]) == 26
    from pretwist.io.output import parse_grid

    assert parse_grid("0:1:0.25", field="--xi").tolist() == [0.0, 0.25, 0.5, 0.75, 1.0]  # divides: unchanged
    assert parse_grid("0:1:0.3", field="--xi").tolist()[-2:] == [pytest.approx(0.9), 1.0]


def test_sweep_spells_stations_xi_and_keeps_at() -> None:
    from pretwist.cli.app import build_parser as _build_parser

    parser = _build_parser()
    common = ["sweep", "p.toml", "--what", "harmonic", "--out", "r.parquet"]
    assert parser.parse_args([*common, "--xi", "0.5,1"]).xi == parser.parse_args([*common, "--at", "0.5,1"]).xi


# --- the user's files are theirs --------------------------------------------------------------------


def test_elastodyn_refuses_to_overwrite_its_input_unless_in_place(tmp_path, capsys) -> None:
    blade = copy_deck(nrel_5mw(), tmp_path).blade
    before = blade.read_bytes()
    assert_cli_rejects(["elastodyn", str(blade), "--length", "61.5", "--out", str(blade)], "--out", "--in-place")
    link = tmp_path / "link.dat"
    link.symlink_to(blade)
    assert_cli_rejects(["elastodyn", str(blade), "--length", "61.5", "--out", str(link)], "--out", "--in-place")
    assert blade.read_bytes() == before
    assert main(["elastodyn", str(blade), "--length", "61.5", "--diff"]) == 0
    diff = capsys.readouterr().out
    changed = [line for line in diff.splitlines() if line[:1] in "+-" and not line.startswith(("+++", "---"))]
    assert len(changed) == 30 and all("Sh(" in line for line in changed)  # 15 coefficients out, 15 in
    assert blade.read_bytes() == before  # --diff writes nothing
    assert main(["elastodyn", str(blade), "--length", "61.5", "--in-place", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    after = blade.read_bytes()
    assert after.count(b"\r\n") == before.count(b"\r\n")  # CRLF kept
    old, new = before.decode().splitlines(), after.decode().splitlines()
    assert [k for k, (a, b) in enumerate(zip(old, new, strict=True)) if a != b] == sorted(
        k
        for lines in importlib.import_module("pretwist.io.elastodyn").read_blade_file(blade).polynomial_lines.values()
        for k in lines
    )
    assert float(new[66].split()[0]) == pytest.approx(payload["elastodyn"]["BldFl1Sh"][0], abs=1e-7)


def test_check_reports_how_far_the_files_polynomials_are_from_the_shapes(capsys) -> None:
    """Each deviation is recomputed here from the file's coefficients and the mode shapes."""
    from pretwist import Ends, natural_frequencies
    from pretwist.io.elastodyn import blade_beam, read_blade_file
    from pretwist.io.polynomials import FIT_STATIONS
    from pretwist.solvers.identification import flap_fractions, mode_labels

    check = _json(["elastodyn", str(DATA), "--length", "61.5", "--check", "--json"], capsys)["check"]
    blade = read_blade_file(DATA)
    modes = natural_frequencies(blade_beam(blade, 61.5)[0], Ends.from_restraints(left="clamped", right="free"), 6)
    labels = mode_labels(flap_fractions(modes))
    shapes = modes.shapes(FIT_STATIONS)
    for block, label, plane in (("BldFl1Sh", "flap 1", "W"), ("BldFl2Sh", "flap 2", "W"), ("BldEdgSh", "edge 1", "V")):
        shape = getattr(shapes, plane)[labels.index(label)]
        polynomial = sum(c * FIT_STATIONS ** (k + 2) for k, c in enumerate(blade.polynomials[block]))
        deviation = np.max(np.abs(polynomial - shape / shape[-1]))
        assert check[block]["file_deviation"] == pytest.approx(deviation, rel=1e-12)
        assert check[block]["fit_residual"] < check[block]["file_deviation"]
        assert check[block]["file_sum"] == pytest.approx(1.0, abs=1e-3)


def test_a_file_of_the_other_kind_is_named(capsys) -> None:
    assert_cli_rejects(["modes", "--blade", str(MAIN), "--length", "61.5"], "--blade", "use --elastodyn")
    assert_cli_rejects(["modes", "--elastodyn", str(DATA)], "--elastodyn", "use --blade")
    assert_cli_rejects(["campbell", "--elastodyn", str(DATA)], "--elastodyn", "use --blade")


# --- problem files -------------------------------------------------------------------------------------


def test_end_masses_are_placed_by_name_in_both_unit_systems(tmp_path, capsys) -> None:
    """at = "tip" on a 33 m SI blade equals at = 33; dimensionless "root" equals 0."""
    si = '[beam]\nunits = "SI"\nlength = 33.0\nEI1 = 4.2e9\nEI2 = 1.7e10\nmass = 310.0\n[ends]\nleft = "clamped"\n'
    si += 'right = "free"\n[[ends.mass]]\nat = {at}\nmass = 250.0\ninertia = 40.0\n'
    dimensionless = '[beam]\nB1 = 1\nB2 = 5\nM = 1\n[ends]\nleft = "free"\nright = "clamped"\n'
    dimensionless += '[[ends.mass]]\nat = {at}\n'
    dimensionless += "mass = 0.3\n"
    for text, named, number in ((si, '"tip"', "33.0"), (dimensionless, '"root"', "0")):
        results = []
        for at in (named, number):
            path = tmp_path / "p.toml"
            path.write_text(text.format(at=at))
            results.append(_json(["modes", str(path), "--count", "3", "--json"], capsys)["frequencies"])
        assert results[0] == results[1]
    path = tmp_path / "p.toml"
    path.write_text(dimensionless.format(at='"middle"'))
    assert_cli_rejects(["modes", str(path)], "ends.mass[1].at", '"root" or "tip"')


def test_an_implausible_si_length_warns_once(tmp_path, capsys) -> None:
    """A blade length typed in millimetres runs, with one warning line; a real one is silent."""
    assert main(["modes", "--blade", str(DATA), "--length", "61500", "--count", "1", "--xi", "1"]) == 0
    warnings = [line for line in capsys.readouterr().err.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 1 and "61500 m" in warnings[0]
    assert main(["modes", "--blade", str(DATA), "--length", "61.5", "--count", "1", "--xi", "1"]) == 0
    assert "warning" not in capsys.readouterr().err


# --- the deck's damping -------------------------------------------------------------------------------


def test_a_decks_response_uses_its_damping_and_says_so(tmp_path, capsys) -> None:
    """The root-motion transient of the NREL deck is damped by BldFlDmp/BldEdDmp (0.477465%);
    it equals the same problem with [damping] zeta given per mode by hand, by the labels."""
    problem = tmp_path / "root.toml"
    text = (
        f'[beam]\nunits = "SI"\nlength = 61.5\nelastodyn = "{DATA}"\n[ends]\nleft = "clamped"\nright = "free"\n'
        '[excitation]\nF = { 2 = "0.5*(1 - exp(-t**2))" }\n'
    )
    problem.write_text(text)
    argv = ["response", str(problem), "--xi", "1", "--tau", "0:6:0.5", "--modes", "8"]
    deck = _json([*argv, "--json"], capsys)
    assert deck["damping"]["flap"] == [0.00477465, 0.00477465] and deck["damping"]["edge"] == [0.00477465]
    assert main(argv) == 0
    assert "modal damping flap 1 0.477465%" in capsys.readouterr().out
    by_hand = tmp_path / "by_hand.toml"
    by_hand.write_text(text + f"[damping]\nzeta = {[0.00477465] * 8}\n")
    explicit = _json(["response", str(by_hand), "--xi", "1", "--tau", "0:6:0.5", "--modes", "8", "--json"], capsys)
    assert np.allclose(explicit["W"], deck["W"], rtol=1e-12, atol=1e-15)
    undamped = _json([*argv, "--damping", "none", "--json"], capsys)
    assert undamped["damping"] == 0.0 and undamped["W"] != deck["W"]
    assert_cli_rejects([*argv, "--damping", "2"], "--damping", "[0, 1)")


def test_family_damping_follows_the_labels() -> None:
    """flap k and edge k take their family's ratios, higher modes the family's last."""
    from pretwist import Beam, Ends, natural_frequencies
    from pretwist.responses.damping import FamilyDamping

    cantilever = Ends.from_restraints(left="clamped", right="free")
    modes = natural_frequencies(Beam.principal(B1=1.0, B2=2.3), cantilever, 6)
    ratios = FamilyDamping(flap=(0.01, 0.02), edge=(0.05,)).ratios(modes)
    # uniform: flap k at 1.875², 4.694², 7.855²; edge k at √2.3 times those, so the order alternates
    assert ratios.tolist() == [0.01, 0.05, 0.02, 0.05, 0.02, 0.05]


# --- the report ----------------------------------------------------------------------------------------


def test_the_report_refuses_a_missing_deck_instead_of_dropping_its_section(tmp_path) -> None:
    assert_cli_rejects(
        ["report", "--out", str(tmp_path / "r"), "--elastodyn", str(tmp_path / "missing.dat")],
        "--elastodyn", "an existing ElastoDyn main file",
    )  # fmt: skip
    assert not (tmp_path / "r" / "report.html").exists()
