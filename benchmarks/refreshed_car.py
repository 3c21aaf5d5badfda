"""What the car does differently on worn tyres: a mileage run's last worn profiles re-driven.

Takes the ``results.nc`` of a `parrt run` with a mileage section, characterises each mapped
wheel's tyre worn to the profile of the last update (the one the last interval's lap ran on;
cached, so after a run with ``refresh_tables: true`` this is a look-up), drives the car over
the drive scenario's track on new tyres and on a table per wheel of those worn tyres, and
prints each wheel's mean |slip angle|, |Fy|, |Fx| and load over the lap for both. Run:

    python benchmarks/refreshed_car.py out/mileage/results.nc \
        [--drive scenarios/vehicles/ideal_track_drive.yaml] [--workers 2]

Seconds with the worn tables cached, about 40 s per mapped wheel to characterise otherwise.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

DRIVE = ROOT / "scenarios" / "vehicles" / "ideal_track_drive.yaml"


def lap_means(run: xr.Dataset) -> dict[str, np.ndarray]:
    """Mean over the lap of |slip angle| [deg], |Fy|, |Fx| and Fz [N] per wheel."""
    return {"|alpha| [deg]": np.degrees(np.abs(run["slip_angle"]).mean("time").values),
            "|Fy| [N]": np.abs(run["Fy"]).mean("time").values,
            "|Fx| [N]": np.abs(run["Fx"]).mean("time").values,
            "Fz [N]": run["Fz"].mean("time").values}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results", type=Path, help="results.nc of a run with a mileage")
    parser.add_argument("--drive", type=Path, default=DRIVE, help="the run's drive scenario")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    from scenarios.drive_command import load_drive_scenario, run_drive
    from scenarios.mileage_run import worn_wheel_tables

    with xr.open_dataset(args.results) as handle:
        results = handle.load()
    if "mileage_rubber_depth_profile" not in results:
        sys.exit(f"{args.results}: no mileage_rubber_depth_profile (not a mileage run)")
    profiles = results["mileage_rubber_depth_profile"].values
    if profiles.shape[0] < 2:
        sys.exit(f"{args.results}: a single interval, no worn tyre was driven")
    wheels = [str(w) for w in results["wheel"].values]
    worn = {wheel: profiles[-2, k] for k, wheel in enumerate(wheels)}
    drive = load_drive_scenario(args.drive, workers=args.workers)
    if drive.tyre_file is None:
        sys.exit(f"{args.drive}: the drive scenario gives a table, not the tyre's parameters")
    tables = worn_wheel_tables(drive.tyre_file, worn, results["y"].values, drive.table_tyre,
                               workers=args.workers)
    new, _, _ = run_drive(drive, quiet=True)
    again, _, _ = run_drive(drive, wheel_tables=tables, quiet=True)
    km = float(results["mileage_distance"].values[-2]) / 1e3
    print(f"tyres of {', '.join(wheels)} worn over {km:g} km; the other wheels new")
    order = [str(w) for w in new["wheel"].values]
    print(f"{'':16s}" + "".join(f"{w:>20s}" for w in order))
    means_new, means_worn = lap_means(new), lap_means(again)
    for name in means_new:
        cells = "".join(f"{a:9.3f} -> {b:9.3f}" if name.startswith("|alpha")
                        else f"{a:9.1f} -> {b:9.1f}"
                        for a, b in zip(means_new[name], means_worn[name], strict=True))
        print(f"{name:16s}{cells}")
    change = means_worn["|Fy| [N]"] / means_new["|Fy| [N]"] - 1.0
    print("RESULT " + " ".join(f"fy_change_{w}={c:+.4f}" for w, c in
                               zip(order, change, strict=True)))


if __name__ == "__main__":
    main()
