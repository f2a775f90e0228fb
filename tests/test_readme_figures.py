"""The benchmark figures of the documentation are the committed results (benchmarks/results/*.json).

Two pages quote them: the benchmarks' page (benchmarks/README.md), with every table and the prose
that reads them, and the front page (README.md), with the ratio table.  On each, the block between
the markers is what benchmarks/readme_figures.py renders from the results, and every figure of the
prose tagged ``<!-- bench: FILE KEY -->`` equals its value to the digits printed."""

from __future__ import annotations

import json
import re
import shutil
import stat
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
import readme_figures as figures  # noqa: E402

README = ROOT / "benchmarks" / "README.md"  # the benchmarks' page
FRONT = ROOT / "README.md"  # the front page
RESULTS = ROOT / "benchmarks" / "results"
#: Timings, sizes and ratios of the prose that are not benchmark results, each with the phrase it stands in.
NOT_RESULTS = {
    # the setup times of a fresh clone (make demo twice, make test), measured by hand on the 2-core machine
    "installation, took 40 s": "the first make demo of a fresh clone",
    "a second 25 s": "a second make demo",
    "took 218 s": "make test of a fresh clone",
    "extra) 190 s": "the suite inside make test",
    "at most 64 MiB": "a limit on problem files",
    "within 5 s for a Dask": "the scheduler check's deadline",
    "target was 100 ms": "the issue's target",
    "target was 0.3 s": "the issue's target",
}
#: A time, size or ratio (8×8 is a shape, "3 laws × 181" a product).
FIGURE = re.compile(r"(?<![\w.])\d+(?:\.\d+)?(?:e-?\d+)?\s?(?:ms|s|×|cases/s|MiB)(?!\w)")


def _readme() -> str:
    return README.read_text(encoding="utf-8")


def _perturbed(tmp_path: Path, file: str, change) -> Path:
    """A copy of the results in which ``change`` has edited the data of ``file``."""
    folder = tmp_path / "results"
    shutil.copytree(RESULTS, folder)
    data = json.loads((folder / file).read_text())
    change(data)
    (folder / file).write_text(json.dumps(data))
    return folder


def test_the_benchmark_block_is_rendered_from_the_committed_results() -> None:
    _, block, _ = figures.split(_readme())
    expected = figures.between_markers(figures.render(figures.load_results(RESULTS)))
    assert block == expected, "README.md's benchmark block is stale: run python benchmarks/readme_figures.py --write"


def test_every_tagged_figure_of_the_prose_equals_its_result() -> None:
    text = _readme()
    tagged = figures.tagged(text)
    assert {"modes.json", "blades.json", "response.json", "campbell.json", "sweep.json"} <= {t.file for t in tagged}
    assert len(tagged) >= 50
    assert figures.mismatches(text, figures.load_results(RESULTS)) == []


def test_the_prose_quotes_no_untagged_timing_or_ratio() -> None:
    """A time, size or ratio outside the block carries its source, or is one of NOT_RESULTS."""
    assert _untagged(_readme()) == []


def _untagged(text: str) -> list[str]:
    """The times, sizes and ratios outside a page's block that carry no source and are no NOT_RESULTS."""
    head, _, tail = figures.split(text)
    loose = []
    for part in (head, tail):
        for m in FIGURE.finditer(part):
            if part.startswith("<!-- bench:", m.end()):
                continue
            around = part[max(0, m.start() - 40) : m.end() + 40].replace("\n", " ")
            if not any(phrase in around and m.group(0) in phrase for phrase in NOT_RESULTS):
                loose.append(around)
    return loose


def test_figures_round_as_printed() -> None:
    assert figures.rounds_to("4.6", 0.00463 * 1e3) and not figures.rounds_to("2.6", 0.00463 * 1e3)
    assert figures.rounds_to("1.7e-11", 1.7108e-11) and not figures.rounds_to("1.8e-11", 1.7108e-11)
    assert figures.rounds_to("4000", 4044.0) and figures.rounds_to("690", 692.86)
    assert not figures.rounds_to("770", 692.86)
    assert figures.rounds_to("−0.32", -0.3235) and figures.rounds_to("+0.10", 0.0988)
    assert figures.rounds_to("1.0950", 1.094979) and not figures.rounds_to("1.095", 1.0956)
    assert figures.seconds(0.004629) == "4.6 ms" and figures.seconds(0.9411) == "0.94 s"
    assert figures.seconds(23.6) == "24 s"
    assert figures.error(0.008289) == "8.3e-3" and figures.sig(0.4047) == "0.40" and figures.sig(692.86) == "693"


