"""Multi-step plans of the polynomial families (``cubic``, ``quintic``; sagittal plane).

The minimum-effort family is planned by the compiled search of
:mod:`~lipsl.recovery.plan_search`; the polynomial families keep this slower method. For
fixed durations the total swing cost of an N-step plan is a convex quadratic in the landing
points with linear constraints (:class:`_Problem` recovers it exactly by finite differences
of the closed-form costs, which are exactly quadratic), solved exactly by enumerating active
sets (:func:`_kkt`); the durations are searched on a tensor grid, then SciPy's SLSQP polishes
all plan variables from the three best separated grid points (:func:`polynomial_plan`).
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from ..model.perturbation import forced_capture_landing, forced_pelvis
from ..swing.forced import forced_peak_control
from ..swing.forced import forced_swing_cost as _cost

#: Upper bound on the number of grid points of the duration search.
GRID_BUDGET = 6000
_FEAS_TOL = 1e-11
_H = 0.5


class _Problem:
    """Dimensionless data of one case (``theta = omega0 t``, lengths in m)."""

    def __init__(self, n, state, bounds, reach, pull, family, touchdown):
        self.n = n
        self.x0, self.nu0, self.s0, self.sig0 = state
        self.lo, self.hi, self.lmax = bounds
        self.rf, self.rb = reach
        self.alpha, self.theta_r = pull
        self.family, self.touchdown = family, touchdown
        self.foot = (self.rf + self.rb) > 0
        self.nz = n if self.foot else n - 1

    def walk(self, th, z):
        """Per-step local data for durations ``th`` (G, N) and landing variables ``z``."""
        g = th.shape[0]
        stance = np.zeros(g)
        xp, nup = np.full(g, self.x0), np.full(g, self.nu0)
        swing, sig = np.full(g, self.s0), np.full(g, self.sig0)
        rem = np.full(g, self.theta_r)
        out = {k: [] for k in ("x0", "nu0", "s0", "sig0", "land", "rem", "pos", "xi")}
        for k in range(self.n):
            t = th[:, k]
            xl, sl = xp - stance, swing - stance
            xi = forced_capture_landing(t, xl, nup, self.alpha, rem)
            if k < self.n - 1:
                land = z[:, k] - stance
            else:
                land = xi + (z[:, self.n - 1] if self.foot else 0.0)
            vals = (xl, nup, sl, sig, land, rem, land + stance, xi + stance)
            for key, val in zip(out, vals, strict=True):
                out[key].append(val)
            xe, nue = forced_pelvis(t, xl, nup, self.alpha, rem)
            xp, nup = xe + stance, nue
            swing, sig = stance, np.zeros(g)
            stance = land + stance
            rem = np.maximum(rem - t, 0.0)
        return {k: np.stack(v, axis=1) for k, v in out.items()}

    def swing_args(self, w):
        """Per-step arguments of the forced swing cost after the durations, from :meth:`walk`.

        Lift-off states ``x0, nu0, s0, sig0``, landings, the pull and the pull still left.
        """
        return w["x0"], w["nu0"], w["s0"], w["sig0"], w["land"], self.alpha, w["rem"]

    def costs(self, th, z):
        """Per-step dimensionless costs (G, N) and landing points (G, N)."""
        w = self.walk(th, z)
        j = _cost(th, *self.swing_args(w), family=self.family, touchdown=self.touchdown)
        return j, w["pos"]

    def quadratic(self, th):
        """Exact quadratic model and affine landing map for durations ``th`` (G, N)."""
        g, nz = th.shape[0], self.nz
        pts = [np.zeros(nz)]
        for i in range(nz):
            for sgn in (1.0, -1.0):
                e = np.zeros(nz)
                e[i] = sgn * _H
                pts.append(e)
        pairs = list(itertools.combinations(range(nz), 2))
        for i, j in pairs:
            e = np.zeros(nz)
            e[i] = e[j] = _H
            pts.append(e)
        kpts = len(pts)
        z = np.repeat(np.asarray(pts)[None], g, axis=0).reshape(g * kpts, nz)
        jj, pos = self.costs(np.repeat(th, kpts, axis=0), z)
        f = jj.sum(axis=1).reshape(g, kpts)
        pos = pos.reshape(g, kpts, self.n)
        c = f[:, 0]
        grad = np.empty((g, nz))
        hess = np.empty((g, nz, nz))
        lin = np.empty((g, self.n, nz))
        for i in range(nz):
            fp, fm = f[:, 1 + 2 * i], f[:, 2 + 2 * i]
            grad[:, i] = (fp - fm) / (2 * _H)
            hess[:, i, i] = (fp + fm - 2 * c) / _H**2
            lin[:, :, i] = (pos[:, 1 + 2 * i] - pos[:, 0]) / _H
        for q, (i, j) in enumerate(pairs):
            fij = f[:, 1 + 2 * nz + q]
            val = (fij - c - _H * (grad[:, i] + grad[:, j])) / _H**2
            val = val - 0.5 * (hess[:, i, i] + hess[:, j, j])
            hess[:, i, j] = hess[:, j, i] = val
        return c, grad, hess, pos[:, 0], lin

    def constraints(self, pos0, lin):
        """Rows ``A z + b`` with bounds ``[lo, hi]`` and their names."""
        g = pos0.shape[0]
        rows, offs, lo, hi, names = [], [], [], [], []
        if math.isfinite(self.lmax):
            prev_b, prev_a = np.zeros(g), np.zeros((g, self.nz))
            for k in range(self.n):
                rows.append(lin[:, k] - prev_a)
                offs.append(pos0[:, k] - prev_b)
                lo.append(-self.lmax)
                hi.append(self.lmax)
                names.append(("max_step_length", k))
                prev_a, prev_b = lin[:, k], pos0[:, k]
        if self.foot:
            e = np.zeros((g, self.nz))
            e[:, -1] = 1.0
            rows.append(e)
            offs.append(np.zeros(g))
            lo.append(-self.rf)
            hi.append(self.rb)
            names.append(("capture_region", self.n - 1))
        if not rows:
            return np.zeros((g, 0, self.nz)), np.zeros((g, 0)), np.zeros(0), np.zeros(0), []
        return np.stack(rows, 1), np.stack(offs, 1), np.array(lo), np.array(hi), names

    def solve(self, th):
        """Exact QP over the landing points for durations ``th`` (G, N): value and ``z``."""
        c, grad, hess, pos0, lin = self.quadratic(th)
        a, b, lo, hi, _ = self.constraints(pos0, lin)
        g, nz, m = th.shape[0], self.nz, len(lo)
        best = np.full(g, np.inf)
        best_z = np.zeros((g, nz))
        for k in range(0, min(nz, m) + 1):
            for rows in itertools.combinations(range(m), k):
                for sides in itertools.product((0, 1), repeat=k):
                    target = np.array([(lo, hi)[s][r] for r, s in zip(rows, sides, strict=True)])
                    if any(lo[r] == hi[r] and s == 1 for r, s in zip(rows, sides, strict=True)):
                        continue
                    z = _kkt(hess, grad, a[:, list(rows)], target - b[:, list(rows)])
                    if z is None:
                        continue
                    val = np.einsum("gmn,gn->gm", a, z) + b
                    ok = np.all((val >= lo - _FEAS_TOL) & (val <= hi + _FEAS_TOL), axis=1)
                    obj = c + np.einsum("gn,gn->g", grad, z)
                    obj = obj + 0.5 * np.einsum("gn,gnm,gm->g", z, hess, z)
                    better = ok & np.isfinite(obj) & (obj < best)
                    best = np.where(better, obj, best)
                    best_z = np.where(better[:, None], z, best_z)
        return best, best_z


def _kkt(hess, grad, a, rhs):
    """Batched equality-constrained QP solve; ``None`` if singular for every case."""
    g, nz = grad.shape
    k = a.shape[1]
    if nz == 0:
        return np.zeros((g, 0))
    mat = np.zeros((g, nz + k, nz + k))
    mat[:, :nz, :nz] = hess
    mat[:, :nz, nz:] = np.swapaxes(a, 1, 2)
    mat[:, nz:, :nz] = a
    vec = np.concatenate([-grad, rhs], axis=1)
    # durations so long that the cost overflows give non-finite systems: no solution there
    finite = np.isfinite(mat).all(axis=(1, 2)) & np.isfinite(vec).all(axis=1)
    sol = np.full((g, nz + k), np.nan)
    if not finite.any():
        return sol[:, :nz]
    mat, vec = mat[finite], vec[finite]
    try:
        part = np.linalg.solve(mat, vec[..., None])[..., 0]
    except np.linalg.LinAlgError:
        part = np.einsum("gij,gj->gi", np.linalg.pinv(mat), vec)
        resid = np.einsum("gij,gj->gi", mat, part) - vec
        bad = np.linalg.norm(resid, axis=1) > 1e-8 * (1 + np.linalg.norm(vec, axis=1))
        part[bad] = np.nan
    sol[finite] = part
    return sol[:, :nz]


def _grid(lo, hi, n):
    per = max(3, min(41, int(GRID_BUDGET ** (1.0 / n))))
    axis = np.linspace(lo, hi, per) if hi > lo else np.array([lo])
    mesh = np.meshgrid(*([axis] * n), indexing="ij")
    return np.stack([m.reshape(-1) for m in mesh], axis=1), axis


def polynomial_plan(n_steps, state, theta_bounds, max_step_length, reach, pull, family, touchdown):
    """Optimal plan of a polynomial family; ``None`` when no grid point admits a plan.

    Returns the dimensionless plan ``(theta, positions, costs, peaks, capture_point)``:
    per-step ``omega0 T``, landing points [m], ``Jhat`` [m^2] and peak ``|u|`` [m], and the
    capture landing at the last touchdown [m].
    """
    lo, hi = theta_bounds
    prob = _Problem(n_steps, state, (lo, hi, max_step_length), reach, pull, family, touchdown)
    grid, axis = _grid(lo, hi, n_steps)
    vals = np.concatenate([prob.solve(grid[i : i + 2000])[0] for i in range(0, len(grid), 2000)])
    if not np.any(np.isfinite(vals)):
        return None
    starts = []
    spacing = (axis[1] - axis[0]) if len(axis) > 1 else 1.0
    for i in np.argsort(vals):
        if not np.isfinite(vals[i]) or len(starts) == 3:
            break
        if all(np.max(np.abs(grid[i] - grid[j])) > 1.5 * spacing for j in starts):
            starts.append(i)
    best_th, best_v = grid[starts[0]], vals[starts[0]]
    best_z = None
    for i in starts:
        th, v = grid[i], vals[i]
        z = prob.solve(th[None])[1][0]
        th2, z2, v2 = _polish(prob, th, z, v)
        if v2 < v:
            th, z, v = th2, z2, v2
        if v < best_v or best_z is None:
            best_th, best_z, best_v = th, z, v
    return _finish(prob, np.asarray(best_th, float), np.asarray(best_z, float))


def _violation(prob, th, z):
    """Largest constraint violation [m] of the plan (durations ``th``, landing vars ``z``)."""
    pos = prob.walk(th[None], z[None])["pos"][0]
    worst = 0.0
    if math.isfinite(prob.lmax):
        worst = max(worst, float(np.max(np.abs(np.diff(np.concatenate([[0.0], pos]))))) - prob.lmax)
    if prob.foot:
        worst = max(worst, -prob.rf - z[-1], z[-1] - prob.rb)
    return worst


def _polish(prob, th, z, value):
    """SLSQP on all plan variables (durations and landing points) from a grid optimum.

    Handles optima on the curved boundary of the feasible duration set (several step-length
    constraints active), where the reduced cost is ``inf`` on one side.
    """
    from scipy.optimize import minimize

    n, nz = prob.n, prob.nz
    scale = max(value, 1e-12)

    def split(x):
        return np.asarray(x[:n], float), np.asarray(x[n:], float)

    def objective(x):
        t, zz = split(x)
        return float(prob.costs(t[None], zz[None])[0].sum()) / scale

    cons = []
    if math.isfinite(prob.lmax):

        def lengths(x):
            t, zz = split(x)
            pos = prob.walk(t[None], zz[None])["pos"][0]
            d = np.diff(np.concatenate([[0.0], pos]))
            return np.concatenate([prob.lmax - d, prob.lmax + d])

        cons.append({"type": "ineq", "fun": lengths})
    bounds = [(prob.lo, prob.hi)] * n + [(None, None)] * (nz - (1 if prob.foot else 0))
    if prob.foot:
        bounds.append((-prob.rf, prob.rb))
    x0 = np.concatenate([th, z])
    try:
        res = minimize(
            objective,
            x0,
            method="SLSQP",
            bounds=bounds,
            constraints=cons,
            options={"ftol": 1e-14, "maxiter": 200},
        )
    except (ValueError, np.linalg.LinAlgError):  # pragma: no cover - defensive
        return th, z, value
    t, zz = split(res.x)
    t = np.clip(t, prob.lo, prob.hi)
    v = float(prob.costs(t[None], zz[None])[0].sum())
    if not np.isfinite(v) or _violation(prob, t, zz) > 1e-9:
        return th, z, value
    return t, zz, v


def _finish(prob, th, z):
    """Dimensionless plan: durations, landing points, costs, peaks, capture point."""
    z = z[None]
    data = prob.walk(th[None], z)
    j, pos = prob.costs(th[None], z)
    peak = forced_peak_control(
        th[None], *prob.swing_args(data), family=prob.family, touchdown=prob.touchdown
    )
    return th, pos[0], j[0], peak[0], float(data["xi"][0, -1])
