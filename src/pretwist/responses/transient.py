"""Forced vibration under time-dependent elastic boundary conditions (Eqs. 15–49).

The paper's solution (Mindlin–Goodman, generalised): the change of variable (15)

    W = w̄ + Σᵢ F̄ᵢ(τ) gᵢ(ξ),    V = v̄ + Σᵢ F̄ᵢ(τ) ḡᵢ(ξ)

moves the boundary inputs into the loads (28), p̄ = P − M Σ F̄ᵢ'' gᵢ, and leaves
homogeneous conditions (29)–(36); w̄, v̄ are expanded in the modes (45) and each
modal coordinate obeys (46)–(48), solved by Duhamel's integral (49).

pretwist evaluates (49) with the F̄'' term integrated by parts (twice; once
more for the damping term), which is exact and removes every derivative of the
inputs.  With aₙᵢ = ∫ M (Ŵₙ gᵢ + V̂ₙ ḡᵢ) dξ and Uₙ = Tₙ + Σᵢ aₙᵢ F̄ᵢ (the projection
of the total displacement on mode n), (46) becomes

    Uₙ'' + 2ζₙΛₙ Uₙ' + Λₙ² Uₙ = fₙ(τ) + Λₙ² Σᵢ aₙᵢ F̄ᵢ + 2ζₙΛₙ Σᵢ aₙᵢ F̄ᵢ'

with fₙ = ∫ (Ŵₙ P + V̂ₙ Q) dξ plus the point loads, and the initial conditions
(47)–(48) become the plain projections of W₀, Ẇ₀.  The solution is then

    W = Σᵢ F̄ᵢ gᵢ  +  Σₙ (Uₙ − Σᵢ aₙᵢ F̄ᵢ) Ŵₙ          (15) with (45)

whose first sum, the quasi-static part, is kept apart in the result.  Dropping
the shifting functions leaves W ≈ Σₙ Uₙ Ŵₙ, the plain modal expansion, which
converges far more slowly; :attr:`Transient.plain_modal` exposes it for
comparison.  Sampled inputs are never differentiated.

A coupled beam (twist Φ and extension U with bending, :mod:`pretwist.model.coupling`) takes the
same steps: its shifting functions solve the coupled static problem (with Φ and U,
:meth:`~pretwist.solvers.statics.GeneralShiftingFunctions.extension`), its modes are the
coupled ones, and every projection aₙᵢ, Uₙ(0) is the full kinetic energy's mass product
(:meth:`~pretwist.solvers.modes.ModalQuadrature.mass_projection`); the loads act on W and V,
and :meth:`Transient.extension` gives Φ and U.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._tables import format_table
from .._values import freeze_arrays
from ..defaults import MODE_TOLERANCE, TRANSIENT_TOLERANCE
from ..errors import ConvergenceError, InvalidInputError, check_tolerance
from ..model.beam import Beam
from ..model.ends import ROTATIONS, Ends, end_quantities
from ..model.excitation import Excitation, InitialConditions
from ..model.structure import Structure
from ..model.timefunctions import TimeFunction
from ..solvers.frequencies import MAX_MODES, EigenSolver, Modes, ModeShapes, natural_frequencies
from ..solvers.modes import ModalQuadrature, extension_end_values, field_names, state_extension
from ..solvers.statics import (
    STATIC_TOLERANCE,
    Shifting,
    ShiftingValues,
    check_statically_determinate,
    end_values,
    shifting_functions,
)
from ..units import Scaling
from . import _duhamel
from ._series import predicted_count
from .damping import FamilyDamping, modal_damping

__all__ = ["Transient", "ResponseFields", "transient_response"]

FloatArray = NDArray[np.float64]

_MAX_INSTANTS = 2_000_000
#: Relative tolerance of the static point-load responses of the mode-acceleration form.
_STATIC_TOLERANCE = STATIC_TOLERANCE
#: the smallest relative tolerance the transient series meets: its modes (to 1e-11 by default) and
#: its Duhamel sums (to 1e-2 of the tolerance) cannot do better
TRANSIENT_TOLERANCE_FLOOR = 1e-10
_REFINEMENT_PASSES = 16  # halvings of the integration grid before the solver gives up


class ResponseFields(ModeShapes):
    """Response on a (τ, ξ) grid: the fields of :class:`~pretwist.solvers.frequencies.ModeShapes` (one
    definition of what a field is), each of shape (n_tau, n_xi) here.

    Examples
    --------
    >>> from pretwist.model.excitation import Excitation
    >>> r = transient_response(Beam.uniform(), Ends.from_restraints(left="clamped", right="hinged"),
    ...                        Excitation.of(F={6: "0.01*tau**2"}), [1.0])
    >>> r.fields(np.array([0.5, 1.0])).W.shape
    (1, 2)
    """

    __slots__ = ()


@dataclass(frozen=True, kw_only=True)
class QuasiStatic:
    """The static shapes of the inputs that the response carries exactly: the shifting
    functions gᵢ, ḡᵢ of the boundary inputs (columns 1–8, zero without them) and, for the
    mode-acceleration form, the static responses to each point load in z and in y
    (columns 9, 10 for the first point, and so on).

    Mindlin–Goodman's change of variable (15) applied to the point loads: with Gₖ the
    static deflection under a unit load at ξₖ, W = Σ Lₖ(τ) Gₖ + w̄, and since
    ∫ M Ŵₙ Gₖ = Ŵₙ(ξₖ)/Λₙ² the modal coordinates Uₙ are unchanged; only the
    reconstruction W = Σ F̄ᵢ gᵢ + Σ Lₖ Gₖ + Σₙ (Uₙ − Σ aₙⱼ inputⱼ) Ŵₙ changes.  The
    series then carries only the dynamic rest, which falls like Λₙ⁻⁴ times the
    plain terms (a point load's plain series converges like N⁻³).
    """

    shifting: Shifting | None
    points: Callable[[FloatArray], FloatArray] | None = field(default=None, compare=False, repr=False)
    point_count: int = 0
    error_estimate: float = 0.0

    @property
    def columns(self) -> int:
        return 8 + 2 * self.point_count

    def evaluate(self, xi: ArrayLike) -> ShiftingValues:
        x = np.atleast_1d(np.asarray(xi, dtype=float))
        parts = []
        if self.shifting is not None:
            parts.append(np.stack(self.shifting.evaluate(x)))  # (8 state, 8, n)
        else:
            parts.append(np.zeros((8, 8, x.size)))
        if self.points is not None:
            parts.append(np.swapaxes(self.points(x), 0, 1)[:8])  # (8 bending states, 2K, n)
        return ShiftingValues(*np.concatenate(parts, axis=1))

    def extension(self, xi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """A coupled beam's twist Φ and axial U of every column, (columns, n_xi) each (zeros for a
        bending beam): the shifting functions' and the point loads' static responses'."""
        x = np.atleast_1d(np.asarray(xi, dtype=float))
        phi, u = (np.zeros((8, x.size)), np.zeros((8, x.size))) if self.shifting is None else self.shifting.extension(x)
        if self.points is not None:
            point_phi, point_u = state_extension(self.points(x))  # (2K, n)
            phi, u = np.concatenate([phi, point_phi]), np.concatenate([u, point_u])
        return phi, u


