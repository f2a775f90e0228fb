"""Laws of ξ: the spanwise distributions of rigidity, mass and pretwist.

A :class:`Law` is a real function on ξ ∈ [0, 1], given in one of four forms:

* a number (a constant law);
* an expression string in ``xi`` (parsed by :mod:`pretwist.model.expressions`);
* a Python callable ``f(xi: ndarray) -> ndarray``;
* a table of stations ``(xi_k, value_k)``.

A table is read by one of two :class:`Interpolation` rules, which the table
carries as data:

* ``"linear"`` (the default): piecewise linear between stations, as the blade
  codes (ElastoDyn, BModes) read their station data;
* ``"pchip"``: the shape-preserving piecewise-cubic Hermite interpolant
  (Fritsch–Carlson, :class:`scipy.interpolate.PchipInterpolator`), C¹, which
  never overshoots, so a positive table stays positive.

Either way the stations are *breakpoints*: every solver in pretwist breaks its
panels and elements there, because the law is only C⁰ (linear) or C¹ (PCHIP)
across them, so a kink costs no accuracy.  A table law compares and hashes by
its stations, values and interpolation.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError
from .expressions import Expression, parse_expression

__all__ = ["Interpolation", "Law", "LawKind", "as_law"]

FloatArray = NDArray[np.float64]

#: The most stations a table law may have.  Reading, merging and solving are linear in the
#: stations, the memory growing with them (see benchmarks/DESIGN_MEASUREMENTS.md); a larger table
#: is refused at once instead of exhausting memory.
MAX_STATIONS = 100_000


class Interpolation(enum.Enum):
    """How a table law is read between its stations.

    Examples
    --------
    >>> Interpolation("pchip")
    <Interpolation.PCHIP: 'pchip'>
    """

    LINEAR = "linear"
    PCHIP = "pchip"

    @classmethod
    def parse(cls, value: object, *, field_name: str) -> Interpolation:
        if isinstance(value, Interpolation):
            return value
        if isinstance(value, str):
            for member in cls:
                if member.value == value.strip().lower():
                    return member
        raise InvalidInputError(field_name, value, "'linear' (as the blade codes read stations) or 'pchip'")


class LawKind(enum.Enum):
    """How a :class:`Law` was given.

    Examples
    --------
    >>> as_law("1 - 0.1*xi").kind
    <LawKind.EXPRESSION: 'expression'>
    """

    CONSTANT = "constant"
    EXPRESSION = "expression"
    CALLABLE = "callable"
    TABLE = "table"


@dataclass(frozen=True, kw_only=True)
class Law:
    """A real function of ξ ∈ [0, 1].

    Attributes
    ----------
    kind
        How the law was given.
    description
        A short human-readable form (the expression text, the constant, ...).
    breakpoints
        Interior points of (0, 1) where the law may be non-smooth, sorted.

    Examples
    --------
    >>> law = as_law("1 - 0.1*xi")
    >>> law(np.array([0.0, 1.0]))
    array([1. , 0.9])
    >>> as_law({"xi": [0, 0.5, 1], "value": [1, 2, 4]}).breakpoints
    (0.5,)
    """

    kind: LawKind
    description: str
    breakpoints: tuple[float, ...] = ()
    stations: tuple[float, ...] = ()
    values: tuple[float, ...] = ()
    interpolation: Interpolation | None = None
    #: What a callable law was made from (compared by identity, pickled by reference);
    #: None for the other kinds, which are compared and rebuilt from their data.
    source: Callable[[FloatArray], Any] | None = field(default=None, repr=False)
    _function: Callable[[FloatArray], FloatArray] = field(repr=False, compare=False)

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickle by source: the expression text, the table and its reading, the constant,
        or the callable itself (a module-level function pickles; a lambda cannot)."""
        return (_rebuild, (self.kind.value, self.description, self.stations, self.values,
                           None if self.interpolation is None else self.interpolation.value, self.source))  # fmt: skip

    def __call__(self, xi: ArrayLike) -> FloatArray:
        """Evaluate on an array of ξ; the result has the shape of ``xi``."""
        x = np.asarray(xi, dtype=float)
        with np.errstate(all="ignore"):
            values = np.asarray(self._function(x), dtype=float)
        if values.shape != x.shape:
            values = np.broadcast_to(values, x.shape).copy()
        return values

    @property
    def is_constant(self) -> bool:
        return self.kind is LawKind.CONSTANT

    @property
    def is_zero(self) -> bool:
        """The constant 0 (a law that only evaluates to zeros is not recognised)."""
        return self.is_constant and float(self(np.zeros(1))[0]) == 0.0

    @classmethod
    def constant(cls, value: float) -> Law:
        v = float(value)
        return cls(kind=LawKind.CONSTANT, description=repr(v), _function=lambda x: np.full_like(x, v))

    @classmethod
    def expression(cls, text: str, *, field_name: str = "law") -> Law:
        expr = parse_expression(text, variables=("xi",), field=field_name)
        return cls(kind=LawKind.EXPRESSION, description=text, _function=_expression_function(expr))

    @classmethod
    def table(
        cls,
        xi: ArrayLike,
        values: ArrayLike,
        *,
        interpolation: Interpolation | str = Interpolation.LINEAR,
        field_name: str = "law",
    ) -> Law:
        """A table of stations ``xi`` (rising strictly from 0 to 1) and values, read by ``interpolation``.

        Examples
        --------
        >>> law = Law.table([0, 0.5, 1], [1, 2, 4])
        >>> law(np.array([0.25, 0.75]))
        array([1.5, 3. ])
        >>> Law.table([0, 0.5, 1], [1, 2, 4], interpolation="pchip") == law
        False
        """
        rule = Interpolation.parse(interpolation, field_name=f"{field_name}.interpolation")
        x = np.asarray(xi, dtype=float)
        y = np.asarray(values, dtype=float)
        if x.ndim != 1 or x.size < 2:
            raise InvalidInputError(f"{field_name}.xi", x.tolist(), "a table needs at least two stations")
        if x.size > MAX_STATIONS:
            raise InvalidInputError(
                f"{field_name}.xi", f"a table of {x.size} stations", f"at most MAX_STATIONS = {MAX_STATIONS} stations"
            )
        if y.shape != x.shape:
            raise InvalidInputError(
                f"{field_name}.value", f"{y.size} values for {x.size} stations", "one value for each station"
            )
        for name, array in (("xi", x), ("value", y)):
            bad = ~np.isfinite(array)
            if np.any(bad):
                k = int(np.argmax(bad))
                raise InvalidInputError(f"{field_name}.{name}", f"{array[k]} at station {k + 1}", "finite numbers")
        steps = np.diff(x)
        if np.any(steps <= 0):
            k = int(np.argmax(steps <= 0)) + 1
            what = "a duplicated station" if steps[k - 1] == 0 else "a station below the one before"
            raise InvalidInputError(
                f"{field_name}.xi", f"{x[k]:.6g} at station {k + 1} ({what})", "stations must increase strictly"
            )
        if abs(x[0]) > 1e-12 or abs(x[-1] - 1.0) > 1e-12:
            raise InvalidInputError(
                f"{field_name}.xi", f"[{x[0]:.6g} ... {x[-1]:.6g}]", "stations must run from xi = 0 to xi = 1"
            )
        x = x.copy()
        x[0], x[-1] = 0.0, 1.0
        for a in (x, y):
            a.flags.writeable = False
        return cls(
            kind=LawKind.TABLE,
            description=f"table of {x.size} stations ({rule.value})",
            breakpoints=tuple(float(v) for v in x[1:-1]),
            stations=tuple(float(v) for v in x),
            values=tuple(float(v) for v in y),
            interpolation=rule,
            _function=_table_function(x, y.copy(), rule),
        )

    def with_interpolation(self, interpolation: Interpolation | str) -> Law:
        """The same table read by another rule; other laws are returned unchanged."""
        if self.kind is not LawKind.TABLE:
            return self
        return Law.table(self.stations, self.values, interpolation=interpolation)

    @classmethod
    def from_callable(cls, function: Callable[[FloatArray], Any], *, name: str = "") -> Law:
        label = name or getattr(function, "__name__", "callable")
        return cls(kind=LawKind.CALLABLE, description=f"<{label}>", source=function, _function=function)


