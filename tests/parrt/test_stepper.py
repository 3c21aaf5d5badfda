"""The shared tyre step (parrt.stepper): step size, step count, static start, frame rotation and
the advance itself, each against a derivation in the test."""

from __future__ import annotations

import math

import numpy as np
import pytest

from parrt import stepper
from parrt.kernels import N_STRUCTURE, RING_Z, TOTAL_FX, TOTAL_FZ
from parrt.model import TyreModel

FZ = 4000.0  # N


@pytest.fixture(scope="module")
def model(reference_tyre) -> TyreModel:
    return TyreModel(reference_tyre, pitch=0.01, rows=6)


def vertical_spring(tyre) -> float:
    """The sidewall's vertical stiffness at the tyre's inflation [N/m] (the residual elements
    scale with the load, the sidewall with the pressure)."""
    v = tyre.values
    return v["K_sz"] * (v["inflation_pressure"] / v["reference_pressure"]) ** v[
        "pressure_exponent"]


def rolling_radius(tyre, fz: float) -> float:
    """Unloaded radius less a third of the deflection under ``fz``: sidewall and footprint
    (``K_rz``, the footprint's secant stiffness at the reference load) in series."""
    v = tyre.values
    sidewall = v["K_sz"] * (v["inflation_pressure"] / v["reference_pressure"]) ** v[
        "pressure_exponent"]
    stiffness = 1.0 / (1.0 / sidewall + 1.0 / v["K_rz"])
    return v["unloaded_radius"] - fz / stiffness / 3.0


def test_the_step_moves_the_belt_half_a_pitch_and_is_bounded_at_low_speed(model):
    radius = rolling_radius(model.tyre, FZ)
    pitch = 2.0 * math.pi * radius / model.grid.n_theta
    spin = 25.0 / radius  # 25 m/s of belt speed
    step = stepper.step_size(model, FZ, spin)
    assert step * spin * radius == pytest.approx(pitch / 2.0, rel=1e-12)
    assert stepper.step_size(model, FZ, spin, 4) == pytest.approx(step / 2.0, rel=1e-12)
    # slower than the pitch allows: the structure's limit; at rest, half of it
    assert stepper.step_size(model, FZ, 0.1) == stepper.MAX_STEP
    assert stepper.step_size(model, FZ, 0.0) == stepper.MAX_STEP / stepper.STEPS_PER_PITCH


def test_an_interval_takes_the_fewest_steps_no_longer_than_the_largest():
    edges = np.linspace(0.0, 1.0, 501)  # 2 ms chunks, each a little off by round-off
    interval = float(edges[101] - edges[100])
    assert interval / 2e-4 > 10.0  # 10.000000000000009
    assert stepper.step_count(interval, 2e-4) == 10
    assert stepper.step_count(interval, 2e-4, slack=0.0) == 11
    assert stepper.step_count(2.1e-3, 2e-4) == 11
    assert stepper.step_count(1e-6, 2e-4) == 1


def test_a_new_tyre_starts_at_its_static_deflection_and_a_loaded_one_is_left_alone(model):
    state = model.new_state()
    stepper.start_under_load(model, state, FZ)
    expected = np.zeros(N_STRUCTURE)
    # a pure vertical load: the ring sinks on the sidewall's vertical spring, nothing else moves
    expected[RING_Z] = FZ / vertical_spring(model.tyre)
    np.testing.assert_allclose(state.displacement, expected, rtol=1e-12, atol=1e-15)
    loaded = state.displacement.copy()
    stepper.start_under_load(model, state, 2.0 * FZ)
    np.testing.assert_array_equal(state.displacement, loaded)


def test_the_plate_frame_rotation_turns_forces_by_the_plate_yaw():
    yaw = 0.3
    fx, fy = stepper.to_wheel_frame(1000.0, 0.0, yaw)
    assert (fx, fy) == pytest.approx((1000.0 * math.cos(yaw), 1000.0 * math.sin(yaw)))
    fx, fy = stepper.to_wheel_frame(np.array([300.0]), np.array([-400.0]), np.array([-0.7]))
    assert math.hypot(fx[0], fy[0]) == pytest.approx(500.0, rel=1e-14)
    back = stepper.to_wheel_frame(fx, fy, np.array([0.7]))
    np.testing.assert_allclose(np.concatenate(back), [300.0, -400.0], rtol=1e-14)


def test_footprint_and_spin_grids():
    assert stepper.footprint_load(4024.0) == 4000.0
    assert stepper.footprint_load(4026.0) == 4050.0
    assert stepper.footprint_load(3.0) == stepper.LOAD_STEP  # never a footprint at no load
    assert stepper.spin_on_grid(60.3) == 60.5


def test_the_load_carried_is_the_load_asked_on_a_footprint_solved_nearby(model):
    """The footprint is solved on the load grid and its pressure scaled: the brushes in the
    patch carry the asked load, not the grid's."""
    fz = 4020.0
    vx = 20.0
    spin = vx / model.rolling_radius(fz)
    state = model.new_state()
    stepper.start_under_load(model, state, fz)
    dt = stepper.step_size(model, fz, spin)
    totals, _ = stepper.advance(model, state, 400, dt, vx, 0.0, spin, 0.0, fz,
                                footprint_fz=stepper.footprint_load(fz))
    carried = totals[200:, TOTAL_FZ].mean()
    assert carried == pytest.approx(fz, rel=5e-3)
    assert abs(carried - stepper.footprint_load(fz)) > 0.5 * (stepper.footprint_load(fz) - fz)


def test_the_state_carries_the_whole_step(model):
    """Held inputs advanced in one call or in two give the same tyre to the last bit: nothing
    of the step lives outside the state (the routes cut their intervals differently)."""
    fz, vx, vy = FZ, 15.0, 0.4
    spin = 1.03 * vx / model.rolling_radius(fz)
    dt = stepper.step_size(model, fz, spin)
    states = [model.new_state() for _ in range(2)]
    for state in states:
        stepper.start_under_load(model, state, fz)
    whole, _ = stepper.advance(model, states[0], 60, dt, vx, vy, spin, 0.02, fz, rigid=True)
    first, _ = stepper.advance(model, states[1], 25, dt, vx, vy, spin, 0.02, fz, rigid=True)
    second, _ = stepper.advance(model, states[1], 35, dt, vx, vy, spin, 0.02, fz, rigid=True)
    np.testing.assert_array_equal(whole, np.concatenate([first, second]))
    for name in ("kinematics", "flags", "pass_energy", "wear_mass", "rotation"):
        np.testing.assert_array_equal(getattr(states[0], name), getattr(states[1], name))
    assert np.all(np.isfinite(whole[:, TOTAL_FX]))


def test_a_blow_up_is_reported_with_the_inputs(model):
    state = model.new_state()
    stepper.start_under_load(model, state, FZ)
    state.velocity[:] = np.nan
    with pytest.raises(FloatingPointError, match=r"blew up at step 0 .*Fz = 4000 N"):
        stepper.advance(model, state, 5, 1e-4, 10.0, 0.0, 30.0, 0.0, FZ)
