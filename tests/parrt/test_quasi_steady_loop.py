"""The loop's quasi-steady contact (:mod:`parrt.quasi_steady_loop`) against the transient
update, one tyre stepped as coupled mode steps it (:class:`scenarios.coupled.WheelTyre`).

Both contacts start from the rig's steady state (:func:`parrt.rig.steady_state`), so that on
held inputs the transient update stays on it and every difference is the held contact's own.
The bounds are derived in each test.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from parrt.model import TyreModel
from parrt.parameters import load_tyre
from parrt.quasi_steady import DEFAULT_INTERVAL
from parrt.quasi_steady_loop import HeldContact, loop_inputs, within
from parrt.rig import RigCondition, steady_state
from scenarios.coupled import WheelTyre

TYRE = Path(__file__).resolve().parents[2] / "scenarios" / "tyres" / "reference_195_65_R15.yaml"
SPEED, FZ = 20.0, 4500.0
STEP = 1e-3  # s: the car's step in coupled mode
# the reference tyre's published relaxation length at 4500 N, 20 m/s (docs/tyre.md, Reference
# tyre)
RELAXATION_LENGTH = 0.522  # m


@pytest.fixture(scope="module")
def model() -> TyreModel:
    return TyreModel(load_tyre(TYRE))


@pytest.fixture(scope="module")
def start(model):
    """The steady state at 1 deg slip angle, free rolling."""
    return steady_state(model, RigCondition(SPEED, math.radians(1.0), 0.0, 0.0, FZ),
                        tolerance=1e-6)


def hub(model, slip_angle: float) -> tuple[float, float, float]:
    condition = RigCondition(SPEED, slip_angle, 0.0, 0.0, FZ)
    vx, vy = condition.hub_velocity
    return vx, vy, condition.spin(model.rolling_radius(FZ))


def run(model, start, contact: str, slip_angles: np.ndarray):
    """Step one tyre from the steady state through ``slip_angles`` (one a step): the steps'
    outputs, the mass each brush lost meanwhile [kg] and the tyre."""
    wheel = WheelTyre(model, contact)
    for name, value in dataclasses.asdict(start.state).items():
        getattr(wheel.state, name)[...] = value
    before = wheel.state.wear_mass.copy()
    outputs = []
    for k, slip_angle in enumerate(slip_angles):
        vx, vy, spin = hub(model, float(slip_angle))
        outputs.append(wheel.step(k * STEP, vx, vy, spin, 0.0, FZ, STEP))
    wheel.finish()
    return outputs, wheel.state.wear_mass - before, wheel


def series(outputs, index: int) -> np.ndarray:
    return np.array([o[index] for o in outputs])


def test_within_reads_tolerances(model):
    """Slip angle 0.05 deg, load 2 % (of the reference's): just inside and just outside."""
    base = loop_inputs(model, *hub(model, math.radians(1.0))[:2], 0.0, 0.0, FZ)
    near = dict(base, slip_angle=base["slip_angle"] + math.radians(0.049), fz=FZ * 1.019)
    far = dict(base, slip_angle=base["slip_angle"] + math.radians(0.051))
    assert within(near, base) and not within(far, base)
    vx, vy, spin = hub(model, math.radians(1.0))
    inputs = loop_inputs(model, vx, vy, spin, 0.0, FZ)
    assert inputs["slip_angle"] == pytest.approx(math.radians(1.0), rel=1e-12)
    assert inputs["speed"] == pytest.approx(SPEED * math.cos(math.radians(1.0)), rel=1e-12)


def test_rejects_nonpositive_interval(model):
    with pytest.raises(ValueError, match="interval"):
        HeldContact(model, model.new_state(), interval=0.0)


def test_held_inputs_agree_with_transient(model, start):
    """Held inputs: each held step repeats a transient step of the same steady field, so the
    held run's mean forces and mass rate lie within the range of the transient steps' (their
    phase against the pitch), its mass within that range's share of the mean, and each row's
    mass within 1 %: the held rows' rates are the window's, the brushes' shares of them
    one per pass."""
    angles = np.full(200, math.radians(1.0))
    transient, mass_t, _ = run(model, start, "transient", angles)
    held, mass_q, wheel = run(model, start, "quasi_steady", angles)
    assert wheel.held.held_steps > 100  # it did hold
    for index, name in ((1, "Fx"), (2, "Fy"), (5, "Mz")):
        steps = series(transient, index)
        bound = np.ptp(steps) + 1e-12 * np.abs(steps).max()
        assert abs(series(held, index).mean() - steps.mean()) <= bound, name
    rates = np.array([o[0][8] for o in transient]) / STEP
    assert abs(mass_q.sum() / mass_t.sum() - 1.0) <= np.ptp(rates) / rates.mean()
    rows_t, rows_q = mass_t.sum(axis=0), mass_q.sum(axis=0)
    worn = rows_t > 1e-3 * rows_t.max()
    assert np.all(np.abs(rows_q[worn] / rows_t[worn] - 1.0) < 0.01)
    # each step's wear adds up to what the brushes lost
    assert sum(o[0][8] for o in held) == pytest.approx(mass_q.sum(), rel=1e-9)


def test_step_in_slip_angle_runs_transient(model, start):
    """A step of 1 deg after 0.1 s held: the step's inputs leave the window's tolerances, so
    the transient update runs from the step on, from the carried field and the held
    structure, and two patch transits later (the brushes in the patch all entered after the
    step) the forces equal the transient run's within 1 % of the load."""
    angles = np.where(np.arange(160) < 100, math.radians(1.0), math.radians(2.0))
    transient, _, _ = run(model, start, "transient", angles)
    held, _, wheel = run(model, start, "quasi_steady", angles)
    assert wheel.held.held_steps > 50
    transit = model.footprint(FZ).length.max() / SPEED
    after = 100 + int(math.ceil(2 * transit / STEP))
    for index in (1, 2):
        gap = np.abs(series(held, index)[after:] - series(transient, index)[after:])
        assert gap.max() < 0.01 * FZ
    # and the step itself was not held: its force moved as the transient one did
    change_t = series(transient, 2)[100] - series(transient, 2)[99]
    change_q = series(held, 2)[100] - series(held, 2)[99]
    assert change_q == pytest.approx(change_t, rel=0.5)


def test_held_forces_follow_the_steady_characteristic(model, start):
    """A ramp of 0.4 deg/s from 1 deg, which stays within the 0.05 deg tolerance for 0.125 s:
    held steps with the rig's steady characteristic (a line through the steady states at 1 and
    1.05 deg, computed here) move Fy on with the slip, where the transient tyre follows it
    with its relaxation lag, ``C_alpha alpha_dot sigma / V``; the two then differ by at most
    that lag plus the range of the transient steps (their pitch phase). A bare hold, which
    keeps the window's Fy, falls behind by up to ``C_alpha`` times the ramp's travel."""
    other = steady_state(model, RigCondition(SPEED, math.radians(1.05), 0.0, 0.0, FZ),
                         tolerance=1e-6)
    slope = [(b - a) / math.radians(0.05) for a, b in
             ((start.fx, other.fx), (start.fy, other.fy), (start.mz, other.mz))]

    def steady(slip_ratio, slip_angle, fz, camber):
        offset = slip_angle - math.radians(1.0)
        return (start.fx + slope[0] * offset, start.fy + slope[1] * offset,
                start.mz + slope[2] * offset)

    ramp_start = 40
    angles = math.radians(1.0) + np.maximum(np.arange(160) - ramp_start, 0) * STEP \
        * math.radians(0.4)
    transient, _, _ = run(model, start, "transient", angles)
    wheel = WheelTyre(model, "quasi_steady", steady)
    bare = WheelTyre(model, "quasi_steady")
    outputs = {}
    for name, tyre in (("steady", wheel), ("bare", bare)):
        for key, value in dataclasses.asdict(start.state).items():
            getattr(tyre.state, key)[...] = value
        steps = []
        for k, slip_angle in enumerate(angles):
            vx, vy, spin = hub(model, float(slip_angle))
            steps.append(tyre.step(k * STEP, vx, vy, spin, 0.0, FZ, STEP))
        outputs[name] = series(steps, 2)
    fy_t = series(transient, 2)
    held = slice(ramp_start + 30, 160)  # a transit and more into the ramp, still held
    assert wheel.held.held_steps > 100
    cornering = abs(slope[1])
    lag = cornering * math.radians(0.4) * RELAXATION_LENGTH / SPEED
    ripple = np.ptp(fy_t[:ramp_start])
    steady_gap = outputs["steady"][held] - fy_t[held]
    assert np.max(np.abs(steady_gap)) <= 2 * lag + ripple
    # a bare hold keeps Fy for a span while the slip moves on: over spans of up to
    # DEFAULT_INTERVAL it lags by a quarter of the ramp's force over one span at the least
    bare_gap = outputs["bare"][held] - fy_t[held]
    assert np.mean(bare_gap) - np.mean(steady_gap) >= \
        0.25 * cornering * math.radians(0.4) * DEFAULT_INTERVAL
