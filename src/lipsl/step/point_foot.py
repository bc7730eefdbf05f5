"""A batch of point-foot steps: the compiled core in threads, then names and reasons.

:func:`solve_batch` runs :func:`lipsl.step.core.solve_block` over fixed blocks of cases in
threads (the answer of every case is the one it gets alone, bit for bit, whatever the
thread count), turns the status and constraint codes into the result fields of
:class:`lipsl.Prediction` (names of the binding constraints, reasons in words), and hands
the cases whose optimum exceeds ``max_torque`` to the torque-limited solver.
"""

from __future__ import annotations

import math
import threading

import numpy as np

from ..model.compiled import BLOCK, run_blocks
from ..swing.cost import TORQUE_RTOL
from ..swing.polynomial import FAMILY_CODES
from .capture_cost import NPARAM, capture_table
from .core import (
    ACTIVE_RTOL,
    BIT,
    CONSTRAINTS,
    NO_STEP_TOLERANCE,
    NOUT,
    STATUS,
    leg_window,
    solve_block,
    solve_case,
)
from .search import GRID_STEP, THETA_MAX

__all__ = [
    "INPUT_COLUMNS",
    "NO_STEP_TOLERANCE",
    "active_names",
    "reason_for",
    "solve_batch",
    "solve_single",
]

#: The input columns of the core, in its order, with their defaults.
INPUT_COLUMNS = {
    "x0": 0.0,
    "v0": 0.0,
    "swing_x0": 0.0,
    "swing_v0": 0.0,
    "capture_offset": 0.0,
    "y0": 0.0,
    "vy0": 0.0,
    "swing_y0": 0.0,
    "swing_vy0": 0.0,
    "capture_offset_y": 0.0,
    "pelvis_height": None,
    "foot_mass": None,
    "gravity": None,
    "min_duration": None,
    "max_duration": None,
    "max_step_length": math.inf,
    "min_step_width": math.nan,
    "max_step_width": math.inf,
    "max_leg_length": math.inf,
    "side": -1.0,
}
_NAMES = tuple(
    tuple(n for b, n in enumerate(CONSTRAINTS) if code >> b & 1)
    for code in range(1 << len(CONSTRAINTS))
)


def active_names(code: int) -> tuple[str, ...]:
    """Names of the constraints in an active-constraint code (bits of ``CONSTRAINTS``)."""
    return _NAMES[code]


def _column(a: dict, name: str, shape) -> np.ndarray:
    value = a.get(name, INPUT_COLUMNS[name])
    arr = np.asarray(value, dtype=float)
    if arr.size == 1:
        return arr.reshape(1)
    if arr.shape != shape:
        arr = np.broadcast_to(arr, shape)
    return np.ascontiguousarray(arr).reshape(-1)


def run_core(a: dict, family: str, touchdown: str) -> tuple[np.ndarray, np.ndarray, tuple]:
    """The compiled core over the broadcast inputs ``a``: ``(out, status, shape)``."""
    shape = np.broadcast_shapes(*(np.shape(v) for v in a.values()))
    n = math.prod(shape)
    cols = tuple(_column(a, name, shape) for name in INPUT_COLUMNS)
    out = np.empty((NOUT, n))
    status = np.empty((2, n), dtype=np.int64)
    tab = capture_table()
    code, free = FAMILY_CODES[family], touchdown == "free"
    run_blocks(lambda s, e: solve_block(cols, s, e, code, free, tab, out, status), n, BLOCK)
    return out, status, shape


