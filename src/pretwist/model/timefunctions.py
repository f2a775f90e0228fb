"""Time functions: the F_i(τ), F*_i(τ) and load histories of the transient problem.

A :class:`TimeFunction` is f(τ) with, where they exist, f'(τ) and f''(τ):

* an expression string in ``tau``: f', f'' are its exact symbolic derivatives;
* a Python callable, with callables for its derivatives (optional);
* a sampled series (τk, fk), such as a measured base-motion record: it is
  taken as the piecewise-linear function through the samples, and the
  transient solver integrates Duhamel's integral exactly over each sample
  interval (Nigam–Jennings), so the record is never differentiated.  Its
  samples are breakpoints of the time integration.

A :class:`SpaceTimeFunction` is a distributed load P(ξ, τ): an expression in
``xi`` and ``tau``, a callable ``f(xi, tau)``, or a constant.
"""

from __future__ import annotations

import csv
import enum
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._numbers import number_array
from ..errors import InvalidInputError
from .expressions import Expression, parse_expression

__all__ = [
    "TimeFunction",
    "TimeFunctionKind",
    "SpaceTimeFunction",
    "as_time_function",
    "as_space_time_function",
]

FloatArray = NDArray[np.float64]
_Fn = Callable[[FloatArray], FloatArray]


class TimeFunctionKind(enum.Enum):
    """How a time function is given: zero, an expression in τ, a callable, or a series.

    Examples
    --------
    >>> as_time_function("0.01*tau**2", field_name="F6").kind
    <TimeFunctionKind.EXPRESSION: 'expression'>
    """

    ZERO = "zero"
    EXPRESSION = "expression"
    CALLABLE = "callable"
    SAMPLES = "samples"


