"""Every example is a script and a test: its main() returns the key numbers asserted here."""

import importlib.util
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def load(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_example2_stiffness():
    numbers = load("example2_stiffness").main()
    assert numbers["asymmetry"] < 1e-12
    assert numbers["null_space_dimension"] == 4
    assert numbers["error_estimate"] < 1e-8
    # regression value from pretwist 0.1.0, equal to shooting's end shear to 1e-10
    # (test_statics); rel 1e-11 is ~10x the method's error estimate, relative
    assert numbers["k_W0_W0"] == pytest.approx(17.295042313555626, rel=1e-11)
    # a unit tip shear in z deflects the twisted cantilever in both planes
    assert numbers["tip_W_under_unit_tip_shear_W"] > 0
    assert abs(numbers["tip_V_under_unit_tip_shear_W"]) > 1e-3


def test_modes_fig2():
    numbers = load("modes_fig2").main()
    assert numbers["max_method_difference"] < 1e-9
    assert numbers["max_error_estimate"] < 1e-12
    # untwisted, the first mode is the weak-plane (B1) cantilever mode; B and M both taper
    # towards the tip, which lifts it above the uniform 1.87510407^2 = 3.516; twist lifts it more
    assert 3.516 < numbers["Lambda1_untwisted"] < numbers["Lambda1"]


def test_table1():
    numbers = load("table1").main()
    # 14 of 15 printed entries of row b to four decimals; the 15th is the double-rounding
    # case documented in VALIDATION.md (0.10794962 against a printed 0.1080)
    assert numbers["entries_matching_row_b"] == 14
    assert numbers["W_tau5_xi06"] == pytest.approx(0.1079496152, abs=2e-9)


def test_example3_and_fig2():
    numbers = load("example3_control").main()
    # Fig. 2's conclusion: xi(2 - xi)Phi changes the tip amplitude most, xi^2 Phi least
    assert numbers["change_root"] > numbers["change_linear"] > numbers["change_square"] > 0
    # the direct solution and the modal series (61)-(63) give the same control inputs
    assert numbers["max_relative_method_difference"] < 1e-8
    # physical estimate: at omega = 1 << Lambda_1 the root translation that cancels the tip
    # motion is about minus the tip amplitude (2.5e-4 in z): the printed -0.04757 is ~200x that
    assert -3e-4 < numbers["F2_tip"] < -2e-4


PROBLEMS = sorted((Path(__file__).resolve().parents[1] / "examples" / "problems").glob("*.toml"))


def test_there_are_example_problem_files() -> None:
    assert len(PROBLEMS) >= 3


@pytest.mark.parametrize("path", PROBLEMS, ids=[p.stem for p in PROBLEMS])
def test_every_example_problem_file_loads_and_runs(path: Path, capsys) -> None:
    """Each file in examples/problems loads, and the commands its tables call for run on it."""
    import json

    from pretwist.cli import main
    from pretwist.io.problem_file import load_problem

    if "[sweep]" in path.read_text():  # a sweep: its first and last cases validate and solve
        from pretwist.sweep import load_sweep_job, solve_case

        job = load_sweep_job(path, "modes", count=2)
        for index in (0, len(job.sweep) - 1):
            outcome = solve_case(job.task(index))
            assert not outcome.error and len(outcome.rows) == 2, outcome.error
        return
    problem = load_problem(path)
    commands = [["modes", str(path), "--count", "2", "--json"]]
    if problem.excitation is not None and problem.excitation.has_boundary_inputs:
        commands.append(["response", str(path), "--tau", "0:1:0.5", "--xi", "1", "--json"])
    if problem.harmonic is not None and problem.omega is not None:
        commands.append(["harmonic", str(path), "--xi", "1", "--json"])
    for command in commands:
        assert main(command) == 0, command
        assert json.loads(capsys.readouterr().out)


def test_nrel_elastodyn():
    """The NREL 5-MW blade from its ElastoDyn files: the first flap and edge frequencies are the
    ones the blade is known for (0.68 and 1.09 Hz, in agreement with pybmodes to its 3 digits in
    benchmarks/blades.py), and the twist moves them by under 1%."""
    numbers = load("nrel_elastodyn").main()
    assert numbers["length_m"] == 61.5
    assert numbers["twisted_labels"][:3] == ["flap 1", "edge 1", "flap 2"]
    flap, edge = numbers["untwisted_hz"][0], numbers["untwisted_hz"][1]
    assert flap == pytest.approx(0.67703155, rel=1e-7) and edge == pytest.approx(1.08996394, rel=1e-7)
    assert abs(numbers["twisted_hz"][0] / flap - 1) < 0.01
    assert abs(sum(numbers["polynomials"]["BldFl1Sh"]) - 1) < 1e-12


def test_campbell_nrel():
    """The NREL blade's Campbell diagram to rated speed: the labels of its first six modes, flap 1
    at rest at 0.6777 Hz (the blade's known value) rising under rotation, edge 1 barely moving,
    continuous tracks, and estimates far below the digits shown."""
    numbers = load("campbell_nrel").main()
    assert numbers["labels"] == ["flap 1", "edge 1", "flap 2", "edge 2", "flap 3", "flap 4"]
    assert numbers["hz_at_rest"][0] == pytest.approx(0.67770, abs=5e-6)
    assert numbers["hz_at_rated"][0] > 1.05 * numbers["hz_at_rest"][0]  # centrifugal stiffening
    assert abs(numbers["hz_at_rated"][1] / numbers["hz_at_rest"][1] - 1) < 0.02  # spin softening offsets it
    assert numbers["min_mac"] > 0.99 and numbers["max_error_estimate_hz"] < 1e-9


def test_base_motion_transient():
    """The NREL root moved 0.5 m: the tip overshoots, then rings about 0.5 m at the first flap
    period (1/0.6777 Hz), with a truncation estimate far below the motion."""
    numbers = load("base_motion_transient").main()
    assert numbers["tip_peak_m"] > 0.6
    assert numbers["tip_mean_after_4_s_m"] == pytest.approx(0.5, rel=0.05)  # a window of whole periods would be exact
    assert numbers["ringing_period_s"] == pytest.approx(numbers["first_flap_period_s"], rel=0.01)
    assert numbers["first_flap_period_s"] == pytest.approx(1 / 0.67770, rel=1e-4)
    assert numbers["truncation_estimate"] < 1e-6


def test_harmonic_sweep():
    """The damped frequency response peaks at the first three natural frequencies (within the band
    step and the damping's shift ζ²Λ), and undamped modal equals direct to 1e-9."""
    numbers = load("harmonic_sweep").main()
    peaks, lam, step = numbers["peaks"], numbers["natural_frequencies"], numbers["band_step"]
    assert len(peaks) == 3
    for peak, natural in zip(peaks, lam, strict=False):
        assert abs(peak - natural) <= 2 * step + 0.02**2 * natural
    assert numbers["modal_minus_direct"] < 1e-9


def test_sweep_fig2():
    """The Fig. 2 sweep on local Dask workers, on 7 angles: every row equals the direct harmonic
    solution computed in this process (examples/example3_control.py's Fig. 2 curves)."""
    import numpy as np

    numbers = load("sweep_fig2").main(angles=7)
    assert numbers["cases"] == 21 and numbers["failed"] == 0
    curves = load("example3_control").fig2_curves(np.linspace(0.0, np.pi, 7))
    tip = np.hypot(numbers["abs_W"], numbers["abs_V"])
    expected = np.concatenate([np.hypot(w, v) for w, v in curves.values()])
    np.testing.assert_allclose(tip, expected, rtol=1e-12)
