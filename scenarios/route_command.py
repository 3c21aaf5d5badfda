"""``parrt wear-map`` and ``parrt route``: wear of a long route from simulated manoeuvres.

``parrt wear-map RESULTS.nc... -o MAP.nc`` pools the chunks of one or more ``parrt run``
results into a wear-rate map over (ax, ay, v) (:mod:`wearmaps.route`).
``parrt route ROUTE -o DIR --map MAP.nc`` integrates the map over a route and writes
``DIR/route_wear.nc``; ``--map`` also takes ``results.nc`` files directly.

A route is one of

- a CSV file with a header ``time [s], v [m/s], ax [m/s2], ay [m/s2]`` (``speed`` for ``v``;
  speeds also in km/h; accelerations also as ``m/s^2`` or ``m s-2``), one row per sample;
- a netCDF file with ``time``, ``speed`` (or ``v``), ``ax`` and ``ay`` carrying ``units``
  (a ``vehicle_run.nc`` of ``parrt drive`` is one);
- a track file (``scenarios/tracks/*.yaml``): its nominal speed target and ``v**2 kappa``;
- a ``parrt drive`` scenario: the car is driven over its track and its own motion is used.

``--laps N`` repeats the route N times (the map has no memory: wear scales with the laps).
"""

from __future__ import annotations

import csv
import re
from pathlib import Path
from typing import Any

import numpy as np
import typer

from scenarios.cli import app
from scenarios.progress import WORKERS_HELP, default_workers
from toolbox.inputs import InputError, closest

CHANNELS = ("time", "v", "ax", "ay")
ALIASES = {"speed": "v"}
# accepted units, as factors to SI
UNITS = {
    "time": {"s": 1.0},
    "v": {"m/s": 1.0, "m s-1": 1.0, "km/h": 1.0 / 3.6, "km h-1": 1.0 / 3.6},
    "ax": {"m/s2": 1.0, "m/s^2": 1.0, "m s-2": 1.0},
    "ay": {"m/s2": 1.0, "m/s^2": 1.0, "m s-2": 1.0},
}
TRACK_SAMPLE = 0.5  # m: spacing of a track's nominal profile


def _factor(channel: str, unit: str | None, *, file: Path, key: str) -> float:
    accepted = UNITS[channel]
    if unit is None:
        raise InputError("no unit given", file=file, key=key,
                         expected=f"{channel} with a unit, one of " + ", ".join(accepted))
    unit = unit.strip()
    if unit not in accepted:
        raise InputError(f"unit {unit!r}", file=file, key=key,
                         expected=f"{channel} in " + ", ".join(accepted),
                         suggestions=closest(unit, accepted))
    return accepted[unit]


def _check_series(series: dict[str, np.ndarray], file: Path) -> dict[str, np.ndarray]:
    n = series["time"].size
    for name, values in series.items():
        if values.shape != (n,) or not np.all(np.isfinite(values)):
            raise InputError(f"{name} has non-finite or missing values", file=file, key=name,
                             expected="one finite number per sample")
    if n < 2 or np.any(np.diff(series["time"]) <= 0.0):
        raise InputError("time does not increase", file=file, key="time",
                         expected="at least two samples at increasing times")
    if np.any(series["v"] < 0.0):
        raise InputError(f"negative speed ({series['v'].min():g} m/s)", file=file, key="v",
                         expected="speed >= 0")
    return series


def read_csv_route(file: Path) -> dict[str, np.ndarray]:
    """A route from CSV: header ``name [unit]`` for time, v (or speed), ax, ay; SI out."""
    with open(file, newline="", encoding="utf-8") as handle:
        rows = list(csv.reader(row for row in handle if row.strip()
                               and not row.lstrip().startswith("#")))
    if not rows:
        raise InputError("empty file", file=file, key="(header)",
                         expected="a header: time [s], v [m/s], ax [m/s2], ay [m/s2]")
    columns: dict[str, tuple[int, float]] = {}
    for index, cell in enumerate(rows[0]):
        match = re.fullmatch(r"\s*([A-Za-z_]+)\s*(?:\[(.*)\])?\s*", cell)
        if not match:
            raise InputError(f"column header {cell!r}", file=file, key="(header)",
                             expected="name [unit], e.g. 'v [m/s]'")
        name = ALIASES.get(match.group(1), match.group(1))
        if name not in CHANNELS:
            raise InputError(f"unknown column {match.group(1)!r}", file=file, key=cell.strip(),
                             expected="columns " + ", ".join(CHANNELS) + " (speed for v)",
                             suggestions=closest(match.group(1), (*CHANNELS, *ALIASES)))
        if name in columns:
            raise InputError(f"column {name!r} given twice", file=file, key=cell.strip(),
                             expected="each of " + ", ".join(CHANNELS) + " once")
        columns[name] = (index, _factor(name, match.group(2), file=file, key=cell.strip()))
    for name in CHANNELS:
        if name not in columns:
            raise InputError(f"no column {name!r}", file=file, key=name,
                             expected="columns time [s], v [m/s], ax [m/s2], ay [m/s2]")
    series = {}
    for name, (index, factor) in columns.items():
        values = []
        for line, row in enumerate(rows[1:], start=2):
            try:
                values.append(float(row[index]))
            except (IndexError, ValueError):
                raise InputError(f"row {line}: {row!r}", file=file, key=name, line=line,
                                 expected="a number in every column") from None
        series[name] = np.asarray(values) * factor
    return _check_series(series, file)


