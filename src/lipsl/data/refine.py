"""Sub-frame timing of a marker leaving (or reaching) rest: a change-point fit.

The zero-lag 6 Hz filter that makes foot speeds robust also smears every event: the
filtered speed of a foot that leaves the ground rises some 20-50 ms before it does. So
the time is refined on the unfiltered positions ``p(t)`` (short gaps filled) of the
marker that defines the event, in a window that starts in the rest before it:

* the rest position ``c`` is the median of the window's first ``rest_time`` seconds
  (before the filtered speed rose), the noise ``s`` the median absolute deviation there
  (scaled to a standard deviation, three axes combined);
* the window ends where the marker is ``max(min_displacement, noise_factor * s)`` away
  from ``c`` (two frames in a row);
* the model is rest until ``t0``, then a constant acceleration:
  ``p(t) = c + b (t - t0)^2`` for ``t > t0`` (``b`` per axis, least squares); ``t0`` is
  the candidate on a grid of 1/20 frame with the least squared residual.

A foot leaves the ground from rest with zero velocity, so its displacement grows as
``(t - t0)^2`` at first, whatever its later path; the fit needs no threshold on speed
and uses every sample of the window. Touchdown is the same fit with time reversed (the
marker reaching its rest position). Accuracy on synthetic trials with known events is
measured by ``benchmarks/event_accuracy.py`` (table in docs/event_accuracy.md).
"""

from __future__ import annotations

import numpy as np

__all__ = ["EVENT_CUTOFF", "SLOW_PHASE", "refine_event", "refine_onset", "speed_corner"]

#: Candidate grid of the change point, in frames.
GRID = 0.05
#: Cutoff of the lightly filtered speed used for the corner fit [Hz] (at most 0.3 x rate).
EVENT_CUTOFF = 20.0
#: A slow phase longer than this between the two estimates is a roll-off [s].
SLOW_PHASE = 0.03


def _forward(time: np.ndarray, x: np.ndarray, i_c: int, reverse: bool):
    """Times, samples and ``i_c`` as float arrays, time reversed (``t -> -t``) for ``reverse``."""
    t = np.asarray(time, dtype=float)
    x = np.asarray(x, dtype=float)
    if reverse:
        t, x, i_c = -t[::-1], x[::-1], t.size - i_c
    return t, x, i_c, float(t[1] - t[0])


def _candidates(tw: np.ndarray, dt: float) -> np.ndarray:
    """Change-point candidates inside the window ``tw``: a grid of :data:`GRID` frames."""
    return np.arange(tw[1], tw[-2], GRID * dt)


def refine_onset(
    time: np.ndarray,
    p: np.ndarray,
    i_c: int,
    *,
    reverse: bool = False,
    rest_time: float = 0.15,
    min_displacement: float = 0.003,
    noise_factor: float = 10.0,
    max_after: float = 0.2,
) -> float | None:
    """Time [s] a marker leaves rest (or, with ``reverse``, reaches it).

    Parameters
    ----------
    time : numpy.ndarray
        Frame times [s], uniform.
    p : numpy.ndarray
        Unfiltered positions of the marker, shape ``(n, 3)`` [m], NaN where missing.
    i_c : int
        First frame of the movement by the filtered speed (with ``reverse``: the first
        frame of rest after it).
    reverse : bool, optional
        Refine the end of a movement (touchdown) instead of its start.
    rest_time : float, optional
        Rest before the movement used for the rest position and noise [s].
    min_displacement : float, optional
        Smallest displacement that ends the fit window [m].
    noise_factor : float, optional
        Noise standard deviations that end the fit window.
    max_after : float, optional
        Longest fit window after ``i_c`` [s].

    Returns
    -------
    float or None
        Event time [s]; None when the window lacks data (gap, edge of the record).
    """
    t, x, i_c, dt = _forward(time, p, i_c, reverse)
    n_rest = max(int(round(rest_time / dt)), 3)
    a = i_c - n_rest
    if a < 0 or i_c >= t.size:
        return None
    rest = x[a:i_c]
    if not np.all(np.isfinite(rest)):
        return None
    c = np.median(rest, axis=0)
    sigma = 1.4826 * np.median(np.abs(rest - c), axis=0)
    limit = max(min_displacement, noise_factor * float(np.sqrt(np.sum(sigma**2))))
    d = np.linalg.norm(x - c, axis=1)
    cap = min(t.size - 1, i_c + max(int(round(max_after / dt)), 2))
    e = a + 3
    while e < cap and not (d[e] > limit and d[e + 1] > limit):
        e += 1
    if e >= cap or not np.all(np.isfinite(x[a : e + 2])):
        return None
    tw, pw = t[a : e + 2], x[a : e + 2] - c
    cand = _candidates(tw, dt)
    if cand.size == 0:
        return None
    basis = np.clip(tw[None, :] - cand[:, None], 0.0, None) ** 2
    num = basis @ pw
    den = np.einsum("ij,ij->i", basis, basis)
    with np.errstate(divide="ignore", invalid="ignore"):
        gain = np.where(den > 0, np.einsum("ij,ij->i", num, num) / den, 0.0)
    t0 = float(cand[int(np.argmax(gain))])
    return -t0 if reverse else t0


