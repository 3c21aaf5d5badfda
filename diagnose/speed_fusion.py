"""The car's speed from a noisy speed sensor and the accelerometer together.

A replay holds its car on the recorded speed with a tight controller, so whatever noise the
speed target carries is turned into a force, and that force into a simulated acceleration the
recording does not have. Smoothing the speed alone cannot remove noise slower than the
controller; the accelerometer can, because its integral is smooth where the speed sensor is
not. The two are fused by a Kalman filter and a Rauch-Tung-Striebel smoother (Rauch, Tung and
Striebel 1965; Gelb, *Applied Optimal Estimation*, 1974, ch. 5) on the model

    du/dt = a_x + v r - d,        dd/dt = white noise,

with ``u`` the speed, ``a_x`` the accelerometer's reading (a specific force: it holds no
gravity along the road), ``v r`` the lateral speed times the yaw rate when both are recorded,
and ``d`` a slowly drifting term that gathers what the accelerometer reads and the speed does
not follow: gravity's component along a grade, a mounting pitch, a sensor bias. How fast ``d``
may drift is chosen per recording by the smoother's own likelihood (the innovations' Gaussian
log-likelihood over a geometric ladder of drift rates), so neither a hilly route nor a flat
one needs a constant set for it.
"""

from __future__ import annotations

import numpy as np

#: Drift rates tried for ``d``, as the square root of its random-walk intensity [m/s^2.5].
DRIFT_RATES = tuple(float(q) for q in np.geomspace(1e-3, 3.0, 8))
#: Noise floor put under the estimated sensor noises [m/s, m/s2]: a quantised or very clean
#: channel must not be trusted without limit.
SPEED_NOISE_FLOOR = 1e-3
ACCEL_NOISE_FLOOR = 1e-3
#: Standard deviations of the prior on the first speed [m/s] and drift [m/s2].
PRIOR_SPEED = 10.0
PRIOR_DRIFT = 1.0


def _filter(dt: np.ndarray, speed: np.ndarray, accel: np.ndarray, speed_var: float,
            accel_var: float, drift_q: float
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    """Forward Kalman pass: filtered and predicted means and covariances, log-likelihood."""
    n = speed.size
    filt = np.empty((n, 2))
    filt_cov = np.empty((n, 2, 2))
    pred = np.empty((n, 2))
    pred_cov = np.empty((n, 2, 2))
    # the speed starts about where the first finite sample says, the drift about 0, both
    # loosely (a standard deviation of PRIOR_SPEED and PRIOR_DRIFT)
    u, d = float(speed[np.flatnonzero(np.isfinite(speed))[0]]), 0.0
    puu, pud, pdd = PRIOR_SPEED ** 2, 0.0, PRIOR_DRIFT ** 2
    loglik = 0.0
    for k in range(n):
        if k > 0:
            h = float(dt[k - 1])
            # u_k = u + h (a - d); d_k = d: F = [[1, -h], [0, 1]]
            u = u + h * (accel[k - 1] - d)
            puu, pud = (puu - 2.0 * h * pud + h * h * pdd + h * h * accel_var,
                        pud - h * pdd)
            pdd = pdd + drift_q * h
        pred[k] = u, d
        pred_cov[k] = ((puu, pud), (pud, pdd))
        z = speed[k]
        if np.isfinite(z):
            s = puu + speed_var
            innovation = z - u
            loglik -= 0.5 * (np.log(2.0 * np.pi * s) + innovation * innovation / s)
            gain_u, gain_d = puu / s, pud / s
            u += gain_u * innovation
            d += gain_d * innovation
            puu, pud, pdd = (puu - gain_u * puu, pud - gain_u * pud, pdd - gain_d * pud)
        filt[k] = u, d
        filt_cov[k] = ((puu, pud), (pud, pdd))
    return filt, filt_cov, pred, pred_cov, loglik


def _smooth(dt: np.ndarray, filt: np.ndarray, filt_cov: np.ndarray, pred: np.ndarray,
            pred_cov: np.ndarray) -> np.ndarray:
    """Rauch-Tung-Striebel backward pass over a forward pass: the smoothed means."""
    n = filt.shape[0]
    out = np.empty_like(filt)
    out[-1] = filt[-1]
    for k in range(n - 2, -1, -1):
        transition = np.array(((1.0, -float(dt[k])), (0.0, 1.0)))
        gain = filt_cov[k] @ transition.T @ np.linalg.inv(pred_cov[k + 1])
        out[k] = filt[k] + gain @ (out[k + 1] - pred[k + 1])
    return out


def fused_speed(time: np.ndarray, speed: np.ndarray, accel: np.ndarray, *,
                speed_noise: float, accel_noise: float,
                lateral_term: np.ndarray | None = None,
                drift_rates: tuple[float, ...] = DRIFT_RATES
                ) -> tuple[np.ndarray, np.ndarray, float]:
    """Speed from the speed sensor and the accelerometer (see the module docstring).

    Parameters
    ----------
    time : numpy.ndarray
        Sample times, increasing [s].
    speed : numpy.ndarray
        Recorded speed [m/s]; non-finite samples are treated as missing.
    accel : numpy.ndarray
        Recorded longitudinal acceleration (accelerometer reading) [m/s2], finite.
    speed_noise, accel_noise : float
        White-noise standard deviation per sample of the speed [m/s] and of the
        acceleration [m/s2].
    lateral_term : numpy.ndarray, optional
        Lateral speed times yaw rate [m/s2], added to the acceleration (the body frame turns
        under the speed).
    drift_rates : tuple of float
        Square roots of the drift's random-walk intensity tried [m/s^2.5]; the one of
        largest likelihood is used.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, float)
        The smoothed speed [m/s], the smoothed drift ``d`` [m/s2] and the drift rate the
        likelihood chose [m/s^2.5].
    """
    time = np.asarray(time, dtype=float)
    speed = np.asarray(speed, dtype=float)
    accel = np.asarray(accel, dtype=float)
    if lateral_term is not None:
        accel = accel + np.asarray(lateral_term, dtype=float)
    if not (time.shape == speed.shape == accel.shape) or time.size < 3:
        raise ValueError("time, speed and acceleration must be one-dimensional and alike, "
                         "with at least three samples")
    if not np.any(np.isfinite(speed)):
        raise ValueError("the speed has no finite sample")
    if not np.all(np.isfinite(accel)):
        raise ValueError("the acceleration must be finite (interpolate its gaps first)")
    dt = np.diff(time)
    if np.any(dt <= 0.0):
        raise ValueError("time must increase")
    # the accelerometer's white noise becomes the speed's process noise: (h sigma_a)^2 a step
    speed_var = max(speed_noise, SPEED_NOISE_FLOOR) ** 2
    accel_var = max(accel_noise, ACCEL_NOISE_FLOOR) ** 2
    best = None
    if not drift_rates or min(drift_rates) <= 0.0:
        raise ValueError("drift_rates must hold positive rates")
    for rate in drift_rates:
        passes = _filter(dt, speed, accel, speed_var, accel_var, rate * rate)
        if best is None or passes[-1] > best[1][-1]:
            best = (rate, passes)
    rate, (filt, filt_cov, pred, pred_cov, _) = best
    smoothed = _smooth(dt, filt, filt_cov, pred, pred_cov)
    return smoothed[:, 0], smoothed[:, 1], rate
