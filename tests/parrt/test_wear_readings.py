"""How a brush's covered area is counted decides whether the wear converges with the grid
(docs/tyre.md, Wear): per unit of rubber area it does, each brush's width times its sliding
distance (eq. 6 of seed 002 with the sliding speed's magnitude for v_x) does not."""

import math

import pytest

from parrt.model import TyreModel
from parrt.rig import RigCondition, steady_state
from tests.reference.wear_numpy import FORMER_POWER_LAW_CONSTANTS

# 3 deg: the wear comes from the sliding half of the patch, which every pitch here resolves
CORNERING = RigCondition(20.0, math.radians(3.0), 0.0, 0.0, 4500.0)
POWER_LAW = FORMER_POWER_LAW_CONSTANTS


def wear_per_pitch(tyre, law: str, constants: dict) -> list[float]:
    rates = []
    for pitch in (0.01, 0.005):
        model = TyreModel(tyre.replace(circumferential_pitch=pitch, lateral_rows=6)
                          .with_law("wear", law, **constants))
        rates.append(steady_state(model, CORNERING, rigid=True).wear_rate)
    return rates


def test_wear_per_unit_rubber_area_converges_with_the_pitch(reference_tyre):
    assert reference_tyre.wear.name == "energy_rate"
    coarse, fine = wear_per_pitch(reference_tyre, "energy_rate",
                                  dict(reference_tyre.wear.values))
    assert fine / coarse == pytest.approx(1.0, abs=0.03)


def test_the_lab_reading_converges_with_the_pitch(reference_tyre):
    coarse, fine = wear_per_pitch(reference_tyre, "power_law", POWER_LAW)
    assert fine / coarse == pytest.approx(1.0, abs=0.03)


def test_sliding_distance_counts_every_brush_of_a_row_as_covering_its_own_road(reference_tyre):
    # each brush adds its width x sliding distance, and halving the pitch doubles the brushes
    coarse, fine = wear_per_pitch(reference_tyre, "power_law_sliding_distance", POWER_LAW)
    assert fine / coarse == pytest.approx(2.0, rel=0.15)
