"""The replay kernel (diagnose/kernels.py) against its numpy twin (tests/reference)."""

from __future__ import annotations

import numpy as np
import pytest

from diagnose import kernels as dk
from tests.reference import replay_numpy
from vehicle import kernels as vk
from vehicle.effects import AppliedEffect, packed
from vehicle.parameters import pack


@pytest.mark.parametrize("pedals", [True, False])
def test_replay_kernel_matches_its_twin(car, pedals):
    rng = np.random.default_rng(7)
    t = np.arange(0.0, 2.0, 0.02)
    steer = 0.03 * np.sin(2.0 * t) + rng.normal(0.0, 1e-4, t.size)
    speed = 18.0 + 0.5 * np.sin(0.7 * t)
    accel = np.gradient(speed, t)
    throttle = np.clip(0.1 + 0.05 * np.sin(1.3 * t), 0, 1) if pedals else np.zeros(0)
    brake = np.clip(0.02 * np.cos(0.9 * t), 0, 1) if pedals else np.zeros(0)
    starts = np.array([0.0, 15.0, 1e12])
    vp, road = packed(pack(car.vehicle), 2, [
        AppliedEffect("road_grade", {"grade": 0.04}, (1,)),
        AppliedEffect("steer_compliance", {"compliance": 5e-6}),
        AppliedEffect("toe_misalignment", {"toe_offset": 0.003}, option="LR")])
    state = np.zeros(vk.N_STATE)
    state[vk.S_U] = speed[0]
    state[vk.S_OM:vk.S_OM + 4] = speed[0] / car.vehicle["rolling_radius"]
    dt, steps = 1e-3, 1200
    gains = np.array([3.0, 2.0])
    table = car.tyre.kernel_arrays()
    record = np.zeros((steps + 2, vk.N_RECORD))
    kernel_state = state.copy()
    times = t[t <= (steps - 1) * dt + 1e-12]
    dk.replay(kernel_state, vp.copy(), car.driver.pack(), *table, starts, road,
              np.ascontiguousarray(times), steer[:times.size], speed[:times.size],
              accel[:times.size], throttle[:times.size], brake[:times.size], gains, dt, 1,
              record)
    expected = replay_numpy.replay_steps(state, vp, car.driver.pack(), table, starts, road,
                                         times, steer[:times.size], speed[:times.size],
                                         accel[:times.size], throttle[:times.size],
                                         brake[:times.size], gains, dt,
                                         int(round((times[-1] - times[0]) / dt)) + 1)
    assert abs(kernel_state[vk.S_DELTA]) > 1e-3  # it was steering
    np.testing.assert_allclose(kernel_state, expected, rtol=1e-7, atol=1e-9)
