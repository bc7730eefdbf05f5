r"""Plausibility of a predicted step: the warnings a reviewer would raise (issue 18).

The LIPSL model keeps the pelvis at the constant height ``z0`` on telescopic legs, so it
answers every push, also with steps that no person can take (``v0 = 3 m/s``: a 5 m step).
Every result of :func:`lipsl.predict` therefore carries ``warnings``, one line each, for a
step (or a plan's step ``k``) that

1. lands beyond the leg's reach: at touchdown the swing leg, from the pelvis (height ``z0``
   over ``(x_p(T), y_p(T))``) to the landing point, would be longer than the reach ``L``;
2. leaves the stance leg beyond its reach at touchdown (the pelvis has moved more than
   ``sqrt(L^2 - z0^2)`` from the stance foot);
3. is longer than people take: ``|step_length|`` above the standing height ``H`` (maximal
   steps from standing, as maximal-step-length tests measure them, are shorter; see
   docs/references.md);
4. starts from a lift-off state already out of reach (the stance or the swing leg at
   lift-off longer than ``L``);
5. crosses the legs (frontal plane, no ``min_step_width``): a right swing foot landing to the
   left of the stance foot, or a left one to its right.

A step at the edge of the duration interval is not repeated here (``active_constraints``
names it). The reach ``L`` is ``max_leg_length`` when given (it is then also a constraint of
the point-foot step, :func:`lipsl.step.core.leg_window`), else ``0.643 H``: hip to ankle
(thigh 0.245 H + shank 0.246 H) plus the foot length (0.152 H), Winter (2009) Fig. 4.1 after
Drillis & Contini (1966), the farthest any contact point of a straight leg lies from the
hip (:data:`lipsl.model.anthropometry.LEG_REACH_FRACTION`). Since the LIPM's leg at
touchdown is always longer than ``z0 = 0.530 H`` (any step off the pelvis's vertical), the
hip height itself would flag every step; the reach above flags only legs no person has.
``H`` is ``body_height`` when given, else ``z0 / 0.530``.

The pelvis follows the LIPM about each stance foot (with a waist pull still acting,
:func:`lipsl.model.perturbation.forced_pelvis_hat`): one compiled kernel,
:func:`step_legs`. For a batch the checks are array expressions and the words are written
only when asked for (:class:`LazyWarnings`); :class:`lipsl.Prediction` runs :func:`assess`
itself only when its ``warnings`` are first read.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..model import anthropometry
from ..model.compiled import broadcast_call, njit
from ..model.perturbation import forced_pelvis_hat
from .liftoff_states import LiftoffStates

__all__ = ["LazyWarnings", "assess", "step_legs"]

_HIP = anthropometry.TABLES["winter"].hip_height_fraction
#: Warning codes (bits) of one step.
LIFT_STANCE, LIFT_SWING, REACH, STANCE, LONG, CROSS = 1, 2, 4, 8, 16, 32
#: Relative slack of the reach test (a binding ``max_leg_length`` is not a warning).
_RTOL = 1e-9
#: Lateral distance [m] beyond which a landing on the wrong side is a crossover.
_CROSS_TOL = 1e-9
_NONE: tuple[str, ...] = ()


@njit
def step_legs(theta, x0, nu0, y0, nuy0, sx, sy, ax, ay, theta_r, land_x, land_y, z0):
    """The legs of one step, relative to its stance foot (all lengths [m]).

    Parameters: duration ``theta = omega0 T``; pelvis ``(x0, nu0 = v0/omega0)`` and
    ``(y0, nuy0)`` at lift-off; swing-foot lift-off position ``(sx, sy)``; a pull as lengths
    ``ax, ay = F / (M omega0^2)`` acting for ``theta_r = omega0 D_r`` after lift-off;
    landing point ``(land_x, land_y)``; pelvis height ``z0``.

    Returns ``(xp, dxp, yp, dyp, lift_stance, lift_swing, td_swing, td_stance)``: the pelvis
    at touchdown and ``d/dtheta`` of it, the stance and swing legs at lift-off (pelvis to
    each foot, ``z0`` included) and the swing and stance legs at touchdown.
    """
    xp, dxp = forced_pelvis_hat(theta, x0, nu0, ax, theta_r)
    yp, dyp = forced_pelvis_hat(theta, y0, nuy0, ay, theta_r)
    lift_stance = math.hypot(math.hypot(x0, y0), z0)
    lift_swing = math.hypot(math.hypot(x0 - sx, y0 - sy), z0)
    td_swing = math.hypot(math.hypot(land_x - xp, land_y - yp), z0)
    td_stance = math.hypot(math.hypot(xp, yp), z0)
    return xp, dxp, yp, dyp, lift_stance, lift_swing, td_swing, td_stance


@njit
def _legs_loop(th, x0, nu0, y0, nuy0, sx, sy, ax, ay, tr, lx, ly, z0, o1, o2, o3, o4):
    for i in range(th.size):
        r = step_legs(th[i], x0[i], nu0[i], y0[i], nuy0[i], sx[i], sy[i], ax[i], ay[i], tr[i],
                      lx[i], ly[i], z0[i])  # fmt: skip
        o1[i], o2[i], o3[i], o4[i] = r[4], r[5], r[6], r[7]


def _codes(v: dict) -> Any:
    """The warning bits of one-step answers (floats or arrays: one expression for both)."""
    over = v["reach"] * (1.0 + _RTOL)
    cross = v["side"] * v["land_y"] < -_CROSS_TOL
    if v["min_step_width"] is not None:
        cross = cross & False
    return (
        (v["lift_stance"] > over) * LIFT_STANCE
        + (v["lift_swing"] > over) * LIFT_SWING
        + (v["td_swing"] > over) * REACH
        + (v["td_stance"] > over) * STANCE
        + (abs(v["land_x"]) > v["height"]) * LONG
        + cross * CROSS
    )


def _span(length: float, z0: float) -> float:
    return math.sqrt(max(length * length - z0 * z0, 0.0))


def _source(v: dict) -> str:
    """Where the reach comes from, in words (no semicolon: CSV cells join lines with it)."""
    if v["reach_given"]:
        return "max_leg_length"
    derived = " = z0 / 0.530" if not v["height_given"] else ""
    return (
        f"0.643 H with H = {v['height']:.3g} m{derived}: hip to ankle plus the foot length, "
        "Winter 2009"
    )


def _step_texts(code: int, v: dict, prefix: str = "") -> list[str]:
    """The warning lines of one step's code, with its numbers (``v``: floats)."""
    out = []
    z0, reach = v["z0"], v["reach"]
    beyond = f"beyond the reach of {reach:.4g} m ({_source(v)})" if code & 15 else ""
    if code & LIFT_STANCE:
        out.append(
            f"the lift-off state is out of the leg's reach: with the pelvis "
            f"{_span(v['lift_stance'], z0):.3g} m from the stance foot and {z0:.4g} m high, "
            f"the stance leg would be {v['lift_stance']:.4g} m long, {beyond}"
        )
    if code & LIFT_SWING:
        out.append(
            f"the lift-off state is out of the leg's reach: the swing foot lies "
            f"{_span(v['lift_swing'], z0):.3g} m from the pelvis horizontally, a leg of "
            f"{v['lift_swing']:.4g} m, {beyond}"
        )
    if code & REACH:
        hint = "" if v["reach_given"] else ", which max_leg_length makes a constraint"
        out.append(
            f"{prefix}the landing is beyond the leg's reach: at touchdown the swing leg, "
            f"from the pelvis ({z0:.4g} m high) to the landing point "
            f"{_span(v['td_swing'], z0):.3g} m away from it horizontally, would be "
            f"{v['td_swing']:.4g} m long, {beyond}{hint}"
        )
    if code & STANCE:
        out.append(
            f"{prefix}the stance leg is beyond its reach at touchdown: the pelvis is "
            f"{_span(v['td_stance'], z0):.3g} m from the stance foot, a leg of "
            f"{v['td_stance']:.4g} m, {beyond}"
        )
    if code & LONG:
        out.append(
            f"{prefix}the step is longer than people take: step length {v['land_x']:+.3g} m, "
            f"more than the standing height {v['height']:.3g} m (maximal steps from standing, "
            "as maximal-step-length tests measure them, are shorter: Medell & Alexander 2000)"
        )
    if code & CROSS:
        side, other = ("right", "left") if v["side"] < 0 else ("left", "right")
        out.append(
            f"{prefix}crossover step: the {side} swing foot lands {abs(v['land_y']):.3g} m to "
            f"the {other} of the stance foot, so the legs cross (min_step_width forbids it)"
        )
    return out


