"""Reading recordings: :func:`load_recording` chooses netCDF, CSV or ASAM MDF4 by the suffix.

A CSV table is read through a column map (:mod:`diagnose.column_map`): its rows are time
samples, or drive cycles for wear tables; its cells are converted to SI at once, so an error
names the column and the line. MDF4 is in :mod:`diagnose.mdf`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from diagnose.channels import spec
from diagnose.column_map import ColumnMap, Entry, assemble, parse_column_map
from diagnose.mdf import load_mdf
from diagnose.recording import Recording, load_netcdf, read_netcdf
from diagnose.units import to_si
from toolbox.inputs import (
    InputError,
    closest,
)

SUFFIXES = {".nc": "netcdf", ".nc4": "netcdf", ".cdf": "netcdf", ".csv": "csv", ".txt": "csv",
            ".tsv": "csv", ".mf4": "mdf", ".mdf": "mdf"}
#: Units of a CSV time column holding dates and times (counted in seconds from the first row).
DATETIME_UNITS = ("datetime", "iso8601")


def _row_dim(cmap: ColumnMap) -> str:
    """``time`` or ``cycle``: what the rows of a CSV are; mixed maps are errors."""
    for entry in cmap.entries:
        if spec(entry.channel).dims[0] not in ("time", "cycle"):
            raise InputError(f"channel '{entry.channel}' (dims "
                             f"{' x '.join(spec(entry.channel).dims)}) cannot be read from a "
                             "table column", file=cmap.file, key=entry.channel, line=entry.line,
                             expected="time or cycle channels (tread_depth belongs in netCDF)")
    dims = {spec(e.channel).dims[0] for e in cmap.entries}
    if dims == {"time", "cycle"}:
        raise InputError("a column map mixes time channels and cycle channels", file=cmap.file,
                         expected="one table per kind of row (time samples or drive cycles)")
    row = dims.pop()
    if row == "time" and not any(e.channel == "time" for e in cmap.entries):
        raise InputError("missing time: the column map has no 'time' entry", file=cmap.file,
                         key="time", expected="time: {column: ..., unit: s}")
    return row

def _convert(entry: Entry, values: np.ndarray, cmap: ColumnMap) -> np.ndarray:
    declared = spec(entry.channel)
    if declared.quantity is None:
        return np.asarray(values, dtype=str)
    return to_si(values, entry.unit, declared.quantity, file=cmap.file, channel=entry.channel,
                 column=entry.column, key=f"{entry.channel}.unit", line=entry.line)


def _line_count(options: Mapping[str, Any], key: str, default: int, file: str) -> int:
    value = options.get(key, default)
    lowest = 1 if key == "header_line" else 0
    if isinstance(value, bool) or not isinstance(value, int) or value < lowest:
        raise InputError(f"got {value!r}", file=file, key=f"csv.{key}",
                         expected=f"a whole number >= {lowest}")
    return value


def _read_table(path: Path, delimiter: str, skipped: list[int]) -> pd.DataFrame:
    """All cells as text; UTF-8 (with or without a byte-order mark), else Latin-1."""
    for encoding in ("utf-8-sig", "latin-1"):
        try:
            return pd.read_csv(path, sep=delimiter, skiprows=skipped, header=0, dtype=str,
                               skip_blank_lines=False, skipinitialspace=True,
                               encoding=encoding)
        except UnicodeDecodeError:
            continue
        except (pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
            raise InputError(f"not a readable CSV table ({exc})", file=path) from None
    raise InputError("not a readable CSV table (neither UTF-8 nor Latin-1)", file=path)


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
    header_line = _line_count(options, "header_line", 1, cmap.file)
    skip = _line_count(options, "skip_lines", 0, cmap.file)
    decimal = str(options.get("decimal", "."))
    delimiter = options.get("delimiter", "\t" if path.suffix == ".tsv" else ",")
    skipped = list(range(header_line - 1)) + list(range(header_line, header_line + skip))
    table = _read_table(path, delimiter, skipped)
    table.columns = [str(c).strip() for c in table.columns]
    # blank lines closing the file are no samples (blank lines inside it stay, as missing rows)
    filled = np.flatnonzero(table.notna().any(axis=1).to_numpy())
    table = table.iloc[: filled[-1] + 1 if filled.size else 0]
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
            columns[entry] = _convert(entry, text.fillna("").to_numpy(), cmap)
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
        columns[entry] = _convert(entry, numbers.to_numpy(dtype=float), cmap)
    return Recording(assemble(cmap, row, columns, str(path)), source=str(path),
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

def load_netcdf_mapped(path: str | Path, column_map: Mapping | str | Path) -> Recording:
    """Read a netCDF file not in the schema: the map names a 1-D variable per channel (and
    its unit, else the variable's ``units``); rows are time samples or drive cycles."""
    path = Path(path)
    cmap = parse_column_map(column_map, default_file=str(path))
    if cmap.options:
        raise InputError(f"a '{next(iter(cmap.options))}' section does not apply to netCDF",
                         file=cmap.file, key=next(iter(cmap.options)))
    row = _row_dim(cmap)
    dataset = read_netcdf(path)
    columns: dict[Entry, np.ndarray] = {}
    for entry in cmap.entries:
        if entry.column not in dataset.variables:
            raise InputError(f"variable '{entry.column}' (channel '{entry.channel}') is not in "
                             "the file", file=path, key=entry.channel,
                             expected="one of " + ", ".join(map(str, dataset.variables)),
                             suggestions=closest(entry.column, map(str, dataset.variables)))
        variable = dataset[entry.column]
        rows = len(next(iter(columns.values()))) if columns else variable.size
        if variable.ndim != 1 or variable.size != rows:
            raise InputError(f"variable '{entry.column}' (channel '{entry.channel}') has shape "
                             f"{variable.shape}", file=path, key=entry.channel,
                             expected=f"one dimension of {rows} values, as the others")
        unit = entry.unit if entry.unit is not None else variable.attrs.get("units")
        entry = replace(entry, unit=unit)
        columns[entry] = _convert(entry, variable.values, cmap)
    cmap = replace(cmap, entries=tuple(columns))
    return Recording(assemble(cmap, row, columns, str(path)), source=str(path))


def load_recording(path: str | Path, column_map: Mapping | str | Path | None = None
                   ) -> Recording:
    """Read a recording, choosing the reader by the file suffix.

    Parameters
    ----------
    path
        ``.nc`` (netCDF in the schema, or any netCDF through a map), ``.csv``/``.tsv``/``.txt``
        (needs ``column_map``) or ``.mf4``/``.mdf`` (ASAM MDF4; the map is optional).
    column_map
        Mapping or YAML file naming, per channel, the column and its unit.
    """
    path = Path(path)
    kind = SUFFIXES.get(path.suffix.lower())
    if kind is None:
        raise InputError(f"unknown recording format '{path.suffix}'", file=path,
                         expected="one of " + ", ".join(SUFFIXES))
    if kind == "netcdf":
        if not path.is_file():
            raise InputError("file not found", file=path)
        return load_netcdf(path) if column_map is None else load_netcdf_mapped(path, column_map)
    if kind == "csv":
        if column_map is None:
            raise InputError("a CSV recording needs a column map", file=path,
                             expected="column_map naming each channel's column and unit")
        return load_csv(path, column_map)
    return load_mdf(path, column_map)
