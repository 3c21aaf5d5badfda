"""The end-to-end wear run: test rig table (cached) → vehicle → brush tyre per wheel → wear maps.

Orchestration only; the numerics live in ``parrt``, ``vehicle`` and ``wearmaps``.

Scenario keys (paths relative to the scenario file)::

    name        text (optional; default the file name)
    drive       the `parrt drive` scenario: car, track, tyre (table), driver
    tyre        the brush tyre's parameter file (optional: default the drive scenario's tyre)
    wheels      wheels whose brush tyres are mapped, some of LF, RF, LR, RR
    chunk       [s] the brush tyres' outputs are means over chunks of this length
    coupling    entry of COUPLING (optional): two_stage (default, seed 002) or coupled
    contact     entry of CONTACT, the brush tyres' contact update (optional): transient
                (every step) or quasi_steady (the two-stage chain: parrt.quasi_steady;
                coupled mode: parrt.quasi_steady_loop); default DEFAULT_CONTACT
    grid        brush grid override (optional): pitch [m] and/or rows
    mileage     long mileage (optional): see scenarios.mileage_run
    sweep       sensitivity sweep for `parrt sweep` (optional; `parrt run` runs the nominal
                case): see scenarios.sweep_schema
"""

from __future__ import annotations

import base64
import hashlib
import os
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from parrt.parameters import INTEGER_PARAMETERS, load_tyre, read_parameter
from scenarios.contacts import CONTACT
from scenarios.mileage_run import load_mileage
from scenarios.run_modes import COUPLING, LapRun, Progress, WheelPool
from scenarios.schema import BrushRun, DriveInputs, GridOverride, MileageSettings, RunScenario
from toolbox.files import atomic_output, netcdf_to
from toolbox.inputs import (
    InputError,
    as_float,
    check_keys,
    closest,
    key_line,
    load_yaml,
    read_text,
)
from wearmaps.datasets import WHEELS

if TYPE_CHECKING:  # imported where used: `parrt check` reads this module without xarray
    import xarray as xr

SCENARIO_KEYS = ("name", "drive", "tyre", "wheels", "chunk", "coupling", "contact", "grid",
                 "mileage", "sweep")
DEFAULT_CONTACT = "quasi_steady"  # its error against transient: docs/tyre.md, docs/vehicle.md
GRID_KEYS = {"pitch": "circumferential_pitch", "rows": "lateral_rows"}


