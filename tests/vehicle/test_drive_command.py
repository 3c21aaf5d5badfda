"""``parrt drive``: the file it writes, its plots, and its exit codes."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

import scenarios.drive_command  # noqa: F401  (registers the command on the app)
from scenarios.cli import main
from tests.vehicle.conftest import IDEAL_TRACK, SCENARIO_FILE, VEHICLE_FILE


@pytest.fixture()
def scenario_file(tmp_path, table_ds):
    table = tmp_path / "tyre_table.nc"
    table_ds.to_netcdf(table)
    text = SCENARIO_FILE.read_text()
    text = text.replace("vehicle: peugeot_406_hdi_loaded.yaml", f"vehicle: {VEHICLE_FILE}")
    text = text.replace("track: ../tracks/ideal_track.yaml", f"track: {IDEAL_TRACK}")
    text = text.replace("tyre: ../tyres/reference_195_65_R15.yaml", f"tyre_table: {table}")
    path = tmp_path / "drive.yaml"
    path.write_text(text)
    return path


def test_drive_writes_the_run_and_plots(tmp_path, scenario_file, capsys):
    out = tmp_path / "out"
    assert main(["drive", str(scenario_file), "-o", str(out)]) == 0
    captured = capsys.readouterr()
    assert "section S5 cannot be driven" in captured.err and "kW" in captured.err
    ds = xr.open_dataset(out / "vehicle_run.nc")
    assert list(ds["wheel"].values) == ["LF", "RF", "LR", "RR"]
    for name in ("x", "y", "speed", "ax", "ay", "yaw_rate", "steer", "section"):
        assert ds[name].dims == ("time",)
    for name in ("Fx", "Fy", "Fz", "Mz", "slip_angle", "slip_ratio", "camber", "wheel_speed",
                 "drive_torque"):
        assert ds[name].dims == ("time", "wheel")
    for name in list(ds.data_vars) + list(ds.coords):
        assert ds[name].attrs.get("units") and ds[name].attrs.get("long_name"), name
    assert ds.attrs["Conventions"] == "CF-1.10"
    assert "ISO 8855" in ds.attrs["axis_system"]
    assert len(ds.attrs["scenario_hash"]) == 16 and "driver:" in ds.attrs["scenario"]
    assert "S5" in ds.attrs["feasibility"]
    # physics, not shapes: the loads carry the car, the path is followed
    assert float(ds["Fz"].sum("wheel").mean()) == pytest.approx(1890.0 * 9.81, rel=0.01)
    assert set(np.unique(ds["section"].values)) == {f"S{i}" for i in range(1, 12)}
    assert float(np.abs(ds["path_offset"]).max()) < 0.8
    for png in ("track_speed.png", "speed_profile.png", "section_accelerations.png"):
        assert (out / png).stat().st_size > 10_000
    assert not list(out.glob(".*tmp"))  # no temporary files left behind
    ds.close()


def test_input_errors_exit_2_and_write_nothing(tmp_path, scenario_file, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(scenario_file.read_text().replace("driver:", "drivr:"))
    out = tmp_path / "out"
    assert main(["drive", str(bad), "-o", str(out)]) == 2
    assert "did you mean 'driver'" in capsys.readouterr().err
    assert not (out / "vehicle_run.nc").exists()
    # --strict: a section the car cannot follow is an input error
    assert main(["drive", str(scenario_file), "-o", str(out), "--strict", "--no-plots"]) == 2
    assert "S5" in capsys.readouterr().err
    assert not (out / "vehicle_run.nc").exists()


def test_both_tyre_sources_is_an_error(tmp_path, scenario_file, capsys):
    bad = tmp_path / "both.yaml"
    bad.write_text(scenario_file.read_text() + "tyre: whatever.yaml\n")
    assert main(["drive", str(bad), "-o", str(tmp_path / "o")]) == 2
    assert "exactly one" in capsys.readouterr().err
