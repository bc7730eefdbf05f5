"""C3D files (optional extra ``lipsl[c3d]``, ezc3d): marker trajectories, analogs, events.

:func:`read_c3d` parses the file with ezc3d in a child interpreter (a corrupted file that
crashes or hangs ezc3d is refused with a clear message instead of taking the calling
process down) and checks the header's frame count first (ezc3d silently reads the frames
that are present in a truncated file). Positions are converted to metres from
``POINT:UNITS``; points with a negative residual are NaN.

Events: the ``EVENT`` parameter group (``LABELS``, ``CONTEXTS``, ``TIMES`` as minutes and
seconds) and the events of the file header are kept as :class:`FileEvent`. Their times
count from frame 1 of the capture (time 0); the data may start later, at frame
``TRIAL:ACTUAL_START_FIELD`` (two 16-bit words, low first) or, without it, the header's
first frame, so ``(first frame - 1) / POINT:RATE`` is subtracted to give times from the
first frame of the data.
"""

from __future__ import annotations

import importlib.util
import json
import os
import struct
import subprocess
import sys
import tempfile

import numpy as np

from ..model.validation import InputError
from .marker_data import FileEvent, MarkerData, length_scale

__all__ = ["C3D_READ_TIMEOUT", "read_c3d"]


def _c3d_expected_size(path: str) -> tuple[int, int] | None:
    """Return (expected byte size, frames in header) from a C3D header, or None if unknown.

    C3D header (512 bytes, 16-bit words): word 1 parameter block and 0x50, word 2 number
    of 3D points, word 3 analog samples per 3D frame, words 4-5 first and last frame,
    words 7-8 scale factor (negative: float data), word 9 first data block. The processor
    type (84 Intel, 85 DEC, 86 MIPS big-endian) is byte 4 of the parameter section.
    """
    with open(path, "rb") as fh:
        head = fh.read(512)
        if len(head) < 512 or head[1] != 0x50:
            return None
        fh.seek((head[0] - 1) * 512)
        param = fh.read(4)
    if len(param) < 4:
        return None
    endian = ">" if param[3] == 86 else "<"
    words = struct.unpack(endian + "9H", head[:18])
    n_points, n_analog, first, last, data_start = words[1], words[2], words[3], words[4], words[8]
    if param[3] == 85:  # DEC (VAX) float: the sign is the top bit of the first word
        float_data = bool(head[13] & 0x80)
    else:
        float_data = struct.unpack(endian + "f", head[12:16])[0] < 0
    if last < first or last == 0xFFFF or data_start == 0:
        return None
    n_frames = last - first + 1
    word = 4 if float_data else 2
    size = (data_start - 1) * 512 + n_frames * (4 * n_points + n_analog) * word
    return size, n_frames


#: Seconds the isolated C3D reader may take before the file is refused (environment
#: variable ``LIPSL_C3D_TIMEOUT`` overrides it; ezc3d reads a normal trial in well under 1 s).
C3D_READ_TIMEOUT = float(os.environ.get("LIPSL_C3D_TIMEOUT", "30"))

