"""Numbers as data: the checks that every reader of a problem file shares.

A TOML file can hold what no float can: an integer of 400 digits (``float()`` of it raises
OverflowError), a table whose ``value`` holds a string or a nested list (NumPy raises
ValueError), a quoted ``"0.5"`` that ``np.asarray(..., dtype=float)`` silently turns into a
number.  Each is refused here as an :class:`~pretwist.errors.InvalidInputError` naming the key
as written (``beam.EI1.value[2]``), so every reader refuses them the same way.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import InvalidInputError

__all__ = ["MAX_SQUARABLE", "as_float", "number_array", "refuse_huge_integers"]

FloatArray = NDArray[np.float64]

#: The largest magnitude of a speed or a frequency: the solvers square them, and ``1e300**2``
#: raises OverflowError (a square up to 1e300 leaves room for the factors it meets).
MAX_SQUARABLE = 1e150

#: What a number in a problem file must be, when it is not.
FITS = "a number that double precision can hold (magnitude below 1.8e308)"


def _integer_text(value: int) -> str:
    """A long integer as its head, its tail and its number of digits (never all 400 of them)."""
    try:
        digits = str(abs(value))
    except ValueError:  # beyond sys.get_int_max_str_digits()
        return "an integer of more than 4300 digits"
    sign = "-" if value < 0 else ""
    return f"{sign}{digits[:6]}...{digits[-3:]} ({len(digits)} digits)" if len(digits) > 20 else sign + digits


def as_float(value: int | float | np.floating[Any], field: str) -> float:
    """``float(value)``, or InvalidInputError naming ``field`` where no float holds it."""
    try:
        return float(value)
    except OverflowError:
        shown = _integer_text(value) if isinstance(value, int) else value
        raise InvalidInputError(field, shown, FITS) from None


def refuse_huge_integers(data: Any, where: str = "") -> None:
    """Walk parsed TOML and refuse any integer that no float can hold, naming its key as written
    (``beam.length``, ``sweep.B[2]``, ``beam.EI1.value[3]``; list positions count from 1).

    Examples
    --------
    >>> try:
    ...     refuse_huge_integers({"beam": {"length": 10**400}})
    ... except InvalidInputError as exc:
    ...     print(exc.field, exc.value)
    beam.length 100000...000 (401 digits)
    """
    stack: list[tuple[str, Any]] = [(where, data)]
    while stack:
        path, node = stack.pop()
        if isinstance(node, Mapping):
            stack.extend((f"{path}.{key}" if path else str(key), value) for key, value in node.items())
        elif isinstance(node, list | tuple):
            stack.extend((f"{path}[{k}]", value) for k, value in enumerate(node, start=1))
        elif isinstance(node, int) and not isinstance(node, bool):
            as_float(node, path)


def _kind(item: object) -> str:
    if isinstance(item, str):
        return "a string: write the number without quotes" if _looks_numeric(item) else "a string"
    if isinstance(item, list | tuple):
        return "a nested list"
    if isinstance(item, bool):
        return "a boolean"
    if isinstance(item, Mapping):
        return "a table"
    return f"a {type(item).__name__}"


def _looks_numeric(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def number_array(values: object, field: str, *, what: str = "a list of numbers") -> FloatArray:
    """A flat list of finite numbers as a float array; anything else (not a list, a string or a
    quoted number, a nested list, a boolean, an integer no float holds, NaN or inf) is refused
    naming ``field`` and, for an item, its position: ``field[k]``, counted from 1.

    Examples
    --------
    >>> number_array([0, 30, 61.5], "beam.EI1.x")
    array([ 0. , 30. , 61.5])
    >>> number_array(["0", "30"], "beam.EI1.x")
    Traceback (most recent call last):
    ...
    pretwist.errors.InvalidInputError: beam.EI1.x[1] = '0': a number, not a string: write the number without quotes
    """
    if isinstance(values, np.ndarray):  # the library's own callers (already numbers)
        array = np.asarray(values, dtype=float) if values.dtype.kind in "biuf" else None
        if array is None or array.ndim != 1:
            raise InvalidInputError(field, values.tolist(), what)
        items: list[object] = list(array)
    elif isinstance(values, list | tuple):
        items = list(values)
    else:
        raise InvalidInputError(field, values, what)
    out = np.empty(len(items))
    for k, item in enumerate(items):
        where = f"{field}[{k + 1}]"
        if isinstance(item, bool) or not isinstance(item, int | float | np.integer | np.floating):
            raise InvalidInputError(where, item, f"a number, not {_kind(item)}")
        number = as_float(int(item) if isinstance(item, np.integer) else item, where)
        if not math.isfinite(number):
            raise InvalidInputError(where, item, "a finite number (no nan or inf)")
        out[k] = number
    return out
