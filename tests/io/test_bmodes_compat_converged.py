"""``--bmodes-compat`` against BModes-type elements refined to convergence on our side.

pretwist solves BModes v3.00's model of a deck (``bmodes_beam(deck, compat=True)``) without
discretisation error.  The second method is the independent re-implementation of BModes's elements,
``tests/reference/bmodes_fe.py`` (numpy and scipy only), with ``CONVERGED``: every departure of
BModes kept, but the section table's continuous law (each column piecewise linear between the
stations, the inertias as the mass times the linear I/m, as ``_mass_times_ratio`` forms them in
compat mode) sampled at the 6 Gauss points, the tension ∫ m x dx exact.  Its mesh,
``station_mesh``, has a node on every station (the tables' kinks fall on element edges) and is
graded where a law falls steeply; cut into s = 1, 2, 4 equal parts it is one mesh refined
uniformly.  ``refined_frequencies`` solves each with sparse shift-invert vectors and Rayleigh
quotients summed from the fields at the Gauss points (a dense generalized solver loses up to 1e-3
of the first mode on these meshes: ``tests/reference/test_bmodes_fe.py``).

The known rate: conforming elements of degree p for an operator of order 2m have eigenvalue
errors O(h^(2(p+1-m))): BModes's Hermite cubic bending (p = 3, m = 2) and quadratic torsion (p = 2,
m = 1) h⁴, its cubic axial (p = 3, m = 1) h⁶.  The first 10 modes of these decks are bending and
torsion: h⁴.  The errors expand in even powers (measured: a second step at h⁶ removes 10-100 times
more than one at h⁵), so two Richardson steps, h⁴ then h⁶, over s = 1, 2, 4 give the limit.

BModes's own sampling (one property value per element, at its midpoint; ``BMODES``) converges to
the same limit at h², the midpoint rule's order.
"""

from __future__ import annotations

import functools
import math
import re
from pathlib import Path

import numpy as np
import pytest

from pretwist import natural_frequencies
from pretwist.io.bmodes import bmodes_beam, read_bmodes
from pretwist.solvers.identification import family_labels, field_shares
from reference.bmodes_fe import BMODES, CONVERGED, read_deck, station_mesh

DATA = Path(__file__).resolve().parents[1] / "data" / "bmodes"
DECKS = {
    "Test01": DATA / "certtest" / "Test01_nonunif_blade.bmi",
    "Test02": DATA / "certtest" / "Test02_blade_with_tip_mass.bmi",
    **{name: DATA / "pybmodes" / f"{name}.bmi" for name in (
        "01_nrel5mw_land_blade", "03_iea34_land_blade", "04_iea10_monopile_blade", "05_iea15_monopile_blade",
        "06_iea22_monopile_blade", "11_upscale25_centraltower_blade", "rotating_blade", "uniform_blade")},
}  # fmt: skip
# (the other pybmodes blade decks repeat these blades: 02, 07, 08 the NREL 5MW's, 09 the IEA-15's, 10 the IEA-22's)
DOC = Path(__file__).resolve().parents[2] / "docs" / "theory_coupled.md"
SUBDIVISIONS = (1, 2, 4)
COUNT = 20


def richardson(fine: np.ndarray, coarse: np.ndarray, order: int) -> np.ndarray:
    """One Richardson step for errors O(h^order), h halved from ``coarse`` to ``fine``."""
    return fine + (fine - coarse) / (2**order - 1)


@functools.cache
def reference(name: str) -> tuple[np.ndarray, np.ndarray]:
    """The reference's frequencies (Hz) on station_mesh cut into s = 1, 2, 4, (3, COUNT), and their
    limit (COUNT,): two Richardson steps, h⁴ then h⁶."""
    deck = read_deck(DECKS[name])
    f = np.array([deck.refined(COUNT, s) for s in SUBDIVISIONS])
    limit = richardson(richardson(f[2], f[1], 4), richardson(f[1], f[0], 4), 6)
    return f, limit


