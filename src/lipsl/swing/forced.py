r"""The swing while a waist pull still acts on the pelvis (model: :mod:`~lipsl.model.perturbation`).

With the pull acting ``Theta_r = omega0 D_r`` more after lift-off, the forced pelvis drives
the swing foot (seed Eq. 3, linear), adding to the torque-free swing-foot response of
:mod:`lipsl.swing.kernels` the zero-state response to the pull (:func:`pull_response_hat`)

.. math:: y_\delta = \tfrac{\alpha}{2}\,[g(\theta) - H(\theta-\Theta_r)\, g(\theta-\Theta_r)],
          \qquad g(x) = \cosh x + \cos x - 2 ,

a closed-form particular solution (``y'' + y = alpha (cosh theta - 1)`` while the pull acts).

* Family ``optimal``: the minimum-effort control depends on the free response only through
  its endpoint ``(y, y')(Theta)``, so the forced problem is the unforced closed form with
  that endpoint (:func:`forced_swing_cost_hat`, the Schur form of
  :func:`~lipsl.swing.kernels.multipliers`).
* Polynomial families (path fixed by the boundary conditions): on each piece of the pelvis
  (before and after ``Theta_r``) the pelvis is a torque-free LIPM (while the pull acts,
  ``(x0 + alpha) cosh + nu0 sinh - alpha``; after it, the free LIPM from the forced state at
  ``Theta_r``), so the cost and the peak are the closed forms of
  :mod:`lipsl.swing.polynomial` on each piece, with the path re-expanded about the piece's
  start (:func:`_piece_path`).

Scalar compiled kernels (``*_hat``) and their array wrappers; dimensionless as in
:mod:`lipsl.swing.kernels` (``J = (m z0)^2 omega0^3 Jhat``, ``tau = m z0 omega0^2 u``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.body import Body, LiftoffState
from ..model.compiled import broadcast_call, njit
from ..model.perturbation import (
    forced_capture_landing,
    forced_pelvis,
    forced_pelvis_hat,
)
from ..model.validation import InputError, check_finite, check_nonnegative, check_positive
from . import kernels as K
from . import polynomial as P
from .cost import FAMILIES, PEAK_SAMPLES, TOUCHDOWN, swing_cost_hat, swing_peak_hat
from .pull_response import pull_response_hat

__all__ = [
    "ForcedSwing",
    "control_history",
    "forced_free_response",
    "forced_peak_control",
    "forced_swing_cost",
    "forced_swing_cost_hat",
    "forced_swing_peak_hat",
    "solve_pulled_swing",
]


@njit
def forced_free_response(theta, x0, nu0, s0, sig0, alpha, theta_r):
    """Torque-free swing-foot position and ``dy/dtheta`` [m] under the residual pull."""
    y, dy = K.unforced(theta, x0, nu0, s0, sig0)
    yd, dyd = pull_response_hat(theta, alpha, theta_r)
    return y + yd, dy + dyd


@njit
def _piece_path(a, n, start, length, shift):
    """Coefficients of ``y(start + length * sigma) + shift`` in powers of ``sigma`` (6-tuple)."""
    out = np.zeros(6)
    for j in range(n):
        # binomial expansion of a_j (start + length sigma)^j
        c = 1.0
        for k in range(j + 1):
            out[k] += a[j] * c * start ** (j - k) * length**k
            c = c * (j - k) / (k + 1)
    out[0] += shift
    return (out[0], out[1], out[2], out[3], out[4], out[5])


@njit
def _pieces(theta, x0, nu0, alpha, theta_r):
    """The two pelvis pieces: ``(theta_1, x_1, nu_1, shift)`` and ``(theta_2, x_2, nu_2)``."""
    t1 = min(theta_r, theta)
    xb, nub = forced_pelvis_hat(t1, x0, nu0, alpha, theta_r)
    return t1, x0 + alpha, nu0, alpha, theta - t1, xb, nub


@njit
def forced_swing_cost_hat(theta, x0, nu0, s0, sig0, x_land, alpha, theta_r, family, free):
    """Dimensionless swing cost ``Jhat`` [m^2] with the pull acting ``theta_r`` more (scalar).

    Same arguments as :func:`lipsl.swing.cost.swing_cost_hat` plus ``alpha = F/(M omega0^2)``
    [m] and ``theta_r = omega0 D_r``; with no residual pull it is that function.
    """
    if alpha == 0.0 or theta_r <= 0.0:
        return swing_cost_hat(theta, x0, nu0, s0, sig0, x_land, family, free)
    if family == P.OPTIMAL:
        y, dy = forced_free_response(theta, x0, nu0, s0, sig0, alpha, theta_r)
        return K.multipliers(theta, x_land - y, -dy, free)[2]
    n = P.polynomial_order(family, free)
    a = P.polynomial_coefficients(theta, s0, sig0, x_land, 0.0, family, free)
    t1, x1, nu1, shift, t2, x2, nu2 = _pieces(theta, x0, nu0, alpha, theta_r)
    total = 0.0
    if t1 > 0.0:
        total += P.polynomial_cost(t1, x1, nu1, _piece_path(a, n, 0.0, t1 / theta, shift), n)
    if t2 > 0.0:
        path = _piece_path(a, n, t1 / theta, t2 / theta, 0.0)
        total += P.polynomial_cost(t2, x2, nu2, path, n)
    return total


@njit
def forced_swing_peak_hat(theta, x0, nu0, s0, sig0, x_land, alpha, theta_r, family, free):
    """Peak ``|u|`` [m] of the forced swing (exact for ``optimal``, sampled + Newton else)."""
    if alpha == 0.0 or theta_r <= 0.0:
        return swing_peak_hat(theta, x0, nu0, s0, sig0, x_land, family, free)
    if family == P.OPTIMAL:
        y, dy = forced_free_response(theta, x0, nu0, s0, sig0, alpha, theta_r)
        lam1, lam2, _ = K.multipliers(theta, x_land - y, -dy, free)
        return K.sinusoid_peak(lam1, lam2, theta)
    n = P.polynomial_order(family, free)
    a = P.polynomial_coefficients(theta, s0, sig0, x_land, 0.0, family, free)
    t1, x1, nu1, shift, t2, x2, nu2 = _pieces(theta, x0, nu0, alpha, theta_r)
    peak = 0.0
    if t1 > 0.0:
        q = P.polynomial_u_coefficients(t1, _piece_path(a, n, 0.0, t1 / theta, shift), n)
        peak = P.polynomial_peak(t1, x1, nu1, q, n, PEAK_SAMPLES)
    if t2 > 0.0:
        q = P.polynomial_u_coefficients(t2, _piece_path(a, n, t1 / theta, t2 / theta, 0.0), n)
        peak = max(peak, P.polynomial_peak(t2, x2, nu2, q, n, PEAK_SAMPLES))
    return peak


@njit
def _cost_loop(th, x0, nu0, s0, sig0, xl, al, tr, family, free, out):
    for i in range(th.size):
        out[i] = forced_swing_cost_hat(
            th[i], x0[i], nu0[i], s0[i], sig0[i], xl[i], al[i], tr[i], family, free
        )


@njit
def _peak_loop(th, x0, nu0, s0, sig0, xl, al, tr, family, free, out):
    for i in range(th.size):
        out[i] = forced_swing_peak_hat(
            th[i], x0[i], nu0[i], s0[i], sig0[i], xl[i], al[i], tr[i], family, free
        )


def forced_swing_cost(
    theta, x0, nu0, s0, sig0, x_land, alpha, theta_r, *, family="optimal", touchdown="zero"
):
    """Dimensionless swing cost ``Jhat`` [m^2] with the pull acting for ``theta_r`` more.

    Same arguments as :func:`lipsl.swing.swing_cost` plus ``alpha = F/(M omega0^2)`` [m] and
    ``theta_r = omega0 D_r``, broadcast; the dimensional cost is ``(m z0)^2 omega0^3 Jhat``.
    """
    extra = (P.FAMILY_CODES[family], touchdown == "free")
    args = (theta, x0, nu0, s0, sig0, x_land, alpha, theta_r)
    return broadcast_call(_cost_loop, 1, args, extra)[0]


def forced_peak_control(
    theta, x0, nu0, s0, sig0, x_land, alpha, theta_r, *, family="optimal", touchdown="zero"
):
    """Peak ``|u|`` [m] of the forced swing (``tau = m z0 omega0^2 u``), broadcast.

    ``optimal``: exact (the minimum-effort sinusoid); polynomial families: the peak search of
    :func:`lipsl.swing.polynomial.polynomial_peak` on each pelvis piece.
    """
    extra = (P.FAMILY_CODES[family], touchdown == "free")
    args = (theta, x0, nu0, s0, sig0, x_land, alpha, theta_r)
    return broadcast_call(_peak_loop, 1, args, extra)[0]


@njit
def _control_loop(th, big, x0, nu0, s0, sig0, xl, al, tr, family, free, out):
    # u(theta) of one swing at the times th (optimal: the sinusoid; else q(s) - x_p)
    if family == P.OPTIMAL:
        y, dy = forced_free_response(big, x0, nu0, s0, sig0, al, tr)
        lam1, lam2, _ = K.multipliers(big, xl - y, -dy, free)
        for i in range(th.size):
            out[i] = lam1 * math.sin(big - th[i]) + lam2 * math.cos(big - th[i])
        return
    n = P.polynomial_order(family, free)
    a = P.polynomial_coefficients(big, s0, sig0, xl, 0.0, family, free)
    q = P.polynomial_u_coefficients(big, a, n)
    for i in range(th.size):
        u = P.polynomial_control(big, 0.0, 0.0, q, n, th[i] / big)[0]
        out[i] = u - forced_pelvis_hat(th[i], x0, nu0, al, tr)[0]


def control_history(th, big, x0, nu0, s0, sig0, x_land, alpha, theta_r, family, free):
    """Swing control ``u(theta)`` [m] of one swing (no torque bound) at the times ``th``.

    Dimensionless (``tau = m z0 omega0^2 u``): ``th`` any shape of ``omega0 t`` in
    ``[0, big]``, ``big = omega0 T``, the lift-off state ``x0, nu0, s0, sig0`` [m] and the
    landing ``x_land`` [m] as in :func:`forced_swing_cost_hat`; ``alpha = 0`` or
    ``theta_r = 0`` is the swing without a pull. ``family``: integer code of
    :mod:`lipsl.swing.polynomial`; ``free``: free touchdown velocity.
    """
    th = np.asarray(th, dtype=float)
    flat = np.ascontiguousarray(th).reshape(-1)
    u = np.empty(flat.size)
    args = (big, x0, nu0, s0, sig0, x_land, alpha, theta_r)
    _control_loop(flat, *(float(v) for v in args), int(family), bool(free), u)
    return u.reshape(th.shape)


@dataclass(frozen=True)
class ForcedSwing:
    """One swing with the pull still acting on the pelvis (all quantities SI).

    Attributes
    ----------
    body : Body
        Body parameters.
    liftoff : LiftoffState
        State at lift-off.
    duration : float
        Step duration T [s].
    landing : float
        Landing point [m from the stance foot].
    pull_force : float
        Pull force F [N].
    pull_residual : float
        Time the pull acts after lift-off D_r [s].
    trajectory_family, touchdown_velocity : str
        Swing family and touchdown condition.
    cost : float
        J = int tau^2 dt [N^2 m^2 s].
    peak_torque : float
        max |tau| [N m].
    """

    body: Body
    liftoff: LiftoffState
    duration: float
    landing: float
    pull_force: float
    pull_residual: float
    trajectory_family: str
    touchdown_velocity: str
    cost: float
    peak_torque: float

    def _dimless(self):
        w = self.body.omega
        lo = self.liftoff
        alpha = self.pull_force / (self.body.body_mass * w * w)
        return (
            w * self.duration,
            lo.pelvis_position,
            lo.pelvis_velocity / w,
            lo.swing_position,
            lo.swing_velocity / w,
            alpha,
            w * self.pull_residual,
        )

    def pelvis(self, t) -> tuple[np.ndarray, np.ndarray]:
        """Pelvis position [m] and velocity [m/s] of the forced LIPM at times ``t`` [s]."""
        _, x0, nu0, _, _, alpha, tr = self._dimless()
        w = self.body.omega
        x, dx = forced_pelvis(w * np.asarray(t, float), x0, nu0, alpha, tr)
        return x, w * dx

    def torque(self, t) -> np.ndarray:
        """Swing torque tau(t) [N m] at times ``t`` [s] in ``[0, duration]``."""
        big, x0, nu0, s0, sig0, alpha, tr = self._dimless()
        w = self.body.omega
        th = w * np.clip(np.asarray(t, float), 0.0, self.duration)
        code = P.FAMILY_CODES[self.trajectory_family]
        free = self.touchdown_velocity == "free"
        u = control_history(th, big, x0, nu0, s0, sig0, self.landing, alpha, tr, code, free)
        return self.body.torque_scale * w * w * u


def solve_pulled_swing(
    body: Body,
    liftoff: LiftoffState,
    duration: float,
    landing: float | None = None,
    *,
    pull_force: float,
    pull_residual: float,
    trajectory: str = "optimal",
    touchdown_velocity: str = "zero",
) -> ForcedSwing:
    """Solve one swing while the pull acts on the pelvis for ``pull_residual`` seconds.

    Parameters
    ----------
    body : Body
        Body parameters.
    liftoff : LiftoffState
        Pelvis and swing-foot state at lift-off.
    duration : float
        Step duration T [s].
    landing : float, optional
        Landing point [m]; default the capture landing (module notes: the body comes to rest
        over it once the force is over).
    pull_force : float
        Pull force F [N].
    pull_residual : float
        Time the pull still acts after lift-off [s] (>= 0).
    trajectory : {"optimal", "cubic", "quintic"}
        Trajectory family.
    touchdown_velocity : {"zero", "free"}
        Swing-foot velocity condition at touchdown.

    Returns
    -------
    ForcedSwing
    """
    if trajectory not in FAMILIES or touchdown_velocity not in TOUCHDOWN:
        raise InputError(
            f"trajectory must be one of {FAMILIES} and touchdown_velocity one of {TOUCHDOWN}"
        )
    duration = float(check_positive("duration", duration))
    pull_force = float(check_finite("pull_force", pull_force))
    pull_residual = float(check_nonnegative("pull_residual", pull_residual))
    w = body.omega
    alpha = pull_force / (body.body_mass * w * w)
    tr = w * pull_residual
    x0, nu0 = liftoff.pelvis_position, liftoff.pelvis_velocity / w
    args = (w * duration, x0, nu0, liftoff.swing_position, liftoff.swing_velocity / w)
    if landing is None:
        landing = float(forced_capture_landing(args[0], x0, nu0, alpha, tr))
    landing = float(check_finite("landing", landing))
    code = P.FAMILY_CODES[trajectory]
    free = touchdown_velocity == "free"
    jhat = forced_swing_cost_hat(*args, landing, alpha, tr, code, free)
    peak = forced_swing_peak_hat(*args, landing, alpha, tr, code, free)
    scale = body.torque_scale
    return ForcedSwing(
        body=body,
        liftoff=liftoff,
        duration=duration,
        landing=landing,
        pull_force=pull_force,
        pull_residual=pull_residual,
        trajectory_family=trajectory,
        touchdown_velocity=touchdown_velocity,
        cost=jhat * scale * scale * w**3,
        peak_torque=peak * scale * w * w if math.isfinite(peak) else math.nan,
    )
