"""The import graph of src/pretwist: its layers, and no cycle.

The package is layered in the order the data flows, and a module imports only its own layer and
those below it, counting the imports inside functions (they run when the function does) and
those under ``if TYPE_CHECKING:`` (a type is a dependency too):

0. the base: ``errors``, ``defaults``, ``units``, the private helpers, and the shipped ``datasets``;
1. ``model``: the beam, its ends, laws and loads, and the operator;
2. ``solvers``: statics and the eigen-solvers, and the modes they give;
3. ``responses``: transient and harmonic responses, control, Campbell diagrams;
4. ``io``: problem files, SI tables, ElastoDyn decks, output;
5. ``sweep``; 6. ``report``; 7. ``cli``.

So ``model`` imports nothing above it, ``solvers`` never imports ``responses``, and nothing below
``cli`` imports ``cli``.  ``pretwist/__init__.py`` lists the public names and stands apart.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "pretwist"
LAYERS = {"model": 1, "solvers": 2, "responses": 3, "io": 4, "sweep": 5, "report": 6, "cli": 7}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def layer(module: str) -> int:
    """The layer of ``pretwist.x...``: its subpackage's, 0 for the base modules."""
    parts = module.split(".")
    return LAYERS.get(parts[1], 0) if len(parts) > 1 else 0


def imports(path: Path) -> set[str]:
    """Every pretwist module that ``path`` imports, anywhere in it (functions, TYPE_CHECKING)."""
    module = module_name(path)
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if not target.startswith("pretwist"):
                continue
            for alias in node.names:  # `from . import x` imports the module x when there is one
                candidate = f"{target}.{alias.name}"
                found.add(candidate if _exists(candidate) else target)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("pretwist"))
    found.discard(module)
    return found


def _exists(module: str) -> bool:
    relative = Path(*module.split(".")[1:])
    return (PACKAGE / relative).with_suffix(".py").exists() or (PACKAGE / relative / "__init__.py").exists()


def import_graph() -> dict[str, set[str]]:
    return {module_name(p): imports(p) for p in sorted(PACKAGE.rglob("*.py"))}


def test_the_package_has_its_layers() -> None:
    graph = import_graph()
    assert {"pretwist.model.operator", "pretwist.solvers.transfer", "pretwist.responses.harmonic",
            "pretwist.io.elastodyn", "pretwist.cli.app"} <= set(graph)  # fmt: skip
    upward = sorted(
        f"{source} imports {target}"
        for source, targets in graph.items()
        if source != "pretwist"
        for target in targets
        if layer(target) > layer(source)
    )
    assert not upward, "\n".join(upward)


def test_the_stated_rules_hold() -> None:
    """The three rules in words, checked directly (the layer order above implies them)."""
    graph = import_graph()
    for source, targets in graph.items():
        parts = source.split(".")
        sub = parts[1] if len(parts) >= 2 else ""
        if sub == "model":
            assert all(layer(t) <= 1 for t in targets), source
        if sub == "solvers":
            assert not any(t.startswith("pretwist.responses") for t in targets), source
        if sub != "cli" and source != "pretwist":
            assert not any(t.startswith("pretwist.cli") for t in targets), source


def test_the_import_graph_has_no_cycle() -> None:
    graph = import_graph()
    assert "pretwist.solvers.transfer" in graph["pretwist.solvers.frequencies"]  # an edge that is meant
    state: dict[str, int] = {}  # 1 on the path, 2 done
    path: list[str] = []

    def walk(node: str) -> None:
        state[node] = 1
        path.append(node)
        for target in sorted(graph.get(node, ())):
            if target not in graph:
                continue
            if state.get(target) == 1:
                cycle = path[path.index(target) :] + [target]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if target not in state:
                walk(target)
        path.pop()
        state[node] = 2

    for node in sorted(graph):
        if node not in state and node != "pretwist":
            walk(node)


def test_a_planted_upward_import_is_caught(tmp_path: Path, monkeypatch) -> None:
    """The checker sees an import inside a function and one under TYPE_CHECKING."""
    planted = tmp_path / "pretwist" / "model" / "probe.py"
    planted.parent.mkdir(parents=True)
    planted.write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from ..responses.harmonic import X\n"
        "def f():\n    from ..cli import main\n"
    )
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", tmp_path / "pretwist")
    found = imports(planted)
    assert found == {"pretwist.responses.harmonic", "pretwist.cli"}
    assert all(layer(t) > layer("pretwist.model.probe") for t in found)


def test_import_pretwist_leaves_the_heavy_scipy_modules_unloaded() -> None:
    """The import-time ratio is measured in benchmarks/import_time.py; this is its cause, checked
    without timing: scipy.optimize, scipy.fft, scipy.sparse and the plotting and table extras are
    imported where they are used, never by `import pretwist` (statics importing the transfer
    module at the top once pulled in scipy.optimize and doubled the import time)."""
    import subprocess
    import sys

    heavy = "('scipy.optimize', 'scipy.fft', 'scipy.sparse', 'matplotlib', 'pyarrow')"
    code = f"import sys, pretwist; print(sorted(m for m in {heavy} if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
