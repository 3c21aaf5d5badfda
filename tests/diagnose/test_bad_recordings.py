"""Bad recordings: each gives an InputError naming the file and channel (and column, line),
or is masked with a warning saying how much was dropped."""

from __future__ import annotations

import sys

import numpy as np
import pytest
import xarray as xr

from diagnose import MAX_NAN_FRACTION, Recording, RecordingWarning, load_recording
from tests.diagnose.datasets import vehicle_dataset
from toolbox.inputs import InputError

MAP = {"time": {"column": "t", "unit": "s"}, "vx": {"column": "v_x", "unit": "km/h"}}


def csv_lines(times, speeds, header="t,v_x"):
    return [header] + [f"{t},{v}" for t, v in zip(times, speeds, strict=True)]


def error_of(*args, **kwargs) -> str:
    with pytest.raises(InputError) as err:
        load_recording(*args, **kwargs)
    return str(err.value)


# --- time -----------------------------------------------------------------------------------
def test_missing_time_in_column_map(write_csv):
    path = write_csv(csv_lines([0, 1], [90, 90]))
    message = error_of(path, {"vx": MAP["vx"]})
    assert message.startswith(f"{path}: key 'time': missing time")


def test_missing_time_in_netcdf(tmp_path):
    path = tmp_path / "no_time.nc"
    vehicle_dataset().drop_vars("time").to_netcdf(path)
    message = error_of(path)
    assert message.startswith(f"{path}: key 'time': missing time")
    assert "vx" in message and "Fz" in message


def test_non_monotonic_time_names_the_line(write_csv):
    # data rows start on line 2: the time going back (0.08 after 0.12) is row 3, line 5
    path = write_csv(csv_lines([0.0, 0.04, 0.12, 0.08, 0.16], [90] * 5))
    message = error_of(path, MAP)
    assert message.startswith(f"{path}:5: key 'time': time not increasing at sample 3")


def test_duplicated_time_names_the_line(write_csv):
    path = write_csv(csv_lines([0.0, 0.04, 0.04, 0.08], [90] * 4))
    assert error_of(path, MAP).startswith(f"{path}:4: key 'time': time duplicated at sample 2")


def test_blank_time_cell_names_the_line(write_csv):
    path = write_csv(["t,v_x", "0,90", ",90", "0.08,90"])
    assert error_of(path, MAP).startswith(f"{path}:3: key 'time': time missing (NaN)")


# --- names ----------------------------------------------------------------------------------
def test_unknown_channel_in_netcdf_suggests_the_valid_name(tmp_path):
    path = tmp_path / "typo.nc"
    ds = vehicle_dataset()
    ds["yawrate"] = ("time", np.zeros(ds.sizes["time"]), {"units": "rad/s"})
    ds.to_netcdf(path)
    message = error_of(path)
    assert message.startswith(f"{path}: key 'yawrate': unknown channel 'yawrate'")
    assert "did you mean 'yaw_rate'" in message


def test_unknown_channel_in_yaml_map_names_map_file_and_line(write_csv, tmp_path):
    cmap = tmp_path / "map.yaml"
    cmap.write_text("time: {column: t, unit: s}\nvxx: {column: v_x, unit: km/h}\n")
    message = error_of(write_csv(csv_lines([0, 1], [90, 90])), cmap)
    assert message.startswith(f"{cmap}:2: key 'vxx': unknown channel 'vxx'")
    assert "'vx'" in message


def test_column_map_naming_a_missing_column(write_csv):
    path = write_csv(csv_lines([0, 1], [90, 90]))
    message = error_of(path, {**MAP, "vx": {"column": "V_x", "unit": "km/h"}})
    assert message.startswith(f"{path}:1: key 'vx': column 'V_x' (channel 'vx') is not in "
                              "the header")
    assert "did you mean 'v_x'" in message


def test_unknown_wheel_label(write_csv):
    path = write_csv(["t,f", "0,4", "1,4"])
    message = error_of(path, {**{"time": MAP["time"]},
                              "Fz": {"column": "f", "wheel": "FL", "unit": "kN"}})
    assert "unknown wheel 'FL'" in message and "did you mean 'LF'" in message


def test_wheel_channel_without_wheel(write_csv):
    path = write_csv(["t,f", "0,4", "1,4"])
    message = error_of(path, {"time": MAP["time"], "Fz": {"column": "f", "unit": "kN"}})
    assert "channel 'Fz' is on dims (time, wheel)" in message


# --- units ----------------------------------------------------------------------------------
def test_unknown_unit_names_column_and_accepted_units(write_csv):
    path = write_csv(csv_lines([0, 1], [90, 90]))
    message = error_of(path, {**MAP, "vx": {"column": "v_x", "unit": "kph"}})
    assert message.startswith(f"{path}: key 'vx.unit': channel 'vx' (column 'v_x'): unit "
                              "'kph' is not accepted (expected a speed unit, one of m/s, m s-1, "
                              "km/h, km h-1, mph)")


