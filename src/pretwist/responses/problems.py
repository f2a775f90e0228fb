"""Typed problems: each carries what its solver needs and knows that solver.

A sweep maps ``problem -> problem.solve()``; the CLI builds one from a problem file and
prints ``result.to_dict(...)``.  They are frozen values: they compare by their data and
pickle (laws, time functions and loads pickle by their source).

Examples
--------
>>> from pretwist.io.paper import fig2_blade
>>> problem = ModalProblem(beam=fig2_blade(), ends=Ends.from_restraints(left="clamped", right="free"), count=2)
>>> problem == ModalProblem(beam=fig2_blade(), ends=problem.ends, count=2)
True
>>> round(float(problem.solve().frequencies[0]), 6)
3.998449
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..defaults import HARMONIC_TOLERANCE, MODE_TOLERANCE, TRANSIENT_TOLERANCE
from ..model.beam import Beam
from ..model.ends import Ends
from ..model.excitation import Excitation, HarmonicLoads, InitialConditions
from ..solvers.frequencies import EigenSolver, natural_frequencies
from ..solvers.modes import Modes
from .damping import FamilyDamping
from .harmonic import HarmonicResponse, harmonic_response
from .transient import Transient, transient_response

__all__ = ["ModalProblem", "TransientProblem", "HarmonicProblem"]


@dataclass(frozen=True, kw_only=True)
class ModalProblem:
    """Natural frequencies and modes (Eqs. 38–44): :func:`~pretwist.solvers.frequencies.natural_frequencies`.

    Examples
    --------
    >>> round(float(ModalProblem(beam=Beam.uniform(), ends=Ends.from_restraints(left="clamped", right="free"),
    ...                          count=1).solve().frequencies[0]), 8)
    3.51601527
    """

    beam: Beam
    ends: Ends
    count: int = 10
    method: str | EigenSolver = "galerkin"
    tolerance: float = MODE_TOLERANCE

    def solve(self) -> Modes:
        return natural_frequencies(self.beam, self.ends, self.count, method=self.method, tolerance=self.tolerance)


@dataclass(frozen=True, kw_only=True)
class TransientProblem:
    """Forced vibration at the instants ``tau`` (Eqs. 15–49): :func:`~pretwist.responses.transient.transient_response`.

    Examples
    --------
    >>> from pretwist.model.excitation import Excitation
    >>> r = TransientProblem(beam=Beam.uniform(), ends=Ends.from_restraints(left="clamped", right="hinged"),
    ...                      excitation=Excitation.of(F={6: "0.01*tau**2"}), tau=(1.0,)).solve()
    >>> round(float(r.displacements(np.array([1.0]))[0][0, 0]), 10)  # the hinge follows F6
    0.01
    """

    beam: Beam
    ends: Ends
    excitation: Excitation
    tau: tuple[float, ...]
    initial: InitialConditions | None = None
    damping: float | tuple[float, ...] | FamilyDamping = 0.0
    modes: int | None = None
    tolerance: float = TRANSIENT_TOLERANCE
    eigensolver: str | EigenSolver = "galerkin"
    mode_tolerance: float = MODE_TOLERANCE

    def solve(self) -> Transient:
        return transient_response(
            self.beam, self.ends, self.excitation, np.array(self.tau), initial=self.initial, modes=self.modes,
            tolerance=self.tolerance, damping=_damping_argument(self.damping),
            eigensolver=self.eigensolver, mode_tolerance=self.mode_tolerance,
        )  # fmt: skip


def _damping_argument(damping: float | tuple[float, ...] | FamilyDamping) -> float | list[float] | FamilyDamping:
    return list(damping) if isinstance(damping, tuple) else damping


@dataclass(frozen=True, kw_only=True)
class HarmonicProblem:
    """The steady response at ϖ = ``omega`` (Eqs. 60–63): :func:`~pretwist.responses.harmonic.harmonic_response`.

    Examples
    --------
    >>> from pretwist.model.excitation import HarmonicPoint
    >>> tip = HarmonicLoads.of(points=(HarmonicPoint(at=1.0, P=1.0),))
    >>> r = HarmonicProblem(beam=Beam.uniform(), ends=Ends.from_restraints(left="clamped", right="free"), omega=0.0,
    ...                     loads=tip).solve()
    >>> round(float(r.amplitudes([1.0])[0][0].real), 12)
    0.333333333333
    """

    beam: Beam
    ends: Ends
    omega: float
    loads: HarmonicLoads
    method: str = "direct"
    damping: float | tuple[float, ...] | FamilyDamping = 0.0
    tolerance: float = HARMONIC_TOLERANCE
    modes: int | None = None
    eigensolver: str | EigenSolver = "galerkin"
    mode_tolerance: float = MODE_TOLERANCE

    def solve(self) -> HarmonicResponse:
        return harmonic_response(
            self.beam, self.ends, self.omega, self.loads, method=self.method,
            damping=_damping_argument(self.damping),
            tolerance=self.tolerance, modes=self.modes, eigensolver=self.eigensolver,
            mode_tolerance=self.mode_tolerance,
        )  # fmt: skip
