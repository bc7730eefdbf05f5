"""One step with a finite foot and/or a waist pull, in both planes: the batch behind predict.

:func:`solve_foot` turns the broadcast inputs of :func:`lipsl.predict` (a finite foot
``cop_front``/``cop_back``/``cop_medial``/``cop_lateral``, a pull ``pull_force``/
``pull_force_y``, the lateral state and limits) into the case arrays of
:func:`lipsl.recovery.finite_foot.solve_steps` (the compiled solver of one case, run over the
batch), then into the result fields of :class:`lipsl.Prediction` and the extras: per plane the
landing offset from the capture point, where the landing lies in the region and the region's
bounds; the lift-off state a pull gives.
"""

from __future__ import annotations

import math
import threading

import numpy as np

from ..model.compiled import run_blocks
from ..model.perturbation import pull_liftoff, pull_liftoff_hat
from ..step.capture_cost import capture_table
from ..step.core import CONSTRAINTS
from . import finite_foot as F
from .foot_reasons import COL as _COL
from .foot_reasons import reason as _reason
from .foot_reasons import reasons as _reasons
from .liftoff_states import KEYS, KEYS_3D, LiftoffStates

__all__ = ["solve_foot", "solve_foot_single"]

_NAMES = np.empty(1 << len(CONSTRAINTS), dtype=object)
_NAMES[:] = [
    tuple(n for b, n in enumerate(CONSTRAINTS) if code >> b & 1)
    for code in range(1 << len(CONSTRAINTS))
]
#: Key prefix of the lift-off columns among a block's extras.
_LIFT = "liftoff_state."


def _get(a, name, default, n):
    """Input ``name`` of the ``n`` cases of ``a`` (contiguous floats; ``default`` if absent)."""
    v = a.get(name)
    if v is None:
        return np.full(n, default)
    v = np.ascontiguousarray(v, dtype=float).reshape(-1)
    return v if v.size == n else np.full(n, v[0])  # one value for all (see _flat)


def _liftoff(a, n, w):
    """Lift-off state of every case (a pull from rest, or the given state)."""
    x0, v0 = _get(a, "x0", 0.0, n), _get(a, "v0", 0.0, n)
    y0, vy0 = _get(a, "y0", 0.0, n), _get(a, "vy0", 0.0, n)
    res = np.zeros(n)
    alpha = np.zeros(n)
    alpha_y = np.zeros(n)
    if "pull_force" in a:
        mass, dur, react = (
            _get(a, k, 0.0, n) for k in ("body_mass", "pull_duration", "reaction_time")
        )
        fx = _get(a, "pull_force", 0.0, n)
        x0, v0, res = pull_liftoff(fx, dur, react, mass, w)
        alpha = fx / (mass * w * w)
        if "pull_force_y" in a:
            fy = _get(a, "pull_force_y", 0.0, n)
            y0, vy0, _ = pull_liftoff(fy, dur, react, mass, w)
            alpha_y = fy / (mass * w * w)
        else:  # no lateral pull: at rest (pull_liftoff of 0 N is +0.0 exactly)
            y0, vy0 = np.zeros(n), np.zeros(n)
    return x0, v0, y0, vy0, res, alpha, alpha_y


def _cases(a, n, w, lateral, family, touchdown):
    """The case array of :func:`lipsl.recovery.finite_foot.solve_steps` and the lift-off state."""
    x0, v0, y0, vy0, res, alpha, alpha_y = _liftoff(a, n, w)
    rf, rb = _get(a, "cop_front", 0.0, n), _get(a, "cop_back", 0.0, n)
    lmax = _get(a, "max_step_length", math.inf, n)
    x = (x0, v0 / w, _get(a, "swing_x0", 0.0, n), _get(a, "swing_v0", 0.0, n) / w, alpha)
    x += (rf, rb, -lmax, lmax)
    y = None
    stance_y = None
    if lateral:
        rm, rl = _get(a, "cop_medial", 0.0, n), _get(a, "cop_lateral", 0.0, n)
        # min_step_width not set: no side rule (-inf); max_step_width not set: inf
        wmin = np.nan_to_num(_get(a, "min_step_width", -math.inf, n), nan=-math.inf)
        wmax = _get(a, "max_step_width", math.inf, n)
        right = _get(a, "side", -1.0, n) < 0
        # reach below / above c(T) and the leg's limits (lipsl.recovery.capture_region)
        ya, yb = np.where(right, rm, rl), np.where(right, rl, rm)
        low, high = np.where(right, -wmax, wmin), np.where(right, -wmin, wmax)
        sy, vsy = _get(a, "swing_y0", 0.0, n), _get(a, "swing_vy0", 0.0, n) / w
        y = (y0, vy0 / w, sy, vsy, alpha_y, ya, yb, low, high)
        stance_y = (-ya, yb)
    p = F.case_params(
        n,
        x,
        y,
        theta_r=w * res,
        family=family,
        touchdown=touchdown,
        stance_x=(-rb, rf),
        stance_y=stance_y,
    )
    return p, (x0, v0, y0, vy0, res)