# ezc3d (C++) can crash the interpreter (segmentation fault) or hang on corrupted
# parameter sections, so the file is parsed in a child interpreter that hands back plain
# arrays; a crash or a hang there becomes a one-line InputError here.
_C3D_CHILD = r"""
import json, sys
import numpy as np
import ezc3d
name, out = sys.argv[1], sys.argv[2]
try:
    c = ezc3d.c3d(name, extract_forceplat_data=False)
except Exception as exc:
    detail = str(exc).split(":")[0].strip() or type(exc).__name__
    json.dump({"error": detail}, open(out + ".json", "w"))
    sys.exit(0)
p = c["parameters"]
def value(group, key, flat=True):
    try:
        v = p[group][key]["value"]
    except (KeyError, TypeError):
        return None
    if isinstance(v, (list, tuple)):
        return [str(x) for x in v]
    v = np.asarray(v, dtype=float)
    return (np.ravel(v) if flat else v).tolist()
ev = c["header"].get("events", {})
header_events = [
    [str(lab), float(t)]
    for lab, t in zip(ev.get("events_label", ()), ev.get("events_time", ()))
    if str(lab).strip()
]
meta = {
    "event_labels": value("EVENT", "LABELS") or [],
    "event_contexts": value("EVENT", "CONTEXTS") or [],
    "event_times": value("EVENT", "TIMES", flat=False),
    "header_events": header_events,
    "actual_start": value("TRIAL", "ACTUAL_START_FIELD"),
    "labels": value("POINT", "LABELS") or [],
    "rate": value("POINT", "RATE"),
    "units": value("POINT", "UNITS") or [],
    "analog_labels": value("ANALOG", "LABELS") or [],
    "analog_units": value("ANALOG", "UNITS") or [],
    "analog_rate": value("ANALOG", "RATE"),
    "first_frame": int(c["header"]["points"].get("first_frame", 0)),
}
arrays = {"points": np.asarray(c["data"]["points"], dtype=float)}
res = c["data"].get("meta_points", {}).get("residuals")
if res is not None:
    arrays["residuals"] = np.asarray(res, dtype=float)
arrays["analogs"] = np.asarray(c["data"].get("analogs", np.zeros((1, 0, 0))), dtype=float)
np.savez(out + ".npz", **arrays)
json.dump(meta, open(out + ".json", "w"))
"""


