"""The reference 195/65 R15 tyre lands in the envelopes a tyre engineer knows (DESIGN 5.1)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from parrt.model import TyreModel
from parrt.rig import RigCondition, steady_state, step_response

SPEED = 20.0
FZ = 4500.0


@pytest.fixture(scope="module")
def model(reference_tyre) -> TyreModel:
    return TyreModel(reference_tyre)


@pytest.fixture(scope="module")
def side_slip_sweep(model):
    angles = np.radians([0.25, 1.0, 2.0, 4.0, 6.0, 10.0, 15.0])
    results, state = [], None
    for angle in angles:
        result = steady_state(model, RigCondition(SPEED, angle, 0.0, 0.0, FZ), state=state)
        state = result.state
        results.append(result)
    return angles, results


def test_vertical_stiffness_in_envelope(model):
    assert 180e3 <= model.vertical_stiffness() <= 250e3


def test_cornering_stiffness_in_envelope(side_slip_sweep):
    angles, results = side_slip_sweep
    stiffness = -results[0].fy / angles[0]
    assert 50e3 <= stiffness <= 90e3


def test_peak_lateral_friction_in_envelope(side_slip_sweep):
    _, results = side_slip_sweep
    peak = max(-r.fy for r in results) / FZ
    assert 1.0 <= peak <= 1.2


def test_pneumatic_trail_falls_as_slip_grows(side_slip_sweep):
    _, results = side_slip_sweep
    trail = np.array([-r.mz / r.fy for r in results])
    assert trail[0] > 0.0
    assert np.all(np.diff(trail) < 0.0)


def test_positive_slip_angle_gives_negative_lateral_force_iso(side_slip_sweep):
    _, results = side_slip_sweep
    assert all(r.fy < 0.0 and r.mz > 0.0 for r in results[:3])


def test_lateral_relaxation_length_in_envelope(model):
    base = RigCondition(SPEED, 0.0, 0.0, 0.0, FZ)
    stepped = RigCondition(SPEED, math.radians(1.0), 0.0, 0.0, FZ)
    length, run, final = step_response(model, base, stepped, duration=0.25)
    assert 0.3 <= length <= 0.6
    # the response settles on the steady value the steady solver finds
    assert run.wheel_forces()[1][-200:].mean() == pytest.approx(final, rel=0.005)
