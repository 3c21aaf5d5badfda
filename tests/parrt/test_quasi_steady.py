"""Quasi-steady contact (:mod:`parrt.quasi_steady`) against the transient update.

Both modes start from the rig's steady state (:func:`parrt.rig.steady_state`), so that on a
constant history the transient update stays on it and every difference is the quasi-steady
mode's own. The bounds are derived in each test.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from parrt.model import TyreModel
from parrt.parameters import load_tyre
from parrt.quasi_steady import pass_shares, simulate_history_quasi_steady
from parrt.rig import RigCondition, steady_state
from parrt.simulate import HubHistory, simulate_history

TYRE = Path(__file__).resolve().parents[2] / "scenarios" / "tyres" / "reference_195_65_R15.yaml"
SPEED, FZ = 20.0, 4500.0
CHUNK = 2e-3
# the reference tyre's published figures at 4500 N, 20 m/s (docs/tyre.md, Reference tyre)
CORNERING_STIFFNESS = 85.7e3  # N/rad
RELAXATION_LENGTH = 0.522  # m


@pytest.fixture(scope="module")
def model() -> TyreModel:
    return TyreModel(load_tyre(TYRE))


@pytest.fixture(scope="module")
def start(model):
    """The steady state at 1 deg slip angle, free rolling."""
    return steady_state(model, RigCondition(SPEED, math.radians(1.0), 0.0, 0.0, FZ),
                        tolerance=1e-6)


def history(time: np.ndarray, slip_angle: np.ndarray) -> HubHistory:
    n = time.size
    return HubHistory(time, np.full(n, SPEED), slip_angle, np.zeros(n), np.zeros(n),
                      np.full(n, FZ))


def both(model, start, hub: HubHistory):
    """Both modes from the steady state: (dataset, state, mass lost meanwhile) each."""
    out = {}
    for contact in ("transient", "quasi_steady"):
        state = start.state.copy()
        before = state.wear_mass.copy()
        simulate = simulate_history_quasi_steady if contact == "quasi_steady" \
            else simulate_history
        data, state = simulate(model, hub, chunk=CHUNK, state=state)
        out[contact] = (data, state, state.wear_mass - before)
    return out["transient"], out["quasi_steady"]


def test_pass_shares_count_each_pass():
    # 7 pitches on a belt of 5 brushes from brush 3: brushes 4, 0, 1, 2, 3, 4, 0 pass
    shares = pass_shares(3, 7, 5)
    assert np.allclose(shares * 7, [2, 1, 1, 1, 2])
    assert shares.sum() == pytest.approx(1.0)


def test_constant_slip_agrees_with_transient(model, start):
    """Held inputs: the quasi-steady chunks are transient chunks of the same steady field
    (windows) or interpolations between two of them, so each quasi-steady chunk mean lies
    within the range of the transient chunk means, and so do the run's means and mass rate:
    they differ by at most that range (the chunks' phase against the pitch)."""
    time = np.linspace(0.0, 0.3, 61)
    transient, quasi = both(model, start, history(time, np.full(time.size, math.radians(1.0))))
    assert quasi[0].attrs["transient_share"] < 0.3  # it did skip
    for name in ("Fx", "Fy", "Mz", "wear_rate"):
        chunks = transient[0][name].values
        bound = np.ptp(chunks) + 1e-12 * np.abs(chunks).max()
        assert abs(quasi[0][name].values.mean() - chunks.mean()) <= bound, name
    rates = transient[0]["wear_rate"].values
    duration = time[-1] - time[0]
    mass_bound = np.ptp(rates) * duration
    assert abs(quasi[2].sum() - transient[2].sum()) <= mass_bound
    assert abs(quasi[2].sum() - transient[2].sum()) < 0.005 * transient[2].sum()
    # each row's mass: the rows' shares of the rate are carried by the same windows
    rows_t, rows_q = transient[2].sum(axis=0), quasi[2].sum(axis=0)
    worn = rows_t > 1e-3 * rows_t.max()
    assert np.allclose(rows_q[worn], rows_t[worn], rtol=0.01)
    # the rig's steady state, reached independently (its march holds the structure and
    # takes the rig's own step, the chunks a 4 % shorter one), has nearly the same rate
    assert quasi[2].sum() / duration == pytest.approx(start.wear_rate, rel=0.03)
    assert quasi[0]["Fy"].values.mean() == pytest.approx(start.fy, rel=0.005)


def test_slow_ramp_agrees_with_transient(model, start):
    """A slip-angle ramp of 0.5 deg/s, no force tracking. The transient tyre lags the steady
    response by its relaxation time sigma / V (26 ms), its Fy by C_alpha alpha_dot sigma / V
    (20 N); the quasi-steady mode re-establishes the steady field in a lead-in of a transit
    after each span, its structure set at rest where the forces are expected, and relaxes
    from there once more: it lags the transient by up to another relaxation time, so that
    their Fy differ by up to twice that force (and the chunks' phase scatter) and their mass
    by that force over the mean Fy times the wear rate's exponent in force, read off the
    rig's steady states at the ramp's two ends (6 % here; measured 1.5 %, within the 2 % of
    issue 18)."""
    rate = math.radians(0.5)  # rad/s
    time = np.linspace(0.0, 0.4, 81)
    transient, quasi = both(model, start, history(time, math.radians(1.0) + rate * time))
    assert quasi[0].attrs["transient_share"] < 0.5  # it did skip
    lag = CORNERING_STIFFNESS * rate * RELAXATION_LENGTH / SPEED
    fy_t, fy_q = transient[0]["Fy"].values, quasi[0]["Fy"].values
    phase = np.ptp(np.diff(fy_t))  # chunk-to-chunk scatter beyond the trend
    assert np.max(np.abs(fy_q - fy_t)) <= 2.0 * lag + phase
    end = steady_state(model, RigCondition(SPEED, math.radians(1.0) + rate * time[-1], 0.0,
                                           0.0, FZ), state=start.state.copy(), tolerance=1e-6)
    exponent = math.log(end.wear_rate / start.wear_rate) / math.log(end.fy / start.fy)
    mass_bound = exponent * 2.0 * lag / abs(fy_t.mean())
    assert quasi[2].sum() == pytest.approx(transient[2].sum(), rel=min(mass_bound, 0.02))


def test_step_input_runs_transient(model, start):
    """A step of 1 deg in slip angle: the span the indicator would skip may not contain it,
    so the transient update runs from the chunk after the step on until the forces have
    settled (at least two patch transits), the chunks there are the transient mode's own
    chunks of the same inputs, and skipping resumes once the tyre has relaxed."""
    time = np.concatenate((np.linspace(0.0, 0.1, 21), np.linspace(0.101, 0.4, 60)))
    alpha = np.where(time < 0.1005, math.radians(1.0), math.radians(2.0))
    transient, quasi = both(model, start, history(time, alpha))
    centres = quasi[0]["time"].values
    ran = quasi[0]["transient_update"].values.astype(bool)
    transit = model.footprint(FZ).length.max() / SPEED
    after = (centres > 0.1) & (centres < 0.1 + 2.0 * transit + CHUNK)
    assert ran[after].all()
    assert not ran[centres > 0.3].all()  # settled: skipping again
    # from the step on the two runs see the same inputs from nearly the same state
    fy_t, fy_q = transient[0]["Fy"].values, quasi[0]["Fy"].values
    assert np.max(np.abs(fy_q[after] - fy_t[after])) < 0.01 * FZ
    assert quasi[2].sum() == pytest.approx(transient[2].sum(), rel=0.02)
