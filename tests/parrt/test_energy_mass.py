"""Energy and mass bookkeeping of the brush layer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from parrt.kernels import TOTAL_WEAR_MASS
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


def test_mass_lost_equals_density_times_worn_volume(model):
    condition = RigCondition(SPEED, math.radians(3.0), 0.05, 0.0, FZ)
    run = simulate(model, condition, 0.05)
    lost = run.state.wear_mass
    assert lost.sum() > 0.0
    worn_volume = np.sum(run.state.worn_depth(model.grid, model.rho) * model.grid.area[None, :])
    assert lost.sum() == pytest.approx(model.rho * worn_volume, rel=1e-9)
    # the per-step totals and the per-brush map are two sums of the same increments
    assert run.totals[:, TOTAL_WEAR_MASS].sum() == pytest.approx(lost.sum(), rel=1e-9)


def test_halving_the_step_changes_force_and_wear_little(model):
    condition = RigCondition(SPEED, math.radians(3.0), 0.0, 0.0, FZ)
    dt = time_step(model, condition)
    coarse = steady_state(model, condition, dt=dt)
    fine = steady_state(model, condition, dt=dt / 2.0)
    assert abs(fine.fy / coarse.fy - 1.0) < 0.005
    assert abs(fine.wear_rate / coarse.wear_rate - 1.0) < 0.02
