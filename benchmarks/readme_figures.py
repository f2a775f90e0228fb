"""The benchmark tables, rendered from the committed results in benchmarks/results/*.json.

    python benchmarks/readme_figures.py            # print the tables
    python benchmarks/readme_figures.py --write    # replace them in benchmarks/README.md and README.md

The benchmarks' page (benchmarks/README.md) holds every table and the prose that reads them; the
front page (README.md) holds the ratio table (:func:`render_summary`).

``--write`` replaces the text between ``<!-- benchmarks:begin -->`` and ``<!-- benchmarks:end -->``
and then checks the figures quoted in the README's prose.  A prose figure names its source in a
comment right after it, ``7.8×<!-- bench: modes.json ratios.pybmodes_best_over_pretwist_seconds -->``,
and must equal that value to the digits printed.  A key is a dotted path: ``name[k=v]`` picks the
list entry whose ``k`` is ``v``, ``name[i]`` the entry ``i``, and ``a / b`` divides two keys (or a
number).  A figure in ms or s of a key holding seconds is compared in that unit, a figure in % as
a percentage of the value.
tests/test_readme_figures.py fails when the block or a tagged figure differs from the JSON.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import stat
import sys
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pretwist.report.document import _ratios  # the ratios of the report's benchmark table, by the same keys

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"
README = ROOT / "benchmarks" / "README.md"  # the benchmarks' page: every table, and the prose
FRONT = ROOT / "README.md"  # the front page: the ratio table
BEGIN, END = "<!-- benchmarks:begin -->", "<!-- benchmarks:end -->"
#: A tagged prose figure: the number, its unit, then its source.
TAG = re.compile(
    r"(?P<number>[-+−]?\d+(?:\.\d+)?(?:e-?\d+)?)(?P<unit>\s?(?:ms|s|×|%|Hz|MiB|digits|cases/s|times))?"
    r"<!-- bench: (?P<file>[\w.-]+\.json) (?P<key>[^>]+?) -->"
)
#: The ratios of the results, in words (a ratio without one is shown by its key).
RATIO_WORDS = {
    ("modes.json", "ratios.fe_hermite_80_over_pretwist_seconds"): "Hermite-cubic FE, 80 elements, over pretwist",
    ("modes.json", "ratios.pybmodes_best_over_pretwist_seconds"): "pybmodes' most accurate run over pretwist",
    ("blades.json", "ratios.fe_sparse_4_over_pretwist_seconds"): "sparse FE, 4 per interval, over pretwist",
    ("blades.json", "ratios.fe_sparse_8_over_pretwist_seconds"): "sparse FE, 8 per interval, over pretwist",
    ("blades.json", "ratios.pybmodes_best_over_pretwist_seconds"): "pybmodes' most accurate run over pretwist",
    ("campbell.json", "ratio_pybmodes_160_over_pretwist_seconds"): "pybmodes, 160 elements, over pretwist",
    ("response.json", "ratios.newmark_at_1e-6_over_pretwist_seconds"): "Newmark FE at 1e-6 over pretwist",
    ("sweep.json", "speedup_2_over_1_workers"): "1 worker over 2 workers (wall clock)",
}


def load_results(folder: Path = RESULTS) -> dict[str, Any]:
    """Every ``*.json`` of ``folder``, by file name."""
    return {path.name: json.loads(path.read_text(encoding="utf-8")) for path in sorted(folder.glob("*.json"))}


# --- keys ------------------------------------------------------------------------------------------


def lookup(data: Any, path: str) -> Any:
    """The value at a dotted ``path`` (``a.b[k=v].c``, ``a[0]``) of ``data``."""
    value = data
    for name, selector in re.findall(r"([^.\[\]]+)|\[([^\]]*)\]", path.strip()):
        if name:
            if not isinstance(value, dict) or name not in value:
                raise KeyError(f"{path}: no key {name!r}")
            value = value[name]
        elif "=" in selector:
            field, wanted = selector.split("=", 1)
            matches = [v for v in value if isinstance(v, dict) and _equal(v.get(field), wanted)]
            if len(matches) != 1:
                raise KeyError(f"{path}: {len(matches)} entries with {selector}")
            value = matches[0]
        else:
            value = value[int(selector)]
    return value


def _equal(value: object, wanted: str) -> bool:
    try:
        return float(value) == float(wanted)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return str(value) == wanted


def evaluate(results: dict[str, Any], file: str, key: str) -> float:
    """The number ``key`` names in ``file``: a path, or paths and numbers divided by ``/``."""
    terms = []
    for term in key.split("/"):
        try:
            terms.append(float(term))
        except ValueError:
            terms.append(float(lookup(results[file], term)))
    value = terms[0]
    for term in terms[1:]:
        value /= term
    return value


# --- numbers as the README prints them ---------------------------------------------------------------


def sig(x: float, digits: int = 2) -> str:
    """``x`` to ``digits`` significant digits without an exponent (all integer digits kept)."""
    if x == 0:
        return "0"
    if abs(x) >= 10**digits:
        return f"{x:.0f}"
    rounded = float(f"{x:.{digits}g}")
    return f"{rounded:.{max(0, digits - 1 - math.floor(math.log10(abs(rounded))))}f}"


def seconds(x: float) -> str:
    """A time to two significant digits: in ms below 0.1 s, in s above."""
    return f"{sig(1e3 * x)} ms" if x < 0.1 else f"{sig(x)} s"


def milliseconds(x: float) -> str:
    """A time in ms (for a row of times)."""
    return f"{sig(1e3 * x)} ms"


def short(x: float) -> str:
    """A step or a setting, ``5e-4``."""
    mantissa, exponent = f"{x:.0e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def error(x: float) -> str:
    """A relative error, ``8.3e-3``."""
    mantissa, exponent = f"{x:.1e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def rounds_to(printed: str, value: float) -> bool:
    """Whether ``value`` rounded to the digits of ``printed`` is ``printed`` (an integer's
    trailing zeros are not significant: 4000 is one digit)."""
    printed = printed.replace("−", "-").lstrip("+")
    if "e" in printed:
        mantissa = printed.split("e")[0]
        decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
        return float(f"{value:.{decimals}e}") == float(printed)
    if "." in printed:
        return float(f"{value:.{len(printed.split('.')[1])}f}") == float(printed)
    digits = len(printed.lstrip("-").rstrip("0")) or 1
    return float(f"{value:.{digits}g}") == float(printed)


# --- the tables --------------------------------------------------------------------------------------


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return lines + ["| " + " | ".join(row) + " |" for row in rows]


def _code(key: str) -> str:
    return f"`{key}`"


def _modes(r: dict[str, Any]) -> list[str]:
    rows = [["**pretwist** (default)", f"**{seconds(r['pretwist']['seconds'])}**",
             f"**{error(r['pretwist']['max_rel_error'])}**", _code("pretwist")]]  # fmt: skip
    for peer, words in (("fe_hermite", "Hermite-cubic FE"), ("pybmodes", "pybmodes")):
        for run in r.get(peer, []):
            rows.append([f"{words}, {run['elements']} elements", seconds(run["seconds"]),
                         error(run["max_rel_error"]), _code(f"{peer}[elements={run['elements']}]")])  # fmt: skip
    return [
        "**Natural frequencies** (`benchmarks/modes.py`): the first 10 frequencies of the Fig. 2 blade, clamped–free.",
        "Errors are against the transfer-matrix result. Medians of warm solves, all in one run.",
        "",
        *_table(["model", "time (`seconds`)", "max relative error (`max_rel_error`)", "source: `modes.json`"], rows),
    ]


def _blades(r: dict[str, Any]) -> list[str]:
    p = r["pretwist"]
    estimates = f"{sig(p['min_estimate_over_error'])} to {sig(p['max_estimate_over_error'])}"
    rows = [[f"**pretwist** (default), {p['resolution']}", f"**{seconds(p['seconds'])}**",
             f"**{error(p['max_rel_error'])}**", estimates, _code("pretwist")]]  # fmt: skip
    for run in r.get("fe_sparse_hermite", []):
        n = run["per_interval"]
        rows.append([f"sparse Hermite FE, elements on the stations, {n} per interval", seconds(run["seconds"]),
                     error(run["max_rel_error"]), "", _code(f"fe_sparse_hermite[per_interval={n}]")])  # fmt: skip
    for run in r.get("pybmodes", []):
        rows.append([f"pybmodes, {run['elements']} elements", seconds(run["seconds"]), error(run["max_rel_error"]),
                     "", _code(f"pybmodes[elements={run['elements']}]")])  # fmt: skip
    scaling = r["scaling"]["rows"]
    transient = r["root_motion_transient"]
    other = [
        ["fitted time exponent, 100 to 1000 stations", sig(r["scaling"]["time_exponent_100_to_1000"]),
         _code("scaling.time_exponent_100_to_1000")],
        [f"shifting functions of the {r['shifting_functions']['stations']}-station table",
         seconds(r["shifting_functions"]["seconds"]), _code("shifting_functions.seconds")],
        ["root-motion transient of the NREL table (1001 instants, 101 stations, tolerance 1e-6)",
         seconds(transient["seconds"]), _code("root_motion_transient.seconds")],
        ["its automatic mode counts", " → ".join(str(n) for n in transient["mode_counts"]),
         _code("root_motion_transient.mode_counts")],
    ]  # fmt: skip
    return [
        "**A real blade** (`benchmarks/blades.py`): the NREL 5-MW blade (49 stations, AdjBlMs applied, read "
        "linearly), clamped–free, 10 modes.",
        "Errors are against the independent multiple-shooting reference of the tests. Medians.",
        "",
        *_table(
            [
                "model",
                "time (`seconds`)",
                "max relative error (`max_rel_error`)",
                "estimate ÷ error (`min/max_estimate_over_error`)",
                "source: `blades.json`",
            ],
            rows,
        ),
        "",
        "**Station scaling** (`benchmarks/blades.py`): the NREL properties resampled, each size in a fresh process.",
        "The peak resident growth is that of the solve's process against the same process stopped before the solve.",
        "",
        *_table(
            ["stations", *(str(row["stations"]) for row in scaling), "source: `blades.json`"],
            [
                ["time", *(milliseconds(row["seconds"]) for row in scaling), _code("scaling.rows[*].seconds")],
                [
                    "peak resident growth",
                    *(f"{sig(row['rss_growth_mib'])} MiB" for row in scaling),
                    _code("scaling.rows[*].rss_growth_mib"),
                ],
            ],
        ),
        "",
        *_table(["NREL blade", "value", "source: `blades.json`"], other),
        *_untwisted(r.get("elastodyn_no_twist")),
    ]


def _untwisted(r: dict[str, Any] | None) -> list[str]:
    if r is None:
        return []
    peers = r.get("pybmodes", [])
    header = ["mode", "pretwist (`pretwist_hz`)",
              *(f"pybmodes, {run['elements']} el. (`pybmodes[elements={run['elements']}].hz`)" for run in peers),
              "the twist moves pretwist's by (`twist_changes_frequencies_by`)"]  # fmt: skip
    rows = [
        [str(k + 1), f"{f:.5f}", *(f"{run['hz'][k]:.5f}" for run in peers), f"{100 * x:+.2f}%".replace("-", "−")]
        for k, (f, x) in enumerate(zip(r["pretwist_hz"], r["twist_changes_frequencies_by"], strict=True))
    ]
    rows.append(["time", f"{seconds(r['pretwist_seconds'])} (`pretwist_seconds`)",
                 *(f"{seconds(run['seconds'])} (`….seconds`)" for run in peers), ""])  # fmt: skip
    agreement = [
        ["pretwist against pybmodes on 160 elements", f"{r['digits_pretwist_agrees_with_pybmodes_160']:.1f} digits",
         _code("digits_pretwist_agrees_with_pybmodes_160")],
        ["pybmodes, 80 against 160 elements", f"{r['digits_pybmodes_converges_to_80_vs_160']:.1f} digits",
         _code("digits_pybmodes_converges_to_80_vs_160")],
    ]  # fmt: skip
    return [
        "",
        "**The untwisted NREL blade against pybmodes** (`benchmarks/blades.py`): the frequencies in Hz. The keys are "
        "under `elastodyn_no_twist` of `blades.json`.",
        "",
        *_table(header, rows),
        "",
        *_table(["untwisted", "agreement", "source"], agreement),
    ]


def _response(r: dict[str, Any]) -> list[str]:
    p = r["pretwist"]
    instants = p["instants"]
    rows = [[f"**pretwist**, {p['modes']} modes", f"{p['stations']} stations × {instants} instants",
             f"**{seconds(p['seconds'])}**", f"**{error(p['max_rel_error'])}**", _code("pretwist")]]  # fmt: skip
    for run in r.get("newmark_fe", []):
        rows.append([f"Hermite FE ({run['elements']} el.) + Newmark, banded Cholesky, Δτ = {short(run['dt'])}",
                     f"4 stations × {instants} instants", seconds(run["seconds"]), error(run["max_rel_error"]),
                     _code(f"newmark_fe[dt={short(run['dt'])}]")])  # fmt: skip
    target = r.get("newmark_at_1e-6")
    if target is not None:
        how = f"extrapolated, fitted order {target['fitted_order']:.2f}" if target["estimated"] else "measured"
        time = f"{'≈ ' if target['estimated'] else ''}{seconds(target['seconds'])}"
        rows.append([f"the same, at 1e-6 ({how})", "", time, "1e-6", _code("newmark_at_1e-6")])
    convergence = r.get("convergence_in_modes", [])
    return [
        "**Transient response** (`benchmarks/response.py`): the Fig. 2 blade under prescribed root motion W(0), V(0).",
        "Errors are against 200 modes, at 4 stations. pretwist: the median of warm runs; Newmark: one run each.",
        "",
        *_table(
            ["model", "output", "time (`seconds`)", "max relative error (`max_rel_error`)", "source: `response.json`"],
            rows,
        ),
        "",
        "**Shifting functions against a plain modal expansion** of the same problem (`benchmarks/response.py`): the "
        "max relative error by number of modes.",
        "",
        *_table(
            ["modes", *(str(c["modes"]) for c in convergence), "source: `response.json`"],
            [
                [
                    "with the shifting functions",
                    *(error(c["shifting"]) for c in convergence),
                    _code("convergence_in_modes[*].shifting"),
                ],
                ["plain", *(error(c["plain"]) for c in convergence), _code("convergence_in_modes[*].plain")],
            ],
        ),
    ]


def _campbell(r: dict[str, Any]) -> list[str]:
    p = r["pretwist"]
    rows = [["**pretwist**", f"**{seconds(p['seconds'])}**", "", _code("pretwist")]]
    for run in r.get("pybmodes", []):
        rows.append([f"pybmodes, {run['elements']} elements", seconds(run["seconds"]),
                     f"{run['digits_of_agreement']:.1f} digits with pretwist",
                     _code(f"pybmodes[elements={run['elements']}]")])  # fmt: skip
    if "digits_pybmodes_80_vs_160" in r:
        rows.append(["pybmodes, 80 against 160 elements", "", f"{r['digits_pybmodes_80_vs_160']:.1f} digits",
                     _code("digits_pybmodes_80_vs_160")])  # fmt: skip
    hz = [["pretwist", *(f"{f:.4f}" for f in p["hz_at_12_rpm"]), _code("pretwist.hz_at_12_rpm")]]
    for run in r.get("pybmodes", []):
        hz.append([f"pybmodes, {run['elements']} elements", *(f"{f:.4f}" for f in run["hz_at_12_rpm"]),
                   _code(f"pybmodes[elements={run['elements']}].hz_at_12_rpm")])  # fmt: skip
    return [
        "**Campbell diagram** (`benchmarks/campbell.py`): the NREL 5-MW blade, 25 speeds from 0 to 12 rpm, 6 tracked "
        "modes, hub 1.5 m, precone −2.5°. Medians.",
        "",
        *_table(["model", "time (`seconds`)", "agreement (`digits_of_agreement`)", "source: `campbell.json`"], rows),
        "",
        *_table(["Hz at 12 rpm", *p["labels"], "source: `campbell.json`"], hz),
    ]


def _sweep(r: dict[str, Any]) -> list[str]:
    rows = [
        ["the bare solver loop, in one process (process CPU)", seconds(r["bare_loop"]["seconds_cpu"]),
         f"{sig(r['bare_loop']['ms_per_case'])} ms a case", _code("bare_loop")],
        ["the local default, 2 workers (wall clock)", seconds(r["local_2_workers"]["seconds_wall"]),
         f"{r['local_2_workers']['cases_per_second']:.0f} cases/s", _code("local_2_workers")],
        ["1 worker (wall clock)", seconds(r["local_1_worker"]["seconds_wall"]),
         f"{r['local_1_worker']['cases_per_second']:.0f} cases/s", _code("local_1_worker")],
        ["a run that computes nothing: 3 cases, starting and stopping the cluster (wall clock)",
         seconds(r["fixed_seconds_3_cases"]), "", _code("fixed_seconds_3_cases")],
        ["what Dask adds with one worker", "", f"{sig(r['overhead_ms_per_case'])} ms a case",
         _code("overhead_ms_per_case")],
    ]  # fmt: skip
    return [
        f"**Parameter sweep** (`benchmarks/sweep.py`): the Fig. 2 sweep, 3 laws × 181 angles = 543 harmonic cases, on "
        f"{r['cpus']} cores. Medians of 3 runs.",
        "",
        *_table(["run", "time (`seconds_…`)", "per case", "source: `sweep.json`"], rows),
    ]


def _ratio_table(results: dict[str, Any]) -> list[str]:
    rows = []
    for file in sorted(results, key=lambda f: (list(SECTIONS).index(f) if f in SECTIONS else len(SECTIONS), f)):
        data = results[file]
        for key, value in _ratios(data):
            rows.append([Path(file).stem, RATIO_WORDS.get((file, key), key), f"{sig(value)}×", f"`{file}` `{key}`"])
    return [
        "**Ratios of time measured in the same run** (the report's benchmark table shows the same keys):",
        "",
        *_table(["benchmark", "ratio", "value", "source"], rows),
    ]


SECTIONS: dict[str, Callable[[dict[str, Any]], list[str]]] = {
    "modes.json": _modes, "blades.json": _blades, "response.json": _response, "campbell.json": _campbell,
    "sweep.json": _sweep,
}  # fmt: skip


def render(results: dict[str, Any]) -> str:
    """The benchmark block of the README (without its markers), from ``results``."""
    lines = [
        "Generated by `python benchmarks/readme_figures.py --write` from `benchmarks/results/*.json`, which",
        "`make bench` writes. `tests/test_readme_figures.py` fails when this block, or a figure tagged with its",
        "source elsewhere in this README, differs from them. Times are process CPU with one BLAS thread, unless a",
        "row says wall clock. Each table is one run of its benchmark on this 2-core machine, so ratios are",
        "measured in the same run; times vary between runs. A row's source is its key in the file, and a column",
        "names the field.",
    ]
    for file, section in SECTIONS.items():
        if file in results:
            lines += ["", *section(results[file])]
    lines += ["", *_ratio_table(results)]
    return "\n".join(lines) + "\n"


def render_summary(results: dict[str, Any]) -> str:
    """The front page's block (README.md): the ratios of time measured in the same run."""
    lines = [
        "Generated by `python benchmarks/readme_figures.py --write` from `benchmarks/results/*.json`; the",
        "tables behind each ratio, with their accuracies, are on [the benchmarks' page](benchmarks/README.md).",
        "",
        *_ratio_table(results),
    ]
    return "\n".join(lines) + "\n"


