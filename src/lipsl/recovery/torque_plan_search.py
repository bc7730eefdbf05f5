"""The torque-limited two-step plan: global search over the two durations (sagittal).

The reduced cost ``F*(Theta_1, Theta_2)`` (the best first landing at fixed durations, exact:
:func:`lipsl.recovery.torque_plan.plan_at`) is tabulated on a grid over
``[omega0 T_min, omega0 T_max]^2`` (spacing :data:`GRID`); the best separated discrete local
minima (:data:`N_STARTS`, grid points next to the region without a plan included) start a
bounded Nelder-Mead search (SciPy), which copes with ``F* = +inf`` where no landing serves
and with optima on the curve where both step lengths bind. No grid point with a plan: no
plan (as the planner without the bound; a window of durations narrower than the grid is
missed). The answer is the plan at the best refined durations, as an output row of the
planner (:func:`lipsl.recovery.plan_layout.n_out`), decoded by
:func:`lipsl.recovery.step_plan.decode`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..swing.cost import TORQUE_RTOL
from . import plan_layout as L
from .multistep import case_row, plan_rows
from .step_plan import StepPlan, decode, infeasible, row_info
from .torque_plan import N_RES, bound_grid, least_bound, plan_at, plan_grid, plan_workspace

__all__ = ["GRID", "N_STARTS", "torque_plan_row", "torque_two_step"]

#: Grid spacing in ``omega0 T`` of each duration.
GRID = 0.1
#: Discrete local minima refined.
N_STARTS = 3
#: Nelder-Mead tolerances: durations (absolute, ``omega0 T``) and cost (relative).
XATOL, FRTOL = 1e-10, 1e-14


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


def _refine(cost, start, lo, hi, scale, size=0.5 * GRID, xatol=XATOL):
    """Bounded Nelder-Mead from ``start`` (simplex of ``size``); the best point and cost."""
    from scipy.optimize import minimize  # imported here: it would slow every CLI start

    simplex = [np.array(start, float)]
    for k in range(2):
        v = np.array(start, float)
        v[k] += size if v[k] + size <= hi else -size
        simplex.append(v)
    res = minimize(
        cost,
        np.asarray(start, float),
        method="Nelder-Mead",
        bounds=[(lo, hi), (lo, hi)],
        options={
            "initial_simplex": np.array(simplex),
            "xatol": xatol,
            "fatol": FRTOL * scale,
            "maxiter": 4000,
            "maxfev": 8000,
        },
    )
    return np.clip(res.x, lo, hi), float(res.fun)


def _on_curve(width, t1, lo, hi):
    """``Theta_2`` where the interval of landings collapses at ``Theta_1 = t1`` (or NaN)."""
    from scipy.optimize import brentq

    w_lo, w_hi = width(t1, lo), width(t1, hi)
    if not (w_lo >= 0.0) != (w_hi >= 0.0):
        return math.nan
    t2 = brentq(lambda t: width(t1, t), lo, hi, xtol=1e-15, rtol=1e-15)
    step = (1e-15 * (1.0 + t2)) * (1.0 if w_hi >= 0.0 else -1.0)
    for _ in range(60):  # onto the side with landings: every step length within its bound
        if width(t1, t2) >= 0.0:
            return t2
        t2 += step
        step *= 2.0
    return math.nan


def _along_curve(cost, width, th, lo, hi):
    """The best point near ``th`` on the curve where both step lengths bind.

    Brent in ``Theta_1`` with ``Theta_2`` on the curve; ``th`` itself if none is found.
    """
    from scipy.optimize import minimize_scalar

    def on_curve(t1):
        t2 = _on_curve(width, float(t1), lo, hi)
        return np.array([t1, t2])

    def f(t1):
        pt = on_curve(t1)
        c = cost(pt) if math.isfinite(pt[1]) else math.inf
        return c if math.isfinite(c) else 1e300

    a, b = max(lo, th[0] - GRID), min(hi, th[0] + GRID)
    r = minimize_scalar(f, bounds=(a, b), method="bounded", options={"xatol": 1e-12})
    best = min((float(r.x), a, b), key=f)
    return on_curve(best) if f(best) < 1e300 else th


def _feasible_point(row, u_max, grid):
    """No grid point has a plan: look for a window narrower than the grid.

    The least bound at each duration pair (:func:`least_bound`, the maximum of the two
    swings' minimum bounds minimised over the landing) is tabulated and minimised by
    Nelder-Mead from its discrete local minima below ``2 u_max``. Returns a duration pair
    with a plan (or ``None``) and the least bound found [m].
    """
    vals = np.empty((grid.size, grid.size))
    bound_grid(row, 2.0 * u_max, grid, vals)
    vals[vals > 2.0 * u_max] = np.inf
    ws = plan_workspace()
    least = float(np.min(vals)) if vals.size else math.inf
    lo, hi = float(grid[0]), float(grid[-1])
    for i, j in _starts(vals):
        th, g = _refine(
            lambda t: least_bound(row, float(t[0]), float(t[1]), 2.0 * u_max, ws) / u_max,
            (grid[i], grid[j]), lo, hi, 1e4, xatol=1e-7,
        )  # fmt: skip
        least = min(least, g * u_max)
        if g < 1.0 - 1e-9:
            return th, least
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
    lo, hi, lmax = float(row[L.LO]), float(row[L.HI]), float(row[L.LMAX])
    n = max(2, int(math.ceil((hi - lo) / GRID - 1e-9)) + 1)
    grid = np.linspace(lo, hi, n) if hi > lo else np.array([lo, lo])
    vals = np.empty((grid.size, grid.size))
    if plan_grid(row, u_max, grid, vals) == 2:
        raise RuntimeError("torque-limited plan: a bounded swing did not converge")
    out = np.full(L.n_out(2), math.nan)
    out[0] = 0.0
    starts = [((grid[i], grid[j]), vals[i, j], 0.5 * GRID) for i, j in _starts(vals)]
    if not starts:
        th, least = _feasible_point(row, u_max, grid)
        if th is None:
            return out, least
        starts = [(tuple(th), 1.0, 1e-3)]
    ws, res = plan_workspace(), np.zeros(N_RES)

    def cost(th):
        plan_at(row, float(th[0]), float(th[1]), u_max, ws, res)
        return res[1] if res[0] == 1.0 else math.inf

    def width(t1, t2):
        plan_at(row, t1, t2, u_max, ws, res)
        return res[9] - res[8]

    best_th, best = None, math.inf
    for start, scale, size in starts:
        th, f = _refine(cost, start, lo, hi, scale, size)
        cands = [th]
        if math.isfinite(lmax):  # where both step lengths bind: along their curve, then NM
            on = _along_curve(cost, width, th, lo, hi)
            cands += [on, _refine(cost, on, lo, hi, f, 1e-3)[0]]
        for th in cands:
            f = cost(th)
            if f < best or (f <= best * (1 + 1e-11) and sum(th) < sum(best_th)):
                best_th, best = th, f
    plan_at(row, float(best_th[0]), float(best_th[1]), u_max, ws, res)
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
