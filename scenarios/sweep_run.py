"""Running a sweep's cases on an executor, keeping each finished case, combining them.

Each case is one call of :func:`run_case` on a worker: it writes the case's files into a
folder of its own, runs the wear chain (:func:`scenarios.pipeline.run_scenario`) and returns
what the sweep keeps, so a worker needs no shared disk. The parent alone writes
``DIR/cases/<case>.nc`` as each case finishes (atomically), records a failed case's error in
``DIR/cases/<case>.error.txt``, and a re-run reuses every finished case whose inputs have not
changed. Executors: local processes (:func:`parrt.processes.worker_pool`), or a Dask
``distributed`` cluster, given its scheduler's address or by Dask's own configuration
(``scheduler-address``).
"""

from __future__ import annotations

import contextlib
import io
import sys
import tempfile
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from scenarios.sweep_schema import Case, Sweep, case_digest, case_files
from toolbox.files import write_netcdf

#: Channels whose peak and RMS the sweep keeps per wheel: results variable, name, unit.
CHANNELS = (("tyre_Fx", "Fx", "N"), ("tyre_Fy", "Fy", "N"),
            ("hub_slip_angle", "slip_angle", "rad"), ("hub_slip_ratio", "slip_ratio", "1"))
#: What the sweep keeps of each case's test-rig table (testrig_command.table_summary keys).
TABLE_FIGURES = (("cornering_stiffness_N_per_rad", "cornering_stiffness", "N rad-1"),
                 ("lateral_relaxation_length_m", "lateral_relaxation_length", "m"),
                 ("longitudinal_relaxation_length_m", "longitudinal_relaxation_length", "m"))


def drives_on_table(files: dict[str, str]) -> bool:
    """Whether a case's car drives on a given tyre table rather than its tyre's own."""
    from ruamel.yaml import YAML

    return "tyre_table" in YAML(typ="safe").load(files["drive.yaml"])


def run_case(files: dict[str, str]) -> dict[str, Any]:
    """Run one case from its files (:func:`scenarios.sweep_schema.case_files`); what the
    sweep keeps of it, with the time of its stages [s]."""
    from parrt.model import TyreModel
    from parrt.parameters import load_tyre
    from parrt.testrig import cached_table
    from scenarios.pipeline import run_scenario
    from scenarios.testrig_command import table_summary

    marks: dict[str, float] = {}
    with tempfile.TemporaryDirectory(prefix="parrt-case-") as folder:
        for name, text in files.items():
            (Path(folder) / name).write_text(text, encoding="utf-8")
        start = time.perf_counter()
        car_tyre = load_tyre(Path(folder) / "tyre.yaml")
        # a car on a given table (a fixed_hubs sweep) has no test rig stage
        table = None if drives_on_table(files) else cached_table(car_tyre, workers=1)[0]
        marks["table"] = time.perf_counter()

        def stage(name: str, done: int, total: int) -> None:
            if done >= total:
                marks[name] = time.perf_counter()

        # the car's warnings (sections it cannot drive as asked) are the same for every case:
        # kept with the outcome and reported once, not printed by every worker
        heard = io.StringIO()
        with contextlib.redirect_stderr(heard):
            results, _ = run_scenario(Path(folder) / "run.yaml", None, workers=1,
                                      progress=stage)
        end = time.perf_counter()
    summary = {} if table is None else table_summary(
        table, TyreModel(car_tyre).vertical_stiffness())
    drive_end = marks.get("vehicle", marks["table"])
    out: dict[str, Any] = {
        "wheel": [str(w) for w in results["wheel"].values],
        "section": [str(s) for s in results["section"].values],
        "wear_mass": results["wear_mass"].sum(("theta", "y")).values,
        "section_mass": results["mass_loss"].values,
        "table_s": marks["table"] - start, "drive_s": drive_end - marks["table"],
        "brush_s": end - drive_end,
        "warnings": [line for line in heard.getvalue().splitlines() if line.strip()],
    }
    for variable, name, _ in CHANNELS:
        values = np.abs(results[variable].values)
        out[f"peak_{name}"] = values.max(axis=1)
        out[f"rms_{name}"] = np.sqrt((values ** 2).mean(axis=1))
    for key, name, _ in TABLE_FIGURES:
        out[name] = summary.get(key, np.nan)
    return out


