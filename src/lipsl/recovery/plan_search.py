r"""Global search over the N durations of a multi-step plan (numba; one case per call).

The reduced cost ``F(Theta_1..Theta_N)`` (the exact landing QP of
:mod:`~lipsl.recovery.plan_chain` at fixed durations) is tabulated on a tensor grid over
``[omega0 T_min, omega0 T_max]^N`` (spacing ``GRID_STEP`` for two steps), the step data of
each grid duration computed once. The best separated discrete local minima (``N_STARTS``),
including grid points next to the infeasible region, start a local active-set Newton
iteration on *all* plan variables (:mod:`~lipsl.recovery.plan_newton`), which follows
optima in the interior, on a duration bound, and on the curved boundary where several
step-length constraints bind at once. The answer is the exact QP at the best refined
durations. Infeasible: no grid point admits a plan (for point feet the quickest steps, a grid
corner, are the most feasible).
"""

from __future__ import annotations

import math

import numpy as np

from ..model.compiled import njit
from ..swing.kernels import multipliers, sinusoid_peak
from .plan_chain import (
    FEAS_TOL,
    NSD,
    affine,
    chain_start,
    chain_step,
    inline_njit,
    small_qp,
    step_data,
)
from .plan_grid import digits, local_minima
from .plan_layout import (
    ALPHA,
    FREE,
    HI,
    LO,
    STATE,
    THETA_R,
    USE_Y,
    fill_step_data,
    plane_bounds,
    plane_eval,
    plane_setup,
    reduced_cost,
    workspace,
)
from .plan_newton import refine

#: Grid spacing in omega0 T for two steps, the grid budget, and the refined starts.
GRID_STEP = 0.15
GRID_BUDGET = 4096
N_STARTS = 3


@njit
def _axis(p, n):
    lo, hi = p[LO], p[HI]
    if not hi > lo:
        return np.array([lo])
    per = int(math.ceil((hi - lo) / GRID_STEP)) + 1
    cap = int(GRID_BUDGET ** (1.0 / n) + 1e-9)
    per = max(3, min(per, cap))
    out = np.empty(per)
    for i in range(per):
        out[i] = lo + (hi - lo) * i / (per - 1)
    out[per - 1] = hi
    return out


@njit
def grid_values(p, n, axis):
    """Reduced cost on the tensor grid ``axis^n`` (flat, C order).

    The grid is walked as an odometer: when only the later durations change, the chain is
    resumed from the affine state saved after the unchanged steps.
    """
    na = axis.shape[0]
    free = p[FREE] > 0.5
    tab0, tab1 = np.empty((na, NSD)), np.empty((na, NSD))
    for i in range(na):
        step_data(axis[i], 0.0, free, tab0[i])
        if p[THETA_R] > 0.0:
            step_data(axis[i], p[THETA_R], free, tab1[i])
        else:
            tab1[i, :] = tab0[i]
    late_pull = p[THETA_R] > axis[0]
    nq = 2 if p[USE_Y] > 0.5 else 1
    kk = n + 1
    res, dev = np.zeros((2, 2 * n, kk)), np.zeros((2, 2 * n, kk))
    con, lev = np.zeros((2, n + 1, kk)), np.zeros((2, n + 1, 6, kk))
    lo, hi = np.empty((2, n + 1)), np.empty((2, n + 1))
    nzs, feet, ms = np.zeros(2, np.int64), np.zeros(2, np.bool_), np.zeros(2, np.int64)
    for q in range(nq):
        nzs[q], feet[q], ms[q] = plane_setup(p, n, q)
        plane_bounds(p, n, q, lo[q], hi[q])
        if feet[q]:
            con[q, n, nzs[q]] = 1.0
        chain_start(p[STATE + 4 * q : STATE + 4 * q + 4], nzs[q], lev[q, 0])
    sd = np.empty((1, NSD))
    rem = np.zeros(n + 1)
    rem[0] = p[THETA_R]
    idx = np.zeros(n, np.int64)
    vals = np.empty(na**n)
    start = 0
    kk = n + 1
    scratch = (
        np.zeros(kk),
        np.zeros(n + 1, np.int64),
        np.zeros((2 * kk, 2 * kk)),
        np.zeros(4 * kk),
        np.zeros(3 * kk, np.int64),
        np.empty((1, NSD)),
    )
    for outer in range(na ** (n - 1)):
        for k in range(start, n - 1):
            _grid_step(p, n, k, axis[idx[k]], tab0, tab1, idx[k], late_pull, rem, sd, nq, nzs,
                       feet, res, con, dev, lev, free)  # fmt: skip
        row = vals[outer * na : (outer + 1) * na]
        _last_axis(p, n, axis, tab0, tab1, late_pull, rem, nq, nzs, feet, ms, res, con, dev, lev,
                   lo, hi, free, scratch, row)  # fmt: skip
        k = n - 2
        while k >= 0:
            idx[k] += 1
            if idx[k] < na:
                break
            idx[k] = 0
            k -= 1
        start = max(k, 0)
    return vals


