"""Grid convergence of the wear rate at the calm operating point (docs/tyre.md, Small slip).

At 0.5 deg slip angle and 0.3 % drive slip the brushes slide only in the last millimetres of
the patch, where the pressure falls to zero. Two checks:

* independent brushes: the grid sequence reaches the continuum limit of one tip ODE per row
  integrated by scipy (:mod:`tests.reference.brush_continuum`), which owes nothing to the
  kernel's steps, edge bands or exit detection;
* coupled brushes: the neighbour springs stand for the tread between elements, so their ratio
  to an element's stiffness grows as the grid is refined (:func:`parrt.grid.coupling_ratios`);
  the sequence then converges at first order in the pitch (successive differences halve) to a
  limit that keeps the coupling, whereas a fixed ratio tends to independent brushes.

Rigid carcass and few rows keep each run short; the step is refined with the pitch (16 steps
per pitch), so the sequences measure the grid's error, not the step's.
"""

import math

import pytest

from parrt.model import TyreModel
from parrt.rig import RigCondition, steady_state, time_step
from tests.reference.brush_continuum import independent_brush_limit

CALM = RigCondition(20.0, math.radians(0.5), 0.003, 0.0, 4500.0)


def calm_run(tyre, pitch: float, rows: int, steps_per_pitch: int):
    model = TyreModel(tyre.replace(circumferential_pitch=pitch, lateral_rows=rows))
    return steady_state(model, CALM, dt=time_step(model, CALM, steps_per_pitch), rigid=True)


@pytest.fixture(scope="module")
def independent(reference_tyre):
    return reference_tyre.replace(neighbour_coupling=0.0)


@pytest.fixture(scope="module")
def independent_wear(independent):
    """Continuum wear rate of independent brushes on the 4-row grid [kg/s]."""
    return independent_brush_limit(TyreModel(independent.replace(lateral_rows=4)), CALM)[1]


def test_independent_brushes_reach_the_continuum_pass(independent):
    limit_power, limit_wear = independent_brush_limit(
        TyreModel(independent.replace(lateral_rows=2)), CALM)
    for pitch in (0.005, 0.00125):
        run = calm_run(independent, pitch, 2, 8)
        # the former grid drift was 8 % per halving; the brushes themselves are exact
        assert run.wear_rate == pytest.approx(limit_wear, rel=3e-3), pitch
        assert run.friction_power == pytest.approx(limit_power, rel=3e-3), pitch


def test_coupled_tread_converges_at_first_order(reference_tyre, independent_wear):
    pitches = (0.005, 0.0025, 0.00125, 0.000625)
    wear = [calm_run(reference_tyre, p, 4, 16).wear_rate for p in pitches]
    differences = [b - a for a, b in zip(wear[:-1], wear[1:], strict=True)]
    # first order: each halving of the pitch halves the change
    for before, after in zip(differences[:-1], differences[1:], strict=True):
        assert 0.35 < after / before < 0.7
    # Richardson's limit of a first-order sequence
    limit = 2.0 * wear[-1] - wear[-2]
    # the reference 5 mm pitch overstates the step-converged limit by about 5 %
    assert 0.03 < wear[0] / limit - 1.0 < 0.07
    # the coupling survives the refinement: the limit lies well above independent brushes'
    assert limit / independent_wear - 1.0 > 0.04


def test_a_fixed_coupling_ratio_tends_to_independent_brushes(reference_tyre, independent_wear):
    # the former definition: 5 % of the element's stiffness around on every grid
    fixed = [calm_run(reference_tyre.replace(coupling_pitch=p), p, 4, 16).wear_rate
             for p in (0.005, 0.000625)]
    assert fixed[0] / independent_wear - 1.0 > 0.1
    assert abs(fixed[1] / independent_wear - 1.0) < 0.01


def test_row_refinement_keeps_the_lateral_coupling(reference_tyre):
    coarse, fine = (calm_run(reference_tyre, 0.0025, rows, 8).wear_rate for rows in (10, 40))
    assert abs(fine / coarse - 1.0) < 3e-3
