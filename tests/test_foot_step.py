"""The compiled finite-foot / pull step against brute force, quadrature, solve_ivp and IPOPT.

Independent references: dense grids over (duration, landing point) of exact swing costs
(:func:`lipsl.swing.forced.forced_swing_cost`), bounded scalar minimisation over the landing
point, ``scipy.integrate.quad`` of ``tau^2`` with the pelvis integrated by ``solve_ivp``, and a
CasADi/IPOPT transcription of the pulled minimum-effort swing.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.optimize import minimize_scalar

import lipsl
from lipsl.model.body import Body, LiftoffState
from lipsl.model.perturbation import pull_liftoff
from lipsl.prediction import RESULT_FIELDS
from lipsl.recovery import region_cost as R
from lipsl.recovery.finite_foot import case_params, minimize_step, region_table, solve_steps
from lipsl.swing.forced import forced_swing_cost, solve_pulled_swing

BODY = Body.default()
W = BODY.omega
SCALE = BODY.torque_scale**2 * W**3
FAMILIES = ("optimal", "cubic", "quintic")


def _plane(x0, nu0, s0, sig0, alpha=0.0, a=0.0, b=0.0, lmax=math.inf):
    return (x0, nu0, s0, sig0, alpha, a, b, -lmax, lmax)


def _brute(theta_lo, theta_hi, x0, nu0, s0, sig0, *, rf, rb, lmax, alpha=0.0, tr=0.0,
           family="optimal", touchdown="zero", nt=1201, nx=301, zooms=3):  # fmt: skip
    """Dense grid over (Theta, landing offset) of exact swing costs, zoomed in ``zooms`` times
    around the best grid point (4 spacings wide); returns (Theta, x, Jhat)."""
    xe = x0 + nu0 + alpha * (-math.expm1(-tr))
    t_a, t_b, s_a, s_b = theta_lo, theta_hi, 0.0, 1.0
    for _ in range(zooms + 1):
        th = np.linspace(t_a, t_b, nt)[:, None]
        c = xe * np.exp(th)
        lo, hi = np.maximum(c - rf, -lmax), np.minimum(c + rb, lmax)
        s = np.linspace(s_a, s_b, nx)[None, :]
        x = lo + (hi - lo) * s
        j = forced_swing_cost(th, x0, nu0, s0, sig0, x, alpha, tr, family=family,
                              touchdown=touchdown)  # fmt: skip
        j = np.where(hi >= lo, j, np.inf)
        i, k = np.unravel_index(np.argmin(j), j.shape)
        best = float(th[i, 0]), float(x[i, k]), float(j[i, k])
        dt, ds = (t_b - t_a) / (nt - 1), (s_b - s_a) / (nx - 1)
        t_a, t_b = max(theta_lo, best[0] - 2 * dt), min(theta_hi, best[0] + 2 * dt)
        s_a, s_b = max(0.0, float(s[0, k]) - 2 * ds), min(1.0, float(s[0, k]) + 2 * ds)
        nt, nx = 41, 41
    return best


def test_reduced_cost_is_the_minimum_over_the_landing_interval():
    rng = np.random.default_rng(3)
    for family in FAMILIES:
        for touchdown in ("zero", "free"):
            for it in range(25):
                x0, nu0 = rng.uniform(-0.1, 0.1), rng.uniform(-0.4, 0.4)
                s0, sig0 = rng.uniform(-0.3, 0.3), rng.uniform(-0.2, 0.2)
                alpha = rng.uniform(-0.2, 0.2) if it % 2 else 0.0
                tr = rng.uniform(0.0, 2.0)
                a, b = rng.uniform(0.0, 0.15, 2)
                lmax = math.inf if it % 3 else rng.uniform(0.1, 0.6)
                p = case_params(1, _plane(x0, nu0, s0, sig0, alpha, a, b, lmax), theta_r=tr,
                                family=family, touchdown=touchdown, stance_x=(0, 0))[0]  # fmt: skip
                th = rng.uniform(0.3, 4.0)
                c = (x0 + nu0 + alpha * (-math.expm1(-tr))) * math.exp(th)
                lo, hi = max(c - a, -lmax), min(c + b, lmax)
                j, land = R.plane_landing(th, p, 0)
                if lo > hi:
                    assert j == math.inf
                    continue

                def f(x, th=th, x0=x0, nu0=nu0, s0=s0, sig0=sig0, alpha=alpha, tr=tr, fa=family,
                      td=touchdown):  # fmt: skip
                    return float(forced_swing_cost(th, x0, nu0, s0, sig0, x, alpha, tr,
                                                   family=fa, touchdown=td))  # fmt: skip

                ref = minimize_scalar(f, bounds=(lo, hi), method="bounded",
                                      options={"xatol": 1e-12})  # fmt: skip
                best = min(ref.fun, f(lo), f(hi))
                assert lo - 1e-12 <= land <= hi + 1e-12
                assert j <= best * (1 + 1e-9) + 1e-18
                assert j == pytest.approx(best, rel=1e-8, abs=1e-16)
                assert j == pytest.approx(f(land), rel=1e-12, abs=1e-18)


def test_reduced_cost_derivatives_match_finite_differences():
    rng = np.random.default_rng(4)
    for touchdown in ("zero", "free"):
        for it in range(40):
            plane = _plane(rng.uniform(-0.1, 0.1), rng.uniform(-0.4, 0.4), rng.uniform(-0.3, 0.3),
                           rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2) * (it % 2),
                           *rng.uniform(0.0, 0.15, 2))  # fmt: skip
            p = case_params(1, plane, theta_r=rng.uniform(0, 2), touchdown=touchdown,
                            stance_x=(0, 0))[0]  # fmt: skip
            th = rng.uniform(0.3, 4.0)
            j, d1, d2 = R.region_cost(th, p, 2)
            h = 1e-5
            jp, jm = R.region_value(th + h, p), R.region_value(th - h, p)
            assert j == R.region_value(th, p)
            assert d1 == pytest.approx((jp - jm) / (2 * h), rel=1e-5, abs=1e-6 * (abs(j) + 1e-9))
            # the second derivative jumps where the clipping switches: compare away from it
            jpp, jmm = R.region_value(th + 2 * h, p), R.region_value(th - 2 * h, p)
            fd2 = (jp - 2 * j + jm) / h**2
            if abs(fd2 - (jpp - 2 * j + jmm) / (4 * h * h)) < 1e-3 * (abs(fd2) + abs(j)):
                assert d2 == pytest.approx(fd2, rel=1e-3, abs=1e-3 * abs(j) + 1e-9)


def _hard_cases():
    """(name, state, reach, lmax, duration range [s], alpha, residual pull [s]) of hard kinds."""
    rng = np.random.default_rng(11)
    cases = []
    for i in range(8):  # random general states, wide duration range: several minima in T
        st = (rng.uniform(-0.1, 0.1), rng.uniform(-0.4, 0.4) / W, rng.uniform(-0.3, 0.3),
              rng.uniform(-0.8, 0.8) / W)  # fmt: skip
        cases.append((f"random {i}", st, (0.1, 0.05), math.inf, (0.05, 2.0), 0.0, 0.0))
    # two local minima of J*(T) 0.5 % apart in cost (0.572 s and 0.675 s; found by a random
    # search, checked in test_the_hard_case_has_two_close_minima)
    cases.append(("several minima", (-0.025629086025978798, -0.004229625221414728,
                  -0.22342758810235824, -0.20477924577616843), (0.08, 0.04), math.inf,
                  (0.05, 3.0), 0.0, 0.0))  # fmt: skip
    # the step-length limit binds
    cases.append(("step length", (0.0, 1.0 / W, 0.0, 0.0), (0.1, 0.05), 0.5, (0.2, 1.2), 0.0, 0.0))
    # a pull still acting after lift-off, finite foot
    x0, v0, res = pull_liftoff(100.0, 0.5, 0.15, BODY.body_mass, W)
    alpha = 100.0 / (BODY.body_mass * W * W)
    cases.append(("pull", (float(x0), float(v0) / W, 0.0, 0.0), (0.1, 0.05), math.inf, (0.2, 1.2),
                  alpha, float(res)))  # fmt: skip
    return cases


@pytest.mark.parametrize("case", _hard_cases(), ids=lambda c: c[0])
def test_fast_step_matches_brute_force_over_duration_and_landing(case):
    name, st, (rf, rb), lmax, (t0, t1), alpha, res = case
    lo, hi = W * t0, W * t1
    th, x, j, _ = minimize_step(lo, hi, *st, cop_front=rf, cop_back=rb, max_step_length=lmax,
                                alpha=alpha, theta_r=W * res)  # fmt: skip
    bt, bx, bj = _brute(lo, hi, *st, rf=rf, rb=rb, lmax=lmax, alpha=alpha, tr=W * res)
    assert float(j) <= bj * (1 + 1e-9) + 1e-15
    assert float(j) == pytest.approx(bj, rel=2e-4, abs=1e-12)
    if abs(bj - float(j)) > 1e-6 * bj:  # a distinct optimum, not a near tie
        assert float(th) == pytest.approx(bt, abs=5e-3)
    assert -lmax - 1e-12 <= float(x) <= lmax + 1e-12


def test_the_hard_case_has_two_close_minima():
    name, st, (rf, rb), lmax, (t0, t1), _, _ = next(
        c for c in _hard_cases() if c[0] == "several minima"
    )
    p = case_params(1, _plane(*st, 0.0, rf, rb, lmax), stance_x=(0, 0))[0]
    th = np.linspace(W * t0, W * t1, 3001)
    j = np.array([R.region_value(t, p) for t in th])
    idx = np.flatnonzero((j[1:-1] < j[:-2]) & (j[1:-1] < j[2:])) + 1
    assert len(idx) >= 2
    best = np.sort(j[idx])[:2]
    assert best[1] - best[0] < 0.01 * best[0]


def test_clipping_switching_near_the_optimum():
    """Reach just below / just above the unconstrained landing offset at the optimum."""
    st = (0.02, 0.5 / W, -0.1, 0.3 / W)
    free = minimize_step(W * 0.2, W * 1.2, *st, cop_front=1.0, cop_back=1.0)
    offset = float(free[1] - free[3])  # the landing the swing prefers, relative to xi(T)
    assert abs(offset) > 1e-3
    for factor in (0.999, 1.0, 1.001):
        reach = abs(offset) * factor
        rf, rb = (reach, 0.0) if offset < 0 else (0.0, reach)
        th, x, j, xi = minimize_step(W * 0.2, W * 1.2, *st, cop_front=rf, cop_back=rb)
        bt, bx, bj = _brute(W * 0.2, W * 1.2, *st, rf=rf, rb=rb, lmax=math.inf)
        assert float(j) <= bj * (1 + 1e-9)
        assert float(j) == pytest.approx(bj, rel=1e-4)
        assert -rf - 1e-12 <= float(x - xi) <= rb + 1e-12


def test_no_step_at_the_edge_of_the_cop_range_and_just_beyond():
    rf, rb = 0.1, 0.05
    edge = lipsl.predict(rf * W, cop_front=rf, cop_back=rb)  # xi0 = rf exactly
    assert not edge.step_needed and edge.feasible and edge.cost == 0.0
    back = lipsl.predict(-rb * W, cop_front=rf, cop_back=rb)
    assert not back.step_needed
    beyond = lipsl.predict(rf * W * (1 + 1e-6), cop_front=rf, cop_back=rb)
    assert beyond.step_needed and beyond.feasible
    # the feet start together: even a step just beyond the reach moves the foot forward
    bt, bx, bj = _brute(W * 0.2, W * 1.2, 0.0, rf * (1 + 1e-6), 0.0, 0.0, rf=rf, rb=rb,
                        lmax=math.inf)  # fmt: skip
    assert beyond.cost <= bj * SCALE * (1 + 1e-9)
    assert beyond.cost == pytest.approx(bj * SCALE, rel=1e-4)
    assert beyond.landing_in_region == "back edge"


def test_pulled_swing_cost_is_the_quadrature_of_its_torque_and_it_lands():
    """quad of tau^2, with the pelvis from solve_ivp of the forced LIPM and the foot replayed."""
    force, dur, react = 90.0, 0.45, 0.15
    x0, v0, res = pull_liftoff(force, dur, react, BODY.body_mass, W)
    lo = LiftoffState(float(x0), float(v0), 0.05, 0.1)
    acc = force / BODY.body_mass
    for family in FAMILIES:
        for touchdown in ("zero", "free"):
            for t_end in (0.2, 0.6):  # touchdown while the pull acts, and after it
                sw = solve_pulled_swing(BODY, lo, t_end, 0.5, pull_force=force,
                                        pull_residual=float(res), trajectory=family,
                                        touchdown_velocity=touchdown)  # fmt: skip
                cost = quad(lambda t, sw=sw: float(sw.torque(t)) ** 2, 0, t_end,
                            points=[min(res, t_end)], limit=200, epsrel=1e-12)[0]  # fmt: skip
                assert sw.cost == pytest.approx(cost, rel=1e-9)

                def rhs(t, z, sw=sw):
                    xs, vs, xp, vp = z
                    tau = float(sw.torque(t))
                    a_p = W * W * xp + (acc if t < res else 0.0)
                    return [vs, W * W * (xp - xs) + tau / BODY.torque_scale, vp, a_p]

                sol = solve_ivp(rhs, [0, t_end], [0.05, 0.1, float(x0), float(v0)],
                                rtol=1e-11, atol=1e-13, max_step=min(res, t_end) / 20)  # fmt: skip
                assert sol.y[0, -1] == pytest.approx(0.5, abs=1e-7)
                if touchdown == "zero":
                    assert sol.y[1, -1] == pytest.approx(0.0, abs=1e-6)


def test_pulled_step_is_the_global_minimum_over_duration():
    for force, dur, react in ((100.0, 0.5, 0.15), (-70.0, 0.8, 0.1), (60.0, 0.3, 0.25)):
        p = lipsl.predict(pull_force=force, pull_duration=dur, reaction_time=react)
        x0, v0, res = pull_liftoff(force, dur, react, BODY.body_mass, W)
        alpha = force / (BODY.body_mass * W * W)
        t = np.linspace(0.2, 1.2, 20001)
        xe = float(x0) + float(v0) / W + alpha * (-math.expm1(-W * float(res)))
        j = SCALE * forced_swing_cost(W * t, float(x0), float(v0) / W, 0.0, 0.0,
                                      xe * np.exp(W * t), alpha, W * float(res))  # fmt: skip
        assert p.cost <= j.min() * (1 + 1e-9)
        assert p.cost == pytest.approx(j.min(), rel=1e-6)
        assert p.step_duration == pytest.approx(t[np.argmin(j)], abs=1e-4)


def test_single_calls_equal_the_batch():
    rng = np.random.default_rng(5)
    n = 40
    kw = {"v0": rng.uniform(-1, 1, n), "x0": rng.uniform(-0.05, 0.05, n),
          "swing_x0": rng.uniform(-0.2, 0.2, n), "swing_v0": rng.uniform(-0.5, 0.5, n),
          "vy0": rng.uniform(-0.3, 0.3, n), "swing_y0": rng.uniform(-0.25, -0.1, n),
          "cop_front": 0.1, "cop_back": 0.05, "cop_medial": 0.02, "cop_lateral": 0.04,
          "max_step_length": 0.6, "min_step_width": 0.05}  # fmt: skip
    batch = lipsl.predict(**kw)
    for i in range(n):
        one = lipsl.predict(**{k: (v[i] if np.ndim(v) else v) for k, v in kw.items()})
        for f in ("step_duration", "step_position", "step_position_y", "cost", "peak_torque"):
            np.testing.assert_array_equal(getattr(one, f), getattr(batch, f)[i], err_msg=f)
        assert one.active_constraints == batch.active_constraints[i]
    pulls = lipsl.predict(
        pull_force=np.array([60.0, 90.0]), pull_force_y=np.array([-30.0, 20.0]),
        pull_duration=0.5, reaction_time=0.15, swing_y0=-0.2, cop_front=0.1,
    )  # fmt: skip
    for i, (fx, fy) in enumerate(((60.0, -30.0), (90.0, 20.0))):
        one = lipsl.predict(pull_force=fx, pull_force_y=fy, pull_duration=0.5,
                            reaction_time=0.15, swing_y0=-0.2, cop_front=0.1)  # fmt: skip
        assert one.feasible
        assert one.cost == pulls.cost[i] and one.step_position_y == pulls.step_position_y[i]


PULL_RECT = dict(pull_duration=0.4, reaction_time=0.15, pull_onset=0.3, cop_front=0.1,
                 cop_back=0.05, cop_medial=0.02, cop_lateral=0.04)  # fmt: skip


@pytest.mark.parametrize("lateral", [True, False])
def test_pull_batch_records_equal_single_calls(lateral):
    """A batch of pulls keeps its lift-off states as columns and writes each case's dictionary
    out when asked for; every way of reading a case (records, indexing, the extras, before and
    after they are written out) gives the JSON of the case called alone, whose lift-off state
    the single-case path builds from floats: no-step and infeasible cases included."""
    force = np.array([1.0, 2.0, 40.0, 80.0, 120.0, 160.0, 250.0])
    kw = dict(PULL_RECT, max_step_length=0.5)
    if lateral:
        kw.update(pull_force_y=np.array([-0.5, 1.0, -20.0, -40.0, 30.0, 80.0, -125.0]),
                  swing_y0=-0.2, min_step_width=0.05)  # fmt: skip
    else:
        kw = {k: v for k, v in kw.items() if k not in ("cop_medial", "cop_lateral")}
    batch = lipsl.predict(pull_force=force, **kw)
    assert not batch.step_needed.all() and not batch.feasible.all()
    assert np.isnan(batch.step_duration[batch.step_needed]).any()
    records = batch.records()  # the extras not yet written out
    picked = [batch[i].to_dict() for i in range(force.size)]
    lift = batch.extras["liftoff_state"]  # written out now
    assert lift.dtype == object and lift.shape == force.shape and batch.liftoff_state is lift
    keys = ["x0", "v0", "y0", "vy0", "time", "pull_residual"] if lateral else None
    for i, f in enumerate(force):
        one = lipsl.predict(pull_force=float(f), **{k: v[i] if np.ndim(v) else v
                                                    for k, v in kw.items()})  # fmt: skip
        want = json.dumps(one.to_dict())
        assert json.dumps(records[i]) == json.dumps(picked[i]) == want
        assert json.dumps(batch[i].to_dict()) == want  # from the written-out dictionaries
        assert lift[i] == one.liftoff_state and list(lift[i]) == list(one.liftoff_state)
        assert keys is None or list(lift[i]) == keys
        assert lift[i]["time"] == pytest.approx(0.45, abs=1e-15)  # onset + reaction time
    assert json.dumps(batch[2:5].records()) == json.dumps(records[2:5])


def test_no_lateral_input_gives_the_sagittal_numbers():
    v0 = np.linspace(-0.9, 0.9, 9)
    base = lipsl.predict(v0, cop_front=0.1, cop_back=0.05, max_step_length=0.55)
    rect = lipsl.predict(v0, cop_front=0.1, cop_back=0.05, max_step_length=0.55,
                         cop_medial=0.03, cop_lateral=0.05)  # fmt: skip
    for f in ("step_duration", "step_position", "cost", "peak_torque", "landing_offset"):
        np.testing.assert_array_equal(getattr(rect, f), getattr(base, f))
    np.testing.assert_array_equal(rect.cost_y[rect.step_needed], 0.0)
    kw = {"pull_force": 80.0, "pull_duration": 0.4, "reaction_time": 0.15, "cop_front": 0.1}
    a, b = lipsl.predict(**kw), lipsl.predict(**kw, pull_force_y=0.0)
    assert (a.step_duration, a.step_position, a.cost) == (b.step_duration, b.step_position, b.cost)


def test_zero_reach_is_the_point_foot_core():
    v0 = np.linspace(-0.9, 0.9, 7)
    for family in FAMILIES:
        p = lipsl.predict(v0, trajectory=family)
        q = lipsl.predict(v0, trajectory=family, cop_front=0.0, cop_back=0.0)
        np.testing.assert_allclose(q.cost, p.cost, rtol=1e-10)
        np.testing.assert_allclose(q.step_duration, p.step_duration, rtol=1e-6)


def _brute_3d(kw, nt=801, nx=121):
    """Brute force of the 3D rectangle: dense T grid, each plane's landing on a dense grid."""
    w = W
    th = np.linspace(w * kw["min_duration"], w * kw["max_duration"], nt)[:, None]
    s = np.linspace(0.0, 1.0, nx)[None, :]
    total = 0.0
    for x0, v0, s0, sv0, a, b, low, high in kw["planes"]:
        c = (x0 + v0 / w) * np.exp(th)
        lo, hi = np.maximum(c - a, low), np.minimum(c + b, high)
        x = lo + (hi - lo) * s
        j = forced_swing_cost(th, x0, v0 / w, s0, sv0 / w, x, 0.0, 0.0)
        j = np.where(hi >= lo, j, np.inf)
        total = total + j.min(axis=1)
    i = int(np.argmin(total))
    return float(th[i, 0] / w), float(total[i] * SCALE)


