"""The foundation footprint's numba kernels (:mod:`parrt.kernels.foundation`) against their
pure-numpy twin (``tests/reference/foundation_numpy.py``, scipy's ``brentq`` for the load
balance), and the solved footprint against the same model assembled from the twin.

The cases span what a lap asks of the footprint: light to heavy loads, camber tilts that lift a
shoulder out of contact, a worn centre, a soft and a stiff belt; each case checks that it holds
what it is about (a lifted row, a row in point contact where there is one).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from parrt.footprint import GRID_STEP, Foundation, crown_gap, solve_footprint
from parrt.grid import build_grid
from parrt.kernels import foundation as kernel
from tests.reference import foundation_numpy as twin

CASES = [  # (load [N], tilt [rad], worn centre depth [m], EJ [N m2] or None)
    (300.0, 0.0, 0.0, None),
    (4500.0, 0.0, 0.0, None),
    (4500.0, math.radians(4.0), 0.0, None),
    (2500.0, -math.radians(8.0), 0.0, None),
    (4500.0, 0.0, 1.5e-3, None),
    (9000.0, math.radians(2.0), 0.5e-3, 0.1),
    (4500.0, 0.0, 0.0, 2.0),
]


def _inputs(tyre, fz, tilt, worn, ej):
    tyre = tyre if ej is None else tyre.replace(EJ=ej)
    grid = build_grid(tyre)
    v = tyre.values
    worn_rows = worn * np.cos(np.pi * grid.y_centres / v["tread_width"]) ** 2 if worn else None
    modulus = Foundation.modulus(tyre, tyre.footprint.values, grid.y_centres, grid.y_widths)
    beta = (modulus * v["tread_width"] / (4.0 * v["EJ"])) ** 0.25
    gap = crown_gap(np.zeros(1), grid.y_centres, v["unloaded_radius"], v["crown_radius"],
                    tilt, worn_rows)[0]
    return tyre, grid, worn_rows, modulus, beta, gap


@pytest.mark.parametrize("fz, tilt, worn, ej", CASES)
def test_the_load_balance_and_the_pressure_grid(reference_tyre, fz, tilt, worn, ej):
    tyre, grid, _, modulus, beta, gap = _inputs(reference_tyre, fz, tilt, worn, ej)
    radius = tyre["unloaded_radius"]
    approach = kernel.foundation_approach(gap, grid.y_widths, radius, modulus, beta, fz)
    expected = twin.foundation_approach(gap, grid.y_widths, radius, modulus, beta, fz)
    # both close the bracket to 1e-13 m plus 4 eps relative
    assert approach == pytest.approx(expected, abs=3e-13, rel=1e-14)
    # the load the kernel's approach carries, by the twin's formulas
    assert twin.carried_load(approach, gap, grid.y_widths, radius, modulus, beta) \
        == pytest.approx(fz, rel=1e-8)
    rows = expected - gap
    half, edge, total = kernel.belt_rows(rows, radius, modulus, beta)
    for got, want in zip((half, edge, total), twin.belt_row_loads(rows, radius, modulus, beta),
                         strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-18)
    x = GRID_STEP * np.arange(-int(np.ceil((half.max() + 0.02) / GRID_STEP)),
                              int(np.ceil((half.max() + 0.02) / GRID_STEP)) + 1)
    spread = max(int(round(tyre["tread_depth"] / GRID_STEP)), 1)
    arguments = (x, rows, half, edge, radius, modulus, tyre["tread_depth"], GRID_STEP, spread)
    pressure = kernel.foundation_pressure(*arguments)
    np.testing.assert_allclose(pressure, twin.foundation_pressure(*arguments), rtol=1e-10,
                               atol=1e-9 * pressure.max())
    for got, want in zip(kernel.row_extents(x, pressure), twin.row_extents(x, pressure),
                         strict=True):
        np.testing.assert_array_equal(got, want)
    if tilt and abs(tilt) > 0.1:
        assert np.any(rows <= 0.0), "a shoulder lifted out of contact"


def test_a_row_in_point_contact_carries_its_edge_load(reference_tyre):
    """A row whose approach is too small for the belt to lie on the road (``half`` 0) still
    carries the foundation's load, on one grid node; the twin agrees."""
    tyre, grid, _, modulus, beta, _ = _inputs(reference_tyre, 4500.0, 0.0, 0.0, None)
    radius = tyre["unloaded_radius"]
    rows = np.array([0.0, 1e-6, 1e-4, 5e-3])
    half, edge, total = kernel.belt_rows(rows, radius, modulus, beta)
    assert half[1] == 0.0 and edge[1] > 0.0 and half[3] > 0.0 and total[0] == 0.0
    x = GRID_STEP * np.arange(-80, 81)
    arguments = (x, rows, half, edge, radius, modulus, tyre["tread_depth"], GRID_STEP, 8)
    pressure = kernel.foundation_pressure(*arguments)
    np.testing.assert_allclose(pressure, twin.foundation_pressure(*arguments), rtol=1e-10,
                               atol=1e-9 * pressure.max())
    # the triangle keeps the load: the grid's sum is that of the unspread pressure, and within
    # the 1 mm grid's sampling of the parabola it is the row's total load per width
    narrow = kernel.foundation_pressure(*arguments[:-1], 1)
    np.testing.assert_allclose(pressure.sum(axis=0), narrow.sum(axis=0), rtol=1e-12)
    np.testing.assert_allclose(pressure.sum(axis=0) * GRID_STEP, total, rtol=1e-2)


