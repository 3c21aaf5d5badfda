"""Pure-numpy twin of the neighbour coupling's predictor, :mod:`parrt.kernels.neighbours`.

A brush's neighbours are seen at their deflection predicted ahead at their velocity relative
to their base, ``u + ahead (v - v_base)``, zero for one out of contact; the brushes of the
trailing band and the rest of the patch are carried ahead by different times.
"""

from __future__ import annotations

import numpy as np

from parrt.kernels.layout import OUT


def in_band(member_x, trail, member_travel: float, band_width: float) -> np.ndarray:
    """Window x rows: whether each brush is in the trailing band (as `kernels.layer_step`)."""
    x = np.asarray(member_x, dtype=np.float64)[:, None]
    return (trail - member_travel < x) & (x < trail + band_width)


def neighbour_prediction(kinematics, flags, theta_index, x_mid, y_position, slip_x, slip_y,
                         yaw_rate, ahead_band, ahead_out, member_x, trail_edge, member_travel,
                         band_width) -> np.ndarray:
    """Twin of :func:`parrt.kernels.neighbour_prediction`, returned (window x rows x 2)."""
    kin = kinematics[theta_index].astype(np.float64)
    flag = flags[theta_index]
    n_w, n_y = kin.shape[:2]
    trail = np.broadcast_to(np.asarray(trail_edge, dtype=np.float64)[None, :], (n_w, n_y))
    ahead = np.where(in_band(member_x, trail, member_travel, band_width), ahead_band,
                     ahead_out)[..., None]
    base = np.stack([np.broadcast_to(slip_x - yaw_rate * np.asarray(y_position)[None, :],
                                     (n_w, n_y)),
                     np.broadcast_to(slip_y + yaw_rate * np.asarray(x_mid)[:, None],
                                     (n_w, n_y))], axis=-1)
    return np.where((flag != OUT)[..., None], kin[..., :2] + ahead * (kin[..., 2:] - base), 0.0)
