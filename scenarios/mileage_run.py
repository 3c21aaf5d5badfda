"""Long mileage in ``parrt run``: the lap's wear scaled up over update intervals, the worn
profile fed back into the brush tyre (:func:`wearmaps.mileage.long_mileage`).

Scenario section (distances in metres)::

    mileage:
      distance: 40000              # [m] distance to cover by repeating the lap
      interval: 4000               # [m] between updates of the tyres, at least one lap
      feedback: footprint          # entry of wearmaps.mileage.PROFILE_FEEDBACK
      compare_without_feedback: true   # optional: also the profile without feedback
      refresh_tables: true         # optional: re-drive the car on the worn tyres' tables

Each interval after the first replays every mapped wheel's hub history on the brush tyre worn
to the profile so far (``parrt.model.TyreModel(worn_depth=...)``), on the run's grid (``grid:``
of the scenario), in the wheel processes of the lap. Without ``refresh_tables`` the history is
that of the (single) vehicle lap: the car drives every interval as on new tyres. With it, each
mapped wheel's worn tyre is characterised on the test rig (cached like the new tyre's table)
and the car is driven anew on a table per wheel (seed 002's "several iterations of vehicle
model and tyre model simulations"), whose hub histories the worn brush tyres replay.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from scenarios.schema import MileageSettings
from toolbox.inputs import InputError, as_float, check_keys, key_line, mapping_line
from wearmaps.mileage import PROFILE_FEEDBACK, MileagePlan, long_mileage

if TYPE_CHECKING:  # annotations only: `parrt check` reads this module without xarray
    import xarray as xr

    from scenarios.run_modes import LapRun, WheelPool
    from scenarios.schema import BrushRun, DriveScenario

MILEAGE_KEYS = ("distance", "interval", "feedback", "compare_without_feedback",
                "refresh_tables")
REQUIRED_KEYS = ("distance", "interval", "feedback")


#: Longest mileage a run takes [m]: 1e6 km, ten times the life of a passenger tread.
MAX_MILEAGE = 1.0e9
#: Most profile updates a run takes: each simulates a lap of the brush tyres (minutes).
MAX_INTERVALS = 1000


def load_mileage(section: Any, *, file: Path, line: int | None) -> MileageSettings:
    """Validate the ``mileage:`` section of a run scenario.

    Returns
    -------
    scenarios.schema.MileageSettings
        The distances [m], the feedback, the flags, and the ``file`` and ``lines`` of the
        keys, for errors found once the lap length is known.

    Raises
    ------
    InputError
        Naming ``mileage.<key>``, its line, what was expected and the closest key names.
    """
    if not isinstance(section, Mapping):
        raise InputError(f"got {section!r}", file=file, key="mileage", line=line,
                         expected="a mapping with " + ", ".join(REQUIRED_KEYS))
    check_keys(section, MILEAGE_KEYS, file=file, section="mileage.")
    for key in REQUIRED_KEYS:
        if key not in section:
            # at the line of `mileage:`, which the mapping's own line (its first key) is not
            raise InputError("missing", file=file, key=f"mileage.{key}", line=line,
                             expected="a value: " + ", ".join(REQUIRED_KEYS) + " are needed")
    lines = {key: key_line(section, key) or mapping_line(section) for key in MILEAGE_KEYS}
    out: dict[str, Any] = {}
    for key in ("distance", "interval"):
        value = as_float(section[key], file=file, key=f"mileage.{key}", line=lines[key])
        if not 0.0 < value <= MAX_MILEAGE:
            raise InputError(f"{key} = {value:g} m", file=file, key=f"mileage.{key}",
                             line=lines[key],
                             expected=f"a distance [m] > 0 and <= {MAX_MILEAGE:g} m, the "
                             "life of a tread many times over")
        out[key] = value
    if out["interval"] > out["distance"]:
        raise InputError(f"interval {out['interval']:g} m is longer than the distance "
                         f"{out['distance']:g} m", file=file, key="mileage.interval",
                         line=lines["interval"],
                         expected="an update interval <= mileage.distance (the profile would "
                         "never be fed back)")
    out["feedback"] = str(section["feedback"])
    PROFILE_FEEDBACK.get(out["feedback"], file=str(file), key="mileage.feedback",
                         line=lines["feedback"])
    updates = PROFILE_FEEDBACK.get(out["feedback"]).updates_tyre
    for key, why in (("compare_without_feedback", "nothing to compare"),
                     ("refresh_tables", "no worn tyre to characterise")):
        flag = section.get(key, False)
        if not isinstance(flag, bool):
            raise InputError(f"got {flag!r}", file=file, key=f"mileage.{key}",
                             line=lines[key], expected="true or false")
        if flag and not updates:
            raise InputError(f"{why}: the feedback is none", file=file, key=f"mileage.{key}",
                             line=lines[key],
                             expected=f"a feedback that updates the tyre, or no {key}")
        out[key] = flag
    return MileageSettings(**out, file=file, lines=lines)


def mileage_plan(settings: MileageSettings, lap_length: float) -> MileagePlan:
    """The plan of a validated ``mileage:`` section (:func:`load_mileage`) for a lap of
    ``lap_length`` [m] (before the run: the track's length; after it: the distance driven).

    Raises
    ------
    InputError
        ``mileage.interval`` shorter than the lap, naming the scenario file and line
        (:class:`wearmaps.mileage.MileagePlan` checks it too, but knows neither).
    """
    if not settings.interval >= lap_length > 0.0:
        raise InputError(f"interval {settings.interval:g} m is shorter than the lap",
                         file=settings.file, key="mileage.interval",
                         line=settings.lines["interval"],
                         expected=f"at least one lap, {lap_length:g} m")
    intervals = math.ceil(settings.distance / settings.interval - 1e-9)
    if intervals > MAX_INTERVALS:
        raise InputError(f"{settings.distance:g} m in intervals of "
                         f"{settings.interval:g} m would simulate {intervals} laps",
                         file=settings.file, key="mileage.interval",
                         line=settings.lines["interval"],
                         expected=f"at most {MAX_INTERVALS} intervals (each one simulates a "
                         "lap of the brush tyres): a longer interval or a shorter distance")
    return MileagePlan(lap_length, settings.distance, settings.interval)


@dataclass
class MileageOutcome:
    """A long mileage with the profile feedback of the scenario, and optionally without.

    Attributes
    ----------
    result, baseline : xarray.Dataset
        :func:`wearmaps.mileage.long_mileage` with the scenario's feedback, and with none
        (None unless ``compare_without_feedback``).
    laps_simulated : int
        Laps of the brush tyres simulated for it, the new tyre's included.
    rms_fy_difference : numpy.ndarray
        RMS of the brush tyre's Fy minus the car's over the lap each interval of ``result``
        wore by [N], ``(interval, wheel)``: the replays correct the slips towards the car's
        forces, so this shows how far the worn tyre is from giving what the car needed.
    """

    result: xr.Dataset
    baseline: xr.Dataset | None
    laps_simulated: int
    rms_fy_difference: np.ndarray


def worn_wheel_tables(tyre_file: Path, worn: Mapping[str, np.ndarray],
                      run_y_centres: np.ndarray, new_table: Any, *, workers: int = 1) -> Any:
    """A table per wheel for a car on tyres worn to ``worn`` (wheel name → worn depth per row
    of the run's grid [m]); the wheels not in it keep ``new_table`` (the lap's).

    Each worn profile is carried over to the rows of the tyre's own grid (the test rig's
    characterisation grid) by linear interpolation across the tread, and the worn tyre is
    characterised (:func:`parrt.testrig.cached_table`, cached by its profile; a profile worn
    more on one shoulder at every camber and slip angle, the mirror symmetry being broken).

    Returns
    -------
    vehicle.tyre.WheelTables
    """
    from parrt.grid import build_grid
    from parrt.parameters import load_tyre
    from parrt.testrig import cached_table
    from vehicle.simulation import WHEELS
    from vehicle.tyre import TableTyre, WheelTables

    tyre = load_tyre(tyre_file)
    table_y = build_grid(tyre).y_centres
    tables = []
    for wheel in WHEELS:
        if wheel in worn:
            depth = np.interp(table_y, run_y_centres, worn[wheel])
            dataset, _ = cached_table(tyre, workers=workers, worn_depth=depth)
            tables.append(TableTyre.from_dataset(dataset, source=f"{tyre_file} worn ({wheel})"))
        else:
            tables.append(new_table)
    return WheelTables(tuple(tables))


def run_mileage(brush: BrushRun, settings: MileageSettings, lap: LapRun, rho: float,
                cell_area: np.ndarray, pool: WheelPool,
                progress: Callable[[str, int, int], None] | None = None,
                drive: DriveScenario | None = None, run_y_centres: np.ndarray | None = None
                ) -> MileageOutcome:
    """Wear of the run's wheels over ``settings.distance``, updating every interval.

    Parameters
    ----------
    brush
        The run's brush tyres (:attr:`scenarios.schema.RunScenario.brush`).
    settings
        Its ``mileage:`` section (:func:`load_mileage`).
    lap
        The two-stage lap (:class:`scenarios.run_modes.LapRun`): its wear maps are the new
        tyres' lap, its hub histories are replayed on the worn tyres.
    rho
        Tread density [kg/m3].
    cell_area
        Rubber area of a brush in each row [m2], ``(y,)``.
    pool
        The :class:`scenarios.run_modes.WheelPool` of the lap.
    progress
        ``progress(stage, done, total)``: ``("mileage", intervals done, intervals)``.
    drive, run_y_centres
        The drive scenario (:func:`scenarios.drive_command.load_drive_scenario`) and the row
        centres of the run's grid [m]: needed with ``mileage.refresh_tables``, to drive the
        car anew on the worn tyres' tables (:func:`worn_wheel_tables`).

    Raises
    ------
    InputError
        The interval is shorter than the lap (``mileage.interval``), or the tread wears
        through before the distance is covered (``mileage.distance``).
    FloatingPointError
        The mass of the intervals does not add up to the per-brush total (to 1e-9).
    """
    from parrt.parameters import load_tyre
    from parrt.simulate import HubHistory
    from scenarios.drive_command import run_drive

    if settings.refresh_tables and (drive is None or run_y_centres is None):
        raise ValueError("refresh_tables needs the drive scenario and the run's rows")
    file, lines = settings.file, settings.lines
    wheels = brush.wheels
    distance = lap.vehicle_run["distance"].values
    lap_length = float(distance[-1] - distance[0])
    plan = mileage_plan(settings, lap_length)
    tread_depth = load_tyre(brush.tyre_file).values["tread_depth"]
    histories = [HubHistory.from_vehicle_run(lap.vehicle_run, wheel) for wheel in wheels]
    new_lap = {wheel: lap.wear_mass[k] for k, wheel in enumerate(wheels)}
    ends = np.cumsum(plan.spans())
    replays = []  # distance at which each replay's worn profile was taken [m]
    fy_difference = [[run.attrs["rms_fy_difference_N"] for run in lap.tyre_runs]]

    def simulate_lap(worn: Mapping[str, np.ndarray] | None) -> dict[str, np.ndarray]:
        if worn is None:
            return new_lap  # the lap itself: the new tyres' wear, simulated once
        travelled = float(ends[len(replays)])
        for wheel in wheels:
            deepest = float(np.max(worn[wheel]))
            if deepest >= 0.9 * tread_depth:
                raise InputError(
                    f"the tread of {wheel} is worn {deepest * 1e3:.2f} mm deep of "
                    f"{tread_depth * 1e3:.1f} mm after {travelled / 1e3:.1f} km",
                    file=file, key="mileage.distance", line=lines["distance"],
                    expected="a distance the tread lasts (the worn tyre is simulated while "
                    f"its rows are worn less than 0.9 x {tread_depth * 1e3:.1f} mm)")
        lap_histories = histories
        if settings.refresh_tables:
            tables = worn_wheel_tables(brush.tyre_file, worn, run_y_centres,
                                       drive.table_tyre, workers=pool.workers)
            vehicle_run, _, _ = run_drive(drive, wheel_tables=tables, quiet=True)
            lap_histories = [HubHistory.from_vehicle_run(vehicle_run, wheel)
                             for wheel in wheels]
        jobs = [(str(brush.tyre_file), history, brush.chunk, brush.grid.pitch,
                 brush.grid.rows, worn[wheel], brush.contact)
                for wheel, history in zip(wheels, lap_histories, strict=True)]
        outcomes = pool.run(jobs)
        replays.append(travelled)
        fy_difference.append([o[0].attrs["rms_fy_difference_N"] for o in outcomes])
        return {wheel: o[1] for wheel, o in zip(wheels, outcomes, strict=True)}

    def intervals(done: int, total: int) -> None:
        if progress:
            progress("mileage", done, total)

    result = long_mileage(simulate_lap, plan, settings.feedback, rho, cell_area,
                          progress=intervals)
    baseline = long_mileage(simulate_lap, plan, "none", rho, cell_area) \
        if settings.compare_without_feedback else None
    for outcome in (result, baseline):
        if outcome is not None:
            _check_mass(outcome, new_lap, plan, wheels)
            deepest = float(outcome["rubber_depth_profile"].values[-1].max())
            if deepest > tread_depth:
                # a profile deeper than the tread is no wear prediction, with or without feedback
                raise InputError(
                    f"the tread wears through: {deepest * 1e3:.2f} mm deep of "
                    f"{tread_depth * 1e3:.1f} mm after {plan.distance / 1e3:g} km "
                    f"({outcome.attrs['profile_feedback']} feedback)", file=file,
                    key="mileage.distance", line=lines["distance"],
                    expected="a distance the tread lasts")
    # without feedback every interval wears as the new tyres' lap
    rows = fy_difference + fy_difference[:1] * (len(ends) - len(fy_difference))
    return MileageOutcome(result, baseline, 1 + len(replays), np.array(rows))


def _check_mass(result: xr.Dataset, new_lap: Mapping[str, np.ndarray], plan: MileagePlan,
                wheels: tuple[str, ...]) -> None:
    """Per brush = per wheel to 1e-9; without feedback also = laps x the lap's mass."""
    per_brush = result["wear_mass"].sum(dim=("theta_index", "y_index")).values
    per_wheel = result["mass"].values[-1]
    worst = float(np.abs(per_wheel / per_brush - 1.0).max())
    if result.attrs["profile_feedback"] == "none":
        scaled = np.array([new_lap[w].sum() for w in wheels]) * plan.distance / plan.lap_length
        worst = max(worst, float(np.abs(per_brush / scaled - 1.0).max()))
    if not worst < 1e-9:
        raise FloatingPointError(f"mileage wear mass not conserved: relative error {worst:.3g}")
