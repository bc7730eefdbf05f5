r"""Scalar numba kernels of the torque-bounded minimum-effort swing (exact, closed form).

Problem (dimensionless, see :mod:`lipsl.swing.bounded`): with time to go ``sigma = Theta -
theta`` and ``b(sigma) = (sin sigma, cos sigma)``,

.. math:: \min_u \int_0^\Theta u^2\, d\sigma \quad \text{s.t.} \quad
          \int_0^\Theta b_i(\sigma)\, u\, d\sigma = d_i, \qquad |u| \le u_{max},

for the rows ``i`` of the mode: :data:`BOTH` (zero touchdown velocity), :data:`SIN` (free
touchdown velocity: the position row), :data:`COS` (the velocity row alone: the inner problem
of a finite foot whose landing point is free). The optimum is ``u = clip(lam . b, +-u_max)``,
``lam . b = R cos(sigma - phi)``; ``lam`` maximises the concave dual
``D(lam) = lam . d - int h(lam . b)``, ``h(z) = z^2/2`` for ``|z| <= u_max`` and
``u_max |z| - u_max^2/2`` beyond. The cost is ``Jhat = 2 D(lam*)``; every integral is taken in
closed form on the pieces between the saturation times ``phi + pi/2 + k pi +- asin(u_max/R)``.

Derivatives (envelope theorem on the dual), with ``z0 = lam . b(Theta)`` the switching function
at lift-off and ``W_f`` the Gramian over the unsaturated pieces:

* ``dJ/dd = 2 lam``, ``dJ/dTheta |_d = -2 h(z0)``;
* ``d lam/dd = W_f^{-1}``, ``d lam/dTheta |_d = -W_f^{-1} b(Theta) clip(z0)``.

Feasibility (:mod:`lipsl.swing.reachable`): the reachable set is convex with the bang-bang controls
``u_max sign(cos(sigma - phi))`` on its boundary; :func:`minimum_bound` finds the smallest
``u_max`` reaching ``d`` as the root of the angle between ``d`` and the bang-bang endpoint,
in coordinates whitened by the Cholesky factor of the Gramian (the set is a thin sliver for
small ``Theta``).
"""

from __future__ import annotations

import math

import numpy as np

from ..model.compiled import njit
from .kernels import gramian, multipliers, sinusoid_peak
from .reachable import (
    BOTH,
    COS,
    SIN,
    abs_sin_integral,
    arc_sign,
    bang_endpoint,
    linear_moments,
    minimum_bound,
    square_moments,
    switch_point,
    switch_range,
)

__all__ = [
    "BANG",
    "BOTH",
    "COS",
    "FAILED",
    "INFEASIBLE",
    "SATURATED",
    "SIN",
    "UNSATURATED",
    "ZERO",
    "bounded_derivatives",
    "bounded_solve",
    "fill_pieces",
    "minimum_bound",
]

#: Status codes of :func:`bounded_solve`.
ZERO, UNSATURATED, SATURATED, BANG, INFEASIBLE, FAILED = 0, 1, 2, 3, 4, 5
#: Relative endpoint residual (in the norm of the inverse Gramian) of the Newton ascent.
RTOL = 1e-13
#: Accepted when the ascent stalls above RTOL (rounding near the reachable set's edge).
RTOL_ACCEPT = 1e-9
#: Margin of the support-function certificate of unreachability (``need_bound=False``): closer
#: to the bound the exact minimum bound is computed (the search needs it near the edges).
CERTIFY = 0.05
#: ``|1 - u_min / u_max|`` below this counts as on the edge of the reachable set (bang-bang).
EDGE_TOL = 1e-15


@njit
def _pieces_of(k, phi, beta, big):
    """Half period ``k`` (after :func:`switch_point` ``k``) in time to go, within ``[0, Theta]``.

    Returns ``(a, b, a_s, b_s, sign)``: the unsaturated window ``[a, b]`` of half width
    ``beta`` about the switch, then the saturated arc ``[a_s, b_s]`` and the sign of ``u`` there.
    """
    c = switch_point(k, phi)
    lo, hi = max(c - beta, 0.0), min(c + beta, big)
    return lo, hi, max(c + beta, 0.0), min(c + math.pi - beta, big), arc_sign(k)


