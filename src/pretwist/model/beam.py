"""The beam: dimensionless rigidities and mass of a pretwisted nonuniform beam.

In the paper's dimensionless variables (ξ = x/L), the section of the beam is
described in the fixed frame by the bending rigidities Byy(ξ), Bzz(ξ) and the
product rigidity Byz(ξ), all divided by E(0)Iyy(0), and by the mass per length
M(ξ) = ρA(ξ)/ρA(0).  The governing equations (3)–(4) are::

    (Byy W'' + Byz V'')'' + M Ẅ = P
    (Bzz V'' + Byz W'')'' + M V̈ = Q

W is the displacement in z and goes with Byy; V is the displacement in y and
goes with Bzz.  A beam can be given either in that fixed frame or by its
principal rigidities B1(ξ), B2(ξ) and pretwist angle θ(ξ), with::

    Byy = B1 cos²θ + B2 sin²θ
    Bzz = B2 cos²θ + B1 sin²θ
    Byz = (B2 − B1) sinθ cosθ

(the convention of the paper's Figs. 2 and 3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError
from ..units import Scaling, require_scaling
from .coupling import CoupledSection
from .laws import Interpolation, Law, as_law
from .rotation import EndMass, Rotation

__all__ = ["Beam", "Section"]

FloatArray = NDArray[np.float64]

#: Points of the dense grid on which admissibility is checked.
_CHECK_POINTS = 2001
#: Dimensionless rigidities and masses must lie within [1/this, this].
_MAX_DIMENSIONLESS = 1e12


class Section(NamedTuple):
    """Section properties at an array of stations; every field has the shape of ξ.

    Examples
    --------
    >>> s = Beam.principal(B1=1.0, B2=4.0, twist="pi/2*xi").section(np.array([0.0, 1.0]))
    >>> np.round(s.Byy, 12), np.round(s.Bzz, 12)
    (array([1., 4.]), array([4., 1.]))
    """

    Byy: FloatArray
    Bzz: FloatArray
    Byz: FloatArray
    M: FloatArray

    @property
    def determinant(self) -> FloatArray:
        """D = Byy Bzz − Byz², positive for an admissible section."""
        return self.Byy * self.Bzz - self.Byz**2


@dataclass(frozen=True, kw_only=True)
class Beam:
    """A pretwisted, nonuniform Euler–Bernoulli beam in dimensionless form.

    Build it with :meth:`fixed_frame` or :meth:`principal`; both validate the
    section on a dense grid of [0, 1] (M > 0, Byy > 0, Bzz > 0, Byy Bzz − Byz² > 0,
    all finite) and raise :class:`~pretwist.errors.InvalidInputError` naming
    the first station where a check fails.  A beam may carry the SI scaling of its laws
    (:meth:`with_scaling`): it then takes rpm, metres, kg and kg m² in :meth:`rotating` and
    :meth:`with_end_mass`, and its modes give Hz (:func:`pretwist.solvers.frequencies.frequencies_hz`).

    Examples
    --------
    >>> beam = Beam.principal(B1="1 - 0.1*xi", B2="100*(1 - 0.1*xi)**3",
    ...                       twist="pi*xi", M="1 - 0.1*xi")
    >>> s = beam.section(np.array([0.0, 0.5]))
    >>> np.round(s.Byy, 6)
    array([ 1.    , 85.7375])
    """

    Byy: Law | None = None
    Bzz: Law | None = None
    Byz: Law | None = None
    B1: Law | None = None
    B2: Law | None = None
    twist: Law | None = None
    M: Law
    #: A distributed spring k(ξ) ≥ 0 in both planes (a Winkler foundation): the operator
    #: gains + k W and + k V, the energy ½∫ k (W² + V²) dξ.  None is k = 0.
    foundation: Law | None = None
    #: An axial tension T(ξ) ≥ 0, in units of E(0)Iyy(0)/L²: the operator gains −(T W')' and
    #: −(T V')', the energy ½∫ T (W'² + V'²) dξ, and the shears become Mw' − T W'.  None is T = 0.
    tension: Law | None = None
    #: The rotation (speed η, hub radius δ, precone βp) the beam turns at: its centrifugal tension
    #: and spin softening enter the operator (:mod:`pretwist.model.rotation`).  None is at rest.
    rotation: Rotation | None = None
    #: Concentrated masses and rotary inertias at the ends (:class:`~pretwist.model.rotation.EndMass`).
    end_masses: tuple[EndMass, ...] = ()
    #: The SI scaling (L, EI_ref, m_ref; :class:`~pretwist.units.Scaling`) the dimensionless laws
    #: were made with, or None (a dimensionless beam).  It never enters the numerics; with it
    #: :meth:`rotating` and :meth:`with_end_mass` take SI keywords and the modes report Hz.  It is
    #: part of the value: beams that differ only in their scaling are not equal.
    scaling: Scaling | None = None
    #: Torsion, extension and the section offsets (:class:`~pretwist.model.coupling.CoupledSection`):
    #: the fields Φ and U join W and V.  None is the paper's beam, in bending only.
    coupled: CoupledSection | None = None

    def __post_init__(self) -> None:
        if self.scaling is not None and not isinstance(self.scaling, Scaling):
            raise InvalidInputError("beam.scaling", self.scaling, "a pretwist.units.Scaling or None")
        if self.coupled is not None:
            if not isinstance(self.coupled, CoupledSection):
                raise InvalidInputError("beam.coupled", self.coupled, "a pretwist CoupledSection or None")
            if self.twist is None:
                raise InvalidInputError(
                    "beam", "fixed-frame rigidities with torsion",
                    "a beam that twists or stretches is given by its principal rigidities B1, B2 and twist "
                    "(the chord, along which its offsets lie, is their axis)",
                )  # fmt: skip
            rotation = self.rotation
            bmodes_offset = self.coupled.bmodes and self.coupled.cg_offset is not None
            if rotation is not None and rotation.precone != 0 and bmodes_offset:
                raise InvalidInputError(
                    "rotation.precone", rotation.precone,
                    "0 for BModes's energy (CoupledSection.bmodes, --bmodes-compat) with an offset centre of "
                    "mass: BModes has no precone in its stiffness and reads a deck's precone as 0 (pretwist's "
                    "own model, bmodes=False, takes the coned blade's offset terms)",
                )  # fmt: skip
        fixed = (self.Byy, self.Bzz, self.Byz)
        principal = (self.B1, self.B2, self.twist)
        if any(v is not None for v in fixed) == any(v is not None for v in principal):
            raise InvalidInputError("beam", "mixed rigidities", "give either Byy, Bzz, Byz or B1, B2, twist, not both")
        if any(v is None for v in fixed) and any(v is None for v in principal):
            raise InvalidInputError("beam", "missing rigidities", "give all of Byy, Bzz, Byz or all of B1, B2, twist")
        self._validate()

    # --- construction ----------------------------------------------------------------------

    @classmethod
    def fixed_frame(
        cls,
        *,
        Byy: object,
        Bzz: object,
        Byz: object = 0.0,
        M: object = 1.0,
        interpolation: Interpolation | str = Interpolation.LINEAR,
        foundation: object = None,
        tension: object = None,
    ) -> Beam:
        """A beam given by its fixed-frame rigidities (Eqs. 3–4).

        ``interpolation`` reads every table law that does not name its own
        (``"linear"``, the default, as the blade codes do, or ``"pchip"``).
        """
        rule = Interpolation.parse(interpolation, field_name="beam.interpolation")
        return cls(
            Byy=as_law(Byy, field_name="beam.Byy", interpolation=rule),
            Bzz=as_law(Bzz, field_name="beam.Bzz", interpolation=rule),
            Byz=as_law(Byz, field_name="beam.Byz", interpolation=rule),
            M=as_law(M, field_name="beam.M", interpolation=rule),
            foundation=_optional_law(foundation, "beam.foundation", rule),
            tension=_optional_law(tension, "beam.tension", rule),
        )

    @classmethod
    def principal(
        cls,
        *,
        B1: object,
        B2: object,
        twist: object = 0.0,
        M: object = 1.0,
        interpolation: Interpolation | str = Interpolation.LINEAR,
        foundation: object = None,
        tension: object = None,
    ) -> Beam:
        """A beam given by principal rigidities B1, B2 and the pretwist angle θ (radians).

        ``interpolation`` reads every table law that does not name its own.
        """
        rule = Interpolation.parse(interpolation, field_name="beam.interpolation")
        return cls(
            B1=as_law(B1, field_name="beam.B1", interpolation=rule),
            B2=as_law(B2, field_name="beam.B2", interpolation=rule),
            twist=as_law(twist, field_name="beam.twist", interpolation=rule),
            M=as_law(M, field_name="beam.M", interpolation=rule),
            foundation=_optional_law(foundation, "beam.foundation", rule),
            tension=_optional_law(tension, "beam.tension", rule),
        )

    @classmethod
    def uniform(cls, *, rigidity: float = 1.0, mass: float = 1.0) -> Beam:
        """An untwisted uniform beam with equal rigidity in both planes."""
        return cls.fixed_frame(Byy=rigidity, Bzz=rigidity, Byz=0.0, M=mass)

    def with_twist(self, twist: object) -> Beam:
        """The same principal section with another pretwist law (principal beams only)."""
        if self.twist is None:
            raise InvalidInputError("beam.twist", None, "with_twist needs a beam given by B1, B2, twist")
        return replace(self, twist=as_law(twist, field_name="beam.twist"))

    def with_mass(self, M: object) -> Beam:
        return replace(self, M=as_law(M, field_name="beam.M"))

    def with_foundation(self, k: object) -> Beam:
        """The same beam on a Winkler foundation of stiffness k(ξ) ≥ 0 (both planes)."""
        return replace(self, foundation=as_law(k, field_name="beam.foundation"))

    def with_tension(self, T: object) -> Beam:
        """The same beam under an axial tension T(ξ) ≥ 0 (units of E(0)Iyy(0)/L²)."""
        return replace(self, tension=as_law(T, field_name="beam.tension"))

    def with_coupling(self, section: CoupledSection | None) -> Beam:
        """The same beam with the torsion, extension and offsets of ``section`` (None: bending only)."""
        return replace(self, coupled=section)

    @property
    def is_coupled(self) -> bool:
        """Whether the beam twists (and stretches, with an axial rigidity): fields Φ (and U) besides W, V."""
        return self.coupled is not None

    @property
    def has_tension(self) -> bool:
        return (self.tension is not None and not self.tension.is_zero) or self.is_rotating

    def with_scaling(self, scaling: Scaling | None) -> Beam:
        """The same beam carrying the SI ``scaling`` of its laws (None: dimensionless again).

        The numerics do not change; the beam then takes SI keywords (``rotating(rpm=...,
        hub_radius_m=...)``, ``with_end_mass(mass_kg=..., inertia_kg_m2=...)``) and its modes
        give Hz.

        >>> from pretwist.units import Scaling
        >>> beam = Beam.uniform().with_scaling(Scaling(length=33.0, rigidity=4.2e9, mass=310.0))
        >>> round(beam.rotating(rpm=12.1).rotation.speed, 6), beam.with_scaling(None) == Beam.uniform()
        (0.374885, True)
        """
        return replace(self, scaling=scaling)

    def rotating(
        self,
        speed: float | None = None,
        *,
        hub_radius: float | None = None,
        precone: float | None = None,
        rpm: float | None = None,
        hub_radius_m: float | None = None,
        precone_deg: float | None = None,
    ) -> Beam:
        """The same beam turning at η = ``speed`` with hub radius δ and precone βp (radians).

        Each quantity is given once, dimensionless or in SI: the speed as ``speed`` (η) or
        ``rpm`` (η = 2π rpm/60 · t_ref, :meth:`Scaling.eta <pretwist.units.Scaling.eta>`), the
        hub radius as ``hub_radius`` (δ = R/L) or ``hub_radius_m`` (R in metres), the precone
        as ``precone`` (radians) or ``precone_deg`` (degrees).  ``rpm`` and ``hub_radius_m``
        need a beam that carries its scaling (:meth:`with_scaling`); ``precone_deg`` does not.
        Both spellings of one quantity, or an SI keyword on a dimensionless beam, raise
        :class:`~pretwist.errors.InvalidInputError`.

        >>> from pretwist.units import Scaling
        >>> beam = Beam.uniform().with_scaling(Scaling(length=33.0, rigidity=4.2e9, mass=310.0))
        >>> r = beam.rotating(rpm=12.1, hub_radius_m=1.5, precone_deg=-2.5).rotation
        >>> round(r.speed, 6), round(r.hub_radius, 6), round(r.precone, 6)
        (0.374885, 0.045455, -0.043633)
        """
        _not_both("rotation", ("speed", speed), ("rpm", rpm), "the speed as speed (eta) or rpm, not both")
        _not_both("rotation", ("hub_radius", hub_radius), ("hub_radius_m", hub_radius_m),
                  "the hub radius as hub_radius (R/L) or hub_radius_m (metres), not both")  # fmt: skip
        _not_both("rotation", ("precone", precone), ("precone_deg", precone_deg),
                  "the precone as precone (radians) or precone_deg (degrees), not both")  # fmt: skip
        if rpm is not None:
            scaling = require_scaling(self.scaling, "rotation.rpm", rpm, "or give speed = eta = rpm*2*pi/60*t_ref")
            speed = scaling.eta(_si_number("rotation.rpm", rpm, "a rotor speed in rpm"))
        if speed is None:
            raise InvalidInputError("rotation.speed", None, "give the speed: speed (eta) or rpm (an SI beam)")
        if hub_radius_m is not None:
            scaling = require_scaling(self.scaling, "rotation.hub_radius_m", hub_radius_m, "or give hub_radius = R/L")
            hub_radius = scaling.hub_radius(_si_number("rotation.hub_radius_m", hub_radius_m, "a hub radius in metres"))
        if precone_deg is not None:
            degrees = _si_number("rotation.precone_deg", precone_deg, "a precone angle in degrees", low=-90.0)
            if degrees > 90.0:
                raise InvalidInputError("rotation.precone_deg", precone_deg, "a precone angle in degrees, in [-90, 90]")
            precone = math.radians(degrees)
        hub, cone = 0.0 if hub_radius is None else hub_radius, 0.0 if precone is None else precone
        return replace(self, rotation=Rotation(speed=speed, hub_radius=hub, precone=cone))

    def with_end_mass(
        self,
        at: float | str,
        mass: float | None = None,
        *,
        inertia: float | None = None,
        inertia_W: float | None = None,
        inertia_V: float | None = None,
        mass_kg: float | None = None,
        inertia_kg_m2: float | None = None,
        inertia_W_kg_m2: float | None = None,
        inertia_V_kg_m2: float | None = None,
        inertia_torsion: float | None = None,
        inertia_torsion_kg_m2: float | None = None,
        offset: tuple[float, float, float] | None = None,
        offset_m: tuple[float, float, float] | None = None,
        products: tuple[float, float, float] | None = None,
        products_kg_m2: tuple[float, float, float] | None = None,
    ) -> Beam:
        """The same beam with a concentrated mass μ and rotary inertia j (both planes, or each) at ``at``.

        ``at`` is the end: 0 or ``"root"``, 1 or ``"tip"``.  Each quantity is given once,
        dimensionless or in SI: the mass as ``mass`` (μ) or ``mass_kg`` (μ = m/(m_ref L),
        :meth:`Scaling.end_mass <pretwist.units.Scaling.end_mass>`), the rotary inertia of both
        planes as ``inertia`` (j) or ``inertia_kg_m2`` (j = J/(m_ref L³),
        :meth:`Scaling.end_inertia <pretwist.units.Scaling.end_inertia>`), and that of one plane
        (about the axis of W' or of V'; it overrides the both-planes value there) as
        ``inertia_W``/``inertia_V`` or ``inertia_W_kg_m2``/``inertia_V_kg_m2``.  The SI keywords
        need a beam that carries its scaling (:meth:`with_scaling`).  Missing quantities are 0.
        A rigid body also takes its rotary inertia about the beam's axis (``inertia_torsion``, a
        coupled beam's twist), the offset of its centre of mass from the end of the axis along
        the span, V and W (``offset`` over L, or ``offset_m``) and its products of inertia
        (``products`` = (J_xy, J_yz, J_zx) over m_ref L³, or ``products_kg_m2``); with an offset
        the inertias are about the centre of mass (:class:`~pretwist.model.rotation.EndMass`).

        >>> from pretwist.units import Scaling
        >>> beam = Beam.uniform().with_scaling(Scaling(length=2.0, rigidity=4.2e4, mass=15.7))
        >>> body = beam.with_end_mass("tip", mass_kg=31.4, inertia_kg_m2=12.56, offset_m=(0.5, 0.0, 0.1)).end_masses[0]
        >>> body.mass, body.inertia_W, body.inertia_V, body.offset  # m/(m_ref L), J/(m_ref L^3), r/L
        (1.0, 0.1, 0.1, (0.25, 0.0, 0.05))
        """
        if isinstance(at, str):
            if at not in _ENDS:
                raise InvalidInputError("ends.mass.at", at, "an end: 0 or 'root', 1 or 'tip'")
            at = _ENDS[at]
        given = {"mass": (mass, mass_kg), "inertia": (inertia, inertia_kg_m2),
                 "inertia_W": (inertia_W, inertia_W_kg_m2), "inertia_V": (inertia_V, inertia_V_kg_m2),
                 "inertia_torsion": (inertia_torsion, inertia_torsion_kg_m2)}  # fmt: skip
        value = {name: _end_quantity(self.scaling, name, *pair) for name, pair in given.items()}
        both = value["inertia"]
        _not_both("ends.mass", ("offset", offset), ("offset_m", offset_m), "offset (over L) or offset_m (SI), not both")
        _not_both("ends.mass", ("products", products), ("products_kg_m2", products_kg_m2),
                  "products (dimensionless) or products_kg_m2 (SI), not both")  # fmt: skip
        if offset_m is not None:
            length = require_scaling(self.scaling, "ends.mass.offset_m", offset_m, "or give offset = r/L").length
            offset = (offset_m[0] / length, offset_m[1] / length, offset_m[2] / length)
        if products_kg_m2 is not None:
            have = require_scaling(self.scaling, "ends.mass.products_kg_m2", products_kg_m2, "or give products")
            products = (have.end_inertia(products_kg_m2[0]), have.end_inertia(products_kg_m2[1]),
                        have.end_inertia(products_kg_m2[2]))  # fmt: skip
        extra = EndMass(
            at=at, mass=0.0 if value["mass"] is None else value["mass"],
            inertia_W=_first_given(value["inertia_W"], both), inertia_V=_first_given(value["inertia_V"], both),
            inertia_torsion=_first_given(value["inertia_torsion"], None),
            offset=(0.0, 0.0, 0.0) if offset is None else offset,
            products=(0.0, 0.0, 0.0) if products is None else products,
        )  # fmt: skip
        return replace(self, end_masses=(*self.end_masses, extra))

    @property
    def has_end_masses(self) -> bool:
        return any(m.mass or m.inertia_W or m.inertia_V for m in self.end_masses)

    def end_mass_matrix(self) -> FloatArray:
        """The end masses on the boundary quantities i = 1..8 (W'(0), W(0), ..., V(1)); (8,)."""
        out = np.zeros(8)
        for m in self.end_masses:
            for i, value in m.quantities():
                out[i - 1] += value
        return out

    @property
    def is_rotating(self) -> bool:
        return self.rotation is not None and not self.rotation.is_zero

    def tension_force(self, xi: ArrayLike) -> FloatArray:
        """T(ξ) at the stations ``xi`` (zeros without a tension)."""
        x = np.asarray(xi, dtype=float)
        return np.zeros_like(x) if self.tension is None else self.tension(x)

    @property
    def has_foundation(self) -> bool:
        return self.foundation is not None and not self.foundation.is_zero

    def foundation_stiffness(self, xi: ArrayLike) -> FloatArray:
        """k(ξ) at the stations ``xi`` (zeros without a foundation)."""
        x = np.asarray(xi, dtype=float)
        return np.zeros_like(x) if self.foundation is None else self.foundation(x)

    # --- evaluation ------------------------------------------------------------------------

    def section(self, xi: ArrayLike) -> Section:
        """Byy, Bzz, Byz and M at the stations ``xi`` (any shape)."""
        x = np.asarray(xi, dtype=float)
        if self.B1 is not None and self.B2 is not None and self.twist is not None:
            b1, b2, theta = self.B1(x), self.B2(x), self.twist(x)
            c, s = np.cos(theta), np.sin(theta)
            byy = b1 * c**2 + b2 * s**2
            bzz = b2 * c**2 + b1 * s**2
            byz = (b2 - b1) * s * c
        else:
            assert self.Byy is not None and self.Bzz is not None and self.Byz is not None
            byy, bzz, byz = self.Byy(x), self.Bzz(x), self.Byz(x)
        return Section(byy, bzz, byz, self.M(x))

    def compliance(self, xi: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The inverse rigidity matrix [[Czz, Cyz], [Cyz, Cyy]] = B⁻¹ of Eq. (A9).

        Returns ``(Bzz/D, −Byz/D, Byy/D)`` with D = Byy Bzz − Byz², so that
        W'' = (Bzz Mw − Byz Mv)/D and V'' = (Byy Mv − Byz Mw)/D.  A principal
        beam's compliance is formed as R diag(1/B1, 1/B2) Rᵀ instead, which is
        exact to rounding however large B2/B1 is (D loses log₁₀(B2/B1) digits).
        """
        x = np.asarray(xi, dtype=float)
        if self.B1 is not None and self.B2 is not None and self.twist is not None:
            # B⁻¹ = R diag(1/B1, 1/B2) Rᵀ: no determinant, so no cancellation when B2 ≫ B1
            f1, f2, theta = 1.0 / self.B1(x), 1.0 / self.B2(x), self.twist(x)
            c, s = np.cos(theta), np.sin(theta)
            return f1 * c**2 + f2 * s**2, (f2 - f1) * s * c, f1 * s**2 + f2 * c**2
        sec = self.section(x)
        d = sec.determinant
        return sec.Bzz / d, -sec.Byz / d, sec.Byy / d

    @cached_property
    def breakpoints(self) -> tuple[float, ...]:
        """Interior points where some law is only piecewise smooth (table stations)."""
        laws = (self.Byy, self.Bzz, self.Byz, self.B1, self.B2, self.twist, self.M, self.foundation, self.tension)
        points = {p for law in laws if law is not None for p in law.breakpoints}
        if self.coupled is not None:
            points |= set(self.coupled.breakpoints)
        return tuple(sorted(points))

    @cached_property
    def coefficient_panels(self) -> tuple[float, ...]:
        """Edges of panels of [0, 1] on which the compliances B⁻¹ and M are resolved by
        Chebyshev series at 33 points to about 1e-13 (adaptive fit), breakpoints included.

        Solvers that discretise the state equation by collocation (the transfer
        and direct harmonic methods) cut their sub-elements at least this fine.
        """
        from ._chebyshev import fit

        def coefficients(x: FloatArray) -> FloatArray:
            return np.stack([*self.compliance(x), self.M(x), self.foundation_stiffness(x), self.tension_force(x)])

        series = fit(coefficients, breakpoints=self.breakpoints, tolerance=1e-13, max_points=33, max_panels=4096)
        return tuple(float(e) for e in series.edges)

    @cached_property
    def rigidity_bounds(self) -> tuple[float, float, float, float]:
        """(min eigenvalue of B, max eigenvalue of B, min M, max M) over the check grid."""
        s = self.section(self._check_grid())
        mean = 0.5 * (s.Byy + s.Bzz)
        radius = np.sqrt(0.25 * (s.Byy - s.Bzz) ** 2 + s.Byz**2)
        return (
            float(np.min(mean - radius)),
            float(np.max(mean + radius)),
            float(np.min(s.M)),
            float(np.max(s.M)),
        )

    # --- validation ------------------------------------------------------------------------

    def _check_grid(self) -> FloatArray:
        grid = np.linspace(0.0, 1.0, _CHECK_POINTS)
        extra = np.array(self.breakpoints, dtype=float)
        return np.unique(np.concatenate([grid, extra]))

    def _validate(self) -> None:
        x = self._check_grid()
        given = {
            name: law
            for name, law in (
                ("Byy", self.Byy),
                ("Bzz", self.Bzz),
                ("Byz", self.Byz),
                ("B1", self.B1),
                ("B2", self.B2),
                ("twist", self.twist),
                ("M", self.M),
                ("foundation", self.foundation),
                ("tension", self.tension),
            )
            if law is not None
        }
        for name, law in given.items():  # a table names the station: index and ξ
            stations, table = np.array(law.stations), np.array(law.values)
            positive = name in ("M", "Byy", "Bzz", "B1", "B2")
            bad = ~np.isfinite(table) | ((table <= 0) if positive else False)
            if stations.size and np.any(bad):
                i = int(np.argmax(bad))
                raise InvalidInputError(
                    f"beam.{name} (table)",
                    f"{table[i]:.6g} at station {i + 1} of {stations.size} (xi = {stations[i]:.6g})",
                    f"{name} must be {'positive and ' if positive else ''}finite at every station",
                )
        values = {name: law(x) for name, law in given.items()}
        for name, v in values.items():
            bad = ~np.isfinite(v)
            if np.any(bad):
                i = int(np.argmax(bad))
                raise InvalidInputError(
                    f"beam.{name}", f"{v[i]} at {_where(bad, x)}", "must be finite everywhere on [0, 1]"
                )
        for name in ("M", "Byy", "Bzz", "B1", "B2"):
            if name in values and np.any(values[name] <= 0):
                i = int(np.argmax(values[name] <= 0))
                raise InvalidInputError(
                    f"beam.{name}",
                    f"{values[name][i]:.6g} at {_where(values[name] <= 0, x)}",
                    f"{name} must be positive everywhere on [0, 1]",
                )
        for name, allowed in (("foundation", "a foundation stiffness"), ("tension", "an axial tension")):
            if name in values and np.any(values[name] < 0):
                bad = values[name] < 0
                i = int(np.argmax(bad))
                raise InvalidInputError(
                    f"beam.{name}", f"{values[name][i]:.6g} at {_where(bad, x)}", f"{allowed} >= 0 on [0, 1]"
                )
            if name in values and np.any(values[name] > _MAX_DIMENSIONLESS):
                bad = values[name] > _MAX_DIMENSIONLESS
                i = int(np.argmax(bad))
                raise InvalidInputError(
                    f"beam.{name}", f"{values[name][i]:.6g} at {_where(bad, x)}", f"{allowed} <= {_MAX_DIMENSIONLESS:g}"
                )
        for name in ("M", "Byy", "Bzz", "B1", "B2", "Byz"):
            if name in values:
                size = np.abs(values[name])
                big = size > _MAX_DIMENSIONLESS
                if np.any(big) or (name != "Byz" and np.any(size < 1.0 / _MAX_DIMENSIONLESS)):
                    bad = big | ((size < 1.0 / _MAX_DIMENSIONLESS) if name != "Byz" else False)
                    i = int(np.argmax(bad))
                    raise InvalidInputError(
                        f"beam.{name}",
                        f"{values[name][i]:.6g} at {_where(bad, x)}",
                        f"a dimensionless {name} between {1 / _MAX_DIMENSIONLESS:g} and {_MAX_DIMENSIONLESS:g} "
                        "(the laws are divided by the root's rigidity and mass; products of larger values "
                        "overflow double precision)",
                    )
        if "Byz" in values:
            det = values["Byy"] * values["Bzz"] - values["Byz"] ** 2
            bad = det <= 1e-14 * values["Byy"] * values["Bzz"]
            if np.any(bad):
                i = int(np.argmax(bad))
                raise InvalidInputError(
                    "beam.Byz",
                    f"{values['Byz'][i]:.6g} at {_where(bad, x)} (Byy*Bzz - Byz**2 = {det[i]:.6g})",
                    "the rigidity matrix must be positive definite: Byy*Bzz - Byz**2 > 0 on [0, 1]",
                )


#: The names of the ends that :meth:`Beam.with_end_mass` takes besides 0 and 1.
_ENDS = {"root": 0.0, "tip": 1.0}


def _not_both(where: str, first: tuple[str, object], second: tuple[str, object], allowed: str) -> None:
    """Refuse one quantity given in both spellings (dimensionless and SI), naming the second."""
    if first[1] is not None and second[1] is not None:
        raise InvalidInputError(f"{where}.{second[0]}", second[1], f"{allowed} (also given: {first[0]} = {first[1]!r})")


def _si_number(field: str, value: object, what: str, low: float = 0.0) -> float:
    """An SI keyword's value as a float: a finite real number >= ``low`` (not a bool)."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | float | np.integer | np.floating):
        raise InvalidInputError(field, value, f"{what}: a finite number >= {low:g}")
    if not (low <= float(value) < math.inf):
        raise InvalidInputError(field, value, f"{what}: a finite number >= {low:g}")
    return float(value)


def _end_quantity(scaling: Scaling | None, name: str, dimensionless: float | None, si: float | None) -> float | None:
    """One quantity of an end mass (``name``: mass, inertia, inertia_W or inertia_V) from its
    dimensionless or its SI keyword (mass_kg, inertia_kg_m2, ...), None when neither is given."""
    si_name = "mass_kg" if name == "mass" else f"{name}_kg_m2"
    _not_both("ends.mass", (name, dimensionless), (si_name, si), f"{name} (dimensionless) or {si_name} (SI), not both")
    if si is None:
        return dimensionless
    field = f"ends.mass.{si_name}"
    by_hand = "m/(m_ref*L)" if name == "mass" else "J/(m_ref*L**3)"
    have = require_scaling(scaling, field, si, f"or give {name} = {by_hand}")
    if name == "mass":
        return have.end_mass(_si_number(field, si, "an end mass in kg"))
    return have.end_inertia(_si_number(field, si, "a rotary inertia in kg m^2"))


def _first_given(value: float | None, default: float | None) -> float:
    return value if value is not None else (0.0 if default is None else default)


def _optional_law(value: object, field_name: str, rule: Interpolation) -> Law | None:
    """An optional law of a constructor (None stays None: no foundation, no tension)."""
    return None if value is None else as_law(value, field_name=field_name, interpolation=rule)


def _where(bad: NDArray[np.bool_], x: FloatArray) -> str:
    """'xi = a' for one failing station, 'xi in [a, b]' for the first run of them."""
    first = int(np.argmax(bad))
    last = first
    while last + 1 < bad.size and bad[last + 1]:
        last += 1
    if last == first:
        return f"xi = {x[first]:.6g}"
    return f"xi in [{x[first]:.6g}, {x[last]:.6g}]"
