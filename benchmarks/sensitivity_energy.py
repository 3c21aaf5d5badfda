"""Why a tread parameter moves wear: the steady energy balance of the virtual tyres.

The ±25 % sweep (docs/sensitivity.md) holds the car's path, so each virtual tyre must give
about the force the nominal one gave. This script puts the nominal tyre and each virtual tyre
of the named parameters on the test rig in steady side slip, finds the slip angle at which
it gives the same lateral force, and prints where the power put in goes (friction at the
brush tips, the tread's dampers, the elastic energy the brushes carry out of the trailing
edge), the share of the patch that slides and the wear rate:

    python benchmarks/sensitivity_energy.py [--fz 4000] [--fy 2500] [--speed 20]

A parameter that leaves the frictional power at a given force unchanged (the density: the
brush tips' inertia is nothing beside their stiffness at a pitch passing rate far below the
tread's own frequency) cannot move a wear law that is local in the frictional power.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from scipy.optimize import brentq

from parrt.model import TyreModel
from parrt.parameters import load_tyre
from parrt.rig import RigCondition, SteadyResult, steady_state

ROOT = Path(__file__).resolve().parents[1]
TYRE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"


def at_force(model: TyreModel, fz: float, fy: float, speed: float) -> tuple[float, SteadyResult]:
    """Slip angle [rad] at which the tyre gives lateral force ``-fy`` [N] in steady rolling,
    and the steady state there."""

    def gap(alpha: float) -> float:
        return -steady_state(model, RigCondition(speed, alpha, 0.0, 0.0, fz)).fy - fy

    alpha = brentq(gap, math.radians(0.05), math.radians(12.0), xtol=1e-6)
    return alpha, steady_state(model, RigCondition(speed, alpha, 0.0, 0.0, fz))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fz", type=float, default=4000.0, help="vertical load [N]")
    parser.add_argument("--fy", type=float, default=2500.0, help="lateral force held [N]")
    parser.add_argument("--speed", type=float, default=20.0, help="speed [m/s]")
    parser.add_argument("--parameters", default="rho,E_prime,tan_delta,K_sy",
                        help="comma-separated Table 1 symbols")
    args = parser.parse_args(argv)
    nominal = load_tyre(TYRE)
    print(f"steady side slip at Fz {args.fz:g} N, |Fy| {args.fy:g} N, {args.speed:g} m/s")
    print(f"{'tyre':>16} {'alpha deg':>9} {'P_in W':>8} {'friction':>8} {'damping':>8} "
          f"{'exit':>7} {'sliding':>7} {'wear mg/s':>9} {'change':>7}")
    reference = None
    rows = [("nominal", nominal)] + [
        (f"{symbol} x{factor:g}", nominal.replace(**{symbol: nominal[symbol] * factor}))
        for symbol in args.parameters.split(",") for factor in (0.75, 1.25)]
    for label, tyre in rows:
        alpha, s = at_force(TyreModel(tyre), args.fz, args.fy, args.speed)
        reference = s.wear_rate if reference is None else reference
        print(f"{label:>16} {math.degrees(alpha):9.3f} {s.input_power:8.0f} "
              f"{s.friction_power:8.0f} {s.damping_power:8.0f} {s.exit_power:7.0f} "
              f"{s.sliding_fraction:7.3f} {s.wear_rate * 1e6:9.4f} "
              f"{100.0 * (s.wear_rate / reference - 1.0):+6.1f}%")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
