"""The lift-off states a waist pull gives a batch: float columns, a dictionary per case on demand.

A pull's ``extras["liftoff_state"]`` of :func:`lipsl.predict` shows, for a batch, an object
array of dictionaries ``{"x0", "v0", "time", "pull_residual"}`` (with ``"y0"``, ``"vy0"``
after ``"v0"`` in 3D), one per case. Writing them out is Python work per case (a sixth of a
100,000-case batch of lateral pulls in cProfile, issue 15), so a batch keeps
:class:`LiftoffStates`, the columns as float arrays: :class:`lipsl.Prediction` writes the
dictionaries out when a user first reads the extras (:meth:`LiftoffStates.objects`), indexing
gives one case's dictionary or the columns of the cases picked, and the plausibility checks
read the columns directly (:meth:`LiftoffStates.column`).
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable
from typing import Any

import numpy as np

__all__ = ["KEYS", "KEYS_3D", "LiftoffStates"]

#: The keys of one case's dictionary, in order: sagittal, and with the frontal plane.
KEYS = ("x0", "v0", "time", "pull_residual")
KEYS_3D = ("x0", "v0", "y0", "vy0", "time", "pull_residual")


class LiftoffStates:
    """The lift-off states of a batch of pulled cases, one float array per key.

    Parameters
    ----------
    columns : dict of str to ndarray
        ``x0`` [m], ``v0`` [m/s], optionally ``y0`` [m] and ``vy0`` [m/s], ``time`` [s] (the
        lift-off time from the pull's onset time zero: ``pull_onset + reaction_time``) and
        ``pull_residual`` [s] (how long the pull still acts after lift-off), each of the
        batch's shape, in the order of :data:`KEYS` or :data:`KEYS_3D` (the order of each
        case's dictionary).
    """

    def __init__(self, columns: dict[str, np.ndarray]) -> None:
        if tuple(columns) not in (KEYS, KEYS_3D):
            raise ValueError(f"lift-off state columns must be {KEYS} or {KEYS_3D}")
        self.columns = {k: np.asarray(v, dtype=float) for k, v in columns.items()}
        self.shape: tuple[int, ...] = np.shape(self.columns["x0"])

    def reshape(self, shape: tuple[int, ...]) -> LiftoffStates:
        """The same states with the columns reshaped to ``shape``."""
        return LiftoffStates({k: v.reshape(shape) for k, v in self.columns.items()})

    def column(self, key: str) -> np.ndarray:
        """The float array of ``key`` (zeros for ``y0``/``vy0`` of sagittal states) [m, m/s, s]."""
        out = self.columns.get(key)
        return np.zeros(self.shape) if out is None else out

    def __getitem__(self, index: Any) -> dict[str, float] | LiftoffStates:
        """One case's dictionary (Python floats), or the states of the cases ``index`` picks."""
        picked = {k: v[index] for k, v in self.columns.items()}
        if np.ndim(picked["x0"]) == 0:
            return {k: float(v) for k, v in picked.items()}
        return LiftoffStates(picked)

    def objects(self) -> np.ndarray:
        """The object array of the batch's shape holding one dictionary per case."""
        n = int(np.prod(self.shape))
        cols = [_floats(v.reshape(-1)) for v in self.columns.values()]
        keys = tuple(self.columns)
        if keys == KEYS_3D:  # one dictionary display per case: the cheapest way to build them
            rows: Iterable[dict] = (
                {"x0": a, "v0": b, "y0": c, "vy0": d, "time": t, "pull_residual": r}
                for a, b, c, d, t, r in zip(*cols, strict=True)
            )
        else:
            rows = (
                {"x0": a, "v0": b, "time": t, "pull_residual": r}
                for a, b, t, r in zip(*cols, strict=True)
            )
        return np.fromiter(rows, dtype=object, count=n).reshape(self.shape)


def _floats(v: np.ndarray) -> Iterable[float]:
    """The Python floats of ``v``: one float repeated when all have the same bits, else a list."""
    bits = v.view(np.int64) if v.flags.c_contiguous else np.ascontiguousarray(v).view(np.int64)
    if v.size and (bits == bits[0]).all():
        return itertools.repeat(float(v[0]), v.size)
    return v.tolist()
