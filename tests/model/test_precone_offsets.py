"""A coned blade's centrifugal terms against the exact potential of a section of point masses.

The blade's axis is coned by βp about the lag axis: a point at (x, y, z) of the blade's frame
(x along the axis from the root, y lag, z flap) sits at (δ + x cos βp − z sin βp, y,
x sin βp + z cos βp) in the rotating frame, whose rotation axis is the last one (βp > 0 tilts the
axis toward +z, the flap direction W), and the centrifugal potential of a particle is
−½ η² m [(δ + x cos βp − z sin βp)² + y²].  Here a section is made of point masses moved by the
exact rigid-section kinematics (the twist Φ about the elastic axis, the slopes' rotation of the
section, the translations; as tests/model/test_coupling.py), and the second-order part of their
potential is computed exactly, by forward-mode differentiation to second order (a jet): the
operator's quadratic form must be that, less the one class the model leaves out, the products of
the slopes' first-order axial displacement −(V' y₀ + W' z₀) with the first-order motion (the
centrifugal share of the rotary inertia of bending; docs/theory_coupled.md, section 0).  The
tension, which comes from the foreshortening these kinematics omit, is checked against the same
particles' pull along the axis.  Then the two eigen-solvers on coned offset blades, a closed form,
and the unconed operator, unchanged.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pretwist import Beam, CoupledSection, Ends, natural_frequencies
from pretwist.errors import InvalidInputError
from pretwist.model.operator import BeamOperator, coupled_state_matrix, stiffness_terms

# the generalised coordinates at a station, and the operator fields that name them
FIELDS = ("U", "V", "W", "V'", "W'", "P")
SLOPES = [3, 4]

RNG = np.random.default_rng(41)
ETA = RNG.uniform(-0.04, 0.07, 11)
ZETA = RNG.uniform(-0.006, 0.006, 11)
MASS = RNG.uniform(0.05, 0.2, 11)
ZETA = ZETA - np.sum(MASS * ZETA) / np.sum(MASS)  # the centre of mass on the chord (Σ m ζ = 0)
TOTAL = float(np.sum(MASS))
E_G = float(np.sum(MASS * ETA) / TOTAL)
# the inertia about the elastic axis, not principal along the chord: principal axes at θ + α
_I_ETA, _I_ZETA, _I_X = (float(np.sum(MASS * v)) for v in (ETA**2, ZETA**2, ETA * ZETA))
ALPHA = 0.5 * math.atan2(2 * _I_X, _I_ETA - _I_ZETA)
EDGE = _I_ETA * math.cos(ALPHA) ** 2 + _I_ZETA * math.sin(ALPHA) ** 2 + _I_X * math.sin(2 * ALPHA)
FLAP = _I_ETA * math.sin(ALPHA) ** 2 + _I_ZETA * math.cos(ALPHA) ** 2 - _I_X * math.sin(2 * ALPHA)


class Jet:
    """f, ∇f, ∇²f at the origin of the coordinates (second-order forward differentiation),
    vectorised over the particles: value (p,), gradient (p, n), Hessian (p, n, n)."""

    def __init__(self, value, gradient, hessian):
        self.v, self.g, self.h = np.asarray(value, float), np.asarray(gradient, float), np.asarray(hessian, float)

    @staticmethod
    def variable(i: int, n: int, particles: int) -> Jet:
        g = np.zeros((particles, n))
        g[:, i] = 1.0
        return Jet(np.zeros(particles), g, np.zeros((particles, n, n)))

    @staticmethod
    def constant(value, n: int) -> Jet:
        value = np.asarray(value, float)
        return Jet(value, np.zeros(value.shape + (n,)), np.zeros(value.shape + (n, n)))

    def _lift(self, other) -> Jet:
        return other if isinstance(other, Jet) else Jet.constant(np.broadcast_to(other, self.v.shape), self.g.shape[-1])

    def __add__(self, other):
        o = self._lift(other)
        return Jet(self.v + o.v, self.g + o.g, self.h + o.h)

    __radd__ = __add__

    def __neg__(self):
        return Jet(-self.v, -self.g, -self.h)

    def __sub__(self, other):
        return self + (-self._lift(other))

    def __rsub__(self, other):
        return self._lift(other) - self

    def __mul__(self, other):
        if not isinstance(other, Jet):
            k = np.asarray(other, float)
            return Jet(self.v * k, self.g * k[..., None], self.h * k[..., None, None])
        o = other
        outer = self.g[..., :, None] * o.g[..., None, :]
        hessian = self.v[..., None, None] * o.h + o.v[..., None, None] * self.h + outer + np.swapaxes(outer, -1, -2)
        return Jet(self.v * o.v, self.v[..., None] * o.g + o.v[..., None] * self.g, hessian)

    __rmul__ = __mul__

    def _apply(self, f: np.ndarray, df: np.ndarray, d2f: np.ndarray) -> Jet:
        """f(self) from f, f', f'' at the value: the chain rule to second order."""
        gg = self.g[..., :, None] * self.g[..., None, :]
        return Jet(f, df[..., None] * self.g, df[..., None, None] * self.h + d2f[..., None, None] * gg)

    def cos(self) -> Jet:
        return self._apply(np.cos(self.v), -np.sin(self.v), -np.cos(self.v))

    def sin(self) -> Jet:
        return self._apply(np.sin(self.v), np.cos(self.v), -np.sin(self.v))


