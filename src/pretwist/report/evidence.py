"""The evidence: each capability's claims, measured against a closed form or an independent method.

Every check here returns an :class:`Evidence` (the claim, the independent method, the measured
error and the tolerance it must meet).  ``tests/report/test_evidence.py`` asserts every one, and
``pretwist report`` tabulates the same objects, so the report's numbers come from the code
paths the tests use.  Each check runs in well under a second; the slower and finer checks of
VALIDATION.md stay in the test suite.

Examples
--------
>>> e = EVIDENCE[0]()
>>> e.capability, e.error <= e.tolerance
('statics', True)
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..model.beam import Beam
from ..model.ends import Ends

__all__ = ["Evidence", "EVIDENCE", "gather"]

_CANTILEVER = Ends.from_restraints(left="clamped", right="free")
#: The cantilever's roots βn L (Λn = (βn L)²).
_CANTILEVER_ROOTS = (1.875104068711961, 4.694091132974175, 7.854757438237613, 10.995540734875467, 14.137168391046471)


@dataclass(frozen=True)
class Evidence:
    """One claim and how well it holds: ``error`` (measured) against ``tolerance`` (the bar).

    Examples
    --------
    >>> Evidence("modes", "a claim", "a method", 1e-12, 1e-10).passed
    True
    """

    capability: str
    claim: str
    method: str
    error: float
    tolerance: float

    @property
    def passed(self) -> bool:
        return bool(self.error <= self.tolerance)


def _relative(a: object, b: object) -> float:
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(x - y) / np.maximum(np.abs(y), np.finfo(float).tiny)))


def _quad(f: Callable[[float], float]) -> float:
    import scipy.integrate

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", scipy.integrate.IntegrationWarning)
        value, _ = scipy.integrate.quad(f, 0.0, 1.0, epsabs=1e-15, epsrel=1e-14, limit=200)
    return float(value)


def paz_uniform_element() -> Evidence:
    """The uniform element's matrix in SI units equals Paz's textbook matrix."""
    from ..solvers.statics import stiffness_matrix

    rigidity, length = 7.3e6, 2.5
    k = stiffness_matrix(Beam.fixed_frame(Byy=1.0, Bzz=1.9, M=1.0)).dimensional(
        length=length, reference_rigidity=rigidity
    )
    h = length
    base = np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h**2, -6 * h, 2 * h**2],
                     [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h**2, -6 * h, 4 * h**2]])  # fmt: skip
    paz = rigidity / length**3 * base
    error = max(_relative(k[:4, :4], paz), _relative(k[4:, 4:], 1.9 * paz))
    return Evidence("statics", "uniform element matrix (Eqs. 57–58), L = 2.5 m, EI = 7.3e6 N m²",
                    "Paz's closed-form matrix", error, 1e-13)  # fmt: skip


def friedman_kosmatka() -> Evidence:
    """An untwisted tapered element equals Friedman–Kosmatka's reduction, Eq. (59)."""
    from ..solvers.statics import stiffness_matrix

    def byy(t: float) -> float:
        return 2.5 * (1 + 0.8 * t) ** 3

    o1, o2 = _quad(lambda t: t / byy(t)), _quad(lambda t: 1 / byy(t))
    w1, w2 = _quad(lambda t: (1 - t) * t / byy(t)), _quad(lambda t: (1 - t) / byy(t))
    kappa = o1 * w2 - o2 * w1
    expected = np.array([[o2, o1, -o2, w2], [o1, o1 - w1, -o1, w1], [-o2, -o1, o2, -w2], [w2, w1, -w2, w2 - w1]])
    k = stiffness_matrix(Beam.fixed_frame(Byy="2.5*(1 + 0.8*xi)**3", Bzz="9*(1 + 0.8*xi)**3", M=1.0)).symmetric
    error = _relative(k[:4, :4], expected / kappa)
    return Evidence("statics", "untwisted tapered element matrix reduces to Eq. (59)",
                    "Eq. (59) with ωj(1), wj(1) by QUADPACK", error, 1e-12)  # fmt: skip


def corrected_a12() -> Evidence:
    """The clamped–free shifting function g6 (a unit tip shear) deflects the tip by 1/3."""
    from ..solvers.statics import shifting_functions

    tip = shifting_functions(Beam.uniform(), _CANTILEVER).evaluate(np.array([1.0])).g[5, 0]
    return Evidence("statics", "clamped–free g6 (corrected (A12)–(A13)): tip deflection of a unit tip shear",
                    "PL³/3EI = 1/3", abs(float(tip) - 1 / 3) * 3, 1e-13)  # fmt: skip


