"""Speed of the brush-grid kernel: one tyre at the reference grid cornering at 3 deg, 20 m/s.

Full tyre (brushes, ring, plate) at the default step, one core, after compilation; the same run
with the pure-numpy twin of the kernel (tests/reference) side by side. Prints brush updates per
second and wall time per brush-step (a brush in contact for one step, sub-steps counted by
their share of it), the real-time factor (simulated seconds per wall second) and the speed-up.
Then the same tyre with its brush layer on all cores (``threads`` of parrt.rig.simulate, one
per core): one thread and all cores measured alternately ``--repeats`` times, each figure
printed, the medians giving ``rtf_one_tyre`` and ``rtf_one_tyre_all_cores``, and
``parallel_efficiency = rtf_all / (rtf_1 * cores)``; then two tyres at once, each on its own
thread with nothing shared (``rtf_two_tyres_at_once`` for the two, and
``two_tyre_efficiency``, that over twice one alone): what the two cores give when nothing
waits, the ceiling of ``parallel_efficiency`` on the machine as it is at the time. The load
average before and after, and the cores each run was given (processor time of the process
over wall time): another process sharing the cores lowers the threaded figure most (its
threads wait for each other twice a step; and where the kernel groups the processes of a
session, as Linux's autogroup does, a busy other session leaves this one a single core
whatever its threads). Wall times
are noisy on a shared machine: compare kernel variants in one process, alternating. Run:

    python benchmarks/brush_kernel.py [--simulated 0.2] [--threads N] [--repeats 3]
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import threading
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
# one core: an idle BLAS thread pool otherwise spins beside the kernel and adds noise
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

from parrt.kernels import TOTAL_CONTACT  # noqa: E402
from parrt.kernels.sync import barrier  # noqa: E402
from parrt.model import TyreModel  # noqa: E402
from parrt.parameters import load_tyre  # noqa: E402
from parrt.rig import RigCondition, simulate, steady_state, time_step  # noqa: E402
from parrt.stepper import run_threads  # noqa: E402
from tests.reference.loop_numpy import advance_tyre as numpy_advance  # noqa: E402


def measure(model, condition, duration, kernel=None, threads=1, cpu=None):
    start = steady_state(model, condition).state
    kwargs = {"threads": threads} if kernel is None else {"kernel": kernel}
    began, began_cpu = time.perf_counter(), time.process_time()
    run = simulate(model, condition, duration, state=start, **kwargs)
    wall = time.perf_counter() - began
    if cpu is not None:
        # processor time of all the process's threads over wall time: the cores it was given
        cpu.append((time.process_time() - began_cpu) / wall)
    updates = float(run.totals[:, TOTAL_CONTACT].sum())
    return run, wall, updates


def _two_tyres_at_once(model, condition, duration) -> float:
    """Wall time [s] of two tyres, each on its own thread and its own state, over ``duration``
    [s] each: the same brush work as one tyre on two threads, but nothing shared, so what two
    cores give this process when nothing waits for anything (the kernel runs without the
    GIL)."""
    starts = [steady_state(model, condition).state for _ in range(2)]
    threads = [threading.Thread(target=simulate, args=(model, condition, duration),
                                kwargs={"state": start}) for start in starts]
    began = time.perf_counter()
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    return time.perf_counter() - began


def _rank_path_one_thread(*arguments) -> None:
    run_threads(arguments, 1)


@njit(nogil=True)
def _barriers(sync, n_threads, rounds):
    for _ in range(rounds):
        barrier(sync, n_threads)


def _barrier_round_trip(n_threads: int, rounds: int = 100_000) -> float:
    """Wall time of one :func:`parrt.kernels.sync.barrier` of ``n_threads`` threads [us]."""
    sync = np.zeros(2, dtype=np.int64)
    _barriers(sync, 1, 10)
    sync[:] = 0
    threads = [threading.Thread(target=_barriers, args=(sync, n_threads, rounds))
               for _ in range(n_threads)]
    began = time.perf_counter()
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    return (time.perf_counter() - began) / rounds * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--simulated", type=float, default=0.2, help="simulated seconds [s]")
    parser.add_argument("--numpy-steps", type=int, default=60, help="steps for the numpy twin")
    parser.add_argument("--threads", type=int, default=len(os.sched_getaffinity(0)),
                        help="threads of the all-cores runs (default: the usable cores)")
    parser.add_argument("--repeats", type=int, default=3,
                        help="alternated one-thread and all-cores runs")
    args = parser.parse_args()
    load_before = os.getloadavg()
    tyre = load_tyre(ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml")
    model = TyreModel(tyre)
    condition = RigCondition(20.0, math.radians(3.0), 0.0, 0.0, 4500.0)
    dt = time_step(model, condition)
    measure(model, condition, 20 * dt)  # compile (or load the cache)
    measure(model, condition, 20 * dt, threads=args.threads)
    walls = {1: [], args.threads: []}
    cores = {1: [], args.threads: []}
    pair_walls = []
    runs = {}
    for _ in range(args.repeats):
        for threads in walls:
            runs[threads], wall, updates = measure(model, condition, args.simulated,
                                                   threads=threads, cpu=cores[threads])
            walls[threads].append(wall)
        pair_walls.append(_two_tyres_at_once(model, condition, args.simulated))
    run = runs[1]
    same_bits = (runs[1].totals.tobytes() == runs[args.threads].totals.tobytes()
                 and runs[1].structure.tobytes() == runs[args.threads].structure.tobytes())
    wall = statistics.median(walls[1])
    numba_rate = updates / wall
    rtf = args.simulated / wall
    rtf_all = args.simulated / statistics.median(walls[args.threads])
    efficiency = rtf_all / (rtf * args.threads)
    # two independent tyres at once: what the machine's two cores give, against one tyre alone
    rtf_pair = 2.0 * args.simulated / statistics.median(pair_walls)
    pair_efficiency = rtf_pair / (rtf * 2.0)
    # where a threaded run loses against one thread: the threads' own path on one thread
    # (the blocks taken from the shared counter, no second thread) and the barrier alone
    rank_walls = [measure(model, condition, args.simulated, kernel=_rank_path_one_thread)[1]
                  for _ in range(args.repeats)]
    rtf_rank = args.simulated / statistics.median(rank_walls)
    barrier_us = _barrier_round_trip(args.threads)
    twin_run, twin_wall, twin_updates = measure(model, condition, args.numpy_steps * dt,
                                                kernel=numpy_advance)
    numpy_rate = twin_updates / twin_wall
    print(f"grid: {model.grid.n_theta} x {model.grid.n_y} brushes, pitch "
          f"{model.grid.pitch * 1e3:.2f} mm; step {dt * 1e6:.1f} us; "
          f"{updates / run.totals.shape[0]:.0f} brushes in contact per step")
    print(f"numba : {args.simulated:.3f} s simulated in {wall:.3f} s wall, "
          f"{numba_rate / 1e6:.2f} M brush updates/s ({1e9 / numba_rate:.0f} ns per "
          f"brush-step), real-time factor {rtf:.3f}")
    print(f"numpy : {args.numpy_steps * dt:.5f} s simulated in {twin_wall:.3f} s wall, "
          f"{numpy_rate / 1e6:.4f} M brush updates/s, real-time factor "
          f"{args.numpy_steps * dt / twin_wall:.5f}")
    for threads, times in walls.items():
        print(f"{threads} thread(s): real-time factor "
              + ", ".join(f"{args.simulated / t:.3f}" for t in times)
              + f" (median {args.simulated / statistics.median(times):.3f}); cores received "
              + ", ".join(f"{c:.2f}" for c in cores[threads]))
    print("two tyres at once, each on its own thread (nothing shared): real-time factor "
          + ", ".join(f"{2.0 * args.simulated / t:.3f}" for t in pair_walls)
          + f" for the two (median {rtf_pair:.3f}): the cores give {pair_efficiency:.2f} of "
          "twice one alone")
    print(f"the threads' path on one thread: real-time factor {rtf_rank:.3f}; a barrier of "
          f"{args.threads} threads: {barrier_us:.2f} us")
    load_after = os.getloadavg()
    print(f"load average (1, 5, 15 min): before {' '.join(f'{x:.2f}' for x in load_before)}, "
          f"after {' '.join(f'{x:.2f}' for x in load_after)}; {os.cpu_count()} cores; "
          f"threaded run equal to the one-thread run to the bit: {same_bits}")
    print(f"RESULT rtf_one_tyre={rtf:.3f} brush_updates_per_s={numba_rate:.4g} "
          f"ns_per_brush_step={1e9 / numba_rate:.0f} "
          f"speedup_vs_numpy={numba_rate / numpy_rate:.1f} "
          f"rtf_one_tyre_all_cores={rtf_all:.3f} parallel_efficiency={efficiency:.2f} "
          f"threads={args.threads} cores_received_all={statistics.median(cores[args.threads]):.2f} "
          f"rtf_rank_path_one_thread={rtf_rank:.3f} barrier_us={barrier_us:.2f} "
          f"rtf_two_tyres_at_once={rtf_pair:.3f} two_tyre_efficiency={pair_efficiency:.2f}")


if __name__ == "__main__":
    main()
