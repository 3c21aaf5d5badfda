"""Bit-for-bit comparison of the tyre kernels' outputs between two versions of the code.

Runs, on whatever ``parrt`` is importable (so ``PYTHONPATH`` chooses the version):

* a test-rig point: the reference tyre on its reference grid cornering at 3 deg with 5 % drive
  slip and 1 deg camber, 20 m/s, 4500 N, 300 steps from rest (:func:`parrt.rig.simulate`);
* a brush-tyre history: 10 ms of a hub history whose slip angle, slip ratio, camber and load
  all change (:func:`parrt.simulate.simulate_history`, force tracking on), a few hundred steps;
* the time loop :func:`parrt.kernels.advance_tyre` directly, 200 steps on a 10 mm grid, for
  every friction law, every wear law, coupled and independent brushes, a rigid and an elastic
  carcass and the sub-stepped trailing band;
* the scalar law kernels (friction coefficient, static friction, friction table, sliding-speed
  solve, wear increment) of every law on fixed inputs;

and saves every output array (forces and moments, powers, wear mass per brush and per step, the
brush states and the structure) to a ``.npz`` file, or compares them with one saved before,
array by array and bit by bit (``NaN`` and signed zeros included). To compare a change with
commit ``REV``::

    git worktree add /tmp/old REV
    PYTHONPATH=/tmp/old python benchmarks/restructure_identity.py --save /tmp/old.npz
    PYTHONPATH=$PWD python benchmarks/restructure_identity.py --against /tmp/old.npz

The script takes about 15 s, most of it compiling the kernels on a version's first run.
Result on the restructuring of the kernels into a package (5ae7ebb against its successor): 142
arrays, 240096 values, none differing in any bit.
"""

from __future__ import annotations

import argparse
import hashlib
import math
import os
import sys
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import parrt  # noqa: E402
from parrt import kernels  # noqa: E402
from parrt.friction import FRICTION_LAWS  # noqa: E402
from parrt.model import TyreModel  # noqa: E402
from parrt.parameters import load_tyre  # noqa: E402
from parrt.rig import RigCondition, simulate, time_step  # noqa: E402

try:  # where the tyre step lives since it has its own module, and before
    from parrt.stepper import trailing_band
except ImportError:
    from parrt.rig import trailing_band
from parrt.simulate import HubHistory, simulate_history  # noqa: E402
from parrt.wear import WEAR_LAWS  # noqa: E402

ROOT = Path(parrt.__file__).resolve().parents[1]
TYRE_FILE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"
# law parameters besides the reference tyre's own (Savkoor friction, energy-rate wear): Table 5
# of seed 000 for Huemer, a Coulomb pair, and constants of the order of the tests'
HUEMER = {"a": 5.109363, "b": -4.330187, "c": 3.411753, "n": 1.758465, "m": 10.64962,
          "alpha": -2.016165, "beta": 5.882340}
COULOMB = {"mu_s": 1.0, "mu_d": 0.8}
ENERGY_RATE = {"k_w": 3.855e-11, "a_w": 1.1017}
WEAR_VALUES = {"none": {}, "power_law": {"k_1": 1.5e-10, "k_2": 1.25},
               "power_law_sliding_distance": {"k_1": 1.5e-10, "k_2": 1.25},
               "energy_rate": ENERGY_RATE,
               "energy_rate_evolution": {**ENERGY_RATE, "E_w0": 2.879e-3, "A_node": 2e-6,
                                         "p_w": 0.03},
               "archard": {"k": 2e-13}}
# (friction, wear, coupling, rigid, trailing sub-steps) of the direct time-loop runs
LOOP_CASES = [("savkoor", "energy_rate", None, False, 1),
              ("savkoor", "energy_rate", None, False, 8),
              ("savkoor", "power_law", None, True, 1),
              ("savkoor", "energy_rate_evolution", 0.0, False, 1),
              ("huemer", "archard", None, False, 3),
              ("huemer", "power_law_sliding_distance", 0.0, True, 1),
              ("coulomb", "energy_rate", 0.0, False, 1),
              ("coulomb", "power_law", None, True, 4),
              ("none", "none", None, False, 1)]


def friction_values(tyre, name: str) -> dict[str, float]:
    """Parameter values of a friction law for these runs."""
    return {"none": {}, "savkoor": dict(tyre.friction.values), "huemer": HUEMER,
            "coulomb": COULOMB}[name]


def state_arrays(prefix: str, state) -> dict[str, np.ndarray]:
    """Every array of a tyre state."""
    return {f"{prefix}/{name}": np.array(getattr(state, name)) for name in (
        "rotation", "kinematics", "flags", "pass_energy", "wear_mass", "displacement",
        "velocity", "acceleration")}


