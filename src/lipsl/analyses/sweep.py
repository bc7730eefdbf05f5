"""Predictions over a range of perturbation magnitudes (the paper's headline analysis).

:func:`sweep` evaluates :func:`lipsl.predict` on ``num`` evenly spaced lift-off pelvis
velocities ``v0`` in ``[v0_min, v0_max]`` (batch evaluation, in chunks so that a progress
callback can be reported). For standing with feet together (``x0 = swing_x0 = swing_v0 = 0``)
the swing problem is linear in ``v0``, so the optimal duration is the same for every ``v0``
and the optimal step position is proportional to it (seed abstract; SPEC, "The recovery
step"). The result gives rows for a CSV table (headers with their units, see
:mod:`lipsl.analyses.tables`) and the JSON list of ``predict`` objects.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..baselines.options import split_options
from ..model.validation import InputError, check_finite
from ..predict import _OBJ, RESULT_FIELDS, Prediction, predict
from ..prediction import PLANE_FIELDS
from .tables import UNITS, column

__all__ = ["CSV_COLUMNS", "Sweep", "direction_vector", "sweep", "sweep_directions"]

#: Output columns of the CSV table, after ``v0`` and before the extension fields and inputs.
CSV_COLUMNS = RESULT_FIELDS
#: Number of chunks the sweep is split into when a progress callback is given.
PROGRESS_CHUNKS = 50


@dataclass(frozen=True)
class Sweep:
    """Predictions for a range of lift-off pelvis velocities.

    Attributes
    ----------
    v0 : numpy.ndarray
        Lift-off pelvis velocities [m/s].
    prediction : lipsl.Prediction
        Batch prediction of shape ``(num,)``.
    """

    v0: np.ndarray
    prediction: Any
    direction: np.ndarray | None = None
    speed: float | None = None

    def records(self) -> list[dict[str, Any]]:
        """List of ``predict`` JSON objects, one per case (NaN as ``None``).

        A sweep over push directions adds ``direction`` [deg] to each object.
        """
        records = self.prediction.records()
        if self.direction is not None:
            records = [
                {"direction": float(a), **r} for a, r in zip(self.direction, records, strict=True)
            ]
        return records

    def to_dict(self) -> dict[str, Any]:
        """JSON object: the range and ``predictions``, the list of ``predict`` objects.

        A sweep over v0 gives ``v0_min``, ``v0_max``, ``num``; one over push directions
        ``speed`` [m/s], ``direction_min``, ``direction_max`` [deg], ``num``.
        """
        if self.direction is not None:
            head: dict[str, Any] = {
                "speed": self.speed,
                "direction_min": float(self.direction[0]),
                "direction_max": float(self.direction[-1]),
            }
        else:
            head = {"v0_min": float(self.v0[0]), "v0_max": float(self.v0[-1])}
        return {**head, "num": int(self.v0.size), "predictions": self.records()}

    def rows(self) -> list[dict[str, Any]]:
        """Rows of the CSV table: ``v0``, the outputs, extension fields, every other input.

        Keys carry their unit suffix (``step_duration_s``, see :mod:`lipsl.analyses.tables`).
        Missing values (no step needed, infeasible) are empty strings; ``reason`` says why.
        ``active_constraints`` is a ``;``-separated list; a multi-step plan gives
        ``step<k>_<field>`` columns, a waist pull ``liftoff_<field>`` columns.
        """
        rows = []
        for rec in self.records():
            inputs = dict(rec["inputs"])
            row: dict[str, Any] = {}
            if "direction" in rec:
                row[column("direction")] = rec["direction"]
            row[column("v0")] = inputs.pop("v0", None)
            for name in CSV_COLUMNS:
                row[column(name)] = rec[name]
            for name, value in rec.items():
                if name not in CSV_COLUMNS and name not in ("inputs", "direction"):
                    row.update(_flat(name, value))
            for k, v in inputs.items():
                row[column(k)] = v
            rows.append({k: _csv_value(v) for k, v in row.items()})
        keys = list(dict.fromkeys(k for r in rows for k in r))
        return [{k: r.get(k, "") for k in keys} for r in rows]

    def write_csv(self, path: str | Path) -> Path:
        """Write :meth:`rows` to ``path`` (CSV with a header line) and return the path."""
        path = Path(path)
        rows = self.rows()
        with path.open("w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        return path


def _flat(name: str, value: Any) -> dict[str, Any]:
    """CSV cells of an extension field: scalars as they are, plans and states flattened."""
    if name == "steps":
        out = {}
        for k, st in enumerate(value or (), 1):
            for key, v in st.items():
                out[column(f"step{k}_{key.removeprefix('step_')}", UNITS.get(key))] = v
        return out
    if isinstance(value, dict):
        return {column(f"liftoff_{key}", UNITS.get(key)): v for key, v in value.items()}
    return {column(name): value}


def _csv_value(value: Any) -> Any:
    if isinstance(value, dict):  # inputs.derived: the rule of each derived body value
        return "; ".join(f"{k} = {v}" for k, v in value.items())
    if isinstance(value, list | tuple):
        return ";".join(str(v) for v in value)
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    return value


def _check_num(num: Any) -> int:
    if isinstance(num, bool) or not isinstance(num, int | np.integer) or num < 1:
        raise InputError(f"num must be a positive integer (got {num!r})")
    return int(num)


def sweep(
    v0_min: float = 0.1,
    v0_max: float = 1.0,
    num: int = 10,
    *,
    progress: Callable[[int, int], None] | None = None,
    **options: Any,
) -> Sweep:
    """Predict the optimal recovery step for ``num`` values of v0 in ``[v0_min, v0_max]``.

    Parameters
    ----------
    v0_min, v0_max : float
        Range of the lift-off pelvis velocity [m/s] (``v0_min <= v0_max``); ``num = 1``
        uses ``v0_min``.
    num : int
        Number of evenly spaced values (>= 1).
    progress : callable, optional
        Called as ``progress(done, total)`` after each chunk of cases.
    **options
        Every other keyword of :func:`lipsl.predict` (scalars: ``x0`` [m], ``swing_x0``
        [m], ``swing_v0`` [m/s], ``pelvis_height`` [m], ``body_mass`` [kg], ``foot_mass``
        [kg], ``gravity`` [m/s^2], ``trajectory``, ``touchdown_velocity``,
        ``min_duration`` [s], ``max_duration`` [s], ``max_step_length`` [m],
        ``max_torque`` [N m], ``cop_front``/``cop_back`` [m], ``max_steps``), and
        ``body_height`` [m]: the pelvis height and foot mass not given follow from the
        height and mass given (:class:`lipsl.baselines.options.BodyOptions`). A waist pull
        sets the lift-off state itself and is refused.

    Returns
    -------
    Sweep
    """
    if "v0" in options:
        raise InputError("v0 is set by v0_min, v0_max and num in a sweep")
    options = _scalar_options(options, ())
    lo = float(check_finite("v0_min", v0_min))
    hi = float(check_finite("v0_max", v0_max))
    num = _check_num(num)
    if lo > hi:
        raise InputError(f"v0_min must not exceed v0_max (got {lo!r} > {hi!r})")
    v0 = np.linspace(lo, hi, num)
    return Sweep(v0=v0, prediction=_run(v0, {}, options, progress))


def _run(v0: np.ndarray, arrays: dict[str, np.ndarray], options, progress) -> Any:
    """Batch predictions of the swept values (in chunks when progress is reported)."""
    if progress is None:
        return predict(v0, **arrays, **options)
    parts = []
    num = v0.size
    done = 0
    for idx in np.array_split(np.arange(num), min(num, PROGRESS_CHUNKS)):
        parts.append(predict(v0[idx], **{k: a[idx] for k, a in arrays.items()}, **options))
        done += idx.size
        progress(done, num)
    return _concatenate(parts)


def _scalar_options(options: dict[str, Any], swept: tuple[str, ...]) -> dict[str, Any]:
    """The fixed options of a sweep: resolved body, no swept name, no pull, scalars only."""
    for name in swept:
        if name in options:
            raise InputError(f"{name} is set by the swept range in a sweep")
    if options.get("pull_force") is not None:
        raise InputError(
            "pull_force cannot be swept over v0: a waist pull sets the lift-off state itself"
        )
    group, _, options = split_options(options)
    options.update(group.predict_kwargs())
    for k, v in options.items():
        if np.ndim(v):
            raise InputError(f"{k} must be a scalar in a sweep (got shape {np.shape(v)})")
    return options


def direction_vector(angle: Any) -> tuple[np.ndarray, np.ndarray]:
    """``(cos a, sin a)`` of directions ``a`` [deg], exact (0, +-1) at multiples of 90 deg."""
    a = np.asarray(angle, dtype=float)
    rad = np.radians(a)
    cos, sin = np.cos(rad), np.sin(rad)
    quarter = np.mod(a, 90.0) == 0.0
    k = np.mod(np.round(a / 90.0), 4)
    cos = np.where(quarter, np.select([k == 0, k == 2], [1.0, -1.0], 0.0), cos)
    sin = np.where(quarter, np.select([k == 1, k == 3], [1.0, -1.0], 0.0), sin)
    return cos, sin


def sweep_directions(
    speed: float = 0.4,
    direction_min: float = -90.0,
    direction_max: float = 90.0,
    num: int = 7,
    *,
    progress: Callable[[int, int], None] | None = None,
    **options: Any,
) -> Sweep:
    """Predict the recovery step for pushes of one speed in ``num`` directions (3D).

    The pelvis velocity at lift-off is ``speed`` in the direction ``a`` [deg] measured from
    forward (+x) toward the left (+y): ``v0 = speed cos a``, ``vy0 = speed sin a``; so 0 is
    a push forward, 90 to the left, -90 to the right, 180 backward.

    Parameters
    ----------
    speed : float
        Pelvis speed at lift-off [m/s] (>= 0).
    direction_min, direction_max : float
        Range of push directions [deg] (``direction_min <= direction_max``); ``num = 1``
        uses ``direction_min``.
    num : int
        Number of evenly spaced directions (>= 1).
    progress : callable, optional
        Called as ``progress(done, total)`` after each chunk of cases.
    **options
        Every other keyword of :func:`lipsl.predict` (scalars; not ``v0``, ``vy0`` or a
        waist pull), ``body_height`` as in :func:`sweep`.

    Returns
    -------
    Sweep
        With ``direction`` [deg] and ``speed`` [m/s] set; ``v0`` holds the forward
        components.
    """
    options = _scalar_options(options, ("v0", "vy0"))
    s = float(check_finite("speed", speed))
    if s < 0:
        raise InputError(f"speed must not be negative (got {s!r})")
    lo = float(check_finite("direction_min", direction_min))
    hi = float(check_finite("direction_max", direction_max))
    if lo > hi:
        raise InputError(f"direction_min must not exceed direction_max (got {lo!r} > {hi!r})")
    num = _check_num(num)
    angle = np.linspace(lo, hi, num)
    cos, sin = direction_vector(angle)
    v0, vy0 = s * cos, s * sin
    prediction = _run(v0, {"vy0": vy0}, options, progress)
    return Sweep(v0=v0, prediction=prediction, direction=angle, speed=s)


def _concatenate(parts: list[Any]) -> Any:
    """Join batch predictions of shape ``(n_i,)`` into one of shape ``(sum n_i,)``."""
    fields = {}
    for name in RESULT_FIELDS + PLANE_FIELDS:
        dtype = object if name in _OBJ else None
        fields[name] = np.concatenate([np.asarray(getattr(p, name), dtype=dtype) for p in parts])
    inputs = {}
    for k, v in parts[0].inputs.items():
        if isinstance(v, np.ndarray) and v.ndim:
            inputs[k] = np.concatenate([np.broadcast_to(p.inputs[k], p.shape) for p in parts])
        else:
            inputs[k] = v
    extras = {}
    for k, v in parts[0].extras.items():
        dtype = object if np.asarray(v).dtype == object else None
        extras[k] = np.concatenate([np.asarray(p.extras[k], dtype=dtype) for p in parts])
    return Prediction(inputs=inputs, extras=extras, **fields)
