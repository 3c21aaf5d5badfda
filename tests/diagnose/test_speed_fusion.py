"""The speed fused from the speed sensor and the accelerometer.

Checked against (1) the same Gaussian model solved as one sparse weighted least-squares problem
(the smoother's posterior mean is that problem's minimiser, a derivation independent of the
recursion), and (2) a drive with a grade the accelerometer reads and the speed does not show,
whose true speed is known.
"""

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.linalg import spsolve

from diagnose.speed_fusion import PRIOR_DRIFT, PRIOR_SPEED, fused_speed


def _least_squares(time, speed, accel, speed_noise, accel_noise, rate):
    """Minimiser over (u_0..u_n-1, d_0..d_n-1) of the model's negative log-posterior:
    speed samples, the integrated accelerometer between samples, the drift's random walk and
    the prior on the first speed and drift, each weighted by its inverse variance."""
    n = time.size
    h = np.diff(time)
    rows, cols, vals, rhs, weights = [], [], [], [], []
    eq = 0

    def add(terms, value, sigma):
        nonlocal eq
        for col, coef in terms:
            rows.append(eq)
            cols.append(col)
            vals.append(coef)
        rhs.append(value)
        weights.append(1.0 / sigma)
        eq += 1

    u = lambda k: k  # noqa: E731
    d = lambda k: n + k  # noqa: E731
    add([(u(0), 1.0)], speed[0], PRIOR_SPEED)
    add([(d(0), 1.0)], 0.0, PRIOR_DRIFT)
    for k in range(n):
        add([(u(k), 1.0)], speed[k], speed_noise)
    for k in range(n - 1):
        # u_{k+1} - u_k + h d_k = h a_k, with the accelerometer's noise integrated over h
        add([(u(k + 1), 1.0), (u(k), -1.0), (d(k), h[k])], h[k] * accel[k],
            h[k] * accel_noise)
        add([(d(k + 1), 1.0), (d(k), -1.0)], 0.0, rate * np.sqrt(h[k]))
    w = np.asarray(weights)
    a = coo_matrix((vals, (rows, cols)), shape=(eq, 2 * n)).tocsr()
    aw = a.multiply(w[:, None]).tocsr()
    bw = np.asarray(rhs) * w
    x = spsolve((aw.T @ aw).tocsc(), aw.T @ bw)
    return x[:n], x[n:]


def test_smoother_is_the_least_squares_posterior_mean():
    rng = np.random.default_rng(3)
    time = np.cumsum(rng.uniform(0.015, 0.025, 400))  # uneven steps, as a logger's jitter
    true_speed = 15.0 + 3.0 * np.sin(0.4 * time)
    speed = true_speed + rng.normal(0.0, 0.2, time.size)
    accel = np.gradient(true_speed, time) + 0.3 + rng.normal(0.0, 0.05, time.size)
    fused, drift, rate = fused_speed(time, speed, accel, speed_noise=0.2, accel_noise=0.05,
                                     drift_rates=(0.05,))
    ref_speed, ref_drift = _least_squares(time, speed, accel, 0.2, 0.05, 0.05)
    assert rate == 0.05
    assert np.max(np.abs(fused - ref_speed)) < 1e-8
    assert np.max(np.abs(drift - ref_drift)) < 1e-8


