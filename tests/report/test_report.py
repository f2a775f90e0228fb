"""`pretwist report` (issue 14): one self-contained HTML page and its Markdown twin, every image
with content, tables of numbers computed at build time, and the page rendered in a real browser."""

from __future__ import annotations

import base64
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib")
pytest.importorskip("tqdm")

from matplotlib.image import imread  # noqa: E402

from nrel_blade import MAIN  # noqa: E402
from pretwist.cli import main  # noqa: E402
from pretwist.report.document import FIGURES, build_report  # noqa: E402

#: Each figure's size in pixels (figsize x 120 dpi) and its panels' axis labels (x, y).
EXPECTED = {
    "fig2.png": ((480, 1200), [("tip pretwist Φ (degrees)", "|W(1)|"), ("tip pretwist Φ (degrees)", "|V(1)|")]),
    "fig3.png": ((480, 1200), [("ξ", "Ŵ(ξ)"), ("ξ", "V̂(ξ)")]),
    "fig2_modes.png": ((432, 1440), [("ξ", "mode shape (εn = 1)"), ("ξ", ""), ("ξ", "")]),
    "nrel_modes.png": ((408, 1560), [("x (m)", "displacement (m)")] + [("x (m)", "")] * 3),
    "nrel_campbell.png": ((600, 900), [("rotor speed (rpm)", "frequency (Hz)")]),
    "nrel_transient.png": ((780, 1200), None),  # four panels of plot_response, two with colour bars
}


class _Page(HTMLParser):
    """The tables (cell texts) and images (sources) of a page."""

    def __init__(self) -> None:
        super().__init__()
        self.tables: list[list[str]] = []
        self.images: list[str] = []
        self.headings: list[str] = []
        self._cell: list[str] | None = None
        self._heading = False

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self.tables.append([])
        elif tag == "td":
            self._cell = []
        elif tag == "img":
            self.images.append(dict(attrs)["src"])
        elif re.fullmatch(r"h[1-4]", tag):
            self._heading = True
            self.headings.append("")

    def handle_endtag(self, tag):
        if tag == "td" and self._cell is not None:
            self.tables[-1].append("".join(self._cell))
            self._cell = None
        elif re.fullmatch(r"h[1-4]", tag):
            self._heading = False

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)
        if self._heading:
            self.headings[-1] += data


