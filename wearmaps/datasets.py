"""The results Dataset of a wear run, built in one place."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

import numpy as np

from parrt import __version__

if TYPE_CHECKING:  # imported where used: `parrt check` reads this module without xarray
    import xarray as xr

WHEELS = ("LF", "RF", "LR", "RR")
# chassis channels of the vehicle run kept in results.nc (speed, accelerations, distance)
VEHICLE_CHANNELS = ("speed", "ax", "ay", "distance")


def results_dataset(wheels: list[str], theta: np.ndarray, y: np.ndarray, wear_mass: np.ndarray,
                    rubber_depth: np.ndarray, transverse: np.ndarray, sections: list[str],
                    section_mass: np.ndarray, rubber_depth_rate: np.ndarray,
                    band_depth_rate: np.ndarray, distance: float,
                    tyre_runs: xr.Dataset, hub: xr.Dataset, scenario_text: str,
                    scenario_hash: str, attrs: dict[str, Any]) -> xr.Dataset:
    """Wear maps, profiles, per-section masses and depth rates, with the hub histories.

    Two depths: ``rubber_depth`` and its profile and rate are the depth of the rubber on the
    ribs (what a tread-depth gauge reads); ``band_depth_rate`` is eq. 7 of seed 002, the worn
    volume spread over the whole tread band, land_ratio times the rubber's.
    """
    import xarray as xr

    data = xr.Dataset(
        {
            "wear_mass": (("wheel", "theta", "y"), wear_mass,
                          {"units": "kg", "long_name": "tread mass lost by each brush"}),
            "rubber_depth": (("wheel", "theta", "y"), rubber_depth,
                             {"units": "m", "long_name": "worn depth of the rubber of each "
                              "brush"}),
            "rubber_depth_profile": (("wheel", "y"), transverse,
                                     {"units": "m", "long_name": "worn depth of the rubber "
                                      "across the tread, mean around"}),
            "mass_loss": (("wheel", "section"), section_mass,
                          {"units": "kg", "long_name": "tread mass lost in each track section"}),
            "rubber_depth_rate": (("wheel",), rubber_depth_rate,
                                  {"units": "mm (1000 km)-1",
                                   "long_name": "mean worn depth of the rubber per distance "
                                   "(tread-depth gauge on the ribs)"}),
            "band_depth_rate": (("wheel",), band_depth_rate,
                                {"units": "mm (1000 km)-1",
                                 "long_name": "mean worn depth over the tread band, grooves "
                                 "included, per distance (eq. 7 of seed 002)"}),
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
            # the hub histories of the wheels run (a scenario may run only some of them)
            variable = hub[name].sel(wheel=list(wheels)).transpose("wheel", "time")
            data[f"hub_{name}"] = (("wheel", "time"), variable.values,
                                   {**variable.attrs,
                                    "long_name": "vehicle (table tyre): "
                                    + variable.attrs.get("long_name", name)})
    # the car's own motion: what a wear-rate map over (ax, ay, v) is indexed by
    for name in VEHICLE_CHANNELS:
        if name in hub:
            variable = hub[name]
            data[f"vehicle_{name}"] = ("time", variable.values,
                                       {**variable.attrs, "long_name": "vehicle: "
                                        + variable.attrs.get("long_name", name)})
    data = data.assign_coords(time=("time", hub["time"].values,
                                    {"units": "s", "long_name": "time from the start of the run",
                                     "axis": "T"}))
    return data


MILEAGE_VARIABLES = {
    "wear_mass": "mileage_wear_mass",
    "rubber_depth_profile": "mileage_rubber_depth_profile",
    "mass": "mileage_mass",
}


def with_mileage(results: xr.Dataset, mileage: xr.Dataset, baseline: xr.Dataset | None = None,
                 rms_fy_difference: np.ndarray | None = None) -> xr.Dataset:
    """The results of a wear run with those of its long mileage added.

    Parameters
    ----------
    results
        :func:`results_dataset` of the lap.
    mileage
        :func:`wearmaps.mileage.long_mileage` with the scenario's profile feedback, on the
        lap's grid and wheels.
    baseline
        The same without feedback (``profile_feedback`` none), or None.
    rms_fy_difference
        RMS of the brush tyre's Fy minus the car's over the lap simulated for each interval
        of ``mileage`` [N], ``(interval, wheel)``, or None.

    Returns
    -------
    xarray.Dataset
        ``results`` with ``mileage_wear_mass`` (wheel, theta, y) [kg] after the whole
        distance, ``mileage_rubber_depth_profile`` (mileage_distance, wheel, y) [m] and
        ``mileage_mass`` (mileage_distance, wheel) [kg] after each update interval,
        ``mileage_extrapolation_factor`` (mileage_distance) [1], the same three with
        ``_no_feedback`` appended for the baseline, ``mileage_rms_fy_difference``
        (mileage_distance, wheel) [N] when given, and the plan as attributes.
    """
    for source in (mileage, baseline):
        if source is not None and list(source["wheel"].values) != list(results["wheel"].values):
            raise ValueError(f"mileage of wheels {list(source['wheel'].values)}, results of "
                             f"{list(results['wheel'].values)}")
    data = results.copy()
    for source, tag in ((mileage, ""), (baseline, "_no_feedback")):
        if source is None:
            continue
        source = source.rename({"distance": "mileage_distance", "theta_index": "theta",
                                "y_index": "y"}).drop_vars(["theta", "y"])
        without = "" if tag == "" else " without profile feedback"
        for name, target in MILEAGE_VARIABLES.items():
            variable = source[name]
            data[target + tag] = (variable.dims, variable.values,
                                  {**variable.attrs, "long_name": variable.attrs["long_name"]
                                   + (" over the whole distance" if name == "wear_mass"
                                      else " after each update interval") + without})
    data = data.assign_coords(mileage_distance=(
        "mileage_distance", mileage["distance"].values,
        {"units": "m", "long_name": "distance driven at the end of each update interval"}))
    data["mileage_extrapolation_factor"] = (
        "mileage_distance", mileage["extrapolation_factor"].values,
        {"units": "1", "long_name": "laps represented by the lap simulated for each interval"})
    if rms_fy_difference is not None:
        data["mileage_rms_fy_difference"] = (
            ("mileage_distance", "wheel"), np.asarray(rms_fy_difference, dtype=float),
            {"units": "N", "long_name": "RMS of the brush tyre's Fy minus the car's over the "
             "lap simulated for each interval"})
    data.attrs.update({"mileage_profile_feedback": mileage.attrs["profile_feedback"],
                       "mileage_lap_length_m": float(mileage.attrs["lap_length_m"]),
                       "mileage_update_interval_m": float(mileage.attrs["update_interval_m"]),
                       "mileage_distance_m": float(mileage["distance"].values[-1])})
    return data


def wear_map_dataset(wear_map, attrs: dict[str, Any] | None = None) -> xr.Dataset:
    """A wear-rate map (:class:`wearmaps.route.WearRateMap`) as a Dataset (``wear_map.nc``)."""
    import xarray as xr

    units = {"ax": "m s-2", "ay": "m s-2", "v": "m s-1"}
    names = {"ax": "longitudinal acceleration", "ay": "lateral acceleration (+ left)",
             "v": "speed"}
    data = xr.Dataset(
        {
            **{f"point_{axis}": ("point", wear_map.points[:, k],
                                 {"units": units[axis], "long_name": names[axis]
                                  + " of the operating point"})
               for k, axis in enumerate(("ax", "ay", "v"))},
            "wear_per_length": (("point", "wheel"), wear_map.rates,
                                {"units": "kg m-1",
                                 "long_name": "mean tread mass lost per unit distance"}),
            "bin_distance": ("point", wear_map.distance,
                             {"units": "m", "long_name": "distance driven in the point's bin"}),
        },
        coords={"wheel": ("wheel", list(wear_map.wheels))},
        attrs={"Conventions": "CF-1.10", "source": f"parrt {__version__}",
               "axis_system": "ISO 8855 (x forward, y left, z up)",
               "tread_density_kg_m3": wear_map.tread_density,
               "unloaded_radius_m": wear_map.radius, "tread_width_m": wear_map.tread_width,
               "land_ratio": wear_map.land_ratio,
               **{f"scale_{axis}": float(s) for axis, s in zip(("ax", "ay", "v"),
                                                              wear_map.scales, strict=True)},
               "sources": "\n".join(wear_map.sources),
               **(attrs or {})},
    )
    return data


def route_dataset(wheels: tuple[str, ...], time: np.ndarray, rate: np.ndarray,
                  outside: np.ndarray, mass: np.ndarray, distance: float, laps: int,
                  rubber_depth_rate: np.ndarray, band_depth_rate: np.ndarray,
                  extrapolated_share: float,
                  attrs: dict[str, Any]) -> xr.Dataset:
    """Wear of a long route from a wear-rate map (``route_wear.nc``)."""
    import xarray as xr

    per_length = mass / distance if distance > 0 else np.zeros_like(mass)
    return xr.Dataset(
        {
            "mass": ("wheel", mass * laps,
                     {"units": "kg", "long_name": "tread mass lost over the route, all laps"}),
            "mass_per_distance": ("wheel", per_length,
                                  {"units": "kg m-1",
                                   "long_name": "tread mass lost per unit distance"}),
            "rubber_depth_rate": ("wheel", rubber_depth_rate,
                                  {"units": "mm (1000 km)-1",
                                   "long_name": "mean worn depth of the rubber per distance "
                                   "(tread-depth gauge on the ribs)"}),
            "band_depth_rate": ("wheel", band_depth_rate,
                                {"units": "mm (1000 km)-1",
                                 "long_name": "mean worn depth over the tread band, grooves "
                                 "included, per distance (eq. 7 of seed 002)"}),
            "wear_per_length": (("wheel", "time"), rate.T,
                                {"units": "kg m-1",
                                 "long_name": "map's wear per unit distance along one lap"}),
            "extrapolated": ("time", outside.astype(np.int8),
                             {"units": "1", "long_name": "1 where the map was extrapolated "
                              "(outside the hull of its operating points)"}),
        },
        coords={"wheel": ("wheel", list(wheels)),
                "time": ("time", time, {"units": "s", "long_name": "time along one lap"})},
        attrs={"Conventions": "CF-1.10", "source": f"parrt {__version__}",
               "axis_system": "ISO 8855 (x forward, y left, z up)",
               "lap_distance_m": float(distance), "laps": int(laps),
               "distance_m": float(distance * laps),
               "extrapolated_share": float(extrapolated_share),
               **{k: (json.dumps(v) if isinstance(v, dict | list) else v)
                  for k, v in attrs.items()}},
    )
