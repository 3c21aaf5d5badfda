"""`parrt run` coupling modes and long mileage (issue 4, deliver 3 and 4, acceptance 7).

The scenario keys are checked on their own; the runs are the tiny test track (about 5 s with
the stop and hold) on a coarse brush grid (20 mm x 4 rows), so each takes seconds.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from scenarios.cli import main
from scenarios.pipeline import load_run_scenario, run_scenario
from scenarios.run_modes import COUPLING
from tests.integration.short_run import ROOT, TINY_TRACK, write_run
from toolbox.inputs import InputError

COARSE_GRID = "grid:\n  pitch: 0.02\n  rows: 4\n"
REFRESHED = ("mileage:\n  distance: 150000\n  interval: 50000\n  feedback: footprint\n"
             "  refresh_tables: true\n")
# 150 km of the 13 m lap in three intervals: the fronts' rows wear some tenths of a millimetre,
# enough for the worn footprint to change the later intervals' wear
MILEAGE = ("mileage:\n  distance: 150000\n  interval: 50000\n  feedback: footprint\n"
           "  compare_without_feedback: true\n")


def scenario(base: Path, extra: str, wheels: str = "[LF, RF]") -> Path:
    """The tiny-track run scenario with ``extra`` YAML appended."""
    file = write_run(base, TINY_TRACK, wheels=wheels, chunk=0.01)
    file.write_text(file.read_text() + extra)
    return file


def line_of(file: Path, text: str) -> int:
    """1-based line of the first line of ``file`` that contains ``text``."""
    lines = file.read_text().splitlines()
    return next(k for k, line in enumerate(lines, start=1) if text in line)


def test_the_coupling_modes_are_named_entries():
    assert COUPLING.names() == ["coupled", "two_stage"]
    for name in COUPLING:
        assert COUPLING.get(name).__doc__.strip()


def test_the_mileage_scenario_is_valid():
    loaded = load_run_scenario(ROOT / "scenarios" / "ideal_track_mileage.yaml")
    assert loaded.coupling == "two_stage"
    assert (loaded.brush.grid.pitch, loaded.brush.grid.rows) == (0.01, 12)
    mileage = loaded.mileage
    assert (mileage.distance, mileage.interval, mileage.feedback,
            mileage.compare_without_feedback) == (160000.0, 16000.0, "footprint", True)
    assert not mileage.refresh_tables
    refreshed = load_run_scenario(ROOT / "scenarios" / "ideal_track_mileage_refreshed.yaml")
    assert refreshed.mileage.refresh_tables
    # the same run but for the refresh
    for key in ("distance", "interval", "feedback", "compare_without_feedback"):
        assert getattr(refreshed.mileage, key) == getattr(mileage, key)
    assert (refreshed.brush.grid, refreshed.brush.wheels) == (loaded.brush.grid,
                                                              loaded.brush.wheels)


def test_an_unknown_coupling_lists_the_valid_ones(tmp_path):
    file = scenario(tmp_path, "coupling: coupld\n")
    with pytest.raises(InputError) as caught:
        load_run_scenario(file)
    error = caught.value
    assert error.key == "coupling" and error.line == line_of(file, "coupling:")
    assert "two_stage" in error.expected and "coupled" in error.expected
    assert error.suggestions == ["coupled"]
    # the command line stops on it before any work, with exit code 2
    assert main(["run", str(file), "-o", str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(("extra", "key", "line_text", "message"), [
    (MILEAGE.replace("interval: 50000", "intervall: 50000"), "mileage.intervall", "intervall:",
     "did you mean 'interval'"),
    (MILEAGE.replace("distance: 150000", "distance: -1"), "mileage.distance", "distance:",
     r"a distance \[m\] > 0"),
    (MILEAGE.replace("distance: 150000", "distance: .inf"), "mileage.distance", "distance:",
     "a finite number"),
    # plausibility: further than the life of a tread many times over
    (MILEAGE.replace("distance: 150000", "distance: 1e15"), "mileage.distance", "distance:",
     "the life of a tread"),
    # an update interval longer than the whole mileage never feeds the profile back
    (MILEAGE.replace("interval: 50000", "interval: 500000"), "mileage.interval", "interval:",
     "never be fed back"),
    (MILEAGE.replace("interval: 50000", "interval: far"), "mileage.interval", "interval:",
     "a number"),
    (MILEAGE.replace("feedback: footprint", "feedback: footprnt"), "mileage.feedback",
     "feedback: footprnt", "did you mean 'footprint'"),
    (MILEAGE.replace("  feedback: footprint\n", ""), "mileage.feedback", "mileage:",
     "missing"),
    (MILEAGE.replace("feedback: footprint", "feedback: none"),
     "mileage.compare_without_feedback", "compare_without_feedback", "nothing to compare"),
    (MILEAGE.replace("compare_without_feedback: true", "compare_without_feedback: maybe"),
     "mileage.compare_without_feedback", "compare_without_feedback", "true or false"),
    (MILEAGE + "  refresh_tables: yes please\n", "mileage.refresh_tables", "refresh_tables",
     "true or false"),
    (MILEAGE.replace("feedback: footprint", "feedback: none").replace(
        "  compare_without_feedback: true\n", "  refresh_tables: true\n"),
     "mileage.refresh_tables", "refresh_tables", "no worn tyre to characterise"),
    ("mileage: 40000\n", "mileage", "mileage:", "a mapping"),
    ("coupling: coupled\n" + MILEAGE, "coupling", "coupling:", "coupling: two_stage"),
    (COARSE_GRID.replace("0.02", "0.2"), "grid.pitch", "pitch:", "circumferential_pitch"),
    (COARSE_GRID.replace("rows: 4", "rows: 4.5"), "grid.rows", "rows:", "whole number"),
    (COARSE_GRID.replace("rows: 4", "row: 4"), "grid.row", "row:", "did you mean 'rows'"),
])
def test_bad_mileage_and_grid_entries_name_their_key_and_line(tmp_path, extra, key, line_text,
                                                              message):
    file = scenario(tmp_path, extra)
    with pytest.raises(InputError, match=message) as caught:
        load_run_scenario(file)
    assert caught.value.key == key
    assert caught.value.file == str(file)
    assert caught.value.line == line_of(file, line_text)


def test_an_interval_shorter_than_the_lap_is_refused_before_the_run(tmp_path, monkeypatch):
    import scenarios.run_modes

    def no_lap(*args):
        raise AssertionError("the lap should not be run")

    monkeypatch.setattr(scenarios.run_modes, "_wheel_job", no_lap)
    file = scenario(tmp_path, COARSE_GRID + MILEAGE.replace("interval: 50000", "interval: 5"))
    with pytest.raises(InputError, match="shorter than the lap") as caught:
        run_scenario(file, tmp_path / "out")
    assert caught.value.key == "mileage.interval"
    assert caught.value.line == line_of(file, "interval:")
    assert not (tmp_path / "out").exists()


@pytest.fixture(scope="module")
def mode_runs(tmp_path_factory):
    """The same tiny scenario run two-stage and coupled."""
    out = {}
    for mode in ("two_stage", "coupled"):
        base = tmp_path_factory.mktemp(mode)
        file = scenario(base, COARSE_GRID + f"coupling: {mode}\n")
        assert main(["run", str(file), "-o", str(base / "out"), "--workers", "1"]) == 0
        out[mode] = base / "out"
    return out


def test_both_modes_write_the_same_layout_and_conserve_mass(mode_runs):
    two_stage = xr.open_dataset(mode_runs["two_stage"] / "results.nc")
    coupled = xr.open_dataset(mode_runs["coupled"] / "results.nc")
    assert set(coupled.data_vars) == set(two_stage.data_vars)
    for name, variable in two_stage.data_vars.items():
        assert coupled[name].dims == variable.dims, name
        assert coupled[name].attrs["units"] == variable.attrs["units"], name
    assert two_stage.attrs["coupling"] == "two_stage" and coupled.attrs["coupling"] == "coupled"
    for results in (two_stage, coupled):
        per_brush = results["wear_mass"].sum(("theta", "y")).values
        np.testing.assert_allclose(results["mass_loss"].sum("section").values, per_brush,
                                   rtol=1e-9)
        assert np.all(per_brush > 0.0)
        assert results.sizes["y"] == 4
    # the two routes agree on what wears (the outer, left, front in a right turn) and roughly
    # on how much (coupled 6-8 % less here; tests/integration/test_coupled.py holds the
    # agreement to account on a track that does not end in a stop)
    for results in (two_stage, coupled):
        mass = results["wear_mass"].sum(("theta", "y")).to_series()
        assert mass["LF"] > mass["RF"]
    ratio = (coupled["wear_mass"].sum(("theta", "y")) / two_stage["wear_mass"].sum(("theta", "y")))
    assert np.all(np.abs(ratio.values - 1.0) < 0.2)
    for mode, folder in mode_runs.items():
        page = (folder / "report.html").read_text()
        assert f"Coupling mode: {mode}" in page
        assert page.count("data:image/png;base64,") >= 4


@pytest.fixture(scope="module")
def mileage_run(tmp_path_factory):
    base = tmp_path_factory.mktemp("mileage")
    file = scenario(base, COARSE_GRID + MILEAGE)
    # two workers: the replays go through the wheels' process pool as the lap does
    assert main(["run", str(file), "-o", str(base / "out"), "--workers", "2"]) == 0
    return xr.open_dataset(base / "out" / "results.nc"), (base / "out" / "report.html")


def test_mileage_variables_are_written_with_units(mileage_run):
    results, report = mileage_run
    for tag in ("", "_no_feedback"):
        assert results[f"mileage_wear_mass{tag}"].dims == ("wheel", "theta", "y")
        assert results[f"mileage_rubber_depth_profile{tag}"].dims == ("mileage_distance",
                                                                    "wheel", "y")
        assert results[f"mileage_mass{tag}"].dims == ("mileage_distance", "wheel")
        assert results[f"mileage_mass{tag}"].attrs["units"] == "kg"
        assert results[f"mileage_rubber_depth_profile{tag}"].attrs["units"] == "m"
    assert results["mileage_distance"].attrs["units"] == "m"
    # how far each interval's (worn) tyre drifts from the force the car needed
    drift = results["mileage_rms_fy_difference"]
    assert drift.dims == ("mileage_distance", "wheel") and drift.attrs["units"] == "N"
    assert np.all(np.isfinite(drift.values)) and np.all(drift.values > 0.0)
    np.testing.assert_allclose(results["mileage_distance"].values, [50e3, 100e3, 150e3])
    assert results.attrs["mileage_profile_feedback"] == "footprint"
    assert results.attrs["mileage_refresh_tables"] == 0
    lap = results.attrs["mileage_lap_length_m"]
    assert lap == pytest.approx(results.attrs["distance_m"])
    np.testing.assert_allclose(results["mileage_extrapolation_factor"].values, 50e3 / lap)
    page = report.read_text()
    assert "Long mileage: 150 km" in page
    assert page.count("data:image/png;base64,") >= 5


def test_mileage_conserves_mass(mileage_run):
    """Per brush = per wheel over the mileage; without feedback that is the lap's mass times
    the laps, and the first interval is the lap scaled, with or without feedback."""
    results, _ = mileage_run
    lap_mass = results["wear_mass"].sum(("theta", "y")).values
    laps = results["mileage_distance"].values / results.attrs["mileage_lap_length_m"]
    for tag in ("", "_no_feedback"):
        per_brush = results[f"mileage_wear_mass{tag}"].sum(("theta", "y")).values
        np.testing.assert_allclose(results[f"mileage_mass{tag}"].values[-1], per_brush,
                                   rtol=1e-9)
        np.testing.assert_allclose(results[f"mileage_mass{tag}"].values[0],
                                   laps[0] * lap_mass, rtol=1e-9)
        # the profile is the per-brush depth averaged around: rho A n_theta per row back
        rho_area = (results["wear_mass"] / results["rubber_depth"]).mean(("wheel", "theta"))
        from_profile = (results[f"mileage_rubber_depth_profile{tag}"].values[-1]
                        * rho_area.values).sum(axis=-1) * results.sizes["theta"]
        np.testing.assert_allclose(from_profile, per_brush, rtol=1e-9)
    np.testing.assert_allclose(results["mileage_mass_no_feedback"].values,
                               laps[:, None] * lap_mass[None, :], rtol=1e-9)
    # the worn tyres were simulated anew: tenths of a millimetre of wear move the later
    # intervals' mass by per cent (2-3 % less here), far beyond round-off
    fed = results["mileage_mass"].values[-1]
    assert np.all(np.abs(fed / results["mileage_mass_no_feedback"].values[-1] - 1.0) > 5e-3)


def test_a_distance_the_tread_does_not_last_is_refused(tmp_path):
    """The first update after 1500 km finds rows worn about 8 mm deep of the 8 mm tread."""
    file = scenario(tmp_path, COARSE_GRID + MILEAGE.replace("distance: 150000",
                                                            "distance: 3000000")
                    .replace("interval: 50000", "interval: 1500000"))
    with pytest.raises(InputError, match="worn .* mm deep of 8.0 mm after 1500.0 km") as caught:
        run_scenario(file, tmp_path / "out")
    assert caught.value.key == "mileage.distance"
    assert caught.value.line == line_of(file, "distance:")
    assert not (tmp_path / "out").exists()


def test_refreshed_tables_drive_the_car_anew_on_each_wheels_worn_tyre(tmp_path, monkeypatch):
    """With ``refresh_tables`` each mapped wheel's worn tyre is characterised on its own
    profile (carried over to the rig's rows) and the car is driven anew on a table per wheel:
    a worn tyre that grips less laterally makes the car run its wheels at larger slip angles,
    and the replays are of that car, not of the new one."""
    import parrt.testrig
    import scenarios.run_modes
    from parrt.grid import build_grid
    from parrt.parameters import load_tyre
    from tests.vehicle.synthetic_table import make_table

    characterised = []

    def characterise(tyre, grid=None, *, workers=1, progress=None, worn_depth=None,
                     steady_forces=None):
        characterised.append(None if worn_depth is None else np.array(worn_depth))
        table = make_table()
        if worn_depth is not None:
            table["Fy"] = 0.8 * table["Fy"]
        return table

    replayed = []
    real_job = scenarios.run_modes._wheel_job

    def recording_job(*job):
        replayed.append(job)
        return real_job(*job)

    monkeypatch.setenv("PARRT_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(parrt.testrig, "characterise", characterise)
    monkeypatch.setattr(scenarios.run_modes, "_wheel_job", recording_job)
    file = write_run(tmp_path, TINY_TRACK, wheels="[LF, RF]", chunk=0.01, tyre="parameters")
    file.write_text(file.read_text() + COARSE_GRID + REFRESHED)
    results, _ = run_scenario(file, tmp_path / "out", workers=1)
    assert "driven anew every interval" in results.attrs["note_mileage"]
    assert results.attrs["mileage_refresh_tables"] == 1
    # the lap (2 wheels), then two intervals of worn tyres
    assert len(replayed) == 6 and all(job[5] is None for job in replayed[:2])
    worn_jobs = replayed[2:]
    tyre = load_tyre(worn_jobs[0][0])
    run_y = build_grid(tyre, pitch=0.02, rows=4).y_centres
    rig_y = build_grid(tyre).y_centres
    worn_tables = [depth for depth in characterised if depth is not None]
    # the lap's new table (the drive's, which the rears keep), then each worn front's
    new_tables = sum(depth is None for depth in characterised)
    assert len(worn_tables) == 4 and new_tables == 1 and characterised[0] is None
    for job, depth in zip(worn_jobs, worn_tables, strict=True):
        assert depth.size == rig_y.size and np.max(job[5]) > 1e-5
        # the table is characterised for the profile of its cache key, rounded to 0.1 um
        np.testing.assert_array_equal(depth, np.round(np.interp(rig_y, run_y, job[5]), 7))
    for first, again in zip(replayed[:2], worn_jobs[:2], strict=True):
        turning = np.abs(first[1].slip_angle) > 0.5 * np.abs(first[1].slip_angle).max()
        ratio = np.mean(np.abs(again[1].slip_angle[turning])) / np.mean(
            np.abs(first[1].slip_angle[turning]))
        assert 1.1 < ratio < 1.4, ratio  # 1 / 0.8 on a linear tyre


def test_refreshed_tables_need_the_car_on_the_brush_tyre(tmp_path):
    """The refreshed car drives on the brush tyre's worn tables; a lap driven on another
    table (here the drive scenario's analytic one) is refused before any work, by `parrt
    check` as by `parrt run`."""
    file = scenario(tmp_path, COARSE_GRID + REFRESHED)
    with pytest.raises(InputError, match="brush tyre") as caught:
        run_scenario(file, tmp_path / "out")
    assert caught.value.key == "mileage.refresh_tables"
    assert caught.value.line == line_of(file, "refresh_tables")
    assert not (tmp_path / "out").exists()
    # found when the scenario is read, so `parrt check` refuses it too
    assert main(["check", str(file)]) == 2


@pytest.mark.parametrize(("wheels", "fragment"), [
    ("5", "a list of distinct wheels"),
    ("[]", "a list of distinct wheels"),
    ("{LF: 1}", "a list of distinct wheels"),
    ("[LF, LF]", "wheel LF given twice"),
    ("[LF, FR]", "did you mean"),
])
def test_wheel_lists_that_make_no_sense_are_refused(tmp_path, wheels, fragment):
    file = scenario(tmp_path, "", wheels=wheels)
    with pytest.raises(InputError) as info:
        load_run_scenario(file)
    assert info.value.key == "wheels" and info.value.line == line_of(file, "wheels:")
    assert fragment in str(info.value)


def test_a_mileage_of_more_laps_than_a_run_can_simulate_is_refused_before_the_lap(tmp_path):
    from scenarios.mileage_run import MAX_INTERVALS, mileage_plan

    extra = MILEAGE.replace("distance: 150000", "distance: 1e8").replace(
        "interval: 50000", "interval: 20")
    file = scenario(tmp_path, extra)
    settings = load_run_scenario(file).mileage
    with pytest.raises(InputError, match=f"at most {MAX_INTERVALS} intervals") as info:
        mileage_plan(settings, 13.0)
    assert info.value.key == "mileage.interval"
    assert main(["run", str(file), "-o", str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists()


def test_the_sweep_estimate_counts_what_a_case_shares_with_the_nominal():
    """A case's test rig costs a whole characterisation when it changes what the steady forces
    depend on, its step responses only when it changes a structural damper or inertia or the
    wear law, and nothing when it leaves the tyre alone (the nominal's table); the nominal
    pays in full."""
    from scenarios.check_command import RELAXATION_SHARE, _rig_share

    assert _rig_share(()) == 1.0
    assert _rig_share((("tyre.structure.K_sy", 1.25e5),)) == 1.0
    assert _rig_share((("tyre.compound.E_prime", 1e7),)) == 1.0
    assert _rig_share((("tyre.structure.R_sy", 100.0),)) == RELAXATION_SHARE
    assert _rig_share((("tyre.structure.R_sy", 100.0), ("tyre.structure.EJ", 5.0))) == 1.0
    assert _rig_share((("vehicle.mass.mass", 1500.0),)) == 0.0
    assert _rig_share((("tyre.wear.k_w", 5e-11),)) == RELAXATION_SHARE
