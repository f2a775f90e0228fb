"""Benchmark: the cost of `import pretwist` against `import numpy, scipy.linalg`, in the same run.

Each import runs in a fresh interpreter (`python -c`), interleaved, and the process CPU time
of the child (user + system, from os.wait4) is taken; medians of 15.  The target is a
ratio of at most 1.1.

    python benchmarks/import_time.py --json
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys

CASES = {
    "pretwist": "import pretwist",
    "numpy_scipy_linalg": "import numpy, scipy.linalg",
    "interpreter": "pass",
}


def child_cpu_seconds(code: str) -> float:
    """User + system CPU time of one fresh interpreter running ``code``."""
    process = subprocess.Popen([sys.executable, "-c", code], env={**os.environ, "OPENBLAS_NUM_THREADS": "1"})
    _, status, usage = os.wait4(process.pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0, code
    return usage.ru_utime + usage.ru_stime


def main(repeats: int = 15) -> dict[str, object]:
    samples: dict[str, list[float]] = {name: [] for name in CASES}
    for _ in range(repeats):  # interleaved, so drifts of the machine hit every case alike
        for name, code in CASES.items():
            samples[name].append(child_cpu_seconds(code))
    medians = {name: statistics.median(values) for name, values in samples.items()}
    return {
        "seconds": medians,
        "ratio_pretwist_over_numpy_scipy_linalg": medians["pretwist"] / medians["numpy_scipy_linalg"],
        "target_ratio": 1.1,
    }


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print JSON (the only output)")
    parser.parse_args()
    print(json.dumps(main(), indent=2))
