"""The paper's example beams, defined once: the tapered blade of Figs. 2 and 3 (and Examples
2 and 3), whose laws the seed README decodes (M = 1 − 0.1ξ).

Examples
--------
>>> fig2_blade().section(np.array([1.0])).M
array([0.9])
>>> print(fig2_beam_toml())
[beam]
B1 = "1 - 0.1*xi"
B2 = "100*(1 - 0.1*xi)**3"
twist = "pi*xi"
M = "1 - 0.1*xi"
"""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING

import numpy as np

from ..model.beam import Beam
from ..model.ends import Ends

if TYPE_CHECKING:
    from ..model.excitation import HarmonicLoads
    from ..responses.transient import Transient

__all__ = [
    "FIG2_LAWS", "fig2_blade", "fig2_beam_toml", "TABLE1_XI", "TABLE1_TAU", "TABLE1_PRINTED", "table1",
    "FIG2_TWIST_LAWS", "fig2_curves", "EXAMPLE3_PRINTED", "example3", "fig3_cases",
]  # fmt: skip

#: B1, B2, M of the Figs. 2–3 blade, and its twist θ = πξ (Fig. 2 also varies the tip angle).
FIG2_LAWS = {"B1": "1 - 0.1*xi", "B2": "100*(1 - 0.1*xi)**3", "twist": "pi*xi", "M": "1 - 0.1*xi"}

# the doctest's namespace
_ = np


def fig2_blade(twist: str | float = FIG2_LAWS["twist"]) -> Beam:
    """The tapered blade of Figs. 2–3, with the twist law ``twist`` (default θ = πξ).

    Parameters
    ----------
    twist
        The twist law θ(ξ).

    Returns
    -------
    Beam

    Examples
    --------
    >>> fig2_blade().section(np.array([0.0])).Byy  # θ(0) = 0: Byy = B1(0)
    array([1.])
    """
    return Beam.principal(B1=FIG2_LAWS["B1"], B2=FIG2_LAWS["B2"], twist=twist, M=FIG2_LAWS["M"])


def fig2_beam_toml(twist: str = FIG2_LAWS["twist"]) -> str:
    """The blade's ``[beam]`` table for a problem file.

    Parameters
    ----------
    twist
        The twist law θ(ξ).

    Returns
    -------
    str
        The ``[beam]`` table's text.

    Examples
    --------
    >>> fig2_beam_toml("xi").splitlines()[3]
    'twist = "xi"'
    """
    laws = {**FIG2_LAWS, "twist": twist}
    return "[beam]\n" + "\n".join(f'{name} = "{laws[name]}"' for name in ("B1", "B2", "twist", "M"))


# --- Example 1 (Table 1) ---------------------------------------------------------------------

#: The stations and instants of Table 1.
TABLE1_XI = (0.2, 0.4, 0.6, 0.8, 1.0)
TABLE1_TAU = (1.0, 3.0, 5.0)
#: Table 1 as printed: rows a (the paper's Eq. 56), b (Eq. 55 with transfer-matrix modes), c (Lee
#: and Lin) and d (Grant), each (τ, ξ).
TABLE1_PRINTED = {
    "a": ((0.0006, 0.0021, 0.0043, 0.0070, 0.0100), (0.0050, 0.0187, 0.0389, 0.0634, 0.0900),
          (0.0140, 0.0520, 0.1080, 0.1760, 0.2500)),
    "b": ((0.0005, 0.0020, 0.0042, 0.0070, 0.0100), (0.0050, 0.0187, 0.0388, 0.0633, 0.0900),
          (0.0140, 0.0520, 0.1080, 0.1760, 0.2500)),
    "c": ((0.0006, 0.0020, 0.0043, 0.0070, 0.0100), (0.0050, 0.0187, 0.0389, 0.0634, 0.0900),
          (0.0140, 0.0520, 0.1080, 0.1760, 0.2500)),
    "d": ((0.0005, 0.0020, 0.0042, 0.0070, 0.0100), (0.0050, 0.0187, 0.0389, 0.0633, 0.0900),
          (0.0140, 0.0520, 0.1080, 0.1760, 0.2500)),
}  # fmt: skip


@functools.lru_cache(maxsize=2)  # a value: the report and its evidence ask for it three times
def table1(tolerance: float = 1e-9) -> Transient:
    """Example 1: the clamped–hinged uniform beam whose hinge moves as F6 = 0.01τ² (Eq. 56).

    Parameters
    ----------
    tolerance
        The relative truncation tolerance of the modal series.

    Returns
    -------
    Transient
        The response at τ = 1, 3, 5.

    Examples
    --------
    >>> round(float(table1().displacements(np.array([1.0]))[0][-1, 0]), 12)  # the hinge at τ = 5: 0.01τ²
    0.25
    """
    from ..model.excitation import Excitation
    from ..responses.transient import transient_response

    ends = Ends.from_restraints(left="clamped", right="hinged")
    return transient_response(
        Beam.uniform(), ends, Excitation.of(F={6: "0.01*tau**2"}), list(TABLE1_TAU), tolerance=tolerance
    )


# --- Figs. 2 and 3, Example 3 ------------------------------------------------------------------

