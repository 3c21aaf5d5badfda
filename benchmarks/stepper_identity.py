"""Bit-identity of the tyre step across a restructuring: rig, history simulation, coupled mode.

Runs a short piece of each route that advances the brush tyre and saves every output array to
one ``.npz``; run it on two checkouts and compare the two files to the last bit:

* the test rig: a steady state (flexible carcass, Broyden on the structure) and 20 ms of the
  transient tyre from it, at 3 deg slip, 5 % drive and 2 deg camber;
* simulation mode: 0.12 s of a synthetic hub history (from 2 to 20 m/s, a load and a slip
  angle that vary, the force tracking on), so that both the slow steps (``MAX_STEP``) and the
  pitch-limited ones and several footprint loads are crossed;
* coupled mode: the tiny test track of the integration tests (from rest, a curve, a stop, the
  analytic table of ``tests.vehicle.synthetic_table`` for the driver) and the first 1.5 s of
  the ideal track (``scenarios/vehicles/ideal_track_drive.yaml``, the test rig's cached table),
  both with the four brush tyres in the loop on a 10 mm x 6 grid.

Run (each checkout with its own code first on the path):

    PYTHONPATH=OLD python OLD/benchmarks/stepper_identity.py --save old.npz
    PYTHONPATH=NEW python NEW/benchmarks/stepper_identity.py --save new.npz --compare old.npz

``--compare`` prints, per array, ``identical`` or the largest absolute and relative
difference, and ends with ``RESULT identical=<n> different=<m>``.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from parrt.model import TyreModel  # noqa: E402
from parrt.parameters import load_tyre  # noqa: E402
from parrt.rig import RigCondition, simulate, steady_state  # noqa: E402
from parrt.simulate import HubHistory, simulate_history  # noqa: E402
from scenarios.coupled import run_coupled  # noqa: E402
from scenarios.drive_command import load_drive_scenario  # noqa: E402
from tests.integration.short_run import REFERENCE_TYRE, TINY_TRACK, write_run  # noqa: E402
from vehicle.simulation import WHEELS  # noqa: E402

IDEAL_DRIVE = ROOT / "scenarios" / "vehicles" / "ideal_track_drive.yaml"
CHUNK = 0.004  # s


def state_arrays(prefix: str, state) -> dict[str, np.ndarray]:
    names = ("kinematics", "flags", "pass_energy", "wear_mass", "rotation", "displacement",
             "velocity", "acceleration")
    return {f"{prefix}.state.{name}": np.asarray(getattr(state, name)) for name in names}


def dataset_arrays(prefix: str, data) -> dict[str, np.ndarray]:
    out = {f"{prefix}.{name}": np.asarray(data[name].values) for name in data.data_vars
           if np.asarray(data[name].values).dtype.kind in "fiub"}
    out[f"{prefix}.time"] = np.asarray(data["time"].values)
    return out


def rig_arrays(tyre) -> dict[str, np.ndarray]:
    model = TyreModel(tyre, pitch=0.01, rows=6)
    condition = RigCondition(20.0, np.radians(3.0), 0.05, np.radians(2.0), 4500.0)
    steady = steady_state(model, condition)
    out = {f"rig.steady.{name}": np.asarray(getattr(steady, name), dtype=float)
           for name in ("fx", "fy", "mz", "friction_power", "damping_power", "exit_power",
                        "input_power", "numerical_power", "wear_rate", "sliding_fraction",
                        "plate_yaw")}
    out.update(state_arrays("rig.steady", steady.state))
    run = simulate(model, condition, 0.02, state=steady.state.copy())
    out["rig.transient.totals"] = run.totals
    out["rig.transient.structure"] = run.structure
    out["rig.transient.wheel_forces"] = np.stack(run.wheel_forces())
    out.update(state_arrays("rig.transient", run.state))
    fresh = simulate(model, condition, 0.01)  # from the static start under the load
    out["rig.fresh.totals"] = fresh.totals
    out["rig.fresh.structure"] = fresh.structure
    return out


def history_arrays(tyre) -> dict[str, np.ndarray]:
    model = TyreModel(tyre, pitch=0.01, rows=6)
    time = np.linspace(0.0, 0.12, 61)
    share = time / time[-1]
    history = HubHistory(time, 2.0 + 18.0 * share, np.radians(2.0) * np.sin(40.0 * time),
                         0.02 * share, np.radians(-1.0) + 0.0 * time,
                         4000.0 + 900.0 * np.sin(25.0 * time),
                         fx=300.0 + 200.0 * share, fy=-800.0 * np.sin(40.0 * time),
                         label="LF")
    data, state = simulate_history(model, history, chunk=0.002)
    return {**dataset_arrays("history", data), **state_arrays("history", state)}


def coupled_arrays(tyre) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    with tempfile.TemporaryDirectory() as folder:
        write_run(Path(folder), TINY_TRACK)
        runs = {"tiny": (load_drive_scenario(Path(folder) / "drive.yaml"), None),
                "ideal": (load_drive_scenario(IDEAL_DRIVE), 1.5)}
        for label, (drive, until) in runs.items():
            run = run_coupled(drive, tyre, WHEELS, CHUNK, until=until, pitch=0.01, rows=6,
                              echo=lambda text: None)
            out.update(dataset_arrays(f"coupled.{label}.vehicle", run.vehicle_run))
            for wheel, data, state in zip(WHEELS, run.tyre_runs, run.states, strict=True):
                out.update(dataset_arrays(f"coupled.{label}.{wheel}", data))
                out.update(state_arrays(f"coupled.{label}.{wheel}", state))
    return out


def compare(new: dict[str, np.ndarray], old_file: Path) -> None:
    old = dict(np.load(old_file))
    identical = different = 0
    for name in sorted(set(old) | set(new)):
        if name not in old or name not in new:
            print(f"{name}: only in {'the new' if name in new else 'the old'} run")
            different += 1
            continue
        a, b = np.asarray(new[name]), np.asarray(old[name])
        if a.shape == b.shape and a.tobytes() == b.tobytes():
            identical += 1
            continue
        different += 1
        if a.shape != b.shape:
            print(f"{name}: shape {a.shape} against {b.shape}")
            continue
        diff = np.abs(a.astype(float) - b.astype(float))
        scale = np.max(np.abs(b.astype(float)))
        relative = diff.max() / scale if scale > 0 else float("nan")
        print(f"{name}: max |difference| {diff.max():.3g}, {relative:.3g} of the largest value")
    print(f"RESULT identical={identical} different={different}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--save", type=Path, required=True, help="where the arrays go (.npz)")
    parser.add_argument("--compare", type=Path, default=None,
                        help="the .npz of the other checkout, to compare with")
    args = parser.parse_args()
    tyre = load_tyre(REFERENCE_TYRE)
    arrays = {**rig_arrays(tyre), **history_arrays(tyre), **coupled_arrays(tyre)}
    np.savez(args.save, **arrays)
    print(f"{len(arrays)} arrays saved to {args.save}")
    if args.compare is not None:
        compare(arrays, args.compare)


if __name__ == "__main__":
    main()
