"""Bad input never crashes the command line: each case below used to exit 1 ("internal error",
an OverflowError or a ValueError), print a traceback, exit 0 having accepted nonsense, or name
an internal field; now each exits 2 (130 for Ctrl-C) with one `error:` line naming what the
user wrote (the option, the TOML key as written, or `file:line` and the column), the value,
and what is allowed, and leaves no file behind."""

from __future__ import annotations

import errno
import os
import re
import signal
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import as_from_a_terminal, assert_cli_rejects
from pretwist.cli import main
from pretwist.datasets import nrel_5mw

BIG = "1" + "0" * 399  # a 400-digit integer: valid TOML, and float() of it raises OverflowError
SI = """[beam]
units = "SI"
length = 61.5
EI1 = { x = [0, 30, 61.5], value = [1e9, 1.5e9, 2e9] }
EI2 = 4e9
mass = 300
[ends]
left = "clamped"
right = "free"
"""
DIMENSIONLESS = '[beam]\nByy = 1\nBzz = 4\n[ends]\nleft = "clamped"\nright = "free"\n'
COMMAND = [sys.executable, "-m", "pretwist.cli"]


def _rejects(argv: list[str], capsys, *named: str) -> str:
    """In-process ``main``: status 2, nothing on stdout, one ``error:`` line naming every ``named``."""
    status = main(argv)
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert status == 2, err
    assert out == "" and len(lines) == 1 and lines[0].startswith("error:"), err
    for text in named:
        assert text in lines[0], lines[0]
    return lines[0]


def _file(tmp_path: Path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def _blade_lines() -> list[str]:
    return Path(nrel_5mw().blade).read_text().splitlines(keepends=True)


def _line_of(lines: list[str], label: str) -> int:
    """The 1-based line whose second token is ``label``."""
    return next(k for k, line in enumerate(lines, start=1) if line.split()[1:2] == [label])


def _blade(tmp_path: Path, edit) -> Path:
    lines = _blade_lines()
    edit(lines)
    path = tmp_path / "b.dat"
    path.write_text("".join(lines))
    return path


def _no_temporary_files(folder: Path) -> None:
    assert not [p.name for p in folder.iterdir() if p.name.startswith(".")], list(folder.iterdir())


# --- 10. huge numbers: OverflowError (exit 1) before -----------------------------------------------


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda t: t.replace("value = [1e9, 1.5e9, 2e9]", f"value = [{BIG}, 1.5e9, 2e9]"), "beam.EI1.value[1]"),
        (lambda t: t.replace("EI2 = 4e9", f"EI2 = {BIG}"), "beam.EI2"),
        (lambda t: t.replace("length = 61.5", f"length = {BIG}"), "beam.length"),
        (lambda t: t.replace("mass = 300", f"mass = {BIG}"), "beam.mass"),
        (lambda t: t + f"[rotation]\nspeed = {BIG}\n", "rotation.speed"),
    ],
)
def test_a_400_digit_integer_is_refused_naming_its_key(tmp_path, capsys, edit, field) -> None:
    path = _file(tmp_path, "p.toml", edit(SI))
    line = _rejects(["modes", path], capsys, f"{field} = ", "(400 digits)", "double precision")
    assert BIG not in line  # the value is shown by its head, tail and length


def test_a_400_digit_integer_in_a_sweep_is_refused_before_any_worker_starts(tmp_path, capsys) -> None:
    text = DIMENSIONLESS.replace("Byy = 1", 'Byy = "B"') + f"[sweep]\nB = [1, {BIG}]\n"
    path = _file(tmp_path, "s.toml", text)
    _rejects(["sweep", path, "--what", "modes", "--out", str(tmp_path / "s.parquet")], capsys, "sweep.B[2]")
    assert not (tmp_path / "s.parquet").exists()


def test_an_integer_beyond_pythons_4300_digit_limit_is_invalid_toml(tmp_path, capsys) -> None:
    path = _file(tmp_path, "p.toml", SI.replace("EI2 = 4e9", "EI2 = 1" + "0" * 5000))
    _rejects(["modes", path], capsys, "problem = ", "valid TOML", "4300 digits")


