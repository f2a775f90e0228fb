"""Real blade tables: the NREL 5-MW blade and random tables, against the shooting reference.

The NREL 5-MW blade file shipped in the package (NREL's r-test original) is read and
made dimensionless by hand here (EI and rho A divided by their root values; AdjBlMs applied),
so these tests do not depend on a file reader of the package.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse

from conftest import assert_cli_rejects
from nrel_blade import dimensionless, nrel_columns, resampled
from pretwist import Beam, Ends, InvalidInputError, natural_frequencies, shifting_functions
from pretwist.model.structure import Structure
from pretwist.solvers._galerkin import Discretisation, SampledBeam, assemble
from pretwist.solvers._galerkin_modes import sturm_missed as _sturm_missed
from reference.shooting_reference import refine_roots, static_states

FLOOR = 2e-14  # the shooting reference moves by < 1e-15 between rtol 1e-12 and 3e-14 (measured); 20x that
CANTILEVER = Ends.from_restraints(left="clamped", right="free")


def nrel_beam(interpolation: str) -> Beam:
    d = dimensionless(nrel_columns())
    return beam_of(d, interpolation)


def beam_of(d: dict[str, np.ndarray], interpolation: str) -> Beam:
    return Beam.principal(
        **{k: {"xi": d["xi"], "value": d[k]} for k in ("B1", "B2", "twist", "M")}, interpolation=interpolation
    )


def _check_against_shooting(beam: Beam, ends: Ends, count: int) -> None:
    modes = natural_frequencies(beam, ends, count)  # the default settings
    roots, bracketed = refine_roots(beam, ends.beta, modes.frequencies**2)
    assert bracketed.all()
    reference = np.sqrt(roots)
    error = np.abs(modes.frequencies - reference)
    assert np.all(error <= 1e-10 * reference)
    floor = FLOOR * reference
    assert np.all(error <= modes.error_estimate + floor)  # honest
    assert np.all(modes.error_estimate <= 100 * np.maximum(error, floor))  # and sharp (within 100x)


@pytest.mark.parametrize("interpolation", ["linear", "pchip"])
def test_nrel_blade_frequencies_against_shooting(interpolation: str) -> None:
    """The default solve failed here (ConvergenceError after 10 s at the unknown cap)."""
    _check_against_shooting(nrel_beam(interpolation), CANTILEVER, 10)


def test_linear_and_pchip_readings_differ_by_more_than_any_mesh_error() -> None:
    linear = natural_frequencies(nrel_beam("linear"), CANTILEVER, 6)
    pchip = natural_frequencies(nrel_beam("pchip"), CANTILEVER, 6)
    gap = np.max(np.abs(linear.frequencies / pchip.frequencies - 1))
    assert gap > 1e-4 and gap > 1e4 * np.max(linear.error_estimate / linear.frequencies)


@pytest.mark.parametrize("stations", [5, 20, 120])
def test_random_tables_against_shooting(stations: int) -> None:
    rng = np.random.default_rng(stations)
    # jittered stations, at least 0.3/stations apart (the solvers' own test cases)
    x = np.linspace(0.0, 1.0, stations)
    x[1:-1] += rng.uniform(-0.35, 0.35, stations - 2) / (stations - 1)
    base = np.exp(-1.5 * x) * (1 + 0.2 * rng.uniform(-1, 1, stations))
    beam = Beam.principal(
        B1={"xi": x, "value": base},
        B2={"xi": x, "value": 30 * base * (1 + 0.1 * rng.uniform(-1, 1, stations))},
        twist={"xi": x, "value": 1.2 * (1 - x) ** 2 + 0.05 * rng.uniform(-1, 1, stations)},
        M={"xi": x, "value": np.exp(-x) * (1 + 0.1 * rng.uniform(-1, 1, stations))},
    )
    ends = Ends.from_betas([math.inf, 2e3, math.inf, 40.0, 0.0, 0.0, 1e-3, 0.0])
    _check_against_shooting(beam, ends, 6)


@pytest.mark.parametrize(("stations", "interpolation"), [(10, "linear"), (300, "pchip"), (1000, "linear")])
def test_resampled_nrel_tables_from_10_to_1000_stations_against_shooting(stations: int, interpolation: str) -> None:
    """At 1000 stations the estimate was 80x below the difference from shooting (1.2e-12): the
    energies of 999 elements carry round-off that the nested levels share, so the floor now
    grows with the element count.  The reference moves by < 1.4e-14 there between DOP853 rtol
    1e-13 and 3e-14 (VALIDATION.md), so FLOOR holds at every size."""
    beam = beam_of(resampled(stations), interpolation)
    modes = natural_frequencies(beam, CANTILEVER, 4 if stations > 500 else 6)  # the reference's cost
    roots, bracketed = refine_roots(beam, CANTILEVER.beta, modes.frequencies**2)
    assert bracketed.all()
    reference = np.sqrt(roots)
    error = np.abs(modes.frequencies - reference)
    floor = FLOOR * reference
    assert np.all(error <= 1e-10 * reference)
    assert np.all(error <= modes.error_estimate + floor)
    assert np.all(modes.error_estimate <= 100 * np.maximum(error, floor))


def test_nrel_shifting_functions_against_shooting() -> None:
    """Shifting functions of table beams failed with an internal error."""
    beam = nrel_beam("linear")
    sf = shifting_functions(beam, CANTILEVER)
    edges, states = static_states(beam, CANTILEVER.beta)
    values = sf.evaluate(edges)
    for mine, j in ((values.g, 0), (values.slope, 1), (values.gbar, 4), (values.slope_bar, 5)):
        theirs = states[:, j, :].T
        size = np.maximum(np.max(np.abs(states[:, 0, :]), axis=0), np.max(np.abs(states[:, 4, :]), axis=0))
        assert np.all(np.max(np.abs(mine - theirs), axis=1) <= 1e-9 * size)


def test_sturm_count_finds_a_mode_that_is_missing() -> None:
    beam = nrel_beam("linear")
    edges = np.array([0.0, *beam.breakpoints, 1.0])
    disc = Discretisation(edges, 11)
    K, M, free = assemble(SampledBeam.of(Structure(beam, CANTILEVER), disc))
    assert scipy.sparse.issparse(K)  # 48 elements: the sparse path
    modes = natural_frequencies(beam, CANTILEVER, 6)
    freq, error = modes.frequencies, modes.error_estimate
    assert _sturm_missed(K, M, freq, error) == 0
    assert _sturm_missed(K, M, np.delete(freq, 2), np.delete(error, 2)) == 1


@pytest.mark.parametrize(
    ("xi", "value", "field"),
    [
        ([0, 0.5, 0.5, 1], [1, 2, 3, 4], "duplicated station"),
        ([0, 0.6, 0.4, 1], [1, 2, 3, 4], "below the one before"),
        ([0], [1], "at least two stations"),
        ([0, 0.5, 1], [1, 2], "one value for each station"),
    ],
)
def test_bad_tables_name_the_station(xi: list[float], value: list[float], field: str) -> None:
    with pytest.raises(InvalidInputError, match=field):
        Beam.principal(B1={"xi": xi, "value": value}, B2=2.0)


def test_a_non_positive_rigidity_in_a_table_names_the_station() -> None:
    with pytest.raises(InvalidInputError, match=r"beam\.B1 \(table\).*station 2 of 3 \(xi = 0\.5\)"):
        Beam.principal(B1={"xi": [0, 0.5, 1], "value": [1, 0, 1]}, B2=2.0)
    with pytest.raises(InvalidInputError, match=r"beam\.M \(table\).*-1 at station 3 of 4"):
        Beam.principal(B1=1.0, B2=2.0, M={"xi": [0, 0.25, 0.5, 1], "value": [1, 1, -1, 1]})


@pytest.mark.parametrize(
    ("table", "named"),
    [
        ("{ xi = [0, 0.5, 0.5, 1], value = [1, 2, 3, 4] }", "duplicated station"),
        ("{ xi = [0, 0.6, 0.4, 1], value = [1, 2, 3, 4] }", "below the one before"),
        ("{ xi = [0], value = [1] }", "at least two stations"),
        ("{ xi = [0, 0.5, 1], value = [1, 2] }", "one value for each station"),
        ("{ xi = [0, 0.5, 1], value = [1, -2, 1] }", "station 2 of 3"),
    ],
)
def test_bad_tables_exit_2_with_one_line_naming_the_table(tmp_path: Path, table: str, named: str) -> None:
    problem = tmp_path / "bad.toml"
    problem.write_text(f'[beam]\nB1 = {table}\nB2 = 2.0\n[ends]\nleft = "clamped"\nright = "free"\n')
    assert_cli_rejects(["modes", str(problem)], "B1")
    assert_cli_rejects(["modes", str(problem)], named)


def test_stations_far_closer_than_the_rest_end_elements_of_their_own() -> None:
    """Stations 8.5e-6 apart made an element whose stiffness (~1e15) swamped double precision:
    the frequencies were 7e-4 wrong with estimates of 1e-11.  Merging them into one element hid
    that, but left the kink inside a polynomial (issue 21: p up to 901).  Every station now ends
    an element, the short one's nodes carried as scaled differences from an anchor node."""
    x = np.array([0.0, 0.3, 0.3 + 8.5e-6, 0.6, 0.8, 0.9, 0.95, 0.97, 0.98, 0.99, 1.0])
    values = 1.0 - 0.5 * x
    values[2] *= 1 + 2e-3  # a real kink pair at the close stations
    beam = Beam.principal(B1={"xi": x, "value": values}, B2={"xi": x, "value": 20 * values}, twist=0.3)
    modes = natural_frequencies(beam, CANTILEVER, 4)
    assert modes.resolution.startswith("10 elements")
    roots, bracketed = refine_roots(beam, CANTILEVER.beta, modes.frequencies**2)
    assert bracketed.all()
    error = np.abs(modes.frequencies - np.sqrt(roots))
    assert np.all(error <= 1e-10 * np.sqrt(roots))


