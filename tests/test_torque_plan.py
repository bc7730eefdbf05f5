"""Two-step plans under a swing-torque bound (``max_torque`` with ``max_steps=2``, sagittal).

Against an independent direct transcription (CasADi/IPOPT, ``_torque_reference.ipopt_two_step``:
both swings' torques as decision variables with the bound, both durations free, the stance
switch at the first touchdown, capture at the end), and the limits: a bound that never binds
gives today's two-step plan, a case one step captures today's torque-limited single step, an
impossible bound no plan with the reason.
"""

import math

import numpy as np
import pytest

import _torque_reference as ref
import lipsl
from lipsl.cli import main
from lipsl.model.body import Body
from lipsl.model.validation import InputError

BODY = Body.default()
W = BODY.omega
S_TAU = BODY.foot_mass * BODY.pelvis_height * W * W
S_COST = (BODY.foot_mass * BODY.pelvis_height) ** 2 * W**3
T_MIN, T_MAX = 0.2, 1.2

#: (keywords of lipsl.predict, bound as a fraction of the free plan's peak torque)
CASES = [
    (dict(v0=1.0, max_step_length=0.45), 40.0 / 62.64),
    (dict(v0=1.0, max_step_length=0.45), 36.0 / 62.64),  # narrow window, both lengths bind
    (dict(v0=0.8, max_step_length=0.35), 0.82),
    (dict(v0=1.3, max_step_length=0.6), 0.6),
    (dict(v0=-1.0, max_step_length=0.45), 0.7),
    (dict(v0=0.9, x0=0.03, swing_x0=-0.1, swing_v0=0.2, max_step_length=0.4), 0.8),
    (dict(v0=1.0, max_step_length=0.45, touchdown_velocity="free"), 0.8),
    (dict(v0=1.0, max_step_length=0.45), 1.05),  # not binding
]


def _free_plan(kw):
    return lipsl.predict(max_steps=2, **kw)


def _state(kw):
    return (
        kw.get("x0", 0.0),
        kw["v0"] / W,
        kw.get("swing_x0", 0.0),
        kw.get("swing_v0", 0.0) / W,
    )


@pytest.mark.parametrize("case", range(len(CASES)))
def test_two_step_plan_matches_ipopt(case):
    pytest.importorskip("casadi")
    kw, factor = CASES[case]
    free = _free_plan(kw)
    assert free.feasible and free.extras["n_steps"] == 2
    tau = factor * free.peak_torque
    p = lipsl.predict(max_steps=2, max_torque=tau, **kw)
    assert p.feasible and p.extras["n_steps"] == 2
    steps = p.extras["steps"]
    durations = [s["step_duration"] for s in steps]
    assert max(s["peak_torque"] for s in steps) <= tau * (1 + 1e-9)
    assert all(abs(s["step_length"]) <= kw["max_step_length"] * (1 + 1e-12) for s in steps)
    assert sum(s["cost"] for s in steps) == pytest.approx(p.cost, rel=1e-12)
    starts = [(W * durations[0], W * durations[1]), (W * 0.3, W * 0.4)]
    touchdown = kw.get("touchdown_velocity", "zero")
    coarse, fine = (
        ref.ipopt_two_step(
            _state(kw),
            tau / S_TAU,
            kw["max_step_length"],
            (W * T_MIN, W * T_MAX),
            starts,
            touchdown,
            n,
        )
        for n in (40, 80)
    )
    j_coarse, j_fine = coarse[0] * S_COST, fine[0] * S_COST
    # piecewise-linear torques are admissible controls of the exact dynamics: IPOPT's cost
    # lies above the true minimum, by its discretisation error (O(h^2): j_coarse - j_fine
    # is three times that of j_fine)
    assert p.cost <= j_fine * (1 + 1e-9)
    assert j_fine - p.cost <= max(j_coarse - j_fine, 0.0) + 1e-9 * j_fine
    assert W * durations[0] == pytest.approx(fine[1], abs=5e-3)
    assert W * durations[1] == pytest.approx(fine[2], abs=5e-3)
    assert steps[0]["step_position"] == pytest.approx(fine[3], abs=1e-4)
    binds = factor < 1.0
    assert ("max_torque" in p.active_constraints) == binds
    if not binds:  # the bound never binds: today's two-step plan, number for number
        assert p.cost == pytest.approx(free.cost, rel=1e-12)
        assert p.extras["steps"] == free.extras["steps"]


