"""Closed-form brush model with a parabolic pressure distribution (Pacejka, *Tyre and Vehicle
Dynamics*, brush model chapter): the analytic limit the brush grid must converge to.

Constant friction ``mu``, rigid carcass, independent brushes of stiffness ``c_p`` per unit
length, contact half-length ``a``. With ``theta = 2 c_p a**2 / (3 mu Fz)`` and ``sigma`` the
practical slip, the force is ``mu Fz (3 theta|sigma| - 3 (theta sigma)**2 + |theta sigma|**3)``
below full sliding (``|sigma| < 1/theta``) and ``mu Fz`` beyond; the aligning moment is
``mu Fz a theta sigma (1 - 3|theta sigma| + 3 (theta sigma)**2 - |theta sigma|**3)``, zero in
full sliding. Signs follow ISO 8855: positive slip angle gives negative Fy and positive Mz;
positive (driving) slip gives positive Fx.
"""

from __future__ import annotations

import numpy as np


def slip_stiffness(c_p: float, half_length: float) -> float:
    """Cornering (or longitudinal slip) stiffness ``2 c_p a**2`` [N/rad or N].

    Parameters
    ----------
    c_p
        Tread stiffness per unit length of the patch [N/m2].
    half_length
        Contact half-length a [m].
    """
    return 2.0 * c_p * half_length ** 2


def _normalised(theta_sigma: np.ndarray) -> np.ndarray:
    t = np.minimum(np.abs(theta_sigma), 1.0)
    return 3.0 * t - 3.0 * t ** 2 + t ** 3


def lateral_force(slip_angle: np.ndarray, fz: float, mu: float, c_p: float,
                  half_length: float) -> np.ndarray:
    """Lateral force in pure side slip [N] (ISO: negative for positive slip angle).

    Parameters
    ----------
    slip_angle
        Slip angle [rad].
    fz
        Vertical load [N].
    mu
        Friction coefficient [-].
    c_p
        Tread stiffness per unit length [N/m2].
    half_length
        Contact half-length [m].
    """
    sigma = np.tan(np.asarray(slip_angle, dtype=float))
    theta = slip_stiffness(c_p, half_length) / (3.0 * mu * fz)
    return -np.sign(sigma) * mu * fz * _normalised(theta * sigma)


def aligning_moment(slip_angle: np.ndarray, fz: float, mu: float, c_p: float,
                    half_length: float) -> np.ndarray:
    """Aligning moment in pure side slip [N m] (ISO: positive for positive slip angle).

    Parameters
    ----------
    slip_angle
        Slip angle [rad].
    fz
        Vertical load [N].
    mu
        Friction coefficient [-].
    c_p
        Tread stiffness per unit length [N/m2].
    half_length
        Contact half-length [m].
    """
    sigma = np.tan(np.asarray(slip_angle, dtype=float))
    theta = slip_stiffness(c_p, half_length) / (3.0 * mu * fz)
    t = np.abs(theta * sigma)
    shape = np.where(t < 1.0, t * (1.0 - 3.0 * t + 3.0 * t ** 2 - t ** 3), 0.0)
    return np.sign(sigma) * mu * fz * half_length * shape


def longitudinal_force(slip_ratio: np.ndarray, fz: float, mu: float, c_p: float,
                       half_length: float) -> np.ndarray:
    """Longitudinal force in pure longitudinal slip [N] (positive when driving).

    The practical slip of the brush model is ``kappa / (1 + kappa)``: the slip velocity over the
    speed at which the brushes travel through the patch.

    Parameters
    ----------
    slip_ratio
        Slip ratio [-], > -1.
    fz
        Vertical load [N].
    mu
        Friction coefficient [-].
    c_p
        Tread stiffness per unit length [N/m2].
    half_length
        Contact half-length [m].
    """
    kappa = np.asarray(slip_ratio, dtype=float)
    sigma = kappa / (1.0 + kappa)
    theta = slip_stiffness(c_p, half_length) / (3.0 * mu * fz)
    return np.sign(sigma) * mu * fz * _normalised(theta * sigma)
