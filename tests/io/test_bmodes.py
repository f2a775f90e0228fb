"""BModes v3 decks (pretwist.io.bmodes): every deck of tests/data/bmodes read, values checked by
hand against the files' lines, the section tables against an independent parse and against
pyBModes's reader, and each mistake refused with the file and the line."""

from __future__ import annotations

import dataclasses
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from pretwist.errors import InvalidInputError
from pretwist.io.bmodes import BModesDeck, PropertyMultipliers, SectionTable, TipMass, read_bmodes

DATA = Path(__file__).resolve().parents[1] / "data" / "bmodes"
CERTTEST = DATA / "certtest"
PYBMODES = DATA / "pybmodes"
ALL_DECKS = sorted(CERTTEST.glob("*.bmi")) + sorted(PYBMODES.glob("*.bmi"))
# cable.bmi sets hub_conn = 4 (pinned-free), pyBModes's extension: BModes stops on it
READABLE = [p for p in ALL_DECKS if p.name != "cable.bmi"]
MiB = 1024 * 1024


def _ids(paths: list[Path]) -> list[str]:
    return [f"{p.parent.name}/{p.stem}" for p in paths]


def _section_name(bmi: Path) -> str:
    """The section file a deck names: the quoted first word of the line labelled sec_props_file."""
    for line in bmi.read_text(encoding="utf-8").splitlines():
        if "sec_props_file" in line:
            match = re.match(r"""\s*(['"])(.+?)\1""", line)
            assert match, line
            return match.group(2)
    raise AssertionError(f"no sec_props_file line in {bmi}")


def _copy(tmp_path: Path, bmi: Path) -> tuple[Path, Path]:
    """The deck and its section file, copied into tmp_path: (bmi, section file)."""
    section = _section_name(bmi)
    shutil.copy(bmi, tmp_path / bmi.name)
    shutil.copy(bmi.parent / section, tmp_path / section)
    return tmp_path / bmi.name, tmp_path / section


def _edit(path: Path, line: int, text: str) -> None:
    """Replace the 1-based line ``line`` of ``path`` by ``text``."""
    lines = path.read_text(encoding="utf-8").split("\n")
    lines[line - 1] = text
    path.write_text("\n".join(lines), encoding="utf-8")


def _sub(path: Path, line: int, old: str, new: str) -> None:
    text = path.read_text(encoding="utf-8").split("\n")[line - 1]
    assert old in text, (old, text)
    _edit(path, line, text.replace(old, new, 1))


def _refused(bmi: Path, file: Path, line: int) -> str:
    """read_bmodes refuses the deck with one InvalidInputError naming ``file:line``; its message."""
    with pytest.raises(InvalidInputError) as info:
        read_bmodes(bmi)
    message = str(info.value)
    assert f"{file.name}:{line} =" in message, message
    return message


# --- every deck reads ---------------------------------------------------------------------------------


@pytest.mark.parametrize("bmi", READABLE, ids=_ids(READABLE))
def test_every_deck_reads(bmi: Path) -> None:
    deck = read_bmodes(bmi)
    assert deck.path == str(bmi)
    assert Path(deck.sec_props_file) == (bmi.parent / _section_name(bmi)).resolve()
    assert deck.el_loc.size == deck.nselt + 1 and deck.el_loc[0] == 0.0 and deck.el_loc[-1] == 1.0
    assert deck.sections.n_secs == len(deck.section_lines) >= 2
    assert (deck.support is None) == (deck.tow_support == 0)
    assert deck.length > 0
    for array in (deck.el_loc, deck.sections.span, deck.sections.torsion_stiffness):
        assert not array.flags.writeable
    with pytest.raises(dataclasses.FrozenInstanceError):
        deck.radius = 1.0  # type: ignore[misc]


def test_the_pybmodes_cable_deck_is_refused_for_its_pinned_free_hub_conn() -> None:
    """BModes v3.00: ``if ( hub_conn < 1 .or. hub_conn > 3 ) CALL ProgAbort ( 'hub_conn must be 1, 2 or 3' )``."""
    message = _refused(PYBMODES / "cable.bmi", PYBMODES / "cable.bmi", 13)
    assert "hub_conn" in message and "pyBModes" in message


# --- values checked by hand against the files --------------------------------------------------------


