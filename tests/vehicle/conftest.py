"""Shared fixtures: a synthetic tyre table, the default car, driver and run settings, tracks."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tests.vehicle.synthetic_table import make_table
from toolbox.inputs import load_yaml
from tracks import Section, Track, load_track
from vehicle.driver import DriverParameters, SimulationSettings
from vehicle.parameters import load_vehicle
from vehicle.path import sample
from vehicle.simulation import handling_curve, prepare, run
from vehicle.tyre import TableTyre

ROOT = Path(__file__).resolve().parents[2]
VEHICLE_FILE = ROOT / "scenarios" / "vehicles" / "peugeot_406_hdi_loaded.yaml"
SCENARIO_FILE = ROOT / "scenarios" / "vehicles" / "ideal_track_drive.yaml"
IDEAL_TRACK = ROOT / "scenarios" / "tracks" / "ideal_track.yaml"
KMH = 1.0 / 3.6


@pytest.fixture(scope="session")
def table_ds():
    return make_table()


@pytest.fixture(scope="session")
def tyre(table_ds):
    return TableTyre.from_dataset(table_ds, source="synthetic test table")


@pytest.fixture(scope="session")
def vehicle():
    return load_vehicle(VEHICLE_FILE)


@pytest.fixture(scope="session")
def scenario():
    return load_yaml(SCENARIO_FILE)


@pytest.fixture(scope="session")
def driver(scenario):
    return DriverParameters.from_dict(scenario["driver"], file=SCENARIO_FILE)


@pytest.fixture(scope="session")
def settings(scenario):
    return SimulationSettings.from_dict(scenario["simulation"], file=SCENARIO_FILE)


@pytest.fixture(scope="session")
def handling(vehicle, tyre):
    return handling_curve(vehicle, tyre)


def straight_curve(radius: float, speed: float, curve_length: float, *,
                   final_speed: float | None = None, lead: float = 60.0,
                   stop: float = 60.0) -> Track:
    """Straight at ``speed`` [m/s], a left curve (``speed`` to ``final_speed``), a stop."""
    end = speed if final_speed is None else final_speed
    return Track("test", (
        Section("lead", "straight", lead, speed, speed),
        Section("curve", "curve", curve_length, speed, end, radius=radius, direction=1),
        Section("stop", "straight", stop, end, 0.0)))


def drive(track, vehicle, tyre, driver, settings, handling, **changes):
    """Prepare and run a track; returns the run."""
    path = sample(track, 0.5)
    path, findings, _ = prepare(path, vehicle, tyre, driver["planning_margin"])
    if changes:
        driver = driver.replace(**changes)
    return run(path, vehicle, tyre, driver, settings, findings=findings, handling=handling)


@pytest.fixture(scope="session")
def ideal_run(vehicle, tyre, driver, settings, handling):
    """The default car over the ideal track (about 0.3 s once compiled)."""
    return drive(load_track(IDEAL_TRACK), vehicle, tyre, driver, settings, handling)


def in_section(run, label: str) -> np.ndarray:
    """Mask of the recorded rows inside a section."""
    bounds = {lab: (a, b) for lab, a, b in run.path.bounds}
    s0, s1 = bounds[label]
    from vehicle import kernels as vk

    s = run.record[:, vk.C_S]
    return (s >= s0) & (s < s1)
