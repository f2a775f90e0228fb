"""Benchmark: the transient response of the Fig. 2 blade to prescribed root motion.

Root displacements W(0) = 0.02 (1 - cos 2 tau) and V(0) = 0.01 sin^2(1.5 tau) are
prescribed (beta2 = beta4 = inf) on the clamped-free theta = pi xi blade.  In one run it
compares:

* pretwist: 101 stations x 1001 instants (tau in [0, 10]) with 30 modes, median of warm runs;
* Hermite-cubic FE with Newmark time stepping (benchmarks/_fe_newmark.py) on a 160-element
  mesh (40 elements leave a 1.5e-4 spatial error on this twisted blade; 160 leave ~6e-7), at
  decreasing steps; the cost at 1e-6 is measured, or extrapolated by the fitted order when a
  run would take too long;
* the convergence in the number of modes of pretwist (shifting functions) against the
  plain modal expansion of the same problem, written to docs/response_convergence.png.

Errors are against pretwist with 200 modes (itself checked against FE to 1e-5 in the tests).
BLAS is pinned to one thread for every method in this run (on two cores, OpenBLAS threads
on small matrices only add noise).

    python benchmarks/response.py --json [--plot docs/response_convergence.png]
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _fe_newmark import response as newmark_response  # noqa: E402
from _timing import cpu_median  # noqa: E402
from pretwist import Ends  # noqa: E402
from pretwist.io.paper import fig2_blade  # noqa: E402
from pretwist.model.excitation import Excitation  # noqa: E402
from pretwist.responses.transient import transient_response  # noqa: E402

INF = float("inf")
TAU = np.linspace(0.0, 10.0, 1001)
XI = np.linspace(0.0, 1.0, 101)
COMPARE = np.array([0.25, 0.5, 0.75, 1.0])


def problem():
    beam = fig2_blade()
    ends = Ends(beta=(INF, INF, INF, INF, 0.0, 0.0, 0.0, 0.0))
    excitation = Excitation.of(F={2: "0.02*(1 - cos(2*tau))", 4: "0.01*sin(1.5*tau)**2"})
    return beam, ends, excitation


def relative_error(w, v, ref_w, ref_v):
    scale = max(np.max(np.abs(ref_w)), np.max(np.abs(ref_v)))
    return float(max(np.max(np.abs(w - ref_w)), np.max(np.abs(v - ref_v))) / scale)


def main(plot: str | None = None):
    beam, ends, excitation = problem()
    reference = transient_response(beam, ends, excitation, TAU, modes=200)
    ref_w, ref_v = reference.displacements(COMPARE)

    def ours():
        return transient_response(beam, ends, excitation, TAU, modes=30).displacements(XI)

    seconds = cpu_median(ours, 9)
    r30 = transient_response(beam, ends, excitation, TAU, modes=30)
    pretwist = {
        "seconds": seconds,
        "stations": XI.size,
        "instants": TAU.size,
        "modes": 30,
        "max_rel_error": relative_error(*r30.displacements(COMPARE), ref_w, ref_v),
        "truncation_estimate": r30.truncation_estimate,
        "truncation_estimate_relative": r30.truncation_estimate / max(np.max(np.abs(ref_w)), np.max(np.abs(ref_v))),
    }

    def section(x):
        s = beam.section(x)
        return s.Byy, s.Bzz, s.Byz, s.M

    prescribed = {
        0: (lambda t: 0.02 * (1 - np.cos(2 * t)), lambda t: 0.08 * np.cos(2 * t)),
        2: (lambda t: 0.01 * np.sin(1.5 * t) ** 2, lambda t: 0.01 * 2 * 1.5**2 * np.cos(3 * t)),
        1: (lambda t: 0 * t, lambda t: 0 * t),
        3: (lambda t: 0 * t, lambda t: 0 * t),
    }
    newmark = []
    elements = 160
    for dt in (4e-3, 2e-3, 1e-3, 5e-4):
        start = time.process_time()
        w, v = newmark_response(section, prescribed, 10.0, dt, COMPARE, elements=elements, outputs=TAU)
        elapsed = time.process_time() - start
        newmark.append({"elements": elements, "dt": dt, "seconds": elapsed,
                        "max_rel_error": relative_error(w, v, ref_w, ref_v)})  # fmt: skip
        if newmark[-1]["max_rel_error"] <= 1e-6 or elapsed > 20:
            break
    reached = [c for c in newmark if c["max_rel_error"] <= 1e-6]
    if reached:
        at_target = {"seconds": reached[0]["seconds"], "estimated": False}
    else:
        # error ~ dt^order (fitted on the last two runs), time ~ 1/dt
        a, b = newmark[-2], newmark[-1]
        order = float(np.log(a["max_rel_error"] / b["max_rel_error"]) / np.log(a["dt"] / b["dt"]))
        dt_target = b["dt"] * (1e-6 / b["max_rel_error"]) ** (1 / order)
        at_target = {"seconds": b["seconds"] * b["dt"] / dt_target, "estimated": True, "fitted_order": order,
                     "dt": dt_target}  # fmt: skip
    convergence = []
    counts = [2, 4, 6, 8, 12, 16, 24, 32, 48, 64]
    for n in counts:
        w, v = transient_response(beam, ends, excitation, TAU, modes=n).displacements(COMPARE)
        pw, pv = reference.plain_modal(COMPARE, n)
        convergence.append(
            {"modes": n, "shifting": relative_error(w, v, ref_w, ref_v), "plain": relative_error(pw, pv, ref_w, ref_v)}
        )
    result = {
        "problem": "Fig. 2 blade, clamped-free, prescribed root motion W(0), V(0); tau in [0, 10]",
        "reference": "pretwist with 200 modes",
        "pretwist": pretwist,
        "newmark_fe": newmark,
        "newmark_at_1e-6": at_target,
        "ratios": {"newmark_at_1e-6_over_pretwist_seconds": at_target["seconds"] / seconds},
        "convergence_in_modes": convergence,
    }
    if plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 4))
        ax.loglog(counts, [c["shifting"] for c in convergence], "o-", label="with shifting functions (pretwist)")
        ax.loglog(counts, [c["plain"] for c in convergence], "s--", label="plain modal expansion")
        ax.set_xticks(counts)
        ax.set_xticklabels([str(n) for n in counts])
        ax.minorticks_off()
        ax.set_xlabel("number of modes")
        ax.set_ylabel("max relative error of W, V")
        ax.set_title("Fig. 2 blade under prescribed root motion", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(plot, dpi=120)
    return result


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--plot", help="write the convergence plot to this PNG")
    args = parser.parse_args()
    out = main(args.plot)
    print(json.dumps(out, indent=2) if args.json else out)
