"""Statics: integral functions (A9), shifting functions (A1)-(A8), stiffness matrix (57)-(59)."""

import math
import warnings

import numpy as np
import pytest
import scipy.integrate

from conftest import shoot_static, shoot_static_states
from pretwist import (
    Beam,
    Ends,
    StaticallySingularError,
    integral_functions,
    shifting_functions,
    stiffness_matrix,
)

XI = np.linspace(0.0, 1.0, 21)


def quad(f, a=0.0, b=1.0, points=None):
    # QUADPACK may warn that it cannot prove 1e-14; its result is still good to ~1e-15
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", scipy.integrate.IntegrationWarning)
        value, _ = scipy.integrate.quad(f, a, b, epsabs=1e-15, epsrel=1e-14, limit=200, points=points)
    return value


def test_integral_functions_match_adaptive_quadrature(odd_blade):
    """(A9) against QUADPACK, to near machine precision (independent quadrature)."""
    f = integral_functions(odd_blade)

    def comp(x):
        s = odd_blade.section(np.array([x]))
        d = s.determinant[0]
        return s.Bzz[0] / d, -s.Byz[0] / d, s.Byy[0] / d

    for x in (0.3, 0.77, 1.0):
        omega = [
            quad(lambda t: t * comp(t)[0], 0, x),
            quad(lambda t: comp(t)[0], 0, x),
            quad(lambda t: t * comp(t)[1], 0, x),
            quad(lambda t: comp(t)[1], 0, x),
        ]
        phi3 = quad(lambda t: t * comp(t)[2], 0, x)
        # w_j(x) = int_0^x (x - t) omega_j'(t) dt
        w2 = quad(lambda t, x=x: (x - t) * comp(t)[0], 0, x)
        v4 = quad(lambda t, x=x: (x - t) * comp(t)[2], 0, x)
        np.testing.assert_allclose(f.omega(np.array([x]))[:, 0], omega, rtol=1e-13, atol=1e-15)
        assert f.phi(np.array([x]))[2, 0] == pytest.approx(phi3, rel=1e-13)
        assert f.w(np.array([x]))[1, 0] == pytest.approx(w2, rel=1e-13)
        assert f.v(np.array([x]))[3, 0] == pytest.approx(v4, rel=1e-13)
    np.testing.assert_array_equal(f.phi(XI)[:2], f.omega(XI)[2:])  # phi1 = omega3, phi2 = omega4
    assert f.error_estimate < 1e-13


def test_table_laws_are_integrated_piecewise():
    stations = [0.0, 0.1, 0.35, 0.6, 1.0]
    beam = Beam.fixed_frame(Byy={"xi": stations, "value": [4.0, 3.0, 2.2, 1.1, 0.5]}, Bzz=7.0, M=1.0)
    f = integral_functions(beam)
    assert f.error_estimate < 1e-13
    # w2(1) = int (1 - t)/Byy(t) dt over the PCHIP table, split at its stations
    w2 = quad(lambda t: (1 - t) / beam.section(np.array([t])).Byy[0], points=stations[1:-1])
    assert f.w(np.array([1.0]))[1, 0] == pytest.approx(w2, rel=1e-13)
    # v4(1) = int (1 - t)/Bzz dt = 1/(2*7) for the constant Bzz
    assert f.v(np.array([1.0]))[3, 0] == pytest.approx(1 / 14, rel=1e-14)


