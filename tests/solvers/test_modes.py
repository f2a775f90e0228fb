"""Natural frequencies and modes (Eqs. 38-44): closed forms, two methods, invariants, robustness."""

import math

import numpy as np
import pytest
import scipy.linalg
import scipy.sparse

from pretwist import Beam, Ends, InvalidInputError, natural_frequencies
from pretwist.model.structure import Structure
from pretwist.solvers._collocation import model_for
from pretwist.solvers._galerkin import Discretisation, SampledBeam, assemble
from pretwist.solvers.transfer import count_below
from reference.uniform_reference import plane_frequencies

INF = math.inf
# (name, (rotation, translation) at 0, (rotation, translation) at 1)
CLASSICAL = {
    "clamped-free": ((INF, INF), (0.0, 0.0)),
    "clamped-clamped": ((INF, INF), (INF, INF)),
    "clamped-hinged": ((INF, INF), (0.0, INF)),
    "hinged-hinged": ((0.0, INF), (0.0, INF)),
    "free-free": ((0.0, 0.0), (0.0, 0.0)),
    "sliding-free": ((INF, 0.0), (0.0, 0.0)),
    "elastic": ((35.0, 410.0), (2.5, 17.0)),
    "elastic-stiff-soft": ((1e5, INF), (1e-3, 60.0)),
}
RIGID = {"free-free": 2, "sliding-free": 1}


def ends_of(plane_z, plane_y):
    (rz0, tz0), (rz1, tz1) = plane_z
    (ry0, ty0), (ry1, ty1) = plane_y
    return Ends(beta=(rz0, tz0, ry0, ty0, rz1, tz1, ry1, ty1))


def closed_form(case, count):
    """Both planes of an untwisted uniform beam: Byy = 3.7, Bzz = 11.3, M = 0.6 (non-unit)."""
    (r0, t0), (r1, t1) = CLASSICAL[case]
    betas = (r0, t0, r1, t1)
    values = plane_frequencies(3.7, 0.6, betas, count) + plane_frequencies(11.3, 0.6, betas, count)
    zeros = [0.0] * (2 * RIGID.get(case, 0))
    return np.array(sorted(zeros + values)[:count])


UNIFORM = Beam.fixed_frame(Byy=3.7, Bzz=11.3, Byz=0.0, M=0.6)


@pytest.mark.parametrize("case", sorted(CLASSICAL))
def test_uniform_beams_match_classical_frequency_equations(case):
    count = 8
    expected = closed_form(case, count)
    ends = ends_of(CLASSICAL[case], CLASSICAL[case])
    modes = natural_frequencies(UNIFORM, ends, count)
    scale = np.maximum(expected, 1.0)
    assert np.all(np.abs(modes.frequencies - expected) <= 1e-10 * scale), (modes.frequencies, expected)
    assert np.all(modes.error_estimate <= 1e-10 * scale)
    assert modes.rigid_body_modes == 2 * RIGID.get(case, 0)
    assert np.all(modes.frequencies[: modes.rigid_body_modes] == 0.0)


@pytest.mark.parametrize("case", ["clamped-free", "free-free", "elastic", "hinged-hinged"])
def test_transfer_method_matches_classical_frequency_equations(case):
    count = 6
    expected = closed_form(case, count)
    modes = natural_frequencies(UNIFORM, ends_of(CLASSICAL[case], CLASSICAL[case]), count, method="transfer")
    assert np.all(np.abs(modes.frequencies - expected) <= 1e-10 * np.maximum(expected, 1.0))


SPRINGS = Ends(beta=(40.0, 900.0, 3.0, INF, 0.5, 20.0, 0.0, 7.0))


