"""Parameter studies: one problem file, a ``[sweep]`` table of parameter values, one tidy table out.

A problem file names parameters inside its expressions and values, for example
``twist = "shape*Phi"``; the ``[sweep]`` table gives each name its values::

    [sweep]
    combine = "grid"                        # or "zip"
    Phi = {start = 0, stop = 3.14159, num = 181}
    shape = ["xi", "xi**2", "xi*(2 - xi)"]  # a list: numbers, or expressions
    k = {distribution = "normal", mean = 1e3, std = 50, samples = 20, seed = 7}

``grid`` takes the product of the names' values (the first name varies slowest), ``zip``
takes them side by side (equal lengths).  Each case binds the names by substituting tokens
in the file's strings: a string that *is* a name becomes its value (so numeric fields such
as ``[rotation] rpm = "rpm"`` take a number), and a name inside an expression becomes
``(value)``.  The text is never evaluated: the bound problem goes through the same
validation as any problem file (:func:`pretwist.problem.parse_problem`).

Cases run on Dask (:mod:`distributed`): by default on a :class:`~distributed.LocalCluster`
of worker processes on this machine (with no dashboard), or on an existing scheduler, whose
address is checked first: within :data:`SCHEDULER_TIMEOUT` seconds it must answer as a Dask
scheduler.  Each case has its own task
key (its index and the sweep's fingerprint), so equal parameter values never merge.  Results
are appended, as they arrive, to a checkpoint beside the output (JSON lines, one per case); a
rerun of the same command skips the cases already there, so an interrupted sweep resumes and
recomputes none of them; while a sweep runs, a lock file beside the checkpoint
(``results.checkpoint.jsonl.lock``, with its PID) makes a second sweep on the same output stop
with an error instead of computing every case again.  A worker that dies costs only its cases, which the scheduler runs
again (Dask's own re-execution of lost tasks, and ``retries`` for tasks that raise).  A case
whose problem is inadmissible or whose solver fails is a failed row with its message.
"""

from __future__ import annotations

import contextlib
import hashlib
import itertools
import json
import math
import os
import re
import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ._cli_support import check_output, progress_bar, write_atomically
from .errors import ConvergenceError, InvalidInputError, PretwistError
from .expressions import FUNCTIONS
from .problem import Problem, parse_problem, read_problem_data
from .units import Scaling

__all__ = ["Sweep", "parse_sweep", "bind_parameters", "SweepJob", "SweepReport", "run_sweep", "checkpoint_path"]

Value = float | str

#: The largest number of cases one sweep may have.
MAX_CASES = 1_000_000
#: Keys of [sweep] that are settings, not parameter names.
_SETTINGS = {"combine"}
#: Names a parameter may not take: the variables and constants of expressions, and the functions.
_RESERVED = {"xi", "x", "tau", "t", "pi", "e", *FUNCTIONS}
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_DISTRIBUTIONS = {"uniform": ("low", "high"), "normal": ("mean", "std"), "lognormal": ("mean", "sigma")}
#: Retries of a task that raised (a lost worker's tasks are re-run by the scheduler itself).
TASK_RETRIES = 2
#: Seconds to wait for a scheduler given by address: its name resolved, the connection made and
#: its greeting read, all within this one deadline.
SCHEDULER_TIMEOUT = 5.0
#: The largest greeting accepted from a scheduler (a Dask handshake is about 60 bytes).
_GREETING_LIMIT = 1 << 16
#: Environment variable naming a file to which every computed case appends its key (auditing).
AUDIT_ENV = "PRETWIST_SWEEP_AUDIT"
_FORMAT = 1  # the checkpoint's row format
_FLUSH_SECONDS = 0.2  # the longest a finished case waits in the checkpoint's buffer
#: The local cluster's settings.  Cases are short (about 10 ms for a Fig. 2 harmonic case) and
#: independent, so the scheduler sends each worker its share at once instead of queueing them
#: (worker-saturation), there is nothing to steal, and the statistical profiler and the monitors
#: would only take CPU from the cases on a small machine.
#:
#: No dashboard: distributed's scheduler opens its HTTP server whatever it is told (even with
#: ``dashboard_address=None`` it listens on port 8787, and a second cluster then warns that the
#: port is in use; dask/distributed#7207), and no option or config key stops it
#: (``distributed.dashboard.link`` only formats the link it prints).  So the cluster is given no
#: dashboard (``dashboard=False``: no Bokeh application), its HTTP servers no routes (they serve
#: nothing), and the scheduler's server an ephemeral port on the loopback interface
#: (``127.0.0.1:0``; ``":0"`` would listen on every interface), where it collides with nothing.
_LOCAL_CONFIG = {
    "distributed.scheduler.worker-saturation": float("inf"),
    "distributed.scheduler.work-stealing": False,
    "distributed.worker.profile.enabled": False,
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.scheduler.http.routes": [],
    "distributed.worker.http.routes": [],
}
#: The scheduler's HTTP server (which cannot be switched off): loopback, any free port.
_LOCAL_HTTP_ADDRESS = "127.0.0.1:0"


# --- describing a sweep --------------------------------------------------------------------------


@dataclass(frozen=True)
class Sweep:
    """The parameter names and the values of every case, ``cases[i][j]`` of ``names[j]``.

    Examples
    --------
    >>> s = parse_sweep({"a": [1, 2], "b": [3, 4], "combine": "zip"})
    >>> len(s), s.values(1)
    (2, {'a': 2.0, 'b': 4.0})
    """

    names: tuple[str, ...]
    cases: tuple[tuple[Value, ...], ...]
    combine: str = "grid"

    def values(self, index: int) -> dict[str, Value]:
        """The parameters of case ``index``, by name."""
        return dict(zip(self.names, self.cases[index], strict=True))

    def __len__(self) -> int:
        return len(self.cases)


