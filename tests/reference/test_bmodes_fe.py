"""The BModes-type reference (reference/bmodes_fe.py): against BModes's own output, pybmodes and closed forms.

* CertTest01/02 on the decks' 12-element meshes: every printed frequency (5 significant digits)
  and every printed mode-shape entry (6 decimals) is reproduced to the printed digits.
* pybmodes (an independent port of the same Fortran) on the same meshes: to 1e-9 relative
  (measured 2e-11 to 6e-10), for the CertTest decks and pybmodes's sample blades.
* The departures of BModes v3.00 from its labels (reference/bmodes_fe.Fidelity) have the
  measured effects docs/theory_coupled.md states, and the .out files are reproduced only with
  them in place.
* Closed forms at non-unit L, GJ, ρIp, EA, m, EI: torsion (clamped-free, free-free, rotating with
  the propeller moment), axial, bending, and the coupled bending–torsion frequency equation of a
  cantilever with a cg offset (Banerjee 1989), solved here independently.
* The element's convergence orders: h⁴ for torsion (quadratic) and bending (Hermite cubic),
  h⁶ for axial (cubic Lagrange), fitted and held to ±0.1.
* The converged model (CONVERGED on station_mesh, solved by refined_frequencies): the refined
  solver equals the dense one on the decks' meshes; the dense one loses up to 6e-3 on the graded
  meshes, the refined one does not; 6 Gauss points suffice; and uniform elements per station
  interval converge only at about h^2.8 on CertTest01/02, the graded mesh at h⁴
  (tests/io/test_bmodes_compat_converged.py compares the limit with pretwist).
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import re
from pathlib import Path

import numpy as np
import pytest
import scipy.optimize

from reference.bmodes_fe import (
    BMODES,
    CONVERGED,
    FIELDS,
    Deck,
    Fidelity,
    Sections,
    TipMass,
    assemble,
    bmodes_frequencies,
    read_deck,
    refined_frequencies,
    station_mesh,
)

DATA = Path(__file__).resolve().parents[1] / "data" / "bmodes"
CERT = DATA / "certtest"
TEST01, TEST02 = CERT / "Test01_nonunif_blade.bmi", CERT / "Test02_blade_with_tip_mass.bmi"
FLAP, LAG, TORSION, AXIAL = (FIELDS.index(f) for f in ("flap", "lag", "torsion", "axial"))


def printed_modes(path: Path) -> list[tuple[str, np.ndarray]]:
    """A BModes .out: per mode, its printed frequency and its table (span, flap, flap', lag, lag', twist)."""
    modes: list[tuple[str, list[list[float]]]] = []
    for line in path.read_text().splitlines():
        head = re.search(r"Mode No\.\s*\d+\s*\(freq =\s*(\S+)\s*Hz\)", line)
        if head:
            modes.append((head.group(1), []))
        elif modes and len(line.split()) == 6:
            with contextlib.suppress(ValueError):  # the column titles
                modes[-1][1].append([float(t) for t in line.split()])
    return [(f, np.array(rows)) for f, rows in modes]


def half_unit(printed: str) -> float:
    """Half a unit in the last printed digit of a BModes e12.5 number, e.g. 0.17517E+01 -> 5e-5."""
    mantissa, exponent = printed.upper().split("E")
    return 0.5 * 10.0 ** (int(exponent) - (len(mantissa.split(".")[1])))


def undone(flag: str) -> Fidelity:
    """BModes's fidelity with one departure undone."""
    value = getattr(BMODES, flag)
    return dataclasses.replace(BMODES, **{flag: "single" if flag == "gauss" else not value})


@pytest.fixture(scope="module")
def decks() -> dict[str, Deck]:
    return {"Test01": read_deck(TEST01), "Test02": read_deck(TEST02)}


# ------------------------------------------------------------------------------------------------
# BModes's printed results


@pytest.mark.parametrize("name", ["Test01", "Test02"])
def test_certtest_frequencies_to_the_printed_digits(decks: dict[str, Deck], name: str) -> None:
    path = TEST01 if name == "Test01" else TEST02
    printed = printed_modes(path.with_suffix(".out"))
    assert len(printed) == 20
    f, _ = decks[name].frequencies(20)
    for k, (text, _) in enumerate(printed):
        # every mode within half a unit of its last printed digit (measured: all 40 modes)
        assert abs(f[k] - float(text)) <= half_unit(text) * (1 + 1e-9), (name, k + 1, f[k], text)


