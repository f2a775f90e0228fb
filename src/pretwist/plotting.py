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
from .response import Transient
from .units import Scaling

__all__ = ["plot_modes", "plot_response", "plot_frf", "plot_fig2", "plot_fig3"]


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


_MAX_PANELS = 24


def plot_modes(modes: Modes, path: str | Path, *, points: int = 201, scaling: Scaling | None = None) -> None:
    """W (solid) and V (dashed) of every mode against ξ, one panel per mode; with an SI
    ``scaling``, against x in metres, with the frequencies in Hz and the flap/edge labels.

    Parameters
    ----------
    modes
        The modes to draw (the first 24).
    path
        The PNG to write (atomically).
    points
        Stations per curve.
    scaling
        The SI scaling of the problem, or None.

    Examples
    --------
    >>> import tempfile
    >>> from pretwist import Beam, Ends, natural_frequencies
    >>> path = Path(tempfile.mkdtemp()) / "modes.png"
    >>> plot_modes(natural_frequencies(Beam.uniform(), Ends.from_restraints(left="clamped", right="free"), 2), path)
    >>> path.stat().st_size > 10_000
    True
    """
    from .identification import flap_fractions, mode_labels

    plt = _pyplot()
    xi = np.linspace(0.0, 1.0, points)
    shapes = modes.shapes(xi)
    labels = mode_labels(flap_fractions(modes))
    position = xi if scaling is None else scaling.length * xi
    n = min(modes.count, _MAX_PANELS)  # a figure of sane size: the first 24 modes
    cols = min(n, 3 if n <= 9 else 4)
    rows = -(-n // cols)
    figure, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 2.8 * rows), squeeze=False, sharex=True)
    for k, ax in enumerate(axes.flat):
        if k >= n:
            ax.set_visible(False)
            continue
        ax.plot(position, shapes.W[k], "-", color="C0", label="W (z, flapwise)")
        ax.plot(position, shapes.V[k], "--", color="C3", label="V (y, edgewise)")
        ax.axhline(0.0, color="0.7", lw=0.6)
        if scaling is None:
            ax.set_title(f"mode {k + 1} ({labels[k]}): Λ = {modes.frequencies[k]:.6g}", fontsize=9)
        else:
            hz = float(scaling.hertz(modes.frequencies[k]))
            ax.set_title(f"mode {k + 1} ({labels[k]}): {hz:.5g} Hz", fontsize=9)
        if k % cols == 0:
            ax.set_ylabel("amplitude (εn = 1)")
        if k >= n - cols:
            ax.set_xlabel("ξ" if scaling is None else "x (m)")
    axes.flat[0].legend(fontsize=8)
    shown = f"first {n} of {modes.count} modes, " if n < modes.count else ""
    figure.suptitle(f"mode shapes ({shown}{modes.method}, {modes.resolution})", fontsize=10)
    figure.tight_layout()
    _save(figure, path)


