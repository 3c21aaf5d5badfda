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
that range, and prints the ratio (with f_w / without).

Part 3 puts the reference tread on an LAT100-like patch: the protocol's speeds and slip angles
(Table 3), a 15 mm parabolic patch at the LAT wheel's mean pressure (75 N over 19 mm x 15 mm;
the tyre file's bounds ask for a tread 50 mm wide, so the load is scaled to it), no voids,
Huemer friction (Table 5), the structure rigid; it prints how many times the plain law's wear
exceeds that with f_w at the reference A_node, to compare with seed 000's "up to 25 times".
The tread's brushes are the reference tyre's 8 mm blocks, not a solid wheel's rubber. Ends
with

    RESULT node_area_low_mm2=.. node_area_high_mm2=.. calm_factor=.. factor_3deg=..
           lat_overestimate_min=.. lat_overestimate_max=..

the factors at the reference A_node (parrt.wear.SEED_000_EVOLUTION). Run:

    python benchmarks/evolution_factor.py

About three minutes on one core after compilation.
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


# LAT100 protocol (Table 3): speed [km/h], slip angle [deg]
LAT_CONDITIONS = ((25.0, 16.0), (12.0, 16.0), (2.5, 13.0), (25.0, 9.0), (12.0, 9.0), (2.5, 9.0),
                  (25.0, 5.5), (12.0, 5.5), (2.5, 5.5))
LAT_WIDTH = 0.05  # m: the narrowest tread the tyre file accepts


def lat_overestimates(tyre) -> list[float]:
    """Plain wear over wear with f_w on an LAT100-like patch, for each protocol condition."""
    pressure = FZ_SEGMENT / (SEGMENT_WIDTH * LAT_CONTACT_LENGTH) * 1e6  # Pa
    length = LAT_CONTACT_LENGTH * 1e-3
    fz = pressure * LAT_WIDTH * length
    patch = (tyre.replace(unloaded_radius=0.15, tread_width=LAT_WIDTH, land_ratio=1.0,
                          circumferential_pitch=0.001, lateral_rows=6)
             .with_law("friction", "huemer", **HUEMER)
             .with_law("footprint", "parabolic", half_length=length / 2.0))
    plain = dict(tyre.wear.values)
    ratios = []
    for kmh, degrees in LAT_CONDITIONS:
        condition = RigCondition(kmh / 3.6, math.radians(degrees), 0.0, 0.0, fz)
        rates = [steady_state(TyreModel(patch.with_law("wear", law, **values)), condition,
                              rigid=True).wear_rate
                 for law, values in (("energy_rate", plain),
                                     ("energy_rate_evolution",
                                      {**plain, **SEED_000_EVOLUTION}))]
        ratios.append(rates[0] / rates[1])
        print(f"  {kmh:4.1f} km/h {degrees:4.1f} deg: plain / with f_w = {ratios[-1]:.1f}")
    return ratios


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
    print("\nPart 3: the reference tread on an LAT100-like patch (Table 3 conditions)")
    lat = lat_overestimates(tyre)
    reference = SEED_000_EVOLUTION["A_node"]
    print(f"RESULT node_area_low_mm2={low:.2f} node_area_high_mm2={high:.2f} "
          f"calm_factor={factors[(next(iter(CONDITIONS)), reference)]:.4f} "
          f"factor_3deg={factors[('3 deg', reference)]:.4f} "
          f"lat_overestimate_min={min(lat):.1f} lat_overestimate_max={max(lat):.1f}")


if __name__ == "__main__":
    main()
