"""Plausibility warnings (lipsl.recovery.plausibility): present and absent on chosen cases.

The legs the warnings quote are checked against a solve_ivp integration of the pelvis (free
and under a waist pull); the onset of the reach warning against the closed form of a standing
push; batches against single calls; plans step by step.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import lipsl
from lipsl.cli import main
from lipsl.model.anthropometry import (
    FOOT_LENGTH_FRACTION,
    LEG_REACH_FRACTION,
    SHANK_LENGTH_FRACTION,
    TABLES,
    THIGH_LENGTH_FRACTION,
)
from lipsl.recovery.plausibility import step_legs

Z0, G = 0.9275, 9.81
W = math.sqrt(G / Z0)
REACH = 0.643 * 1.75  # hip to ankle plus the foot length, Winter 2009, for H = 1.75 m


def test_reach_is_hip_to_ankle_plus_foot():
    # Winter (2009) Fig. 4.1: 0.245 H + 0.246 H + 0.039 H = the hip height 0.530 H
    assert THIGH_LENGTH_FRACTION + SHANK_LENGTH_FRACTION + 0.039 == pytest.approx(
        TABLES["winter"].hip_height_fraction, abs=1e-12
    )
    total = THIGH_LENGTH_FRACTION + SHANK_LENGTH_FRACTION + FOOT_LENGTH_FRACTION
    assert LEG_REACH_FRACTION == pytest.approx(total, abs=1e-12)


def test_default_push_has_no_warning_and_a_hard_push_has():
    assert lipsl.predict(0.4).warnings == ()
    w = lipsl.predict(3.0).warnings
    assert any(line.startswith("the landing is beyond the leg's reach") for line in w)
    assert any(line.startswith("the step is longer than people take") for line in w)
    assert any(line.startswith("the stance leg is beyond its reach") for line in w)


def test_cli_prints_the_warnings(capsys):
    assert main(["predict", "--v0", "3"]) == 0
    out = capsys.readouterr().out
    assert "  warning    : the landing is beyond the leg's reach" in out
    assert main(["predict", "--v0", "0.4"]) == 0
    assert "warning" not in capsys.readouterr().out


def test_reach_warning_starts_where_the_closed_form_says():
    # standing push: the optimal duration does not depend on v0 (seed), and the leg spans
    # v_p(T)/w = v0/w cosh(w T) horizontally at touchdown
    theta = W * lipsl.predict(0.4).step_duration
    v_crit = math.sqrt(REACH**2 - Z0**2) * W / math.cosh(theta)
    below, above = lipsl.predict(0.99 * v_crit), lipsl.predict(1.01 * v_crit)
    assert not any("landing is beyond" in line for line in below.warnings)
    assert any("landing is beyond" in line for line in above.warnings)
    # the leg quoted is the one at touchdown
    leg = math.hypot(1.01 * v_crit / W * math.cosh(theta), Z0)
    assert f"would be {leg:.4g} m long" in above.warnings[0]


def _integrated_pelvis(theta, x0, nu0, alpha, theta_r):
    """The pelvis under a pull lasting theta_r, dimensionless time: solve_ivp."""

    def f(t, s):
        return [s[1], s[0] + (alpha if t < theta_r else 0.0)]

    sol = solve_ivp(f, (0, theta), [x0, nu0], rtol=1e-12, atol=1e-13, max_step=theta_r / 50
                    if theta_r > 0 else np.inf)  # fmt: skip
    return sol.y[0, -1], sol.y[1, -1]


@pytest.mark.parametrize(
    "theta, x0, nu0, y0, nuy0, ax, ay, theta_r",
    [(1.7, 0.0, 0.12, 0.0, 0.0, 0.0, 0.0, 0.0), (1.2, 0.05, -0.2, -0.08, 0.1, 0.0, 0.0, 0.0),
     (1.5, 0.01, 0.05, 0.0, 0.02, 0.04, -0.01, 0.8), (0.9, 0.0, 0.1, 0.0, 0.0, 0.03, 0.0, 2.0)],
)  # fmt: skip
def test_legs_against_integrated_pelvis(theta, x0, nu0, y0, nuy0, ax, ay, theta_r):
    sx, sy, lx, ly = -0.1, -0.15, 0.6, -0.2
    r = step_legs(theta, x0, nu0, y0, nuy0, sx, sy, ax, ay, theta_r, lx, ly, Z0)
    xp, dxp = _integrated_pelvis(theta, x0, nu0, ax, theta_r)
    yp, dyp = _integrated_pelvis(theta, y0, nuy0, ay, theta_r)
    assert r[:4] == pytest.approx((xp, dxp, yp, dyp), rel=1e-8, abs=1e-10)
    expect = (math.sqrt(x0**2 + y0**2 + Z0**2), math.sqrt((x0 - sx) ** 2 + (y0 - sy) ** 2 + Z0**2),
              math.sqrt((lx - xp) ** 2 + (ly - yp) ** 2 + Z0**2),
              math.sqrt(xp**2 + yp**2 + Z0**2))  # fmt: skip
    assert r[4:] == pytest.approx(expect, rel=1e-9)


def test_step_longer_than_the_body_is_tall():
    p = lipsl.predict(1.1)  # 1.87 m step for a 1.75 m adult
    assert p.step_length > 1.75
    assert any(line.startswith("the step is longer than people take") for line in p.warnings)
    q = lipsl.predict(0.9)
    assert q.step_length < 1.75
    assert not any("longer than people take" in line for line in q.warnings)


def test_lift_off_state_out_of_reach():
    p = lipsl.predict(0.1, x0=0.9)  # the pelvis 0.9 m ahead of the stance foot
    assert p.warnings and p.warnings[0].startswith("the lift-off state is out of the leg's")
    q = lipsl.predict(0.4, swing_x0=-1.2)
    assert any("the swing foot lies" in line for line in q.warnings)
    # no step needed, yet the state is out of reach: still said
    r = lipsl.predict(-0.9 * W, x0=0.9)
    assert not r.step_needed and r.warnings


def test_crossover_step_only_without_min_step_width():
    # a right swing foot with the capture point toward the stance (left) side
    p = lipsl.predict(0.3, vy0=0.25)
    assert p.step_position_y > 0
    assert any(line.startswith("crossover step: the right swing foot") for line in p.warnings)
    assert not lipsl.predict(0.3, vy0=-0.25).warnings
    q = lipsl.predict(0.3, vy0=0.25, min_step_width=0.05)
    assert not q.feasible and not q.warnings


def test_reach_follows_the_body():
    tall = lipsl.predict(0.75, body_height=2.0)  # reach 0.643 x 2.0 m
    short = lipsl.predict(0.75, body_height=1.5)
    assert not any("landing is beyond" in line for line in tall.warnings)
    assert any("landing is beyond" in line for line in short.warnings)
    assert "H = 1.5 m" in short.warnings[0]
    given = lipsl.predict(0.75, max_leg_length=1.0)
    assert given.warnings == () and "max_leg_length" in given.active_constraints


def test_batch_warnings_equal_single_calls():
    v0 = np.array([[0.4, 1.1], [3.0, -2.0]])
    b = lipsl.predict(v0, vy0=-0.1)
    for idx in np.ndindex(v0.shape):
        one = lipsl.predict(float(v0[idx]), vy0=-0.1)
        assert b.warnings[idx] == one.warnings
        assert b[idx].warnings == one.warnings
    assert b.warnings[0, 0] == () and b.warnings[1, 0]
    records = b.records()
    assert records[2]["warnings"] == list(lipsl.predict(3.0, vy0=-0.1).warnings)


def test_indexing_before_reading_keeps_the_words():
    b = lipsl.predict(np.array([0.4, 3.0, 1.1]))
    assert b[1].warnings == lipsl.predict(3.0).warnings
    assert b[1:].warnings[0] == lipsl.predict(3.0).warnings


def test_plan_warnings_name_their_steps():
    p = lipsl.predict(2.2, max_step_length=0.9, max_steps=4)
    assert p.feasible and p.n_steps >= 2
    assert p.warnings and all(line.startswith("step ") for line in p.warnings)
    # step 1's legs are those of the first step alone (the pelvis from lift-off)
    st = p.steps[0]
    th = W * st["step_duration"]
    xp = 2.2 / W * math.sinh(th)
    leg1 = math.hypot(st["step_position"] - xp, Z0)
    first = [line for line in p.warnings if line.startswith("step 1: the landing")]
    assert (leg1 > REACH) == bool(first)
    if first:
        assert f"would be {leg1:.4g} m long" in first[0]
    # a later step: the pelvis carried about the new stance foot (LIPM, solve_ivp)
    x, v = xp, 2.2 * math.cosh(th)
    stance = 0.0
    for k, step in enumerate(p.steps, 1):
        if k == 1:
            stance = step["step_position"]
            continue
        sol = solve_ivp(lambda t, s: [s[1], W * W * s[0]], (0, step["step_duration"]),
                        [x - stance, v], rtol=1e-12, atol=1e-13)  # fmt: skip
        rel, v = sol.y[0, -1], sol.y[1, -1]
        leg = math.hypot(step["step_position"] - stance - rel, Z0)
        said = [line for line in p.warnings if line.startswith(f"step {k}: the landing")]
        assert (leg > REACH * (1 + 1e-9)) == bool(said)
        x, stance = rel + stance, step["step_position"]


def test_json_and_prediction_carry_warnings():
    d = lipsl.predict(3.0).to_dict()
    assert isinstance(d["warnings"], list) and d["warnings"]
    assert list(d).index("warnings") == list(d).index("reason") + 1
    assert lipsl.predict(0.4).to_dict()["warnings"] == []


def test_lines_have_no_semicolon():
    # CSV cells join a case's lines with ";" (lipsl sweep --csv)
    lines = lipsl.predict(3.0, x0=0.9, vy0=0.3).warnings + lipsl.predict(3.0).warnings
    assert len(lines) >= 5 and not any(";" in line for line in lines)
