"""numba kernels of the neighbour coupling's predictor: the deflections of a brush's
neighbours that a (sub-)step of the brush layer sees.

Twin: ``tests/reference/neighbours_numpy.py``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from parrt.kernels.layout import (
    OUT,
    UX,
    UY,
    VX,
    VY,
)


@njit(cache=True, error_model="numpy")
def neighbour_prediction(old, kinematics, flags, theta_index, x_mid, y_position, slip_x,
                         slip_y, yaw_rate, ahead_band, ahead_out, member_x, trail_edge,
                         member_travel, band_width, near_band):
    """The neighbours' deflections a sub-step of the trailing band sees
    (:func:`~parrt.kernels.loop.advance_tyre`).

    Each window brush's deflection is carried ahead at its velocity relative to its base by
    ``ahead_band`` [s] if it is in the band (its state is that of the band's sub-step) and by
    ``ahead_out`` [s] if not (its state is still that of the step's start); brushes out of
    the patch count as undeformed. ``x_mid`` are the window's positions at the sub-step's
    middle [m]; ``member_x``, ``member_travel``, ``band_width`` decide membership as in
    :func:`~parrt.kernels.brush.layer_step`. With ``near_band`` only the columns of the window
    within one brush of the band are predicted (all the band's sub-steps need).

    Parameters
    ----------
    old : float64[n_w, n_y, 2]
        Out: the predicted deflections of the window's brushes [m].
    kinematics : float64[n_theta, n_y, N_KINEMATICS]
        Brush states.
    flags : int8[n_theta, n_y]
        Contact flags.
    theta_index : int64[n_w]
        Circumferential indices of the window's brushes.
    x_mid : float64[n_w]
        Their positions at the sub-step's middle [m].
    y_position : float64[n_y]
        Lateral positions of the rows [m].
    slip_x, slip_y : float
        Velocity of the belt material at the contact centre over the road [m/s].
    yaw_rate : float
        Yaw rate of the belt in the patch [rad/s].
    ahead_band, ahead_out : float
        How far ahead the brushes in and out of the band are carried [s].
    member_x : float64[n_w]
        Positions of the window at the end of the whole step [m].
    trail_edge : float64[n_y]
        Trailing edge of each row's contact [m].
    member_travel, band_width : float
        How far behind [m] and before [m] its row's trailing edge a
        brush is in the band.
    near_band : bool
        Predict only the columns within one brush of the band.
    """
    n_w = theta_index.shape[0]
    n_y = kinematics.shape[1]
    low = np.inf
    high = -np.inf
    if near_band:
        spacing = abs(member_x[1] - member_x[0]) if n_w > 1 else 0.0
        for j in range(n_y):
            low = min(low, trail_edge[j] - member_travel - spacing)
            high = max(high, trail_edge[j] + band_width + spacing)
    for w in range(n_w):
        if near_band and not low < member_x[w] < high:
            continue
        i = theta_index[w]
        for j in range(n_y):
            if flags[i, j] == OUT:
                old[w, j, 0] = 0.0
                old[w, j, 1] = 0.0
                continue
            in_band = trail_edge[j] - member_travel < member_x[w] < trail_edge[j] + band_width
            ahead = ahead_band if in_band else ahead_out
            old[w, j, 0] = kinematics[i, j, UX] + ahead * (
                kinematics[i, j, VX] - (slip_x - yaw_rate * y_position[j]))
            old[w, j, 1] = kinematics[i, j, UY] + ahead * (
                kinematics[i, j, VY] - (slip_y + yaw_rate * x_mid[w]))


@njit(cache=True, error_model="numpy")
def mid_step_neighbours(old, kinematics, flags, theta_index, x_position, y_position, slip_x,
                        slip_y, yaw_rate, rolling_speed, dt, trail_edge, x_mid):
    """The neighbours' deflections of a whole step (:func:`~parrt.kernels.brush.layer_step`): each
    brush's state at the step's start carried to mid-step, ``u + dt/2 (v - v_base)`` (exact for a
    brush that stays stuck: Jacobi with this predictor lags by the step squared, not by the step).
    ``x_mid`` is work space of the window's length.

    Parameters
    ----------
    old : float64[n_w, n_y, 2]
        Out: the predicted deflections of the window's brushes [m].
    kinematics : float64[n_theta, n_y, N_KINEMATICS]
        Brush states.
    flags : int8[n_theta, n_y]
        Contact flags.
    theta_index : int64[n_w]
        Circumferential indices of the window's brushes.
    x_position : float64[n_w]
        Their positions at the end of the step [m].
    y_position : float64[n_y]
        Lateral positions of the rows [m].
    slip_x, slip_y : float
        Velocity of the belt material at the contact centre over the road [m/s].
    yaw_rate : float
        Yaw rate of the belt in the patch [rad/s].
    rolling_speed : float
        Speed of the belt through the patch [m/s].
    dt : float
        Step [s].
    trail_edge : float64[n_y]
        Trailing edge of each row's contact [m].
    x_mid : float64[n_w]
        Work space.
    """
    for w in range(theta_index.shape[0]):
        x_mid[w] = x_position[w] + 0.5 * rolling_speed * dt
    neighbour_prediction(old, kinematics, flags, theta_index, x_mid, y_position, slip_x, slip_y,
                         yaw_rate, 0.5 * dt, 0.5 * dt, x_position, trail_edge, 0.0, 0.0, False)