def section_beam(theta: str, *, speed: float, hub: float, precone: float, axial: bool = True) -> Beam:
    coupled = CoupledSection.of(
        torsion=0.4, axial=3e4 if axial else None, flap_inertia=FLAP, edge_inertia=EDGE, cg_offset=E_G,
        inertial_twist=f"{theta} + {ALPHA!r}",
    )  # fmt: skip
    beam = Beam.principal(B1=1.0, B2=7.0, twist=theta, M=TOTAL).with_coupling(coupled)
    return beam.rotating(speed, hub_radius=hub, precone=precone)


def particles(theta: float, xi: float, hub: float, precone: float):
    """The radial distance ρ and the lag coordinate y of the point masses as jets in q = (U, V,
    W, V', W', Φ), and the first-order gradient of ρ's slope part (for the left-out class)."""
    n, p = len(FIELDS), ETA.size
    u, v, w, dv, dw, phi = (Jet.variable(i, n, p) for i in range(n))
    c, s = math.cos(theta), math.sin(theta)
    y0, z0 = ETA * c - ZETA * s, ETA * s + ZETA * c
    y = phi.cos() * y0 - phi.sin() * z0  # twisted by Φ about the elastic axis
    z = phi.sin() * y0 + phi.cos() * z0
    x_b = u - dv * y - dw * z + xi  # the slopes turn the section: −V' y − W' z along the axis
    y_b, z_b = v + y, w + z
    cb, sb = math.cos(precone), math.sin(precone)
    rho = x_b * cb - z_b * sb + hub
    return rho, y_b


def exact_and_left_out(theta: float, xi: float, speed: float, hub: float, precone: float):
    """The Hessian of −½η² Σ m (ρ² + y²) at q = 0, and its left-out part: of the products of
    first-order motions, −η² Σ m ∇ρ ∇ρᵀ, those with a slope component of ∇ρ (−cβ (y₀, z₀))."""
    rho, y_b = particles(theta, xi, hub, precone)
    energy = (rho * rho + y_b * y_b) * (-0.5 * speed**2 * MASS)
    exact = energy.h.sum(axis=0)
    g = rho.g
    rest = g.copy()
    rest[:, SLOPES] = 0.0
    products = np.einsum("p,pi,pj->ij", MASS, g, g) - np.einsum("p,pi,pj->ij", MASS, rest, rest)
    return exact, -(speed**2) * products, -(speed**2) * float(np.sum(MASS * rho.v)) * math.cos(precone)


def quadratic_form(terms) -> np.ndarray:
    S = np.zeros((len(FIELDS), len(FIELDS)))
    for coefficient, a, b in terms:
        if a in FIELDS and b in FIELDS:
            S[FIELDS.index(a), FIELDS.index(b)] += np.atleast_1d(coefficient)[0]
    return S


CASES = [  # θ(ξ) law, ξ, η, δ, βp
    ("0.37 + 0.6*xi", 0.4, 3.1, 0.12, 0.15),
    ("-1.1 + 0.3*xi", 0.7, 1.7, 0.05, -0.3),
    ("0.9", 0.25, 2.3, 0.0, 0.6),
    ("2.2 - xi", 0.55, 4.0, 0.3, 1.2),
]


