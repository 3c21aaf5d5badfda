"""numba kernels of the brush layer: one step of the brushes in the patch window.

The brush update is written once, in :func:`advance_blocks`, which advances blocks of
:data:`COLUMNS_PER_BLOCK` columns of the patch window and sums their terms of the step's totals
block by block. The totals are the blocks' sums added in block order (:func:`combine_blocks`),
whether one thread advances every block (:func:`layer_step`) or several threads share them
(:func:`parrt.kernels.brush_threads.layer_blocks`): the same sums to the bit, whoever did a block.
Conventions: ISO 8855 axes at the contact centre (x forward, y left, z up); forces are those of
the road on the tyre; SI units throughout. Twin: ``tests/reference/brush_numpy.py``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from parrt.kernels.brush_update import (
    EDGE_SUBSTEPS,
    add_terms,
    band_limits,
    close_brush,
    row_constants,
    with_wear,
    write_totals,
)
from parrt.kernels.friction import log_speed_shape, static_coefficient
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
    SLIDE_FIELDS,
    SOLVE_WORK_FIELDS,
    TOTAL_EXIT_ENERGY,
    TOTAL_WEAR_MASS,
    UX,
    UY,
    VX,
    VY,
    W_MU,
    W_SPEED,
)
from parrt.kernels.neighbours import mid_step_neighbours
from parrt.kernels.patch import release_brush, row_values
from parrt.kernels.solve import solve_sliding_batch, solve_sliding_speed
from parrt.kernels.sync import atomic_add
from parrt.kernels.wear import wear_mass_increment

__all__ = ["CLAIM_SLOT", "EDGE_SUBSTEPS", "COLUMNS_PER_BLOCK", "advance_blocks", "block_count",
           "brush_layer_step", "combine_blocks", "layer_step", "layer_work"]

# the slot of a counter array that counts the blocks of the window taken (by the threads of a step:
# parrt.kernels.loop.threads_work; slots 0 and 1 are the barrier's)
CLAIM_SLOT = 2
# columns of the patch window (brushes one behind another, every row of each) a block of the
# brush layer holds: the unit its totals are summed in, and the unit threads share. A column's
# brushes lie together in memory, so threads writing different blocks do not take cache lines
# from each other at every brush; some ten blocks a step let a thread on a slower core take
# fewer of them
COLUMNS_PER_BLOCK = 4


@njit(cache=True)
def block_count(n_w):
    """Blocks of :data:`COLUMNS_PER_BLOCK` columns (the last may hold fewer) in a window of
    ``n_w`` columns.

    Parameters
    ----------
    n_w : int
        Columns of the window.
    """
    return (n_w + COLUMNS_PER_BLOCK - 1) // COLUMNS_PER_BLOCK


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
    tips that friction catches (:func:`~parrt.kernels.patch.end_velocity`), reported as numerical
    power so that the energy balance closes. Neighbour coupling is implicit in the brush's own
    deflection and explicit in its neighbours' (Jacobi), taken at mid-step as predicted from the
    step's start, ``u + dt/2 (v - v_base)``. Brushes near the patch edges, within
    ``edge_band`` inside a row's leading or trailing edge, are advanced in ``EDGE_SUBSTEPS``
    sub-steps at their own positions: there the friction limit changes within a step, and at
    the trailing edge the brushes snap back. Stick/slip is a return mapping on the friction
    disc: with the tip stuck, the implicit update gives the force needed to stick; when that
    exceeds ``mu_s F_n`` the brush slides with ``mu_d(p, s) F_n`` opposite the sliding
    velocity, the speed ``s`` solving the same implicit update
    (:func:`~parrt.kernels.solve.solve_sliding_speed`). A brush whose mid-step position has entered
    the patch starts undeformed with its tip moving with its base and is advanced only for the time
    since it crossed the edge (from the middle of that time); a brush whose mid-step position has
    left releases its elastic and vibration energy (:func:`release_brush`) and starts anew.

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
        :func:`~parrt.kernels.friction.pressure_factor_grid` of the pressure grid.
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
        Law codes (:data:`parrt.law_codes.FRICTION_CODES`,
        :data:`parrt.law_codes.WEAR_CODES`).
    friction_params, wear_params : float64[:]
        Their packed parameters (:meth:`parrt.laws.Law.pack`).
    friction_table : float64[:, 2]
        :func:`~parrt.kernels.friction.friction_table` of the friction law.
    rho, land_ratio : float
        Tread density [kg/m3]; rubber share of the nominal area [-].
    old : float64[n_w, n_y, 2]
        Work array (start-of-step deflections of the window).
    totals : float64[N_TOTALS]
        Out: Fx, Fy, Mz, Fz, Mx about the contact centre [N, N m], frictional power, damping
        power [W], energy released at exit [J], wear mass of the step [kg], sliding and contact
        counts, the power the belt's motion puts into the brushes and the numerical power [W].
    """
    if coupling[0] > 0.0 or coupling[1] > 0.0:
        mid_step_neighbours(old, kinematics, flags, theta_index, x_position, y_position, slip_x,
                            slip_y, yaw_rate, rolling_speed, dt, trail_edge,
                            np.empty(theta_index.shape[0]))
    layer_step(
        (kinematics, flags, pass_energy, wear_mass), (theta_index, x_position, y_position),
        (pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge, trail_edge,
         contact_length), edge_band, (mass, stiffness, damping, area, width, coupling),
        (slip_x, slip_y, yaw_rate, rolling_speed, travel_speed), dt,
        (friction_code, friction_params, friction_table, wear_code, wear_params, rho,
         land_ratio), old, totals, layer_work(theta_index.shape[0], kinematics.shape[1], 1), 0,
        (x_position, 0.0, 0.0))


