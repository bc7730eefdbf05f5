r"""The cost of a capture step as a function of the duration: cost evaluators of the search.

A step lands at ``x_land = xi0 e^Theta + b`` per plane (``xi0 = x0 + nu0`` the capture point
at lift-off, ``b`` the capture offset, 0 for capture); the swing cost of
:mod:`lipsl.swing` is then a function of ``Theta = omega0 T`` alone, and in 3D
``J = J_x + J_y`` with one ``Theta`` shared by both planes.

Per-``Theta`` coefficients. Everything in the minimum-effort cost that does not depend on the
lift-off state (``cos``, ``sin``, ``e^Theta``, the pelvis-drive coefficients of
:func:`lipsl.swing.kernels.pelvis_basis` and the Gramian) is one *row*
(:func:`capture_row`); the closed form is :func:`plane_cost` of a row. The grid of the
duration search reads the rows of ``Theta_k = k GRID_STEP`` from a table built once
(:func:`capture_table`), so that a grid value *is* the closed form at ``Theta_k``, bit for
bit, at the price of a few multiplications (no rounding repair, no quadratic form).

Cost evaluators (:mod:`lipsl.step.search` protocol) with the parameter vector of
:func:`case_parameters`: :func:`optimal_cost` / :func:`optimal_grid` (analytic first and
second derivatives) and :func:`polynomial_cost` / :func:`polynomial_grid` (cubic and
quintic, central differences).
"""

from __future__ import annotations

import math
import threading

import numpy as np

from ..model.compiled import njit
from ..swing import kernels as K
from ..swing import polynomial as P
from .search import FD_STEP, GRID_STEP, THETA_MAX, TIE_ATOL, central_differences

__all__ = [
    "NPARAM",
    "ROW",
    "capture_row",
    "capture_table",
    "case_parameters",
    "optimal_cost",
    "optimal_grid",
    "plane_cost",
    "plane_derivatives",
    "polynomial_cost",
    "polynomial_grid",
    "tie_scale",
]

#: Columns of a row: theta, cos, sin, e^theta, k1..k4 (pelvis drive), w11, w12, w22, det.
ROW = 12
#: Then the polynomial families' columns (:func:`lipsl.swing.polynomial.polynomial_basis`).
POLY_ROW = 15
#: Parameters of a case: x plane (x0, nu0, s0, sig0, b), y plane (same), has_y, free, family.
NPARAM = 13
_HAS_Y, _FREE, _FAMILY = 10, 11, 12


@njit
def capture_row(theta):
    """The state-independent coefficients of the capture-step cost at ``theta`` (12-tuple)."""
    c = math.cos(theta)
    s = math.sin(theta)
    ep = math.exp(theta)
    k1, k2, k3, k4 = K.pelvis_basis_sc(theta, c, s, ep)
    w11, w12, w22, det = K.gramian_sc(theta, s, c)
    return theta, c, s, ep, k1, k2, k3, k4, w11, w12, w22, det


@njit
def plane_cost(r, x0, nu0, s0, sig0, b, free):
    """``(Jhat, lam1, lam2)`` of one plane's capture step from the row ``r`` of its ``Theta``.

    ``d = (xi0 e^Theta + b - y, -y')`` with the torque-free response ``y`` of
    :func:`lipsl.swing.kernels.unforced`, then the Schur-form multipliers.
    """
    y, dy = K.unforced_from_basis(r[0], x0, nu0, s0, sig0, r[1], r[2], r[4], r[5], r[6], r[7])
    d1 = (x0 + nu0) * r[3] + b - y
    return K.multipliers_w(r[8], r[9], r[10], r[11], d1, -dy, free)


