"""Campbell diagram of the NREL 5-MW blade: pretwist against pybmodes in the same run.

25 speeds from 0 to 12 rpm, 6 modes, hub radius 1.5 m, precone −2.5°, the blade file's
stations read linearly with AdjBlMs applied.  pybmodes (the bench extra) solves each speed on
uniform meshes of 80 and 160 elements; its sorted frequencies are compared with pretwist's
sorted ones.  Process CPU time, one BLAS thread, medians of several runs.  Prints JSON.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests"))

from _pybmodes import cantilever_solver  # noqa: E402
from _timing import cpu_median  # noqa: E402
from nrel_blade import DATA, nrel_columns  # noqa: E402
from pretwist import Ends  # noqa: E402
from pretwist.io.elastodyn import blade_beam, read_blade_file  # noqa: E402
from pretwist.responses.campbell import campbell_diagram  # noqa: E402

RPM = np.linspace(0.0, 12.0, 25)
COUNT = 6
LENGTH, HUB, PRECONE_DEG = 61.5, 1.5, -2.5


def main() -> dict[str, object]:
    beam, scaling = blade_beam(read_blade_file(DATA), LENGTH)
    cantilever = Ends.from_restraints(left="clamped", right="free")
    eta = RPM * 2 * math.pi / 60 * scaling.time

    def pretwist_run():
        return campbell_diagram(
            beam, cantilever, eta, COUNT, hub_radius=HUB / LENGTH, precone=math.radians(PRECONE_DEG)
        )

    diagram = pretwist_run()
    hz = scaling.hertz(diagram.frequencies)
    out: dict[str, object] = {
        "problem": "NREL 5-MW blade, 25 speeds 0-12 rpm, 6 tracked modes, hub 1.5 m, precone -2.5 deg",
        "pretwist": {
            "seconds": cpu_median(pretwist_run, 3),
            "labels": list(diagram.labels),
            "hz_at_12_rpm": hz[-1].tolist(),
            "min_mac": diagram.min_mac,
            "refined_speeds": int(diagram.refined_speeds.size),
        },
    }
    table = nrel_columns()
    peers = []
    for elements in (80, 160):
        solvers = [
            cantilever_solver(
                table["xi"],
                table["twist_deg"],
                table["mass"],
                table["flap"],
                table["edge"],
                LENGTH,
                elements,
                COUNT,
                rpm=float(r),
                hub_radius=HUB,
                precone_deg=PRECONE_DEG,
            )  # fmt: skip
            for r in RPM
        ]
        if any(s is None for s in solvers):
            out["pybmodes"] = "not installed (pip install 'pretwist[bench]')"
            return out

        def peer_run(solvers=solvers):
            return np.array([s() for s in solvers])  # type: ignore[misc]

        values = scaling.hertz(peer_run())
        sorted_ours = np.sort(hz, axis=1)
        peers.append({
            "elements": elements,
            "seconds": cpu_median(peer_run, 3),
            "hz_at_12_rpm": values[-1].tolist(),
            "digits_of_agreement": float(-np.log10(np.max(np.abs(values / sorted_ours - 1)))),
        })  # fmt: skip
    out["pybmodes"] = peers
    out["digits_pybmodes_80_vs_160"] = float(
        -np.log10(np.max(np.abs(np.array(peers[0]["hz_at_12_rpm"]) / np.array(peers[1]["hz_at_12_rpm"]) - 1)))
    )
    out["ratio_pybmodes_160_over_pretwist_seconds"] = peers[1]["seconds"] / out["pretwist"]["seconds"]  # type: ignore[index]
    return out


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print the whole result as JSON")
    parser.parse_args()
    print(json.dumps(main(), indent=2))