def _case_values(inputs: dict, fields: dict, extras: dict) -> dict[str, Any]:
    """Everything the checks read, as floats (one case) or arrays that broadcast.

    Written with operators only (``/``, ``*``, ``**``), which serve floats and arrays alike.
    """
    z0, g = inputs["pelvis_height"], inputs["gravity"]
    w = (g / z0) ** 0.5
    h_given = inputs.get("body_height") is not None
    height = inputs["body_height"] if h_given else z0 / _HIP
    l_given = inputs.get("max_leg_length") is not None
    reach = inputs["max_leg_length"] if l_given else anthropometry.leg_reach(height)
    lift = extras.get("liftoff_state")
    ax = ay = residual = 0.0
    if lift is None:
        x0, v0 = inputs["x0"], inputs["v0"]
        y0, vy0 = inputs.get("y0", 0.0), inputs.get("vy0", 0.0)
    else:
        x0, v0, y0, vy0, residual = (
            _from_dicts(lift, k) for k in ("x0", "v0", "y0", "vy0", "pull_residual")
        )
        acc = w * w * inputs["body_mass"]
        ax = inputs.get("pull_force", 0.0) / acc
        fy = inputs.get("pull_force_y")
        ay = 0.0 if fy is None else fy / acc
    side = 1.0 if inputs.get("swing_side") == "left" else -1.0
    return {
        "w": w, "z0": z0, "height": height, "height_given": h_given, "reach": reach,
        "reach_given": l_given, "x0": x0, "nu0": v0 / w, "y0": y0, "nuy0": vy0 / w,
        "sx": inputs["swing_x0"], "sy": inputs.get("swing_y0", 0.0), "ax": ax, "ay": ay,
        "theta_r": w * residual, "side": side, "min_step_width": inputs.get("min_step_width"),
        "theta": w * fields["step_duration"], "land_x": fields["step_position"],
        "land_y": fields["step_position_y"],
    }  # fmt: skip


