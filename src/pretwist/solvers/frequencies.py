"""Natural frequencies and mode shapes of the restrained beam (Eqs. 38–44).

The eigenproblem (38) with the homogeneous conditions (29)–(36) is::

    [L̂] (Ŵn, V̂n) = Λn² [M̂] (Ŵn, V̂n),   L̂ of Eq. (39), M̂ = diag(M, M) of Eq. (40)

and its eigenfunctions are orthogonal in the sense of Eq. (44),
∫ M (Ŵj Ŵn + V̂j V̂n) dξ = εn δjn.  pretwist returns shapes normalised to
εn = 1.

Two independent methods are available:

* ``"galerkin"`` (default): a hierarchical p-version Galerkin model
  (:mod:`pretwist.solvers._galerkin`) solved in inverse form, M x = μ (K + σM) x with
  μ = 1/(Λ² + σ), so the low modes keep near machine precision instead of
  suffering the ε·λmax round-off floor of K x = λ M x.  Convergence is checked
  by comparing two nested resolutions; the difference is the error estimate.
* ``"transfer"``: the paper's transfer-matrix method made robust: exact
  sub-element transfer matrices turned into dynamic stiffness matrices, with
  the Wittrick–Williams count to bracket every root (see :mod:`pretwist.solvers.transfer`).

Conventions: shapes have εn = 1; the sign makes the larger of |Ŵ|, |V̂| at the
station of largest √(Ŵ² + V̂²) (on a 101-point grid, first such station)
positive.  Rigid-body modes (Λ = 0) come first, as exact zeros, with shapes
a + bξ orthonormalised z plane first, translation before rotation.  Within an
exactly degenerate cluster (e.g. B1 = B2), the basis is rotated to diagonalise
the z-plane share ∫ M Ŵj Ŵn, largest first.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from ..defaults import MODE_TOLERANCE
from ..errors import InvalidInputError, check_tolerance
from ..model.beam import Beam
from ..model.ends import Ends
from ..model.structure import Structure
from ..units import require_scaling
from ._galerkin_modes import GalerkinShapes, galerkin_modes
from .modes import (
    MAX_MODES,
    Modes,
    ModeShapes,
    first_modes,
    span_quadrature,
)

__all__ = [
    "Modes", "ModeShapes", "EigenSolver", "GalerkinSolver", "TransferSolver", "natural_frequencies", "MAX_MODES",
    "span_quadrature", "frequencies_hz", "error_estimate_hz", "METHODS",
]  # fmt: skip

FloatArray = NDArray[np.float64]


@runtime_checkable
class EigenSolver(Protocol):
    """What :func:`natural_frequencies` accepts as ``method`` besides a name.

    The contract a method must meet (the built-in :class:`GalerkinSolver` and
    :class:`TransferSolver` do): return :class:`Modes` of this beam and these ends
    with exactly ``count`` modes, frequencies ascending, rigid-body modes first as
    exact zeros, shapes normalised to εn = 1 (Eq. 44) with the sign convention of
    :mod:`pretwist.solvers.frequencies`, and an ``error_estimate`` per mode that is never below
    the true error; meet ``tolerance`` (relative) or raise
    :class:`~pretwist.errors.ConvergenceError`, never return a worse answer silently.

    Examples
    --------
    >>> isinstance(GalerkinSolver(), EigenSolver)
    True
    """

    def __call__(self, beam: Beam, ends: Ends, count: int, tolerance: float) -> Modes: ...


@dataclass(frozen=True)
class GalerkinSolver:
    """The p-version Galerkin eigen-solver as a value (``method="galerkin"`` is ``GalerkinSolver()``).

    ``max_unknowns`` caps the degrees of freedom of a sparse model (memory grows
    linearly with them, see benchmarks/DESIGN_MEASUREMENTS.md); a solve that would need more raises
    :class:`~pretwist.errors.ConvergenceError` saying so.

    Examples
    --------
    >>> modes = natural_frequencies(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), 1,
    ...                             method=GalerkinSolver())
    >>> round(float(modes.frequencies[0]), 8)
    3.51601527
    """

    max_unknowns: int = 2_000_000
    #: the smallest relative tolerance it meets: its nested estimate's round-off floor
    tolerance_floor: ClassVar[float] = 1e-13
    #: its key in :data:`METHODS` and ``Modes.method``, and how errors name it
    name: ClassVar[str] = "galerkin"
    description: ClassVar[str] = "the Galerkin solver"
    #: it solves coupled beams (:mod:`pretwist.model.coupling`): twist and extension with bending
    coupled: ClassVar[bool] = True

    def __call__(self, beam: Beam, ends: Ends, count: int, tolerance: float) -> Modes:
        return galerkin_modes(Structure(beam, ends), count, tolerance, max_unknowns=self.max_unknowns)


@dataclass(frozen=True)
class TransferSolver:
    """The paper's transfer-matrix eigen-solver as a value (``method="transfer"``).

    Examples
    --------
    >>> modes = natural_frequencies(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), 1,
    ...                             method=TransferSolver())
    >>> round(float(modes.frequencies[0]), 8), modes.method
    (3.51601527, 'transfer')
    """

    #: the smallest relative tolerance it meets (its accuracy on adversarial beams: see
    #: benchmarks/DESIGN_MEASUREMENTS.md)
    tolerance_floor: ClassVar[float] = 1e-11
    name: ClassVar[str] = "transfer"
    description: ClassVar[str] = "the transfer method"
    #: it solves coupled beams: the 12-state equation of :func:`pretwist.model.operator.coupled_state_matrix`
    coupled: ClassVar[bool] = True

    def __call__(self, beam: Beam, ends: Ends, count: int, tolerance: float) -> Modes:
        from .transfer import transfer_modes

        structure = Structure(beam, ends)
        if count < structure.rigid_count:  # the shapes come as a rigid basis: solve for all of it, keep ``count``
            return first_modes(transfer_modes(structure, structure.rigid_count, tolerance), count)
        return transfer_modes(structure, count, tolerance)


#: The built-in eigen-solvers by name (``method="galerkin"``), as SciPy's ``solve_ivp`` keeps its METHODS.
METHODS: dict[str, type[GalerkinSolver] | type[TransferSolver]] = {
    solver.name: solver for solver in (GalerkinSolver, TransferSolver)
}


def natural_frequencies(
    beam: Beam,
    ends: Ends,
    count: int = 10,
    *,
    method: str | EigenSolver = "galerkin",
    tolerance: float = MODE_TOLERANCE,
    start: Modes | None = None,
) -> Modes:
    """The first ``count`` natural frequencies and modes of ``beam`` with ``ends``.

    Parameters
    ----------
    count
        Number of modes, 1 to :data:`MAX_MODES`.
    method
        ``"galerkin"`` (default, fast; :class:`GalerkinSolver` with its options),
        ``"transfer"`` (the paper's method; :class:`TransferSolver`), or any
        :class:`EigenSolver` (the contract is in its docstring).
    tolerance
        Target relative accuracy of each Λn (absolute for Λ = 0).  The Galerkin
        solver raises its resolution until two nested resolutions agree to it,
        or raises :class:`~pretwist.errors.ConvergenceError`.
    start
        Modes already computed for this beam and these ends by the same method and
        tolerance (say, for a smaller count): their first ``count`` are returned
        as they are if there are enough, and otherwise the Galerkin solver starts
        its search at their resolution instead of from the coarsest one.

    Returns
    -------
    Modes
        The frequencies Λn, their error estimates, and the shapes normalised to εn = 1.

    Examples
    --------
    Uniform cantilever: Λ1 = 1.87510407² (the seed README's check).

    >>> modes = natural_frequencies(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), 2)
    >>> np.round(modes.frequencies, 8)
    array([3.51601527, 3.51601527])
    """
    if isinstance(count, bool) or not isinstance(count, int | np.integer) or not 1 <= count <= MAX_MODES:
        raise InvalidInputError("count", count, f"a whole number of modes from 1 to {MAX_MODES}")
    if isinstance(method, str):
        if method not in METHODS:
            raise InvalidInputError("method", method, f"{' or '.join(map(repr, METHODS))} or an EigenSolver")
        method = METHODS[method]()
    if beam.is_coupled and not getattr(method, "coupled", False):
        raise InvalidInputError(
            "beam.coupled", "torsion and extension",
            f"a beam in bending only for method {getattr(method, 'name', method)!r}: it does not solve "
            "torsion and extension yet",
        )  # fmt: skip
    name = str(getattr(method, "description", "it"))
    tolerance = check_tolerance(tolerance, float(getattr(method, "tolerance_floor", 0.0)), name)
    if start is not None:
        if not isinstance(start, Modes) or start.beam != beam or start.ends != ends:
            raise InvalidInputError("start", type(start).__name__, "Modes of this beam and these ends")
        kind = getattr(method, "name", None) if type(method) in METHODS.values() else None
        if start.count >= count and start.method == kind:
            return first_modes(start, int(count))
        if isinstance(method, GalerkinSolver) and isinstance(start._shapes, GalerkinShapes):
            structure = Structure(beam, ends)
            return galerkin_modes(
                structure, int(count), float(tolerance), start._shapes.disc.p, max_unknowns=method.max_unknowns
            )
    return method(beam, ends, int(count), float(tolerance))


def frequencies_hz(modes: Modes) -> FloatArray:
    """The natural frequencies in Hz, fn = Λn / (2π t_ref), of modes of a beam that carries its
    SI scaling (``modes.beam.scaling``; :meth:`Beam.with_scaling <pretwist.model.beam.Beam.with_scaling>`).

    Parameters
    ----------
    modes
        Modes from :func:`natural_frequencies` (or any :class:`EigenSolver`).

    Returns
    -------
    FloatArray
        fn in Hz, shape (n,).  A dimensionless beam (``scaling=None``) raises
        :class:`~pretwist.errors.InvalidInputError`: it has no Hz.

    Examples
    --------
    >>> from pretwist.units import Scaling
    >>> beam = Beam.uniform().with_scaling(Scaling(length=2.0, rigidity=4.2e4, mass=15.7))
    >>> modes = natural_frequencies(beam, Ends.from_restraints(left="clamped", right="free"), 1)
    >>> np.round(frequencies_hz(modes), 6)
    array([7.235786])
    """
    hint = "or convert by hand: scaling.hertz(modes.frequencies)"
    scaling = require_scaling(modes.beam.scaling, "modes.frequencies_hz", "a dimensionless beam", hint)
    return scaling.hertz(modes.frequencies)


def error_estimate_hz(modes: Modes) -> FloatArray:
    """The error estimates of :func:`frequencies_hz`, in Hz: ``modes.error_estimate`` / (2π t_ref).

    Parameters
    ----------
    modes
        Modes of a beam that carries its SI scaling.

    Returns
    -------
    FloatArray
        The estimated absolute error of each fn in Hz, shape (n,); a dimensionless beam raises
        :class:`~pretwist.errors.InvalidInputError`.

    Examples
    --------
    >>> from pretwist.units import Scaling
    >>> beam = Beam.uniform().with_scaling(Scaling(length=2.0, rigidity=4.2e4, mass=15.7))
    >>> modes = natural_frequencies(beam, Ends.from_restraints(left="clamped", right="free"), 1)
    >>> bool(error_estimate_hz(modes)[0] < 1e-9 * frequencies_hz(modes)[0])
    True
    """
    hint = "or convert by hand: scaling.hertz(modes.error_estimate)"
    scaling = require_scaling(modes.beam.scaling, "modes.error_estimate_hz", "a dimensionless beam", hint)
    return scaling.hertz(modes.error_estimate)
