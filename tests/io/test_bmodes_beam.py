"""A BModes blade deck as a coupled pretwist beam (pretwist.io.bmodes.bmodes_beam): the dimensionless
laws at stations against hand arithmetic on the deck's printed rows, the scaling, the rotation, the
ends of each hub_conn, the tip mass, the BModes reading (compat) and the refusals."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from pretwist.errors import InvalidInputError
from pretwist.io.bmodes import bmodes_beam, bmodes_ends, read_bmodes

DATA = Path(__file__).resolve().parents[1] / "data" / "bmodes"
TEST01 = DATA / "certtest" / "Test01_nonunif_blade.bmi"
TEST02 = DATA / "certtest" / "Test02_blade_with_tip_mass.bmi"
TEST03 = DATA / "certtest" / "Test03_tower.bmi"
NREL5MW = DATA / "pybmodes" / "01_nrel5mw_land_blade.bmi"

# Test01: radius 35, hub_rad 1.75; blade_sec_props.dat's root row (line 6) and the row of line 8:
# 0.00000  11.100   11.100 1447.607  646.044   646.044  7681.46E+06  7681.46E+06  2655.23E+06  17152.7E+06 ...
# 0.05263  11.100   11.100  181.672   68.241    80.113  1020.62E+06  1092.28E+06   343.81E+06   2611.3E+06
#          0.032    -0.005    0.0
L01 = 35.0 - 1.75
EI01, M01 = 7681.46e6, 1447.607
ROW8 = {"xi": 0.05263, "tw": 11.1, "mass": 181.672, "flp_iner": 68.241, "edge_iner": 80.113, "flp": 1020.62e6,
        "edge": 1092.28e6, "tor": 343.81e6, "axial": 2611.3e6, "cg": 0.032, "sc": -0.005, "tc": 0.0}  # fmt: skip


def _copy(tmp_path: Path, bmi: Path, section: str = "blade_sec_props.dat") -> tuple[Path, Path]:
    shutil.copy(bmi, tmp_path / bmi.name)
    shutil.copy(bmi.parent / section, tmp_path / section)
    return tmp_path / bmi.name, tmp_path / section


def _set(path: Path, line: int, old: str, new: str) -> None:
    """Replace ``old`` by ``new`` on the 1-based line ``line`` of ``path``."""
    lines = path.read_text(encoding="utf-8").split("\n")
    assert old in lines[line - 1], (old, lines[line - 1])
    lines[line - 1] = lines[line - 1].replace(old, new, 1)
    path.write_text("\n".join(lines), encoding="utf-8")


def _at(law: object, xi: float) -> float:
    return float(law(np.array([xi]))[0])  # type: ignore[operator]


def test_test01_laws_at_a_station_by_hand() -> None:
    beam, _, scaling = bmodes_beam(read_bmodes(TEST01))
    r, x = ROW8, ROW8["xi"]
    assert (scaling.length, scaling.rigidity, scaling.mass) == (L01, EI01, M01)
    assert beam.scaling == scaling
    assert beam.B1 is not None and beam.B2 is not None and beam.twist is not None and beam.coupled is not None
    c = beam.coupled
    expected = {
        "B1": (beam.B1, r["flp"] / EI01),
        "B2": (beam.B2, r["edge"] / EI01),
        "M": (beam.M, r["mass"] / M01),
        "twist": (beam.twist, math.radians(11.1)),
        "G": (c.torsion, r["tor"] / EI01),
        "A": (c.axial, r["axial"] * L01**2 / EI01),
        "I_f": (c.flap_inertia, r["flp_iner"] / (M01 * L01**2)),
        "I_e": (c.edge_inertia, r["edge_iner"] / (M01 * L01**2)),
        "theta_i": (c.inertial_twist, math.radians(11.1)),
        # from the shear centre: (0.032 - (-0.005)) / L and (0 - (-0.005)) / L
        "e_g": (c.cg_offset, 0.037 / L01),
        "e_t": (c.tension_offset, 0.005 / L01),
    }
    for name, (law, value) in expected.items():
        assert _at(law, x) == pytest.approx(value, rel=1e-12), name
    # the root: every ratio 1 where it is over the root's value
    assert _at(beam.B1, 0.0) == 1.0 and _at(beam.M, 0.0) == 1.0
    assert _at(c.torsion, 0.0) == pytest.approx(2655.23e6 / EI01, rel=1e-12)
    # piecewise linear between the rows (BModes interpolates linearly): halfway between lines 8 and 9
    # (0.10526  ...  183.905 ... 771.88E+06 ... 0.086  -0.014  0.0)
    half = 0.5 * (0.05263 + 0.10526)
    assert _at(beam.M, half) == pytest.approx(0.5 * (181.672 + 183.905) / M01, rel=1e-12)
    assert _at(c.cg_offset, half) == pytest.approx(0.5 * (0.037 + 0.100) / L01, rel=1e-12)


def test_test01_rotation_scaling_and_cantilever() -> None:
    beam, ends, scaling = bmodes_beam(read_bmodes(TEST01))
    t_ref = math.sqrt(M01 * L01**4 / EI01)
    assert scaling.time == pytest.approx(t_ref, rel=1e-14)
    assert beam.rotation is not None
    assert beam.rotation.speed == pytest.approx(2 * math.pi * 60.0 / 60.0 * t_ref, rel=1e-14)  # 60 rpm x 1.0
    assert beam.rotation.hub_radius == pytest.approx(1.75 / L01, rel=1e-14)
    assert beam.rotation.precone == 0.0
    assert ends.beta == (math.inf,) * 4 + (0.0,) * 4
    assert ends.torsion == (math.inf, 0.0) and ends.axial == (math.inf, 0.0)
    assert beam.end_masses == ()  # Test01 has no tip mass


def test_test01_read_as_bmodes_reads_it() -> None:
    beam, ends, scaling = bmodes_beam(read_bmodes(TEST01), compat=True)
    assert beam.coupled is not None
    x = ROW8["xi"]
    assert _at(beam.coupled.cg_offset, x) == pytest.approx(0.032 / L01, rel=1e-12)  # from the reference line
    assert _at(beam.coupled.tension_offset, x) == pytest.approx(0.005 / L01, rel=1e-12)  # tc - sc, as labelled
    assert _at(beam.B1, x) == pytest.approx(1020.62e6 / EI01, rel=1e-12)  # the rest as labelled
    assert ends == bmodes_ends(1) and scaling.length == L01


def test_multipliers_pitch_and_precone(tmp_path: Path) -> None:
    bmi, _ = _copy(tmp_path, TEST01)
    _set(bmi, 11, "0.        precone", "2.5       precone")
    _set(bmi, 12, "0.        bl_thp", "5.0       bl_thp")
    _set(bmi, 7, "60.0      rot_rpm", "30.0      rot_rpm")
    _set(bmi, 8, "1.0       rpm_mult", "1.5       rpm_mult")
    multipliers = [
        (34, "sec_mass_mult", "2.0"), (37, "flp_stff_mult", "0.5"), (40, "axial_stff_mult", "4.0"),
        (41, "cg_offst_mult", "2.0"), (42, "sc_offst_mult", "2.0"), (43, "tc_offst_mult", "3.0"),
    ]  # fmt: skip
    for line, key, value in multipliers:
        _set(bmi, line, f"1.0       {key}", f"{value}       {key}")
    deck = read_bmodes(bmi)
    coned, _, _ = bmodes_beam(deck)  # a cg off the shear centre on a coned blade: its centrifugal terms are modelled
    assert coned.rotation is not None and coned.rotation.precone == pytest.approx(math.radians(2.5), rel=1e-14)
    beam, _, scaling = bmodes_beam(deck, compat=True)  # BModes ignores the precone
    m_ref, ei_ref = 2.0 * M01, 0.5 * EI01
    assert (scaling.mass, scaling.rigidity) == (pytest.approx(m_ref), pytest.approx(ei_ref))
    assert beam.rotation is not None and beam.rotation.precone == 0.0
    assert beam.rotation.speed == pytest.approx(2 * math.pi * 45.0 / 60.0 * scaling.time, rel=1e-14)
    assert beam.twist is not None and beam.coupled is not None
    x = ROW8["xi"]
    assert _at(beam.twist, x) == pytest.approx(math.radians(11.1 + 5.0), rel=1e-12)
    assert _at(beam.coupled.inertial_twist, x) == pytest.approx(math.radians(11.1 + 5.0), rel=1e-12)
    assert _at(beam.B1, x) == pytest.approx(0.5 * 1020.62e6 / ei_ref, rel=1e-12)
    assert _at(beam.B2, x) == pytest.approx(1092.28e6 / ei_ref, rel=1e-12)
    assert _at(beam.coupled.axial, x) == pytest.approx(4.0 * 2611.3e6 * L01**2 / ei_ref, rel=1e-12)
    # BModes: cg x 2 from the reference line; tc - sc times both multipliers, 2 x 3 x (0 + 0.005)
    assert _at(beam.coupled.cg_offset, x) == pytest.approx(2 * 0.032 / L01, rel=1e-12)
    assert _at(beam.coupled.tension_offset, x) == pytest.approx(6 * 0.005 / L01, rel=1e-12)
    # the labels, precone 0: each offset times its own multiplier, referred to the shear centre
    _set(bmi, 11, "2.5       precone", "0.        precone")
    beam, _, _ = bmodes_beam(read_bmodes(bmi))
    assert beam.coupled is not None
    assert _at(beam.coupled.cg_offset, x) == pytest.approx((2 * 0.032 + 2 * 0.005) / L01, rel=1e-12)
    assert _at(beam.coupled.tension_offset, x) == pytest.approx((3 * 0.0 + 2 * 0.005) / L01, rel=1e-12)


def test_the_nrel_5mw_pybmodes_deck() -> None:
    # 01_nrel5mw_land_blade: radius 63, hub_rad 1.5, 12.1 rpm, precone -2.5; its section rows 1 and 3:
    # 0.000000   13.3080   13.3080  6.7893e+02  1.086e-02  1.086e-02  1.8110e+10  1.8114e+10  1.8114e+12  1.8114e+16
    # 0.019510   13.3080   13.3080  7.7336e+02  1.237e-02  1.237e-02  1.9425e+10  1.9559e+10  1.9559e+12  1.9559e+16
    length, ei, m = 63.0 - 1.5, 1.8110e10, 6.7893e02
    beam, ends, scaling = bmodes_beam(read_bmodes(NREL5MW))
    assert (scaling.length, scaling.rigidity, scaling.mass) == (length, ei, m)
    assert beam.twist is not None and beam.coupled is not None and beam.rotation is not None
    x = 0.019510
    assert _at(beam.B1, x) == pytest.approx(1.9425e10 / ei, rel=1e-12)
    assert _at(beam.B2, x) == pytest.approx(1.9559e10 / ei, rel=1e-12)
    assert _at(beam.M, x) == pytest.approx(7.7336e02 / m, rel=1e-12)
    assert _at(beam.twist, x) == pytest.approx(math.radians(13.308), rel=1e-12)
    assert _at(beam.coupled.torsion, x) == pytest.approx(1.9559e12 / ei, rel=1e-12)
    assert _at(beam.coupled.axial, x) == pytest.approx(1.9559e16 * length**2 / ei, rel=1e-12)
    assert _at(beam.coupled.flap_inertia, x) == pytest.approx(1.237e-02 / (m * length**2), rel=1e-12)
    # no offsets at all: none given, so the coned blade is admitted
    assert beam.coupled.cg_offset is None and beam.coupled.tension_offset is None
    t_ref = math.sqrt(m * length**4 / ei)
    assert beam.rotation.speed == pytest.approx(2 * math.pi * 12.1 / 60 * t_ref, rel=1e-14)
    assert beam.rotation.hub_radius == pytest.approx(1.5 / length, rel=1e-14)
    assert beam.rotation.precone == pytest.approx(math.radians(-2.5), rel=1e-14)
    assert ends == bmodes_ends(1)
    compat, _, _ = bmodes_beam(read_bmodes(NREL5MW), compat=True)
    assert compat.rotation is not None and compat.rotation.precone == 0.0


@pytest.mark.parametrize("hub_conn", [1, 2, 3])
def test_the_ends_of_each_hub_conn(tmp_path: Path, hub_conn: int) -> None:
    bmi, _ = _copy(tmp_path, TEST01)
    _set(bmi, 13, "1         hub_conn", f"{hub_conn}         hub_conn")
    if hub_conn != 1:  # a root free to translate turns at no speed: spin softening has no modes
        with pytest.raises(InvalidInputError) as refused:
            bmodes_beam(read_bmodes(bmi))
        assert refused.value.field == f"{bmi}:13" and "rot_rpm" in str(refused.value)
        _set(bmi, 7, "60.0      rot_rpm", "0.        rot_rpm")
    _, ends, _ = bmodes_beam(read_bmodes(bmi))
    inf = math.inf
    expected = {
        1: ((inf, inf, inf, inf, 0.0, 0.0, 0.0, 0.0), (inf, 0.0), (inf, 0.0)),  # W', W, V', V, Phi, U held
        2: ((0.0,) * 8, (0.0, 0.0), (0.0, 0.0)),  # free-free: nothing held, Phi and U included
        3: ((0.0,) * 8, (inf, 0.0), (inf, 0.0)),  # only the axial motion and the twist held
    }[hub_conn]
    assert (ends.beta, ends.torsion, ends.axial) == expected
    assert (ends.torsion_springs, ends.axial_springs) == expected[1:]


def test_bmodes_ends_refuses_another_hub_conn() -> None:
    with pytest.raises(InvalidInputError, match="hub_conn"):
        bmodes_ends(4)


def test_the_tip_mass_as_labelled_and_as_bmodes_reads_it() -> None:
    # Test02: the sections of Test01; tip_mass 40, cm_loc 0.05 (line 20), cm_axial 0 (line 21),
    # ixx_tip 10 (lag), iyy_tip 1.75 (flap), izz_tip 2.5 (torsion); the tip's twist is 0
    deck = read_bmodes(TEST02)
    beam, _, scaling = bmodes_beam(deck)  # as labelled: the c.m. 0.05 m along the tip chord (V at zero twist)
    (tip,) = beam.end_masses
    assert tip.at == 1.0 and tip.offset == pytest.approx((0.0, 0.05 / L01, 0.0), abs=1e-15)
    assert tip.mass == pytest.approx(40.0 / (M01 * L01), rel=1e-14)
    assert tip.inertia_W == pytest.approx(1.75 / (M01 * L01**3), rel=1e-14)  # flap: about the axis of W'
    assert tip.inertia_V == pytest.approx(10.0 / (M01 * L01**3), rel=1e-14)  # lag: about the axis of V'
    assert tip.inertia_torsion == pytest.approx(2.5 / (M01 * L01**3), rel=1e-14)
    assert tip.products == (0.0, 0.0, 0.0) and scaling.length == L01
    compat, _, _ = bmodes_beam(deck, compat=True)  # BModes reads the cm_axial line (0) into cm_loc
    (tip,) = compat.end_masses
    assert tip.offset == (0.0, 0.0, 0.0) and tip.mass == pytest.approx(40.0 / (M01 * L01), rel=1e-14)


def test_tip_offsets_and_products_turn_with_the_tip_section(tmp_path: Path) -> None:
    """As labelled, the offsets and the tensor are in the tip section's axes (x_r flapwise, y_r
    the chord, z_r the span), turned by the tip's twist plus the pitch into the beam's; BModes
    keeps them in the blade's axes and reads the cm_axial line as the transverse offset."""
    bmi, section = _copy(tmp_path, TEST02)
    _set(bmi, 12, "0.        bl_thp", "30.0      bl_thp")
    _set(bmi, 21, "0.        cm_axial", "0.3       cm_axial")
    _set(bmi, 25, "0.        ixy_tip", "0.5       ixy_tip")
    _set(bmi, 26, "0.        izx_tip", "0.2       izx_tip")
    _set(bmi, 27, "0.        iyz_tip", "-0.4      iyz_tip")
    deck = read_bmodes(bmi)
    beam, _, _ = bmodes_beam(deck)
    (tip,) = beam.end_masses
    c, s = math.cos(math.radians(30.0)), math.sin(math.radians(30.0))
    assert tip.offset == pytest.approx((0.3 / L01, 0.05 * c / L01, 0.05 * s / L01), rel=1e-13)
    j = M01 * L01**3
    # the blade-axes tensor (x span, y lag, z flap): J_xy = iyz, J_yz = -ixy, J_zx = izx; turned by 30 deg about x
    blade = np.array([[2.5, 0.4, -0.2], [0.4, 1.75, 0.5], [-0.2, 0.5, 10.0]])
    turn = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    tensor = turn @ blade @ turn.T / j
    np.testing.assert_allclose(tip.inertia_tensor(), tensor, rtol=1e-13, atol=1e-18)
    compat, _, _ = bmodes_beam(deck, compat=True)
    (tip,) = compat.end_masses
    assert tip.offset == pytest.approx((0.0, -0.3 / L01, 0.0), rel=1e-13)  # 21 rows: cm_loc = -cm_axial
    np.testing.assert_allclose(tip.inertia_tensor(), blade / j, rtol=1e-13, atol=1e-18)
    # a tensor that no body has is refused at its line
    _set(bmi, 25, "0.5       ixy_tip", "50.0      ixy_tip")
    with pytest.raises(InvalidInputError) as refused:
        bmodes_beam(read_bmodes(bmi))
    assert refused.value.field == f"{bmi}:25" and "inertia tensor" in str(refused.value)