def _rebuild(
    kind: str,
    description: str,
    stations: tuple[float, ...],
    values: tuple[float, ...],
    interpolation: str | None,
    source: Callable[[FloatArray], Any] | None,
) -> Law:
    """The inverse of :meth:`Law.__reduce__`."""
    which = LawKind(kind)
    if which is LawKind.CONSTANT:
        return Law.constant(float(description))
    if which is LawKind.EXPRESSION:
        return Law.expression(description)
    if which is LawKind.TABLE:
        return Law.table(stations, values, interpolation=interpolation or Interpolation.LINEAR)
    assert source is not None
    return Law.from_callable(source, name=description[1:-1])


def _table_function(x: FloatArray, y: FloatArray, rule: Interpolation) -> Callable[[FloatArray], FloatArray]:
    if rule is Interpolation.LINEAR:

        def linear(q: FloatArray) -> FloatArray:
            return np.asarray(np.interp(q, x, y), dtype=float)

        return linear
    from scipy.interpolate import PchipInterpolator

    interpolant = PchipInterpolator(x, y, extrapolate=True)

    def pchip(q: FloatArray) -> FloatArray:
        return np.asarray(interpolant(q), dtype=float)

    return pchip


def _expression_function(expr: Expression) -> Callable[[FloatArray], FloatArray]:
    def evaluate(x: FloatArray) -> FloatArray:
        return expr(xi=x)

    return evaluate