@dataclass(frozen=True, kw_only=True)
class Transient:
    """The transient response at the instants ``tau``.

    Attributes
    ----------
    tau
        Output instants, shape (n_tau,).
    modes
        The modes used (their count is the truncation).
    modal
        Tₙ(τ) of Eq. (45), shape (n_tau, n_modes).
    inputs
        F̄ᵢ(τ) for the driven inputs, then the point loads Pₖ(τ), Qₖ(τ) of the
        mode-acceleration form; shape (n_tau, ``quasi_static_shapes.columns``)
        (zero columns for the inputs not driven).
    projection, projection_rate
        Uₙ(τ) and Uₙ'(τ), the modal projection of the total displacement and
        its rate, (n_tau, n_modes).
    participation
        aₙᵢ = ∫ M (Ŵₙ gᵢ + V̂ₙ ḡᵢ) dξ, and the same of the point loads' static
        responses, shape (n_modes, ``quasi_static_shapes.columns``).
    quasi_static_shapes
        The shapes of the inputs carried exactly (:class:`QuasiStatic`).
    truncation_estimate
        Estimated max-norm error of W, V from truncating the modal series: twice
        the largest contribution, over a 41-point check grid and all instants, of
        the last quarter of the modes used.
    integration_estimate
        Bound on the max-norm error of W, V from the time integration (the
        forcing's interpolation error over each interval).
    convergence
        (modes, truncation estimate) for each mode count tried.

    Examples
    --------
    >>> from pretwist.model.excitation import Excitation
    >>> r = transient_response(Beam.uniform(), Ends.from_restraints(left="clamped", right="hinged"),
    ...                        Excitation.of(F={6: "0.01*tau**2"}), [1.0, 3.0])
    >>> np.round(r.displacements(np.array([1.0]))[0][:, 0], 10), bool(r.truncation_estimate < 1e-6)
    (array([0.01, 0.09]), True)
    """

    beam: Beam
    ends: Ends
    tau: FloatArray
    modes: Modes
    shifting: Shifting | None
    quasi_static_shapes: QuasiStatic
    modal: FloatArray
    projection: FloatArray
    projection_rate: FloatArray
    inputs: FloatArray
    input_functions: tuple[tuple[int, float, TimeFunction | None, float, TimeFunction | None], ...]
    participation: FloatArray
    truncation_estimate: float
    integration_estimate: float
    convergence: tuple[tuple[int, float], ...]
    grid_tolerance: float = 0.0  # the integration grid's relative target that met the estimate

    def __post_init__(self) -> None:
        freeze_arrays(self)  # results are values: read-only arrays

    def fields(self, xi: ArrayLike) -> ResponseFields:
        """W, V with slopes, moments and shears at the stations ``xi``: (n_tau, n_xi) each."""
        x = _stations(xi)
        s = self.modes.shapes(x)
        total = [self.modal @ getattr(s, name) for name in ModeShapes._fields]
        if self._has_quasi_static:
            q = self.quasi_static_shapes.evaluate(x)
            quasi = [q.g, q.gbar, q.slope, q.slope_bar, q.moment, q.moment_bar, q.shear, q.shear_bar]
            total = [t + self.inputs @ part for t, part in zip(total, quasi, strict=True)]
        return ResponseFields(*total)

    def displacements(self, xi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """W, V only (cheaper than :meth:`fields`); (n_tau, n_xi) each."""
        x = _stations(xi)
        w, v = self.modes.displacements(x)
        w, v = self.modal @ w, self.modal @ v
        if self._has_quasi_static:
            q = self.quasi_static_shapes.evaluate(x)
            w, v = w + self.inputs @ q.g, v + self.inputs @ q.gbar
        return w, v

    @property
    def _has_quasi_static(self) -> bool:
        return self.shifting is not None or self.quasi_static_shapes.point_count > 0

    def extension(self, xi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """A coupled beam's twist Φ and axial U at the stations ``xi``: (n_tau, n_xi) each, zeros
        for a field the beam does not have.  Φ = Σ F̄ᵢ Φ(gᵢ) + Σₙ (Uₙ − Σ aₙᵢ F̄ᵢ) Φ̂ₙ, as W."""
        x = _stations(xi)
        phi, u = self.modes.extension(x)
        phi, u = self.modal @ phi, self.modal @ u
        if self._has_quasi_static:
            q_phi, q_u = self.quasi_static_shapes.extension(x)
            phi, u = phi + self.inputs @ q_phi, u + self.inputs @ q_u
        return phi, u

    @property
    def field_names(self) -> tuple[str, ...]:
        """The displacement fields: ("W", "V"), with "Phi" (and "U") for a coupled beam."""
        return field_names(self.beam)

    def _columns(self, x: FloatArray) -> dict[str, FloatArray]:
        """Every displacement field at ``x`` by name, (n_tau, n_xi) each."""
        w, v = self.displacements(x)
        out = {"W": w, "V": v}
        if self.beam.is_coupled:
            out["Phi"], out["U"] = self.extension(x)
        return {name: out[name] for name in self.field_names}

    def velocities(self, xi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Ẇ, V̇ at the stations ``xi``: (n_tau, n_xi) each.

        Ẇ = Σ F̄ᵢ' gᵢ + Σ (Uₙ' − Σ aₙᵢ F̄ᵢ') Ŵₙ (the point loads' static responses
        among the gᵢ), so it needs F̄ᵢ': exact for expressions, the interpolant's
        slope for a series, and the given derivative for a callable.
        """
        x = _stations(xi)
        columns = self.quasi_static_shapes.columns
        rate = _combined_inputs(self.input_functions, lambda f: f.derivative(1, self.tau), columns, self.tau.size).T
        w, v = self.modes.displacements(x)
        modal_rate = self.projection_rate - rate @ self.participation.T
        wd, vd = modal_rate @ w, modal_rate @ v
        if self._has_quasi_static:
            q = self.quasi_static_shapes.evaluate(x)
            wd, vd = wd + rate @ q.g, vd + rate @ q.gbar
        return wd, vd

    def quasi_static(self, xi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The quasi-static part Σ F̄ᵢ gᵢ, Σ F̄ᵢ ḡᵢ of W, V (with the point loads' static
        responses in the mode-acceleration form): (n_tau, n_xi) each."""
        x = _stations(xi)
        if not self._has_quasi_static:
            zero = np.zeros((self.tau.size, x.size))
            return zero, zero.copy()
        q = self.quasi_static_shapes.evaluate(x)
        return self.inputs @ q.g, self.inputs @ q.gbar

    def plain_modal(self, xi: ArrayLike, count: int | None = None) -> tuple[FloatArray, FloatArray]:
        """W, V of the plain modal expansion Σ Uₙ Ŵₙ (no shifting functions), first ``count`` modes."""
        w, v = self.modes.displacements(_stations(xi))
        n = self.modes.count if count is None else count
        return self.projection[:, :n] @ w[:n], self.projection[:, :n] @ v[:n]

    def to_table(self, xi: ArrayLike, *, scaling: Scaling | None = None, note: str = "") -> str:
        """W, V at every instant and station as text, in seconds and metres for an SI ``scaling``,
        under the mode count, the estimates and ``note`` (how it was damped): what ``pretwist
        response`` prints."""
        x = _stations(xi)
        columns = self._columns(x)
        unit = 1.0 if scaling is None else scaling.length
        units = {name: 1.0 if name == "Phi" else unit for name in columns}  # the twist in radians
        times = self.tau if scaling is None else scaling.seconds(self.tau)
        lines = [
            f"transient response: {self.modes.count} modes, truncation estimate {self.truncation_estimate:.2g}, "
            f"time-integration estimate {self.integration_estimate:.2g}",
            note,
            "",
        ]
        rows = [
            [t, p * unit, *(columns[name][i, j] * units[name] for name in columns)]
            for i, t in enumerate(times)
            for j, p in enumerate(x)
        ]
        si = ["Phi (rad)" if name == "Phi" else f"{name} (m)" for name in columns]
        header = ["tau", "xi", *columns] if scaling is None else ["t (s)", "x (m)", *si]
        lines.append(format_table(header, rows))
        return "\n".join(lines)

    def to_dict(self, xi: ArrayLike) -> dict[str, object]:
        """W, V (and a coupled beam's Phi, U) at ``xi`` and every instant, (n_tau, n_xi): what
        ``pretwist response --json`` prints."""
        x = _stations(xi)
        return {"xi": x, "tau": self.tau, **self._columns(x)}


def _stations(xi: ArrayLike) -> FloatArray:
    x = np.atleast_1d(np.asarray(xi, dtype=float))
    if x.ndim != 1 or not np.all(np.isfinite(x)) or np.any((x < 0) | (x > 1)):
        raise InvalidInputError("xi", np.asarray(xi).tolist(), "stations must be finite and lie in [0, 1]")
    return x


def _instants(tau: ArrayLike) -> FloatArray:
    t = np.atleast_1d(np.asarray(tau, dtype=float))
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)):
        raise InvalidInputError("tau", np.asarray(tau).tolist(), "a non-empty list of finite instants")
    if np.any(t < 0):
        raise InvalidInputError("tau", float(t[t < 0][0]), "instants must be >= 0 (the motion starts at tau = 0)")
    if np.any(np.diff(t) <= 0):
        raise InvalidInputError("tau", t.tolist()[:10], "instants must increase strictly")
    if t.size > _MAX_INSTANTS:
        raise InvalidInputError("tau", f"{t.size} instants", f"at most {_MAX_INSTANTS}")
    return t


