"""Campbell diagrams: natural frequencies against rotor speed, each physical mode tracked.

At every speed η the rotating beam's modes are computed (:mod:`pretwist.rotation` puts the
centrifugal tension and spin softening in the operator).  Column j of the diagram is one
physical mode followed across speeds, not the j-th sorted frequency: neighbouring speeds are
matched by the modal assurance criterion of the mode shapes,

    MAC(a, b) = (∫ M (Ŵa Ŵb + V̂a V̂b) dξ)² / (∫ M (Ŵa² + V̂a²) dξ · ∫ M (Ŵb² + V̂b²) dξ),

with an optimal assignment (``scipy.optimize.linear_sum_assignment``).  Where the assignment
is ambiguous (a matched MAC below :data:`MAC_CONFIDENT`, or a runner-up within
:data:`MAC_MARGIN` of it) the speed step is halved there, up to :data:`MAX_REFINEMENTS`
times, so that a crossing (untwisted blades, whose planes decouple: MAC 0 between flap and
edge) keeps its labels and a veering (pretwisted blades) is followed continuously.  Labels
come from the flap fraction of each mode at the first speed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._modal import ModalQuadrature, Modes, end_mass_gram
from ._values import freeze_arrays
from .beam import Beam
from .ends import Ends
from .errors import InvalidInputError
from .identification import flap_fractions, mode_labels

__all__ = ["Campbell", "campbell_diagram"]

FloatArray = NDArray[np.float64]

MAC_CONFIDENT = 0.9  # a matched MAC below this is ambiguous
MAC_MARGIN = 0.2  # ... and so is a runner-up within this of the match
MAX_REFINEMENTS = 6  # halvings of a speed step before the match is taken as it is
_EXTRA = 3  # modes computed beyond the tracked ones, so that a mode coming down is seen


@dataclass(frozen=True, kw_only=True)
class Campbell:
    """A Campbell diagram.

    Attributes
    ----------
    speeds
        η of each row, (n_speeds,).
    frequencies
        Λ of each tracked mode at each speed, (n_speeds, count): column j is one mode.
    error_estimate
        The eigen-solver's estimate of each entry, (n_speeds, count).
    labels
        ``flap k`` / ``edge k`` of each column, from its flap fraction at the first speed.
    flap_fraction
        Each tracked mode's flap fraction at each speed, (n_speeds, count).
    min_mac
        The smallest MAC between neighbouring speeds along any track (after refinement).
    refined_speeds
        The speeds inserted between the requested ones to resolve ambiguous matches.
    """

    speeds: FloatArray
    frequencies: FloatArray
    error_estimate: FloatArray
    labels: tuple[str, ...]
    flap_fraction: FloatArray
    min_mac: float
    refined_speeds: FloatArray

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def to_dict(self) -> dict[str, object]:
        """What ``pretwist campbell --json`` prints (dimensionless)."""
        return {
            "speeds": self.speeds, "frequencies": self.frequencies, "labels": list(self.labels),
            "error_estimate": self.error_estimate, "flap_fraction": self.flap_fraction, "min_mac": self.min_mac,
            "refined_speeds": self.refined_speeds,
        }  # fmt: skip


def _mac(a: Modes, b: Modes) -> FloatArray:
    """MAC between every mode of ``a`` (rows) and of ``b`` (columns), by the modal layer's mass product."""
    q = ModalQuadrature.of(a.beam, a)
    wb, vb = b.displacements(q.points)
    cross = (q.shape_w * q.mass) @ wb.T + (q.shape_v * q.mass) @ vb.T + end_mass_gram(a, b)
    na = np.sum((q.shape_w**2 + q.shape_v**2) * q.mass, axis=1) + np.diag(end_mass_gram(a, a))
    nb = np.sum((wb**2 + vb**2) * q.mass, axis=1) + np.diag(end_mass_gram(b, b))
    return np.asarray(cross**2 / np.outer(na, nb), dtype=float)


def campbell_diagram(
    beam: Beam,
    ends: Ends,
    speeds: ArrayLike,
    count: int,
    *,
    hub_radius: float = 0.0,
    precone: float = 0.0,
    method: str = "galerkin",
    tolerance: float = 1e-11,
) -> Campbell:
    """The first ``count`` modes of ``beam`` tracked across the rotor ``speeds`` η (increasing).

    Examples
    --------
    A uniform cantilever with equal rigidities: flap 1 rises from 3.516, and the in-plane mode
    below it obeys Λ_lag² = Λ_flap² − η².

    >>> c = campbell_diagram(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), [0, 2], 2)
    >>> np.round(c.frequencies[-1], 4), c.labels
    (array([4.1373, 3.6218]), ('flap 1', 'edge 1'))
    """
    from scipy.optimize import linear_sum_assignment

    from .modes import natural_frequencies

    eta = np.asarray(speeds, dtype=float).ravel()
    if eta.size == 0 or not np.all(np.isfinite(eta)) or np.any(eta < 0) or np.any(np.diff(eta) <= 0):
        raise InvalidInputError("speeds", eta.tolist()[:10], "one or more speeds >= 0, increasing")

    def solve(speed: float) -> Modes:
        rotating = beam.rotating(float(speed), hub_radius=hub_radius, precone=precone)
        return natural_frequencies(rotating, ends, count + _EXTRA, method=method, tolerance=tolerance)

    def match(previous: Modes, current: Modes, tracked: np.ndarray) -> tuple[np.ndarray, float, bool]:
        """Columns of ``current`` that continue the tracked rows of ``previous``; the smallest
        matched MAC, and whether the match is ambiguous."""
        mac = _mac(previous, current)[tracked]  # (count, count + extra)
        rows, cols = linear_sum_assignment(-mac)
        order = np.empty(count, dtype=int)
        order[rows] = cols
        matched = mac[rows, cols]
        runner = np.array(
            [np.max(np.delete(mac[r], c)) if mac.shape[1] > 1 else 0.0 for r, c in zip(rows, cols, strict=True)]
        )
        ambiguous = bool(np.any(matched < MAC_CONFIDENT) or np.any(runner > matched - MAC_MARGIN))
        return order, float(np.min(matched)), ambiguous

    first = solve(eta[0])
    fractions0 = flap_fractions(first)[:count]
    labels = tuple(mode_labels(fractions0))
    tracked = np.arange(count)
    rows_f, rows_e, rows_ff = [first.frequencies[:count]], [first.error_estimate[:count]], [fractions0]
    refined: list[float] = []
    min_mac = 1.0
    previous, previous_speed = first, float(eta[0])
    for target in eta[1:]:
        speed = float(target)
        step_depth = 0
        while True:
            current = solve(speed)
            order, worst, ambiguous = match(previous, current, tracked)
            if ambiguous and step_depth < MAX_REFINEMENTS and speed > previous_speed:
                speed = 0.5 * (previous_speed + speed)  # halve the step towards the ambiguity
                step_depth += 1
                continue
            min_mac = min(min_mac, worst)
            previous, previous_speed, tracked = current, speed, order
            if speed < float(target):
                refined.append(speed)
                speed, step_depth = float(target), 0
                continue
            break
        fractions = flap_fractions(previous)
        rows_f.append(previous.frequencies[tracked])
        rows_e.append(previous.error_estimate[tracked])
        rows_ff.append(fractions[tracked])
    return Campbell(
        speeds=eta, frequencies=np.array(rows_f), error_estimate=np.array(rows_e), labels=labels,
        flap_fraction=np.array(rows_ff), min_mac=min_mac, refined_speeds=np.array(refined),
    )  # fmt: skip
