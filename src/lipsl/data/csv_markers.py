"""Marker trajectories from CSV (or tab/semicolon separated) text exports.

Two layouts are read; the separator (comma, tab or semicolon) is detected.

**Flat layout** — one header row, one column per coordinate::

    # units: mm            (optional comment lines start with '#'; also '# rate: 100')
    frame,time,LASI_x,LASI_y,LASI_z,RASI_x,RASI_y,RASI_z,...,force
    s,s,mm,mm,mm,mm,mm,mm,...,N      (optional units row: no numeric cell)
    1,0.00,102.1,-250.3,951.0,...

* ``time`` (also ``t``, ``time_s``, ``Time (s)``) in seconds; without it, a ``frame``
  column and a ``# rate: <Hz>`` line (or the ``rate`` argument) give the time.
* ``<MARKER>_x``, ``_y``, ``_z`` (also ``.x``, ``:x`` or a blank before the axis, either
  case): the three coordinates of a marker in the laboratory axes.
* Any other column is an analog channel at the marker rate (e.g. a pull force [N]).
* Length unit: a units row, a ``# units: mm`` line, the ``units`` argument (``--units``
  on the command line), or unit suffixes in the header (``LASI_x [mm]``). One of them
  is required unless the values are in metres and stated so.

**Two-row header** — the common "frame, time, then marker triples" export, as written
by Vicon Nexus (``Trajectories`` block) and others: a row with the marker names above
the first column of each triple, then a row ``Frame, Sub Frame, X, Y, Z, X, Y, Z, ...``
(or ``Frame, Time, X, Y, Z, ...``), then optionally a units row (``mm``). Lines above
the name row are skipped; a single number on one of them (the Nexus rate line) is the
sampling rate in Hz.

Empty cells are missing samples (NaN, later interpolated or refused); any other cell that
is not a number is an error naming the file, the column and the line.
"""

from __future__ import annotations

import csv
import os
import re

import numpy as np

from ..model.validation import InputError
from .marker_data import MarkerData, length_scale

__all__ = ["read_csv"]

_TIME_NAMES = {"time", "t", "time_s", "times", "time_sec"}
_FRAME_NAMES = {"frame", "frames", "frame#", "frame_number", "frame number"}
_SUBFRAME_NAMES = {"sub frame", "subframe", "sub_frame"}
_COORD = re.compile(r"^(?P<name>.+?)[ _.:](?P<axis>[xyz])$", re.IGNORECASE)
_UNIT_SUFFIX = re.compile(r"\s*[\[(](?P<unit>[^\])]+)[\])]\s*$")


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _split(text: str, source: str) -> tuple[list[list[str]], list[int], dict[str, str]]:
    """Rows of cells without comment and blank lines, their line numbers, and metadata."""
    meta: dict[str, str] = {}
    kept: list[tuple[int, str]] = []
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if stripped.startswith("#"):
            key, sep, value = stripped.lstrip("#").partition(":")
            if sep:
                meta[key.strip().lower()] = value.strip()
        elif stripped:
            kept.append((number, line))
    if not kept:
        raise InputError(f"{source}: the CSV file holds no rows")
    sample = "\n".join(line for _, line in kept[:20])
    delimiter = max("\t;,", key=sample.count)
    rows = [[c.strip() for c in next(csv.reader([line], delimiter=delimiter))] for _, line in kept]
    return rows, [n for n, _ in kept], meta


def _columns_two_row(names: list[str], axes: list[str], source: str) -> list[str]:
    """Merge a marker-name row and an X/Y/Z row into flat column names."""
    out, current = [], None
    for i, axis in enumerate(axes):
        label = names[i] if i < len(names) else ""
        if axis.lower() in ("x", "y", "z"):
            if label:
                current = label
            if current is None:
                raise InputError(f"{source}: coordinate column {i + 1} has no marker name above it")
            out.append(f"{current}_{axis.lower()}")
        else:
            current = None
            out.append(axis or label)
    return out


