"""The job and its cases: what every case computes, one case as it travels to a worker, and what
it gives back (its rows, or its error); the kind of each case is looked up in :data:`KINDS`."""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import ConvergenceError, InvalidInputError, PretwistError
from ..io.problem_file import Problem, parse_problem, read_problem_data
from ..units import Scaling
from .kinds import KINDS, Columns, Kind, Rows
from .parameters import Sweep, bind_parameters, parse_sweep

__all__ = ["AUDIT_ENV", "SweepJob"]  # the rest serve the package: run.py imports them by name

#: Environment variable naming a file to which every computed case appends its key (auditing).
AUDIT_ENV = "PRETWIST_SWEEP_AUDIT"
_FORMAT = 1  # the checkpoint's row format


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

    def columns(self) -> Columns:
        """The output columns of this sweep's rows (SI columns when the problem is in SI)."""
        si = isinstance(self.data.get("beam"), Mapping) and "units" in self.data["beam"]
        kind = KINDS[self.what]
        return kind.si_columns if si else kind.columns


@dataclass(frozen=True)
class CaseTask:
    """One case as it travels to a worker: the bound problem data and what to compute.

    The worker validates it (:func:`pretwist.io.problem_file.parse_problem`), so the client only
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

    @property
    def kind(self) -> Kind:
        """What the case computes (:data:`~pretwist.sweep.kinds.KINDS` of ``what``)."""
        return KINDS[self.what]

    def problem(self) -> Problem:
        """The case's problem, validated."""
        return parse_problem(self.data, base=None if self.base is None else Path(self.base))

    def typed(self) -> tuple[Any, Scaling | None]:
        """The typed problem that solves the case, and the problem's SI scaling (or None)."""
        return self.kind.problem(self)


@dataclass(frozen=True)
class CaseOutcome:
    """A case's rows (output columns only), or its error message."""

    index: int
    rows: Rows = ()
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
        rows = task.kind.solve(task)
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
    if what not in KINDS:
        raise InvalidInputError("--what", what, "modes, harmonic or response")
    sweep = parse_sweep(data["sweep"])
    _, used = bind_parameters(data, sweep.values(0))
    for name in sweep.names:
        if name not in used:
            raise InvalidInputError(f"sweep.{name}", name, "a name that the problem uses in an expression or value")
    problem = {k: v for k, v in data.items() if k != "sweep"}
    return SweepJob(data=problem, sweep=sweep, what=what, base=str(Path(path).parent), **settings)


def _reason(exc: BaseException) -> str:
    """An exception's message on one line, at most 200 characters (or its type's name)."""
    return " ".join(str(exc).split())[:200] or type(exc).__name__
