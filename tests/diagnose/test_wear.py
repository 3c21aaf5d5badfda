"""The wear diagnosis on synthetic measurements with concealed factors: each hypothesis named
with its value (expected values from the concealed truth), a null case called consistent, an
effect outside the catalogue reported as not explained with what it follows, the noise taken
from repeated cycles."""

from __future__ import annotations

import numpy as np
import pytest

from diagnose.wear import diagnose_wear, measurement_noise
from diagnose.wear_hypotheses import WearData
from tests.diagnose import wear_cases as wc

CYCLES = ["town", "rural", "motorway", "hills", "sport", "calm"]
ABRASION = 1.7
NOISE = 0.05


def _data(cycles, factor, seed, *, noise=NOISE, surfaces=None, relative=NOISE):
    """Measured = the law's rate x abrasion x concealed factor x lognormal noise; predicted
    = the law's rate (the model without the concealed factors)."""
    rng = np.random.default_rng(seed)
    predicted = np.stack([wc.true_rate(name) for name in cycles])
    truth = np.array([[factor(i, name, w) for w in wc.WHEELS] for i, name in enumerate(cycles)])
    measured = predicted * ABRASION * truth * np.exp(rng.normal(0.0, noise, predicted.shape))
    distance = 5e6  # m: 5000 km per cycle, so weighing hardly counts
    n = measurement_noise(measured * distance, tuple(cycles), measured, relative=relative,
                          resolution=1e-3)
    severity = np.array([wc.severity(name) for name in cycles])
    speed = np.array([wc.CYCLES[name][0] for name in cycles])
    return WearData(tuple(f"c{i}" for i in range(len(cycles))), wc.WHEELS, measured,
                    predicted, n.sigma, severity, speed,
                    tuple(surfaces) if surfaces else None), n


def _only(parameters):
    (key, value), = parameters.items()
    return key, value


def test_one_wheel_worn_more_is_named_with_its_factor():
    data, noise = _data(CYCLES, lambda i, n, w: 1.4 if w == "RR" else 1.0, 1)
    d = diagnose_wear(data, noise)
    assert d.outcome == "explained" and d.mechanism == "wheel_factor"
    key, value = _only(d.parameters)
    assert value["wheel"] == "RR" and key == "wheel_factor.factor[RR]"
    assert abs(value["value"] - 1.4) < max(3 * value["error"], 0.05 * 1.4)
    assert abs(d.calibration["abrasion_factor_with_mechanism"]["value"] / ABRASION - 1) < 0.05
    assert {loc["wheel"] for loc in d.locations} == {"RR"}
    # with the factor fitted the held-out cycles are left with the noise alone
    assert d.heldout_error_after < 1.5 < d.heldout_error_before


def test_a_wheel_not_weighed_on_a_cycle_is_left_out_and_one_axle_alone_tells_no_share():
    data, noise = _data(CYCLES, lambda i, n, w: 1.4 if w == "RR" else 1.0, 1)
    measured = data.measured.copy()
    measured[2, 1] = np.nan
    sigma = data.sigma.copy()
    sigma[2, 1] = np.nan
    from dataclasses import replace

    d = diagnose_wear(replace(data, measured=measured, sigma=sigma), noise)
    assert d.mechanism == "wheel_factor" and "wheel_factor.factor[RR]" in d.parameters
    assert np.isnan(d.z_before[2, 1])
    rear = replace(data, wheels=("LR", "RR"), measured=data.measured[:, 2:],
                   predicted=data.predicted[:, 2:], sigma=data.sigma[:, 2:])
    tried = [r["hypothesis"] for r in diagnose_wear(rear, noise).ranking]
    assert "axle_share" not in tried and "wheel_factor[RR]" in tried


def test_a_severity_exponent_is_named_with_its_value():
    severity = {name: wc.severity(name) for name in CYCLES}
    centre = np.exp(np.mean(np.log(list(severity.values()))))
    data, noise = _data(CYCLES, lambda i, n, w: (severity[n] / centre) ** 0.6, 2)
    d = diagnose_wear(data, noise)
    assert d.mechanism == "severity_exponent"
    _, value = _only(d.parameters)
    assert abs(value["value"] - 0.6) < max(3 * value["error"], 0.1)


