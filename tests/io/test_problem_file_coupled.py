"""Coupled blades (torsion, extension, offsets) in every problem-file form: the dimensionless
TOML, the SI TOML and the SI CSV table give the same beam, ends and frequencies; their end
springs on the twist and the axial motion and the end bodies' torsional inertia read the same
in both unit systems; and bad coupled input is refused with one ``error:`` line naming it."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from conftest import assert_cli_rejects
from pretwist import natural_frequencies
from pretwist.cli import main
from pretwist.errors import InvalidInputError
from pretwist.io.problem_file import load_problem

# A tapered, twisted blade of 7.3 m, tabulated at five stations: nothing here is 1, so a
# missing or doubled factor of L, EI_ref or m_ref shows.
L = 7.3
X = [0.0, 1.5, 3.65, 5.2, L]
SI = {
    "EI1": [2.3e6, 1.9e6, 1.4e6, 1.0e6, 0.6e6],
    "EI2": [9.1e6, 8.0e6, 6.0e6, 4.1e6, 2.2e6],
    "mass": [41.0, 37.0, 30.0, 24.0, 18.0],
    "twist": [0.3, 0.22, 0.12, 0.05, 0.0],
    "GJ": [3.7e5, 3.0e5, 2.2e5, 1.5e5, 0.9e5],
    "EA": [5.3e8, 4.8e8, 4.0e8, 3.1e8, 2.4e8],
    "flap_inertia": [1.2, 1.0, 0.8, 0.6, 0.4],
    "edge_inertia": [2.5, 2.2, 1.8, 1.3, 0.9],
    "inertial_twist": [0.32, 0.24, 0.13, 0.06, 0.01],
    "cg_offset": [0.05, 0.04, 0.03, 0.02, 0.01],
    "tension_offset": [0.02, 0.015, 0.01, 0.008, 0.005],
}
EI_REF, M_REF = SI["EI1"][0], SI["mass"][0]
#: tip springs on the twist [N m/rad] and on the axial motion [N/m], and a tip body [kg, kg m^2]
K_TORSION, K_AXIAL, TIP_MASS, TIP_INERTIA, TIP_TORSION = 2.0e4, 1.0e6, 3.0, 0.1, 0.4
#: SI name -> (dimensionless key, factor SI -> dimensionless)
DIMENSIONLESS = {
    "EI1": ("B1", 1 / EI_REF), "EI2": ("B2", 1 / EI_REF), "mass": ("M", 1 / M_REF), "twist": ("twist", 1.0),
    "GJ": ("torsion", 1 / EI_REF), "EA": ("axial", L**2 / EI_REF),
    "flap_inertia": ("flap_inertia", 1 / (M_REF * L**2)), "edge_inertia": ("edge_inertia", 1 / (M_REF * L**2)),
    "inertial_twist": ("inertial_twist", 1.0), "cg_offset": ("cg_offset", 1 / L),
    "tension_offset": ("tension_offset", 1 / L),
}  # fmt: skip
COUPLED_LAWS = ("torsion", "axial", "flap_inertia", "edge_inertia", "inertial_twist", "cg_offset", "tension_offset")


def toml_list(values) -> str:
    return "[" + ", ".join(repr(float(v)) for v in values) + "]"


def dimensionless_beam() -> dict[str, str]:
    """The blade's [beam] keys in the dimensionless units, as TOML values."""
    xi = [x / L for x in X]
    xi[-1] = 1.0
    out = {}
    for name, values in SI.items():
        key, factor = DIMENSIONLESS[name]
        out[key] = f"{{ xi = {toml_list(xi)}, value = {toml_list(np.array(values) * factor)} }}"
    return out


def dimensionless_ends() -> dict[str, str]:
    return {
        "left": '"clamped"', "right": '"free"',
        "torsion": f"[inf, {K_TORSION * L / EI_REF!r}]", "axial": f"[inf, {K_AXIAL * L**3 / EI_REF!r}]",
    }  # fmt: skip