@njit(cache=True, error_model="numpy")
def layer_work(n_w, n_y, n_slots):
    """Work arrays of :func:`advance_blocks` for a window of ``n_w`` by ``n_y`` brushes,
    advanced by ``n_slots`` threads at once.

    Parameters
    ----------
    n_w
        Brushes of the window around the belt.
    n_y
        Rows.
    n_slots
        Threads; each has its own slot of the sliding brushes' arrays.

    Returns
    -------
    tuple
        Per slot: the sliding brushes' indices (``i, j, w``), fields
        (:data:`~parrt.kernels.layout.SLIDE_FIELDS`), solve work and pending list (room for
        the whole window); per block: its sums of the brushes' terms (``TOTAL_*`` slots, the
        exit energy's holding the energy released); the block counter of one thread
        (:func:`layer_step`).
    """
    capacity = n_w * n_y
    return (np.empty((n_slots, capacity, 3), dtype=np.int64),
            np.empty((n_slots, SLIDE_FIELDS, capacity)),
            np.empty((n_slots, SOLVE_WORK_FIELDS, capacity)),
            np.empty((n_slots, capacity), dtype=np.int64),
            np.zeros((block_count(n_w), N_TOTALS)), np.zeros(3, dtype=np.int64))


@njit(cache=True, error_model="numpy")
def combine_blocks(block_sums, dt, totals):
    """The step's totals from its blocks' sums, added in block order.

    Parameters
    ----------
    block_sums : float64[n_blocks, N_TOTALS]
        :func:`advance_blocks`'s sums of each block.
    dt : float
        Step [s].
    totals : float64[N_TOTALS]
        Out: the step's totals, as of :func:`brush_layer_step`.
    """
    sums = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for block in range(block_sums.shape[0]):
        sums = add_terms(sums, (
            block_sums[block, 0], block_sums[block, 1], block_sums[block, 2],
            block_sums[block, 3], block_sums[block, 4], block_sums[block, 5],
            block_sums[block, 6], block_sums[block, 7], block_sums[block, 8],
            block_sums[block, 9], block_sums[block, 10], block_sums[block, 11],
            block_sums[block, 12]))
    write_totals(sums, sums[TOTAL_EXIT_ENERGY], dt, totals)


