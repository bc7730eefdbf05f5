"""The worker's side of :mod:`lipsl.cli._worker`: warm up once, then fork a child per command.

The parent loads the command line and lipsl, runs one sagittal and one 3D prediction (which
loads the compiled core from numba's disk cache), checks that it has its socket's key and
then only accepts connections, forks and reaps: it never runs a command itself, so that no
command's state (module globals, matplotlib figures, warning registries, random state)
reaches the next one. The children are :func:`lipsl.cli._child.run_child`. The parent keeps
each child's connection: it kills a child whose caller has died (even a stopped one), tells
the caller when its child died of a signal, and stops a child while its caller is stopped
(``kill -STOP``, which the caller cannot relay as it relays Ctrl-Z), then resumes it.
"""

from __future__ import annotations

import os
import select
import signal
import socket
import sys
import time

from ..predict import predict
from . import _app
from ._child import RAN, run_child
from ._worker import (
    ACK,
    FDS,
    REFUSED,
    STATUS,
    _package,
    idle_seconds,
    key,
    peer_credentials,
    peer_is_us,
    receive,
    request,
    send,
    setting,
    worker_sockets,
)

__all__ = ["serve", "warm_up"]

#: Seconds between two checks for finished children, dead callers and the idle time.
TICK = 0.5
#: Seconds a connection may take to send its request (a silent one must not stall others).
REQUEST_TIMEOUT = 2.0


def warm_up() -> None:
    """Load every command and the compiled kernels of the common calls (about 1 s, once)."""
    _app.build_parser()
    predict(0.4)
    predict(0.4, vy0=-0.1, swing_y0=-0.2)


def _caller(conn: socket.socket):
    """The caller's process: ``(kind, handle, pid)``, the handle a pidfd (Linux) or the pid.

    None if unknown.
    """
    creds = peer_credentials(conn)
    if creds is None:
        return None
    pid = creds[0]
    try:
        return ("fd", os.pidfd_open(pid), pid) if hasattr(os, "pidfd_open") else ("pid", pid, pid)
    except OSError:
        return ("pid", pid, pid)


def _caller_gone(caller) -> bool:
    if caller is None:
        return False
    kind, handle, _ = caller
    if kind == "fd":
        return bool(select.select([handle], [], [], 0)[0])
    try:
        os.kill(handle, 0)
    except ProcessLookupError:
        return True
    except PermissionError:
        return False
    return False


