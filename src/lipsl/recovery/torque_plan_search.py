"""The torque-limited two-step plan: global search over the two durations (sagittal).

The step lengths allow a landing ``p_1`` at durations ``(Theta_1, Theta_2)`` exactly when
the capture point at the first touchdown, ``xi_1 = xi_0 e^{Theta_1}``, lies within
``l_max e^{-Theta_2}`` of ``[-l_max, l_max]``: for each ``Theta_1`` up to
``Theta_1^max = ln(l_max (1 + e^{-Theta_lo}) / |xi_0|)`` the durations ``Theta_2`` up to
``Theta_2^max(Theta_1) = ln(l_max / (|xi_1| - l_max))`` (closed forms; no limit: the
duration bounds). The search runs in the unit square ``(r, s)``, ``Theta_1 = lo + r
(Theta_1^max - lo)``, ``Theta_2 = lo + s (Theta_2^max(Theta_1) - lo)``, so the curve where
both step lengths bind, where optima often lie, is the side ``s = 1``. The reduced cost
``F*`` (the best first landing at fixed durations, exact:
:func:`lipsl.recovery.torque_plan.plan_at`) is tabulated on a grid of the square (as many
points a side as a spacing :data:`GRID` of the durations gives); the best separated discrete
local minima (:data:`N_STARTS`, points next to the region without a plan included) start a
bounded Nelder-Mead search (compiled, :mod:`lipsl.recovery.torque_plan_refine`), which copes with
``F* = +inf`` where a swing cannot reach and with optima on the sides. No grid point with a
plan: the least bound that admits one is tabulated and minimised the same way (a window
narrower than the grid); below the bound, a plan from there, else none, with that least
bound. The answer is the plan at the best refined durations, as an output row of the planner
(:func:`lipsl.recovery.plan_layout.n_out`), decoded by :func:`lipsl.recovery.step_plan.decode`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..swing.cost import TORQUE_RTOL
from . import plan_layout as L
from .multistep import case_row, plan_rows
from .step_plan import StepPlan, decode, infeasible, row_info
from .torque_plan import N_RES, bound_grid, plan_at, plan_grid, plan_workspace
from .torque_plan_refine import GAUGE, PLAN, cost, minimize, square_durations

__all__ = ["GRID", "N_STARTS", "torque_plan_row", "torque_two_step"]

#: Grid spacing in ``omega0 T`` of each duration (the grid's size).
GRID = 0.1
#: Discrete local minima refined.
N_STARTS = 3
#: Nelder-Mead tolerances: ``(r, s)`` (absolute) and cost (relative).
XATOL, FRTOL = 1e-11, 1e-14
#: Nelder-Mead's evaluations at most, per start.
MAX_EVALS = 2000


class _Square:
    """The map of the unit square ``(r, s)`` onto the durations the step lengths allow."""

    def __init__(self, row):
        lo, hi = float(row[L.LO]), float(row[L.HI])
        lmax = float(row[L.LMAX])
        xi0 = abs(float(row[L.STATE] + row[L.STATE + 1]))
        t1max = hi
        if math.isfinite(lmax) and xi0 > 0.0:
            reach = math.log(lmax * (1 + math.exp(-lo)) / xi0)
            t1max = max(lo, min(hi, reach))  # below lo: no plan (inf costs)
        self.lo, self.hi = lo, hi
        self.params = (lo, hi, lmax, xi0, t1max)

    def durations(self, r, s):
        """``(Theta_1, Theta_2)`` of ``(r, s)``."""
        return square_durations(self.params, float(r), float(s))

    def grid(self):
        """Grid of the square: ``Theta_1`` (n,) and ``Theta_2`` (n, n) [-]."""
        n = max(2, int(math.ceil((self.hi - self.lo) / GRID - 1e-9)) + 1)
        u = np.linspace(0.0, 1.0, n)
        t2 = np.empty((n, n))
        t1 = np.empty(n)
        for i, r in enumerate(u):
            for j, s in enumerate(u):
                t1[i], t2[i, j] = self.durations(r, s)
        return u, t1, t2


def _starts(vals: np.ndarray) -> list[tuple[int, int]]:
    """Up to :data:`N_STARTS` separated discrete local minima of the grid (finite values)."""
    n = vals.shape[0]
    pad = np.full((n + 2, n + 2), np.inf)
    pad[1:-1, 1:-1] = vals
    is_min = np.isfinite(vals)
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di or dj:
                is_min &= vals <= pad[1 + di : n + 1 + di, 1 + dj : n + 1 + dj]
    cand = sorted(zip(*np.nonzero(is_min), strict=True), key=lambda ij: vals[ij])
    chosen: list[tuple[int, int]] = []
    for i, j in cand:
        if all(max(abs(i - a), abs(j - b)) > 1 for a, b in chosen):
            chosen.append((int(i), int(j)))
        if len(chosen) == N_STARTS:
            break
    return chosen


def _refine(kind, ctx, start, scale, size, xatol=XATOL):
    """Bounded Nelder-Mead of ``kind`` from ``start`` (simplex of ``size``): point and cost."""
    simplex = np.empty((3, 2))
    simplex[:] = start
    for k in range(2):
        simplex[k + 1, k] += size if start[k] + size <= 1.0 else -size
    r, s, f, _ = minimize(kind, ctx, simplex, xatol, FRTOL * scale, MAX_EVALS)
    return (r, s), f


def _feasible_point(row, u_max, sq):
    """No grid point has a plan: look for a window narrower than the grid.

    The least bound at each grid point (:func:`~lipsl.recovery.torque_plan.least_bound`, the
    maximum of the two swings' minimum bounds minimised over the landing) is tabulated and
    minimised by Nelder-Mead from its discrete local minima below ``2 u_max``. Returns a
    point ``(r, s)`` with a plan (or ``None``) and the least bound found [m].
    """
    u, t1, t2 = sq.grid()
    vals = np.empty(t2.shape)
    bound_grid(row, 2.0 * u_max, t1, t2, vals)
    vals[vals > 2.0 * u_max] = np.inf
    ctx = (row, float(u_max), sq.params, plan_workspace(), np.zeros(N_RES))
    least = float(np.min(vals))
    for i, j in _starts(vals):
        rs, g = _refine(GAUGE, ctx, (u[i], u[j]), 1e4, 0.5 * u[1], xatol=1e-9)
        least = min(least, g * u_max)
        if g < 1.0 - 1e-9:
            return rs, least
    return None, least


def torque_plan_row(row: np.ndarray, u_max: float):
    """The torque-limited two-step plan of one case row (sagittal, point feet).

    Parameters
    ----------
    row : numpy.ndarray
        The case row of :mod:`~lipsl.recovery.plan_layout` (``N_IN`` entries).
    u_max : float
        Bound ``tau_max / (m z0 omega0^2)`` [m].

    Returns
    -------
    out : numpy.ndarray
        The planner's output row (:func:`~lipsl.recovery.plan_layout.n_out` of 2): status
        0 (no plan) or 1, costs ``Jhat`` [m^2], per step duration, landing, costs and peaks.
    least : float
        Without a plan, the least bound found that would admit one [m] (``inf``: none below
        twice ``u_max``); NaN with a plan.
    """
    sq = _Square(row)
    u, t1, t2 = sq.grid()
    vals = np.empty(t2.shape)
    if plan_grid(row, u_max, t1, t2, vals) == 2:
        raise RuntimeError("torque-limited plan: a bounded swing did not converge")
    out = np.full(L.n_out(2), math.nan)
    out[0] = 0.0
    starts = [((u[i], u[j]), vals[i, j], 0.5 * u[1]) for i, j in _starts(vals)]
    if not starts:
        rs, least = _feasible_point(row, u_max, sq)
        if rs is None:
            return out, least
        starts = [(tuple(rs), 1.0, 1e-3)]
    ws, res = plan_workspace(), np.zeros(N_RES)
    ctx = (row, float(u_max), sq.params, ws, res)
    best_th, best = None, math.inf
    for start, scale, size in starts:
        rs, _ = _refine(PLAN, ctx, start, scale, size)
        f, th = cost(PLAN, rs[0], rs[1], ctx), sq.durations(*rs)
        if f < best or (f <= best * (1 + 1e-11) and sum(th) < sum(best_th)):
            best_th, best = th, f
    plan_at(row, best_th[0], best_th[1], u_max, ws, res)
    out[:4] = (1.0, res[1], res[1], 0.0)
    for k in range(2):
        pos = res[2] if k == 0 else res[7]
        out[4 + 7 * k : 11 + 7 * k] = (best_th[k], pos, 0.0, res[3 + k], 0.0, res[5 + k], 0.0)
    out[4 + 14 : 8 + 14] = (res[7], 0.0, 0.0, 0.0)
    return out, math.nan


def torque_two_step(case: dict, max_torque: float, touchdown: str) -> StepPlan:
    """The optimal two-step plan of one sagittal point-foot case under ``|tau| <= max_torque``.

    Parameters
    ----------
    case : dict
        Plain dimensionless inputs as for :func:`lipsl.recovery.multistep.plan_steps`
        (``state``, ``theta_bounds``, ``max_step_length``, ``scales``; point feet, no pull).
    max_torque : float
        Bound on the swing torque [N m].
    touchdown : {"zero", "free"}
        Touchdown-velocity condition.

    Returns
    -------
    StepPlan
        The planner's plan without the bound when it respects it (the same numbers);
        otherwise the torque-limited plan (``"max_torque"`` among its binding constraints),
        or an infeasible plan naming ``max_torque`` with the least bound found.
    """
    lo, hi = case["theta_bounds"]
    lmax, scales = case["max_step_length"], case["scales"]
    w, s_tau = scales[0], scales[2]
    row = case_row(2, case["state"], (lo, hi), lmax, (0.0, 0.0), (0.0, 0.0), touchdown, None)
    info = row_info((lo, hi), lmax, None)
    free = plan_rows(2, row[None])[0]
    if not free[0] > 0.5:  # no plan even without the bound
        return infeasible(2, lmax, lo / w, None)
    if max(free[9], free[16]) * s_tau <= max_torque * (1 + TORQUE_RTOL):
        return decode(2, free, info, scales)
    out, least = torque_plan_row(row, max_torque / s_tau)
    if out[0] > 0.5:
        plan = decode(2, out, info, scales)
        return dataclasses.replace(
            plan, active_constraints=(*plan.active_constraints, "max_torque")
        )
    limits = f"steps of at most {lmax:.6g} m, " if math.isfinite(lmax) else ""
    found = (
        f"; the least bound found that admits one is {least * s_tau:.4g} N m"
        if math.isfinite(least)
        else ""
    )
    reason = (
        f"max_torque: no plan of up to 2 steps within the constraints ({limits}durations in "
        f"[{lo / w:.6g}, {hi / w:.6g}] s) keeps |tau| <= {max_torque:.6g} N m{found}"
    )
    return dataclasses.replace(
        infeasible(2, lmax, lo / w, None), active_constraints=("max_torque",), reason=reason
    )
