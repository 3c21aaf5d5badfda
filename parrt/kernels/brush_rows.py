"""numba kernels of the brush layer shared among threads: each thread advances a block of rows
of the patch window and records its brushes' terms, which one thread then sums in the order
of the one-thread layer (:mod:`parrt.kernels.brush`), so that the totals are the same to the
bit.

Each brush's update is :mod:`parrt.kernels.brush_update`'s. Conventions: ISO 8855 axes at the
contact centre (x forward, y left, z up); forces are those of the road on the tyre; SI units
throughout. Twin: ``tests/reference/brush_numpy.py`` (the same step; the tests compare the
threaded loop with the one-thread loop bit by bit, ``tests/parrt/test_threads.py``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from parrt.kernels.brush_update import (
    EDGE_SUBSTEPS,
    add_terms,
    band_limits,
    brush_substep,
    brush_substeps,
    close_slide,
    neighbour_sums,
    recorded_terms,
    row_constants,
    store_terms,
    write_totals,
)
from parrt.kernels.friction import log_speed_shape
from parrt.kernels.layout import N_TOTALS, SLIDE_FIELDS, SOLVE_WORK_FIELDS
from parrt.kernels.solve import solve_sliding_batch


@njit(cache=True, error_model="numpy")
def layer_rows(group, n_groups, state, window, footprint, edge_band, brushes, motion, dt, laws,
               old, pool, part, band):
    """:func:`~parrt.kernels.brush.layer_step` for the rows of block ``group`` of ``n_groups``
    only (rows ``group n_y // n_groups`` up to ``(group + 1) n_y // n_groups``), their terms
    of the totals recorded brush by brush in ``pool`` for :func:`layer_sum`.

    Within a step every brush reads only its own state and the neighbours' predicted
    deflections in ``old`` (written before the step), and writes only its own state and its
    own records: groups of rows are independent, and ``n_groups`` threads may each advance
    one at once (:func:`parrt.kernels.loop.advance_tyre_rank`). Each group solves its own
    sliding brushes (the batch solve is per brush, whatever the batch). The arithmetic of a
    brush is that of :func:`~parrt.kernels.brush.layer_step`, the same functions of
    :mod:`parrt.kernels.brush_update`.

    Parameters
    ----------
    group, n_groups : int
        Which group of rows, of how many.
    state, window, footprint : tuple
        As of :func:`~parrt.kernels.brush.layer_step`.
    edge_band : float
        Width of the sub-stepped band at each edge [m].
    brushes, motion : tuple
        As of :func:`~parrt.kernels.brush.layer_step`.
    dt : float
        Step [s].
    laws : tuple
        As of :func:`~parrt.kernels.brush.layer_step`.
    old : float64[n_w, n_y, 2]
        The neighbours' deflections [m].
    pool : tuple
        :func:`layer_pool` of the window and groups; the group's part is written.
    part : int
        Which brushes: 0 all, 1 outside the trailing band, 2 inside it.
    band : tuple
        As of :func:`~parrt.kernels.brush.layer_step`.
    """
    kinematics, flags, pass_energy, wear_mass = state
    theta_index, x_position, y_position = window
    (pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge, trail_edge,
     contact_length) = footprint
    coupling = brushes[5]
    slip_x, slip_y, yaw_rate, rolling_speed, travel_speed = motion
    friction_code, friction_params, friction_table = laws[0], laws[1], laws[2]
    slide_index, slide, solve_work, pending, record, used, deferred, slid = pool
    member_x, member_travel, band_width = band
    n_y = kinematics.shape[1]
    n_w = theta_index.shape[0]
    coupled = coupling[0] > 0.0 or coupling[1] > 0.0
    rows = row_constants(brushes, contact_length, travel_speed, dt, n_y)
    speed_shape = log_speed_shape(friction_code, friction_params)
    band_low, band_high = band_limits(part, trail_edge, member_travel, band_width)
    edges = (lead_edge, trail_edge, edge_band)
    travel = abs(rolling_speed) * dt
    slides = (slide_index[group], slide[group])
    # the group takes a block of consecutive rows, its own brushes and records: a brush's
    # state shares its cache line with the rows beside it, which another thread writing
    # would take from this one's cache at every brush
    row_low = (group * n_y) // n_groups
    row_high = ((group + 1) * n_y) // n_groups
    n_slide = 0
    for w in range(n_w):
        for j in range(row_low, row_high):
            used[j, w] = 0
            slid[j, w] = 0
        if part == 2 and not band_low < member_x[w] < band_high:
            continue
        i = theta_index[w]
        x_end = x_position[w]
        for j in range(row_low, row_high):
            n_sub = brush_substeps(part, flags[i, j], j, x_end, member_x[w], edges,
                                   (member_travel, band_width), travel)
            if n_sub == 0:
                continue
            used[j, w] = n_sub
            h_sub = dt / n_sub
            neighbours = (0.0, 0.0, 0.0, 0.0)
            if coupled:
                neighbours = neighbour_sums(old, w, j, n_w, n_y)
            for sub in range(n_sub):
                # the brush moves through the patch at the rolling speed within the step
                x_step = x_end + rolling_speed * h_sub * (n_sub - 1 - sub)
                deferred_slide, terms = brush_substep(state, footprint, brushes, motion, laws,
                                                      rows, neighbours, slides, i, j, w,
                                                      y_position[j], x_step, h_sub, n_sub, dt,
                                                      n_slide, speed_shape)
                if deferred_slide:
                    n_slide += 1
                store_terms(record, w, j, sub, terms)
    solve_sliding_batch(friction_code, friction_params, friction_table, speed_shape[0],
                        speed_shape[1], n_slide, slides[1], solve_work[group], pending[group])
    for b in range(n_slide):
        i, j, w, terms = close_slide(state, brushes, laws, rows[5], slides, solve_work[group],
                                     y_position, slip_x, yaw_rate, b)
        slid[j, w] = 1
        store_terms(deferred, w, j, 0, terms)


@njit(cache=True, error_model="numpy")
def layer_sum(pool, dt, totals):
    """The totals of a step whose rows :func:`layer_rows` advanced, summed in the order of
    the one-thread kernel (:func:`~parrt.kernels.brush.layer_step`): the brushes' own terms
    column by column and row by row, then the whole steps' slides in the order it collects
    them. Floating-point addition is not associative; this order makes the totals those of
    one thread to the bit (adding the +0.0 of a term a brush did not have changes no sum:
    none is ever -0.0).

    Parameters
    ----------
    pool : tuple
        :func:`layer_pool` the groups recorded into.
    dt : float
        Step [s].
    totals : float64[N_TOTALS]
        Out: the step's totals, as of :func:`~parrt.kernels.brush.brush_layer_step`.
    """
    record, used, deferred, slid = pool[4], pool[5], pool[6], pool[7]
    n_y, n_w = used.shape
    sums = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for column in range(n_w):
        for row in range(n_y):
            for stage in range(used[row, column]):
                sums = add_terms(sums, recorded_terms(record, column, row, stage))
    for column in range(n_w):
        for row in range(n_y):
            if slid[row, column]:
                sums = add_terms(sums, recorded_terms(deferred, column, row, 0))
    write_totals(sums, dt, totals)


@njit(cache=True, error_model="numpy")
def layer_pool(n_w, n_y, n_groups):
    """Work arrays of :func:`layer_rows` and :func:`layer_sum` for a window of ``n_w`` by
    ``n_y`` brushes shared among ``n_groups`` groups of rows.

    Parameters
    ----------
    n_w
        Brushes of the window around the belt.
    n_y
        Rows.
    n_groups
        Groups of rows, one per thread.

    Returns
    -------
    tuple
        Per group: the sliding brushes' indices (``i, j, w``), fields
        (:data:`~parrt.kernels.layout.SLIDE_FIELDS`), solve work and pending list; per
        brush of the window: its terms of the totals by sub-step, how many sub-steps it
        recorded, the terms of its whole step's slide and whether it had one.
    """
    capacity = n_w * ((n_y + n_groups - 1) // n_groups)
    return (np.empty((n_groups, capacity, 3), dtype=np.int64),
            np.empty((n_groups, SLIDE_FIELDS, capacity)),
            np.empty((n_groups, SOLVE_WORK_FIELDS, capacity)),
            np.empty((n_groups, capacity), dtype=np.int64),
            np.empty((n_w, n_y, EDGE_SUBSTEPS, N_TOTALS)),
            np.zeros((n_y, n_w), dtype=np.int64),
            np.empty((n_w, n_y, 1, N_TOTALS)),
            np.zeros((n_y, n_w), dtype=np.int8))
