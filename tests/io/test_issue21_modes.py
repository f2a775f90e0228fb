"""Issue 21: an indefinite rotor refused by name (not a LinAlgError), and flap fractions that
count an end mass's translation and rotary inertia in their own planes."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from pretwist import Beam, Ends, natural_frequencies
from pretwist.errors import PretwistError, UnstableError
from pretwist.model.excitation import HarmonicLoads, HarmonicPoint
from pretwist.model.laws import Law
from pretwist.responses.harmonic import harmonic_response
from pretwist.solvers.identification import flap_fractions, mode_labels

CANTILEVER = Ends.from_restraints(left="clamped", right="free")
#: The issue's root springs β1..β4 (W', W, V', V at ξ = 0), free at the tip.
SPRINGS = Ends.from_betas([1.2e6, 5.4e6, 968, 1.8e7, 0, 0, 0, 0])


def _blade() -> Beam:
    return Beam.principal(
        B1="0.5955*(1 - 0.7655*xi)**2", B2="23.709*0.5955*(1 - 0.7655*xi)**2", twist="1.258*xi", M="1 - 0.9304*xi"
    )


def _lambda2(error: UnstableError) -> float:
    found = re.search(r"Lambda\^2 = (-[0-9.e+-]+) < 0", str(error))
    assert found, str(error)
    return float(found.group(1))


# --- (A) an indefinite rotor -----------------------------------------------------------------


def test_the_issue_rotor_at_90_degrees_precone_is_unstable_by_name() -> None:
    """η = 10, δ = 0.7, βp = 90° with the tip mass and inertias: K + σM was indefinite (the spin
    softening −η² M beats the stiffness by far more than the shift σ), so LAPACK's Cholesky in
    the shifted solve raised LinAlgError.  Both solvers now raise UnstableError; Galerkin names
    the speed and Λ², and every response refuses the same way."""
    beam = _blade().with_end_mass(1.0, 0.0125, inertia_W=0.0025, inertia_V=0.0053)
    rotor = beam.rotating(10.0, hub_radius=0.70, precone=math.pi / 2)
    with pytest.raises(UnstableError, match=r"statically unstable at speed eta = 10 ") as caught:
        natural_frequencies(rotor, SPRINGS, 6)
    # −77.5911 before the tip body's inertias had their centrifugal terms: at βp = 90° the spin axis is
    # the span, and the body (j_W, j_V, none about the span: a rod along it) is softened by η² (j_W + j_V)/2
    assert _lambda2(caught.value) == pytest.approx(-90.8751, abs=1e-4)
    with pytest.raises(UnstableError, match="statically unstable"):
        natural_frequencies(rotor, SPRINGS, 6, method="transfer")
    tip = HarmonicLoads.of(points=(HarmonicPoint(at=1.0, P=1.0),))
    for method in ("direct", "modal"):
        with pytest.raises(UnstableError, match="eta = 10 "):
            harmonic_response(rotor, SPRINGS, 1.0, tip, method=method)
    # slower, the same rotor is stable: both methods agree
    slower = beam.rotating(3.0, hub_radius=0.70, precone=math.pi / 2)
    galerkin = natural_frequencies(slower, SPRINGS, 4).frequencies
    transfer = natural_frequencies(slower, SPRINGS, 4, method="transfer").frequencies
    np.testing.assert_allclose(galerkin, transfer, rtol=1e-9)


def test_the_issue_rotor_as_a_table_is_refused_by_the_sparse_solver() -> None:
    """The same blade read from 41 stations (40 elements: the sparse model, Lanczos about −σ):
    the pivots of the LDLᵀ of K + σM show the indefinite operator (Lanczos about −σ need not
    find a Λ² < −σ), and the solve shifted past the softening finds Λ² = −90.8727, as the
    transfer method's own (refused) root.  Slower it is stable, and both methods agree."""
    x = np.linspace(0.0, 1.0, 41)
    taper = 0.5955 * (1 - 0.7655 * x) ** 2
    table = Beam.principal(
        B1=Law.table(x, taper), B2=Law.table(x, 23.709 * taper), twist=Law.table(x, 1.258 * x),
        M=Law.table(x, 1 - 0.9304 * x),
    ).with_end_mass(1.0, 0.0125, inertia_W=0.0025, inertia_V=0.0053)  # fmt: skip
    with pytest.raises(UnstableError, match="eta = 10 ") as caught:
        natural_frequencies(table.rotating(10.0, hub_radius=0.7, precone=math.pi / 2), SPRINGS, 4)
    assert _lambda2(caught.value) == pytest.approx(-90.8727, abs=1e-4)  # −77.5891 without the body's rotation
    slower = table.rotating(3.0, hub_radius=0.7, precone=math.pi / 2)
    galerkin = natural_frequencies(slower, SPRINGS, 4)
    assert galerkin.resolution.startswith("40 elements")
    transfer = natural_frequencies(slower, SPRINGS, 4, method="transfer")
    np.testing.assert_allclose(galerkin.frequencies, transfer.frequencies, rtol=1e-9)


