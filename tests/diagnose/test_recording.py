"""Recording: netCDF round trip, SI on load, accessors checked against hand values."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import xarray as xr

from diagnose import Recording, load_recording
from tests.diagnose.datasets import vehicle_dataset
from toolbox.inputs import InputError


def test_round_trip_netcdf_keeps_values_and_cf_attributes(tmp_path):
    path = tmp_path / "in.nc"
    vehicle_dataset().to_netcdf(path)
    first = load_recording(path)
    # the file's km/h, g and kN arrive in SI
    assert np.allclose(first.channel("vx"), 25.0)
    assert np.allclose(first.channel("ax"), 0.1 * 9.80665)
    assert np.allclose(first.channel("Fz"), 4000.0)
    out = first.to_netcdf(tmp_path / "out.nc")
    second = load_recording(out)
    for name in ("time", "vx", "ax", "Fz"):
        assert np.array_equal(second.channel(name), first.channel(name))
    raw = xr.open_dataset(out, decode_times=False)
    assert raw.attrs["Conventions"] == "CF-1.10"
    for name in raw.variables:
        if name != "wheel":
            assert raw[name].attrs["units"], name
        assert raw[name].attrs["long_name"], name
    assert raw["vx"].attrs["units"] == "m/s" and raw["Fz"].attrs["units"] == "N"
    raw.close()
    assert second.wheels == ("LF", "RR")


def test_wheel_first_dims_are_transposed_and_channel_selects_one_wheel():
    ds = vehicle_dataset(n=4)
    fz = np.array([[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0]])  # (wheel, time) [kN]
    ds["Fz"] = (("wheel", "time"), fz, {"units": "kN"})
    recording = Recording(ds, source="w.nc")
    assert recording.channel("Fz").shape == (4, 2)
    assert np.array_equal(recording.channel("Fz", wheel="RR"), [5000.0, 6000.0, 7000.0, 8000.0])
    with pytest.raises(InputError, match="no wheel 'RF'"):
        recording.channel("Fz", wheel="RF")


def test_channel_arrays_are_read_only():
    recording = Recording(vehicle_dataset(n=4), source="w.nc")
    with pytest.raises(ValueError, match="read-only"):
        recording.channel("vx")[0] = 1.0


def test_duration_and_distance_from_speed():
    # 25 m/s for 249 intervals of 0.04 s: 9.96 s and 249 m
    recording = Recording(vehicle_dataset(), source="w.nc")
    assert recording.duration == pytest.approx(9.96)
    assert recording.distance == pytest.approx(249.0)
    assert recording.has("vx") and not recording.has("vy")
    with pytest.raises(InputError, match="no channel 'vy'"):
        recording.channel("vy")


def test_distance_uses_side_slip_speed():
    ds = vehicle_dataset(n=11, step=0.1)
    ds["vx"] = ("time", np.full(11, 3.0), {"units": "m/s"})
    ds["vy"] = ("time", np.full(11, 4.0), {"units": "m/s"})
    assert Recording(ds).distance == pytest.approx(5.0)  # |(3, 4)| m/s over 1 s


def test_distance_from_position_on_a_circle():
    # a quarter circle of radius 50 m sampled finely: length pi R / 2 (chord error ~ 1e-6)
    angle = np.linspace(0.0, math.pi / 2, 2001)
    ds = xr.Dataset({"position_x": ("time", 50 * np.cos(angle), {"units": "m"}),
                     "position_y": ("time", 50 * np.sin(angle), {"units": "m"})},
                    coords={"time": ("time", np.arange(angle.size) * 0.01, {"units": "s"})})
    assert Recording(ds).distance == pytest.approx(25 * math.pi, rel=1e-6)


def test_steer_from_hand_wheel_and_ratio():
    ds = vehicle_dataset(n=3)
    ds["steer_hand"] = ("time", [0.0, 90.0, 180.0], {"units": "deg"})
    ds.attrs["steering_ratio"] = 18.0
    recording = Recording(ds)
    assert recording.has("steer")
    assert np.allclose(recording.channel("steer"), np.deg2rad([0.0, 5.0, 10.0]))


def test_wear_only_recording_derives_mass_loss_from_rate():
    ds = xr.Dataset(
        {"mass_loss_rate": (("cycle", "wheel"), [[150.0, 90.0], [120.0, 60.0]],
                            {"units": "mg/km"})},
        coords={"cycle": ("cycle", ["urban", "motorway"]),
                "cycle_track": ("cycle", ["urban.yaml", "motorway.yaml"]),
                "cycle_distance": ("cycle", [12.0, 80.0], {"units": "km"}),
                "wheel": ("wheel", ["LF", "LR"])})
    recording = Recording(ds, source="wear.nc")
    assert recording.duration is None
    assert recording.distance == pytest.approx(92000.0)
    # 150 mg/km over 12 km = 1.8 g; 60 mg/km over 80 km = 4.8 g
    mass = recording.channel("mass_loss")
    assert mass[0, 0] == pytest.approx(1.8e-3) and mass[1, 1] == pytest.approx(4.8e-3)


def test_tread_depth_across_the_width_at_checkpoints(tmp_path):
    depth = np.array([[[8.0, 8.1, 8.0]], [[7.2, 7.6, 7.0]]])  # (checkpoint, wheel, y) [mm]
    ds = xr.Dataset({"tread_depth": (("checkpoint", "wheel", "y"), depth, {"units": "mm"})},
                    coords={"odometer": ("checkpoint", [0.0, 5000.0], {"units": "km"}),
                            "wheel": ("wheel", ["RF"]),
                            "y": ("y", [-60.0, 0.0, 60.0], {"units": "mm"})})
    path = tmp_path / "depth.nc"
    Recording(ds).to_netcdf(path)
    recording = load_recording(path)
    assert recording.distance == pytest.approx(5.0e6)
    assert np.allclose(recording.channel("tread_depth")[1, 0], [0.0072, 0.0076, 0.0070])
    assert np.allclose(recording.channel("y"), [-0.06, 0.0, 0.06])


def test_no_warning_for_a_clean_recording():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert Recording(vehicle_dataset()).notes == ()


def test_cf_time_with_a_reference_date_is_read_as_seconds(tmp_path):
    ds = vehicle_dataset(n=3)
    ds["time"] = ("time", [10.0, 10.5, 11.0], {"units": "seconds since 2024-05-01 10:00:00"})
    path = tmp_path / "since.nc"
    ds.to_netcdf(path)
    recording = load_recording(path)
    assert np.array_equal(recording.channel("time"), [10.0, 10.5, 11.0])
    assert recording.duration == 1.0


def test_wheel_selection_errors():
    ds = vehicle_dataset(n=3)
    ds["Fx"] = (("time", "wheel"), [[1.0, np.nan]] * 3, {"units": "kN", "wheels_recorded": "LF"})
    recording = Recording(ds, source="car.nc")
    assert recording.wheels_of("Fx") == ("LF",) and recording.wheels_of("Fz") == ("LF", "RR")
    with pytest.raises(InputError, match="no wheel 'RR' for channel 'Fx'"):
        recording.channel("Fx", wheel="RR")
    with pytest.raises(InputError, match="channel 'vx' is not a wheel channel"):
        recording.channel("vx", wheel="LF")
