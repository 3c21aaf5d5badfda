"""What one test-rig characterisation of the reference tyre costs, and how many brush-layer
runs its steady states take.

Characterises ``scenarios/tyres/reference_195_65_R15.yaml`` over the default grid
(``parrt.testrig.TableGrid``) in this process, after a small characterisation that compiles
the kernels (or loads them from numba's cache), and prints per load and camber the points,
the structural iterates of ``parrt.rig.steady_state`` per point (each a brush-layer run, or
a column march to its fixed point: ``parrt.rig.ColumnMarch``) and the processor time, then

    RESULT table_core_s=<s> runs_per_point=<n> marches_per_point=<n> points=<n>

With ``--baseline DIR`` the same script of another checkout (its own code first on the path)
runs in a subprocess first and the two are printed side by side with their ratio, and with
``--save FILE`` / ``--compare FILE`` the table is written / compared with another's (largest
differences of Fx, Fy, Mz and of the relaxation lengths). Run (about a minute each):

    python benchmarks/table_cost.py [--baseline ../other-checkout] [--save T.nc]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

TYRE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"


def measure(save: Path | None) -> dict[str, float]:
    import parrt.rig as rig
    from parrt.parameters import load_tyre
    from parrt.testrig import TableGrid, characterisation_jobs, characterise

    tyre = load_tyre(TYRE)
    characterise(tyre, TableGrid(slip_ratio=(0.0,), slip_angle_deg=(-1.0, 0.0, 1.0),
                                 fz=(4500.0,), camber_deg=(0.0,)))
    runs: list[int] = []
    marches: list[int] = []
    advance, steady = rig._advance, rig.steady_state
    column = getattr(rig, "ColumnMarch", None)
    mean_totals = column.mean_totals if column is not None else None
    count = [0, 0]  # brush-layer runs (a settling run and an averaging window each), marches

    def counted_advance(*args, **kwargs):
        count[0] += 1
        return advance(*args, **kwargs)

    def counted_mean(self, *args, **kwargs):
        count[0] += 2  # one evaluation of the structure's iterate, as a run pair is
        before = self.marches
        result = mean_totals(self, *args, **kwargs)
        count[1] += self.marches - before
        return result

    def counted_steady(*args, **kwargs):
        before = list(count)
        result = steady(*args, **kwargs)
        runs.append((count[0] - before[0]) // 2)
        marches.append(count[1] - before[1])
        return result

    rig._advance, rig.steady_state = counted_advance, counted_steady
    if column is not None:
        column.mean_totals = counted_mean
    grid = TableGrid()
    jobs = characterisation_jobs(grid)
    cpu = time.process_time()
    table = characterise(tyre, grid)
    cpu = time.process_time() - cpu
    rig._advance, rig.steady_state = advance, steady
    if column is not None:
        column.mean_totals = mean_totals
    forces = [job for job in jobs if job[0] == "forces"]
    print(f"{len(forces)} force sweeps (load, camber) and {len(jobs) - len(forces)} step "
          f"responses; {len(runs)} steady states")
    if save is not None:
        table.to_netcdf(save)
    return {"table_core_s": cpu, "runs_per_point": float(np.mean(runs)),
            "marches_per_point": float(np.mean(marches)), "points": float(len(runs))}


def compare(mine: Path, other: Path) -> None:
    import xarray as xr

    with xr.open_dataset(mine) as a, xr.open_dataset(other) as b:
        for name in ("Fx", "Fy", "Mz", "relaxation_length_lateral",
                     "relaxation_length_longitudinal"):
            difference = np.abs(a[name].values - b[name].values)
            print(f"{name}: largest difference {difference.max():.4g}, RMS "
                  f"{np.sqrt(np.mean(difference ** 2)):.4g} [{a[name].attrs.get('units', '')}]")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", type=Path, help="another checkout to run side by side")
    parser.add_argument("--save", type=Path, help="write the table here")
    parser.add_argument("--compare", type=Path, help="a table to compare this one with")
    args = parser.parse_args()
    baseline = None
    if args.baseline is not None:
        with tempfile.TemporaryDirectory() as folder:
            other = Path(folder) / "baseline.nc"
            done = subprocess.run(
                [sys.executable, str(args.baseline / "benchmarks" / "table_cost.py"),
                 "--save", str(other)],
                env={**os.environ, "PYTHONPATH": str(args.baseline)}, capture_output=True,
                text=True, cwd=args.baseline)
            if done.returncode != 0:
                raise SystemExit(f"the baseline failed:\n{done.stderr}")
            line = [x for x in done.stdout.splitlines() if x.startswith("RESULT")][-1]
            baseline = {k: float(v) for k, v in (p.split("=") for p in line.split()[1:])}
            mine = args.save or Path(folder) / "mine.nc"
            figures = measure(mine)
            compare(mine, other)
    else:
        figures = measure(args.save)
        if args.compare is not None and args.save is not None:
            compare(args.save, args.compare)
    if baseline is not None:
        print(f"{'':<22}{'baseline':>10}{'this':>10}{'ratio':>8}")
        for key in ("table_core_s", "runs_per_point"):
            print(f"{key:<22}{baseline[key]:10.2f}{figures[key]:10.2f}"
                  f"{figures[key] / baseline[key]:8.3f}")
    print(f"RESULT table_core_s={figures['table_core_s']:.1f} "
          f"runs_per_point={figures['runs_per_point']:.2f} "
          f"marches_per_point={figures['marches_per_point']:.2f} points={figures['points']:.0f}")


if __name__ == "__main__":
    main()
