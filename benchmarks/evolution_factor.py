"""What seed 000's evolution factor f_w does to the reference tyre's wear, and the nodal area
its energy E_w0 refers to.

Seed 000 (eqs. 16-17, Table 6) multiplies the frictional power by
``f_w = tanh(E_f 0.5 ln((2-p_w)/p_w) / E_w0)`` per FE contact node, ``E_f`` the energy the node
has dissipated since it entered the contact and ``E_w0 = 2.879 N mm`` an energy: f_w reaches
``1 - p_w`` once the node has dissipated ``E_w0``. A brush compares its pass energy per area
with ``E_w0 / A_node``; the seed does not state its nodal area ``A_node``.

Part 1 bounds it with the seed's own short-distance tests (Table 4: Grosch wheel segments at
Fz = 75 N sliding 5 mm/s over strokes of 4 to 48 mm, whose wear rate ramps up to a plateau
within those strokes). On a stroke of length s at pressure p and friction mu a node dissipates
``mu p A_node s``, and the wear rate of the stroke relative to the plateau is the mean of f_w
over it, ``ln(cosh x) / x`` with ``x = 0.5 ln((2-p_w)/p_w) mu p s A_node / E_w0``. "Still
ramping at 4 mm" is read as a mean below 0.9 at s = 4 mm, "on the plateau at 48 mm" as a
mean above 0.9 at s = 48 mm. The contact pressure of the segment is not given: it is taken
between 75 N shared by two glued 19 mm segments over the 15 mm contact length of the LAT
wheel (Figs. 15-17, the largest contact the seed shows) and 75 N on one segment over a third
of it; mu is Huemer's law (Table 5) at 5 mm/s at those pressures.

Part 2 runs the reference tyre at 20 m/s, 4.5 kN, at the calm point (0.5 deg, 0.3 % drive
slip) and at 1, 3 and 6 deg, under the plain law and with f_w at the ends and the middle of
that range, and prints the ratio (with f_w / without). Ends with

    RESULT node_area_low_mm2=.. node_area_high_mm2=.. calm_factor=.. factor_3deg=..

the factors at the reference A_node (parrt.wear.SEED_000_EVOLUTION). Run:

    python benchmarks/evolution_factor.py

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
from parrt.wear import SEED_000_EVOLUTION  # noqa: E402

TYRE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"
HUEMER = {"a": 5.109363, "b": -4.330187, "c": 3.411753, "n": 1.758465, "m": 10.64962,
          "alpha": -2.016165, "beta": 5.882340}  # Table 5 of seed 000, p in N/mm2, v in mm/s
E_W0 = 2.879  # N mm (Table 6)
P_W = 0.03
FZ_SEGMENT = 75.0  # N (Table 4)
SEGMENT_WIDTH, LAT_CONTACT_LENGTH = 19.0, 15.0  # mm (Figs. 15-17)
SEGMENT_SPEED = 5.0  # mm/s (Table 4, reference)
FIRST_STROKE, LAST_STROKE = 4.0, 48.0  # mm
PLATEAU_SHARE = 0.9
CONDITIONS = {"calm (0.5 deg, 0.3 % drive slip)": RigCondition(20.0, math.radians(0.5), 0.003,
                                                                 0.0, 4500.0),
              "1 deg": RigCondition(20.0, math.radians(1.0), 0.0, 0.0, 4500.0),
              "3 deg": RigCondition(20.0, math.radians(3.0), 0.0, 0.0, 4500.0),
              "6 deg": RigCondition(20.0, math.radians(6.0), 0.0, 0.0, 4500.0)}


def huemer_mu(pressure: float, speed: float) -> float:
    """Huemer friction coefficient at pressure [N/mm2] and sliding speed [mm/s] (eq. 10)."""
    h = HUEMER
    c_p = h["alpha"] * pressure ** (h["n"] - 1.0) + h["beta"]
    return c_p / (h["a"] + h["b"] / speed ** (1.0 / h["m"]) + h["c"] / speed ** (2.0 / h["m"]))


def stroke_argument(share: float) -> float:
    """x at which the mean of tanh over [0, x], ln(cosh x)/x, equals ``share``."""
    low, high = 1e-6, 100.0
    for _ in range(200):
        mid = 0.5 * (low + high)
        if math.log(math.cosh(mid)) / mid < share:
            low = mid
        else:
            high = mid
    return 0.5 * (low + high)


def node_area_range() -> tuple[float, float]:
    """Nodal areas [mm2] consistent with Table 4's ramp, over the pressure range."""
    shape = 0.5 * math.log((2.0 - P_W) / P_W)
    x_90 = stroke_argument(PLATEAU_SHARE)
    pressures = (FZ_SEGMENT / (2.0 * SEGMENT_WIDTH * LAT_CONTACT_LENGTH),
                 FZ_SEGMENT / (SEGMENT_WIDTH * LAT_CONTACT_LENGTH / 3.0))
    bounds = []
    for p in pressures:
        mu = huemer_mu(p, SEGMENT_SPEED)
        # still ramping at the first stroke: x(4 mm) <= x_90; plateau at the last: x(48) >= x_90
        largest = x_90 * E_W0 / (shape * mu * p * FIRST_STROKE)
        smallest = x_90 * E_W0 / (shape * mu * p * LAST_STROKE)
        print(f"  p = {p:.3f} N/mm2, mu = {mu:.3f}: A_node {smallest:.2f} to {largest:.2f} mm2 "
              f"(E_w0/A_node {E_W0 / largest:.2f} to {E_W0 / smallest:.2f} N/mm)")
        bounds += [smallest, largest]
    return min(bounds), max(bounds)


def main() -> None:
    print("Part 1: nodal areas consistent with the short-distance tests (Table 4)")
    low, high = node_area_range()
    middle = math.sqrt(low * high)
    print(f"  range {low:.2f} to {high:.2f} mm2, geometric middle {middle:.2f} mm2; "
          f"reference A_node {SEED_000_EVOLUTION['A_node'] * 1e6:g} mm2")
    tyre = load_tyre(TYRE)
    plain = dict(tyre.wear.values)
    areas = (low * 1e-6, SEED_000_EVOLUTION["A_node"], high * 1e-6)
    print("\nPart 2: reference tyre, 20 m/s, 4.5 kN, default grid and step")
    factors = {}
    for point, condition in CONDITIONS.items():
        model = TyreModel(tyre)
        base = steady_state(model, condition, dt=time_step(model, condition)).wear_rate
        cells = []
        for area in areas:
            evolution = {**plain, **SEED_000_EVOLUTION, "A_node": area}
            model = TyreModel(tyre.with_law("wear", "energy_rate_evolution", **evolution))
            run = steady_state(model, condition, dt=time_step(model, condition))
            factor = run.wear_rate / base
            factors[(point, area)] = factor
            cells.append(f"A_node {area * 1e6:.2f} mm2: x{factor:.4f}")
        print(f"  {point:34s} plain {base / condition.speed * 1e6:.4g} g/km   "
              + "   ".join(cells))
    reference = SEED_000_EVOLUTION["A_node"]
    print(f"RESULT node_area_low_mm2={low:.2f} node_area_high_mm2={high:.2f} "
          f"calm_factor={factors[(next(iter(CONDITIONS)), reference)]:.4f} "
          f"factor_3deg={factors[('3 deg', reference)]:.4f}")


if __name__ == "__main__":
    main()
