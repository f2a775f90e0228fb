"""The Campbell diagram of the NREL 5-MW blade: six modes tracked from 0 to 12.1 rpm (rated), with
the hub radius (1.5 m) and precone (-2.5 deg) of its ElastoDyn files, against the per-revolution lines nP.

    python examples/campbell_nrel.py [campbell.png]

The same from the command line, from the main file (speeds 0 to its RotSpeed):

    pretwist campbell --elastodyn MAIN.dat --count 6 --json --plot campbell.png
"""

from __future__ import annotations

import math
import sys

import numpy as np

from pretwist import Ends
from pretwist.datasets import nrel_5mw
from pretwist.io.elastodyn import blade_beam, read_blade_file, read_main_file
from pretwist.responses.campbell import campbell_diagram

MAIN = nrel_5mw().main  # the NREL 5-MW files shipped with pretwist (OpenFAST r-test)
RATED_RPM = 12.1


def main(plot: str | None = None) -> dict[str, object]:
    files = read_main_file(MAIN)
    beam, scaling = blade_beam(read_blade_file(files.blade_file), files.length)
    rpm = np.linspace(0.0, RATED_RPM, 25)
    eta = rpm * 2 * math.pi / 60 * scaling.time  # rotor speed in the paper's time unit
    diagram = campbell_diagram(
        beam, Ends.from_restraints(left="clamped", right="free"), eta, 6,
        hub_radius=files.hub_radius / files.length, precone=math.radians(files.precone_deg),
    )  # fmt: skip
    hz = scaling.hertz(diagram.frequencies)
    if plot:
        from pretwist.report.plotting import plot_campbell

        plot_campbell(rpm, hz, diagram.labels, plot, si=True, rated=RATED_RPM)
    for label, start, end in zip(diagram.labels, hz[0], hz[-1], strict=True):
        print(f"{label:7s} {start:.4f} Hz at rest -> {end:.4f} Hz at {RATED_RPM} rpm")
    # where a tracked mode crosses a per-revolution line nP (f = n rpm / 60), below rated speed
    crossings = [
        (label, n) for j, label in enumerate(diagram.labels) for n in range(1, 7)
        if np.any(np.diff(np.sign(hz[:, j] - n * rpm / 60)) != 0)
    ]  # fmt: skip
    return {
        "labels": list(diagram.labels), "hz_at_rest": hz[0].tolist(), "hz_at_rated": hz[-1].tolist(),
        "min_mac": diagram.min_mac, "max_error_estimate_hz": float(np.max(scaling.hertz(diagram.error_estimate))),
        "crossings_below_rated": crossings,
    }  # fmt: skip


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
