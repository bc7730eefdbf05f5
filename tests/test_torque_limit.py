"""Optimal recovery step under a torque limit: the true constrained optimum."""

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

import _torque_reference as ref_mod
import lipsl
from lipsl.swing.bounded import minimum_bound
from lipsl.swing.kernels import unforced_array

BODY = lipsl.Body.default()


def _constrained_cost(state, t, tau_max, family="optimal"):
    sol = lipsl.solve_swing(BODY, state, float(t), trajectory=family, max_torque=tau_max)
    return sol.cost if sol.feasible else np.inf


@pytest.mark.parametrize("tau_max", [11.0, 9.0, 7.6])
def test_torque_limited_step_is_the_minimum_over_durations(tau_max):
    state = lipsl.LiftoffState(0.0, 0.4)
    p = lipsl.predict(0.4, max_torque=tau_max)
    free = lipsl.predict(0.4)
    assert p.feasible and "max_torque" in p.active_constraints
    assert p.peak_torque <= tau_max * (1 + 1e-9)
    assert p.cost >= free.cost
    # independent search over T of the constrained cost
    grid = np.linspace(0.2, 1.2, 401)
    vals = np.array([_constrained_cost(state, t, tau_max) for t in grid])
    i = int(np.argmin(vals))
    r = minimize_scalar(
        lambda t: _constrained_cost(state, t, tau_max),
        bounds=(grid[max(i - 1, 0)], grid[min(i + 1, 400)]),
        method="bounded",
        options={"xatol": 1e-10},
    )
    ref = min(r.fun, vals[i])
    assert p.cost <= ref * (1 + 1e-7)
    assert p.cost == pytest.approx(ref, rel=1e-6)
    # and the foot lands on the capture point at touchdown under the clipped torque
    sol = lipsl.solve_swing(BODY, state, p.step_duration, max_torque=tau_max)
    x, v = sol.trajectory(p.step_duration)
    assert x == pytest.approx(p.step_position, abs=1e-9)
    assert v == pytest.approx(0.0, abs=1e-8)


def test_cost_increases_as_the_limit_tightens():
    costs = [lipsl.predict(0.4, max_torque=t).cost for t in (12.0, 10.0, 8.0)]
    assert costs[0] < costs[1] < costs[2]


def test_loose_limit_changes_nothing():
    free = lipsl.predict(0.4)
    p = lipsl.predict(0.4, max_torque=2 * free.peak_torque)
    assert p.step_duration == pytest.approx(free.step_duration, rel=1e-12)
    assert p.cost == pytest.approx(free.cost, rel=1e-12)
    assert p.active_constraints == ()


def test_too_tight_limit_is_infeasible_and_says_why():
    p = lipsl.predict(0.4, max_torque=2.0)
    assert not p.feasible and p.step_needed
    assert p.active_constraints == ("max_torque",)
    assert p.reason.startswith("max_torque")
    assert np.isnan(p.step_duration)


def test_polynomial_family_keeps_its_path_and_only_checks_the_bound():
    state = lipsl.LiftoffState(0.0, 0.4)
    grid = np.linspace(0.2, 1.2, 201)
    peaks = np.array(
        [lipsl.solve_swing(BODY, state, t, trajectory="cubic").peak_torque for t in grid]
    )
    limit = 0.5 * (peaks.min() + lipsl.predict(0.4, trajectory="cubic").peak_torque)
    p = lipsl.predict(0.4, trajectory="cubic", max_torque=limit)
    assert p.feasible and p.peak_torque <= limit * (1 + 1e-9)
    ok = peaks <= limit
    costs = np.array([lipsl.solve_swing(BODY, state, t, trajectory="cubic").cost for t in grid[ok]])
    assert p.cost <= costs.min() * (1 + 1e-9)
    assert not lipsl.predict(0.4, trajectory="cubic", max_torque=0.9 * peaks.min()).feasible


def test_batch_with_torque_limit_matches_scalar_calls():
    v0 = np.array([0.2, 0.4, -0.4, 0.9])
    b = lipsl.predict(v0, max_torque=9.0)
    for i, v in enumerate(v0):
        s = lipsl.predict(float(v), max_torque=9.0)
        assert b.feasible[i] == s.feasible and b.reason[i] == s.reason
        for name in ("step_duration", "step_position", "cost", "peak_torque"):
            np.testing.assert_allclose(getattr(b, name)[i], getattr(s, name), rtol=1e-12)


