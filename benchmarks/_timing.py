"""Process CPU time of a warm call, the measure of every benchmark here (one BLAS thread is set
by each benchmark before numpy loads)."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable


def cpu_median(
    run: Callable[[], object], repeats: int, warmup: int = 2, clock: Callable[[], float] = time.process_time
) -> float:
    """Median process CPU time of ``run`` in seconds, after ``warmup`` calls (or of another ``clock``:
    the sweeps, whose work is in other processes, are timed by the wall clock)."""
    for _ in range(warmup):
        run()
    samples = []
    for _ in range(repeats):
        start = clock()
        run()
        samples.append(clock() - start)
    return statistics.median(samples)
