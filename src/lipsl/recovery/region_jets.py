r"""One plane's reduced cost ``J*`` at a duration and its derivatives in ``Theta`` (scalar kernels).

:func:`zero_j` and :func:`free_j`: ``J*`` and the landing point from the free response (the
grid's and the value's arithmetic). Their closed form (:mod:`lipsl.recovery.region_cost`,
family ``optimal``) differentiated exactly: every quantity travels as a jet (value, first,
second derivative in ``Theta``), from ``Y'' = x_p - Y`` (seed Eq. 3 without torque),
``W11' = sin^2``, ``W12' = sin cos``, ``W22' = cos^2``, ``det' = W11`` and ``c' = c``.

Both planes share ``Theta``, so the jets that depend on ``Theta`` alone (the Gramian's,
``W12/W22`` and ``W22/det``, the pull's hyperbolic functions in the forced pelvis) are
computed once per duration by :func:`shared_jets` and passed to :func:`optimal_plane` of
each plane: the same arithmetic as computing them per plane, bit for bit.
"""

from __future__ import annotations

import math

from ..model.compiled import njit
from ..model.perturbation import forced_pelvis_terms, pelvis_pull_terms
from ..swing import kernels as K

__all__ = [
    "clip_jet",
    "free_j",
    "jet_div",
    "jet_mul",
    "optimal_plane",
    "ratio_gain",
    "shared_jets",
    "slack",
    "zero_j",
]


@njit
def jet_mul(a0, a1, a2, b0, b1, b2):
    """Product of two jets ``(value, first, second derivative)``."""
    return a0 * b0, a1 * b0 + a0 * b1, a2 * b0 + 2.0 * a1 * b1 + a0 * b2


@njit
def jet_div(a0, a1, a2, b0, b1, b2):
    """Quotient of two jets ``(value, first, second derivative)``."""
    q0 = a0 / b0
    q1 = (a1 - q0 * b1) / b0
    return q0, q1, (a2 - 2.0 * q1 * b1 - q0 * b2) / b0


@njit
def slack(h, c):
    """Tolerance [m] of an empty landing interval's test at the bound ``h``, capture ``c``."""
    return 1e-12 * max(1.0, abs(h), abs(c))


@njit
def zero_j(y, dy, c, a, b, low, high, w22, ratio, gain):
    """``(J*, p_land)`` from the free response, zero touchdown velocity (branch-free).

    ``ratio = W12 / W22`` and ``gain = W22 / det`` (:func:`ratio_gain`: state-independent,
    tabulated on the grid, shared by the planes).
    """
    lo = max(c - a, low)
    hi = min(c + b, high)
    m0 = ratio * dy
    xc = min(max(y - m0, lo), hi)
    e = (xc - y) + m0
    j = dy * dy / w22 + gain * (e * e)
    return (math.inf if lo > hi + slack(hi, c) else j), xc


@njit
def ratio_gain(w12, w22, det):
    """``(W12 / W22, W22 / det)`` of a Gramian: the factors of :func:`zero_j`."""
    return w12 / w22, w22 / det


@njit
def free_j(y, c, a, b, low, high, w11):
    """``(J*, p_land)`` from the free response, free touchdown velocity (branch-free)."""
    lo = max(c - a, low)
    hi = min(c + b, high)
    xc = min(max(y, lo), hi)
    e = xc - y
    return (math.inf if lo > hi + slack(hi, c) else e * e / w11), xc


@njit
def clip_jet(x0, x1, x2, c, a, b, low, high):
    """``clip(x, lo, hi)`` as a jet, the bounds ``max(c - a, L1)``, ``min(c + b, L2)``."""
    if c - a >= low:
        lo0, lo1 = c - a, c
    else:
        lo0, lo1 = low, 0.0
    if c + b <= high:
        hi0, hi1 = c + b, c
    else:
        hi0, hi1 = high, 0.0
    if lo0 > hi0 + slack(hi0, c):
        return math.inf, 0.0, 0.0, False
    if x0 < lo0:
        return lo0, lo1, lo1, True
    if x0 > hi0:
        return hi0, hi1, hi1, True
    return x0, x1, x2, True


@njit
def shared_jets(r, theta_r, pulled):
    """The jets of the row ``r`` (``capture_row``) that do not depend on the case's state.

    Returns ``(w22 jet, W12/W22 jet, W22/det jet, W11 jet, 1/e^theta, pull terms)``; the pull
    terms (:func:`~lipsl.model.perturbation.pelvis_pull_terms`) only when ``pulled``.
    """
    cs, sn = r[1], r[2]
    w11, w12, w22, det = r[8], r[9], r[10], r[11]
    w22j = (w22, cs * cs, -2.0 * sn * cs)
    ratio = jet_div(w12, sn * cs, cs * cs - sn * sn, *w22j)
    gain = jet_div(*w22j, det, w11, sn * sn)
    w11j = (w11, sn * sn, 2.0 * sn * cs)
    q = pelvis_pull_terms(r[0], theta_r) if pulled else (0.0, 0.0)
    return w22j, ratio, gain, w11j, 1.0 / r[3], q


@njit
def optimal_plane(r, st, lim, xe, tr, sh_r, free, yd, sh):
    """``(J*, J*', J*'', p_land)`` of one plane (family ``optimal``) from the row ``r``.

    ``st``: the plane's ``(x0, nu0, s0, sig0, alpha)``; ``lim``: ``(a, b, low, high)``;
    ``xe``: its effective capture point; ``tr, sh_r``: ``Theta_r`` and ``sinh(Theta_r/2)``;
    ``yd``: its pull's response ``(y_d, y_d')`` at ``r``; ``sh``: :func:`shared_jets` of ``r``.
    """
    theta, cs, sn, big_e = r[0], r[1], r[2], r[3]
    x0, nu0, s0, sig0, alpha = st
    y, dy = K.unforced_from_basis(theta, x0, nu0, s0, sig0, cs, sn, r[4], r[5], r[6], r[7])
    y += yd[0]
    dy += yd[1]
    c = xe * big_e
    xp, dxp = forced_pelvis_terms(theta, big_e, sh[4], x0, nu0, alpha, tr, sh_r, sh[5])
    y2, y3 = xp - y, dxp - dy
    if free:
        xc0, xc1, xc2, ok = clip_jet(y, dy, y2, c, *lim)
        if not ok:
            return math.inf, 0.0, 0.0, math.nan
        e0, e1, e2 = xc0 - y, xc1 - dy, xc2 - y2
        j = jet_div(*jet_mul(e0, e1, e2, e0, e1, e2), *sh[3])
        return j[0], j[1], j[2], xc0
    w22j = sh[0]
    m0, m1, m2 = jet_mul(*sh[1], dy, y2, y3)
    xc0, xc1, xc2, ok = clip_jet(y - m0, dy - m1, y2 - m2, c, *lim)
    if not ok:
        return math.inf, 0.0, 0.0, math.nan
    # e = (p - Y) + (W12/W22) Y', as in the Schur form of multipliers_w
    e0, e1, e2 = (xc0 - y) + m0, (xc1 - dy) + m1, (xc2 - y2) + m2
    a0, a1, a2 = jet_div(*jet_mul(dy, y2, y3, dy, y2, y3), *w22j)
    b0, b1, b2 = jet_mul(*sh[2], *jet_mul(e0, e1, e2, e0, e1, e2))
    return a0 + b0, a1 + b1, a2 + b2, xc0
