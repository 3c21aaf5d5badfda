"""Friction laws of the tread rubber on the road: the ``friction`` slot.

Each entry gives the sliding friction coefficient ``mu_d(p, v)`` as a function of the local
contact pressure ``p`` [Pa] and sliding speed ``v`` [m/s]; its static limit ``mu_s(p)`` is the
value at ``v -> 0+``, except for ``coulomb`` which declares both. The formulas themselves are
evaluated inside the numba kernels (:mod:`parrt.kernels.friction`); the codes are declared in
:mod:`parrt.law_codes`, so that the registry loads without numba.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

from parrt.law_codes import COULOMB, HUEMER, NO_FRICTION, SAVKOOR
from parrt.laws import Law
from parrt.sources import PAPER_002
from toolbox.parameter import Parameter
from toolbox.registry import Registry

if TYPE_CHECKING:  # annotations only: the parameters import the law registries
    from parrt.parameters import LawChoice

FRICTION_LAWS: Registry[type[Law]] = Registry("friction law")

_HUEMER_SOURCE = ("Hartung, Kaliske et al., energy-rate wear with Huemer friction, "
                  "seed 000, eq. 10 and Table 5")


@FRICTION_LAWS.register("none")
class NoFriction(Law):
    """Frictionless road: the tread transmits no tangential force (mu = 0)."""

    code = NO_FRICTION
    source = "switch"


@FRICTION_LAWS.register("savkoor")
class Savkoor(Law):
    """Savkoor's rubber friction, pressure-dependent with a peak at a sliding speed v_m.

    ``mu = (p/p_0)**(-k_p) * (mu_0 + (mu_m - mu_0) * exp(-h**2 * log10(v/v_m)**2))`` with the
    logarithm to base 10 and speeds in m/s (eq. 4 of seed 002). ``mu_0`` is also the static
    coefficient, as in seed 002.
    """

    code = SAVKOOR
    source = PAPER_002 + ", eq. 4"
    parameters = (
        Parameter("mu_0", "1", 0.0, 3.0, "friction at vanishing sliding speed (= static)", source),
        Parameter("mu_m", "1", 0.0, 4.0, "peak friction coefficient", source),
        Parameter("v_m", "m s-1", 1e-6, 100.0, "sliding speed of the friction peak", source),
        Parameter("h", "1", 0.0, 10.0, "width parameter of the speed peak (per decade)", source),
        Parameter("p_0", "Pa", 1e3, 1e8, "reference contact pressure", source),
        Parameter("k_p", "1", 0.0, 1.0, "pressure exponent (friction falls with pressure)",
                  source),
    )

    @classmethod
    def relation_problems(cls, values: Mapping[str, float]) -> list[tuple[str, str, str]]:
        if values["mu_m"] < values["mu_0"]:
            return [("mu_m", f"peak mu_m = {values['mu_m']:g} is below mu_0 = "
                     f"{values['mu_0']:g}",
                     "mu_m >= mu_0: rubber's friction rises from its low-speed value to a "
                     "peak at v_m (Savkoor's bell); a dip is not this law")]
        return []


@FRICTION_LAWS.register("huemer")
class Huemer(Law):
    """Huemer's rubber friction, zero at zero speed and rising through a rational law in v.

    ``mu = (alpha*p**(n-1) + beta) / (a + b/v**(1/m) + c/v**(2/m))`` with p in N/mm^2 and v in
    mm/s as identified on the linear friction tester (seed 000, eq. 10, Table 5); the kernel
    converts from SI. With mu(0) = 0 a brush never sticks: it creeps.
    """

    code = HUEMER
    source = _HUEMER_SOURCE
    parameters = tuple(
        Parameter(name, "1", -100.0, 100.0, f"Huemer coefficient {name} (paper units)",
                  _HUEMER_SOURCE)
        for name in ("a", "b", "c", "n", "m", "alpha", "beta")
    )


@FRICTION_LAWS.register("coulomb")
class Coulomb(Law):
    """Constant friction with a static and a sliding coefficient (Coulomb-Amontons)."""

    code = COULOMB
    source = "Coulomb friction; seeds 001 and 003, and the analytic brush model"
    parameters = (
        Parameter("mu_s", "1", 0.0, 3.0, "static friction coefficient", source),
        Parameter("mu_d", "1", 0.0, 3.0, "sliding friction coefficient", source),
    )


def friction_curve(choice: LawChoice, pressure: float, sliding_speed: np.ndarray) -> np.ndarray:
    """Friction coefficient of a chosen law over sliding speeds, for plots and checks.

    Parameters
    ----------
    choice
        Friction law and its parameters.
    pressure
        Contact pressure [Pa].
    sliding_speed
        Sliding speeds [m/s].

    Returns
    -------
    numpy.ndarray
        ``mu_d`` at each speed [-]; at zero speed the static coefficient.
    """
    # the kernels, and numba with them, are imported where a coefficient is evaluated: reading
    # and checking a tyre (`parrt check`, `parrt list`) needs only the registry
    from parrt.kernels.friction import friction_coefficient, static_friction

    law = FRICTION_LAWS.get(choice.name)
    params = law.pack(choice.values)
    speeds = np.asarray(sliding_speed, dtype=float)
    out = np.empty_like(speeds)
    for index, speed in np.ndenumerate(speeds):
        out[index] = (static_friction(law.code, params, pressure) if speed <= 0.0
                      else friction_coefficient(law.code, params, pressure, speed)[0])
    return out
