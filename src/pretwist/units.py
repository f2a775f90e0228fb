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

The operating condition and the end masses scale the same way (:mod:`pretwist.model.rotation`)::

    η = Ω t_ref,  Ω = 2π rpm / 60 rad/s      δ = R / L  (hub radius R [m])
    μ = m / (m_ref L)  (end mass m [kg])     j = J / (m_ref L³)  (rotary inertia J [kg m²])

A :class:`~pretwist.model.beam.Beam` can carry its scaling (``beam.with_scaling(scaling)``): it then
takes these quantities in SI (``beam.rotating(rpm=...)``, ``beam.with_end_mass(mass_kg=...)``).
The scaling does not enter the numerics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidInputError

__all__ = ["Scaling", "require_scaling", "rpm_to_hertz", "rpm_to_rad_per_s"]

FloatArray = NDArray[np.float64]

#: The lengths a scaling takes [m]: the scales use L up to L⁴, which must stay a finite, non-zero
#: float (``1e300**4`` raises OverflowError).
LENGTH_RANGE = (1e-75, 1e75)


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
        low, high = LENGTH_RANGE
        if not low <= self.length <= high:
            raise InvalidInputError(
                "beam.length", self.length, f"a length from {low:g} to {high:g} m (its fourth power must stay finite)"
            )
        if not 0 < self.mass * self.length**4 / self.rigidity < math.inf:
            raise InvalidInputError(
                "beam.mass", self.mass,
                f"a mass per length for which the time scale sqrt(m L^4 / EI) is finite and not zero "
                f"(with L = {self.length:g} m and EI = {self.rigidity:g} N m^2)",
            )  # fmt: skip

    @property
    def time(self) -> float:
        """t_ref = √(m_ref L⁴ / EI_ref) [s]: one unit of τ."""
        return math.sqrt(self.mass * self.length**4 / self.rigidity)

    def hertz(self, frequency: ArrayLike) -> FloatArray:
        """Dimensionless frequencies Λ in Hz: Λ / (2π t_ref)."""
        return np.asarray(frequency, dtype=np.float64) / (2 * math.pi * self.time)

    def frequency(self, hertz: ArrayLike) -> FloatArray:
        """Frequencies in Hz as dimensionless Λ (or ϖ): 2π f t_ref, the inverse of :meth:`hertz`.

        >>> s = Scaling(length=2.0, rigidity=4.2e4, mass=15.7)
        >>> bool(np.isclose(s.hertz(s.frequency(3.5)), 3.5))
        True
        """
        return np.asarray(hertz, dtype=np.float64) * (2 * math.pi * self.time)

    def omega(self, rad_per_s: ArrayLike) -> FloatArray:
        """Angular frequencies or rotor speeds in rad/s as dimensionless ones: ω t_ref."""
        return np.asarray(rad_per_s, dtype=np.float64) * self.time

    def station(self, metres: ArrayLike) -> FloatArray:
        """Stations along the span in metres as ξ = x / L."""
        return np.asarray(metres, dtype=np.float64) / self.length

    def displacement(self, metres: ArrayLike) -> FloatArray:
        """Displacements in metres as dimensionless ones: W / L (the inverse of :meth:`metres`)."""
        return np.asarray(metres, dtype=np.float64) / self.length

    def velocity(self, metres_per_second: ArrayLike) -> FloatArray:
        """Velocities in m/s as dimensionless ones: v t_ref / L."""
        return np.asarray(metres_per_second, dtype=np.float64) * self.time / self.length

    def rigidity_ratio(self, newton_metres2: ArrayLike) -> FloatArray:
        """Bending rigidities EI [N m²] over the reference EI_ref."""
        return np.asarray(newton_metres2, dtype=np.float64) / self.rigidity

    def mass_ratio(self, kg_per_metre: ArrayLike) -> FloatArray:
        """Masses per length [kg/m] over the reference m_ref."""
        return np.asarray(kg_per_metre, dtype=np.float64) / self.mass

    def seconds(self, tau: ArrayLike) -> FloatArray:
        return np.asarray(tau, dtype=np.float64) * self.time

    def tau(self, seconds: ArrayLike) -> FloatArray:
        return np.asarray(seconds, dtype=np.float64) / self.time

    def metres(self, displacement: ArrayLike) -> FloatArray:
        return np.asarray(displacement, dtype=np.float64) * self.length

    # --- SI quantities to the paper's dimensionless ones ----------------------------------

    def translational_spring(self, k: float) -> float:
        """β of a spring in N/m: k L³ / EI_ref."""
        return float(k) * self.length**3 / self.rigidity

    def rotational_spring(self, k: float) -> float:
        """β of a spring in N m/rad: k L / EI_ref."""
        return float(k) * self.length / self.rigidity

    def force(self, f: ArrayLike) -> FloatArray:
        """A point force or shear [N]: f L² / EI_ref."""
        return np.asarray(f, dtype=np.float64) * self.length**2 / self.rigidity

    def moment(self, m: ArrayLike) -> FloatArray:
        """An end moment [N m]: m L / EI_ref."""
        return np.asarray(m, dtype=np.float64) * self.length / self.rigidity

    def distributed_load(self, p: ArrayLike) -> FloatArray:
        """A load per length [N/m]: p L³ / EI_ref."""
        return np.asarray(p, dtype=np.float64) * self.length**3 / self.rigidity

    def foundation(self, k: ArrayLike) -> FloatArray:
        """A foundation stiffness per length [N/m²]: k L⁴ / EI_ref."""
        return np.asarray(k, dtype=np.float64) * self.length**4 / self.rigidity

    # --- the operating condition and end masses ---------------------------------------------

    def eta(self, rpm: float) -> float:
        """η of a rotor speed in rpm: η = Ω t_ref with Ω = 2π rpm / 60 [rad/s].

        Time is τ = t / t_ref, so a speed of Ω rad/s turns Ω t_ref radians per unit of τ:
        η = Ω √(m_ref L⁴ / EI_ref), the speed of :class:`~pretwist.model.rotation.Rotation`.

        >>> round(Scaling(length=61.5, rigidity=1.811e10, mass=678.935).eta(12.1), 6)
        0.927938
        """
        return float(rpm_to_rad_per_s(rpm)) * self.time

    def hub_radius(self, metres: float) -> float:
        """δ of a hub radius R [m]: δ = R / L (lengths scale by L, ξ = x / L)."""
        return float(metres) / self.length

    def end_mass(self, kg: float) -> float:
        """μ of a concentrated end mass m [kg]: μ = m / (m_ref L).

        The end's shear balances the mass's inertia force, EI w''' = m ẅ at the end (the
        boundary equations of :class:`~pretwist.model.rotation.EndMass`).  With x = L ξ, w = L W,
        t = t_ref τ and EI = EI_ref B this is (EI_ref / L²) B W''' = (m L / t_ref²) Ẅ, so
        B W''' = μ Ẅ with μ = m L³ / (EI_ref t_ref²) = m / (m_ref L): the mass over the
        reference mass of the beam, m_ref L.

        >>> Scaling(length=2.0, rigidity=4.2e4, mass=15.7).end_mass(31.4)
        1.0
        """
        return float(kg) / (self.mass * self.length)

    def end_inertia(self, kg_m2: float) -> float:
        """j of a rotary inertia J [kg m²] at an end: j = J / (m_ref L³).

        The end's moment balances the rotary inertia, EI w'' = J ẅ' (the slope w' = W' is
        dimensionless), i.e. (EI_ref / L) B W'' = (J / t_ref²) Ẅ', so B W'' = j Ẅ' with
        j = J L / (EI_ref t_ref²) = J / (m_ref L³).

        >>> Scaling(length=2.0, rigidity=4.2e4, mass=15.7).end_inertia(125.6)
        1.0
        """
        return float(kg_m2) / (self.mass * self.length**3)

    def to_dict(self) -> dict[str, float]:
        return {"length": self.length, "rigidity": self.rigidity, "mass": self.mass, "time": self.time}


