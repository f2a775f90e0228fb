"""The second method on BModes decks: 10 modes of each deck by the Galerkin solver and by the
transfer method (shared code: none but the reader and the operator's coefficients), their largest
relative difference and the transfer method's estimate, and both CPU times.

The transfer method takes minutes per deck today (issue 25's target is seconds), so this is a
benchmark, not a unit test; its JSON is benchmarks/results/bmodes_two_methods.json.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from pretwist import natural_frequencies  # noqa: E402
from pretwist.io.bmodes import bmodes_beam, read_bmodes  # noqa: E402

DATA = Path(__file__).resolve().parent.parent / "tests" / "data" / "bmodes"
CASES = [
    ("certtest/Test01_nonunif_blade.bmi", False), ("certtest/Test01_nonunif_blade.bmi", True),
    ("certtest/Test02_blade_with_tip_mass.bmi", False), ("certtest/Test02_blade_with_tip_mass.bmi", True),
    ("pybmodes/01_nrel5mw_land_blade.bmi", True),
]  # fmt: skip
COUNT = 10


def main() -> dict[str, object]:
    rows = []
    for deck, compat in CASES:
        beam, ends, _ = bmodes_beam(read_bmodes(DATA / deck), compat=compat)
        start = time.process_time()
        galerkin = natural_frequencies(beam, ends, COUNT)
        middle = time.process_time()
        transfer = natural_frequencies(beam, ends, COUNT, method="transfer")
        end = time.process_time()
        difference = np.abs(galerkin.frequencies - transfer.frequencies) / galerkin.frequencies
        rows.append({
            "deck": deck, "compat": compat, "max_rel_difference": float(np.max(difference)),
            "transfer_max_rel_estimate": float(np.max(transfer.error_estimate / transfer.frequencies)),
            "galerkin_max_rel_estimate": float(np.max(galerkin.error_estimate / galerkin.frequencies)),
            "galerkin_seconds": middle - start, "transfer_seconds": end - middle,
        })  # fmt: skip
    return {"count": COUNT, "blas_threads": 1, "clock": "process CPU, one run", "decks": rows}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    result = main()
    print(json.dumps(result, indent=2) if args.json else result)
