"""Steady harmonic response (Eqs. 60-63) and boundary vibration control (Eqs. 64-66)."""

import itertools
import math
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from pretwist import Beam, Ends, InvalidInputError, ResonanceError, natural_frequencies, shifting_functions
from pretwist.model.excitation import HarmonicLoads, HarmonicPoint
from pretwist.responses.control import control, search_controls
from pretwist.responses.harmonic import frequency_response, harmonic_response

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from _fe_hermite import _hermite, matrices  # noqa: E402

INF = math.inf
X = np.linspace(0.0, 1.0, 41)
SPRINGS = Ends(beta=(INF, 300.0, INF, INF, 2.0, 0.0, 0.0, 15.0))


def max_difference(a, b):
    (aw, av), (bw, bv) = a.amplitudes(X), b.amplitudes(X)
    scale = max(np.max(np.abs(bw)), np.max(np.abs(bv)))
    return max(np.max(np.abs(aw - bw)), np.max(np.abs(av - bv))) / scale


def test_modal_and_direct_agree_for_boundary_inputs_and_distributed_loads(odd_blade):
    loads = HarmonicLoads.of(F={2: 0.01, 4: -0.004}, Fstar={6: 0.02, 7: 0.03}, P="0.01*xi", Q="0.02*(1 - xi)**2")
    for omega in (0.7, 13.0):
        direct = harmonic_response(odd_blade, SPRINGS, omega, loads)
        modal = harmonic_response(odd_blade, SPRINGS, omega, loads, method="modal", tolerance=1e-9)
        assert max_difference(modal, direct) < 1e-8


def test_modal_and_direct_agree_for_point_loads_given_enough_modes(odd_blade):
    loads = HarmonicLoads.of(points=(HarmonicPoint(at=0.37, P=0.003, Q=-0.001),))
    direct = harmonic_response(odd_blade, SPRINGS, 2.0, loads)
    modal = harmonic_response(odd_blade, SPRINGS, 2.0, loads, method="modal", modes=240)
    assert max_difference(modal, direct) < 1e-8


def fe_harmonic(beam, betas, omega, elements, *, prescribed=None, point=None):
    """(K - omega^2 M) u = f with Hermite FE; prescribed {dof: value}; point (x, P, Q). W, V on X."""

    def section(x):
        s = beam.section(x)
        return s.Byy, s.Bzz, s.Byz, s.M

    K, M = matrices(section, elements)
    last = 4 * elements
    dof = [1, 0, 3, 2, last + 1, last + 0, last + 3, last + 2]
    size = K.shape[0]
    f = np.zeros(size)
    fixed = dict(prescribed or {})
    for i, b in enumerate(betas):
        if math.isinf(b):
            fixed.setdefault(dof[i], 0.0)
        else:
            K[dof[i], dof[i]] += b
    h = 1.0 / elements
    if point is not None:
        x0, p, q = point
        e = min(int(x0 / h), elements - 1)
        n, _ = _hermite(np.array([2 * (x0 - e * h) / h - 1]), h)
        d = np.array([0, 1, 4, 5]) + 4 * e
        f[d] += n[:, 0] * p
        f[d + 2] += n[:, 0] * q
    D = K - omega**2 * M
    pd = np.array(sorted(fixed))
    fd = np.array([k for k in range(size) if k not in fixed])
    up = np.array([fixed[k] for k in pd])
    u = np.zeros(size)
    u[pd] = up
    u[fd] = scipy.linalg.solve(D[np.ix_(fd, fd)], f[fd] - D[np.ix_(fd, pd)] @ up)
    W, V = [], []
    for x in X:
        e = min(int(x / h), elements - 1)
        n, _ = _hermite(np.array([2 * (x - e * h) / h - 1]), h)
        d = np.array([0, 1, 4, 5]) + 4 * e
        W.append(n[:, 0] @ u[d])
        V.append(n[:, 0] @ u[d + 2])
    return np.array(W), np.array(V)


