"""Rigid ring and footprint respond to what they must: load, pressure, camber, EJ, wear."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from parrt.footprint import solve_footprint
from parrt.grid import build_grid
from parrt.kernels import N_STRUCTURE, RING_CAMBER, RING_YAW, newmark_step
from parrt.parameters import TyreParameters
from parrt.rig import RigCondition
from parrt.ring import build_structure, lateral_stiffness, scaled_elements

FZ = 4500.0


def test_undamped_ring_with_gyroscopic_terms_conserves_energy(reference_tyre):
    """Gyroscopic coupling does no work; the trapezoidal rule keeps the energy of the free,
    undamped structure to round-off."""
    undamped = reference_tyre.replace(**{name: 0.0 for name in (
        "R_sx", "R_sy", "R_sz", "R_sc", "R_st", "R_sw", "R_rz", "R_rx", "R_rc", "R_rt")})
    structure = build_structure(undamped, FZ, spin=60.0)
    gyro = structure.damping
    assert np.allclose(gyro, -gyro.T) and np.abs(gyro).max() > 0.0
    rng = np.random.default_rng(3)
    q = rng.normal(size=N_STRUCTURE) * 1e-3
    v = rng.normal(size=N_STRUCTURE) * 1e-2
    a = np.linalg.solve(structure.mass, -structure.stiffness @ q - gyro @ v)
    dt = 1e-4
    inverse = structure.effective_inverse(dt)

    def energy():
        return 0.5 * v @ structure.mass @ v + 0.5 * q @ structure.stiffness @ q

    start = energy()
    for _ in range(2000):
        newmark_step(q, v, a, np.zeros(N_STRUCTURE), structure.mass, gyro, inverse, dt)
    assert energy() == pytest.approx(start, rel=1e-9)


def free_ring(tyre):
    """The tyre's ring with every sidewall and residual element removed: a free spinning disc.

    Built past the parameter bounds (which keep the elements positive) on purpose.
    """
    values = dict(tyre.values)
    for name in values:
        if name[:3] in ("K_s", "K_r", "R_s", "R_r"):
            values[name] = 0.0
    return TyreParameters(tyre.name, values, tyre.friction, tyre.wear, tyre.footprint)


def euler_disc_axis(spin_inertia, tilt_inertia, spin, torque, times):
    """Spin axis of a free axisymmetric disc under a constant space-fixed torque, from Euler's
    rigid-body equations (nonlinear, body frame) and the attitude kinematics ``dR/dt = R [w]x``.

    Starts unrotated, spinning at ``spin`` [rad/s] about +y. Returns the body y axis in space
    at ``times`` [s], ``(len(times), 3)``.
    """
    inertia = np.array([tilt_inertia, spin_inertia, tilt_inertia])

    def rates(_, state):
        attitude = state[:9].reshape(3, 3)
        omega = state[9:]
        cross = np.array([[0.0, -omega[2], omega[1]], [omega[2], 0.0, -omega[0]],
                          [-omega[1], omega[0], 0.0]])
        body_torque = attitude.T @ torque
        omega_dot = (body_torque - np.cross(omega, inertia * omega)) / inertia
        return np.concatenate([(attitude @ cross).ravel(), omega_dot])

    start = np.concatenate([np.eye(3).ravel(), [0.0, spin, 0.0]])
    solution = solve_ivp(rates, (0.0, times[-1]), start, t_eval=times, method="DOP853",
                         rtol=1e-12, atol=1e-14)
    return solution.y[:9].T.reshape(-1, 3, 3)[:, :, 1]


def test_spinning_ring_precesses_as_eulers_equations_say(reference_tyre):
    """A torque about +z on a ring rolling forward rolls it about +x (dL/dt = M with L along
    +y), and the camber and yaw of build_structure's M q'' + C q' + K q = f follow the spin
    axis of a free disc integrated from Euler's equations, nutation included."""
    radius = reference_tyre["unloaded_radius"]
    spin = RigCondition(20.0, 0.0, 0.0, 0.0, FZ).spin(radius)
    # the rig's spin for forward rolling is positive: about +y, v_centre = (spin y) x (R z)
    assert spin > 0.0
    structure = build_structure(free_ring(reference_tyre), FZ, spin)
    assert not structure.stiffness.any()
    torque = 0.2  # N m about +z: precession at torque / (I_s spin), ~0.3 mrad in the window
    force = np.zeros(N_STRUCTURE)
    force[RING_YAW] = torque
    mass_inverse = np.linalg.inv(structure.mass)

    def linear(_, state):
        q, v = state[:N_STRUCTURE], state[N_STRUCTURE:]
        return np.concatenate([v, mass_inverse @ (force - structure.damping @ v
                                                  - structure.stiffness @ q)])

    spin_inertia = reference_tyre["ring_spin_inertia"]
    tilt_inertia = reference_tyre["ring_tilt_inertia"]
    nutation = spin_inertia * spin / tilt_inertia
    times = np.linspace(0.0, 3.0 * 2.0 * math.pi / nutation, 301)  # three nutation periods
    ring = solve_ivp(linear, (0.0, times[-1]), np.zeros(2 * N_STRUCTURE), t_eval=times,
                     method="DOP853", rtol=1e-12, atol=1e-16).y
    axis = euler_disc_axis(spin_inertia, tilt_inertia, spin, np.array([0.0, 0.0, torque]),
                           times)
    # the axis of a ring cambered by phi and yawed by psi is y + phi z - psi x
    camber = np.arctan2(axis[:, 2], axis[:, 1])
    yaw = np.arctan2(-axis[:, 0], axis[:, 1])
    # rolled about +x, at the mean precession rate torque / (I_s spin)
    assert camber[-1] == pytest.approx(torque / (spin_inertia * spin) * times[-1], rel=0.02)
    np.testing.assert_allclose(ring[RING_CAMBER], camber, atol=1e-5 * np.abs(camber).max())
    np.testing.assert_allclose(ring[RING_YAW], yaw, atol=1e-5 * np.abs(yaw).max())
    # the yaw torque moves nothing else of the free ring
    others = [dof for dof in range(N_STRUCTURE) if dof not in (RING_CAMBER, RING_YAW)]
    assert not ring[others].any()


