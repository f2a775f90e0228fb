"""The [sweep] table and the binding of one case: the grid or zip of the names' values, and the
whole-token substitution of a case's values into the problem file's strings."""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..model.expressions import FUNCTIONS

__all__ = ["Value", "MAX_CASES", "Sweep", "parse_sweep", "bind_parameters"]

Value = float | str

#: The largest number of cases one sweep may have.
MAX_CASES = 1_000_000
#: Keys of [sweep] that are settings, not parameter names.
_SETTINGS = {"combine"}
#: Names a parameter may not take: the variables and constants of expressions, and the functions.
_RESERVED = {"xi", "x", "tau", "t", "pi", "e", *FUNCTIONS}
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_DISTRIBUTIONS = {"uniform": ("low", "high"), "normal": ("mean", "std"), "lognormal": ("mean", "sigma")}


@dataclass(frozen=True)
class Sweep:
    """The parameter names and the values of every case, ``cases[i][j]`` of ``names[j]``.

    Examples
    --------
    >>> s = parse_sweep({"a": [1, 2], "b": [3, 4], "combine": "zip"})
    >>> len(s), s.values(1)
    (2, {'a': 2.0, 'b': 4.0})
    """

    names: tuple[str, ...]
    cases: tuple[tuple[Value, ...], ...]
    combine: str = "grid"

    def values(self, index: int) -> dict[str, Value]:
        """The parameters of case ``index``, by name."""
        return dict(zip(self.names, self.cases[index], strict=True))

    def __len__(self) -> int:
        return len(self.cases)


def parse_sweep(table: Mapping[str, Any]) -> Sweep:
    """The [sweep] table as a :class:`Sweep`.

    Parameters
    ----------
    table
        The [sweep] table.

    Returns
    -------
    Sweep

    Examples
    --------
    >>> s = parse_sweep({"Phi": {"start": 0, "stop": 1, "num": 3}, "shape": ["xi", "xi**2"]})
    >>> s.names, len(s), s.values(1)
    (('Phi', 'shape'), 6, {'Phi': 0.0, 'shape': 'xi**2'})
    >>> parse_sweep({"a": [1, 2], "b": [3, 4], "combine": "zip"}).cases
    ((1.0, 3.0), (2.0, 4.0))
    """
    if not isinstance(table, Mapping):
        raise InvalidInputError("sweep", table, "a [sweep] table of parameter names and their values")
    combine = table.get("combine", "grid")
    if combine not in ("grid", "zip"):
        raise InvalidInputError("sweep.combine", combine, '"grid" (every combination) or "zip" (side by side)')
    names = tuple(k for k in table if k not in _SETTINGS)
    if not names:
        raise InvalidInputError("sweep", dict(table), "at least one parameter name with its values")
    columns = []
    for name in names:
        if not _NAME.match(name) or name in _RESERVED:
            allowed = f"an identifier other than {', '.join(sorted(_RESERVED))}"
            raise InvalidInputError(f"sweep.{name}", name, allowed)
        columns.append(_values(table[name], f"sweep.{name}"))
    cases = _zipped(names, columns) if combine == "zip" else _grid(columns)
    return Sweep(names=names, cases=cases, combine=combine)


def _zipped(names: tuple[str, ...], columns: list[tuple[Value, ...]]) -> tuple[tuple[Value, ...], ...]:
    """The names' values side by side (``combine = "zip"``): equal lengths, one case per position."""
    lengths = {len(c) for c in columns}
    if len(lengths) > 1:
        counts = ", ".join(f"{n}: {len(c)}" for n, c in zip(names, columns, strict=True))
        raise InvalidInputError("sweep.combine", "zip", f"names of equal lengths to zip (here {counts})")
    cases = tuple(zip(*columns, strict=True))
    if len(cases) > MAX_CASES:
        raise InvalidInputError("sweep", f"{len(cases)} cases", f"at most {MAX_CASES} cases")
    return cases


def _grid(columns: list[tuple[Value, ...]]) -> tuple[tuple[Value, ...], ...]:
    """Every combination of the names' values (``combine = "grid"``), the first name slowest."""
    total = math.prod(len(c) for c in columns)
    if total > MAX_CASES:
        raise InvalidInputError("sweep", f"{total} cases", f"at most {MAX_CASES} cases")
    return tuple(itertools.product(*columns))