def dimensionless_mass() -> dict[str, str]:
    return {
        "at": '"tip"', "mass": repr(TIP_MASS / (M_REF * L)), "inertia": repr(TIP_INERTIA / (M_REF * L**3)),
        "inertia_torsion": repr(TIP_TORSION / (M_REF * L**3)),
    }  # fmt: skip


def dimensionless_text(beam: dict | None = None, ends: dict | None = None, mass: dict | None = None) -> str:
    """The dimensionless file, with the keys of ``beam``, ``ends`` and ``mass`` replaced (None drops one)."""
    rows = []
    for header, table, changes in (
        ("[beam]", dimensionless_beam(), beam), ("[ends]", dimensionless_ends(), ends),
        ("[[ends.mass]]", dimensionless_mass(), mass),
    ):  # fmt: skip
        table.update(changes or {})
        rows += [header, *(f"{k} = {v}" for k, v in table.items() if v is not None)]
    return "\n".join(rows) + "\n"


SI_ENDS = f"""[ends]
left = "clamped"
right = "free"
torsion = [inf, {K_TORSION!r}]
[ends.tip]
axial = {K_AXIAL!r}
[[ends.mass]]
at = "tip"
mass = {TIP_MASS!r}
inertia = {TIP_INERTIA!r}
inertia_torsion = {TIP_TORSION!r}
"""


def si_text() -> str:
    rows = ["[beam]", 'units = "SI"', f"length = {L!r}"]
    rows += [f"{name} = {{ x = {toml_list(X)}, value = {toml_list(values)} }}" for name, values in SI.items()]
    return "\n".join(rows) + "\n" + SI_ENDS


CSV_UNITS = {
    "EI1": "N m^2", "EI2": "N m^2", "mass": "kg/m", "twist": "rad", "GJ": "N m^2", "EA": "N",
    "flap_inertia": "kg m", "edge_inertia": "kg m", "inertial_twist": "rad", "cg_offset": "m", "tension_offset": "m",
}  # fmt: skip


def csv_text(columns: dict | None = None) -> str:
    columns = SI if columns is None else columns
    header = ",".join(["x [m]", *(f"{name} [{CSV_UNITS[name]}]" for name in columns)])
    rows = [",".join(repr(float(v)) for v in [x, *(columns[name][k] for name in columns)]) for k, x in enumerate(X)]
    return header + "\n" + "\n".join(rows) + "\n"


def csv_problem(tmp_path: Path, csv: str, extra: str = "", ends: str = SI_ENDS) -> Path:
    (tmp_path / "blade.csv").write_text(csv)
    path = tmp_path / "csv_blade.toml"
    path.write_text(f'[beam]\nunits = "SI"\nlength = {L!r}\ntable = "blade.csv"\n{extra}' + ends)
    return path


@pytest.fixture
def forms(tmp_path: Path) -> dict[str, Path]:
    """The one blade as a dimensionless file, an SI TOML file and an SI CSV table."""
    paths = {"dimensionless": tmp_path / "dimensionless.toml", "si": tmp_path / "si.toml"}
    paths["dimensionless"].write_text(dimensionless_text())
    paths["si"].write_text(si_text())
    paths["csv"] = csv_problem(tmp_path, csv_text())
    return paths


STATIONS = np.unique(np.concatenate([np.linspace(0.0, 1.0, 41), np.array(X) / L]))


def beam_values(beam) -> dict[str, np.ndarray]:
    values = {name: getattr(beam, name)(STATIONS) for name in ("B1", "B2", "M", "twist")}
    values.update({name: law(STATIONS) for name, law in beam.coupled.laws.items()})
    return values


