"""Brute-force references for the torque-limited step (none uses lipsl.recovery.torque_*).

The cost at one duration is the exact bounded swing of :func:`lipsl.swing.bounded.bounded_swing`
(itself checked against SLSQP, linprog, solve_ivp and CasADi/IPOPT in test_swing_bounded.py
and test_torque_casadi.py); the torque-free response comes from the swing kernels and, for a
pull still acting, from :func:`equivalent_swing_state` below (the closed-form zero-state
response to the pull, written out here in numpy: the library's own moved to
``lipsl.swing.pull_response`` as compiled kernels). The search over the duration is a dense
grid plus bounded Brent around every grid-local minimum.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize_scalar

from lipsl.model.perturbation import effective_capture_point
from lipsl.swing.bounded import bounded_swing
from lipsl.swing.kernels import unforced_array


def _delta_response(theta, alpha, theta_r):
    """Zero-state swing-foot response to the pull-induced pelvis motion, and its derivative."""
    th = np.asarray(theta, float)
    late = th - theta_r
    on = late > 0
    lp = np.where(on, late, 0.0)
    g = np.cosh(th) + np.cos(th) - 2.0 - np.where(on, np.cosh(lp) + np.cos(lp) - 2.0, 0.0)
    dg = np.sinh(th) - np.sin(th) - np.where(on, np.sinh(lp) - np.sin(lp), 0.0)
    return 0.5 * alpha * g, 0.5 * alpha * dg


def equivalent_swing_state(theta, s0, sig0, alpha, theta_r):
    """Swing-foot initial state of the unforced problem equivalent to the forced one.

    Returns ``(s0', sig0')`` [m] whose torque-free response at ``theta`` equals that of the
    forced problem (exact for the minimum-effort family).
    """
    yd, dyd = _delta_response(theta, alpha, theta_r)
    c, s = np.cos(theta), np.sin(theta)
    return s0 + yd * c - dyd * s, sig0 + yd * s + dyd * c


def plane_cost(th, u_max, x0, nu0, s0, sig0, touchdown="zero", alpha=0.0, theta_r=0.0, x=None):
    """Bounded cost of one plane at ``Theta = th`` landing at ``x`` (default: capture)."""
    if alpha:
        s0, sig0 = (float(v) for v in equivalent_swing_state(th, s0, sig0, alpha, theta_r))
    y, dy = (float(v) for v in unforced_array(th, x0, nu0, s0, sig0))
    if x is None:
        x = float(effective_capture_point(x0, nu0, alpha, theta_r)) * math.exp(th)
    d = (x - y, -dy) if touchdown == "zero" else (x - y,)
    return bounded_swing(th, d, u_max, touchdown).cost


def finite_foot_cost(th, u_max, x0, nu0, s0, sig0, r_lo, r_hi, touchdown="zero"):
    """Best landing in ``[xi - r_lo, xi + r_hi]`` (the bounded cost is convex in it)."""
    xi = (x0 + nu0) * math.exp(th)

    def f(x):
        c = plane_cost(th, u_max, x0, nu0, s0, sig0, touchdown, x=x)
        return c if math.isfinite(c) else 1e30

    grid = np.linspace(xi - r_lo, xi + r_hi, 41)
    vals = np.array([f(x) for x in grid])
    k = int(np.argmin(vals))
    if vals[k] >= 1e30:
        return math.inf
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, 40)]
    r = minimize_scalar(f, bounds=(a, b), method="bounded", options={"xatol": 1e-12})
    return min(float(r.fun), float(vals[k]))


def global_min(cost, lo, hi, n=801):
    """Dense grid over ``[lo, hi]`` and bounded Brent around each grid-local minimum."""
    grid = np.linspace(lo, hi, n)
    vals = np.array([cost(float(t)) for t in grid])
    best_t, best = math.nan, math.inf
    if np.isfinite(vals).any():
        k = int(np.argmin(vals))
        best_t, best = float(grid[k]), float(vals[k])
    big = 10.0 * (best if math.isfinite(best) else 1.0) + 1.0
    for k in range(1, n - 1):
        if not (vals[k] <= vals[k - 1] and vals[k] <= vals[k + 1] and math.isfinite(vals[k])):
            continue
        r = minimize_scalar(
            lambda t: cost(float(t)) if math.isfinite(cost(float(t))) else big,
            bounds=(grid[k - 1], grid[k + 1]),
            method="bounded",
            options={"xatol": 1e-11},
        )
        if r.fun < best:
            best_t, best = float(r.x), float(r.fun)
    return best_t, best


def _interval_map(h):
    """Exact map of ``z'' + z = u`` over a step ``h`` with ``u`` linear in time (CasADi).

    Returns ``(c, s, 1 - cos h, h - sin h)``; ``h - sin h`` by its series (``h`` small).
    """
    import casadi as ca

    h2 = h * h
    hms = h * h2 / 6.0 * (1 - h2 / 20.0 * (1 - h2 / 42.0 * (1 - h2 / 72.0)))
    return ca.cos(h), ca.sin(h), 2.0 * ca.sin(0.5 * h) ** 2, hms


def _phase(opti, big_t, z_start, u, n):
    """Swing states of one phase under piecewise-linear ``u`` (exact interval maps)."""
    c, s, omc, hms = _interval_map(big_t / n)
    z = opti.variable(2, n + 1)
    opti.subject_to(z[:, 0] == z_start)
    for k in range(n):
        du = u[k + 1] - u[k]
        opti.subject_to(
            z[0, k + 1] == c * z[0, k] + s * z[1, k] + u[k] * omc + du * hms * n / big_t
        )
        opti.subject_to(z[1, k + 1] == -s * z[0, k] + c * z[1, k] + u[k] * s + du * omc * n / big_t)
    cost = 0
    for k in range(n):
        cost += big_t / n / 3.0 * (u[k] ** 2 + u[k] * u[k + 1] + u[k + 1] ** 2)
    return z, cost


def ipopt_two_step(state, u_max, lmax, theta_bounds, starts, touchdown="zero", n=120):
    """Direct transcription of the torque-limited two-step plan (CasADi/IPOPT), dimensionless.

    Both swings' controls ``u = tau / (m z0 omega0^2)`` are piecewise linear on ``n``
    intervals of each phase (``|u| <= u_max`` at the nodes, hence everywhere); the swing foot
    obeys ``y'' + y = x_p + u`` exactly between the nodes (``y = x_p/2 + z``, ``z'' + z =
    u``); the pelvis is the LIPM about the stance foot, switched to the first landing at the
    first touchdown; the second swing starts at the old stance foot at rest and lands on the
    capture point. Durations ``Theta_1, Theta_2`` are free in ``theta_bounds``; the step
    lengths are at most ``lmax``. Each of ``starts`` (duration pairs) starts one solve; the
    best converged one is returned as ``(jhat, theta1, theta2, p1)`` (``None``: none).
    """
    import casadi as ca

    x0, nu0, s0, sig0 = state
    best = None
    for t1_0, t2_0 in starts:
        opti = ca.Opti()
        th = opti.variable(2)
        u1, u2 = opti.variable(n + 1), opti.variable(n + 1)
        z1, j1 = _phase(opti, th[0], ca.vertcat(s0 - x0 / 2, sig0 - nu0 / 2), u1, n)
        xp = x0 * ca.cosh(th[0]) + nu0 * ca.sinh(th[0])
        vp = x0 * ca.sinh(th[0]) + nu0 * ca.cosh(th[0])
        p1 = xp / 2 + z1[0, n]
        big_x = xp - p1
        z2, j2 = _phase(opti, th[1], ca.vertcat(-p1 - big_x / 2, -vp / 2), u2, n)
        x2 = big_x * ca.cosh(th[1]) + vp * ca.sinh(th[1])
        v2 = big_x * ca.sinh(th[1]) + vp * ca.cosh(th[1])
        land = (big_x + vp) * ca.exp(th[1])
        opti.subject_to(x2 / 2 + z2[0, n] == land)
        if touchdown == "zero":
            opti.subject_to(vp / 2 + z1[1, n] == 0)
            opti.subject_to(v2 / 2 + z2[1, n] == 0)
        if math.isfinite(lmax):
            opti.subject_to(opti.bounded(-lmax, p1, lmax))
            opti.subject_to(opti.bounded(-lmax, land, lmax))
        opti.subject_to(opti.bounded(theta_bounds[0], th, theta_bounds[1]))
        opti.subject_to(opti.bounded(-u_max, u1, u_max))
        opti.subject_to(opti.bounded(-u_max, u2, u_max))
        opti.minimize(j1 + j2)
        opti.set_initial(th, [t1_0, t2_0])
        opts = {
            "print_level": 0,
            "sb": "yes",
            "tol": 1e-12,
            "max_iter": 3000,
            "bound_relax_factor": 0.0,
        }
        opti.solver("ipopt", {"print_time": False}, opts)
        try:
            sol = opti.solve()
        except RuntimeError:
            continue
        val = float(sol.value(j1 + j2))
        if best is None or val < best[0]:
            best = (val, float(sol.value(th[0])), float(sol.value(th[1])), float(sol.value(p1)))
    return best
