r"""The step location + timing QP of Khadiv et al. (2016, 2020), in one plane or two.

Variables ``u`` (landing point per plane), ``tau = exp(omega0 T)`` (shared) and ``b`` (DCM
offset per plane); cost ``alpha1 |u - u_nom|^2 + alpha2 (tau - tau_nom)^2 + alpha3 |b -
b_nom|^2``; constraints ``u + b = (xi0 - u0) tau + u0`` per plane, bounds on ``u`` (step
length, step widths) and on ``tau`` (duration range). See :mod:`lipsl.baselines.dcm_timing`
for the model and its defaults. Solvers: ``quadprog`` (extra ``lipsl[qp]``) or SciPy's
bounded least squares on the problem with ``b`` eliminated; both exact for this convex QP.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.validation import InputError, check_choice, check_scalar
from .capture_point import check_legs
from .frontal import LateralLegs

__all__ = ["SOLVERS", "DcmQpSolution", "DcmWeights", "solve_dcm_qp"]

SOLVERS = ("auto", "quadprog", "scipy")


@dataclass(frozen=True)
class DcmWeights:
    """Weights of the DCM step-timing QP (Khadiv et al. 2020).

    Parameters
    ----------
    step_position : float
        alpha1, on (u_T - u_nom)^2 [1/m^2].
    tau : float
        alpha2, on (tau - tau_nom)^2 [-].
    dcm_offset : float
        alpha3, on (b - b_nom)^2 [1/m^2].
    """

    step_position: float = 1.0
    tau: float = 5.0
    dcm_offset: float = 100.0

    def __post_init__(self) -> None:
        for name in ("step_position", "tau", "dcm_offset"):
            value = check_scalar(f"dcm weight {name}", getattr(self, name))
            object.__setattr__(self, name, value)


@dataclass(frozen=True)
class DcmQpSolution:
    """Solution of the DCM step-timing QP.

    Parameters
    ----------
    step_position : float
        u_T [m] from the stance foot.
    tau : float
        exp(omega0 T) [-].
    dcm_offset : float
        b = xi(T) - u_T [m].
    cost : float
        Optimal QP cost [-].
    active_bounds : tuple of str
        Bounds at their limit: ``"max_step_length"``, ``"min_duration"``, ``"max_duration"``
        (in 3D also ``"min_step_width"``, ``"max_step_width"``).
    solver : str
        ``"quadprog"`` or ``"scipy"``.
    step_position_y, dcm_offset_y : float
        The lateral landing point u_y [m] and DCM offset b_y [m] (0 in one plane).
    """

    step_position: float
    tau: float
    dcm_offset: float
    cost: float
    active_bounds: tuple[str, ...]
    solver: str
    step_position_y: float = 0.0
    dcm_offset_y: float = 0.0


def _pick_solver(solver: str) -> str:
    check_choice("solver", solver, SOLVERS)
    if solver == "scipy":
        return solver
    try:
        import quadprog  # noqa: F401
    except ImportError:
        if solver == "quadprog":
            raise ImportError(
                "solver='quadprog' needs quadprog: pip install 'lipsl[qp]' (or use solver='scipy')"
            ) from None
        return "scipy"
    return "quadprog"


def _solve_quadprog(alpha, nominal, slope, u_bounds, tau_bounds):
    """(u, tau, b) per plane from quadprog; x = (u_1..u_n, tau, b_1..b_n), C^T x >= rhs."""
    import quadprog

    (a1, a2, a3), (u_nom, tau_nom, b_nom) = alpha, nominal
    n = len(slope)
    size = 2 * n + 1
    g = 2.0 * np.diag([a1] * n + [a2] + [a3] * n)
    a = 2.0 * np.concatenate([a1 * np.asarray(u_nom), [a2 * tau_nom], a3 * np.asarray(b_nom)])
    cols, rhs = [], []
    for i in range(n):  # equalities first: u_i - slope_i tau + b_i = 0 (stance foot at 0)
        col = np.zeros(size)
        col[i], col[n], col[n + 1 + i] = 1.0, -slope[i], 1.0
        cols.append(col)
        rhs.append(0.0)
    unit = np.eye(size)
    cols += [unit[n], -unit[n]]
    rhs += [tau_bounds[0], -tau_bounds[1]]
    for i, (lo, hi) in enumerate(u_bounds):
        if math.isfinite(lo):
            cols.append(unit[i])
            rhs.append(lo)
        if math.isfinite(hi):
            cols.append(-unit[i])
            rhs.append(-hi)
    x = quadprog.solve_qp(g, a, np.column_stack(cols), np.array(rhs), n)[0]
    return [float(v) for v in x[:n]], float(x[n]), [float(v) for v in x[n + 1 :]]


def _solve_bvls(alpha, nominal, slope, u_bounds, tau_bounds):
    """(u, tau, b) per plane from SciPy's bounded least squares with b eliminated."""
    s1, s2, s3 = (math.sqrt(a) for a in alpha)
    u_nom, tau_nom, b_nom = nominal
    n = len(slope)
    # b_i = slope_i tau - u_i: residuals sqrt(alpha) (value - nominal), variables (u, tau)
    mat = np.zeros((2 * n + 1, n + 1))
    rhs = np.zeros(2 * n + 1)
    for i in range(n):
        mat[i, i], rhs[i] = s1, s1 * u_nom[i]
        mat[n + 1 + i, i], mat[n + 1 + i, n] = -s3, s3 * slope[i]
        rhs[n + 1 + i] = s3 * b_nom[i]
    mat[n, n], rhs[n] = s2, s2 * tau_nom
    lo = np.array([b[0] for b in u_bounds] + [tau_bounds[0]])
    hi = np.array([b[1] for b in u_bounds] + [tau_bounds[1]])
    fixed = lo == hi  # lsq_linear needs lo < hi: a variable with equal bounds is a constant
    x = lo.copy()
    if not fixed.all():
        free = ~fixed
        rest = rhs - mat[:, fixed] @ lo[fixed]
        from scipy.optimize import lsq_linear  # imported where used: CLI start-up time

        res = lsq_linear(mat[:, free], rest, bounds=(lo[free], hi[free]), method="bvls", tol=1e-12)
        x[free] = res.x
    x = [min(max(float(v), lo[i]), hi[i]) for i, v in enumerate(x)]
    u, tau = x[:n], x[n]
    return u, tau, [slope[i] * tau - u[i] for i in range(n)]


