"""Steady harmonic response (Eqs. 60–63), by the modal series and by a direct solution.

Loads P̂(ξ) sin ϖτ, Q̂(ξ) sin ϖτ, point loads P̂ₖ, Q̂ₖ at ξₖ, and boundary inputs
F̄ᵢ = F̂ᵢ sin ϖτ (Eq. 60; F̂ᵢ = γᵢ₁ × slope/displacement amplitude + γᵢ₂ × end-load
amplitude) drive the steady response W = Im(Ŵ e^{iϖτ}).  Undamped, Ŵ is real
and W = Ŵ sin ϖτ, the paper's amplitude.

* ``method="direct"`` (default): the harmonic boundary-value problem,
  y' = A(ξ; ϖ²) y + f with the conditions (5)–(12) equal to F̂, solved
  without modal truncation by multiple shooting over sub-elements whose
  transfer matrices come from collocation (:mod:`pretwist.solvers.transfer`); point
  loads jump the shear.  The sub-elements follow the variation of the laws
  and ϖ, and are halved until two collocation degrees agree to the
  tolerance; their difference plus a round-off floor is the error estimate.  Undamped only.
* ``method="modal"``: the series (61)–(63),
  Ŵ = Σᵢ F̂ᵢ gᵢ + Σₙ [f̂ₙ + ϖ² Σᵢ aₙᵢ F̂ᵢ] Ŵₙ /(Λₙ² − ϖ² + 2iζₙΛₙϖ),
  with the number of modes raised until the last quarter's contribution is
  below the tolerance; vectorised over ϖ for frequency responses.  Takes
  modal damping ζₙ.

A coupled beam (twist Φ and extension U with bending, :mod:`pretwist.model.coupling`) takes
both methods through the same code: the direct method solves its 12-state equation
(:func:`~pretwist.model.operator.coupled_state_matrix`) with homogeneous twist and axial
conditions, the modal series uses its coupled modes with the full kinetic energy's mass
product (:meth:`ModalQuadrature.mass_projection`), and the boundary field is the coupled static
(or shifted) boundary-value solution.  The loads act on W and V; :meth:`HarmonicResponse.extension`
gives Φ̂ and Û.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, NamedTuple, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._tables import format_table
from .._values import freeze_arrays
from ..defaults import HARMONIC_TOLERANCE, MODE_TOLERANCE
from ..errors import ConvergenceError, InvalidInputError, ResonanceError, check_tolerance
from ..model.beam import Beam
from ..model.ends import Ends, end_quantities
from ..model.excitation import HarmonicLoads
from ..model.operator import STATE_INDEX
from ..model.structure import Structure
from ..solvers.frequencies import MAX_MODES, EigenSolver, Modes, natural_frequencies
from ..solvers.modes import ModalQuadrature, extension_end_values, field_names, state_extension
from ..solvers.statics import check_statically_determinate, shifting_functions
from ..units import Scaling
from ._series import predicted_count
from .damping import FamilyDamping, is_damped, modal_damping

if TYPE_CHECKING:
    from ..solvers._collocation import CollocationModel

__all__ = ["HarmonicResponse", "harmonic_response", "frequency_response"]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


class _Fields(Protocol):
    """What a harmonic solution evaluates: Ŵ, V̂ at stations, and a coupled beam's Φ̂, Û."""

    def __call__(self, x: FloatArray) -> tuple[ArrayLike, ArrayLike]: ...

    def extension(self, x: FloatArray) -> tuple[ArrayLike, ArrayLike]: ...


