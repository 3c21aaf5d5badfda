"""Reading recordings from netCDF, CSV with a column map, and ASAM MDF4 (optional ``asammdf``).

A column map says, per channel of :mod:`diagnose.channels`, which column (CSV) or signal (MDF4)
holds it and in which unit; wheel channels take one entry per wheel::

    time: {column: "t", unit: "s"}
    vx: {column: "v_x", unit: "km/h"}
    Fz:
      - {column: "Fz_FL", wheel: LF, unit: "kN"}
      - {column: "Fz_FR", wheel: RF, unit: "kN"}

plus the optional sections ``csv`` (header_line, skip_lines, delimiter, decimal), ``mdf``
(rate) and ``attributes`` (e.g. steering_ratio). Everything is described in docs/recordings.md.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from diagnose.channels import WHEELS, spec, wheel_suggestions
from diagnose.recording import Recording, RecordingWarning, load_netcdf
from diagnose.units import to_si
from parrt.inputs import (
    InputError,
    as_float,
    check_keys,
    closest,
    key_line,
    load_yaml,
    mapping_line,
    require_mapping,
)

SECTIONS = {"csv": ("header_line", "skip_lines", "delimiter", "decimal"), "mdf": ("rate",),
            "attributes": None}
ENTRY_KEYS = ("column", "unit", "wheel")
SUFFIXES = {".nc": "netcdf", ".nc4": "netcdf", ".cdf": "netcdf", ".csv": "csv", ".txt": "csv",
            ".tsv": "csv", ".mf4": "mdf", ".mdf": "mdf"}
#: Units of a CSV time column holding dates and times (counted in seconds from the first row).
DATETIME_UNITS = ("datetime", "iso8601")
MDF_INSTALL = "pip install 'parrt[mdf]' (or: pip install 'asammdf>=7')"


@dataclass(frozen=True)
class Entry:
    """One column of the map: channel, source column, unit, wheel, and the map line."""

    channel: str
    column: str
    unit: str | None
    wheel: str | None
    line: int | None


@dataclass(frozen=True)
class ColumnMap:
    """A parsed column map: its entries, the CSV and MDF options and the global attributes."""

    entries: tuple[Entry, ...]
    options: Mapping[str, Mapping[str, Any]]
    attributes: Mapping[str, Any]
    file: str


def parse_column_map(column_map: Mapping | str | Path, *, default_file: str) -> ColumnMap:
    """Read and check a column map given as a mapping or a YAML file."""
    if isinstance(column_map, str | Path):
        file, raw = str(column_map), load_yaml(column_map)
    else:
        file, raw = default_file, column_map
    raw = require_mapping(raw, file=file, key="column map", line=None)
    entries, options, attributes = [], {}, {}
    for name, value in raw.items():
        name, line = str(name), key_line(raw, name)
        if name in SECTIONS:
            section = require_mapping(value, file=file, key=name, line=line)
            if SECTIONS[name] is not None:
                check_keys(section, SECTIONS[name], file=file, section=f"{name}.")
                options[name] = dict(section)
            else:
                attributes = dict(section)
            continue
        declared = spec(name, file=file, key=name, line=line)
        items = value if isinstance(value, list) else [value]
        for item in items:
            item = require_mapping(item, file=file, key=name, line=line)
            item_line = mapping_line(item) or line
            check_keys(item, ENTRY_KEYS, file=file, section=f"{name}.", required=("column",))
            wheel = item.get("wheel")
            if ("wheel" in declared.dims) != (wheel is not None):
                need = "one entry per wheel with 'wheel: LF' (or RF, LR, RR)" \
                    if "wheel" in declared.dims else "no 'wheel' (not a wheel channel)"
                raise InputError(f"channel '{name}' is on dims ({', '.join(declared.dims)})",
                                 file=file, key=name, line=item_line, expected=need)
            if wheel is not None and str(wheel) not in WHEELS:
                raise InputError(f"unknown wheel '{wheel}'", file=file, key=f"{name}.wheel",
                                 line=item_line, expected="one of " + ", ".join(WHEELS),
                                 suggestions=wheel_suggestions(str(wheel)))
            entry = Entry(name, str(item["column"]), item.get("unit"),
                          None if wheel is None else str(wheel), item_line)
            if any((e.channel, e.wheel) == (entry.channel, entry.wheel) for e in entries):
                raise InputError(f"channel '{name}'" + (f" wheel {wheel}" if wheel else "")
                                 + " is mapped twice", file=file, key=name, line=item_line)
            entries.append(entry)
    if "steering_ratio" in attributes:
        attributes["steering_ratio"] = as_float(attributes["steering_ratio"], file=file,
                                                key="attributes.steering_ratio",
                                                line=key_line(raw["attributes"],
                                                              "steering_ratio"))
    if not entries:
        raise InputError("column map names no channel", file=file)
    return ColumnMap(tuple(entries), options, attributes, file)


def _row_dim(cmap: ColumnMap) -> str:
    """``time`` or ``cycle``: what the rows of a CSV are; mixed maps are errors."""
    dims = {spec(e.channel).dims[0] for e in cmap.entries}
    if "checkpoint" in dims or "y" in dims:
        raise InputError("tread_depth and odometer (dims checkpoint x wheel x y) cannot be "
                         "read from a table; write them to a netCDF recording", file=cmap.file)
    if dims == {"time", "cycle"}:
        raise InputError("a column map mixes time channels and cycle channels", file=cmap.file,
                         expected="one table per kind of row (time samples or drive cycles)")
    row = dims.pop()
    if row == "time" and not any(e.channel == "time" for e in cmap.entries):
        raise InputError("missing time: the column map has no 'time' entry", file=cmap.file,
                         key="time", expected="time: {column: ..., unit: s}")
    return row


def _assemble(cmap: ColumnMap, row: str, columns: dict[Entry, np.ndarray],
              source: str) -> xr.Dataset:
    """A Dataset in SI from converted columns, wheel entries stacked on the wheel dimension."""
    wheels = [w for w in WHEELS if any(e.wheel == w for e in cmap.entries)]
    data: dict[str, Any] = {}
    coords: dict[str, Any] = {}
    n = len(next(iter(columns.values())))
    for channel in dict.fromkeys(e.channel for e in cmap.entries):
        declared = spec(channel)
        mine = [e for e in cmap.entries if e.channel == channel]
        attrs = {"units": declared.unit}
        if "wheel" in declared.dims:
            stack = np.full((n, len(wheels)), np.nan)
            for entry in mine:
                stack[:, wheels.index(entry.wheel)] = columns[entry]
            attrs["wheels_recorded"] = " ".join(
                w for w in wheels if any(e.wheel == w for e in mine))
            attrs["source_columns"] = " ".join(
                next((e.column for e in mine if e.wheel == w), "-") for w in wheels)
            data[channel] = ((row, "wheel"), stack, attrs)
        else:
            attrs["source_columns"] = mine[0].column
            if declared.quantity is None:
                attrs = {}
            target = coords if channel in ("time", "cycle", "cycle_track", "cycle_distance") \
                else data
            target[channel] = ((row,), columns[mine[0]], attrs)
    if wheels:
        coords["wheel"] = ("wheel", wheels)
    return xr.Dataset(data, coords, attrs={**cmap.attributes, "source_file": Path(source).name})


def _convert(entry: Entry, values: np.ndarray, source: str, cmap: ColumnMap) -> np.ndarray:
    declared = spec(entry.channel)
    if declared.quantity is None:
        return np.asarray(values, dtype=str)
    return to_si(values, entry.unit, declared.quantity, file=cmap.file, channel=entry.channel,
                 column=entry.column, key=f"{entry.channel}.unit", line=entry.line)


def load_csv(path: str | Path, column_map: Mapping | str | Path) -> Recording:
    """Read a CSV table whose columns the map names (rows are time samples or drive cycles)."""
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", file=path)
    cmap = parse_column_map(column_map, default_file=str(path))
    if "mdf" in cmap.options:
        raise InputError("an 'mdf' section applies to MDF4 files only", file=cmap.file, key="mdf")
    row = _row_dim(cmap)
    options = cmap.options.get("csv", {})
    header_line = int(options.get("header_line", 1))
    skip = int(options.get("skip_lines", 0))
    decimal = str(options.get("decimal", "."))
    delimiter = options.get("delimiter", "\t" if path.suffix == ".tsv" else ",")
    skipped = list(range(header_line - 1)) + list(range(header_line, header_line + skip))
    try:
        table = pd.read_csv(path, sep=delimiter, skiprows=skipped, header=0, dtype=str,
                            skip_blank_lines=False, skipinitialspace=True)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(f"not a readable CSV table ({exc})", file=path) from None
    table.columns = [str(c).strip() for c in table.columns]
    first_line = header_line + skip + 1
    columns: dict[Entry, np.ndarray] = {}
    for entry in cmap.entries:
        if entry.column not in table.columns:
            raise InputError(f"column '{entry.column}' (channel '{entry.channel}') is not in "
                             "the header", file=path, key=entry.channel, line=header_line,
                             expected="one of " + ", ".join(table.columns),
                             suggestions=closest(entry.column, table.columns))
        text = table[entry.column].str.strip()
        if spec(entry.channel).quantity is None:
            columns[entry] = _convert(entry, text.fillna("").to_numpy(), str(path), cmap)
            continue
        if entry.channel == "time" and str(entry.unit).strip() in DATETIME_UNITS:
            columns[entry], start = _datetime_seconds(text, entry, path, first_line)
            cmap = replace(cmap, attributes={**cmap.attributes, "start_time": start})
            continue
        if decimal != ".":
            text = text.str.replace(decimal, ".", regex=False)
        numbers = pd.to_numeric(text, errors="coerce")
        bad = np.flatnonzero(numbers.isna().to_numpy() & text.notna().to_numpy()
                             & ~text.str.lower().isin(["nan", "na", ""]).to_numpy())
        if bad.size:
            raise InputError(f"column '{entry.column}' (channel '{entry.channel}'): "
                             f"{text.iloc[bad[0]]!r} is not a number", file=path,
                             key=entry.channel, line=first_line + int(bad[0]))
        columns[entry] = _convert(entry, numbers.to_numpy(dtype=float), str(path), cmap)
    return Recording(_assemble(cmap, row, columns, str(path)), source=str(path),
                     first_line=first_line)


def _datetime_seconds(text: pd.Series, entry: Entry, path: Path, first_line: int
                      ) -> tuple[np.ndarray, str]:
    """Seconds from the first row of a column of dates and times, and that first instant."""
    stamps = pd.to_datetime(text, errors="coerce", format="mixed")
    bad = np.flatnonzero(stamps.isna().to_numpy() & text.notna().to_numpy())
    if bad.size:
        raise InputError(f"column '{entry.column}' (channel 'time'): {text.iloc[bad[0]]!r} is "
                         "not a date and time", file=path, key="time",
                         line=first_line + int(bad[0]), expected="ISO 8601, e.g. "
                         "2024-05-01T10:00:00.040")
    first = stamps.dropna().iloc[0] if stamps.notna().any() else None
    if first is None:
        raise InputError(f"column '{entry.column}' (channel 'time') holds no time", file=path,
                         key="time")
    seconds = (stamps - first).dt.total_seconds().to_numpy(dtype=float)
    return seconds, first.isoformat()


def _import_asammdf() -> Any:
    try:
        import asammdf
    except ImportError:
        raise InputError("reading MDF4 needs the optional package asammdf", expected=MDF_INSTALL
                         ) from None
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
    asammdf = _import_asammdf()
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
    return Recording(_assemble(the_map, "time", columns, str(path)), source=str(path))


_TIME_CHANNELS = ("position_x", "position_y", "latitude", "longitude", "vx", "vy", "ax", "ay",
                  "yaw", "yaw_rate", "steer", "steer_hand", "throttle", "brake",
                  "brake_pressure")
_WHEEL_CHANNELS = ("wheel_speed", "wheel_linear_speed", "Fx", "Fy", "Fz", "Mz", "slip_angle",
                   "slip_ratio", "camber", "tread_temperature", "inflation_pressure")


def load_recording(path: str | Path, column_map: Mapping | str | Path | None = None
                   ) -> Recording:
    """Read a recording, choosing the reader by the file suffix.

    Parameters
    ----------
    path
        ``.nc`` (netCDF in the schema), ``.csv``/``.tsv``/``.txt`` (needs ``column_map``) or
        ``.mf4``/``.mdf`` (ASAM MDF4; the map is optional).
    column_map
        Mapping or YAML file naming, per channel, the column and its unit.
    """
    path = Path(path)
    kind = SUFFIXES.get(path.suffix.lower())
    if kind is None:
        raise InputError(f"unknown recording format '{path.suffix}'", file=path,
                         expected="one of " + ", ".join(SUFFIXES))
    if kind == "netcdf":
        if column_map is not None:
            raise InputError("a column map applies to CSV and MDF4 files, not netCDF",
                             file=path, expected="variables named as the schema's channels")
        if not path.is_file():
            raise InputError("file not found", file=path)
        return load_netcdf(path)
    if kind == "csv":
        if column_map is None:
            raise InputError("a CSV recording needs a column map", file=path,
                             expected="column_map naming each channel's column and unit")
        return load_csv(path, column_map)
    return load_mdf(path, column_map)