def _active(u, tau, u_bounds, tau_min, tau_max, names) -> tuple[str, ...]:
    """Names of the bounds at their limit (relative tolerance 1e-9)."""
    tol = 1e-9
    active = []
    for value, (lo, hi), (lo_name, hi_name) in zip(u, u_bounds, names, strict=True):
        for bound, name in ((lo, lo_name), (hi, hi_name)):
            if math.isfinite(bound) and abs(value - bound) <= tol * max(1.0, abs(bound)):
                if name not in active:
                    active.append(name)
    if abs(tau - tau_min) <= tol * tau_min:
        active.append("min_duration")
    if abs(tau - tau_max) <= tol * tau_max and tau_max > tau_min:
        active.append("max_duration")
    return tuple(active)


def solve_dcm_qp(
    xi0: float,
    *,
    u0: float = 0.0,
    u_nom: float,
    tau_nom: float,
    b_nom: float,
    tau_min: float,
    tau_max: float,
    max_step_length: float | None,
    weights: DcmWeights,
    solver: str = "auto",
    xi0_y: float | None = None,
    u_nom_y: float = 0.0,
    b_nom_y: float = 0.0,
    legs: LateralLegs | None = None,
) -> DcmQpSolution:
    """Solve the DCM step-timing QP of Khadiv et al. (2020), in one plane or two.

    Parameters
    ----------
    xi0 : float
        DCM (ICP) at the current time, here lift-off [m].
    u0 : float, optional
        Current stance foot position [m], default 0.
    u_nom, tau_nom, b_nom : float
        Nominal landing [m], tau [-] and DCM offset [m].
    tau_min, tau_max : float
        Bounds on tau = exp(omega0 T) [-], 1 <= tau_min <= tau_max.
    max_step_length : float or None
        Bound |u_T - u0| <= l_max [m]; None = unbounded.
    weights : DcmWeights
        alpha1, alpha2, alpha3 (the same in both planes).
    solver : {"auto", "quadprog", "scipy"}
        ``auto`` uses quadprog when installed, else SciPy.
    xi0_y : float or None, optional
        Lateral DCM at lift-off [m] (stance foot at y = 0); given, the QP has both planes
        with one shared tau.
    u_nom_y, b_nom_y : float, optional
        Nominal lateral landing and DCM offset [m], default 0.
    legs : LateralLegs or None, optional
        Lateral leg rules, bounds on u_y (with ``xi0_y``).

    Returns
    -------
    DcmQpSolution
    """
    if tau_min > tau_max:
        raise InputError(f"tau_min must not exceed tau_max (got {tau_min!r} > {tau_max!r})")
    a1, a2, a3 = weights.step_position, weights.tau, weights.dcm_offset
    l_max = math.inf if max_step_length is None else max_step_length
    slope = [xi0 - u0]
    u_nom_v, b_nom_v = [u_nom - u0], [b_nom]
    bounds = [(-l_max, l_max)]
    names = [("max_step_length", "max_step_length")]
    if xi0_y is not None:
        legs = check_legs(legs)
        slope.append(xi0_y)
        u_nom_v.append(u_nom_y)
        b_nom_v.append(b_nom_y)
        bounds.append(legs.bounds())
        names.append(_width_names(legs))
    used = _pick_solver(solver)
    solve = _solve_quadprog if used == "quadprog" else _solve_bvls
    u, tau, b = solve((a1, a2, a3), (u_nom_v, tau_nom, b_nom_v), slope, bounds,
                      (tau_min, tau_max))  # fmt: skip
    cost = a2 * (tau - tau_nom) ** 2 + sum(
        a1 * (ui - un) ** 2 + a3 * (bi - bn) ** 2
        for ui, un, bi, bn in zip(u, u_nom_v, b, b_nom_v, strict=True)
    )
    active = _active(u, tau, bounds, tau_min, tau_max, names)
    lateral = (u[1], b[1]) if xi0_y is not None else (0.0, 0.0)
    return DcmQpSolution(u[0] + u0, tau, b[0], float(cost), active, used, *lateral)


def _width_names(legs: LateralLegs) -> tuple[str, str]:
    """Names of the lower and upper bounds of u_y (which rule each one is)."""
    inner = "min_step_width" if legs.min_step_width is not None else "max_step_width"
    return ("max_step_width", inner) if legs.side < 0 else (inner, "max_step_width")
