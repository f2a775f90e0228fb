"""Sphinx configuration of the pretwist documentation (``make docs``).

Build: ``sphinx-build -W --keep-going -b html docs docs/_build/html`` (warnings are errors; the
nitpicky mode is off, so a docstring's reference to a private module or a type of an annotation
that the site does not document is rendered as text, not reported).

* The API reference documents only the names importable from the top-level package ``pretwist``,
  as ``pretwist.NAME``: the submodules are about to move, the top-level names are the interface.
* ``numpydoc`` renders the NumPy-style docstrings of the code.
* ``myst_parser`` includes the repository's VALIDATION.md, which stays the single source.
* ``_ext/pretwist_docs.py`` adds three small directives: the CLI's ``--help`` text (read from the
  parser, so the options cannot drift), an example's docstring, and the API entries of the names
  listed in ``PENDING_API`` below, only once ``pretwist`` exports them; and it applies
  ``DOCSTRING_FIXES`` below.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE / "_ext"))
if not (ROOT / "src" / "pretwist").is_dir():  # pragma: no cover - the docs live in the repository
    raise RuntimeError("docs/conf.py expects the pretwist repository around it")
sys.path.insert(0, str(ROOT / "src"))  # the working tree's pretwist, installed or not

import pretwist  # noqa: E402

project = "pretwist"
author = "the pretwist authors"
copyright = "the pretwist authors, MIT licence"
release = version = pretwist.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "pretwist_docs",
]

#: Names that are about to join ``pretwist.__all__``: their API entries are generated where the
#: ``pretwist-pending`` directive names them, and only once ``hasattr(pretwist, name)``; until
#: then the page says that the name is not exported yet, and the build does not fail.
PENDING_API = []  # none now: every name is exported
pretwist_pending_api = PENDING_API

#: Docstrings of src/pretwist that are not valid reStructuredText, each with the exact fix that
#: its source needs: ``{"pretwist.NAME": [(text in the docstring, its replacement), ...]}``. The
#: docs may not edit src/, so the build applies the fix to the docstring it renders, and nothing
#: else. Once the source carries a fix, the build warns (and so fails) until its entry is removed
#: here. Two are ``|x|`` absolute values, which reStructuredText reads as substitutions (an
#: error); one is a role after "..", which it does not read as a role (a wrong rendering).
DOCSTRING_FIXES: dict[str, list[tuple[str, str]]] = {}
pretwist_docstring_fixes = DOCSTRING_FIXES

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "_ext", "Thumbs.db", ".DS_Store"]
templates_path: list[str] = []

# --- autodoc and numpydoc -----------------------------------------------------------------------
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True}
autodoc_typehints = "signature"
autodoc_class_signature = "separated"
# numpydoc would add autosummary tables of every class member; autodoc's :members: lists them
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
# the docstrings are checked by tests/test_docstrings.py, not by the build
numpydoc_validation_checks: set[str] = set()

# --- Markdown (VALIDATION.md) -------------------------------------------------------------------
myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3

# --- HTML ---------------------------------------------------------------------------------------
html_theme = "alabaster"
html_title = f"pretwist {release}"
html_static_path: list[str] = []
html_theme_options = {
    "description": "Exact dynamics of pretwisted, nonuniform beams",
    "fixed_sidebar": True,
    "page_width": "1180px",
    "sidebar_width": "240px",
}