def test_large_bound_is_todays_two_step_plan():
    for kw in (dict(v0=1.0, max_step_length=0.45), dict(v0=-0.8, max_step_length=0.35)):
        free = _free_plan(kw)
        p = lipsl.predict(max_steps=2, max_torque=1e4, **kw)
        assert p.extras == free.extras
        for name in ("step_duration", "step_position", "cost", "peak_torque", "feasible"):
            assert getattr(p, name) == getattr(free, name)
        assert p.active_constraints == free.active_constraints


@pytest.mark.parametrize(("v0", "tau", "lmax"), [(0.4, 10.0, 0.5), (0.45, 11.0, 0.55),
                                                 (-0.5, 12.0, 0.7)])  # fmt: skip
def test_one_step_capture_is_the_single_torque_limited_step(v0, tau, lmax):
    one = lipsl.predict(v0, max_step_length=lmax, max_torque=tau)
    assert one.feasible and "max_torque" in one.active_constraints
    two = lipsl.predict(v0, max_step_length=lmax, max_torque=tau, max_steps=2)
    assert two.extras["n_steps"] == 1
    for name in ("step_duration", "step_position", "cost", "peak_torque", "active_constraints"):
        assert getattr(two, name) == getattr(one, name)


def test_impossible_bound_has_no_plan_and_says_why():
    p = lipsl.predict(1.0, max_step_length=0.45, max_torque=30.0, max_steps=2)
    assert not p.feasible and math.isnan(p.cost)
    assert p.reason.startswith("max_torque: no plan of up to 2 steps")
    assert "|tau| <= 30 N m" in p.reason and "least bound found" in p.reason
    # the least bound quoted admits a plan, a little less does not
    least = float(p.reason.split("admits one is ")[1].split(" N m")[0])
    kw = dict(max_step_length=0.45, max_steps=2)
    assert lipsl.predict(1.0, max_torque=least * 1.002, **kw).feasible
    assert not lipsl.predict(1.0, max_torque=least * 0.99, **kw).feasible
    q = lipsl.predict(1.0, max_step_length=0.45, max_torque=5.0, max_steps=2)
    assert not q.feasible and q.reason.startswith("max_torque:")
    # no plan even without the bound: the planner's reason
    r = lipsl.predict(3.0, max_step_length=0.45, max_torque=40.0, max_steps=2)
    assert not r.feasible and r.reason.startswith("max_step_length: not capturable")


def test_batch_equals_single_calls():
    v0 = np.array([1.0, 0.3, -1.0, 3.0, 1.2])
    b = lipsl.predict(v0, max_step_length=0.45, max_steps=2, max_torque=40.0)
    assert b.feasible.any() and (~b.feasible).any()
    for i, v in enumerate(v0):
        s = lipsl.predict(float(v), max_step_length=0.45, max_steps=2, max_torque=40.0)
        assert b.feasible[i] == s.feasible and b.reason[i] == s.reason
        assert b.extras["steps"][i] == s.extras["steps"]
        assert b.active_constraints[i] == s.active_constraints
        np.testing.assert_array_equal(b.cost[i], s.cost)


@pytest.mark.parametrize(
    "kw",
    [
        dict(max_steps=3),
        dict(max_steps=2, vy0=0.1),
        dict(max_steps=2, cop_front=0.1),
        dict(max_steps=2, trajectory="cubic"),
    ],
)
def test_combinations_still_refused(kw):
    with pytest.raises(InputError, match="max_torque"):
        lipsl.predict(1.0, max_step_length=0.45, max_torque=40.0, **kw)


def test_cli_prints_the_two_step_answer(capsys):
    argv = ["predict", "--v0", "1.0", "--max-step-length", "0.45", "--max-steps", "2"]
    assert main([*argv, "--max-torque", "30"]) == 0
    out = capsys.readouterr().out
    assert "NOT CAPTURABLE in up to 2 steps" in out and "max_torque: no plan" in out
    assert main([*argv, "--max-torque", "40"]) == 0
    out = capsys.readouterr().out
    assert "plan       : 2 steps" in out and "max_torque" in out
    assert "step 2" in out and "peak torque: 40 N m" in out


@pytest.mark.parametrize(
    ("extra", "word"),
    [
        (["--max-torque", "-1"], "--max-torque"),
        (["--max-torque", "30", "--max-steps", "3"], "--max-steps > 2"),
        (["--max-torque", "30", "--vy0", "0.1"], "sagittal plane only"),
    ],
)
def test_cli_bad_inputs_one_line(capsys, extra, word):
    argv = ["predict", "--v0", "1.0", "--max-step-length", "0.45", "--max-steps", "2", *extra]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert word in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