def test_a_load_the_crown_cannot_carry_is_refused(reference_tyre):
    tyre, grid, _, modulus, beta, gap = _inputs(reference_tyre, 4500.0, 0.0, 0.0, None)
    radius = tyre["unloaded_radius"]
    assert math.isnan(kernel.foundation_approach(gap, grid.y_widths, radius, modulus, beta,
                                                 1e12))
    assert math.isnan(twin.foundation_approach(gap, grid.y_widths, radius, modulus, beta, 1e12))
    from toolbox.inputs import InputError

    with pytest.raises(InputError, match="cannot carry"):
        solve_footprint(tyre, grid.y_centres, grid.y_widths, 1e12)


@pytest.mark.parametrize("fz, tilt, worn, ej", CASES[1::2])
def test_the_solved_footprint_is_the_twins(reference_tyre, fz, tilt, worn, ej):
    """:func:`parrt.footprint.solve_footprint` against the foundation model assembled from the
    twin's pieces: the same grid, pressure to 1e-9, the same contact ends."""
    tyre, grid, worn_rows, modulus, beta, gap = _inputs(reference_tyre, fz, tilt, worn, ej)
    v = tyre.values
    radius = v["unloaded_radius"]
    footprint = solve_footprint(tyre, grid.y_centres, grid.y_widths, fz, tilt, worn_rows)
    approach = twin.foundation_approach(gap, grid.y_widths, radius, modulus, beta, fz)
    rows = approach - gap
    half, edge, _ = twin.belt_row_loads(rows, radius, modulus, beta)
    n = int(np.ceil((half.max() + v["tread_depth"] + 3 * GRID_STEP) / GRID_STEP))
    x = GRID_STEP * np.arange(-n, n + 1)
    pressure = twin.foundation_pressure(x, rows, half, edge, radius, modulus, v["tread_depth"],
                                        GRID_STEP, max(int(round(v["tread_depth"] / GRID_STEP)),
                                                       1))
    pressure *= fz / (np.sum(pressure * grid.y_widths[None, :]) * GRID_STEP)
    assert footprint.x0 == pytest.approx(x[0], abs=1e-15)
    np.testing.assert_allclose(footprint.pressure, pressure, rtol=1e-9,
                               atol=1e-9 * pressure.max())
    lead, trail = twin.row_extents(x, pressure)
    np.testing.assert_array_equal(footprint.lead, lead)
    np.testing.assert_array_equal(footprint.trail, trail)
    assert footprint.penetration == pytest.approx(approach, abs=3e-13)