@pytest.mark.parametrize("ends", [SPRINGS, Ends.from_restraints(left="clamped", right="free")])
def test_two_methods_agree_on_twisted_tapered_restrained_beams(odd_blade, ends):
    count = 8
    g = natural_frequencies(odd_blade, ends, count)
    t = natural_frequencies(odd_blade, ends, count, method="transfer")
    assert np.all(np.abs(g.frequencies - t.frequencies) <= 1e-9 * g.frequencies)
    x = np.linspace(0, 1, 41)
    sg, st = g.shapes(x), t.shapes(x)
    for field in ("W", "V", "slope_W", "slope_V", "moment_W", "moment_V", "shear_W", "shear_V"):
        a, b = getattr(sg, field), getattr(st, field)
        scale = np.max(np.abs(b), axis=1, keepdims=True) + 1e-300
        assert np.max(np.abs(a - b) / scale) < 1e-7, field


def quadrature(points=300):
    t, w = np.polynomial.legendre.leggauss(points)
    return 0.5 * (t + 1), 0.5 * w


@pytest.mark.parametrize("method", ["galerkin", "transfer"])
def test_orthogonality_eq_44(odd_blade, method):
    modes = natural_frequencies(odd_blade, SPRINGS, 8, method=method)
    x, w = quadrature()
    s = modes.shapes(x)
    m = odd_blade.M(x)
    gram = (s.W * m * w) @ s.W.T + (s.V * m * w) @ s.V.T
    np.testing.assert_allclose(gram, np.eye(8), atol=1e-10)


@pytest.mark.parametrize("method", ["galerkin", "transfer"])
def test_rayleigh_quotient_equals_eigenvalue(odd_blade, method):
    """int [W'' V''] B [W'' V'']^T + sum beta q^2 over int M (W^2 + V^2) = Lambda^2, with the
    curvatures recovered from the moments: W'' = Czz Mw + Cyz Mv."""
    ends = SPRINGS
    modes = natural_frequencies(odd_blade, ends, 6, method=method)
    x, w = quadrature()
    s = modes.shapes(x)
    czz, cyz, cyy = odd_blade.compliance(x)
    wpp = czz * s.moment_W + cyz * s.moment_V
    vpp = cyz * s.moment_W + cyy * s.moment_V
    strain = (s.moment_W * wpp + s.moment_V * vpp) @ w
    ends_values = modes.shapes(np.array([0.0, 1.0]))
    e = ends_values
    q = [e.slope_W[:, 0], e.W[:, 0], e.slope_V[:, 0], e.V[:, 0]]
    q += [e.slope_W[:, 1], e.W[:, 1], e.slope_V[:, 1], e.V[:, 1]]
    springs = sum(b * qi**2 for b, qi in zip(ends.beta, q, strict=True) if math.isfinite(b))
    kinetic = (odd_blade.M(x) * (s.W**2 + s.V**2)) @ w
    np.testing.assert_allclose((strain + springs) / kinetic, modes.frequencies**2, rtol=1e-9)


def test_boundary_conditions_of_the_modes(odd_blade):
    """The natural conditions (29)-(36) hold for the modes (they are not imposed on the Galerkin
    basis, so this checks convergence too)."""
    modes = natural_frequencies(odd_blade, SPRINGS, 6)
    b0, b1 = SPRINGS.boundary_matrices()
    s = modes.shapes(np.array([0.0, 1.0]))
    y = np.stack([s.W, s.slope_W, s.moment_W, s.shear_W, s.V, s.slope_V, s.moment_V, s.shear_V])
    residual = b0 @ y[:, :, 0] + b1 @ y[:, :, 1]
    scale = np.max(np.abs(y), axis=(0, 2))
    assert np.max(np.abs(residual) / scale) < 1e-8


def test_reversed_twist_changes_no_frequency(odd_blade):
    mirror = odd_blade.with_twist("-(1.3*xi*(2 - xi) + 0.2)")
    a = natural_frequencies(odd_blade, SPRINGS, 8)
    b = natural_frequencies(mirror, SPRINGS, 8)
    np.testing.assert_allclose(a.frequencies, b.frequencies, rtol=1e-12)


