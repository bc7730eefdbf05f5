r"""Reduced cost ``J*(Theta)`` of a step landing anywhere in the capture region (scalar kernels).

For a fixed duration the swing cost is a convex quadratic in the landing point ``p``
(:mod:`lipsl.swing.forced`: the free response, including a pull still acting, does not depend
on ``p``). Family ``optimal``, with the free response ``(Y, Y')(Theta)`` and the Gramian
``W``, in the Schur form of :func:`lipsl.swing.kernels.multipliers_w`:

.. math:: \hat J(p) = \frac{Y'^2}{W_{22}} + \frac{W_{22}}{\det W}\,(p - p^*)^2, \qquad
          p^* = Y - \frac{W_{12}}{W_{22}}\,Y'

(free touchdown velocity: ``Jhat = (p - Y)^2 / W11``, ``p* = Y``). The best landing in the
interval ``[lo, hi]`` of :mod:`lipsl.recovery.capture_region` is ``p*`` clipped to it, so

.. math:: J^*(\Theta) = \frac{Y'^2}{W_{22}} + \frac{W_{22}}{\det W}\,
          (\mathrm{clip}(p^*, lo, hi) - p^*)^2

is a closed form in ``Theta``, piecewise: where ``p*`` crosses a bound ``J*`` is C^1, where
a bound switches from ``c -/+ r`` to a leg limit it has a kink (the search splits there).
Its first and second derivatives follow exactly from ``Y'' = x_p - Y`` (seed Eq. 3 without
torque), ``W11' = sin^2``, ``W12' = sin cos``, ``W22' = cos^2``, ``det' = W11`` and
``c' = c``, carried as second-order jets (value, first, second derivative).

Polynomial families: ``Jhat(p) = A (p - p*)^2 + Jhat(p*)`` with ``A = int g^2``, ``g`` the
control of the path for a unit landing from rest with no pelvis motion; ``p*`` follows from
the costs at ``c`` and ``c + 1`` (exact for a quadratic), the cost at the clipped point is
evaluated directly, and derivatives in ``Theta`` are central differences.

Both planes share ``Theta``: ``J* = Jx* + Jy*`` (each clipped independently). The case's
parameters travel as one float array (layout :data:`PARAMS`).
"""

from __future__ import annotations

import math

import numpy as np

from ..model.compiled import njit
from ..model.perturbation import effective_capture_point_hat
from ..step.capture_cost import POLY_ROW, ROW, capture_row
from ..step.search import FD_STEP, GRID_STEP, TIE_ATOL, central_differences
from ..swing import kernels as K
from ..swing import polynomial as P
from ..swing import pull_response as PR
from ..swing.forced import forced_swing_cost_hat
from ..swing.pull_response import pull_constants, pull_response_row
from .region_jets import free_j, optimal_plane, ratio_gain, shared_jets, slack, zero_j

__all__ = [
    "N_PARAMS",
    "landing_peak",
    "PARAMS",
    "PLANE",
    "plane_landing",
    "prepare",
    "prepare_rows",
    "ratio_gain",
    "region_cost",
    "region_grid",
    "region_value",
    "tie_scale",
    "unit_row",
]

#: Per plane: lift-off state, residual pull, reach below/above c(T), leg limits [m].
PLANE = ("x0", "nu0", "s0", "sig0", "alpha", "a", "b", "low", "high")
#: Case parameter layout: x plane, y plane, then residual pull duration omega0 D_r, family
#: code, free touchdown (0/1) and whether the y plane takes part (0/1).
PARAMS = tuple(f"{n}_x" for n in PLANE) + tuple(f"{n}_y" for n in PLANE)
PARAMS = (*PARAMS, "theta_r", "family", "free", "lateral")
#: Then constants derived from them once per case (:func:`prepare`): each plane's effective
#: capture point and :func:`~lipsl.swing.pull_response.pull_constants` of ``theta_r``.
PARAMS = (*PARAMS, "xi_eff_x", "xi_eff_y", "pull_c0", "pull_c1", "pull_c2", "pull_c3")
N_PARAMS = len(PARAMS)
_TR, _FAM, _FREE, _LAT, _XE, _PC = 18, 19, 20, 21, 22, 24
#: First of the rows of :func:`lipsl.recovery.region_table.region_table` after ``capture_table``'s:
#: the pull's series (two rows), then :func:`ratio_gain` (two rows).
G_ROW = ROW + POLY_ROW


