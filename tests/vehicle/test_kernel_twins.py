"""The numba kernels of :mod:`vehicle.kernels` against their numpy twins (tests/reference)."""

from __future__ import annotations

import numpy as np
import pytest

from tests.reference import vehicle_numpy as twin
from vehicle import kernels as vk
from vehicle.effects import neutral_road
from vehicle.parameters import pack
from vehicle.path import sample


def _table(tyre):
    return tyre.kernel_arrays()


def test_lookup_twin(tyre):
    rng = np.random.default_rng(1)
    n = 500
    # inside, on and beyond every edge, and unloaded
    kappa = rng.uniform(-0.4, 0.4, n)
    alpha = rng.uniform(-0.25, 0.25, n)
    fz = rng.uniform(-500.0, 9500.0, n)
    gamma = rng.uniform(-0.1, 0.1, n)
    assert np.any(fz < 0) and np.any(fz > 7500) and np.any(np.abs(kappa) > 0.3)
    expected = twin.lookup(tyre.slip_ratio, tyre.slip_angle, tyre.fz, tyre.camber, tyre.hermite,
                           kappa, alpha, fz, gamma)
    got = np.array([vk.table_lookup(tyre.slip_ratio, tyre.slip_angle, tyre.fz, tyre.camber,
                                   tyre.hermite, *p) for p in zip(kappa, alpha, fz, gamma,
                                                                 strict=True)])
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-9)


def _random_state(rng, speed):
    state = np.zeros(vk.N_STATE)
    state[vk.S_U] = speed
    state[vk.S_V] = rng.normal(0.0, 0.3)
    state[vk.S_R] = rng.normal(0.0, 0.2)
    state[vk.S_Z], state[vk.S_PHI], state[vk.S_TH] = rng.normal(0.0, [0.01, 0.02, 0.01])
    state[vk.S_W], state[vk.S_P], state[vk.S_Q] = rng.normal(0.0, [0.05, 0.1, 0.05])
    state[vk.S_ZW:vk.S_ZW + 4] = rng.normal(0.0, 0.01, 4)
    state[vk.S_ZWD:vk.S_ZWD + 4] = rng.normal(0.0, 0.1, 4)
    state[vk.S_OM:vk.S_OM + 4] = speed / 0.309 * (1.0 + rng.normal(0.0, 0.03, 4))
    state[vk.S_XIX:vk.S_XIX + 4] = rng.normal(0.0, 0.005, 4)
    state[vk.S_XIY:vk.S_XIY + 4] = rng.normal(0.0, 0.01, 4)
    state[vk.S_DELTA] = rng.normal(0.0, 0.05)
    return state


def _twin_step(twin_state, path_arrays, handling, dp, vp, tyre, path, dt, *external):
    """One step of the numpy twin's time loop (driver, actuators, forces, advance, integrators),
    with the table tyre or with ``external`` (forces, spin slope) tyre forces."""
    steer, force, _, vt, _ = twin.driver(twin_state, path_arrays, handling[0], handling[1], dp,
                                         vp)
    t_axle, t_brake, saturated = vk.actuators(twin_state[vk.S_FCMD], twin_state[vk.S_U],
                                             0.5 * (twin_state[vk.S_OM]
                                                    + twin_state[vk.S_OM + 1]), vp)
    wq, acc = twin.vehicle_forces(twin_state, t_axle, t_brake, vp, _table(tyre), *external)
    _, _, offset = twin.project(path.s, path.x, path.y, twin_state[vk.S_X], twin_state[vk.S_Y])
    twin_state = twin.advance(twin_state, wq, acc, vp, dt)
    twin_state[vk.S_DELTA] += dt / dp[vk.DP_STEER_LAG] * (steer - twin_state[vk.S_DELTA])
    twin_state[vk.S_FCMD] += dt / dp[vk.DP_LONG_LAG] * (force - twin_state[vk.S_FCMD])
    if not saturated:
        twin_state[vk.S_IV] += dt * (vt - twin_state[vk.S_U])
    twin_state[vk.S_IY] += dt * offset
    return twin_state