def _find_layout(rows: list[list[str]], source: str) -> tuple[list[str], int, float | None]:
    """Return (column names, index of the first row after the header, rate from preamble)."""
    start = 0
    for i, row in enumerate(rows):
        if len(row) == 1 and row[0].lower() == "trajectories":
            start = i + 1
            break
    for i in range(start, min(len(rows), start + 30)):
        cells = [c.lower() for c in rows[i]]
        if sum(c in ("x", "y", "z") for c in cells) >= 3 and i > start:
            rate = None
            for row in rows[start : i - 1]:
                filled = [c for c in row if c]
                if len(filled) == 1 and _is_number(filled[0]):
                    rate = float(filled[0])
            return _columns_two_row(rows[i - 1], rows[i], source), i + 1, rate
    header = rows[start] if start < len(rows) else []
    if not any(_COORD.match(_UNIT_SUFFIX.sub("", c)) for c in header):
        raise InputError(
            f"{source}: no marker coordinate columns found (expected <MARKER>_x, _y, _z "
            "columns or a row of X, Y, Z under the marker names)"
        )
    return header, start + 1, None


def _header_units(columns: list[str], rows: list[list[str]], first: int) -> tuple[list[str], int]:
    """Strip unit suffixes (``LASI_x [mm]``) from ``columns``; read a units row if present.

    Returns the unit of each column and the index of the first data row.
    """
    units = [""] * len(columns)
    for j, col in enumerate(columns):
        match = _UNIT_SUFFIX.search(col)
        if match:
            units[j] = match.group("unit").strip()
            columns[j] = col[: match.start()].strip()
    if first < len(rows) and rows[first] and not any(_is_number(c) for c in rows[first] if c):
        row = rows[first]
        units = [u or (row[j] if j < len(row) else "") for j, u in enumerate(units)]
        first += 1
    return units, first


def _values(
    rows: list[list[str]], numbers: list[int], first: int, columns: list[str], source: str
) -> np.ndarray:
    """Numeric table of the data rows (empty, 'nan' and 'inf' cells become NaN)."""
    body = rows[first:]
    for i, row in enumerate(body):  # a further block (e.g. Nexus "Model Outputs") ends it
        cells = [c for c in row if c]
        if len(cells) == 1 and not _is_number(cells[0]) and row[0]:
            body = body[:i]
            break
    if not body:
        raise InputError(f"{source}: the CSV file holds a header but no data rows")
    values = np.full((len(body), len(columns)), np.nan)
    for i, row in enumerate(body):
        line = numbers[first + i]
        if len(row) > len(columns) and any(row[len(columns) :]):
            raise InputError(
                f"{source}: line {line} has {len(row)} cells, header has {len(columns)}"
            )
        for j, cell in enumerate(row[: len(columns)]):
            if cell:
                try:
                    values[i, j] = float(cell)
                except ValueError:
                    raise InputError(
                        f"{source}: column {columns[j]!r} line {line} is not a number ({cell!r})"
                    ) from None
    values[~np.isfinite(values)] = np.nan
    return values


def _classify(
    columns: list[str], column_units: list[str], values: np.ndarray, source: str
) -> tuple[dict[str, dict[str, int]], dict[str, np.ndarray], dict[str, str], int | None]:
    """Marker coordinate columns, analog channels with units, and the time column."""
    lower = [c.lower() for c in columns]
    coords: dict[str, dict[str, int]] = {}
    analogs: dict[str, np.ndarray] = {}
    analog_units: dict[str, str] = {}
    time_col = next((j for j, c in enumerate(lower) if c in _TIME_NAMES), None)
    frame_col = next((j for j, c in enumerate(lower) if c in _FRAME_NAMES), None)
    for j, col in enumerate(columns):
        if j in (time_col, frame_col) or lower[j] in _SUBFRAME_NAMES or not col:
            continue
        match = _COORD.match(col)
        if match:
            coords.setdefault(match.group("name"), {})[match.group("axis").lower()] = j
        else:
            analogs[col] = values[:, j]
            analog_units[col] = column_units[j]
    if not coords:
        raise InputError(f"{source}: no marker coordinate columns found")
    for name, axes in coords.items():
        for axis in "xyz":
            if axis not in axes:
                raise InputError(f"{source}: marker {name!r} has no {axis} column ({name}_{axis})")
    return coords, analogs, analog_units, time_col


