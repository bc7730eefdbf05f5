r"""N-step capturability of the LIPM with a finite foot (Koolen et al. 2012).

Model (Koolen, de Boer, Rebula, Goswami & Pratt 2012, Int. J. Robot. Res. 31(9):1094-1113,
"Capturability-based analysis and control of legged locomotion, Part 1"): a linear
inverted pendulum whose centre of pressure (CoP) can be placed anywhere within a distance
``r`` of the stance ankle; a step takes at least ``dt_s`` (minimum step time) and lands
within ``l_max`` of the stance ankle; the CoP jumps to the new foot at touchdown.

Convention: the ICP is measured **at lift-off** (the start of the swing, t = 0) **relative
to the stance ankle**; ``d_N`` is the largest such |ICP| from which the pendulum can be
brought to rest with N steps or fewer (the N-step capture region is the interval
``|xi(0)| <= d_N``). Each later swing starts at the previous touchdown, from the new ankle.

Derivation (sagittal plane). With the CoP at ``p`` the ICP obeys
:math:`\dot\xi = \omega_0 (\xi - p)`, so :math:`\xi(t) - p = (\xi(0) - p) e^{\omega_0 t}`.

* N = 0: the pendulum can be stopped without stepping iff the CoP can be put on the ICP,
  i.e. ``d_0 = r``.
* N >= 1, ``xi(0) > r`` without loss of generality (else N = 0 suffices). During the swing
  :math:`\xi(t) = \xi(0) e^{\omega_0 t} - p (e^{\omega_0 t} - 1)`, which decreases with
  ``p``, so the CoP at the foot edge ``p = r`` is best; and :math:`\xi - r` only grows, so
  stepping as early as allowed (``t = dt_s``) is best. Hence the smallest reachable ICP at
  touchdown is :math:`\xi(\Delta t_s) = r + (\xi(0) - r) e^{\omega_0 \Delta t_s}`. A landing
  point ``u`` with ``|u| <= l_max`` leaves the ICP at ``xi(dt_s) - u`` from the new ankle,
  which must be (N-1)-step capturable, ``|xi(dt_s) - u| <= d_{N-1}``; such a ``u`` exists iff
  :math:`\xi(\Delta t_s) \le l_{max} + d_{N-1}`. Solving for ``xi(0)`` gives Koolen et al.'s
  recursion

  .. math:: d_N = (l_{max} - r + d_{N-1})\, e^{-\omega_0 \Delta t_s} + r.

With :math:`E = e^{-\omega_0 \Delta t_s}` the closed form is
:math:`d_N = r + l_{max} E (1 - E^N) / (1 - E)`, increasing in N, with the fixed point

.. math:: d_\infty = r + l_{max} \frac{E}{1 - E}.

A lift-off state needs the smallest N with :math:`|\xi(0)| \le d_N`; it is not capturable
in any finite number of steps when :math:`|\xi(0)| \ge d_\infty` (d_N < d_inf for all N).

3D (Koolen et al.'s 3D-LIPM analysis with a circular CoP reach and a reachable disc of
radius ``l_max``): the problem is symmetric under rotations about the stance ankle, the best
strategy moves along the line from the ankle through the ICP, and the radii are the same;
``|xi(0)|`` is then the distance ``hypot(xi_x, xi_y)`` of the ICP from the ankle, and the
first step lands on that line. Two differences from ``lipsl.predict`` are noted in the
result: Koolen's ``l_max`` bounds the distance of the step (lipsl's ``max_step_length``
bounds its forward component), and the analysis lets a leg cross the other (no step-width
rule). A rectangular foot in 3D is replaced by the disc inscribed in it about the ankle
(its smallest reach), which under-states what the foot can capture.
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass

from ..model.body import STANDARD_GRAVITY, Body, LiftoffState
from ..model.validation import InputError, check_nonnegative, check_positive, check_scalar
from .capture_point import BaselineStep, check_max_step_length, check_step_time
from .frontal import lateral_capture_point

__all__ = ["CaptureRegions", "NStepCapture", "capture_region_radii", "steps_to_capture"]

_REL_TOL = 1e-12


@dataclass(frozen=True)
class CaptureRegions:
    """Radii of the N-step capture regions (Koolen et al. 2012).

    Parameters
    ----------
    d : tuple of float
        Radii d_0 .. d_N [m] of the ICP at lift-off relative to the stance ankle.
    d_inf : float
        Limit of d_N as N -> infinity [m] (the viable-capture boundary).
    omega : float
        LIPM frequency omega0 = sqrt(g / z0) [1/s].
    pelvis_height, min_step_time, max_step_length, cop_reach, gravity : float
        The inputs: z0 [m], dt_s [s], l_max [m], r [m], g [m/s^2].
    """

    d: tuple[float, ...]
    d_inf: float
    omega: float
    pelvis_height: float
    min_step_time: float
    max_step_length: float
    cop_reach: float
    gravity: float

    @property
    def steps(self) -> int:
        """Largest N whose radius is listed."""
        return len(self.d) - 1


def capture_region_radii(
    pelvis_height: float,
    min_step_time: float,
    max_step_length: float,
    cop_reach: float,
    steps: int,
    gravity: float = STANDARD_GRAVITY,
) -> CaptureRegions:
    """Radii d_0 .. d_N of the N-step capture regions and their limit d_inf.

    Parameters
    ----------
    pelvis_height : float
        Constant pelvis (CoM) height z0 [m].
    min_step_time : float
        Minimum step time dt_s [s].
    max_step_length : float
        Maximum step length l_max [m].
    cop_reach : float
        CoP reach r of the foot around the ankle [m]; 0 for a point foot.
    steps : int
        Largest N (>= 0).
    gravity : float, optional
        Gravitational acceleration g [m/s^2].

    Returns
    -------
    CaptureRegions
        ``d[0] = r`` and ``d[N] = (l_max - r + d[N-1]) exp(-omega0 dt_s) + r`` (module notes,
        Koolen et al. 2012); ``d_inf = r + l_max E / (1 - E)``, ``E = exp(-omega0 dt_s)``.
    """
    z0 = check_scalar("pelvis_height", pelvis_height, check_positive)
    dt = check_scalar("min_step_time", min_step_time, check_positive)
    l_max = check_scalar("max_step_length", max_step_length, check_positive)
    r = check_scalar("cop_reach", cop_reach, check_nonnegative)
    g = check_scalar("gravity", gravity, check_positive)
    if isinstance(steps, bool):
        raise InputError(f"steps must be a non-negative integer (got {steps!r})")
    try:
        n = operator.index(steps)
    except TypeError:
        raise InputError(f"steps must be a non-negative integer (got {steps!r})") from None
    if n < 0:
        raise InputError(f"steps must be a non-negative integer (got {n})")
    omega = math.sqrt(g / z0)
    decay = math.exp(-omega * dt)
    d = [r]
    for _ in range(n):
        d.append((l_max - r + d[-1]) * decay + r)
    d_inf = r + l_max * decay / (1.0 - decay)
    return CaptureRegions(tuple(d), d_inf, omega, z0, dt, l_max, r, g)


def _radius(n: int, r: float, l_max: float, decay: float) -> float:
    """Closed form d_n = r + l_max E (1 - E^n) / (1 - E) [m]."""
    return r + l_max * decay * (1.0 - decay**n) / (1.0 - decay)


def required_steps(
    icp: float, omega: float, min_step_time: float, max_step_length: float | None, cop_reach: float
) -> int | None:
    """Smallest N with |icp| <= d_N, or None when |icp| >= d_inf (not capturable).

    Parameters
    ----------
    icp : float
        ICP at lift-off relative to the stance ankle [m].
    omega : float
        LIPM frequency omega0 [1/s].
    min_step_time, max_step_length, cop_reach : float
        dt_s [s], l_max [m] (None = unlimited) and r [m].

    Returns
    -------
    int or None
    """
    a = abs(icp)
    tol = _REL_TOL * max(1.0, a)
    if a <= cop_reach + tol:
        return 0
    if max_step_length is None:
        return 1
    decay = math.exp(-omega * min_step_time)
    d_inf = cop_reach + max_step_length * decay / (1.0 - decay)
    if a >= d_inf - tol:
        return None
    # d_N >= a  <=>  E^N <= 1 - (a - r)(1 - E) / (l_max E)
    ratio = 1.0 - (a - cop_reach) * (1.0 - decay) / (max_step_length * decay)
    n = max(1, math.ceil(math.log(ratio) / math.log(decay) - 1e-9))
    while _radius(n, cop_reach, max_step_length, decay) < a - tol:
        n += 1
    while n > 1 and _radius(n - 1, cop_reach, max_step_length, decay) >= a - tol:
        n -= 1
    return n


@dataclass(frozen=True, kw_only=True)
class NStepCapture(BaselineStep):
    """Result of :func:`steps_to_capture`: a :class:`BaselineStep` plus capturability.

    Parameters
    ----------
    icp_at_liftoff : float
        ICP xi(0) = x0 + v0/omega0 relative to the stance ankle [m].
    steps_needed : int or None
        Smallest N with |xi(0)| <= d_N; None when not capturable.
    capturable : bool
        Whether |xi(0)| < d_inf.
    cop_reach : float
        CoP reach r used [m].
    max_step_length : float or None
        l_max used [m] (None = unlimited).
    d_inf : float or None
        Limit radius [m] (None when l_max is unlimited).
    icp_at_liftoff_y : float
        Lateral ICP at lift-off [m] (0 in the sagittal plane).
    icp_distance : float
        ``|xi(0)|`` = hypot of both components [m], compared with the radii.
    """

    icp_at_liftoff: float
    steps_needed: int | None
    capturable: bool
    cop_reach: float
    max_step_length: float | None
    d_inf: float | None
    icp_at_liftoff_y: float = 0.0
    icp_distance: float = 0.0


def _reach(
    cop_reach: float,
    cop_front: float | None,
    cop_back: float | None,
    xi0: float,
    lateral: bool = False,
    cop_sides: tuple[float, ...] = (),
):
    """CoP reach r [m] towards the fall: ``cop_front`` for xi0 >= 0, ``cop_back`` behind.

    With a lateral ICP the rectangle is replaced by its inscribed disc about the ankle, the
    smallest of its reaches (``cop_sides`` holds the medial and lateral reach when known).
    """
    if cop_front is None and cop_back is None:
        return check_scalar("cop_reach", cop_reach, check_nonnegative)
    if cop_reach:
        raise InputError("give cop_reach or cop_front/cop_back, not both")
    front = check_scalar("cop_front", 0.0 if cop_front is None else cop_front, check_nonnegative)
    back = check_scalar("cop_back", 0.0 if cop_back is None else cop_back, check_nonnegative)
    if lateral:
        return min(front, back, *cop_sides)
    return front if xi0 >= 0 else back


def _notes(n, dist, gap, dt, l_max, r, d_inf, lateral) -> str:
    reach = "unlimited" if l_max is None else f"{l_max:.3f} m"
    head = (
        f"Koolen et al. 2012 N-step capturability (ICP at lift-off vs stance ankle, "
        f"dt_s = {dt:.3f} s, l_max = {reach}, r = {r:.3f} m): "
    )
    if n is None:
        text = head + (
            f"not capturable: |xi(0)| = {dist:.3f} m >= d_inf = {d_inf:.3f} m; "
            "first step shown at the maximum step length towards the ICP"
        )
    else:
        text = head + (
            f"{n} step(s) needed; first step on the ICP at touchdown or as far towards it as "
            f"allowed (ICP left {gap:.3f} m from the new foot)"
        )
    if lateral:
        text += (
            "; 3D: |xi(0)| is the ICP's distance from the ankle (radii are direction-free), "
            "l_max bounds the step's distance and legs may cross (no step-width rule)"
        )
    return text


def steps_to_capture(
    body: Body,
    liftoff: LiftoffState,
    min_step_time: float,
    max_step_length: float | None = None,
    cop_reach: float = 0.0,
    *,
    cop_front: float | None = None,
    cop_back: float | None = None,
    cop_sides: tuple[float, ...] = (),
) -> NStepCapture:
    """Number of steps a lift-off state needs, and the first step, per Koolen et al. 2012.

    Parameters
    ----------
    body : lipsl.model.Body
        Body parameters (omega0 = sqrt(g / z0)).
    liftoff : lipsl.model.LiftoffState
        Pelvis position x0 [m] and velocity v0 [m/s] at lift-off.
    min_step_time : float
        Minimum step time dt_s [s]; the first step touches down at dt_s.
    max_step_length : float or None, optional
        l_max [m]; None = unlimited (every state is then 1-step capturable).
    cop_reach : float, optional
        CoP reach r of the feet [m], the same ahead of and behind the ankle; default 0
        (point feet as in LIPSL).
    cop_front, cop_back : float or None, optional
        CoP reach ahead of and behind the ankle [m] (as in :func:`lipsl.predict`) instead of
        ``cop_reach``: a forward fall (xi0 > 0) uses ``cop_front``, a backward one
        ``cop_back`` (the recursion of the module notes runs on one side only); with a
        lateral ICP the smallest reach (the disc inscribed in the foot, module notes).
    cop_sides : tuple of float, optional
        The medial and lateral CoP reach [m] of a rectangular foot, for the 3D case.

    Returns
    -------
    NStepCapture
        ``steps_needed`` (0: the ankle strategy suffices, no step), ``capturable`` and the
        first step of the worst-case strategy of the derivation: CoP at the foot edge during
        the swing, so the ICP at touchdown is ``sign(xi0) (r + (|xi0| - r) exp(omega0 dt_s))``,
        and the foot lands on that ICP or, if it is out of reach, at ``+-l_max`` towards it.
        ``step_duration`` is None (dt_s is an input).
    """
    dt = check_step_time(min_step_time, "min_step_time")
    l_max = check_max_step_length(max_step_length)
    w = body.omega
    xi0 = liftoff.capture_point(w)
    xi0_y = lateral_capture_point(liftoff, w)
    dist = math.hypot(xi0, xi0_y)
    r = _reach(cop_reach, cop_front, cop_back, xi0, xi0_y != 0.0, cop_sides)
    n = required_steps(dist, w, dt, l_max, r)
    d_inf = None if l_max is None else r + l_max * math.exp(-w * dt) / (1.0 - math.exp(-w * dt))
    common = dict(
        model="n_step_capturability",
        step_duration=None,
        step_time=dt,
        icp_at_liftoff=xi0,
        icp_at_liftoff_y=xi0_y,
        icp_distance=dist,
        steps_needed=n,
        capturable=n is not None,
        cop_reach=r,
        max_step_length=l_max,
        d_inf=d_inf,
    )
    if n == 0:
        return NStepCapture(
            step_position=None,
            capture_point_at_touchdown=xi0,
            capture_point_at_touchdown_y=xi0_y,
            step_needed=False,
            feasible=True,
            notes=f"no step needed: |xi(0)| = {dist:.3f} m is within the CoP reach r = "
            f"{r:.3f} m (0-step capturable, Koolen et al. 2012)",
            step_position_y=None,
            **common,
        )
    return _first_step(n, (xi0, xi0_y), w, dt, l_max, r, common)


def _first_step(n, xi0, w, dt, l_max, r, common) -> NStepCapture:
    """The first step of the strategy: along the line from the ankle through the ICP."""
    dist = common["icp_distance"]
    ux, uy = xi0[0] / dist, xi0[1] / dist
    dist_t = r + (dist - r) * math.exp(w * dt)  # the ICP's distance at touchdown
    reach = dist_t if l_max is None else min(l_max, dist_t)
    return NStepCapture(
        step_position=ux * reach,
        capture_point_at_touchdown=ux * dist_t,
        step_needed=True,
        feasible=n is not None,
        notes=_notes(n, dist, dist_t - reach, dt, l_max, r, common["d_inf"], xi0[1] != 0.0),
        step_position_y=uy * reach,
        capture_point_at_touchdown_y=uy * dist_t,
        **common,
    )
