"""Multi-step recovery: plans against a general-purpose optimiser over all plan variables."""

import math

import numpy as np
import pytest
from scipy.optimize import differential_evolution, minimize

import lipsl
from lipsl.model.body import Body
from lipsl.model.lipm import capture_point, pelvis_state
from lipsl.swing.solution import swing_cost

BODY = Body.default()
W = BODY.omega
T_MIN, T_MAX = 0.2, 1.2


def _chain(v0, durations, landings, rf=0.0, rb=0.0):
    """Independent evaluation of plans with the core's cost and the LIPM of seed Eq. 8.

    ``durations`` [s] and ``landings`` (intermediate landing points and, with a finite foot,
    the offset of the last landing from the capture point) may carry a trailing population
    axis. Returns the total cost, the landing points and the capture point at the last
    touchdown (positions from the initial stance foot).
    """
    durations = np.asarray(durations, float)
    landings = np.asarray(landings, float)
    n = durations.shape[0]
    shape = durations.shape[1:]
    stance, swing = np.zeros(shape), np.zeros(shape)
    xp, vp, sv = np.zeros(shape), np.full(shape, v0), np.zeros(shape)
    total, points = np.zeros(shape), []
    scale = BODY.torque_scale**2 * W**3
    for k in range(n):
        t = durations[k]
        x_loc = xp - stance
        xi = stance + capture_point(t, x_loc, vp, W)
        land = landings[k] if k < n - 1 else xi + (landings[-1] if rf + rb > 0 else 0.0)
        total = total + scale * swing_cost(
            W * t, x_loc, vp / W, swing - stance, sv / W, land - stance
        )
        x_end, vp = pelvis_state(t, x_loc, vp, W)
        xp = x_end + stance
        swing, sv, stance = stance, np.zeros(shape), land
        points.append(land)
    return total, np.array(points), xi


def _reference(v0, n, lmax, rf=0.0, rb=0.0):
    foot = rf + rb > 0
    nz = n if foot else n - 1

    def violation(x):
        _, pts, _ = _chain(v0, x[:n], x[n:], rf, rb)
        d = np.abs(np.diff(np.concatenate([np.zeros((1,) + pts.shape[1:]), pts]), axis=0))
        return np.max(d, axis=0) - lmax

    def penalised(x):
        return _chain(v0, x[:n], x[n:], rf, rb)[0] + 1e5 * np.maximum(0.0, violation(x))

    bounds = [(T_MIN, T_MAX)] * n + [(-n * lmax, n * lmax)] * (nz - foot) + [(-rf, rb)] * foot
    de = differential_evolution(
        penalised,
        bounds,
        seed=3,
        tol=1e-10,
        maxiter=600,
        popsize=40,
        polish=False,
        vectorized=True,
        updating="deferred",
    )
    pol = minimize(
        lambda x: float(_chain(v0, x[:n], x[n:], rf, rb)[0]),
        de.x,
        method="SLSQP",
        bounds=bounds,
        constraints=[{"type": "ineq", "fun": lambda x: -float(violation(x))}],
        options={"ftol": 1e-14, "maxiter": 300},
    )
    if pol.success and violation(pol.x) <= 1e-9 and pol.fun <= de.fun:
        return pol.x, pol.fun
    return de.x, de.fun


@pytest.mark.parametrize(("v0", "lmax", "rf", "rb"), [(1.0, 0.45, 0.0, 0.0), (1.3, 0.5, 0.1, 0.05)])
def test_two_step_plan_matches_a_general_optimiser(v0, lmax, rf, rb):
    kw = {"cop_front": rf, "cop_back": rb} if rf + rb else {}
    single = lipsl.predict(v0, max_step_length=lmax, **kw)
    assert not single.feasible
    p = lipsl.predict(v0, max_step_length=lmax, max_steps=2, **kw)
    assert p.feasible and p.n_steps == 2 and len(p.steps) == 2
    x, j = _reference(v0, 2, lmax, rf, rb)
    assert p.cost <= j * (1 + 1e-6)
    assert p.cost == pytest.approx(j, rel=1e-4)
    durations = [s["step_duration"] for s in p.steps]
    np.testing.assert_allclose(durations, x[:2], atol=5e-3)
    # the plan, re-evaluated independently, meets every constraint and captures
    z = [p.steps[0]["step_position"]]
    if rf + rb:
        z.append(p.landing_offset)
    total, pts, xi = _chain(v0, durations, z, rf, rb)
    total, pts, xi = float(total), [float(v) for v in pts], float(xi)
    assert total == pytest.approx(p.cost, rel=1e-9)
    assert sum(s["cost"] for s in p.steps) == pytest.approx(p.cost, rel=1e-12)
    np.testing.assert_allclose(pts, [s["step_position"] for s in p.steps], atol=1e-9)
    assert np.all(np.abs(np.diff(np.concatenate([[0.0], pts]))) <= lmax + 1e-9)
    assert all(T_MIN - 1e-12 <= t <= T_MAX + 1e-12 for t in durations)
    assert xi - rf - 1e-9 <= pts[-1] <= xi + rb + 1e-9
    assert p.step_duration == durations[0] and p.step_position == pts[0]


