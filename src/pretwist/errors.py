"""The exceptions pretwist raises for user mistakes.

Every message names the field, the value, and what would be valid, so the
command line can print it as a single ``error:`` line.
"""

from __future__ import annotations

__all__ = [
    "PretwistError",
    "InvalidInputError",
    "ExpressionError",
    "StaticallySingularError",
    "ResonanceError",
    "ConvergenceError",
    "UnstableError",
]


class PretwistError(Exception):
    """Base class of every error that pretwist raises on purpose."""


class InvalidInputError(PretwistError, ValueError):
    """An input value is outside what the model admits.

    Parameters
    ----------
    field
        Dotted name of the offending field, e.g. ``"beam.B1"``.
    value
        The value as given (shown with ``repr``).
    allowed
        What would have been valid.
    """

    def __init__(self, field: str, value: object, allowed: str) -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{field} = {_show(value)}: {allowed}")


class ExpressionError(InvalidInputError):
    """An expression string uses something outside the whitelist."""


class StaticallySingularError(PretwistError, ValueError):
    """The end restraints admit a rigid-body motion, so there is no static solution."""


class ResonanceError(PretwistError, ArithmeticError):
    """An undamped steady response was requested at a natural frequency."""


class ConvergenceError(PretwistError, ArithmeticError):
    """A series or solver did not reach the requested tolerance."""


def _show(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


class UnstableError(PretwistError, ValueError):
    """The operator is indefinite: a mode has Λ² < 0 (spin softening, a negative spring or the end
    masses' softening exceed the stiffness), so the beam has no natural frequency there: it
    diverges statically."""