def test_raising_the_count_reuses_the_modes() -> None:
    """start=: enough modes are returned as they are; more start at the last resolution."""
    beam = nrel_beam("linear")
    ten = natural_frequencies(beam, CANTILEVER, 10)
    five = natural_frequencies(beam, CANTILEVER, 5, start=ten)
    np.testing.assert_array_equal(five.frequencies, ten.frequencies[:5])
    np.testing.assert_array_equal(five.shapes([0.3, 1.0]).W, ten.shapes([0.3, 1.0]).W[:5])
    twenty = natural_frequencies(beam, CANTILEVER, 20, start=ten)
    fresh = natural_frequencies(beam, CANTILEVER, 20)
    assert int(twenty.resolution.split("p = ")[1].split()[0]) >= int(ten.resolution.split("p = ")[1].split()[0])
    gap = np.abs(twenty.frequencies - fresh.frequencies)
    assert np.all(gap <= twenty.error_estimate + fresh.error_estimate)
    with pytest.raises(InvalidInputError, match="start"):
        natural_frequencies(beam, Ends.from_restraints(left="clamped", right="hinged"), 20, start=ten)


def test_modal_solvers_take_modes_and_eigen_options_on_the_nrel_blade() -> None:
    """frequency_response, harmonic_response and control with modes= computed Modes or a count:
    each equals its other readings, within its estimate (and control the exact one)."""
    from pretwist import HarmonicLoads, control, frequency_response, harmonic_response

    beam = nrel_beam("linear")
    loads = HarmonicLoads.of(F={2: 0.01})  # a root displacement through the rigid restraint
    modes = natural_frequencies(beam, CANTILEVER, 30)
    omega = 0.5 * float(modes.frequencies[0])
    given = frequency_response(beam, CANTILEVER, [omega, 3.4 * omega], loads, [1.0], modes=modes)
    counted = frequency_response(beam, CANTILEVER, [omega, 3.4 * omega], loads, [1.0], modes=30)
    np.testing.assert_allclose(given[0], counted[0], rtol=1e-12)
    direct = harmonic_response(beam, CANTILEVER, omega, loads)
    modal = harmonic_response(beam, CANTILEVER, omega, loads, method="modal", modes=modes)
    w_direct, _ = direct.amplitudes([1.0])
    w_modal, _ = modal.amplitudes([1.0])
    assert abs(w_modal[0] - w_direct[0]) <= modal.truncation_estimate + direct.truncation_estimate
    exact = control(beam, CANTILEVER, omega, loads, [1.0], [3, 4])
    chosen = control(beam, CANTILEVER, omega, loads, [1.0], [3, 4], method="modal", tolerance=1e-7)
    given = control(beam, CANTILEVER, omega, loads, [1.0], [3, 4], method="modal", modes=modes)
    for i in (3, 4):  # the count chosen for 1e-7; 30 modes of a root slope input leave ~2e-5
        assert abs(chosen.inputs[i] - exact.inputs[i]) <= 1e-6 * abs(exact.inputs[i])
        assert abs(given.inputs[i] - exact.inputs[i]) <= 1e-4 * abs(exact.inputs[i])
    with pytest.raises(InvalidInputError, match="options"):
        control(beam, CANTILEVER, omega, loads, [1.0], [3, 4], modes_count=3)


