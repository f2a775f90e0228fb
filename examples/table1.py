"""Example 1 of the paper (Table 1): a clamped-hinged uniform beam whose hinge moves as F6 = 0.01 tau^2.

The Mindlin-Goodman solution with the shifting function g6 = 3/2 xi^2 - 1/2 xi^3 (Eq. 56).
Prints pretwist's values beside the printed rows b (and the quasi-static part, which the
printed rows a turn out to equal at tau = 1 and 3).
"""

from __future__ import annotations

import numpy as np

from pretwist.io.paper import TABLE1_PRINTED, TABLE1_TAU, TABLE1_XI, table1

XI = list(TABLE1_XI)
TAU = list(TABLE1_TAU)
PRINTED_B = [list(row) for row in TABLE1_PRINTED["b"]]


def solve():
    return table1()


def main() -> dict[str, float]:
    """Key numbers (asserted by tests/test_examples.py)."""
    r = solve()
    w, _ = r.displacements(XI)
    matches = int(np.sum(np.round(w, 4) == np.array(PRINTED_B)))
    return {
        "W_tau5_xi06": float(w[2, 2]),
        "entries_matching_row_b": float(matches),
        "modes": float(r.modes.count),
        "truncation_estimate": r.truncation_estimate,
    }


if __name__ == "__main__":
    r = solve()
    w, _ = r.displacements(XI)
    qs, _ = r.quasi_static(XI)
    print(f"Table 1 ({r.modes.count} modes, truncation estimate {r.truncation_estimate:.1e})")
    print("tau     " + "".join(f"xi={x:<11}" for x in XI))
    for k, tau in enumerate(TAU):
        print(f"{tau:<4} pretwist " + "".join(f"{v:<14.8f}" for v in w[k]))
        print("     printed b " + "".join(f"{v:<14.4f}" for v in PRINTED_B[k]))
        print("  quasi-static " + "".join(f"{v:<14.8f}" for v in qs[k]))
    print(main())