@njit
def _grid_step(
    p, n, k, th, tab0, tab1, i, late_pull, rem, sd, nq, nzs, feet, res, con, dev, lev, free
):
    """Advance the chain of every plane through step ``k`` (duration ``th``, grid index i)."""
    if late_pull:
        step_data(th, rem[k], free, sd[0])
    else:
        sd[0, :] = tab1[i] if k == 0 else tab0[i]
    rem[k + 1] = max(rem[k] - th, 0.0)
    for q in range(nq):
        _copy2(lev[q, k], lev[q, k + 1])
        chain_step(sd, 0, k, n, p[ALPHA + q], nzs[q], feet[q], res[q], con[q], dev[q],
                   lev[q, k + 1])  # fmt: skip


@njit
def _last_axis(p, n, axis, tab0, tab1, late_pull, rem, nq, nzs, feet, ms, res, con, dev, lev, lo,
               hi, free, scratch, out):  # fmt: skip
    """Reduced cost along the last duration axis for fixed earlier durations."""
    z, act, work, vec, iw, sd = scratch
    k = n - 1
    tab = tab1 if k == 0 else tab0
    r0, c0, d0, l0, a0 = res[0], con[0], dev[0], lev[0, k], lev[0, k + 1]
    r1, c1, d1, l1, a1 = res[1], con[1], dev[1], lev[1, k], lev[1, k + 1]
    lo0, hi0, lo1, hi1 = lo[0], hi[0], lo[1], hi[1]
    al0, al1 = p[ALPHA], p[ALPHA + 1]
    simple0 = n == 2 and nzs[0] == 1 and not feet[0]
    simple1 = n == 2 and nzs[1] == 1 and not feet[1]
    if simple0 and not late_pull:
        pre0 = _prefix(r0, c0, l0, lo0, hi0)
        pre1 = _prefix(r1, c1, l1, lo1, hi1)
    for i in range(axis.shape[0]):
        if late_pull:
            step_data(axis[i], rem[k], free, sd[0])
            src, t = sd, 0
        else:
            src, t = tab, i
        if simple0 and not late_pull:  # two steps, point foot: scalar code, no array traffic
            v = _two_step_point(tab, i, al0, pre0)
            if nq == 2 and v < math.inf:
                if simple1:
                    v += _two_step_point(tab, i, al1, pre1)
                else:
                    v += _last_plane(src, t, k, n, al1, nzs[1], feet[1], r1, c1, d1, l1, a1,
                                     lo1, hi1, ms[1], z, act, work, vec, iw)  # fmt: skip
            out[i] = v if v < math.inf else math.inf
            continue
        if simple0:  # literal sizes: the loops unroll
            v = _last_plane(src, t, 1, 2, al0, 1, False, r0, c0, d0, l0, a0, lo0, hi0, 2,
                            z, act, work, vec, iw)  # fmt: skip
        else:
            v = _last_plane(src, t, k, n, al0, nzs[0], feet[0], r0, c0, d0, l0, a0, lo0, hi0,
                            ms[0], z, act, work, vec, iw)  # fmt: skip
        if nq == 2 and v < math.inf:
            if simple1:
                v += _last_plane(src, t, 1, 2, al1, 1, False, r1, c1, d1, l1, a1, lo1, hi1, 2,
                                 z, act, work, vec, iw)  # fmt: skip
            else:
                v += _last_plane(src, t, k, n, al1, nzs[1], feet[1], r1, c1, d1, l1, a1, lo1,
                                 hi1, ms[1], z, act, work, vec, iw)  # fmt: skip
        out[i] = v if v < math.inf else math.inf