def cantilever_frequencies(method: str) -> Callable[[], Evidence]:
    def check() -> Evidence:
        from ..solvers.frequencies import natural_frequencies

        modes = natural_frequencies(Beam.fixed_frame(Byy=1.0, Bzz=4.0), _CANTILEVER, 8, method=method)
        flap = np.array(_CANTILEVER_ROOTS) ** 2
        expected = np.sort(np.concatenate([flap, 2 * flap]))[:8]
        return Evidence("modes", f"uniform cantilever Λ1..Λ8, both planes ({method})",
                        "the classical roots of 1 + cos βL cosh βL = 0", _relative(modes.frequencies, expected),
                        1e-11 if method == "galerkin" else 1e-10)  # each solver's own accuracy  # fmt: skip

    check.__name__ = f"cantilever_frequencies_{method}"
    return check


def two_solvers_fig2() -> Evidence:
    """The Galerkin and transfer solvers share no numerical code; on the pretwisted, tapered
    Fig. 2 blade they agree."""
    from ..io.paper import fig2_blade
    from ..solvers.frequencies import natural_frequencies

    a = natural_frequencies(fig2_blade(), _CANTILEVER, 8)
    b = natural_frequencies(fig2_blade(), _CANTILEVER, 8, method="transfer")
    return Evidence("modes", "Fig. 2 blade (θ = πξ, tapered), Λ1..Λ8 by Galerkin",
                    "the transfer-matrix method (the paper's; no shared code)",
                    _relative(a.frequencies, b.frequencies), 1e-9)  # fmt: skip


def table1_rows() -> Evidence:
    """Table 1: pretwist's 15 entries against the printed row b, at half a unit of the last digit
    (the entry τ = 5, ξ = 0.6, 0.1079496, prints 0.1080 only after rounding twice: left out)."""
    from ..io.paper import TABLE1_PRINTED, TABLE1_XI, table1

    w, _ = table1().displacements(np.array(TABLE1_XI))
    difference = np.abs(w - np.array(TABLE1_PRINTED["b"]))
    difference[2, 2] = 0.0  # the double-rounded entry, reported by the report beside the table
    error = float(np.max(difference)) / 5e-5  # in half units of the last printed digit
    return Evidence("transient", "Table 1, 14 of 15 entries (the other is the double-rounded 0.1080)",
                    "the printed row b, to half a unit of its last digit", error, 1.0)  # fmt: skip


def table1_hinge() -> Evidence:
    """The Mindlin–Goodman split: the moving hinge W(1, τ) is exactly the input F6 = 0.01τ²."""
    from ..io.paper import TABLE1_TAU, table1

    w, _ = table1().displacements(np.array([1.0]))
    return Evidence("transient", "Table 1: the hinge follows its input, W(1, τ) = F6(τ)", "F6 = 0.01τ²",
                    _relative(w[:, 0], 0.01 * np.array(TABLE1_TAU) ** 2), 1e-9)  # fmt: skip


def harmonic_two_methods() -> Evidence:
    from ..io.paper import fig2_blade
    from ..model.excitation import HarmonicLoads, HarmonicPoint
    from ..responses.harmonic import harmonic_response

    loads = HarmonicLoads.of(points=(HarmonicPoint(at=0.5, P=0.003),), F={2: 1e-4})
    direct = harmonic_response(fig2_blade(), _CANTILEVER, 1.0, loads).amplitudes(np.linspace(0, 1, 11))
    modal = harmonic_response(fig2_blade(), _CANTILEVER, 1.0, loads, method="modal", tolerance=1e-10).amplitudes(
        np.linspace(0, 1, 11)
    )
    scale = max(float(np.max(np.abs(d))) for d in direct)
    error = max(float(np.max(np.abs(m - d))) for m, d in zip(modal, direct, strict=True)) / scale
    return Evidence("harmonic", "Fig. 2 blade, point load and root motion at ϖ = 1: the direct solution",
                    "the modal series (61)–(63) with mode acceleration", error, 1e-9)  # fmt: skip


def harmonic_static_limit() -> Evidence:
    from ..model.excitation import HarmonicLoads, HarmonicPoint
    from ..responses.harmonic import harmonic_response

    a = 0.6
    loads = HarmonicLoads.of(points=(HarmonicPoint(at=a, P=1.0),))
    w, _ = harmonic_response(Beam.uniform(), _CANTILEVER, 0.0, loads).amplitudes([1.0])
    return Evidence("harmonic", "ϖ = 0, a point load at ξ = 0.6 on a uniform cantilever: the tip",
                    "P a²(3 − a)/6B", _relative(w[0].real, a**2 * (3 - a) / 6), 1e-11)  # fmt: skip