def test_certtest_01_nonuniform_blade() -> None:
    deck = read_bmodes(CERTTEST / "Test01_nonunif_blade.bmi")
    assert deck.title == "Sample non-uniform blade"
    assert (deck.echo, deck.beam_type, deck.rot_rpm, deck.rpm_mult) == (True, 1, 60.0, 1.0)  # lines 5-8
    assert (deck.radius, deck.hub_rad, deck.precone, deck.bl_thp) == (35.0, 1.75, 0.0, 0.0)  # lines 9-12
    assert (deck.hub_conn, deck.modepr, deck.tab_delim, deck.mid_node_tw) == (1, 20, True, False)  # 13-16
    assert deck.id_mat == 1 and Path(deck.sec_props_file).name == "blade_sec_props.dat"  # lines 30-31
    assert deck.multipliers == PropertyMultipliers()  # lines 34-43, all 1.0
    assert deck.nselt == 12  # line 46
    np.testing.assert_array_equal(
        deck.el_loc, [0.0, 0.08, 0.16, 0.24, 0.32, 0.40, 0.48, 0.56, 0.64, 0.72, 0.80, 0.90, 1.0]
    )  # line 48
    assert deck.length == 35.0 - 1.75 and deck.rotor_speed_rpm == 60.0
    assert (deck.lines["radius"], deck.lines["sec_props_file"], deck.lines["nselt"], deck.lines["el_loc"]) == (
        9, 31, 46, 48,
    )  # fmt: skip
    s = deck.sections
    assert s.n_secs == 21 and deck.section_lines == tuple(range(6, 27))
    # blade_sec_props.dat line 8: 0.05263 11.100 11.100 181.672 68.241 80.113 1020.62E+06 1092.28E+06
    #                             343.81E+06 2611.3E+06 0.032 -0.005 0.0
    assert s.span[2] == 0.05263 and s.structural_twist_deg[2] == 11.1 and s.inertial_twist_deg[2] == 11.1
    assert (s.mass[2], s.flap_inertia[2], s.edge_inertia[2]) == (181.672, 68.241, 80.113)
    assert (s.flap_stiffness[2], s.edge_stiffness[2]) == (1020.62e6, 1092.28e6)
    assert (s.torsion_stiffness[2], s.axial_stiffness[2]) == (343.81e6, 2611.3e6)
    assert (s.cg_offset[2], s.sc_offset[2], s.tc_offset[2]) == (0.032, -0.005, 0.0)
    # line 12: 0.26316 9.500 9.500 178.321 ... 16.80E+06 2332.8E+06 0.188 -0.020 0.0
    assert (s.span[6], s.structural_twist_deg[6], s.torsion_stiffness[6], s.cg_offset[6]) == (
        0.26316,
        9.5,
        16.8e6,
        0.188,
    )
    # line 26: the tip, 1.00000 0.000 0.000 11.353 0.019 0.747 0.23E+06 7.87E+06 0.18E+06 118.5E+06 0.220 0.098 0.0
    assert (s.span[-1], s.mass[-1], s.edge_stiffness[-1], s.axial_stiffness[-1]) == (1.0, 11.353, 7.87e6, 118.5e6)
    assert deck.tip_mass == TipMass(tip_mass=0.0, cm_loc=0.0, cm_axial=0.0, ixx=0.0, iyy=0.0, izz=0.0)


def test_certtest_02_blade_with_tip_mass() -> None:
    deck = read_bmodes(CERTTEST / "Test02_blade_with_tip_mass.bmi")
    tip = deck.tip_mass  # lines 19-27: 40. 0.05 0. 10.0 1.75 2.5 0. 0. 0.
    assert (tip.tip_mass, tip.cm_loc, tip.cm_axial) == (40.0, 0.05, 0.0)
    assert (tip.ixx, tip.iyy, tip.izz, tip.ixy, tip.izx, tip.iyz) == (10.0, 1.75, 2.5, 0.0, 0.0, 0.0)
    assert deck.lines["tip_mass"] == 19 and deck.lines["iyz"] == 27
    # BModes reads the cm_axial line (0.) into cm_loc: its cm_loc is 0, not 0.05
    assert tip.bmodes_offsets(deck.beam_type, deck.sections.n_secs) == (0.0, 0.0)
    assert (deck.rot_rpm, deck.radius, deck.hub_rad, deck.nselt, deck.sections.n_secs) == (60.0, 35.0, 1.75, 12, 21)


def test_certtest_03_tower() -> None:
    deck = read_bmodes(CERTTEST / "Test03_tower.bmi")
    assert (deck.beam_type, deck.echo, deck.tab_delim, deck.radius, deck.hub_rad) == (2, False, False, 82.39, 0.0)
    assert deck.tow_support == 0 and deck.support is None  # line 51: the wire lines below it are not read
    assert deck.rotor_speed_rpm == 0.0 and deck.length == 82.39
    tip = deck.tip_mass  # lines 19-27: 78055.8 -3.3 1.1 2960437. 3253223. 3264220. 0. -18400. 0.
    assert (tip.tip_mass, tip.cm_loc, tip.cm_axial, tip.ixx, tip.iyy, tip.izz) == (
        78055.8, -3.3, 1.1, 2960437.0, 3253223.0, 3264220.0,
    )  # fmt: skip
    assert (tip.ixy, tip.izx, tip.iyz) == (0.0, -18400.0, 0.0)
    assert tip.bmodes_offsets(2, 10) == (1.1, 0.0)  # cm_loc takes the cm_axial line's 1.1
    s = deck.sections  # tower_sec_props.dat line 6: 0.00000 0.0 0.0 2549.742 9540.03 9540.03 243.058E+9 ...
    assert s.n_secs == 10
    assert (s.mass[0], s.flap_inertia[0], s.flap_stiffness[0]) == (2549.742, 9540.03, 243.058e9)
    assert (s.torsion_stiffness[0], s.axial_stiffness[0]) == (186.968e9, 61.868e9)
    assert (s.span[1], s.mass[-1], s.torsion_stiffness[-1]) == (0.11111, 644.666, 11.974e9)  # lines 7, 15


