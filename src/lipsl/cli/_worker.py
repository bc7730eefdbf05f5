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
  the background (detached: its own session, no terminal, its error output in a log file
  beside the socket). ``LIPSL_WORKER=off`` turns this off; every call then runs on its own.
* A later call connects to the worker's Unix socket and passes it its standard input, output
  and error (the file descriptors themselves, ``SCM_RIGHTS``), its arguments, working
  directory, environment, umask, niceness, CPU affinity, resource limits, the signals it
  ignores and its streams' encodings and buffering (:mod:`lipsl.cli._handover`). The worker
  forks; the child takes all of these over, or declines, and the call then runs on its own
  (:mod:`lipsl.cli._child`). The call confirms before the child runs anything, so a command
  never runs twice. Signals to the caller (Ctrl-C, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1/2,
  Ctrl-Z and SIGCONT) reach the child; a child whose caller dies is killed.
* One worker per installation: the socket's name is a digest (:func:`key`) of the
  interpreter and its flags, of the import path, of every file of the package (path, size,
  modification time), of the site-packages directories (their modification times: an install
  or upgrade changes them) and of the environment variables read at import or start-up
  (:data:`KEYED_ENV`). The worker checks after its imports that it has the key of its socket.
  Editing lipsl makes the next call start a new worker, which stops the old ones of the same
  package.
* The socket is in a directory only the user may enter (``LIPSL_WORKER_DIR``, else
  ``$XDG_RUNTIME_DIR/lipsl``, else ``$TMPDIR/lipsl-<uid>``; mode 0700, owned by the user); a
  directory that is not so is not used. On Linux each side also checks the other's uid.
* The worker exits after ``LIPSL_WORKER_IDLE`` seconds without a call (default 600) or on
  ``lipsl worker stop``. ``lipsl explore`` and ``lipsl worker`` always run in their own process.
* Without Unix sockets that pass descriptors (Windows), every call runs in its own process.

This module and :mod:`lipsl.cli._handover` import only the standard library: a call that
hands its work over never imports numpy or numba.
"""

from __future__ import annotations

import glob
import hashlib
import json
import os
import resource
import socket
import struct
import sys
import time

__all__ = [
    "connect",
    "idle_seconds",
    "key",
    "launch",
    "mode",
    "peer_credentials",
    "peer_is_us",
    "private_dir",
    "receive_exact",
    "request",
    "send",
    "setting",
    "socket_path",
    "spawn",
    "take_lock",
    "worker_sockets",
]

#: Bumped when the messages between caller and worker change (part of the socket's name).
PROTOCOL = 2
#: Environment variables (prefixes) read at import or start-up: part of the worker's key.
KEYED_ENV = ("NUMBA_", "PYTHON", "MPL", "OMP_", "OPENBLAS_", "MKL_", "GOTO_", "BLIS_", "KMP_",
             "NPY_", "SCIPY_", "LLVMLITE_", "LIPSL_", "LANG", "LC_")  # fmt: skip
#: Commands that never run in the worker (long-running, or managing the worker itself).
OWN_PROCESS = frozenset({"explore", "worker"})
#: Seconds a caller waits for the worker to take its command before running it itself.
HANDOVER_TIMEOUT = 5.0
#: Longest socket path [bytes] (the system limit is 104 on macOS, 108 on Linux).
MAX_SOCKET_PATH = 100
#: Suffix of the file a worker leaves when it cannot have its socket's key (none is started
#: for that key again).
REFUSED = ".refused"
#: Largest request [bytes] a worker reads (the environment is most of it).
MAX_REQUEST = 64 << 20
HEADER = struct.Struct("!Q")  # length of the JSON message that follows
#: The hand-over's other messages (lipsl.cli._handover describes the exchange).
PID = struct.Struct("!q")
STATUS = struct.Struct("!i")  # >= 0: exit status; < 0: died of the signal -status
ACK = b"a"
FDS = b"f"
GO = b"g"
_OFF = frozenset({"off", "0", "no", "false"})
_ON = frozenset({"", "auto", "on", "1", "yes", "true"})


#: The resource limits a process has (``resource.RLIMIT_*``), by name.
LIMITS = tuple(n for n in sorted(dir(resource)) if n.startswith("RLIMIT_"))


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


def private_dir() -> str | None:
    """The directory of the sockets, created 0700; None when it is not the user's alone."""
    base = os.environ.get("LIPSL_WORKER_DIR")
    if not base:
        runtime = os.environ.get("XDG_RUNTIME_DIR")
        tmp = os.environ.get("TMPDIR") or "/tmp"
        mine = f"lipsl-{os.getuid()}"
        base = os.path.join(runtime, "lipsl") if runtime else os.path.join(tmp, mine)
    base = os.path.abspath(base)
    try:
        os.makedirs(base, mode=0o700, exist_ok=True)
        st = os.lstat(base)
    except OSError:
        return None
    own = st.st_uid == os.getuid() and not st.st_mode & 0o077
    return base if own and os.path.isdir(base) and not os.path.islink(base) else None


