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


def test_camber_stiffness_that_of_a_radial_tyre(model):
    """With the camber reduction factor the camber thrust is about 1 N per N per rad (radial
    passenger tyres 0.6-1.4), not the 3.4 of the full rigid-disc camber spin; ISO: a positive
    inclination pushes towards -y."""
    camber = math.radians(1.0)
    result = steady_state(model, RigCondition(SPEED, 0.0, 0.0, camber, FZ))
    assert result.fy < 0.0
    assert 0.6 <= -result.fy / (FZ * camber) <= 1.4


def test_camber_reduction_scales_the_camber_spin(reference_tyre):
    """Rigid carcass, small camber, no slip: the brushes stick but for a few at the trailing
    edge, so the camber thrust is linear in the camber spin and the factor scales it; the
    rigid-disc path (no reduction) gives brush theory's order of magnitude, about 2 N/N/rad."""
    camber = math.radians(0.5)
    condition = RigCondition(SPEED, 0.0, 0.0, camber, FZ)
    thrust = {}
    for reduction in (0.0, 0.6):
        model = TyreModel(reference_tyre.replace(camber_reduction=reduction))
        result = steady_state(model, condition, rigid=True)
        assert result.sliding_fraction < 0.05
        thrust[reduction] = result.fy
    assert thrust[0.6] / thrust[0.0] == pytest.approx(0.4, rel=0.01)
    assert 1.6 <= -thrust[0.0] / (FZ * camber) <= 2.6