@functools.cache
def solved(name: str, count: int = COUNT, labelled: bool = False) -> tuple[np.ndarray, list[str]]:
    """pretwist's lowest ``count`` frequencies (Hz) of the deck and their labels (the family of the
    largest kinetic-energy share, numbered), the deck read as BModes reads it (as the CLI's
    ``pretwist modes --bmi DECK --bmodes-compat`` does) or as its labels say."""
    beam, ends, scaling = bmodes_beam(read_bmodes(DECKS[name]), compat=not labelled)
    modes = natural_frequencies(beam, ends, count)
    return scaling.hertz(modes.frequencies), family_labels(field_shares(modes))


def compat(name: str, count: int = COUNT) -> np.ndarray:
    return solved(name, count)[0]


@pytest.mark.parametrize("name", list(DECKS))
def test_compat_is_the_limit_of_bmodes_elements(name: str) -> None:
    """The first 10 frequencies (all 20 on the CertTest decks) agree to 1e-9 relative.

    Measured, largest over modes 1-10 (11-20): Test01 3.9e-10 (3.1e-10), Test02 3.7e-10 (3.2e-10),
    NREL 5MW 6.9e-11, IEA-3.4 4.2e-10, IEA-10 3.3e-10, IEA-15 3.5e-11, IEA-22 6.7e-11, upscale-25
    1.6e-11, rotating blade 8.8e-11, uniform blade 9.3e-11.  One Richardson step alone (h⁴, s = 2, 4)
    leaves up to 9.6e-9; with uniform elements per station interval and a dense solver the
    agreement was 1.5e-6 (``tests/reference/test_bmodes_fe.py``: those meshes converge at h^2.8).
    """
    _, limit = reference(name)
    count = COUNT if name.startswith("Test") else 10
    ours = compat(name, count)
    relative = np.abs(ours / limit[:count] - 1)
    assert np.max(relative) < 1e-9, relative


@pytest.mark.parametrize("name", list(DECKS))
def test_reference_converges_to_compat_at_h4(name: str) -> None:
    """The reference's sequence, s = 1, 2, 4, converges at h⁴ (the rate of its cubic bending and
    quadratic torsion elements), both as (f₁ − f₂)/(f₂ − f₄) and in its errors against pretwist:
    log₂ of the ratios within 0.25 of 4 on every one of the first 10 modes (measured 3.78 to 4.00)."""
    f, _ = reference(name)
    ours = compat(name, 10)
    f = f[:, :10]
    observed = np.log2((f[0] - f[1]) / (f[1] - f[2]))
    errors = f - ours
    assert np.all(errors > 0)  # conforming elements, consistent mass: upper bounds
    against_ours = np.log2(errors[:-1] / errors[1:])
    assert np.all(np.abs(observed - 4) < 0.25), observed
    assert np.all(np.abs(against_ours - 4) < 0.25), against_ours


@pytest.mark.parametrize("name", ["Test01", "Test02"])
def test_midpoint_properties_converge_to_the_same_limit_at_h2(name: str) -> None:
    """BModes's own sampling, one property value per element at its midpoint (BModes.f90:1114-1140),
    refined on station_mesh cut into s = 2, 4, 8: its errors against the converged limit fall as h²
    (log₂ of their ratios within 0.05 of 2 on the first 10 modes; measured 1.98 to 2.03), and two
    Richardson steps (h², h⁴) land on the same limit to 3e-9 (measured 1.8e-9 and 1.7e-9)."""
    _, limit = reference(name)
    deck = read_deck(DECKS[name])
    f = np.array([deck.refined(10, s, fidelity=BMODES) for s in (2, 4, 8)])
    errors = f / limit[:10] - 1
    ratios = np.log2(errors[:-1] / errors[1:])
    assert np.all(np.abs(ratios - 2) < 0.05), ratios
    extrapolated = richardson(richardson(f[2], f[1], 2), richardson(f[1], f[0], 2), 4)
    assert np.max(np.abs(extrapolated / limit[:10] - 1)) < 3e-9


# ------------------------------------------------------------------------------------------------
# docs/theory_coupled.md §8: BModes's printed CertTest01 frequencies and the converged ones


