"""Figures, drawn with matplotlib (an optional extra, imported only here, lazily).

Every function writes a PNG atomically (temporary file, then rename), so a
failed plot never leaves a half-written file.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from ..errors import InvalidInputError
from ..io.output import write_atomically
from ..responses.transient import Transient
from ..solvers.frequencies import Modes
from ..units import Scaling, rpm_to_hertz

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
    from ..solvers.identification import flap_fractions, mode_labels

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
    >>> from pretwist.model.excitation import Excitation
    >>> from pretwist.responses.transient import transient_response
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
    position, time = xi, result.tau
    si = scaling is not None
    if scaling is not None:  # metres and seconds
        position, time = scaling.metres(xi), scaling.seconds(result.tau)
        w, v, qw, qv = (scaling.metres(a) for a in (w, v, qw, qv))
    figure, axes = plt.subplots(2, 2, figsize=(10, 6.5), gridspec_kw={"height_ratios": [3, 2]})
    _response_maps(figure, axes[0], position, time, (w, v), si)
    _tip_histories(axes[1], xi, position, time, (w, v), (qw, qv), si)
    figure.suptitle(
        f"transient response, {result.modes.count} modes (truncation estimate {result.truncation_estimate:.1e})",
        fontsize=10,
    )
    figure.tight_layout()
    _save(figure, path)


def _response_maps(
    figure: Any, axes: Any, position: np.ndarray, time: np.ndarray, fields: tuple[np.ndarray, np.ndarray], si: bool
) -> None:
    """W and V over (position, time) as colour maps on the two ``axes``, symmetric about 0."""
    x_label, t_label = ("x (m)", "t (s)") if si else ("ξ", "τ")
    suffix = " (m)" if si else ""
    for ax, field, name in ((axes[0], fields[0], "W (z)"), (axes[1], fields[1], "V (y)")):
        limit = float(np.max(np.abs(field))) or 1.0
        image = ax.pcolormesh(position, time, field, shading="auto", cmap="RdBu_r", vmin=-limit, vmax=limit)
        figure.colorbar(image, ax=ax)
        ax.set_xlabel(x_label)
        ax.set_ylabel(t_label)
        ax.set_title(name + suffix)


def _tip_histories(
    axes: Any, xi: np.ndarray, position: np.ndarray, time: np.ndarray, fields: tuple[np.ndarray, np.ndarray],
    quasi_static: tuple[np.ndarray, np.ndarray], si: bool,
) -> None:  # fmt: skip
    """W and V against time on the two ``axes``, total and quasi-static, each at the station where
    the dynamic part is largest."""
    t_label = "t (s)" if si else "τ"
    suffix = " (m)" if si else ""
    panels = ((axes[0], fields[0], quasi_static[0], "W"), (axes[1], fields[1], quasi_static[1], "V"))
    for ax, field, quasi, name in panels:
        # the station where the dynamic part (total minus quasi-static) is largest
        k = int(np.argmax(np.max(np.abs(field - quasi), axis=0)))
        ax.plot(time, field[:, k], label="total")
        ax.plot(time, quasi[:, k], "--", label="quasi-static (shifting functions)")
        ax.set_xlabel(t_label)
        where = f"x = {position[k]:.3g} m" if si else f"ξ = {xi[k]:.2f}"
        ax.set_title(f"{name}({where}){suffix}", fontsize=9)
        ax.legend(fontsize=8)


class CampbellCrossing(NamedTuple):
    """A tracked mode meeting an excitation line nP at or below the top speed, as
    :func:`plot_campbell` returns them: rpm and Hz for SI problems, η and Λ otherwise.

    Examples
    --------
    >>> CampbellCrossing("flap 1", 5, 8.4, 0.7).speed
    8.4
    """

    label: str  # the tracked mode (its column's label)
    n: int  # the line nP
    speed: float  # the rotor speed of the crossing: rpm (SI) or η
    frequency: float  # the frequency there, on the line: n·rpm/60 Hz (SI) or Λ = n·η


_MOST_HARMONICS = 30  # nP lines drawn at most; a diagram needing more gets a zoom on the low ones
_ZOOM_HARMONICS = 6  # the zoom shows (at least) the lines 1P…6P
_LINE_LABEL_SIZE = 7.0  # points


def _excitation(n: int, speed: np.ndarray, si: bool) -> np.ndarray:
    """The line nP at ``speed``: n·rpm/60 Hz, or Λ = n·η (both are rad per τ); ``n * speed`` first,
    so that a sample on a crossing gives the mode's frequency exactly."""
    return np.asarray(rpm_to_hertz(n * speed) if si else n * speed, dtype=float)


