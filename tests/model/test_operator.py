"""The operator written once (issue 11): a tension T(ξ) and a distributed spring k(ξ) enter every
solver through :mod:`pretwist.model.operator`, and each solver is checked against an independent closed
form at non-unit B, M, T, k.

The static references solve B W'''' − T W'' + k W = 0 on a uniform untwisted beam from its four
exponentials e^{rξ}, B r⁴ − T r² + k = 0, with the end conditions imposed on W, W', Mw = B W'' and
the shear Sw = B W''' − T W'; they share no code with pretwist.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pretwist import Beam, Ends, GeneralShiftingFunctions, natural_frequencies, shifting_functions, stiffness_matrix
from pretwist.io.paper import fig2_blade
from pretwist.model.excitation import Excitation, HarmonicLoads, HarmonicPoint
from pretwist.model.operator import BeamOperator
from pretwist.responses.transient import transient_response
from reference.direct_modal import assert_direct_equals_modal

B, M, T, K = 3.0, 2.0, 5.0, 40.0


def _exponential_solution(conditions: list[tuple[str, float, float]], b: float, t: float, k: float):
    """W = Σ cⱼ e^{rⱼ ξ} meeting four conditions (quantity, at, value); returns ξ ↦ quantity."""
    disc = np.sqrt(complex(t * t - 4 * b * k))
    squares = [(t + disc) / (2 * b), (t - disc) / (2 * b)]
    roots = np.array([s * np.sqrt(r2) for r2 in squares for s in (1, -1)], dtype=complex)
    double_zero = k == 0  # r = 0 twice: the exponentials e^{0ξ} become 1 and ξ

    def row(quantity: str, at: float) -> np.ndarray:
        e = np.exp(roots * at)
        out = {
            "W": e,
            "W'": roots * e,
            "Mw": b * roots**2 * e,
            "Sw": (b * roots**3 - t * roots) * e,
        }[quantity]
        if double_zero:  # the last two roots are ±0: 1 and ξ instead
            out[2:] = {"W": [1.0, at], "W'": [0.0, 1.0], "Mw": [0.0, 0.0], "Sw": [0.0, -t]}[quantity]
        return out

    A = np.array([row(q, at) for q, at, _ in conditions])
    c = np.linalg.solve(A, np.array([v for _, _, v in conditions], dtype=complex))

    def value(quantity: str, x: np.ndarray) -> np.ndarray:
        return np.real(np.stack([row(quantity, xi) for xi in np.atleast_1d(x)]) @ c)

    value.roots, value.coefficients = roots, c  # type: ignore[attr-defined]
    return value


def _beam(tension: float = T, foundation: float | None = K) -> Beam:
    return Beam.fixed_frame(Byy=B, Bzz=B, Byz=0.0, M=M, tension=tension, foundation=foundation)


@pytest.mark.parametrize("method", ["galerkin", "transfer"])
@pytest.mark.parametrize("foundation", [None, K], ids=["tension", "tension and foundation"])
def test_modes_under_tension_are_the_closed_form(method: str, foundation: float | None) -> None:
    """Hinged-hinged: Λn² = (B (nπ)⁴ + T (nπ)² + k)/M, each twice (W and V), with sines for shapes."""
    ends = Ends.from_restraints(left="hinged", right="hinged")
    modes = natural_frequencies(_beam(foundation=foundation), ends, 8, method=method)
    n = np.repeat(np.arange(1, 5), 2) * math.pi
    exact = np.sqrt((B * n**4 + T * n**2 + (foundation or 0.0)) / M)
    error = np.abs(modes.frequencies - exact)
    assert np.all(error <= modes.error_estimate + 1e-14 * exact)  # the estimate is not below the error
    assert np.all(error <= 1e-10 * exact)
    x = np.linspace(0.0, 1.0, 7)
    s = modes.shapes(x)
    amplitude = np.sqrt(s.W[0] ** 2 + s.V[0] ** 2)
    np.testing.assert_allclose(amplitude, np.sqrt(2.0 / M) * np.sin(math.pi * x), atol=1e-9)
    # the shear of the state is Mw' − T W': for W = a sin(πξ), −B a π³ cos(πξ) − T a π cos(πξ)
    a = s.W[0, 2] / math.sin(math.pi * x[2])
    np.testing.assert_allclose(s.shear_W[0], -(B * math.pi**3 + T * math.pi) * a * np.cos(math.pi * x), atol=1e-7)


def test_tension_makes_a_rotation_elastic_and_keeps_a_translation_rigid() -> None:
    """Free-free under tension: the rigid rotation costs ∫T b² and becomes elastic; the translation
    stays rigid (one zero frequency per plane, not two)."""
    ends = Ends.from_restraints(left="free", right="free")
    modes = natural_frequencies(_beam(foundation=None), ends, 6)
    transfer = natural_frequencies(_beam(foundation=None), ends, 6, method="transfer")
    assert modes.rigid_body_modes == 2 and transfer.rigid_body_modes == 2
    assert np.all(modes.frequencies[2:] > 1.0)
    np.testing.assert_allclose(modes.frequencies, transfer.frequencies, rtol=1e-9)


def test_a_tapered_twisted_blade_under_centrifugal_like_tension_two_methods_agree() -> None:
    """The Fig. 2 blade with T = 60 (1 − ξ²): Galerkin and transfer share no code; they agree within
    both estimates, and the tension raises every frequency."""
    blade = fig2_blade()
    tensioned = blade.with_tension("60*(1 - xi**2)")
    ends = Ends.from_restraints(left="clamped", right="free")
    galerkin = natural_frequencies(tensioned, ends, 6)
    transfer = natural_frequencies(tensioned, ends, 6, method="transfer")
    assert np.all(
        np.abs(galerkin.frequencies - transfer.frequencies) <= galerkin.error_estimate + transfer.error_estimate
    )
    assert np.all(galerkin.frequencies > natural_frequencies(blade, ends, 6).frequencies)


@pytest.mark.parametrize(
    ("restraints", "index", "conditions"),
    [
        # clamped-hinged, g6: unit displacement at the hinge
        (("clamped", "hinged"), 6, [("W", 0, 0), ("W'", 0, 0), ("W", 1, 1), ("Mw", 1, 0)]),
        # clamped-free, g6: row (10) with beta6 = 0 reads -Sw(1) = 1, a unit tip force
        (("clamped", "free"), 6, [("W", 0, 0), ("W'", 0, 0), ("Sw", 1, -1), ("Mw", 1, 0)]),
        # clamped-free, g5: row (9) with beta5 = 0 reads Mw(1) = 1, a unit tip moment
        (("clamped", "free"), 5, [("W", 0, 0), ("W'", 0, 0), ("Sw", 1, 0), ("Mw", 1, 1)]),
    ],
)
def test_shifting_functions_under_tension_and_foundation_are_the_closed_form(restraints, index, conditions) -> None:
    ends = Ends.from_restraints(left=restraints[0], right=restraints[1])
    sf = shifting_functions(_beam(), ends)
    assert isinstance(sf, GeneralShiftingFunctions)
    exact = _exponential_solution(conditions, B, T, K)
    x = np.linspace(0.0, 1.0, 41)
    values = sf.evaluate(x)
    peak = np.max(np.abs(exact("W", x)))
    error = np.max(np.abs(values.g[index - 1] - exact("W", x)))
    assert error <= sf.error_estimate
    assert error <= 1e-11 * peak
    np.testing.assert_allclose(values.shear[index - 1], exact("Sw", x), atol=1e-9 * peak)
    np.testing.assert_allclose(values.gbar[index - 1], 0.0, atol=1e-14)
    assert sf.boundary_residual() <= 1e-12


def test_the_general_static_path_is_the_closed_form_when_there_is_no_tension() -> None:
    """(A9)-(A13) remain as a check of T = 0: both paths on the Fig. 2 blade, and the stiffness matrix."""
    blade = fig2_blade()
    assert BeamOperator.of(blade).is_classical
    for ends in (
        Ends.from_restraints(left="clamped", right="hinged"),
        Ends.from_betas([1e3, 2, 5, 7, 0.3, 4, math.inf, 1]),
    ):
        closed, general = shifting_functions(blade, ends), shifting_functions(blade, ends, general=True)
        x = np.linspace(0.0, 1.0, 57)
        difference = max(np.max(np.abs(a - b)) for a, b in zip(closed.evaluate(x), general.evaluate(x), strict=True))
        assert difference <= closed.error_estimate + general.error_estimate
        assert difference <= 1e-12
    k_closed, k_general = stiffness_matrix(blade), stiffness_matrix(blade, general=True)
    assert np.max(np.abs(k_closed.paper - k_general.paper)) <= k_closed.error_estimate + k_general.error_estimate


def test_the_stiffness_matrix_under_tension_is_the_closed_form() -> None:
    """Each column: the end forces (Sw(0), −Mw(0), −Sw(1), Mw(1)) of the exponential solution for a unit
    end displacement, clamped at the others.  The rotations are no longer null: two null vectors, the
    translations, and the matrix stays symmetric."""
    k = stiffness_matrix(_beam(foundation=None))
    displaced = {1: ("W'", 0), 2: ("W", 0), 5: ("W'", 1), 6: ("W", 1)}
    for i in sorted(displaced):
        conditions = [(q, at, 1.0 if j == i else 0.0) for j, (q, at) in displaced.items()]
        exact = _exponential_solution(conditions, B, T, 0.0)
        forces = [exact("Sw", 0.0)[0], -exact("Mw", 0.0)[0], -exact("Sw", 1.0)[0], exact("Mw", 1.0)[0]]
        np.testing.assert_allclose(k.paper[:4, i - 1], forces, atol=1e-10 * max(map(abs, forces)))
    np.testing.assert_allclose(k.symmetric, k.symmetric.T, atol=1e-10)
    eigenvalues = np.linalg.eigvalsh(0.5 * (k.symmetric + k.symmetric.T))
    assert np.sum(np.abs(eigenvalues) < 1e-9 * eigenvalues.max()) == 2


def test_a_transient_under_tension_and_foundation_is_the_closed_form() -> None:
    """Hinged-hinged, the hinge at ξ = 1 moves as F6 = 0.01 τ².  W = F6(τ) g6(ξ) + Σ qₙ sin(nπξ) with
    q̈ₙ + λₙ qₙ = −F̈6 dₙ, dₙ = 2 ∫ g6 sin(nπξ) dξ: qₙ = −0.02 dₙ (1 − cos √λₙ τ)/λₙ, with g6 the
    exponential static solution and λₙ the closed form above (non-unit B, M, T, k)."""
    ends = Ends.from_restraints(left="hinged", right="hinged")
    tau = np.array([1.0, 3.0, 5.0])
    x = np.array([0.3, 0.7])
    result = transient_response(_beam(), ends, Excitation.of(F={6: "0.01*tau**2"}), tau, tolerance=1e-8)
    g6 = _exponential_solution([("W", 0, 0), ("Mw", 0, 0), ("W", 1, 1), ("Mw", 1, 0)], B, T, K)
    n = np.arange(1, 400)[:, None]
    a = n * math.pi
    r, c = g6.roots[None, :], g6.coefficients[None, :]  # type: ignore[attr-defined]
    # ∫₀¹ e^{rξ} sin(aξ) dξ = (e^r (r sin a − a cos a) + a)/(r² + a²)
    integral = np.real(np.sum(c * (np.exp(r) * (r * np.sin(a) - a * np.cos(a)) + a) / (r**2 + a**2), axis=1))
    d = 2.0 * integral
    lam = (B * a[:, 0] ** 4 + T * a[:, 0] ** 2 + K) / M
    q = -0.02 * d[:, None] * (1 - np.cos(np.sqrt(lam)[:, None] * tau[None, :])) / lam[:, None]  # (n, tau)
    exact = 0.01 * tau[:, None] ** 2 * g6("W", x)[None, :] + (q.T @ np.sin(a * x[None, :]))
    w, v = result.displacements(x)
    peak = np.max(np.abs(exact))
    assert np.max(np.abs(w - exact)) <= 1e-8 * peak
    np.testing.assert_allclose(v, 0.0, atol=1e-13)


@pytest.mark.parametrize("restraints", [("clamped", "free"), ("hinged", "hinged")])
def test_harmonic_response_under_tension_direct_and_modal_agree(restraints: tuple[str, str]) -> None:
    """The direct solver (collocation of the strong form) and the modal series (Galerkin modes of
    the weak form) share no code: they agree within the modal estimate on a tensioned twisted blade."""
    beam = fig2_blade().with_tension("40*(1 - xi)")
    ends = Ends.from_restraints(left=restraints[0], right=restraints[1])
    loads = HarmonicLoads.of(P="0.2*xi", points=(HarmonicPoint(at=0.55, P=0.01, Q=0.004),))
    omega = 0.6 * float(natural_frequencies(beam, ends, 1).frequencies[0])
    assert_direct_equals_modal(beam, ends, omega, loads, points=21)


def test_negative_tension_is_refused_by_name() -> None:
    from pretwist import InvalidInputError

    with pytest.raises(InvalidInputError, match=r"beam.tension.*>= 0"):
        Beam.uniform().with_tension("-1 + 0.5*xi")


def test_a_problem_file_takes_a_tension(tmp_path, capsys) -> None:
    import json

    from pretwist.cli import main

    path = tmp_path / "t.toml"
    path.write_text(
        f'[beam]\nByy = {B}\nBzz = {B}\nM = {M}\ntension = {T}\n[ends]\nleft = "hinged"\nright = "hinged"\n'
    )
    assert main(["modes", str(path), "--count", "2", "--json"]) == 0
    frequencies = json.loads(capsys.readouterr().out)["frequencies"]
    np.testing.assert_allclose(frequencies, [math.sqrt((B * math.pi**4 + T * math.pi**2) / M)] * 2, rtol=1e-11)
    path.write_text(f'[beam]\nByy = {B}\nBzz = {B}\ntension = "-1"\n[ends]\nleft = "hinged"\nright = "hinged"\n')
    assert main(["modes", str(path), "--count", "2"]) == 2
    assert capsys.readouterr().err.startswith("error: beam.tension")
