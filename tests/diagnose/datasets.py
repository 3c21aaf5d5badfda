"""Schema datasets written by hand for the recording tests."""

from __future__ import annotations

import numpy as np
import xarray as xr


def vehicle_dataset(n: int = 250, step: float = 0.04) -> xr.Dataset:
    """A schema dataset in non-SI units: 90 km/h, 0.1 g, 4 kN on two wheels, 25 Hz."""
    time = np.arange(n) * step
    return xr.Dataset(
        {"vx": ("time", np.full(n, 90.0), {"units": "km/h"}),
         "ax": ("time", np.full(n, 0.1), {"units": "g"}),
         "Fz": (("time", "wheel"), np.full((n, 2), 4.0), {"units": "kN"})},
        coords={"time": ("time", time, {"units": "s"}), "wheel": ("wheel", ["LF", "RR"])})
