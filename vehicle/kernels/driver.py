"""numba kernels of the driver: the path (projection, points, target speed), the preview
steering and speed control, and the actuators.

Conventions: ISO 8855 (x forward, y left, z up); SI units. Twin:
``tests/reference/vehicle_numpy.py`` (``project``, ``driver``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from vehicle.kernels.layout import (
    DP_FF_TIME,
    DP_HANDLING,
    DP_MAX_STEER,
    DP_PATH_INT_GAIN,
    DP_PREVIEW_MIN,
    DP_PREVIEW_TIME,
    DP_SPEED_GAIN,
    DP_SPEED_INT_GAIN,
    DP_SPEED_PREVIEW,
    DP_YAW_DAMPING,
    S_IV,
    S_IY,
    S_PSI,
    S_R,
    S_U,
    S_V,
    S_X,
    S_Y,
    VP_A,
    VP_B,
    VP_CDA,
    VP_FR,
    VP_G,
    VP_M,
    VP_PMAX,
    VP_RHO,
    VP_RL,
    VP_TBMAX,
    VP_TMAX,
)
from vehicle.kernels.table_tyre import locate


@njit(cache=True)
def _segment_t(path_x, path_y, x, y, j):
    """Position of the projection of (x, y) along segment ``j`` (0 start, 1 end)."""
    dx = path_x[j + 1] - path_x[j]
    dy = path_y[j + 1] - path_y[j]
    return ((x - path_x[j]) * dx + (y - path_y[j]) * dy) / (dx * dx + dy * dy)


@njit(cache=True)
def project(path_s, path_x, path_y, path_heading, x, y, j):
    """Project (x, y) on the sampled path near segment ``j``.

    Parameters
    ----------
    path_s, path_x, path_y, path_heading : float64[n_path]
        The sampled path: arc length [m], position [m] and heading [rad] of its points.
    x, y : float
        A point [m].
    j : int
        Path segment to start the search from.

    Returns
    -------
    (int, float, float, float)
        Segment index, arc length [m], lateral offset (+ left of the path) [m], heading [rad].
    """
    n = path_s.shape[0]
    while True:
        t = _segment_t(path_x, path_y, x, y, j)
        if t > 1.0 and j < n - 2 and _segment_t(path_x, path_y, x, y, j + 1) >= 0.0:
            j += 1
        elif t < 0.0 and j > 0 and _segment_t(path_x, path_y, x, y, j - 1) <= 1.0:
            j -= 1
        else:
            break  # on segment j, or in the wedge outside a vertex (t clamped below)
    dx = path_x[j + 1] - path_x[j]
    dy = path_y[j + 1] - path_y[j]
    seg2 = dx * dx + dy * dy
    seg = np.sqrt(seg2)
    s = path_s[j] + t * (path_s[j + 1] - path_s[j])
    offset = (dx * (y - path_y[j]) - dy * (x - path_x[j])) / seg
    heading = path_heading[j] + min(max(t, 0.0), 1.0) * (path_heading[j + 1] - path_heading[j])
    return j, s, offset, heading


@njit(cache=True)
def path_point(path_s, path_x, path_y, path_heading, s, j):
    """Point (x, y) [m] at arc length ``s`` (straight extrapolation past the ends).

    Parameters
    ----------
    path_s, path_x, path_y, path_heading : float64[n_path]
        The sampled path: arc length [m], position [m] and heading [rad] of its points.
    s : float
        Arc length along the path [m].
    j : int
        Path segment to start the search from.
    """
    n = path_s.shape[0]
    while j < n - 2 and path_s[j + 1] < s:
        j += 1
    while j > 0 and path_s[j] > s:
        j -= 1
    if s >= path_s[n - 1]:
        d = s - path_s[n - 1]
        return (path_x[n - 1] + d * np.cos(path_heading[n - 1]),
                path_y[n - 1] + d * np.sin(path_heading[n - 1]))
    if s <= path_s[0]:
        d = s - path_s[0]
        return path_x[0] + d * np.cos(path_heading[0]), path_y[0] + d * np.sin(path_heading[0])
    t = (s - path_s[j]) / (path_s[j + 1] - path_s[j])
    return path_x[j] + t * (path_x[j + 1] - path_x[j]), path_y[j] + t * (path_y[j + 1] - path_y[j])


@njit(cache=True)
def speed_target(path_s, target_v2, target_accel, s):
    """Target speed [m/s] (``v**2`` interpolated) and acceleration [m/s^2] at ``s``; 0 past end.

    Parameters
    ----------
    path_s : float64[n_path]
        Arc length of the path's points [m].
    target_v2 : float64[n_path]
        Square of the target speed at each point [m2/s2].
    target_accel : float64[n_path]
        Target acceleration at each point [m/s2].
    s : float
        Arc length along the path [m].
    """
    n = path_s.shape[0]
    if s >= path_s[n - 1]:
        return 0.0, 0.0
    j, w = locate(path_s, s)
    v2 = target_v2[j] + w * (target_v2[j + 1] - target_v2[j])
    return np.sqrt(max(v2, 0.0)), target_accel[j]


@njit(cache=True)
def driver(state, path_s, path_x, path_y, path_heading, path_curvature, target_v2, target_accel,
           understeer_ay, understeer_steer, driver_params, car, j):
    """Preview steering and speed control.

    Steering: a pure-pursuit arc from the centre of gravity, tangent to its velocity, through
    the path point ``preview_min + preview_time * u`` ahead; road-wheel angle
    ``l kappa_arc + h U(u**2 kappa_arc)``, with ``U(ay)`` the car's steady understeer steer
    (``understeer_ay``, ``understeer_steer``, tabulated for ay >= 0, odd) and ``h`` the share
    of it the driver anticipates, less ``k_iy`` times the time integral of the path offset,
    plus ``k_r`` times the yaw-rate shortfall ``u kappa_arc - r`` (damps the yaw overshoot at a
    curve entry).
    Speed: the target speed and acceleration ``speed_preview * u`` ahead; force demand
    ``m (a_target + k_p e_v + k_i int e_v) + drag + rolling resistance``.

    Parameters
    ----------
    state : float64[N_STATE]
        The car's state (``S_*`` slots; SI units, angles [rad]).
    path_s, path_x, path_y, path_heading : float64[n_path]
        The sampled path: arc length [m], position [m] and heading [rad] of its points.
    path_curvature : float64[n_path]
        Its curvature [1/m].
    target_v2 : float64[n_path]
        Square of the target speed at each point [m2/s2].
    target_accel : float64[n_path]
        Target acceleration at each point [m/s2].
    understeer_ay, understeer_steer : float64[n]
        The car's steady understeer steer [rad] tabulated over lateral acceleration >= 0 [m/s2] (odd
        in it).
    driver_params : float64[N_DP]
        Packed driver parameters (``DP_*`` slots, :meth:`vehicle.driver.DriverParameters.pack`).
    car : float64[N_VP]
        Packed vehicle parameters (``VP_*`` slots, :func:`vehicle.parameters.pack`).
    j : int
        Path segment to start the search from.

    Returns
    -------
    tuple
        Steer demand [rad], force demand [N], segment index, arc length s [m], lateral offset [m],
        heading error [rad], target speed [m/s], target acceleration [m/s^2].
    """
    u = state[S_U]
    j, s, offset, heading = project(path_s, path_x, path_y, path_heading, state[S_X], state[S_Y], j)
    course = state[S_PSI] + np.arctan2(state[S_V], max(u, 1.0))
    lp = driver_params[DP_PREVIEW_MIN] + driver_params[DP_PREVIEW_TIME] * max(u, 0.0)
    xp, yp = path_point(path_s, path_x, path_y, path_heading, s + lp, j)
    c = np.cos(course)
    sn = np.sin(course)
    dx = c * (xp - state[S_X]) + sn * (yp - state[S_Y])
    dy = -sn * (xp - state[S_X]) + c * (yp - state[S_Y])
    kappa_arc = 2.0 * dy / (dx * dx + dy * dy)
    if driver_params[DP_FF_TIME] > 0.0:
        # the same arc from the path point at s along the path heading: what the path itself
        # curves; the car's arc minus it is the correction of the car's error
        x0, y0 = path_point(path_s, path_x, path_y, path_heading, s, j)
        c0 = np.cos(heading)
        s0 = np.sin(heading)
        dx0 = c0 * (xp - x0) + s0 * (yp - y0)
        dy0 = -s0 * (xp - x0) + c0 * (yp - y0)
        jj, w = locate(path_s, s + driver_params[DP_FF_TIME] * max(u, 0.0))
        kappa_ff = path_curvature[jj] + w * (path_curvature[jj + 1] - path_curvature[jj])
        kappa_arc = kappa_ff + kappa_arc - 2.0 * dy0 / (dx0 * dx0 + dy0 * dy0)
    wheelbase = car[VP_A] + car[VP_B]
    a_cmd = u * u * kappa_arc
    under = np.interp(abs(a_cmd), understeer_ay, understeer_steer)
    steer = wheelbase * kappa_arc \
        + driver_params[DP_HANDLING] * (under if a_cmd >= 0.0 else -under) \
        - driver_params[DP_PATH_INT_GAIN] * state[S_IY] \
        + driver_params[DP_YAW_DAMPING] * (max(u, 0.0) * kappa_arc - state[S_R])
    steer = min(max(steer, -driver_params[DP_MAX_STEER]), driver_params[DP_MAX_STEER])
    vt, at = speed_target(path_s, target_v2, target_accel,
                          s + driver_params[DP_SPEED_PREVIEW] * max(u, 0.0))
    ev = vt - u
    resist = 0.5 * car[VP_RHO] * car[VP_CDA] * u * abs(u)
    resist += car[VP_FR] * car[VP_M] * car[VP_G] * min(max(u / 0.5, 0.0), 1.0)
    force = car[VP_M] * (at + driver_params[DP_SPEED_GAIN] * ev
                         + driver_params[DP_SPEED_INT_GAIN] * state[S_IV]) + resist
    heading_error = state[S_PSI] - heading
    return steer, force, j, s, offset, heading_error, vt, at


@njit(cache=True)
def actuators(f_cmd, u, om_front, car):
    """Front-axle drive torque and total brake torque [N m] from a force command [N].

    Drive torque is limited by the axle torque limit and the power at the wheels
    (``P / omega`` only where it is the smaller, so nothing divides by a vanishing speed).
    Returns (drive torque, brake torque, saturated flag).

    Parameters
    ----------
    f_cmd : float
        Longitudinal force command [N].
    u : float
        Forward speed [m/s].
    om_front : float
        Mean spin of the front wheels [rad/s].
    car : float64[N_VP]
        Packed vehicle parameters (``VP_*`` slots, :func:`vehicle.parameters.pack`).
    """
    if f_cmd >= 0.0:
        torque = f_cmd * car[VP_RL]
        limit = car[VP_TMAX]
        if om_front * car[VP_TMAX] > car[VP_PMAX]:
            limit = car[VP_PMAX] / om_front
        if torque > limit:
            return limit, 0.0, True
        return torque, 0.0, False
    torque = -f_cmd * car[VP_RL]
    if torque > car[VP_TBMAX]:
        return 0.0, car[VP_TBMAX], True
    return 0.0, torque, False