def test_unit_of_the_wrong_quantity(write_csv):
    path = write_csv(["t,w", "0,90", "1,90"])
    message = error_of(path, {"time": MAP["time"],
                              "wheel_speed": {"column": "w", "wheel": "LF", "unit": "km/h"}})
    assert "channel 'wheel_speed' (column 'w'): unit 'km/h' is not accepted" in message
    assert "rad/s" in message and "rpm" in message


def test_missing_unit_in_column_map(write_csv):
    path = write_csv(csv_lines([0, 1], [90, 90]))
    message = error_of(path, {**MAP, "vx": {"column": "v_x"}})
    assert "channel 'vx' (column 'v_x') has no unit" in message


def test_missing_unit_in_netcdf(tmp_path):
    path = tmp_path / "no_unit.nc"
    ds = vehicle_dataset()
    ds["vx"].attrs.pop("units")
    ds.to_netcdf(path)
    assert error_of(path).startswith(f"{path}: key 'vx': channel 'vx' has no unit")


# --- values ---------------------------------------------------------------------------------
def test_value_outside_the_plausible_range_suggests_the_unit(write_csv):
    # 150 km/h written as m/s: 150 m/s is beyond any car
    path = write_csv(csv_lines([0.0, 0.04, 0.08], [40, 150, 40]))
    message = error_of(path, {**MAP, "vx": {"column": "v_x", "unit": "m/s"}})
    assert message.startswith(f"{path}:3: key 'vx': channel 'vx' (column 'v_x') value 150 m/s "
                              "at time 0.04 s is outside the plausible range [-20, 120] m/s")
    assert "is the unit right?" in message


def test_temperature_in_celsius_labelled_kelvin_is_caught(write_csv):
    path = write_csv(["t,T", "0,80", "1,85"])
    message = error_of(path, {"time": MAP["time"],
                              "tread_temperature": {"column": "T", "wheel": "RR", "unit": "K"}})
    assert "channel 'tread_temperature' (column 'T') value 80 K at time 0 s, wheel RR" in message


def test_text_in_a_numeric_column_names_the_line(write_csv):
    path = write_csv(["t,v_x", "0,90", "0.04,ninety", "0.08,90"])
    assert error_of(path, MAP).startswith(f"{path}:3: key 'vx': column 'v_x' (channel 'vx'): "
                                          "'ninety' is not a number")


# --- NaN runs -------------------------------------------------------------------------------
def test_short_nan_gap_is_masked_with_the_fraction_dropped(write_csv):
    speeds = [90.0] * 250
    speeds[100:103] = [float("nan")] * 3
    path = write_csv(csv_lines(np.arange(250) * 0.04, speeds))
    with pytest.warns(RecordingWarning) as caught:
        recording = load_recording(path, MAP)
    # 3 of 250 samples = 1.20 %, one gap of 3 samples at 25 Hz = 0.12 s
    expected = (f"{path}: channel 'vx' (column 'v_x'): 3 of 250 samples (1.20 %) NaN, masked "
                "(longest gap 3 samples, 0.12 s)")
    assert str(caught[0].message) == expected
    assert recording.notes == (expected,)
    assert np.isnan(recording.channel("vx")[100:103]).all()
    # the gap is bridged: 25 m/s over 9.96 s
    assert recording.distance == pytest.approx(249.0)


def test_mostly_nan_channel_is_an_error(write_csv):
    n_nan = int(250 * MAX_NAN_FRACTION) + 10  # 60 of 250 = 24 % > 20 %
    speeds = [float("nan")] * n_nan + [90.0] * (250 - n_nan)
    path = write_csv(csv_lines(np.arange(250) * 0.04, speeds))
    assert error_of(path, MAP).startswith(f"{path}: key 'vx': channel 'vx' (column 'v_x'): 60 "
                                          "of 250 samples (24.0 %) are NaN (expected at most "
                                          "20 % NaN)")


def test_entirely_nan_wheel_is_an_error_naming_the_wheel():
    ds = vehicle_dataset()
    fz = ds["Fz"].values.copy()
    fz[:, 1] = np.nan
    ds["Fz"] = (("time", "wheel"), fz, {"units": "kN"})
    with pytest.raises(InputError) as err:
        Recording(ds, source="car.nc")
    assert str(err.value).startswith("car.nc: key 'Fz': channel 'Fz' wheel RR: 250 of 250 "
                                     "samples (100.0 %) are NaN")


def test_wear_channel_with_nothing_measured_is_an_error():
    ds = xr.Dataset({"mass_loss": (("cycle", "wheel"), [[np.nan]], {"units": "g"})},
                    coords={"cycle_track": ("cycle", ["a.yaml"]),
                            "cycle_distance": ("cycle", [10.0], {"units": "km"}),
                            "wheel": ("wheel", ["LF"])})
    with pytest.raises(InputError, match="wear.nc: key 'mass_loss': channel 'mass_loss' holds "
                                         "no finite value"):
        Recording(ds, source="wear.nc")


