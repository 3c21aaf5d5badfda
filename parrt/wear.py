"""Wear laws of the tread: the ``wear`` slot.

Each entry turns a brush's frictional power, normal force and sliding speed into lost mass
(:func:`parrt.kernels.wear_mass_increment`). Wear depth follows from mass as
``h = m / (rho A_cell)`` with the brush's rubber area, so worn volume times density equals lost
mass by construction.
"""

from __future__ import annotations

from parrt.laws import Law
from parrt.parameters import PAPER_002, Parameter
from parrt.registry import Registry

WEAR_LAWS: Registry[type[Law]] = Registry("wear law")

_SEED_000 = "seed 000 (energy-rate wear of tread rubber), eqs. 13, 16-17 and Table 6"
_POWER_LAW = PAPER_002 + ", eqs. 5-6"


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

    code = 0
    source = "switch"


@WEAR_LAWS.register("power_law")
class PowerLaw(Law):
    """Local power law: mass per covered area ``k_1 w**k_2`` of the frictional power density w.

    The covered area is read as the lab normalises it (mass over travelled distance times
    width): each row of the patch covers the road at the patch's travel speed, shared among the
    brushes in contact in that row, so a brush covers ``dx * V / l_row`` per second. A brush's
    wear then depends on its row's contact length as well as on its own state.
    """

    code = 1
    source = _POWER_LAW
    parameters = _power_law_parameters()


@WEAR_LAWS.register("power_law_sliding")
class PowerLawSliding(Law):
    """Local power law with eq. 6 of seed 002 read literally: covered length is sliding speed x dt.

    Every brush of a row counts its own strip of road as covered, so the wear grows as one over
    the circumferential pitch (``benchmarks/wear_law_readings.py``): its constants belong to a
    grid.
    """

    code = 2
    source = _POWER_LAW + " (v_x read as the sliding speed)"
    parameters = _power_law_parameters()


@WEAR_LAWS.register("energy_rate")
class EnergyRate(Law):
    """Volume wear rate per area ``k_w q**a_w`` of the frictional power density q (seed 000).

    A power law in w per unit of rubber area and time (seed 002's eq. 5 taken at a fixed lab
    contact time): each brush's wear depends on its own state only, and the sum over the grid
    converges. The reference tyre's law.
    """

    code = 3
    source = _SEED_000
    parameters = (
        Parameter("k_w", "m s-1 (W m-2)-a_w", 0.0, 1.0, "wear-rate intensity", _SEED_000),
        Parameter("a_w", "1", 0.1, 5.0, "wear-rate exponent", _SEED_000),
    )


@WEAR_LAWS.register("energy_rate_evolution")
class EnergyRateEvolution(Law):
    """Energy-rate wear times the evolution factor f_w, which grows from 0 as a brush
    accumulates frictional energy in one pass: ``f_w = tanh(E_f 0.5 ln((2-p_w)/p_w) / E_w0)``.
    """

    code = 4
    source = _SEED_000
    parameters = (
        *EnergyRate.parameters,
        Parameter("E_w0", "J m-2", 1e-3, 1e9, "frictional energy per area at which f_w = 1-p_w",
                  _SEED_000),
        Parameter("p_w", "1", 1e-6, 0.999, "evolution shape parameter", _SEED_000),
    )


@WEAR_LAWS.register("archard")
class Archard(Law):
    """Archard wear: depth rate ``k p v_s`` of the local pressure and sliding speed."""

    code = 5
    source = "Archard; seeds 001 and 003 (dh/dt = k p v_s)"
    parameters = (Parameter("k", "Pa-1", 0.0, 1e-6, "dimensional Archard coefficient", source),)
