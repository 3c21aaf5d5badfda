"""The results Dataset of a wear run, built in one place."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import xarray as xr

from parrt import __version__

WHEELS = ("LF", "RF", "LR", "RR")


def results_dataset(wheels: list[str], theta: np.ndarray, y: np.ndarray, wear_mass: np.ndarray,
                    wear_depth: np.ndarray, transverse: np.ndarray, sections: list[str],
                    section_mass: np.ndarray, depth_rate: np.ndarray, distance: float,
                    tyre_runs: xr.Dataset, hub: xr.Dataset, scenario_text: str,
                    scenario_hash: str, attrs: dict[str, Any]) -> xr.Dataset:
    """Wear maps, profiles, per-section masses and depth rates, with the hub histories."""
    data = xr.Dataset(
        {
            "wear_mass": (("wheel", "theta", "y"), wear_mass,
                          {"units": "kg", "long_name": "tread mass lost by each brush"}),
            "wear_depth": (("wheel", "theta", "y"), wear_depth,
                           {"units": "m", "long_name": "worn depth of each brush"}),
            "transverse_profile": (("wheel", "y"), transverse,
                                   {"units": "m",
                                    "long_name": "worn depth across the tread, mean around"}),
            "mass_loss": (("wheel", "section"), section_mass,
                          {"units": "kg", "long_name": "tread mass lost in each track section"}),
            "depth_rate": (("wheel",), depth_rate,
                           {"units": "mm (1000 km)-1",
                            "long_name": "total wear depth rate, eq. 7 of seed 002"}),
        },
        coords={
            "wheel": ("wheel", list(wheels)),
            "theta": ("theta", theta, {"units": "rad", "long_name": "brush angle on the tyre"}),
            "y": ("y", y, {"units": "m", "long_name": "lateral position of the brush row"}),
            "section": ("section", list(sections)),
        },
        attrs={"Conventions": "CF-1.10", "source": f"parrt {__version__}",
               "axis_system": "ISO 8855 (x forward, y left, z up)",
               "distance_m": float(distance), "scenario": scenario_text,
               "scenario_hash": scenario_hash,
               **{k: (json.dumps(v) if isinstance(v, dict | list) else v)
                  for k, v in attrs.items()}},
    )
    for name in ("Fx", "Fy", "Mz", "friction_power", "wear_rate"):
        variable = tyre_runs[name]
        data[f"tyre_{name}"] = (("wheel", "tyre_time"), variable.values,
                                {**variable.attrs, "long_name": "brush tyre: "
                                 + variable.attrs.get("long_name", name)})
    data = data.assign_coords(tyre_time=("tyre_time", tyre_runs["time"].values,
                                         {"units": "s", "long_name": "time (tyre chunk centre)"}))
    for name in ("Fx", "Fy", "Fz", "Mz", "slip_angle", "slip_ratio", "camber", "wheel_speed",
                 "hub_speed", "drive_torque"):
        if name in hub:
            variable = hub[name].transpose("wheel", "time")
            data[f"hub_{name}"] = (("wheel", "time"), variable.values,
                                   {**variable.attrs,
                                    "long_name": "vehicle (table tyre): "
                                    + variable.attrs.get("long_name", name)})
    data = data.assign_coords(time=("time", hub["time"].values, {"units": "s"}))
    return data
