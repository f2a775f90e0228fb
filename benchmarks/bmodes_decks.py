"""Benchmark: BModes's CertTest01 blade (a coupled flap-lag-torsion-axial deck), 10 modes.

In one run, on process CPU time with one BLAS thread (medians of 7 warm calls):

* pretwist on the deck read as its labels say: the 10-mode Galerkin solve at the default tolerance
  and the whole in-process ``modes --bmi DECK --count 10 --json`` command (the issue's target:
  at most 50 ms of CPU for the solve);
* pretwist, ``--bmodes-compat`` (BModes's model of the deck, solved exactly), at its default
  tolerance and at 1e-6: the Galerkin solve, and the whole in-process ``modes --bmi`` command;
* pybmodes (the bench extra) reading the same deck, on uniform meshes of 12 (the deck's own
  count), 48 and 192 elements.

The digits are against pretwist's default solve, which the transfer method (a second method that
shares no code) confirms to 4e-14 on this deck (tests/solvers/test_coupled_two_methods.py and the
issue-23 note); pybmodes models the same BModes physics for this deck (no pitch, unit multipliers).

    python benchmarks/bmodes_decks.py --json
"""

from __future__ import annotations

import os

os.environ["OPENBLAS_NUM_THREADS"] = "1"
os.environ["OMP_NUM_THREADS"] = "1"

import argparse  # noqa: E402
import contextlib  # noqa: E402
import dataclasses  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from _timing import cpu_median  # noqa: E402
from pretwist import natural_frequencies  # noqa: E402
from pretwist.io.bmodes import bmodes_beam, read_bmodes  # noqa: E402

DECK = HERE.parent / "tests" / "data" / "bmodes" / "certtest" / "Test01_nonunif_blade.bmi"
COUNT = 10


def pybmodes_solver(elements: int):
    """pybmodes on the deck with ``elements`` uniform elements: a function giving its Hz; None without it."""
    try:
        from pybmodes.io.bmi import read_bmi
        from pybmodes.models._pipeline import run_fem
    except ImportError:
        return None
    bmi = dataclasses.replace(read_bmi(DECK), n_elements=elements, el_loc=np.linspace(0.0, 1.0, elements + 1))

    def solve() -> np.ndarray:
        return np.sort(np.asarray(run_fem(bmi, n_modes=COUNT + 4).frequencies))[:COUNT]

    return solve


def digits(values: np.ndarray, reference: np.ndarray) -> float:
    """Correct digits of the worst mode, capped at 16 (identical to the reference)."""
    worst = float(np.max(np.abs(values[:COUNT] - reference) / reference))
    return 16.0 if worst == 0.0 else min(16.0, -float(np.log10(worst)))


REPEATS = 7


def command_seconds(*options: str) -> float:
    """CPU median of the in-process ``pretwist modes --bmi DECK --count 10 --json`` with ``options``."""
    from pretwist.cli import main as cli

    def command() -> None:
        with contextlib.redirect_stdout(io.StringIO()):
            cli(["modes", "--bmi", str(DECK), "--count", str(COUNT), *options, "--json"])

    return cpu_median(command, REPEATS)


def main() -> dict[str, object]:
    out: dict[str, object] = {"deck": DECK.name, "count": COUNT, "blas_threads": 1, "clock": "process CPU, median"}
    beam, ends, _ = bmodes_beam(read_bmodes(DECK))
    out["pretwist_labels"] = {  # the deck as its labels say: the default reading of ``modes --bmi``
        "seconds": cpu_median(lambda: natural_frequencies(beam, ends, COUNT), REPEATS),
        "command_seconds": command_seconds(),
        "resolution": natural_frequencies(beam, ends, COUNT).resolution,
    }
    beam, ends, scaling = bmodes_beam(read_bmodes(DECK), compat=True)
    reference = scaling.hertz(natural_frequencies(beam, ends, COUNT).frequencies)
    out["reference_hz"] = reference.tolist()
    for label, tolerance in (("default", None), ("1e-6", 1e-6)):
        kwargs = {} if tolerance is None else {"tolerance": tolerance}
        hz = scaling.hertz(natural_frequencies(beam, ends, COUNT, **kwargs).frequencies)
        out[f"pretwist_{label}"] = {
            "seconds": cpu_median(lambda kwargs=kwargs: natural_frequencies(beam, ends, COUNT, **kwargs), REPEATS),
            "digits": digits(hz, reference) if tolerance is not None else None,
        }
    out["pretwist_command_seconds"] = command_seconds("--bmodes-compat")
    peers = {}
    for elements in (12, 48, 192):
        solve = pybmodes_solver(elements)
        if solve is None:
            break
        peers[str(elements)] = {"seconds": cpu_median(solve, REPEATS), "digits": digits(solve(), reference)}
    out["pybmodes"] = peers or None
    return out


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    result = main()
    print(json.dumps(result, indent=2) if args.json else result)