def reason_for(status: int, bits: int, case: dict, theta_lo: float, theta_hi: float, w: float):
    """The reason in words of a case that needs no step or has none feasible (else None)."""
    if status == STATUS["no_step"]:
        xi = case["x0"] + case["v0"] / w
        xi_y = case.get("y0", 0.0) + case.get("vy0", 0.0) / w
        where = f"xi0 = {xi:.3g} m" if xi_y == 0 else f"xi0 = ({xi:.3g}, {xi_y:.3g}) m"
        return f"no step needed: the capture point at lift-off lies on the stance foot ({where})"
    if status == STATUS["overflow"]:
        return (
            "the swing cost leaves the float range at every duration in "
            f"[{theta_lo / w:.6g}, {theta_hi / w:.6g}] s (omega0 * min_duration = "
            f"{w * case['min_duration']:.4g}); shorten min_duration"
        )
    if status != STATUS["infeasible"]:
        return None
    parts = []
    t_min = case["min_duration"]
    xi = case["x0"] + case["v0"] / w
    if bits & BIT["max_step_length"]:
        reach = abs(xi * math.exp(w * t_min) + case.get("capture_offset", 0.0))
        parts.append(
            f"max_step_length: even the shortest step (min_duration = {t_min:.6g} s) "
            f"lands {reach:.4g} m from the stance foot, beyond max_step_length = "
            f"{case['max_step_length']:.6g} m"
        )
    xi_y = case.get("y0", 0.0) + case.get("vy0", 0.0) / w
    side = "left" if case.get("side", -1.0) > 0 else "right"
    if bits & BIT["min_step_width"]:
        wmin = case["min_step_width"]
        rule = f"y >= {wmin:.6g}" if side == "left" else f"y <= {-wmin:.6g}"
        stance = xi_y >= 0 if side == "right" else xi_y <= 0
        where = "on the stance side" if stance else "too close to the stance foot"
        parts.append(
            f"min_step_width: the lateral capture point (xi0_y = {xi_y:.3g} m) is {where}; "
            f"a {side} swing foot must land at {rule} m without crossing the stance leg, and "
            "one step of a point foot lands on the capture point, so one step cannot capture "
            "(several steps, each by the other foot, are needed)"
        )
    if bits & BIT["max_step_width"]:
        parts.append(
            f"max_step_width: the lateral landing point leaves |y| <= "
            f"{case['max_step_width']:.6g} m at every admissible duration"
        )
    if bits & BIT["max_leg_length"]:
        parts.append(_leg_reason(case, w))
    if not parts:
        parts.append("no duration satisfies every constraint")
    return "; ".join(parts)


def solve_batch(
    a: dict[str, np.ndarray], family: str, touchdown: str, torque_limited=None
) -> dict[str, np.ndarray]:
    """Solve every case of the broadcast input arrays ``a`` (see :func:`lipsl.predict`).

    ``a`` holds the :data:`INPUT_COLUMNS` (missing ones take their defaults) and optionally
    ``max_torque``. ``torque_limited(cases, theta_lo, theta_hi, family, touchdown)`` solves
    the cases whose optimum exceeds ``a["max_torque"]``, all in one call (the caller passes
    :func:`lipsl.recovery.torque_limit.torque_limited_step`; required with ``max_torque``).
    """
    out, status, shape = run_core(a, family, touchdown)
    code, bits = status
    flat = {k: np.broadcast_to(np.asarray(v, dtype=float), shape).reshape(-1) for k, v in a.items()}
    reason = np.full(code.size, None, dtype=object)
    if "max_torque" in a:
        if torque_limited is None:
            raise ValueError("solve_batch: max_torque needs the torque_limited solver")
        _torque_limit(flat, out, code, bits, reason, family, touchdown, torque_limited)
    for i in np.flatnonzero((code != STATUS["ok"]) & (reason == None)):  # noqa: E711
        case = {k: float(v[i]) for k, v in flat.items()}
        reason[i] = reason_for(int(code[i]), int(bits[i]), case, out[0, i], out[1, i], out[8, i])
    pos_x, pos_y, cost_x, cost_y = out[3], out[4], out[5], out[6]
    fields = {
        "step_duration": out[2],
        "step_position": pos_x,
        "cost": cost_x + cost_y,
        "peak_torque": out[7],
        "capture_point_at_touchdown": out[9],
        "feasible": (code == STATUS["ok"]) | (code == STATUS["no_step"]),
        "step_needed": code != STATUS["no_step"],
        "active_constraints": _NAME_ARRAY[bits],
        "reason": reason,
        "step_position_y": pos_y,
        "capture_point_at_touchdown_y": out[10],
        "cost_x": cost_x,
        "cost_y": cost_y,
    }
    return {k: np.reshape(v, shape) for k, v in fields.items()}