def _from_dicts(lift, key):
    if isinstance(lift, dict):
        return float(lift.get(key, 0.0))
    if isinstance(lift, LiftoffStates):  # a batch's columns (no dictionary per case)
        return lift.column(key)
    return np.array([d.get(key, 0.0) for d in lift.reshape(-1)], dtype=float).reshape(lift.shape)


_KERNEL_ARGS = ("theta", "x0", "nu0", "y0", "nuy0", "sx", "sy", "ax", "ay", "theta_r",
                "land_x", "land_y", "z0")  # fmt: skip
_LEGS = ("lift_stance", "lift_swing", "td_swing", "td_stance")


def assess(inputs: dict, fields: dict, extras: dict):
    """The warnings of a result: a tuple of lines (one case) or :class:`LazyWarnings`.

    Parameters
    ----------
    inputs : dict
        The resolved inputs of :func:`lipsl.predict` (``Prediction.inputs``).
    fields : dict
        The result fields (``step_duration`` [s], ``step_position``, ``step_position_y`` [m]).
    extras : dict
        The extension extras (``liftoff_state`` of a pull, ``steps`` of a plan).
    """
    v = _case_values(inputs, fields, extras)
    steps = extras.get("steps")
    if np.ndim(fields["step_duration"]) == 0:
        if steps is not None and len(steps) > 1:
            return tuple(_plan_texts(v, steps))
        v.update(zip(_LEGS, step_legs(*(v[k] for k in _KERNEL_ARGS))[4:], strict=True))
        code = int(_codes(v))
        return tuple(_step_texts(code, v)) if code else _NONE
    shape = np.shape(fields["step_duration"])
    v.update(zip(_LEGS, broadcast_call(_legs_loop, 4, [v[k] for k in _KERNEL_ARGS]), strict=True))
    codes = np.broadcast_to(_codes(v), shape)
    plans = None
    if steps is not None:
        many = [i for i, st in enumerate(steps.reshape(-1)) if st is not None and len(st) > 1]
        if many:
            plans = np.full(int(np.prod(shape)), None, dtype=object)
            for i in many:
                one = _pick(v, np.unravel_index(i, shape), shape)
                plans[i] = tuple(_plan_texts(one, steps.reshape(-1)[i]))
            plans = plans.reshape(shape)
    return LazyWarnings(codes, v, plans)