@pytest.mark.parametrize("theta, xi, speed, hub, precone", CASES)
def test_the_coned_centrifugal_terms_are_the_point_masses_potential_less_the_rotary_inertia(
    theta, xi, speed, hub, precone
):
    """Every entry of the operator's quadratic form on (U, V, W, V', W', Φ), tension aside,
    equals the exact potential's less the documented left-out class, to rounding."""
    beam = section_beam(theta, speed=speed, hub=hub, precone=precone)
    th = float(beam.twist(np.array([xi]))[0])
    exact, left_out, _ = exact_and_left_out(th, xi, speed, hub, precone)
    c = BeamOperator.of(beam).at(np.array([xi]))
    model = quadratic_form(stiffness_terms(c))
    model[3, 3] -= c.T[0]  # the tension T (V'² + W'²): the foreshortening, checked below
    model[4, 4] -= c.T[0]
    scale = np.max(np.abs(exact))
    np.testing.assert_allclose(model, exact - left_out, rtol=0, atol=2e-13 * scale)
    # the coned terms are there to be checked, the left-out ones are real
    for i, j in [(0, 2), (0, 5), (2, 5), (3, 5), (4, 5)]:  # UW, UΦ, WΦ, V'Φ, W'Φ
        assert abs(model[i, j]) > 1e-7 * scale
    assert np.max(np.abs(left_out)) > 1e-5 * scale
    assert np.all(left_out[np.ix_([1, 2, 5], [1, 2, 5])] == 0)  # every left-out product has a slope in it


def test_at_zero_precone_the_left_out_class_is_the_unconed_inventory():
    """At βp = 0 the rule leaves out exactly what tests/model/test_coupling.py lists: U·V', U·W'
    and the slopes' own squares (here with a product of inertia, V'W' too)."""
    exact, left_out, _ = exact_and_left_out(0.37, 0.4, 3.1, 0.12, 0.0)
    nonzero = {(i, j) for i in range(6) for j in range(i, 6) if left_out[i, j] != 0}
    assert nonzero == {(0, 3), (0, 4), (3, 3), (3, 4), (4, 4)}
    beam = section_beam("0.37", speed=3.1, hub=0.12, precone=0.0)
    c = BeamOperator.of(beam).at(np.array([0.4]))
    model = quadratic_form(stiffness_terms(c))
    model[3, 3] -= c.T[0]
    model[4, 4] -= c.T[0]
    np.testing.assert_allclose(model, exact - left_out, rtol=0, atol=2e-13 * np.max(np.abs(exact)))


@pytest.mark.parametrize("theta, _, speed, hub, precone", CASES)
def test_the_tension_is_the_particles_pull_along_the_coned_axis(theta, _, speed, hub, precone):
    """T(ξ) = −∫ξ¹ ∂P/∂U: the foreshortening moves every particle along the axis, so the
    tension is the particles' pull η² Σ m ρ cos βp, ρ = δ + ξ cos βp − z₀ sin βp (the offset
    centre of mass counts, z₀ = e_g sin θ for it)."""
    beam = section_beam(theta, speed=speed, hub=hub, precone=precone)
    stations = np.array([0.0, 0.3, 0.8])
    t, w = np.polynomial.legendre.leggauss(40)
    for x0 in stations:
        s = x0 + (1 - x0) * (t + 1) / 2
        pull = [-exact_and_left_out(float(beam.twist(np.array([si]))[0]), si, speed, hub, precone)[2] for si in s]
        expected = (1 - x0) / 2 * float(np.dot(w, pull))
        got = float(BeamOperator.of(beam).at(np.array([x0])).T[0])
        assert abs(got - expected) <= 1e-13 * abs(expected), (x0, got, expected)


def test_a_uniform_coned_offset_blade_has_the_closed_form_tension():
    """Uniform M, e_g and θ: T = η² cβ [M (δ (1 − ξ) + cβ (1 − ξ²)/2) − sβ M e_g sin θ (1 − ξ)]."""
    eta, delta, beta, e_g, theta, mass = 2.5, 0.1, 0.2, 0.03, 0.8, 1.3
    section = CoupledSection.of(torsion=0.3, flap_inertia=1e-4, edge_inertia=2e-3, cg_offset=e_g)
    beam = Beam.principal(B1=1.0, B2=10.0, twist=theta, M=mass).with_coupling(section)
    beam = beam.rotating(eta, hub_radius=delta, precone=beta)
    x = np.linspace(0.0, 1.0, 11)
    cb, sb = math.cos(beta), math.sin(beta)
    closed = eta**2 * cb * mass * (delta * (1 - x) + cb * (1 - x**2) / 2 - sb * e_g * math.sin(theta) * (1 - x))
    np.testing.assert_allclose(BeamOperator.of(beam).at(x).T, closed, rtol=1e-14, atol=1e-14)


