"""Why the inner front tyre keeps up with the outer one on the ideal track.

The car is driven over the ideal track on table tyres; for the chosen sections the front
wheels' hub histories drive the brush tyre twice: as the car drove them (the open
differential gives both front wheels the same drive torque, the brakes the same brake
torque), and with the same total front Fx shared in proportion to the wheel loads (as a
torque-sensing differential and load-proportional brakes would). Prints per section and wheel
the mean load, forces, slip and inclination the vehicle reports beside what the brush tyre
makes of them, and the tread mass lost in both cases. Run:

    python benchmarks/front_wear_split.py [--sections S4 S8] [--workers 2]

About a minute per section on two cores (S4 is 11 s simulated, S8 5 s).
"""

from __future__ import annotations

import argparse
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from parrt.simulate import HubHistory  # noqa: E402

DRIVE = ROOT / "scenarios" / "vehicles" / "ideal_track_drive.yaml"
TYRE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"


def _history(run, wheel: str, fx: np.ndarray | None = None) -> HubHistory:
    w = run.sel(wheel=wheel)
    return HubHistory(run["time"].values, np.maximum(w["hub_speed"].values, 0.0),
                      w["slip_angle"].values, w["slip_ratio"].values, w["camber"].values,
                      w["Fz"].values, w["Fx"].values if fx is None else fx, w["Fy"].values,
                      label=wheel)


def _job(history: HubHistory) -> tuple[float, float, float]:
    from parrt.model import TyreModel
    from parrt.parameters import load_tyre
    from parrt.simulate import simulate_history

    run, state = simulate_history(TyreModel(load_tyre(TYRE)), history, chunk=2e-3)
    return float(state.wear_mass.sum()), float(run["Fy"].mean()), float(
        run["friction_power"].mean())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sections", nargs="+", default=["S4", "S8"])
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    from scenarios.drive_command import load_drive_scenario, run_drive

    vehicle_run, _, _ = run_drive(load_drive_scenario(DRIVE, workers=args.workers))
    labels = [str(s) for s in vehicle_run["track_section"].values]
    for section in args.sections:
        inside = np.flatnonzero(vehicle_run["section_index"].values == labels.index(section))
        part = vehicle_run.isel(time=inside)
        fz = {w: part["Fz"].sel(wheel=w).values for w in ("LF", "RF")}
        front_fx = part["Fx"].sel(wheel="LF").values + part["Fx"].sel(wheel="RF").values
        cases = []
        for wheel in ("LF", "RF"):
            shared = front_fx * fz[wheel] / (fz["LF"] + fz["RF"])
            cases += [(wheel, "as driven", _history(part, wheel)),
                      (wheel, "load-shared Fx", _history(part, wheel, shared))]
        with ProcessPoolExecutor(max_workers=args.workers) as pool:
            outcomes = list(pool.map(_job, [c[2] for c in cases]))
        print(f"== {section}: {part['time'].values[-1] - part['time'].values[0]:.1f} s, "
              f"ax {part['ax'].values.mean():+.2f} m/s^2, "
              f"ay {part['ay'].values.mean():+.2f} m/s^2, "
              f"{part['speed'].values.mean() * 3.6:.0f} km/h")
        for (wheel, case, history), (mass, fy, power) in zip(cases, outcomes, strict=True):
            mu = np.hypot(history.fx, history.fy).mean() / history.fz.mean()
            print(f"  {wheel} {case:15s} Fz {history.fz.mean():6.0f} N"
                  f"  Fx {history.fx.mean():6.0f} N"
                  f"  Fy {history.fy.mean():6.0f} N (tyre {fy:6.0f})  |F|/Fz {mu:.2f}"
                  f"  alpha {np.degrees(history.slip_angle.mean()):+.2f} deg"
                  f"  gamma {np.degrees(history.camber.mean()):+.2f} deg"
                  f"  friction power {power:6.0f} W  lost {mass * 1e6:8.1f} mg")


if __name__ == "__main__":
    main()