def read_netcdf_route(file: Path) -> dict[str, np.ndarray]:
    """A route from netCDF: ``time``, ``speed`` (or ``v``), ``ax``, ``ay`` with ``units``."""
    import xarray as xr

    try:
        with xr.open_dataset(file, decode_times=False) as handle:
            data = handle.load()
    except (OSError, ValueError) as error:
        raise InputError(f"cannot read it as netCDF: {error}", file=file, key="(file)",
                         expected="a netCDF file") from None
    series = {}
    for name in CHANNELS:
        candidates = [name] + [alias for alias, target in ALIASES.items() if target == name]
        found = next((c for c in candidates if c in data.variables), None)
        if found is None:
            raise InputError(f"no variable {name!r}", file=file, key=name,
                             expected="variables time, speed (or v), ax, ay",
                             suggestions=closest(name, [str(v) for v in data.variables]))
        variable = data[found]
        if variable.ndim != 1:
            raise InputError(f"{found} has dims {variable.dims}", file=file, key=found,
                             expected="one value per time")
        factor = _factor(name, variable.attrs.get("units"), file=file, key=f"{found}.units")
        series[name] = np.asarray(variable.values, dtype=float) * factor
    return _check_series(series, file)


def track_route(file: Path) -> dict[str, np.ndarray]:
    """A route from a track file: its nominal speed target and lateral acceleration."""
    from tracks import load_track

    track = load_track(file)
    s = np.linspace(0.0, track.length, int(np.ceil(track.length / TRACK_SAMPLE)) + 1)
    speed, ax = track.speed_target(s)
    series = {"time": np.asarray(track.nominal_time(s), dtype=float),
              "v": np.asarray(speed, dtype=float), "ax": np.asarray(ax, dtype=float),
              "ay": np.asarray(track.lateral_acceleration(s), dtype=float)}
    # a standstill at the start or end takes no time at the target: drop repeated times
    keep = np.concatenate([[True], np.diff(series["time"]) > 0.0])
    return _check_series({k: v[keep] for k, v in series.items()}, file)


def driven_route(file: Path, workers: int) -> dict[str, np.ndarray]:
    """A route from a ``parrt drive`` scenario: the car's own motion over the track."""
    from scenarios.drive_command import load_drive_scenario, run_drive

    run, _, _ = run_drive(load_drive_scenario(file, workers=workers))
    return _check_series({"time": run["time"].values, "v": run["speed"].values,
                          "ax": run["ax"].values, "ay": run["ay"].values}, file)


def read_route(file: str | Path, *, workers: int = 1) -> dict[str, np.ndarray]:
    """Read a route (CSV, netCDF, track file or drive scenario) as SI time series."""
    file = Path(file)
    if not file.is_file():
        raise InputError("no such file", file=file, key="ROUTE",
                         expected="a route: .csv, .nc, a track or a drive scenario .yaml")
    suffix = file.suffix.lower()
    if suffix == ".csv":
        return read_csv_route(file)
    if suffix in (".nc", ".nc4", ".cdf"):
        return read_netcdf_route(file)
    if suffix in (".yaml", ".yml"):
        from toolbox.inputs import load_yaml

        data = load_yaml(file)
        if isinstance(data, dict) and "sections" in data:
            return track_route(file)
        if isinstance(data, dict) and "vehicle" in data and "track" in data:
            return driven_route(file, workers)
        raise InputError("neither a track file (sections) nor a drive scenario "
                         "(vehicle, track)", file=file, key="(top level)",
                         expected="a track file or a `parrt drive` scenario")
    raise InputError(f"unknown route format {suffix!r}", file=file, key="ROUTE",
                     expected=".csv, .nc, or .yaml (track file or drive scenario)")


