"""The table tyre: reading and checking ``tyre_table.nc``, interpolation, edges, transient slip."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator
from scipy.optimize import minimize_scalar

from parrt.testrig import TableGrid
from tests.vehicle import synthetic_table as st
from toolbox.inputs import InputError
from vehicle import kernels as vk
from vehicle.tyre import TableTyre


def test_table_reproduces_its_nodes_pchip_in_slip_linear_in_load(tyre, table_ds):
    i, j, k, m = 20, 25, 2, 1
    node = [float(table_ds[d].values[n]) for d, n in
            (("slip_ratio", i), ("slip_angle", j), ("fz", k), ("camber", m))]
    fx, fy, mz = tyre.forces(*node)
    assert fx == pytest.approx(table_ds["Fx"].values[i, j, k, m], rel=1e-12, abs=1e-9)
    assert fy == pytest.approx(table_ds["Fy"].values[i, j, k, m], rel=1e-12, abs=1e-9)
    assert mz == pytest.approx(table_ds["Mz"].values[i, j, k, m], rel=1e-12, abs=1e-9)
    # along slip angle at a node of the other grids: the 1-D shape-preserving cubic (PCHIP)
    angles = table_ds["slip_angle"].values
    curve = PchipInterpolator(angles, table_ds["Fy"].values[i, :, k, m])
    for alpha in (0.5 * (angles[j] + angles[j + 1]), 0.3 * angles[j] + 0.7 * angles[j + 1]):
        assert tyre.forces(node[0], alpha, node[2], node[3])[1] == pytest.approx(
            float(curve(alpha)), rel=1e-12)
    # halfway along load: the mean of the two nodes
    f0, f1 = table_ds["fz"].values[k:k + 2]
    mid = tyre.forces(node[0], node[1], 0.5 * (f0 + f1), node[3])[1]
    expected = 0.5 * (table_ds["Fy"].values[i, j, k, m] + table_ds["Fy"].values[i, j, k + 1, m])
    assert mid == pytest.approx(expected, rel=1e-12)


def _table_on(slip_ratio, slip_angle_deg) -> TableTyre:
    """The analytic tyre tabulated on the given slip grids (loads and cambers of the fixture)."""
    base = st.make_table()
    kappa, alpha = np.asarray(slip_ratio, float), np.radians(slip_angle_deg)
    grids = np.meshgrid(kappa, alpha, base["fz"].values, base["camber"].values, indexing="ij")
    fx, fy, mz = st.forces(*grids)
    dims = ("slip_ratio", "slip_angle", "fz", "camber")
    ds = base.drop_vars(["Fx", "Fy", "Mz", "slip_ratio", "slip_angle"]).assign(
        Fx=(dims, fx), Fy=(dims, fy), Mz=(dims, mz)).assign_coords(
        slip_ratio=kappa, slip_angle=alpha)
    return TableTyre.from_dataset(ds)


def test_slip_interpolation_error_is_small_on_the_rig_grid_and_converges():
    """On the test rig's default slip grids the cubic keeps Fy within 0.6 % of Fz of the
    analytic tyre (the chords of linear interpolation miss by 2.3 %), and halving the grid
    spacing cuts the error of Fx and Fy at least fourfold."""
    grid = TableGrid()
    fz = 4500.0
    angles = np.radians(np.linspace(0.0, 12.0, 121))
    ratios = np.linspace(-0.3, 0.3, 121)
    kappa, alpha = np.array(grid.slip_ratio), np.array(grid.slip_angle_deg)
    errors = []
    for _ in range(3):
        table = _table_on(kappa, alpha)
        fy = max(abs(table.forces(0.0, a, fz, 0.0)[1] - st.forces(0.0, a, fz, 0.0)[1])
                 for a in angles)
        fx = max(abs(table.forces(k, 0.0, fz, 0.0)[0] - st.forces(k, 0.0, fz, 0.0)[0])
                 for k in ratios)
        errors.append((fx / fz, fy / fz))
        kappa = np.sort(np.concatenate([kappa, 0.5 * (kappa[1:] + kappa[:-1])]))
        alpha = np.sort(np.concatenate([alpha, 0.5 * (alpha[1:] + alpha[:-1])]))
    nodes = np.radians(grid.slip_angle_deg)
    chord = max(abs(np.interp(a, nodes, st.forces(0.0, nodes, fz, 0.0)[1])
                    - st.forces(0.0, a, fz, 0.0)[1]) for a in angles) / fz
    assert errors[0][1] < 0.006 < 0.02 < chord
    for coarse, fine in zip(errors[:-1], errors[1:], strict=True):
        assert fine[0] < 0.25 * coarse[0] and fine[1] < 0.25 * coarse[1]


def test_interpolation_adds_no_overshoot_past_the_peak(tyre, table_ds):
    """Shape preservation: between tabulated points the force stays within their range."""
    k, c = int(np.argmin(np.abs(table_ds["slip_ratio"].values))), 2
    angles = table_ds["slip_angle"].values
    for f, fz in enumerate(table_ds["fz"].values):
        nodes = table_ds["Fy"].values[k, :, f, c]
        for lo in range(angles.size - 1):
            between = [tyre.forces(0.0, a, fz, table_ds["camber"].values[c])[1]
                       for a in np.linspace(angles[lo], angles[lo + 1], 7)]
            low, high = sorted(nodes[lo:lo + 2])
            assert low - 1e-9 <= min(between) and max(between) <= high + 1e-9


def test_table_matches_the_analytic_tyre_between_nodes(tyre):
    """The interpolation error of the synthetic table is small where forces matter."""
    for alpha in np.radians([0.3, 1.7, 4.4, 9.0]):
        exact = st.forces(0.0, alpha, 4200.0, 0.01)[1]
        assert tyre.forces(0.0, alpha, 4200.0, 0.01)[1] == pytest.approx(exact, rel=0.03)


def analytic_cornering_stiffness(fz: float) -> float:
    """-dFy/dalpha at zero slip of the analytic tyre [N/rad], by a central difference far
    finer than any table spacing."""
    step = 1e-7
    return -(st.forces(0.0, step, fz, 0.0)[1] - st.forces(0.0, -step, fz, 0.0)[1]) / (2 * step)


def test_derived_figures_are_those_of_the_analytic_tyre(tyre):
    """What the car reads from the table (cornering stiffness, peak side force, relaxation
    lengths, forces between the nodes) against the analytic tyre the table samples, computed
    here from its formulas, not from the table.

    At a node load the slope at zero slip comes from the first slip interval (0.25 deg, where
    Fy departs from linear by the square of B alpha ~ 0.05: below 1e-3); between load nodes the
    table is linear in load, so it gives the chord of the nodes' stiffnesses (the analytic
    stiffness itself is concave in load and 1.2 % above the chord at 4200 N). The relaxation
    lengths are linear in load, which linear interpolation reproduces exactly."""
    assert tyre.cornering_stiffness(4500.0) == pytest.approx(
        analytic_cornering_stiffness(4500.0), rel=1e-3)
    chord = 0.2 * analytic_cornering_stiffness(3000.0) + 0.8 * analytic_cornering_stiffness(4500.0)
    assert tyre.cornering_stiffness(4200.0) == pytest.approx(chord, rel=1e-3)
    # the peak of |Fy| over slip angle at 4500 N: PCHIP does not overshoot the nodes, which lie
    # 1 deg apart about the analytic peak
    peak = minimize_scalar(lambda alpha: st.forces(0.0, alpha, 4500.0, 0.0)[1],
                           bounds=(0.0, np.radians(12.0)), method="bounded",
                           options={"xatol": 1e-10})
    assert tyre.peak_lateral(4500.0) == pytest.approx(-peak.fun, rel=1e-3)
    for fz in (2200.0, 5200.0, 7100.0):
        lateral, longitudinal = st.relaxation_lengths(fz)
        assert tyre.relaxation(fz) == pytest.approx((lateral, longitudinal), rel=1e-12)
    # off the slip grids, at a node load and camber: Fx, Fy, Mz (signs included) to the cubic's
    # accuracy
    for kappa, alpha in ((0.013, -0.031), (-0.07, 0.011), (0.0, 0.123), (0.22, -0.004)):
        table = tyre.forces(kappa, alpha, 4500.0, 0.0)
        exact = [float(f) for f in st.forces(kappa, alpha, 4500.0, 0.0)]
        assert table[:2] == pytest.approx(exact[:2], abs=OFF_GRID_FORCE * 4500.0)
        assert table[2] == pytest.approx(exact[2], abs=OFF_GRID_MOMENT * 4500.0)


# interpolation error allowed off the slip grids, per N of load: forces [-] and Mz [m]; about
# three times the largest found at these points (5e-4 and 3e-6), far below what a node read
# from the wrong place or a flipped axis would give
OFF_GRID_FORCE = 1.5e-3
OFF_GRID_MOMENT = 1e-5


def test_slip_and_camber_are_clamped_at_the_grid_edges(tyre):
    edge = tyre.forces(0.3, 0.0, 4500.0, 0.0)
    assert tyre.forces(0.9, 0.0, 4500.0, 0.0) == pytest.approx(edge)
    edge = tyre.forces(0.0, -np.radians(12.0), 4500.0, np.radians(4.0))
    assert tyre.forces(0.0, -1.0, 4500.0, 0.5) == pytest.approx(edge)


def test_load_beyond_the_grid_keeps_the_friction_coefficient(tyre):
    top = tyre.forces(0.0, 0.1, 7500.0, 0.0)
    assert tyre.forces(0.0, 0.1, 9000.0, 0.0)[1] == pytest.approx(top[1] * 9000.0 / 7500.0)
    low = tyre.forces(0.0, 0.1, 1500.0, 0.0)
    assert tyre.forces(0.0, 0.1, 300.0, 0.0)[1] == pytest.approx(low[1] * 0.2)
    assert tyre.forces(0.0, 0.1, 0.0, 0.0) == (0.0, 0.0, 0.0)
    assert tyre.forces(0.0, 0.1, -50.0, 0.0) == (0.0, 0.0, 0.0)


def test_netcdf_round_trip(tmp_path, table_ds, tyre):
    path = tmp_path / "tyre_table.nc"
    table_ds.to_netcdf(path)
    loaded = TableTyre.load(path)
    assert loaded.forces(0.02, 0.03, 5200.0, 0.01) == pytest.approx(tyre.forces(0.02, 0.03,
                                                                                 5200.0, 0.01))


@pytest.mark.parametrize("damage, words", [
    (lambda ds: ds.drop_vars("Mz"), "no variable 'Mz'"),
    (lambda ds: ds.drop_vars("relaxation_length_lateral"), "relaxation_length_lateral"),
    (lambda ds: ds.transpose("slip_angle", "slip_ratio", "fz", "camber"), "in that order"),
    (lambda ds: ds.assign_coords(fz=ds["fz"].values[::-1]), "not strictly increasing"),
    (lambda ds: ds.assign(relaxation_length_longitudinal=-ds["relaxation_length_longitudinal"]),
     "not positive"),
])
def test_bad_tables_are_input_errors(table_ds, damage, words):
    with pytest.raises(InputError, match=words):
        TableTyre.from_dataset(damage(table_ds), source="bad.nc")


def test_missing_table_file_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="not found"):
        TableTyre.load(tmp_path / "nothing.nc")


def test_deflection_relaxes_to_the_steady_slip_over_one_relaxation_length():
    """A step in lateral slip: 63 % of the steady deflection after rolling one sigma."""
    sigma, speed, dt = 0.4, 20.0, 1e-4
    vy = speed * np.tan(0.02)
    xi, t = 0.0, 0.0
    while t < sigma / speed:
        xi = vk.deflection_update(xi, vy, speed, sigma, dt)
        t += dt
    _, alpha = vk.transient_slip(0.0, xi, 0.0, 0.0, 1.0, sigma, speed, 0.0, 1.0)
    assert alpha / 0.02 == pytest.approx(1.0 - np.exp(-1.0), abs=0.01)
    for _ in range(20000):
        xi = vk.deflection_update(xi, vy, speed, sigma, dt)
    _, alpha = vk.transient_slip(0.0, xi, 0.0, 0.0, 1.0, sigma, speed, 0.0, 1.0)
    assert alpha == pytest.approx(0.02, rel=1e-6)


def test_transient_slip_is_finite_and_steady_at_standstill():
    """At zero speed the deflection holds (no decay, no division): the slip stays put."""
    xi = 0.003
    for _ in range(1000):
        xi = vk.deflection_update(xi, 0.0, 0.0, 0.3, 1e-3)
    kappa, alpha = vk.transient_slip(xi, xi, 0.0, 0.0, 0.3, 0.4, 0.0, 0.015, 3.0)
    assert xi == 0.003
    assert np.isfinite(kappa) and kappa == pytest.approx(0.01)
    assert alpha == pytest.approx(np.arctan(-0.003 / 0.4))


def test_non_physical_curves_are_flagged(table_ds):
    assert TableTyre.from_dataset(table_ds).problems() == []
    bad = table_ds.copy(deep=True)
    a = int(np.argmin(np.abs(bad["slip_angle"].values - np.radians(3.0))))
    k = int(np.argmin(np.abs(bad["slip_ratio"].values)))
    bad["Fy"].values[k, a, 4, 2] *= 0.5  # a dip at 3 deg, 7500 N, like a lost solution
    problems = TableTyre.from_dataset(bad, source="dip.nc").problems()
    assert len(problems) == 1 and "7500 N" in problems[0] and "|Fy|" in problems[0]
