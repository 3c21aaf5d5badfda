"""`parrt run` end to end on a short track: table tyre car, brush tyres, wear maps, report."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from scenarios.cli import main
from tests.integration.short_run import REFERENCE_TYRE, write_run
from toolbox.inputs import load_yaml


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


def test_mass_is_conserved_through_the_sections(run_dir):
    results = xr.open_dataset(run_dir / "results.nc")
    per_brush = results["wear_mass"].sum(("theta", "y")).values
    per_section = results["mass_loss"].sum("section").values
    np.testing.assert_allclose(per_section, per_brush, rtol=1e-9)
    assert np.all(per_brush > 0.0)


def test_rubber_depth_is_the_band_depth_over_the_land_ratio(run_dir):
    """Two depths: eq. 7 of seed 002 spreads the worn volume over the tread band (nominal
    area 2 pi R d), the rubber depth over the brushes' rubber (what a tread-depth gauge on the
    ribs reads). Eq. 7 by hand from the tyre file; their ratio is the file's land ratio."""
    results = xr.open_dataset(run_dir / "results.nc")
    tyre = load_yaml(REFERENCE_TYRE)
    rho = tyre["compound"]["rho"]
    radius, width = tyre["geometry"]["unloaded_radius"], tyre["geometry"]["tread_width"]
    land_ratio = tyre["geometry"]["land_ratio"]
    mass = results["wear_mass"].sum(("theta", "y")).values
    distance = results.attrs["distance_m"]
    band_by_hand = mass / distance / (rho * 2.0 * np.pi * radius * width) * 1e9  # mm/1000 km
    np.testing.assert_allclose(results["band_depth_rate"].values, band_by_hand, rtol=1e-12)
    np.testing.assert_allclose(results["rubber_depth_rate"].values * land_ratio,
                               results["band_depth_rate"].values, rtol=1e-9)
    for name in ("rubber_depth_rate", "band_depth_rate"):
        assert results[name].attrs["units"] == "mm (1000 km)-1"
    # the report and the terminal summary give the gauge's depth
    page = (run_dir / "report.html").read_text()
    assert "rubber depth rate [mm/1000 km]" in page
    for rate in results["rubber_depth_rate"].values:
        assert f"{rate:.3f}" in page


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


def test_report_shows_every_figure_in_a_browser(run_dir):
    """The report as a person sees it: Chromium decodes every figure and none is blank."""
    from tests.integration.browser import chromium, rendered_figures

    if chromium() is None:
        pytest.skip("Chromium is not installed (Debian package chromium; .ci/run installs it)")
    figures = rendered_figures(run_dir / "report.html")
    titles = [figure["title"] for figure in figures]
    for expected in ("Transverse worn profiles", "Wear maps over the rolling surface",
                     "Mass lost per track section", "Friction circle of the tyre (test rig)"):
        assert expected in titles
    for figure in figures:
        assert figure["width"] > 100 and figure["height"] > 100, figure
        assert figure["colours"] > 20, figure  # axes, text and data, not a blank image
        assert figure["shown_width"] <= 1100, figure  # fits the page


def test_wear_maps_have_a_panel_for_each_wheel_run_and_no_empty_one():
    from wearmaps.report import wear_map_figure

    for wheels in (["RF"], ["LF", "RF"], ["LF", "RF", "RR"], ["LF", "RF", "LR", "RR"]):
        depth = np.random.default_rng(0).random((len(wheels), 12, 4)) * 1e-6
        results = xr.Dataset({"rubber_depth": (("wheel", "theta", "y"), depth)},
                             coords={"wheel": wheels, "theta": np.linspace(0, 6.0, 12),
                                     "y": np.linspace(-0.06, 0.06, 4)})
        figure = wear_map_figure(results)
        panels = [ax for ax in figure.axes if ax.get_label() != "<colorbar>"]
        assert sorted(ax.get_title() for ax in panels) == sorted(wheels)
        assert all(ax.collections for ax in panels)  # each panel holds its map
        assert len(figure.axes) == len(wheels) + 1  # the panels and one colour bar
