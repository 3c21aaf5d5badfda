"""numba kernels of a brush at the patch: the footprint pressure and friction factor where it
is, its release when it leaves, and its velocity at the end of a step.

The pieces of :mod:`parrt.kernels.brush` that act on one brush. Twin:
``tests/reference/patch_numpy.py``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from parrt.kernels.layout import N_KINEMATICS, OUT, UX, UY, VX, VY


@njit(cache=True, error_model="numpy")
def release_brush(kinematics, flags, pass_energy, i, j, k, mass, base_x, base_y):
    """Take a brush out of the patch; return its elastic and vibration energy [J].

    The released tip rings down on its own damper after exit, so this energy is dissipated.

    Parameters
    ----------
    kinematics : float64[n_theta, n_y, N_KINEMATICS]
        Brush states; the brush's is zeroed.
    flags : int8[n_theta, n_y]
        Contact flags; the brush's is set OUT.
    pass_energy : float64[n_theta, n_y]
        Frictional energy of the current pass [J]; the brush's is zeroed.
    i, j : int
        Circumferential index and row of the brush.
    k : float
        Its shear stiffness [N/m].
    mass : float
        Its tip's modal mass [kg].
    base_x, base_y : float
        Velocity of its base over the road [m/s].
    """
    ux = kinematics[i, j, UX]
    uy = kinematics[i, j, UY]
    rx = kinematics[i, j, VX] - base_x
    ry = kinematics[i, j, VY] - base_y
    energy = 0.5 * k * (ux * ux + uy * uy) + 0.5 * mass * (rx * rx + ry * ry)
    for q in range(N_KINEMATICS):
        kinematics[i, j, q] = 0.0
    pass_energy[i, j] = 0.0
    flags[i, j] = OUT
    return energy


@njit(cache=True, error_model="numpy")
def end_velocity(sticks, step_vx, step_vy, start_vx, start_vy, base_x, base_y, mass):
    """Tip velocity at the end of a step [m/s] and the kinetic energy the update loses [J].

    A sticking tip ends at rest (its inertia by backward Euler: it loses ``m|v0|^2/2``). A
    sliding one moves at the mean of its start and end velocities through the step (the
    trapezoidal rule, which keeps the kinetic energy relative to the base exactly); should
    that end velocity point against the step's, the tip has stopped within the step, and
    it ends at rest.

    Parameters
    ----------
    sticks : bool
        Whether the tip stuck through the step.
    step_vx, step_vy : float
        Tip velocity through the step [m/s].
    start_vx, start_vy : float
        Tip velocity at the step's start [m/s].
    base_x, base_y : float
        Velocity of the brush base over the road [m/s].
    mass : float
        Modal mass of the tip [kg].
    """
    if sticks:
        return 0.0, 0.0, 0.5 * mass * (start_vx * start_vx + start_vy * start_vy)
    end_vx = 2.0 * step_vx - start_vx
    end_vy = 2.0 * step_vy - start_vy
    if end_vx * step_vx + end_vy * step_vy > 0.0:
        return end_vx, end_vy, 0.0
    lost = 0.5 * mass * ((end_vx - base_x) ** 2 + (end_vy - base_y) ** 2
                         - base_x * base_x - base_y * base_y)
    return 0.0, 0.0, lost


@njit(cache=True, error_model="numpy")
def row_values(pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, x, j):
    """Footprint pressure [Pa] and friction factor [-] at abscissa x in row j, linearly
    interpolated; zero outside the footprint grid. (The brush loop interpolates inline: a
    call with arrays costs it reference counts; entering brushes, a few per step, use this.)

    Parameters
    ----------
    pressure_grid, factor_grid : float64[n_x, n_y]
        Footprint pressure [Pa] and friction pressure factor [-].
    grid_x0, grid_dx : float
        First abscissa and spacing of the footprint grid [m].
    pressure_scale : float
        Multiplies the pressure [-].
    x : float
        Abscissa [m].
    j : int
        Row.
    """
    position = (x - grid_x0) / grid_dx
    k_low = int(np.floor(position))
    if k_low < 0 or k_low >= pressure_grid.shape[0] - 1:
        return 0.0, 0.0
    frac = position - k_low
    return (pressure_scale * ((1.0 - frac) * pressure_grid[k_low, j]
                              + frac * pressure_grid[k_low + 1, j]),
            (1.0 - frac) * factor_grid[k_low, j] + frac * factor_grid[k_low + 1, j])


@njit(cache=True, error_model="numpy")
def nominal_pressure(pressure_grid, grid_x0, grid_dx, pressure_scale, x, j):
    """Footprint pressure at abscissa x in row j, linearly interpolated [Pa].

    Parameters
    ----------
    pressure_grid : float64[n_x, n_y]
        Footprint pressure [Pa].
    grid_x0, grid_dx : float
        First abscissa and spacing of the footprint grid [m].
    pressure_scale : float
        Multiplies the pressure [-].
    x : float
        Abscissa [m].
    j : int
        Row.
    """
    position = (x - grid_x0) / grid_dx
    k_low = int(np.floor(position))
    if k_low < 0 or k_low >= pressure_grid.shape[0] - 1:
        return 0.0
    frac = position - k_low
    return pressure_scale * ((1.0 - frac) * pressure_grid[k_low, j]
                             + frac * pressure_grid[k_low + 1, j])