def test_root_motion_transient_of_the_nrel_blade_meets_its_tolerance() -> None:
    """The automatic count (12, 24, then predicted) against 150 modes, within the estimates."""
    from pretwist.model.excitation import Excitation
    from pretwist.responses.transient import transient_response

    beam = nrel_beam("linear")
    ends = Ends.from_betas([math.inf, math.inf, math.inf, math.inf, 0.0, 0.0, 0.0, 0.0])
    excitation = Excitation.of(F={2: "0.02*(1 - cos(2*tau))", 4: "0.01*sin(1.5*tau)**2"})
    tau = np.linspace(0.0, 10.0, 201)
    auto = transient_response(beam, ends, excitation, tau)
    counts = [c for c, _ in auto.convergence]
    assert counts[:2] == [12, 24] and len(counts) <= 4
    reference = transient_response(beam, ends, excitation, tau, modes=150)
    xi = np.linspace(0.0, 1.0, 21)
    (w, v), (W, V) = auto.displacements(xi), reference.displacements(xi)
    error = max(np.max(np.abs(w - W)), np.max(np.abs(v - V)))
    scale = max(np.max(np.abs(W)), np.max(np.abs(V)))
    assert error <= auto.truncation_estimate + auto.integration_estimate + reference.truncation_estimate
    assert error <= 1e-6 * scale
