"""Benchmark: the first 10 frequencies of the Fig. 2 blade (theta = pi xi, clamped-free).

Compares, in one run, pretwist's default solver against a conventional
Hermite-cubic finite-element model (10-160 elements) and, where it installs,
pybmodes.  Errors are relative to pretwist's transfer-matrix result; times are
medians of the process CPU time of warm in-process solves, one BLAS thread.  Prints JSON with ``--json``.

    python benchmarks/modes.py --json
"""

from __future__ import annotations

import os

os.environ["OPENBLAS_NUM_THREADS"] = "1"  # one BLAS thread for every method (before numpy loads)

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _fe_hermite import cantilever_frequencies  # noqa: E402
from _pybmodes import cantilever_solver  # noqa: E402
from _timing import cpu_median  # noqa: E402
from pretwist import Beam, Ends, natural_frequencies  # noqa: E402
from pretwist.io.paper import fig2_blade  # noqa: E402

COUNT = 10


def blade() -> Beam:
    return fig2_blade()


def max_rel_error(values: np.ndarray, reference: np.ndarray) -> float:
    return float(np.max(np.abs(np.asarray(values[: reference.size]) - reference) / reference))


def pybmodes_case(elements: int, reference: np.ndarray) -> dict[str, float] | None:
    """The same blade in pybmodes (SI units: L = 10 m, EI0 = 1e6 N m^2, rho A0 = 100 kg/m)."""
    ei0, ra0 = 1.0e6, 100.0
    x = np.linspace(0.0, 1.0, 4 * elements + 1)
    b2 = ei0 * 100 * (1 - 0.1 * x) ** 3
    solve = cantilever_solver(
        x, np.degrees(np.pi * x), ra0 * (1 - 0.1 * x), ei0 * (1 - 0.1 * x), b2, 10.0, elements, COUNT, axial=1e6 * b2
    )
    if solve is None:
        return None
    bending = solve()
    return {"elements": elements, "seconds": cpu_median(solve, 15), "max_rel_error": max_rel_error(bending, reference)}


def main() -> dict[str, object]:
    beam = blade()
    ends = Ends.from_restraints(left="clamped", right="free")
    reference = natural_frequencies(beam, ends, COUNT, method="transfer").frequencies
    ours = natural_frequencies(beam, ends, COUNT).frequencies
    pretwist = {
        "seconds": cpu_median(lambda: natural_frequencies(beam, ends, COUNT), 51),
        "max_rel_error": max_rel_error(ours, reference),
    }

    def section(xi: np.ndarray):
        s = beam.section(xi)
        return s.Byy, s.Bzz, s.Byz, s.M

    fe = []
    for elements in (10, 20, 40, 80, 160):
        values = cantilever_frequencies(section, elements, COUNT)
        seconds = cpu_median(lambda e=elements: cantilever_frequencies(section, e, COUNT), 15)
        fe.append({"elements": elements, "seconds": seconds, "max_rel_error": max_rel_error(values, reference)})
    peer = []
    for elements in (10, 20, 40, 80):
        case = pybmodes_case(elements, reference)
        if case is None:
            break
        peer.append(case)
    fe80 = next(c for c in fe if c["elements"] == 80)
    ratios = {"fe_hermite_80_over_pretwist_seconds": fe80["seconds"] / pretwist["seconds"]}
    if peer:
        best = min(peer, key=lambda c: c["max_rel_error"])
        ratios["pybmodes_best_over_pretwist_seconds"] = best["seconds"] / pretwist["seconds"]
    return {
        "problem": "Fig. 2 blade, theta = pi*xi, clamped-free, first 10 frequencies",
        "reference": "pretwist transfer-matrix method",
        "pretwist": pretwist,
        "fe_hermite": fe,
        "pybmodes": peer,
        "ratios": ratios,
    }


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    result = main()
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        p = result["pretwist"]
        print(f"pretwist      {p['seconds'] * 1e3:8.3f} ms   max rel error {p['max_rel_error']:.2e}")
        for name in ("fe_hermite", "pybmodes"):
            for c in result[name]:
                ms, err = c["seconds"] * 1e3, c["max_rel_error"]
                print(f"{name:10s} {c['elements']:4d} {ms:8.3f} ms   max rel error {err:.2e}")
