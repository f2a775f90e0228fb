"""Helpers of the command line: grids, JSON, atomic files, readable tables."""

from __future__ import annotations

import json
import math
import os
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import InvalidInputError

FloatArray = NDArray[np.float64]

MAX_GRID_POINTS = 1_000_000


def parse_grid(text: str, *, field: str, lower: float | None = None, upper: float | None = None) -> FloatArray:
    """A list ``1,3,5`` or an inclusive range ``start:stop:step`` as an array; a range always
    ends at ``stop``, its last step shorter where ``step`` does not divide it.

    Each way to get it wrong has its own message: not numbers, a range of other
    than three parts, a zero or negative step, a reversed range, more than
    :data:`MAX_GRID_POINTS` points, and values outside [lower, upper].
    """
    if text is None or not text.strip():
        raise InvalidInputError(field, text, "a list such as 0,0.5,1 or a range start:stop:step")
    text = text.strip()
    if ":" in text:
        values = _parse_range(text, field)
    else:
        try:
            values = np.array([float(p) for p in text.split(",")])
        except ValueError:
            raise InvalidInputError(field, text, "numbers separated by commas, or a range start:stop:step") from None
    if values.size == 0 or not np.all(np.isfinite(values)):
        raise InvalidInputError(field, text, "finite numbers")
    if values.size > MAX_GRID_POINTS:
        raise InvalidInputError(field, text, f"at most {MAX_GRID_POINTS} points")
    low = -np.inf if lower is None else lower
    high = np.inf if upper is None else upper
    outside = (values < low) | (values > high)
    if np.any(outside):
        bad = float(values[outside][0])
        if upper is None:
            allowed = f"every value must be >= {low:g}"
        elif lower is None:
            allowed = f"every value must be <= {high:g}"
        else:
            allowed = f"every value must lie in [{low:g}, {high:g}]"
        raise InvalidInputError(field, bad, allowed)
    return np.asarray(values, dtype=float)


def _parse_range(text: str, field: str) -> FloatArray:
    try:
        parts = [float(p) for p in text.split(":")]
    except ValueError:
        raise InvalidInputError(field, text, "a range start:stop:step of three numbers") from None
    if len(parts) != 3:
        raise InvalidInputError(field, text, "a range start:stop:step of three numbers")
    start, stop, step = parts
    if not all(math.isfinite(p) for p in parts):
        raise InvalidInputError(field, text, "a range of finite numbers")
    if step == 0:
        raise InvalidInputError(field, text, "a range whose step is not zero")
    if step < 0:
        raise InvalidInputError(field, text, "a range whose step is positive (start:stop:step, start <= stop)")
    if stop < start:
        raise InvalidInputError(field, text, "a range whose stop is not below its start (start:stop:step)")
    count = (stop - start) / step * (1 + 1e-12) + 1e-9
    if count + 1 > MAX_GRID_POINTS:
        raise InvalidInputError(field, text, f"a range of at most {MAX_GRID_POINTS} points")
    values = start + step * np.arange(int(math.floor(count)) + 1)
    values[-1] = min(values[-1], stop)
    if stop - values[-1] > 1e-9 * step:  # the range always ends at stop (0:12.1:0.5 ends at 12.1)
        values = np.append(values, stop)
    return np.asarray(values, dtype=float)


def to_json(payload: dict[str, Any]) -> str:
    """Compact JSON with arrays as lists; refuses NaN/inf (a bug, never silently printed)."""

    def convert(value: Any) -> Any:
        if isinstance(value, np.ndarray):
            return convert(value.tolist())
        if isinstance(value, dict):
            return {str(k): convert(v) for k, v in value.items()}
        if isinstance(value, list | tuple):
            return [convert(v) for v in value]
        if isinstance(value, np.floating | np.integer):
            return value.item()
        return value

    return json.dumps(convert(payload), allow_nan=False)


def write_atomically(path: str | Path, write: Callable[[Path], None]) -> None:
    """Write through a temporary file in the same folder, then rename over ``path``.

    If ``write`` fails, the temporary file is removed and ``path`` is untouched.
    """
    target = check_output(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix or ".tmp", dir=target.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        write(tmp_path)
        umask = os.umask(0)  # mkstemp makes 0600: give the file the usual permissions
        os.umask(umask)
        os.chmod(tmp_path, 0o666 & ~umask)
        os.replace(tmp_path, target)
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise


def check_output(path: str | Path, field: str = "output") -> Path:
    """An output path that can be written: its folder exists and it is not a directory.

    Commands check every output before writing any, so that a bad second output
    leaves no first file behind.
    """
    target = Path(path)
    if target.is_dir():
        raise InvalidInputError(field, str(path), "a file name, not a directory")
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise InvalidInputError(field, str(path), "a file in a folder that exists")
    return target.parent / target.name if str(target.parent) else Path(".") / target.name


def format_table(header: Sequence[str], rows: Sequence[Sequence[float | str]], *, width: int = 13) -> str:
    """Right-aligned columns separated by two spaces; floats in %.6e-style short form.

    Each column is as wide as its widest cell, so a negative number never runs into the
    previous column (``3.786496e-02-4.145506e-03`` was the old output).
    """

    def cell(v: float | str) -> str:
        return v if isinstance(v, str) else f"{v:.{max(width - 7, 1)}e}"

    table = [list(header)] + [[cell(v) for v in row] for row in rows]
    widths = [max(len(r[j]) for r in table if j < len(r)) for j in range(len(header))]
    return "\n".join("  ".join(c.rjust(w) for c, w in zip(r, widths, strict=False)) for r in table)


class SilentBar:
    """What :func:`progress_bar` returns where no bar is shown: the same calls, doing nothing."""

    def __enter__(self) -> SilentBar:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def update(self, n: int = 1) -> None:
        return None

    def set_description(self, desc: str | None = None) -> None:
        return None

    def close(self) -> None:
        return None


def progress_bar(total: int, *, unit: str, show: bool | None = None, initial: int = 0, desc: str | None = None,
                 leave: bool = True) -> Any:  # fmt: skip
    """A tqdm bar on stderr with the count, the rate and the time left, shown on a terminal
    (``show=None``) or as ``show`` says; a :class:`SilentBar` in a pipe, in CI, or without tqdm."""
    import importlib.util
    import sys

    visible = sys.stderr.isatty() if show is None else show
    if not visible or importlib.util.find_spec("tqdm") is None:
        return SilentBar()
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, unit=unit, desc=desc, leave=leave, smoothing=0.1, dynamic_ncols=True)


def write_csv(
    path: str | Path, tau: FloatArray, xi: FloatArray, columns: dict[str, FloatArray],
    names: tuple[str, str] = ("tau", "xi"),
) -> None:  # fmt: skip
    """A tidy table, one row per (tau, xi), written atomically; each column is (n_tau, n_xi).
    ``names`` head the two grid columns (``t_s``, ``x_m`` for an SI problem)."""
    fields = list(columns)

    def write(tmp: Path) -> None:
        with tmp.open("w", encoding="utf-8", newline="") as handle:
            handle.write(",".join([*names, *fields]) + "\n")
            tt, xx = np.meshgrid(tau, xi, indexing="ij")
            table = np.column_stack([tt.ravel(), xx.ravel(), *(columns[n].ravel() for n in fields)])
            np.savetxt(handle, table, delimiter=",", fmt="%.17g")

    write_atomically(path, write)