@njit
def _prefix(res, con, aff, lo, hi):
    """Scalars of a two-step point-foot plane after its first step (see ``_two_step_point``)."""
    return (
        res[0, 0], res[0, 1], res[1, 0], res[1, 1], con[0, 0], con[0, 1],
        aff[0, 0], aff[0, 1], aff[1, 0], aff[1, 1], aff[2, 0], aff[2, 1], aff[3, 0], aff[3, 1],
        aff[4, 0], aff[4, 1], lo[0], hi[0], lo[1], hi[1],
    )  # fmt: skip


@inline_njit
def _two_step_point(tab, i, alpha, pre):
    """Exact landing QP of a two-step point-foot plane at the second duration ``tab[i]``.

    The same arithmetic as :func:`~lipsl.recovery.plan_chain.chain_step` (last step) and
    :func:`~lipsl.recovery.plan_chain.interval_qp`, on scalars: the grid's hot loop.
    """
    r0c, r0z, r1c, r1z, k0c, k0z, xc, xz, ec, ez, sc, sz, gc, gz, pc, pz, lo0, hi0, lo1, hi1 = pre
    w0, w1, w2 = tab[i, 0], tab[i, 1], tab[i, 2]
    up, upd, un, und = tab[i, 3], tab[i, 4], tab[i, 5], tab[i, 6]
    cs, sn, ep = tab[i, 7], tab[i, 8], tab[i, 9]
    # constant column (the pull acts on it) and the column of the first landing point
    bp, bn, sw = 0.5 * (xc - pc), 0.5 * (ec - pc), sc - pc
    y = bp * up + bn * un + sw * cs + gc * sn + alpha * tab[i, 11]
    dy = bp * upd + bn * und - sw * sn + gc * cs + alpha * tab[i, 12]
    lc = (2.0 * bp + alpha * tab[i, 15]) * ep
    r2c, r3c = w0 * (lc - y + w1 * dy), -w2 * dy
    bp, bn, sw = 0.5 * (xz - pz), 0.5 * (ez - pz), sz - pz
    y = bp * up + bn * un + sw * cs + gz * sn
    dy = bp * upd + bn * und - sw * sn + gz * cs
    lz = 2.0 * bp * ep
    r2z, r3z = w0 * (lz - y + w1 * dy), -w2 * dy
    a = r0z * r0z + r1z * r1z + r2z * r2z + r3z * r3z
    b = r0z * r0c + r1z * r1c + r2z * r2c + r3z * r3c
    zl, zu = -math.inf, math.inf
    for cc, cz, lo, hi in ((k0c, k0z, lo0, hi0), (lc, lz, lo1, hi1)):
        if cz != 0.0:
            t1, t2 = (lo - cc) / cz, (hi - cc) / cz
            if cz < 0.0:
                t1, t2 = t2, t1
            zl, zu = max(zl, t1), min(zu, t2)
        elif cc < lo - FEAS_TOL * (1.0 + abs(cc)) or cc > hi + FEAS_TOL * (1.0 + abs(cc)):
            return math.inf
    if zl > zu:
        zz = 0.5 * (zl + zu)
        for cc, cz, lo, hi in ((k0c, k0z, lo0, hi0), (lc, lz, lo1, hi1)):
            g = cc + cz * zz
            if g < lo - FEAS_TOL * (1.0 + abs(g)) or g > hi + FEAS_TOL * (1.0 + abs(g)):
                return math.inf
    elif not a > 0.0 or not a < math.inf:
        return math.inf
    else:
        zz = min(max(-b / a, zl), zu)
    e0, e1, e2, e3 = r0c + r0z * zz, r1c + r1z * zz, r2c + r2z * zz, r3c + r3z * zz
    return e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3


