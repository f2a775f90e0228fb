"""ElastoDyn polynomial fits never fail a command and never put NaN in JSON (issue 21, item 1).

They are fitted for blades in their own units (SI problems, ElastoDyn decks) or when asked
(``--polynomials``), only where the family exists; a degenerate pair (B1 = B2) is fitted along
the principal directions at the tip; a fit that cannot be made is named in ``absent``.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from pretwist import Beam, Ends, natural_frequencies
from pretwist.cli import main
from pretwist.io.polynomials import elastodyn_polynomials

CANTILEVER = Ends.from_restraints(left="clamped", right="free")


def _strict(text: str) -> dict:
    def refuse(token: str) -> None:
        raise AssertionError(f"non-strict JSON: {token}")

    return json.loads(text, parse_constant=refuse)


def _modes(tmp_path: Path, body: str, capsys, *extra: str) -> dict:
    path = tmp_path / "p.toml"
    path.write_text(body + '[ends]\nleft = "clamped"\nright = "free"\n')
    assert main(["modes", str(path), "--count", "6", "--json", *extra]) == 0
    return _strict(capsys.readouterr().out)


@pytest.mark.parametrize(
    "body",
    [
        '[beam]\nB1 = 1\nB2 = 1\ntwist = "pi*xi"\n',  # a degenerate pair at every frequency
        "[beam]\nB1 = 1\nB2 = 1e4\n[[ends.mass]]\nat = 1\nmass = 0.5\ninertia = 0.1\n",
        "[beam]\nB1 = 1\nB2 = 3\n[[ends.mass]]\nat = 1\nmass = 1e12\n",  # a tip mass of 1e12
    ],
    ids=["symmetric-twisted", "B2-1e4-tip-body", "tip-mass-1e12"],
)
def test_modes_json_is_strict_and_never_fails_for_a_fit(tmp_path, capsys, body) -> None:
    plain = _modes(tmp_path, body, capsys)
    assert "elastodyn" not in plain  # a dimensionless beam: no fit unless asked
    asked = _modes(tmp_path, body, capsys, "--polynomials")["elastodyn"]
    for block in ("BldFl1Sh", "BldFl2Sh", "BldEdgSh"):
        if block in asked["absent"]:
            assert block not in asked and asked["absent"][block]  # named, with its reason
        else:
            coefficients = np.array(asked[block])
            assert np.all(np.isfinite(coefficients)) and abs(coefficients.sum() - 1) < 1e-12


def test_a_degenerate_pair_is_fitted_along_the_principal_directions() -> None:
    """B1 = B2 untwisted: every frequency is double, any combination is a mode; the flap fit is
    of the pure-W combination, so it equals the fit of a beam whose planes are apart (B2 = 7)."""
    symmetric = elastodyn_polynomials(natural_frequencies(Beam.principal(B1=1.3, B2=1.3), CANTILEVER, 6))
    apart = elastodyn_polynomials(natural_frequencies(Beam.principal(B1=1.3, B2=7.0), CANTILEVER, 8))
    for block in ("BldFl1Sh", "BldFl2Sh"):
        assert np.allclose(symmetric[block], apart[block], atol=1e-9, rtol=0)
    # the uniform cantilever's first mode is the same shape in either plane
    assert np.allclose(symmetric["BldEdgSh"], apart["BldFl1Sh"], atol=1e-9, rtol=0)


def test_a_missing_family_is_absent_with_its_reason() -> None:
    modes = natural_frequencies(Beam.principal(B1=1.0, B2=1e4), CANTILEVER, 2)
    fitted = elastodyn_polynomials(modes)
    assert fitted["absent"] == {"BldEdgSh": "no edge 1 among the 2 modes computed"}
    assert set(fitted["residual"]) == {"BldFl1Sh", "BldFl2Sh"}


def test_the_decks_check_has_all_three_blocks(capsys) -> None:
    """A real deck (the NREL 5-MW) has all three families: its check reports every block."""
    from pretwist.datasets import nrel_5mw

    assert main(["elastodyn", str(nrel_5mw().blade), "--length", "61.5", "--check", "--json"]) == 0
    assert set(_strict(capsys.readouterr().out)["check"]) == {"BldFl1Sh", "BldFl2Sh", "BldEdgSh"}
