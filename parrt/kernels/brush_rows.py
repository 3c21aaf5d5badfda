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

from parrt.kernels.brush import advance_rows
from parrt.kernels.brush_update import EDGE_SUBSTEPS, add_terms, write_totals
from parrt.kernels.layout import N_TOTALS, SLIDE_FIELDS, SOLVE_WORK_FIELDS, TOTAL_EXIT_ENERGY


@njit(inline="always", error_model="numpy")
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
    # ``part + 0``: one compilation for the three parts (see layer_step)
    advance_rows(group, n_groups, state, window, footprint, edge_band, brushes, motion, dt,
                 laws, old, pool, part + 0, band, True, np.empty(0))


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
    record, used, slid = pool[4], pool[5], pool[6]
    n_y, n_w = used.shape
    sums = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    # first the sub-steps of the brushes (stages below EDGE_SUBSTEPS), then the whole steps'
    # slides (stage EDGE_SUBSTEPS)
    for slides in range(2):
        for column in range(n_w):
            for row in range(n_y):
                low = EDGE_SUBSTEPS if slides else 0
                high = EDGE_SUBSTEPS + slid[row, column] if slides else used[row, column]
                for stage in range(low, high):
                    sums = add_terms(sums, (
                        record[column, row, stage, 0], record[column, row, stage, 1],
                        record[column, row, stage, 2], record[column, row, stage, 3],
                        record[column, row, stage, 4], record[column, row, stage, 5],
                        record[column, row, stage, 6], record[column, row, stage, 7],
                        record[column, row, stage, 8], record[column, row, stage, 9],
                        record[column, row, stage, 10], record[column, row, stage, 11],
                        record[column, row, stage, 12]))
    write_totals(sums, sums[TOTAL_EXIT_ENERGY], dt, totals)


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
        brush of the window: its terms of the totals by sub-step and, after them, of its whole
        step's slide; how many sub-steps it recorded and whether it had a whole step's slide.
    """
    capacity = n_w * ((n_y + n_groups - 1) // n_groups)
    return (np.empty((n_groups, capacity, 3), dtype=np.int64),
            np.empty((n_groups, SLIDE_FIELDS, capacity)),
            np.empty((n_groups, SOLVE_WORK_FIELDS, capacity)),
            np.empty((n_groups, capacity), dtype=np.int64),
            np.empty((n_w, n_y, EDGE_SUBSTEPS + 1, N_TOTALS)),
            np.zeros((n_y, n_w), dtype=np.int64),
            np.zeros((n_y, n_w), dtype=np.int8))
