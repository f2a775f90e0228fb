"""Torsion, extension and the section offsets that couple them with bending.

A blade's section twists and stretches as well as bending, and its centre of mass and tension
centre lie off the elastic axis, along the chord.  :class:`CoupledSection` holds those laws, in
the beam's dimensionless units (L, EI_ref = E(0)Iyy(0), m_ref = ρA(0); ξ = x/L):

* the torsional rigidity G(ξ) = GJ/EI_ref and, optionally, the axial rigidity
  A(ξ) = EA L²/EI_ref (without it the beam is inextensible and has no axial field);
* the section's mass moments of inertia per length about its flap and edge axes,
  I_f(ξ) and I_e(ξ) over m_ref L², at the inertial twist θᵢ(ξ) (the structural twist θ when not
  given); their sum is the polar inertia J about the elastic axis;
* the chordwise offsets from the elastic (shear-centre) axis of the centre of mass, e_g(ξ), and
  of the tension centre, e_t(ξ), over L.

The fields are the motions of the elastic axis: flap W (z), lag V (y), the twist Φ about it and,
with A, the axial U.  The chord runs along (cos θ, sin θ) in (y, z), the principal axes of
:meth:`Beam.principal <pretwist.model.beam.Beam.principal>`, so the centre of mass sits at
e_g (cos θ, sin θ) and its velocity is (V̇ − e_g sin θ Φ̇, Ẇ + e_g cos θ Φ̇).  The energies
(docs/theory_coupled.md derives them; :func:`pretwist.model.operator.stiffness_terms` and
:func:`~pretwist.model.operator.mass_terms` write them once for every solver)::

    2T = ∫ M (U̇² + V̇² + Ẇ²) + 2 M e_g (cos θ Ẇ − sin θ V̇) Φ̇ + J Φ̇² dξ
    2U = ∫ (bending) + G Φ'² + A (U' − e_t (cos θ V'' + sin θ W''))² dξ + (rotation's terms)

The bending rigidities are about the tension centre, so the full square of the axial strain
at the elastic axis enters; rotating, the propeller moment η² cos²βp (I_e − I_f) cos 2θᵢ Φ², the
centrifugal terms of the offset centre of mass and the axial spin softening join them
(:class:`~pretwist.model.operator.CoupledCoefficients`), and on a coned blade (precone βp ≠ 0)
the further terms of its centrifugal potential: the offset centre of mass's with U, W and Φ²,
the section's second moments against the slopes, and the cross term of −η² M (U cos βp − W sin βp)²
(docs/theory_coupled.md, section 0, derives them).

Examples
--------
>>> section = CoupledSection.of(torsion=0.3, flap_inertia=1e-4, edge_inertia=4e-4, cg_offset="0.01*xi")
>>> round(float(section.polar_inertia(np.array([0.5]))[0]), 6), section.has_axial
(0.0005, False)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError
from .laws import Interpolation, Law, as_law

__all__ = ["CoupledSection", "require_bending_only"]

FloatArray = NDArray[np.float64]

_CHECK_POINTS = 2001
#: An offset may not exceed the span (|e| ≤ 1 in units of L): anything larger is a unit mistake.
MAX_OFFSET = 1.0


@dataclass(frozen=True, kw_only=True)
class CoupledSection:
    """The torsion, extension, mass inertia and offsets of a beam's sections (see the module).

    Attributes
    ----------
    torsion
        G(ξ) = GJ/EI_ref > 0.
    flap_inertia, edge_inertia
        I_f(ξ), I_e(ξ) ≥ 0 over m_ref L², with I_f + I_e > 0.
    axial
        A(ξ) = EA L²/EI_ref > 0, or None (inextensible: no axial field).
    inertial_twist
        θᵢ(ξ) of the inertia's principal axes, or None (the structural twist).
    cg_offset, tension_offset
        e_g(ξ), e_t(ξ): the chordwise offsets of the centre of mass and the tension centre
        from the elastic axis, over L.

    Examples
    --------
    >>> s = CoupledSection.of(torsion=0.3, flap_inertia=1e-4, edge_inertia=4e-4, axial=2e4)
    >>> s.has_axial, sorted(s.laws)
    (True, ['axial', 'edge_inertia', 'flap_inertia', 'torsion'])
    >>> CoupledSection.of(torsion=-1.0, flap_inertia=1e-4, edge_inertia=4e-4)
    Traceback (most recent call last):
    ...
    pretwist.errors.InvalidInputError: beam.torsion = '-1 at xi = 0': positive and finite
    """

    torsion: Law
    flap_inertia: Law
    edge_inertia: Law
    axial: Law | None = None
    inertial_twist: Law | None = None
    cg_offset: Law | None = None
    tension_offset: Law | None = None
    #: BModes v3.00's energy instead of pretwist's (``--bmodes-compat``): no A e_t² κ² (its
    #: rigidities act about the elastic axis), no axial spin softening, and the end bodies'
    #: rotation left out (no centrifugal tension, no spin softening of a tip mass); see
    #: docs/theory_coupled.md, section 6.
    bmodes: bool = False

    @classmethod
    def of(
        cls,
        *,
        torsion: object,
        flap_inertia: object,
        edge_inertia: object,
        axial: object = None,
        inertial_twist: object = None,
        cg_offset: object = None,
        tension_offset: object = None,
        interpolation: Interpolation | str = Interpolation.LINEAR,
        bmodes: bool = False,
    ) -> CoupledSection:
        """The section from laws in any form :func:`~pretwist.model.laws.as_law` takes, validated."""
        rule = Interpolation.parse(interpolation, field_name="beam.interpolation")

        def law(value: object, name: str) -> Law | None:
            return None if value is None else as_law(value, field_name=f"beam.{name}", interpolation=rule)

        required = {"torsion": torsion, "flap_inertia": flap_inertia, "edge_inertia": edge_inertia}
        laws = {name: as_law(value, field_name=f"beam.{name}", interpolation=rule) for name, value in required.items()}
        section = cls(
            torsion=laws["torsion"], flap_inertia=laws["flap_inertia"], edge_inertia=laws["edge_inertia"],
            axial=law(axial, "axial"), inertial_twist=law(inertial_twist, "inertial_twist"),
            cg_offset=law(cg_offset, "cg_offset"), tension_offset=law(tension_offset, "tension_offset"),
            bmodes=bool(bmodes),
        )  # fmt: skip
        section.validate()
        return section

    @property
    def has_axial(self) -> bool:
        return self.axial is not None

    @property
    def laws(self) -> dict[str, Law]:
        """The given laws by name."""
        names = ("torsion", "flap_inertia", "edge_inertia", "axial", "inertial_twist", "cg_offset", "tension_offset")
        return {name: law for name in names if (law := getattr(self, name)) is not None}

    @property
    def breakpoints(self) -> tuple[float, ...]:
        return tuple(sorted({p for law in self.laws.values() for p in law.breakpoints}))

    def polar_inertia(self, xi: ArrayLike) -> FloatArray:
        """J = I_f + I_e at ``xi``."""
        x = np.asarray(xi, dtype=np.float64)
        return np.asarray(self.flap_inertia(x) + self.edge_inertia(x), dtype=np.float64)

    def offset(self, name: str, xi: ArrayLike) -> FloatArray:
        """The offset ``"cg_offset"`` or ``"tension_offset"`` at ``xi`` (0 where not given)."""
        law = getattr(self, name)
        x = np.asarray(xi, dtype=np.float64)
        return np.zeros_like(x) if law is None else np.asarray(law(x), dtype=np.float64)

    def validate(self) -> None:
        """Refuse non-finite laws, G or A ≤ 0, a negative inertia, a zero polar inertia, or an
        offset larger than the span, naming the first station where it fails."""
        x = np.linspace(0.0, 1.0, _CHECK_POINTS)
        x = np.unique(np.concatenate([x, np.array(self.breakpoints, dtype=np.float64)]))
        for name, law in self.laws.items():
            values = np.asarray(law(x), dtype=np.float64)
            rules = {
                "torsion": (values > 0, "positive"), "axial": (values > 0, "positive"),
                "flap_inertia": (values >= 0, ">= 0"), "edge_inertia": (values >= 0, ">= 0"),
                "cg_offset": (np.abs(values) <= MAX_OFFSET, f"within +-{MAX_OFFSET:g} of the span"),
                "tension_offset": (np.abs(values) <= MAX_OFFSET, f"within +-{MAX_OFFSET:g} of the span"),
            }  # fmt: skip
            good, allowed = rules.get(name, (np.ones_like(values, dtype=bool), "finite"))
            bad = ~np.isfinite(values) | ~good
            if np.any(bad):
                i = int(np.argmax(bad))
                raise InvalidInputError(f"beam.{name}", f"{values[i]:.6g} at xi = {x[i]:.6g}", f"{allowed} and finite")
        polar = self.polar_inertia(x)
        if np.any(polar <= 0):
            i = int(np.argmax(polar <= 0))
            raise InvalidInputError(
                "beam.flap_inertia + beam.edge_inertia", f"{polar[i]:.6g} at xi = {x[i]:.6g}",
                "a positive polar mass inertia wherever the beam twists",
            )  # fmt: skip


def require_bending_only(beam: object, what: str) -> None:
    """Refuse a coupled beam (torsion and extension) for ``what``, a capability that solves bending
    only so far, rather than answer without its twist and extension.

    Parameters
    ----------
    beam
        The beam a capability was given.
    what
        The capability, as the error names it ("a transient response").

    Returns
    -------
    None
        It returns only for a beam in bending only.

    Examples
    --------
    >>> from pretwist.model.beam import Beam
    >>> require_bending_only(Beam.uniform(), "a transient response")  # a bending beam passes
    """
    if getattr(beam, "coupled", None) is not None:
        raise InvalidInputError(
            "beam.coupled", "torsion and extension",
            f"a beam in bending only for {what}: it does not take torsion and extension yet "
            "(natural frequencies do)",
        )  # fmt: skip
