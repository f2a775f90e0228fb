"""The root-motion transient of a real blade table (issue 21, item 6).

The issue's case moves the root of the NREL 5-MW table as F2 = 0.01 sin τ from rest. The
root then starts at speed 0.01 while the blade is still: a velocity jump, which excites every
mode with amplitude aₙ F2'(0)/Λn, so the exact modal series converges like N⁻² (measured: an
estimate of 9e-6 relative at 500 modes). That is the problem's mathematics, not a defect of
the series; pretwist now says so within a few solves (exit 3 with the reason) instead of after
500 modes, and converges fast when the start is consistent: with the matching initial velocity,
or a smooth start.
"""

from __future__ import annotations

import numpy as np
import pytest

from nrel_blade import dimensionless, nrel_columns
from pretwist import Beam, ConvergenceError, Ends
from pretwist.model.excitation import Excitation, InitialConditions
from pretwist.responses.transient import transient_response

CANTILEVER = Ends.from_restraints(left="clamped", right="free")
TAU = np.arange(0.0, 3.0 + 1e-9, 0.01)


def _nrel_table() -> Beam:
    d = dimensionless(nrel_columns())
    xi = d["xi"].copy()
    xi[0], xi[-1] = 0.0, 1.0
    return Beam.principal(**{k: {"xi": xi, "value": d[k]} for k in ("B1", "B2", "twist", "M")})


def test_a_root_that_starts_moving_from_rest_is_refused_with_its_reason_early() -> None:
    with pytest.raises(ConvergenceError, match=r"F2 starts moving at a finite rate \(0.01 at tau = 0\)") as caught:
        transient_response(_nrel_table(), CANTILEVER, Excitation.of(F={2: "0.01*sin(tau)"}), TAU, tolerance=1e-6)
    assert "with 96 modes" in str(caught.value)  # three solves (12, 24, 96), not 500 modes


@pytest.mark.parametrize(
    ("inputs", "initial", "most"),
    [
        ("0.01*sin(tau)", InitialConditions.of(W0_rate=0.01), 60),  # the matching initial velocity
        ("0.01*(1 - cos(tau))", InitialConditions(), 80),  # a smooth start
    ],
    ids=["matching-velocity", "smooth-start"],
)
def test_a_consistent_start_converges_fast_and_its_estimate_is_honest(inputs, initial, most) -> None:
    beam = _nrel_table()
    excitation = Excitation.of(F={2: inputs})
    result = transient_response(beam, CANTILEVER, excitation, TAU, initial=initial, tolerance=1e-6)
    assert result.modes.count <= most
    reference = transient_response(beam, CANTILEVER, excitation, TAU, initial=initial, modes=240)
    w, _ = result.displacements([1.0])
    w_ref, _ = reference.displacements([1.0])
    assert np.max(np.abs(w - w_ref)) <= result.truncation_estimate + reference.truncation_estimate
    assert np.max(np.abs(w - w_ref)) <= 1e-6 * np.max(np.abs(w_ref))
