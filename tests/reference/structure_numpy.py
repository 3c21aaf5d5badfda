"""Pure-numpy twin of the structural step, :mod:`parrt.kernels.structure`.

``newmark_step`` is the trapezoidal (average-acceleration Newmark) rule for
``M a + C v + K q = f``, written with matrix products.
"""

from __future__ import annotations

import numpy as np


def newmark_step(displacement: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray,
                 force: np.ndarray, mass_matrix: np.ndarray, damping_matrix: np.ndarray,
                 effective_inverse: np.ndarray, dt: float) -> None:
    """One trapezoidal step of ``M a + C v + K q = f``; the state arrays are updated in place.

    With ``q+`` the end displacement, the rule ``v+ = 2 (q+ - q)/dt - v`` and
    ``a+ = 4 (q+ - q)/dt**2 - 4 v/dt - a`` turns the equation of motion at the end of the step
    into ``(K + 2C/dt + 4M/dt**2) q+ = f + M (4q/dt**2 + 4v/dt + a) + C (2q/dt + v)``.

    Parameters
    ----------
    displacement, velocity, acceleration : numpy.ndarray
        State at the start of the step; overwritten with the state at its end.
    force : numpy.ndarray
        Generalised force at the end of the step.
    mass_matrix, damping_matrix : numpy.ndarray
        M and C.
    effective_inverse : numpy.ndarray
        Inverse of ``K + 2 C/dt + 4 M/dt**2``.
    dt : float
        Step [s].
    """
    q, v, a = displacement.copy(), velocity.copy(), acceleration.copy()
    rhs = force + mass_matrix @ (4.0 / dt ** 2 * q + 4.0 / dt * v + a) \
        + damping_matrix @ (2.0 / dt * q + v)
    q_new = effective_inverse @ rhs
    step = q_new - q
    displacement[:] = q_new
    velocity[:] = 2.0 / dt * step - v
    acceleration[:] = 4.0 / dt ** 2 * step - 4.0 / dt * v - a
