"""Statics: the integral functions (A9), the shifting functions (A1)–(A8) and
the exact element stiffness matrix (57)–(58).

The shifting functions gi(ξ), ḡi(ξ) (i = 1..8) are the static deflections in
z and y of the restrained beam under a unit value of the i-th boundary input:
they solve Eqs. (16)–(17) with the boundary conditions (18)–(25), whose
right-hand sides are δij.  Integrating (16)–(17) gives (A1)–(A4)::

    Sw = (Byy g'' + Byz ḡ'')' = c1          Mw = Byy g'' + Byz ḡ'' = c1 ξ + c2
    Sv = (Bzz ḡ'' + Byz g'')' = c3          Mv = Bzz ḡ'' + Byz g'' = c3 ξ + c4

(Mw = −Mz and Sw = −Qz in the paper's notation), and integrating the
curvatures (A5)–(A8)::

    g' = Σⱼ cⱼ ωⱼ(ξ) + c5         g = Σⱼ cⱼ wⱼ(ξ) + c5 ξ + c6
    ḡ' = Σⱼ cⱼ φⱼ(ξ) + c7         ḡ = Σⱼ cⱼ vⱼ(ξ) + c7 ξ + c8

with the integral functions of (A9).  Instead of the closed forms (A10)–(A11),
which divide by γ11, γ21, γ31, γ41 and fail when the left end is free in any
sense, the eight constants are found by solving the boundary conditions
(18)–(25) as one 8×8 linear system for all eight right-hand sides at once.
That works for any ends without a rigid-body motion; ends that allow one are
statically singular and raise :class:`~pretwist.errors.StaticallySingularError`.

The integral functions are computed from adaptive piecewise Chebyshev series
of the compliances B⁻¹ (see :mod:`pretwist.model._chebyshev`), integrated exactly, so
they reach near machine precision for smooth laws; table laws are integrated
piecewise between their stations.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._tables import format_table
from .._values import freeze_arrays
from ..errors import StaticallySingularError
from ..model._chebyshev import PiecewiseChebyshev, fit
from ..model.beam import Beam
from ..model.ends import QUANTITY_NAMES, Ends, Plane, end_quantities
from ..model.structure import Structure

__all__ = [
    "IntegralFunctions",
    "GeneralShiftingFunctions",
    "Shifting",
    "ShiftingFunctions",
    "ShiftingValues",
    "StiffnessMatrix",
    "integral_functions",
    "shifting_functions",
    "stiffness_matrix",
    "SYMMETRIC_DOFS",
]

FloatArray = NDArray[np.float64]

#: Degrees of freedom of :attr:`StiffnessMatrix.symmetric`, in order.
SYMMETRIC_DOFS: tuple[str, ...] = ("W(0)", "W'(0)", "W(1)", "W'(1)", "V(0)", "V'(0)", "V(1)", "V'(1)")
# paper index i (0-based) of each symmetric dof: W(0) is i=2, W'(0) is i=1, ...
_SYMMETRIC_FROM_PAPER = np.array([QUANTITY_NAMES.index(name) for name in SYMMETRIC_DOFS])


@dataclass(frozen=True)
class IntegralFunctions:
    """ωⱼ, wⱼ, φⱼ, vⱼ (j = 1..4) of Eq. (A9) for one beam.

    Attributes
    ----------
    error_estimate
        Estimated max-norm error of the integrals, from the discarded tails of
        the Chebyshev series.

    Examples
    --------
    >>> f = integral_functions(Beam.uniform())
    >>> np.round(f.w(np.array([1.0]))[:2, 0], 12)  # w1 = ∫∫ξ, w2 = ∫∫1 at ξ = 1
    array([0.16666667, 0.5       ])
    """

    first: PiecewiseChebyshev  # the six distinct first integrals ∫ξC, ∫C of (Czz, Cyz, Cyy)
    second: PiecewiseChebyshev  # their running integrals
    error_estimate: float

    # columns of the six distinct integrands: ξCzz, Czz, ξCyz, Cyz, ξCyy, Cyy
    _OMEGA = (0, 1, 2, 3)
    _PHI = (2, 3, 4, 5)

    def omega(self, xi: ArrayLike) -> FloatArray:
        """ω1..ω4 at ``xi``; shape (4, n_xi)."""
        return self.first(xi)[list(self._OMEGA)]

    def phi(self, xi: ArrayLike) -> FloatArray:
        """φ1..φ4 at ``xi``; shape (4, n_xi).  φ1 = ω3 and φ2 = ω4."""
        return self.first(xi)[list(self._PHI)]

    def w(self, xi: ArrayLike) -> FloatArray:
        """w1..w4 = ∫₀^ξ ωⱼ; shape (4, n_xi)."""
        return self.second(xi)[list(self._OMEGA)]

    def v(self, xi: ArrayLike) -> FloatArray:
        """v1..v4 = ∫₀^ξ φⱼ; shape (4, n_xi)."""
        return self.second(xi)[list(self._PHI)]


def integral_functions(beam: Beam) -> IntegralFunctions:
    """Compute the integral functions (A9) of ``beam`` to near machine precision.

    Parameters
    ----------
    beam
        The beam (T = k = 0).

    Returns
    -------
    IntegralFunctions

    Examples
    --------
    >>> f = integral_functions(Beam.uniform(rigidity=2.0))
    >>> np.round(f.omega(np.array([1.0]))[:, 0], 12)   # ∫ξ/2, ∫1/2, 0, 0
    array([0.25, 0.5 , 0.  , 0.  ])
    """

    def compliances(x: FloatArray) -> FloatArray:
        czz, cyz, cyy = beam.compliance(x)
        return np.stack([czz, cyz, cyy])

    base = fit(compliances, breakpoints=beam.breakpoints)
    with_x = base.times_x()
    integrands = _interleave(with_x, base)  # ξCzz, Czz, ξCyz, Cyz, ξCyy, Cyy
    first = integrands.integral()
    second = first.integral()
    return IntegralFunctions(first, second, float(np.max(second.error + first.error)))


def _interleave(a: PiecewiseChebyshev, b: PiecewiseChebyshev) -> PiecewiseChebyshev:
    stacked = a.stack(b)  # columns a0 a1 a2 b0 b1 b2
    order = [0, 3, 1, 4, 2, 5]
    return stacked.columns(order)


class ShiftingValues(NamedTuple):
    """gi, ḡi and their derived quantities at stations; every field has shape (8, n_xi).

    ``moment`` is Mw = Byy g'' + Byz ḡ'' (= −Mz,i of A2) and ``shear`` is
    Sw = Mw' − T g' (= −Qz,i of A1 when T = 0); ``moment_bar``/``shear_bar`` are Mv (= −My,i) and
    Sv (= −Qy,i) of (A3)–(A4).

    Examples
    --------
    >>> s = shifting_functions(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"))
    >>> v = s.evaluate(np.array([1.0]))
    >>> round(float(v.g[5, 0]), 12)  # g6: the tip under a unit tip shear, 1/3
    0.333333333333
    """

    g: FloatArray
    slope: FloatArray
    moment: FloatArray
    shear: FloatArray
    gbar: FloatArray
    slope_bar: FloatArray
    moment_bar: FloatArray
    shear_bar: FloatArray


def end_values(values: ShiftingValues) -> FloatArray:
    """The boundary quantities i = 1..8 (W'(0), W(0), V'(0), V(0), then at ξ = 1) of shifting
    values evaluated at ξ = (0, 1); (8, columns).

    Examples
    --------
    >>> s = shifting_functions(Beam.uniform(), Ends.from_restraints(left="clamped", right="clamped"))
    >>> np.abs(np.round(end_values(s.evaluate(np.array([0.0, 1.0])))[1], 12))  # g2: unit W(0), nothing else
    array([0., 1., 0., 0., 0., 0., 0., 0.])
    """
    # the shifting values as states y = (W, W', ·, ·, V, V', ·, ·) at both ends: (columns, 2, 8)
    states = np.zeros(values.g.shape + (8,))
    states[..., 0], states[..., 1] = values.g, values.slope
    states[..., 4], states[..., 5] = values.gbar, values.slope_bar
    return end_quantities(states[:, 0], states[:, 1]).T


class _ShiftingMethods:
    """What both kinds of shifting functions offer, from their :meth:`evaluate`."""

    ends: Ends

    def evaluate(self, xi: ArrayLike) -> ShiftingValues:
        raise NotImplementedError

    def extension(self, xi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Φ and U of each gᵢ, (8, n_xi) each: zeros for a beam in bending only (a coupled
        beam's come from :meth:`GeneralShiftingFunctions.extension`)."""
        n = np.atleast_1d(np.asarray(xi, dtype=float)).size
        return np.zeros((8, n)), np.zeros((8, n))

    def g(self, xi: ArrayLike) -> FloatArray:
        """g1..g8 at ``xi``; shape (8, n_xi)."""
        return self.evaluate(xi).g

    def gbar(self, xi: ArrayLike) -> FloatArray:
        """ḡ1..ḡ8 at ``xi``; shape (8, n_xi)."""
        return self.evaluate(xi).gbar

    def boundary_residual(self) -> float:
        """Max |B0 y(0) + B1 y(1) − I| over the conditions (18)–(25); ~1e-15 when solved."""
        b0, b1 = self.ends.boundary_matrices()
        values = self.evaluate(np.array([0.0, 1.0]))
        y = np.stack(values)  # (8 state, 8 i, 2)
        lhs = b0 @ y[:, :, 0] + b1 @ y[:, :, 1]
        return float(np.max(np.abs(lhs - np.eye(8))))

    def to_dict(self, xi: ArrayLike) -> dict[str, object]:
        """g1..g8 and ḡ1..ḡ8 at ``xi``, (8, n_xi): what ``pretwist shifting --json`` prints."""
        x = np.atleast_1d(np.asarray(xi, dtype=float))
        values = self.evaluate(x)
        return {"xi": x, "g": values.g, "gbar": values.gbar}

    def to_table(self, xi: ArrayLike) -> str:
        """g1..g8 and ḡ1..ḡ8 at ``xi`` as text, under a line with the condition number and the
        error estimate: what ``pretwist shifting`` prints."""
        x = np.atleast_1d(np.asarray(xi, dtype=float))
        values = self.evaluate(x)
        condition = getattr(self, "condition_number", None)
        estimate = float(getattr(self, "error_estimate", 0.0))
        shown = "" if condition is None else f"condition number {condition:.3g}, "
        lines = [f"shifting functions ({shown}error estimate {estimate:.2g})"]
        for name, table in (("g", values.g), ("gbar", values.gbar)):
            header = ["xi"] + [f"{name}{i}" for i in range(1, 9)]
            lines += ["", format_table(header, [[v, *table[:, k]] for k, v in enumerate(x)])]
        return "\n".join(lines)


@dataclass(frozen=True, kw_only=True)
class ShiftingFunctions(_ShiftingMethods):
    """The eight pairs of shifting functions (gi, ḡi) of a restrained beam.

    Attributes
    ----------
    ends
        The end restraints the functions satisfy.
    integrals
        The integral functions (A9) they are built from.
    coefficients
        c_{j,i} of (A5)–(A8): ``coefficients[j-1, i-1]``, shape (8, 8).
    condition_number
        2-norm condition number of the boundary system that gave them.
    error_estimate
        Estimated max-norm error of any gi, ḡi on [0, 1].

    Examples
    --------
    >>> s = shifting_functions(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"))
    >>> type(s).__name__, s.condition_number is not None
    ('ShiftingFunctions', True)
    """

    ends: Ends
    integrals: IntegralFunctions
    coefficients: FloatArray
    condition_number: float
    error_estimate: float

    def __post_init__(self) -> None:
        freeze_arrays(self)  # results are values: read-only arrays

    def evaluate(self, xi: ArrayLike) -> ShiftingValues:
        """All eight gi, ḡi with slopes, moments and shears at ``xi`` (1-D)."""
        x = np.atleast_1d(np.asarray(xi, dtype=float))
        y = _state_basis(self.integrals, x)  # (8 state, 8 c, n)
        s = np.einsum("sjn,ji->sin", y, self.coefficients)
        return ShiftingValues(s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7])


