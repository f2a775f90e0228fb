"""Issue 21, items 7 and 9: table stations very close together, and very long tables.

Every table station ends a Galerkin element however short (clusters of short elements carry
relative dofs, :func:`pretwist.solvers._galerkin.node_anchors`), and a result never carries an
estimate above the tolerance asked for (ConvergenceError instead).
"""

from __future__ import annotations

import numpy as np
import pytest

from pretwist import Beam, Ends
from pretwist.errors import ConvergenceError, InvalidInputError
from pretwist.model.laws import MAX_STATIONS, Law
from pretwist.solvers.frequencies import natural_frequencies

CLAMPED_FREE = Ends.from_restraints(left="clamped", right="free")


def _close_beam(gap: float, extra: tuple[float, ...] = ()) -> Beam:
    """Five stations, 0.2 and 0.2 + gap close together, a kink of every law at each; B2/B1 ~ 20.
    ``extra`` adds stations on the same laws (another mesh of the same beam)."""
    xi = np.array([0.0, 0.2, 0.2 + gap, 0.6, 1.0])
    laws = {
        "B1": [1.0, 0.8, 0.5, 0.7, 0.3],
        "B2": [20.0, 18.0, 11.0, 14.0, 5.0],
        "twist": [0.0, 0.3, 0.35, 0.9, 1.2],
        "M": [1.0, 0.9, 0.6, 0.7, 0.4],
    }
    at = np.unique(np.concatenate([xi, extra]))
    return Beam.principal(**{k: {"xi": at, "value": np.interp(at, xi, v)} for k, v in laws.items()})


def _random_close_beam(seed: int) -> Beam:
    rng = np.random.default_rng(seed)
    inner = np.sort(rng.uniform(0.05, 0.95, 4))
    k = int(rng.integers(0, inner.size))
    xi = np.unique(np.concatenate([[0.0, 1.0], inner, [inner[k] + 10.0 ** rng.uniform(-8, -4)]]))
    b1 = rng.uniform(0.3, 1.0, xi.size)
    return Beam.principal(
        B1={"xi": xi, "value": b1},
        B2={"xi": xi, "value": b1 * rng.uniform(15.0, 25.0, xi.size)},
        twist={"xi": xi, "value": np.cumsum(rng.uniform(0.0, 0.4, xi.size))},
        M={"xi": xi, "value": rng.uniform(0.4, 1.0, xi.size)},
    )


def test_an_estimate_above_the_tolerance_is_refused() -> None:
    """At the tolerance floor the model's round-off may exceed the tolerance: then the solver
    raises instead of returning estimates above it."""
    beam = Beam.principal(B1="1 - 0.5*xi", B2="20 - 10*xi", twist="xi", M="1 - 0.3*xi")
    for tolerance in (1e-13, 1e-11):
        try:
            modes = natural_frequencies(beam, CLAMPED_FREE, 6, tolerance=tolerance)
        except ConvergenceError as error:
            assert f"{tolerance:g}" in str(error)
            continue
        assert np.all(modes.error_estimate <= tolerance * modes.frequencies)


def test_a_table_above_the_cap_is_refused_at_once() -> None:
    x = np.linspace(0.0, 1.0, MAX_STATIONS + 1)
    with pytest.raises(InvalidInputError, match=str(MAX_STATIONS)) as caught:
        Beam.principal(B1={"xi": x, "value": 1 + 0 * x}, B2=20.0, M=1.0)
    assert "B1" in str(caught.value)
    assert len(Law.table(x[::2], x[::2]).breakpoints) == x[::2].size - 2  # one per inner station


def test_close_stations_agree_with_the_transfer_method() -> None:
    beam = _close_beam(1e-4)
    modes = natural_frequencies(beam, CLAMPED_FREE, 6)
    assert np.all(modes.error_estimate <= 1e-11 * modes.frequencies)
    assert modes.resolution.startswith("4 elements")  # every station ends an element
    reference = natural_frequencies(beam, CLAMPED_FREE, 6, method="transfer")
    np.testing.assert_allclose(modes.frequencies, reference.frequencies, rtol=1e-9)


@pytest.mark.parametrize("gap", [1e-4, 1e-6, 1e-8])
def test_close_stations_do_not_depend_on_the_mesh(gap: float) -> None:
    """(The transfer method does not answer at 1e-6 and 1e-8: the same beam meshed with more
    stations on the same laws is the reference.)"""
    modes = natural_frequencies(_close_beam(gap), CLAMPED_FREE, 6)
    assert modes.resolution.startswith("4 elements")
    assert np.all(modes.error_estimate <= 1e-11 * modes.frequencies)
    other = natural_frequencies(_close_beam(gap, (0.05, 0.3, 0.45, 0.7, 0.9)), CLAMPED_FREE, 6)
    assert np.all(np.abs(modes.frequencies - other.frequencies) <= modes.error_estimate + other.error_estimate)


@pytest.mark.parametrize("seed", range(11))
def test_random_close_stations_answer_or_refuse(seed: int) -> None:
    beam = _random_close_beam(seed)
    try:
        modes = natural_frequencies(beam, CLAMPED_FREE, 6)
    except ConvergenceError:
        return
    assert np.all(modes.error_estimate <= 1e-11 * modes.frequencies)
    # the same laws meshed with more stations (the transfer method often does not answer)
    at = np.unique(np.concatenate([np.array(beam.breakpoints), [0.0, 0.33, 0.66, 1.0]]))
    tables = {name: {"xi": at, "value": getattr(beam, name)(at)} for name in ("B1", "B2", "twist", "M")}
    other = natural_frequencies(Beam.principal(**tables), CLAMPED_FREE, 6)
    assert np.all(np.abs(modes.frequencies - other.frequencies) <= modes.error_estimate + other.error_estimate)
    try:
        reference = natural_frequencies(beam, CLAMPED_FREE, 6, method="transfer")
    except ConvergenceError:
        return
    gap = np.abs(modes.frequencies - reference.frequencies)
    assert np.all(gap <= modes.error_estimate + reference.error_estimate)


def test_a_campbell_diagram_of_a_table_with_close_stations_equals_the_solve_at_each_speed() -> None:
    """The diagram's one model carries the same relative dofs as the solve that chose it."""
    from pretwist.responses.campbell import campbell_diagram

    x = np.array([0.0, 0.2, 0.2001, 0.6, 1.0])
    b1 = np.array([1.0, 0.8, 0.7, 0.5, 0.3])
    mass = np.array([1.0, 0.9, 0.85, 0.6, 0.4])
    beam = Beam.principal(
        B1={"xi": x, "value": b1}, B2={"xi": x, "value": 20 * b1}, twist={"xi": x, "value": 0.3 * x},
        M={"xi": x, "value": mass},
    )  # fmt: skip
    cantilever = Ends.from_restraints(left="clamped", right="free")
    eta = np.linspace(0.0, 4.0, 5)
    diagram = campbell_diagram(beam, cantilever, eta, 4, hub_radius=0.05)
    for k, speed in enumerate(eta):
        alone = natural_frequencies(beam.rotating(float(speed), hub_radius=0.05), cantilever, 4)
        order = np.argsort(diagram.frequencies[k])  # tracked order to ascending order
        row, estimate = diagram.frequencies[k][order], diagram.error_estimate[k][order]
        assert np.all(np.abs(row - alone.frequencies) <= estimate + alone.error_estimate)
