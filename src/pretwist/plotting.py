"""Figures, drawn with matplotlib (an optional extra, imported only here, lazily).

Every function writes a PNG atomically (temporary file, then rename), so a
failed plot never leaves a half-written file.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ._cli_support import write_atomically
from .errors import InvalidInputError
from .modes import Modes

__all__ = ["plot_modes"]


def _pyplot() -> Any:
    try:
        import matplotlib
    except ImportError:  # pragma: no cover - depends on the installation
        raise InvalidInputError(
            "--plot", "matplotlib", "plotting needs matplotlib: pip install 'pretwist[plot]'"
        ) from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(figure: Any, path: str | Path) -> None:
    plt = _pyplot()
    try:
        write_atomically(path, lambda tmp: figure.savefig(tmp, format="png", dpi=120))
    finally:
        plt.close(figure)


def plot_modes(modes: Modes, path: str | Path, *, points: int = 201) -> None:
    """W (solid) and V (dashed) of every mode against ξ, one panel per mode."""
    plt = _pyplot()
    xi = np.linspace(0.0, 1.0, points)
    shapes = modes.shapes(xi)
    n = modes.count
    cols = min(n, 3)
    rows = -(-n // cols)
    figure, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 2.8 * rows), squeeze=False, sharex=True)
    for k, ax in enumerate(axes.flat):
        if k >= n:
            ax.set_visible(False)
            continue
        ax.plot(xi, shapes.W[k], "-", color="C0", label="W (z)")
        ax.plot(xi, shapes.V[k], "--", color="C3", label="V (y)")
        ax.axhline(0.0, color="0.7", lw=0.6)
        ax.set_title(f"mode {k + 1}: Λ = {modes.frequencies[k]:.6g}", fontsize=9)
        if k % cols == 0:
            ax.set_ylabel("amplitude (εn = 1)")
        if k >= n - cols:
            ax.set_xlabel("ξ")
    axes.flat[0].legend(fontsize=8)
    figure.suptitle(f"mode shapes ({modes.method}, {modes.resolution})", fontsize=10)
    figure.tight_layout()
    _save(figure, path)
