"""Sweeps against adversarial input: a ``--scheduler`` that is no Dask scheduler (an HTTP server,
a server that talks first, tls:// without certificates, a closed port, malformed addresses), the
local cluster's dashboard, and two sweeps on one ``--out``.  Every address is on 127.0.0.1."""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from pathlib import Path

import pytest
from test_sweep import SHORT_FIG2, UNIFORM_B, _cli, _free_port, _read_csv, cluster  # noqa: F401 (a fixture)

from pretwist.cli import main
from pretwist.errors import InvalidInputError
from pretwist.sweep import AUDIT_ENV, SCHEDULER_TIMEOUT, _CheckpointLock, _client, _remote_client, checkpoint_path

pytest.importorskip("distributed")
psutil = pytest.importorskip("psutil")

SMALL = UNIFORM_B + "[sweep]\nB = [1.0, 4.0]\n"


def _problem(folder: Path, text: str = SHORT_FIG2) -> Path:
    problem = folder / "p.toml"
    problem.write_text(text)
    return problem


def _wait_for(condition, seconds: float) -> bool:
    deadline = time.monotonic() + seconds
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.02)
    return True


def _listening(port: int) -> bool:
    with socket.socket() as s:
        s.settimeout(0.5)
        return s.connect_ex(("127.0.0.1", port)) == 0


def _one_error_line(stderr: str, field: str, value: str) -> str:
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith(f"error: {field} = {value!r}: "), stderr
    assert "Traceback" not in stderr and "MemoryError" not in stderr and "TypeError" not in stderr
    return lines[0]


def _sweep_args(problem: Path, out: Path, *extra: str) -> list[str]:
    return ["sweep", str(problem), "--what", "modes", "--count", "1", "--out", str(out), *extra]


