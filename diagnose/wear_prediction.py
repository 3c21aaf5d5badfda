"""The model's wear per wheel over each cycle of a wear recording.

A cycle names its track (``cycle_track``, relative to the recording):

- a **track file** (``.yaml`` with ``sections``): the car of the scenario is driven over it by
  its driver (``parrt drive`` machinery), and the car's own (v, ax, ay) is the cycle's motion;
- a **route** (``.csv`` or ``.nc`` of time, v, ax, ay, as ``parrt route`` reads): a drive
  cycle as recorded, used as it is; a CSV speed trace of time and v alone is a straight road
  (:func:`logged_route`).

Prediction (``prediction``):

- ``map`` (default): the wear-rate map of the car and tyre over (ax, ay, v) (seed 002,
  section 5.2; :mod:`wearmaps.route`) integrated over the cycle's motion. The map is the one
  given (``--wear-map``: a ``wear_map.nc`` of ``parrt wear-map`` or ``results.nc`` files), or
  built once from the scenario's car and tyre over the wear-map manoeuvres
  (``scenarios/tracks/wear_manoeuvres.yaml``: one two-stage wear run, minutes) and cached by a
  hash of every file the scenario names; the cycles then cost a drive each.
- ``direct``: the two-stage wear run (the car, then the brush tyre per wheel) over each
  cycle's track: no map interpolation, minutes per kilometre; track files only.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from diagnose.recording import Recording
from toolbox.inputs import InputError

if TYPE_CHECKING:
    from scenarios.schema import DriveScenario
    from wearmaps.route import WearRateMap

Progress = Callable[[str, int, int], None]
#: The manoeuvres a map is built from when none is given.
MANOEUVRES = Path(__file__).resolve().parent.parent / "scenarios" / "tracks" / \
    "wear_manoeuvres.yaml"
#: Chunk of the brush tyres' outputs for the map and direct runs [s] (as wear_manoeuvres.yaml).
CHUNK = 0.002
#: Raised when what a cached map holds for the same inputs changes.
MAP_REVISION = 1
#: A cycle driven more than this share outside the map's hull is warned about.
OUTSIDE_WARNING = 0.2
PREDICTIONS = ("map", "direct")


@dataclass
class Cycles:
    """The cycles of a wear recording, as measured."""

    labels: tuple[str, ...]
    tracks: tuple[Path, ...]
    distance: np.ndarray
    wheels: tuple[str, ...]
    rate: np.ndarray
    mass: np.ndarray
    surfaces: tuple[str, ...] | None


def read_cycles(rec: Recording) -> Cycles:
    """Cycles, their tracks (resolved and checked) and the measured wear of a recording.

    Raises
    ------
    InputError
        Naming the recording, the key (``cycle_track``, ``mass_loss_rate``) and the CSV line of
        the cycle: no wear per cycle, a track left empty or not found.
    """
    ds = rec.dataset
    if not (rec.has("mass_loss_rate") and "cycle" in ds.dims):
        raise InputError("no wear per cycle and wheel to diagnose", file=rec.source,
                         key="mass_loss_rate",
                         expected="mass_loss or mass_loss_rate per cycle and wheel, with "
                         "cycle_track and cycle_distance (tread_depth alone is not diagnosed "
                         "yet)")
    n = ds.sizes["cycle"]
    labels = tuple(str(x) for x in ds["cycle"].values) if "cycle" in ds.variables \
        else tuple(f"cycle {i + 1}" for i in range(n))
    base = Path(rec.source).parent
    tracks = []
    for i, name in enumerate(str(x).strip() for x in ds["cycle_track"].values):
        line = None if rec.first_line is None else rec.first_line + i
        if not name or name.lower() == "nan":
            raise InputError(f"cycle '{labels[i]}' names no track", file=rec.source,
                             key="cycle_track", line=line,
                             expected="a track file (.yaml) or a route (.csv, .nc), relative "
                             "to the recording")
        path = Path(name) if Path(name).is_absolute() else Path(os.path.normpath(base / name))
        if not path.is_file():
            raise InputError(f"cycle '{labels[i]}': track file not found: {path}",
                             file=rec.source, key="cycle_track", line=line,
                             expected="an existing track file (.yaml) or route (.csv, .nc), "
                             "relative to the recording")
        if path.suffix.lower() not in (".yaml", ".yml", ".csv", ".nc", ".nc4", ".cdf"):
            raise InputError(f"cycle '{labels[i]}': track {path} is neither a track file nor "
                             "a route", file=rec.source, key="cycle_track", line=line,
                             expected="a track file (.yaml) or a route (.csv, .nc)")
        tracks.append(path)
    wheels = rec.wheels_of("mass_loss_rate")
    rate = np.stack([rec.channel("mass_loss_rate", wheel=w) for w in wheels], axis=1)
    distance = np.asarray(rec.channel("cycle_distance"), dtype=float)
    surfaces = None
    if "cycle_surface" in ds.variables:
        surfaces = tuple(str(x).strip() for x in ds["cycle_surface"].values)
        if any(not s or s.lower() == "nan" for s in surfaces):
            surfaces = None  # labelled on some cycles only: not told
    return Cycles(labels, tuple(tracks), distance, tuple(wheels), rate,
                  rate * distance[:, None], surfaces)


# --- the motion of a cycle -------------------------------------------------------------------
def _is_track(path: Path) -> bool:
    from toolbox.inputs import load_yaml

    if path.suffix.lower() not in (".yaml", ".yml"):
        return False
    data = load_yaml(path)
    if isinstance(data, dict) and "sections" in data:
        return True
    raise InputError("not a track file (no 'sections')", file=path, key="sections",
                     expected="a track file (docs/tracks.md) or a route .csv/.nc")


def cycle_motion(path: Path, drive: DriveScenario, scenario: Path | None = None
                 ) -> dict[str, np.ndarray]:
    """(time, v, ax, ay) of a cycle [s, m s-1, m s-2, m s-2]: the car driven over a track
    file, or a route as given.

    A drive is cached (``scenario`` given) by a hash of the scenario, every file it names and
    the track, so a second diagnosis of the same cycles does not drive them again.
    """
    if not _is_track(path):
        return logged_route(path)
    import dataclasses

    from parrt.testrig import cache_directory
    from scenarios.drive_command import run_drive
    from tracks import load_track

    cached = None if scenario is None else \
        cache_directory() / f"cycle_motion_{_digest(Path(scenario), [path])}.npz"
    if cached is not None and cached.is_file():
        try:
            with np.load(cached) as stored:
                return {key: stored[key] for key in ("time", "v", "ax", "ay")}
        except (OSError, ValueError, KeyError):
            pass  # unreadable: driven again
    run, _, _ = run_drive(dataclasses.replace(drive, track=load_track(path)))
    motion = {"time": run["time"].values, "v": run["speed"].values, "ax": run["ax"].values,
              "ay": run["ay"].values}
    if cached is not None:
        from toolbox.files import atomic_output

        cached.parent.mkdir(parents=True, exist_ok=True)
        with atomic_output(cached) as temporary, open(temporary, "wb") as handle:
            np.savez(handle, **motion)
    return motion


def logged_route(path: Path) -> dict[str, np.ndarray]:
    """A route as logged (``parrt route``'s CSV or netCDF of time, v, ax, ay). A CSV speed
    trace without ``ax`` and ``ay`` (a dynamometer cycle such as WLTC: ``time [s], v
    [km/h]``) is read too: ax is the speed's rate of change (central differences after a
    1 s running mean), ay is 0 (a straight road)."""
    import tempfile

    from scenarios.route_command import read_route

    try:
        return read_route(path)
    except InputError as error:
        if not (path.suffix.lower() == ".csv" and error.key in ("ax", "ay")
                and str(error).find("no column") >= 0):
            raise
    lines = [line.rstrip("\r\n") for line in path.read_text(encoding="utf-8").splitlines()
             if line.strip() and not line.lstrip().startswith("#")]
    if any(name in lines[0] for name in ("ax", "ay")):
        raise InputError("a speed trace has both ax and ay, or neither", file=path,
                         key="ax", expected="time, v, ax, ay; or time and v alone")
    lines = [lines[0] + ",ax [m/s2],ay [m/s2]"] + [line + ",0,0" for line in lines[1:]]
    with tempfile.TemporaryDirectory() as folder:
        copy = Path(folder) / path.name
        copy.write_text("\n".join(lines) + "\n", encoding="utf-8")
        try:
            route = read_route(copy)
        except InputError as error:
            raise InputError(str(error).replace(str(copy), str(path)), file=None) from None
    t, v = route["time"], route["v"]
    half = int(round(0.5 / max(float(np.median(np.diff(t))), 1e-3)))
    kernel = np.ones(2 * half + 1) / (2 * half + 1)
    smooth = np.convolve(np.pad(v, half, mode="edge"), kernel, mode="valid")
    return {"time": t, "v": v, "ax": np.gradient(smooth, t), "ay": np.zeros_like(v)}


def severity_and_speed(motion: dict[str, np.ndarray]) -> tuple[float, float]:
    """Distance-weighted mean of ``hypot(ax, ay)`` [m s-2] and mean speed [m s-1]."""
    t, v = np.asarray(motion["time"]), np.maximum(np.asarray(motion["v"]), 0.0)
    a = np.hypot(motion["ax"], motion["ay"])
    ds = np.gradient(t) * v
    total = float(ds.sum())
    if not total > 0:
        return float("nan"), float("nan")
    return float(np.sum(a * ds) / total), total / float(t[-1] - t[0])


# --- wear-rate maps --------------------------------------------------------------------------
def _digest(scenario: Path, extra: list[Path]) -> str:
    """Hash of the scenario and of every file it names (and of ``extra`` files)."""
    from scenarios.drive_command import read_drive_scenario

    data = read_drive_scenario(scenario, track=False).data
    files = [scenario] + [Path(os.path.normpath(scenario.parent / str(data[key])))
                          for key in ("vehicle", "tyre", "tyre_table", "track") if key in data]
    digest = hashlib.sha256(f"wear map r{MAP_REVISION} chunk {CHUNK}".encode())
    for file in files + extra:
        digest.update(Path(file).read_bytes())
    return digest.hexdigest()[:16]


def two_stage_lap(drive: DriveScenario, track_file: Path, workers: int,
                  progress: Progress | None) -> Any:
    """The two-stage wear run (car, then the transient brush tyre per wheel, on its own
    grid) over a track file."""
    import dataclasses

    from scenarios.run_modes import COUPLING, WheelPool
    from scenarios.schema import BrushRun, GridOverride
    from tracks import load_track
    from wearmaps.datasets import WHEELS

    if drive.tyre_file is None:
        raise InputError("a wear run needs the tyre's parameter file, not only its table",
                         key="tyre", expected="tyre: TYRE.yaml in the scenario, or "
                         "--wear-map MAP.nc")
    brush = BrushRun(tyre_file=drive.tyre_file, wheels=tuple(WHEELS), chunk=CHUNK,
                     grid=GridOverride(), contact="transient")
    with WheelPool(workers, len(WHEELS)) as pool:
        return COUPLING.get("two_stage").run(
            brush, dataclasses.replace(drive, track=load_track(track_file)), None, pool,
            progress)


def map_from_lap(lap: Any, tyre_file: Path, source: str) -> WearRateMap:
    """A wear-rate map (:class:`wearmaps.route.WearRateMap`) from a two-stage lap."""
    from parrt.parameters import load_tyre
    from wearmaps.datasets import WHEELS
    from wearmaps.route import WearRateMap, bin_operating_points, operating_samples

    run = lap.vehicle_run
    coordinates, mass, distance = operating_samples(
        run["time"].values, run["speed"].values, run["ax"].values, run["ay"].values,
        lap.tyre_runs[0]["time"].values,
        np.stack([r["wear_rate"].values for r in lap.tyre_runs]))
    points, rates, bin_distance = bin_operating_points(coordinates, mass, distance)
    tyre = load_tyre(tyre_file).values
    return WearRateMap(points, rates, bin_distance, tuple(WHEELS),
                       tread_density=float(tyre["rho"]), radius=float(tyre["unloaded_radius"]),
                       tread_width=float(tyre["tread_width"]),
                       land_ratio=float(tyre["land_ratio"]), sources=(source,))


def scenario_map(scenario: Path, drive: DriveScenario, *, workers: int = 1,
                 progress: Progress | None = None) -> tuple[WearRateMap, Path, bool]:
    """The wear-rate map of the scenario's car and tyre over the wear-map manoeuvres, from the
    cache or built (one two-stage wear run) and cached; ``(map, path, from_cache)``."""
    import xarray as xr

    from parrt.testrig import cache_directory
    from toolbox.files import write_netcdf
    from wearmaps.datasets import wear_map_dataset
    from wearmaps.route import map_from_dataset

    if drive.tyre_file is None:
        raise InputError("building a wear map needs the tyre's parameter file, not only its "
                         "table", file=scenario, key="tyre_table",
                         expected="tyre: TYRE.yaml in the scenario, or --wear-map MAP.nc")
    path = cache_directory() / f"wear_map_{_digest(scenario, [MANOEUVRES])}.nc"
    if path.is_file():
        try:
            with xr.open_dataset(path) as handle:
                return map_from_dataset(handle.load()), path, True
        except (OSError, ValueError, KeyError):
            pass  # unreadable: rebuilt
    lap = two_stage_lap(drive, MANOEUVRES, workers, progress)
    wear_map = map_from_lap(lap, drive.tyre_file,
                            f"{scenario.name} over {MANOEUVRES.name}")
    path.parent.mkdir(parents=True, exist_ok=True)
    write_netcdf(wear_map_dataset(wear_map, {"scenario": str(scenario)}), path)
    return wear_map, path, False


def given_map(path: Path) -> WearRateMap:
    """A wear-rate map from ``--wear-map`` (``wear_map.nc``, or a ``results.nc``)."""
    from scenarios.route_command import load_map

    return load_map([Path(path)])


# --- prediction ------------------------------------------------------------------------------
@dataclass
class Prediction:
    """The model's wear per unit distance [kg m-1] per cycle and wheel, and each cycle's
    motion summary."""

    rate: np.ndarray
    severity: np.ndarray
    speed: np.ndarray
    outside: np.ndarray
    route_distance: np.ndarray
    method: str
    notes: list


def predict(cycles: Cycles, drive: DriveScenario, *, method: str = "map", wear_map=None,
            workers: int = 1, progress: Progress | None = None,
            source: str = "<recording>", scenario: Path | None = None) -> Prediction:
    """The model's wear rate per cycle and wheel (each distinct track driven once).

    Parameters
    ----------
    cycles
        The recording's cycles (:func:`read_cycles`).
    drive
        The drive scenario (``load_drive_scenario(..., track=False)``).
    method
        ``map`` (``wear_map`` needed) or ``direct``.
    wear_map
        A :class:`wearmaps.route.WearRateMap` for ``map``.
    scenario
        The scenario file, to cache the drives by (None: not cached).
    """
    from wearmaps.route import route_wear

    if method not in PREDICTIONS:
        raise InputError(f"unknown prediction {method!r}", key="--wear-prediction",
                         expected="one of " + ", ".join(PREDICTIONS))
    if method == "map":
        missing = [w for w in cycles.wheels if w not in wear_map.wheels]
        if missing:
            raise InputError("the wear map has no wheel " + ", ".join(missing),
                             key="--wear-map", expected="a map of the wheels "
                             + ", ".join(cycles.wheels))
    distinct = list(dict.fromkeys(cycles.tracks))
    per_track: dict[Path, tuple] = {}
    notes = []
    for done, track in enumerate(distinct):
        if progress:
            progress("cycles", done, len(distinct))
        if method == "direct":
            if not _is_track(track):
                raise InputError(f"a direct wear run needs a track file, not the route {track}",
                                 file=source, key="cycle_track",
                                 expected="track files (.yaml), or --wear-prediction map")
            lap = two_stage_lap(drive, track, workers, None)
            run = lap.vehicle_run
            motion = {"time": run["time"].values, "v": run["speed"].values,
                      "ax": run["ax"].values, "ay": run["ay"].values}
            length = float(run["distance"].values[-1] - run["distance"].values[0])
            mass = lap.wear_mass.sum(axis=(1, 2))
            from wearmaps.datasets import WHEELS

            rate = np.array([mass[list(WHEELS).index(w)] / length for w in cycles.wheels])
            outside = 0.0
        else:
            motion = cycle_motion(track, drive, scenario)
            wear = route_wear(wear_map, motion["time"], motion["v"], motion["ax"], motion["ay"])
            length = float(wear["distance"])
            if not length > 0:
                raise InputError(f"the car covers no distance on {track}", file=source,
                                 key="cycle_track", expected="a track or route that moves")
            rate = np.array([wear["mass"][wear_map.wheels.index(w)] / length
                             for w in cycles.wheels])
            outside = float(wear["extrapolated_share"])
            if outside > OUTSIDE_WARNING:
                notes.append(f"{track.name}: {outside:.0%} of it outside the wear map's "
                             "manoeuvres (extrapolated)")
        severity, speed = severity_and_speed(motion)
        per_track[track] = (rate, severity, speed, outside, length)
    if progress:
        progress("cycles", len(distinct), len(distinct))
    rows = [per_track[t] for t in cycles.tracks]
    return Prediction(np.stack([r[0] for r in rows]), np.array([r[1] for r in rows]),
                      np.array([r[2] for r in rows]), np.array([r[3] for r in rows]),
                      np.array([r[4] for r in rows]), method, notes)