def test_cop_rectangle_3d_matches_brute_force():
    rng = np.random.default_rng(8)
    for _ in range(6):
        v0, vy0 = rng.uniform(0.2, 0.8), rng.uniform(-0.4, 0.1)
        sx, sy = rng.uniform(-0.2, 0.2), rng.uniform(-0.25, -0.12)
        rf, rb, rm, rl = 0.1, 0.05, 0.02, 0.04
        wmin = 0.05
        p = lipsl.predict(v0, vy0=vy0, swing_x0=sx, swing_y0=sy, cop_front=rf, cop_back=rb,
                          cop_medial=rm, cop_lateral=rl, min_step_width=wmin)  # fmt: skip
        planes = [(0.0, v0, sx, 0.0, rf, rb, -math.inf, math.inf),
                  (0.0, vy0, sy, 0.0, rm, rl, -math.inf, -wmin)]  # fmt: skip
        t, j = _brute_3d({"planes": planes, "min_duration": 0.2, "max_duration": 1.2})
        if not p.feasible:
            assert j == math.inf
            continue
        assert p.cost <= j * (1 + 1e-9)
        assert p.cost == pytest.approx(j, rel=5e-4)
        assert p.step_position_y <= -wmin + 1e-12
        assert p.cost == pytest.approx(p.cost_x + p.cost_y, rel=1e-14)
        off = p.step_position_y - p.capture_point_at_touchdown_y
        assert -rm - 1e-12 <= off <= rl + 1e-12  # right foot: [xi_y - medial, xi_y + lateral]


