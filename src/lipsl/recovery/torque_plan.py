r"""Two-step plan under a swing-torque bound at fixed durations (numba kernels, sagittal).

For durations ``Theta_1, Theta_2`` the plan of :mod:`~lipsl.recovery.plan_chain` is affine in
the one landing variable ``z = p_1`` (point feet; the second landing is the capture point
of the first touchdown state): each step's endpoint deviation ``d_k(z) = d_k^0 + e_k z`` and
each step length are affine rows. Each swing's cost is the true torque-bounded minimum
``Jhat_k(Theta_k, d)`` of :func:`lipsl.swing.bounded_kernels.bounded_solve`, the value of a
convex problem, hence convex in ``d`` (``+inf`` outside the convex reachable set), so

.. math:: F(z) = \hat J_1(\Theta_1, d_1(z)) + \hat J_2(\Theta_2, d_2(z))

is a convex function of one variable on the interval the step lengths allow, with
``F'(z) = 2 lam_1 . e_1 + 2 lam_2 . e_2`` and ``F'' = 2 e_1^T W_{f1}^{-1} e_1 + 2 e_2^T
W_{f2}^{-1} e_2`` (envelope theorem, ``W_f`` the Gramian of the unsaturated pieces).
Outside a step's reachable interval its gauge ``u_min(z)`` (convex) tells the way back: its
slope has the sign of ``c . e_k``, ``c = (sin phi, cos phi)`` the normal of the reachable set
at its bang-bang boundary point (phase ``phi``); at an edge ``F`` falls into the reachable
side with infinite slope. So the *signal* ``s(z)`` = ``F'(z)`` where both swings are
reachable, ``+-inf`` with the gauge's sign where one is not, changes sign once, at the
minimiser: :func:`plan_at` brackets it between the ends of the interval and runs a
safeguarded Newton iteration (bisection where ``s`` is infinite). Two infeasible swings
pulling opposite ways prove the reachable sets disjoint: no plan at these durations.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.compiled import njit
from ..swing.bounded_kernels import (
    BOTH,
    FAILED,
    INFEASIBLE,
    SATURATED,
    SIN,
    UNSATURATED,
    ZERO,
    bounded_solve,
)
from ..swing.reachable import abs_sin_integral, minimum_bound
from .plan_chain import NSD, affine, chain
from .plan_layout import FREE, LMAX, STATE, fill_step_data

__all__ = ["N_RES", "bound_grid", "least_bound", "plan_at", "plan_grid", "plan_workspace"]

#: Entries of the result of :func:`plan_at`: status (0 none, 1 plan, 2 a swing failed),
#: total ``Jhat`` [m^2], ``z = p_1`` [m], ``Jhat_1, Jhat_2`` [m^2], peaks ``|u|`` [m],
#: the capture point at the last touchdown [m], and the interval of ``z`` the step
#: lengths alone allow ``[a, b]`` [m] (``a > b``: none; set whatever the status).
N_RES = 10
#: Relative width of the bracket at which the bisection stops.
Z_RTOL = 1e-15
#: Newton steps below this (relative) end the iteration.
NEWTON_RTOL = 1e-13
#: An interval of ``z`` empty by at most this (relative) is rounding where both step
#: lengths bind at once: its midpoint serves (within the first step's bound).
EMPTY_TOL = 1e-14


@njit
def plan_workspace():
    """Work arrays of :func:`plan_at`: step data, chain rows, warm starts (a tuple)."""
    return (
        np.zeros((2, NSD)),
        np.zeros((4, 2)),
        np.zeros((3, 2)),
        np.zeros((4, 2)),
        np.zeros((6, 2)),
        np.full(4, np.nan),
        np.zeros(8),
    )


@njit
def _swing(th, dev, k, z, u_max, mode, warm, ev):
    """Step ``k`` at ``z``: fills ``ev = (status, jhat, slope, curvature, peak)``.

    The slope is ``dJ/dz``, or ``+-inf`` (the sign of the gauge's slope) where the swing is
    unreachable or on the edge of its reachable set.
    """
    e1, e2 = dev[2 * k, 1], dev[2 * k + 1, 1]
    if mode == SIN:
        e2 = 0.0
    d1 = dev[2 * k, 0] + e1 * z
    d2 = dev[2 * k + 1, 0] + dev[2 * k + 1, 1] * z
    out = bounded_solve(th, d1, d2, u_max, mode, warm[2 * k], warm[2 * k + 1], False)
    st = out[0]
    ev[0], ev[1], ev[4] = st, out[1], out[9]
    if st == ZERO or st == UNSATURATED or st == SATURATED:
        l1, l2, wf11, wf12, wf22 = out[2], out[3], out[6], out[7], out[8]
        ev[2] = 2.0 * (l1 * e1 + l2 * e2)
        if mode == SIN:
            ev[3] = 2.0 * e1 * e1 / wf11
        else:
            det = wf11 * wf22 - wf12 * wf12
            ev[3] = 2.0 * (wf22 * e1 * e1 - 2.0 * wf12 * e1 * e2 + wf11 * e2 * e2) / det
        if st != ZERO:
            warm[2 * k], warm[2 * k + 1] = l1, l2
        return
    ev[3] = math.nan
    sg = math.sin(out[11]) * e1 + math.cos(out[11]) * e2
    ev[2] = math.inf if sg > 0.0 else (-math.inf if sg < 0.0 else math.nan)


@njit
def _signal(ths, dev, z, u_max, mode, warm, ev, res):
    """Both swings at ``z``: ``res = (code, F, s, F'', J1, J2, peak1, peak2)``.

    ``code``: 1 both reachable, 0 not (``s`` infinite), -1 no ``z`` can serve (two
    unreachable swings pulling apart, or a degenerate direction), 2 a swing failed.
    """
    res[0], res[1], res[2], res[3] = 1.0, 0.0, 0.0, 0.0
    pull = 0.0
    for k in range(2):
        _swing(ths[k], dev, k, z, u_max, mode, warm, ev)
        res[4 + k], res[6 + k] = ev[1], ev[4]
        if ev[0] == FAILED:
            res[0] = 2.0
            return
        if ev[0] == INFEASIBLE:
            res[0] = 0.0
        if math.isnan(ev[2]) or (pull != 0.0 and ev[2] != pull and math.isinf(ev[2])):
            res[0] = -1.0
            return
        if math.isinf(ev[2]):
            pull = ev[2]
        else:
            res[2] += ev[2]
            res[3] += ev[3]
        res[1] += ev[1]
    if pull != 0.0:
        res[2] = pull


@njit
def _cut(a, b, c0, c1, lim):
    """``[a, b]`` cut to ``|c0 + c1 z| <= lim`` (empty: ``a > b``)."""
    if c1 != 0.0:
        t1, t2 = (-lim - c0) / c1, (lim - c0) / c1
        return max(a, min(t1, t2)), min(b, max(t1, t2))
    if abs(c0) > lim:
        return math.inf, -math.inf
    return a, b


@njit
def _interval(ths, con, dev, lmax, u_max):
    """The interval of ``z`` the step lengths allow, cut where no swing can reach.

    The cut is ``|d1| <= u_max int|sin|`` for each swing's position row (a bracket of the
    reachable landings); ``u_max = 0``: the step lengths alone.
    """
    a, b = -math.inf, math.inf
    for k in range(2):
        a, b = _cut(a, b, con[k, 0], con[k, 1], lmax)
        if u_max > 0.0:
            a, b = _cut(a, b, dev[2 * k, 0], dev[2 * k, 1], u_max * abs_sin_integral(ths[k]))
    if b < a <= b + EMPTY_TOL * (1.0 + abs(a)):  # empty by rounding (both step lengths bind)
        a = b = min(max(0.5 * (a + b), -lmax), lmax)  # the first step length exactly
    return a, b


@njit
def plan_at(p, th1, th2, u_max, ws, out):
    """The best first landing of the two-step plan at durations ``(th1, th2)``.

    Parameters
    ----------
    p : numpy.ndarray
        The case row of :mod:`~lipsl.recovery.plan_layout` (sagittal, point feet).
    th1, th2 : float
        ``omega0 T_1``, ``omega0 T_2`` [-].
    u_max : float
        Bound ``tau_max / (m z0 omega0^2)`` [m].
    ws : tuple
        :func:`plan_workspace` (its warm starts carry over between calls).
    out : numpy.ndarray
        Result, :data:`N_RES` entries (module constants).
    """
    sd, res, con, dev, aff, warm, ev = ws
    ths = np.array([th1, th2])
    free = p[FREE] > 0.5
    mode = SIN if free else BOTH
    fill_step_data(p, 2, ths, sd)
    chain(sd, 2, p[STATE : STATE + 4], 0.0, 1, False, res, con, dev, aff)
    out[:] = math.nan
    out[0] = 0.0
    out[8], out[9] = _interval(ths, con, dev, p[LMAX], 0.0)
    a, b = _interval(ths, con, dev, p[LMAX], u_max)
    if not a <= b:
        return
    r = np.zeros(8)
    z = _bracket(ths, dev, a, b, u_max, mode, warm, ev, r)
    if r[0] == 2.0:
        out[0] = 2.0
    if r[0] != 1.0 or not math.isfinite(z):
        return
    zz = np.array([z])
    out[0], out[1], out[2] = 1.0, r[1], z
    out[3], out[4], out[5], out[6] = r[4], r[5], r[6], r[7]
    out[7] = affine(aff[0], zz, 1)


@njit
def _bracket(ths, dev, a, b, u_max, mode, warm, ev, r):
    """The minimiser of ``F`` on ``[a, b]`` (``r`` holds the signal there; NaN: none)."""
    _signal(ths, dev, a, u_max, mode, warm, ev, r)
    if r[0] < 0.0 or r[0] == 2.0 or (r[2] >= 0.0 and r[0] == 0.0):
        return math.nan
    if r[2] >= 0.0 or a == b:
        return a
    _signal(ths, dev, b, u_max, mode, warm, ev, r)
    if r[0] < 0.0 or r[0] == 2.0 or (r[2] <= 0.0 and r[0] == 0.0):
        return math.nan
    if r[2] <= 0.0:
        return b
    lo, hi = a, b
    z = 0.5 * (a + b)
    _signal(ths, dev, z, u_max, mode, warm, ev, r)
    for _ in range(200):
        if r[0] < 0.0 or r[0] == 2.0:
            return math.nan
        s, h = r[2], r[3]
        if s == 0.0:
            break
        if s < 0.0:
            lo = z
        else:
            hi = z
        if hi - lo <= Z_RTOL * (1.0 + abs(z)):
            break
        zn = 0.5 * (lo + hi)
        newton = math.isfinite(s) and h > 0.0 and lo < z - s / h < hi
        if newton:
            zn = z - s / h
        small = newton and abs(zn - z) <= NEWTON_RTOL * (1.0 + abs(z))
        z = zn
        _signal(ths, dev, z, u_max, mode, warm, ev, r)
        if small and r[0] == 1.0:
            break
    if r[0] == 1.0:
        return z
    for zz in (lo, hi):
        _signal(ths, dev, zz, u_max, mode, warm, ev, r)
        if r[0] == 1.0:
            return zz
    return math.nan


@njit
def plan_grid(p, u_max, t1, t2, vals):
    """``vals[i, j]``: the best cost ``F*`` at durations ``(t1[i], t2[i, j])`` [m^2].

    ``inf`` where no plan exists; returns 2 if a bounded swing failed, else 0.
    """
    ws = plan_workspace()
    out = np.zeros(N_RES)
    flag = 0
    for i in range(t2.shape[0]):
        for j in range(t2.shape[1]):
            plan_at(p, t1[i], t2[i, j], u_max, ws, out)
            vals[i, j] = out[1] if out[0] == 1.0 else math.inf
            if out[0] == 2.0:
                flag = 2
    return flag


@njit
def _gauge_max(ths, dev, z, mode):
    """``max_k u_min_k(z)``: the least bound that reaches both swings' endpoints [m]."""
    g = 0.0
    for k in range(2):
        d1 = dev[2 * k, 0] + dev[2 * k, 1] * z
        d2 = dev[2 * k + 1, 0] + dev[2 * k + 1, 1] * z
        g = max(g, minimum_bound(ths[k], d1, d2, mode)[0])
    return g


