r"""Finite foot and waist pull: one recovery step, duration and landing point jointly (compiled).

A foot whose CoP can move inside a rectangle may land anywhere in the capture region of
:mod:`lipsl.recovery.capture_region` (both planes, conventions there). For each duration the
best landing point in each plane is a closed form (:mod:`lipsl.recovery.region_cost`: the
unconstrained minimiser of a convex quadratic clipped to the landing interval), which leaves
the 1-D reduced cost ``J*(Theta) = Jx*(Theta) + Jy*(Theta)``; it goes through the global
duration search of :mod:`lipsl.recovery.duration_search` on the durations where both landing
intervals are non-empty (:func:`~lipsl.recovery.capture_region.duration_window`), split at
the kinks where a leg limit takes over a bound. A pull still acting after lift-off enters the
free response and the capture landing (:mod:`lipsl.swing.forced`); a point foot is the
rectangle of zero size.

:func:`solve_step` solves one case (parameter array of
:data:`~lipsl.recovery.region_cost.PARAMS` plus the stance foot's CoP range); :func:`solve_steps`
runs it over a batch in fixed blocks on threads, and single calls use the same kernel, so
single calls and batches give identical answers. :func:`minimize_step` is the array API of the
sagittal step (the multi-step planner and the figures call it).
"""

from __future__ import annotations

import math

import numpy as np

from ..model.compiled import njit, run_blocks
from ..model.perturbation import effective_capture_point_hat
from ..step.capture_cost import capture_row
from ..step.core import ACTIVE_RTOL, BIT
from ..step.search import THETA_MAX, better, search
from ..swing import polynomial as P
from ..swing.forced import forced_peak_control, forced_swing_peak_hat
from . import region_cost as R
from .capture_region import (
    breakpoints,
    capture_interval,
    duration_window,
    landing_label,
    theta_cap,
)
from .region_table import region_table

__all__ = [
    "N_OUT",
    "capture_interval",
    "landing_label",
    "peak_torque_hat",
    "theta_cap",
    "NO_STEP",
    "OUT",
    "STEP",
    "case_params",
    "minimize_step",
    "region_table",
    "solve_row",
    "solve_step",
    "solve_steps",
]

#: Columns of the stance foot's CoP range, after :data:`~lipsl.recovery.region_cost.PARAMS`.
STANCE = ("stance_lo_x", "stance_hi_x", "stance_lo_y", "stance_hi_y")
N_CASE = R.N_PARAMS + len(STANCE)
#: Output columns of :func:`solve_step`.
OUT = (
    "status",  # STEP, NO_STEP, or an infeasible code (NO_X, NO_Y, NO_BOTH)
    "theta",
    "cost_x",
    "cost_y",
    "land_x",
    "land_y",
    "capture_x",
    "capture_y",
    "lo_x",
    "hi_x",
    "lo_y",
    "hi_y",
    "peak_x",
    "peak_y",
    "window_lo",
    "window_hi",
    "xi_x",
    "xi_y",
    "bits",  # binding constraints (bits of lipsl.step.core.CONSTRAINTS)
    "label_x",  # where the landing lies in the region: LABELS
    "label_y",
)
#: Codes of ``label_x``/``label_y``: inside, at the ``c - a`` end, at the ``c + b`` end, and
#: a point foot in that plane.
INTERIOR, MINUS_EDGE, PLUS_EDGE, POINT = 0, 1, 2, 3
N_OUT = len(OUT)
#: Status codes: a step; no step needed; no duration in the bounds has a non-empty landing
#: interval in x, in y, or in both at once.
STEP, NO_STEP, NO_X, NO_Y, NO_BOTH = 0, 1, 2, 3, 4
#: ``|xi|`` within this [m] of the stance foot's CoP range counts as inside (no step).
NO_STEP_TOLERANCE = 1e-12
#: Relative tolerance for labelling a landing point as on an edge of the region.
EDGE_TOL = 1e-7
_B_MIN_D, _B_MAX_D = BIT["min_duration"], BIT["max_duration"]
_B_LEN, _B_WMIN, _B_WMAX = BIT["max_step_length"], BIT["min_step_width"], BIT["max_step_width"]
#: Newton stops below this step in Theta (analytic derivatives / central differences).
_STEP_TOL_OPTIMAL = 1e-5
_STEP_TOL_POLYNOMIAL = 1e-7


