"""numba kernels of the tyre: friction, wear, the brush layer and the structural step.

Arrays and scalars in, arrays out; no Python objects. Each kernel has a pure-numpy twin in
``tests/reference/`` that the tests compare against. Honest IEEE arithmetic (no fastmath): the
sliding speed near stick is a difference of nearly equal numbers.

Conventions: ISO 8855 axes at the contact centre (x forward, y left, z up); forces are those of
the road on the tyre; SI units throughout.
"""

from __future__ import annotations

import numpy as np
from numba import njit

LN10 = np.log(10.0)
_PRESSURE_FLOOR = 1.0  # Pa: keeps Savkoor's (p/p0)**-k finite at the very edge of the patch

# indices of the per-step totals returned by brush_layer_step
TOTAL_FX, TOTAL_FY, TOTAL_MZ, TOTAL_FZ, TOTAL_MX = 0, 1, 2, 3, 4
TOTAL_FRICTION_POWER, TOTAL_DAMPING_POWER, TOTAL_EXIT_ENERGY = 5, 6, 7
TOTAL_WEAR_MASS, TOTAL_SLIDING, TOTAL_CONTACT, TOTAL_INPUT_POWER = 8, 9, 10, 11
TOTAL_NUMERICAL_POWER = 12
N_TOTALS = 13


@njit(cache=True, error_model="numpy")
def pressure_factor(code, params, pressure):
    """The pressure-dependent factor of a friction law (computed once per brush and step).

    Savkoor: ``(p/p_0)**-k_p``; Huemer: its numerator ``alpha p**(n-1) + beta`` (p in N/mm2);
    Coulomb and none: 1.
    """
    if code == 1:
        return (max(pressure, _PRESSURE_FLOOR) / params[4]) ** (-params[5])
    if code == 2:
        return params[5] * (max(pressure, _PRESSURE_FLOOR) * 1e-6) ** (params[3] - 1.0) + params[6]
    return 1.0


@njit(cache=True, error_model="numpy")
def speed_coefficient(code, params, factor, speed):
    """Sliding friction coefficient and its derivative in speed, given the pressure factor.

    Parameters
    ----------
    code : int
        Friction law (0 none, 1 savkoor, 2 huemer, 3 coulomb).
    params : float64[:]
        Law parameters as packed by :meth:`parrt.laws.Law.pack` [SI; Huemer in paper units].
    factor : float
        :func:`pressure_factor` at the brush's pressure.
    speed : float
        Sliding speed, > 0 [m/s].

    Returns
    -------
    (float, float)
        ``mu_d`` [-] and ``d mu_d / d speed`` [s/m].
    """
    if code == 1:
        h2 = params[3] * params[3]
        log_ratio = np.log(speed / params[2]) / LN10
        bell = np.exp(-h2 * log_ratio * log_ratio)
        span = params[1] - params[0]
        mu = factor * (params[0] + span * bell)
        dmu = factor * span * bell * (-2.0 * h2 * log_ratio) / (speed * LN10)
        return mu, dmu
    if code == 2:
        v_paper = speed * 1e3
        b, c, m = params[1], params[2], params[4]
        t1 = v_paper ** (-1.0 / m)
        t2 = t1 * t1
        denominator = params[0] + b * t1 + c * t2
        d_den = -(b * t1 + 2.0 * c * t2) / (m * v_paper)
        return factor / denominator, -factor * d_den / (denominator * denominator) * 1e3
    if code == 3:
        return params[1], 0.0
    return 0.0, 0.0


@njit(cache=True, error_model="numpy")
def friction_coefficient(code, params, pressure, speed):
    """Sliding friction coefficient ``mu_d(p, v)`` and its derivative in speed.

    Parameters
    ----------
    code : int
        Friction law (0 none, 1 savkoor, 2 huemer, 3 coulomb).
    params : float64[:]
        Packed law parameters.
    pressure : float
        Local contact pressure on the rubber [Pa].
    speed : float
        Sliding speed, > 0 [m/s].
    """
    return speed_coefficient(code, params, pressure_factor(code, params, pressure), speed)


@njit(cache=True, error_model="numpy")
def static_coefficient(code, params, factor):
    """Static friction coefficient given the pressure factor: ``mu_d`` at ``v -> 0+``."""
    if code == 1:
        return factor * params[0]
    if code == 3:
        return params[0]
    return 0.0


@njit(cache=True, error_model="numpy")
def static_friction(code, params, pressure):
    """Static friction coefficient ``mu_s(p)``: the limit of ``mu_d`` at vanishing speed [-]."""
    return static_coefficient(code, params, pressure_factor(code, params, pressure))


# friction tables span sliding speeds from 1e-12 to 300 m/s in steps of 0.005 in ln(speed)
TABLE_LOG_SPEED_MIN = np.log(1e-12)
TABLE_LOG_SPEED_MAX = np.log(300.0)
TABLE_LOG_SPEED_STEP = 0.005
# the sliding-speed solve: at most this many iterations, stopping after a step in ln(speed) of at
# most the tolerance (Halley's iteration then leaves an error of order 1e-13), inside a bracket
# this many e-folds wide
SOLVE_MAX_ITERATIONS = 100
SOLVE_STEP_TOLERANCE = 1e-4
BRACKET_LOG_WIDTH = 60.0


@njit(cache=True, error_model="numpy")
def friction_table(code, params):
    """Tabulate the speed shape of a friction law in ``z = ln(speed)`` for the Newton solve.

    Savkoor and Huemer both factor as ``mu = pressure_factor(p) * shape(v)``; the table holds
    ``shape`` and ``d shape / dz`` at nodes of ``z``, row 0 holding the first node and the
    spacing. Cubic Hermite interpolation of it (:func:`tabulated_coefficient`) reproduces the
    law to about 1e-13 relative and spares two transcendental functions per iteration.
    """
    n = int(round((TABLE_LOG_SPEED_MAX - TABLE_LOG_SPEED_MIN) / TABLE_LOG_SPEED_STEP)) + 1
    table = np.zeros((n + 1, 2))
    table[0, 0] = TABLE_LOG_SPEED_MIN
    table[0, 1] = TABLE_LOG_SPEED_STEP
    for k in range(n):
        z = TABLE_LOG_SPEED_MIN + k * TABLE_LOG_SPEED_STEP
        speed = np.exp(z)
        mu, dmu = speed_coefficient(code, params, 1.0, speed)
        table[k + 1, 0] = mu
        table[k + 1, 1] = dmu * speed
    return table