@njit
def _gramian_apply(l1, l2, w11, w12, w22):
    """``W lam`` and ``lam^T W lam`` for the symmetric ``W = (w11, w12; w12, w22)``."""
    quad = l1 * l1 * w11 + 2.0 * l1 * l2 * w12 + l2 * l2 * w22
    return l1 * w11 + l2 * w12, l1 * w12 + l2 * w22, quad


@njit
def _evaluate(l1, l2, u_max, big):
    """Endpoint made, unsaturated Gramian and cost pieces of ``u = clip(lam . b)``.

    Returns ``(m1, m2, w11, w12, w22, quad, sat_len, lin)``: ``quad = int_free u^2``,
    ``sat_len`` the saturated length, ``lin = int_sat |lam . b|``.
    """
    rad = math.hypot(l1, l2)
    if rad <= u_max:
        w11, w12, w22, _ = gramian(big)
        m1, m2, quad = _gramian_apply(l1, l2, w11, w12, w22)
        return m1, m2, w11, w12, w22, quad, 0.0, 0.0
    phi = math.atan2(l1, l2)
    beta = math.asin(u_max / rad)
    m1 = m2 = w11 = w12 = w22 = sat = lin = 0.0
    k0, k1 = switch_range(phi, big)
    for k in range(k0, k1 + 1):
        a, b, a_s, b_s, sg = _pieces_of(k, phi, beta, big)
        if b > a:
            ss, sc, cc = square_moments(a, b)
            w11 += ss
            w12 += sc
            w22 += cc
        if b_s > a_s:
            i_s, i_c = linear_moments(a_s, b_s)
            m1 += sg * u_max * i_s
            m2 += sg * u_max * i_c
            sat += b_s - a_s
            lin += sg * (l1 * i_s + l2 * i_c)
    f1, f2, quad = _gramian_apply(l1, l2, w11, w12, w22)
    return m1 + f1, m2 + f2, w11, w12, w22, quad, sat, lin


@njit
def _inv_norm2(g1, g2, mode, w11, w12, w22, det):
    """``g^T W^{-1} g`` for the rows of ``mode`` (Schur form: two non-negative terms)."""
    if mode == SIN:
        return g1 * g1 / w11
    if mode == COS:
        return g2 * g2 / w22
    e = g1 - (w12 / w22) * g2
    return w22 * e * e / det + g2 * g2 / w22


@njit
def _rows(x1, x2, mode):
    """``(x1, x2)`` with the row not in ``mode`` set to 0 (SIN: position row, COS: velocity)."""
    return (x1 if mode != COS else 0.0), (x2 if mode != SIN else 0.0)


@njit
def _saturated_cost(u_max, ev):
    """``Jhat = int_free u^2 + u_max^2 (saturated length)`` from :func:`_evaluate`."""
    return ev[5] + u_max * u_max * ev[6]


@njit
def _residual(d1, d2, mode, ev):
    return _rows(d1 - ev[0], d2 - ev[1], mode)


@njit
def _dual(l1, l2, d1, d2, u_max, ev):
    return l1 * d1 + l2 * d2 - (0.5 * ev[5] + u_max * ev[7] - 0.5 * u_max * u_max * ev[6])


@njit
def _step(g1, g2, mode, ev, nu, w11, w12, w22):
    """Levenberg step ``(W_f + nu W)^{-1} g`` on the rows of ``mode`` (Jacobi-scaled)."""
    a11, a12, a22 = ev[2] + nu * w11, ev[3] + nu * w12, ev[4] + nu * w22
    if mode == SIN:
        return g1 / a11, 0.0
    if mode == COS:
        return 0.0, g2 / a22
    s1, s2 = 1.0 / math.sqrt(w11), 1.0 / math.sqrt(w22)
    b11, b12, b22 = a11 * s1 * s1, a12 * s1 * s2, a22 * s2 * s2
    r1, r2 = g1 * s1, g2 * s2
    det = b11 * b22 - b12 * b12
    return s1 * (b22 * r1 - b12 * r2) / det, s2 * (b11 * r2 - b12 * r1) / det


