"""Benchmark of lipsl's recovery-step prediction against general numerical solvers.

Run ``python benchmarks/run.py`` (``--quick`` for a short run). One run measures, on the
same random general lift-off states (pelvis and swing-foot position and velocity, pelvis
height, optimal family, zero touchdown velocity, point foot, no torque limit):

* lipsl batch: ``lipsl.predict`` with array inputs, also over a wide duration range
  (``min_duration=0.05, max_duration=2.0``) and in 3D (a lateral lift-off state), and the
  duration search alone (``lipsl.step.minimize_duration``); the same batch for the ``cubic``
  and ``quintic`` families (smaller);
* lipsl single calls: ``lipsl.predict`` called once per case (general states; a non-default
  body and bounds; 3D; the polynomial families), a batch of one case, the latency
  distribution of single calls, and ``lipsl.predict(0.4)``;
* the one-time compile cost of the compiled core and the start-up after it (fresh
  processes, an empty and then a warm numba cache);
* ``scipy.optimize.minimize_scalar`` (bounded Brent) over the same closed-form cost, per
  case (a local search: its answer is compared with lipsl's global one);
* a CasADi/IPOPT direct-collocation solve of the same optimal-control problem (free
  duration, trapezoidal collocation of seed Eq. 3), per case, for a few cases;
* peak memory of a 1,000,000-case batch (tracemalloc, and the peak resident set size);
* the round trip of one ``GET /api/predict`` request to the ``lipsl explore`` server (local,
  one kept-alive connection): query parsing by the CLI's parser, prediction, JSON.

It prints one table of throughput, latency and ratios to the lipsl batch.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc

import numpy as np
from _states import FOOT, PULL_OVER, PULL_SWING, RECT, cases, foot_cases  # benchmarks/_states.py
from torque_limit import torque_limit_rows  # benchmarks/torque_limit.py (issue 15 rows)

import lipsl
from lipsl.predict import DEFAULTS
from lipsl.step.duration import minimize_duration
from lipsl.swing.solution import swing_cost

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from multistep import multistep_lines  # noqa: E402  (the multi-step rows, beside this file)

MASS, G = DEFAULTS["foot_mass"], DEFAULTS["gravity"]
T_MIN, T_MAX = DEFAULTS["min_duration"], DEFAULTS["max_duration"]


#: A non-default body and bounds for the single-call rows.
OTHER_BODY = {"body_mass": 82.0, "foot_mass": 1.19, "gravity": 9.8, "min_duration": 0.12,
              "max_duration": 1.6, "max_step_length": 1.2}  # fmt: skip


def has_3d() -> bool:
    """The installed lipsl has the frontal plane (``vy0``)."""
    try:
        lipsl.predict(0.4, vy0=0.1)
    except (TypeError, ValueError):
        return False
    return True


def compile_and_startup() -> str:
    """Wall time of a fresh process running ``lipsl.predict(0.4)``: cold cache, then warm."""
    import tempfile

    code = "import time; t = time.perf_counter(); import lipsl; lipsl.predict(0.4); " \
           "print(time.perf_counter() - t)"  # fmt: skip
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        times = []
        for _ in range(3):
            out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                                 text=True, check=True)  # fmt: skip
            times.append(float(out.stdout.strip().splitlines()[-1]))
    return (
        f"fresh process, import lipsl + lipsl.predict(0.4): {times[0]:.2f} s with an empty "
        f"compile cache (one-time compile), then {times[1]:.2f} s and {times[2]:.2f} s"
    )


def _process_times(argv: list[str], runs: int, env: dict | None = None) -> str:
    """Median wall and CPU time [s] of ``argv`` as a process (after one untimed run)."""
    subprocess.run(argv, capture_output=True, check=True, env=env)  # warm caches
    walls, cpus = [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        subprocess.run(argv, capture_output=True, check=True, env=env)
        walls.append(time.perf_counter() - t)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
    return f"median {statistics.median(walls):.3f} s wall, {statistics.median(cpus):.3f} s CPU"


def _rss(pid: int) -> str:
    """Resident memory of process ``pid`` (Linux ``/proc``), e.g. ``"190 MB"``."""
    try:
        with open(f"/proc/{pid}/status") as f:
            kb = next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))
    except (OSError, StopIteration):
        return "not measured (no /proc here)"
    return f"{kb / 1024:.0f} MB"


#: A program with one trivial numba kernel cached on disk: the floor of any numba process.
NUMBA_FLOOR = """import numba
@numba.njit(cache=True)
def twice(x):
    return 2.0 * x