def _package() -> str:
    return os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def setting() -> str:
    """Digest of the interpreter, its flags, import path, environment and process limits.

    The part of :func:`key` that does not change when lipsl's files do: a new worker stops
    only the older workers of its package with the same setting.
    """
    h = hashlib.sha256()
    names = [k for k in dir(sys.flags) if not k.startswith(("_", "n_"))]
    skip = {"count", "index", "safe_path"}  # the worker runs with -P and sets its path itself
    flags = {k: getattr(sys.flags, k) for k in names if k not in skip}
    opts = (sorted(flags.items()), sys.warnoptions, sorted(getattr(sys, "_xoptions", {}).items()))
    limits = [resource.getrlimit(getattr(resource, n)) for n in LIMITS]
    cpus = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
    process = (os.getpriority(os.PRIO_PROCESS, 0), limits, cpus)
    for part in (str(PROTOCOL), sys.executable, sys.version, repr(opts), json.dumps(sys.path),
                 repr(process), _package()):  # fmt: skip
        h.update(part.encode() + b"\0")
    for name in sorted(k for k in os.environ if k.startswith(KEYED_ENV)):
        if not name.startswith("LIPSL_WORKER"):
            h.update(f"{name}={os.environ[name]}\0".encode())
    return h.hexdigest()[:20]


def key() -> str:
    """Digest of what a worker must share with its callers: :func:`setting` and the files.

    The files: every file of the package (path, size, modification time) and the
    site-packages directories (modification times: an install or upgrade changes them).
    """
    h = hashlib.sha256(setting().encode())
    for entry in sys.path:
        if entry.endswith("-packages") and os.path.isdir(entry):
            h.update(f"{entry}:{os.stat(entry).st_mtime_ns}\0".encode())
    package = _package()
    for root, dirs, files in os.walk(package):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for name in sorted(files):
            try:  # editors' lock files may dangle, temporary files vanish
                st = os.lstat(os.path.join(root, name))
            except OSError:
                continue
            entry = f"{os.path.relpath(root, package)}/{name}:{st.st_size}:{st.st_mtime_ns}"
            h.update(entry.encode() + b"\0")
    return h.hexdigest()[:20]


def socket_path() -> str | None:
    """Path of this installation's worker socket.

    None when there is no private directory, or its path is too long for a Unix socket.
    """
    base = private_dir()
    path = None if base is None else os.path.join(base, f"worker-{key()}.sock")
    return path if path is not None and len(os.fsencode(path)) <= MAX_SOCKET_PATH else None


def command_of(argv: list[str]) -> str | None:
    """The command an argument list (``sys.argv``) names: its first word after the program."""
    return next((a for a in argv[1:] if not a.startswith("-")), None)


def peer_credentials(conn: socket.socket) -> tuple[int, int] | None:
    """The pid and uid of the process at the other end (Linux ``SO_PEERCRED``; else None)."""
    if not hasattr(socket, "SO_PEERCRED"):
        return None
    creds = conn.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, struct.calcsize("3i"))
    pid, uid, _ = struct.unpack("3i", creds)
    return pid, uid


def peer_is_us(conn: socket.socket) -> bool:
    """The other end runs as this user (Linux ``SO_PEERCRED``; elsewhere the 0700 directory)."""
    creds = peer_credentials(conn)
    return creds is None or creds[1] == os.getuid()


