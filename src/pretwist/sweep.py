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
of worker processes on this machine, or on an existing scheduler.  Each case has its own task
key (its index and the sweep's fingerprint), so equal parameter values never merge.  Results
are appended, as they arrive, to a checkpoint beside the output (JSON lines, one per case); a
rerun of the same command skips the cases already there, so an interrupted sweep resumes and
recomputes none of them.  A worker that dies costs only its cases, which the scheduler runs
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
#: Seconds to wait for a scheduler given by address.
SCHEDULER_TIMEOUT = 5.0
#: Environment variable naming a file to which every computed case appends its key (auditing).
AUDIT_ENV = "PRETWIST_SWEEP_AUDIT"
_FORMAT = 1  # the checkpoint's row format
_FLUSH_SECONDS = 0.2  # the longest a finished case waits in the checkpoint's buffer
#: The local cluster's settings.  Cases are short (about 10 ms for a Fig. 2 harmonic case) and
#: independent, so the scheduler sends each worker its share at once instead of queueing them
#: (worker-saturation), there is nothing to steal, and the statistical profiler and the monitors
#: would only take CPU from the cases on a small machine.
_LOCAL_CONFIG = {
    "distributed.scheduler.worker-saturation": float("inf"),
    "distributed.scheduler.work-stealing": False,
    "distributed.worker.profile.enabled": False,
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.worker.memory.monitor-interval": "1s",
}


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
    import logging

    from distributed import Client, LocalCluster

    if address is not None:
        try:
            client = Client(address, timeout=SCHEDULER_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as exc:
            reason = " ".join(str(exc).split())[:200] or type(exc).__name__
            waited = f"none answered within {SCHEDULER_TIMEOUT:g} s: {reason}"
            allowed = f"the address of a running Dask scheduler ({waited})"
            raise InvalidInputError("--scheduler", address, allowed) from None
        try:
            yield client
        finally:
            with contextlib.suppress(Exception):
                client.close()
        return
    import signal
    import threading

    import dask

    n = workers if workers is not None else max(1, os.cpu_count() or 1)
    # the workers start with SIGINT ignored (inherited through exec), so that Ctrl-C at a
    # terminal, which signals the whole process group, stops only the client: it then
    # collects the cases in flight instead of losing them with their workers
    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main_thread else None
    try:
        with dask.config.set(_LOCAL_CONFIG):
            cluster = LocalCluster(
                n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.ERROR
            )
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
