r"""The global duration search: one compiled implementation for every cost of ``Theta``.

:func:`search` finds the global minimum of a cost ``J(Theta)`` over ``[lo, hi]`` for one case.
It is generic over the cost: the caller passes two compiled functions (a *cost evaluator*,
protocol in ``docs/theory.md`` and ``docs/engine.md`` section 3),

* ``cost(theta, p, order) -> (j, dj, d2j)``: the cost at ``theta`` and, when ``order`` is
  2, its first two derivatives in ``Theta`` (``order`` 0: only ``j`` is used);
* ``grid(p, tab, k0, m, out)``: ``out[i] = J(Theta_{k0 + i})`` for ``i < m`` on the universal
  grid ``Theta_k = k`` :data:`GRID_STEP`, bit for bit the value ``cost`` gives there;
  ``tab`` is the table of :func:`lipsl.step.capture_cost.capture_table` (per-``Theta_k``
  trigonometric, exponential and Gramian coefficients) for evaluators that use it;

with ``p`` a float array of the case's parameters. A jitted function passed to a jitted
function is a compile-time constant, so each model's block loop that calls
``search(its_cost, its_grid, ...)`` is specialised and inlined (and cached on disk).

Algorithm (the guarantees of issue 12):

1. ``J(lo)``, ``J(hi)`` and ``J`` on every grid point strictly inside ``(lo, hi)``.
2. The sequence ``S = [J(lo), J(Theta_k0), .., J(Theta_k1), J(hi)]``: where it falls then rises
   (one discrete minimum, the usual case) Newton starts from the parabola through the discrete
   minimum and its neighbours; otherwise the :data:`CANDIDATES` best discrete local minima
   (period ~pi in ``Theta``: the swing pendulum's own oscillation) are refined and compared.
3. Refinement: safeguarded Newton (rtsafe) on ``J' = 0`` inside the bracket of the neighbouring
   samples, bisection where a step leaves it or the curvature is not positive; it stops when
   its step is below ``step_tol`` and evaluates ``J`` there exactly; near a zero-cost step one
   more Newton step brings ``J`` down to rounding.
4. The interval ends are candidates too; costs within :data:`TIE_RTOL` relative plus
   ``scale`` (the caller's :data:`TIE_ATOL` ``|z|^2``) tie, and the shorter duration wins.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.compiled import njit

__all__ = [
    "CANDIDATES",
    "FD_STEP",
    "GRID_STEP",
    "MAX_ITERATIONS",
    "THETA_MAX",
    "TIE_ATOL",
    "TIE_RTOL",
    "better",
    "central_differences",
    "newton",
    "search",
]

#: Grid spacing of the global search in dimensionless time omega0 T [-].
GRID_STEP = 0.05
#: Largest dimensionless duration searched: ``e^Theta`` (the landing point grows so) leaves
#: the float range near 709.
THETA_MAX = 700.0
#: Relative cost difference below which two durations tie (the shorter one is kept).
TIE_RTOL = 1e-11
#: Absolute tie tolerance per unit ``|z|^2`` (sum of the squared dimensionless lift-off
#: states of both planes) [-].
TIE_ATOL = 1e-18
#: Discrete local minima refined per case (best first; most cases have one).
CANDIDATES = 3
#: Newton iteration cap.
MAX_ITERATIONS = 40
#: Central-difference step in Theta for evaluators without analytic derivatives (their
#: Newton ``step_tol`` is then 1e-7).
FD_STEP = 2e-5
#: Converged costs below this multiple of the absolute tie tolerance get one more Newton step.
_POLISH = 1e6
_INF = math.inf


@njit
def central_differences(j0, jm, jp, h):
    """``(J, J', J'')`` from the costs at ``Theta`` and ``Theta -/+ h`` (central differences)."""
    return j0, (jp - jm) / (2.0 * h), (jp - 2.0 * j0 + jm) / (h * h)


@njit
def better(t, j, t_ref, j_ref, scale):
    """``(t, j)`` beats ``(t_ref, j_ref)``: lower cost, or a tie and the shorter duration.

    Costs tie within :data:`TIE_RTOL` relative plus ``scale``: e.g. the free-touchdown cost
    vanishes at every duration where the free swing passes through the capture point, and
    those zeros are rounding noise. An infinite cost never wins.
    """
    if not j < _INF:
        return False
    tol = TIE_RTOL * max(j, j_ref) + scale
    return j < j_ref - tol or (j <= j_ref + tol and t < t_ref)


@njit
def _value(cost, theta, p):
    j = cost(theta, p, 0)[0]
    return j if j == j else _INF


@njit
def newton(cost, p, theta, lo, hi, scale, step_tol):
    """Safeguarded Newton iteration on ``J' = 0`` in ``[lo, hi]``; returns ``(theta, J)``.

    The bracket shrinks with the sign of ``J'``; a Newton step that leaves it, or meets
    non-positive curvature, is replaced by bisection. At a converged step (below
    ``step_tol``; quadratic convergence puts it within ~``step_tol^2`` of the stationary
    point) the cost is evaluated exactly, and once more after one extra Newton step when it
    is below ``_POLISH * scale`` (so that zero-cost steps tie at rounding level).
    """
    for _ in range(MAX_ITERATIONS):
        j, g, c = cost(theta, p, 2)
        if j != j:
            j = _INF
        if g < 0:
            lo = theta
        elif g > 0:
            hi = theta
        step = -g / c
        new = theta + step
        ok = c > 0 and lo <= new <= hi
        if ok and abs(step) <= step_tol:
            j = _value(cost, new, p)
            if j <= _POLISH * scale:
                j0, g, c = cost(new, p, 2)
                step = -g / c
                if c > 0 and abs(step) <= step_tol:
                    j1 = _value(cost, new + step, p)
                    if j1 < j0:
                        return new + step, j1
            return new, j
        if hi - lo <= step_tol or not math.isfinite(j):
            return theta, j
        theta = new if ok else 0.5 * (lo + hi)
    return theta, _value(cost, theta, p)


@njit
def _parabola(tl, tc, tr, jl, jc, jr):
    """Vertex of the parabola through three samples, kept in ``[tl, tr]`` (else ``tc``)."""
    s1 = (jc - jl) / (tc - tl)
    s2 = (jr - jc) / (tr - tc)
    curv = (s2 - s1) / (tr - tl)
    vertex = 0.5 * (tl + tc) - s1 / (2.0 * curv)
    if not (curv > 0 and math.isfinite(vertex) and math.isfinite(jc - curv * (vertex - tc) ** 2)):
        return tc
    return min(max(vertex, tl), tr)


@njit
def _s_pos(i, m, k0, lo, hi):
    """Position of element ``i`` of ``S = [lo, grid.., hi]`` (clamped to the ends)."""
    if i <= 0:
        return lo
    if i >= m + 1:
        return hi
    return (k0 + i - 1) * GRID_STEP


@njit
def _s_val(i, m, g, j_lo, j_hi):
    """Value of element ``i`` of ``S`` (``inf`` outside it)."""
    if i < 0 or i > m + 1:
        return _INF
    if i == 0:
        return j_lo
    if i == m + 1:
        return j_hi
    return g[i - 1]


@njit
def _refine(cost, p, k, m, k0, lo, hi, g, j_lo, j_hi, scale, step_tol):
    """Newton from the parabola through ``S[k-1], S[k], S[k+1]``, inside their bracket."""
    tl, tc, tr = (
        _s_pos(k - 1, m, k0, lo, hi),
        _s_pos(k, m, k0, lo, hi),
        _s_pos(k + 1, m, k0, lo, hi),
    )
    jl, jc, jr = (
        _s_val(k - 1, m, g, j_lo, j_hi),
        _s_val(k, m, g, j_lo, j_hi),
        _s_val(k + 1, m, g, j_lo, j_hi),
    )
    start = _parabola(tl, tc, tr, jl, jc, jr)
    return newton(cost, p, start, tl, tr, scale, step_tol)


@njit
def _candidates(cost, p, m, k0, lo, hi, g, j_lo, j_hi, scale, step_tol):
    """Refine the best :data:`CANDIDATES` discrete local minima of ``[inf, S, inf]``."""
    idx = np.empty(m + 2, dtype=np.int64)
    count = 0
    for i in range(m + 2):
        v = _s_val(i, m, g, j_lo, j_hi)
        if v < _s_val(i - 1, m, g, j_lo, j_hi) and v <= _s_val(i + 1, m, g, j_lo, j_hi):
            idx[count] = i
            count += 1
    theta, jbest = _INF, _INF
    for _ in range(min(CANDIDATES, count)):
        pick = -1
        for c in range(count):  # the smallest remaining value; ties: the earliest
            if idx[c] >= 0 and (
                pick < 0 or _s_val(idx[c], m, g, j_lo, j_hi) < _s_val(idx[pick], m, g, j_lo, j_hi)
            ):
                pick = c
        t, j = _refine(cost, p, idx[pick], m, k0, lo, hi, g, j_lo, j_hi, scale, step_tol)
        idx[pick] = -1
        if theta == _INF or better(t, j, theta, jbest, scale):
            theta, jbest = t, j
    return theta, jbest


@njit
def search(cost, grid, p, lo, hi, scale, tab, step_tol, work):
    """Global minimum of ``cost`` over ``Theta in [lo, hi]``: ``(theta, J)`` (module notes).

    Parameters
    ----------
    cost, grid : compiled functions
        The cost evaluator (module notes).
    p : numpy.ndarray
        The case's parameters, passed to ``cost`` and ``grid``.
    lo, hi : float
        Interval of ``Theta = omega0 T`` (``0 < lo <= hi <= THETA_MAX``).
    scale : float
        Absolute tie tolerance (:data:`TIE_ATOL` times the case's ``|z|^2``).
    tab : numpy.ndarray
        Table of per-``Theta_k`` coefficients for ``grid`` (rows beyond ``hi / GRID_STEP``).
    step_tol : float
        Newton's stopping step in ``Theta``.
    work : numpy.ndarray
        Scratch space for the grid values (allocated here when shorter than needed).

    Returns
    -------
    theta, jhat : float
        Optimal ``Theta`` and its cost (``inf`` when the cost overflows everywhere).
    """
    k0 = math.ceil(lo / GRID_STEP)
    k1 = math.floor(hi / GRID_STEP)
    if k0 * GRID_STEP <= lo:
        k0 += 1  # strictly inside the interval
    if k1 * GRID_STEP >= hi:
        k1 -= 1
    m = max(k1 - k0 + 1, 0)
    j_lo = _value(cost, lo, p)
    j_hi = _value(cost, hi, p)
    g = work if work.size >= m else np.empty(m)
    if m:
        grid(p, tab, k0, m, g)
    # the pattern of rises of S
    count = 0
    first = -1
    prev = j_lo
    for i in range(m + 1):
        v = g[i] if i < m else j_hi
        if v != v:
            v = _INF
            if i < m:
                g[i] = v
        if v > prev:
            count += 1
            if first < 0:
                first = i
        prev = v
    if count == 0 or count == m + 1 - first:
        # S falls then rises: one discrete minimum, at S index k (m + 1: the end hi)
        k = m + 1 if count == 0 else first
        theta, jbest = _refine(cost, p, k, m, k0, lo, hi, g, j_lo, j_hi, scale, step_tol)
    else:
        theta, jbest = _candidates(cost, p, m, k0, lo, hi, g, j_lo, j_hi, scale, step_tol)
    # the ends are candidates too
    if better(lo, j_lo, theta, jbest, scale):
        theta, jbest = lo, j_lo
    if better(hi, j_hi, theta, jbest, scale):
        theta, jbest = hi, j_hi
    return theta, jbest