def test_a_front_rear_share_error_is_named_with_its_ratio():
    data, noise = _data(CYCLES, lambda i, n, w: 1.35 if w in ("LF", "RF") else 1.0, 3)
    d = diagnose_wear(data, noise)
    assert d.mechanism == "axle_share"
    _, value = _only(d.parameters)
    assert abs(value["value"] - 1.35) < max(3 * value["error"], 0.05 * 1.35)
    # the factor is split between the axles: the calibration is the geometric mean
    assert abs(d.calibration["abrasion_factor_with_mechanism"]["value"]
               / (ABRASION * np.sqrt(1.35)) - 1) < 0.05


def test_a_more_abrasive_surface_is_named_where_surfaces_are_labelled():
    cycles = CYCLES + ["town", "hills"]
    surfaces = ["asphalt", "chip seal"] * 4
    data, noise = _data(cycles, lambda i, n, w: 1.6 if surfaces[i] == "chip seal" else 1.0, 4,
                        surfaces=surfaces)
    d = diagnose_wear(data, noise)
    assert d.mechanism == "surface_abrasiveness"
    key, value = _only(d.parameters)
    assert value["surface"] == "chip seal"
    assert abs(value["value"] - 1.6) < max(3 * value["error"], 0.05 * 1.6)
    # without labels the hypothesis is not tried
    unlabelled, noise = _data(cycles, lambda i, n, w: 1.0, 4)
    assert "surface_abrasiveness" not in [r["hypothesis"] for r in
                                          diagnose_wear(unlabelled, noise).ranking]


@pytest.mark.parametrize("seed", range(8))
def test_measurements_the_model_explains_are_called_consistent(seed):
    data, noise = _data(CYCLES, lambda i, n, w: 1.0, 100 + seed)
    d = diagnose_wear(data, noise)
    assert d.outcome == "consistent" and d.mechanism is None and d.parameters == {}
    k = d.calibration["abrasion_factor"]
    # the calibrated abrasion factor is the concealed one within its error
    assert abs(k["value"] - ABRASION) < 4 * k["error"]


def test_an_effect_outside_the_catalogue_is_not_forced_into_a_name():
    # both left wheels wear more (no hypothesis moves a side): not explained, and the
    # residual follows the left-right position
    data, noise = _data(CYCLES, lambda i, n, w: 1.45 if w in ("LF", "LR") else 1.0, 5)
    d = diagnose_wear(data, noise)
    assert d.outcome == "unexplained" and d.mechanism is None
    assert d.features and d.features[0]["feature"] == "left vs right wheels"
    assert d.features[0]["sign"] == "+"
    assert "Not explained by the catalogue" in d.verdict


def test_the_noise_comes_from_repeated_cycles_when_there_are_some():
    cycles = ["town", "rural", "hills"] * 3
    true = 0.07
    rng = np.random.default_rng(6)
    predicted = np.stack([wc.true_rate(name) for name in cycles])
    measured = predicted * np.exp(rng.normal(0.0, true, predicted.shape))
    noise = measurement_noise(measured * 5e6, tuple(cycles), measured, resolution=0.0)
    assert "repeated cycles (24 degrees of freedom)" in noise.source
    # the pooled sample standard deviation of 24 degrees of freedom: within 3 of its standard
    # errors, sigma / sqrt(2 dof)
    assert abs(noise.relative - true) < 3 * true / np.sqrt(48)
    default = measurement_noise(measured[:3] * 5e6, tuple(cycles[:3]), measured[:3])
    assert default.relative == 0.10 and "default" in default.source
    # weighing: a 1 g resolution over 20 g lost adds (1/20)^2 to the variance
    sigma = measurement_noise(np.array([[0.02]]), ("a",), np.array([[1e-8]]), relative=0.1,
                              resolution=1e-3).sigma
    assert sigma[0, 0] == pytest.approx(np.hypot(0.1, 0.05))