@njit
def _newton(big, d1, d2, u_max, mode, l1, l2, max_iter):
    """Globalised semi-smooth Newton ascent on the dual; ``(l1, l2, rel. residual, ev)``."""
    w11, w12, w22, det = gramian(big)
    dn = _inv_norm2(d1, d2, mode, w11, w12, w22, det)
    ev = _evaluate(l1, l2, u_max, big)
    g1, g2 = _residual(d1, d2, mode, ev)
    dual = _dual(l1, l2, d1, d2, u_max, ev)
    gn = _inv_norm2(g1, g2, mode, w11, w12, w22, det)
    damp = 1.0
    for _ in range(max_iter):
        if gn <= RTOL * RTOL * dn:
            break
        nu = damp * min(1e-2, math.sqrt(gn / dn))
        s1, s2 = _step(g1, g2, mode, ev, nu, w11, w12, w22)
        slope, t, ok = g1 * s1 + g2 * s2, 1.0, False
        while t > 1e-12:
            n1, n2 = l1 + t * s1, l2 + t * s2
            ev_n = _evaluate(n1, n2, u_max, big)
            h1, h2 = _residual(d1, d2, mode, ev_n)
            dual_n = _dual(n1, n2, d1, d2, u_max, ev_n)
            gn_n = _inv_norm2(h1, h2, mode, w11, w12, w22, det)
            if dual_n >= dual + 1e-4 * t * slope or gn_n <= (1.0 - 1e-4 * t) ** 2 * gn:
                l1, l2, ev, g1, g2, dual, gn, ok = n1, n2, ev_n, h1, h2, dual_n, gn_n, True
                break
            t *= 0.5
        if ok:
            damp = max(damp * 0.1, 1e-12)
        else:
            damp *= 100.0
            if damp > 1e12:
                break
    return l1, l2, math.sqrt(gn / dn), ev


@njit
def _unbounded(big, d1, d2, mode):
    """Unbounded optimum ``(lam1, lam2, jhat)`` for the rows of ``mode``."""
    if mode == COS:
        w22 = gramian(big)[2]
        return 0.0, d2 / w22, d2 * d2 / w22
    return multipliers(big, d1, d2 if mode == BOTH else 0.0, mode == SIN)


@njit
def _edge_start(big, u_max, u_min, phi):
    """Multipliers near the edge of the reachable set, from the margin ``1 - u_min/u_max``.

    Windows of half width ``beta`` about the ``n`` switches lose ~``u_max beta^2 / 3`` each
    of the bang-bang endpoint, so ``beta ~ sqrt(3 S eps / n)``, ``R = u_max / sin(beta)``.
    """
    eps = max(1.0 - u_min / u_max, 1e-300)
    n = max(1.0, math.floor(big / math.pi) + 1.0)
    beta = min(math.sqrt(3.0 * abs_sin_integral(big) * eps / n), 1.0)
    rad = u_max / math.sin(beta)
    return rad * math.sin(phi), rad * math.cos(phi)


