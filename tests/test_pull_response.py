"""The swing foot's response to a pull still acting (``lipsl.swing.pull_response``).

Checked against references that share none of its code: the Taylor series of ``g/2`` and
``g'/2`` summed in exact rational arithmetic, and the swing foot's ODE (seed Eq. 3, no
torque) driven by the pull's share of the pelvis, integrated with ``solve_ivp``.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lipsl.swing.pull_response import _g_series, pull_response_hat

EPS = np.finfo(float).eps


def _exact_g_half(x: float) -> tuple[float, float]:
    """``g/2 = sum x^4k/(4k)!`` and ``g'/2 = sum x^(4k-1)/(4k-1)!`` (k = 1..20), exactly."""
    q = Fraction(x)
    g = sum(q ** (4 * k) / math.factorial(4 * k) for k in range(1, 21))
    dg = sum(q ** (4 * k - 1) / math.factorial(4 * k - 1) for k in range(1, 21))
    return float(g), float(dg)


def test_the_series_is_within_a_few_units_in_the_last_place():
    """Over ``|x| < 2`` (the series' range), and down to tiny arguments (``g ~ x^4/12``)."""
    rng = np.random.default_rng(3)
    xs = np.concatenate([rng.uniform(-2.0, 2.0, 300), np.geomspace(1e-9, 1.999, 60), [1.999999]])
    for x in xs:
        g, dg = _g_series(float(x))
        ref_g, ref_dg = _exact_g_half(float(x))
        assert abs(g - ref_g) <= 4 * EPS * abs(ref_g), x
        assert abs(dg - ref_dg) <= 4 * EPS * abs(ref_dg), x


def _ode_response(alpha: float, theta_r: float, theta: float) -> tuple[float, float]:
    """``(y, y')`` of ``y'' + y = alpha (cosh t - 1 - H(t - Theta_r) (cosh(t - Theta_r) - 1))``.

    The pull's share of the pelvis (``lipsl.model.perturbation``) drives the swing foot from
    rest; integrated piecewise so that the step in the forcing falls on a break.
    """

    def rhs(t, z):
        f = math.cosh(t) - 1.0
        if t > theta_r:
            f -= math.cosh(t - theta_r) - 1.0
        return [z[1], alpha * f - z[0]]

    z = [0.0, 0.0]
    t0 = 0.0
    for t1 in (min(theta, theta_r), theta):
        if t1 > t0:
            z = solve_ivp(rhs, (t0, t1), z, method="DOP853", rtol=1e-12, atol=1e-15).y[:, -1]
            t0 = t1
    return float(z[0]), float(z[1])


@pytest.mark.parametrize(
    "theta, theta_r",
    [(0.3, 0.8), (1.2, 0.8), (1.9, 0.4), (2.5, 1.0), (1.5, 3.0), (3.5, 2.5), (0.05, 0.01)],
)
def test_the_response_solves_the_forced_swing_ode(theta, theta_r):
    """Series and closed forms, while the pull acts and after it: the ODE's solution."""
    alpha = 0.07
    y, dy = pull_response_hat(theta, alpha, theta_r)
    ref_y, ref_dy = _ode_response(alpha, theta_r, theta)
    scale = abs(alpha) * math.cosh(theta)
    assert y == pytest.approx(ref_y, rel=1e-9, abs=1e-12 * scale)
    assert dy == pytest.approx(ref_dy, rel=1e-9, abs=1e-12 * scale)
