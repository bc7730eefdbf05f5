r"""The compiled refinement of the torque-limited two-step duration search (bounded Nelder-Mead).

:mod:`lipsl.recovery.torque_plan_search` tabulates a reduced cost on a unit square of
durations and refines its best grid points here. :func:`square_durations` maps the square
onto the durations the step lengths allow; :func:`cost` is one of the two functions refined
on it (``PLAN``: the best plan's cost ``F*``; ``GAUGE``: the least torque bound that admits a
plan, over the bound); :func:`minimize` is the Nelder-Mead method (Nelder & Mead 1965) with
the standard coefficients (reflection 1, expansion 2, contraction 1/2, shrink 1/2) and every
trial point clipped into the square, step for step the algorithm of
``scipy.optimize.minimize(method="Nelder-Mead", bounds=...)`` (SciPy 1.17) from an explicit
initial simplex. It stops when every vertex lies within ``xatol`` of the best in each
coordinate and every vertex's cost within ``fatol`` of the best one (an infinite cost never
satisfies that), or after ``maxfev`` evaluations.

The cost is chosen by a code, not passed as a function: numba does not cache a function
that takes another as an argument in this form (it embeds the callee's address).
"""

from __future__ import annotations

import math

import numpy as np

from ..model.compiled import njit
from .torque_plan import least_bound, plan_at

__all__ = ["CHI", "GAUGE", "PLAN", "PSI", "RHO", "SIGMA", "cost", "minimize", "square_durations"]

#: Reflection, expansion, contraction and shrink coefficients (the standard ones).
RHO, CHI, PSI, SIGMA = 1.0, 2.0, 0.5, 0.5
#: Codes of :func:`cost`: the best plan's cost, the least bound over the bound.
PLAN, GAUGE = 0, 1


@njit
def square_durations(sq, r, s):
    """``(Theta_1, Theta_2)`` of the point ``(r, s)`` of the unit square.

    ``sq = (lo, hi, l_max, |xi_0|, Theta_1^max)``
    (:class:`lipsl.recovery.torque_plan_search._Square`).
    """
    lo, hi, lmax, xi0, t1max = sq
    t1 = lo + r * (t1max - lo)
    t2max = hi
    gap = xi0 * math.exp(t1) - lmax
    if math.isfinite(lmax) and gap > 0.0:
        t2max = min(hi, math.log(lmax / gap))
    return t1, lo + s * (max(t2max, lo) - lo)


@njit
def cost(kind, r, s, ctx):
    """The function ``kind`` at ``(r, s)``; ``ctx = (row, u_max, sq, workspace, result)``.

    ``PLAN``: ``F*`` [m^2], the best plan's cost (:func:`~lipsl.recovery.torque_plan.plan_at`,
    its answer left in ``result``), ``inf`` without one. ``GAUGE``: the least bound
    (:func:`~lipsl.recovery.torque_plan.least_bound`, searched up to twice ``u_max``) over
    ``u_max`` [-].
    """
    row, u_max, sq, ws, res = ctx
    t1, t2 = square_durations(sq, r, s)
    if kind == GAUGE:
        return least_bound(row, t1, t2, 2.0 * u_max, ws) / u_max
    plan_at(row, t1, t2, u_max, ws, res)
    return res[1] if res[0] == 1.0 else math.inf


@njit
def _clip(v, lo, hi):
    return min(max(v, lo), hi)


@njit
def _sort(sim, fsim):
    """Order the vertices by cost, ties in their present order (a stable insertion sort)."""
    for i in range(1, 3):
        f, x, y = fsim[i], sim[i, 0], sim[i, 1]
        k = i
        while k > 0 and fsim[k - 1] > f:
            fsim[k], sim[k, 0], sim[k, 1] = fsim[k - 1], sim[k - 1, 0], sim[k - 1, 1]
            k -= 1
        fsim[k], sim[k, 0], sim[k, 1] = f, x, y


