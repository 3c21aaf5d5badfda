"""Pure-numpy twins of the friction kernels, :mod:`parrt.kernels.friction`.

Written from the documented laws, not from the kernel code:

* Savkoor (eq. 4 of seed 002): ``mu = (p/p_0)**(-k_p) (mu_0 + (mu_m - mu_0)
  exp(-h**2 log10(v/v_m)**2))``, static coefficient ``(p/p_0)**(-k_p) mu_0``;
* Huemer (seed 000, eq. 10): ``mu = (alpha p**(n-1) + beta) / (a + b v**(-1/m) + c v**(-2/m))``
  with p in N/mm2 and v in mm/s, static coefficient 0;
* Coulomb: ``mu_s`` when sticking, ``mu_d`` when sliding;
* none: 0.

Every function takes arrays (any broadcastable shapes) and returns arrays; the law codes are
those :mod:`parrt.law_codes` declares, and an unknown code raises. :data:`EXAMPLES` holds
a documented parameter set of every law, by code, for the tests that go through all of them.
"""

from __future__ import annotations

import numpy as np

from parrt.law_codes import COULOMB, HUEMER, NO_FRICTION, SAVKOOR

EXAMPLES = {
    NO_FRICTION: {},
    # the reference tyre's (scenarios/tyres/reference_195_65_R15.yaml)
    SAVKOOR: {"mu_0": 0.90, "mu_m": 1.20, "v_m": 2.0, "h": 0.35, "p_0": 3.0e5, "k_p": 0.08},
    # Table 5 of seed 000 (paper units)
    HUEMER: {"a": 5.109363, "b": -4.330187, "c": 3.411753, "n": 1.758465, "m": 10.64962,
             "alpha": -2.016165, "beta": 5.882340},
    COULOMB: {"mu_s": 1.0, "mu_d": 0.8},
}
"""Parameter values of every friction law, by code, for the tests."""
SPEED_INDEPENDENT = (NO_FRICTION, COULOMB)
"""Laws whose sliding coefficient does not depend on the speed (an explicit solve)."""

PRESSURE_FLOOR = 1.0
"""Pressure [Pa] below which the pressure factor is evaluated at the floor."""

TABLE_LOG_SPEED_MIN = np.log(1e-12)
"""``ln`` of the slowest tabulated sliding speed (1e-12 m/s)."""
TABLE_LOG_SPEED_MAX = np.log(300.0)
"""``ln`` of the fastest tabulated sliding speed (300 m/s)."""
TABLE_LOG_SPEED_STEP = 0.005
"""Node spacing of the friction table in ``ln(speed)``."""


def _array(value) -> np.ndarray:
    return np.asarray(value, dtype=np.float64)


def unknown(code: int) -> ValueError:
    """The error of a friction law code this twin does not know."""
    return ValueError(f"unknown friction law code {code}")


def pressure_factor(code: int, params: np.ndarray, pressure) -> np.ndarray:
    """Pressure-dependent factor of a friction law.

    Parameters
    ----------
    code : int
        Friction law (0 none, 1 savkoor, 2 huemer, 3 coulomb).
    params : numpy.ndarray
        Packed law parameters (savkoor: mu_0, mu_m, v_m, h, p_0, k_p; huemer: a, b, c, n, m,
        alpha, beta; coulomb: mu_s, mu_d).
    pressure : array_like
        Rubber contact pressure [Pa].

    Returns
    -------
    numpy.ndarray
        ``(p/p_0)**(-k_p)`` (savkoor), ``alpha p**(n-1) + beta`` with p in N/mm2 (huemer), or
        ones; the pressure is floored at :data:`PRESSURE_FLOOR`.
    """
    p = np.maximum(_array(pressure), PRESSURE_FLOOR)
    if code == SAVKOOR:
        p_0, k_p = params[4], params[5]
        return np.power(p / p_0, -k_p)
    if code == HUEMER:
        n, alpha, beta = params[3], params[5], params[6]
        return alpha * np.power(p / 1e6, n - 1.0) + beta
    if code in (COULOMB, NO_FRICTION):
        return np.ones_like(p)
    raise unknown(code)


