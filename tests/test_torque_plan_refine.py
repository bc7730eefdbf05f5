"""The compiled refinement of the torque-limited two-step plan (``recovery.torque_plan_refine``).

Its Nelder-Mead is SciPy's algorithm step for step: from the same initial simplex on the same
compiled cost (the best plan's cost, and the least bound of a case with no plan at any grid
point), the final vertex, its cost and the number of evaluations equal those of
``scipy.optimize.minimize(method="Nelder-Mead", bounds=...)``, also when the evaluation cap
ends it. The square's map, compiled once, keeps both durations in the region the step
lengths allow.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize as scipy_minimize

import lipsl
from lipsl.recovery import torque_plan_refine as T
from lipsl.recovery import torque_plan_search as S
from lipsl.recovery.torque_plan import N_RES, plan_workspace

#: lipsl.predict keywords of two-step plans and a torque bound as a fraction of the free
#: plan's peak; the last has no plan at any grid point (its least bound is refined).
CASES = [
    (dict(v0=1.0, max_step_length=0.45), 40.0 / 62.64),
    (dict(v0=0.8, max_step_length=0.35), 0.82),
    (dict(v0=-1.0, max_step_length=0.45, touchdown_velocity="free"), 0.8),
    (dict(v0=0.9, x0=0.03, swing_x0=-0.1, swing_v0=0.2, max_step_length=0.4), 0.8),
    (dict(v0=1.0, max_step_length=0.45), 20.0 / 62.64),
]
GAUGE_CASE = len(CASES) - 1


def _rows(kw, monkeypatch) -> list[tuple[np.ndarray, float]]:
    """The case rows and bounds ``lipsl.predict`` hands to the duration search."""
    kw, factor = kw
    tau = factor * lipsl.predict(max_steps=2, **kw).peak_torque
    seen = []
    original = S.torque_plan_row

    def spy(row, u_max):
        seen.append((row.copy(), u_max))
        return original(row, u_max)

    monkeypatch.setattr(S, "torque_plan_row", spy)
    lipsl.predict(max_steps=2, max_torque=tau, **kw)
    assert seen, "the case did not reach the torque-limited duration search"
    return seen


def _scipy(kind, ctx, simplex, xatol, fatol, maxfev):
    calls = [0]

    def f(v):
        calls[0] += 1
        return T.cost(kind, float(v[0]), float(v[1]), ctx)

    res = scipy_minimize(
        f,
        simplex[0],
        method="Nelder-Mead",
        bounds=[(0.0, 1.0), (0.0, 1.0)],
        options={
            "initial_simplex": simplex,
            "xatol": xatol,
            "fatol": fatol,
            "maxiter": maxfev,
            "maxfev": maxfev,
        },
    )
    return res.x, res.fun, calls[0]


def _starts(row, u_max, kind):
    """The grid's starting points of the search (as ``torque_plan_row`` picks them)."""
    sq = S._Square(row)
    u, t1, t2 = sq.grid()
    vals = np.empty(t2.shape)
    ctx = (row, u_max, sq.params, plan_workspace(), np.zeros(N_RES))
    for i in range(len(u)):
        for j in range(len(u)):
            vals[i, j] = T.cost(kind, u[i], u[j], ctx)
    if kind == T.GAUGE:
        vals[vals > 2.0] = np.inf
    return sq, [(u[i], u[j]) for i, j in S._starts(vals)], 0.5 * u[1]


@pytest.mark.parametrize("case", range(len(CASES)))
@pytest.mark.parametrize("maxfev", [S.MAX_EVALS, 25])
def test_the_same_steps_as_scipy(case, maxfev, monkeypatch):
    kind = T.GAUGE if case == GAUGE_CASE else T.PLAN
    (row, u_max), *_ = _rows(CASES[case], monkeypatch)
    sq, starts, size = _starts(row, u_max, kind)
    assert starts
    for start in starts:
        simplex = np.array([start, start, start], dtype=float)
        for k in range(2):
            simplex[k + 1, k] += size if start[k] + size <= 1.0 else -size
        fatol = S.FRTOL * (1e4 if kind == T.GAUGE else 1.0)  # as torque_plan_search
        xatol = 1e-9 if kind == T.GAUGE else S.XATOL
        # fresh workspaces: the bounded swings' warm starts follow the same points
        ctx = (row, u_max, sq.params, plan_workspace(), np.zeros(N_RES))
        x, y, f, nfev = T.minimize(kind, ctx, simplex, xatol, fatol, maxfev)
        ctx = (row, u_max, sq.params, plan_workspace(), np.zeros(N_RES))
        ref_x, ref_f, ref_n = _scipy(kind, ctx, simplex, xatol, fatol, maxfev)
        assert (x, y) == (ref_x[0], ref_x[1])
        assert f == ref_f
        assert nfev == ref_n <= maxfev


def test_the_square_maps_onto_the_durations_the_step_lengths_allow(monkeypatch):
    """``s = 1``: both step lengths bind (the capture point after the first step at
    ``l_max`` from it, exactly); ``r = 0``, ``s = 0``: the shortest durations."""
    (row, _), *_ = _rows(CASES[0], monkeypatch)
    sq = S._Square(row)
    lo, hi, lmax, xi0, _ = sq.params
    assert T.square_durations(sq.params, 0.0, 0.0) == (lo, lo)
    for r in np.linspace(0.0, 1.0, 7):
        t1, t2 = T.square_durations(sq.params, r, 1.0)
        if t2 < hi:  # the second step's length binds: (|xi_1| - l_max) e^Theta_2 = l_max
            xi1 = xi0 * math.exp(t1)
            assert (xi1 - lmax) * math.exp(t2) == pytest.approx(lmax, rel=1e-12)
        assert lo <= t1 <= hi and lo <= t2 <= hi
