"""Recovery beyond the point-foot single step: finite foot, multi-step, waist pull, torque limit.

:func:`solve` answers every case of :func:`lipsl.predict`: the point-foot single step (in
both planes, with its torque limit) goes to the compiled core
(:func:`lipsl.step.point_foot.solve_batch`); a finite foot, a waist pull or
``max_steps > 1`` to :func:`solve_extended` (SPEC, "Beyond the point-foot single step").

Hook for frontal-plane multi-step plans: a one-step case that the core declares infeasible
because ``min_step_width`` binds (a capture point on the stance side) is the case where a
crossover-free plan (a step by the swing foot, then one by the other foot) is needed; the
multi-step planner takes those cases from :func:`solve` (today :func:`lipsl.predict` refuses
lateral inputs with ``max_steps > 1``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.perturbation import effective_capture_point, pull_liftoff
from ..model.validation import InputError
from ..step.core import ACTIVE_RTOL
from ..step.point_foot import NO_STEP_TOLERANCE, solve_batch
from ..swing.cost import TORQUE_RTOL
from .finite_foot import (
    capture_interval,
    landing_label,
    minimize_step,
    peak_torque_hat,
    theta_cap,
)
from .foot_step import solve_foot
from .liftoff_states import LiftoffStates
from .multistep_batch import fewest_step_plans, point_foot_multi_step
from .torque_limit import torque_limited_hat, torque_limited_step

__all__ = ["solve", "solve_extended"]


def solve(a: dict[str, np.ndarray], family: str, touchdown: str, max_steps: int, *, extended: bool):
    """Every case of :func:`lipsl.predict`: ``(fields, extras)``.

    ``a``: the broadcast inputs as float arrays, possibly read-only broadcast views (a scalar
    input is not copied out to every case). The finite-foot/pull step reads them as they are,
    block by block; the other solvers get contiguous copies.
    """
    if not (extended and max_steps == 1 and "max_torque" not in a):
        a = {k: v.astype(float) for k, v in a.items()}
    if max_steps > 1 and not extended:  # point feet: the core's one step, then the planner
        out = solve_batch(a, family, touchdown, torque_limited_step)
        return out, point_foot_multi_step(a, out, family, touchdown, max_steps)
    if extended or max_steps > 1:
        # long durations overflow to inf costs in the extensions' scans: never chosen
        with np.errstate(over="ignore", invalid="ignore"):
            return solve_extended(a, family, touchdown, max_steps)
    return solve_batch(a, family, touchdown, torque_limited_step), {}


@dataclass(frozen=True)
class _Cases:
    """The broadcast cases of an extended solve, in dimensionless form (arrays)."""

    w: np.ndarray  # omega0 [1/s]
    x0: np.ndarray  # pelvis position [m]
    nu0: np.ndarray  # v0 / omega0 [m]
    s0: np.ndarray  # swing-foot position [m]
    sig0: np.ndarray  # swing-foot velocity / omega0 [m]
    rf: np.ndarray  # CoP reach ahead of the ankle [m]
    rb: np.ndarray  # CoP reach behind the ankle [m]
    lmax: np.ndarray  # max step length [m] (inf: none)
    alpha: np.ndarray  # residual pull F / (M omega0^2) [m]
    theta_r: np.ndarray  # residual pull duration omega0 D_r
    xi_e: np.ndarray  # effective capture point at lift-off [m]
    th_lo: np.ndarray  # omega0 min_duration
    th_hi: np.ndarray  # omega0 max duration, capped by the step length
    th_cap: np.ndarray  # the step-length cap of omega0 T
    point: np.ndarray  # point feet (no CoP reach)
    no_step: np.ndarray  # the capture point is already in the stance foot's CoP range
    len_bad: np.ndarray  # even the quickest step cannot reach the capture region
    ok: np.ndarray  # one step exists

    @classmethod
    def of(cls, a: dict[str, np.ndarray], alpha, theta_r) -> _Cases:
        shape = a["v0"].shape
        w = np.sqrt(a["gravity"] / a["pelvis_height"])
        rf = a.get("cop_front", np.zeros(shape))
        rb = a.get("cop_back", np.zeros(shape))
        lmax = a.get("max_step_length", np.full(shape, np.inf))
        nu0, sig0 = a["v0"] / w, a["swing_v0"] / w
        x0 = a["x0"]
        xi_e = effective_capture_point(x0, nu0, alpha, theta_r)
        point = (rf + rb) == 0
        no_step = np.where(point, np.abs(xi_e) <= NO_STEP_TOLERANCE, (xi_e >= -rb) & (xi_e <= rf))
        no_step = np.asarray(no_step, dtype=bool)
        th_lo = w * a["min_duration"]
        th_cap = theta_cap(x0, nu0, alpha, theta_r, rf, rb, lmax)
        th_hi = np.minimum(w * a["max_duration"], th_cap)
        len_bad = np.asarray(~no_step & (th_hi < th_lo))
        ok = np.asarray(~no_step & ~len_bad)
        return cls(w, x0, nu0, a["swing_x0"], sig0, rf, rb, lmax, alpha, theta_r, xi_e,
                   th_lo, th_hi, th_cap, point, no_step, len_bad, ok)  # fmt: skip


def solve_extended(a: dict[str, np.ndarray], family: str, touchdown: str, max_steps: int):
    """Finite foot, multi-step and waist-pull cases (issue 5); returns ``(fields, extras)``.

    Order of decisions: (1) a pull gives the lift-off state (:mod:`lipsl.swing.forced`);
    if it is over at lift-off and no other extension is used, the point-foot engine
    :func:`solve_batch` (with its torque limit) answers. (2) No step when the effective
    capture point lies in the stance foot's CoP range ``[-cop_back, cop_front]``.
    (3) One step, duration and landing point optimised jointly (:mod:`lipsl.recovery.finite_foot`);
    infeasible only when even the quickest step cannot reach the capture region within
    ``max_step_length``. (4) Then, if ``max_steps > 1``, the fewest steps that capture
    (:mod:`lipsl.recovery.multistep`).
    """
    if max_steps == 1 and "max_torque" not in a:
        # finite foot and/or waist pull, both planes: the compiled one-step solver (issue 15)
        return solve_foot(a, family, touchdown)
    a = dict(a)
    shape = a["v0"].shape
    extras: dict[str, np.ndarray] = {}
    alpha, theta_r = np.zeros(shape), np.zeros(shape)
    if "pull_force" in a:
        alpha, theta_r, residual = _apply_pull(a, extras)
        if "cop_front" not in a and max_steps == 1 and not np.any(residual > 0):
            return solve_batch(a, family, touchdown, torque_limited_step), extras
    c = _Cases.of(a, alpha, theta_r)
    out = _one_step(a, c, family, touchdown)
    if "cop_front" in a:
        extras.update(_region_extras(c, out))
    if max_steps > 1:
        _multi_step(a, c, out, extras, family, touchdown, max_steps)
    return out, extras


def _apply_pull(a: dict, extras: dict):
    """The pull's lift-off state into ``a`` and ``extras``: ``(alpha, theta_r, residual)``."""
    w = np.sqrt(a["gravity"] / a["pelvis_height"])
    x0p, v0p, res = pull_liftoff(
        a["pull_force"], a["pull_duration"], a["reaction_time"], a["body_mass"], w
    )
    a["x0"], a["v0"] = x0p, v0p
    time = a["pull_onset"] + a["reaction_time"]
    extras["liftoff_state"] = LiftoffStates(
        {"x0": x0p, "v0": v0p, "time": time, "pull_residual": res}
    )
    return a["pull_force"] / (a["body_mass"] * w * w), w * res, res