def parse_sweep(table: Mapping[str, Any]) -> Sweep:
    """The [sweep] table as a :class:`Sweep`.

    Parameters
    ----------
    table
        The [sweep] table.

    Returns
    -------
    Sweep

    Examples
    --------
    >>> s = parse_sweep({"Phi": {"start": 0, "stop": 1, "num": 3}, "shape": ["xi", "xi**2"]})
    >>> s.names, len(s), s.values(1)
    (('Phi', 'shape'), 6, {'Phi': 0.0, 'shape': 'xi**2'})
    >>> parse_sweep({"a": [1, 2], "b": [3, 4], "combine": "zip"}).cases
    ((1.0, 3.0), (2.0, 4.0))
    """
    if not isinstance(table, Mapping):
        raise InvalidInputError("sweep", table, "a [sweep] table of parameter names and their values")
    combine = table.get("combine", "grid")
    if combine not in ("grid", "zip"):
        raise InvalidInputError("sweep.combine", combine, '"grid" (every combination) or "zip" (side by side)')
    names = tuple(k for k in table if k not in _SETTINGS)
    if not names:
        raise InvalidInputError("sweep", dict(table), "at least one parameter name with its values")
    columns = []
    for name in names:
        if not _NAME.match(name) or name in _RESERVED:
            allowed = f"an identifier other than {', '.join(sorted(_RESERVED))}"
            raise InvalidInputError(f"sweep.{name}", name, allowed)
        columns.append(_values(table[name], f"sweep.{name}"))
    if combine == "zip":
        lengths = {len(c) for c in columns}
        if len(lengths) > 1:
            counts = ", ".join(f"{n}: {len(c)}" for n, c in zip(names, columns, strict=True))
            raise InvalidInputError("sweep.combine", "zip", f"names of equal lengths to zip (here {counts})")
        cases = tuple(zip(*columns, strict=True))
        if len(cases) > MAX_CASES:
            raise InvalidInputError("sweep", f"{len(cases)} cases", f"at most {MAX_CASES} cases")
    else:
        total = math.prod(len(c) for c in columns)
        if total > MAX_CASES:
            raise InvalidInputError("sweep", f"{total} cases", f"at most {MAX_CASES} cases")
        cases = tuple(itertools.product(*columns))
    return Sweep(names=names, cases=cases, combine=combine)


def _values(spec: Any, where: str) -> tuple[Value, ...]:
    """One name's values: a list, a range {start, stop, num}, or samples of a distribution."""
    if isinstance(spec, list):
        if not spec:
            raise InvalidInputError(where, spec, "a non-empty list of numbers or expressions")
        return tuple(_value(v, where) for v in spec)
    if not isinstance(spec, Mapping):
        raise InvalidInputError(where, spec, "a list, a range {start, stop, num} or {distribution, ..., samples, seed}")
    if "distribution" in spec:
        return _samples(spec, where)
    keys = set(spec)
    if keys != {"start", "stop", "num"}:
        raise InvalidInputError(where, dict(spec), "a range {start = ..., stop = ..., num = ...}")
    start, stop = (_number(spec[k], f"{where}.{k}") for k in ("start", "stop"))
    num = spec["num"]
    if isinstance(num, bool) or not isinstance(num, int) or not 1 <= num <= MAX_CASES:
        raise InvalidInputError(f"{where}.num", num, f"a whole number of values from 1 to {MAX_CASES}")
    return tuple(float(v) for v in np.linspace(start, stop, num))


