"""A recording: a validated xarray Dataset of the channels of :mod:`diagnose.channels`, in SI.

Every problem is an :class:`parrt.inputs.InputError` naming the file and the channel (and the
line for CSV); short NaN gaps are kept as NaN (masked) with a :class:`RecordingWarning` saying
how many samples, what fraction and the longest gap.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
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
)
from diagnose.units import to_si
from parrt.files import atomic_output
from parrt.inputs import InputError, closest

CONVENTIONS = "CF-1.10"
#: Plausible steering ratios (hand-wheel over road-wheel angle) [-].
STEERING_RATIO_RANGE = (1.0, 50.0)


class RecordingWarning(UserWarning):
    """A recording was used with samples masked (NaN gaps)."""


@dataclass(frozen=True, eq=False)
class Recording:
    """A validated recording, SI throughout.

    Parameters
    ----------
    dataset
        Channels named as in :data:`diagnose.channels.CHANNELS`, each with a ``units``
        attribute; converted to SI and given CF attributes on construction.
    source
        File the data came from, named in every error.
    first_line
        Line of the source file holding the first row (CSV), so errors name the line of a
        sample; rows run along ``time``, or along ``cycle`` when there is no time.

    Attributes
    ----------
    notes : tuple of str
        The warnings issued while validating (NaN gaps masked).
    """

    dataset: xr.Dataset
    source: str = "<memory>"
    first_line: int | None = None
    notes: tuple[str, ...] = field(default=(), init=False)

    def __post_init__(self) -> None:
        dataset, notes = _normalise(self.dataset, self.source, self.first_line)
        object.__setattr__(self, "dataset", dataset)
        object.__setattr__(self, "notes", tuple(notes))
        for note in notes:
            warnings.warn(note, RecordingWarning, stacklevel=3)

    # --- accessors --------------------------------------------------------------------------
    @property
    def channels(self) -> tuple[str, ...]:
        """Names of the channels held (data variables and coordinates)."""
        return tuple(self.dataset.variables)

    def has(self, name: str) -> bool:
        """True when channel ``name`` is recorded or derivable (steer from steer_hand, ...)."""
        spec(name)  # an unknown name is an error, not False
        if name in self.dataset.variables:
            return True
        ds = self.dataset
        derivable = {
            "steer": "steer_hand" in ds and "steering_ratio" in ds.attrs,
            "mass_loss": "mass_loss_rate" in ds and "cycle_distance" in ds,
            "mass_loss_rate": "mass_loss" in ds and "cycle_distance" in ds,
        }
        return derivable.get(name, False)

    def channel(self, name: str, wheel: str | None = None) -> np.ndarray:
        """Values of channel ``name`` in SI (read-only), dims as declared; NaN where masked.

        Parameters
        ----------
        name
            Channel name.
        wheel
            One wheel label to select from a channel on the ``wheel`` dimension.
        """
        declared = spec(name, file=self.source, key=name)
        if not self.has(name):
            raise InputError(f"recording has no channel '{name}'", file=self.source, key=name,
                             expected="one of " + ", ".join(self.channels))
        ds = self.dataset
        if name in ds.variables:
            values = ds[name]
        elif name == "steer":
            values = ds["steer_hand"] / float(ds.attrs["steering_ratio"])
        elif name == "mass_loss":
            values = ds["mass_loss_rate"] * ds["cycle_distance"]
        else:
            values = ds["mass_loss"] / ds["cycle_distance"]
        values = values.transpose(*declared.dims)
        if wheel is not None:
            if wheel not in self.wheels:
                raise InputError(f"no wheel '{wheel}' for channel '{name}'", file=self.source,
                                 key=name, expected="one of " + ", ".join(self.wheels),
                                 suggestions=closest(wheel, self.wheels))
            values = values.sel(wheel=wheel)
        array = np.array(values.values)
        array.flags.writeable = False
        return array

    @property
    def wheels(self) -> tuple[str, ...]:
        """Wheel labels present, in file order (empty without wheel channels)."""
        if "wheel" not in self.dataset.variables:
            return ()
        return tuple(str(w) for w in self.dataset["wheel"].values)

    def wheels_of(self, name: str) -> tuple[str, ...]:
        """Wheels a wheel channel was recorded on (attribute ``wheels_recorded``, else all)."""
        if name not in self.dataset.data_vars or "wheel" not in self.dataset[name].dims:
            return ()
        recorded = self.dataset[name].attrs.get("wheels_recorded")
        return tuple(str(recorded).split()) if recorded is not None else self.wheels

    @property
    def duration(self) -> float | None:
        """Recorded time span [s], or None for a recording without time (wear only)."""
        if "time" not in self.dataset.variables:
            return None
        time = self.dataset["time"].values
        return float(time[-1] - time[0])

    @property
    def distance(self) -> float | None:
        """Distance driven [m]: from the speed, else the position, else the cycles, else the
        odometer span; None when nothing tells it.

        The speed path integrates ``sqrt(vx^2 + vy^2)`` (``|vx|`` without vy) over time by the
        trapezoid rule on the finite samples (masked gaps are bridged linearly); it is
        preferred to the position, whose noise lengthens the path.
        """
        ds = self.dataset
        if "vx" in ds and "time" in ds:
            speed = np.abs(ds["vx"].values)
            if "vy" in ds:
                speed = np.hypot(speed, ds["vy"].values)
            ok = np.isfinite(speed)
            return float(np.trapezoid(speed[ok], ds["time"].values[ok]))
        if "position_x" in ds and "position_y" in ds:
            x, y = ds["position_x"].values, ds["position_y"].values
            ok = np.isfinite(x) & np.isfinite(y)
            return float(np.sum(np.hypot(np.diff(x[ok]), np.diff(y[ok]))))
        if "cycle_distance" in ds:
            return float(ds["cycle_distance"].sum())
        if "odometer" in ds:
            odometer = ds["odometer"].values
            return float(odometer[-1] - odometer[0])
        return None

    def to_netcdf(self, path: str | Path) -> Path:
        """Write the recording as CF-1.10 netCDF (atomically); returns the path."""
        path = Path(path)
        with atomic_output(path) as temporary:
            self.dataset.to_netcdf(temporary)
        return path


def _normalise(ds: xr.Dataset, source: str, first_line: int | None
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
                             suggestions=closest(label, WHEELS))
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


def load_netcdf(path: str | Path) -> Recording:
    """Read a recording written in the schema (any subset of channels)."""
    path = Path(path)
    try:
        with xr.open_dataset(path, decode_times=False) as handle:
            dataset = handle.load()
    except (OSError, ValueError) as exc:
        raise InputError(f"not a readable netCDF file ({exc})", file=path) from None
    return Recording(dataset, source=str(path))
