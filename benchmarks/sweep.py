"""The Fig. 2 sweep (3 twist laws x 181 tip angles, harmonic tip response) on Dask: cases per
second with 1 and 2 local workers, against the bare solver loop, in the same run.

* ``bare``: :func:`pretwist.sweep.solve_case` over every case in this process, one after the
  other (process CPU time, one BLAS thread): what the cases cost without Dask.
* ``local``: ``run_sweep`` end to end (start the local cluster, run, write Parquet and CSV,
  stop), wall time, with 1 and with 2 worker processes.
* ``fixed``: the same end to end for a 3-case sweep, the cost of a run that computes nothing.
* The overhead per case is (wall with 1 worker - fixed - bare) / cases.

Medians of several runs.  Prints JSON.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
PROBLEM = HERE.parent / "examples" / "problems" / "fig2_sweep.toml"


def main(repeats: int = 3) -> dict[str, object]:
    from _timing import cpu_median
    from pretwist.sweep import load_sweep_job, run_sweep, solve_case

    job = load_sweep_job(PROBLEM, "harmonic")
    cases = len(job.sweep)
    tasks = [job.task(i) for i in range(cases)]
    for task in tasks[:20]:  # warm: imports and first-call caches, as a worker's first cases pay them
        solve_case(task)

    def bare() -> float:
        start = time.process_time()
        for task in tasks:
            solve_case(task)
        return time.process_time() - start

    bare_seconds = statistics.median(bare() for _ in range(repeats))
    small = tempfile.mkdtemp()
    tiny = Path(small) / "tiny.toml"
    tiny.write_text(PROBLEM.read_text().replace("num = 181", "num = 1"))
    tiny_job = load_sweep_job(tiny, "harmonic")

    def sweep(which, workers: int):
        def run() -> None:
            with tempfile.TemporaryDirectory() as folder:
                run_sweep(which, Path(folder) / "r.parquet", workers=workers, progress=False)

        return run

    fixed = cpu_median(sweep(tiny_job, 1), repeats, warmup=0, clock=time.perf_counter)
    one = cpu_median(sweep(job, 1), repeats, warmup=0, clock=time.perf_counter)
    two = cpu_median(sweep(job, 2), repeats, warmup=0, clock=time.perf_counter)
    return {
        "problem": f"Fig. 2 sweep: 3 twist laws x 181 tip angles = {cases} harmonic cases, tip amplitudes",
        "cpus": os.cpu_count(),
        "bare_loop": {"seconds_cpu": bare_seconds, "ms_per_case": 1e3 * bare_seconds / cases},
        "fixed_seconds_3_cases": fixed,
        "local_1_worker": {"seconds_wall": one, "cases_per_second": cases / one},
        "local_2_workers": {"seconds_wall": two, "cases_per_second": cases / two},
        "speedup_2_over_1_workers": one / two,
        "overhead_ms_per_case": 1e3 * (one - fixed - bare_seconds) / cases,
        "under_10_s_with_local_default": two < 10.0 if (os.cpu_count() or 1) == 2 else None,
    }


if __name__ == "__main__":  # (the workers are spawned processes: they import this module again)
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print the whole result as JSON")
    parser.add_argument("--repeats", type=int, default=3, help="runs of each measurement (median)")
    args = parser.parse_args()
    sys.stdout.write(json.dumps(main(args.repeats), indent=2) + "\n")
