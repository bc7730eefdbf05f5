"""Signal conditioning of marker trajectories: gap filling, zero-lag low-pass, derivatives.

* Gaps (missing samples) up to ``max_gap`` seconds are filled by a cubic spline through
  the samples present (as motion-capture software does); longer gaps are refused, since
  an interpolated step would be invented data.
* The low-pass filter is a Butterworth filter run forward and backward
  (:func:`scipy.signal.sosfiltfilt`), which cancels the phase lag — the standard
  treatment of marker data (Winter 2009, *Biomechanics and Motor Control of Human
  Movement*, 4th ed., §3.4). The two passes square the gain, so the cutoff of each pass
  is raised so that the combined gain is 1/sqrt(2) (-3 dB) exactly at the requested
  cutoff (Winter's correction, done here exactly for the bilinear-transform filter).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.signal import butter, sosfiltfilt

from ..model.validation import InputError
from .masks import runs

__all__ = [
    "derivative",
    "fill_gaps",
    "fill_short_gaps",
    "lowpass",
    "lowpass_runs",
    "pass_cutoff",
]


def _missing_rows(arr: np.ndarray) -> np.ndarray:
    """Rows (along the first axis) of ``arr`` with any NaN, as a boolean mask."""
    return np.isnan(arr.reshape(arr.shape[0], -1)).any(axis=1)


def _each_run(
    arr: np.ndarray, ok: np.ndarray, longer_than: int, fn: Callable[[np.ndarray], np.ndarray]
) -> np.ndarray:
    """``fn`` on each run of ``ok`` rows longer than ``longer_than`` rows; NaN elsewhere."""
    out = np.full_like(arr, np.nan)
    for a, b in runs(ok):
        if b - a > longer_than:
            out[a:b] = fn(arr[a:b])
    return out


def fill_gaps(
    x: np.ndarray,
    rate: float,
    *,
    max_gap: float = 0.1,
    name: str = "signal",
    source: str = "data",
    offset: int = 0,
    start_time: float = 0.0,
) -> tuple[np.ndarray, int]:
    """Fill the missing samples (NaN) of a trajectory by cubic-spline interpolation.

    Parameters
    ----------
    x : numpy.ndarray
        Samples, shape ``(n,)`` or ``(n, k)``; a row with any NaN is missing.
    rate : float
        Sampling rate [Hz].
    max_gap : float, optional
        Longest gap that may be filled [s], default 0.1 (10 frames at 100 Hz).
    name, source : str, optional
        Marker name and file name for the error message.
    offset : int, optional
        Frame number of ``x[0]`` in the file, for the error message.
    start_time : float, optional
        Time of frame 0 of the file [s], for the error message.

    Returns
    -------
    filled : numpy.ndarray
        Copy of ``x`` without NaN.
    n_filled : int
        Number of samples filled.

    Raises
    ------
    InputError
        When a gap is longer than ``max_gap``, touches the start or end of the record
        (no samples to interpolate from), or fewer than 4 samples are present.
    """
    arr = np.array(x, dtype=float)
    flat = arr.reshape(arr.shape[0], -1)
    missing = _missing_rows(arr)
    if not missing.any():
        return arr, 0
    n = missing.size
    for start, stop in runs(missing):
        length = stop - start
        t_a = start_time + (offset + start) / rate
        t_b = start_time + (offset + stop - 1) / rate
        where = f"frames {offset + start}-{offset + stop - 1} ({t_a:.3f}-{t_b:.3f} s)"
        if start == 0 or stop == n:
            raise InputError(
                f"{source}: marker {name!r} is missing in {where} at the "
                f"{'start' if start == 0 else 'end'} of the record; cannot interpolate"
            )
        if length / rate > max_gap + 1e-9:
            raise InputError(
                f"{source}: marker {name!r} has a gap of {length} frames ({length / rate:.3f} s) "
                f"in {where}, longer than the {max_gap:.3f} s that may be interpolated "
                "(max_gap, --max-gap)"
            )
    present = ~missing
    if present.sum() < 4:
        raise InputError(f"{source}: marker {name!r} is present in fewer than 4 frames")
    idx = np.arange(n)
    spline = CubicSpline(idx[present], flat[present], axis=0)
    flat = flat.copy()
    flat[missing] = spline(idx[missing])
    return flat.reshape(arr.shape), int(missing.sum())


def pass_cutoff(cutoff: float, rate: float, passes: int, order: int) -> float:
    """Cutoff of one pass so that ``passes`` passes give -3 dB at ``cutoff`` [Hz].

    For a digital Butterworth filter of order ``N`` (bilinear transform) the squared gain
    is ``1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^(2N))``; ``p`` passes give
    ``1/sqrt(2)`` at ``cutoff`` when
    ``tan(pi fc / fs) = tan(pi cutoff / fs) / (2^(1/p) - 1)^(1/(2N))`` (Winter 2009 §3.4.4).

    Parameters
    ----------
    cutoff : float
        Desired -3 dB frequency of the combined filter [Hz].
    rate : float
        Sampling rate fs [Hz].
    passes : int
        Number of passes (2 for forward-backward).
    order : int
        Butterworth order N of one pass.

    Returns
    -------
    float
        Cutoff of one pass [Hz].
    """
    factor = (2.0 ** (1.0 / passes) - 1.0) ** (1.0 / (2 * order))
    return rate / math.pi * math.atan(math.tan(math.pi * cutoff / rate) / factor)


def lowpass(
    x: np.ndarray, rate: float, cutoff: float, *, order: int = 4, source: str = "data"
) -> np.ndarray:
    """Zero-lag Butterworth low-pass filter along the first axis.

    Parameters
    ----------
    x : numpy.ndarray
        Samples, shape ``(n,)`` or ``(n, k)``, without NaN.
    rate : float
        Sampling rate [Hz].
    cutoff : float
        -3 dB cutoff of the zero-lag (forward-backward) filter [Hz]; 6 Hz is usual for
        marker trajectories of walking and stepping (Winter 2009).
    order : int, optional
        Order of the zero-lag filter (even: each pass has half of it), default 4.
    source : str, optional
        File name for error messages.

    Returns
    -------
    numpy.ndarray
        Filtered samples, same shape.
    """
    if order < 2 or order % 2:
        raise InputError(f"filter order must be an even integer >= 2 (got {order!r})")
    if not (0 < cutoff < rate / 2):
        raise InputError(
            f"cutoff must be positive and below half the sampling rate {rate / 2:g} Hz "
            f"(got {cutoff!r})"
        )
    fc = pass_cutoff(cutoff, rate, 2, order // 2)
    if fc >= 0.499 * rate:
        raise InputError(f"cutoff {cutoff:g} Hz is too close to half the sampling rate {rate:g} Hz")
    sos = butter(order // 2, fc, btype="low", fs=rate, output="sos")
    arr = np.asarray(x, dtype=float)
    padlen = 3 * (2 * sos.shape[0] + 1)
    if arr.shape[0] <= padlen:
        raise InputError(f"{source}: too few frames to filter ({arr.shape[0]}, need > {padlen})")
    return sosfiltfilt(sos, arr, axis=0)


def derivative(x: np.ndarray, rate: float) -> np.ndarray:
    """Time derivative by central differences (one-sided at the ends) [unit/s].

    Runs of samples without NaN are differentiated separately (one-sided at their ends);
    a sample next to no other is NaN.

    Parameters
    ----------
    x : numpy.ndarray
        Samples along the first axis.
    rate : float
        Sampling rate [Hz].

    Returns
    -------
    numpy.ndarray
        Derivative, same shape.
    """
    arr = np.asarray(x, dtype=float)
    ok = ~_missing_rows(arr)
    if ok.all() and arr.shape[0] > 1:
        return np.gradient(arr, 1.0 / rate, axis=0)
    return _each_run(arr, ok, 1, lambda run: np.gradient(run, 1.0 / rate, axis=0))


def fill_short_gaps(
    x: np.ndarray, rate: float, max_gap: float
) -> tuple[np.ndarray, int, list[tuple[int, int]]]:
    """Fill the interior gaps (NaN rows) up to ``max_gap`` seconds by a cubic spline.

    Unlike :func:`fill_gaps`, longer gaps and gaps at the ends of the record are left
    missing (NaN) and listed, so that each step can be judged by the data it needs.

    Parameters
    ----------
    x : numpy.ndarray
        Samples, shape ``(n,)`` or ``(n, k)``; a row with any NaN is missing.
    rate : float
        Sampling rate [Hz].
    max_gap : float
        Longest gap that is filled [s].

    Returns
    -------
    filled : numpy.ndarray
        Copy of ``x`` with the short gaps filled.
    n_filled : int
        Number of samples filled.
    left : list of (int, int)
        (start, stop) frame indices of the gaps left missing.
    """
    arr = np.array(x, dtype=float)
    flat = arr.reshape(arr.shape[0], -1)
    missing = _missing_rows(arr)
    flat[missing] = np.nan
    n = missing.size
    fill, left = [], []
    for start, stop in runs(missing):
        short = (stop - start) / rate <= max_gap + 1e-9
        (fill if short and start > 0 and stop < n else left).append((start, stop))
    present = ~missing
    if fill and present.sum() >= 4:
        idx = np.arange(n)
        spline = CubicSpline(idx[present], flat[present], axis=0)
        for start, stop in fill:
            flat[start:stop] = spline(idx[start:stop])
    else:
        left = sorted(left + fill)
        fill = []
    return flat.reshape(arr.shape), sum(b - a for a, b in fill), left


def lowpass_runs(
    x: np.ndarray, rate: float, cutoff: float, *, order: int = 4, source: str = "data"
) -> np.ndarray:
    """:func:`lowpass` on each run of samples without NaN; runs too short to filter are NaN.

    Parameters
    ----------
    x : numpy.ndarray
        Samples, shape ``(n,)`` or ``(n, k)``, NaN where missing.
    rate, cutoff : float
        Sampling rate and -3 dB cutoff [Hz].
    order : int, optional
        Order of the zero-lag filter, default 4.
    source : str, optional
        File name for error messages.

    Returns
    -------
    numpy.ndarray
        Filtered samples, same shape, NaN where missing or unfilterable.
    """
    arr = np.asarray(x, dtype=float)
    ok = ~_missing_rows(arr)
    if ok.all():
        return lowpass(arr, rate, cutoff, order=order, source=source)
    return _each_run(
        arr, ok, 3 * (order + 1), lambda run: lowpass(run, rate, cutoff, order=order, source=source)
    )
