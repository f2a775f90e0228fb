"""Parameter sweeps (issue 13): the [sweep] table, binding, Dask runs local and remote, a killed
worker, an interrupted and resumed sweep, failed rows, Parquet and CSV, and bad input."""

from __future__ import annotations

import csv
import json
import math
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from conftest import as_from_a_terminal
from pretwist import Beam, Ends, natural_frequencies
from pretwist.cli import main
from pretwist.sweep import AUDIT_ENV, bind_parameters, checkpoint_path, load_sweep_job, parse_sweep, run_sweep

pytest.importorskip("distributed")
pq = pytest.importorskip("pyarrow.parquet")

ROOT = 1.875104068711961  # the cantilever's first root
CANTILEVER = Ends.from_restraints(left="clamped", right="free")
#: Fig. 2 of the paper as a sweep, with 3 x 60 = 180 cases (a few seconds on two workers).
EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "problems"
FIG2_SWEEP = (EXAMPLES / "fig2_sweep.toml").read_text()
SHORT_FIG2 = FIG2_SWEEP.replace("num = 181", "num = 60")
UNIFORM_B = '[beam]\nByy = "B"\nBzz = "B"\n[ends]\nleft = "clamped"\nright = "free"\n'


def _read_csv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as handle:
        return list(csv.DictReader(handle))


def _cli(*args: str, env: dict[str, str] | None = None, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "pretwist.cli", *args], capture_output=True, text=True, timeout=timeout,
        env={**os.environ, **(env or {})},
    )  # fmt: skip


def _modes_sweep(folder: Path, text: str, count: int, capsys) -> tuple[str, list[dict[str, str]]]:
    """``pretwist sweep --what modes`` on the problem ``text``: its summary line and its CSV rows."""
    problem = folder / "p.toml"
    problem.write_text(text)
    out = folder / "p.csv"
    assert main(["sweep", str(problem), "--what", "modes", "--count", str(count), "--out", str(out)]) == 0
    return capsys.readouterr().out, _read_csv(out)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


# --- describing and binding ---------------------------------------------------------------------


def test_sweep_tables_give_grids_zips_ranges_lists_and_seeded_samples() -> None:
    grid = parse_sweep({"a": [1, 2, 3], "b": {"start": 0.0, "stop": 1.0, "num": 2}})
    assert len(grid) == 6 and grid.values(0) == {"a": 1.0, "b": 0.0} and grid.values(5) == {"a": 3.0, "b": 1.0}
    zipped = parse_sweep({"a": [1, 2], "b": ["xi", "xi**2"], "combine": "zip"})
    assert zipped.cases == ((1.0, "xi"), (2.0, "xi**2"))
    spec = {"k": {"distribution": "normal", "mean": 10.0, "std": 2.0, "samples": 4000, "seed": 3}}
    first, again = parse_sweep(spec), parse_sweep(spec)
    assert first == again  # the seed makes the samples reproducible
    samples = np.array([c[0] for c in first.cases])
    assert abs(samples.mean() - 10.0) < 4 * 2.0 / math.sqrt(4000) and abs(samples.std() - 2.0) < 0.1
    uniform = np.array(
        parse_sweep({"u": {"distribution": "uniform", "low": 1, "high": 2, "samples": 50, "seed": 0}}).cases
    )
    assert np.all((uniform >= 1) & (uniform < 2))


def test_binding_substitutes_whole_tokens_and_names_as_values() -> None:
    data = {
        "title": "Phi sweep",
        "beam": {"twist": "Phi*xi + Phi2", "M": "m", "B1": "1e5*(1 - 0.1*xi)"},
        "rotation": {"rpm": "rpm"},
        "ends": {"beta": [0, "k", 0]},
    }
    bound, used = bind_parameters(data, {"Phi": 0.25, "m": 2.0, "rpm": 12.1, "k": 1e8, "e5": 9.0, "Phi2": 1.0})
    assert bound["beam"] == {"twist": "(0.25)*xi + (1.0)", "M": 2.0, "B1": "1e5*(1 - 0.1*xi)"}
    assert bound["rotation"] == {"rpm": 12.1} and bound["ends"] == {"beta": [0, 1e8, 0]}
    assert bound["title"] == "Phi sweep"  # the title is not a value
    assert used == {"Phi", "Phi2", "m", "rpm", "k"}  # not e5: the exponent of 1e5 is no token


