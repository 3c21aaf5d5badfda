"""The main job's brush stage alone: the four wheels' brush tyres on the car's hub histories.

Drives the car of ``scenarios/ideal_track.yaml`` once (on its cached table tyre), then runs the
four wheels' brush tyres one after the other in this process, as a wheel worker of ``parrt
run`` does (the scenario's contact mode, quasi-steady by default), after a short compiling run.
Prints each wheel's wall time, the share of it in the brush kernel (timed apart) and its lost
mass. With ``--baseline DIR`` the same stage of another checkout (its own code, the same hub
histories) is run in a subprocess before this one, ``--rounds`` times alternately, and the two
compared: wall times side by side and the largest relative difference of the wheels' masses.
The machine's own speed drifts within minutes: compare rounds, not single runs. Ends with

    RESULT brush_stage_s=<median wall of the four wheels> kernel_share=<of it>

Run (about a minute a round on an idle core):

    python benchmarks/brush_stage.py [--baseline OLD_CHECKOUT] [--rounds 2]
"""

from __future__ import annotations

import argparse
import json
import os
import pickle
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
SCENARIO = ROOT / "scenarios" / "ideal_track.yaml"
WHEELS = ("LF", "RF", "LR", "RR")


def hub_histories(path: Path) -> None:
    """Drive the car once and pickle the four wheels' hub histories to ``path``."""
    from parrt.simulate import HubHistory
    from scenarios.drive_command import build_drive_scenario, run_drive
    from scenarios.pipeline import load_run_scenario

    scenario = load_run_scenario(SCENARIO)
    vehicle_run, _, _ = run_drive(build_drive_scenario(scenario.drive, workers=1))
    histories = {wheel: HubHistory.from_vehicle_run(vehicle_run, wheel) for wheel in WHEELS}
    path.write_bytes(pickle.dumps(histories))


def stage(histories_path: Path) -> dict:
    """The four wheels' brush tyres on the pickled histories: wall [s], kernel [s], mass [kg]."""
    from parrt import kernels, stepper
    from scenarios.pipeline import load_run_scenario
    from scenarios.run_modes import _wheel_job

    scenario = load_run_scenario(SCENARIO)
    brush = scenario.brush
    histories = pickle.loads(histories_path.read_bytes())
    kernel = kernels.advance_tyre
    spent = [0.0]

    def timed_kernel(*arguments) -> None:
        began = time.perf_counter()
        kernel(*arguments)
        spent[0] += time.perf_counter() - began

    # the kernel every wheel's steps call, timed (the calls are chunks of milliseconds)
    stepper.advance.__kwdefaults__["kernel"] = timed_kernel
    job = (str(brush.tyre_file), None, brush.chunk, brush.grid.pitch, brush.grid.rows, None,
           brush.contact)
    warm = histories["LF"]
    short = type(warm)(*(getattr(warm, name)[:40] if getattr(warm, name) is not None else None
                         for name in ("time", "speed", "slip_angle", "slip_ratio", "camber",
                                      "fz", "fx", "fy")), label="LF")
    _wheel_job(job[0], short, *job[2:])  # compile, or load the cache
    out = {}
    for wheel in WHEELS:
        spent[0] = 0.0
        began = time.perf_counter()
        _, wear_mass = _wheel_job(job[0], histories[wheel], *job[2:])
        out[wheel] = {"wall": time.perf_counter() - began, "kernel": spent[0],
                      "mass": float(wear_mass.sum())}
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", type=Path, help="another checkout to run alternately")
    parser.add_argument("--rounds", type=int, default=1, help="rounds of each")
    # a baseline's call: its checkout's code first on the path, before anything imports it
    parser.add_argument("--histories", type=Path, help=argparse.SUPPRESS)
    parser.add_argument("--code", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.histories is not None:
        sys.path.insert(0, str(args.code))
        print("STAGE " + json.dumps(stage(args.histories)))
        return
    with tempfile.TemporaryDirectory() as folder:
        histories = Path(folder) / "histories.pkl"
        hub_histories(histories)
        rounds: dict[str, list[dict]] = {"this": [], "baseline": []}
        for _ in range(args.rounds):
            if args.baseline is not None:
                done = subprocess.run(
                    [sys.executable, str(Path(__file__).resolve()), "--histories",
                     str(histories), "--code", str(args.baseline.resolve())],
                    capture_output=True, text=True, cwd=args.baseline)
                if done.returncode != 0:
                    raise SystemExit(f"the baseline failed:\n{done.stderr}")
                line = [x for x in done.stdout.splitlines() if x.startswith("STAGE ")][-1]
                rounds["baseline"].append(json.loads(line[6:]))
            rounds["this"].append(stage(histories))
    for name, runs in rounds.items():
        for k, run in enumerate(runs, start=1):
            total = sum(w["wall"] for w in run.values())
            kernel = sum(w["kernel"] for w in run.values())
            print(f"{name:>8} round {k}: {total:6.1f} s, kernel {100 * kernel / total:3.0f} %; "
                  + "  ".join(f"{wheel} {w['wall']:5.1f} s {1e6 * w['mass']:.6f} mg"
                              for wheel, w in run.items()))
    this = rounds["this"]
    if rounds["baseline"]:
        worst = max(abs(run[w]["mass"] / base[w]["mass"] - 1.0)
                    for run in this for base in rounds["baseline"] for w in WHEELS)
        print(f"masses: largest relative difference to the baseline {worst:.2e}")
    walls = [sum(w["wall"] for w in run.values()) for run in this]
    kernels = [sum(w["kernel"] for w in run.values()) for run in this]
    print(f"RESULT brush_stage_s={statistics.median(walls):.1f} "
          f"kernel_share={statistics.median(kernels) / statistics.median(walls):.2f}")


if __name__ == "__main__":
    main()
