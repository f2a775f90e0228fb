"""Laws of ξ: the spanwise distributions of rigidity, mass and pretwist.

A :class:`Law` is a real function on ξ ∈ [0, 1], given in one of four forms:

* a number (a constant law);
* an expression string in ``xi`` (parsed by :mod:`pretwist.expressions`);
* a Python callable ``f(xi: ndarray) -> ndarray``;
* a table of stations ``(xi_k, value_k)``.

Tables are interpolated by the shape-preserving piecewise-cubic Hermite
interpolant (PCHIP, Fritsch–Carlson, :class:`scipy.interpolate.PchipInterpolator`).
It is C¹, reproduces the data exactly, and never overshoots between stations,
so a positive table of rigidities stays positive.  Its stations are
*breakpoints*: every integrator in pretwist integrates piecewise between
them, because the law is only C¹ there.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidInputError
from .expressions import Expression, parse_expression

__all__ = ["Law", "LawKind", "as_law"]

FloatArray = NDArray[np.float64]


class LawKind(enum.Enum):
    """How a :class:`Law` was given."""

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
    _function: Callable[[FloatArray], FloatArray] = field(repr=False, compare=False)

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

    @classmethod
    def constant(cls, value: float) -> Law:
        v = float(value)
        return cls(kind=LawKind.CONSTANT, description=repr(v), _function=lambda x: np.full_like(x, v))

    @classmethod
    def expression(cls, text: str, *, field_name: str = "law") -> Law:
        expr = parse_expression(text, variables=("xi",), field=field_name)
        return cls(kind=LawKind.EXPRESSION, description=text, _function=_expression_function(expr))

    @classmethod
    def table(cls, xi: ArrayLike, values: ArrayLike, *, field_name: str = "law") -> Law:
        """A PCHIP-interpolated table; ``xi`` must rise strictly from 0 to 1."""
        from scipy.interpolate import PchipInterpolator

        x = np.asarray(xi, dtype=float)
        y = np.asarray(values, dtype=float)
        if x.ndim != 1 or y.shape != x.shape or x.size < 2:
            raise InvalidInputError(
                f"{field_name}.xi", x.tolist(), "a table needs at least two stations and one value for each"
            )
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
            raise InvalidInputError(field_name, y.tolist(), "table stations and values must be finite")
        if np.any(np.diff(x) <= 0):
            raise InvalidInputError(f"{field_name}.xi", x.tolist(), "stations must increase strictly")
        if abs(x[0]) > 1e-12 or abs(x[-1] - 1.0) > 1e-12:
            raise InvalidInputError(f"{field_name}.xi", x.tolist(), "stations must run from xi = 0 to xi = 1")
        x = x.copy()
        x[0], x[-1] = 0.0, 1.0
        interpolant = PchipInterpolator(x, y, extrapolate=True)
        return cls(
            kind=LawKind.TABLE,
            description=f"table of {x.size} stations",
            breakpoints=tuple(float(v) for v in x[1:-1]),
            _function=lambda q: np.asarray(interpolant(q), dtype=float),
        )

    @classmethod
    def from_callable(cls, function: Callable[[FloatArray], Any], *, name: str = "") -> Law:
        label = name or getattr(function, "__name__", "callable")
        return cls(kind=LawKind.CALLABLE, description=f"<{label}>", _function=function)


def _expression_function(expr: Expression) -> Callable[[FloatArray], FloatArray]:
    def evaluate(x: FloatArray) -> FloatArray:
        return expr(xi=x)

    return evaluate


def as_law(value: object, *, field_name: str = "law") -> Law:
    """Turn any accepted form into a :class:`Law`, or raise naming ``field_name``.

    Accepted: a :class:`Law`; a real number; an expression string in ``xi``;
    a callable; a mapping ``{"xi": [...], "value": [...]}``; or a sequence of
    ``(xi, value)`` pairs.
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
        keys = set(value)
        if keys != {"xi", "value"}:
            raise InvalidInputError(
                field_name, dict(value), "a table is {xi = [...], value = [...]} with exactly those keys"
            )
        return Law.table(
            _numbers(value["xi"], f"{field_name}.xi"),
            _numbers(value["value"], f"{field_name}.value"),
            field_name=field_name,
        )
    if callable(value):
        return Law.from_callable(value)
    if isinstance(value, Sequence):
        try:
            pairs = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            pairs = np.empty((0,))
        if pairs.ndim == 2 and pairs.shape[1] == 2:
            return Law.table(pairs[:, 0], pairs[:, 1], field_name=field_name)
    raise InvalidInputError(
        field_name,
        value,
        "a law is a number, an expression in xi, a callable, or a table of (xi, value) stations",
    )


def _numbers(values: object, field_name: str) -> FloatArray:
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInputError(field_name, values, "a list of numbers") from None
    if array.ndim != 1:
        raise InvalidInputError(field_name, values, "a flat list of numbers")
    return array
