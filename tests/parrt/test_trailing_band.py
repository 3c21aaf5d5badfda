"""The trailing band advanced together (`trailing_substeps`): small-slip wear at the default
step converges to that of a much finer step (docs/tyre.md, Small slip)."""

import math

import pytest

from parrt.model import TyreModel
from parrt.rig import RigCondition, steady_state, time_step

# calm driving: half a degree of slip angle and 0.3 % drive slip, where the wear is made in the
# last millimetres of the patch
CALM = RigCondition(20.0, math.radians(0.5), 0.003, 0.0, 4500.0)


@pytest.fixture(scope="module")
def coarse(reference_tyre):
    # with the reference tyre's 5 % coupling on this grid's own elements (coupling_pitch and
    # coupling_rows its own), whose stiff neighbour springs are what the band resolves
    return reference_tyre.replace(circumferential_pitch=0.01, lateral_rows=6,
                                  coupling_pitch=0.01, coupling_rows=6)


def wear(tyre, trailing_substeps: int, steps_per_pitch: int) -> float:
    model = TyreModel(tyre.replace(trailing_substeps=trailing_substeps))
    run = steady_state(model, CALM, dt=time_step(model, CALM, steps_per_pitch), rigid=True)
    return run.wear_rate


def test_small_slip_wear_at_the_default_step_matches_a_fine_step(coarse):
    fine = wear(coarse, 1, 128)
    default = wear(coarse, 1, 2)
    banded = wear(coarse, 8, 2)
    # the brushes stepped with their neighbours held understate it; the band sub-stepped
    # together recovers it
    assert default / fine - 1.0 < -0.02
    assert abs(banded / fine - 1.0) < 0.01


def test_band_sub_steps_converge(coarse):
    fine = wear(coarse, 1, 128)
    errors = [abs(wear(coarse, n, 2) / fine - 1.0) for n in (4, 8, 16)]
    # each doubling of the band's sub-steps at least halves the error, to under a per cent
    assert errors[1] < 0.6 * errors[0] and errors[2] < 0.6 * errors[1] and errors[2] < 0.005
    # and the band changes little once the step itself is fine
    assert abs(wear(coarse, 8, 32) / wear(coarse, 1, 32) - 1.0) < 0.01


def test_independent_brushes_need_no_band(coarse):
    # without neighbour springs nothing couples the band to the rest: the same update
    independent = coarse.replace(neighbour_coupling=0.0)
    assert wear(independent, 8, 2) == wear(independent, 1, 2)
