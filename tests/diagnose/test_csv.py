"""CSV adapter: column maps (dict or YAML), unit conversion against hand values, table options."""

from __future__ import annotations

import numpy as np
import pytest

from diagnose import load_recording

HEADER = "t,v_x,acc_x,steer_deg,Fz_FL,Fz_RR,p_FL,T_FL"
ROWS = ["0.00,90,0.5,10,4.0,3.5,2.4,25", "0.04,72,-0.2,-5,4.2,3.3,2.5,30",
        "0.08,36,0.0,0,4.1,3.4,2.6,35"]
MAP = {
    "time": {"column": "t", "unit": "s"},
    "vx": {"column": "v_x", "unit": "km/h"},
    "ax": {"column": "acc_x", "unit": "g"},
    "steer": {"column": "steer_deg", "unit": "deg"},
    "Fz": [{"column": "Fz_FL", "wheel": "LF", "unit": "kN"},
           {"column": "Fz_RR", "wheel": "RR", "unit": "kN"}],
    "inflation_pressure": {"column": "p_FL", "wheel": "LF", "unit": "bar"},
    "tread_temperature": {"column": "T_FL", "wheel": "LF", "unit": "degC"},
}


def test_units_converted_as_by_hand(write_csv):
    recording = load_recording(write_csv([HEADER, *ROWS]), MAP)
    assert np.allclose(recording.channel("time"), [0.0, 0.04, 0.08])
    assert np.allclose(recording.channel("vx"), [25.0, 20.0, 10.0])          # km/h / 3.6
    assert np.allclose(recording.channel("ax"), [4.903325, -1.96133, 0.0])   # x 9.80665
    assert np.allclose(recording.channel("steer"), [0.17453292519943295, -0.08726646259971647,
                                                    0.0])                   # x pi / 180
    assert np.allclose(recording.channel("Fz", wheel="RR"), [3500.0, 3300.0, 3400.0])
    assert np.allclose(recording.channel("inflation_pressure", wheel="LF"),
                       [2.4e5, 2.5e5, 2.6e5])
    assert np.allclose(recording.channel("tread_temperature", wheel="LF"),
                       [298.15, 303.15, 308.15])
    assert recording.wheels == ("LF", "RR")
    # recorded on LF only: RR is absent by design, not a NaN run
    assert recording.wheels_of("tread_temperature") == ("LF",)
    assert recording.wheels_of("Fz") == ("LF", "RR")
    assert recording.notes == ()


def test_yaml_column_map(write_csv, tmp_path):
    cmap = tmp_path / "map.yaml"
    cmap.write_text('time: {column: t, unit: ms}\nvx: {column: "v_x", unit: "mph"}\n')
    recording = load_recording(write_csv(["t,v_x", "0,60", "500,30"]), cmap)
    assert np.allclose(recording.channel("time"), [0.0, 0.5])
    assert np.allclose(recording.channel("vx"), [26.8224, 13.4112])  # x 1609.344 / 3600


def test_logger_export_with_preamble_units_row_semicolons_and_decimal_commas(write_csv):
    lines = ["Logger export", "Venue;Test track", "", "Time;Speed;Yaw rate", "s;km/h;deg/s",
             "0,00;180,0;12,5", "0,04;181,8;-3,0"]
    cmap = {"csv": {"header_line": 4, "skip_lines": 1, "delimiter": ";", "decimal": ","},
            "time": {"column": "Time", "unit": "s"},
            "vx": {"column": "Speed", "unit": "km/h"},
            "yaw_rate": {"column": "Yaw rate", "unit": "deg/s"}}
    recording = load_recording(write_csv(lines), cmap)
    assert np.allclose(recording.channel("vx"), [50.0, 50.5])
    assert np.allclose(recording.channel("yaw_rate"), np.deg2rad([12.5, -3.0]))


def test_wear_table_of_drive_cycles_in_mg_per_km(write_csv):
    lines = ["cycle,track,km,LF,RF", "WLTC,wltc.yaml,23.3,112,98", "urban,city.yaml,10,140,120"]
    cmap = {"cycle": {"column": "cycle"}, "cycle_track": {"column": "track"},
            "cycle_distance": {"column": "km", "unit": "km"},
            "mass_loss_rate": [{"column": "LF", "wheel": "LF", "unit": "mg/km"},
                               {"column": "RF", "wheel": "RF", "unit": "mg/km"}]}
    recording = load_recording(write_csv(lines), cmap)
    assert list(recording.channel("cycle_track")) == ["wltc.yaml", "city.yaml"]
    assert recording.distance == pytest.approx(33300.0)
    # 112 mg/km over 23.3 km = 2.6096 g lost by the left front tyre on the WLTC
    assert recording.channel("mass_loss")[0, 0] == pytest.approx(2.6096e-3)
    assert recording.channel("mass_loss_rate")[1, 1] == pytest.approx(1.2e-7)