@njit
def _optimal_value(r, p, o, tr, free, xe, u):
    """``(J*, p_land)`` of one plane (family ``optimal``) from the row ``r`` (value only).

    ``xe``: the plane's effective capture point (:func:`_xi_eff`); ``u``: :func:`unit_row`. The
    same arithmetic as :func:`_grid_plane` and as the value part of :func:`_optimal_plane`.
    """
    j, xc, _, _ = _value_landing(r, p, o, tr, free, xe, u)
    return j, xc


@njit
def _value_landing(r, p, o, tr, free, xe, u):
    """:func:`_optimal_value` and the torque-free response without the pull ``(y, y')``."""
    x0, nu0, s0, sig0, alpha = p[o], p[o + 1], p[o + 2], p[o + 3], p[o + 4]
    y0, dy0 = K.unforced_from_basis(r[0], x0, nu0, s0, sig0, r[1], r[2], r[4], r[5], r[6], r[7])
    y, dy = y0, dy0
    if alpha != 0.0:
        yd, dyd = _scaled(u, alpha, tr)
        y += yd
        dy += dyd
    c = xe * r[3]
    lim = (p[o + 5], p[o + 6], p[o + 7], p[o + 8])
    if free:
        j, xc = free_j(y, c, *lim, r[8])
    else:
        j, xc = zero_j(y, dy, c, *lim, r[10], *ratio_gain(r[9], r[10], r[11]))
    return j, xc, y0, dy0


@njit
def landing_peak(r, p, o, u):
    """``(J*, p_land, peak |u|)`` of one plane (family ``optimal``) from the row ``r``.

    ``u``: :func:`unit_row` of ``r``. The peak of the chosen swing as
    :func:`lipsl.swing.forced.forced_swing_peak_hat` computes it, from the same row (bit for
    bit: the same free response, Gramian and multipliers).
    """
    tr, free = p[_TR], p[_FREE] != 0.0
    j, xc, y, dy = _value_landing(r, p, o, tr, free, _xi_eff(p, o), u)
    alpha = p[o + 4]
    if alpha != 0.0 and tr > 0.0:
        y += alpha * u[0]
        dy += alpha * u[1]
    lam1, lam2, _ = K.multipliers_w(r[8], r[9], r[10], r[11], xc - y, -dy, free)
    return j, xc, K.sinusoid_peak(lam1, lam2, r[0])


@njit
def _grid_loop(p, o, tab, k0, m, xe, out, add, free, pulled, yd):
    """One plane's grid values; ``pulled``: plus ``alpha`` times the unit response ``yd``."""
    x0, nu0, s0, sig0, alpha = p[o], p[o + 1], p[o + 2], p[o + 3], p[o + 4]
    a, b, low, high = p[o + 5], p[o + 6], p[o + 7], p[o + 8]
    t0, t1, t2, t3, t4, t5 = tab[0], tab[1], tab[2], tab[3], tab[4], tab[5]
    t6, t7, t8, t10 = tab[6], tab[7], tab[8], tab[10]
    t_ratio, t_gain = tab[G_ROW + 2], tab[G_ROW + 3]
    y_d, dy_d = yd[0], yd[1]
    for i in range(m):
        k = k0 + i
        y, dy = K.unforced_from_basis(t0[k], x0, nu0, s0, sig0, t1[k], t2[k], t4[k], t5[k],
                                      t6[k], t7[k])  # fmt: skip
        if pulled:  # alpha (1 x) = alpha x: the response to the pull alpha, bit for bit
            y += alpha * y_d[i]
            dy += alpha * dy_d[i]
        if free:
            j = free_j(y, xe * t3[k], a, b, low, high, t8[k])[0]
        else:
            j = zero_j(y, dy, xe * t3[k], a, b, low, high, t10[k], t_ratio[k], t_gain[k])[0]
        out[i] = out[i] + j if add else j


