"""What a case computes for each ``--what`` (modes, harmonic, response), in one table.

:data:`KINDS` maps the kind to a :class:`Kind`: its output columns (dimensionless and SI), the
typed problem it builds from a case, and the rows it makes of the solution.  Everything that
depends on the kind looks it up there, once.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from ..defaults import MODE_TOLERANCE
from ..io.problem_file import Problem
from ..units import Scaling

__all__ = ["Kind", "KINDS", "Rows", "Columns"]

Rows = tuple[tuple[Any, ...], ...]
Columns = tuple[tuple[str, str], ...]


class CaseTask(Protocol):
    """What a kind reads of a case (:class:`pretwist.sweep.cases.CaseTask` is one): a protocol, so
    the table does not import the cases that look it up."""

    @property
    def count(self) -> int: ...
    @property
    def stations(self) -> tuple[float, ...]: ...
    @property
    def times(self) -> tuple[float, ...]: ...
    @property
    def options(self) -> Mapping[str, Any]: ...

    def problem(self) -> Problem: ...


@dataclass(frozen=True)
class Kind:
    """One ``--what``: the output columns (name, type) dimensionless and in SI, the typed problem
    of a case (``typed(problem, task)``) and the rows of its solution (``rows(task, result, scaling)``).

    Examples
    --------
    >>> [name for name, _ in KINDS["response"].si_columns]
    ['t_s', 'x_m', 'W_m', 'V_m']
    """

    columns: Columns
    si_columns: Columns
    typed: Callable[[Problem, CaseTask], Any]
    rows: Callable[[CaseTask, Any, Scaling | None], Rows]

    def problem(self, task: CaseTask) -> tuple[Any, Scaling | None]:
        """The typed problem that solves ``task``, and the problem's SI scaling (or None)."""
        problem = task.problem()
        return self.typed(problem, task), problem.scaling

    def solve(self, task: CaseTask) -> Rows:
        """The rows of ``task``: its typed problem solved (floating-point warnings silenced)."""
        typed, scaling = self.problem(task)
        with np.errstate(all="ignore"):
            result = typed.solve()
        return self.rows(task, result, scaling)


def _modal_problem(problem: Problem, task: CaseTask) -> Any:
    """``count`` natural frequencies, by the options' method and tolerance."""
    options = dict(task.options)
    return problem.modal_problem(
        task.count, method=options.get("method", "galerkin"), tolerance=options.get("tolerance", MODE_TOLERANCE)
    )


def _harmonic_problem(problem: Problem, task: CaseTask) -> Any:
    """The steady harmonic amplitudes of [harmonic], with the options."""
    return problem.harmonic_problem(**dict(task.options))


def _transient_problem(problem: Problem, task: CaseTask) -> Any:
    """The transient response at the task's times (τ, or seconds in an SI problem)."""
    scaling = problem.scaling
    tau = np.asarray(task.times) if scaling is None else scaling.tau(np.asarray(task.times))
    return problem.transient_problem(tuple(float(t) for t in tau), **dict(task.options))


def _mode_rows(task: CaseTask, result: Any, scaling: Scaling | None) -> Rows:
    """One row a mode: number, label, flap fraction, frequency and its estimate (Λ, or Hz)."""
    from ..solvers.identification import flap_fractions, mode_labels

    fractions = flap_fractions(result)
    labels = mode_labels(fractions)
    scale = 1.0 if scaling is None else float(scaling.hertz(1.0))
    return tuple(
        (k + 1, labels[k], float(fractions[k]), float(result.frequencies[k]) * scale,
         float(result.error_estimate[k]) * scale)
        for k in range(result.count)
    )  # fmt: skip


def _harmonic_rows(task: CaseTask, result: Any, scaling: Scaling | None) -> Rows:
    """One row a station: the amplitudes' sine and cosine parts and moduli (in metres in SI)."""
    length = 1.0 if scaling is None else scaling.length
    xi = np.asarray(task.stations)
    w, v = result.amplitudes(xi)
    return tuple(
        (float(x) * length, float(w[j].real) * length, float(v[j].real) * length, float(w[j].imag) * length,
         float(v[j].imag) * length, float(abs(w[j])) * length, float(abs(v[j])) * length)
        for j, x in enumerate(xi)
    )  # fmt: skip


def _response_rows(task: CaseTask, result: Any, scaling: Scaling | None) -> Rows:
    """One row an instant and station: W and V (in metres in SI)."""
    length = 1.0 if scaling is None else scaling.length
    xi = np.asarray(task.stations)
    w, v = result.displacements(xi)
    return tuple(
        (float(t), float(x) * length, float(w[i, j]) * length, float(v[i, j]) * length)
        for i, t in enumerate(task.times)
        for j, x in enumerate(xi)
    )


#: Each kind of sweep (``--what``): its columns, dimensionless and SI, its problem and its rows.
KINDS: dict[str, Kind] = {
    "modes": Kind(
        columns=(("mode", "int"), ("label", "str"), ("flap_fraction", "float"), ("frequency", "float"),
                 ("error_estimate", "float")),
        si_columns=(("mode", "int"), ("label", "str"), ("flap_fraction", "float"), ("frequency_hz", "float"),
                    ("error_estimate_hz", "float")),
        typed=_modal_problem, rows=_mode_rows,
    ),
    "harmonic": Kind(
        columns=(("xi", "float"), ("W", "float"), ("V", "float"), ("W_cos", "float"), ("V_cos", "float"),
                 ("abs_W", "float"), ("abs_V", "float")),
        si_columns=(("x_m", "float"), ("W_m", "float"), ("V_m", "float"), ("W_cos_m", "float"),
                    ("V_cos_m", "float"), ("abs_W_m", "float"), ("abs_V_m", "float")),
        typed=_harmonic_problem, rows=_harmonic_rows,
    ),
    "response": Kind(
        columns=(("tau", "float"), ("xi", "float"), ("W", "float"), ("V", "float")),
        si_columns=(("t_s", "float"), ("x_m", "float"), ("W_m", "float"), ("V_m", "float")),
        typed=_transient_problem, rows=_response_rows,
    ),
}  # fmt: skip