def solve_foot(a: dict, family: str, touchdown: str):
    """Every case of the broadcast inputs ``a``: ``(fields, extras)`` of :func:`lipsl.predict`.

    The whole pipeline runs block by block in threads (:func:`lipsl.model.compiled.run_blocks`):
    each block's case array, its compiled solve and its result fields, written into the
    batch's arrays. Every step is elementwise, so the answer does not depend on the blocks
    or the thread count, and the numpy work (which releases the GIL) shares the cores with
    the solver.
    """
    shape = np.broadcast_shapes(*(np.shape(v) for v in a.values()))
    n = math.prod(shape)
    lateral = any(k in a for k in ("y0", "vy0", "swing_y0", "swing_vy0", "pull_force_y"))
    lateral = lateral or any(k in a for k in ("cop_medial", "cop_lateral", "side"))
    lateral = lateral or any(k in a for k in ("min_step_width", "max_step_width"))
    flat = {k: _flat(v, shape, n) for k, v in a.items()}
    dst: tuple[dict, dict] = ({}, {})  # the batch's fields and extras
    lock = threading.Lock()
    F.region_table()  # built once, before the threads

    def block(start: int, stop: int) -> None:
        part = {k: v[start:stop] if v.size == n else v for k, v in flat.items()}
        pieces = _block(part, stop - start, lateral, family, touchdown)
        with lock:  # the batch's arrays, of the first block's keys and dtypes
            for d, piece in zip(dst, pieces, strict=True):
                d.update((k, np.empty(n, dtype=v.dtype)) for k, v in piece.items() if k not in d)
        for d, piece in zip(dst, pieces, strict=True):
            for k, v in piece.items():
                d[k][start:stop] = v

    if n:
        run_blocks(block, n)
    else:  # an empty batch: the arrays of no case
        block(0, 0)
    fields = {k: v.reshape(shape) for k, v in dst[0].items()}
    extras = {k: v.reshape(shape) for k, v in dst[1].items() if not k.startswith(_LIFT)}
    if "pull_force" in a:
        cols = {k: dst[1][_LIFT + k].reshape(shape) for k in (KEYS_3D if lateral else KEYS)}
        extras["liftoff_state"] = LiftoffStates(cols)
    return fields, extras


def _flat(v, shape, n):
    """One input as a 1-d float array: ``n`` cases, or one value for all (a broadcast scalar)."""
    v = np.asarray(v, dtype=float)
    if v.size == 0:
        return np.zeros(0)
    if v.size == 1 or not any(v.strides):
        return v[(0,) * v.ndim].reshape(1)
    if v.shape == shape and v.flags.c_contiguous and v.flags.writeable:
        return v.reshape(-1)  # the caller's array (compiled code takes writeable arrays)
    return np.array(np.broadcast_to(v, shape), dtype=float).reshape(-1)


def _block(a, n, lateral, family, touchdown):
    """The ``(fields, extras)`` of the ``n`` cases of ``a`` (1-d arrays, or single values)."""
    z0, g = _get(a, "pelvis_height", 0.0, n), _get(a, "gravity", 0.0, n)
    w = np.sqrt(g / z0)
    p, state = _cases(a, n, w, lateral, family, touchdown)
    t_min, t_max = _get(a, "min_duration", 0.0, n), _get(a, "max_duration", 0.0, n)
    out = F.solve_steps(p, w * t_min, w * t_max).T  # one block: solved in this thread
    return _fields(out, a, p, w, t_min, t_max, n, lateral, state)


_LABELS = {  # by the solver's label code; the last entry (None) for the cases without a step
    "x": np.array(["interior", "back edge", "front edge", "point foot", None], dtype=object),
    "y": np.array(["interior", "right edge", "left edge", "point foot", None], dtype=object),
}
_NO_LABEL = 4


