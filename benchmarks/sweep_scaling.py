"""Speed of a sensitivity sweep with one and with two worker processes.

A reduced sweep of the reference tyre (four Table 1 parameters at -25 % / +25 % and the
nominal, redrive mode: each virtual tyre characterised on the test rig, the car driven, the
four brush tyres run) over a short track on a coarse brush grid, with an empty table cache so
every case pays for its characterisation. The same sweep runs with one worker and with two,
side by side, into fresh folders (nine cases take five rounds on two workers, so 1.8 is the
best speed-up they can show). Prints each case's stage times and ends with

    RESULT wall_1_worker_s=<a> wall_2_workers_s=<b> speedup=<a/b> case_core_s=<core-s per case>

Run:

    python benchmarks/sweep_scaling.py [--pitch 0.01] [--rows 6]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

TRACK = """name: sweep benchmark track
transition_length: 10.0
sections:
  - {label: A, kind: straight, length: 45, initial_speed: "0 km/h", final_speed: "50 km/h"}
  - {label: B, kind: curve, length: 60, initial_speed: "50 km/h", final_speed: "50 km/h",
     radius: 60, direction: left}
  - {label: C, kind: straight, length: 25, initial_speed: "50 km/h", final_speed: "0 km/h"}
"""


def write_scenario(folder: Path, pitch: float, rows: int) -> Path:
    """A run scenario with a sweep section, its drive scenario, track and coarse tyre."""
    scenarios = ROOT / "scenarios"
    tyre = (scenarios / "tyres" / "reference_195_65_R15.yaml").read_text()
    tyre = tyre.replace("circumferential_pitch: 0.005", f"circumferential_pitch: {pitch}")
    tyre = tyre.replace("lateral_rows: 20", f"lateral_rows: {rows}")
    (folder / "tyre.yaml").write_text(tyre)
    (folder / "track.yaml").write_text(TRACK)
    drive = (scenarios / "vehicles" / "ideal_track_drive.yaml").read_text()
    drive = drive.replace("vehicle: peugeot_406_hdi_loaded.yaml",
                          f"vehicle: {scenarios / 'vehicles' / 'peugeot_406_hdi_loaded.yaml'}")
    drive = drive.replace("track: ../tracks/ideal_track.yaml", "track: track.yaml")
    drive = drive.replace("tyre: ../tyres/reference_195_65_R15.yaml", "tyre: tyre.yaml")
    (folder / "drive.yaml").write_text(drive)
    run = folder / "run.yaml"
    run.write_text("name: sweep benchmark\ndrive: drive.yaml\nwheels: [LF, RF, LR, RR]\n"
                   "chunk: 0.002\nsweep:\n  parameters: [E_prime, K_sy, tan_delta, rho]\n"
                   "  factors: [0.75, 1.25]\n  modes: [redrive]\n")
    return run


def timed_sweep(scenario: Path, out: Path, workers: int) -> tuple[float, list]:
    from scenarios.sweep_run import run_sweep
    from scenarios.sweep_schema import load_sweep

    # an empty table cache: each virtual tyre is characterised as a new one would be
    os.environ["PARRT_CACHE_DIR"] = str(out / "table-cache")
    start = time.perf_counter()
    cases, failed, _ = run_sweep(load_sweep(scenario), out, workers=workers)
    wall = time.perf_counter() - start
    if failed:
        raise SystemExit(f"failed cases: {failed}")
    return wall, cases


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pitch", type=float, default=0.01, help="brush pitch [m]")
    parser.add_argument("--rows", type=int, default=6, help="lateral brush rows")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="parrt-sweep-bench-") as folder:
        base = Path(folder)
        scenario = write_scenario(base, args.pitch, args.rows)
        # compile the kernels once, outside both timings
        from scenarios.sweep_run import run_case
        from scenarios.sweep_schema import case_files, load_sweep

        sweep = load_sweep(scenario)
        os.environ["PARRT_CACHE_DIR"] = str(base / "warm-cache")
        run_case(case_files(sweep, sweep.cases[0]))
        one, cases = timed_sweep(scenario, base / "one", 1)
        two, _ = timed_sweep(scenario, base / "two", 2)
    print(f"{len(cases)} cases, brush grid {args.pitch * 1e3:g} mm x {args.rows} rows")
    print(f"{'case':<28}{'table [s]':>11}{'drive [s]':>11}{'brush [s]':>11}")
    core = 0.0
    for case in cases:
        stages = [float(case[f"{s}_time"]) for s in ("table", "drive", "brush")]
        core += sum(stages)
        print(f"{case.attrs['case']:<28}" + "".join(f"{t:11.1f}" for t in stages))
    print(f"one worker {one:.1f} s, two workers {two:.1f} s")
    print(f"RESULT wall_1_worker_s={one:.1f} wall_2_workers_s={two:.1f} "
          f"speedup={one / two:.2f} case_core_s={core / len(cases):.1f}")


if __name__ == "__main__":
    main()
