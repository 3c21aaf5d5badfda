"""`parrt sweep`: the +-25 % one-at-a-time sweep, its bad input, resumability, a killed worker,
a real Dask cluster, and the sensitivity tables against hand calculations.

The runs are the tiny test track on a coarse brush grid with the car on the analytic table
(`fixed_hubs` mode: no test-rig characterisation), so a case takes about a second.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from scenarios.cli import main
from scenarios.pipeline import run_scenario
from scenarios.sweep_run import combine, run_sweep
from scenarios.sweep_schema import load_sweep
from tests.integration.short_run import ROOT, TINY_TRACK, write_run
from toolbox.inputs import InputError
from wearmaps.sensitivity import morris_indices, oat_changes, rank_agreement

SWEEP = ("grid:\n  pitch: 0.02\n  rows: 4\n"
         "sweep:\n  parameters: [E_prime, tan_delta]\n  factors: [0.75, 1.25]\n"
         "  modes: [fixed_hubs]\n")


def scenario(base: Path, sweep: str = SWEEP) -> Path:
    file = write_run(base, TINY_TRACK, wheels="[LF, RF]", chunk=0.01)
    file.write_text(file.read_text() + sweep)
    return file


def line_of(file: Path, text: str) -> int:
    return next(k for k, line in enumerate(file.read_text().splitlines(), 1) if text in line)


@pytest.mark.parametrize(("old", "new", "key", "fragment"), [
    ("[E_prime, tan_delta]", "[E_prim]", "sweep.parameters", "did you mean 'E_prime'"),
    ("[E_prime, tan_delta]", "[tyre.compound.density]", "sweep.parameters", "unknown parameter"),
    ("[0.75, 1.25]", "[0.75, 1000]", "sweep.factors", "leaves its bounds"),
    ("[0.75, 1.25]", "[-0.25]", "sweep.factors", "factors > 0"),
    ("[0.75, 1.25]", "[]", "sweep.factors", "a non-empty list"),
    ("[E_prime, tan_delta]", "[]", "sweep.parameters", "a non-empty list"),
    ("[fixed_hubs]", "[fixed_hub]", "sweep.modes", "did you mean 'fixed_hubs'"),
    # the car drives on a given table here: no virtual tyre can be characterised for it
    ("[fixed_hubs]", "[redrive]", "tyre_table", "which a virtual tyre cannot change"),
])
def test_bad_sweeps_name_file_key_and_line_before_any_case(tmp_path, capsys, old, new, key,
                                                             fragment):
    file = scenario(tmp_path, SWEEP.replace(old, new))
    with pytest.raises(InputError) as info:
        load_sweep(file)
    assert info.value.key == key and fragment in str(info.value)
    if key.startswith("sweep."):
        assert info.value.file == str(file) and info.value.line == line_of(file, new)
    assert main(["sweep", str(file), "-o", str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists()


def test_a_redrive_case_characterises_its_own_tyre_and_drives_on_it(tmp_path):
    from scenarios.sweep_run import drives_on_table
    from scenarios.sweep_schema import case_files

    # the default drive scenario, whose comments mention `tyre_table:`, with a tyre file
    file = ROOT / "scenarios" / "ideal_track_sweep.yaml"
    sweep = load_sweep(file)
    case = next(c for c in sweep.cases if c.case_id == "E_prime.x0.75.redrive")
    files = case_files(sweep, case)
    assert not drives_on_table(files)
    from ruamel.yaml import YAML

    car_tyre = YAML(typ="safe").load(files["tyre.yaml"])
    assert car_tyre["compound"]["E_prime"] == pytest.approx(0.75 * 2.55e6)
    fixed = case_files(sweep, next(c for c in sweep.cases
                                   if c.case_id == "E_prime.x0.75.fixed_hubs"))
    assert YAML(typ="safe").load(fixed["tyre.yaml"])["compound"]["E_prime"] == 2.55e6
    assert YAML(typ="safe").load(fixed["brush_tyre.yaml"])["compound"]["E_prime"] == \
        pytest.approx(0.75 * 2.55e6)
    assert drives_on_table(case_files(load_sweep(scenario(tmp_path)), case))


def test_cases_are_the_nominal_and_each_parameter_at_each_factor(tmp_path):
    sweep = load_sweep(scenario(tmp_path))
    ids = [case.case_id for case in sweep.cases]
    assert ids == ["nominal.fixed_hubs", "E_prime.x0.75.fixed_hubs", "E_prime.x1.25.fixed_hubs",
                   "tan_delta.x0.75.fixed_hubs", "tan_delta.x1.25.fixed_hubs"]
    e_prime = dict(sweep.cases[1].changes)["tyre.compound.E_prime"]
    assert e_prime == pytest.approx(0.75 * 2.55e6)  # the reference tyre's E_prime by hand


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    base = tmp_path_factory.mktemp("sweep")
    file = scenario(base)
    out = base / "out"
    assert main(["sweep", str(file), "-o", str(out), "--workers", "2"]) == 0
    return file, out


def test_nominal_case_is_the_plain_run_of_the_scenario(finished):
    file, out = finished
    plain = file.parent / "plain.yaml"  # beside the drive scenario it names
    plain.write_text(file.read_text().split("sweep:")[0])
    results, _ = run_scenario(plain, None, workers=1)
    swept = xr.open_dataset(out / "sweep.nc")
    nominal = swept.sel(case="nominal.fixed_hubs")
    np.testing.assert_allclose(nominal["wear_mass"].values,
                               results["wear_mass"].sum(("theta", "y")).values, rtol=1e-12)
    np.testing.assert_allclose(nominal["section_mass"].values, results["mass_loss"].values,
                               rtol=1e-12)


def test_tables_are_the_changes_of_the_front_wear_by_hand(finished):
    _, out = finished
    swept = xr.open_dataset(out / "sweep.nc")
    front = swept["wear_mass"].sum("wheel").values
    table = pd.read_csv(out / "sensitivity_fixed_hubs.csv", index_col="symbol")
    by_case = dict(zip(swept["case"].values, front, strict=True))
    nominal = by_case["nominal.fixed_hubs"]
    for symbol in ("E_prime", "tan_delta"):
        minus = 100.0 * (by_case[f"{symbol}.x0.75.fixed_hubs"] / nominal - 1.0)
        plus = 100.0 * (by_case[f"{symbol}.x1.25.fixed_hubs"] / nominal - 1.0)
        assert table.loc[symbol, "wear_change_minus25_pct"] == pytest.approx(minus, abs=1e-3)
        assert table.loc[symbol, "wear_change_plus25_pct"] == pytest.approx(plus, abs=1e-3)
    # a softer tread deflects more before it slides: wear rises as E_prime falls (seed 002)
    assert table.loc["E_prime", "wear_change_minus25_pct"] > 0.0
    assert table.loc["E_prime", "wear_change_plus25_pct"] < 0.0
    assert (out / "report.html").read_text().count("data:image/png;base64,") >= 1


def test_a_rerun_recomputes_no_finished_case(finished, capsys):
    file, out = finished
    stamps = {p.name: p.stat().st_mtime_ns for p in (out / "cases").glob("*.nc")}
    assert len(stamps) == 5
    assert main(["sweep", str(file), "-o", str(out), "--workers", "1"]) == 0
    assert {p.name: p.stat().st_mtime_ns for p in (out / "cases").glob("*.nc")} == stamps
    assert "nothing to run" in capsys.readouterr().out


def test_a_killed_worker_loses_no_case_and_the_results_are_the_same(finished, tmp_path):
    file, out = finished
    sweep = load_sweep(file)
    killed = []

    def kill_one(done: int, running: int, failed: int, total: int) -> None:
        if running and not killed:
            children = multiprocessing.active_children()
            if children:
                time.sleep(0.3)
                os.kill(children[0].pid, signal.SIGKILL)
                killed.append(children[0].pid)

    cases, failed, _ = run_sweep(sweep, tmp_path / "again", workers=2, progress=kill_one)
    assert killed and not failed and len(cases) == len(sweep.cases)
    again = combine(sweep, cases, failed)
    first = xr.open_dataset(out / "sweep.nc")
    np.testing.assert_array_equal(again["wear_mass"].values, first["wear_mass"].values)


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_a_dask_cluster_gives_the_local_results(finished, tmp_path):
    pytest.importorskip("distributed")
    file, out = finished
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "PYTHONPATH": str(ROOT), "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    bin_dir = Path(sys.executable).parent
    dask = str(bin_dir / "dask") if (bin_dir / "dask").exists() else "dask"
    scheduler = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port",
                                  str(port), "--no-dashboard"], env=env, cwd=ROOT,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    workers = subprocess.Popen([dask, "worker", address, "--nworkers", "2", "--nthreads", "1",
                                "--no-dashboard"], env=env, cwd=ROOT,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        assert main(["sweep", str(file), "-o", str(tmp_path / "dask"), "--scheduler",
                     address]) == 0
        local = xr.open_dataset(out / "sweep.nc")
        remote = xr.open_dataset(tmp_path / "dask" / "sweep.nc")
        for name in ("wear_mass", "section_mass", "rms_Fy", "peak_slip_angle"):
            np.testing.assert_allclose(remote[name].values, local[name].values, rtol=1e-12,
                                       atol=0.0)
    finally:
        for process in (workers, scheduler):
            process.terminate()
            process.wait(timeout=30)


def test_oat_changes_and_rank_agreement_by_hand():
    sweep = xr.Dataset({"front_wear_mass": ("case", [2.0, 3.0, 1.5, 2.2, 1.8])},
                       coords={"parameter": ("case", ["nominal", "A", "A", "B", "B"]),
                               "factor": ("case", [1.0, 0.75, 1.25, 0.75, 1.25]),
                               "mode": ("case", ["redrive"] * 5)})
    table = oat_changes(sweep, "redrive")
    assert table.loc["A", "wear_change_minus25_pct"] == pytest.approx(50.0)
    assert table.loc["A", "wear_change_plus25_pct"] == pytest.approx(-25.0)
    assert table.loc["B", "wear_change_minus25_pct"] == pytest.approx(10.0)
    paper = pd.DataFrame({"wear_change_minus25_pct": [30.0, 1.0, 5.0],
                          "wear_change_plus25_pct": [-20.0, -1.0, 2.0]}, index=["A", "B", "C"])
    mine = pd.DataFrame({"wear_change_minus25_pct": [50.0, 10.0, 1.0],
                         "wear_change_plus25_pct": [-25.0, -10.0, 0.0]}, index=["A", "B", "C"])
    # |effect| ranks: ours A > B > C, the paper's A > C > B: d = (0, 1, 1), rho = 1 - 6*2/24
    rho, n = rank_agreement(mine, paper)
    assert n == 3 and rho == pytest.approx(0.5)


def test_morris_of_a_linear_function_is_its_slope_times_the_range():
    from SALib.sample import morris as morris_sample

    problem = {"num_vars": 3, "names": ["a", "b", "c"],
               "bounds": [[0.75, 1.25], [7.5, 12.5], [75.0, 125.0]]}
    slopes = np.array([2.0, -0.3, 0.0])
    points = morris_sample.sample(problem, N=6, num_levels=4, seed=0)
    sweep = xr.Dataset({"front_wear_mass": ("case", points @ slopes)},
                       coords={"parameter": ("case", ["morris"] * len(points))})
    indices = morris_indices(sweep, problem, 6, 4)
    ranges = np.array([0.5, 5.0, 50.0])
    np.testing.assert_allclose(indices.loc[["a", "b", "c"], "mu_star"].values,
                               np.abs(slopes) * ranges, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(indices["sigma"].values, 0.0, atol=1e-9)
