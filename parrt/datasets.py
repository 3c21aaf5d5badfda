"""Building the tyre's xarray Datasets in one place: names, units, long names, conventions."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from parrt import __version__
from parrt.parameters import TyreParameters
from toolbox.files import write_netcdf

AXIS_SYSTEM = ("ISO 8855 (x forward, y left, z up); forces of the road on the tyre at the "
               "contact centre")


def global_attributes(tyre: TyreParameters, **extra: Any) -> dict[str, Any]:
    """Attributes every parrt file carries: conventions, version, tyre hash and the tyre.

    Parameters
    ----------
    tyre
        The tyre the file describes.
    **extra
        Further attributes; dicts and lists are stored as JSON.
    """
    attrs = {
        "Conventions": "CF-1.10",
        "source": f"parrt {__version__}",
        "axis_system": AXIS_SYSTEM,
        "tyre_name": tyre.name,
        "tyre_hash": tyre.digest(),
        "tyre_parameters": json.dumps(tyre.to_dict(), sort_keys=True),
    }
    attrs.update({k: (json.dumps(v) if isinstance(v, dict | list) else v)
                  for k, v in extra.items()})
    return attrs


def tyre_table_dataset(tyre: TyreParameters, slip_ratio: np.ndarray, slip_angle: np.ndarray,
                       fz: np.ndarray, camber: np.ndarray, fx: np.ndarray, fy: np.ndarray,
                       mz: np.ndarray, lateral_relaxation: np.ndarray,
                       longitudinal_relaxation: np.ndarray, speed: float,
                       **extra: Any) -> xr.Dataset:
    """The steady-state characterisation of a tyre as a Dataset (the ``TyreTable``).

    Parameters
    ----------
    tyre
        The tyre characterised.
    slip_ratio, slip_angle, fz, camber
        Grid coordinates [-, rad, N, rad].
    fx, fy, mz
        Steady forces and aligning moment, shape ``(slip_ratio, slip_angle, fz, camber)``
        [N, N, N m].
    lateral_relaxation, longitudinal_relaxation
        Relaxation lengths over ``fz`` [m].
    speed
        Rig speed of the characterisation [m/s].
    **extra
        Further global attributes (:func:`global_attributes`).
    """
    dims = ("slip_ratio", "slip_angle", "fz", "camber")
    data = xr.Dataset(
        {
            "Fx": (dims, fx, {"units": "N", "long_name": "longitudinal force (ISO W axes)"}),
            "Fy": (dims, fy, {"units": "N", "long_name": "lateral force (ISO W axes)"}),
            "Mz": (dims, mz, {"units": "N m", "long_name": "aligning moment"}),
            "relaxation_length_lateral": (
                ("fz",), lateral_relaxation,
                {"units": "m", "long_name": "lateral relaxation length (63 % of a 1 deg step)"}),
            "relaxation_length_longitudinal": (
                ("fz",), longitudinal_relaxation,
                {"units": "m",
                 "long_name": "longitudinal relaxation length (63 % of a 1 % slip step)"}),
        },
        coords={
            "slip_ratio": ("slip_ratio", slip_ratio,
                           {"units": "1", "long_name": "longitudinal slip ratio (driving > 0)"}),
            "slip_angle": ("slip_angle", slip_angle, {"units": "rad", "long_name": "slip angle"}),
            "fz": ("fz", fz, {"units": "N", "long_name": "vertical load"}),
            "camber": ("camber", camber, {"units": "rad", "long_name": "inclination angle"}),
        },
        attrs=global_attributes(tyre, rig_speed=float(speed), rig_speed_units="m s-1", **extra),
    )
    return data


def content_hash(data: xr.Dataset) -> str:
    """Checksum of a Dataset's numbers, to detect a corrupted file.

    Parameters
    ----------
    data
        The Dataset.
    """
    digest = hashlib.sha256()
    for name in sorted(data.variables):
        digest.update(name.encode())
        digest.update(np.ascontiguousarray(data[name].values).tobytes())
    return digest.hexdigest()[:32]


def write_atomic(data: xr.Dataset, path: str | Path) -> Path:
    """Write a Dataset to netCDF through a temporary file and a rename: never half-written.

    Parameters
    ----------
    data
        The Dataset; written with its :func:`content_hash`.
    path
        Target file.
    """
    path = Path(path)
    data = data.copy()
    data.attrs["content_hash"] = content_hash(data)
    return write_netcdf(data, path)


def read_verified(path: str | Path) -> xr.Dataset | None:
    """Load a Dataset written by :func:`write_atomic`; None if missing, unreadable or corrupt.

    Parameters
    ----------
    path
        The file.
    """
    path = Path(path)
    if not path.is_file():
        return None
    try:
        with xr.open_dataset(path) as handle:
            data = handle.load()
    except Exception:  # a damaged file can fail inside the HDF5 layer in many ways
        return None
    expected = data.attrs.get("content_hash")
    stored = data.copy()
    stored.attrs.pop("content_hash", None)
    if expected is None or content_hash(stored) != expected:
        return None
    return data