def _fields(out, a, p, w, t_min, t_max, n, lateral, state):
    status = out[_COL["status"]]
    step = status == F.STEP
    no_step = status == F.NO_STEP
    theta = out[_COL["theta"]]
    mz = _get(a, "foot_mass", 0.0, n) * _get(a, "pelvis_height", 0.0, n)
    scale = mz * mz * w**3
    cost_x = np.where(no_step, 0.0, out[_COL["cost_x"]] * scale)
    cost_y = np.where(no_step, 0.0, out[_COL["cost_y"]] * scale)
    peak = np.maximum(out[_COL["peak_x"]], out[_COL["peak_y"]]) * mz * w * w
    land_x, land_y = out[_COL["land_x"]], out[_COL["land_y"]]
    fields = {
        "step_duration": theta / w,
        "step_position": land_x,
        "cost": cost_x + cost_y,
        "peak_torque": np.where(no_step, 0.0, peak),
        "capture_point_at_touchdown": out[_COL["capture_x"]],
        "feasible": step | no_step,
        "step_needed": ~no_step,
        "active_constraints": _NAMES[out[_COL["bits"]].astype(np.int64)],
        "reason": _reasons(out, a, p, w, t_min, status),
        "step_position_y": np.where(step, land_y if lateral else 0.0, np.nan),
        "capture_point_at_touchdown_y": out[_COL["capture_y"]],
        "cost_x": cost_x,
        "cost_y": cost_y,
    }
    extras = {}
    if "cop_front" in a or "cop_medial" in a:
        extras.update(_region_extras(out, step, "x"))
        if lateral:
            extras.update(_region_extras(out, step, "y"))
    if "pull_force" in a:
        extras.update(_liftoff_columns(a, n, state, lateral))
    return fields, extras


_EXTRA_KEYS = ("landing_offset", "landing_in_region", "capture_region_min", "capture_region_max")
#: Per plane: the output columns (land, capture, label, lo, hi) and the extras' keys of
#: :func:`_region_extras` and :func:`_single_extras` (offset, label, region min, region max).
_PLANE_KEYS = {
    plane: (
        tuple(_COL[f"{c}_{plane}"] for c in ("land", "capture", "label", "lo", "hi")),
        tuple(f"{k}{sfx}" for k in _EXTRA_KEYS),
    )
    for plane, sfx in (("x", ""), ("y", "_y"))
}


def _region_extras(out, step, plane):
    (c_land, c_cap, c_label, c_lo, c_hi), keys = _PLANE_KEYS[plane]
    offset = np.where(step, out[c_land] - out[c_cap], np.nan)
    label = _LABELS[plane][np.where(step, out[c_label], _NO_LABEL).astype(np.int64)]
    lo, hi = out[c_lo], out[c_hi]
    values = (offset, label, np.where(step, np.minimum(lo, hi), np.nan), np.where(step, hi, np.nan))
    return dict(zip(keys, values, strict=True))


def _liftoff_columns(a, n, state, lateral):
    """The lift-off states of the cases as columns (keys ``_LIFT + KEYS``/``KEYS_3D``)."""
    x0, v0, y0, vy0, res = state
    time = _get(a, "pull_onset", 0.0, n) + _get(a, "reaction_time", 0.0, n)
    cols = {"x0": x0, "v0": v0, "y0": y0, "vy0": vy0, "time": time, "pull_residual": res}
    keys = KEYS_3D if lateral else KEYS
    return {_LIFT + k: np.broadcast_to(cols[k], (n,)) for k in keys}


def _single_row(sagittal, lateral, side, body, legs, ext, family, touchdown):
    """The case row of one case from floats: ``(row, lateral plane used, lift-off state)``."""
    w = body.omega
    x0, v0, sx, svx = sagittal.values[:4]
    y0, vy0, sy, svy = lateral.values[:4]
    res = alpha = alpha_y = 0.0
    if "pull_force" in ext:
        m, dur, react = body.body_mass, ext["pull_duration"], ext["reaction_time"]
        fx, fy = ext["pull_force"], ext.get("pull_force_y", 0.0)
        x0, v0, res = pull_liftoff_hat(fx / m, dur, react, w)
        y0, vy0, _ = pull_liftoff_hat(fy / m, dur, react, w)
        alpha, alpha_y = fx / (m * w * w), fy / (m * w * w)
    rf, rb = ext.get("cop_front", 0.0), ext.get("cop_back", 0.0)
    lmax = math.inf if legs.max_step_length is None else legs.max_step_length
    row = [x0, v0 / w, sx, svx / w, alpha, rf, rb, -lmax, lmax]
    lat = "cop_medial" in ext or "pull_force_y" in ext
    lat = lat or not lateral.zero or legs.lateral or side > 0
    ya = yb = 0.0
    if lat:
        rm, rl = ext.get("cop_medial", 0.0), ext.get("cop_lateral", 0.0)
        wmin = -math.inf if legs.min_step_width is None else legs.min_step_width
        wmax = math.inf if legs.max_step_width is None else legs.max_step_width
        ya, yb = (rm, rl) if side < 0 else (rl, rm)
        low, high = (-wmax, -wmin) if side < 0 else (wmin, wmax)
        row += [y0, vy0 / w, sy, svy / w, alpha_y, ya, yb, low, high]
    else:
        row += [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -math.inf, math.inf]
    row += [w * res, _FAMILY[family], 1.0 if touchdown == "free" else 0.0, 1.0 if lat else 0.0]
    row += _DERIVED  # filled by the solver (region_cost.prepare)
    row += [-rb, rf, -ya, yb]
    return row, lat, (x0, v0, y0, vy0, res)