def plot_response(result: Transient, path: str | Path, *, stations: int = 101, scaling: Scaling | None = None) -> None:
    """W and V over (ξ, τ) as two colour maps, with the tip histories below; with an SI
    ``scaling``, over x in metres and t in seconds, displacements in metres.

    Parameters
    ----------
    result
        A transient response.
    path
        The PNG to write (atomically).
    stations
        Stations of the (ξ, τ) maps.
    scaling
        The SI scaling of the problem, or None.

    Examples
    --------
    >>> import tempfile
    >>> from pretwist import Beam, Ends
    >>> from pretwist.excitation import Excitation
    >>> from pretwist.response import transient_response
    >>> r = transient_response(Beam.uniform(), Ends.from_restraints(left="clamped", right="hinged"),
    ...                        Excitation.of(F={6: "0.01*tau**2"}), np.linspace(0, 2, 21))
    >>> path = Path(tempfile.mkdtemp()) / "r.png"
    >>> plot_response(r, path)
    >>> path.stat().st_size > 10_000
    True
    """
    plt = _pyplot()
    xi = np.linspace(0.0, 1.0, stations)
    w, v = result.displacements(xi)
    qw, qv = result.quasi_static(xi)
    unit = 1.0 if scaling is None else scaling.length
    position = xi * unit
    time = result.tau if scaling is None else scaling.seconds(result.tau)
    w, v, qw, qv = w * unit, v * unit, qw * unit, qv * unit
    x_label, t_label = ("ξ", "τ") if scaling is None else ("x (m)", "t (s)")
    suffix = "" if scaling is None else " (m)"
    figure, axes = plt.subplots(2, 2, figsize=(10, 6.5), gridspec_kw={"height_ratios": [3, 2]})
    for ax, field, name in ((axes[0, 0], w, "W (z)"), (axes[0, 1], v, "V (y)")):
        limit = float(np.max(np.abs(field))) or 1.0
        image = ax.pcolormesh(position, time, field, shading="auto", cmap="RdBu_r", vmin=-limit, vmax=limit)
        figure.colorbar(image, ax=ax)
        ax.set_xlabel(x_label)
        ax.set_ylabel(t_label)
        ax.set_title(name + suffix)
    for ax, field, quasi, name in ((axes[1, 0], w, qw, "W"), (axes[1, 1], v, qv, "V")):
        # the station where the dynamic part (total minus quasi-static) is largest
        k = int(np.argmax(np.max(np.abs(field - quasi), axis=0)))
        ax.plot(time, field[:, k], label="total")
        ax.plot(time, quasi[:, k], "--", label="quasi-static (shifting functions)")
        ax.set_xlabel(t_label)
        where = f"ξ = {xi[k]:.2f}" if scaling is None else f"x = {position[k]:.3g} m"
        ax.set_title(f"{name}({where}){suffix}", fontsize=9)
        ax.legend(fontsize=8)
    figure.suptitle(
        f"transient response, {result.modes.count} modes (truncation estimate {result.truncation_estimate:.1e})",
        fontsize=10,
    )
    figure.tight_layout()
    _save(figure, path)


def plot_campbell(
    speeds: np.ndarray, frequencies: np.ndarray, labels: tuple[str, ...] | list[str], path: str | Path, *, si: bool,
    rated: float | None = None,
) -> None:  # fmt: skip
    """The tracked modes against rotor speed, with the 1P…6P excitation lines (Hz against rpm
    for SI problems, Λ against η otherwise), and a vertical line at the ``rated`` speed.

    Examples
    --------
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "campbell.png"
    >>> rpm = np.linspace(0, 12, 5)
    >>> plot_campbell(rpm, np.column_stack([0.7 + 0.001 * rpm**2, 1.1 + 0 * rpm]), ["flap 1", "edge 1"], path, si=True,
    ...               rated=12.1)
    >>> path.exists()
    True
    """
    plt = _pyplot()
    figure, ax = plt.subplots(figsize=(7.5, 5))
    for j, label in enumerate(labels):
        style = "-" if label.startswith("flap") else "--"
        ax.plot(speeds, frequencies[:, j], style, marker=".", ms=3, label=label)
    top = float(np.max(frequencies)) * 1.05
    one_per_rev = speeds / 60.0 if si else speeds  # 1P: rpm/60 Hz, or Λ = η (both rad per τ)
    for n in range(1, 7):
        line = n * one_per_rev
        ax.plot(speeds, line, ":", color="0.55", lw=0.8)
        inside = np.nonzero(line <= top)[0]
        if inside.size:
            k = inside[-1]
            ax.annotate(f"{n}P", (speeds[k], line[k]), fontsize=7, color="0.4")
    if rated is not None:
        ax.axvline(rated, color="0.2", lw=1.0)
        ax.annotate(f"rated {rated:g}" + (" rpm" if si else ""), (rated, 0.97 * top), fontsize=8, ha="right")
    ax.set_ylim(0.0, top)
    ax.set_xlabel("rotor speed (rpm)" if si else "η")
    ax.set_ylabel("frequency (Hz)" if si else "Λ")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    ax.set_title("Campbell diagram (tracked by MAC)", fontsize=10)
    figure.tight_layout()
    _save(figure, path)


