"""Blades in their own units (issue 10): SI problem files, CSV tables, ElastoDyn files, Hz,
flap/edge labels and ElastoDyn polynomials, each against an independent reference."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.optimize

from nrel_blade import DATA, MAIN, nrel_columns
from pretwist import Beam, Ends, natural_frequencies
from pretwist.cli import main
from pretwist.io.elastodyn import blade_beam, mode_polynomial, read_blade_file, read_main_file
from pretwist.io.polynomials import FIT_STATIONS
from pretwist.solvers.identification import flap_fractions, mode_labels

CANTILEVER = Ends.from_restraints(left="clamped", right="free")
# cantilever roots βL of cos βL cosh βL = −1
ROOTS = (1.875104068711961, 4.694091132974175, 7.854757438237613)


def _run(argv: list[str], capsys) -> tuple[int, str, str]:
    status = main(argv)
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def test_a_uniform_steel_cantilever_in_si_is_the_closed_form_in_hz(tmp_path, capsys) -> None:
    """E = 210 GPa, I1 = 2e-7, I2 = 8e-7 m^4, 7850 kg/m^3, 2e-3 m^2, L = 2 m:
    f = (βL)²/(2π) √(EI/(m L⁴)).  The same beam written dimensionless gives the same Λ."""
    path = tmp_path / "steel.toml"
    path.write_text(
        '[beam]\nunits = "SI"\nlength = 2.0\nE = 210e9\nI1 = 2.0e-7\nI2 = 8.0e-7\nrho = 7850.0\narea = 2.0e-3\n'
        '[ends]\nleft = "clamped"\nright = "free"\n'
    )
    status, out, _ = _run(["modes", str(path), "--count", "4", "--json", "--xi", "0,1"], capsys)
    assert status == 0
    result = json.loads(out)
    ei, m, length = 210e9 * 2e-7, 7850 * 2e-3, 2.0
    hz = [
        r**2 / (2 * math.pi) * math.sqrt(k * ei / (m * length**4))
        for r, k in ((ROOTS[0], 1), (ROOTS[0], 4), (ROOTS[1], 1), (ROOTS[1], 4))
    ]
    np.testing.assert_allclose(result["frequencies_hz"], hz, rtol=1e-10)
    assert result["labels"] == ["flap 1", "edge 1", "flap 2", "edge 2"]
    dimensionless = natural_frequencies(Beam.principal(B1=1.0, B2=4.0), CANTILEVER, 4)
    np.testing.assert_allclose(result["frequencies"], dimensionless.frequencies, rtol=1e-13)


def _tapered_flap_hz(
    e: float, rho: float, length: float, b0: float, h0: float, taper: float, count: int
) -> list[float]:
    """Independent: shoot (EI w'')'' = ω² ρA w in SI from the clamped root with solve_ivp and find
    the ω where the free tip's moment and shear vanish (the 2×2 determinant), by brentq."""

    def ei(x: float) -> float:
        s = 1 - taper * x / length
        return e * (b0 * s) * (h0 * s) ** 3 / 12

    def rho_a(x: float) -> float:
        s = 1 - taper * x / length
        return rho * b0 * h0 * s * s

    def determinant(omega: float) -> float:
        columns = []
        for start in ([0, 0, 1, 0], [0, 0, 0, 1]):  # w, w', M = EI w'', S = M'

            def rhs(x, y):
                return [y[1], y[2] / ei(x), y[3], omega**2 * rho_a(x) * y[0]]

            sol = scipy.integrate.solve_ivp(rhs, (0, length), start, rtol=1e-12, atol=1e-14, method="DOP853")
            columns.append(sol.y[2:, -1])
        return float(np.linalg.det(np.array(columns).T))

    grid = np.linspace(1.0, 600.0, 300)  # flap roots are tens of rad/s apart
    values = [determinant(w) for w in grid]
    roots = []
    for a, b, fa, fb in zip(grid[:-1], grid[1:], values[:-1], values[1:], strict=True):
        if fa * fb < 0:
            roots.append(scipy.optimize.brentq(determinant, a, b, xtol=1e-13, rtol=1e-14) / (2 * math.pi))
        if len(roots) == count:
            break
    return roots


