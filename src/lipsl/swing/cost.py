"""The swing cost and peak torque of one swing, for every family (scalar kernels + arrays).

:func:`swing_cost_hat` and :func:`swing_peak_hat` are the compiled scalar kernels (family as
an integer code of :mod:`lipsl.swing.polynomial`); :func:`swing_cost` and
:func:`peak_control` broadcast them over arrays, with the family and touchdown condition
by name. Dimensionless as in :mod:`lipsl.swing.kernels`: ``J = (m z0)^2 omega0^3 Jhat``,
``tau = m z0 omega0^2 u``.
"""

from __future__ import annotations

from ..model.compiled import broadcast_call, njit
from . import kernels as K
from . import polynomial as P

__all__ = [
    "FAMILIES",
    "PEAK_SAMPLES",
    "TOUCHDOWN",
    "TORQUE_RTOL",
    "peak_control",
    "swing_cost",
    "swing_cost_hat",
    "swing_peak_hat",
]

#: Trajectory families by name (codes in :data:`lipsl.swing.polynomial.FAMILY_CODES`).
FAMILIES = ("optimal", "cubic", "quintic")
#: Touchdown conditions of the swing foot: velocity zero, or free.
TOUCHDOWN = ("zero", "free")
#: Samples of a polynomial family's control in its peak search (then Newton on two maxima).
PEAK_SAMPLES = 129
#: A peak torque within this relative margin of ``max_torque`` respects the bound.
TORQUE_RTOL = 1e-12


@njit
def swing_cost_hat(theta, x0, nu0, s0, sig0, x_land, family, free):
    """Dimensionless swing cost ``Jhat`` [m^2] of one swing (family code, bool ``free``)."""
    if family == P.OPTIMAL:
        y, dy = K.unforced(theta, x0, nu0, s0, sig0)
        return K.multipliers(theta, x_land - y, -dy, free)[2]
    n = P.polynomial_order(family, free)
    a = P.polynomial_coefficients(theta, s0, sig0, x_land, 0.0, family, free)
    return P.polynomial_cost(theta, x0, nu0, a, n)


@njit
def swing_peak_hat(theta, x0, nu0, s0, sig0, x_land, family, free):
    """Peak ``|u|`` [m] of one swing: exact for ``optimal``, sampled + Newton otherwise."""
    if family == P.OPTIMAL:
        y, dy = K.unforced(theta, x0, nu0, s0, sig0)
        lam1, lam2, _ = K.multipliers(theta, x_land - y, -dy, free)
        return K.sinusoid_peak(lam1, lam2, theta)
    n = P.polynomial_order(family, free)
    a = P.polynomial_coefficients(theta, s0, sig0, x_land, 0.0, family, free)
    q = P.polynomial_u_coefficients(theta, a, n)
    return P.polynomial_peak(theta, x0, nu0, q, n, PEAK_SAMPLES)


@njit
def _cost_loop(th, x0, nu0, s0, sig0, xl, family, free, out):
    for i in range(th.size):
        out[i] = swing_cost_hat(th[i], x0[i], nu0[i], s0[i], sig0[i], xl[i], family, free)


@njit
def _peak_loop(th, x0, nu0, s0, sig0, xl, family, free, out):
    for i in range(th.size):
        out[i] = swing_peak_hat(th[i], x0[i], nu0[i], s0[i], sig0[i], xl[i], family, free)


def swing_cost(theta, x0, nu0, s0, sig0, x_land, *, family="optimal", touchdown="zero"):
    """Dimensionless swing cost ``Jhat`` [m^2] over broadcast arrays.

    Parameters
    ----------
    theta : array_like
        Dimensionless duration ``omega0 T`` (> 0).
    x0, nu0 : array_like
        Pelvis position [m] and ``v0/omega0`` [m] at lift-off.
    s0, sig0 : array_like
        Swing-foot position [m] and ``sv0/omega0`` [m] at lift-off.
    x_land : array_like
        Landing point [m].
    family : {"optimal", "cubic", "quintic"}
        Trajectory family.
    touchdown : {"zero", "free"}
        Touchdown-velocity condition.

    Returns
    -------
    numpy.ndarray
        ``Jhat`` [m^2]; the dimensional cost is ``(m z0)^2 omega0^3 Jhat``.
    """
    extra = (P.FAMILY_CODES[family], touchdown == "free")
    return broadcast_call(_cost_loop, 1, (theta, x0, nu0, s0, sig0, x_land), extra)[0]


def peak_control(theta, x0, nu0, s0, sig0, x_land, *, family="optimal", touchdown="zero"):
    """Peak ``|u|`` [m] of the swing over broadcast arrays (``tau = m z0 omega0^2 u``).

    ``optimal``: exact maximum of the sinusoid ``lam1 sin(Theta - theta) + lam2 cos(...)``.
    Polynomial families: the maximum of ``|y'' + y - x_p|`` on :data:`PEAK_SAMPLES` points,
    its two best local maxima refined by Newton (:func:`lipsl.swing.polynomial.polynomial_peak`).
    """
    extra = (P.FAMILY_CODES[family], touchdown == "free")
    return broadcast_call(_peak_loop, 1, (theta, x0, nu0, s0, sig0, x_land), extra)[0]
