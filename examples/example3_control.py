"""Example 3 and Figs. 2-3 of the paper: harmonic response and boundary vibration control.

The tapered cantilever (B1 = 1 - 0.1 xi, B2 = 100 (1 - 0.1 xi)^3, M = 1 - 0.1 xi) under
P = 0.003 sin(tau) delta(xi - 0.5).

* Fig. 2: tip amplitudes against the tip pretwist Phi for theta = xi Phi, xi^2 Phi and
  xi (2 - xi) Phi.
* Example 3 / Fig. 3 (theta = pi xi): inputs F2, F4 or F1, F3 that hold the tip still, and
  F1..F4 that hold xi = 0.3 and 1; each computed by the direct solution and by the modal
  series (61)-(63), beside the printed values.

Run as a script to write fig2.png and fig3.png (to the folder given, default .).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from pretwist.io.paper import example3, fig2_curves, fig3_cases


def main() -> dict[str, float]:
    """Key numbers (asserted by tests/test_examples.py)."""
    phis = np.linspace(0.0, np.pi, 7)
    curves = fig2_curves(phis)
    change = {label: float(np.max(np.abs(np.hypot(w, v) - np.hypot(w[0], v[0])))) for label, (w, v) in curves.items()}
    e3 = example3()
    tip = e3["tip, inputs 2 and 4"]
    direct, modal = tip["direct"], tip["modal"]
    assert isinstance(direct, dict) and isinstance(modal, dict)
    worst = 0.0
    for strategy in e3.values():
        d, m = strategy["direct"], strategy["modal"]
        assert isinstance(d, dict) and isinstance(m, dict)
        worst = max(worst, max(abs(d[i] - m[i]) / abs(d[i]) for i in d))
    return {
        "change_linear": change["θ = ξΦ"],
        "change_square": change["θ = ξ²Φ"],
        "change_root": change["θ = ξ(2 − ξ)Φ"],
        "F2_tip": float(direct[2]),
        "F4_tip": float(direct[4]),
        "max_relative_method_difference": float(worst),
    }


if __name__ == "__main__":
    from pretwist.report.plotting import plot_fig2, plot_fig3

    folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(".")
    folder.mkdir(parents=True, exist_ok=True)
    phis = np.linspace(0.0, np.pi, 37)
    plot_fig2(phis, fig2_curves(phis), folder / "fig2.png")
    plot_fig3(np.linspace(0, 1, 101), fig3_cases(np.linspace(0, 1, 101)), folder / "fig3.png")
    print(f"Figures written to {folder}/fig2.png and {folder}/fig3.png")
    print("Example 3 (control inputs F^i: direct solution, modal series, printed):")
    for name, result in example3().items():
        print(f"  {name}: condition number {result['condition_number']:.4g}")
        for i, value in result["direct"].items():  # type: ignore[union-attr]
            print(f"    F^{i}: {value: .6e}  {result['modal'][i]: .6e}  printed {result['printed'][i]: .5f}")  # type: ignore[index]
    for k, v in main().items():
        print(f"{k:34s} {v:.6g}")
