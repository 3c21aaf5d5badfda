"""The steady column march (:mod:`parrt.kernels.column`, :class:`parrt.rig.ColumnMarch`).

Against its numpy twin (``tests/reference/column_numpy.py``) for coupled and independent
brushes and the sub-stepped trailing band; and against the physics it stands for: at a steady
state with the structure frozen, the window's totals averaged over whole pitch periods are one
column's passage summed, so the rig's steady states found by the column march equal those the
full window's march finds (:func:`parrt.rig.steady_state` with ``method="march"``, an
independent integration of every brush) to the march's own convergence, and the brush field
it leaves is the one the full march settles to.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from parrt import kernels, stepper
from parrt.model import TyreModel
from parrt.rig import ColumnMarch, RigCondition, simulate, steady_state
from tests.parrt.twin_cases import FZ, SPEED, compare_totals, small_model
from tests.reference import column_numpy

TWIN_CASES = [("savkoor", "energy_rate", None), ("savkoor", "power_law", 0.0),
              ("huemer", "archard", None), ("coulomb", "power_law", 0.3)]


@pytest.mark.parametrize(("friction", "wear", "coupling"), TWIN_CASES)
@pytest.mark.parametrize("band_substeps", [1, 4])
def test_march_column_twin(tyre, friction, wear, coupling, band_substeps):
    """march_column against the twin: two marches (the second on the first's record), at 3 deg,
    5 % slip and 2 deg camber with the plate yawed."""
    model = small_model(tyre, friction, wear, coupling)
    condition = RigCondition(SPEED, math.radians(3.0), 0.05, math.radians(2.0), FZ)
    radius = model.rolling_radius(FZ)
    # two steps a pitch (the coarse grid's own step would be capped at stepper.MAX_STEP)
    dt = radius * 2.0 * math.pi / model.grid.n_theta / (2.0 * condition.spin(radius) * radius)
    march = ColumnMarch(model, condition, dt)
    assert march.applies()
    footprint = model.footprint(FZ, 0.0349)
    layer = list(stepper.layer_arguments(model, footprint, model.factor_grid(footprint), 1.0,
                                         march.radius, march.spin * march.radius * march.dt))
    layer[10] = band_substeps
    n_steps = 40
    stages = band_substeps if model.coupling.any() and band_substeps > 1 else 1
    shape = (n_steps + 1, stages, model.grid.n_y)
    hub_vx, hub_vy = condition.hub_velocity
    results = []
    for kernel in (kernels.march_column, column_numpy.march_column):
        record = (np.zeros((*shape, 4)), np.zeros(shape, dtype=np.int8))
        known = False
        out = []
        for _ in range(2):
            history = (np.zeros((*shape, 4)), np.zeros(shape, dtype=np.int8))
            energy = np.zeros((n_steps + 1, model.grid.n_y))
            totals = np.zeros(kernels.N_TOTALS)
            kernel(n_steps, march.steps_per_pitch, march.dt, 0.09, march.pitch_length,
                   history[0], history[1], energy, record[0], record[1], known, *layer,
                   march.radius, hub_vx, hub_vy, march.spin,
                   model.camber_yaw_rate(march.spin, 0.0349), 0.004, totals)
            out.append((history, energy, totals))
            record, known = history, True
        results.append(out)
    context = f"{friction}/{wear}, coupling {coupling}, band {band_substeps}"
    for (h_k, e_k, t_k), (h_t, e_t, t_t) in zip(*results, strict=True):
        compare_totals(t_k, t_t, context)
        np.testing.assert_array_equal(h_k[1], h_t[1], err_msg=context)
        scale = max(np.abs(h_k[0]).max(), 1e-300)
        np.testing.assert_allclose(h_k[0] / scale, h_t[0] / scale, rtol=1e-9, atol=1e-12,
                                   err_msg=context)
        np.testing.assert_allclose(e_k, e_t, rtol=1e-9, atol=1e-12 * max(e_k.max(), 1e-300))
    # not vacuous: the column entered the patch, slid and left it
    flags = results[0][-1][0][1][:, 0]
    assert flags.any() and not flags[-1].any()
    assert results[0][-1][2][kernels.TOTAL_SLIDING] > 0.0


@pytest.fixture(scope="module")
def reference(tyre) -> TyreModel:
    return TyreModel(tyre)


RIG_SPEED = 20.0  # m/s: the test rig's (testrig.TableGrid), two steps a pitch uncapped
CONDITIONS = [(1.0, 0.0, 0.0, 4500.0), (5.0, 0.0, 0.0, 4500.0), (0.0, 0.08, 0.0, 4500.0),
              (3.0, -0.04, 4.0, 3000.0), (12.0, 0.3, -4.0, 7500.0)]


@pytest.mark.parametrize(("alpha_deg", "kappa", "camber_deg", "fz"), CONDITIONS)
def test_column_equals_full_march(reference, alpha_deg, kappa, camber_deg, fz):
    """The reference tyre's steady states (structure iterated) by both methods: forces within
    1e-7 of the load, moments within 1e-7 of load times 0.1 m (the column march's own
    tolerance, ``MARCH_TOLERANCE``, shrunk fiftyfold by its last march), powers and the wear
    rate within 1e-6."""
    condition = RigCondition(RIG_SPEED, math.radians(alpha_deg), kappa,
                             math.radians(camber_deg), fz)
    assert ColumnMarch(reference, condition, stepper.step_size(
        reference, fz, condition.spin(reference.rolling_radius(fz)))).applies()
    column = steady_state(reference, condition, method="column")
    march = steady_state(reference, condition, method="march")
    assert column.converged and march.converged
    for name in ("fx", "fy"):
        assert abs(getattr(column, name) - getattr(march, name)) <= 1e-7 * fz, name
    assert abs(column.mz - march.mz) <= 1e-7 * 0.1 * fz
    for name in ("friction_power", "wear_rate", "input_power"):
        assert getattr(column, name) == pytest.approx(getattr(march, name), rel=1e-6), name


def test_column_field_is_steady(reference):
    """The brush field the column march leaves is the steady one: a transient run of the
    frozen structure from it keeps the same forces from its very first steps (within the
    pitch-period ripple), where an undeformed tyre would take a patch transit to build them."""
    condition = RigCondition(RIG_SPEED, math.radians(2.0), 0.02, 0.0, 4500.0)
    result = steady_state(reference, condition, rigid=True)
    run = simulate(reference, condition, 0.002, state=result.state.copy(), rigid=True)
    fy = run.totals[:, kernels.TOTAL_FY]
    ripple = 0.01 * abs(result.fy)
    assert np.all(np.abs(fy - result.fy) < ripple)