@pytest.mark.parametrize("name", ["Test01", "Test02"])
def test_certtest_mode_shapes_to_the_printed_digits(decks: dict[str, Deck], name: str) -> None:
    path = TEST01 if name == "Test01" else TEST02
    printed = printed_modes(path.with_suffix(".out"))
    _, shapes = decks[name].frequencies(20)
    for k, (_, table) in enumerate(printed):
        ours = np.stack([shapes.flap[k], shapes.flap_slope[k], shapes.lag[k], shapes.lag_slope[k], shapes.twist[k]], 1)
        np.testing.assert_allclose(table[:, 0], shapes.span, atol=5e-5)  # span_loc printed to 4 decimals
        big = np.unravel_index(np.argmax(np.abs(table[:, 1:])), ours.shape)
        sign = np.sign(table[:, 1:][big] * ours[big])  # an eigenvector's sign is arbitrary
        # 6 printed decimals: half a unit is 5e-7 (measured worst 4.9989e-7 over 2 x 20 modes x 65 entries)
        assert np.max(np.abs(table[:, 1:] - sign * ours)) <= 5.0e-7 + 5e-9, (name, k + 1)


def test_the_out_files_need_the_departures(decks: dict[str, Deck]) -> None:
    """The printed Test02 frequencies are reproduced only as BModes computes them: with the
    cm_axial line read into cm_loc and without the tip mass's centrifugal tension."""
    printed = [t for t, _ in printed_modes(TEST02.with_suffix(".out"))]
    for flag, missed in (("tip_offset_read_into_cm_loc", 18), ("tip_mass_rotation", 20)):
        f, _ = decks["Test02"].frequencies(20, fidelity=undone(flag))
        off = [abs(f[k] - float(t)) > half_unit(t) for k, t in enumerate(printed)]
        assert sum(off) == missed, (flag, sum(off))


# ------------------------------------------------------------------------------------------------
# pybmodes, the other port of the same Fortran


PYBMODES_DECKS = [TEST01, TEST02, DATA / "pybmodes" / "uniform_blade.bmi", DATA / "pybmodes" / "rotating_blade.bmi",
                  DATA / "pybmodes" / "01_nrel5mw_land_blade.bmi"]  # fmt: skip


@pytest.mark.parametrize("path", PYBMODES_DECKS, ids=lambda p: p.stem)
def test_agrees_with_pybmodes(path: Path) -> None:
    pytest.importorskip("pybmodes")
    from pybmodes.io.bmi import read_bmi
    from pybmodes.models._pipeline import run_fem

    f, _ = read_deck(path).frequencies(20)
    theirs = np.asarray(run_fem(read_bmi(path), n_modes=20).frequencies)
    # measured 2.2e-11, 4.5e-11, 3.8e-10, 9.0e-10, 3.3e-10: round-off of pencils with cond(K) ~ 1e12-1e15
    np.testing.assert_allclose(f, theirs, rtol=2e-9)


@pytest.mark.parametrize("hub_conn, rigid", [(2, 6), (3, 4)])
def test_agrees_with_pybmodes_free_roots(decks: dict[str, Deck], hub_conn: int, rigid: int) -> None:
    pytest.importorskip("pybmodes")
    from pybmodes.io.bmi import read_bmi
    from pybmodes.models._pipeline import run_fem

    f, _ = decks["Test02"].frequencies(20, hub_conn=hub_conn, rpm=0.0)
    bmi = dataclasses.replace(read_bmi(TEST02), hub_conn=hub_conn, rot_rpm=0.0)
    theirs = np.asarray(run_fem(bmi, n_modes=20).frequencies)
    assert np.all(f[:rigid] < 1e-4) and f[rigid] > 1.0  # rigid-body modes: 0 to round-off (~1e-5 Hz)
    np.testing.assert_allclose(f[rigid:], theirs[rigid:], rtol=1e-10)  # measured 3.4e-12, 1.4e-12


