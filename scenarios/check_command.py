"""``parrt check FILE``: validate every file a scenario reaches and say what a run would do.

Nothing is built or run: a tyre table that is not cached yet is only counted. The cost is an
estimate from the speeds measured on a two-core machine (docs/tyre.md and docs/vehicle.md,
Speed), scaled by the number of brushes in the patch and the simulated time.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer

from scenarios.cli import app
from scenarios.progress import WORKERS_HELP, default_workers
from scenarios.schema import DriveInputs
from toolbox.inputs import load_yaml

#: Core-seconds of one test-rig characterisation of a new tyre at the reference grid (5 mm x
#: 20 rows): 5.7 s in one process (benchmarks/table_cost.py), 6.0 s in the sweep case of
#: benchmarks/chain_cost.py.
RIG_CORE_SECONDS = 6.0
#: Share of a characterisation its step responses take (the relaxation lengths, all that
#: runs for a tyre whose steady forces are cached): 0.68 of 5.7 core-seconds.
RELAXATION_SHARE = 0.12
#: Real-time factor of the 14-DOF car on table tyres, one core (benchmarks/vehicle_ideal_track.py).
VEHICLE_REAL_TIME_FACTOR = 150.0
#: Real-time factor of one brush tyre at the reference grid at 3 deg, one core
#: (benchmarks/brush_kernel.py: 2.10); gentler driving runs faster.
BRUSH_REAL_TIME_FACTOR = 2.0
#: The same with the quasi-steady contact on the ideal track (benchmarks/brush_stage.py: four
#: wheels of a 74 s lap in 48 core-seconds).
QUASI_STEADY_REAL_TIME_FACTOR = 6.0
#: Coupled mode runs the four brush tyres inside the car's loop, one core (docs/vehicle.md,
#: Speed: 0.60 over the ideal track's lap).
COUPLED_REAL_TIME_FACTOR = 0.6
#: The same with the loop's quasi-steady contact (docs/vehicle.md, coupled mode: 1.46 to 1.73
#: over the ideal track's lap, one core).
COUPLED_QUASI_STEADY_REAL_TIME_FACTOR = 1.45
#: The brush tyres' real-time factors by contact mode (scenarios.contacts.CONTACT), in the
#: two-stage chain and in coupled mode.
BRUSH_FACTORS = {"transient": BRUSH_REAL_TIME_FACTOR,
                 "quasi_steady": QUASI_STEADY_REAL_TIME_FACTOR}
COUPLED_FACTORS = {"transient": COUPLED_REAL_TIME_FACTOR,
                   "quasi_steady": COUPLED_QUASI_STEADY_REAL_TIME_FACTOR}
_REFERENCE_BRUSHES = 398 * 20  # brushes of the reference grid


def _kind(data: Any) -> str:
    if "drive" in data and "wheels" in data:
        return "run"
    if "vehicle" in data and "track" in data:
        return "drive"
    if "sections" in data:
        return "track"
    if "structure" in data or "compound" in data:
        return "tyre"
    return "vehicle"


def _table_plan(tyre_file: Path, workers: int) -> tuple[str, float]:
    from parrt.grid import build_grid
    from parrt.parameters import load_tyre
    from parrt.testrig import TableGrid, cache_directory, cached_forces_path, cached_table_path

    tyre = load_tyre(tyre_file)
    path = cached_table_path(tyre, TableGrid())
    if path.is_file():
        return f"tyre table of {tyre.name}: cached ({path})", 0.0
    grid = build_grid(tyre)
    seconds = RIG_CORE_SECONDS * grid.area.size / _REFERENCE_BRUSHES / max(1, min(workers, 2))
    if cached_forces_path(tyre, TableGrid()).is_file():
        return (f"tyre table of {tyre.name}: steady forces cached (a tyre differing only in "
                "structural damping, inertia or wear law), relaxation lengths to run"), \
            RELAXATION_SHARE * seconds
    return (f"tyre table of {tyre.name}: to characterise on the test rig "
            f"(cache {cache_directory()})"), seconds


def _drive_plan(drive: DriveInputs) -> tuple[str, float, float]:
    track = drive.track
    lap = track.nominal_lap_time() + drive.settings["hold_time"]
    return (f"car {drive.vehicle.name} over {track.name}: {track.length:.0f} m, "
            f"{len(track.sections)} sections, about {lap:.0f} s of driving"), \
        lap / VEHICLE_REAL_TIME_FACTOR, lap


def check_file(file: Path, workers: int) -> list[tuple[str, float]]:
    """Validate ``file`` and every file it reaches; ``(what would run, seconds)`` lines."""
    kind = _kind(load_yaml(file))
    if kind == "track":
        from tracks import load_track

        track = load_track(file)
        return [(f"track {track.name}: {track.length:.0f} m in {len(track.sections)} "
                 f"sections, nominal lap {track.nominal_lap_time():.1f} s", 0.0)]
    if kind == "vehicle":
        from vehicle.parameters import load_vehicle

        return [(f"vehicle {load_vehicle(file).name}: valid", 0.0)]
    if kind == "tyre":
        return [_table_plan(file, workers)]
    from scenarios.drive_command import read_drive_scenario

    if kind == "drive":
        drive = read_drive_scenario(file)
        lines = [_table_plan(drive.tyre_file, workers)] if drive.tyre_file else [
            (f"tyre table {drive.table_file}: given", 0.0)]
        text, seconds, _ = _drive_plan(drive)
        return [*lines, (text, seconds)]
    return _run_plan(file, workers)


def _rig_share(changes: tuple[tuple[str, float], ...]) -> float:
    """Share of a full characterisation a redrive case's table costs when the nominal
    case's is cached: none for a case that leaves the tyre as it is, the step responses for
    one that changes only what the steady forces do not depend on (a structural damper or
    inertia, the wear law)."""
    from parrt.testrig import STEADY_INDEPENDENT

    tyre = [path.split(".") for path, _ in changes if path.startswith("tyre.")]
    if not tyre:
        return 0.0 if changes else 1.0  # the nominal case characterises the tyre first
    shared = all(parts[1] == "wear" or parts[-1] in STEADY_INDEPENDENT for parts in tyre)
    return RELAXATION_SHARE if shared else 1.0


def _sweep_plan(file: Path, lap: float, scale: float, wheels: int, workers: int,
                real_time_factor: float) -> tuple[str, float]:
    """The cases of a sweep and their cost: each redrive case characterises its tyre (or
    reuses what it shares with another's, :func:`_rig_share`), drives the car and runs the
    brush tyres on one core; a fixed_hubs case only the brush tyres."""
    from scenarios.sweep_schema import load_sweep

    sweep = load_sweep(file)
    brush = lap * scale * wheels / real_time_factor
    redrive = RIG_CORE_SECONDS * scale + lap / VEHICLE_REAL_TIME_FACTOR + brush
    counts = {mode: sum(c.mode == mode for c in sweep.cases) for mode in ("redrive",
                                                                          "fixed_hubs")}
    core_seconds = counts["fixed_hubs"] * brush + sum(
        RIG_CORE_SECONDS * scale * _rig_share(c.changes) + lap / VEHICLE_REAL_TIME_FACTOR
        + brush for c in sweep.cases if c.mode == "redrive")
    parts = ", ".join(f"{n} {mode}" for mode, n in counts.items() if n)
    return (f"sweep of {len(sweep.targets)} parameters at factors "
            f"{', '.join(f'{f:g}' for f in sweep.factors)}: {len(sweep.cases)} cases ({parts}), "
            f"about {redrive / 60:.1f} core-minutes per redrive case"), \
        core_seconds / max(1, workers)


def _run_plan(file: Path, workers: int) -> list[tuple[str, float]]:
    from parrt.grid import build_grid
    from parrt.parameters import load_tyre
    from scenarios.pipeline import load_run_scenario

    scenario = load_run_scenario(file)
    drive, brush = scenario.drive, scenario.brush
    lines = [_table_plan(drive.tyre_file, workers)] if drive.tyre_file else [
        (f"tyre table {drive.table_file}: given", 0.0)]
    text, seconds, lap = _drive_plan(drive)
    lines.append((text, seconds))
    tyre = load_tyre(brush.tyre_file)
    grid = build_grid(tyre, pitch=brush.grid.pitch, rows=brush.grid.rows)
    wheels = brush.wheels
    scale = grid.n_theta * grid.y_centres.size / _REFERENCE_BRUSHES
    laps = 1.0
    mileage = scenario.mileage
    if mileage is not None:
        from scenarios.mileage_run import mileage_plan

        intervals = len(mileage_plan(mileage, drive.track.length).spans())
        laps += intervals * (2 if mileage.compare_without_feedback else 1)
    real_time_factor = BRUSH_FACTORS[brush.contact]
    if scenario.coupling == "coupled":
        brush_seconds = lap * scale * len(wheels) / 4 / COUPLED_FACTORS[brush.contact]
    else:
        brush_seconds = laps * lap * scale * len(wheels) / real_time_factor / max(
            1, min(workers, len(wheels)))
    if "sweep" in load_yaml(file):
        return [*lines[:-1], _sweep_plan(file, lap, scale, len(wheels), workers,
                                         real_time_factor)]
    what = (f"brush tyre {tyre.name} ({grid.n_theta} x {grid.y_centres.size} brushes) on "
            f"{', '.join(wheels)}, {scenario.coupling}")
    if mileage is not None:
        what += (f", {mileage.distance / 1e3:g} km of mileage ({laps - 1:.0f} "
                 f"laps simulated) with {mileage.feedback} feedback")
    lines.append((what, brush_seconds))
    return lines


@app.command("check")
def check(file: Path = typer.Argument(..., help="a run or drive scenario, or a tyre, vehicle "
                                      "or track file"),
          workers: int = typer.Option(default_workers(), "--workers", min=1, metavar="N",
                                      help=WORKERS_HELP + ", for the estimate"),
          ) -> None:
    """Validate every file FILE reaches (nothing is run) and estimate what a run would cost."""
    lines = check_file(file, workers)
    typer.echo(f"{file}: valid")
    for text, seconds in lines:
        cost = f" (about {_duration(seconds)})" if seconds > 0.5 else ""
        typer.echo(f"  {text}{cost}")
    total = sum(seconds for _, seconds in lines)
    if total > 0.5:
        typer.echo(f"estimated wall time with {workers} worker(s): {_duration(total)}, on a "
                   "two-core machine like the one the docs were measured on")


def _duration(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"