def test_a_double_tapered_steel_cantilever_in_si_agrees_with_an_independent_solution(tmp_path, capsys) -> None:
    """Depth and width both taper linearly to half at the tip (b0 = 0.04, h0 = 0.02 m, L = 1.5 m):
    I1 = b h³/12, I2 = h b³/12, A = b h as expressions in x.  The flapwise frequencies in Hz
    against a shooting solution written in SI (solve_ivp, brentq), sharing no code."""
    path = tmp_path / "tapered.toml"
    s = "(1 - 0.5*x/1.5)"
    path.write_text(
        f'[beam]\nunits = "SI"\nlength = 1.5\nE = 210e9\nI1 = "0.04*{s}*(0.02*{s})**3/12"\n'
        f'I2 = "0.02*{s}*(0.04*{s})**3/12"\nrho = 7850.0\narea = "0.04*0.02*{s}**2"\n'
        '[ends]\nleft = "clamped"\nright = "free"\n'
    )
    status, out, _ = _run(["modes", str(path), "--count", "4", "--json", "--xi", "0,1"], capsys)
    assert status == 0
    result = json.loads(out)
    flap = [f for f, label in zip(result["frequencies_hz"], result["labels"], strict=True) if label.startswith("flap")]
    reference = _tapered_flap_hz(210e9, 7850.0, 1.5, 0.04, 0.02, 0.5, len(flap))
    np.testing.assert_allclose(flap, reference, rtol=1e-9)


def test_the_nrel_blade_from_elastodyn_and_from_csv_gives_the_same_frequencies(tmp_path, capsys) -> None:
    """The ElastoDyn main file (61.5 m, AdjBlMs applied) and a CSV of the same columns (mass times
    AdjBlMs) through an SI problem file; frequencies converge to 8 digits (Galerkin against the
    transfer method, which share no code)."""
    columns = nrel_columns()
    csv = tmp_path / "blade.csv"
    rows = ["BlFract,StrcTwst [deg],BMassDen [kg/m],FlpStff [N m^2],EdgStff [N m^2]"]
    rows += [
        ",".join(repr(float(columns[k][i])) for k in ("xi", "twist_deg", "mass", "flap", "edge")) for i in range(49)
    ]
    csv.write_text("\n".join(rows) + "\n")
    problem = tmp_path / "blade.toml"
    problem.write_text(
        '[beam]\nunits = "SI"\nlength = 61.5\ntable = "blade.csv"\n[ends]\nleft = "clamped"\nright = "free"\n'
    )
    status, out, _ = _run(["modes", str(problem), "--count", "6", "--json", "--xi", "0,1"], capsys)
    assert status == 0
    from_csv = json.loads(out)
    status, out, _ = _run(["modes", "--elastodyn", str(MAIN), "--count", "6", "--json", "--xi", "0,1"], capsys)
    assert status == 0
    from_elastodyn = json.loads(out)
    np.testing.assert_allclose(from_csv["frequencies_hz"], from_elastodyn["frequencies_hz"], rtol=1e-12)
    assert from_elastodyn["labels"][:3] == ["flap 1", "edge 1", "flap 2"]
    status, out, _ = _run(
        ["modes", "--elastodyn", str(MAIN), "--count", "3", "--json", "--xi", "0,1", "--method", "transfer"], capsys
    )
    np.testing.assert_allclose(json.loads(out)["frequencies_hz"], from_elastodyn["frequencies_hz"][:3], rtol=1e-8)
    # the file's AdjBlMs = 1.04536 is applied: without it every frequency is sqrt(1.04536) higher
    blade = read_blade_file(DATA)
    assert blade.adjust_mass == 1.04536 and read_main_file(MAIN).length == 61.5


def test_labels_are_exact_on_an_untwisted_blade() -> None:
    """Without twist the planes decouple: flap fractions are 0 or 1 to rounding."""
    beam, _ = blade_beam(read_blade_file(DATA), 61.5, twist=False)
    modes = natural_frequencies(beam, CANTILEVER, 8)
    fractions = flap_fractions(modes)
    assert np.all(np.minimum(fractions, 1 - fractions) <= 1e-12)
    assert mode_labels(fractions) == ["flap 1", "edge 1", "flap 2", "edge 2", "flap 3", "flap 4", "edge 3", "flap 5"]
    twisted, _ = blade_beam(read_blade_file(DATA), 61.5)
    f = flap_fractions(natural_frequencies(twisted, CANTILEVER, 3))
    assert 0.9 < f[0] < 1 - 1e-6 and 1e-6 < f[1] < 0.1  # the twist couples the planes a little


