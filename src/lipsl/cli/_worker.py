"""A warm worker for the command line: every call after the first starts in well under 0.5 s.

Why
---
A fresh Python process pays numba's own start before lipsl does any work: importing numba,
setting up its compiler target (which imports ``scipy.linalg``) and loading the cached
kernels. On the reference machine that is about 0.65 s for a program with a single, trivial,
cached kernel (``python benchmarks/run.py`` prints this floor beside the CLI's times). A
worker process pays it once; each later command runs in a child forked from it.

How
---
* A ``lipsl`` call finds no worker: it runs in its own process, as always, then starts one in
  the background (detached: its own session, no terminal, standard streams on ``/dev/null``).
  ``LIPSL_WORKER=off`` turns this off; every call then runs in its own process.
* A later call connects to the worker's Unix socket and passes it its standard input, output
  and error (the file descriptors themselves, ``SCM_RIGHTS``), its arguments, working
  directory, environment and umask. The worker forks; the child takes over these, runs the
  command exactly as an own process would (:func:`lipsl.cli._app.main`) and sends back the
  exit status. SIGINT (Ctrl-C), SIGTERM and SIGHUP of the caller are passed on to the child.
* One worker per installation: the socket's name is a digest of the interpreter and its
  flags, of every file of the package (path, size, modification time), of the site-packages
  directories (their modification times: an install or upgrade changes them) and of the
  environment variables read at import or start-up (:data:`KEYED_ENV`). Editing lipsl or
  changing one of these makes the next call start a new worker; the old one is no longer
  reached and exits when idle.
* The socket is in a directory only the user may enter (``LIPSL_WORKER_DIR``, else
  ``$XDG_RUNTIME_DIR/lipsl``, else ``$TMPDIR/lipsl-<uid>``; mode 0700, owned by the user); a
  directory that is not so is not used. On Linux the worker also checks the caller's uid.
* The worker exits after ``LIPSL_WORKER_IDLE`` seconds without a call (default 600) or on
  ``lipsl worker stop``. ``lipsl explore`` and ``lipsl worker`` always run in their own process.
* Without Unix sockets that pass descriptors (Windows), every call runs in its own process.

This module imports only the standard library at its top: a call that hands its work over
never imports numpy or numba.
"""

from __future__ import annotations

import hashlib
import json
import os
import signal
import socket
import struct
import sys

__all__ = [
    "delegate",
    "idle_seconds",
    "launch",
    "mode",
    "request",
    "socket_path",
    "spawn",
    "take_lock",
]

#: Bumped when the messages between caller and worker change (part of the socket's name).
PROTOCOL = 1
#: Environment variables (prefixes) that modules read at import: part of the worker's key.
KEYED_ENV = ("NUMBA_", "PYTHON", "MPL", "OMP_", "OPENBLAS_", "MKL_", "LIPSL_", "LANG", "LC_")
#: Commands that never run in the worker (long-running, or managing the worker itself).
OWN_PROCESS = frozenset({"explore", "worker"})
#: Seconds a caller waits for the worker to take its command before running it itself.
HANDOVER_TIMEOUT = 10.0
#: Longest socket path [bytes] (the system limit is 104 on macOS, 108 on Linux).
MAX_SOCKET_PATH = 100
_OFF = frozenset({"off", "0", "no", "false"})
_ON = frozenset({"", "auto", "on", "1", "yes", "true"})
_HEADER = struct.Struct("!Q")  # length of the JSON request that follows
_PID = struct.Struct("!q")
_STATUS = struct.Struct("!i")


def mode() -> bool:
    """Whether calls may use a worker (``LIPSL_WORKER``: ``auto``, the default, or ``off``).

    Raises
    ------
    ValueError
        If ``LIPSL_WORKER`` holds anything else.
    """
    value = os.environ.get("LIPSL_WORKER", "auto")
    if value.strip().lower() in _OFF:
        return False
    if value.strip().lower() not in _ON:
        raise ValueError(f"LIPSL_WORKER must be 'auto' or 'off' (got {value!r})")
    return os.name == "posix" and hasattr(socket, "send_fds") and hasattr(os, "fork")


def idle_seconds() -> float:
    """Seconds a worker waits for a call before it exits (``LIPSL_WORKER_IDLE``, default 600).

    Raises
    ------
    ValueError
        If ``LIPSL_WORKER_IDLE`` is not a positive finite number.
    """
    text = os.environ.get("LIPSL_WORKER_IDLE", "600")
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not 0.0 < value < float("inf"):
        raise ValueError(f"LIPSL_WORKER_IDLE must be a positive number of seconds (got {text!r})")
    return value


def _private_dir() -> str | None:
    """The directory of the sockets, created 0700; None when it is not the user's alone."""
    base = os.environ.get("LIPSL_WORKER_DIR")
    if not base:
        runtime = os.environ.get("XDG_RUNTIME_DIR")
        tmp = os.environ.get("TMPDIR") or "/tmp"
        base = (
            os.path.join(runtime, "lipsl") if runtime else os.path.join(tmp, f"lipsl-{os.getuid()}")
        )
    try:
        os.makedirs(base, mode=0o700, exist_ok=True)
        st = os.lstat(base)
    except OSError:
        return None
    own = st.st_uid == os.getuid() and not st.st_mode & 0o077
    return base if own and os.path.isdir(base) and not os.path.islink(base) else None


