"""The warm worker of the command line (``lipsl.cli._worker``, ``_serve``, ``lipsl worker``).

Each test runs ``lipsl`` as a process, in a socket directory of its own, and stops every
worker it started. The reference is always the same command run with ``LIPSL_WORKER=off``
(its own process): a handed-over call must print the same bytes on stdout and stderr, write
the same files and end with the same exit status.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from lipsl.cli import _worker

pytestmark = pytest.mark.skipif(
    os.name != "posix" or not hasattr(socket, "send_fds"),
    reason="the worker needs Unix sockets that pass file descriptors",
)

SCRIPT = Path(sys.executable).with_name("lipsl")
LIPSL = [str(SCRIPT)] if SCRIPT.exists() else [sys.executable, "-m", "lipsl.cli"]
REAL = Path(__file__).resolve().parents[2] / "shared" / "data" / "real_trials"


@pytest.fixture
def env():
    """Environment of a ``lipsl`` process with workers on, in a fresh private directory."""
    base = tempfile.mkdtemp(prefix="lw", dir="/tmp")  # short: a socket path has 100 bytes
    out = {**os.environ, "LIPSL_WORKER": "auto", "LIPSL_WORKER_DIR": os.path.join(base, "w")}
    out["LIPSL_WORKER_IDLE"] = "120"
    yield out
    _stop_every_worker(Path(base) / "w")
    shutil.rmtree(base, ignore_errors=True)


def _stop_every_worker(directory: Path, timeout: float = 60.0) -> None:
    """Stop the workers of ``directory``, also those still warming up (holding a lock)."""
    import fcntl

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for sock in directory.glob("*.sock"):
            _worker.request("stop", str(sock), 1.0)
        busy = False
        for lock in directory.glob("*.lock"):
            with open(lock, "w") as f:
                try:
                    fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
                except BlockingIOError:
                    busy = True  # a worker runs or warms up: its socket comes, then stop it
        if not busy:
            return
        time.sleep(0.2)


def lipsl(args, env, cwd=None, **kw) -> subprocess.CompletedProcess:
    """Run ``lipsl args`` as a process; its output as bytes."""
    return subprocess.run([*LIPSL, *args], env=env, cwd=cwd, capture_output=True, **kw)


def status(env) -> dict:
    """``lipsl worker status --json`` in ``env``."""
    out = lipsl(["worker", "status", "--json"], env)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def started(env) -> dict:
    """Start a worker with ``lipsl worker start`` and return its state."""
    out = lipsl(["worker", "start", "--json"], env, timeout=120)
    assert out.returncode == 0, out.stderr
    state = json.loads(out.stdout)
    assert state["running"] and state["commands_served"] == 0
    return state


COMMANDS = [
    ["predict", "--v0", "0.4"],
    ["predict", "--v0", "0.5", "--vy0", "-0.2", "--swing-y0", "-0.2", "--json"],
    ["predict", "--v0", "1.0", "--max-step-length", "0.45", "--max-steps", "2", "--json"],
    ["predict", "--v0", "0.4", "--cop-front", "0.1", "--cop-back", "0.05"],
    ["predict", "--v0", "abc"],  # argparse error: exit 2
    ["predict", "--v0", "0.4", "--pelvis-height", "-1"],  # library ValueError: exit 2
    ["predict", "--help"],
    ["--version"],
    [],
    ["sweep", "--num", "5", "--json"],
    ["compare", "--v0", "0.5"],
]


def test_a_handed_over_call_prints_what_its_own_process_prints(env, tmp_path):
    """Same stdout and stderr bytes, same exit status, every command through the worker."""
    started(env)
    own = {**env, "LIPSL_WORKER": "off"}
    for args in COMMANDS:
        via, alone = lipsl(args, env, cwd=tmp_path), lipsl(args, own, cwd=tmp_path)
        assert (via.returncode, via.stdout, via.stderr) == (
            alone.returncode,
            alone.stdout,
            alone.stderr,
        ), args
    assert status(env)["commands_served"] == len(COMMANDS)  # none fell back to its own process


def test_files_go_to_the_callers_directory(env, tmp_path):
    """Relative output paths are the caller's (its working directory and umask)."""
    started(env)
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    args = ["simulate", "--v0", "0.4", "--json", "--plot", "sim.png"]
    via = lipsl(args, env, cwd=tmp_path / "a")
    alone = lipsl(args, {**env, "LIPSL_WORKER": "off"}, cwd=tmp_path / "b")
    assert via.returncode == alone.returncode == 0, via.stderr
    assert via.stdout == alone.stdout
    assert (tmp_path / "a" / "sim.png").stat().st_size > 0
    mode = (tmp_path / "a" / "sim.png").stat().st_mode & 0o777
    assert mode == (tmp_path / "b" / "sim.png").stat().st_mode & 0o777
    assert status(env)["commands_served"] == 1


