"""`parrt run` end to end on a short track: table tyre car, brush tyres, wear maps, report."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from parrt.inputs import load_yaml
from scenarios.cli import main
from tests.vehicle.synthetic_table import make_table

ROOT = Path(__file__).resolve().parents[2]
TRACK = """name: short test track
transition_length: 10.0
sections:
  - {label: A, kind: straight, length: 12, initial_speed: "0 km/h", final_speed: "25 km/h"}
  - {label: B, kind: curve, length: 25, initial_speed: "25 km/h", final_speed: "25 km/h",
     radius: 30, direction: right}
  - {label: C, kind: straight, length: 10, initial_speed: "25 km/h", final_speed: "0 km/h"}
"""


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    base = tmp_path_factory.mktemp("run")
    (base / "track.yaml").write_text(TRACK)
    make_table().to_netcdf(base / "table.nc")
    default = load_yaml(ROOT / "scenarios" / "vehicles" / "ideal_track_drive.yaml")
    lines = [
        "name: short drive",
        f"vehicle: {ROOT / 'scenarios' / 'vehicles' / 'peugeot_406_hdi_loaded.yaml'}",
        "track: track.yaml",
        "tyre_table: table.nc",
        "driver:",
        *[f"  {k}: {v}" for k, v in default["driver"].items()],
        "simulation:",
        *[f"  {k}: {v}" for k, v in default["simulation"].items() if k != "hold_time"],
        "  hold_time: 0.2",
    ]
    (base / "drive.yaml").write_text("\n".join(lines) + "\n")
    (base / "run.yaml").write_text(
        "name: short wear run\ndrive: drive.yaml\n"
        f"tyre: {ROOT / 'scenarios' / 'tyres' / 'reference_195_65_R15.yaml'}\n"
        "wheels: [LF, RF, LR, RR]\nchunk: 0.004\n")
    out = base / "out"
    assert main(["run", str(base / "run.yaml"), "-o", str(out), "--workers", "2"]) == 0
    return out


def test_writes_results_and_a_self_contained_report(run_dir):
    assert (run_dir / "results.nc").stat().st_size > 0
    page = (run_dir / "report.html").read_text()
    assert page.count("data:image/png;base64,") >= 4
    assert "src='http" not in page


def test_mass_is_conserved_through_every_aggregation(run_dir):
    results = xr.open_dataset(run_dir / "results.nc")
    per_brush = results["wear_mass"].sum(("theta", "y")).values
    per_section = results["mass_loss"].sum("section").values
    np.testing.assert_allclose(per_section, per_brush, rtol=1e-9)
    # depth and mass agree through density and cell area: their ratio is rho A of the row
    worn = results["wear_depth"].values > 0.0
    ratio = np.where(worn, results["wear_mass"].values / np.where(worn, results["wear_depth"]
                                                                  .values, 1.0), np.nan)
    row_mean = np.nanmean(ratio, axis=(0, 1))
    assert np.nanmax(np.abs(ratio / row_mean - 1.0)) < 1e-12
    assert results["depth_rate"].attrs["units"] == "mm (1000 km)-1"
    assert np.all(per_brush > 0.0)


def test_right_hand_curve_wears_the_outer_left_front_most(run_dir):
    results = xr.open_dataset(run_dir / "results.nc")
    mass = results["wear_mass"].sum(("theta", "y")).to_series()
    assert mass["LF"] == mass.max()
    assert mass["LF"] + mass["RF"] > mass["LR"] + mass["RR"]
