"""numba kernels of the vehicle's table tyre: the force table's interpolation (bicubic Hermite
in slip ratio and slip angle, linear in load and camber) and the tyre's deflection states (the
stretched string of the transient slip).

Conventions: ISO 8855 (x forward, y left, z up); SI units. Twin:
``tests/reference/vehicle_numpy.py`` (``locate``, ``lookup``, ``transient_slip``).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def locate(grid, x):
    """Cell index ``i`` and weight ``w`` in [0, 1] of ``x`` on an increasing grid, clamped.

    Parameters
    ----------
    grid : float64[n]
        Increasing grid.
    x : float
        Abscissa on the grid; or a position along x [m].
    """
    n = grid.shape[0]
    if x <= grid[0]:
        return 0, 0.0
    if x >= grid[n - 1]:
        return n - 2, 1.0
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if grid[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo, (x - grid[lo]) / (grid[lo + 1] - grid[lo])


@njit(cache=True)
def _hermite_basis(t, h):
    """Cubic Hermite weights on a cell of width ``h`` at ``t`` in [0, 1]: of the two end values
    and of the two end slopes (per unit of the abscissa)."""
    t2 = t * t
    t3 = t2 * t
    return (2.0 * t3 - 3.0 * t2 + 1.0, 3.0 * t2 - 2.0 * t3, h * (t3 - 2.0 * t2 + t),
            h * (t3 - t2))


@njit(cache=True)
def lookup(slip_ratios, slip_angles, loads, cambers, table, kappa, alpha, fz, gamma):
    """Table interpolation of (Fx, Fy, Mz): bicubic Hermite in slip ratio and slip angle, linear
    in load and camber; see :mod:`vehicle.tyre` for the slopes and the edges.

    ``table[k, a, z, c, q, f]`` holds force ``f`` (Fx, Fy, Mz) for ``q`` = 0 and its
    derivatives in slip ratio, slip angle and both for ``q`` = 1, 2, 3.

    Parameters
    ----------
    slip_ratios, slip_angles, loads, cambers : float64[:]
        Grids of the force table: slip ratio [-], slip angle [rad], load [N], inclination [rad]
        (:meth:`vehicle.tyre.TableTyre.kernel_arrays`).
    table : float64[...]
        Force table: ``table[k, a, z, c, q, f]`` is force ``f`` (Fx, Fy [N], Mz [N m]) for ``q`` = 0
        and its derivatives in slip ratio, slip angle and both for ``q`` = 1, 2, 3; per wheel (a
        leading axis of 4) where the car's kernels take it.
    kappa : float
        Slip ratio [-].
    alpha : float
        Slip angle [rad].
    fz : float
        Vertical load [N].
    gamma : float
        Inclination to the road (ISO) [rad].
    """
    if not fz > 0.0:
        return 0.0, 0.0, 0.0
    fz_c = min(max(fz, loads[0]), loads[loads.shape[0] - 1])
    scale = fz / fz_c
    i0, w0 = locate(slip_ratios, kappa)
    i1, w1 = locate(slip_angles, alpha)
    i2, w2 = locate(loads, fz_c)
    i3, w3 = locate(cambers, gamma)
    k_low, k_high, k_low_slope, k_high_slope = _hermite_basis(
        w0, slip_ratios[i0 + 1] - slip_ratios[i0])
    a_low, a_high, a_low_slope, a_high_slope = _hermite_basis(
        w1, slip_angles[i1 + 1] - slip_angles[i1])
    fx = 0.0
    fy = 0.0
    mz = 0.0
    for a in range(2):
        value_k = k_high if a else k_low
        slope_k = k_high_slope if a else k_low_slope
        for b in range(2):
            value_a = a_high if b else a_low
            slope_a = a_high_slope if b else a_low_slope
            weights = (value_k * value_a, slope_k * value_a, value_k * slope_a,
                       slope_k * slope_a)
            for c in range(2):
                wc = w2 if c else 1.0 - w2
                for d in range(2):
                    wd = wc * (w3 if d else 1.0 - w3)
                    for q in range(4):
                        w = wd * weights[q]
                        fx += w * table[i0 + a, i1 + b, i2 + c, i3 + d, q, 0]
                        fy += w * table[i0 + a, i1 + b, i2 + c, i3 + d, q, 1]
                        mz += w * table[i0 + a, i1 + b, i2 + c, i3 + d, q, 2]
    return fx * scale, fy * scale, mz * scale


@njit(cache=True)
def table_lookup(slip_ratios, slip_angles, loads, cambers, table, kappa, alpha, fz, gamma):
    """(Fx [N], Fy [N], Mz [N m]) at one operating point, as an array.

    Parameters
    ----------
    slip_ratios, slip_angles, loads, cambers : float64[:]
        Grids of the force table: slip ratio [-], slip angle [rad], load [N], inclination [rad]
        (:meth:`vehicle.tyre.TableTyre.kernel_arrays`).
    table : float64[...]
        Force table: ``table[k, a, z, c, q, f]`` is force ``f`` (Fx, Fy [N], Mz [N m]) for ``q`` = 0
        and its derivatives in slip ratio, slip angle and both for ``q`` = 1, 2, 3; per wheel (a
        leading axis of 4) where the car's kernels take it.
    kappa : float
        Slip ratio [-].
    alpha : float
        Slip angle [rad].
    fz : float
        Vertical load [N].
    gamma : float
        Inclination to the road (ISO) [rad].
    """
    out = np.empty(3)
    out[0], out[1], out[2] = lookup(slip_ratios, slip_angles, loads, cambers, table, kappa, alpha,
                                    fz, gamma)
    return out


@njit(cache=True)
def transient_slip(xi_x, xi_y, xid_x, xid_y, sigma_x, sigma_y, vx, tau_low, v_low):
    """Slip ratio and slip angle [rad] from the tyre deflections (no division by speed).

    ``kappa' = (xi_x + tau xi_x') / sigma_x`` and ``tan(alpha') = -(xi_y + tau xi_y') / sigma_y``
    where ``tau = tau_low * max(0, 1 - |vx| / v_low)`` adds carcass damping at low speed.

    Parameters
    ----------
    xi_x, xi_y : float
        Longitudinal and lateral tyre deflections [m].
    xid_x, xid_y : float
        Their rates [m/s].
    sigma_x, sigma_y : float
        Longitudinal and lateral relaxation lengths [m].
    vx : float
        Longitudinal speed of the contact point over the road [m/s].
    tau_low : float
        Carcass damping time constant at standstill [s].
    v_low : float
        Speed below which it acts [m/s].
    """
    tau = tau_low * max(0.0, 1.0 - abs(vx) / v_low)
    kappa = (xi_x + tau * xid_x) / sigma_x
    alpha = np.arctan(-(xi_y + tau * xid_y) / sigma_y)
    return kappa, alpha


@njit(cache=True)
def deflection_rate(xi, slip_velocity, vx, sigma):
    """``d xi / dt = -V_s - |V_x| xi / sigma`` [m/s]: contact point of the stretched string.

    Parameters
    ----------
    xi : float
        Tyre deflection [m].
    slip_velocity : float
        Slip velocity of the contact point [m/s].
    vx : float
        Longitudinal speed of the contact point over the road [m/s].
    sigma : float
        Relaxation length [m].
    """
    return -slip_velocity - abs(vx) * xi / sigma


@njit(cache=True)
def deflection_update(xi, slip_velocity, vx, sigma, dt):
    """One step of the deflection equation, implicit in the decay term [m].

    Parameters
    ----------
    xi : float
        Tyre deflection [m].
    slip_velocity : float
        Slip velocity of the contact point [m/s].
    vx : float
        Longitudinal speed of the contact point over the road [m/s].
    sigma : float
        Relaxation length [m].
    dt : float
        Step [s].
    """
    return (xi - dt * slip_velocity) / (1.0 + dt * abs(vx) / sigma)
