"""Fig. 2 of the paper as a parameter sweep on Dask: the tip amplitudes of the tapered cantilever
under P = 0.003 sin(tau) at xi = 0.5, for three twist laws times 181 tip angles Phi, on the local
workers, written to a Parquet table and a CSV twin.

    python examples/sweep_fig2.py [OUT_DIR]

The same from the command line:

    pretwist sweep examples/problems/fig2_sweep.toml --what harmonic --out fig2.parquet
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

from pretwist.sweep import load_sweep_job, run_sweep

PROBLEM = Path(__file__).resolve().parent / "problems" / "fig2_sweep.toml"


def main(out: str | None = None, angles: int = 181) -> dict[str, object]:
    import pyarrow.parquet as pq

    folder = Path(out) if out else Path(tempfile.mkdtemp())
    folder.mkdir(parents=True, exist_ok=True)
    problem = folder / "fig2_sweep.toml"
    problem.write_text(PROBLEM.read_text().replace("num = 181", f"num = {angles}"))
    report = run_sweep(load_sweep_job(problem, "harmonic"), folder / "fig2.parquet")
    table = pq.read_table(folder / "fig2.parquet").to_pydict()
    change = {}
    for law in dict.fromkeys(table["shape"]):
        rows = [i for i, s in enumerate(table["shape"]) if s == law]
        tip = np.hypot(np.array(table["abs_W"])[rows], np.array(table["abs_V"])[rows])
        change[law] = float(np.max(np.abs(tip - tip[0])))  # against the untwisted blade (Phi = 0)
    print(f"{report.cases} cases in {report.seconds:.1f} s on {report.workers} workers")
    for law, c in change.items():
        print(f"  theta = {law}*Phi changes the tip amplitude by up to {c:.2e}")
    return {"cases": report.cases, "failed": report.failed, "seconds": report.seconds, "change": change,
            "shape": table["shape"], "Phi": table["Phi"], "abs_W": table["abs_W"], "abs_V": table["abs_V"]}  # fmt: skip


if __name__ == "__main__":  # (the workers are spawned processes: they import this module again)
    main(sys.argv[1] if len(sys.argv) > 1 else None)