def test_1e400_in_a_blade_file_is_refused_at_its_line(tmp_path) -> None:
    """ElastoDyn's 1e400 reads as inf; int(inf) raised OverflowError."""
    k = _line_of(_blade_lines(), "NBlInpSt")
    path = _blade(tmp_path, lambda ls: ls.__setitem__(k - 1, ls[k - 1].replace("49", "1e400", 1)))
    assert_cli_rejects(["modes", "--blade", str(path), "--length", "61.5"], f"{path}:{k} = '1e400'")


def test_a_length_whose_powers_overflow_names_the_option(tmp_path, capsys) -> None:
    blade = nrel_5mw().blade
    _rejects(["modes", "--blade", str(blade), "--length", "1e300"], capsys, "--length = 1e+300", "1e+75 m")
    _rejects(["elastodyn", str(blade), "--length", "1e300", "--check"], capsys, "--length = 1e+300")
    path = _file(tmp_path, "p.toml", SI.replace("length = 61.5", "length = 1e300").replace("61.5]", "1e300]"))
    _rejects(["modes", path], capsys, "beam.length = 1e+300")


def test_speeds_whose_squares_overflow_name_the_option(tmp_path, capsys) -> None:
    si = _file(tmp_path, "si.toml", SI)
    plain = _file(tmp_path, "p.toml", DIMENSIONLESS)
    _rejects(["campbell", si, "--speeds", "1e300"], capsys, "--speeds = 1e+300", "magnitude at most 1e+150")
    _rejects(["campbell", plain, "--speeds", "0,1e300"], capsys, "--speeds = 1e+300")
    spinning = _file(tmp_path, "r.toml", DIMENSIONLESS + "[rotation]\nspeed = 1e300\n")
    _rejects(["modes", spinning], capsys, "rotation.speed = 1e+300", "1e+150")


# --- 11. non-numeric and ragged arrays: ValueError (exit 1) or silently accepted before -------------


@pytest.mark.parametrize(
    ("old", "new", "named"),
    [
        ("value = [1e9, 1.5e9, 2e9]", 'value = [1e9, "a", 2e9]', ("beam.EI1.value[2] = 'a'", "not a string")),
        ("value = [1e9, 1.5e9, 2e9]", "value = [1e9, 2e9]", ("beam.EI1.value = ", "3 values, one per station")),
        ("value = [1e9, 1.5e9, 2e9]", "value = [1e9, [1, 2], 2e9]", ("beam.EI1.value[2] = [1, 2]", "nested list")),
        ("x = [0, 30, 61.5]", 'x = ["0", "30", "61.5"]', ("beam.EI1.x[1] = '0'", "without quotes")),
        ("x = [0, 30, 61.5]", "x = [0, true, 61.5]", ("beam.EI1.x[2] = True", "not a boolean")),
    ],
)
def test_si_tables_hold_numbers(tmp_path, capsys, old, new, named) -> None:
    _rejects(["modes", _file(tmp_path, "p.toml", SI.replace(old, new))], capsys, *named)


@pytest.mark.parametrize(
    ("series", "named"),
    [
        ("{ t = [0, 1, 2], value = [0, 1] }", ("excitation.F.2.value = '2 values for 3 instants'", "each instant")),
        ('{ t = [0, 1, 2], value = [0, "a", 1] }', ("excitation.F.2.value[2] = 'a'",)),
        ("{ t = [0, 1, 2], value = [0, [1, 2], 1] }", ("excitation.F.2.value[2]", "nested list")),
        ('{ t = ["0", 1, 2], value = [0, 1, 1] }', ("excitation.F.2.t[1] = '0'", "without quotes")),
    ],
)
def test_si_time_series_hold_numbers_one_per_instant(tmp_path, capsys, series, named) -> None:
    path = _file(tmp_path, "p.toml", SI + f"[excitation]\nF = {{ 2 = {series} }}\n")
    _rejects(["response", path, "--xi", "1", "--tau", "0:1:0.5"], capsys, *named)