def case_dataset(case: Case, outcome: dict[str, Any], digest: str) -> xr.Dataset:
    """One finished case as a small Dataset (what ``DIR/cases/<case>.nc`` holds)."""
    wheel, section = outcome["wheel"], outcome["section"]
    data = {
        "wear_mass": ("wheel", outcome["wear_mass"], {"units": "kg", "long_name":
                                                      "tread mass lost over the lap"}),
        "section_mass": (("wheel", "section"), outcome["section_mass"],
                         {"units": "kg", "long_name": "tread mass lost per track section"}),
    }
    for _, name, unit in CHANNELS:
        data[f"peak_{name}"] = ("wheel", outcome[f"peak_{name}"],
                                {"units": unit, "long_name": f"largest |{name}| over the lap"})
        data[f"rms_{name}"] = ("wheel", outcome[f"rms_{name}"],
                               {"units": unit, "long_name": f"RMS of {name} over the lap"})
    for _, name, unit in TABLE_FIGURES:
        # in fixed_hubs mode the car drove on the nominal tyre's table: not this tyre's figure
        value = outcome[name] if case.mode == "redrive" else np.nan
        data[name] = ((), value, {"units": unit, "long_name": name.replace("_", " ")
                                  + " of the virtual tyre at 4500 N (test rig)"})
    for stage in ("table", "drive", "brush"):
        data[f"{stage}_time"] = ((), outcome[f"{stage}_s"],
                                 {"units": "s", "long_name": f"wall time of the {stage} stage"})
    return xr.Dataset(data, coords={"wheel": wheel, "section": section},
                      attrs={"case": case.case_id, "mode": case.mode,
                             "parameter": case.parameter, "factor": case.factor,
                             "changes": repr(case.changes), "case_digest": digest})


def finished_case(folder: Path, case: Case, digest: str) -> xr.Dataset | None:
    """The stored result of ``case`` if it was computed from the same inputs, else None."""
    path = folder / f"{case.case_id}.nc"
    if not path.is_file():
        return None
    try:
        with xr.open_dataset(path) as stored:
            if stored.attrs.get("case_digest") == digest:
                return stored.load()
    except (OSError, ValueError):
        return None  # unreadable: computed again
    return None


def open_executor(workers: int, scheduler: str | None) -> tuple[Any, Callable[[], None], str]:
    """A ``concurrent.futures``-style executor, the function that closes it, and its name.

    ``scheduler`` (or Dask's configured ``scheduler-address``) gives a Dask cluster;
    otherwise ``workers`` local processes.
    """
    if scheduler is None:
        try:
            import dask

            scheduler = dask.config.get("scheduler-address", None)
        except ImportError:
            scheduler = None
    if scheduler:
        try:
            from distributed import Client
        except ImportError:
            from toolbox.inputs import InputError

            raise InputError("a Dask scheduler needs the distributed package", key="--scheduler",
                             expected='pip install "parrt[cluster]"') from None
        client = Client(scheduler, timeout=30)
        return client.get_executor(pure=False), client.close, f"Dask cluster at {scheduler}"
    from parrt.processes import worker_pool

    pool = worker_pool(workers)
    return pool, lambda: pool.shutdown(wait=False, cancel_futures=True), \
        f"{workers} local process(es)"


