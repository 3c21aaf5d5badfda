"""Bad input: clear errors before the run, with file, key, line and what was expected."""

from __future__ import annotations

import re

import numpy as np
import pytest

from tests.vehicle.conftest import SCENARIO_FILE, VEHICLE_FILE, drive, straight_curve
from toolbox.inputs import InputError, load_yaml
from vehicle.driver import DriverParameters
from vehicle.feasibility import check
from vehicle.parameters import GROUPS, PARAMETERS, VehicleParameters, load_vehicle
from vehicle.path import sample
from vehicle.simulation import RunError, prepare


def _vehicle_file(tmp_path, old: str, new: str):
    text = VEHICLE_FILE.read_text()
    assert old in text
    path = tmp_path / "car.yaml"
    path.write_text(text.replace(old, new, 1))
    return path


def test_every_default_figure_is_documented():
    """Each value line of the default vehicle carries a comment with its source."""
    lines = VEHICLE_FILE.read_text().splitlines()
    data = load_yaml(VEHICLE_FILE)
    for group, parameters in GROUPS.items():
        for p in parameters:
            line = lines[data[group].lc.key(p.name)[0]]
            comment = line.split("#", 1)[1] if "#" in line else ""
            assert re.search(r"\b(spec|derived|estimate|standard)\b", comment), p.name


def test_declarations_have_units_bounds_and_sources():
    for p in PARAMETERS.values():
        assert p.unit and p.description and p.source and p.lower < p.upper


def test_unknown_vehicle_key_suggests_the_name(tmp_path):
    path = _vehicle_file(tmp_path, "  wheelbase: 2.70", "  wheelbse: 2.70")
    with pytest.raises(InputError) as err:
        load_vehicle(path)
    message = str(err.value)
    assert "geometry.wheelbse" in message and "wheelbase" in message
    assert f"{path}:" in message  # file and line


def test_missing_and_out_of_bound_vehicle_values(tmp_path):
    path = _vehicle_file(tmp_path, "  air_density: 1.20", "  air_density: 12.0")
    with pytest.raises(InputError, match=r"air_density.*outside its bounds"):
        load_vehicle(path)
    path = _vehicle_file(tmp_path, "  gravity: 9.81", "")
    with pytest.raises(InputError, match="environment.gravity"):
        load_vehicle(path)


def test_roll_stiffness_below_the_springs_is_rejected(tmp_path):
    path = _vehicle_file(tmp_path, "roll_stiffness_rear: 50000.0", "roll_stiffness_rear: 20000.0")
    with pytest.raises(InputError, match="less than the springs alone give"):
        load_vehicle(path)


def test_driver_values_are_all_required():
    data = dict(load_yaml(SCENARIO_FILE)["driver"])
    del data["preview_time"]
    with pytest.raises(InputError, match="driver.preview_time"):
        DriverParameters.from_dict(data)
    data = dict(load_yaml(SCENARIO_FILE)["driver"], preview_tme=0.5)
    with pytest.raises(InputError, match="did you mean"):
        DriverParameters.from_dict(data)


def test_a_radius_too_tight_for_the_speed_is_reported(vehicle, tyre):
    """90 km/h on 40 m asks 15.6 m/s^2: named before the run, with the acceleration."""
    path = sample(straight_curve(40.0, 25.0, 100.0), 0.5)
    path, findings, limits = prepare(path, vehicle, tyre, 0.95)
    lateral = [f for f in findings if f.kind == "lateral"]
    assert [f.section for f in lateral] == ["curve"]
    assert lateral[0].needed == pytest.approx(25.0**2 / 40.0, rel=0.01)
    assert 8.0 < lateral[0].available < 11.0
    assert "15.6" in lateral[0].message() and "curve" in lateral[0].message()
    # the driver plans the curve at what the car can do
    assert np.sqrt(path.target_v2).min() < 0.8 * 25.0
    assert check(path, vehicle, limits) == findings


def test_unknown_section_kind_lists_the_known_kinds(tmp_path):
    from tracks import load_track

    path = tmp_path / "track.yaml"
    path.write_text("name: t\nsections:\n  - {label: A, kind: hairpin, length: 10, "
                    "initial_speed: 1, final_speed: 2}\n")
    with pytest.raises(InputError) as err:
        load_track(path)
    for kind in ("straight", "curve", "double_lane_change"):
        assert kind in str(err.value)


def test_driver_leaving_the_path_stops_the_run(vehicle, tyre, driver, settings, handling):
    """A driver who ignores the car's understeer on a tight fast curve drifts out."""
    track = straight_curve(60.0, 22.0, 150.0)
    with pytest.raises(RunError) as err:
        drive(track, vehicle, tyre, driver, settings, handling, handling_knowledge=0.0,
              curvature_preview_time=0.0, yaw_damping=0.0, preview_time=1.5,
              path_error_limit=0.5)
    assert err.value.section in ("lead", "curve")  # cutting into the curve it saw coming
    assert f"in section {err.value.section}" in str(err.value)
    assert 0.0 < err.value.time < 10.0
    assert "left the path" in str(err.value) and "path_error_limit" in str(err.value)
    assert isinstance(err.value, FloatingPointError)  # exit code 3 from the command line


def test_vehicle_replace_revalidates(vehicle):
    with pytest.raises(InputError):
        vehicle.replace(mass=-1.0)
    assert isinstance(vehicle.replace(mass=1500.0), VehicleParameters)


def test_output_step_must_be_a_multiple_of_the_time_step():
    from vehicle.driver import SimulationSettings

    data = dict(load_yaml(SCENARIO_FILE)["simulation"], output_step=0.0025, time_step=0.001)
    with pytest.raises(InputError, match="whole multiple"):
        SimulationSettings.from_dict(data)
