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
validation as any problem file (:func:`pretwist.io.problem_file.parse_problem`).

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

The package, by idea: :mod:`.parameters` (the [sweep] table, the grid or zip of cases, the
binding of a case by whole-token substitution), :mod:`.kinds` (what a case computes for each
``--what``, one table), :mod:`.cases` (the job, a case and its outcome), :mod:`.checkpoint`
(the JSON lines, the lock, the fingerprint check), :mod:`.scheduling` and :mod:`.probe` (the
Dask client, local cluster or scheduler by address, and the window of cases in flight),
:mod:`.output` (Parquet and CSV, atomically) and :mod:`.run` (:func:`run_sweep`).
"""

from __future__ import annotations

from .cases import AUDIT_ENV as AUDIT_ENV
from .cases import SweepJob
from .cases import load_sweep_job as load_sweep_job
from .cases import solve_case as solve_case
from .checkpoint import _CheckpointLock as _CheckpointLock
from .checkpoint import checkpoint_path
from .parameters import Sweep, bind_parameters, parse_sweep
from .probe import SCHEDULER_TIMEOUT as SCHEDULER_TIMEOUT
from .run import SweepReport, run_sweep
from .scheduling import _client as _client
from .scheduling import _remote_client as _remote_client

__all__ = ["Sweep", "parse_sweep", "bind_parameters", "SweepJob", "SweepReport", "run_sweep", "checkpoint_path"]