@njit
def _grid_plane(p, o, tab, k0, m, free, xe, out, add, yd):
    """:func:`_optimal_value` on the grid rows (the flags fixed per loop: SIMD).

    ``yd``: the response to a unit pull on the grid (:func:`_unit_response`). A pull over
    before lift-off (``theta_r = 0``) has a zero response: the loop without it.
    """
    pulled = p[o + 4] != 0.0 and p[_TR] > 0.0
    if add:
        if free:
            if pulled:
                _grid_loop(p, o, tab, k0, m, xe, out, True, True, True, yd)
            else:
                _grid_loop(p, o, tab, k0, m, xe, out, True, True, False, yd)
        elif pulled:
            _grid_loop(p, o, tab, k0, m, xe, out, True, False, True, yd)
        else:
            _grid_loop(p, o, tab, k0, m, xe, out, True, False, False, yd)
    elif free:
        if pulled:
            _grid_loop(p, o, tab, k0, m, xe, out, False, True, True, yd)
        else:
            _grid_loop(p, o, tab, k0, m, xe, out, False, True, False, yd)
    elif pulled:
        _grid_loop(p, o, tab, k0, m, xe, out, False, False, True, yd)
    else:
        _grid_loop(p, o, tab, k0, m, xe, out, False, False, False, yd)


@njit
def unit_row(r, p):
    """The response ``(y_d, y_d')`` to a unit pull at the row ``r``, for both planes."""
    return pull_response_row(r[0], r[1], r[2], r[3], 1.0, p[_TR], _pc(p))


@njit
def _scaled(u, alpha, tr):
    """``alpha u``: :func:`pull_response_row` of ``alpha``, bit for bit (0.5 factors exact)."""
    return (alpha * u[0], alpha * u[1]) if alpha != 0.0 and tr > 0.0 else (0.0, 0.0)


@njit
def _polynomial_plane(theta, p, o, tr, family, free):
    """``J*`` of one plane (polynomial family) and its landing point (no derivatives)."""
    x0, nu0, s0, sig0, alpha = p[o], p[o + 1], p[o + 2], p[o + 3], p[o + 4]
    c = _xi_eff(p, o) * math.exp(theta)
    lo = max(c - p[o + 5], p[o + 7])
    hi = min(c + p[o + 6], p[o + 8])
    if lo > hi + slack(hi, c):
        return math.inf, math.nan
    j0 = forced_swing_cost_hat(theta, x0, nu0, s0, sig0, c, alpha, tr, family, free)
    if lo >= hi or (lo == c and hi == c):
        xc = min(lo, hi)
    else:
        n = P.polynomial_order(family, free)
        unit = P.polynomial_coefficients(theta, 0.0, 0.0, 1.0, 0.0, family, free)
        big_a = P.polynomial_cost(theta, 0.0, 0.0, unit, n)
        j1 = forced_swing_cost_hat(theta, x0, nu0, s0, sig0, c + 1.0, alpha, tr, family, free)
        best = c - (j1 - j0 - big_a) / (2.0 * big_a)
        xc = min(max(best, lo), hi)
    if xc == c:
        return j0, xc
    return forced_swing_cost_hat(theta, x0, nu0, s0, sig0, xc, alpha, tr, family, free), xc


@njit
def plane_landing(theta, p, o):
    """``(J*, p_land)`` of the plane whose parameters start at ``p[o]`` (any family)."""
    family, free, tr = int(p[_FAM]), p[_FREE] != 0.0, p[_TR]
    if family != P.OPTIMAL:
        return _polynomial_plane(theta, p, o, tr, family, free)
    r = capture_row(theta)
    return _optimal_value(r, p, o, tr, free, _xi_eff(p, o), unit_row(r, p))


