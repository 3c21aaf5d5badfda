"""Pure-numpy twin of the sliding-speed solve, :mod:`parrt.kernels.solve`.

The documented safeguarded Halley iteration in ``z = ln s``, vectorised: every element follows
its own sequence of iterates, a mask retires the converged ones.
"""

from __future__ import annotations

import numpy as np

from tests.reference.friction_numpy import (
    SAVKOOR,
    SPEED_INDEPENDENT,
    _array,
    speed_coefficient,
    static_coefficient,
    tabulated_coefficient,
)

SOLVE_MAX_ITERATIONS = 100
"""Iterations the sliding-speed solve takes at most."""
SOLVE_STEP_TOLERANCE = 1e-4
"""The solve stops once a step in ``z = ln s`` is at most this long."""
BRACKET_LOG_WIDTH = 60.0
"""Width of the bracket ``(z_hi - 60, z_hi]`` in ``z`` (60 e-folds)."""


def _shape_in_log_speed(code: int, params: np.ndarray, table: np.ndarray, factor, z
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """What the solve iterates on, with its first and second derivatives in ``z = ln s``:
    Savkoor's law in closed form (a Gaussian in ``log10 s``), the others from their table."""
    if code == SAVKOOR:
        mu_0, mu_m, v_m, h = params[0], params[1], params[2], params[3]
        offset = z - np.log(v_m)
        width = h * h / np.log(10.0) ** 2
        bell = np.exp(-width * offset * offset)
        span = factor * (mu_m - mu_0)
        return (factor * mu_0 + span * bell, -2.0 * width * offset * span * bell,
                2.0 * width * span * bell * (2.0 * width * offset ** 2 - 1.0))
    return tabulated_coefficient(table, factor, z)


def sliding_speed(code: int, params: np.ndarray, table: np.ndarray, factor, normal_force,
                  admittance, drive, guess) -> tuple[np.ndarray, np.ndarray]:
    """Sliding speed solving ``admittance s + mu_d(p, s) F_n = drive``, element by element.

    Coulomb and none have a speed-independent ``mu_d``: ``s = max((drive - mu_d F_n)/Y, 0)``.
    The rubber laws are solved by Halley's iteration in ``z = ln s`` (Savkoor's in closed form,
    Huemer's on its table): start from
    ``ln(guess)`` if the brush was sliding, else from the speed the static coefficient alone
    gives, else one below the top of the bracket ``(z_hi - 60, z_hi]`` with
    ``z_hi = ln(drive / Y)``; the start is clipped to ``[z_lo + 1, z_hi]``, and the first
    iterate's speed is the starting speed itself (``exp(z)`` only if it was clipped). Each
    iterate moves the bracket end of its residual's sign; a Newton step with a non-positive
    slope or leaving the bracket is replaced by bisection, one whose Halley denominator
    ``g'^2 - g g''/2`` is not positive by Newton's; the solve stops when a step ``d`` is at most
    1e-4 in z and returns the iterate's speed times ``1 + d + d^2/2 + d^3/6`` (``exp(d)`` to
    rounding) with ``mu`` carried to it to second order.

    Parameters
    ----------
    code : int
        Friction law.
    params : numpy.ndarray
        Packed law parameters.
    table : numpy.ndarray
        :func:`friction_table` of the law.
    factor, normal_force, admittance, drive, guess : array_like
        Pressure factor [-], normal force [N], ``m/h + K h + c`` [N s/m], magnitude of the
        force needed to stick [N] and the previous sliding speed [m/s] (0 if it was sticking).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Sliding speed [m/s] and the friction coefficient at it [-].
    """
    arrays = np.broadcast_arrays(*(_array(a) for a in (factor, normal_force, admittance, drive,
                                                      guess)))
    shape = arrays[0].shape
    factor, normal_force, admittance, drive, guess = (a.ravel() for a in arrays)
    if code in SPEED_INDEPENDENT:
        mu = speed_coefficient(code, params, 1.0, 1.0)[0]
        speed = np.maximum((drive - mu * normal_force) / admittance, 0.0)
        return speed.reshape(shape), np.broadcast_to(mu, shape).copy()

    with np.errstate(divide="ignore", invalid="ignore"):
        top = drive / admittance
        hi = np.log(top)
        lo = hi - BRACKET_LOG_WIDTH
        start = drive - static_coefficient(code, params, factor) * normal_force
        first = np.where(guess > 0.0, guess,
                         np.where(start > 0.0, start / admittance, top * np.exp(-1.0)))
        z = np.log(first)
    clipped = (z < lo + 1.0) | (z > hi)
    z = np.minimum(np.maximum(z, lo + 1.0), hi)
    # the first iterate is the starting speed itself, unless it was clipped into the bracket
    first = np.where(clipped, np.exp(z), first)

    speed = np.empty_like(z)
    mu_out = np.empty_like(z)
    active = np.arange(z.size)
    for iteration in range(SOLVE_MAX_ITERATIONS):
        if active.size == 0:
            break
        za = z[active]
        s = first[active] if iteration == 0 else np.exp(za)
        mu, dmu_dz, d2mu_dz2 = _shape_in_log_speed(code, params, table, factor[active], za)
        residual = admittance[active] * s + mu * normal_force[active] - drive[active]
        exact = residual == 0.0
        if exact.any():
            speed[active[exact]] = s[exact]
            mu_out[active[exact]] = mu[exact]
        positive = residual > 0.0
        hi[active] = np.where(positive, za, hi[active])
        lo[active] = np.where(positive, lo[active], za)
        slope = admittance[active] * s + dmu_dz * normal_force[active]
        curvature = admittance[active] * s + d2mu_dz2 * normal_force[active]
        denominator = slope * slope - 0.5 * residual * curvature
        with np.errstate(divide="ignore", invalid="ignore"):
            z_new = np.where(slope > 0.0,
                             np.where(denominator > 0.0, za - residual * slope / denominator,
                                      za - residual / slope),
                             lo[active] - 1.0)
        in_bracket = (lo[active] <= z_new) & (z_new <= hi[active])
        z_new = np.where(in_bracket, z_new, 0.5 * (lo[active] + hi[active]))
        step = z_new - za
        done = (np.abs(step) <= SOLVE_STEP_TOLERANCE) & ~exact
        finished = active[done]
        # the last step, at most 1e-4, applied to the speed by exp's cubic Taylor polynomial
        # (the remainder, step**4/24, is below rounding)
        h = step[done]
        speed[finished] = s[done] * (1.0 + h * (1.0 + h * (0.5 + h / 6.0)))
        mu_out[finished] = mu[done] + step[done] * (dmu_dz[done] + 0.5 * step[done]
                                                    * d2mu_dz2[done])
        z[active] = z_new
        active = active[~(done | exact)]
    if active.size:
        speed[active] = np.exp(z[active])
        mu_out[active] = _shape_in_log_speed(code, params, table, factor[active], z[active])[0]
    # a brush the law lets creep slower than the table mobilises just what balances its drive
    exceeds = mu_out * normal_force > drive
    mu_out = np.where(exceeds, (drive - admittance * speed) / normal_force, mu_out)
    return speed.reshape(shape), mu_out.reshape(shape)
