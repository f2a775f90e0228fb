"""The check of a scheduler given by address, before distributed connects to it: the address
parsed, the host resolved, the connection made and the Dask greeting read, all within
:data:`SCHEDULER_TIMEOUT` seconds, and nothing sent to it."""

from __future__ import annotations

import contextlib
import re
import time
from typing import TYPE_CHECKING, Any

from ..errors import InvalidInputError
from .cases import _reason

if TYPE_CHECKING:
    import socket
    import ssl

__all__ = ["SCHEDULER_TIMEOUT"]

#: Seconds to wait for a scheduler given by address: its name resolved, the connection made and
#: its greeting read, all within this one deadline.
SCHEDULER_TIMEOUT = 5.0
#: The largest greeting accepted from a scheduler (a Dask handshake is about 60 bytes).
_GREETING_LIMIT = 1 << 16
_NOT_DASK = "so it is not a Dask scheduler"


def _parse_scheduler_address(address: str) -> tuple[str, str, int]:
    """``tcp://HOST:PORT`` (or ``HOST:PORT``, ``[::1]:PORT``, ``tls://...``) as (scheme, host, port)."""
    allowed = "the address of a Dask scheduler, tcp://HOST:PORT (e.g. tcp://127.0.0.1:8786)"
    text = address.strip()
    scheme, sep, rest = text.partition("://")
    scheme = scheme.lower() if sep else "tcp"
    if not sep:
        rest = text
    if scheme not in ("tcp", "tls"):
        raise InvalidInputError("--scheduler", address, f"{allowed}; {scheme}:// is not supported")
    match = re.fullmatch(r"\[([0-9A-Fa-f:.%\w]+)\]:(\d{1,5})|([^\s:/\[\]@?#]+):(\d{1,5})", rest)
    if match is None:
        raise InvalidInputError("--scheduler", address, allowed)
    host = match.group(1) or match.group(3)
    port = int(match.group(2) or match.group(4))
    if not 1 <= port <= 65535:
        raise InvalidInputError("--scheduler", address, f"{allowed}, with a port from 1 to 65535")
    return scheme, host, port


def _scheduler_error(address: str, reason: str) -> InvalidInputError:
    """The error of a ``--scheduler`` address that is not a running Dask scheduler, with why."""
    return InvalidInputError("--scheduler", address, f"the address of a running Dask scheduler ({reason})")


def _probe_scheduler(address: str, host: str, port: int, context: Any, deadline: float) -> None:
    """Raise InvalidInputError unless a Dask server at (host, port) greets within the deadline.

    A Dask server speaks first: on accepting a connection it sends its handshake, a message
    length (8 bytes), the frame count and lengths, and a msgpack map of its settings.  Nothing
    is sent to it, and nothing longer than :data:`_GREETING_LIMIT` is read.
    """
    infos = _resolve(address, host, port, deadline)
    sock = _connect(address, infos, deadline)
    try:
        if context is not None:
            sock = _wrap_tls(address, sock, context, host, deadline)
        _read_greeting(address, sock, deadline)
    finally:
        sock.close()


def _left(deadline: float) -> float:
    """The seconds left before ``deadline`` (:func:`time.monotonic`), negative once it has passed."""
    return deadline - time.monotonic()


def _waited() -> str:
    """The deadline as the messages name it (``5 s``)."""
    return f"{SCHEDULER_TIMEOUT:g} s"


def _resolve(address: str, host: str, port: int, deadline: float) -> list[Any]:
    """The addresses of ``host`` (getaddrinfo, in a thread: it has no timeout of its own)."""
    import socket
    import threading

    found: dict[str, Any] = {}

    def resolve() -> None:  # getaddrinfo has no timeout of its own
        try:
            found["infos"] = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
        except OSError as exc:
            found["error"] = exc

    resolver = threading.Thread(target=resolve, name="pretwist-resolve", daemon=True)
    resolver.start()
    resolver.join(max(0.0, _left(deadline)))
    if "error" in found:
        raise _scheduler_error(address, f"the host {host!r} is not known: {_reason(found['error'])}")
    if "infos" not in found:
        raise _scheduler_error(address, f"the host {host!r} was not resolved within {_waited()}")
    return list(found["infos"])


