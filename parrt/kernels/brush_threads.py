"""numba kernels of the brush layer shared among threads: the threads of a step take its
blocks (columns of the patch window) one by one from a shared counter, each block's sums
written where the one-thread layer writes them (:mod:`parrt.kernels.brush`), so that the
totals, added in block order, are the same to the bit.

Taking blocks as they come, rather than a fixed share each, keeps a thread whose core is
slower (another process on it, or a neighbour on the same physical core) from holding the
others at the step's end. Conventions: ISO 8855 axes at the contact centre (x forward, y left,
z up); forces are those of the road on the tyre; SI units throughout. Twin:
``tests/reference/brush_numpy.py`` (the same step; the tests compare the threaded loop with
the one-thread loop bit by bit, ``tests/parrt/test_threads.py``).
"""

from __future__ import annotations

from numba import njit

from parrt.kernels.brush import advance_blocks
from parrt.kernels.brush_update import row_constants


@njit(inline="always", error_model="numpy")
def layer_blocks(rank, n_threads, sync, phase, state, window, footprint, edge_band, brushes,
                 motion, dt, laws, old, work, part, band):
    """This thread's part of one brush layer (:func:`~parrt.kernels.brush.layer_step`'s
    blocks, without their sum): blocks taken from the shared counter
    (:func:`~parrt.kernels.brush.advance_blocks`) until none is left.

    Every thread of the step calls this once per layer, in the same order, between two
    barriers: the counter then rises by the blocks and one overshoot per thread each layer,
    so layer ``phase`` (counted from 0 by each thread) owns the counts from ``phase
    (n_blocks + n_threads)`` on, and no thread need reset it.

    Parameters
    ----------
    rank, n_threads : int
        Which thread, of how many.
    sync : int64[3]
        The threads' shared counters (:func:`parrt.kernels.loop.threads_work`): the barrier's
        and, in slot ``CLAIM_SLOT``, the blocks taken.
    phase : int
        How many layers this thread has taken part in before, in this call of the loop.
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
    work : tuple
        :func:`~parrt.kernels.brush.layer_work` with a slot per thread; the blocks' sums
        written.
    part : int
        Which brushes: 0 all, 1 outside the trailing band, 2 inside it.
    band : tuple
        As of :func:`~parrt.kernels.brush.layer_step`.
    """
    n_blocks = work[4].shape[0]
    # ``part + 0``: one compilation for the three parts (see layer_step)
    advance_blocks(sync, phase * (n_blocks + n_threads), rank, state, window, footprint,
                 edge_band, brushes, motion, dt, laws, old, work, part + 0, band,
                 row_constants(brushes, footprint[7], motion[4], dt, state[0].shape[1]))