def _key() -> str:
    """Digest of what a worker must share with its callers (see the module docstring)."""
    h = hashlib.sha256()
    package = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    flags = repr((sys.flags, sys.warnoptions, sorted(getattr(sys, "_xoptions", {}).items())))
    for part in (str(PROTOCOL), sys.executable, sys.version, flags, package):
        h.update(part.encode() + b"\0")
    for entry in sys.path:  # an install or upgrade of a dependency changes these directories
        if entry.endswith("-packages") and os.path.isdir(entry):
            h.update(f"{entry}:{os.stat(entry).st_mtime_ns}\0".encode())
    for name in sorted(k for k in os.environ if k.startswith(KEYED_ENV)):
        if not name.startswith("LIPSL_WORKER"):
            h.update(f"{name}={os.environ[name]}\0".encode())
    for root, dirs, files in os.walk(package):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for name in sorted(files):
            st = os.stat(os.path.join(root, name))
            h.update(
                f"{os.path.relpath(root, package)}/{name}:{st.st_size}:{st.st_mtime_ns}\0".encode()
            )
    return h.hexdigest()[:20]


def socket_path() -> str | None:
    """Path of this installation's worker socket.

    None when there is no private directory, or its path is too long for a Unix socket.
    """
    base = _private_dir()
    path = None if base is None else os.path.join(base, f"worker-{_key()}.sock")
    return path if path is not None and len(os.fsencode(path)) <= MAX_SOCKET_PATH else None


def _command(argv: list[str]) -> str | None:
    return next((a for a in argv[1:] if not a.startswith("-")), None)


def _connect(path: str, timeout: float | None) -> socket.socket | None:
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.settimeout(timeout)
    try:
        s.connect(path)
    except OSError:
        s.close()
        return None
    return s


def _recv_exact(conn: socket.socket, n: int) -> bytes:
    data = b""
    while len(data) < n:
        chunk = conn.recv(n - len(data))
        if not chunk:
            break
        data += chunk
    return data


def _send(conn: socket.socket, message: dict, fds: list[int]) -> None:
    body = json.dumps(message).encode()
    socket.send_fds(conn, [_HEADER.pack(len(body))], fds)
    conn.sendall(body)


def request(kind: str, path: str | None = None) -> dict | None:
    """Ask the worker for ``"status"`` or ``"stop"``; its answer, or None when none runs."""
    path = socket_path() if path is None else path
    conn = None if path is None else _connect(path, HANDOVER_TIMEOUT)
    if conn is None:
        return None
    with conn:
        try:
            _send(conn, {"kind": kind}, [])
            n = _HEADER.unpack(_recv_exact(conn, _HEADER.size))[0]
            return json.loads(_recv_exact(conn, n))
        except (OSError, ValueError, struct.error):
            return None


def delegate(argv: list[str]) -> int | None:
    """Run ``argv`` (``sys.argv``) in the worker; its exit status, or None to run it here.

    None when workers are off, the command is one of :data:`OWN_PROCESS`, no worker answers,
    or it does not take the command within :data:`HANDOVER_TIMEOUT` (it then never runs it).
    """
    if not mode():
        return None
    idle_seconds()  # a bad setting is reported before the command runs, not after
    if _command(argv) in OWN_PROCESS:
        return None
    path = socket_path()
    conn = None if path is None else _connect(path, HANDOVER_TIMEOUT)
    if conn is None:
        return None
    with conn:
        try:
            streams = [getattr(s, "encoding", None) or "utf-8" for s in (sys.stdin, sys.stdout)]
            message = {"kind": "run", "argv": list(argv), "cwd": os.getcwd(),
                       "env": dict(os.environ), "umask": _umask(), "encoding": streams}  # fmt: skip
            _send(conn, message, [0, 1, 2])
            pid = _PID.unpack(_recv_exact(conn, _PID.size))[0]
        except (OSError, struct.error):
            return None  # the child runs nothing until it has sent its pid
        conn.settimeout(None)
        return _wait(conn, pid)


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _wait(conn: socket.socket, pid: int) -> int:
    """Pass signals on to the child ``pid`` until its exit status arrives on ``conn``."""
    forwarded: list[int] = []

    def forward(signum, frame):
        forwarded.append(signum)
        try:
            os.kill(pid, signum)
        except ProcessLookupError:
            pass

    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, forward)
    data = _recv_exact(conn, _STATUS.size)
    if len(data) == _STATUS.size:
        return _STATUS.unpack(data)[0]
    if forwarded:
        return 128 + forwarded[-1]
    print("lipsl: error: the worker's process ended without an exit status", file=sys.stderr)
    return 1


def spawn(argv: list[str]) -> None:
    """Start a worker in the background for later calls (after ``argv`` ran in this process)."""
    if not mode() or _command(argv) in OWN_PROCESS:
        return
    path = socket_path()
    if path is None or os.path.exists(path) and request("status", path) is not None:
        return
    launch(path)


def launch(path: str, stderr: int | None = None):
    """Start ``python -m lipsl.cli._worker_process path`` detached; the :class:`subprocess.Popen`.

    Its own session, working directory ``/``, ``-P`` (no directory prepended to its import
    path) and this interpreter's flags; standard streams on ``/dev/null`` (``stderr``: else).
    """
    import subprocess  # the in-process path only: a hand-over never needs it

    flags = subprocess._args_from_interpreter_flags()  # as multiprocessing passes them on
    return subprocess.Popen(
        [sys.executable, *flags, "-P", "-m", "lipsl.cli._worker_process", path],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL if stderr is None else stderr,
        cwd="/",
        start_new_session=True,
        close_fds=True,
    )


def take_lock(path: str):
    """The open lock file of the socket ``path``, locked; None when another worker holds it."""
    import fcntl  # POSIX only, as the worker; never needed by a caller

    lock = open(path + ".lock", "w")  # noqa: SIM115 (held for the worker's lifetime)
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        lock.close()
        return None
    return lock
