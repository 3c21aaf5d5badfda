"""The vehicle run as an xarray Dataset (``vehicle_run.nc``): built here and only here.

Dims ``time`` and ``wheel`` (LF, RF, LR, RR); ``units`` and ``long_name`` on every variable;
CF-1.10 global attributes with the axis system, the tool version, the scenario and its hash.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from toolbox.files import write_netcdf
from vehicle import kernels as vk
from vehicle.simulation import WHEELS, DriveRun

AXIS_SYSTEM = ("ISO 8855: x forward, y left, z up. Chassis x, y, yaw in the ground frame of the "
               "track; vx, vy, ax, ay in the vehicle (yaw-aligned) frame. Tyre forces and moment "
               "are those of the road on the tyre at the contact centre in the wheel (ISO-W) axes; "
               "positive slip angle gives negative Fy, positive slip ratio (driving) positive Fx.")

_CHASSIS = (
    # name, column, units, long_name
    ("x", vk.C_X, "m", "position of the centre of gravity, ground x"),
    ("y", vk.C_Y, "m", "position of the centre of gravity, ground y"),
    ("yaw", vk.C_YAW, "rad", "yaw angle (heading of the car, unwrapped)"),
    ("speed", vk.C_SPEED, "m s-1", "speed of the centre of gravity"),
    ("vx", vk.C_VX, "m s-1", "longitudinal velocity (vehicle frame)"),
    ("vy", vk.C_VY, "m s-1", "lateral velocity (vehicle frame)"),
    ("ax", vk.C_AX, "m s-2", "longitudinal acceleration (vehicle frame)"),
    ("ay", vk.C_AY, "m s-2", "lateral acceleration (vehicle frame)"),
    ("yaw_rate", vk.C_R, "rad s-1", "yaw rate"),
    ("steer", vk.C_STEER, "rad", "road-wheel steer angle of the front wheels (driver)"),
    ("roll", vk.C_ROLL, "rad", "roll angle of the sprung mass"),
    ("pitch", vk.C_PITCH, "rad", "pitch angle of the sprung mass (positive nose down)"),
    ("heave", vk.C_HEAVE, "m", "heave of the sprung mass from static"),
    ("distance", vk.C_S, "m", "arc length along the path of the projected centre of gravity"),
    ("path_offset", vk.C_EY, "m", "lateral offset of the centre of gravity from the path "
     "(positive left)"),
    ("heading_error", vk.C_EPSI, "rad", "yaw angle minus path heading"),
    ("target_speed", vk.C_VT, "m s-1", "speed target the driver follows (drivable)"),
    ("target_acceleration", vk.C_AT, "m s-2", "acceleration of the drivable speed target"),
    ("longitudinal_force_command", vk.C_FCMD, "N", "driver's longitudinal force demand after "
     "the actuator lag"),
)
_WHEEL = (
    ("Fx", vk.W_FX, "N", "longitudinal tyre force"),
    ("Fy", vk.W_FY, "N", "lateral tyre force"),
    ("Fz", vk.W_FZ, "N", "vertical tyre load"),
    ("Mz", vk.W_MZ, "N m", "aligning moment"),
    ("slip_angle", vk.W_ALPHA, "rad", "transient slip angle (from the lateral deflection state)"),
    ("slip_ratio", vk.W_KAPPA, "1", "transient slip ratio (from the longitudinal deflection "
     "state)"),
    ("camber", vk.W_GAMMA, "rad", "inclination angle to the road (ISO, rotation about x)"),
    ("steer_angle", vk.W_DELTA, "rad", "wheel steer angle, toe included"),
    ("hub_speed", vk.W_VXW, "m s-1", "longitudinal speed of the wheel over the road "
     "(wheel axes)"),
    ("drive_torque", vk.W_TDRIVE, "N m", "drive torque on the wheel"),
    ("brake_torque", vk.W_TBRAKE, "N m", "brake torque command on the wheel"),
)


#: CF standard names of the chassis channels that have one with the same meaning and sign.
#: Time is seconds from the start of the run, not from a calendar date, so it takes no
#: ``standard_name: time`` (CF ties that to ``seconds since <date>``); CF's platform yaw, roll
#: and pitch are in degrees with signs of their own, not ISO 8855's.
STANDARD_NAMES = {"speed": "platform_speed_wrt_ground"}


def to_dataset(run: DriveRun, *, scenario: str = "", scenario_hash: str = "",
               version: str = "") -> xr.Dataset:
    """Build the Dataset of a run."""
    rec = run.record
    time = rec[:, vk.C_T]
    data = {}
    for name, col, units, long_name in _CHASSIS:
        attrs = {"units": units, "long_name": long_name}
        if name in STANDARD_NAMES:
            attrs["standard_name"] = STANDARD_NAMES[name]
        data[name] = ("time", rec[:, col].copy(), attrs)
    index = rec[:, vk.C_SECTION].astype(np.int64)
    labels = np.array(run.path.labels, dtype=object)[index]
    data["section"] = ("time", labels.astype(str).astype(object),
                       {"long_name": "label of the track section at the centre of gravity",
                        "units": "1"})
    data["section_index"] = ("time", index, {"units": "1",
                                             "long_name": "index of the track section"})
    track_v = np.sqrt(np.interp(rec[:, vk.C_S], run.path.s, run.path.track_v2))
    data["track_target_speed"] = ("time", track_v, {"units": "m s-1", "long_name":
                                                    "the track's own speed target"})
    for name, ch, units, long_name in _WHEEL:
        data[name] = (("time", "wheel"), run.wheel(ch).copy(),
                      {"units": units, "long_name": long_name})
    data["wheel_speed"] = (("time", "wheel"), run.wheel_speed.copy(),
                           {"units": "rad s-1", "long_name": "wheel spin rate"})
    data.update(_sections(run))
    coords = {"time": ("time", time, {"units": "s", "long_name": "time", "axis": "T"}),
              "track_section": ("track_section", np.array(run.path.labels, dtype=object),
                                {"long_name": "label of the track section", "units": "1"}),
              "wheel": ("wheel", np.array(WHEELS, dtype=object),
                        {"long_name": "wheel: left front, right front, left rear, right rear",
                         "units": "1"})}
    attrs = {
        "Conventions": "CF-1.10",
        "title": f"vehicle run: {run.vehicle.name} on {run.path.name}",
        "source": f"parrt {version}".strip() + " vehicle (14-DOF car, "
                  + run.extra.get("tyres", "table tyres") + ", driver)",
        "coupling": run.extra.get("coupling", "table"),
        "axis_system": AXIS_SYSTEM,
        "vehicle": run.vehicle.name,
        "track": run.path.name,
        "tyre_table": run.tyre.source,
        "lap_time_s": run.lap_time,
        "nominal_lap_time_s": run.path.nominal_lap_time,
        "time_step_s": run.extra.get("time_step", run.settings["time_step"]),
        "transition_length_m": run.path.transition_length,
        "feasibility": "\n".join(f.message() for f in run.findings) or "all sections drivable",
        "scenario": scenario,
        "scenario_hash": scenario_hash,
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _sections(run: DriveRun) -> dict:
    """Per-section extents and the track's nominal accelerations (Table 2's columns)."""
    p = run.path
    rows = []
    cores = p.cores or p.bounds
    for (_, s0, s1), (_, c0, c1) in zip(p.bounds, cores, strict=True):
        inside = (p.s >= s0) & (p.s < s1)
        # a section taken up by transitions (a short stopping straight) keeps its middle 2 m
        middle = 0.5 * (s0 + s1)
        c0, c1 = (c0, c1) if c1 - c0 >= 2.0 else (middle - 1.0, middle + 1.0)
        core = (p.s >= c0) & (p.s <= c1)
        ay = np.abs(p.track_v2 * p.curvature)
        rows.append((s0, s1, float(np.mean(p.track_a[inside])), float(np.max(ay[inside])),
                     float(np.interp(s0, p.s, p.heading)), c0, c1, float(np.max(ay[core]))))
    cols = np.array(rows).T
    dim = ("track_section",)
    return {
        "section_core_start": (dim, cols[5], {"units": "m", "long_name": "start of the part of "
                                              "the section clear of its transitions"}),
        "section_core_end": (dim, cols[6], {"units": "m", "long_name": "end of the part of the "
                                            "section clear of its transitions"}),
        "section_start": (dim, cols[0], {"units": "m", "long_name": "arc length at the start "
                                                                    "of the section"}),
        "section_end": (dim, cols[1], {"units": "m", "long_name": "arc length at its end"}),
        "nominal_longitudinal_acceleration": (dim, cols[2], {
            "units": "m s-2", "long_name": "longitudinal acceleration of the track's target"}),
        "nominal_lateral_acceleration_max": (dim, cols[3], {
            "units": "m s-2", "long_name": "largest |v**2 curvature| of the track's target "
                                           "on its path"}),
        "nominal_lateral_acceleration_core_max": (dim, cols[7], {
            "units": "m s-2", "long_name": "largest |v**2 curvature| of the track's target "
                                           "clear of the transitions"}),
        "section_start_heading": (dim, cols[4], {"units": "rad", "long_name":
                                                 "path heading at the start of the section"}),
    }


def write_dataset(ds: xr.Dataset, path: str | Path) -> Path:
    """Write netCDF to a temporary name in the target folder, then rename (atomic)."""
    return write_netcdf(ds, path)