@njit
def least_bound(p, th1, th2, u_cap, ws):
    """The least bound ``min_z max(u_min_1, u_min_2)`` [m] at durations ``(th1, th2)``.

    ``z`` in the interval of the step lengths (cut where a bound ``u_cap`` could reach the
    landings); a golden-section search of the convex maximum of the two gauges. ``inf``
    where the interval is empty.
    """
    sd, res, con, dev, aff = ws[0], ws[1], ws[2], ws[3], ws[4]
    ths = np.array([th1, th2])
    mode = SIN if p[FREE] > 0.5 else BOTH
    fill_step_data(p, 2, ths, sd)
    chain(sd, 2, p[STATE : STATE + 4], 0.0, 1, False, res, con, dev, aff)
    a, b = _interval(ths, con, dev, p[LMAX], u_cap)
    if not a <= b:
        return math.inf
    r = 0.5 * (math.sqrt(5.0) - 1.0)
    x1, x2 = b - r * (b - a), a + r * (b - a)
    f1, f2 = _gauge_max(ths, dev, x1, mode), _gauge_max(ths, dev, x2, mode)
    for _ in range(80):
        if b - a <= 1e-13 * (1.0 + abs(a)):
            break
        if f1 <= f2:
            b, x2, f2 = x2, x1, f1
            x1 = b - r * (b - a)
            f1 = _gauge_max(ths, dev, x1, mode)
        else:
            a, x1, f1 = x1, x2, f2
            x2 = a + r * (b - a)
            f2 = _gauge_max(ths, dev, x2, mode)
    return min(f1, f2, _gauge_max(ths, dev, a, mode), _gauge_max(ths, dev, b, mode))


@njit
def bound_grid(p, u_cap, t1, t2, vals):
    """``vals[i, j]`` = :func:`least_bound` at ``(t1[i], t2[i, j])``."""
    ws = plan_workspace()
    for i in range(t2.shape[0]):
        for j in range(t2.shape[1]):
            vals[i, j] = least_bound(p, t1[i], t2[i, j], u_cap, ws)