def test_both_agree_with_an_independent_finite_element_solution(odd_blade):
    ends = Ends(beta=(INF, INF, INF, INF, 0.0, 0.0, 0.0, 0.0))
    point = HarmonicLoads.of(points=(HarmonicPoint(at=0.5, P=0.003, Q=0.001),))
    motion = HarmonicLoads.of(F={2: 0.01})
    for loads, kw in ((point, {"point": (0.5, 0.003, 0.001)}), (motion, {"prescribed": {0: 0.01}})):
        r = harmonic_response(odd_blade, ends, 3.0, loads)
        w, v = r.amplitudes(X)
        fw, fv = fe_harmonic(odd_blade, ends.beta, 3.0, 80, **kw)
        scale = max(np.max(np.abs(fw)), np.max(np.abs(fv)))
        assert max(np.max(np.abs(w.real - fw)), np.max(np.abs(v.real - fv))) < 1e-6 * scale


def test_zero_frequency_limit_is_the_static_solution():
    """Boundary inputs give the shifting functions; a tip-clamped point load the closed form."""
    beam = Beam.uniform(rigidity=3.7, mass=0.6)
    ends = Ends.from_restraints(left="clamped", right="free")
    sf = shifting_functions(beam, ends)
    for i in (1, 2, 3, 4):
        r = harmonic_response(beam, ends, 1e-7, HarmonicLoads.of(F={i: 1.0}))
        w, v = r.amplitudes(X)
        np.testing.assert_allclose(w.real, sf.g(X)[i - 1], atol=1e-12)
        np.testing.assert_allclose(v.real, sf.gbar(X)[i - 1], atol=1e-12)
    a, p = 0.6, 0.003
    r = harmonic_response(beam, ends, 1e-7, HarmonicLoads.of(points=(HarmonicPoint(at=a, P=p),)))
    tip = r.amplitudes([1.0])[0][0].real
    assert tip == pytest.approx(p * a**2 * (3 - a) / (6 * 3.7), rel=1e-11)


def test_undamped_resonance_is_refused_and_damping_gives_finite_amplitudes(odd_blade):
    ends = Ends.from_restraints(left="clamped", right="free")
    modes = natural_frequencies(odd_blade, ends, 4)
    loads = HarmonicLoads.of(points=(HarmonicPoint(at=1.0, P=0.01),))
    with pytest.raises(ResonanceError, match="mode 1"):
        harmonic_response(odd_blade, ends, float(modes.frequencies[0]), loads)
    with pytest.raises(ResonanceError):
        harmonic_response(odd_blade, ends, float(modes.frequencies[1]), loads, method="modal")
    zeta = 0.02
    r = harmonic_response(odd_blade, ends, float(modes.frequencies[0]), loads, method="modal", damping=zeta)
    w, v = r.amplitudes([1.0])
    assert np.isfinite(w[0]) and abs(w[0].imag) > 100 * abs(w[0].real)  # 90 degrees out of phase
    # the resonant mode dominates: |T1| = |f1| / (2 zeta Lambda1^2)
    shape_w, shape_v = modes.displacements([1.0])
    f1 = 0.01 * shape_w[0, 0]
    expected = f1 / (2 * zeta * modes.frequencies[0] ** 2) * shape_w[0, 0]
    assert abs(w[0].imag) == pytest.approx(abs(expected), rel=0.02)
    with pytest.raises(InvalidInputError, match="damping"):
        harmonic_response(odd_blade, ends, 1.0, loads, damping=0.01)  # direct is undamped


def test_frequency_response_band_equals_the_direct_solution_at_each_frequency(odd_blade):
    """The vectorised band (shapes evaluated once for all frequencies) against the direct
    boundary-value solution, an independent method, at every frequency of the band."""
    ends = Ends.from_restraints(left="clamped", right="free")
    loads = HarmonicLoads.of(F={2: 0.01}, P="0.1*(1 + xi)", Q="0.02")
    band = np.array([0.5, 1.0, 2.5, 6.0])
    xi = [0.3, 0.5, 1.0]
    w, v = frequency_response(odd_blade, ends, band, loads, xi)
    assert w.shape == v.shape == (4, 3)
    for k, omega in enumerate(band):
        direct = harmonic_response(odd_blade, ends, omega, loads)
        dw, dv = direct.amplitudes(xi)
        peak = max(np.max(np.abs(dw)), np.max(np.abs(dv)))
        np.testing.assert_allclose(w[k], dw, rtol=0, atol=1e-7 * peak)
        np.testing.assert_allclose(v[k], dv, rtol=0, atol=1e-7 * peak)


