"""Coupled mode with the loop's quasi-steady contact against the transient update.

Drives the car of a drive scenario with the four brush tyres in the loop
(``scenarios.coupled``), once with every step transient and once with the quasi-steady contact
(``parrt.quasi_steady_loop``), over the same piece of track, after a short warm-up of each
(compilation, timed apart). Prints per wheel the mass lost and the RMS of the brush tyre's
Fx, Fy and Mz in both contacts and their differences (quasi-steady over transient, minus one),
the share of the steps the transient update ran, both wall times, and ends with

    RESULT rtf_transient= rtf_quasi_steady= speedup= transient_share= max_mass_error=
    max_rms_error=

Run (the whole ideal track, two threads: about three minutes on two idle cores; the calm route
about four):

    python benchmarks/coupled_contact.py [--drive scenarios/vehicles/calm_route_drive.yaml]
                                         [--duration 0] [--threads 2] [--first transient]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from parrt.parameters import load_tyre  # noqa: E402
from scenarios.contacts import CONTACT  # noqa: E402
from scenarios.coupled import run_coupled  # noqa: E402
from scenarios.drive_command import load_drive_scenario  # noqa: E402
from vehicle.simulation import WHEELS  # noqa: E402

DRIVE = ROOT / "scenarios" / "vehicles" / "ideal_track_drive.yaml"
TYRE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"
CHUNK = 0.002  # s


def rms(data, name: str) -> float:
    return float((data[name] ** 2).mean() ** 0.5)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--drive", type=Path, default=DRIVE, help="drive scenario")
    parser.add_argument("--duration", type=float, default=0.0,
                        help="simulated seconds from the start (0: the whole track)")
    parser.add_argument("--threads", type=int, default=2, help="threads of the four tyres")
    parser.add_argument("--first", choices=CONTACT.names(), default="quasi_steady",
                        help="which contact runs first")
    args = parser.parse_args()
    until = args.duration if args.duration > 0.0 else None
    drive = load_drive_scenario(args.drive)
    tyre = load_tyre(TYRE)
    quiet = {"echo": lambda text: None, "threads": args.threads}
    began = time.perf_counter()
    for contact in CONTACT.names():
        run_coupled(drive, tyre, WHEELS[:1], CHUNK, until=0.05, contact=contact, **quiet)
    print(f"compilation and warm-up: {time.perf_counter() - began:.1f} s", flush=True)
    order = [args.first, *(c for c in CONTACT.names() if c != args.first)]
    runs, walls = {}, {}
    for contact in order:
        began = time.perf_counter()
        runs[contact] = run_coupled(drive, tyre, WHEELS, CHUNK, until=until, contact=contact,
                                    **quiet)
        walls[contact] = time.perf_counter() - began
        print(f"{contact}: {walls[contact]:.1f} s wall, real-time factor "
              f"{runs[contact].summary['real_time_factor']:.3f}", flush=True)
    transient, quasi = runs["transient"], runs["quasi_steady"]
    simulated = transient.summary["simulated_s"]
    print(f"\n{drive.track.name}: {simulated:.1f} s simulated, {args.threads} thread(s); "
          f"quasi-steady over transient, minus one [%]")
    print(f"{'wheel':>5} {'mass t [mg]':>12} {'mass':>8} {'RMS Fx':>8} {'RMS Fy':>8} "
          f"{'RMS Mz':>8} {'transient share':>16}")
    worst_mass = worst_rms = 0.0
    for k, wheel in enumerate(WHEELS):
        mass_t = float(transient.states[k].wear_mass.sum())
        mass_q = float(quasi.states[k].wear_mass.sum())
        errors = [rms(quasi.tyre_runs[k], n) / rms(transient.tyre_runs[k], n) - 1.0
                  for n in ("Fx", "Fy", "Mz")]
        mass = mass_q / mass_t - 1.0
        worst_mass = max(worst_mass, abs(mass))
        worst_rms = max(worst_rms, *(abs(e) for e in errors))
        print(f"{wheel:>5} {1e6 * mass_t:12.2f} {100 * mass:+8.2f} "
              + " ".join(f"{100 * e:+8.2f}" for e in errors)
              + f" {quasi.tyre_runs[k].attrs['transient_share']:16.3f}")
    share = quasi.summary["transient_share"]
    rtf_t = transient.summary["real_time_factor"]
    rtf_q = quasi.summary["real_time_factor"]
    print(f"RESULT rtf_transient={rtf_t:.3f} rtf_quasi_steady={rtf_q:.3f} "
          f"speedup={walls['transient'] / walls['quasi_steady']:.2f} transient_share={share:.3f} "
          f"max_mass_error={worst_mass:.4f} max_rms_error={worst_rms:.4f}")


if __name__ == "__main__":
    main()