@pytest.mark.parametrize("tower", [TEST03, DATA / "pybmodes" / "tower_topmass.bmi"])
def test_a_tower_deck_is_refused(tower: Path) -> None:
    for compat in (False, True):
        with pytest.raises(InvalidInputError) as refused:
            bmodes_beam(read_bmodes(tower), compat=compat)
        assert refused.value.field == f"{tower}:6" and "tower decks (2) are not read yet" in str(refused.value)


def test_an_offset_from_the_shear_centre_longer_than_the_span(tmp_path: Path) -> None:
    bmi, section = _copy(tmp_path, TEST01)
    # each offset within the 33.25 m the reader allows, but cg - sc = 40 m
    _set(section, 8, "0.032    -0.005", "20.0    -20.0")
    deck = read_bmodes(bmi)
    with pytest.raises(InvalidInputError) as refused:
        bmodes_beam(deck)
    assert refused.value.field == f"{section.resolve()}:8" and "cg_offst - sc_offst" in str(refused.value)
    # BModes keeps the cg from the reference line (20 m) and refers only tc: 0 - (-20) = 20 m, both within
    beam, _, _ = bmodes_beam(deck, compat=True)
    assert beam.coupled is not None and _at(beam.coupled.cg_offset, ROW8["xi"]) == pytest.approx(20.0 / L01)
    _set(section, 8, "20.0    -20.0    0.0", "20.0    -20.0    20.0")  # tc - sc = 40 m
    with pytest.raises(InvalidInputError) as refused:
        bmodes_beam(read_bmodes(bmi), compat=True)
    assert refused.value.field == f"{section.resolve()}:8" and "tc_offst - sc_offst" in str(refused.value)


def test_a_station_without_polar_inertia(tmp_path: Path) -> None:
    bmi, section = _copy(tmp_path, TEST01)
    _set(section, 8, "68.241    80.113", "0.0    0.0")
    with pytest.raises(InvalidInputError) as refused:
        bmodes_beam(read_bmodes(bmi))
    assert refused.value.field == f"{section.resolve()}:8" and "polar mass inertia" in str(refused.value)