@pytest.mark.skipif(not REAL.is_dir(), reason="../shared/data/real_trials is absent")
def test_a_real_trial_through_the_worker(env, tmp_path):
    """``lipsl extract`` of a real C3D file (another lab's) gives the same answer."""
    pytest.importorskip("ezc3d")
    args = ["extract", str(REAL / "Eb015pi.c3d"), "--all-steps", "--json",
            "--pelvis-markers", "PV1,PV2,PV3", "--left-foot-markers", "LFT3,LFT1",
            "--right-foot-markers", "RFT3,RFT1"]  # fmt: skip
    started(env)
    via, alone = lipsl(args, env), lipsl(args, {**env, "LIPSL_WORKER": "off"})
    assert via.returncode == alone.returncode == 0, via.stderr
    assert via.stdout == alone.stdout and via.stderr == alone.stderr
    assert len(json.loads(via.stdout)["steps"]) >= 1


def test_the_first_call_starts_a_worker_for_the_next(env):
    """No worker: the call runs on its own and leaves one behind; the next call uses it."""
    assert not status(env)["running"]
    first = lipsl(["predict", "--v0", "0.4", "--json"], env)
    assert first.returncode == 0
    deadline = time.monotonic() + 60
    while not status(env)["running"] and time.monotonic() < deadline:
        time.sleep(0.2)
    second = lipsl(["predict", "--v0", "0.4", "--json"], env)
    assert second.stdout == first.stdout
    assert status(env)["commands_served"] == 1


def test_ctrl_c_reaches_the_command(env):
    """SIGINT to the caller interrupts the command in the worker: status 130, one line."""
    started(env)
    args = ["sweep", "--num", "4000", "--v0-min", "0.8", "--v0-max", "1.0",
            "--max-step-length", "0.45", "--max-steps", "2", "--max-torque", "40"]  # fmt: skip
    proc = subprocess.Popen(
        [*LIPSL, *args], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    deadline = time.monotonic() + 30
    while status(env)["commands_running"] == 0 and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert err.decode().strip().splitlines()[-1] == "lipsl: interrupted"
    deadline = time.monotonic() + 10
    while status(env)["commands_running"] and time.monotonic() < deadline:
        time.sleep(0.1)
    assert status(env)["commands_running"] == 0  # the child has ended, not left running


def test_calls_at_the_same_time(env):
    """Several calls at once each get their own child and their own answer."""
    started(env)
    procs = [
        subprocess.Popen(
            [*LIPSL, "predict", "--v0", str(v), "--json"],
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
        )  # fmt: skip
        for v in (0.3, 0.4, 0.5, 0.6)
    ]
    answers = [json.loads(p.communicate(timeout=60)[0]) for p in procs]
    assert [a["inputs"]["v0"] for a in answers] == [0.3, 0.4, 0.5, 0.6]
    assert status(env)["commands_served"] == 4


def test_another_environment_gets_another_worker(env):
    """A variable read at import (here a ``LIPSL_`` one) changes the worker's key."""
    started(env)
    other = {**env, "LIPSL_TEST_KEY": "1"}
    assert not status(other)["running"]
    assert lipsl(["predict", "--v0", "0.4"], other).returncode == 0
    assert status(env)["commands_served"] == 0


def test_idle_worker_exits_and_removes_its_socket(env):
    """After ``LIPSL_WORKER_IDLE`` seconds without a call the worker is gone."""
    env["LIPSL_WORKER_IDLE"] = "1"
    state = started(env)
    deadline = time.monotonic() + 30
    while os.path.exists(state["socket"]) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not os.path.exists(state["socket"])
    assert not status(env)["running"]


def test_stop(env):
    """``lipsl worker stop`` ends it; the next call runs in its own process."""
    state = started(env)
    out = lipsl(["worker", "stop"], env)
    assert out.stdout.decode().strip() == "lipsl worker: stopped"
    deadline = time.monotonic() + 10
    while os.path.exists(state["socket"]) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not status(env)["running"]
    assert lipsl(["worker", "stop"], env).stdout.decode().strip() == "lipsl worker: none running"


def test_a_second_worker_for_one_socket_exits_at_once(env):
    """The socket's lock: while one worker holds it, another exits 0 without loading lipsl."""
    state = started(env)
    t = time.perf_counter()
    out = subprocess.run(
        [sys.executable, "-m", "lipsl.cli._worker_process", state["socket"]],
        env=env, capture_output=True, timeout=60,
    )  # fmt: skip
    assert out.returncode == 0 and out.stderr == b""
    assert time.perf_counter() - t < 5.0  # it did not warm up (the warm-up loads numba)
    assert status(env)["pid"] == state["pid"]


def test_a_directory_others_may_enter_is_not_used(env, tmp_path):
    """A socket directory with group or world access: no worker; calls still answer."""
    shared = tmp_path / "open"
    shared.mkdir(mode=0o755)
    shared.chmod(0o755)
    env["LIPSL_WORKER_DIR"] = str(shared)
    out = lipsl(["worker", "start"], env)
    assert out.returncode == 1
    assert out.stderr.decode().strip().startswith("lipsl worker: no private directory")
    assert lipsl(["predict", "--v0", "0.4"], env).returncode == 0
    assert list(shared.iterdir()) == []


@pytest.mark.parametrize(
    ("name", "value"),
    [("LIPSL_WORKER", "maybe"), ("LIPSL_WORKER_IDLE", "-1"), ("LIPSL_WORKER_IDLE", "soon")],
)
def test_bad_settings_are_one_line(env, name, value):
    """A bad ``LIPSL_WORKER``/``LIPSL_WORKER_IDLE``: exit status 2, one line naming it."""
    env[name] = value
    out = lipsl(["predict", "--v0", "0.4"], env)
    assert out.returncode == 2
    lines = out.stderr.decode().strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"lipsl: error: {name} must be")
    assert out.stdout == b""