def test_where_pybmodes_departs_from_the_fortran(decks: dict[str, Deck]) -> None:
    """pybmodes drops three things BModes.f90 does, outside the CertTest decks: the pitch bl_thp
    (th75, BModes.f90:791; 2.3 % at 10 deg), the rotation of the section inertias from tw_iner to
    str_tw (BModes.f90:696-705; 8e-5 at +5 deg) and sc_offst_mult on the tension centre
    (BModes.f90:896; 6.5 % at 2).  Measured on Test01; the reference follows the Fortran."""
    pytest.importorskip("pybmodes")
    from pybmodes.io.bmi import read_bmi
    from pybmodes.io.sec_props import read_sec_props
    from pybmodes.models._pipeline import run_fem

    d, bmi = decks["Test01"], read_bmi(TEST01)
    table = read_sec_props(bmi.resolve_sec_props_path())
    twisted = dataclasses.replace(d.sections, inertial_twist_deg=d.sections.structural_twist_deg + 5)
    cases = [
        (d.frequencies(20, pitch_deg=10.0)[0], dataclasses.replace(bmi, bl_thp=10.0), table, 2.27e-2),
        (d.frequencies(20, sections=twisted)[0], bmi, dataclasses.replace(table, tw_iner=table.tw_iner + 5), 8.15e-5),
        (d.frequencies(20, scaling=dataclasses.replace(d.scaling, sc_offst=2.0))[0],
         dataclasses.replace(bmi, scaling=dataclasses.replace(bmi.scaling, sc_offst=2.0)), table, 6.52e-2),
    ]  # fmt: skip
    for ours, their_deck, their_table, size in cases:
        theirs = np.asarray(run_fem(their_deck, n_modes=20, sp=their_table).frequencies)
        assert np.max(np.abs(theirs / ours - 1)) == pytest.approx(size, rel=0.01)


# ------------------------------------------------------------------------------------------------
# BModes's departures from its labels: their measured effects (docs/theory_coupled.md)


DEPARTURES = [  # deck, flag, largest |relative change| over 20 modes, the mode (1-based) where it is
    ("Test02", "tip_offset_read_into_cm_loc", 9.79e-3, 9),
    ("Test02", "tip_mass_rotation", 5.79e-2, 3),
    ("Test01", "cg_referred_to_shear_centre", 1.01e-1, 9),
    ("Test02", "cg_referred_to_shear_centre", 6.76e-2, 9),
    ("Test01", "twist_rate_coupling", 1.13e-3, 6),
    ("Test01", "axial_spin_softening", 3.04e-4, 15),
    ("Test01", "bending_about_tension_centre", 1.66e-2, 11),
    ("Test01", "inertia_about_cg", 1.51e-1, 9),
    ("Test02", "inertia_about_cg", 1.11e-1, 6),
    ("Test01", "gauss", 3.06e-9, 20),
]


@pytest.mark.parametrize("name, flag, size, mode", DEPARTURES, ids=lambda v: str(v))
def test_departure_effects(decks: dict[str, Deck], name: str, flag: str, size: float, mode: int) -> None:
    f0, _ = decks[name].frequencies(20)
    f1, _ = decks[name].frequencies(20, fidelity=undone(flag))
    change = np.abs(f1 / f0 - 1)
    assert np.argmax(change) + 1 == mode
    assert change.max() == pytest.approx(size, rel=0.01)


def test_departures_without_effect_on_the_certtests(decks: dict[str, Deck]) -> None:
    """Zero precone, unit multipliers, tw_iner = str_tw and 21 stations (odd) make these exact no-ops."""
    for name in ("Test01", "Test02"):
        f0, _ = decks[name].frequencies(20)
        for flag in ("cm_loc_negated_per_section", "tc_scaled_by_sc_multiplier", "precone", "inertia_product"):
            f1, _ = decks[name].frequencies(20, fidelity=undone(flag))
            np.testing.assert_array_equal(f1, f0)
        if name == "Test01":
            f1, _ = decks[name].frequencies(20, fidelity=undone("tip_offset_read_into_cm_loc"))
            np.testing.assert_array_equal(f1, f0)  # no tip mass