def test_stance_side_capture_point_needs_the_new_foots_medial_reach():
    # a push toward the stance leg (left stance, right swing foot, vy0 > 0)
    kw = {"v0": 0.4, "vy0": 0.03, "swing_y0": -0.2, "min_step_width": 0.02, "cop_front": 0.1}
    p = lipsl.predict(**kw)
    assert not p.feasible and "min_step_width" in p.active_constraints
    # the stance foot's lateral reach does not help after touchdown: still infeasible
    assert not lipsl.predict(**kw, cop_lateral=0.05).feasible
    # the new right foot reaching 0.05 m medially (+y) captures it, with a short enough step
    q = lipsl.predict(**kw, cop_medial=0.05)
    assert q.feasible and q.step_needed and q.step_position_y <= -0.02 + 1e-12
    off = q.step_position_y - q.capture_point_at_touchdown_y
    assert -0.05 - 1e-12 <= off <= 1e-12
    xi_y = 0.03 / W * math.exp(W * q.step_duration)
    assert q.capture_point_at_touchdown_y == pytest.approx(xi_y, rel=1e-12)
    assert xi_y - 0.05 <= -0.02 + 1e-12


def test_lateral_pull_liftoff_and_step():
    force, force_y, dur, react = 80.0, -50.0, 0.45, 0.15
    p = lipsl.predict(pull_force=force, pull_force_y=force_y, pull_duration=dur,
                      reaction_time=react, swing_y0=-0.2, cop_front=0.1, cop_back=0.05,
                      cop_medial=0.02, cop_lateral=0.04)  # fmt: skip
    st = p.liftoff_state
    acc = force_y / BODY.body_mass
    sol = solve_ivp(lambda t, z: [z[1], W * W * z[0] + (acc if t < dur else 0.0)], [0, react],
                    [0.0, 0.0], rtol=1e-12, atol=1e-14, max_step=1e-3)  # fmt: skip
    assert st["y0"] == pytest.approx(sol.y[0, -1], rel=1e-8, abs=1e-12)
    assert st["vy0"] == pytest.approx(sol.y[1, -1], rel=1e-8)
    # brute force over T of the two planes, each with its own clipped landing
    res = st["pull_residual"]
    tr = W * res
    t = np.linspace(0.2, 1.2, 801)[:, None]
    s = np.linspace(0, 1, 121)[None, :]
    total = 0.0
    for x0, v0, s0, f, a, b in ((st["x0"], st["v0"], 0.0, force, 0.1, 0.05),
                                (st["y0"], st["vy0"], -0.2, force_y, 0.02, 0.04)):  # fmt: skip
        alpha = f / (BODY.body_mass * W * W)
        c = (x0 + v0 / W + alpha * (-math.expm1(-tr))) * np.exp(W * t)
        x = (c - a) + (a + b) * s
        total = total + forced_swing_cost(W * t, x0, v0 / W, s0, 0.0, x, alpha, tr).min(axis=1)
    j = float(total.min()) * SCALE
    assert p.cost <= j * (1 + 1e-9)
    assert p.cost == pytest.approx(j, rel=5e-4)


