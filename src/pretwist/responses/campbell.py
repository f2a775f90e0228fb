"""Campbell diagrams: natural frequencies against rotor speed, each physical mode tracked.

At every speed η the rotating beam's modes are computed (:mod:`pretwist.model.rotation` puts the
centrifugal tension and spin softening in the operator).  Column j of the diagram is one
physical mode followed across speeds, not the j-th sorted frequency: neighbouring speeds are
matched by the modal assurance criterion of the mode shapes,

    MAC(a, b) = (∫ M (Ŵa Ŵb + V̂a V̂b) dξ)² / (∫ M (Ŵa² + V̂a²) dξ · ∫ M (Ŵb² + V̂b²) dξ),

with an optimal assignment (``scipy.optimize.linear_sum_assignment``).  Where the assignment
is ambiguous (a matched MAC below :data:`MAC_CONFIDENT`, or a runner-up within
:data:`MAC_MARGIN` of it) the speed step is halved there, up to :data:`MAX_REFINEMENTS`
times, so that a crossing (untwisted blades, whose planes decouple: MAC 0 between flap and
edge) keeps its labels and a veering (pretwisted blades) is followed continuously.  Labels
come from the flap fraction of each mode at the first speed.

**One assembly for all speeds.**  The rotating operator is affine in η²: only the
centrifugal tension and the spin softening move with the speed.  With the Galerkin method
the diagram therefore takes the discretisation that converges at the top speed (where the
tension's boundary layer is steepest), assembles K(0), K(η_top) and M once, and solves every
speed with K(η) = K(0) + (η/η_top)² (K(η_top) − K(0)) on it.  Each speed keeps its own error
estimate (the nested degrees of that model), its Sylvester count of missed modes and its
stability check; if any speed fails them, the diagram is recomputed speed by speed, each
with a converged model of its own.  The MAC and the flap fractions are then sums over the
model's own quadrature, without evaluating shapes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._tables import format_table
from .._values import freeze_arrays
from ..defaults import MODE_TOLERANCE
from ..errors import InvalidInputError
from ..model.beam import Beam
from ..model.ends import Ends
from ..model.rotation import MAX_SPEED, Rotation
from ..model.structure import Structure
from ..solvers._galerkin import SampledBeam, assemble
from ..solvers.identification import family_labels, mode_labels, quadrature_field_shares, quadrature_flap_fractions
from ..solvers.modes import ModalQuadrature
from ..units import Scaling

__all__ = ["Campbell", "campbell_diagram"]

FloatArray = NDArray[np.float64]

MAC_CONFIDENT = 0.9  # a matched MAC below this is ambiguous
MAC_MARGIN = 0.2  # ... and so is a runner-up within this of the match
MAX_REFINEMENTS = 6  # halvings of a speed step before the match is taken as it is
_EXTRA = 3  # modes computed beyond the tracked ones, so that a mode coming down is seen


@dataclass(frozen=True, kw_only=True)
class Campbell:
    """A Campbell diagram.

    Attributes
    ----------
    speeds
        η of each row, (n_speeds,).
    frequencies
        Λ of each tracked mode at each speed, (n_speeds, count): column j is one mode.
    error_estimate
        The eigen-solver's estimate of each entry, (n_speeds, count).
    labels
        ``flap k`` / ``edge k`` of each column, from its flap fraction at the first speed.
    flap_fraction
        Each tracked mode's flap fraction at each speed, (n_speeds, count): of its bending
        energy, or for a coupled beam of its whole kinetic energy (the ``modes`` command's flap
        share).
    min_mac
        The smallest MAC between neighbouring speeds along any track (after refinement).
    refined_speeds
        The speeds inserted between the requested ones to resolve ambiguous matches.

    Examples
    --------
    >>> c = campbell_diagram(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), [0.0, 1.0], 1)
    >>> c.frequencies.shape, c.labels
    ((2, 1), ('flap 1',))
    """

    speeds: FloatArray
    frequencies: FloatArray
    error_estimate: FloatArray
    labels: tuple[str, ...]
    flap_fraction: FloatArray
    min_mac: float
    refined_speeds: FloatArray
    resolution: str = ""

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def to_table(self, scaling: Scaling | None = None) -> str:
        """The tracked frequencies against the speeds as text, in rpm and Hz for an SI ``scaling``:
        what ``pretwist campbell`` prints."""
        speeds = self.speeds if scaling is None else self.speeds / scaling.eta(1.0)
        frequencies = self.frequencies if scaling is None else scaling.hertz(self.frequencies)
        unit = ("rpm", "Hz") if scaling is not None else ("eta", "Lambda")
        header = [unit[0], *[f"{label} ({unit[1]})" for label in self.labels]]
        rows = [[float(s), *map(float, f)] for s, f in zip(speeds, frequencies, strict=True)]
        first = f"Campbell diagram: {len(self.labels)} tracked modes, smallest MAC between neighbours "
        first += f"{self.min_mac:.3f}"
        return "\n".join([first, "", format_table(header, rows, width=14)])

    def to_dict(self) -> dict[str, object]:
        """What ``pretwist campbell --json`` prints (dimensionless)."""
        return {
            "speeds": self.speeds, "frequencies": self.frequencies, "labels": list(self.labels),
            "error_estimate": self.error_estimate, "flap_fraction": self.flap_fraction, "min_mac": self.min_mac,
            "refined_speeds": self.refined_speeds, "resolution": self.resolution,
        }  # fmt: skip


class _Speed(NamedTuple):
    """The modes at one speed: Λ, their estimates, and the shapes at a quadrature shared by all speeds."""

    frequencies: FloatArray
    error_estimate: FloatArray
    quadrature: ModalQuadrature


class _ModelTooCoarseError(Exception):
    """The shared model does not meet the tolerance (or misses a mode) at some speed."""


def _mac(a: ModalQuadrature, b: ModalQuadrature) -> FloatArray:
    """MAC between every mode of ``a`` (rows) and of ``b`` (columns), by the mass product of
    their common quadrature, end masses included."""
    if a.points.shape != b.points.shape or not np.array_equal(a.points, b.points):
        raise ValueError("the MAC needs both speeds' modes at the same quadrature points")
    na, nb = np.diag(a.gram(a)), np.diag(b.gram(b))
    return np.asarray(a.gram(b) ** 2 / np.outer(na, nb), dtype=float)


def campbell_diagram(
    beam: Beam,
    ends: Ends,
    speeds: ArrayLike,
    count: int,
    *,
    hub_radius: float | None = None,
    precone: float | None = None,
    method: str = "galerkin",
    tolerance: float = MODE_TOLERANCE,
    progress: Callable[[int], object] | None = None,
) -> Campbell:
    """The first ``count`` modes of ``beam`` tracked across the rotor ``speeds`` η (increasing).

    ``method="galerkin"`` solves every speed on one assembled model (see the module's
    docstring); ``"transfer"`` solves each speed by the transfer method.

    Parameters
    ----------
    beam, ends
        The beam at rest and its ends (held at the root: a rotating beam may not translate).
    speeds
        Rotor speeds η, increasing, ≥ 0 (Ω in the paper's time unit).
    count
        Number of tracked modes.
    hub_radius, precone
        δ = R/L and βp in radians, as in :meth:`Beam.rotating`.
    method
        ``"galerkin"`` (one assembly for all speeds) or ``"transfer"``.
    tolerance
        Relative accuracy of each frequency.
    progress
        Called with 1 after each requested speed (a progress bar's ``update``).

    Returns
    -------
    Campbell
        The tracked frequencies, estimates, labels and flap fractions.

    Examples
    --------
    A uniform cantilever with equal rigidities: flap 1 rises from 3.516, and the in-plane mode
    below it obeys Λ_lag² = Λ_flap² − η².

    >>> c = campbell_diagram(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), [0, 2], 2)
    >>> np.round(c.frequencies[-1], 4), c.labels
    (array([4.1373, 3.6218]), ('flap 1', 'edge 1'))
    """
    from ..solvers.frequencies import natural_frequencies

    eta = np.asarray(speeds, dtype=float).ravel()
    if eta.size == 0 or not np.all(np.isfinite(eta)) or np.any(eta < 0) or np.any(np.diff(eta) <= 0):
        raise InvalidInputError("speeds", eta.tolist()[:10], "one or more speeds >= 0, increasing")
    if np.any(eta > MAX_SPEED):
        raise InvalidInputError(
            "speeds", float(np.max(eta)), f"speeds eta up to {MAX_SPEED:g} (eta**2 must stay finite)"
        )
    if method not in ("galerkin", "transfer"):
        raise InvalidInputError("method", method, "'galerkin' or 'transfer'")
    computed = count + _EXTRA

    beam, rotor = _at_rest(beam, hub_radius, precone)

    def rotating(speed: float) -> Beam:
        return replace(beam, rotation=rotor.at(speed))

    def per_speed(speed: float) -> _Speed:
        modes = natural_frequencies(rotating(speed), ends, computed, method=method, tolerance=tolerance)
        return _Speed(modes.frequencies, modes.error_estimate, ModalQuadrature.of(modes.beam, modes))

    if method == "galerkin" and not beam.is_coupled:  # (a coupled blade: a converged model per speed)
        shared = _shared_model(rotating, ends, float(eta[-1]), computed, tolerance)
        if shared is not None:
            try:
                return _tracked(beam, eta, count, shared[0], shared[1], progress)
            except _ModelTooCoarseError:
                pass
    return _tracked(beam, eta, count, per_speed, f"{method}, a converged model at each speed", progress)


def _at_rest(beam: Beam, hub_radius: float | None, precone: float | None) -> tuple[Beam, Rotation]:
    """The beam at rest (as the diagram keeps it) and its rotor: the beam's own Rotation (its hub
    radius and precone), or the one the keywords give, to be turned to each speed."""
    given = beam.rotation or Rotation(speed=0.0)
    rotor = Rotation(
        speed=0.0,
        hub_radius=given.hub_radius if hub_radius is None else hub_radius,
        precone=given.precone if precone is None else precone,
    )
    return replace(beam, rotation=None), rotor


def _shared_model(
    rotating: Callable[[float], Beam], ends: Ends, top_speed: float, count: int, tolerance: float
) -> tuple[Callable[[float], _Speed], str] | None:
    """Solver of any speed η ≤ ``top_speed`` on the Galerkin model converged at the top speed,
    assembled once; None where one model cannot serve every speed (zero-frequency modes,
    whose number changes with the speed)."""
    from ..solvers._galerkin_modes import (
        GalerkinShapes,
        canonical_degenerate,
        eigen_shift,
        full_mass,
        nested_estimate,
        stable_modes,
        sturm_missed,
    )
    from ..solvers.frequencies import natural_frequencies

    top, still = Structure(rotating(top_speed), ends), Structure(rotating(0.0), ends)
    if top.rigid_count or still.rigid_count:
        return None
    shapes = natural_frequencies(top.beam, ends, count, tolerance=tolerance)._shapes
    if not isinstance(shapes, GalerkinShapes):  # (a Sylvester recount truncated a larger solve)
        return None
    disc, step, sigma = shapes.disc, shapes.step, eigen_shift(top.beam)
    # relative dofs on clusters of short elements (close table stations), as the solve that chose
    # the model used: they keep K conditioned; shapes and masses are read in the nodal basis
    base, peak = SampledBeam.of(still, disc, relative=True), SampledBeam.of(top, disc, relative=True)
    K0, M, free = assemble(base)
    Kt, _, _ = assemble(peak)
    change = Kt - K0
    nodal = SampledBeam.of(still, disc) if base.is_relative else base
    nodal_mass, nodal_free = assemble(nodal)[1:] if base.is_relative else (M, free)
    mass_matrix = full_mass(nodal_mass, nodal_free, disc.size)
    points = np.concatenate([g.points.ravel() for g in nodal.groups])
    weights = np.concatenate([g.weights.ravel() for g in nodal.groups])
    mass = np.concatenate([(g.weights * g.coefficients.M).ravel() for g in nodal.groups])
    boundary = disc.boundary_dofs()
    dofs = (disc.element_dofs(0), disc.element_dofs(1))

    def displacements(full: FloatArray, plane: int) -> FloatArray:
        return np.concatenate(
            [
                (full[:, dofs[plane][g.elements]].transpose(1, 0, 2) @ g.val).transpose(1, 0, 2).reshape(count, -1)
                for g in nodal.groups
            ],
            axis=1,
        )

    def solve(speed: float) -> _Speed:
        fraction = (speed / top_speed) ** 2 if top_speed > 0 else 0.0
        sampled = base.blended(peak, fraction)
        K = K0 + fraction * change
        lam, full = stable_modes(rotating(speed), sampled, K, M, free, count, sigma, 0)
        freq, error, _, _, floor = nested_estimate(sampled, full, lam, step, sigma, 0)
        if np.any(error > np.maximum(tolerance * freq, 2 * floor)) or sturm_missed(K, M, freq, error):
            raise _ModelTooCoarseError
        full = sampled.to_nodal(full)
        # equal frequencies (flap and edge of equal rigidities at rest): the canonical W/V split
        full = canonical_degenerate(full, freq, error, mass_matrix, disc, 0)
        quadrature = ModalQuadrature(
            points, weights, mass, displacements(full, 0), displacements(full, 1), full[:, boundary], sampled.end_mass
        )
        return _Speed(freq, error, quadrature)

    return solve, f"galerkin, one model assembled once for all speeds: {disc.elements} elements, p = {disc.p}"


def _tracked(
    beam: Beam, eta: FloatArray, count: int, solve: Callable[[float], _Speed], resolution: str,
    progress: Callable[[int], object] | None = None,
) -> Campbell:  # fmt: skip
    """The diagram of the modes ``solve`` gives at each speed, tracked by MAC with step halving."""
    step = progress or (lambda n: None)
    from scipy.optimize import linear_sum_assignment

    def match(previous: _Speed, current: _Speed, tracked: np.ndarray) -> tuple[np.ndarray, float, bool]:
        """Columns of ``current`` that continue the tracked rows of ``previous``; the smallest
        matched MAC, and whether the match is ambiguous."""
        mac = _mac(previous.quadrature, current.quadrature)[tracked]  # (count, count + extra)
        rows, cols = linear_sum_assignment(-mac)
        order = np.empty(count, dtype=int)
        order[rows] = cols
        matched = mac[rows, cols]
        runner = np.array(
            [np.max(np.delete(mac[r], c)) if mac.shape[1] > 1 else 0.0 for r, c in zip(rows, cols, strict=True)]
        )
        ambiguous = bool(np.any(matched < MAC_CONFIDENT) or np.any(runner > matched - MAC_MARGIN))
        return order, float(np.min(matched)), ambiguous

    def fractions(at: _Speed) -> FloatArray:
        """φ_flap of each mode: of the bending energy for a bending beam, of the whole kinetic
        energy (the flap share of :func:`field_shares`) for a coupled one, as ``modes`` reports."""
        if beam.is_coupled:
            return quadrature_field_shares(at.quadrature, beam.twist)[:, 0]
        return quadrature_flap_fractions(at.quadrature, beam.twist)

    first = solve(float(eta[0]))
    step(1)
    fractions0 = fractions(first)[:count]
    if beam.is_coupled:  # flap, edge, torsion or axial, by the kinetic energy shares at the first speed
        labels = tuple(family_labels(quadrature_field_shares(first.quadrature, beam.twist)[:count]))
    else:
        labels = tuple(mode_labels(fractions0))
    tracked = np.arange(count)
    rows_f, rows_e, rows_ff = [first.frequencies[:count]], [first.error_estimate[:count]], [fractions0]
    refined: list[float] = []
    min_mac = 1.0
    previous, previous_speed = first, float(eta[0])
    for target in eta[1:]:
        speed = float(target)
        step_depth = 0
        while True:
            current = solve(speed)
            order, worst, ambiguous = match(previous, current, tracked)
            if ambiguous and step_depth < MAX_REFINEMENTS and speed > previous_speed:
                speed = 0.5 * (previous_speed + speed)  # halve the step towards the ambiguity
                step_depth += 1
                continue
            min_mac = min(min_mac, worst)
            previous, previous_speed, tracked = current, speed, order
            if speed < float(target):
                refined.append(speed)
                speed, step_depth = float(target), 0
                continue
            break
        rows_f.append(previous.frequencies[tracked])
        rows_e.append(previous.error_estimate[tracked])
        rows_ff.append(fractions(previous)[tracked])
        step(1)
    return Campbell(
        speeds=eta, frequencies=np.array(rows_f), error_estimate=np.array(rows_e), labels=labels,
        flap_fraction=np.array(rows_ff), min_mac=min_mac, refined_speeds=np.array(refined), resolution=resolution,
    )  # fmt: skip