@njit
def plane_derivatives(r, x0, nu0, s0, sig0, b, free):
    r"""``(Jhat, Jhat', Jhat'')`` of one plane (derivatives in ``Theta``).

    With ``xi = xi0 e^Theta`` and the pelvis ``x_p = P e^Theta + N e^-Theta``:
    ``d = (xi + b - y, -y')``, ``d' = (xi - y', y - x_p)``, ``d'' = (xi - x_p + y, y' - x_p')``.
    Because ``dW/dTheta = beta beta^T`` with ``beta = (sin Theta, cos Theta)``,

    .. math:: \hat J' = 2 d'^T \lambda - (\beta^T \lambda)^2, \qquad \lambda = W^{-1} d,

    and ``Jhat''`` follows with ``lambda' = W^{-1} (d' - beta beta^T lambda)``.
    """
    theta, c, s, big_e = r[0], r[1], r[2], r[3]
    y, dy = K.unforced_from_basis(theta, x0, nu0, s0, sig0, c, s, r[4], r[5], r[6], r[7])
    xi = (x0 + nu0) * big_e
    xp = 0.5 * (x0 + nu0) * big_e + 0.5 * (x0 - nu0) / big_e
    dxp = 0.5 * (x0 + nu0) * big_e - 0.5 * (x0 - nu0) / big_e
    w11, w12, w22, det = r[8], r[9], r[10], r[11]
    lam1, lam2, j = K.multipliers_w(w11, w12, w22, det, xi + b - y, -dy, free)
    d1p, d2p = xi - dy, y - xp
    beta = s * lam1 + c * lam2
    l1p, l2p, _ = K.multipliers_w(w11, w12, w22, det, d1p - s * beta, d2p - c * beta, free)
    jp = 2.0 * (d1p * lam1 + d2p * lam2) - beta * beta
    betap = c * lam1 - s * lam2 + s * l1p + c * l2p
    jpp = 2.0 * ((xi - xp + y) * lam1 + (dy - dxp) * lam2 + d1p * l1p + d2p * l2p - beta * betap)
    return j, jp, jpp


@njit
def optimal_cost(theta, p, order):
    """Cost evaluator of the ``optimal`` family: ``J = J_x + J_y`` and its derivatives."""
    r = capture_row(theta)
    free = p[_FREE] != 0.0
    if order == 0:
        j = plane_cost(r, p[0], p[1], p[2], p[3], p[4], free)[2]
        if p[_HAS_Y] != 0.0:
            j += plane_cost(r, p[5], p[6], p[7], p[8], p[9], free)[2]
        return j, 0.0, 0.0
    j, jp, jpp = plane_derivatives(r, p[0], p[1], p[2], p[3], p[4], free)
    if p[_HAS_Y] != 0.0:
        jy, jyp, jypp = plane_derivatives(r, p[5], p[6], p[7], p[8], p[9], free)
        j, jp, jpp = j + jy, jp + jyp, jpp + jypp
    return j, jp, jpp


@njit
def _grid_plane(p, o, tab, k0, m, free, out, add):
    x0, nu0, s0, sig0, b = p[o], p[o + 1], p[o + 2], p[o + 3], p[o + 4]
    # one 1-d array per column: the loop then compiles to SIMD code
    t0, t1, t2, t3, t4, t5 = tab[0], tab[1], tab[2], tab[3], tab[4], tab[5]
    t6, t7, t8, t9, t10, t11 = tab[6], tab[7], tab[8], tab[9], tab[10], tab[11]
    for i in range(m):
        k = k0 + i
        r = (t0[k], t1[k], t2[k], t3[k], t4[k], t5[k], t6[k], t7[k], t8[k], t9[k], t10[k], t11[k])
        j = plane_cost(r, x0, nu0, s0, sig0, b, free)[2]
        out[i] = out[i] + j if add else j


@njit
def optimal_grid(p, tab, k0, m, out):
    """Grid values of :func:`optimal_cost` from the rows of :func:`capture_table`."""
    free = p[_FREE] != 0.0
    _grid_plane(p, 0, tab, k0, m, free, out, False)
    if p[_HAS_Y] != 0.0:
        _grid_plane(p, 5, tab, k0, m, free, out, True)


@njit
def _polynomial_plane(theta, big_e, p, o, family, free, r):
    x0, nu0, s0, sig0 = p[o], p[o + 1], p[o + 2], p[o + 3]
    xl = (x0 + nu0) * big_e + p[o + 4]
    a = P.polynomial_coefficients(theta, s0, sig0, xl, 0.0, family, free)
    return P.polynomial_cost_basis(theta, x0, nu0, a, P.polynomial_order(family, free), r)


@njit
def _polynomial_value(theta, big_e, p, r):
    """``J_x + J_y`` of a polynomial family from the :func:`polynomial_basis` row ``r``."""
    family = int(p[_FAMILY])
    free = p[_FREE] != 0.0
    j = _polynomial_plane(theta, big_e, p, 0, family, free, r)
    if p[_HAS_Y] != 0.0:
        j += _polynomial_plane(theta, big_e, p, 5, family, free, r)
    return j


@njit
def _value_at(theta, p):
    return _polynomial_value(theta, math.exp(theta), p, P.polynomial_basis(theta))


@njit
def polynomial_cost(theta, p, order):
    """Cost evaluator of the ``cubic``/``quintic`` families (central differences)."""
    j0 = _value_at(theta, p)
    if order == 0:
        return j0, 0.0, 0.0
    h = FD_STEP
    jm = _value_at(max(theta - h, 1e-12), p)
    jp = _value_at(theta + h, p)
    return central_differences(j0, jm, jp, h)