def _check_modes_match(modes: Modes, beam: Beam, ends: Ends) -> None:
    """Refuse modes computed for another beam or other ends."""
    if modes.beam != beam or modes.ends != ends:
        raise InvalidInputError(
            "modes", f"{modes.count} modes of another beam or other ends",
            "modes computed by natural_frequencies for this beam and these ends, or a count",
        )  # fmt: skip


def transient_response(
    beam: Beam,
    ends: Ends,
    excitation: Excitation,
    tau: ArrayLike,
    *,
    initial: InitialConditions | None = None,
    modes: int | Modes | None = None,
    tolerance: float = TRANSIENT_TOLERANCE,
    damping: float | ArrayLike | FamilyDamping = 0.0,
    eigensolver: str | EigenSolver = "galerkin",
    mode_tolerance: float = MODE_TOLERANCE,
) -> Transient:
    """Solve the forced vibration problem (3)–(14) at the instants ``tau``.

    Parameters
    ----------
    excitation
        Boundary inputs, distributed and point loads.
    tau
        Output instants, increasing, ≥ 0.
    initial
        Initial displacements and velocities (default: at rest, undeformed).
    modes
        Modes already computed by :func:`~pretwist.solvers.frequencies.natural_frequencies` for this
        beam and these ends (reused as they are), or a number of modes.  ``None``
        (default) chooses it: from 12 modes, the count grows (doubling, then to the
        count the estimates' measured rate of decay predicts) until the truncation
        estimate is below ``tolerance`` times the largest magnitude of W or V, or raises
        :class:`~pretwist.errors.ConvergenceError`.
    tolerance
        Relative accuracy target of the modal truncation and, a hundred times
        tighter, of the time integration; the integration grid is refined until
        its estimate meets that, or :class:`~pretwist.errors.ConvergenceError` is raised.
    damping
        Modal damping ratio ζₙ, one for all modes or one per mode (the paper: 0).
    eigensolver, mode_tolerance
        The ``method`` and ``tolerance`` of :func:`~pretwist.solvers.frequencies.natural_frequencies`
        when the modes are computed here; a count raised by the automatic choice
        starts from the modes of the last one (``start=``).

    Returns
    -------
    Transient
        The displacements, fields and quasi-static part at any stations and the instants
        ``tau`` (and a coupled beam's twist and axial motion, :meth:`Transient.extension`), with
        the truncation and time-integration estimates.

    Examples
    --------
    Example 1 of the paper (Table 1): a clamped–hinged uniform beam whose hinge
    moves as F6 = 0.01 τ².

    >>> ends = Ends.from_restraints(left="clamped", right="hinged")
    >>> r = transient_response(Beam.uniform(), ends, Excitation.of(F={6: "0.01*tau**2"}), [1.0, 3.0, 5.0])
    >>> np.round(r.fields([1.0]).W[:, 0], 4)
    array([0.01, 0.09, 0.25])
    """
    t = _instants(tau)
    initial = initial or InitialConditions()
    excitation.check_against(ends)
    tolerance = check_tolerance(tolerance, TRANSIENT_TOLERANCE_FLOOR, "the transient series")
    structure = Structure(beam, ends)
    shifting = None
    if excitation.has_boundary_inputs:
        check_statically_determinate(structure)  # the shifting functions must exist
        shifting = shifting_functions(beam, ends)
    quasi = _quasi_static(structure, excitation, shifting)
    if isinstance(modes, Modes):
        _check_modes_match(modes, beam, ends)
        return _solve(beam, ends, excitation, initial, t, modes, quasi, tolerance, damping, ())

    def computed(count: int, start: Modes | None = None) -> Modes:
        return natural_frequencies(beam, ends, count, method=eigensolver, tolerance=mode_tolerance, start=start)

    if modes is not None:
        if isinstance(modes, bool) or not isinstance(modes, int | np.integer) or not 1 <= modes <= MAX_MODES:
            raise InvalidInputError("modes", modes, f"a whole number of modes from 1 to {MAX_MODES}")
        return _solve(beam, ends, excitation, initial, t, computed(int(modes)), quasi, tolerance, damping, ())
    history: list[tuple[int, float]] = []
    count = 12
    grid: float | None = None  # the grid target the last count needed: the next starts there
    last: Modes | None = None
    while True:
        last = computed(count, last)
        result = _solve(beam, ends, excitation, initial, t, last, quasi, tolerance, damping, tuple(history), grid)
        grid = result.grid_tolerance
        history.append((count, result.truncation_estimate))
        scale = _response_scale(result)
        if result.truncation_estimate <= tolerance * max(scale, np.finfo(float).tiny):
            return Transient(**{**result.__dict__, "convergence": tuple(history)})
        target = tolerance * max(scale, np.finfo(float).tiny)
        needed = predicted_count(history, target)
        # say so once three counts agree it is far out of reach, not after MAX_MODES modes
        if count >= MAX_MODES or (len(history) >= 3 and needed > 2 * MAX_MODES):
            more = f", and would need about {needed} at its rate" if needed > MAX_MODES else ""
            why = _start_jump(excitation, initial, t)
            raise ConvergenceError(
                f"the modal series did not reach {tolerance:g} relative with {count} modes "
                f"(estimate {result.truncation_estimate:.3g} of {scale:.3g}{more}){why}; "
                "pass modes= or a looser tolerance"
            )
        count = _next_count(history, target)