def test_a_coned_blade_without_offsets_twists_with_the_coned_propeller_moment():
    """The closed form of a uniform shaft, clamped–free: with θ = θᵢ = 0 and I_f = 0 (a section
    whose inertia lies along the chord) the coned terms leave torsion alone, and
    ω_n² = [G ((2n − 1)π/2)² + η² cos²βp (I_e − I_f) cos 2θᵢ] / J (docs/theory_coupled.md, 3.1)."""
    G, inertia, eta, beta = 0.02, 4e-3, 3.0, 0.35
    section = CoupledSection.of(torsion=G, flap_inertia=0.0, edge_inertia=inertia, axial=5e3)
    beam = Beam.principal(B1=1.0, B2=20.0).with_coupling(section).rotating(eta, hub_radius=0.1, precone=beta)
    ends = Ends.from_restraints(left="clamped", right="free")
    n = np.arange(1, 4)
    closed = np.sqrt((G * ((2 * n - 1) * math.pi / 2) ** 2 + eta**2 * math.cos(beta) ** 2 * inertia) / inertia)
    for method in ("galerkin", "transfer"):
        found = natural_frequencies(beam, ends, 7, method=method).frequencies
        for target in closed:
            assert np.min(np.abs(found - target)) <= 1e-9 * target, (method, target, found)


def coned_blade(seed: int) -> tuple[Beam, Ends]:
    """A twisted, tapered, offset, coned rotating blade (tests/solvers/test_coupled_two_methods.py)."""
    rng = np.random.default_rng(seed)
    taper = rng.uniform(0.2, 0.6)
    b2 = 10 ** rng.uniform(0.5, 2.0)
    beam = Beam.principal(
        B1=f"1 - {taper:.4f}*xi", B2=f"{b2:.4f}*(1 - {taper:.4f}*xi)", twist=f"{rng.uniform(-1.5, 1.5):.4f}*xi",
        M=f"1 - {0.5 * taper:.4f}*xi",
    )  # fmt: skip
    section = CoupledSection.of(
        torsion=f"{10 ** rng.uniform(-2, 0):.6g}*(1 - {taper:.4f}*xi)", axial=f"{10 ** rng.uniform(3, 5):.6g}",
        flap_inertia=f"{rng.uniform(1e-4, 5e-4):.6g}", edge_inertia=f"{rng.uniform(1e-3, 4e-3):.6g}",
        cg_offset=f"{rng.uniform(0.01, 0.04) * rng.choice([-1, 1]):.5f}*(1 - xi/2)",
        tension_offset=f"{rng.uniform(-0.02, 0.02):.5f}", inertial_twist=f"{rng.uniform(-1.5, 1.5):.4f}*xi",
    )  # fmt: skip
    precone = float(rng.uniform(0.05, 0.4) * rng.choice([-1, 1]))
    speed, hub = rng.uniform(1.0, 4.0), rng.uniform(0.0, 0.2)
    beam = beam.with_coupling(section).rotating(speed, hub_radius=hub, precone=precone)
    beta = [math.inf] * 4 + [0.0] * 4
    if rng.uniform() < 0.5:
        beta[0], beta[2] = 10 ** rng.uniform(0, 6), 10 ** rng.uniform(0, 6)
    return beam, Ends(beta=tuple(beta), torsion=(10 ** rng.uniform(2, 8) if rng.uniform() < 0.5 else math.inf, 0.0))


@pytest.mark.parametrize("seed", [2, 5, 7])
def test_galerkin_and_transfer_agree_on_coned_offset_blades(seed):
    beam, ends = coned_blade(seed)
    galerkin = natural_frequencies(beam, ends, 6)
    transfer = natural_frequencies(beam, ends, 6, method="transfer")
    difference = np.abs(galerkin.frequencies - transfer.frequencies)
    assert np.all(difference <= 1e-9 * galerkin.frequencies), (seed, difference / galerkin.frequencies)
    # the coned offset terms move the frequencies (they are not lost on the way to either solver)
    unconed = natural_frequencies(beam.rotating(beam.rotation.speed, hub_radius=beam.rotation.hub_radius), ends, 6)
    assert np.max(np.abs(unconed.frequencies - galerkin.frequencies) / galerkin.frequencies) > 1e-6