def test_round_trip_csv_to_netcdf(write_csv, tmp_path):
    recording = load_recording(write_csv([HEADER, *ROWS]), MAP)
    again = load_recording(recording.to_netcdf(tmp_path / "run.nc"))
    for name in ("vx", "ax", "steer", "Fz", "tread_temperature"):
        assert np.array_equal(again.channel(name), recording.channel(name), equal_nan=True)
    assert again.wheels_of("tread_temperature") == ("LF",)


def test_hand_wheel_steer_with_the_ratio_and_dates_as_time(write_csv):
    lines = ["when,hw", "2024-05-01T10:00:00.000,0", "2024-05-01T10:00:00.040,90",
             "2024-05-01T10:00:01.040,-180"]
    cmap = {"attributes": {"steering_ratio": 15.0},
            "time": {"column": "when", "unit": "datetime"},
            "steer_hand": {"column": "hw", "unit": "deg"}}
    recording = load_recording(write_csv(lines), cmap)
    assert np.allclose(recording.channel("time"), [0.0, 0.04, 1.04])
    assert recording.dataset.attrs["start_time"] == "2024-05-01T10:00:00"
    # 90 deg at the hand wheel over a ratio of 15: 6 deg at the road wheels
    assert np.allclose(recording.channel("steer"), np.deg2rad([0.0, 6.0, -12.0]))


def test_race_car_log_at_25_hz_with_partial_channels(write_csv):
    # 60 s at 25 Hz with logger jitter; speed 50 + 20 sin(2 pi t / 20) m/s, up to 70 m/s,
    # written in km/h; distance = integral = 50 * 60 m (three whole periods of the sine)
    rng = np.random.default_rng(3)
    time = np.arange(1501) * 0.04 + rng.uniform(-0.004, 0.004, 1501)
    time[0], time[-1] = 0.0, 60.0
    speed = 50.0 + 20.0 * np.sin(2 * np.pi * time / 20.0)
    lines = ["Time,Speed,Throttle,Brake F,WS FL,WS RR"]
    lines += [f"{t:.4f},{3.6 * v:.3f},{55.0:.1f},{0.0:.1f},{3.6 * v:.3f},{3.6 * v:.3f}"
              for t, v in zip(time, speed, strict=True)]
    cmap = {"time": {"column": "Time", "unit": "s"},
            "vx": {"column": "Speed", "unit": "km/h"},
            "throttle": {"column": "Throttle", "unit": "%"},
            "brake_pressure": {"column": "Brake F", "unit": "bar"},
            "wheel_linear_speed": [{"column": "WS FL", "wheel": "LF", "unit": "km/h"},
                                   {"column": "WS RR", "wheel": "RR", "unit": "km/h"}]}
    recording = load_recording(write_csv(lines), cmap)
    assert recording.duration == 60.0
    assert recording.channel("vx").max() == pytest.approx(70.0, abs=1e-3)
    # trapezoid error <= (h^2 / 12) T max|v''| = (0.044^2 / 12) 60 s 1.97 m/s3 = 0.02 m
    assert recording.distance == pytest.approx(3000.0, abs=0.1)
    assert np.allclose(recording.channel("throttle"), 0.55)
    assert recording.wheels == ("LF", "RR")
    assert not recording.has("yaw_rate") and not recording.has("Fz")


def test_spreadsheet_export_with_byte_order_mark_latin_1_and_trailing_blank_lines(tmp_path):
    bom = tmp_path / "bom.csv"
    bom.write_bytes("\ufefft,v_x\n0,90\n1,90\n\n\n".encode())
    recording = load_recording(bom, {"time": {"column": "t", "unit": "s"},
                                     "vx": {"column": "v_x", "unit": "km/h"}})
    assert np.allclose(recording.channel("vx"), [25.0, 25.0])
    latin = tmp_path / "latin.csv"
    latin.write_bytes("t,T pneu °C\n0,25\n1,30\n".encode("latin-1"))
    recording = load_recording(latin, {"time": {"column": "t", "unit": "s"},
                                       "tread_temperature": {"column": "T pneu °C",
                                                             "wheel": "LF", "unit": "degC"}})
    assert np.allclose(recording.channel("tread_temperature", wheel="LF"), [298.15, 303.15])