@njit
def _window(p, o, th_min, th_max):
    xe = effective_capture_point_hat(p[o], p[o + 1], p[o + 4], p[R._TR])
    lo, hi = duration_window(xe, p[o + 5], p[o + 6], p[o + 7], p[o + 8])
    return xe, max(lo, th_min), min(hi, th_max)


@njit
def _split_points(p, lo, hi, lateral, out):
    """Kinks of ``J*`` inside ``(lo, hi)``, sorted, into ``out``; returns their number."""
    n = 0
    for o in (0, 9):
        if o == 9 and not lateral:
            break
        xe = effective_capture_point_hat(p[o], p[o + 1], p[o + 4], p[R._TR])
        t1, t2 = breakpoints(xe, p[o + 5], p[o + 6], p[o + 7], p[o + 8])
        for t in (t1, t2):
            if lo < t < hi:
                k = n
                while k > 0 and out[k - 1] > t:
                    out[k] = out[k - 1]
                    k -= 1
                out[k] = t
                n += 1
    return n


@njit
def _finish(p, theta, out):
    """Landing points, capture landings, intervals, plane costs and peaks at ``theta``."""
    family, free, tr = int(p[R._FAM]), p[R._FREE] != 0.0, p[R._TR]
    r = capture_row(theta)  # family optimal: one row and pull response for both planes
    u = R.unit_row(r, p) if family == P.OPTIMAL else (0.0, 0.0)
    out[1] = theta
    for o, c in ((0, 0), (9, 1)):
        if o == 9 and p[R._LAT] == 0.0:
            out[3], out[5], out[7], out[13] = 0.0, 0.0, 0.0, 0.0
            out[10], out[11] = -p[o + 5], p[o + 6]
            break
        if family == P.OPTIMAL:
            j, land, peak = R.landing_peak(r, p, o, u)
        else:
            j, land = R.plane_landing(theta, p, o)
            x0, nu0, s0, sig0, alpha = p[o], p[o + 1], p[o + 2], p[o + 3], p[o + 4]
            peak = forced_swing_peak_hat(theta, x0, nu0, s0, sig0, land, alpha, tr, family, free)
        cap = out[16 + c] * r[3]
        out[2 + c], out[4 + c], out[6 + c], out[12 + c] = j, land, cap, peak
        out[8 + 2 * c] = max(cap - p[o + 5], p[o + 7])
        out[9 + 2 * c] = min(cap + p[o + 6], p[o + 8])


@njit
def _label(offset, a, b):
    if a + b == 0.0:
        return POINT
    tol = EDGE_TOL * max(1.0, a + b)
    if offset <= -a + tol:
        return MINUS_EDGE
    if offset >= b - tol:
        return PLUS_EDGE
    return INTERIOR


@njit
def _near(theta, bound):
    return math.isfinite(bound) and abs(theta - bound) <= ACTIVE_RTOL * max(abs(bound), 1e-300)


@njit
def _bookkeeping(p, th_min, th_max, leg_hi, out):
    """Binding constraints and region labels of a step (columns ``bits``, ``label_*``)."""
    theta, land_x, land_y = out[1], out[4], out[5]
    bits = _B_MIN_D if _near(theta, th_min) else 0
    if _near(theta, th_max) and leg_hi >= th_max:
        bits |= _B_MAX_D
    if math.isfinite(p[8]) and abs(land_x) >= p[8] * (1.0 - ACTIVE_RTOL):
        bits |= _B_LEN
    out[19] = _label(land_x - out[6], p[5], p[6])
    out[20] = POINT
    if p[R._LAT] != 0.0:
        low, high = p[16], p[17]
        inner, outer = (low, high) if abs(low) < abs(high) else (high, low)
        if math.isfinite(inner) and abs(land_y - inner) <= ACTIVE_RTOL * max(abs(inner), 1e-300):
            bits |= _B_WMIN
        if math.isfinite(outer) and abs(land_y) >= abs(outer) * (1.0 - ACTIVE_RTOL):
            bits |= _B_WMAX
        out[20] = _label(land_y - out[7], p[14], p[15])
    out[18] = bits


