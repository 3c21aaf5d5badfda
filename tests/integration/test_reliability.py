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
    """Three runs through the test rig's cache: fresh, reused, and after damaging the entry,
    all in this process, with a run of another scenario (the mirrored track, other wheels)
    between the second and the third, so that each repeats the first after a different history.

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
        other = write_run(base / "other", mirrored(TINY_TRACK), wheels="[RF, RR]",
                          tyre="parameters", chunk=0.003)
        counts = []
        run(scenario, base / "first")
        counts.append(len(built))
        run(scenario, base / "second")
        counts.append(len(built))
        run(other, base / "between")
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


def test_two_runs_of_a_scenario_give_identical_files(cached_runs):
    """A run repeated in the same process, after other runs, gives the same bits: the car's
    outputs and the brush tyres' alike."""
    base, _ = cached_runs
    first = xr.open_dataset(base / "first" / "results.nc")
    assert float(first["wear_mass"].sum()) > 0.0
    for other in ("second", "third"):
        again = xr.open_dataset(base / other / "results.nc")
        differing = {name: float(np.abs(again[name].values - first[name].values).max())
                     for name in first.data_vars
                     if not np.array_equal(again[name].values, first[name].values)}
        assert not differing, f"{other} run differs from the first: {differing}"
        xr.testing.assert_identical(without_timestamps(again), without_timestamps(first))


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
    # to round-off, not bit for bit: the mirror image sums the rows in the opposite order
    # (measured 1e-13 of the largest wear; a wrong sign for one side changes it by tens of
    # per cent)
    np.testing.assert_allclose(mirrored_b, mass_a, rtol=1e-9, atol=1e-9 * mass_a.max())
    # the wear differs between the front and the rear wheel: the test compares real maps
    assert not np.allclose(mass_a[0].sum(), mass_a[1].sum(), rtol=0.05)
