"""Fixtures of the recording tests: small CSV tables written by hand."""

from __future__ import annotations

from pathlib import Path

import pytest


@pytest.fixture
def write_csv(tmp_path: Path):
    """Write ``lines`` (strings) as a CSV file and return its path."""

    def write(lines: list[str], name: str = "run.csv") -> Path:
        path = tmp_path / name
        path.write_text("\n".join(lines) + "\n", encoding="utf-8")
        return path

    return write


@pytest.fixture(scope="session")
def car():
    """The default car on the synthetic test table (tests/vehicle/synthetic_table.py)."""
    from diagnose.replay import Car
    from tests.vehicle.synthetic_table import make_table
    from toolbox.inputs import load_yaml
    from vehicle.driver import DriverParameters, SimulationSettings
    from vehicle.parameters import load_vehicle
    from vehicle.tyre import TableTyre

    root = Path(__file__).resolve().parents[2]
    scenario = load_yaml(root / "scenarios" / "vehicles" / "ideal_track_drive.yaml")
    return Car(load_vehicle(root / "scenarios" / "vehicles" / "peugeot_406_hdi_loaded.yaml"),
               TableTyre.from_dataset(make_table(), source="synthetic test table"),
               DriverParameters.from_dict(scenario["driver"]),
               # a 2 ms step (the scenario's is 1 ms) halves the tests' replays; recordings
               # and replays here are made on the same step
               SimulationSettings.from_dict({**scenario["simulation"], "time_step": 0.002,
                                             "output_step": 0.01}))
