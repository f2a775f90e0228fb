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
    >>> from pretwist.model.expressions import parse_expression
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
    >>> from pretwist.model.beam import Beam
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
    >>> from pretwist.model.beam import Beam
    >>> from pretwist.model.excitation import HarmonicLoads, HarmonicPoint
    >>> from pretwist.responses.harmonic import harmonic_response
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


class _NotGiven:
    """The value of an option the user left out: its refusal shows ``(not given)``, not ``None``."""

    def __repr__(self) -> str:
        return "(not given)"


#: The value to refuse a missing option with (``--speeds = (not given): ...``).
NOT_GIVEN: object = _NotGiven()


def _show(value: object) -> str:
    """The value as written, at most 80 characters (300 for a string such as a path, which the
    user needs whole): a longer one keeps its head and its tail."""
    text = repr(value)
    limit = 300 if isinstance(value, str) else 80
    if len(text) <= limit:
        return text
    half = (limit - 3) // 2
    return text[:half] + "..." + text[-half:]


class UnstableError(PretwistError, ValueError):
    """The operator is indefinite: a mode has Λ² < 0 (spin softening, a negative spring or the end
    masses' softening exceed the stiffness), so the beam has no natural frequency there: it
    diverges statically.

    Examples
    --------
    >>> from pretwist import Ends, natural_frequencies
    >>> from pretwist.model.beam import Beam
    >>> beam = Beam.principal(B1="1 - 0.3*xi", B2="2.186*(1 - 0.3*xi)", twist="5.7388*xi", M="1 - 0.3*xi")
    >>> beam = beam.with_end_mass(1.0, 0.9, inertia=0.03).rotating(18.3127, hub_radius=0.0467, precone=-0.4697)
    >>> try:  # soft root springs: the spin softening of the coned rotor exceeds the stiffness
    ...     natural_frequencies(beam, Ends.from_betas([1e3, 1e6, 1e2, 1e6, 0, 0, 0, 0]), 4)
    ... except UnstableError:
    ...     print("statically unstable")
    statically unstable
    """


def check_tolerance(tolerance: object, floor: float, method: str, field: str = "tolerance") -> float:
    """``tolerance`` as a float, if it lies in [``floor``, 1): below the floor the method's own
    round-off cannot meet it, and a solve would refine for ever; else InvalidInputError naming
    the floor.

    Examples
    --------
    >>> check_tolerance(1e-8, 1e-12, "the direct solver")
    1e-08
    >>> try:
    ...     check_tolerance(1e-16, 1e-12, "the direct solver")
    ... except InvalidInputError as exc:
    ...     print(exc)
    tolerance = 1e-16: a relative tolerance from 1e-12 to below 1 (the direct solver's round-off floor)
    """
    if isinstance(tolerance, bool) or not isinstance(tolerance, float | int) or not (0 < tolerance < 1):
        raise InvalidInputError(field, tolerance, "a relative tolerance in (0, 1)")
    if tolerance < floor:
        raise InvalidInputError(
            field, tolerance, f"a relative tolerance from {floor:g} to below 1 ({method}'s round-off floor)"
        )
    return float(tolerance)
