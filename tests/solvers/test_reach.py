"""Requests beyond a method's reach are refused with one line, never a MemoryError (issue 21).

``harmonic --band 0,1e100`` and ``response --tau 0,1e100`` ended in internal errors (the
transfer model's sub-elements, the Duhamel grid past memory), and ``harmonic`` at ϖ = 1e8 ran
for minutes past 10 GB computing 500 modes for its resonance guard.
"""

from __future__ import annotations

import subprocess
import sys

from test_tolerance_floors import PROBLEM

from conftest import assert_cli_rejects


def _file(tmp_path, omega: str = "2.0"):
    path = tmp_path / "p.toml"
    path.write_text(PROBLEM.replace("omega = 2.0", f"omega = {omega}"))
    return path


def test_a_band_beyond_the_modes_reach_is_refused(tmp_path) -> None:
    assert_cli_rejects(["harmonic", str(_file(tmp_path)), "--xi", "1", "--band", "0,1e100"], "omega")
    assert_cli_rejects(["harmonic", str(_file(tmp_path)), "--xi", "1", "--band", "0,1e6"], "omega")


def test_a_frequency_above_the_500th_mode_is_refused_before_hundreds_of_modes_are_solved(tmp_path) -> None:
    assert_cli_rejects(["harmonic", str(_file(tmp_path, "1e8")), "--xi", "1"], "omega")


def test_a_span_the_integration_cannot_hold_exits_3_with_one_line(tmp_path) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "pretwist.cli", "response", str(_file(tmp_path)), "--xi", "1", "--tau", "0,1e100"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 3 and len(lines) == 1 and "shorten the span" in lines[0], done.stderr
