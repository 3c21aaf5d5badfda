"""The numba kernels of :mod:`parrt.kernels` against their pure-numpy twins.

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

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from parrt import kernels
from parrt.friction import FRICTION_LAWS
from parrt.model import TyreModel
from parrt.parameters import load_tyre
from parrt.stepper import trailing_band
from parrt.wear import WEAR_LAWS
from tests.reference import kernels_numpy as twin
from tests.reference.brush_numpy import _neighbour_sums
from tests.reference.solve_numpy import SOLVE_STEP_TOLERANCE
from tests.reference.wear_numpy import FORMER_POWER_LAW_CONSTANTS

ROOT = Path(__file__).resolve().parents[2]
TYRE_FILE = ROOT / "scenarios" / "tyres" / "reference_195_65_R15.yaml"
HUEMER_FILE = ROOT.parent / "shared" / "reference" / "huemer_friction_params.csv"
# Table 5 of seed 000 (Huemer law, paper units), as in ../shared/reference/
# huemer_friction_params.csv, for checkouts without the shared directory
HUEMER_TABLE5 = {"a": 5.109363, "b": -4.330187, "c": 3.411753, "n": 1.758465, "m": 10.64962,
                 "alpha": -2.016165, "beta": 5.882340}
COULOMB = {"mu_s": 1.0, "mu_d": 0.8}
# energy-rate wear of seed 000 (Table 6, ../shared/reference/wear_energy_params.csv) in SI:
# k_w [mm2/N] at a_w = 1.1017 -> 1e-3 * (1e-3)**a_w * k_w; E_w0 2.879 N mm = 2.879e-3 J of one
# contact node, whose area A_node the seed does not state (parrt.wear.SEED_000_EVOLUTION)
ENERGY_RATE = {"k_w": 1e-3 * 1e-3 ** 1.1017 * 7.783e-5, "a_w": 1.1017}
ENERGY_EVOLUTION = {**ENERGY_RATE, "E_w0": 2.879e-3, "A_node": 2e-6, "p_w": 0.03}
POWER_LAW = FORMER_POWER_LAW_CONSTANTS
ARCHARD = {"k": 2e-13}

RTOL = 1e-10
FZ = 4500.0  # N
PITCH = 0.01  # m: a small grid
ROWS = 4
SPEED = 10.0  # m/s

FRICTION_NAMES = ("none", "savkoor", "huemer", "coulomb")
WEAR_NAMES = ("none", "power_law", "power_law_sliding_distance", "energy_rate",
              "energy_rate_evolution", "archard")


# --------------------------------------------------------------------------------------------
# parameter sets and models


def huemer_values() -> dict[str, float]:
    """Huemer parameters from the shared reference CSV (Table 5 of seed 000)."""
    if not HUEMER_FILE.is_file():
        return dict(HUEMER_TABLE5)
    with HUEMER_FILE.open() as handle:
        rows = [line for line in handle if not line.startswith("#")]
    record = next(csv.DictReader(rows))
    return {key: float(value) for key, value in record.items()}


@pytest.fixture(scope="module")
def tyre():
    """The reference 195/65 R15 tyre."""
    return load_tyre(TYRE_FILE)


def friction_choice(tyre, name: str) -> dict[str, float]:
    """Parameter values of a friction law for the tests."""
    return {"none": {}, "savkoor": dict(tyre.friction.values), "huemer": huemer_values(),
            "coulomb": COULOMB}[name]


def wear_choice(tyre, name: str) -> dict[str, float]:
    """Parameter values of a wear law for the tests."""
    return {"none": {}, "power_law": POWER_LAW, "power_law_sliding_distance": POWER_LAW,
            "energy_rate": ENERGY_RATE, "energy_rate_evolution": ENERGY_EVOLUTION,
            "archard": ARCHARD}[name]


def friction_law(tyre, name: str) -> tuple[int, np.ndarray]:
    """Code and packed parameters of a friction law."""
    law = FRICTION_LAWS.get(name)
    return law.code, law.pack(friction_choice(tyre, name))


def wear_law(tyre, name: str) -> tuple[int, np.ndarray]:
    """Code and packed parameters of a wear law."""
    law = WEAR_LAWS.get(name)
    return law.code, law.pack(wear_choice(tyre, name))


_MODELS: dict[tuple[str, str, float], TyreModel] = {}


def small_model(tyre, friction: str, wear: str = "power_law",
                coupling: float | None = None) -> TyreModel:
    """The reference tyre on a 10 mm x 4 row grid with the given laws (cached)."""
    key = (friction, wear, -1.0 if coupling is None else coupling)
    if key not in _MODELS:
        chosen = (tyre.with_law("friction", friction, **friction_choice(tyre, friction))
                  .with_law("wear", wear, **wear_choice(tyre, wear)))
        if coupling is not None:
            chosen = chosen.replace(neighbour_coupling=coupling)
        _MODELS[key] = TyreModel(chosen, pitch=PITCH, rows=ROWS)
    return _MODELS[key]


def law_codes_of(model: TyreModel) -> tuple[int, np.ndarray, np.ndarray, int, np.ndarray]:
    """Friction code, parameters and table, wear code and parameters of a model."""
    return (model.friction_code, model.friction_params, model.friction_table, model.wear_code,
            model.wear_params)


def scaled_close(actual, desired, scale, *, rtol: float = RTOL, floor: float = 1e-12,
                 err_msg: str = "") -> float:
    """``assert_allclose`` with ``atol = floor * scale``; return the largest relative error."""
    actual = np.asarray(actual, dtype=float)
    desired = np.asarray(desired, dtype=float)
    # |a - d| <= floor scale + rtol |d|, with a per-element scale
    np.testing.assert_allclose(actual / scale, desired / scale, rtol=rtol, atol=floor,
                               err_msg=err_msg)
    return max_relative(actual, desired)


def max_relative(actual, desired) -> float:
    """Largest ``|a - d| / max(|a|, |d|)`` over the non-zero entries (0 if none)."""
    actual = np.asarray(actual, dtype=float)
    desired = np.asarray(desired, dtype=float)
    size = np.maximum(np.abs(actual), np.abs(desired))
    nonzero = size > 0.0
    if not nonzero.any():
        return 0.0
    return float(np.max(np.abs(actual - desired)[nonzero] / size[nonzero]))


def scalar_map(function, *arrays):
    """Call a scalar kernel element by element; stack its (tuple) results."""
    out = [function(*values) for values in zip(*(np.ravel(a) for a in arrays), strict=True)]
    return np.array(out, dtype=float)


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
def compare_states(state_k, state_t, context: str) -> dict[str, float]:
    """Assert two brush-layer states agree; return the largest relative differences."""
    kin_k, flags_k, energy_k, wear_k = state_k
    kin_t, flags_t, energy_t, wear_t = state_t
    np.testing.assert_array_equal(flags_k, flags_t, err_msg=context)
    errors = {
        "deflection": scaled_close(kin_k[..., :2], kin_t[..., :2], 1.0, floor=1e-14,
                                   err_msg=context),
        "velocity": scaled_close(kin_k[..., 2:], kin_t[..., 2:], 1.0, err_msg=context),
        "pass_energy": scaled_close(energy_k, energy_t, np.abs(energy_k).max(),
                                    err_msg=context),
        "wear_mass": scaled_close(wear_k, wear_t, np.abs(wear_k).max(), err_msg=context),
    }
    return errors


def compare_totals(totals_k, totals_t, context: str) -> float:
    """Assert two sets of totals agree; return the largest relative difference."""
    fz = max(abs(float(np.max(np.abs(np.atleast_2d(totals_k)[:, kernels.TOTAL_FZ])))), 1.0)
    scale = np.full(kernels.N_TOTALS, fz)
    scale[[kernels.TOTAL_MZ, kernels.TOTAL_MX]] = 0.1 * fz
    scale[kernels.TOTAL_EXIT_ENERGY] = fz * 1e-5  # J: a load over a 10 um deflection
    scale[[kernels.TOTAL_SLIDING, kernels.TOTAL_CONTACT]] = 1.0
    scale[kernels.TOTAL_WEAR_MASS] = max(
        float(np.max(np.abs(np.atleast_2d(totals_k)[:, kernels.TOTAL_WEAR_MASS]))), 1e-300)
    return scaled_close(totals_k, totals_t, scale, err_msg=context)


def stick_slip_counts(kinematics: np.ndarray, flags: np.ndarray, theta_index: np.ndarray
                      ) -> tuple[int, int]:
    """Brushes of the window in contact that stick (tip at rest) and that slide."""
    in_contact = flags[theta_index] == kernels.IN
    resting = np.all(kinematics[theta_index][..., 2:] == 0.0, axis=-1)
    return int(np.sum(in_contact & resting)), int(np.sum(in_contact & ~resting))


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
