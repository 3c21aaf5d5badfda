"""Plots of a vehicle run (from its Dataset): the track by speed, speed against the targets,
and the per-section accelerations against the track's own (Table 2 for the ideal track)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from toolbox.files import atomic_output
from vehicle.metrics import KMH, section_metrics


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def track_by_speed(ds: xr.Dataset, path: str | Path) -> Path:
    """Top view of the driven path, coloured by speed, with the section labels."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 6.0))
    points = ax.scatter(ds["x"], ds["y"], c=ds["speed"] * KMH, s=2, cmap="viridis")
    fig.colorbar(points, ax=ax, label="speed [km/h]")
    for label in ds["track_section"].values:
        inside = np.flatnonzero(ds["section"].values == label)
        if inside.size:
            mid = inside[inside.size // 2]
            ax.annotate(str(label), (float(ds["x"][mid]), float(ds["y"][mid])), fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    import textwrap

    ax.set_title("\n".join(textwrap.wrap(ds.attrs.get("title", "vehicle run"), 60)), fontsize=9)
    return _save(fig, path)


def speed_profile(ds: xr.Dataset, path: str | Path) -> Path:
    """Speed, the driver's (drivable) target and the track's target against distance."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(9.0, 4.0))
    s = ds["distance"]
    ax.plot(s, ds["track_target_speed"] * KMH, "k--", lw=1, label="track target")
    ax.plot(s, ds["target_speed"] * KMH, color="tab:orange", lw=1, label="drivable target")
    ax.plot(s, ds["speed"] * KMH, color="tab:blue", lw=1.2, label="speed")
    for start in ds["section_start"].values[1:]:
        ax.axvline(float(start), color="0.85", lw=0.8, zorder=0)
    ax.set_xlabel("distance [m]")
    ax.set_ylabel("speed [km/h]")
    ax.legend(loc="lower center", fontsize=8)
    return _save(fig, path)


def section_accelerations(ds: xr.Dataset, path: str | Path) -> Path:
    """Mean longitudinal and peak lateral acceleration per section against the nominal."""
    plt = _pyplot()
    rows = section_metrics(ds)
    labels = [r["section"] for r in rows]
    x = np.arange(len(rows))
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9.0, 6.0), sharex=True)
    width = 0.38
    top.bar(x - width / 2, [r["nominal_ax"] for r in rows], width, color="0.6",
            label="track (Table 2)")
    top.bar(x + width / 2, [r["mean_dvdt"] for r in rows], width, color="tab:blue",
            label="car: mean dV/dt")
    top.set_ylabel("longitudinal [m/s^2]")
    top.axhline(0.0, color="k", lw=0.6)
    top.legend(fontsize=8)
    bottom.bar(x - width / 2, [r["nominal_ay_core_max"] for r in rows], width, color="0.6",
               label="track: max v^2 kappa (clear of transitions)")
    bottom.bar(x + width / 2, [r["peak_ay_core"] for r in rows], width, color="tab:red",
               label="car: peak |ay| (clear of transitions)")
    bottom.set_ylabel("lateral [m/s^2]")
    bottom.legend(fontsize=8)
    for r, xi in zip(rows, x, strict=True):
        if not r["followable"]:
            top.annotate("car-limited", (xi, 0.0), rotation=90, fontsize=7, ha="center",
                         va="bottom")
    bottom.set_xticks(x, labels)
    return _save(fig, path)


def draw_all(ds: xr.Dataset, folder: str | Path) -> list[Path]:
    """The three plots of a run into ``folder``."""
    folder = Path(folder)
    return [track_by_speed(ds, folder / "track_speed.png"),
            speed_profile(ds, folder / "speed_profile.png"),
            section_accelerations(ds, folder / "section_accelerations.png")]


def _save(fig, path: str | Path) -> Path:
    import matplotlib.pyplot as plt

    path = Path(path)
    try:
        with atomic_output(path) as temporary:
            fig.tight_layout()
            fig.savefig(temporary, dpi=120)
    finally:
        plt.close(fig)
    return path