@pytest.fixture
def http_server(tmp_path) -> Iterator[int]:
    """``python -m http.server`` on a free loopback port: it answers, but it is no Dask scheduler."""
    port = _free_port()
    server = subprocess.Popen(
        [sys.executable, "-m", "http.server", str(port), "--bind", "127.0.0.1"],
        cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    try:
        assert _wait_for(lambda: _listening(port), 20), "http.server did not start"
        yield port
    finally:
        server.kill()
        server.wait(timeout=10)


@contextlib.contextmanager
def _talking_server(reply: bytes | None) -> Iterator[int]:
    """A loopback server (a thread of this process) that sends ``reply`` on accepting a
    connection, or closes it at once (``None``)."""
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen()
    listener.settimeout(0.1)
    stop = threading.Event()

    def serve() -> None:
        while not stop.is_set():
            try:
                conn, _ = listener.accept()
            except TimeoutError:
                continue
            except OSError:
                return
            with conn:
                if reply is not None:
                    conn.sendall(reply)
                    stop.wait(2)

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    try:
        yield int(listener.getsockname()[1])
    finally:
        stop.set()
        thread.join(timeout=5)
        listener.close()


# --- --scheduler: addresses that are no Dask scheduler --------------------------------------------


@pytest.mark.parametrize(
    ("scheme", "expected"),
    [
        # was: 24 s, then ``MemoryError: Unable to allocate 3.07 EiB`` (its answer read as a length)
        ("tcp", ("sent no Dask greeting", "not a Dask scheduler")),
        # was: a TypeError (distributed's connector wants an ssl_context)
        ("tls", ("tcp://HOST:PORT", "tls://", "distributed.comm.tls")),
    ],
    ids=["http-server", "tls-without-settings"],
)
def test_an_address_that_is_no_scheduler_is_exit_2_within_10_s(tmp_path, http_server, scheme, expected) -> None:
    """An HTTP server, or a tls:// address without Dask's TLS settings: one line in under 10 s, no file."""
    address = f"{scheme}://127.0.0.1:{http_server}"
    started = time.monotonic()
    result = _cli("sweep", str(_problem(tmp_path)), "--what", "harmonic", "--out", str(tmp_path / "r.parquet"),
                  "--scheduler", address, timeout=30)  # fmt: skip
    assert time.monotonic() - started < 10
    assert result.returncode == 2
    line = _one_error_line(result.stderr, "--scheduler", address)
    assert all(text in line for text in expected), line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.toml"]  # no table, checkpoint or lock


@pytest.mark.parametrize(
    ("reply", "expected"),
    [
        (b"SSH-2.0-OpenSSH_9.6\r\n", "it answered 'SSH-2.0-OpenSSH_9.6"),  # talks first, not Dask
        (b"\x10\x00\x00\x00\x00\x00\x00\x00" + b"\x00" * 16, "not a Dask scheduler"),  # a length, but no handshake
        (None, "closed the connection without a Dask greeting"),
    ],
    ids=["ssh-banner", "length-without-handshake", "closes-at-once"],
)
def test_servers_that_answer_otherwise_are_named_at_once(tmp_path, capsys, reply, expected) -> None:
    problem = _problem(tmp_path, SMALL)
    with _talking_server(reply) as port:
        address = f"tcp://127.0.0.1:{port}"
        started = time.monotonic()
        assert main(_sweep_args(problem, tmp_path / "r.parquet", "--scheduler", address)) == 2
        assert time.monotonic() - started < 3  # no waiting for the deadline: the answer is wrong
    line = _one_error_line(capsys.readouterr().err, "--scheduler", address)
    assert expected in line and "not a Dask scheduler" in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.toml"]


def test_a_workers_address_is_not_a_scheduler(tmp_path, capsys, cluster) -> None:  # noqa: F811
    """A Dask worker greets like a scheduler: the client's first request tells them apart."""
    from distributed import Client

    address, _, _ = cluster
    with Client(address, timeout=30) as client:
        worker = next(iter(client.scheduler_info()["workers"]))
    started = time.monotonic()
    assert main(_sweep_args(_problem(tmp_path, SMALL), tmp_path / "r.parquet", "--scheduler", worker)) == 2
    assert time.monotonic() - started < 10
    assert "not a scheduler" in _one_error_line(capsys.readouterr().err, "--scheduler", worker)
    assert not list(tmp_path.glob("r.*"))


def test_a_closed_port_is_refused_in_the_time_the_message_gives() -> None:
    """Was: refused after 20-42 s under load with a message saying 5 s.  Now one deadline covers
    the resolution, the connection (retried while refused: a scheduler may be starting) and the
    greeting, and the message gives that deadline."""
    address = f"tcp://127.0.0.1:{_free_port()}"
    started = time.monotonic()
    with pytest.raises(InvalidInputError) as caught:
        _remote_client(address)
    elapsed = time.monotonic() - started
    assert SCHEDULER_TIMEOUT - 0.1 <= elapsed < SCHEDULER_TIMEOUT + 1.5
    assert caught.value.field == "--scheduler" and caught.value.value == address
    assert f"the connection was refused for {SCHEDULER_TIMEOUT:g} s" in str(caught.value)


@pytest.mark.parametrize(
    ("address", "expected"),
    [
        ("ws://127.0.0.1:8786", "ws:// is not supported"),
        ("tcp://127.0.0.1", "tcp://HOST:PORT"),  # no port
        ("tcp://127.0.0.1:8786/status", "tcp://HOST:PORT"),
        ("tcp://127.0.0.1:0", "a port from 1 to 65535"),
        ("127.0.0.1:70000", "a port from 1 to 65535"),
        ("", "tcp://HOST:PORT"),
    ],
)
def test_malformed_scheduler_addresses_are_exit_2_at_once(tmp_path, capsys, address: str, expected: str) -> None:
    problem = _problem(tmp_path, SMALL)
    started = time.monotonic()
    assert main(_sweep_args(problem, tmp_path / "r.parquet", "--scheduler", address)) == 2
    assert time.monotonic() - started < 2
    assert expected in _one_error_line(capsys.readouterr().err, "--scheduler", address)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.toml"]


# --- the local cluster: no dashboard -----------------------------------------------------------------


def _listeners() -> list[tuple[int, str, int]]:
    """(pid, address, port) of every listening TCP socket of this process and its children."""
    me = psutil.Process()
    found = []
    for process in [me, *me.children(recursive=True)]:
        with contextlib.suppress(psutil.Error):
            for conn in process.net_connections(kind="tcp"):
                if conn.status == psutil.CONN_LISTEN:
                    found.append((process.pid, conn.laddr.ip, conn.laddr.port))
    return found


def test_the_local_cluster_starts_no_dashboard() -> None:
    """distributed always opens the scheduler's HTTP server (port 8787 by default, even with
    dashboard_address=None).  The sweep's cluster has no dashboard application and no routes:
    its HTTP servers are on ephemeral loopback ports and serve nothing, not even /health."""
    before = {port for _, _, port in _listeners()}
    with _client(None, 1) as client:
        info = client.scheduler_info()
        listeners = [entry for entry in _listeners() if entry[2] not in before]
        ports = {port for _, _, port in listeners}
        http_ports = [info["services"]["dashboard"], *(w["services"]["dashboard"] for w in info["workers"].values())]
        answers = {}
        for port in http_ports:
            assert port in ports  # these are this cluster's servers
            for route in ("/status", "/health", "/metrics", "/info/main/workers.html", "/json/counts.json"):
                try:
                    with urllib.request.urlopen(f"http://127.0.0.1:{port}{route}", timeout=5) as reply:
                        answers[port, route] = reply.status
                except urllib.error.HTTPError as exc:
                    answers[port, route] = exc.code
    assert len(http_ports) == 2 and 8787 not in ports
    assert {ip for _, ip, _ in listeners} == {"127.0.0.1"}  # nothing on another interface
    assert set(answers.values()) == {404}  # no dashboard, no info pages, no metrics


def test_a_sweep_while_port_8787_is_taken_prints_nothing_on_stderr(tmp_path) -> None:
    """Was: a second concurrent sweep printed a four-line UserWarning (port 8787 in use, with
    distributed's absolute path).  Port 8787 is held here (unless something already holds it)."""
    holder = socket.socket()
    holder.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    with contextlib.suppress(OSError):
        holder.bind(("127.0.0.1", 8787))
        holder.listen()
    try:
        assert _listening(8787)
        result = _cli(*_sweep_args(_problem(tmp_path, SMALL), tmp_path / "r.parquet", "--workers", "1"), timeout=60)
    finally:
        holder.close()
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    assert "2 cases: 2 computed on 1 local worker" in result.stdout


# --- two sweeps on one --out ------------------------------------------------------------------------


def test_a_second_sweep_on_the_same_out_is_refused_while_the_first_runs(tmp_path) -> None:
    """Was: both sweeps computed every case into the one checkpoint.  Now the second exits 2
    naming --out and the first sweep's process, and the first computes each case once."""
    problem = _problem(tmp_path)
    out = tmp_path / "s.parquet"
    audit = tmp_path / "audit.txt"
    lock = checkpoint_path(out).with_name("s.checkpoint.jsonl.lock")
    command = [sys.executable, "-m", "pretwist.cli", "sweep", str(problem), "--what", "harmonic", "--out", str(out),
               "--workers", "1"]  # fmt: skip
    env = {**os.environ, AUDIT_ENV: str(audit), "OPENBLAS_NUM_THREADS": "1"}
    first = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        assert _wait_for(lock.exists, 20), "the first sweep took no lock"
        started = time.monotonic()
        second = subprocess.run(command, capture_output=True, text=True, env=env, timeout=30)
        assert time.monotonic() - started < 5  # refused before any cluster starts
        still_running = first.poll() is None
        _, err = first.communicate(timeout=60)
    finally:
        if first.poll() is None:
            first.kill()
            first.wait(timeout=10)
    assert still_running, "the first sweep ended before the second started: the test proves nothing"
    assert second.returncode == 2
    line = _one_error_line(second.stderr, "--out", str(out))
    assert f"another sweep (process {first.pid}) holds its checkpoint" in line and "choose another --out" in line
    assert first.returncode == 0, err
    computed = audit.read_text().split()
    assert len(computed) == 180 and len(set(computed)) == 180  # each case once
    assert len(_read_csv(tmp_path / "s.csv")) == 180
    assert not lock.exists()  # released


def test_a_lock_held_elsewhere_refuses_at_once_and_leaves_no_file(tmp_path, capsys) -> None:
    problem = _problem(tmp_path, SMALL)
    out = tmp_path / "r.parquet"
    with _CheckpointLock(checkpoint_path(out), out) as held:
        assert held.path.read_text() == f"{os.getpid()}\n"
        started = time.monotonic()
        assert main(_sweep_args(problem, out)) == 2
        assert time.monotonic() - started < 2
    line = _one_error_line(capsys.readouterr().err, "--out", str(out))
    assert f"another sweep (process {os.getpid()}) holds its checkpoint" in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.toml"]


def test_the_stale_lock_of_a_killed_sweep_is_taken_over(tmp_path) -> None:
    """A process that holds the lock is killed with SIGKILL: its lock file stays, with its PID,
    and the next sweep takes it over (the kernel dropped the lock with the process)."""
    out = tmp_path / "r.parquet"
    checkpoint = checkpoint_path(out)
    holder = subprocess.Popen(
        [sys.executable, "-c",
         "import sys, time\nfrom pathlib import Path\nfrom pretwist.sweep import _CheckpointLock\n"
         f"with _CheckpointLock(Path({str(checkpoint)!r}), 'r.parquet'):\n    print('held', flush=True)\n"
         "    time.sleep(60)\n"],
        stdout=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "held"
        lock = _CheckpointLock(checkpoint, out)
        with pytest.raises(InvalidInputError, match=f"another sweep \\(process {holder.pid}\\)"):
            lock.__enter__()
        holder.send_signal(signal.SIGKILL)
        holder.wait(timeout=10)
    finally:
        if holder.poll() is None:
            holder.kill()
            holder.wait(timeout=10)
    assert lock.path.read_text() == f"{holder.pid}\n"  # stale: its process is dead
    with lock:
        assert lock.path.read_text() == f"{os.getpid()}\n"
    assert not lock.path.exists()


def test_a_stale_or_garbled_lock_file_does_not_block_a_sweep(tmp_path, capsys) -> None:
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    problem = _problem(tmp_path, SMALL)
    out = tmp_path / "r.parquet"
    lock = checkpoint_path(out).with_name("r.checkpoint.jsonl.lock")
    lock.write_text(dead.stdout)  # the PID of a process that has ended
    with _CheckpointLock(checkpoint_path(out), out):
        pass
    assert not lock.exists()
    lock.write_text("not a pid\n")
    assert main(_sweep_args(problem, out, "--workers", "1")) == 0
    assert "2 cases: 2 computed" in capsys.readouterr().out
    assert not lock.exists() and (tmp_path / "r.csv").exists()


def test_without_flock_the_lock_file_is_created_exclusively_and_a_dead_pid_is_stale(tmp_path) -> None:
    """The fallback where there is no fcntl (not POSIX): O_CREAT | O_EXCL and the PID's liveness."""
    out = tmp_path / "r.parquet"
    lock = _CheckpointLock(checkpoint_path(out), out)
    lock.path.write_text(f"{os.getpid()}\n")  # a live holder
    with pytest.raises(InvalidInputError, match=f"another sweep \\(process {os.getpid()}\\)"):
        lock._create_exclusive()
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    lock.path.write_text(dead.stdout)
    fd = lock._create_exclusive()  # the dead one's file removed, and a new one created
    os.close(fd)
    assert lock.path.read_text() == ""
    with pytest.raises(InvalidInputError, match="another sweep holds"):  # just created, no PID yet
        lock._create_exclusive()
    os.utime(lock.path, (time.time() - 60, time.time() - 60))  # an empty file of a minute ago: stale
    os.close(lock._create_exclusive())
    lock.path.unlink()
