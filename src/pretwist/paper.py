"""The paper's example beams, defined once: the tapered blade of Figs. 2 and 3 (and Examples
2 and 3), whose laws the seed README decodes (M = 1 − 0.1ξ).

Examples
--------
>>> fig2_blade().section(np.array([1.0])).M
array([0.9])
>>> print(fig2_beam_toml())
[beam]
B1 = "1 - 0.1*xi"
B2 = "100*(1 - 0.1*xi)**3"
twist = "pi*xi"
M = "1 - 0.1*xi"
"""

from __future__ import annotations

import numpy as np

from .beam import Beam

__all__ = ["FIG2_LAWS", "fig2_blade", "fig2_beam_toml"]

#: B1, B2, M of the Figs. 2–3 blade, and its twist θ = πξ (Fig. 2 also varies the tip angle).
FIG2_LAWS = {"B1": "1 - 0.1*xi", "B2": "100*(1 - 0.1*xi)**3", "twist": "pi*xi", "M": "1 - 0.1*xi"}

# the doctest's namespace
_ = np


def fig2_blade(twist: str | float = FIG2_LAWS["twist"]) -> Beam:
    """The tapered blade of Figs. 2–3, with the twist law ``twist`` (default θ = πξ)."""
    return Beam.principal(B1=FIG2_LAWS["B1"], B2=FIG2_LAWS["B2"], twist=twist, M=FIG2_LAWS["M"])


def fig2_beam_toml(twist: str = FIG2_LAWS["twist"]) -> str:
    """The blade's ``[beam]`` table for a problem file."""
    laws = {**FIG2_LAWS, "twist": twist}
    return "[beam]\n" + "\n".join(f'{name} = "{laws[name]}"' for name in ("B1", "B2", "twist", "M"))
