"""The brush layer shared among threads gives the one-thread result to the last bit.

Within a step each brush reads its own state and its neighbours' deflections predicted before
the step, and writes only its own state; the brush layer's totals are sums over blocks of the
patch window
added in block order (:func:`parrt.kernels.combine_blocks`), and the threaded loop
(:func:`parrt.kernels.advance_tyre_rank`, run by :func:`parrt.stepper.run_threads`) lets each
thread take blocks as they come, so which thread advanced a block differs from run to run.
Floating-point addition is not associative, so any other order (per-thread partial sums, say)
would differ in the last bits: the tests below ask for equal bits, not closeness, on every
array the time loop writes, with more threads than cores too (a thread that waits for its core
takes fewer blocks), and the threaded loop against the numpy twin as the one-thread kernel is.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from parrt import kernels
from parrt.model import TyreModel
from parrt.rig import RigCondition, simulate
from parrt.simulate import HubHistory, simulate_history
from parrt.stepper import run_threads, trailing_band
from tests.parrt.twin_cases import (
    FZ,
    SPEED,
    compare_states,
    compare_totals,
    law_codes_of,
    small_model,
)
from tests.reference import kernels_numpy as twin

CASES = [("savkoor", "energy_rate", False, None, 1),  # coupled, on the carcass
         ("savkoor", "power_law", True, None, 1),  # rigid carcass
         ("coulomb", "energy_rate_evolution", False, 0.0, 1),  # uncoupled brushes
         ("savkoor", "energy_rate", False, None, 4),  # the trailing band in sub-steps
         ("huemer", "archard", False, None, 3)]


def on_threads(threads: int):
    """advance_tyre's arguments run on ``threads`` threads."""
    return lambda *arguments: run_threads(arguments, threads)


def run_small(model: TyreModel, rigid: bool, band_substeps: int, advance):
    """50 steps of the small-grid tyre cornering and braking; the state and the records."""
    grid = model.grid
    footprint = model.footprint(FZ)
    radius = model.rolling_radius(FZ)
    slip_angle, slip_ratio, camber = math.radians(3.0), 0.05, math.radians(2.0)
    hub_vx, hub_vy = SPEED * math.cos(slip_angle), SPEED * math.sin(slip_angle)
    spin = hub_vx * (1.0 + slip_ratio) / radius
    dt = radius * 2.0 * math.pi / grid.n_theta / (2.0 * spin * radius)
    structure = model.structure(FZ, spin)
    n_steps = 50
    code, params, table, wear_code, wear_params = law_codes_of(model)
    state = model.new_state()
    state.rotation[0] = 0.123
    if rigid:
        state.displacement[kernels.PLATE_YAW] = 0.01
    else:
        force = np.zeros(kernels.N_STRUCTURE)
        force[kernels.RING_Z] = FZ
        state.displacement[:] = structure.static_deflection(force)
    totals = np.zeros((n_steps, kernels.N_TOTALS))
    record = np.zeros((n_steps, kernels.N_STRUCTURE))
    advance(n_steps, dt, state.rotation, state.kinematics, state.flags, state.pass_energy,
            state.wear_mass, grid.y_centres, footprint.pressure, model.factor_grid(footprint),
            footprint.x0, footprint.dx, 1.0, footprint.lead, footprint.trail, footprint.length,
            2.0 * model.tyre.values["tread_depth"], band_substeps,
            trailing_band(model, radius), grid.mass, grid.stiffness, grid.damping, grid.area,
            grid.width, model.coupling, code, params, table, wear_code, wear_params, model.rho,
            model.tyre.values["land_ratio"], -footprint.x0, radius, hub_vx, hub_vy, spin,
            model.camber_yaw_rate(spin, camber), rigid, state.displacement, state.velocity,
            state.acceleration, structure.mass, structure.damping,
            structure.effective_inverse(dt), totals, record)
    return state, totals, record


def assert_same_bits(a, b, context: str) -> None:
    """Every array of two runs equal to the bit (NaN nowhere: the runs are finite)."""
    state_a, totals_a, record_a = a
    state_b, totals_b, record_b = b
    for name in ("rotation", "kinematics", "flags", "pass_energy", "wear_mass", "displacement",
                 "velocity", "acceleration"):
        x, y = getattr(state_a, name), getattr(state_b, name)
        assert x.tobytes() == y.tobytes(), f"{context}: {name} differs"
    assert totals_a.tobytes() == totals_b.tobytes(), f"{context}: totals differ"
    assert record_a.tobytes() == record_b.tobytes(), f"{context}: structure record differs"


