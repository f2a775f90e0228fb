"""The natural frequencies of the Fig. 2 blade (theta = pi*xi), by both methods.

The paper takes its eigensolutions from Lin's transfer-matrix method; pretwist's
default is a p-version Galerkin solver.  The two share no numerical code, and here they
agree to about 1e-11.
"""

from __future__ import annotations

import numpy as np

from pretwist import Ends, natural_frequencies
from pretwist.io.paper import fig2_blade


def main() -> dict[str, float]:
    """Key numbers (asserted by tests/test_examples.py)."""
    beam = fig2_blade()
    ends = Ends.from_restraints(left="clamped", right="free")
    galerkin = natural_frequencies(beam, ends, 10)
    transfer = natural_frequencies(beam, ends, 10, method="transfer")
    untwisted = natural_frequencies(beam.with_twist(0.0), ends, 10)
    return {
        "Lambda1": float(galerkin.frequencies[0]),
        "Lambda10": float(galerkin.frequencies[9]),
        "max_method_difference": float(np.max(np.abs(galerkin.frequencies / transfer.frequencies - 1))),
        "max_error_estimate": float(np.max(galerkin.error_estimate / galerkin.frequencies)),
        "Lambda1_untwisted": float(untwisted.frequencies[0]),
    }


if __name__ == "__main__":
    beam = fig2_blade()
    ends = Ends.from_restraints(left="clamped", right="free")
    g = natural_frequencies(beam, ends, 10)
    t = natural_frequencies(beam, ends, 10, method="transfer")
    print("mode   Lambda (galerkin)     Lambda (transfer)     rel. difference")
    for n in range(10):
        f, h = g.frequencies[n], t.frequencies[n]
        print(f"{n + 1:4d}   {f:.12f}   {h:.12f}   {abs(f / h - 1):.1e}")
    for name, value in main().items():
        print(f"{name:24s} {value:.12g}")
