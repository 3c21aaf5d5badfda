"""Start from rest, stop, and hold at zero speed: smooth, no division by speed (DESIGN 6)."""

from __future__ import annotations

import numpy as np

from tests.vehicle.conftest import drive
from tracks import Section, Track
from vehicle import kernels as vk


def _stop_and_go(vehicle, tyre, driver, settings, handling):
    track = Track("stop and go", (Section("go", "straight", 40.0, 0.0, 10.0),
                                  Section("stop", "straight", 40.0, 10.0, 0.0)))
    return drive(track, vehicle, tyre, driver, settings.__class__(
        {**settings.values, "output_step": settings["time_step"], "hold_time": 3.0}), handling)


def test_start_stop_hold_is_smooth(vehicle, tyre, driver, settings, handling):
    run = _stop_and_go(vehicle, tyre, driver, settings, handling)
    rec = run.record
    t = rec[:, vk.C_T]
    fx = run.wheel(vk.W_FX)
    assert np.all(np.isfinite(rec))
    # start from rest: the drive force builds up without a jump
    start = t < 1.0
    jump = np.abs(np.diff(fx[start], axis=0)).max()
    assert jump < 50.0  # N per 1 ms step
    assert rec[start, vk.C_VX].min() > -1e-4  # never rolls back (micrometres per second)
    # the whole run: accelerations stay bounded (no spikes at the stop)
    assert np.abs(rec[:, vk.C_AX]).max() < 4.0
    # stop: the car comes to rest near the end and stays there
    assert run.lap_time > 0.0
    hold = t > run.lap_time + 0.5
    assert hold.sum() > 2000
    assert np.abs(rec[hold, vk.C_VX]).max() < 0.01
    assert np.abs(run.wheel_speed[hold]).max() < 0.05
    assert abs(rec[hold, vk.C_S].max() - rec[hold, vk.C_S].min()) < 0.01
    # hold: the tyre forces settle to the static loads, no growing oscillation
    last = t > t[-1] - 0.5
    np.testing.assert_allclose(run.wheel(vk.W_FZ)[last].mean(axis=0), vehicle.static_loads(),
                               rtol=0.02)
    # the tyres may keep some shear locked in by the brakes (front against rear), but the car
    # is in equilibrium: no net force
    assert np.abs(fx[last]).max() < 0.1 * vehicle.static_loads().min()
    assert np.abs(fx[last].sum(axis=1)).max() < 20.0
    early = (t > run.lap_time + 0.5) & (t < run.lap_time + 1.0)
    assert np.ptp(fx[last], axis=0).max() <= np.ptp(fx[early], axis=0).max() + 1e-6
    # the slip quantities stay finite and small at standstill
    assert np.abs(run.wheel(vk.W_KAPPA)[hold]).max() < 0.05
    assert np.abs(run.wheel(vk.W_ALPHA)[hold]).max() < 0.01


def test_stop_lands_at_the_end_of_the_track(vehicle, tyre, driver, settings, handling):
    run = _stop_and_go(vehicle, tyre, driver, settings, handling)
    assert abs(run.record[-1, vk.C_S] - 80.0) < 1.0
