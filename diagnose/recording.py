"""A recording: a validated xarray Dataset of the channels of :mod:`diagnose.channels`, in SI.

Every problem is an :class:`toolbox.inputs.InputError` naming the file and the channel (and the
line for CSV); short NaN gaps are kept as NaN (masked) with a :class:`RecordingWarning` saying
how many samples, what fraction and the longest gap.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr

from diagnose.channels import spec
from diagnose.validate import normalise
from toolbox.files import atomic_output
from toolbox.inputs import InputError, closest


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
        dataset, notes = normalise(self.dataset, self.source, self.first_line)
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
            recorded = self.wheels_of(name)
            if "wheel" not in declared.dims:
                raise InputError(f"channel '{name}' is not a wheel channel", file=self.source,
                                 key=name, expected="no wheel")
            if wheel not in recorded:
                raise InputError(f"no wheel '{wheel}' for channel '{name}'", file=self.source,
                                 key=name, expected="one of " + ", ".join(recorded),
                                 suggestions=closest(wheel, recorded))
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
        if "wheel" not in spec(name).dims or not self.has(name):
            return ()
        source = {"mass_loss": "mass_loss_rate", "mass_loss_rate": "mass_loss"}.get(name, name)
        source = name if name in self.dataset else source
        recorded = self.dataset[source].attrs.get("wheels_recorded")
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
        dataset = self.dataset.copy()
        for variable in dataset.variables.values():
            # the CSV columns named in errors mean nothing once the data is in netCDF
            variable.attrs.pop("source_columns", None)
        with atomic_output(path) as temporary:
            dataset.to_netcdf(temporary)
        return path


def read_netcdf(path: str | Path) -> xr.Dataset:
    """The whole of a netCDF file, times undecoded; an unreadable file is an InputError."""
    try:
        with xr.open_dataset(path, decode_times=False) as handle:
            return handle.load()
    except (OSError, ValueError) as exc:
        raise InputError(f"not a readable netCDF file ({exc})", file=path) from None


def load_netcdf(path: str | Path) -> Recording:
    """Read a recording written in the schema (any subset of channels)."""
    path = Path(path)
    return Recording(read_netcdf(path), source=str(path))


def noise_level(values: np.ndarray) -> float:
    """White-noise standard deviation of a smooth signal plus noise [its unit].

    The second difference of white noise of variance s^2 has variance 6 s^2, while a signal
    smooth on the sampling step contributes little; the median absolute deviation keeps
    manoeuvres out of the estimate.
    """
    ok = values[np.isfinite(values)]
    if ok.size < 10:
        return float("nan")
    d2 = np.diff(ok, 2)
    mad = np.median(np.abs(d2 - np.median(d2)))
    return float(mad / 0.6745 / np.sqrt(6.0))
