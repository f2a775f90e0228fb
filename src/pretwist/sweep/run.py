"""Running a sweep: the cases not yet in the checkpoint computed on Dask, each outcome logged as
it arrives, and the table written from the checkpoint's outcomes and the new ones."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from ..errors import InvalidInputError
from ..io.output import check_output, progress_bar
from .cases import CaseOutcome, SweepJob
from .checkpoint import _Checkpoint, _CheckpointLock, _read_checkpoint, checkpoint_path
from .output import _twin_paths, _write_table
from .scheduling import _client, _Runner

__all__ = ["SweepReport", "run_sweep"]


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

    >>> from pretwist.sweep import SweepJob, parse_sweep, solve_case
    >>> data = {"beam": {"Byy": "B", "Bzz": "B"}, "ends": {"left": "clamped", "right": "free"}}
    >>> job = SweepJob(data=data, sweep=parse_sweep({"B": [4.0]}), what="modes", count=1)
    >>> round(solve_case(job.task(0)).rows[0][3], 8)  # Λ1 = 1.8751² √B
    7.03203054
    """
    started = time.perf_counter()
    parquet, csv_path = _outputs(out)
    checkpoint = checkpoint_path(out)
    fingerprint = job.fingerprint()
    with _CheckpointLock(checkpoint, out):  # one sweep at a time on a checkpoint
        return _run_locked(job, checkpoint, fingerprint, parquet, csv_path, started, scheduler, workers, progress,
                           fresh)  # fmt: skip


def _outputs(out: str | Path) -> tuple[Path, Path]:
    """The Parquet and CSV files of ``out``, each checked as an output, once the sweep's modules are there."""
    parquet, csv_path = _twin_paths(out)
    for target in (parquet, csv_path):
        check_output(target, "--out")
    _require_modules()
    return parquet, csv_path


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
    computed, n_workers = 0, 0
    if todo:
        computed, n_workers = _compute(job, todo, done, checkpoint, fingerprint, scheduler, workers, progress)
    _write_table(job, done, parquet, csv_path)
    failed = sum(1 for o in done.values() if o.error)
    return SweepReport(
        cases=len(job.sweep), computed=computed, resumed=resumed, failed=failed,
        outputs=(str(parquet), str(csv_path)), seconds=time.perf_counter() - started, workers=n_workers,
    )  # fmt: skip


def _compute(
    job: SweepJob, todo: list[int], done: dict[int, CaseOutcome], checkpoint: Path, fingerprint: str,
    scheduler: str | None, workers: int | None, progress: bool | None,
) -> tuple[int, int]:  # fmt: skip
    """The cases ``todo`` on Dask, each outcome put in ``done`` and the checkpoint as it arrives; on
    KeyboardInterrupt the cases in flight are collected first.  Returns (cases computed, workers)."""
    first = job.task(todo[0])
    first.typed()  # the first case validates the file: its errors are the user's, not a failed row
    resumed, computed = len(done), 0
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
    return computed, n_workers


def _require_modules() -> None:
    """InvalidInputError unless dask.distributed and pyarrow are installed (the ``sweep`` extra)."""
    import importlib.util

    missing = [m for m in ("distributed", "pyarrow") if importlib.util.find_spec(m) is None]
    if missing:
        raise InvalidInputError(
            "sweep", ", ".join(missing), "sweeps need dask.distributed and pyarrow: pip install 'pretwist[sweep]'"
        )