@pytest.mark.parametrize(
    ("text", "named"),
    [
        ("[excitation]\nF = { 2 = { tau = [0, 1, 2], value = [0, 1] } }\n", ("excitation.F.2.value = ",)),
        ('[excitation]\nF = { 2 = { tau = ["0", "1"], value = [0, 1] } }\n', ("excitation.F.2.tau[1] = '0'",)),
        ('[initial]\nW0 = { xi = [0, 1], value = [0, "1e-3"] }\n', ("initial.W0.value[2] = '1e-3'",)),
    ],
)
def test_dimensionless_series_and_tables_refuse_the_same(tmp_path, capsys, text, named) -> None:
    path = _file(tmp_path, "p.toml", DIMENSIONLESS + text)
    _rejects(["response", path, "--xi", "1", "--tau", "0:1:0.5"], capsys, *named)


def test_a_dimensionless_beam_table_of_quoted_numbers_is_refused(tmp_path, capsys) -> None:
    text = DIMENSIONLESS.replace("Byy = 1", 'Byy = { xi = ["0", "1"], value = [1, 2] }')
    _rejects(["modes", _file(tmp_path, "p.toml", text)], capsys, "beam.Byy.xi[1] = '0'")


def test_the_failing_cases_run_as_a_real_process_too(tmp_path) -> None:
    """No traceback in a fresh interpreter either (the 400-digit length and the string in a table)."""
    assert_cli_rejects(["modes", _file(tmp_path, "a.toml", SI.replace("length = 61.5", f"length = {BIG}"))],
                       "beam.length")  # fmt: skip
    bad = SI.replace("value = [1e9, 1.5e9, 2e9]", 'value = [1e9, "a", 2e9]')
    assert_cli_rejects(["modes", _file(tmp_path, "b.toml", bad)], "beam.EI1.value[2]")


# --- 12. the operating system refuses an output: exit 1, a traceback, or a destroyed device before ----


def test_an_output_path_through_a_file_names_the_file(tmp_path, capsys) -> None:
    problem = _file(tmp_path, "p.toml", DIMENSIONLESS)
    (tmp_path / "somefile.txt").write_text("not a folder")
    out = tmp_path / "somefile.txt" / "out.csv"
    _rejects(["modes", problem, "--csv", str(out)], capsys, "--csv = ", "somefile.txt: Not a directory")


def test_a_dangling_symlink_is_refused_and_a_live_one_written_through(tmp_path, capsys) -> None:
    problem = _file(tmp_path, "p.toml", DIMENSIONLESS)
    dangling = tmp_path / "dangling.csv"
    dangling.symlink_to(tmp_path / "gone" / "x.csv")
    _rejects(["modes", problem, "--csv", str(dangling)], capsys, "--csv = ", "No such file or directory", "gone")
    assert dangling.is_symlink()  # untouched
    # a link to a file not yet made, in a folder that exists, is written through (as the shell's > does)
    link = tmp_path / "link.csv"
    link.symlink_to(tmp_path / "target.csv")
    assert main(["modes", problem, "--count", "1", "--csv", str(link)]) == 0
    capsys.readouterr()
    assert link.is_symlink() and (tmp_path / "target.csv").read_text().startswith("mode,label,xi")
    _no_temporary_files(tmp_path)


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_a_full_device_is_refused_and_never_renamed_over(tmp_path, capsys) -> None:
    """``--csv /dev/full`` wrote a temporary file in /dev and renamed it over the device (as
    root, /dev/full became a regular file); now the device is written into, and ENOSPC reported."""
    problem = _file(tmp_path, "p.toml", DIMENSIONLESS)
    _rejects(["modes", problem, "--csv", "/dev/full"], capsys, "--csv = '/dev/full'", "No space left on device")
    assert stat.S_ISCHR(os.stat("/dev/full").st_mode)
    assert main(["modes", problem, "--count", "1", "--csv", os.devnull]) == 0  # a device that takes it
    capsys.readouterr()
    assert stat.S_ISCHR(os.stat(os.devnull).st_mode)


