"""Discrete local minima of a cost tabulated on an ``n``-dimensional tensor grid (numba).

The multi-step planner (:mod:`~lipsl.recovery.plan_search`) tabulates its reduced cost on a
grid of durations and starts a local Newton refinement from the best separated minima found
here. The grid is flat, C order, ``na`` points per axis.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.compiled import njit

__all__ = ["digits", "local_minima"]


@njit
def local_minima(vals, na, n, k_max):
    """Flat indices of the ``k_max`` best separated discrete local minima of the grid.

    A point is a local minimum when no grid neighbour (all ``3^n - 1``) is lower; of two
    adjacent minima (a plateau) only the lower one is kept. Best first.
    """
    cv = np.full(k_max, math.inf)
    cf = np.full(k_max, -1, np.int64)
    ia = np.empty(n, np.int64)
    ib = np.empty(n, np.int64)
    cnt = 0
    for f in range(vals.shape[0]):
        v = vals[f]
        if not v < cv[k_max - 1]:
            continue
        digits(f, na, n, ia)
        if not _is_local_min(vals, na, n, ia, v):
            continue
        slot = -1
        for s in range(cnt):
            digits(cf[s], na, n, ib)
            near = True
            for k in range(n):
                if abs(ia[k] - ib[k]) > 1:
                    near = False
            if near:
                slot = s
        if slot >= 0 and not v < cv[slot]:
            continue
        if slot < 0:
            slot = k_max - 1 if cnt == k_max else cnt
            cnt = min(cnt + 1, k_max)
        cv[slot], cf[slot] = v, f
        while slot > 0 and cv[slot] < cv[slot - 1]:
            cv[slot], cv[slot - 1] = cv[slot - 1], cv[slot]
            cf[slot], cf[slot - 1] = cf[slot - 1], cf[slot]
            slot -= 1
    return cf[:cnt]


@njit
def digits(flat, na, n, out):
    """Write the ``n`` grid indices of the flat index ``flat`` (``na`` points per axis)."""
    r = flat
    for k in range(n - 1, -1, -1):
        out[k] = r % na
        r //= na


@njit
def _is_local_min(vals, na, n, ia, v):
    """Whether no grid neighbour of the point ``ia`` (all ``3^n - 1``) is below ``v``."""
    for code in range(3**n):
        q = code
        flat = 0
        inside = True
        for k in range(n):
            j = ia[k] + (q % 3) - 1
            q //= 3
            if j < 0 or j >= na:
                inside = False
            flat = flat * na + j
        if inside and vals[flat] < v:
            return False
    return True
