"""Torque limit in 3D, with a finite foot and with a pull still acting: against brute force."""

import math

import numpy as np
import pytest

import _torque_reference as ref_mod
import lipsl
from lipsl.model.validation import InputError
from lipsl.recovery.torque_limit import torque_limited_hat

BODY = lipsl.Body.default()
W = BODY.omega
SCALE_TAU = BODY.foot_mass * BODY.pelvis_height * W * W
SCALE_J = (BODY.foot_mass * BODY.pelvis_height) ** 2 * W**3
LO, HI = W * 0.2, W * 1.2


def _plane(x0, nu0, s0, sig0):
    return dict(x0=x0, nu0=nu0, s0=s0, sig0=sig0)


# sagittal and lateral states whose unconstrained parts prefer different durations
CASES_3D = [
    (_plane(0.0, 0.12, 0.0, 0.0), _plane(0.0, -0.08, -0.2, 0.0), 0.7),
    (_plane(0.02, 0.2, -0.1, 0.05), _plane(-0.03, -0.1, -0.25, -0.15), 0.8),
    (_plane(0.0, 0.25, 0.1, -0.2), _plane(0.01, -0.05, -0.18, 0.2), 0.8),
]


def _free_peak(p, touchdown="zero"):
    kw = dict(x0=p["x0"], swing_x0=p["s0"], swing_v0=p["sig0"] * W, touchdown_velocity=touchdown)
    return lipsl.predict(p["nu0"] * W, **kw).peak_torque / SCALE_TAU


@pytest.mark.parametrize(("sx", "sy", "factor"), CASES_3D)
def test_3d_matches_brute_force_over_shared_duration(sx, sy, factor):
    u = factor * max(_free_peak(sx), _free_peak(sy))
    res = torque_limited_hat(LO, HI, sx, u, lateral=sy)
    zx, zy = tuple(sx.values()), tuple(sy.values())

    def total(th):
        return ref_mod.plane_cost(th, u, *zx) + ref_mod.plane_cost(th, u, *zy)

    t_ref, j_ref = ref_mod.global_min(total, LO, HI)
    assert np.isfinite(j_ref) and res["feasible"]
    assert res["jhat"] <= j_ref * (1 + 1e-9)
    assert res["jhat"] == pytest.approx(total(float(res["theta"])), rel=1e-10)
    assert res["jhat"] == pytest.approx(res["jhat_x"] + res["jhat_y"], rel=1e-14)
    assert max(res["peak_x"], res["peak_y"]) <= u * (1 + 1e-12)
    # each plane alone would choose another duration: the shared one is a compromise
    tx = torque_limited_hat(LO, HI, sx, u)["theta"]
    ty = torque_limited_hat(LO, HI, sy, u)["theta"]
    assert abs(tx - ty) > 1e-3
    assert res["y_land"] == pytest.approx((zy[0] + zy[1]) * math.exp(res["theta"]), rel=1e-12)


def test_3d_without_lateral_input_equals_sagittal():
    sx = CASES_3D[1][0]
    u = 0.7 * _free_peak(sx)
    one = torque_limited_hat(LO, HI, sx, u)
    two = torque_limited_hat(LO, HI, sx, u, lateral=_plane(0.0, 0.0, 0.0, 0.0))
    for k in ("theta", "jhat", "x_land", "peak_x"):
        assert two[k] == one[k]
    assert two["jhat_y"] == 0.0


def test_3d_infeasible_when_one_plane_cannot_reach():
    sx, sy, _ = CASES_3D[0]
    u = 0.05 * _free_peak(sy)
    res = torque_limited_hat(LO, HI, sx, u * 100, lateral=sy)
    assert res["feasible"]
    res = torque_limited_hat(LO, HI, sx, u, lateral=sy)
    assert not res["feasible"] and np.isnan(res["theta"])


def test_3d_batch_equals_single():
    rng = np.random.default_rng(4)
    n = 40
    sx = _plane(rng.uniform(-0.05, 0.05, n), rng.uniform(-0.3, 0.3, n), rng.uniform(-0.2, 0.2, n),
                rng.uniform(-0.2, 0.2, n))  # fmt: skip
    sy = _plane(rng.uniform(-0.05, 0.05, n), rng.uniform(-0.3, 0.3, n), rng.uniform(-0.3, 0, n),
                rng.uniform(-0.2, 0.2, n))  # fmt: skip
    peaks = [max(_free_peak({k: v[i] for k, v in p.items()}) for p in (sx, sy)) for i in range(n)]
    u = rng.uniform(0.3, 1.0, n) * np.array(peaks)
    batch = torque_limited_hat(LO, HI, sx, u, lateral=sy)
    assert batch["feasible"].any() and (~batch["feasible"]).any()
    for i in range(n):
        one = torque_limited_hat(
            LO, HI, {k: v[i] for k, v in sx.items()}, u[i], lateral={k: v[i] for k, v in sy.items()}
        )
        for k, v in one.items():
            np.testing.assert_allclose(batch[k][i], v, rtol=1e-12)


