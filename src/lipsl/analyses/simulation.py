"""The result of a coupled-model replay (:func:`lipsl.analyses.simulate.simulate`).

:class:`Simulation` holds the coupled states at touchdown, the capture error and the
motion after touchdown of the sagittal plane, and :class:`PlaneReplay` the same for the
frontal plane when the replayed swing has one.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..model.lipm import PostTouchdown
from ..model.validation import InputError
from ..plots.swing import plot_simulation
from ..swing.solution import SwingSolution

__all__ = ["PLANE_KEYS", "PlaneReplay", "Simulation"]


#: Keys of one plane's replay in :meth:`Simulation.to_dict` (``_y`` appended for y).
PLANE_KEYS = (
    "planned_landing",
    "pelvis_position",
    "pelvis_velocity",
    "swing_position",
    "swing_velocity",
    "capture_point",
    "capture_error",
    "landing_error",
)


@dataclass(frozen=True)
class PlaneReplay:
    """The frontal plane of a coupled-model replay (y to the left; SI units).

    Attributes
    ----------
    planned_landing : float
        Lateral landing point of the decoupled plan [m].
    pelvis_position, pelvis_velocity : float
        Coupled lateral pelvis state at touchdown [m], [m/s].
    swing_position, swing_velocity : float
        Coupled lateral swing-foot state at touchdown [m], [m/s].
    capture_point : float
        Coupled lateral capture point at touchdown [m].
    capture_error : float
        y_sw(T) - xi_y(T) [m].
    landing_error : float
        y_sw(T) - planned_landing [m].
    after : PostTouchdown
        Lateral LIPM about the new stance foot after touchdown (its ``fall_direction``
        reads ``"left"`` or ``"right"``).
    """

    planned_landing: float
    pelvis_position: float
    pelvis_velocity: float
    swing_position: float
    swing_velocity: float
    capture_point: float
    capture_error: float
    landing_error: float
    after: PostTouchdown


@dataclass(frozen=True)
class Simulation:
    """Coupled-model replay of a decoupled swing (all quantities SI).

    Attributes
    ----------
    solution : SwingSolution or None
        Decoupled swing whose torque history is replayed; ``None`` when no step is simulated.
    mass_ratio : float
        m / M [-].
    duration : float or None
        Step duration T [s].
    planned_landing : float or None
        Landing point of the decoupled plan, xi_decoupled(T) [m].
    pelvis_position, pelvis_velocity : float or None
        Coupled pelvis state at touchdown [m], [m/s].
    swing_position, swing_velocity : float or None
        Coupled swing-foot state at touchdown [m], [m/s].
    capture_point : float or None
        Coupled capture point at touchdown, xi(T) = x_p(T) + v_p(T)/omega0 [m].
    capture_error : float or None
        x_sw(T) - xi(T) [m]; 0 in the decoupled model.
    landing_error : float or None
        x_sw(T) - planned_landing [m]: how far the foot misses the planned point.
    after : PostTouchdown or None
        LIPM about the new stance foot after touchdown.
    reason : str or None
        Why nothing was simulated (no step needed, or no feasible step).
    inputs : dict
        Resolved inputs of the prediction replayed (``Prediction.inputs``; empty when the
        swing was given directly to :func:`simulate_swing`).
    frontal : PlaneReplay or None
        The frontal plane, when the swing has one (lateral lift-off state or landing).
    """

    solution: SwingSolution | None
    mass_ratio: float
    duration: float | None = None
    planned_landing: float | None = None
    pelvis_position: float | None = None
    pelvis_velocity: float | None = None
    swing_position: float | None = None
    swing_velocity: float | None = None
    capture_point: float | None = None
    capture_error: float | None = None
    landing_error: float | None = None
    after: PostTouchdown | None = None
    reason: str | None = None
    inputs: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)
    frontal: PlaneReplay | None = None
    _dense: Any = field(default=None, repr=False, compare=False)

    @property
    def simulated(self) -> bool:
        """Whether a swing was integrated (False when no step is needed or feasible)."""
        return self._dense is not None

    def states(self, t) -> dict[str, np.ndarray]:
        """Coupled states at times ``t`` [s] in ``[0, duration]``.

        Returns
        -------
        dict
            ``pelvis_position`` [m], ``pelvis_velocity`` [m/s], ``swing_position`` [m],
            ``swing_velocity`` [m/s], ``capture_point`` [m]; with a frontal plane the same
            keys with ``_y`` appended.
        """
        if not self.simulated:
            raise InputError(f"states: nothing was simulated ({self.reason})")
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        y = self._dense(t.ravel())
        y = y.reshape((y.shape[0],) + t.shape)
        w = self.solution.body.omega
        out = {}
        for k, suffix in enumerate(("", "_y")[: y.shape[0] // 4]):
            xp, vp, xs, vs = y[4 * k : 4 * k + 4]
            out |= {
                "pelvis_position" + suffix: xp,
                "pelvis_velocity" + suffix: vp,
                "swing_position" + suffix: xs,
                "swing_velocity" + suffix: vs,
                "capture_point" + suffix: xp + vp / w,
            }
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary; unavailable values are ``None`` with ``reason`` set."""
        keys = ("mass_ratio", "duration", *PLANE_KEYS)
        out: dict[str, Any] = {k: getattr(self, k) for k in keys}
        out["cost"] = self.solution.cost if self.solution is not None else None
        out["after_touchdown"] = self.after.to_dict() if self.after is not None else None
        if self.frontal is not None or "swing_side" in self.inputs:
            f = self.frontal
            out |= {k + "_y": None if f is None else getattr(f, k) for k in PLANE_KEYS}
            out["after_touchdown_y"] = None if f is None else f.after.to_dict()
        out["interpretation"] = self.interpretation() if self.simulated else None
        out["reason"] = self.reason
        out["inputs"] = dict(self.inputs)
        return out

    def interpretation(self) -> str:
        """What the capture error means and what absorbs it, in one paragraph.

        The decoupled prediction neglects the swing leg's reaction on the pelvis (seed
        Eq. 7); on the coupled model (Eq. 6) the capture point at touchdown ends
        ``-capture_error`` from the foot. With point feet the body then drifts that way; a
        finite foot stops it by moving its centre of pressure by ``residual_offset`` from the
        new ankle (the ankle strategy), which is what the rest tolerance measures.
        """
        if not self.simulated:
            raise InputError(f"interpretation: nothing was simulated ({self.reason})")
        a = self.after
        shift = 1e3 * a.residual_offset
        side = "ahead of" if shift >= 0 else "behind"
        text = (
            f"the decoupled prediction neglects the swing leg's reaction on the pelvis "
            f"(m/M = {self.mass_ratio:.4g}, seed Eq. 7); on the coupled model (Eq. 6) the "
            f"capture point ends {abs(shift):.1f} mm {side} the landed foot. "
        )
        if a.comes_to_rest:
            text += (
                f"That is within the rest tolerance of {1e3 * a.rest_tolerance:g} mm: the "
                "pelvis comes to rest over the new foot even with point feet."
            )
        else:
            text += (
                f"With point feet the body would keep moving {a.fall_direction}; a centre-of-"
                f"pressure shift of {abs(shift):.1f} mm {side} the new ankle absorbs it (ankle "
                "strategy), so the step still recovers balance with a real foot."
            )
        if self.frontal is not None:
            f = self.frontal.after
            lateral = 1e3 * f.residual_offset
            where = "to the left of" if lateral >= 0 else "to the right of"
            text += f" Sideways the capture point ends {abs(lateral):.1f} mm {where} the foot" + (
                " (within the tolerance)."
                if f.comes_to_rest
                else ", which the CoP of a real foot absorbs the same way."
            )
        return text

    def plot(self, num: int = 400, after: float = 1.0):
        """Plot coupled against decoupled time histories (see :mod:`lipsl.plots.swing`).

        Parameters
        ----------
        num : int, optional
            Number of samples per phase.
        after : float, optional
            Time shown after touchdown [s].

        Returns
        -------
        fig, axes : matplotlib Figure and array of Axes
        """
        if not self.simulated:
            raise InputError(f"plot: nothing was simulated ({self.reason})")

        return plot_simulation(self, num=num, after=after)
