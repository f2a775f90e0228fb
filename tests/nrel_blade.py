"""The NREL 5-MW blade shipped in the package (src/pretwist/datasets/nrel_5mw, NREL's r-test
original), read by hand (no file reader of the package), for the tests and the benchmarks.  It
fails loudly when the file is missing."""

from __future__ import annotations

from pathlib import Path

import numpy as np

DECK = Path(__file__).resolve().parents[1] / "src" / "pretwist" / "datasets" / "nrel_5mw"
DATA = DECK / "5MW_Baseline" / "NRELOffshrBsline5MW_Blade.dat"
MAIN = DECK / "5MW_Land_DLL_WTurb" / "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"


def nrel_columns() -> dict[str, np.ndarray]:
    """BlFract, StrcTwst [deg], BMassDen [kg/m] times the file's AdjBlMs (1.04536), FlpStff and
    EdgStff [N m^2], by the names xi, twist_deg, mass, flap, edge; 49 stations."""
    assert DATA.exists(), f"the NREL 5-MW blade file is expected at {DATA} (shipped in the package)"
    rows = []
    for line in DATA.read_text().splitlines():
        parts = line.split()
        if len(parts) == 6:  # BlFract PitchAxis StrcTwst BMassDen FlpStff EdgStff
            try:
                rows.append([float(p) for k, p in enumerate(parts) if k != 1])
            except ValueError:
                continue
    table = np.array(rows)
    assert table.shape == (49, 5)
    (factor,) = [float(line.split()[0]) for line in DATA.read_text().splitlines() if "AdjBlMs" in line]
    x, twist, mass, flap, edge = table.T
    return {"xi": x, "twist_deg": twist, "mass": mass * factor, "flap": flap, "edge": edge}


def dimensionless(columns: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """B1, B2 over the root flap rigidity, M over the root mass, twist in radians."""
    return {
        "xi": columns["xi"],
        "B1": columns["flap"] / columns["flap"][0],
        "B2": columns["edge"] / columns["flap"][0],
        "twist": np.deg2rad(columns["twist_deg"]),
        "M": columns["mass"] / columns["mass"][0],
    }


def resampled(stations: int) -> dict[str, np.ndarray]:
    """The dimensionless properties at ``stations`` equally spaced stations (read linearly)."""
    d = dimensionless(nrel_columns())
    x = np.linspace(0.0, 1.0, stations)
    return {"xi": x, **{k: np.interp(x, d["xi"], d[k]) for k in ("B1", "B2", "twist", "M")}}