def _connect(address: str, infos: list[Any], deadline: float) -> socket.socket:
    """A connected socket to one of ``infos``, tried again (a scheduler may be starting) until the deadline."""
    import socket

    sock: socket.socket | None = None
    refused = False
    pause = 0.05
    while sock is None and _left(deadline) > 0:
        for family, kind, proto, _, where in infos:
            if _left(deadline) <= 0:
                break
            attempt = socket.socket(family, kind, proto)
            attempt.settimeout(_left(deadline))
            try:
                attempt.connect(where)
            except ConnectionRefusedError:
                refused = True
                attempt.close()
            except OSError as exc:
                attempt.close()
                if not isinstance(exc, TimeoutError):
                    raise _scheduler_error(address, f"the connection failed: {_reason(exc)}") from None
            else:
                sock = attempt
                break
        if sock is None and _left(deadline) > 0:  # a scheduler may be starting: try again until the deadline
            time.sleep(min(pause, max(0.0, _left(deadline))))
            pause = min(2 * pause, 0.5)
    if sock is None:
        if refused:
            raise _scheduler_error(address, f"nothing listens there: the connection was refused for {_waited()}")
        raise _scheduler_error(address, f"no answer within {_waited()}")
    return sock


def _wrap_tls(address: str, sock: socket.socket, context: ssl.SSLContext, host: str, deadline: float) -> socket.socket:
    """``sock`` after the TLS handshake with ``context``, within the deadline."""
    import ssl

    sock.settimeout(max(_left(deadline), 0.001))
    try:
        return context.wrap_socket(sock, server_hostname=host)
    except (ssl.SSLError, OSError) as exc:
        raise _scheduler_error(address, f"the TLS handshake failed: {_reason(exc)}") from None


def _receive(sock: socket.socket, count: int, deadline: float) -> bytes:
    """Exactly ``count`` bytes from ``sock`` before the deadline (TimeoutError, or ConnectionResetError)."""
    data = b""
    while len(data) < count:
        if _left(deadline) <= 0:
            raise TimeoutError
        sock.settimeout(_left(deadline))
        chunk = sock.recv(count - len(data))
        if not chunk:
            raise ConnectionResetError("closed")
        data += chunk
    return data


def _read_greeting(address: str, sock: socket.socket, deadline: float) -> None:
    """Raise InvalidInputError unless what ``sock`` sends first is a Dask handshake."""
    import struct

    head = b""
    try:
        head = _receive(sock, 8, deadline)
        (length,) = struct.unpack("=Q", head)
        if not 16 <= length <= _GREETING_LIMIT:
            raise ValueError(head)
        body = _receive(sock, length, deadline)
    except TimeoutError:
        raise _scheduler_error(address, f"it accepted the connection but sent no Dask greeting in {_waited()}, "
                                        f"{_NOT_DASK}") from None  # fmt: skip
    except ValueError:
        with contextlib.suppress(OSError):  # a little more of what it sent, to name it
            sock.settimeout(0.2)
            head += sock.recv(40)
        shown = head[:40].decode("ascii", "backslashreplace")
        raise _scheduler_error(address, f"it answered {shown!r}..., {_NOT_DASK}") from None
    except OSError as exc:
        detail = "closed the connection" if isinstance(exc, ConnectionResetError) else _reason(exc)
        raise _scheduler_error(address, f"it {detail} without a Dask greeting, {_NOT_DASK}") from None
    if not _is_dask_greeting(body):
        raise _scheduler_error(address, f"it answered {head[:8] + body[:32]!r}..., {_NOT_DASK}")


def _is_dask_greeting(body: bytes) -> bool:
    """Whether ``body`` (after the length) is a Dask handshake: frames whose first is a msgpack
    map of settings such as ``compression`` and ``pickle-protocol``."""
    import importlib
    import struct

    msgpack = importlib.import_module("msgpack")  # distributed's wire format (untyped)
    try:
        (count,) = struct.unpack_from("=Q", body)
        if not 1 <= count <= 64:
            return False
        lengths = struct.unpack_from(f"={count}Q", body, 8)
        start = 8 * (1 + count)
        first = body[start : start + lengths[0]]
        if len(first) != lengths[0]:
            return False
        settings = msgpack.unpackb(first, raw=False, strict_map_key=False)  # bounded: at most _GREETING_LIMIT bytes
    except Exception:
        return False
    return isinstance(settings, dict) and bool({"compression", "python", "pickle-protocol"} & set(settings))
