"""numba kernel of a replay on recorded inputs: the car steered by the recorded steer and held
on the recorded speed.

The vehicle's own step (:mod:`vehicle.kernels`: table tyre, 14-DOF chassis, semi-implicit
Euler) is reused as it is; only the driver differs. The road wheels take the recorded steer
(less what steer compliance takes back), and throttle and brake hold the recorded speed:
feedforward of the recorded acceleration read one pedal lag ahead, plus PI on the speed error,
through the car's first-order pedal lag. The pure-numpy twin is
``tests/reference/replay_numpy.py``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from vehicle.kernels import (
    DP_LONG_LAG,
    N_ACC,
    N_WQ,
    NOT_FINITE,
    OK,
    R_BANK,
    R_GRADE,
    R_MU,
    S_DELTA,
    S_FCMD,
    S_IV,
    S_OM,
    S_U,
    VP_BANK,
    VP_CDA,
    VP_FR,
    VP_G,
    VP_GRADE,
    VP_M,
    VP_MU,
    VP_PMAX,
    VP_RHO,
    VP_RL,
    VP_STEER_COMP,
    VP_TBMAX,
    VP_TMAX,
    W_FY,
    _record,
    actuators,
    advance,
    locate,
    runaway,
    vehicle_forces,
)

# ---- replay controller gains (packed by diagnose.replay) ------------------------------------
G_SPEED, G_SPEED_INT = range(2)
N_GAINS = 2


@njit(cache=True)
def _at(grid, values, x):
    """Linear interpolation of ``values`` on the increasing ``grid`` at ``x`` (clamped)."""
    j, w = locate(grid, x)
    return values[j] + w * (values[j + 1] - values[j])


@njit(cache=True)
def road_force_demand(vp, speed, acceleration, speed_error, integral, gains):
    """Force [N] that holds the recorded speed: mass times the acceleration wanted, plus the
    drag and rolling resistance the car's file declares (what a driver's foot knows)."""
    resist = 0.5 * vp[VP_RHO] * vp[VP_CDA] * speed * abs(speed)
    resist += vp[VP_FR] * vp[VP_M] * vp[VP_G] * min(max(speed / 0.5, 0.0), 1.0)
    return vp[VP_M] * (acceleration + gains[G_SPEED] * speed_error
                       + gains[G_SPEED_INT] * integral) + resist


@njit(cache=True)
def drive_limit(vp, omega):
    """Largest drive torque on the axle [N m] at front spin ``omega`` [rad/s]: the torque limit,
    or the power over the spin where that is smaller (as :func:`vehicle.kernels.actuators`)."""
    if omega * vp[VP_TMAX] > vp[VP_PMAX]:
        return vp[VP_PMAX] / omega
    return vp[VP_TMAX]


@njit(cache=True)
def replay(state, vp, dp, kg, ag, zg, cg, table, sgz, sgy, sgx, starts, road, rec_t,
           rec_steer, rec_v, rec_a, rec_throttle, rec_brake, gains, dt, every, record):
    """Drive on recorded inputs over the recording's time span.

    Parameters
    ----------
    state : float64[N_STATE]
        Initial state (advanced in place).
    vp, dp : arrays
        Packed vehicle (effects included) and driver parameters (the pedal lag is read).
    kg, ag, zg, cg, table, sgz, sgy, sgx : arrays
        Tyre table and relaxation lengths, as :func:`vehicle.kernels.vehicle_forces`.
    starts : float64[n_sections + 1]
        Start of each section along the distance travelled [m], then a value beyond the end.
    road : float64[n_sections, N_ROAD]
        Grade, bank, friction factor of each section.
    rec_t, rec_steer, rec_v, rec_a : arrays
        Recording time [s], road-wheel steer [rad], speed [m/s] and acceleration [m/s2].
    rec_throttle, rec_brake : arrays
        Recorded pedal shares [-] on ``rec_t``, or empty. Given, they drive the car (drive
        torque ``throttle`` times what the engine gives at that wheel speed, brake torque
        ``brake`` times the full-pedal torque), and the speed controller only adds what the
        car needs beyond them; the recorded pedals then differ from the replay's by what the
        model's forces miss.
    gains : float64[N_GAINS]
        Speed gain [1/s] and speed integral gain [1/s2].
    dt : float
        Step [s].
    every : int
        A row of ``record`` (n_rows, N_RECORD) every ``every`` steps.

    Returns
    -------
    (int, int, float)
        Status (OK or NOT_FINITE), rows written and the time reached [s].
    """
    wq = np.zeros((4, N_WQ))
    acc = np.zeros(N_ACC)
    n_sections = road.shape[0]
    section_index = np.zeros(starts.shape[0])
    for i in range(starts.shape[0]):
        section_index[i] = min(i, n_sections - 1)
    t0 = rec_t[0]
    n_steps = int((rec_t[rec_t.shape[0] - 1] - t0) / dt + 0.5)
    lag = dp[DP_LONG_LAG]
    pedals = rec_throttle.shape[0] > 0
    distance = 0.0
    rows = 0
    status = OK
    t = t0
    state[S_DELTA] = _at(rec_t, rec_steer, t0)
    for k in range(n_steps + 1):
        t = t0 + k * dt
        j, _ = locate(starts, distance)
        here = int(section_index[j])
        vp[VP_GRADE] = road[here, R_GRADE]
        vp[VP_BANK] = road[here, R_BANK]
        vp[VP_MU] = road[here, R_MU]
        v_target = _at(rec_t, rec_v, t)
        error = v_target - state[S_U]
        omega_front = 0.5 * (state[S_OM] + state[S_OM + 1])
        if pedals:
            # the recorded pedals, and a correction the speed controller holds in S_FCMD
            force_des = vp[VP_M] * (gains[G_SPEED] * error + gains[G_SPEED_INT] * state[S_IV])
            limit = drive_limit(vp, omega_front)
            t_axle = _at(rec_t, rec_throttle, t) * limit
            t_brake = _at(rec_t, rec_brake, t) * vp[VP_TBMAX]
            correction = state[S_FCMD] * vp[VP_RL]
            if correction >= 0.0:
                t_axle = min(t_axle + correction, limit)
            else:
                t_brake = min(t_brake - correction, vp[VP_TBMAX])
            saturated = t_axle >= limit or t_brake >= vp[VP_TBMAX]
        else:
            force_des = road_force_demand(vp, state[S_U], _at(rec_t, rec_a, t + lag), error,
                                          state[S_IV], gains)
            t_axle, t_brake, saturated = actuators(state[S_FCMD], state[S_U], omega_front, vp)
        vehicle_forces(state, t_axle, t_brake, vp, kg, ag, zg, cg, table, sgz, sgy, sgx, wq,
                       acc)
        if k % every == 0 and rows < record.shape[0]:
            _record(record[rows], t, state, wq, acc, distance, 0.0, 0.0, v_target,
                    _at(rec_t, rec_a, t), section_index, starts, vp)
            rows += 1
        if runaway(state, acc):
            status = NOT_FINITE
            break
        distance += dt * max(state[S_U], 0.0)
        advance(state, wq, acc, vp, dt)
        # the road wheels take the recorded steer, less what the compliance turns back
        state[S_DELTA] = _at(rec_t, rec_steer, t + dt) \
            - vp[VP_STEER_COMP] * (wq[0, W_FY] + wq[1, W_FY])
        state[S_FCMD] += dt / lag * (force_des - state[S_FCMD])
        if not saturated:
            state[S_IV] += dt * error
    return status, rows, t
