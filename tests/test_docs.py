"""The documentation site (docs/, ``make docs``) builds with warnings as errors and has its pages:
the API reference of every public name, the theory with the paper's boundary conditions, a user
guide page for every subcommand of the CLI, a gallery page for every example, and VALIDATION.md.

The checks of the sources are quick; one test builds the whole site (one Sphinx process, about
15 s on the 2-core machine) and reads the HTML it wrote.
"""

from __future__ import annotations

import ast
import html
import re
import subprocess
import sys
from pathlib import Path

import pytest

import pretwist
from pretwist.cli import main

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))
#: An autodoc directive and the object it documents.
AUTODOC = re.compile(r"^\.\. auto(?:function|class|exception|data|method|attribute)::\s*(\S+)", re.M)
#: What the site must say about the boundary conditions (5)-(12): the gammas of Eq. (13) and the
#: first and last condition, as written in its LaTeX.
BOUNDARY_CONDITIONS = (
    r"\gamma_{i1} = \frac{\beta_i}{1 + \beta_i}",
    r"\gamma_{11} W'(0, \tau) - \gamma_{12} M_w(0, \tau) &amp;= \bar F_1(\tau)",
    r"\gamma_{81} V(1, \tau) - \gamma_{82} S_v(1, \tau) &amp;= \bar F_8(\tau)",
)


def subcommands(capsys: pytest.CaptureFixture[str]) -> list[str]:
    """The subcommands that ``pretwist --help`` lists."""
    with pytest.raises(SystemExit):
        main(["--help"])
    match = re.search(r"\{([\w,-]+)\}", capsys.readouterr().out)
    assert match, "pretwist --help lists no subcommands"
    return match.group(1).split(",")


def pending_api() -> list[str]:
    """PENDING_API of docs/conf.py: names about to join ``pretwist.__all__``."""
    tree = ast.parse((DOCS / "conf.py").read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "PENDING_API" for t in node.targets):
            return list(ast.literal_eval(node.value))
    raise AssertionError("docs/conf.py has no PENDING_API")


def text_of(page: Path) -> str:
    """The text of an HTML page, tags removed and entities decoded (math keeps its LaTeX)."""
    text = html.unescape(re.sub(r"<[^>]+>", "", page.read_text(encoding="utf-8")))
    return text.replace("\u2019", "'").replace("\u201c", '"').replace("\u201d", '"')  # Sphinx's smart quotes


# --- the sources ------------------------------------------------------------------------------------


def test_the_api_reference_names_only_top_level_names_and_all_of_them() -> None:
    """Every autodoc directive documents ``pretwist.NAME`` for a NAME of ``pretwist.__all__`` (never
    a submodule, which may move), every public name has one, and the pending names are placed."""
    pages = sorted((DOCS / "api").glob("*.rst"))
    source = "\n".join(p.read_text(encoding="utf-8") for p in pages)
    targets = AUTODOC.findall(source)
    assert all(re.fullmatch(r"pretwist\.\w+", t) for t in targets), [t for t in targets if t.count(".") != 1]
    documented = {t.split(".")[1] for t in targets}
    assert documented <= set(pretwist.__all__), documented - set(pretwist.__all__)
    assert set(pretwist.__all__) - set(pending_api()) <= documented, set(pretwist.__all__) - documented
    placed = re.findall(r"^\.\. pretwist-pending::\s*(\w+)", source, re.M)
    assert sorted(placed) == sorted(pending_api())
    assert len(targets) == len(set(targets)), "a name is documented twice"


def test_every_subcommand_has_a_user_guide_page(capsys: pytest.CaptureFixture[str]) -> None:
    commands = subcommands(capsys)
    assert {"modes", "response", "harmonic", "control", "stiffness", "shifting"} <= set(commands)
    guide = (DOCS / "guide" / "index.rst").read_text(encoding="utf-8")
    for command in commands:
        page = DOCS / "guide" / f"{command}.rst"
        assert page.is_file(), f"no user guide page docs/guide/{command}.rst for 'pretwist {command}'"
        assert f".. pretwist-help:: {command}\n" in page.read_text(encoding="utf-8"), page
        assert re.search(rf"^   {command}$", guide, re.M), f"docs/guide/index.rst does not list {command}"