def _numeric(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """The report, built once; each figure's axes recorded as it is saved."""
    import pretwist.report.plotting as plotting

    axes: dict[str, list[tuple[str, str]]] = {}
    save = plotting._save

    def recording(figure, path):
        axes[Path(path).name] = [(a.get_xlabel(), a.get_ylabel()) for a in figure.axes if a.get_visible()]
        save(figure, path)

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(plotting, "_save", recording)
        files = build_report(tmp_path_factory.mktemp("report"), elastodyn=MAIN, progress=False)
    return files, axes


def test_the_report_and_its_markdown_twin_hold_every_section_and_figure(report) -> None:
    files, _ = report
    page = _Page()
    page.feed(files.html.read_text(encoding="utf-8"))
    assert len(page.images) == len(FIGURES) and all(src.startswith("data:image/png;base64,") for src in page.images)
    markdown = files.markdown.read_text(encoding="utf-8")
    headings = [line.lstrip("#").strip() for line in markdown.splitlines() if line.startswith("#")]
    assert headings == [h.strip() for h in page.headings]
    for name in FIGURES:
        assert f"](images/{name})" in markdown and (files.markdown.parent / "images" / name).is_file()
    for section in ("Table 1", "Example 2", "Figs. 2 and 3", "Example 3", "Misprints found", "NREL 5-MW",
                    "The evidence", "Benchmarks"):  # fmt: skip
        assert any(section in h for h in headings), section


def test_every_image_has_content_size_and_axes(report) -> None:
    files, axes = report
    for path in files.images:
        size, labels = EXPECTED[path.name]
        pixels = imread(path)
        assert pixels.shape[:2] == size, path.name
        grey = pixels[..., :3].mean(axis=2)
        assert grey.std() > 0.05 and np.mean(grey < 0.9) > 0.01, f"{path.name} is (nearly) blank"
        if labels is not None:
            assert axes[path.name] == labels, path.name
        else:
            assert len(axes[path.name]) == 6  # 4 panels and 2 colour bars
    page = files.html.read_text(encoding="utf-8")
    for path in files.images:  # the embedded image is the file's bytes
        assert base64.b64encode(path.read_bytes()).decode() in page


def test_the_tables_hold_numbers_computed_at_build_time(report) -> None:
    from pretwist import Ends, natural_frequencies
    from pretwist.io.elastodyn import blade_beam, read_blade_file, read_main_file
    from pretwist.io.paper import table1
    from pretwist.report.evidence import gather

    files, _ = report
    page = _Page()
    text = files.html.read_text(encoding="utf-8")
    page.feed(text)
    assert len(page.tables) >= 13  # Table 1, Example 2, Fig. 2 modes, Example 3, NREL x2, evidence x7
    assert all(any(_numeric(c) or re.match(r"-?\d", c) for c in table) for table in page.tables)
    w, _ = table1().displacements(np.array([0.6]))
    assert f"{w[2, 0]:.8f}" in text  # Table 1's double-rounded entry, 0.10794961
    files_ = read_main_file(MAIN)
    beam, scaling = blade_beam(read_blade_file(files_.blade_file), files_.length)
    hz = scaling.hertz(natural_frequencies(beam, Ends.from_restraints(left="clamped", right="free"), 1).frequencies[0])
    assert f"{float(hz):.6g}" in text  # 0.677701 Hz
    assert text.count(">yes<") == len(gather()) and ">NO<" not in text  # every claim holds


def test_the_command_writes_the_report_and_refuses_a_file_as_folder(tmp_path, capsys) -> None:
    (tmp_path / "file").write_text("x")
    assert main(["report", "--out", str(tmp_path / "file"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: --out = ") and "folder" in err
    assert main(["report", "--out", str(tmp_path / "r"), "--elastodyn", str(tmp_path / "missing.dat")]) == 2
    assert "error: --elastodyn" in capsys.readouterr().err and not (tmp_path / "r" / "report.html").exists()


def _chromium() -> str | None:
    return next((shutil.which(n) for n in ("chromium", "chromium-browser", "google-chrome") if shutil.which(n)), None)


@pytest.mark.skipif(_chromium() is None, reason="Chromium is not installed (.ci/run installs Debian's chromium)")
def test_the_report_renders_in_headless_chromium(report, tmp_path) -> None:
    """Chromium loads the page: every image decodes (the page's own load script counts them into
    the DOM), the tables hold numbers, and a screenshot of it is not blank."""
    files, _ = report
    browser = _chromium()
    assert browser is not None
    flags = [browser, "--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars"]
    flags.append("--virtual-time-budget=10000")  # until the load event has run
    url = files.html.resolve().as_uri()
    dom = subprocess.run([*flags, "--dump-dom", url], capture_output=True, text=True, timeout=120).stdout
    body = re.search(r"<body[^>]*>", dom)
    assert body, dom[:500]
    loaded = dict(re.findall(r'data-(images(?:-loaded)?)="(\d+)"', body.group(0)))
    assert loaded == {"images": str(len(FIGURES)), "images-loaded": str(len(FIGURES))}
    page = _Page()
    page.feed(dom)
    assert len(page.tables) >= 13 and all(any(_numeric(c) for c in table) for table in page.tables[:3])
    shot = tmp_path / "shot.png"
    subprocess.run([*flags, "--window-size=1200,3000", f"--screenshot={shot}", url], capture_output=True, timeout=120)
    pixels = imread(shot)
    assert pixels.shape[:2] == (3000, 1200)
    grey = pixels[..., :3].mean(axis=2)
    assert grey.std() > 0.05 and np.mean(grey < 0.5) > 0.005  # text, tables and a figure, not a blank page
