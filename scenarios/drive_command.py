"""``parrt drive SCENARIO.yaml -o DIR``: the car and its driver over a track, hub histories out.

Writes ``DIR/vehicle_run.nc`` (:mod:`vehicle.datasets`) and the plots of :mod:`vehicle.plots`.
Before the run the track is checked against the car; a section the car cannot follow is
reported by name with what it would need (with ``--strict`` that is an input error, exit 2;
otherwise the driver follows what the car can do there).

Scenario keys (paths relative to the scenario file)::

    name, description       text (optional)
    vehicle                 vehicle file (scenarios/vehicles/*.yaml)
    track                   track file (scenarios/tracks/*.yaml)
    tyre | tyre_table       a tyre parameter file (characterised on the test rig, cached) or a
                            ready tyre_table.nc; exactly one of the two
    driver                  every parameter of vehicle.driver.DRIVER_PARAMETERS
    simulation              every parameter of vehicle.driver.SIMULATION_PARAMETERS
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import os
import threading
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import typer

from scenarios.cli import app
from scenarios.progress import WORKERS_HELP, StageProgress, default_workers
from scenarios.schema import DriveInputs, DriveScenario
from toolbox.files import check_output_directory
from toolbox.inputs import InputError, check_keys, key_line, load_yaml, mapping_line, read_text

if TYPE_CHECKING:
    import xarray as xr

    from parrt.parameters import TyreParameters

SCENARIO_KEYS = ("name", "description", "vehicle", "track", "tyre", "tyre_table", "driver",
                 "simulation")


def _path(data: Any, key: str, file: Path) -> Path:
    value = data[key]
    if not isinstance(value, str) or not value.strip():
        raise InputError(f"got {value!r}", file=file, key=key, line=key_line(data, key),
                         expected="a file name")
    path = Path(value)
    # normalised, so messages name tracks/x.yaml rather than vehicles/../tracks/x.yaml
    path = path if path.is_absolute() else Path(os.path.normpath(file.parent / path))
    if not path.is_file():
        raise InputError(f"file not found: {path}", file=file, key=key, line=key_line(data, key),
                         expected="an existing file (relative to the scenario)")
    return path


def scenario_text(data: Any) -> str:
    """The scenario as YAML text (for the output attributes and the hash)."""
    from ruamel.yaml import YAML

    stream = io.StringIO()
    YAML(typ="rt").dump(data, stream)
    return stream.getvalue()


def read_drive_scenario(file: str | Path, *, track: bool = True) -> DriveInputs:
    """Read and validate a drive scenario and every file it names, without building anything.

    ``track=False`` reads a scenario whose track is optional (``parrt diagnose`` drives the
    recorded path); ``track`` is then None when the file names none.

    Returns
    -------
    scenarios.schema.DriveInputs
        The car, track, driver and simulation settings (validated), the car's tyre parameter
        file (checked) or its ready table file, the YAML and the name.

    Raises
    ------
    InputError
        Naming the file, key and line of what cannot be used.
    """
    from tracks import load_track
    from vehicle.driver import DriverParameters, SimulationSettings
    from vehicle.parameters import load_vehicle

    file = Path(file)
    data = load_yaml(file)
    check_keys(data, SCENARIO_KEYS, file=file, section="",
               required=("vehicle", "track", "driver", "simulation") if track
               else ("vehicle", "driver", "simulation"))
    given = [k for k in ("tyre", "tyre_table") if k in data]
    if len(given) != 1:
        raise InputError("give the tyre as exactly one of 'tyre' and 'tyre_table'", file=file,
                         key="tyre", line=mapping_line(data),
                         expected="tyre: TYRE.yaml or tyre_table: tyre_table.nc")
    vehicle = load_vehicle(_path(data, "vehicle", file))
    read_track = load_track(_path(data, "track", file)) if "track" in data else None
    driver = DriverParameters.from_dict(data["driver"], file=file)
    settings = SimulationSettings.from_dict(data["simulation"], file=file)
    name = read_text(data, "name", file.stem, file=file)
    tyre_file = table_file = None
    if given[0] == "tyre_table":
        table_file = _path(data, "tyre_table", file)
    else:
        from parrt.parameters import load_tyre

        tyre_file = _path(data, "tyre", file)
        load_tyre(tyre_file)
    return DriveInputs(file=file, name=name, vehicle=vehicle, track=read_track, driver=driver,
                       settings=settings, tyre_file=tyre_file, table_file=table_file,
                       data=data)


def load_drive_scenario(file: str | Path, *, workers: int = 1,
                        progress: Callable[[str, int, int], None] | None = None,
                        track: bool = True) -> DriveScenario:
    """Read and validate a drive scenario (:func:`read_drive_scenario`), then build its tyre
    table (test rig, cached) or read the one it names (:func:`build_drive_scenario`).

    ``progress(stage, done, total)`` hears of the characterisation's rig points.

    Raises
    ------
    InputError
        Naming the file, key and line of what cannot be used.
    """
    return build_drive_scenario(read_drive_scenario(file, track=track), workers=workers,
                                progress=progress)


def build_drive_scenario(read: DriveInputs, *, workers: int = 1,
                         progress: Callable[[str, int, int], None] | None = None
                         ) -> DriveScenario:
    """The drive scenario of validated inputs, with its tyre table characterised on the test
    rig (cached) or read from the file it names.

    Parameters
    ----------
    read
        :func:`read_drive_scenario`'s record.
    workers
        Processes for the characterisation.
    progress
        ``progress(stage, done, total)``: ``("characterisation", rig points done, points)``.

    Returns
    -------
    scenarios.schema.DriveScenario
    """
    from vehicle.tyre import TableTyre

    if read.table_file is not None:
        import xarray as xr

        table_tyre = TableTyre.load(read.table_file)
        with xr.open_dataset(read.table_file) as handle:
            table = handle.load()
    else:
        from parrt.parameters import load_tyre
        from parrt.testrig import TableGrid, cached_table, cached_table_path

        points = None if progress is None else (
            lambda done, total: progress("characterisation", done, total))
        tyre = load_tyre(read.tyre_file)
        compiling = None
        if workers > 1 and not cached_table_path(tyre, TableGrid()).is_file():
            # the rig's workers leave this process waiting: the car's kernels compile (or
            # load from numba's cache) meanwhile, not after the table
            compiling = threading.Thread(target=_compile_car, args=(read, tyre),
                                         name="parrt-compile-car", daemon=True)
            compiling.start()
        table, _ = cached_table(tyre, workers=workers, progress=points)
        if compiling is not None:
            compiling.join()
        table_tyre = TableTyre.from_dataset(table, source=f"{read.tyre_file} (test rig, cached)")
    return _drive_scenario(read, table_tyre, table, scenario_text(read.data))


def _drive_scenario(read: DriveInputs, table_tyre: Any, table: xr.Dataset,
                    text: str) -> DriveScenario:
    """The drive scenario of validated inputs on a given table, its text hashed."""
    return DriveScenario(name=read.name, vehicle=read.vehicle, track=read.track,
                         driver=read.driver, settings=read.settings, tyre_file=read.tyre_file,
                         table_tyre=table_tyre, table=table, text=text,
                         hash=hashlib.sha256(text.encode()).hexdigest()[:16])


def stand_in_table(tyre: TyreParameters) -> xr.Dataset:
    """A tyre table of the test rig's grid with made-up smooth curves: a saturating
    ``-mu Fz tanh(C alpha / (mu Fz))`` (and the like in slip ratio, with a trail of 3 cm),
    ``C`` 15 Fz per radian, ``mu`` 1.

    Only for running the car's code before the tyre's own table exists (:func:`_compile_car`);
    it is no tyre's characterisation.

    Parameters
    ----------
    tyre : TyreParameters
        The tyre whose table it stands in for (its name and values go into the attributes).
    """
    from parrt.datasets import tyre_table_dataset
    from parrt.testrig import TableGrid

    grid = TableGrid()
    kappa, alpha, fz, camber = np.meshgrid(np.array(grid.slip_ratio),
                                           np.radians(grid.slip_angle_deg),
                                           np.array(grid.fz), np.radians(grid.camber_deg),
                                           indexing="ij")
    stiffness = 15.0 * fz
    fx = fz * np.tanh(stiffness * kappa / fz)
    fy = -fz * np.tanh(stiffness * (alpha + 0.1 * camber) / fz)
    lengths = np.full(len(grid.fz), 0.4)
    return tyre_table_dataset(tyre, np.array(grid.slip_ratio), np.radians(grid.slip_angle_deg),
                              np.array(grid.fz), np.radians(grid.camber_deg), fx, fy,
                              -0.03 * fy, lengths, lengths, grid.speed)


def _compile_car(read: DriveInputs, tyre: TyreParameters) -> None:
    """Drive the scenario's car over its track on :func:`stand_in_table`, so that the car's
    numba kernels are compiled (or loaded from the cache) while the rig characterises the
    tyre. What it computes is dropped; so is any error it meets (the run on the real table
    reports its own): its one purpose is the compilation."""
    from vehicle.tyre import TableTyre

    table = stand_in_table(tyre)
    drive = _drive_scenario(read, TableTyre.from_dataset(table, source="stand-in"), table, "")
    with contextlib.suppress(Exception):  # see the docstring
        run_drive(drive, quiet=True)


def run_drive(drive: DriveScenario, *, strict: bool = False,
              scenario: Path | None = None, wheel_tables: Any = None,
              quiet: bool = False) -> tuple[Any, list, dict[str, Any]]:
    """Check the track against the car and drive it; the vehicle run Dataset, the sections the
    car cannot follow, and a summary.

    ``wheel_tables`` (:class:`vehicle.tyre.WheelTables`) drives the car on a table per wheel,
    planned and anticipated on ``drive.table_tyre``; ``quiet`` leaves out the warnings (a
    re-drive of a track already reported)."""
    from parrt import __version__
    from vehicle.datasets import to_dataset
    from vehicle.path import sample
    from vehicle.simulation import prepare, run

    for problem in [] if quiet else drive.table_tyre.problems():
        typer.echo(f"warning: {problem}", err=True)
    path = sample(drive.track, 0.5)
    path, findings, _ = prepare(path, drive.vehicle, drive.table_tyre,
                                drive.driver["planning_margin"])
    for finding in [] if quiet else findings:
        typer.echo(f"warning: {finding.message()}", err=True)
    if findings and strict:
        raise InputError(findings[0].message(), file=scenario, key="track",
                         expected="sections the car can follow (or drop --strict)")
    result = run(path, drive.vehicle, drive.table_tyre, drive.driver, drive.settings,
                 findings=findings, wheel_tables=wheel_tables)
    ds = to_dataset(result, scenario=drive.text, scenario_hash=drive.hash,
                    version=__version__)
    summary = {"lap_time_s": round(result.lap_time, 2),
               "nominal_lap_time_s": round(path.nominal_lap_time, 2),
               "real_time_factor": round(float(result.record[-1, 0]) / result.wall_time, 1),
               "sections_not_drivable": [f.section for f in findings]}
    return ds, findings, summary


@app.command("drive")
def drive(scenario: Path = typer.Argument(..., help="drive scenario YAML"),
          output: Path = typer.Option(..., "-o", "--output", help="directory for the results"),
          strict: bool = typer.Option(False, "--strict", metavar="",
                                      help="a section the car cannot follow is an error"),
          plots: bool = typer.Option(True, "--plots/--no-plots", metavar="", help="draw the plots"),
          workers: int = typer.Option(default_workers(), "--workers", min=1, metavar="N",
                                      help=WORKERS_HELP + ", for the tyre table"),
          ) -> None:
    """Drive the car over the track: check the track, run, write vehicle_run.nc and plots."""
    from vehicle.datasets import write_dataset

    check_output_directory(output)
    with StageProgress() as progress:
        drive_scenario = load_drive_scenario(scenario, workers=workers, progress=progress)
        progress("vehicle", 0, 1)
        ds, findings, summary = run_drive(drive_scenario, strict=strict, scenario=scenario)
        progress("vehicle", 1, 1)
    target = write_dataset(ds, Path(output) / "vehicle_run.nc")
    typer.echo(f"wrote {target}")
    if plots:
        from vehicle.plots import draw_all

        for figure in draw_all(ds, Path(output)):
            typer.echo(f"wrote {figure}")
    typer.echo(json.dumps(summary))
