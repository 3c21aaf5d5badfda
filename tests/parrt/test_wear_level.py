"""The absolute wear level and the evolution factor against hand calculations.

A block of tread sliding at a known pressure and speed is the one case where the wear law can
be integrated by hand: the reference tyre, rigid, on a uniform footprint, with Coulomb friction
and the wheel nearly locked (10 % of the travel speed left as rolling), so that every brush
slides over the whole patch at the slip speed after a stick phase of a few microseconds. Then
each brush of rubber area ``A`` dissipates ``mu p v_s A`` with ``p = F_z / (land_ratio W L)``
the pressure on the rubber, and loses ``rho A k_w (mu p v_s)**a_w`` per second (seed 000,
eq. 13); the brushes in contact cover the rubber area ``F_z / p``. With seed 000's evolution
factor (eqs. 16-17) the brush that has been in contact for ``t`` has dissipated
``mu p v_s t`` per area, and the patch's mean factor is ``ln(cosh X) / X`` with
``X = 0.5 ln((2 - p_w)/p_w) (A_node / E_w0) mu p v_s T``, ``T = L / V_rolling``.
Each is run at two circumferential pitches: a local law's level must not depend on the grid.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from parrt import kernels
from parrt.model import TyreModel
from parrt.rig import RigCondition, steady_state
from parrt.wear import SEED_000_EVOLUTION, WEAR_LAWS

MU = 1.0
FZ = 3000.0  # N
SPEED = 10.0  # m/s, hub over the road
SLIP_RATIO = -0.9  # the belt rolls at 1 m/s: the tread slides at 9 m/s
HALF_LENGTH = 0.05  # m
# seed 000, Table 6, converted here by hand: k_w = 7.783e-5 mm2/N with the power density in
# N/(mm s) and the depth rate in mm/s, i.e. 7.783e-5 * 1e-3 * (1e-3)**a_w in SI
A_W = 1.1017
K_W = 7.783e-5 * 1e-3 * 1e-3 ** A_W  # m s-1 (W m-2)-a_w
E_W0 = 2.879 * 1e-3  # 2.879 N mm = 2.879e-3 N m = 2.879e-3 J, an energy
P_W = 0.03
PITCHES = (0.01, 0.005)  # m


def block(tyre, wear: str, **values: float):
    """The reference tyre as a sliding block: uniform pressure, Coulomb friction."""
    return (tyre.replace(neighbour_coupling=0.0)
            .with_law("friction", "coulomb", mu_s=MU, mu_d=MU)
            .with_law("footprint", "uniform", half_length=HALF_LENGTH)
            .with_law("wear", wear, k_w=K_W, a_w=A_W, **values))


def rubber_pressure(tyre) -> float:
    """Pressure on the rubber of the blocks [Pa], from the tyre's inputs."""
    values = tyre.values
    return FZ / (values["land_ratio"] * values["tread_width"] * 2.0 * HALF_LENGTH)


def sliding_wear_per_metre(tyre, wear: str, pitch: float, **values: float) -> float:
    """Mass lost per metre of sliding [kg/m] by the block on the rig."""
    model = TyreModel(block(tyre, wear, **values), pitch=pitch)
    run = steady_state(model, RigCondition(SPEED, 0.0, SLIP_RATIO, 0.0, FZ), rigid=True)
    return run.wear_rate / (abs(SLIP_RATIO) * SPEED)


def test_seed_000_constants_in_si():
    """The package's seed-000 evolution energy is Table 6's 2.879 N mm, in joules."""
    assert SEED_000_EVOLUTION["E_w0"] == pytest.approx(E_W0, rel=1e-12)
    assert SEED_000_EVOLUTION["p_w"] == P_W
    law = WEAR_LAWS.get("energy_rate_evolution")
    units = {parameter.name: parameter.unit for parameter in law.parameters}
    assert units["E_w0"] == "J" and units["A_node"] == "m2"


@pytest.mark.parametrize("area", [2.0e-5, 1.0e-5])  # a brush, and the brush of half the pitch
def test_evolution_factor_of_one_brush(area):
    """f_w of a brush sliding at known shear and speed for a known time, by hand, the same
    for a brush of half the area (pitch halved)."""
    shear, sliding_speed, elapsed, dt, rho = 3.0e5, 2.0, 0.5e-3, 1.0e-5, 1150.0
    node_area = SEED_000_EVOLUTION["A_node"]
    power = shear * area * sliding_speed
    energy = power * elapsed
    law = WEAR_LAWS.get("energy_rate_evolution")
    params = law.pack({"k_w": K_W, "a_w": A_W, **SEED_000_EVOLUTION})
    mass = kernels.wear_mass_increment(law.code, params, power, 0.0, area, 0.0, sliding_speed,
                                       0.0, energy, rho, dt)
    # by hand: the energy per area this brush has dissipated, shear x sliding distance, against
    # seed 000's node energy over its nodal area
    per_area = shear * sliding_speed * elapsed  # J/m2
    factor = math.tanh(per_area * 0.5 * math.log((2.0 - P_W) / P_W) / (E_W0 / node_area))
    plain = rho * area * K_W * (shear * sliding_speed) ** A_W * dt
    assert 0.2 < factor < 0.9  # in the ramp, where a wrong unit shows
    assert mass == pytest.approx(plain * factor, rel=1e-12)


def test_block_wear_per_metre_by_hand(reference_tyre):
    """Energy-rate wear of a sliding block per metre of sliding, from k_w, a_w, mu, p, v."""
    pressure = rubber_pressure(reference_tyre)
    sliding_speed = abs(SLIP_RATIO) * SPEED
    contact_area = FZ / pressure  # rubber area in contact [m2]
    by_hand = (reference_tyre.values["rho"] * K_W * (MU * pressure * sliding_speed) ** A_W
               * contact_area / sliding_speed)
    measured = [sliding_wear_per_metre(reference_tyre, "energy_rate", pitch)
                for pitch in PITCHES]
    # 0.5 %: the stick phase at entry and the footprint's 1 mm edge ramps (0.13 % measured)
    np.testing.assert_allclose(measured, by_hand, rtol=5e-3)
    assert measured[1] == pytest.approx(measured[0], rel=1e-3)


def test_evolution_factor_over_the_patch_by_hand(reference_tyre):
    """The block's wear with seed 000's evolution factor: the mean of tanh over a pass, the
    same at both pitches."""
    pressure = rubber_pressure(reference_tyre)
    sliding_speed = abs(SLIP_RATIO) * SPEED
    contact_time = 2.0 * HALF_LENGTH / ((1.0 + SLIP_RATIO) * SPEED)
    # a nodal area that puts the ramp inside this patch (X ~ 2), so that f_w matters
    node_area = 1.0e-8
    x = (0.5 * math.log((2.0 - P_W) / P_W) * node_area / E_W0 * MU * pressure * sliding_speed
         * contact_time)
    assert 1.0 < x < 4.0
    mean_factor = math.log(math.cosh(x)) / x
    plain = (reference_tyre.values["rho"] * K_W * (MU * pressure * sliding_speed) ** A_W
             * (FZ / pressure) / sliding_speed)
    measured = [sliding_wear_per_metre(reference_tyre, "energy_rate_evolution", pitch,
                                       E_w0=E_W0, A_node=node_area, p_w=P_W)
                for pitch in PITCHES]
    np.testing.assert_allclose(measured, plain * mean_factor, rtol=5e-3)
    assert measured[1] == pytest.approx(measured[0], rel=1e-3)
