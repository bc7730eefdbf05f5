"""The duration grid's table of the reduced cost ``J*`` (built once per process, read-only).

:func:`lipsl.recovery.region_cost.region_grid` reads, for every grid duration ``Theta_k``, the
state-independent quantities of the closed form: :func:`lipsl.step.capture_cost.capture_table`
and four more rows from ``region_cost.G_ROW``.
"""

from __future__ import annotations

import threading

import numpy as np

from ..model.compiled import njit
from ..step.capture_cost import capture_table
from ..swing.pull_response import series_rows
from . import region_cost as R

__all__ = ["region_table"]

_TABLE: list = []
_LOCK = threading.Lock()


@njit
def _ratio_gain_rows(w12, w22, det, ratio, gain):
    for i in range(w12.size):
        ratio[i], gain[i] = R.ratio_gain(w12[i], w22[i], det[i])


def region_table() -> np.ndarray:
    """The grid table of :func:`~lipsl.recovery.region_cost.region_grid` (built once, read-only).

    :func:`lipsl.step.capture_cost.capture_table` with four more rows from ``region_cost.G_ROW``:
    the series ``g/2, g'/2`` of the pull's response at ``Theta_k < 2``
    (:func:`lipsl.swing.pull_response.series_rows`; NaN beyond), then
    :func:`~lipsl.recovery.region_cost.ratio_gain` of the Gramian (``W12/W22, W22/det``).
    """
    if not _TABLE:
        with _LOCK:
            if not _TABLE:
                base = capture_table()
                tab = np.empty((R.G_ROW + 4, base.shape[1]))
                tab[: R.G_ROW] = base
                series_rows(base[0], tab[R.G_ROW], tab[R.G_ROW + 1])
                _ratio_gain_rows(base[9], base[10], base[11], tab[R.G_ROW + 2], tab[R.G_ROW + 3])
                tab.flags.writeable = False
                _TABLE.append(tab)
    return _TABLE[0]