def _one_step(a: dict, c: _Cases, family: str, touchdown: str) -> dict[str, np.ndarray]:
    """Duration and landing point of one step, optimised jointly; the result fields."""
    shape = a["v0"].shape
    ok = c.ok
    sel = [v[ok] for v in (c.th_lo, c.th_hi, c.x0, c.nu0, c.s0, c.sig0)]
    pull = (c.alpha[ok], c.theta_r[ok])
    th, x_land, jhat, xi = minimize_step(
        *sel, cop_front=c.rf[ok], cop_back=c.rb[ok], max_step_length=c.lmax[ok],
        alpha=pull[0], theta_r=pull[1], family=family, touchdown=touchdown,
    )  # fmt: skip
    mz = a["foot_mass"] * a["pelvis_height"]
    peak = peak_torque_hat(th, *sel[2:6], x_land, *pull, family, touchdown)
    over = np.zeros(shape, dtype=bool)
    if "max_torque" in a:  # the true torque-limited optimum where the free one exceeds the bound
        th, x_land, jhat, peak, xi, over[ok] = _torque_limited(
            a, c, sel, pull, (th, x_land, jhat, peak, xi), family, touchdown
        )
    nan = np.full(shape, np.nan)
    duration, position, cost, peak_all, cp = (nan.copy() for _ in range(5))
    duration[ok] = th / c.w[ok]
    position[ok] = x_land
    cost[ok] = jhat * (mz * mz * c.w**3)[ok]
    peak_all[ok] = peak * (mz * c.w * c.w)[ok]
    cp[ok] = xi
    cost[c.no_step] = peak_all[c.no_step] = 0.0
    active, reason = _active_and_reasons(a, c, duration, position)
    feasible = np.array(~c.len_bad)
    for idx in zip(*np.nonzero(over.reshape(shape if shape else (1,))), strict=True):
        idx = idx if shape else ()
        active[idx] = (*active[idx], "max_torque")
        if not np.isfinite(duration[idx]):  # no duration reachable under the bound
            feasible[idx] = False
            cost[idx] = peak_all[idx] = np.nan
            reason[idx] = (
                f"max_torque: no duration in [{a['min_duration'][idx]:.6g}, "
                f"{c.th_hi[idx] / c.w[idx]:.6g}] s reaches the capture region with |tau| <= "
                f"{a['max_torque'][idx]:.6g} N m"
            )
    zero = np.zeros(shape)
    return {
        "step_duration": duration,
        "step_position": position,
        "cost": cost,
        "peak_torque": peak_all,
        "capture_point_at_touchdown": cp,
        "feasible": feasible,
        "step_needed": ~c.no_step,
        "active_constraints": active,
        "reason": reason,
        "step_position_y": zero,
        "capture_point_at_touchdown_y": zero.copy(),
        "cost_x": cost,
        "cost_y": zero.copy(),
    }


