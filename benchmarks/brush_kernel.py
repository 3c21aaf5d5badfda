"""Speed of the brush-grid kernel: one tyre at the reference grid cornering at 3 deg, 20 m/s.

Full tyre (brushes, ring, plate) at the default step, one core, after compilation; the same run
with the pure-numpy twin of the kernel (tests/reference) side by side. Prints brush updates per
second and wall time per brush-step (a brush in contact for one step, sub-steps counted by
their share of it), the real-time factor (simulated seconds per wall second) and the speed-up.
Wall times are noisy on a shared machine: compare kernel variants in one process, alternating.
Run:

    python benchmarks/brush_kernel.py [--simulated 0.2]
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
# one core: an idle BLAS thread pool otherwise spins beside the kernel and adds noise
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from parrt.kernels import TOTAL_CONTACT  # noqa: E402
from parrt.model import TyreModel  # noqa: E402
from parrt.parameters import load_tyre  # noqa: E402
from parrt.rig import RigCondition, simulate, steady_state, time_step  # noqa: E402
from tests.reference.loop_numpy import advance_tyre as numpy_advance  # noqa: E402


def measure(model, condition, duration, kernel=None):
    start = steady_state(model, condition).state
    kwargs = {} if kernel is None else {"kernel": kernel}
    began = time.perf_counter()
    run = simulate(model, condition, duration, state=start, **kwargs)
    wall = time.perf_counter() - began
    updates = float(run.totals[:, TOTAL_CONTACT].sum())
    return run, wall, updates


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--simulated", type=float, default=0.2, help="simulated seconds [s]")
    parser.add_argument("--numpy-steps", type=int, default=60, help="steps for the numpy twin")
    args = parser.parse_args()
    tyre = load_tyre(ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml")
    model = TyreModel(tyre)
    condition = RigCondition(20.0, math.radians(3.0), 0.0, 0.0, 4500.0)
    dt = time_step(model, condition)
    measure(model, condition, 20 * dt)  # compile (or load the cache)
    run, wall, updates = measure(model, condition, args.simulated)
    numba_rate = updates / wall
    rtf = args.simulated / wall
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
    print(f"RESULT rtf_one_tyre={rtf:.3f} brush_updates_per_s={numba_rate:.4g} "
          f"ns_per_brush_step={1e9 / numba_rate:.0f} "
          f"speedup_vs_numpy={numba_rate / numpy_rate:.1f}")


if __name__ == "__main__":
    main()