def test_equal_principal_rigidities_make_twist_irrelevant():
    law = "2*(1 - 0.3*xi)**2"
    ends = Ends.from_restraints(left="clamped", right="free")
    plain = natural_frequencies(Beam.principal(B1=law, B2=law, twist=0.0, M="1 - 0.2*xi"), ends, 6)
    twisted = natural_frequencies(Beam.principal(B1=law, B2=law, twist="3*xi**2", M="1 - 0.2*xi"), ends, 6)
    np.testing.assert_allclose(plain.frequencies, twisted.frequencies, rtol=1e-12)


def test_exact_degeneracy_gives_two_independent_plane_pure_shapes():
    beam = Beam.uniform(rigidity=2.0, mass=0.5)
    modes = natural_frequencies(beam, Ends.from_restraints(left="clamped", right="free"), 6)
    f = modes.frequencies
    np.testing.assert_allclose(f[0::2], f[1::2], rtol=1e-13)
    np.testing.assert_allclose(f[0], 1.8751040687119611**2 * 2.0, rtol=1e-12)
    x, w = quadrature()
    s = modes.shapes(x)
    share_w = (s.W**2 * 0.5) @ w
    np.testing.assert_allclose(share_w, [1, 0, 1, 0, 1, 0], atol=1e-12)  # first of a pair is pure W
    t = natural_frequencies(beam, Ends.from_restraints(left="clamped", right="free"), 6, method="transfer")
    np.testing.assert_allclose(t.frequencies, f, rtol=1e-10)
    np.testing.assert_allclose((t.shapes(x).W ** 2 * 0.5) @ w, [1, 0, 1, 0, 1, 0], atol=1e-10)


def test_near_degenerate_pairs_are_all_found():
    """B2/B1 = 1 + 1e-6 splits each pair by ~5e-7 relative: no mode lost, none doubled."""
    beam = Beam.principal(B1="1 - 0.2*xi", B2="(1 + 1e-6)*(1 - 0.2*xi)", twist="2*xi", M=1.0)
    ends = Ends.from_restraints(left="clamped", right="free")
    modes = natural_frequencies(beam, ends, 8)
    f = modes.frequencies
    gaps = f[1::2] / f[0::2] - 1
    assert np.all((gaps > 1e-7) & (gaps < 1e-6))
    transfer = natural_frequencies(beam, ends, 8, method="transfer")
    np.testing.assert_allclose(transfer.frequencies, f, rtol=1e-11)


@pytest.mark.parametrize(
    "left, right, rigid",
    [("free", "free", 4), ("sliding", "free", 2), ("hinged", "free", 2), ("free", "sliding", 2)],
)
def test_rigid_body_modes_come_first_as_zeros(left, right, rigid, odd_blade):
    ends = Ends.from_restraints(left=left, right=right)
    g = natural_frequencies(odd_blade, ends, rigid + 4)
    t = natural_frequencies(odd_blade, ends, rigid + 4, method="transfer")
    assert g.rigid_body_modes == t.rigid_body_modes == rigid
    assert np.all(g.frequencies[:rigid] == 0) and np.all(g.frequencies[rigid:] > 1.0)
    np.testing.assert_allclose(g.frequencies[rigid:], t.frequencies[rigid:], rtol=1e-9)
    x, w = quadrature()
    s = g.shapes(x)
    np.testing.assert_allclose(s.moment_W[:rigid], 0.0, atol=1e-12)  # rigid motions carry no moment
    gram = (s.W * odd_blade.M(x) * w) @ s.W.T + (s.V * odd_blade.M(x) * w) @ s.V.T
    np.testing.assert_allclose(gram, np.eye(rigid + 4), atol=1e-10)


