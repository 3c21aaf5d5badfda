"""The loaded scenarios as frozen, typed records: what a drive scenario and a wear run hold.

The readers build them once, after validation, and nothing changes them afterwards (a
variant is a new record, :func:`dataclasses.replace`):

- :func:`scenarios.drive_command.read_drive_scenario` → :class:`DriveInputs` (every file
  named read and checked, nothing built);
- :func:`scenarios.drive_command.load_drive_scenario` → :class:`DriveScenario` (with the car's
  tyre table, characterised on the test rig or read);
- :func:`scenarios.pipeline.load_run_scenario` → :class:`RunScenario`, holding the
  :class:`DriveInputs` of its drive scenario, the :class:`BrushRun` of its brush tyres and
  the :class:`MileageSettings` of a long mileage.

Two tyres meet in a wear run and the records name them apart: the car drives on a
``table_tyre`` (:class:`vehicle.tyre.TableTyre`, steady forces over slip and load), the brush
model runs the tyre of a parameter file (``BrushRun.tyre_file``, a
:class:`parrt.parameters.TyreParameters` once loaded). The records import nothing heavy, so
``parrt check`` reads them without xarray.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # annotations only
    import xarray as xr

    from tracks.track import Track
    from vehicle.driver import DriverParameters, SimulationSettings
    from vehicle.parameters import VehicleParameters
    from vehicle.tyre import TableTyre


@dataclass(frozen=True)
class DriveInputs:
    """A drive scenario read and validated, every file it names checked; nothing built.

    Attributes
    ----------
    file : pathlib.Path
        The scenario file.
    name : str
        ``name:`` of the scenario, default the file's stem.
    vehicle : vehicle.parameters.VehicleParameters
        The car (``vehicle:`` file).
    track : tracks.track.Track or None
        The track (``track:`` file); None when the scenario names none (``parrt diagnose``
        drives the recorded path).
    driver : vehicle.driver.DriverParameters
        ``driver:`` section.
    settings : vehicle.driver.SimulationSettings
        ``simulation:`` section (time step [s], hold time [s], ...).
    tyre_file : pathlib.Path or None
        The car's tyre parameter file (``tyre:``), characterised on the test rig for its
        table; None when a ready table is given.
    table_file : pathlib.Path or None
        The car's ready tyre table (``tyre_table:``); None when a parameter file is given.
    data : Mapping
        The scenario's YAML as read (for its text, its hash and the files it names).
    """

    file: Path
    name: str
    vehicle: VehicleParameters
    track: Track | None
    driver: DriverParameters
    settings: SimulationSettings
    tyre_file: Path | None
    table_file: Path | None
    data: Mapping[str, Any]


@dataclass(frozen=True)
class DriveScenario:
    """A drive scenario ready to drive: the car, its driver, the track and its tyre table.

    Attributes
    ----------
    name : str
        ``name:`` of the scenario, default the file's stem.
    vehicle : vehicle.parameters.VehicleParameters
        The car.
    track : tracks.track.Track or None
        The track; None for a scenario read without one (``track=False``).
    driver : vehicle.driver.DriverParameters
        ``driver:`` section (``planning_margin``, ...).
    settings : vehicle.driver.SimulationSettings
        ``simulation:`` section (``time_step`` [s], ``hold_time`` [s], ...).
    tyre_file : pathlib.Path or None
        The tyre parameter file the table was characterised from; None for a ready table.
    table_tyre : vehicle.tyre.TableTyre
        The tyre the car drives on: the steady table's forces and relaxation lengths.
    table : xarray.Dataset
        That table as a Dataset (:func:`parrt.testrig.characterise`), for its diagrams.
    text : str
        The scenario as YAML text, for the output attributes.
    hash : str
        First 16 hex digits of the SHA-256 of ``text``.
    """

    name: str
    vehicle: VehicleParameters
    track: Track | None
    driver: DriverParameters
    settings: SimulationSettings
    tyre_file: Path | None
    table_tyre: TableTyre
    table: xr.Dataset
    text: str
    hash: str


@dataclass(frozen=True)
class GridOverride:
    """The ``grid:`` section of a wear run: the brush grid, where it differs from the tyre's.

    Attributes
    ----------
    pitch : float or None
        Circumferential pitch of the brushes [m]; None: the tyre's ``circumferential_pitch``.
    rows : int or None
        Lateral rows of brushes; None: the tyre's ``lateral_rows``.
    """

    pitch: float | None = None
    rows: int | None = None

    @property
    def overridden(self) -> bool:
        """Whether the section changes anything of the tyre's own grid."""
        return self.pitch is not None or self.rows is not None


@dataclass(frozen=True)
class BrushRun:
    """How a wear run's brush tyres are run on the car's hub histories.

    Attributes
    ----------
    tyre_file : pathlib.Path
        The brush tyre's parameter file: the run's ``tyre:``, else the drive scenario's.
    wheels : tuple of str
        The wheels mapped, some of ``LF, RF, LR, RR``, in the scenario's order.
    chunk : float
        [s] The brush tyres' outputs are means over chunks of this length.
    grid : GridOverride
        The brush grid.
    contact : str
        Contact update of the two-stage chain: ``transient`` (every step) or
        ``quasi_steady`` (:mod:`parrt.quasi_steady`).
    """

    tyre_file: Path
    wheels: tuple[str, ...]
    chunk: float
    grid: GridOverride
    contact: str


@dataclass(frozen=True)
class MileageSettings:
    """The ``mileage:`` section of a wear run (:mod:`scenarios.mileage_run`).

    Attributes
    ----------
    distance : float
        [m] Distance covered by repeating the lap.
    interval : float
        [m] Distance between updates of the worn profile, at least one lap.
    feedback : str
        Entry of :data:`wearmaps.mileage.PROFILE_FEEDBACK`.
    compare_without_feedback : bool
        Also the profile without feedback.
    refresh_tables : bool
        Re-drive the car every interval on the worn tyres' tables.
    file : pathlib.Path
        The scenario file, for errors found once the lap length is known.
    lines : Mapping of str to int or None
        Line of each key of the section in ``file`` (the section's own line for a key not
        given).
    """

    distance: float
    interval: float
    feedback: str
    compare_without_feedback: bool
    refresh_tables: bool
    file: Path
    lines: Mapping[str, int | None]


@dataclass(frozen=True)
class RunScenario:
    """A ``parrt run`` scenario read and validated, its drive scenario with it.

    Attributes
    ----------
    file : pathlib.Path
        The scenario file.
    name : str
        ``name:`` of the scenario, default the file's stem.
    drive : DriveInputs
        The drive scenario it names (``drive:``), read and validated.
    brush : BrushRun
        The brush tyres: tyre file, wheels, chunk, grid and contact update.
    coupling : str
        Entry of :data:`scenarios.run_modes.COUPLING`: ``two_stage`` or ``coupled``.
    mileage : MileageSettings or None
        The long mileage; None for one lap.
    text : str
        The scenario file's text, for the output attributes.
    hash : str
        First 16 hex digits of the SHA-256 of ``text``.
    """

    file: Path
    name: str
    drive: DriveInputs
    brush: BrushRun
    coupling: str
    mileage: MileageSettings | None
    text: str
    hash: str
