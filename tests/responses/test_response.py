"""Forced vibration (Eqs. 15-49): Table 1, an independent FE solution, invariants, inputs."""

import math

import numpy as np
import pytest
import scipy.integrate

from pretwist import Beam, Ends, InvalidInputError, natural_frequencies
from pretwist.model.excitation import Excitation, InitialConditions, PointLoad
from pretwist.model.timefunctions import TimeFunction, as_time_function
from pretwist.responses.transient import transient_response
from reference.fe_reference import solve as fe_solve

INF = math.inf
CLAMPED_FREE = (INF, INF, INF, INF, 0.0, 0.0, 0.0, 0.0)

# --- Table 1 (Example 1) --------------------------------------------------------------------------

TABLE1_XI = [0.2, 0.4, 0.6, 0.8, 1.0]
# rows b of Table 1 (eigenfunctions by the transfer-matrix method, as pretwist computes them)
TABLE1 = {
    1.0: [0.0005, 0.0020, 0.0042, 0.0070, 0.0100],
    3.0: [0.0050, 0.0187, 0.0388, 0.0633, 0.0900],
    5.0: [0.0140, 0.0520, 0.1080, 0.1760, 0.2500],
}


def table1_closed_form(tau: float, xi: np.ndarray, terms: int = 30) -> np.ndarray:
    """Eqs. (55)-(56) with the analytic clamped-hinged modes, tan k = tanh k (independent)."""
    import scipy.optimize

    g6 = lambda x: 1.5 * x**2 - 0.5 * x**3  # noqa: E731
    t, w = np.polynomial.legendre.leggauss(300)
    xq, wq = 0.5 * (t + 1), 0.5 * w
    total = 0.01 * tau**2 * g6(xi)
    for n in range(1, terms + 1):
        k = scipy.optimize.brentq(lambda k: np.tan(k) - np.tanh(k), (n + 0.25) * np.pi - 0.3, (n + 0.25) * np.pi + 0.3)
        if k > 30:  # cosh overflow territory; these terms are below 1e-12
            break
        s = (np.cosh(k) - np.cos(k)) / (np.sinh(k) - np.sin(k))
        mode = lambda x, k=k, s=s: np.cosh(k * x) - np.cos(k * x) - s * (np.sinh(k * x) - np.sin(k * x))  # noqa: E731
        p_star = -0.02 * (mode(xq) * g6(xq)) @ wq / ((mode(xq) ** 2) @ wq)
        lam = k * k
        total = total + p_star / lam**2 * (1 - np.cos(lam * tau)) * mode(xi)
    return total


def test_table1_is_reproduced():
    """All 15 entries of Table 1 row b.  14 match to four decimals; at (tau 5, xi 0.6) every row
    prints 0.1080 while the exact value is 0.10794962 (the independent closed form agrees to 1e-9):
    3.9e-7 below the rounding boundary, consistent with rounding 0.10795 twice.  See VALIDATION.md."""
    ends = Ends.from_restraints(left="clamped", right="hinged")
    r = transient_response(Beam.uniform(), ends, Excitation.of(F={6: "0.01*tau**2"}), [1.0, 3.0, 5.0], tolerance=1e-9)
    w, v = r.displacements(TABLE1_XI)
    np.testing.assert_array_equal(v, 0.0)
    for k, tau in enumerate((1.0, 3.0, 5.0)):
        exact = table1_closed_form(tau, np.array(TABLE1_XI))
        np.testing.assert_allclose(w[k], exact, atol=2e-9)
        for j, printed in enumerate(TABLE1[tau]):
            if (tau, TABLE1_XI[j]) == (5.0, 0.6):
                assert round(w[k, j], 5) == 0.10795 and abs(w[k, j] - printed) < 0.5e-4 + 4e-7
            else:
                assert round(w[k, j], 4) == printed, (tau, TABLE1_XI[j], w[k, j])