def _unit(
    coords: dict[str, dict[str, int]],
    column_units: list[str],
    meta: dict[str, str],
    units: str | None,
    source: str,
) -> str:
    """The one length unit of the marker columns (file statement or ``units``)."""
    stated = {column_units[j].lower() for axes in coords.values() for j in axes.values()}
    stated.discard("")
    if "units" in meta:
        stated.add(meta["units"].lower())
    if len(stated) > 1:
        raise InputError(f"{source}: marker columns mix length units ({', '.join(sorted(stated))})")
    if stated and units is not None and stated != {units.strip().lower()}:
        raise InputError(f"{source}: file states unit {stated.pop()!r} but units={units!r} given")
    unit = stated.pop() if stated else units
    if unit is None:
        raise InputError(
            f"{source}: length unit of the marker columns not stated (add a units row, a "
            "'# units: mm' line, or give --units)"
        )
    return unit


def _timing(
    values: np.ndarray, time_col: int | None, name: str, rate: float | None, source: str
) -> tuple[float, float]:
    """Sampling rate [Hz] and time of the first row [s]."""
    if time_col is None:
        if rate is None:
            raise InputError(
                f"{source}: no time column and no sampling rate (add a 'time' column or "
                "a '# rate: <Hz>' line)"
            )
        return rate, 0.0  # time counted from the first row of the file
    t = values[:, time_col]
    if np.isnan(t).any():
        raise InputError(f"{source}: column {name!r} has empty cells")
    dt = np.diff(t)
    if t.size < 2 or np.any(dt <= 0):
        raise InputError(f"{source}: column {name!r} must increase row by row")
    step = float(np.median(dt))
    if np.max(np.abs(dt - step)) > 0.01 * step:
        raise InputError(f"{source}: column {name!r} is not uniformly sampled")
    rate_value = 1.0 / step
    if abs(rate_value - round(rate_value)) < 1e-6 * rate_value:
        rate_value = float(round(rate_value))
    return rate_value, float(t[0])


def read_csv(
    path: str | os.PathLike, *, units: str | None = None, rate: float | None = None
) -> MarkerData:
    """Read marker trajectories from a CSV export (layouts in the module docstring).

    Parameters
    ----------
    path : str or os.PathLike
        CSV file.
    units : str, optional
        Length unit of the marker columns (``"mm"``, ``"cm"``, ``"m"``) when the file
        does not state it; if the file states a different one, that is an error.
    rate : float, optional
        Sampling rate [Hz] when the file has no time column.

    Returns
    -------
    MarkerData
        Positions in metres; analog channels (other numeric columns) in file units.
    """
    source = os.fspath(path)
    try:
        with open(source, encoding="utf-8-sig") as fh:
            text = fh.read()
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{source}: cannot read the CSV file ({type(exc).__name__})") from None
    rows, numbers, meta = _split(text, source)
    columns, first, preamble_rate = _find_layout(rows, source)
    column_units, first = _header_units(columns, rows, first)
    values = _values(rows, numbers, first, columns, source)
    coords, analogs, analog_units, time_col = _classify(columns, column_units, values, source)
    unit = _unit(coords, column_units, meta, units, source)
    scale = length_scale(unit, source)
    given = rate or preamble_rate or (float(meta["rate"]) if "rate" in meta else None)
    time_name = columns[time_col] if time_col is not None else ""
    rate_value, start = _timing(values, time_col, time_name, given, source)
    positions = {
        name: values[:, [axes["x"], axes["y"], axes["z"]]] * scale for name, axes in coords.items()
    }
    for p in positions.values():
        p[np.isnan(p).any(axis=1)] = np.nan
    return MarkerData(
        source=source,
        rate=float(rate_value),
        positions=positions,
        units=unit,
        start_time=start,
        analogs=analogs,
        analog_rate=float(rate_value) if analogs else None,
        analog_units=analog_units,
        metadata={"format": "csv", **{k: v for k, v in meta.items() if k != "units"}},
    )