def test_clamped_hinged_g6_is_eq_56_at_any_rigidity():
    """Eq. (56): g6 = 3/2 xi^2 - 1/2 xi^3, whatever the (uniform) rigidity; its moment scales with it."""
    ends = Ends.from_restraints(left="clamped", right="hinged")
    for rigidity in (1.0, 3.7):
        v = shifting_functions(Beam.uniform(rigidity=rigidity, mass=2.0), ends).evaluate(XI)
        np.testing.assert_allclose(v.g[5], 1.5 * XI**2 - 0.5 * XI**3, rtol=1e-14, atol=1e-15)
        np.testing.assert_allclose(v.moment[5], rigidity * (3 - 3 * XI), rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(v.shear[5], -3 * rigidity, rtol=1e-13)
        np.testing.assert_allclose(v.gbar[5], 0.0, atol=1e-15)


def test_clamped_free_matches_corrected_a12_a13(odd_blade):
    """Case 2 of the Appendix.  The printed g6 = -w1, gbar6 = v1 lose a term in extraction:
    a unit tip shear has Mw(1) = c1 + c2 = 0, so g6 = w2 - w1 and gbar6 = v2 - v1
    (uniform beam: tip deflection 1/3 = PL^3/3EI).  See VALIDATION.md."""
    f = integral_functions(odd_blade)
    w, v = f.w(XI), f.v(XI)
    sf = shifting_functions(odd_blade, Ends.from_restraints(left="clamped", right="free"))
    g, gb = sf.g(XI), sf.gbar(XI)
    zero, one = np.zeros_like(XI), np.ones_like(XI)
    expected_g = [XI, one, zero, zero, w[1], w[1] - w[0], w[3], -w[2] + w[3]]
    expected_gb = [zero, zero, XI, one, v[1], v[1] - v[0], v[3], -v[2] + v[3]]
    np.testing.assert_allclose(g, expected_g, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(gb, expected_gb, rtol=1e-13, atol=1e-15)
    tip = shifting_functions(Beam.uniform(), Ends.from_restraints(left="clamped", right="free")).g(np.array([1.0]))
    assert tip[5, 0] == pytest.approx(1 / 3, rel=1e-15)


def test_boundary_conditions_hold_for_all_kinds_of_ends(odd_blade):
    """Each g_i satisfies the eight conditions (18)-(25) with right-hand side delta_ij."""
    rng = np.random.default_rng(7)
    choices = [0.0, math.inf, 1e-8, 1e8, 0.37, 12.5]
    checked = 0
    for _ in range(40):
        beta = rng.choice(choices, size=8)
        ends = Ends(beta=tuple(beta))
        if any(m.shape[0] for m in ends.rigid_body_motions().values()):
            continue
        sf = shifting_functions(odd_blade, ends)
        assert sf.boundary_residual() < 1e-10 * max(1.0, float(np.max(np.abs(sf.coefficients))))
        checked += 1
    assert checked >= 15


@pytest.mark.parametrize(
    "beta",
    [
        (2.0, 30.0, 0.5, 800.0, 3.0, 40.0, 0.1, 5.0),  # springs at both ends, all finite
        (math.inf, 30.0, 0.0, 800.0, 3.0, math.inf, 0.1, 0.0),  # mixed rigid, free and springs
        (0.0, 1e4, 1e-3, math.inf, math.inf, 0.0, 7.0, 2.0),
    ],
)
def test_shifting_functions_agree_with_shooting(odd_blade, beta):
    """Independent method: DOP853 shooting on the first-order static system (conftest)."""
    sf = shifting_functions(odd_blade, Ends(beta=beta))
    g, gb = sf.g(XI), sf.gbar(XI)
    g_ref, gb_ref = shoot_static(odd_blade, np.array(beta), XI)
    scale = max(np.max(np.abs(g_ref)), np.max(np.abs(gb_ref)))
    # shooting runs at rtol 1e-13; the issue asks 1e-9, we hold 1e-11 (measured ~1e-13)
    assert np.max(np.abs(g - g_ref)) < 1e-11 * scale
    assert np.max(np.abs(gb - gb_ref)) < 1e-11 * scale
    assert sf.error_estimate < 1e-11 * scale


def test_equal_principal_rigidities_make_twist_irrelevant():
    ends = Ends(beta=(math.inf, 5.0, 0.3, math.inf, 2.0, 0.0, 0.0, 9.0))
    law = "2*(1 - 0.3*xi)**2"
    plain = shifting_functions(Beam.principal(B1=law, B2=law, twist=0.0), ends).evaluate(XI)
    twisted = shifting_functions(Beam.principal(B1=law, B2=law, twist="2.5*xi**2"), ends).evaluate(XI)
    for a, b in zip(plain, twisted, strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-13)


def test_reversed_twist_mirrors_the_coupling():
    """theta -> -theta flips Byz; g keeps its sign and gbar of a W input flips."""
    ends = Ends.from_restraints(left="clamped", right="free")
    beam = Beam.principal(B1=3.0, B2=40.0, twist="1.2*xi")
    mirror = beam.with_twist("-1.2*xi")
    a, b = shifting_functions(beam, ends).evaluate(XI), shifting_functions(mirror, ends).evaluate(XI)
    np.testing.assert_allclose(a.g[[4, 5]], b.g[[4, 5]], rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(a.gbar[[4, 5]], -b.gbar[[4, 5]], rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize(
    "left, right, missing",
    [
        ("free", "free", "translation and rotation"),
        ("hinged", "free", "rotation about xi = 0"),
        ("free", "hinged", "rotation about xi = 1"),
        ("sliding", "free", "translation is unrestrained"),
        ("sliding", "sliding", "translation is unrestrained"),
    ],
)
def test_statically_singular_ends_raise_a_clear_error(left, right, missing):
    with pytest.raises(StaticallySingularError, match=missing):
        shifting_functions(Beam.uniform(), Ends.from_restraints(left=left, right=right))


def test_singular_in_one_plane_only():
    ends = Ends.from_restraints(left="clamped", right="free", left_y="free")
    with pytest.raises(StaticallySingularError, match=r"V \(y plane"):
        shifting_functions(Beam.uniform(), ends)


# --- stiffness matrix -----------------------------------------------------------------------------


def paz(rigidity: float, length: float) -> np.ndarray:
    L = length
    return (
        rigidity
        / L**3
        * np.array(
            [
                [12, 6 * L, -12, 6 * L],
                [6 * L, 4 * L**2, -6 * L, 2 * L**2],
                [-12, -6 * L, 12, -6 * L],
                [6 * L, 2 * L**2, -6 * L, 4 * L**2],
            ]
        )
    )


def test_uniform_matrix_is_paz_in_si_units():
    """Paz's matrix for L = 2.5 m, EI = 7.3e6 N m^2 in the y plane and 1.9 EI in z."""
    EI0, L = 7.3e6, 2.5
    k = stiffness_matrix(Beam.fixed_frame(Byy=1.0, Bzz=1.9, M=1.0))
    kd = k.dimensional(length=L, reference_rigidity=EI0)
    np.testing.assert_allclose(kd[:4, :4], paz(EI0, L), rtol=1e-13)
    np.testing.assert_allclose(kd[4:, 4:], paz(1.9 * EI0, L), rtol=1e-13)
    np.testing.assert_allclose(kd[:4, 4:], 0.0, atol=1e-6)


def test_untwisted_nonuniform_matrix_is_friedman_kosmatka_59():
    """Eq. (59) with omega_j(1), w_j(1) from QUADPACK (independent of pretwist's integrals)."""
    byy = lambda t: 2.5 * (1 + 0.8 * t) ** 3  # noqa: E731
    beam = Beam.fixed_frame(Byy="2.5*(1 + 0.8*xi)**3", Bzz="9*(1 + 0.8*xi)**3", M=1.0)
    o1 = quad(lambda t: t / byy(t))
    o2 = quad(lambda t: 1 / byy(t))
    w1 = quad(lambda t: (1 - t) * t / byy(t))
    w2 = quad(lambda t: (1 - t) / byy(t))
    kappa = o1 * w2 - o2 * w1
    expected = (
        np.array([[o2, o1, -o2, w2], [o1, o1 - w1, -o1, w1], [-o2, -o1, o2, -w2], [w2, w1, -w2, w2 - w1]]) / kappa
    )
    k = stiffness_matrix(beam)
    np.testing.assert_allclose(k.symmetric[:4, :4], expected, rtol=1e-12)


def test_twisted_matrix_invariants(fig2_blade, odd_blade):
    for beam in (fig2_blade, odd_blade):
        k = stiffness_matrix(beam)
        s = k.symmetric
        scale = np.max(np.abs(s))
        assert np.max(np.abs(s - s.T)) < 1e-12 * scale
        eig = np.linalg.eigvalsh(0.5 * (s + s.T))
        assert np.sum(np.abs(eig) < 1e-11 * scale) == 4  # rigid-body null space
        assert np.all(eig > -1e-11 * scale)  # positive semidefinite
        # the four rigid motions: translations and rotations in each plane
        for motion in (
            [1, 0, 1, 0, 0, 0, 0, 0],
            [0, 1, 1, 1, 0, 0, 0, 0],
            [0, 0, 0, 0, 1, 0, 1, 0],
            [0, 0, 0, 0, 0, 1, 1, 1],
        ):
            assert np.max(np.abs(s @ np.array(motion, float))) < 1e-11 * scale
        assert k.error_estimate < 1e-8 * scale
        assert k.dofs == ("W(0)", "W'(0)", "W(1)", "W'(1)", "V(0)", "V'(0)", "V(1)", "V'(1)")


def test_paper_and_symmetric_orders_are_the_same_relation(fig2_blade):
    k = stiffness_matrix(fig2_blade)
    paper_index = {"W'(0)": 0, "W(0)": 1, "V'(0)": 2, "V(0)": 3, "W'(1)": 4, "W(1)": 5, "V'(1)": 6, "V(1)": 7}
    for col, name in enumerate(k.dofs):
        np.testing.assert_array_equal(k.symmetric[:, col], k.paper[:, paper_index[name]])


def test_stiffness_matrix_agrees_with_shooting(odd_blade):
    """Column i of [k] holds the end forces of the clamped-clamped g_i (Eq. 58); shooting
    gives those forces as its own end shears and moments, with no code shared."""
    k = stiffness_matrix(odd_blade)
    y = shoot_static_states(odd_blade, np.full(8, np.inf), np.array([0.0, 1.0]))  # (state, i, end)
    # rows of Eq. (57): -Qz(0) = Sw(0), Mz(0) = -Mw(0), Qz(1) = -Sw(1), -Mz(1) = Mw(1), and y twins
    forces = np.stack([y[3, :, 0], -y[2, :, 0], -y[3, :, 1], y[2, :, 1],
                       y[7, :, 0], -y[6, :, 0], -y[7, :, 1], y[6, :, 1]])  # fmt: skip
    np.testing.assert_allclose(k.paper, forces, rtol=1e-11, atol=1e-11 * np.max(np.abs(forces)))
    assert np.max(np.abs(k.paper - forces)) < 10 * k.error_estimate + 1e-12
