"""The checkpoint beside a sweep's output: its JSON lines (a header with the sweep's fingerprint,
then one line per case), the lock that keeps a second sweep off it, and the reading of it on a
rerun (a torn last line, from a kill, cut off)."""

from __future__ import annotations

import contextlib
import json
import os
import time
from pathlib import Path
from typing import Any

from ..errors import InvalidInputError
from .cases import _FORMAT, CaseOutcome, _reason

__all__ = ["checkpoint_path"]

_FLUSH_SECONDS = 0.2  # the longest a finished case waits in the checkpoint's buffer


def checkpoint_path(out: str | Path) -> Path:
    """The checkpoint beside the output ``results.parquet``: ``results.checkpoint.jsonl``.

    Parameters
    ----------
    out
        The sweep's output file.

    Returns
    -------
    Path

    Examples
    --------
    >>> checkpoint_path("out/results.parquet").name
    'results.checkpoint.jsonl'
    """
    target = Path(out)
    return target.with_name(target.stem + ".checkpoint.jsonl")


class _CheckpointLock:
    """An exclusive lock on a checkpoint, so that two sweeps on one ``--out`` never both compute
    every case into it: the file ``<checkpoint>.lock`` beside it, holding the owner's PID, locked
    with :func:`fcntl.flock` (where there is none, created with ``O_CREAT | O_EXCL``).

    The kernel drops a flock when its process dies, however it dies, so the lock file that a
    killed sweep leaves behind is stale by construction and the next sweep takes it over.  The
    holder removes the file when it is done; a sweep that locked a file which was meanwhile
    removed (or replaced) tries again on the new one.
    """

    def __init__(self, checkpoint: Path, out: str | Path) -> None:
        self.path = checkpoint.with_name(checkpoint.name + ".lock")
        self.checkpoint, self.out = checkpoint, out
        self.fd: int | None = None

    def __enter__(self) -> _CheckpointLock:
        try:
            import fcntl
        except ImportError:  # not POSIX
            self.fd = self._create_exclusive()
        else:
            self.fd = self._flock(fcntl)
        try:
            os.ftruncate(self.fd, 0)
            os.write(self.fd, f"{os.getpid()}\n".encode())
        except BaseException:
            self.__exit__()
            raise
        return self

    def __exit__(self, *exc: object) -> None:
        if self.fd is not None:
            with contextlib.suppress(OSError):
                self.path.unlink()  # while still holding it, so no one locks the removed file
            os.close(self.fd)
            self.fd = None

    def _flock(self, fcntl: Any) -> int:
        for _ in range(100):
            fd = self._open(os.O_RDWR | os.O_CREAT)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:  # held by another open file: another sweep
                holder = self._holder(fd)
                os.close(fd)
                raise self._held(holder) from None
            except OSError as exc:  # a file system without locks (ENOLCK)
                os.close(fd)
                raise self._unlockable(exc) from None
            try:
                current = os.stat(self.path)
            except FileNotFoundError:
                current = None
            mine = os.fstat(fd)
            if current is not None and (current.st_dev, current.st_ino) == (mine.st_dev, mine.st_ino):
                return fd
            os.close(fd)  # the holder removed it between our open and our lock: again, on the new file
        raise self._held(None)

    def _create_exclusive(self) -> int:
        """Without flock: the file created with O_EXCL, and one of a dead PID removed (best
        effort: two sweeps that find the same stale file at the same instant may both start)."""
        for _ in range(3):
            try:
                return self._open(os.O_RDWR | os.O_CREAT | os.O_EXCL)
            except FileExistsError:
                try:
                    fd = self._open(os.O_RDONLY)
                except FileNotFoundError:  # its holder just removed it
                    continue
                holder = self._holder(fd)
                age = time.time() - os.fstat(fd).st_mtime
                os.close(fd)
                if (holder is None and age < 10) or (holder is not None and _alive(holder)):
                    raise self._held(holder) from None  # (no PID yet: its holder is about to write it)
                with contextlib.suppress(FileNotFoundError):
                    self.path.unlink()  # stale: its process is gone
        raise self._held(None)

    def _open(self, flags: int) -> int:
        try:
            return os.open(self.path, flags, 0o644)
        except (FileExistsError, FileNotFoundError):
            if not self.path.parent.is_dir():
                raise self._unlockable(FileNotFoundError("no such folder")) from None
            raise
        except OSError as exc:
            raise self._unlockable(exc) from None

    @staticmethod
    def _holder(fd: int) -> int | None:
        with contextlib.suppress(OSError, ValueError):
            os.lseek(fd, 0, os.SEEK_SET)
            return int(os.read(fd, 32).decode("ascii").strip())
        return None

    def _unlockable(self, exc: OSError) -> InvalidInputError:
        allowed = f"a folder where the sweep can lock its checkpoint ({self.path}: {_reason(exc)})"
        return InvalidInputError("--out", str(self.out), allowed)

    def _held(self, holder: int | None) -> InvalidInputError:
        who = f"another sweep (process {holder})" if holder is not None else "another sweep"
        return InvalidInputError(
            "--out", str(self.out),
            f"{who} holds its checkpoint {self.checkpoint} (lock file {self.path.name}): "
            "wait for it to finish, or choose another --out",
        )  # fmt: skip