def _with_effects(vp):
    """Every effect slot away from neutral (vehicle.effects), the road's too."""
    vp = vp.copy()
    vp[vk.VP_LIFT_F], vp[vk.VP_LIFT_R] = 0.8, 1.3
    vp[vk.VP_RR_SPEED] = 0.03
    vp[vk.VP_TOE0:vk.VP_TOE0 + 4] = [0.004, -0.002, 0.0, 0.006]
    vp[vk.VP_STEER_COMP] = 1e-5
    vp[vk.VP_RELAX] = 1.7
    vp[vk.VP_GROWTH] = 2e-5
    vp[vk.VP_GRADE], vp[vk.VP_BANK], vp[vk.VP_MU] = 0.06, -0.04, 0.7
    return vp


@pytest.mark.parametrize("effects", [False, True])
@pytest.mark.parametrize("speed", [0.0, 1.2, 25.0])
def test_vehicle_step_twin(vehicle, tyre, speed, effects):
    """Forces, accelerations and one step from random states, at rest, slow (low-speed
    damping on) and fast; with drive and with brakes (a wheel at rest must stay there); on the
    nominal car and with every effect of vehicle.effects switched on."""
    rng = np.random.default_rng(int(speed * 10) + 3)
    vp = _with_effects(pack(vehicle)) if effects else pack(vehicle)
    for t_axle, t_brake in ((800.0, 0.0), (0.0, 6000.0)):
        state = _random_state(rng, speed)
        if speed == 0.0:
            state[vk.S_OM:vk.S_OM + 4] = [0.0, 0.01, 0.0, -0.01]
        wq = np.zeros((4, vk.N_WQ))
        acc = np.zeros(vk.N_ACC)
        vk.vehicle_forces(state, t_axle, t_brake, vp, *_table(tyre), wq, acc)
        wq_t, acc_t = twin.vehicle_forces(state, t_axle, t_brake, vp, _table(tyre))
        np.testing.assert_allclose(wq, wq_t, rtol=1e-10, atol=1e-8)
        np.testing.assert_allclose(acc, acc_t, rtol=1e-10, atol=1e-8)
        new_t = twin.advance(state, wq_t, acc_t, vp, 1e-3)
        vk.advance(state, wq, acc, vp, 1e-3)
        np.testing.assert_allclose(state, new_t, rtol=1e-10, atol=1e-12)
        if t_brake > 0.0 and speed == 0.0:
            # a wheel at rest whose brake holds more than the tyre's torque stays at rest
            held = np.abs(wq[:, vk.W_FX] * vp[vk.VP_RL]) < wq[:, vk.W_TBRAKE]
            held &= np.array([True, False, True, False])  # started at rest
            assert held.any()
            assert np.all(state[vk.S_OM:vk.S_OM + 4][held] == 0.0)


def test_driver_twin(vehicle, tyre, handling, driver):
    from tests.vehicle.conftest import straight_curve

    path = sample(straight_curve(120.0, 20.0, 200.0), 0.5)
    vp = pack(vehicle)
    dp = driver.pack()
    rng = np.random.default_rng(7)
    arrays = (path.s, path.x, path.y, path.heading, path.curvature, path.target_v2,
              path.target_a)
    for s in (10.0, 75.0, 150.0, 255.0):
        state = np.zeros(vk.N_STATE)
        x0, y0 = np.interp(s, path.s, path.x), np.interp(s, path.s, path.y)
        state[vk.S_X] = x0 + rng.normal(0.0, 0.3)
        state[vk.S_Y] = y0 + rng.normal(0.0, 0.3)
        state[vk.S_PSI] = np.interp(s, path.s, path.heading) + rng.normal(0.0, 0.02)
        state[vk.S_U], state[vk.S_V] = 19.0, 0.2
        state[vk.S_IV], state[vk.S_IY] = 0.4, 0.1
        got = vk.driver(state, *arrays, handling[0], handling[1], dp, vp, 0)
        steer, force, s_t, vt, at = twin.driver(state, arrays, handling[0], handling[1], dp, vp)
        assert got[0] == pytest.approx(steer, rel=1e-6, abs=1e-8)
        assert got[1] == pytest.approx(force, rel=1e-9)
        assert got[3] == pytest.approx(s_t, abs=1e-9)
        assert (got[6], got[7]) == pytest.approx((vt, at), rel=1e-9)