_InputSpec = tuple[int, float, TimeFunction | None, float, TimeFunction | None]


def _combined_inputs(
    specs: Sequence[_InputSpec], value: Callable[[TimeFunction], FloatArray], columns: int, n: int
) -> FloatArray:
    """F̄ᵢ = γᵢ₁ Fᵢ + γᵢ₂ F*ᵢ (Eq. 13) of the inputs (i, γᵢ₁, Fᵢ, γᵢ₂, F*ᵢ), each function read
    through ``value`` (its values or its rate at n instants); (columns, n)."""
    out = np.zeros((columns, n))
    for i, g1, f, g2, fstar in specs:
        if f is not None:
            out[i - 1] += g1 * value(f)
        if fstar is not None:
            out[i - 1] += g2 * value(fstar)
    return out


def _quasi_static(structure: Structure, excitation: Excitation, shifting: Shifting | None) -> QuasiStatic:
    """The shifting functions and, unless the beam can move rigidly (no static response),
    the static responses to unit point loads in z and y at each point load's station."""
    from ..solvers.transfer import rigid_count  # with a coupled beam's rigid twist and axial motion

    if not excitation.points or rigid_count(structure):
        return QuasiStatic(shifting=shifting)
    from ..solvers._collocation import static_point_states

    units = [(p.at, 1.0, 0.0) if plane == 0 else (p.at, 0.0, 1.0) for p in excitation.points for plane in (0, 1)]
    states, estimate = static_point_states(structure, units, _STATIC_TOLERANCE)
    return QuasiStatic(
        shifting=shifting, points=states, point_count=len(excitation.points), error_estimate=float(np.max(estimate))
    )