twice(1.0)
"""


def cli_startup(runs: int = 7) -> list[str]:
    """``lipsl predict --v0 0.4`` as a whole process: on its own and handed to a warm worker.

    Beside them, the floors: ``python -c pass`` and a program with one cached numba kernel
    (:data:`NUMBA_FLOOR`). The worker runs in a private directory of its own and is stopped
    afterwards; the CPU time of a handed-over call is the caller's (the worker's child does
    the work).
    """
    exe = os.path.join(os.path.dirname(sys.executable), "lipsl")
    if not os.path.exists(exe):
        return ["lipsl predict --v0 0.4 as a process: no lipsl script beside this Python"]
    cmd = [exe, "predict", "--v0", "0.4"]
    with tempfile.TemporaryDirectory(prefix="lw", dir="/tmp") as tmp:
        with open(os.path.join(tmp, "floor.py"), "w") as f:
            f.write(NUMBA_FLOOR)
        own = {**os.environ, "LIPSL_WORKER": "off"}
        lines = [
            f"python -c pass as a process: {_process_times([sys.executable, '-c', 'pass'], runs)}",
            "one cached numba kernel as a process (numba's floor): "
            + _process_times([sys.executable, os.path.join(tmp, "floor.py")], runs),
            "lipsl predict --v0 0.4, own process (LIPSL_WORKER=off): "
            + _process_times(cmd, runs, own),
        ]
        warm = {**os.environ, "LIPSL_WORKER": "auto", "LIPSL_WORKER_DIR": os.path.join(tmp, "w")}
        started = subprocess.run(
            [exe, "worker", "start", "--json"], capture_output=True, check=True, env=warm
        )
        try:
            lines.append(
                "lipsl predict --v0 0.4, handed to a warm worker: "
                + _process_times(cmd, runs, warm)
                + " (the caller's)"
            )
            memory = f"the worker's resident memory: {_rss(json.loads(started.stdout)['pid'])}"
        finally:
            subprocess.run([exe, "worker", "stop"], capture_output=True, check=True, env=warm)
    return [*(f"{line} over {runs} runs" for line in lines), memory]


#: CPU time [s] (all threads) of the fastest run of the last :func:`best_time` call.
LAST_CPU = [math.nan]


def best_time(fn, repeat: int) -> float:
    """Smallest wall time [s] of ``repeat`` runs (the machine may be shared).

    The CPU time of the process during that run (summed over threads) goes to
    :data:`LAST_CPU`: on a shared machine it is the steadier measure of the work done.
    """
    out = math.inf
    for _ in range(repeat):
        c = time.process_time()
        t = time.perf_counter()
        fn()
        wall = time.perf_counter() - t
        if wall < out:
            out, LAST_CPU[0] = wall, time.process_time() - c
    return out


def timed(rows: list, name: str, n: int, fn, repeat: int) -> None:
    """Append ``(name, n, wall, cpu)`` of the best of ``repeat`` runs of ``fn``."""
    t = best_time(fn, repeat)
    rows.append((name, n, t, LAST_CPU[0]))


def machine() -> str:
    model = platform.processor() or "unknown CPU"
    try:
        text = subprocess.run(["lscpu"], capture_output=True, text=True, check=False).stdout
        for line in text.splitlines():
            if line.startswith("Model name:"):
                model = line.split(":", 1)[1].strip()
    except OSError:
        pass
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    return (
        f"{model}, {os.cpu_count()} logical CPUs, Python {platform.python_version()}, "
        f"numpy {np.__version__}, load average {load}"
    )


def scalar_kwargs(c: dict[str, np.ndarray], i: int) -> dict[str, float]:
    return {k: float(v[i]) for k, v in c.items()}


def scipy_case(kw: dict[str, float]) -> float:
    """Bounded Brent over the closed-form capture-step cost; returns T [s]."""
    from scipy.optimize import minimize_scalar

    w = math.sqrt(G / kw["pelvis_height"])
    nu0, sig0, x0, s0 = kw["v0"] / w, kw["swing_v0"] / w, kw["x0"], kw["swing_x0"]

    def cost(t):
        th = w * t
        return float(swing_cost(th, x0, nu0, s0, sig0, (x0 + nu0) * math.exp(th)))

    res = minimize_scalar(cost, bounds=(T_MIN, T_MAX), method="bounded", options={"xatol": 1e-9})
    return float(res.x)


def casadi_case(kw: dict[str, float], nodes: int) -> float:
    """Direct collocation (trapezoidal) with free duration, solved by IPOPT; returns T [s].

    Unknowns: T, swing-foot position/velocity at ``nodes + 1`` nodes and the torque at the
    nodes. Dynamics seed Eq. 3 with the pelvis of Eq. 8; landing on the capture point
    ``xi(T)`` with zero velocity; cost ``int tau^2 dt`` by the trapezoidal rule. IPOPT finds
    a local minimum; it is started at the middle of the duration range.
    """
    import casadi as ca

    z0 = kw["pelvis_height"]
    w = math.sqrt(G / z0)
    x0, v0 = kw["x0"], kw["v0"]
    opti = ca.Opti()
    big_t = opti.variable()
    x = opti.variable(nodes + 1)
    v = opti.variable(nodes + 1)
    tau = opti.variable(nodes + 1)
    s = np.linspace(0.0, 1.0, nodes + 1)
    dt = big_t / nodes

    def accel(k):
        t = big_t * s[k]
        xp = x0 * ca.cosh(w * t) + v0 / w * ca.sinh(w * t)
        return w * w * (xp - x[k]) + tau[k] / (MASS * z0)

    for k in range(nodes):
        opti.subject_to(x[k + 1] == x[k] + 0.5 * dt * (v[k] + v[k + 1]))
        opti.subject_to(v[k + 1] == v[k] + 0.5 * dt * (accel(k) + accel(k + 1)))
    opti.subject_to(x[0] == kw["swing_x0"])
    opti.subject_to(v[0] == kw["swing_v0"])
    opti.subject_to(x[nodes] == (x0 + v0 / w) * ca.exp(w * big_t))
    opti.subject_to(v[nodes] == 0)
    opti.subject_to(opti.bounded(T_MIN, big_t, T_MAX))
    weights = np.full(nodes + 1, 1.0)
    weights[[0, -1]] = 0.5
    opti.minimize(dt * ca.sum1(weights * tau**2))
    opti.set_initial(big_t, 0.5 * (T_MIN + T_MAX))
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes"})
    return float(opti.solve().value(big_t))


def per_call_latency(kws: list[dict[str, float]], repeat: int) -> np.ndarray:
    """Wall time [s] of each single ``lipsl.predict`` call, the best of ``repeat`` passes.

    Each call is timed alone (``perf_counter_ns`` around it); the minimum over the passes
    removes interruptions by other processes and the garbage collector.
    """
    out = np.full(len(kws), np.inf)
    clock = time.perf_counter_ns
    predict = lipsl.predict
    for _ in range(repeat):
        for i, kw in enumerate(kws):
            t = clock()
            predict(**kw)
            out[i] = min(out[i], clock() - t)
    return out * 1e-9


def api_round_trips(kws: list[dict[str, float]]) -> float:
    """Wall time [s] of one ``GET /api/predict`` per case, on one kept-alive connection."""
    import http.client
    import threading
    from urllib.parse import urlencode

    from lipsl.cli._server import make_server

    server = make_server("127.0.0.1", 0)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    conn = http.client.HTTPConnection("127.0.0.1", server.server_address[1])
    paths = [f"/api/predict?{urlencode(kw)}" for kw in kws]
    for path in paths[:20]:  # imports, parser, connection
        conn.request("GET", path)
        conn.getresponse().read()
    t0 = time.perf_counter()
    for path in paths:
        conn.request("GET", path)
        resp = conn.getresponse()
        resp.read()
        assert resp.status == 200, resp.status
    elapsed = time.perf_counter() - t0
    conn.close()
    server.shutdown()
    server.server_close()
    return elapsed


def memory_1e6(n: int) -> tuple[float, float]:
    """Peak traced allocation [MB] of one ``lipsl.predict`` batch of ``n`` cases, and RSS."""
    c = cases(n, seed=3)
    tracemalloc.start()
    lipsl.predict(**c)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # kB on Linux
    return peak / 1e6, rss


def latency_line(name: str, latency: np.ndarray, repeat: int) -> str:
    q = np.percentile(latency, [50, 90, 99, 99.9]) * 1e6
    return (
        f"{name}: median {q[0]:.1f} us, p90 {q[1]:.1f} us, p99 {q[2]:.1f} us, "
        f"p99.9 {q[3]:.1f} us, max {latency.max() * 1e6:.0f} us ({latency.size:,} cases, "
        f"best of {repeat} passes each)"
    )


def batch_rows(a, rows: list, three_d: bool) -> None:
    big = cases(a.batch)
    lipsl.predict(**cases(10))  # compile (or load) the core, build the table
    timed(rows, "lipsl.predict batch", a.batch, lambda: lipsl.predict(**big), a.repeat)
    wide = {"min_duration": 0.05, "max_duration": 2.0}
    timed(rows, "lipsl.predict batch, durations 0.05-2 s", a.batch,
          lambda: lipsl.predict(**big, **wide), a.repeat)  # fmt: skip
    if three_d:
        big3 = cases(a.batch, lateral=True)
        lipsl.predict(**cases(10, lateral=True))
        timed(rows, "lipsl.predict batch, 3D (lateral state)", a.batch,
              lambda: lipsl.predict(**big3), a.repeat)  # fmt: skip
    w = np.sqrt(G / big["pelvis_height"])
    nu0, sig0 = big["v0"] / w, big["swing_v0"] / w
    timed(rows, "step.minimize_duration batch", a.batch,
          lambda: minimize_duration(w * T_MIN, w * T_MAX, big["x0"], nu0, big["swing_x0"], sig0),
          a.repeat)  # fmt: skip
    fam = cases(a.families, seed=2)
    for family in ("cubic", "quintic"):
        lipsl.predict(**cases(10), trajectory=family)  # compile / tables
        timed(rows, f"lipsl.predict batch, {family} family", a.families,
              lambda f=family: lipsl.predict(**fam, trajectory=f), 1)  # fmt: skip


def single_rows(a, rows: list, notes: list, three_d: bool) -> list:
    sc = cases(a.scalar, seed=1)
    kws = [scalar_kwargs(sc, i) for i in range(a.scalar)]
    timed(rows, "lipsl.predict scalar loop", a.scalar,
          lambda: [lipsl.predict(**kw) for kw in kws], a.repeat)  # fmt: skip
    one = [{k: np.array([v]) for k, v in kw.items()} for kw in kws[: max(a.scalar // 50, 20)]]
    timed(rows, "lipsl.predict, batch of 1", len(one),
          lambda: [lipsl.predict(**kw) for kw in one], 1)  # fmt: skip
    notes.append(latency_line("single lipsl.predict call, general states",
                              per_call_latency(kws, a.repeat), a.repeat))  # fmt: skip
    other = [{**kw, **OTHER_BODY} for kw in kws]
    notes.append(latency_line("single call, non-default body and bounds",
                              per_call_latency(other, a.repeat), a.repeat))  # fmt: skip
    if three_d:
        s3 = cases(a.scalar, seed=4, lateral=True)
        k3 = [scalar_kwargs(s3, i) for i in range(a.scalar)]
        notes.append(latency_line("single call, 3D (lateral state)",
                                  per_call_latency(k3, a.repeat), a.repeat))  # fmt: skip
    for family in ("cubic", "quintic"):
        fk = [{**kw, "trajectory": family} for kw in kws[: a.scalar // 20]]
        notes.append(latency_line(f"single call, {family} family",
                                  per_call_latency(fk, 1), 1))  # fmt: skip
    import timeit

    best = min(timeit.repeat("predict(0.4)", number=5000, repeat=7,
                             globals={"predict": lipsl.predict})) / 5000  # fmt: skip
    notes.append(f"lipsl.predict(0.4): {best * 1e6:.1f} us (timeit, best of 7 x 5,000)")
    return kws


# -- finite foot and waist pull (issue 15; rows owned by the finite-foot engineer) ----------


def foot_rows(a, rows: list, notes: list) -> None:
    """Batch rows and single-call ratios of the finite foot and the pulls, beside the core."""
    for name, kw in foot_cases(a.foot).items():
        lipsl.predict(**{k: v[:10] if np.ndim(v) else v for k, v in kw.items()})  # compile
        t = best_time(lambda kw=kw: lipsl.predict(**kw), a.repeat)
        rows.append((f"[foot] batch, {name}", a.foot, t, LAST_CPU[0]))
    import timeit

    def single(stmt_kw):
        lipsl.predict(**stmt_kw)
        return min(timeit.repeat(lambda: lipsl.predict(**stmt_kw), number=1000, repeat=7)) / 1000

    core = single({"v0": 0.6})
    notes.append(f"[foot] single call lipsl.predict(0.6) (the core): {core * 1e6:.1f} us")
    for name, kw in (
        ("finite foot (v0 0.6, cop_front 0.1, cop_back 0.05)", {"v0": 0.6, **FOOT}),
        ("CoP rectangle 3D (v0 0.6, vy0 -0.2, swing_y0 -0.2)",
         {"v0": 0.6, "vy0": -0.2, "swing_y0": -0.2, **RECT}),
        ("pull 80 N during the swing", {"pull_force": 80.0, **PULL_SWING}),
        ("pull 80 N over before lift-off", {"pull_force": 80.0, **PULL_OVER}),
        ("pull 80 N, -40 N lateral, during the swing, 3D rectangle",
         {"pull_force": 80.0, "pull_force_y": -40.0, "swing_y0": -0.2, **PULL_SWING, **RECT}),
    ):  # fmt: skip
        t = single(kw)
        notes.append(f"[foot] single call, {name}: {t * 1e6:.1f} us = {t / core:.2f} x the core")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes (about 20 s)")
    ap.add_argument("--batch", type=int, default=1_000_000, help="cases in the batch run")
    ap.add_argument("--families", type=int, default=200_000, help="cases, cubic/quintic batch")
    ap.add_argument("--scalar", type=int, default=20_000, help="cases in the scalar loops")
    ap.add_argument("--scipy", type=int, default=2_000, help="cases for minimize_scalar")
    ap.add_argument("--casadi", type=int, default=5, help="cases for CasADi/IPOPT")
    ap.add_argument("--nodes", type=int, default=60, help="collocation intervals")
    ap.add_argument("--repeat", type=int, default=5, help="repeats (best time kept)")
    ap.add_argument("--memory", type=int, default=1_000_000, help="cases in the memory run")
    ap.add_argument("--torque", type=int, default=4_000, help="cases, torque-limited batch")
    ap.add_argument("--no-compile", action="store_true", help="skip the compile-cost line")
    ap.add_argument("--steps", type=int, default=20_000, help="cases, two-step batch")
    ap.add_argument("--steps-single", type=int, default=200, help="cases, two-step single")
    ap.add_argument("--foot", type=int, default=200_000, help="cases, finite-foot/pull batches")
    ap.add_argument("--http", type=int, default=1_000, help="GET /api/predict requests")
    a = ap.parse_args(argv)
    if a.quick:
        a.batch, a.scalar, a.scipy, a.casadi, a.memory = 200_000, 2_000, 300, 2, 200_000
        a.families, a.foot, a.http = 20_000, 50_000, 200
        a.torque = 1_000
        a.steps, a.steps_single = 2_000, 50
    print(f"machine: {machine()}")
    print(f"command: {' '.join([os.path.basename(sys.executable), *sys.argv])}")
    three_d = has_3d()
    rows: list = []
    notes: list = []
    batch_rows(a, rows, three_d)
    kws = single_rows(a, rows, notes, three_d)
    foot_rows(a, rows, notes)
    sc = cases(a.scalar, seed=1)
    ref = lipsl.predict(**sc)
    scipy_case(kws[0])  # imports, outside the timing
    c0, t0 = time.process_time(), time.perf_counter()
    t_scipy = [scipy_case(kw) for kw in kws[: a.scipy]]
    rows.append(("scipy minimize_scalar loop", a.scipy, time.perf_counter() - t0,
                 time.process_time() - c0))  # fmt: skip
    agree_scipy = np.mean(
        np.abs(np.array(t_scipy) - ref.step_duration[: a.scipy])
        <= 1e-5 * ref.step_duration[: a.scipy]
    )
    casadi_note = ""
    try:
        casadi_case(kws[0], a.nodes)  # imports, outside the timing
        c0, t0 = time.process_time(), time.perf_counter()
        t_cas = [casadi_case(kw, a.nodes) for kw in kws[: a.casadi]]
        rows.append((f"CasADi/IPOPT collocation ({a.nodes} int.)", a.casadi,
                     time.perf_counter() - t0, time.process_time() - c0))  # fmt: skip
        err = (
            np.abs(np.array(t_cas) - ref.step_duration[: a.casadi]) / ref.step_duration[: a.casadi]
        )
        casadi_note = f"CasADi/IPOPT duration vs lipsl: max relative difference {err.max():.2e}"
    except ImportError:
        casadi_note = "CasADi not installed (pip install casadi): collocation row skipped"
    n_http = min(a.http, len(kws))
    c0 = time.process_time()
    t_http = api_round_trips(kws[:n_http])
    rows.append(("explore GET /api/predict round trip", n_http, t_http, time.process_time() - c0))
    base = rows[0][2] / rows[0][1]
    print()
    print(
        f"{'method':44s} {'cases':>9s} {'time [s]':>9s} {'cases/s':>12s} "
        f"{'us/case':>10s} {'CPU us/case':>12s} {'ratio':>9s}"
    )
    for name, n, t, cpu in rows:
        per = t / n
        print(f"{name:44s} {n:9d} {t:9.3f} {1 / per:12,.0f} {per * 1e6:10.2f} "
              f"{cpu / n * 1e6:12.2f} {per / base:9.1f}")  # fmt: skip
    print("(ratio = time per case / time per case of the lipsl.predict batch; CPU = process "
          "time of all threads, the steadier figure on a shared machine)")  # fmt: skip
    for line in notes:
        print(line)
    loop = [lipsl.predict(**kw) for kw in kws[: a.scipy]]
    gap_t = max(abs(p.step_duration - ref.step_duration[i]) / ref.step_duration[i]
                for i, p in enumerate(loop))  # fmt: skip
    gap_j = max(abs(p.cost - ref.cost[i]) / ref.cost[i] for i, p in enumerate(loop))
    print(f"scalar calls vs batch: max relative difference {gap_t:.1e} (duration), "
          f"{gap_j:.1e} (cost)")  # fmt: skip
    print(
        "scipy minimize_scalar finds lipsl's global duration (1e-5 rel.) in "
        f"{agree_scipy:.1%} of cases"
    )
    print(casadi_note)
    peak, rss = memory_1e6(a.memory)
    print(f"memory: lipsl.predict on {a.memory:,} cases: tracemalloc peak {peak:.0f} MB, "
          f"process peak RSS {rss:.0f} MB")  # fmt: skip
    for line in multistep_lines(a.steps, a.steps_single, a.repeat):  # multi-step rows
        print(line)
    if not a.no_compile:
        print(compile_and_startup())
        print(*cli_startup(), sep="\n")
    torque_limit_rows(a.torque, max(a.scalar // 100, 20), a.repeat)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
