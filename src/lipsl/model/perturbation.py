r"""Waist pull: a rectangular force on the pelvis and the forced LIPM it drives.

The subject stands at rest over the stance foot. A force ``F`` [N] (positive forward; its
lateral component ``F_y`` positive to the left) pulls the pelvis from the onset for ``D``
seconds; the swing foot lifts off a reaction time ``R`` after the onset. With the external
force the LIPM (seed Eq. 7) reads ``xdd_p = omega0^2 x_p + F / M`` in each plane while the
force acts, closed form piecewise (:func:`pull_liftoff`, :func:`forced_pelvis`). If
``D > R`` the force acts ``D_r = D - R`` more seconds during the swing; in dimensionless time
``theta = omega0 t`` (``Theta_r = omega0 D_r``, ``alpha = F / (M omega0^2)`` [m])

.. math:: x_p(\theta) = x_0\cosh\theta + \nu_0\sinh\theta
          + \alpha\,[\cosh\theta - \cosh((\theta - \Theta_r)^+)].

"Capture" while the force acts means: the body comes to rest over the landing point once the
force is over. With the capture point ``xi = x + x'`` the forced LIPM gives
``xi' = xi - p + alpha(theta)`` (``p`` the CoP), so a CoP at the stance foot until touchdown
``Theta`` and at ``x_land`` after it keeps ``xi`` bounded only for
``x_land = xi_eff e^Theta``, whatever ``Theta`` is relative to ``Theta_r``, with the
effective capture point at lift-off ``xi_eff = xi0 + alpha (1 - e^{-Theta_r})``
(:func:`effective_capture_point`). The swing problem under the pull is in
:mod:`lipsl.swing.forced`.

The formulas are scalar compiled kernels (``*_hat``, :mod:`lipsl.model.compiled`); the
functions without the suffix broadcast them over arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .body import Body, LiftoffState
from .compiled import broadcast_call, njit
from .validation import check_finite, check_nonnegative, check_positive

__all__ = [
    "WaistPull",
    "capture_landing_hat",
    "effective_capture_point",
    "effective_capture_point_hat",
    "forced_capture_landing",
    "forced_pelvis",
    "forced_pelvis_hat",
    "forced_pelvis_row",
    "forced_pelvis_terms",
    "pelvis_pull_terms",
    "pull_liftoff",
    "pull_liftoff_hat",
]


@dataclass(frozen=True)
class WaistPull:
    """Rectangular waist pull on a subject standing at rest over the stance foot.

    Parameters
    ----------
    force : float
        Forward component of the pull force on the pelvis F [N]; positive forward (+x).
    duration : float
        Pulse duration D [s] (> 0).
    reaction_time : float
        Time from the onset to lift-off R [s] (>= 0).
    onset : float, optional
        Pull onset [s] on the experiment clock, default 0; lift-off is at ``onset + R``.
    force_y : float, optional
        Lateral component F_y [N], positive to the left (+y), default 0; same pulse.
    """

    force: float
    duration: float
    reaction_time: float
    onset: float = 0.0
    force_y: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "force", float(check_finite("pull_force", self.force)))
        object.__setattr__(self, "duration", float(check_positive("pull_duration", self.duration)))
        object.__setattr__(
            self, "reaction_time", float(check_nonnegative("reaction_time", self.reaction_time))
        )
        object.__setattr__(self, "onset", float(check_nonnegative("pull_onset", self.onset)))
        object.__setattr__(self, "force_y", float(check_finite("pull_force_y", self.force_y)))

    def liftoff(self, body: Body) -> tuple[LiftoffState, float]:
        """Sagittal lift-off state (feet together, swing foot at rest), residual time [s]."""
        x0, v0, res = pull_liftoff_hat(
            self.force / body.body_mass, self.duration, self.reaction_time, body.omega
        )
        return LiftoffState(x0, v0), res

    def lateral_liftoff(self, body: Body) -> tuple[float, float]:
        """Lateral pelvis position [m] and velocity [m/s] at lift-off (from ``force_y``)."""
        y0, vy0, _ = pull_liftoff_hat(
            self.force_y / body.body_mass, self.duration, self.reaction_time, body.omega
        )
        return y0, vy0


@njit
def pull_liftoff_hat(acc, duration, reaction_time, omega):
    """Pelvis state at lift-off after a rectangular pull from rest (one plane, scalar).

    Parameters
    ----------
    acc : float
        Force per body mass F/M [m/s^2].
    duration, reaction_time : float
        Pulse duration D [s] and onset-to-lift-off time R [s].
    omega : float
        LIPM frequency omega0 [1/s].

    Returns
    -------
    x0, v0, residual : float
        Pelvis position [m] and velocity [m/s] at lift-off, and ``max(D - R, 0)`` [s].
    """
    tau = omega * min(reaction_time, duration)
    half = math.sinh(0.5 * tau)
    x1 = acc / (omega * omega) * (2.0 * half * half)  # (cosh tau - 1) without cancellation
    v1 = acc / omega * math.sinh(tau)
    free = omega * max(reaction_time - duration, 0.0)
    ch, sh = math.cosh(free), math.sinh(free)
    return x1 * ch + v1 / omega * sh, x1 * omega * sh + v1 * ch, max(duration - reaction_time, 0.0)


@njit
def forced_pelvis_hat(theta, x0, nu0, alpha, theta_r):
    """Pelvis position [m] and ``dx/dtheta`` [m] under the residual pull (scalar).

    ``x0 cosh + nu0 sinh`` is summed as ``P e^theta + N e^-theta`` (``P = (x0 + nu0)/2``),
    which keeps its digits when the capture point is small; the pull part
    ``alpha (cosh theta - cosh(theta - Theta_r))`` as ``2 alpha sinh(theta - Theta_r/2)
    sinh(Theta_r/2)`` (``2 alpha sinh^2(theta/2)`` while the pull acts).
    """
    after = alpha != 0.0 and theta_r > 0.0 and theta > theta_r
    sh_r = math.sinh(0.5 * theta_r) if after else 0.0
    return forced_pelvis_row(theta, math.exp(theta), x0, nu0, alpha, theta_r, sh_r)


@njit
def forced_pelvis_row(theta, ep, x0, nu0, alpha, theta_r, sh_r):
    """:func:`forced_pelvis_hat` with ``ep = e^theta`` and ``sh_r = sinh(Theta_r / 2)`` given.

    For callers that hold both already (a row of the duration grid's table, the constants
    of a case): the same arithmetic, bit for bit, without their transcendental functions.
    """
    q = pelvis_pull_terms(theta, theta_r) if alpha != 0.0 and theta_r > 0.0 else (0.0, 0.0)
    return forced_pelvis_terms(theta, ep, 1.0 / ep, x0, nu0, alpha, theta_r, sh_r, q)


@njit
def pelvis_pull_terms(theta, theta_r):
    """The state-independent part of the pull in :func:`forced_pelvis_row` at ``theta``.

    ``(sinh(theta/2), sinh theta)`` while the pull acts, ``(sinh m, cosh m)`` with
    ``m = theta - Theta_r/2`` after it: shared by every plane pulled at the same ``theta``.
    """
    if theta <= theta_r:
        return math.sinh(0.5 * theta), math.sinh(theta)
    mid = theta - 0.5 * theta_r
    return math.sinh(mid), math.cosh(mid)


@njit
def forced_pelvis_terms(theta, ep, em, x0, nu0, alpha, theta_r, sh_r, q):
    """:func:`forced_pelvis_row` from ``em = 1/ep`` and ``q = pelvis_pull_terms(theta, .)``."""
    big_p = 0.5 * (x0 + nu0)
    big_n = 0.5 * (x0 - nu0)
    x = big_p * ep + big_n * em
    dx = big_p * ep - big_n * em
    if alpha != 0.0 and theta_r > 0.0:
        if theta <= theta_r:
            x += 2.0 * alpha * q[0] * q[0]
            dx += alpha * q[1]
        else:
            x += 2.0 * alpha * q[0] * sh_r
            dx += 2.0 * alpha * q[1] * sh_r
    return x, dx


@njit
def effective_capture_point_hat(x0, nu0, alpha, theta_r):
    """Effective capture point at lift-off ``xi0 + alpha (1 - e^{-Theta_r})`` [m] (scalar)."""
    return x0 + nu0 + alpha * (-math.expm1(-theta_r))


@njit
def capture_landing_hat(theta, xi_eff):
    """Landing point [m] that captures the body at touchdown ``theta``: ``xi_eff e^theta``."""
    return xi_eff * math.exp(theta)


@njit
def _liftoff_loop(acc, duration, reaction, omega, x0, v0, res):
    for i in range(acc.size):
        x0[i], v0[i], res[i] = pull_liftoff_hat(acc[i], duration[i], reaction[i], omega[i])


@njit
def _pelvis_loop(theta, x0, nu0, alpha, theta_r, x, dx):
    for i in range(theta.size):
        x[i], dx[i] = forced_pelvis_hat(theta[i], x0[i], nu0[i], alpha[i], theta_r[i])


@njit
def _landing_loop(theta, x0, nu0, alpha, theta_r, out):
    for i in range(theta.size):
        xi = effective_capture_point_hat(x0[i], nu0[i], alpha[i], theta_r[i])
        out[i] = capture_landing_hat(theta[i], xi)


def pull_liftoff(force, duration, reaction_time, body_mass, omega):
    """Pelvis state at lift-off after a rectangular pull from rest (arrays broadcast).

    Parameters
    ----------
    force : array_like
        Pull force F [N] (positive forward; the same function serves the lateral plane).
    duration : array_like
        Pulse duration D [s].
    reaction_time : array_like
        Onset-to-lift-off time R [s].
    body_mass : array_like
        Body mass M [kg].
    omega : array_like
        LIPM frequency omega0 = sqrt(g/z0) [1/s].

    Returns
    -------
    x0, v0, residual : numpy.ndarray
        Pelvis position [m] and velocity [m/s] at lift-off, and the time the pull still acts
        after lift-off, ``max(D - R, 0)`` [s].
    """
    acc = broadcast_call(_div_loop, 1, (force, body_mass))[0]
    return broadcast_call(_liftoff_loop, 3, (acc, duration, reaction_time, omega))


@njit
def _div_loop(a, b, out):
    for i in range(a.size):
        out[i] = a[i] / b[i]


def forced_pelvis(theta, x0, nu0, alpha, theta_r):
    """Pelvis position [m] and ``dx/dtheta`` [m] under the residual pull (arrays).

    Parameters
    ----------
    theta : array_like
        Dimensionless time since lift-off ``omega0 t``.
    x0, nu0 : array_like
        Pelvis position [m] and ``v0/omega0`` [m] at lift-off.
    alpha : array_like
        Pull as a length, ``F / (M omega0^2)`` [m].
    theta_r : array_like
        Residual pull duration after lift-off, ``omega0 D_r`` (0: no pull).
    """
    return broadcast_call(_pelvis_loop, 2, (theta, x0, nu0, alpha, theta_r))


def effective_capture_point(x0, nu0, alpha, theta_r):
    """Effective capture point at lift-off ``xi0 + alpha (1 - e^{-Theta_r})`` [m] (arrays).

    The landing point that captures the body at touchdown ``Theta`` is this value times
    ``e^Theta`` (see the module notes); it is also the stance-foot CoP that would capture the
    body without a step.
    """
    zero = 0.0
    return forced_capture_landing(zero, x0, nu0, alpha, theta_r)


def forced_capture_landing(theta, x0, nu0, alpha, theta_r):
    """Landing point [m] that captures the body at touchdown ``theta`` (force over), arrays."""
    return broadcast_call(_landing_loop, 1, (theta, x0, nu0, alpha, theta_r))[0]