def require_scaling(
    scaling: Scaling | None, field: str, value: object, instead: str = "or give the dimensionless quantity"
) -> Scaling:
    """``scaling`` itself, or :class:`~pretwist.errors.InvalidInputError` when it is None.

    Parameters
    ----------
    scaling
        The scaling a beam carries (``beam.scaling``), None for a dimensionless beam.
    field
        The SI keyword or quantity that needs it, named in the error (``"rotation.rpm"``).
    value
        The value given for it, shown in the error.
    instead
        What the error suggests besides attaching a scaling.

    Returns
    -------
    Scaling
        ``scaling``, when it is not None.

    Examples
    --------
    >>> try:
    ...     require_scaling(None, "rotation.rpm", 12.1)
    ... except InvalidInputError as exc:
    ...     print(exc.field, exc.value)
    rotation.rpm 12.1
    """
    if scaling is None:
        raise InvalidInputError(
            field, value, "SI units need a beam that carries its SI scaling, "
            f"beam.with_scaling(Scaling(length=L, rigidity=EI_ref, mass=m_ref)); {instead}",
        )  # fmt: skip
    return scaling


def rpm_to_hertz(rpm: ArrayLike) -> FloatArray:
    """A rotor speed in rpm as a frequency in Hz (revolutions per second; the 1P line).

    Parameters
    ----------
    rpm
        Rotor speeds [rpm].

    Returns
    -------
    FloatArray
        rpm / 60 [Hz].

    Examples
    --------
    >>> float(rpm_to_hertz(12.1))
    0.20166666666666666
    """
    return np.asarray(rpm, dtype=np.float64) / 60.0


def rpm_to_rad_per_s(rpm: ArrayLike) -> FloatArray:
    """A rotor speed in rpm as Ω in rad/s: 2π rpm / 60.

    Parameters
    ----------
    rpm
        Rotor speeds [rpm].

    Returns
    -------
    FloatArray
        Ω [rad/s].

    Examples
    --------
    >>> round(float(rpm_to_rad_per_s(60.0)), 10)
    6.2831853072
    """
    return np.asarray(rpm, dtype=np.float64) * (2 * math.pi / 60.0)
