"""The CLI's failures: every bad input below exits 2 with one `error:` line that names the
option or field and says what is allowed (they used to exit 1 with "internal error", hang,
or leave a file behind)."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from conftest import assert_cli_rejects
from pretwist.cli import main
from pretwist.io.paper import FIG2_LAWS, fig2_beam_toml

PROBLEM = (
    fig2_beam_toml()
    + """
[ends]
left = "clamped"
right = "free"
[excitation]
F = { 2 = "0.01*sin(tau)" }
[harmonic]
omega = 1.0
F = { 2 = 0.01 }
"""
)


@pytest.fixture
def problem(tmp_path: Path) -> Path:
    path = tmp_path / "p.toml"
    path.write_text(PROBLEM)
    return path


@pytest.mark.parametrize(
    ("args", "named"),
    [
        (["response", "{p}", "--tau=-1:1:0.5"], "every value must be >= 0"),
        (["response", "{p}", "--tau=-1,2"], "every value must be >= 0"),  # '=': argparse does not reject it first
        (["harmonic", "{p}", "--band=-1:2:1"], "every value must be >= 0"),
        (["response", "{p}", "--tau", "0:1:0"], "step is not zero"),
        (["response", "{p}", "--tau", "1:0:0.1"], "stop is not below its start"),
        (["response", "{p}", "--tau", "0:1:-0.1"], "step is positive"),
        (["response", "{p}", "--tau", "0:1e7:1"], "at most 1000000 points"),
        (["response", "{p}", "--tau", "0:1"], "three numbers"),
        (["modes", "{p}", "--xi", "0,a"], "numbers separated by commas"),
        (["modes", "{p}", "--xi", "0,2"], "every value must lie in [0, 1]"),
    ],
)
def test_grid_options_each_get_their_own_message(problem: Path, args: list[str], named: str) -> None:
    assert_cli_rejects([a.format(p=problem) for a in args], named)


def test_a_rigidity_that_would_overflow_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "big.toml"
    path.write_text(PROBLEM.replace(f'B2 = "{FIG2_LAWS["B2"]}"', "B2 = 1e300"))
    assert_cli_rejects(["modes", str(path)], "beam.B2")


def test_outputs_naming_a_directory_are_refused(problem: Path, tmp_path: Path) -> None:
    assert_cli_rejects(["modes", str(problem), "--plot", str(tmp_path)], "--plot")
    assert_cli_rejects(["response", str(problem), "--csv", str(tmp_path)], "--csv")


def test_a_bad_second_output_leaves_no_first_file(problem: Path, tmp_path: Path) -> None:
    ok = tmp_path / "ok.csv"
    assert_cli_rejects(
        ["response", str(problem), "--tau", "0:1:0.5", "--csv", str(ok), "--plot", str(tmp_path / "no" / "x.png")],
        "--plot",
    )
    assert not ok.exists()


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_a_fifo_or_a_device_as_the_problem_is_refused_without_blocking(tmp_path: Path) -> None:
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    assert_cli_rejects(["modes", str(fifo)], "regular file")  # opening it would block for ever
    if Path("/dev/zero").exists():
        assert_cli_rejects(["modes", "/dev/zero"], "regular file")  # reading it would never end


def test_output_files_get_the_usual_permissions(problem: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "r.csv"
    old = os.umask(0o022)
    try:
        assert main(["response", str(problem), "--tau", "0:1:0.5", "--xi", "1", "--csv", str(out)]) == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE(out.stat().st_mode) == 0o644  # not mkstemp's 0600
    capsys.readouterr()


def test_many_modes_draw_a_figure_of_sane_size(problem: Path, tmp_path: Path, capsys) -> None:
    pytest.importorskip("matplotlib")
    from PIL import Image

    out = tmp_path / "m.png"
    assert main(["modes", str(problem), "--count", "100", "--plot", str(out)]) == 0
    width, height = Image.open(out).size
    assert width <= 2500 and height <= 2500, (width, height)
    capsys.readouterr()


def test_messages_use_the_cli_spelling_of_options(problem: Path, monkeypatch, capsys) -> None:
    """A library message says 'pass modes= or ...'; on the command line that is '--modes N'."""
    import pretwist.responses.problems
    from pretwist import ConvergenceError

    def gives_up(*args: object, **kwargs: object) -> None:
        raise ConvergenceError("the modal series did not reach 1e-06 with 500 modes; pass modes= or a looser tolerance")

    monkeypatch.setattr(pretwist.responses.problems, "transient_response", gives_up)
    assert main(["response", str(problem), "--tau", "0:1:0.5"]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "pass --modes N or" in err[0] and "modes=" not in err[0]
