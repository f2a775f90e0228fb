"""The direct harmonic solver (collocation of the strong form) against the modal series (Galerkin
modes of the weak form): two methods that share no numerical code, compared within the modal
estimate and to 1e-7 of the peak."""

from __future__ import annotations

import numpy as np

from pretwist.responses.harmonic import harmonic_response


def assert_direct_equals_modal(beam, ends, omega, loads, points: int = 11) -> None:
    x = np.linspace(0.0, 1.0, points)
    direct = harmonic_response(beam, ends, omega, loads)
    modal = harmonic_response(beam, ends, omega, loads, method="modal")
    (dw, dv), (mw, mv) = direct.amplitudes(x), modal.amplitudes(x)
    difference = max(np.max(np.abs(mw - dw)), np.max(np.abs(mv - dv)))
    assert difference <= modal.truncation_estimate + direct.truncation_estimate
    assert difference <= 1e-7 * np.max(np.abs(dw))
