"""``parrt diagnose`` from the command line: the files it writes, and bad input refused with
exit 2 naming the file before any replay."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest

from diagnose.synthetic import generate
from scenarios.cli import main
from tests.diagnose.test_diagnosis import _track
from tests.vehicle.synthetic_table import make_table
from vehicle.effects import AppliedEffect

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def files(car, tmp_path_factory):
    folder = tmp_path_factory.mktemp("diagnose")
    make_table().to_netcdf(folder / "table.nc")
    drive = (ROOT / "scenarios" / "diagnose_example.yaml").read_text(encoding="utf-8")
    drive = drive.replace("vehicle: vehicles/", f"vehicle: {ROOT}/scenarios/vehicles/")
    drive = drive.replace("tyre: tyres/reference_195_65_R15.yaml", "tyre_table: table.nc")
    (folder / "car.yaml").write_text(drive, encoding="utf-8")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rec, _ = generate(car, np.random.default_rng(21), None, noise=0.02, track=_track(),
                          with_vy=False, concealed=AppliedEffect(
                              "toe_misalignment", {"toe_offset": 0.005}, option="RF"))
    rec.to_netcdf(folder / "lap.nc")
    return folder


def test_diagnose_writes_the_verdict_the_data_and_the_report(files, capsys):
    out = files / "out"
    code = main(["diagnose", str(files / "lap.nc"), "--scenario", str(files / "car.yaml"),
                 "-o", str(out), "--effects", "toe_misalignment,tyre_growth"])
    assert code == 0
    info = json.loads((out / "diagnosis.json").read_text())
    for key in ("verdict", "mechanism", "locations", "parameters", "heldout_error_before",
                "heldout_error_after"):
        assert key in info
    assert info["mechanism"] == "toe_misalignment"
    assert info["heldout_error_after"] < info["heldout_error_before"]
    import xarray as xr

    with xr.open_dataset(out / "diagnosis.nc") as ds:
        assert {"recorded", "simulated_before", "simulated_after"} <= set(ds)
    page = (out / "report.html").read_text()
    assert page.count("data:image/png;base64,") == 3 and "Left out of the model" in page
    assert "toe misalignment" in capsys.readouterr().out


@pytest.mark.parametrize("case, expected", [
    ("unknown_effect", "unknown effect"),
    ("no_file", "lap_missing.nc"),
    ("no_time", "time"),
])
def test_bad_input_is_refused_with_exit_2(files, tmp_path, capsys, case, expected):
    recording = files / "lap.nc"
    args = ["--effects", "toe_misalignment"]
    if case == "unknown_effect":
        args = ["--effects", "toe_misalinement"]
    elif case == "no_file":
        recording = files / "lap_missing.nc"
    else:
        import xarray as xr

        with xr.open_dataset(recording) as ds:
            stripped = ds.drop_vars(["time"]).load()
        recording = tmp_path / "no_time.nc"
        stripped.to_netcdf(recording)
    code = main(["diagnose", str(recording), "--scenario", str(files / "car.yaml"),
                 "-o", str(tmp_path / "out"), *args])
    assert code == 2
    err = capsys.readouterr().err
    assert expected in err
    assert not (tmp_path / "out" / "diagnosis.json").exists()