@dataclass(frozen=True, kw_only=True)
class HarmonicResponse:
    """The steady response at one ϖ; W(τ) = Im(Ŵ e^{iϖτ}).

    Attributes
    ----------
    omega
        ϖ.
    boundary
        F̂ᵢ, the amplitudes of F̄ᵢ, shape (8,).
    method
        "direct" or "modal".
    modes_used
        For the modal method, the number of modes (0 for the direct method).
    truncation_estimate
        The estimated max-norm error of Ŵ, V̂ (and of a coupled beam's Φ̂, Û): the modal
        series' truncation estimate, or the direct method's discretisation estimate (the
        difference between two collocation degrees on its final sub-elements).
    fields
        The displacement fields it has (:func:`field_names`): ("W", "V"), with "Phi" (and "U")
        for a coupled beam.

    Examples
    --------
    >>> from pretwist import HarmonicPoint
    >>> tip = HarmonicLoads.of(points=(HarmonicPoint(at=1.0, P=1.0),))
    >>> r = harmonic_response(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), 0.0, tip)
    >>> round(float(r.amplitudes([1.0])[0][0].real), 12)  # static: PL³/3EI
    0.333333333333
    """

    omega: float
    boundary: FloatArray
    method: str
    modes_used: int
    truncation_estimate: float
    fields: tuple[str, ...] = ("W", "V")
    _evaluate: _Fields = field(repr=False, compare=False)

    def __post_init__(self) -> None:
        freeze_arrays(self)  # results are values: read-only arrays

    def amplitudes(self, xi: ArrayLike) -> tuple[ComplexArray, ComplexArray]:
        """Complex amplitudes Ŵ, V̂ at ``xi``; real when undamped.  Shapes (n_xi,)."""
        x = np.atleast_1d(np.asarray(xi, dtype=float))
        if x.ndim != 1 or not np.all(np.isfinite(x)) or np.any((x < 0) | (x > 1)):
            raise InvalidInputError("xi", np.asarray(xi).tolist(), "stations must be finite and lie in [0, 1]")
        w, v = self._evaluate(x)
        return np.asarray(w, dtype=complex), np.asarray(v, dtype=complex)

    def extension(self, xi: ArrayLike) -> tuple[ComplexArray, ComplexArray]:
        """Complex amplitudes Φ̂ (the twist) and Û (the axial motion) of a coupled beam at
        ``xi``; zeros for a field the beam does not have.  Shapes (n_xi,)."""
        x = np.atleast_1d(np.asarray(xi, dtype=float))
        if x.ndim != 1 or not np.all(np.isfinite(x)) or np.any((x < 0) | (x > 1)):
            raise InvalidInputError("xi", np.asarray(xi).tolist(), "stations must be finite and lie in [0, 1]")
        phi, u = self._evaluate.extension(x)
        return np.asarray(phi, dtype=complex), np.asarray(u, dtype=complex)

    def _columns(self, x: FloatArray) -> dict[str, ComplexArray]:
        """Every field of :attr:`fields` at ``x``, by name."""
        w, v = self.amplitudes(x)
        out = {"W": w, "V": v}
        if len(self.fields) > 2:
            phi, u = self.extension(x)
            out.update({"Phi": phi, "U": u})
        return {name: out[name] for name in self.fields}

    def to_table(self, xi: ArrayLike, *, scaling: Scaling | None = None, note: str = "") -> str:
        """Ŵ, V̂ at ``xi`` as text, in metres for an SI ``scaling``, under a line with ϖ, the
        method, the estimate and ``note`` (how it was damped): what ``pretwist harmonic`` prints."""
        x = np.atleast_1d(np.asarray(xi, dtype=float))
        columns = self._columns(x)
        unit = 1.0 if scaling is None else scaling.length
        head = (
            f"steady harmonic response at omega = {self.omega:g} ({self.method}, error estimate "
            f"{self.truncation_estimate:.2g}); W(tau) = W sin + W_cos cos; {note}"
        )
        units = {name: 1.0 if name == "Phi" else unit for name in columns}  # the twist in radians
        rows = [[p * unit, *(columns[name][j].real * units[name] for name in columns)] for j, p in enumerate(x)]
        header = ["xi", *columns] if scaling is None else ["x (m)", *(_si_label(name) for name in columns)]
        return head + "\n\n" + format_table(header, rows)

    def to_dict(self, xi: ArrayLike) -> dict[str, object]:
        """Ŵ, V̂ at ``xi`` (the sine parts, and the cosine parts when damping makes them
        non-zero), the method and the estimate: what ``pretwist harmonic --json`` prints."""
        x = np.atleast_1d(np.asarray(xi, dtype=float))
        columns = self._columns(x)
        w, v = columns["W"], columns["V"]
        out: dict[str, object] = {"omega": self.omega, "xi": x, "W": w.real, "V": v.real, "method": self.method,
                                  "error_estimate": self.truncation_estimate}  # fmt: skip
        out.update({name: columns[name].real for name in self.fields[2:]})  # a coupled beam's Phi (and U)
        if any(np.any(f.imag) for f in columns.values()):
            out.update({f"{name}_cos": f.imag for name, f in columns.items()})
        return out


def _si_label(name: str) -> str:
    """A field's column heading in SI: the twist in radians, the rest in metres."""
    return "Phi (rad)" if name == "Phi" else f"{name} (m)"


def _check_omega(omega: float) -> float:
    if isinstance(omega, bool) or not isinstance(omega, int | float | np.floating) or not math.isfinite(float(omega)):
        raise InvalidInputError("omega", omega, "a finite excitation frequency >= 0")
    if float(omega) < 0:
        raise InvalidInputError("omega", omega, "the excitation frequency must be >= 0")
    return float(omega)


def _resonance_check(modes: Modes, omega: float, zeta: FloatArray) -> None:
    """Refuse an undamped ϖ within RESONANCE_WINDOW·Λn (plus Λn's error) of a mode."""
    for n, lam in enumerate(modes.frequencies):
        near = abs(lam - omega) <= RESONANCE_WINDOW * lam + modes.error_estimate[n] if lam > 0 else omega == 0.0
        if zeta[n] == 0.0 and near:
            raise ResonanceError(
                f"omega = {omega:.12g} is a natural frequency (mode {n + 1}, Lambda = {lam:.12g}): "
                "the undamped steady amplitude is unbounded; give modal damping or move omega"
            )


