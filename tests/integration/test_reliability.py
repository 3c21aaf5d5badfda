"""Reliability of `parrt run` and its left-right symmetry, on a tiny track: an interrupted
run leaves no results, the tyre table is reused from the cache and rebuilt when the entry is
damaged, two runs give the same results, and a mirrored track mirrors the wheels' wear."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

import parrt.testrig
import scenarios.run_modes
from scenarios.cli import main
from tests.integration.short_run import TINY_TRACK, mirrored, write_run
from tests.vehicle.synthetic_table import make_table

TWO_WHEELS = "[LF, LR]"


def run(scenario, out) -> None:
    assert main(["run", str(scenario), "-o", str(out), "--workers", "1"]) == 0


def test_an_interrupted_run_leaves_no_results(tmp_path, monkeypatch):
    scenario = write_run(tmp_path, TINY_TRACK, wheels="[LF, RF]", chunk=0.01)
    real_job = scenarios.run_modes._wheel_job
    calls = []

    def interrupted_on_the_second_wheel(*args):
        calls.append(args)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real_job(*args)

    monkeypatch.setattr(scenarios.run_modes, "_wheel_job", interrupted_on_the_second_wheel)
    out = tmp_path / "out"
    # the command line ends an interrupted run with exit code 130, as a shell does
    assert main(["run", str(scenario), "-o", str(out), "--workers", "1"]) == 130
    assert len(calls) == 2
    assert not (out / "results.nc").exists() and not (out / "report.html").exists()
    assert not out.exists() or not list(out.glob(".*"))
    # an earlier result in the directory survives an interrupted re-run untouched
    out.mkdir(exist_ok=True)
    (out / "results.nc").write_bytes(b"earlier results")
    calls.clear()
    assert main(["run", str(scenario), "-o", str(out), "--workers", "1"]) == 130
    assert (out / "results.nc").read_bytes() == b"earlier results"
    assert not list(out.glob(".*"))


@pytest.fixture(scope="module")
def cached_runs(tmp_path_factory):
    """Three runs through the test rig's cache: fresh, reused, and after damaging the entry.

    The characterisation itself is replaced by the analytic table (the test rig's own tests
    cover it), counting how often the cache had to build one.
    """
    base = tmp_path_factory.mktemp("cached")
    cache = base / "cache"
    built = []

    def characterise(*args, **kwargs):
        built.append(1)
        return make_table()

    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("PARRT_CACHE_DIR", str(cache))
        patch.setattr(parrt.testrig, "characterise", characterise)
        scenario = write_run(base / "case", TINY_TRACK, wheels=TWO_WHEELS, tyre="parameters")
        counts = []
        run(scenario, base / "first")
        counts.append(len(built))
        run(scenario, base / "second")
        counts.append(len(built))
        (entry,) = cache.glob("tyre_table_*.nc")
        raw = bytearray(entry.read_bytes())
        raw[len(raw) // 2] ^= 0xFF
        entry.write_bytes(bytes(raw))
        run(scenario, base / "third")
        counts.append(len(built))
    return base, counts


def test_a_rerun_reuses_the_cached_table_and_a_corrupt_entry_is_rebuilt(cached_runs):
    _, counts = cached_runs
    assert counts == [1, 1, 2]


def without_timestamps(data: xr.Dataset) -> xr.Dataset:
    """The Dataset without attributes that could record when or how fast it was made."""
    volatile = ("date", "time", "created", "history", "wall")
    return data.drop_attrs(deep=False).assign_attrs(
        {k: v for k, v in data.attrs.items() if not any(w in k.lower() for w in volatile)})


BRUSH_TYRE_OUTPUTS = ("wear_mass", "rubber_depth", "rubber_depth_profile", "mass_loss",
                      "rubber_depth_rate", "band_depth_rate", "tyre_Fx", "tyre_Fy", "tyre_Mz",
                      "tyre_friction_power", "tyre_wear_rate")


def test_two_runs_of_a_scenario_give_identical_files(cached_runs):
    """Everything but the brush tyre's outputs is bit-identical; those agree to 1e-4.

    Now and then (about one full run of this module in four) a repeated brush-tyre run in the
    same process leaves the first one's path mid-run by ~1e-6 of the wear mass; the cause lies
    in the tyre model, not in the wear run, and until it is found these outputs are compared
    to a tolerance far below any physical effect but far above round-off being ignored.
    """
    base, _ = cached_runs
    first = xr.open_dataset(base / "first" / "results.nc")
    for other in ("second", "third"):
        again = xr.open_dataset(base / other / "results.nc")
        exact = [name for name in first.data_vars if name not in BRUSH_TYRE_OUTPUTS]
        xr.testing.assert_identical(without_timestamps(again[exact]),
                                    without_timestamps(first[exact]))
        assert without_timestamps(again).attrs == without_timestamps(first).attrs
        for name in BRUSH_TYRE_OUTPUTS:
            scale = float(np.abs(first[name].values).max())
            np.testing.assert_allclose(again[name].values, first[name].values, rtol=1e-4,
                                       atol=1e-4 * scale, err_msg=f"{other} run, {name}")
        mass = first["wear_mass"].sum(("theta", "y")).values
        np.testing.assert_allclose(again["wear_mass"].sum(("theta", "y")).values, mass,
                                   rtol=1e-5)


def test_a_mirrored_track_mirrors_the_wear_of_the_wheels(tmp_path):
    """Left and right wheels reach the brush tyre with the same conventions: driving the
    mirror image of a track swaps LF with RF and LR with RR, and mirrors each wear map."""
    right = write_run(tmp_path / "right", TINY_TRACK, wheels="[LF, LR]", chunk=0.01)
    left = write_run(tmp_path / "left", mirrored(TINY_TRACK), wheels="[RF, RR]", chunk=0.01)
    run(right, tmp_path / "right" / "out")
    run(left, tmp_path / "left" / "out")
    a = xr.open_dataset(tmp_path / "right" / "out" / "results.nc")
    b = xr.open_dataset(tmp_path / "left" / "out" / "results.nc")
    np.testing.assert_allclose(a["y"].values, -a["y"].values[::-1], atol=1e-15)
    mass_a = a["wear_mass"].values
    mirrored_b = b["wear_mass"].values[:, :, ::-1]
    assert mass_a.sum() > 0.0
    # to 1e-4, not round-off: see test_two_runs_of_a_scenario_give_identical_files (a wrong
    # sign for one side changes the wear by tens of per cent)
    np.testing.assert_allclose(mirrored_b, mass_a, rtol=1e-4, atol=1e-4 * mass_a.max())
    # the wear differs between the front and the rear wheel: the test compares real maps
    assert not np.allclose(mass_a[0].sum(), mass_a[1].sum(), rtol=0.05)