def _drive(grade_on: bool):
    """60 s at about 20 m/s, speeding up and slowing down; with ``grade_on`` a 4 % climb over
    300-500 m and a 4 % descent over 700-900 m. The accelerometer reads du/dt + g sin(grade)
    plus a 0.05 m/s2 bias and noise, the speed sensor u with noise."""
    g = 9.81
    rng = np.random.default_rng(7)
    dt = 0.02
    time = np.arange(0.0, 60.0, dt)
    du = 0.8 * np.sin(2 * np.pi * time / 12.0)
    true_speed = 20.0 + np.concatenate(([0.0], np.cumsum(0.5 * (du[1:] + du[:-1]) * dt)))
    distance = np.concatenate(([0.0], np.cumsum(true_speed[1:] * dt)))
    grade = np.where((distance > 300.0) & (distance < 500.0), 0.04,
                     np.where((distance > 700.0) & (distance < 900.0), -0.04, 0.0))
    grade = grade if grade_on else np.zeros_like(grade)
    accel = du + g * np.sin(grade) + 0.05 + rng.normal(0.0, 0.03, time.size)
    speed = true_speed + rng.normal(0.0, 0.15, time.size)
    return time, true_speed, distance, speed, accel


def _best_moving_average(speed, true_speed):
    """RMS error of the best centred moving average of the speed alone, 0.2 s to 4 s wide
    (ends left out)."""
    inner = slice(100, -100)
    return min(np.sqrt(np.mean((np.convolve(speed, np.ones(w) / w, mode="same")
                                - true_speed)[inner] ** 2)) for w in range(11, 202, 10))


def test_accelerometer_beats_the_speed_sensor_alone_on_a_flat_road():
    """Optimal-filter theory for a random-walk speed (step variance (h s_a)^2) seen in
    white noise s_v gives a filtered variance of about s_v h s_a, here (0.0095 m/s)^2; the
    best moving average of the speed alone does about three times worse."""
    time, true_speed, _, speed, accel = _drive(False)
    fused, drift, _ = fused_speed(time, speed, accel, speed_noise=0.15, accel_noise=0.03)
    error = np.sqrt(np.mean((fused - true_speed)[100:-100] ** 2))
    assert error < np.sqrt(0.15 * 0.02 * 0.03)
    assert error < 0.4 * _best_moving_average(speed, true_speed)
    assert np.median(drift) == pytest.approx(0.05, abs=0.01)  # the bias found


def test_grade_read_by_the_accelerometer_leaves_the_speed_unbiased():
    """The grade's g sin(grade) is read by the accelerometer and not by the speed: the drift
    finds it, and the fused speed still beats the speed sensor alone."""
    time, true_speed, distance, speed, accel = _drive(True)
    fused, drift, _ = fused_speed(time, speed, accel, speed_noise=0.15, accel_noise=0.03)
    error = np.sqrt(np.mean((fused - true_speed)[100:-100] ** 2))
    assert error < _best_moving_average(speed, true_speed)
    climbing = (distance > 350.0) & (distance < 480.0)
    assert np.median(drift[climbing]) == pytest.approx(9.81 * 0.04 + 0.05, abs=0.05)
    assert np.median(drift[distance < 250.0]) == pytest.approx(0.05, abs=0.05)


def test_missing_speed_samples_are_bridged_by_the_accelerometer():
    rng = np.random.default_rng(1)
    time = np.arange(0.0, 20.0, 0.02)
    true_speed = 10.0 + 0.5 * time
    accel = np.full(time.size, 0.5) + rng.normal(0.0, 0.02, time.size)
    speed = true_speed + rng.normal(0.0, 0.1, time.size)
    speed[400:600] = np.nan  # a 4 s dropout
    fused, _, _ = fused_speed(time, speed, accel, speed_noise=0.1, accel_noise=0.02)
    assert np.max(np.abs(fused[400:600] - true_speed[400:600])) < 0.1


@pytest.mark.parametrize("bad", ["backwards", "nan_accel", "no_speed"])
def test_bad_inputs_are_refused(bad):
    time = np.arange(0.0, 1.0, 0.1)
    speed = np.ones_like(time)
    accel = np.zeros_like(time)
    if bad == "backwards":
        time = time[::-1].copy()
    elif bad == "nan_accel":
        accel[3] = np.nan
    else:
        speed[:] = np.nan
    with pytest.raises(ValueError):
        fused_speed(time, speed, accel, speed_noise=0.1, accel_noise=0.1)