_NAME_ARRAY = np.empty(len(_NAMES), dtype=object)
_NAME_ARRAY[:] = _NAMES


def _torque_limit(flat, out, code, bits, reason, family, touchdown, solver):
    """Cases whose optimum exceeds ``max_torque``: one call of the torque-limited search.

    ``solver(cases, theta_lo, theta_hi, family, touchdown)`` takes 1-d arrays of the cases
    and returns a dict of arrays (:func:`lipsl.recovery.torque_limit.torque_limited_step`).
    """
    tau = flat["max_torque"]
    over = np.flatnonzero((code == STATUS["ok"]) & (out[7] > tau * (1 + TORQUE_RTOL)))
    if over.size == 0:
        return
    sub = {k: v[over] for k, v in flat.items()}
    res = solver(sub, out[0, over], out[1, over], family, touchdown)
    rows = ((2, "duration"), (3, "x_land"), (4, "y_land"), (5, "cost_x"), (6, "cost_y"))
    for row, key in (*rows, (7, "peak"), (9, "xi_x"), (10, "xi_y")):
        out[row, over] = res[key]
    for k, i in enumerate(over):
        bits[i] = BIT["max_torque"]
        w, lo, hi = out[8, i], out[0, i], out[1, i]
        if not res["feasible"][k]:
            code[i] = STATUS["infeasible"]
            reason[i] = (
                f"max_torque: no duration in [{lo / w:.6g}, {hi / w:.6g}] s reaches "
                f"the capture point with |tau| <= {tau[i]:.6g} N m"
            )
            continue
        case = {key: float(v[i]) for key, v in flat.items()}
        bits[i] |= _bound_bits(case, w * res["duration"][k], w)


def _bound_bits(case: dict, theta: float, w: float) -> int:
    """Duration and step-length bits of a sagittal step of ``theta`` (torque-limited cases)."""
    bits = 0
    if abs(theta - w * case["min_duration"]) <= ACTIVE_RTOL * w * case["min_duration"]:
        bits |= BIT["min_duration"]
    xi = abs(case["x0"] + case["v0"] / w)
    lmax = case.get("max_step_length", math.inf)
    t_len = math.log(lmax / xi) if math.isfinite(lmax) else math.inf
    leg_lo, leg_hi = _leg_bounds(case, w)  # (-inf, inf) without max_leg_length: never binds
    if math.isfinite(leg_lo) and abs(theta - leg_lo) <= ACTIVE_RTOL * max(abs(leg_lo), 1e-300):
        bits |= BIT["max_leg_length"]
    if math.isfinite(t_len) and abs(theta - t_len) <= ACTIVE_RTOL * max(abs(t_len), 1e-300):
        bits |= BIT["max_step_length"]
    elif math.isfinite(leg_hi) and abs(theta - leg_hi) <= ACTIVE_RTOL * max(abs(leg_hi), 1e-300):
        bits |= BIT["max_leg_length"]
    elif abs(theta - w * case["max_duration"]) <= ACTIVE_RTOL * w * case["max_duration"]:
        bits |= BIT["max_duration"]
    return bits


def _leg_bounds(case: dict, w: float) -> tuple[float, float]:
    """The ``max_leg_length`` window of ``Theta`` of a case (``(-inf, inf)`` when not set)."""
    lmax = case.get("max_leg_length", math.inf)
    if not math.isfinite(lmax):
        return -math.inf, math.inf
    z0 = case["pelvis_height"]
    nu, nu_y = case["v0"] / w, case.get("vy0", 0.0) / w
    x0, y0 = case["x0"], case.get("y0", 0.0)
    return leg_window(x0 + nu, x0 - nu, y0 + nu_y, y0 - nu_y, (lmax - z0) * (lmax + z0))