# --- the README --------------------------------------------------------------------------------------


def split(text: str) -> tuple[str, str, str]:
    """The README up to its begin marker, the text between the markers, and the rest from the end marker."""
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        raise ValueError(f"README.md needs one {BEGIN} followed by one {END}")
    head, rest = text.split(BEGIN)
    block, tail = rest.split(END)
    return head + BEGIN, block, END + tail


def between_markers(block: str) -> str:
    """What stands between the markers for ``block``: blank lines around it, so that the comments
    stay HTML blocks of their own and do not end a table."""
    return "\n\n" + block + "\n"


def replace_block(text: str, block: str) -> str:
    head, _, tail = split(text)
    return head + between_markers(block) + tail


@dataclass(frozen=True)
class Tagged:
    """A figure of the README's prose with its source."""

    printed: str
    unit: str
    file: str
    key: str
    line: int

    def expected(self, results: dict[str, Any]) -> float:
        value = evaluate(results, self.file, self.key)
        leaf = self.key.split(".")[-1]
        if self.unit in ("ms", "s") and "/" not in self.key and "seconds" in leaf:
            value *= 1e3 if self.unit == "ms" else 1.0
        return 100 * value if self.unit == "%" else value


def tagged(text: str) -> list[Tagged]:
    """Every tagged figure outside the block.  A tag that follows no number raises ValueError."""
    head, _, tail = split(text)
    figures = []
    for part, first_line in ((head, 1), (tail, text[: text.index(END)].count("\n") + 1)):
        found = list(TAG.finditer(part))
        if len(found) != part.count("<!-- bench:"):
            raise ValueError("a <!-- bench: FILE KEY --> tag must follow a number, with its unit")
        for m in found:
            line = first_line + part[: m.start()].count("\n")
            figures.append(Tagged(m["number"], (m["unit"] or "").strip(), m["file"], m["key"].strip(), line))
    return figures