# ---------------------------------------------------------------- against brute force
W = BODY.omega
SCALE_TAU = BODY.foot_mass * BODY.pelvis_height * W * W
SCALE_J = (BODY.foot_mass * BODY.pelvis_height) ** 2 * W**3


def _random_states(n, seed):
    rng = np.random.default_rng(seed)
    return [
        dict(
            v0=float(rng.uniform(-1, 1)),
            x0=float(rng.uniform(-0.1, 0.1)),
            swing_x0=float(rng.uniform(-0.3, 0.3)),
            swing_v0=float(rng.uniform(-0.8, 0.8)),
            factor=float(rng.uniform(0.3, 0.98)),
        )
        for _ in range(n)
    ]


def _hat(kw):
    return kw["x0"], kw["v0"] / W, kw["swing_x0"], kw["swing_v0"] / W


def _check_against_brute(kw, tau, touchdown="zero", lo=0.2, hi=1.2):
    p = lipsl.predict(
        kw["v0"],
        x0=kw["x0"],
        swing_x0=kw["swing_x0"],
        swing_v0=kw["swing_v0"],
        max_torque=tau,
        touchdown_velocity=touchdown,
        min_duration=lo,
        max_duration=hi,
    )
    z = _hat(kw)
    ref_t, ref = ref_mod.global_min(
        lambda th: ref_mod.plane_cost(th, tau / SCALE_TAU, *z, touchdown), W * lo, W * hi
    )
    if not np.isfinite(ref):
        assert not p.feasible and p.reason.startswith("max_torque")
        return p, ref
    assert p.feasible, (kw, tau)
    assert "max_torque" in p.active_constraints
    # lipsl's cost is the true cost at its duration and no worse than the brute force
    at = ref_mod.plane_cost(W * p.step_duration, tau / SCALE_TAU, *z, touchdown) * SCALE_J
    assert p.cost == pytest.approx(at, rel=1e-10)
    assert p.cost <= ref * SCALE_J * (1 + 1e-9)
    assert p.peak_torque <= tau * (1 + 1e-12)
    return p, ref


@pytest.mark.parametrize("touchdown", ["zero", "free"])
def test_random_states_match_brute_force(touchdown):
    for kw in _random_states(12, seed=5 if touchdown == "zero" else 6):
        free = lipsl.predict(
            kw["v0"], x0=kw["x0"], swing_x0=kw["swing_x0"], swing_v0=kw["swing_v0"],
            touchdown_velocity=touchdown,
        )  # fmt: skip
        if not free.step_needed or free.peak_torque == 0:
            continue
        _check_against_brute(kw, kw["factor"] * free.peak_torque, touchdown)


def _least_bound(kw, lo, hi):
    """Smallest tau_max for which some duration in [lo, hi] reaches the capture point."""
    z = _hat(kw)

    def u_min(th):
        y, dy = (float(v) for v in unforced_array(th, z[0], z[1], z[2], z[3]))
        d = ((z[0] + z[1]) * np.exp(th) - y, -dy)
        return minimum_bound(th, d)[0]

    grid = np.linspace(W * lo, W * hi, 400)
    vals = np.array([u_min(t) for t in grid])
    k = int(np.argmin(vals))
    r = minimize_scalar(
        u_min, bounds=(grid[max(k - 1, 0)], grid[min(k + 1, 399)]), method="bounded",
        options={"xatol": 1e-12},
    )  # fmt: skip
    return min(r.fun, vals[k]) * SCALE_TAU


@pytest.mark.parametrize(
    "kw",
    [
        dict(v0=0.4, x0=0.0, swing_x0=0.0, swing_v0=0.0),
        dict(v0=0.7, x0=0.05, swing_x0=-0.2, swing_v0=0.5),
        dict(v0=-0.6, x0=0.02, swing_x0=0.25, swing_v0=-0.3),
    ],
)
def test_nearly_infeasible_bound_narrow_reachable_window(kw):
    """Just above the least feasible bound the reachable durations form a narrow window
    (narrower than the search grid); just below, nothing is reachable."""
    tau_star = _least_bound(kw, 0.2, 1.2)
    for rel in (1e-2, 1e-4):
        p, _ = _check_against_brute(kw, tau_star * (1 + rel))
        assert p.feasible
    p = lipsl.predict(
        kw["v0"], x0=kw["x0"], swing_x0=kw["swing_x0"], swing_v0=kw["swing_v0"],
        max_torque=tau_star * (1 - 1e-6),
    )  # fmt: skip
    assert not p.feasible and p.active_constraints == ("max_torque",)


