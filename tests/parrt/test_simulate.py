"""Simulation mode: the tyre driven by a hub history."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from parrt.model import TyreModel
from parrt.rig import RigCondition, steady_state
from parrt.simulate import HubHistory, simulate_history
from toolbox.inputs import InputError

ALPHA = math.radians(2.0)


@pytest.fixture(scope="module")
def model(reference_tyre) -> TyreModel:
    return TyreModel(reference_tyre)


@pytest.fixture(scope="module")
def steady(model):
    return steady_state(model, RigCondition(20.0, ALPHA, 0.02, 0.0, 4500.0))


# s: long enough for the force tracking's overshoot (period about 0.2 s) to have died out in
# the last 80 ms the settling tests average over
SETTLING = 0.4


def constant_history(n=31, duration=0.3, **changes):
    t = np.linspace(0.0, duration, n)
    values = dict(speed=20.0 * math.cos(ALPHA), slip_angle=ALPHA, slip_ratio=0.0, camber=0.0,
                  fz=4500.0)
    values.update(changes)
    arrays = {k: np.full(n, v) if np.isscalar(v) else v for k, v in values.items()}
    return t, arrays


def test_constant_history_settles_on_the_steady_state_and_tracks_fx(model, steady):
    """The history asks zero slip ratio but the force of 2 % slip: tracking supplies the slip."""
    t, arrays = constant_history(n=41, duration=SETTLING)
    history = HubHistory(t, **arrays, fx=np.full(t.size, steady.fx),
                         fy=np.full(t.size, steady.fy))
    run, _ = simulate_history(model, history)
    late = slice(-40, None)
    assert run["Fx"].values[late].mean() == pytest.approx(steady.fx, rel=0.005)
    assert run["Fy"].values[late].mean() == pytest.approx(steady.fy, rel=0.005)
    assert np.abs(run["Fy_difference"].values[late]).max() < 0.01 * abs(steady.fy)


def test_tracking_supplies_the_slip_angle_the_lateral_force_needs(model, steady):
    """The history asks 1.6 deg where the tyre needs 2 deg for its Fy (a table that lies over the
    tyre): the tracking adds the missing slip angle, and without it Fy falls short."""
    t, arrays = constant_history(n=41, duration=SETTLING, slip_angle=math.radians(1.6),
                                 slip_ratio=0.02)
    history = HubHistory(t, **arrays, fx=np.full(t.size, steady.fx),
                         fy=np.full(t.size, steady.fy))
    late = slice(-40, None)
    tracked, _ = simulate_history(model, history)
    assert tracked["Fy"].values[late].mean() == pytest.approx(steady.fy, rel=0.005)
    free, _ = simulate_history(model, history, track_fy=False)
    assert abs(free["Fy"].values[late].mean()) < 0.9 * abs(steady.fy)


def test_lateral_tracking_stops_at_its_limit_when_the_tyre_cannot_give_the_force(model):
    """A history asking twice the tyre's grip: the correction stops at its bound, finite."""
    t, arrays = constant_history(duration=0.5)
    history = HubHistory(t, **arrays, fy=np.full(t.size, -2.5 * 4500.0))
    run, _ = simulate_history(model, history)
    assert np.all(np.isfinite(run["Fy"].values))
    assert abs(run["Fy"].values[-20:].mean()) < 1.3 * 4500.0


def test_wear_rates_integrate_to_the_wear_map(model):
    t, arrays = constant_history(duration=0.1, slip_ratio=0.05)
    run, state = simulate_history(model, HubHistory(t, **arrays))
    chunk = (t[-1] - t[0]) / run["time"].size
    assert float(run["wear_rate"].sum()) * chunk == pytest.approx(state.wear_mass.sum(),
                                                                  rel=1e-9)
    assert state.wear_mass.sum() > 0.0


def test_a_wheel_off_the_ground_carries_nothing(model):
    t, arrays = constant_history(duration=0.06)
    arrays["fz"] = np.where(t > 0.03, 0.0, 4500.0)
    run, state = simulate_history(model, HubHistory(t, **arrays))
    assert np.all(run["Fz"].values[run["time"].values > 0.035] == 0.0)
    assert np.all(np.isfinite(run["Fy"].values))


def test_reads_a_wheel_of_a_vehicle_run(model):
    t = np.linspace(0.0, 0.05, 51)
    wheels = ["LF", "RF", "LR", "RR"]
    shape = (t.size, 4)
    run = xr.Dataset(
        {"hub_speed": (("time", "wheel"), np.full(shape, 15.0)),
         "slip_angle": (("time", "wheel"), np.full(shape, 0.01)),
         "slip_ratio": (("time", "wheel"), np.zeros(shape)),
         "camber": (("time", "wheel"), np.zeros(shape)),
         "Fz": (("time", "wheel"), np.full(shape, 4000.0)),
         "Fx": (("time", "wheel"), np.zeros(shape)),
         "Fy": (("time", "wheel"), np.full(shape, -800.0))},
        coords={"time": t, "wheel": wheels})
    history = HubHistory.from_vehicle_run(run, "RF")
    assert history.label == "RF"
    result, _ = simulate_history(model, history)
    assert result.attrs["wheel"] == "RF"
    assert result["Fy"].values[-1] < 0.0
    with pytest.raises(InputError, match="no wheel"):
        HubHistory.from_vehicle_run(run, "XX")


def test_bad_histories_are_refused():
    t, arrays = constant_history()
    with pytest.raises(InputError, match="time must increase"):
        HubHistory(t[::-1], **arrays)
    arrays["speed"] = -arrays["speed"]
    with pytest.raises(InputError, match="negative speed"):
        HubHistory(t, **arrays)
