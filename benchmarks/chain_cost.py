"""What the main job costs, stage by stage, cold and warm.

Runs ``parrt run scenarios/ideal_track.yaml`` twice in fresh processes:

* **cold**: empty numba cache and empty tyre-table cache, as on a fresh clone;
* **warm**: both caches as the cold run left them (the table is read back, kernels load
  compiled).

Each run's stages come from its progress lines (characterisation, vehicle, tyres); the
processes' CPU time from the operating system. A third run, with the compiled kernels but an
empty table cache, is what one virtual tyre of a +-25 % sweep costs through the whole chain
(test rig, car, four brush tyres), in core-seconds. Numba compilation is timed apart, in a
fresh process on an empty numba cache: the rig's kernels and the car's, each as the main job
compiles them (``parrt.testrig._compile_rig``, ``scenarios.drive_command._compile_car``), in
core-seconds (the cold run overlaps the two, the car's beside a rig worker's). Ends with

    RESULT cold_wall_s= warm_wall_s= compile_s= table_s= drive_s= brush_s= sweep_case_core_s=

Run (about six minutes on two idle cores):

    python benchmarks/chain_cost.py [--workers 2]
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "ideal_track.yaml"
STAGE = re.compile(r"^(\w+): (\d+)/(\d+) done in ([0-9.]+) s$")


def run(numba_cache: Path, table_cache: Path, out: Path, workers: int) -> dict[str, float]:
    """One ``parrt run`` in a fresh process: wall, CPU and stage times [s]."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(numba_cache),
           "PARRT_CACHE_DIR": str(table_cache), "PYTHONPATH": str(ROOT)}
    env.pop("CI", None)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", "import sys; from scenarios.cli import main; "
                           "sys.exit(main(sys.argv[1:]))", "run", str(SCENARIO), "-o", str(out),
                           "--workers", str(workers)], env=env, capture_output=True, text=True,
                          cwd=ROOT)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"parrt run failed:\n{done.stderr}")
    stages = {m.group(1): float(m.group(4)) for line in done.stderr.splitlines()
              if (m := STAGE.match(line.strip()))}
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"wall": wall, "cpu": cpu, **stages}


COMPILE = '''
import sys, time
from parrt.parameters import load_tyre
from parrt.testrig import _compile_rig
from scenarios.drive_command import _compile_car
from scenarios.pipeline import load_run_scenario
drive = load_run_scenario(sys.argv[1]).drive
tyre = load_tyre(drive.tyre_file)
start = time.process_time()
_compile_rig(tyre)
rig = time.process_time() - start
start = time.process_time()
_compile_car(drive, tyre)
print(rig, time.process_time() - start)
'''


def compile_times(numba_cache: Path) -> tuple[float, float]:
    """Core-seconds to compile the rig's and the car's kernels on an empty numba cache."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(numba_cache), "PYTHONPATH": str(ROOT)}
    done = subprocess.run([sys.executable, "-c", COMPILE, str(SCENARIO)], env=env,
                          capture_output=True, text=True, cwd=ROOT)
    if done.returncode != 0:
        raise SystemExit(f"compiling failed:\n{done.stderr}")
    rig, car = (float(x) for x in done.stdout.split()[-2:])
    return rig, car


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    folder = Path(tempfile.mkdtemp(prefix="parrt-chain-cost-"))
    try:
        numba_cache, tables = folder / "numba", folder / "tables"
        cold = run(numba_cache, tables, folder / "cold", args.workers)
        warm = run(numba_cache, tables, folder / "warm", args.workers)
        shutil.rmtree(tables)
        case = run(numba_cache, tables, folder / "case", 1)
        rig_compile, car_compile = compile_times(folder / "numba_fresh")
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    print(f"{'':<32}{'cold':>9}{'warm':>9}{'sweep case (1 worker)':>24}")
    for key, label in (("wall", "wall time [s]"), ("cpu", "CPU time, all processes [s]"),
                       ("characterisation", "test-rig table [s]"), ("vehicle", "car [s]"),
                       ("tyres", "brush tyres [s]")):
        print(f"{label:<32}" + "".join(f"{r.get(key, 0.0):9.1f}" for r in (cold, warm))
              + f"{case.get(key, 0.0):24.1f}")
    compile_s = rig_compile + car_compile
    print(f"numba compilation on an empty cache: the rig's kernels {rig_compile:.1f} s, the "
          f"car's {car_compile:.1f} s (core-seconds)")
    print(f"RESULT cold_wall_s={cold['wall']:.1f} warm_wall_s={warm['wall']:.1f} "
          f"compile_s={compile_s:.1f} table_s={cold.get('characterisation', 0.0):.1f} "
          f"drive_s={warm.get('vehicle', 0.0):.1f} brush_s={warm.get('tyres', 0.0):.1f} "
          f"sweep_case_core_s={case['cpu']:.1f}")


if __name__ == "__main__":
    main()
