"""The Python API in SI: a Beam that carries its Scaling takes rpm, metres, degrees, kg and
kg m² (Beam.rotating, Beam.with_end_mass) and its modes give Hz; the dimensionless API is
unchanged and stays the default."""

from __future__ import annotations

import math
import pickle
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from scipy.optimize import brentq

from pretwist import Ends, natural_frequencies
from pretwist.errors import InvalidInputError
from pretwist.model.beam import Beam
from pretwist.model.rotation import EndMass, Rotation
from pretwist.solvers.frequencies import Modes, error_estimate_hz, frequencies_hz
from pretwist.units import Scaling, require_scaling

L, EI, MASS = 33.0, 4.2e9, 310.0  # m, N m², kg/m
SCALING = Scaling(length=L, rigidity=EI, mass=MASS)
CANTILEVER = Ends.from_restraints(left="clamped", right="free")
BETA_L = (1.875104068711961, 4.694091132974175)  # cantilever roots of 1 + cos cosh = 0
EDGE_RATIO = 3.7  # EI2 / EI1


def _hz(beta_l: float, rigidity: float = EI) -> float:
    """A uniform cantilever's frequency in Hz: (βL)² / (2π) · √(EI / (m L⁴))."""
    return beta_l**2 / (2 * math.pi) * math.sqrt(rigidity / (MASS * L**4))


def _blade() -> Beam:
    """A tapered, twisted blade (non-unit everything), carrying the SI scaling."""
    return Beam.principal(
        B1="(1 - 0.4*xi)**3", B2="6.2*(1 - 0.4*xi)**3", twist="0.9*(1 - xi)", M="1 - 0.35*xi"
    ).with_scaling(SCALING)


# --- (a) Hz of a uniform cantilever in SI ------------------------------------------------------


def test_a_uniform_cantilever_in_si_gives_the_closed_form_in_hz() -> None:
    beam = Beam.principal(B1=1.0, B2=EDGE_RATIO).with_scaling(SCALING)
    modes = natural_frequencies(beam, CANTILEVER, 3)
    expected = [_hz(BETA_L[0]), _hz(BETA_L[0], EDGE_RATIO * EI), _hz(BETA_L[1])]  # flap 1, edge 1, flap 2
    np.testing.assert_allclose(frequencies_hz(modes), expected, rtol=1e-10, atol=0)
    assert modes.beam.scaling == SCALING
    np.testing.assert_array_equal(frequencies_hz(modes), SCALING.hertz(modes.frequencies))
    np.testing.assert_array_equal(error_estimate_hz(modes), modes.error_estimate / (2 * math.pi * SCALING.time))
    assert np.all(error_estimate_hz(modes) < 1e-10 * frequencies_hz(modes))


def test_a_the_scaling_does_not_change_the_numerics() -> None:
    bare = Beam.principal(B1="1 - 0.3*xi", B2="5*(1 - 0.3*xi)", twist="pi/3*xi", M="1 - 0.2*xi")
    scaled = bare.with_scaling(SCALING)
    for method in ("galerkin", "transfer"):
        a = natural_frequencies(bare, CANTILEVER, 4, method=method)
        b = natural_frequencies(scaled, CANTILEVER, 4, method=method)
        np.testing.assert_array_equal(a.frequencies, b.frequencies)
        np.testing.assert_array_equal(a.error_estimate, b.error_estimate)
        np.testing.assert_array_equal(a.shapes([0.3, 1.0]).W, b.shapes([0.3, 1.0]).W)
        assert b.beam.scaling == SCALING and a.beam.scaling is None
        np.testing.assert_allclose(frequencies_hz(b), _hz(1.0) * b.frequencies, rtol=1e-14)


@pytest.mark.skipif(not hasattr(Modes, "frequencies_hz"), reason="Modes.frequencies_hz lands with _modal.py")
def test_a_modes_attributes_in_hz() -> None:
    modes: Any = natural_frequencies(Beam.uniform().with_scaling(SCALING), CANTILEVER, 1)
    np.testing.assert_allclose(modes.frequencies_hz, [_hz(BETA_L[0])], rtol=1e-10)
    np.testing.assert_array_equal(modes.error_estimate_hz, error_estimate_hz(modes))
    assert modes.scaling == SCALING
    dimensionless: Any = natural_frequencies(Beam.uniform(), CANTILEVER, 1)
    with pytest.raises(InvalidInputError, match="frequencies_hz"):
        dimensionless.frequencies_hz  # noqa: B018