def test_certtest_04_tower_on_tension_wires() -> None:
    deck = read_bmodes(CERTTEST / "Test04_wires_supported_tower.bmi")
    support = deck.support
    assert support is not None and support.tow_support == 1 and support.layout == "wires"
    assert support.platform is None and support.draft == 0.0
    wires = support.wires  # lines 53-57: 2 / 3 3 / 6 10 / 9.0e9 1.6e9 / 45. 30.
    assert wires is not None and wires.n_attachments == 2
    assert wires.n_wires == (3, 3) and wires.node_attach == (6, 10)
    np.testing.assert_array_equal(wires.wire_stiffness, [9.0e9, 1.6e9])
    np.testing.assert_array_equal(wires.th_wire, [45.0, 30.0])
    assert (deck.lines["tow_support"], deck.lines["n_attachments"], deck.lines["th_wire"]) == (51, 53, 57)
    assert deck.tip_mass.cm_axial == 0.0 and deck.tip_mass.cm_loc == -3.3


def test_oc3_hywind_floating_platform() -> None:
    deck = read_bmodes(CERTTEST / "OC3Hywind.bmi")
    assert (deck.beam_type, deck.hub_conn, deck.radius, deck.hub_rad, deck.nselt) == (2, 2, 87.6, 0.0, 50)
    support = deck.support
    assert support is not None and support.tow_support == 1 and support.layout == "platform+wires"
    p = support.platform
    assert p is not None
    assert (p.draft, p.cm_pform, p.mass_pform, p.ref_msl) == (-10.0, 89.9155, 7466.33e3, 0.0)  # lines 52-54, 59
    np.testing.assert_array_equal(p.i_matrix_pform, np.diag([4229.23e6, 4229.23e6, 164.23e6]))  # lines 56-58
    assert (p.hydro_M[0, 0], p.hydro_M[0, 4], p.hydro_M[3, 3], p.hydro_M[5, 5]) == (
        7759111.625,
        -483140617.5,
        37936090500.0,
        0.0,
    )  # fmt: skip  (lines 61, 64, 66)
    assert (p.hydro_K[2, 2], p.hydro_K[3, 3], p.hydro_K[5, 5], p.hydro_K[0, 0]) == (
        332941.0,
        -4999184000.0,
        98340000.0,
        0.0,
    )
    # line 78 carries "!JASON:311100000.0 0.0 0.0" after its six numbers: BModes reads six and drops the rest
    assert (p.mooring_K[0, 0], p.mooring_K[3, 1], p.mooring_K[3, 3], p.mooring_K[4, 0]) == (
        41180.0, 2816000.0, 6894680000.0, -2816000.0,
    )  # fmt: skip
    assert p.mooring_K[5, 5] == 11560000.0 and p.mooring_K[2, 2] == 11940.0
    # n_secs_m_distr = n_secs_k_distr = 0: the placeholder lines (37 heights on line 89) are taken, not read
    assert p.z_distr_m.size == p.distr_m.size == p.z_distr_k.size == p.distr_k.size == 0
    assert support.wires is not None and support.wires.n_attachments == 0
    assert deck.length == 87.6 - 10.0  # radius + draft - hub_rad
    assert (
        deck.sections.n_secs == 11 and deck.sections.mass[0] == 4667.0 and deck.sections.flap_stiffness[-1] == 89.488e9
    )
    assert deck.lines["draft"] == 52 and deck.lines["mooring_K"] == 75 and deck.lines["n_attachments"] == 93


def test_cs_monopile() -> None:
    deck = read_bmodes(CERTTEST / "CS_Monopile.bmi")
    assert (deck.hub_conn, deck.nselt, deck.el_loc[21], deck.el_loc[-1]) == (3, 61, 0.13990, 1.0)
    support = deck.support
    assert support is not None and support.layout == "platform+wires" and support.platform is not None
    p = support.platform
    assert (p.draft, p.ref_msl, p.mass_pform) == (20.0, 20.0, 0.0)
    assert (p.mooring_K[0, 0], p.mooring_K[0, 4], p.mooring_K[3, 3], p.mooring_K[2, 2]) == (
        2574800000.0, -22532500000.0, 262912300000.0, 0.0,
    )  # fmt: skip
    assert deck.length == 107.6
    s = deck.sections  # CS_monopile_tower_secs.dat line 8: 0.27882 0.0 0.0 4306.51 19205.6 19205.6 474.49E9 ...
    assert s.n_secs == 13 and (s.span[2], s.mass[2], s.flap_stiffness[2], s.torsion_stiffness[2]) == (
        0.27882, 4306.51, 474.49e9, 365.133e9,
    )  # fmt: skip


def test_pybmodes_sample_decks() -> None:
    blade = read_bmodes(PYBMODES / "01_nrel5mw_land_blade.bmi")
    assert (blade.rot_rpm, blade.radius, blade.hub_rad, blade.precone, blade.nselt) == (12.1, 63.0, 1.5, -2.5, 20)
    assert blade.title.startswith("NREL 5MW reference turbine — land-based")  # UTF-8 dashes
    s = blade.sections  # line 8: 0.019510 13.3080 13.3080 7.7336e+02 1.237e-02 1.237e-02 1.9425e+10 ...
    assert s.n_secs == 49 and (s.span[2], s.mass[2], s.flap_stiffness[2], s.torsion_stiffness[2]) == (
        0.01951, 773.36, 1.9425e10, 1.9559e12,
    )  # fmt: skip
    tower = read_bmodes(PYBMODES / "tower_topmass.bmi")
    assert (tower.beam_type, tower.tip_mass.tip_mass, tower.radius, tower.tow_support) == (2, 400000.0, 80.0, 0)
    assert tower.sections.mass.tolist() == [5000.0, 5000.0] and tower.sections.flap_stiffness[0] == 5.0e10