def _samples(spec: Mapping[str, Any], where: str) -> tuple[float, ...]:
    kind = spec["distribution"]
    if kind not in _DISTRIBUTIONS:
        raise InvalidInputError(f"{where}.distribution", kind, f"one of {', '.join(sorted(_DISTRIBUTIONS))}")
    first, second = _DISTRIBUTIONS[kind]
    expected = {"distribution", first, second, "samples", "seed"}
    if set(spec) != expected:
        raise InvalidInputError(where, dict(spec), f"the keys {', '.join(sorted(expected))}")
    a, b = _number(spec[first], f"{where}.{first}"), _number(spec[second], f"{where}.{second}")
    samples, seed = spec["samples"], spec["seed"]
    if isinstance(samples, bool) or not isinstance(samples, int) or not 1 <= samples <= MAX_CASES:
        raise InvalidInputError(f"{where}.samples", samples, f"a whole number of samples from 1 to {MAX_CASES}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InvalidInputError(f"{where}.seed", seed, "a whole number >= 0 (the same seed gives the same samples)")
    if kind == "uniform" and not a < b:
        raise InvalidInputError(f"{where}.high", b, f"greater than low = {a!r}")
    if kind != "uniform" and b < 0:
        raise InvalidInputError(f"{where}.{second}", b, ">= 0")
    rng = np.random.default_rng(seed)
    if kind == "uniform":
        drawn = rng.uniform(a, b, samples)
    elif kind == "normal":
        drawn = rng.normal(a, b, samples)
    else:
        drawn = rng.lognormal(a, b, samples)
    return tuple(float(v) for v in drawn)


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InvalidInputError(where, value, "a finite number")
    return float(value)


def _value(value: Any, where: str) -> Value:
    if isinstance(value, str):
        if not value.strip():
            raise InvalidInputError(where, value, "a number or a non-empty expression")
        return value
    return _number(value, where)


# --- binding a case ----------------------------------------------------------------------------


def bind_parameters(data: Mapping[str, Any], values: Mapping[str, Value]) -> tuple[dict[str, Any], set[str]]:
    """The problem ``data`` with the parameters of one case substituted, and the names used.

    A string equal to a name becomes the value itself; a name inside a longer string becomes
    ``(value)`` (numbers by their exact repr).  Only whole identifier tokens match, so ``Phi``
    does not touch ``Phi2`` or the exponent of ``1e5``.  The title is left as it is.

    Parameters
    ----------
    data
        The problem file's data.
    values
        The case's parameter values by name.

    Returns
    -------
    (bound, used)
        The substituted data and the names that occurred.

    Examples
    --------
    >>> bound, used = bind_parameters({"beam": {"twist": "Phi*xi", "M": "m"}}, {"Phi": 0.5, "m": 2.0})
    >>> bound, sorted(used)
    ({'beam': {'twist': '(0.5)*xi', 'M': 2.0}}, ['Phi', 'm'])
    """
    used: set[str] = set()
    pattern = re.compile(r"(?<![\w.])(" + "|".join(re.escape(n) for n in values) + r")(?!\w)") if values else None

    def spelled(value: Value) -> str:
        return f"({value!r})" if isinstance(value, float) else f"({value})"

    def walk(node: Any) -> Any:
        if isinstance(node, Mapping):
            return {k: walk(v) for k, v in node.items()}
        if isinstance(node, list):
            return [walk(v) for v in node]
        if isinstance(node, str) and pattern is not None:
            if node.strip() in values:
                used.add(node.strip())
                return values[node.strip()]

            def replace(match: re.Match[str]) -> str:
                used.add(match.group(1))
                return spelled(values[match.group(1)])

            return pattern.sub(replace, node)
        return node

    bound = {k: (v if k == "title" else walk(v)) for k, v in data.items() if k != "sweep"}
    return bound, used


# --- the job and its cases -------------------------------------------------------------------------

#: The output columns of each kind of sweep, dimensionless and SI: (name, type).
_OUTPUTS = {
    "modes": (("mode", "int"), ("label", "str"), ("flap_fraction", "float"), ("frequency", "float"),
              ("error_estimate", "float")),
    "harmonic": (("xi", "float"), ("W", "float"), ("V", "float"), ("W_cos", "float"), ("V_cos", "float"),
                 ("abs_W", "float"), ("abs_V", "float")),
    "response": (("tau", "float"), ("xi", "float"), ("W", "float"), ("V", "float")),
}  # fmt: skip
_SI_OUTPUTS = {
    "modes": (("mode", "int"), ("label", "str"), ("flap_fraction", "float"), ("frequency_hz", "float"),
              ("error_estimate_hz", "float")),
    "harmonic": (("x_m", "float"), ("W_m", "float"), ("V_m", "float"), ("W_cos_m", "float"), ("V_cos_m", "float"),
                 ("abs_W_m", "float"), ("abs_V_m", "float")),
    "response": (("t_s", "float"), ("x_m", "float"), ("W_m", "float"), ("V_m", "float")),
}  # fmt: skip


@dataclass(frozen=True)
class SweepJob:
    """What every case computes: the problem file's data, the kind of output, and its options.

    ``what`` is ``"modes"`` (``count`` frequencies), ``"harmonic"`` (amplitudes at ``stations``)
    or ``"response"`` (W and V at ``stations`` and ``times``: τ, or seconds in SI problems).
    ``options`` go to the typed problem (tolerances, methods).

    Examples
    --------
    >>> data = {"beam": {"Byy": "B", "Bzz": "B"}, "ends": {"left": "clamped", "right": "free"}}
    >>> job = SweepJob(data=data, sweep=parse_sweep({"B": [1.0, 4.0]}), what="modes", count=1)
    >>> job.task(1).data["beam"], len(job.fingerprint())
    ({'Byy': 4.0, 'Bzz': 4.0}, 64)
    """

    data: Mapping[str, Any]
    sweep: Sweep
    what: str
    count: int = 6
    stations: tuple[float, ...] = (1.0,)
    times: tuple[float, ...] = ()
    options: Mapping[str, Any] = field(default_factory=dict)
    base: str | None = None

    def fingerprint(self) -> str:
        """A digest of everything that decides the results (a checkpoint belongs to one)."""
        payload = json.dumps(
            [_FORMAT, dict(self.data), self.sweep.names, self.sweep.cases, self.what, self.count,
             self.stations, self.times, dict(self.options)],
            sort_keys=True, default=str,
        )  # fmt: skip
        return hashlib.sha256(payload.encode()).hexdigest()

    def task(self, index: int) -> CaseTask:
        """Case ``index`` with its parameters bound: data, not yet validated (cheap, on the client)."""
        bound, _ = bind_parameters(self.data, self.sweep.values(index))
        return CaseTask(
            index=index, data=bound, base=self.base, what=self.what, count=self.count, stations=self.stations,
            times=self.times, options=dict(self.options),
        )  # fmt: skip

    def columns(self) -> tuple[tuple[str, str], ...]:
        """The output columns of this sweep's rows (SI columns when the problem is in SI)."""
        si = isinstance(self.data.get("beam"), Mapping) and "units" in self.data["beam"]
        return (_SI_OUTPUTS if si else _OUTPUTS)[self.what]


@dataclass(frozen=True)
class CaseTask:
    """One case as it travels to a worker: the bound problem data and what to compute.

    The worker validates it (:func:`pretwist.problem.parse_problem`), so the client only
    substitutes parameters; a file that it reads (a ``table = "blade.csv"``) must be readable
    at the same path on the workers.
    """

    index: int
    data: Mapping[str, Any]
    base: str | None
    what: str
    count: int
    stations: tuple[float, ...]
    times: tuple[float, ...]
    options: Mapping[str, Any]

    def problem(self) -> Problem:
        """The case's problem, validated."""
        return parse_problem(self.data, base=None if self.base is None else Path(self.base))

    def typed(self) -> tuple[Any, Scaling | None]:
        """The typed problem that solves the case, and the problem's SI scaling (or None)."""
        problem = self.problem()
        scaling = problem.scaling
        options = dict(self.options)
        if self.what == "modes":
            typed: Any = problem.modal_problem(
                self.count, method=options.get("method", "galerkin"), tolerance=options.get("tolerance", 1e-11)
            )
        elif self.what == "harmonic":
            typed = problem.harmonic_problem(**options)
        else:
            tau = np.asarray(self.times) if scaling is None else scaling.tau(np.asarray(self.times))
            typed = problem.transient_problem(tuple(float(t) for t in tau), **options)
        return typed, scaling


@dataclass(frozen=True)
class CaseOutcome:
    """A case's rows (output columns only), or its error message."""

    index: int
    rows: tuple[tuple[Any, ...], ...] = ()
    error: str = ""


def solve_case(task: CaseTask) -> CaseOutcome:
    """Solve one case (on a worker).  A pretwist error (inadmissible parameters, a solver that
    cannot meet its tolerance, an unstable rotor) is the case's outcome, not a crash.

    Examples
    --------
    >>> data = {"beam": {"Byy": 1, "Bzz": 1, "M": "1 - a*xi"}, "ends": {"left": "clamped", "right": "free"}}
    >>> job = SweepJob(data=data, sweep=parse_sweep({"a": [2.0]}), what="modes", count=1)
    >>> solve_case(job.task(0)).error.split(":")[0]  # M < 0 beyond ξ = 0.5: a failed case, not a crash
    'InvalidInputError'
    """
    try:
        typed, scaling = task.typed()
        rows = _rows(task, typed, scaling)
    except PretwistError as exc:
        kind = "not converged" if isinstance(exc, ConvergenceError) else type(exc).__name__
        outcome = CaseOutcome(task.index, error=f"{kind}: {' '.join(str(exc).split())}")
    else:
        outcome = CaseOutcome(task.index, rows=rows)
    audit = os.environ.get(AUDIT_ENV)
    if audit:  # one short line per computed case, appended (O_APPEND keeps lines whole)
        with open(audit, "a", encoding="utf-8") as handle:
            handle.write(f"{task.index}\n")
    return outcome


def _rows(task: CaseTask, typed: Any, scaling: Scaling | None) -> tuple[tuple[Any, ...], ...]:
    with np.errstate(all="ignore"):
        result = typed.solve()
    length = 1.0 if scaling is None else scaling.length
    xi = np.asarray(task.stations)
    if task.what == "modes":
        from .identification import flap_fractions, mode_labels

        fractions = flap_fractions(result)
        labels = mode_labels(fractions)
        scale = 1.0 if scaling is None else float(scaling.hertz(1.0))
        return tuple(
            (k + 1, labels[k], float(fractions[k]), float(result.frequencies[k]) * scale,
             float(result.error_estimate[k]) * scale)
            for k in range(result.count)
        )  # fmt: skip
    if task.what == "harmonic":
        w, v = result.amplitudes(xi)
        return tuple(
            (float(x) * length, float(w[j].real) * length, float(v[j].real) * length, float(w[j].imag) * length,
             float(v[j].imag) * length, float(abs(w[j])) * length, float(abs(v[j])) * length)
            for j, x in enumerate(xi)
        )  # fmt: skip
    w, v = result.displacements(xi)
    return tuple(
        (float(t), float(x) * length, float(w[i, j]) * length, float(v[i, j]) * length)
        for i, t in enumerate(task.times)
        for j, x in enumerate(xi)
    )


# --- running it ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SweepReport:
    """What a run did: the cases in all, those computed now, those taken from the checkpoint,
    the failed ones, the files written, and the wall time.

    Examples
    --------
    >>> SweepReport(cases=3, computed=2, resumed=1, failed=0, outputs=("r.parquet", "r.csv"), seconds=1.0,
    ...             workers=2).to_dict()["resumed"]
    1
    """

    cases: int
    computed: int
    resumed: int
    failed: int
    outputs: tuple[str, ...]
    seconds: float
    workers: int

    def to_dict(self) -> dict[str, object]:
        return {
            "cases": self.cases, "computed": self.computed, "resumed": self.resumed, "failed": self.failed,
            "outputs": list(self.outputs), "seconds": self.seconds, "workers": self.workers,
        }  # fmt: skip


def checkpoint_path(out: str | Path) -> Path:
    """The checkpoint beside the output ``results.parquet``: ``results.checkpoint.jsonl``.

    Parameters
    ----------
    out
        The sweep's output file.

    Returns
    -------
    Path

    Examples
    --------
    >>> checkpoint_path("out/results.parquet").name
    'results.checkpoint.jsonl'
    """
    target = Path(out)
    return target.with_name(target.stem + ".checkpoint.jsonl")


def _twin_paths(out: str | Path) -> tuple[Path, Path]:
    """The Parquet and CSV files of the output ``out`` (its suffix picks which one it names)."""
    target = Path(out)
    stem = target.with_suffix("") if target.suffix in (".parquet", ".csv") else target
    return stem.with_name(stem.name + ".parquet"), stem.with_name(stem.name + ".csv")


def run_sweep(
    job: SweepJob,
    out: str | Path,
    *,
    scheduler: str | None = None,
    workers: int | None = None,
    progress: bool | None = None,
    fresh: bool = False,
) -> SweepReport:
    """Run every case of ``job`` not yet in the checkpoint beside ``out`` and write the table.

    ``scheduler`` is the address of a running Dask scheduler (``tcp://host:8786``); without it
    a local cluster of ``workers`` processes (default: one per core) is started and stopped.
    ``progress`` shows a bar on stderr (default: when stderr is a terminal).  ``fresh``
    discards an existing checkpoint.  Writes ``out`` (Parquet or CSV by its suffix) and its
    twin of the other format, each atomically.  On KeyboardInterrupt the cases in flight are
    collected into the checkpoint before the interrupt is raised again.

    Parameters
    ----------
    job
        The sweep (:func:`load_sweep_job`).
    out
        ``results.parquet`` (or ``.csv``); its twin and its checkpoint go beside it.
    scheduler
        A Dask scheduler's address, or None for a local cluster.
    workers
        Local worker processes (default: one per core).
    progress
        Show a progress bar (default: on a terminal).
    fresh
        Discard an existing checkpoint.

    Returns
    -------
    SweepReport

    Examples
    --------
    A run starts a local cluster (a few seconds), so it is shown, not run here::

        job = load_sweep_job("examples/problems/fig2_sweep.toml", "harmonic")
        report = run_sweep(job, "fig2.parquet")   # fig2.parquet, fig2.csv, fig2.checkpoint.jsonl

    The cases themselves are plain functions of their data:

    >>> data = {"beam": {"Byy": "B", "Bzz": "B"}, "ends": {"left": "clamped", "right": "free"}}
    >>> job = SweepJob(data=data, sweep=parse_sweep({"B": [4.0]}), what="modes", count=1)
    >>> round(solve_case(job.task(0)).rows[0][3], 8)  # Λ1 = 1.8751² √B
    7.03203054
    """
    started = time.perf_counter()
    parquet, csv_path = _twin_paths(out)
    for target in (parquet, csv_path):
        check_output(target, "--out")
    _require_modules()
    checkpoint = checkpoint_path(out)
    fingerprint = job.fingerprint()
    with _CheckpointLock(checkpoint, out):  # one sweep at a time on a checkpoint
        return _run_locked(job, checkpoint, fingerprint, parquet, csv_path, started, scheduler, workers, progress,
                           fresh)  # fmt: skip


def _run_locked(
    job: SweepJob,
    checkpoint: Path,
    fingerprint: str,
    parquet: Path,
    csv_path: Path,
    started: float,
    scheduler: str | None,
    workers: int | None,
    progress: bool | None,
    fresh: bool,
) -> SweepReport:
    """:func:`run_sweep` once it holds the checkpoint's lock."""
    if fresh:
        checkpoint.unlink(missing_ok=True)
    done = _read_checkpoint(checkpoint, fingerprint, len(job.sweep))
    resumed = len(done)
    todo = [i for i in range(len(job.sweep)) if i not in done]
    computed = 0
    n_workers = 0
    if todo:
        first = job.task(todo[0])
        first.typed()  # the first case validates the file: its errors are the user's, not a failed row
        with _client(scheduler, workers) as client, _Checkpoint(checkpoint, fingerprint, len(job.sweep)) as log:
            n_workers = len(client.scheduler_info().get("workers", {}))
            bar = progress_bar(len(job.sweep), unit="case", show=progress, initial=resumed)
            runner = _Runner(client, job, todo, first, fingerprint)

            def record(outcome: CaseOutcome) -> None:
                nonlocal computed
                log.write(outcome)
                done[outcome.index] = outcome
                computed += 1
                bar.update(1)

            try:
                for outcome in runner.outcomes():
                    record(outcome)
            except KeyboardInterrupt:
                for outcome in runner.drain():
                    record(outcome)
                raise KeyboardInterrupt(
                    f"interrupted: {len(done)} of {len(job.sweep)} cases are in {checkpoint}; "
                    "rerun the same command to resume"
                ) from None
            finally:
                bar.close()
    _write_table(job, done, parquet, csv_path)
    failed = sum(1 for o in done.values() if o.error)
    return SweepReport(
        cases=len(job.sweep), computed=computed, resumed=resumed, failed=failed,
        outputs=(str(parquet), str(csv_path)), seconds=time.perf_counter() - started, workers=n_workers,
    )  # fmt: skip


def _require_modules() -> None:
    import importlib.util

    missing = [m for m in ("distributed", "pyarrow") if importlib.util.find_spec(m) is None]
    if missing:
        raise InvalidInputError(
            "sweep", ", ".join(missing), "sweeps need dask.distributed and pyarrow: pip install 'pretwist[sweep]'"
        )


@contextlib.contextmanager
def _client(address: str | None, workers: int | None) -> Iterator[Any]:
    """A Dask client: on the scheduler at ``address``, or on a local cluster of ``workers``
    processes (default: one per core) started for the run and stopped after it."""
    if address is not None:
        client = _remote_client(address)
        try:
            yield client
        finally:
            with contextlib.suppress(Exception):
                client.close()
        return
    import logging
    import signal
    import threading

    import dask
    from distributed import Client, LocalCluster

    n = workers if workers is not None else max(1, os.cpu_count() or 1)
    # the workers start with SIGINT ignored (inherited through exec), so that Ctrl-C at a
    # terminal, which signals the whole process group, stops only the client: it then
    # collects the cases in flight instead of losing them with their workers
    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main_thread else None
    try:
        with dask.config.set(_LOCAL_CONFIG):
            cluster = LocalCluster(
                n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None,
                worker_dashboard_address=None, silence_logs=logging.ERROR,
                scheduler_kwargs={"dashboard": False, "dashboard_address": _LOCAL_HTTP_ADDRESS},
            )  # fmt: skip
    finally:
        if main_thread:
            signal.signal(signal.SIGINT, previous)
    client = Client(cluster)
    try:
        yield client
    finally:
        with contextlib.suppress(Exception):
            client.close()
        with contextlib.suppress(Exception):
            cluster.close()


def _remote_client(address: str) -> Any:
    """A client on the scheduler at ``address``, which is first checked by hand: within
    :data:`SCHEDULER_TIMEOUT` seconds in all, something must listen there and greet like a Dask
    server.  (distributed's own connect waits for more than its timeout when nothing listens,
    takes the first bytes of any other server for a message length, and so tries to allocate
    exabytes for an HTTP server's answer, and raises TypeError on tls:// without certificates.)"""
    from distributed import Client

    scheme, host, port = _parse_scheduler_address(address)
    context = None
    if scheme == "tls":
        from distributed.security import Security

        context = Security().get_connection_args("client").get("ssl_context")
        if context is None:
            raise InvalidInputError(
                "--scheduler", address,
                "a tcp://HOST:PORT address of a Dask scheduler; tls:// needs Dask's TLS settings "
                "(distributed.comm.tls.ca-file, .client.cert and .client.key), and none are configured",
            )  # fmt: skip
    deadline = time.monotonic() + SCHEDULER_TIMEOUT
    _probe_scheduler(address, host, port, context, deadline)
    try:
        client = Client(address if "://" in address else f"tcp://{address.strip()}", timeout=SCHEDULER_TIMEOUT)
    except Exception as exc:  # it greeted like Dask, but is not a scheduler that takes clients (a worker)
        reason = f"it is a Dask server, but not a scheduler that takes clients: {_reason(exc)}"
        raise _scheduler_error(address, reason) from None
    try:
        kind = client.scheduler_info().get("type", "Scheduler")
    except Exception as exc:
        kind = f"unknown ({_reason(exc)})"
    if kind != "Scheduler":
        with contextlib.suppress(Exception):
            client.close()
        raise _scheduler_error(address, f"it is a Dask {kind}, not a scheduler")
    return client


def _parse_scheduler_address(address: str) -> tuple[str, str, int]:
    """``tcp://HOST:PORT`` (or ``HOST:PORT``, ``[::1]:PORT``, ``tls://...``) as (scheme, host, port)."""
    allowed = "the address of a Dask scheduler, tcp://HOST:PORT (e.g. tcp://127.0.0.1:8786)"
    text = address.strip()
    scheme, sep, rest = text.partition("://")
    scheme = scheme.lower() if sep else "tcp"
    if not sep:
        rest = text
    if scheme not in ("tcp", "tls"):
        raise InvalidInputError("--scheduler", address, f"{allowed}; {scheme}:// is not supported")
    match = re.fullmatch(r"\[([0-9A-Fa-f:.%\w]+)\]:(\d{1,5})|([^\s:/\[\]@?#]+):(\d{1,5})", rest)
    if match is None:
        raise InvalidInputError("--scheduler", address, allowed)
    host = match.group(1) or match.group(3)
    port = int(match.group(2) or match.group(4))
    if not 1 <= port <= 65535:
        raise InvalidInputError("--scheduler", address, f"{allowed}, with a port from 1 to 65535")
    return scheme, host, port


def _reason(exc: BaseException) -> str:
    return " ".join(str(exc).split())[:200] or type(exc).__name__


def _scheduler_error(address: str, reason: str) -> InvalidInputError:
    return InvalidInputError("--scheduler", address, f"the address of a running Dask scheduler ({reason})")


def _probe_scheduler(address: str, host: str, port: int, context: Any, deadline: float) -> None:
    """Raise InvalidInputError unless a Dask server at (host, port) greets within the deadline.

    A Dask server speaks first: on accepting a connection it sends its handshake, a message
    length (8 bytes), the frame count and lengths, and a msgpack map of its settings.  Nothing
    is sent to it, and nothing longer than :data:`_GREETING_LIMIT` is read.
    """
    import socket
    import ssl
    import struct
    import threading

    waited = f"{SCHEDULER_TIMEOUT:g} s"
    found: dict[str, Any] = {}

    def resolve() -> None:  # getaddrinfo has no timeout of its own
        try:
            found["infos"] = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
        except OSError as exc:
            found["error"] = exc

    resolver = threading.Thread(target=resolve, name="pretwist-resolve", daemon=True)
    resolver.start()
    resolver.join(max(0.0, deadline - time.monotonic()))
    if "error" in found:
        raise _scheduler_error(address, f"the host {host!r} is not known: {_reason(found['error'])}")
    if "infos" not in found:
        raise _scheduler_error(address, f"the host {host!r} was not resolved within {waited}")

    def left() -> float:
        return deadline - time.monotonic()

    sock: socket.socket | None = None
    refused = False
    pause = 0.05
    while sock is None and left() > 0:
        for family, kind, proto, _, where in found["infos"]:
            if left() <= 0:
                break
            attempt = socket.socket(family, kind, proto)
            attempt.settimeout(left())
            try:
                attempt.connect(where)
            except ConnectionRefusedError:
                refused = True
                attempt.close()
            except OSError as exc:
                attempt.close()
                if not isinstance(exc, TimeoutError):
                    raise _scheduler_error(address, f"the connection failed: {_reason(exc)}") from None
            else:
                sock = attempt
                break
        if sock is None and left() > 0:  # a scheduler may be starting: try again until the deadline
            time.sleep(min(pause, max(0.0, left())))
            pause = min(2 * pause, 0.5)
    if sock is None:
        if refused:
            raise _scheduler_error(address, f"nothing listens there: the connection was refused for {waited}")
        raise _scheduler_error(address, f"no answer within {waited}")
    not_dask = "so it is not a Dask scheduler"
    try:
        if context is not None:
            sock.settimeout(max(left(), 0.001))
            try:
                sock = context.wrap_socket(sock, server_hostname=host)
            except (ssl.SSLError, OSError) as exc:
                raise _scheduler_error(address, f"the TLS handshake failed: {_reason(exc)}") from None

        def receive(count: int) -> bytes:
            data = b""
            while len(data) < count:
                if left() <= 0:
                    raise TimeoutError
                sock.settimeout(left())
                chunk = sock.recv(count - len(data))
                if not chunk:
                    raise ConnectionResetError("closed")
                data += chunk
            return data

        head = b""
        try:
            head = receive(8)
            (length,) = struct.unpack("=Q", head)
            if not 16 <= length <= _GREETING_LIMIT:
                raise ValueError(head)
            body = receive(length)
        except TimeoutError:
            raise _scheduler_error(address, f"it accepted the connection but sent no Dask greeting in {waited}, "
                                            f"{not_dask}") from None  # fmt: skip
        except ValueError:
            with contextlib.suppress(OSError):  # a little more of what it sent, to name it
                sock.settimeout(0.2)
                head += sock.recv(40)
            shown = head[:40].decode("ascii", "backslashreplace")
            raise _scheduler_error(address, f"it answered {shown!r}..., {not_dask}") from None
        except OSError as exc:
            detail = "closed the connection" if isinstance(exc, ConnectionResetError) else _reason(exc)
            raise _scheduler_error(address, f"it {detail} without a Dask greeting, {not_dask}") from None
        if not _is_dask_greeting(body):
            raise _scheduler_error(address, f"it answered {head[:8] + body[:32]!r}..., {not_dask}")
    finally:
        sock.close()


def _is_dask_greeting(body: bytes) -> bool:
    """Whether ``body`` (after the length) is a Dask handshake: frames whose first is a msgpack
    map of settings such as ``compression`` and ``pickle-protocol``."""
    import importlib
    import struct

    msgpack = importlib.import_module("msgpack")  # distributed's wire format (untyped)
    try:
        (count,) = struct.unpack_from("=Q", body)
        if not 1 <= count <= 64:
            return False
        lengths = struct.unpack_from(f"={count}Q", body, 8)
        start = 8 * (1 + count)
        first = body[start : start + lengths[0]]
        if len(first) != lengths[0]:
            return False
        settings = msgpack.unpackb(first, raw=False, strict_map_key=False)  # bounded: at most _GREETING_LIMIT bytes
    except Exception:
        return False
    return isinstance(settings, dict) and bool({"compression", "python", "pickle-protocol"} & set(settings))


class _Runner:
    """The cases ``todo`` on the client, a bounded number in flight (each bound just before it is
    submitted, so a sweep of a million cases holds only its window), outcomes as they finish."""

    def __init__(self, client: Any, job: SweepJob, todo: Sequence[int], first: CaseTask, fingerprint: str) -> None:
        from distributed import as_completed

        self.client, self.job, self.first, self.fingerprint = client, job, first, fingerprint
        self.queue = iter(todo)
        self.pending: dict[str, tuple[int, Any]] = {}
        # results come with the completions, in batches: one future.result() per case would be
        # a round trip to the client's event loop each (measured 4 ms a case against 1.3)
        self.completed = as_completed(with_results=True, raise_errors=False)
        info = client.scheduler_info().get("workers", {})
        threads = sum(w.get("nthreads", 1) for w in info.values()) or 1
        # cases go out in chunks of one client.map each (a graph per case costs the client
        # more CPU), keeping about two chunks in flight
        self.chunk = max(16, 8 * threads)

    def outcomes(self) -> Iterator[CaseOutcome]:
        self._submit(2 * self.chunk)
        for batch in self.completed.batches():
            outcomes = [self._collect(future, result) for future, result in batch]
            if len(self.pending) < self.chunk:
                self._submit(self.chunk)
            yield from outcomes

    def drain(self, timeout: float = 20.0) -> Iterator[CaseOutcome]:
        """After an interrupt: submit nothing more, and collect the cases in flight that finish
        within ``timeout`` seconds (they are usually short), so that none is computed twice."""
        from distributed import wait

        futures = [future for _, future in self.pending.values()]
        with contextlib.suppress(Exception):  # a timeout or a dying cluster: keep what finished
            wait(futures, timeout=timeout)
        for future in futures:
            if future.key in self.pending and future.status == "finished":
                yield self._collect(future, future.result())

    def _submit(self, count: int) -> None:
        """Submit the next ``count`` cases, each with its own task key."""
        indices = list(itertools.islice(self.queue, count))
        if not indices:
            return
        tasks = [self.first if i == self.first.index else self.job.task(i) for i in indices]
        keys = [f"pretwist-{self.fingerprint[:12]}-case-{i}" for i in indices]
        for index, future in zip(
            indices, self.client.map(solve_case, tasks, key=keys, retries=TASK_RETRIES), strict=True
        ):
            self.pending[future.key] = (index, future)
            self.completed.add(future)

    def _collect(self, future: Any, result: Any) -> CaseOutcome:
        index, _ = self.pending.pop(future.key)
        future.release()
        if isinstance(result, CaseOutcome):
            return result
        # an exception: lost workers beyond Dask's allowed failures, or a bug in a case
        return CaseOutcome(index, error=f"{type(result).__name__}: {' '.join(str(result).split())[:500]}")


class _CheckpointLock:
    """An exclusive lock on a checkpoint, so that two sweeps on one ``--out`` never both compute
    every case into it: the file ``<checkpoint>.lock`` beside it, holding the owner's PID, locked
    with :func:`fcntl.flock` (where there is none, created with ``O_CREAT | O_EXCL``).

    The kernel drops a flock when its process dies, however it dies, so the lock file that a
    killed sweep leaves behind is stale by construction and the next sweep takes it over.  The
    holder removes the file when it is done; a sweep that locked a file which was meanwhile
    removed (or replaced) tries again on the new one.
    """

    def __init__(self, checkpoint: Path, out: str | Path) -> None:
        self.path = checkpoint.with_name(checkpoint.name + ".lock")
        self.checkpoint, self.out = checkpoint, out
        self.fd: int | None = None

    def __enter__(self) -> _CheckpointLock:
        try:
            import fcntl
        except ImportError:  # not POSIX
            self.fd = self._create_exclusive()
        else:
            self.fd = self._flock(fcntl)
        try:
            os.ftruncate(self.fd, 0)
            os.write(self.fd, f"{os.getpid()}\n".encode())
        except BaseException:
            self.__exit__()
            raise
        return self

    def __exit__(self, *exc: object) -> None:
        if self.fd is not None:
            with contextlib.suppress(OSError):
                self.path.unlink()  # while still holding it, so no one locks the removed file
            os.close(self.fd)
            self.fd = None

    def _flock(self, fcntl: Any) -> int:
        for _ in range(100):
            fd = self._open(os.O_RDWR | os.O_CREAT)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:  # held by another open file: another sweep
                holder = self._holder(fd)
                os.close(fd)
                raise self._held(holder) from None
            except OSError as exc:  # a file system without locks (ENOLCK)
                os.close(fd)
                raise self._unlockable(exc) from None
            try:
                current = os.stat(self.path)
            except FileNotFoundError:
                current = None
            mine = os.fstat(fd)
            if current is not None and (current.st_dev, current.st_ino) == (mine.st_dev, mine.st_ino):
                return fd
            os.close(fd)  # the holder removed it between our open and our lock: again, on the new file
        raise self._held(None)

    def _create_exclusive(self) -> int:
        """Without flock: the file created with O_EXCL, and one of a dead PID removed (best
        effort: two sweeps that find the same stale file at the same instant may both start)."""
        for _ in range(3):
            try:
                return self._open(os.O_RDWR | os.O_CREAT | os.O_EXCL)
            except FileExistsError:
                try:
                    fd = self._open(os.O_RDONLY)
                except FileNotFoundError:  # its holder just removed it
                    continue
                holder = self._holder(fd)
                age = time.time() - os.fstat(fd).st_mtime
                os.close(fd)
                if (holder is None and age < 10) or (holder is not None and _alive(holder)):
                    raise self._held(holder) from None  # (no PID yet: its holder is about to write it)
                with contextlib.suppress(FileNotFoundError):
                    self.path.unlink()  # stale: its process is gone
        raise self._held(None)

    def _open(self, flags: int) -> int:
        try:
            return os.open(self.path, flags, 0o644)
        except (FileExistsError, FileNotFoundError):
            if not self.path.parent.is_dir():
                raise self._unlockable(FileNotFoundError("no such folder")) from None
            raise
        except OSError as exc:
            raise self._unlockable(exc) from None

    @staticmethod
    def _holder(fd: int) -> int | None:
        with contextlib.suppress(OSError, ValueError):
            os.lseek(fd, 0, os.SEEK_SET)
            return int(os.read(fd, 32).decode("ascii").strip())
        return None

    def _unlockable(self, exc: OSError) -> InvalidInputError:
        allowed = f"a folder where the sweep can lock its checkpoint ({self.path}: {_reason(exc)})"
        return InvalidInputError("--out", str(self.out), allowed)

    def _held(self, holder: int | None) -> InvalidInputError:
        who = f"another sweep (process {holder})" if holder is not None else "another sweep"
        return InvalidInputError(
            "--out", str(self.out),
            f"{who} holds its checkpoint {self.checkpoint} (lock file {self.path.name}): "
            "wait for it to finish, or choose another --out",
        )  # fmt: skip


def _alive(pid: int) -> bool:
    """Whether process ``pid`` exists (for the lock file where there is no flock)."""
    import importlib

    try:
        psutil = importlib.import_module("psutil")  # distributed's dependency (untyped)
    except ImportError:
        return True
    return bool(psutil.pid_exists(pid))


class _Checkpoint:
    """The checkpoint file: a header line with the sweep's fingerprint, then one line per case."""

    def __init__(self, path: Path, fingerprint: str, cases: int) -> None:
        self.path, self.fingerprint, self.cases = path, fingerprint, cases
        self.handle: Any = None
        self.flushed = 0.0

    def __enter__(self) -> _Checkpoint:
        new = not self.path.exists() or self.path.stat().st_size == 0
        self.handle = self.path.open("a", encoding="utf-8")
        if new:
            self._line({"sweep": self.fingerprint, "cases": self.cases, "format": _FORMAT})
        return self

    def write(self, outcome: CaseOutcome) -> None:
        self._line({"case": outcome.index, "rows": [list(r) for r in outcome.rows], "error": outcome.error})

    def _line(self, record: dict[str, Any]) -> None:
        self.handle.write(json.dumps(record) + "\n")
        now = time.monotonic()
        if now - self.flushed > _FLUSH_SECONDS:  # to the OS within a fraction of a second: a killed run keeps them
            self.handle.flush()
            self.flushed = now

    def __exit__(self, *exc: object) -> None:
        self.handle.flush()
        os.fsync(self.handle.fileno())
        self.handle.close()


def _read_checkpoint(path: Path, fingerprint: str, cases: int) -> dict[int, CaseOutcome]:
    """The outcomes already in the checkpoint (a torn last line, from a kill, is cut off)."""
    if not path.exists():
        return {}
    text = path.read_text(encoding="utf-8")
    lines = text.split("\n")
    complete = lines[:-1]  # the text after the last newline is a torn write
    if lines[-1]:
        with path.open("r+", encoding="utf-8") as handle:
            handle.truncate(len(text.encode()) - len(lines[-1].encode()))
    if not complete:
        return {}
    try:
        header = json.loads(complete[0])
    except json.JSONDecodeError:
        header = {}
    if header.get("sweep") != fingerprint or header.get("cases") != cases:
        raise InvalidInputError(
            "checkpoint", str(path),
            "a checkpoint of this same sweep (the problem, [sweep] or options have changed): "
            "delete it, pass --fresh, or choose another --out",
        )  # fmt: skip
    done: dict[int, CaseOutcome] = {}
    for line in complete[1:]:
        record = json.loads(line)
        index = int(record["case"])
        done[index] = CaseOutcome(index, rows=tuple(tuple(r) for r in record["rows"]), error=record["error"])
    return done


def _write_table(job: SweepJob, done: Mapping[int, CaseOutcome], parquet: Path, csv_path: Path) -> None:
    """The tidy table, one row per case and output, in case order: Parquet and CSV, each atomic."""
    outputs = job.columns()
    names = ["case", *job.sweep.names, "status", "error", *(n for n, _ in outputs)]
    columns: dict[str, list[Any]] = {n: [] for n in names}
    for index in sorted(done):
        outcome = done[index]
        values = job.sweep.values(index)
        rows: Sequence[Sequence[Any]] = outcome.rows if not outcome.error else [[None] * len(outputs)]
        for row in rows:
            columns["case"].append(index)
            for n in job.sweep.names:
                columns[n].append(values[n])
            columns["status"].append("failed" if outcome.error else "ok")
            columns["error"].append(outcome.error)
            for (n, _), v in zip(outputs, row, strict=True):
                columns[n].append(v)
    _write_parquet(parquet, columns, job, outputs)
    _write_csv(csv_path, names, columns)


def _write_parquet(
    path: Path, columns: Mapping[str, list[Any]], job: SweepJob, outputs: Sequence[tuple[str, str]]
) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    kinds = {"case": "int", "status": "str", "error": "str", **dict(outputs)}
    for n in job.sweep.names:
        kinds[n] = "float" if all(isinstance(v, float) for v in columns[n]) else "str"
    arrow = {"int": pa.int64(), "float": pa.float64(), "str": pa.string()}
    table = pa.table(
        {n: pa.array([v if kinds[n] != "str" or v is None else str(v) for v in values], type=arrow[kinds[n]])
         for n, values in columns.items()}
    )  # fmt: skip

    def write(tmp: Path) -> None:
        pq.write_table(table, tmp)

    write_atomically(path, write)


def _write_csv(path: Path, names: Sequence[str], columns: Mapping[str, list[Any]]) -> None:
    import csv

    def cell(v: Any) -> str:
        if v is None:
            return ""
        return repr(v) if isinstance(v, float) else str(v)

    def write(tmp: Path) -> None:
        with tmp.open("w", encoding="utf-8", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(names)
            for row in zip(*(columns[n] for n in names), strict=True):
                writer.writerow([cell(v) for v in row])

    write_atomically(path, write)


def load_sweep_job(path: str | Path, what: str, **settings: Any) -> SweepJob:
    """A problem file with its [sweep] table as a job; checks that every name is used.

    ``settings`` are :class:`SweepJob`'s ``count``, ``stations``, ``times`` and ``options``.

    Examples
    --------
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "s.toml"
    >>> text = '[beam]\\nByy = "B"\\nBzz = 1\\n[ends]\\nleft = "clamped"\\nright = "free"\\n'
    >>> _ = path.write_text(text + '[sweep]\\nB = [1, 2]\\n')
    >>> len(load_sweep_job(path, "modes").sweep)
    2
    """
    data = read_problem_data(path)
    if "sweep" not in data:
        raise InvalidInputError("sweep", None, "a sweep needs a [sweep] table of parameter names and values")
    if what not in _OUTPUTS:
        raise InvalidInputError("--what", what, "modes, harmonic or response")
    sweep = parse_sweep(data["sweep"])
    _, used = bind_parameters(data, sweep.values(0))
    for name in sweep.names:
        if name not in used:
            raise InvalidInputError(f"sweep.{name}", name, "a name that the problem uses in an expression or value")
    problem = {k: v for k, v in data.items() if k != "sweep"}
    return SweepJob(data=problem, sweep=sweep, what=what, base=str(Path(path).parent), **settings)
