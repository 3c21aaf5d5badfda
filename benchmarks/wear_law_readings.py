"""The two readings of seed 002's covered area at the calm operating point.

The reference tyre's local law `power_law` counts the road the patch travels over as the
covered area (as a wear lab normalises it); `power_law_sliding` reads eq. 6 of seed 002
literally (covered length = sliding speed x dt). Both with the reference constants, at
0.5 deg slip angle, 0.3 % drive slip, 20 m/s and 4.5 kN (the point `k_1` was set at,
docs/tyre.md), on the full tyre at the default step; prints the wear of each and the `k_1`
the literal reading would need for the same wear. Run:

    python benchmarks/wear_law_readings.py

About half a minute after compilation.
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

TYRE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"
CALM = RigCondition(20.0, math.radians(0.5), 0.003, 0.0, 4500.0)


def main() -> None:
    tyre = load_tyre(TYRE)
    constants = tyre.wear.values
    per_km = {}
    for name in ("power_law", "power_law_sliding"):
        model = TyreModel(tyre.with_law("wear", name, k_1=constants["k_1"],
                                        k_2=constants["k_2"]))
        run = steady_state(model, CALM, dt=time_step(model, CALM))
        per_km[name] = run.wear_rate / CALM.speed * 1e6  # kg/s over m/s -> g/km
        print(f"{name:18s} {per_km[name]:.4f} g/km (k_1 = {constants['k_1']:g}, "
              f"k_2 = {constants['k_2']:g})")
    ratio = per_km["power_law_sliding"] / per_km["power_law"]
    print(f"literal reading / lab reading: {ratio:.3f}; the same wear with k_1 = "
          f"{constants['k_1'] / ratio:.3g}")
    print(f"RESULT sliding_to_lab_ratio={ratio:.4f}")


if __name__ == "__main__":
    main()
