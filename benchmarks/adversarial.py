"""The larger adversarial sweep: every solver against the independent shooting reference.

Usage: python benchmarks/adversarial.py [--cases N] [--first SEED] --json

For each random case (tests/reference/adversarial.py) it compares the Galerkin and transfer
frequencies, the shifting functions, and the direct and modal harmonic responses
with tests/reference/shooting_reference.py, and prints, per method, the worst relative
error, the worst ratio of true error to error estimate (true error less the
reference's own floor of 5e-13; a ratio above 1 would be a dishonest estimate),
and how many cases the method refused with a ConvergenceError.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from pretwist import (  # noqa: E402
    ConvergenceError,
    HarmonicLoads,
    HarmonicPoint,
    StaticallySingularError,
    harmonic_response,
    natural_frequencies,
    shifting_functions,
)
from reference.adversarial import case  # noqa: E402
from reference.shooting_reference import refine_roots, solve_states, static_states  # noqa: E402

FLOOR = 2e-14  # the reference moves by < 1e-15 between rtol 1e-12 and 3e-14 (measured)


class Tally:
    def __init__(self) -> None:
        self.worst_error = 0.0
        self.worst_ratio = 0.0
        self.refused = 0
        self.cases = 0
        self.crashed: list[str] = []
        self.worst_error_seed = -1
        self.worst_ratio_seed = -1

    def add(self, seed: int, error: object, estimate: object) -> None:
        """Relative errors and estimates of one case (scalars or arrays of the same shape)."""
        e, est = np.atleast_1d(np.asarray(error, dtype=float)), np.atleast_1d(np.asarray(estimate, dtype=float))
        self.cases += 1
        if float(np.max(e)) > self.worst_error:
            self.worst_error, self.worst_error_seed = float(np.max(e)), seed
        ratio = float(np.max(np.maximum(e - FLOOR, 0.0) / np.maximum(est, 1e-300)))
        if ratio > self.worst_ratio:
            self.worst_ratio, self.worst_ratio_seed = ratio, seed

    def as_dict(self) -> dict[str, object]:
        return {
            "cases": self.cases,
            "refused": self.refused,
            "crashed": self.crashed,
            "worst_relative_error": self.worst_error,
            "worst_error_seed": self.worst_error_seed,
            "worst_error_over_estimate": self.worst_ratio,
            "worst_ratio_seed": self.worst_ratio_seed,
        }


def main(first: int, count: int) -> dict[str, dict[str, object]]:
    tallies = {name: Tally() for name in ("galerkin", "transfer", "statics", "direct", "modal")}
    loads = HarmonicLoads.of(P="1 - 0.5*xi", Q="0.3", points=(HarmonicPoint(at=0.625, P=0.2, Q=0.1),))
    for seed in range(first, first + count):
        c = case(seed)
        modes = natural_frequencies(c.beam, c.ends, 8)
        k = modes.rigid_body_modes
        roots, _ = refine_roots(c.beam, c.ends.beta, modes.frequencies[k:] ** 2)
        reference = np.sqrt(roots)
        rel = np.abs(modes.frequencies[k:] - reference) / reference
        tallies["galerkin"].add(seed, rel, modes.error_estimate[k:] / reference)
        try:
            transfer = natural_frequencies(c.beam, c.ends, 8, method="transfer")
            rel_t = np.abs(transfer.frequencies[k:] - reference) / reference
            tallies["transfer"].add(seed, rel_t, transfer.error_estimate[k:] / reference)
        except ConvergenceError:
            tallies["transfer"].refused += 1
        except Exception as exc:  # a crash is a finding: count it and name the case
            tallies["transfer"].crashed.append(f"{seed}: {type(exc).__name__}: {exc}")
        try:
            sf = shifting_functions(c.beam, c.ends)
            edges, states = static_states(c.beam, c.ends.beta)
            values = sf.evaluate(edges)
            # each shifting function's size is that of the pair (g_i, gbar_i)
            size = np.maximum(np.max(np.abs(states[:, 0, :]), axis=0), np.max(np.abs(states[:, 4, :]), axis=0))
            diff = np.maximum(
                np.max(np.abs(values.g - states[:, 0, :].T), axis=1),
                np.max(np.abs(values.gbar - states[:, 4, :].T), axis=1),
            )
            tallies["statics"].add(seed, diff / size, sf.error_estimate / size)
        except StaticallySingularError:
            pass
        omega = 0.5 * modes.frequencies[k] + 0.01
        edges, st = solve_states(
            c.beam, c.ends.beta, omega**2, loads.boundary_amplitudes(c.ends), P=loads.P, Q=loads.Q,
            points=[(p.at, p.P, p.Q) for p in loads.points],
        )  # fmt: skip
        W, V = st[:, 0, 0], st[:, 4, 0]
        peak = max(float(np.max(np.abs(W))), float(np.max(np.abs(V))))
        for method in ("direct", "modal"):
            try:
                r = harmonic_response(c.beam, c.ends, omega, loads, method=method)
            except ConvergenceError:
                tallies[method].refused += 1
                continue
            w, v = r.amplitudes(edges)
            error = max(float(np.max(np.abs(w.real - W))), float(np.max(np.abs(v.real - V)))) / peak
            tallies[method].add(seed, error, r.truncation_estimate / peak)
    return {name: t.as_dict() for name, t in tallies.items()}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=30)
    parser.add_argument("--first", type=int, default=5000, help="first seed (the unit tests use 2000-2007)")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    result = main(args.first, args.cases)
    print(json.dumps(result, indent=2) if args.json else result)