def test_cm_loc_sign_follows_the_section_count(decks: dict[str, Deck]) -> None:
    """BModes.f90:680 flips cm_loc once per section: with cm_loc read as labelled, Test02's 21-station
    table gives the once-negated value, a 20-station table (its last station dropped) the original
    sign, which moves mode 9 by 1.5 % (measured 1.49e-2)."""
    d = decks["Test02"]
    labelled = dataclasses.replace(BMODES, tip_offset_read_into_cm_loc=False)
    once = dataclasses.replace(labelled, cm_loc_negated_per_section=False)
    np.testing.assert_array_equal(d.frequencies(20, fidelity=labelled)[0], d.frequencies(20, fidelity=once)[0])
    s = d.sections
    even = Sections(**{f.name: getattr(s, f.name)[:-1] for f in dataclasses.fields(Sections)})
    even = dataclasses.replace(even, span=even.span / even.span[-1])
    f_bmodes = d.frequencies(20, fidelity=labelled, sections=even)[0]
    change = np.abs(f_bmodes / d.frequencies(20, fidelity=once, sections=even)[0] - 1)
    assert np.argmax(change) == 8 and change.max() == pytest.approx(1.49e-2, rel=0.01)


def test_precone_is_ignored(decks: dict[str, Deck]) -> None:
    """BModes gives the same frequencies at any precone; with cos²β tension and sin²β flap softening
    a 2.5 deg precone lowers Test01's modes by up to 7.7e-4 (measured), the first flap most."""
    f0, _ = decks["Test01"].frequencies(20)
    coned = decks["Test01"].frequencies(20, precone_deg=2.5)[0]
    np.testing.assert_array_equal(coned, f0)
    physical = decks["Test01"].frequencies(20, precone_deg=2.5, fidelity=undone("precone"))[0]
    change = np.abs(physical / f0 - 1)
    assert change.max() == pytest.approx(7.72e-4, rel=0.01) and np.argmax(change) == 0
    assert np.all(physical < f0)


def test_negative_eigenvalues_become_frequencies(decks: dict[str, Deck]) -> None:
    """BldVib.f90:769 keeps |λ|: a free-free rotating blade's rigid lag translation, λ = -Ω² m/(m + m_tip)
    (the tip mass is not spin-softened), is printed as a 0.995 Hz mode at 60 rpm, the 4th."""
    model = assemble(decks["Test02"].sections, radius=35.0, hub_rad=1.75, rpm=60.0, hub_conn=2,
                     tip_mass=decks["Test02"].tip_mass, element_edges=decks["Test02"].element_edges)  # fmt: skip
    lam = np.linalg.eigvals(np.linalg.solve(model.mass, model.stiffness)).real
    assert lam.min() < 0
    f, _ = decks["Test02"].frequencies(20, hub_conn=2)
    assert np.sqrt(-lam.min()) * 10 / (2 * math.pi) == pytest.approx(f[3], rel=1e-9)
    assert f[3] == pytest.approx(0.99511, abs=1e-5)
    no_tip, _ = decks["Test02"].frequencies(20, hub_conn=2, tip_mass=TipMass())
    assert no_tip[3] == pytest.approx(1.0, rel=1e-9)  # without it, exactly Ω/2π


# ------------------------------------------------------------------------------------------------
# invariants


def test_matrices_symmetric_and_rigid_modes(decks: dict[str, Deck]) -> None:
    d = decks["Test01"]
    for hub_conn, rigid in ((1, 0), (2, 6), (3, 4)):
        model = assemble(d.sections, radius=d.radius, hub_rad=d.hub_rad, hub_conn=hub_conn, tip_mass=d.tip_mass,
                         element_edges=d.element_edges)  # fmt: skip
        for a in (model.stiffness, model.mass):  # symmetric to the order of the sums
            assert np.max(np.abs(a - a.T)) <= 1e-15 * np.max(np.abs(a))
        assert np.all(np.linalg.eigvalsh(model.mass) > 0)
        lam = np.sort(np.abs(np.linalg.eigvals(np.linalg.solve(model.mass, model.stiffness))))
        assert np.all(lam[:rigid] < 1e-8 * lam[rigid]), hub_conn
    _, shapes = d.frequencies(20)
    np.testing.assert_allclose(shapes.kinetic_share.sum(axis=1), 1.0, rtol=1e-14)
    np.testing.assert_allclose(shapes.strain_share.sum(axis=1), 1.0, rtol=1e-14)
    assert shapes.dominant()[:6] == ["flap", "lag", "flap", "lag", "flap", "torsion"]


