"""The ElastoDyn mode-shape polynomials of computed modes: fits, their residuals and checks.

ElastoDyn describes each blade or tower mode by a polynomial in the span fraction x,
Σₖ₌₂⁶ cₖ xᵏ with Σ cₖ = 1 (:func:`pretwist.io.elastodyn.mode_polynomial`); this module fits
them to pretwist's modes (the flapwise and edgewise components in the principal axes of the
root, :func:`elastodyn_polynomials`), checks a fit's residual against the exact shape
(:func:`polynomial_check`) and picks the modes a blade file needs (:func:`modes_for_polynomials`);
:func:`modal_report` is what ``pretwist modes`` reports of the modes, labels and fits.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidInputError
from ..model.ends import Ends
from ..solvers.identification import FAMILIES, family_labels, field_shares, flap_fractions, mode_labels
from ..solvers.modes import Modes
from ..units import Scaling
from .elastodyn import POLYNOMIAL_BLOCKS, BladeFile, mode_polynomial

__all__ = ["FIT_STATIONS", "elastodyn_polynomials", "polynomial_check", "modes_for_polynomials", "modal_report"]

FloatArray = NDArray[np.float64]


#: Stations of the polynomial fit: the span fraction at 101 points, as BModes tabulates.
FIT_STATIONS = np.linspace(0.0, 1.0, 101)


def elastodyn_polynomials(modes: Modes) -> dict[str, object]:
    """BldFl1Sh, BldFl2Sh and BldEdgSh of a cantilevered blade's modes, and each fit's residual.

    The first two flap modes are fitted on their flapwise displacement Ŵ (out of the rotor
    plane, in the root's frame) and the first edge mode on V̂ (in plane), each normalised to
    1 at the tip, by :func:`~pretwist.io.elastodyn.mode_polynomial` on :data:`FIT_STATIONS`.
    A block whose mode is not among ``modes``, or whose shape has no tip displacement to
    normalise by, is left out and named in ``absent`` with its reason; it never fails the rest.
    Where the mode is one of a degenerate pair (equal frequencies, B1 = B2: any combination of
    the two is a mode), the combination along the principal directions at the tip is fitted:
    for a flap block the one with no in-plane tip motion V̂(1) = 0, for the edge block the one
    with Ŵ(1) = 0.  Raises InvalidInputError unless the ends are clamped at ξ = 0 and free at ξ = 1.

    Parameters
    ----------
    modes
        Modes of a cantilevered blade.

    Returns
    -------
    dict
        BldFl1Sh, BldFl2Sh and BldEdgSh (five coefficients each) that could be fitted, their
        ``residual``, what each was ``fitted`` on, and ``absent``: the reason for each block left out.

    Examples
    --------
    >>> from pretwist import Beam, natural_frequencies
    >>> cantilever = Ends.from_restraints(left="clamped", right="free")
    >>> modes = natural_frequencies(Beam.principal(B1=1.0, B2=10.0), cantilever, 4)
    >>> p = elastodyn_polynomials(modes)
    >>> round(float(sum(p["BldFl1Sh"])), 12), bool(p["residual"]["BldFl1Sh"] < 0.01), p["absent"]
    (1.0, True, {})
    >>> elastodyn_polynomials(natural_frequencies(Beam.principal(B1=1.0, B2=1e4), cantilever, 2))["absent"]
    {'BldEdgSh': 'no edge 1 among the 2 modes computed'}
    """
    if modes.ends != Ends.from_restraints(left="clamped", right="free"):
        allowed = "ElastoDyn mode shapes are of a blade clamped at the root, free at the tip"
        raise InvalidInputError("ends", modes.ends.describe(), allowed)
    labels = mode_labels(flap_fractions(modes))
    wanted = {"BldFl1Sh": ("flap 1", "W"), "BldFl2Sh": ("flap 2", "W"), "BldEdgSh": ("edge 1", "V")}
    shapes = modes.shapes(FIT_STATIONS)
    out: dict[str, object] = {}
    residual: dict[str, float] = {}
    absent: dict[str, str] = {}
    for block in POLYNOMIAL_BLOCKS:
        label, component = wanted[block]
        if label not in labels:
            absent[block] = f"no {label} among the {modes.count} modes computed"
            continue
        k = labels.index(label)
        w, v = _principal_combination(modes, shapes.W, shapes.V, k, component)
        try:
            coefficients, fit_residual = mode_polynomial(FIT_STATIONS, w if component == "W" else v)
        except InvalidInputError:
            absent[block] = f"{label} has no {'flapwise' if component == 'W' else 'edgewise'} tip displacement to fit"
            continue
        out[block], residual[block] = coefficients, fit_residual
    out["residual"] = residual
    out["fitted"] = {b: ("W (flapwise)" if wanted[b][1] == "W" else "V (edgewise)") for b in residual}
    out["absent"] = absent
    return out


def _principal_combination(
    modes: Modes, W: FloatArray, V: FloatArray, k: int, component: str
) -> tuple[FloatArray, FloatArray]:
    """Ŵ and V̂ of mode ``k``, or, where it is one of a degenerate pair, the pair's combination
    with no tip motion across ``component`` (V̂(1) = 0 for a flap fit on Ŵ, Ŵ(1) = 0 for an
    edge fit on V̂)."""
    lam = modes.frequencies
    close = np.abs(lam - lam[k]) <= 1e-9 * lam[k] + modes.error_estimate + modes.error_estimate[k]
    partners = [j for j in np.nonzero(close)[0] if j != k]
    if lam[k] == 0 or len(partners) != 1:
        return W[k], V[k]
    j = int(partners[0])
    across = V if component == "W" else W  # the tip motion to cancel
    a, b = float(across[k, -1]), float(across[j, -1])
    if abs(a) + abs(b) == 0.0:
        return W[k], V[k]
    c = np.array([b, -a]) / math.hypot(a, b)  # c_k a + c_j b = 0
    return c[0] * W[k] + c[1] * W[j], c[0] * V[k] + c[1] * V[j]


def polynomial_check(blade: BladeFile, modes: Modes) -> dict[str, dict[str, float]]:
    """How far a blade file's mode-shape polynomials are from the computed mode shapes.

    For each block (BldFl1Sh, BldFl2Sh, BldEdgSh), ``file_deviation`` is
    max over :data:`FIT_STATIONS` of |Σ cₖ xᵏ − φ(x)/φ(1)|, with cₖ the file's coefficients and
    φ the computed shape (Ŵ of flap 1 and 2, V̂ of edge 1), and ``fit_residual`` the same for the
    polynomial :func:`elastodyn_polynomials` fits now; ``file_sum`` is Σ cₖ, which ElastoDyn
    needs to be 1.  A deviation far above the fit's residual means the file's shapes are of
    another blade (or another twist, or mass): pybmodes' validator reports the same.

    Parameters
    ----------
    blade
        The blade file read by :func:`pretwist.io.elastodyn.read_blade_file`.
    modes
        Modes of that blade, cantilevered, holding flap 1, flap 2 and edge 1.

    Returns
    -------
    dict
        By block: ``file_deviation``, ``fit_residual`` and ``file_sum``.

    Examples
    --------
    >>> from pretwist.datasets import nrel_5mw
    >>> from pretwist.io.elastodyn import blade_beam, read_blade_file
    >>> from pretwist.solvers.frequencies import natural_frequencies
    >>> blade = read_blade_file(nrel_5mw().blade)
    >>> beam, _ = blade_beam(blade, 61.5)
    >>> cantilever = Ends.from_restraints(left="clamped", right="free")
    >>> check = polynomial_check(blade, natural_frequencies(beam, cantilever, 6))
    >>> bool(check["BldFl1Sh"]["fit_residual"] < check["BldFl1Sh"]["file_deviation"] < 0.05)
    True
    """
    fitted = elastodyn_polynomials(modes)
    labels = mode_labels(flap_fractions(modes))
    shapes = modes.shapes(FIT_STATIONS)
    wanted = {"BldFl1Sh": ("flap 1", "W"), "BldFl2Sh": ("flap 2", "W"), "BldEdgSh": ("edge 1", "V")}
    powers = FIT_STATIONS[:, None] ** np.arange(2, 7)[None, :]
    out: dict[str, dict[str, float]] = {}
    for block, (label, component) in wanted.items():
        k = labels.index(label)
        values = shapes.W[k] if component == "W" else shapes.V[k]
        shape = values / values[-1]
        given = np.asarray(blade.polynomials[block], dtype=float)
        out[block] = {
            "file_deviation": float(np.max(np.abs(powers @ given - shape))),
            "fit_residual": float(fitted["residual"][block]),  # type: ignore[index]
            "file_sum": float(np.sum(given)),
        }
    return out


def modes_for_polynomials(modes: Modes) -> Modes:
    """``modes``, or more of the same beam's modes, enough to hold flap 1, flap 2 and edge 1,
    up to 48 modes (then as many as there are: :func:`elastodyn_polynomials` names the rest).

    Parameters
    ----------
    modes
        Modes of a cantilevered blade.

    Returns
    -------
    Modes
        Enough modes (by the same method) to hold two flap modes and one edge mode, or 48.

    Examples
    --------
    >>> from pretwist import Beam, natural_frequencies
    >>> cantilever = Ends.from_restraints(left="clamped", right="free")
    >>> modes = natural_frequencies(Beam.principal(B1=1.0, B2=10.0), cantilever, 2)
    >>> modes_for_polynomials(modes).count >= 3  # enough for two flap modes and one edge mode
    True
    """
    from ..solvers.frequencies import natural_frequencies

    current = modes
    while True:
        labels = mode_labels(flap_fractions(current))
        if {"flap 1", "flap 2", "edge 1"} <= set(labels):
            return current
        if current.count >= 48:
            return current
        current = natural_frequencies(current.beam, current.ends, min(48, 2 * current.count), start=current)


def modal_report(modes: Modes, scaling: Scaling | None, *, polynomials: bool | None = None) -> dict[str, Any]:
    """Labels, flap fractions, frequencies in Hz (with an SI ``scaling``) and, for a blade
    clamped at the root and free at the tip, the ElastoDyn polynomials: what ``pretwist
    modes --json`` adds to :meth:`Modes.to_dict`.

    The polynomials are fitted for blades in their own units (``scaling`` given), or where
    ``polynomials`` asks; a fit that cannot be made is named in ``elastodyn["absent"]``, and
    never fails the report.

    Parameters
    ----------
    modes
        Modes of a beam.
    scaling
        The SI scaling of the problem, or None.
    polynomials
        Fit the ElastoDyn polynomials (default: for an SI blade only).

    Returns
    -------
    dict
        ``labels``, ``flap_fraction``, with SI ``frequencies_hz`` and ``scaling``, and for a
        cantilever ``elastodyn``.

    Examples
    --------
    >>> from pretwist import Beam, natural_frequencies
    >>> cantilever = Ends.from_restraints(left="clamped", right="free")
    >>> modes = natural_frequencies(Beam.principal(B1=1.0, B2=10.0), cantilever, 4)
    >>> report = modal_report(modes, None)
    >>> report["labels"], "elastodyn" in report  # 3.516, 11.12 (√10 × 3.516), 22.03, 61.70
    (['flap 1', 'edge 1', 'flap 2', 'flap 3'], False)
    >>> sorted(modal_report(modes, None, polynomials=True)["elastodyn"])
    ['BldEdgSh', 'BldFl1Sh', 'BldFl2Sh', 'absent', 'fitted', 'residual']
    """
    if modes.beam.is_coupled:  # flap, edge, torsion or axial, by the kinetic energy shares
        shares = field_shares(modes)
        report: dict[str, Any] = {
            "labels": family_labels(shares, modes.rigid_body_modes), "flap_fraction": shares[:, 0],
            "energy_shares": {family: shares[:, k] for k, family in enumerate(FAMILIES)},
        }  # fmt: skip
    else:
        fractions = flap_fractions(modes)
        report = {"labels": mode_labels(fractions, modes.rigid_body_modes), "flap_fraction": fractions}
    if scaling is not None:
        report["frequencies_hz"] = scaling.hertz(modes.frequencies)
        report["scaling"] = scaling.to_dict()
    wanted = scaling is not None if polynomials is None else polynomials
    if modes.beam.is_coupled:  # ElastoDyn's blade polynomials are of blades in bending only
        if polynomials:
            raise InvalidInputError(
                "--polynomials", True, "a blade in bending only: ElastoDyn's polynomials are not of blades that twist"
            )
        wanted = False
    if wanted and modes.ends == Ends.from_restraints(left="clamped", right="free"):
        report["elastodyn"] = elastodyn_polynomials(modes_for_polynomials(modes))
    return report
