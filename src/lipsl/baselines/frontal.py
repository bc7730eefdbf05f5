"""The frontal plane of the baselines: lateral leg rules and the lateral capture point.

Axes as in :func:`lipsl.predict` (SPEC "3D"): x forward, y to the left, origin at the stance
foot. The LIPM holds in y with the same omega0, so every baseline's lateral landing point is
its sagittal rule applied to the lateral state (``xi_y(T) = xi_y(0) e^(omega0 T)``). A leg
does not cross the other: with a minimum step width ``w`` a right swing foot lands at
``y <= -w`` and a left one at ``y >= w``; a maximum step width bounds ``|y|``
(:class:`LateralLegs`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..model.body import LiftoffState
from ..model.options import SIDES
from ..model.validation import (
    InputError,
    check_choice,
    check_nonnegative,
    check_positive,
    check_scalar,
)

__all__ = ["LateralLegs", "lateral_capture_point"]


def _optional(name: str, value: float | None, check) -> float | None:
    return None if value is None else check_scalar(name, value, check)


@dataclass(frozen=True)
class LateralLegs:
    """The lateral limits of a step (SPEC "3D").

    Parameters
    ----------
    swing_side : {"right", "left"}
        The swinging foot; it lands on its own side of the stance foot when
        ``min_step_width`` is set.
    min_step_width : float or None
        ``w`` [m]: a right swing foot lands at ``y <= -w``, a left one at ``y >= w``.
    max_step_width : float or None
        Bound on ``|y|`` of the landing point [m].
    """

    swing_side: str = "right"
    min_step_width: float | None = None
    max_step_width: float | None = None

    def __post_init__(self) -> None:
        check_choice("swing_side", self.swing_side, SIDES)
        w = _optional("min_step_width", self.min_step_width, check_nonnegative)
        w_max = _optional("max_step_width", self.max_step_width, check_positive)
        if w is not None and w_max is not None and w > w_max:
            raise InputError(
                f"min_step_width must not exceed max_step_width (got {w!r} > {w_max!r})"
            )
        object.__setattr__(self, "min_step_width", w)
        object.__setattr__(self, "max_step_width", w_max)

    @property
    def side(self) -> float:
        """-1 for a right swing foot (it lands at y < 0), +1 for a left one."""
        return -1.0 if self.swing_side == "right" else 1.0

    def bounds(self) -> tuple[float, float]:
        """The admissible lateral landing points ``[lo, hi]`` [m] (infinite where unlimited)."""
        lo, hi = -math.inf, math.inf
        if self.max_step_width is not None:
            lo, hi = -self.max_step_width, self.max_step_width
        if self.min_step_width is not None:
            if self.side < 0:
                hi = min(hi, -self.min_step_width)
            else:
                lo = max(lo, self.min_step_width)
        return lo, hi

    def violation(self, y: float) -> str | None:
        """Why a lateral landing point ``y`` [m] breaks a rule, or None when it meets them."""
        tol = 1e-12
        w, w_max = self.min_step_width, self.max_step_width
        if w is not None and self.side * y < w - tol:
            rule = f"y <= {-w:.3f} m" if self.side < 0 else f"y >= {w:.3f} m"
            return (
                f"y = {y:+.3f} m breaks min_step_width: a {self.swing_side} swing foot lands at "
                f"{rule} (it may not cross the stance leg)"
            )
        if w_max is not None and abs(y) > w_max + tol:
            return f"|y| = {abs(y):.3f} m exceeds max_step_width = {w_max:.3f} m"
        return None

    @property
    def given(self) -> bool:
        """A lateral rule is set (a step width, or a left swing foot)."""
        return (
            self.min_step_width is not None
            or self.max_step_width is not None
            or self.swing_side != "right"
        )


def lateral_capture_point(liftoff: LiftoffState, omega: float) -> float:
    """Lateral capture point at lift-off, ``xi_y(0) = y0 + vy0 / omega0`` [m]."""
    return liftoff.pelvis_position_y + liftoff.pelvis_velocity_y / omega
