"""numba kernels of the sliding-speed solve: the speed at which a sliding brush's friction
balances its drive, one brush at a time and for a batch of brushes.

Honest IEEE arithmetic (no fastmath): the sliding speed near stick is a difference of nearly
equal numbers. Twin: ``tests/reference/solve_numpy.py``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from parrt.kernels.friction import (
    SAVKOOR,
    log_speed_shape,
    speed_coefficient,
    speed_independent,
    static_coefficient,
    tabulated_coefficient,
)
from parrt.kernels.layout import (
    S_ADMITTANCE,
    S_DRIVE,
    S_FACTOR,
    S_GUESS,
    S_NORMAL,
    W_BELL,
    W_BRACKETED,
    W_HI,
    W_ITERATE,
    W_LO,
    W_MU,
    W_SPEED,
    W_TOP,
    W_Z,
)

# the sliding-speed solve: at most this many iterations, stopping after a step in ln(speed) of at
# most the tolerance (Halley's iteration then leaves an error of order 1e-13), inside a bracket
# this many e-folds wide
SOLVE_MAX_ITERATIONS = 100
SOLVE_STEP_TOLERANCE = 1e-4
BRACKET_LOG_WIDTH = 60.0


@njit(cache=True, error_model="numpy")
def sliding_speed(code, params, table, factor, normal_force, admittance, drive, guess):
    """Solve ``admittance * s + mu_d(p, s) * normal_force = drive`` for the sliding speed s.

    Halley's iteration in ``z = ln s`` (rubber friction laws are smooth in the logarithm of
    speed; Savkoor's is a Gaussian there, evaluated in closed form, Huemer's comes from its
    :func:`~parrt.kernels.friction.friction_table`; the residual's second derivative is as cheap as
    its first, and the cubic convergence saves about one iteration in three), Newton's step where
    Halley's denominator is not positive, from the brush's previous sliding speed, or else from the
    speed the static coefficient alone would give, kept by bisection inside the bracket
    ``[s_hi e^-60, s_hi]`` with ``s_hi = drive/admittance``, which holds a root whenever the
    brush slides (``drive`` exceeds the static limit) and the law's coefficient at the
    bracket's bottom is below the drive; where it is not (Huemer, creeping slower than the
    table), :func:`creep_limited` balances the drive. It stops after a step of at most
    ``SOLVE_STEP_TOLERANCE`` in z, which leaves an error of order its cube. Deterministic, so
    the numpy twin finds the same root. See :func:`solve_sliding_speed` for how it is
    evaluated.

    Parameters
    ----------
    code : int
        Friction law (:data:`parrt.law_codes.FRICTION_CODES`).
    params : float64[:]
        Packed law parameters.
    table : float64[:, 2]
        :func:`~parrt.kernels.friction.friction_table` of the law.
    factor : float
        :func:`~parrt.kernels.friction.pressure_factor` at the brush's pressure [-].
    normal_force : float
        Normal force on the brush [N].
    admittance : float
        Force per sliding speed of the implicit update, ``m/h + K h/2 + c`` (and ``m/h`` more
        when sliding) [N s/m].
    drive : float
        Magnitude of the force that would keep the tip stuck [N].
    guess : float
        Previous sliding speed of the brush [m/s], 0 if it was sticking.

    Returns
    -------
    (float, float)
        Sliding speed [m/s] and the friction coefficient at it [-].
    """
    peak_z, width = log_speed_shape(code, params)
    return solve_sliding_speed(code, params, table, peak_z, width, factor, normal_force,
                               admittance, drive, guess)


# e-folds below the bracket top: the bracket's bottom, and the lowest start
_BRACKET_BOTTOM = np.exp(-BRACKET_LOG_WIDTH)
_START_BOTTOM = np.exp(1.0 - BRACKET_LOG_WIDTH)
_E_MINUS_ONE = np.exp(-1.0)


@njit(cache=True, error_model="numpy")
def solve_sliding_speed(code, params, table, peak_z, width, factor, normal_force, admittance,
                        drive, guess):
    """:func:`sliding_speed` with Savkoor's constants (:func:`log_speed_shape`) given.

    The iteration is that of :func:`sliding_speed`, evaluated with as few transcendental
    functions as it allows, since they are most of the brush layer's cost: the first iterate
    is the starting speed itself (no ``exp(ln s)``); the bracket's logarithm
    ``ln(drive/admittance)`` is taken only if the start or a step could leave the bracket,
    which bounds on ``ln`` (``1 - 1/r <= ln r <= r - 1``) rule out in the speed domain for
    the usual small step; and the last step, at most ``SOLVE_STEP_TOLERANCE``, is applied to
    the speed by its cubic Taylor polynomial, exact to rounding there (the remainder is below
    4.2e-18 relative). Until the bracket is needed, its ends are only those the iterates set.

    Parameters
    ----------
    code : int
        Friction law (:data:`parrt.law_codes.FRICTION_CODES`).
    params : float64[:]
        Packed law parameters.
    table : float64[:, 2]
        :func:`~parrt.kernels.friction.friction_table` of the law.
    peak_z, width : float
        :func:`~parrt.kernels.friction.log_speed_shape` of the law.
    factor : float
        :func:`~parrt.kernels.friction.pressure_factor` at the brush's pressure [-].
    normal_force : float
        Normal force on the brush [N].
    admittance : float
        Force per sliding speed of the implicit update, ``m/h + K h/2 + c`` (and ``m/h`` more
        when sliding) [N s/m].
    drive : float
        Magnitude of the force that would keep the tip stuck [N].
    guess : float
        Previous sliding speed of the brush [m/s], 0 if it was sticking.

    Returns
    -------
    (float, float)
        Sliding speed [m/s] and the friction coefficient at it [-].
    """
    if speed_independent(code):
        mu, _ = speed_coefficient(code, params, factor, 1.0)
        return max((drive - mu * normal_force) / admittance, 0.0), mu
    top = drive / admittance
    if guess > 0.0:
        speed = guess
    else:
        start = drive - static_coefficient(code, params, factor) * normal_force
        speed = start / admittance if start > 0.0 else top * _E_MINUS_ONE
    lo = -np.inf
    hi = np.inf
    bracketed = False
    if speed <= top and speed >= top * _START_BOTTOM:
        z = np.log(speed)
    else:
        # the start is clipped to [z_lo + 1, z_hi]
        hi = np.log(top)
        lo = hi - BRACKET_LOG_WIDTH
        bracketed = True
        z = min(max(np.log(speed), lo + 1.0), hi)
        speed = np.exp(z)
    # Savkoor's law is a Gaussian in log10(speed): in closed form in z, one exponential each
    span = factor * (params[1] - params[0]) if code == SAVKOOR else 0.0
    base = factor * params[0] if code == SAVKOOR else 0.0
    for iteration in range(SOLVE_MAX_ITERATIONS):
        if iteration > 0:
            speed = np.exp(z)
        if code == SAVKOOR:
            offset = z - peak_z
            bell = np.exp(-width * offset * offset)
            mu = base + span * bell
            dmu_dz = -2.0 * width * offset * span * bell
            d2mu_dz2 = 2.0 * width * span * bell * (2.0 * width * offset * offset - 1.0)
        else:
            mu, dmu_dz, d2mu_dz2 = tabulated_coefficient(table, factor, z)
        g = admittance * speed + mu * normal_force - drive
        if g == 0.0:
            return speed, mu
        if g > 0.0:
            hi = z
        else:
            lo = z
        slope = admittance * speed + dmu_dz * normal_force
        curvature = admittance * speed + d2mu_dz2 * normal_force
        z_new = lo - 1.0
        if slope > 0.0:
            # Halley's step; Newton's where its denominator is not positive
            denominator = slope * slope - 0.5 * g * curvature
            z_new = z - g * slope / denominator if denominator > 0.0 else z - g / slope
        step = z_new - z
        if not bracketed and not (lo <= z_new <= hi and speed <= top * (1.0 - step)
                                  and speed * (1.0 + step) >= top * _BRACKET_BOTTOM):
            # the step may leave [z_hi - 60, z_hi]: intersect with it
            top_z = np.log(top)
            hi = min(hi, top_z)
            lo = max(lo, top_z - BRACKET_LOG_WIDTH)
            bracketed = True
        if not (lo <= z_new <= hi):
            z_new = 0.5 * (lo + hi)
            step = z_new - z
        if abs(step) <= SOLVE_STEP_TOLERANCE:
            # the coefficient is carried to the new z to second order, as the step leaves it
            speed = speed * (1.0 + step * (1.0 + step * (0.5 + step * (1.0 / 6.0))))
            mu = mu + step * (dmu_dz + 0.5 * step * d2mu_dz2)
            return speed, creep_limited(mu, speed, normal_force, admittance, drive)
        z = z_new
    if code == SAVKOOR:
        mu = base + span * np.exp(-width * (z - peak_z) ** 2)
    else:
        mu, _, _ = tabulated_coefficient(table, factor, z)
    return np.exp(z), creep_limited(mu, np.exp(z), normal_force, admittance, drive)


@njit(cache=True, error_model="numpy")
def creep_limited(mu, speed, normal_force, admittance, drive):
    """The friction coefficient a creeping brush mobilises when the law's exceeds the drive.

    Huemer's coefficient falls to zero only below the friction table's slowest speed: a brush
    driven more weakly than the friction there creeps slower still, and mobilises just the
    friction that balances its drive.

    Parameters
    ----------
    mu : float
        The law's friction coefficient at the solved speed [-].
    speed : float
        The solved sliding speed [m/s].
    normal_force, admittance, drive : float
        As of :func:`sliding_speed` [N, N s/m, N].

    Returns
    -------
    float
        The coefficient the brush mobilises [-].
    """
    if mu * normal_force > drive:
        return (drive - admittance * speed) / normal_force
    return mu


@njit(cache=True, error_model="numpy")
def solve_sliding_batch(code, params, table, peak_z, width, n, inputs, work, pending):
    """:func:`solve_sliding_speed` for ``n`` brushes at once.

    The same iteration, step for step and with the same arithmetic, so the same result; but
    evaluated a stage at a time over all brushes still iterating (their exponentials, then
    the rest of the step), the unconverged ones compacted into ``pending``: the brushes are
    independent, so the processor overlaps their transcendental functions instead of
    waiting on each in turn, and no branch depends on a brush's convergence.

    Parameters
    ----------
    code : int
        Friction law (:data:`parrt.law_codes.FRICTION_CODES`).
    params : float64[:]
        Packed law parameters.
    table : float64[:, 2]
        :func:`~parrt.kernels.friction.friction_table` of the law.
    peak_z, width : float
        :func:`~parrt.kernels.friction.log_speed_shape` of the law.
    n : int
        Number of brushes.
    inputs : float64[SLIDE_FIELDS, :]
        Rows ``S_FACTOR, S_NORMAL, S_ADMITTANCE, S_DRIVE, S_GUESS``: pressure factor [-],
        normal force [N], admittance [N s/m], drive [N] and previous sliding speed [m/s] (0
        if it was sticking) of each brush.
    work : float64[SOLVE_WORK_FIELDS, :]
        Out: rows ``W_SPEED`` and ``W_MU``, the sliding speed [m/s] and friction coefficient
        [-] of each brush; the other rows are work space.
    pending : int64[:]
        Work space of at least ``n``.
    """
    if speed_independent(code):
        for b in range(n):
            work[W_SPEED, b], work[W_MU, b] = solve_sliding_speed(
                code, params, table, peak_z, width, inputs[S_FACTOR, b], inputs[S_NORMAL, b],
                inputs[S_ADMITTANCE, b], inputs[S_DRIVE, b], inputs[S_GUESS, b])
        return
    mu_0 = params[0]
    mu_span = params[1] - params[0]
    n_clipped = 0
    for b in range(n):
        admittance = inputs[S_ADMITTANCE, b]
        drive = inputs[S_DRIVE, b]
        guess = inputs[S_GUESS, b]
        top = drive / admittance
        start = drive - static_coefficient(code, params, inputs[S_FACTOR, b]) * inputs[
            S_NORMAL, b]
        speed = guess if guess > 0.0 else (
            start / admittance if start > 0.0 else top * _E_MINUS_ONE)
        work[W_ITERATE, b] = speed
        work[W_TOP, b] = top
        work[W_LO, b] = -np.inf
        work[W_HI, b] = np.inf
        work[W_BRACKETED, b] = 0.0
        # starts outside [z_hi - 59, z_hi] are clipped (below)
        pending[n_clipped] = b
        n_clipped += np.int64((speed > top) | (speed < top * _START_BOTTOM))
    for b in range(n):
        work[W_Z, b] = np.log(work[W_ITERATE, b])
    for q in range(n_clipped):
        b = pending[q]
        hi = np.log(work[W_TOP, b])
        lo = hi - BRACKET_LOG_WIDTH
        z = min(max(work[W_Z, b], lo + 1.0), hi)
        work[W_HI, b] = hi
        work[W_LO, b] = lo
        work[W_BRACKETED, b] = 1.0
        work[W_Z, b] = z
        work[W_ITERATE, b] = np.exp(z)
    for b in range(n):
        pending[b] = b
    n_pending = n
    for iteration in range(SOLVE_MAX_ITERATIONS):
        if n_pending == 0:
            return
        if iteration > 0:
            for q in range(n_pending):
                b = pending[q]
                work[W_ITERATE, b] = np.exp(work[W_Z, b])
        if code == SAVKOOR:
            for q in range(n_pending):
                b = pending[q]
                offset = work[W_Z, b] - peak_z
                work[W_BELL, b] = np.exp(-width * offset * offset)
        n_next = 0
        for q in range(n_pending):
            b = pending[q]
            factor = inputs[S_FACTOR, b]
            normal_force = inputs[S_NORMAL, b]
            admittance = inputs[S_ADMITTANCE, b]
            drive = inputs[S_DRIVE, b]
            z = work[W_Z, b]
            lo = work[W_LO, b]
            hi = work[W_HI, b]
            top = work[W_TOP, b]
            speed = work[W_ITERATE, b]
            if code == SAVKOOR:
                span = factor * mu_span
                offset = z - peak_z
                bell = work[W_BELL, b]
                mu = factor * mu_0 + span * bell
                dmu_dz = -2.0 * width * offset * span * bell
                d2mu_dz2 = 2.0 * width * span * bell * (2.0 * width * offset * offset - 1.0)
            else:
                mu, dmu_dz, d2mu_dz2 = tabulated_coefficient(table, factor, z)
            g = admittance * speed + mu * normal_force - drive
            above = g > 0.0
            hi = z if above else hi
            lo = lo if above else z
            slope = admittance * speed + dmu_dz * normal_force
            curvature = admittance * speed + d2mu_dz2 * normal_force
            denominator = slope * slope - 0.5 * g * curvature
            z_new = lo - 1.0
            if slope > 0.0:
                # Halley's step; Newton's where its denominator is not positive
                z_new = z - g * slope / denominator if denominator > 0.0 else z - g / slope
            step = z_new - z
            inside = (lo <= z_new) & (z_new <= hi)
            if work[W_BRACKETED, b] == 0.0 and not (
                    inside & (speed <= top * (1.0 - step))
                    & (speed * (1.0 + step) >= top * _BRACKET_BOTTOM)):
                # the step may leave [z_hi - 60, z_hi]: intersect with it
                top_z = np.log(top)
                hi = min(hi, top_z)
                lo = max(lo, top_z - BRACKET_LOG_WIDTH)
                work[W_BRACKETED, b] = 1.0
                inside = (lo <= z_new) & (z_new <= hi)
            if not inside:
                z_new = 0.5 * (lo + hi)
                step = z_new - z
            work[W_Z, b] = z_new
            work[W_LO, b] = lo
            work[W_HI, b] = hi
            # the result should this be the last step (see solve_sliding_speed)
            final_speed = speed * (1.0 + step * (1.0 + step * (0.5 + step * (1.0 / 6.0))))
            final_mu = mu + step * (dmu_dz + 0.5 * step * d2mu_dz2)
            if final_mu * normal_force > drive:
                final_mu = (drive - admittance * final_speed) / normal_force
            exact = g == 0.0
            work[W_SPEED, b] = speed if exact else final_speed
            work[W_MU, b] = mu if exact else final_mu
            pending[n_next] = b
            n_next += np.int64((g != 0.0) & (abs(step) > SOLVE_STEP_TOLERANCE))
        n_pending = n_next
    for q in range(n_pending):
        b = pending[q]
        z = work[W_Z, b]
        factor = inputs[S_FACTOR, b]
        if code == SAVKOOR:
            mu = factor * mu_0 + factor * mu_span * np.exp(-width * (z - peak_z) ** 2)
        else:
            mu, _, _ = tabulated_coefficient(table, factor, z)
        work[W_SPEED, b] = np.exp(z)
        work[W_MU, b] = creep_limited(mu, np.exp(z), inputs[S_NORMAL, b],
                                      inputs[S_ADMITTANCE, b], inputs[S_DRIVE, b])