def test_keys_select_fields_entries_and_ratios() -> None:
    results = figures.load_results(RESULTS)
    modes = results["modes.json"]
    value = figures.evaluate(results, "modes.json", "fe_hermite[elements=80].seconds")
    assert value == modes["fe_hermite"][3]["seconds"]
    value = figures.evaluate(results, "modes.json", "pybmodes[-1].max_rel_error")
    assert value == modes["pybmodes"][-1]["max_rel_error"]
    ratio = figures.evaluate(results, "modes.json", "pybmodes[elements=80].seconds / pretwist.seconds")
    assert ratio == pytest.approx(modes["ratios"]["pybmodes_best_over_pretwist_seconds"], rel=1e-12)
    with pytest.raises(KeyError):
        figures.lookup(modes, "fe_hermite[elements=7].seconds")
    with pytest.raises(KeyError):
        figures.lookup(modes, "pretwist.milliseconds")


@pytest.mark.parametrize(
    ("file", "path", "factor"),
    [("modes.json", ("pretwist", "seconds"), 1.6),  # the README's old 2.6 ms is 4.6 ms: 1.6 x 2.6 ms would fail it
     ("sweep.json", ("local_2_workers", "cases_per_second"), 1.02),  # 76 -> 77 cases/s
     ("response.json", ("convergence_in_modes", 9, "shifting"), 0.97)],  # 4.5e-10 -> 4.3e-10
)  # fmt: skip
def test_a_changed_result_fails_both_checks(tmp_path: Path, file: str, path: tuple, factor: float) -> None:
    def change(data):
        *parents, leaf = path
        for p in parents:
            data = data[p]
        data[leaf] *= factor

    results = figures.load_results(_perturbed(tmp_path, file, change))
    text = _readme()
    _, block, _ = figures.split(text)
    assert block != figures.between_markers(figures.render(results))
    wrong = figures.mismatches(text, results)
    assert wrong and all(file in w for w in wrong)


def test_a_change_within_the_printed_digits_passes(tmp_path: Path) -> None:
    def change(data):
        data["pretwist"]["seconds"] *= 1 + 1e-6

    results = figures.load_results(_perturbed(tmp_path, "modes.json", change))
    text = _readme()
    assert figures.split(text)[1] == figures.between_markers(figures.render(results))
    assert figures.mismatches(text, results) == []


def test_a_tag_must_follow_a_number() -> None:
    text = _readme().replace("Benchmark (`python", "Benchmark<!-- bench: modes.json pretwist.seconds --> (`python", 1)
    with pytest.raises(ValueError, match="must follow a number"):
        figures.tagged(text)


def test_write_replaces_the_block_atomically_and_reports_stale_prose(tmp_path: Path, capsys) -> None:
    readme = tmp_path / "README.md"
    shutil.copyfile(README, readme)
    readme.chmod(0o644)

    def change(data):
        data["pretwist"]["seconds"] *= 2

    results = _perturbed(tmp_path, "modes.json", change)
    assert figures.main(["--write", "--readme", str(readme), "--results", str(results)]) == 1
    text = readme.read_text(encoding="utf-8")
    assert figures.split(text)[1] == figures.between_markers(figures.render(figures.load_results(results)))
    assert "9.3 ms" in figures.split(text)[1]  # 2 x 4.63 ms
    assert "modes.json pretwist.seconds" in capsys.readouterr().err  # the prose still says 4.6 ms
    assert stat.S_IMODE(readme.stat().st_mode) == 0o644
    assert sorted(p.name for p in tmp_path.iterdir()) == ["README.md", "results"]  # no temporary file left
    assert figures.main(["--write", "--readme", str(readme), "--results", str(RESULTS)]) == 0
    assert readme.read_text(encoding="utf-8") == _readme()  # the committed results give the README back


def test_the_front_page_block_is_the_ratio_table_of_the_committed_results() -> None:
    text = FRONT.read_text(encoding="utf-8")
    _, block, _ = figures.split(text)
    assert block == figures.between_markers(figures.render_summary(figures.load_results(RESULTS)))
    assert "| modes | pybmodes' most accurate run over pretwist |" in block
    assert figures.mismatches(text, figures.load_results(RESULTS)) == []


def test_the_front_page_quotes_no_untagged_timing_or_ratio() -> None:
    assert _untagged(FRONT.read_text(encoding="utf-8")) == []


def test_the_front_page_is_a_front_page() -> None:
    """About 150 lines: what it is, the two commands, a tour, the capabilities and the ratios."""
    text = FRONT.read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 160
    for heading in ("## Quick start", "## A tour", "## What it does today", "## Benchmarks"):
        assert heading in text
