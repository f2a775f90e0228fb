"""SI units: the scaling between a blade in metres, kilograms and seconds and the paper's form.

pretwist solves the dimensionless problem of the paper.  A blade of length L [m] with
flapwise rigidity EI1(x) [N m²], edgewise EI2(x), mass m(x) [kg/m] and structural twist
θ(x) is scaled by its root values::

    ξ = x / L                        B1 = EI1 / EI_ref,  B2 = EI2 / EI_ref,  M = m / m_ref
    EI_ref = EI1(0)  (N m²)          m_ref = m(0)  (kg/m)
    t = τ · t_ref,   t_ref = √(m_ref L⁴ / EI_ref)  (s)

so that a dimensionless frequency Λ is ω = Λ / t_ref rad/s, f = Λ / (2π t_ref) Hz, and
a dimensionless displacement W is w = W · L metres.  Springs, loads and tensions scale
by the powers of L that make them dimensionless (:class:`Scaling`); W (z) is the
flapwise displacement and V (y) the edgewise one, so W goes with EI1 at zero twist.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidInputError

__all__ = ["Scaling"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, kw_only=True)
class Scaling:
    """Reference length L [m], rigidity EI_ref [N m²] and mass per length m_ref [kg/m].

    Examples
    --------
    A steel cantilever, 2 m, EI = 4.2e4 N m², 15.7 kg/m: its first frequency in Hz.

    >>> s = Scaling(length=2.0, rigidity=4.2e4, mass=15.7)
    >>> round(float(s.hertz(1.875104068711961**2)), 6)
    7.235786
    """

    length: float
    rigidity: float
    mass: float

    def __post_init__(self) -> None:
        for name in ("length", "rigidity", "mass"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float) or not (0 < value < math.inf):
                raise InvalidInputError(f"beam.{name}", value, "a positive, finite number (SI units)")

    @property
    def time(self) -> float:
        """t_ref = √(m_ref L⁴ / EI_ref) [s]: one unit of τ."""
        return math.sqrt(self.mass * self.length**4 / self.rigidity)

    def hertz(self, frequency: ArrayLike) -> FloatArray:
        """Dimensionless frequencies Λ in Hz: Λ / (2π t_ref)."""
        return np.asarray(frequency, dtype=float) / (2 * math.pi * self.time)

    def seconds(self, tau: ArrayLike) -> FloatArray:
        return np.asarray(tau, dtype=float) * self.time

    def tau(self, seconds: ArrayLike) -> FloatArray:
        return np.asarray(seconds, dtype=float) / self.time

    def metres(self, displacement: ArrayLike) -> FloatArray:
        return np.asarray(displacement, dtype=float) * self.length

    # --- SI quantities to the paper's dimensionless ones ----------------------------------

    def translational_spring(self, k: float) -> float:
        """β of a spring in N/m: k L³ / EI_ref."""
        return float(k) * self.length**3 / self.rigidity

    def rotational_spring(self, k: float) -> float:
        """β of a spring in N m/rad: k L / EI_ref."""
        return float(k) * self.length / self.rigidity

    def force(self, f: ArrayLike) -> FloatArray:
        """A point force or shear [N]: f L² / EI_ref."""
        return np.asarray(f, dtype=float) * self.length**2 / self.rigidity

    def moment(self, m: ArrayLike) -> FloatArray:
        """An end moment [N m]: m L / EI_ref."""
        return np.asarray(m, dtype=float) * self.length / self.rigidity

    def distributed_load(self, p: ArrayLike) -> FloatArray:
        """A load per length [N/m]: p L³ / EI_ref."""
        return np.asarray(p, dtype=float) * self.length**3 / self.rigidity

    def foundation(self, k: ArrayLike) -> FloatArray:
        """A foundation stiffness per length [N/m²]: k L⁴ / EI_ref."""
        return np.asarray(k, dtype=float) * self.length**4 / self.rigidity

    def to_dict(self) -> dict[str, float]:
        return {"length": self.length, "rigidity": self.rigidity, "mass": self.mass, "time": self.time}