def test_springs_approach_their_limits_smoothly(odd_blade):
    """Tip translational spring from 1e-8 to 1e8 in both planes: monotone, and at the extremes
    within the predicted distance of the free and the pinned limits."""
    clamped_free = Ends.from_restraints(left="clamped", right="free")
    betas = 10.0 ** np.arange(-8, 9, 2)
    spectra = []
    for beta in betas:
        ends = clamped_free.with_spring(6, beta).with_spring(8, beta)
        spectra.append(natural_frequencies(odd_blade, ends, 6).frequencies)
    spectra = np.array(spectra)
    assert np.all(np.diff(spectra, axis=0) >= -1e-12 * spectra[1:])  # stiffer spring, higher frequencies
    free = natural_frequencies(odd_blade, clamped_free, 6).frequencies
    pinned = natural_frequencies(odd_blade, Ends.from_restraints(left="clamped", right="hinged"), 6).frequencies
    np.testing.assert_allclose(spectra[0], free, rtol=1e-8)
    np.testing.assert_allclose(spectra[-1], pinned, rtol=1e-5)
    # transfer agrees at both extremes
    for beta, row in ((1e-8, spectra[0]), (1e8, spectra[-1])):
        ends = clamped_free.with_spring(6, beta).with_spring(8, beta)
        t = natural_frequencies(odd_blade, ends, 6, method="transfer").frequencies
        np.testing.assert_allclose(t, row, rtol=1e-9)


def test_soft_springs_everywhere_give_near_rigid_modes(odd_blade):
    ends = Ends(beta=(1e-8,) * 8)
    modes = natural_frequencies(odd_blade, ends, 6)
    assert modes.rigid_body_modes == 0
    assert np.all(modes.frequencies[:4] < 1e-3) and np.all(modes.frequencies[:4] > 0)
    free = natural_frequencies(odd_blade, Ends.from_restraints(left="free", right="free"), 6)
    np.testing.assert_allclose(modes.frequencies[4:], free.frequencies[4:], rtol=1e-7)


@pytest.mark.parametrize("beam_name", ["fig2_blade", "odd_blade"])
def test_wittrick_williams_count_confirms_no_missed_mode(beam_name, request):
    beam = request.getfixturevalue(beam_name)
    modes = natural_frequencies(beam, SPRINGS, 10)
    f = modes.frequencies
    between = np.concatenate([[0.5 * f[0]], 0.5 * (f[:-1] + f[1:]), [f[-1] * 1.001]])
    counts = [count_below(Structure(beam, SPRINGS), x) for x in between]
    assert counts == list(range(11))


@pytest.mark.parametrize("beam_name", ["fig2_blade", "odd_blade"])
def test_the_count_on_the_direct_solves_sub_elements_is_the_count_on_its_own(beam_name, request):
    """The harmonic guard counts modes below 1.5 w on the direct solve's sub-elements (model_for at
    w^2): the same count as on count_below's own model, at every midpoint between the frequencies;
    a model too coarse for the frequency is refused rather than miscounted."""
    beam = request.getfixturevalue(beam_name)
    structure = Structure(beam, SPRINGS)
    f = natural_frequencies(beam, SPRINGS, 10).frequencies
    between = np.concatenate([[0.5 * f[0]], 0.5 * (f[:-1] + f[1:])])
    for x in between:
        direct = model_for(beam, max((x / 1.5) ** 2, 1.0))
        assert direct.clamped_bound >= x
        assert count_below(structure, x, direct) == count_below(structure, x)
    coarse = model_for(beam, 1.0)
    with pytest.raises(ValueError, match="counts hold up to"):
        count_below(structure, 1.01 * coarse.clamped_bound, coarse)


def galerkin_eigenvalues(beam, ends, edges, p, count):
    """Plain Galerkin eigenvalues at a fixed discretisation, by the inverse pencil M x = mu K x
    (the direct K x = lambda M x has an eps*lambda_max floor of ~2e-6 here at p = 18)."""
    K, M, _ = assemble(SampledBeam.of(Structure(beam, ends), Discretisation(np.asarray(edges, float), p)))
    if scipy.sparse.issparse(K):  # many elements are assembled sparse
        K, M = K.toarray(), M.toarray()
    return 1.0 / scipy.linalg.eigh(M, K, eigvals_only=True)[::-1][:count]


