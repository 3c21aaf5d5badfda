"""ASAM MDF4 recordings through the optional package asammdf (``pip install 'parrt[mdf]'``).

The column map of :mod:`diagnose.column_map` names, per channel, the MDF signal (``column``);
signals of different rates are resampled onto one time base.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from diagnose.channels import COORDINATES, TIME, TIME_WHEEL, WHEELS, all_channels, spec
from diagnose.column_map import ColumnMap, Entry, assemble, parse_column_map
from diagnose.recording import Recording, RecordingWarning
from diagnose.units import to_si
from toolbox.inputs import (
    InputError,
    as_float,
    closest,
)

MDF_INSTALL = "pip install 'parrt[mdf]' (or: pip install 'asammdf>=7')"
# without a column map, signals named as these channels (wheel channels with _LF, ...) are read
_TIME_CHANNELS = tuple(c.name for c in all_channels()
                       if c.dims == TIME and c.name not in COORDINATES)
_WHEEL_CHANNELS = tuple(c.name for c in all_channels() if c.dims == TIME_WHEEL)


def _import_asammdf(path: Path) -> Any:
    try:
        import asammdf
    except ImportError:
        raise InputError("reading MDF4 needs the optional package asammdf", file=path,
                         expected=MDF_INSTALL) from None
    return asammdf


def _mdf_signals(mdf: Any, cmap: ColumnMap | None, path: Path) -> list[tuple[Entry, Any]]:
    """Each map entry with its asammdf Signal (or, without a map, signals named as channels)."""
    names = sorted(mdf.channels_db)
    if cmap is None:
        entries = []
        for name in names:
            base, _, wheel = name.rpartition("_")
            if name in _TIME_CHANNELS:
                entries.append(Entry(name, name, None, None, None))
            elif wheel in WHEELS and base in _WHEEL_CHANNELS:
                entries.append(Entry(base, name, None, wheel, None))
        if not entries:
            raise InputError("no signal is named as a recording channel and no column map was "
                             "given", file=path, expected="a column map, or signals named e.g. "
                             "vx, yaw_rate, Fz_LF; the file holds " + ", ".join(names[:20]))
        used = {e.column for e in entries}
        ignored = [n for n in names if n not in used and n.lower() not in ("time", "t")]
        if ignored:
            warnings.warn(f"{path}: signals not named as channels, ignored (give a column map "
                          "to use them): " + ", ".join(ignored), RecordingWarning, stacklevel=3)
    else:
        entries = list(cmap.entries)
    found = []
    for entry in entries:
        if entry.channel == "time":
            raise InputError("time comes from the MDF4 master channels", file=cmap.file,
                             key="time", line=entry.line, expected="no 'time' entry")
        if spec(entry.channel).dims[0] != "time":
            raise InputError(f"channel '{entry.channel}' is not a time channel", file=path,
                             key=entry.channel, expected="time channels only in MDF4")
        if entry.column not in mdf.channels_db:
            raise InputError(f"signal '{entry.column}' (channel '{entry.channel}') is not in "
                             "the file", file=path, key=entry.channel,
                             suggestions=closest(entry.column, names))
        group, index = mdf.channels_db[entry.column][0]
        found.append((entry, mdf.get(entry.column, group=group, index=index)))
    return found


def load_mdf(path: str | Path, column_map: Mapping | str | Path | None = None) -> Recording:
    """Read an ASAM MDF4 file; signals of different rates are resampled onto one time base.

    The time base is the ``mdf.rate`` [Hz] of the map over the span all signals cover, or
    else the timestamps of the fastest signal within that span; the others are interpolated
    linearly (no anti-alias filter: a much faster signal should be averaged first).
    """
    path = Path(path)
    asammdf = _import_asammdf(path)
    if not path.is_file():
        raise InputError("file not found", file=path)
    cmap = None if column_map is None else parse_column_map(column_map, default_file=str(path))
    if cmap is not None and "csv" in cmap.options:
        raise InputError("a 'csv' section applies to CSV files only", file=cmap.file, key="csv")
    try:
        mdf = asammdf.MDF(str(path))
    except Exception as exc:  # asammdf raises many types for a file it cannot parse
        raise InputError(f"not a readable MDF4 file ({exc})", file=path) from None
    try:
        signals = _mdf_signals(mdf, cmap, path)
    finally:
        mdf.close()
    for entry, signal in signals:
        if signal.timestamps.size < 2 or np.any(np.diff(signal.timestamps) <= 0):
            raise InputError(f"signal '{entry.column}' (channel '{entry.channel}'): timestamps "
                             "not strictly increasing", file=path, key=entry.channel)
    start = max(float(s.timestamps[0]) for _, s in signals)
    end = min(float(s.timestamps[-1]) for _, s in signals)
    if end <= start:
        raise InputError("the signals share no common time span", file=path,
                         expected="signals recorded over the same interval")
    rate = (cmap.options.get("mdf", {}).get("rate") if cmap else None)
    if rate is not None:
        rate = as_float(rate, file=cmap.file, key="mdf.rate", line=None)
        if rate <= 0:
            raise InputError(f"got {rate:g}", file=cmap.file, key="mdf.rate",
                             expected="a sampling rate > 0 [Hz]")
        time = start + np.arange(int(np.floor((end - start) * rate + 1e-9)) + 1) / rate
    else:
        fastest = min((s for _, s in signals), key=lambda s: np.median(np.diff(s.timestamps)))
        stamps = fastest.timestamps
        # stamps equal to the span's ends up to rounding belong to it
        slack = 1e-6 * float(np.median(np.diff(stamps)))
        time = stamps[(stamps >= start - slack) & (stamps <= end + slack)]
    time_entry = Entry("time", "master", "s", None, None)
    columns: dict[Entry, np.ndarray] = {time_entry: time}
    file = cmap.file if cmap else str(path)
    for entry, signal in signals:
        unit = entry.unit if entry.unit is not None else (signal.unit or None)
        entry = Entry(entry.channel, entry.column, unit, entry.wheel, entry.line)
        try:
            samples = np.asarray(signal.samples, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"signal '{entry.column}' (channel '{entry.channel}') is not "
                             "numeric", file=path, key=entry.channel) from None
        values = np.interp(time, signal.timestamps, samples)
        columns[entry] = to_si(values, unit, spec(entry.channel).quantity, file=file,
                               channel=entry.channel, column=entry.column,
                               key=f"{entry.channel}.unit", line=entry.line)
    the_map = ColumnMap(tuple(columns), {}, dict(cmap.attributes) if cmap else {}, file)
    return Recording(assemble(the_map, "time", columns, str(path)), source=str(path))