def _harmonics_needed(highest: float, one_p: float) -> int:
    """The smallest n ≥ 1 with n·``one_p`` ≥ ``highest`` (``one_p``: 1P at the top speed)."""
    if not (one_p > 0.0 and np.isfinite(one_p) and np.isfinite(highest)):
        return _ZOOM_HARMONICS  # no rotation: the traditional 1P…6P
    n = max(1, math.ceil(min(highest / one_p, 1e6)))
    while n > 1 and (n - 1) * one_p >= highest:
        n -= 1
    while n * one_p < highest:
        n += 1
    return n


def _campbell_crossings(
    speeds: np.ndarray, frequencies: np.ndarray, labels: Sequence[str], harmonics: int, top: float, si: bool
) -> list[CampbellCrossing]:
    """Each mode's crossings with 1P…``harmonics``P at speeds in (0, ``top``]: where the
    difference frequency − nP changes sign between two samples, its zero by linear interpolation;
    a sample where it is zero, once."""
    found: list[CampbellCrossing] = []
    for j, label in enumerate(labels):
        for n in range(1, harmonics + 1):
            g = frequencies[:, j] - _excitation(n, speeds, si)
            at: list[float] = [float(s) for s in speeds[g == 0.0]]
            for k in np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0):
                a, b = float(speeds[k]), float(speeds[k + 1])
                at.append(min(max(a + (b - a) * float(g[k] / (g[k] - g[k + 1])), a), b))
            found += [
                CampbellCrossing(str(label), n, s, float(rpm_to_hertz(n * s) if si else n * s))
                for s in sorted(at) if 0.0 < s <= top
            ]  # fmt: skip
    return found


def _spread(targets: Sequence[float], gap: float, low: float, high: float) -> list[float]:
    """Positions as near the increasing ``targets`` as they can be (least squares) while at least
    ``gap`` apart, kept inside [``low``, ``high``] when they fit: adjacent overlapping labels are
    merged into blocks, each centred on its own targets."""
    blocks: list[tuple[int, float]] = []  # (labels, Σ (target − gap·rank in the block))
    for target in targets:
        count, total = 1, float(target)
        while blocks and total / count < blocks[-1][1] / blocks[-1][0] + blocks[-1][0] * gap:
            c, s = blocks.pop()
            total, count = s + total - count * c * gap, count + c  # these follow the c labels before
        blocks.append((count, total))
    positions = [s / c + m * gap for c, s in blocks for m in range(c)]
    last = len(positions) - 1
    for i in range(last, -1, -1):  # pushed down from the top, then up from the bottom
        positions[i] = min(positions[i], high - (last - i) * gap)
    for i in range(last + 1):
        positions[i] = max(positions[i], low + i * gap)
    return positions


