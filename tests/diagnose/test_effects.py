"""Each effect of vehicle.effects changes what its physics says, by the amount a derivation
written here gives, and leaves the rest alone; at its neutral values it changes nothing."""

from __future__ import annotations

import numpy as np
import pytest

from tests.vehicle.conftest import straight_curve
from tracks import Section, Track
from vehicle import kernels as vk
from vehicle.effects import EFFECTS, AppliedEffect, packed
from vehicle.parameters import pack
from vehicle.path import sample
from vehicle.simulation import prepare, run

SPEED = 20.0


def _straight() -> Track:
    return Track("straight", (Section("A", "straight", 60.0, SPEED, SPEED),
                              Section("B", "straight", 400.0, SPEED, SPEED),
                              Section("C", "straight", 80.0, SPEED, 0.0)))


def _drive(car, track, effects=()):
    path, findings, _ = prepare(sample(track, 0.5), car.vehicle, car.tyre,
                                car.driver["planning_margin"])
    return run(path, car.vehicle, car.tyre, car.driver, car.settings, findings=findings,
               effects=effects)


def _steady(result, s0, s1):
    """Mean record row over arc length [s0, s1] [m]."""
    s = result.record[:, vk.C_S]
    return result.record[(s > s0) & (s < s1)].mean(axis=0)


def _wheel(row, channel):
    c = vk.WHEEL_CHANNELS.index(channel)
    return np.array([row[vk.N_CHASSIS + i * vk.N_WHEEL_CH + c] for i in range(4)])


@pytest.fixture(scope="module")
def straight_run(car):
    return _drive(car, _straight())


def test_every_effect_is_neutral_at_its_neutral_values(car):
    """Switched on at its neutral values, an effect leaves the run identical to the bit."""
    track = straight_curve(80.0, 15.0, 120.0)
    plain = _drive(car, track).record
    for name, effect in EFFECTS.items():
        if name == "none":
            continue
        applied = AppliedEffect(name, dict(effect.neutral), (1,) if effect.local else (),
                                effect.options[0] if effect.options else "")
        assert np.array_equal(_drive(car, track, [applied]).record, plain), name


def test_grade_costs_m_g_sin_theta_which_the_accelerometer_reads(car, straight_run):
    grade = 0.05
    uphill = _drive(car, _straight(), [AppliedEffect("road_grade", {"grade": grade}, (1,))])
    a, b = _steady(straight_run, 250, 420), _steady(uphill, 250, 420)
    extra = (_wheel(b, vk.W_TDRIVE).sum() - _wheel(a, vk.W_TDRIVE).sum()) \
        / car.vehicle["loaded_radius"]
    assert extra == pytest.approx(car.vehicle["mass"] * car.vehicle["gravity"] * np.sin(grade),
                                  rel=0.03)
    # at steady speed up the slope the accelerometer reads the tyres' g sin(grade)
    assert b[vk.C_AX] - a[vk.C_AX] == pytest.approx(car.vehicle["gravity"] * np.sin(grade),
                                                    rel=0.03)
    assert abs(b[vk.C_AY]) < 0.01 and abs(b[vk.C_VX] - a[vk.C_VX]) < 0.05


def test_bank_carries_g_sin_phi_of_the_turn(car):
    """In a steady left turn banked into it by phi the tyres carry v^2/R - g sin(phi) per unit
    mass, which is what the accelerometer reads."""
    bank = 0.08
    track = straight_curve(100.0, 15.0, 250.0)
    flat = _drive(car, track)
    banked = _drive(car, track, [AppliedEffect("road_bank", {"bank": bank}, (1,))])
    a, b = _steady(flat, 150, 280), _steady(banked, 150, 280)
    assert b[vk.C_AY] - a[vk.C_AY] == pytest.approx(-car.vehicle["gravity"] * np.sin(bank),
                                                    rel=0.05)
    assert abs(b[vk.C_VX] - a[vk.C_VX]) < 0.05  # the speed is the driver's, unchanged


def test_downforce_loads_each_axle_by_its_share(car, straight_run):
    front, rear = 0.8, 1.4
    aero = _drive(car, _straight(), [AppliedEffect("aero_downforce", {
        "lift_area_front": front, "lift_area_rear": rear})])
    a, b = _steady(straight_run, 250, 420), _steady(aero, 250, 420)
    q = 0.5 * car.vehicle["air_density"] * b[vk.C_VX] ** 2
    gained = _wheel(b, vk.W_FZ) - _wheel(a, vk.W_FZ)
    assert gained[:2].sum() == pytest.approx(q * front, rel=0.02)
    assert gained[2:].sum() == pytest.approx(q * rear, rel=0.02)


def test_rolling_resistance_rises_with_speed_as_declared(car, straight_run):
    k = 0.04
    more = _drive(car, _straight(), [AppliedEffect("rolling_resistance_speed",
                                                   {"speed_coefficient": k})])
    a, b = _steady(straight_run, 250, 420), _steady(more, 250, 420)
    extra = (_wheel(b, vk.W_TDRIVE).sum() - _wheel(a, vk.W_TDRIVE).sum()) \
        / car.vehicle["loaded_radius"]
    expected = car.vehicle["rolling_resistance"] * k * b[vk.C_VX] \
        * _wheel(b, vk.W_FZ).sum()
    assert extra == pytest.approx(expected, rel=0.05)


