"""Values that are values (issue 11): laws compare, hash and pickle by their source; beams and
modes pickle with the standard library and come back equal, evaluating to the same numbers."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from pretwist import Beam, Ends, natural_frequencies
from pretwist.io.paper import fig2_blade
from pretwist.model.laws import Law, as_law


def root_taper(xi: np.ndarray) -> np.ndarray:
    """A module-level law: a callable that pickles by reference."""
    return 1.0 - 0.2 * xi


def round_trip(value: object) -> object:
    return pickle.loads(pickle.dumps(value))


@pytest.mark.parametrize(
    "law",
    [
        as_law("1 - 0.1*xi"),
        as_law(2.5),
        as_law({"xi": [0, 0.3, 1], "value": [1, 2, 4]}),
        as_law({"xi": [0, 0.3, 1], "value": [1, 2, 4], "interpolation": "pchip"}),
        as_law(root_taper),
    ],
    ids=["expression", "constant", "linear table", "pchip table", "callable"],
)
def test_laws_pickle_to_an_equal_law_with_the_same_values(law: Law) -> None:
    back = round_trip(law)
    assert back == law and hash(back) == hash(law)
    x = np.linspace(0.0, 1.0, 17)
    np.testing.assert_array_equal(back(x), law(x))


def test_laws_compare_by_their_data() -> None:
    table = {"xi": [0, 0.5, 1], "value": [1, 2, 4]}
    assert as_law(table) == as_law(dict(table)) and hash(as_law(table)) == hash(as_law(dict(table)))
    assert as_law(table) != as_law({"xi": [0, 0.5, 1], "value": [1, 2, 5]})
    assert as_law(table) != as_law({**table, "interpolation": "pchip"})
    assert as_law("1 - 0.1*xi") == as_law("1 - 0.1*xi") != as_law("1 - 0.2*xi")

    def one(x: np.ndarray) -> np.ndarray:
        return 1 + 0 * x

    def other(x: np.ndarray) -> np.ndarray:
        return 2 + 0 * x

    other.__name__ = "one"  # the same label: they still differ
    assert as_law(one) == as_law(one) and as_law(one) != as_law(other)


def test_beams_ends_and_modes_pickle() -> None:
    ends = Ends.from_restraints(left="clamped", right="free")
    beams = [
        fig2_blade(),
        Beam.fixed_frame(Byy="1 + xi", Bzz="3", Byz="0.1*xi", M={"xi": [0, 0.5, 1], "value": [1, 0.8, 0.7]}),
    ]
    for beam in beams:
        assert round_trip(beam) == beam and round_trip(ends) == ends
        for method in ("galerkin", "transfer"):
            modes = natural_frequencies(beam, ends, 3, method=method)
            back = round_trip(modes)
            assert isinstance(back, type(modes))
            np.testing.assert_array_equal(back.frequencies, modes.frequencies)
            np.testing.assert_array_equal(back.error_estimate, modes.error_estimate)
            x = np.array([0.2, 0.7, 1.0])
            np.testing.assert_array_equal(back.shapes(x).W, modes.shapes(x).W)
            np.testing.assert_array_equal(back.shapes(x).shear_V, modes.shapes(x).shear_V)


def test_results_have_to_dict_with_the_cli_json_keys() -> None:
    """Each result serialises itself; the CLI only prints it (the keys are the JSON contract)."""
    import json

    from pretwist import shifting_functions, stiffness_matrix
    from pretwist.io.output import to_json
    from pretwist.model.excitation import Excitation, HarmonicLoads
    from pretwist.responses.control import control
    from pretwist.responses.harmonic import harmonic_response
    from pretwist.responses.transient import transient_response

    beam, ends = fig2_blade(), Ends.from_restraints(left="clamped", right="free")
    xi = np.array([0.5, 1.0])
    loads = HarmonicLoads.of(F={2: 0.01})
    results = {
        "modes": (natural_frequencies(beam, ends, 2).to_dict(xi), {"frequencies", "error_estimate", "xi", "W", "V"}),
        "shifting": (shifting_functions(beam, ends).to_dict(xi), {"xi", "g", "gbar"}),
        "stiffness": (stiffness_matrix(beam).to_dict(), {"matrix", "symmetric", "dofs"}),
        "response": (
            transient_response(beam, ends, Excitation.of(F={2: "0.01*sin(tau)"}), [0.0, 1.0], modes=6).to_dict(xi),
            {"xi", "tau", "W", "V"},
        ),
        "harmonic": (
            harmonic_response(beam, ends, 1.0, loads).to_dict(xi),
            {"omega", "xi", "W", "V", "method", "error_estimate"},
        ),
        "control": (
            control(beam, ends, 1.0, loads, [1.0], [3, 4]).to_dict(xi),
            {"inputs", "condition_number", "kind", "residual", "xi", "W", "V"},
        ),
    }
    for name, (payload, keys) in results.items():
        assert set(payload) == keys, name
        assert json.loads(to_json(payload)), name
    modes = natural_frequencies(beam, ends, 2)
    np.testing.assert_array_equal(results["modes"][0]["W"], modes.shapes(xi).W)


def test_solver_settings_are_values_passed_as_method() -> None:
    """GalerkinSolver() is method='galerkin' and TransferSolver() method='transfer'; they compare,
    hash and pickle; max_unknowns is the memory option a refused solve names."""
    from pretwist import ConvergenceError, GalerkinSolver, TransferSolver

    beam, ends = fig2_blade(), Ends.from_restraints(left="clamped", right="free")
    assert GalerkinSolver() == round_trip(GalerkinSolver()) and hash(GalerkinSolver()) == hash(GalerkinSolver())
    assert GalerkinSolver(max_unknowns=10) != GalerkinSolver()
    named = natural_frequencies(beam, ends, 4)
    valued = natural_frequencies(beam, ends, 4, method=GalerkinSolver())
    np.testing.assert_array_equal(valued.frequencies, named.frequencies)
    transfer = natural_frequencies(beam, ends, 4, method=TransferSolver())
    assert transfer.method == "transfer"
    assert np.all(np.abs(transfer.frequencies - named.frequencies) <= transfer.error_estimate + named.error_estimate)
    table = Beam.principal(B1={"xi": np.linspace(0, 1, 30), "value": np.linspace(1, 0.5, 30)}, B2=20.0, twist=0.4)
    with pytest.raises(ConvergenceError, match="max_unknowns"):
        natural_frequencies(table, ends, 6, method=GalerkinSolver(max_unknowns=200))
    # start= reuses modes whatever way the method was named
    again = natural_frequencies(beam, ends, 2, method=GalerkinSolver(), start=named)
    np.testing.assert_array_equal(again.frequencies, named.frequencies[:2])


def test_results_are_keyword_only_with_read_only_arrays() -> None:
    from dataclasses import fields

    from pretwist import shifting_functions, stiffness_matrix
    from pretwist.model.excitation import HarmonicLoads
    from pretwist.responses.harmonic import HarmonicResponse, harmonic_response
    from pretwist.solvers.statics import StiffnessMatrix

    beam, ends = fig2_blade(), Ends.from_restraints(left="clamped", right="free")
    modes = natural_frequencies(beam, ends, 3)
    harmonic = harmonic_response(beam, ends, 1.0, HarmonicLoads.of(F={2: 0.01}))
    arrays = [modes.frequencies, modes.error_estimate, shifting_functions(beam, ends).coefficients]
    for array in (*arrays, stiffness_matrix(beam).paper, harmonic.boundary):
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 1.0
    for cls in (HarmonicResponse, StiffnessMatrix, type(modes)):
        assert all(f.kw_only for f in fields(cls)), cls.__name__
        with pytest.raises(TypeError):
            cls(*[None] * len(fields(cls)))


def test_typed_problems_know_their_solver_and_are_values() -> None:
    from pretwist.model.excitation import Excitation, HarmonicLoads, HarmonicPoint
    from pretwist.responses.harmonic import harmonic_response
    from pretwist.responses.problems import HarmonicProblem, ModalProblem, TransientProblem
    from pretwist.responses.transient import transient_response

    beam, ends = fig2_blade(), Ends.from_restraints(left="clamped", right="free")
    modal = ModalProblem(beam=beam, ends=ends, count=3)
    assert round_trip(modal) == modal
    np.testing.assert_array_equal(modal.solve().frequencies, natural_frequencies(beam, ends, 3).frequencies)
    loads = HarmonicLoads.of(F={2: 0.01}, points=(HarmonicPoint(at=0.5, P=0.003),))
    harmonic = HarmonicProblem(beam=beam, ends=ends, omega=1.0, loads=loads, method="modal", modes=12)
    assert round_trip(harmonic) == harmonic
    x = np.array([0.5, 1.0])
    expected = harmonic_response(beam, ends, 1.0, loads, method="modal", modes=12).amplitudes(x)
    np.testing.assert_array_equal(harmonic.solve().amplitudes(x)[0], expected[0])
    excitation = Excitation.of(F={2: "0.01*sin(tau)"})
    transient = TransientProblem(beam=beam, ends=ends, excitation=excitation, tau=(0.0, 0.5, 1.0), modes=8)
    np.testing.assert_array_equal(
        transient.solve().displacements(x)[0],
        transient_response(beam, ends, excitation, [0.0, 0.5, 1.0], modes=8).displacements(x)[0],
    )


def test_time_functions_and_transient_problems_pickle_and_compare_by_data() -> None:
    from pretwist.model.excitation import Excitation
    from pretwist.model.timefunctions import TimeFunction, as_space_time_function
    from pretwist.responses.problems import TransientProblem

    series = TimeFunction.samples([0, 1, 2], [0, 1, 0])
    assert round_trip(series) == series and series != TimeFunction.samples([0, 1, 2], [0, 1, 0.5])
    assert round_trip(TimeFunction.expression("sin(tau)")) == TimeFunction.expression("sin(tau)")

    def ramp(t: np.ndarray) -> np.ndarray:
        return t

    def other(t: np.ndarray) -> np.ndarray:
        return 2 * t

    other.__name__ = "ramp"
    assert TimeFunction.from_callable(ramp) != TimeFunction.from_callable(other)
    load = as_space_time_function("0.1*xi*tau", field_name="P")
    assert round_trip(load) == load and load != as_space_time_function("0.2*xi*tau", field_name="P")
    excitation = Excitation.of(F={2: "0.01*sin(tau)"}, P="0.1*xi*tau")
    problem = TransientProblem(
        beam=fig2_blade(), ends=Ends.from_restraints(left="clamped", right="free"), excitation=excitation,
        tau=(0.0, 0.5, 1.0), modes=6,
    )  # fmt: skip
    back = round_trip(problem)
    assert back == problem
    np.testing.assert_array_equal(back.solve().displacements([1.0])[0], problem.solve().displacements([1.0])[0])


def test_the_modal_layer_projections_are_orthonormality_and_the_closed_form() -> None:
    """ModalQuadrature, the one place of the mass product (Eq. 44) and the load projection:
    the modes of a table blade are mass-orthonormal under it, and on a uniform hinged-hinged
    beam (Wn = sqrt(2) sin n pi xi) a unit load projects to sqrt(2) (1 - cos n pi)/(n pi)."""
    from pretwist.solvers.modes import ModalQuadrature

    x = np.linspace(0.0, 1.0, 25)
    table = Beam.principal(
        B1={"xi": x, "value": 1 - 0.5 * x}, B2={"xi": x, "value": 30 * (1 - 0.5 * x)}, twist={"xi": x, "value": x},
        M={"xi": x, "value": 1 - 0.3 * x**2},
    )  # fmt: skip
    modes = natural_frequencies(table, Ends.from_restraints(left="clamped", right="free"), 8)
    quadrature = ModalQuadrature.of(table, modes)
    gram = quadrature.mass_projection(quadrature.shape_w.T, quadrature.shape_v.T)
    np.testing.assert_allclose(gram, np.eye(8), atol=1e-11)
    transfer = natural_frequencies(table, Ends.from_restraints(left="clamped", right="free"), 8, method="transfer")
    np.testing.assert_allclose(modes.norms(), 1.0, atol=1e-11)  # eps_n of Eq. (44), by the same layer
    np.testing.assert_allclose(transfer.norms(), 1.0, atol=1e-9)  # normalised by the operator's own product
    hinged = natural_frequencies(
        Beam.fixed_frame(Byy=1.0, Bzz=2.0), Ends.from_restraints(left="hinged", right="hinged"), 6
    )
    q = ModalQuadrature.of(Beam.fixed_frame(Byy=1.0, Bzz=2.0), hinged)
    ones, zeros = np.ones_like(q.points), np.zeros_like(q.points)
    projected = q.load_projection(ones, zeros)
    w_plane = np.max(np.abs(hinged.shapes(np.linspace(0.05, 0.95, 7)).W), axis=1) > 0.1  # the z-plane modes
    for k in np.nonzero(w_plane)[0]:
        order = round(float(np.sqrt(hinged.frequencies[k])) / np.pi)
        expected = np.sqrt(2) * (1 - np.cos(order * np.pi)) / (order * np.pi)
        assert abs(abs(projected[k]) - abs(expected)) <= 1e-12, (k, order)
    assert np.count_nonzero(w_plane) >= 3