def test_polynomials_sum_to_one_and_reproduce_the_shape_to_their_residual() -> None:
    x = FIT_STATIONS
    coefficients, residual = mode_polynomial(x, 3 * x**2 - 2 * x**3 + 0.5 * x**6)  # exact in x^2..x^6
    np.testing.assert_allclose(coefficients, np.array([3, -2, 0, 0, 0.5]) / 1.5, atol=1e-13)
    assert residual <= 1e-13
    beam, _ = blade_beam(read_blade_file(DATA), 61.5, twist=False)
    modes = natural_frequencies(beam, CANTILEVER, 6)
    shapes = modes.shapes(x)
    for k, component in ((0, shapes.W), (1, shapes.V), (2, shapes.W)):
        c, r = mode_polynomial(x, component[k])
        assert abs(np.sum(c) - 1) <= 1e-13
        fitted = sum(ci * x ** (i + 2) for i, ci in enumerate(c))
        assert np.max(np.abs(fitted - component[k] / component[k][-1])) <= r * (1 + 1e-9)
        assert r < 1e-2  # a sixth-order polynomial holds a blade's low modes to under 1%


def test_elastodyn_out_changes_only_the_three_blocks_and_reads_back(tmp_path, capsys) -> None:
    out = tmp_path / "new.dat"
    status, text, _ = _run(["elastodyn", str(DATA), "--length", "61.5", "--out", str(out), "--json"], capsys)
    assert status == 0
    written = json.loads(text)["elastodyn"]
    old, new = DATA.read_text().splitlines(), out.read_text().splitlines()
    assert len(old) == len(new)
    changed = [k for k, (a, b) in enumerate(zip(old, new, strict=True)) if a != b]
    blade = read_blade_file(DATA)
    assert set(changed) <= {k for lines in blade.polynomial_lines.values() for k in lines}
    assert len(changed) == 15
    for k in changed:  # the label text is unchanged
        assert old[k].split()[1:] == new[k].split()[1:]
    back = read_blade_file(out)
    for block in ("BldFl1Sh", "BldFl2Sh", "BldEdgSh"):
        np.testing.assert_allclose(back.polynomials[block], written[block], rtol=1e-7, atol=1e-9)
        assert abs(sum(back.polynomials[block]) - 1) <= 1e-6
    np.testing.assert_array_equal(back.flap, blade.flap)


def _blade_lines() -> list[str]:
    return DATA.read_text().splitlines(keepends=True)


def _edited(tmp_path: Path, name: str, edit) -> Path:
    lines = _blade_lines()
    edit(lines)
    path = tmp_path / name
    path.write_text("".join(lines))
    return path


def _row(lines: list[str], station: int) -> int:
    header = next(k for k, line in enumerate(lines) if "BlFract" in line.split())
    return header + 2 + station


@pytest.mark.parametrize(
    ("case", "edit", "expected"),
    [
        (
            "decreasing",
            lambda ls: ls.__setitem__(
                _row(ls, 5), ls[_row(ls, 5)].replace("6.8290000E-02", "1.0000000E-02", 1)
            ),
            "BlFract must increase",
        ),
        (
            "negative",
            lambda ls: ls.__setitem__(
                _row(ls, 7), ls[_row(ls, 7)].replace("6.3095400E+09", "-6.3095400E+09")
            ),
            "FlpStff: a positive",
        ),
        (
            "missing column",
            lambda ls: ls.__setitem__(_row(ls, 0) - 2, ls[_row(ls, 0) - 2].replace("EdgStff", "Edge")),
            "EdgStff column",
        ),
        ("truncated", lambda ls: ls.__delitem__(slice(_row(ls, 30), None)), "station rows"),
    ],
)
def test_bad_blade_files_exit_2_naming_the_file_and_line(tmp_path, capsys, case, edit, expected) -> None:
    path = _edited(tmp_path, "bad.dat", edit)
    out = tmp_path / "new.dat"
    status, _, err = _run(["elastodyn", str(path), "--length", "61.5", "--out", str(out)], capsys)
    assert status == 2
    assert err.startswith(f"error: {path}:") and expected in err and err.count("\n") == 1
    assert not out.exists()  # nothing is written on failure
    status, _, err = _run(["modes", "--blade", str(path), "--length", "61.5"], capsys)
    assert status == 2 and str(path) in err