@njit(cache=True, error_model="numpy")
def tabulated_coefficient(table, factor, z):
    """Friction coefficient at ``speed = exp(z)`` and its first and second derivatives in z,
    from the table (zero derivatives outside it)."""
    z0 = table[0, 0]
    dz = table[0, 1]
    n = table.shape[0] - 1
    position = (z - z0) / dz
    if position <= 0.0:
        return factor * table[1, 0], 0.0, 0.0
    if position >= n - 1:
        return factor * table[n, 0], 0.0, 0.0
    k = int(position)
    t = position - k
    t2 = t * t
    t3 = t2 * t
    f0 = table[k + 1, 0]
    d0 = table[k + 1, 1] * dz
    f1 = table[k + 2, 0]
    d1 = table[k + 2, 1] * dz
    value = (2 * t3 - 3 * t2 + 1) * f0 + (t3 - 2 * t2 + t) * d0 + (3 * t2 - 2 * t3) * f1 + (
        t3 - t2) * d1
    slope = ((6 * t2 - 6 * t) * f0 + (3 * t2 - 4 * t + 1) * d0 + (6 * t - 6 * t2) * f1
             + (3 * t2 - 2 * t) * d1) / dz
    curvature = ((12 * t - 6) * (f0 - f1) + (6 * t - 4) * d0 + (6 * t - 2) * d1) / (dz * dz)
    return factor * value, factor * slope, factor * curvature


@njit(cache=True, error_model="numpy")
def log_speed_shape(code, params):
    """Constants of Savkoor's law as a Gaussian in ``z = ln(speed)``: ``ln v_m`` and the
    Gaussian's width ``h**2 / ln(10)**2``; zeros for the other laws.

    They do not change from brush to brush: the brush layer computes them once per step.
    """
    if code == 1:
        return np.log(params[2]), params[3] * params[3] / (LN10 * LN10)
    return 0.0, 0.0