def load_map(files: list[Path]):
    """A wear-rate map: one ``wear_map.nc``, or built from ``results.nc`` files."""
    import xarray as xr

    from wearmaps.route import map_from_dataset, map_from_results

    if not files:
        raise InputError("no map given", key="--map",
                         expected="--map wear_map.nc, or --map results.nc (repeatable)")
    datasets = []
    for file in files:
        if not Path(file).is_file():
            raise InputError("no such file", file=file, key="--map",
                             expected="a wear_map.nc or a results.nc of parrt run")
        try:
            with xr.open_dataset(file) as handle:
                datasets.append(handle.load())
        except (OSError, ValueError) as error:
            raise InputError(f"cannot read it as netCDF: {error}", file=file, key="--map",
                             expected="a wear_map.nc or a results.nc") from None
    try:
        if len(datasets) == 1 and "wear_per_length" in datasets[0]:
            return map_from_dataset(datasets[0])
        if any("wear_per_length" in d for d in datasets):
            raise InputError("a wear_map.nc cannot be mixed with other maps or results",
                             key="--map", expected="one wear_map.nc, or results.nc files")
        return map_from_results(datasets, [str(f) for f in files])
    except (KeyError, ValueError) as error:
        message = str(error).strip("'\"")
        raise InputError(message, file=files[0] if len(files) == 1 else None, key="--map",
                         expected="results.nc of parrt run (same tyre and wheels), or a "
                         "wear_map.nc of parrt wear-map") from None


def route_summary(wear_map, route: dict[str, np.ndarray], laps: int) -> dict[str, Any]:
    """Integrate the map over the route; rows for the table and the pieces of the Dataset."""
    from wearmaps.route import band_depth_rate_of, route_wear, rubber_depth_rate_of

    wear = route_wear(wear_map, route["time"], route["v"], route["ax"], route["ay"])
    per_length = wear["mass"] / wear["distance"] if wear["distance"] > 0 else wear["mass"] * 0
    depth = rubber_depth_rate_of(per_length, wear_map)
    rows = [{"wheel": wheel,
             "mass lost [g]": f"{wear['mass'][k] * laps * 1e3:.3f}",
             "per km [mg/km]": f"{per_length[k] * 1e9:.1f}",
             "rubber depth rate [mm/1000 km]": f"{depth[k]:.3f}"}
            for k, wheel in enumerate(wear_map.wheels)]
    return {**wear, "rubber_depth_rate": depth,
            "band_depth_rate": band_depth_rate_of(per_length, wear_map), "rows": rows}


@app.command("wear-map")
def wear_map_command(
        results: list[Path] = typer.Argument(..., help="results.nc files of parrt run"),
        output: Path = typer.Option(..., "-o", "--output", help="the map file to write"),
) -> None:
    """Build a wear-rate map over (ax, ay, v) from simulated manoeuvres (results.nc files)."""
    from toolbox.files import check_output_directory, write_netcdf
    from wearmaps.datasets import wear_map_dataset

    check_output_directory(Path(output).parent)
    if Path(output).is_dir():
        raise InputError(f"{output} is a directory", key="--output",
                         expected="the path of the map file to write, e.g. out/wear_map.nc")
    wear_map = load_map(list(results))
    data = wear_map_dataset(wear_map)
    write_netcdf(data, output)
    points = wear_map.points
    typer.echo(f"{points.shape[0]} operating points over ax {points[:, 0].min():+.2f}.."
               f"{points[:, 0].max():+.2f} m/s^2, ay {points[:, 1].min():+.2f}.."
               f"{points[:, 1].max():+.2f} m/s^2, v {points[:, 2].min() * 3.6:.0f}.."
               f"{points[:, 2].max() * 3.6:.0f} km/h; wrote {output}")


@app.command("route")
def route_command(
        route: Path = typer.Argument(..., help="route: .csv, .nc, track or drive scenario "
                                     ".yaml"),
        output: Path = typer.Option(..., "-o", "--output", help="directory for route_wear.nc"),
        maps: list[Path] = typer.Option(..., "--map", metavar="FILE",
                                        help="wear_map.nc, or results.nc files (repeat --map) "
                                        "to build it from"),
        laps: int = typer.Option(1, "--laps", min=1, metavar="N", help="times the route is driven"),
        workers: int = typer.Option(default_workers(), "--workers", min=1, metavar="N",
                                    help=WORKERS_HELP + ", for a tyre table if a drive "
                                    "scenario needs one"),
) -> None:
    """Wear of a long route from a wear-rate map of simulated manoeuvres (seed 002, 5.2)."""
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from toolbox.files import check_output_directory, write_netcdf
    from wearmaps.datasets import route_dataset

    check_output_directory(output)
    wear_map = load_map(list(maps))
    series = read_route(route, workers=workers)
    summary = route_summary(wear_map, series, laps)
    data = route_dataset(wear_map.wheels, series["time"], summary["rate"], summary["outside"],
                         summary["mass"], summary["distance"], laps, summary["rubber_depth_rate"],
                         summary["band_depth_rate"],
                         summary["extrapolated_share"],
                         {"route": str(route), "map_sources": "\n".join(wear_map.sources)})
    target = Path(output) / "route_wear.nc"
    write_netcdf(data, target)
    view = Table(title=f"{route.name}: {laps} x {summary['distance'] / 1e3:.3f} km, "
                 f"{summary['extrapolated_share'] * 100:.1f} % of it outside the map")
    for column in summary["rows"][0]:
        view.add_column(escape(column), justify="right")
    for row in summary["rows"]:
        view.add_row(*map(escape, row.values()))
    Console().print(view)
    typer.echo(f"wrote {target}")
