"""Wear laws of the tread: the ``wear`` slot.

Each entry turns a brush's frictional power, normal force and sliding speed into lost mass
(:func:`parrt.kernels.wear.wear_mass_increment`; the codes are declared in
:mod:`parrt.law_codes`). The worn depth of the rubber follows from mass as
``h = m / (rho A_cell)`` with the brush's rubber area (:func:`wearmaps.maps.rubber_depth`).
"""

from __future__ import annotations

from parrt.law_codes import (
    ARCHARD,
    ENERGY_RATE,
    ENERGY_RATE_EVOLUTION,
    NO_WEAR,
    POWER_LAW,
    POWER_LAW_SLIDING_DISTANCE,
)
from parrt.laws import Law
from parrt.sources import PAPER_002
from toolbox.parameter import Parameter
from toolbox.registry import Registry

WEAR_LAWS: Registry[type[Law]] = Registry("wear law")

_SEED_000 = "seed 000 (energy-rate wear of tread rubber), eqs. 13, 16-17 and Table 6"
_POWER_LAW = PAPER_002 + ", eqs. 5-6"


#: Frictional power density at which wear constants are compared with measured ones [W m-2]:
#: 0.3 MPa of shear sliding at 0.3 m/s, the order of a tyre's sliding zone in a curve.
REFERENCE_POWER_DENSITY = 1.0e5
#: How far a wear rate may lie from the measured one at that power density: tread compounds
#: and road surfaces span about a decade each in abrasion (Grosch), so two decades either way.
WEAR_BAND = 100.0
#: Seed 000's Table 6 (k_w = 7.783e-5 mm2/N with w in N/(mm s), a_w = 1.1017) in SI.
SEED_000_RATE = {"k_w": 3.855e-11, "a_w": 1.1017}
#: Seed 002's law with the constants that give the calm-point wear of seed 000's (docs/tyre.md).
SEED_002_MASS = {"k_1": 1.5e-10, "k_2": 1.25}


def _band_problem(name: str, law: str, value: float, measured: float, unit: str
                  ) -> list[tuple[str, str, str]]:
    if measured / WEAR_BAND <= value <= measured * WEAR_BAND:
        return []
    return [(name, f"{law} gives {value:.3g} {unit} at {REFERENCE_POWER_DENSITY:g} W/m2 of "
             f"frictional power density, {value / measured:.3g} times the measured "
             f"{measured:.3g}", f"a rate within {WEAR_BAND:g} times the measured one either "
             "way (tread compounds and roads span about two decades); `wear: {model: none}` "
             "turns wear off")]


def _power_law_parameters() -> tuple[Parameter, ...]:
    return (
        Parameter("k_1", "kg m-2 (W m-2)-k_2", 0.0, 1.0,
                  "wear constant: mass per covered area at unit frictional power density",
                  _POWER_LAW),
        Parameter("k_2", "1", 0.1, 5.0, "wear exponent on frictional power density",
                  _POWER_LAW),
    )


@WEAR_LAWS.register("none")
class NoWear(Law):
    """No wear: the tread loses no mass."""

    code = NO_WEAR
    source = "switch"


@WEAR_LAWS.register("power_law")
class PowerLaw(Law):
    """Local power law: mass per covered area ``k_1 w**k_2`` of the frictional power density w.

    The covered area is read as the lab normalises it (mass over travelled distance times
    width): each row of the patch covers the road at the patch's travel speed, shared among the
    brushes in contact in that row, so a brush covers ``dx * V / l_row`` per second. A brush's
    wear then depends on its row's contact length as well as on its own state.
    """

    code = POWER_LAW
    source = _POWER_LAW
    parameters = _power_law_parameters()

    @classmethod
    def relation_problems(cls, values) -> list[tuple[str, str, str]]:
        def mass(v):
            return v["k_1"] * REFERENCE_POWER_DENSITY ** v["k_2"]

        return _band_problem("k_1", "k_1 w**k_2", mass(values), mass(SEED_002_MASS), "kg/m2")


