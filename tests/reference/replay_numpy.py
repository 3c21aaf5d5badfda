"""Pure-numpy twin of :func:`diagnose.kernels.replay` (steps of the replay on recorded inputs),
on the numpy twins of the vehicle's forces and step."""

from __future__ import annotations

import numpy as np

from tests.reference import vehicle_numpy as twin
from vehicle import kernels as vk


def drive_limit(vp, omega):
    """Largest axle drive torque at front spin ``omega``."""
    return vp[vk.VP_PMAX] / omega if omega * vp[vk.VP_TMAX] > vp[vk.VP_PMAX] \
        else vp[vk.VP_TMAX]


def replay_steps(state, vp, dp, table, starts, road, rec_t, rec_steer, rec_v, rec_a,
                 rec_throttle, rec_brake, gains, dt, n_steps):
    """The first ``n_steps`` steps of the replay; returns the state after them."""
    s = state.copy()
    vp = vp.copy()
    lag = dp[vk.DP_LONG_LAG]
    distance = 0.0
    s[vk.S_DELTA] = np.interp(rec_t[0], rec_t, rec_steer)
    wq = np.zeros((4, vk.N_WQ))
    for k in range(n_steps):
        t = rec_t[0] + k * dt
        here = min(int(np.searchsorted(starts, distance, side="right") - 1), road.shape[0] - 1)
        vp[vk.VP_GRADE], vp[vk.VP_BANK], vp[vk.VP_MU] = road[here]
        error = np.interp(t, rec_t, rec_v) - s[vk.S_U]
        omega = 0.5 * (s[vk.S_OM] + s[vk.S_OM + 1])
        if rec_throttle.size:
            force = vp[vk.VP_M] * (gains[0] * error + gains[1] * s[vk.S_IV])
            limit = drive_limit(vp, omega)
            t_axle = np.interp(t, rec_t, rec_throttle) * limit
            t_brake = np.interp(t, rec_t, rec_brake) * vp[vk.VP_TBMAX]
            correction = s[vk.S_FCMD] * vp[vk.VP_RL]
            if correction >= 0.0:
                t_axle = min(t_axle + correction, limit)
            else:
                t_brake = min(t_brake - correction, vp[vk.VP_TBMAX])
            saturated = t_axle >= limit or t_brake >= vp[vk.VP_TBMAX]
        else:
            u = s[vk.S_U]
            resist = 0.5 * vp[vk.VP_RHO] * vp[vk.VP_CDA] * u * abs(u) \
                + vp[vk.VP_FR] * vp[vk.VP_M] * vp[vk.VP_G] * min(max(u / 0.5, 0.0), 1.0)
            force = vp[vk.VP_M] * (np.interp(t + lag, rec_t, rec_a) + gains[0] * error
                                   + gains[1] * s[vk.S_IV]) + resist
            t_axle, t_brake, saturated = vk.actuators(s[vk.S_FCMD], s[vk.S_U], omega, vp)
        wq, acc = twin.vehicle_forces(s, t_axle, t_brake, vp, table)
        distance += dt * max(s[vk.S_U], 0.0)
        s = twin.advance(s, wq, acc, vp, dt)
        s[vk.S_DELTA] = np.interp(t + dt, rec_t, rec_steer) \
            - vp[vk.VP_STEER_COMP] * (wq[0, vk.W_FY] + wq[1, vk.W_FY])
        s[vk.S_FCMD] += dt / lag * (force - s[vk.S_FCMD])
        if not saturated:
            s[vk.S_IV] += dt * error
    return s