def _alive(pid: int) -> bool:
    """Whether process ``pid`` exists (for the lock file where there is no flock)."""
    import importlib

    try:
        psutil = importlib.import_module("psutil")  # distributed's dependency (untyped)
    except ImportError:
        return True
    return bool(psutil.pid_exists(pid))


class _Checkpoint:
    """The checkpoint file: a header line with the sweep's fingerprint, then one line per case."""

    def __init__(self, path: Path, fingerprint: str, cases: int) -> None:
        self.path, self.fingerprint, self.cases = path, fingerprint, cases
        self.handle: Any = None
        self.flushed = 0.0

    def __enter__(self) -> _Checkpoint:
        new = not self.path.exists() or self.path.stat().st_size == 0
        self.handle = self.path.open("a", encoding="utf-8")
        if new:
            self._line({"sweep": self.fingerprint, "cases": self.cases, "format": _FORMAT})
        return self

    def write(self, outcome: CaseOutcome) -> None:
        self._line({"case": outcome.index, "rows": [list(r) for r in outcome.rows], "error": outcome.error})

    def _line(self, record: dict[str, Any]) -> None:
        self.handle.write(json.dumps(record) + "\n")
        now = time.monotonic()
        if now - self.flushed > _FLUSH_SECONDS:  # to the OS within a fraction of a second: a killed run keeps them
            self.handle.flush()
            self.flushed = now

    def __exit__(self, *exc: object) -> None:
        self.handle.flush()
        os.fsync(self.handle.fileno())
        self.handle.close()


def _read_checkpoint(path: Path, fingerprint: str, cases: int) -> dict[int, CaseOutcome]:
    """The outcomes already in the checkpoint (a torn last line, from a kill, is cut off)."""
    if not path.exists():
        return {}
    text = path.read_text(encoding="utf-8")
    lines = text.split("\n")
    complete = lines[:-1]  # the text after the last newline is a torn write
    if lines[-1]:
        with path.open("r+", encoding="utf-8") as handle:
            handle.truncate(len(text.encode()) - len(lines[-1].encode()))
    if not complete:
        return {}
    try:
        header = json.loads(complete[0])
    except json.JSONDecodeError:
        header = {}
    if header.get("sweep") != fingerprint or header.get("cases") != cases:
        raise InvalidInputError(
            "checkpoint", str(path),
            "a checkpoint of this same sweep (the problem, [sweep] or options have changed): "
            "delete it, pass --fresh, or choose another --out",
        )  # fmt: skip
    done: dict[int, CaseOutcome] = {}
    for line in complete[1:]:
        record = json.loads(line)
        index = int(record["case"])
        done[index] = CaseOutcome(index, rows=tuple(tuple(r) for r in record["rows"]), error=record["error"])
    return done