def rig_point(tyre) -> dict[str, np.ndarray]:
    """300 steps of the reference tyre at a combined-slip point from rest."""
    model = TyreModel(tyre)
    condition = RigCondition(20.0, math.radians(3.0), 0.05, math.radians(1.0), 4500.0)
    dt = time_step(model, condition)
    run = simulate(model, condition, 300 * dt)
    return {"rig/totals": run.totals, "rig/structure": run.structure,
            **state_arrays("rig/state", run.state)}


def history_run(tyre) -> dict[str, np.ndarray]:
    """10 ms of a hub history on a 5 mm grid, every input changing."""
    model = TyreModel(tyre, pitch=0.005, rows=8)
    time = np.linspace(0.0, 0.01, 6)
    history = HubHistory(time, np.full(6, 15.0), np.radians([0.0, 1.0, 3.0, 4.0, 2.0, -1.0]),
                         np.array([0.0, 0.02, 0.05, -0.03, -0.05, 0.0]),
                         np.radians([0.0, 0.5, 1.0, 2.0, 1.0, 0.0]),
                         np.array([3000.0, 3500.0, 4500.0, 5200.0, 4800.0, 4000.0]),
                         fx=np.array([0.0, 300.0, 800.0, -500.0, -900.0, 0.0]),
                         fy=np.array([0.0, -600.0, -1800.0, -2500.0, -1200.0, 500.0]))
    dataset, state = simulate_history(model, history, chunk=1e-3)
    out = {f"history/{name}": np.asarray(dataset[name].values)
           for name in sorted(dataset.data_vars)}
    return {**out, **state_arrays("history/state", state)}


def loop_runs(tyre) -> dict[str, np.ndarray]:
    """:func:`parrt.kernels.advance_tyre` for each of :data:`LOOP_CASES`, 200 steps."""
    out = {}
    for friction, wear, coupling, rigid, band_substeps in LOOP_CASES:
        chosen = (tyre.with_law("friction", friction, **friction_values(tyre, friction))
                  .with_law("wear", wear, **WEAR_VALUES[wear]))
        if coupling is not None:
            chosen = chosen.replace(neighbour_coupling=coupling)
        model = TyreModel(chosen, pitch=0.01, rows=4)
        grid = model.grid
        fz = 4500.0
        footprint = model.footprint(fz)
        radius = model.rolling_radius(fz)
        slip_angle, slip_ratio, camber = math.radians(3.0), 0.05, math.radians(2.0)
        hub_vx, hub_vy = 10.0 * math.cos(slip_angle), 10.0 * math.sin(slip_angle)
        spin = hub_vx * (1.0 + slip_ratio) / radius
        dt = radius * 2.0 * math.pi / grid.n_theta / (2.0 * spin * radius)
        structure = model.structure(fz, spin)
        state = model.new_state()
        state.rotation[0] = 0.123
        if rigid:
            state.displacement[kernels.PLATE_YAW] = 0.01
        else:
            force = np.zeros(kernels.N_STRUCTURE)
            force[kernels.RING_Z] = fz
            state.displacement[:] = structure.static_deflection(force)
        n_steps = 200
        totals = np.zeros((n_steps, kernels.N_TOTALS))
        record = np.zeros((n_steps, kernels.N_STRUCTURE))
        kernels.advance_tyre(
            n_steps, dt, state.rotation, state.kinematics, state.flags, state.pass_energy,
            state.wear_mass, grid.y_centres, footprint.pressure, model.factor_grid(footprint),
            footprint.x0, footprint.dx, 1.0, footprint.lead, footprint.trail, footprint.length,
            2.0 * model.tyre.values["tread_depth"], band_substeps, trailing_band(model, radius),
            grid.mass, grid.stiffness, grid.damping, grid.area, grid.width, model.coupling,
            model.friction_code, model.friction_params, model.friction_table, model.wear_code,
            model.wear_params, model.rho, model.tyre.values["land_ratio"], -footprint.x0,
            radius, hub_vx, hub_vy, spin, model.camber_yaw_rate(spin, camber), rigid,
            state.displacement, state.velocity, state.acceleration, structure.mass,
            structure.damping, structure.effective_inverse(dt), totals, record)
        key = f"loop/{friction}-{wear}-{coupling}-{'rigid' if rigid else 'elastic'}-{band_substeps}"
        out.update({f"{key}/totals": totals, f"{key}/structure": record,
                    **state_arrays(f"{key}/state", state)})
    return out


