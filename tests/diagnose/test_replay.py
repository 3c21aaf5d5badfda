"""The replay on recorded inputs against the run that made the recording: an independent
drive of the same car (the driver model on a track) logged without noise must be reproduced
by steering the car with its logged steer and pedals."""

from __future__ import annotations

import numpy as np
import pytest

from diagnose import compare
from diagnose.recording import Recording
from diagnose.replay import drive, replay_channels, replay_path, segment
from diagnose.synthetic import drive_track, log
from tracks import Section, Track


def _track() -> Track:
    return Track("replay test", (
        Section("A", "straight", 80.0, 15.0, 18.0),
        Section("B", "curve", 120.0, 18.0, 18.0, radius=90.0, direction=1),
        Section("C", "double_lane_change", 80.0, 18.0, 18.0, direction=-1,
                lateral_shift=-3.0),
        Section("D", "curve", 100.0, 18.0, 16.0, radius=70.0, direction=-1),
        Section("E", "straight", 80.0, 16.0, 16.0),
        Section("F", "straight", 60.0, 16.0, 0.0)), transition_length=15.0)


@pytest.fixture(scope="module")
def logged(car):
    run = drive_track(car, _track())
    ds = log(run, np.random.default_rng(0), noise=0.0, rate=50.0)
    return Recording(ds, source="noise-free log")


def test_replay_reproduces_the_lateral_response_and_the_wheel_speeds(car, logged):
    replay = replay_path(logged)
    assert replay.mode == "inputs"
    comp = compare.prepare(logged, replay, ["ay", "yaw_rate", "vx", "wheel_speed", "ax"],
                           car.vehicle)
    sim = compare.simulated_matrix(comp, replay_channels(replay, drive(replay, car),
                                                         comp.channels))
    use = comp.use
    for key, tolerance in (("ay", 0.06), ("yaw_rate", 0.004), ("vx", 0.03),
                           ("wheel_speed[RR]", 0.1)):
        j = comp.column(key)
        error = np.sqrt(np.nanmean((sim[use, j] - comp.recorded[use, j]) ** 2))
        spread = np.std(comp.recorded[use, j])
        assert error < tolerance, (key, error, spread)


def test_segmentation_finds_the_straights_and_the_turns():
    s = np.arange(0.0, 600.0, 0.5)
    curvature = np.where((s > 100) & (s < 250), 1 / 80.0,
                         np.where((s > 350) & (s < 450), -1 / 60.0, 0.0))
    found = segment(s, curvature)
    kinds = [k for _, k, _, _ in found]
    assert kinds == ["straight", "left turn", "straight", "right turn", "straight"]
    assert found[1][2] == pytest.approx(100.0, abs=1.0)
    assert found[3][3] == pytest.approx(450.0, abs=1.0)


def test_noise_level_of_white_noise_on_a_smooth_signal():
    rng = np.random.default_rng(3)
    t = np.linspace(0.0, 60.0, 3000)
    signal = 3.0 * np.sin(0.5 * t) + rng.normal(0.0, 0.02, t.size)
    assert compare.noise_level(signal) == pytest.approx(0.02, rel=0.08)


def test_smoothing_keeps_white_noise_at_unit_variance():
    rng = np.random.default_rng(4)
    t = np.arange(0.0, 400.0, 0.02)
    out = compare.smoothed(rng.normal(0.0, 1.0, (t.size, 1)), t)
    assert np.var(out) == pytest.approx(1.0, rel=0.1)