# ------------------------------------------------------------------------------------------------
# closed forms at non-unit parameters

L, HUB = 7.3, 0.9
GJ, I_FLAP, I_EDGE, MASS, EI_FLAP, EI_EDGE, EA = 3.7e5, 0.8, 2.9, 41.0, 2.3e6, 9.1e6, 5.3e8
BETA_L = np.array([1.8751040687119611, 4.6940911329741745, 7.854757438237613, 10.995540734875467])


def uniform(**changes: float) -> Sections:
    values = dict(mass=MASS, flap_inertia=I_FLAP, edge_inertia=I_EDGE, flap_stiffness=EI_FLAP, edge_stiffness=EI_EDGE,
                  torsion_stiffness=GJ, axial_stiffness=EA)  # fmt: skip
    values.update(changes)
    return Sections.uniform(**values)


def modes_of(sections: Sections, elements: int, field: int, count: int, **kwargs: object) -> np.ndarray:
    """ω (rad/s) of the lowest ``count`` modes whose kinetic energy is > 99.9 % in ``field``."""
    f, shapes = bmodes_frequencies(sections, radius=L + HUB, hub_rad=HUB, element_edges=np.linspace(0, 1, elements + 1),
                                   count=9 * elements, **kwargs)  # type: ignore[arg-type]  # fmt: skip
    pick = (shapes.kinetic_share[:, field] > 0.999) & (f > 1e-3)
    return 2 * math.pi * f[pick][:count]


def test_torsion_clamped_free() -> None:
    n = np.arange(1, 4)
    exact = (2 * n - 1) * math.pi / (2 * L) * math.sqrt(GJ / (I_FLAP + I_EDGE))
    np.testing.assert_allclose(modes_of(uniform(), 32, TORSION, 3), exact, rtol=3e-6)  # FE error 4e-9, 3e-7, 2.5e-6


def test_torsion_free_free() -> None:
    n = np.arange(1, 4)
    exact = n * math.pi / L * math.sqrt(GJ / (I_FLAP + I_EDGE))
    np.testing.assert_allclose(modes_of(uniform(), 32, TORSION, 3, hub_conn=2), exact, rtol=6e-6)  # 6e-8 .. 5.2e-6


def test_axial_clamped_free() -> None:
    n = np.arange(1, 4)
    exact = (2 * n - 1) * math.pi / (2 * L) * math.sqrt(EA / MASS)
    np.testing.assert_allclose(modes_of(uniform(), 16, AXIAL, 3), exact, rtol=1e-7)


def test_bending_cantilever() -> None:
    for field, ei in ((FLAP, EI_FLAP), (LAG, EI_EDGE)):
        exact = BETA_L**2 * math.sqrt(ei / (MASS * L**4))
        np.testing.assert_allclose(modes_of(uniform(), 32, field, 4), exact, rtol=1e-5)


def test_rotating_torsion_with_propeller_moment() -> None:
    """Uniform blade, constant θ = pitch + twist: φ = sin((2n-1)πx/2L) still solves
    GJ φ'' - Ω² (I_edge - I_flap) cos 2θ φ + ω² (I_flap + I_edge) φ = 0, so
    ω_n² = [GJ ((2n-1)π/2L)² + Ω² (I_edge - I_flap) cos 2θ] / (I_flap + I_edge)."""
    rpm, pitch, twist = 300.0, 5.0, 12.0
    omega = rpm * math.pi / 30
    theta = math.radians(pitch + twist)
    n = np.arange(1, 4)
    k = (2 * n - 1) * math.pi / (2 * L)
    exact = np.sqrt((GJ * k**2 + omega**2 * (I_EDGE - I_FLAP) * math.cos(2 * theta)) / (I_FLAP + I_EDGE))
    still = k * math.sqrt(GJ / (I_FLAP + I_EDGE))
    assert exact[0] / still[0] - 1 > 0.04  # the propeller moment is a 5 % effect on the first mode
    fe = modes_of(uniform(twist_deg=twist), 32, TORSION, 3, rpm=rpm, pitch_deg=pitch)
    np.testing.assert_allclose(fe, exact, rtol=3e-6)