# --- an independent parse of the section tables --------------------------------------------------------


def _independent_table(bmi: Path) -> tuple[np.ndarray, np.ndarray]:
    """numpy.loadtxt of the rows: the first run of lines of 13 numbers, found by scanning; and the
    el_loc line (the line after the one naming el_loc())."""
    lines = bmi.read_text(encoding="utf-8").splitlines()
    el_loc = np.array(lines[next(k for k, line in enumerate(lines) if "el_loc()" in line) + 1].split(), dtype=float)
    section = bmi.parent / _section_name(bmi)
    rows = section.read_text(encoding="utf-8").splitlines()

    def is_row(line: str) -> bool:
        tokens = line.split()
        return len(tokens) == 13 and all(re.fullmatch(r"[-+]?[\d.]+([eE][-+]?\d+)?", t) for t in tokens)

    start = next(k for k, line in enumerate(rows) if is_row(line))
    count = next((k for k in range(start, len(rows)) if not is_row(rows[k])), len(rows)) - start
    assert count == int(rows[1].split()[0])  # the file's n_secs
    return np.loadtxt(section, skiprows=start, max_rows=count, encoding="utf-8", ndmin=2), el_loc


@pytest.mark.parametrize("bmi", READABLE, ids=_ids(READABLE))
def test_each_section_table_is_the_independent_parse(bmi: Path) -> None:
    deck = read_bmodes(bmi)
    table, el_loc = _independent_table(bmi)
    np.testing.assert_array_equal(deck.sections.rows(), table)
    np.testing.assert_array_equal(deck.el_loc, el_loc)
    np.testing.assert_array_equal(deck.scaled_sections.rows(), table)  # every deck's multipliers are 1


# --- pyBModes's reader -----------------------------------------------------------------------------


@pytest.mark.parametrize("bmi", READABLE, ids=_ids(READABLE))
def test_pybmodes_reads_the_same_deck(bmi: Path) -> None:
    pybmodes_bmi = pytest.importorskip("pybmodes.io.bmi")
    pybmodes_sections = pytest.importorskip("pybmodes.io.sec_props")
    theirs = pybmodes_bmi.read_bmi(bmi)
    ours = read_bmodes(bmi)
    pairs = {
        "echo": "echo", "beam_type": "beam_type", "rot_rpm": "rot_rpm", "rpm_mult": "rpm_mult",
        "radius": "radius", "hub_rad": "hub_rad", "precone": "precone", "bl_thp": "bl_thp", "hub_conn": "hub_conn",
        "modepr": "n_modes_print", "tab_delim": "tab_delim", "mid_node_tw": "mid_node_tw", "id_mat": "id_mat",
        "nselt": "n_elements",
    }  # fmt: skip
    for mine, its in pairs.items():
        assert getattr(ours, mine) == getattr(theirs, its), mine
    assert ours.title.encode("utf-8").decode("latin-1") == theirs.title  # pyBModes decodes the bytes as Latin-1
    assert Path(ours.sec_props_file) == theirs.resolve_sec_props_path()
    np.testing.assert_array_equal(ours.el_loc, theirs.el_loc)
    tip = theirs.tip_mass
    assert (ours.tip_mass.tip_mass, ours.tip_mass.cm_loc, ours.tip_mass.cm_axial) == (
        tip.mass,
        tip.cm_offset,
        tip.cm_axial,
    )
    assert (ours.tip_mass.ixx, ours.tip_mass.iyy, ours.tip_mass.izz) == (tip.ixx, tip.iyy, tip.izz)
    assert (ours.tip_mass.ixy, ours.tip_mass.izx, ours.tip_mass.iyz) == (tip.ixy, tip.izx, tip.iyz)
    sc = theirs.scaling
    assert dataclasses.astuple(ours.multipliers) == (
        sc.sec_mass, sc.flp_iner, sc.lag_iner, sc.flp_stff, sc.edge_stff, sc.tor_stff, sc.axial_stff, sc.cg_offst,
        sc.sc_offst, sc.tc_offst,
    )  # fmt: skip
    # pyBModes scales as its run_fem does: each column by its factor, tc - sc by tc_offst
    sp = pybmodes_sections.read_sec_props(theirs.resolve_sec_props_path())
    scaled = np.column_stack([
        sp.span_loc, sp.str_tw, sp.tw_iner, sc.sec_mass * sp.mass_den, sc.flp_iner * sp.flp_iner,
        sc.lag_iner * sp.edge_iner, sc.flp_stff * sp.flp_stff, sc.edge_stff * sp.edge_stff, sc.tor_stff * sp.tor_stff,
        sc.axial_stff * sp.axial_stff, sc.cg_offst * sp.cg_offst, sp.sc_offst,
        sp.sc_offst + sc.tc_offst * (sp.tc_offst - sp.sc_offst) if sc.tc_offst != 1 else sp.tc_offst,
    ])  # fmt: skip
    np.testing.assert_array_equal(ours.scaled_sections.rows(), scaled)
    _same_support(ours, theirs, pybmodes_bmi)