def _state_basis(f: IntegralFunctions, x: FloatArray) -> FloatArray:
    """Y(ξ) with y(ξ) = Y(ξ) c for the static state; shape (8, 8, n)."""
    n = x.size
    first, second = f.first(x), f.second(x)
    omega, phi = first[list(f._OMEGA)], first[list(f._PHI)]
    w, v = second[list(f._OMEGA)], second[list(f._PHI)]
    one = np.ones(n)
    y = np.zeros((8, 8, n))
    y[0, :4], y[0, 4], y[0, 5] = w, x, one  # W  (A6)
    y[1, :4], y[1, 4] = omega, one  # W' (A5)
    y[2, 0], y[2, 1] = x, one  # Mw (A2)
    y[3, 0] = one  # Sw (A1)
    y[4, :4], y[4, 6], y[4, 7] = v, x, one  # V  (A8)
    y[5, :4], y[5, 6] = phi, one  # V' (A7)
    y[6, 2], y[6, 3] = x, one  # Mv (A4)
    y[7, 2] = one  # Sv (A3)
    return y


@dataclass(frozen=True, kw_only=True)
class GeneralShiftingFunctions(_ShiftingMethods):
    """The eight pairs of shifting functions of a beam whose operator has a tension or springs.

    The closed forms (A1)–(A13) integrate Sw' = 0 and Mw' = Sw, which hold only for
    T = 0 and k = 0 in bending only.  These solve the operator's static state equation
    (Sw' = kW W, Mw' = Sw + T W', :mod:`pretwist.model.operator`; a coupled beam's 12-state
    equation, :func:`~pretwist.model.operator.coupled_state_matrix`) with the boundary conditions
    (18)–(25) by the general boundary-value path,
    :func:`pretwist.solvers._collocation.static_states`.  Same interface as
    :class:`ShiftingFunctions`; ``shear`` is Sw = Mw' − T W' (less gw Φ for a rotating coupled
    beam), and :meth:`extension` gives a coupled beam's twist and axial fields.

    Attributes
    ----------
    ends
        The end restraints the functions satisfy.
    error_estimate
        Estimated max-norm error of any gi, ḡi on [0, 1].
    end_error
        Estimated errors of the end states of each gi: (8 i, n state, 2 ends).

    Examples
    --------
    >>> s = shifting_functions(Beam.uniform().with_tension(5.0), Ends.from_restraints(left="clamped", right="free"))
    >>> type(s).__name__, s.condition_number
    ('GeneralShiftingFunctions', None)
    """

    ends: Ends
    states: Callable[[FloatArray], FloatArray] = field(repr=False, compare=False)
    error_estimate: float
    end_error: FloatArray = field(repr=False, compare=False)

    condition_number = None  # no 8×8 boundary system: the boundary rows are part of the shooting solve

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def evaluate(self, xi: ArrayLike) -> ShiftingValues:
        """All eight gi, ḡi with slopes, moments and shears at ``xi`` (1-D)."""
        x = np.atleast_1d(np.asarray(xi, dtype=float))
        s = np.swapaxes(self.states(x), 0, 1)  # (n state, 8 i, n_xi): the bending states are the first 8
        return ShiftingValues(*s[:8])

    def extension(self, xi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """A coupled beam's twist and axial shifting functions: Φ and U of each gᵢ at ``xi``,
        (8 i, n_xi) each (rows 8 and 10 of its state; zeros for a field the beam does not have).

        Examples
        --------
        >>> from pretwist.model.coupling import CoupledSection
        >>> beam = Beam.principal(B1=1.0, B2=4.0, twist=0.3).with_coupling(
        ...     CoupledSection.of(torsion=0.5, axial=1e3, flap_inertia=1e-3, edge_inertia=2e-3, tension_offset=0.02))
        >>> phi, u = shifting_functions(beam, Ends.from_restraints(left="clamped", right="free")).extension([1.0])
        >>> phi.shape, bool(abs(u[5, 0]) > 0)  # a tip force stretches the axis through the tension offset
        ((8, 1), True)
        """
        x = np.atleast_1d(np.asarray(xi, dtype=float))
        states = self.states(x)  # (8 i, n state, n_xi)
        zero = np.zeros((states.shape[0], x.size))
        size = states.shape[1]
        return (states[:, 8] if size > 8 else zero), (states[:, 10] if size > 10 else zero.copy())


#: Shifting functions by either path.
Shifting = ShiftingFunctions | GeneralShiftingFunctions

#: Relative tolerance of the general static path (its round-off floor is about 1e-13).
STATIC_TOLERANCE = 1e-11


def check_statically_determinate(structure: Structure) -> None:
    """Raise :class:`StaticallySingularError` if the structure has a rigid-body motion (its ends
    allow one that its span does not resist: a foundation resists every one, a tension every
    rotation).

    Examples
    --------
    >>> cantilever = Structure(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"))
    >>> check_statically_determinate(cantilever)  # no rigid motion: passes
    """
    problems = []
    names = ("the twist (torsion springs, ends.torsion)", "the axial motion (axial springs, ends.axial)")
    for name, rigid in zip(names, structure.extension_rigid, strict=True):
        if rigid:  # a coupled beam whose ends hold neither its twist nor its axial motion
            problems.append(f"{name} can move rigidly: neither end holds it; give a spring at one end")
    for plane, motions in structure.rigid_motions().items():
        if motions.shape[0] == 0:
            continue
        label = (
            "W (z plane, beta1, beta2, beta5, beta6)" if plane is Plane.Z else "V (y plane, beta3, beta4, beta7, beta8)"
        )
        problems.append(f"{label} can move rigidly: {_describe_motions(motions)}")
    if problems:
        raise StaticallySingularError(
            f"ends = {structure.describe()}: statically singular, no static solution exists; " + "; ".join(problems)
        )


def _describe_motions(motions: FloatArray) -> str:
    if motions.shape[0] == 2:
        return "both translation and rotation are unrestrained; add a translational spring and one more restraint"
    a, b = motions[0]
    if abs(b) < 1e-12:
        return "translation is unrestrained; add a translational spring (beta2/beta6 or beta4/beta8 > 0)"
    pivot = -a / b
    if abs(pivot) < 1e-12:
        where = "xi = 0"
    elif abs(pivot - 1) < 1e-12:
        where = "xi = 1"
    else:
        where = f"xi = {pivot:g}"
    return f"rotation about {where} is unrestrained; add a rotational spring or a second translational one"


def shifting_functions(
    beam: Beam, ends: Ends, *, integrals: IntegralFunctions | None = None, general: bool = False
) -> Shifting:
    """Solve Eqs. (16)–(25) for the eight shifting functions of ``beam`` with ``ends``.

    For the operator of Eqs. (3)–(4) (no tension, no springs) they come from the closed
    forms (A1)–(A9) (:class:`ShiftingFunctions`); with a tension or a foundation, for a coupled
    beam (its twist and extension, :mod:`pretwist.model.coupling`: the static problem of its
    12-state equation, with homogeneous twist and axial conditions), or with ``general=True``,
    from the general boundary-value path (:class:`GeneralShiftingFunctions`, whose
    :meth:`~GeneralShiftingFunctions.extension` gives a coupled beam's Φ and U of each gᵢ).

    Raises
    ------
    StaticallySingularError
        If the ends allow a rigid-body motion (free–free, hinged–free, ...).

    Parameters
    ----------
    beam, ends
        The beam and its end restraints (statically determinate).
    integrals
        Integral functions already computed for this beam.
    general
        Use the general static boundary-value path even when T = k = 0.

    Returns
    -------
    ShiftingFunctions or GeneralShiftingFunctions
        gᵢ and ḡᵢ with their slopes, moments and shears at any stations.

    Examples
    --------
    Uniform untwisted clamped–hinged beam, unit displacement at ξ = 1 (Eq. 56):

    >>> ends = Ends.from_restraints(left="clamped", right="hinged")
    >>> sf = shifting_functions(Beam.uniform(), ends)
    >>> xi = np.array([0.5])
    >>> float(sf.g(xi)[5, 0]), 1.5 * 0.25 - 0.5 * 0.125
    (0.3125, 0.3125)
    """
    structure = Structure(beam, ends)
    check_statically_determinate(structure)
    if general or not structure.operator.is_classical or beam.is_coupled:
        from ._collocation import static_states  # here: the collocation solvers import scipy.optimize

        states, estimate, end_error = static_states(structure, np.eye(8), STATIC_TOLERANCE)
        return GeneralShiftingFunctions(
            ends=ends, states=states, error_estimate=float(np.max(estimate)), end_error=end_error
        )
    f = integrals if integrals is not None else integral_functions(beam)
    b0, b1 = ends.boundary_matrices()
    y = _state_basis(f, np.array([0.0, 1.0]))
    system = b0 @ y[:, :, 0] + b1 @ y[:, :, 1]  # (8 conditions, 8 c)
    coefficients = np.asarray(np.linalg.solve(system, np.eye(8)), dtype=float)
    cond = float(np.linalg.cond(system))
    entry_error = np.abs(b1) @ _state_error(f)
    error = _coefficient_error(coefficients, system, entry_error)
    # g = Y c: the error of c times the size of Y, plus c times the error of Y
    size = float(np.max(np.abs(y)))
    error = error * max(size, 1.0) + f.error_estimate * float(np.max(np.abs(coefficients)))
    return ShiftingFunctions(
        ends=ends, integrals=f, coefficients=coefficients, condition_number=cond, error_estimate=error
    )


def _state_error(f: IntegralFunctions) -> FloatArray:
    """Error bounds of the entries of Y(1) in :func:`_state_basis`; shape (8, 8)."""
    e1, e2 = f.first.error, f.second.error
    e = np.zeros((8, 8))
    e[0, :4], e[1, :4] = e2[list(f._OMEGA)], e1[list(f._OMEGA)]
    e[4, :4], e[5, :4] = e2[list(f._PHI)], e1[list(f._PHI)]
    return e


def _coefficient_error(coefficients: FloatArray, system: FloatArray, entry_error: FloatArray) -> float:
    """First-order componentwise bound on the error of C = A⁻¹.

    δC = −C δA C with |δA| ≤ ``entry_error`` (the integral functions' error in
    the entries of A where they appear; the γ's are exact), so
    |δC| ≤ |C| |δA| |C|, plus the round-off of the solve.
    """
    eps = np.finfo(float).eps
    magnitude = np.abs(coefficients)
    propagated = magnitude @ entry_error @ magnitude
    # a posteriori: the solve's residual R = A C − I gives δC ≈ C R (one refinement step)
    residual = system @ coefficients - np.eye(8)
    roundoff = float(np.max(magnitude @ np.abs(residual))) + eps * float(np.max(magnitude))
    return float(np.max(propagated)) + roundoff


@dataclass(frozen=True, kw_only=True)
class StiffnessMatrix:
    """The exact 8×8 stiffness matrix of a pretwisted nonuniform element (Eqs. 57–58).

    Attributes
    ----------
    paper
        [kij] of Eq. (57): rows are the end forces
        (−Qz(0), Mz(0), Qz(1), −Mz(1), −Qy(0), My(0), Qy(1), −My(1)) and columns
        the end displacements in the paper's order i = 1..8
        (W'(0), W(0), V'(0), V(0), W'(1), W(1), V'(1), V(1)).
    symmetric
        The same relation with columns reordered to :data:`SYMMETRIC_DOFS`, the
        displacements conjugate to the rows; symmetric by Maxwell–Betti,
        positive semidefinite, with the four rigid motions as null space.
    dofs
        Names of the symmetric ordering.
    error_estimate
        Estimated max-norm error of the entries.

    Sign conventions: −Qz = Sw = (Byy W'' + Byz V'')' and −Mz = Mw = Byy W'' +
    Byz V'' (A1–A2), so row 1 is the end force at ξ = 0 conjugate to W(0) in
    the work done on the element, row 2 the end moment conjugate to W'(0), and
    so on.

    Examples
    --------
    >>> k = stiffness_matrix(Beam.uniform())
    >>> np.round(k.symmetric[:2, :2], 10)  # Paz's 12 and 6 (L = EI = 1)
    array([[12.,  6.],
           [ 6.,  4.]])
    """

    paper: FloatArray
    symmetric: FloatArray
    dofs: tuple[str, ...]
    error_estimate: float

    def __post_init__(self) -> None:
        freeze_arrays(self)  # results are values: read-only arrays

    def dimensional(self, *, length: float, reference_rigidity: float) -> FloatArray:
        """The symmetric matrix in physical units for an element of ``length`` (m) and E(0)Iyy(0) (N m²).

        Displacements are W = w/L and forces F* = f* L²/EI0 (shears) or f* L/EI0
        (moments), so k_dim = EI0/L³ for force/displacement, EI0/L² for
        force/rotation and EI0/L for moment/rotation.
        """
        is_displacement = np.array([not name.startswith(("W'", "V'")) for name in self.dofs])
        row = np.where(is_displacement, reference_rigidity / length**2, reference_rigidity / length)
        col = np.where(is_displacement, 1.0 / length, 1.0)
        return np.asarray(row[:, None] * self.symmetric * col[None, :], dtype=float)

    def to_dict(self) -> dict[str, object]:
        """Both orders of the matrix and the dof names: what ``pretwist stiffness --json`` prints."""
        return {"matrix": self.paper, "symmetric": self.symmetric, "dofs": list(self.dofs)}

    def to_table(self) -> str:
        """Both orders of the matrix as text: what ``pretwist stiffness`` prints."""
        rows_paper = ["-Qz(0)", "Mz(0)", "Qz(1)", "-Mz(1)", "-Qy(0)", "My(0)", "Qy(1)", "-My(1)"]
        lines = [f"element stiffness matrix, Eq. (57) order (error estimate {self.error_estimate:.2g})", ""]
        lines.append(format_table(["", *QUANTITY_NAMES], [[r, *self.paper[i]] for i, r in enumerate(rows_paper)]))
        lines += ["", "symmetric (energy-consistent) order", ""]
        lines.append(format_table(["", *self.dofs], [[d, *self.symmetric[i]] for i, d in enumerate(self.dofs)]))
        return "\n".join(lines)


def stiffness_matrix(beam: Beam, *, general: bool = False) -> StiffnessMatrix:
    """The exact element stiffness matrix of ``beam`` (Eqs. 57–58).

    It is built from the clamped–clamped shifting functions (case 3 of the
    Appendix): column i holds the end forces for a unit displacement i.  With a
    tension or a foundation (or ``general=True``) they come from the general
    boundary-value path, and the matrix includes the geometric stiffness of T and
    the foundation's.

    Parameters
    ----------
    beam
        The element.
    general
        Use the general static boundary-value path even when T = k = 0.

    Returns
    -------
    StiffnessMatrix
        In the paper's order and in the symmetric order, with its error estimate.

    Examples
    --------
    >>> k = stiffness_matrix(Beam.uniform())
    >>> np.round(k.symmetric[:4, :4], 9)   # Paz's matrix for EI = L = 1
    array([[ 12.,   6., -12.,   6.],
           [  6.,   4.,  -6.,   2.],
           [-12.,  -6.,  12.,  -6.],
           [  6.,   2.,  -6.,   4.]])
    """
    clamped = Ends.from_restraints(left="clamped", right="clamped")
    sf = shifting_functions(beam, clamped, general=general)
    k = _end_forces(sf)
    symmetric = k[:, _SYMMETRIC_FROM_PAPER]
    if isinstance(sf, ShiftingFunctions):
        # the entries are the coefficients c themselves
        c = sf.coefficients
        _, b1 = clamped.boundary_matrices()
        entry_error = np.abs(b1) @ _state_error(sf.integrals)
        error = _coefficient_error(c, np.asarray(np.linalg.inv(c), dtype=float), entry_error)
    else:
        error = float(np.max(sf.end_error[:, [2, 3, 6, 7], :]))  # the moments and shears
    return StiffnessMatrix(paper=k, symmetric=symmetric, dofs=SYMMETRIC_DOFS, error_estimate=error)


def _end_forces(sf: Shifting) -> FloatArray:
    """Eq. (58) from the end states of the clamped–clamped shifting functions: column i
    holds (Sw(0), −Mw(0), −Sw(1), Mw(1), Sv(0), −Mv(0), −Sv(1), Mv(1)) of gi, ḡi.

    For T = 0 these are c1, −c2, −c1, c1 + c2 (and c3, c4 in y) of (A1)–(A4)."""
    v = sf.evaluate(np.array([0.0, 1.0]))
    return np.stack(
        [v.shear[:, 0], -v.moment[:, 0], -v.shear[:, 1], v.moment[:, 1],
         v.shear_bar[:, 0], -v.moment_bar[:, 0], -v.shear_bar[:, 1], v.moment_bar[:, 1]]
    )  # fmt: skip