def harmonic_response(
    beam: Beam,
    ends: Ends,
    omega: float,
    loads: HarmonicLoads,
    *,
    method: str = "direct",
    damping: float | ArrayLike | FamilyDamping = 0.0,
    tolerance: float = HARMONIC_TOLERANCE,
    modes: int | Modes | None = None,
    eigensolver: str | EigenSolver = "galerkin",
    mode_tolerance: float = MODE_TOLERANCE,
) -> HarmonicResponse:
    """The steady response to ``loads`` at excitation frequency ``omega`` (Eqs. 60–63).

    Raises :class:`~pretwist.errors.ResonanceError` at an undamped resonance.

    ``method`` is ``"direct"`` (the exact boundary-value solution) or ``"modal"``
    (the series of Eq. 61, with ``modes`` computed :class:`~pretwist.solvers.frequencies.Modes`,
    a count, or None to choose the count for ``tolerance``).  ``eigensolver`` and
    ``mode_tolerance`` are the ``method`` and ``tolerance`` of
    :func:`~pretwist.solvers.frequencies.natural_frequencies` wherever modes are computed here
    (the modal series, and the resonance check of both methods).

    Parameters
    ----------
    beam, ends
        The beam and its end restraints.
    omega
        The excitation frequency ϖ ≥ 0.
    loads
        Boundary input amplitudes, distributed and point loads.
    method
        ``"direct"`` (the exact boundary-value solution) or ``"modal"`` (Eqs. 61–63).
    damping
        Modal damping ratios ζ (modal method only).
    tolerance
        Relative accuracy of the amplitudes.
    modes
        The modal method's number of modes, or computed Modes (default: enough for ``tolerance``).
    eigensolver, mode_tolerance
        How the modes are computed (:func:`~pretwist.solvers.frequencies.natural_frequencies`).

    Returns
    -------
    HarmonicResponse
        The amplitudes Ŵ, V̂ at any stations (and a coupled beam's Φ̂, Û,
        :meth:`HarmonicResponse.extension`), with their error estimate.

    Examples
    --------
    A unit tip displacement at ϖ → 0 gives the shifting function g6 (clamped–hinged):

    >>> ends = Ends.from_restraints(left="clamped", right="hinged")
    >>> r = harmonic_response(Beam.uniform(), ends, 1e-6, HarmonicLoads.of(F={6: 1.0}))
    >>> round(float(r.amplitudes([0.5])[0][0].real), 8)
    0.3125
    """
    omega = _check_omega(omega)
    if method not in ("direct", "modal"):
        raise InvalidInputError("method", method, "'direct' or 'modal'")
    floor, name = (DIRECT_FLOOR, "the direct solver") if method == "direct" else (PROJECTION_FLOOR, "the modal series")
    tolerance = check_tolerance(tolerance, floor, name)
    structure = Structure(beam, ends)  # the ends' terms, once, for every guard and solve below
    boundary = loads.boundary_amplitudes(ends)
    if np.any(boundary != 0):
        check_statically_determinate(structure)
    eigen = _Eigen(eigensolver, mode_tolerance)
    if method == "direct":
        if is_damped(damping):
            shown = damping.to_dict() if isinstance(damping, FamilyDamping) else np.asarray(damping).tolist()
            raise InvalidInputError("damping", shown, "the direct method is undamped; use method='modal'")
        return _direct(structure, omega, loads, boundary, tolerance, modes, eigen)
    return _modal(structure, np.array([omega]), loads, boundary, damping, tolerance, modes, eigen)[0]


def _direct(
    structure: Structure, omega: float, loads: HarmonicLoads, boundary: FloatArray, tolerance: float,
    given: int | Modes | None, eigen: _Eigen,
) -> HarmonicResponse:  # fmt: skip
    """The direct method: the boundary-value solution on the sub-elements of ``model_for`` at
    max(ϖ², 1), which also serve the resonance guard's count of modes (Wittrick–Williams).
    They are cut once, when first asked for: the guard refuses a ϖ beyond their reach first."""
    from ..solvers._collocation import harmonic_state, model_for

    model = functools.cache(lambda: model_for(structure.beam, max(omega**2, 1.0)))
    amplification = _resonance_refusal(structure, omega, given, eigen, model)
    states, estimate = harmonic_state(structure, omega**2, boundary, loads, tolerance, model())
    evaluate = _StateFields(states)
    # near a resonance the shooting system's round-off is amplified by the distance to it
    # (its condition grows like Λn²/|Λn² − ϖ²|): the estimate's round-off floor grows with it
    check = np.linspace(0.0, 1.0, 41)
    w, v = evaluate(check)
    peak = float(max(np.max(np.abs(w)), np.max(np.abs(v))))
    if structure.beam.is_coupled:  # the twist and the axial motion share the estimate
        peak = max(peak, *(float(np.max(np.abs(f))) for f in evaluate.extension(check)))
    estimate = estimate + _ROUNDOFF_FLOOR * (amplification - 1.0) * peak
    return HarmonicResponse(
        omega=omega, boundary=boundary, method="direct", modes_used=0, truncation_estimate=estimate,
        fields=field_names(structure.beam), _evaluate=evaluate,
    )  # fmt: skip


