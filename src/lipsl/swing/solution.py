r"""The swing problem: torque history, swing-foot path and actuation cost for one step.

Given the lift-off state (pelvis ``x0, v0``; swing foot ``s0, sv0``), a step duration ``T``
and a landing point ``x_land``, find the swing torque ``tau(t)``, ``0 <= t <= T``, that moves
the swing foot of seed Eq. (3)

.. math:: \\ddot x_{sw} = \\omega_0^2 (x_p - x_{sw}) + \\frac{\\tau}{m z_0}

from ``(s0, sv0)`` to ``x_land`` at ``T`` with touchdown velocity 0 (``"zero"``) or free
(``"free"``), the pelvis following the decoupled LIPM (seed Eq. 8). The actuation cost is

.. math:: J = \\int_0^T \\tau(t)^2\\, dt \\quad [\\mathrm{N^2\\,m^2\\,s}].

Families (SPEC, "The swing problem"):

* ``optimal`` — the exact minimum of ``J`` (minimum-effort linear optimal control, closed
  form in :mod:`lipsl.swing.kernels`); with ``max_torque`` the minimum of ``J`` subject to
  ``|tau| <= max_torque`` (:mod:`lipsl.swing.bounded`);
* ``cubic`` — the cubic through the four boundary conditions (quadratic for ``free``);
* ``quintic`` — the minimum-jerk quintic with zero end accelerations.

For the polynomial families ``tau`` follows from Eq. (3): ``tau = m z0 (xdd + w^2 (x - x_p))``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..model.body import Body, LiftoffState
from ..model.lipm import capture_point, pelvis_state
from ..model.options import MIN_SWING_DURATION
from ..model.validation import InputError, check_choice, check_finite, check_positive
from . import kernels as K
from . import polynomial as P
from .bounded import bounded_swing
from .cost import FAMILIES, TORQUE_RTOL, TOUCHDOWN, peak_control, swing_cost
from .forced import control_history

__all__ = [
    "FAMILIES",
    "MIN_SWING_DURATION",
    "TOUCHDOWN",
    "SwingSolution",
    "peak_control",
    "solve_swing",
    "swing_cost",
]


@dataclass(frozen=True)
class SwingSolution:
    """Solution of one swing problem (all quantities SI).

    Attributes
    ----------
    body : Body
        Body parameters.
    liftoff : LiftoffState
        State at lift-off.
    duration : float
        Step duration T [s].
    landing : float
        Landing point x_land [m from the stance foot].
    trajectory_family : str
        ``"optimal"``, ``"cubic"`` or ``"quintic"``.
    touchdown_velocity : str
        ``"zero"`` or ``"free"``.
    cost : float
        J = int tau^2 dt [N^2 m^2 s]; ``inf`` when infeasible.
    peak_torque : float
        max |tau(t)| [N m].
    feasible : bool
        False only when a torque limit makes the landing unreachable in ``duration``.
    max_torque : float or None
        Torque limit used [N m].
    """

    body: Body
    liftoff: LiftoffState
    duration: float
    landing: float
    trajectory_family: str
    touchdown_velocity: str
    cost: float
    peak_torque: float
    feasible: bool
    max_torque: float | None = None
    landing_y: float = 0.0
    cost_x: float | None = None
    cost_y: float = 0.0
    _data: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.cost_x is None:
            object.__setattr__(self, "cost_x", self.cost)

    def _plane(self, plane: str):
        """The solution of one plane: ``self`` for ``"x"``, the frontal one for ``"y"``."""
        check_choice("plane", plane, ("x", "y"))
        if plane == "x":
            return self
        return self._data.get("y")

    # -- time histories -------------------------------------------------------------
    def _theta(self, t) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        return self.body.omega * np.clip(t, 0.0, self.duration)

    def _u_hat(self, th: np.ndarray) -> np.ndarray:
        d = self._data
        if "bounded" in d:
            return d["bounded"].control(th)
        lo = self.liftoff
        return control_history(
            th, self.body.omega * self.duration, lo.pelvis_position, d["nu0"],
            lo.swing_position, d["sig0"], self.landing, 0.0, 0.0,
            P.FAMILY_CODES[self.trajectory_family], self.touchdown_velocity == "free",
        )  # fmt: skip

    def torque(self, t, plane: str = "x") -> np.ndarray:
        """Swing torque tau(t) [N m] at times ``t`` [s] in ``[0, duration]``.

        ``plane="x"`` (default): flexion/extension, the sagittal torque; ``"y"``:
        abduction/adduction, the frontal one (zeros without lateral input). The same
        keyword selects the plane in :meth:`trajectory`, :meth:`pelvis` and
        :meth:`capture_point`.
        """
        if plane != "x":
            sol = self._plane(plane)
            return np.zeros(np.shape(t)) if sol is None else sol.torque(t)
        if not self.feasible:
            raise InputError("torque: the swing is infeasible under max_torque; no torque history")
        w = self.body.omega
        return self.body.torque_scale * w * w * self._u_hat(self._theta(t))

    def trajectory(self, t, plane: str = "x") -> tuple[np.ndarray, np.ndarray]:
        """Swing-foot position [m] and velocity [m/s] at times ``t`` [s] (``plane``: x or y)."""
        if plane != "x":
            sol = self._plane(plane)
            if sol is None:
                return np.zeros(np.shape(t)), np.zeros(np.shape(t))
            return sol.trajectory(t)
        if not self.feasible:
            raise InputError("trajectory: the swing is infeasible under max_torque")
        th = self._theta(t)
        w = self.body.omega
        d = self._data
        lo = self.liftoff
        if self.trajectory_family == "optimal" and "bounded" not in d:
            big = w * self.duration
            y, dy = K.unforced_array(th, lo.pelvis_position, d["nu0"], lo.swing_position, d["sig0"])
            a = d["lam1"] * math.sin(big) + d["lam2"] * math.cos(big)
            b = -d["lam1"] * math.cos(big) + d["lam2"] * math.sin(big)
            s, c = np.sin(th), np.cos(th)
            y = y + 0.5 * a * th * s + 0.5 * b * (s - th * c)
            dy = dy + 0.5 * a * (s + th * c) + 0.5 * b * th * s
            return y, w * dy
        if self.trajectory_family == "optimal":
            y, dy = d["bounded_path"](th)
            return y, w * dy
        big = w * self.duration
        coeffs = np.asarray(d["coeffs"])
        s = th / big
        y = np.polyval(coeffs[::-1], s)
        dcoef = (np.arange(1, len(coeffs)) * coeffs[1:])[::-1]
        return y, np.polyval(dcoef, s) / self.duration

    def pelvis(self, t, plane: str = "x") -> tuple[np.ndarray, np.ndarray]:
        """Pelvis position [m] and velocity [m/s] of the decoupled LIPM (seed Eq. 8)."""
        t = np.asarray(t, dtype=float)
        lo = self.liftoff.frontal() if self._plane(plane) is not self else self.liftoff
        return pelvis_state(t, lo.pelvis_position, lo.pelvis_velocity, self.body.omega)

    def capture_point(self, t, plane: str = "x") -> np.ndarray:
        """Instantaneous capture point xi(t) [m] (``plane``: x or y)."""
        lo = self.liftoff.frontal() if self._plane(plane) is not self else self.liftoff
        return capture_point(
            np.asarray(t, float), lo.pelvis_position, lo.pelvis_velocity, self.body.omega
        )

    def plot(self, num: int = 400):
        """Plot pelvis, capture point, swing foot and torque against time.

        Returns
        -------
        fig, axes : matplotlib Figure and array of two Axes
        """
        from ..plots.swing import plot_swing  # result objects plot lazily (matplotlib optional)

        return plot_swing(self, num=num)


def _resolve(body, liftoff, duration, landing, trajectory, touchdown_velocity, max_torque):
    if not isinstance(body, Body):
        raise InputError(f"body must be a lipsl.Body (got {type(body).__name__})")
    if not isinstance(liftoff, LiftoffState):
        raise InputError(f"liftoff must be a lipsl.LiftoffState (got {type(liftoff).__name__})")
    duration = float(check_positive("duration", duration))
    if duration < MIN_SWING_DURATION:
        raise InputError(f"duration must be at least {MIN_SWING_DURATION:g} s (got {duration!r})")
    check_choice("trajectory", trajectory, FAMILIES)
    check_choice("touchdown_velocity", touchdown_velocity, TOUCHDOWN)
    if landing is None:
        landing = float(
            capture_point(duration, liftoff.pelvis_position, liftoff.pelvis_velocity, body.omega)
        )
    else:
        landing = float(check_finite("landing", landing))
    if max_torque is not None:
        max_torque = float(check_positive("max_torque", max_torque))
    return duration, landing, max_torque


def solve_swing(
    body: Body,
    liftoff: LiftoffState,
    duration: float,
    landing: float | None = None,
    *,
    trajectory: str = "optimal",
    touchdown_velocity: str = "zero",
    max_torque: float | None = None,
    landing_y: float | None = None,
) -> SwingSolution:
    """Solve the swing problem in closed form, in both planes (seed Eq. 3 per plane).

    The frontal plane (the ``*_y`` fields of ``liftoff``, ``landing_y``) is an independent
    swing problem of the same duration with its own torque; ``cost`` is the sum
    ``J_x + J_y`` and ``peak_torque`` the larger of the two planes' peaks. Without lateral
    input the solution is the sagittal one. See :func:`_solve_plane` for the parameters;
    ``landing_y`` [m] defaults to the lateral capture point ``xi_y(T)``.
    """
    sol = _solve_plane(
        body, liftoff, duration, landing, trajectory=trajectory,
        touchdown_velocity=touchdown_velocity, max_torque=max_torque,
    )  # fmt: skip
    if not liftoff.lateral and (landing_y is None or landing_y == 0.0):
        return sol
    lat = _solve_plane(
        body, liftoff.frontal(), duration, landing_y, trajectory=trajectory,
        touchdown_velocity=touchdown_velocity, max_torque=max_torque,
    )  # fmt: skip
    feasible = sol.feasible and lat.feasible
    return SwingSolution(
        body=body,
        liftoff=liftoff,
        duration=sol.duration,
        landing=sol.landing,
        trajectory_family=trajectory,
        touchdown_velocity=touchdown_velocity,
        cost=sol.cost + lat.cost if feasible else math.inf,
        peak_torque=max(sol.peak_torque, lat.peak_torque) if feasible else math.nan,
        feasible=feasible,
        max_torque=sol.max_torque,
        landing_y=lat.landing,
        cost_x=sol.cost,
        cost_y=lat.cost,
        _data={**sol._data, "y": lat},
    )


def _solve_plane(
    body: Body,
    liftoff: LiftoffState,
    duration: float,
    landing: float | None = None,
    *,
    trajectory: str = "optimal",
    touchdown_velocity: str = "zero",
    max_torque: float | None = None,
) -> SwingSolution:
    """Solve the swing problem of one plane in closed form (the sagittal state of ``liftoff``).

    Parameters
    ----------
    body : Body
        Body parameters.
    liftoff : LiftoffState
        Pelvis and swing-foot state at lift-off.
    duration : float
        Step duration T [s].
    landing : float, optional
        Landing point [m from the stance foot]; default the capture point at touchdown,
        ``xi(T)`` (one-step capture, Pratt et al. 2006).
    trajectory : {"optimal", "cubic", "quintic"}
        Trajectory family.
    touchdown_velocity : {"zero", "free"}
        Swing-foot velocity condition at touchdown.
    max_torque : float, optional
        Torque bound [N m]. For ``optimal``: the true minimum of J under ``|tau| <= bound``.
        For the polynomial families the path is fixed by the boundary conditions, so the
        bound only decides feasibility.

    Returns
    -------
    SwingSolution
    """
    duration, landing, max_torque = _resolve(
        body, liftoff, duration, landing, trajectory, touchdown_velocity, max_torque
    )
    w = body.omega
    big = w * duration
    nu0 = liftoff.pelvis_velocity / w
    sig0 = liftoff.swing_velocity / w
    x0, s0 = liftoff.pelvis_position, liftoff.swing_position
    free = touchdown_velocity == "free"
    scale_cost = body.torque_scale**2 * w**3
    scale_tau = body.torque_scale * w * w
    data: dict[str, Any] = {"nu0": nu0, "sig0": sig0}
    common = dict(
        body=body,
        liftoff=liftoff,
        duration=duration,
        landing=landing,
        trajectory_family=trajectory,
        touchdown_velocity=touchdown_velocity,
        max_torque=max_torque,
    )
    if trajectory == "optimal":
        y, dy = K.unforced(big, x0, nu0, s0, sig0)
        d1, d2 = landing - y, -dy
        lam1, lam2, jhat = K.multipliers(big, d1, d2, free)
        peak = K.sinusoid_peak(lam1, lam2, big) * scale_tau
        data.update(lam1=lam1, lam2=lam2)
        if max_torque is None or peak <= max_torque:
            return SwingSolution(
                cost=jhat * scale_cost, peak_torque=peak, feasible=True, _data=data, **common
            )

        res = bounded_swing(
            big, (d1, d2) if not free else (d1,), max_torque / scale_tau, touchdown_velocity
        )
        if not res.feasible:
            return SwingSolution(
                cost=math.inf, peak_torque=math.nan, feasible=False, _data=data, **common
            )
        data["bounded"] = res
        data["bounded_path"] = _bounded_path(res, x0, nu0, s0, sig0)
        return SwingSolution(
            cost=res.cost * scale_cost,
            peak_torque=res.peak * scale_tau,
            feasible=True,
            _data=data,
            **common,
        )
    code = P.FAMILY_CODES[trajectory]
    n = P.polynomial_order(code, free)
    coeffs = P.polynomial_coefficients(big, s0, sig0, landing, 0.0, code, free)
    data["coeffs"] = list(coeffs[:n])
    jhat = P.polynomial_cost(big, x0, nu0, coeffs, n)
    sol = SwingSolution(
        cost=jhat * scale_cost, peak_torque=0.0, feasible=True, _data=data, **common
    )
    peak = _sampled_peak(sol)
    feasible = max_torque is None or peak <= max_torque * (1 + TORQUE_RTOL)
    return SwingSolution(
        cost=jhat * scale_cost if feasible else math.inf,
        peak_torque=peak,
        feasible=feasible,
        _data=data,
        **common,
    )


def _sampled_peak(sol: SwingSolution) -> float:
    """Peak |tau| [N m] of a polynomial-family swing (see :func:`peak_control`)."""
    w = sol.body.omega
    lo = sol.liftoff
    u = peak_control(
        w * sol.duration,
        lo.pelvis_position,
        sol._data["nu0"],
        lo.swing_position,
        sol._data["sig0"],
        sol.landing,
        family=sol.trajectory_family,
        touchdown=sol.touchdown_velocity,
    )
    return float(u) * sol.body.torque_scale * w * w


def _bounded_path(res, x0, nu0, s0, sig0):
    """Swing-foot path under the bounded control: free response + closed-form forced response."""

    def path(th):
        th = np.asarray(th, dtype=float)
        y, dy = K.unforced_array(th, x0, nu0, s0, sig0)
        fy, fdy = res.response(th)
        return y + fy, dy + fdy

    return path