def load_run_scenario(file: str | Path) -> RunScenario:
    """Read and validate a ``parrt run`` scenario (keys: module docstring) and the drive
    scenario it names (:func:`scenarios.drive_command.read_drive_scenario`; nothing built).

    Returns
    -------
    scenarios.schema.RunScenario
        With the brush tyre's file resolved (the run's ``tyre:``, else the drive scenario's).

    Raises
    ------
    InputError
        Naming the file, the key (``mileage.<key>`` inside that section), its line, what was
        expected and the closest valid names; also a run without a brush tyre file (its car
        driving on a given table) and refreshed tables for a car not on the brush tyre.
    """
    from scenarios.drive_command import read_drive_scenario

    file = Path(file)
    data = load_yaml(file)
    check_keys(data, SCENARIO_KEYS, file=file, section="", required=("drive", "wheels", "chunk"))
    drive_file = Path(os.path.normpath(file.parent / str(data["drive"])))
    if not drive_file.is_file():
        raise InputError(f"no file {drive_file}", file=file, key="drive",
                         line=key_line(data, "drive"),
                         expected="a `parrt drive` scenario file, relative to this one")
    wheels = _load_wheels(data, file)
    chunk = as_float(data["chunk"], file=file, key="chunk", line=key_line(data, "chunk"))
    if not 1e-4 <= chunk <= 0.05:
        raise InputError(f"chunk = {chunk:g} s", file=file, key="chunk",
                         line=key_line(data, "chunk"), expected="1e-4 <= chunk <= 0.05 s")
    tyre_file = None
    if "tyre" in data:
        tyre_file = Path(os.path.normpath(file.parent / str(data["tyre"])))
        if not tyre_file.is_file():
            raise InputError(f"no file {tyre_file}", file=file, key="tyre",
                             line=key_line(data, "tyre"), expected="a tyre parameter file")
    coupling = str(data.get("coupling", "two_stage"))
    contact = str(data.get("contact", DEFAULT_CONTACT))
    CONTACT.get(contact, file=str(file), key="contact", line=key_line(data, "contact"))
    COUPLING.get(coupling, file=str(file), key="coupling", line=key_line(data, "coupling"))
    mileage = load_mileage(data["mileage"], file=file, line=key_line(data, "mileage")) \
        if "mileage" in data else None
    if mileage is not None and not COUPLING.get(coupling).replays:
        raise InputError(f"long mileage with coupling {coupling!r}", file=file, key="coupling",
                         line=key_line(data, "coupling"),
                         expected="coupling: two_stage with a mileage section (its intervals "
                         "replay the lap's hub histories on the worn brush tyre alone; a "
                         "coupled lap would need the car driven anew on the worn tyres)")
    name = read_text(data, "name", file.stem, file=file)
    grid = _load_grid(data, file)
    drive = read_drive_scenario(drive_file)
    brush_tyre_file = _brush_tyre_file(tyre_file, drive, mileage, file)
    text = file.read_text(encoding="utf-8")
    return RunScenario(
        file=file, name=name, drive=drive,
        brush=BrushRun(tyre_file=brush_tyre_file, wheels=wheels, chunk=chunk, grid=grid,
                       contact=contact),
        coupling=coupling, mileage=mileage, text=text,
        hash=hashlib.sha256(text.encode()).hexdigest()[:16])


def _brush_tyre_file(given: Path | None, drive: DriveInputs, mileage: MileageSettings | None,
                     file: Path) -> Path:
    """The brush tyre's parameter file: the run's ``tyre:`` (``given``), else the drive
    scenario's; with refreshed tables it must be the car's tyre."""
    brush_tyre_file = given or drive.tyre_file
    if brush_tyre_file is None:
        raise InputError("the wear run needs the tyre's parameters, not only its table",
                         file=file, key="tyre", expected="tyre: TYRE.yaml here or "
                         "in the drive scenario")
    if mileage is not None and mileage.refresh_tables and (
            drive.tyre_file is None
            or Path(drive.tyre_file).resolve() != Path(brush_tyre_file).resolve()):
        # the worn tables are the brush tyre's own: the lap's car must have driven on it too
        raise InputError(
            f"the car drives on {drive.tyre_file or 'a given tyre table'}, the brush tyre "
            f"is {brush_tyre_file}", file=file, key="mileage.refresh_tables",
            line=mileage.lines["refresh_tables"],
            expected="a drive scenario whose `tyre:` is the run's tyre (the refreshed car "
            "drives on the brush tyre's worn tables)")
    return brush_tyre_file


def _load_wheels(data: Any, file: Path) -> tuple[str, ...]:
    """``wheels:`` → a non-empty tuple of distinct wheel labels, in the file's order."""
    given, line = data["wheels"], key_line(data, "wheels")
    expected = "a list of distinct wheels out of " + ", ".join(WHEELS) + ", e.g. [LF, RF]"
    if not isinstance(given, list) or not given:
        raise InputError(f"got {given!r}", file=file, key="wheels", line=line,
                         expected=expected)
    wheels = []
    for wheel in given:
        if not isinstance(wheel, str) or wheel not in WHEELS:
            raise InputError(f"unknown wheel {wheel!r}", file=file, key="wheels", line=line,
                             expected=", ".join(WHEELS),
                             suggestions=closest(str(wheel), WHEELS))
        if wheel in wheels:
            raise InputError(f"wheel {wheel} given twice", file=file, key="wheels", line=line,
                             expected=expected)
        wheels.append(wheel)
    return tuple(wheels)


