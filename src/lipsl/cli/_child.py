"""The forked child of the warm worker: become the caller's process, run its command.

See :mod:`lipsl.cli._handover` for the exchange. The child takes over the caller's
descriptors 0-2, working directory, environment, umask, niceness, CPU affinity, resource
limits, ignored signals and its streams' encodings, error handlers and buffering. Where it
cannot (a lower niceness or a higher limit than the worker's), it declines before it has sent
its pid, and the caller runs the command on its own. Once the caller has said ``go`` it runs
:func:`lipsl.cli._app.main` and sends the exit status; a thread watches the connection and
kills the child when the caller dies.
"""

from __future__ import annotations

import io
import os
import random
import resource
import signal
import socket
import sys
import threading
import traceback

import numpy as np

from . import _app
from ._handover import FORWARDED, JOB_CONTROL
from ._worker import GO, HANDOVER_TIMEOUT, PID, STATUS, receive_exact

__all__ = ["run_child"]

#: Exit status of a Python process whose standard output failed at its final flush.
FLUSH_FAILED = 120
#: The child's own exit status (seen by the worker only): it ran the command, or it did not.
RAN, DECLINED = 0, 3


def _signals(ignored: list[int]) -> None:
    """The dispositions of an own process, with the caller's ignored signals ignored."""
    for sig in (*FORWARDED, *JOB_CONTROL, signal.SIGCHLD):
        signal.signal(sig, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    for sig in ignored:
        signal.signal(sig, signal.SIG_IGN)


def _process(message: dict) -> None:
    """Niceness, CPU affinity and resource limits of the caller (``OSError`` if refused)."""
    if os.getpriority(os.PRIO_PROCESS, 0) != message["nice"]:
        os.setpriority(os.PRIO_PROCESS, 0, message["nice"])
    if message.get("affinity") is not None and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, message["affinity"])
    for name, limits in message["rlimits"].items():
        which = getattr(resource, name, None)
        if which is not None and resource.getrlimit(which) != tuple(limits):
            try:
                resource.setrlimit(which, tuple(limits))
            except ValueError as exc:  # e.g. a hard limit above the worker's
                raise OSError(str(exc)) from exc


def _streams(specs: list[dict]) -> None:
    """New ``sys.stdin/stdout/stderr`` on descriptors 0, 1, 2, configured as the caller's."""
    for fd, name, spec in zip((0, 1, 2), ("stdin", "stdout", "stderr"), specs, strict=True):
        raw = open(fd, "rb" if fd == 0 else "wb", buffering=0, closefd=False)
        if spec.get("raw"):  # python -u, PYTHONUNBUFFERED: no buffer under the text layer
            buffered = raw
        else:
            buffered = io.BufferedReader(raw) if fd == 0 else io.BufferedWriter(raw)
        stream = io.TextIOWrapper(buffered, encoding=spec["encoding"], errors=spec["errors"],
                                  newline="\n",
                                  line_buffering=spec["line_buffering"],
                                  write_through=spec["write_through"])  # fmt: skip
        setattr(sys, name, stream)
        setattr(sys, f"__{name}__", stream)


def _become(message: dict, fds: list[int]) -> None:
    """Take the caller's state over (any ``OSError``: decline)."""
    _signals(message["ignored"])
    if len(fds) != 3:
        raise OSError("three descriptors expected")
    for target, fd in enumerate(fds):
        os.dup2(fd, target)
        os.close(fd)
    os.chdir(message["cwd"])
    os.umask(message["umask"])
    os.environ.clear()
    os.environ.update(message["env"])
    _process(message)
    _streams(message["streams"])
    sys.argv = list(message["argv"])
    random.seed()
    np.random.seed()  # noqa: NPY002 (the legacy global state a fresh process would draw anew)


def _watch(conn: socket.socket) -> None:
    """Kill this child when the caller's end of ``conn`` closes (the caller died)."""

    def watch() -> None:
        try:
            conn.recv(1)
        except OSError:
            pass
        os.kill(os.getpid(), signal.SIGKILL)

    threading.Thread(target=watch, name="lipsl-caller-watch", daemon=True).start()


def _flush(status: int) -> int:
    """Flush as an interpreter does at exit: a failed stdout is reported; then status 120."""
    try:
        sys.stdout.flush()
    except OSError as exc:
        shown = f"<_io.TextIOWrapper name='<stdout>' mode='w' encoding='{sys.stdout.encoding}'>"
        print(f"Exception ignored in: {shown}", file=sys.stderr)
        print(f"{type(exc).__name__}: {exc}", file=sys.stderr)
        status = FLUSH_FAILED  # whatever the command returned, as CPython's exit does
    try:
        sys.stderr.flush()
    except OSError:
        status = FLUSH_FAILED
    return status


def _run(argv: list[str]) -> int:
    try:
        status = _app.main(argv[1:])
    except SystemExit as exc:  # argparse's --help and --version, and sys.exit in a command
        status = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        if isinstance(exc.code, str):
            print(exc.code, file=sys.stderr)
    except KeyboardInterrupt:
        print("lipsl: interrupted", file=sys.stderr)
        status = 130
    except BaseException:  # as an own process would: the traceback on stderr, status 1
        traceback.print_exc()
        status = 1
    return _flush(status)


def run_child(conn: socket.socket, message: dict, fds: list[int]) -> None:
    """In the forked child: decline, or run the caller's command and send its status."""
    ran = False
    try:
        try:
            _become(message, fds)
        except (OSError, KeyError, TypeError, ValueError):
            return  # declined: the caller sees the connection close and runs it on its own
        conn.settimeout(2 * HANDOVER_TIMEOUT)
        conn.sendall(PID.pack(os.getpid()))
        if receive_exact(conn, len(GO)) != GO:
            return
        conn.settimeout(None)
        _watch(conn)
        ran = True
        status = _run(list(message["argv"]))
        conn.sendall(STATUS.pack(status))
    except OSError:
        pass
    finally:
        os._exit(RAN if ran else DECLINED)  # the child never returns into the worker's loop