def test_a_read_only_folder_names_the_path_and_the_reason(tmp_path, capsys, monkeypatch) -> None:
    """As root chmod does not stop a write, so the folder's refusal is the one the system gives:
    creating the temporary file beside the output fails with EACCES."""
    import pretwist.io.output as support

    problem = _file(tmp_path, "p.toml", DIMENSIONLESS)
    out = tmp_path / "out.csv"

    def refuse(*args: object, **kwargs: object) -> tuple[int, str]:
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(tmp_path))

    monkeypatch.setattr(support.tempfile, "mkstemp", refuse)
    _rejects(["modes", problem, "--csv", str(out)], capsys, f"--csv = '{out}'", "Permission denied")
    assert not out.exists()


def test_a_disk_that_fills_during_the_write_leaves_nothing(tmp_path, capsys, monkeypatch) -> None:
    import pretwist.io.output as support

    problem = _file(tmp_path, "p.toml", DIMENSIONLESS)
    out = tmp_path / "out.csv"
    out.write_text("the old results\n")

    def full(source: object, target: object) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(source))

    monkeypatch.setattr(support.os, "replace", full)
    _rejects(["modes", problem, "--csv", str(out)], capsys, "--csv = ", "No space left on device")
    assert out.read_text() == "the old results\n"  # untouched
    _no_temporary_files(tmp_path)


@pytest.mark.skipif(not os.path.isdir("/sys"), reason="needs /sys, where the kernel refuses new files even to root")
def test_a_folder_where_the_kernel_refuses_new_files(tmp_path, capsys) -> None:
    """/sys refuses a new file even to root: a real read-only folder, through the real code path."""
    probe = Path("/sys") / "pretwist-probe.csv"
    try:
        probe.write_text("")
    except OSError:
        pass
    else:  # a writable /sys: nothing to test here
        probe.unlink()
        pytest.skip("/sys is writable here")
    problem = _file(tmp_path, "p.toml", DIMENSIONLESS)
    line = _rejects(["modes", problem, "--csv", str(probe)], capsys, f"--csv = '{probe}'")
    assert "Permission denied" in line or "Operation not permitted" in line or "Read-only" in line


def test_a_sweep_checkpoint_that_is_a_folder_names_the_output(tmp_path, capsys) -> None:
    from pretwist.sweep import checkpoint_path

    problem = _file(tmp_path, "s.toml", DIMENSIONLESS.replace("Byy = 1", 'Byy = "B"') + "[sweep]\nB = [1, 2]\n")
    out = tmp_path / "r.parquet"
    checkpoint_path(out).mkdir()
    _rejects(["sweep", problem, "--what", "modes", "--out", str(out), "--workers", "1"], capsys,
             f"--out = '{out}'", "r.checkpoint.jsonl: Is a directory")  # fmt: skip
    assert not out.exists()


def _one_line(proc: subprocess.CompletedProcess[str], *named: str) -> None:
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2, proc.stderr
    assert len(lines) == 1 and lines[0].startswith("error:") and "Traceback" not in proc.stderr, proc.stderr
    for text in named:
        assert text in lines[0], lines[0]


def test_a_pipe_whose_reader_has_gone(tmp_path) -> None:
    """``pretwist modes P.toml | head -0``: a BrokenPipeError traceback before."""
    problem = _file(tmp_path, "p.toml", DIMENSIONLESS)
    read, write = os.pipe()
    os.close(read)  # the reader is gone before the first byte
    try:
        proc = subprocess.run([*COMMAND, "modes", problem], stdout=write, stderr=subprocess.PIPE, text=True)
    finally:
        os.close(write)
    _one_line(proc, "stdout", "Broken pipe")


def test_a_closed_stdout(tmp_path) -> None:
    """Run with stdout closed (``>&-``): sys.stdout is None, an AttributeError traceback before."""
    problem = _file(tmp_path, "p.toml", DIMENSIONLESS)
    proc = subprocess.run(["sh", "-c", 'exec "$0" "$@" >&-', *COMMAND, "modes", problem],
                          stderr=subprocess.PIPE, text=True)  # fmt: skip
    _one_line(proc, "stdout is closed")


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_stdout_to_a_full_device(tmp_path) -> None:
    problem = _file(tmp_path, "p.toml", DIMENSIONLESS)
    with open("/dev/full", "w") as full:
        proc = subprocess.run([*COMMAND, "modes", problem], stdout=full, stderr=subprocess.PIPE, text=True)
    _one_line(proc, "stdout", "No space left on device")