def _load_grid(data: Any, file: Path) -> GridOverride:
    """``grid:`` → pitch [m] and rows, each None where the tyre's own is kept."""
    out: dict[str, float | int | None] = {"pitch": None, "rows": None}
    if "grid" not in data:
        return GridOverride()
    section = data["grid"]
    if not hasattr(section, "items") or not section:
        raise InputError(f"got {section!r}", file=file, key="grid", line=key_line(data, "grid"),
                         expected="a mapping with pitch [m] and/or rows")
    check_keys(section, GRID_KEYS, file=file, section="grid.")
    for key, symbol in GRID_KEYS.items():
        if key in section:
            # the bounds are the tyre parameter's own (parrt.parameters)
            value = read_parameter(section, key, symbol, file=file, name=f"grid.{key}")
            out[key] = int(value) if symbol in INTEGER_PARAMETERS else value
    return GridOverride(**out)


def run_scenario(file: str | Path, out: str | Path | None, *, workers: int = 1,
                 progress: Progress | None = None) -> tuple[xr.Dataset, list[dict]]:
    """Run a wear scenario; writes ``results.nc`` and ``report.html`` to ``out`` (None: writes
    nothing, for callers that keep what they need of the results, such as a sweep's cases).

    Parameters
    ----------
    file
        The scenario (keys: module docstring).
    out
        Output directory, or None to write nothing.
    workers
        Processes for the tyre table and the wheels' brush tyres (two-stage lap and mileage).
    progress
        ``progress(stage, done, total)``.

    Returns
    -------
    (xarray.Dataset, list of dict)
        The results Dataset and the summary rows of the report.
    """
    from parrt.grid import build_grid
    from parrt.plots import combined_slip_diagram
    from scenarios.drive_command import build_drive_scenario
    from scenarios.mileage_run import mileage_plan, run_mileage
    from wearmaps.datasets import results_dataset, with_mileage
    from wearmaps.maps import (
        band_depth_rate,
        left_curve_share,
        rubber_depth,
        rubber_depth_rate,
        transverse_profile,
    )
    from wearmaps.report import summary_row, wheel_order_note, write_report

    scenario = load_run_scenario(file)
    brush = scenario.brush
    drive = build_drive_scenario(scenario.drive, workers=workers, progress=progress)
    tyre = load_tyre(brush.tyre_file)
    if scenario.mileage is not None:
        # an interval shorter than the lap is refused before the minutes of the lap
        mileage_plan(scenario.mileage, drive.track.length)
    mode = COUPLING.get(scenario.coupling)
    wheels = brush.wheels
    with WheelPool(workers, len(wheels)) as pool:
        lap = mode.run(brush, drive, tyre, pool, progress)
        # the lap's mass is checked before a mileage builds on it
        sections = [str(s) for s in lap.vehicle_run["track_section"].values]
        section_mass = _section_mass(lap, len(sections))
        grid = build_grid(tyre, pitch=brush.grid.pitch, rows=brush.grid.rows)
        rho = tyre.values["rho"]
        mileage = None if scenario.mileage is None else run_mileage(
            brush, scenario.mileage, lap, rho, grid.area, pool, progress, drive=drive,
            run_y_centres=grid.y_centres)
    vehicle_run, wear_mass = lap.vehicle_run, lap.wear_mass
    depth = rubber_depth(wear_mass, rho, grid.area)
    distance = float(vehicle_run["distance"].values[-1] - vehicle_run["distance"].values[0])
    # the depth a tread-depth gauge on the ribs reads: lost volume over the brushes' rubber
    rates = rubber_depth_rate(wear_mass.sum(axis=(1, 2)), distance, rho,
                              grid.n_theta * float(grid.area.sum()))
    band_rates = band_depth_rate(wear_mass.sum(axis=(1, 2)), distance, rho,
                                 tyre.values["unloaded_radius"], tyre.values["tread_width"])
    import xarray as xr

    tyre_runs = xr.concat(lap.tyre_runs, dim="wheel")
    ratios = rates / rates.max()
    notes = {
        "note_coupling": f"{scenario.coupling}: {mode.__doc__}",
        "note_grid": f"{grid.n_theta} x {grid.y_centres.size} brushes"
                     + (" (grid override)" if brush.grid.overridden else ""),
        "note_lap": f"lap {lap.summary['lap_time_s']} s over {distance:.0f} m; Table 2 "
                    f"implies {lap.summary['nominal_lap_time_s']} s",
        "note_not_drivable": ", ".join(lap.summary["sections_not_drivable"]) or "none",
        "note_ratios": ", ".join(f"{w} {r:.2f}" for w, r in zip(wheels, ratios, strict=True)),
        "note_wheel_order": wheel_order_note(wheels, rates, left_curve_share(
            vehicle_run["ay"].values, vehicle_run["distance"].values)),
    }
    results = results_dataset(wheels, grid.theta, grid.y_centres, wear_mass, depth,
                              transverse_profile(depth), sections, section_mass, rates,
                              band_rates, distance,
                              tyre_runs, vehicle_run, scenario.text, scenario.hash,
                              {**notes, "tyre": tyre.name, "coupling": scenario.coupling,
                               # what the depth rates need, so they can be derived from
                               # this file's masses (a wear map's, a route's)
                               "tread_density_kg_m3": float(rho),
                               "land_ratio": float(tyre.values["land_ratio"]),
                               "unloaded_radius_m": float(tyre.values["unloaded_radius"]),
                               "tread_width_m": float(tyre.values["tread_width"])})
    if mileage is not None:
        results = with_mileage(results, mileage.result, mileage.baseline,
                               mileage.rms_fy_difference)
        results.attrs["mileage_refresh_tables"] = int(scenario.mileage.refresh_tables)
        results.attrs["note_mileage"] = (
            f"{mileage.result.attrs['profile_feedback']} feedback over "
            f"{mileage.result['distance'].values[-1] / 1e3:g} km, updated every "
            f"{mileage.result.attrs['update_interval_m'] / 1e3:g} km; {mileage.laps_simulated} "
            "laps of the brush tyres simulated; "
            + ("the car driven anew every interval on each wheel's worn-tyre table"
               if scenario.mileage.refresh_tables else
               "the car and its tyre table are not refreshed from the worn tyre"))
    rows = [summary_row(wheel, wear_mass[k], distance, rates[k], ratios[k],
                        tyre_runs["Fy_difference"].values[k]
                        if "Fy_difference" in tyre_runs else None)
            for k, wheel in enumerate(wheels)]
    if out is None:
        return results, rows
    out = Path(out)
    # both files are written under temporary names and renamed only once both are complete,
    # so an interrupted run leaves what was there before (or nothing), never half a result
    with atomic_output(out / "results.nc") as results_file, \
            atomic_output(out / "report.html") as report_file:
        netcdf_to(results, results_file)
        with tempfile.TemporaryDirectory() as folder:
            figure = combined_slip_diagram(drive.table, "Fy", Path(folder) / "circle.png")
            extra = {"Friction circle of the tyre (test rig)": base64.b64encode(
                figure.read_bytes()).decode()}
        write_report(results, report_file, scenario.name, rows, extra)
    return results, rows


def _section_mass(lap: LapRun, n_sections: int) -> np.ndarray:
    """Lost mass per wheel and track section [kg], checked against the per-brush total."""
    from wearmaps.maps import mass_by_section

    vehicle_run = lap.vehicle_run
    run_times = lap.tyre_runs[0]["time"].values
    chunk = float(np.diff(run_times).mean())
    section_index = np.interp(run_times, vehicle_run["time"].values,
                              vehicle_run["section_index"].values).round().astype(int)
    section_mass = np.stack([mass_by_section(run["wear_rate"].values, chunk, section_index,
                                             n_sections) for run in lap.tyre_runs])
    conservation = np.abs(section_mass.sum(axis=1) / lap.wear_mass.sum(axis=(1, 2)) - 1.0).max()
    if not conservation < 1e-9:
        raise FloatingPointError(f"wear mass not conserved through the sections: {conservation}")
    return section_mass