def test_table1_at_non_unit_rigidity_and_mass():
    """Scaling check: B = 3.7, M = 0.6 is the unit problem in time t' = tau sqrt(B/M)."""
    ends = Ends.from_restraints(left="clamped", right="hinged")
    scale = math.sqrt(3.7 / 0.6)
    tau = np.array([1.0, 3.0, 5.0]) / scale
    r = transient_response(Beam.uniform(rigidity=3.7, mass=0.6), ends,
                           Excitation.of(F={6: f"0.01*({scale!r}*tau)**2"}), tau, tolerance=1e-9)  # fmt: skip
    w, _ = r.displacements(TABLE1_XI)
    for k, t in enumerate((1.0, 3.0, 5.0)):
        np.testing.assert_allclose(w[k], table1_closed_form(t, np.array(TABLE1_XI)), atol=2e-9)


def test_duhamel_by_parts_equals_the_paper_literal_form(odd_blade):
    """Eq. (46) as printed, with p-bar = -M sum F'' g_i (Eq. 28), integrated by QUADPACK, gives the
    same modal coordinates as pretwist's integrated-by-parts form."""
    ends = Ends(beta=(INF, INF, INF, INF, 0.0, INF, 0.0, 0.0))
    f = TimeFunction.expression("0.02*tau**3/(1 + tau)")
    r = transient_response(odd_blade, ends, Excitation(F={6: f}), [0.7, 1.9], modes=8)
    lam = r.modes.frequencies
    a = r.participation[:, 5]
    for k, tau in enumerate((0.7, 1.9)):
        for n in range(8):
            # T(0) = -a F(0) = 0, T'(0) = -a F'(0) = 0; forcing -a F''(s)
            def integrand(s, n=n, tau=tau):
                return -a[n] * float(f.derivative(2, s)) * math.sin(lam[n] * (tau - s))

            value, _ = scipy.integrate.quad(integrand, 0, tau, epsabs=1e-14, epsrel=1e-12, limit=200)
            assert r.modal[k, n] == pytest.approx(value / lam[n], rel=1e-8, abs=1e-14)


# --- the independent FE solution, every kind of input ---------------------------------------------


def _fn(expr, value, first, second):
    return expr, (value, first, second)


