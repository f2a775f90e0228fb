"""The command-line contract of `pretwist modes`."""

import json
from pathlib import Path

import numpy as np
import pytest

from conftest import assert_cli_rejects
from pretwist import Ends, natural_frequencies
from pretwist.cli import main
from pretwist.io.paper import fig2_beam_toml, fig2_blade

FIG2 = (
    fig2_beam_toml()
    + """
[ends]
left = "clamped"
right = "free"
"""
)


@pytest.fixture
def fig2_file(tmp_path: Path) -> Path:
    path = tmp_path / "fig2.toml"
    path.write_text(FIG2)
    return path


def test_modes_json_contract(capsys, fig2_file):
    code = main(["modes", str(fig2_file), "--count", "4", "--xi", "0,0.5,1", "--json"])
    out, err = capsys.readouterr()
    assert code == 0 and err == ""
    data = json.loads(out)
    # Modes.to_dict, and modal_report: labels and flap fractions (the ElastoDyn polynomials only for
    # blades in their own units, or with --polynomials)
    assert set(data) == {"frequencies", "error_estimate", "xi", "W", "V", "labels", "flap_fraction"}
    # a half turn of twist: mode 1's kinetic energy lies mostly off the local flapwise direction
    fractions = np.array(data["flap_fraction"])
    assert data["labels"][0] == "edge 1" and fractions[0] < 0.5 and np.all((fractions >= 0) & (fractions <= 1))
    assert main(["modes", str(fig2_file), "--count", "4", "--xi", "0,0.5,1", "--json", "--polynomials"]) == 0
    asked = json.loads(capsys.readouterr().out)
    assert set(asked["elastodyn"]) >= {"BldFl1Sh", "BldFl2Sh", "BldEdgSh", "residual", "absent"}
    assert asked["elastodyn"]["absent"] == {}
    assert data["xi"] == [0.0, 0.5, 1.0]
    assert np.shape(data["W"]) == (4, 3) and np.shape(data["V"]) == (4, 3)
    beam = fig2_blade()
    ref = natural_frequencies(beam, Ends.from_restraints(left="clamped", right="free"), 4, method="transfer")
    np.testing.assert_allclose(data["frequencies"], ref.frequencies, rtol=1e-10)
    assert all(0 <= e < 1e-10 * f for e, f in zip(data["error_estimate"], data["frequencies"], strict=True))
    np.testing.assert_allclose(np.array(data["W"])[:, 0], 0.0, atol=1e-14)  # clamped root


def test_modes_transfer_method_and_table(capsys, fig2_file):
    code = main(["modes", str(fig2_file), "--count", "2", "--method", "transfer"])
    out, _ = capsys.readouterr()
    assert code == 0 and "transfer" in out and "Lambda" in out and "mode 2" in out


def test_modes_plot_is_written(fig2_file, tmp_path):
    target = tmp_path / "modes.png"
    assert main(["modes", str(fig2_file), "--count", "3", "--plot", str(target)]) == 0
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []  # no temporary left


@pytest.mark.parametrize(
    "args, field",
    [
        (["--count", "0"], "--count"),
        (["--count", "100000"], "--count"),
        (["--count", "two"], "--count"),
        (["--xi", ""], "--xi"),
        (["--xi", "0,,1"], "--xi"),
        (["--xi", "0:1"], "--xi"),
        (["--xi", "0,1.01"], "--xi"),
        (["--xi", "-0.5,0.5"], "--xi"),
        (["--method", "magic"], "--method"),
        (["--tolerance", "0"], "--tolerance"),
        (["--tolerance", "big"], "--tolerance"),
    ],
)
def test_bad_modes_arguments(tmp_path, fig2_file, args, field):
    plot = tmp_path / "never.png"
    assert_cli_rejects(["modes", str(fig2_file), *args, "--plot", str(plot), "--json"], field)
    assert not plot.exists()


def test_rigid_body_modes_through_the_cli(capsys, tmp_path):
    path = tmp_path / "ff.toml"
    path.write_text('[beam]\nByy = 2\nBzz = 5\n[ends]\nleft = "free"\nright = "free"\n')
    assert main(["modes", str(path), "--count", "5", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["frequencies"][:4] == [0.0, 0.0, 0.0, 0.0]
    assert data["frequencies"][4] == pytest.approx(4.730040744862704**2 * 2**0.5, rel=1e-11)


def test_a_solver_that_gives_up_exits_3_with_one_error_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Status 3 ("not converged") is kept apart from status 2 ("your input is wrong")."""
    import pretwist.responses.problems
    from pretwist import ConvergenceError

    def gives_up(*args: object, **kwargs: object) -> None:
        raise ConvergenceError("natural frequencies did not converge to 1e-11")

    problem = tmp_path / "p.toml"
    problem.write_text('[beam]\nByy = 1\nBzz = 1\n[ends]\nleft = "clamped"\nright = "free"\n')
    monkeypatch.setattr(pretwist.responses.problems, "natural_frequencies", gives_up)
    assert pretwist.cli.main(["modes", str(problem)]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error:") and "did not converge" in err[0]


def test_modes_tolerance_is_passed_to_the_solver(fig2_file, monkeypatch, capsys):
    import pretwist.responses.problems

    seen = {}

    def spy(*args, **kwargs):
        seen.update(kwargs)
        return natural_frequencies(*args, **kwargs)

    monkeypatch.setattr(pretwist.responses.problems, "natural_frequencies", spy)
    assert main(["modes", str(fig2_file), "--count", "3", "--tolerance", "1e-6", "--json"]) == 0
    assert seen["tolerance"] == 1e-6 and seen["method"] == "galerkin"
    assert len(json.loads(capsys.readouterr().out)["frequencies"]) == 3
