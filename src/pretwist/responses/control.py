"""Boundary vibration control (Eqs. 64–66): inputs that hold chosen stations still.

Under harmonic loads, the steady response is linear in the boundary input
amplitudes F̂ᵢ (amplitudes of F̄ᵢ, Eq. 60):

    Ŵ(ξ) = Ŵ_loads(ξ) + Σᵢ F̂ᵢ Wᵢ*(ξ),   V̂(ξ) = V̂_loads(ξ) + Σᵢ F̂ᵢ Vᵢ*(ξ)

with Wᵢ*, Vᵢ* the responses to a unit F̂ᵢ (Eq. 62).  Holding Ŵ = V̂ = 0 at k
stations gives 2k linear conditions (64) on the chosen inputs:

* as many inputs as conditions: the square solve of Eqs. (65)–(66);
* fewer inputs than conditions: the least-squares inputs (the residual is reported);
* more inputs than conditions: the minimum-norm inputs (said in ``kind``).

Choices that cannot work are refused with the reason: a condition no chosen
input can move (for example V at a station of an untwisted beam driven only by
z-plane inputs), or a system so ill-conditioned that the inputs would be
meaningless.  :func:`search_controls` ranks every admissible subset by effort.

A coupled beam (twist and extension, :mod:`pretwist.model.coupling`) is controlled the same way,
through its coupled harmonic responses: the conditions hold its W and V at the stations (its
twist and axial motion are not held; :meth:`Control.extension` reports them).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, replace
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._tables import format_table
from .._values import freeze_arrays
from ..errors import InvalidInputError
from ..model.beam import Beam
from ..model.ends import Ends
from ..model.excitation import HarmonicLoads
from .harmonic import HarmonicResponse, ModalEvaluator, harmonic_response

__all__ = ["Control", "control", "search_controls"]

FloatArray = NDArray[np.float64]
_MAX_CONDITION = 1e10


@dataclass(frozen=True, kw_only=True)
class Control:
    """Control inputs and the controlled response.

    Attributes
    ----------
    inputs
        F̂ᵢ for each chosen input i (amplitudes of F̄ᵢ).
    condition_number
        2-norm condition number of the influence matrix of Eq. (65)/(66).
    kind
        "exact" (square), "least-squares" or "minimum-norm".
    residual
        Largest magnitude of Ŵ or V̂ left at the stations (0 up to round-off unless least-squares).
    effort
        ‖F̂‖₂.

    Examples
    --------
    >>> from pretwist.model.excitation import HarmonicLoads, HarmonicPoint
    >>> tip = HarmonicLoads.of(points=(HarmonicPoint(at=1.0, P=1.0),))
    >>> c = control(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), 1.0, tip, [1.0], [2, 4])
    >>> sorted(c.inputs), bool(abs(c.amplitudes([1.0])[0][0]) < 1e-12)
    ([2, 4], True)
    """

    stations: tuple[float, ...]
    inputs: dict[int, float]
    condition_number: float
    kind: Literal["exact", "least-squares", "minimum-norm"]
    residual: float
    effort: float
    uncontrolled: HarmonicResponse
    influence: tuple[HarmonicResponse, ...]

    def __post_init__(self) -> None:
        freeze_arrays(self)  # results are values: read-only arrays

    def amplitudes(self, xi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Controlled Ŵ, V̂ at ``xi`` (real parts; the method is undamped)."""
        w, v = self.uncontrolled.amplitudes(xi)
        for (_, value), response in zip(self.inputs.items(), self.influence, strict=True):
            dw, dv = response.amplitudes(xi)
            w, v = w + value * dw, v + value * dv
        return np.asarray(w.real, dtype=float), np.asarray(v.real, dtype=float)

    def extension(self, xi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """A coupled beam's controlled twist Φ̂ and axial Û at ``xi`` (zeros for a field it does not
        have): the same combination of the uncontrolled and unit responses as :meth:`amplitudes`."""
        phi, u = self.uncontrolled.extension(xi)
        for (_, value), response in zip(self.inputs.items(), self.influence, strict=True):
            dphi, du = response.extension(xi)
            phi, u = phi + value * dphi, u + value * du
        return np.asarray(phi.real, dtype=float), np.asarray(u.real, dtype=float)

    def _columns(self, x: FloatArray) -> dict[str, FloatArray]:
        """The controlled fields at ``x`` by name: W, V, and a coupled beam's Phi (and U)."""
        w, v = self.amplitudes(x)
        out = {"W": w, "V": v}
        fields = self.uncontrolled.fields
        if len(fields) > 2:
            out["Phi"], out["U"] = self.extension(x)
        return {name: out[name] for name in fields}

    def to_table(self, xi: ArrayLike, omega: float) -> str:
        """The inputs, their conditioning and the controlled Ŵ, V̂ (and a coupled beam's Φ̂, Û) at
        ``xi`` as text: what ``pretwist control`` prints."""
        x = np.atleast_1d(np.asarray(xi, dtype=float))
        columns = self._columns(x)
        lines = [f"control at omega = {omega:g}: {self.kind}, condition number {self.condition_number:.4g}, "
                 f"residual {self.residual:.2g}"]  # fmt: skip
        lines += [f"  F^{i} = {value:.10g}" for i, value in self.inputs.items()]
        rows = [[p, *(f[j] for f in columns.values())] for j, p in enumerate(x)]
        lines += ["", format_table(["xi", *columns], rows)]
        return "\n".join(lines)

    def to_dict(self, xi: ArrayLike) -> dict[str, object]:
        """The inputs, their conditioning and the controlled Ŵ, V̂ at ``xi``: what
        ``pretwist control --json`` prints."""
        x = np.atleast_1d(np.asarray(xi, dtype=float))
        out: dict[str, object] = {
            "inputs": {str(i): value for i, value in self.inputs.items()},
            "condition_number": self.condition_number, "kind": self.kind, "residual": self.residual,
            "xi": x, **self._columns(x),
        }  # fmt: skip
        if self.kind == "minimum-norm":
            out["note"] = "more inputs than conditions: these are the minimum-norm inputs"
        if self.kind == "least-squares":
            out["note"] = "fewer inputs than conditions: these are the least-squares inputs; see residual"
        return out


def _check_choice(stations: ArrayLike, inputs: ArrayLike) -> tuple[tuple[float, ...], tuple[int, ...]]:
    st = tuple(float(x) for x in np.atleast_1d(np.asarray(stations, dtype=float)))
    if not st or len(st) > 4:
        raise InvalidInputError("zero_at", list(st), "one to four stations (four stations use all eight inputs)")
    for x in st:
        if not np.isfinite(x) or not 0.0 <= x <= 1.0:
            raise InvalidInputError("zero_at", x, "stations must lie in [0, 1]")
    if len(set(st)) != len(st):
        raise InvalidInputError("zero_at", list(st), "stations must be distinct")
    raw = np.atleast_1d(np.asarray(inputs))
    chosen = []
    for i in raw:
        if isinstance(i, bool | np.bool_) or float(i) != int(float(i)) or not 1 <= int(float(i)) <= 8:
            raise InvalidInputError("inputs", i, "input indices 1..8 (the paper's numbering)")
        chosen.append(int(float(i)))
    if not chosen:
        raise InvalidInputError("inputs", [], "at least one input")
    if len(set(chosen)) != len(chosen):
        raise InvalidInputError("inputs", chosen, "inputs must be distinct")
    return st, tuple(chosen)


def control(
    beam: Beam,
    ends: Ends,
    omega: float,
    loads: HarmonicLoads,
    stations: ArrayLike,
    inputs: ArrayLike,
    **options: Any,
) -> Control:
    """The inputs ``inputs`` (indices 1..8) that make Ŵ = V̂ = 0 at ``stations`` (Eqs. 64–66).

    The loads' own boundary amplitudes, if any, stay applied.  Responses come from the
    exact direct solution by default; ``options`` are those of
    :func:`~pretwist.responses.harmonic.harmonic_response` (``method="modal"`` with ``modes=``
    computed Modes or a count, ``tolerance``, ``eigensolver``, ``mode_tolerance``),
    applied to the uncontrolled and to every unit response.

    Parameters
    ----------
    beam, ends
        The beam and its end restraints.
    omega
        The excitation frequency ϖ.
    loads
        The harmonic loads whose response is to be cancelled.
    stations
        One to four stations ξ to hold still.
    inputs
        The boundary inputs i (1..8) to use.
    **options
        Passed to :func:`~pretwist.responses.harmonic.harmonic_response`.

    Returns
    -------
    Control
        The inputs F̂ᵢ, the condition number and residual, and the controlled response.

    Examples
    --------
    A unit tip force on a uniform cantilever at ϖ = 1: the root translation F̂2 that holds the tip
    still, a little under the static tip deflection 1/3 that a rigid translation would cancel (V is
    not loaded, so F̂4 = 0).

    >>> from pretwist.model.excitation import HarmonicLoads, HarmonicPoint
    >>> tip = HarmonicLoads.of(points=(HarmonicPoint(at=1.0, P=1.0),))
    >>> c = control(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), 1.0, tip, [1.0], [2, 4])
    >>> round(c.inputs[2], 6), round(c.inputs[4], 12)
    (-0.318469, 0.0)
    """
    st, chosen = _check_choice(stations, inputs)
    base, units = _responses(beam, ends, omega, loads, chosen, options)
    return _solve(st, chosen, base, units)


_OPTIONS = ("method", "tolerance", "modes", "eigensolver", "mode_tolerance")


def _responses(
    beam: Beam, ends: Ends, omega: float, loads: HarmonicLoads, chosen: tuple[int, ...], options: dict[str, Any]
) -> tuple[HarmonicResponse, dict[int, HarmonicResponse]]:
    """The uncontrolled response and the unit responses of ``chosen``.

    With the modal method and a count chosen for the tolerance, the unit responses
    reuse the uncontrolled one's modes; one whose truncation estimate misses the
    tolerance with them is solved again with its own count.
    """
    unknown = sorted(set(options) - set(_OPTIONS))
    if unknown:
        raise InvalidInputError("options", unknown, f"options of harmonic_response: {', '.join(_OPTIONS)}")
    base = harmonic_response(beam, ends, omega, loads, **options)
    automatic = options.get("method", "direct") == "modal" and options.get("modes") is None
    if not automatic:
        return base, {i: _unit_response(beam, ends, omega, i, options) for i in chosen}
    assert isinstance(base._evaluate, ModalEvaluator)
    shared = {**options, "modes": base._evaluate.modes}
    tolerance = float(options.get("tolerance", 1e-8))
    units = {}
    for i in chosen:
        unit = _unit_response(beam, ends, omega, i, shared)
        w, v = unit.amplitudes(_CHECK)
        peak = float(max(np.max(np.abs(w)), np.max(np.abs(v))))
        if unit.truncation_estimate > tolerance * max(peak, np.finfo(float).tiny):
            unit = _unit_response(beam, ends, omega, i, options)
        units[i] = unit
    return base, units


_CHECK = np.linspace(0.0, 1.0, 41)


def _solve(
    st: tuple[float, ...], chosen: tuple[int, ...], base: HarmonicResponse, units: dict[int, HarmonicResponse]
) -> Control:
    influence = tuple(units[i] for i in chosen)
    x = np.array(st)
    w0, v0 = base.amplitudes(x)
    rows = np.concatenate([w0.real, v0.real])
    matrix = np.column_stack(
        [np.concatenate([r.amplitudes(x)[0].real, r.amplitudes(x)[1].real]) for r in influence]
    )  # (2k, m)
    scale = float(np.max(np.abs(matrix))) if matrix.size else 0.0
    names = [f"W({s:g})" for s in st] + [f"V({s:g})" for s in st]
    for r, name in enumerate(names):
        if scale == 0.0 or np.max(np.abs(matrix[r])) <= 1e-12 * scale:
            raise InvalidInputError(
                "inputs", list(chosen), f"no chosen input moves {name}, so it cannot be held at zero; choose others"
            )
    singular = np.linalg.svd(matrix, compute_uv=False)
    condition = float(singular[0] / singular[-1]) if singular[-1] > 0 else float("inf")
    if condition > _MAX_CONDITION:
        raise InvalidInputError(
            "inputs", list(chosen),
            f"ill-posed: the influence matrix has condition number {condition:.3g} > {_MAX_CONDITION:g}; "
            "these inputs cannot hold these stations independently",
        )  # fmt: skip
    m, k2 = matrix.shape[1], matrix.shape[0]
    solution, *_ = np.linalg.lstsq(matrix, -rows, rcond=None)
    kind: Literal["exact", "least-squares", "minimum-norm"] = (
        "exact" if m == k2 else "least-squares" if m < k2 else "minimum-norm"
    )
    result = Control(
        stations=st,
        inputs={i: float(v) for i, v in zip(chosen, solution, strict=True)},
        condition_number=condition,
        kind=kind,
        residual=0.0,
        effort=float(np.linalg.norm(solution)),
        uncontrolled=base,
        influence=influence,
    )
    w, v = result.amplitudes(x)
    return replace(result, residual=float(max(np.max(np.abs(w)), np.max(np.abs(v)))))


def _unit_response(
    beam: Beam, ends: Ends, omega: float, i: int, options: dict[str, Any] | None = None
) -> HarmonicResponse:
    """The response W_i*, V_i* to a unit F̂ᵢ (the amplitude of F̄ᵢ), Eq. (62)."""
    beta = ends.beta[i - 1]
    # F̄ = γ1 F + γ2 F*: a unit F̄ is F = 1/γ1 for a restrained quantity, F* = 1/γ2 for a free one
    if np.isinf(beta) or beta > 0:
        loads = HarmonicLoads.of(F={i: 1.0 / float(ends.gamma1[i - 1])})
    else:
        loads = HarmonicLoads.of(Fstar={i: 1.0 / float(ends.gamma2[i - 1])})
    return harmonic_response(beam, ends, omega, loads, **(options or {}))


def search_controls(
    beam: Beam, ends: Ends, omega: float, loads: HarmonicLoads, stations: ArrayLike, **options: Any
) -> list[Control]:
    """Every subset of 2k inputs that holds the k stations exactly, ranked by effort ‖F̂‖₂.

    The uncontrolled and the eight unit responses are solved once and shared; ``options``
    as in :func:`control`.

    Parameters
    ----------
    beam, ends, omega, loads, stations, **options
        As in :func:`control`.

    Returns
    -------
    list of Control
        Every exact subset of inputs, cheapest (smallest ‖F̂‖₂) first.

    Examples
    --------
    >>> from pretwist.model.excitation import HarmonicLoads, HarmonicPoint
    >>> tip = HarmonicLoads.of(points=(HarmonicPoint(at=1.0, P=1.0),))
    >>> best = search_controls(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), 1.0, tip, [1.0])[0]
    >>> sorted(best.inputs), round(best.inputs[2], 6)  # F̂3 = 0: the V plane is not loaded
    ([2, 3], -0.318469)
    """
    st, _ = _check_choice(stations, [1])
    base, units = _responses(beam, ends, omega, loads, tuple(range(1, 9)), options)
    found = []
    for subset in itertools.combinations(range(1, 9), 2 * len(st)):
        try:
            found.append(_solve(st, subset, base, units))
        except InvalidInputError:
            continue
    return sorted(found, key=lambda c: c.effort)
