"""Option groups of the comparison and analysis entry points, as frozen validated dataclasses.

* :class:`BodyOptions` — the body of a prediction as a user gives it: standing height and
  mass, or the model's own pelvis height and foot mass. What is not given follows from what
  is (Winter 2009, Table 4.1: pelvis (hip) height 0.530 H, foot mass 0.0145 M), and
  :attr:`BodyOptions.derived` says which values were derived and from what.
* :class:`BaselineOptions` — the baselines' own parameters in :func:`lipsl.compare_models`.

:func:`split_options` sorts flat keyword arguments (the historical call of
``compare_models``, ``simulate`` and ``sweep``) into these groups and the keywords that go on
to :func:`lipsl.predict` unchanged, so that every option ``predict`` gains reaches them too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ..model import anthropometry
from ..model.body import DEFAULT_BODY_HEIGHT, DEFAULT_BODY_MASS, STANDARD_GRAVITY, Body
from ..model.validation import InputError, check_choice, check_finite, check_scalar
from ..predict import DEFAULTS
from .dcm_timing import SOLVERS, DcmWeights
from .xcom import DEFAULT_XCOM_OFFSET, DEFAULT_XCOM_OFFSET_Y

__all__ = ["BODY_KEYS", "BASELINE_KEYS", "BaselineOptions", "BodyOptions", "split_options"]

#: Keywords of :class:`BodyOptions`.
BODY_KEYS = ("body_height", "body_mass", "pelvis_height", "foot_mass", "gravity")
#: Keywords of :class:`BaselineOptions`.
BASELINE_KEYS = ("step_time", "xcom_offset", "xcom_offset_y", "cop_reach", "dcm_weights", "solver")


@dataclass(frozen=True)
class BodyOptions:
    """The body as given; the values not given are derived from those that are.

    Parameters
    ----------
    body_height : float or None
        Standing height H [m]; when given and ``pelvis_height`` is not, the pelvis height is
        0.530 H (Winter 2009). None = the default adult's 1.75 m.
    body_mass : float or None
        Body mass M [kg]; when given and ``foot_mass`` is not, the foot mass is 0.0145 M
        (Winter 2009). None = 70 kg.
    pelvis_height : float or None
        Pelvis height z0 [m]; given, it stands as given.
    foot_mass : float or None
        Foot mass m [kg]; given, it stands as given.
    gravity : float
        Gravitational acceleration g [m/s^2], default 9.81.
    table : str
        Anthropometric table of :mod:`lipsl.model.anthropometry`, default ``"winter"``.

    Examples
    --------
    >>> b = BodyOptions(body_mass=95.0)
    >>> round(b.foot_mass_value, 4), b.pelvis_height_value
    (1.3775, 0.9275)
    >>> b.derived
    {'foot_mass': '0.0145 x body mass 95 kg (Winter 2009)'}
    """

    body_height: float | None = None
    body_mass: float | None = None
    pelvis_height: float | None = None
    foot_mass: float | None = None
    gravity: float = STANDARD_GRAVITY
    table: str = "winter"

    def __post_init__(self) -> None:
        for name in ("body_height", "body_mass", "pelvis_height", "foot_mass"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, check_scalar(name, value))
        object.__setattr__(self, "gravity", check_scalar("gravity", self.gravity))
        check_choice("table", self.table, anthropometry.TABLES)

    @property
    def pelvis_height_value(self) -> float:
        """Pelvis height z0 [m]: as given, else 0.530 H, else the default 0.9275 m."""
        if self.pelvis_height is not None:
            return self.pelvis_height
        if self.body_height is None:
            return DEFAULTS["pelvis_height"]
        return anthropometry.pelvis_height(self.body_height, self.table)

    @property
    def foot_mass_value(self) -> float:
        """Foot mass m [kg]: as given, else 0.0145 M, else the default 1.015 kg."""
        if self.foot_mass is not None:
            return self.foot_mass
        if self.body_mass is None:
            return DEFAULTS["foot_mass"]
        return anthropometry.foot_mass(self.body_mass, self.table)

    @property
    def height_value(self) -> float:
        """Standing height H [m] (the default adult's when not given)."""
        return DEFAULT_BODY_HEIGHT if self.body_height is None else self.body_height

    @property
    def mass_value(self) -> float:
        """Body mass M [kg] (the default adult's when not given)."""
        return DEFAULT_BODY_MASS if self.body_mass is None else self.body_mass

    @property
    def derived(self) -> dict[str, str]:
        """The values derived from a given height or mass, with the rule that gave them."""
        tab = anthropometry.TABLES[self.table]
        source = tab.reference.split(",")[0].replace("(", "").replace(")", "")
        out = {}
        if self.body_height is not None and self.pelvis_height is None:
            out["pelvis_height"] = (
                f"{tab.hip_height_fraction:.3f} x body height {self.body_height:g} m ({source})"
            )
        if self.body_mass is not None and self.foot_mass is None:
            out["foot_mass"] = (
                f"{tab.foot_mass_fraction:.4f} x body mass {self.body_mass:g} kg ({source})"
            )
        return out

    def predict_kwargs(self) -> dict[str, float]:
        """The body keywords of :func:`lipsl.predict`: the values given.

        :func:`lipsl.predict` derives the others by the same rule (Winter 2009) and names
        them in ``inputs["derived"]``; with another table the values are resolved here.
        """
        if self.table != "winter":
            return self.resolved_kwargs()
        out = {k: getattr(self, k) for k in BODY_KEYS[:4] if getattr(self, k) is not None}
        out["gravity"] = self.gravity
        return out

    def resolved_kwargs(self) -> dict[str, float]:
        """``pelvis_height``, ``body_mass``, ``foot_mass``, ``gravity``, every value resolved."""
        return {
            "pelvis_height": self.pelvis_height_value,
            "body_mass": self.mass_value,
            "foot_mass": self.foot_mass_value,
            "gravity": self.gravity,
        }

    def body(self) -> Body:
        """The resolved :class:`lipsl.Body` (checks ``foot_mass < body_mass``)."""
        return Body(**self.resolved_kwargs())

    def describe(self) -> dict[str, Any]:
        """JSON-ready ``{"body_height": H or None, "derived": {name: rule}}``."""
        return {"body_height": self.body_height, "derived": self.derived}


@dataclass(frozen=True)
class BaselineOptions:
    """Parameters of the baselines in :func:`lipsl.compare_models`.

    Parameters
    ----------
    step_time : float or None
        Assumed step time T [s] of capture point, XcoM and N-step capturability (dt_s) and
        nominal step time of the DCM planner; None = the minimum duration (``min_duration``).
    xcom_offset : float
        Margin b beyond the XcoM [m], default 0 (see :mod:`lipsl.baselines.xcom`).
    xcom_offset_y : float
        Lateral margin b_y outward of the XcoM [m], default 0.016 (Hof et al. 2007).
    cop_reach : float or None
        Symmetric CoP reach r [m] of the N-step capturability analysis only; None = the
        finite foot of the LIPSL inputs (``cop_front``/``cop_back``; point feet without one).
    dcm_weights : DcmWeights or None
        Weights of the DCM QP; None = the defaults of :mod:`lipsl.baselines.dcm_timing`.
    solver : {"auto", "quadprog", "scipy"}
        DCM QP solver.
    """

    step_time: float | None = None
    xcom_offset: float = DEFAULT_XCOM_OFFSET
    cop_reach: float | None = None
    xcom_offset_y: float = DEFAULT_XCOM_OFFSET_Y
    dcm_weights: DcmWeights | None = None
    solver: str = "auto"

    def __post_init__(self) -> None:
        if self.step_time is not None:
            object.__setattr__(self, "step_time", check_scalar("step_time", self.step_time))
        for name in ("xcom_offset", "xcom_offset_y"):
            object.__setattr__(self, name, check_scalar(name, getattr(self, name), check_finite))
        if self.cop_reach is not None:
            reach = check_scalar("cop_reach", self.cop_reach, check_finite)
            if reach < 0 or not math.isfinite(reach):
                raise InputError(f"cop_reach must be non-negative (got {reach!r})")
            object.__setattr__(self, "cop_reach", reach)
        if self.dcm_weights is not None and not isinstance(self.dcm_weights, DcmWeights):
            raise InputError(
                f"dcm_weights must be a DcmWeights (got {type(self.dcm_weights).__name__})"
            )
        check_choice("solver", self.solver, SOLVERS)


def split_options(
    options: dict[str, Any], *, body: BodyOptions | None = None, baselines: bool = False
) -> tuple[BodyOptions, BaselineOptions | None, dict[str, Any]]:
    """Sort flat keywords into the body group, the baseline group and ``predict``'s own.

    Parameters
    ----------
    options : dict
        Flat keyword arguments.
    body : BodyOptions or None
        A body group given as such; then no body keyword may appear in ``options``.
    baselines : bool
        Whether the baseline keywords are accepted (``compare_models``).

    Returns
    -------
    body, baselines, rest : BodyOptions, BaselineOptions or None, dict
        ``rest`` holds the keywords for :func:`lipsl.predict` (it checks their names).
    """
    rest = dict(options)
    flat = {k: rest.pop(k) for k in BODY_KEYS if k in rest}
    if body is not None and flat:
        raise InputError(f"give {sorted(flat)[0]} inside body= or as a keyword, not both")
    if body is not None and not isinstance(body, BodyOptions):
        raise InputError(f"body must be a BodyOptions (got {type(body).__name__})")
    group = body if body is not None else BodyOptions(**flat)
    base = None
    if baselines:
        base = BaselineOptions(**{k: rest.pop(k) for k in BASELINE_KEYS if k in rest})
    return group, base, rest
