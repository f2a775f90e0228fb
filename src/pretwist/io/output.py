"""Helpers of the command line: grids, JSON, atomic files, readable tables."""

from __future__ import annotations

import argparse
import contextlib
import errno
import json
import math
import os
import sys
import tempfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._numbers import MAX_SQUARABLE
from ..errors import InvalidInputError

FloatArray = NDArray[np.float64]

MAX_GRID_POINTS = 1_000_000
#: The largest magnitude of a grid value: solvers square speeds and frequencies, and a square
#: beyond 1.8e308 raises OverflowError (``--speeds 1e300``).
MAX_GRID_MAGNITUDE = MAX_SQUARABLE


def parse_grid(text: str, *, field: str, lower: float | None = None, upper: float | None = None) -> FloatArray:
    """A list ``1,3,5`` or an inclusive range ``start:stop:step`` as an array; a range always
    ends at ``stop``, its last step shorter where ``step`` does not divide it.

    Each way to get it wrong has its own message: not numbers, a range of other
    than three parts, a zero or negative step, a reversed range, more than
    :data:`MAX_GRID_POINTS` points, a magnitude above :data:`MAX_GRID_MAGNITUDE`, and values
    outside [lower, upper].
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
    if np.any(np.abs(values) > MAX_GRID_MAGNITUDE):
        big = float(values[np.argmax(np.abs(values) > MAX_GRID_MAGNITUDE)])
        raise InvalidInputError(field, big, f"numbers of magnitude at most {MAX_GRID_MAGNITUDE:g}")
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
    """Compact JSON with arrays as lists; refuses NaN/inf (a bug, never silently printed): the
    ValueError names the key, so the internal-error line says where.

    >>> to_json({"f": np.array([1.0, 2.5])})
    '{"f": [1.0, 2.5]}'
    >>> to_json({"f": [1.0, float("nan")]})
    Traceback (most recent call last):
    ...
    ValueError: the JSON output would hold nan at f[2] (JSON has no NaN or infinity)
    """

    def convert(value: Any, where: str) -> Any:
        if isinstance(value, np.ndarray):
            return convert(value.tolist(), where)
        if isinstance(value, dict):
            return {str(k): convert(v, f"{where}.{k}" if where else str(k)) for k, v in value.items()}
        if isinstance(value, list | tuple):
            return [convert(v, f"{where}[{k}]") for k, v in enumerate(value, start=1)]
        if isinstance(value, np.floating | np.integer):
            value = value.item()
        if isinstance(value, float) and not math.isfinite(value):
            raise ValueError(f"the JSON output would hold {value} at {where} (JSON has no NaN or infinity)")
        return value

    return json.dumps(convert(payload, ""), allow_nan=False)


def write_atomically(path: str | Path, write: Callable[[Path], None], *, field: str = "output") -> None:
    """Write through a temporary file in the same folder, then rename over ``path``.

    If ``write`` fails, the temporary file is removed and ``path`` is untouched.  A symbolic
    link is written through (the link stays a link); a device or FIFO that exists
    (``/dev/null``, ``/dev/stdout``) is written into, never renamed over.  Every refusal of the
    system (a read-only folder, a full disk) is an InvalidInputError naming ``field``, the path
    and the reason.
    """
    target = check_output(path, field)
    if target.exists() and not target.is_file():
        try:
            write(target)
        except OSError as exc:
            raise _unwritable(field, path, exc) from None
        return
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix or ".tmp", dir=target.parent)
    except OSError as exc:
        raise _unwritable(field, path, exc) from None
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        write(tmp_path)
        umask = os.umask(0)  # mkstemp makes 0600: give the file the usual permissions
        os.umask(umask)
        os.chmod(tmp_path, 0o666 & ~umask)
        os.replace(tmp_path, target)
    except BaseException as exc:
        tmp_path.unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise _unwritable(field, path, exc) from None
        raise


def _unwritable(field: str, path: str | Path, exc: OSError) -> InvalidInputError:
    return InvalidInputError(field, str(path), f"a file that can be written ({exc.strerror or exc})")


def check_output(path: str | Path, field: str = "output") -> Path:
    """An output path that can be written: its folder exists and it is not a directory; a
    symbolic link is followed to the file it names (which must be in a folder that exists).

    Commands check every output before writing any, so that a bad second output
    leaves no first file behind.
    """
    target = Path(path)
    if target.is_symlink():  # written through, as the shell's > does: the link stays a link
        resolved = Path(os.path.realpath(target))
        if not resolved.parent.is_dir():
            reason = f"{resolved.parent}: {os.strerror(errno.ENOENT)}"
            raise InvalidInputError(
                field, str(path), f"a file that can be written (a symbolic link to {resolved}; {reason})"
            )
        target = resolved
    if target.is_dir():
        raise InvalidInputError(field, str(path), "a file name, not a directory")
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        blocking = next((p for p in (folder, *folder.parents) if p.exists()), None)
        reason = (
            f"{blocking}: {os.strerror(errno.ENOTDIR)}" if blocking is not None and not blocking.is_dir()
            else f"{folder}: {os.strerror(errno.ENOENT)}"
        )  # fmt: skip
        raise InvalidInputError(field, str(path), f"a file in a folder that exists ({reason})")
    return target.parent / target.name if str(target.parent) else Path(".") / target.name


#: The options that name files the command writes, by their argparse ``dest``.
_OUTPUT_OPTIONS = {"csv": "--csv", "plot": "--plot", "out": "--out", "folder": "--out", "copy": "--copy"}


def output_options(args: argparse.Namespace | None) -> dict[str, str]:
    """The output options the command was given, and their paths as written."""
    given = {}
    for dest, option in _OUTPUT_OPTIONS.items():
        value = getattr(args, dest, None)
        if isinstance(value, str) and value:
            given[option] = value
    return given


def _option_of(path: str | os.PathLike[str], options: Mapping[str, str]) -> tuple[str, str] | None:
    """The output option whose path is ``path``, holds it (a folder), or is its twin beside it
    (``results.checkpoint.jsonl`` of ``--out results.parquet``)."""
    p = Path(os.path.abspath(path))
    for option, value in options.items():
        v = Path(os.path.abspath(value))
        if p == v or v in p.parents or (p.parent == v.parent and p.name.startswith(v.stem + ".")):
            return option, value
    return None


def as_option(exc: InvalidInputError, options: Mapping[str, str]) -> InvalidInputError:
    """``exc`` of a file written (field ``output``) named by the option that gave the path."""
    if exc.field != "output" or not isinstance(exc.value, str):
        return exc
    found = _option_of(exc.value, options)
    return exc if found is None else InvalidInputError(found[0], exc.value, exc.allowed)


def system_error(exc: OSError, options: Mapping[str, str]) -> InvalidInputError:
    """An operating system's refusal (a checkpoint that is a folder, a read-only disk) as the
    error of the option that gave the path, with the system's reason."""
    reason = exc.strerror or str(exc) or type(exc).__name__
    if exc.filename is None:
        return InvalidInputError("file", "?", f"a file that can be read and written ({reason})")
    path = os.fsdecode(exc.filename)
    found = _option_of(path, options)
    if found is None:
        return InvalidInputError("file", path, f"a file that can be read and written ({reason})")
    option, value = found
    if os.path.abspath(value) == os.path.abspath(path):
        return InvalidInputError(option, value, f"a path that can be written ({reason})")
    return InvalidInputError(option, value, f"a path whose files can be written ({path}: {reason})")


class StdoutError(Exception):
    """The output could not be printed: stdout is closed, a pipe whose reader has gone, or full."""


def print_output(text: str) -> None:
    """``text`` and a newline on stdout, flushed; a closed or broken stdout raises StdoutError
    (and stdout is pointed at the null device, so that Python's own flush at exit stays quiet)."""
    stream = sys.stdout
    if stream is None:  # the process was started with stdout closed (>&-)
        raise StdoutError("the output could not be printed: stdout is closed")
    try:
        stream.write(text + "\n")
        stream.flush()
    except OSError as exc:
        with contextlib.suppress(OSError, ValueError):
            null = os.open(os.devnull, os.O_WRONLY)
            os.dup2(null, stream.fileno())
            os.close(null)
        raise StdoutError(f"the output could not be printed to stdout ({exc.strerror or exc})") from None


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
