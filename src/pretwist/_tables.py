"""Plain-text tables, which results print themselves with (``to_table``): the base layer, so that
every layer's results can use it."""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["format_table"]


def format_table(header: Sequence[str], rows: Sequence[Sequence[float | str]], *, width: int = 13) -> str:
    """Right-aligned columns separated by two spaces; floats in %.6e-style short form.

    Each column is as wide as its widest cell, so a negative number never runs into the
    previous column (``3.786496e-02-4.145506e-03`` was the old output).

    Examples
    --------
    >>> print(format_table(["xi", "W"], [[0.0, -1.5], [1.0, 2.0]], width=10))
           xi           W
    0.000e+00  -1.500e+00
    1.000e+00   2.000e+00
    """

    def cell(v: float | str) -> str:
        return v if isinstance(v, str) else f"{v:.{max(width - 7, 1)}e}"

    table = [list(header)] + [[cell(v) for v in row] for row in rows]
    widths = [max(len(r[j]) for r in table if j < len(r)) for j in range(len(header))]
    return "\n".join("  ".join(c.rjust(w) for c, w in zip(r, widths, strict=False)) for r in table)