def test_off_runs_every_call_on_its_own(env):
    """``LIPSL_WORKER=off``: no worker is started and ``lipsl worker`` says so."""
    env["LIPSL_WORKER"] = "off"
    assert lipsl(["predict", "--v0", "0.4"], env).returncode == 0
    assert not Path(env["LIPSL_WORKER_DIR"]).exists() or not list(
        Path(env["LIPSL_WORKER_DIR"]).glob("*.sock")
    )
    out = lipsl(["worker", "status"], env)
    assert out.returncode == 1 and b"off" in out.stderr


def test_main_with_arguments_runs_here(env, monkeypatch, capsys):
    """``lipsl.cli.main([...])`` (the API) never hands over nor starts a worker."""
    from lipsl.cli import main

    for name in ("LIPSL_WORKER", "LIPSL_WORKER_DIR"):
        monkeypatch.setenv(name, env[name])
    assert main(["predict", "--v0", "0.4", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["inputs"]["v0"] == 0.4
    assert not Path(env["LIPSL_WORKER_DIR"]).exists() or not list(
        Path(env["LIPSL_WORKER_DIR"]).glob("*.sock")
    )


def test_the_warm_up_leaves_no_threads_behind():
    """The worker forks after its warm-up: it must not have started a thread (fork safety)."""
    code = (
        "import threading\n"
        "from lipsl.cli import _serve\n"
        "_serve.warm_up()\n"
        "from numba.np.ufunc import parallel\n"
        "print(threading.active_count(), bool(parallel._is_initialized))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["1", "False"]


#: Torque-limited two-step plans, about 15 ms a case here: far longer than any test waits for
#: (every test that runs it ends it early), whatever the machine's speed.
LONG_SWEEP = ["sweep", "--num", "4000", "--v0-min", "0.8", "--v0-max", "1.0",
              "--max-step-length", "0.45", "--max-steps", "2", "--max-torque", "40"]  # fmt: skip


def _running(env, want: int, timeout: float = 30.0) -> bool:
    deadline = time.monotonic() + timeout
    while status(env)["commands_running"] != want and time.monotonic() < deadline:
        time.sleep(0.1)
    return status(env)["commands_running"] == want


def test_a_closed_standard_stream_runs_on_its_own(env):
    """``<&-``: the socket would take descriptor 0, so the call does not hand over."""
    started(env)
    out = subprocess.run([*LIPSL, "predict", "--v0", "0.4", "--json"], env=env,
                         stdout=subprocess.PIPE, preexec_fn=lambda: os.close(0))  # fmt: skip
    assert out.returncode == 0
    assert json.loads(out.stdout)["inputs"]["v0"] == 0.4
    assert status(env)["commands_served"] == 0


def test_a_killed_caller_takes_its_command_with_it(env):
    """SIGKILL to the caller: the child sees the connection close and ends too."""
    started(env)
    proc = subprocess.Popen([*LIPSL, *LONG_SWEEP], env=env, stdout=subprocess.PIPE)
    assert _running(env, 1)
    proc.kill()
    proc.wait(timeout=10)
    assert _running(env, 0, 10.0)


def test_sigterm_ends_the_caller_as_it_ends_an_own_process(env):
    """SIGTERM: the child dies of it and the caller then dies of the same signal."""
    started(env)
    proc = subprocess.Popen([*LIPSL, *LONG_SWEEP], env=env, stdout=subprocess.DEVNULL)
    assert _running(env, 1)
    proc.terminate()
    assert proc.wait(timeout=30) == -signal.SIGTERM
    assert _running(env, 0, 10.0)


def test_an_ignored_signal_stays_ignored(env):
    """A caller started with SIGHUP ignored (``nohup``): the command runs to its end."""
    started(env)
    # Long enough (about 400 x 15 ms here) that it is still running when the status is read.
    args = ["sweep", "--num", "400", "--v0-min", "0.8", "--v0-max", "1.0", "--max-step-length",
            "0.45", "--max-steps", "2", "--max-torque", "40"]  # fmt: skip

    def ignore_hup():
        signal.signal(signal.SIGHUP, signal.SIG_IGN)

    proc = subprocess.Popen([*LIPSL, *args], env=env, stdout=subprocess.PIPE, preexec_fn=ignore_hup)
    assert _running(env, 1)
    proc.send_signal(signal.SIGHUP)
    out, _ = proc.communicate(timeout=120)
    assert proc.returncode == 0
    assert len(out.decode().strip().splitlines()) == 401  # the header and every case


def test_a_failed_write_is_reported_as_by_an_own_process(env):
    """Standard output on a full device: the same exit status and last line of stderr."""
    started(env)
    with open("/dev/full", "w") as full:
        via = subprocess.run([*LIPSL, "predict", "--v0", "0.4"], env=env, stdout=full,
                             stderr=subprocess.PIPE)  # fmt: skip
        own = {**env, "LIPSL_WORKER": "off"}
        alone = subprocess.run([*LIPSL, "predict", "--v0", "0.4"], env=own, stdout=full,
                               stderr=subprocess.PIPE)  # fmt: skip
    assert via.returncode == alone.returncode != 0
    assert via.stderr.splitlines()[-1] == alone.stderr.splitlines()[-1]


def test_a_silent_connection_does_not_stall_the_others(env):
    """A connection that sends nothing is dropped after a moment; calls go on being served."""
    state = started(env)
    idle = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    idle.connect(state["socket"])
    try:
        t = time.perf_counter()
        assert lipsl(["predict", "--v0", "0.4"], env).returncode == 0
        assert time.perf_counter() - t < 4.5  # below the caller's own 5 s hand-over timeout
    finally:
        idle.close()
    assert status(env)["commands_served"] == 1


def test_bad_requests_leave_the_worker_serving_without_leaks(env):
    """Not JSON, not an object, a short body with descriptors: refused, descriptors closed."""
    state = started(env)
    fds = len(os.listdir(f"/proc/{state['pid']}/fd")) if os.path.isdir("/proc") else None
    read, write = os.pipe()
    for body, claimed in ((b"[1, 2]", 6), (b"nonsense", 8), (b"{", 1000)):
        with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
            s.connect(state["socket"])
            socket.send_fds(s, [_worker.HEADER.pack(claimed)], [0, write, 2])
            s.sendall(body)
            s.shutdown(socket.SHUT_WR)
            s.recv(1)
    os.close(write)
    assert os.read(read, 1) == b""  # the worker kept no copy of the pipe's write end
    os.close(read)
    assert status(env)["pid"] == state["pid"]
    if fds is not None:
        assert len(os.listdir(f"/proc/{state['pid']}/fd")) == fds
    assert lipsl(["predict", "--v0", "0.4"], env).returncode == 0


def test_a_worker_without_its_sockets_key_does_not_serve(env):
    """A worker that imported another lipsl (another key than its socket's) exits, logged."""
    base = Path(env["LIPSL_WORKER_DIR"])
    base.mkdir(mode=0o700, parents=True, exist_ok=True)
    wrong = str(base / "worker-00000000000000000000.sock")
    code = "import sys; from lipsl.cli._worker_process import main; sys.exit(main(sys.argv[1]))"
    out = subprocess.run([sys.executable, "-c", code, wrong], env=env, capture_output=True,
                         timeout=120)  # fmt: skip
    assert out.returncode == 1
    assert "key is not the one of" in out.stderr.decode()
    assert not os.path.exists(wrong)


def test_workers_of_two_environments_live_side_by_side(env):
    """Another setting (here an environment variable) gets its own worker; the first stays
    (a new worker stops only the older ones of its package *and* setting, i.e. older code)."""
    first = started(env)
    other = {**env, "LIPSL_TEST_KEY": "1"}
    second = started(other)
    assert second["pid"] != first["pid"] and second["setting"] != first["setting"]
    assert status(env)["pid"] == first["pid"]
    assert lipsl(["predict", "--v0", "0.4"], env).returncode == 0
    assert lipsl(["predict", "--v0", "0.4"], other).returncode == 0
    assert status(env)["commands_served"] == status(other)["commands_served"] == 1


def test_a_relative_socket_directory(env, tmp_path):
    """``LIPSL_WORKER_DIR`` relative to the caller's directory: made absolute, served."""
    env["LIPSL_WORKER_DIR"] = "w"
    try:
        out = lipsl(["worker", "start", "--json"], env, cwd=tmp_path, timeout=120)
        assert out.returncode == 0, out.stderr
        state = json.loads(out.stdout)
        assert state["socket"].startswith(str(tmp_path / "w"))
        assert lipsl(["predict", "--v0", "0.4"], env, cwd=tmp_path).returncode == 0
        assert lipsl(["worker", "stop"], env, cwd=tmp_path).returncode == 0
    finally:
        _stop_every_worker(tmp_path / "w")


def test_the_layers_are_attributes_of_the_package():
    """``lipsl.model`` and the other layers load on first access, as an eager import had them."""
    import lipsl

    assert lipsl.model.body.Body is lipsl.Body
    assert callable(lipsl.predict)
    assert {"model", "swing", "step", "recovery"} <= set(dir(lipsl))


def test_a_command_runs_only_after_its_caller_says_go(env, tmp_path):
    """A caller that gives up after the child's pid (and runs the command itself) never gets
    the command run twice: without ``go`` the child exits having done nothing."""
    from lipsl.cli import _handover

    state = started(env)
    target = tmp_path / "sim.png"
    relay = _handover._Relay()
    try:
        message = _handover._state(
            [LIPSL[0], "simulate", "--v0", "0.4", "--plot", str(target)], relay
        )
    finally:
        relay.restore()  # this test process's own signal handlers again
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
        s.connect(state["socket"])
        _worker.send(s, message)
        assert _worker.receive_exact(s, 1) == _handover.ACK
        socket.send_fds(s, [_handover.FDS], [0, 1, 2])
        pid = _handover.PID.unpack(_worker.receive_exact(s, _handover.PID.size))[0]
        assert pid > 0
    assert _running(env, 0, 10.0)
    assert not target.exists()
    assert status(env)["commands_served"] == 0  # forked, then never ran


def _child_of(worker_pid: int) -> int:
    """The one child of the worker process (Linux ``/proc``)."""
    tasks = Path(f"/proc/{worker_pid}/task")
    kids = [int(k) for t in tasks.iterdir() for k in (t / "children").read_text().split()]
    assert len(kids) == 1, kids
    return kids[0]


@pytest.mark.skipif(not os.path.isdir("/proc"), reason="needs /proc")
def test_a_stopped_child_dies_with_its_caller(env):
    """A stopped child (as after Ctrl-Z), then SIGKILL to the caller: the worker kills it.

    The child is stopped directly: a SIGTSTP to the caller stops nothing when the test runs in
    an orphaned process group (as in CI), for an own process as for a handed-over one.
    """
    state = started(env)
    proc = subprocess.Popen([*LIPSL, *LONG_SWEEP], env=env, stdout=subprocess.DEVNULL)
    assert _running(env, 1)
    child = _child_of(state["pid"])
    os.kill(child, signal.SIGSTOP)
    time.sleep(0.3)
    assert Path(f"/proc/{child}/stat").read_text().split(")")[1].split()[0] == "T"
    proc.kill()
    proc.wait(timeout=10)
    assert _running(env, 0, 10.0)


def _state_of(pid: int) -> str:
    stat = Path(f"/proc/{pid}/stat").read_text()
    return stat[stat.rindex(")") + 2]


def _wait_state(pid: int, stopped: bool, timeout: float = 10.0) -> bool:
    deadline = time.monotonic() + timeout
    while (_state_of(pid) == "T") != stopped and time.monotonic() < deadline:
        time.sleep(0.05)
    return (_state_of(pid) == "T") == stopped


@pytest.mark.skipif(not os.path.isdir("/proc"), reason="needs /proc")
def test_a_stopped_caller_stops_its_child(env):
    """``kill -STOP`` of the caller (it cannot relay that one): the worker stops the child
    within a tick and resumes it after ``kill -CONT``; the command then runs on."""
    state = started(env)
    proc = subprocess.Popen([*LIPSL, *LONG_SWEEP], env=env, stdout=subprocess.DEVNULL)
    try:
        assert _running(env, 1)
        child = _child_of(state["pid"])
        assert _state_of(child) != "T"
        os.kill(proc.pid, signal.SIGSTOP)
        assert _wait_state(child, True)
        os.kill(proc.pid, signal.SIGCONT)
        assert _wait_state(child, False)
        assert proc.poll() is None and status(env)["commands_running"] == 1
    finally:
        proc.kill()
        proc.wait(timeout=10)
    assert _running(env, 0, 10.0)


@pytest.mark.skipif(not os.path.isdir("/proc"), reason="needs /proc")
def test_a_child_killed_by_a_signal_ends_its_caller_alike(env):
    """The child dies of SIGKILL (e.g. the OOM killer): the caller dies of SIGKILL too."""
    state = started(env)
    proc = subprocess.Popen([*LIPSL, *LONG_SWEEP], env=env, stdout=subprocess.DEVNULL)
    assert _running(env, 1)
    os.kill(_child_of(state["pid"]), signal.SIGKILL)
    assert proc.wait(timeout=10) == -signal.SIGKILL


def test_worker_start_while_another_warms_up(env):
    """``lipsl worker start`` right after a first call started one: it waits for that one."""
    assert lipsl(["predict", "--v0", "0.4"], env).returncode == 0  # starts one, warming up
    state = started(env)
    assert state["running"]


def test_a_huge_request_does_not_kill_the_worker(env):
    """A length prefix of 2**62 bytes: refused, the worker serves on."""
    state = started(env)
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
        s.connect(state["socket"])
        s.sendall(_worker.HEADER.pack(1 << 62))
        s.shutdown(socket.SHUT_WR)
        s.recv(1)
    assert status(env)["pid"] == state["pid"]


def test_a_failed_flush_is_status_120_whatever_the_command_returned(env):
    """``lipsl > /dev/full`` (help, status 2, then a failed flush): 120, as an own process."""
    started(env)
    quiet = {k: v for k, v in env.items() if k != "PYTHONUNBUFFERED"}
    started(quiet)  # the worker of this setting (unbuffered output is part of the key)
    own = {**quiet, "LIPSL_WORKER": "off"}
    with open("/dev/full", "w") as full:
        alone = subprocess.run(LIPSL, env=own, stdout=full, stderr=subprocess.PIPE)
        via = subprocess.run(LIPSL, env=quiet, stdout=full, stderr=subprocess.PIPE)
    assert alone.returncode == via.returncode == 120
    assert via.stderr.splitlines()[-1] == alone.stderr.splitlines()[-1]
    assert status(quiet)["commands_served"] == 1
