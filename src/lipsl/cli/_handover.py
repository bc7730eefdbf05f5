"""The caller's side of a hand-over to the warm worker (see :mod:`lipsl.cli._worker`).

The exchange, on one connection to the worker's socket:

1. the caller sends its command and state; the worker acknowledges it;
2. the caller sends its descriptors 0, 1 and 2 (only now: a stalled worker never holds them);
3. the worker forks; the child takes the state over (or declines by closing) and sends its
   pid;
4. the caller answers ``go``; only then does the child run the command (a caller that gave
   up waiting never answers, so a command never runs twice);
5. the child sends the exit status; a child that dies of a signal, the worker sends its
   negative. Signals to the caller meanwhile go to the child; a caller that dies takes its
   child with it (the child watches the connection, the worker the caller's pid).

Standard library only: a hand-over never imports numpy or numba.
"""

from __future__ import annotations

import io
import os
import resource
import signal
import socket
import sys

from ._worker import (
    ACK,
    FDS,
    GO,
    HANDOVER_TIMEOUT,
    OWN_PROCESS,
    PID,
    STATUS,
    command_of,
    connect,
    idle_seconds,
    mode,
    receive_exact,
    send,
    socket_path,
)

__all__ = ["delegate"]

#: Signals passed on to the child (each one the caller does not ignore).
FORWARDED = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT, signal.SIGUSR1,
             signal.SIGUSR2)  # fmt: skip
#: Job control: Ctrl-Z stops the child, then the caller; SIGCONT resumes the child too.
JOB_CONTROL = (signal.SIGTSTP, signal.SIGCONT)


class _Abort(Exception):
    """A signal that ends an own process arrived before the child ran: give up the hand-over."""


class _Relay:
    """The caller's signal handlers: held until the child's pid is known, then passed on."""

    def __init__(self) -> None:
        self.pid: int | None = None
        self.waiting = False  # in the hand-over's wait: a held ending signal aborts it
        self.pending: list[int] = []
        self.forwarded: list[int] = []
        self.ignored: list[int] = []
        self.saved: dict[int, object] = {}
        for sig in (*FORWARDED, *JOB_CONTROL):
            handler = signal.getsignal(sig)
            if handler == signal.SIG_IGN:
                self.ignored.append(int(sig))
                continue
            self.saved[sig] = handler
            signal.signal(sig, self._on_signal)

    def _on_signal(self, signum: int, frame) -> None:
        if self.pid is not None:
            self._pass(signum)
            return
        self.pending.append(signum)
        if self.waiting and signum not in JOB_CONTROL:
            raise _Abort(signum)  # out of the wait for the worker, at once

    def _kill(self, signum: int) -> None:
        try:
            os.kill(self.pid, signum)
        except ProcessLookupError:
            pass

    def _pass(self, signum: int) -> None:
        if signum == signal.SIGTSTP:  # stop the child, then this process; resumed: both
            self._kill(signal.SIGSTOP)
            signal.signal(signal.SIGTSTP, signal.SIG_DFL)
            os.kill(os.getpid(), signal.SIGTSTP)
            signal.signal(signal.SIGTSTP, self._on_signal)
            self._kill(signal.SIGCONT)
            return
        if signum != signal.SIGCONT:
            self.forwarded.append(signum)
        self._kill(signum)

    def ending(self) -> int | None:
        """The first signal held before the child ran that ends an own process, if any."""
        return next((s for s in self.pending if s not in JOB_CONTROL), None)

    def start(self, pid: int) -> None:
        """The child runs: pass it the held signals and every later one."""
        self.pid = pid
        for signum in self.pending:
            self._pass(signum)

    def restore(self) -> None:
        """The caller's own handlers again."""
        for sig, handler in self.saved.items():
            signal.signal(sig, handler)


