"""The worker's side of :mod:`lipsl.cli._worker`: warm up once, then fork a child per command.

The parent loads the command line and lipsl, runs one sagittal and one 3D prediction (which
loads the compiled core from numba's disk cache), checks that it has its socket's key and
then only accepts connections, forks and reaps: it never runs a command itself, so that no
command's state (module globals, matplotlib figures, warning registries, random state)
reaches the next one. The children are :func:`lipsl.cli._child.run_child`.
"""

from __future__ import annotations

import glob
import json
import os
import select
import socket
import struct
import sys
import time

from ..predict import predict
from . import _app
from ._child import run_child
from ._worker import (
    HEADER,
    _package,
    idle_seconds,
    key,
    peer_is_us,
    receive_exact,
    request,
    send,
)

__all__ = ["serve", "warm_up"]

#: Seconds between two checks for finished children and for the idle time.
TICK = 1.0
#: Seconds a connection may take to send its request (a silent one must not stall others).
REQUEST_TIMEOUT = 2.0


def warm_up() -> None:
    """Load every command and the compiled kernels of the common calls (about 1 s, once)."""
    _app.build_parser()
    predict(0.4)
    predict(0.4, vy0=-0.1, swing_y0=-0.2)


def _receive(conn: socket.socket) -> tuple[dict, list[int]]:
    """The request on ``conn`` (as :func:`lipsl.cli._worker.send` sent it) and its descriptors.

    The descriptors are closed here when the request is bad (``ValueError``/``OSError``).
    """
    conn.settimeout(REQUEST_TIMEOUT)
    head, fds, _, _ = socket.recv_fds(conn, HEADER.size, 3)
    try:
        head += receive_exact(conn, HEADER.size - len(head))
        body = receive_exact(conn, HEADER.unpack(head)[0])
        message = json.loads(body)
        if not isinstance(message, dict):
            raise ValueError("not a JSON object")
    except BaseException:
        for fd in fds:
            os.close(fd)
        raise
    return message, fds


class Worker:
    """The serving loop's state: socket, lock, children, counters."""

    def __init__(self, path: str, lock) -> None:
        self.path, self.lock = path, lock
        self.idle = idle_seconds()
        self.children: set[int] = set()
        self.started = self.last = time.monotonic()
        self.served = 0
        self.listener: socket.socket | None = None

    def state(self, stopping: bool) -> dict:
        """The answer to ``status`` and ``stop``."""
        return {"pid": os.getpid(), "socket": self.path, "package": _package(),
                "idle_timeout": self.idle, "uptime": time.monotonic() - self.started,
                "commands_served": self.served, "commands_running": len(self.children),
                "stopping": stopping}  # fmt: skip

    def reap(self) -> None:
        """Collect finished children; the idle time counts from the last one's end."""
        for pid in list(self.children):
            done, _ = os.waitpid(pid, os.WNOHANG)
            if done:
                self.children.discard(pid)
                self.last = time.monotonic()

    def handle(self, conn: socket.socket) -> bool:
        """Answer one connection; False when told to stop."""
        message, fds = _receive(conn)
        kind = message.get("kind")
        if kind != "run":
            for fd in fds:
                os.close(fd)
            if kind in ("status", "stop"):
                send(conn, self.state(kind == "stop"))
            return kind != "stop"
        try:
            pid = os.fork()
        except OSError:
            pid = -1
        if pid == 0:
            self.listener.close()
            self.lock.close()
            run_child(conn, message, fds)  # never returns
        for fd in fds:
            os.close(fd)
        if pid > 0:
            self.children.add(pid)
            self.served += 1
        return True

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
                except (OSError, ValueError, struct.error):
                    continue  # a caller that went away or spoke nonsense; the worker goes on


def _stop_older(path: str) -> None:
    """Stop the other workers of this package (older keys: the source has changed since)."""
    for other in glob.glob(os.path.join(os.path.dirname(path), "worker-*.sock")):
        if other != path:
            state = request("status", other, 0.5)
            if state is not None and state.get("package") == _package():
                request("stop", other, 0.5)


def serve(path: str, lock) -> int:
    """Warm up, listen on ``path`` and serve until idle (see :mod:`lipsl.cli._worker`).

    Exit status 1, without serving, when this process's key is not the socket's (it imported
    another lipsl or sees another environment than the call that started it).
    """
    worker = Worker(path, lock)
    warm_up()
    if os.path.basename(path) != f"worker-{key()}.sock":
        print(f"lipsl worker: this process's key is not the one of {path}", file=sys.stderr)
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
