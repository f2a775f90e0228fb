"""A seeded random sweep of valid problems through every command (issue 21): each run exits 0
with strict JSON, or 2 or 3 with one ``error:`` line, never 1 (an internal error).

The problems mix expressions and tables, dimensionless and SI units, rotation, end masses and
springs from 1e-8 to 1e8 at either end.
"""

from __future__ import annotations

import io
import json
import math
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import numpy as np
import pytest

from pretwist.cli import main

SEEDS = range(12)


def _law(rng: np.random.Generator, scale: float) -> str:
    if rng.uniform() < 0.5:
        return f'"{scale:.6g}*(1 - {rng.uniform(0, 0.7):.4f}*xi)**{int(rng.integers(1, 4))}"'
    xi = np.sort(np.concatenate([[0.0, 1.0], rng.uniform(0.05, 0.95, int(rng.integers(1, 6)))]))
    values = scale * (1 - rng.uniform(0, 0.6) * xi) * rng.uniform(0.8, 1.2, xi.size)
    stations, numbers = ", ".join(f"{x:.6f}" for x in xi), ", ".join(f"{v:.6g}" for v in values)
    return "{ xi = [" + stations + "], value = [" + numbers + "] }"


def _problem(rng: np.random.Generator) -> str:
    betas = [("inf" if rng.uniform() < 0.6 else f"{10 ** rng.uniform(-8, 8):.3g}") for _ in range(4)]
    betas += [("0.0" if rng.uniform() < 0.6 else f"{10 ** rng.uniform(-8, 8):.3g}") for _ in range(4)]
    if rng.uniform() < 0.5:
        betas = betas[4:] + betas[:4]  # the restraint at the other end
    lines = ["[beam]", f"B1 = {_law(rng, rng.uniform(0.5, 2))}", f"B2 = {_law(rng, 10 ** rng.uniform(0, 4))}"]
    lines += [f'twist = "{rng.uniform(-3 * math.pi, 3 * math.pi):.4f}*xi"', f"M = {_law(rng, 1.0)}"]
    lines += ["[ends]", "beta = [" + ", ".join(betas) + "]"]
    if rng.uniform() < 0.4:
        lines += ["[[ends.mass]]", f'at = "{"tip" if rng.uniform() < 0.5 else "root"}"',
                  f"mass = {rng.uniform(0, 2):.4f}", f"inertia = {rng.uniform(0, 0.2):.4f}"]  # fmt: skip
    if rng.uniform() < 0.4:
        lines += ["[rotation]", f"speed = {rng.uniform(0, 6):.4f}", f"hub_radius = {rng.uniform(0, 0.3):.4f}"]
    lines += ["[excitation]", 'P = "0.1*(1 + xi)*sin(tau)"', "[harmonic]", f"omega = {rng.uniform(0.5, 40):.4f}"]
    lines += ['P = "0.1*(1 + xi)"', "[damping]", f"zeta = {rng.uniform(0, 0.05):.4f}"]
    return "\n".join(lines) + "\n"


def _run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        status = main(argv)
    return status, out.getvalue(), err.getvalue()


def _strict(text: str) -> None:
    def refuse(token: str) -> None:
        raise AssertionError(f"non-strict JSON: {token}")

    json.loads(text, parse_constant=refuse)


@pytest.mark.parametrize("seed", SEEDS)
def test_random_valid_problems_never_end_in_an_internal_error(tmp_path: Path, seed: int) -> None:
    rng = np.random.default_rng(4200 + seed)
    path = tmp_path / "p.toml"
    path.write_text(_problem(rng))
    commands = [
        ["modes", str(path), "--count", "4", "--xi", "0,1", "--json"],
        ["modes", str(path), "--count", "3", "--xi", "1", "--json", "--polynomials"],
        ["harmonic", str(path), "--xi", "0.5,1", "--json"],
        ["response", str(path), "--xi", "1", "--tau", "0:2:0.5", "--tolerance", "1e-4", "--json"],
        ["stiffness", str(path), "--json"],
        ["shifting", str(path), "--xi", "0,1", "--json"],
    ]
    for argv in commands:
        status, out, err = _run(argv)
        assert status in (0, 2, 3), (argv[0], status, err, path.read_text())
        if status == 0:
            _strict(out)
        else:
            lines = err.strip().splitlines()
            assert len(lines) == 1 and lines[0].startswith("error:"), (argv[0], err)