def test_three_steps_when_two_cannot_capture():
    v0, lmax = 1.5, 0.5
    two = lipsl.predict(v0, max_step_length=lmax, max_steps=2)
    assert not two.feasible and "2 steps" in two.reason and two.to_dict()["cost"] is None
    three = lipsl.predict(v0, max_step_length=lmax, max_steps=3)
    assert three.feasible and three.n_steps == 3
    durations = [s["step_duration"] for s in three.steps]
    pts = [s["step_position"] for s in three.steps]
    total, ref_pts, xi = (np.asarray(v, float) for v in _chain(v0, durations, pts[:2]))
    assert total == pytest.approx(three.cost, rel=1e-9)
    assert ref_pts[-1] == pytest.approx(xi, abs=1e-9)
    assert np.all(np.abs(np.diff(np.concatenate([[0.0], pts]))) <= lmax + 1e-9)


def test_fewest_steps_and_single_step_unchanged():
    p = lipsl.predict(0.5, max_step_length=0.8, max_steps=3)
    q = lipsl.predict(0.5, max_step_length=0.8)
    assert p.n_steps == 1 and len(p.steps) == 1
    assert p.cost == pytest.approx(q.cost) and p.steps[0]["step_position"] == pytest.approx(
        q.step_position
    )
    d = p.to_dict()
    assert set(d["steps"][0]) >= {"step_duration", "step_position", "cost"}
    assert d["inputs"]["max_steps"] == 3
    none = lipsl.predict(0.0, max_steps=2)
    assert not none.step_needed and none.n_steps == 0 and none.steps == []


def test_backward_two_step_plan_mirrors_forward():
    f = lipsl.predict(1.0, max_step_length=0.45, max_steps=2)
    b = lipsl.predict(-1.0, max_step_length=0.45, max_steps=2)
    assert b.cost == pytest.approx(f.cost, rel=1e-6)
    assert [s["step_position"] for s in b.steps] == pytest.approx(
        [-s["step_position"] for s in f.steps], abs=1e-6
    )


def test_batch_mixes_one_and_two_step_answers():
    p = lipsl.predict(np.array([0.3, 1.0, 4.0]), max_step_length=0.45, max_steps=2)
    assert list(p.n_steps) == [1, 2, 1]
    assert list(p.feasible) == [True, True, False]
    recs = p.records()
    assert recs[2]["cost"] is None and "not capturable" in recs[2]["reason"]
    assert math.isfinite(recs[1]["cost"]) and len(recs[1]["steps"]) == 2


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"max_steps": 0}, "max_steps"),
        ({"max_steps": 2.5}, "max_steps"),
        ({"max_steps": 3, "max_torque": 20.0}, "max_torque"),  # two steps are planned
    ],
)
def test_bad_multistep_input_names_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        lipsl.predict(0.4, **kwargs)


def test_two_step_plan_under_a_long_pull_matches_solve_ivp():
    """A pull acting through both swings: simulate pelvis, stance switch and swing feet."""
    from scipy.integrate import solve_ivp

    from lipsl.model.body import LiftoffState
    from lipsl.swing.forced import solve_pulled_swing

    force, dur, react, lmax = 120.0, 0.9, 0.1, 0.4
    p = lipsl.predict(
        pull_force=force, pull_duration=dur, reaction_time=react, max_step_length=lmax, max_steps=2
    )
    assert p.feasible and p.n_steps == 2
    (t1, p1), (t2, p2) = ((s["step_duration"], s["step_position"]) for s in p.steps)
    acc = force / BODY.body_mass
    res = p.liftoff_state["pull_residual"]
    x0, v0 = p.liftoff_state["x0"], p.liftoff_state["v0"]
    # step 1 about the initial stance foot
    sw1 = solve_pulled_swing(
        BODY, LiftoffState(x0, v0), t1, p1, pull_force=force, pull_residual=res
    )

    def run(sw, stance, y0, t_end, t_force):
        def rhs(t, y):
            push = acc if t < t_force else 0.0
            tau = float(sw.torque(t))
            return [
                y[1],
                W * W * (y[0] - stance) + push,
                y[3],
                W * W * (y[0] - y[2]) + tau / BODY.torque_scale,
            ]

        return solve_ivp(rhs, [0, t_end], y0, rtol=1e-11, atol=1e-13, max_step=2e-3).y[:, -1]

    y = run(sw1, 0.0, [x0, v0, 0.0, 0.0], t1, res)
    assert y[2] == pytest.approx(p1, abs=1e-7) and y[3] == pytest.approx(0.0, abs=1e-6)
    # step 2 about the new stance foot p1, swing foot from the old stance foot at rest
    lo2 = LiftoffState(y[0] - p1, y[1], -p1, 0.0)
    sw2 = solve_pulled_swing(
        BODY, lo2, t2, p2 - p1, pull_force=force, pull_residual=max(res - t1, 0.0)
    )
    y2 = run(sw2, 0.0, [y[0] - p1, y[1], -p1, 0.0], t2, max(res - t1, 0.0))
    assert y2[2] + p1 == pytest.approx(p2, abs=1e-7)
    assert sw1.cost + sw2.cost == pytest.approx(p.cost, rel=1e-7)
    # capture on the last foot once the pull is over
    rem = max(res - t1 - t2, 0.0)
    s = [y2[0] + p1 - p2, y2[1]]
    if rem > 0:
        s = solve_ivp(
            lambda t, q: [q[1], W * W * q[0] + acc], [0, rem], s, rtol=1e-12, atol=1e-14
        ).y[:, -1]
    assert s[0] + s[1] / W == pytest.approx(0.0, abs=1e-6)
    assert abs(p1) <= lmax + 1e-9 and abs(p2 - p1) <= lmax + 1e-9