CASES = {
    "slope W'(0) through a spring": dict(
        betas=(50.0, INF, INF, INF, 0.0, 0.0, 0.0, 0.0),
        F={
            1: _fn(
                "0.1*(1 - cos(2*tau))",
                lambda t: 0.1 * (1 - np.cos(2 * t)),
                lambda t: 0.2 * np.sin(2 * t),
                lambda t: 0.4 * np.cos(2 * t),
            )
        },
    ),  # fmt: skip
    "displacement W(1) prescribed": dict(
        betas=(INF, INF, INF, INF, 0.0, INF, 0.0, 0.0),
        F={6: _fn("0.01*tau**2", lambda t: 0.01 * t**2, lambda t: 0.02 * t, lambda t: 0.02 + 0 * t)},
    ),
    "displacement W(0) prescribed, springs at 1": dict(
        betas=(INF, INF, INF, INF, 5.0, 20.0, 0.0, 0.0),
        F={2: _fn("0.02*tau**3", lambda t: 0.02 * t**3, lambda t: 0.06 * t**2, lambda t: 0.12 * t)},
    ),
    "moment at xi = 1 (z)": dict(
        betas=CLAMPED_FREE,
        Fstar={5: _fn("0.2*tau*sin(1.5*tau)", lambda t: 0.2 * t * np.sin(1.5 * t), None, None)},
    ),
    "shear at xi = 1 (y)": dict(
        betas=CLAMPED_FREE,
        Fstar={8: _fn("0.1*(1 - cos(tau))", lambda t: 0.1 * (1 - np.cos(t)), None, None)},
    ),
    "base motion V(0) through a stiff spring": dict(
        betas=(INF, INF, INF, 400.0, 0.0, 0.0, 0.0, 0.0),
        F={4: _fn("0.05*sin(tau)**2", lambda t: 0.05 * np.sin(t) ** 2, None, None)},
    ),
    "slope V'(1) through a spring, with an end moment": dict(
        betas=(INF, INF, INF, INF, 0.0, 0.0, 30.0, 0.0),
        F={7: _fn("0.02*tau**2", lambda t: 0.02 * t**2, None, None)},
        Fstar={7: _fn("0.01*sin(tau)", lambda t: 0.01 * np.sin(t), None, None)},
    ),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_boundary_inputs_agree_with_finite_elements(odd_blade, name):
    case = CASES[name]
    ends = Ends(beta=case["betas"])
    tau = np.linspace(0.0, 3.0, 16)
    F = {i: spec[0] for i, spec in case.get("F", {}).items()}
    Fs = {i: spec[0] for i, spec in case.get("Fstar", {}).items()}
    r = transient_response(odd_blade, ends, Excitation.of(F=F, Fstar=Fs), tau, tolerance=1e-9)
    stations = (0.3, 0.7, 1.0)
    w, v = r.displacements(stations)
    fe_w, fe_v = fe_solve(
        odd_blade, case["betas"], tau, elements=40, xi=stations,
        F={i: spec[1] for i, spec in case.get("F", {}).items()},
        Fstar={i: spec[1] for i, spec in case.get("Fstar", {}).items()},
    )  # fmt: skip
    scale = max(np.max(np.abs(fe_w)), np.max(np.abs(fe_v)))
    assert scale > 1e-4
    assert np.max(np.abs(w - fe_w)) < 1e-5 * scale and np.max(np.abs(v - fe_v)) < 1e-5 * scale


def test_point_and_distributed_loads_agree_with_finite_elements(odd_blade):
    ends = Ends(beta=(INF, INF, INF, INF, 0.0, 3.0, 0.0, 0.0))
    tau = np.linspace(0.0, 3.0, 16)
    excitation = Excitation.of(
        P="0.1*xi*sin(tau)",
        Q="0.05*(1 - xi)*(1 - cos(2*tau))",
        points=(
            PointLoad(at=0.37, P=as_time_function("0.05*sin(2*tau)", field_name="p")),
            PointLoad(at=0.6, Q=as_time_function("0.03*(1 - cos(3*tau))", field_name="q")),
        ),
    )
    # a point load's modal series converges like N^-3, so 1e-9 would need > 500 modes (the solver
    # says so, with ConvergenceError); 1e-7 is plenty for the 1e-5 comparison
    r = transient_response(odd_blade, ends, excitation, tau, tolerance=1e-7)
    stations = (0.3, 0.7, 1.0)
    w, v = r.displacements(stations)
    fe_w, fe_v = fe_solve(
        odd_blade, ends.beta, tau, elements=40, xi=stations,
        P=lambda x, t: 0.1 * x * np.sin(t), Q=lambda x, t: 0.05 * (1 - x) * (1 - np.cos(2 * t)),
        points=((0.37, lambda t: 0.05 * np.sin(2 * t), None), (0.6, None, lambda t: 0.03 * (1 - np.cos(3 * t)))),
    )  # fmt: skip
    scale = max(np.max(np.abs(fe_w)), np.max(np.abs(fe_v)))
    assert np.max(np.abs(w - fe_w)) < 1e-5 * scale and np.max(np.abs(v - fe_v)) < 1e-5 * scale


# --- invariants ----------------------------------------------------------------------------------


def test_zero_input_gives_zero_response(odd_blade):
    r = transient_response(odd_blade, Ends(beta=CLAMPED_FREE), Excitation(), np.linspace(0, 2, 5), modes=6)
    w, v = r.displacements(np.linspace(0, 1, 7))
    assert np.all(w == 0) and np.all(v == 0)


def test_responses_superpose(odd_blade):
    ends = Ends(beta=(INF, INF, INF, 400.0, 0.0, 0.0, 0.0, 0.0))
    tau = np.linspace(0, 2, 9)
    a = Excitation.of(F={4: "0.05*sin(tau)**2"})
    b = Excitation.of(Fstar={5: "0.2*tau"}, P="0.1*xi*sin(tau)")
    both = Excitation.of(F={4: "0.05*sin(tau)**2"}, Fstar={5: "0.2*tau"}, P="0.1*xi*sin(tau)")
    x = np.linspace(0, 1, 5)
    ra, rb, rab = (transient_response(odd_blade, ends, e, tau, modes=16).displacements(x) for e in (a, b, both))
    np.testing.assert_allclose(rab[0], ra[0] + rb[0], atol=1e-13)
    np.testing.assert_allclose(rab[1], ra[1] + rb[1], atol=1e-13)


def energy(beam, ends, r, x, w):
    f = r.fields(x)
    wd, vd = r.velocities(x)
    czz, cyz, cyy = beam.compliance(x)
    wpp = czz * f.moment_W + cyz * f.moment_V
    vpp = cyz * f.moment_W + cyy * f.moment_V
    strain = 0.5 * (f.moment_W * wpp + f.moment_V * vpp) @ w
    e = r.fields([0.0, 1.0])
    q = [
        e.slope_W[:, 0],
        e.W[:, 0],
        e.slope_V[:, 0],
        e.V[:, 0],
        e.slope_W[:, 1],
        e.W[:, 1],
        e.slope_V[:, 1],
        e.V[:, 1],
    ]
    springs = sum(0.5 * b * qi**2 for b, qi in zip(ends.beta, q, strict=True) if math.isfinite(b))
    kinetic = 0.5 * (beam.M(x) * (wd**2 + vd**2)) @ w
    return strain + springs + kinetic


def test_free_vibration_conserves_energy(odd_blade):
    ends = Ends(beta=(INF, INF, 40.0, INF, 0.0, 2.0, 0.0, 0.0))
    initial = InitialConditions.of(W0="0.01*xi**2*(3 - xi)", V0="-0.004*xi**3", W0_rate="0.02*xi**2")
    tau = np.linspace(0, 4, 17)
    r = transient_response(odd_blade, ends, Excitation(), tau, initial=initial, modes=40)
    t, wq = np.polynomial.legendre.leggauss(200)
    e = energy(odd_blade, ends, r, 0.5 * (t + 1), 0.5 * wq)
    assert np.max(np.abs(e - e[0])) < 1e-9 * e[0]


def test_slowly_varying_input_gives_the_quasi_static_answer(odd_blade):
    ends = Ends(beta=(INF, INF, INF, INF, 0.0, INF, 0.0, 0.0))
    tau = np.linspace(0, 100, 51)
    r = transient_response(odd_blade, ends, Excitation.of(F={6: "0.01*(1 - cos(0.02*tau))"}), tau, modes=12)
    x = np.linspace(0, 1, 11)
    w, v = r.displacements(x)
    qw, qv = r.quasi_static(x)
    scale = np.max(np.abs(qw))
    assert np.max(np.abs(w - qw)) < 1e-5 * scale and np.max(np.abs(v - qv)) < 1e-5 * scale


def test_modal_damping_matches_the_damped_oscillator():
    """Uniform cantilever released from its first mode shape (analytic): only mode 1 moves."""
    k1 = 1.8751040687119611
    s = (np.cosh(k1) + np.cos(k1)) / (np.sinh(k1) + np.sin(k1))
    amplitude = 0.01
    mode = f"{amplitude}*(cosh({k1}*xi) - cos({k1}*xi) - {float(s)!r}*(sinh({k1}*xi) - sin({k1}*xi)))"
    tip = amplitude * (np.cosh(k1) - np.cos(k1) - s * (np.sinh(k1) - np.sin(k1)))
    zeta, lam = 0.05, k1**2 * math.sqrt(2.0 / 0.5)
    ends = Ends(beta=CLAMPED_FREE)
    tau = np.linspace(0, 6, 25)
    r = transient_response(Beam.uniform(rigidity=2.0, mass=0.5), ends, Excitation(), tau,
                           initial=InitialConditions.of(W0=mode), modes=10, damping=zeta)  # fmt: skip
    wd = lam * math.sqrt(1 - zeta**2)
    expected = tip * np.exp(-zeta * lam * tau) * (np.cos(wd * tau) + zeta * lam / wd * np.sin(wd * tau))
    np.testing.assert_allclose(r.displacements([1.0])[0][:, 0], expected, atol=1e-10 * tip)
    expected_rate = -tip * np.exp(-zeta * lam * tau) * (lam**2 / wd) * np.sin(wd * tau)
    np.testing.assert_allclose(r.velocities([1.0])[0][:, 0], expected_rate, atol=1e-9 * tip * lam)


def test_vanishing_damping_recovers_the_undamped_response(odd_blade):
    """zeta -> 0 recovers the undamped response of a boundary input (the damping terms vanish)."""
    ends = Ends(beta=(INF, INF, INF, INF, 0.0, INF, 0.0, 0.0))
    ex = Excitation.of(F={6: "0.01*tau**2"})
    tau = np.linspace(0, 3, 13)
    undamped = transient_response(odd_blade, ends, ex, tau, modes=12).displacements([0.5])[0]
    tiny = transient_response(odd_blade, ends, ex, tau, modes=12, damping=1e-9).displacements([0.5])[0]
    np.testing.assert_allclose(tiny, undamped, atol=1e-12)


def test_sampled_series_is_integrated_exactly():
    """A piecewise-linear record reproduces the expression it samples exactly (Nigam-Jennings)."""
    ends = Ends.from_restraints(left="clamped", right="hinged")
    tau = np.linspace(0, 4, 9)
    samples = np.linspace(0, 4, 37)
    linear = transient_response(Beam.uniform(), ends, Excitation.of(F={6: "0.03*tau"}), tau, modes=12)
    series = TimeFunction.samples(samples, 0.03 * samples)
    sampled = transient_response(Beam.uniform(), ends, Excitation(F={6: series}), tau, modes=12)
    np.testing.assert_allclose(sampled.displacements([0.5])[0], linear.displacements([0.5])[0], atol=1e-14)


def test_sampled_smooth_record_converges_at_second_order():
    ends = Ends.from_restraints(left="clamped", right="hinged")
    tau = np.linspace(0, 3, 7)
    exact = transient_response(Beam.uniform(), ends, Excitation.of(F={6: "0.01*sin(2*tau)**2"}), tau, modes=12)
    errors = []
    for n in (121, 241, 481):  # asymptotic range (61 samples is not yet)
        s = np.linspace(0, 3, n)
        series = TimeFunction.samples(s, 0.01 * np.sin(2 * s) ** 2)
        r = transient_response(Beam.uniform(), ends, Excitation(F={6: series}), tau, modes=12)
        errors.append(np.max(np.abs(r.displacements([0.5])[0] - exact.displacements([0.5])[0])))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(orders - 2) < 0.2), orders