# --- (b) rotating in rpm, metres and degrees ------------------------------------------------------


def test_b_rotating_in_si_equals_the_dimensionless_call_by_hand() -> None:
    beam = _blade()
    eta = 12.1 * 2 * math.pi / 60 * SCALING.time
    si = beam.rotating(rpm=12.1, hub_radius_m=1.5, precone_deg=-2.5)
    by_hand = beam.rotating(eta, hub_radius=1.5 / 33, precone=math.radians(-2.5))
    assert si.rotation is not None and by_hand.rotation is not None
    for name in ("speed", "hub_radius", "precone"):
        assert getattr(si.rotation, name) == pytest.approx(getattr(by_hand.rotation, name), rel=1e-15, abs=0)
    assert si.scaling == SCALING and si.is_rotating
    a = natural_frequencies(si, CANTILEVER, 5)
    b = natural_frequencies(by_hand, CANTILEVER, 5)
    np.testing.assert_allclose(a.frequencies, b.frequencies, rtol=1e-14, atol=0)
    np.testing.assert_allclose(frequencies_hz(a), frequencies_hz(b), rtol=1e-14, atol=0)
    at_rest = natural_frequencies(beam, CANTILEVER, 5)
    assert frequencies_hz(a)[0] > frequencies_hz(at_rest)[0]  # centrifugal stiffening of the flap mode


def test_b_the_conversions_of_the_scaling() -> None:
    assert SCALING.eta(12.1) == 12.1 * 2 * math.pi / 60 * math.sqrt(MASS * L**4 / EI)
    assert SCALING.hub_radius(1.5) == 1.5 / 33
    assert SCALING.end_mass(850.0) == 850.0 / (MASS * L)
    assert SCALING.end_inertia(2.4e4) == 2.4e4 / (MASS * L**3)
    assert SCALING.eta(0.0) == 0.0
    assert require_scaling(SCALING, "rotation.rpm", 1.0) is SCALING


def test_b_mixed_spellings_of_different_quantities_and_degrees_on_a_dimensionless_beam() -> None:
    beam = _blade()
    eta = SCALING.eta(9.0)
    assert beam.rotating(rpm=9.0, hub_radius=0.05).rotation == Rotation(speed=eta, hub_radius=0.05)
    assert beam.rotating(0.8, hub_radius_m=2.0).rotation == Rotation(speed=0.8, hub_radius=2.0 / 33)
    cone = Beam.uniform().rotating(3.0, precone_deg=4.0).rotation  # an angle needs no scaling
    assert cone == Rotation(speed=3.0, precone=math.radians(4.0))
    assert beam.rotating(rpm=0).rotation == Rotation(speed=0.0) and not beam.rotating(rpm=0).is_rotating
    assert beam.rotating(rpm=np.float64(9.0)).rotation == Rotation(speed=eta)


def test_b_the_dimensionless_calls_are_unchanged() -> None:
    beam = Beam.uniform()
    assert beam.scaling is None
    assert beam.rotating(2.0).rotation == Rotation(speed=2.0, hub_radius=0.0, precone=0.0)
    assert beam.rotating(speed=2.0, hub_radius=0.1, precone=-0.2).rotation == Rotation(
        speed=2.0, hub_radius=0.1, precone=-0.2
    )
    assert beam.with_end_mass(1.0, 0.2, inertia=0.01).end_masses == (
        EndMass(at=1.0, mass=0.2, inertia_W=0.01, inertia_V=0.01),
    )
    assert beam.with_end_mass(1.0, 0.2, inertia=0.01, inertia_W=0.03).end_masses == (
        EndMass(at=1.0, mass=0.2, inertia_W=0.03, inertia_V=0.01),
    )
    assert beam.with_end_mass(0, inertia_V=0.05).end_masses == (EndMass(at=0, inertia_V=0.05),)
    with pytest.raises(InvalidInputError, match=r"rotation\.speed"):
        beam.rotating(-1.0)  # Rotation's own check, as before
    with pytest.raises(InvalidInputError, match=r"ends\.mass\.at"):
        beam.with_end_mass(0.5, 0.1)


# --- (c) end masses in kg and kg m² -----------------------------------------------------------------


