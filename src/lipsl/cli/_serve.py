"""The worker's side of :mod:`lipsl.cli._worker`: warm up once, then fork a child per command.

The parent loads the command line and lipsl, runs one sagittal and one 3D prediction (which
loads the compiled core from numba's disk cache) and then only accepts connections, forks and
reaps: it never runs a command itself, so that no command's state (module globals, matplotlib
figures, warning registries, random state) reaches the next one. Each child takes over the
caller's descriptors, directory, environment and umask, reseeds the random generators, runs
:func:`lipsl.cli._app.main` and sends back the exit status.
"""

from __future__ import annotations

import io
import json
import os
import random
import select
import signal
import socket
import struct
import sys
import time
import traceback

import numpy as np

from ..predict import predict
from . import _app
from ._worker import _HEADER, _PID, _STATUS, _recv_exact, idle_seconds

__all__ = ["serve"]

#: Seconds between two checks for finished children and for the idle time.
TICK = 1.0


def warm_up() -> None:
    """Load every command and the compiled kernels of the common calls (about 1 s, once)."""
    _app.build_parser()
    predict(0.4)
    predict(0.4, vy0=-0.1, swing_y0=-0.2)


def _peer_is_us(conn: socket.socket) -> bool:
    """The caller runs as this user (Linux ``SO_PEERCRED``; elsewhere the 0700 directory)."""
    if not hasattr(socket, "SO_PEERCRED"):
        return True
    creds = conn.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, struct.calcsize("3i"))
    return struct.unpack("3i", creds)[1] == os.getuid()


def _receive(conn: socket.socket) -> tuple[dict, list[int]]:
    head, fds, _, _ = socket.recv_fds(conn, _HEADER.size, 3)
    head += _recv_exact(conn, _HEADER.size - len(head))
    body = _recv_exact(conn, _HEADER.unpack(head)[0])
    return json.loads(body), fds


def _streams(encodings: list[str]) -> None:
    """New ``sys.stdin/stdout/stderr`` on the caller's descriptors 0, 1, 2."""
    sys.stdin = io.TextIOWrapper(open(0, "rb", closefd=False), encoding=encodings[0])
    for fd, name in ((1, "stdout"), (2, "stderr")):
        raw = open(fd, "wb", buffering=0, closefd=False)
        errors = "backslashreplace" if fd == 2 else "strict"
        line = os.isatty(fd) or fd == 2
        stream = io.TextIOWrapper(io.BufferedWriter(raw), encoding=encodings[1], errors=errors,
                                  line_buffering=line, write_through=fd == 2)  # fmt: skip
        setattr(sys, name, stream)


def _run_child(conn: socket.socket, message: dict, fds: list[int]) -> int:
    """In the forked child: become the caller's process, run its command, return the status."""
    signal.signal(signal.SIGINT, signal.default_int_handler)
    for sig in (signal.SIGTERM, signal.SIGHUP, signal.SIGCHLD):
        signal.signal(sig, signal.SIG_DFL)
    for target, fd in enumerate(fds):
        os.dup2(fd, target)
        os.close(fd)
    os.chdir(message["cwd"])
    os.umask(message["umask"])
    os.environ.clear()
    os.environ.update(message["env"])
    _streams(message["encoding"])
    sys.argv = list(message["argv"])
    random.seed()
    np.random.seed()  # noqa: NPY002 (the legacy global state a fresh process would draw anew)
    conn.sendall(_PID.pack(os.getpid()))
    try:
        status = _app.main(sys.argv[1:])
    except SystemExit as exc:  # argparse's --help and --version, and sys.exit in a command
        status = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        if isinstance(exc.code, str):
            print(exc.code, file=sys.stderr)
    except BaseException:  # as an own process would: the traceback on stderr, status 1
        traceback.print_exc()
        status = 1
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (BrokenPipeError, OSError):
            pass
    return status


def _handle(conn: socket.socket, listener: socket.socket, lock, children: set[int]) -> dict:
    """Answer one connection; a ``run`` forks a child (its pid joins ``children``)."""
    message, fds = _receive(conn)
    if message.get("kind") != "run":
        return message
    pid = os.fork()
    if pid == 0:  # the child
        try:
            listener.close()
            lock.close()
            status = _run_child(conn, message, fds)
            conn.sendall(_STATUS.pack(status))
        finally:
            os._exit(0)  # the caller has the status; the child never returns into the loop
    children.add(pid)
    for fd in fds:
        os.close(fd)
    return message


def _reap(children: set[int]) -> None:
    for pid in list(children):
        done, _ = os.waitpid(pid, os.WNOHANG)
        if done:
            children.discard(pid)


def serve(path: str, lock) -> int:
    """Warm up, listen on ``path`` and serve until idle (see :mod:`lipsl.cli._worker`)."""
    idle = idle_seconds()
    warm_up()
    if os.path.exists(path):
        os.unlink(path)  # a stale socket: the lock says no other worker owns it
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind(path)
    os.chmod(path, 0o600)
    listener.listen(64)
    inode = os.stat(path).st_ino
    children: set[int] = set()
    started = last = time.monotonic()
    served = 0
    running = True
    while running:
        _reap(children)
        if not children and time.monotonic() - last > idle:
            break
        if not select.select([listener], [], [], TICK)[0]:
            continue
        conn, _ = listener.accept()
        with conn:
            last = time.monotonic()
            if not _peer_is_us(conn):
                continue
            try:
                kind = _handle(conn, listener, lock, children).get("kind")
            except (OSError, ValueError, struct.error):
                continue  # a caller that went away or spoke nonsense; the worker goes on
            served += kind == "run"
            if kind in ("status", "stop"):
                answer = {"pid": os.getpid(), "socket": path, "idle_timeout": idle,
                          "uptime": time.monotonic() - started, "commands_served": served,
                          "commands_running": len(children),
                          "stopping": kind == "stop"}  # fmt: skip
                body = json.dumps(answer).encode()
                conn.sendall(_HEADER.pack(len(body)) + body)
                running = kind != "stop"
    if os.path.exists(path) and os.stat(path).st_ino == inode:
        os.unlink(path)
    lock.close()
    return 0