def _stopped(pid: int) -> bool | None:
    """Whether the process ``pid`` is stopped by a signal (state ``T``); None if unknown."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            stat = f.read()
    except OSError:
        return None
    end = stat.rfind(b")")  # the command name may hold spaces and parentheses
    return stat[end + 2 : end + 3] == b"T"


class Worker:
    """The serving loop's state: socket, lock, children (pid: connection, caller), counters."""

    def __init__(self, path: str, lock) -> None:
        self.path, self.lock = path, lock
        self.idle = idle_seconds()
        self.children: dict[int, tuple[socket.socket, object]] = {}
        self.held: set[int] = set()  # children stopped because their caller is stopped
        self.started = self.last = time.monotonic()
        self.served = 0
        self.listener: socket.socket | None = None

    def state(self, stopping: bool) -> dict:
        """The answer to ``status`` and ``stop``."""
        return {"pid": os.getpid(), "socket": self.path, "package": _package(),
                "setting": setting(), "idle_timeout": self.idle,
                "uptime": time.monotonic() - self.started, "commands_served": self.served,
                "commands_running": len(self.children), "stopping": stopping}  # fmt: skip

    def _forget(self, pid: int) -> None:
        conn, caller = self.children.pop(pid)
        self.held.discard(pid)
        conn.close()
        if caller is not None and caller[0] == "fd":
            os.close(caller[1])
        self.last = time.monotonic()  # the idle time counts from the last command's end

    def reap(self) -> None:
        """Collect finished children; kill those whose caller has died."""
        for pid, (conn, caller) in list(self.children.items()):
            done, wait_status = os.waitpid(pid, os.WNOHANG)
            if not done:
                if _caller_gone(caller):
                    os.kill(pid, signal.SIGKILL)  # also a stopped child (Ctrl-Z, then kill -9)
                else:
                    self._follow(pid, caller)
                continue
            code = os.waitstatus_to_exitcode(wait_status)
            if code < 0:  # died of a signal: its caller dies of the same
                try:
                    conn.sendall(STATUS.pack(code))
                except OSError:
                    pass
            self.served += code == RAN or code < 0  # it ran (a declined child exits DECLINED)
            self._forget(pid)

    def _follow(self, pid: int, caller) -> None:
        """Stop the child ``pid`` while its caller is stopped; resume it when it runs again."""
        stopped = None if caller is None else _stopped(caller[2])
        if stopped and pid not in self.held:
            os.kill(pid, signal.SIGSTOP)
            self.held.add(pid)
        elif stopped is False and pid in self.held:
            os.kill(pid, signal.SIGCONT)
            self.held.discard(pid)

    def run(self, conn: socket.socket, message: dict) -> None:
        """Acknowledge, take the caller's descriptors, fork the child."""
        conn.sendall(ACK)
        data, fds, _, _ = socket.recv_fds(conn, len(FDS), 3)
        if data != FDS or len(fds) != 3:
            for fd in fds:
                os.close(fd)
            raise ValueError("no descriptors")
        caller = _caller(conn)
        try:
            pid = os.fork()
        except OSError:
            pid = -1
        if pid == 0:
            self.listener.close()
            self.lock.close()
            for other, handle in self.children.values():  # the other callers' connections
                other.close()
                if handle is not None and handle[0] == "fd":
                    os.close(handle[1])
            if caller is not None and caller[0] == "fd":
                os.close(caller[1])
            run_child(conn, message, fds)  # never returns
        for fd in fds:
            os.close(fd)
        if pid < 0:
            raise OSError("fork failed")
        self.children[pid] = (conn.dup(), caller)

    def handle(self, conn: socket.socket) -> bool:
        """Answer one connection; False when told to stop."""
        message = receive(conn, time.monotonic() + REQUEST_TIMEOUT)
        kind = message.get("kind")
        if kind == "run":
            self.run(conn, message)
        elif kind in ("status", "stop"):
            self.reap()  # the counts as of now
            send(conn, self.state(kind == "stop"))
        return kind != "stop"

    def loop(self) -> None:
        """Accept, fork and reap until idle or stopped."""
        running = True
        while running:
            self.reap()
            if not self.children and time.monotonic() - self.last > self.idle:
                break
            if not select.select([self.listener], [], [], TICK)[0]:
                continue
            conn, _ = self.listener.accept()
            with conn:
                self.last = time.monotonic()
                if not peer_is_us(conn):
                    continue
                try:
                    running = self.handle(conn)
                except Exception:  # noqa: BLE001 (a caller that went away or spoke nonsense)
                    continue


def _stop_older(path: str) -> None:
    """Stop the other workers of this package and setting (the files have changed since)."""
    for other in worker_sockets(os.path.dirname(path)):
        if other != path:
            state = request("status", other, 0.5)
            if state and state.get("package") == _package() and state.get("setting") == setting():
                request("stop", other, 0.5)


def serve(path: str, lock) -> int:
    """Warm up, listen on ``path`` and serve until idle (see :mod:`lipsl.cli._worker`).

    Exit status 1, without serving, when this process's key is not the socket's (it imported
    another lipsl or sees another setting than the call that started it); it then leaves
    ``path + ".refused"`` so that no call starts a worker for that key again.
    """
    worker = Worker(path, lock)
    warm_up()
    if os.path.basename(path) != f"worker-{key()}.sock":
        print(f"lipsl worker: this process's key is not the one of {path}", file=sys.stderr)
        with open(path + REFUSED, "w"):
            pass
        return 1
    _stop_older(path)
    if os.path.exists(path):
        os.unlink(path)  # a stale socket: the lock says no other worker owns it
    worker.listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    worker.listener.bind(path)
    os.chmod(path, 0o600)
    worker.listener.listen(64)
    inode = os.stat(path).st_ino
    try:
        worker.loop()
    finally:
        if os.path.exists(path) and os.stat(path).st_ino == inode:
            os.unlink(path)
        lock.close()
    return 0