def coupled_bending_torsion(ei: float, gj: float, m: float, i_alpha: float, e: float, length: float,
                            count: int) -> np.ndarray:  # fmt: skip
    """The lowest ``count`` ω of a uniform cantilever with its mass axis ``e`` off its elastic axis.

    Banerjee (1989, Int. J. Numer. Meth. Eng. 28, 1283): EI W'''' - ω² m (W + e Φ) = 0,
    GJ Φ'' + ω² (m e W + I_α Φ) = 0.  Eliminating Φ, W⁽⁶⁾ + a W⁽⁴⁾ - b W'' - a b c W = 0 with
    a = ω² I_α/GJ, b = ω² m/EI, c = 1 - m e²/I_α; r = λ² solves r³ + a r² - b r - abc = 0
    (one root > 0, two < 0), each root gives two solutions and Φ = (EI r² - ω² m)/(ω² m e) W.
    The 6 x 6 determinant of W = W' = Φ = 0 at the root and W'' = W''' = Φ' = 0 at the tip
    vanishes at the natural frequencies (exponentials in place of cosh, sinh keep it bounded).
    """

    def det(omega: float) -> float:
        a, b, c = omega**2 * i_alpha / gj, omega**2 * m / ei, 1 - m * e**2 / i_alpha
        columns = []
        for r in np.sort(np.roots([1.0, a, -b, -a * b * c]).real):
            ratio = (ei * r**2 - omega**2 * m) / (omega**2 * m * e)
            s = math.sqrt(abs(r))
            if r > 0:  # e^{-s x} and e^{s (x - L)}: value, 1st, 2nd, 3rd derivative at 0 and at L
                for v0, d, vl in ((1.0, -s, math.exp(-s * length)), (math.exp(-s * length), s, 1.0)):
                    columns.append([v0, d * v0, ratio * v0, d**2 * vl, d**3 * vl, ratio * d * vl])
            else:  # cos s x, sin s x
                cl, sl = math.cos(s * length), math.sin(s * length)
                columns.append([1.0, 0.0, ratio, -(s**2) * cl, s**3 * sl, -ratio * s * sl])
                columns.append([0.0, s, 0.0, -(s**2) * sl, -(s**3) * cl, ratio * s * cl])
        rows = np.array(columns).T
        rows /= np.linalg.norm(rows, axis=1, keepdims=True)
        return float(np.linalg.det(rows))

    roots: list[float] = []
    grid = np.linspace(0.5, 600.0, 2400)
    values = [det(w) for w in grid]
    for w0, w1, d0, d1 in zip(grid[:-1], grid[1:], values[:-1], values[1:], strict=True):
        if d0 * d1 < 0 and len(roots) < count:
            roots.append(scipy.optimize.brentq(det, w0, w1, xtol=1e-14, rtol=1e-15))
    return np.array(roots)


def test_coupled_bending_torsion_with_cg_offset() -> None:
    """Flap bending and torsion coupled by a 0.35 m cg offset (untwisted, θ = 0, no rotation).

    On 40 elements the FE is 3e-9 .. 3.5e-6 above the exact roots (h⁴); the Richardson value
    (16 ω₄₀ - ω₂₀)/15 is within 3e-8 of them (measured -8e-10 .. 2.9e-8).
    """
    e, gj, i_flap, i_edge = 0.35, 6.0e5, 1.3, 6.4
    sections = uniform(cg_offset=e, torsion_stiffness=gj, flap_inertia=i_flap, edge_inertia=i_edge)
    exact = coupled_bending_torsion(EI_FLAP, gj, MASS, i_flap + i_edge, e, L, 5)
    omega = {}
    for n in (20, 40):
        f, shapes = bmodes_frequencies(sections, radius=L + HUB, hub_rad=HUB, element_edges=np.linspace(0, 1, n + 1),
                                       count=60)  # fmt: skip
        coupled = (shapes.kinetic_share[:, LAG] < 1e-9) & (shapes.kinetic_share[:, AXIAL] < 1e-9)
        omega[n] = 2 * math.pi * f[coupled][:5]
    share = shapes.kinetic_share[coupled][:5]
    assert np.all(share[:, TORSION] > 2e-3) and np.all(share[:, FLAP] > 0.2)  # coupled: torsion 0.3 %, then ~50 %
    assert np.sum(share[:, TORSION] > 0.4) >= 3
    assert np.all(omega[40] > exact) and np.all(omega[40] / exact - 1 < 4e-6)
    np.testing.assert_allclose((16 * omega[40] - omega[20]) / 15, exact, rtol=6e-8)


