"""Random adversarial beams and ends, for the randomised tests and the benchmark sweep.

Each case draws smooth laws (B1, B2/B1 from 1.0001 to 1e4, a twist of up to 3 pi
that may vary quickly, a mass falling to 0.05 at the tip), and eight springs
log-uniform in [1e-8, 1e8] mixed with 0 and inf; a few cases are free-free or
hinged-free.  The same seed gives the same cases.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pretwist import Beam, Ends


@dataclass(frozen=True)
class Case:
    seed: int
    beam: Beam
    ends: Ends
    text: str


def _spring(rng: np.random.Generator) -> float:
    u = rng.random()
    if u < 0.2:
        return 0.0
    if u < 0.4:
        return math.inf
    return float(10.0 ** rng.uniform(-8, 8))


def _ends(rng: np.random.Generator) -> Ends:
    kind = rng.random()
    if kind < 0.1:
        return Ends.from_restraints(left="free", right="free")
    if kind < 0.2:
        return Ends.from_restraints(left="hinged", right="free")
    return Ends.from_betas([_spring(rng) for _ in range(8)])


def case(seed: int) -> Case:
    """One random beam with its ends."""
    rng = np.random.default_rng(seed)
    b1 = f"{rng.uniform(0.3, 3):.4g}*(1 + {rng.uniform(-0.6, 0.6):.3g}*xi)**{rng.integers(1, 4)}"
    ratio = 10.0 ** rng.uniform(np.log10(1.0001), 4)
    b2 = f"{ratio:.6g}*({b1})*(1 + {rng.uniform(-0.3, 0.3):.3g}*sin({rng.uniform(0.5, 2):.3g}*pi*xi))"
    turns = rng.uniform(0, 3)
    twist = rng.choice(
        [
            f"{turns:.4g}*pi*xi",
            f"{turns:.4g}*pi*sin({rng.integers(1, 3)}*pi*xi)",
            f"{turns:.4g}*pi*xi**2",
        ]
    )
    tip = rng.uniform(0.05, 1.0)
    mass = f"{rng.uniform(0.5, 2):.3g}*exp({math.log(tip):.4g}*xi)"
    beam = Beam.principal(B1=b1, B2=b2, twist=str(twist), M=mass)
    ends = _ends(rng)
    text = f"seed {seed}: B1 = {b1}, B2 = {b2}, twist = {twist}, M = {mass}, {ends.describe()}"
    return Case(seed, beam, ends, text)


def cases(first: int, count: int) -> list[Case]:
    return [case(seed) for seed in range(first, first + count)]