# ------------------------------------------------------------------------- finite foot
@pytest.mark.parametrize(
    ("v0", "rf", "rb", "factor", "touchdown"),
    [
        (0.6, 0.1, 0.05, 0.8, "zero"),
        (0.6, 0.1, 0.05, 0.5, "zero"),  # unreachable: both say so
        (-0.5, 0.12, 0.06, 0.7, "zero"),
        (0.8, 0.08, 0.04, 0.6, "free"),
        (0.8, 0.08, 0.04, 0.9, "free"),
        (1.0, 0.1, 0.05, 0.9, "zero"),
    ],
)
def test_finite_foot_matches_brute_force(v0, rf, rb, factor, touchdown):
    free = lipsl.predict(v0, cop_front=rf, cop_back=rb, touchdown_velocity=touchdown)
    tau = factor * free.peak_torque
    p = lipsl.predict(v0, cop_front=rf, cop_back=rb, max_torque=tau, touchdown_velocity=touchdown)
    z = (0.0, v0 / W, 0.0, 0.0)

    def cost(th):
        return ref_mod.finite_foot_cost(th, tau / SCALE_TAU, *z, rf, rb, touchdown)

    _, j_ref = ref_mod.global_min(cost, LO, HI, n=201)
    if not np.isfinite(j_ref):
        assert not p.feasible and p.reason.startswith("max_torque")
        return
    assert p.feasible and "max_torque" in p.active_constraints
    assert p.cost <= j_ref * SCALE_J * (1 + 1e-8)
    # the reported landing is in the capture region and costs what is reported
    th = W * p.step_duration
    xi = (z[0] + z[1]) * math.exp(th)
    assert xi - rf - 1e-12 <= p.step_position <= xi + rb + 1e-12
    at = ref_mod.plane_cost(th, tau / SCALE_TAU, *z, touchdown, x=p.step_position)
    assert p.cost == pytest.approx(at * SCALE_J, rel=1e-9)
    assert p.peak_torque <= tau * (1 + 1e-12) and p.cost >= free.cost


def test_finite_foot_torque_limit_is_cheaper_than_point_foot():
    tau = 0.9 * lipsl.predict(0.6, cop_front=0.1, cop_back=0.05).peak_torque
    point = lipsl.predict(0.6, max_torque=tau)
    foot = lipsl.predict(0.6, cop_front=0.1, cop_back=0.05, max_torque=tau)
    assert foot.feasible and (not point.feasible or foot.cost < point.cost)


# ------------------------------------------------------------------ pull during the swing
@pytest.mark.parametrize(("force", "factor"), [(80.0, 0.95), (60.0, 0.9), (-70.0, 0.92)])
def test_pull_during_swing_matches_brute_force(force, factor):
    kw = dict(pull_force=force, pull_duration=0.4, reaction_time=0.15)
    free = lipsl.predict(**kw)
    tau = factor * free.peak_torque
    p = lipsl.predict(**kw, max_torque=tau)
    x0, v0 = p.extras["liftoff_state"]["x0"], p.extras["liftoff_state"]["v0"]
    alpha = force / (BODY.body_mass * W * W)
    theta_r = W * 0.25
    z = (x0, v0 / W, 0.0, 0.0)

    def cost(th):
        return ref_mod.plane_cost(th, tau / SCALE_TAU, *z, alpha=alpha, theta_r=theta_r)

    _, j_ref = ref_mod.global_min(cost, LO, HI)
    if not np.isfinite(j_ref):
        assert not p.feasible and p.reason.startswith("max_torque")
        return
    assert p.feasible and "max_torque" in p.active_constraints
    assert p.cost <= j_ref * SCALE_J * (1 + 1e-9)
    assert p.cost == pytest.approx(cost(W * p.step_duration) * SCALE_J, rel=1e-10)
    assert p.peak_torque <= tau * (1 + 1e-12)


