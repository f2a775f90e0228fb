"""The structure a solve is posed on: a beam with its ends, and what the ends give it, once.

The span's physics is the operator's (:class:`~pretwist.model.operator.BeamOperator`); the
ends' physics is three things, each derived here once per solve and read by every solver:

* the **point terms** Σ βᵢ qᵢ² of the springs with the end bodies' stiffness and mass
  (Eq. 44; :class:`~pretwist.model.operator.PointTerms`), which the Galerkin and transfer
  discretisations insert;
* the **rigid motions** a + bξ that the ends and the span allow (the leading zero-frequency
  modes), which the eigen-drivers deflate and the static and harmonic paths refuse;
* the **boundary rows** (5)–(12) with the end bodies' point stiffness folded in, which the
  collocation engine's multiple shooting imposes, and the end forces that point loads at an
  end become (Eq. 13).

A response builds one ``Structure`` from the beam and the ends the user gave, and hands it to
its guards and its solves, so none of them derives the ends' terms again.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from .beam import Beam
from .ends import BOUNDARY_QUANTITIES, QUANTITY_STATES, Ends, Plane, QuantityKind
from .operator import BeamOperator, BodyCoupling, PointTerms, stiffness_terms

__all__ = ["Structure"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Structure:
    """A beam with its ends: what every solve is posed on, with the ends' terms computed once.

    Attributes
    ----------
    beam
        The beam (its laws, rotation and end bodies).
    ends
        Its end restraints β1..β8.

    Examples
    --------
    >>> s = Structure(Beam.uniform(), Ends.from_restraints(left="free", right="free"))
    >>> s.rigid_count, s.point_terms.held.any()
    (4, np.False_)
    >>> b0, b1 = Structure(Beam.uniform(), Ends.from_restraints(left="clamped", right="free")).boundary_rows(0.0)
    >>> b0.shape, float(b0[1, 0])  # row i = 2 holds W(0)
    ((8, 8), 1.0)
    """

    beam: Beam
    ends: Ends

    @property
    def operator(self) -> BeamOperator:
        """The span's operator (cached per beam)."""
        return BeamOperator.of(self.beam)

    @cached_property
    def point_terms(self) -> PointTerms:
        """The springs with the end bodies' stiffness and mass on the quantities i = 1..8 (Eq. 44)."""
        return self.operator.point_terms(self.ends)

    def rigid_motions(self) -> dict[Plane, FloatArray]:
        """The rigid motions a + bξ per plane, rows (a, b) (:meth:`BeamOperator.rigid_motions`)."""
        return self.operator.rigid_motions(self.ends)

    @cached_property
    def rigid_count(self) -> int:
        """How many rigid motions there are: the leading zero-frequency modes."""
        return self.operator.rigid_count(self.ends)

    def boundary_rows(self, lam: float) -> tuple[FloatArray, FloatArray]:
        """The conditions (5)–(12) at λ as rows on y(0) and y(1), with the end bodies on them.

        An end body's point stiffness kᵢ − λ mᵢ on quantity i joins that quantity's spring:
        γᵢ₁ qᵢ + γᵢ₂ Σⱼ (kᵢⱼ − λ mᵢⱼ) qⱼ ∓ γᵢ₂ (force) = F̄ᵢ, the sum over the quantities j that
        the body couples with i (:attr:`body_coupling`).  Returns ``(B0, B1)``, each (8, 8), as
        :meth:`Ends.boundary_matrices` with those terms added.
        """
        b0, b1 = self.ends.boundary_matrices()
        terms = self.point_terms
        point = np.diag(terms.stiffness - lam * terms.mass)
        coupling = self.body_coupling
        if coupling is not None:
            point = point + coupling.dynamic(lam)[:8, :8]
        if not np.any(point):
            return b0, b1
        rows = self.ends.gamma2[:, None] * point  # row i: γᵢ₂ Σⱼ (kᵢⱼ − λ mᵢⱼ) on the quantities j
        out = []
        for end, b in ((0, b0), (1, b1)):  # quantity j is state QUANTITY_STATES[j] at its end
            at = [q.index - 1 for q in BOUNDARY_QUANTITIES if q.end == end]
            b = b.copy()
            b[:, QUANTITY_STATES[at]] += rows[:, at]
            out.append(b)
        return out[0], out[1]

    def end_forces(
        self, boundary: FloatArray, points: Sequence[tuple[float, float, float]]
    ) -> tuple[FloatArray, list[tuple[float, float, float]]]:
        """Point loads (at, P, Q) as boundary values and shear jumps: a load at an end is the end
        force F*, so F̄ gains γᵢ₂ times it (Eq. 13); the others are jumps of Sw, Sv at ``at``."""
        rhs = np.asarray(boundary, dtype=float).copy()
        g2 = self.ends.gamma2
        jumps = []
        for at, p_w, q_v in points:
            if at in (0.0, 1.0):  # the end forces: F* on the translations W(end), V(end)
                for q in BOUNDARY_QUANTITIES:
                    if q.end == at and q.kind is QuantityKind.TRANSLATION:
                        i = q.index - 1
                        rhs[i] += g2[i] * (p_w if q.plane is Plane.Z else q_v)
            else:
                jumps.append((at, p_w, q_v))
        return rhs, jumps

    @cached_property
    def extension_terms(self) -> PointTerms | None:
        """A coupled beam's point terms on (Φ(0), U(0), Φ(1), U(1)): the springs of
        :attr:`Ends.torsion_springs` and :attr:`Ends.axial_springs`, and the diagonal of the end
        bodies there (:attr:`BeamOperator.end_bodies`: their torsional inertia, with μ |r⊥|² of an
        offset centre, and mass; rotating, their propeller moment and axial spin softening,
        −η² cos²βp μ); None without torsion."""
        if not self.beam.is_coupled:
            return None
        (t0, t1), (a0, a1) = self.ends.torsion_springs, self.ends.axial_springs
        springs = np.array([t0, a0, t1, a1])
        body_stiffness, body_mass = self.operator.end_bodies
        mass, stiffness = np.diag(body_mass)[8:].copy(), np.diag(body_stiffness)[8:].copy()
        if self.beam.coupled is None or not self.beam.coupled.has_axial:
            mass[[1, 3]], stiffness[[1, 3]] = 0.0, 0.0  # no axial field: U is held at zero
        held = np.isinf(springs)
        return PointTerms(np.where(held, 0.0, springs), stiffness, mass, held)

    @cached_property
    def end_quantities(self) -> NDArray[np.int_]:
        """Which of :data:`END_QUANTITIES <pretwist.model.operator.END_QUANTITIES>` the beam has:
        the eight bending ones, then Φ(0), Φ(1) for a coupled beam and U(0), U(1) with its axial
        field, in that table's order (the order of the collocation engine's end quantities)."""
        keep = list(range(8))
        if self.beam.coupled is not None:
            keep += [8, 9, 10, 11] if self.beam.coupled.has_axial else [8, 10]
        return np.array(keep)

    @cached_property
    def body_coupling(self) -> BodyCoupling | None:
        """The end bodies' off-diagonal terms on :attr:`end_quantities` (an offset centre of mass,
        products of inertia, their centrifugal pendulum terms): what the diagonal point terms
        (:attr:`point_terms`, :attr:`extension_terms`) leave out; None for point bodies."""
        stiffness, mass = self.operator.end_bodies
        keep = self.end_quantities
        k, m = stiffness[np.ix_(keep, keep)].copy(), mass[np.ix_(keep, keep)].copy()
        np.fill_diagonal(k, 0.0)
        np.fill_diagonal(m, 0.0)
        if not (np.any(k) or np.any(m)):
            return None
        extension = self.extension_terms
        twist_axial = np.zeros(0, dtype=bool) if extension is None else extension.held[keep[8:] - 8]
        held = np.concatenate([self.point_terms.held, twist_axial])
        k[held, :], k[:, held], m[held, :], m[:, held] = 0.0, 0.0, 0.0, 0.0
        return BodyCoupling(k, m)

    @cached_property
    def extension_rigid(self) -> tuple[bool, bool]:
        """Whether a coupled beam twists rigidly (Φ = 1) and moves axially (U = 1) at no cost:
        neither end holds the field or puts a spring or a stiffness on it, and the operator has no
        term in the field itself, only in its slope (no propeller moment, no cg centrifugal term, no
        axial spin softening); (False, False) for a beam in bending only or without an axial field."""
        terms = self.extension_terms
        if self.beam.coupled is None or terms is None:
            return False, False
        grid = np.linspace(0.0, 1.0, 201)
        x = np.unique(np.concatenate([grid, np.array(self.beam.breakpoints, dtype=np.float64)]))
        strain = stiffness_terms(self.operator.at(x))
        out = []
        for name, ends in (("P", (0, 2)), ("U", (1, 3))):
            held = any(bool(terms.held[i]) or terms.springs[i] != 0 or terms.stiffness[i] != 0 for i in ends)
            resisted = any(name in (a, b) and np.any(coefficient != 0) for coefficient, a, b in strain)
            present = name == "P" or self.beam.coupled.has_axial
            out.append(present and not (held or resisted))
        return out[0], out[1]

    def describe(self) -> str:
        return self.ends.describe()
