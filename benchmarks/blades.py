"""Benchmark: real blade tables. The NREL 5-MW blade (49 stations, read linearly), 10 modes.

Compares, in one run and on process CPU time with one BLAS thread (medians):

* pretwist with its default settings;
* a sparse Hermite-cubic FE with elements on the stations, 4 and 8 per interval
  (benchmarks/_fe_sparse.py: vectorised assembly, shift-invert Lanczos);
* pybmodes (the bench extra) on its usual uniform meshes of 20 to 160 elements.

Errors are against the independent multiple-shooting reference of the tests
(tests/reference/shooting_reference.py, DOP853 at rtol 1e-13, good to ~2e-14).  Then station
scaling: the NREL properties resampled at 10 to 1000 stations, each size solved in a
fresh process (time, peak traced allocations, and the growth of the peak resident set),
with the fitted time exponent from 100 to 1000 stations; the shifting functions of the
1000-station table; and the root-motion transient of the NREL table with the automatic
mode count.

    python benchmarks/blades.py --json
"""

from __future__ import annotations

import os

os.environ["OPENBLAS_NUM_THREADS"] = "1"
os.environ["OMP_NUM_THREADS"] = "1"

import argparse  # noqa: E402
import json  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests"))
from _fe_sparse import cantilever_frequencies  # noqa: E402
from _pybmodes import cantilever_solver  # noqa: E402
from _timing import cpu_median  # noqa: E402
from nrel_blade import MAIN, dimensionless, nrel_columns, resampled  # noqa: E402
from pretwist import Beam, Ends, natural_frequencies, shifting_functions  # noqa: E402
from reference.shooting_reference import refine_roots  # noqa: E402

COUNT = 10
CANTILEVER = Ends.from_restraints(left="clamped", right="free")
LENGTH = 61.5  # m: TipRad 63 - HubRad 1.5 of the NREL 5-MW rotor


def beam_of(d: dict[str, np.ndarray]) -> Beam:
    return Beam.principal(
        **{k: {"xi": d["xi"], "value": d[k]} for k in ("B1", "B2", "twist", "M")}, interpolation="linear"
    )


def max_rel_error(values: np.ndarray, reference: np.ndarray) -> float:
    return float(np.max(np.abs(np.asarray(values)[: reference.size] - reference) / reference))


def no_twist_hz(table: dict[str, np.ndarray]) -> dict[str, object]:
    """The NREL blade read from its ElastoDyn main file with --no-twist, in Hz, against pybmodes
    on the same untwisted blade (40, 80, 160 elements): both tools' times, the digits on which
    they agree and the digits pybmodes itself converges to (80 against 160 elements)."""
    from pretwist.io.elastodyn import blade_beam, read_blade_file, read_main_file

    main_file = read_main_file(MAIN)
    beam, scale = blade_beam(read_blade_file(main_file.blade_file), main_file.length, twist=False)
    modes = natural_frequencies(beam, CANTILEVER, COUNT)
    twisted, _ = blade_beam(read_blade_file(main_file.blade_file), main_file.length)
    with_twist = scale.hertz(natural_frequencies(twisted, CANTILEVER, COUNT).frequencies)
    hz = scale.hertz(modes.frequencies)
    out: dict[str, object] = {
        "pretwist_hz": hz.tolist(),
        "pretwist_seconds": cpu_median(lambda: natural_frequencies(beam, CANTILEVER, COUNT), 11),
        "twist_changes_frequencies_by": (with_twist / hz - 1).tolist(),
    }
    peer = {}
    for elements in (40, 80, 160):
        solve = cantilever_solver(
            table["xi"], 0 * table["twist_deg"], table["mass"], table["flap"], table["edge"], LENGTH, elements, COUNT
        )
        if solve is None:
            return out
        peer[elements] = (scale.hertz(solve()), cpu_median(solve, 5))
    finest = peer[160][0]
    out["pybmodes"] = [{"elements": e, "hz": v.tolist(), "seconds": t} for e, (v, t) in peer.items()]
    out["digits_pretwist_agrees_with_pybmodes_160"] = float(-np.log10(np.max(np.abs(finest / hz - 1))))
    out["digits_pybmodes_converges_to_80_vs_160"] = float(-np.log10(np.max(np.abs(peer[80][0] / finest - 1))))
    return out


def pybmodes_case(table: dict[str, np.ndarray], elements: int, reference: np.ndarray) -> dict[str, float] | None:
    """The NREL blade in pybmodes, SI, on a uniform mesh of ``elements``."""
    solve = cantilever_solver(
        table["xi"], table["twist_deg"], table["mass"], table["flap"], table["edge"], LENGTH, elements, COUNT
    )
    if solve is None:
        return None
    values = solve()
    return {"elements": elements, "seconds": cpu_median(solve, 7), "max_rel_error": max_rel_error(values, reference)}