def _interrupting_site(tmp_path: Path) -> dict[str, str]:
    """An environment whose sitecustomize sends this process SIGINT as pretwist.model.beam starts to
    import: Ctrl-C in the middle of ``import pretwist``, every time."""
    site = tmp_path / "site"
    site.mkdir()
    (site / "sitecustomize.py").write_text(
        "import os, signal, sys\n"
        "class Interrupt:\n"
        "    def find_spec(self, name, path=None, target=None):\n"
        "        if name == 'pretwist.model.beam':\n"
        "            os.kill(os.getpid(), signal.SIGINT)\n"
        "        return None\n"
        "sys.meta_path.insert(0, Interrupt())\n"
    )
    return {**os.environ, "PYTHONPATH": str(site)}


def test_ctrl_c_while_importing_is_one_line_and_status_130(tmp_path) -> None:
    env = _interrupting_site(tmp_path)
    problem = _file(tmp_path, "p.toml", DIMENSIONLESS)
    commands = [[*COMMAND, "modes", problem]]
    script = Path(sys.executable).parent / "pretwist"
    if script.exists():
        commands.append([str(script), "modes", problem])
    for command in commands:
        proc = subprocess.run(command, capture_output=True, text=True, env=env, preexec_fn=as_from_a_terminal)
        assert proc.returncode == 130, proc.stderr
        assert proc.stderr == "error: interrupted\n" and proc.stdout == ""
    # a program that imports pretwist keeps Python's own KeyboardInterrupt
    proc = subprocess.run(
        [sys.executable, "-c", "import pretwist"],
        capture_output=True, text=True, env=env, preexec_fn=as_from_a_terminal,
    )  # fmt: skip
    assert proc.returncode != 0 and "KeyboardInterrupt" in proc.stderr


def test_main_gives_ctrl_c_back_to_python(monkeypatch) -> None:
    """The import-time handler exits at once; from main() on, Ctrl-C is a KeyboardInterrupt again
    (a sweep collects its cases in flight on it)."""
    import pretwist._startup as startup

    previous = signal.getsignal(signal.SIGINT)
    try:
        signal.signal(signal.SIGINT, startup._interrupted)
        assert main(["modes", "--count", "0"]) == 2
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, previous)


# --- 13. messages name what the user wrote -------------------------------------------------------------


def test_nan_in_an_si_law_is_named_by_its_si_key(tmp_path, capsys) -> None:
    """It was reported as beam.B1.value, the dimensionless beam's name."""
    nan = SI.replace("value = [1e9, 1.5e9, 2e9]", "value = [1e9, nan, 2e9]")
    _rejects(["modes", _file(tmp_path, "a.toml", nan)], capsys, "beam.EI1.value[2] = nan")
    constant = SI.replace("EI2 = 4e9", "EI2 = nan")
    _rejects(["modes", _file(tmp_path, "b.toml", constant)], capsys, "beam.EI2 = nan")
    negative = SI.replace("mass = 300", 'mass = "300 - 10*x"')  # negative beyond x = 30 m
    line = _rejects(["modes", _file(tmp_path, "c.toml", negative)], capsys, "beam.mass = ")
    assert "beam.M" not in line


def test_nan_in_a_csv_table_names_the_cell(tmp_path, capsys) -> None:
    (tmp_path / "blade.csv").write_text(
        "x [m],EI1 [N m^2],EI2 [N m^2],mass [kg/m]\n0,1e9,4e9,300\n30,nan,3e9,250\n61.5,5e8,2e9,200\n"
    )
    text = '[beam]\nunits = "SI"\nlength = 61.5\ntable = "blade.csv"\n[ends]\nleft = "clamped"\nright = "free"\n'
    _rejects(["modes", _file(tmp_path, "p.toml", text)], capsys, "blade.csv:3 = 'nan'", "column EI1")