def test_bound_just_binding():
    free = lipsl.predict(0.5, x0=0.03, swing_x0=-0.1, swing_v0=0.2)
    for rel in (1e-3, 1e-6):
        tau = free.peak_torque * (1 - rel)
        p, _ = _check_against_brute(dict(v0=0.5, x0=0.03, swing_x0=-0.1, swing_v0=0.2), tau)
        assert p.cost >= free.cost
        assert p.cost == pytest.approx(free.cost, rel=10 * rel)


def test_several_local_minima_long_interval():
    """Wide duration range: the constrained cost undulates with the swing pendulum."""
    kw = dict(v0=0.087, x0=0.087, swing_x0=0.19, swing_v0=-0.796)
    free = lipsl.predict(**kw, min_duration=0.05, max_duration=2.5)
    z = _hat(kw)
    grid = np.linspace(W * 0.05, W * 2.5, 400)
    tau = 0.9 * free.peak_torque
    vals = np.array([ref_mod.plane_cost(t, tau / SCALE_TAU, *z) for t in grid])
    fin = np.isfinite(vals)
    interior = (vals[1:-1] < vals[:-2]) & (vals[1:-1] < vals[2:]) & fin[1:-1]
    assert interior.sum() >= 2  # a genuinely multi-modal case
    _check_against_brute(kw, tau, lo=0.05, hi=2.5)


def test_batch_and_single_calls_identical():
    states = _random_states(30, seed=11)
    cols = {k: np.array([s[k] for s in states]) for k in ("v0", "x0", "swing_x0", "swing_v0")}
    tau = np.array([s["factor"] for s in states]) * 14.0
    b = lipsl.predict(**cols, max_torque=tau)
    assert (~b.feasible).any() and b.feasible.any()
    for i in range(len(states)):
        s = lipsl.predict(**{k: float(v[i]) for k, v in cols.items()}, max_torque=float(tau[i]))
        assert b.feasible[i] == s.feasible
        assert b.active_constraints[i] == s.active_constraints
        for name in ("step_duration", "step_position", "cost", "peak_torque"):
            np.testing.assert_allclose(getattr(b, name)[i], getattr(s, name), rtol=1e-12)


def test_batch_is_thread_independent(monkeypatch):
    states = _random_states(150, seed=12)
    cols = {k: np.array([s[k] for s in states]) for k in ("v0", "x0", "swing_x0", "swing_v0")}
    tau = np.array([s["factor"] for s in states]) * 14.0
    monkeypatch.setenv("LIPSL_NUM_THREADS", "1")
    one = lipsl.predict(**cols, max_torque=tau)
    monkeypatch.setenv("LIPSL_NUM_THREADS", "2")
    two = lipsl.predict(**cols, max_torque=tau)
    for name in ("step_duration", "cost", "peak_torque"):
        np.testing.assert_array_equal(getattr(one, name), getattr(two, name))


@pytest.mark.parametrize("v0", [0.4, 0.5, -0.45])
def test_only_the_binding_constraints_are_named(v0):
    # without max_leg_length it never binds (it once did: an infinite window compared equal)
    p = lipsl.predict(v0, max_torque=10.0)
    assert p.feasible and p.active_constraints == ("max_torque",)
    w = np.sqrt(9.81 / 0.9275)
    for leg in (1.05, 1.2):
        p = lipsl.predict(v0, max_torque=10.0, max_leg_length=leg)
        t = p.step_duration
        pelvis = v0 / w * np.sinh(w * t)  # LIPM from x0 = 0 (seed Eq. 8)
        reach = np.hypot(0.9275, p.step_position - pelvis)  # hip to landing point at touchdown
        assert reach <= leg * (1 + 1e-9)
        assert ("max_leg_length" in p.active_constraints) == (reach > leg * (1 - 1e-6))