@njit(cache=True, error_model="numpy")
def sliding_speed(code, params, table, factor, normal_force, admittance, drive, guess):
    """Solve ``admittance * s + mu_d(p, s) * normal_force = drive`` for the sliding speed s.

    Halley's iteration in ``z = ln s`` (rubber friction laws are smooth in the logarithm of
    speed; Savkoor's is a Gaussian there, evaluated in closed form, Huemer's comes from its
    :func:`friction_table`; the residual's second derivative is as cheap as its first, and the
    cubic convergence saves about one iteration in three), Newton's step where Halley's
    denominator is not positive, from the brush's previous sliding speed, or else from the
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
    table : float64[:, 2]
        :func:`friction_table` of the law.
    factor : float
        :func:`pressure_factor` at the brush's pressure.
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
    """
    if code == 3 or code == 0:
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
    span = factor * (params[1] - params[0]) if code == 1 else 0.0
    base = factor * params[0] if code == 1 else 0.0
    for iteration in range(SOLVE_MAX_ITERATIONS):
        if iteration > 0:
            speed = np.exp(z)
        if code == 1:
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
    if code == 1:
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
    """
    if mu * normal_force > drive:
        return (drive - admittance * speed) / normal_force
    return mu


@njit(cache=True, error_model="numpy")
def pressure_factor_grid(code, params, pressure_grid, land_ratio):
    """:func:`pressure_factor` at every node of a footprint grid (rubber pressure).

    Unloaded nodes take the factor of the nearest loaded node before them in the row (after
    them at the row's start), so that interpolating near a patch edge does not blend in the
    factor of a vanishing pressure.
    """
    n_x, n_y = pressure_grid.shape
    out = np.empty_like(pressure_grid)
    for j in range(n_y):
        first = -1
        for k in range(n_x):
            if pressure_grid[k, j] > 0.0:
                out[k, j] = pressure_factor(code, params, pressure_grid[k, j] / land_ratio)
                if first < 0:
                    first = k
            elif first >= 0:
                out[k, j] = out[k - 1, j]
        if first < 0:
            for k in range(n_x):
                out[k, j] = pressure_factor(code, params, 0.0)
        else:
            for k in range(first):
                out[k, j] = out[first, j]
    return out


@njit(cache=True, error_model="numpy")
def wear_mass_increment(code, params, friction_power, normal_force, area, width, speed,
                        covered_rate, pass_energy, rho, dt):
    """Mass [kg] a brush loses in one step of length dt [s].

    Parameters
    ----------
    code : int
        0 none, 1 power_law (covered area = patch travel), 2 power_law_sliding_distance (eq. 6
        of 002 with the sliding speed's magnitude for v_x), 3 energy_rate,
        4 energy_rate_evolution, 5 archard.
    friction_power : float
        Frictional power of the brush [W].
    normal_force, area, width : float
        Normal force [N], rubber area [m2] and rubber width [m] of the brush.
    speed : float
        Sliding speed [m/s].
    covered_rate : float
        Road length this brush covers per second of contact [m/s] (cell length x patch speed
        over the road / row contact length).
    pass_energy : float
        Frictional energy the brush has dissipated since it entered the patch [J], this
        step's included.
    rho : float
        Tread density [kg/m3].
    """
    if code == 0 or friction_power <= 0.0:
        return 0.0
    power_density = friction_power / area
    # w**k: for a whole number of quarters (1.25, 1.5, 2...) as w's whole powers times its
    # square and fourth roots (to a few ulp, and several times cheaper than a logarithm and
    # an exponential), else as exp(k ln w) (to a few ulp, |k ln w| eps; cheaper than pow)
    exponent = params[1]
    quarters = 4.0 * exponent
    powered = 0.0
    if code <= 4 and quarters == np.floor(quarters) and 0.0 <= quarters <= 16.0:
        powered = 1.0
        for _ in range(int(quarters) // 4):
            powered *= power_density
        rest = int(quarters) % 4
        if rest > 0:
            half = np.sqrt(power_density)
            if rest == 1:
                powered *= np.sqrt(half)
            elif rest == 2:
                powered *= half
            else:
                powered *= half * np.sqrt(half)
    elif code <= 4:
        powered = np.exp(exponent * np.log(power_density))
    if code == 1:
        return params[0] * powered * width * covered_rate * dt
    if code == 2:
        return params[0] * powered * width * speed * dt
    if code == 3:
        return rho * area * params[0] * powered * dt
    if code == 4:
        # the pass energy per rubber area against E_w0 over seed 000's nodal area
        factor = np.tanh(pass_energy / area * params[3] * 0.5
                         * np.log((2.0 - params[4]) / params[4]) / params[2])
        return rho * area * params[0] * powered * factor * dt
    if code == 5:
        return rho * params[0] * normal_force * speed * dt
    return 0.0


# layout of the per-brush kinematic state (last axis of ``kinematics``)
UX, UY, VX, VY = 0, 1, 2, 3
N_KINEMATICS = 4
# contact flags
OUT, IN = 0, 1
# the patch edges, where the pressure changes fastest, are sub-stepped this many times
EDGE_SUBSTEPS = 2


@njit(cache=True, error_model="numpy")
def release_brush(kinematics, flags, pass_energy, i, j, k, mass, base_x, base_y):
    """Take a brush out of the patch; return its elastic and vibration energy [J].

    The released tip rings down on its own damper after exit, so this energy is dissipated.
    """
    ux = kinematics[i, j, UX]
    uy = kinematics[i, j, UY]
    rx = kinematics[i, j, VX] - base_x
    ry = kinematics[i, j, VY] - base_y
    energy = 0.5 * k * (ux * ux + uy * uy) + 0.5 * mass * (rx * rx + ry * ry)
    for q in range(N_KINEMATICS):
        kinematics[i, j, q] = 0.0
    pass_energy[i, j] = 0.0
    flags[i, j] = OUT
    return energy


@njit(cache=True, error_model="numpy")
def end_velocity(sticks, step_vx, step_vy, start_vx, start_vy, base_x, base_y, mass):
    """Tip velocity at the end of a step [m/s] and the kinetic energy the update loses [J].

    A sticking tip ends at rest (its inertia by backward Euler: it loses ``m|v0|^2/2``). A
    sliding one moves at the mean of its start and end velocities through the step (the
    trapezoidal rule, which keeps the kinetic energy relative to the base exactly); should
    that end velocity point against the step's, the tip has stopped within the step, and
    it ends at rest.
    """
    if sticks:
        return 0.0, 0.0, 0.5 * mass * (start_vx * start_vx + start_vy * start_vy)
    end_vx = 2.0 * step_vx - start_vx
    end_vy = 2.0 * step_vy - start_vy
    if end_vx * step_vx + end_vy * step_vy > 0.0:
        return end_vx, end_vy, 0.0
    lost = 0.5 * mass * ((end_vx - base_x) ** 2 + (end_vy - base_y) ** 2
                         - base_x * base_x - base_y * base_y)
    return 0.0, 0.0, lost


@njit(cache=True, error_model="numpy")
def row_values(pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, x, j):
    """Footprint pressure [Pa] and friction factor [-] at abscissa x in row j, linearly
    interpolated; zero outside the footprint grid. (The brush loop interpolates inline: a
    call with arrays costs it reference counts; entering brushes, a few per step, use this.)"""
    position = (x - grid_x0) / grid_dx
    k_low = int(np.floor(position))
    if k_low < 0 or k_low >= pressure_grid.shape[0] - 1:
        return 0.0, 0.0
    frac = position - k_low
    return (pressure_scale * ((1.0 - frac) * pressure_grid[k_low, j]
                              + frac * pressure_grid[k_low + 1, j]),
            (1.0 - frac) * factor_grid[k_low, j] + frac * factor_grid[k_low + 1, j])


@njit(cache=True, error_model="numpy")
def nominal_pressure(pressure_grid, grid_x0, grid_dx, pressure_scale, x, j):
    """Footprint pressure at abscissa x in row j, linearly interpolated [Pa]."""
    position = (x - grid_x0) / grid_dx
    k_low = int(np.floor(position))
    if k_low < 0 or k_low >= pressure_grid.shape[0] - 1:
        return 0.0
    frac = position - k_low
    return pressure_scale * ((1.0 - frac) * pressure_grid[k_low, j]
                             + frac * pressure_grid[k_low + 1, j])


# fields of the sliding brushes collected by brush_layer_step (rows of its work array); the
# first five are the inputs of solve_sliding_batch
S_FACTOR, S_NORMAL, S_ADMITTANCE, S_DRIVE, S_GUESS = 0, 1, 2, 3, 4
S_DRIVE_X, S_DRIVE_Y, S_X, S_H, S_BASE_Y, S_VX, S_VY, S_UX, S_UY = 5, 6, 7, 8, 9, 10, 11, 12, 13
SLIDE_FIELDS = 14
# rows of the work array of solve_sliding_batch: the results, then the iteration's state
W_SPEED, W_MU, W_Z, W_LO, W_HI, W_TOP, W_BRACKETED, W_ITERATE, W_BELL = 0, 1, 2, 3, 4, 5, 6, 7, 8
SOLVE_WORK_FIELDS = 9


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
    if code == 3 or code == 0:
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
        if code == 1:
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
            if code == 1:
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
        if code == 1:
            mu = factor * mu_0 + factor * mu_span * np.exp(-width * (z - peak_z) ** 2)
        else:
            mu, _, _ = tabulated_coefficient(table, factor, z)
        work[W_SPEED, b] = np.exp(z)
        work[W_MU, b] = creep_limited(mu, np.exp(z), inputs[S_NORMAL, b],
                                      inputs[S_ADMITTANCE, b], inputs[S_DRIVE, b])


@njit(cache=True, error_model="numpy")
def brush_layer_step(kinematics, flags, pass_energy, wear_mass, theta_index, x_position,
                     y_position, pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale,
                     lead_edge,
                     trail_edge, contact_length, edge_band, mass, stiffness, damping, area,
                     width, coupling, slip_x, slip_y, yaw_rate, rolling_speed, travel_speed, dt,
                     friction_code, friction_params, friction_table, wear_code, wear_params, rho,
                     land_ratio, old, totals):
    """Advance every brush in the patch window by one step and sum the contact forces.

    Each brush tip (modal mass, shear spring and damper to its base, springs to its neighbours;
    a nearly critically damped oscillator whose period, about 1 ms, is only a few steps) moves
    at one velocity through the step, found implicitly by the trapezoidal rule: its spring
    acts with the mean of the start and end deflections, and a sliding tip's step velocity is
    the mean of its start and end velocities. A sticking tip is at rest through the step, its
    inertia taken by backward Euler (a tip caught by friction stops at once). Everything the
    step's forces depend on (footprint pressure, friction limit, base velocity, lever arms) is
    taken at the brush's position at mid-step. The update is second order in the step, stores
    the elastic and (sliding) kinetic energy exactly, and loses only the kinetic energy of
    tips that friction catches (:func:`end_velocity`), reported as numerical power so that
    the energy balance closes. Neighbour coupling is implicit in the brush's own
    deflection and explicit in its neighbours' (Jacobi), taken at mid-step as predicted from
    the step's start, ``u + dt/2 (v - v_base)``. Brushes near the patch edges, within
    ``edge_band`` inside a row's leading or trailing edge, are advanced in ``EDGE_SUBSTEPS``
    sub-steps at their own positions: there the friction limit changes within a step, and at
    the trailing edge the brushes snap back. Stick/slip is a return mapping on the friction
    disc: with the tip stuck, the implicit update gives the force needed to stick; when that
    exceeds ``mu_s F_n`` the brush slides with ``mu_d(p, s) F_n`` opposite the sliding
    velocity, the speed ``s`` solving the same implicit update (:func:`sliding_speed`). A
    brush whose mid-step position has entered the patch starts undeformed with its tip moving
    with its base and is advanced only for the time since it crossed the edge (from the middle
    of that time); a brush whose mid-step position has left releases its elastic and vibration
    energy (:func:`release_brush`) and starts anew.

    The brushes of a step are independent (the neighbours enter through their predicted
    deflections), which the evaluation uses: the sliding brushes of whole steps are collected
    and their speeds solved together (:func:`solve_sliding_batch`, the same iteration), then
    finished; the per-row constants of a whole step's implicit update are computed once; and
    a brush out of the patch whose positions in the step all lie beyond its row's ends is
    skipped before any interpolation.

    Parameters
    ----------
    kinematics : float64[n_theta, n_y, N_KINEMATICS]
        Tip displacement relative to the base [m] and tip velocity over the road [m/s]; updated.
    flags : int8[n_theta, n_y]
        OUT or IN the patch; updated.
    pass_energy, wear_mass : float64[n_theta, n_y]
        Frictional energy of the current pass [J] and accumulated lost mass [kg]; updated.
    theta_index : int64[n_w]
        Circumferential indices of the brushes in the window around the patch: consecutive
        around the belt (modulo ``n_theta``), shorter than the belt.
    x_position : float64[n_w]
        Their positions along the patch at the end of the step [m].
    y_position : float64[n_y]
        Lateral positions of the rows [m].
    pressure_grid : float64[n_x, n_y]
        Nominal contact pressure on the footprint grid [Pa].
    factor_grid : float64[n_x, n_y]
        :func:`pressure_factor_grid` of the pressure grid.
    grid_x0, grid_dx : float
        First abscissa and spacing of the footprint grid [m].
    pressure_scale : float
        Multiplies the footprint pressure (current load over footprint load) [-].
    lead_edge, trail_edge, contact_length : float64[n_y]
        Front and rear ends and length of each row's contact [m].
    edge_band : float
        Width of the sub-stepped band at each edge [m].
    mass, stiffness, damping, area, width : float64[n_y]
        Per-row brush modal mass [kg], shear stiffness [N/m], damping [N s/m], rubber area [m2]
        and rubber width [m].
    coupling : float64[2]
        Stiffness of the spring to each neighbour around (index 0) and to each neighbour
        across (index 1), as fractions of the brush's own shear stiffness [-]
        (:func:`parrt.grid.coupling_ratios`).
    slip_x, slip_y : float
        Velocity of the belt material at the contact centre over the road [m/s].
    yaw_rate : float
        Yaw rate of the belt in the patch (plate yaw rate plus camber spin) [rad/s].
    rolling_speed : float
        Speed of the belt through the patch (positive rolling forward) [m/s].
    travel_speed : float
        Speed of the patch over the road [m/s].
    dt : float
        Step [s].
    friction_code, wear_code : int
        Law codes; ``friction_params``, ``wear_params`` their packed parameters.
    friction_table : float64[:, 2]
        :func:`friction_table` of the friction law.
    rho, land_ratio : float
        Tread density [kg/m3]; rubber share of the nominal area [-].
    old : float64[n_w, n_y, 2]
        Work array (start-of-step deflections of the window).
    totals : float64[N_TOTALS]
        Out: Fx, Fy, Mz, Fz, Mx about the contact centre [N, N m], frictional power, damping
        power [W], energy released at exit [J], wear mass of the step [kg], sliding and contact
        counts, the power the belt's motion puts into the brushes and the numerical power [W].
    """
    slide_index, slide, solve_work, pending = layer_work(theta_index.shape[0],
                                                         kinematics.shape[1])
    if coupling[0] > 0.0 or coupling[1] > 0.0:
        mid_step_neighbours(old, kinematics, flags, theta_index, x_position, y_position, slip_x,
                            slip_y, yaw_rate, rolling_speed, dt, trail_edge,
                            np.empty(theta_index.shape[0]))
    layer_step(
        kinematics, flags, pass_energy, wear_mass, theta_index, x_position, y_position,
        pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge, trail_edge,
        contact_length, edge_band, mass, stiffness, damping, area, width, coupling, slip_x,
        slip_y, yaw_rate, rolling_speed, travel_speed, dt, friction_code, friction_params,
        friction_table, wear_code, wear_params, rho, land_ratio, old, totals, slide_index,
        slide, solve_work, pending, 0, x_position, 0.0, 0.0)


@njit(cache=True, error_model="numpy")
def layer_work(n_w, n_y):
    """Work arrays of :func:`layer_step` for a window of ``n_w`` by ``n_y`` brushes."""
    capacity = n_w * n_y
    return (np.empty((capacity, 2), dtype=np.int64), np.empty((SLIDE_FIELDS, capacity)),
            np.empty((SOLVE_WORK_FIELDS, capacity)), np.empty(capacity, dtype=np.int64))


@njit(cache=True, error_model="numpy")
def layer_step(kinematics, flags, pass_energy, wear_mass, theta_index, x_position, y_position,
               pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
               trail_edge, contact_length, edge_band, mass, stiffness, damping, area, width,
               coupling, slip_x, slip_y, yaw_rate, rolling_speed, travel_speed, dt,
               friction_code, friction_params, friction_table, wear_code, wear_params, rho,
               land_ratio, old, totals, slide_index, slide, solve_work, pending, part,
               member_x, member_travel, band_width):
    """:func:`brush_layer_step` with its work arrays (:func:`layer_work`) given, so that a
    time loop allocates them once.

    ``part`` 0 advances every brush of the window; 1 only those outside the trailing band, 2
    only those inside it: a brush is in the band when its position at the end of the whole
    step, ``member_x``, lies within ``member_travel`` behind and ``band_width`` before its
    row's trailing edge (:func:`advance_tyre` sub-steps the band). The neighbours'
    deflections are those in ``old`` (:func:`neighbour_prediction`, by the caller)."""
    n_y = kinematics.shape[1]
    n_w = theta_index.shape[0]
    coupled = coupling[0] > 0.0 or coupling[1] > 0.0
    # per-row constants: the neighbour springs (two around, one per row beside) and the
    # implicit update of a whole step
    k_around_row = np.empty(n_y)
    k_across_row = np.empty(n_y)
    k_total_row = np.empty(n_y)
    m_h_row = np.empty(n_y)
    viscous_row = np.empty(n_y)
    covered_row = np.empty(n_y)
    for j in range(n_y):
        k = stiffness[j]
        k_around_row[j] = coupling[0] * k
        k_across_row[j] = coupling[1] * k
        k_total_row[j] = k
        if coupled:
            n_across = (1 if j > 0 else 0) + (1 if j < n_y - 1 else 0)
            k_total_row[j] = k + 2 * k_around_row[j] + n_across * k_across_row[j]
        m_h_row[j] = mass[j] / dt
        viscous_row[j] = 0.5 * k_total_row[j] * dt + damping[j]
        covered_row[j] = 0.0
        if contact_length[j] > 0.0:
            covered_row[j] = (area[j] / width[j]) * travel_speed / contact_length[j]
    # sliding brushes of whole steps are collected and solved together (independent solves
    # overlap in the processor), then finished
    n_slide = 0
    fx = 0.0
    fy = 0.0
    mz = 0.0
    fz = 0.0
    mx = 0.0
    friction_energy = 0.0
    damping_energy = 0.0
    exit_energy = 0.0
    numerical = 0.0
    input_energy = 0.0
    lost = 0.0
    sliding = 0.0
    contact = 0.0
    travel = abs(rolling_speed) * dt
    n_grid = pressure_grid.shape[0]
    peak_z, bell_width = log_speed_shape(friction_code, friction_params)
    band_low = np.inf
    band_high = -np.inf
    if part == 2:
        for j in range(n_y):
            band_low = min(band_low, trail_edge[j] - member_travel)
            band_high = max(band_high, trail_edge[j] + band_width)
    for w in range(n_w):
        if part == 2 and not band_low < member_x[w] < band_high:
            continue
        i = theta_index[w]
        x_end = x_position[w]
        for j in range(n_y):
            if part != 0:
                in_band = (trail_edge[j] - member_travel < member_x[w]
                           < trail_edge[j] + band_width)
                if in_band != (part == 2):
                    continue
            if flags[i, j] == OUT and not (trail_edge[j] - travel < x_end
                                           < lead_edge[j] + travel):
                # out of the patch, and every position of this step is beyond its ends
                continue
            y = y_position[j]
            k = stiffness[j]
            # on the pressure ramps at both ends the friction limit changes within a step
            near_edge = (trail_edge[j] - travel < x_end < trail_edge[j] + edge_band
                         or lead_edge[j] - edge_band < x_end < lead_edge[j] + travel)
            n_sub = EDGE_SUBSTEPS if near_edge else 1
            h_sub = dt / n_sub
            k_around = k_around_row[j]
            k_across = k_across_row[j]
            k_total = k_total_row[j]
            around_x = 0.0
            around_y = 0.0
            across_x = 0.0
            across_y = 0.0
            have_neighbours = False
            for sub in range(n_sub):
                # the brush moves through the patch at the rolling speed within the step
                x_step = x_end + rolling_speed * h_sub * (n_sub - 1 - sub)
                x = x_step + 0.5 * rolling_speed * h_sub
                base_x = slip_x - yaw_rate * y
                # footprint pressure and friction factor, linearly interpolated in the row
                position = (x - grid_x0) / grid_dx
                k_low = int(np.floor(position))
                if k_low < 0 or k_low >= n_grid - 1:
                    nominal = 0.0
                    factor = 0.0
                else:
                    frac = position - k_low
                    nominal = pressure_scale * ((1.0 - frac) * pressure_grid[k_low, j]
                                                + frac * pressure_grid[k_low + 1, j])
                    factor = (1.0 - frac) * factor_grid[k_low, j] + frac * factor_grid[
                        k_low + 1, j]
                if nominal <= 0.0:
                    if flags[i, j] != OUT:
                        exit_energy += release_brush(
                            kinematics, flags, pass_energy, i, j, k, mass[j], base_x,
                            slip_y + yaw_rate * x)
                    continue
                if coupled and not have_neighbours:
                    # Jacobi on the predicted deflections of the neighbours; the window
                    # is consecutive around the belt, so its neighbours around are w -/+ 1
                    have_neighbours = True
                    if j > 0:
                        across_x += old[w, j - 1, 0]
                        across_y += old[w, j - 1, 1]
                    if j < n_y - 1:
                        across_x += old[w, j + 1, 0]
                        across_y += old[w, j + 1, 1]
                    if w > 0:
                        around_x += old[w - 1, j, 0]
                        around_y += old[w - 1, j, 1]
                    if w < n_w - 1:
                        around_x += old[w + 1, j, 0]
                        around_y += old[w + 1, j, 1]
                normal_force = nominal * area[j] / land_ratio
                base_y = slip_y + yaw_rate * x
                flag = flags[i, j]
                u_x = kinematics[i, j, UX]
                u_y = kinematics[i, j, UY]
                v_x = kinematics[i, j, VX]
                v_y = kinematics[i, j, VY]
                h = h_sub
                if flag == OUT:
                    # entered during this step: only the time since it crossed the edge counts
                    if rolling_speed > 0.0:
                        h = min(h_sub, max((lead_edge[j] - x_step) / rolling_speed, 0.0))
                    elif rolling_speed < 0.0:
                        h = min(h_sub, max((trail_edge[j] - x_step) / rolling_speed, 0.0))
                    h = max(h, 1e-3 * h_sub)
                    if h < h_sub:
                        x = x_step + 0.5 * rolling_speed * h
                        nominal, factor = row_values(pressure_grid, factor_grid, grid_x0,
                                                     grid_dx, pressure_scale, x, j)
                        if nominal <= 0.0:
                            continue
                        normal_force = nominal * area[j] / land_ratio
                        base_y = slip_y + yaw_rate * x
                    u_x = 0.0
                    u_y = 0.0
                    v_x = base_x
                    v_y = base_y
                    pass_energy[i, j] = 0.0
                # return mapping: the force that keeps the tip stuck, then the friction disc
                if h == dt:
                    m_h = m_h_row[j]
                    viscous = viscous_row[j]
                else:
                    m_h = mass[j] / h
                    viscous = 0.5 * k_total * h + damping[j]
                admittance = m_h + viscous
                drive_x = (m_h * v_x - k_total * u_x + k_around * around_x
                           + k_across * across_x + viscous * base_x)
                drive_y = (m_h * v_y - k_total * u_y + k_around * around_y
                           + k_across * across_y + viscous * base_y)
                # stick test on squares: the root (and its latency before the branch) only
                # for the sliding brushes
                drive2 = drive_x * drive_x + drive_y * drive_y
                limit = static_coefficient(friction_code, friction_params, factor) * normal_force
                sticks = drive2 <= limit * limit
                drive = 0.0
                if not sticks:
                    # sliding, the inertia too goes by the trapezoidal rule: the step's
                    # velocity is the mean of its start and end velocities
                    drive_x += m_h * v_x
                    drive_y += m_h * v_y
                    admittance += m_h
                    drive = np.sqrt(drive_x * drive_x + drive_y * drive_y)
                if not sticks and n_sub == 1:
                    # a whole step's slide: solved with the others after this loop
                    slide_index[n_slide, 0] = i
                    slide_index[n_slide, 1] = j
                    slide[S_FACTOR, n_slide] = factor
                    slide[S_NORMAL, n_slide] = normal_force
                    slide[S_ADMITTANCE, n_slide] = admittance
                    slide[S_DRIVE, n_slide] = drive
                    slide[S_GUESS, n_slide] = np.sqrt(v_x * v_x + v_y * v_y) if flag == IN else 0.0
                    slide[S_DRIVE_X, n_slide] = drive_x
                    slide[S_DRIVE_Y, n_slide] = drive_y
                    slide[S_X, n_slide] = x
                    slide[S_H, n_slide] = h
                    slide[S_BASE_Y, n_slide] = base_y
                    slide[S_VX, n_slide] = v_x
                    slide[S_VY, n_slide] = v_y
                    slide[S_UX, n_slide] = u_x
                    slide[S_UY, n_slide] = u_y
                    n_slide += 1
                    continue
                if sticks:
                    new_vx = 0.0
                    new_vy = 0.0
                    force_x = -drive_x
                    force_y = -drive_y
                    speed = 0.0
                    power = 0.0
                else:
                    guess = np.sqrt(v_x * v_x + v_y * v_y) if flag == IN else 0.0
                    speed, mu = solve_sliding_speed(
                        friction_code, friction_params, friction_table, peak_z, bell_width,
                        factor, normal_force, admittance, drive, guess)
                    along_x = drive_x / drive
                    along_y = drive_y / drive
                    new_vx = speed * along_x
                    new_vy = speed * along_y
                    force_x = -mu * normal_force * along_x
                    force_y = -mu * normal_force * along_y
                    power = mu * normal_force * speed
                    sliding += h
                rate_x = new_vx - base_x
                rate_y = new_vy - base_y
                rate2 = rate_x * rate_x + rate_y * rate_y
                end_vx, end_vy, lost_kinetic = end_velocity(sticks, new_vx, new_vy, v_x, v_y,
                                                            base_x, base_y, mass[j])
                numerical += lost_kinetic
                kinematics[i, j, UX] = u_x + h * rate_x
                kinematics[i, j, UY] = u_y + h * rate_y
                kinematics[i, j, VX] = end_vx
                kinematics[i, j, VY] = end_vy
                flags[i, j] = IN
                pass_energy[i, j] += power * h
                dm = 0.0
                if power > 0.0:
                    dm = wear_mass_increment(wear_code, wear_params, power, normal_force,
                                             area[j], width[j], speed, covered_row[j],
                                             pass_energy[i, j], rho, h)
                wear_mass[i, j] += dm
                fx += force_x * h
                fy += force_y * h
                mz += (x * force_y - y * force_x) * h
                fz += normal_force * h
                mx += y * normal_force * h
                friction_energy += power * h
                damping_energy += damping[j] * rate2 * h
                input_energy -= (force_x * base_x + force_y * base_y) * h
                lost += dm
                contact += h
    solve_sliding_batch(friction_code, friction_params, friction_table, peak_z, bell_width,
                        n_slide, slide, solve_work, pending)
    # the brushes are closed as in the loop above, written out again: a shared function (not
    # inlined) halves the layer's speed, its call paying reference counts on its arrays
    for b in range(n_slide):
        i = slide_index[b, 0]
        j = slide_index[b, 1]
        speed = solve_work[W_SPEED, b]
        mu = solve_work[W_MU, b]
        normal_force = slide[S_NORMAL, b]
        drive = slide[S_DRIVE, b]
        h = slide[S_H, b]
        x = slide[S_X, b]
        y = y_position[j]
        v_x = slide[S_VX, b]
        v_y = slide[S_VY, b]
        base_x = slip_x - yaw_rate * y
        base_y = slide[S_BASE_Y, b]
        along_x = slide[S_DRIVE_X, b] / drive
        along_y = slide[S_DRIVE_Y, b] / drive
        new_vx = speed * along_x
        new_vy = speed * along_y
        force_x = -mu * normal_force * along_x
        force_y = -mu * normal_force * along_y
        power = mu * normal_force * speed
        sliding += h
        rate_x = new_vx - base_x
        rate_y = new_vy - base_y
        rate2 = rate_x * rate_x + rate_y * rate_y
        end_vx, end_vy, lost_kinetic = end_velocity(False, new_vx, new_vy, v_x, v_y, base_x,
                                                    base_y, mass[j])
        numerical += lost_kinetic
        kinematics[i, j, UX] = slide[S_UX, b] + h * rate_x
        kinematics[i, j, UY] = slide[S_UY, b] + h * rate_y
        kinematics[i, j, VX] = end_vx
        kinematics[i, j, VY] = end_vy
        flags[i, j] = IN
        pass_energy[i, j] += power * h
        dm = 0.0
        if power > 0.0:
            dm = wear_mass_increment(wear_code, wear_params, power, normal_force, area[j],
                                     width[j], speed, covered_row[j], pass_energy[i, j], rho, h)
        wear_mass[i, j] += dm
        fx += force_x * h
        fy += force_y * h
        mz += (x * force_y - y * force_x) * h
        fz += normal_force * h
        mx += y * normal_force * h
        friction_energy += power * h
        damping_energy += damping[j] * rate2 * h
        input_energy -= (force_x * base_x + force_y * base_y) * h
        lost += dm
        contact += h
    totals[TOTAL_FX] = fx / dt
    totals[TOTAL_FY] = fy / dt
    totals[TOTAL_MZ] = mz / dt
    totals[TOTAL_FZ] = fz / dt
    totals[TOTAL_MX] = mx / dt
    totals[TOTAL_FRICTION_POWER] = friction_energy / dt
    totals[TOTAL_DAMPING_POWER] = damping_energy / dt
    totals[TOTAL_EXIT_ENERGY] = exit_energy
    totals[TOTAL_WEAR_MASS] = lost
    totals[TOTAL_SLIDING] = sliding / dt
    totals[TOTAL_CONTACT] = contact / dt
    totals[TOTAL_INPUT_POWER] = input_energy / dt
    totals[TOTAL_NUMERICAL_POWER] = numerical / dt


@njit(cache=True, error_model="numpy")
def newmark_step(displacement, velocity, acceleration, force, mass_matrix, damping_matrix,
                 effective_inverse, dt):
    """One trapezoidal (Newmark average-acceleration) step of M a + C v + K q = f.

    Unconditionally stable and energy-conserving for the undamped linear system.

    Parameters
    ----------
    displacement, velocity, acceleration : float64[n]
        State at the start of the step; overwritten with the state at its end.
    force : float64[n]
        Generalised force at the end of the step.
    mass_matrix, damping_matrix : float64[n, n]
        M and C (C may hold skew gyroscopic terms).
    effective_inverse : float64[n, n]
        Inverse of ``K + 2 C / dt + 4 M / dt**2``.
    dt : float
        Step [s].
    """
    n = displacement.shape[0]
    c1 = 4.0 / (dt * dt)
    c2 = 4.0 / dt
    c3 = 2.0 / dt
    rhs = force.copy()
    for r in range(n):
        acc = 0.0
        for c in range(n):
            acc += mass_matrix[r, c] * (c1 * displacement[c] + c2 * velocity[c]
                                        + acceleration[c])
            acc += damping_matrix[r, c] * (c3 * displacement[c] + velocity[c])
        rhs[r] += acc
    new = np.zeros(n)
    for r in range(n):
        acc = 0.0
        for c in range(n):
            acc += effective_inverse[r, c] * rhs[c]
        new[r] = acc
    for r in range(n):
        delta = new[r] - displacement[r]
        new_velocity = c3 * delta - velocity[r]
        acceleration[r] = c1 * delta - c2 * velocity[r] - acceleration[r]
        velocity[r] = new_velocity
        displacement[r] = new[r]


# structural degrees of freedom, relative to the hub (ring) and in the hub frame (plate)
RING_X, RING_Y, RING_Z, RING_CAMBER, RING_TORSION, RING_YAW = 0, 1, 2, 3, 4, 5
PLATE_X, PLATE_Y, PLATE_YAW = 6, 7, 8
N_STRUCTURE = 9


@njit(cache=True, error_model="numpy")
def neighbour_prediction(old, kinematics, flags, theta_index, x_mid, y_position, slip_x,
                         slip_y, yaw_rate, ahead_band, ahead_out, member_x, trail_edge,
                         member_travel, band_width, near_band):
    """The neighbours' deflections a sub-step of the trailing band sees (:func:`advance_tyre`).

    Each window brush's deflection is carried ahead at its velocity relative to its base by
    ``ahead_band`` [s] if it is in the band (its state is that of the band's sub-step) and by
    ``ahead_out`` [s] if not (its state is still that of the step's start); brushes out of
    the patch count as undeformed. ``x_mid`` are the window's positions at the sub-step's
    middle [m]; ``member_x``, ``member_travel``, ``band_width`` decide membership as in
    :func:`layer_step`. With ``near_band`` only the columns of the window within one brush of
    the band are predicted (all the band's sub-steps need).
    """
    n_w = theta_index.shape[0]
    n_y = kinematics.shape[1]
    low = np.inf
    high = -np.inf
    if near_band:
        spacing = abs(member_x[1] - member_x[0]) if n_w > 1 else 0.0
        for j in range(n_y):
            low = min(low, trail_edge[j] - member_travel - spacing)
            high = max(high, trail_edge[j] + band_width + spacing)
    for w in range(n_w):
        if near_band and not low < member_x[w] < high:
            continue
        i = theta_index[w]
        for j in range(n_y):
            if flags[i, j] == OUT:
                old[w, j, 0] = 0.0
                old[w, j, 1] = 0.0
                continue
            in_band = trail_edge[j] - member_travel < member_x[w] < trail_edge[j] + band_width
            ahead = ahead_band if in_band else ahead_out
            old[w, j, 0] = kinematics[i, j, UX] + ahead * (
                kinematics[i, j, VX] - (slip_x - yaw_rate * y_position[j]))
            old[w, j, 1] = kinematics[i, j, UY] + ahead * (
                kinematics[i, j, VY] - (slip_y + yaw_rate * x_mid[w]))


@njit(cache=True, error_model="numpy")
def mid_step_neighbours(old, kinematics, flags, theta_index, x_position, y_position, slip_x,
                        slip_y, yaw_rate, rolling_speed, dt, trail_edge, x_mid):
    """The neighbours' deflections of a whole step (:func:`layer_step`): each brush's state at
    the step's start carried to mid-step, ``u + dt/2 (v - v_base)`` (exact for a brush that
    stays stuck: Jacobi with this predictor lags by the step squared, not by the step).
    ``x_mid`` is work space of the window's length."""
    for w in range(theta_index.shape[0]):
        x_mid[w] = x_position[w] + 0.5 * rolling_speed * dt
    neighbour_prediction(old, kinematics, flags, theta_index, x_mid, y_position, slip_x, slip_y,
                         yaw_rate, 0.5 * dt, 0.5 * dt, x_position, trail_edge, 0.0, 0.0, False)


@njit(cache=True, error_model="numpy")
def band_step(kinematics, flags, pass_energy, wear_mass, theta_index, x_position, y_position,
              pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
              trail_edge, contact_length, edge_band, band_substeps, band_width, mass,
              stiffness, damping, area, width, coupling, slip_x, slip_y, yaw_rate,
              rolling_speed, travel_speed, dt, friction_code, friction_params, friction_table,
              wear_code, wear_params, rho, land_ratio, old, old_rest, x_sub, x_mid,
              band_totals, totals, slide_index, slide, solve_work, pending):
    """One step of the brush layer with its trailing band sub-stepped (``band_substeps`` of
    :func:`advance_tyre`); ``totals`` as of :func:`layer_step` for the whole step.

    The rest of the patch sees the band's brushes as :func:`layer_step` sees every neighbour
    (predicted at mid-step from the step's start); the band's sub-steps see the rest at their
    start-of-step state carried to the sub-step's middle. The band lies at ``trail_edge``,
    where the brushes leave when the belt rolls forward; rolling backwards they leave at the
    leading edge, which is then only edge sub-stepped as usual.
    """
    n_w = theta_index.shape[0]
    member_travel = abs(rolling_speed) * dt
    h = dt / band_substeps
    mid_step_neighbours(old_rest, kinematics, flags, theta_index, x_position, y_position,
                        slip_x, slip_y, yaw_rate, rolling_speed, dt, trail_edge, x_mid)
    for t in range(N_TOTALS):
        band_totals[t] = 0.0
    for sub in range(band_substeps):
        for w in range(n_w):
            x_sub[w] = x_position[w] + rolling_speed * h * (band_substeps - 1 - sub)
            x_mid[w] = x_sub[w] + 0.5 * rolling_speed * h
        neighbour_prediction(old, kinematics, flags, theta_index, x_mid, y_position, slip_x,
                             slip_y, yaw_rate, 0.5 * h, (sub + 0.5) * h, x_position,
                             trail_edge, member_travel, band_width, True)
        # the sub-steps resolve the band's ramp themselves: no edge sub-steps within them
        # but for the brushes that cross the edge
        layer_step(kinematics, flags, pass_energy, wear_mass, theta_index, x_sub, y_position,
                   pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
                   trail_edge, contact_length, 0.0, mass, stiffness, damping, area,
                   width, coupling, slip_x, slip_y, yaw_rate, rolling_speed, travel_speed, h,
                   friction_code, friction_params, friction_table, wear_code, wear_params, rho,
                   land_ratio, old, totals, slide_index, slide, solve_work, pending, 2,
                   x_position, member_travel, band_width)
        for t in range(N_TOTALS):
            # rates over the sub-step count for its share of the step; energies as they are
            if t in (TOTAL_EXIT_ENERGY, TOTAL_WEAR_MASS):
                band_totals[t] += totals[t]
            else:
                band_totals[t] += totals[t] / band_substeps
    layer_step(kinematics, flags, pass_energy, wear_mass, theta_index, x_position, y_position,
               pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
               trail_edge, contact_length, edge_band, mass, stiffness, damping, area, width,
               coupling, slip_x, slip_y, yaw_rate, rolling_speed, travel_speed, dt,
               friction_code, friction_params, friction_table, wear_code, wear_params, rho,
               land_ratio, old_rest, totals, slide_index, slide, solve_work, pending, 1,
               x_position, member_travel, band_width)
    for t in range(N_TOTALS):
        totals[t] += band_totals[t]


@njit(cache=True, error_model="numpy")
def advance_tyre(n_steps, dt, rotation, kinematics, flags, pass_energy, wear_mass, y_position,
                 pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
                 trail_edge, contact_length, edge_band, band_substeps, band_width, mass,
                 stiffness, damping, area, width,
                 coupling, friction_code, friction_params, friction_table, wear_code,
                 wear_params, rho, land_ratio, window_half_length, rolling_radius, hub_vx,
                 hub_vy, hub_spin, camber_yaw_rate, rigid, displacement, velocity, acceleration,
                 mass_matrix, damping_matrix, effective_inverse, totals_record, state_record):
    """Advance the tyre on imposed hub motion by ``n_steps`` steps of ``dt``.

    The brush layer is stepped first with the plate velocity of the previous step, then the
    structure (ring and plate, :func:`newmark_step`) with the contact forces just found
    (staggered coupling; stable while the steps resolve the plate-brush frequency).

    Parameters
    ----------
    rotation : float64[1]
        Spin angle of the belt [rad]; updated.
    edge_band : float
        Width of the sub-stepped band at the patch edges [m].
    band_substeps : int
        With neighbour coupling and more than 1, the brushes within ``band_width`` [m] before
        their row's trailing edge are advanced together in this many sub-steps, their
        neighbours predicted anew before each (:func:`neighbour_prediction`), and the rest of
        the patch in one step: near the trailing edge the brushes of a row snap out one after
        another and move against their neighbours, which a step that holds the neighbours
        cannot follow (docs/tyre.md, Small slip).
    window_half_length : float
        Brushes with ``|x|`` below this are examined for contact [m].
    rolling_radius : float
        Effective rolling radius [m]: belt speed through the patch is spin x this.
    hub_vx, hub_vy : float
        Hub velocity over the road in the wheel frame [m/s].
    hub_spin : float
        Wheel (rim) spin rate [rad/s], positive rolling forward.
    camber_yaw_rate : float
        Yaw rate the ring's inclination adds to the belt in the patch [rad/s]
        (:meth:`parrt.model.TyreModel.camber_yaw_rate`).
    rigid : bool
        Frozen structure: the plate keeps the yaw in ``displacement`` and does not move (all
        zeros: a rigid carcass).
    displacement, velocity, acceleration : float64[N_STRUCTURE]
        Structural state; updated.
    totals_record : float64[n_steps, N_TOTALS]
        Out: the brush totals of each step.
    state_record : float64[n_steps, N_STRUCTURE]
        Out: the structural displacements after each step.

    Other parameters are those of :func:`brush_layer_step` and :func:`newmark_step`.
    """
    n_theta = kinematics.shape[0]
    n_y = kinematics.shape[1]
    pitch_angle = 2.0 * np.pi / n_theta
    half_count = int(np.ceil(window_half_length / (rolling_radius * pitch_angle))) + 1
    n_w = 2 * half_count + 1
    theta_index = np.zeros(n_w, dtype=np.int64)
    x_position = np.zeros(n_w)
    old = np.zeros((n_w, n_y, 2))
    old_rest = np.zeros((n_w, n_y, 2))
    x_sub = np.zeros(n_w)
    x_mid = np.zeros(n_w)
    band_totals = np.zeros(N_TOTALS)
    totals = np.zeros(N_TOTALS)
    force = np.zeros(N_STRUCTURE)
    banded = (coupling[0] > 0.0 or coupling[1] > 0.0) and band_substeps > 1
    slide_index, slide, solve_work, pending = layer_work(n_w, n_y)
    for step in range(n_steps):
        ring_spin = hub_spin + (0.0 if rigid else velocity[RING_TORSION])
        rotation[0] += ring_spin * dt
        centre = int(np.floor(rotation[0] / pitch_angle + 0.5))
        for w in range(n_w):
            index = centre - half_count + w
            theta_index[w] = index % n_theta
            # material brush i sits at angle i*pitch; rolling forward carries it rearwards
            x_position[w] = rolling_radius * (index * pitch_angle - rotation[0])
        if rigid:
            # frozen structure: the plate keeps its given yaw and does not move
            plate_yaw = displacement[PLATE_YAW]
            plate_vx = 0.0
            plate_vy = 0.0
            plate_yaw_rate = 0.0
        else:
            plate_yaw = displacement[PLATE_YAW]
            plate_vx = velocity[PLATE_X]
            plate_vy = velocity[PLATE_Y]
            plate_yaw_rate = velocity[PLATE_YAW]
        cos_yaw = np.cos(plate_yaw)
        sin_yaw = np.sin(plate_yaw)
        road_x = hub_vx * cos_yaw + hub_vy * sin_yaw
        road_y = -hub_vx * sin_yaw + hub_vy * cos_yaw
        rolling_speed = ring_spin * rolling_radius
        slip_x = road_x + plate_vx - rolling_speed
        slip_y = road_y + plate_vy
        yaw_rate = plate_yaw_rate + camber_yaw_rate
        travel = np.sqrt(hub_vx * hub_vx + hub_vy * hub_vy)
        if banded:
            band_step(kinematics, flags, pass_energy, wear_mass, theta_index, x_position,
                      y_position, pressure_grid, factor_grid, grid_x0, grid_dx,
                      pressure_scale, lead_edge, trail_edge, contact_length, edge_band,
                      band_substeps, band_width, mass, stiffness, damping, area, width,
                      coupling, slip_x, slip_y, yaw_rate, rolling_speed, travel, dt,
                      friction_code, friction_params, friction_table, wear_code, wear_params,
                      rho, land_ratio, old, old_rest, x_sub, x_mid, band_totals, totals,
                      slide_index, slide, solve_work, pending)
        else:
            if coupling[0] > 0.0 or coupling[1] > 0.0:
                mid_step_neighbours(old, kinematics, flags, theta_index, x_position, y_position,
                                    slip_x, slip_y, yaw_rate, rolling_speed, dt, trail_edge,
                                    x_mid)
            layer_step(
                kinematics, flags, pass_energy, wear_mass, theta_index, x_position, y_position,
                pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
                trail_edge, contact_length, edge_band, mass, stiffness, damping, area, width,
                coupling, slip_x, slip_y, yaw_rate, rolling_speed, travel, dt, friction_code,
                friction_params, friction_table, wear_code, wear_params, rho, land_ratio, old,
                totals, slide_index, slide, solve_work, pending, 0, x_position, 0.0, 0.0)
        for t in range(N_TOTALS):
            totals_record[step, t] = totals[t]
        if not rigid:
            for r in range(N_STRUCTURE):
                force[r] = 0.0
            force[PLATE_X] = totals[TOTAL_FX]
            force[PLATE_Y] = totals[TOTAL_FY]
            force[PLATE_YAW] = totals[TOTAL_MZ]
            force[RING_Z] = totals[TOTAL_FZ]
            force[RING_CAMBER] = totals[TOTAL_MX]
            newmark_step(displacement, velocity, acceleration, force, mass_matrix,
                         damping_matrix, effective_inverse, dt)
        for r in range(N_STRUCTURE):
            state_record[step, r] = displacement[r]