def test_an_infinite_twist_in_a_blade_file_names_its_line(tmp_path, capsys) -> None:
    lines = _blade_lines()
    header = next(k for k, line in enumerate(lines) if "BlFract" in line.split())
    row = header + 2 + 3  # the fourth station
    twist = lines[row].split()[2]
    path = _blade(tmp_path, lambda ls: ls.__setitem__(row, ls[row].replace(twist, "1e999", 1)))
    _rejects(["modes", "--blade", str(path), "--length", "61.5"], capsys, f"{path}:{row + 1} = '1e999'", "StrcTwst")


def test_an_infinite_harmonic_frequency_names_its_key(tmp_path, capsys) -> None:
    si = _file(tmp_path, "si.toml", SI + "[harmonic]\nfrequency_hz = inf\nF = { 2 = 0.01 }\n")
    _rejects(["harmonic", si, "--xi", "1"], capsys, "harmonic.frequency_hz = inf")
    plain = _file(tmp_path, "p.toml", DIMENSIONLESS + "[harmonic]\nomega = inf\nF = { 2 = 0.01 }\n")
    _rejects(["harmonic", plain, "--xi", "1"], capsys, "harmonic.omega = inf")
    huge = _file(tmp_path, "h.toml", DIMENSIONLESS + "[harmonic]\nomega = 1e300\nF = { 2 = 0.01 }\n")
    _rejects(["harmonic", huge, "--xi", "1"], capsys, "harmonic.omega = 1e+300")  # OverflowError before


def test_a_station_count_beyond_the_table_names_nblinpst(tmp_path, capsys) -> None:
    """NBlInpSt = 60 with 49 rows: the line of dashes below the table was reported as a bad row."""
    k = _line_of(_blade_lines(), "NBlInpSt")
    path = _blade(tmp_path, lambda ls: ls.__setitem__(k - 1, ls[k - 1].replace("49", "60", 1)))
    line = _rejects(["modes", "--blade", str(path), "--length", "61.5"], capsys, f"{path}:{k} = 60", "NBlInpSt")
    assert "49 station rows" in line
    fewer = _blade(tmp_path, lambda ls: ls.__setitem__(k - 1, ls[k - 1].replace("49", "40", 1)))
    _rejects(["modes", "--blade", str(fewer), "--length", "61.5"], capsys, f"{fewer}:{k} = 40", "NBlInpSt")


# --- 14. a duplicated CSV column silently replaced the first ---------------------------------------


@pytest.mark.parametrize("second", ["EI1 [N m^2]", "FlpStff [N m^2]"])
def test_a_duplicated_csv_column_is_refused(tmp_path, capsys, second) -> None:
    (tmp_path / "blade.csv").write_text(
        f"x [m],EI1 [N m^2],EI2 [N m^2],mass [kg/m],{second}\n"
        "0,1e9,4e9,300,2e9\n30,8e8,3e9,250,2e9\n61.5,5e8,2e9,200,2e9\n"
    )
    text = '[beam]\nunits = "SI"\nlength = 61.5\ntable = "blade.csv"\n[ends]\nleft = "clamped"\nright = "free"\n'
    _rejects(["modes", _file(tmp_path, "p.toml", text)], capsys, f"blade.csv:1 = '{second}'", "column 2")


# --- 15. a digit that str.isdigit() accepts and int() does not ---------------------------------------


def test_a_superscript_worker_count_is_refused(tmp_path) -> None:
    problem = _file(tmp_path, "s.toml", DIMENSIONLESS.replace("Byy = 1", 'Byy = "B"') + "[sweep]\nB = [1, 2]\n")
    assert_cli_rejects(["sweep", problem, "--what", "modes", "--out", str(tmp_path / "s.parquet"), "--workers", "²"],
                       "--workers = '²'")  # fmt: skip


# --- JSON stays strict ---------------------------------------------------------------------------------


def test_json_output_refuses_non_finite_numbers_naming_the_key() -> None:
    import numpy as np

    from pretwist.io.output import to_json

    assert to_json({"a": np.array([1.0, 2.0]), "b": np.float64(3.0)}) == '{"a": [1.0, 2.0], "b": 3.0}'
    for value, where in ((np.array([[1.0, np.inf]]), "a[1][2]"), (float("nan"), "a"), (np.float64("-inf"), "a")):
        with pytest.raises(ValueError, match=rf"at {re.escape(where)} \(JSON has no NaN"):
            to_json({"a": value})