def test_the_three_forms_of_a_coupled_blade_give_one_beam_and_the_same_frequencies(forms):
    problems = {name: load_problem(path) for name, path in forms.items()}
    reference = problems["dimensionless"]
    assert sorted(reference.beam.coupled.laws) == sorted(COUPLED_LAWS)
    expected = beam_values(reference.beam)
    lam = natural_frequencies(reference.beam, reference.ends, 6).frequencies
    worst = 0.0
    for name in ("si", "csv"):
        p = problems[name]
        got = beam_values(p.beam)
        assert sorted(got) == sorted(expected)
        for law, value in expected.items():
            np.testing.assert_allclose(got[law], value, rtol=1e-12, atol=1e-15, err_msg=f"{name}: {law}")
        # the springs and the tip body, scaled by the same references
        assert p.ends.beta == reference.ends.beta
        for pair in ("torsion", "axial"):
            np.testing.assert_allclose(getattr(p.ends, pair), getattr(reference.ends, pair), rtol=1e-13)
        (body,), (ref_body,) = p.beam.end_masses, reference.beam.end_masses
        for q in ("mass", "inertia_W", "inertia_V", "inertia_torsion"):
            assert getattr(body, q) == pytest.approx(getattr(ref_body, q), rel=1e-13)
        other = natural_frequencies(p.beam, p.ends, 6).frequencies
        np.testing.assert_allclose(other, lam, rtol=1e-12, err_msg=name)
        worst = max(worst, float(np.max(np.abs(other / lam - 1))))
    assert reference.ends.torsion == (math.inf, pytest.approx(K_TORSION * L / EI_REF, rel=1e-15))
    assert reference.beam.end_masses[0].inertia_torsion == pytest.approx(TIP_TORSION / (M_REF * L**3), rel=1e-15)
    assert worst < 1e-12


def test_coupled_expressions_read_alike_in_both_unit_systems(tmp_path):
    """Laws as expressions: the SI file's ``x`` in metres is the dimensionless file's ``L xi``."""
    si = {"GJ": "3.7e5*(1 - 0.06*x)", "EA": "5.3e8*(1 - 0.05*x)", "flap_inertia": "1.2 - 0.1*x",
          "edge_inertia": "2.5*exp(-0.1*x)", "inertial_twist": "0.3*(1 - x/7.3)", "cg_offset": "0.05 - 0.005*x",
          "tension_offset": "0.02*cos(x)"}  # fmt: skip
    dimensionless = {
        "torsion": f"3.7e5*(1 - 0.06*({L}*xi))/{EI_REF}", "axial": f"5.3e8*(1 - 0.05*({L}*xi))*{L}**2/{EI_REF}",
        "flap_inertia": f"(1.2 - 0.1*({L}*xi))/({M_REF}*{L}**2)",
        "edge_inertia": f"2.5*exp(-0.1*({L}*xi))/({M_REF}*{L}**2)", "inertial_twist": "0.3*(1 - xi)",
        "cg_offset": f"(0.05 - 0.005*({L}*xi))/{L}", "tension_offset": f"0.02*cos({L}*xi)/{L}",
    }  # fmt: skip
    bending_si = 'EI1 = 2.3e6\nEI2 = "9.1e6*(1 - 0.05*x)"\nmass = 41.0\ntwist = "0.04*x"\n'
    bending = f'B1 = 1.0\nB2 = "9.1e6*(1 - 0.05*({L}*xi))/{EI_REF}"\ntwist = "0.04*{L}*xi"\n'
    ends = '[ends]\nleft = "clamped"\nright = "free"\n'
    (tmp_path / "si.toml").write_text(
        f'[beam]\nunits = "SI"\nlength = {L}\n{bending_si}' + "".join(f'{k} = "{v}"\n' for k, v in si.items()) + ends
    )
    (tmp_path / "d.toml").write_text(
        f"[beam]\n{bending}" + "".join(f'{k} = "{v}"\n' for k, v in dimensionless.items()) + ends
    )
    a, b = load_problem(tmp_path / "si.toml"), load_problem(tmp_path / "d.toml")
    for law, value in beam_values(b.beam).items():
        np.testing.assert_allclose(beam_values(a.beam)[law], value, rtol=1e-13, atol=1e-16, err_msg=law)
    np.testing.assert_allclose(
        natural_frequencies(a.beam, a.ends, 6).frequencies, natural_frequencies(b.beam, b.ends, 6).frequencies,
        rtol=1e-12,
    )  # fmt: skip


