"""Time the same calls on two versions of lipsl, back to back, in one run.

The issues' "before" figures (issue 13: no slowdown; issue 15: the extensions thousands of
times slower than the core) are measured here beside the "after" ones, so that both come from
the same machine under the same load. Each version runs in its own child process with its own
source tree first on ``sys.path``; the rows are the calls of the README's performance tables
that both versions accept.

Usage::

    git worktree add /tmp/lipsl-before 3b3c83a        # the version to compare with
    .venv/bin/python benchmarks/versions.py /tmp/lipsl-before/src src

Each row is the best of ``--repeat`` timings (``timeit``); a batch row is cases per second,
of wall time and of CPU time (all threads, of the fastest run: the steadier figure on a shared
machine). Ratios are to the same version's ``lipsl.predict(0.6)`` (single calls) or its core
batch (time per case).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import textwrap

#: Single calls (keyword arguments of ``lipsl.predict``), as in the issues' tables.
SINGLE = {
    "core, lipsl.predict(0.6)": {"v0": 0.6},
    "core, general state, non-default body and bounds": {
        "v0": 0.5, "x0": 0.03, "swing_x0": -0.15, "swing_v0": 0.4, "pelvis_height": 0.88,
        "min_duration": 0.25, "max_duration": 1.0,
    },
    "finite foot (cop_front=0.1, cop_back=0.05)": {"v0": 0.6, "cop_front": 0.1, "cop_back": 0.05},
    "waist pull (80 N, 0.4 s, reaction 0.15 s)": {
        "pull_force": 80.0, "pull_duration": 0.4, "reaction_time": 0.15,
    },
    "two steps (v0=1, max_step_length=0.45)": {"v0": 1.0, "max_step_length": 0.45, "max_steps": 2},
    "torque limit (v0=0.4, max_torque=10)": {"v0": 0.4, "max_torque": 10.0},
}  # fmt: skip

#: The child: imports lipsl from its path, times every row, prints JSON.
CHILD = textwrap.dedent(
    """
    import json, sys, time, timeit
    sys.path.insert(0, sys.argv[1])
    import numpy as np
    import lipsl
    single, repeat = json.loads(sys.argv[2]), int(sys.argv[3])
    out = {"lipsl": lipsl.__file__, "single": {}, "batch": {}}
    for name, kw in single.items():
        lipsl.predict(**kw)  # compile or warm up
        t0 = time.perf_counter()
        lipsl.predict(**kw)
        once = time.perf_counter() - t0
        number = max(1, min(2000, int(0.2 / max(once, 1e-7))))
        best = min(timeit.repeat(lambda: lipsl.predict(**kw), number=number, repeat=repeat))
        out["single"][name] = best / number
    sys.path.insert(0, sys.argv[4])  # benchmarks/: the states every benchmark times
    from _states import cases, foot_cases
    n = 200_000
    states = cases(n, seed=1)
    batches = {
        "core batch": (states, n),
        "finite foot batch": ({**states, "cop_front": 0.1, "cop_back": 0.05}, 20_000),
        "lateral pull batch (3D, CoP rectangle)":
            (foot_cases(n)["lateral pull during the swing, 3D"], n),
        "two-step batch": ({**states, "max_step_length": 0.45, "max_steps": 2}, 500),
    }
    out["cpu"] = {}
    for name, (kw, m) in batches.items():
        kw = {k: v[:m] if np.ndim(v) else v for k, v in kw.items()}
        lipsl.predict(**{k: v[:10] if np.ndim(v) else v for k, v in kw.items()})
        wall = cpu = float("inf")
        for _ in range(repeat):
            c, t = time.process_time(), time.perf_counter()
            lipsl.predict(**kw)
            t, c = time.perf_counter() - t, time.process_time() - c
            wall, cpu = (t, c) if t < wall else (wall, cpu)
        out["batch"][name], out["cpu"][name] = m / wall, m / cpu
    print(json.dumps(out))
    """
)


def run_version(src: str, repeat: int) -> dict:
    """Time every row with the lipsl found in ``src`` (a child process)."""
    env = {**os.environ, "PYTHONPATH": os.path.abspath(src)}
    proc = subprocess.run(
        [sys.executable, "-c", CHILD, os.path.abspath(src), json.dumps(SINGLE), str(repeat),
         os.path.dirname(os.path.abspath(__file__))],
        capture_output=True, text=True, env=env, check=False,
    )  # fmt: skip
    if proc.returncode:
        raise SystemExit(f"{src}: {proc.stderr.strip().splitlines()[-1]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    """Print the single-call and batch rows of both versions with their ratios."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before", help="source folder of the version to compare with")
    ap.add_argument("after", help="source folder of this version (e.g. src)")
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args(argv)
    res = [run_version(a.before, a.repeat), run_version(a.after, a.repeat)]
    print(f"before: {res[0]['lipsl']}\nafter:  {res[1]['lipsl']}")
    core = [r["single"]["core, lipsl.predict(0.6)"] for r in res]
    print(f"{'single call':52s} {'before':>10s} {'x core':>8s} {'after':>10s} {'x core':>8s}")
    for name in SINGLE:
        b, f = (r["single"][name] for r in res)
        print(f"{name:52s} {_t(b):>10s} {b / core[0]:8.1f} {_t(f):>10s} {f / core[1]:8.1f}")
    for key, head in (("batch", "batch (cases/s)"), ("cpu", "batch (cases per CPU second)")):
        rate = [r[key]["core batch"] for r in res]
        print(f"{head:52s} {'before':>10s} {'/ core':>8s} {'after':>10s} {'/ core':>8s}")
        for name in res[0][key]:
            b, f = (r[key][name] for r in res)
            print(f"{name:52s} {b:10,.0f} {rate[0] / b:8.2f} {f:10,.0f} {rate[1] / f:8.2f}")
    return 0


def _t(seconds: float) -> str:
    """A duration in µs or ms."""
    return f"{seconds * 1e6:.1f} us" if seconds < 1e-3 else f"{seconds * 1e3:.1f} ms"


if __name__ == "__main__":
    raise SystemExit(main())
