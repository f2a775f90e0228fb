"""How far a modal series is from its tolerance: the rule the transient and the harmonic
responses share to stop early, with a count, when a series cannot converge within MAX_MODES."""

from __future__ import annotations

import numpy as np

__all__ = ["predicted_count"]


def predicted_count(history: list[tuple[int, float]], target: float) -> int:
    """The count at which the estimates, falling like N^-α (α from the last two), meet ``target``
    (0 before two falling estimates).

    Parameters
    ----------
    history
        (mode count, truncation estimate) of each try, in order.
    target
        The estimate to reach.

    Returns
    -------
    int
        The predicted count (at most 1e9), or 0 when the estimates do not yet fall.

    Examples
    --------
    >>> predicted_count([(12, 1e-4), (24, 2.5e-5)], 1e-8)  # N^-2: 24 * sqrt(2500)
    1200
    """
    if len(history) < 2 or not (history[-1][1] > 0 and history[-2][1] > history[-1][1]):
        return 0
    (n0, e0), (n1, e1) = history[-2], history[-1]
    alpha = float(np.clip(np.log(e0 / e1) / np.log(n1 / n0), 1.0, 8.0))
    return int(min(np.ceil(n1 * (e1 / target) ** (1.0 / alpha)), 1e9))
