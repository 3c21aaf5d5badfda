"""Route extrapolation against a direct simulation (seed 002, section 5.2).

A wear-rate map over (ax, ay, v) is built from the manoeuvres of
``scenarios/wear_manoeuvres.yaml`` and integrated over the calm route of
``scenarios/calm_route.yaml`` and over its mirror image (every curve to the other side), which
it was not built from; the brush tyres are also run over both routes directly. Prints, per
route and wheel, the mass from the map beside the direct one and the direct wear per km
(the wear level of calm driving), and ends with

    RESULT route_max_error=<largest |map / direct - 1| over wheels and routes>
    extrapolated_share=<largest share of a route's distance outside the map's hull>

All scenarios run in this one process, so they share the code; they take about 8-15 minutes
each on two cores (the tyre table comes from the test rig's cache). Run:

    python benchmarks/route_extrapolation.py [--out DIR] [--workers 2] [--reuse]

``--reuse`` takes results already in DIR instead of running the scenarios again.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from scenarios.pipeline import run_scenario  # noqa: E402
from wearmaps.route import map_from_results, route_wear, rubber_depth_rate_of  # noqa: E402

MANOEUVRES = ROOT / "scenarios" / "wear_manoeuvres.yaml"
ROUTE = ROOT / "scenarios" / "calm_route.yaml"
TOLERANCE = 0.15  # what the map should reproduce per wheel


def results_of(scenario: Path, out: Path, workers: int, reuse: bool) -> xr.Dataset:
    """The results of a scenario: run it (timed), or read them back with --reuse."""
    if not (reuse and (out / "results.nc").is_file()):
        start = time.perf_counter()
        print(f"running {scenario.name} ...", file=sys.stderr, flush=True)
        run_scenario(scenario, out, workers=workers)
        print(f"  {time.perf_counter() - start:.0f} s", file=sys.stderr, flush=True)
    with xr.open_dataset(out / "results.nc") as handle:
        return handle.load()


def mirrored_scenario(folder: Path) -> Path:
    """The calm route's run scenario with every curve turning the other way."""
    from toolbox.inputs import load_yaml

    folder.mkdir(parents=True, exist_ok=True)
    drive_file = ROUTE.parent / str(load_yaml(ROUTE)["drive"])
    track_file = drive_file.parent / str(load_yaml(drive_file)["track"])
    track = track_file.read_text(encoding="utf-8")
    track = track.replace("direction: left", "direction: @").replace("direction: right",
                                                                      "direction: left")
    (folder / "track.yaml").write_text(track.replace("direction: @", "direction: right"))
    drive = drive_file.read_text(encoding="utf-8")
    drive = drive.replace("vehicle: ", f"vehicle: {drive_file.parent}/", 1)
    drive = drive.replace("tyre: ../", f"tyre: {drive_file.parent}/../", 1)
    drive = drive.replace(f"track: {load_yaml(drive_file)['track']}", "track: track.yaml", 1)
    (folder / "drive.yaml").write_text(drive)
    run = ROUTE.read_text(encoding="utf-8").replace(
        f"drive: {load_yaml(ROUTE)['drive']}", "drive: drive.yaml", 1)
    (folder / "run.yaml").write_text(run)
    return folder / "run.yaml"


def compare(wear_map, direct: xr.Dataset, name: str) -> tuple[float, float]:
    """Print the map's wear of a route beside the direct simulation; largest error, share."""
    wear = route_wear(wear_map, direct["time"].values, direct["vehicle_speed"].values,
                      direct["vehicle_ax"].values, direct["vehicle_ay"].values)
    distance = float(direct.attrs["distance_m"])
    simulated = direct["wear_mass"].sum(("theta", "y")).sel(wheel=list(wear_map.wheels)).values
    ratio = wear["mass"] / simulated
    depth = rubber_depth_rate_of(simulated / distance, wear_map)
    print(f"{name}: {distance:.0f} m, |ay| <= {np.abs(direct['vehicle_ay'].values).max():.2f} "
          f"m/s^2, {wear['extrapolated_share'] * 100:.1f} % of it outside the map's hull")
    print(f"{'wheel':>5} {'direct [mg]':>12} {'map [mg]':>10} {'map/direct':>11} "
          f"{'direct [mg/km]':>15} {'rubber depth [mm/1000 km]':>26}")
    for k, wheel in enumerate(wear_map.wheels):
        print(f"{wheel:>5} {simulated[k] * 1e6:12.1f} {wear['mass'][k] * 1e6:10.1f} "
              f"{ratio[k]:11.3f} {simulated[k] / distance * 1e9:15.1f} {depth[k]:26.3f}")
    return float(np.max(np.abs(ratio - 1.0))), float(wear["extrapolated_share"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, default=Path("out") / "route_extrapolation")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--reuse", action="store_true")
    args = parser.parse_args()
    manoeuvres = results_of(MANOEUVRES, args.out / "manoeuvres", args.workers, args.reuse)
    routes = {"calm route": results_of(ROUTE, args.out / "calm_route", args.workers,
                                       args.reuse),
              "calm route mirrored": results_of(mirrored_scenario(args.out / "mirrored"),
                                                args.out / "mirrored" / "out", args.workers,
                                                args.reuse)}
    wear_map = map_from_results([manoeuvres], [str(MANOEUVRES.name)])
    points = wear_map.points
    print(f"map: {points.shape[0]} operating points from {manoeuvres.attrs['distance_m']:.0f} m "
          f"of manoeuvres; ax {points[:, 0].min():+.2f}..{points[:, 0].max():+.2f} m/s^2, "
          f"ay {points[:, 1].min():+.2f}..{points[:, 1].max():+.2f} m/s^2, "
          f"v {points[:, 2].min() * 3.6:.0f}..{points[:, 2].max() * 3.6:.0f} km/h")
    errors, shares = zip(*(compare(wear_map, data, name) for name, data in routes.items()),
                         strict=True)
    error = max(errors)
    verdict = "within" if error <= TOLERANCE else "OUTSIDE"
    print(f"largest difference {error * 100:.1f} % ({verdict} {TOLERANCE * 100:.0f} %)")
    print(f"RESULT route_max_error={error:.4f} extrapolated_share={max(shares):.4f}")


if __name__ == "__main__":
    main()
