"""Pure-numpy twin of :func:`parrt.kernels.wear_mass_increment`, from the documented wear laws.

With ``w = P_f / A`` the frictional power density of a brush of rubber area ``A`` and width
``b`` over a step ``dt``:

* 1 ``power_law``: ``k_1 w**k_2 b V_c dt`` (mass per covered area times the road area covered,
  ``V_c`` the road length the brush covers per second of contact);
* 2 ``power_law_sliding_distance``: the same with the sliding speed's magnitude as covered
  length rate;
* 3 ``energy_rate``: ``rho A k_w w**a_w dt`` (volume rate per area times density and area);
* 4 ``energy_rate_evolution``: code 3 times
  ``f_w = tanh(E_f/A * A_node * 0.5 ln((2 - p_w)/p_w) / E_w0)`` with ``E_f`` the frictional
  energy of the current pass, ``E_w0`` seed 000's energy of one contact node and ``A_node`` the
  nodal area it refers to;
* 5 ``archard``: ``rho k F_n s dt`` (depth rate ``k p s`` over the rubber area);
* 0 ``none``, and every law where the brush does no frictional work: 0.
"""

from __future__ import annotations

import numpy as np

NO_WEAR, POWER_LAW, POWER_LAW_SLIDING, ENERGY_RATE, ENERGY_RATE_EVOLUTION, ARCHARD = range(6)
# seed 002's power law at the constants the reference tyre first had (docs/tyre.md, Wear): the
# constants the power-law readings are compared with
FORMER_POWER_LAW_CONSTANTS = {"k_1": 1.5e-10, "k_2": 1.25}


def wear_mass_increment(code: int, params: np.ndarray, friction_power, normal_force, area,
                        width, speed, covered_rate, pass_energy, rho: float, dt
                        ) -> np.ndarray:
    """Mass [kg] each brush loses in one step.

    Parameters
    ----------
    code : int
        Wear law, 0 to 5 (see the module docstring).
    params : numpy.ndarray
        Packed law parameters (k_1, k_2 | k_w, a_w[, E_w0, A_node, p_w] | k).
    friction_power : array_like
        Frictional power of each brush [W].
    normal_force, area, width : array_like
        Normal force [N], rubber area [m2] and rubber width [m].
    speed : array_like
        Sliding speed [m/s].
    covered_rate : array_like
        Road length covered per second of contact [m/s].
    pass_energy : array_like
        Frictional energy dissipated since the brush entered the patch [J].
    rho : float
        Tread density [kg/m3].
    dt : array_like
        Step [s].

    Returns
    -------
    numpy.ndarray
        Lost mass [kg], 0 where the frictional power is not positive.
    """
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in (
        friction_power, normal_force, area, width, speed, covered_rate, pass_energy, dt)))
    power, normal_force, area, width, speed, covered_rate, pass_energy, dt = arrays
    working = power > 0.0
    if code == NO_WEAR or code > ARCHARD:
        return np.zeros(power.shape)
    # evaluate the power density only where it is positive (no 0**k or negative bases)
    density = np.where(working, power, 1.0) / area
    if code == POWER_LAW:
        mass = params[0] * density ** params[1] * (width * covered_rate * dt)
    elif code == POWER_LAW_SLIDING:
        mass = params[0] * density ** params[1] * (width * speed * dt)
    elif code == ENERGY_RATE:
        mass = rho * area * params[0] * density ** params[1] * dt
    elif code == ENERGY_RATE_EVOLUTION:
        k_w, a_w, e_w0, node_area, p_w = params[0], params[1], params[2], params[3], params[4]
        evolution = np.tanh((pass_energy / area) / (e_w0 / node_area)
                            * (0.5 * np.log((2.0 - p_w) / p_w)))
        mass = rho * area * k_w * density ** a_w * evolution * dt
    else:
        mass = rho * params[0] * normal_force * speed * dt
    return np.where(working, mass, 0.0)