def _ipopt_pulled(duration, landing, x0, v0, s0, sv0, acc, residual, n=120):
    """IPOPT on piecewise-linear torques, exact per-interval maps of the pulled system."""
    ca = pytest.importorskip("casadi")
    from scipy.linalg import expm

    mz = BODY.torque_scale

    def maps(h, pull):
        a = np.zeros((7, 7))  # x_sw, v_sw, x_p, v_p, tau, dtau, acc
        a[0, 1] = 1.0
        a[1, 0], a[1, 2], a[1, 4] = -(W**2), W**2, 1.0 / mz
        a[2, 3] = 1.0
        a[3, 2], a[3, 6] = W**2, 1.0 if pull else 0.0
        a[4, 5] = 1.0
        e = expm(a * h)
        return e[:4, :4], e[:4, 4], e[:4, 5], e[:4, 6]

    t_on = min(residual, duration)
    n1 = max(int(round(n * t_on / duration)), 1) if t_on > 0 else 0
    nodes = [
        *(np.linspace(0, t_on, n1 + 1)[:-1] if n1 else []),
        *np.linspace(t_on, duration, n - n1 + 1),
    ]
    opti = ca.Opti()
    z = opti.variable(4, n + 1)
    tau = opti.variable(n + 1)
    opti.subject_to(z[:, 0] == ca.DM([s0, sv0, x0, v0]))
    cost = 0
    for k in range(n):
        h = nodes[k + 1] - nodes[k]
        phi, g0, g1, ga = maps(h, nodes[k] < t_on - 1e-15)
        ramp = (tau[k + 1] - tau[k]) / h
        opti.subject_to(z[:, k + 1] == ca.DM(phi) @ z[:, k] + ca.DM(g0) * tau[k]
                        + ca.DM(g1) * ramp + ca.DM(ga) * acc)  # fmt: skip
        cost += h / 3 * (tau[k] ** 2 + tau[k] * tau[k + 1] + tau[k + 1] ** 2)
    opti.subject_to(z[0, n] == landing)
    opti.subject_to(z[1, n] == 0)
    opti.minimize(cost)
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes"})
    return float(opti.solve().value(cost))


