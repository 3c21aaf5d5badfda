"""numba kernel of the structural step: the ring and plate's Newmark step.

Twin: ``tests/reference/structure_numpy.py``.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy")
def newmark_step(displacement, velocity, acceleration, force, mass_matrix, damping_matrix,
                 effective_inverse, dt):
    """One trapezoidal (Newmark average-acceleration) step of M a + C v + K q = f.

    Unconditionally stable and energy-conserving for the undamped linear system.

    Parameters
    ----------
    displacement, velocity, acceleration : float64[n]
        State at the start of the step; overwritten with the state at its end.
    force : float64[n]
        Generalised force at the end of the step.
    mass_matrix, damping_matrix : float64[n, n]
        M and C (C may hold skew gyroscopic terms).
    effective_inverse : float64[n, n]
        Inverse of ``K + 2 C / dt + 4 M / dt**2``.
    dt : float
        Step [s].
    """
    n = displacement.shape[0]
    c1 = 4.0 / (dt * dt)
    c2 = 4.0 / dt
    c3 = 2.0 / dt
    rhs = force.copy()
    for r in range(n):
        acc = 0.0
        for c in range(n):
            acc += mass_matrix[r, c] * (c1 * displacement[c] + c2 * velocity[c]
                                        + acceleration[c])
            acc += damping_matrix[r, c] * (c3 * displacement[c] + velocity[c])
        rhs[r] += acc
    new = np.zeros(n)
    for r in range(n):
        acc = 0.0
        for c in range(n):
            acc += effective_inverse[r, c] * rhs[c]
        new[r] = acc
    for r in range(n):
        delta = new[r] - displacement[r]
        new_velocity = c3 * delta - velocity[r]
        acceleration[r] = c1 * delta - c2 * velocity[r] - acceleration[r]
        velocity[r] = new_velocity
        displacement[r] = new[r]