def _single_extras(o, ext, lat, state, step):
    """The extras of one case (region per plane, lift-off state of a pull), as floats."""
    extras: dict = {}
    if "cop_front" in ext or "cop_medial" in ext:
        for plane in ("x", "y") if lat else ("x",):
            (c_land, c_cap, c_label, c_lo, c_hi), keys = _PLANE_KEYS[plane]
            if step:
                lo, hi = o[c_lo], o[c_hi]
                values = (o[c_land] - o[c_cap], _LABELS[plane][int(o[c_label])], min(lo, hi), hi)
            else:
                values = (None, None, None, None)
            extras.update(zip(keys, values, strict=True))
    if "pull_force" in ext:
        x0, v0, y0, vy0, res = state
        time = ext.get("pull_onset", 0.0) + ext["reaction_time"]
        cols = {"x0": x0, "v0": v0, "y0": y0, "vy0": vy0, "time": time, "pull_residual": res}
        extras["liftoff_state"] = {k: cols[k] for k in (KEYS_3D if lat else KEYS)}
    return extras


def solve_foot_single(sagittal, lateral, side, body, bounds, legs, ext, family, touchdown):
    """One case from its validated option groups (Python floats): ``(fields, extras)``.

    The same compiled solver as every case of :func:`solve_foot` (one row), with the case
    assembled from floats and the answer read back as floats.
    """
    ext = {k: float(v) for k, v in ext.items()}
    w = body.omega
    row, lat, state = _single_row(sagittal, lateral, side, body, legs, ext, family, touchdown)
    p, th, out, work = _buffers()
    p[0] = row
    th[0], th[1] = w * bounds.min_duration, w * bounds.max_duration
    F.solve_row(p, th, out, F.region_table(), work)
    o = out[0].tolist()
    status = int(o[0])
    step, no_step = status == F.STEP, status == F.NO_STEP
    mz = body.foot_mass * body.pelvis_height
    scale = mz * mz * w**3
    cost_x = 0.0 if no_step else o[_COL["cost_x"]] * scale
    cost_y = 0.0 if no_step else o[_COL["cost_y"]] * scale
    peak = 0.0 if no_step else max(o[_COL["peak_x"]], o[_COL["peak_y"]]) * mz * w * w
    land_x = o[_COL["land_x"]]
    fields = {
        "step_duration": o[_COL["theta"]] / w,
        "step_position": land_x,
        "cost": cost_x + cost_y,
        "peak_torque": peak,
        "capture_point_at_touchdown": o[_COL["capture_x"]],
        "feasible": step or no_step,
        "step_needed": not no_step,
        "active_constraints": _NAMES[int(o[_COL["bits"]])],
        "reason": None if step else _reason(status, o, row, bounds.min_duration, th[0]),
        "step_position_y": (o[_COL["land_y"]] if lat else 0.0) if step else math.nan,
        "capture_point_at_touchdown_y": o[_COL["capture_y"]],
        "cost_x": cost_x,
        "cost_y": cost_y,
    }
    return fields, _single_extras(o, ext, lat, state, step)


_FAMILY = {"optimal": 0.0, "cubic": 1.0, "quintic": 2.0}
_DERIVED = [0.0] * (F.R.N_PARAMS - 22)


_LOCAL = threading.local()


def _buffers() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The calling thread's arrays of one case: row, duration bounds, answer, grid scratch."""
    try:
        return _LOCAL.buffers
    except AttributeError:
        work = np.empty(capture_table().shape[1])
        _LOCAL.buffers = (np.empty((1, F.N_CASE)), np.empty(2), np.empty((1, F.N_OUT)), work)
        return _LOCAL.buffers