def section_8_rows() -> list[list[str]]:
    text = DOC.read_text().split("## 8.")[1]
    return [
        [c.strip() for c in line.strip("|").split("|")] for line in text.splitlines() if re.match(r"\| \d+ \|", line)
    ]


def test_section_8_table() -> None:
    """Each number of the table: the printed column is Test01.out's; the converged column is
    pretwist's ``--bmodes-compat`` value and the reference's limit, to the digits shown; the
    difference is their ratio in percent; the labels are pretwist's (the family of the largest
    kinetic-energy share, flap and edge along the section's principal axes); the last column is
    pretwist's reading of the deck's labels.  The reference's shares, flap and lag in the rotor's
    frame, name the same family for every mode; the 16th is the closest (flap 54 %, lag 27 %,
    torsion 18 %; pretwist's 58 %, 23 %, 18 %)."""
    rows = section_8_rows()
    assert [int(r[0]) for r in rows] == list(range(1, COUNT + 1))
    out = DECKS["Test01"].with_suffix(".out").read_text()
    printed = re.findall(r"Mode No\.\s*\d+\s*\(freq =\s*(\S+)\s*Hz\)", out)
    (ours, names), (_, limit), (labelled, labels) = (
        solved("Test01"),
        reference("Test01"),
        solved("Test01", labelled=True),
    )
    deck = read_deck(DECKS["Test01"])
    _, shapes = deck.frequencies(COUNT, fidelity=CONVERGED, element_edges=station_mesh(deck.sections))
    theirs = [{"lag": "edge"}.get(f, f) for f in shapes.dominant()]
    assert [k + 1 for k, name in enumerate(names) if not name.startswith(theirs[k])] == []
    np.testing.assert_allclose(shapes.kinetic_share[15, :3], [0.54, 0.27, 0.18], atol=0.005)
    for k, row in enumerate(rows):
        assert float(row[1]) == float(printed[k]), (k + 1, row[1], printed[k])
        converged = float(row[2])
        half = 0.5 * 10.0 ** (math.floor(math.log10(converged)) - 8)  # 9 significant digits
        assert abs(ours[k] - converged) <= half and abs(limit[k] - converged) <= half + 1e-9 * converged, k + 1
        assert row[3] == f"{100 * (float(printed[k]) / converged - 1):+.2f} %", (k + 1, row[3])
        assert row[4] == names[k], (k + 1, row[4], names[k])
        value, label = row[5].split(" ", 1)
        assert abs(labelled[k] - float(value)) <= 0.5 * 10.0 ** (math.floor(math.log10(float(value))) - 8), k + 1
        assert label == f"({labels[k]})", (k + 1, row[5], labels[k])


@pytest.mark.parametrize("name", ["Test01_nonunif_blade", "Test02_blade_with_tip_mass"])
def test_pybmodes_refined_approaches_compat(name: str) -> None:
    """pybmodes (the Python port of BModes) on uniform meshes of 48 to 384 elements: its worst
    error in the first 10 frequencies against --bmodes-compat falls at every doubling (measured
    1.4e-3, 6.7e-4, 2.4e-4, 6.5e-5 on Test01; 1.1e-5 at 768), to 4 digits at 384 elements, the
    most that its midpoint properties give at that mesh (the issue's "6e-5 at 385 nodes")."""
    pytest.importorskip("pybmodes")
    import dataclasses

    from pybmodes.io.bmi import read_bmi
    from pybmodes.models._pipeline import run_fem

    path = DATA / "certtest" / f"{name}.bmi"
    beam, ends, scaling = bmodes_beam(read_bmodes(path), compat=True)
    exact = scaling.hertz(natural_frequencies(beam, ends, 10).frequencies)
    errors = []
    for elements in (48, 96, 192, 384):
        bmi = dataclasses.replace(read_bmi(path), n_elements=elements, el_loc=np.linspace(0.0, 1.0, elements + 1))
        theirs = np.sort(np.asarray(run_fem(bmi, n_modes=14).frequencies))[:10]
        errors.append(float(np.max(np.abs(theirs - exact) / exact)))
    assert all(b < 0.75 * a for a, b in zip(errors[:-1], errors[1:], strict=False)), errors
    assert errors[-1] < 1e-4, errors