@njit(inline="always", error_model="numpy")
def layer_step(state, window, footprint, edge_band, brushes, motion, dt, laws, old, totals,
               work, part, band):
    """:func:`brush_layer_step` with its arguments grouped and its work arrays
    (:func:`layer_work`) given, so that a time loop allocates them once.

    ``part`` 0 advances every brush of the window; 1 only those outside the trailing band, 2
    only those inside it: a brush is in the band when its position at the end of the whole
    step, ``member_x``, lies within ``member_travel`` behind and ``band_width`` before its
    row's trailing edge (:func:`parrt.kernels.loop.advance_tyre` sub-steps the band). The
    neighbours' deflections are those in ``old``
    (:func:`parrt.kernels.neighbours.neighbour_prediction`, by the caller).

    Parameters
    ----------
    state : tuple
        ``(kinematics, flags, pass_energy, wear_mass)`` of :func:`brush_layer_step`; updated.
    window : tuple
        ``(theta_index, x_position, y_position)`` of :func:`brush_layer_step`.
    footprint : tuple
        ``(pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
        trail_edge, contact_length)`` of :func:`brush_layer_step`.
    edge_band : float
        Width of the sub-stepped band at each edge [m].
    brushes : tuple
        ``(mass, stiffness, damping, area, width, coupling)`` of :func:`brush_layer_step`.
    motion : tuple
        ``(slip_x, slip_y, yaw_rate, rolling_speed, travel_speed)`` of
        :func:`brush_layer_step` [m/s, m/s, rad/s, m/s, m/s].
    dt : float
        Step [s].
    laws : tuple
        ``(friction_code, friction_params, friction_table, wear_code, wear_params, rho,
        land_ratio)`` of :func:`brush_layer_step`.
    old : float64[n_w, n_y, 2]
        The neighbours' deflections [m].
    totals : float64[N_TOTALS]
        Out: the step's totals, as of :func:`brush_layer_step`.
    work : tuple
        :func:`layer_work` of the window.
    part : int
        Which brushes: 0 all, 1 outside the trailing band, 2 inside it.
    band : tuple
        ``(member_x, member_travel, band_width)``: positions of the window at the end of the
        whole step [m], and how far behind [m] and before [m] its row's trailing edge a brush
        is in the band.
    """
    claims = work[5]
    claims[CLAIM_SLOT] = 0
    # ``part + 0``: an int, not the caller's literal 0, 1 or 2, so that the brush update is
    # compiled once for the three parts (each literal compiled all of it anew: 10-14 s of a
    # cold start each), the part a branch at run time
    advance_blocks(claims, 0, 0, state, window, footprint, edge_band, brushes, motion, dt, laws,
                 old, work, part + 0, band,
                 row_constants(brushes, footprint[7], motion[4], dt, state[0].shape[1]))
    combine_blocks(work[4], dt, totals)


