"""The transfer-matrix eigen-solver for Eq. (38), made robust at any frequency.

The paper obtains its eigensolutions from Lin's transfer-matrix method: the state
y = (W, W', Mw, Sw, V, V', Mv, Sv) obeys the operator's state equation y' = (A0 + λ A1) y
(:func:`pretwist.model.operator.state_matrix`, with its tension and springs; λ = Λ²), and the
frequency determinant comes from the transfer matrix across the span.  One transfer matrix
over [0, 1] is hopelessly ill-conditioned at high frequency (its entries grow like e^{√Λ}),
so here:

1. The span is cut into sub-elements short enough that each one's
   clamped–clamped frequency exceeds the trial one (a rigorous bound from the
   Rayleigh quotient: Λcc ≥ 4.730²/h² · √(min eig B / max M)).
2. Each sub-element's transfer matrix is computed by Chebyshev collocation of
   the state equation (:mod:`pretwist.solvers._collocation`, spectrally accurate), and turned into its exact
   dynamic stiffness matrix, which relates the end displacements
   (W, W', V, V') to the conjugate end forces (Sw, −Mw, Sv, −Mv at the left,
   −Sw, Mw, −Sv, Mv at the right).
3. The sub-elements are assembled with the end springs into the global
   dynamic stiffness K(λ), symmetric, whose negative eigenvalues count the
   natural frequencies below Λ (Wittrick–Williams; no sub-element has a
   clamped–clamped frequency below Λ by step 1).  Bisection on that count
   brackets every root, of any multiplicity, so none can be missed; each
   bracket is then closed by Brent's method on the eigenvalue branch of K(λ)
   that crosses zero there.
4. Each root is refined by the Rayleigh quotient of the method's own mode
   states, after two steps of inverse iteration, with the energies summed by
   quadrature (relative accuracy where the branch root has only ε‖K‖
   absolute: near-rigid modes of soft springs, stiff springs).  Three times
   the spread of two refinement passes and of the difference from a finer
   collocation, plus a round-off floor of 2e-11, make the error estimate
   (typically 1e-11 to 1e-10 relative on Λ: the collocation states carry
   that much round-off); a root whose estimate exceeds both the tolerance
   and 1e-9 raises :class:`~pretwist.errors.ConvergenceError` rather than
   return it.

Sub-elements are cut at least as fine as :attr:`Beam.coefficient_panels`, so
that fast-varying laws are resolved.  This module shares no numerical code
with the Galerkin solver.

A coupled beam (:mod:`pretwist.model.coupling`) takes the same steps on its 12 states
(W, W', Mw, Sw, V, V', Mv, Sv, Φ, Tφ, U, N; 10 without an axial field) of
:func:`~pretwist.model.operator.coupled_state_matrix`: each node has the six displacements
(W, W', V, V', Φ, U) with the torque Tφ and the axial force N conjugate to the last two (signed
as the moments), the twist and axial springs and end bodies enter from
:attr:`Structure.extension_terms <pretwist.model.structure.Structure.extension_terms>`, the
sub-elements follow the coupled Rayleigh bound of
:func:`~pretwist.solvers._collocation.coupled_clamped_bound`, the Rayleigh quotient sums
:func:`~pretwist.model.operator.coupled_state_terms` (the complementary energy in Mw, Mv, N, Tφ)
over :func:`~pretwist.model.operator.mass_terms`, and a free twist or a free axial translation
is a rigid mode (:func:`rigid_count`).  The mode shapes keep every state
(``modes._shapes.fields(xi)``: ``"P"`` the twist, ``"Tp"``, ``"U"``, ``"N"``), and are
orthonormal in the coupled mass product.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize
from numpy.typing import NDArray

from ..errors import ConvergenceError, UnstableError
from ..model.beam import Beam
from ..model.ends import BOUNDARY_QUANTITIES, Ends, Plane, end_quantities
from ..model.operator import (
    COUPLED_STATE_INDEX,
    STATE_INDEX,
    BeamOperator,
    PointTerms,
    coupled_state_matrix,
    coupled_state_terms,
    mass_product,
    mass_terms,
    stiffness_terms,
)
from ..model.structure import Structure
from ._collocation import (
    CHECK_COLLOCATION,
    CollocationModel,
    StateLayout,
    boundary_rows,
    end_terms,
    interpolate,
    layout_of,
    model_for,
    quadrature_weights,
    shooting_solve,
)
from .modes import SIGN_GRID, Modes, ModeShapes, Shapes, same_frequency, state_extension

__all__ = ["transfer_modes", "count_below"]

FloatArray = NDArray[np.float64]

EPS = np.finfo(float).eps

_REFUSAL = 1e-9  # a transfer root whose relative estimate (on Λ) exceeds this raises ConvergenceError
_ROUNDOFF = 2e-11  # relative floor of a transfer root's error estimate (see _rayleigh_refined)
# the quantities of each end in the order of a node's nodal values (W, W', V, V')
_NODAL = tuple(sorted(BOUNDARY_QUANTITIES[:4], key=lambda q: q.nodal)), tuple(
    sorted(BOUNDARY_QUANTITIES[4:], key=lambda q: q.nodal)
)
# the state rows of a node's nodal values (W, W', V, V')
_DISPLACEMENT = np.array([q.state for q in _NODAL[0]])


def _element_stiffness(T: FloatArray, layout: StateLayout | None = None) -> FloatArray:
    """Dynamic stiffness of each sub-element from its transfer matrix T; (n_sub, 8, 8).

    Order of the end displacements: (W, W', V, V') at the left, then at the right; for a coupled
    beam (``layout``) (W, W', V, V', Φ[, U]) at each end, with the conjugate forces Tφ, N signed
    as the slopes' moments, (n_sub, n, n).
    """
    if layout is not None and layout.size != 8:
        return _coupled_element_stiffness(T, layout)
    n_sub = T.shape[0]
    eye = np.eye(8)
    G = np.concatenate([np.broadcast_to(eye[_DISPLACEMENT], (n_sub, 4, 8)), T[:, _DISPLACEMENT, :]], axis=1)
    # the conjugate end forces with the signs of Eqs. (5)–(12): Sw, −Mw, Sv, −Mv at the left,
    # −Sw, Mw, −Sv, Mv at the right
    left, right = np.zeros((4, 8)), np.zeros((4, 8))
    for forces, quantities in ((left, _NODAL[0]), (right, _NODAL[1])):
        for q in quantities:
            forces[q.nodal, q.conjugate] = q.sign
    F = np.concatenate([np.broadcast_to(left, (n_sub, 4, 8)), right @ T], axis=1)
    Dyn = F @ np.linalg.inv(G)
    return np.asarray(0.5 * (Dyn + np.swapaxes(Dyn, 1, 2)), dtype=float)


def _coupled_element_stiffness(T: FloatArray, layout: StateLayout) -> FloatArray:
    """:func:`_element_stiffness` for the n states of a coupled beam; (n_sub, n, n)."""
    n_sub, n = T.shape[0], layout.size
    d = layout.nodal
    rows = layout.displacements
    G = np.concatenate([np.broadcast_to(np.eye(n)[rows], (n_sub, d, n)), T[:, rows, :]], axis=1)
    F = np.concatenate([np.broadcast_to(layout.forces(0), (n_sub, d, n)), layout.forces(1) @ T], axis=1)
    Dyn = F @ np.linalg.inv(G)
    return np.asarray(0.5 * (Dyn + np.swapaxes(Dyn, 1, 2)), dtype=float)


def _global_stiffness(model: CollocationModel, structure: Structure, lam: float) -> FloatArray:
    """S K(λ) S: the assembled dynamic stiffness (springs added, rigid dofs removed),
    congruence-scaled by a fixed diagonal S.

    S = diag(K_static)^(-1/2) of the free sub-elements balances the mixed
    displacement/slope scales (entries ~B/h³ against ~B/h).  A fixed congruence
    keeps the inertia (Sylvester) and the monotone eigenvalue branches, and makes
    the branch that crosses zero far less sensitive to round-off.
    """
    K, _ = _assembled(model.fundamental(lam), end_terms(structure), lam, model.elements + 1, model.beam)
    scale = _static_scale(model, structure)
    return np.asarray(K * scale[:, None] * scale[None, :], dtype=float)


def _static_scale(model: CollocationModel, structure: Structure) -> FloatArray:
    """The congruence scale S of :func:`_global_stiffness`, kept on the model per ends."""
    layout = layout_of(model.beam)
    held = end_terms(structure).held
    key = ("static scale", tuple(bool(h) for h in held))
    hit = model.cache.get(key)
    if hit is not None:
        return hit
    if layout.size == 8:
        free = PointTerms.of(Ends(beta=(0.0,) * 8), np.zeros(8), np.zeros(8))
    else:
        zero = np.zeros(layout.size)
        free = PointTerms(zero, zero, zero, np.zeros(layout.size, dtype=bool))
    K, _ = _assembled(model.fundamental(0.0), free, 0.0, model.elements + 1, model.beam)
    keep = np.ones(K.shape[0], dtype=bool)
    keep[_boundary_dofs(model.elements + 1, layout)[held]] = False
    scale = 1.0 / np.sqrt(np.abs(np.diag(K))[keep])
    model.cache[key] = scale
    return scale


def _assembled(
    Y: FloatArray, terms: PointTerms, lam: float, n_nodes: int, beam: Beam
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """The global dynamic stiffness at λ with the point terms on the boundary quantities (the
    springs and the end bodies' k − λm), held dofs removed (``beam`` gives the state's layout)."""
    layout = layout_of(beam)
    d = layout.nodal
    k = _element_stiffness(Y[:, -1], layout)
    K = np.zeros((d * n_nodes, d * n_nodes))
    for e in range(n_nodes - 1):
        s = slice(d * e, d * e + 2 * d)
        K[s, s] += k[e]
    dofs = _boundary_dofs(n_nodes, layout)
    K[dofs, dofs] += terms.dynamic(lam)
    if terms.coupling is not None:  # the end bodies' offsets and products of inertia
        K[np.ix_(dofs, dofs)] += terms.coupling.dynamic(lam)
    keep = np.ones(K.shape[0], dtype=bool)
    keep[dofs[terms.held]] = False
    return K[np.ix_(keep, keep)], keep


def _boundary_dofs(n_nodes: int, layout: StateLayout | None = None) -> NDArray[np.int_]:
    """Global index of each boundary quantity i = 1..8: the end node's nodal value (W, W', V, V');
    with a coupled ``layout``, of each of its end quantities (Φ and U after the eight)."""
    node = (0, n_nodes - 1)
    if layout is None or layout.size == 8:
        return np.array([4 * node[q.end] + q.nodal for q in BOUNDARY_QUANTITIES])
    return np.array([layout.nodal * node[q.end] + q.nodal for q in layout.quantities])



def count_below(structure: Structure, frequency: float, model: CollocationModel | None = None) -> int:
    """Number of natural frequencies strictly below ``frequency`` (Wittrick–Williams).

    Parameters
    ----------
    structure
        The beam with its ends.
    frequency
        Λ.
    model
        Sub-elements to count on, if the caller has them: valid when none has a clamped–clamped
        frequency below Λ, as :func:`model_for` at λ ≥ (Λ/1.5)² gives (default: ``model_for`` at Λ²).

    Returns
    -------
    int
        The number of natural frequencies below Λ (Wittrick–Williams).

    Examples
    --------
    >>> cantilever = Structure(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"))
    >>> count_below(cantilever, 10.0)  # 3.516 twice
    2
    """
    lam = float(frequency) ** 2
    if lam == 0:
        return 0
    if model is None:
        model = model_for(structure.beam, lam)
    elif frequency > model.clamped_bound:
        raise ValueError(f"count_below: the model's counts hold up to {model.clamped_bound:g}, not {frequency:g}")
    return _negative_count(_global_stiffness(model, structure, lam))


def count_below_zero(structure: Structure) -> int:
    """Number of modes with Λ² < 0 (Wittrick–Williams at λ = 0: the static stiffness's negative
    eigenvalues; no sub-element has a clamped–clamped mode below 0)."""
    model = model_for(structure.beam, 1.0)
    K, _ = _assembled(model.fundamental(0.0), end_terms(structure), 0.0, model.elements + 1, model.beam)
    scale = _static_scale(model, structure)
    values = np.linalg.eigvalsh(K * scale[:, None] * scale[None, :])
    return int(np.sum(values < -1e-10 * np.max(np.abs(values))))  # zero modes' round-off is not negative


def _negative_count(K: FloatArray) -> int:
    return int(np.sum(np.linalg.eigvalsh(K) < 0))


def rigid_count(structure: Structure) -> int:
    """The rigid motions of :attr:`Structure.rigid_count`, with a coupled beam's rigid twist and
    axial translation (:attr:`Structure.extension_rigid`)."""
    return structure.rigid_count + sum(structure.extension_rigid)


def _upper_bound(beam: Beam, count: int) -> float:
    """λ_count ≤ (bmax/mmin) λ_⌈count/2⌉ of a uniform clamped–clamped beam (min–max comparison)."""
    _, bmax, mmin, _ = beam.rigidity_bounds
    k = -(-count // 2)
    return float((bmax / mmin) * ((k + 0.6) * np.pi) ** 4)


def transfer_roots(structure: Structure, count: int) -> tuple[FloatArray, CollocationModel]:
    """The first ``count`` eigenvalues λ = Λ² on their branches of K(λ), and the model used.

    Their accuracy is that of the branch (ε‖K‖ absolute); :func:`_rayleigh_refined`
    turns them into the returned roots and gives their error estimates.

    One sub-element model, valid up to a rigorous upper bound of λ_count,
    serves every root.  The count is bisected (geometrically towards 0, where
    soft springs put roots of 1e-8) until each bracket holds one root, or
    holds a cluster narrower than 1e-13 relative (an exact degeneracy).
    """
    rigid, beam = rigid_count(structure), structure.beam
    hi = _upper_bound(beam, count)
    if beam.is_coupled:  # no a-priori bound on the twist and axial modes: from below the first bending
        bmin, _, _, mmax = beam.rigidity_bounds  # mode, raised until the (exact) count holds, so the
        hi = 1.875**4 * bmin / mmax  # model stays as short as the modes asked for need
        for _ in range(60):
            if count_below(structure, np.sqrt(hi)) >= count:
                break
            hi *= 4.0
    if count_below(structure, np.sqrt(hi)) < count:
        raise ConvergenceError(f"transfer-matrix count found fewer than {count} modes below the bound {hi:g}")
    # tighten the bound (each count uses a model valid at its own λ), so fewer sub-elements serve
    while hi > 0 and count_below(structure, np.sqrt(hi / 2)) >= count:
        hi /= 2
    model = model_for(beam, hi)

    def counted(lam: float) -> int:
        return _negative_count(_global_stiffness(model, structure, lam))

    n_hi = counted(hi)
    stack = [(0.0, hi, rigid, n_hi)]
    brackets: list[tuple[float, float, int, int]] = []
    while stack:
        lo, up, n_lo, n_up = stack.pop()
        if n_up <= n_lo or n_lo >= count:
            continue
        if n_up - n_lo == 1 or up - lo <= 1e-13 * up:
            brackets.append((lo, up, n_lo, n_up))
            continue
        if lo == 0.0:
            mid = up / 8
        elif up / lo > 4:
            mid = float(np.sqrt(lo * up))
        else:
            mid = 0.5 * (lo + up)
        n_mid = counted(mid)
        stack.append((mid, up, n_mid, n_up))
        stack.append((lo, mid, n_lo, n_mid))
    values = [0.0] * rigid
    for lo, up, n_lo, n_up in sorted(brackets):
        values += [_close_bracket(model, structure, lo, up, n_lo)] * (n_up - n_lo)
    return np.array(values[:count]), model


def _branch(model: CollocationModel, structure: Structure, lam: float, index: int) -> float:
    """The index-th smallest eigenvalue of K(λ): continuous and decreasing in λ
    (dK/dλ is negative definite), so it crosses zero exactly at the index-th root."""
    return float(np.linalg.eigvalsh(_global_stiffness(model, structure, lam))[index])


def _close_bracket(model: CollocationModel, structure: Structure, lo: float, up: float, index: int) -> float:
    """The root of the index-th branch in (lo, up), which the count says holds it.

    Where round-off makes the count and the branch disagree (the branch does not
    change sign: a root within the noise of K, e.g. near-rigid modes of soft
    springs), the bracket's geometric middle is returned; the Rayleigh refinement
    of :func:`_rayleigh_refined` then finds the root from the states there.
    """
    if lo == 0.0:
        lo = up * 1e-14  # K(0) is singular when rigid motions exist; the root is above this

    def branch(lam: float) -> float:
        return _branch(model, structure, lam, index)

    f_lo, f_up = branch(lo), branch(up)
    if f_lo * f_up > 0:
        return float(np.sqrt(lo * up))
    return float(scipy.optimize.brentq(branch, lo, up, xtol=1e-300, rtol=4 * EPS, maxiter=200))


def transfer_modes(structure: Structure, count: int, tolerance: float) -> Modes:
    """:func:`~pretwist.solvers.frequencies.natural_frequencies` with ``method="transfer"``.

    ``tolerance`` is not a resolution knob here: roots are closed to machine
    precision and the collocation is fixed; the error estimate says what was reached.

    Parameters
    ----------
    structure
        The beam with its ends.
    count
        Number of modes.
    tolerance
        The largest relative error estimate accepted.

    Returns
    -------
    Modes

    Examples
    --------
    >>> cantilever = Structure(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"))
    >>> modes = transfer_modes(cantilever, 2, 1e-11)
    >>> np.round(modes.frequencies, 8)
    array([3.51601527, 3.51601527])
    """
    rigid, beam = rigid_count(structure), structure.beam
    if beam.is_rotating and count_below_zero(structure) > 0:  # only spin softening can make it indefinite
        raise UnstableError(
            "the beam is statically unstable: its dynamic stiffness at Lambda = 0 has a negative eigenvalue "
            "(spin softening or the end masses' softening exceed the stiffness); it has no natural frequency "
            "at these conditions"
        )
    lam, model = transfer_roots(structure, count)
    lam, lam_error = _rayleigh_refined(model, structure, lam, rigid)
    relative = lam_error / (2 * np.maximum(lam, np.finfo(float).tiny))  # on Λ, not Λ²
    if np.any(relative[rigid:] > max(tolerance, _REFUSAL)):
        worst = int(np.argmax(relative))
        raise ConvergenceError(
            f"the transfer-matrix method reached only {relative[worst]:.2g} relative on "
            f"Lambda^2 = {lam[worst]:.6g} (mode {worst + 1}), above the tolerance {tolerance:g}; "
            "use method='galerkin'"
        )
    freq = np.sqrt(np.maximum(lam, 0.0))
    error = np.zeros_like(freq)
    positive = freq > 0
    error[positive] = lam_error[positive] / (2 * freq[positive])
    return Modes(
        beam=beam,
        ends=structure.ends,
        frequencies=np.asarray(freq, dtype=float),
        error_estimate=np.asarray(error, dtype=float),
        rigid_body_modes=rigid,
        method="transfer",
        resolution=f"{model.elements} sub-elements, {model.points} collocation points each",
        _shapes=transfer_shapes(structure, lam, error, model, rigid),
    )


def _rayleigh_refined(
    model: CollocationModel, structure: Structure, lam: FloatArray, rigid: int
) -> tuple[FloatArray, FloatArray]:
    """Roots refined by the Rayleigh quotient of the method's own mode shapes, with honest errors.

    A root closed on an eigenvalue branch of K(λ) carries the absolute round-off
    of K (ε‖K‖, amplified by the collocation solve), which is large relative to
    a near-rigid root of soft springs (λ ~ 1e-8) or to the O(1/β) share of a
    stiff spring.  The Rayleigh quotient of the null state at the root, with
    the energies summed by quadrature of positive terms (∫ mᵀ C m + Σ βᵢ qᵢ²
    over ∫ M (W² + V²)), has relative accuracy, and its error is second order
    in the state's.  Groups of close roots are refined together (Rayleigh–Ritz).
    One pass from the branch roots, then two from the refined roots: three times
    the changes of those two plus the difference from the finer-collocation model,
    plus a round-off floor, make the error estimate.
    """
    lam = lam.copy()
    check = CollocationModel(model.beam, model.edges, CHECK_COLLOCATION)
    lam[rigid:] = _rayleigh_ritz(model, structure, lam[rigid:])  # from the branch roots
    change = np.zeros_like(lam)
    for _ in range(2):  # from the states at the refined roots: their spread is part of the error
        previous = lam.copy()
        lam[rigid:] = _rayleigh_ritz(model, structure, lam[rigid:])
        change += np.abs(lam - previous)
    fine = lam.copy()
    fine[rigid:] = _rayleigh_ritz(check, structure, lam[rigid:])
    change += np.abs(fine - lam)
    # three times the measured scatter (the true error is one more draw of the same noise, about
    # as large as one measure: see benchmarks/DESIGN_MEASUREMENTS.md), plus the floor of the
    # collocation states' round-off (G⁻¹ and the solve amplify ε)
    estimate = 3.0 * change + _ROUNDOFF * np.abs(lam)
    estimate[:rigid] = 0.0
    return lam, estimate


def _rayleigh_ritz(model: CollocationModel, structure: Structure, lam: FloatArray) -> FloatArray:
    """Rayleigh–Ritz values of the null states at ``lam`` (ascending, > 0), group by group."""
    out = lam.copy()
    xi = model.stations()
    weight = quadrature_weights(model)
    coefficients = BeamOperator.of(model.beam).at(xi)
    m_xi = coefficients.M
    coupled = model.beam.is_coupled
    # the energies of the operator (its weak form in the state's fields), summed by quadrature
    if coupled:  # its complementary (moment) form in the state's forces
        index = COUPLED_STATE_INDEX
        strain_terms = [(weight * c, index[a], index[b]) for c, a, b in coupled_state_terms(coefficients)]
        A1 = coupled_state_matrix(coefficients)[1]
    else:
        strain_terms = [
            (weight * c, STATE_INDEX[a], STATE_INDEX[b]) for c, a, b in stiffness_terms(coefficients, bending="moment")
        ]
    terms = end_terms(structure)
    layout = layout_of(model.beam)
    weighted_mass = (weight * m_xi).ravel()
    bmin, _, _, mmax = model.beam.rigidity_bounds
    near_rigid = 5.0 * bmin / mmax  # 1% of the free-free beam's first elastic λ (≥ 500 bmin/mmax)
    motions = structure.rigid_motions()
    extension = structure.extension_rigid
    rigid = (
        rigid_states(model, motions, extension)
        if any(m.shape[0] for m in motions.values()) or any(extension) else np.zeros((0,))
    )  # fmt: skip

    def mass_product(a: FloatArray, b: FloatArray) -> FloatArray:
        """Eq. (44)'s product of states (m, n_sub, points, n); (m_a, m_b)."""
        if coupled:
            return _coupled_mass_product(a, b, model, terms)
        return _state_mass_product(a, b, weighted_mass, terms)

    if rigid.shape[0]:
        rigid_inverse_gram = np.linalg.inv(mass_product(rigid, rigid))
    start = 0
    while start < lam.size:
        stop = start + 1
        # group close roots, and all near-rigid ones (λ ≪ the first free-free elastic one) together
        while stop < lam.size and lam[stop] + near_rigid <= 1.01 * (lam[stop - 1] + near_rigid):
            stop += 1
        at = float(np.mean(lam[start:stop]))
        states = null_states(model, structure, at, stop - start)
        # a lone root: shift at it; a group: just below it, so no member dominates the block
        shift = at if stop - start == 1 else 0.99 * float(lam[start])
        for step in range(3):
            if rigid.shape[0]:  # the exact rigid modes are eigenvectors: project them out (mass product)
                overlap = mass_product(states, rigid) @ rigid_inverse_gram
                states = states - np.einsum("ij,jspk->ispk", overlap, rigid)
            if step == 2:
                break
            # one step of shifted inverse iteration on the continuous problem, (L − σM) y₁ = M y₀:
            # it damps the round-off that the null vector of K(λ) leaves in near-null directions
            if coupled:  # M y₀ is A1 y₀ in the state equation
                forcing = np.einsum("spij,mspj->spim", A1, states)
            else:
                forcing = np.zeros(xi.shape + (8, stop - start))
                forcing[..., 3, :] = np.moveaxis(states[..., 0] * m_xi, 0, -1)
                forcing[..., 7, :] = np.moveaxis(states[..., 4] * m_xi, 0, -1)
            # an end mass's share of M y₀ is an end force mᵢ qᵢ(y₀), seen through its spring (Eq. 13)
            end_forces = (_gamma2(structure, terms) * terms.mass)[:, None] * _end_quantities(states, layout).T
            try:
                states = shooting_solve(model, boundary_rows(structure, shift), shift, forcing, end_forces)
            except np.linalg.LinAlgError:  # the shift is a root of the discrete model to the last bit
                nudged = shift * (1.0 - 1e-9)  # (inverse iteration still amplifies the mode 1e9-fold)
                states = shooting_solve(model, boundary_rows(structure, nudged), nudged, forcing, end_forces)
            orthonormal = np.linalg.inv(np.linalg.cholesky(mass_product(states, states)))
            states = np.einsum("ij,jspk->ispk", orthonormal, states)
        ends_q = _end_quantities(states, layout)  # (m, n_q)
        strain = _energy_gram(strain_terms, states, states) + terms.strain(ends_q, ends_q)
        kinetic = mass_product(states, states)
        if stop - start == 1:
            out[start] = strain[0, 0] / kinetic[0, 0]
        else:
            out[start:stop] = np.sort(scipy.linalg.eigh(strain, kinetic, eigvals_only=True))
        start = stop
    return out


def _energy_gram(terms: Sequence[tuple[FloatArray, int, int]], a: FloatArray, b: FloatArray) -> FloatArray:
    """Σ over the terms (weight, i, j) of Σ weight yₐ[i] y_b[j] for states (m, n_sub, points, 8)."""
    out = np.zeros((a.shape[0], b.shape[0]))
    for weight, i, j in terms:
        out += np.einsum("isp,jsp,sp->ij", a[..., i], b[..., j], weight)
    return out


def _end_quantities(states: FloatArray, layout: StateLayout | None = None) -> FloatArray:
    """The boundary quantities i = 1..8 of states (m, n_sub, points, 8); (m, 8); with a coupled
    ``layout``, all its end quantities (m, n)."""
    if layout is not None and layout.size != 8:
        return layout.end_values(states[:, 0, 0], states[:, -1, -1])
    return end_quantities(states[:, 0, 0], states[:, -1, -1])


def _gamma2(structure: Structure, terms: PointTerms) -> FloatArray:
    """γ2 = 1/(1 + β) of every end quantity (0 where held): Eq. (13)'s factor of an end force."""
    if terms.springs.size == 8:
        return structure.ends.gamma2
    return np.where(terms.held, 0.0, 1.0 / (1.0 + terms.springs))


def _coupled_mass_product(a: FloatArray, b: FloatArray, model: CollocationModel, terms: PointTerms) -> FloatArray:
    """The kinetic product of a coupled beam's states (m, n_sub, points, n), from
    :func:`~pretwist.model.operator.mass_terms` (M (W² + V² + U²) + 2 M e_g (c W − s V) Φ + J Φ²)
    by quadrature, with the end bodies' masses on the end quantities; (m_a, m_b)."""
    weight = quadrature_weights(model)
    values, pairs = model.cache.get(("mass terms",)), model.cache.get(("mass pairs",))
    if values is None or pairs is None:
        c = BeamOperator.of(model.beam).at(model.stations())
        flat = mass_terms(c)
        values = np.array([weight * k for k, _, _ in flat])
        pairs = np.array([(COUPLED_STATE_INDEX[p], COUPLED_STATE_INDEX[q]) for _, p, q in flat], dtype=float)
        model.cache[("mass terms",)], model.cache[("mass pairs",)] = values, pairs
    layout = layout_of(model.beam)
    out = _energy_gram([(values[t], int(i), int(j)) for t, (i, j) in enumerate(pairs)], a, b)
    out += terms.kinetic(_end_quantities(a, layout), _end_quantities(b, layout))
    return out


def _state_mass_product(a: FloatArray, b: FloatArray, weighted_mass: FloatArray, terms: PointTerms) -> FloatArray:
    """The mass product of Eq. (44) (:func:`pretwist.model.operator.mass_product`) of states
    (m, n_sub, points, 8) at the collocation stations, with M times the weights (n_sub·points,)."""

    def fields(y: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        flat = y.reshape(y.shape[0], -1, 8)
        return flat[..., 0], flat[..., 4], _end_quantities(y)

    out = mass_product(fields(a), fields(b), weighted_mass, np.where(terms.held, 0.0, terms.mass))
    if terms.coupling is not None:  # the end bodies' off-diagonal mass
        out = out + terms.coupling.kinetic(_end_quantities(a), _end_quantities(b))
    return out


def null_states(model: CollocationModel, structure: Structure, lam: float, multiplicity: int) -> FloatArray:
    """States y at the collocation stations of the modes at ``lam``; (m, n_sub, points, 8)."""
    Y = model.fundamental(lam)
    n_nodes = model.elements + 1
    layout = layout_of(model.beam)
    reduced, keep = _assembled(Y, end_terms(structure), lam, n_nodes, model.beam)
    # null vectors of the scaled S K S (balanced, so "smallest eigenvalue" means "null"), d = S u
    scale = _static_scale(model, structure)
    w, v = np.linalg.eigh(reduced * scale[:, None] * scale[None, :])
    order = np.argsort(np.abs(w))[:multiplicity]
    nodal, n = layout.nodal, layout.size
    full = np.zeros((multiplicity, nodal * n_nodes))
    full[:, keep] = (v[:, order] * scale[:, None]).T
    states = np.empty((multiplicity, model.elements, model.points, n))
    eye = np.eye(n)
    rows = layout.displacements
    for e in range(model.elements):
        T = Y[e, -1]
        G = np.concatenate([eye[rows], T[rows]], axis=0)
        d = full[:, nodal * e : nodal * e + 2 * nodal]  # (m, n): left (W, W', V, V'[, Φ, U]), right
        y0 = np.linalg.solve(G, d.T).T  # (m, 8)
        states[:, e] = np.einsum("pij,mj->mpi", Y[e], y0)
    return states


def rigid_states(
    model: CollocationModel, motions: dict[Plane, FloatArray], extension: tuple[bool, bool] = (False, False)
) -> FloatArray:
    """States of the rigid motions a + bξ, then of a coupled beam's rigid twist Φ = 1 and axial
    translation U = 1 where ``extension`` says so; (n_rigid, n_sub, points, n)."""
    xi = model.stations()
    n = model.size
    rows = []
    for plane in (Plane.Z, Plane.Y):
        offset = 4 * plane.index  # the plane's (value, slope) rows of the state
        basis = motions[plane]
        for a, b in basis if basis.shape[0] < 2 else np.eye(2):
            y = np.zeros(xi.shape + (n,))
            y[..., offset] = a + b * xi
            y[..., offset + 1] = b
            rows.append(y)
    for rigid, row in zip(extension, (8, 10), strict=True):
        if rigid:
            y = np.zeros(xi.shape + (n,))
            y[..., row] = 1.0
            rows.append(y)
    return np.array(rows).reshape((len(rows),) + xi.shape + (n,))


# --- mode shapes, under the conventions of the Galerkin ones --------------------------------------


def transfer_shapes(
    structure: Structure, lam: FloatArray, error: FloatArray, model: CollocationModel, rigid: int
) -> Shapes:
    """Mode shapes of :mod:`pretwist.solvers.transfer`, under the same conventions as the Galerkin ones."""
    blocks: list[FloatArray] = []
    clusters: list[tuple[int, int]] = []
    if rigid:
        blocks.append(rigid_states(model, structure.rigid_motions(), structure.extension_rigid))
    freq = np.sqrt(np.maximum(lam, 0.0))
    i = rigid
    while i < lam.size:
        j = i + 1
        while j < lam.size and same_frequency(freq[i], freq[j], error[i], error[j]):
            j += 1
        blocks.append(null_states(model, structure, float(np.mean(lam[i:j])), j - i))
        if j - i > 1:
            clusters.append((i, j))
        i = j
    states = np.concatenate(blocks, axis=0)  # (n, n_sub, points, n_state)
    # the mass product of the operator (Eq. 44), at the collocation stations
    operator = BeamOperator.of(model.beam)
    weighted_mass = (quadrature_weights(model) * operator.at(model.stations()).M).ravel()
    terms = end_terms(structure)
    coupled = model.beam.is_coupled

    def mass_gram(block: FloatArray) -> FloatArray:  # with the end masses' terms (Eq. 44 with them)
        if coupled:
            return _coupled_mass_product(block, block, model, terms)
        return _state_mass_product(block, block, weighted_mass, terms)

    def share_w(block: FloatArray) -> FloatArray:  # ∫ M Wₐ W_b: the W plane's share
        w = block.reshape(block.shape[0], -1, block.shape[-1])[..., 0]
        return np.asarray((w * weighted_mass) @ w.T, dtype=float)

    # mass-orthonormalise: rigid motions among themselves, each cluster among itself, scale the rest
    groups = ([(0, rigid)] if rigid else []) + clusters
    grouped = {k for a, b in groups for k in range(a, b)}
    groups += [(k, k + 1) for k in range(lam.size) if k not in grouped]
    for a, b in groups:
        chol = np.linalg.cholesky(mass_gram(states[a:b]))
        states[a:b] = np.einsum("ij,j...->i...", np.linalg.inv(chol), states[a:b])
    for a, b in clusters:
        share = share_w(states[a:b])
        _, rotation = np.linalg.eigh(share)
        states[a:b] = np.einsum("ji,j...->i...", rotation[:, ::-1], states[a:b])
    shapes = _TransferShapes(model, states)
    if coupled:  # the largest of W, V, Φ, U (in the units of the beam) is positive where largest
        values = shapes.states(SIGN_GRID)[:, [0, 4, 8] + ([10] if model.size == 12 else [])]  # (n, k, n_xi)
        for n in range(states.shape[0]):
            largest = np.unravel_index(int(np.argmax(np.abs(values[n]))), values[n].shape)
            if values[n][largest] < 0:
                states[n] = -states[n]
        return _TransferShapes(model, states)
    s = shapes(SIGN_GRID)
    amplitude = s.W**2 + s.V**2
    for n in range(states.shape[0]):
        k = int(np.argmax(amplitude[n] >= (1 - 1e-9) * amplitude[n].max()))
        dominant = s.W[n, k] if abs(s.W[n, k]) >= abs(s.V[n, k]) else s.V[n, k]
        if dominant < 0:
            states[n] = -states[n]
    return _TransferShapes(model, states)


@dataclass(frozen=True)
class _TransferShapes:
    model: CollocationModel
    states_at_stations: FloatArray  # (n_modes, n_sub, points, n)

    @property
    def names(self) -> tuple[str, ...]:
        """The state's fields (keys of :data:`~pretwist.model.operator.COUPLED_STATE_INDEX`), in order."""
        return tuple(COUPLED_STATE_INDEX)[: self.model.size]

    def states(self, xi: FloatArray) -> FloatArray:
        """Every state of the modes at ``xi`` (a coupled beam's twist Φ, torque Tφ, U and N
        besides the bending fields of :class:`ModeShapes`); (n_modes, n, n_xi)."""
        return np.moveaxis(interpolate(self.model, np.moveaxis(self.states_at_stations, -1, 0), xi), 0, 1)

    def extension(self, xi: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The twist Φ and the axial U of the modes at ``xi`` (rows of :meth:`states`; zeros for
        a field the beam lacks), (n_modes, n_xi) each, as the Galerkin modes give them."""
        return state_extension(self.states(xi))

    def fields(self, xi: FloatArray) -> dict[str, FloatArray]:
        """:meth:`states` by name: ``"P"`` the twist Φ, ``"Tp"`` the torque, ``"U"``, ``"N"``, …"""
        values = self.states(xi)
        return {name: values[:, i] for i, name in enumerate(self.names)}

    def __call__(self, xi: FloatArray, derived: bool = True) -> ModeShapes:
        values = interpolate(self.model, np.moveaxis(self.states_at_stations, -1, 0), xi)
        return ModeShapes(
            W=values[0], V=values[4], slope_W=values[1], slope_V=values[5],
            moment_W=values[2], moment_V=values[6], shear_W=values[3], shear_V=values[7],
        )  # fmt: skip
