"""The brush kernels against their numpy twins: one brush at the patch
(:mod:`~parrt.kernels.patch` against ``patch_numpy``) and the brush layer's step
(:mod:`~parrt.kernels.brush` and :mod:`~parrt.kernels.brush_update` against ``brush_numpy``), on
hard windows: brushes just below and above the friction limit, entering and leaving, on the
sub-stepped edge bands (see ``test_kernel_twins_laws.py`` for the tolerances).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from parrt import kernels
from parrt.model import TyreModel
from tests.parrt.twin_cases import (
    FRICTION_NAMES,
    FZ,
    RTOL,
    SPEED,
    compare_states,
    compare_totals,
    friction_law,
    law_codes_of,
    small_model,
    stick_slip_counts,
)
from tests.reference import kernels_numpy as twin
from tests.reference.brush_numpy import _neighbour_sums

# --------------------------------------------------------------------------------------------
# footprint interpolation and release


def test_nominal_pressure_and_factor_grid(tyre):
    """nominal_pressure inside, at the nodes of and outside the grid; pressure_factor_grid."""
    model = small_model(tyre, "savkoor")
    footprint = model.footprint(FZ)
    grid = footprint.pressure
    rng = np.random.default_rng(16)
    n = 3000
    span = footprint.dx * (grid.shape[0] - 1)
    x = np.concatenate([footprint.x0 + rng.uniform(-0.1, 1.1, n) * span,
                        footprint.x + 1e-3 * footprint.dx * rng.uniform(-1, 1, grid.shape[0])])
    j = rng.integers(0, grid.shape[1], x.size)
    scale = 1.3
    result_k = np.array([kernels.nominal_pressure(grid, footprint.x0, footprint.dx, scale, xx,
                                                  int(jj)) for xx, jj in zip(x, j, strict=True)])
    result_t = twin.nominal_pressure(grid, footprint.x0, footprint.dx, scale, x, j)
    # the pressure is 0 at the patch edge: atol 1e-9 Pa
    np.testing.assert_allclose(result_k, result_t, rtol=RTOL, atol=1e-9)
    assert np.sum(result_k == 0.0) > 100 and np.sum(result_k > 0.0) > 1000
    for name in FRICTION_NAMES:
        code, params = friction_law(tyre, name)
        factor_k = kernels.pressure_factor_grid(code, params, grid, 0.7)
        np.testing.assert_allclose(factor_k, twin.pressure_factor_grid(code, params, grid, 0.7),
                                   rtol=RTOL, atol=0.0)


def test_release_brush():
    """release_brush: energy released and the brush reset."""
    rng = np.random.default_rng(17)
    n_theta, n_y = 30, 5
    kinematics = rng.normal(size=(n_theta, n_y, 4)) * np.array([2e-3, 2e-3, 1.0, 1.0])
    flags = rng.integers(0, 2, (n_theta, n_y)).astype(np.int8)
    pass_energy = rng.uniform(0.0, 1.0, (n_theta, n_y))
    cells = rng.permutation(n_theta * n_y)[:60]
    i, j = np.divmod(cells, n_y)
    k = rng.uniform(1e4, 5e4, i.size)
    mass = rng.uniform(3e-4, 1e-3, i.size)
    base_x, base_y = rng.normal(size=(2, i.size))
    state_k = (kinematics.copy(), flags.copy(), pass_energy.copy())
    energy_k = np.array([kernels.release_brush(*state_k, int(i[q]), int(j[q]), k[q], mass[q],
                                               base_x[q], base_y[q]) for q in range(i.size)])
    state_t = (kinematics.copy(), flags.copy(), pass_energy.copy())
    energy_t = twin.release_brush(*state_t, i, j, k, mass, base_x, base_y)
    np.testing.assert_allclose(energy_k, energy_t, rtol=RTOL, atol=0.0)
    for a, b in zip(state_k, state_t, strict=True):
        np.testing.assert_array_equal(a, b)
    assert np.all(state_k[1][i, j] == kernels.OUT) and np.all(state_k[0][i, j] == 0.0)


# --------------------------------------------------------------------------------------------
# the brush layer


class WindowCase:
    """A brush-layer problem on the small grid: the window of one step and its arguments.

    The window is placed as :func:`parrt.kernels.advance_tyre` places it, at a random spin
    angle; the state holds random deflections and velocities, brushes in and out of contact
    (also in contradiction with the pressure, which the kernel must handle), and a share of the
    brushes in contact tuned so that the force needed to stick is a hair below or above the
    friction limit.
    """

    def __init__(self, model: TyreModel, rng: np.random.Generator,
                 coupling: tuple[float, float]):
        self.model = model
        self.rng = rng
        grid = model.grid
        self.footprint = model.footprint(FZ)
        self.radius = model.rolling_radius(FZ)
        self.pitch_angle = 2.0 * np.pi / grid.n_theta
        self.rolling = SPEED * rng.uniform(0.9, 1.1)
        self.dt = self.radius * self.pitch_angle / (2.0 * self.rolling)
        self.rotation = rng.uniform(0.0, 2.0 * np.pi)
        self.coupling = np.array(coupling, dtype=float)  # around, across
        self.slip = (rng.uniform(-0.3, 0.3), rng.uniform(-0.8, 0.8), rng.uniform(-0.5, 0.5))
        shape = (grid.n_theta, grid.n_y)
        self.kinematics = np.zeros((*shape, 4))
        self.flags = np.zeros(shape, dtype=np.int8)
        self.pass_energy = np.zeros(shape)
        self.wear_mass = rng.uniform(0.0, 1e-6, shape)
        self.place_window()
        self.randomise()
        self.targets: dict[str, np.ndarray] = {}

    def place_window(self) -> None:
        """Window indices and positions at the current spin angle."""
        half = int(math.ceil(-self.footprint.x0 / (self.radius * self.pitch_angle))) + 1
        centre = int(np.floor(self.rotation / self.pitch_angle + 0.5))
        material = centre + np.arange(-half, half + 1)
        self.theta_index = np.mod(material, self.model.grid.n_theta).astype(np.int64)
        self.x_position = self.radius * (material * self.pitch_angle - self.rotation)

    def nominal(self, x: np.ndarray) -> np.ndarray:
        """Footprint pressure at window positions x, per row."""
        fp = self.footprint
        rows = np.arange(self.model.grid.n_y)[None, :]
        return twin.nominal_pressure(fp.pressure, fp.x0, fp.dx, 1.0, x[:, None], rows)

    def randomise(self) -> None:
        """Random contact flags, deflections and tip velocities of the window."""
        rng = self.rng
        n_w, n_y = self.theta_index.size, self.model.grid.n_y
        start = self.x_position + self.rolling * self.dt
        contact = self.nominal(start) > 0.0
        flip = rng.random((n_w, n_y)) < 0.1
        flags = np.where(contact ^ flip, kernels.IN, kernels.OUT).astype(np.int8)
        deflection = rng.normal(size=(n_w, n_y, 2)) * 2e-3
        sliding = rng.random((n_w, n_y)) < 0.5
        velocity = np.where(sliding[..., None], rng.normal(size=(n_w, n_y, 2)) * 1.5, 0.0)
        state = np.concatenate([deflection, velocity], axis=-1)
        state[flags == kernels.OUT] = 0.0
        self.kinematics[self.theta_index] = state
        self.flags[self.theta_index] = flags
        # brushes out of contact keep a stale pass energy: entering must start a new pass
        self.pass_energy[self.theta_index] = rng.uniform(0.0, 0.5, (n_w, n_y))

    def tune_near_limit(self, share: float = 0.5) -> None:
        """Set the deflections of a share of the brushes in contact away from the edge bands, at
        rest, so that their force to stick is ``(1 -/+ 10**U(-9, -3)) mu_s F_n``: half stick by
        a hair, half slide by a hair. Coupling makes each drive depend on the neighbours'
        deflections: the targets are met by fixed-point iteration (5 % coupling contracts
        fast)."""
        model, rng = self.model, self.rng
        grid, fp = model.grid, self.footprint
        code, params = model.friction_code, model.friction_params
        n_y = grid.n_y
        # the kernel takes a step's forces at the brushes' mid-step positions
        x_mid = self.x_position + 0.5 * self.rolling * self.dt
        x = x_mid[:, None] * np.ones(n_y)
        nominal = self.nominal(x_mid)
        band = 2.0 * model.tyre.values["tread_depth"]
        # away from the sub-stepped bands at both the end and the middle of the step
        x_end = self.x_position[:, None]
        inner = ((np.minimum(x, x_end) > fp.trail[None, :] + band + 1e-9)
                 & (np.maximum(x, x_end) < fp.lead[None, :] - band - 1e-9))
        window_flags = self.flags[self.theta_index]
        candidates = inner & (nominal > 0.0) & (window_flags == kernels.IN)
        chosen = candidates & (rng.random(candidates.shape) < share)
        factor = twin.nominal_pressure(model.factor_grid(fp), fp.x0, fp.dx, 1.0, x,
                                       np.arange(n_y)[None, :])
        normal = nominal * grid.area[None, :] / model.tyre.values["land_ratio"]
        limit = twin.static_coefficient(code, params, factor) * normal
        chosen &= limit > 0.0
        below = rng.random(chosen.shape) < 0.5
        ratio = np.where(below, 1.0 - 10 ** rng.uniform(-9, -3, chosen.shape),
                         1.0 + 10 ** rng.uniform(-9, -3, chosen.shape))
        angle = rng.uniform(0.0, 2.0 * np.pi, chosen.shape)
        target = (ratio * limit)[..., None] * np.stack([np.cos(angle), np.sin(angle)], -1)
        k = grid.stiffness[None, :]
        k_around, k_across = self.coupling[0] * k, self.coupling[1] * k
        y = grid.y_centres[None, :]
        slip_x, slip_y, yaw_rate = self.slip
        base = np.stack([np.broadcast_to(slip_x - yaw_rate * y, x.shape),
                         slip_y + yaw_rate * x], -1)
        h = self.dt
        state = self.kinematics[self.theta_index]
        # stuck at the start of the step (a sliding tip's drive adds its own momentum)
        state[..., 2:] = np.where(chosen[..., None], 0.0, state[..., 2:])
        in_contact = (window_flags != kernels.OUT)[..., None]
        for _ in range(80):
            if self.coupling.any():
                # the kernel couples to the neighbours' predicted mid-step deflections
                predicted = np.where(in_contact,
                                     state[..., :2] + 0.5 * h * (state[..., 2:] - base), 0.0)
                around, across, count = _neighbour_sums(predicted, self.theta_index,
                                                        grid.n_theta)
                k_total = (k + 2 * k_around + count * k_across)[..., None]
            else:
                around = across = np.zeros_like(state[..., :2])
                k_total = np.broadcast_to(k, x.shape)[..., None]
            m_h = (grid.mass[None, :] / h)[..., None]
            viscous = 0.5 * k_total * h + grid.damping[None, :, None]
            rest = (m_h * state[..., 2:] + k_around[..., None] * around
                    + k_across[..., None] * across + viscous * base)
            state[..., :2] = np.where(chosen[..., None], (rest - target) / k_total,
                                      state[..., :2])
        self.kinematics[self.theta_index] = state
        self.targets = {"stick": chosen & below, "slide": chosen & ~below}

    def arguments(self) -> tuple:
        """Positional arguments of brush_layer_step up to ``land_ratio``."""
        model, fp, grid = self.model, self.footprint, self.model.grid
        code, params, table, wear_code, wear_params = law_codes_of(model)
        slip_x, slip_y, yaw_rate = self.slip
        contact_length = fp.length.copy()
        return (self.theta_index, self.x_position, grid.y_centres, fp.pressure,
                model.factor_grid(fp), fp.x0, fp.dx, 1.0, fp.lead, fp.trail, contact_length,
                2.0 * model.tyre.values["tread_depth"], grid.mass, grid.stiffness,
                grid.damping, grid.area, grid.width, self.coupling, slip_x, slip_y, yaw_rate,
                self.rolling, SPEED, self.dt, code, params, table, wear_code, wear_params,
                model.rho, model.tyre.values["land_ratio"])

    def state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Copies of the evolving arrays (kinematics, flags, pass energy, wear mass)."""
        return (self.kinematics.copy(), self.flags.copy(), self.pass_energy.copy(),
                self.wear_mass.copy())

    def advance(self) -> None:
        """Move the belt on by one step (the window follows)."""
        self.rotation += self.rolling * self.dt / self.radius
        self.place_window()


