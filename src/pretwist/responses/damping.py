"""Modal damping given by mode family, as an ElastoDyn blade file gives it.

An ElastoDyn blade file gives the structural damping of three modes, in percent of critical:
BldFlDmp(1) and BldFlDmp(2) of the first two flap modes and BldEdDmp(1) of the first edge mode.
:class:`FamilyDamping` holds such ratios by family and assigns them to computed modes by their
labels (``flap k``, ``edge k``, :func:`pretwist.solvers.identification.mode_labels`): ζ of ``flap k`` is
the k-th flap ratio, and a mode beyond the ratios given takes its family's last one (ElastoDyn
has no higher modes; the last given is the nearest estimate, and leaving them undamped would
let them ring for ever).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidInputError

if TYPE_CHECKING:
    from ..solvers.modes import Modes

__all__ = ["FamilyDamping"]


@dataclass(frozen=True, kw_only=True)
class FamilyDamping:
    """Damping ratios ζ (fractions of critical, not percent) by mode family.

    Examples
    --------
    >>> from pretwist import Beam, Ends, natural_frequencies
    >>> cantilever = Ends.from_restraints(left="clamped", right="free")
    >>> modes = natural_frequencies(Beam.principal(B1=1.0, B2=4.0), cantilever, 4)
    >>> damping = FamilyDamping(flap=(0.01, 0.02), edge=(0.03,))
    >>> damping.ratios(modes).tolist()  # flap 1, edge 1, flap 2, edge 2
    [0.01, 0.03, 0.02, 0.03]
    """

    flap: tuple[float, ...]  # ζ of flap 1, flap 2, ...
    edge: tuple[float, ...]  # ζ of edge 1, ...
    source: str = ""  # where the ratios come from, for messages and reports

    def __post_init__(self) -> None:
        for family in ("flap", "edge"):
            values = getattr(self, family)
            if not values or any(not (0.0 <= float(v) < 1.0) for v in values):
                raise InvalidInputError(f"damping.{family}", list(values), "one or more damping ratios in [0, 1)")

    @classmethod
    def from_elastodyn(cls, percent: tuple[float, float, float], source: str = "") -> FamilyDamping:
        """BldFlDmp(1), BldFlDmp(2) and BldEdDmp(1), in percent of critical, as ratios."""
        flap1, flap2, edge1 = (float(p) / 100.0 for p in percent)
        return cls(flap=(flap1, flap2), edge=(edge1,), source=source)

    def ratios(self, modes: Modes) -> NDArray[np.float64]:
        """ζ of each of ``modes``, by its label: shape (modes.count,)."""
        from ..solvers.identification import flap_fractions, mode_labels

        out = []
        for label in mode_labels(flap_fractions(modes)):
            family, number = label.split()
            values = self.flap if family == "flap" else self.edge
            out.append(float(values[min(int(number), len(values)) - 1]))
        return np.array(out)

    def describe(self) -> str:
        """One line: the ratios in percent and their source."""
        flap = ", ".join(f"flap {k + 1} {100 * v:g}%" for k, v in enumerate(self.flap))
        edge = ", ".join(f"edge {k + 1} {100 * v:g}%" for k, v in enumerate(self.edge))
        where = f" from {self.source}" if self.source else ""
        return f"modal damping {flap}, {edge} (higher modes: their family's last){where}"

    def to_dict(self) -> dict[str, object]:
        """The ratios by family and their source."""
        return {"flap": list(self.flap), "edge": list(self.edge), "source": self.source}


#: What a damping argument may be: one ratio for every mode, one per mode, or by family.
Damping = float | tuple[float, ...] | list[float] | NDArray[np.float64] | FamilyDamping


def modal_damping(damping: object, modes: Modes) -> NDArray[np.float64]:
    """ζₙ of each of ``modes`` (shape (modes.count,)): one ratio for all, the first
    ``modes.count`` of one per mode, or :meth:`FamilyDamping.ratios`; each in [0, 1).

    Examples
    --------
    >>> from pretwist import Beam, Ends, natural_frequencies
    >>> modes = natural_frequencies(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), 2)
    >>> modal_damping(0.02, modes).tolist(), modal_damping([0.01, 0.02, 0.03], modes).tolist()
    ([0.02, 0.02], [0.01, 0.02])
    """
    count = modes.count
    if isinstance(damping, FamilyDamping):
        return damping.ratios(modes)
    z = np.asarray(damping, dtype=float)
    if z.ndim == 0:
        z = np.full(count, float(z))
    if z.ndim != 1 or z.size < count:
        raise InvalidInputError("damping", np.asarray(damping).tolist(), f"a ratio or one ratio per mode ({count})")
    z = z[:count]
    if not np.all(np.isfinite(z)) or np.any((z < 0) | (z >= 1)):
        raise InvalidInputError("damping", z.tolist(), "modal damping ratios must lie in [0, 1)")
    return z


def is_damped(damping: object) -> bool:
    """Whether any ratio of ``damping`` is non-zero."""
    if isinstance(damping, FamilyDamping):
        return any(v != 0 for v in (*damping.flap, *damping.edge))
    return bool(np.any(np.atleast_1d(np.asarray(damping, dtype=float)) != 0))