@pytest.mark.parametrize("duration", [0.25, 0.55])
def test_pulled_optimal_swing_cost_equals_ipopt(duration):
    pytest.importorskip("casadi")
    force, res = 90.0, 0.3
    x0, v0, s0, sv0, landing = 0.01, 0.15, 0.05, 0.1, 0.45
    sw = solve_pulled_swing(BODY, LiftoffState(x0, v0, s0, sv0), duration, landing,
                            pull_force=force, pull_residual=res)  # fmt: skip
    ref = _ipopt_pulled(duration, landing, x0, v0, s0, sv0, force / BODY.body_mass, res)
    assert sw.cost <= ref * (1 + 1e-9)
    assert sw.cost == pytest.approx(ref, rel=1e-4)


def test_solve_steps_rows_are_independent_of_the_batch():
    rng = np.random.default_rng(2)
    n = 64
    plane = _plane(rng.uniform(-0.1, 0.1, n), rng.uniform(-0.3, 0.3, n), rng.uniform(-0.3, 0.3, n),
                   rng.uniform(-0.2, 0.2, n), 0.0, 0.1, 0.05)  # fmt: skip
    p = case_params(n, plane, stance_x=(-0.05, 0.1))
    lo, hi = np.full(n, 0.65), np.full(n, 3.9)
    full = solve_steps(p, lo, hi)
    for i in (0, 17, 63):
        np.testing.assert_array_equal(solve_steps(p[i : i + 1], lo[:1], hi[:1])[0], full[i])