@njit
def polynomial_grid(p, tab, k0, m, out):
    """Grid values of :func:`polynomial_cost` from the polynomial rows of the table."""
    family = int(p[_FAMILY])
    free = p[_FREE] != 0.0
    n = P.polynomial_order(family, free)
    th, ex = tab[0], tab[3]
    size = np.empty(m)
    jy = np.empty(m)
    _plane_values(p, 0, tab, k0, m, family, free, n, out, size)
    if p[_HAS_Y] != 0.0:
        size_y = np.empty(m)
        _plane_values(p, 5, tab, k0, m, family, free, n, jy, size_y)
    for i in range(m):
        k = k0 + i
        if P.needs_quadrature(th[k], out[i], size[i]):
            xl = (p[0] + p[1]) * ex[k] + p[4]
            a = P.polynomial_coefficients(th[k], p[2], p[3], xl, 0.0, family, free)
            out[i] = P.polynomial_cost_quadrature(th[k], p[0], p[1], a, n)
        if p[_HAS_Y] != 0.0:
            j = jy[i]
            if P.needs_quadrature(th[k], j, size_y[i]):
                xl = (p[5] + p[6]) * ex[k] + p[9]
                a = P.polynomial_coefficients(th[k], p[7], p[8], xl, 0.0, family, free)
                j = P.polynomial_cost_quadrature(th[k], p[5], p[6], a, n)
            out[i] += j


@njit
def _plane_values(p, o, tab, k0, m, family, free, n, out, size):
    """Closed form and term size of one plane on the grid (a loop that compiles to SIMD)."""
    x0, nu0, s0, sig0, b = p[o], p[o + 1], p[o + 2], p[o + 3], p[o + 4]
    th, ex = tab[0], tab[3]
    c0, c1, c2, c3, c4, c5, c6, c7 = (
        tab[12],
        tab[13],
        tab[14],
        tab[15],
        tab[16],
        tab[17],
        tab[18],
        tab[19],
    )
    c8, c9, c10, c11, c12, c13, c14 = tab[20], tab[21], tab[22], tab[23], tab[24], tab[25], tab[26]
    for i in range(m):
        k = k0 + i
        r = (c0[k], c1[k], c2[k], c3[k], c4[k], c5[k], c6[k], c7[k], c8[k], c9[k], c10[k], c11[k],
             c12[k], c13[k], c14[k])  # fmt: skip
        a = P.polynomial_coefficients(th[k], s0, sig0, (x0 + nu0) * ex[k] + b, 0.0, family, free)
        out[i], size[i] = P.polynomial_cost_parts(th[k], x0, nu0, a, n, r)


@njit
def case_parameters(p, x, y, free, family):
    """Fill ``p`` (length :data:`NPARAM`) from the planes' ``(x0, nu0, s0, sig0, b)``."""
    for i in range(5):
        p[i] = x[i]
        p[5 + i] = y[i]
    p[_HAS_Y] = (
        1.0 if (y[0] != 0.0 or y[1] != 0.0 or y[2] != 0.0 or y[3] != 0.0 or y[4] != 0.0) else 0.0
    )
    p[_FREE] = 1.0 if free else 0.0
    p[_FAMILY] = family


@njit
def tie_scale(p):
    """Absolute tie tolerance :data:`TIE_ATOL` ``|z|^2`` of a case (both planes' states)."""
    zz = 0.0
    for i in (0, 1, 2, 3, 5, 6, 7, 8):
        zz += p[i] * p[i]
    return TIE_ATOL * zz


@njit
def _fill_table(tab):
    for k in range(tab.shape[1]):
        theta = max(k, 1) * GRID_STEP  # row 0 (Theta = 0) is never inside an interval
        r = capture_row(theta)
        for c in range(ROW):
            tab[c, k] = r[c]
        rp = P.polynomial_basis(theta)
        for c in range(len(rp)):
            tab[ROW + c, k] = rp[c]


_TABLE: list[np.ndarray] = []
_LOCK = threading.Lock()


def capture_table() -> np.ndarray:
    """The rows of ``Theta_k = k GRID_STEP`` up to :data:`THETA_MAX` (built on first use).

    Shape ``(ROW + POLY_ROW, K)``: column ``k`` is :func:`capture_row` of ``Theta_k``
    followed by :func:`lipsl.swing.polynomial.polynomial_basis` of it (read-only).
    """
    if not _TABLE:
        with _LOCK:
            if not _TABLE:
                tab = np.empty((ROW + POLY_ROW, int(THETA_MAX / GRID_STEP) + 2))
                _fill_table(tab)
                tab.flags.writeable = False
                _TABLE.append(tab)
    return _TABLE[0]
