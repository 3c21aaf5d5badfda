"""Unit conversions against hand conversions, and the schema's declarations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from diagnose.channels import WHEELS, all_channels, spec
from diagnose.units import SI_UNIT, UNITS, to_si
from toolbox.inputs import InputError


@pytest.mark.parametrize(("value", "unit", "quantity", "expected"), [
    (90.0, "km/h", "speed", 25.0),                      # 90 000 m / 3600 s
    (60.0, "mph", "speed", 26.8224),                    # 60 * 1609.344 m / 3600 s
    (0.5, "g", "acceleration", 4.903325),               # 0.5 * 9.80665 m/s2
    (180.0, "deg", "angle", math.pi),
    (3000.0, "rpm", "angular_velocity", 100 * math.pi),  # 3000 * 2 pi / 60
    (90.0, "deg/s", "angular_velocity", math.pi / 2),
    (4.5, "kN", "force", 4500.0),
    (2.4, "bar", "pressure", 240000.0),
    (240.0, "kPa", "pressure", 240000.0),
    (32.0, "psi", "pressure", 32 * 0.45359237 * 9.80665 / 0.0254**2),  # lbf / in2
    (25.0, "degC", "temperature", 298.15),
    (212.0, "degF", "temperature", 373.15),             # water boils
    (8.0, "mm", "length", 0.008),
    (12.0, "km", "length", 12000.0),
    (150.0, "mg/km", "mass_per_length", 1.5e-7),        # 150e-6 kg / 1000 m
    (2.5, "g", "mass", 0.0025),
    (30.0, "%", "fraction", 0.3),
    (250.0, "ms", "time", 0.25),
])
def test_conversion_matches_hand_value(value, unit, quantity, expected):
    si = to_si(np.array([value]), unit, quantity, file="f.csv", channel="c")
    assert si[0] == pytest.approx(expected, rel=1e-12)


def test_cf_time_with_reference_counts_seconds():
    si = to_si(np.array([1.5]), "seconds since 2024-05-01 10:00:00", "time", file="f.nc",
               channel="time")
    assert si[0] == 1.5


def test_unknown_unit_names_column_and_accepted_units():
    with pytest.raises(InputError) as err:
        to_si(np.ones(2), "kph", "speed", file="run.csv", channel="vx", column="v_x")
    message = str(err.value)
    assert "run.csv" in message and "'v_x'" in message and "'vx'" in message
    for accepted in ("m/s", "km/h", "mph"):
        assert accepted in message


def test_every_channel_is_declared_completely():
    for channel in all_channels():
        assert channel.long_name and channel.sign and channel.range_reason, channel.name
        low, high = channel.valid_range
        assert low < high, channel.name
        if channel.quantity is not None:
            assert channel.unit == SI_UNIT[channel.quantity]
            assert channel.quantity in UNITS


def test_si_units_are_the_udunits_spellings_cf_expects():
    expected = {"vx": "m/s", "ax": "m/s2", "yaw_rate": "rad/s", "Fz": "N", "Mz": "N m",
                "inflation_pressure": "Pa", "tread_temperature": "K", "tread_depth": "m",
                "mass_loss": "kg", "mass_loss_rate": "kg/m", "slip_ratio": "1", "time": "s"}
    for name, unit in expected.items():
        assert spec(name).unit == unit


def test_wheel_channels_sit_on_time_and_wheel():
    for name in ("Fx", "Fy", "Fz", "Mz", "slip_angle", "slip_ratio", "camber",
                 "tread_temperature", "inflation_pressure", "wheel_speed"):
        assert spec(name).dims == ("time", "wheel")
    assert spec("tread_depth").dims == ("checkpoint", "wheel", "y")
    assert spec("mass_loss").dims == ("cycle", "wheel")
    assert WHEELS == ("LF", "RF", "LR", "RR")


def test_unknown_channel_suggests_the_near_miss():
    with pytest.raises(InputError) as err:
        spec("yawrate", file="run.nc", key="yawrate")
    assert "yaw_rate" in err.value.suggestions


def test_docs_hold_the_schema_tables_of_the_registry():
    from pathlib import Path

    from diagnose.channels import schema_markdown

    docs = (Path(__file__).parents[2] / "docs" / "recordings.md").read_text(encoding="utf-8")
    assert schema_markdown() in docs