def control_holds_the_tip() -> Evidence:
    from ..io.paper import fig2_blade
    from ..model.excitation import HarmonicLoads, HarmonicPoint
    from ..responses.control import control
    from ..responses.harmonic import harmonic_response

    loads = HarmonicLoads.of(points=(HarmonicPoint(at=0.5, P=0.003),))
    free = harmonic_response(fig2_blade(), _CANTILEVER, 1.0, loads).amplitudes([0.3, 1.0])
    held = control(fig2_blade(), _CANTILEVER, 1.0, loads, [0.3, 1.0], [1, 2, 3, 4]).amplitudes([0.3, 1.0])
    error = max(float(np.max(np.abs(h))) for h in held) / max(float(np.max(np.abs(f))) for f in free)
    return Evidence("control", "inputs F1–F4 hold ξ = 0.3 and 1 still (Eqs. 64–66)",
                    "the controlled amplitudes there, against the uncontrolled", error, 1e-12)  # fmt: skip


def wright_table() -> Evidence:
    """Wright et al. (1982), as printed by Bir (2009): the rotating uniform cantilever's first two
    flap frequencies at η = 1–6 and 12, hub radius 0."""
    from ..solvers.frequencies import natural_frequencies

    printed = {1: (3.6816, 22.1810), 2: (4.1373, 22.6149), 3: (4.7973, 23.3203), 4: (5.5850, 24.2733),
               5: (6.4495, 25.4461), 6: (7.3604, 26.8091), 12: (13.1702, 37.6031)}  # fmt: skip
    worst = 0.0
    for eta, values in printed.items():
        flap = natural_frequencies(Beam.fixed_frame(Byy=1.0, Bzz=1e4).rotating(float(eta)), _CANTILEVER, 2)
        worst = max(worst, float(np.max(np.abs(flap.frequencies - np.array(values)))))
    return Evidence("rotation", "rotating uniform cantilever, flap 1 and 2 at η = 1–6, 12",
                    "Wright et al. (1982) as printed by Bir (2009), to half a unit of the last digit",
                    worst / 5e-5, 1.0)  # fmt: skip


def in_plane_identity() -> Evidence:
    from ..solvers.frequencies import natural_frequencies

    modes = natural_frequencies(Beam.uniform().rotating(3.0), _CANTILEVER, 6)
    lag, flap = modes.frequencies[0::2], modes.frequencies[1::2]
    return Evidence("rotation", "equal rigidities at η = 3: the lag frequencies", "Λ_lag² = Λ_flap² − η²",
                    _relative(lag**2, flap**2 - 9.0), 1e-10)  # fmt: skip


def hinged_rotor() -> Evidence:
    from ..solvers.frequencies import natural_frequencies

    hinged = Ends.from_restraints(left="hinged", right="free")
    modes = natural_frequencies(Beam.fixed_frame(Byy=1.0, Bzz=100.0).rotating(5.0), hinged, 2)
    return Evidence("rotation", "a hinged rotor's first flap frequency at η = 5", "Λ = η (rigid flapping)",
                    _relative(modes.frequencies[1], 5.0), 1e-10)  # fmt: skip


def steel_cantilever_in_hertz() -> Evidence:
    from ..io.problem_file import parse_problem
    from ..solvers.frequencies import natural_frequencies

    problem = parse_problem({
        "beam": {"units": "SI", "length": 2.0, "E": 210e9, "I1": 2e-7, "I2": 8e-7, "rho": 7850.0, "area": 2e-3},
        "ends": {"left": "clamped", "right": "free"},
    })  # fmt: skip
    assert problem.scaling is not None and problem.ends is not None
    hz = problem.scaling.hertz(natural_frequencies(problem.beam, problem.ends, 1).frequencies[0])
    expected = _CANTILEVER_ROOTS[0] ** 2 / (2 * math.pi) * math.sqrt(210e9 * 2e-7 / (7850 * 2e-3 * 2.0**4))
    return Evidence("SI units", "a 2 m steel cantilever in SI (E, I, ρ, A): f1 in Hz",
                    "(βL)²/(2π) √(EI/(m L⁴))", _relative(hz, expected), 1e-11)  # fmt: skip


#: Every check, in the report's order.
EVIDENCE: tuple[Callable[[], Evidence], ...] = (
    paz_uniform_element, friedman_kosmatka, corrected_a12, cantilever_frequencies("galerkin"),
    cantilever_frequencies("transfer"), two_solvers_fig2, table1_rows, table1_hinge, harmonic_two_methods,
    harmonic_static_limit, control_holds_the_tip, wright_table, in_plane_identity, hinged_rotor,
    steel_cantilever_in_hertz,
)  # fmt: skip


def gather(checks: tuple[Callable[[], Evidence], ...] = EVIDENCE) -> list[Evidence]:
    """Run ``checks`` and return their evidence, in order.

    Parameters
    ----------
    checks
        The checks to run (default: all of :data:`EVIDENCE`).

    Returns
    -------
    list of Evidence
        One per check, in order.

    Examples
    --------
    >>> [e.passed for e in gather(EVIDENCE[:2])]
    [True, True]
    """
    return [check() for check in checks]
