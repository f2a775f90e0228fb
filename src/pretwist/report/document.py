"""``pretwist report --out DIR``: the paper reproduced, a real blade analysed, and the evidence.

Writes ``DIR/report.html``, one self-contained page (styles inline, images embedded as data
URIs), and its Markdown twin ``DIR/report.md`` with the images in ``DIR/images/``.  Every number
is computed when the report is built; the only typed-in numbers are the paper's printed values,
shown beside pretwist's.  The validation table is :data:`pretwist.report.evidence.EVIDENCE`, the objects
that ``tests/report/test_evidence.py`` asserts; the benchmark table reads the JSON that ``make bench``
writes (``benchmarks/results``), with the date of each file.

Sections: the paper (Table 1, Example 2 with its reductions, Figs. 2 and 3, the Fig. 2 blade's
first modes, Example 3 by two methods, the misprints found); the NREL 5-MW blade (frequencies
with labels, ElastoDyn polynomials, mode shapes in metres, a Campbell diagram to rated speed, a
root-motion transient); the evidence.
"""

from __future__ import annotations

import base64
import html
import json
import math
import os
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InvalidInputError
from ..io.output import SilentBar, progress_bar, write_atomically
from ..model.ends import Ends

if TYPE_CHECKING:
    from ..io.elastodyn import MainFile
    from ..model.beam import Beam
    from ..units import Scaling

__all__ = ["build_report", "ReportFiles", "FIGURES"]

_CANTILEVER = Ends.from_restraints(left="clamped", right="free")
#: Every figure of the report: file name, its axes (a test checks that each PNG has content).
FIGURES = {
    "fig2.png": "Fig. 2", "fig3.png": "Fig. 3", "fig2_modes.png": "Fig. 2 blade modes",
    "nrel_modes.png": "NREL mode shapes", "nrel_campbell.png": "NREL Campbell", "nrel_transient.png": "NREL transient",
}  # fmt: skip


@dataclass(frozen=True)
class ReportFiles:
    """The files written: the page, its Markdown twin, and the images.

    Examples
    --------
    >>> ReportFiles(Path("r.html"), Path("r.md"), (), 0.0).markdown.suffix
    '.md'
    """

    html: Path
    markdown: Path
    images: tuple[Path, ...]
    seconds: float


@dataclass
class _Document:
    """The report's content, built once and written as HTML and as Markdown."""

    images: Path
    html: list[str] = field(default_factory=list)
    markdown: list[str] = field(default_factory=list)
    written: list[Path] = field(default_factory=list)

    def heading(self, text: str, level: int = 2) -> None:
        anchor = "".join(c if c.isalnum() else "-" for c in text.lower()).strip("-")
        self.html.append(f'<h{level} id="{anchor}">{html.escape(text)}</h{level}>')
        self.markdown.append(f"{'#' * level} {text}\n")

    def paragraph(self, text: str) -> None:
        self.html.append(f"<p>{html.escape(text)}</p>")
        self.markdown.append(text + "\n")

    def bullets(self, items: Sequence[str]) -> None:
        self.html.append("<ul>" + "".join(f"<li>{html.escape(i)}</li>" for i in items) + "</ul>")
        self.markdown.append("\n".join(f"- {i}" for i in items) + "\n")

    def table(self, header: Sequence[str], rows: Sequence[Sequence[object]], caption: str = "") -> None:
        cells = [[_cell(v) for v in row] for row in rows]
        head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
        body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>" for row in cells)
        title = f"<caption>{html.escape(caption)}</caption>" if caption else ""
        self.html.append(f"<table>{title}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>")
        lines = ([f"*{caption}*", ""] if caption else []) + ["| " + " | ".join(header) + " |"]
        lines.append("|" + "---|" * len(header))
        lines += ["| " + " | ".join(c.replace("|", "\\|") for c in row) + " |" for row in cells]
        self.markdown.append("\n".join(lines) + "\n")

    def figure(self, name: str, draw: Callable[[Path], object], caption: str) -> None:
        path = self.images / name
        draw(path)
        self.written.append(path)
        data = base64.b64encode(path.read_bytes()).decode("ascii")
        self.html.append(
            f'<figure><img alt="{html.escape(caption)}" data-name="{name}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>"
        )
        self.markdown.append(f"![{caption}](images/{name})\n\n*{caption}*\n")