def test_shifting_functions_converge_much_faster_than_a_plain_modal_expansion(odd_blade):
    ends = Ends(beta=(INF, INF, INF, INF, 0.0, INF, 0.0, 0.0))
    tau = np.linspace(0, 3, 7)
    r = transient_response(odd_blade, ends, Excitation.of(F={6: "0.01*tau**2"}), tau, modes=64)
    x = np.linspace(0.05, 0.95, 10)
    reference, _ = r.displacements(x)
    truncated = transient_response(odd_blade, ends, Excitation.of(F={6: "0.01*tau**2"}), tau, modes=8)
    shifting_error = np.max(np.abs(truncated.displacements(x)[0] - reference))
    plain_error = np.max(np.abs(r.plain_modal(x, 8)[0] - reference))
    assert shifting_error < 1e-3 * plain_error


def test_mode_count_is_chosen_and_reported(odd_blade):
    ends = Ends(beta=CLAMPED_FREE)
    ex = Excitation.of(points=(PointLoad(at=0.5, P=as_time_function("0.003*sin(tau)", field_name="p")),))
    r = transient_response(odd_blade, ends, ex, np.linspace(0, 5, 11), tolerance=1e-4)
    counts = [n for n, _ in r.convergence]
    assert counts[0] == 12 and counts[-1] == r.modes.count
    scale = np.max(np.abs(r.displacements(np.linspace(0, 1, 41))[0]))
    assert r.truncation_estimate <= 1e-4 * scale
    # and the estimate is honest: a much longer series moves the answer by less than it
    long = transient_response(odd_blade, ends, ex, np.linspace(0, 5, 11), modes=4 * r.modes.count)
    x = np.linspace(0, 1, 41)
    assert np.max(np.abs(long.displacements(x)[0] - r.displacements(x)[0])) <= r.truncation_estimate