def test_pull_and_torque_batch_equals_single():
    force = np.array([50.0, 80.0, -60.0, 90.0])
    kw = dict(pull_duration=0.4, reaction_time=0.15)
    b = lipsl.predict(pull_force=force, max_torque=9.0, **kw)
    picked = [b[i].liftoff_state for i in range(force.size)]  # before the extras are read
    for i, f in enumerate(force):
        s = lipsl.predict(pull_force=float(f), max_torque=9.0, **kw)
        assert b.feasible[i] == s.feasible
        assert picked[i] == b.liftoff_state[i] == s.liftoff_state  # the lift-off state, exact
        for name in ("step_duration", "step_position", "cost", "peak_torque"):
            np.testing.assert_allclose(getattr(b, name)[i], getattr(s, name), rtol=1e-12)


def test_torque_with_more_than_two_steps_still_refused():
    # two steps under max_torque are planned (tests/test_torque_plan.py); three are not
    with pytest.raises(InputError, match="max_steps > 2"):
        lipsl.predict(1.0, max_torque=9.0, max_steps=3, max_step_length=0.45)


def test_finite_foot_torque_batch_equals_single():
    v0 = np.array([0.5, 0.6, -0.7, 0.9, 1.0])
    kw = dict(cop_front=0.1, cop_back=0.05)
    b = lipsl.predict(v0, max_torque=11.0, **kw)
    assert b.feasible.any() and (~b.feasible).any()
    for i, v in enumerate(v0):
        s = lipsl.predict(float(v), max_torque=11.0, **kw)
        assert b.feasible[i] == s.feasible and b.reason[i] == s.reason
        assert b.extras["landing_in_region"][i] == s.extras["landing_in_region"]
        for name in ("step_duration", "step_position", "cost", "peak_torque"):
            np.testing.assert_allclose(getattr(b, name)[i], getattr(s, name), rtol=1e-12)


# ------------------------------------------------------------- 3D through lipsl.predict
@pytest.mark.parametrize(
    ("state", "factor"),
    [
        (dict(v0=0.3, vy0=-0.25, swing_y0=-0.2), 0.8),
        (dict(v0=0.5, x0=0.02, vy0=-0.3, y0=-0.02, swing_y0=-0.25, swing_vy0=0.1), 0.7),
        (dict(v0=-0.4, vy0=-0.2, swing_y0=-0.15, swing_x0=0.05), 0.9),
    ],
)
def test_predict_3d_torque_limit_matches_brute_force(state, factor):
    free = lipsl.predict(**state)
    tau = factor * free.peak_torque
    p = lipsl.predict(**state, max_torque=tau)
    zx = (state.get("x0", 0.0), state["v0"] / W, state.get("swing_x0", 0.0), 0.0)
    zy = (
        state.get("y0", 0.0),
        state["vy0"] / W,
        state["swing_y0"],
        state.get("swing_vy0", 0.0) / W,
    )
    u = tau / SCALE_TAU

    def total(th):
        return ref_mod.plane_cost(th, u, *zx) + ref_mod.plane_cost(th, u, *zy)

    _, j_ref = ref_mod.global_min(total, LO, HI)
    assert np.isfinite(j_ref) and p.feasible and "max_torque" in p.active_constraints
    assert p.cost <= j_ref * SCALE_J * (1 + 1e-9)
    assert p.cost == pytest.approx(total(W * p.step_duration) * SCALE_J, rel=1e-10)
    assert p.cost == pytest.approx(p.cost_x + p.cost_y, rel=1e-14)
    assert p.peak_torque <= tau * (1 + 1e-12)
    xi_y = (zy[0] + zy[1]) * math.exp(W * p.step_duration)
    assert p.step_position_y == pytest.approx(xi_y, rel=1e-12)
    assert p.capture_point_at_touchdown_y == pytest.approx(xi_y, rel=1e-12)


def test_predict_3d_torque_batch_equals_single():
    vy0 = np.array([-0.1, -0.25, -0.3, -0.5])
    b = lipsl.predict(0.4, vy0=vy0, swing_y0=-0.2, max_torque=9.0)
    assert b.feasible.any()
    for i, v in enumerate(vy0):
        s = lipsl.predict(0.4, vy0=float(v), swing_y0=-0.2, max_torque=9.0)
        assert b.feasible[i] == s.feasible
        for name in ("step_duration", "step_position", "step_position_y", "cost", "cost_y"):
            np.testing.assert_allclose(getattr(b, name)[i], getattr(s, name), rtol=1e-12)