@WEAR_LAWS.register("power_law_sliding_distance")
class PowerLawSlidingDistance(PowerLaw):
    """Local power law over a covered area of the brush's width times the distance it slides.

    Eq. 6 of seed 002 with the magnitude of the sliding speed where the paper writes its
    longitudinal component ``v_x``: taken literally, ``v_x`` would give no wear in pure
    cornering, where the tread slides sideways. Every brush of a row counts its own strip of
    road as covered, so the wear grows as one over the circumferential pitch
    (``benchmarks/wear_law_readings.py``): its constants belong to a grid.
    """

    code = POWER_LAW_SLIDING_DISTANCE
    source = _POWER_LAW + " (sliding speed magnitude in place of v_x)"


@WEAR_LAWS.register("energy_rate")
class EnergyRate(Law):
    """Volume wear rate per area ``k_w q**a_w`` of the frictional power density q (seed 000).

    A power law in w per unit of rubber area and time (seed 002's eq. 5 taken at a fixed lab
    contact time): each brush's wear depends on its own state only, and the sum over the grid
    converges. The reference tyre's law.
    """

    code = ENERGY_RATE
    source = _SEED_000
    parameters = (
        Parameter("k_w", "m s-1 (W m-2)-a_w", 0.0, 1.0, "wear-rate intensity", _SEED_000),
        Parameter("a_w", "1", 0.1, 5.0, "wear-rate exponent", _SEED_000),
    )

    @classmethod
    def relation_problems(cls, values) -> list[tuple[str, str, str]]:
        def rate(v):
            return v["k_w"] * REFERENCE_POWER_DENSITY ** v["a_w"]

        return _band_problem("k_w", "k_w w**a_w", rate(values), rate(SEED_000_RATE), "m/s")


@WEAR_LAWS.register("energy_rate_evolution")
class EnergyRateEvolution(Law):
    """Energy-rate wear times the evolution factor f_w, which grows from 0 as a brush
    accumulates frictional energy in one pass (eqs. 16-17 of seed 000).

    Seed 000 evaluates ``f_w = tanh(E_f 0.5 ln((2-p_w)/p_w) / E_w0)`` per contact node of its FE
    mesh, ``E_f`` [J] being the frictional energy the node has dissipated since it entered the
    contact and ``E_w0`` an energy (Table 6: 2.879 N mm). Its nodal contact area is not stated.
    A brush compares its own pass energy per rubber area with the same energy per area of the
    seed's node, ``E_w0 / A_node``:
    ``f_w = tanh(E_f / A * A_node * 0.5 ln((2-p_w)/p_w) / E_w0)``, so the factor does not change
    when the pitch does. ``A_node`` is the reference nodal area; docs/tyre.md (Wear) derives
    the range Table 4's short-distance tests allow, 0.23 to 13 mm2, and the 2 mm2 taken.
    """

    code = ENERGY_RATE_EVOLUTION
    source = _SEED_000
    parameters = (
        *EnergyRate.parameters,
        Parameter("E_w0", "J", 1e-9, 1e3,
                  "frictional energy of one contact node at which f_w = 1-p_w", _SEED_000),
        Parameter("A_node", "m2", 1e-9, 1e-3,
                  "nodal contact area E_w0 refers to (not stated in seed 000; docs/tyre.md)",
                  _SEED_000 + " and Table 4 (short-distance tests)"),
        Parameter("p_w", "1", 1e-6, 0.999, "evolution shape parameter", _SEED_000),
    )


@WEAR_LAWS.register("archard")
class Archard(Law):
    """Archard wear: depth rate ``k p v_s`` of the local pressure and sliding speed."""

    code = ARCHARD
    source = "Archard; seeds 001 and 003 (dh/dt = k p v_s)"
    # from a thermoplastic on steel (seed 003: 4.78e-15) to rubber on an abrasive surface
    # (seed 000's constants near a_w = 1: about 4e-11)
    parameters = (Parameter("k", "Pa-1", 1e-18, 1e-9, "dimensional Archard coefficient, "
                            "polymers on steel to rubber on abrasive surfaces", source),)


# seed 000's evolution parameters in SI (Table 6: E_w0 = 2.879 N mm, p_w = 0.03) with the
# reference nodal area: the geometric middle (1.75 mm2, rounded) of the 0.23-13 mm2 that its
# short-distance segment tests allow (Table 4; docs/tyre.md, Wear;
# benchmarks/evolution_factor.py)
SEED_000_EVOLUTION = {"E_w0": 2.879e-3, "A_node": 2e-6, "p_w": 0.03}