def test_the_state_matrix_is_the_euler_lagrange_equation_of_the_coned_energy():
    """The rows of the new terms: each value–value or value–slope term 2·k·a·b of 2U enters the
    equations of a and b with the signs of the existing ones (hv, gw): the strong form's A0
    restricted to the (force', value) pairs is the energy's Hessian in the values."""
    beam = section_beam("0.37 + 0.6*xi", speed=3.1, hub=0.12, precone=0.3)
    c = BeamOperator.of(beam).at(np.array([0.45]))
    A0 = coupled_state_matrix(c)[0][0]
    k = c.coupled
    # 2U ⊃ 2 hw W Φ + 2 hu U Φ + 2 kuw U W: Sw' = −∂/∂W, Tφ' = +∂/∂Φ, N' = +∂/∂U (the existing signs)
    assert A0[3, 8] == -k.twist_flap[0] and A0[9, 0] == k.twist_flap[0]
    assert A0[3, 10] == -k.axial_flap[0] and A0[11, 0] == k.axial_flap[0]
    assert A0[9, 10] == k.twist_axial[0] and A0[11, 8] == k.twist_axial[0]
    gw = k.spin_cg[0] * k.radius[0] * k.c[0] + k.inertia_slope_W[0]
    gv = -k.spin_cg[0] * k.radius[0] * k.s[0] + k.inertia_slope_V[0]
    assert A0[2, 8] == A0[9, 1] == gw and A0[6, 8] == A0[9, 5] == gv


@pytest.mark.parametrize("speed, hub", [(0.0, 0.0), (2.7, 0.0), (2.7, 0.13)])
def test_at_zero_precone_the_coefficients_are_the_unconed_ones_bit_for_bit(speed, hub):
    """βp = 0: the coned coefficients are exactly zero and the others are the unconed formulas
    (the lever δ + ξ, the propeller η² (I_e − I_f) cos 2θᵢ), to the bit."""
    section = CoupledSection.of(
        torsion="0.3*(1-0.2*xi)", axial="2e4", flap_inertia="2e-4", edge_inertia="3e-3*(1-0.3*xi)",
        cg_offset="0.02*(1 - xi/2)", tension_offset="0.01", inertial_twist="0.3-0.5*xi",
    )  # fmt: skip
    beam = Beam.principal(B1="1-0.3*xi", B2="30*(1-0.3*xi)", twist="0.4-0.9*xi", M="1-0.2*xi").with_coupling(section)
    beam = beam.rotating(speed, hub_radius=hub) if speed else beam
    x = np.linspace(0.0, 1.0, 23)
    op = BeamOperator.of(beam)
    c = op.at(x)
    k = c.coupled
    for name in ("twist_axial", "twist_flap", "axial_flap", "inertia_slope_V", "inertia_slope_W"):
        assert np.all(getattr(k, name) == 0), name
    assert np.array_equal(k.radius, hub + x)
    eta2 = speed**2
    theta_i = section.inertial_twist(x)
    difference = section.edge_inertia(x) - section.flap_inertia(x)
    assert np.array_equal(k.propeller, eta2 * 1.0 * difference * np.cos(2 * theta_i))
    assert np.array_equal(c.T, op.centrifugal_tension(x))
    names = [(a, b) for _, a, b in stiffness_terms(c)]
    assert ("U", "W") not in names and ("W", "P") not in names and ("U", "P") not in names


def test_bmodes_energy_is_unchanged_and_still_refuses_a_coned_offset_blade():
    """--bmodes-compat (CoupledSection.bmodes): BModes has no precone in its stiffness; a coned
    BModes section without offsets keeps its coefficients (no coned terms), with one it is refused."""
    plain = CoupledSection.of(torsion=0.4, axial=2e4, flap_inertia=1e-4, edge_inertia=3e-4, bmodes=True)
    beam = Beam.principal(B1=1.0, B2=4.0, twist=0.3).with_coupling(plain).rotating(2.0, hub_radius=0.1, precone=0.05)
    k = BeamOperator.of(beam).at(np.linspace(0, 1, 5)).coupled
    for name in ("twist_axial", "twist_flap", "axial_flap", "inertia_slope_V", "inertia_slope_W"):
        assert np.all(getattr(k, name) == 0), name
    np.testing.assert_array_equal(k.radius, 0.1 + np.linspace(0, 1, 5))
    offset = CoupledSection.of(torsion=0.4, flap_inertia=1e-4, edge_inertia=3e-4, cg_offset=0.01, bmodes=True)
    with pytest.raises(InvalidInputError, match="precone"):
        Beam.principal(B1=1.0, B2=4.0).with_coupling(offset).rotating(2.0, precone=0.05)