def _cell(value: object) -> str:
    if isinstance(value, bool):
        return "yes" if value else "NO"
    if isinstance(value, int | np.integer):
        return str(int(value))
    if isinstance(value, float | np.floating):
        v = float(value)
        if v == 0.0:
            return "0"
        return f"{v:.6g}" if 1e-3 <= abs(v) < 1e5 else f"{v:.3e}"
    return str(value)


_STYLE = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; color: #222; }
h1 { border-bottom: 2px solid #345; } h2 { border-bottom: 1px solid #ccc; margin-top: 2em; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: right; }
th { background: #eef; } caption { caption-side: top; font-style: italic; padding: 0.3em; }
td:first-child, th:first-child { text-align: left; }
figure { margin: 1.5em 0; } img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-style: italic; color: #555; }
"""
# on load, the page records how many of its images decoded, so a headless browser can read it off the DOM
_SCRIPT = """
window.addEventListener("load", function () {
  var images = Array.prototype.slice.call(document.images);
  var loaded = images.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;
  document.body.setAttribute("data-images", String(images.length));
  document.body.setAttribute("data-images-loaded", String(loaded));
});
"""


def build_report(
    out: str | Path, *, elastodyn: str | Path | None = None, bench: str | Path | None = None,
    progress: bool | None = None,
) -> ReportFiles:  # fmt: skip
    """Build the report into the folder ``out`` (created if missing).

    ``elastodyn`` is the NREL 5-MW ElastoDyn main file (default: the copy shipped with pretwist,
    :func:`pretwist.datasets.nrel_5mw`); ``bench`` the folder of benchmark JSON files (default
    ``benchmarks/results``, if present).  ``progress`` shows what is being built on stderr: a bar
    on a terminal, else one line per section with its elapsed time (default: the bar on a
    terminal, the lines elsewhere; False: nothing).

    Parameters
    ----------
    out
        The folder (created if missing).
    elastodyn
        The NREL 5-MW ElastoDyn main file.
    bench
        The folder of benchmark JSON files.
    progress
        Show progress on stderr (default: a bar on a terminal, one line per section elsewhere).

    Returns
    -------
    ReportFiles

    Examples
    --------
    Building the whole report takes too long for a doctest (see benchmarks/DESIGN_MEASUREMENTS.md),
    so it is shown, not run here::

        files = build_report("out/")     # out/report.html, out/report.md, out/images/*.png

    >>> sorted(FIGURES)[:2]
    ['fig2.png', 'fig2_modes.png']
    """
    started = time.perf_counter()
    folder = Path(out)
    if folder.exists() and not folder.is_dir():
        raise InvalidInputError("--out", str(out), "a folder for report.html, report.md and images/")
    main_file = _main_file(elastodyn)
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "images").mkdir(exist_ok=True)
    doc = _Document(folder / "images")
    doc.heading("pretwist: the paper reproduced, a real blade analysed, and the evidence", 1)
    doc.paragraph(
        "S. M. Lin, 'Pretwisted nonuniform beams with time-dependent elastic boundary conditions' (AIAA J.). "
        "Every number below was computed when this report was built, except the paper's printed values."
    )
    _build_sections(doc, _sections(main_file, bench), progress)
    doc.paragraph(f"Built in {time.perf_counter() - started:.1f} s with pretwist {_version()}.")
    html_path, md_path = _write_pages(doc, folder)
    return ReportFiles(html_path, md_path, tuple(doc.written), time.perf_counter() - started)


def _main_file(elastodyn: str | Path | None) -> Path:
    """The ElastoDyn main file of the NREL section: ``elastodyn``, or the copy shipped with pretwist."""
    if elastodyn is None:
        from ..datasets import nrel_5mw

        main_file = nrel_5mw().main
    else:
        main_file = Path(elastodyn)
    if not main_file.is_file():  # a section is never dropped: a missing input is the user's error
        raise InvalidInputError("--elastodyn", str(main_file), "an existing ElastoDyn main file")
    return main_file


def _sections(main_file: Path, bench: str | Path | None) -> list[tuple[str, Callable[[_Document], None]]]:
    """The report's sections in order: each name (shown in the progress) and what writes it."""
    return [
        ("Table 1", _table1), ("Example 2", _example2), ("Figs. 2 and 3", _figures_2_3),
        ("Example 3", _example3), ("misprints", _misprints),
        ("NREL 5-MW blade", lambda d: _nrel(d, main_file)), ("evidence", _evidence),
        ("benchmarks", lambda d: _benchmarks(d, Path(bench) if bench is not None else Path("benchmarks/results"))),
    ]  # fmt: skip


def _build_sections(
    doc: _Document, steps: Sequence[tuple[str, Callable[[_Document], None]]], progress: bool | None
) -> None:
    """Write each section into ``doc``, showing progress: a bar on a terminal, else a line per section."""
    with progress_bar(len(steps), unit="section", show=progress, desc="report") as bar:
        lines = progress is None and isinstance(bar, SilentBar)  # not a terminal: a line per section
        for k, (name, step) in enumerate(steps, start=1):
            bar.set_description(f"report: {name}")
            begun = time.perf_counter()
            step(doc)
            bar.update(1)
            if lines:
                sys.stderr.write(f"report [{k}/{len(steps)}] {name}: {time.perf_counter() - begun:.1f} s\n")
                sys.stderr.flush()


def _write_pages(doc: _Document, folder: Path) -> tuple[Path, Path]:
    """``report.html`` (styles and images inline) and ``report.md`` in ``folder``, each atomically."""
    page = (
        '<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>pretwist report</title>'
        f"<style>{_STYLE}</style><script>{_SCRIPT}</script></head><body>" + "\n".join(doc.html) + "</body></html>"
    )
    html_path, md_path = folder / "report.html", folder / "report.md"
    for path, text in ((html_path, page), (md_path, "\n".join(doc.markdown))):
        write_atomically(path, _text_writer(text))
    return html_path, md_path


def _text_writer(text: str) -> Callable[[Path], None]:
    def write(path: Path) -> None:
        path.write_text(text, encoding="utf-8")

    return write


def _version() -> str:
    from .. import __version__

    return __version__


# --- the paper -------------------------------------------------------------------------------------


def _table1(doc: _Document) -> None:
    from ..io.paper import TABLE1_PRINTED, TABLE1_TAU, TABLE1_XI, table1

    result = table1()
    w, _ = result.displacements(np.array(TABLE1_XI))
    quasi, _ = result.quasi_static(np.array(TABLE1_XI))
    doc.heading("The paper")
    doc.heading("Table 1 (Example 1): a moving hinge", 3)
    doc.paragraph(
        f"A clamped–hinged uniform beam whose hinge moves as F6 = 0.01τ². pretwist's Mindlin–Goodman solution "
        f"({result.modes.count} modes, truncation estimate {result.truncation_estimate:.1e}) beside the printed rows "
        "a (the paper's Eq. 56), b (Eq. 55 with transfer-matrix modes), c (Lee and Lin) and d (Grant)."
    )
    rows: list[list[object]] = []
    for k, tau in enumerate(TABLE1_TAU):
        rows.append([f"τ = {tau:g}, pretwist", *[f"{v:.8f}" for v in w[k]]])
        for name in "abcd":
            rows.append([f"printed {name}", *[f"{v:.4f}" for v in TABLE1_PRINTED[name][k]]])
    doc.table(["", *[f"ξ = {x:g}" for x in TABLE1_XI]], rows)
    matches = int(np.sum(np.round(w, 4) == np.array(TABLE1_PRINTED["b"])))
    odd = float(w[2, 2])
    doc.paragraph(
        f"{matches} of 15 entries round to row b. The other, τ = 5, ξ = 0.6, is {odd:.8f}: rounded to four "
        f"decimals it is {round(odd, 4):.4f}, and the printed 0.1080 is what rounding it first to five "
        f"({round(odd, 5):.5f}) and then to four gives. Row a equals the quasi-static part 0.01τ² g6 alone "
        f"(pretwist's quasi-static part at τ = 1: {', '.join(f'{v:.5f}' for v in quasi[0])})."
    )


def _example2(doc: _Document) -> None:
    from ..io.paper import fig2_blade
    from ..solvers.statics import stiffness_matrix
    from .evidence import friedman_kosmatka, paz_uniform_element

    k = stiffness_matrix(fig2_blade())
    s = k.symmetric
    scale = float(np.max(np.abs(s)))
    eig = np.linalg.eigvalsh(0.5 * (s + s.T))
    doc.heading("Example 2: the exact stiffness matrix of a pretwisted tapered element", 3)
    doc.paragraph(
        "The element of Figs. 2 and 3 (θ = πξ, B1 = 1 − 0.1ξ, B2 = 100(1 − 0.1ξ)³), from the clamped–clamped "
        f"shifting functions (Eqs. 57–58), in the symmetric order; error estimate {k.error_estimate:.1e}."
    )
    doc.table(["", *k.dofs], [[d, *(float(v) for v in s[i])] for i, d in enumerate(k.dofs)])
    paz, fk = paz_uniform_element(), friedman_kosmatka()
    doc.bullets([
        f"symmetric to {float(np.max(np.abs(s - s.T))) / scale:.1e} of its largest entry, with "
        f"{int(np.sum(np.abs(eig) < 1e-11 * scale))} rigid-body null vectors "
        "(translations and rotations in each plane);",
        f"untwisted and tapered, it reduces to Friedman–Kosmatka's Eq. (59): {fk.error:.1e} relative, "
        f"against {fk.method};",
        f"uniform, in SI units, it is Paz's matrix: {paz.error:.1e} relative.",
    ])  # fmt: skip


def _figures_2_3(doc: _Document) -> None:
    from ..io.paper import fig2_blade, fig2_curves, fig3_cases
    from ..solvers.frequencies import natural_frequencies
    from .plotting import plot_fig2, plot_fig3

    phis = np.linspace(0.0, math.pi, 37)
    curves = fig2_curves(phis)
    doc.heading("Figs. 2 and 3: pretwist influence and boundary control", 3)
    caption = "Fig. 2: tip amplitudes under P = 0.003 sin τ at ξ = 0.5, against the tip pretwist Φ, three laws"
    doc.figure("fig2.png", lambda p: plot_fig2(phis, curves, p), caption)
    change = {label: float(np.max(np.abs(np.hypot(w, v) - np.hypot(w[0], v[0])))) for label, (w, v) in curves.items()}
    doc.paragraph(
        "The largest change of the tip amplitude over Φ ∈ [0, π]: "
        + "; ".join(f"{label}: {c:.3e}" for label, c in change.items())
        + f". The law {max(change, key=lambda k: change[k])} changes it most, as the paper concludes."
    )
    xi = np.linspace(0.0, 1.0, 101)
    doc.figure("fig3.png", lambda p: plot_fig3(xi, fig3_cases(xi), p),
               "Fig. 3: the θ = πξ cantilever without control and with the three controls of Example 3")  # fmt: skip
    angles = (0.0, 90.0, 180.0)
    modes = [natural_frequencies(fig2_blade(f"{math.radians(a)!r}*xi"), _CANTILEVER, 2) for a in angles]
    doc.figure("fig2_modes.png", lambda p: _plot_fig2_modes(angles, modes, p),
               "The first two modes (W solid, V dashed) of the Fig. 2 blade for Φ = 0, 90° and 180°")  # fmt: skip
    doc.table(
        ["Φ", "Λ1", "Λ2", "largest estimate"],
        [[f"{a:g}°", float(m.frequencies[0]), float(m.frequencies[1]), float(np.max(m.error_estimate))]
         for a, m in zip(angles, modes, strict=True)],
    )  # fmt: skip


def _plot_fig2_modes(angles: Sequence[float], modes: Sequence[Any], path: Path) -> None:
    from .plotting import _pyplot, _save

    plt = _pyplot()
    xi = np.linspace(0.0, 1.0, 201)
    figure, axes = plt.subplots(1, len(angles), figsize=(12, 3.6), sharey=True)
    for ax, angle, m in zip(axes, angles, modes, strict=True):
        shapes = m.shapes(xi)
        for n, color in ((0, "C0"), (1, "C1")):
            ax.plot(xi, shapes.W[n], "-", color=color, label=f"mode {n + 1} W (Λ = {m.frequencies[n]:.4f})")
            ax.plot(xi, shapes.V[n], "--", color=color, label=f"mode {n + 1} V")
        ax.axhline(0.0, color="0.7", lw=0.6)
        ax.set_title(f"Φ = {angle:g}°", fontsize=10)
        ax.set_xlabel("ξ")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("mode shape (εn = 1)")
    figure.tight_layout()
    _save(figure, path)


def _example3(doc: _Document) -> None:
    from ..io.paper import example3, fig2_blade
    from ..model.excitation import HarmonicLoads, HarmonicPoint
    from ..responses.harmonic import harmonic_response

    results = example3()
    doc.heading("Example 3: boundary inputs that hold stations still", 3)
    doc.paragraph(
        "The θ = πξ cantilever under P̂ = 0.003 at ξ = 0.5, ϖ = 1: the inputs F̂i by the direct solution and by "
        "the modal series (61)–(63), beside the printed ones."
    )
    rows: list[list[object]] = []
    ratios = []
    for name, r in results.items():
        direct, modal, printed = r["direct"], r["modal"], r["printed"]
        assert isinstance(direct, dict) and isinstance(modal, dict) and isinstance(printed, dict)
        for i, value in direct.items():
            rows.append([name, f"F̂{i}", float(value), float(modal[i]), float(printed[i]), float(printed[i] / value)])
            ratios.append(abs(printed[i] / value))
    doc.table(["strategy", "input", "direct", "modal series", "printed", "printed ÷ direct"], rows)
    loads = HarmonicLoads.of(points=(HarmonicPoint(at=0.5, P=0.003),))
    w, v = harmonic_response(fig2_blade(), _CANTILEVER, 1.0, loads).amplitudes([1.0])
    static = 0.003 * 0.5**2 * (3 - 0.5) / 6 / 1.0  # P a²(3 − a)/6B1, the weak plane untwisted
    difference = max(abs(float(r["direct"][i]) - float(r["modal"][i])) / abs(float(r["direct"][i]))  # type: ignore[index]
                     for r in results.values() for i in r["direct"])  # type: ignore[attr-defined]  # fmt: skip
    from ..solvers.frequencies import natural_frequencies

    lam1 = float(natural_frequencies(fig2_blade(), _CANTILEVER, 1).frequencies[0])
    doc.bullets([
        f"The two methods agree to {difference:.1e} relative.",
        f"Physical estimate: at ϖ = 1, far below Λ1 = {lam1:.4f}, a root translation moves the beam almost "
        f"rigidly, so it must cancel the uncontrolled tip motion Ŵ(1) = {w[0].real:.4e}, V̂(1) = {v[0].real:.4e}: F̂2 ≈ "
        f"{-w[0].real:.2e} and F̂4 ≈ {-v[0].real:.2e}, the size of ours. The static tip deflection of the weak plane, "
        f"P a²(3 − a)/6B1 = {static:.2e}, is of the same size.",
        f"The printed values are {min(ratios):.0f} to {max(ratios):.0f} times ours (with the y-plane signs "
        f"opposite): they cannot cancel a tip motion of {abs(w[0]):.1e}. Nothing was tuned to them.",
    ])  # fmt: skip


def _misprints(doc: _Document) -> None:
    from ..model.beam import Beam
    from ..solvers.statics import integral_functions

    f = integral_functions(Beam.uniform())
    w1, w2 = (float(x) for x in f.w(np.array([1.0]))[:2, 0])
    doc.heading("Misprints found", 3)
    doc.bullets([
        f"(A12)–(A13): the text prints g6 = −w1(ξ), ḡ6 = v1(ξ). For the uniform cantilever under a unit tip shear "
        f"that gives a tip deflection −w1(1) = {-w1:.6f} and a tip moment of −1; the corrected g6 = w2 − w1 gives "
        f"{w2 - w1:.6f} = 1/3, the textbook PL³/3EI, and no tip moment.",
        "Eq. (36): Byy inside the last bracket should be Bzz (compare Eqs. 12 and 32).",
        "Eqs. (6), (8), (10), (12) and (19)–(25): γi2 multiplies the whole shear term ∂/∂ξ(Byy W'' + Byz V''), "
        "not only its first part.",
        "(A10)–(A11) divide by γ11, γ21, γ31, γ41, so they fail when the left end is free in any sense; pretwist "
        "solves the static boundary-value problem directly for any ends.",
        "Table 1, row a equals the quasi-static part alone; the entry 0.1080 is a double rounding (above).",
        "Example 3's printed inputs are two orders of magnitude above the ones that hold the stations still "
        "(the ratios are in the table above).",
    ])  # fmt: skip


# --- the NREL 5-MW blade ------------------------------------------------------------------------------


def _nrel(doc: _Document, main_file: Path) -> None:
    doc.heading("A real blade: the NREL 5-MW")
    from ..io.elastodyn import blade_beam, read_blade_file, read_main_file

    files = read_main_file(main_file)
    blade = read_blade_file(files.blade_file)
    beam, scaling = blade_beam(blade, files.length)
    model = "with its structural twist, clamped at the root, parked (0 rpm)"
    doc.paragraph(
        f"Read from {main_file.name} and {Path(files.blade_file).name}: a {files.length:g} m blade (TipRad − HubRad), "
        f"{blade.fraction.size} stations. One model throughout this section, as `pretwist modes --elastodyn` "
        f"computes it by default: the blade {model}; the Campbell diagram spins the same blade."
    )
    _nrel_modes(doc, beam, scaling, model)
    _nrel_campbell(doc, files, beam, scaling)
    _nrel_transient(doc, files, scaling)


def _nrel_modes(doc: _Document, beam: Beam, scaling: Scaling, model: str) -> None:
    """The blade's six modes: frequencies with labels, ElastoDyn polynomials, and the mode shapes."""
    from ..io.polynomials import modal_report
    from ..solvers.frequencies import natural_frequencies

    modes = natural_frequencies(beam, _CANTILEVER, 6)
    report = modal_report(modes, scaling)
    doc.table(
        ["mode", "label", "flap fraction", "frequency (Hz)", "error estimate (Hz)"],
        [[k + 1, report["labels"][k], float(report["flap_fraction"][k]), float(report["frequencies_hz"][k]),
          float(scaling.hertz(modes.error_estimate[k]))] for k in range(modes.count)],
        f"Natural frequencies of the blade {model}",
    )  # fmt: skip
    polynomials = report["elastodyn"]  # of the same model as the frequencies (the CLI's default)
    doc.table(
        ["block", "x²", "x³", "x⁴", "x⁵", "x⁶", "residual"],
        [[name, *(float(c) for c in polynomials[name]), float(polynomials["residual"][name])]
         for name in ("BldFl1Sh", "BldFl2Sh", "BldEdgSh")],
        f"ElastoDyn mode-shape polynomials of the same model ({model}; residual = largest deviation)",
    )  # fmt: skip
    doc.figure("nrel_modes.png", lambda p: _plot_nrel_modes(modes, report["labels"], scaling, p),
               "The first four mode shapes, in metres per metre of tip motion, against x in metres")  # fmt: skip


def _nrel_campbell(doc: _Document, files: MainFile, beam: Beam, scaling: Scaling) -> None:
    """The Campbell diagram of the spinning blade to rated speed, and its crossings with 1P–6P."""
    from ..responses.campbell import campbell_diagram
    from .plotting import plot_campbell

    rated = files.rotor_speed_rpm or 12.1
    rpm = np.linspace(0.0, rated, 25)
    diagram = campbell_diagram(
        beam, _CANTILEVER, np.array([scaling.eta(r) for r in rpm]), 6, hub_radius=scaling.hub_radius(files.hub_radius),
        precone=math.radians(files.precone_deg or 0.0),
    )  # fmt: skip
    hz = scaling.hertz(diagram.frequencies)
    caption = (
        f"Campbell diagram: six tracked modes in Hz against rpm, the per-revolution lines nP up to the highest "
        f"mode (1P–6P zoomed), each crossing below rated {rated:g} rpm marked"
    )
    crossings: list[Any] = []
    doc.figure(
        "nrel_campbell.png",
        lambda p: crossings.extend(plot_campbell(rpm, hz, diagram.labels, p, si=True, rated=rated)), caption,
    )  # fmt: skip
    low = [c for c in crossings if c.n <= 6]
    doc.paragraph(
        f"Hub radius {files.hub_radius:g} m and precone {files.precone_deg or 0.0:g}° from the main file; tracked by "
        f"MAC (smallest {diagram.min_mac:.4f}). At {rated:g} rpm: "
        + ", ".join(f"{label} {f:.4f} Hz" for label, f in zip(diagram.labels, hz[-1], strict=True))
        + ". Crossings of 1P–6P below rated speed: "
        + ("; ".join(f"{c.label} with {c.n}P at {c.speed:.2f} rpm ({c.frequency:.3f} Hz)" for c in low) or "none")
        + f" ({len(crossings)} crossings with all the lines drawn)."
    )


def _nrel_transient(doc: _Document, files: MainFile, scaling: Scaling) -> None:
    """The parked blade's response to a root moved out of plane, in seconds and metres."""
    from ..io.problem_file import parse_problem
    from ..responses.damping import FamilyDamping
    from .plotting import plot_response

    problem = parse_problem({
        "beam": {"units": "SI", "length": files.length, "elastodyn": str(Path(files.blade_file).resolve())},
        "ends": {"left": "clamped", "right": "free"}, "excitation": {"F": {"2": "0.5*(1 - exp(-t**2))"}},
    })  # fmt: skip
    seconds = np.linspace(0.0, 12.0, 241)
    transient = problem.transient_problem(tuple(scaling.tau(seconds).tolist())).solve()
    caption = "The root moved 0.5 m out of plane as W(0) = 0.5(1 − exp(−t²)) m: the blade in seconds and metres"
    doc.figure("nrel_transient.png", lambda p: plot_response(transient, p, scaling=scaling), caption)
    w, _ = transient.displacements(np.array([1.0]))
    damping = problem.damping.describe() if isinstance(problem.damping, FamilyDamping) else f"damping {problem.damping}"
    doc.paragraph(
        f"The same blade and model, parked; {damping}, as ElastoDyn damps it. "
        f"{transient.modes.count} modes, truncation estimate {transient.truncation_estimate:.1e}; the tip peaks at "
        f"{float(scaling.metres(np.max(w))):.3f} m and rings about 0.5 m at the first flap frequency, decaying slowly."
    )


def _plot_nrel_modes(modes: Any, labels: Sequence[str], scaling: Any, path: Path) -> None:
    from .plotting import _pyplot, _save

    plt = _pyplot()
    xi = np.linspace(0.0, 1.0, 201)
    shapes = modes.shapes(xi)
    figure, axes = plt.subplots(1, 4, figsize=(13, 3.4), sharey=True)
    for k, ax in enumerate(axes):
        tip = shapes.W[k, -1] if abs(shapes.W[k, -1]) >= abs(shapes.V[k, -1]) else shapes.V[k, -1]
        ax.plot(scaling.length * xi, shapes.W[k] / tip, "-", label="W, flapwise (m)")
        ax.plot(scaling.length * xi, shapes.V[k] / tip, "--", label="V, edgewise (m)")
        ax.axhline(0.0, color="0.7", lw=0.6)
        ax.set_title(f"{labels[k]}: {float(scaling.hertz(modes.frequencies[k])):.4f} Hz", fontsize=10)
        ax.set_xlabel("x (m)")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("displacement (m)")
    axes[0].legend(fontsize=8)
    figure.tight_layout()
    _save(figure, path)


# --- the evidence ----------------------------------------------------------------------------------


def _evidence(doc: _Document) -> None:
    from .evidence import gather

    doc.heading("The evidence")
    doc.paragraph(
        "Each claim against a closed form or an independent method; tests/report/test_evidence.py asserts these same "
        "checks, and VALIDATION.md lists the finer ones of the test suite."
    )
    evidence = gather()
    for capability in dict.fromkeys(e.capability for e in evidence):
        rows = [[e.claim, e.method, e.error, e.tolerance, e.passed] for e in evidence if e.capability == capability]
        doc.table(["claim", "independent method", "measured error", "tolerance", "holds"], rows, capability)


def _benchmarks(doc: _Document, folder: Path) -> None:
    doc.heading("Benchmarks against the peers", 3)
    files = sorted(folder.glob("*.json")) if folder.is_dir() else []
    if not files:
        doc.paragraph(f"No benchmark results in {folder}: run `make bench`, which writes them there.")
        return
    rows: list[list[object]] = []
    for path in files:
        try:
            data = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError):
            continue
        when = time.strftime("%Y-%m-%d", time.gmtime(os.path.getmtime(path)))
        for key, value in _ratios(data):
            rows.append([path.stem, key, float(value), when])
    doc.paragraph(
        "Ratios of process CPU time (one BLAS thread, medians of several runs) of the strongest fair baseline over "
        "pretwist, from the benchmarks' JSON (the date is the file's)."
    )
    doc.table(["benchmark", "ratio", "value", "measured on"], rows)


def _is_ratio(name: str, value: object) -> bool:
    numeric = isinstance(value, int | float) and not isinstance(value, bool)
    return numeric and ("ratio" in name or "speedup" in name)


def _ratios(data: Any, prefix: str = "") -> list[tuple[str, float]]:
    out: list[tuple[str, float]] = []
    if isinstance(data, dict):
        for key, value in data.items():
            name = f"{prefix}{key}"
            if isinstance(value, dict | list):
                out += _ratios(value, name + ".")
            elif _is_ratio(name, value):
                out.append((name, float(value)))
    return out