def _label_lines(
    ax: Any, harmonics: Sequence[int], right: float, y_top: float, si: bool, size: tuple[float, float], *,
    inside: bool,
) -> None:  # fmt: skip
    """Label each line nP where it leaves the axes (right edge or top), without overlap: outside
    the axes with a leader line when moved (``inside``: just inside, on a white ground);
    ``size`` is the axes' (width, height) in points."""
    width, height = size
    one_p = float(_excitation(1, np.array(right), si))
    gap = 1.15 * _LINE_LABEL_SIZE
    sideways = [n for n in harmonics if n * one_p <= y_top]
    upwards = [n for n in harmonics if n * one_p > y_top]
    style: dict[str, Any] = {"fontsize": _LINE_LABEL_SIZE, "color": "0.3", "annotation_clip": False}
    if inside:
        style["bbox"] = {"boxstyle": "square,pad=0.05", "fc": "white", "ec": "none", "alpha": 0.8}
    leader = {"arrowstyle": "-", "color": "0.6", "lw": 0.5, "shrinkA": 0, "shrinkB": 0}
    wanted = [n * one_p / y_top * height for n in sideways]
    placed = _spread(wanted, gap, 0.5 * gap, height - 0.5 * gap)
    moved = [abs(at - want) > 1.5 and not inside for want, at in zip(wanted, placed, strict=True)]
    shift = -3 if inside else 12 if any(moved) else 4  # room for the leaders to slope
    for n, want, at, lead in zip(sideways, wanted, placed, moved, strict=True):
        ax.annotate(
            f"{n}P", (right, n * one_p), xytext=(shift, at - want), textcoords="offset points",
            ha="right" if inside else "left", va="center",
            arrowprops={**leader, "relpos": (0.0, 0.5)} if lead else None, **style,
        )  # fmt: skip
    # the steeper lines leave through the top, at the speed where nP reaches y_top
    exits = [y_top / float(_excitation(n, np.array(1.0), si)) for n in upwards]
    wanted = [x / right * width for x in exits][::-1]  # increasing speed: decreasing n
    gap = 0.65 * _LINE_LABEL_SIZE * (2 + len(str(max(upwards, default=1))))
    for n, x, want, at in zip(upwards[::-1], exits[::-1], wanted, _spread(wanted, gap, 0.0, width), strict=True):
        lead = abs(at - want) > 1.5 and not inside
        ax.annotate(
            f"{n}P", (x, y_top), xytext=(at - want, -3 if inside else 3), textcoords="offset points", ha="center",
            va="top" if inside else "bottom", arrowprops={**leader, "relpos": (0.5, 0.0)} if lead else None, **style,
        )  # fmt: skip


def _draw_campbell(
    ax: Any, speeds: np.ndarray, frequencies: np.ndarray, labels: Sequence[str], harmonics: Sequence[int],
    crossings: Sequence[CampbellCrossing], right: float, y_top: float, si: bool, rated: float | None,
) -> None:  # fmt: skip
    """The modes, the lines nP of ``harmonics``, the ``crossings`` (open circles in the mode's
    colour) and the rated speed on ``ax``, limited to [0, right] × [0, y_top]."""
    colours = {}
    for j, label in enumerate(labels):
        style = "-" if label.startswith("flap") else "--"
        (curve,) = ax.plot(speeds, frequencies[:, j], style, marker=".", ms=3, lw=1.3, label=label, zorder=3)
        colours[label] = curve.get_color()
    ends = np.array([0.0, right])
    for n in harmonics:
        ax.plot(ends, _excitation(n, ends, si), ":", color="0.5", lw=0.8, zorder=2)
    for c in crossings:
        ax.plot(c.speed, c.frequency, "o", ms=4, mfc="none", mec=colours.get(c.label, "k"), mew=0.9, zorder=4)
    if rated is not None:
        ax.axvline(rated, color="0.2", lw=1.0, zorder=1)
    ax.set_xlim(0.0, right)
    ax.set_ylim(0.0, y_top)


