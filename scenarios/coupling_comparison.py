"""Coupled mode against the two-stage chain on the same inputs (``docs/vehicle.md``, coupled
mode: the test).

:func:`run_two_stage` drives the car of a drive scenario on its table tyres and then replays
each wheel's hub history on the brush tyre (:func:`parrt.simulate.simulate_history`), returning
what :func:`scenarios.coupled.run_coupled` returns; :func:`agreement` puts the two side by
side, wheel by wheel.
"""

from __future__ import annotations

import time as _time
from collections.abc import Callable, Sequence

import numpy as np

from parrt.model import TyreModel
from parrt.parameters import TyreParameters
from parrt.simulate import HubHistory
from scenarios.coupled import PipelineRun, check_wheels, prepared_path
from scenarios.schema import DriveScenario


def run_two_stage(drive: DriveScenario, tyre: TyreParameters, wheels: Sequence[str],
                  chunk: float, *, until: float | None = None, pitch: float | None = None,
                  rows: int | None = None,
                  progress: Callable[[str, int, int], None] | None = None,
                  echo: Callable[[str], None] | None = None) -> PipelineRun:
    """The two-stage chain on the same inputs, for comparison with
    :func:`scenarios.coupled.run_coupled`: the car on table tyres, then each wheel's hub history (up
    to ``until`` [s]) on the brush tyre (:func:`parrt.simulate.simulate_history`, Fx tracked), one
    wheel after the other on this core. Parameters as :func:`scenarios.coupled.run_coupled`."""
    from parrt import __version__
    from parrt.simulate import simulate_history
    from vehicle.datasets import to_dataset
    from vehicle.simulation import run

    check_wheels(wheels)
    path, findings = prepared_path(drive, echo)
    start = _time.perf_counter()
    car_run = run(path, drive.vehicle, drive.table_tyre, drive.driver, drive.settings,
                  findings=findings)
    vehicle_run = to_dataset(car_run, scenario=drive.text, scenario_hash=drive.hash,
                             version=__version__)
    if until is not None:
        vehicle_run = vehicle_run.sel(time=slice(None, until + 1e-9))
    tyre_runs, states = [], []
    for k, wheel in enumerate(wheels):
        model = TyreModel(tyre, pitch=pitch, rows=rows)
        history = HubHistory.from_vehicle_run(vehicle_run, wheel)
        data, state = simulate_history(model, history, chunk=chunk)
        tyre_runs.append(data)
        states.append(state)
        if progress is not None:
            progress("tyres", k + 1, len(wheels))
    wall = _time.perf_counter() - start
    simulated = float(vehicle_run["time"].values[-1] - vehicle_run["time"].values[0])
    summary = {
        "lap_time_s": round(car_run.lap_time, 2),
        "nominal_lap_time_s": round(path.nominal_lap_time, 2),
        "sections_not_drivable": [f.section for f in findings],
        "real_time_factor": simulated / wall,
        "wall_s": wall,
        "simulated_s": simulated,
    }
    return PipelineRun(vehicle_run, tyre_runs, states, summary)


def agreement(coupled: PipelineRun, two_stage: PipelineRun,
              wheels: Sequence[str]) -> dict[str, dict[str, float]]:
    """Coupled against two-stage, per wheel: ratios of the lost mass and of the RMS of the
    brush tyre's Fx and Fy (its chunk means over each run), and of the RMS hub forces of the
    two vehicle runs (the brush tyres' against the table's).

    Returns ``{wheel: {"mass": m_c / m_t, "rms_fx": ..., "rms_fy": ..., "vehicle_rms_fx":
    ..., "vehicle_rms_fy": ..., "mass_coupled_kg": ..., "mass_two_stage_kg": ...}}``.
    """
    def rms(values: np.ndarray) -> float:
        return float(np.sqrt(np.mean(np.square(values))))

    out = {}
    for k, wheel in enumerate(wheels):
        mass_c = float(coupled.states[k].wear_mass.sum())
        mass_t = float(two_stage.states[k].wear_mass.sum())
        a, b = coupled.tyre_runs[k], two_stage.tyre_runs[k]
        va = coupled.vehicle_run.sel(wheel=wheel)
        vb = two_stage.vehicle_run.sel(wheel=wheel)
        out[wheel] = {
            "mass": mass_c / mass_t if mass_t > 0.0 else float("nan"),
            "rms_fx": rms(a["Fx"].values) / rms(b["Fx"].values),
            "rms_fy": rms(a["Fy"].values) / rms(b["Fy"].values),
            "vehicle_rms_fx": rms(va["Fx"].values) / rms(vb["Fx"].values),
            "vehicle_rms_fy": rms(va["Fy"].values) / rms(vb["Fy"].values),
            "mass_coupled_kg": mass_c,
            "mass_two_stage_kg": mass_t,
        }
    return out