def test_lateral_stiffness_is_the_series_of_its_springs(reference_tyre):
    e = scaled_elements(reference_tyre, FZ)
    radius = reference_tyre["unloaded_radius"]
    series = 1.0 / (1.0 / e["K_sy"] + radius ** 2 / e["K_sc"] + 1.0 / e["K_rx"])
    assert lateral_stiffness(reference_tyre, FZ) == pytest.approx(series, rel=1e-10)


def test_stiffness_follows_load_and_pressure(reference_tyre):
    base = scaled_elements(reference_tyre, reference_tyre["reference_load"])
    heavier = scaled_elements(reference_tyre, 2.0 * reference_tyre["reference_load"])
    assert heavier["K_rx"] / base["K_rx"] == pytest.approx(2.0 ** reference_tyre["load_exponent"])
    assert heavier["K_sy"] == base["K_sy"]
    softer = scaled_elements(reference_tyre.replace(inflation_pressure=1.8e5),
                             reference_tyre["reference_load"])
    ratio = (1.8e5 / reference_tyre["reference_pressure"]) ** reference_tyre["pressure_exponent"]
    assert softer["K_sy"] / base["K_sy"] == pytest.approx(ratio)


def footprint(tyre, fz=FZ, tilt=0.0, worn=None):
    grid = build_grid(tyre)
    return grid, solve_footprint(tyre, grid.y_centres, grid.y_widths, fz, tilt, worn)


def total(grid, fp):
    return float(np.sum(fp.pressure * grid.y_widths[None, :]) * fp.dx)


def test_footprint_carries_the_load_and_lengthens_with_it(reference_tyre):
    lengths = []
    for fz in (3000.0, 4500.0, 6000.0):
        grid, fp = footprint(reference_tyre, fz)
        assert total(grid, fp) == pytest.approx(fz, rel=1e-12)
        lengths.append(fp.length.max())
    assert lengths[0] < lengths[1] < lengths[2]
    # the secant stiffness at the reference load is K_rz
    _, fp = footprint(reference_tyre, reference_tyre["reference_load"])
    assert reference_tyre["reference_load"] / fp.penetration == pytest.approx(
        reference_tyre["K_rz"], rel=1e-6)


def test_higher_inflation_shortens_the_patch(reference_tyre):
    _, low = footprint(reference_tyre.replace(inflation_pressure=1.8e5))
    _, high = footprint(reference_tyre.replace(inflation_pressure=2.6e5))
    assert high.length.max() < low.length.max()


def test_stiffer_belt_shortens_contact_and_raises_edge_pressure(reference_tyre):
    _, soft = footprint(reference_tyre.replace(EJ=0.1))
    _, stiff = footprint(reference_tyre.replace(EJ=1.0))
    centre = soft.pressure.shape[1] // 2
    assert stiff.length[centre] < soft.length[centre]
    assert stiff.pressure[:, centre].max() > soft.pressure[:, centre].max()


def test_positive_camber_loads_the_minus_y_shoulder(reference_tyre):
    grid, fp = footprint(reference_tyre, tilt=math.radians(3.0))
    moment = float(np.sum(fp.pressure * (grid.y_widths * grid.y_centres)[None, :]) * fp.dx)
    assert moment < 0.0
    assert fp.length[0] > fp.length[-1]


def test_worn_centre_moves_pressure_to_the_shoulders(reference_tyre):
    grid, new = footprint(reference_tyre)
    worn = 1.5e-3 * np.cos(np.pi * grid.y_centres / reference_tyre["tread_width"]) ** 2
    _, used = footprint(reference_tyre, worn=worn)
    centre, shoulder = grid.n_y // 2, 0
    assert used.pressure[:, centre].sum() < new.pressure[:, centre].sum()
    assert used.pressure[:, shoulder].sum() > new.pressure[:, shoulder].sum()


