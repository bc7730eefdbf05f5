r"""Bounded Nelder-Mead in two variables, compiled: the refinement of the two-step duration search.

The torque-limited two-step plan (:mod:`lipsl.recovery.torque_plan_search`) minimises a
reduced cost over a unit square of durations from the best points of a grid. Its cost is a
compiled kernel of a few microseconds, so the refinement runs compiled too: :func:`minimize`
is the Nelder-Mead method (Nelder & Mead 1965) with the standard coefficients (reflection 1,
expansion 2, contraction 1/2, shrink 1/2) and every trial point clipped into the box, step
for step the algorithm of ``scipy.optimize.minimize(method="Nelder-Mead", bounds=...)``
(SciPy 1.17) with an explicit initial simplex. It stops when every vertex lies within
``xatol`` of the best in each coordinate and every vertex's cost within ``fatol`` of the
best one (an infinite cost never satisfies that), or after ``maxfev`` evaluations.

The cost is a compiled function ``cost(x, y, ctx) -> float`` passed in (a compile-time
constant, as in :func:`lipsl.step.search.search`), ``ctx`` the case's data as a tuple.
"""

from __future__ import annotations

import numpy as np

from ..model.compiled import njit

__all__ = ["RHO", "CHI", "PSI", "SIGMA", "minimize"]

#: Reflection, expansion, contraction and shrink coefficients (the standard ones).
RHO, CHI, PSI, SIGMA = 1.0, 2.0, 0.5, 0.5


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
def minimize(cost, ctx, simplex, lo, hi, xatol, fatol, maxfev):
    """Nelder-Mead from ``simplex`` (3 x 2) inside the box ``[lo, hi]^2``.

    Parameters
    ----------
    cost : compiled function
        ``cost(x, y, ctx)``, the value to minimise (``inf`` where undefined).
    ctx : tuple
        Passed to ``cost``.
    simplex : numpy.ndarray
        The initial vertices, shape ``(3, 2)`` (reflected at ``hi`` and clipped into the
        box, as SciPy does; not modified).
    lo, hi : float
        The box in each coordinate.
    xatol, fatol : float
        Absolute tolerances on the vertices and on their costs.
    maxfev : int
        Evaluations at most.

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
        fsim[k] = cost(sim[k, 0], sim[k, 1], ctx)
        nfev += 1
    _sort(sim, fsim)
    while nfev < maxfev and not _converged(sim, fsim, xatol, fatol):
        bx, by = 0.5 * (sim[0, 0] + sim[1, 0]), 0.5 * (sim[0, 1] + sim[1, 1])
        wx, wy = sim[2, 0], sim[2, 1]
        xr = _clip((1 + RHO) * bx - RHO * wx, lo, hi), _clip((1 + RHO) * by - RHO * wy, lo, hi)
        fxr = cost(xr[0], xr[1], ctx)
        nfev += 1
        new, fnew, shrink = xr, fxr, False
        if fxr < fsim[0]:
            a = RHO * CHI
            xe = _clip((1 + a) * bx - a * wx, lo, hi), _clip((1 + a) * by - a * wy, lo, hi)
            if nfev >= maxfev:
                break
            fxe = cost(xe[0], xe[1], ctx)
            nfev += 1
            if fxe < fxr:
                new, fnew = xe, fxe
        elif not fxr < fsim[1]:
            if nfev >= maxfev:
                break
            if fxr < fsim[2]:  # outside contraction
                a = PSI * RHO
                xc = _clip((1 + a) * bx - a * wx, lo, hi), _clip((1 + a) * by - a * wy, lo, hi)
                fxc = cost(xc[0], xc[1], ctx)
                nfev += 1
                new, fnew, shrink = xc, fxc, not fxc <= fxr
            else:  # inside contraction
                xc = (
                    _clip((1 - PSI) * bx + PSI * wx, lo, hi),
                    _clip((1 - PSI) * by + PSI * wy, lo, hi),
                )
                fxc = cost(xc[0], xc[1], ctx)
                nfev += 1
                new, fnew, shrink = xc, fxc, not fxc < fsim[2]
        if shrink:
            for k in range(1, 3):
                for d in range(2):
                    sim[k, d] = _clip(sim[0, d] + SIGMA * (sim[k, d] - sim[0, d]), lo, hi)
                if nfev >= maxfev:
                    break
                fsim[k] = cost(sim[k, 0], sim[k, 1], ctx)
                nfev += 1
        else:
            sim[2, 0], sim[2, 1], fsim[2] = new[0], new[1], fnew
        _sort(sim, fsim)
    return sim[0, 0], sim[0, 1], fsim[0], nfev