@njit
def bounded_solve(big, d1, d2, u_max, mode, l1w, l2w, need_bound=True, phi_w=math.nan):
    """Minimum-effort swing under ``|u| <= u_max`` for the endpoint deviation ``d``.

    Parameters
    ----------
    big : float
        ``Theta = omega0 T`` [-], positive.
    d1, d2 : float
        Endpoint deviation [m] (position, ``dy/dtheta``); rows not in ``mode`` are ignored.
    u_max : float
        Bound [m], positive.
    mode : int
        :data:`BOTH`, :data:`SIN` or :data:`COS`.
    l1w, l2w : float
        Warm start of the multipliers (NaN: start at the unbounded optimum).
    need_bound : bool
        Compute the minimum bound even when a warm-started Newton ascent converges (its
        convergence proves the endpoint reachable); otherwise ``u_min`` may be NaN, and with
        ``phi_w`` an unreachable ``d`` may be reported with a lower bound of ``u_min``.
    phi_w : float
        Phase of a neighbouring problem's bang-bang control (NaN: none). Its normal
        ``c = (sin phi_w, cos phi_w)`` bounds ``u_min >= c . d / c . E(phi_w)`` (support
        function): when that bound already exceeds ``u_max`` the endpoint is unreachable.

    Returns
    -------
    tuple
        ``(status, jhat, lam1, lam2, m1, m2, wf11, wf12, wf22, peak, u_min, phi)``: status
        (:data:`ZERO` ... :data:`FAILED`), cost [m^2], multipliers [m], the endpoint made by
        the control (both rows), the unsaturated Gramian, ``max |u|`` [m], the minimum bound
        (NaN if not computed) [m] and the switching phase [rad].
    """
    nan = math.nan
    if not ((mode != COS and d1 != 0.0) or (mode != SIN and d2 != 0.0)):
        return ZERO, 0.0, 0.0, 0.0, 0.0, 0.0, nan, nan, nan, 0.0, 0.0, 0.0
    l1, l2, jhat = _unbounded(big, d1, d2, mode)
    peak = sinusoid_peak(l1, l2, big)
    if peak <= u_max:
        w11, w12, w22, _ = gramian(big)
        m1, m2, _ = _gramian_apply(l1, l2, w11, w12, w22)
        return UNSATURATED, jhat, l1, l2, m1, m2, w11, w12, w22, peak, nan, math.atan2(l1, l2)
    if mode == BOTH and not need_bound and math.isfinite(phi_w):
        c1, c2 = math.sin(phi_w), math.cos(phi_w)
        e1, e2, _, _ = bang_endpoint(phi_w, big)
        den = c1 * e1 + c2 * e2
        low = (c1 * d1 + c2 * d2) / den if den > 0.0 else -math.inf
        if low > u_max * (1.0 + CERTIFY):  # a support-function certificate: unreachable
            return INFEASIBLE, math.inf, nan, nan, nan, nan, nan, nan, nan, math.inf, low, phi_w
    warm = math.isfinite(l1w) and math.isfinite(l2w) and math.hypot(l1w, l2w) > u_max
    if warm and not need_bound:  # a converged ascent certifies the endpoint reachable
        w1, w2 = _rows(l1w, l2w, mode)
        n1, n2, resid, ev = _newton(big, d1, d2, u_max, mode, w1, w2, 20)
        if resid <= RTOL:
            cost = _saturated_cost(u_max, ev)
            out = (ev[0], ev[1], ev[2], ev[3], ev[4], u_max, nan, math.atan2(n1, n2))
            return (SATURATED, cost, n1, n2) + out
    u_min, phi = minimum_bound(big, d1, d2, mode)
    if not u_min <= u_max * (1.0 + EDGE_TOL):
        return INFEASIBLE, math.inf, nan, nan, nan, nan, nan, nan, nan, math.inf, u_min, phi
    if u_min >= u_max * (1.0 - EDGE_TOL):
        e1, e2, _, _ = bang_endpoint(phi, big)
        cost = u_max * u_max * big
        return BANG, cost, nan, nan, u_max * e1, u_max * e2, 0.0, 0.0, 0.0, u_max, u_min, phi
    if warm:
        l1, l2 = l1w, l2w
    elif u_min > 0.9 * u_max:
        l1, l2 = _edge_start(big, u_max, u_min, phi)
    l1, l2 = _rows(l1, l2, mode)
    l1, l2, resid, ev = _newton(big, d1, d2, u_max, mode, l1, l2, 300)
    if resid > RTOL_ACCEPT:
        e1, e2 = _edge_start(big, u_max, u_min, phi)
        e1, e2 = _rows(e1, e2, mode)
        l1, l2, resid, ev = _newton(big, d1, d2, u_max, mode, e1, e2, 300)
    status = SATURATED if resid <= RTOL_ACCEPT else FAILED
    cost = _saturated_cost(u_max, ev)
    return status, cost, l1, l2, ev[0], ev[1], ev[2], ev[3], ev[4], u_max, u_min, phi