@dataclass(frozen=True)
class _StateFields:
    """A solution's states ξ ↦ (n, n_xi) of the strong form (:func:`~pretwist.solvers._collocation.harmonic_state`)
    read as fields: Ŵ (row 0), V̂ (row 4) and a coupled beam's Φ̂, Û (rows 8, 10)."""

    states: Callable[[FloatArray], FloatArray]

    def __call__(self, x: FloatArray) -> tuple[FloatArray, FloatArray]:
        y = self.states(x)
        return y[0], y[4]

    def extension(self, x: FloatArray) -> tuple[FloatArray, FloatArray]:
        return state_extension(self.states(x))


@dataclass(frozen=True)
class _Eigen:
    """The eigen-solver options of the modal paths: natural_frequencies' method and tolerance."""

    method: str | EigenSolver = "galerkin"
    tolerance: float = MODE_TOLERANCE

    def modes(self, structure: Structure, count: int, start: Modes | None = None) -> Modes:
        beam, ends = structure.beam, structure.ends
        return natural_frequencies(beam, ends, count, method=self.method, tolerance=self.tolerance, start=start)


PROJECTION_FLOOR = 1e-10  # relative floor of the modal series' estimate (see solvers.modes)
#: the direct solver's round-off floor, relative to the peak (harmonic_state's own, 1024 ε),
#: amplified near a resonance by Λn²/|Λn² − ϖ²|
_ROUNDOFF_FLOOR = 1024 * float(np.finfo(float).eps)
#: the smallest relative tolerance the direct solver meets: a few times its round-off floor
DIRECT_FLOOR = 1e-12

#: Relative half-width of the undamped resonance refusal: ϖ is refused when
#: |ϖ − Λn| ≤ RESONANCE_WINDOW·Λn + (the error estimate of Λn).
RESONANCE_WINDOW = 1e-9


def _resonance_refusal(
    structure: Structure, omega: float, given: int | Modes | None, eigen: _Eigen,
    model: Callable[[], CollocationModel],
) -> float:  # fmt: skip
    """Refuse ϖ within :data:`RESONANCE_WINDOW` (relative) of a natural frequency, and return
    the amplification of round-off by the nearest one, max(1, maxₙ Λn²/|Λn² − ϖ²|).

    The frequencies come from the default eigen-solver (accurate to ~1e-13, with an
    honest estimate), computed until one lies above ϖ, so the window is exact on
    both sides: ϖ = Λn(1 ∓ 1e-10) is refused and Λn(1 ∓ 1e-6) is not.  Past 32 modes, the
    Wittrick–Williams count on the direct solve's ``model`` says whether they can be reached.
    """
    if omega == 0.0:
        if _rigid_count(structure) > 0:
            raise ResonanceError(
                "omega = 0 with ends that allow rigid-body motion (Lambda = 0): a static load has no "
                "steady solution; restrain the beam or give omega > 0"
            )
        return 1.0
    modes = given if isinstance(given, Modes) else None
    count = 2  # doubled until one lies above ϖ (most sweeps drive below the second mode)
    reachable: bool | None = None  # the Wittrick–Williams count, once, before hundreds of modes are solved
    while modes is None or not (modes.frequencies[-1] > omega * (1 + 1e-3) or modes.count >= MAX_MODES):
        if count > 32 and reachable is None:
            reachable = _count_covering(structure, omega, model) < MAX_MODES
        if reachable is False:
            raise InvalidInputError(
                "omega", omega, f"an excitation frequency below the {MAX_MODES}th natural frequency (with a margin): "
                "above it the resonance guard cannot place the modes",
            )  # fmt: skip
        modes = eigen.modes(structure, count, modes)  # reuses the last modes' resolution
        count = min(2 * count, MAX_MODES)
    _resonance_check(modes, omega, np.zeros(modes.count))
    lam = modes.frequencies[modes.frequencies > 0]
    # the distance counts Λn's own error: the nearest ϖ may lie from Λn
    distance = np.maximum(np.abs(lam**2 - omega**2) - 2 * lam * modes.error_estimate[modes.frequencies > 0], 0.0)
    return float(max(1.0, np.max(lam**2 / np.maximum(distance, np.finfo(float).tiny)))) if lam.size else 1.0


