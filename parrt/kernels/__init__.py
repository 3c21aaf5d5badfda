"""numba kernels of the tyre, one module per piece of physics.

Arrays and scalars in, arrays out; no Python objects. Each kernel module has a pure-numpy twin
of the same name in ``tests/reference/`` (``friction`` and ``friction_numpy``, ...) that the
tests compare against. Honest IEEE arithmetic (no fastmath): the sliding speed near stick is a
difference of nearly equal numbers.

* :mod:`~parrt.kernels.layout`: slots of the brush state, the per-step totals, the structural
  state and the work arrays (plain Python);
* :mod:`~parrt.kernels.friction`: friction law formulas, pressure factor, speed table;
* :mod:`~parrt.kernels.solve`: the sliding-speed solve;
* :mod:`~parrt.kernels.wear`: wear law formulas;
* :mod:`~parrt.kernels.neighbours`: the neighbour coupling's predictor;
* :mod:`~parrt.kernels.patch`: one brush at the patch (footprint values where it is, its
  release, its end velocity);
* :mod:`~parrt.kernels.brush_update`: one brush's update over a step or sub-step;
* :mod:`~parrt.kernels.brush`: one step of the brush layer on one thread;
* :mod:`~parrt.kernels.brush_threads`: the same step shared among threads (blocks of the
  window taken as they come);
* :mod:`~parrt.kernels.structure`: the ring and plate's Newmark step;
* :mod:`~parrt.kernels.loop`: the time loop on imposed hub motion, on one thread or shared
  among several;
* :mod:`~parrt.kernels.column`: one column of brushes marched through a steady patch (the
  test rig's steady states);
* :mod:`~parrt.kernels.sync`: atomic counters and the barrier the threads of a loop meet at.

The law codes they dispatch on are declared in :mod:`parrt.law_codes` (plain Python, so that
the law registries load without numba). Every name is re-exported here, the codes too, so
``from parrt import kernels; kernels.advance_tyre(...)`` works as it did when the kernels were
one module.

Conventions: ISO 8855 axes at the contact centre (x forward, y left, z up); forces are those of
the road on the tyre; SI units throughout.
"""

from __future__ import annotations