@dataclass(frozen=True, kw_only=True)
class TimeFunction:
    """f(τ), with derivatives where available.

    Attributes
    ----------
    kind, description
        How it was given.
    breakpoints
        Instants where f is only piecewise smooth (the samples of a series).

    Examples
    --------
    >>> f = as_time_function("0.01*tau**2", field_name="F6")
    >>> f(np.array([2.0])), f.derivative(2, np.array([2.0]))
    (array([0.04]), array([0.02]))
    """

    kind: TimeFunctionKind
    description: str
    breakpoints: tuple[float, ...] = ()
    #: What it was made from, compared and pickled: the samples' values for a series (their
    #: instants are the breakpoints), the callables (by identity) for a callable.
    source: tuple[Any, ...] = field(default=(), repr=False)
    _value: _Fn = field(repr=False, compare=False)
    _first: _Fn | None = field(default=None, repr=False, compare=False)
    _second: _Fn | None = field(default=None, repr=False, compare=False)

    def __call__(self, tau: ArrayLike) -> FloatArray:
        t = np.asarray(tau, dtype=float)
        with np.errstate(all="ignore"):
            v = np.asarray(self._value(t), dtype=float)
        return np.broadcast_to(v, t.shape).copy() if v.shape != t.shape else v

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickle by source: the expression text, the samples, or the callables themselves."""
        return (_rebuild_time_function, (self.kind.value, self.description, self.breakpoints, self.source))

    def derivative(self, order: int, tau: ArrayLike) -> FloatArray:
        """f' (order 1) or f'' (order 2) at ``tau``.

        A sampled series has the piecewise-constant slope of its linear
        interpolant and no second derivative (raises).
        """
        fn = self._first if order == 1 else self._second if order == 2 else None
        if fn is None:
            raise InvalidInputError(
                "time function", self.description, f"has no derivative of order {order} (give it explicitly)"
            )
        t = np.asarray(tau, dtype=float)
        with np.errstate(all="ignore"):
            v = np.asarray(fn(t), dtype=float)
        return np.broadcast_to(v, t.shape).copy() if v.shape != t.shape else v

    @property
    def is_zero(self) -> bool:
        return self.kind is TimeFunctionKind.ZERO

    @classmethod
    def zero(cls) -> TimeFunction:
        z: _Fn = np.zeros_like
        return cls(kind=TimeFunctionKind.ZERO, description="0", _value=z, _first=z, _second=z)

    @classmethod
    def expression(cls, text: str, *, field_name: str = "time function") -> TimeFunction:
        expr = parse_expression(text, variables=("tau",), field=field_name)
        if expr.is_constant and float(expr(tau=np.array(0.0))) == 0.0:
            return cls.zero()
        d1 = expr.derivative("tau")
        d2 = d1.derivative("tau")
        return cls(
            kind=TimeFunctionKind.EXPRESSION,
            description=text,
            _value=_of_tau(expr),
            _first=_of_tau(d1),
            _second=_of_tau(d2),
        )

    @classmethod
    def from_callable(
        cls, value: _Fn, *, first: _Fn | None = None, second: _Fn | None = None, name: str = ""
    ) -> TimeFunction:
        label = name or getattr(value, "__name__", "callable")
        return cls(
            kind=TimeFunctionKind.CALLABLE,
            description=f"<{label}>",
            source=(value, first, second),
            _value=value,
            _first=first,
            _second=second,
        )

    @classmethod
    def samples(cls, tau: ArrayLike, values: ArrayLike, *, field_name: str = "time series") -> TimeFunction:
        """The piecewise-linear function through (τk, fk); constant beyond the last sample."""
        t = np.asarray(tau, dtype=float)
        v = np.asarray(values, dtype=float)
        if t.ndim == 1 and v.ndim == 1 and v.size != t.size:
            raise InvalidInputError(
                f"{field_name}.value", f"{v.size} values for {t.size} instants", "one value for each instant"
            )
        if t.ndim != 1 or v.shape != t.shape or t.size < 2:
            raise InvalidInputError(field_name, f"{t.size} samples", "a series needs at least two (tau, value) samples")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))):
            bad = int(np.argmax(~(np.isfinite(t) & np.isfinite(v))))
            raise InvalidInputError(
                field_name, f"sample {bad + 1} is ({t[bad]}, {v[bad]})", "samples must be finite (no NaN)"
            )
        if np.any(np.diff(t) <= 0):
            bad = int(np.argmax(np.diff(t) <= 0))
            raise InvalidInputError(
                field_name, f"tau = {t[bad]:g} then {t[bad + 1]:g}", "sample instants must increase strictly"
            )
        if t[0] > 0:
            raise InvalidInputError(field_name, f"first sample at tau = {t[0]:g}", "a series must start at tau <= 0")
        t.flags.writeable = False
        v.flags.writeable = False

        def value(q: FloatArray) -> FloatArray:
            return np.asarray(np.interp(q, t, v), dtype=float)

        slopes = np.diff(v) / np.diff(t)

        def first(q: FloatArray) -> FloatArray:
            k = np.clip(np.searchsorted(t, q, side="right") - 1, 0, slopes.size - 1)
            return np.where(q > t[-1], 0.0, slopes[k])

        return cls(
            kind=TimeFunctionKind.SAMPLES,
            description=f"series of {t.size} samples",
            breakpoints=tuple(float(x) for x in t),
            source=tuple(float(x) for x in v),
            _value=value,
            _first=first,
        )


def _rebuild_time_function(
    kind: str, description: str, breakpoints: tuple[float, ...], source: tuple[Any, ...]
) -> TimeFunction:
    """The inverse of :meth:`TimeFunction.__reduce__`."""
    which = TimeFunctionKind(kind)
    if which is TimeFunctionKind.ZERO:
        return TimeFunction.zero()
    if which is TimeFunctionKind.EXPRESSION:
        return TimeFunction.expression(description)
    if which is TimeFunctionKind.SAMPLES:
        return TimeFunction.samples(breakpoints, source)
    value, first, second = source
    return TimeFunction.from_callable(value, first=first, second=second, name=description[1:-1])


def _of_tau(expr: Expression) -> _Fn:
    def evaluate(t: FloatArray) -> FloatArray:
        return expr(tau=t)

    return evaluate


def read_series_csv(path: Path, *, field_name: str) -> TimeFunction:
    """A two-column CSV (tau, value), with an optional header row."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InvalidInputError(field_name, str(path), "no such CSV file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InvalidInputError(field_name, str(path), f"a readable UTF-8 CSV file ({exc})") from None
    taus: list[float] = []
    values: list[float] = []
    for number, row in enumerate(csv.reader(text.splitlines()), start=1):
        cells = [c.strip() for c in row if c.strip() != ""]
        if not cells or cells[0].startswith("#"):
            continue
        try:
            t, v = (float(c) for c in cells)
        except ValueError:
            if number == 1 and not taus:
                continue  # a header
            raise InvalidInputError(f"{field_name} line {number}", ",".join(row), "two numbers: tau, value") from None
        taus.append(t)
        values.append(v)
    return TimeFunction.samples(taus, values, field_name=f"{field_name} ({path.name})")