def _active_and_reasons(a: dict, c: _Cases, duration, position):
    """Binding constraints and reasons of the one-step answers (object arrays)."""
    shape = a["v0"].shape
    reason = np.full(shape, None, dtype=object)
    active = np.empty(shape, dtype=object)
    for idx in np.ndindex(shape):
        names = []
        if c.ok[idx]:
            t = duration[idx]
            if abs(t - a["min_duration"][idx]) <= ACTIVE_RTOL * t:
                names.append("min_duration")
            at_max = abs(t - a["max_duration"][idx]) <= ACTIVE_RTOL * t
            if at_max and c.th_cap[idx] > c.th_hi[idx]:
                names.append("max_duration")
            if abs(position[idx]) >= c.lmax[idx] * (1 - ACTIVE_RTOL):
                names.append("max_step_length")
        elif c.len_bad[idx]:
            names.append("max_step_length")
            reach = np.abs(c.xi_e[idx]) * np.exp(c.th_lo[idx])
            side = c.rf[idx] if c.xi_e[idx] >= 0 else c.rb[idx]
            reason[idx] = (
                f"max_step_length: even the shortest step (min_duration = "
                f"{a['min_duration'][idx]:.6g} s) has its capture point {reach:.4g} m from the "
                f"stance foot, beyond max_step_length + CoP reach = {c.lmax[idx] + side:.6g} m"
            )
        else:
            reason[idx] = (
                "no step needed: the capture point at lift-off lies on the stance foot "
                f"(xi0 = {c.xi_e[idx]:.3g} m)"
                if c.point[idx]
                else "no step needed: the capture point lies within the stance foot's CoP range "
                f"(xi0 = {c.xi_e[idx]:.3g} m in [{-c.rb[idx]:.3g}, {c.rf[idx]:.3g}] m)"
            )
        active[idx] = tuple(names)
    return active, reason


def _torque_limited(a, c, sel, pull, free, family, touchdown):
    """The cases whose swing exceeds ``max_torque``: the torque-limited optimum instead.

    ``free`` holds the unconstrained ``(theta, x_land, jhat, peak, xi)`` of the cases ``c.ok``;
    returns them updated (NaN where no duration is reachable) and the mask of those cases.
    """
    if family != "optimal":
        raise InputError(
            "max_torque with cop_front/cop_back or a pull acting during the swing needs "
            "trajectory='optimal' (the torque-bounded swing)"
        )
    ok = c.ok
    u_max = (a["max_torque"] / (a["foot_mass"] * a["pelvis_height"] * c.w * c.w))[ok]
    th, x_land, jhat, peak, xi = (np.array(v, dtype=float) for v in free)
    over = peak > u_max * (1 + TORQUE_RTOL)
    plane = dict(x0=sel[2], nu0=sel[3], s0=sel[4], sig0=sel[5], alpha=pull[0], theta_r=pull[1])
    plane.update(r_lo=c.rf[ok], r_hi=c.rb[ok], bound=c.lmax[ok])
    plane = {k: np.broadcast_to(v, over.shape)[over] for k, v in plane.items()}
    res = torque_limited_hat(sel[0][over], sel[1][over], plane, u_max[over], touchdown)
    th[over], x_land[over], jhat[over] = res["theta"], res["x_land"], res["jhat"]
    peak[over] = res["peak_x"]
    xi_eff = effective_capture_point(plane["x0"], plane["nu0"], plane["alpha"], plane["theta_r"])
    xi[over] = xi_eff * np.exp(res["theta"])
    return th, x_land, jhat, peak, xi, over


