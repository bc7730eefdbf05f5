"""The result object: a batch's extras written out when first read, indexing, JSON, pickling.

A batch of pulls holds its lift-off states as columns
(:class:`lipsl.recovery.liftoff_states.LiftoffStates`); what a user reads must not show it.
The reference of each case is the same case called alone (the single-case path, which
builds its lift-off state from floats).
"""

from __future__ import annotations

import json
import pickle

import numpy as np

import lipsl

PULL = dict(pull_duration=0.4, reaction_time=0.15, swing_y0=-0.2, cop_front=0.1, cop_back=0.05)
FORCE = np.array([[2.0, 40.0, 80.0, 120.0], [60.0, 90.0, 150.0, 1.0], [30.0, 70.0, 110.0, 200.0]])
FORCE_Y = np.array([-20.0, 0.0, 15.0, -60.0])


def _batch():
    return lipsl.predict(pull_force=FORCE, pull_force_y=FORCE_Y, max_step_length=0.5, **PULL)


def _single(idx):
    return lipsl.predict(pull_force=float(FORCE[idx]), pull_force_y=float(FORCE_Y[idx[1]]),
                         max_step_length=0.5, **PULL)  # fmt: skip


def test_cases_of_a_2d_batch_equal_single_calls_before_and_after_the_extras_are_read():
    p = _batch()
    assert p.shape == (3, 4) and not p.step_needed.all() and not p.feasible.all()
    before = {idx: json.dumps(p[idx].to_dict()) for idx in np.ndindex(p.shape)}
    rows = [json.dumps(p[i].records()) for i in range(3)]
    extras = p.extras  # written out here, once
    assert p.extras is extras and p.liftoff_state is extras["liftoff_state"]
    lift = extras["liftoff_state"]
    assert lift.shape == (3, 4) and lift.dtype == object
    for idx in np.ndindex(p.shape):
        one = _single(idx)
        want = json.dumps(one.to_dict())
        assert before[idx] == json.dumps(p[idx].to_dict()) == want
        assert lift[idx] == one.liftoff_state
    assert rows == [json.dumps(p[i].records()) for i in range(3)]
    assert json.dumps(p.records()) == json.dumps([json.loads(before[i]) for i in np.ndindex(3, 4)])


def test_warnings_first_or_extras_first_give_the_same_records():
    a, b = _batch(), _batch()
    warned = a.warnings  # the checks read the columns
    _ = b.extras  # the checks read the written-out dictionaries
    assert [list(w) for w in warned.reshape(-1)] == [list(w) for w in b.warnings.reshape(-1)]
    assert json.dumps(a.records()) == json.dumps(b.records())


def test_a_pickled_batch_gives_the_same_cases():
    p = _batch()
    again = pickle.loads(pickle.dumps(p))  # columns not yet written out
    assert json.dumps(again.records()) == json.dumps(p.records())
    _ = p.extras
    again = pickle.loads(pickle.dumps(p))
    assert again.liftoff_state[1, 2] == p.liftoff_state[1, 2] == _single((1, 2)).liftoff_state
