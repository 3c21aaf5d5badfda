"""Pure-numpy twin of a brush at the patch, :mod:`parrt.kernels.patch`: the footprint value at
a brush's position (linear interpolation along its row), and its release (elastic energy of
its deflection and kinetic energy of its tip relative to the base, the brush reset).
"""

from __future__ import annotations

import numpy as np

from parrt.kernels.layout import OUT, UX, UY, VX, VY


def nominal_pressure(pressure_grid: np.ndarray, grid_x0: float, grid_dx: float,
                     pressure_scale: float, x, j) -> np.ndarray:
    """Footprint value at abscissae ``x`` in rows ``j``, linearly interpolated along x.

    Parameters
    ----------
    pressure_grid : numpy.ndarray
        ``(n_x, n_y)`` values on the footprint grid (pressure [Pa] or pressure factor).
    grid_x0, grid_dx : float
        First abscissa and spacing [m].
    pressure_scale : float
        Multiplies the interpolated value.
    x : array_like
        Abscissae [m].
    j : array_like of int
        Rows (broadcast against ``x``).

    Returns
    -------
    numpy.ndarray
        The interpolated value; 0 outside the grid's first to last node interval.
    """
    x, j = np.broadcast_arrays(np.asarray(x, dtype=np.float64), np.asarray(j, dtype=np.int64))
    position = (x - grid_x0) / grid_dx
    cell = np.floor(position)
    valid = (cell >= 0) & (cell < pressure_grid.shape[0] - 1)
    cell = np.where(valid, cell, 0).astype(np.int64)
    frac = position - cell
    value = (1.0 - frac) * pressure_grid[cell, j] + frac * pressure_grid[cell + 1, j]
    return np.where(valid, pressure_scale * value, 0.0)


def release_energy(kinematics, stiffness, mass, base_x, base_y) -> np.ndarray:
    """Elastic energy of the deflection plus kinetic energy of the tip relative to its base [J].

    Parameters
    ----------
    kinematics : array_like
        ``(..., 4)`` brush states (UX, UY, VX, VY).
    stiffness, mass : array_like
        Shear stiffness [N/m] and modal mass [kg].
    base_x, base_y : array_like
        Velocity of the brush base over the road [m/s].
    """
    kinematics = np.asarray(kinematics, dtype=np.float64)
    ux, uy = kinematics[..., UX], kinematics[..., UY]
    rx, ry = kinematics[..., VX] - base_x, kinematics[..., VY] - base_y
    return 0.5 * stiffness * (ux ** 2 + uy ** 2) + 0.5 * mass * (rx ** 2 + ry ** 2)


def release_brush(kinematics: np.ndarray, flags: np.ndarray, pass_energy: np.ndarray, i, j,
                  k, mass, base_x, base_y) -> np.ndarray:
    """Take brushes ``(i, j)`` (distinct pairs) out of the patch; return their energies [J].

    Their state, pass energy and flag are reset (OUT) in place.
    """
    i, j = np.broadcast_arrays(np.asarray(i, dtype=np.int64), np.asarray(j, dtype=np.int64))
    energy = release_energy(kinematics[i, j], k, mass, base_x, base_y)
    kinematics[i, j] = 0.0
    pass_energy[i, j] = 0.0
    flags[i, j] = OUT
    return energy
