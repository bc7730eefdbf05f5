"""lipsl — recovery foot placement from the Linear Inverted Pendulum plus Swing Leg model.

The model, the swing problem and the optimal recovery step follow Zhang & Fu,
"Predicting foot placement for balance through a simple model with swing leg dynamics"
(J. Biomech.), and the project SPEC. SI units throughout.

Layout (docs/architecture.md): :mod:`lipsl.model` → :mod:`lipsl.swing` → :mod:`lipsl.step` →
:mod:`lipsl.recovery` → :mod:`lipsl.predict` → :mod:`lipsl.baselines` → :mod:`lipsl.data` →
:mod:`lipsl.plots` → :mod:`lipsl.analyses` → :mod:`lipsl.cli`.

The names of :data:`__all__` load on first access (PEP 562): ``import lipsl`` itself does no
work, so that the command line's hand-off to a warm worker (:mod:`lipsl.cli._worker`) starts
without numpy or numba.
"""

from __future__ import annotations

import importlib
import sys
from types import ModuleType
from typing import TYPE_CHECKING

__version__ = "0.1.0"

if TYPE_CHECKING:  # static tools see the names; at run time they load on first access
    from .baselines import (
        capture_point_step,
        capture_region_radii,
        compare_models,
        dcm_step_timing,
        steps_to_capture,
        xcom_step,
    )
    from .model.body import Body, LiftoffState
    from .model.lipm import capture_point, pelvis_state
    from .model.perturbation import WaistPull
    from .predict import Prediction, predict
    from .recovery.multistep import StepPlan, recovery_plan
    from .swing.forced import solve_pulled_swing
    from .swing.solution import SwingSolution, solve_swing

#: Module (relative to this package) that defines each public name.
_HOME = {
    "Body": ".model.body",
    "LiftoffState": ".model.body",
    "capture_point": ".model.lipm",
    "pelvis_state": ".model.lipm",
    "WaistPull": ".model.perturbation",
    "Prediction": ".predict",
    "predict": ".predict",
    "StepPlan": ".recovery.multistep",
    "recovery_plan": ".recovery.multistep",
    "solve_pulled_swing": ".swing.forced",
    "SwingSolution": ".swing.solution",
    "solve_swing": ".swing.solution",
    "capture_point_step": ".baselines",
    "capture_region_radii": ".baselines",
    "compare_models": ".baselines",
    "dcm_step_timing": ".baselines",
    "steps_to_capture": ".baselines",
    "xcom_step": ".baselines",
}


#: The layers, reachable as attributes (``lipsl.model``) as after an eager import.
_LAYERS = frozenset(
    {"analyses", "baselines", "cli", "data", "model", "plots", "prediction", "recovery", "step",
     "swing"}
)  # fmt: skip


def __getattr__(name: str):
    """Load a name of :data:`__all__` from its module on first access, then keep it here."""
    if name in _LAYERS:
        return importlib.import_module(f".{name}", __name__)  # the import binds it here
    home = _HOME.get(name)
    if home is None:
        raise AttributeError(f"module 'lipsl' has no attribute {name!r}")
    value = getattr(importlib.import_module(home, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """The module's names and every public name, loaded or not."""
    return sorted(set(globals()) | set(__all__) | _LAYERS)


class _Package(ModuleType):
    """Module type of the package: ``lipsl.predict`` stays the function.

    Importing the submodule :mod:`lipsl.predict` binds it as an attribute of the package (the
    import system does so after the module has run); the function of the same name, which is
    what ``lipsl.predict`` has always meant, takes its place, as the eager
    ``from .predict import predict`` of earlier versions did.
    """

    def __setattr__(self, name: str, value) -> None:
        if name == "predict" and isinstance(value, ModuleType):
            value = value.predict
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package

__all__ = [
    "Body",
    "LiftoffState",
    "Prediction",
    "StepPlan",
    "SwingSolution",
    "WaistPull",
    "__version__",
    "capture_point",
    "capture_point_step",
    "capture_region_radii",
    "compare_models",
    "dcm_step_timing",
    "pelvis_state",
    "predict",
    "recovery_plan",
    "solve_pulled_swing",
    "solve_swing",
    "steps_to_capture",
    "xcom_step",
]