def test_c_end_mass_in_si_equals_the_dimensionless_call_by_hand() -> None:
    beam = _blade()
    kg, J, J_edge = 850.0, 2.4e4, 3.1e4
    si = beam.with_end_mass(at="tip", mass_kg=kg, inertia_kg_m2=J, inertia_V_kg_m2=J_edge)
    mu, j, j_edge = kg / (MASS * L), J / (MASS * L**3), J_edge / (MASS * L**3)
    by_hand = beam.with_end_mass(1.0, mu, inertia=j, inertia_V=j_edge)
    assert si.end_masses == by_hand.end_masses == (EndMass(at=1.0, mass=mu, inertia_W=j, inertia_V=j_edge),)
    assert si == by_hand and hash(si) == hash(by_hand)
    a = natural_frequencies(si.rotating(rpm=12.1), CANTILEVER, 4)
    b = natural_frequencies(by_hand.rotating(SCALING.eta(12.1)), CANTILEVER, 4)
    np.testing.assert_allclose(a.frequencies, b.frequencies, rtol=1e-14, atol=0)
    assert beam.with_end_mass("root", mass_kg=kg).end_masses == (EndMass(at=0.0, mass=mu),)
    assert beam.with_end_mass("tip", mu).end_masses == beam.with_end_mass(1, mu).end_masses  # names, any units


def test_c_a_tip_mass_in_kg_gives_the_closed_form_in_hz() -> None:
    """The uniform cantilever with a tip mass m_t: 1 + cos λ cosh λ + α λ (cos λ sinh λ − sin λ cosh λ) = 0
    with α = m_t / (m L), f = λ² / (2π) √(EI / (m L⁴)): it checks μ = m / (m_ref L) physically."""
    tip = 0.37 * MASS * L  # kg
    alpha = tip / (MASS * L)

    def equation(lam: float) -> float:
        c, s, ch, sh = math.cos(lam), math.sin(lam), math.cosh(lam), math.sinh(lam)
        return 1 + c * ch + alpha * lam * (c * sh - s * ch)

    roots = [brentq(equation, a, b, xtol=1e-15, rtol=1e-15) for a, b in ((0.5, 2.0), (3.0, 5.0))]
    beam = Beam.fixed_frame(Byy=1.0, Bzz=2.9).with_scaling(SCALING).with_end_mass("tip", mass_kg=tip)
    modes = natural_frequencies(beam, CANTILEVER, 4)
    flap = [f for f, w in zip(frequencies_hz(modes), modes.shapes([1.0]).W[:, 0], strict=True) if abs(w) > 1e-6]
    np.testing.assert_allclose(flap[:2], [_hz(r) for r in roots], rtol=1e-9)


# --- (d) the refusals ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"speed": 1.0, "rpm": 12.1}, "rotation.rpm"),
        ({"speed": 1.0, "hub_radius": 0.05, "hub_radius_m": 1.5}, "rotation.hub_radius_m"),
        ({"speed": 1.0, "precone": 0.1, "precone_deg": 2.5}, "rotation.precone_deg"),
        ({"rpm": -3.0}, "rotation.rpm"),
        ({"rpm": True}, "rotation.rpm"),
        ({"rpm": math.nan}, "rotation.rpm"),
        ({"rpm": math.inf}, "rotation.rpm"),
        ({"rpm": "12"}, "rotation.rpm"),
        ({"rpm": 12.1, "hub_radius_m": -1.0}, "rotation.hub_radius_m"),
        ({"rpm": 12.1, "precone_deg": 91.0}, "rotation.precone_deg"),
        ({"rpm": 12.1, "precone_deg": -90.5}, "rotation.precone_deg"),
        ({}, "rotation.speed"),
        ({"hub_radius_m": 1.5}, "rotation.speed"),
    ],
)
def test_d_rotating_refuses(kwargs: dict[str, object], field: str) -> None:
    with pytest.raises(InvalidInputError) as caught:
        _blade().rotating(**kwargs)  # type: ignore[arg-type]
    assert caught.value.field == field
    given = kwargs.get(field.split(".")[1])
    if given is not None and not (isinstance(given, float) and math.isnan(given)):
        assert caught.value.value == given
    assert caught.value.allowed  # says what is allowed


def test_d_both_spellings_name_the_keyword_the_value_and_what_is_allowed() -> None:
    with pytest.raises(InvalidInputError, match=r"rotation\.rpm = 12\.1: .*speed .* or rpm, not both"):
        _blade().rotating(1.0, rpm=12.1)
    with pytest.raises(InvalidInputError, match=r"ends\.mass\.mass_kg = 850\.0: .*not both"):
        _blade().with_end_mass("tip", 0.1, mass_kg=850.0)
    with pytest.raises(InvalidInputError, match=r"ends\.mass\.inertia_W_kg_m2 = 10\.0: .*not both"):
        _blade().with_end_mass("tip", inertia_W=0.1, inertia_W_kg_m2=10.0)


