"""The diagnosis end to end on short generated recordings: a concealed effect is named with its
value and place, a recording of the nominal physics is called consistent, and an effect the
catalogue lacks (a sensor gain, a sensor delay) is called unexplained, with what it follows.

The recordings are short and the catalogue is narrowed so that each test runs in seconds;
``benchmarks/concealed_effects.py`` runs the whole catalogue on 40 recordings."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import xarray as xr

from diagnose.diagnosis import diagnose
from diagnose.recording import Recording
from diagnose.synthetic import generate
from tracks import Section, Track
from vehicle.effects import AppliedEffect

NARROW = ["toe_misalignment", "road_grade", "tyre_growth"]


def _track() -> Track:
    return Track("short route", (
        Section("A", "straight", 120.0, 16.0, 22.0),
        Section("B", "curve", 150.0, 22.0, 22.0, radius=110.0, direction=1),
        Section("C", "straight", 150.0, 22.0, 22.0),
        Section("D", "curve", 120.0, 22.0, 20.0, radius=90.0, direction=-1),
        Section("E", "straight", 100.0, 20.0, 20.0),
        Section("F", "straight", 85.0, 20.0, 0.0)), transition_length=20.0)


def _record(car, concealed, seed, track: Track | None = None):
    rng = np.random.default_rng(seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return generate(car, rng, None, noise=0.02, track=track or _track(), with_vy=False,
                        concealed=concealed)


def test_a_misaligned_wheel_is_named_with_its_toe(car):
    rec, truth = _record(car, AppliedEffect("toe_misalignment", {"toe_offset": 0.005},
                                            option="LR"), 11)
    d = diagnose(rec, car, effects=NARROW)
    assert d.outcome == "explained" and d.mechanism == "toe_misalignment"
    (key, value), = d.parameters.items()
    # a toe-in of one rear wheel and a toe-out of the other front wheel steer the car alike;
    # the size is what the residual fixes
    assert abs(value["value"]) == pytest.approx(0.005, rel=0.35)
    assert d.heldout_error_after < 0.5 * d.heldout_error_before


def test_a_grade_is_named_where_it_climbs(car):
    rec, truth = _record(car, AppliedEffect("road_grade", {"grade": 0.06}, (2,)), 12)
    d = diagnose(rec, car, effects=NARROW)
    assert d.mechanism == "road_grade"
    (key, value), = [(k, v) for k, v in d.parameters.items() if abs(v["value"]) > 0.02]
    assert value["value"] == pytest.approx(0.06, rel=0.25)
    start = sum(s.length for s in _track().sections[:2])  # section C, on the path [m]
    assert value["s_from_m"] < start + 150.0 and value["s_to_m"] > start


def test_the_nominal_physics_is_consistent(car):
    rec, _ = _record(car, None, 13)
    d = diagnose(rec, car, effects=NARROW)
    assert d.outcome == "consistent" and d.mechanism is None


def _with(rec: Recording, change) -> Recording:
    ds = rec.dataset.copy(deep=True)
    change(ds)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return Recording(ds, source="modified recording")


def test_a_sensor_gain_is_not_forced_into_a_mechanism(car):
    rec, _ = _record(car, None, 14)

    def gain(ds: xr.Dataset) -> None:
        ds["ay"] = ds["ay"] * 1.12

    d = diagnose(_with(rec, gain), car, effects=NARROW)
    assert d.mechanism is None and d.outcome == "unexplained"
    assert "ay" in d.mismatching
    assert any(t["series"] == "ay" for t in d.features)


def test_a_sensor_delay_is_not_forced_into_a_mechanism(car):
    rec, _ = _record(car, None, 15)

    def delay(ds: xr.Dataset) -> None:
        t = ds["time"].values
        ds["yaw_rate"] = ("time", np.interp(t - 0.15, t, ds["yaw_rate"].values),
                          ds["yaw_rate"].attrs)

    d = diagnose(_with(rec, delay), car, effects=NARROW)
    assert d.mechanism is None and d.outcome == "unexplained"
    assert "yaw_rate" in d.mismatching
    assert any(t["series"] == "yaw_rate" and "d(" in t["feature"] for t in d.features)


def test_an_effect_outside_the_catalogue_is_not_forced_into_it(car):
    """A grade concealed, and the catalogue without grades: no other effect takes its place."""
    rec, _ = _record(car, AppliedEffect("road_grade", {"grade": 0.06}, (2,)), 16)
    d = diagnose(rec, car, effects=["toe_misalignment", "tyre_growth"])
    assert d.mechanism is None and d.outcome == "unexplained"
    assert {"pedal_force", "ax"} & set(d.mismatching)


def _subset(rec: Recording, keep: list[str], every: int) -> Recording:
    ds = rec.dataset[keep].isel(time=slice(None, None, every))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return Recording(ds, source="partial log")


def test_a_log_with_some_channels_at_25_hz_is_diagnosed(car):
    """A race-car style log without pedals or wheel speeds, at 25 Hz: replayed on steer and
    speed, the misaligned wheel still found."""
    rec, _ = _record(car, AppliedEffect("toe_misalignment", {"toe_offset": 0.006},
                                        option="RF"), 17)
    partial = _subset(rec, ["position_x", "position_y", "vx", "ax", "ay", "yaw_rate",
                            "steer"], 2)
    d = diagnose(partial, car, effects=["toe_misalignment", "road_bank"])
    assert d.replay.mode == "inputs" and "pedal_force" not in d.comparison.keys
    assert d.mechanism == "toe_misalignment"


def test_a_log_without_steer_is_replayed_on_its_path(car):
    rec, _ = _record(car, None, 18)
    partial = _subset(rec, ["position_x", "position_y", "vx", "ay", "yaw_rate",
                            "wheel_speed"], 1)
    d = diagnose(partial, car, effects=["tyre_growth"])
    assert d.replay.mode == "path"
    assert d.outcome in ("consistent", "unexplained", "explained")
    assert np.isfinite(d.heldout_error_before)


def _wide_track() -> Track:
    """Speeds from 12 to 30 m/s: enough spread for a force linear in speed to differ from a
    constant plus a square of the speed."""
    return Track("wide route", (
        Section("A", "straight", 220.0, 12.0, 30.0),
        Section("B", "curve", 200.0, 30.0, 30.0, radius=300.0, direction=1),
        Section("C", "straight", 200.0, 30.0, 14.0),
        Section("D", "curve", 110.0, 14.0, 14.0, radius=70.0, direction=-1),
        Section("E", "straight", 220.0, 14.0, 30.0),
        Section("F", "straight", 160.0, 30.0, 0.0)), transition_length=20.0)


def test_a_resistance_the_calibration_took_up_is_given_back(car):
    """A rolling resistance rising with speed, f_r (1 + k v) with k = 0.05 s/m (Gillespie's
    0.01 (1 + V / 160 km/h) is k = 0.0225; 0.05 a worn or soft tyre): over the route's speeds
    f_r k v is nearly a constant plus a square of the speed, so the free calibration takes it up
    with the rolling resistance and the drag, further from the file than the file's uncertainty
    allows (chi-square, 5 degrees of freedom, 1 %). Kept within the file's uncertainty, the
    resistance shows and is named. (Its size is shared with the rolling-resistance factor
    where the fitting blocks hold few fast samples; the benchmark measures it.)"""
    rec, _ = _record(car, AppliedEffect("rolling_resistance_speed", {"speed_coefficient": 0.05}),
                     21, track=_wide_track())
    d = diagnose(rec, car, effects=["rolling_resistance_speed", "aero_downforce", "road_grade"])
    assert d.strained and {"drag_area", "rolling_resistance"} & set(d.strained)
    assert d.mechanism == "rolling_resistance_speed"
    assert d.heldout_error_after < 0.5 * d.heldout_error_before
    (value,) = d.parameters.values()
    assert value["value"] > 0.0
    # within the file's uncertainty: 2 x 10 % on the drag area
    assert abs(d.calibration.factors["drag_area"] - 1.0) <= 0.2 + 1e-9
