"""Everything the README documents is importable from ``pretwist``: one level of public.

The capability table's Python column names functions and classes (``natural_frequencies(...)``,
``Beam.rotating(...)``, ``pretwist.datasets.nrel_5mw()``); each must resolve from the top-level
package, and so must every name of ``pretwist.__all__`` (the upper layers' names are imported on
first use, so ``import pretwist`` stays cheap: tests/test_import_graph.py checks that).
"""

from __future__ import annotations

import importlib
import re
from pathlib import Path

import pretwist

README = Path(__file__).resolve().parents[1] / "README.md"


def capability_names() -> list[str]:
    """The Python column of the README's capability table, as dotted names."""
    text = README.read_text(encoding="utf-8")
    start = text.index("## What it does")
    table = text[start : text.index("\n## ", start + 1)]
    names = []
    for row in table.splitlines():
        cells = [c.strip() for c in row.split("|")]
        if len(cells) < 5 or not cells[3].startswith("`"):
            continue
        for span in re.findall(r"`([^`]+)`", cells[3]):
            names.append(re.sub(r"\(.*\)$", "", span).removeprefix("pretwist."))
    return names


def resolve(dotted: str) -> object:
    parts = dotted.split(".")
    try:
        obj: object = getattr(pretwist, parts[0])
    except AttributeError:
        obj = importlib.import_module(f"pretwist.{parts[0]}")
    for part in parts[1:]:
        obj = getattr(obj, part)
    return obj


def test_every_name_of_the_capability_table_resolves_from_the_package() -> None:
    names = capability_names()
    assert len(names) >= 20 and {"natural_frequencies", "campbell_diagram", "Scaling", "run_sweep"} <= set(names)
    missing = [n for n in names if not _resolves(n)]
    assert not missing, missing


def test_every_name_of_all_is_importable() -> None:
    assert {"campbell_diagram", "Scaling", "run_sweep", "read_blade_file", "build_report"} <= set(pretwist.__all__)
    for name in pretwist.__all__:
        assert getattr(pretwist, name) is not None, name
    namespace: dict[str, object] = {}
    exec("from pretwist import *", namespace)  # the star import sees the lazy names too
    assert set(pretwist.__all__) <= set(namespace)


def test_an_unknown_name_is_an_attribute_error() -> None:
    try:
        pretwist.no_such_name  # type: ignore[attr-defined]  # noqa: B018
    except AttributeError as error:
        assert "no_such_name" in str(error)
    else:
        raise AssertionError("pretwist.no_such_name resolved")


def _resolves(dotted: str) -> bool:
    try:
        resolve(dotted)
    except (AttributeError, ImportError):
        return False
    return True
