"""The option groups of a prediction, as frozen dataclasses validated on construction.

:func:`lipsl.predict` turns its keywords into these groups (each checks its own rules and
raises :class:`~lipsl.model.validation.InputError` with one line naming the parameter), and
the layers below receive the groups, not long lists of numbers. Values are Python floats for
one case or numpy arrays of a batch (broadcast later).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import anthropometry
from .validation import InputError, check_choice, finite, nonnegative, positive

__all__ = [
    "MIN_SWING_DURATION",
    "SIDES",
    "BodyOptions",
    "DurationBounds",
    "LegConstraints",
    "PlaneState",
    "any_true",
    "check_side",
    "check_theta_range",
    "derive_body",
    "greater",
    "is_scalar_group",
]

#: Shortest swing accepted [s]: below it the cost (~ T^-3) leaves the float range.
MIN_SWING_DURATION = 1e-9
#: Which foot swings; a right swing foot lands on the right (y < 0) of the left stance foot.
SIDES = ("right", "left")


def _set(obj, name: str, value) -> None:
    object.__setattr__(obj, name, value)


def is_scalar_group(group) -> bool:
    """Every field of the group is a Python float, ``None`` or a string (one case)."""
    for value in group.__dict__.values():
        if type(value) is not float and isinstance(value, np.ndarray):
            return False
    return True


def any_true(value) -> bool:
    """``numpy.any`` that is quick for a Python float or bool."""
    t = type(value)
    if t is float or t is bool:
        return bool(value)
    return bool(np.any(value))


def greater(a, b) -> bool:
    """Some ``a > b`` (broadcast), quick for two floats."""
    if type(a) is float and type(b) is float:
        return a > b
    return bool(np.any(np.greater(a, b)))


@dataclass(frozen=True)
class BodyOptions:
    """Body of :func:`lipsl.predict`: ``pelvis_height`` [m], masses [kg], ``gravity`` [m/s^2]."""

    pelvis_height: Any
    body_mass: Any
    foot_mass: Any
    gravity: Any

    def __post_init__(self) -> None:
        z0, bm, fm, g = self.pelvis_height, self.body_mass, self.foot_mass, self.gravity
        if type(z0) is type(bm) is type(fm) is type(g) is float:
            if z0 > 0.0 and bm > fm > 0.0 and g > 0.0 and math.isfinite(z0 + bm + g + g / z0):
                return  # four valid floats (the common case)
        for f in ("pelvis_height", "body_mass", "foot_mass", "gravity"):
            _set(self, f, positive(f, getattr(self, f)))
        fm, bm = self.foot_mass, self.body_mass
        if (
            fm >= bm
            if type(fm) is float and type(bm) is float
            else np.any(np.greater_equal(fm, bm))
        ):
            raise InputError("foot_mass must be below body_mass")
        with np.errstate(over="ignore"):
            omega = self.omega
        if not (math.isfinite(omega) if type(omega) is float else np.all(np.isfinite(omega))):
            raise InputError(
                "pelvis_height is too small for this gravity: omega0 = sqrt(gravity / "
                "pelvis_height) overflows"
            )

    @property
    def omega(self):
        """omega0 = sqrt(g / z0) [1/s] (float or array)."""
        if type(self.gravity) is float and type(self.pelvis_height) is float:
            return math.sqrt(self.gravity / self.pelvis_height)
        return np.sqrt(np.divide(self.gravity, self.pelvis_height))


def derive_body(body_height, pelvis_height, body_mass, foot_mass, given: tuple[bool, bool, bool]):
    """Pelvis height and foot mass derived from the standing height and body mass given.

    Parameters
    ----------
    body_height : float, array_like or None
        Standing height H [m] (None: not given).
    pelvis_height, body_mass, foot_mass : float or array_like
        The values of :func:`lipsl.predict` [m, kg, kg] (defaults where not given).
    given : tuple of bool
        Whether ``pelvis_height``, ``body_mass`` and ``foot_mass`` were given.

    Returns
    -------
    pelvis_height, foot_mass, derived
        ``0.530 H`` when ``H`` is given and the pelvis height is not; ``0.0145 M`` when the
        body mass is given and the foot mass is not (Winter 2009,
        :mod:`~lipsl.model.anthropometry`); ``derived`` maps each derived name to its rule
        (the format of :attr:`lipsl.baselines.BodyOptions.derived`).
    """
    z0_given, mass_given, foot_given = given
    derived: dict[str, str] = {}
    if body_height is not None and not z0_given:
        pelvis_height = anthropometry.pelvis_height(body_height)
        derived["pelvis_height"] = anthropometry.derivation_rule("pelvis_height", body_height)
    if mass_given and not foot_given:
        foot_mass = anthropometry.foot_mass(body_mass)
        derived["foot_mass"] = anthropometry.derivation_rule("foot_mass", body_mass)
    return pelvis_height, foot_mass, derived


@dataclass(frozen=True)
class DurationBounds:
    """``min_duration <= T <= max_duration`` [s]."""

    min_duration: Any
    max_duration: Any

    def __post_init__(self) -> None:
        lo, hi = self.min_duration, self.max_duration
        if type(lo) is float and type(hi) is float and MIN_SWING_DURATION <= lo <= hi < math.inf:
            return  # two valid floats (the common case)
        lo = positive("min_duration", self.min_duration)
        hi = positive("max_duration", self.max_duration)
        _set(self, "min_duration", lo)
        _set(self, "max_duration", hi)
        if greater(lo, hi):
            raise InputError("min_duration must not exceed max_duration")
        if greater(MIN_SWING_DURATION, lo):
            raise InputError(f"min_duration must be at least {MIN_SWING_DURATION:g} s")


def check_theta_range(body: BodyOptions, bounds: DurationBounds, theta_max: float) -> None:
    """``omega0 * min_duration`` must stay below ``theta_max`` (``e^Theta`` leaves the floats)."""
    w, t = body.omega, bounds.min_duration
    if type(w) is float and type(t) is float:
        bad = w * t > theta_max
    else:
        with np.errstate(over="ignore"):
            bad = bool(np.any(np.multiply(w, t) > theta_max))
    if bad:
        raise InputError(
            f"min_duration is too long: omega0 * min_duration must be at most {theta_max:g} "
            "(the capture point xi0 e^(omega0 T) leaves the float range)"
        )


@dataclass(frozen=True)
class LegConstraints:
    """Leg limits [m, N m]; ``None`` where not set.

    ``max_step_length`` bounds ``|x_land|``; ``min_step_width`` ``w`` makes a right swing
    foot land at ``y <= -w`` and a left one at ``y >= w`` (a leg does not cross the other);
    ``max_step_width`` bounds ``|y_land|``; ``max_torque`` bounds ``|tau|``;
    ``max_leg_length`` bounds the swing leg at touchdown, from the pelvis (height ``z0``,
    over ``(x_p(T), y_p(T))``) to the landing point.
    """

    max_step_length: Any = None
    min_step_width: Any = None
    max_step_width: Any = None
    max_torque: Any = None
    max_leg_length: Any = None

    def __post_init__(self) -> None:
        if self.max_step_length is self.min_step_width is self.max_step_width is None:
            if self.max_torque is None and self.max_leg_length is None:
                return  # no limit (the common case)
        for f, check in (
            ("max_step_length", positive),
            ("min_step_width", nonnegative),
            ("max_step_width", positive),
            ("max_torque", positive),
            ("max_leg_length", positive),
        ):
            if getattr(self, f) is not None:
                _set(self, f, check(f, getattr(self, f)))
        lo, hi = self.min_step_width, self.max_step_width
        if lo is not None and hi is not None and greater(lo, hi):
            raise InputError("min_step_width must not exceed max_step_width")

    @property
    def lateral(self) -> bool:
        """A lateral limit is set."""
        return self.min_step_width is not None or self.max_step_width is not None


_NAMES = {
    "x": ("x0", "v0", "swing_x0", "swing_v0", "capture_offset"),
    "y": ("y0", "vy0", "swing_y0", "swing_vy0", "capture_offset_y"),
}


@dataclass(frozen=True)
class PlaneState:
    """Lift-off state of one plane and the capture offset [m, m/s].

    ``position``, ``velocity``: pelvis; ``swing_position``, ``swing_velocity``: swing foot
    (all relative to the stance foot); ``offset``: the foot lands at ``xi(T) + offset``.
    ``plane`` (``"x"`` or ``"y"``) names the parameters in error messages.
    """

    position: Any = 0.0
    velocity: Any = 0.0
    swing_position: Any = 0.0
    swing_velocity: Any = 0.0
    offset: Any = 0.0
    plane: str = "x"

    def __post_init__(self) -> None:
        a, b, c, d, e = self.values
        if type(a) is type(b) is type(c) is type(d) is type(e) is float:
            if a - a + b - b + c - c + d - d + e - e == 0.0:
                return  # five finite floats (the common case, checked at once)
        names = _NAMES[self.plane]
        for f, name in zip(("position", "velocity", "swing_position", "swing_velocity",
                            "offset"), names, strict=True):  # fmt: skip
            _set(self, f, finite(name, getattr(self, f)))

    @property
    def names(self) -> tuple[str, ...]:
        """The :func:`lipsl.predict` keywords of the five values."""
        return _NAMES[self.plane]

    @property
    def values(self) -> tuple:
        """``(position, velocity, swing_position, swing_velocity, offset)``."""
        return self.position, self.velocity, self.swing_position, self.swing_velocity, self.offset

    @property
    def zero(self) -> bool:
        """Every value is zero (no input in this plane)."""
        a, b, c, d, e = self.values
        if type(a) is type(b) is type(c) is type(d) is type(e) is float:
            return a == b == c == d == e == 0.0
        return not any(any_true(v) for v in self.values)


def check_side(swing_side) -> float:
    """``+1.0`` for a left swing foot, ``-1.0`` for a right one (validated)."""
    check_choice("swing_side", swing_side, SIDES)
    return 1.0 if swing_side == "left" else -1.0
