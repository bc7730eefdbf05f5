r"""Capture-point stepping (Pratt et al. 2006) and the result type shared by the baselines.

The instantaneous capture point (ICP) of the linear inverted pendulum with the centre of
pressure on the stance foot (origin) is

.. math:: \xi(t) = x_p(t) + \dot x_p(t)/\omega_0 = \xi(0)\, e^{\omega_0 t},
          \qquad \xi(0) = x_0 + v_0/\omega_0,

and a point foot placed on :math:`\xi(T)` at touchdown ``t = T`` brings the pendulum to rest
over the new foot (Pratt, Carff, Drakunov & Goswami 2006, "Capture point: a step toward
humanoid push recovery", IEEE-RAS Humanoids). The step time ``T`` is an *input* of
this baseline, not a prediction.

In 3D (Pratt et al.'s capture point is a point on the ground) the same holds in y with the
same omega0, :math:`\xi_y(T) = \xi_y(0) e^{\omega_0 T}`; the step also meets the lateral
leg rules (:class:`~lipsl.baselines.frontal.LateralLegs`) or is flagged infeasible.

References
----------
Pratt J, Carff J, Drakunov S, Goswami A (2006). Capture point: a step toward humanoid push
recovery. 6th IEEE-RAS Int. Conf. on Humanoid Robots, 200-207.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from typing import Any

from ..model.body import Body, LiftoffState
from ..model.validation import InputError, check_scalar
from ..step.point_foot import NO_STEP_TOLERANCE
from .frontal import LateralLegs, lateral_capture_point

__all__ = [
    "BaselineStep",
    "LateralLegs",
    "NO_STEP_TOLERANCE",
    "capture_point_step",
    "check_legs",
    "check_max_step_length",
    "is_on_stance_foot",
    "limit_notes",
]


@dataclass(frozen=True, kw_only=True)
class BaselineStep:
    """Recovery step predicted by one model, in the same form for every model.

    Parameters
    ----------
    model : str
        Model name (``"capture_point"``, ``"xcom"``, ...).
    step_position : float or None
        Landing point of the swing foot relative to the stance foot [m]; ``None`` when no
        step is needed (the reason is in ``notes``).
    step_duration : float or None
        Step duration predicted by the model [s]; ``None`` for models whose timing is an
        input (``step_time``) rather than a prediction.
    step_time : float
        Touchdown time at which the landing point is evaluated [s].
    capture_point_at_touchdown : float
        Instantaneous capture point xi(T) at ``step_time`` relative to the stance foot [m].
    step_needed : bool
        False when the lift-off state is already captured without a step.
    feasible : bool
        False when the step violates a constraint (e.g. the maximum step length).
    notes : str
        One-paragraph explanation: assumptions, reference, binding constraints.
    step_position_y : float or None
        Lateral landing point [m from the stance foot, +y to the left]; ``None`` when no
        step is needed, 0 without lateral input (or the model's lateral rule, e.g. XcoM's
        margin).
    capture_point_at_touchdown_y : float
        Lateral capture point xi_y(T) at ``step_time`` [m].
    """

    model: str
    step_position: float | None
    step_duration: float | None
    step_time: float
    capture_point_at_touchdown: float
    step_needed: bool
    feasible: bool
    notes: str
    step_position_y: float | None = 0.0
    capture_point_at_touchdown_y: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """Return a JSON-ready dict (nested dataclasses become dicts, tuples lists)."""
        out: dict[str, Any] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if hasattr(value, "__dataclass_fields__"):
                value = asdict(value)
            elif isinstance(value, tuple):
                value = list(value)
            out[f.name] = value
        return out


def check_max_step_length(max_step_length: float | None) -> float | None:
    """Validate an optional maximum step length [m] (``None`` = unlimited)."""
    if max_step_length is None:
        return None
    return check_scalar("max_step_length", max_step_length)


def check_step_time(step_time: float, name: str = "step_time") -> float:
    """Validate a scalar, finite, positive step time [s]."""
    return check_scalar(name, step_time)


def is_on_stance_foot(xi0: float, xi0_y: float = 0.0) -> bool:
    """Whether a capture point [m] counts as on the (point) stance foot, as in ``predict``."""
    return math.hypot(xi0, xi0_y) <= NO_STEP_TOLERANCE


def no_step_needed(model: str, step_time: float, what: str) -> BaselineStep:
    """Result for a lift-off state whose capture point is already on the stance foot."""
    return BaselineStep(
        model=model,
        step_position=None,
        step_duration=None,
        step_time=step_time,
        capture_point_at_touchdown=0.0,
        step_needed=False,
        feasible=True,
        notes=f"no step needed: {what}",
        step_position_y=None,
    )


def check_legs(legs: LateralLegs | None) -> LateralLegs:
    """The lateral leg rules (default: a right swing foot, no width limits)."""
    if legs is None:
        return LateralLegs()
    if not isinstance(legs, LateralLegs):
        raise InputError(f"legs must be a LateralLegs (got {type(legs).__name__})")
    return legs


def limit_notes(x: float, y: float, l_max: float | None, legs: LateralLegs, t: float) -> str:
    """Why a landing point ``(x, y)`` [m] breaks a limit at step time ``t`` ("" if it does not)."""
    notes = ""
    if l_max is not None and abs(x) > l_max:
        notes += (
            f"; |x| = {abs(x):.3f} m exceeds max_step_length = {l_max:.3f} m: "
            "not capturable in one step at this T"
        )
    broken = legs.violation(y)
    if broken:
        notes += f"; {broken}: not feasible in one step at T = {t:.3f} s"
    return notes


def capture_point_step(
    body: Body,
    liftoff: LiftoffState,
    step_time: float,
    *,
    max_step_length: float | None = None,
    legs: LateralLegs | None = None,
) -> BaselineStep:
    """Land on the instantaneous capture point at a given step time (Pratt et al. 2006).

    Parameters
    ----------
    body : lipsl.model.Body
        Body parameters (only ``pelvis_height`` and ``gravity`` matter: omega0 = sqrt(g/z0)).
    liftoff : lipsl.model.LiftoffState
        Pelvis position x0 [m] and velocity v0 [m/s] at lift-off, origin at the stance foot
        (and the lateral state, ``pelvis_position_y`` ...).
    step_time : float
        Assumed step duration T [s] (touchdown time); in ``lipsl compare`` the minimum
        duration unless ``--step-time`` is given.
    max_step_length : float or None, optional
        Maximum |x| of the landing point [m]; a capture point beyond it is reported with
        ``feasible=False`` (not captured in one step at this T).
    legs : LateralLegs or None, optional
        Lateral leg rules (swing side, step widths); a lateral capture point that breaks
        them is reported with ``feasible=False``.

    Returns
    -------
    BaselineStep
        ``step_position = xi(T) = (x0 + v0/omega0) exp(omega0 T)`` and likewise
        ``step_position_y``; ``step_duration`` is ``None`` because the timing is assumed,
        not predicted.
    """
    t = check_step_time(step_time)
    l_max = check_max_step_length(max_step_length)
    legs = check_legs(legs)
    xi0 = liftoff.capture_point(body.omega)
    xi0_y = lateral_capture_point(liftoff, body.omega)
    if is_on_stance_foot(xi0, xi0_y):
        return no_step_needed(
            "capture_point", t, "the capture point at lift-off is on the stance foot"
        )
    growth = math.exp(body.omega * t)
    xi_t, xi_t_y = xi0 * growth, xi0_y * growth
    notes = (
        f"lands on the instantaneous capture point xi(T) = xi(0) exp(omega0 T) at the assumed "
        f"step time T = {t:.3f} s (Pratt et al. 2006); timing is an input, not a prediction"
    )
    broken = limit_notes(xi_t, xi_t_y, l_max, legs, t)
    return BaselineStep(
        model="capture_point",
        step_position=xi_t,
        step_duration=None,
        step_time=t,
        capture_point_at_touchdown=xi_t,
        step_needed=True,
        feasible=not broken,
        notes=notes + broken,
        step_position_y=xi_t_y,
        capture_point_at_touchdown_y=xi_t_y,
    )
