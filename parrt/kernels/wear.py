"""numba kernel of the wear laws: the ``wear`` slot's formulas.

The law codes are declared once, in :mod:`parrt.law_codes`; :mod:`parrt.wear` gives each its
registry entry and ``tests/reference/wear_numpy.py`` is the pure-numpy twin. An unknown code
gives NaN.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from parrt.law_codes import (
    ARCHARD,
    ENERGY_RATE,
    ENERGY_RATE_EVOLUTION,
    NO_WEAR,
    POWER_LAW,
    POWER_LAW_SLIDING_DISTANCE,
)


@njit(cache=True, error_model="numpy")
def density_power(power_density, exponent):
    """``w**k`` of a frictional power density, for the power-law wear laws.

    For a whole number of quarters (1.25, 1.5, 2...) as w's whole powers times its square and
    fourth roots (to a few ulp, and several times cheaper than a logarithm and an exponential),
    else as ``exp(k ln w)`` (to a few ulp, ``|k ln w|`` eps; cheaper than ``pow``).

    Parameters
    ----------
    power_density : float
        Frictional power per rubber area, > 0 [W/m2].
    exponent : float
        The law's exponent ``k`` [-].

    Returns
    -------
    float
        ``power_density ** exponent`` [(W/m2)**k].
    """
    quarters = 4.0 * exponent
    if quarters == np.floor(quarters) and 0.0 <= quarters <= 16.0:
        powered = 1.0
        for _ in range(int(quarters) // 4):
            powered *= power_density
        rest = int(quarters) % 4
        if rest > 0:
            half = np.sqrt(power_density)
            if rest == 1:
                powered *= np.sqrt(half)
            elif rest == 2:
                powered *= half
            else:
                powered *= half * np.sqrt(half)
        return powered
    return np.exp(exponent * np.log(power_density))


@njit(cache=True, error_model="numpy")
def wear_mass_increment(code, params, friction_power, normal_force, area, width, speed,
                        covered_rate, pass_energy, rho, dt):
    """Mass [kg] a brush loses in one step of length dt [s].

    Parameters
    ----------
    code : int
        Wear law (:data:`parrt.law_codes.WEAR_CODES`): none, power_law (covered area = patch
        travel), power_law_sliding_distance (eq. 6 of 002 with the sliding speed's magnitude for
        v_x), energy_rate, energy_rate_evolution, archard. An unknown code gives NaN.
    params : float64[:]
        Law parameters as packed by :meth:`parrt.laws.Law.pack` [SI].
    friction_power : float
        Frictional power of the brush [W].
    normal_force, area, width : float
        Normal force [N], rubber area [m2] and rubber width [m] of the brush.
    speed : float
        Sliding speed [m/s].
    covered_rate : float
        Road length this brush covers per second of contact [m/s] (cell length x patch speed
        over the road / row contact length).
    pass_energy : float
        Frictional energy the brush has dissipated since it entered the patch [J], this
        step's included.
    rho : float
        Tread density [kg/m3].
    dt : float
        Step [s].

    Returns
    -------
    float
        Lost mass [kg]; 0 for every law where the frictional power is not positive.
    """
    if friction_power <= 0.0:
        return 0.0
    power_density = friction_power / area
    if code == POWER_LAW:
        return params[0] * density_power(power_density, params[1]) * width * covered_rate * dt
    if code == POWER_LAW_SLIDING_DISTANCE:
        return params[0] * density_power(power_density, params[1]) * width * speed * dt
    if code == ENERGY_RATE:
        return rho * area * params[0] * density_power(power_density, params[1]) * dt
    if code == ENERGY_RATE_EVOLUTION:
        # the pass energy per rubber area against E_w0 over seed 000's nodal area
        factor = np.tanh(pass_energy / area * params[3] * 0.5
                         * np.log((2.0 - params[4]) / params[4]) / params[2])
        return rho * area * params[0] * density_power(power_density, params[1]) * factor * dt
    if code == ARCHARD:
        return rho * params[0] * normal_force * speed * dt
    if code == NO_WEAR:
        return 0.0
    return np.nan
