"""Per-section figures of a run, against the track's own target (Table 2 for the ideal track).

Plain functions of the run's Dataset (:mod:`vehicle.datasets`), so they work on a file too.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

KMH = 3.6


def section_metrics(ds: xr.Dataset) -> list[dict]:
    """One dict per track section.

    Keys: ``section``; ``followable`` (the driver's target is the track's own throughout);
    ``speed_rms_error_kmh`` (speed against the target the driver follows);
    ``mean_dvdt`` (mean rate of change of speed [m/s2], the longitudinal acceleration of a
    speed profile); ``mean_ax`` (mean body-frame longitudinal acceleration, which also holds
    ``-vy * yaw_rate``); ``nominal_ax``; ``peak_ay`` and ``nominal_ay_max`` [m/s2];
    ``peak_ay_core`` the peak clear of the curvature transitions at the section's ends, which
    is what Table 2's maxima describe, and ``nominal_ay_core_max``; ``path_rms``,
    ``path_max`` [m]; ``time`` spent [s]; ``lateral_shift`` [m] (the car's
    lateral displacement across the section, in the frame of its start heading). The hold at
    rest after the stop at the end is left out.
    """
    time = ds["time"].values
    speed = ds["speed"].values
    dvdt = np.gradient(speed, time)
    stop = float(ds.attrs.get("lap_time_s", -1.0))
    driving = time <= stop if stop > 0.0 else np.ones(time.size, dtype=bool)
    rows = []
    labels = [str(v) for v in ds["track_section"].values]
    for k, label in enumerate(labels):
        inside = (ds["section"].values == label) & driving
        if not inside.any():
            continue
        follow = ds["target_speed"].values[inside]
        own = ds["track_target_speed"].values[inside]
        offset = ds["path_offset"].values[inside]
        idx = np.flatnonzero(inside)
        x, y = ds["x"].values[idx], ds["y"].values[idx]
        heading = float(ds["section_start_heading"].values[k])
        lateral = -np.sin(heading) * (x - x[0]) + np.cos(heading) * (y - y[0])
        rows.append({
            "section": label,
            "followable": bool(np.max(np.abs(follow - own)) * KMH < 0.5),
            "speed_rms_error_kmh": float(np.sqrt(np.mean((speed[inside] - follow) ** 2)) * KMH),
            "mean_dvdt": float(np.mean(dvdt[inside])),
            "mean_ax": float(np.mean(ds["ax"].values[inside])),
            "nominal_ax": float(ds["nominal_longitudinal_acceleration"].values[k]),
            "peak_ay": float(np.max(np.abs(ds["ay"].values[inside]))),
            "peak_ay_core": _core_peak(ds, inside, k),
            "nominal_ay_core_max": float(
                ds["nominal_lateral_acceleration_core_max"].values[k]),
            "nominal_ay_max": float(ds["nominal_lateral_acceleration_max"].values[k]),
            "path_rms": float(np.sqrt(np.mean(offset**2))),
            "path_max": float(np.max(np.abs(offset))),
            "time": float(time[idx[-1]] - time[idx[0]]),
            "lateral_shift": float(lateral[-1]),
        })
    return rows


def _core_peak(ds: xr.Dataset, inside: np.ndarray, k: int) -> float:
    s = ds["distance"].values
    core = inside & (s >= float(ds["section_core_start"].values[k])) & (
        s <= float(ds["section_core_end"].values[k]))
    return float(np.max(np.abs(ds["ay"].values[core]))) if core.any() else float("nan")