def mismatches(text: str, results: dict[str, Any]) -> list[str]:
    """The tagged prose figures that differ from ``results``, as ``line: printed vs value`` messages."""
    out = []
    for figure in tagged(text):
        try:
            value = figure.expected(results)
        except (KeyError, IndexError, TypeError, ValueError) as e:
            out.append(f"README.md:{figure.line}: {figure.file} {figure.key}: {e}")
            continue
        if not rounds_to(figure.printed, value):
            shown = figure.printed + ("" if figure.unit in ("", "×", "%") else " ") + figure.unit
            out.append(f"README.md:{figure.line}: {shown} but {figure.file} {figure.key} is {value:.6g}")
    return out


def write_atomically(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file of the same folder and ``os.replace``,
    keeping the file's permissions."""
    mode = stat.S_IMODE(path.stat().st_mode) if path.exists() else 0o644
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "w", encoding="utf-8", newline="") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(temporary, mode)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="replace the block in README.md")
    parser.add_argument("--results", type=Path, default=RESULTS, help="the folder of the benchmark JSON")
    parser.add_argument("--readme", type=Path, default=README, help="the benchmarks' page")
    parser.add_argument("--front", type=Path, help="the front page (default README.md with the default page)")
    args = parser.parse_args(argv)
    results = load_results(args.results)
    block = render(results)
    if not args.write:
        sys.stdout.write(block)
        return 0
    pages = [(args.readme, render)]
    front = args.front if args.front is not None else (FRONT if args.readme == README else None)
    if front is not None:
        pages.append((front, render_summary))
    wrong = []
    for page, renderer in pages:
        text = page.read_text(encoding="utf-8")
        new = replace_block(text, renderer(results))
        if new != text:
            write_atomically(page, new)
        wrong += mismatches(new, results)
    for message in wrong:
        print(message, file=sys.stderr)
    return 1 if wrong else 0


if __name__ == "__main__":
    sys.exit(main())
