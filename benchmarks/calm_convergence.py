"""Grid and step convergence of the wear rate at the calm operating point.

0.5 deg slip angle, 0.3 % drive slip, 20 m/s, 4.5 kN, the reference tyre and its wear law
(``energy_rate``), 20 rows; the circumferential pitch halved from 10 mm, the step at 2 (the
default), 16 and 32 steps per pitch. Prints, in g/km (and the frictional power, Fx, Fy):

* independent brushes (``neighbour_coupling: 0``, rigid carcass) against their continuum limit,
  one tip ODE per row integrated by scipy (:mod:`tests.reference.brush_continuum`);
* the coupled tread (the reference), rigid carcass: the grid sequence at each step, successive
  differences and the Richardson limit of first order, ``2 w(p/2) - w(p)``;
* the same with the former fixed coupling ratio (5 % of every grid's element), which tends to
  independent brushes;
* rows across refined at 2.5 mm (rigid carcass, 8 steps per pitch);
* the free carcass (the steady state of docs/tyre.md's figures) at the default step and at 16
  steps per pitch, and at 1 deg and 1 % drive slip.

Ends with ``RESULT default_grid_error=<w(5 mm) / limit - 1, rigid, step-converged>
default_error=<the same at the default step, free carcass>``. Run:

    python benchmarks/calm_convergence.py

About five minutes on one core after compilation.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from parrt.model import TyreModel  # noqa: E402
from parrt.parameters import load_tyre  # noqa: E402
from parrt.rig import RigCondition, steady_state, time_step  # noqa: E402
from tests.reference.brush_continuum import independent_brush_limit  # noqa: E402

TYRE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"
CALM = RigCondition(20.0, math.radians(0.5), 0.003, 0.0, 4500.0)
OTHERS = {"1 deg": RigCondition(20.0, math.radians(1.0), 0.0, 0.0, 4500.0),
          "1 % drive slip": RigCondition(20.0, 0.0, 0.01, 0.0, 4500.0)}
PITCHES = (0.01, 0.005, 0.0025, 0.00125, 0.000625, 0.0003125)
ROWS = 20


def per_km(wear_rate: float) -> float:
    """kg/s at 20 m/s to g/km."""
    return wear_rate / CALM.speed * 1e6


def run(tyre, pitch: float, steps_per_pitch: int, rigid: bool = True):
    # the model's own grid override: the finest pitch lies below the tyre file's bound
    model = TyreModel(tyre, pitch=pitch, rows=ROWS)
    return steady_state(model, CALM, dt=time_step(model, CALM, steps_per_pitch), rigid=rigid)


def sequence(label: str, tyre, steps_per_pitch: int, pitches=PITCHES, rigid: bool = True
             ) -> list[float]:
    print(f"\n{label}, {steps_per_pitch} steps per pitch")
    values = []
    for pitch in pitches:
        result = run(tyre, pitch, steps_per_pitch, rigid)
        values.append(per_km(result.wear_rate))
        change = f"  change {values[-1] - values[-2]:+.5f}" if len(values) > 1 else ""
        print(f"  {pitch * 1e3:6.4g} mm: {values[-1]:.5f} g/km  "
              f"friction {result.friction_power:7.3f} W  Fx {result.fx:7.2f} N  "
              f"Fy {result.fy:8.2f} N{change}", flush=True)
    differences = [b - a for a, b in zip(values[:-1], values[1:], strict=True)]
    ratios = "  ".join(f"{b / a:.2f}" for a, b in zip(differences[:-1], differences[1:],
                                                      strict=True))
    print(f"  ratios of successive changes: {ratios}")
    richardson = 2 * values[-1] - values[-2]
    print(f"  Richardson limit (first order) from the two finest: {richardson:.5f}")
    return values


def main() -> None:
    tyre = load_tyre(TYRE)
    independent = tyre.replace(neighbour_coupling=0.0)
    power, wear = independent_brush_limit(TyreModel(independent, rows=ROWS), CALM)
    print(f"independent brushes, continuum limit (ODE per row): {per_km(wear):.5f} g/km, "
          f"friction {power:.3f} W")
    sequence("independent brushes, rigid carcass", independent, 8, PITCHES[:5])
    coupled = {spp: sequence("coupled tread (reference), rigid carcass", tyre, spp,
                             PITCHES if spp == 16 else PITCHES[:5])
               for spp in (2, 16, 32)}
    fixed = [per_km(run(tyre.replace(coupling_pitch=p), p, 16).wear_rate) for p in PITCHES[:5]]
    print("\nformer fixed ratio (5 % of every grid's element), rigid, 16 steps per pitch: "
          + "  ".join(f"{p * 1e3:.4g} mm: {w:.5f}" for p, w in zip(PITCHES, fixed, strict=False)))
    rows = []
    for n in (10, 20, 40, 80):
        model = TyreModel(tyre, pitch=0.0025, rows=n)
        rows.append(per_km(steady_state(model, CALM, dt=time_step(model, CALM, 8),
                                        rigid=True).wear_rate))
    print("\nrows across at 2.5 mm, rigid, 8 steps per pitch: "
          + "  ".join(f"{n}: {w:.5f}" for n, w in zip((10, 20, 40, 80), rows, strict=True)))
    limit = 2 * coupled[16][-1] - coupled[16][-2]
    free_default = sequence("free carcass", tyre, 2, PITCHES[:5], rigid=False)
    free_fine = sequence("free carcass", tyre, 16, PITCHES[:6], rigid=False)
    free_limit = 2 * free_fine[-1] - free_fine[-2]
    for label, condition in OTHERS.items():
        values = []
        for pitch in PITCHES[1:5]:
            model = TyreModel(tyre, pitch=pitch, rows=ROWS)
            values.append(steady_state(model, condition, dt=time_step(model, condition, 16))
                          .wear_rate / condition.speed * 1e6)
        model = TyreModel(tyre)
        default = steady_state(model, condition).wear_rate / condition.speed * 1e6
        other_limit = 2 * values[-1] - values[-2]
        print(f"\n{label}, free carcass, 16 steps per pitch, 5 to 0.625 mm: "
              + "  ".join(f"{w:.4f}" for w in values)
              + f" g/km; limit {other_limit:.4f}; default {default:.4f} "
              f"({default / other_limit - 1:+.1%})")
    print(f"\nRESULT default_grid_error={coupled[32][1] / limit - 1:+.4f} "
          f"default_error={free_default[1] / free_limit - 1:+.4f}")


if __name__ == "__main__":
    main()
