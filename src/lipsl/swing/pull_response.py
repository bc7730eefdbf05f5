r"""The swing foot's zero-state response to a waist pull still acting after lift-off.

With ``alpha = F / (M omega0^2)`` [m] acting until ``Theta_r = omega0 D_r``, the forced LIPM
(:mod:`lipsl.model.perturbation`) adds ``alpha (cosh theta - 1)`` to the pelvis while the
pull acts and ``alpha (cosh theta - cosh(theta - Theta_r))`` after it; the swing foot
(seed Eq. 3) then gains the particular solution

.. math:: y_\delta = \tfrac{\alpha}{2}\,[g(\theta) - H(\theta-\Theta_r)\, g(\theta-\Theta_r)],
          \qquad g(x) = \cosh x + \cos x - 2 ,

(``y'' + y = alpha (cosh theta - 1)`` from rest). Scalar compiled kernels.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.compiled import njit

__all__ = [
    "pull_closed_after",
    "pull_closed_on",
    "pull_constants",
    "pull_grid_pair",
    "pull_grid_rows",
    "pull_response_hat",
    "pull_response_row",
    "pull_series_after",
    "pull_series_after_g",
    "pull_series_on",
    "series_rows",
    "unit_grid_response",
]

#: Below this argument ``g`` and ``g'`` are summed as Taylor series (``g ~ x^4/12``).
_G_SERIES = 2.0


@njit
def _g_half(x):
    """``g(x)/2 = (cosh x + cos x)/2 - 1`` and ``g'(x)/2 = (sinh x - sin x)/2`` [-], stably."""
    if abs(x) >= _G_SERIES:
        return 0.5 * (math.cosh(x) + math.cos(x)) - 1.0, 0.5 * (math.sinh(x) - math.sin(x))
    return _g_series(x)


#: Taylor coefficients of :func:`_g_series` in ``u = x^4``: ``1/(4k)!`` (of ``g/2``) and
#: ``1/(4k-1)!`` (of ``g'/2``), ``k = 1..7`` (at ``|x| < 2`` the first omitted term,
#: ``x^31/31!``, is below 3e-25).
_A1, _A2, _A3, _A4, _A5, _A6, _A7 = (1.0 / math.factorial(4 * k) for k in range(1, 8))
_B1, _B2, _B3, _B4, _B5, _B6, _B7 = (1.0 / math.factorial(4 * k - 1) for k in range(1, 8))


@njit
def _g_series(x):
    """:func:`_g_half` below ``|x| = 2``: Taylor series (no branch, vectorisable in a loop).

    ``g/2 = u P(u)`` and ``g'/2 = x^3 Q(u)`` with ``u = x^4``, the polynomials ``P`` and
    ``Q`` of the coefficients above in Horner form: multiplications and additions only (no
    division in the dependency chain).
    """
    x2 = x * x
    u = x2 * x2
    p = _A1 + u * (_A2 + u * (_A3 + u * (_A4 + u * (_A5 + u * (_A6 + u * _A7)))))
    q = _B1 + u * (_B2 + u * (_B3 + u * (_B4 + u * (_B5 + u * (_B6 + u * _B7)))))
    return u * p, x2 * x * q


@njit
def pull_constants(theta_r):
    """Constants of :func:`pull_response_row`: ``e^-h, sinh h, sin h, cos h``, ``h = Theta_r/2``."""
    h = 0.5 * theta_r
    return math.exp(-h), math.sinh(h), math.sin(h), math.cos(h)


@njit
def pull_response_row(theta, c, s, ep, alpha, theta_r, k):
    """Zero-state swing-foot response ``(y_d, y_d')`` [m] to the pull at ``theta`` (scalar).

    ``c, s, ep``: ``cos``, ``sin`` and ``e^theta`` of ``theta`` (a row of the duration
    grid's table, or computed); ``k``: :func:`pull_constants` of ``theta_r``. Below
    ``|x| = 2`` ``g`` is a Taylor series; beyond, ``cosh`` and ``sinh`` come from ``e^theta``
    and ``g(theta) - g(theta - Theta_r)`` from sum-to-product with the addition formulas (no
    ``cosh - cosh`` cancellation, no transcendental function per point). Zero when
    ``alpha = 0`` or ``theta_r = 0`` (bit for bit the unforced problem).
    """
    if alpha == 0.0 or theta_r <= 0.0:
        return 0.0, 0.0
    if theta >= _G_SERIES:
        if theta <= theta_r:
            return pull_closed_on(c, s, ep, alpha)
        return pull_closed_after(c, s, ep, alpha, k)
    if theta > theta_r:
        return pull_series_after(theta, alpha, theta_r)
    g, dg = _g_half(theta)  # theta <= -2 (never on a duration grid): the closed form
    return alpha * g, alpha * dg


@njit
def pull_closed_on(c, s, ep, alpha):
    """:func:`pull_response_row` for ``2 <= theta <= theta_r`` (the pull still acting)."""
    inv = 1.0 / ep  # g/2 = (cosh + cos)/2 - 1, g'/2 = (sinh - sin)/2
    return alpha * (0.25 * (ep + inv) + 0.5 * c - 1.0), alpha * 0.5 * (0.5 * (ep - inv) - s)


@njit
def pull_closed_after(c, s, ep, alpha, k):
    """:func:`pull_response_row` for ``theta >= 2``, ``theta > theta_r`` (sum-to-product)."""
    big = ep * k[0]  # e^(theta - h)
    sh_mid, ch_mid = 0.5 * (big - 1.0 / big), 0.5 * (big + 1.0 / big)
    sn_mid, cs_mid = s * k[3] - c * k[2], c * k[3] + s * k[2]
    return alpha * (sh_mid * k[1] - sn_mid * k[2]), alpha * (ch_mid * k[1] - cs_mid * k[2])


