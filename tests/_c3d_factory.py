"""Synthetic recovery-step trials from known motions, written as C3D or CSV files.

The motion is built from closed forms, independently of lipsl.data:

* quiet standing until the pull onset; then a constant pull acceleration ``a`` on a
  LIPM (x'' = w^2 x + a, from rest at x = 0) for the pull duration; lift-off comes a
  reaction time after the onset;
* from lift-off, the free LIPM about the stance foot (seed Eq. 8); from touchdown, the
  LIPM about the landing foot;
* the swing foot follows a minimum-jerk path from its lift-off position to the landing
  point in ``T`` seconds and rises by ``clearance * sin^2(pi t / T)``; the stance foot
  stays still.

Positions are laid out in laboratory axes with the forward direction along ``forward``
(e.g. ``"-y"``), the left along ``z x forward`` (right-handed), z up, then Gaussian noise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

G = 9.81
#: Pelvis markers: name, offset forward and to the left of the pelvis point [m] (0.05 m above).
PELVIS_MARKERS = (
    ("LASI", 0.1, 0.12),
    ("RASI", 0.1, -0.12),
    ("LPSI", -0.1, 0.05),
    ("RPSI", -0.1, -0.05),
)
#: Metres to the unit of a written file.
UNIT_SCALE = {"mm": 1000.0, "cm": 100.0, "m": 1.0}


@dataclass
class SyntheticTrial:
    rate: float
    positions: dict[str, np.ndarray]  # label -> (n, 3) lab coordinates [m]
    force: np.ndarray  # pull force [N] at analog_rate
    analog_rate: float
    # truth
    swing_foot: str
    liftoff_time: float
    touchdown_time: float
    onset_time: float
    pelvis_x0: float
    pelvis_v0: float
    swing_x0: float
    step_position: float
    pelvis_height: float

    @property
    def step_duration(self) -> float:
        return self.touchdown_time - self.liftoff_time

    @property
    def n_frames(self) -> int:
        return next(iter(self.positions.values())).shape[0]


def _lipm_segments(t, segments, w):
    """Forward pelvis position [m] for x'' = w^2 (x - p) + a on successive segments.

    ``segments`` is a list of (start time, pivot p, acceleration a); the pelvis is at
    rest at x = 0 before the first segment. Closed form on each segment:
    x = p - a / w^2 + A cosh(w s) + B sinh(w s), continuous position and velocity.
    Returns the positions and the (x, v) state at the start of every segment.
    """
    x = np.zeros_like(t)
    state, states = (0.0, 0.0), []
    bounds = [seg[0] for seg in segments[1:]] + [np.inf]
    for (t0, p, a), t1 in zip(segments, bounds, strict=True):
        states.append(state)
        c = p - a / w**2
        A, B = state[0] - c, state[1] / w
        m = (t >= t0) & (t < t1)
        s = t[m] - t0
        x[m] = c + A * np.cosh(w * s) + B * np.sinh(w * s)
        if np.isfinite(t1):
            d = t1 - t0
            state = (
                c + A * math.cosh(w * d) + B * math.sinh(w * d),
                w * (A * math.sinh(w * d) + B * math.cosh(w * d)),
            )
    return x, states


def make_trial(
    *,
    rate: float = 100.0,
    duration: float = 2.5,
    onset: float = 0.6,
    reaction: float = 0.25,
    pull_duration: float = 0.15,
    step_time: float = 0.4,
    pull_accel: float = 1.5,
    pelvis_height: float = 0.93,
    swing: str = "R",
    swing_x0: float = 0.0,
    landing: float | None = None,
    clearance: float = 0.05,
    forward: str = "-y",
    noise: float = 0.0005,
    body_mass: float = 70.0,
    analog_rate: float = 1000.0,
    seed: int = 0,
    offset=(0.3, 1.5, 0.0),
) -> SyntheticTrial:
    """Build a trial; ``landing`` defaults to the capture point at touchdown."""
    assert pull_duration <= reaction, "the pull must end by lift-off"
    rng = np.random.default_rng(seed)
    w = math.sqrt(G / pelvis_height)
    t = np.arange(int(round(duration * rate))) / rate
    liftoff, touchdown = onset + reaction, onset + reaction + step_time
    pull_end = onset + pull_duration

    def pelvis(land):
        segs = [
            (onset, 0.0, pull_accel),
            (pull_end, 0.0, 0.0),
            (liftoff, 0.0, 0.0),
            (touchdown, land, 0.0),
        ]
        segs.sort(key=lambda seg: seg[0])
        return _lipm_segments(t, segs, w)

    _, states = pelvis(0.0)
    starts = sorted([onset, pull_end, liftoff, touchdown])
    x0, v0 = states[starts.index(liftoff)]
    xt, vt = states[starts.index(touchdown)]
    land = xt + vt / w if landing is None else landing
    x_p, _ = pelvis(land)
    # swing foot: minimum jerk in the forward direction, sin^2 clearance
    s = np.clip((t - liftoff) / step_time, 0.0, 1.0)
    u_sw = swing_x0 + (land - swing_x0) * (10 * s**3 - 15 * s**4 + 6 * s**5)
    z_sw = 0.05 + clearance * np.sin(np.pi * s) ** 2
    u_st = np.zeros_like(t)
    z_st = np.full_like(t, 0.05)
    side = {"L": 0.09, "R": -0.09}
    stance = "L" if swing == "R" else "R"
    feet = {swing: (u_sw, z_sw), stance: (u_st, z_st)}
    local: dict[str, np.ndarray] = {}  # forward, lateral, up
    for foot, (u, z) in feet.items():
        lat = np.full_like(t, side[foot])
        local[f"{foot}HEE"] = np.column_stack([u - 0.1, lat, z])
        local[f"{foot}TOE"] = np.column_stack([u + 0.1, lat, z])
    zp = np.full_like(t, pelvis_height + 0.05)
    for name, du, dl in PELVIS_MARKERS:
        local[name] = np.column_stack([x_p + du, np.full_like(t, dl), zp])
    sign = -1.0 if forward.startswith("-") else 1.0
    faxis = "xyz".index(forward.lstrip("+-"))
    laxis = 1 if faxis == 0 else 0
    # right-handed: left = up x forward (z x x = +y, z x y = -x)
    lsign = sign * (1.0 if faxis == 0 else -1.0)
    positions = {}
    for name, p in local.items():
        lab = np.zeros_like(p)
        lab[:, faxis] = sign * p[:, 0]
        lab[:, laxis] = lsign * p[:, 1]
        lab[:, 2] = p[:, 2]
        lab += np.asarray(offset) + rng.normal(0.0, noise, lab.shape)
        positions[name] = lab
    ta = np.arange(int(round(duration * analog_rate))) / analog_rate
    force = np.where((ta >= onset) & (ta < pull_end), body_mass * pull_accel, 0.0)
    force = force + rng.normal(0.0, 0.5, ta.shape)
    return SyntheticTrial(
        rate=rate,
        positions=positions,
        force=force,
        analog_rate=analog_rate,
        swing_foot=swing,
        liftoff_time=liftoff,
        touchdown_time=touchdown,
        onset_time=onset,
        pelvis_x0=x0,
        pelvis_v0=v0,
        swing_x0=swing_x0,
        step_position=land,
        pelvis_height=pelvis_height,
    )


def write_c3d(
    path,
    trial,
    *,
    units: str = "mm",
    force: bool = True,
    gaps: dict[str, tuple[int, int]] | None = None,
    events: list[tuple[str, str, float]] | None = None,
    first_frame: int = 1,
    prefix: str = "",
):
    """Write ``trial`` to a C3D file with ezc3d (positions in ``units``).

    ``trial`` is a :class:`SyntheticTrial` or any object with ``rate``, ``positions``
    and ``n_frames`` (a pull force is written when it has one and ``force``). ``events``
    are ``(context, label, time)`` with the time from the first frame of the data [s];
    they are stored as capture times, ``(first_frame - 1) / rate`` later, with
    ``TRIAL:ACTUAL_START_FIELD = first_frame`` (Vicon convention). ``prefix`` is put in
    front of every label (``"Derrick:"``).
    """
    import ezc3d

    scale = UNIT_SCALE[units]
    labels = list(trial.positions)
    pts = np.ones((4, len(labels), trial.n_frames))
    for i, lab in enumerate(labels):
        pts[:3, i, :] = trial.positions[lab].T * scale
    for lab, (a, b) in (gaps or {}).items():
        pts[:3, labels.index(lab), a:b] = np.nan
    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = [trial.rate]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = tuple(prefix + lab for lab in labels)
    c3d["parameters"]["POINT"]["UNITS"]["value"] = [units]
    c3d["data"]["points"] = pts
    if force and getattr(trial, "force", None) is not None:
        c3d["parameters"]["ANALOG"]["RATE"]["value"] = [trial.analog_rate]
        c3d["parameters"]["ANALOG"]["LABELS"]["value"] = ("PullForce",)
        c3d["parameters"]["ANALOG"]["UNITS"]["value"] = ["N"]
        c3d["data"]["analogs"] = trial.force.reshape(1, 1, -1)
    if first_frame != 1:
        c3d.add_parameter(
            "TRIAL", "ACTUAL_START_FIELD", [first_frame % 65536, first_frame // 65536]
        )
    shift = (first_frame - 1) / trial.rate
    for context, label, t in events or ():
        c3d.add_event([0, t + shift], context=context, label=label)
    c3d.write(str(path))
    return path


def write_csv(
    path,
    trial: SyntheticTrial,
    *,
    units: str = "mm",
    layout: str = "flat",
    units_row: bool = True,
    force: bool = False,
):
    """Write the markers of ``trial`` as CSV (``flat`` or ``two_row`` Nexus-like layout)."""
    scale = UNIT_SCALE[units]
    labels = list(trial.positions)
    n = trial.n_frames
    data = np.column_stack([trial.positions[lab] * scale for lab in labels])
    extra, extra_units = [], []
    if force:
        step = int(round(trial.analog_rate / trial.rate))
        data = np.column_stack([data, trial.force[::step][:n]])
        extra, extra_units = ["pull_force"], ["N"]
    lines = []
    if layout == "flat":
        lines.append(
            ",".join(["frame", "time"] + [f"{lab}_{a}" for lab in labels for a in "xyz"] + extra)
        )
        if units_row:
            lines.append(",".join(["", "s"] + [units] * 3 * len(labels) + extra_units))
        for i in range(n):
            lines.append(
                ",".join([str(i + 1), f"{i / trial.rate:.5f}"] + [f"{v:.3f}" for v in data[i]])
            )
    else:
        lines += ["Trajectories", f"{trial.rate:g}"]
        lines.append(",".join(["", ""] + [c for lab in labels for c in (f"Subj:{lab}", "", "")]))
        lines.append(",".join(["Frame", "Sub Frame"] + ["X", "Y", "Z"] * len(labels)))
        lines.append(",".join(["", ""] + [units] * 3 * len(labels)))
        for i in range(n):
            lines.append(",".join([str(i + 1), "0"] + [f"{v:.3f}" for v in data[i]]))
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return path
