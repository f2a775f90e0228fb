"""The import graph of src/pretwist has no cycles, counting the imports inside functions
(they run when the function does); imports under `if TYPE_CHECKING:` never run and are left
out.  A cycle hid here before: modes and transfer imported each other inside functions."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "pretwist"


def _runtime_imports(tree: ast.AST, module: str) -> set[str]:
    found: set[str] = set()

    def visit(node: ast.AST) -> None:
        if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING":
            for child in node.orelse:
                visit(child)
            return
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            if node.module:
                found.add(node.module.split(".")[0])
            else:  # from . import a, b
                found.update(alias.name for alias in node.names if (PACKAGE / f"{alias.name}.py").exists())
                found.add("__init__") if any(alias.name == "__version__" for alias in node.names) else None
        elif isinstance(node, ast.Import):
            found.update(a.name.split(".")[1] for a in node.names if a.name.startswith("pretwist."))
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(tree)
    found.discard(module)
    return found


def import_graph() -> dict[str, set[str]]:
    graph = {}
    for path in sorted(PACKAGE.glob("*.py")):
        graph[path.stem] = _runtime_imports(ast.parse(path.read_text()), path.stem)
    return graph


def test_the_import_graph_has_no_cycle() -> None:
    graph = import_graph()
    assert {"modes", "transfer", "_modal", "harmonic"} <= set(graph)
    assert "transfer" in graph["modes"] and "_modal" in graph["transfer"]  # the edges that are meant
    state: dict[str, int] = {}  # 1 on the path, 2 done
    path: list[str] = []

    def walk(node: str) -> None:
        state[node] = 1
        path.append(node)
        for target in sorted(graph.get(node, ())):
            if state.get(target) == 1:
                cycle = path[path.index(target) :] + [target]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if target not in state:
                walk(target)
        path.pop()
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            walk(node)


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
