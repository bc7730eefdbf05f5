"""``lipsl.predict``: the optimal recovery step for one case or a whole batch.

The array-friendly front end of :mod:`lipsl.step` and :mod:`lipsl.recovery`: the keywords
become validated option groups (:mod:`lipsl.model.options`); one point-foot case runs the
compiled core directly (:func:`lipsl.step.point_foot.solve_single`), anything else is
broadcast and solved as a batch by the same core (:func:`lipsl.recovery.extended.solve`).
The result carries everything a user needs (duration, position in both planes, cost per
plane, peak torque, feasibility and the binding constraints).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .model.options import (
    BodyOptions,
    DurationBounds,
    LegConstraints,
    PlaneState,
    any_true,
    check_side,
    check_theta_range,
    derive_body,
    is_scalar_group,
)
from .model.validation import InputError, UnknownArgument, check_choice, positive
from .prediction import _OBJ, RESULT_FIELDS, Prediction, _is_obj, _unwrap
from .recovery.extended import solve
from .recovery.foot_step import solve_foot_single
from .recovery.liftoff_states import LiftoffStates
from .recovery.multistep_batch import SINGLE_FIELDS, single_multi_step
from .recovery.options import (
    check_combinations,
    extension_inputs,
    lateral_extension_inputs,
    resolved_inputs,
)
from .step.point_foot import NO_STEP_TOLERANCE, solve_single
from .step.search import THETA_MAX
from .swing.solution import FAMILIES, TOUCHDOWN

__all__ = ["DEFAULTS", "NO_STEP_TOLERANCE", "RESULT_FIELDS", "Prediction", "predict"]

#: Built-in defaults (body: 1.75 m, 70 kg adult, Winter 2009 Table 4.1).
DEFAULTS: dict[str, Any] = {
    "v0": 0.4,
    "pelvis_height": 0.9275,
    "body_mass": 70.0,
    "foot_mass": 1.015,
    "gravity": 9.81,
    "min_duration": 0.2,
    "max_duration": 1.2,
}


class _Default(float):
    """A default value (a float equal to its ``DEFAULTS`` entry), recognisable by identity."""


_V0_DEFAULT = _Default(DEFAULTS["v0"])
#: The body defaults: a value passed in (even an equal one) counts as given.
_Z0_DEFAULT, _MASS_DEFAULT, _FOOT_DEFAULT = (
    _Default(DEFAULTS[k]) for k in ("pelvis_height", "body_mass", "foot_mass")
)
#: Default objects of the keywords, recognised by identity, and their groups (built once).
_ZERO = 0.0
_RIGHT = "right"
_T_MIN, _T_MAX = DEFAULTS["min_duration"], DEFAULTS["max_duration"]
_BODY_DEFAULTS = (_Z0_DEFAULT, _MASS_DEFAULT, _FOOT_DEFAULT, DEFAULTS["gravity"])
_DEFAULT_BODY = BodyOptions(*(float(v) for v in _BODY_DEFAULTS))
_DEFAULT_BOUNDS = DurationBounds(_T_MIN, _T_MAX)
_NO_LIMITS = LegConstraints()
_NO_LATERAL = PlaneState(plane="y")


def predict(
    v0=_V0_DEFAULT,
    *,
    x0=0.0,
    swing_x0=0.0,
    swing_v0=0.0,
    body_height=None,
    pelvis_height=_Z0_DEFAULT,
    body_mass=_MASS_DEFAULT,
    foot_mass=_FOOT_DEFAULT,
    gravity=DEFAULTS["gravity"],
    trajectory: str = "optimal",
    touchdown_velocity: str = "zero",
    min_duration=DEFAULTS["min_duration"],
    max_duration=DEFAULTS["max_duration"],
    max_step_length=None,
    max_torque=None,
    max_leg_length=None,
    cop_front=None,
    cop_back=None,
    max_steps: int = 1,
    pull_force=None,
    pull_duration=None,
    pull_onset=0.0,
    reaction_time=None,
    y0=_ZERO,
    vy0=_ZERO,
    swing_y0=_ZERO,
    swing_vy0=_ZERO,
    swing_side: str = _RIGHT,
    min_step_width=None,
    max_step_width=None,
    capture_offset=0.0,
    capture_offset_y=_ZERO,
    cop_medial=None,
    cop_lateral=None,
    pull_force_y=None,
    **unknown: Any,
) -> Prediction:
    """Predict the optimal recovery step: duration and landing point minimising swing cost.

    The foot lands on the capture point at touchdown (one-step capture), and the duration
    minimises ``J = int_0^T tau^2 dt`` of the chosen trajectory family (seed Eq. 3 with the
    pelvis of Eq. 8) over ``[min_duration, max_duration]``, globally.

    Parameters
    ----------
    v0 : array_like
        Pelvis velocity at lift-off [m/s]; negative for backward perturbations.
    x0 : array_like, optional
        Pelvis position at lift-off relative to the stance foot [m], default 0.
    swing_x0, swing_v0 : array_like, optional
        Swing-foot position [m] and velocity [m/s] at lift-off, default 0 (feet together).
    body_height : array_like, optional
        Standing height H [m], default none (the default adult's 1.75 m). Given without
        ``pelvis_height``, the pelvis height is ``0.530 H`` (Winter 2009); the leg's reach
        of the plausibility warnings is ``0.643 H`` (``z0 / 0.530`` stands for ``H`` when
        it is not given).
    pelvis_height : array_like, optional
        Pelvis height z0 [m], default 0.9275 (0.530 x 1.75 m, Winter 2009), or ``0.530 H``
        when ``body_height`` is given.
    body_mass : array_like, optional
        Body mass M [kg], default 70.
    foot_mass : array_like, optional
        Foot mass m [kg], default ``0.0145 M`` (Winter 2009): 1.015 kg for the default 70 kg,
        and it follows a given ``body_mass`` (``body_mass=95`` gives 1.3775 kg; before
        issue 18 it stayed at 1.015 kg). Below ``body_mass``. The values derived from a
        given height or mass are named in ``inputs["derived"]`` with their rule.
    gravity : array_like, optional
        Gravitational acceleration [m/s^2], default 9.81.
    trajectory : {"optimal", "cubic", "quintic"}, optional
        Swing trajectory family, default ``"optimal"``.
    touchdown_velocity : {"zero", "free"}, optional
        Swing-foot velocity at touchdown, default ``"zero"``.
    min_duration, max_duration : array_like, optional
        Duration bounds [s], default 0.2 and 1.2 (a generous range around observed human
        recovery-step durations).
    max_step_length : array_like, optional
        Maximum ``|x_land|`` from the stance foot [m] (the forward component); default none.
    max_torque : array_like, optional
        Bound on ``|tau(t)|`` [N m] (each plane's torque in 3D); the cost is then the true
        constrained minimum. Combines with a finite foot and a waist pull (one step), and
        with ``max_steps=2`` for sagittal point feet; refused with ``max_steps > 2``, with
        the frontal plane and ``max_steps > 1``, and with a finite foot or a pull and
        ``max_steps > 1``.
    max_leg_length : array_like, optional
        The swing leg must reach the landing point [m]: at touchdown the distance from the
        pelvis (height ``z0`` over ``x_p(T)``, ``y_p(T)``) to the landing point is at most
        this; it bounds the duration (:func:`lipsl.step.core.leg_window`) and is named in
        ``active_constraints`` when it binds. Default none (the seed's model); it also sets
        the reach of the warnings. Point-foot single steps only (with or without
        ``max_torque``), without capture offsets.
    cop_front, cop_back : array_like, optional
        Finite foot (:mod:`~lipsl.recovery.finite_foot`): CoP reach ahead of (+x) and behind the
        ankle [m]; the foot may land anywhere in ``[xi(T) - cop_front, xi(T) + cop_back]``, and
        duration and landing point are optimised jointly. Default none (point feet); giving
        one sets the other to 0.
    max_steps : int, optional
        Multi-step recovery (:mod:`lipsl.recovery.multistep`): when one step cannot capture within
        the constraints, the fewest steps up to ``max_steps`` that can, with durations and
        landing points minimising the total swing cost. Default 1.
    pull_force : array_like, optional
        Waist pull (:mod:`lipsl.swing.forced`): force on the pelvis [N], positive forward,
        applied to the body standing at rest over the stance foot; the lift-off state then
        follows from the pull (``v0`` and ``x0`` must not be given). Default none.
    pull_duration : array_like, optional
        Pull duration [s]; required with ``pull_force``.
    pull_onset : array_like, optional
        Pull onset [s], default 0; lift-off happens at ``pull_onset + reaction_time``.
    reaction_time : array_like, optional
        Time from the pull onset to lift-off [s]; required with ``pull_force``. If the pull
        lasts longer, it keeps acting on the pelvis during the swing.
    y0, vy0 : array_like, optional
        Frontal plane (SPEC "3D"; y to the left, origin at the stance foot): pelvis position
        [m] and velocity [m/s] at lift-off, default 0. One duration serves both planes,
        chosen globally for ``J = J_x + J_y``; with no lateral input every result is the
        sagittal one.
    swing_y0, swing_vy0 : array_like, optional
        Lateral swing-foot position [m] and velocity [m/s] at lift-off, default 0.
    swing_side : {"right", "left"}, optional
        The swinging foot, default ``"right"`` (it lands on the right, ``y < 0``, of the
        left stance foot when ``min_step_width`` is set).
    min_step_width : array_like, optional
        ``w`` [m]: a right swing foot lands at ``y <= -w``, a left one at ``y >= w`` (a leg
        does not cross the other). A capture point on the stance side cannot be captured
        in one step by a point foot: infeasible, ``min_step_width`` binds. Default none.
    max_step_width : array_like, optional
        Bound on ``|y_land|`` [m]; default none.
    capture_offset, capture_offset_y : array_like, optional
        Walking steps (Hof 2005; the DCM offset): the foot lands at ``xi(T) + offset`` per
        plane [m], the duration still chosen by the swing cost. Default 0 (capture).
    cop_medial, cop_lateral : array_like, optional
        Finite foot in the frontal plane (:mod:`~lipsl.recovery.capture_region`): CoP reach
        toward the body's midline (the other foot) and away from it [m]; the foot is then a
        CoP rectangle and lands anywhere in its capture region in both planes. Default none
        (giving one sets the other and any missing ``cop_front``/``cop_back`` to 0).
    pull_force_y : array_like, optional
        Lateral component of the waist pull [N], positive to the left (+y); same pulse and
        reaction time as ``pull_force`` (which defaults to 0 when only this is given).

    Returns
    -------
    Prediction
        Floats for scalar inputs, arrays of the broadcast shape otherwise. ``step_length``
        is the distance from the stance foot to the landing foot (gait analysis: equal to
        ``step_position`` for one step), ``swing_displacement`` the swing foot's travel
        ``step_position - swing_x0``; ``warnings`` flags an implausible step
        (:mod:`lipsl.recovery.plausibility`).

    Raises
    ------
    ValueError
        Non-finite or non-positive numbers where positivity is required, ``foot_mass >=
        body_mass``, ``min_duration > max_duration``, unknown names, mismatched shapes.

    Examples
    --------
    >>> import lipsl
    >>> p = lipsl.predict(0.4)
    >>> round(p.step_duration, 3), round(p.step_position, 3)
    (0.526, 0.681)
    """
    if unknown:
        raise UnknownArgument(
            f"{sorted(unknown)[0]} is not a parameter of lipsl.predict (see help(lipsl.predict))"
        )
    check_choice("trajectory", trajectory, FAMILIES)
    check_choice("touchdown_velocity", touchdown_velocity, TOUCHDOWN)
    v0_default = v0 is _V0_DEFAULT
    sagittal, lateral, scalar = _plane_groups(
        (x0, float(v0) if v0_default else v0, swing_x0, swing_v0, capture_offset),
        (y0, vy0, swing_y0, swing_vy0, capture_offset_y),
    )
    side = -1.0 if swing_side is _RIGHT else check_side(swing_side)
    body, body_height, derived, body_scalar = _body_group(
        body_height, pelvis_height, body_mass, foot_mass, gravity
    )
    bounds, legs, limits_scalar = _limit_groups(
        (min_duration, max_duration),
        (max_step_length, min_step_width, max_step_width, max_torque, max_leg_length),
    )
    scalar = scalar and body_scalar and limits_scalar
    check_theta_range(body, bounds, THETA_MAX)
    ext = extension_inputs(
        sagittal, v0_default, legs, cop_front, cop_back, max_steps, pull_force,
        pull_duration, pull_onset, reaction_time,
    )  # fmt: skip
    ext.update(lateral_extension_inputs(ext, lateral, cop_medial, cop_lateral, pull_force_y))
    offsets = any_true(sagittal.offset) or any_true(lateral.offset)
    three_d = not lateral.zero or legs.lateral or side > 0 or any_true(sagittal.offset)
    three_d = three_d or "cop_medial" in ext or "pull_force_y" in ext
    check_combinations(ext, legs, offsets, three_d, max_steps)
    inputs = resolved_inputs(sagittal, lateral, swing_side, body, bounds, legs, ext, three_d)
    inputs.update(body_height=body_height, derived=derived)
    inputs.update({"max_steps": max_steps} if max_steps > 1 else {})
    inputs.update(trajectory=trajectory, touchdown_velocity=touchdown_velocity)
    groups = (sagittal, lateral, side, body, bounds, legs)
    if scalar and legs.max_torque is None:
        single = _single(groups, ext, three_d, max_steps, trajectory, touchdown_velocity)
        if single is not None:
            return Prediction.from_fields(*single, inputs)
    return _batch(groups, ext, three_d, inputs, trajectory, touchdown_velocity, max_steps)


def _single(groups, ext, three_d, max_steps, family, touchdown):
    """One scalar case without a torque limit: the compiled single-case solvers directly.

    Returns ``(fields, extras)`` of the prediction, or ``None`` for a case the batch path
    serves (array-valued extension inputs, or an extension with ``max_steps > 1``).
    """
    if not ext:
        f = solve_single(*groups, family, touchdown)
        extras = {}
        if max_steps > 1:  # the planner for a case one step cannot capture
            f, extras = single_multi_step(f, groups, three_d, max_steps, family, touchdown)
        return dict(zip(SINGLE_FIELDS, f, strict=True)), extras
    if max_steps == 1 and all(type(v) is float or np.ndim(v) == 0 for v in ext.values()):
        # one finite-foot/pull case: the compiled one-step solver
        return solve_foot_single(*groups, ext, family, touchdown)
    return None


def _plane_groups(sagittal_values, lateral_values) -> tuple[PlaneState, PlaneState, bool]:
    """The two planes' lift-off states (validated) and whether both are scalar.

    The default (all-zero) lateral state is the group built once at import.
    """
    sagittal = PlaneState(*sagittal_values, "x")
    scalar = is_scalar_group(sagittal)
    y0, vy0, swing_y0, swing_vy0, offset_y = lateral_values
    if y0 is vy0 is swing_y0 is swing_vy0 is offset_y is _ZERO:
        return sagittal, _NO_LATERAL, scalar
    lateral = PlaneState(*lateral_values, "y")
    return sagittal, lateral, scalar and is_scalar_group(lateral)


def _body_group(body_height, pelvis_height, body_mass, foot_mass, gravity):
    """The body (derived from height and mass where not given) and its notes.

    Returns the body group, the validated ``body_height``, the derivation notes of
    ``inputs["derived"]`` and whether all are scalar.
    """
    if (
        pelvis_height is _Z0_DEFAULT
        and body_mass is _MASS_DEFAULT
        and foot_mass is _FOOT_DEFAULT
        and gravity is _BODY_DEFAULTS[3]
        and body_height is None
    ):
        return _DEFAULT_BODY, None, {}, True
    if body_height is not None:
        body_height = positive("body_height", body_height)
    given = (pelvis_height is not _Z0_DEFAULT, body_mass is not _MASS_DEFAULT,
             foot_mass is not _FOOT_DEFAULT)  # fmt: skip
    z0, fm, derived = derive_body(body_height, pelvis_height, body_mass, foot_mass, given)
    body = BodyOptions(
        float(z0) if type(z0) is _Default else z0,
        float(body_mass) if type(body_mass) is _Default else body_mass,
        float(fm) if type(fm) is _Default else fm,
        gravity,
    )
    scalar = is_scalar_group(body) and (body_height is None or np.ndim(body_height) == 0)
    return body, body_height, derived, scalar


def _limit_groups(durations, limits) -> tuple[DurationBounds, LegConstraints, bool]:
    """The duration interval and the leg's constraints (validated), and whether scalar."""
    scalar = True
    if durations[0] is _T_MIN and durations[1] is _T_MAX:
        bounds = _DEFAULT_BOUNDS
    else:
        bounds = DurationBounds(*durations)
        scalar = is_scalar_group(bounds)
    max_step_length, min_step_width, max_step_width, max_torque, max_leg_length = limits
    if max_step_length is min_step_width is max_step_width is max_torque is max_leg_length is None:
        return bounds, _NO_LIMITS, scalar
    legs = LegConstraints(*limits)
    return bounds, legs, scalar and is_scalar_group(legs)


def _batch(groups, ext, three_d, inputs, family, touchdown, max_steps) -> Prediction:
    """Broadcast the option groups, solve every case, wrap the answer."""
    sagittal, lateral, side, body, bounds, legs = groups
    named: dict[str, Any] = dict(zip(sagittal.names[:4], sagittal.values[:4], strict=True))
    for group in (body, bounds):
        named.update((k, getattr(group, k)) for k in group.__dataclass_fields__)
    for k in ("max_step_length", "max_torque", "max_leg_length"):
        if getattr(legs, k) is not None:
            named[k] = getattr(legs, k)
    named.update(ext)
    if three_d:
        named.update(zip(lateral.names, lateral.values, strict=True))
        named["capture_offset"] = sagittal.offset
        named["side"] = side
        for k in ("min_step_width", "max_step_width"):
            if getattr(legs, k) is not None:
                named[k] = getattr(legs, k)
    try:
        shape = np.broadcast_shapes(*map(np.shape, named.values()))
    except ValueError:
        shapes = ", ".join(f"{k} {np.shape(v)}" for k, v in named.items() if np.ndim(v))
        raise InputError(f"array inputs must have broadcastable shapes (got {shapes})") from None
    # float arrays of the batch's shape; a scalar stays one value (a read-only view)
    arrays = {k: np.asarray(v).astype(float, copy=False) for k, v in named.items()}
    arrays = {k: v if v.shape == shape else np.broadcast_to(v, shape) for k, v in arrays.items()}
    # durations beyond omega0 T = THETA_MAX have no finite cost: search up to there at most
    arrays["max_duration"] = np.minimum(arrays["max_duration"], THETA_MAX / body.omega)
    out, extras = solve(arrays, family, touchdown, max_steps, extended=bool(ext))
    if arrays["v0"].shape == ():
        out = {
            k: _unwrap(k, np.asarray(v, dtype=object if k in _OBJ else None).reshape(()))
            for k, v in out.items()
        }
        extras = {
            k: v[()]  # one case's dictionary
            if type(v) is LiftoffStates
            else _unwrap(k, np.asarray(v, dtype=object if _is_obj(v) else None).reshape(()))
            for k, v in extras.items()
        }
    return Prediction.from_fields(out, extras, inputs)