def kernel_layer_step(state, arguments) -> np.ndarray:
    """Run the numba brush layer on a state (in place); return its totals."""
    n_w = arguments[0].size
    n_y = state[1].shape[1]
    old = np.zeros((n_w, n_y, 2))
    totals = np.zeros(kernels.N_TOTALS)
    kernels.brush_layer_step(*state, *arguments, old, totals)
    return totals


# physical floors of the comparisons: a deflection of 1e-14 m, a tip velocity of 1e-12 m/s,
# 1e-12 of the largest pass energy and wear mass; totals: 1e-12 of the step's normal load
# (forces), of the load times 0.1 m (moments), of the load times 1 m/s (powers)


LAYER_CASES = [(friction, wear, coupling)
               for friction, wear in (("savkoor", "energy_rate"),  # the reference pairing
                                      ("savkoor", "power_law"), ("savkoor", "archard"),
                                      ("huemer", "energy_rate_evolution"),
                                      ("coulomb", "power_law_sliding_distance"),
                                      ("coulomb", "energy_rate"), ("none", "none"))
               for coupling in ((0.0, 0.0), (0.08, 0.03))]


@pytest.mark.parametrize(("friction", "wear", "coupling"), LAYER_CASES)
def test_brush_layer_step(tyre, friction, wear, coupling):
    """brush_layer_step over a few consecutive steps from random states near the limit."""
    model = small_model(tyre, friction, wear)
    rng = np.random.default_rng(18 + LAYER_CASES.index((friction, wear, coupling)))
    stick, slide = 0, 0
    entered, left, edge = 0, 0, 0
    for seed_case in range(3):
        case = WindowCase(model, np.random.default_rng(rng.integers(2 ** 32)), coupling)
        if friction in ("savkoor", "coulomb"):
            case.tune_near_limit()
        state_k, state_t = case.state(), case.state()
        for step in range(4):
            arguments = case.arguments()
            before = state_k[1][case.theta_index].copy()
            totals_k = kernel_layer_step(state_k, arguments)
            totals_t = twin.brush_layer_step(*state_t, *arguments)
            context = f"{friction}/{wear}/coupling {coupling}, case {seed_case}, step {step}"
            compare_states(state_k, state_t, context)
            compare_totals(totals_k, totals_t, context)
            after = state_k[1][case.theta_index]
            entered += int(np.sum((before == kernels.OUT) & (after == kernels.IN)))
            left += int(np.sum((before == kernels.IN) & (after == kernels.OUT)))
            x = case.x_position[:, None]
            fp = case.footprint
            band = 2.0 * model.tyre.values["tread_depth"]
            edge += int(np.sum((np.abs(x - fp.lead[None, :]) < band)
                               | (np.abs(x - fp.trail[None, :]) < band)))
            # brush-steps that stuck and slid, from the kernel's own counts (a sliding tip
            # caught within its step ends at rest without having stuck)
            stick += totals_k[kernels.TOTAL_CONTACT] - totals_k[kernels.TOTAL_SLIDING]
            slide += totals_k[kernels.TOTAL_SLIDING]
            if step == 0 and case.targets:
                # the tuned brushes stick a hair below the limit and slide a hair above it
                window_v = state_k[0][case.theta_index][..., 2:]
                resting = np.all(window_v == 0.0, axis=-1)
                assert case.targets["stick"].sum() > 3 and case.targets["slide"].sum() > 3
                assert np.all(resting[case.targets["stick"]]), context
                assert not np.any(resting[case.targets["slide"]]), context
            case.advance()
    assert slide > 20 and entered > 5 and left > 5 and edge > 20
    if friction in ("savkoor", "coulomb"):
        assert stick > 20
    else:
        # Huemer's mu vanishes at zero speed and a frictionless road holds nothing: no sticking
        assert stick == 0


def test_brush_layer_step_entering_against_the_rolling_direction(tyre):
    """Reversed rolling (brushes enter at the trailing edge) and a partly lifted window."""
    model = small_model(tyre, "savkoor", "energy_rate_evolution")
    rng = np.random.default_rng(41)
    for coupling in ((0.0, 0.0), (0.08, 0.03)):
        case = WindowCase(model, np.random.default_rng(rng.integers(2 ** 32)), coupling)
        case.rolling = -case.rolling
        case.randomise()
        state_k, state_t = case.state(), case.state()
        for step in range(4):
            arguments = list(case.arguments())
            arguments[7] = 0.8 + 0.1 * step  # pressure_scale
            totals_k = kernel_layer_step(state_k, tuple(arguments))
            totals_t = twin.brush_layer_step(*state_t, *arguments)
            context = f"reversed, coupling {coupling}, step {step}"
            compare_states(state_k, state_t, context)
            compare_totals(totals_k, totals_t, context)
            case.advance()
        stick, slide = stick_slip_counts(state_k[0], state_k[1], case.theta_index)
        assert stick > 0 and slide > 0


# --------------------------------------------------------------------------------------------