def _count_covering(structure: Structure, omega: float, model: Callable[[], CollocationModel] | None = None) -> int:
    """How many modes lie below 1.5 ϖ (Wittrick–Williams count), plus one; counted on ``model()``
    when given (the direct solve's sub-elements, valid for counts up to 1.5 ϖ)."""
    from ..solvers._collocation import highest_frequency
    from ..solvers.transfer import count_below

    if omega <= 0:
        return 1
    if 1.5 * omega > highest_frequency(structure.beam):
        return MAX_MODES  # beyond any count the series could hold
    return min(MAX_MODES, count_below(structure, 1.5 * omega, None if model is None else model()) + 1)


def frequency_response(
    beam: Beam,
    ends: Ends,
    omegas: ArrayLike,
    loads: HarmonicLoads,
    xi: ArrayLike,
    *,
    damping: float | ArrayLike | FamilyDamping = 0.0,
    tolerance: float = HARMONIC_TOLERANCE,
    modes: int | Modes | None = None,
    eigensolver: str | EigenSolver = "galerkin",
    mode_tolerance: float = MODE_TOLERANCE,
    extension: bool = False,
) -> tuple[ComplexArray, ...]:
    """Complex amplitudes Ŵ, V̂ over a band of ϖ by the modal series: (n_omega, n_xi) each.

    Undamped sweeps stay finite off the resonances; a grid point on a resonance raises.
    With ``extension=True`` a coupled beam's twist Φ̂ and axial Û follow (zeros for a field
    the beam does not have): (Ŵ, V̂, Φ̂, Û).

    Parameters
    ----------
    beam, ends, loads
        As in :func:`harmonic_response`.
    omegas
        The excitation frequencies ϖ ≥ 0.
    xi
        Stations in [0, 1].
    damping, tolerance, modes, eigensolver, mode_tolerance
        As in :func:`harmonic_response` (modal series).
    extension
        Also return Φ̂ and Û.

    Returns
    -------
    (W, V) or (W, V, Phi, U)
        Complex amplitudes, each (n_omega, n_xi).

    Examples
    --------
    >>> from pretwist import HarmonicPoint
    >>> tip = HarmonicLoads.of(points=(HarmonicPoint(at=1.0, P=1.0),))
    >>> cantilever = Ends.from_restraints(left="clamped", right="free")
    >>> w, v = frequency_response(Beam.uniform(), cantilever, [0.0, 1.0], tip, [1.0])
    >>> w.shape, round(float(w[0, 0].real), 8)
    ((2, 1), 0.33333333)
    """
    w = np.atleast_1d(np.asarray(omegas, dtype=float))
    if w.ndim != 1 or w.size == 0 or not np.all(np.isfinite(w)) or np.any(w < 0):
        raise InvalidInputError("omega", w.tolist()[:8], "finite excitation frequencies >= 0")
    tolerance = check_tolerance(tolerance, PROJECTION_FLOOR, "the modal series")
    structure = Structure(beam, ends)
    boundary = loads.boundary_amplitudes(ends)
    if np.any(boundary != 0):
        check_statically_determinate(structure)
    responses = _modal(structure, w, loads, boundary, damping, tolerance, modes, _Eigen(eigensolver, mode_tolerance))
    x = np.atleast_1d(np.asarray(xi, dtype=float))
    if x.ndim != 1 or not np.all(np.isfinite(x)) or np.any((x < 0) | (x > 1)):
        raise InvalidInputError("xi", np.asarray(xi).tolist(), "stations must be finite and lie in [0, 1]")
    # the shapes once, for every frequency: (n_omega, n_modes) @ (n_modes, n_xi)
    first = responses[0]._evaluate
    assert isinstance(first, ModalEvaluator)
    modal = np.array([r._evaluate.modal for r in responses if isinstance(r._evaluate, ModalEvaluator)])
    fields = [modal @ shape for shape in _shape_fields(first.modes, x, extension)]
    for part in (first.static, first.boundary_field):  # the exact parts, in the evaluator's order
        if part is not None:
            fields = [f + e[None, :] for f, e in zip(fields, _state_fields(part.states(x), extension), strict=True)]
    return tuple(np.asarray(f, dtype=complex) for f in fields)


def _shape_fields(modes: Modes, x: FloatArray, extension: bool) -> list[FloatArray]:
    """The modes' Ŵn, V̂n (and, with ``extension``, Φ̂n, Ûn) at ``x``; (n_modes, n_x) each."""
    w, v = modes.displacements(x)
    return [w, v, *modes.extension(x)] if extension else [w, v]


def _state_fields(states: FloatArray, extension: bool) -> list[FloatArray]:
    """W, V (and, with ``extension``, Φ, U) of states (n, n_x) of the strong form."""
    return [states[0], states[4], *state_extension(states)] if extension else [states[0], states[4]]


