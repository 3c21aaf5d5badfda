"""Slots of the packed vehicle that the effects write, and the columns of the road table.

Plain Python (no numba): :mod:`vehicle.effects` and :mod:`vehicle.kernels` both read them, and
listing the effects must not compile the kernels. The slots follow the nominal car's
(``VP_*`` up to ``VP_F0 + 4 = 54`` in :mod:`vehicle.kernels`); each is neutral at the value
:func:`vehicle.parameters.pack` gives it.
"""

VP_LIFT_F, VP_LIFT_R = 54, 55  # downforce areas -C_L A of the front and rear axle [m2]
VP_RR_SPEED = 56  # relative rise of the rolling resistance per unit speed [s/m]
VP_TOE0 = 57  # 4 toe-in offsets of single wheels (misalignment) [rad]
VP_STEER_COMP = 61  # road-wheel steer lost per newton of front lateral force [rad/N]
VP_RELAX = 62  # factor on the table's relaxation lengths [-] (1: the table's)
VP_GROWTH = 63  # rolling-radius growth per squared contact speed [s2/m2]
# the road under the car, written each step by run_steps from its road table
VP_GRADE, VP_BANK, VP_MU = 64, 65, 66  # grade [rad, uphill +], bank [rad, falls to the left +],
# friction factor of the road against the table's [-]
N_VP = 67

# ---- road table: one row per path section (grade, bank, friction factor) -----------------
R_GRADE, R_BANK, R_MU = range(3)
N_ROAD = 3