# --- control -----------------------------------------------------------------------------------

FIG3_LOADS = HarmonicLoads.of(points=(HarmonicPoint(at=0.5, P=0.003),))
CANTILEVER = Ends.from_restraints(left="clamped", right="free")


@pytest.mark.parametrize("stations, inputs", [([1.0], [2, 4]), ([1.0], [1, 3]), ([0.3, 1.0], [1, 2, 3, 4]),
                                              ([0.2, 0.5, 0.8], [1, 2, 3, 4, 5, 8])])  # fmt: skip
def test_controlled_stations_are_still(fig2_blade, stations, inputs):
    c = control(fig2_blade, CANTILEVER, 1.0, FIG3_LOADS, stations, inputs)
    assert c.kind == "exact"
    uncontrolled = max(np.max(np.abs(v)) for v in c.uncontrolled.amplitudes(stations))
    w, v = c.amplitudes(stations)
    assert max(np.max(np.abs(w)), np.max(np.abs(v))) < 1e-12 * uncontrolled
    assert 1.0 <= c.condition_number < 1e6


def test_more_inputs_than_conditions_gives_the_minimum_norm_inputs(fig2_blade):
    c = control(fig2_blade, CANTILEVER, 1.0, FIG3_LOADS, [1.0], [1, 2, 3, 4])
    assert c.kind == "minimum-norm" and c.residual < 1e-16
    pairs = [control(fig2_blade, CANTILEVER, 1.0, FIG3_LOADS, [1.0], p) for p in ([1, 3], [2, 4], [1, 4], [2, 3])]
    assert c.effort < min(p.effort for p in pairs)


def test_fewer_inputs_than_conditions_gives_least_squares(fig2_blade):
    c = control(fig2_blade, CANTILEVER, 1.0, FIG3_LOADS, [1.0], [2])
    assert c.kind == "least-squares" and c.residual > 0
    # the residual is what one input cannot remove: no single F2 does better
    for trial in (0.9, 1.1):
        scaled = c.inputs[2] * trial
        w0, v0 = c.uncontrolled.amplitudes([1.0])
        dw, dv = c.influence[0].amplitudes([1.0])
        r = np.hypot((w0 + scaled * dw).real, (v0 + scaled * dv).real)
        best = np.hypot(*c.amplitudes([1.0]))
        assert r[0] >= best[0]


def test_search_ranks_subsets_by_effort(fig2_blade):
    """Against control() of every pair of inputs, solved one by one: the same efforts, and the
    search's first is the independent minimum (a sorted list alone is sorted by construction)."""
    ranked = search_controls(fig2_blade, CANTILEVER, 1.0, FIG3_LOADS, [1.0])
    alone = {}
    for pair in itertools.combinations(range(1, 9), 2):
        try:
            alone[pair] = control(fig2_blade, CANTILEVER, 1.0, FIG3_LOADS, [1.0], list(pair)).effort
        except InvalidInputError:
            continue
    assert {tuple(c.inputs) for c in ranked} == set(alone)
    for c in ranked:
        assert c.effort == pytest.approx(alone[tuple(c.inputs)], rel=1e-12)
        assert c.effort == pytest.approx(float(np.linalg.norm(list(c.inputs.values()))), rel=1e-14)
    assert ranked[0].effort == min(alone.values()) and set(ranked[0].inputs) == {2, 4}


def test_inputs_that_cannot_act_are_refused():
    untwisted = Beam.principal(B1=1.0, B2=4.0, twist=0.0)
    with pytest.raises(InvalidInputError, match="no chosen input moves V"):
        control(untwisted, CANTILEVER, 1.0, FIG3_LOADS, [1.0], [1, 2])


