"""The wear run of the ideal track both ways: two-stage chain against coupled mode.

Two-stage (seed 002, section 6.1): the car on table tyres, then each wheel's hub history on the
brush tyre, one wheel after the other. Coupled: the four brush tyres inside the vehicle loop
(``scenarios.coupled``). Both on one core, after compilation (a short warm-up run of each is
timed apart), over the same piece of the track from the start. Prints, per wheel, the mass lost
and the RMS of the brush tyre's Fx and Fy in both modes and their ratios (issue 4, acceptance 5:
within 10 % and 5 %), where the coupled loop's wall time went, and ends with

    RESULT wall_two_stage_s=<a> wall_coupled_s=<b> rtf_coupled_four_tyres=<c>

Run:

    python benchmarks/ideal_track_pipeline.py [--duration 30] [--grid reference|coarse|P,R]
                                              [--track TRACK.yaml] [--table TABLE.nc]
                                              [--chunk 0.002] [--threads 1]
                                              [--contact transient|quasi_steady]

``--duration`` is simulated seconds from the start of the track (default 30 s, about four
minutes: the start from rest, S1 and most of S2, up to 90 km/h and 1.6 m/s^2; the whole lap
with the stop and hold is ``--duration 0``, 76 s simulated, about 18 minutes at the reference
grid). The hard curves S4 and S8, where most of the wear is, come after 30 s; over the whole
lap the two modes' masses agree within 8.2 % (coupled / two-stage LF 1.082, RF 0.952, LR 1.080,
RR 0.955) and RMS forces within 3.9 % (``docs/vehicle.md``, coupled mode; ``--table`` takes
another table). ``--contact quasi_steady`` runs the coupled tyres with the loop's
quasi-steady contact (``parrt.quasi_steady_loop``; its error against the transient one:
``benchmarks/coupled_contact.py``). ``--grid coarse`` is a
10 mm x 6 brush grid (the table stays the reference tyre's). The tyre table is the test rig's,
cached (characterised the first time, a few minutes).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import time
from pathlib import Path

import numpy as np

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from parrt.parameters import load_tyre  # noqa: E402
from scenarios.coupled import run_coupled  # noqa: E402
from scenarios.coupling_comparison import agreement, run_two_stage  # noqa: E402
from scenarios.drive_command import load_drive_scenario  # noqa: E402
from scenarios.progress import progress_bar  # noqa: E402
from tracks import load_track  # noqa: E402
from vehicle.simulation import WHEELS  # noqa: E402
from vehicle.tyre import TableTyre  # noqa: E402

SCENARIO = ROOT / "scenarios" / "vehicles" / "ideal_track_drive.yaml"
TYRE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"
GRIDS = {"reference": (None, None), "coarse": (0.01, 6)}


def grid_of(text: str) -> tuple[float | None, int | None]:
    if text in GRIDS:
        return GRIDS[text]
    try:
        pitch, rows = text.split(",")
        return float(pitch), int(rows)
    except ValueError:
        raise SystemExit(f"--grid {text!r}: expected reference, coarse or PITCH,ROWS "
                         "(e.g. 0.01,10)") from None


def timed(label: str, function, *args, **kwargs):
    """Run a mode with a progress bar on stderr; returns the run and its wall time [s]."""
    with progress_bar(label, 100) as advance:
        def progress(stage: str, done: int, total: int) -> None:
            advance(int(100 * done / max(total, 1)))

        began = time.perf_counter()
        result = function(*args, progress=progress, **kwargs)
    return result, time.perf_counter() - began


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--duration", type=float, default=30.0,
                        help="simulated seconds from the start (0: the whole lap)")
    parser.add_argument("--grid", default="reference", help="reference, coarse or PITCH,ROWS")
    parser.add_argument("--track", type=Path, default=None,
                        help="track file (default the ideal track of the drive scenario)")
    parser.add_argument("--chunk", type=float, default=0.002, help="output chunk [s]")
    parser.add_argument("--table", type=Path, default=None,
                        help="tyre_table.nc for the cars (default the test rig's, cached)")
    parser.add_argument("--threads", type=int, default=1,
                        help="threads of the coupled run's four tyres (more than 1: the "
                             "one-thread coupled run is timed beside it)")
    parser.add_argument("--contact", choices=("transient", "quasi_steady"),
                        default="transient", help="the coupled tyres' contact")
    args = parser.parse_args()
    pitch, rows = grid_of(args.grid)
    until = args.duration if args.duration > 0.0 else None

    began = time.perf_counter()
    drive = load_drive_scenario(SCENARIO)
    print(f"tyre table: {drive.table_tyre.source} ({time.perf_counter() - began:.1f} s)")
    if args.track is not None:
        drive = dataclasses.replace(drive, track=load_track(args.track))
    if args.table is not None:
        drive = dataclasses.replace(drive, table_tyre=TableTyre.load(args.table))
        print(f"tyre table: {args.table}")
    tyre = load_tyre(TYRE)
    quiet = {"echo": lambda text: None}
    options = {"pitch": pitch, "rows": rows, **quiet}

    began = time.perf_counter()
    run_two_stage(drive, tyre, WHEELS[:1], args.chunk, until=0.02, **options)
    run_coupled(drive, tyre, WHEELS[:1], args.chunk, until=0.02, **options)
    print(f"compilation and warm-up: {time.perf_counter() - began:.1f} s")

    two_stage, wall_two_stage = timed("two-stage", run_two_stage, drive, tyre, WHEELS,
                                      args.chunk, until=until, **options)
    one_thread = None
    if args.threads > 1:
        run_coupled(drive, tyre, WHEELS[:1], args.chunk, until=0.02, threads=args.threads,
                    **options)
        one_thread, wall_one_thread = timed("coupled, 1 thread", run_coupled, drive, tyre,
                                            WHEELS, args.chunk, until=until,
                                            contact=args.contact, **options)
    coupled, wall_coupled = timed("coupled", run_coupled, drive, tyre, WHEELS, args.chunk,
                                  until=until, threads=args.threads, contact=args.contact,
                                  **options)
    if one_thread is not None:
        same = all(np.array_equal(a.wear_mass, b.wear_mass)
                   for a, b in zip(one_thread.states, coupled.states, strict=True))
        print(f"coupled on 1 thread: {wall_one_thread:.1f} s wall, real-time factor "
              f"{one_thread.summary['real_time_factor']:.3f}; on {args.threads} threads "
              f"{wall_coupled:.1f} s, {coupled.summary['real_time_factor']:.3f} (speed-up "
              f"{wall_one_thread / wall_coupled:.2f}); the same wear to the bit: {same}")
    summary = coupled.summary
    simulated = summary["simulated_s"]
    grid = summary["tyre_grid"]
    print(f"\n{drive.track.name}: {simulated:.2f} s simulated from the start "
          f"(distance {float(coupled.vehicle_run['distance'].values[-1]):.0f} m, top speed "
          f"{3.6 * float(coupled.vehicle_run['speed'].max()):.0f} km/h), brush grid {grid}, "
          f"vehicle step {1e3 * summary['vehicle_time_step_s']:.1f} ms, chunk "
          f"{1e3 * args.chunk:.0f} ms, contact {args.contact}"
          + (f" (transient update on {summary['transient_share']:.3f} of the steps)"
             if args.contact == "quasi_steady" else ""))
    if args.grid != "reference":
        print("note: the table is the reference grid's; the brush tyre is on the grid above")
    print("\nper wheel: mass lost [mg] and RMS of the brush tyre's Fx, Fy [N], coupled / "
          "two-stage")
    print(f"{'wheel':>5} {'mass c':>9} {'mass t':>9} {'ratio':>6} {'Fx c':>7} {'Fx t':>7} "
          f"{'ratio':>6} {'Fy c':>7} {'Fy t':>7} {'ratio':>6} | car on brush / table tyres: "
          f"RMS Fx, Fy ratio")
    figures = agreement(coupled, two_stage, WHEELS)
    worst = {"mass": 0.0, "force": 0.0}
    for k, wheel in enumerate(WHEELS):
        f = figures[wheel]
        rms = [float((run.tyre_runs[k][name] ** 2).mean() ** 0.5)
               for name in ("Fx", "Fy") for run in (coupled, two_stage)]
        print(f"{wheel:>5} {1e6 * f['mass_coupled_kg']:9.2f} {1e6 * f['mass_two_stage_kg']:9.2f} "
              f"{f['mass']:6.3f} {rms[0]:7.0f} {rms[1]:7.0f} {f['rms_fx']:6.3f} {rms[2]:7.0f} "
              f"{rms[3]:7.0f} {f['rms_fy']:6.3f} | {f['vehicle_rms_fx']:.3f}, "
              f"{f['vehicle_rms_fy']:.3f}")
        worst["mass"] = max(worst["mass"], abs(f["mass"] - 1.0))
        worst["force"] = max(worst["force"], abs(f["rms_fx"] - 1.0), abs(f["rms_fy"] - 1.0))
    print(f"largest difference: mass {100 * worst['mass']:.1f} % (limit 10 %), RMS force "
          f"{100 * worst['force']:.1f} % (limit 5 %)")
    loop = summary["wall_s"]
    brush = summary["wall_brush_s"]
    print(f"\ntwo-stage: {wall_two_stage:.1f} s wall (car on table tyres, then the four brush "
          f"tyres one after the other; real-time factor {simulated / wall_two_stage:.3f})")
    print(f"coupled:   {wall_coupled:.1f} s wall, of which the loop {loop:.1f} s: brush kernels "
          f"{brush:.1f} s ({100 * brush / loop:.0f} %), footprint look-ups and solves "
          f"{summary['wall_footprint_s']:.1f} s "
          f"({100 * summary['wall_footprint_s'] / loop:.0f} %), stepping matrices "
          f"{summary['wall_structure_s']:.2f} s, car and Python glue "
          f"{loop - brush - summary['wall_footprint_s'] - summary['wall_structure_s']:.1f} s; "
          f"everything but the brush kernels {100 * summary['overhead_share']:.0f} % of the "
          "loop")
    print(f"coupled real-time factor, four tyres: {summary['real_time_factor']:.3f} "
          f"(one tyre's share: {4 * simulated / brush:.2f} in its kernel; with threads the "
          "kernels' times overlap)")
    print(f"RESULT wall_two_stage_s={wall_two_stage:.1f} wall_coupled_s={wall_coupled:.1f} "
          f"rtf_coupled_four_tyres={summary['real_time_factor']:.3f} threads={args.threads} "
          f"contact={args.contact}")


if __name__ == "__main__":
    main()