# --- bad input --------------------------------------------------------------------------------------


def test_contradictory_inputs_are_refused():
    clamped_free = Ends(beta=CLAMPED_FREE)
    with pytest.raises(InvalidInputError, match="Fstar.2"):
        transient_response(Beam.uniform(), clamped_free, Excitation.of(Fstar={2: "tau"}), [1.0])
    with pytest.raises(InvalidInputError, match="F.6"):
        transient_response(Beam.uniform(), clamped_free, Excitation.of(F={6: "tau"}), [1.0])


@pytest.mark.parametrize("key", [0, 9, "x", "1.5", True])
def test_input_index_must_be_1_to_8(key):
    with pytest.raises(InvalidInputError, match="index 1..8"):
        Excitation.of(F={key: "tau"})


@pytest.mark.parametrize(
    "tau, values, message",
    [
        ([0, 2, 1], [0, 1, 2], "increase strictly"),
        ([0, 1, 2], [0, float("nan"), 2], "NaN"),
        ([1, 2], [0, 1], "start"),
    ],
)
def test_bad_series(tau, values, message):
    with pytest.raises(InvalidInputError, match=message):
        TimeFunction.samples(tau, values)


def test_unknown_names_in_time_functions():
    with pytest.raises(InvalidInputError, match="unknown name 't'"):
        Excitation.of(F={6: "sin(t)"})
    with pytest.raises(InvalidInputError, match="unknown name 'xi'"):
        Excitation.of(F={6: "xi*tau"})


