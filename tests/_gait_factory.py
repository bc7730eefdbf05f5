"""Synthetic walking and multi-step trials with heel and toe markers, from closed forms.

Independent of :mod:`lipsl.data`: each foot is a rigid segment of length ``foot_length``
between its heel and toe contact points (sagittal plane: forward ``u``, up ``z``; its
lateral position ``w`` is that of its footprint, left positive). Its markers sit on the
two contact points (``marker_height`` raises them above, rigidly, for the harder case).
Each contact of a foot runs through the phases of gait:

* heel strike at ``hs`` (the heel touches its footprint with pitch ``-strike_pitch``,
  toes up) -> the foot rotates about the heel, ``phi = -P (1 - s)^2`` with
  ``s = (t - hs) / foot_flat_delay``, until foot flat;
* foot flat: at rest;
* heel-off at ``to - heel_off_lead``: it rotates about the toe, ``phi = P1 s^2``, until
* toe-off at ``to`` (pitch ``toeoff_pitch``, heel up): the toe leaves the ground.

The swing from toe-off to the next heel strike is a quintic in time for the toe point
``(u, w, z)`` and for the pitch, matching position, velocity and acceleration of the
stance phases at both ends (the toe leaves with zero velocity and the acceleration
``toeoff_accel``; the heel arrives with ``strike_velocity`` and ``strike_decel``), so
lift-off is the toe-off and touchdown the heel strike, exactly. A contact without a heel
strike (the record starts with it) or a toe-off (it lasts to the end) is at rest there.

The pelvis is a given closed-form path (``pelvis(t) -> (position, velocity)``, both of
shape ``(n, 3)`` in ``u, w, z``); four pelvis markers are offset rigidly from it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from _c3d_factory import PELVIS_MARKERS

FOOT_LENGTH = 0.2


@dataclass
class Contact:
    """One footprint: heel contact point (u, w) from heel strike ``hs`` to toe-off ``to``."""

    u: float
    w: float
    hs: float = -math.inf
    to: float = math.inf


@dataclass
class Swing:
    """Truth of one swing (times [s]; footprints as heel-toe midpoints [m])."""

    foot: str
    heel_off: float
    liftoff: float
    touchdown: float
    foot_flat: float
    start: tuple[float, float]  # footprint (u, w) left
    land: tuple[float, float]  # footprint (u, w) reached


@dataclass
class GaitTrial:
    rate: float
    time: np.ndarray
    positions: dict[str, np.ndarray]  # label -> (n, 3) lab coordinates [m]
    swings: list[Swing]
    contacts: dict[str, list[Contact]]
    pelvis: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
    to_lab: Callable[[np.ndarray], np.ndarray]
    foot_length: float = FOOT_LENGTH
    force: np.ndarray | None = None
    analog_rate: float = 1000.0
    extra: dict = field(default_factory=dict)

    @property
    def n_frames(self) -> int:
        return self.time.size

    def footprint(self, c: Contact) -> np.ndarray:
        """Heel-toe midpoint of a flat foot at contact ``c`` (u, w) [m]."""
        return np.array([c.u + self.foot_length / 2, c.w])

    def stance_contact(self, s: Swing) -> Contact:
        other = "R" if s.foot == "L" else "L"
        return next(c for c in self.contacts[other] if c.hs <= s.liftoff and c.to >= s.touchdown)

    def truth(self, s: Swing) -> dict[str, float]:
        """Model variables of a swing: origin at the stance footprint, x forward, y left."""
        st = self.footprint(self.stance_contact(s))
        p, v = self.pelvis(np.array([s.liftoff]))
        return {
            "liftoff_time": s.liftoff,
            "touchdown_time": s.touchdown,
            "heel_off_time": s.heel_off,
            "step_duration": s.touchdown - s.liftoff,
            "step_position": s.land[0] - st[0],
            "step_position_y": s.land[1] - st[1],
            "step_width": abs(s.land[1] - st[1]),
            "pelvis_x0": p[0, 0] - st[0],
            "pelvis_y0": p[0, 1] - st[1],
            "pelvis_v0": v[0, 0],
            "pelvis_vy0": v[0, 1],
        }


def _quintic(t0, t1, a, b):
    """Coefficients of p(s), s = t - t0, with p, p', p'' = a at t0 and = b at t1."""
    d = t1 - t0
    m = np.array(
        [
            [1, 0, 0, 0, 0, 0],
            [0, 1, 0, 0, 0, 0],
            [0, 0, 2, 0, 0, 0],
            [1, d, d**2, d**3, d**4, d**5],
            [0, 1, 2 * d, 3 * d**2, 4 * d**3, 5 * d**4],
            [0, 0, 2, 6 * d, 12 * d**2, 20 * d**3],
        ],
        dtype=float,
    )
    return np.linalg.solve(m, np.concatenate([a, b]))


