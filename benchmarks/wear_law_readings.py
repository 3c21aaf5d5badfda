"""Three readings of the local wear law, and which of them the brush grid can converge.

Seed 002's law (eq. 5) gives mass per covered area ``k_1 w**k_2`` of the frictional power
density w; how a brush's covered area is counted is the reading:

* ``energy_rate`` (the reference tyre's, eq. 13 of seed 000): the same power law per unit of
  rubber area and time, so each brush's wear depends on its own state only;
* ``power_law`` (lab reading): a patch row covers road at the patch's travel speed, shared
  among the row's brushes in contact;
* ``power_law_sliding_distance`` (eq. 6 of seed 002 with the sliding speed's magnitude for
  its v_x): each brush covers its width times the distance it slides.

Each is run at a calm operating point (0.5 deg slip angle, 0.3 % drive slip) and at 3 deg, at
20 m/s and 4.5 kN, on the full tyre at the default step, with the circumferential pitch
halved twice from 10 mm; prints the wear in g/km and the change with each halving, and ends
with

    RESULT sliding_halving_ratio=<wear at 2.5 mm / wear at 5 mm, sliding distance, 3 deg>
           reference_halving_ratio=<the same for the reference law>

The sliding-distance reading counts every brush of a row as covering its own strip of road, so
its wear grows as 1/pitch; a grid-converged law gives a ratio near 1. Run:

    python benchmarks/wear_law_readings.py

About two minutes on one core after compilation.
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
from tests.reference.wear_numpy import FORMER_POWER_LAW_CONSTANTS  # noqa: E402

TYRE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"
CONDITIONS = {"calm (0.5 deg, 0.3 % drive slip)": RigCondition(20.0, math.radians(0.5), 0.003,
                                                                 0.0, 4500.0),
              "3 deg": RigCondition(20.0, math.radians(3.0), 0.0, 0.0, 4500.0)}
# (pitch [m], lateral rows): the rows stay at the reference tyre's 20 once the pitch is fine
GRIDS = ((0.01, 12), (0.005, 20), (0.0025, 20))
POWER_LAW = FORMER_POWER_LAW_CONSTANTS


def readings(reference) -> dict[str, tuple[str, dict[str, float]]]:
    """Wear law name and constants of each reading."""
    return {"energy_rate (reference)": (reference.wear.name, dict(reference.wear.values)),
            "power_law (lab reading)": ("power_law", POWER_LAW),
            "power_law_sliding_distance": ("power_law_sliding_distance", POWER_LAW)}


def main() -> None:
    tyre = load_tyre(TYRE)
    ratios = {}
    for label, (name, constants) in readings(tyre).items():
        print(f"\n{label}: {constants}")
        for point, condition in CONDITIONS.items():
            per_km = []
            for pitch, rows in GRIDS:
                model = TyreModel(tyre.replace(circumferential_pitch=pitch, lateral_rows=rows)
                                  .with_law("wear", name, **constants))
                run = steady_state(model, condition, dt=time_step(model, condition))
                per_km.append(run.wear_rate / condition.speed * 1e6)  # kg/s over m/s -> g/km
            changes = "  ".join(f"x{b / a:.3f}"
                                for a, b in zip(per_km[:-1], per_km[1:], strict=True))
            cells = "  ".join(f"{pitch * 1e3:.1f} mm: {value:.4g}"
                              for (pitch, _), value in zip(GRIDS, per_km, strict=True))
            print(f"  {point:34s} g/km  {cells}   halvings {changes}")
            ratios[(label, point)] = per_km[2] / per_km[1]
    print(f"RESULT sliding_halving_ratio={ratios[('power_law_sliding_distance', '3 deg')]:.3f} "
          f"reference_halving_ratio={ratios[('energy_rate (reference)', '3 deg')]:.3f}")


if __name__ == "__main__":
    main()
