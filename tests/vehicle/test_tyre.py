"""The table tyre: reading and checking ``tyre_table.nc``, interpolation, edges, transient slip."""

from __future__ import annotations

import numpy as np
import pytest

from parrt.inputs import InputError
from tests.vehicle import synthetic_table as st
from vehicle import kernels as vk
from vehicle.tyre import TableTyre


def test_table_reproduces_its_nodes_and_is_linear_between(tyre, table_ds):
    i, j, k, m = 20, 25, 2, 1
    node = [float(table_ds[d].values[n]) for d, n in
            (("slip_ratio", i), ("slip_angle", j), ("fz", k), ("camber", m))]
    fx, fy, mz = tyre.forces(*node)
    assert fx == pytest.approx(table_ds["Fx"].values[i, j, k, m], rel=1e-12, abs=1e-9)
    assert fy == pytest.approx(table_ds["Fy"].values[i, j, k, m], rel=1e-12, abs=1e-9)
    assert mz == pytest.approx(table_ds["Mz"].values[i, j, k, m], rel=1e-12, abs=1e-9)
    # halfway along slip angle: the mean of the two nodes
    a0, a1 = table_ds["slip_angle"].values[j:j + 2]
    mid = tyre.forces(node[0], 0.5 * (a0 + a1), node[2], node[3])[1]
    expected = 0.5 * (table_ds["Fy"].values[i, j, k, m] + table_ds["Fy"].values[i, j + 1, k, m])
    assert mid == pytest.approx(expected, rel=1e-12)


def test_table_matches_the_analytic_tyre_between_nodes(tyre):
    """The interpolation error of the synthetic table is small where forces matter."""
    for alpha in np.radians([0.3, 1.7, 4.4, 9.0]):
        exact = st.forces(0.0, alpha, 4200.0, 0.01)[1]
        assert tyre.forces(0.0, alpha, 4200.0, 0.01)[1] == pytest.approx(exact, rel=0.03)


def test_iso_signs_and_realistic_figures(tyre):
    assert tyre.forces(0.0, 0.05, 4500.0, 0.0)[1] < 0.0  # positive slip angle, negative Fy
    assert tyre.forces(0.05, 0.0, 4500.0, 0.0)[0] > 0.0  # driving slip, positive Fx
    assert tyre.forces(0.0, 0.02, 4500.0, 0.0)[2] > 0.0  # aligning moment
    assert 60e3 < tyre.cornering_stiffness(4500.0) < 80e3
    assert tyre.peak_lateral(4500.0) / 4500.0 == pytest.approx(1.1, abs=0.05)
    assert tyre.relaxation(4500.0)[0] == pytest.approx(0.4, abs=0.01)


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