def _values(spec: Any, where: str) -> tuple[Value, ...]:
    """One name's values: a list, a range {start, stop, num}, or samples of a distribution."""
    if isinstance(spec, list):
        if not spec:
            raise InvalidInputError(where, spec, "a non-empty list of numbers or expressions")
        return tuple(_value(v, where) for v in spec)
    if not isinstance(spec, Mapping):
        raise InvalidInputError(where, spec, "a list, a range {start, stop, num} or {distribution, ..., samples, seed}")
    if "distribution" in spec:
        return _samples(spec, where)
    keys = set(spec)
    if keys != {"start", "stop", "num"}:
        raise InvalidInputError(where, dict(spec), "a range {start = ..., stop = ..., num = ...}")
    start, stop = (_number(spec[k], f"{where}.{k}") for k in ("start", "stop"))
    num = spec["num"]
    if isinstance(num, bool) or not isinstance(num, int) or not 1 <= num <= MAX_CASES:
        raise InvalidInputError(f"{where}.num", num, f"a whole number of values from 1 to {MAX_CASES}")
    return tuple(float(v) for v in np.linspace(start, stop, num))


def _samples(spec: Mapping[str, Any], where: str) -> tuple[float, ...]:
    """Samples of a distribution {distribution, its two parameters, samples, seed}, reproducibly."""
    kind = spec["distribution"]
    if kind not in _DISTRIBUTIONS:
        raise InvalidInputError(f"{where}.distribution", kind, f"one of {', '.join(sorted(_DISTRIBUTIONS))}")
    first, second = _DISTRIBUTIONS[kind]
    expected = {"distribution", first, second, "samples", "seed"}
    if set(spec) != expected:
        raise InvalidInputError(where, dict(spec), f"the keys {', '.join(sorted(expected))}")
    a, b = _number(spec[first], f"{where}.{first}"), _number(spec[second], f"{where}.{second}")
    samples, seed = spec["samples"], spec["seed"]
    if isinstance(samples, bool) or not isinstance(samples, int) or not 1 <= samples <= MAX_CASES:
        raise InvalidInputError(f"{where}.samples", samples, f"a whole number of samples from 1 to {MAX_CASES}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InvalidInputError(f"{where}.seed", seed, "a whole number >= 0 (the same seed gives the same samples)")
    if kind == "uniform" and not a < b:
        raise InvalidInputError(f"{where}.high", b, f"greater than low = {a!r}")
    if kind != "uniform" and b < 0:
        raise InvalidInputError(f"{where}.{second}", b, ">= 0")
    rng = np.random.default_rng(seed)
    if kind == "uniform":
        drawn = rng.uniform(a, b, samples)
    elif kind == "normal":
        drawn = rng.normal(a, b, samples)
    else:
        drawn = rng.lognormal(a, b, samples)
    return tuple(float(v) for v in drawn)


def _number(value: Any, where: str) -> float:
    """``value`` as a finite float, or InvalidInputError naming ``where``."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InvalidInputError(where, value, "a finite number")
    return float(value)


def _value(value: Any, where: str) -> Value:
    """One listed value: a non-empty expression string, or a finite number."""
    if isinstance(value, str):
        if not value.strip():
            raise InvalidInputError(where, value, "a number or a non-empty expression")
        return value
    return _number(value, where)


# --- binding a case ----------------------------------------------------------------------------


def bind_parameters(data: Mapping[str, Any], values: Mapping[str, Value]) -> tuple[dict[str, Any], set[str]]:
    """The problem ``data`` with the parameters of one case substituted, and the names used.

    A string equal to a name becomes the value itself; a name inside a longer string becomes
    ``(value)`` (numbers by their exact repr).  Only whole identifier tokens match, so ``Phi``
    does not touch ``Phi2`` or the exponent of ``1e5``.  The title is left as it is.

    Parameters
    ----------
    data
        The problem file's data.
    values
        The case's parameter values by name.

    Returns
    -------
    (bound, used)
        The substituted data and the names that occurred.

    Examples
    --------
    >>> bound, used = bind_parameters({"beam": {"twist": "Phi*xi", "M": "m"}}, {"Phi": 0.5, "m": 2.0})
    >>> bound, sorted(used)
    ({'beam': {'twist': '(0.5)*xi', 'M': 2.0}}, ['Phi', 'm'])
    """
    used: set[str] = set()
    pattern = re.compile(r"(?<![\w.])(" + "|".join(re.escape(n) for n in values) + r")(?!\w)") if values else None

    def spelled(value: Value) -> str:
        return f"({value!r})" if isinstance(value, float) else f"({value})"

    def walk(node: Any) -> Any:
        if isinstance(node, Mapping):
            return {k: walk(v) for k, v in node.items()}
        if isinstance(node, list):
            return [walk(v) for v in node]
        if isinstance(node, str) and pattern is not None:
            if node.strip() in values:
                used.add(node.strip())
                return values[node.strip()]

            def replace(match: re.Match[str]) -> str:
                used.add(match.group(1))
                return spelled(values[match.group(1)])

            return pattern.sub(replace, node)
        return node

    bound = {k: (v if k == "title" else walk(v)) for k, v in data.items() if k != "sweep"}
    return bound, used
