"""The numba kernels of :mod:`parrt.kernels` against their pure-numpy twins: the law kernels
(:mod:`~parrt.kernels.friction`, :mod:`~parrt.kernels.solve`, :mod:`~parrt.kernels.wear` against
``friction_numpy``, ``solve_numpy``, ``wear_numpy``) and the constants the twins declare.

The brush layer's kernels are compared in ``test_kernel_twins_brush.py``, the structure and the
time loop in ``test_kernel_twins_loop.py``; what they share is in ``twin_cases.py``.


The twins (``tests/reference``) are written from the kernels' documented physics and algorithms
with array operations; here both are run on the same random inputs (fixed seeds) and must agree
to 1e-10 relative. The states are chosen to be hard: brushes just below and just above the
friction limit, entering and leaving the patch, on the sub-stepped edge bands, every friction
law (Savkoor with the reference tyre's parameters, Huemer with Table 5 of seed 000, Coulomb with
``mu_s > mu_d``, none), every wear law, neighbour coupling on and off; and every test checks
that its inputs really contain what it is about (sticking and sliding brushes, entries, exits),
so that it cannot pass vacuously.

Where a value can be exactly zero, or is ill-conditioned by construction (the sliding speed of
a brush a hair above the friction limit is a difference of nearly equal forces), an absolute
tolerance on the quantity's physical scale is added; it is stated at each comparison.
"""

from __future__ import annotations

import numpy as np
import pytest

from parrt import kernels
from tests.parrt.twin_cases import (
    COULOMB,
    FRICTION_NAMES,
    RTOL,
    WEAR_NAMES,
    friction_law,
    scalar_map,
    wear_law,
)
from tests.reference import kernels_numpy as twin
from tests.reference.solve_numpy import SOLVE_STEP_TOLERANCE

# --------------------------------------------------------------------------------------------
# constants and layouts


def test_twin_constants_are_the_documented_kernel_constants():
    """The numerical constants the twins declare for themselves (edge sub-steps, table range,
    solve tolerances, pressure floor) equal the kernels'. (The array slots and law codes are
    not twinned: both import them from where they are declared.)"""
    names = ["EDGE_SUBSTEPS", "TABLE_LOG_SPEED_MIN", "TABLE_LOG_SPEED_MAX",
             "TABLE_LOG_SPEED_STEP", "SOLVE_MAX_ITERATIONS", "SOLVE_STEP_TOLERANCE",
             "BRACKET_LOG_WIDTH", "PRESSURE_FLOOR"]
    for name in names:
        assert getattr(twin, name) == getattr(kernels, name), name


# --------------------------------------------------------------------------------------------
# friction laws


def random_pressures(rng: np.random.Generator, n: int) -> np.ndarray:
    """Rubber pressures [Pa] from 0 (patch edge, below the floor) to 3 MPa."""
    return np.concatenate([[0.0, 0.3, 1.0, 1.5, 3e5], 10 ** rng.uniform(-1.0, 6.5, n)])


@pytest.mark.parametrize("name", FRICTION_NAMES)
def test_pressure_factor_and_static_friction(tyre, name):
    """pressure_factor, static_coefficient and static_friction over pressures."""
    code, params = friction_law(tyre, name)
    rng = np.random.default_rng(11)
    pressure = random_pressures(rng, 400)
    factor_k = scalar_map(lambda p: kernels.pressure_factor(code, params, p), pressure)
    factor_t = twin.pressure_factor(code, params, pressure)
    np.testing.assert_allclose(factor_k, factor_t, rtol=RTOL, atol=0.0)
    static_k = scalar_map(lambda f: kernels.static_coefficient(code, params, f), factor_t)
    np.testing.assert_allclose(static_k, twin.static_coefficient(code, params, factor_t),
                               rtol=RTOL, atol=0.0)
    friction_k = scalar_map(lambda p: kernels.static_friction(code, params, p), pressure)
    np.testing.assert_allclose(friction_k, twin.static_friction(code, params, pressure),
                               rtol=RTOL, atol=0.0)
    # the laws' documented static limits
    expected = {"none": 0.0, "huemer": 0.0, "coulomb": COULOMB["mu_s"]}
    if name in expected:
        assert np.all(friction_k == expected[name])
    else:
        assert np.all(friction_k > 0.0)


