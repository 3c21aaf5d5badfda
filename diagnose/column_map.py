"""Column maps: which column (CSV) or signal (MDF4) holds each channel, and in which unit.

Wheel channels take one entry per wheel::

    time: {column: "t", unit: "s"}
    vx: {column: "v_x", unit: "km/h"}
    Fz:
      - {column: "Fz_FL", wheel: LF, unit: "kN"}
      - {column: "Fz_FR", wheel: RF, unit: "kN"}

plus the optional sections ``csv`` (header_line, skip_lines, delimiter, decimal), ``mdf``
(rate) and ``attributes`` (e.g. steering_ratio). The format is described in docs/recordings.md.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from diagnose.channels import COORDINATES, WHEELS, spec, wheel_suggestions
from toolbox.inputs import (
    InputError,
    as_float,
    check_keys,
    key_line,
    load_yaml,
    mapping_line,
    require_mapping,
)

SECTIONS = {"csv": ("header_line", "skip_lines", "delimiter", "decimal"), "mdf": ("rate",),
            "attributes": None}
ENTRY_KEYS = ("column", "unit", "wheel")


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
    for key, value in attributes.items():
        if isinstance(value, bool) or not isinstance(value, str | int | float):
            raise InputError(f"attribute '{key}' is a {type(value).__name__}", file=file,
                             key=f"attributes.{key}", line=key_line(raw["attributes"], key),
                             expected="a text or a number")
    if not entries:
        raise InputError("column map names no channel", file=file)
    return ColumnMap(tuple(entries), options, attributes, file)

def assemble(cmap: ColumnMap, row: str, columns: dict[Entry, np.ndarray],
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
            target = coords if channel in COORDINATES else data
            target[channel] = ((row,), columns[mine[0]], attrs)
    if wheels:
        coords["wheel"] = ("wheel", wheels)
    return xr.Dataset(data, coords, attrs={**cmap.attributes, "source_file": Path(source).name})