def test_fixed_two_step_plan_with_interior_optimum_matches_a_general_optimiser():
    from lipsl.recovery.multistep import recovery_plan

    plan = recovery_plan(2, 0.5, max_step_length=0.8)
    assert plan.feasible and plan.positions[0] < 0.8 - 1e-4  # first landing interior
    x, j = _reference(0.5, 2, 0.8)
    assert plan.cost <= j * (1 + 1e-8)
    assert plan.cost == pytest.approx(j, rel=1e-7)
    np.testing.assert_allclose(plan.durations, x[:2], atol=1e-4)
    assert plan.positions[0] == pytest.approx(x[2], abs=1e-4)
    with pytest.raises(ValueError, match="n_steps"):
        recovery_plan(0, 0.5)


def test_frontal_two_step_plan_through_predict():
    """A push toward the stance leg: one step cannot capture; two alternating steps can."""
    from lipsl.recovery.multistep import lateral_inputs, plan_steps

    kw = {"vy0": 0.35, "swing_y0": -0.2, "min_step_width": 0.05, "max_step_width": 0.5}
    one = lipsl.predict(0.3, **kw)
    assert not one.feasible and "min_step_width" in one.active_constraints
    p = lipsl.predict(0.3, **kw, max_steps=2)
    assert p.feasible and p.n_steps == 2
    ys = [s["step_position_y"] for s in p.steps]
    assert ys[0] <= -0.05 + 1e-9  # the right foot to its own side
    assert 0.05 - 1e-9 <= ys[1] - ys[0] <= 0.5 + 1e-9  # then the left foot, to the left
    assert ys[1] == pytest.approx(p.capture_point_at_touchdown_y, abs=1e-9)
    assert p.cost == pytest.approx(p.cost_x + p.cost_y, rel=1e-12)
    assert p.step_position_y == ys[0] and p.step_duration == p.steps[0]["step_duration"]
    # the same plan from the planner's dimensionless inputs
    plan = plan_steps(
        2,
        (0.0, 0.3 / W, 0.0, 0.0),
        theta_bounds=(W * T_MIN, W * T_MAX),
        scales=(W, BODY.torque_scale**2 * W**3, BODY.torque_scale * W * W),
        lateral=lateral_inputs((0.0, 0.35 / W, -0.2, 0.0), "right", 0.05, 0.5),
    )
    assert plan.cost == pytest.approx(p.cost, rel=1e-12)
    np.testing.assert_allclose(plan.positions_y, ys, atol=1e-12)


def test_frontal_inputs_off_leave_multistep_sagittal():
    p = lipsl.predict(1.0, max_step_length=0.45, max_steps=2)
    q = lipsl.predict(1.0, max_step_length=0.45, max_steps=2, vy0=0.0)
    assert q.cost == pytest.approx(p.cost, rel=1e-12) and q.n_steps == p.n_steps == 2


