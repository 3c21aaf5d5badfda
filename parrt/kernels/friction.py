"""numba kernels of the friction laws: the ``friction`` slot's formulas, their pressure factor,
static limit and speed table.

The law codes are declared once, in :mod:`parrt.law_codes`; :mod:`parrt.friction` gives each
its registry entry and ``tests/reference/friction_numpy.py`` is the pure-numpy twin. Every
dispatch names its codes and ends in an explicit branch for an unknown code, which gives NaN
(the tyre then fails its finite check loudly instead of running frictionless).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from parrt.law_codes import COULOMB, HUEMER, NO_FRICTION, SAVKOOR

LN10 = np.log(10.0)
PRESSURE_FLOOR = 1.0  # Pa: keeps Savkoor's (p/p0)**-k finite at the very edge of the patch


# friction tables span sliding speeds from 1e-12 to 300 m/s in steps of 0.005 in ln(speed)
TABLE_LOG_SPEED_MIN = np.log(1e-12)
TABLE_LOG_SPEED_MAX = np.log(300.0)
TABLE_LOG_SPEED_STEP = 0.005


@njit(cache=True, error_model="numpy")
def pressure_factor(code, params, pressure):
    """The pressure-dependent factor of a friction law (computed once per brush and step).

    Savkoor: ``(p/p_0)**-k_p``; Huemer: its numerator ``alpha p**(n-1) + beta`` (p in N/mm2);
    Coulomb and none: 1.

    Parameters
    ----------
    code : int
        Friction law (:data:`parrt.law_codes.FRICTION_CODES`); an unknown code gives NaN.
    params : float64[:]
        Law parameters as packed by :meth:`parrt.laws.Law.pack` [SI; Huemer in paper units].
    pressure : float
        Local contact pressure on the rubber [Pa], floored at :data:`PRESSURE_FLOOR`.

    Returns
    -------
    float
        The factor [-].
    """
    if code == SAVKOOR:
        return (max(pressure, PRESSURE_FLOOR) / params[4]) ** (-params[5])
    if code == HUEMER:
        return params[5] * (max(pressure, PRESSURE_FLOOR) * 1e-6) ** (params[3] - 1.0) + params[6]
    if code == COULOMB or code == NO_FRICTION:  # noqa: SIM109 (numba loops over a tuple's `in`)
        return 1.0
    return np.nan


@njit(cache=True, error_model="numpy")
def speed_coefficient(code, params, factor, speed):
    """Sliding friction coefficient and its derivative in speed, given the pressure factor.

    Parameters
    ----------
    code : int
        Friction law (:data:`parrt.law_codes.FRICTION_CODES`); an unknown code gives NaN.
    params : float64[:]
        Law parameters as packed by :meth:`parrt.laws.Law.pack` [SI; Huemer in paper units].
    factor : float
        :func:`pressure_factor` at the brush's pressure [-].
    speed : float
        Sliding speed, > 0 [m/s].

    Returns
    -------
    (float, float)
        ``mu_d`` [-] and ``d mu_d / d speed`` [s/m].
    """
    if code == SAVKOOR:
        h2 = params[3] * params[3]
        log_ratio = np.log(speed / params[2]) / LN10
        bell = np.exp(-h2 * log_ratio * log_ratio)
        span = params[1] - params[0]
        mu = factor * (params[0] + span * bell)
        dmu = factor * span * bell * (-2.0 * h2 * log_ratio) / (speed * LN10)
        return mu, dmu
    if code == HUEMER:
        v_paper = speed * 1e3
        b, c, m = params[1], params[2], params[4]
        t1 = v_paper ** (-1.0 / m)
        t2 = t1 * t1
        denominator = params[0] + b * t1 + c * t2
        d_den = -(b * t1 + 2.0 * c * t2) / (m * v_paper)
        return factor / denominator, -factor * d_den / (denominator * denominator) * 1e3
    if code == COULOMB:
        return params[1], 0.0
    if code == NO_FRICTION:
        return 0.0, 0.0
    return np.nan, np.nan


@njit(cache=True, error_model="numpy")
def speed_independent(code):
    """Whether a friction law's sliding coefficient does not depend on the sliding speed.

    For these the sliding-speed solve is explicit (:func:`parrt.kernels.solve.sliding_speed`);
    the others are solved iteratively on their :func:`friction_table`.

    Parameters
    ----------
    code : int
        Friction law (:data:`parrt.law_codes.FRICTION_CODES`).

    Returns
    -------
    bool
        True for Coulomb and none.
    """
    # comparisons, not `in` a tuple, which numba compiles to a loop: this is asked per brush
    return code == COULOMB or code == NO_FRICTION  # noqa: SIM109


@njit(cache=True, error_model="numpy")
def friction_coefficient(code, params, pressure, speed):
    """Sliding friction coefficient ``mu_d(p, v)`` and its derivative in speed.

    Parameters
    ----------
    code : int
        Friction law (:data:`parrt.law_codes.FRICTION_CODES`).
    params : float64[:]
        Packed law parameters.
    pressure : float
        Local contact pressure on the rubber [Pa].
    speed : float
        Sliding speed, > 0 [m/s].

    Returns
    -------
    (float, float)
        ``mu_d`` [-] and ``d mu_d / d speed`` [s/m].
    """
    return speed_coefficient(code, params, pressure_factor(code, params, pressure), speed)


@njit(cache=True, error_model="numpy")
def static_coefficient(code, params, factor):
    """Static friction coefficient given the pressure factor: ``mu_d`` at ``v -> 0+``.

    Parameters
    ----------
    code : int
        Friction law (:data:`parrt.law_codes.FRICTION_CODES`); an unknown code gives NaN.
    params : float64[:]
        Packed law parameters.
    factor : float
        :func:`pressure_factor` at the brush's pressure [-].

    Returns
    -------
    float
        ``mu_s`` [-]: Savkoor's ``factor mu_0``, Coulomb's ``mu_s``, 0 for Huemer and none.
    """
    if code == SAVKOOR:
        return factor * params[0]
    if code == COULOMB:
        return params[0]
    if code == HUEMER or code == NO_FRICTION:  # noqa: SIM109 (numba loops over a tuple's `in`)
        return 0.0
    return np.nan


@njit(cache=True, error_model="numpy")
def static_friction(code, params, pressure):
    """Static friction coefficient ``mu_s(p)``: the limit of ``mu_d`` at vanishing speed.

    Parameters
    ----------
    code : int
        Friction law (:data:`parrt.law_codes.FRICTION_CODES`).
    params : float64[:]
        Packed law parameters.
    pressure : float
        Local contact pressure on the rubber [Pa].

    Returns
    -------
    float
        ``mu_s`` [-].
    """
    return static_coefficient(code, params, pressure_factor(code, params, pressure))


@njit(cache=True, error_model="numpy")
def friction_table(code, params):
    """Tabulate the speed shape of a friction law in ``z = ln(speed)`` for the Newton solve.

    Savkoor and Huemer both factor as ``mu = pressure_factor(p) * shape(v)``; the table holds
    ``shape`` and ``d shape / dz`` at nodes of ``z``, row 0 holding the first node and the
    spacing. Cubic Hermite interpolation of it (:func:`tabulated_coefficient`) reproduces the
    law to about 1e-13 relative and spares two transcendental functions per iteration.

    Parameters
    ----------
    code : int
        Friction law (:data:`parrt.law_codes.FRICTION_CODES`).
    params : float64[:]
        Packed law parameters.

    Returns
    -------
    float64[n + 1, 2]
        Row 0: ``ln`` of the first node's speed and the spacing; rows 1..n: ``shape`` [-] and
        ``d shape / dz`` [-] at each node.
    """
    n = int(round((TABLE_LOG_SPEED_MAX - TABLE_LOG_SPEED_MIN) / TABLE_LOG_SPEED_STEP)) + 1
    table = np.zeros((n + 1, 2))
    table[0, 0] = TABLE_LOG_SPEED_MIN
    table[0, 1] = TABLE_LOG_SPEED_STEP
    for k in range(n):
        z = TABLE_LOG_SPEED_MIN + k * TABLE_LOG_SPEED_STEP
        speed = np.exp(z)
        mu, dmu = speed_coefficient(code, params, 1.0, speed)
        table[k + 1, 0] = mu
        table[k + 1, 1] = dmu * speed
    return table


@njit(cache=True, error_model="numpy")
def tabulated_coefficient(table, factor, z):
    """Friction coefficient at ``speed = exp(z)`` and its first and second derivatives in z,
    from the table (zero derivatives outside it).

    Parameters
    ----------
    table : float64[:, 2]
        :func:`friction_table` of the law.
    factor : float
        :func:`pressure_factor` at the brush's pressure [-].
    z : float
        ``ln`` of the sliding speed [ln(m/s)].

    Returns
    -------
    (float, float, float)
        ``mu`` [-], ``d mu / dz`` and ``d2 mu / dz2`` [-].
    """
    z0 = table[0, 0]
    dz = table[0, 1]
    n = table.shape[0] - 1
    position = (z - z0) / dz
    if position <= 0.0:
        return factor * table[1, 0], 0.0, 0.0
    if position >= n - 1:
        return factor * table[n, 0], 0.0, 0.0
    k = int(position)
    t = position - k
    t2 = t * t
    t3 = t2 * t
    f0 = table[k + 1, 0]
    d0 = table[k + 1, 1] * dz
    f1 = table[k + 2, 0]
    d1 = table[k + 2, 1] * dz
    value = (2 * t3 - 3 * t2 + 1) * f0 + (t3 - 2 * t2 + t) * d0 + (3 * t2 - 2 * t3) * f1 + (
        t3 - t2) * d1
    slope = ((6 * t2 - 6 * t) * f0 + (3 * t2 - 4 * t + 1) * d0 + (6 * t - 6 * t2) * f1
             + (3 * t2 - 2 * t) * d1) / dz
    curvature = ((12 * t - 6) * (f0 - f1) + (6 * t - 4) * d0 + (6 * t - 2) * d1) / (dz * dz)
    return factor * value, factor * slope, factor * curvature


@njit(cache=True, error_model="numpy")
def log_speed_shape(code, params):
    """Constants of Savkoor's law as a Gaussian in ``z = ln(speed)``: ``ln v_m`` and the
    Gaussian's width ``h**2 / ln(10)**2``; zeros for the other laws.

    They do not change from brush to brush: the brush layer computes them once per step.

    Parameters
    ----------
    code : int
        Friction law (:data:`parrt.law_codes.FRICTION_CODES`).
    params : float64[:]
        Packed law parameters.

    Returns
    -------
    (float, float)
        ``ln v_m`` [ln(m/s)] and the width [-].
    """
    if code == SAVKOOR:
        return np.log(params[2]), params[3] * params[3] / (LN10 * LN10)
    return 0.0, 0.0


@njit(cache=True, error_model="numpy")
def pressure_factor_grid(code, params, pressure_grid, land_ratio):
    """:func:`pressure_factor` at every node of a footprint grid (rubber pressure).

    Unloaded nodes take the factor of the nearest loaded node before them in the row (after
    them at the row's start), so that interpolating near a patch edge does not blend in the
    factor of a vanishing pressure.

    Parameters
    ----------
    code : int
        Friction law (:data:`parrt.law_codes.FRICTION_CODES`).
    params : float64[:]
        Packed law parameters.
    pressure_grid : float64[n_x, n_y]
        Nominal footprint pressure [Pa].
    land_ratio : float
        Rubber share of the nominal area [-]: the rubber pressure is the nominal over it.

    Returns
    -------
    float64[n_x, n_y]
        The factor [-].
    """
    n_x, n_y = pressure_grid.shape
    out = np.empty_like(pressure_grid)
    for j in range(n_y):
        first = -1
        for k in range(n_x):
            if pressure_grid[k, j] > 0.0:
                out[k, j] = pressure_factor(code, params, pressure_grid[k, j] / land_ratio)
                if first < 0:
                    first = k
            elif first >= 0:
                out[k, j] = out[k - 1, j]
        if first < 0:
            for k in range(n_x):
                out[k, j] = pressure_factor(code, params, 0.0)
        else:
            for k in range(first):
                out[k, j] = out[first, j]
    return out
