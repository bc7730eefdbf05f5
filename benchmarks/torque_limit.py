"""Torque-limited recovery steps beside the point-foot core, measured in one run (issue 15).

Run ``python benchmarks/torque_limit.py`` (``--quick``: small sizes); ``benchmarks/run.py``
prints the same table after its own. Times are wall-clock best-of-``repeat``; the machine may
be shared, so read the ratios to the core (same run), not the absolute numbers.
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np
from _states import cases  # benchmarks/_states.py: the states of benchmarks/run.py

import lipsl
from lipsl.predict import DEFAULTS

MASS, G = DEFAULTS["foot_mass"], DEFAULTS["gravity"]
T_MIN, T_MAX = DEFAULTS["min_duration"], DEFAULTS["max_duration"]


def best_time(fn, repeat: int) -> float:
    """Smallest wall time [s] of ``repeat`` runs."""
    out = math.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        out = min(out, time.perf_counter() - t)
    return out


def torque_limit_rows(n_batch: int, n_single: int, repeat: int) -> None:
    """Torque-limited steps beside the point-foot core, measured in this run.

    Single calls: the issue's case ``lipsl.predict(0.4, max_torque=10)`` and the same limit with
    a finite foot and with a pull still acting during the swing, against ``lipsl.predict(0.6)``.
    Batches: random general lift-off states with ``max_torque`` at 80% of each case's
    unconstrained peak (every case binds), through ``lipsl.predict``; the 3D kernel with a
    lateral plane as well; against the core batch of the same states without the limit.
    """
    from lipsl.recovery.torque_limit import torque_limited_hat

    def per_call(fn, n):
        return best_time(lambda: [fn() for _ in range(n)], repeat) / n

    def core_fn():
        return lipsl.predict(0.6)

    def paired(fn, n):
        """Best per-call times of ``fn`` and of the core, measured in turns (a burst of load
        on a shared machine then slows both alike instead of one row)."""
        t_fn = t_core = math.inf
        for _ in range(repeat):
            t_core = min(t_core, best_time(lambda: [core_fn() for _ in range(20 * n_single)], 1))
            t_fn = min(t_fn, best_time(lambda: [fn() for _ in range(n)], 1) / n)
        return t_fn, t_core / (20 * n_single)

    core_fn()
    core = per_call(core_fn, 20 * n_single)
    singles = [
        ("torque limit, max_torque=10, v0=0.4", lambda: lipsl.predict(0.4, max_torque=10.0)),
        (
            "torque limit + finite foot (cop 0.1/0.05)",
            lambda: lipsl.predict(0.6, cop_front=0.1, cop_back=0.05, max_torque=10.0),
        ),
        (
            "torque limit + pull during swing (80 N)",
            lambda: lipsl.predict(
                pull_force=80.0, pull_duration=0.4, reaction_time=0.15, max_torque=11.0
            ),
        ),
    ]
    c = cases(n_batch, seed=7)
    free = lipsl.predict(**c)
    tau = 0.8 * np.where(free.step_needed, free.peak_torque, 1.0)
    lipsl.predict(**{k: v[:10] for k, v in c.items()}, max_torque=tau[:10])  # compile/load
    t_core = best_time(lambda: lipsl.predict(**c), repeat) / n_batch
    t_tl = best_time(lambda: lipsl.predict(**c, max_torque=tau), 1) / n_batch
    # CPU time of the same batch in one thread: the work per case, whatever the machine's load
    env = os.environ.get("LIPSL_NUM_THREADS")
    os.environ["LIPSL_NUM_THREADS"] = "1"
    cpu = time.process_time()
    lipsl.predict(**c, max_torque=tau)
    cpu = (time.process_time() - cpu) / n_batch
    if env is None:
        del os.environ["LIPSL_NUM_THREADS"]
    else:
        os.environ["LIPSL_NUM_THREADS"] = env
    w = np.sqrt(G / c["pelvis_height"])
    scale = MASS * c["pelvis_height"] * w * w
    sag = dict(x0=c["x0"], nu0=c["v0"] / w, s0=c["swing_x0"], sig0=c["swing_v0"] / w)
    rng = np.random.default_rng(8)
    lat = dict(
        x0=rng.uniform(-0.05, 0.05, n_batch),
        nu0=rng.uniform(-0.1, 0.1, n_batch),
        s0=rng.uniform(-0.25, -0.1, n_batch),
        sig0=rng.uniform(-0.1, 0.1, n_batch),
    )
    args = (w * T_MIN, w * T_MAX, sag, tau / scale)
    t_3d = best_time(lambda: torque_limited_hat(*args, lateral=lat), 1) / n_batch
    ok_3d = torque_limited_hat(*args, lateral=lat)["feasible"].mean()
    print()
    print(f"torque limit vs the point-foot core (same run); core single call {core * 1e6:.1f} us")
    print("(each single-call ratio to the core's single call timed in turns with it)")
    print(f"{'single call':52s} {'us':>10s} {'x core':>8s}")
    for name, fn in singles:
        fn()
        t, t_core = paired(fn, n_single)
        print(f"{name:52s} {t * 1e6:10.1f} {t / t_core:8.1f}")
    # a 3D bound (one per plane) and two steps under a bound (tens of ms: fewer calls)
    for name, kw, n in (
        ("torque limit 3D (vy0 -0.2, swing_y0 -0.2)",
         dict(v0=0.4, vy0=-0.2, swing_y0=-0.2, max_torque=10.0), n_single),
        ("torque limit, two steps (v0 1, l 0.45, 40 N m)",
         dict(v0=1.0, max_step_length=0.45, max_steps=2, max_torque=40.0), 5),
    ):  # fmt: skip
        lipsl.predict(**kw)
        t, t_core = paired(lambda kw=kw: lipsl.predict(**kw), n)
        print(f"{name:52s} {t * 1e6:10.1f} {t / t_core:8.1f}")
    head = f"batch ({n_batch:,} random cases)"
    print(f"{head:52s} {'cases/s':>10s} {'x core':>8s}")
    for name, t in (
        ("point-foot core, no limit", t_core),
        ("torque limit at 0.8 x peak (every case binds)", t_tl),
        (f"torque limit 3D kernel ({ok_3d:.0%} feasible)", t_3d),
    ):
        print(f"{name:52s} {1 / t:10,.0f} {t / t_core:8.1f}")
    print(f"{'torque limit, 1 thread: cases per CPU second':52s} {1 / cpu:10,.0f}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes")
    ap.add_argument("--batch", type=int, default=4_000, help="cases in the batches")
    ap.add_argument("--single", type=int, default=200, help="calls per single-call row")
    ap.add_argument("--repeat", type=int, default=5, help="repeats (best time kept)")
    a = ap.parse_args(argv)
    if a.quick:
        a.batch, a.single, a.repeat = 1_000, 30, 3
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"{os.cpu_count()} logical CPUs, load average {load}")
    torque_limit_rows(a.batch, a.single, a.repeat)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