@njit
def _xi_eff(p, o):
    """Effective capture point at lift-off of the plane starting at ``p[o]`` [m]."""
    return p[_XE + o // 9]


@njit
def _pc(p):
    return p[_PC], p[_PC + 1], p[_PC + 2], p[_PC + 3]


@njit
def prepare(p):
    """Fill the derived constants of the case ``p`` (:data:`PARAMS`) from the others."""
    for c, o in ((0, 0), (1, 9)):
        p[_XE + c] = effective_capture_point_hat(p[o], p[o + 1], p[o + 4], p[_TR])
    p[_PC], p[_PC + 1], p[_PC + 2], p[_PC + 3] = pull_constants(p[_TR])


@njit
def prepare_rows(cases):
    """:func:`prepare` of every row of ``cases``."""
    for i in range(cases.shape[0]):
        prepare(cases[i])


@njit
def _optimal_total(r, p, order, xe_x, xe_y):
    tr, free, u = p[_TR], p[_FREE] != 0.0, unit_row(r, p)
    if order == 0:
        j = _optimal_value(r, p, 0, tr, free, xe_x, u)[0]
        if p[_LAT] != 0.0:
            j += _optimal_value(r, p, 9, tr, free, xe_y, u)[0]
        return j, 0.0, 0.0
    lat = p[_LAT] != 0.0
    sh = shared_jets(r, tr, tr > 0.0 and (p[4] != 0.0 or (lat and p[13] != 0.0)))
    j0, j1, j2, _ = _jets(r, p, 0, tr, free, u, xe_x, sh)
    if lat:
        k0, k1, k2, _ = _jets(r, p, 9, tr, free, u, xe_y, sh)
        j0, j1, j2 = j0 + k0, j1 + k1, j2 + k2
    return j0, j1, j2


@njit
def _jets(r, p, o, tr, free, u, xe, sh):
    """:func:`~lipsl.recovery.region_jets.optimal_plane` of the plane starting at ``p[o]``."""
    st = (p[o], p[o + 1], p[o + 2], p[o + 3], p[o + 4])
    lim = (p[o + 5], p[o + 6], p[o + 7], p[o + 8])
    yd = _scaled(u, p[o + 4], tr)
    return optimal_plane(r, st, lim, xe, tr, p[_PC + 1], free, yd, sh)


@njit
def _polynomial_value(theta, p):
    j = plane_landing(theta, p, 0)[0]
    if p[_LAT] != 0.0:
        j += plane_landing(theta, p, 9)[0]
    return j


@njit
def region_cost(theta, p, order):
    """Cost evaluator (:mod:`lipsl.step.search`): ``(J*, J*', J*'')`` of the case ``p``.

    Exact derivatives for ``optimal``, central differences for the polynomial families;
    ``order`` 0: the value only.
    """
    if int(p[_FAM]) == P.OPTIMAL:
        return _optimal_total(capture_row(theta), p, order, _xi_eff(p, 0), _xi_eff(p, 9))
    j0 = _polynomial_value(theta, p)
    if order == 0:
        return j0, 0.0, 0.0
    h = FD_STEP
    jm = _polynomial_value(max(theta - h, 1e-12), p)
    jp = _polynomial_value(theta + h, p)
    return central_differences(j0, jm, jp, h)


@njit
def region_grid(p, tab, k0, m, out):
    """Grid values of :func:`region_cost` from the rows of ``region_table.region_table``."""
    if int(p[_FAM]) != P.OPTIMAL:
        for i in range(m):
            out[i] = _polynomial_value((k0 + i) * GRID_STEP, p)
        return
    free = p[_FREE] != 0.0
    yd = _unit_response(p, tab, k0, m, out)
    if p[_LAT] == 0.0:
        _grid_plane(p, 0, tab, k0, m, free, _xi_eff(p, 0), out, False, yd)
    elif yd[0].size == 0:
        _grid_both(p, tab, k0, m, out, free, False, yd)
    else:
        _grid_both(p, tab, k0, m, out, free, True, yd)


@njit
def _grid_both(p, tab, k0, m, out, free, pulled, yd):
    """Both planes' grid values in one loop (the table read once).

    ``pulled``: a unit response ``yd`` is added in both planes, ``alpha`` times it.

    A plane without a pull adds ``0 y_d = +-0`` (finite: ``Theta <= THETA_MAX``), which can
    only flip the sign of a zero ``y`` or ``y'``, and ``J*`` does not see that sign: grid
    values bit for bit those of one plane at a time.
    """
    if free:
        if pulled:
            _loop_both(p, tab, k0, m, out, True, True, yd)
        else:
            _loop_both(p, tab, k0, m, out, True, False, yd)
    elif pulled:
        _loop_both(p, tab, k0, m, out, False, True, yd)
    else:
        _loop_both(p, tab, k0, m, out, False, False, yd)


@njit
def _loop_both(p, tab, k0, m, out, free, pulled, yd):
    qx = (p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], _xi_eff(p, 0))
    qy = (p[9], p[10], p[11], p[12], p[13], p[14], p[15], p[16], p[17], _xi_eff(p, 9))
    t = (tab[0], tab[1], tab[2], tab[3], tab[4], tab[5], tab[6], tab[7], tab[8], tab[10])
    t = (*t, tab[G_ROW + 2], tab[G_ROW + 3])  # rows as 1-d arrays, the case's as scalars
    for i in range(m):
        jx = _plane_j(qx, t, k0 + i, free, pulled, yd[0][i], yd[1][i])
        out[i] = jx + _plane_j(qy, t, k0 + i, free, pulled, yd[0][i], yd[1][i])