def test_simulation_loop_twin(vehicle, tyre, handling, driver):
    """200 closed-loop steps of the kernel loop against the twin's step and driver."""
    from tests.vehicle.conftest import straight_curve

    path = sample(straight_curve(150.0, 15.0, 100.0), 0.5)
    vp, dp, dt = pack(vehicle), driver.pack(), 1e-3
    arrays = (path.s, path.x, path.y, path.heading, path.curvature, path.target_v2,
              path.target_a)
    state = np.zeros(vk.N_STATE)
    state[vk.S_U] = 15.0
    state[vk.S_OM:vk.S_OM + 4] = 15.0 / vehicle["rolling_radius"]
    state[vk.S_X] = 55.0
    state[vk.S_Y] = 0.3
    twin_state = state.copy()
    record = np.zeros((201, vk.N_RECORD))
    vk.simulate(state, vp, dp, *_table(tyre), *arrays, path.section,
                neutral_road(len(path.labels)), handling[0], handling[1],
               dt, 199 * dt, 1.0, 1, record)  # steps 0..199: 200 advances
    for _ in range(200):
        twin_state = _twin_step(twin_state, arrays, handling, dp, vp, tyre, path, dt)
    assert abs(state[vk.S_DELTA]) > 1e-4  # the driver was steering back onto the path
    np.testing.assert_allclose(state, twin_state, rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize("speed", [0.0, 1.2, 25.0])
def test_external_forces_and_implicit_spin_twin(vehicle, tyre, speed):
    """Forces given from outside (an external tyre model), the wheels' inputs handed to it, and
    the linearly implicit spin step, from random states."""
    rng = np.random.default_rng(int(speed * 10) + 11)
    vp = pack(vehicle)
    for t_axle, t_brake in ((800.0, 0.0), (0.0, 6000.0)):
        state = _random_state(rng, speed)
        forces = rng.normal(0.0, [1500.0, 2000.0, 40.0], (4, 3))
        slope = rng.uniform(0.0, 400.0, 4)
        hub = np.zeros((4, vk.N_HUB))
        vk.wheel_inputs(state, vp, hub)
        np.testing.assert_allclose(hub, twin.wheel_inputs(state, vp), rtol=1e-12, atol=1e-14)
        wq = np.zeros((4, vk.N_WQ))
        acc = np.zeros(vk.N_ACC)
        vk.external_forces(state, t_axle, t_brake, vp, *_table(tyre)[5:], forces, slope, wq,
                           acc)
        wq_t, acc_t = twin.vehicle_forces(state, t_axle, t_brake, vp, _table(tyre), forces,
                                          slope)
        np.testing.assert_allclose(wq, wq_t, rtol=1e-10, atol=1e-8)
        np.testing.assert_allclose(acc, acc_t, rtol=1e-10, atol=1e-8)
        new_t = twin.advance(state, wq_t, acc_t, vp, 1e-3)
        vk.advance(state, wq, acc, vp, 1e-3)
        np.testing.assert_allclose(state, new_t, rtol=1e-10, atol=1e-12)


def test_implicit_spin_is_the_explicit_step_on_a_stiffer_inertia(vehicle, tyre):
    """With ``dFx/d omega = S`` the spin change is that of the inertia ``I + dt r_l S``: the
    force the tyre adds while the spin changes over the step is taken into account."""
    vp = pack(vehicle)
    dt = 1e-3
    state = _random_state(np.random.default_rng(5), 15.0)
    forces = np.full((4, 3), 0.0)
    forces[:, 0] = [-900.0, -700.0, 300.0, 200.0]
    changes = []
    for slope in (np.zeros(4), np.full(4, 500.0)):
        s = state.copy()
        wq = np.zeros((4, vk.N_WQ))
        acc = np.zeros(vk.N_ACC)
        vk.external_forces(s, 1000.0, 0.0, vp, *_table(tyre)[5:], forces, slope, wq, acc)
        before = s[vk.S_OM:vk.S_OM + 4].copy()
        vk.advance(s, wq, acc, vp, dt)
        changes.append(s[vk.S_OM:vk.S_OM + 4] - before)
    inertia = np.array([vp[vk.VP_IWF]] * 2 + [vp[vk.VP_IWR]] * 2)
    resist = vp[vk.VP_FR] * wq[:, vk.W_FZ] * vp[vk.VP_RL]  # rolling resistance (no brake)
    torque = wq[:, vk.W_TDRIVE] - forces[:, 0] * vp[vk.VP_RL] - np.sign(
        state[vk.S_OM:vk.S_OM + 4]) * resist
    np.testing.assert_allclose(changes[0], dt * torque / inertia, rtol=1e-9)
    np.testing.assert_allclose(changes[1], dt * torque / (inertia + dt * vp[vk.VP_RL] * 500.0),
                               rtol=1e-9)


def _loop_arrays(path):
    return (path.s, path.x, path.y, path.heading, path.curvature, path.target_v2,
            path.target_a, path.section, neutral_road(len(path.labels)))


def test_stepwise_table_run_is_the_whole_run(vehicle, tyre, handling, driver):
    """``run_steps`` one step at a time (as an external tyre model drives it) and the whole
    ``simulate`` loop are the same code: identical records, bit for bit."""
    from tests.vehicle.conftest import straight_curve

    path = sample(straight_curve(150.0, 15.0, 60.0, lead=20.0, stop=20.0), 0.5)
    vp, dp, dt = pack(vehicle), driver.pack(), 1e-3
    start = np.zeros(vk.N_STATE)
    start[vk.S_U] = 15.0
    start[vk.S_OM:vk.S_OM + 4] = 15.0 / vehicle["rolling_radius"]
    n = 1500
    whole, record = start.copy(), np.zeros((n + 1, vk.N_RECORD))
    vk.simulate(whole, vp, dp, *_table(tyre), *_loop_arrays(path), handling[0], handling[1],
                dt, (n - 1) * dt, 1.0, 1, record)
    stepwise, record_s = start.copy(), np.zeros((n + 1, vk.N_RECORD))
    loop, wq, acc = vk.new_loop(), np.zeros((4, vk.N_WQ)), np.zeros(vk.N_ACC)
    for k in range(n):
        status, _ = vk.run_steps(k, k + 1, stepwise, vp, dp, *_table(tyre), *_loop_arrays(path),
                                 handling[0], handling[1], dt, 1.0, 1, record_s, False,
                                 np.zeros((4, 3)), np.zeros(4), loop, wq, acc,
                                 np.zeros((4, vk.N_HUB)))
        assert status == vk.CONTINUE
    assert np.array_equal(stepwise, whole)
    assert np.array_equal(record_s, record)


def _linear_tyre(hub, vp):
    """A tyre with no memory for the loop test: forces proportional to the slip velocities."""
    forces = np.zeros((4, 3))
    slip = hub[:, vk.H_OMEGA] * vp[vk.VP_RE] - hub[:, vk.H_VX]
    forces[:, 0] = 2500.0 * slip
    forces[:, 1] = -3000.0 * hub[:, vk.H_VY] - 800.0 * hub[:, vk.H_GAMMA]
    forces[:, 2] = 40.0 * hub[:, vk.H_VY]
    return forces, np.full(4, 2500.0 * vp[vk.VP_RE])


def test_external_loop_twin(vehicle, tyre, handling, driver):
    """200 closed-loop steps with the forces of an external tyre (computed between the steps
    from the wheels' inputs) against the twin's driver, forces and step."""
    from tests.vehicle.conftest import straight_curve

    path = sample(straight_curve(150.0, 15.0, 100.0), 0.5)
    vp, dp, dt = pack(vehicle), driver.pack(), 1e-3
    arrays = _loop_arrays(path)
    state = np.zeros(vk.N_STATE)
    state[vk.S_U] = 15.0
    state[vk.S_OM:vk.S_OM + 4] = 15.0 / vehicle["rolling_radius"]
    state[vk.S_X] = 55.0
    state[vk.S_Y] = 0.3
    twin_state = state.copy()
    record = np.zeros((201, vk.N_RECORD))
    loop, wq, acc = vk.new_loop(), np.zeros((4, vk.N_WQ)), np.zeros(vk.N_ACC)
    hub = np.zeros((4, vk.N_HUB))
    vk.wheel_inputs(state, vp, hub)
    for k in range(200):
        forces, slope = _linear_tyre(hub, vp)
        status, _ = vk.run_steps(k, k + 1, state, vp, dp, *_table(tyre), *arrays, handling[0],
                                 handling[1], dt, 1.0, 1, record, True, forces, slope, loop, wq,
                                 acc, hub)
        assert status == vk.CONTINUE
        forces_t, slope_t = _linear_tyre(twin.wheel_inputs(twin_state, vp), vp)
        twin_state = _twin_step(twin_state, arrays[:7], handling, dp, vp, tyre, path, dt,
                                forces_t, slope_t)
    assert abs(state[vk.S_DELTA]) > 1e-4  # the driver was steering back onto the path
    np.testing.assert_allclose(state, twin_state, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(hub, twin.wheel_inputs(twin_state, vp), rtol=1e-7, atol=1e-9)
    # the recorded forces are the external tyre's
    np.testing.assert_allclose(record[199, vk.N_CHASSIS + vk.WHEEL_CHANNELS.index(vk.W_FY)],
                               wq[0, vk.W_FY])


def test_each_wheel_reads_its_own_table(vehicle, tyre, table_ds):
    """A table per wheel (:class:`vehicle.tyre.WheelTables`): scaling one wheel's table (and
    its relaxation lengths) changes that wheel's forces by the same factor and no other
    wheel's, in the kernel as in its twin; four copies of one table are that table."""
    from vehicle.tyre import TableTyre, WheelTables

    scaled_ds = table_ds.copy()
    for name in ("Fx", "Fy", "Mz", "relaxation_length_lateral"):
        scaled_ds[name] = 0.7 * scaled_ds[name]
    weak = TableTyre.from_dataset(scaled_ds, source="scaled")
    vp = pack(vehicle)
    rng = np.random.default_rng(11)
    for wheel in range(4):
        tables = WheelTables(tuple(weak if i == wheel else tyre for i in range(4)))
        state = _random_state(rng, 20.0)
        outcomes = []
        for arrays in (_table(tyre), tables.kernel_arrays()):
            wq = np.zeros((4, vk.N_WQ))
            acc = np.zeros(vk.N_ACC)
            vk.vehicle_forces(state.copy(), 800.0, 0.0, vp, *arrays, wq, acc)
            outcomes.append(wq)
        wq_t, _ = twin.vehicle_forces(state, 800.0, 0.0, vp, tables.kernel_arrays())
        np.testing.assert_allclose(outcomes[1], wq_t, rtol=1e-10, atol=1e-8)
        base, each = outcomes
        others = [i for i in range(4) if i != wheel]
        np.testing.assert_array_equal(each[others], base[others])
        # the slips are the deflection states' (their relaxation length changed too)
        np.testing.assert_allclose(each[wheel, vk.W_SIGY], 0.7 * base[wheel, vk.W_SIGY],
                                   rtol=1e-12)
        assert each[wheel, vk.W_FY] != base[wheel, vk.W_FY]
    # one table on all four wheels: each wheel's slice is that table, contiguous for numba
    kg, ag, zg, cg, hermite, sgz, sgy, sgx = _table(tyre)
    for grid, own in ((kg, tyre.slip_ratio), (ag, tyre.slip_angle), (zg, tyre.fz),
                      (cg, tyre.camber), (sgz, tyre.fz)):
        np.testing.assert_array_equal(grid, own)
    assert hermite.shape == (4, *tyre.hermite.shape) and hermite.flags.c_contiguous
    assert sgy.shape == sgx.shape == (4, tyre.fz.size)
    for i in range(4):
        np.testing.assert_array_equal(hermite[i], tyre.hermite)
        np.testing.assert_array_equal(sgy[i], tyre.sigma_lateral)
        np.testing.assert_array_equal(sgx[i], tyre.sigma_longitudinal)


def test_wheel_tables_must_share_a_grid(tyre):
    from tests.vehicle.synthetic_table import make_table
    from vehicle.tyre import TableTyre, WheelTables

    other = TableTyre.from_dataset(make_table(fz=(2000.0, 4000.0, 6000.0)), source="other")
    with pytest.raises(ValueError, match="fz grid"):
        WheelTables((tyre, tyre, other, tyre))
    with pytest.raises(ValueError, match="one table per wheel"):
        WheelTables((tyre,) * 3)
