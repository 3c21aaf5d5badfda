"""The reference 195/65 R15 tyre: its documented figures (docs/tyre.md, Reference tyre, from
``python benchmarks/tyre_verification.py``), pinned to tolerances a regression would cross, and
separately the envelopes a tyre engineer knows (DESIGN 5.1)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from parrt.kernels import N_STRUCTURE, RING_Z
from parrt.model import TyreModel
from parrt.rig import RigCondition, steady_state, step_response

SPEED = 20.0
FZ = 4500.0
# docs/tyre.md, Reference tyre (4500 N, 20 m/s), and the relative tolerance each is pinned to:
# a few per cent of the figure, or the last digit quoted where that is wider
DOCUMENTED = {
    "vertical_stiffness": (215e3, 0.005),  # N/m
    "cornering_stiffness": (85.7e3, 0.01),  # N/rad, -Fy / alpha at 0.25 deg
    "peak_lateral_friction": (1.17, 0.01),  # max -Fy / Fz over 0.25-15 deg
    "lateral_relaxation_length": (0.522, 0.01),  # m, 63.2 % of a 1 deg step
    "trail_small_slip": (23e-3, 0.04),  # m, -Mz / Fy at 0.25 deg
    "camber_stiffness": (0.98, 0.02),  # N/N/rad, at 1 deg
}


def pinned(name: str, value: float) -> None:
    documented, tolerance = DOCUMENTED[name]
    assert value == pytest.approx(documented, rel=tolerance), (
        f"{name} = {value:.5g} against the documented {documented:.5g} (docs/tyre.md): "
        "re-measure and update the docs if the model changed on purpose")


@pytest.fixture(scope="module")
def model(reference_tyre) -> TyreModel:
    return TyreModel(reference_tyre)


@pytest.fixture(scope="module")
def side_slip_sweep(model):
    angles = np.radians([0.25, 1.0, 2.0, 4.0, 6.0, 10.0, 15.0])
    results, state = [], None
    for angle in angles:
        result = steady_state(model, RigCondition(SPEED, angle, 0.0, 0.0, FZ), state=state)
        state = result.state
        results.append(result)
    return angles, results


def test_vertical_stiffness_is_the_deflection_of_the_loaded_tyre(model, reference_tyre):
    """The quoted vertical stiffness is the load over what the model deflects under it: the
    ring on its sidewall (structure, static) plus the crown's approach into the footprint
    (foundation solve), at the reference load."""
    fz = reference_tyre["reference_load"]
    force = np.zeros(N_STRUCTURE)
    force[RING_Z] = fz
    ring = model.structure(fz, 0.0).static_deflection(force)[RING_Z]
    crown = model.footprint(fz).penetration
    assert model.vertical_stiffness() == pytest.approx(fz / (ring + crown), rel=1e-9)
    pinned("vertical_stiffness", fz / (ring + crown))


def test_vertical_stiffness_in_envelope(model):
    assert 180e3 <= model.vertical_stiffness() <= 250e3


def test_side_slip_figures_are_the_documented_ones(side_slip_sweep):
    angles, results = side_slip_sweep
    pinned("cornering_stiffness", -results[0].fy / angles[0])
    pinned("peak_lateral_friction", max(-r.fy for r in results) / FZ)
    pinned("trail_small_slip", -results[0].mz / results[0].fy)
    # 1.4 mm at 15 deg, to the 0.1 mm quoted
    assert -results[-1].mz / results[-1].fy == pytest.approx(1.4e-3, abs=0.15e-3)


def test_cornering_stiffness_in_envelope(side_slip_sweep):
    angles, results = side_slip_sweep
    stiffness = -results[0].fy / angles[0]
    assert 50e3 <= stiffness <= 90e3


def test_peak_lateral_friction_in_envelope(side_slip_sweep):
    _, results = side_slip_sweep
    peak = max(-r.fy for r in results) / FZ
    assert 1.0 <= peak <= 1.2


def test_pneumatic_trail_falls_as_slip_grows(side_slip_sweep):
    _, results = side_slip_sweep
    trail = np.array([-r.mz / r.fy for r in results])
    assert trail[0] > 0.0
    assert np.all(np.diff(trail) < 0.0)


def test_positive_slip_angle_gives_negative_lateral_force_iso(side_slip_sweep):
    _, results = side_slip_sweep
    assert all(r.fy < 0.0 and r.mz > 0.0 for r in results[:3])


def test_lateral_relaxation_length_in_envelope(model):
    base = RigCondition(SPEED, 0.0, 0.0, 0.0, FZ)
    stepped = RigCondition(SPEED, math.radians(1.0), 0.0, 0.0, FZ)
    length, run, final = step_response(model, base, stepped, duration=0.25)
    assert 0.3 <= length <= 0.6
    pinned("lateral_relaxation_length", length)
    # the response settles on the steady value the steady solver finds
    assert run.wheel_forces()[1][-200:].mean() == pytest.approx(final, rel=0.005)


def test_camber_stiffness_that_of_a_radial_tyre(model):
    """With the camber reduction factor the camber thrust is about 1 N per N per rad (radial
    passenger tyres 0.6-1.4), not the 3.4 of the full rigid-disc camber spin; ISO: a positive
    inclination pushes towards -y."""
    camber = math.radians(1.0)
    result = steady_state(model, RigCondition(SPEED, 0.0, 0.0, camber, FZ))
    assert result.fy < 0.0
    assert 0.6 <= -result.fy / (FZ * camber) <= 1.4
    pinned("camber_stiffness", -result.fy / (FZ * camber))


def test_camber_reduction_scales_the_camber_spin(reference_tyre):
    """Rigid carcass, small camber, no slip: the brushes stick but for a few at the trailing
    edge, so the camber thrust is linear in the camber spin and the factor scales it; the
    rigid-disc path (no reduction) gives brush theory's order of magnitude, about 2 N/N/rad."""
    camber = math.radians(0.5)
    condition = RigCondition(SPEED, 0.0, 0.0, camber, FZ)
    thrust = {}
    for reduction in (0.0, 0.6):
        model = TyreModel(reference_tyre.replace(camber_reduction=reduction))
        result = steady_state(model, condition, rigid=True)
        assert result.sliding_fraction < 0.05
        thrust[reduction] = result.fy
    assert thrust[0.6] / thrust[0.0] == pytest.approx(0.4, rel=0.01)
    assert 1.6 <= -thrust[0.0] / (FZ * camber) <= 2.6