@pytest.mark.parametrize(
    "stations, inputs, field",
    [([1.2], [2, 4], "zero_at"), ([0.5, 0.5], [1, 2, 3, 4], "zero_at"), ([1.0], [2, 2], "inputs"),
     ([1.0], [0, 4], "inputs"), ([0.1, 0.2, 0.3, 0.4, 0.5], [1, 2], "zero_at")],
)  # fmt: skip
def test_bad_control_choices(fig2_blade, stations, inputs, field):
    with pytest.raises(InvalidInputError, match=field):
        control(fig2_blade, CANTILEVER, 1.0, FIG3_LOADS, stations, inputs)


def test_negative_frequency_is_refused(fig2_blade):
    with pytest.raises(InvalidInputError, match="omega"):
        harmonic_response(fig2_blade, CANTILEVER, -1.0, FIG3_LOADS)


def test_static_load_on_a_free_beam_is_a_resonance_not_a_crash():
    ends = Ends.from_restraints(left="free", right="free")
    loads = HarmonicLoads.of(points=(HarmonicPoint(at=0.3, P=1.0),))
    for method in ("direct", "modal"):
        with pytest.raises(ResonanceError, match="omega = 0"):
            harmonic_response(Beam.uniform(), ends, 0.0, loads, method=method)
    # away from zero the free beam responds, and both methods agree
    direct = harmonic_response(Beam.uniform(), ends, 2.0, loads)
    modal = harmonic_response(Beam.uniform(), ends, 2.0, loads, method="modal", modes=240)
    np.testing.assert_allclose(modal.amplitudes(X)[0], direct.amplitudes(X)[0], atol=1e-8)


def test_mode_acceleration_makes_a_point_load_series_converge_with_few_modes(odd_blade):
    """The loads' static response is exact (the direct solver at omega = 0) and the series carries
    only f_n [1/(Lambda^2 - omega^2) - 1/Lambda^2]: a point load's series converged like N^-3
    (hundreds of modes for 1e-8); now a dozen modes meet 1e-10, against the direct solution."""
    ends = Ends.from_restraints(left="clamped", right="free")
    loads = HarmonicLoads.of(points=(HarmonicPoint(at=0.37, P=0.003, Q=-0.002),), P="0.1*(1 + xi)")
    x = np.linspace(0.0, 1.0, 41)
    omega = 0.8 * natural_frequencies(odd_blade, ends, 1).frequencies[0]
    dw, dv = harmonic_response(odd_blade, ends, omega, loads).amplitudes(x)
    peak = max(np.max(np.abs(dw)), np.max(np.abs(dv)))
    modal = harmonic_response(odd_blade, ends, omega, loads, method="modal", tolerance=1e-10)
    mw, mv = modal.amplitudes(x)
    error = max(np.max(np.abs(mw - dw)), np.max(np.abs(mv - dv)))
    assert modal.modes_used <= 24 and error <= 1e-10 * peak
    assert error <= modal.truncation_estimate
    # the same with 6 fixed modes is still good to ~1e-6: the plain series was ~1e-3 off there
    six = harmonic_response(odd_blade, ends, omega, loads, method="modal", modes=6)
    sw, _ = six.amplitudes(x)
    assert np.max(np.abs(sw - dw)) <= max(1e-5 * peak, six.truncation_estimate)


def test_without_a_static_response_the_plain_series_is_kept():
    """Free-free ends have no static response to a load: the series stays the paper's (61)."""
    beam = Beam.principal(B1=1.0, B2=4.0, twist=0.5)
    ends = Ends.from_restraints(left="free", right="free")
    loads = HarmonicLoads.of(P="0.2")
    modal = harmonic_response(beam, ends, 3.0, loads, method="modal", modes=40)
    w, _ = modal.amplitudes([0.0, 0.5, 1.0])
    # a uniform load on a uniform free-free beam excites only the rigid translation: W = -P/omega^2
    np.testing.assert_allclose(w.real, -0.2 / 9.0, rtol=1e-9)
