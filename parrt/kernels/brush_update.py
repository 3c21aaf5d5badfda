"""numba kernels of one brush's update over a step or sub-step, written once for the
one-thread brush layer (:mod:`parrt.kernels.brush`) and the layer shared among threads
(:mod:`parrt.kernels.brush_rows`).

The per-brush functions are inlined into their callers by numba (``inline="always"``): a call
that is not inlined pays reference counts on its arrays at every brush and halves the layer's
speed. Each returns the brush's terms of the step's totals as a tuple in the order of the
``TOTAL_*`` slots of :mod:`parrt.kernels.layout` (time integrals over the (sub-)step: forces
and moments [N s, N m s], energies [J], wear mass [kg], sliding and contact time [s]); the
callers either add them up in registers (one thread) or record them brush by brush for a sum
in the same order (threads).

Conventions: ISO 8855 axes at the contact centre (x forward, y left, z up); forces are those of
the road on the tyre; SI units throughout. Twin: the per-brush update of
``tests/reference/brush_numpy.py``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from parrt.kernels.friction import static_coefficient
from parrt.kernels.layout import (
    IN,
    N_TOTALS,
    OUT,
    S_ADMITTANCE,
    S_BASE_Y,
    S_DRIVE,
    S_DRIVE_X,
    S_DRIVE_Y,
    S_FACTOR,
    S_GUESS,
    S_H,
    S_NORMAL,
    S_UX,
    S_UY,
    S_VX,
    S_VY,
    S_X,
    TOTAL_EXIT_ENERGY,
    TOTAL_WEAR_MASS,
    UX,
    UY,
    VX,
    VY,
    W_MU,
    W_SPEED,
)
from parrt.kernels.patch import end_velocity, release_brush, row_values
from parrt.kernels.solve import solve_sliding_speed
from parrt.kernels.wear import wear_mass_increment

# the patch edges, where the pressure changes fastest, are sub-stepped this many times
EDGE_SUBSTEPS = 2


@njit(cache=True, error_model="numpy")
def row_constants(brushes, contact_length, travel_speed, dt, n_y):
    """Per-row constants of a step's implicit update: the neighbour springs (two around, one
    per row beside) and the terms of a whole step.

    Parameters
    ----------
    brushes : tuple
        ``(mass, stiffness, damping, area, width, coupling)`` of
        :func:`parrt.kernels.brush.brush_layer_step` [kg, N/m, N s/m, m2, m, -].
    contact_length : float64[n_y]
        Length of each row's contact [m].
    travel_speed : float
        Speed of the patch over the road [m/s].
    dt : float
        Step [s].
    n_y : int
        Rows.

    Returns
    -------
    tuple of float64[n_y]
        Stiffness to each neighbour around and across [N/m], the total stiffness on the tip
        [N/m], ``m / dt`` [kg/s], the viscous term ``K_total dt / 2 + c`` [N s/m] and the
        rubber area swept per second per unit contact length (the wear laws' coverage) [m/s].
    """
    mass, stiffness, damping, area, width, coupling = brushes
    coupled = coupling[0] > 0.0 or coupling[1] > 0.0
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
    return k_around_row, k_across_row, k_total_row, m_h_row, viscous_row, covered_row


@njit(cache=True, error_model="numpy")
def band_limits(part, trail_edge, member_travel, band_width):
    """Bounds of the trailing band over all rows [m]: a window brush whose end-of-step
    position lies outside them is in no row's band (``part`` 2 only; else infinite).

    Parameters
    ----------
    part : int
        Which brushes: 0 all, 1 outside the trailing band, 2 inside it.
    trail_edge : float64[n_y]
        Rear end of each row's contact [m].
    member_travel, band_width : float
        How far behind [m] and before [m] its row's trailing edge a brush is in the band.
    """
    band_low = np.inf
    band_high = -np.inf
    if part == 2:
        for j in range(trail_edge.shape[0]):
            band_low = min(band_low, trail_edge[j] - member_travel)
            band_high = max(band_high, trail_edge[j] + band_width)
    return band_low, band_high


@njit(inline="always", error_model="numpy")
def neighbour_sums(old, w, j, n_w, n_y):
    """Sums of the predicted deflections of a window brush's neighbours around and across [m]
    (Jacobi; the window is consecutive around the belt, so its neighbours around are
    ``w -/+ 1``).

    Parameters
    ----------
    old : float64[n_w, n_y, 2]
        The neighbours' deflections [m].
    w, j : int
        Window entry and row of the brush.
    n_w, n_y : int
        Entries of the window and rows.

    Returns
    -------
    tuple of float
        ``(around_x, around_y, across_x, across_y)`` [m].
    """
    around_x = 0.0
    around_y = 0.0
    across_x = 0.0
    across_y = 0.0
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
    return around_x, around_y, across_x, across_y


@njit(inline="always", error_model="numpy")
def close_brush(state, brushes, laws, covered, i, j, sticks, speed, mu, normal_force, drive,
                start, base, h, x, y):
    """Finish a brush's (sub-)step once its stick/slip state and sliding speed are known:
    update its state, its pass energy and its wear; return its terms of the totals.

    Parameters
    ----------
    state : tuple
        ``(kinematics, flags, pass_energy, wear_mass)`` of
        :func:`parrt.kernels.brush.brush_layer_step`; the brush's entries are updated.
    brushes : tuple
        ``(mass, stiffness, damping, area, width, coupling)`` of
        :func:`parrt.kernels.brush.brush_layer_step`.
    laws : tuple
        ``(friction_code, friction_params, friction_table, wear_code, wear_params, rho,
        land_ratio)`` of :func:`parrt.kernels.brush.brush_layer_step`.
    covered : float
        The row's coverage for the wear laws (:func:`row_constants`) [m/s].
    i, j : int
        Circumferential index and row of the brush.
    sticks : bool
        Whether the tip sticks (then ``speed``, ``mu`` and the drive's length are unused).
    speed, mu : float
        Sliding speed [m/s] and dynamic friction coefficient [-] of a sliding tip.
    normal_force : float
        The brush's normal force [N].
    drive : tuple
        ``(drive_x, drive_y, drive_length)``: the force that keeps the tip stuck, or, sliding,
        the sliding drive, and its length [N].
    start : tuple
        ``(u_x, u_y, v_x, v_y)``: the deflection [m] and tip velocity [m/s] at the start.
    base : tuple
        ``(base_x, base_y)``: velocity of the brush's base over the road [m/s].
    h : float
        The (sub-)step the brush is advanced for [s].
    x, y : float
        Its position at mid-(sub-)step, the lever arms of the moments [m].

    Returns
    -------
    tuple of float
        The brush's terms of the totals, in the order of the ``TOTAL_*`` slots.
    """
    kinematics, flags, pass_energy, wear_mass = state
    mass, stiffness, damping, area, width, coupling = brushes
    friction_code, friction_params, friction_table, wear_code, wear_params, rho, land_ratio = laws
    drive_x, drive_y, drive_length = drive
    u_x, u_y, v_x, v_y = start
    base_x, base_y = base
    if sticks:
        new_vx = 0.0
        new_vy = 0.0
        force_x = -drive_x
        force_y = -drive_y
        power = 0.0
        sliding = 0.0
    else:
        along_x = drive_x / drive_length
        along_y = drive_y / drive_length
        new_vx = speed * along_x
        new_vy = speed * along_y
        force_x = -mu * normal_force * along_x
        force_y = -mu * normal_force * along_y
        power = mu * normal_force * speed
        sliding = h
    rate_x = new_vx - base_x
    rate_y = new_vy - base_y
    rate2 = rate_x * rate_x + rate_y * rate_y
    end_vx, end_vy, lost_kinetic = end_velocity(sticks, new_vx, new_vy, v_x, v_y, base_x,
                                                base_y, mass[j])
    kinematics[i, j, UX] = u_x + h * rate_x
    kinematics[i, j, UY] = u_y + h * rate_y
    kinematics[i, j, VX] = end_vx
    kinematics[i, j, VY] = end_vy
    if flags[i, j] != IN:
        flags[i, j] = IN
    pass_energy[i, j] += power * h
    dm = 0.0
    if power > 0.0:
        dm = wear_mass_increment(wear_code, wear_params, power, normal_force, area[j],
                                 width[j], speed, covered, pass_energy[i, j], rho, h)
    wear_mass[i, j] += dm
    # the TOTAL_* order: Fx, Fy, Mz, Fz, Mx, friction, damping, exit, wear, sliding, contact,
    # input, numerical; x - y is x + (-y), to the bit
    return (force_x * h, force_y * h, (x * force_y - y * force_x) * h, normal_force * h,
            y * normal_force * h, power * h, damping[j] * rate2 * h, 0.0, dm, sliding, h,
            -((force_x * base_x + force_y * base_y) * h), lost_kinetic)


@njit(inline="always", error_model="numpy")
def brush_substep(state, footprint, brushes, motion, laws, rows, neighbours, slides, i, j, w,
                  y, x_step, h_sub, n_sub, dt, n_slide, speed_shape):
    """Advance one brush over one (sub-)step of :func:`parrt.kernels.brush.brush_layer_step`
    (whose docstring gives the scheme): the footprint values at its mid-(sub-)step position,
    its release or entry, the return mapping on the friction disc, and its closing
    (:func:`close_brush`), or, for a whole step's slide, its fields written for the batch
    solve (:func:`parrt.kernels.solve.solve_sliding_batch`) and closed after it.

    Parameters
    ----------
    state : tuple
        ``(kinematics, flags, pass_energy, wear_mass)``; the brush's entries are updated.
    footprint : tuple
        ``(pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
        trail_edge, contact_length)`` of :func:`parrt.kernels.brush.brush_layer_step`.
    brushes : tuple
        ``(mass, stiffness, damping, area, width, coupling)``.
    motion : tuple
        ``(slip_x, slip_y, yaw_rate, rolling_speed, travel_speed)`` [m/s, m/s, rad/s, m/s,
        m/s].
    laws : tuple
        ``(friction_code, friction_params, friction_table, wear_code, wear_params, rho,
        land_ratio)``.
    rows : tuple
        :func:`row_constants` of the step.
    neighbours : tuple
        :func:`neighbour_sums` of the brush [m].
    slides : tuple
        ``(slide_index, slide)``: indices ``(i, j, w)`` and fields
        (:data:`~parrt.kernels.layout.SLIDE_FIELDS`) of the whole steps' slides collected so
        far; entry ``n_slide`` is written for a deferred slide.
    i, j, w : int
        Circumferential index, row and window entry of the brush.
    y : float
        Lateral position of its row [m].
    x_step : float
        Its position at the end of the (sub-)step [m].
    h_sub : float
        The (sub-)step [s].
    n_sub : int
        Sub-steps of the brush in this step (a whole step's slide is deferred only for 1).
    dt : float
        Step [s].
    n_slide : int
        Slides collected so far.
    speed_shape : tuple
        ``(peak_z, bell_width)`` of :func:`parrt.kernels.friction.log_speed_shape`.

    Returns
    -------
    deferred : bool
        Whether the brush slides over the whole step and was collected for the batch solve
        (its terms are then zero, and the caller counts the slide).
    terms : tuple of float
        Its terms of the totals, in the order of the ``TOTAL_*`` slots.
    """
    kinematics, flags, pass_energy, wear_mass = state
    (pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge, trail_edge,
     contact_length) = footprint
    mass, stiffness, damping, area, width, coupling = brushes
    slip_x, slip_y, yaw_rate, rolling_speed, travel_speed = motion
    friction_code, friction_params, friction_table, wear_code, wear_params, rho, land_ratio = laws
    k_around_row, k_across_row, k_total_row, m_h_row, viscous_row, covered_row = rows
    around_x, around_y, across_x, across_y = neighbours
    slide_index, slide = slides
    peak_z, bell_width = speed_shape
    k = stiffness[j]
    k_around = k_around_row[j]
    k_across = k_across_row[j]
    k_total = k_total_row[j]
    n_grid = pressure_grid.shape[0]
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
        factor = (1.0 - frac) * factor_grid[k_low, j] + frac * factor_grid[k_low + 1, j]
    if nominal <= 0.0:
        exit_energy = 0.0
        if flags[i, j] != OUT:
            exit_energy = release_brush(kinematics, flags, pass_energy, i, j, k, mass[j],
                                        base_x, slip_y + yaw_rate * x)
        return False, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, exit_energy, 0.0, 0.0, 0.0, 0.0, 0.0)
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
            nominal, factor = row_values(pressure_grid, factor_grid, grid_x0, grid_dx,
                                         pressure_scale, x, j)
            if nominal <= 0.0:
                return False, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                               0.0)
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
    drive_x = (m_h * v_x - k_total * u_x + k_around * around_x + k_across * across_x
               + viscous * base_x)
    drive_y = (m_h * v_y - k_total * u_y + k_around * around_y + k_across * across_y
               + viscous * base_y)
    # stick test on squares: the root (and its latency before the branch) only for the
    # sliding brushes
    drive2 = drive_x * drive_x + drive_y * drive_y
    limit = static_coefficient(friction_code, friction_params, factor) * normal_force
    sticks = drive2 <= limit * limit
    drive = 0.0
    if not sticks:
        # sliding, the inertia too goes by the trapezoidal rule: the step's velocity is the
        # mean of its start and end velocities
        drive_x += m_h * v_x
        drive_y += m_h * v_y
        admittance += m_h
        drive = np.sqrt(drive_x * drive_x + drive_y * drive_y)
    guess = 0.0
    if not sticks and flag == IN:
        guess = np.sqrt(v_x * v_x + v_y * v_y)
    if not sticks and n_sub == 1:
        # a whole step's slide: solved with the others after the caller's loop
        slide_index[n_slide, 0] = i
        slide_index[n_slide, 1] = j
        slide_index[n_slide, 2] = w
        slide[S_FACTOR, n_slide] = factor
        slide[S_NORMAL, n_slide] = normal_force
        slide[S_ADMITTANCE, n_slide] = admittance
        slide[S_DRIVE, n_slide] = drive
        slide[S_GUESS, n_slide] = guess
        slide[S_DRIVE_X, n_slide] = drive_x
        slide[S_DRIVE_Y, n_slide] = drive_y
        slide[S_X, n_slide] = x
        slide[S_H, n_slide] = h
        slide[S_BASE_Y, n_slide] = base_y
        slide[S_VX, n_slide] = v_x
        slide[S_VY, n_slide] = v_y
        slide[S_UX, n_slide] = u_x
        slide[S_UY, n_slide] = u_y
        return True, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    speed = 0.0
    mu = 0.0
    if not sticks:
        speed, mu = solve_sliding_speed(friction_code, friction_params, friction_table, peak_z,
                                        bell_width, factor, normal_force, admittance, drive,
                                        guess)
    return False, close_brush(state, brushes, laws, covered_row[j], i, j, sticks, speed, mu,
                              normal_force, (drive_x, drive_y, drive), (u_x, u_y, v_x, v_y),
                              (base_x, base_y), h, x, y)


@njit(inline="always", error_model="numpy")
def close_slide(state, brushes, laws, covered_row, slides, solve_work, y_position, slip_x,
                yaw_rate, b):
    """Close the ``b``-th whole step's slide collected by :func:`brush_substep`, once the
    batch solve has found its speed; return its indices and its terms of the totals.

    Parameters
    ----------
    state, brushes, laws : tuple
        As of :func:`brush_substep`.
    covered_row : float64[n_y]
        The rows' coverage for the wear laws (:func:`row_constants`) [m/s].
    slides : tuple
        ``(slide_index, slide)`` of the collected slides.
    solve_work : float64[SOLVE_WORK_FIELDS, :]
        Work array of :func:`parrt.kernels.solve.solve_sliding_batch`, holding the speeds
        [m/s] and friction coefficients [-].
    y_position : float64[n_y]
        Lateral positions of the rows [m].
    slip_x, yaw_rate : float
        Velocity of the belt material at the contact centre over the road along x [m/s] and
        the yaw rate of the belt in the patch [rad/s].
    b : int
        Which slide.

    Returns
    -------
    i, j, w : int
        Circumferential index, row and window entry of the brush.
    terms : tuple of float
        Its terms of the totals, in the order of the ``TOTAL_*`` slots.
    """
    slide_index, slide = slides
    i = slide_index[b, 0]
    j = slide_index[b, 1]
    w = slide_index[b, 2]
    y = y_position[j]
    terms = close_brush(state, brushes, laws, covered_row[j], i, j, False,
                        solve_work[W_SPEED, b], solve_work[W_MU, b], slide[S_NORMAL, b],
                        (slide[S_DRIVE_X, b], slide[S_DRIVE_Y, b], slide[S_DRIVE, b]),
                        (slide[S_UX, b], slide[S_UY, b], slide[S_VX, b], slide[S_VY, b]),
                        (slip_x - yaw_rate * y, slide[S_BASE_Y, b]), slide[S_H, b],
                        slide[S_X, b], y)
    return i, j, w, terms


@njit(inline="always", error_model="numpy")
def brush_substeps(part, flag, j, x_end, member_x, edges, band, travel):
    """How many sub-steps a window brush takes in this step: 0 when it is skipped (not in the
    brushes of ``part``, or out of the patch with every position of the step beyond its
    row's ends), :data:`EDGE_SUBSTEPS` near the patch edges (where the friction limit
    changes within a step), else 1.

    Parameters
    ----------
    part : int
        Which brushes: 0 all, 1 outside the trailing band, 2 inside it.
    flag : int
        The brush's contact flag (OUT or IN).
    j : int
        Its row.
    x_end : float
        Its position at the end of the (sub-)step being taken [m].
    member_x : float
        Its position at the end of the whole step [m].
    edges : tuple
        ``(lead_edge, trail_edge, edge_band)``: the rows' front and rear ends [m] and the
        width of the sub-stepped band at each edge [m].
    band : tuple
        ``(member_travel, band_width)``: how far behind [m] and before [m] its row's
        trailing edge a brush is in the trailing band.
    travel : float
        How far the belt moves in the step [m].
    """
    lead_edge, trail_edge, edge_band = edges
    member_travel, band_width = band
    if part != 0:
        in_band = trail_edge[j] - member_travel < member_x < trail_edge[j] + band_width
        if in_band != (part == 2):
            return 0
    if flag == OUT and not (trail_edge[j] - travel < x_end < lead_edge[j] + travel):
        # out of the patch, and every position of this step is beyond its ends
        return 0
    near_edge = (trail_edge[j] - travel < x_end < trail_edge[j] + edge_band
                 or lead_edge[j] - edge_band < x_end < lead_edge[j] + travel)
    return EDGE_SUBSTEPS if near_edge else 1


@njit(inline="always", error_model="numpy")
def add_terms(sums, terms):
    """``sums + terms`` slot by slot, for thirteen running sums kept in registers (an array of
    sums would go through memory on every addition).

    Parameters
    ----------
    sums, terms : tuple of float
        Running sums and a brush's terms, in the order of the ``TOTAL_*`` slots.
    """
    return (sums[0] + terms[0], sums[1] + terms[1], sums[2] + terms[2], sums[3] + terms[3],
            sums[4] + terms[4], sums[5] + terms[5], sums[6] + terms[6], sums[7] + terms[7],
            sums[8] + terms[8], sums[9] + terms[9], sums[10] + terms[10],
            sums[11] + terms[11], sums[12] + terms[12])


@njit(inline="always", error_model="numpy")
def recorded_terms(record, w, j, stage):
    """A brush's terms as :func:`store_terms` recorded them, as a tuple.

    Parameters
    ----------
    record : float64[n_w, n_y, n_stages, N_TOTALS]
        The records.
    w, j, stage : int
        Window entry, row and sub-step (or 0).
    """
    return (record[w, j, stage, 0], record[w, j, stage, 1], record[w, j, stage, 2],
            record[w, j, stage, 3], record[w, j, stage, 4], record[w, j, stage, 5],
            record[w, j, stage, 6], record[w, j, stage, 7], record[w, j, stage, 8],
            record[w, j, stage, 9], record[w, j, stage, 10], record[w, j, stage, 11],
            record[w, j, stage, 12])


@njit(inline="always", error_model="numpy")
def store_terms(record, w, j, stage, terms):
    """Record a brush's terms of the totals, for a sum in a chosen order.

    Parameters
    ----------
    record : float64[n_w, n_y, n_stages, N_TOTALS]
        The records; entry ``[w, j, stage]`` is written.
    w, j, stage : int
        Window entry, row and sub-step (or 0).
    terms : tuple of float
        The terms, in the order of the ``TOTAL_*`` slots.
    """
    record[w, j, stage, 0] = terms[0]
    record[w, j, stage, 1] = terms[1]
    record[w, j, stage, 2] = terms[2]
    record[w, j, stage, 3] = terms[3]
    record[w, j, stage, 4] = terms[4]
    record[w, j, stage, 5] = terms[5]
    record[w, j, stage, 6] = terms[6]
    record[w, j, stage, 7] = terms[7]
    record[w, j, stage, 8] = terms[8]
    record[w, j, stage, 9] = terms[9]
    record[w, j, stage, 10] = terms[10]
    record[w, j, stage, 11] = terms[11]
    record[w, j, stage, 12] = terms[12]


@njit(cache=True, error_model="numpy")
def write_totals(sums, dt, totals):
    """The step's totals from the sums of its brushes' terms: time averages over the step,
    but the exit energy [J] and the wear mass [kg], which are the step's own.

    Parameters
    ----------
    sums : tuple of float
        The sums, in the order of the ``TOTAL_*`` slots.
    dt : float
        Step [s].
    totals : float64[N_TOTALS]
        Out: the totals of :func:`parrt.kernels.brush.brush_layer_step`.
    """
    for field in range(N_TOTALS):
        totals[field] = sums[field] / dt
    totals[TOTAL_EXIT_ENERGY] = sums[TOTAL_EXIT_ENERGY]
    totals[TOTAL_WEAR_MASS] = sums[TOTAL_WEAR_MASS]