#: Fig. 2's twist laws θ(ξ) with tip angle Φ, by their labels.
FIG2_TWIST_LAWS = {"θ = ξΦ": "xi*{phi}", "θ = ξ²Φ": "xi**2*{phi}", "θ = ξ(2 − ξ)Φ": "xi*(2 - xi)*{phi}"}
_CANTILEVER = Ends.from_restraints(left="clamped", right="free")
#: Example 3's inputs as printed: the stations held still, the inputs used, and F̂i.
EXAMPLE3_PRINTED = {
    "tip, inputs 2 and 4": ((1.0,), (2, 4), {2: -0.04757, 4: -0.01920}),
    "tip, inputs 1 and 3": ((1.0,), (1, 3), {1: -0.04850, 3: -0.01898}),
    "0.3 and tip, inputs 1-4": ((0.3, 1.0), (1, 2, 3, 4), {1: -0.05526, 2: 0.00665, 3: -0.02491, 4: 0.00594}),
}


def _fig2_load() -> HarmonicLoads:
    from ..model.excitation import HarmonicLoads, HarmonicPoint

    return HarmonicLoads.of(points=(HarmonicPoint(at=0.5, P=0.003),))


def fig2_curves(phis: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Fig. 2: the tip amplitudes (Ŵ(1), V̂(1)) under P = 0.003 sin τ at ξ = 0.5, ϖ = 1, against
    the tip angle Φ, for each law of :data:`FIG2_TWIST_LAWS` (the direct solution, Eq. 60).

    Parameters
    ----------
    phis
        Tip angles Φ in radians.

    Returns
    -------
    dict
        For each law's label, (Ŵ(1), V̂(1)) against Φ.

    Examples
    --------
    >>> w, v = fig2_curves(np.array([0.0]))["θ = ξΦ"]
    >>> round(float(w[0]), 8), float(v[0])  # untwisted: the load bends the weak plane only
    (0.00034478, 0.0)
    """
    from ..responses.harmonic import harmonic_response

    loads = _fig2_load()
    curves = {}
    for label, law in FIG2_TWIST_LAWS.items():
        w, v = [], []
        for phi in phis:
            a, b = harmonic_response(fig2_blade(law.format(phi=repr(float(phi)))), _CANTILEVER, 1.0, loads).amplitudes(
                [1.0]
            )
            w.append(a[0].real)
            v.append(b[0].real)
        curves[label] = (np.array(w), np.array(v))
    return curves


def example3() -> dict[str, dict[str, object]]:
    """Example 3 by both methods: for each strategy of :data:`EXAMPLE3_PRINTED`, the inputs F̂i of
    the direct solution (Eqs. 64–66 on the exact harmonic states) and of the modal series
    (61)–(63), beside the printed ones, with the direct system's condition number and residual.

    Returns
    -------
    dict
        For each strategy: ``direct``, ``modal`` and ``printed`` inputs by index, the
        ``condition_number`` and the ``residual``.

    Examples
    --------
    >>> r = example3()["tip, inputs 2 and 4"]
    >>> round(r["direct"][2], 10), r["printed"][2]
    (-0.0002287664, -0.04757)
    """
    from ..model.excitation import HarmonicLoads
    from ..responses.control import control
    from ..responses.harmonic import harmonic_response

    beam, loads = fig2_blade(), _fig2_load()
    base = harmonic_response(beam, _CANTILEVER, 1.0, loads, method="modal")
    units = {
        i: harmonic_response(beam, _CANTILEVER, 1.0, HarmonicLoads.of(F={i: 1.0}), method="modal", tolerance=1e-10)
        for i in (1, 2, 3, 4)
    }
    out: dict[str, dict[str, object]] = {}
    for name, (stations, inputs, printed) in EXAMPLE3_PRINTED.items():
        direct = control(beam, _CANTILEVER, 1.0, loads, list(stations), list(inputs))
        x = np.array(stations)
        rows = np.concatenate([v.real for v in base.amplitudes(x)])
        columns = [np.concatenate([v.real for v in units[i].amplitudes(x)]) for i in inputs]
        modal = np.linalg.solve(np.column_stack(columns), -rows)
        out[name] = {
            "direct": direct.inputs, "modal": dict(zip(inputs, modal.tolist(), strict=True)), "printed": printed,
            "condition_number": direct.condition_number, "residual": direct.residual,
        }  # fmt: skip
    return out


def fig3_cases(xi: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Fig. 3: Ŵ(ξ), V̂(ξ) of the θ = πξ cantilever without control and under each strategy of
    Example 3.

    Parameters
    ----------
    xi
        Stations.

    Returns
    -------
    dict
        For each case's label, (Ŵ, V̂) at ``xi``.

    Examples
    --------
    >>> cases = fig3_cases(np.array([1.0]))
    >>> len(cases), bool(abs(cases["b: inputs 2,4 hold ξ = 1.0"][0][0]) < 1e-12)
    (4, True)
    """
    from ..responses.control import control
    from ..responses.harmonic import harmonic_response

    beam, loads = fig2_blade(), _fig2_load()
    w0, v0 = harmonic_response(beam, _CANTILEVER, 1.0, loads).amplitudes(xi)
    cases = {"a: no control": (w0.real, v0.real)}
    for label, (stations, inputs, _) in zip("bcd", EXAMPLE3_PRINTED.values(), strict=True):
        c = control(beam, _CANTILEVER, 1.0, loads, list(stations), list(inputs))
        w, v = c.amplitudes(xi)
        cases[f"{label}: inputs {','.join(map(str, inputs))} hold ξ = {', '.join(map(str, stations))}"] = (w, v)
    return cases
