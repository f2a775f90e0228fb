"""Mode identification (flap or edge) and ElastoDyn mode-shape polynomials.

A mode's **flap fraction** is the share of its kinetic energy in the flapwise principal
direction, taken along the span::

    φ_flap = ∫ M u₁² dξ / ∫ M (Ŵ² + V̂²) dξ,     u₁ = Ŵ cos θ − V̂ sin θ

where u₁ is the displacement along the principal direction of B1 (the flapwise rigidity)
at the local twist θ(ξ): with B = R diag(B1, B2) Rᵀ, R = [[cos θ, sin θ], [−sin θ, cos θ]]
(the convention of :class:`~pretwist.model.beam.Beam`), the bending energy is
B1 (cos θ W'' − sin θ V'')² + B2 (sin θ W'' + cos θ V'')².  A beam given in the fixed frame
has θ = 0, so u₁ = Ŵ.  A mode is ``flap`` when φ_flap ≥ 1/2 and ``edge`` otherwise, and
modes are numbered within each family: ``flap 1``, ``edge 1``, ``flap 2``, …  On an
untwisted blade the planes decouple and φ_flap is exactly 0 or 1.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..model.ends import BOUNDARY_QUANTITIES, Plane, QuantityKind
from ..model.laws import Law
from ..model.operator import mass_product
from .modes import ModalQuadrature, Modes

__all__ = ["flap_fractions", "mode_labels", "field_shares", "family_labels", "FAMILIES"]  # fmt: skip

FloatArray = NDArray[np.float64]


def flap_fractions(modes: Modes) -> FloatArray:
    """φ_flap of each mode, in [0, 1]; shape (count,).

    Parameters
    ----------
    modes
        Modes of a beam, by either solver.

    Returns
    -------
    ndarray
        φ_flap of each mode.

    Examples
    --------
    >>> from pretwist import Beam, Ends, natural_frequencies
    >>> cantilever = Ends.from_restraints(left="clamped", right="free")
    >>> modes = natural_frequencies(Beam.principal(B1=1.0, B2=10.0), cantilever, 2)
    >>> np.round(flap_fractions(modes), 12)  # untwisted: flap 1 (W), then edge 1 (V, √10 × 3.516)
    array([1., 0.])
    """
    return quadrature_flap_fractions(ModalQuadrature.of(modes.beam, modes), modes.beam.twist)


def quadrature_flap_fractions(q: ModalQuadrature, twist: Law | None) -> FloatArray:
    """φ_flap of the modes held at the points of ``q`` (with their end quantities for end
    masses), for a beam of pretwist ``twist``; shape (count,).

    An end mass counts in its own planes at the twist θ of its end, with the flapwise direction
    f = (cos θ, −sin θ) and the edgewise e = (sin θ, cos θ) in the (W, V) plane: its translation
    u = (W, V) with the masses m = diag(μ_W, μ_V) adds (fᵀu)(fᵀm u) to the flap energy (μ (fᵀu)²
    for one mass μ), and its rotation s = (W', V') with the inertias J = diag(j_W, j_V) adds
    (fᵀs)(fᵀJ s), the flapwise half of sᵀJ s = (fᵀs)(fᵀJ s) + (eᵀs)(eᵀJ s) (j (fᵀs)² when
    j_W = j_V, j_W W'² untwisted).  Both count whole in the total.
    """
    theta = twist(q.points) if twist is not None else np.zeros_like(q.points)
    flap = q.shape_w * np.cos(theta) - q.shape_v * np.sin(theta)
    # of the bending energy with the same diagonal end terms (not the whole kinetic energy: a
    # coupled mode's twist, or an offset body's cross terms, would make the fraction meaningless)
    shapes = (q.shape_w, q.shape_v, q.end_shapes)
    total = np.diag(mass_product(shapes, shapes, q.mass, q.end_mass))
    flap_energy = np.sum(flap**2 * q.mass, axis=1)
    if np.any(q.end_mass):
        for end in (0, 1):
            angle = float(twist(np.array([float(end)]))[0]) if twist is not None else 0.0
            c, s = np.cos(angle), np.sin(angle)
            # the rotations (W', V') of the end, then its translations (W, V)
            for kind in QuantityKind:
                along_w, along_v = (
                    next(x.index - 1 for x in BOUNDARY_QUANTITIES if (x.end, x.kind, x.plane) == (end, kind, plane))
                    for plane in (Plane.Z, Plane.Y)
                )
                a, b = q.end_shapes[:, along_w], q.end_shapes[:, along_v]
                mass_w, mass_v = q.end_mass[along_w], q.end_mass[along_v]
                flap_energy = flap_energy + (c * a - s * b) * (c * mass_w * a - s * mass_v * b)
    # a mode without bending (a coupled beam's rigid twist or pure torsion) has no flap fraction: 0
    fraction = np.divide(flap_energy, total, out=np.zeros_like(total), where=total > 0)
    return np.asarray(np.clip(fraction, 0.0, 1.0), dtype=float)


def mode_labels(fractions: FloatArray, rigid: int = 0) -> list[str]:
    """``flap k`` or ``edge k`` for each mode, numbered within each family.

    Parameters
    ----------
    fractions
        φ_flap of each mode.
    rigid
        How many leading modes are rigid motions (``Modes.rigid_body_modes``): they are
        ``rigid k``, and the elastic modes are numbered from 1 after them.

    Returns
    -------
    list of str
        ``flap k`` (φ ≥ 1/2) or ``edge k``.

    Examples
    --------
    >>> mode_labels(np.array([0.99, 0.02, 0.97]))
    ['flap 1', 'edge 1', 'flap 2']
    >>> mode_labels(np.array([1.0, 0.0, 0.97]), rigid=2)
    ['rigid 1', 'rigid 2', 'flap 1']
    """
    counts = {"flap": 0, "edge": 0}
    labels = [f"rigid {k + 1}" for k in range(min(rigid, len(fractions)))]
    for fraction in fractions[len(labels) :]:
        family = "flap" if fraction >= 0.5 else "edge"
        counts[family] += 1
        labels.append(f"{family} {counts[family]}")
    return labels


#: The families of :func:`family_labels`, in the order of :func:`field_shares`' columns.
FAMILIES = ("flap", "edge", "torsion", "axial")


def field_shares(modes: Modes) -> FloatArray:
    """Each mode's kinetic energy shares in flap, edge, twist and axial motion; (count, 4), rows
    summing to 1.

    Flap and edge split the bending energy as :func:`flap_fractions` does; the twist's share is
    ∫ J Φ̂² dξ with the end bodies' torsional inertia, the axial one ∫ M Û² dξ with their mass.  The
    centre of mass's cross terms 2 M e_g (cos θ Ŵ − sin θ V̂) Φ̂ belong to no one field and are left
    out of the shares.  A bending beam's rows are (φ_flap, 1 − φ_flap, 0, 0).

    Parameters
    ----------
    modes
        Modes of a beam, by either solver.

    Returns
    -------
    ndarray
        The shares, (count, 4), in the order of :data:`FAMILIES`.

    Examples
    --------
    >>> from pretwist import Beam, CoupledSection, Ends, natural_frequencies
    >>> shaft = Beam.principal(B1=50.0, B2=50.0).with_coupling(
    ...     CoupledSection.of(torsion=0.2, flap_inertia=0.01, edge_inertia=0.01))
    >>> modes = natural_frequencies(shaft, Ends.from_restraints(left="clamped", right="free"), 1)
    >>> np.round(field_shares(modes), 12)  # Λ = (π/2) √(G/J) = 4.97 < 3.516 √50: the first mode twists
    array([[0., 0., 1., 0.]])
    """
    return quadrature_field_shares(ModalQuadrature.of(modes.beam, modes), modes.beam.twist)


def quadrature_field_shares(q: ModalQuadrature, twist: Law | None) -> FloatArray:
    """:func:`field_shares` of the modes held at the points of ``q``, for a beam of pretwist ``twist``."""
    bending = np.diag(mass_product(
        (q.shape_w, q.shape_v, q.end_shapes), (q.shape_w, q.shape_v, q.end_shapes), q.mass, q.end_mass
    ))  # fmt: skip
    flap = quadrature_flap_fractions(q, twist) * bending
    count = q.shape_w.shape[0]
    rotation, axial = np.zeros(count), np.zeros(count)
    if q.coupled is not None:
        fields, terms, ends, end_mass = q.coupled
        for weighted, a, b in terms:
            if a == b == "P":
                rotation = rotation + np.sum(fields["P"] ** 2 * weighted, axis=1)
            elif a == b == "U":
                axial = axial + np.sum(fields["U"] ** 2 * weighted, axis=1)
        rotation = rotation + ends[:, [0, 2]] ** 2 @ end_mass[[0, 2]]
        axial = axial + ends[:, [1, 3]] ** 2 @ end_mass[[1, 3]]
    shares = np.stack([flap, bending - flap, rotation, axial], axis=1)
    total = np.maximum(np.sum(shares, axis=1, keepdims=True), np.finfo(float).tiny)
    return np.asarray(np.clip(shares / total, 0.0, 1.0), dtype=float)


def family_labels(shares: FloatArray, rigid: int = 0) -> list[str]:
    """``flap k``, ``edge k``, ``torsion k`` or ``axial k`` for each mode: the family with the
    largest share (:func:`field_shares`), numbered within it.

    Parameters
    ----------
    shares
        The shares, (count, 4).
    rigid
        How many leading modes are rigid motions: ``rigid k``, as :func:`mode_labels` does.

    Returns
    -------
    list of str
        One label per mode.

    Examples
    --------
    >>> family_labels(np.array([[0.9, 0.1, 0.0, 0.0], [0.2, 0.1, 0.7, 0.0], [0.6, 0.4, 0.0, 0.0]]))
    ['flap 1', 'torsion 1', 'flap 2']
    """
    counts = dict.fromkeys(FAMILIES, 0)
    rows = np.asarray(shares)
    labels = [f"rigid {k + 1}" for k in range(min(rigid, rows.shape[0]))]
    for row in rows[len(labels) :]:
        family = FAMILIES[int(np.argmax(row))]
        counts[family] += 1
        labels.append(f"{family} {counts[family]}")
    return labels
