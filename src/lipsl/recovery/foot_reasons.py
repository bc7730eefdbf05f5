"""Why a finite-foot or pull case takes no step, or none is possible: the ``reason`` lines.

:func:`reasons` writes them for a batch (one formatted line per case without a step),
:func:`reason` for one case; both read the rows of
:func:`lipsl.recovery.finite_foot.solve_steps` (columns :data:`COL`).
"""

from __future__ import annotations

import math

import numpy as np

from . import finite_foot as F

__all__ = ["COL", "reason", "reasons"]

#: Column of each output of :func:`lipsl.recovery.finite_foot.solve_step`.
COL = {name: i for i, name in enumerate(F.OUT)}


def reasons(out, a, p, w, t_min, status):
    """The ``reason`` field of a batch (``None`` for a step) from the solver's rows ``out``."""
    lines = np.full(status.size, None, dtype=object)
    s = F.R.N_PARAMS
    # no step: one formatted line per case (the common non-step answer of a finite foot)
    idx = np.flatnonzero(status == F.NO_STEP)
    if idx.size:
        xi, xi_y = out[COL["xi_x"], idx].tolist(), out[COL["xi_y"], idx].tolist()
        lo, hi = p[idx, s].tolist(), p[idx, s + 1].tolist()
        if p[:, F.R._LAT].any():
            lo_y, hi_y = p[idx, s + 2].tolist(), p[idx, s + 3].tolist()
            rows = zip(xi, xi_y, lo, hi, lo_y, hi_y, strict=True)
            lines[idx] = [_NO_STEP_3D.format(a, b, c, d, e, f) for a, b, c, d, e, f in rows]
        else:
            lines[idx] = [_NO_STEP.format(a, c, d) for a, c, d in zip(xi, lo, hi, strict=True)]
        point = (p[idx, s] == 0.0) & (p[idx, s + 1] == 0.0)
        for i in idx[point]:
            lines[i] = reason(F.NO_STEP, out[:, i], p[i], 0.0, 0.0)
    for i in np.flatnonzero((status != F.STEP) & (status != F.NO_STEP)):
        lines[i] = reason(int(status[i]), out[:, i], p[i], float(t_min[i]), float(w[i] * t_min[i]))
    return lines


_NO_STEP = (
    "no step needed: the capture point lies within the stance foot's CoP range "
    "(xi0 = {:.3g} m in [{:.3g}, {:.3g}] m)"
)
_NO_STEP_3D = (
    "no step needed: the capture point lies within the stance foot's CoP range "
    "(xi0 = ({:.3g}, {:.3g}) m in [{:.3g}, {:.3g}] m x [{:.3g}, {:.3g}] m)"
)


def reason(status, o, p, t_min, th_min):
    """The reason of one case without a step: its output row ``o``, case row ``p``."""
    xi, xi_y = o[COL["xi_x"]], o[COL["xi_y"]]
    s = F.R.N_PARAMS
    where = f"xi0 = {xi:.3g} m" if p[F.R._LAT] == 0 else f"xi0 = ({xi:.3g}, {xi_y:.3g}) m"
    if status == F.NO_STEP:
        if p[s] == p[s + 1] == 0.0 and p[s + 2] == p[s + 3] == 0.0:
            return (
                f"no step needed: the capture point at lift-off lies on the stance foot ({where})"
            )
        if p[F.R._LAT] == 0:
            return _NO_STEP.format(xi, p[s], p[s + 1])
        return _NO_STEP_3D.format(xi, xi_y, p[s], p[s + 1], p[s + 2], p[s + 3])
    if status == F.NO_X:
        reach = abs(xi) * math.exp(th_min)
        side = p[5] if xi >= 0 else p[6]
        return (
            f"max_step_length: even the shortest step (min_duration = {t_min:.6g} s) has its "
            f"capture point {reach:.4g} m from the stance foot, beyond max_step_length + CoP "
            f"reach = {p[8] + side:.6g} m"
        )
    if status == F.NO_Y:
        return (
            f"min_step_width/max_step_width: the lateral capture point (xi0_y = {xi_y:.3g} m) "
            "cannot be reached by a landing between the step-width limits at any admissible "
            "duration, even with the foot's CoP reach (a capture point on the stance side "
            "needs several steps, each by the other foot)"
        )
    return "no duration lets the foot land in both planes' capture regions within the limits"
