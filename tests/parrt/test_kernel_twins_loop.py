"""The structure's Newmark step (:mod:`~parrt.kernels.structure` against ``structure_numpy``)
and the time loop (:mod:`~parrt.kernels.loop` against ``loop_numpy``) against their numpy twins,
for every friction and wear law, coupled and independent brushes, a rigid and an elastic carcass
and the sub-stepped trailing band (see ``test_kernel_twins_laws.py`` for the tolerances).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from parrt import kernels
from parrt.stepper import trailing_band
from tests.parrt.twin_cases import (
    FZ,
    SPEED,
    compare_states,
    compare_totals,
    law_codes_of,
    scaled_close,
    small_model,
    stick_slip_counts,
)
from tests.reference import kernels_numpy as twin

# structure and the time loop


def test_newmark_step(tyre):
    """newmark_step on the ring-and-plate matrices (gyroscopic damping) over 20 steps."""
    from parrt.ring import build_structure

    structure = build_structure(tyre, FZ, 95.0)
    dt = 1e-4
    inverse = structure.effective_inverse(dt)
    rng = np.random.default_rng(19)
    scale = np.array([1e-3, 1e-3, 1e-2, 1e-2, 1e-2, 1e-2, 1e-3, 1e-3, 1e-2])
    q, v, a = (rng.normal(size=(3, 9)) * scale * np.array([[1.0], [1e2], [1e4]]))
    state_k = (q.copy(), v.copy(), a.copy())
    state_t = (q.copy(), v.copy(), a.copy())
    for step in range(20):
        force = rng.normal(size=9) * 1e3
        kernels.newmark_step(*state_k, force, structure.mass, structure.damping, inverse, dt)
        twin.newmark_step(*state_t, force, structure.mass, structure.damping, inverse, dt)
        for name, x_k, x_t in zip(("q", "v", "a"), state_k, state_t, strict=True):
            # components differ in size by orders: atol 1e-12 of the largest
            scaled_close(x_k, x_t, np.abs(x_k).max(), err_msg=f"{name} at step {step}")


ADVANCE_CASES = [# the reference pairing (Savkoor friction, energy_rate wear) on the carcass
                 ("savkoor", "energy_rate", False, None, 1),
                 ("savkoor", "power_law", True, None, 1), ("savkoor", "power_law", False, None, 1),
                 ("coulomb", "energy_rate_evolution", True, 0.0, 1),
                 ("huemer", "archard", False, None, 1),
                 # the trailing band advanced together in sub-steps
                 ("savkoor", "energy_rate", False, None, 8),
                 ("savkoor", "power_law", True, None, 4), ("huemer", "archard", False, None, 3),
                 ("coulomb", "power_law", True, 0.0, 4)]


@pytest.mark.parametrize(("friction", "wear", "rigid", "coupling", "band_substeps"),
                         ADVANCE_CASES)
def test_advance_tyre(tyre, friction, wear, rigid, coupling, band_substeps):
    """advance_tyre over 50 steps against the twin loop (brush layer + Newmark)."""
    model = small_model(tyre, friction, wear, coupling)
    grid = model.grid
    footprint = model.footprint(FZ)
    radius = model.rolling_radius(FZ)
    slip_angle, slip_ratio, camber = math.radians(3.0), 0.05, math.radians(2.0)
    hub_vx, hub_vy = SPEED * math.cos(slip_angle), SPEED * math.sin(slip_angle)
    spin = hub_vx * (1.0 + slip_ratio) / radius
    dt = radius * 2.0 * math.pi / grid.n_theta / (2.0 * spin * radius)
    structure = model.structure(FZ, spin)
    n_steps = 50
    code, params, table, wear_code, wear_params = law_codes_of(model)

    def run(advance, band_substeps=band_substeps):
        state = model.new_state()
        state.rotation[0] = 0.123
        if rigid:
            state.displacement[kernels.PLATE_YAW] = 0.01
        else:
            force = np.zeros(kernels.N_STRUCTURE)
            force[kernels.RING_Z] = FZ
            state.displacement[:] = structure.static_deflection(force)
        totals = np.zeros((n_steps, kernels.N_TOTALS))
        record = np.zeros((n_steps, kernels.N_STRUCTURE))
        advance(n_steps, dt, state.rotation, state.kinematics, state.flags, state.pass_energy,
                state.wear_mass, grid.y_centres, footprint.pressure,
                model.factor_grid(footprint), footprint.x0, footprint.dx, 1.0, footprint.lead,
                footprint.trail, footprint.length, 2.0 * model.tyre.values["tread_depth"],
                band_substeps, trailing_band(model, radius),
                grid.mass, grid.stiffness, grid.damping, grid.area, grid.width,
                model.coupling, code, params, table, wear_code,
                wear_params, model.rho, model.tyre.values["land_ratio"], -footprint.x0,
                radius, hub_vx, hub_vy, spin, model.camber_yaw_rate(spin, camber), rigid,
                state.displacement,
                state.velocity, state.acceleration, structure.mass, structure.damping,
                structure.effective_inverse(dt), totals, record)
        return state, totals, record

    state_k, totals_k, record_k = run(kernels.advance_tyre)
    state_t, totals_t, record_t = run(twin.advance_tyre)
    if band_substeps > 1:
        # the band's sub-steps change the result only where the brushes are coupled
        _, together, _ = run(kernels.advance_tyre, band_substeps=1)
        differs = not np.array_equal(together, totals_k)
        assert differs == bool(model.coupling.any())
    context = f"{friction}/{wear}, rigid={rigid}, band sub-steps {band_substeps}"
    np.testing.assert_allclose(state_k.rotation, state_t.rotation, rtol=1e-13, atol=0.0)
    compare_states((state_k.kinematics, state_k.flags, state_k.pass_energy, state_k.wear_mass),
                   (state_t.kinematics, state_t.flags, state_t.pass_energy, state_t.wear_mass),
                   context)
    compare_totals(totals_k, totals_t, context)
    for name in ("displacement", "velocity", "acceleration"):
        x_k, x_t = getattr(state_k, name), getattr(state_t, name)
        scaled_close(x_k, x_t, max(np.abs(x_k).max(), 1e-300), err_msg=f"{context}: {name}")
    scaled_close(record_k, record_t, max(np.abs(record_k).max(), 1e-300), err_msg=context)
    if rigid:
        # a frozen structure keeps its displacement, recorded at every step
        assert np.all(record_k == state_k.displacement[None, :])
    else:
        assert np.all(np.abs(record_k[:, kernels.PLATE_Y]) > 0.0)

    # the run is not vacuous: brushes entered and left, some stick and some slide
    contact = totals_k[:, kernels.TOTAL_CONTACT]
    sliding = totals_k[:, kernels.TOTAL_SLIDING]
    assert np.all(contact[5:] > 20)
    assert np.sum(totals_k[:, kernels.TOTAL_EXIT_ENERGY] > 0.0) > 20
    assert np.all(sliding[5:] > 0.0)
    theta = np.flatnonzero(np.any(state_k.flags == kernels.IN, axis=1))
    stick, slide = stick_slip_counts(state_k.kinematics, state_k.flags, theta)
    assert slide > 5
    if friction == "huemer":
        # Huemer's mu vanishes at zero speed: every brush in contact slides (a tip that
        # friction catches within a step ends it at rest without sticking)
        assert np.array_equal(sliding, contact)
    else:
        assert stick > 5 and np.all(sliding[5:] < contact[5:])