def plot_frf(
    omega: np.ndarray, xi: np.ndarray, w: np.ndarray, v: np.ndarray, path: str | Path, *, scaling: Scaling | None = None
) -> None:
    """|W| and |V| against ϖ at the last station (log scale); with an SI ``scaling``, against
    the frequency in Hz, with the amplitudes in metres at x in metres.

    Parameters
    ----------
    omega
        The excitation frequencies.
    xi
        The stations of ``w`` and ``v`` (the last one is drawn).
    w, v
        Complex amplitudes (n_omega, n_xi).
    path
        The PNG to write (atomically).
    scaling
        The SI scaling of the problem, or None.

    Examples
    --------
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "frf.png"
    >>> w = np.array([[1.0 + 0j], [2.0 + 0j]])
    >>> plot_frf(np.array([1.0, 2.0]), np.array([1.0]), w, 0.5 * w, path)
    >>> path.exists()
    True
    """
    plt = _pyplot()
    figure, ax = plt.subplots(figsize=(7, 4))
    if scaling is None:
        x, unit, where = omega, 1.0, f"ξ = {xi[-1]:g}"
    else:
        x, unit, where = omega / (2 * np.pi * scaling.time), scaling.length, f"x = {scaling.length * xi[-1]:g} m"
    ax.semilogy(x, unit * np.abs(w[:, -1]) + 1e-300, label=f"|W({where})|")
    ax.semilogy(x, unit * np.abs(v[:, -1]) + 1e-300, "--", label=f"|V({where})|")
    ax.set_xlabel("ϖ" if scaling is None else "frequency (Hz)")
    ax.set_ylabel("amplitude" if scaling is None else "amplitude (m)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    figure.tight_layout()
    _save(figure, path)


def plot_fig2(phi: np.ndarray, curves: dict[str, tuple[np.ndarray, np.ndarray]], path: str | Path) -> None:
    """Fig. 2 of the paper: tip amplitudes |W(1)|, |V(1)| against the tip pretwist Φ, per law.

    Parameters
    ----------
    phi
        Tip angles Φ in radians.
    curves
        For each law's label, (Ŵ(1), V̂(1)) against Φ.
    path
        The PNG to write (atomically).

    Examples
    --------
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "fig2.png"
    >>> phi = np.linspace(0, np.pi, 3)
    >>> plot_fig2(phi, {"θ = ξΦ": (np.ones(3), np.zeros(3))}, path)
    >>> path.exists()
    True
    """
    plt = _pyplot()
    figure, axes = plt.subplots(1, 2, figsize=(10, 4))
    for k, (label, (w, v)) in enumerate(curves.items()):
        axes[0].plot(np.degrees(phi), np.abs(w), f"C{k}-", label=label)
        axes[1].plot(np.degrees(phi), np.abs(v), f"C{k}--", label=label)
    for ax, name in zip(axes, ("|W(1)|", "|V(1)|"), strict=True):
        ax.set_xlabel("tip pretwist Φ (degrees)")
        ax.set_ylabel(name)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    figure.suptitle("Fig. 2: P = 0.003 sin τ δ(ξ − 0.5), tapered cantilever", fontsize=10)
    figure.tight_layout()
    _save(figure, path)


def plot_fig3(xi: np.ndarray, cases: dict[str, tuple[np.ndarray, np.ndarray]], path: str | Path) -> None:
    """Fig. 3 of the paper: W(ξ) and V(ξ) amplitudes without and with the three controls.

    Parameters
    ----------
    xi
        Stations.
    cases
        For each case's label, (Ŵ, V̂) at ``xi``.
    path
        The PNG to write (atomically).

    Examples
    --------
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "fig3.png"
    >>> xi = np.linspace(0, 1, 5)
    >>> plot_fig3(xi, {"a: no control": (xi, -xi)}, path)
    >>> path.exists()
    True
    """
    plt = _pyplot()
    figure, axes = plt.subplots(1, 2, figsize=(10, 4))
    for k, (label, (w, v)) in enumerate(cases.items()):
        axes[0].plot(xi, w, f"C{k}-", label=label)
        axes[1].plot(xi, v, f"C{k}--", label=label)
    for ax, name in zip(axes, ("Ŵ(ξ)", "V̂(ξ)"), strict=True):
        ax.axhline(0.0, color="0.7", lw=0.6)
        ax.set_xlabel("ξ")
        ax.set_ylabel(name)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    figure.suptitle("Fig. 3: boundary control of the θ = πξ cantilever", fontsize=10)
    figure.tight_layout()
    _save(figure, path)
