"""The default car and driver over the ideal track of seed 002 (Table 2): speed and figures.

One core, after compilation (the first run compiles and is timed apart); best of three runs.
Prints the check of the track against the car, the lap time beside Table 2's 73.6 s, the
per-section figures against Table 2, the path error, the real-time factor of the 14-DOF car, and
the speed of one step of the numba kernel against its numpy twin, and the understeer gradient of
a constant-radius test against the linear single-track prediction. Run:

    python benchmarks/vehicle_ideal_track.py [--table tyre_table.nc | --synthetic]

Without options the tyre is the reference 195/65 R15 characterised on the test rig (cached;
the first characterisation takes a few minutes); ``--synthetic`` uses the analytic test table of
``tests/vehicle`` instead.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from toolbox.inputs import load_yaml  # noqa: E402
from tracks import Section, Track, load_track  # noqa: E402
from vehicle import capability as cap  # noqa: E402
from vehicle import kernels as vk  # noqa: E402
from vehicle.datasets import to_dataset  # noqa: E402
from vehicle.driver import DriverParameters, SimulationSettings  # noqa: E402
from vehicle.metrics import section_metrics  # noqa: E402
from vehicle.parameters import load_vehicle, pack  # noqa: E402
from vehicle.path import sample  # noqa: E402
from vehicle.simulation import handling_curve, prepare, run  # noqa: E402
from vehicle.tyre import TableTyre  # noqa: E402

SCENARIO = ROOT / "scenarios" / "vehicles" / "ideal_track_drive.yaml"
TABLE2_LAP = 73.6


def load_tyre_table(args) -> TableTyre:
    if args.table:
        return TableTyre.load(args.table)
    if args.synthetic:
        from tests.vehicle.synthetic_table import make_table

        return TableTyre.from_dataset(make_table(), source="synthetic test table")
    from parrt.parameters import load_tyre
    from parrt.testrig import cached_table

    tyre_file = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"
    began = time.perf_counter()
    table, cached = cached_table(load_tyre(tyre_file), workers=os.cpu_count() or 1)
    print(f"tyre table: {tyre_file.name}, {'cached' if cached else 'characterised'} "
          f"in {time.perf_counter() - began:.1f} s")
    return TableTyre.from_dataset(table, source=str(tyre_file))


def step_speed(vehicle, tyre, n: int = 2000) -> tuple[float, float]:
    """Seconds per step of the numba forces+advance and of the numpy twin."""
    from tests.reference import vehicle_numpy as twin

    vp = pack(vehicle)
    table = tyre.kernel_arrays()
    state = np.zeros(vk.N_STATE)
    state[vk.S_U] = 25.0
    state[vk.S_OM:vk.S_OM + 4] = 25.0 / vehicle["rolling_radius"]
    state[vk.S_DELTA] = 0.02
    wq, acc = np.zeros((4, vk.N_WQ)), np.zeros(vk.N_ACC)
    s = state.copy()
    began = time.perf_counter()
    for _ in range(n):
        vk.vehicle_forces(s, 500.0, 0.0, vp, *table, wq, acc)
        vk.advance(s, wq, acc, vp, 1e-3)
    numba_step = (time.perf_counter() - began) / n
    s = state.copy()
    began = time.perf_counter()
    for _ in range(n // 10):
        w, a = twin.vehicle_forces(s, 500.0, 0.0, vp, table)
        s = twin.advance(s, w, a, vp, 1e-3)
    return numba_step, (time.perf_counter() - began) / (n // 10)


def understeer(vehicle, tyre, driver, settings) -> tuple[float, float, float]:
    """Constant radius 100 m, 5 -> 18 m/s over 2 km (ISO 4138 style): the car's understeer
    gradient over 0.3-2 and 0.3-3 m/s^2, and the linear single-track prediction [rad s2/m]."""
    track = Track("constant radius", (
        Section("lead", "straight", 60.0, 5.0, 5.0),
        Section("curve", "curve", 2000.0, 5.0, 18.0, radius=100.0, direction=1),
        Section("stop", "straight", 60.0, 18.0, 0.0)))
    path, findings, _ = prepare(sample(track, 0.5), vehicle, tyre, driver["planning_margin"])
    result = run(path, vehicle, tyre, driver, settings, findings=findings,
                 handling=handling_curve(vehicle, tyre))
    rec = result.record
    s = rec[:, vk.C_S]
    steady = (s > 110.0) & (s < 2040.0)
    ay, steer = rec[steady, vk.C_AY], rec[steady, vk.C_STEER]
    slopes = [np.polyfit(ay[(ay > 0.3) & (ay < high)], steer[(ay > 0.3) & (ay < high)], 1)[0]
              for high in (2.0, 3.0)]
    return slopes[0], slopes[1], cap.understeer_gradient(vehicle, tyre)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--table", help="a tyre_table.nc to use")
    parser.add_argument("--synthetic", action="store_true", help="analytic test table")
    args = parser.parse_args()
    scenario = load_yaml(SCENARIO)
    vehicle = load_vehicle(SCENARIO.parent / scenario["vehicle"])
    track = load_track(SCENARIO.parent / scenario["track"])
    driver = DriverParameters.from_dict(scenario["driver"], file=SCENARIO)
    settings = SimulationSettings.from_dict(scenario["simulation"], file=SCENARIO)
    tyre = load_tyre_table(args)
    print(f"vehicle: {vehicle.name}; track: {track.name}; tyre table: {tyre.source}")
    for problem in tyre.problems():
        print("  warning: " + problem)

    began = time.perf_counter()
    path, findings, _ = prepare(sample(track, 0.5), vehicle, tyre, driver["planning_margin"])
    handling = handling_curve(vehicle, tyre)
    print(f"track check and drivable target: {time.perf_counter() - began:.2f} s")
    for finding in findings:
        print("  " + finding.message())

    began = time.perf_counter()
    result = run(path, vehicle, tyre, driver, settings, findings=findings, handling=handling)
    print(f"first run (compiles the kernels unless cached): {time.perf_counter() - began:.1f} s")
    walls = []
    for _ in range(3):
        result = run(path, vehicle, tyre, driver, settings, findings=findings,
                     handling=handling)
        walls.append(result.wall_time)
    simulated = float(result.record[-1, vk.C_T])
    rtf = simulated / min(walls)
    steps = simulated / settings["time_step"]
    print(f"simulated {simulated:.1f} s in {min(walls):.3f} s (best of 3, step "
          f"{settings['time_step'] * 1e3:g} ms, {min(walls) / steps * 1e6:.2f} us per step "
          "with driver and recording)")
    print(f"lap time {result.lap_time:.2f} s (to rest at the end); Table 2 implies "
          f"{path.nominal_lap_time:.2f} s ({TABLE2_LAP} s rounded); the paper's text says 55 s")

    ds = to_dataset(result)
    print(f"\n{'section':8}{'follows':>8}{'v rms':>8}{'dV/dt':>8}{'Table2':>8}{'ax body':>9}"
          f"{'ay core':>9}{'nominal':>9}{'path max':>9}")
    for m in section_metrics(ds):
        print(f"{m['section']:8}{'yes' if m['followable'] else 'no':>8}"
              f"{m['speed_rms_error_kmh']:8.2f}{m['mean_dvdt']:8.2f}{m['nominal_ax']:8.2f}"
              f"{m['mean_ax']:9.2f}{m['peak_ay_core']:9.2f}{m['nominal_ay_core_max']:9.2f}"
              f"{m['path_max']:9.3f}")
    offset = ds["path_offset"].values
    shift = [m for m in section_metrics(ds) if m["section"] == "S6"]
    print(f"\npath error: {np.sqrt(np.mean(offset**2)):.3f} m RMS, {np.abs(offset).max():.3f} m "
          "peak" + (f"; lane change shift {shift[0]['lateral_shift']:.2f} m" if shift else ""))
    low, high, linear = understeer(vehicle, tyre, driver, settings)
    lin = cap.linear_handling(vehicle, tyre)
    c_eff = lin["effective_cornering_stiffness"]
    print(f"constant radius 100 m: understeer gradient {low * 1e3:.3f} (0.3-2 m/s^2), "
          f"{high * 1e3:.3f} (0.3-3 m/s^2) mrad s^2/m; linear single-track {linear * 1e3:.3f} "
          f"({low / linear - 1:+.1%}, {high / linear - 1:+.1%}); effective axle cornering "
          f"stiffness {c_eff[0] / 1e3:.0f} / {c_eff[1] / 1e3:.0f} kN/rad (tyres "
          f"{lin['front'].cornering_stiffness / 1e3:.0f} / "
          f"{lin['rear'].cornering_stiffness / 1e3:.0f})")
    numba_step, numpy_step = step_speed(vehicle, tyre)
    print(f"one chassis+tyre step called from Python: numba {numba_step * 1e6:.2f} us, numpy twin "
          f"{numpy_step * 1e6:.1f} us ({numpy_step / numba_step:.0f}x)")
    print(f"RESULT rtf_vehicle={rtf:.1f} lap_time_s={result.lap_time:.2f}")


if __name__ == "__main__":
    main()
