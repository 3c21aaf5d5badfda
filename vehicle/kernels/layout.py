"""Slots of the vehicle kernels' arrays: the packed vehicle and driver parameters, the state,
the accelerations, the per-wheel work quantities, the hub inputs of an external tyre model, the
recorded channels, the run status and the loop memory.

Plain Python (no numba), declared once here and imported by the kernels, by the modules that
read their arrays and by the numpy twins; :mod:`vehicle.kernels` re-exports every name.
"""

from __future__ import annotations

# ---- packed vehicle parameters (vehicle.parameters.pack) -----------------------------------
(VP_M, VP_MS, VP_IXX, VP_IYY, VP_IZZ, VP_A, VP_B, VP_HS, VP_TF, VP_TR, VP_HRCF, VP_HRCR,
 VP_KF, VP_KR, VP_KBF, VP_KBR, VP_CF, VP_CR, VP_KT, VP_CT, VP_MUF, VP_MUR, VP_RL, VP_RE,
 VP_IWF, VP_IWR, VP_CAMF, VP_CAMR, VP_CGF, VP_CGR, VP_TOEF, VP_TOER, VP_TGF, VP_TGR,
 VP_TMAX, VP_PMAX, VP_DRIVEF, VP_TBMAX, VP_BFRONT, VP_CDA, VP_RHO, VP_FR, VP_G, VP_TAULOW,
 VP_VLOW, VP_HRA) = range(46)
VP_FZ0 = 46  # 4 static tyre loads
VP_F0 = 50  # 4 static suspension forces
# effects beyond the nominal car and the road table: vehicle.slots (no numba, so that the
# effects' registry can be listed without compiling anything)
from vehicle.slots import (  # noqa: E402, F401 (re-exported)
    N_ROAD,
    N_VP,
    R_BANK,
    R_GRADE,
    R_MU,
    VP_BANK,
    VP_GRADE,
    VP_GROWTH,
    VP_LIFT_F,
    VP_LIFT_R,
    VP_MU,
    VP_RELAX,
    VP_RR_SPEED,
    VP_STEER_COMP,
    VP_TOE0,
)

# ---- packed driver parameters (vehicle.driver.pack) ----------------------------------------
(DP_PREVIEW_TIME, DP_PREVIEW_MIN, DP_HANDLING, DP_STEER_LAG, DP_SPEED_GAIN,
 DP_SPEED_INT_GAIN, DP_LONG_LAG, DP_SPEED_PREVIEW, DP_PATH_LIMIT, DP_MAX_STEER,
 DP_HOLD_BRAKE, DP_PATH_INT_GAIN, DP_YAW_DAMPING, DP_FF_TIME) = range(14)
N_DP = 14

# ---- state vector ---------------------------------------------------------------------------
(S_X, S_Y, S_PSI, S_U, S_V, S_R, S_Z, S_W, S_PHI, S_P, S_TH, S_Q) = range(12)
S_ZW, S_ZWD, S_OM, S_XIX, S_XIY = 12, 16, 20, 24, 28  # 4 wheels each
S_DELTA, S_FCMD, S_IV, S_IY = 32, 33, 34, 35
N_STATE = 36

# ---- accelerations --------------------------------------------------------------------------
A_AX, A_AY, A_UD, A_VD, A_RD, A_ZDD, A_PDD, A_QDD = range(8)
A_ZWDD = 8
N_ACC = 12

# ---- per-wheel work quantities --------------------------------------------------------------
(W_FX, W_FY, W_FZ, W_MZ, W_ALPHA, W_KAPPA, W_GAMMA, W_DELTA, W_VXW, W_VYW, W_SIGX, W_SIGY,
 W_TDRIVE, W_TBRAKE, W_FXB, W_FYB, W_XIDX, W_XIDY, W_DFXDOM) = range(19)
N_WQ = 19  # W_DFXDOM: the tyre's dFx/d(spin) [N s/rad] for the spin update, 0 for the table

# ---- hub kinematics handed to an external tyre model (wheel_inputs) ------------------------
H_VX, H_VY, H_OMEGA, H_GAMMA, H_FZ = range(5)
N_HUB = 5

# ---- recorded channels ----------------------------------------------------------------------
(C_T, C_X, C_Y, C_YAW, C_SPEED, C_VX, C_VY, C_AX, C_AY, C_R, C_STEER, C_ROLL, C_PITCH,
 C_HEAVE, C_S, C_EY, C_VT, C_AT, C_FCMD, C_SECTION, C_EPSI) = range(21)
N_CHASSIS = 21
WHEEL_CHANNELS = (W_FX, W_FY, W_FZ, W_MZ, W_ALPHA, W_KAPPA, W_GAMMA, W_DELTA, W_VXW,
                  W_TDRIVE, W_TBRAKE)
N_WHEEL_CH = 11
N_CHANNELS = N_CHASSIS + 4 * N_WHEEL_CH
C_OMEGA = N_CHANNELS  # wheel speeds recorded after the per-wheel blocks (4 columns)
N_RECORD = N_CHANNELS + 4

# ---- run status -----------------------------------------------------------------------------
OK, NOT_FINITE, LEFT_PATH, TIMEOUT = 0, 1, 2, 3
CONTINUE = -1  # vehicle_step: the run goes on

# ---- what the time loop carries from one step to the next (vehicle_step) -------------------
(L_SEGMENT, L_ROWS, L_HOLD, L_T_STOP, L_S, L_OFFSET) = range(6)
N_LOOP = 6