def speed_coefficient(code: int, params: np.ndarray, factor, speed
                      ) -> tuple[np.ndarray, np.ndarray]:
    """Sliding friction coefficient and its speed derivative, given the pressure factor.

    Parameters
    ----------
    code : int
        Friction law.
    params : numpy.ndarray
        Packed law parameters.
    factor : array_like
        :func:`pressure_factor` of the brush [-].
    speed : array_like
        Sliding speed, > 0 [m/s].

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``mu_d`` [-] and ``d mu_d / d speed`` [s/m].
    """
    factor, speed = np.broadcast_arrays(_array(factor), _array(speed))
    if code == SAVKOOR:
        mu_0, mu_m, v_m, h = params[0], params[1], params[2], params[3]
        decades = np.log10(speed / v_m)
        bell = np.exp(-(h * h) * decades ** 2)
        # d bell / d speed = bell * (-2 h^2 decades) * d decades / d speed, with
        # d decades / d speed = 1 / (speed ln 10)
        d_bell = bell * (-2.0 * h * h * decades) / (speed * np.log(10.0))
        return factor * (mu_0 + (mu_m - mu_0) * bell), factor * (mu_m - mu_0) * d_bell
    if code == HUEMER:
        a, b, c, m = params[0], params[1], params[2], params[4]
        v_mm = 1e3 * speed  # the law is identified in mm/s
        inverse_root = v_mm ** (-1.0 / m)
        denominator = a + b * inverse_root + c * inverse_root ** 2
        # d/dv of v**(-k/m) is -(k/m) v**(-k/m) / v
        d_denominator_mm = -(b * inverse_root + 2.0 * c * inverse_root ** 2) / (m * v_mm)
        mu = factor / denominator
        dmu = -mu / denominator * d_denominator_mm * 1e3  # per (m/s)
        return mu, dmu
    if code == COULOMB:
        return np.full(speed.shape, params[1]), np.zeros(speed.shape)
    if code == NO_FRICTION:
        return np.zeros(speed.shape), np.zeros(speed.shape)
    raise unknown(code)


def friction_coefficient(code: int, params: np.ndarray, pressure, speed
                         ) -> tuple[np.ndarray, np.ndarray]:
    """``mu_d(p, v)`` and ``d mu_d / d v`` at pressure [Pa] and sliding speed [m/s]."""
    return speed_coefficient(code, params, pressure_factor(code, params, pressure), speed)


def static_coefficient(code: int, params: np.ndarray, factor) -> np.ndarray:
    """Static friction coefficient given the pressure factor (the limit ``v -> 0+``).

    Savkoor: ``factor mu_0``; Coulomb: ``mu_s``; Huemer (zero at zero speed) and none: 0.
    """
    factor = _array(factor)
    if code == SAVKOOR:
        return factor * params[0]
    if code == COULOMB:
        return np.full(factor.shape, params[0])
    if code in (HUEMER, NO_FRICTION):
        return np.zeros(factor.shape)
    raise unknown(code)


def static_friction(code: int, params: np.ndarray, pressure) -> np.ndarray:
    """Static friction coefficient ``mu_s(p)`` at pressure [Pa]."""
    return static_coefficient(code, params, pressure_factor(code, params, pressure))


def log_speed_coefficient(code: int, params: np.ndarray, factor, z
                          ) -> tuple[np.ndarray, np.ndarray]:
    """Exact friction coefficient at ``speed = exp(z)`` and its derivative in ``z``.

    This is what :func:`tabulated_coefficient` interpolates: ``d mu / dz = s d mu / ds``.
    """
    speed = np.exp(_array(z))
    mu, dmu = speed_coefficient(code, params, factor, speed)
    return mu, dmu * speed