@pytest.mark.parametrize(("friction", "wear", "rigid", "coupling", "band_substeps"), CASES)
def test_threads_give_the_one_thread_bits_and_match_the_twin(reference_tyre, friction, wear,
                                                             rigid, coupling, band_substeps):
    model = small_model(reference_tyre, friction, wear, coupling)
    one = run_small(model, rigid, band_substeps, kernels.advance_tyre)
    context = f"{friction}/{wear}, rigid={rigid}, band sub-steps {band_substeps}"
    # 1 thread (the threaded loop alone), 2 (one per core), 3 (uneven blocks of the 4 rows:
    # 0, 1, 2 and 3; more threads than cores)
    for threads in (1, 2, 3):
        shared = run_small(model, rigid, band_substeps, on_threads(threads))
        assert_same_bits(one, shared, f"{context}, {threads} threads")
    # the threaded kernel's own twin check (the twin knows nothing of threads)
    state_k, totals_k, _ = shared
    state_t, totals_t, _ = run_small(model, rigid, band_substeps, twin.advance_tyre)
    compare_states((state_k.kinematics, state_k.flags, state_k.pass_energy, state_k.wear_mass),
                   (state_t.kinematics, state_t.flags, state_t.pass_energy, state_t.wear_mass),
                   context)
    compare_totals(totals_k, totals_t, context)
    # not vacuous: brushes stuck, slid, entered and left on the threaded path
    contact = totals_k[:, kernels.TOTAL_CONTACT]
    assert np.all(contact[5:] > 20)
    assert np.all(totals_k[5:, kernels.TOTAL_SLIDING] > 0.0)
    assert np.sum(totals_k[:, kernels.TOTAL_EXIT_ENERGY] > 0.0) > 20


def test_a_reference_tyre_history_on_two_threads_is_the_one_thread_history(reference_tyre):
    """The public entry (:func:`parrt.rig.simulate` through :func:`parrt.stepper.advance`):
    the reference grid cornering at 3 deg for 6 ms from rest, on the carcass, 2 threads."""
    model = TyreModel(reference_tyre)
    condition = RigCondition(20.0, math.radians(3.0), 0.02, math.radians(1.0), 4500.0)
    one = simulate(model, condition, 6e-3)
    two = simulate(model, condition, 6e-3, threads=2)
    assert one.totals.tobytes() == two.totals.tobytes()
    assert one.structure.tobytes() == two.structure.tobytes()
    for name in ("kinematics", "flags", "pass_energy", "wear_mass", "displacement"):
        assert getattr(one.state, name).tobytes() == getattr(two.state, name).tobytes(), name
    # the patch carried load and slid: a history worth comparing
    assert np.all(one.totals[-10:, kernels.TOTAL_SLIDING] > 0.0)
    assert one.totals[-1, kernels.TOTAL_FZ] > 0.5 * condition.fz


def test_a_hub_history_on_two_threads_is_the_one_thread_history(reference_tyre):
    """:func:`parrt.simulate.simulate_history` passes ``threads`` on: 6 ms of a history whose
    slip angle, slip ratio, camber and load all change, forces tracked, the same bits."""
    model = TyreModel(reference_tyre)
    history = HubHistory(np.array([0.0, 6e-3]), np.array([20.0, 19.0]),
                         np.radians([2.0, 4.0]), np.array([0.01, -0.03]),
                         np.radians([0.0, 2.0]), np.array([4000.0, 5000.0]),
                         fx=np.array([300.0, -900.0]), fy=np.array([-2000.0, -3500.0]))
    one, state_one = simulate_history(model, history)
    two, state_two = simulate_history(model, history, threads=2)
    assert one.sizes["time"] == 3
    for name in one.data_vars:
        assert one[name].values.tobytes() == two[name].values.tobytes(), name
    assert state_one.wear_mass.tobytes() == state_two.wear_mass.tobytes()
    assert np.sum(state_one.wear_mass) > 0.0


def test_threads_below_one_or_with_the_twin_are_refused(reference_tyre):
    model = TyreModel(reference_tyre)
    condition = RigCondition(20.0, math.radians(3.0), 0.0, 0.0, 4500.0)
    with pytest.raises(ValueError, match="at least 1"):
        simulate(model, condition, 1e-3, threads=0)
    with pytest.raises(ValueError, match="numba kernel"):
        simulate(model, condition, 1e-3, threads=2, kernel=twin.advance_tyre)