@njit
def bounded_derivatives(big, d1, d2, u_max, mode, l1w, l2w):
    """Bounded cost and its first and second derivatives in ``(Theta, d1, d2)``.

    The hook for planners that treat ``Theta`` and ``d`` as unknowns (multi-step plans):
    ``Jhat(Theta, d)`` of :func:`bounded_solve` with ``d`` held fixed.

    Returns
    -------
    tuple
        ``(status, jhat, grad, hess)``: ``grad = (dJ/dTheta, dJ/dd1, dJ/dd2)`` and the 3x3
        symmetric ``hess`` (numpy arrays; rows of ``d`` not in ``mode`` are zero). NaN
        derivatives for :data:`BANG`, :data:`INFEASIBLE` and :data:`FAILED`.
    """
    out = bounded_solve(big, d1, d2, u_max, mode, l1w, l2w, False)
    status, jhat, l1, l2 = out[0], out[1], out[2], out[3]
    grad = np.zeros(3)
    hess = np.zeros((3, 3))
    if status == ZERO:
        return status, jhat, grad, hess
    if status not in (UNSATURATED, SATURATED):
        grad[:] = math.nan
        hess[:, :] = math.nan
        return status, jhat, grad, hess
    s, c = math.sin(big), math.cos(big)
    b1, b2 = _rows(s, c, mode)
    z0 = l1 * s + l2 * c
    clip = min(max(z0, -u_max), u_max)
    h = 0.5 * z0 * z0 if abs(z0) <= u_max else u_max * abs(z0) - 0.5 * u_max * u_max
    grad[0], grad[1], grad[2] = -2.0 * h, 2.0 * l1, 2.0 * l2
    wf11, wf12, wf22 = out[6], out[7], out[8]
    if mode == SIN:
        i11, i12, i22 = 1.0 / wf11, 0.0, 0.0
    elif mode == COS:
        i11, i12, i22 = 0.0, 0.0, 1.0 / wf22
    else:
        det = wf11 * wf22 - wf12 * wf12
        i11, i12, i22 = wf22 / det, -wf12 / det, wf11 / det
    # d lam / dTheta at fixed d
    q1 = -(i11 * b1 + i12 * b2) * clip
    q2 = -(i12 * b1 + i22 * b2) * clip
    hess[1, 1], hess[1, 2], hess[2, 2] = 2.0 * i11, 2.0 * i12, 2.0 * i22
    hess[2, 1] = hess[1, 2]
    hess[0, 1] = hess[1, 0] = 2.0 * q1
    hess[0, 2] = hess[2, 0] = 2.0 * q2
    db1, db2 = _rows(c, -s, mode)
    hess[0, 0] = -2.0 * clip * (q1 * b1 + q2 * b2 + l1 * db1 + l2 * db2)
    return status, jhat, grad, hess


@njit
def fill_pieces(l1, l2, u_max, big, phi, out_a, out_b, out_s):
    """Pieces of ``[0, Theta]`` in time to go: ``(a, b, sign)``, sign 0 where unsaturated.

    ``l1 = NaN`` stands for the bang-bang control of phase ``phi``. Returns the number of
    pieces written to the output arrays (length at least ``2 (Theta / pi + 4)``).
    """
    if math.isnan(l1):
        beta = 0.0
    else:
        rad = math.hypot(l1, l2)
        if rad <= u_max:
            out_a[0], out_b[0], out_s[0] = 0.0, big, 0.0
            return 1
        phi = math.atan2(l1, l2)
        beta = math.asin(u_max / rad)
    n = 0
    k0, k1 = switch_range(phi, big)
    for k in range(k0, k1 + 1):
        a, b, a_s, b_s, sg = _pieces_of(k, phi, beta, big)
        if b > a:
            out_a[n], out_b[n], out_s[n] = a, b, 0.0
            n += 1
        if b_s > a_s:
            out_a[n], out_b[n], out_s[n] = a_s, b_s, sg
            n += 1
    return n
