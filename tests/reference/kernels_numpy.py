"""Pure-numpy twins of every numba kernel of :mod:`parrt.kernels`, in one namespace.

The twins are written from the kernels' documented physics and algorithms, with numpy array
operations (loops only over time steps, sub-steps and Newton iterations), and are compared with
the kernels in ``tests/parrt/test_kernel_twins_*.py``. One twin module per kernel module:

* friction laws and their table (:mod:`parrt.kernels.friction`):
  :mod:`tests.reference.friction_numpy`;
* the sliding-speed solve (:mod:`parrt.kernels.solve`): :mod:`tests.reference.solve_numpy`;
* wear laws (:mod:`parrt.kernels.wear`): :mod:`tests.reference.wear_numpy`;
* the neighbours' predictor (:mod:`parrt.kernels.neighbours`):
  :mod:`tests.reference.neighbours_numpy`;
* a brush at the patch (:mod:`parrt.kernels.patch`): :mod:`tests.reference.patch_numpy`;
* the brush layer (:mod:`parrt.kernels.brush`, its per-brush arithmetic
  :mod:`parrt.kernels.brush_update` and its threaded share :mod:`parrt.kernels.brush_threads`):
  :mod:`tests.reference.brush_numpy` (the threaded layer is also compared with the one-thread
  layer bit by bit, ``tests/parrt/test_threads.py``);
* the Newmark step (:mod:`parrt.kernels.structure`): :mod:`tests.reference.structure_numpy`;
* the time loop (:mod:`parrt.kernels.loop`): :mod:`tests.reference.loop_numpy`;
* the foundation footprint (:mod:`parrt.kernels.foundation`):
  :mod:`tests.reference.foundation_numpy`.

The array slots and law codes are not twinned: kernels and twins import them from
:mod:`parrt.kernels.layout` and :mod:`parrt.law_codes`, where they are declared once.
"""

from __future__ import annotations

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
)
from tests.reference.brush_numpy import EDGE_SUBSTEPS, brush_layer_step
from tests.reference.friction_numpy import (
    PRESSURE_FLOOR,
    TABLE_LOG_SPEED_MAX,
    TABLE_LOG_SPEED_MIN,
    TABLE_LOG_SPEED_STEP,
    friction_coefficient,
    friction_table,
    log_speed_coefficient,
    pressure_factor,
    pressure_factor_grid,
    speed_coefficient,
    static_coefficient,
    static_friction,
    tabulated_coefficient,
)
from tests.reference.loop_numpy import advance_tyre
from tests.reference.neighbours_numpy import in_band, neighbour_prediction
from tests.reference.patch_numpy import nominal_pressure, release_brush, release_energy
from tests.reference.solve_numpy import (
    BRACKET_LOG_WIDTH,
    SOLVE_MAX_ITERATIONS,
    SOLVE_STEP_TOLERANCE,
    sliding_speed,
)
from tests.reference.structure_numpy import newmark_step
from tests.reference.wear_numpy import wear_mass_increment

__all__ = [
    "BRACKET_LOG_WIDTH", "SOLVE_MAX_ITERATIONS", "SOLVE_STEP_TOLERANCE",
    "EDGE_SUBSTEPS", "IN", "N_KINEMATICS", "N_STRUCTURE", "N_TOTALS", "OUT", "PLATE_X",
    "PLATE_Y", "PLATE_YAW", "PRESSURE_FLOOR", "RING_CAMBER", "RING_TORSION", "RING_X", "RING_Y",
    "RING_YAW", "RING_Z", "TABLE_LOG_SPEED_MAX", "TABLE_LOG_SPEED_MIN", "TABLE_LOG_SPEED_STEP",
    "TOTAL_CONTACT", "TOTAL_DAMPING_POWER", "TOTAL_EXIT_ENERGY", "TOTAL_FRICTION_POWER",
    "TOTAL_FX", "TOTAL_FY", "TOTAL_FZ", "TOTAL_INPUT_POWER", "TOTAL_MX", "TOTAL_MZ",
    "TOTAL_NUMERICAL_POWER", "TOTAL_SLIDING", "TOTAL_WEAR_MASS", "UX", "UY", "VX", "VY",
    "advance_tyre", "brush_layer_step", "friction_coefficient", "friction_table", "in_band",
    "log_speed_coefficient", "neighbour_prediction", "newmark_step", "nominal_pressure",
    "pressure_factor", "pressure_factor_grid", "release_brush", "release_energy",
    "sliding_speed", "speed_coefficient", "static_coefficient", "static_friction",
    "tabulated_coefficient", "wear_mass_increment",
]
