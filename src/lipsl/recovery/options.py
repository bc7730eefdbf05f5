"""Validation of the options that go beyond one point-foot step (finite foot, pull, steps).

Called by :func:`lipsl.predict`: each function returns the validated extension inputs as a
dict (empty when none is used) or raises :class:`~lipsl.model.validation.InputError` with
one line naming the parameter and the rule.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..model.options import any_true
from ..model.validation import InputError, finite, nonnegative, positive

__all__ = [
    "check_combinations",
    "extension_inputs",
    "lateral_extension_inputs",
    "resolved_inputs",
]


def check_combinations(ext: dict, legs, offsets: bool, three_d: bool, max_steps: int) -> None:
    """Refuse the combinations of options that no solver serves (one line each).

    ``ext`` holds the extension inputs, ``legs`` the :class:`~lipsl.model.options.LegConstraints`,
    ``offsets`` whether a capture offset is set, ``three_d`` whether the frontal plane is used.
    """
    if ext and offsets:
        raise InputError(
            "capture_offset/capture_offset_y work with the point-foot step only: not with "
            "cop_front/cop_back/cop_medial/cop_lateral or pull_force"
        )
    if three_d and ext and (max_steps > 1 or legs.max_torque is not None):
        raise InputError(
            "with a finite foot or a waist pull, the frontal-plane inputs (y0, vy0, swing_y0, "
            "swing_vy0, swing_side, min_step_width, max_step_width, cop_medial, cop_lateral, "
            "pull_force_y) work for one step without max_torque: not with max_steps > 1 or "
            "max_torque"
        )
    if three_d and max_steps > 1 and legs.max_torque is not None:
        raise InputError(
            "max_torque with max_steps > 1 plans the sagittal plane only: not with the "
            "frontal-plane inputs (y0, vy0, swing_y0, swing_vy0, swing_side, min_step_width, "
            "max_step_width)"
        )
    if three_d and max_steps > 1 and offsets:
        raise InputError("capture_offset/capture_offset_y cannot be combined with max_steps > 1")
    if legs.max_leg_length is not None and (ext or max_steps > 1 or offsets):
        raise InputError(
            "max_leg_length works with the point-foot single step only: not with "
            "cop_front/cop_back/cop_medial/cop_lateral, pull_force, max_steps > 1 or "
            "capture_offset/capture_offset_y"
        )


def lateral_extension_inputs(ext, lateral, cop_medial, cop_lateral, force_y) -> dict[str, Any]:
    """Validate ``cop_medial``, ``cop_lateral`` and ``pull_force_y`` (frontal plane)."""
    out: dict[str, Any] = {}
    if cop_medial is not None or cop_lateral is not None:
        out["cop_medial"] = nonnegative("cop_medial", 0.0 if cop_medial is None else cop_medial)
        out["cop_lateral"] = nonnegative("cop_lateral", 0.0 if cop_lateral is None else cop_lateral)
        for name in ("cop_front", "cop_back"):
            if name not in ext:
                out[name] = 0.0
    if force_y is not None:
        if "pull_force" not in ext:
            raise InputError("pull_force_y needs pull_force (give 0 for a sideways pull) [N]")
        out["pull_force_y"] = finite("pull_force_y", force_y)
    if "pull_force" in ext and not all(
        not any_true(v) for v in (lateral.position, lateral.velocity, lateral.swing_velocity)
    ):
        raise InputError(
            "y0, vy0 and swing_vy0 must not be given with pull_force: the body stands at rest "
            "over the stance foot and the lift-off state follows from the pull (pull_force_y)"
        )
    return out


def extension_inputs(
    sagittal, v0_default, legs, cop_front, cop_back, max_steps, force, duration, onset, reaction
) -> dict[str, Any]:
    """Validate the options of issue 5 (finite foot, multi-step, waist pull)."""
    ext: dict[str, Any] = {}
    if (
        type(max_steps) is int
        and max_steps == 1
        and cop_front is cop_back is force is duration is reaction is None
        and type(onset) is float
        and onset == 0.0
    ):
        return ext  # none of them (the common case)
    if isinstance(max_steps, bool) or not isinstance(max_steps, int | np.integer):
        raise InputError(f"max_steps must be an integer (got {max_steps!r})")
    if max_steps < 1:
        raise InputError(f"max_steps must be at least 1 (got {max_steps})")
    if cop_front is not None or cop_back is not None:
        ext["cop_front"] = nonnegative("cop_front", 0.0 if cop_front is None else cop_front)
        ext["cop_back"] = nonnegative("cop_back", 0.0 if cop_back is None else cop_back)
    if force is None:
        for name, value in (("pull_duration", duration), ("reaction_time", reaction)):
            if value is not None:
                raise InputError(f"{name} needs pull_force (the waist-pull magnitude) [N]")
        if any_true(onset):
            raise InputError("pull_onset needs pull_force (the waist-pull magnitude) [N]")
    else:
        ext["pull_force"] = finite("pull_force", force)
        for name, value in (("pull_duration", duration), ("reaction_time", reaction)):
            if value is None:
                raise InputError(f"{name} is required with pull_force [s]")
        ext["pull_duration"] = positive("pull_duration", duration)
        ext["reaction_time"] = nonnegative("reaction_time", reaction)
        ext["pull_onset"] = nonnegative("pull_onset", onset)
        if not v0_default or any_true(sagittal.position) or any_true(sagittal.swing_velocity):
            raise InputError(
                "v0, x0 and swing_v0 must not be given with pull_force: the body stands at rest "
                "over the stance foot and the lift-off state follows from the pull"
            )
    if legs.max_torque is not None and max_steps > 1 and (ext or max_steps > 2):
        raise InputError(
            "max_torque cannot be combined with max_steps > 2, nor with max_steps > 1 and "
            "cop_front/cop_back or pull_force (the torque-limited plan covers up to two "
            "point-foot steps)"
        )
    return ext


def resolved_inputs(
    sagittal, lateral, swing_side, body, bounds, legs, ext, three_d
) -> dict[str, Any]:
    """The resolved inputs of a prediction, ``Prediction.inputs`` (floats, or arrays).

    The option groups are :mod:`lipsl.model.options`'s; ``ext`` holds the extension inputs
    of :func:`extension_inputs`; ``three_d`` adds the frontal plane's.
    """
    out: dict[str, Any] = {
        "v0": sagittal.velocity,
        "x0": sagittal.position,
        "swing_x0": sagittal.swing_position,
        "swing_v0": sagittal.swing_velocity,
        "pelvis_height": body.pelvis_height,
        "body_mass": body.body_mass,
        "foot_mass": body.foot_mass,
        "gravity": body.gravity,
        "min_duration": bounds.min_duration,
        "max_duration": bounds.max_duration,
    }
    if ext:
        if "pull_force" in ext:
            del out["v0"]
        out.update(ext)
    out["max_step_length"] = legs.max_step_length
    out["max_torque"] = legs.max_torque
    out["max_leg_length"] = legs.max_leg_length
    if three_d:
        out.update(zip(lateral.names[:4], lateral.values[:4], strict=True))
        out["swing_side"] = swing_side
        out["min_step_width"] = legs.min_step_width
        out["max_step_width"] = legs.max_step_width
        out["capture_offset"] = sagittal.offset
        out["capture_offset_y"] = lateral.offset
    for k, v in out.items():
        if isinstance(v, np.ndarray) and v.ndim == 0:
            out[k] = float(v)
    return out