def friction_table(code: int, params: np.ndarray) -> np.ndarray:
    """Tabulated speed shape of a law at nodes of ``z = ln(speed)``.

    Returns
    -------
    numpy.ndarray
        ``(n + 1, 2)``: row 0 holds the first node and the spacing, rows 1..n the shape
        (``mu`` at unit pressure factor) and its derivative in ``z`` at each node.
    """
    n = int(round((TABLE_LOG_SPEED_MAX - TABLE_LOG_SPEED_MIN) / TABLE_LOG_SPEED_STEP)) + 1
    z = TABLE_LOG_SPEED_MIN + np.arange(n) * TABLE_LOG_SPEED_STEP
    shape, d_shape = log_speed_coefficient(code, params, 1.0, z)
    head = np.array([[TABLE_LOG_SPEED_MIN, TABLE_LOG_SPEED_STEP]])
    return np.concatenate([head, np.column_stack([shape, d_shape])])


def tabulated_coefficient(table: np.ndarray, factor, z
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cubic Hermite interpolation of a friction table.

    Outside the tabulated range the end values hold with zero slope and curvature.

    Parameters
    ----------
    table : numpy.ndarray
        :func:`friction_table` of the law.
    factor : array_like
        Pressure factor [-].
    z : array_like
        ``ln`` of the sliding speed.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, numpy.ndarray)
        ``mu``, ``d mu / dz`` and ``d2 mu / dz2``.
    """
    factor, z = np.broadcast_arrays(_array(factor), _array(z))
    z_first, spacing = table[0, 0], table[0, 1]
    nodes = table[1:]
    n = nodes.shape[0]
    position = (z - z_first) / spacing
    below = position <= 0.0
    above = position >= n - 1
    inside = ~(below | above)
    cell = np.where(inside, position, 0.0).astype(np.int64)
    t = position - cell
    f0, f1 = nodes[cell, 0], nodes[cell + 1, 0]
    d0, d1 = nodes[cell, 1] * spacing, nodes[cell + 1, 1] * spacing
    s = 1.0 - t
    # Hermite basis on the unit cell and its derivatives
    value = (1.0 + 2.0 * t) * s * s * f0 + t * s * s * d0 + t * t * (3.0 - 2.0 * t) * f1 \
        + t * t * (t - 1.0) * d1
    slope = (6.0 * t * (t - 1.0) * (f0 - f1) + (1.0 - t) * (1.0 - 3.0 * t) * d0
             + t * (3.0 * t - 2.0) * d1) / spacing
    curvature = (6.0 * (2.0 * t - 1.0) * (f0 - f1) + (6.0 * t - 4.0) * d0
                 + (6.0 * t - 2.0) * d1) / spacing ** 2
    value = np.where(below, nodes[0, 0], np.where(above, nodes[n - 1, 0], value))
    slope = np.where(inside, slope, 0.0)
    curvature = np.where(inside, curvature, 0.0)
    return factor * value, factor * slope, factor * curvature


def pressure_factor_grid(code: int, params: np.ndarray, pressure_grid: np.ndarray,
                         land_ratio: float) -> np.ndarray:
    """:func:`pressure_factor` at every node of a footprint grid, at the rubber pressure
    (nominal pressure over the land ratio); unloaded nodes carry the factor of the nearest
    loaded node before them in their row (after them at the row's start)."""
    grid = _array(pressure_grid)
    factor = pressure_factor(code, params, grid / land_ratio)
    loaded = grid > 0.0
    n_x = grid.shape[0]
    index = np.arange(n_x)[:, None]
    # index of the last loaded node at or before each node (-1 before the first)
    last = np.maximum.accumulate(np.where(loaded, index, -1), axis=0)
    first = np.argmax(loaded, axis=0)
    source = np.where(last >= 0, last, first[None, :])
    filled = np.take_along_axis(factor, source, axis=0)
    empty = ~loaded.any(axis=0)
    return np.where(empty[None, :], pressure_factor(code, params, 0.0), filled)