from parrt.kernels.brush import (
    COLUMNS_PER_BLOCK,
    EDGE_SUBSTEPS,
    block_count,
    brush_layer_step,
    combine_blocks,
    layer_step,
    layer_work,
)
from parrt.kernels.brush_threads import layer_blocks
from parrt.kernels.column import march_column
from parrt.kernels.friction import (
    COULOMB,
    HUEMER,
    LN10,
    NO_FRICTION,
    PRESSURE_FLOOR,
    SAVKOOR,
    TABLE_LOG_SPEED_MAX,
    TABLE_LOG_SPEED_MIN,
    TABLE_LOG_SPEED_STEP,
    friction_coefficient,
    friction_table,
    log_speed_shape,
    pressure_factor,
    pressure_factor_grid,
    speed_coefficient,
    speed_independent,
    static_coefficient,
    static_friction,
    tabulated_coefficient,
)
from parrt.kernels.layout import (
    IN,
    N_KINEMATICS,
    N_STRUCTURE,
    N_TOTALS,
    OUT,
    PLATE_X,
    PLATE_Y,
    PLATE_YAW,
    RING_CAMBER,
    RING_TORSION,
    RING_X,
    RING_Y,
    RING_YAW,
    RING_Z,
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
    TOTAL_CONTACT,
    TOTAL_DAMPING_POWER,
    TOTAL_EXIT_ENERGY,
    TOTAL_FRICTION_POWER,
    TOTAL_FX,
    TOTAL_FY,
    TOTAL_FZ,
    TOTAL_INPUT_POWER,
    TOTAL_MX,
    TOTAL_MZ,
    TOTAL_NUMERICAL_POWER,
    TOTAL_SLIDING,
    TOTAL_WEAR_MASS,
    UX,
    UY,
    VX,
    VY,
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
from parrt.kernels.loop import advance_tyre, advance_tyre_rank, band_step, threads_work
from parrt.kernels.neighbours import mid_step_neighbours, neighbour_prediction
from parrt.kernels.patch import end_velocity, nominal_pressure, release_brush, row_values
from parrt.kernels.solve import (
    BRACKET_LOG_WIDTH,
    SOLVE_MAX_ITERATIONS,
    SOLVE_STEP_TOLERANCE,
    creep_limited,
    sliding_speed,
    solve_sliding_batch,
    solve_sliding_speed,
)
from parrt.kernels.structure import newmark_step
from parrt.kernels.sync import atomic_add, atomic_load, barrier, yield_processor
from parrt.kernels.wear import (
    ARCHARD,
    ENERGY_RATE,
    ENERGY_RATE_EVOLUTION,
    NO_WEAR,
    POWER_LAW,
    POWER_LAW_SLIDING_DISTANCE,
    wear_mass_increment,
)
from parrt.law_codes import FRICTION_CODES, WEAR_CODES


def flush_stale_caches(sources=None, caches=None) -> bool:
    """Flush the numba cache of every kernel of the package when any of its modules changed.

    numba keys a cached kernel on its own source file only: a kernel of ``brush.py`` that
    inlined ``wear.py``'s would outlive an edit of ``wear.py`` and run the old law, and a kernel
    compiled with the law codes of :mod:`parrt.law_codes` would outlive an edit of those. A
    digest of all the package's sources and of the codes, kept beside the cache, tells whether
    any changed; if so every kernel's cache index is emptied, and each recompiles on its first
    call. Called on import.
    (A cache directory that cannot be written leaves numba's own behaviour.)

    Parameters
    ----------
    sources : list of pathlib.Path, optional
        The source files; default the package's modules and :mod:`parrt.law_codes`.
    caches : list, optional
        The caches (``cache_path`` and ``flush()``); default those of the package's kernels.

    Returns
    -------
    bool
        Whether the caches were flushed.
    """
    import hashlib
    import sys
    from pathlib import Path

    if sources is None:
        here = Path(__file__).parent
        sources = [*sorted(here.glob("*.py")), here.parent / "law_codes.py"]
    if caches is None:
        caches = [value._cache for name, module in sys.modules.items()
                  if name.startswith(__name__ + ".") for value in vars(module).values()
                  if getattr(value, "_cache", None) is not None
                  and hasattr(value._cache, "flush")]
    if not caches:
        return False
    digest = hashlib.sha256(b"".join(Path(p).name.encode() + Path(p).read_bytes()
                                     for p in sources)).hexdigest()
    try:
        stamp = Path(caches[0].cache_path) / "parrt_kernels_sources.sha256"
        if stamp.is_file() and stamp.read_text() == digest:
            return False
        for cache in caches:
            cache.flush()
        stamp.parent.mkdir(parents=True, exist_ok=True)
        stamp.write_text(digest)
    except OSError:
        return False
    return True


flush_stale_caches()

__all__ = [
    "ARCHARD", "BRACKET_LOG_WIDTH", "COULOMB", "EDGE_SUBSTEPS", "ENERGY_RATE",
    "ENERGY_RATE_EVOLUTION", "FRICTION_CODES", "HUEMER", "IN", "LN10", "NO_FRICTION", "NO_WEAR",
    "N_KINEMATICS", "N_STRUCTURE", "N_TOTALS", "OUT", "PLATE_X", "PLATE_Y", "PLATE_YAW",
    "POWER_LAW", "POWER_LAW_SLIDING_DISTANCE", "PRESSURE_FLOOR", "RING_CAMBER", "RING_TORSION",
    "RING_X", "RING_Y", "RING_YAW", "RING_Z", "COLUMNS_PER_BLOCK", "SAVKOOR", "SLIDE_FIELDS",
    "SOLVE_MAX_ITERATIONS",
    "SOLVE_STEP_TOLERANCE", "SOLVE_WORK_FIELDS", "S_ADMITTANCE", "S_BASE_Y", "S_DRIVE",
    "S_DRIVE_X", "S_DRIVE_Y", "S_FACTOR", "S_GUESS", "S_H", "S_NORMAL", "S_UX", "S_UY", "S_VX",
    "S_VY", "S_X", "TABLE_LOG_SPEED_MAX", "TABLE_LOG_SPEED_MIN", "TABLE_LOG_SPEED_STEP",
    "TOTAL_CONTACT", "TOTAL_DAMPING_POWER", "TOTAL_EXIT_ENERGY", "TOTAL_FRICTION_POWER",
    "TOTAL_FX", "TOTAL_FY", "TOTAL_FZ", "TOTAL_INPUT_POWER", "TOTAL_MX", "TOTAL_MZ",
    "TOTAL_NUMERICAL_POWER", "TOTAL_SLIDING", "TOTAL_WEAR_MASS", "UX", "UY", "VX", "VY",
    "WEAR_CODES", "W_BELL", "W_BRACKETED", "W_HI", "W_ITERATE", "W_LO", "W_MU", "W_SPEED",
    "W_TOP", "W_Z", "advance_tyre", "advance_tyre_rank", "atomic_add", "atomic_load",
    "band_step", "barrier", "brush_layer_step", "creep_limited",
    "end_velocity", "flush_stale_caches", "friction_coefficient", "friction_table",
    "block_count", "combine_blocks", "layer_blocks", "layer_step", "layer_work", "march_column",
    "log_speed_shape", "mid_step_neighbours", "neighbour_prediction", "newmark_step",
    "nominal_pressure", "pressure_factor", "pressure_factor_grid", "release_brush",
    "row_values", "sliding_speed", "solve_sliding_batch", "solve_sliding_speed",
    "speed_coefficient", "speed_independent", "static_coefficient", "static_friction",
    "tabulated_coefficient", "threads_work", "wear_mass_increment", "yield_processor",
]