@njit
def _plane_j(q, t, k, free, pulled, y_d, dy_d):
    """:func:`_grid_loop`'s value of one plane ``q`` at the grid point ``k``.

    ``q``: the plane's 9 columns, then ``xi_eff``; ``t``: the table's rows.
    """
    y, dy = K.unforced_from_basis(t[0][k], q[0], q[1], q[2], q[3], t[1][k], t[2][k], t[4][k],
                                  t[5][k], t[6][k], t[7][k])  # fmt: skip
    if pulled:
        y += q[4] * y_d
        dy += q[4] * dy_d
    c = q[9] * t[3][k]
    if free:
        return free_j(y, c, q[5], q[6], q[7], q[8], t[8][k])[0]
    return zero_j(y, dy, c, q[5], q[6], q[7], q[8], t[9][k], t[10][k], t[11][k])[0]


@njit
def _unit_response(p, tab, k0, m, out):
    """``(y_d, y_d')`` of a unit pull on the grid, for both planes (empty: no pull).

    Each plane's is ``alpha`` times it, bit for bit (every branch of the response is
    ``alpha`` times a product, its factors 0.5 exact). In ``out[m:3m]`` (the search's
    scratch beyond the grid values) when it is long enough.
    """
    pulled = (p[4] != 0.0 or (p[_LAT] != 0.0 and p[13] != 0.0)) and p[_TR] > 0.0
    n = m if pulled else 0
    buf = out[m : 3 * m] if out.size >= 3 * m else np.empty(2 * m)
    y, dy = buf[:n], buf[m : m + n]
    if n:
        PR.pull_grid_pair(tab, G_ROW, k0, n, 1.0, p[_TR], _pc(p), y, dy)
    return y, dy


@njit
def region_value(theta, p):
    """``J*(Theta)`` [m^2] of the case ``p`` (both planes; ``inf`` outside the window)."""
    return region_cost(theta, p, 0)[0]


@njit
def tie_scale(p):
    """Absolute tie tolerance ``TIE_ATOL |z|^2`` (both planes' states and pulls) [m^2]."""
    zz = 0.0
    for i in (0, 1, 2, 3, 4, 9, 10, 11, 12, 13):
        zz += p[i] * p[i]
    return TIE_ATOL * zz
