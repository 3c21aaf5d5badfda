"""Layout of the arrays the tyre kernels share: slots of the brush state, of the per-step
totals, of the structural state and of the sliding brushes' work arrays.

Declared once here (plain Python, no numba) and imported by the kernels, by the modules that
read their arrays (:mod:`parrt.rig`, :mod:`parrt.model`, ...) and by the numpy twins in
``tests/reference``.
"""

from __future__ import annotations

# indices of the per-step totals returned by brush_layer_step
TOTAL_FX, TOTAL_FY, TOTAL_MZ, TOTAL_FZ, TOTAL_MX = 0, 1, 2, 3, 4
TOTAL_FRICTION_POWER, TOTAL_DAMPING_POWER, TOTAL_EXIT_ENERGY = 5, 6, 7
TOTAL_WEAR_MASS, TOTAL_SLIDING, TOTAL_CONTACT, TOTAL_INPUT_POWER = 8, 9, 10, 11
TOTAL_NUMERICAL_POWER = 12
N_TOTALS = 13


# layout of the per-brush kinematic state (last axis of ``kinematics``)
UX, UY, VX, VY = 0, 1, 2, 3
N_KINEMATICS = 4
# contact flags
OUT, IN = 0, 1


# fields of the sliding brushes collected by brush_layer_step (rows of its work array); the
# first five are the inputs of solve_sliding_batch
S_FACTOR, S_NORMAL, S_ADMITTANCE, S_DRIVE, S_GUESS = 0, 1, 2, 3, 4
S_DRIVE_X, S_DRIVE_Y, S_X, S_H, S_BASE_Y, S_VX, S_VY, S_UX, S_UY = 5, 6, 7, 8, 9, 10, 11, 12, 13
SLIDE_FIELDS = 14
# rows of the work array of solve_sliding_batch: the results, then the iteration's state
W_SPEED, W_MU, W_Z, W_LO, W_HI, W_TOP, W_BRACKETED, W_ITERATE, W_BELL = 0, 1, 2, 3, 4, 5, 6, 7, 8
SOLVE_WORK_FIELDS = 9


# structural degrees of freedom, relative to the hub (ring) and in the hub frame (plate)
RING_X, RING_Y, RING_Z, RING_CAMBER, RING_TORSION, RING_YAW = 0, 1, 2, 3, 4, 5
PLATE_X, PLATE_Y, PLATE_YAW = 6, 7, 8
N_STRUCTURE = 9
