"""ASAM MDF4 adapter: signals of different rates on one time base, units from the file."""

from __future__ import annotations

import numpy as np
import pytest

from diagnose import load_recording
from toolbox.inputs import InputError

asammdf = pytest.importorskip("asammdf", reason="asammdf not installed: the MDF4 adapter is "
                              "the optional extra parrt[mdf]")


def write_mdf(path):
    """A 100 Hz speed ramp in km/h, a 25 Hz yaw rate in deg/s and a 25 Hz load in kN."""
    fast = np.arange(0.0, 2.0 + 1e-9, 0.01)
    slow = np.arange(0.02, 1.98 + 1e-9, 0.04)
    mdf = asammdf.MDF(version="4.10")
    mdf.append([asammdf.Signal(36.0 + 18.0 * fast, fast, name="v_x", unit="km/h")])
    mdf.append([asammdf.Signal(10.0 * slow, slow, name="yaw_rate", unit="deg/s"),
                asammdf.Signal(np.full(slow.size, 4.5), slow, name="Fz_LF", unit="kN")])
    mdf.save(path, overwrite=True)
    return path


MAP = {"vx": {"column": "v_x"}, "yaw_rate": {"column": "yaw_rate"},
       "Fz": {"column": "Fz_LF", "wheel": "LF"}}


def test_resampled_on_the_fastest_signal_over_the_common_span(tmp_path):
    recording = load_recording(write_mdf(tmp_path / "run.mf4"), MAP)
    time = recording.channel("time")
    # the 100 Hz stamps inside the 25 Hz signals' span [0.02, 1.98] s
    assert time[0] == pytest.approx(0.02) and time[-1] == pytest.approx(1.98)
    assert np.allclose(np.diff(time), 0.01)
    # linear signals are reproduced exactly by linear interpolation; units from the file
    assert np.allclose(recording.channel("vx"), (36.0 + 18.0 * time) / 3.6)
    assert np.allclose(recording.channel("yaw_rate"), np.deg2rad(10.0 * time))
    assert np.allclose(recording.channel("Fz", wheel="LF"), 4500.0)


def test_rate_option_and_unit_given_in_the_map(tmp_path):
    cmap = {**MAP, "mdf": {"rate": 10}, "vx": {"column": "v_x", "unit": "km/h"}}
    recording = load_recording(write_mdf(tmp_path / "run.mf4"), cmap)
    time = recording.channel("time")
    assert np.allclose(np.diff(time), 0.1) and time[0] == pytest.approx(0.02)
    assert np.allclose(recording.channel("vx"), 10.0 + 5.0 * time)


def test_without_map_signals_named_as_channels_are_taken(tmp_path):
    with pytest.warns(UserWarning, match="ignored .*: v_x"):
        recording = load_recording(write_mdf(tmp_path / "run.mf4"))
    assert recording.has("yaw_rate") and recording.has("Fz") and not recording.has("vx")


def test_missing_signal_suggests_the_near_miss(tmp_path):
    path = write_mdf(tmp_path / "run.mf4")
    with pytest.raises(InputError) as err:
        load_recording(path, {"vx": {"column": "V_x"}})
    assert str(err.value).startswith(f"{path}: key 'vx': signal 'V_x' (channel 'vx') is not in "
                                     "the file")
    assert "'v_x'" in str(err.value)


def test_unreadable_file_and_bad_rate(tmp_path):
    broken = tmp_path / "broken.mf4"
    broken.write_bytes(b"not an MDF file at all")
    with pytest.raises(InputError, match="broken.mf4: not a readable MDF4 file"):
        load_recording(broken, MAP)
    with pytest.raises(InputError, match="key 'mdf.rate': got -5"):
        load_recording(write_mdf(tmp_path / "run.mf4"), {**MAP, "mdf": {"rate": -5}})