def _leg_reason(case: dict, w: float) -> str:
    """Why no duration lands within ``max_leg_length`` (the shortest leg over the bounds)."""
    lmax, z0 = case["max_leg_length"], case["pelvis_height"]
    t_min, t_max = case["min_duration"], case["max_duration"]
    if lmax <= z0:
        return (
            f"max_leg_length: {lmax:.6g} m is not longer than the pelvis height z0 = "
            f"{z0:.6g} m, so no landing point is within reach"
        )
    nu, nu_y = case["v0"] / w, case.get("vy0", 0.0) / w
    x0, y0 = case["x0"], case.get("y0", 0.0)
    xi2 = (x0 + nu) ** 2 + (y0 + nu_y) ** 2
    eta2 = (x0 - nu) ** 2 + (y0 - nu_y) ** 2
    dot = (x0 + nu) * (x0 - nu) + (y0 + nu_y) * (y0 - nu_y)
    # |nu_p|^2 = (xi2 u - 2 dot + eta2 / u) / 4 is least at u = sqrt(eta2 / xi2), u = e^2Theta
    u_lo, u_hi = math.exp(2 * w * t_min), math.exp(min(2 * w * t_max, 700.0))
    u = min(max(math.sqrt(eta2 / xi2), u_lo), u_hi)
    span2 = max((xi2 * u - 2 * dot + eta2 / u) / 4, 0.0)
    shortest = math.sqrt(span2 + z0 * z0)
    lo, hi = _leg_bounds(case, w)
    where = ""
    if lo <= hi and hi > 0.0:
        where = f"; within reach only for durations in [{max(lo, 0.0) / w:.4g}, {hi / w:.4g}] s"
    return (
        f"max_leg_length: at every duration in [{t_min:.6g}, {t_max:.6g}] s the leg from the "
        f"pelvis (height {z0:.4g} m) to the landing point would be longer than "
        f"max_leg_length = {lmax:.6g} m (the shortest, {shortest:.4g} m, at T = "
        f"{0.5 * math.log(u) / w:.4g} s){where}"
    )


def solve_single(sagittal, lateral, side, body, bounds, legs, family: str, touchdown: str):
    """One point-foot case from its validated option groups (Python floats).

    The same compiled :func:`lipsl.step.core.solve_case` as every case of a batch. Returns
    the result fields ``step_duration, step_position, cost, peak_torque,
    capture_point_at_touchdown, feasible, step_needed, active_constraints, reason,
    step_position_y, capture_point_at_touchdown_y, cost_x, cost_y`` (``SINGLE_FIELDS`` of
    :mod:`lipsl.recovery.multistep_batch`; :func:`lipsl.predict` adds the gait vocabulary
    and the warnings).
    """
    inf, nan = math.inf, math.nan
    limits = (
        inf if legs.max_step_length is None else legs.max_step_length,
        nan if legs.min_step_width is None else legs.min_step_width,
        inf if legs.max_step_width is None else legs.max_step_width,
        inf if legs.max_leg_length is None else legs.max_leg_length,
    )
    r = solve_case(
        sagittal.values,
        lateral.values,
        (body.pelvis_height, body.foot_mass, body.gravity),
        (bounds.min_duration, bounds.max_duration),
        limits,
        side,
        FAMILY_CODES[family],
        touchdown == "free",
        capture_table(),
        *_scratch(),
    )
    status, bits = r[0], r[1]
    reason = None
    if status != STATUS["ok"]:
        case = dict(zip(sagittal.names, sagittal.values, strict=True))
        case.update(zip(lateral.names, lateral.values, strict=True))
        case.update(min_duration=bounds.min_duration, side=side)
        case.update(max_step_length=limits[0], min_step_width=limits[1])
        case.update(max_step_width=limits[2], max_leg_length=limits[3])
        case.update(pelvis_height=body.pelvis_height, max_duration=bounds.max_duration)
        reason = reason_for(status, bits, case, r[2], r[3], r[10])
    feasible = status <= STATUS["no_step"]
    return (r[4], r[5], r[7] + r[8], r[9], r[11], feasible, status != STATUS["no_step"],
            _NAMES[bits], reason, r[6], r[12], r[7], r[8])  # fmt: skip


_LOCAL = threading.local()


def _scratch() -> tuple[np.ndarray, np.ndarray]:
    """Scratch arrays of :func:`solve_case` for the calling thread (parameters, grid)."""
    try:
        return _LOCAL.scratch
    except AttributeError:
        _LOCAL.scratch = (np.empty(NPARAM), np.empty(int(THETA_MAX / GRID_STEP) + 2))
        return _LOCAL.scratch