@njit
def _last_plane(tab, t, k, n, alpha, nz, foot, res, con, dev, prev, aff, lo, hi, m, z, act, work,
                vec, iw):  # fmt: skip
    """Last step of one plane from the saved state ``prev``, then the plane's exact QP."""
    _copy2(prev, aff)
    chain_step(tab, t, k, n, alpha, nz, foot, res, con, dev, aff)
    return small_qp(res, 2 * n, con, lo, hi, m, nz, z, act, work, vec, iw)


@njit
def _copy2(src, dst):
    for i in range(src.shape[0]):
        for j in range(src.shape[1]):
            dst[i, j] = src[i, j]


@njit
def plan_case(p, n, out):
    """Optimal ``n``-step plan of one case (layout ``N_IN`` in, ``n_out(n)`` out)."""
    ws = workspace(n)
    axis = _axis(p, n)
    na = axis.shape[0]
    vals = grid_values(p, n, axis)
    starts = local_minima(vals, na, n, N_STARTS)
    out[:] = math.nan
    out[0] = 0.0
    if starts.shape[0] == 0:
        return
    sd = np.empty((n, NSD))
    zx = np.zeros(n + 1)
    zy = np.zeros(n + 1)
    act = np.zeros(n + 1, np.int64)
    th = np.empty(n)
    ia = np.empty(n, np.int64)
    best_th = np.empty(n)
    best = math.inf
    status = 1.0
    for s in range(starts.shape[0]):
        digits(starts[s], na, n, ia)
        for k in range(n):
            th[k] = axis[ia[k]]
        v0 = vals[starts[s]]
        reduced_cost(p, n, th, sd, ws, zx, zy, act)
        th_r = refine(p, n, th, zx, zy, ws)[:n]
        v = reduced_cost(p, n, th_r, sd, ws, zx, zy, act)
        flag = 1.0
        if not v <= v0:
            v, th_r, flag = v0, th.copy(), 2.0
        if v < best or (v <= best * (1 + 1e-11) and np.sum(th_r) < np.sum(best_th)):
            best, best_th[:], status = v, th_r, flag
    _finish(p, n, best_th, sd, ws, out)
    out[0] = status


@njit
def _finish(p, n, th, sd, ws, out):
    """Write the plan at durations ``th`` (exact QP) into ``out``."""
    res, dev, aff = ws[0], ws[2], ws[3]
    z = np.zeros(n + 1)
    act = np.zeros(n + 1, np.int64)
    fill_step_data(p, n, th, sd)
    free = p[FREE] > 0.5
    out[1] = 0.0
    for k in range(n):
        out[4 + 7 * k] = th[k]
    for q in range(2):
        if q == 1 and p[USE_Y] < 0.5:
            out[3] = 0.0
            for k in range(n):
                for e in (2, 4, 6):
                    out[4 + 7 * k + e] = 0.0
            out[4 + 7 * n + 1] = out[4 + 7 * n + 3] = 0.0
            break
        nz = plane_setup(p, n, q)[0]
        jq = plane_eval(sd, p, n, q, ws, z, act)
        out[1] += jq
        out[2 + q] = jq
        for k in range(n):
            base = 4 + 7 * k
            out[base + 1 + q] = z[k] if k < n - 1 else affine(aff[4], z, nz)
            r1, r2 = affine(res[2 * k], z, nz), affine(res[2 * k + 1], z, nz)
            out[base + 3 + q] = r1 * r1 + r2 * r2
            d1, d2 = affine(dev[2 * k], z, nz), affine(dev[2 * k + 1], z, nz)
            lam1, lam2, _ = multipliers(th[k], d1, d2, free)
            out[base + 5 + q] = sinusoid_peak(lam1, lam2, th[k])
        xi = affine(aff[0], z, nz)
        out[4 + 7 * n + q] = xi
        out[4 + 7 * n + 2 + q] = out[4 + 7 * (n - 1) + 1 + q] - xi


@njit
def plan_block(rows, n, out, start, stop):
    """Plans of the cases ``rows[start:stop]`` into ``out[start:stop]``."""
    for i in range(start, stop):
        plan_case(rows[i], n, out[i])