def law_kernels(tyre) -> dict[str, np.ndarray]:
    """The scalar law kernels of every law on fixed inputs."""
    rng = np.random.default_rng(2026)
    n = 400
    pressure = 10 ** rng.uniform(3.0, 6.5, n)
    speed = 10 ** rng.uniform(-10.0, 2.0, n)
    normal = rng.uniform(1.0, 200.0, n)
    admittance = 10 ** rng.uniform(0.0, 3.0, n)
    ratio = np.where(rng.random(n) < 0.5, 1.0 + 10 ** rng.uniform(-10.0, -1.0, n),
                     rng.uniform(1.0, 5.0, n))
    guess = np.where(rng.random(n) < 0.5, 0.0, 10 ** rng.uniform(-9.0, 1.0, n))
    out = {}
    for name, law in FRICTION_LAWS.items():
        code, params = law.code, law.pack(friction_values(tyre, name))
        table = kernels.friction_table(code, params)
        factor = np.array([kernels.pressure_factor(code, params, p) for p in pressure])
        limit = np.array([kernels.static_friction(code, params, p) for p in pressure]) * normal
        drive = np.where(limit > 0.0, limit * ratio, normal * ratio * 0.3)
        out[f"friction/{name}/table"] = table
        out[f"friction/{name}/factor"] = factor
        out[f"friction/{name}/static"] = limit
        out[f"friction/{name}/coefficient"] = np.array(
            [kernels.friction_coefficient(code, params, p, v) for p, v in zip(pressure, speed,
                                                                             strict=True)])
        out[f"friction/{name}/sliding"] = np.array(
            [kernels.sliding_speed(code, params, table, f, fn, y, d, g)
             for f, fn, y, d, g in zip(factor, normal, admittance, drive, guess, strict=True)])
    power = 10 ** rng.uniform(-9.0, 3.0, n)
    area = rng.uniform(1e-4, 4e-4, n)
    width = rng.uniform(0.01, 0.04, n)
    covered = rng.uniform(0.0, 2.0, n)
    pass_energy = 10 ** rng.uniform(-6.0, 1.0, n)
    dt = 10 ** rng.uniform(-6.0, -3.0, n)
    for name, law in WEAR_LAWS.items():
        code, params = law.code, law.pack(WEAR_VALUES[name])
        out[f"wear/{name}"] = np.array(
            [kernels.wear_mass_increment(code, params, power[q], normal[q], area[q], width[q],
                                         speed[q], covered[q], pass_energy[q], 1150.0, dt[q])
             for q in range(n)])
    return out


def outputs() -> dict[str, np.ndarray]:
    """Every compared array, by name."""
    tyre = load_tyre(TYRE_FILE)
    return {**law_kernels(tyre), **loop_runs(tyre), **rig_point(tyre), **history_run(tyre)}


def digest(array: np.ndarray) -> str:
    """SHA-256 of an array's dtype, shape and bytes."""
    array = np.ascontiguousarray(array)
    return hashlib.sha256(f"{array.dtype}{array.shape}".encode() + array.tobytes()).hexdigest()


def compare(new: dict[str, np.ndarray], old: dict[str, np.ndarray]) -> int:
    """Print the arrays that differ in any bit; return how many do (missing ones included)."""
    differing = 0
    for name in sorted(set(new) | set(old)):
        if name not in new or name not in old:
            print(f"MISSING {name} ({'old' if name in old else 'new'} only)")
            differing += 1
            continue
        a, b = np.asarray(new[name]), np.asarray(old[name])
        if a.dtype != b.dtype or a.shape != b.shape or a.tobytes() != b.tobytes():
            differing += 1
            if a.shape == b.shape and a.size:
                gap = np.nanmax(np.abs(a.astype(float) - b.astype(float)))
                print(f"DIFFERS {name}: largest difference {gap:.3g}")
            else:
                print(f"DIFFERS {name}: {a.dtype}{a.shape} against {b.dtype}{b.shape}")
    return differing


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--save", type=Path, help="write the outputs to this .npz file")
    parser.add_argument("--against", type=Path, help="compare with outputs saved before")
    args = parser.parse_args()
    print(f"parrt from {ROOT}")
    new = outputs()
    values = sum(np.asarray(a).size for a in new.values())
    print(f"{len(new)} arrays, {values} values; digest of all "
          f"{hashlib.sha256(''.join(digest(new[k]) for k in sorted(new)).encode()).hexdigest()}")
    if args.save is not None:
        np.savez_compressed(args.save, **new)
        print(f"saved to {args.save}")
    if args.against is not None:
        with np.load(args.against) as stored:
            old = {name: stored[name] for name in stored.files}
        differing = compare(new, old)
        print(f"RESULT arrays={len(new)} values={values} differing_arrays={differing}")
        sys.exit(1 if differing else 0)


if __name__ == "__main__":
    main()