def test_at_90_degrees_precone_the_spin_softening_is_an_exact_shift() -> None:
    """βp = 90° has no centrifugal tension (cos βp = 0) and softens both planes and the tip mass's
    translation by −η² per unit mass, so without rotary inertia Λ²(η) = Λ²(0) − η² for every
    mode: an independent check of both the stable frequencies and the refused Λ² < 0."""
    beam = _blade().with_end_mass(1.0, 0.0125)
    still = natural_frequencies(beam, SPRINGS, 4).frequencies ** 2
    for method in ("galerkin", "transfer"):
        turning = natural_frequencies(
            beam.rotating(3.0, hub_radius=0.7, precone=math.pi / 2), SPRINGS, 4, method=method
        )
        np.testing.assert_allclose(turning.frequencies**2, still - 9.0, rtol=1e-9)
    with pytest.raises(UnstableError) as caught:
        natural_frequencies(beam.rotating(10.0, hub_radius=0.7, precone=math.pi / 2), SPRINGS, 4)
    assert _lambda2(caught.value) == pytest.approx(still[0] - 100.0, rel=1e-5)  # (6 digits printed)


def _random_rotor(rng: np.random.Generator, table: bool) -> tuple[Beam, Ends]:
    b1, taper = rng.uniform(0.3, 3.0), rng.uniform(-0.8, 0.6)
    ratio, turns, fall = 10.0 ** rng.uniform(0, 3), rng.uniform(0, 3), rng.uniform(0, 0.95)
    if table:  # more than 8 elements: the sparse (Lanczos) path
        x = np.linspace(0.0, 1.0, int(rng.integers(10, 25)))
        beam = Beam.principal(
            B1=Law.table(x, b1 * (1 + taper * x) ** 2), B2=Law.table(x, ratio * b1 * (1 + taper * x) ** 2),
            twist=Law.table(x, turns * x), M=Law.table(x, 1 - fall * x),
        )  # fmt: skip
    else:
        beam = Beam.principal(
            B1=f"{b1:.4g}*(1 + {taper:.3g}*xi)**2", B2=f"{ratio * b1:.5g}*(1 + {taper:.3g}*xi)**2",
            twist=f"{turns:.4g}*xi", M=f"1 - {fall:.3g}*xi",
        )  # fmt: skip
    if rng.random() < 0.7:
        mass, inertia_W, inertia_V = (10.0 ** rng.uniform(a, b) for a, b in ((-3, 0), (-4, -1), (-4, -1)))
        beam = beam.with_end_mass(1.0, float(mass), inertia_W=float(inertia_W), inertia_V=float(inertia_V))
    precone = math.pi / 2 if rng.random() < 0.5 else float(rng.uniform(-math.pi / 2, math.pi / 2))
    beam = beam.rotating(float(10.0 ** rng.uniform(-1, 1.3)), hub_radius=float(rng.uniform(0, 1)), precone=precone)
    root = [float(10.0 ** rng.uniform(-8, 8)) for _ in range(4)]
    tip = [0.0 if rng.random() < 0.5 else float(10.0 ** rng.uniform(-8, 8)) for _ in range(4)]
    return beam, Ends.from_betas(root + tip)


def test_random_rotors_return_or_raise_a_documented_error() -> None:
    """Rotating beams with precone up to 90°, springs log-uniform in [1e-8, 1e8] at the root (and
    at the tip, or free), tip masses with inertias: natural_frequencies returns or raises a
    PretwistError, never anything else (before the fix, 19 of these 400 dense cases raised
    LinAlgError).  Both outcomes occur, on dense and on sparse models."""
    outcomes: dict[tuple[bool, str], int] = {}
    for seed in range(440):
        table = seed >= 400
        beam, ends = _random_rotor(np.random.default_rng(seed), table)
        try:
            natural_frequencies(beam, ends, 4)
            outcome = "modes"
        except PretwistError as exc:
            outcome = type(exc).__name__
        except Exception as exc:  # anything else is the defect
            pytest.fail(f"seed {seed}: {type(exc).__name__}: {exc} ({beam.rotation}, {ends.describe()})")
        outcomes[table, outcome] = outcomes.get((table, outcome), 0) + 1
    for table in (False, True):
        assert outcomes.get((table, "modes"), 0) > 0 and outcomes.get((table, "UnstableError"), 0) > 0, outcomes


# --- (B) flap fractions with end inertia -----------------------------------------------------


def _planes(modes_: object) -> tuple[np.ndarray, np.ndarray]:
    """max |Ŵ| and max |V̂| of each mode on a grid."""
    shapes = modes_.shapes(np.linspace(0.0, 1.0, 201))  # type: ignore[attr-defined]
    return np.max(np.abs(shapes.W), axis=1), np.max(np.abs(shapes.V), axis=1)


def _plane_labels(flap: np.ndarray) -> list[str]:
    """``flap k`` for the k-th mode with V̂ ≡ 0, ``edge k`` for the k-th with Ŵ ≡ 0."""
    counts = {"flap": 0, "edge": 0}
    out = []
    for is_flap in flap:
        family = "flap" if is_flap else "edge"
        counts[family] += 1
        out.append(f"{family} {counts[family]}")
    return out