def _modal(
    structure: Structure,
    omegas: FloatArray,
    loads: HarmonicLoads,
    boundary: FloatArray,
    damping: float | ArrayLike | FamilyDamping,
    tolerance: float,
    fixed: int | Modes | None,
    eigen: _Eigen,
) -> list[HarmonicResponse]:
    count = _series_count(structure, omegas, fixed)
    check = np.linspace(0.0, 1.0, 41)
    coupled = structure.beam.is_coupled  # its twist and axial motion share the estimates
    exact: _ExactParts | None = None
    modes: Modes | None = None
    history: list[tuple[int, float]] = []  # (count, the tail's estimate) of each try
    while True:
        modes = fixed if isinstance(fixed, Modes) else eigen.modes(structure, count, modes)
        if exact is None:  # the exact parts, once, at the shift the first modes call for
            exact = _ExactParts.solve(structure, modes, omegas, loads, boundary, tolerance, check)
        shift2, static, field, static_check, field_check = exact
        zeta = modal_damping(damping, modes)
        for omega in omegas:
            _resonance_check(modes, float(omega), zeta)
        quadrature = ModalQuadrature.of(structure.beam, modes)  # split at the stations of a table
        force = _modal_force(modes, loads, quadrature)
        # Σᵢ aₙᵢ F̂ᵢ: the mass projection of the boundary field (the shifting functions' at σ = 0)
        a = field.projection(quadrature) if field is not None else np.zeros(count)
        lam = modes.frequencies
        # (n_omega, n_modes) modal amplitudes of (61)–(63)
        denominator = lam[None, :] ** 2 - omegas[:, None] ** 2 + 2j * zeta[None, :] * lam[None, :] * omegas[:, None]
        loads_part = force[None, :] / denominator
        if static is not None:  # mode acceleration: the loads' (shifted) static response is exact,
            loads_part = loads_part - force[None, :] / (lam[None, :] ** 2 + shift2)  # the series the rest
        # u = w − field obeys (K − ϖ²M)u = (ϖ² + σ²) M field: at σ = 0, Eq. (61)'s ϖ² aₙᵢ F̂ᵢ
        modal = loads_part + (omegas[:, None] ** 2 + shift2) * a[None, :] / denominator
        shapes = _shape_fields(modes, check, coupled)  # W, V (and Φ, U) of the modes on the check grid
        # each Λn's own error δΛn moves its term by |∂term/∂Λn| δΛn (Eqs. 61-63 differentiated):
        # near a resonance, where 1/(Λn² − ϖ²) is steep, this is what the answer is uncertain by
        slope = -(force[None, :] + (omegas[:, None] ** 2 + shift2) * a[None, :]) * (
            2 * lam[None, :] + 2j * zeta[None, :] * omegas[:, None]
        ) / denominator**2
        if static is not None:
            slope = slope + 2 * force[None, :] * lam[None, :] / (lam[None, :] ** 2 + shift2) ** 2
        shape_peak = np.max([np.max(np.abs(f), axis=1) for f in shapes], axis=0)
        eigen_error = np.abs(slope) * modes.error_estimate[None, :] @ shape_peak
        # twice the last quarter's contribution: for terms decaying like n⁻⁴ (a point load) the
        # remainder of the series is about 2.3 times the last quarter's share
        quarter = max(2, count // 4)
        tail = np.max([2 * np.max(np.abs(modal[:, -quarter:] @ f[-quarter:]), axis=1) for f in shapes], axis=0)
        # the scale: |W| for a bending beam (as always), every field for a coupled one
        scaled = range(len(shapes)) if coupled else range(1)
        peak = np.max([np.abs(modal @ shapes[k] + static_check[k] + field_check[k]) for k in scaled], axis=0)
        scale = float(np.max(peak)) if peak.size else 0.0
        target = tolerance * max(scale, np.finfo(float).tiny)
        if fixed is not None or np.all(tail <= target):
            break
        history.append((count, float(np.max(tail))))
        needed = predicted_count(history, target)
        # say so once three counts agree it is far out of reach, not after MAX_MODES modes
        if count >= MAX_MODES or (len(history) >= 3 and needed > 2 * MAX_MODES):
            more = f", and would need about {needed} at its rate" if needed > MAX_MODES else ""
            raise ConvergenceError(
                f"the harmonic modal series did not reach {tolerance:g} with {count} modes (its tail "
                f"{float(np.max(tail)):.3g} of {scale:.3g}{more}); pass modes=, use the direct method or loosen it"
            )
        count = min(2 * count, MAX_MODES)
    # the projections f̂ₙ, aₙᵢ are Gauss sums (split at the breakpoints) of shapes accurate to
    # ~1e-13, which a stiff, twisted beam amplifies: the reported estimate has a floor of 1e-10
    # of the peak (see benchmarks/DESIGN_MEASUREMENTS.md)
    floor = PROJECTION_FLOOR * np.max(peak, axis=1) + (static.estimate if static is not None else 0.0)
    floor = floor + (field.estimate if field is not None else 0.0)
    responses = []
    for k, omega in enumerate(omegas):
        responses.append(
            HarmonicResponse(
                omega=float(omega),
                boundary=boundary,
                method="modal",
                modes_used=count,
                truncation_estimate=float(tail[k] + floor[k] + eigen_error[k]),
                fields=field_names(structure.beam),
                _evaluate=ModalEvaluator(modes, modal[k], field, static),
            )  # fmt: skip
        )
    return responses


def _series_count(structure: Structure, omegas: FloatArray, fixed: int | Modes | None) -> int:
    """The first count of the modal series: the given modes', or every mode below 1.5 ϖ and four more
    (at least 12), which the count of modes refuses beyond :data:`MAX_MODES`."""
    if isinstance(fixed, Modes):
        if fixed.beam != structure.beam or fixed.ends != structure.ends:
            raise InvalidInputError(
                "modes", f"{fixed.count} modes of another beam or other ends",
                "modes computed by natural_frequencies for this beam and these ends, or a count",
            )  # fmt: skip
        return fixed.count
    covering = _count_covering(structure, float(np.max(omegas)))
    if covering >= MAX_MODES:
        raise InvalidInputError(
            "omega", float(np.max(omegas)),
            f"an excitation frequency that the first {MAX_MODES} modes cover with a margin (the modal "
            "series needs every mode below 1.5 omega); the direct method (harmonic without --band) reaches further",
        )  # fmt: skip
    return fixed or min(MAX_MODES, max(12, covering + 4))


def _modal_force(modes: Modes, loads: HarmonicLoads, quadrature: ModalQuadrature) -> FloatArray:
    """f̂ₙ = ∫ (Ŵₙ P̂ + V̂ₙ Q̂) dξ + Σ (Ŵₙ P̂ₖ + V̂ₙ Q̂ₖ) at the point loads (Eqs. 61–63); (n_modes,)."""
    xq = quadrature.points
    force = quadrature.load_projection(loads.P(xq), loads.Q(xq))
    for p in loads.points:
        pw, pv = modes.displacements([p.at])
        force = force + pw[:, 0] * p.P + pv[:, 0] * p.Q
    return np.asarray(force)


class _ExactParts(NamedTuple):
    """The parts of the steady response solved exactly beside the series: the loads' static (or
    shifted) response and the boundary inputs' field, at the shift σ², with their fields on
    ``check`` (W, V, and a coupled beam's Φ, U; (fields, n_check) each)."""

    shift2: float
    static: _BoundaryField | None
    field: _BoundaryField | None
    static_check: FloatArray
    field_check: FloatArray

    @classmethod
    def solve(
        cls, structure: Structure, modes: Modes, omegas: FloatArray, loads: HarmonicLoads, boundary: FloatArray,
        tolerance: float, check: FloatArray,
    ) -> _ExactParts:  # fmt: skip
        shift2 = _acceleration_shift(structure, modes, float(np.max(omegas)))
        static, field = None, None
        coupled = structure.beam.is_coupled
        static_check = field_check = np.zeros((4 if coupled else 2, check.size))
        if loads.has_distributed or loads.points:
            static = _static_load_response(structure, loads, tolerance, shift2)
            static_check = np.array(_state_fields(static.states(check), coupled))
        if np.any(boundary != 0):
            field = _BoundaryField.solve(structure, boundary, shift2, tolerance)
            field_check = np.array(_state_fields(field.states(check), coupled))
        return cls(shift2, static, field, static_check, field_check)


def _acceleration_shift(structure: Structure, modes: Modes, omega: float) -> float:
    """σ² of the mode-acceleration form: 0 (the static response, and the closed-form shifting
    functions) for a beam without rigid motions whose first mode is not far below ϖ; else
    max(ϖ², 1), so that no rigid or near-rigid mode enters the exact part with a 1/Λ1² that the
    series must cancel.  The static form loses about (ϖ/Λ1)² of its digits that way: it is kept
    while that is below :data:`_STATIC_LOSS` (1e3, three of the static solution's ~15 digits)."""
    elastic = modes.frequencies[modes.frequencies > 0]
    if not _rigid_count(structure) and elastic.size and omega**2 <= _STATIC_LOSS * float(elastic[0]) ** 2:
        return 0.0
    return max(omega**2, 1.0)


def _rigid_count(structure: Structure) -> int:
    """The rigid motions of the structure: those of bending and a coupled beam's rigid twist and
    axial motion (:func:`pretwist.solvers.transfer.rigid_count`)."""
    from ..solvers.transfer import rigid_count

    return rigid_count(structure)


#: The most digits (as a factor) the static mode-acceleration form may lose to cancellation.
_STATIC_LOSS = 1e3


def _static_load_response(
    structure: Structure, loads: HarmonicLoads, tolerance: float, shift2: float = 0.0
) -> _BoundaryField:
    """The response to the loads' amplitudes P̂, Q̂ and point loads at λ = −σ² (σ² = ``shift2``;
    0 is the static deflection), with its error estimate, for the mode-acceleration form of
    the series: its states ξ ↦ (n, n_xi) (a coupled beam's with Φ and U).

    With it the series' load terms are f̂ₙ [1/(Λn² − ϖ² + 2iζΛnϖ) − 1/(Λn² + σ²)], which fall
    like (ϖ² + σ²)/Λn⁴ times the plain ones: a point load's plain series converges too slowly to
    meet a tight tolerance within the modal cap (see benchmarks/DESIGN_MEASUREMENTS.md).
    At σ² = 0 it is the direct solver at ϖ = 0, to 1e-2 of the tolerance.
    The static deflection of a beam with near-rigid modes (springs of 1e-8) is dominated by
    their 1/Λ² ~ 1e8, which the series must then cancel to the last digits (it cannot);
    at σ² = max(ϖ², 1) the operator K + σ²M is positive definite, and nothing is cancelled.
    """
    from ..solvers._collocation import harmonic_state

    return _BoundaryField(*harmonic_state(structure, -shift2, np.zeros(8), loads, 1e-2 * tolerance))


@dataclass(frozen=True)
class _BoundaryField:
    """A field solved exactly beside the series, as states ξ ↦ (n, n_xi) of the strong form
    (W, W', Mw, Sw, V, V', Mv, Sv, and a coupled beam's Φ, Tφ, U, N) with its error estimate:
    the boundary inputs' part, with boundary values F̂ solving the state equation at λ = −σ²
    (σ² = 0: Σᵢ gᵢ F̂ᵢ, the shifting functions, Eqs. 16–25), or the loads' static response."""

    states: Callable[[FloatArray], FloatArray]
    estimate: float

    @classmethod
    def solve(cls, structure: Structure, boundary: FloatArray, shift2: float, tolerance: float) -> _BoundaryField:
        if shift2 == 0.0 and not structure.beam.is_coupled:  # the shifting functions (closed forms where they exist)
            shifting = shifting_functions(structure.beam, structure.ends)

            def states(x: FloatArray) -> FloatArray:
                v = shifting.evaluate(x)
                rows = [v.g, v.slope, v.gbar, v.slope_bar]
                out = np.zeros((8, np.size(x)))
                out[[STATE_INDEX[name] for name in ("W", "W'", "V", "V'")]] = [boundary @ r for r in rows]
                return out

            return cls(states, float(shifting.error_estimate) * float(np.max(np.abs(boundary))))
        # a coupled beam's static field (σ = 0) and every shifted one: the boundary-value path
        from ..solvers._collocation import boundary_states

        evaluate, estimate = boundary_states(structure, -shift2, boundary, 1e-2 * tolerance)
        return cls(evaluate, estimate)

    def displacements(self, x: FloatArray) -> tuple[FloatArray, FloatArray]:
        y = self.states(np.asarray(x, dtype=float))
        return y[0], y[4]

    def extension(self, x: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Φ and U of the field (zeros for a bending beam)."""
        return state_extension(self.states(np.asarray(x, dtype=float)))

    def projection(self, quadrature: ModalQuadrature) -> FloatArray:
        """Σᵢ aₙᵢ F̂ᵢ: the field's mass product with each mode, end masses included (for a coupled
        beam the full kinetic energy's, with the field's twist and axial motion), (n_modes,)."""
        y = self.states(quadrature.points)
        e = self.states(np.array([0.0, 1.0]))
        phi, u = state_extension(y)
        at_ends = extension_end_values(*state_extension(e))
        bending_ends = end_quantities(e[:, 0], e[:, 1])
        return np.asarray(quadrature.mass_projection(y[0], y[4], bending_ends, phi=phi, u=u, extension_ends=at_ends))


@dataclass(frozen=True)
class ModalEvaluator:
    """The modal series' solution at one ϖ: Σₙ (modal)ₙ (Ŵn, V̂n, Φ̂n, Ûn) plus the exact parts
    (the boundary field and the loads' static response of the mode-acceleration form)."""

    modes: Modes
    modal: ComplexArray
    boundary_field: _BoundaryField | None
    static: _BoundaryField | None = None

    def __call__(self, x: FloatArray) -> tuple[ComplexArray, ComplexArray]:
        w, v = self.modes.displacements(x)
        W, V = self.modal @ w, self.modal @ v
        if self.static is not None:
            sw, sv = self.static.displacements(x)
            W, V = W + sw, V + sv
        if self.boundary_field is not None:
            bw, bv = self.boundary_field.displacements(x)
            W, V = W + bw, V + bv
        return W, V

    def extension(self, x: FloatArray) -> tuple[ComplexArray, ComplexArray]:
        """Φ̂ and Û of a coupled beam (zeros for a bending beam)."""
        phi, u = self.modes.extension(x)
        P, U = self.modal @ phi, self.modal @ u
        for part in (self.static, self.boundary_field):
            if part is not None:
                dp, du = part.extension(x)
                P, U = P + dp, U + du
        return P, U