def test_cli_takes_the_rectangle_and_the_lateral_pull(capsys):
    import json

    from lipsl.cli import main

    code = main(["predict", "--pull-force", "80", "--pull-force-y", "-40", "--pull-duration",
                 "0.4", "--reaction-time", "0.15", "--cop-front", "0.1", "--cop-medial", "0.02",
                 "--cop-lateral", "0.04", "--json"])  # fmt: skip
    assert code == 0
    d = json.loads(capsys.readouterr().out)
    ref = lipsl.predict(pull_force=80.0, pull_force_y=-40.0, pull_duration=0.4, reaction_time=0.15,
                        cop_front=0.1, cop_medial=0.02, cop_lateral=0.04)  # fmt: skip
    assert d["step_position_y"] == ref.step_position_y < 0
    assert d["liftoff_state"]["vy0"] == ref.liftoff_state["vy0"] < 0
    assert d["landing_in_region_y"] in ("interior", "right edge", "left edge")
    assert main(["predict", "--v0", "0.6", "--cop-front", "0.1", "--cop-lateral", "-1"]) == 2
    assert "cop-lateral" in capsys.readouterr().err


def test_grid_pieces_of_the_pull_response_and_region_grid_are_bit_for_bit():
    """The pull's response on the grid (pieces, tabulated series, a unit response scaled per
    plane) equals ``pull_response_row`` at every grid point, and ``region_grid`` equals
    ``region_cost`` there (across the series/closed-form and pull-end cuts), bit for bit."""
    from lipsl.step.search import GRID_STEP
    from lipsl.swing.pull_response import pull_constants, pull_response_row, unit_grid_response

    tab = region_table()
    rng = np.random.default_rng(21)
    for it in range(60):
        tr = [0.01, 0.8, 1.999, 2.0, 3.3, 6.0][it % 6] if it < 12 else rng.uniform(0.0, 4.0)
        k0, m = int(rng.integers(1, 30)), int(rng.integers(1, 90))  # Theta = 0: never searched
        alpha = rng.uniform(-0.3, 0.3)
        unit = unit_grid_response(tab, R.G_ROW, k0, m, tr, pull_constants(tr))
        for i in range(m):
            t = tab[0, k0 + i]
            y, dy = pull_response_row(t, math.cos(t), math.sin(t), math.exp(t), alpha, tr,
                                      pull_constants(tr))  # fmt: skip
            assert (alpha * unit[0, i], alpha * unit[1, i]) == (y, dy)
        x = _plane(rng.uniform(-0.1, 0.1), rng.uniform(-0.4, 0.4), rng.uniform(-0.3, 0.3),
                   rng.uniform(-0.2, 0.2), alpha, *rng.uniform(0.0, 0.15, 2))  # fmt: skip
        y_plane = _plane(rng.uniform(-0.1, 0.1), rng.uniform(-0.4, 0.4), -0.2, 0.0,
                         rng.uniform(-0.3, 0.3) * (it % 3 != 0), 0.02, 0.04)  # fmt: skip
        p = case_params(1, x, y_plane if it % 2 else None, theta_r=tr, stance_x=(0, 0),
                        stance_y=(0, 0) if it % 2 else None,
                        touchdown="free" if it % 4 == 3 else "zero")[0]  # fmt: skip
        out = np.empty(m)
        R.region_grid(p, tab, k0, m, out)
        ref = np.array([R.region_cost((k0 + i) * GRID_STEP, p, 0)[0] for i in range(m)])
        np.testing.assert_array_equal(out, ref)


