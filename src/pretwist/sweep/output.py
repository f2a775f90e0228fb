"""The sweep's table: one row per case and output, in case order, written as Parquet and as CSV,
each atomically (a temporary file beside it, then renamed)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ..io.output import write_atomically
from .cases import CaseOutcome, SweepJob

__all__: list[str] = []


def _twin_paths(out: str | Path) -> tuple[Path, Path]:
    """The Parquet and CSV files of the output ``out`` (its suffix picks which one it names)."""
    target = Path(out)
    stem = target.with_suffix("") if target.suffix in (".parquet", ".csv") else target
    return stem.with_name(stem.name + ".parquet"), stem.with_name(stem.name + ".csv")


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