@pytest.mark.parametrize("p, order", [(3, 4.0), (5, 8.0)])
def test_h_convergence_has_the_theoretical_order(p, order):
    """Degree-p C1 elements: eigenvalue error O(h^(2(p-1))): 4 for Hermite cubics, 8 for quintics."""
    beam = Beam.fixed_frame(Byy=3.7, Bzz=11.3, M=0.6)
    ends = Ends.from_restraints(left="clamped", right="free")
    exact = (1.8751040687119611**2 * math.sqrt(3.7 / 0.6)) ** 2
    sizes = [8, 16, 32] if p == 3 else [2, 3, 4]  # asymptotic, above the round-off floor
    errors = [galerkin_eigenvalues(beam, ends, np.linspace(0, 1, n + 1), p, 1)[0] - exact for n in sizes]
    assert all(e > 0 for e in errors)  # Rayleigh-Ritz: from above
    fitted = -np.polyfit(np.log(sizes), np.log(errors), 1)[0]
    assert abs(fitted - order) < 0.2, fitted


def test_p_convergence_is_exponential(fig2_blade):
    """One element, rising p: log error falls linearly in p (spectral), at a fitted rate."""
    ends = Ends.from_restraints(left="clamped", right="free")
    reference = natural_frequencies(fig2_blade, ends, 4).frequencies[3] ** 2
    ps = np.array([10, 12, 14, 16, 18])
    errors = np.array([galerkin_eigenvalues(fig2_blade, ends, [0, 1], p, 4)[3] - reference for p in ps])
    assert np.all(errors > 0) and np.all(np.diff(np.log(errors)) < 0)
    slope, _ = np.polyfit(ps, np.log10(errors), 1)
    assert -1.6 < slope < -0.9, slope  # about 1.2 decades per degree


def test_error_estimates_bound_the_true_error(fig2_blade):
    ends = Ends.from_restraints(left="clamped", right="free")
    g = natural_frequencies(fig2_blade, ends, 10)
    t = natural_frequencies(fig2_blade, ends, 10, method="transfer")
    difference = np.abs(g.frequencies - t.frequencies)
    assert np.all(difference <= g.error_estimate + t.error_estimate)
    assert np.all(g.error_estimate <= 1e-10 * g.frequencies)


def test_signs_are_deterministic(fig2_blade):
    ends = Ends.from_restraints(left="clamped", right="free")
    x = np.linspace(0, 1, 101)
    for method in ("galerkin", "transfer"):
        s = natural_frequencies(fig2_blade, ends, 5, method=method).shapes(x)
        amplitude = s.W**2 + s.V**2
        k = np.argmax(amplitude, axis=1)
        dominant = np.where(np.abs(s.W[np.arange(5), k]) >= np.abs(s.V[np.arange(5), k]),
                            s.W[np.arange(5), k], s.V[np.arange(5), k])  # fmt: skip
        assert np.all(dominant > 0)


@pytest.mark.parametrize("count", [0, -1, 100000, 2.5, True])
def test_bad_counts(count):
    with pytest.raises(InvalidInputError, match="count"):
        natural_frequencies(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), count)


def test_bad_method_and_stations():
    ends = Ends.from_restraints(left="clamped", right="free")
    with pytest.raises(InvalidInputError, match="method"):
        natural_frequencies(Beam.uniform(), ends, 2, method="magic")
    with pytest.raises(InvalidInputError, match="xi"):
        natural_frequencies(Beam.uniform(), ends, 2).shapes([0.5, 1.2])


