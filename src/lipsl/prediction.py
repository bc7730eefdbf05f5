"""The result object of :func:`lipsl.predict`: one case or a whole batch.

:class:`Prediction` holds the result fields (:data:`RESULT_FIELDS`, and per plane
:data:`PLANE_FIELDS`), the resolved inputs and the extension extras, as floats for one case or
arrays of the broadcast shape for a batch; it indexes like an array, and
:meth:`Prediction.to_dict` / :meth:`Prediction.records` give JSON-ready dictionaries. The
words of the gait fields are those of gait analysis (:mod:`lipsl.recovery.gait`); the
``warnings`` of a batch are written out when first read
(:class:`lipsl.recovery.plausibility.LazyWarnings`), and so are the per-case dictionaries of a
pull's ``liftoff_state`` (kept as columns, :class:`lipsl.recovery.liftoff_states.LiftoffStates`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .recovery.gait import result_terms, steps_terms
from .recovery.liftoff_states import LiftoffStates
from .recovery.plausibility import LazyWarnings, assess

__all__ = ["PLANE_FIELDS", "RESULT_FIELDS", "Prediction"]


@dataclass(frozen=True, init=False)
class Prediction:
    """Optimal recovery step(s); attributes are floats for scalar input, arrays otherwise.

    Attributes
    ----------
    step_duration : float or ndarray
        Optimal swing duration T* [s] (NaN where infeasible or no step is needed).
    step_position : float or ndarray
        Landing point x* = xi(T*) [m from the stance foot].
    step_length : float or ndarray
        Distance along x from the stance foot to the landing foot [m], as gait analysis
        defines it; the stance foot is the origin, so it equals ``step_position`` (a plan's
        first step; each of its ``steps`` has its own).
    swing_displacement : float or ndarray
        The swing foot's travel, landing point minus its lift-off position
        ``step_position - swing_x0`` [m].
    cost : float or ndarray
        Swing actuation J = int tau^2 dt [N^2 m^2 s] (0 when no step is needed).
    peak_torque : float or ndarray
        max |tau| during the swing [N m].
    capture_point_at_touchdown : float or ndarray
        xi(T*) [m]; equals ``step_position`` for the point-foot one-step capture.
    feasible : bool or ndarray
        A step satisfying every constraint exists (True when no step is needed).
    step_needed : bool or ndarray
        False when the capture point already lies on the stance foot.
    active_constraints : tuple of str, or object ndarray of tuples
        Binding constraints: ``min_duration``, ``max_duration``, ``max_step_length``,
        ``min_step_width``, ``max_step_width``, ``max_torque``.
    reason : str or None, or object ndarray
        Why no step is needed or why the step is infeasible.
    warnings : tuple of str, or object ndarray of tuples
        Plausibility warnings, one line each (:mod:`lipsl.recovery.plausibility`): the
        landing beyond the leg's reach at touchdown, a stance leg beyond reach, a step
        longer than people take, a lift-off state out of reach, a crossover step. Empty
        when none applies; a plan's lines name its step.
    step_position_y : float or ndarray
        Lateral landing point y* [m from the stance foot, +y to the left] (0 without lateral
        input).
    step_width : float or ndarray
        ``|step_position_y|``: the lateral distance between the feet at touchdown [m].
    swing_displacement_y : float or ndarray
        The swing foot's lateral travel ``step_position_y - swing_y0`` [m].
    capture_point_at_touchdown_y : float or ndarray
        Lateral capture point xi_y(T*) [m].
    cost_x, cost_y : float or ndarray
        The sagittal and frontal parts of ``cost`` (``cost = cost_x + cost_y``)
        [N^2 m^2 s]: ``int tau_x^2 dt`` and ``int tau_y^2 dt``.
    inputs : dict
        Resolved inputs.
    extras : dict
        Only when an extension is used (also readable as attributes): finite foot
        ``landing_offset`` [m] (``x_land - xi(T)``, in ``[-cop_front, cop_back]``),
        ``landing_in_region`` (``"front edge"``, ``"back edge"``, ``"interior"``),
        ``capture_region_min``/``capture_region_max`` [m]; multi-step ``n_steps`` and
        ``steps`` (list of ``{"step_duration", "step_position", "step_length",
        "swing_displacement", "cost", "peak_torque"}``, in 3D also ``step_position_y``,
        ``step_width``, ``swing_displacement_y``: step ``k`` lands at ``p_k`` from the stance
        foot ``p_{k-1}`` and its swing foot lifts off at ``p_{k-2}``, ``p_0 = 0``,
        ``p_{-1} = swing_x0``);
        waist pull ``liftoff_state`` (``{"x0", "v0", "time", "pull_residual"}``, in 3D also
        ``y0``, ``vy0``; a batch has an object array of them, written out when first read).
    """

    step_duration: Any
    step_position: Any
    step_length: Any
    swing_displacement: Any
    cost: Any
    peak_torque: Any
    capture_point_at_touchdown: Any
    feasible: Any
    step_needed: Any
    active_constraints: Any
    reason: Any
    inputs: dict[str, Any] = field(repr=False)
    extras: dict[str, Any] = field(default_factory=dict, repr=False)
    step_position_y: Any = None
    step_width: Any = None
    swing_displacement_y: Any = None
    capture_point_at_touchdown_y: Any = None
    cost_x: Any = None
    cost_y: Any = None

    def __init__(
        self,
        step_duration,
        step_position,
        step_length,
        swing_displacement,
        cost,
        peak_torque,
        capture_point_at_touchdown,
        feasible,
        step_needed,
        active_constraints,
        reason,
        inputs,
        extras=None,
        step_position_y=None,
        capture_point_at_touchdown_y=None,
        cost_x=None,
        cost_y=None,
        warnings=None,
        step_width=None,
        swing_displacement_y=None,
    ) -> None:
        scalar = type(cost) is float or np.ndim(cost) == 0
        if cost_x is None:
            # results without a frontal plane (e.g. joined sweeps): the sagittal numbers
            zero = 0.0 if scalar else np.zeros(np.shape(cost))
            cost_x, cost_y, step_position_y, capture_point_at_touchdown_y = cost, zero, zero, zero
        if step_width is None:
            step_width = abs(step_position_y)
        if swing_displacement_y is None:
            swing_displacement_y = step_position_y - inputs.get("swing_y0", 0.0)
        if warnings is None:
            warnings = () if scalar else np.empty(np.shape(cost), dtype=object)
            if not scalar:
                warnings.fill(())
        # one frozen instance: every field set once, here (the instance dictionary in one go)
        values = {
            "step_duration": step_duration,
            "step_position": step_position,
            "step_length": step_length,
            "swing_displacement": swing_displacement,
            "cost": cost,
            "peak_torque": peak_torque,
            "capture_point_at_touchdown": capture_point_at_touchdown,
            "feasible": feasible,
            "step_needed": step_needed,
            "active_constraints": active_constraints,
            "reason": reason,
            "_warnings": warnings,
            "inputs": inputs,
            "extras": {} if extras is None else extras,
            "step_position_y": step_position_y,
            "step_width": step_width,
            "swing_displacement_y": swing_displacement_y,
            "capture_point_at_touchdown_y": capture_point_at_touchdown_y,
            "cost_x": cost_x,
            "cost_y": cost_y,
        }
        if extras and any(type(v) is LiftoffStates for v in extras.values()):
            values["_extras"] = values.pop("extras")  # written out when first read
        object.__setattr__(self, "__dict__", values)

    @classmethod
    def from_fields(cls, fields: dict, extras: dict, inputs: dict) -> Prediction:
        """The prediction of solved fields, with the gait vocabulary and the warnings added.

        ``fields`` holds the solver's answer (``step_duration``, ``step_position``, ``cost``
        ... and the per-plane fields; no ``step_length``): this adds ``step_length``,
        ``swing_displacement``, ``step_width``, ``swing_displacement_y``
        (:func:`lipsl.recovery.gait.result_terms`), the same words in each of a plan's
        ``steps`` and the ``warnings`` (:func:`lipsl.recovery.plausibility.assess`).
        """
        swing_y0 = inputs.get("swing_y0")
        terms = result_terms(
            fields["step_position"],
            inputs["swing_x0"],
            fields["step_position_y"],
            0.0 if swing_y0 is None else swing_y0,
        )
        if extras.get("steps") is not None:
            extras["steps"] = steps_terms(extras["steps"], inputs["swing_x0"], swing_y0)
        deferred = tuple.__new__(_Deferred, (inputs, fields, extras))  # assessed when first read
        get = fields.get
        return cls(  # positional: the constructor, without building a keyword dictionary
            fields["step_duration"], fields["step_position"], terms["step_length"],
            terms["swing_displacement"], fields["cost"], fields["peak_torque"],
            fields["capture_point_at_touchdown"], fields["feasible"], fields["step_needed"],
            fields["active_constraints"], fields["reason"], inputs, extras,
            get("step_position_y"), get("capture_point_at_touchdown_y"), get("cost_x"),
            get("cost_y"), deferred, terms["step_width"], terms["swing_displacement_y"],
        )  # fmt: skip

    @property
    def warnings(self) -> Any:
        """Plausibility warnings: a tuple of lines, or an object array of them (a batch)."""
        w = self._lazy_warnings()
        if isinstance(w, LazyWarnings):
            w = w.texts()
            self.__dict__["_warnings"] = w
        return w

    def _lazy_warnings(self) -> Any:
        """The warnings as stored, assessed first if they were deferred."""
        w = self.__dict__["_warnings"]
        if isinstance(w, _Deferred):
            w = assess(*w)
            self.__dict__["_warnings"] = w
        return w

    def __getattr__(self, name: str) -> Any:
        d = self.__dict__
        raw = d.get("_extras")
        if raw is not None and (name == "extras" or name in raw):
            extras = self._written_extras(raw)
            return extras if name == "extras" else extras[name]
        extras = d.get("extras") or {}
        if name in extras:
            return extras[name]
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def _written_extras(self, raw: dict[str, Any]) -> dict[str, Any]:
        """The extras as a user sees them: a batch's lift-off states as dictionaries (once)."""
        extras = {k: v.objects() if type(v) is LiftoffStates else v for k, v in raw.items()}
        self.__dict__["extras"] = extras  # from now on a plain attribute
        self.__dict__.pop("_extras", None)
        return extras

    @property
    def three_d(self) -> bool:
        """Lateral inputs or capture offsets were given (the JSON then has both planes)."""
        return "swing_side" in self.inputs

    @property
    def shape(self) -> tuple[int, ...]:
        """Broadcast shape of the inputs (``()`` for a scalar prediction)."""
        return np.shape(self.step_duration)

    def __len__(self) -> int:
        if not self.shape:
            raise TypeError("a scalar Prediction has no len()")
        return self.shape[0]

    def __getitem__(self, index) -> Prediction:
        """Select cases of a batch prediction (numpy indexing)."""
        if not self.shape:
            raise TypeError("a scalar Prediction cannot be indexed")
        pick = {}
        for name in RESULT_FIELDS + PLANE_FIELDS:
            if name == "warnings" and isinstance(self._lazy_warnings(), LazyWarnings):
                pick[name] = self.__dict__["_warnings"][index]
                continue
            value = np.asarray(getattr(self, name), dtype=object if name in _OBJ else None)[index]
            pick[name] = _unwrap(name, value)
        inputs = {
            k: (np.broadcast_to(v, self.shape)[index] if np.ndim(v) else v)
            for k, v in self.inputs.items()
        }
        inputs = {
            k: (_unwrap("", v) if isinstance(v, np.ndarray) and v.ndim == 0 else v)
            for k, v in inputs.items()
        }
        raw = self.__dict__.get("_extras")  # lift-off states not written out: pick columns
        extras = {
            k: v[index]
            if type(v) is LiftoffStates
            else _unwrap(k, np.asarray(v, dtype=object if _is_obj(v) else None)[index])
            for k, v in (self.extras if raw is None else raw).items()
        }
        return Prediction(inputs=inputs, extras=extras, **pick)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary of a scalar prediction (NaN becomes ``None``)."""
        if self.shape:
            raise TypeError("to_dict() needs a scalar Prediction; use records() for a batch")
        out: dict[str, Any] = {}
        for name in RESULT_FIELDS:
            value = getattr(self, name)
            if isinstance(value, float) and not math.isfinite(value):
                value = None
            if name in ("active_constraints", "warnings"):
                value = list(value)
            out[name] = value
        if self.three_d:
            for name in PLANE_FIELDS:
                out[name] = _plain(getattr(self, name))
        for name, value in self.extras.items():
            out[name] = _plain(value)
        out["inputs"] = {
            k: (float(v) if isinstance(v, np.floating) else v) for k, v in self.inputs.items()
        }
        return out

    def records(self) -> list[dict[str, Any]]:
        """List of :meth:`to_dict` objects, one per case (flattened batch)."""
        if not self.shape:
            return [self.to_dict()]
        return [
            self[np.unravel_index(i, self.shape)].to_dict() for i in range(int(np.prod(self.shape)))
        ]


class _Deferred(tuple):
    """What :func:`lipsl.recovery.plausibility.assess` reads, kept until the warnings are read.

    ``(inputs, fields, extras)``: a bare tuple subclass, cheap to make.
    """

    __slots__ = ()


#: The result fields of a prediction, in JSON order (``inputs`` follows them).
RESULT_FIELDS = (
    "step_duration",
    "step_position",
    "step_length",
    "swing_displacement",
    "cost",
    "peak_torque",
    "capture_point_at_touchdown",
    "feasible",
    "step_needed",
    "active_constraints",
    "reason",
    "warnings",
)
_OBJ = ("active_constraints", "reason", "warnings")
#: The per-plane result fields (in the JSON when lateral inputs or offsets are given).
PLANE_FIELDS = ("step_position_y", "step_width", "swing_displacement_y",
                "capture_point_at_touchdown_y", "cost_x", "cost_y")  # fmt: skip


def _unwrap(name: str, value):
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def _is_obj(value) -> bool:
    return isinstance(value, np.ndarray) and value.dtype == object


def _plain(value):
    """JSON-ready copy: numpy scalars to Python, non-finite floats to ``None``."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