def _end_values(shapes: QuasiStatic) -> FloatArray:
    """The boundary quantities i = 1..8 of every column of the quasi-static shapes; (8, columns)."""
    return end_values(shapes.evaluate(np.array([0.0, 1.0])))


def _extension_end_values(shapes: QuasiStatic) -> FloatArray:
    """(Φ(0), U(0), Φ(1), U(1)) of every column of the quasi-static shapes; (4, columns)."""
    return extension_end_values(*shapes.extension(np.array([0.0, 1.0])))


def _initial_end_values(beam: Beam, initial: InitialConditions, *, rate: bool) -> FloatArray | None:
    """W0, V0 (or their rates) at the ends, for the end masses' share of the initial projections;
    their slopes enter with the rotary inertias, which such initial conditions do not take yet."""
    if not beam.has_end_masses:
        return None
    w, v = (initial.W0_rate, initial.V0_rate) if rate else (initial.W0, initial.V0)
    inertia = beam.end_mass_matrix()[ROTATIONS]
    if np.any(inertia) and not (w.is_zero and v.is_zero):
        raise InvalidInputError(
            "initial", "with rotary end inertias", "initial conditions on a beam whose end masses have rotary "
            "inertia are not taken yet (their slopes would be needed); give inertia = 0 or start at rest",
        )  # fmt: skip
    at = np.array([0.0, 1.0])
    states = np.zeros((2, 8))  # the fields as states y (W, ·, ·, ·, V, ...) at both ends; slopes not taken
    states[:, 0], states[:, 4] = w(at), v(at)
    return end_quantities(states[0], states[1])