def test_every_example_has_a_gallery_page() -> None:
    assert len(EXAMPLES) >= 9
    gallery = (DOCS / "gallery" / "index.rst").read_text(encoding="utf-8")
    for script in EXAMPLES:
        page = DOCS / "gallery" / f"{script.stem}.rst"
        assert page.is_file(), f"no gallery page docs/gallery/{script.stem}.rst for examples/{script.name}"
        text = page.read_text(encoding="utf-8")
        assert f".. pretwist-example:: {script.name}" in text and f"examples/{script.name}" in text, page
        assert re.search(rf"^   {script.stem}$", gallery, re.M), f"docs/gallery/index.rst does not list {script.stem}"


def test_the_docs_restate_no_benchmark_figure() -> None:
    """Timings live in the README's generated tables (checked against benchmarks/results); the docs
    refer to them instead of quoting numbers that would go stale."""
    timing = re.compile(r"(?<![\w.])\d+(?:\.\d+)?\s?(?:ms|×|cases/s)(?!\w)")
    loose = [
        f"{page.relative_to(ROOT)}: {m.group(0)}"
        for page in DOCS.rglob("*.rst")
        for m in timing.finditer(page.read_text(encoding="utf-8"))
    ]
    assert loose == []


# --- the site ---------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The site, built as ``make docs`` builds it (warnings are errors) into a temporary folder."""
    out = tmp_path_factory.mktemp("docs")
    command = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-j", "1", "-b", "html",
               "-d", str(out / "doctrees"), str(DOCS), str(out / "html")]  # fmt: skip
    done = subprocess.run(command, capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert done.returncode == 0, f"sphinx-build failed:\n{done.stderr}\n{done.stdout}"
    return out / "html"


def test_the_site_builds_with_warnings_as_errors_and_has_its_pages(
    site: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for page in ("index", "theory", "validation", "guide/index", "gallery/index", "api/index"):
        assert (site / f"{page}.html").is_file(), page

    # the API reference: every public name, as pretwist.NAME, with its docstring
    api = "\n".join(p.read_text(encoding="utf-8") for p in sorted((site / "api").glob("*.html")))
    modes = text_of(site / "api" / "modes.html")
    assert 'id="pretwist.natural_frequencies"' in api and "natural_frequencies" in modes
    assert "Parameters" in modes and "Returns" in modes  # numpydoc's sections, rendered
    missing = [n for n in pretwist.__all__ if f'id="pretwist.{n}"' not in api]
    assert missing == []
    for name in pending_api():  # documented once pretwist exports it
        assert (f'id="pretwist.{name}"' in api) == hasattr(pretwist, name), name

    # the theory: the boundary conditions (5)-(12) with the gammas of Eq. (13), and the rest
    theory = text_of(site / "theory.html")
    assert "Boundary conditions (5)–(12)" in theory
    raw = (site / "theory.html").read_text(encoding="utf-8")
    assert all(condition in raw for condition in BOUNDARY_CONDITIONS), "the boundary conditions are missing"
    for topic in ("Shifting functions", "Duhamel", "orthogonal", "8×8 element stiffness matrix", "Wittrick–Williams",
                  "harmonic response", "vibration control", "centrifugal tension", "spin softening", "Winkler",
                  "End bodies", "SI units", "Damping"):  # fmt: skip
        assert topic in theory, topic

    # the user guide: a page per subcommand, with the parser's own help text
    for command in subcommands(capsys):
        page = site / "guide" / f"{command}.html"
        assert page.is_file(), command
        assert f"usage: pretwist {command}" in text_of(page), command

    # the gallery: a page per example, with its docstring and its code
    for script in EXAMPLES:
        page = text_of(site / "gallery" / f"{script.stem}.html")
        docstring = ast.get_docstring(ast.parse(script.read_text(encoding="utf-8")))
        assert docstring and " ".join(docstring.split()[:6]) in " ".join(page.split()), script.name
        assert "def main(" in page, script.name

    # VALIDATION.md, included as it is
    validation = text_of(site / "validation.html")
    names = re.findall(r"::(test_\w+)", (ROOT / "VALIDATION.md").read_text(encoding="utf-8"))
    assert len(names) > 100 and all(name in validation for name in names)