def speed_corner(
    time: np.ndarray,
    speed: np.ndarray,
    i_c: int,
    *,
    reverse: bool = False,
    level: float = 1.0,
    before: float = 0.16,
) -> float | None:
    """Corner of the speed where a slow phase ends and the swing's fast rise begins [s].

    A continuous two-piece linear fit ``s0 + k1 (t - t0) + k2 (t - t0)+`` to the lightly
    filtered speed, over ``before`` seconds up to the frame where the speed first reaches
    ``level`` after ``i_c``; ``t0`` on a grid of 1/20 frame. A marker that creeps while
    the foot rolls over it (heel rise with a toe marker above the toe joint, the heel
    rolling after a heel strike) moves slowly but not at rest: this is the instant that
    phase ends.

    Parameters
    ----------
    time, speed : numpy.ndarray
        Frame times [s] and lightly filtered marker speed [m/s].
    i_c : int
        First frame of the movement by the filtered speed (``reverse``: first frame of
        rest after it).
    reverse : bool, optional
        The end of a movement (touchdown) instead of its start.
    level : float, optional
        Speed of the fast rise that ends the window [m/s].
    before : float, optional
        Window length [s].

    Returns
    -------
    float or None
        Corner time [s]; None when the window lacks data.
    """
    t, v, i_c, dt = _forward(time, speed, i_c, reverse)
    e = max(i_c, 0)
    while e < v.size - 1 and not v[e] >= level:
        e += 1
    a = e - max(int(round(before / dt)), 4)
    if e >= v.size - 1 or a < 0 or not np.all(np.isfinite(v[a : e + 1])):
        return None
    tw, vw = t[a : e + 1], v[a : e + 1]
    cand = _candidates(tw, dt)
    best, t0 = np.inf, None
    ones = np.ones_like(tw)
    for c in cand:
        x = np.column_stack([ones, tw - c, np.clip(tw - c, 0.0, None)])
        coef, *_ = np.linalg.lstsq(x, vw, rcond=None)
        r = float(np.sum((vw - x @ coef) ** 2))
        if r < best:
            best, t0 = r, float(c)
    if t0 is None:
        return None
    return -t0 if reverse else t0


def refine_event(
    time: np.ndarray,
    p: np.ndarray,
    speed: np.ndarray,
    i_c: int,
    *,
    reverse: bool = False,
) -> float | None:
    """Lift-off (or, ``reverse``, touchdown) time of one marker [s].

    The change point from rest (:func:`refine_onset`, exact for a marker at rest until
    it leaves) and the speed corner (:func:`speed_corner`) agree within
    :data:`SLOW_PHASE` for a marker that leaves from rest; the change point is then
    returned. When the corner comes later, the marker crept before (a roll-off): the
    corner, the end of the slow phase, is returned.
    """
    cp = refine_onset(time, p, i_c, reverse=reverse)
    corner = speed_corner(time, speed, i_c, reverse=reverse)
    if cp is None:
        return corner
    if corner is None:
        return cp
    late = (cp - corner) if reverse else (corner - cp)
    return corner if late > SLOW_PHASE else cp