def _diagram_samples(
    speeds: np.ndarray, frequencies: np.ndarray, harmonics: Sequence[int], crossings: Sequence[CampbellCrossing],
    right: float, y_top: float, si: bool, line_weight: float = 1.0,
) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Points of what the diagram shows, in axes fraction, and their weights for :func:`_least_hidden`:
    samples of the modes (3 each), of the lines (``line_weight``) and the crossings (30)."""
    x = np.linspace(0.0, right, 241)
    points = [np.column_stack([x, np.interp(x, speeds, frequencies[:, j])]) for j in range(frequencies.shape[1])]
    weights = [np.full(x.size, 3.0) for _ in points]
    for n in harmonics:
        points.append(np.column_stack([x, _excitation(n, x, si)]))
        weights.append(np.full(x.size, line_weight))
    points.append(np.array([[c.speed, c.frequency] for c in crossings]).reshape(-1, 2))
    weights.append(np.full(len(crossings), 30.0))
    return np.concatenate(points) / np.array([right, y_top]), np.concatenate(weights)


def _least_hidden(
    xy: np.ndarray, weight: np.ndarray, boxes: Sequence[tuple[float, float, float, float]], penalty: float = 0.0
) -> int:
    """The first of ``boxes`` (x0, y0, x1, y1, axes fraction) covering the least weight of ``xy``,
    plus ``penalty`` per unit of its top below the first box's."""
    scores = [
        float(weight[(xy[:, 0] > x0) & (xy[:, 0] < x1) & (xy[:, 1] > y0) & (xy[:, 1] < y1)].sum())
        + penalty * (boxes[0][3] - y1)
        for x0, y0, x1, y1 in boxes
    ]  # fmt: skip
    return int(np.argmin(scores))


def _box_samples(box: tuple[float, float, float, float], weight: float) -> tuple[np.ndarray, np.ndarray]:
    """A grid of points over ``box`` (axes fraction), each of ``weight``: an obstacle for another box."""
    x0, y0, x1, y1 = box
    gx, gy = np.meshgrid(np.linspace(x0, x1, 12), np.linspace(y0, y1, 6))
    return np.column_stack([gx.ravel(), gy.ravel()]), np.full(gx.size, weight)


def plot_campbell(
    speeds: np.ndarray, frequencies: np.ndarray, labels: tuple[str, ...] | list[str], path: str | Path, *, si: bool,
    rated: float | None = None,
) -> list[CampbellCrossing]:  # fmt: skip
    """The tracked modes against rotor speed (Hz against rpm for SI problems, Λ against η
    otherwise) with the excitation lines nP far enough to meet them, their crossings marked, and a
    vertical line at the ``rated`` speed.

    The lines run from 1P to the first one that reaches the highest frequency shown at the top
    speed (``rated``, else the last speed), at most 30P; when more would be needed (the NREL 5-MW
    blade's six modes need 41), an inset zooms on the low-frequency region of 1P…6P and the lowest
    mode.  Each line is labelled where it leaves the axes, moved apart (with a leader) where the
    labels would overlap.

    Parameters
    ----------
    speeds
        Rotor speeds, increasing: rpm (``si``) or η.
    frequencies
        Each tracked mode's frequency at each speed, (n_speeds, n_modes): Hz (``si``) or Λ.
    labels
        Each mode's label (``flap k`` drawn solid, others dashed).
    path
        The PNG to write (atomically).
    si
        Speeds in rpm and frequencies in Hz (1P = rpm/60), else η and Λ (1P: Λ = η).
    rated
        The rated speed: marked, and the top speed of the lines and crossings; None: the last speed.

    Returns
    -------
    list of CampbellCrossing
        Every crossing of a mode with a drawn line nP at a speed in (0, top speed]: (label, n,
        speed, frequency), the speed where frequency − nP, interpolated linearly between the
        speed samples, is zero; by mode, then n, then speed.

    Examples
    --------
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "campbell.png"
    >>> rpm = np.linspace(0, 12, 5)
    >>> crossings = plot_campbell(rpm, np.column_stack([0.7 + 0.001 * rpm**2, 1.1 + 0 * rpm]), ["flap 1", "edge 1"],
    ...                           path, si=True, rated=12.1)
    >>> [(c.label, c.n, round(c.speed, 3)) for c in crossings]
    [('flap 1', 5, 9.497), ('flap 1', 6, 7.6), ('edge 1', 6, 11.0)]
    >>> path.exists()
    True
    """
    plt = _pyplot()
    d = _campbell_layout(speeds, frequencies, labels, si, rated)
    figure, ax = plt.subplots(figsize=(7.5, 5))
    _draw_campbell(ax, d.speeds, d.frequencies, d.labels, d.harmonics, d.crossings, d.right, d.y_top, si, d.rated)
    points = _dress_campbell(plt, figure, ax, d)
    obstacles = [] if rated is None else [_label_rated(ax, d, rated, points)]
    if d.needed > _MOST_HARMONICS:
        _zoom(plt, ax, d, points, obstacles)
    _label_lines(ax, d.harmonics, d.right, d.y_top, si, points, inside=False)
    _save(figure, path)
    return d.crossings


