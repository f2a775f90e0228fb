"""What drives the beam: boundary inputs, loads and initial conditions (Eqs. 3–14).

Boundary inputs act through the end springs: Fi(τ) is a prescribed slope or
displacement seen through spring βi, and F*i(τ) an end moment or shear;
together they form F̄i = γi1 Fi + γi2 F*i (Eq. 13).  Two combinations are
contradictory and refused when the excitation meets the ends:

* F*i with βi = ∞: the quantity is prescribed, so an end load there does nothing;
* Fi with βi = 0: no spring carries the prescribed motion.

Distributed loads P(ξ, τ), Q(ξ, τ) act in z (on W) and y (on V); point loads
act at any ξ0 with their own time functions.  Initial conditions are laws of ξ.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidInputError
from .ends import Ends, input_index
from .laws import Law, as_law
from .timefunctions import SpaceTimeFunction, TimeFunction, as_space_time_function, as_time_function

__all__ = ["Excitation", "PointLoad", "InitialConditions", "HarmonicLoads", "HarmonicPoint"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, kw_only=True)
class PointLoad:
    """Concentrated loads P(τ) δ(ξ − at) in z and Q(τ) δ(ξ − at) in y.

    Examples
    --------
    >>> from pretwist.model.timefunctions import as_time_function
    >>> p = PointLoad(at=0.5, P=as_time_function("sin(tau)", field_name="P"))
    >>> p.at, float(p.P(np.array([np.pi / 2]))[0])
    (0.5, 1.0)
    """

    at: float
    P: TimeFunction = field(default_factory=TimeFunction.zero)
    Q: TimeFunction = field(default_factory=TimeFunction.zero)

    def __post_init__(self) -> None:
        if isinstance(self.at, bool) or not isinstance(self.at, int | float) or not 0.0 <= float(self.at) <= 1.0:
            raise InvalidInputError("excitation.point.at", self.at, "a station in [0, 1]")


def _index_map(values: Mapping[object, object] | None, name: str) -> dict[int, TimeFunction]:
    out: dict[int, TimeFunction] = {}
    for key, fn in (values or {}).items():
        i = input_index(key, f"excitation.{name}")
        tf = fn if isinstance(fn, TimeFunction) else as_time_function(fn, field_name=f"excitation.{name}.{i}")
        if not tf.is_zero:
            out[i] = tf
    return out


@dataclass(frozen=True, kw_only=True)
class Excitation:
    """Boundary inputs Fi, F*i (keys 1..8), distributed and point loads.

    Examples
    --------
    Example 1 of the paper: F6 = 0.01 τ² at the hinged end.

    >>> ex = Excitation.of(F={6: "0.01*tau**2"})
    >>> sorted(ex.F), float(ex.F[6](2.0))
    ([6], 0.04)
    """

    F: Mapping[int, TimeFunction] = field(default_factory=dict)
    Fstar: Mapping[int, TimeFunction] = field(default_factory=dict)
    P: SpaceTimeFunction = field(default_factory=SpaceTimeFunction.zero)
    Q: SpaceTimeFunction = field(default_factory=SpaceTimeFunction.zero)
    points: tuple[PointLoad, ...] = ()

    @classmethod
    def of(
        cls,
        *,
        F: Mapping[object, object] | None = None,
        Fstar: Mapping[object, object] | None = None,
        P: object = 0.0,
        Q: object = 0.0,
        points: tuple[PointLoad, ...] = (),
    ) -> Excitation:
        """Build from plain values (expressions, numbers, series, callables)."""
        return cls(
            F=_index_map(F, "F"),
            Fstar=_index_map(Fstar, "Fstar"),
            P=as_space_time_function(P, field_name="excitation.P"),
            Q=as_space_time_function(Q, field_name="excitation.Q"),
            points=tuple(points),
        )

    @property
    def has_boundary_inputs(self) -> bool:
        return bool(self.F) or bool(self.Fstar)

    def check_against(self, ends: Ends) -> None:
        """Refuse inputs that the ends make contradictory (see the module docstring)."""
        ends.check_inputs(
            {i: f.description for i, f in self.F.items()},
            {i: f.description for i, f in self.Fstar.items()},
            "excitation",
        )

    def boundary(self, ends: Ends) -> dict[int, tuple[float, TimeFunction | None, float, TimeFunction | None]]:
        """For each driven i: (γi1, Fi, γi2, F*i), so F̄i = γi1 Fi + γi2 F*i (Eq. 13)."""
        g1, g2 = ends.gamma1, ends.gamma2
        return {
            i: (float(g1[i - 1]), self.F.get(i), float(g2[i - 1]), self.Fstar.get(i))
            for i in sorted(set(self.F) | set(self.Fstar))
        }

    def breakpoints(self) -> tuple[float, ...]:
        fns = [*self.F.values(), *self.Fstar.values()]
        fns += [f for p in self.points for f in (p.P, p.Q)]
        return tuple(sorted({b for f in fns for b in f.breakpoints}))


@dataclass(frozen=True, kw_only=True)
class InitialConditions:
    """W0(ξ), V0(ξ), Ẇ0(ξ), V̇0(ξ) of Eq. (14); all zero by default.

    Examples
    --------
    >>> ic = InitialConditions.of(W0="sin(pi*xi)")
    >>> round(float(ic.W0(np.array([0.5]))[0]), 12)
    1.0
    """

    W0: Law = field(default_factory=lambda: Law.constant(0.0))
    V0: Law = field(default_factory=lambda: Law.constant(0.0))
    W0_rate: Law = field(default_factory=lambda: Law.constant(0.0))
    V0_rate: Law = field(default_factory=lambda: Law.constant(0.0))

    @classmethod
    def of(
        cls, *, W0: object = 0.0, V0: object = 0.0, W0_rate: object = 0.0, V0_rate: object = 0.0
    ) -> InitialConditions:
        return cls(
            W0=as_law(W0, field_name="initial.W0"),
            V0=as_law(V0, field_name="initial.V0"),
            W0_rate=as_law(W0_rate, field_name="initial.W0_rate"),
            V0_rate=as_law(V0_rate, field_name="initial.V0_rate"),
        )

    @property
    def is_zero(self) -> bool:
        laws = (self.W0, self.V0, self.W0_rate, self.V0_rate)
        return all(law.is_zero for law in laws)


# --- the steady harmonic loads (Eqs. 56–63): amplitudes of e^{iϖτ} ---------------------------


@dataclass(frozen=True, kw_only=True)
class HarmonicPoint:
    """Point load amplitudes P̂ (z) and Q̂ (y) at ``at``.

    Examples
    --------
    >>> HarmonicPoint(at=0.5, P=0.003).Q
    0.0
    """

    at: float
    P: float = 0.0
    Q: float = 0.0

    def __post_init__(self) -> None:
        if isinstance(self.at, bool) or not isinstance(self.at, int | float) or not 0.0 <= float(self.at) <= 1.0:
            raise InvalidInputError("harmonic.point.at", self.at, "a station in [0, 1]")
        for name in ("P", "Q"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(float(v)):
                raise InvalidInputError(f"harmonic.point.{name}", v, "a finite amplitude")


def _amplitudes(values: Mapping[object, object] | None, name: str) -> dict[int, float]:
    out: dict[int, float] = {}
    for key, value in (values or {}).items():
        i = input_index(key, f"harmonic.{name}")
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(float(value)):
            raise InvalidInputError(f"harmonic.{name}.{i}", value, "a finite amplitude")
        if float(value) != 0.0:
            out[i] = float(value)
    return out


@dataclass(frozen=True, kw_only=True)
class HarmonicLoads:
    """Amplitudes of everything that drives the steady response at ϖ.

    ``F``, ``Fstar``: amplitudes of Fᵢ and F*ᵢ (keys 1..8); ``P``, ``Q``: distributed
    amplitude laws of ξ; ``points``: point loads.

    Examples
    --------
    >>> loads = HarmonicLoads.of(F={2: 1e-3}, points=(HarmonicPoint(at=0.5, P=0.003),))
    >>> len(loads.points), loads.F
    (1, {2: 0.001})
    """

    F: Mapping[int, float] = field(default_factory=dict)
    Fstar: Mapping[int, float] = field(default_factory=dict)
    P: Law = field(default_factory=lambda: Law.constant(0.0))
    Q: Law = field(default_factory=lambda: Law.constant(0.0))
    points: tuple[HarmonicPoint, ...] = ()

    @classmethod
    def of(
        cls,
        *,
        F: Mapping[object, object] | None = None,
        Fstar: Mapping[object, object] | None = None,
        P: object = 0.0,
        Q: object = 0.0,
        points: tuple[HarmonicPoint, ...] = (),
    ) -> HarmonicLoads:
        return cls(
            F=_amplitudes(F, "F"),
            Fstar=_amplitudes(Fstar, "Fstar"),
            P=as_law(P, field_name="harmonic.P"),
            Q=as_law(Q, field_name="harmonic.Q"),
            points=tuple(points),
        )

    def boundary_amplitudes(self, ends: Ends) -> FloatArray:
        """F̂ᵢ = γᵢ₁ Fᵢ + γᵢ₂ F*ᵢ (Eq. 13), shape (8,); refuses contradictory inputs."""
        ends.check_inputs(dict(self.F), dict(self.Fstar), "harmonic")
        return ends.boundary_inputs(dict(self.F), dict(self.Fstar))

    @property
    def has_distributed(self) -> bool:
        return not (self.P.is_zero and self.Q.is_zero)