def _poly(c, s):
    return sum(ck * s**k for k, ck in enumerate(c))


def foot_path(
    t: np.ndarray,
    contacts: list[Contact],
    *,
    foot_length: float = FOOT_LENGTH,
    heel_off_lead: float = 0.12,
    foot_flat_delay: float = 0.10,
    toeoff_pitch: float = 0.6,
    strike_pitch: float = 0.3,
    toeoff_accel: tuple[float, float] = (25.0, 4.0),
    strike_velocity: tuple[float, float] = (0.0, 0.0),
    strike_decel: tuple[float, float] = (15.0, 4.0),
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Heel point, toe point (n, 3: u, w, z) and pitch [rad] of one foot over ``t``."""
    lf = foot_length
    heel = np.full((t.size, 3), np.nan)
    pitch = np.full(t.size, np.nan)
    p1, p2 = toeoff_pitch, strike_pitch
    for c in contacts:
        ff, ho = c.hs + foot_flat_delay, c.to - heel_off_lead
        m = (t >= c.hs) & (t < c.to)
        heel[m] = (c.u, c.w, 0.0)
        pitch[m] = 0.0
        a = m & (t < ff)  # rotation about the heel
        pitch[a] = -p2 * (1 - (t[a] - c.hs) / foot_flat_delay) ** 2
        b = m & (t >= ho)  # rotation about the toe
        pitch[b] = p1 * ((t[b] - ho) / heel_off_lead) ** 2
        toe_u = c.u + lf
        heel[b, 0] = toe_u - lf * np.cos(pitch[b])
        heel[b, 2] = lf * np.sin(pitch[b])
    for c, n in zip(contacts[:-1], contacts[1:], strict=True):
        m = (t >= c.to) & (t < n.hs)
        s = t[m] - c.to
        # toe point at toe-off: at rest on the ground
        a_u, a_z = toeoff_accel
        om0, al0 = 2 * p1 / heel_off_lead, 2 * p1 / heel_off_lead**2
        # heel strike: heel at (n.u, 0) with given velocity / acceleration, pitch -p2
        om1, al1 = 2 * p2 / foot_flat_delay, -2 * p2 / foot_flat_delay**2
        phi = -p2
        vh = np.array([strike_velocity[0], -strike_velocity[1]])
        ah = np.array([-strike_decel[0], strike_decel[1]])
        e1 = np.array([-math.sin(phi), -math.cos(phi)])
        e2 = np.array([-math.cos(phi), math.sin(phi)])
        p_end = np.array([n.u + lf * math.cos(phi), -lf * math.sin(phi)])
        v_end = vh + lf * om1 * e1
        acc_end = ah + lf * (al1 * e1 + om1**2 * e2)
        cu = _quintic(c.to, n.hs, [c.u + lf, 0, a_u], [p_end[0], v_end[0], acc_end[0]])
        cz = _quintic(c.to, n.hs, [0, 0, a_z], [p_end[1], v_end[1], acc_end[1]])
        cw = _quintic(c.to, n.hs, [c.w, 0, 0], [n.w, 0, 0])
        cp = _quintic(c.to, n.hs, [p1, om0, al0], [-p2, om1, al1])
        ph = _poly(cp, s)
        toe = np.column_stack([_poly(cu, s), _poly(cw, s), _poly(cz, s)])
        pitch[m] = ph
        heel[m] = toe - lf * np.column_stack([np.cos(ph), np.zeros_like(ph), -np.sin(ph)])
    toe = heel + lf * np.column_stack([np.cos(pitch), np.zeros_like(pitch), -np.sin(pitch)])
    return heel, toe, pitch


def _axis(spec: str) -> np.ndarray:
    v = np.zeros(3)
    v["xyz".index(spec.lstrip("+-"))] = -1.0 if spec.startswith("-") else 1.0
    return v


def lab_transform(forward: str = "x", up: str = "z", offset=(0.0, 0.0, 0.0)):
    """Map local (u forward, w left, z up) to lab coordinates (right-handed lab axes)."""
    f, z = _axis(forward), _axis(up)
    left = np.cross(z, f)
    rot = np.column_stack([f, left, z])
    off = np.asarray(offset, dtype=float)
    return lambda local: local @ rot.T + off


def walking_pelvis(speed: float, period: float, sway: float, height: float = 0.93, phase=0.0):
    """Pelvis moving at ``speed`` with lateral sway ``sway`` at the stride period ``period``.

    The lateral sway is ``sway * cos(2 pi (t - phase) / period)`` (towards the left foot
    at ``t = phase``); the forward speed oscillates by 5 % at the step frequency.
    """
    k = 2 * math.pi / period

    def pelvis(t):
        t = np.asarray(t, dtype=float)
        u = speed * t - 0.05 * speed / (2 * k) * np.sin(2 * k * (t - phase))
        du = speed - 0.05 * speed * np.cos(2 * k * (t - phase))
        w = sway * np.cos(k * (t - phase))
        dw = -sway * k * np.sin(k * (t - phase))
        z = height + 0.01 * np.cos(2 * k * (t - phase))
        dz = -0.02 * k * np.sin(2 * k * (t - phase))
        return np.column_stack([u, w, z]), np.column_stack([du, dw, dz])

    return pelvis


def make_walking(
    *,
    rate: float = 100.0,
    n_steps: int = 8,
    step_length: float = 0.65,
    step_width: float = 0.18,
    step_time: float = 0.55,
    swing_time: float = 0.40,
    sway: float = 0.03,
    jitter: float = 0.0,
    forward: str = "x",
    up: str = "z",
    offset=(0.5, 0.8, 0.0),
    noise: float = 0.0,
    marker_height: float = 0.0,
    seed: int = 0,
    prefix: str = "",
    heel_off_lead: float = 0.12,
    strike_velocity: tuple[float, float] = (0.0, 0.0),
) -> GaitTrial:
    """Steady walking that is already under way at the start of the record and goes on.

    Left heel strikes at ``0.3 + 2 k step_time``, right ones ``step_time`` later, each
    ``step_length`` ahead of the other foot; ``jitter`` varies step lengths and widths
    (uniform, +-jitter [m]) per step.
    """
    rng = np.random.default_rng(seed)
    t0 = 0.3
    duration = t0 + (n_steps + 1) * step_time
    time = np.arange(int(round(duration * rate))) / rate
    speed = step_length / step_time
    pelvis = walking_pelvis(speed, 2 * step_time, sway, phase=t0 + step_time / 2)
    stance = 2 * step_time - swing_time
    contacts: dict[str, list[Contact]] = {"L": [], "R": []}
    # heel strikes alternate from the left one at t0; one contact before (already flat)
    u = pelvis(np.array([t0]))[0][0, 0] + 0.25  # landing heel 0.25 m ahead of the pelvis
    for i in range(-1, n_steps + 1):
        foot = "L" if i % 2 == 0 else "R"
        hs = t0 + i * step_time
        w = (step_width / 2 if foot == "L" else -step_width / 2) + rng.uniform(-jitter, jitter)
        ui = u + i * step_length + rng.uniform(-jitter, jitter)
        first = i < 1
        contacts[foot].append(Contact(ui, w, -math.inf if first else hs, hs + stance))
    for foot in "LR":
        contacts[foot][-1].to = math.inf
    return _build(
        time,
        rate,
        contacts,
        pelvis,
        forward=forward,
        up=up,
        offset=offset,
        noise=noise,
        marker_height=marker_height,
        rng=rng,
        prefix=prefix,
        heel_off_lead=heel_off_lead,
        strike_velocity=strike_velocity,
    )


def make_multistep(
    *,
    rate: float = 100.0,
    steps=((0.8, "R", 0.35, 0.42), (1.3, "L", 0.75, 0.38), (1.8, "R", 0.85, 0.36)),
    duration: float = 3.0,
    travel: float = 0.8,
    forward: str = "-y",
    up: str = "z",
    offset=(0.3, 1.5, 0.0),
    noise: float = 0.0,
    seed: int = 0,
    heel_off_lead: float = 0.06,
    toeoff_pitch: float = 0.25,
) -> GaitTrial:
    """Quiet standing, then recovery steps ``(liftoff, foot, landing u, swing time)``.

    The pelvis moves ``travel`` forward on a minimum-jerk path between 0.3 s before the
    first lift-off and the last touchdown; the feet start side by side at u = 0.
    """
    rng = np.random.default_rng(seed)
    time = np.arange(int(round(duration * rate))) / rate
    first_lo = steps[0][0]
    last_td = steps[-1][0] + steps[-1][3]
    a, b = first_lo - 0.3, last_td

    def pelvis(t):
        t = np.asarray(t, dtype=float)
        s = np.clip((t - a) / (b - a), 0, 1)
        u = travel * (10 * s**3 - 15 * s**4 + 6 * s**5)
        du = travel * (30 * s**2 - 60 * s**3 + 30 * s**4) / (b - a)
        z = np.full_like(t, 0.93)
        return np.column_stack([u, np.zeros_like(t), z]), np.column_stack(
            [du, np.zeros_like(t), np.zeros_like(t)]
        )

    half = FOOT_LENGTH / 2
    contacts = {"L": [Contact(-half, 0.09)], "R": [Contact(-half, -0.09)]}
    for lo, foot, land, swing in steps:
        contacts[foot][-1].to = lo
        w = 0.09 if foot == "L" else -0.09
        contacts[foot].append(Contact(land - half, w, lo + swing))
    return _build(
        time,
        rate,
        contacts,
        pelvis,
        forward=forward,
        up=up,
        offset=offset,
        noise=noise,
        marker_height=0.0,
        rng=rng,
        prefix="",
        heel_off_lead=heel_off_lead,
        strike_velocity=(0.0, 0.0),
        toeoff_pitch=toeoff_pitch,
    )


def _build(
    time,
    rate,
    contacts,
    pelvis,
    *,
    forward,
    up,
    offset,
    noise,
    marker_height,
    rng,
    prefix,
    heel_off_lead,
    strike_velocity,
    toeoff_pitch=0.6,
):
    to_lab = lab_transform(forward, up, offset)
    local: dict[str, np.ndarray] = {}
    swings: list[Swing] = []
    ff_delay = 0.10
    for foot in "LR":
        heel, toe, pitch = foot_path(
            time,
            contacts[foot],
            heel_off_lead=heel_off_lead,
            foot_flat_delay=ff_delay,
            strike_velocity=strike_velocity,
            toeoff_pitch=toeoff_pitch,
        )
        if marker_height:
            up_v = np.column_stack([np.sin(pitch), np.zeros_like(pitch), np.cos(pitch)])
            heel, toe = heel + marker_height * up_v, toe + marker_height * up_v
        local[f"{foot}HEE"], local[f"{foot}TOE"] = heel, toe
        cs = contacts[foot]
        for c, n in zip(cs[:-1], cs[1:], strict=True):
            swings.append(
                Swing(
                    foot,
                    c.to - heel_off_lead,
                    c.to,
                    n.hs,
                    n.hs + ff_delay,
                    (c.u + FOOT_LENGTH / 2, c.w),
                    (n.u + FOOT_LENGTH / 2, n.w),
                )
            )
    swings.sort(key=lambda s: s.liftoff)
    p, _ = pelvis(time)
    for name, du, dw in PELVIS_MARKERS:
        local[name] = p + np.array([du, dw, 0.05])
    positions = {}
    for name, loc in local.items():
        lab = to_lab(loc)
        if noise:
            lab = lab + rng.normal(0.0, noise, lab.shape)
        positions[prefix + name] = lab
    return GaitTrial(rate, time, positions, swings, contacts, pelvis, to_lab)


def events_of(trial: GaitTrial, *, t_max: float | None = None) -> list[tuple[str, str, float]]:
    """(context, kind, time) of every toe-off ("off") and heel strike ("strike") in the record."""
    end = trial.time[-1] if t_max is None else t_max
    out = []
    for s in trial.swings:
        if 0 <= s.liftoff <= end:
            out.append(("Left" if s.foot == "L" else "Right", "off", s.liftoff))
        if 0 <= s.touchdown <= end:
            out.append(("Left" if s.foot == "L" else "Right", "strike", s.touchdown))
    return sorted(out, key=lambda e: e[2])
