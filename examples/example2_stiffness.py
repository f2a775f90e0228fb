"""Example 2 of the paper: the exact stiffness matrix of a pretwisted tapered element.

The element is the blade of Figs. 2-3 (theta = pi*xi, B1 = 1 - 0.1 xi,
B2 = 100 (1 - 0.1 xi)^3).  Its 8x8 matrix comes from the clamped-clamped shifting
functions (Eqs. 57-58); the script checks it is symmetric with a four-dimensional
rigid-body null space, and prints it with the cantilever's shifting functions.
"""

from __future__ import annotations

import numpy as np

from pretwist import Beam, Ends, shifting_functions, stiffness_matrix
from pretwist.io.paper import fig2_blade as paper_fig2_blade


def fig2_blade() -> Beam:
    return paper_fig2_blade()


def main() -> dict[str, float]:
    """Key numbers of the example (asserted by tests/test_examples.py)."""
    beam = fig2_blade()
    k = stiffness_matrix(beam)
    s = k.symmetric
    scale = float(np.max(np.abs(s)))
    eig = np.linalg.eigvalsh(0.5 * (s + s.T))
    cantilever = shifting_functions(beam, Ends.from_restraints(left="clamped", right="free"))
    tip = cantilever.evaluate(np.array([1.0]))
    return {
        "k_W0_W0": float(s[0, 0]),
        "k_V0_V0": float(s[4, 4]),
        "asymmetry": float(np.max(np.abs(s - s.T)) / scale),
        "null_space_dimension": float(np.sum(np.abs(eig) < 1e-11 * scale)),
        "tip_W_under_unit_tip_shear_W": float(tip.g[5, 0]),
        "tip_V_under_unit_tip_shear_W": float(tip.gbar[5, 0]),
        "error_estimate": k.error_estimate,
    }


if __name__ == "__main__":
    numbers = main()
    k = stiffness_matrix(fig2_blade())
    np.set_printoptions(precision=5, suppress=False, linewidth=140)
    print("Example 2: exact stiffness matrix of the theta = pi*xi tapered element")
    print("dofs:", ", ".join(k.dofs))
    print(k.symmetric)
    for name, value in numbers.items():
        print(f"{name:32s} {value: .12g}")