@njit
def _converged(sim, fsim, xatol, fatol):
    for k in range(1, 3):
        for d in range(2):
            if not abs(sim[k, d] - sim[0, d]) <= xatol:
                return False
        if not abs(fsim[0] - fsim[k]) <= fatol:
            return False
    return True


@njit
def minimize(kind, ctx, simplex, xatol, fatol, maxfev, lo=0.0, hi=1.0):
    """Nelder-Mead of :func:`cost` ``kind`` from ``simplex`` (3 x 2) inside ``[lo, hi]^2``.

    Parameters
    ----------
    kind : int
        ``PLAN`` or ``GAUGE`` (:func:`cost`).
    ctx : tuple
        Passed to :func:`cost`.
    simplex : numpy.ndarray
        The initial vertices, shape ``(3, 2)`` (reflected at ``hi`` and clipped into the
        box, as SciPy does; not modified).
    xatol, fatol : float
        Absolute tolerances on the vertices and on their costs.
    maxfev : int
        Evaluations at most.
    lo, hi : float, optional
        The box in each coordinate, default the unit square.

    Returns
    -------
    x, y, f : float
        The best vertex and its cost.
    nfev : int
        Evaluations made.
    """
    sim = np.empty((3, 2))
    fsim = np.empty(3)
    for k in range(3):
        for d in range(2):  # a vertex beyond the upper bound is reflected into the box
            v = simplex[k, d]
            sim[k, d] = _clip(2.0 * hi - v if v > hi else v, lo, hi)
    nfev = 0
    for k in range(3):
        if nfev >= maxfev:
            fsim[k] = np.inf
            continue
        fsim[k] = cost(kind, sim[k, 0], sim[k, 1], ctx)
        nfev += 1
    _sort(sim, fsim)
    while nfev < maxfev and not _converged(sim, fsim, xatol, fatol):
        bx, by = 0.5 * (sim[0, 0] + sim[1, 0]), 0.5 * (sim[0, 1] + sim[1, 1])
        wx, wy = sim[2, 0], sim[2, 1]
        xr = _clip((1 + RHO) * bx - RHO * wx, lo, hi), _clip((1 + RHO) * by - RHO * wy, lo, hi)
        fxr = cost(kind, xr[0], xr[1], ctx)
        nfev += 1
        new, fnew, shrink = xr, fxr, False
        if fxr < fsim[0]:
            a = RHO * CHI
            xe = _clip((1 + a) * bx - a * wx, lo, hi), _clip((1 + a) * by - a * wy, lo, hi)
            if nfev >= maxfev:
                break
            fxe = cost(kind, xe[0], xe[1], ctx)
            nfev += 1
            if fxe < fxr:
                new, fnew = xe, fxe
        elif not fxr < fsim[1]:
            if nfev >= maxfev:
                break
            if fxr < fsim[2]:  # outside contraction
                a = PSI * RHO
                xc = _clip((1 + a) * bx - a * wx, lo, hi), _clip((1 + a) * by - a * wy, lo, hi)
                fxc = cost(kind, xc[0], xc[1], ctx)
                nfev += 1
                new, fnew, shrink = xc, fxc, not fxc <= fxr
            else:  # inside contraction
                xc = (
                    _clip((1 - PSI) * bx + PSI * wx, lo, hi),
                    _clip((1 - PSI) * by + PSI * wy, lo, hi),
                )
                fxc = cost(kind, xc[0], xc[1], ctx)
                nfev += 1
                new, fnew, shrink = xc, fxc, not fxc < fsim[2]
        if shrink:
            for k in range(1, 3):
                for d in range(2):
                    sim[k, d] = _clip(sim[0, d] + SIGMA * (sim[k, d] - sim[0, d]), lo, hi)
                if nfev >= maxfev:
                    break
                fsim[k] = cost(kind, sim[k, 0], sim[k, 1], ctx)
                nfev += 1
        else:
            sim[2, 0], sim[2, 1], fsim[2] = new[0], new[1], fnew
        _sort(sim, fsim)
    return sim[0, 0], sim[0, 1], fsim[0], nfev
