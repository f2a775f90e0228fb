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
    """Base class of every error that pretwist raises on purpose.

    Examples
    --------
    >>> issubclass(ConvergenceError, PretwistError), issubclass(InvalidInputError, ValueError)
    (True, True)
    """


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

    Examples
    --------
    >>> str(InvalidInputError("beam.B1", -1.0, "must be positive"))
    'beam.B1 = -1.0: must be positive'
    """

    def __init__(self, field: str, value: object, allowed: str) -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{field} = {_show(value)}: {allowed}")


class ExpressionError(InvalidInputError):
    """An expression string uses something outside the whitelist.

    Examples
    --------
    >>> from pretwist.expressions import parse_expression
    >>> try:
    ...     parse_expression("__import__('os')")
    ... except ExpressionError as exc:
    ...     print(exc.field)
    expression
    """


class StaticallySingularError(PretwistError, ValueError):
    """The end restraints admit a rigid-body motion, so there is no static solution.

    Examples
    --------
    >>> from pretwist import Ends, shifting_functions
    >>> from pretwist.beam import Beam
    >>> try:
    ...     shifting_functions(Beam.uniform(), Ends.from_restraints(left="free", right="free"))
    ... except StaticallySingularError:
    ...     print("free-free: no static solution")
    free-free: no static solution
    """


class ResonanceError(PretwistError, ArithmeticError):
    """An undamped steady response was requested at a natural frequency.

    Examples
    --------
    >>> import numpy as np
    >>> from pretwist import Ends
    >>> from pretwist.beam import Beam
    >>> from pretwist.harmonic import HarmonicLoads, HarmonicPoint, harmonic_response
    >>> tip = HarmonicLoads.of(points=(HarmonicPoint(at=1.0, P=1.0),))
    >>> cantilever = Ends.from_restraints(left="clamped", right="free")
    >>> try:
    ...     harmonic_response(Beam.uniform(), cantilever, 1.875104068711961**2, tip)
    ... except ResonanceError:
    ...     print("refused at Λ1")
    refused at Λ1
    """


class ConvergenceError(PretwistError, ArithmeticError):
    """A series or solver did not reach the requested tolerance.

    Examples
    --------
    >>> issubclass(ConvergenceError, ArithmeticError)  # the CLI exits 3 on it, not 2
    True
    """


def _show(value: object) -> str:
    """The value as written, at most 80 characters: a long one keeps its head and its tail (a
    path keeps its file name)."""
    text = repr(value)
    return text if len(text) <= 80 else text[:38] + "..." + text[-39:]


class UnstableError(PretwistError, ValueError):
    """The operator is indefinite: a mode has Λ² < 0 (spin softening, a negative spring or the end
    masses' softening exceed the stiffness), so the beam has no natural frequency there: it
    diverges statically.

    Examples
    --------
    >>> from pretwist import Ends, natural_frequencies
    >>> from pretwist.beam import Beam
    >>> beam = Beam.principal(B1="1 - 0.3*xi", B2="2.186*(1 - 0.3*xi)", twist="5.7388*xi", M="1 - 0.3*xi")
    >>> beam = beam.with_end_mass(1.0, 0.9, inertia=0.03).rotating(18.3127, hub_radius=0.0467, precone=-0.4697)
    >>> try:  # soft root springs: the spin softening of the coned rotor exceeds the stiffness
    ...     natural_frequencies(beam, Ends.from_betas([1e3, 1e6, 1e2, 1e6, 0, 0, 0, 0]), 4)
    ... except UnstableError:
    ...     print("statically unstable")
    statically unstable
    """