@pytest.mark.parametrize(
    ("call", "field", "value"),
    [
        (lambda b: b.rotating(rpm=12.1), "rotation.rpm", 12.1),
        (lambda b: b.rotating(1.0, hub_radius_m=1.5), "rotation.hub_radius_m", 1.5),
        (lambda b: b.with_end_mass("tip", mass_kg=850.0), "ends.mass.mass_kg", 850.0),
        (lambda b: b.with_end_mass(1.0, inertia_kg_m2=2.4e4), "ends.mass.inertia_kg_m2", 2.4e4),
        (lambda b: b.with_end_mass(0.0, inertia_V_kg_m2=1.0), "ends.mass.inertia_V_kg_m2", 1.0),
    ],
)
def test_d_si_keywords_on_a_dimensionless_beam_are_refused(
    call: Callable[[Beam], Beam], field: str, value: float
) -> None:
    with pytest.raises(InvalidInputError, match="with_scaling") as caught:
        call(Beam.uniform())
    assert (caught.value.field, caught.value.value) == (field, value)


def test_d_end_mass_refusals() -> None:
    beam = _blade()
    with pytest.raises(InvalidInputError, match=r"ends\.mass\.at = 'middle': .*'root'.*'tip'"):
        beam.with_end_mass("middle", mass_kg=1.0)
    with pytest.raises(InvalidInputError, match=r"ends\.mass\.mass_kg = -1\.0: an end mass in kg"):
        beam.with_end_mass("tip", mass_kg=-1.0)
    with pytest.raises(InvalidInputError, match=r"ends\.mass\.inertia_kg_m2"):
        beam.with_end_mass("tip", inertia_kg_m2=math.inf)
    with pytest.raises(InvalidInputError, match=r"ends\.mass\.inertia_kg_m2 = 0\.2: .*also given: inertia = 0\.1"):
        beam.with_end_mass("tip", inertia_kg_m2=0.2, inertia=0.1)


def test_d_hz_of_a_dimensionless_beam_is_refused() -> None:
    modes = natural_frequencies(Beam.uniform(), CANTILEVER, 1)
    with pytest.raises(InvalidInputError, match=r"modes\.frequencies_hz = 'a dimensionless beam': .*with_scaling"):
        frequencies_hz(modes)
    with pytest.raises(InvalidInputError, match=r"modes\.error_estimate_hz"):
        error_estimate_hz(modes)


def test_d_with_scaling_takes_a_scaling_or_none() -> None:
    with pytest.raises(InvalidInputError, match=r"beam\.scaling"):
        Beam.uniform().with_scaling((33.0, 4.2e9, 310.0))  # type: ignore[arg-type]


# --- the scaling is part of the value ---------------------------------------------------------------


def test_the_scaling_travels_and_compares_by_data() -> None:
    beam = _blade()
    assert beam == _blade() and hash(beam) == hash(_blade())
    assert beam != beam.with_scaling(None) and beam.with_scaling(None).scaling is None
    assert beam != beam.with_scaling(Scaling(length=34.0, rigidity=EI, mass=MASS))
    assert beam.with_scaling(None).with_scaling(SCALING) == beam
    again = pickle.loads(pickle.dumps(beam.rotating(rpm=12.1).with_end_mass("tip", mass_kg=850.0)))
    assert again == beam.rotating(rpm=12.1).with_end_mass("tip", mass_kg=850.0) and again.scaling == SCALING
    for variant in (beam.with_twist("0.2*xi"), beam.with_mass(1.0), beam.with_foundation(2.0), beam.with_tension(1.0),
                    beam.rotating(rpm=5.0), beam.with_end_mass("tip", mass_kg=10.0)):  # fmt: skip
        assert variant.scaling == SCALING
    assert {beam, _blade(), beam.with_scaling(None)} == {beam, beam.with_scaling(None)}


def test_modes_of_another_scaling_are_not_a_start() -> None:
    beam = _blade()
    modes = natural_frequencies(beam.with_scaling(None), CANTILEVER, 2)
    with pytest.raises(InvalidInputError, match="start"):
        natural_frequencies(beam, CANTILEVER, 2, start=modes)
    assert natural_frequencies(beam, CANTILEVER, 1, start=natural_frequencies(beam, CANTILEVER, 2)).count == 1