# ------------------------------------------------------------------------------------------------
# convergence orders


@pytest.mark.parametrize(
    "field, meshes, order",
    [(TORSION, (4, 8, 16), 4.0), (FLAP, (4, 8, 16), 4.0), (AXIAL, (2, 4, 8), 6.0)],
    ids=["torsion h^4", "flap h^4", "axial h^6"],
)
def test_convergence_order(field: int, meshes: tuple[int, ...], order: float) -> None:
    if field == TORSION:
        exact = math.pi / (2 * L) * math.sqrt(GJ / (I_FLAP + I_EDGE))
    elif field == AXIAL:
        exact = math.pi / (2 * L) * math.sqrt(EA / MASS)
    else:
        exact = BETA_L[0] ** 2 * math.sqrt(EI_FLAP / (MASS * L**4))
    errors = np.array([modes_of(uniform(), n, field, 1)[0] / exact - 1 for n in meshes])
    assert np.all(errors > 0)  # a consistent mass and a conforming element: the FE frequencies are upper bounds
    observed = np.log2(errors[:-1] / errors[1:])
    assert np.all(np.abs(observed - order) < 0.1), observed


@pytest.mark.parametrize(
    "at_gauss_points, meshes, order", [(False, (10, 20, 40), 2.0), (True, (5, 10, 20), 4.0)], ids=["midpoint", "gauss"]
)
def test_convergence_on_a_tapered_blade(at_gauss_points: bool, meshes: tuple[int, ...], order: float) -> None:
    """Properties linear in span, twisted, offset, rotating: BModes's one-value-per-element sampling
    (BModes.f90:1114-1140) caps the order at h² (measured 1.98-1.99); sampled at the Gauss points, h⁴
    (measured 3.94-3.95).  Orders from three meshes, no exact value needed."""
    span = np.array([0.0, 1.0])
    taper = 1 - 0.5 * span
    sections = Sections(
        span=span, structural_twist_deg=12 * (1 - span), inertial_twist_deg=12 * (1 - span), mass=MASS * taper,
        flap_inertia=I_FLAP * taper, edge_inertia=I_EDGE * taper, flap_stiffness=EI_FLAP * taper,
        edge_stiffness=EI_EDGE * taper, torsion_stiffness=GJ * taper, axial_stiffness=EA * taper,
        cg_offset=0.1 * taper, sc_offset=0 * span, tc_offset=0.05 * taper,
    )  # fmt: skip
    fidelity = dataclasses.replace(BMODES, properties_at_gauss_points=at_gauss_points)
    f = [bmodes_frequencies(sections, radius=L + HUB, hub_rad=HUB, rpm=120.0, element_edges=np.linspace(0, 1, n + 1),
                            count=3, fidelity=fidelity)[0] for n in meshes]  # fmt: skip
    observed = np.log2((f[0] - f[1]) / (f[1] - f[2]))
    assert np.all(np.abs(observed - order) < 0.1), observed


def test_fidelity_defaults_are_bmodes() -> None:
    assert Fidelity() == BMODES


# ------------------------------------------------------------------------------------------------
# the converged model: station meshes and the refined solver


def refined(deck: Deck, edges: np.ndarray, count: int = 20, fidelity: Fidelity = CONVERGED) -> np.ndarray:
    return refined_frequencies(deck.sections, radius=deck.radius, hub_rad=deck.hub_rad, rpm=deck.rpm,
                               tip_mass=deck.tip_mass, element_edges=edges, count=count, fidelity=fidelity)  # fmt: skip


def per_interval(deck: Deck, n: int) -> np.ndarray:
    """n uniform elements in each station interval (the stations' kinks on element edges)."""
    stations = np.unique(np.concatenate([[0.0], deck.sections.span, [1.0]]))
    return np.unique(
        np.concatenate([np.linspace(a, b, n + 1) for a, b in zip(stations[:-1], stations[1:], strict=True)])
    )