@pytest.mark.parametrize("name", FRICTION_NAMES)
def test_speed_and_friction_coefficient(tyre, name):
    """speed_coefficient and friction_coefficient over pressures and sliding speeds."""
    code, params = friction_law(tyre, name)
    rng = np.random.default_rng(12)
    n = 500
    pressure = 10 ** rng.uniform(3.0, 6.3, n)
    speed = 10 ** rng.uniform(-12.0, 2.4, n)
    factor = twin.pressure_factor(code, params, pressure)
    result_k = scalar_map(lambda f, v: kernels.speed_coefficient(code, params, f, v), factor,
                          speed)
    mu_t, dmu_t = twin.speed_coefficient(code, params, factor, speed)
    np.testing.assert_allclose(result_k[:, 0], mu_t, rtol=RTOL, atol=0.0)
    # the derivative vanishes at Savkoor's peak: atol 1e-14 s/m (mu changes by 1e-14 per m/s)
    np.testing.assert_allclose(result_k[:, 1], dmu_t, rtol=RTOL, atol=1e-14)
    result_k = scalar_map(lambda p, v: kernels.friction_coefficient(code, params, p, v),
                          pressure, speed)
    mu_t, dmu_t = twin.friction_coefficient(code, params, pressure, speed)
    np.testing.assert_allclose(result_k[:, 0], mu_t, rtol=RTOL, atol=0.0)
    np.testing.assert_allclose(result_k[:, 1], dmu_t, rtol=RTOL, atol=1e-14)
    # mu_d tends to the static coefficient as the speed vanishes (Huemer's as v**(2/m), slowly),
    # except for Coulomb, which declares both
    slow = twin.friction_coefficient(code, params, pressure, 1e-30)[0]
    static = twin.static_friction(code, params, pressure)
    if name == "huemer":
        assert np.all(static == 0.0) and np.all((slow > 0.0) & (slow < 1e-4))
    elif name == "coulomb":
        assert np.all(slow == COULOMB["mu_d"]) and np.all(static == COULOMB["mu_s"])
    else:
        np.testing.assert_allclose(slow, static, rtol=1e-9, atol=0.0)


