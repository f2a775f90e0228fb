"""VALIDATION.md names the test behind every claim: each one named must exist (a renamed or
deleted test would otherwise leave a claim without evidence)."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NAME = re.compile(r"`(?P<file>[\w/]+\.py)?::(?P<test>\w+)")


def named_tests() -> list[tuple[int, str, str]]:
    """(line, file, test) for every `file.py::test` or `::test` (the file of the row's or an
    earlier row's last named file) in the claims tables."""
    found = []
    current = ""
    for number, line in enumerate((ROOT / "VALIDATION.md").read_text().splitlines(), start=1):
        if not line.startswith("|"):
            continue
        for match in NAME.finditer(line):
            current = match["file"] or current
            found.append((number, current, match["test"]))
    return found


def test_every_test_named_in_validation_exists() -> None:
    named = named_tests()
    assert len(named) > 100  # the document names its tests
    missing = []
    for number, file, test in named:
        # a bare file name is a test of tests/ or of one of its folders (the names are unique)
        if file.startswith(("tests/", "benchmarks/")):
            path = ROOT / file
        else:
            path = next((ROOT / "tests").rglob(file), ROOT / "tests" / file)
        if not path.exists() or not re.search(rf"^def {test}\(", path.read_text(), flags=re.M):
            missing.append(f"VALIDATION.md:{number}: {file}::{test}")
    assert not missing, "\n".join(missing)
