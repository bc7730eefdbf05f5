"""The fewest steps that capture, for the batches of :func:`lipsl.predict` (issues 14, 15).

:func:`fewest_step_plans` plans each number of steps 2..``max_steps`` as one compiled batch
over the cases not yet captured; :func:`point_foot_multi_step` serves point feet in one
or both planes: the compiled core's one step first, then the planner for the cases it
cannot capture (alternating feet in 3D, the crossover-free recovery among them). Both take
plain per-case inputs, so that the dispatcher (:mod:`lipsl.recovery.extended`) stays small.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.validation import InputError
from . import plan_layout as L
from .multistep import case_row, lateral_inputs, plan_rows, plan_steps
from .step_plan import ACTIVE_TUPLES, StepPlan, active_codes, decode, infeasible, row_info
from .torque_plan_search import torque_two_step

__all__ = ["fewest_step_plans", "point_foot_multi_step", "single_multi_step"]

#: Up to this many cases to plan, :func:`point_foot_multi_step` decodes plan by plan
#: (:class:`StepPlan`, cheaper for a few cases); beyond, by array operations.
SMALL = 16


def fewest_step_plans(n_max, cases, family="optimal", touchdown="zero") -> list[StepPlan]:
    """The plan with the fewest steps (2..``n_max``) of each case, or its last infeasible one.

    ``cases`` are dicts of the keyword inputs of :func:`plan_steps` (``state``,
    ``theta_bounds``, ``max_step_length``, ``cop_front``, ``cop_back``, ``alpha``, ``theta_r``,
    ``scales``, optionally ``lateral``). The minimum-effort family runs each number of steps
    as one compiled batch (:func:`plan_rows`) over the cases not yet captured.
    """
    plans: list[StepPlan | None] = [None] * len(cases)
    pending = list(range(len(cases)))
    for n in range(2, n_max + 1):
        if family != "optimal":
            for i in pending:
                plans[i] = plan_steps(n, family=family, touchdown=touchdown, **cases[i])
        elif pending:
            rows = np.array([_row(n, cases[i], touchdown) for i in pending])
            for i, out in zip(pending, plan_rows(n, rows), strict=True):
                c = cases[i]
                info = row_info(c["theta_bounds"], c["max_step_length"], c.get("lateral"))
                plans[i] = decode(n, out, info, c["scales"])
        pending = [i for i in pending if not plans[i].feasible]
        if not pending:
            break
    return plans


def _row(n, c, touchdown):
    return case_row(
        n,
        c["state"],
        c["theta_bounds"],
        c["max_step_length"],
        (c["cop_front"], c["cop_back"]),
        (c["alpha"], c["theta_r"]),
        touchdown,
        c.get("lateral"),
    )


def point_foot_multi_step(a, out, family, touchdown, max_steps) -> dict:
    """Point-foot cases one step cannot capture: the fewest steps that can (both planes).

    ``a`` holds the broadcast inputs of :func:`lipsl.predict` (with the frontal-plane keys
    when the frontal plane is planned: the feet then alternate), ``out`` the compiled core's
    one-step answer, updated in place for the cases that a plan captures (the first step's
    fields, the plan's totals). Returns the extras ``n_steps`` and ``steps``. The
    crossover-free recovery is one of these cases: a capture point on the stance side
    (``min_step_width`` binds for one step) gets a step by the swing foot, then one by the
    other foot.
    """
    shape = np.shape(a["v0"])
    need = np.asarray(out["step_needed"], bool) & ~np.asarray(out["feasible"], bool)
    cases = [i if shape else () for i in zip(*np.nonzero(np.atleast_1d(need)), strict=True)]
    three = "side" in a
    if cases and three and family != "optimal":
        raise InputError("frontal-plane plans with max_steps > 1 need trajectory='optimal'")
    n_steps = np.where(np.asarray(out["step_needed"], bool), 1, 0).astype(object)
    steps = np.empty(shape, dtype=object)
    keys = ("step_duration", "step_position", "cost", "peak_torque")
    keys = (*keys, "step_position_y") if three else keys
    for idx in np.ndindex(shape):
        ok = bool(out["feasible"][idx]) and bool(out["step_needed"][idx])
        steps[idx] = [{k: float(out[k][idx]) for k in keys}] if ok else []
    if "max_torque" in a and cases:  # the torque-limited plan (sagittal, two steps)
        _torque_plans(a, out, cases, family, touchdown, n_steps, steps)
        return {"n_steps": n_steps, "steps": steps}
    if family == "optimal" and len(cases) > SMALL:
        flat = np.flatnonzero(np.atleast_1d(need).reshape(-1))
        _optimal_plans(a, out, flat, three, touchdown, max_steps, n_steps, steps)
        return {"n_steps": n_steps, "steps": steps}
    plans = fewest_step_plans(max_steps, [_case(a, i, three) for i in cases], family, touchdown)
    for idx, plan in zip(cases, plans, strict=True):
        if not plan.feasible:
            out["reason"][idx] = f"{plan.reason}; one step: {out['reason'][idx]}"
            continue
        fields = _plan_fields(plan, three, "cost_x" in out)
        for k, v in fields.items():
            out[k][idx] = v
        n_steps[idx], steps[idx] = plan.n_steps, plan.steps()
    return {"n_steps": n_steps, "steps": steps}


def _torque_plans(a, out, cases, family, touchdown, n_steps, steps) -> None:
    """Point feet under ``max_torque``: the two-step plan within the bound (in place)."""
    if family != "optimal":
        raise InputError(
            "max_torque with max_steps > 1 needs trajectory='optimal' (the torque-bounded swing)"
        )
    for idx in cases:
        plan = torque_two_step(_case(a, idx, False), float(a["max_torque"][idx]), touchdown)
        if not plan.feasible:
            out["reason"][idx] = f"{plan.reason}; one step: {out['reason'][idx]}"
            continue
        for k, v in _plan_fields(plan, False, "cost_x" in out).items():
            out[k][idx] = v
        n_steps[idx], steps[idx] = plan.n_steps, plan.steps()


def _plan_fields(plan: StepPlan, three: bool, planes: bool) -> dict:
    """The fields of :func:`lipsl.predict` that a captured plan sets (first step, totals)."""
    fields = {
        "feasible": True,
        "reason": None,
        "step_duration": plan.durations[0],
        "step_position": plan.positions[0],
        "cost": plan.cost,
        "peak_torque": max(plan.peak_torques + plan.peak_torques_y),
        "capture_point_at_touchdown": plan.capture_point,
        "active_constraints": plan.active_constraints,
    }
    if three:
        fields.update(
            step_position_y=plan.positions_y[0],
            cost_x=sum(plan.costs_x),
            cost_y=sum(plan.costs_y),
            capture_point_at_touchdown_y=plan.capture_point_y,
        )
    elif planes:
        fields.update(cost_x=plan.cost, cost_y=0.0)
    return fields


#: The fields of :func:`lipsl.step.point_foot.solve_single`, in its order.
SINGLE_FIELDS = ("step_duration", "step_position", "cost", "peak_torque",
                 "capture_point_at_touchdown", "feasible", "step_needed", "active_constraints",
                 "reason", "step_position_y", "capture_point_at_touchdown_y", "cost_x",
                 "cost_y")  # fmt: skip


def single_multi_step(fields, groups, three, max_steps, family, touchdown):
    """:func:`point_foot_multi_step` for one case from scalar option groups (Python floats).

    ``fields`` is the one-step answer of :func:`lipsl.step.point_foot.solve_single` (a tuple
    in :data:`SINGLE_FIELDS` order), ``groups`` the validated option groups of
    :func:`lipsl.predict` ``(sagittal, lateral, side, body, bounds, legs)``. Returns the
    updated fields and the extras ``n_steps`` and ``steps``.
    """
    d = dict(zip(SINGLE_FIELDS, fields, strict=True))
    if not d["step_needed"]:
        return fields, {"n_steps": 0, "steps": []}
    if d["feasible"]:
        keys = ("step_duration", "step_position", "cost", "peak_torque")
        keys = (*keys, "step_position_y") if three else keys
        return fields, {"n_steps": 1, "steps": [{k: float(d[k]) for k in keys}]}
    if three and family != "optimal":
        raise InputError("frontal-plane plans with max_steps > 1 need trajectory='optimal'")
    sagittal, lateral, side, body, bounds, legs = groups
    a = dict(zip(sagittal.names, sagittal.values, strict=True))
    a.update(zip(lateral.names, lateral.values, strict=True))
    a.update(pelvis_height=body.pelvis_height, foot_mass=body.foot_mass, gravity=body.gravity)
    a.update(min_duration=bounds.min_duration, max_duration=bounds.max_duration, side=side)
    for k in ("max_step_length", "min_step_width", "max_step_width"):
        if getattr(legs, k) is not None:
            a[k] = getattr(legs, k)
    a = {k: np.asarray(v, float) for k, v in a.items()}
    plan = fewest_step_plans(max_steps, [_case(a, (), three)], family, touchdown)[0]
    if not plan.feasible:
        d["reason"] = f"{plan.reason}; one step: {d['reason']}"
        return tuple(d[k] for k in SINGLE_FIELDS), {"n_steps": 1, "steps": []}
    d.update(_plan_fields(plan, three, True))
    return tuple(d[k] for k in SINGLE_FIELDS), {"n_steps": plan.n_steps, "steps": plan.steps()}


def _case(a, idx, three) -> dict:
    """Plain dimensionless inputs of one point-foot case for :func:`fewest_step_plans`."""
    w = math.sqrt(float(a["gravity"][idx]) / float(a["pelvis_height"][idx]))
    mz = float(a["foot_mass"][idx] * a["pelvis_height"][idx])
    lmax = _value(a, "max_step_length", idx)
    return {
        "state": _state(a, ("x0", "v0", "swing_x0", "swing_v0"), idx, w),
        "theta_bounds": (w * float(a["min_duration"][idx]), w * float(a["max_duration"][idx])),
        "max_step_length": math.inf if lmax is None else lmax,
        "cop_front": 0.0,
        "cop_back": 0.0,
        "alpha": 0.0,
        "theta_r": 0.0,
        "scales": (w, mz * mz * w**3, mz * w * w),
        "lateral": None
        if not three
        else lateral_inputs(
            _state(a, ("y0", "vy0", "swing_y0", "swing_vy0"), idx, w),
            "left" if float(a["side"][idx]) > 0 else "right",
            _value(a, "min_step_width", idx),
            _value(a, "max_step_width", idx),
        ),
    }


def _value(a, key, idx):
    """``a[key][idx]`` as a float, ``None`` if absent or not finite (no limit)."""
    return float(a[key][idx]) if key in a and np.isfinite(a[key][idx]) else None


def _state(a, keys, idx, w):
    """``(position, velocity / omega0, swing position, swing velocity / omega0)`` [m]."""
    x, v, s, sv = (_value(a, k, idx) or 0.0 for k in keys)
    return (x, v / w, s, sv / w)


def _column(a, key, idx, default):
    """``a[key]`` at the flat indices ``idx`` (``default`` where the key is absent)."""
    if key not in a:
        return np.full(len(idx), default)
    return np.asarray(a[key], float).reshape(-1)[idx]


def _rows(a, idx, three, touchdown):
    """The planner's case rows of the flat cases ``idx`` (vectorised :func:`case_row`)."""
    w = np.sqrt(_column(a, "gravity", idx, 9.81) / _column(a, "pelvis_height", idx, 1.0))
    rows = np.zeros((len(idx), L.N_IN))
    rows[:, L.LO] = w * _column(a, "min_duration", idx, 0.0)
    rows[:, L.HI] = w * _column(a, "max_duration", idx, 0.0)
    for plane, keys in enumerate((("x0", "v0", "swing_x0", "swing_v0"),
                                  ("y0", "vy0", "swing_y0", "swing_vy0"))):  # fmt: skip
        if plane == 1 and not three:
            break
        x, v, sx, sv = (_column(a, k, idx, 0.0) for k in keys)
        rows[:, L.STATE + 4 * plane : L.STATE + 4 * plane + 4] = np.stack(
            [x, v / w, sx, sv / w], axis=1
        )
    lmax = _column(a, "max_step_length", idx, math.inf)
    rows[:, L.LMAX] = np.where(np.isfinite(lmax), lmax, math.inf)
    rows[:, L.FREE] = 1.0 if touchdown == "free" else 0.0
    rows[:, L.YB : L.YB + 4] = (-math.inf, math.inf, -math.inf, math.inf)
    if three:
        rows[:, L.USE_Y] = 1.0
        wmin = _column(a, "min_step_width", idx, math.nan)
        wmax = _column(a, "max_step_width", idx, math.inf)
        wmax = np.where(np.isfinite(wmax), wmax, math.inf)
        inner = np.where(np.isfinite(wmin), wmin, -math.inf)
        right = (-wmax, np.minimum(-inner, wmax))
        left = (np.maximum(inner, -wmax), wmax)
        first_left = _column(a, "side", idx, -1.0) > 0
        for j, (r, lf) in enumerate(zip(right, left, strict=True)):
            rows[:, L.YB + j] = np.where(first_left, lf, r)  # odd steps
            rows[:, L.YB + 2 + j] = np.where(first_left, r, lf)  # even steps
    return rows, w


def _optimal_plans(a, out, idx, three, touchdown, max_steps, n_steps, steps) -> None:
    """:func:`point_foot_multi_step` for the minimum-effort family (in place).

    One compiled batch per number of steps; the fields are filled by array operations.
    """
    flat = {k: v.reshape(-1) for k, v in out.items() if isinstance(v, np.ndarray)}
    n_flat, st_flat = n_steps.reshape(-1), steps.reshape(-1)
    rows, w = _rows(a, idx, three, touchdown)
    mz = _column(a, "foot_mass", idx, 1.0) * _column(a, "pelvis_height", idx, 1.0)
    s_cost, s_tau = mz * mz * w**3, mz * w * w
    side = _column(a, "side", idx, -1.0) if three else None
    wmin = _column(a, "min_step_width", idx, math.nan)
    wmax = _column(a, "max_step_width", idx, math.nan)
    pending = np.arange(len(idx))
    for n in range(2, max_steps + 1):
        if not len(pending):
            break
        res = plan_rows(n, rows[pending])
        ok = res[:, 0] > 0.5
        done, r = pending[ok], res[ok]
        pending = pending[~ok]
        lim = rows[done, L.LO], rows[done, L.HI], rows[done, L.LMAX]
        sd = None if side is None else side[done]
        codes = active_codes(r, n, *lim, sd, wmin[done], wmax[done])
        _fill(flat, idx[done], r, n, w[done], s_cost[done], s_tau[done], three, a, codes)
        for j, (i, row) in enumerate(zip(idx[done], r, strict=True)):
            n_flat[i] = n
            st_flat[i] = _steps(row, n, w[done][j], s_cost[done][j], s_tau[done][j], three)
    for j in pending:
        i = idx[j]
        lat = None
        if three:
            lat = {"min_step_width": None if np.isnan(wmin[j]) else wmin[j],
                   "max_step_width": None if np.isnan(wmax[j]) else wmax[j]}  # fmt: skip
        why = infeasible(max_steps, rows[j, L.LMAX], rows[j, L.LO] / w[j], lat).reason
        flat["reason"][i] = f"{why}; one step: {flat['reason'][i]}"


def _fill(flat, i, r, n, w, s_cost, s_tau, three, a, codes) -> None:
    """The first step's fields and the plan's totals of the captured cases ``i``."""
    peaks = np.max(r[:, 4 : 4 + 7 * n].reshape(-1, n, 7)[:, :, 5 : 7 if three else 6], axis=(1, 2))
    flat["feasible"][i] = True
    flat["reason"][i] = None
    flat["step_duration"][i] = r[:, 4] / w
    flat["step_position"][i] = r[:, 5]
    flat["cost"][i] = r[:, 1] * s_cost
    flat["peak_torque"][i] = peaks * s_tau
    flat["capture_point_at_touchdown"][i] = r[:, 4 + 7 * n]
    flat["active_constraints"][i] = ACTIVE_TUPLES[codes]
    if "cost_x" in flat:
        flat["cost_x"][i] = r[:, 2] * s_cost
        flat["cost_y"][i] = r[:, 3] * s_cost
    if three:
        flat["step_position_y"][i] = r[:, 6]
        flat["capture_point_at_touchdown_y"][i] = r[:, 5 + 7 * n]


def _steps(row, n, w, s_cost, s_tau, three) -> list[dict]:
    """The JSON-ready per-step list of one plan (as :meth:`StepPlan.steps`)."""
    v = row.tolist()
    out = []
    for k in range(n):
        th, px, py, jx, jy, ux, uy = v[4 + 7 * k : 11 + 7 * k]
        d = {"step_duration": th / w, "step_position": px, "cost": (jx + jy) * s_cost,
             "peak_torque": ux * s_tau}  # fmt: skip
        if three:
            d.update(step_position_y=py, cost_x=jx * s_cost, cost_y=jy * s_cost,
                     peak_torque_y=uy * s_tau)  # fmt: skip
        out.append(d)
    return out
