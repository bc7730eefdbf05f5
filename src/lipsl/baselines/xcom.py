r"""Extrapolated centre of mass stepping (Hof et al. 2005; Hof 2008; Hof et al. 2010).

Hof et al. (2005, J. Biomech. 38:1-8, "The condition for dynamic stability") define the
extrapolated centre of mass

.. math:: \mathrm{XcoM} = x + v / \omega_0, \qquad \omega_0 = \sqrt{g / l},

and the condition for dynamic stability: the XcoM must stay within the base of support.
Hof (2008, Hum. Mov. Sci. 27:112-125) and Hof et al. (2010, J. Exp. Biol. 213:2655)
describe the stepping strategy: at foot contact the centre of pressure is placed a constant
distance ``b`` from the XcoM. In the LIPSL model (pendulum length ``l = z0``) the XcoM equals
the instantaneous capture point, so this baseline lands at

.. math:: x_{land} = \mathrm{XcoM}(T) + b \,\mathrm{sign}(\mathrm{XcoM}(T)),

with ``b > 0`` *beyond* the XcoM in the direction of the fall (the body is then brought to
rest and starts to return) and ``b < 0`` short of it (motion continues, as in walking).

In the frontal plane Hof's rule is the rule of lateral foot placement in walking: the foot
(its centre of pressure) lands a margin ``b_y`` *outward* of the XcoM, on the swing foot's own
side, ``y_land = XcoM_y(T) - b_y`` for a right swing foot and ``+ b_y`` for a left one.

Default offsets: the papers report no sagittal margin for stepping from standing, so lipsl
uses ``b = 0`` by default, which makes the sagittal landing point coincide with capture-point
stepping; set ``b`` to test a margin. Laterally Hof et al. (2007, Gait & Posture 25:250-258,
"Control of lateral balance in walking") report that at foot contact the CoP lies on average
1.6 cm (sd 0.7 cm) outward of the XcoM in normal subjects (2.7 cm in above-knee amputees);
lipsl's default ``b_y`` is that 0.016 m (:data:`DEFAULT_XCOM_OFFSET_Y`, docs/references.md).
"""

from __future__ import annotations

import math

from ..model.body import Body, LiftoffState
from ..model.lipm import pelvis_state
from ..model.validation import check_finite, check_scalar
from .capture_point import (
    BaselineStep,
    check_legs,
    check_max_step_length,
    check_step_time,
    is_on_stance_foot,
    limit_notes,
    no_step_needed,
)
from .frontal import LateralLegs

__all__ = ["DEFAULT_XCOM_OFFSET", "DEFAULT_XCOM_OFFSET_Y", "xcom_step"]

#: Default margin b beyond the XcoM [m]; 0 (no sagittal value is reported, see module notes).
DEFAULT_XCOM_OFFSET = 0.0
#: Default lateral margin b_y outward of the XcoM [m]: 1.6 cm, the mean of normal subjects in
#: walking (Hof et al. 2007, Gait & Posture 25:250-258).
DEFAULT_XCOM_OFFSET_Y = 0.016


def _scalar_offset(name: str, value: float) -> float:
    return check_scalar(name, value, check_finite)


def xcom_step(
    body: Body,
    liftoff: LiftoffState,
    step_time: float,
    offset: float = DEFAULT_XCOM_OFFSET,
    *,
    max_step_length: float | None = None,
    offset_y: float = DEFAULT_XCOM_OFFSET_Y,
    legs: LateralLegs | None = None,
) -> BaselineStep:
    """Land a constant offset beyond the extrapolated centre of mass at touchdown.

    Parameters
    ----------
    body : lipsl.model.Body
        Body parameters; omega0 = sqrt(g / z0) [1/s] (Hof's pendulum length l = z0).
    liftoff : lipsl.model.LiftoffState
        Pelvis position x0 [m] and velocity v0 [m/s] at lift-off (and the lateral state).
    step_time : float
        Touchdown time T at which the XcoM is evaluated [s] (an input, not a prediction).
    offset : float, optional
        Margin b [m] between the XcoM and the landing point, positive beyond the XcoM in the
        direction of the perturbation; default 0 (see module notes).
    max_step_length : float or None, optional
        Maximum |x| of the landing point [m]; beyond it the step is flagged ``feasible=False``.
    offset_y : float, optional
        Lateral margin b_y [m], outward of the XcoM on the swing foot's side; default 0.016
        (Hof et al. 2007, see module notes).
    legs : LateralLegs or None, optional
        Swing side and lateral leg rules (default: a right swing foot, no width limits).

    Returns
    -------
    BaselineStep
        ``step_position = XcoM(T) + b sign(XcoM(T))``, with XcoM(T) = x_p(T) + v_p(T)/omega0
        from the LIPM closed form (seed Eq. 8); ``step_position_y = XcoM_y(T) + side b_y``
        (side -1 for a right swing foot); ``step_duration`` is ``None``.
    """
    t = check_step_time(step_time)
    b = _scalar_offset("xcom_offset", offset)
    b_y = _scalar_offset("xcom_offset_y", offset_y)
    l_max = check_max_step_length(max_step_length)
    legs = check_legs(legs)
    w = body.omega
    x_t, v_t = pelvis_state(t, liftoff.pelvis_position, liftoff.pelvis_velocity, w)
    y_t, vy_t = pelvis_state(t, liftoff.pelvis_position_y, liftoff.pelvis_velocity_y, w)
    xcom_t, xcom_t_y = float(x_t + v_t / w), float(y_t + vy_t / w)
    if is_on_stance_foot(
        liftoff.capture_point(w), liftoff.pelvis_position_y + liftoff.pelvis_velocity_y / w
    ):
        return no_step_needed("xcom", t, "the XcoM at lift-off is on the stance foot")
    landing = xcom_t + math.copysign(b, xcom_t)
    landing_y = xcom_t_y + legs.side * b_y
    notes = (
        f"lands b = {b:.3f} m beyond the extrapolated centre of mass XcoM(T) = x(T) + v(T)/omega0 "
        f"at the assumed step time T = {t:.3f} s (Hof et al. 2005; Hof 2008), and b_y = "
        f"{b_y:.3f} m outward of it on the {legs.swing_side} side (Hof et al. 2007)"
    )
    if b == 0.0:
        notes += (
            "; b = 0 is lipsl's default (no sagittal margin reported), equal to the capture point"
        )
    elif b < 0.0:
        notes += "; b < 0 lands short of the XcoM: the body keeps moving (not captured)"
    broken = limit_notes(landing, landing_y, l_max, legs, t)
    return BaselineStep(
        model="xcom",
        step_position=landing,
        step_duration=None,
        step_time=t,
        capture_point_at_touchdown=xcom_t,
        step_needed=True,
        feasible=not broken,
        notes=notes + broken,
        step_position_y=landing_y,
        capture_point_at_touchdown_y=xcom_t_y,
    )
