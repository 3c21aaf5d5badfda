"""Energy and mass bookkeeping of the brush layer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from parrt.kernels import IN, TOTAL_WEAR_MASS
from parrt.model import TyreModel
from parrt.rig import RigCondition, simulate, steady_state, time_step

SPEED = 20.0
FZ = 4500.0


@pytest.fixture(scope="module")
def model(reference_tyre) -> TyreModel:
    return TyreModel(reference_tyre)


@pytest.mark.parametrize("degrees", [1.0, 3.0, 6.0])
def test_frictional_and_damper_power_close_against_fy_v_sin_alpha(model, degrees):
    """Eq. 34 of seed 000: in steady side slip the tread dissipates |Fy| V sin(alpha).

    The carcass is at rest in steady state, so it dissipates nothing; held rigid, the plate
    does not yaw and the hub's power is exactly |Fy| V sin(alpha). Damper dissipation includes
    the ring-down of each brush's elastic and vibration energy after it leaves the patch; what
    is left is the time integration's own dissipation.
    """
    alpha = math.radians(degrees)
    result = steady_state(model, RigCondition(SPEED, alpha, 0.0, 0.0, FZ), rigid=True)
    supplied = abs(result.fy) * SPEED * math.sin(alpha)
    dissipated = result.friction_power + result.damping_power + result.exit_power
    assert dissipated == pytest.approx(supplied, rel=0.02)
    assert result.input_power == pytest.approx(supplied, rel=1e-9)


@pytest.mark.parametrize("degrees", [1.0, 3.0, 6.0])
def test_flexible_tyre_dissipates_the_power_of_its_drag(model, degrees):
    """With the carcass free, the patch yaws towards the travel direction; the tread still
    dissipates what the belt's motion over the road supplies, and the tyre drags."""
    alpha = math.radians(degrees)
    result = steady_state(model, RigCondition(SPEED, alpha, 0.0, 0.0, FZ))
    drag = -(result.fx * math.cos(alpha) + result.fy * math.sin(alpha))
    assert result.plate_yaw > 0.0
    dissipated = result.friction_power + result.damping_power + result.exit_power
    assert dissipated == pytest.approx(result.input_power, rel=0.02)
    assert drag * SPEED > 0.0


def test_bookkeeping_is_exact_with_independent_brushes(reference_tyre):
    """Without neighbour coupling the update's energy identity holds to round-off: the spring
    at mid-step stores exactly what it is given, and the implicit velocity dissipates m|dv|^2/2."""
    model = TyreModel(reference_tyre.replace(neighbour_coupling=0.0), rows=8)
    result = steady_state(model, RigCondition(SPEED, math.radians(2.0), 0.0, 0.0, FZ),
                          rigid=True)
    accounted = (result.friction_power + result.damping_power + result.exit_power
                 + result.numerical_power)
    assert accounted == pytest.approx(result.input_power, rel=1e-6)


def test_each_brush_loses_the_wear_law_over_its_recorded_sliding_history(reference_tyre):
    """Per-brush mass against the wear law summed by hand over the brush's own history.

    The tyre is stepped one step at a time and each brush's pass energy recorded; its
    frictional power in a step is the energy it gained over the step (all of it in the step
    it entered). The energy-rate law (seed 000, eq. 13), ``rho A k_w (P/A)**a_w dt``, is summed
    with numpy over those powers, ``A`` the brush's rubber area in the patch (the grid's,
    shortened by the rolling radius over the unloaded one as the belt carries the brushes
    through the patch, ``parrt.stepper.advance``). The steps in which a brush leaves the
    patch are left out on both sides: its energy of that step is cleared on release.
    """
    model = TyreModel(reference_tyre, rows=4)
    condition = RigCondition(SPEED, math.radians(3.0), 0.05, 0.0, FZ)
    dt = time_step(model, condition)
    state = model.new_state()
    simulate(model, condition, 0.004, dt=dt, state=state, rigid=True)  # brushes in the patch
    n_steps = 80  # about 1.5 passes through the patch
    energy = [state.pass_energy.copy()]
    mass = [state.wear_mass.copy()]
    inside = [state.flags == IN]
    totals = []
    for _ in range(n_steps):
        run = simulate(model, condition, dt, dt=dt, state=state, rigid=True)
        energy.append(state.pass_energy.copy())
        mass.append(state.wear_mass.copy())
        inside.append(state.flags == IN)
        totals.append(run.totals[:, TOTAL_WEAR_MASS].sum())
    energy, mass, inside = np.array(energy), np.array(mass), np.array(inside)
    entered = inside[1:] & ~inside[:-1]
    stayed = inside[1:] & inside[:-1]
    gained = np.where(entered, energy[1:], np.where(stayed, energy[1:] - energy[:-1], 0.0))
    assert gained.min() > -1e-15  # a pass's energy only grows
    k_w, a_w = reference_tyre.wear.values["k_w"], reference_tyre.wear.values["a_w"]
    area = (model.grid.area * model.rolling_radius(FZ)
            / reference_tyre.values["unloaded_radius"])[None, None, :]
    by_hand = (model.rho * area * k_w * (gained / dt / area) ** a_w * dt).sum(axis=0)
    increments = np.diff(mass, axis=0)
    recorded = np.where(inside[1:], increments, 0.0).sum(axis=0)
    worn = increments.sum(axis=0)
    chosen = worn > 0.01 * worn.max()
    assert chosen.sum() > 50  # many brushes, sliding over most of their pass
    assert recorded[chosen].sum() > 0.99 * worn[chosen].sum()  # exit steps hold little
    # the edge bands are sub-stepped (parrt.kernels.EDGE_SUBSTEPS), the law evaluated per
    # sub-step, the record per step: a brush that slides mostly there is off by up to 0.65 %,
    # the sum over the brushes by 1.6e-4 (measured)
    np.testing.assert_allclose(recorded[chosen], by_hand[chosen], rtol=1e-2)
    assert recorded[chosen].sum() == pytest.approx(by_hand[chosen].sum(), rel=1e-3)
    # the per-step totals and the per-brush map are two sums of the same increments
    assert sum(totals) == pytest.approx(worn.sum(), rel=1e-9)


def test_halving_the_step_changes_force_and_wear_little(model):
    condition = RigCondition(SPEED, math.radians(3.0), 0.0, 0.0, FZ)
    dt = time_step(model, condition)
    coarse = steady_state(model, condition, dt=dt)
    fine = steady_state(model, condition, dt=dt / 2.0)
    assert abs(fine.fy / coarse.fy - 1.0) < 0.005
    assert abs(fine.wear_rate / coarse.wear_rate - 1.0) < 0.02
