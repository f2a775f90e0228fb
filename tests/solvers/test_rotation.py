"""Rotating beams (issue 12): centrifugal tension, spin softening, hub radius and precone in the
operator, and Campbell diagrams with modes tracked by MAC."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import scipy.optimize

from pretwist import Beam, Ends, natural_frequencies
from pretwist.cli import main
from pretwist.io.paper import fig2_blade
from pretwist.responses.campbell import campbell_diagram
from reference.direct_modal import assert_direct_equals_modal

CANTILEVER = Ends.from_restraints(left="clamped", right="free")
UNIFORM = Beam.fixed_frame(Byy=1.0, Bzz=1.0)

#: Wright et al. (1982), as reproduced by Bir (2009, NREL/CP-500-45067, Table 1): flap frequencies
#: of a uniform rotating cantilever, hub radius 0, against the speed η, to the printed digits.
WRIGHT = {
    1: (3.6816, 22.1810), 2: (4.1373, 22.6149), 3: (4.7973, 23.3203), 4: (5.5850, 24.2733),
    5: (6.4495, 25.4461), 6: (7.3604, 26.8091), 12: (13.1702, 37.6031),
}  # fmt: skip


def _frobenius_flap(
    eta: float, hub: float, count: int, terms: int = 160, mu: float = 0.0, j: float = 0.0
) -> list[float]:
    """Independent: W = Σ aₖ ξᵏ solves W'''' − (T W')' = λ W with T = η² (δ(1 − ξ) + (1 − ξ²)/2)
    + μ η² (δ + 1) (a tip mass μ pulls on the whole span), clamped (a0 = a1 = 0); the roots λ of
    the tip's 2×2 determinant by brentq on a scan.  The tip conditions are the natural ones of the
    energy with ½ μ Ẇ(1)² + ½ j Ẇ'(1)² and the tip body's centrifugal potential ½ k W'(1)²:
    W''(1) = (λ j − k) W'(1), W'''(1) − T(1) W'(1) = −λ μ W(1).  The body has j about the axes of
    W' and V' and none about the span (J_xx = 0: a rod along the span, second moment Σ dm x² = j),
    so flapping it by θ lowers its particles' radial distance x by x θ²/2 and
    k = η² Σ dm x² = η² j (the rigid body's η² (J_zz − J_xx), J_zz about the spin axis)."""
    c0, c1, c2 = eta**2 * (hub + 0.5) + mu * eta**2 * (hub + 1), -(eta**2) * hub, -(eta**2) / 2
    t1 = c0 + c1 + c2
    k_tip = eta**2 * j

    def series(lam, a2: float, a3: float) -> np.ndarray:
        """The coefficients aₖ for every λ of ``lam`` (scalar or array); shape (terms + 4, *λ)."""
        lam = np.asarray(lam, dtype=float)
        a = np.zeros((terms + 4, *lam.shape))
        a[2], a[3] = a2, a3
        for k in range(terms):
            # ξᵏ of T W'' + T' W' + λ W, T = c0 + c1 ξ + c2 ξ², T' = c1 + 2 c2 ξ
            rhs = c0 * (k + 2) * (k + 1) * a[k + 2] + c1 * (k + 1) * k * a[k + 1]
            rhs = rhs + (c2 * k * (k - 1) * a[k] if k >= 1 else 0.0)
            rhs = rhs + c1 * (k + 1) * a[k + 1] + 2 * c2 * k * a[k] + lam * a[k]
            a[k + 4] = rhs / ((k + 4) * (k + 3) * (k + 2) * (k + 1))
        return a

    def tip(a: np.ndarray, lam) -> tuple[np.ndarray, np.ndarray]:
        k = np.arange(a.shape[0]).reshape((-1,) + (1,) * (a.ndim - 1))
        w, w1 = np.sum(a, axis=0), np.sum(k * a, axis=0)
        w2 = np.sum(k * (k - 1) * a, axis=0)
        w3 = np.sum(k * (k - 1) * (k - 2) * a, axis=0)
        return w2 - (lam * j - k_tip) * w1, w3 - t1 * w1 + lam * mu * w

    def determinant(lam):
        m2, s2 = tip(series(lam, 1.0, 0.0), lam)
        m3, s3 = tip(series(lam, 0.0, 1.0), lam)
        return m2 * s3 - m3 * s2

    grid = np.linspace(1.0, 2000.0, 4000)
    values = determinant(grid)  # the whole scan at once
    roots = []
    for a, b, fa, fb in zip(grid[:-1], grid[1:], values[:-1], values[1:], strict=True):
        if fa * fb < 0:
            roots.append(
                math.sqrt(scipy.optimize.brentq(lambda x: float(determinant(x)), a, b, xtol=1e-14, rtol=1e-15))
            )
            if len(roots) == count:
                break
    return roots


@pytest.mark.parametrize("method", ["galerkin", "transfer"])
def test_uniform_rotating_cantilever_flap_frequencies_are_wright_s_table(method: str) -> None:
    """To the printed digits, and to 1e-9 against the Frobenius series (no shared code)."""
    for eta, printed in WRIGHT.items():
        modes = natural_frequencies(UNIFORM.rotating(float(eta)), CANTILEVER, 4, method=method)
        shapes = modes.shapes(np.linspace(0, 1, 11))
        flap = [f for f, w in zip(modes.frequencies, shapes.W, strict=True) if np.max(np.abs(w)) > 0.1][:2]
        np.testing.assert_array_equal(np.round(flap, 4), printed)
        np.testing.assert_allclose(flap, _frobenius_flap(float(eta), 0.0, 2), rtol=1e-9)


@pytest.mark.parametrize("hub", [0.5, 2.0])
def test_hub_radius_against_the_frobenius_series(hub: float) -> None:
    """Several hub radii, η = 4: Galerkin, transfer and the series agree to 1e-9."""
    beam = UNIFORM.rotating(4.0, hub_radius=hub)
    reference = _frobenius_flap(4.0, hub, 2)
    for method in ("galerkin", "transfer"):
        modes = natural_frequencies(beam, CANTILEVER, 4, method=method)
        flap = [
            f
            for f, w in zip(modes.frequencies, modes.shapes(np.linspace(0, 1, 11)).W, strict=True)
            if np.max(np.abs(w)) > 0.1
        ]
        np.testing.assert_allclose(flap[:2], reference, rtol=1e-9)


def test_a_hinged_root_has_its_first_flap_frequency_at_the_rotor_speed() -> None:
    """A rigid flap rotation about the hinge is balanced by the centrifugal moment: Λ = η exactly."""
    hinged = Ends.from_restraints(left="hinged", right="free")
    for eta in (1.0, 3.0, 7.5):
        for method in ("galerkin", "transfer"):
            modes = natural_frequencies(UNIFORM.rotating(eta), hinged, 4, method=method)
            shapes = modes.shapes(np.linspace(0, 1, 11))
            flap = [f for f, w in zip(modes.frequencies, shapes.W, strict=True) if np.max(np.abs(w)) > 0.1]
            assert flap[0] == pytest.approx(eta, rel=1e-10)


def test_the_in_plane_identity_lag_squared_is_flap_squared_minus_eta_squared() -> None:
    for eta in (2.0, 6.0):
        for method in ("galerkin", "transfer"):
            modes = natural_frequencies(UNIFORM.rotating(eta), CANTILEVER, 6, method=method)
            shapes = modes.shapes(np.linspace(0, 1, 11))
            is_flap = np.max(np.abs(shapes.W), axis=1) > 0.1
            flap, lag = modes.frequencies[is_flap][:3], modes.frequencies[~is_flap][:3]
            np.testing.assert_allclose(lag**2, flap**2 - eta**2, rtol=1e-10)


def test_rotating_pretwisted_beams_two_methods_agree() -> None:
    """The Fig. 2 blade at η = 5, hub radius 0.2, precone 0.1 rad: Galerkin and transfer to 1e-9."""
    beam = fig2_blade().rotating(5.0, hub_radius=0.2, precone=0.1)
    galerkin = natural_frequencies(beam, CANTILEVER, 6)
    transfer = natural_frequencies(beam, CANTILEVER, 6, method="transfer")
    np.testing.assert_allclose(galerkin.frequencies, transfer.frequencies, rtol=1e-9)
    assert np.all(galerkin.frequencies[:2] > natural_frequencies(fig2_blade(), CANTILEVER, 2).frequencies)


def test_precone_limits() -> None:
    """βp = 0 is the flat rotor; βp = 90° with δ = 0 has no tension and spin softening in both
    planes: Λ² = Λ0² − η² for every mode of the uniform beam."""
    flat = natural_frequencies(UNIFORM.rotating(3.0), CANTILEVER, 4)
    zero = natural_frequencies(UNIFORM.rotating(3.0, precone=0.0), CANTILEVER, 4)
    np.testing.assert_array_equal(flat.frequencies, zero.frequencies)
    upright = natural_frequencies(UNIFORM.rotating(3.0, precone=math.pi / 2), CANTILEVER, 4)
    rest = natural_frequencies(UNIFORM, CANTILEVER, 4)
    np.testing.assert_allclose(upright.frequencies**2, rest.frequencies**2 - 9.0, rtol=1e-11)


def test_campbell_untwisted_crossing_keeps_its_labels() -> None:
    """B2/B1 = 10, untwisted: flap 1 rises through edge 1 near η = 11; column 0 stays the flap mode
    (flap fraction 1 at every speed) and column 1 the edge mode, through the crossing."""
    beam = Beam.principal(B1=1.0, B2=10.0)
    speeds = np.arange(0.0, 12.5, 0.5)
    diagram = campbell_diagram(beam, CANTILEVER, speeds, 4)
    assert diagram.labels[:2] == ("flap 1", "edge 1")
    assert np.all(diagram.flap_fraction[:, 0] > 1 - 1e-9) and np.all(diagram.flap_fraction[:, 1] < 1e-9)
    crossed = diagram.frequencies[:, 0] > diagram.frequencies[:, 1]
    assert not crossed[0] and crossed[-1]  # they do cross
    # the flap plane has B1 = 1: its track is the uniform cantilever's, Wright's 13.1702 at η = 12
    assert round(float(diagram.frequencies[-1, 0]), 4) == WRIGHT[12][0]


def test_campbell_pretwisted_veering_is_continuous() -> None:
    """The same blade pretwisted by 45° veers: every track is continuous (no jump beyond what the
    local step allows, 3 Δη, and every neighbouring MAC above 0.9)."""
    beam = Beam.principal(B1=1.0, B2=10.0, twist="pi/4*xi")
    speeds = np.arange(0.0, 12.5, 0.5)
    diagram = campbell_diagram(beam, CANTILEVER, speeds, 4)
    assert diagram.min_mac >= 0.9
    assert np.all(np.abs(np.diff(diagram.frequencies, axis=0)) <= 3 * 0.5)
    sorted_gap = np.min(np.abs(diagram.frequencies[:, 0] - diagram.frequencies[:, 1]))
    assert sorted_gap > 0.3  # a veering: the two never meet


def test_campbell_speeds_share_one_assembly_and_match_converged_solves_at_each_speed(monkeypatch) -> None:
    """All speeds reuse one assembly (K(0) and K(η_top), whatever the number of speeds), and every
    entry equals an independent converged Galerkin solve of the rotated beam at that speed, within
    the two estimates: a tapered, pretwisted beam with hub radius, precone and a tip mass."""
    import pretwist.responses.campbell as campbell

    calls = []
    real = campbell.assemble
    monkeypatch.setattr(campbell, "assemble", lambda *a: calls.append(1) or real(*a))
    beam = Beam.principal(B1="1 - 0.5*xi", B2="8*(1 - 0.5*xi)", M="1 - 0.4*xi", twist="1.2*xi")
    beam = beam.with_end_mass(1.0, 0.2, inertia=0.01)
    speeds = np.linspace(0.0, 9.0, 10)
    diagram = campbell_diagram(beam, CANTILEVER, speeds, 5, hub_radius=0.15, precone=0.1)
    assert len(calls) == 2 and "assembled once" in diagram.resolution
    for row, speed in enumerate(speeds):
        rotated = beam.rotating(float(speed), hub_radius=0.15, precone=0.1)
        alone = natural_frequencies(rotated, CANTILEVER, 8)
        nearest = np.argmin(np.abs(alone.frequencies[:, None] - diagram.frequencies[row][None, :]), axis=0)
        tolerance = alone.error_estimate[nearest] + diagram.error_estimate[row] + 1e-13 * alone.frequencies[nearest]
        assert np.all(np.abs(alone.frequencies[nearest] - diagram.frequencies[row]) <= tolerance)
        assert np.unique(nearest).size == 5  # five distinct modes, not one matched twice


def test_campbell_with_a_zero_frequency_mode_solves_each_speed() -> None:
    """A hinged root (δ = 0) has a zero-frequency in-plane mode at every speed and a second one at
    rest, so one model cannot serve all speeds: each speed gets its own converged solve, and the
    first flap frequency still equals η (the hinged rotor's identity)."""
    hinged = Ends.from_restraints(left="hinged", right="free")
    diagram = campbell_diagram(UNIFORM, hinged, [1.0, 2.0, 3.0], 3)
    assert "at each speed" in diagram.resolution
    flap = [label == "flap 1" for label in diagram.labels].index(True)
    np.testing.assert_allclose(diagram.frequencies[:, flap], [1.0, 2.0, 3.0], rtol=1e-9)


def test_campbell_cli_json_contract_and_bad_input(tmp_path, capsys) -> None:
    path = tmp_path / "r.toml"
    path.write_text(
        '[beam]\nByy = 1.0\nBzz = 10.0\n[ends]\nleft = "clamped"\nright = "free"\n[rotation]\nhub_radius = 0.1\n'
    )
    assert main(["campbell", str(path), "--speeds", "0:4:1", "--count", "3", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["speeds"] == [0.0, 1.0, 2.0, 3.0, 4.0] and np.shape(data["frequencies"]) == (5, 3)
    assert data["labels"] == ["flap 1", "edge 1", "flap 2"]
    reference = natural_frequencies(Beam.fixed_frame(Byy=1.0, Bzz=10.0).rotating(4.0, hub_radius=0.1), CANTILEVER, 3)
    np.testing.assert_allclose(sorted(data["frequencies"][-1]), reference.frequencies, rtol=1e-12)
    for argv, field in (
        (["--speeds=-1:2:1"], "--speeds"),
        (["--speeds", "5:1:1"], "--speeds"),
    ):
        assert main(["campbell", str(path), *argv]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"error: {field}") and err.count("\n") == 1
    path.write_text(
        '[beam]\nByy = 1.0\nBzz = 10.0\n[ends]\nleft = "clamped"\nright = "free"\n[rotation]\nhub_radius = -0.1\n'
    )
    assert main(["campbell", str(path), "--speeds", "0:4:1"]) == 2
    assert capsys.readouterr().err.startswith("error: rotation.hub_radius")
    path.write_text('[beam]\nByy = 1.0\nBzz = 1.0\n[ends]\nleft = "free"\nright = "free"\n[rotation]\nspeed = 2.0\n')
    assert main(["modes", str(path)]) == 2
    assert "held at the root" in capsys.readouterr().err


def _tip_mass_frequencies(mu: float, j: float, count: int) -> list[float]:
    """Independent, non-rotating uniform cantilever (B = M = 1) with a tip mass μ and rotary inertia j:
    W = A cos βξ + B sin βξ + C cosh βξ + D sinh βξ, λ = β⁴, with W(0) = W'(0) = 0,
    W''(1) = λ j W'(1) and W'''(1) = −λ μ W(1); the Λ = β² at the roots of the 4×4 determinant."""

    def determinant(beta: float) -> float:
        lam = beta**4
        c, s, ch, sh = math.cos(beta), math.sin(beta), math.cosh(beta), math.sinh(beta)
        rows = [
            [1, 0, 1, 0],
            [0, beta, 0, beta],
            [-(beta**2) * c + lam * j * beta * s, -(beta**2) * s - lam * j * beta * c,
             beta**2 * ch - lam * j * beta * sh, beta**2 * sh - lam * j * beta * ch],
            [beta**3 * s + lam * mu * c, -(beta**3) * c + lam * mu * s,
             beta**3 * sh + lam * mu * ch, beta**3 * ch + lam * mu * sh],
        ]  # fmt: skip
        return float(np.linalg.det(np.array(rows)) / ch**2)

    grid = np.linspace(0.3, 15.0, 3000)
    values = [determinant(g) for g in grid]
    roots = [
        scipy.optimize.brentq(determinant, a, b, xtol=1e-15) ** 2
        for a, b, fa, fb in zip(grid[:-1], grid[1:], values[:-1], values[1:], strict=True)
        if fa * fb < 0
    ]
    return roots[:count]


@pytest.mark.parametrize(("mu", "j"), [(0.5, 0.0), (0.3, 0.02)])
def test_a_tip_mass_at_rest_is_the_closed_form_frequency_equation(mu: float, j: float) -> None:
    """Galerkin and transfer against the tip-mass frequency equation (the 4×4 determinant); εn = 1
    with the end terms."""
    beam = UNIFORM.with_end_mass(1.0, mu, inertia=j)
    reference = _tip_mass_frequencies(mu, j, 3)
    for method in ("galerkin", "transfer"):
        modes = natural_frequencies(beam, CANTILEVER, 6, method=method)
        np.testing.assert_allclose(modes.frequencies[::2], reference, rtol=1e-10)
        assert np.all(
            np.abs(modes.frequencies[::2] - reference) <= modes.error_estimate[::2] + 1e-14 * modes.frequencies[::2]
        )
        np.testing.assert_allclose(modes.norms(), 1.0, atol=1e-10)


def test_a_rotating_tip_mass_pulls_on_the_span_against_the_frobenius_series() -> None:
    """η = 4, hub radius 0.5, tip mass 0.4 with rotary inertia 0.01: its centrifugal tension
    μ η² (δ + 1) enters T along the whole span, and its inertia's centrifugal moment η² j W'(1)
    the tip's; flap frequencies against the series to 1e-9."""
    beam = UNIFORM.with_end_mass(1.0, 0.4, inertia=0.01).rotating(4.0, hub_radius=0.5)
    reference = _frobenius_flap(4.0, 0.5, 2, mu=0.4, j=0.01)
    for method in ("galerkin", "transfer"):
        modes = natural_frequencies(beam, CANTILEVER, 6, method=method)
        is_flap = np.max(np.abs(modes.shapes(np.linspace(0, 1, 11)).W), axis=1) > 0.1
        np.testing.assert_allclose(modes.frequencies[is_flap][:2], reference, rtol=1e-9)


def test_a_rotating_pretwisted_beam_with_a_tip_mass_two_methods_agree() -> None:
    """B2/B1 = 10, 45° of twist, η = 3, δ = 0.1, βp = 0.2, tip mass 0.2 with j_W = 0.01: the end
    masses' spin softening and tension in both solvers; they agree within their estimates."""
    beam = Beam.principal(B1=1.0, B2=10.0, twist="pi/4*xi").with_end_mass(1.0, 0.2, inertia_W=0.01)
    beam = beam.rotating(3.0, hub_radius=0.1, precone=0.2)
    galerkin = natural_frequencies(beam, CANTILEVER, 6)
    transfer = natural_frequencies(beam, CANTILEVER, 6, method="transfer")
    difference = np.abs(galerkin.frequencies - transfer.frequencies)
    assert np.all(difference <= galerkin.error_estimate + transfer.error_estimate)
    assert np.all(difference <= 1e-9 * galerkin.frequencies)
    np.testing.assert_allclose(transfer.norms(), 1.0, atol=1e-10)


def test_end_masses_in_problem_files_and_what_is_refused(tmp_path, capsys) -> None:
    path = tmp_path / "m.toml"
    beam = '[beam]\nByy = 1.0\nBzz = 1.0\n[ends]\nleft = "clamped"\nright = "free"\n'
    path.write_text(beam + "[[ends.mass]]\nat = 1\nmass = 0.5\n")
    assert main(["modes", str(path), "--count", "2", "--json", "--xi", "0,1"]) == 0
    frequencies = json.loads(capsys.readouterr().out)["frequencies"]
    np.testing.assert_allclose(frequencies, [_tip_mass_frequencies(0.5, 0.0, 1)[0]] * 2, rtol=1e-10)
    for entry, field in (("at = 0.5\nmass = 0.5", "ends.mass[1].at"), ("at = 1\nmass = -0.5", "ends.mass[1].mass")):
        path.write_text(beam + f"[[ends.mass]]\n{entry}\n")
        assert main(["modes", str(path)]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"error: {field}") and err.count("\n") == 1
    path.write_text(beam + '[[ends.mass]]\nat = 1\nmass = 0.5\ninertia = 0.01\n[initial]\nW0 = "0.01*xi**2"\n')
    assert main(["response", str(path), "--tau", "0:1:0.5"]) == 2
    assert "rotary" in capsys.readouterr().err


def test_a_rotating_harmonic_root_motion_direct_and_modal_agree() -> None:
    """The Fig. 2 blade at η = 4, hub radius 0.1, precone 0.1, root displacement amplitudes in both
    planes at ϖ = 0.6 Λ1: the direct solver (collocation of the strong form) and the modal series
    (Galerkin modes of the weak form, with the general static path's shifting functions)."""
    from pretwist.model.excitation import HarmonicLoads

    beam = fig2_blade().rotating(4.0, hub_radius=0.1, precone=0.1)
    loads = HarmonicLoads.of(F={2: 0.01, 4: 0.004})
    omega = 0.6 * float(natural_frequencies(beam, CANTILEVER, 1).frequencies[0])
    assert_direct_equals_modal(beam, CANTILEVER, omega, loads, points=11)


@pytest.mark.parametrize(("eta", "mu"), [(3.0, 0.0), (0.0, 0.3), (3.0, 0.3)])
def test_a_rotating_root_motion_transient_agrees_with_finite_elements(eta: float, mu: float) -> None:
    """The uniform cantilever rotating (η = 3, δ = 0.2, βp = 0.15), with a tip mass μ = 0.3, or both;
    root displacements in both planes starting at rest (as the FE model's prescribed dofs assume).
    pretwist's shifting functions (the general static path with tension and spin softening), modes
    and participations aₙᵢ with the end terms μ Ŵn(1) gᵢ(1), against a Hermite FE model written in
    tests/reference/fe_reference.py (geometric stiffness, spin springs, the tip mass with its spin springs and
    its tension μη²(δ + cos βp) cos βp along the span; 40 elements, complete modal basis, exact
    steps), which shares no code with pretwist."""
    from pretwist.model.excitation import Excitation
    from pretwist.responses.transient import transient_response
    from reference.fe_reference import solve as fe_solve

    hub, cone = 0.2, 0.15
    beam = UNIFORM.with_end_mass(1.0, mu) if mu else UNIFORM
    if eta:
        beam = beam.rotating(eta, hub_radius=hub, precone=cone)
    excitation = Excitation.of(F={2: "0.01*(1 - cos(2*tau))", 4: "0.005*(1 - cos(3*tau))"})
    tau = np.linspace(0.0, 3.0, 13)
    result = transient_response(beam, CANTILEVER, excitation, tau, tolerance=1e-6)
    stations = (0.4, 1.0)
    w, v = result.displacements(stations)
    c, s2 = math.cos(cone), math.sin(cone) ** 2

    def tension(x):
        return eta**2 * c * (hub * (1 - x) + c * (1 - x**2) / 2 + mu * (hub + c))

    fe_w, fe_v = fe_solve(
        beam, CANTILEVER.beta, tau, elements=40, xi=stations, tip_mass=mu,
        F={2: (lambda t: 0.01 * (1 - np.cos(2 * t)), lambda t: 0.02 * np.sin(2 * t), lambda t: 0.04 * np.cos(2 * t)),
           4: (lambda t: 0.005 * (1 - np.cos(3 * t)), lambda t: 0.015 * np.sin(3 * t),
               lambda t: 0.045 * np.cos(3 * t))},
        tension=tension if eta else None, spin_w=(lambda x: -(eta**2) * s2 + 0 * x) if eta else None,
        spin_v=(lambda x: -(eta**2) + 0 * x) if eta else None, tip_spin=(-(eta**2) * s2 * mu, -(eta**2) * mu),
    )  # fmt: skip
    scale = max(np.max(np.abs(fe_w)), np.max(np.abs(fe_v)))
    assert scale > 1e-3
    assert np.max(np.abs(w - fe_w)) < 1e-5 * scale and np.max(np.abs(v - fe_v)) < 1e-5 * scale


def test_a_harmonic_response_with_an_end_mass_direct_and_modal_agree() -> None:
    """A tip mass with rotary inertias on the rotating Fig. 2 blade, a tip force and a root motion:
    the direct solver (the end mass's −ϖ²m in its boundary rows) and the modal series (its end
    terms in the mass product) agree within the modal estimate."""
    from pretwist.model.excitation import HarmonicLoads, HarmonicPoint

    beam = fig2_blade().with_end_mass(1.0, 0.2, inertia_W=0.005, inertia_V=0.002).rotating(3.0, hub_radius=0.1)
    loads = HarmonicLoads.of(F={2: 0.01}, points=(HarmonicPoint(at=1.0, P=0.02, Q=0.01),))
    omega = 0.7 * float(natural_frequencies(beam, CANTILEVER, 1).frequencies[0])
    assert_direct_equals_modal(beam, CANTILEVER, omega, loads, points=11)


def test_an_unstable_rotor_is_refused_not_clipped_to_zero() -> None:
    """A coned rotor (βp = −0.47, η = 18.3) on soft root springs with a heavy tip mass: the spin
    softening exceeds the stiffness and Λ² = −17.2 < 0.  Galerkin used to return Λ = 0 with an
    estimate of 0 (found by a random sweep of rotating beams); both solvers now refuse, by name."""
    from pretwist.errors import UnstableError

    beam = Beam.principal(B1="1 - 0.3*xi", B2="2.186*(1 - 0.3*xi)", twist="5.7388*xi", M="1 - 0.3*xi")
    beam = beam.with_end_mass(1.0, 0.9, inertia=0.03).rotating(18.3127, hub_radius=0.0467, precone=-0.4697)
    springs = Ends.from_betas([1e3, 1e6, 1e2, 1e6, 0, 0, 0, 0])
    for method in ("galerkin", "transfer"):
        with pytest.raises(UnstableError, match="statically unstable"):
            natural_frequencies(beam, springs, 4, method=method)


def test_an_si_campbell_diagram_is_in_hz_against_rpm(tmp_path, capsys) -> None:
    """The 2 m steel cantilever in SI with [rotation] hub_radius in metres: --speeds in rpm, the
    frequencies in Hz; at 0 rpm the closed form, and at 600 rpm the dimensionless solve at
    η = Ω t_ref with δ = 0.1 m / 2 m."""
    path = tmp_path / "c.toml"
    path.write_text(
        '[beam]\nunits = "SI"\nlength = 2.0\nEI1 = 4.2e4\nEI2 = 1.68e5\nmass = 15.7\n'
        '[ends]\nleft = "clamped"\nright = "free"\n[rotation]\nhub_radius = 0.1\n'
    )
    assert main(["campbell", str(path), "--speeds", "0,600", "--count", "2", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["speeds"] == [0.0, 600.0] and data["labels"] == ["flap 1", "edge 1"]
    t_ref = math.sqrt(15.7 * 2.0**4 / 4.2e4)
    at_rest = ROOTS_CANTILEVER**2 / (2 * math.pi * t_ref)
    np.testing.assert_allclose(data["frequencies"][0], [at_rest, 2 * at_rest], rtol=1e-10)
    eta = 600 * 2 * math.pi / 60 * t_ref
    spinning = natural_frequencies(Beam.principal(B1=1.0, B2=4.0).rotating(eta, hub_radius=0.05), CANTILEVER, 2)
    np.testing.assert_allclose(sorted(data["frequencies"][1]), spinning.frequencies / (2 * math.pi * t_ref), rtol=1e-10)


ROOTS_CANTILEVER = 1.875104068711961


def test_campbell_reports_progress_once_per_requested_speed() -> None:
    """The progress callback (the CLI's bar on a terminal) is called once per requested speed,
    refined speeds included in their step."""
    calls: list[int] = []
    speeds = np.arange(0.0, 12.5, 0.5)
    campbell_diagram(Beam.principal(B1=1.0, B2=10.0), CANTILEVER, speeds, 2, progress=calls.append)
    assert sum(calls) == speeds.size