# --- files ----------------------------------------------------------------------------------
def test_unknown_suffix_and_missing_map(tmp_path, write_csv):
    assert "unknown recording format '.xlsx'" in error_of(tmp_path / "run.xlsx")
    assert "needs a column map" in error_of(write_csv(csv_lines([0, 1], [90, 90])))
    assert error_of(tmp_path / "absent.nc") == f"{tmp_path / 'absent.nc'}: file not found"



# --- structure ------------------------------------------------------------------------------
def test_wrong_dims(tmp_path):
    ds = vehicle_dataset(n=3)
    ds["Fz"] = ("time", [4.0, 4.0, 4.0], {"units": "kN"})
    with pytest.raises(InputError) as err:
        Recording(ds, source="car.nc")
    assert str(err.value) == ("car.nc: key 'Fz': channel 'Fz' has dims (time) (expected dims "
                              "(time, wheel))")


def test_wheel_listed_twice_and_front_first_label():
    ds = vehicle_dataset(n=3).assign_coords(wheel=["LF", "LF"])
    with pytest.raises(InputError, match="a wheel is listed twice: LF, LF"):
        Recording(ds, source="car.nc")
    ds = vehicle_dataset(n=3).assign_coords(wheel=["LF", "RL"])
    with pytest.raises(InputError, match="unknown wheel 'RL'.*did you mean 'LR'"):
        Recording(ds, source="car.nc")


def test_values_on_a_wheel_declared_not_recorded():
    ds = vehicle_dataset(n=3)
    ds["Fz"].attrs["wheels_recorded"] = "LF"
    with pytest.raises(InputError, match="channel 'Fz' has values on wheel RR, which "
                                         "wheels_recorded leaves out"):
        Recording(ds, source="car.nc")


def test_implausible_steering_ratio():
    ds = vehicle_dataset(n=3)
    ds["steer_hand"] = ("time", [0.0, 1.0, 2.0], {"units": "deg"})
    ds.attrs["steering_ratio"] = 0.06  # a road-wheel over hand-wheel ratio, inverted
    with pytest.raises(InputError, match="steering_ratio 0.06 is not plausible"):
        Recording(ds, source="car.nc")


def test_coordinate_with_nan_and_odometer_going_back():
    depth = np.full((2, 1, 2), 8.0)
    base = {"tread_depth": (("checkpoint", "wheel", "y"), depth, {"units": "mm"})}
    coords = {"wheel": ("wheel", ["LF"]), "y": ("y", [-0.05, np.nan], {"units": "m"}),
              "odometer": ("checkpoint", [0.0, 1000.0], {"units": "km"})}
    with pytest.raises(InputError, match="depth.nc: key 'y': coordinate 'y' is NaN at index 1"):
        Recording(xr.Dataset(base, coords), source="depth.nc")
    coords["y"] = ("y", [-0.05, 0.05], {"units": "m"})
    coords["odometer"] = ("checkpoint", [1000.0, 0.0], {"units": "km"})
    with pytest.raises(InputError, match="odometer decreases"):
        Recording(xr.Dataset(base, coords), source="depth.nc")


def test_tread_depth_and_mixed_rows_are_not_tables(write_csv):
    path = write_csv(["t,d,m", "0,8,1", "1,8,1"])
    message = error_of(path, {"time": MAP["time"],
                              "tread_depth": {"column": "d", "wheel": "LF", "unit": "mm"}})
    assert "channel 'tread_depth' (dims checkpoint x wheel x y) cannot be read from a table" \
        in message
    message = error_of(path, {"time": MAP["time"],
                              "mass_loss": {"column": "m", "wheel": "LF", "unit": "g"}})
    assert "a column map mixes time channels and cycle channels" in message


def test_bad_csv_option_names_the_map_key(write_csv):
    path = write_csv(csv_lines([0, 1], [90, 90]))
    assert error_of(path, {**MAP, "csv": {"header_line": 0}}).startswith(
        f"{path}: key 'csv.header_line': got 0 (expected a whole number >= 1)")
    assert "key 'csv.header'" in error_of(path, {**MAP, "csv": {"header": 2}})


def test_missing_asammdf_tells_how_to_install(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "asammdf", None)  # import asammdf now raises ImportError
    with pytest.raises(InputError) as err:
        load_recording(tmp_path / "run.mf4")
    assert str(err.value).startswith(f"{tmp_path / 'run.mf4'}: reading MDF4 needs the optional "
                                     "package asammdf")
    assert "pip install 'parrt[mdf]'" in str(err.value)


def test_wear_points_not_measured_are_masked_with_a_note():
    depth = np.full((1, 1, 4), 8.0)
    depth[0, 0, 1] = np.nan  # a groove: no depth measured there
    ds = xr.Dataset({"tread_depth": (("checkpoint", "wheel", "y"), depth, {"units": "mm"})},
                    coords={"odometer": ("checkpoint", [0.0], {"units": "km"}),
                            "wheel": ("wheel", ["LF"]),
                            "y": ("y", [-45.0, -15.0, 15.0, 45.0], {"units": "mm"})})
    with pytest.warns(RecordingWarning, match="depth.nc: channel 'tread_depth': 1 of 4 values "
                                              "not measured \\(NaN\\), masked"):
        Recording(ds, source="depth.nc")
