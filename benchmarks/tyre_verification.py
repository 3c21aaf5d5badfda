"""Print the tyre model's verification figures (docs/tyre.md quotes them).

Analytic brush limits and their convergence with grid and step; energy closure in steady side
slip; the step-halving check; the reference tyre against its envelopes. Run:

    python benchmarks/tyre_verification.py
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from parrt import brush_theory
from parrt.model import TyreModel
from parrt.parameters import load_tyre
from parrt.rig import RigCondition, steady_state, step_response, time_step

ROOT = Path(__file__).resolve().parents[1]
TYRE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"
FZ = 4500.0


def analytic_limits() -> None:
    tyre = (load_tyre(TYRE).replace(neighbour_coupling=0.0, tan_delta=0.0)
            .with_law("friction", "coulomb", mu_s=1.0, mu_d=1.0)
            .with_law("footprint", "parabolic", half_length=0.07))
    speed, half = 0.5, 0.07
    angles = np.radians([0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0])
    print("analytic brush limits (Coulomb mu=1, rigid carcass, parabolic, 0.5 m/s)")
    print("pitch_mm rows  dt_ms  C_alpha_err  C_kappa_err  Fy_err/peak  Mz_err/peak  sliding_err")
    for pitch, rows in ((0.02, 4), (0.01, 8), (0.005, 16)):
        model = TyreModel(tyre, pitch=pitch, rows=rows)
        radius = model.rolling_radius(FZ)
        patch_pitch = radius * 2 * math.pi / model.grid.n_theta
        c_p = model.grid.stiffness.sum() / patch_pitch
        stiffness = brush_theory.slip_stiffness(c_p, half)
        dt = patch_pitch / (8 * speed)

        def run(alpha=0.0, kappa=0.0, model=model, dt=dt):
            return steady_state(model, RigCondition(speed, alpha, kappa, 0.0, FZ), rigid=True,
                                dt=dt)

        small = math.radians(0.01)
        c_alpha = -run(small).fy / math.tan(small)
        c_kappa = run(kappa=1e-4).fx / (1e-4 / (1 + 1e-4))
        results = [run(a) for a in angles]
        fy = np.array([r.fy for r in results])
        mz = np.array([r.mz for r in results])
        fy0 = brush_theory.lateral_force(angles, FZ, 1.0, c_p, half)
        mz0 = brush_theory.aligning_moment(angles, FZ, 1.0, c_p, half)
        sliding = abs(run(math.radians(30.0)).fy) / FZ - 1.0
        print(f"{pitch * 1e3:8.1f} {rows:4d} {dt * 1e3:6.2f} {c_alpha / stiffness - 1:+11.4%} "
              f"{c_kappa / stiffness - 1:+11.4%} {np.abs(fy - fy0).max() / np.abs(fy0).max():11.4%}"
              f" {np.abs(mz - mz0).max() / np.abs(mz0).max():11.4%} {sliding:+11.5%}")


def energy_and_step() -> None:
    model = TyreModel(load_tyre(TYRE))
    print("\nenergy in steady side slip, reference tyre, 20 m/s, 4500 N (rigid carcass: the "
          "hub power is |Fy| V sin(alpha))")
    print("alpha_deg  |Fy|V sin(a)_W  friction_W  damping_W  ring-down_W  closure  numerical_W")
    for degrees in (1.0, 3.0, 6.0):
        alpha = math.radians(degrees)
        r = steady_state(model, RigCondition(20.0, alpha, 0.0, 0.0, FZ), rigid=True)
        supplied = abs(r.fy) * 20.0 * math.sin(alpha)
        closure = (r.friction_power + r.damping_power + r.exit_power) / supplied
        print(f"{degrees:9.1f} {supplied:14.1f} {r.friction_power:11.1f} {r.damping_power:10.1f} "
              f"{r.exit_power:12.1f} {closure:8.4f} {r.numerical_power:12.1f}")
    condition = RigCondition(20.0, math.radians(3.0), 0.0, 0.0, FZ)
    dt = time_step(model, condition)
    coarse = steady_state(model, condition, dt=dt)
    fine = steady_state(model, condition, dt=dt / 2)
    print(f"\nstep halving at 3 deg (dt {dt * 1e6:.1f} -> {dt * 5e5:.1f} us): Fy "
          f"{coarse.fy:.1f} -> {fine.fy:.1f} N ({fine.fy / coarse.fy - 1:+.3%}), wear rate "
          f"{coarse.wear_rate * 1e6:.4f} -> {fine.wear_rate * 1e6:.4f} mg/s "
          f"({fine.wear_rate / coarse.wear_rate - 1:+.3%})")
    print("\nstep convergence at 3 deg (the edge band scales with the step, as by default)")
    print("steps_per_pitch  dt_us      Fy_N  change   wear_mg/s  change")
    previous = None
    for steps in (2, 4, 8, 16):
        dt = time_step(model, condition, steps)
        r = steady_state(model, condition, dt=dt)
        line = f"{steps:15d} {dt * 1e6:6.1f} {r.fy:9.1f} {{}} {r.wear_rate * 1e6:10.4f} {{}}"
        changes = ("       ", "       ") if previous is None else (
            f"{r.fy / previous.fy - 1:+7.3%}", f"{r.wear_rate / previous.wear_rate - 1:+7.3%}")
        print(line.format(*changes))
        previous = r


def envelopes() -> None:
    model = TyreModel(load_tyre(TYRE))
    print("\nreference tyre at 4500 N, 20 m/s (envelopes of DESIGN 5.1)")
    print(f"vertical stiffness       {model.vertical_stiffness() / 1e3:7.1f} kN/m   (180-250)")
    state, rows = None, []
    for degrees in (0.25, 1.0, 2.0, 4.0, 6.0, 10.0, 15.0):
        r = steady_state(model, RigCondition(20.0, math.radians(degrees), 0.0, 0.0, FZ),
                         state=state)
        state = r.state
        rows.append((degrees, r.fy, r.mz))
    c_alpha = -rows[0][1] / math.radians(rows[0][0])
    print(f"cornering stiffness      {c_alpha / 1e3:7.1f} kN/rad (50-90)")
    print(f"peak lateral friction    {max(-fy for _, fy, _ in rows) / FZ:7.3f}        (1.0-1.2)")
    length, _, _ = step_response(model, RigCondition(20.0, 0.0, 0.0, 0.0, FZ),
                                 RigCondition(20.0, math.radians(1.0), 0.0, 0.0, FZ),
                                 duration=0.15)
    print(f"lateral relaxation length{length:7.3f} m      (0.3-0.6)")
    print("pneumatic trail [mm] by slip angle: " + ", ".join(
        f"{d:g} deg {-mz / fy * 1e3:.1f}" for d, fy, mz in rows))


if __name__ == "__main__":
    analytic_limits()
    energy_and_step()
    envelopes()