def test_free_free_beam_with_loads_but_no_boundary_inputs():
    """Statically singular ends still allow loads: rigid modes carry the net force."""
    ends = Ends.from_restraints(left="free", right="free")
    tau = np.linspace(0, 2, 5)
    r = transient_response(Beam.uniform(), ends, Excitation.of(P="0.3"), tau, modes=8)
    w, _ = r.displacements(np.linspace(0, 1, 11))
    # a uniform load on a free beam: pure translation, W = 0.3 tau^2 / 2 (M = 1)
    np.testing.assert_allclose(w, np.outer(0.15 * tau**2, np.ones(11)), atol=1e-12)
    from pretwist import StaticallySingularError

    with pytest.raises(StaticallySingularError):
        transient_response(Beam.uniform(), ends, Excitation.of(Fstar={6: "tau"}), tau)


def test_callable_inputs_with_their_derivatives():
    """A Python callable (with its derivative for velocities) acts like the same expression."""
    ends = Ends.from_restraints(left="clamped", right="hinged")
    tau = np.linspace(0, 3, 7)
    as_expression = transient_response(Beam.uniform(), ends, Excitation.of(F={6: "0.01*sin(2*tau)**2"}), tau, modes=12)
    f = TimeFunction.from_callable(
        lambda t: 0.01 * np.sin(2 * t) ** 2, first=lambda t: 0.02 * np.sin(4 * t), second=lambda t: 0.08 * np.cos(4 * t)
    )
    as_callable = transient_response(Beam.uniform(), ends, Excitation(F={6: f}), tau, modes=12)
    np.testing.assert_allclose(as_callable.displacements([0.5])[0], as_expression.displacements([0.5])[0], atol=1e-15)
    np.testing.assert_allclose(as_callable.velocities([0.5])[0], as_expression.velocities([0.5])[0], atol=1e-14)
    bare = transient_response(Beam.uniform(), ends, Excitation(F={6: TimeFunction.from_callable(f)}), tau, modes=12)
    with pytest.raises(InvalidInputError, match="derivative"):
        bare.velocities([0.5])