def test_a_main_file_naming_a_missing_blade_file_and_radians_that_look_like_degrees(tmp_path, capsys) -> None:
    main_file = tmp_path / "main.dat"
    main_file.write_text(MAIN.read_text())
    status, _, err = _run(["modes", "--elastodyn", str(main_file)], capsys)
    assert status == 2 and f"{main_file}:" in err and "BldFile(1)" in err
    columns = nrel_columns()
    csv = tmp_path / "blade.csv"
    rows = ["x [m],twist [rad],mass [kg/m],EI1 [N m^2],EI2 [N m^2]"]
    rows += [
        ",".join(
            repr(float(v))
            for v in (
                61.5 * columns["xi"][i],
                columns["twist_deg"][i],
                columns["mass"][i],
                columns["flap"][i],
                columns["edge"][i],
            )
        )
        for i in range(49)
    ]
    csv.write_text("\n".join(rows) + "\n")
    problem = tmp_path / "p.toml"
    problem.write_text(
        '[beam]\nunits = "SI"\nlength = 61.5\ntable = "blade.csv"\n[ends]\nleft = "clamped"\nright = "free"\n'
    )
    status, _, err = _run(["modes", str(problem)], capsys)
    assert status == 2 and "look like degrees" in err and "blade.csv" in err


def test_si_springs_by_name_are_scaled_by_the_reference_rigidity_and_length(tmp_path, capsys) -> None:
    """A root rotational spring k = 3e4 N m/rad and a translational one 2e6 N/m on a 2 m beam of
    EI1(0) = 4.2e4 N m²: β = k L/EI = 1.428..., β = k L³/EI = 380.95...; the SI file by name, the SI
    file by beta list, and the dimensionless beam with those β give the same frequencies."""
    ei, length = 210e9 * 2e-7, 2.0
    beam = '[beam]\nunits = "SI"\nlength = 2.0\nEI1 = 4.2e4\nEI2 = 1.68e5\nmass = 15.7\n'
    named = tmp_path / "named.toml"
    named.write_text(
        beam + '[ends]\nleft = "clamped"\nright = "free"\n[ends.root]\nflap_rotation = 3e4\nflap_translation = 2e6\n'
    )
    listed = tmp_path / "listed.toml"
    listed.write_text(beam + '[ends]\nbeta = [3e4, 2e6, "inf", "inf", 0, 0, 0, 0]\n')
    results = []
    for path in (named, listed):
        status, out, _ = _run(["modes", str(path), "--count", "4", "--json", "--xi", "0,1"], capsys)
        assert status == 0
        results.append(json.loads(out)["frequencies"])
    betas = [3e4 * length / ei, 2e6 * length**3 / ei, math.inf, math.inf, 0, 0, 0, 0]
    reference = natural_frequencies(Beam.principal(B1=1.0, B2=4.0, M=1.0), Ends.from_betas(betas), 4)
    np.testing.assert_allclose(results[0], reference.frequencies, rtol=1e-11)
    np.testing.assert_allclose(results[1], reference.frequencies, rtol=1e-11)


def test_modes_csv_and_aligned_text(tmp_path, capsys) -> None:
    """--csv writes every mode's shape on 101 stations with x in metres; text columns never run
    together (a negative number used to touch the previous column)."""
    csv = tmp_path / "shapes.csv"
    status, out, _ = _run(
        ["modes", "--blade", str(DATA), "--length", "61.5", "--count", "3", "--csv", str(csv)], capsys
    )
    assert status == 0
    lines = csv.read_text().splitlines()
    assert lines[0] == "mode,label,xi,x_m,W,V,slope_W,slope_V" and len(lines) == 1 + 3 * 101
    last = lines[101].split(",")
    assert last[:2] == ["1", "flap 1"] and float(last[3]) == pytest.approx(61.5)
    for line in out.splitlines():
        assert not __import__("re").search(r"\d-\d", line.replace("e-", "e_")), line
    assert "f (Hz)" in out and "flap 1" in out


SI_BEAM = '[beam]\nunits = "SI"\nlength = 2.0\nEI1 = 4.2e4\nEI2 = 1.68e5\nmass = 15.7\n'


def test_an_si_harmonic_tip_force_is_the_closed_form_in_metres(tmp_path, capsys) -> None:
    """100 N at the tip of the 2 m cantilever at 3 Hz: w(L) = F/(EI b³)(sin bL cosh bL − cos bL sinh bL)
    /(1 + cos bL cosh bL), b⁴ = m ω²/EI; the CLI answers in metres, with the station in metres."""
    path = tmp_path / "h.toml"
    path.write_text(
        SI_BEAM + '[ends]\nleft = "clamped"\nright = "free"\n[harmonic]\nfrequency_hz = 3.0\n'
        "[[harmonic.point]]\nat = 2.0\nP = 100.0\n"
    )
    status, out, _ = _run(["harmonic", str(path), "--xi", "0.5,1", "--json"], capsys)
    assert status == 0
    result = json.loads(out)
    ei, m, length, force, omega = 4.2e4, 15.7, 2.0, 100.0, 2 * math.pi * 3.0
    bl = (m * omega**2 / ei) ** 0.25 * length
    tip = (
        force
        * length**3
        / (ei * bl**3)
        * (math.sin(bl) * math.cosh(bl) - math.cos(bl) * math.sinh(bl))
        / (1 + math.cos(bl) * math.cosh(bl))
    )
    assert result["x"] == [1.0, 2.0] and result["frequency_hz"] == pytest.approx(3.0, rel=1e-14)
    assert result["W"][1] == pytest.approx(tip, rel=1e-10)


