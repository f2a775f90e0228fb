import math

import numpy as np
import pytest

from pretwist import Beam, Ends, InvalidInputError, Law, Plane, Restraint, as_law


def test_principal_rotation_matches_paper_convention():
    beam = Beam.principal(B1="1 - 0.1*xi", B2="100*(1 - 0.1*xi)**3", twist="pi*xi", M=2.0)
    x = np.linspace(0, 1, 11)
    s = beam.section(x)
    b1, b2, th = 1 - 0.1 * x, 100 * (1 - 0.1 * x) ** 3, np.pi * x
    np.testing.assert_allclose(s.Byy, b1 * np.cos(th) ** 2 + b2 * np.sin(th) ** 2, rtol=1e-15)
    np.testing.assert_allclose(s.Bzz, b2 * np.cos(th) ** 2 + b1 * np.sin(th) ** 2, rtol=1e-15)
    # Fig. 2 caption: Byz = [50(1-0.1xi)^3 - 0.5(1-0.1xi)] sin 2 theta
    np.testing.assert_allclose(
        s.Byz, (50 * (1 - 0.1 * x) ** 3 - 0.5 * (1 - 0.1 * x)) * np.sin(2 * th), rtol=1e-12, atol=1e-12
    )
    np.testing.assert_allclose(s.M, 2.0)
    # the determinant is invariant under rotation: D = B1 B2
    np.testing.assert_allclose(s.determinant, b1 * b2, rtol=1e-12)


def test_law_forms_agree():
    x = np.linspace(0, 1, 5)
    expr = as_law("1 + xi")
    table = as_law({"xi": [0, 1], "value": [1, 2]})
    pairs = as_law([(0, 1), (1, 2)])
    func = as_law(lambda q: 1 + q)
    for law in (expr, table, pairs, func):
        np.testing.assert_allclose(law(x), 1 + x, rtol=1e-15)
    assert as_law(2.5)(x).tolist() == [2.5] * 5


def test_table_is_pchip_without_overshoot():
    law = Law.table([0, 0.2, 0.5, 1.0], [1.0, 1.0, 5.0, 5.0])
    x = np.linspace(0, 1, 1001)
    v = law(x)
    assert v.min() >= 1.0 - 1e-15 and v.max() <= 5.0 + 1e-15  # monotone data stays in range
    np.testing.assert_allclose(law(np.array([0.2, 0.5])), [1.0, 5.0])
    assert law.breakpoints == (0.2, 0.5)


@pytest.mark.parametrize(
    "kwargs, field, where",
    [
        ({"Byy": 1, "Bzz": 1, "M": "1 - 2*xi"}, "beam.M", "xi in [0.5, 1]"),
        ({"Byy": "xi - 0.25", "Bzz": 1, "M": 1}, "beam.Byy", "xi in [0, 0.25]"),
        ({"Byy": 1, "Bzz": "-1", "M": 1}, "beam.Bzz", "xi in [0, 1]"),
        ({"Byy": 1, "Bzz": 1, "Byz": "2*xi", "M": 1}, "beam.Byz", "xi in [0.5, 1]"),
        ({"Byy": "1/(xi - 0.5)**2", "Bzz": 1, "M": 1}, "beam.Byy", "xi = 0.5"),
        ({"Byy": "sqrt(xi - 0.3)", "Bzz": 1, "M": 1}, "beam.Byy", "xi in [0, 0.2995]"),
    ],
)
def test_fixed_frame_validation_names_field_and_station(kwargs, field, where):
    with pytest.raises(InvalidInputError) as info:
        Beam.fixed_frame(**kwargs)
    assert info.value.field == field
    assert where in str(info.value)


def test_principal_validation():
    with pytest.raises(InvalidInputError, match="beam.B2"):
        Beam.principal(B1=1, B2="1 - 1.5*xi", twist=0)
    with pytest.raises(InvalidInputError, match="beam.twist"):
        Beam.principal(B1=1, B2=2, twist="log(xi - 2)")


def test_table_validation():
    with pytest.raises(InvalidInputError, match="increase strictly"):
        Law.table([0, 0.5, 0.5, 1], [1, 2, 3, 4], field_name="beam.B1")
    with pytest.raises(InvalidInputError, match="from xi = 0 to xi = 1"):
        Law.table([0, 0.5], [1, 2], field_name="beam.B1")
    with pytest.raises(InvalidInputError, match="finite"):
        Law.table([0, 1], [1, float("nan")], field_name="beam.B1")


def test_mixed_rigidities_rejected():
    with pytest.raises(InvalidInputError, match="not both"):
        Beam(Byy=as_law(1), Bzz=as_law(1), Byz=as_law(0), B1=as_law(1), M=as_law(1))


def test_with_twist_makes_a_new_value():
    beam = Beam.principal(B1=1, B2=4, twist=0)
    twisted = beam.with_twist("pi*xi")
    assert beam.section(np.array([0.5])).Byz[0] == 0
    assert twisted.section(np.array([0.25])).Byz[0] == pytest.approx(1.5)
    with pytest.raises(AttributeError):
        beam.M = as_law(2)  # type: ignore[misc]


def test_end_presets_and_gammas():
    ends = Ends.from_restraints(left="clamped", right="hinged", right_y="sliding")
    assert ends.beta == (math.inf, math.inf, math.inf, math.inf, 0.0, math.inf, math.inf, 0.0)
    np.testing.assert_array_equal(ends.gamma1, [1, 1, 1, 1, 0, 1, 1, 0])
    np.testing.assert_array_equal(ends.gamma2, [0, 0, 0, 0, 1, 0, 0, 1])
    springy = ends.with_spring(5, 3.0)
    assert springy.gamma1[4] == pytest.approx(0.75) and springy.gamma2[4] == pytest.approx(0.25)
    assert ends.with_restraint("left", Restraint.FREE, plane=Plane.Y).beta[2:4] == (0.0, 0.0)
    assert Ends.from_restraints(left="pinned", right="guided").beta == (
        0,
        math.inf,
        0,
        math.inf,
        math.inf,
        0,
        math.inf,
        0,
    )


@pytest.mark.parametrize("beta", [[1] * 7, [1] * 7 + [-1], [1] * 7 + [float("nan")], [1] * 7 + ["x"]])
def test_bad_betas(beta):
    with pytest.raises(InvalidInputError, match="ends.beta"):
        Ends(beta=tuple(beta))


def test_bad_restraint_name():
    with pytest.raises(InvalidInputError, match="ends.left"):
        Ends.from_restraints(left="welded", right="free")


@pytest.mark.parametrize(
    "left, right, counts",
    [
        ("free", "free", (2, 2)),
        ("hinged", "free", (1, 1)),
        ("sliding", "free", (1, 1)),
        ("clamped", "free", (0, 0)),
        ("hinged", "hinged", (0, 0)),
        ("sliding", "sliding", (1, 1)),
    ],
)
def test_rigid_body_motions(left, right, counts):
    motions = Ends.from_restraints(left=left, right=right).rigid_body_motions()
    assert (motions[Plane.Z].shape[0], motions[Plane.Y].shape[0]) == counts
