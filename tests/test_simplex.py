"""The compiled bounded Nelder-Mead (``lipsl.recovery.simplex``) against SciPy's.

The same algorithm step for step: on smooth costs, costs with a minimum on the box's side,
an infinite region and a tie, the final vertex, its cost and the number of evaluations equal
``scipy.optimize.minimize(method="Nelder-Mead", bounds=...)`` from the same initial simplex.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize as scipy_minimize

from lipsl.model.compiled import njit
from lipsl.recovery import simplex


@njit
def _cost(x, y, ctx):
    kind, a, b = ctx
    if kind == 0:  # Rosenbrock, scaled into the box, minimum at (a, a^2)
        return (a - x) ** 2 + 100.0 * (y - x * x) ** 2
    if kind == 1:  # a bowl whose minimum (a, b) lies outside the box: optimum on a side
        return (x - a) ** 2 + 3.0 * (y - b) ** 2 + 0.5 * (x - a) * (y - b)
    if kind == 2:  # infinite beyond a line (no plan there), minimum on that line
        return math.inf if x + y > a else (x - 0.9) ** 2 + (y - 0.8) ** 2
    return math.floor(8.0 * (x + y)) + (x - b) ** 2  # plateaus: ties between vertices


def _scipy(ctx, sim, xatol, fatol, maxfev):
    calls = [0]

    def f(v):
        calls[0] += 1
        return _cost(float(v[0]), float(v[1]), ctx)

    res = scipy_minimize(
        f,
        sim[0],
        method="Nelder-Mead",
        bounds=[(0.0, 1.0), (0.0, 1.0)],
        options={
            "initial_simplex": sim,
            "xatol": xatol,
            "fatol": fatol,
            "maxiter": maxfev,
            "maxfev": maxfev,
        },
    )
    return res.x, res.fun, calls[0]


CASES = [
    ((0, 0.7, 0.0), [[0.2, 0.2], [0.3, 0.2], [0.2, 0.3]], 1e-11, 1e-14, 2000),
    ((0, 0.7, 0.0), [[0.9, 0.1], [0.95, 0.1], [0.9, 0.15]], 1e-8, 1e-12, 60),  # the cap
    ((1, 1.3, 0.4), [[0.5, 0.5], [0.55, 0.5], [0.5, 0.55]], 1e-11, 1e-14, 2000),
    ((1, -0.2, 1.5), [[0.1, 0.9], [0.2, 0.9], [0.1, 1.0]], 1e-10, 1e-14, 2000),
    ((2, 1.2, 0.0), [[0.3, 0.3], [0.4, 0.3], [0.3, 0.4]], 1e-11, 1e-14, 2000),
    ((3, 0.0, 0.3), [[0.5, 0.1], [0.6, 0.1], [0.5, 0.2]], 1e-9, 1e-14, 500),
    ((1, 0.5, 0.5), [[0.95, 0.95], [1.05, 0.95], [0.95, 1.05]], 1e-11, 1e-14, 2000),  # > 1
]


@pytest.mark.parametrize("ctx, sim, xatol, fatol, maxfev", CASES)
def test_same_steps_as_scipy(ctx, sim, xatol, fatol, maxfev):
    """Vertex, cost and evaluation count equal SciPy's (the cap included)."""
    sim = np.array(sim, dtype=float)
    x, y, f, nfev = simplex.minimize(_cost, ctx, sim, 0.0, 1.0, xatol, fatol, maxfev)
    ref_x, ref_f, ref_n = _scipy(ctx, sim, xatol, fatol, maxfev)
    assert (x, y) == (ref_x[0], ref_x[1])
    assert f == ref_f
    assert nfev == ref_n


def test_it_finds_the_minimum_on_a_side_and_inside():
    """Converged answers where the true minimum is known (not only agreement with SciPy)."""
    sim = np.array([[0.2, 0.2], [0.3, 0.2], [0.2, 0.3]])
    x, y, f, _ = simplex.minimize(_cost, (0, 0.7, 0.0), sim, 0.0, 1.0, 1e-11, 1e-16, 5000)
    assert (x, y) == pytest.approx((0.7, 0.49), abs=1e-8)
    # the bowl centred at (1.3, 0.4): the box's side x = 1, y from d/dy = 0 there
    x, y, f, _ = simplex.minimize(_cost, (1, 1.3, 0.4), sim, 0.0, 1.0, 1e-12, 1e-16, 5000)
    assert x == pytest.approx(1.0, abs=1e-9)
    assert y == pytest.approx(0.4 + 0.25 * 0.3 / 3.0, abs=1e-8)


def test_the_initial_simplex_is_not_modified():
    sim = np.array([[0.95, 0.95], [1.05, 0.95], [0.95, 1.05]])
    before = sim.copy()
    simplex.minimize(_cost, (1, 0.5, 0.5), sim, 0.0, 1.0, 1e-9, 1e-12, 200)
    np.testing.assert_array_equal(sim, before)
