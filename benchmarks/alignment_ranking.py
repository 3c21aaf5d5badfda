"""Which wheel wears most on the calm route, and how much of that the car's alignment decides.

Runs `scenarios/calm_route.yaml` (two-stage) for the default car and for variants of it, each a
copy of its vehicle file (for a probe, of its tyre file) changed in the figures named below, on
a coarse brush grid (10 mm x 12 rows unless `--pitch`, `--rows` say otherwise), and prints per
variant each wheel's mass relative to the most worn, the axles' wear per km, and, in the curves
(|ay| > 1 m/s^2), each wheel's mean lateral force and the share of its slip power
(|Fy V sin(alpha)| + |Fx V kappa|) that goes into friction. Run:

    python benchmarks/alignment_ranking.py [--variants default workshop ...] [--workers 2]

About 4 minutes per variant on one core (the variants run side by side, one per worker).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

VEHICLE = "peugeot_406_hdi_loaded.yaml"
TYRE = "reference_195_65_R15.yaml"
# the Peugeot 406 workshop figures (Revue technique automobile, geometry at the reference
# heights): front toe 0 +- 0.5 mm, camber 0 +- 30'; rear camber -1 deg 50' +- 30', toe-in
# 1.5 +- 0.5 mm for the axle, i.e. 0.75 mm per wheel over the 381 mm of a 15 in rim
WORKSHOP = {"camber_front": 0.0, "toe_front": 0.0, "camber_rear": -0.0320,
            "toe_rear": 0.75e-3 / 0.381}
VARIANTS: dict[str, tuple[str, dict[str, float]]] = {
    "default": ("default car (estimated alignment)", {}),
    "no_rear_toe": ("default, no static rear toe", {"toe_rear": 0.0}),
    "workshop": ("workshop alignment", WORKSHOP),
    "workshop_front_camber": ("workshop, front camber -30' (tolerance)",
                              {**WORKSHOP, "camber_front": -0.0087}),
    "workshop_front_toe": ("workshop, front toe-in 0.5 mm (tolerance)",
                           {**WORKSHOP, "toe_front": 0.25e-3 / 0.381}),
    "workshop_rear_toe_low": ("workshop, rear toe-in 1.0 mm (tolerance)",
                              {**WORKSHOP, "toe_rear": 0.5e-3 / 0.381}),
    "workshop_rear_camber": ("workshop, rear camber -1 deg 20' (tolerance)",
                             {**WORKSHOP, "camber_rear": -0.0233}),
    # kerb 1400 kg at 62 % front (1.03 m) and two 75 kg occupants at 1.25 m
    "two_occupants": ("two front occupants (1550 kg, 61 % front)",
                      {"mass": 1550.0, "cg_to_front_axle": 1.047}),
    "two_occupants_no_rear_toe": ("two front occupants, no static rear toe",
                                  {"mass": 1550.0, "cg_to_front_axle": 1.047, "toe_rear": 0.0}),
    # the default car on the brush tyre whose trailing band is sub-stepped (docs/tyre.md)
    "default_trailing_band": ("default car, tyre with trailing_substeps 8",
                              {"tyre:trailing_substeps": 8}),
    # a probe of the tyre, not a car: half the tread's loss factor lets the brushes leaving
    # the patch spring back faster, so more of their deflection is released in friction
    "workshop_tread_loss_half": ("workshop, tread loss factor 0.10 (probe)",
                                 {**WORKSHOP, "tyre:tan_delta": 0.10}),
}
WHEELS = ("LF", "RF", "LR", "RR")


def variant_files(folder: Path, changes: dict[str, float], pitch: float, rows: int) -> Path:
    """Copy the calm-route scenario with its car (or tyre) changed; returns the run scenario."""
    shutil.copytree(ROOT / "scenarios" / "vehicles", folder / "vehicles")
    shutil.copytree(ROOT / "scenarios" / "tracks", folder / "tracks")
    shutil.copytree(ROOT / "scenarios" / "tyres", folder / "tyres")
    for file, prefix in ((folder / "vehicles" / VEHICLE, ""),
                         (folder / "tyres" / TYRE, "tyre:")):
        text = file.read_text()
        for key, value in changes.items():
            if key.startswith("tyre:") != bool(prefix):
                continue
            name = key.removeprefix(prefix)
            text, count = re.subn(rf"^(\s*{name}:\s*)[-+0-9.eE]+", rf"\g<1>{value!r}", text,
                                  flags=re.MULTILINE)
            if count != 1:
                raise KeyError(f"{file.name}: no single line for {name!r}")
        file.write_text(text)
    scenario = folder / "calm_route.yaml"
    scenario.write_text((ROOT / "scenarios" / "calm_route.yaml").read_text()
                        + f"grid: {{pitch: {pitch!r}, rows: {rows}}}\n")
    return scenario


def run_variant(name: str, pitch: float, rows: int) -> dict[str, np.ndarray]:
    """Run one variant in a scratch folder; returns its figures per wheel."""
    from scenarios.pipeline import run_scenario

    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch)
        scenario = variant_files(folder, VARIANTS[name][1], pitch, rows)
        results, _ = run_scenario(scenario, folder / "out", workers=1)
        results = results.load()
    distance = results.attrs["distance_m"]
    mass = results["wear_mass"].sum(dim=("theta", "y")).values
    in_curve = np.abs(np.interp(results["tyre_time"].values, results["time"].values,
                                results["vehicle_ay"].values)) > 1.0
    speed = np.interp(results["tyre_time"].values, results["time"].values,
                      results["vehicle_speed"].values)
    fy_curve, friction_share = [], []
    for wheel in WHEELS:
        w = results.sel(wheel=wheel)
        slip_angle = np.interp(w["tyre_time"].values, w["time"].values,
                               w["hub_slip_angle"].values)
        slip_ratio = np.interp(w["tyre_time"].values, w["time"].values,
                               w["hub_slip_ratio"].values)
        slip_power = (np.abs(w["tyre_Fy"].values * speed * np.sin(slip_angle))
                      + np.abs(w["tyre_Fx"].values * speed * slip_ratio))
        fy_curve.append(np.abs(w["tyre_Fy"].values[in_curve]).mean())
        friction_share.append(w["tyre_friction_power"].values[in_curve].mean()
                              / slip_power[in_curve].mean())
    return {"mass_per_km": mass / distance * 1e3, "fy_curve": np.array(fy_curve),
            "friction_share": np.array(friction_share)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    parser.add_argument("--pitch", type=float, default=0.01, help="brush pitch [m]")
    parser.add_argument("--rows", type=int, default=12, help="lateral rows")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        futures = {name: pool.submit(run_variant, name, args.pitch, args.rows)
                   for name in args.variants}
        figures = {name: future.result() for name, future in futures.items()}
    print(f"calm route, grid {args.pitch * 1e3:g} mm x {args.rows} rows; mass relative to the "
          "most worn; axles in mg/km; curves (|ay| > 1 m/s^2): |Fy| [N] and friction share of "
          "the slip power")
    print(f"{'variant':48s} {'RF':>5s} {'LF':>5s} {'RR':>5s} {'LR':>5s} {'front':>6s} "
          f"{'rear':>6s}  {'|Fy| RF LF RR LR':>22s}  {'friction share RF LF RR LR':>27s}")
    orders = []
    for name, fig in figures.items():
        per_km = fig["mass_per_km"] * 1e6
        ratio = per_km / per_km.max()
        order = [WHEELS[k] for k in np.argsort(-per_km)]
        orders.append(f"{name}={'>'.join(order)}")
        pick = [1, 0, 3, 2]   # RF LF RR LR: outer front of the route's left-hand curves first
        print(f"{VARIANTS[name][0]:48s} " + " ".join(f"{ratio[k]:5.2f}" for k in pick)
              + f" {per_km[:2].sum():6.0f} {per_km[2:].sum():6.0f}  "
              + " ".join(f"{fig['fy_curve'][k]:5.0f}" for k in pick) + "  "
              + " ".join(f"{fig['friction_share'][k]:6.3f}" for k in pick))
    print("RESULT " + " ".join(orders))


if __name__ == "__main__":
    main()