def test_external_pressure_map_is_read_and_scaled(reference_tyre, tmp_path):
    x = np.linspace(-0.07, 0.07, 29)
    y = np.linspace(-0.08, 0.08, 9)  # covers the outer rows (tread half-width 72.5 mm)
    p = np.outer(np.clip(1 - (x / 0.07) ** 2, 0, None), np.ones(y.size)) * 3e5
    path = tmp_path / "map.csv"
    rows = [",".join(["x"] + [f"{v:.6f}" for v in y])]
    rows += [",".join([f"{xi:.6f}"] + [f"{v:.3f}" for v in row]) for xi, row in zip(x, p,
                                                                                strict=True)]
    path.write_text("\n".join(rows) + "\n")
    tyre = reference_tyre.with_law("footprint", "external", file=str(path))
    grid, fp = footprint(tyre, 3000.0)
    assert total(grid, fp) == pytest.approx(3000.0, rel=1e-12)
    assert fp.length.max() == pytest.approx(0.14, abs=0.004)
    assert np.all(fp.pressure.max(axis=0) > 0.0)


def test_worn_model_uses_its_profile_and_validates_it(reference_tyre):
    """A TyreModel built worn solves its footprints on the worn profile by default, has
    shorter (stiffer, lighter) blocks, and refuses a profile of the wrong shape or depth."""
    from parrt.model import TyreModel
    from toolbox.inputs import InputError

    new = TyreModel(reference_tyre, pitch=0.01, rows=8)
    y = new.grid.y_centres
    worn_depth = 2e-3 * np.cos(np.pi * y / reference_tyre["tread_width"]) ** 2
    worn = TyreModel(reference_tyre, pitch=0.01, rows=8, worn_depth=worn_depth)
    explicit = new.footprint(FZ, 0.0, worn_depth)
    np.testing.assert_array_equal(worn.footprint(FZ).pressure, explicit.pressure)
    # shear stiffness of a block in series with its bending: shorter blocks are stiffer
    assert np.all(worn.grid.stiffness[worn_depth > 1e-4] > new.grid.stiffness[worn_depth > 1e-4])
    remaining = 1.0 - worn_depth / reference_tyre["tread_depth"]
    np.testing.assert_allclose(worn.grid.mass / new.grid.mass, remaining, rtol=1e-12)
    for bad in (np.zeros(7), np.full(8, -1e-4), np.full(8, 0.95 * reference_tyre["tread_depth"]),
                np.full(8, np.nan)):
        with pytest.raises(InputError, match="worn_depth"):
            TyreModel(reference_tyre, pitch=0.01, rows=8, worn_depth=bad)


def test_worn_tread_raises_cornering_stiffness(reference_tyre):
    """Shorter tread blocks stiffen the brush layer: a uniformly half-worn tyre corners
    stiffer than the new one (the known rise of cornering stiffness with wear), by less than
    the blocks themselves stiffen, since the carcass stays as compliant as it was."""
    from parrt.model import TyreModel
    from parrt.rig import RigCondition, steady_state

    condition = RigCondition(10.0, math.radians(0.5), 0.0, 0.0, FZ)
    forces = {}
    for label, depth in (("new", None), ("worn", np.full(8, 0.5 * reference_tyre["tread_depth"]))):
        model = TyreModel(reference_tyre, pitch=0.01, rows=8, worn_depth=depth)
        forces[label] = (-steady_state(model, condition).fy, model.grid.stiffness.sum())
    gain = forces["worn"][0] / forces["new"][0]
    block_gain = forces["worn"][1] / forces["new"][1]
    assert 1.02 < gain < block_gain


def test_a_cache_hit_returns_what_a_miss_computes(reference_tyre):
    """The model's caches do not hand a call the result of an earlier, nearby input: after
    the matrices and the footprint at a load a micronewton away (and a spin a nanoradian per
    second away), those at the load itself are what a fresh model computes. Results must not
    depend on what the model computed before."""
    from parrt.model import TyreModel

    fz, spin, dt = 4500.0, 60.0, 1e-5
    used = TyreModel(reference_tyre, pitch=0.01, rows=6)
    used.stepping_matrices(fz + 4e-7, spin + 4e-10, dt)
    used.footprint(fz + 4e-7, 1e-10)
    fresh = TyreModel(reference_tyre, pitch=0.01, rows=6)
    for a, b in zip(used.stepping_matrices(fz, spin, dt), fresh.stepping_matrices(fz, spin, dt),
                    strict=True):
        assert np.array_equal(a, b)
    assert np.array_equal(used.footprint(fz, 0.0).pressure, fresh.footprint(fz, 0.0).pressure)