@njit
def _infeasible_bits(p, status):
    wmin_set = p[R._LAT] != 0.0 and math.isfinite(min(abs(p[16]), abs(p[17])))
    width = _B_WMIN if wmin_set else _B_WMAX
    if status == NO_X:
        return _B_LEN
    if status == NO_Y:
        return width
    return _B_LEN | width


@njit
def solve_step(p, th_min, th_max, out, tab, work):
    """Solve one case: ``p`` (length ``N_CASE``), duration bounds in Theta, row ``out``.

    ``tab``: :func:`region_table`; ``work``: scratch of the grid.
    """
    lateral = p[R._LAT] != 0.0
    xe_x, lo_x, hi_x = _window(p, 0, th_min, th_max)
    xe_y, lo_y, hi_y = (0.0, th_min, th_max) if not lateral else _window(p, 9, th_min, th_max)
    out[:] = math.nan
    out[16], out[17] = xe_x, xe_y
    out[18] = 0.0
    tol = NO_STEP_TOLERANCE
    s0 = R.N_PARAMS
    if p[s0] - tol <= xe_x <= p[s0 + 1] + tol and p[s0 + 2] - tol <= xe_y <= p[s0 + 3] + tol:
        out[0] = NO_STEP
        return
    lo, hi = max(lo_x, lo_y), min(hi_x, hi_y)
    out[14], out[15] = lo, hi
    if not lo <= hi:
        out[0] = NO_X if not lo_x <= hi_x else NO_Y if not lo_y <= hi_y else NO_BOTH
        out[18] = _infeasible_bits(p, out[0])
        return
    atol = R.tie_scale(p)
    step_tol = _STEP_TOL_OPTIMAL if int(p[R._FAM]) == P.OPTIMAL else _STEP_TOL_POLYNOMIAL
    cuts = np.empty(4)
    n = _split_points(p, lo, hi, lateral, cuts)
    best_t, best_j = math.nan, math.inf
    start = lo
    for k in range(n + 1):
        stop = cuts[k] if k < n else hi
        t, j = search(R.region_cost, R.region_grid, p, start, stop, atol, tab, step_tol, work)
        if k == 0 or better(t, j, best_t, best_j, atol):
            best_t, best_j = t, j
        start = stop
    out[0] = STEP
    _finish(p, best_t, out)
    leg_hi = min(_window(p, 0, -math.inf, math.inf)[2], math.inf)
    if lateral:
        leg_hi = min(leg_hi, _window(p, 9, -math.inf, math.inf)[2])
    _bookkeeping(p, th_min, th_max, leg_hi, out)


@njit
def _solve_range(cases, th_min, th_max, out, start, stop, tab):
    work = np.empty(tab.shape[1])
    for i in range(start, stop):
        solve_step(cases[i], th_min[i], min(th_max[i], THETA_MAX), out[i], tab, work)


@njit
def solve_row(cases, th, out, tab, work):
    """:func:`solve_step` of the single case ``cases[0]`` with ``th = (Theta_min, Theta_max)``.

    The row's derived constants are filled here (:func:`~lipsl.recovery.region_cost.prepare`).
    """
    R.prepare(cases[0])
    solve_step(cases[0], th[0], min(th[1], THETA_MAX), out[0], tab, work)


def solve_steps(cases: np.ndarray, th_min: np.ndarray, th_max: np.ndarray) -> np.ndarray:
    """Solve every row of ``cases`` (shape ``(n, N_CASE)``); returns ``(n, N_OUT)``.

    Blocks of fixed size run on threads (:func:`lipsl.model.compiled.run_blocks`), so the
    answer does not depend on the thread count, and a row alone gives the same numbers.
    """
    n = cases.shape[0]
    out = np.empty((n, N_OUT))
    tab = region_table()
    run_blocks(lambda a, b: _solve_range(cases, th_min, th_max, out, a, b, tab), n)
    return out


