"""`parrt run` end to end on a short track: table tyre car, brush tyres, wear maps, report."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from scenarios.cli import main
from tests.integration.short_run import write_run


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    base = tmp_path_factory.mktemp("run")
    scenario = write_run(base)
    out = base / "out"
    assert main(["run", str(scenario), "-o", str(out), "--workers", "2"]) == 0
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
    # the report says so, naming the curve direction from the car's own lateral acceleration
    note = results.attrs["note_wheel_order"]
    assert note.startswith("right-hand curves carry")
    assert "LF wears most; the outer front of those curves, LF, is at 1.00 of it" in note
    assert note in (run_dir / "report.html").read_text()