@dataclass(frozen=True)
class _Campbell:
    """A Campbell diagram's data and extent: the modes, the lines nP drawn (1P…``harmonics[-1]``P of the
    ``needed``), the crossings, the axes [0, ``right``] × [0, ``y_top``], 1P at the right edge and the
    rated speed."""

    speeds: np.ndarray
    frequencies: np.ndarray
    labels: list[str]
    si: bool
    harmonics: list[int]
    needed: int
    crossings: list[CampbellCrossing]
    right: float
    y_top: float
    one_p: float
    rated: float | None

    def samples(self, line_weight: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
        """:func:`_diagram_samples` of this diagram."""
        return _diagram_samples(self.speeds, self.frequencies, self.harmonics, self.crossings, self.right,
                                self.y_top, self.si, line_weight)  # fmt: skip


def _campbell_layout(
    speeds: np.ndarray, frequencies: np.ndarray, labels: Sequence[str], si: bool, rated: float | None
) -> _Campbell:
    """The lines nP needed to reach the highest frequency at the top speed (at most 30), their
    crossings with the modes, and the axes' extent."""
    speeds = np.asarray(speeds, dtype=float).ravel()
    frequencies = np.asarray(frequencies, dtype=float).reshape(speeds.size, -1)
    names = [str(label) for label in labels]
    top = float(speeds[-1]) if rated is None else float(rated)
    right = max(float(speeds[-1]), top) or 1.0  # (a diagram at rest only: an axis to 1)
    shown = frequencies[np.isfinite(frequencies)]
    highest = float(shown.max()) if shown.size else 1.0
    needed = _harmonics_needed(highest, float(_excitation(1, np.array(top), si)))
    harmonics = list(range(1, min(needed, _MOST_HARMONICS) + 1))
    crossings = _campbell_crossings(speeds, frequencies, names, len(harmonics), top, si)
    y_top = 1.05 * highest if highest > 0 else 1.0
    one_p = float(_excitation(1, np.array(right), si))  # 1P at the right edge
    return _Campbell(
        speeds=speeds, frequencies=frequencies, labels=names, si=si, harmonics=harmonics, needed=needed,
        crossings=crossings, right=right, y_top=y_top, one_p=one_p, rated=rated,
    )  # fmt: skip


def _dress_campbell(plt: Any, figure: Any, ax: Any, d: _Campbell) -> tuple[float, float]:
    """The axis labels, the grid, the legend below the axes and the title naming the lines drawn; then
    the layout, with a margin on the right for the lines' labels.  Returns the axes' size in points."""
    ax.set_xlabel("rotor speed (rpm)" if d.si else "η")
    ax.set_ylabel("frequency (Hz)" if d.si else "Λ")
    ax.grid(True, alpha=0.3)
    handles, _ = ax.get_legend_handles_labels()
    handles += [
        plt.Line2D([], [], ls=":", color="0.5", lw=0.8, label="nP excitation"),
        plt.Line2D([], [], ls="none", marker="o", ms=4, mfc="none", mec="0.2", label="crossing ≤ top speed"),
    ]  # fmt: skip
    ax.legend(handles=handles, fontsize=8, ncol=min(len(handles), 4), loc="upper center",
              bbox_to_anchor=(0.5, -0.11), frameon=False)  # fmt: skip
    shown_lines = "line 1P" if len(d.harmonics) == 1 else f"lines 1P–{d.harmonics[-1]}P"
    if d.needed > len(d.harmonics):
        shown_lines += f" of the {d.needed} needed"
    on_top = d.harmonics[-1] * d.one_p > d.y_top  # a label above the axes
    ax.set_title(f"Campbell diagram (tracked by MAC), {shown_lines}", fontsize=10, pad=14 if on_top else 6)
    figure.tight_layout(rect=(0.0, 0.0, 1.0 - 0.4 / 7.5, 1.0))  # the lines' labels are put in this margin
    box = ax.get_window_extent()
    return (box.width * 72.0 / figure.dpi, box.height * 72.0 / figure.dpi)


def _label_rated(ax: Any, d: _Campbell, rated: float, points: tuple[float, float]) -> tuple[float, float, float, float]:
    """The rated speed's label, left of its line at the height where it hides least; returns its box
    (axes fraction), an obstacle for the zoom."""
    text = f"rated {rated:g}" + (" rpm" if d.si else "")
    w, h = (0.55 * 8 * len(text) + 6) / points[0], 11 / points[1]
    x1 = min(rated / d.right, 1.0) - 3 / points[0]
    heights = np.linspace(0.99, 0.15, 43)  # near the top, off the modes (text on a dotted line reads well)
    faint = d.samples(line_weight=0.1)
    y1 = float(heights[_least_hidden(*faint, [(x1 - w, y - h, x1, y) for y in heights], penalty=200.0)])
    ax.annotate(text, (rated, y1 * d.y_top), fontsize=8, ha="right", va="top", xytext=(-3, 0),
                textcoords="offset points", zorder=6)  # fmt: skip
    return (x1 - w, y1 - h, x1, y1)


def _zoom(
    plt: Any, ax: Any, d: _Campbell, points: tuple[float, float], obstacles: Sequence[tuple[float, float, float, float]]
) -> None:
    """An inset on the low-frequency region (1P…6P and the lowest mode), where it hides least of the
    diagram and of the ``obstacles``, with its region outlined on ``ax``."""
    xy, weight = d.samples()
    lowest = min(float(f[np.isfinite(f)].max(initial=0.0)) for f in d.frequencies.T)  # the lowest mode's top
    zoom_top = min(1.1 * max(_ZOOM_HARMONICS * d.one_p, lowest), 0.5 * d.y_top)
    zoom_lines = [n for n in d.harmonics if n * d.one_p <= zoom_top]
    size = (0.44, 0.3)
    room = (0.07, 0.06, 0.01, 0.045)  # left, bottom, right, top: for its ticks' labels and title
    for obstacle in obstacles:
        more = _box_samples(obstacle, 30.0)
        xy, weight = np.concatenate([xy, more[0]]), np.concatenate([weight, more[1]])
    spots = [(float(x0), float(y0)) for y0 in np.linspace(1.0 - size[1] - room[3], room[1] + 0.01, 40)
             for x0 in np.linspace(room[0] + 0.01, 0.99 - size[0], 40)]  # fmt: skip
    boxes = [(x0 - room[0], y0 - room[1], x0 + size[0] + room[2], y0 + size[1] + room[3]) for x0, y0 in spots]
    zoom = ax.inset_axes((*spots[_least_hidden(xy, weight, boxes)], *size))
    inside = [c for c in d.crossings if c.n in zoom_lines and c.frequency <= zoom_top]
    _draw_campbell(zoom, d.speeds, d.frequencies, d.labels, zoom_lines, inside, d.right, zoom_top, d.si,
                   d.rated)  # fmt: skip
    zoom.tick_params(labelsize=6, length=2, pad=1)
    zoom.grid(True, alpha=0.3)
    zoom.set_title(f"zoom: 1P–{zoom_lines[-1]}P", fontsize=7, pad=2)
    ax.add_patch(plt.Rectangle((0.0, 0.0), d.right, zoom_top, fill=False, ec="0.35", lw=0.8, ls="--", zorder=5))
    _label_lines(zoom, zoom_lines, d.right, zoom_top, d.si, (points[0] * size[0], points[1] * size[1]), inside=True)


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
        x, unit, where = scaling.hertz(omega), scaling.length, f"x = {scaling.length * xi[-1]:g} m"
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
