"""The NREL 5-MW blade from its OpenFAST ElastoDyn files: frequencies in Hz with flap/edge
labels, and the ElastoDyn mode-shape polynomials, with and without the structural twist.

    python examples/nrel_elastodyn.py

The same from the command line:

    pretwist datasets --copy nrel        # NREL's files, shipped with pretwist
    pretwist modes --elastodyn nrel/5MW_Land_DLL_WTurb/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat --count 6
"""

from __future__ import annotations

from pretwist import Ends, natural_frequencies
from pretwist.datasets import nrel_5mw
from pretwist.io.elastodyn import blade_beam, read_blade_file, read_main_file
from pretwist.io.polynomials import modal_report
from pretwist.solvers.identification import flap_fractions, mode_labels

MAIN = nrel_5mw().main  # the NREL 5-MW files shipped with pretwist (OpenFAST r-test)


def main() -> dict[str, object]:
    elastodyn = read_main_file(MAIN)  # TipRad - HubRad = 61.5 m, and the blade file it names
    blade = read_blade_file(elastodyn.blade_file)  # AdjBlMs = 1.04536 is applied by blade_beam
    cantilever = Ends.from_restraints(left="clamped", right="free")
    numbers: dict[str, object] = {"length_m": elastodyn.length}
    for twist in (True, False):
        beam, scaling = blade_beam(blade, elastodyn.length, twist=twist)
        modes = natural_frequencies(beam, cantilever, 6)
        hz = scaling.hertz(modes.frequencies)
        labels = mode_labels(flap_fractions(modes))
        key = "twisted" if twist else "untwisted"
        numbers[f"{key}_hz"] = [float(f) for f in hz]
        numbers[f"{key}_labels"] = labels
        if not twist:
            numbers["polynomials"] = modal_report(modes, scaling)["elastodyn"]
        print(f"{key}: " + ", ".join(f"{label} {f:.4f} Hz" for label, f in zip(labels, hz, strict=True)))
    return numbers


if __name__ == "__main__":
    main()