def run_sweep(sweep: Sweep, out: Path, *, workers: int = 1, scheduler: str | None = None,
              progress: Callable[[int, int, int, int], None] | None = None,
              retries: int = 2) -> tuple[list[xr.Dataset], dict[str, str], str]:
    """Run every case not already finished; the finished cases, the failed ones' errors, and
    the executor's name.

    ``progress(done, running, failed, total)`` hears of each change. A local worker that dies
    breaks its pool: a new one takes the unfinished cases, ``retries`` times at most.
    """
    folder = out / "cases"
    folder.mkdir(parents=True, exist_ok=True)
    files = {case.case_id: case_files(sweep, case) for case in sweep.cases}
    digests = {cid: case_digest(f) for cid, f in files.items()}
    done: dict[str, xr.Dataset] = {}
    failed: dict[str, str] = {}
    warnings: set[str] = set()
    todo = []
    for case in sweep.cases:
        stored = finished_case(folder, case, digests[case.case_id])
        if stored is None:
            todo.append(case)
        else:
            done[case.case_id] = stored
    total = len(sweep.cases)
    name = "nothing to run"
    for _attempt in range(retries + 1):
        if not todo:
            break
        executor, close, name = open_executor(workers, scheduler)
        broken = []
        try:
            futures: dict[Future, Case] = {executor.submit(run_case, files[c.case_id]): c
                                           for c in todo}
            pending = set(futures)
            while pending:
                if progress:
                    progress(len(done), len(pending), len(failed), total)
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in finished:
                    case = futures[future]
                    try:
                        outcome = future.result()
                    except BrokenProcessPool:
                        broken.append(case)
                        continue
                    except Exception as exc:  # a case's own failure: kept, the rest go on
                        failed[case.case_id] = f"{type(exc).__name__}: {exc}"
                        (folder / f"{case.case_id}.error.txt").write_text(
                            failed[case.case_id] + "\n", encoding="utf-8")
                        continue
                    warnings.update(outcome.get("warnings", ()))
                    data = case_dataset(case, outcome, digests[case.case_id])
                    write_netcdf(data, folder / f"{case.case_id}.nc")
                    (folder / f"{case.case_id}.error.txt").unlink(missing_ok=True)
                    done[case.case_id] = data
        finally:
            close()
        todo = broken
    for case in todo:
        failed[case.case_id] = "its worker process died (retried)"
    if progress:
        progress(len(done), 0, len(failed), total)
    for line in sorted(warnings):
        print(line, file=sys.stderr)
    return [done[c.case_id] for c in sweep.cases if c.case_id in done], failed, name


def combine(sweep: Sweep, cases: list[xr.Dataset], failed: dict[str, str]) -> xr.Dataset:
    """The finished cases along ``case``, in the sweep's order, with the failed ones listed."""
    combined = xr.concat(cases, dim="case", coords="minimal", compat="override",
                         combine_attrs="drop")
    combined = combined.assign_coords(
        case=("case", [c.attrs["case"] for c in cases]),
        parameter=("case", [c.attrs["parameter"] for c in cases]),
        factor=("case", np.array([float(c.attrs["factor"]) for c in cases]), {"units": "1"}),
        mode=("case", [c.attrs["mode"] for c in cases]))
    # a fixed_hubs case's tyre is the redrive case's of the same parameter and factor
    for _, name, _ in TABLE_FIGURES:
        values = combined[name].values.copy()
        key = list(zip(combined["parameter"].values, combined["factor"].values, strict=True))
        for k, mode in enumerate(combined["mode"].values):
            if mode == "fixed_hubs":
                twin = [j for j, m in enumerate(combined["mode"].values)
                        if m == "redrive" and key[j] == key[k]]
                if twin:
                    values[k] = values[twin[0]]
        combined[name].values = values
    combined["front_wear_mass"] = combined["wear_mass"].sel(wheel=["LF", "RF"]).sum("wheel") \
        if {"LF", "RF"} <= set(combined["wheel"].values) else combined["wear_mass"].sum("wheel")
    combined["front_wear_mass"].attrs = {"units": "kg", "long_name": "tread mass lost by the "
                                         "front (driven) tyres over the lap"}
    combined.attrs = {"Conventions": "CF-1.10", "scenario": sweep.texts["run"],
                      "failed_cases": "; ".join(f"{k}: {v}" for k, v in failed.items()),
                      "factors": ", ".join(f"{f:g}" for f in sweep.factors)}
    return combined