@pytest.mark.parametrize(
    ("v0", "x0", "sv0", "lmax"), [(1.5, 0.0, 0.0, 0.5), (-1.4, 0.03, 0.4, 0.45)]
)
def test_three_step_plan_matches_the_grid_and_slsqp_method(v0, x0, sv0, lmax):
    """N = 3 compiled plans against the independent numpy method (finite-difference QP on a
    tensor grid, SciPy's SLSQP on all plan variables from the three best grid points)."""
    from lipsl.recovery.multistep import plan_steps
    from lipsl.recovery.multistep_problem import polynomial_plan

    st, tb = (x0, v0 / W, 0.0, sv0 / W), (W * T_MIN, W * T_MAX)
    new = plan_steps(3, st, theta_bounds=tb, max_step_length=lmax)
    th, pos, j, _, _ = polynomial_plan(3, st, tb, lmax, (0, 0), (0, 0), "optimal", "zero")
    assert new.feasible
    assert new.cost <= float(np.sum(j)) * (1 + 1e-9)
    assert new.cost == pytest.approx(float(np.sum(j)), rel=1e-7)
    np.testing.assert_allclose(new.durations, th, atol=1e-4)
    steps = np.diff(np.concatenate([[0.0], new.positions]))
    assert np.all(np.abs(steps) <= lmax + 1e-9)


@pytest.mark.parametrize("three_d", [False, True])
def test_predict_batch_equals_the_planner_case_by_case(three_d):
    """The batch fields of lipsl.predict (array code) against plan_steps' StepPlan, per case."""
    from lipsl.recovery.multistep import lateral_inputs, plan_steps

    rng = np.random.default_rng(11)
    n = 40
    kw = {
        "v0": rng.choice([-1.0, 1.0], n) * rng.uniform(0.6, 1.5, n),
        "swing_x0": rng.uniform(-0.2, 0.2, n),
        "max_step_length": 0.45,
    }
    if three_d:
        kw.update(vy0=rng.uniform(-0.4, 0.5, n), swing_y0=-0.2, min_step_width=0.05,
                  max_step_width=0.45)  # fmt: skip
    p = lipsl.predict(**kw, max_steps=2)
    scales = (W, BODY.torque_scale**2 * W**3, BODY.torque_scale * W * W)
    for i in range(n):
        one = lipsl.predict(float(kw["v0"][i]), swing_x0=float(kw["swing_x0"][i]),
                            max_step_length=0.45,
                            **({"vy0": float(kw["vy0"][i]), "swing_y0": -0.2,
                                "min_step_width": 0.05, "max_step_width": 0.45}
                               if three_d else {}))  # fmt: skip
        if one.feasible:
            assert p.n_steps[i] == 1 and p.cost[i] == pytest.approx(one.cost, rel=1e-12)
            continue
        lat = None
        if three_d:
            lat = lateral_inputs((0.0, kw["vy0"][i] / W, -0.2, 0.0), "right", 0.05, 0.45)
        plan = plan_steps(2, (0.0, kw["v0"][i] / W, kw["swing_x0"][i], 0.0),
                          theta_bounds=(W * T_MIN, W * T_MAX), max_step_length=0.45,
                          scales=scales, lateral=lat)  # fmt: skip
        assert bool(p.feasible[i]) == plan.feasible
        if not plan.feasible:
            assert plan.reason in p.reason[i]
            continue
        assert p.n_steps[i] == 2 and p.cost[i] == pytest.approx(plan.cost, rel=1e-12)
        assert p.step_duration[i] == pytest.approx(plan.durations[0], rel=1e-12)
        assert tuple(p.active_constraints[i]) == plan.active_constraints
        words = {"step_length", "swing_displacement"}  # issue 18: predict's steps add them
        words |= {"step_width", "swing_displacement_y"} if three_d else set()
        for got, want in zip(p.steps[i], plan.steps(), strict=True):
            assert got.keys() - want.keys() == words and want.keys() <= got.keys()
            assert [got[k] for k in want] == pytest.approx(list(want.values()), rel=1e-12)
        if three_d:
            assert p.step_position_y[i] == pytest.approx(plan.positions_y[0], abs=1e-12)
            assert [s["step_position_y"] for s in p.steps[i]] == pytest.approx(plan.positions_y)


@pytest.mark.parametrize(
    "kw",
    [
        {"v0": 1.0, "max_step_length": 0.45},  # two steps
        {"v0": 0.5, "max_step_length": 0.8},  # one step is enough
        {"v0": 4.0, "max_step_length": 0.45},  # not capturable in two
        {"v0": 0.3, "vy0": 0.35, "swing_y0": -0.2, "min_step_width": 0.05},  # crossover-free
    ],
)
def test_scalar_and_batch_multistep_calls_agree(kw):
    """Scalar calls (the core's single call, then the planner) equal one-element batches."""
    s = lipsl.predict(**kw, max_steps=2)
    b = lipsl.predict(**{k: np.array([v]) for k, v in kw.items()}, max_steps=2)
    ds, db = s.to_dict(), b.records()[0]
    assert ds.keys() == db.keys()
    for k, v in ds.items():
        if k == "inputs":
            continue
        if isinstance(v, float):
            assert db[k] == pytest.approx(v, rel=1e-12, abs=1e-15), k
        else:
            assert db[k] == v or (k == "steps" and db[k] == pytest.approx(v)), k
