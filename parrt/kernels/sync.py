"""numba kernels that let threads of one time loop meet: atomic counters and a barrier.

The threads of :func:`parrt.kernels.loop.advance_tyre_rank` share one step's work and meet
twice a step, some ten microseconds apart: too often for a parallel region per step (numba's
``prange`` wakes its pool each time, which costs more than the step) and too short for a
lock. They spin on an atomic counter instead, and give the processor up
(``sched_yield``) once a wait grows long, so that on a machine with more threads than free
cores the thread they wait for can run. Sequentially consistent atomics order every plain
store before the barrier ahead of every load after it, in the compiler and in the processor.

No numpy twin: these carry no physics; the time loop they serve is compared with the numpy
twin of :func:`parrt.kernels.loop.advance_tyre` (tests/parrt/test_threads.py).
"""

from __future__ import annotations

import ctypes

import llvmlite.binding as llvm
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

# spins before a waiting thread yields the processor: about a microsecond of polling
SPINS_BEFORE_YIELD = 200


def _register_sched_yield() -> bool:
    # the kernels call the C library's sched_yield by name; the JIT (and a kernel loaded from
    # numba's cache) resolves the name through this symbol. Without one (no POSIX C library)
    # a waiting thread only spins.
    try:
        address = ctypes.cast(ctypes.CDLL(None).sched_yield, ctypes.c_void_p).value
    except (AttributeError, OSError, TypeError):
        return False
    llvm.add_symbol("sched_yield", address)
    return True


HAVE_SCHED_YIELD = _register_sched_yield()


def _item_pointer(context, builder, array_type, array, index, index_type):
    ary = context.make_array(array_type)(context, builder, array)
    index = context.cast(builder, index, index_type, types.intp)
    return cgutils.get_item_pointer(context, builder, array_type, ary, [index])


@intrinsic
def atomic_add(typingctx, array, index, value):
    """Add ``value`` to ``array[index]`` atomically (int64); return the former value."""
    if not (isinstance(array, types.Array) and array.dtype == types.int64):
        return None
    sig = types.int64(array, index, types.int64)

    def codegen(context, builder, signature, args):
        ptr = _item_pointer(context, builder, signature.args[0], args[0], args[1],
                            signature.args[1])
        return builder.atomic_rmw("add", ptr, args[2], "seq_cst")

    return sig, codegen


@intrinsic
def atomic_load(typingctx, array, index):
    """``array[index]`` (int64) read atomically."""
    if not (isinstance(array, types.Array) and array.dtype == types.int64):
        return None
    sig = types.int64(array, index)

    def codegen(context, builder, signature, args):
        ptr = _item_pointer(context, builder, signature.args[0], args[0], args[1],
                            signature.args[1])
        return builder.load_atomic(ptr, "seq_cst", 8)

    return sig, codegen


@intrinsic
def yield_processor(typingctx):
    """Give the processor up to another thread (``sched_yield``)."""
    sig = types.int32()

    def codegen(context, builder, signature, args):
        if not HAVE_SCHED_YIELD:
            return ir.Constant(ir.IntType(32), 0)
        function = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(ir.IntType(32), []), "sched_yield")
        return builder.call(function, [])

    return sig, codegen


@njit(cache=True, nogil=True)
def barrier(sync, n_threads):
    """Wait until all ``n_threads`` threads sharing ``sync`` have called this.

    Parameters
    ----------
    sync : int64[2]
        Arrivals of the current round and the round's number, zeros at the start; shared.
    n_threads : int
        Threads that meet.
    """
    round_number = atomic_load(sync, 1)
    if atomic_add(sync, 0, 1) == n_threads - 1:
        # the last to arrive opens the next round: the count first, then the round number
        atomic_add(sync, 0, -n_threads)
        atomic_add(sync, 1, 1)
        return
    spins = 0
    while atomic_load(sync, 1) == round_number:
        spins += 1
        if spins > SPINS_BEFORE_YIELD:
            yield_processor()
