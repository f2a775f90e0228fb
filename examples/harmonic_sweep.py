"""A frequency response of the Fig. 2 blade (theta = pi xi): a tip force P = sin(w tau) swept over
w, by the modal series, with 2% modal damping; its peaks lie at the natural frequencies, and at a
few frequencies the undamped modal series equals the exact direct solution.

    python examples/harmonic_sweep.py [frf.png]

The same from the command line (a problem file with [harmonic] and [[harmonic.point]] at = 1):

    pretwist harmonic P.toml --xi 1 --band 0.5:60:0.05 --plot frf.png
"""

from __future__ import annotations

import sys

import numpy as np

from pretwist import Ends, natural_frequencies
from pretwist.io.paper import fig2_blade
from pretwist.model.excitation import HarmonicLoads, HarmonicPoint
from pretwist.responses.harmonic import frequency_response, harmonic_response

ENDS = Ends.from_restraints(left="clamped", right="free")
TIP_FORCE = HarmonicLoads.of(points=(HarmonicPoint(at=1.0, P=1.0),))


def main(plot: str | None = None) -> dict[str, object]:
    beam = fig2_blade()
    band = np.linspace(0.5, 60.0, 1191)
    w, v = frequency_response(beam, ENDS, band, TIP_FORCE, [1.0], damping=0.02)
    amplitude = np.hypot(np.abs(w[:, 0]), np.abs(v[:, 0]))
    peaks = band[1:-1][(amplitude[1:-1] > amplitude[:-2]) & (amplitude[1:-1] > amplitude[2:])]
    lam = natural_frequencies(beam, ENDS, 4).frequencies
    if plot:
        from pretwist.report.plotting import plot_frf

        plot_frf(band, np.array([1.0]), w, v, plot)
    # undamped: the modal series against the direct solution, between the resonances
    checks = [2.0, 10.0, 30.0]
    difference = 0.0
    for omega in checks:
        modal = harmonic_response(beam, ENDS, omega, TIP_FORCE, method="modal", tolerance=1e-10).amplitudes([1.0])
        direct = harmonic_response(beam, ENDS, omega, TIP_FORCE).amplitudes([1.0])
        scale = max(abs(direct[0][0]), abs(direct[1][0]))
        difference = max(difference, *(abs(m[0] - d[0]) / scale for m, d in zip(modal, direct, strict=True)))
    print(
        "peaks at "
        + ", ".join(f"{p:.2f}" for p in peaks)
        + "; natural frequencies "
        + ", ".join(f"{x:.2f}" for x in lam)
    )
    print(f"undamped modal against direct at {checks}: {difference:.1e} of the amplitude")
    return {"peaks": peaks.tolist(), "natural_frequencies": lam.tolist(), "band_step": float(band[1] - band[0]),
            "modal_minus_direct": float(difference)}  # fmt: skip


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