def _parse_c3d_isolated(name: str) -> tuple[dict, dict]:
    """Parse ``name`` with ezc3d in a child interpreter; return (meta, arrays)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "c3d")
        try:
            proc = subprocess.run(
                [sys.executable, "-c", _C3D_CHILD, name, out],
                capture_output=True,
                text=True,
                timeout=C3D_READ_TIMEOUT,
            )
        except subprocess.TimeoutExpired:
            raise InputError(
                f"{name}: not a readable C3D file (the reader did not finish in "
                f"{C3D_READ_TIMEOUT:g} s)"
            ) from None
        if proc.returncode != 0 or not os.path.exists(out + ".json"):
            raise InputError(
                f"{name}: not a readable C3D file (the C3D reader failed, exit status "
                f"{proc.returncode})"
            )
        with open(out + ".json") as fh:
            meta = json.load(fh)
        if "error" in meta:
            raise InputError(f"{name}: not a readable C3D file ({meta['error']})")
        with np.load(out + ".npz") as npz:
            arrays = {k: npz[k] for k in npz.files}
    return meta, arrays


def read_c3d(path: str | os.PathLike) -> MarkerData:
    """Read marker trajectories and analog channels from a C3D file with ezc3d.

    The file is parsed in a child interpreter (see :data:`C3D_READ_TIMEOUT`), so that a
    corrupted file that crashes or hangs ezc3d is refused with a clear message instead of
    taking the calling process down.

    Parameters
    ----------
    path : str or os.PathLike
        C3D file.

    Returns
    -------
    MarkerData
        Positions converted to metres from ``POINT:UNITS``; points with a negative
        residual (invalid in the C3D convention) or NaN coordinates are NaN.

    Raises
    ------
    InputError
        When the file is not a C3D file, is truncated, or states no usable unit/rate.
    ImportError
        When ezc3d is missing (one line naming the extra ``lipsl[c3d]``).
    """
    name = os.fspath(path)
    if importlib.util.find_spec("ezc3d") is None:  # pragma: no cover - environment
        raise ImportError("reading C3D files needs ezc3d: pip install 'lipsl[c3d]'")
    if not os.path.isfile(name):
        raise InputError(f"{name}: no such file")
    expected = _c3d_expected_size(name)
    if expected is not None:
        size, n_header = expected
        if os.path.getsize(name) < size:
            raise InputError(
                f"{name}: truncated C3D file (header announces {n_header} frames, "
                f"{os.path.getsize(name)} of {size} bytes present)"
            )
    meta, arrays = _parse_c3d_isolated(name)
    points = arrays["points"]
    labels = [str(s).strip() for s in meta["labels"]]
    if points.ndim != 3 or points.shape[2] == 0 or not labels:
        raise InputError(f"{name}: the C3D file holds no marker frames")
    if not meta["rate"]:
        raise InputError(f"{name}: POINT:RATE is missing; cannot build the time axis")
    rate = float(meta["rate"][0])
    unit_values = meta["units"]
    unit = str(unit_values[0]).strip() if unit_values else ""
    if not unit:
        raise InputError(f"{name}: POINT:UNITS is missing; cannot convert positions to metres")
    scale = length_scale(unit, f"{name}: POINT:UNITS")
    xyz = points[:3].transpose(1, 2, 0) * scale  # (markers, frames, 3)
    residuals = arrays.get("residuals")
    if residuals is not None and np.shape(residuals)[1:] == points.shape[1:]:
        xyz[np.asarray(residuals)[0] < 0] = np.nan
    xyz[np.isnan(xyz).any(axis=2)] = np.nan
    positions = {lab: xyz[i] for i, lab in enumerate(labels[: xyz.shape[0]])}
    analogs, analog_units, analog_rate = _analogs(meta, arrays["analogs"], name)
    first = _first_frame(meta)
    return MarkerData(
        source=name,
        rate=rate,
        positions=positions,
        units=unit,
        start_time=0.0,
        analogs=analogs,
        analog_rate=analog_rate,
        analog_units=analog_units,
        metadata={"format": "c3d", "first_frame": first},
        events=_events(meta, rate, first, name),
    )


def _analogs(meta: dict, data: np.ndarray, name: str):
    """Analog channels (label -> samples), their units and rate [Hz] (None without any)."""
    analogs: dict[str, np.ndarray] = {}
    units: dict[str, str] = {}
    if not (data.ndim == 3 and data.shape[1] and data.shape[2]):
        return analogs, units, None
    labels = [str(s).strip() for s in meta["analog_labels"]]
    unit_values = list(meta["analog_units"])
    if not meta["analog_rate"]:
        raise InputError(f"{name}: ANALOG:RATE is missing for the analog channels")
    for i, lab in enumerate(labels[: data.shape[1]]):
        analogs[lab] = data[0, i]
        units[lab] = str(unit_values[i]).strip() if i < len(unit_values) else ""
    return analogs, units, float(meta["analog_rate"][0])


def _first_frame(meta: dict) -> int:
    """First frame of the data, 1-based: TRIAL:ACTUAL_START_FIELD, else the header's."""
    start = meta.get("actual_start")
    if isinstance(start, list) and start and all(np.isfinite(start)):
        words = [int(v) for v in start[:2]] + [0]
        if words[0] > 0 or words[1] > 0:
            return words[0] + 65536 * words[1]
    return int(meta["first_frame"]) + 1


def _events(meta: dict, rate: float, first: int, name: str) -> list[FileEvent]:
    """File events with times from the first frame of the data [s]."""
    shift = (first - 1) / rate
    out = []
    labels, contexts, times = meta["event_labels"], meta["event_contexts"], meta["event_times"]
    if labels and isinstance(times, list) and times:
        arr = np.asarray(times, dtype=float)
        if arr.ndim == 2 and arr.shape[0] == 2:
            seconds = arr[0] * 60.0 + arr[1]
        elif arr.ndim == 1:
            seconds = arr
        else:
            raise InputError(f"{name}: EVENT:TIMES has an unexpected shape {arr.shape}")
        for i, label in enumerate(labels[: seconds.size]):
            if np.isfinite(seconds[i]):
                context = str(contexts[i]) if i < len(contexts) else ""
                out.append(
                    FileEvent(str(label).strip(), context.strip(), float(seconds[i] - shift))
                )
    for label, t in meta["header_events"]:
        if np.isfinite(t):
            out.append(FileEvent(str(label).strip(), "", float(t) - shift, "header"))
    return sorted(out, key=lambda e: e.time)