def _start_jump(excitation: Excitation, initial: InitialConditions, t: FloatArray) -> str:
    """Why a series converges slowly: boundary inputs that start moving at a finite speed from
    an initial rest jump in velocity, which excites every mode as aₙᵢ F̄ᵢ'(0)/Λn (the series then
    converges like N⁻² at best); the message's hint, or nothing."""
    if not (initial.W0_rate.is_zero and initial.V0_rate.is_zero) or not excitation.F:
        return ""
    for i, f in sorted(excitation.F.items()):
        try:
            rate = float(f.derivative(1, np.array([t[0]]))[0])
        except InvalidInputError:
            continue
        if rate != 0.0:
            return (
                f": F{i} starts moving at a finite rate ({rate:.3g} at tau = {t[0]:g}) from an initial rest, and "
                "that velocity jump excites every mode (the exact series converges like N^-2); start the input "
                "smoothly (e.g. 1 - cos), give the matching initial velocity"
            )
    return ""


def _next_count(history: list[tuple[int, float]], target: float) -> int:
    """The next mode count of the automatic choice: double after the first solve; then
    predicted from the last two estimates, which fall like N^-α (α measured, kept in
    [1, 8]), with a 20% margin, and kept between 1.25× and 4× the last count.

    Each modal solve costs more than in proportion to its count, so aiming at the
    count that meets the target beats doubling past it (see benchmarks/DESIGN_MEASUREMENTS.md).
    """
    count, estimate = history[-1]
    if len(history) < 2 or not (estimate > 0 and history[-2][1] > estimate):
        return min(2 * count, MAX_MODES)
    previous_count, previous_estimate = history[-2]
    alpha = float(np.clip(np.log(previous_estimate / estimate) / np.log(count / previous_count), 1.0, 8.0))
    predicted = 1.2 * count * (estimate / target) ** (1.0 / alpha)
    return int(min(max(np.ceil(predicted), np.ceil(1.25 * count), count + 1), 4 * count, MAX_MODES))


_CHECK = np.linspace(0.0, 1.0, 41)


def _response_scale(result: Transient) -> float:
    """The largest |W|, |V| (and a coupled beam's |Φ|, |U|) on the check grid, at any instant."""
    return float(max(np.max(np.abs(f)) for f in result._columns(_CHECK).values()))


def _solve(
    beam: Beam,
    ends: Ends,
    excitation: Excitation,
    initial: InitialConditions,
    t: FloatArray,
    modes: Modes,
    quasi: QuasiStatic,
    tolerance: float,
    damping: float | ArrayLike | FamilyDamping,
    history: tuple[tuple[int, float], ...],
    grid_tolerance: float | None = None,
) -> Transient:
    """One solve with ``modes``.  ``grid_tolerance`` is the relative interpolation
    target of the integration grid (1e-2·tolerance at first); it is tightened, and the
    solve repeated, until the integration estimate meets 1e-2·tolerance of the response."""
    count = modes.count
    zeta = modal_damping(damping, modes)
    freq = modes.frequencies
    # split at the point loads too: their static responses have a kink in the third derivative there
    quadrature = ModalQuadrature.of(beam, modes, tuple(p.at for p in excitation.points))
    a, specs = _participations(ends, excitation, quasi, quadrature, count)
    columns = quasi.columns

    def inputs(s: FloatArray) -> FloatArray:
        """F̄ᵢ(s) of Eq. (13), then the point loads; (columns, n_s)."""
        return _combined_inputs(specs, lambda f: f(s), columns, s.size)

    a_boundary = a[:, :8]  # the damping of (46) acts on w̄: only the boundary inputs' terms carry it
    lam = -zeta * freq + 1j * freq * np.sqrt(1 - zeta**2)
    kappa = freq**2 + 2 * zeta * freq * lam  # coefficient of aF̄ in the complex forcing
    loads = _load_projection(excitation, modes, quadrature)

    def forcing(s: FloatArray) -> NDArray[np.complex128]:
        return np.asarray(loads(s) + (kappa[:, None] * (a_boundary @ inputs(s)[:8])), dtype=complex)

    xq = quadrature.points
    u0 = quadrature.mass_projection(initial.W0(xq), initial.V0(xq), _initial_end_values(beam, initial, rate=False))
    v0 = quadrature.mass_projection(
        initial.W0_rate(xq), initial.V0_rate(xq), _initial_end_values(beam, initial, rate=True)
    )
    target = 1e-2 * tolerance if grid_tolerance is None else grid_tolerance
    U, Ur, integration, grid = _duhamel_integrals(excitation, t, lam, freq == 0.0, forcing, target)
    fbar0 = a_boundary @ inputs(np.zeros(1))[:8, 0]
    fbar = inputs(t)  # (columns, n_tau)
    free, free_rate = _free_vibration(t, freq, zeta, u0, v0, fbar0)
    U = U + free
    Ur = Ur + free_rate + (2 * zeta * freq)[:, None] * (a_boundary @ fbar[:8])
    modal = (U - a @ fbar).T
    truncation, integration_estimate, scale = _estimates(modes, quasi, modal, fbar, integration)
    wanted = 1e-2 * tolerance * max(scale, np.finfo(float).tiny)
    if integration_estimate > wanted:
        if target > 1e-15:  # the grid's target was relative to the forcing: tighten it in proportion
            # at least 100x: below the grid floor (200 intervals and the instants) a small step
            # leaves the grid as it is, and the solve is repeated for nothing
            tighter = max(target * min(wanted / (4 * integration_estimate), 1e-2), 1e-15)
            return _solve(beam, ends, excitation, initial, t, modes, quasi, tolerance, damping, history, tighter)
        raise ConvergenceError(
            f"the time integration reached {integration_estimate:.3g} (of a response of {scale:.3g}), "
            f"above the target {1e-2 * tolerance:g} relative, after {_REFINEMENT_PASSES} halvings of "
            f"{grid.size - 1} intervals; pass a looser tolerance, or instants of a shorter span"
        )
    shifting = quasi.shifting
    return Transient(
        beam=beam,
        ends=ends,
        tau=t,
        modes=modes,
        shifting=shifting,
        quasi_static_shapes=quasi,
        modal=modal,
        projection=U.T,
        projection_rate=Ur.T,
        inputs=fbar.T,
        input_functions=tuple(specs),
        participation=a,
        truncation_estimate=truncation,
        integration_estimate=integration_estimate,
        convergence=history + ((count, truncation),),
        grid_tolerance=target,
    )