@njit(cache=True, error_model="numpy")
def advance_blocks(claims, claim_base, slot, state, window, footprint, edge_band, brushes, motion,
                 dt, laws, old, work, part, band, row_terms):
    """Advance the brushes of the blocks of the window this thread takes by one step, as
    :func:`brush_layer_step` documents, and write the sums of each block's terms of the totals
    to ``work``'s block sums.

    Block ``b`` holds the window's columns ``b COLUMNS_PER_BLOCK`` up to ``(b + 1)
    COLUMNS_PER_BLOCK`` (or the last), every row of each; the thread takes blocks from the
    counter ``claims[CLAIM_SLOT]`` until it passes the last, all in turn on one thread. Within
    a step every brush reads only its own state and the neighbours' predicted deflections in
    ``old`` (written before the step), and writes only its own state: blocks are independent,
    and threads may each advance theirs at once (:func:`parrt.kernels.brush_threads.layer_blocks`),
    in the slides' slot ``slot`` of ``work``. The thread's whole steps' slides are solved
    together once its blocks are done (the batch solve is per brush, whatever the batch), each
    added to its block's sums after the block's other brushes and in the order they were met:
    a block's sums do not depend on which thread took it, nor on what else it took.

    Parameters
    ----------
    claims : int64[3]
        Counters; slot ``CLAIM_SLOT`` counts the blocks taken (shared among the threads).
    claim_base : int
        The count at which this layer's blocks start: block ``claims - claim_base``.
    slot : int
        Which slot of ``work``'s sliding-brush arrays (one per thread).
    state, window, footprint : tuple
        As of :func:`layer_step`.
    edge_band : float
        Width of the sub-stepped band at each edge [m].
    brushes, motion : tuple
        As of :func:`layer_step`.
    dt : float
        Step [s].
    laws : tuple
        As of :func:`layer_step`.
    old : float64[n_w, n_y, 2]
        The neighbours' deflections [m].
    work : tuple
        :func:`layer_work` of the window; the slot's slides and the blocks' sums written.
    part : int
        Which brushes: 0 all, 1 outside the trailing band, 2 inside it.
    band : tuple
        As of :func:`layer_step`.
    row_terms : tuple
        :func:`~parrt.kernels.brush_update.row_constants` of the step.
    """
    kinematics, flags, pass_energy, wear_mass = state
    theta_index, x_position, y_position = window
    (pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge, trail_edge,
     contact_length) = footprint
    mass, stiffness, damping, area, width, coupling = brushes
    slip_x, slip_y, yaw_rate, rolling_speed, travel_speed = motion
    friction_code, friction_params, friction_table, wear_code, wear_params, rho, land_ratio = laws
    slide_index, slide, solve_work, pending = work[0], work[1], work[2], work[3]
    block_sums = work[4]
    member_x, member_travel, band_width = band
    n_y = kinematics.shape[1]
    n_w = theta_index.shape[0]
    coupled = coupling[0] > 0.0 or coupling[1] > 0.0
    k_around_row, k_across_row, k_total_row, m_h_row, viscous_row, covered_row = row_terms
    travel = abs(rolling_speed) * dt
    n_grid = pressure_grid.shape[0]
    peak_z, bell_width = log_speed_shape(friction_code, friction_params)
    band_low, band_high = band_limits(part, trail_edge, member_travel, band_width)
    n_blocks = block_sums.shape[0]
    n_slide = 0
    while True:
        # the next block not yet taken: in order on one thread, as they come on
        # several (claims counts the takes of all of them)
        block = atomic_add(claims, CLAIM_SLOT, 1) - claim_base
        if block >= n_blocks:
            break
        column_low = block * COLUMNS_PER_BLOCK
        column_high = min(column_low + COLUMNS_PER_BLOCK, n_w)
        # the block's sums in registers; its whole steps' slides are added after the
        # batch solve
        sums = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        released = 0.0
        for w in range(column_low, column_high):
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
                            energy = release_brush(kinematics, flags, pass_energy, i, j, k, mass[j],
                                                   base_x, slip_y + yaw_rate * x)
                            released += energy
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
                    limit = static_coefficient(friction_code, friction_params,
                                               factor) * normal_force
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
                        slide_index[slot, n_slide, 0] = i
                        slide_index[slot, n_slide, 1] = j
                        slide_index[slot, n_slide, 2] = w
                        slide[slot, S_FACTOR, n_slide] = factor
                        slide[slot, S_NORMAL, n_slide] = normal_force
                        slide[slot, S_ADMITTANCE, n_slide] = admittance
                        slide[slot, S_DRIVE, n_slide] = drive
                        slide[slot, S_GUESS, n_slide] = (np.sqrt(v_x * v_x + v_y * v_y)
                                                          if flag == IN else 0.0)
                        slide[slot, S_DRIVE_X, n_slide] = drive_x
                        slide[slot, S_DRIVE_Y, n_slide] = drive_y
                        slide[slot, S_X, n_slide] = x
                        slide[slot, S_H, n_slide] = h
                        slide[slot, S_BASE_Y, n_slide] = base_y
                        slide[slot, S_VX, n_slide] = v_x
                        slide[slot, S_VY, n_slide] = v_y
                        slide[slot, S_UX, n_slide] = u_x
                        slide[slot, S_UY, n_slide] = u_y
                        n_slide += 1
                        continue
                    speed = 0.0
                    mu = 0.0
                    if not sticks:
                        guess = np.sqrt(v_x * v_x + v_y * v_y) if flag == IN else 0.0
                        speed, mu = solve_sliding_speed(
                            friction_code, friction_params, friction_table, peak_z, bell_width,
                            factor, normal_force, admittance, drive, guess)
                    # the brush's new state, its wear and its terms of the totals
                    end_state, power, terms = close_brush(sticks, speed, mu, normal_force, drive_x,
                                                          drive_y, drive, (u_x, u_y, v_x, v_y),
                                                          base_x, base_y, h, x, y, mass[j],
                                                          damping[j])
                    kinematics[i, j, UX], kinematics[i, j, UY] = end_state[0], end_state[1]
                    kinematics[i, j, VX], kinematics[i, j, VY] = end_state[2], end_state[3]
                    if flags[i, j] != IN:
                        flags[i, j] = IN
                    pass_energy[i, j] += power * h
                    if power > 0.0:
                        terms = with_wear(terms, wear_mass_increment(
                            wear_code, wear_params, power, normal_force, area[j], width[j], speed,
                            covered_row[j], pass_energy[i, j], rho, h))
                    wear_mass[i, j] += terms[TOTAL_WEAR_MASS]
                    sums = add_terms(sums, terms)
        for t in range(N_TOTALS):
            block_sums[block, t] = sums[t]
        block_sums[block, TOTAL_EXIT_ENERGY] = released
    solve_sliding_batch(friction_code, friction_params, friction_table, peak_z,
                        bell_width, n_slide, slide[slot], solve_work[slot],
                        pending[slot])
    # the whole steps' slides closed, by the same arithmetic as the brushes above
    for b in range(n_slide):
        i = slide_index[slot, b, 0]
        j = slide_index[slot, b, 1]
        w = slide_index[slot, b, 2]
        speed = solve_work[slot, W_SPEED, b]
        normal_force = slide[slot, S_NORMAL, b]
        h = slide[slot, S_H, b]
        end_state, power, terms = close_brush(
            False, speed, solve_work[slot, W_MU, b], normal_force, slide[slot, S_DRIVE_X, b],
            slide[slot, S_DRIVE_Y, b], slide[slot, S_DRIVE, b],
            (slide[slot, S_UX, b], slide[slot, S_UY, b], slide[slot, S_VX, b],
             slide[slot, S_VY, b]), slip_x - yaw_rate * y_position[j],
            slide[slot, S_BASE_Y, b], h, slide[slot, S_X, b], y_position[j], mass[j],
            damping[j])
        kinematics[i, j, UX], kinematics[i, j, UY] = end_state[0], end_state[1]
        kinematics[i, j, VX], kinematics[i, j, VY] = end_state[2], end_state[3]
        if flags[i, j] != IN:
            flags[i, j] = IN
        pass_energy[i, j] += power * h
        if power > 0.0:
            terms = with_wear(terms, wear_mass_increment(
                wear_code, wear_params, power, normal_force, area[j], width[j], speed,
                covered_row[j], pass_energy[i, j], rho, h))
        wear_mass[i, j] += terms[TOTAL_WEAR_MASS]
        # into its block's sums, after the block's other brushes and its earlier slides (the
        # exit energy's slot holds the energy released)
        block = w // COLUMNS_PER_BLOCK
        for t in range(N_TOTALS):
            if t != TOTAL_EXIT_ENERGY:
                block_sums[block, t] += terms[t]
