"""Synthetic wear measurements for the wear-diagnosis tests: the analytic wear law of
:mod:`diagnose.wear_synthetic` over (ax, ay, v), a small wear-rate map sampled from it, named
drive cycles as route CSVs, and measured wear made from the law with concealed factors."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from diagnose.wear_synthetic import WHEELS, law
from diagnose.wear_synthetic import motion as cycle_motion
from diagnose.wear_synthetic import severity as cycle_severity
from diagnose.wear_synthetic import true_rate as cycle_rate


def wear_map():
    """A WearRateMap sampled from the law on a (ax, ay, v) grid covering the cycles."""
    from wearmaps.route import WearRateMap

    # scattered points, denser at small accelerations where the law curves most in log
    # space (a regular grid is cospherical everywhere, which Delaunay triangulations and
    # their point location handle slowly)
    u = np.random.default_rng(0).uniform(-1.0, 1.0, (700, 3))
    points = np.column_stack([2.6 * np.sign(u[:, 0]) * u[:, 0] ** 2,
                              4.2 * np.sign(u[:, 1]) * u[:, 1] ** 2, 22.0 + 20.0 * u[:, 2]])
    rates = np.column_stack([law(w, *points.T) for w in WHEELS])
    return WearRateMap(points, rates, np.ones(points.shape[0]), WHEELS, tread_density=1150.0,
                       radius=0.3, tread_width=0.2, land_ratio=0.7, sources=("test law",))


def write_map(path: Path) -> Path:
    from toolbox.files import write_netcdf
    from wearmaps.datasets import wear_map_dataset

    return write_netcdf(wear_map_dataset(wear_map()), path)


#: Cycles: (speed [m/s], ax amplitude, ay amplitude [m/s2], ay period [s]): calm to severe.
CYCLES = {"town": (12.0, 1.2, 1.5, 20.0), "rural": (22.0, 0.6, 1.8, 30.0),
          "motorway": (33.0, 0.3, 0.6, 60.0), "hills": (18.0, 0.9, 2.8, 15.0),
          "sport": (25.0, 1.5, 3.3, 12.0), "calm": (20.0, 0.2, 0.4, 40.0)}


def motion(name: str):
    """(time, v, ax, ay) of a named cycle."""
    return cycle_motion(*CYCLES[name])


def write_route(folder: Path, name: str) -> Path:
    t, v, ax, ay = motion(name)
    path = folder / f"{name}.csv"
    lines = ["time [s],v [m/s],ax [m/s2],ay [m/s2]"]
    lines += [f"{a:.3f},{b:.5f},{c:.5f},{d:.5f}" for a, b, c, d in zip(t, v, ax, ay, strict=True)]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def true_rate(name: str) -> np.ndarray:
    """The law integrated over a named cycle's distance [kg m-1], per wheel."""
    return cycle_rate(CYCLES[name])


def severity(name: str) -> float:
    """Distance-weighted mean of hypot(ax, ay) over a named cycle [m s-2]."""
    return cycle_severity(CYCLES[name])


def write_wear_csv(folder: Path, cycles: list[str], factor, *, rng, noise: float,
                   distance_km: float = 5000.0, surfaces: list[str] | None = None,
                   abrasion: float = 1.7) -> tuple[Path, Path]:
    """Measured wear of ``cycles`` (names of CYCLES, repeats allowed): the law's rate times
    ``abrasion`` times ``factor(cycle index, cycle name, wheel)`` times lognormal noise of
    ``noise``; the CSV in mg/km and its column map."""
    lines = ["cycle,track,km,LF,RF,LR,RR" + (",surface" if surfaces else "")]
    for i, name in enumerate(cycles):
        rate = true_rate(name) * abrasion * np.array([factor(i, name, w) for w in WHEELS])
        rate = rate * np.exp(rng.normal(0.0, noise, rate.size))
        cells = ",".join(f"{r * 1e9:.3f}" for r in rate)
        lines.append(f"c{i + 1}-{name},{name}.csv,{distance_km:g},{cells}"
                     + (f",{surfaces[i]}" if surfaces else ""))
    csv = folder / "wear.csv"
    csv.write_text("\n".join(lines) + "\n", encoding="utf-8")
    cmap = folder / "wear_map.yaml"
    cmap.write_text(
        'cycle: {column: "cycle"}\ncycle_track: {column: "track"}\n'
        'cycle_distance: {column: "km", unit: "km"}\n'
        + ('cycle_surface: {column: "surface"}\n' if surfaces else "")
        + "mass_loss_rate:\n" + "".join(
            f'  - {{column: "{w}", wheel: {w}, unit: "mg/km"}}\n' for w in WHEELS),
        encoding="utf-8")
    for name in dict.fromkeys(cycles):
        write_route(folder, name)
    return csv, cmap