def _participations(
    ends: Ends, excitation: Excitation, quasi: QuasiStatic, quadrature: ModalQuadrature, count: int
) -> tuple[FloatArray, list[_InputSpec]]:
    """aₙᵢ = ∫ M (Ŵₙ gᵢ + V̂ₙ ḡᵢ) dξ (Eq. 63 without ϖ²), and the same of the point loads' static
    shapes, (n_modes, columns); and the inputs (i, γᵢ₁, Fᵢ, γᵢ₂, F*ᵢ) of every column."""
    if quasi.shifting is not None or quasi.point_count:
        g = quasi.evaluate(quadrature.points)
        phi, u = quasi.extension(quadrature.points)  # a coupled beam's twist and axial motion (else zeros)
        a = quadrature.mass_projection(
            g.g.T, g.gbar.T, _end_values(quasi), phi=phi.T, u=u.T, extension_ends=_extension_end_values(quasi)
        )  # (n_modes, columns)
    else:
        a = np.zeros((count, quasi.columns))
    specs: list[_InputSpec] = [(i, *spec) for i, spec in excitation.boundary(ends).items()]
    if quasi.point_count:  # the point loads as inputs of their static shapes, columns 9, 10, ...
        for k, p in enumerate(excitation.points):
            specs += [(9 + 2 * k, 1.0, p.P, 0.0, None), (10 + 2 * k, 1.0, p.Q, 0.0, None)]
    return a, specs


def _load_projection(
    excitation: Excitation, modes: Modes, quadrature: ModalQuadrature
) -> Callable[[FloatArray], FloatArray]:
    """s ↦ fₙ(s): the distributed and point loads projected on the modes; (n_modes, n_s)."""
    xq = quadrature.points
    stations = np.array([p.at for p in excitation.points])
    count = modes.count
    point_w, point_v = (d.T for d in modes.displacements(stations)) if stations.size else (np.zeros((0, count)),) * 2

    def projection(s: FloatArray) -> FloatArray:
        out = np.zeros((count, s.size))
        if not (excitation.P.is_zero and excitation.Q.is_zero):
            out += quadrature.load_projection(
                excitation.P(xq[:, None], s[None, :]), excitation.Q(xq[:, None], s[None, :])
            )
        for k, p in enumerate(excitation.points):
            if not p.P.is_zero:
                out += point_w[k][:, None] * p.P(s)[None, :]
            if not p.Q.is_zero:
                out += point_v[k][:, None] * p.Q(s)[None, :]
        return out

    return projection