def case_params(
    n, x, y=None, *, theta_r=0.0, family="optimal", touchdown="zero", stance_x, stance_y=None
):
    """Assemble the case array (shape ``(n, N_CASE)``) from per-plane columns.

    ``x`` and ``y`` are sequences of the nine columns of
    :data:`~lipsl.recovery.region_cost.PLANE` (arrays broadcast to ``n``); ``stance_x`` and
    ``stance_y`` the stance foot's CoP range ``(lo, hi)`` in each plane.
    """
    q = np.empty((N_CASE, n))  # filled by rows (contiguous), then transposed once
    for i, v in enumerate(x):
        q[i] = v
    if y is None:
        q[9:18] = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -np.inf, np.inf])[:, None]
        q[R._LAT] = 0.0
        stance_y = (0.0, 0.0)
    else:
        for i, v in enumerate(y):
            q[9 + i] = v
        q[R._LAT] = 1.0
    q[R._TR] = theta_r
    q[R._FAM] = P.FAMILY_CODES[family]
    q[R._FREE] = 1.0 if touchdown == "free" else 0.0
    s0 = R.N_PARAMS
    q[s0], q[s0 + 1] = stance_x
    q[s0 + 2], q[s0 + 3] = stance_y
    p = np.ascontiguousarray(q.T)
    R.prepare_rows(p)
    return p


def minimize_step(
    theta_lo,
    theta_hi,
    x0,
    nu0,
    s0,
    sig0,
    *,
    cop_front=0.0,
    cop_back=0.0,
    max_step_length=np.inf,
    alpha=0.0,
    theta_r=0.0,
    family="optimal",
    touchdown="zero",
):
    """Global joint minimum over duration and landing point, sagittal plane (arrays).

    Parameters
    ----------
    theta_lo, theta_hi : array_like
        Bounds of ``omega0 T`` (``0 < lo <= hi``); durations whose landing interval is empty
        (beyond ``max_step_length``) are left out by the search itself.
    x0, nu0, s0, sig0 : array_like
        Lift-off state: pelvis position [m], ``v0/omega0`` [m], swing-foot position [m],
        ``sv0/omega0`` [m].
    cop_front, cop_back : array_like, optional
        CoP reach ahead of / behind the ankle [m], default 0 (point foot).
    max_step_length : array_like, optional
        Bound on ``|x_land|`` [m], default none.
    alpha, theta_r : array_like, optional
        Residual pull after lift-off (:mod:`lipsl.swing.forced`), default none.
    family, touchdown : str
        Trajectory family and touchdown condition.

    Returns
    -------
    theta, x_land, jhat, xi : numpy.ndarray
        Optimal ``omega0 T``, landing point [m], dimensionless cost [m^2] and the capture
        landing ``xi(T)`` [m]; ``nan`` (cost ``inf``) where no duration can capture.
    """
    args = (theta_lo, theta_hi, x0, nu0, s0, sig0, alpha, theta_r)
    args += (cop_front, cop_back, max_step_length)
    b = np.broadcast_arrays(*(np.asarray(v, float) for v in args))
    shape = b[0].shape
    lo, hi, x0, nu0, s0, sig0, al, tr, rf, rb, lmax = (v.reshape(-1) for v in b)
    n = lo.size
    plane = (x0, nu0, s0, sig0, al, rf, rb, -lmax, lmax)
    # a stance range that never holds: the caller has decided that a step is needed
    p = case_params(
        n, plane, theta_r=tr, family=family, touchdown=touchdown, stance_x=(np.inf, -np.inf)
    )
    out = solve_steps(p, lo, hi)
    found = out[:, 0] == STEP
    jhat = np.where(found, out[:, 2], np.inf)
    cols = (out[:, 1], out[:, 4], jhat, out[:, 6])
    return tuple(np.asarray(c).reshape(shape) for c in cols)


def peak_torque_hat(theta, x0, nu0, s0, sig0, x_land, alpha, theta_r, family, touchdown):
    """Peak ``|u|`` [m] of the chosen swing (``tau = m z0 omega0^2 u``), arrays broadcast."""
    return forced_peak_control(
        theta, x0, nu0, s0, sig0, x_land, alpha, theta_r, family=family, touchdown=touchdown
    )