def _same_support(ours: BModesDeck, theirs: object, module: object) -> None:
    support = ours.support
    their_support = theirs.support  # type: ignore[attr-defined]
    if support is None:
        assert their_support is None and theirs.tow_support == 0  # type: ignore[attr-defined]
        return
    if support.platform is None:  # tension wires: pyBModes's tow_support 1
        assert theirs.tow_support == 1 and isinstance(their_support, module.TensionWireSupport)  # type: ignore[attr-defined]
        wires = their_support
    else:  # pyBModes calls every platform tow_support 2
        assert theirs.tow_support == 2 and isinstance(their_support, module.PlatformSupport)  # type: ignore[attr-defined]
        p = support.platform
        assert (p.draft, p.cm_pform, p.mass_pform, p.ref_msl) == (
            their_support.draft, their_support.cm_pform, their_support.mass_pform, their_support.ref_msl,
        )  # fmt: skip
        np.testing.assert_array_equal(their_support.i_matrix[3:, 3:], p.i_matrix_pform)
        np.testing.assert_array_equal(np.diag(their_support.i_matrix)[:3], [p.mass_pform] * 3)
        for name in ("hydro_M", "hydro_K", "mooring_K"):
            np.testing.assert_array_equal(getattr(p, name), getattr(their_support, name))
        np.testing.assert_array_equal(p.z_distr_k, their_support.distr_k_z)
        np.testing.assert_array_equal(p.distr_k, their_support.distr_k)
        wires = their_support.wires
        if support.wires is None:
            assert wires is None
            return
    assert support.wires is not None and support.wires.n_attachments == wires.n_attachments
    assert list(support.wires.n_wires) == list(wires.n_wires)
    assert list(support.wires.node_attach) == list(wires.node_attach)
    np.testing.assert_array_equal(support.wires.wire_stiffness, np.asarray(wires.wire_stiffness, dtype=float))
    np.testing.assert_array_equal(support.wires.th_wire, np.asarray(wires.th_wire, dtype=float))


def test_multipliers_as_bmodes_applies_them(tmp_path: Path) -> None:
    """Test01 with multipliers: mass, stiffnesses and cg scale by their factors (as pyBModes scales
    them too); tc − sc scales by tc_offst_mult·sc_offst_mult, BModes's
    ``tc_offst(i) = tc_offst_mult*sc_offst_mult*tc_offst(i)/radius`` after
    ``tc_offst(i) = tc_offst(i) - sc_offst(i)``."""
    bmi, _ = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    factors = {34: 2.0, 35: 1.5, 36: 1.5, 37: 3.0, 38: 0.5, 39: 4.0, 40: 5.0, 41: 0.5, 42: 2.0, 43: 3.0}
    for line, value in factors.items():
        _sub(bmi, line, "1.0 ", f"{value} ")
    deck = read_bmodes(bmi)
    assert deck.multipliers == PropertyMultipliers(
        sec_mass_mult=2.0, flp_iner_mult=1.5, lag_iner_mult=1.5, flp_stff_mult=3.0, edge_stff_mult=0.5,
        tor_stff_mult=4.0, axial_stff_mult=5.0, cg_offst_mult=0.5, sc_offst_mult=2.0, tc_offst_mult=3.0,
    )  # fmt: skip
    s, g = deck.scaled_sections, deck.sections
    # row 3 (line 8): mass 181.672, flp_iner 68.241, flp_stff 1020.62E+06, GJ 343.81E+06, cg 0.032, sc -0.005, tc 0
    assert s.mass[2] == 2.0 * 181.672 and s.flap_inertia[2] == 1.5 * 68.241 and s.edge_inertia[2] == 1.5 * 80.113
    assert s.flap_stiffness[2] == 3.0 * 1020.62e6 and s.edge_stiffness[2] == 0.5 * 1092.28e6
    assert s.torsion_stiffness[2] == 4.0 * 343.81e6 and s.axial_stiffness[2] == 5.0 * 2611.3e6
    assert s.cg_offset[2] == 0.5 * 0.032 and s.sc_offset[2] == -0.005  # sc_offst itself is never scaled
    assert math.isclose(s.tc_offset[2], -0.005 + 6.0 * (0.0 + 0.005), rel_tol=1e-15)  # sc + 6 (tc - sc) = 0.025
    np.testing.assert_array_equal(s.span, g.span)
    np.testing.assert_array_equal(s.structural_twist_deg, g.structural_twist_deg)
    pybmodes_bmi = pytest.importorskip("pybmodes.io.bmi")
    pytest.importorskip("pybmodes.io.sec_props")
    from pybmodes.io.sec_props import read_sec_props

    theirs = pybmodes_bmi.read_bmi(bmi)
    sp, sc = read_sec_props(theirs.resolve_sec_props_path()), theirs.scaling
    for mine, col, factor in (
        ("mass", sp.mass_den, sc.sec_mass), ("flap_stiffness", sp.flp_stff, sc.flp_stff),
        ("edge_stiffness", sp.edge_stff, sc.edge_stff), ("torsion_stiffness", sp.tor_stff, sc.tor_stff),
        ("axial_stiffness", sp.axial_stff, sc.axial_stff), ("cg_offset", sp.cg_offst, sc.cg_offst),
    ):  # fmt: skip
        np.testing.assert_array_equal(getattr(s, mine), factor * col)


