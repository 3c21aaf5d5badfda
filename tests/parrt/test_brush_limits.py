"""The brush grid against the closed-form brush model (Pacejka, brush model chapter).

Coulomb friction with mu_s = mu_d, rigid carcass, independent brushes, parabolic pressure and a
low speed (0.5 m/s) so brush inertia is negligible: the grid must reproduce the slip stiffnesses
``2 c_p a**2``, the Fy and Mz curves up to full sliding and ``mu Fz`` in full sliding, and its
error must fall as grid and step are refined together.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from parrt import brush_theory
from parrt.model import TyreModel
from parrt.rig import RigCondition, steady_state

SPEED = 0.5  # m/s
FZ = 4500.0  # N
HALF_LENGTH = 0.07  # m
MU = 1.0
ANGLES = np.radians([0.5, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0])


def tread_stiffness(model: TyreModel) -> tuple[float, float]:
    """Brush stiffness per unit patch length c_p [N/m2] and the patch pitch [m]."""
    radius = model.rolling_radius(FZ)
    patch_pitch = radius * 2.0 * math.pi / model.grid.n_theta
    return float(model.grid.stiffness.sum() / patch_pitch), patch_pitch


def run(model: TyreModel, dt: float, slip_angle: float = 0.0, slip_ratio: float = 0.0):
    return steady_state(model, RigCondition(SPEED, slip_angle, slip_ratio, 0.0, FZ), rigid=True,
                        dt=dt)


def curve_errors(model: TyreModel, dt: float) -> tuple[float, float]:
    """Largest Fy and Mz errors over the slip sweep, relative to the analytic peak values."""
    c_p, _ = tread_stiffness(model)
    results = [run(model, dt, angle) for angle in ANGLES]
    fy = np.array([r.fy for r in results])
    mz = np.array([r.mz for r in results])
    fy_exact = brush_theory.lateral_force(ANGLES, FZ, MU, c_p, HALF_LENGTH)
    mz_exact = brush_theory.aligning_moment(ANGLES, FZ, MU, c_p, HALF_LENGTH)
    return (float(np.max(np.abs(fy - fy_exact)) / np.max(np.abs(fy_exact))),
            float(np.max(np.abs(mz - mz_exact)) / np.max(np.abs(mz_exact))))


@pytest.fixture(scope="module")
def model(analytic_tyre) -> TyreModel:
    return TyreModel(analytic_tyre, pitch=0.005, rows=10)


def reference_step(model: TyreModel) -> float:
    _, patch_pitch = tread_stiffness(model)
    return patch_pitch / (8.0 * SPEED)


def test_cornering_stiffness_is_2_cp_a2(model):
    c_p, _ = tread_stiffness(model)
    alpha = math.radians(0.01)
    stiffness = -run(model, reference_step(model), alpha).fy / math.tan(alpha)
    assert stiffness == pytest.approx(brush_theory.slip_stiffness(c_p, HALF_LENGTH), rel=0.02)


def test_longitudinal_slip_stiffness_is_2_cp_a2(model):
    c_p, _ = tread_stiffness(model)
    kappa = 1e-4
    stiffness = run(model, reference_step(model), slip_ratio=kappa).fx / (kappa / (1 + kappa))
    assert stiffness == pytest.approx(brush_theory.slip_stiffness(c_p, HALF_LENGTH), rel=0.02)


def test_force_and_moment_curves_follow_the_brush_model(model):
    fy_error, mz_error = curve_errors(model, reference_step(model))
    assert fy_error < 0.03
    assert mz_error < 0.03


def test_full_sliding_gives_mu_fz(model):
    result = run(model, reference_step(model), math.radians(30.0))
    assert abs(result.fy) == pytest.approx(MU * FZ, rel=0.01)
    assert abs(result.mz) < 0.01 * MU * FZ * HALF_LENGTH


def test_error_falls_as_grid_and_step_are_refined(analytic_tyre):
    """Three grids, step proportional to pitch (docs/tyre.md has the table)."""
    errors = []
    for pitch, rows in ((0.02, 4), (0.01, 8), (0.005, 16)):
        grid_model = TyreModel(analytic_tyre, pitch=pitch, rows=rows)
        errors.append(curve_errors(grid_model, reference_step(grid_model)))
    fy_errors, mz_errors = zip(*errors, strict=True)
    assert fy_errors[0] > fy_errors[1] > fy_errors[2]
    assert mz_errors[0] > mz_errors[1] > mz_errors[2]
    # first order: each halving roughly halves the moment error
    assert mz_errors[1] / mz_errors[0] < 0.7 and mz_errors[2] / mz_errors[1] < 0.7
