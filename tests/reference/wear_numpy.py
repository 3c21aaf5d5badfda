"""Pure-numpy twin of the wear kernel, :mod:`parrt.kernels.wear`, from the documented wear laws.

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

The codes are those :mod:`parrt.law_codes` declares; an unknown code raises.
:data:`EXAMPLES` holds a documented parameter set of every law, by code, for the tests that go
through all of them.
"""

from __future__ import annotations

import numpy as np

from parrt.law_codes import (
    ARCHARD,
    ENERGY_RATE,
    ENERGY_RATE_EVOLUTION,
    NO_WEAR,
    POWER_LAW,
    POWER_LAW_SLIDING_DISTANCE,
)

# seed 002's power law at the constants the reference tyre first had (docs/tyre.md, Wear): the
# constants the power-law readings are compared with
FORMER_POWER_LAW_CONSTANTS = {"k_1": 1.5e-10, "k_2": 1.25}
# seed 000's Table 6 in SI (k_w 7.783e-5 mm2/N with w in N/(mm s); E_w0 2.879 N mm) with the
# reference nodal area of parrt.wear.SEED_000_EVOLUTION
_ENERGY_RATE = {"k_w": 1e-3 * 1e-3 ** 1.1017 * 7.783e-5, "a_w": 1.1017}
EXAMPLES = {
    NO_WEAR: {},
    POWER_LAW: FORMER_POWER_LAW_CONSTANTS,
    POWER_LAW_SLIDING_DISTANCE: FORMER_POWER_LAW_CONSTANTS,
    ENERGY_RATE: _ENERGY_RATE,
    ENERGY_RATE_EVOLUTION: {**_ENERGY_RATE, "E_w0": 2.879e-3, "A_node": 2e-6, "p_w": 0.03},
    # of the order of seed 000's constants near a_w = 1 (parrt.wear.Archard)
    ARCHARD: {"k": 2e-13},
}
"""Parameter values of every wear law, by code, for the tests."""


def wear_mass_increment(code: int, params: np.ndarray, friction_power, normal_force, area,
                        width, speed, covered_rate, pass_energy, rho: float, dt
                        ) -> np.ndarray:
    """Mass [kg] each brush loses in one step.

    Parameters
    ----------
    code : int
        Wear law (see the module docstring); an unknown code raises.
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
    if code == NO_WEAR:
        return np.zeros(power.shape)
    # evaluate the power density only where it is positive (no 0**k or negative bases)
    density = np.where(working, power, 1.0) / area
    if code == POWER_LAW:
        mass = params[0] * density ** params[1] * (width * covered_rate * dt)
    elif code == POWER_LAW_SLIDING_DISTANCE:
        mass = params[0] * density ** params[1] * (width * speed * dt)
    elif code == ENERGY_RATE:
        mass = rho * area * params[0] * density ** params[1] * dt
    elif code == ENERGY_RATE_EVOLUTION:
        k_w, a_w, e_w0, node_area, p_w = params[0], params[1], params[2], params[3], params[4]
        evolution = np.tanh((pass_energy / area) / (e_w0 / node_area)
                            * (0.5 * np.log((2.0 - p_w) / p_w)))
        mass = rho * area * k_w * density ** a_w * evolution * dt
    elif code == ARCHARD:
        mass = rho * params[0] * normal_force * speed * dt
    else:
        raise ValueError(f"unknown wear law code {code}")
    return np.where(working, mass, 0.0)