def _state(argv: list[str], relay: _Relay) -> dict:
    """What the child takes over: command, directory, environment, process attributes."""
    streams = [
        {"encoding": getattr(s, "encoding", None) or "utf-8",
         "errors": getattr(s, "errors", None) or "strict",
         "line_buffering": bool(getattr(s, "line_buffering", False)),
         "write_through": bool(getattr(s, "write_through", False)),
         "raw": isinstance(getattr(s, "buffer", None), io.FileIO)}
        for s in (sys.stdin, sys.stdout, sys.stderr)
    ]  # fmt: skip
    mask = os.umask(0o022)
    os.umask(mask)
    names = [n for n in dir(resource) if n.startswith("RLIMIT_")]
    limits = {n: resource.getrlimit(getattr(resource, n)) for n in names}
    affinity = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
    return {"kind": "run", "argv": list(argv), "cwd": os.getcwd(), "env": dict(os.environ),
            "umask": mask, "streams": streams, "ignored": relay.ignored, "rlimits": limits,
            "nice": os.getpriority(os.PRIO_PROCESS, 0), "affinity": affinity}  # fmt: skip


def _hand_over(path: str, argv: list[str], relay: _Relay):
    """The exit status, ``("signal", s)`` when the child died of ``s``, or None (not taken)."""
    try:
        relay.waiting = True
        conn = connect(path, HANDOVER_TIMEOUT)
        if conn is None:
            return None
        with conn:
            send(conn, _state(argv, relay))
            if receive_exact(conn, len(ACK)) != ACK:
                return None
            socket.send_fds(conn, [FDS], [0, 1, 2])
            data = receive_exact(conn, PID.size)
            if len(data) < PID.size:
                return None  # declined: the child never runs
            conn.sendall(GO)
            conn.settimeout(None)
            relay.start(PID.unpack(data)[0])
            try:
                data = receive_exact(conn, STATUS.size)
            except OSError:
                data = b""
    except (OSError, ValueError, _Abort):  # TimeoutError is an OSError
        return None  # not handed over (delegate ends this process if a signal said so)
    finally:
        relay.waiting = False
    if len(data) == STATUS.size:
        status = STATUS.unpack(data)[0]
        return ("signal", -status) if status < 0 else status
    if relay.forwarded:
        return ("signal", relay.forwarded[-1])
    print("lipsl: error: the worker's process for this command ended without an exit status",
          file=sys.stderr)  # fmt: skip
    return 1


def _end_by(signum: int) -> int:
    """End this process as the signal ``signum`` ends an own process (else 128 + signum)."""
    if signum == signal.SIGINT and signal.getsignal(signum) == signal.default_int_handler:
        print("lipsl: interrupted", file=sys.stderr)  # as lipsl.cli._app.main on Ctrl-C
        return 130
    if signum not in (signal.SIGKILL, signal.SIGSTOP):  # these two have no handler to reset
        signal.signal(signum, signal.SIG_DFL)
    os.kill(os.getpid(), signum)
    return 128 + signum


def delegate(argv: list[str]) -> int | None:
    """Run ``argv`` (``sys.argv``) in the worker; its exit status, or None to run it here.

    None when workers are off, the command is one of :data:`OWN_PROCESS`, a standard stream is
    closed, no worker answers within :data:`HANDOVER_TIMEOUT` or its child declines (the
    command has then not run).

    Raises
    ------
    ValueError
        If ``LIPSL_WORKER`` or ``LIPSL_WORKER_IDLE`` is bad (before anything runs).
    """
    if not mode():
        return None
    idle_seconds()
    if command_of(argv) in OWN_PROCESS:
        return None
    try:
        for fd in (0, 1, 2):  # a closed one would be taken by the socket: run on its own
            os.fstat(fd)
    except OSError:
        return None
    path = socket_path()
    if path is None:
        return None
    relay = _Relay()
    try:
        status = _hand_over(path, argv, relay)
    except _Abort:  # a signal in the few instructions around the hand-over's own handler
        status = None
    finally:
        relay.restore()
    if isinstance(status, tuple):
        return _end_by(status[1])
    if status is None and relay.ending() is not None:
        return _end_by(relay.ending())
    if status is None and signal.SIGTSTP in relay.pending:
        os.kill(os.getpid(), signal.SIGTSTP)  # Ctrl-Z during a hand-over that did not happen
    return status