@njit
def pull_series_on(theta, alpha):
    """:func:`pull_response_row` for ``0 <= theta < 2``, ``theta <= theta_r`` (series)."""
    g, dg = _g_series(theta)
    return alpha * g, alpha * dg


@njit
def pull_series_after(theta, alpha, theta_r):
    """:func:`pull_response_row` for ``theta_r < theta < 2`` (two series)."""
    g, dg = _g_series(theta)
    return pull_series_after_g(g, dg, theta, alpha, theta_r)


@njit
def pull_series_after_g(g, dg, theta, alpha, theta_r):
    """:func:`pull_series_after` with ``g, dg`` the series of ``theta`` (e.g. from a table)."""
    g2, dg2 = _g_series(theta - theta_r)
    return alpha * (g - g2), alpha * (dg - dg2)


@njit
def _above(x, bound, strict):
    return x > bound if strict else x >= bound


@njit
def _first_above(tab, k0, m, bound, strict):
    """First ``i < m`` with ``tab[0, k0 + i] > bound`` (``>=`` if not ``strict``), else ``m``.

    ``tab[0]`` is increasing and evenly spaced: a guess from the spacing, then corrected by
    comparisons to the index a scan from ``i = 0`` finds.
    """
    i = 0
    if m > 1 and bound == bound:
        guess = (bound - tab[0, k0]) / (tab[0, k0 + 1] - tab[0, k0])
        i = int(min(max(guess, 0.0), float(m)))
    while i > 0 and _above(tab[0, k0 + i - 1], bound, strict):
        i -= 1
    while i < m and not _above(tab[0, k0 + i], bound, strict):
        i += 1
    return i


@njit
def pull_grid_rows(tab, g_row, k0, m, alpha, theta_r, pc, out):
    """:func:`pull_response_row` at ``theta = tab[0, k0 + i]``, ``i < m``, into ``out[:, i]``.

    ``tab``: the duration grid's table (rows 0-3: ``theta`` increasing, ``cos, sin,
    e^theta``) with the rows of :func:`series_rows` at ``g_row, g_row + 1`` (required);
    ``pc``: :func:`pull_constants` of ``theta_r``. The grid is cut where the series gives way
    to the closed form and where the pull ends: one loop per branch of
    :func:`pull_response_row` (values bit for bit its own), none with a branch inside, the
    long ones over 1-d slices in loops of their own (SIMD). ``alpha != 0``, ``theta_r > 0``.
    """
    pull_grid_pair(tab, g_row, k0, m, alpha, theta_r, pc, out[0], out[1])


@njit
def pull_grid_pair(tab, g_row, k0, m, alpha, theta_r, pc, y, dy):
    """:func:`pull_grid_rows` into the 1-d arrays ``y`` and ``dy`` (``y_d``, ``y_d'``)."""
    if tab.shape[0] <= g_row + 1:
        raise ValueError("the duration grid's table has no series rows (region_table)")
    b_tr = _first_above(tab, k0, m, theta_r, True)
    b_2 = _first_above(tab, k0, m, _G_SERIES, False)
    i1, i3 = min(b_tr, b_2), max(b_tr, b_2)
    for i in range(i1):
        y[i], dy[i] = alpha * tab[g_row, k0 + i], alpha * tab[g_row + 1, k0 + i]
    if b_2 > i1:
        a, b = k0 + i1, k0 + b_2
        g, dg = tab[g_row, a:b], tab[g_row + 1, a:b]
        _series_after_loop(g, dg, tab[0, a:b], alpha, theta_r, y[i1:b_2], dy[i1:b_2])
    for i in range(b_2, i3):
        k = k0 + i
        y[i], dy[i] = pull_closed_on(tab[1, k], tab[2, k], tab[3, k], alpha)
    if m > i3:
        a, b = k0 + i3, k0 + m
        c, s, ep = tab[1, a:b], tab[2, a:b], tab[3, a:b]
        _closed_after_loop(c, s, ep, alpha, pc, y[i3:m], dy[i3:m])


@njit
def _series_after_loop(g, dg, theta, alpha, theta_r, y, dy):
    for i in range(theta.size):
        y[i], dy[i] = pull_series_after_g(g[i], dg[i], theta[i], alpha, theta_r)


@njit
def _closed_after_loop(c, s, ep, alpha, pc, y, dy):
    for i in range(c.size):
        y[i], dy[i] = pull_closed_after(c[i], s[i], ep[i], alpha, pc)


@njit
def unit_grid_response(tab, g_row, k0, m, theta_r, pc):
    """:func:`pull_grid_rows` of a unit pull (``alpha = 1``) as a new ``(2, m)`` array."""
    out = np.empty((2, m))
    if m:
        pull_grid_rows(tab, g_row, k0, m, 1.0, theta_r, pc, out)
    return out


@njit
def series_rows(theta, g, dg):
    """``g/2, g'/2`` of :func:`pull_response_row`'s series at each ``theta < 2`` (NaN beyond).

    A table of them on the duration grid saves the grid one series per point, bit for bit.
    """
    for i in range(theta.size):
        if abs(theta[i]) < _G_SERIES:
            g[i], dg[i] = _g_series(theta[i])
        else:
            g[i], dg[i] = math.nan, math.nan


@njit
def pull_response_hat(theta, alpha, theta_r):
    """Zero-state swing-foot response ``(y_d, y_d')`` [m] to the pull at ``theta`` (scalar)."""
    if alpha == 0.0 or theta_r <= 0.0:
        return 0.0, 0.0
    k = pull_constants(theta_r)
    return pull_response_row(
        theta, math.cos(theta), math.sin(theta), math.exp(theta), alpha, theta_r, k
    )
