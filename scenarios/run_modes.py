"""How the car and the brush tyres are run over one lap: the coupling modes of a wear run.

Each mode is an entry of :data:`COUPLING` and returns a :class:`LapRun`; the two-stage chain
replays the car's hub histories on the brush tyres in a :class:`WheelPool` of worker
processes, which a long mileage (:mod:`scenarios.mileage_run`) keeps for its intervals.
Orchestration only; :mod:`scenarios.pipeline` runs the scenario around them.
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from parrt.parameters import load_tyre
from parrt.processes import worker_pool
from scenarios.contacts import CONTACT
from toolbox.registry import Registry

if TYPE_CHECKING:  # annotations only: `parrt check` reads this module without xarray
    import xarray as xr

    from parrt.parameters import TyreParameters
    from scenarios.schema import BrushRun, DriveScenario

Progress = Callable[[str, int, int], None]


@dataclass
class LapRun:
    """One lap of the car with the brush tyres of the wheels asked for.

    Attributes
    ----------
    vehicle_run : xarray.Dataset
        The car's run (:func:`vehicle.datasets.to_dataset`), hub histories of all four wheels.
    tyre_runs : list of xarray.Dataset
        Chunk means of each wheel's brush tyre (:func:`parrt.simulate.history_dataset`).
    wear_mass : numpy.ndarray
        Lost mass per brush [kg], ``(wheel, theta, y)``.
    summary : dict
        ``lap_time_s``, ``nominal_lap_time_s``, ``sections_not_drivable`` and what the mode
        adds.
    """

    vehicle_run: xr.Dataset
    tyre_runs: list[xr.Dataset]
    wear_mass: np.ndarray
    summary: dict[str, Any]


class _Mode:
    """A coupling mode: how the car and the brush tyres are run over the lap.

    ``run(brush, drive, tyre, pool, progress)`` takes the run's
    :class:`scenarios.schema.BrushRun`, the :class:`scenarios.schema.DriveScenario`, the brush
    tyre's parameters (the coupled mode runs them in the car's loop; the two-stage chain
    loads ``brush.tyre_file`` in each worker), the :class:`WheelPool` and a progress callback,
    and returns a :class:`LapRun`.
    """

    def __init__(self, run: Callable[..., LapRun], replays: bool, doc: str) -> None:
        self.run = run
        self.replays = replays  # whether the brush tyre replays hub histories (mileage needs it)
        self.__doc__ = doc


COUPLING: Registry[_Mode] = Registry("coupling mode")


def _wheel_job(tyre_file: str, history, chunk: float, pitch: float | None, rows: int | None,
               worn_depth: np.ndarray | None, contact: str = "transient"):
    """One wheel's brush-tyre run on a hub history (in a worker process): its chunk Dataset
    and its lost mass per brush [kg]; ``worn_depth`` [m] per row, None for a new tyre;
    ``contact`` an entry of :data:`scenarios.contacts.CONTACT`."""
    from parrt.model import TyreModel

    model = TyreModel(load_tyre(tyre_file), pitch=pitch, rows=rows, worn_depth=worn_depth)
    run, state = CONTACT.get(contact).function()(model, history, chunk=chunk)
    return run, state.wear_mass


class WheelPool:
    """Runs :func:`_wheel_job` s in up to ``workers`` processes (here, with one), kept for the
    whole wear run so a long mileage does not start processes every interval.

    On an error or an interrupt the queued jobs are cancelled and running ones not waited for
    (a wheel's lap takes minutes).
    """

    def __init__(self, workers: int, n_wheels: int) -> None:
        self.workers = max(1, min(int(workers), n_wheels))
        self._pool: ProcessPoolExecutor | None = None

    def __enter__(self) -> WheelPool:
        if self.workers > 1:
            self._pool = worker_pool(self.workers)
        return self

    def __exit__(self, kind, error, trace) -> None:
        if self._pool is not None:
            if error is None:
                self._pool.shutdown()
            else:
                self._pool.shutdown(wait=False, cancel_futures=True)

    def run(self, jobs: list[tuple], progress: Progress | None = None,
            stage: str = "tyres") -> list[tuple[xr.Dataset, np.ndarray]]:
        """Outcomes of the jobs, in their order."""
        outcomes = []
        if self._pool is None:
            for done, job in enumerate(jobs, start=1):
                outcomes.append(_wheel_job(*job))
                if progress:
                    progress(stage, done, len(jobs))
            return outcomes
        futures = [self._pool.submit(_wheel_job, *job) for job in jobs]
        for done, future in enumerate(futures, start=1):
            outcomes.append(future.result())
            if progress:
                progress(stage, done, len(jobs))
        return outcomes


def _two_stage(brush: BrushRun, drive: DriveScenario, tyre: TyreParameters | None,
               pool: WheelPool, progress: Progress | None) -> LapRun:
    from parrt.simulate import HubHistory
    from scenarios.drive_command import run_drive

    if progress:
        progress("vehicle", 0, 1)
    vehicle_run, _, summary = run_drive(drive)
    if progress:
        progress("vehicle", 1, 1)
        progress("tyres", 0, len(brush.wheels))
    jobs = [(str(brush.tyre_file), HubHistory.from_vehicle_run(vehicle_run, wheel),
             brush.chunk, brush.grid.pitch, brush.grid.rows, None, brush.contact)
            for wheel in brush.wheels]
    outcomes = pool.run(jobs, progress)
    return LapRun(vehicle_run, [o[0] for o in outcomes], np.stack([o[1] for o in outcomes]),
                  {**summary, "coupling": "two_stage"})


def _coupled(brush: BrushRun, drive: DriveScenario, tyre: TyreParameters | None,
             pool: WheelPool, progress: Progress | None) -> LapRun:
    from scenarios.coupled import run_coupled

    # the wheel workers' cores become threads of the one process: the tyres of a step share
    # them (the same result)
    run = run_coupled(drive, tyre, brush.wheels, brush.chunk, pitch=brush.grid.pitch,
                      rows=brush.grid.rows, progress=progress, threads=pool.workers,
                      contact=brush.contact)
    return LapRun(run.vehicle_run, run.tyre_runs, np.stack([s.wear_mass for s in run.states]),
                  {**run.summary, "coupling": "coupled"})


COUPLING.register("two_stage")(_Mode(
    _two_stage, True,
    "Seed 002's chain (section 6.1): the car on table tyres, then each wheel's hub history "
    "on the brush tyre (the wheels in parallel processes)."))
COUPLING.register("coupled")(_Mode(
    _coupled, False,
    "The four brush tyres inside the vehicle loop: the car drives on their forces "
    "(scenarios.coupled, docs/vehicle.md), one process, the tyres of a step on its threads."))