def _plain(x):
    """A float for a 0-d array or numpy scalar, else the value itself."""
    return float(x) if isinstance(x, np.ndarray | np.floating) else x


def _pick(v: dict, index, shape) -> dict:
    """The floats of one case of the broadcast values ``v``."""
    return {
        k: (float(np.broadcast_to(x, shape)[index]) if isinstance(x, np.ndarray) and x.ndim
            else _plain(x))
        for k, x in v.items()
    }  # fmt: skip


def _plan_texts(v: dict, steps: list[dict]) -> list[str]:
    """The warning lines of a plan: every step's legs, the pelvis carried from step to step."""
    w, z0 = v["w"], v["z0"]
    x, nu, y, nuy, tr = v["x0"], v["nu0"], v["y0"], v["nuy0"], v["theta_r"]
    stance_x = stance_y = 0.0
    side = v["side"]
    out: list[str] = []
    for k, st in enumerate(steps, 1):
        theta = w * st["step_duration"]
        px, py = st["step_position"], st.get("step_position_y", 0.0)
        lx, ly = px - stance_x, py - stance_y
        r = step_legs(theta, x, nu, y, nuy, v["sx"], v["sy"], v["ax"], v["ay"], tr, lx, ly, z0)
        one = dict(v, lift_stance=r[4], lift_swing=r[5], td_swing=r[6], td_stance=r[7])
        one.update(land_x=lx, land_y=ly, side=side)
        code = int(_codes(one))
        if k > 1:  # a later swing lifts off where the last touchdown left the legs
            code &= ~(LIFT_STANCE | LIFT_SWING)
        out += _step_texts(code, one, f"step {k}: ")
        x, nu, y, nuy = r[0] - lx, r[1], r[2] - ly, r[3]
        tr = max(tr - theta, 0.0)
        stance_x, stance_y, side = px, py, -side
    return out


class LazyWarnings:
    """The warnings of a batch, written out when first asked for (see the module notes).

    Holds the warning codes, the numbers the lines quote and the lines of multi-step plans;
    :meth:`texts` gives the object array of tuples that ``Prediction.warnings`` shows.
    """

    def __init__(self, codes: np.ndarray, values: dict, plans: np.ndarray | None):
        self.codes = codes
        self.values = values
        self.plans = plans

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the batch."""
        return self.codes.shape

    def __getitem__(self, index):
        """The warnings of the cases ``index``: a tuple for one case, else lazy again."""
        codes = self.codes[index]
        plans = None if self.plans is None else self.plans[index]
        if np.ndim(codes) == 0:
            if plans is not None:
                return plans
            return tuple(_step_texts(int(codes), _pick(self.values, index, self.shape)))
        values = {
            k: (np.broadcast_to(x, self.shape)[index] if isinstance(x, np.ndarray) and x.ndim
                else x)
            for k, x in self.values.items()
        }  # fmt: skip
        return LazyWarnings(codes, values, plans)

    def texts(self) -> np.ndarray:
        """Object array of tuples of lines, one per case (a shared empty tuple where none)."""
        out = np.empty(self.shape, dtype=object)
        out.fill(_NONE)
        flat = out.reshape(-1)
        codes = np.asarray(self.codes).reshape(-1)
        plans = None if self.plans is None else self.plans.reshape(-1)
        todo = np.flatnonzero(codes)
        if plans is not None:
            todo = np.union1d(todo, [i for i, p in enumerate(plans) if p is not None])
        if not todo.size:
            return out
        todo = todo.astype(np.int64)
        where = np.unravel_index(todo, self.shape)
        cols = {
            k: np.broadcast_to(x, self.shape)[where].tolist()
            for k, x in self.values.items()
            if isinstance(x, np.ndarray) and x.ndim
        }
        fixed = {k: _plain(x) for k, x in self.values.items() if k not in cols}
        for j, i in enumerate(todo.tolist()):
            if plans is not None and plans[i] is not None:
                flat[i] = plans[i]
                continue
            one = dict(fixed, **{k: c[j] for k, c in cols.items()})
            flat[i] = tuple(_step_texts(int(codes[i]), one))
        return out