@pytest.mark.parametrize(
    ("sweep", "field"),
    [
        ("Phi = {start = 0, stop = 1, num = 0}", "sweep.Phi.num"),  # an empty range
        ("Phi = []", "sweep.Phi"),
        ('Phi = [1, 2]\nOmega = [1, 2, 3]\ncombine = "zip"', "sweep.combine"),
        ("Phi = [1]\nunused = [1, 2]", "sweep.unused"),  # a name the problem never uses
        ("xi = [1]", "sweep.xi"),  # a reserved name
        ('Phi = {distribution = "cauchy", a = 0, b = 1, samples = 3, seed = 1}', "sweep.Phi.distribution"),
    ],
)
def test_bad_sweep_tables_exit_2_naming_the_field(tmp_path, capsys, sweep: str, field: str) -> None:
    problem = tmp_path / "p.toml"
    problem.write_text(SHORT_FIG2.split("[sweep]")[0].replace("shape*Phi", "xi*Phi") + "[sweep]\n" + sweep + "\n")
    assert main(["sweep", str(problem), "--what", "harmonic", "--out", str(tmp_path / "r.parquet")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"error: {field} ")
    assert not list(tmp_path.glob("r.*"))


def test_a_scheduler_that_does_not_answer_is_a_clear_error_within_10_s(tmp_path) -> None:
    problem = tmp_path / "p.toml"
    problem.write_text(SHORT_FIG2)
    started = time.monotonic()
    result = _cli("sweep", str(problem), "--what", "harmonic", "--out", str(tmp_path / "r.parquet"),
                  "--scheduler", f"tcp://127.0.0.1:{_free_port()}")  # fmt: skip
    assert time.monotonic() - started < 10
    assert result.returncode == 2 and result.stderr.startswith("error: --scheduler = 'tcp://127.0.0.1:")
    assert "Traceback" not in result.stderr and len(result.stderr.strip().splitlines()) == 1


# --- running ---------------------------------------------------------------------------------------


def test_a_modes_sweep_against_the_closed_form_with_equal_cases_kept_apart(tmp_path, capsys) -> None:
    """Λ1 = 1.8751² √B for a uniform cantilever of rigidity B: two equal values of B are two
    cases (their own task keys), never merged; one row per case and mode, Parquet = CSV."""
    problem = tmp_path / "m.toml"
    problem.write_text(
        '[beam]\nByy = "B"\nBzz = "4*B"\nM = 1\n[ends]\nleft = "clamped"\nright = "free"\n'
        "[sweep]\nB = [1.0, 2.5, 2.5]\n"
    )
    out = tmp_path / "m.parquet"
    assert main(["sweep", str(problem), "--what", "modes", "--count", "2", "--out", str(out), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["cases"] == 3 and report["computed"] == 3 and report["failed"] == 0
    rows = _read_csv(tmp_path / "m.csv")
    assert [(r["case"], r["mode"], r["label"]) for r in rows] == [
        ("0", "1", "flap 1"), ("0", "2", "edge 1"), ("1", "1", "flap 1"), ("1", "2", "edge 1"),
        ("2", "1", "flap 1"), ("2", "2", "edge 1"),
    ]  # fmt: skip
    for r in rows:
        b = float(r["B"]) * (1 if r["label"] == "flap 1" else 4)
        assert float(r["frequency"]) == pytest.approx(ROOT**2 * math.sqrt(b), rel=1e-10)
    table = pq.read_table(out).to_pydict()
    assert table["case"] == [int(r["case"]) for r in rows]
    assert table["frequency"] == [float(r["frequency"]) for r in rows]  # repr in CSV: the same doubles


def test_a_rotating_si_sweep_of_rotor_speed_and_precone(tmp_path, capsys) -> None:
    """rpm × precone on an SI problem: frequencies in Hz; at 0 rpm the closed form, elsewhere the
    dimensionless solve at η = Ω t_ref with the same precone."""
    problem = tmp_path / "r.toml"
    problem.write_text(
        '[beam]\nunits = "SI"\nlength = 2.0\nEI1 = 4.2e4\nEI2 = 1.68e5\nmass = 15.7\n'
        '[ends]\nleft = "clamped"\nright = "free"\n[rotation]\nrpm = "rpm"\nprecone_deg = "cone"\nhub_radius = 0.1\n'
        "[sweep]\nrpm = [0.0, 300.0, 600.0]\ncone = [0.0, 10.0]\n"
    )
    assert main(["sweep", str(problem), "--what", "modes", "--count", "2", "--out", str(tmp_path / "r.csv")]) == 0
    capsys.readouterr()
    rows = _read_csv(tmp_path / "r.csv")
    assert len(rows) == 12 and {r["status"] for r in rows} == {"ok"}
    t_ref = math.sqrt(15.7 * 2.0**4 / 4.2e4)
    for r in rows:
        eta = float(r["rpm"]) * 2 * math.pi / 60 * t_ref
        beam = Beam.principal(B1=1.0, B2=4.0).rotating(eta, hub_radius=0.05, precone=math.radians(float(r["cone"])))
        expected = natural_frequencies(beam, CANTILEVER, 2).frequencies[int(r["mode"]) - 1] / (2 * math.pi * t_ref)
        assert float(r["frequency_hz"]) == pytest.approx(expected, rel=1e-10)
    at_rest = [float(r["frequency_hz"]) for r in rows if r["rpm"] == "0.0" and r["mode"] == "1"]
    assert at_rest == pytest.approx([ROOT**2 / (2 * math.pi * t_ref)] * 2, rel=1e-10)


def test_the_nrel_blade_swept_over_rotor_speed_and_precone(tmp_path, capsys) -> None:
    """The example's NREL 5-MW sweep (ElastoDyn file in the problem), on fewer cases: every row
    equals the rotating blade solved directly at η = Ω t_ref, δ = 1.5/61.5, and the cone."""
    from nrel_blade import DATA
    from pretwist.io.elastodyn import blade_beam, read_blade_file

    text = (EXAMPLES / "nrel_campbell_sweep.toml").read_text()
    text = text.replace("../../src/pretwist/datasets/nrel_5mw/5MW_Baseline/NRELOffshrBsline5MW_Blade.dat", str(DATA))
    text = text.replace("num = 25", "num = 2")
    problem = tmp_path / "nrel.toml"
    problem.write_text(text)
    assert main(["sweep", str(problem), "--what", "modes", "--count", "3", "--out", str(tmp_path / "n.parquet")]) == 0
    assert "6 cases: 6 computed" in capsys.readouterr().out
    rows = _read_csv(tmp_path / "n.csv")
    beam, scaling = blade_beam(read_blade_file(DATA), 61.5)
    for r in rows:
        eta = float(r["rpm"]) * 2 * math.pi / 60 * scaling.time
        spinning = beam.rotating(eta, hub_radius=1.5 / 61.5, precone=math.radians(float(r["cone"])))
        expected = scaling.hertz(natural_frequencies(spinning, CANTILEVER, 3).frequencies[int(r["mode"]) - 1])
        assert float(r["frequency_hz"]) == pytest.approx(float(expected), rel=1e-12)
    at_rest = [float(r["frequency_hz"]) for r in rows if r["rpm"] == "0.0" and r["label"] == "flap 1"]
    assert at_rest == pytest.approx([0.67770] * 3, abs=5e-6)  # the blade's first flap frequency


def test_an_inadmissible_case_is_a_failed_row_and_the_sweep_goes_on(tmp_path, capsys) -> None:
    text = '[beam]\nByy = 1\nBzz = 1\nM = "1 - a*xi"\n[ends]\nleft = "clamped"\nright = "free"\n'
    summary, rows = _modes_sweep(tmp_path, text + "[sweep]\na = [0.5, 2.0, 0.25]\n", 1, capsys)
    assert "1 failed" in summary
    assert [(r["case"], r["status"]) for r in rows] == [("0", "ok"), ("1", "failed"), ("2", "ok")]
    assert "beam.M" in rows[1]["error"] and "positive" in rows[1]["error"] and rows[1]["frequency"] == ""
    exact = natural_frequencies(Beam.fixed_frame(Byy=1, Bzz=1, M="1 - 0.25*xi"), CANTILEVER, 1).frequencies[0]
    assert float(rows[2]["frequency"]) == pytest.approx(exact, rel=1e-10)


def test_progress_shows_rate_and_time_left(tmp_path, capsys) -> None:
    problem = tmp_path / "m.toml"
    problem.write_text(UNIFORM_B + "[sweep]\nB = [1, 2, 3]\n")
    job = load_sweep_job(problem, "modes", count=1)
    report = run_sweep(job, tmp_path / "m.parquet", progress=True, workers=1)
    err = capsys.readouterr().err
    assert report.computed == 3 and "3/3" in err and "case/s" in err and "<" in err  # [elapsed<left, rate]


# --- Dask: a real scheduler, a killed worker, an interrupted sweep ---------------------------------------


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> tuple[Path, list[dict[str, str]]]:
    """The short Fig. 2 sweep run once, uninterrupted, on the local default."""
    folder = tmp_path_factory.mktemp("reference")
    problem = folder / "fig2.toml"
    problem.write_text(SHORT_FIG2)
    result = _cli("sweep", str(problem), "--what", "harmonic", "--out", str(folder / "fig2.parquet"))
    assert result.returncode == 0, result.stderr
    return problem, _read_csv(folder / "fig2.csv")


@pytest.fixture
def cluster(tmp_path):
    """A `dask scheduler` and two `dask worker` processes (no nanny, one BLAS thread) on 127.0.0.1."""
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    command = Path(sys.executable).with_name("dask")  # the `dask` command of this environment
    dask = [str(command)] if command.exists() else [sys.executable, "-m", "dask"]
    audit = tmp_path / "worker-audit.txt"  # each case a worker computes
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
           AUDIT_ENV: str(audit)}  # fmt: skip
    logs = (tmp_path / "dask.log").open("w")
    scheduler = subprocess.Popen(
        [*dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
        stdout=logs,
        stderr=logs,
        env=env,
    )
    worker = [*dask, "worker", address, "--nthreads", "1", "--no-nanny"]
    workers = [subprocess.Popen([*worker, "--no-dashboard"], stdout=logs, stderr=logs, env=env) for _ in range(2)]
    from distributed import Client

    with Client(address, timeout=30) as client:
        client.wait_for_workers(2, timeout=60)
    yield address, workers, audit
    for process in [*workers, scheduler]:
        process.kill()
        process.wait(timeout=30)
    logs.close()


def test_a_sweep_on_a_running_scheduler_equals_the_local_run_row_for_row(tmp_path, reference, cluster) -> None:
    problem, rows = reference
    address, _, _ = cluster
    result = _cli("sweep", str(problem), "--what", "harmonic", "--out", str(tmp_path / "r.parquet"),
                  "--scheduler", address)  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert f"180 computed on {address}" in result.stdout
    assert _read_csv(tmp_path / "r.csv") == rows


def test_a_killed_worker_costs_only_its_cases(tmp_path, reference, cluster) -> None:
    """SIGKILL one of the two workers mid-sweep: the scheduler re-runs its cases on the other, and
    every case is in the table exactly once, with the uninterrupted run's values."""
    problem, rows = reference
    address, workers, audit = cluster
    sweep = subprocess.Popen(
        [sys.executable, "-m", "pretwist.cli", "sweep", str(problem), "--what", "harmonic",
         "--out", str(tmp_path / "k.parquet"), "--scheduler", address],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    deadline = time.monotonic() + 60
    while (not audit.exists() or len(audit.read_text().split()) < 30) and time.monotonic() < deadline:
        time.sleep(0.005)
    workers[0].kill()
    at_kill = len(audit.read_text().split())
    out, err = sweep.communicate(timeout=120)
    assert sweep.returncode == 0, err
    assert 30 <= at_kill < 180  # it was killed mid-sweep
    assert len(set(audit.read_text().split())) == 180  # the lost cases were computed again
    table = _read_csv(tmp_path / "k.csv")
    assert sorted(int(r["case"]) for r in table) == list(range(180))
    assert table == rows


def test_an_interrupted_sweep_resumes_without_computing_any_case_twice(tmp_path, reference) -> None:
    """SIGINT mid-sweep: the cases in flight are collected, the exit status is 130 with one line;
    the same command then computes only the rest.  Each case is computed once in all (counted by
    the audit file) and the final table equals an uninterrupted run's."""
    problem, rows = reference
    audit = tmp_path / "audit.txt"
    out = tmp_path / "s.parquet"
    command = [sys.executable, "-m", "pretwist.cli", "sweep", str(problem), "--what", "harmonic", "--out", str(out),
               "--workers", "1"]  # fmt: skip
    env = {**os.environ, AUDIT_ENV: str(audit)}
    first = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, preexec_fn=as_from_a_terminal
    )
    checkpoint = checkpoint_path(out)
    deadline = time.monotonic() + 60
    while (not checkpoint.exists() or checkpoint.read_text().count("\n") < 40) and time.monotonic() < deadline:
        time.sleep(0.005)
    first.send_signal(signal.SIGINT)
    _, err = first.communicate(timeout=60)
    assert first.returncode == 130
    assert err.startswith("error: interrupted: ") and "rerun the same command to resume" in err
    assert len(err.strip().splitlines()) == 1 and not out.exists()
    done_before = checkpoint.read_text().count("\n") - 1
    assert 40 <= done_before < 180
    second = subprocess.run(command, capture_output=True, text=True, env=env, timeout=120)
    assert second.returncode == 0, second.stderr
    assert f"{180 - done_before} computed" in second.stdout and f"{done_before} from the checkpoint" in second.stdout
    computed = audit.read_text().split()
    assert len(computed) == 180 and len(set(computed)) == 180  # none twice
    assert _read_csv(tmp_path / "s.csv") == rows
    # a third run recomputes nothing
    third = subprocess.run(command, capture_output=True, text=True, env=env, timeout=120)
    assert third.returncode == 0 and "0 computed" in third.stdout and len(audit.read_text().split()) == 180


def test_a_checkpoint_of_another_sweep_is_refused(tmp_path, capsys) -> None:
    problem = tmp_path / "m.toml"
    problem.write_text(UNIFORM_B + "[sweep]\nB = [1, 2]\n")
    out = tmp_path / "m.parquet"
    checkpoint_path(out).write_text(json.dumps({"sweep": "0" * 64, "cases": 2, "format": 1}) + "\n")
    assert main(["sweep", str(problem), "--what", "modes", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: checkpoint = ") and "--fresh" in err


def test_a_response_sweep_is_linear_in_its_input_and_equals_the_response_command(tmp_path, capsys) -> None:
    """Table 1's moving hinge F6 = a·0.01τ² for a = 1 and 2.5: the a = 2.5 rows are 2.5 times the
    a = 1 rows (the response is linear in the input), and a = 1 equals `pretwist response`."""
    table1 = (EXAMPLES / "table1.toml").read_text()
    problem = tmp_path / "t.toml"
    problem.write_text(table1.replace('"0.01*tau**2"', '"a*0.01*tau**2"') + "\n[sweep]\na = [1.0, 2.5]\n")
    assert main(["sweep", str(problem), "--what", "response", "--at", "0.25,0.5", "--tau", "0.5,1.5,2.5",
                 "--out", str(tmp_path / "t.parquet")]) == 0  # fmt: skip
    capsys.readouterr()
    rows = _read_csv(tmp_path / "t.csv")
    assert len(rows) == 12 and [r["tau"] for r in rows[:6]] == ["0.5", "0.5", "1.5", "1.5", "2.5", "2.5"]
    one = np.array([float(r["W"]) for r in rows if r["a"] == "1.0"])
    scaled = np.array([float(r["W"]) for r in rows if r["a"] == "2.5"])
    # the same modes serve both (the truncation is relative): linear to round-off, measured 9e-14
    np.testing.assert_allclose(scaled, 2.5 * one, rtol=1e-12, atol=1e-12 * np.max(np.abs(one)))
    reference = tmp_path / "table1.toml"
    reference.write_text(table1)
    assert main(["response", str(reference), "--xi", "0.25,0.5", "--tau", "0.5,1.5,2.5", "--json"]) == 0
    direct = np.array(json.loads(capsys.readouterr().out)["W"]).ravel()
    np.testing.assert_array_equal(one, direct)  # the same solver, the same numbers


def test_an_si_harmonic_sweep_is_the_closed_form_in_metres(tmp_path, capsys) -> None:
    """A tip force of F newtons at f Hz on the 2 m steel cantilever, swept over f and F:
    w(L) = F L³/(EI (bL)³)(sin bL cosh bL − cos bL sinh bL)/(1 + cos bL cosh bL), b⁴ = mω²/EI."""
    problem = tmp_path / "h.toml"
    problem.write_text(
        '[beam]\nunits = "SI"\nlength = 2.0\nEI1 = 4.2e4\nEI2 = 1.68e5\nmass = 15.7\n'
        '[ends]\nleft = "clamped"\nright = "free"\n[harmonic]\nfrequency_hz = "f"\n'
        '[[harmonic.point]]\nat = 2.0\nP = "F"\n[sweep]\nf = [2.0, 3.0, 30.0]\nF = [100.0, -40.0]\n'
    )
    assert main(["sweep", str(problem), "--what", "harmonic", "--out", str(tmp_path / "h.csv")]) == 0
    capsys.readouterr()
    rows = _read_csv(tmp_path / "h.csv")
    assert len(rows) == 6 and {r["x_m"] for r in rows} == {"2.0"}
    ei, m, length = 4.2e4, 15.7, 2.0
    for r in rows:
        force, omega = float(r["F"]), 2 * math.pi * float(r["f"])
        bl = (m * omega**2 / ei) ** 0.25 * length
        tip = force * length**3 / (ei * bl**3) * (math.sin(bl) * math.cosh(bl) - math.cos(bl) * math.sinh(bl))
        tip /= 1 + math.cos(bl) * math.cosh(bl)
        assert float(r["W_m"]) == pytest.approx(tip, rel=1e-9) and float(r["abs_W_m"]) == pytest.approx(abs(tip))


def test_a_root_spring_swept_from_1e_minus_8_to_1e8(tmp_path, capsys) -> None:
    """Root rotational springs k in both planes, from 1e-8 to 1e8, tip free: Λ1 rises monotonically
    from the spring-hinged rigid rotation, Λ² ≈ 3k (k → 0), to the cantilever's 1.8751² (k → ∞)."""
    text = '[beam]\nByy = 1\nBzz = 1\n[ends]\nbeta = ["k", inf, "k", inf, 0, 0, 0, 0]\n'
    summary, rows = _modes_sweep(tmp_path, text + "[sweep]\nk = [1e-8, 1e-4, 1.0, 1e4, 1e8]\n", 1, capsys)
    assert "0 failed" in summary
    first = np.array([float(r["frequency"]) for r in rows])
    assert np.all(np.diff(first) > 0)
    assert first[0] == pytest.approx(math.sqrt(3e-8), rel=1e-7)  # Λ² = 3k (1 − O(k))
    assert first[-1] == pytest.approx(ROOT**2, rel=1e-7)  # the clamped limit, 1/k away