def _region_extras(c: _Cases, out: dict) -> dict[str, np.ndarray]:
    """Finite-foot extras: where the landing lies in the capture region."""
    ok, duration, position = c.ok & out["feasible"], out["step_duration"], out["step_position"]
    _, lo_r, hi_r = capture_interval(
        np.where(ok, c.w * np.nan_to_num(duration), 0.0),
        c.x0, c.nu0, c.alpha, c.theta_r, c.rf, c.rb, c.lmax,
    )  # fmt: skip
    offset = np.where(ok, position - out["capture_point_at_touchdown"], np.nan)
    label = np.where(ok, landing_label(np.nan_to_num(offset), c.rf, c.rb), None)
    return {
        "landing_offset": np.asarray(offset, dtype=float),
        "landing_in_region": np.asarray(label, dtype=object),
        "capture_region_min": np.asarray(np.where(ok, np.minimum(lo_r, hi_r), np.nan)),
        "capture_region_max": np.asarray(np.where(ok, hi_r, np.nan)),
    }


def _multi_step(a, c: _Cases, out, extras, family, touchdown, max_steps) -> None:
    """Cases one step cannot capture: the fewest steps that can (in place)."""
    shape = a["v0"].shape
    n_steps = np.zeros(shape, dtype=object)
    steps = np.empty(shape, dtype=object)
    for idx in np.ndindex(shape):
        n_steps[idx] = 0 if c.no_step[idx] else 1
        steps[idx] = []
        if c.ok[idx]:
            keys = ("step_duration", "step_position", "cost", "peak_torque")
            steps[idx] = [{k: float(out[k][idx]) for k in keys}]
    cases = [i if shape else () for i in zip(*np.nonzero(np.atleast_1d(c.len_bad)), strict=True)]
    plans = fewest_step_plans(max_steps, [_case(a, c, i) for i in cases], family, touchdown)
    for idx, plan in zip(cases, plans, strict=True):
        if not plan.feasible:
            out["reason"][idx] = f"{plan.reason}; one step: {out['reason'][idx]}"
            continue
        out["feasible"][idx] = True
        out["reason"][idx] = None
        out["step_duration"][idx], out["step_position"][idx] = plan.durations[0], plan.positions[0]
        out["cost"][idx], out["peak_torque"][idx] = plan.cost, max(plan.peak_torques)
        out["capture_point_at_touchdown"][idx] = plan.capture_point
        out["active_constraints"][idx] = plan.active_constraints
        n_steps[idx], steps[idx] = plan.n_steps, plan.steps()
        if "cop_front" in a:
            xi_n, prev = plan.capture_point, plan.positions[-2]
            extras["landing_offset"][idx] = plan.landing_offset
            extras["landing_in_region"][idx] = landing_label(
                plan.landing_offset, c.rf[idx], c.rb[idx]
            )[()]
            extras["capture_region_min"][idx] = max(xi_n - c.rf[idx], prev - c.lmax[idx])
            extras["capture_region_max"][idx] = min(xi_n + c.rb[idx], prev + c.lmax[idx])
    out["cost_x"] = out["cost"]
    extras["n_steps"] = n_steps
    extras["steps"] = steps


def _case(a, c: _Cases, idx) -> dict:
    """Plain dimensionless inputs of one case for :func:`fewest_step_plans`."""
    w = float(c.w[idx])
    mz = float(a["foot_mass"][idx] * a["pelvis_height"][idx])
    return {
        "state": (float(c.x0[idx]), float(c.nu0[idx]), float(c.s0[idx]), float(c.sig0[idx])),
        "theta_bounds": (float(c.th_lo[idx]), float(w * a["max_duration"][idx])),
        "max_step_length": float(c.lmax[idx]),
        "cop_front": float(c.rf[idx]),
        "cop_back": float(c.rb[idx]),
        "alpha": float(c.alpha[idx]),
        "theta_r": float(c.theta_r[idx]),
        "scales": (w, mz * mz * w**3, mz * w * w),
    }
