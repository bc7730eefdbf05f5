"""``lipsl worker``: start, stop or show the warm worker that later calls hand their work to.

See :mod:`lipsl.cli._worker` for what the worker is and why (numba's own start costs about
0.65 s a process). A call of ``lipsl`` starts one by itself when none runs; this command
starts one at once (and waits until it answers), stops it, or shows its state.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

from . import _worker

NAME = "worker"
HELP = (
    "start, stop or show the background worker that makes every call after the first start "
    "fast (LIPSL_WORKER=off runs each call in its own process)"
)

#: Seconds ``lipsl worker start`` waits for the new worker to answer.
START_TIMEOUT = 60.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare the options of ``lipsl worker``."""
    parser.add_argument(
        "action",
        nargs="?",
        choices=("status", "start", "stop"),
        default="status",
        help="status (default): whether a worker runs for this installation, its pid, uptime "
        "[s] and idle timeout [s]; start: start one now and wait until it answers; stop: stop it",
    )
    parser.add_argument("--json", action="store_true", help="print the state as JSON")
    parser.add_argument(
        "--all",
        action="store_true",
        help="stop: every worker of this user's socket directory (other installations too)",
    )


def _print(state: dict | None, args: argparse.Namespace, path: str | None) -> None:
    if args.json:
        print(json.dumps({"running": state is not None, "socket": path, **(state or {})}))
    elif state is None:
        print(f"lipsl worker: none running (socket {path})")
    else:
        print(
            f"lipsl worker: pid {state['pid']}, up {state['uptime']:.0f} s, "
            f"{state['commands_served']} commands served, exits after "
            f"{state['idle_timeout']:g} s idle (socket {state['socket']})"
        )


def _start(path: str) -> dict:
    state = _worker.request("status", path)
    if state is not None:
        return state
    worker = _worker.launch(path)  # its error output goes to the log beside the socket
    deadline = time.monotonic() + START_TIMEOUT
    while time.monotonic() < deadline:
        state = _worker.request("status", path, 1.0)
        if state is not None:
            return state
        if worker.poll() not in (None, 0):  # 0: another worker held the lock; it answers soon
            with open(path + ".log", errors="replace") as f:
                lines = f.read().strip().splitlines()
            last = lines[-1] if lines else f"exit status {worker.returncode}"
            raise RuntimeError(f"the worker failed to start: {last} (log {path}.log)")
        time.sleep(0.05)
    raise RuntimeError(f"the worker did not answer within {START_TIMEOUT:g} s")


def _stop(path: str, every: bool) -> None:
    paths = _worker.worker_sockets(os.path.dirname(path)) if every else [path]
    stopped = sum(_worker.request("stop", p, 1.0) is not None for p in paths)
    if not every:
        print("lipsl worker: stopped" if stopped else "lipsl worker: none running")
    else:
        print(f"lipsl worker: {stopped} stopped")


def run(args: argparse.Namespace) -> int:
    """Do the action; exit status 0, or 1 when workers are off or a worker fails to start."""
    if args.all and args.action != "stop":
        raise ValueError("--all goes with stop only")
    if not _worker.mode():
        print("lipsl worker: off (LIPSL_WORKER=off, or no Unix sockets here)", file=sys.stderr)
        return 1
    path = _worker.socket_path()
    if path is None:
        print("lipsl worker: no private directory with a path short enough for its socket "
              "(see LIPSL_WORKER_DIR)",
              file=sys.stderr)  # fmt: skip
        return 1
    _worker.idle_seconds()
    if args.action == "stop":
        _stop(path, args.all)
        return 0
    try:
        state = _start(path) if args.action == "start" else _worker.request("status", path)
    except RuntimeError as exc:
        print(f"lipsl worker: {exc}", file=sys.stderr)
        return 1
    _print(state, args, path)
    return 0