def test_station_mesh(decks: dict[str, Deck]) -> None:
    """A node on every station; s subdivisions cut each base element into s equal parts."""
    s = decks["Test01"].sections
    base, fine = station_mesh(s), station_mesh(s, 4)
    assert base[0] == 0.0 and base[-1] == 1.0 and np.all(np.diff(base) > 0)
    assert np.all(np.isin(s.span, base))
    np.testing.assert_array_equal(fine[::4], base)
    np.testing.assert_allclose(np.diff(fine).reshape(-1, 4), np.repeat(np.diff(base)[:, None] / 4, 4, 1), rtol=1e-12)
    assert base.size - 1 == 47 and np.min(np.diff(base)) >= 1e-3 - 1e-12  # graded at the root and the tip


@pytest.mark.parametrize("name, dense_round_off", [("Test01", 2.2e-11), ("Test02", 4.5e-11)])
def test_refined_solver_is_the_dense_one(decks: dict[str, Deck], name: str, dense_round_off: float) -> None:
    """The same pencil: on the deck's 12 elements the refined solver (sparse shift-invert, Rayleigh
    quotients) and the dense one agree to the dense one's round-off (measured 2.2e-11 and 4.5e-11,
    as against pybmodes).  On the graded station mesh cut in 2 (94 elements, the shortest 1e-3/2 of
    the span) the dense Cholesky-of-M solve loses 5.6e-3 (Test01) and 3.9e-3 (Test02) of the first
    mode, where the refined one keeps its h⁴ sequence (tests/io/test_bmodes_compat_converged.py)."""
    d = decks[name]
    f = refined(d, d.element_edges, fidelity=BMODES)
    assert np.max(np.abs(f / d.frequencies(20)[0] - 1)) == pytest.approx(dense_round_off, rel=0.05)
    edges = station_mesh(d.sections, 2)
    lost = np.abs(d.frequencies(20, fidelity=CONVERGED, element_edges=edges)[0] / refined(d, edges) - 1)
    assert np.argmax(lost) == 0 and lost[0] == pytest.approx({"Test01": 5.64e-3, "Test02": 3.94e-3}[name], rel=0.01)


def test_six_gauss_points_suffice(decks: dict[str, Deck]) -> None:
    """The piecewise-linear properties, their products (the inertias, m e_g, EA e_A) and the cubic
    tension keep every integrand a polynomial of degree <= 8 on an element with nodes on the stations,
    which 6 points integrate exactly; only the trigonometric factors of θ(x) are not: 9 points change
    the frequencies by 2.3e-14 at most (measured, round-off)."""
    d = decks["Test01"]
    edges = station_mesh(d.sections, 2)
    nine = refined(d, edges, fidelity=dataclasses.replace(CONVERGED, gauss_points=9))
    assert np.max(np.abs(nine / refined(d, edges) - 1)) < 1e-13


@pytest.mark.parametrize("name, slowest, fastest", [("Test01", 2.72, 2.95), ("Test02", 2.70, 2.83)])
def test_uniform_elements_per_interval_are_preasymptotic(
    decks: dict[str, Deck], name: str, slowest: float, fastest: float
) -> None:
    """Why the earlier refinement (2, 4, 8 uniform elements per station interval, properties at the
    Gauss points) stalled at 1.5e-6: it converges at h^2.7-2.95 over the first 10 modes (measured
    2.72-2.95 and 2.70-2.83), not yet h⁴, because its elements do not resolve the scale p/|p'| of the
    steep root and light tip (0.4 % and 0.5 % of the span); the graded station mesh at s = 1, 2, 4
    gives 3.78-3.98 (3.79-3.97)."""
    d = decks[name]
    f = [refined(d, per_interval(d, n), count=10) for n in (2, 4, 8)]
    observed = np.log2((f[0] - f[1]) / (f[1] - f[2]))
    assert observed.min() == pytest.approx(slowest, abs=0.01) and observed.max() == pytest.approx(fastest, abs=0.01)
    g = [refined(d, station_mesh(d.sections, s), count=10) for s in (1, 2, 4)]
    graded = np.log2((g[0] - g[1]) / (g[1] - g[2]))
    assert np.all(np.abs(graded - 4) < 0.25), graded