@pytest.mark.parametrize("interpolation", ["linear", "pchip"])
def test_table_laws_use_several_elements_and_both_methods_agree(interpolation):
    """Tables (C0 or C1 at their stations) put element boundaries at the stations; the
    multi-element Galerkin path and the transfer method agree."""
    stations = [0.0, 0.15, 0.4, 0.7, 1.0]
    beam = Beam.principal(
        B1={"xi": stations, "value": [3.0, 2.4, 1.5, 0.9, 0.5]},
        B2={"xi": stations, "value": [40.0, 31.0, 18.0, 9.0, 4.0]},
        twist={"xi": stations, "value": [0.3, 0.25, 0.1, -0.1, -0.2]},
        M={"xi": stations, "value": [2.0, 1.7, 1.2, 0.8, 0.6]},
        interpolation=interpolation,
    )
    ends = Ends(beta=(INF, INF, INF, INF, 0.0, 5.0, 0.0, 0.0))
    g = natural_frequencies(beam, ends, 8)
    assert g.resolution.startswith("4 elements")
    t = natural_frequencies(beam, ends, 8, method="transfer")
    np.testing.assert_allclose(g.frequencies, t.frequencies, rtol=1e-9)
    t, wt = np.polynomial.legendre.leggauss(40)  # Gauss on each panel between stations
    x = np.concatenate([a + 0.5 * (b - a) * (t + 1) for a, b in zip(stations[:-1], stations[1:], strict=True)])
    w = np.concatenate([0.5 * (b - a) * wt for a, b in zip(stations[:-1], stations[1:], strict=True)])
    s = g.shapes(x)
    gram = (s.W * beam.M(x) * w) @ s.W.T + (s.V * beam.M(x) * w) @ s.V.T
    np.testing.assert_allclose(gram, np.eye(8), atol=1e-11)


@pytest.mark.parametrize("method", ["galerkin", "transfer"])
def test_fewer_modes_than_rigid_motions(method: str) -> None:
    """A free–free beam has four rigid motions: asking for 1 to 4 modes returns that many zero
    frequencies with unit norms (it used to crash in the Galerkin estimate), and 5 adds the first
    elastic one, 4.7300408² (the free–free root)."""
    free = Ends.from_restraints(left="free", right="free")
    for count in (1, 3, 4):
        modes = natural_frequencies(Beam.uniform(), free, count, method=method)
        assert modes.count == count and modes.rigid_body_modes == count
        np.testing.assert_array_equal(modes.frequencies, np.zeros(count))
        np.testing.assert_allclose(modes.norms(), np.ones(count), rtol=1e-10)
        assert modes.shapes(np.array([0.5])).W.shape == (count, 1)
    five = natural_frequencies(Beam.uniform(), free, 5, method=method)
    assert five.frequencies[4] == pytest.approx(4.730040744862704**2, rel=1e-10)


@pytest.mark.parametrize(("bzz", "count"), [(4.0, 8), (3.0, 6)])
def test_transfer_refinement_at_a_root_exact_to_the_last_bit(bzz: float, count: int) -> None:
    """Untwisted, the planes decouple, and the transfer method's inverse-iteration shift can land
    on a root of the discrete model exactly: that raised LinAlgError (a singular shooting matrix).
    The shift is now nudged by 1e-9 and the frequencies are the classical ones in both planes."""
    roots = np.array([1.875104068711961, 4.694091132974175, 7.854757438237613, 10.99554073487547, 14.13716839104647])
    cantilever = Ends.from_restraints(left="clamped", right="free")
    modes = natural_frequencies(Beam.fixed_frame(Byy=1.0, Bzz=bzz), cantilever, count, method="transfer")
    expected = np.sort(np.concatenate([roots**2, math.sqrt(bzz) * roots**2]))[:count]
    np.testing.assert_allclose(modes.frequencies, expected, rtol=1e-10)
    assert np.all(np.abs(modes.frequencies - expected) <= modes.error_estimate + 1e-13 * expected)