def test_an_si_transient_free_vibration_is_the_closed_form_in_seconds_and_metres(tmp_path, capsys) -> None:
    """Hinged-hinged, W0 = 0.01 sin(πx/L) m: w = 0.01 sin(πx/L) cos(ω1 t), ω1 = (π/L)² √(EI/m);
    --tau is in seconds and the answer in metres."""
    path = tmp_path / "t.toml"
    path.write_text(SI_BEAM + '[ends]\nleft = "hinged"\nright = "hinged"\n[initial]\nW0 = "0.01*sin(pi*x/2.0)"\n')
    status, out, _ = _run(
        ["response", str(path), "--xi", "0.5", "--tau", "0:0.2:0.01", "--json", "--modes", "8"], capsys
    )
    assert status == 0
    result = json.loads(out)
    t = np.array(result["t"])
    omega = (math.pi / 2.0) ** 2 * math.sqrt(4.2e4 / 15.7)
    np.testing.assert_allclose(np.array(result["W"])[:, 0], 0.01 * np.cos(omega * t), atol=1e-10)
    assert result["x"] == [1.0] and t[-1] == pytest.approx(0.2)


def test_a_blade_file_with_a_pitch_axis_column_reads_the_same(tmp_path) -> None:
    """Columns are read by their header names: a PitchAxis column between BlFract and StrcTwst
    (as newer ElastoDyn files have) changes nothing."""
    lines = _blade_lines()
    header = next(k for k, line in enumerate(lines) if "BlFract" in line.split())
    lines[header] = lines[header].replace("BlFract", "BlFract      PitchAxis", 1)
    lines[header + 1] = lines[header + 1].replace("(-)", "(-)      (-)", 1)
    for k in range(header + 2, header + 2 + 49):
        first, rest = lines[k].split(maxsplit=1)
        lines[k] = f" {first}  0.25  {rest}"
    path = tmp_path / "pitch.dat"
    path.write_text("".join(lines))
    with_axis, plain = read_blade_file(path), read_blade_file(DATA)
    np.testing.assert_array_equal(with_axis.flap, plain.flap)
    np.testing.assert_array_equal(with_axis.twist_deg, plain.twist_deg)
    np.testing.assert_array_equal(with_axis.mass, plain.mass)


def test_an_elastodyn_blade_file_in_a_problem_file(tmp_path, capsys) -> None:
    """`[beam] elastodyn = ...` with its length gives the frequencies of `--blade` (the same
    reader); `structural_twist = false` those of `--no-twist`; a missing file and a law beside
    the file exit 2 naming the key."""
    text = f'[beam]\nunits = "SI"\nlength = 61.5\nelastodyn = "{DATA}"\n{{extra}}'
    text += '[ends]\nleft = "clamped"\nright = "free"\n'
    for extra, flags in (("", []), ("structural_twist = false\n", ["--no-twist"])):
        path = tmp_path / "p.toml"
        path.write_text(text.format(extra=extra))
        status, out, _ = _run(["modes", str(path), "--count", "4", "--json", "--xi", "0,1"], capsys)
        assert status == 0
        status, reference, _ = _run(["modes", "--blade", str(DATA), "--length", "61.5", *flags, "--count", "4",
                                     "--json", "--xi", "0,1"], capsys)  # fmt: skip
        assert json.loads(out)["frequencies_hz"] == json.loads(reference)["frequencies_hz"]
    for extra, field in (("EI1 = 3.0\n", "beam.EI1"), ('structural_twist = "no"\n', "beam.structural_twist")):
        path.write_text(text.format(extra=extra))
        status, _, err = _run(["modes", str(path)], capsys)
        assert status == 2 and err.startswith(f"error: {field} = ")
    path.write_text(text.format(extra="").replace(str(DATA), "missing.dat"))
    status, _, err = _run(["modes", str(path)], capsys)
    assert status == 2 and err.startswith("error: beam.elastodyn = ") and "missing.dat" in err