def _pull_batch(n, full):
    """A lateral pull on a CoP rectangle, ``n`` random cases; ``full``: scalars as arrays."""
    rng = np.random.default_rng(11)
    f = rng.uniform(-120.0, 120.0, n)
    kw = dict(pull_force=f, pull_force_y=-0.5 * f, pull_duration=0.4, reaction_time=0.15,
              swing_y0=-0.2, cop_front=0.1, cop_back=0.05, cop_medial=0.02, cop_lateral=0.04,
              pelvis_height=rng.uniform(0.8, 1.0, n), max_step_length=0.5)  # fmt: skip
    return {k: np.full(n, v) if full and np.ndim(v) == 0 else v for k, v in kw.items()}


def _same_bits(p, q):
    for name in (*RESULT_FIELDS, "step_position_y", "cost_x", "cost_y"):
        a, b = (np.asarray(getattr(r, name), dtype=object).ravel() for r in (p, q))
        assert all(x == y or x != x and y != y for x, y in zip(a, b, strict=True)), name
    assert p.extras.keys() == q.extras.keys()
    for name in p.extras:
        a, b = (np.asarray(r.extras[name], dtype=object).ravel() for r in (p, q))
        assert all(x == y or x != x and y != y for x, y in zip(a, b, strict=True)), name
    assert json.dumps(p.records(), default=str) == json.dumps(q.records(), default=str)


def test_pull_batch_does_not_depend_on_the_thread_count_or_the_blocks(monkeypatch):
    """The batch runs block by block in threads (case array, solve, fields): the same answer
    bit for bit with one thread or two, with scalar inputs given once or per case, and each
    case as a batch of one (blocks of 4096 cases; 9000 cases end in a partial block)."""
    n = 9000
    monkeypatch.setenv("LIPSL_NUM_THREADS", "1")
    one = lipsl.predict(**_pull_batch(n, full=False))
    monkeypatch.setenv("LIPSL_NUM_THREADS", "2")
    two = lipsl.predict(**_pull_batch(n, full=False))
    full = lipsl.predict(**_pull_batch(n, full=True))
    _same_bits(one, two)
    _same_bits(two, full)
    assert np.any(~two.step_needed) and np.any(two.step_needed)  # no-step cases among them
    for i in (0, 4095, 4096, 8999):
        alone = lipsl.predict(
            **{k: v[i : i + 1] if np.ndim(v) else v for k, v in _pull_batch(n, False).items()}
        )
        _same_bits(two[i : i + 1], alone)