@pytest.mark.parametrize("name", FRICTION_NAMES)
def test_friction_table_and_tabulated_coefficient(tyre, name):
    """friction_table node by node, tabulated_coefficient inside and outside the table, and
    the table against the exact law in z = ln s (log_speed_coefficient)."""
    code, params = friction_law(tyre, name)
    table_k = kernels.friction_table(code, params)
    table_t = twin.friction_table(code, params)
    assert table_k.shape == table_t.shape
    # d shape/dz vanishes at Savkoor's peak and at the slow end: atol 1e-15
    np.testing.assert_allclose(table_k, table_t, rtol=RTOL, atol=1e-15)

    rng = np.random.default_rng(13)
    n = 2000
    z = np.concatenate([rng.uniform(np.log(1e-14), np.log(400.0), n),
                        table_k[0, 0] + table_k[0, 1] * np.arange(0.0, 6668.0, 97.0),
                        [table_k[0, 0], np.log(300.0), -40.0, 10.0]])
    factor = twin.pressure_factor(code, params, 10 ** rng.uniform(3.0, 6.3, z.size))
    result_k = scalar_map(lambda f, zz: kernels.tabulated_coefficient(table_k, f, zz), factor, z)
    mu_t, slope_t, curvature_t = twin.tabulated_coefficient(table_k, factor, z)
    np.testing.assert_allclose(result_k[:, 0], mu_t, rtol=RTOL, atol=0.0)
    # the Hermite slope differences nodal values 0.005 apart: it carries rounding of
    # eps |mu| / dz ~ 1e-13 whatever the formula, so atol 1e-12 |factor|
    np.testing.assert_allclose(result_k[:, 1], slope_t, rtol=RTOL, atol=1e-12 * factor.max())
    # the curvature differences them once more (0.005 apart): atol 1e-9 |factor|
    np.testing.assert_allclose(result_k[:, 2], curvature_t, rtol=RTOL, atol=1e-9 * factor.max())
    # outside the table the end values hold with zero slope
    outside = (z <= table_k[0, 0]) | (z >= table_k[0, 0] + table_k[0, 1] * (table_k.shape[0]
                                                                            - 2))
    assert outside.sum() >= 3 and np.all(result_k[outside, 1:] == 0.0)

    # the documented accuracy of the table: the law to ~1e-13 relative
    inside = ~outside
    mu_exact, slope_exact = twin.log_speed_coefficient(code, params, factor[inside], z[inside])
    np.testing.assert_allclose(result_k[inside, 0], mu_exact, rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(result_k[inside, 1], slope_exact, rtol=0.0,
                               atol=1e-9 * max(np.abs(slope_exact).max(), 1e-300))
    # the Hermite curvature is linear within a cell: the law's to first order in the spacing
    delta = 1e-5
    def exact_slope(zz):
        return twin.log_speed_coefficient(code, params, factor[inside], zz)[1]

    curvature_exact = (exact_slope(z[inside] + delta) - exact_slope(z[inside] - delta)) / (
        2.0 * delta)
    np.testing.assert_allclose(result_k[inside, 2], curvature_exact, rtol=0.0,
                               atol=1e-2 * max(np.abs(curvature_exact).max(), 1e-300))
    # log_speed_coefficient is the kernel's speed coefficient in z
    exact_k = scalar_map(lambda f, zz: kernels.speed_coefficient(code, params, f, np.exp(zz)),
                         factor[inside], z[inside])
    np.testing.assert_allclose(exact_k[:, 0], mu_exact, rtol=RTOL, atol=0.0)
    np.testing.assert_allclose(exact_k[:, 1] * np.exp(z[inside]), slope_exact, rtol=RTOL,
                               atol=1e-14)


def sliding_inputs(code: int, params: np.ndarray, rng: np.random.Generator, n: int):
    """Random sliding-speed problems: drives from a hair (1e-12) to 5x above the static limit,
    guesses 0 (was sticking) or from 1e-9 to 10 m/s."""
    factor = twin.pressure_factor(code, params, 10 ** rng.uniform(3.5, 6.2, n))
    normal = rng.uniform(1.0, 200.0, n)
    admittance = 10 ** rng.uniform(0.0, 3.0, n)
    limit = twin.static_coefficient(code, params, factor) * normal
    close = rng.random(n) < 0.5
    ratio = np.where(close, 1.0 + 10 ** rng.uniform(-12.0, -1.0, n), rng.uniform(1.0, 5.0, n))
    drive = np.where(limit > 0.0, limit * ratio,
                     normal * 10 ** rng.uniform(-6.0, 0.5, n))
    guess = np.where(rng.random(n) < 0.5, 0.0, 10 ** rng.uniform(-9.0, 1.0, n))
    return factor, normal, admittance, drive, guess


@pytest.mark.parametrize("name", FRICTION_NAMES)
def test_sliding_speed(tyre, name):
    """sliding_speed: the same safeguarded Newton sequence element by element."""
    code, params = friction_law(tyre, name)
    table = kernels.friction_table(code, params)
    rng = np.random.default_rng(14)
    inputs = sliding_inputs(code, params, rng, 3000)
    result_k = scalar_map(
        lambda f, fn, y, d, g: kernels.sliding_speed(code, params, table, f, fn, y, d, g),
        *inputs)
    speed_t, mu_t = twin.sliding_speed(code, params, table, *inputs)
    _, _, admittance, drive, _ = inputs
    top = drive / admittance  # the top of the bracket: the speed's natural scale
    # a hair above the limit the speed solves Y s = drive - mu F_n, a difference of nearly
    # equal forces: it is only defined to ~eps drive / Y, so atol 1e-12 of the bracket top
    np.testing.assert_allclose(result_k[:, 0] / top, speed_t / top, rtol=RTOL, atol=1e-12)
    np.testing.assert_allclose(result_k[:, 1], mu_t, rtol=RTOL, atol=0.0)
    assert np.all(result_k[:, 0] >= 0.0) and np.all(result_k[:, 0] <= top)
    if name in ("savkoor", "huemer"):
        # far below the bracket top (roots near the bottom of the bracket, or none, where the
        # solve bisects down to it) compare ln s: within the solve's own step tolerance in z
        np.testing.assert_allclose(np.log(result_k[:, 0]), np.log(speed_t), rtol=0.0,
                                   atol=2.0 * SOLVE_STEP_TOLERANCE)
    if name in ("savkoor", "huemer"):
        # the inputs exercise the guessed, the static and the default starts
        assert np.sum(inputs[4] > 0.0) > 100 and np.sum(inputs[4] == 0.0) > 100


@pytest.mark.parametrize("name", FRICTION_NAMES)
def test_solve_sliding_batch(tyre, name):
    """solve_sliding_batch (what the brush layer uses) agrees with the twin's solve, and with
    the scalar kernel to rounding."""
    code, params = friction_law(tyre, name)
    table = kernels.friction_table(code, params)
    rng = np.random.default_rng(16)
    inputs = sliding_inputs(code, params, rng, 3000)
    n = inputs[0].size
    packed = np.zeros((kernels.SLIDE_FIELDS, n))
    for row, values in zip((kernels.S_FACTOR, kernels.S_NORMAL, kernels.S_ADMITTANCE,
                            kernels.S_DRIVE, kernels.S_GUESS), inputs, strict=True):
        packed[row] = values
    work = np.zeros((kernels.SOLVE_WORK_FIELDS, n))
    peak_z, width = kernels.log_speed_shape(code, params)
    kernels.solve_sliding_batch(code, params, table, peak_z, width, n, packed, work,
                                np.zeros(n, dtype=np.int64))
    speed_t, mu_t = twin.sliding_speed(code, params, table, *inputs)
    top = inputs[3] / inputs[2]
    # the same tolerances as test_sliding_speed
    np.testing.assert_allclose(work[kernels.W_SPEED] / top, speed_t / top, rtol=RTOL,
                               atol=1e-12)
    np.testing.assert_allclose(work[kernels.W_MU], mu_t, rtol=RTOL, atol=0.0)
    scalar = scalar_map(
        lambda f, fn, y, d, g: kernels.sliding_speed(code, params, table, f, fn, y, d, g),
        *inputs)
    np.testing.assert_allclose(work[kernels.W_SPEED], scalar[:, 0], rtol=1e-14, atol=0.0)
    np.testing.assert_allclose(work[kernels.W_MU], scalar[:, 1], rtol=1e-14, atol=0.0)


def test_sliding_speed_friction_never_exceeds_the_force_to_stick(tyre):
    """The returned speed and coefficient satisfy ``Y s + mu F_n = drive`` also for a brush
    that the Huemer law lets creep at less than the table's slowest speed."""
    code, params = friction_law(tyre, "huemer")
    table = kernels.friction_table(code, params)
    factor = kernels.pressure_factor(code, params, 3e5)
    normal, admittance = 80.0, 20.0
    for drive in (0.1, 1.0, 2.0):  # N, below factor * mu(1e-12 m/s) * F_n = 2.9 N
        speed, mu = kernels.sliding_speed(code, params, table, factor, normal, admittance,
                                          drive, 0.0)
        assert admittance * speed + mu * normal == pytest.approx(drive, rel=1e-8)


# --------------------------------------------------------------------------------------------
# wear laws


@pytest.mark.parametrize("name", WEAR_NAMES)
def test_wear_mass_increment(tyre, name):
    """wear_mass_increment for every wear law, with zero and negative frictional powers."""
    code, params = wear_law(tyre, name)
    rng = np.random.default_rng(15)
    n = 600
    power = np.where(rng.random(n) < 0.2, -rng.uniform(0.0, 1.0, n) * (rng.random(n) < 0.5),
                     10 ** rng.uniform(-9.0, 3.0, n))
    normal = rng.uniform(0.1, 200.0, n)
    area = rng.uniform(1e-4, 4e-4, n)
    width = rng.uniform(0.01, 0.04, n)
    speed = np.where(power > 0.0, 10 ** rng.uniform(-9.0, 1.0, n), 0.0)
    covered = rng.uniform(0.0, 2.0, n)
    pass_energy = 10 ** rng.uniform(-6.0, 1.0, n)
    dt = 10 ** rng.uniform(-6.0, -3.0, n)
    rho = 1150.0
    mass_k = np.array([kernels.wear_mass_increment(code, params, power[q], normal[q], area[q],
                                                   width[q], speed[q], covered[q],
                                                   pass_energy[q], rho, dt[q])
                       for q in range(n)])
    mass_t = twin.wear_mass_increment(code, params, power, normal, area, width, speed, covered,
                                      pass_energy, rho, dt)
    np.testing.assert_allclose(mass_k, mass_t, rtol=RTOL, atol=0.0)
    assert np.all(mass_k[power <= 0.0] == 0.0) and np.sum(power <= 0.0) > 50
    if name != "none":
        assert np.all(mass_k[power > 0.0] > 0.0)
