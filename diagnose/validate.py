"""Checks of a recording's Dataset against the schema of :mod:`diagnose.channels`.

:func:`normalise` returns the Dataset in SI with CF attributes and the notes of masked NaN
gaps; every problem is an :class:`toolbox.inputs.InputError` naming the file, the channel, and the
CSV column and line where there is one.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from diagnose.channels import (
    COORDINATES,
    MAX_NAN_FRACTION,
    REQUIRED_FOR_DIM,
    WHEELS,
    Channel,
    spec,
    wheel_suggestions,
)
from diagnose.units import to_si
from toolbox.inputs import InputError

CONVENTIONS = "CF-1.10"
#: Plausible steering ratios (hand-wheel over road-wheel angle) [-].
STEERING_RATIO_RANGE = (1.0, 50.0)


def normalise(ds: xr.Dataset, source: str, first_line: int | None
               ) -> tuple[xr.Dataset, list[str]]:
    """Check ``ds`` against the schema and return it in SI with CF attributes, and the notes."""
    if not ds.variables:
        raise InputError("recording holds no channel", file=source)
    coords, data = {}, {}
    for name in ds.variables:
        declared = spec(str(name), file=source, key=str(name))
        target = coords if declared.name in COORDINATES else data
        target[declared.name] = _check_dims_and_units(ds[name].variable, declared, source)
    ds = xr.Dataset(data, coords, attrs=dict(ds.attrs))
    for dim in ds.dims:
        for needed in REQUIRED_FOR_DIM.get(str(dim), ()):
            if needed not in ds.variables:
                users = [str(n) for n, v in ds.variables.items() if dim in v.dims]
                raise InputError(f"missing {needed}: channels on the '{dim}' dimension need it",
                                 file=source, key=needed,
                                 expected=f"a '{needed}' channel for " + ", ".join(users))
    rows = "time" if "time" in ds.dims else "cycle"
    if "time" in ds.variables:
        _check_time(ds["time"].values, source, first_line)
    if "wheel" in ds.variables:
        _check_wheels(ds, source)
    if "odometer" in ds.variables and np.any(np.diff(ds["odometer"].values) < 0):
        raise InputError("odometer decreases from one checkpoint to the next", file=source,
                         key="odometer", expected="checkpoints in driving order")
    _check_attributes(ds, source)
    notes: list[str] = []
    for name in ds.variables:
        declared = spec(str(name))
        if declared.quantity is None:
            continue
        values = np.asarray(ds[name].values, dtype=float)
        _check_range(ds, declared, values, source, first_line if rows in declared.dims else None)
        note = _check_nan(ds, declared, values, source)
        if note:
            notes.append(note)
    ds.attrs["Conventions"] = CONVENTIONS
    ds.attrs.setdefault("source_file", Path(source).name)
    return ds, notes


def _check_dims_and_units(variable: xr.Variable, declared: Channel, source: str
                          ) -> xr.Variable:
    if set(variable.dims) != set(declared.dims) or len(variable.dims) != len(declared.dims):
        dims = ", ".join(map(str, variable.dims))
        raise InputError(f"channel '{declared.name}' has dims ({dims})",
                         file=source, key=declared.name,
                         expected="dims (" + ", ".join(declared.dims) + ")")
    attrs = {"long_name": declared.long_name}
    if declared.standard_name:
        attrs["standard_name"] = declared.standard_name
    if declared.quantity is None:
        return xr.Variable(variable.dims, variable.values.astype(str), attrs)
    try:
        raw = np.asarray(variable.values, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"channel '{declared.name}' is not numeric", file=source,
                         key=declared.name, expected="numbers") from None
    si = to_si(raw, variable.attrs.get("units"), declared.quantity, file=source,
               channel=declared.name, key=declared.name)
    attrs["units"] = declared.unit
    if declared.name == "time" and " since " in str(variable.attrs.get("units")):
        # the reference of CF time ("seconds since 2024-05-01 10:00") survives as an attribute
        attrs["time_origin"] = str(variable.attrs["units"]).split(" since ", 1)[1].strip()
    kept = {k: v for k, v in variable.attrs.items()
            if k not in ("units", "long_name", "standard_name", "_FillValue")}
    return xr.Variable(variable.dims, si, {**kept, **attrs}).transpose(*declared.dims)


def _check_time(time: np.ndarray, source: str, first_line: int | None) -> None:
    def line(i: int) -> int | None:
        return None if first_line is None else first_line + i

    if time.size < 2:
        raise InputError(f"time has {time.size} sample(s)", file=source, key="time",
                         expected="at least 2 samples")
    bad = np.flatnonzero(~np.isfinite(time))
    if bad.size:
        raise InputError(f"time missing (NaN) at sample {bad[0]}", file=source, key="time",
                         line=line(int(bad[0])), expected="a time on every sample")
    step = np.diff(time)
    bad = np.flatnonzero(step <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        kind = "duplicated" if step[i - 1] == 0 else "not increasing"
        raise InputError(f"time {kind} at sample {i}: {time[i]:.9g} s after {time[i - 1]:.9g} s",
                         file=source, key="time", line=line(i),
                         expected="strictly increasing times")


def _check_wheels(ds: xr.Dataset, source: str) -> None:
    labels = [str(w) for w in ds["wheel"].values]
    for label in labels:
        if label not in WHEELS:
            raise InputError(f"unknown wheel '{label}'", file=source, key="wheel",
                             expected="one of " + ", ".join(WHEELS),
                             suggestions=wheel_suggestions(label))
    if len(set(labels)) != len(labels):
        raise InputError("a wheel is listed twice: " + ", ".join(labels), file=source,
                         key="wheel", expected="each wheel once")
    for name, variable in ds.data_vars.items():
        if "wheels_recorded" not in variable.attrs:
            continue
        recorded = str(variable.attrs["wheels_recorded"]).split()
        for label in recorded:
            if label not in labels:
                raise InputError(f"channel '{name}': wheels_recorded names wheel '{label}' "
                                 "that the recording lacks", file=source, key=str(name),
                                 expected="labels of the wheel coordinate")
        for position, label in enumerate(labels):
            if label not in recorded and np.isfinite(variable.isel(wheel=position)).any():
                raise InputError(f"channel '{name}' has values on wheel {label}, which "
                                 "wheels_recorded leaves out", file=source, key=str(name))


def _check_attributes(ds: xr.Dataset, source: str) -> None:
    if "steering_ratio" in ds.attrs:
        ratio = ds.attrs["steering_ratio"]
        low, high = STEERING_RATIO_RANGE
        if isinstance(ratio, bool | str) or not low <= float(ratio) <= high:
            raise InputError(f"steering_ratio {ratio!r} is not plausible", file=source,
                             key="steering_ratio",
                             expected=f"hand-wheel over road-wheel angle in [{low:g}, {high:g}]")


def _where(ds: xr.Dataset, dims: tuple[str, ...], index: tuple[int, ...]) -> str:
    """Where element ``index`` sits, in words: 'at time 1.2 s, wheel RR'."""
    parts = []
    for dim, i in zip(dims, index, strict=True):
        if dim == "time":
            parts.append(f"time {float(ds['time'].values[i]):.6g} s")
        elif dim in ds.variables:
            parts.append(f"{dim} {ds[dim].values[i]}")
        else:
            parts.append(f"{dim} {i}")
    return "at " + ", ".join(parts)


def _check_range(ds: xr.Dataset, declared: Channel, values: np.ndarray, source: str,
                 first_line: int | None) -> None:
    low, high = declared.valid_range
    with np.errstate(invalid="ignore"):
        outside = np.isfinite(values) & ((values < low) | (values > high))
    if not outside.any():
        return
    index = tuple(int(i) for i in np.argwhere(outside)[0])
    line = None if first_line is None else first_line + index[0]
    unit = declared.unit
    column = _column(ds, declared, index)
    raise InputError(f"channel '{declared.name}'{column} value {values[index]:.6g} {unit} "
                     f"{_where(ds, declared.dims, index)} is outside the plausible range "
                     f"[{low:g}, {high:g}] {unit} ({declared.range_reason}); is the unit right?",
                     file=source, key=declared.name, line=line)


def _column(ds: xr.Dataset, declared: Channel, index: tuple[int, ...]) -> str:
    """' (column X)' when the channel came from a table, else ''."""
    columns = str(ds[declared.name].attrs.get("source_columns", "")).split()
    if not columns:
        return ""
    position = index[declared.dims.index("wheel")] if "wheel" in declared.dims else 0
    return f" (column '{columns[position]}')" if position < len(columns) else ""


def _longest_run(mask: np.ndarray) -> int:
    if not mask.any():
        return 0
    edges = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    return int(np.max(np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1)))


def _check_nan(ds: xr.Dataset, declared: Channel, values: np.ndarray, source: str) -> str | None:
    """Error for a channel (or one wheel of it) mostly NaN; a note for short gaps."""
    nan = ~np.isfinite(values)
    if not nan.any():
        return None
    if declared.name in COORDINATES:
        first = int(np.flatnonzero(nan.ravel())[0])
        raise InputError(f"coordinate '{declared.name}' is NaN at index {first}", file=source,
                         key=declared.name, expected="a finite value everywhere")
    if "time" not in declared.dims:
        # wear measurements: a point not measured is NaN; nothing measured at all is an error
        if nan.all():
            raise InputError(f"channel '{declared.name}' holds no finite value", file=source,
                             key=declared.name, expected="measured values")
        return (f"{source}: channel '{declared.name}': {int(nan.sum())} of {nan.size} values "
                f"not measured (NaN), masked")
    columns = nan.reshape(nan.shape[0], -1)
    labels = [str(w) for w in ds["wheel"].values] if "wheel" in declared.dims else [""]
    recorded = str(ds[declared.name].attrs.get("wheels_recorded", " ".join(labels))).split()
    step = float(np.median(np.diff(ds["time"].values)))
    parts = []
    for position, (column, label) in enumerate(zip(columns.T, labels, strict=True)):
        if label and label not in recorded:
            continue  # a wheel this channel was not recorded on: NaN by design
        count, fraction = int(column.sum()), float(column.mean())
        who = f"channel '{declared.name}'" + (f" wheel {label}" if label else "")
        who += _column(ds, declared, (0, position) if label else (0,))
        if fraction > MAX_NAN_FRACTION:
            raise InputError(f"{who}: {count} of {column.size} samples ({100 * fraction:.1f} %) "
                             "are NaN", file=source, key=declared.name,
                             expected=f"at most {100 * MAX_NAN_FRACTION:g} % NaN")
        if count:
            run = _longest_run(column)
            parts.append(f"{who}: {count} of {column.size} samples ({100 * fraction:.2f} %) "
                         f"NaN, masked (longest gap {run} samples, {run * step:.3g} s)")
    return f"{source}: " + "; ".join(parts) if parts else None