def _duhamel_integrals(
    excitation: Excitation, t: FloatArray, lam: NDArray[np.complex128], rigid: NDArray[np.bool_],
    forcing: Callable[[FloatArray], NDArray[np.complex128]], target: float,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:  # fmt: skip
    """Duhamel's integral of the modal forcing (Eq. 50) and its rate at the instants ``t``, on a
    grid refined to ``target``; returns U, U' (n_modes, n_tau), each mode's integration error
    estimate (n_modes,) and the grid.  Rigid modes (λ = 0) integrate twice exactly."""
    count = lam.size
    # integration grid: the output instants, every sample of a series, and a fine base grid
    end = float(t[-1])
    base = np.linspace(0.0, end, 201)  # a floor of 200 intervals; refine_grid splits where needed
    samples = np.array([b for b in excitation.breakpoints() if 0.0 < b < end])
    grid = np.unique(np.concatenate([[0.0], t, base, samples]))
    U = np.zeros((count, t.size))
    Ur = np.zeros((count, t.size))
    integration = np.zeros(count)
    if grid.size > 1:
        grid, values = _duhamel.refine_grid(grid, forcing, target, passes=_REFINEMENT_PASSES)
        c, tail = _duhamel.interval_integrals(lam, grid, values)
        index = np.searchsorted(grid, t)
        elastic = ~rigid
        if np.any(elastic):
            I = _duhamel.accumulate(lam[elastic], grid, c[elastic])[:, index]
            U[elastic] = I.imag / lam[elastic].imag[:, None]
            # dI/dτ = G(τ) + λI, and Im G = 2ζΛΛd Σ a F̄ (the damping term's share)
            Ur[elastic] = (lam[elastic][:, None] * I).imag / lam[elastic].imag[:, None]
            integration[elastic] = np.sum(tail[elastic], axis=1) / lam[elastic].imag
        if np.any(rigid):
            j0, j1 = _duhamel.polynomial_moments(grid, values[rigid].real)
            U[rigid] = t[None, :] * j0[:, index] - j1[:, index]
            Ur[rigid] = j0[:, index]
            integration[rigid] = np.sum(tail[rigid], axis=1) * max(end, 1.0)
    return U, Ur, integration, grid


def _free_vibration(
    t: FloatArray, freq: FloatArray, zeta: FloatArray, u0: FloatArray, v0: FloatArray, fbar0: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """The homogeneous part from U(0) = u0, U'(0) = v0 and the damping term's boundary value
    −2ζΛ a F̄(0) h(τ), and their rates; (n_modes, n_tau) each."""
    rigid = freq == 0.0
    decay = np.exp(np.outer(-zeta * freq, t))
    wd = freq * np.sqrt(1 - zeta**2)
    with np.errstate(divide="ignore", invalid="ignore"):
        h = np.where(rigid[:, None], t[None, :], decay * np.sin(np.outer(wd, t)) / np.where(rigid, 1.0, wd)[:, None])
    cos = decay * np.cos(np.outer(wd, t))
    homogeneous = np.where(
        rigid[:, None],
        u0[:, None] + v0[:, None] * t[None, :],
        u0[:, None] * cos + (v0 + zeta * freq * u0)[:, None] * h,
    )
    # rates: U_h', h'
    sin = decay * np.sin(np.outer(wd, t))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(rigid, 0.0, zeta * freq / np.where(rigid, 1.0, wd))
        h_rate = np.where(rigid[:, None], 1.0, cos - ratio[:, None] * sin)
        stiff = np.where(rigid, 0.0, (zeta * freq * v0 + freq**2 * u0) / np.where(rigid, 1.0, wd))
    homogeneous_rate = np.where(rigid[:, None], v0[:, None], v0[:, None] * cos - stiff[:, None] * sin)
    damping_term = (2 * zeta * freq * fbar0)[:, None]
    return homogeneous - damping_term * h, homogeneous_rate - damping_term * h_rate


def _estimates(
    modes: Modes, quasi: QuasiStatic, modal: FloatArray, fbar: FloatArray, integration: FloatArray
) -> tuple[float, float, float]:
    """The truncation and integration error estimates on the check grid, and the response's peak
    (over W, V and a coupled beam's Φ, U)."""
    count = modes.count
    coupled = modes.beam.is_coupled
    check_w, check_v = modes.displacements(_CHECK)
    shapes = [check_w, check_v, *modes.extension(_CHECK)] if coupled else [check_w, check_v]
    peak = np.max([np.max(np.abs(f), axis=1) for f in shapes], axis=0)
    quarter = max(2, count // 4) if count >= 4 else count
    # twice the last quarter's contribution: the remainder of a series whose terms fall like
    # n⁻⁴ is about 2.3 times the last quarter's share
    truncation = 2 * float(max(np.max(np.abs(modal[:, -quarter:] @ f[-quarter:])) for f in shapes))
    if quasi.point_count:  # the static responses' own error, times the loads
        truncation += quasi.error_estimate * float(np.sum(np.max(np.abs(fbar[8:]), axis=1)))
    integration_estimate = float(np.sum(integration * peak))
    totals = [modal @ f for f in shapes]
    if quasi.shifting is not None or quasi.point_count:
        q = quasi.evaluate(_CHECK)
        exact = [q.g, q.gbar, *quasi.extension(_CHECK)] if coupled else [q.g, q.gbar]
        totals = [total + fbar.T @ part for total, part in zip(totals, exact, strict=True)]
    scale = max(float(np.max(np.abs(total))) for total in totals)
    return truncation, integration_estimate, scale