def test_an_untwisted_tower_with_tip_inertia_splits_exactly_by_plane() -> None:
    """A mode with V̂ ≡ 0 is all flap (φ = 1 exactly, it was 0.82 and 0.31 when the rotary inertia
    counted in the total only), and one with Ŵ ≡ 0 all edge."""
    beam = Beam.principal(B1=1.0, B2=4.0).with_end_mass(1.0, 0.3, inertia_W=0.05, inertia_V=0.02)
    modes = natural_frequencies(beam, CANTILEVER, 8)
    fractions = flap_fractions(modes)
    w, v = _planes(modes)
    flap, edge = v <= 1e-12 * w, w <= 1e-12 * v
    assert np.all(flap | edge)
    np.testing.assert_allclose(fractions[flap], 1.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fractions[edge], 0.0, rtol=0, atol=1e-12)
    assert mode_labels(fractions) == _plane_labels(flap)
    assert mode_labels(fractions)[:4] == ["flap 1", "edge 1", "flap 2", "edge 2"]


def test_a_tip_inertia_does_not_relabel_the_second_flap_mode() -> None:
    """B2/B1 = 10 with a tip rotary inertia 0.1: the second flap mode (Λ = 7.01, below edge 1 at
    √10 · 2.487) had φ = 0.60 and the first 0.43 (labelled edge 1).  Every fraction is now 1 or
    0 and the labels follow each plane in frequency order."""
    beam = Beam.principal(B1=1.0, B2=10.0).with_end_mass(1.0, 0.0, inertia=0.1)
    modes = natural_frequencies(beam, CANTILEVER, 6)
    fractions = flap_fractions(modes)
    w, v = _planes(modes)
    flap = v <= 1e-12 * w
    assert np.all(flap | (w <= 1e-12 * v))
    np.testing.assert_allclose(fractions, np.where(flap, 1.0, 0.0), rtol=0, atol=1e-12)
    assert mode_labels(fractions) == _plane_labels(flap) == ["flap 1", "flap 2", "edge 1", "edge 2", "flap 3", "flap 4"]
    np.testing.assert_allclose(modes.frequencies[2], math.sqrt(10.0) * modes.frequencies[0], rtol=1e-10)


def test_a_twisted_beam_flap_fraction_is_the_kinetic_energy_split() -> None:
    """Twisted, on root springs, with end masses of unequal inertias at both ends: φ_flap against
    the split computed here from ``modes.shapes`` on 400 Gauss points and the end values, the
    rotations split by the projector f fᵀ on the local flap direction f = (cos θ, −sin θ)."""
    twist = "0.9*xi + 0.3"
    beam = Beam.principal(B1="1.3*(1 - 0.4*xi)", B2="8*(1 - 0.3*xi)", twist=twist, M="1 - 0.5*xi")
    beam = beam.with_end_mass(0.0, 0.2, inertia_W=0.03, inertia_V=0.01)
    beam = beam.with_end_mass(1.0, 0.15, inertia_W=0.02, inertia_V=0.06)
    ends = Ends.from_betas([30.0, 400.0, 60.0, 900.0, 0, 0, 0, 0])
    modes = natural_frequencies(beam, ends, 6)
    t, w = np.polynomial.legendre.leggauss(400)
    xi, weights = 0.5 * (t + 1), 0.5 * w
    s = modes.shapes(xi)
    theta, mass = 0.9 * xi + 0.3, (1 - 0.5 * xi) * weights
    flap = np.sum(mass * (s.W * np.cos(theta) - s.V * np.sin(theta)) ** 2, axis=1)
    total = np.sum(mass * (s.W**2 + s.V**2), axis=1)
    e = modes.shapes(np.array([0.0, 1.0]))
    for k, (mu, jw, jv) in enumerate(((0.2, 0.03, 0.01), (0.15, 0.02, 0.06))):
        angle = 0.9 * k + 0.3
        f = np.array([math.cos(angle), -math.sin(angle)])
        project, inertia = np.outer(f, f), np.diag([jw, jv])
        u = np.stack([e.W[:, k], e.V[:, k]], axis=1)  # (modes, 2)
        r = np.stack([e.slope_W[:, k], e.slope_V[:, k]], axis=1)
        flap += mu * np.einsum("ni,ij,nj->n", u, project, u) + np.einsum("ni,ij,jk,nk->n", r, project, inertia, r)
        total += mu * np.sum(u**2, axis=1) + np.einsum("ni,ij,nj->n", r, inertia, r)
    np.testing.assert_allclose(total, 1.0, rtol=1e-9)  # εn = 1 with the end terms
    fractions = flap_fractions(modes)
    assert np.all((fractions > 1e-3) & (fractions < 1 - 1e-3))  # twisted: every mode mixes the planes
    np.testing.assert_allclose(fractions, flap / total, rtol=0, atol=1e-10)