def as_time_function(value: object, *, field_name: str, base: Path | None = None) -> TimeFunction:
    """A number, an expression in tau, ``{tau = [...], value = [...]}``, ``{csv = "file"}``, or a TimeFunction.

    Parameters
    ----------
    value
        A number, an expression in τ, a series ``{"tau": [...], "value": [...]}``, a CSV file or a callable.
    field_name
        Named in any error.
    base
        The folder a CSV file name is read from.

    Returns
    -------
    TimeFunction

    Examples
    --------
    >>> as_time_function({"tau": [0, 1, 2], "value": [0, 1, 0]}, field_name="F2")(np.array([0.5]))
    array([0.5])
    """
    if isinstance(value, TimeFunction):
        return value
    if isinstance(value, bool):
        raise InvalidInputError(field_name, value, "a time function is a number, an expression in tau, or a series")
    if isinstance(value, int | float):
        if not math.isfinite(float(value)):
            raise InvalidInputError(field_name, value, "a constant must be finite")
        return (
            TimeFunction.zero()
            if float(value) == 0.0
            else TimeFunction.expression(repr(float(value)), field_name=field_name)
        )
    if isinstance(value, str):
        return TimeFunction.expression(value, field_name=field_name)
    if isinstance(value, dict):
        if set(value) == {"csv"}:
            if not isinstance(value["csv"], str):
                raise InvalidInputError(f"{field_name}.csv", value["csv"], "a file name")
            path = Path(value["csv"])
            return read_series_csv(path if path.is_absolute() or base is None else base / path, field_name=field_name)
        if set(value) == {"tau", "value"}:
            t = number_array(value["tau"], f"{field_name}.tau", what="tau and value must be lists of numbers")
            v = number_array(value["value"], f"{field_name}.value", what="tau and value must be lists of numbers")
            return TimeFunction.samples(t, v, field_name=field_name)
        raise InvalidInputError(field_name, value, 'a series is {tau = [...], value = [...]} or {csv = "file.csv"}')
    if callable(value):
        return TimeFunction.from_callable(value)
    raise InvalidInputError(field_name, value, "a time function is a number, an expression in tau, or a series")


@dataclass(frozen=True, kw_only=True)
class SpaceTimeFunction:
    """A distributed load P(ξ, τ).

    Examples
    --------
    >>> p = as_space_time_function("xi*sin(tau)", field_name="P")
    >>> float(p(np.array([0.5]), np.array([np.pi / 2]))[0])
    0.5
    """

    description: str
    is_zero: bool = False
    #: What it was made from (a number, an expression's text, or a callable by identity):
    #: compared, and rebuilt from when unpickled.
    source: object = field(default=0.0, repr=False)
    _value: Callable[[FloatArray, FloatArray], FloatArray] = field(repr=False, compare=False)

    def __reduce__(self) -> tuple[Any, ...]:
        return (_rebuild_space_time_function, (self.source,))

    def __call__(self, xi: ArrayLike, tau: ArrayLike) -> FloatArray:
        x, t = np.asarray(xi, dtype=float), np.asarray(tau, dtype=float)
        shape = np.broadcast_shapes(x.shape, t.shape)
        with np.errstate(all="ignore"):
            v = np.asarray(self._value(x, t), dtype=float)
        return np.broadcast_to(v, shape).copy() if v.shape != shape else v

    @classmethod
    def zero(cls) -> SpaceTimeFunction:
        return cls(description="0", is_zero=True, _value=lambda x, t: np.zeros(np.broadcast_shapes(x.shape, t.shape)))


def as_space_time_function(value: object, *, field_name: str) -> SpaceTimeFunction:
    """A distributed load P(ξ, τ) from a number, an expression in ξ and τ, or a callable.

    Parameters
    ----------
    value
        A number, an expression in ξ and τ, or a callable.
    field_name
        Named in any error.

    Returns
    -------
    SpaceTimeFunction

    Examples
    --------
    >>> as_space_time_function(0.5, field_name="P")(np.array([0.0, 1.0]), np.array([0.0, 0.0]))
    array([0.5, 0.5])
    """
    if isinstance(value, SpaceTimeFunction):
        return value
    if isinstance(value, bool):
        raise InvalidInputError(field_name, value, "a load is a number or an expression in xi and tau")
    if isinstance(value, int | float):
        v = float(value)
        if not math.isfinite(v):
            raise InvalidInputError(field_name, value, "a constant must be finite")
        if v == 0.0:
            return SpaceTimeFunction.zero()
        return SpaceTimeFunction(
            description=repr(v), source=v, _value=lambda x, t: np.full(np.broadcast_shapes(x.shape, t.shape), v)
        )
    if isinstance(value, str):
        expr = parse_expression(value, variables=("xi", "tau"), field=field_name)
        if expr.is_constant and float(expr(xi=np.array(0.0), tau=np.array(0.0))) == 0.0:
            return SpaceTimeFunction.zero()
        return SpaceTimeFunction(description=value, source=value, _value=lambda x, t: expr(xi=x, tau=t))
    if callable(value):
        fn = value
        return SpaceTimeFunction(
            description=f"<{getattr(fn, '__name__', 'callable')}>", source=fn, _value=lambda x, t: fn(x, t)
        )
    raise InvalidInputError(field_name, value, "a load is a number, an expression in xi and tau, or a callable")


def _rebuild_space_time_function(source: object) -> SpaceTimeFunction:
    """The inverse of :meth:`SpaceTimeFunction.__reduce__`."""
    return as_space_time_function(source, field_name="load")