def as_law(value: object, *, field_name: str = "law", interpolation: Interpolation | str = Interpolation.LINEAR) -> Law:
    """Turn any accepted form into a :class:`Law`, or raise naming ``field_name``.

    Accepted: a :class:`Law`; a real number; an expression string in ``xi``;
    a callable; a mapping ``{"xi": [...], "value": [...]}`` with an optional
    ``"interpolation"`` (else ``interpolation``); or a sequence of
    ``(xi, value)`` pairs.

    Parameters
    ----------
    value
        A number, an expression in ξ, a table ``{"xi": [...], "value": [...]}``, a callable or a Law.
    field_name
        Named in any error.
    interpolation
        How a table is read between its stations.

    Returns
    -------
    Law

    Examples
    --------
    >>> as_law({"xi": [0.0, 1.0], "value": [1.0, 0.5]})(np.array([0.5]))
    array([0.75])
    """
    if isinstance(value, Law):
        return value
    if isinstance(value, bool):
        raise InvalidInputError(field_name, value, "a law is a number, an expression in xi, or a table")
    if isinstance(value, int | float | np.floating | np.integer):
        if not math.isfinite(float(value)):
            raise InvalidInputError(field_name, value, "a constant law must be finite")
        return Law.constant(float(value))
    if isinstance(value, str):
        return Law.expression(value, field_name=field_name)
    if isinstance(value, Mapping):
        return _mapping_law(value, field_name, interpolation)
    if callable(value):
        return Law.from_callable(value)
    if isinstance(value, Sequence):
        law = _pairs_law(value, field_name, interpolation)
        if law is not None:
            return law
    raise InvalidInputError(
        field_name,
        value,
        "a law is a number, an expression in xi, a callable, or a table of (xi, value) stations",
    )


def _mapping_law(value: Mapping[Any, Any], field_name: str, interpolation: Interpolation | str) -> Law:
    """The table law of ``{"xi": [...], "value": [...]}``, read by its ``"interpolation"`` or ``interpolation``."""
    keys = set(value)
    if not {"xi", "value"} <= keys <= {"xi", "value", "interpolation"}:
        raise InvalidInputError(
            field_name,
            sorted(keys),
            "a table is {xi = [...], value = [...]} with an optional interpolation = 'linear' or 'pchip'",
        )
    return Law.table(
        _numbers(value["xi"], f"{field_name}.xi"),
        _numbers(value["value"], f"{field_name}.value"),
        interpolation=value.get("interpolation", interpolation),
        field_name=field_name,
    )


def _pairs_law(value: Sequence[Any], field_name: str, interpolation: Interpolation | str) -> Law | None:
    """The table law of a sequence of ``(xi, value)`` pairs, or None when ``value`` is not one."""
    try:
        pairs = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        pairs = np.empty((0,))
    if pairs.ndim == 2 and pairs.shape[1] == 2:
        return Law.table(pairs[:, 0], pairs[:, 1], interpolation=interpolation, field_name=field_name)
    return None


def _numbers(values: object, field_name: str) -> FloatArray:
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(field_name, values, "a list of numbers") from None
    if array.ndim != 1:
        raise InvalidInputError(field_name, values, "a flat list of numbers")
    return array