def test_computed_modes_are_reused_and_must_belong_to_the_beam(odd_blade):
    """modes= takes a computed Modes (no second eigen-solve), with the same answer as a count."""
    from pretwist import HarmonicLoads, harmonic_response

    ends = Ends.from_restraints(left="clamped", right="free")
    computed = natural_frequencies(odd_blade, ends, 16)
    excitation = Excitation.of(F={2: "0.01*sin(2*tau)"})
    by_count = transient_response(odd_blade, ends, excitation, [0.5, 1.5], modes=16)
    reused = transient_response(odd_blade, ends, excitation, [0.5, 1.5], modes=computed)
    assert reused.modes is computed
    np.testing.assert_array_equal(reused.fields([0.5, 1.0]).W, by_count.fields([0.5, 1.0]).W)
    loads = HarmonicLoads.of(F={2: 0.01}, P="0.1")
    a = harmonic_response(odd_blade, ends, 1.3, loads, method="modal", modes=16)
    b = harmonic_response(odd_blade, ends, 1.3, loads, method="modal", modes=computed)
    np.testing.assert_array_equal(a.amplitudes([1.0])[0], b.amplitudes([1.0])[0])
    other = natural_frequencies(Beam.uniform(), ends, 16)
    with pytest.raises(InvalidInputError, match="modes"):
        transient_response(odd_blade, ends, excitation, [0.5], modes=other)
    with pytest.raises(InvalidInputError, match="modes"):
        harmonic_response(odd_blade, ends, 1.3, loads, method="modal", modes=other)


@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_mode_acceleration_makes_a_point_load_transient_converge_with_few_modes(zeta: float) -> None:
    """A point load P0 τ² at ξ0 = 0.35 on a hinged-hinged beam, B = 3, M = 2.  Each modal coordinate
    has the closed form qₙ = fₙ (τ²/λₙ + bₙ τ + cₙ) + e^{−ζωₙτ}(c1 cos ω_d τ + c2 sin ω_d τ) with
    fₙ = P0 φₙ(ξ0), φₙ = √(2/M) sin nπξ, and the τ²/λₙ part sums to P0 τ² G(ξ, ξ0), the simply
    supported beam's cubic Green's function; the rest falls like n⁻⁸ (4000 terms).  The plain series
    converges like N⁻³ in its static part (hundreds of modes for 1e-8); with the static response
    carried exactly (mode acceleration), 24 modes or fewer meet 1e-8 of the peak, within the estimate."""
    b, m, p0, at = 3.0, 2.0, 0.7, 0.35
    beam = Beam.fixed_frame(Byy=b, Bzz=b, M=m)
    ends = Ends.from_restraints(left="hinged", right="hinged")
    tau = np.linspace(0.05, 2.0, 14)
    x = np.linspace(0.0, 1.0, 21)
    excitation = Excitation.of(points=(PointLoad(at=at, P=as_time_function(f"{p0}*tau**2", field_name="P")),))
    result = transient_response(beam, ends, excitation, tau, tolerance=1e-8, damping=zeta)
    assert result.modes.count <= 24
    green = np.where(x <= at, (1 - at) * x * (1 - (1 - at) ** 2 - x**2), at * (1 - x) * (1 - at**2 - (1 - x) ** 2)) / (
        6 * b
    )
    n = np.arange(1, 4001)[:, None]
    f = p0 * np.sqrt(2 / m) * np.sin(n * np.pi * at)
    phi = np.sqrt(2 / m) * np.sin(n * np.pi * x[None, :])
    lam = b * (n * np.pi) ** 4 / m
    omega = np.sqrt(lam)
    wd = omega * np.sqrt(1 - zeta**2)
    # particular solution f (τ²/λ + B τ + C) of q'' + 2ζω q' + λ q = f τ², and the homogeneous rest
    bn = -4 * zeta * omega / lam**2
    cn = (-2 / lam - 2 * zeta * omega * bn) / lam
    c1 = -cn
    c2 = (zeta * omega * c1 - bn) / wd
    t = tau[None, :]
    rest = bn * t + cn + np.exp(-zeta * omega * t) * (c1 * np.cos(wd * t) + c2 * np.sin(wd * t))  # (n, tau)
    exact = p0 * tau[:, None] ** 2 * green[None, :] + (f * rest).T @ phi
    w, v = result.displacements(x)
    peak = float(np.max(np.abs(exact)))
    error = float(np.max(np.abs(w - exact)))
    assert error <= 1e-8 * peak
    assert error <= result.truncation_estimate + result.integration_estimate + 1e-14
    np.testing.assert_allclose(v, 0.0, atol=1e-14)