def test_unequal_inertia_multipliers_turn_the_inertias_as_bmodes_does() -> None:
    """θ = str_tw − tw_iner = 30°: BModes keeps flp_iner_r = avg − rad cos 2θ, edge_iner_r = avg + rad cos 2θ
    (avg = (e+f)/2 = 2, rad = (e−f)/2 = 1, cos 60° = 1/2: 1.5 and 2.5) and scales those."""
    row = [0.0, 30.0, 0.0, 10.0, 1.0, 3.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
    table = SectionTable.from_rows([row, [1.0, 0.0, 0.0, *row[3:]]])
    scaled = PropertyMultipliers(flp_iner_mult=2.0, lag_iner_mult=1.0).apply(table)
    np.testing.assert_allclose([scaled.flap_inertia[0], scaled.edge_inertia[0]], [3.0, 2.5], rtol=1e-15)
    assert scaled.inertial_twist_deg[0] == 30.0  # θ = 0 now: BModes reads the new row the same
    assert (scaled.flap_inertia[1], scaled.edge_inertia[1], scaled.inertial_twist_deg[1]) == (2.0, 3.0, 0.0)
    tower = PropertyMultipliers(flp_iner_mult=2.0, lag_iner_mult=1.0).apply(table, beam_type=2)
    assert (tower.flap_inertia[0], tower.edge_inertia[0]) == (2.0, 3.0)  # a tower's twists are 0 to BModes


# --- the format, as Fortran reads it ---------------------------------------------------------------


@pytest.mark.parametrize(
    ("spelling", "value"),
    [("t", True), ("T", True), ("true", True), ("TRUE", True), (".true.", True), (".T.", True), ("f", False),
     ("False", False), (".false.", False), (".F.", False)],
)  # fmt: skip
def test_fortran_logicals(tmp_path: Path, spelling: str, value: bool) -> None:
    bmi, _ = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _sub(bmi, 5, "true ", f"{spelling} ")
    _sub(bmi, 16, "f ", f"{spelling} ")
    deck = read_bmodes(bmi)
    assert deck.echo is value and deck.mid_node_tw is value


@pytest.mark.parametrize("spelling", ["yes", "1", "'t'", "0"])
def test_a_value_that_no_fortran_logical_reads_is_refused(tmp_path: Path, spelling: str) -> None:
    bmi, _ = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _sub(bmi, 5, "true ", f"{spelling} ")
    assert "Echo" in _refused(bmi, bmi, 5)


def test_fortran_numbers_d_exponents_commas_and_repeats(tmp_path: Path) -> None:
    reference = read_bmodes(CERTTEST / "Test01_nonunif_blade.bmi")
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _sub(bmi, 9, "35.0 ", "3.5d1 ")
    _edit(bmi, 48, "0., 0.08, 0.16, 0.24, 0.32, 0.40, 0.48, 0.56, 0.64, 0.72, 0.80, 0.90, 1.0")
    _sub(section, 6, "7681.46E+06  7681.46E+06", "7681.46D+06  7.68146d9")
    _sub(section, 6, "0.000     0.000    0.0", "3*0.0")
    lines = section.read_text(encoding="utf-8").split("\n")
    lines.insert(8, "")  # a blank line inside the table: a list-directed read skips it
    section.write_text("\n".join(lines), encoding="utf-8")
    deck = read_bmodes(bmi)
    assert deck.radius == 35.0
    np.testing.assert_array_equal(deck.el_loc, reference.el_loc)
    np.testing.assert_array_equal(deck.sections.rows(), reference.sections.rows())
    assert deck.section_lines[3] == reference.section_lines[3] + 1


@pytest.mark.parametrize("written", ['"blade_sec_props.dat"', "blade_sec_props.dat", "'blade secs.dat'"])
def test_the_section_file_name_quoted_or_not(tmp_path: Path, written: str) -> None:
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    if " " in written:
        section.rename(tmp_path / "blade secs.dat")
    _sub(bmi, 31, "'blade_sec_props.dat'", written)
    deck = read_bmodes(bmi)
    assert Path(deck.sec_props_file).name == written.strip("'\"") and deck.sections.n_secs == 21


def test_windows_line_endings(tmp_path: Path) -> None:
    reference = read_bmodes(CERTTEST / "Test04_wires_supported_tower.bmi")
    bmi, section = _copy(tmp_path, CERTTEST / "Test04_wires_supported_tower.bmi")
    for path in (bmi, section):
        path.write_bytes(path.read_bytes().replace(b"\n", b"\r\n"))
    deck = read_bmodes(bmi)
    assert deck.title == reference.title and deck.lines == reference.lines
    assert (deck.radius, deck.tip_mass, deck.multipliers) == (
        reference.radius,
        reference.tip_mass,
        reference.multipliers,
    )
    np.testing.assert_array_equal(deck.sections.rows(), reference.sections.rows())
    assert deck.support is not None and deck.support.wires is not None
    assert deck.support.wires.node_attach == (6, 10)


def test_a_tow_support_2_deck_reads_its_platform_without_wires(tmp_path: Path) -> None:
    bmi, _ = _copy(tmp_path, CERTTEST / "OC3Hywind.bmi")
    _sub(bmi, 51, "1 ", "2 ")
    lines = bmi.read_text(encoding="utf-8").split("\n")
    bmi.write_text("\n".join(lines[:90]), encoding="utf-8")  # no wire block
    deck = read_bmodes(bmi)
    assert deck.support is not None and deck.support.layout == "platform" and deck.support.wires is None
    assert deck.support.platform is not None and deck.support.platform.mass_pform == 7466.33e3


def test_a_distributed_stiffness_with_its_count(tmp_path: Path) -> None:
    bmi, _ = _copy(tmp_path, CERTTEST / "OC3Hywind.bmi")
    _sub(bmi, 88, "0 ", "37 ")
    p = read_bmodes(bmi).support.platform  # type: ignore[union-attr]
    assert p is not None and p.z_distr_k.size == 37 and p.z_distr_k[-1] == 36.0
    assert (p.distr_k[0], p.distr_k[1], p.distr_k[-1]) == (595318000.0, 1165208000.0, 1156000.0)  # line 90


# --- mistakes: each one InvalidInputError naming the file and the line -------------------------------


def test_a_truncated_deck_names_its_last_line_and_what_was_expected(tmp_path: Path) -> None:
    bmi, _ = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    lines = bmi.read_text(encoding="utf-8").split("\n")
    bmi.write_text("\n".join(lines[:22]) + "\n", encoding="utf-8")  # ends with ixx_tip
    assert "iyy_tip" in _refused(bmi, bmi, 22)
    bmi.write_text("\n".join(lines[:47]) + "\n", encoding="utf-8")  # ends with the el_loc comment
    assert "el_loc" in _refused(bmi, bmi, 47)


def test_a_truncated_section_file_is_short_of_n_secs(tmp_path: Path) -> None:
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    section.write_text("\n".join(section.read_text(encoding="utf-8").split("\n")[:15]) + "\n", encoding="utf-8")
    assert "has 10" in _refused(bmi, section, 2)  # rows on lines 6-15


def test_a_row_of_12_columns(tmp_path: Path) -> None:
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _sub(section, 10, "   0.0", "")
    assert "13 numbers" in _refused(bmi, section, 10)


def test_a_row_of_14_columns(tmp_path: Path) -> None:
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _sub(section, 10, "    0.0", "    0.0  0.0")
    assert "this row has 14" in _refused(bmi, section, 10)


def test_span_stations_that_do_not_increase(tmp_path: Path) -> None:
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _sub(section, 9, "0.10526", "0.05000")  # below 0.05263 on line 8
    assert "sec_loc" in _refused(bmi, section, 9)


@pytest.mark.parametrize(
    ("line", "old", "new"), [(26, "1.00000", "1.20000"), (6, "0.00000", "-0.1000"), (26, "1.00000", "0.99000")]
)
def test_span_stations_outside_0_to_1(tmp_path: Path, line: int, old: str, new: str) -> None:
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _sub(section, line, old, new)
    assert "sec_loc" in _refused(bmi, section, line)


@pytest.mark.parametrize(
    ("old", "new", "column"),
    [("343.81E+06", "-343.81E+06", "tor_stff"), ("1020.62E+06", "0.0", "flp_stff"),
     ("2611.3E+06", "-1.0", "axial_stff"), ("181.672", "-181.67", "mass_den"), ("68.241", "-68.24", "flp_iner")],
)  # fmt: skip
def test_a_negative_or_zero_property(tmp_path: Path, old: str, new: str, column: str) -> None:
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _sub(section, 8, old, new)
    assert column in _refused(bmi, section, 8)


def test_a_blade_offset_longer_than_the_blade(tmp_path: Path) -> None:
    """The flexible length of Test01 is radius − hub_rad = 35 − 1.75 = 33.25 m."""
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _sub(section, 12, "0.188 ", "33.00 ")
    assert read_bmodes(bmi).sections.cg_offset[6] == 33.0
    _sub(section, 12, "33.00 ", "33.50 ")
    assert "33.25" in _refused(bmi, section, 12)
    _sub(section, 12, "33.50 ", "0.188 ")
    _sub(section, 14, "0.005 ", "-34.0 ")  # sc_offst
    assert "sc_offst" in _refused(bmi, section, 14)


def test_a_tower_offset_longer_than_the_flexible_tower(tmp_path: Path) -> None:
    """OC3 Hywind: radius 87.6 m above MSL, draft −10 m (the base 10 m above MSL), hub_rad 0: 77.6 m."""
    bmi, section = _copy(tmp_path, CERTTEST / "OC3Hywind.bmi")
    _sub(section, 6, "0.0       0.0      0.0", "0.0       0.0      77.0")  # tc_offst of the base row
    assert read_bmodes(bmi).sections.tc_offset[0] == 77.0
    _sub(section, 6, "77.0", "78.0")
    assert "77.6" in _refused(bmi, section, 6)


@pytest.mark.parametrize("value", ["0", "4", "5", "-1"])
def test_an_unknown_hub_conn(tmp_path: Path, value: str) -> None:
    bmi, _ = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _sub(bmi, 13, "1 ", f"{value} ")
    assert "hub_conn" in _refused(bmi, bmi, 13)


@pytest.mark.parametrize(("count", "expect"), [("22", "has 21"), ("20", "line 26 is a row too")])
def test_n_secs_that_does_not_count_the_rows(tmp_path: Path, count: str, expect: str) -> None:
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _sub(section, 2, "21 ", f"{count} ")
    assert expect in _refused(bmi, section, 2)


def test_non_numeric_values(tmp_path: Path) -> None:
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _sub(bmi, 9, "35.0 ", "35.0x ")
    assert "radius" in _refused(bmi, bmi, 9)
    _sub(bmi, 9, "35.0x ", "35.0 ")
    _sub(bmi, 46, "12 ", "12.0 ")  # nselt: an integer read
    assert "no decimal point" in _refused(bmi, bmi, 46)
    _sub(bmi, 46, "12.0 ", "12 ")
    _sub(section, 7, "180.333", "180.3e3x")
    assert "mass_den" in _refused(bmi, section, 7)
    _sub(section, 7, "180.3e3x", "180.333")
    _sub(section, 2, "21 ", "21.0 ")
    assert "n_secs" in _refused(bmi, section, 2)


def test_a_missing_section_file_names_the_line_of_the_deck(tmp_path: Path) -> None:
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    section.unlink()
    assert "sec_props_file" in _refused(bmi, bmi, 31)


@pytest.mark.parametrize(
    ("text", "expect"),
    [("0.1  0.16  0.24  0.32  0.40  0.48  0.56  0.64  0.72  0.80  0.90  0.95  1.0", "from 0 to 1"),
     ("0.  0.08  0.16  0.24  0.32  0.40  0.48  0.56  0.64  0.72  0.80  0.90  0.95", "from 0 to 1"),
     ("0.  0.08  0.16  0.32  0.24  0.40  0.48  0.56  0.64  0.72  0.80  0.90  1.0", "increase")],
)  # fmt: skip
def test_el_loc_from_0_to_1_increasing(tmp_path: Path, text: str, expect: str) -> None:
    bmi, _ = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _edit(bmi, 48, text)
    assert expect in _refused(bmi, bmi, 48)


@pytest.mark.parametrize(("nselt", "expect"), [("11", "has more"), ("13", "END")])
def test_nselt_that_does_not_count_el_loc(tmp_path: Path, nselt: str, expect: str) -> None:
    """nselt 11 leaves a 13th boundary on the line; nselt 13 makes the read run on to line 50."""
    bmi, _ = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _sub(bmi, 46, "12 ", f"{nselt} ")
    assert expect in _refused(bmi, bmi, 48)


def test_tower_support_mistakes(tmp_path: Path) -> None:
    bmi, _ = _copy(tmp_path, CERTTEST / "Test04_wires_supported_tower.bmi")
    _sub(bmi, 51, "1 ", "3 ")
    assert "tow_support" in _refused(bmi, bmi, 51)
    _sub(bmi, 51, "3 ", "1 ")
    _sub(bmi, 55, "6 10", "6 14")  # node 14 > nselt + 1 = 13
    assert "node_attach" in _refused(bmi, bmi, 55)
    _sub(bmi, 55, "6 14", "6 10")
    _sub(bmi, 53, "2 ", "3 ")  # three attachments, but two numbers on each line
    assert "n_wires" in _refused(bmi, bmi, 54)
    _sub(bmi, 53, "3 ", "2 ")
    _sub(bmi, 57, "45. 30.", "45. 95.")
    assert "th_wire" in _refused(bmi, bmi, 57)


def test_a_matrix_row_short_of_six(tmp_path: Path) -> None:
    bmi, _ = _copy(tmp_path, CERTTEST / "OC3Hywind.bmi")
    _edit(bmi, 61, "7759111.62500	0.00000	0.00000	0.00000	-483140617.50000")
    assert "hydro_M" in _refused(bmi, bmi, 61)


def _padded(path: Path) -> int:
    """Pad ``path`` past 16 MiB with 1024-byte comment lines; the line holding its 16 MiB + 1st byte."""
    data = path.read_bytes()
    pad = (b"!" * 1023 + b"\n") * (17 * MiB // 1024)
    path.write_bytes(data + pad)
    return data.count(b"\n") + (16 * MiB - len(data)) // 1024 + 1


def test_a_file_larger_than_16_mib(tmp_path: Path) -> None:
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    original = bmi.read_bytes()
    assert "16 MiB" in _refused(bmi, bmi, _padded(bmi))
    bmi.write_bytes(original)
    assert "16 MiB" in _refused(bmi, section, _padded(section))


def test_bytes_that_are_not_utf8(tmp_path: Path) -> None:
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    original = bmi.read_bytes()
    bmi.write_bytes(original.replace(b"Sample non-uniform blade", "Sample blade, caf\u00e9".encode("latin-1")))
    assert "UTF-8" in _refused(bmi, bmi, 2)
    bmi.write_bytes(original)
    section.write_bytes(section.read_bytes().replace(b"0.21053", b"0.2105\xff"))
    assert "UTF-8" in _refused(bmi, section, 11)


def test_a_missing_deck_names_the_option() -> None:
    with pytest.raises(InvalidInputError) as info:
        read_bmodes(DATA / "no such deck.bmi")
    assert info.value.field == "--bmi"


def test_a_line_too_many_is_read_where_bmodes_reads_it(tmp_path: Path) -> None:
    """BModes takes the blank and comment lines by position: a second blank line before the tip-mass
    block makes it read the block's comment line (19) as tip_mass."""
    bmi, _ = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    _edit(bmi, 17, "\n")
    assert "a line missing, or one too many" in _refused(bmi, bmi, 19)


def test_an_unquoted_name_ends_at_a_slash_as_fortran_reads_it(tmp_path: Path) -> None:
    bmi, section = _copy(tmp_path, CERTTEST / "Test01_nonunif_blade.bmi")
    (tmp_path / "sub").mkdir()
    section.rename(tmp_path / "sub" / section.name)
    _sub(bmi, 31, "'blade_sec_props.dat'", "sub/blade_sec_props.dat")
    assert "quote the name" in _refused(bmi, bmi, 31)
    _sub(bmi, 31, "sub/blade_sec_props.dat", "'sub/blade_sec_props.dat'")
    assert read_bmodes(bmi).sections.n_secs == 21