def test_tyre_growth_slows_the_wheels_by_the_grown_radius(car, straight_run):
    growth = 2e-5
    grown = _drive(car, _straight(), [AppliedEffect("tyre_growth", {"growth": growth})])
    a, b = _steady(straight_run, 250, 420), _steady(grown, 250, 420)
    rear_a = a[vk.C_OMEGA + 2]
    # free-rolling rear wheel: omega R (1 + g (omega R)^2) = v, solved by fixed point
    radius = car.vehicle["rolling_radius"]
    omega = rear_a
    for _ in range(50):
        omega = rear_a / (1.0 + growth * (omega * radius) ** 2)
    assert b[vk.C_OMEGA + 2] == pytest.approx(omega, rel=2e-4)
    assert abs(b[vk.C_VX] - a[vk.C_VX]) < 0.01


def test_toe_offset_turns_only_its_wheel(car):
    vp = pack(car.vehicle)
    with_toe, _ = packed(vp, 1, [AppliedEffect("toe_misalignment", {"toe_offset": 0.01},
                                               option="RR")])
    state = np.zeros(vk.N_STATE)
    state[vk.S_U] = 20.0
    for i in range(4):
        plain = vk.wheel_kinematics(state, vp, i)[1]
        toed = vk.wheel_kinematics(state, with_toe, i)[1]
        # toe-in turns a right wheel to the left (+) and a left wheel to the right
        expected = plain + (0.01 if i == 3 else 0.0)
        assert toed == pytest.approx(expected, abs=1e-15)


def test_relaxation_factor_scales_the_lengths_and_not_the_steady_forces(car):
    track = straight_curve(80.0, 15.0, 200.0)
    plain = _drive(car, track)
    lag = _drive(car, track, [AppliedEffect("carcass_lag", {"relaxation_factor": 2.5})])
    a, b = _steady(plain, 150, 240), _steady(lag, 150, 240)
    assert b[vk.C_AY] == pytest.approx(a[vk.C_AY], rel=5e-3)
    assert b[vk.C_STEER] == pytest.approx(a[vk.C_STEER], rel=2e-2)
    # the transient differs: the yaw rate builds later at the curve entry
    entry = (plain.record[:, vk.C_S] > 60) & (plain.record[:, vk.C_S] < 75)
    entry_b = (lag.record[:, vk.C_S] > 60) & (lag.record[:, vk.C_S] < 75)
    assert lag.record[entry_b, vk.C_R].mean() < plain.record[entry, vk.C_R].mean()


def test_road_friction_keeps_the_stiffness_and_scales_the_peak(car):
    vp = pack(car.vehicle)
    arrays = car.tyre.kernel_arrays()
    state = np.zeros(vk.N_STATE)
    state[vk.S_U] = 20.0
    state[vk.S_OM:vk.S_OM + 4] = 20.0 / car.vehicle["rolling_radius"]

    def lateral(mu, slip):
        v = vp.copy()
        v[vk.VP_MU] = mu
        s = state.copy()
        s[vk.S_XIY:vk.S_XIY + 4] = np.tan(slip) * 0.5  # deflection for a slip angle
        wq = np.zeros((4, vk.N_WQ))
        acc = np.zeros(vk.N_ACC)
        vk.vehicle_forces(s, 0.0, 0.0, v, *arrays, wq, acc)
        return wq[2, vk.W_FY]

    mu = 0.6
    a1, a2 = np.radians(0.2), np.radians(0.4)
    # the cornering stiffness (a slope: camber thrust offsets the force itself) is kept
    assert lateral(mu, a2) - lateral(mu, a1) == pytest.approx(
        lateral(1.0, a2) - lateral(1.0, a1), rel=0.03)
    slips = np.radians(np.linspace(1.0, 14.0, 40))
    peak = max(abs(lateral(1.0, a)) for a in slips)
    peak_mu = max(abs(lateral(mu, a)) for a in slips)
    assert peak_mu == pytest.approx(mu * peak, rel=0.03)


def test_steer_compliance_costs_k_times_the_front_force_of_steer(car):
    k = 1e-5
    track = straight_curve(80.0, 15.0, 200.0)
    plain = _drive(car, track)
    soft = _drive(car, track, [AppliedEffect("steer_compliance", {"compliance": k})])
    a, b = _steady(plain, 150, 240), _steady(soft, 150, 240)
    front_force = _wheel(b, vk.W_FY)[:2].sum()
    # the driver holds the same path: the road wheels as before, the steer more by k Fy
    assert b[vk.C_STEER] - a[vk.C_STEER] == pytest.approx(k * front_force, rel=0.1)


def test_every_effect_declares_where_a_diagnosis_first_looks():
    """A probe per parameter, within its bounds and away from neutral (a screening step)."""
    for name, effect in EFFECTS.items():
        assert set(effect.probe) == {p.name for p in effect.parameters}, name
        for p in effect.parameters:
            assert p.lower <= effect.probe[p.name] <= p.upper, (name, p.name)
            assert effect.probe[p.name] != effect.neutral[p.name], (name, p.name)