_CHILD = """
import json, sys, time, tracemalloc
sys.path.insert(0, {here!r})
import numpy as np
from blades import beam_of, resampled, CANTILEVER, COUNT
from pretwist import natural_frequencies
def peak_rss():
    # VmHWM belongs to this process image (ru_maxrss would carry the parent's peak across exec)
    with open("/proc/self/status") as status:
        return next(int(line.split()[1]) for line in status if line.startswith("VmHWM")) / 1024
table = resampled({stations})
if not {solve}:  # the baseline: the same process without the solve
    print(json.dumps({{"rss_mib": peak_rss()}}))
    raise SystemExit
modes = natural_frequencies(beam_of(table), CANTILEVER, COUNT)
rss = peak_rss()
samples = []
for _ in range({repeats}):
    start = time.process_time()
    modes = natural_frequencies(beam_of(table), CANTILEVER, COUNT)
    samples.append(time.process_time() - start)
tracemalloc.start()
natural_frequencies(beam_of(table), CANTILEVER, COUNT)
traced = tracemalloc.get_traced_memory()[1]
tracemalloc.stop()
print(json.dumps({{"stations": {stations}, "seconds": sorted(samples)[len(samples) // 2],
                  "traced_peak_mib": traced / 2**20, "rss_mib": rss, "resolution": modes.resolution,
                  "max_rel_estimate": float(np.max(modes.error_estimate / modes.frequencies))}}))
"""


def _child(stations: int, solve: bool) -> dict[str, object]:
    code = _CHILD.format(here=str(HERE), stations=stations, repeats=5, solve=solve)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=os.environ)
    result: dict[str, object] = json.loads(out.stdout.strip().splitlines()[-1])
    return result


def scaling(sizes: tuple[int, ...]) -> dict[str, object]:
    """Each size in a fresh process; the peak resident set is compared with that of the same
    process stopped before the solve (tracemalloc sees numpy's arrays, not SuperLU's factors)."""
    rows = []
    for n in sizes:
        row = _child(n, True)
        baseline = _child(n, False)
        row["rss_growth_mib"] = float(row.pop("rss_mib")) - float(baseline["rss_mib"])  # type: ignore[arg-type]
        rows.append(row)
    fit = [r for r in rows if 100 <= int(r["stations"]) <= 1000]  # type: ignore[call-overload]
    exponent = float(
        np.polyfit(np.log([float(r["stations"]) for r in fit]), np.log([float(r["seconds"]) for r in fit]), 1)[0]  # type: ignore[arg-type]
    )
    return {"rows": rows, "time_exponent_100_to_1000": exponent}


def main() -> dict[str, object]:
    table = nrel_columns()
    d = dimensionless(table)
    beam = beam_of(d)
    modes = natural_frequencies(beam, CANTILEVER, COUNT)
    roots, bracketed = refine_roots(beam, CANTILEVER.beta, modes.frequencies**2)
    assert bracketed.all()
    reference = np.sqrt(roots)
    error = np.abs(modes.frequencies - reference) / reference
    pretwist = {
        "seconds": cpu_median(lambda: natural_frequencies(beam, CANTILEVER, COUNT), 21),
        "max_rel_error": float(np.max(error)),
        "max_estimate_over_error": float(np.max(modes.error_estimate / reference / np.maximum(error, 2e-14))),
        "min_estimate_over_error": float(np.min(modes.error_estimate / reference / np.maximum(error, 2e-14))),
        "resolution": modes.resolution,
    }
    fe = []
    for per in (4, 8):
        values = cantilever_frequencies(d, per, COUNT)
        seconds = cpu_median(lambda p=per: cantilever_frequencies(d, p, COUNT), 11)
        fe.append({"per_interval": per, "seconds": seconds, "max_rel_error": max_rel_error(values, reference)})
    peer = [c for c in (pybmodes_case(table, e, reference) for e in (20, 40, 80, 160)) if c is not None]
    ratios = {f"fe_sparse_{c['per_interval']}_over_pretwist_seconds": c["seconds"] / pretwist["seconds"] for c in fe}
    if peer:
        best = min(peer, key=lambda c: c["max_rel_error"])
        ratios["pybmodes_best_over_pretwist_seconds"] = best["seconds"] / pretwist["seconds"]
    big = beam_of(resampled(1000))
    statics = {"stations": 1000, "seconds": cpu_median(lambda: shifting_functions(big, CANTILEVER), 5)}
    return {
        "problem": "NREL 5-MW blade, 49 stations read linearly, clamped-free, first 10 frequencies",
        "reference": "multiple shooting, DOP853 rtol 1e-13 (tests/reference/shooting_reference.py)",
        "pretwist": pretwist,
        "fe_sparse_hermite": fe,
        "pybmodes": peer,
        "ratios": ratios,
        "scaling": scaling((10, 20, 50, 100, 200, 500, 1000)),
        "shifting_functions": statics,
        "root_motion_transient": transient(beam),
        "elastodyn_no_twist": no_twist_hz(table),
    }


def transient(beam: Beam) -> dict[str, object]:
    """W(0) = 0.02 (1 - cos 2 tau), V(0) = 0.01 sin^2(1.5 tau) prescribed; 1001 instants, 101 stations."""
    from pretwist.model.excitation import Excitation
    from pretwist.responses.transient import transient_response

    inf = float("inf")
    ends = Ends(beta=(inf, inf, inf, inf, 0.0, 0.0, 0.0, 0.0))
    excitation = Excitation.of(F={2: "0.02*(1 - cos(2*tau))", 4: "0.01*sin(1.5*tau)**2"})
    tau, xi = np.linspace(0.0, 10.0, 1001), np.linspace(0.0, 1.0, 101)

    def run():
        result = transient_response(beam, ends, excitation, tau)
        result.displacements(xi)
        return result

    result = run()
    return {
        "seconds": cpu_median(run, 3, warmup=0),
        "mode_counts": [c for c, _ in result.convergence],
        "truncation_estimate": result.truncation_estimate,
    }


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="the whole result (default: the ratios and pretwist's row)")
    measured = main()
    shown = measured if parser.parse_args().json else {k: measured[k] for k in ("pretwist", "ratios")}
    print(json.dumps(shown, indent=2))
