"""A base-motion transient of the NREL 5-MW blade, in seconds and metres: the root is moved 0.5 m
out of the rotor plane along W(0) = 0.5 (1 - exp(-t^2)) m (a prescribed input, F2 of Eq. 5), and
the blade follows it, ringing at its first flap frequency about the moved position.

    python examples/base_motion_transient.py [response.png]

The same from the command line:

    pretwist response examples/problems/nrel_root_motion.toml --xi 1 --tau 0:12:0.02 --json
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from pretwist.io.problem_file import load_problem

PROBLEM = Path(__file__).resolve().parent / "problems" / "nrel_root_motion.toml"


def main(plot: str | None = None) -> dict[str, float]:
    problem = load_problem(PROBLEM)
    scaling = problem.scaling
    assert scaling is not None  # an SI problem
    seconds = np.linspace(0.0, 12.0, 601)
    result = problem.transient_problem(tuple(scaling.tau(seconds).tolist())).solve()
    w, _ = result.displacements(np.array([1.0]))
    tip = w[:, 0] * scaling.length  # metres
    if plot:
        from pretwist.report.plotting import plot_response

        plot_response(result, plot, scaling=scaling)
    late = seconds > 4.0  # the root has arrived (1 - exp(-16) of the way): free vibration about 0.5 m
    ringing = tip[late] - 0.5
    crossings = seconds[late][1:][np.diff(np.sign(ringing)) != 0]
    period = 2 * float(np.mean(np.diff(crossings)))
    print(f"tip: peak {tip.max():.4f} m, mean after 4 s {tip[late].mean():.4f} m, period {period:.3f} s "
          f"(modes {result.modes.count}, truncation estimate {result.truncation_estimate:.1e})")  # fmt: skip
    return {
        "tip_peak_m": float(tip.max()), "tip_mean_after_4_s_m": float(np.mean(tip[late])),
        "ringing_period_s": period, "first_flap_period_s": float(1.0 / scaling.hertz(result.modes.frequencies[0])),
        "truncation_estimate": float(result.truncation_estimate),
    }  # fmt: skip


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