@pytest.mark.parametrize("form", ["dimensionless", "si", "csv"])
def test_modes_runs_on_every_form_and_labels_a_torsion_mode(forms, form, capsys):
    assert main(["modes", str(forms[form]), "--count", "6", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert "torsion 1" in data["labels"], data["labels"]
    assert len(data["frequencies"]) == 6


def test_a_named_spring_sets_one_end_and_the_other_keeps_its_default(tmp_path):
    """SI ``[ends.root] torsion``: the tip's twist stays free (its translations are), the root's as given."""
    text = si_text().replace(SI_ENDS, '[ends]\nleft = "clamped"\nright = "free"\n[ends.root]\ntorsion = 5e6\n')
    path = tmp_path / "named.toml"
    path.write_text(text)
    ends = load_problem(path).ends
    assert ends.torsion == (pytest.approx(5e6 * L / EI_REF, rel=1e-15), 0.0)
    assert ends.axial is None and ends.axial_springs == (math.inf, 0.0)


def rejects(capsys, path: Path, field: str) -> str:
    """``pretwist modes PATH``: status 2, nothing on stdout, one ``error:`` line naming ``field``."""
    assert main(["modes", str(path)]) == 2
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert out == "" and len(lines) == 1 and lines[0].startswith("error:") and field in lines[0], err
    return lines[0]


def negated_torsion() -> str:
    return dimensionless_beam()["torsion"].replace("value = [", "value = [-")


DIMENSIONLESS_CASES = {
    "negative torsion": ({"beam": {"torsion": negated_torsion()}}, "beam.torsion", "positive"),
    "an unknown key": ({"beam": {"torsion_stiffness": "1.0"}}, "beam.torsion_stiffness", "unknown key"),
    "axial without torsion": ({"beam": {"torsion": None}}, "beam.torsion", "needs torsion (GJ/EI_ref)"),
    "an offset beyond the span": ({"beam": {"cg_offset": "1.5"}}, "beam.cg_offset", "within +-1 of the span"),
    "one torsion spring": ({"ends": {"torsion": "[0.5]"}}, "ends.torsion", "[root, tip]"),
    "a negative axial spring": ({"ends": {"axial": "[-1.0, 0.0]"}}, "ends.axial[1]", "[0, inf]"),
    "an unknown end key": ({"ends": {"twist": "[inf, 0.0]"}}, "ends.twist", "unknown key"),
    "an unknown end-mass key": ({"mass": {"inertia_phi": "0.1"}}, "ends.mass[1].inertia_phi", "unknown key"),
    "a negative end-body inertia": ({"mass": {"inertia_torsion": "-0.1"}}, "ends.mass[1].inertia_torsion", ">= 0"),
    "fixed-frame rigidities": (
        {"beam": {"B1": None, "B2": None, "twist": None, "Byy": "1.0", "Bzz": "4.0"}},
        "beam.torsion",
        "principal",
    ),
}


@pytest.mark.parametrize("case", sorted(DIMENSIONLESS_CASES))
def test_bad_dimensionless_coupled_input_is_refused_with_one_line(tmp_path, capsys, case):
    changes, field, allowed = DIMENSIONLESS_CASES[case]
    path = tmp_path / "bad.toml"
    path.write_text(dimensionless_text(**changes))
    assert allowed in rejects(capsys, path, field)


BENDING = "[beam]\nB1 = 1.0\nB2 = 4.0\n"


@pytest.mark.parametrize(
    "ends, field",
    [
        ('[ends]\nleft = "clamped"\nright = "free"\ntorsion = [inf, 1.0]\n', "ends.torsion"),
        ('[ends]\nleft = "clamped"\nright = "free"\n[[ends.mass]]\nat = "tip"\ninertia_torsion = 0.1\n',
         "ends.mass[1].inertia_torsion"),
    ],
)  # fmt: skip
def test_springs_and_inertia_on_a_twist_the_beam_has_not_are_refused(tmp_path, capsys, ends, field):
    path = tmp_path / "bending.toml"
    path.write_text(BENDING + ends)
    assert "twists" in rejects(capsys, path, field)


def test_an_axial_spring_needs_an_axial_rigidity(tmp_path, capsys):
    path = tmp_path / "inextensible.toml"
    path.write_text(dimensionless_text(beam={"axial": None}))
    assert "stretches" in rejects(capsys, path, "ends.axial")


def bad_csv(name: str, index: int, value: float) -> dict:
    columns = {k: list(v) for k, v in SI.items()}
    columns[name][index] = value
    return columns


CSV_CASES = {
    "negative GJ": (csv_text(bad_csv("GJ", 2, -2.2e5)), ":4", "GJ: a positive value"),
    "an unknown column": (csv_text().replace("GJ [N m^2]", "GJx [N m^2]"), ":1", "a known column name"),
    "EA without GJ": (csv_text({k: v for k, v in SI.items() if k != "GJ"}), ":EA", "without GJ"),
    "an offset beyond the span": (csv_text(bad_csv("cg_offset", 1, 9.0)), ":3", "within +-7.3 m"),
    "a negative inertia": (csv_text(bad_csv("edge_inertia", 4, -0.1)), ":6", "edge_inertia: a value >= 0"),
    "a unit of EA": (csv_text().replace("EA [N]", "EA [N m]"), ":1", "a unit of EA"),
    "inertial twist in degrees": (csv_text(bad_csv("inertial_twist", 0, 18.0)), ":inertial_twist", "degrees"),
}


@pytest.mark.parametrize("case", sorted(CSV_CASES))
def test_bad_coupled_csv_columns_are_refused_with_one_line(tmp_path, capsys, case):
    csv, where, allowed = CSV_CASES[case]
    line = rejects(capsys, csv_problem(tmp_path, csv), f"blade.csv{where}")
    assert allowed in line


def test_a_csv_column_and_a_key_make_one_coupled_set(tmp_path):
    """GJ as a key of [beam] and the rest as columns: the same beam as all in the table."""
    columns = {k: v for k, v in SI.items() if k != "GJ"}
    gj = f"GJ = {{ x = {toml_list(X)}, value = {toml_list(SI['GJ'])} }}\n"
    split = load_problem(csv_problem(tmp_path, csv_text(columns), extra=gj))
    (tmp_path / "whole").mkdir()
    whole = load_problem(csv_problem(tmp_path / "whole", csv_text()))
    for law, value in beam_values(whole.beam).items():
        np.testing.assert_array_equal(beam_values(split.beam)[law], value)


def test_si_ends_refuse_unknown_keys_beside_beta(tmp_path):
    """An SI [ends] with beta = [...] used to pass any other key unread."""
    path = tmp_path / "typo.toml"
    path.write_text(
        '[beam]\nunits = "SI"\nlength = 2.0\nEI1 = 4e4\nEI2 = 1e5\nmass = 10.0\n'
        "[ends]\nbeta = [inf, inf, inf, inf, 0, 0, 0, 0]\ntorsoin = [inf, 0]\n"
    )
    with pytest.raises(InvalidInputError, match=r"ends\.torsoin"):
        load_problem(path)


def test_a_bad_coupled_csv_exits_2_from_a_fresh_process(tmp_path):
    assert_cli_rejects(["modes", str(csv_problem(tmp_path, CSV_CASES["EA without GJ"][0]))], "blade.csv:EA")


def test_an_end_body_with_offsets_and_products_in_both_unit_systems(tmp_path):
    """[[ends.mass]] offset and products: the SI file (m, kg m^2) and the dimensionless one give
    the same body and the same frequencies; a bad triple and a tensor no body has are refused by key."""
    offset_m, products_si = (0.2, 0.08, -0.05), (0.01, -0.02, 0.015)
    j = M_REF * L**3
    dimensionless = tmp_path / "d.toml"
    dimensionless.write_text(dimensionless_text(mass={
        "offset": toml_list(np.array(offset_m) / L), "products": toml_list(np.array(products_si) / j)}))  # fmt: skip
    si = tmp_path / "si.toml"
    si.write_text(si_text() + f"offset = {toml_list(offset_m)}\nproducts = {toml_list(products_si)}\n")
    problems = [load_problem(path) for path in (dimensionless, si)]
    bodies = [problem.beam.end_masses[0] for problem in problems]
    assert bodies[0].offset == pytest.approx(bodies[1].offset, rel=1e-14)
    assert bodies[0].offset == pytest.approx(tuple(np.array(offset_m) / L), rel=1e-14)
    assert bodies[0].products == pytest.approx(bodies[1].products, rel=1e-14)
    frequencies = [natural_frequencies(p.beam, p.ends, 6).frequencies for p in problems]
    np.testing.assert_allclose(frequencies[0], frequencies[1], rtol=1e-12)
    for path, bad, allowed in ((dimensionless, "offset = [0.05, 0.02]", "three finite numbers"),
                               (si, "products = [0.0, 50.0, 0.0]", "inertia tensor")):  # fmt: skip
        key = bad.split(" ")[0]
        lines = path.read_text(encoding="utf-8").splitlines()
        path.write_text("\n".join(bad if line.startswith(key) else line for line in lines) + "\n", encoding="utf-8")
        with pytest.raises(InvalidInputError, match=allowed) as refused:
            load_problem(path)
        assert refused.value.field == f"ends.mass[1].{key}"


def test_several_turns_of_twist_in_degrees(tmp_path):
    """twist_deg = 1080 x/L (three turns) is read as given; only a twist in radians above 2π is
    taken for degrees by mistake and refused."""
    text = '[beam]\nunits = "SI"\nlength = 10.0\nEI1 = 1.0e5\nEI2 = 1.0e9\nmass = 50.0\n{twist}\n'
    text += '[ends]\nleft = "clamped"\nright = "free"\n'
    path = tmp_path / "turns.toml"
    path.write_text(text.format(twist='twist_deg = "1080*x/10"'))
    beam = load_problem(path).beam
    assert beam.twist is not None and float(beam.twist(np.array([1.0]))[0]) == pytest.approx(6 * math.pi, rel=1e-14)
    path.write_text(text.format(twist='twist = "18.85*x/10"'))
    with pytest.raises(InvalidInputError, match="look like degrees"):
        load_problem(path)


@pytest.mark.parametrize(
    "old, new, field, value",
    [
        (f"GJ = {{ x = {toml_list(X)}", f"GJ = {{ x = {toml_list(X)}, value = [-5e6, 1, 1, 1, 1] }}\nX", "beam.GJ",
         "-5e+06 at x = 0 m"),
        ("inertia_torsion = ", "offset = [30.0, 0.0, 0.0]\ninertia_torsion = ", "ends.mass[1].offset",
         [30.0, 0.0, 0.0]),
        ("inertia_torsion = ", "products = [2000.0, 0.0, 0.0]\ninertia_torsion = ", "ends.mass[1].products",
         [2000.0, 0.0, 0.0]),
    ],
)  # fmt: skip
def test_si_refusals_quote_the_value_as_written(tmp_path, old, new, field, value):
    """In SI the refusal names the key and the value in the file's units (N m², m, kg m²), not
    the dimensionless law it becomes."""
    text = si_text()
    if new.endswith("\nX"):  # replace the whole GJ line
        lines = [new[:-2] if line.startswith(old) else line for line in text.splitlines()]
        text = "\n".join(lines) + "\n"
    else:
        text = text.replace(old, new, 1)
    path = tmp_path / "si.toml"
    path.write_text(text)
    with pytest.raises(InvalidInputError) as refused:
        load_problem(path)
    assert (refused.value.field, refused.value.value) == (field, value)
