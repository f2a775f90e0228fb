"""Directives of the pretwist documentation.

``.. pretwist-help:: COMMAND``
    The ``pretwist COMMAND --help`` text, as a literal block, read from the CLI's own parser at
    build time (the function of the ``pretwist`` console script), so the user guide always shows
    the options the program has.
    Without an argument: ``pretwist --help``.
``.. pretwist-example:: NAME.py``
    The docstring of ``examples/NAME.py``, as reStructuredText (an indented block after a
    paragraph is a literal block, as the scripts' usage lines are meant).
``.. pretwist-pending:: NAME``
    The API entry of ``pretwist.NAME`` for a name of ``PENDING_API`` (docs/conf.py): an autodoc
    directive once ``pretwist`` exports the name, a note until then.

It also applies ``DOCSTRING_FIXES`` (docs/conf.py) to the docstrings autodoc renders, and warns
about a fix whose text the docstring no longer has (the source was fixed: remove the entry).
"""

from __future__ import annotations

import ast
import contextlib
import inspect
import io
import os
import re
from pathlib import Path
from typing import Any

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.application import Sphinx
from sphinx.util import logging
from sphinx.util.docutils import SphinxDirective
from sphinx.util.nodes import nested_parse_with_titles

logger = logging.getLogger(__name__)

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
#: The width of the help text (argparse reads COLUMNS).
HELP_COLUMNS = "100"


def cli_main() -> Any:
    """The function behind the ``pretwist`` command: its console-script entry point where the
    package is installed (the command's own address), else ``pretwist.cli.main``."""
    from importlib.metadata import entry_points

    for entry in entry_points(group="console_scripts", name="pretwist"):
        return entry.load()
    from pretwist.cli import main

    return main


def cli_help(command: str | None) -> str:
    """What ``pretwist [COMMAND] --help`` prints."""
    main = cli_main()
    argv = [command, "--help"] if command else ["--help"]
    out = io.StringIO()
    saved = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = HELP_COLUMNS
    try:
        with contextlib.redirect_stdout(out), contextlib.suppress(SystemExit):
            main(argv)
    finally:
        if saved is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = saved
    text = out.getvalue()
    if not text.startswith("usage: pretwist"):
        raise ValueError(f"pretwist {' '.join(argv)} printed no help: {text[:200]!r}")
    return text


def subcommands() -> list[str]:
    """The subcommands that ``pretwist --help`` lists, in its order."""
    match = re.search(r"\{([\w,-]+)\}", cli_help(None))
    if match is None:
        raise ValueError("pretwist --help lists no subcommands")
    return match.group(1).split(",")


def example_docstring(path: Path) -> str:
    """The docstring of an example script as reStructuredText: a block indented by four spaces or
    more after a paragraph is a literal block (``text:`` becomes ``text::``, or a ``::`` line is
    put before it), as the scripts' usage lines are meant."""
    docstring = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8")))
    if not docstring:
        raise ValueError(f"{path.name} has no docstring")
    lines = docstring.splitlines()
    out: list[str] = []
    for k, line in enumerate(lines):
        starts_block = k > 1 and not lines[k - 1].strip() and line.startswith("    ") and line.strip()
        before = lines[k - 2] if k > 1 else ""
        if starts_block and before.strip() and not before.startswith(" ") and not before.endswith("::"):
            if before.endswith(":"):
                out[-2] = before + ":"
            else:
                out[-1:] = ["", "::", ""]
        out.append(line)
    return "\n".join(out)


class HelpDirective(SphinxDirective):
    optional_arguments = 1
    has_content = False

    def run(self) -> list[nodes.Node]:
        command = self.arguments[0] if self.arguments else None
        try:
            text = cli_help(command)
        except Exception as exc:  # reported as a build error, with its reason
            raise self.error(f"pretwist-help {command or ''}: {exc}") from exc
        source = inspect.getsourcefile(cli_main())
        if source:  # an incremental build reads the page again when the parser changes
            self.env.note_dependency(source)
        block = nodes.literal_block(text, text)
        block["language"] = "text"
        return [block]


class ExampleDirective(SphinxDirective):
    required_arguments = 1
    has_content = False

    def run(self) -> list[nodes.Node]:
        path = EXAMPLES / self.arguments[0]
        if not path.is_file():
            raise self.error(f"pretwist-example: no examples/{self.arguments[0]}")
        self.env.note_dependency(str(path))
        return self._parse(example_docstring(path), str(path))

    def _parse(self, text: str, source: str) -> list[nodes.Node]:
        container = nodes.container()
        nested_parse_with_titles(self.state, StringList(text.splitlines(), source=source), container)
        return container.children


class PendingDirective(SphinxDirective):
    required_arguments = 1
    has_content = False

    def run(self) -> list[nodes.Node]:
        import pretwist

        name = self.arguments[0]
        pending = self.config.pretwist_pending_api
        if name not in pending:
            raise self.error(f"pretwist-pending: {name} is not in PENDING_API (docs/conf.py); use autodoc")
        if not hasattr(pretwist, name):
            note = nodes.note()
            note += nodes.paragraph(text=f"pretwist.{name} is not exported by the top-level package yet.")
            return [note]
        obj: Any = getattr(pretwist, name)
        kind = "autoclass" if inspect.isclass(obj) else "autofunction" if callable(obj) else "autodata"
        container = nodes.container()
        lines = StringList([f".. {kind}:: pretwist.{name}", ""], source=self.get_source_info()[0])
        nested_parse_with_titles(self.state, lines, container)
        return container.children


def fix_docstring(app: Sphinx, what: str, name: str, obj: object, options: object, lines: list[str]) -> None:
    """Apply the ``DOCSTRING_FIXES`` of ``name`` to its docstring's ``lines``, in place."""
    for old, new in app.config.pretwist_docstring_fixes.get(name, []):
        hits = [k for k, line in enumerate(lines) if old in line]
        if not hits:
            logger.warning(
                f"DOCSTRING_FIXES of docs/conf.py: the docstring of {name} no longer contains {old!r}; "
                "if its source was fixed, remove the entry",
                type="pretwist", subtype="docstring-fix",
            )  # fmt: skip
        for k in hits:
            lines[k] = lines[k].replace(old, new)


def setup(app: Sphinx) -> dict[str, Any]:
    app.add_config_value("pretwist_pending_api", [], "env")
    app.add_config_value("pretwist_docstring_fixes", {}, "env")
    app.connect("autodoc-process-docstring", fix_docstring, priority=100)  # before numpydoc's (500)
    app.add_directive("pretwist-help", HelpDirective)
    app.add_directive("pretwist-example", ExampleDirective)
    app.add_directive("pretwist-pending", PendingDirective)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