def worker_sockets(directory: str) -> list[str]:
    """The worker sockets in ``directory`` (every installation's and setting's)."""
    return glob.glob(os.path.join(directory, "worker-*.sock"))


def connect(path: str, timeout: float) -> socket.socket | None:
    """A connection to the worker on ``path``, or None (no worker, or not this user's)."""
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.settimeout(timeout)
    try:
        s.connect(path)
        if peer_is_us(s):
            return s
    except OSError:
        pass
    s.close()
    return None


def receive_exact(conn: socket.socket, n: int, deadline: float | None = None) -> bytes:
    """``n`` bytes from ``conn``, or fewer if it closes first.

    ``deadline`` (``time.monotonic()`` [s]): ``TimeoutError`` when the bytes have not all
    arrived by then, however they trickle in.
    """
    data = b""
    while len(data) < n:
        if deadline is not None:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError("the request took too long")
            conn.settimeout(left)
        chunk = conn.recv(min(n - len(data), 1 << 20))
        if not chunk:
            break
        data += chunk
    return data


def send(conn: socket.socket, message: dict, fds: list[int] = ()) -> None:
    """Send ``message`` as length-prefixed JSON, with the descriptors ``fds`` attached."""
    body = json.dumps(message).encode()
    socket.send_fds(conn, [HEADER.pack(len(body))], list(fds))
    conn.sendall(body)


def receive(conn: socket.socket, deadline: float | None = None) -> dict:
    """The JSON object :func:`send` sent (``ValueError`` if it is not one).

    ``deadline``: as :func:`receive_exact`.
    """
    n = HEADER.unpack(receive_exact(conn, HEADER.size, deadline))[0]
    if n > MAX_REQUEST:
        raise ValueError("message too long")
    message = json.loads(receive_exact(conn, n, deadline))
    if not isinstance(message, dict):
        raise ValueError("not a JSON object")
    return message


def request(kind: str, path: str | None = None, timeout: float = HANDOVER_TIMEOUT) -> dict | None:
    """Ask the worker for ``"status"`` or ``"stop"``; its answer, or None when none answers."""
    path = socket_path() if path is None else path
    conn = None if path is None else connect(path, timeout)
    if conn is None:
        return None
    with conn:
        try:
            send(conn, {"kind": kind})
            return receive(conn)
        except (OSError, ValueError, struct.error):
            return None


def launch(path: str, stderr=None):
    """Start a worker for the socket ``path``, detached; the :class:`subprocess.Popen`.

    It runs in its own session in ``/`` with this interpreter, its flags and ``-P``, and this
    process's import path (so that it imports the same lipsl); standard input and output on
    ``/dev/null``, error output on ``stderr`` (default: the log file ``path + ".log"``).
    """
    import subprocess  # the in-process path only: a hand-over never needs it

    code = (
        "import json, sys; sys.path[:] = json.loads(sys.argv[2]); "
        "from lipsl.cli._worker_process import main; sys.exit(main(sys.argv[1]))"
    )
    flags = subprocess._args_from_interpreter_flags()  # as multiprocessing passes them on
    for name, value in getattr(sys, "_xoptions", {}).items():  # and the -X it leaves out
        option = name if value is True else f"{name}={value}"
        if option not in flags:
            flags += ["-X", option]
    log = open(path + ".log", "a") if stderr is None else None  # noqa: SIM115
    try:
        return subprocess.Popen(
            [sys.executable, *flags, "-P", "-c", code, path, json.dumps(sys.path)],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=log if stderr is None else stderr,
            cwd="/",
            start_new_session=True,
            close_fds=True,
        )
    finally:
        if log is not None:
            log.close()


def spawn(argv: list[str]) -> None:
    """Start a worker in the background for later calls (after ``argv`` ran in this process)."""
    if not mode() or command_of(argv) in OWN_PROCESS:
        return
    path = socket_path()
    if path is None or os.path.exists(path + REFUSED):
        return  # no directory, or a worker found it cannot have this key (see _serve.serve)
    if os.path.exists(path) and request("status", path, 1.0) is not None:
        return
    launch(path)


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
