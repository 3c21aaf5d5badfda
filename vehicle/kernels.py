"""numba kernels of the vehicle: table tyre, 14-DOF chassis step, driver and the time loop.

Two ways to get the tyre forces share everything else: the table tyre (:func:`vehicle_forces`,
the whole run in :func:`simulate`), and forces given from outside each step
(:func:`external_forces`, one step at a time with :func:`vehicle_step`, for tyre models that run
beside the vehicle loop).

Arrays and scalars in, arrays out; no Python objects. Pure-numpy twins live in
``tests/reference/vehicle_*.py`` and the tests compare them. No fastmath.

Conventions: ISO 8855 (x forward, y left, z up); wheels in the order LF, RF, LR, RR; SI units.
Chassis states are in the yaw frame (small roll and pitch); heave, roll, pitch and wheel travel
are deviations from static equilibrium, so the static state is exact by construction.

Time integration: semi-implicit (symplectic) Euler with a fixed step. Velocities are advanced
with the forces of the current state, then positions with the new velocities; tyre deflections
are advanced last with the new velocities and an implicit decay term; brake and rolling
resistance torque act as Coulomb friction on the wheel spin, applied by projection (a wheel at
rest under a brake stays exactly at rest). See ``docs/vehicle.md``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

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
from vehicle.slots import (  # noqa: E402, F401 (N_VP, N_ROAD re-exported)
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


@njit(cache=True)
def locate(grid, x):
    """Cell index ``i`` and weight ``w`` in [0, 1] of ``x`` on an increasing grid, clamped."""
    n = grid.shape[0]
    if x <= grid[0]:
        return 0, 0.0
    if x >= grid[n - 1]:
        return n - 2, 1.0
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if grid[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo, (x - grid[lo]) / (grid[lo + 1] - grid[lo])


@njit(cache=True)
def _hermite_basis(t, h):
    """Cubic Hermite weights on a cell of width ``h`` at ``t`` in [0, 1]: of the two end values
    and of the two end slopes (per unit of the abscissa)."""
    t2 = t * t
    t3 = t2 * t
    return (2.0 * t3 - 3.0 * t2 + 1.0, 3.0 * t2 - 2.0 * t3, h * (t3 - 2.0 * t2 + t),
            h * (t3 - t2))


@njit(cache=True)
def lookup(kg, ag, zg, cg, table, kappa, alpha, fz, gamma):
    """Table interpolation of (Fx, Fy, Mz): bicubic Hermite in slip ratio and slip angle, linear
    in load and camber; see :mod:`vehicle.tyre` for the slopes and the edges.

    ``table[k, a, z, c, q, f]`` holds force ``f`` (Fx, Fy, Mz) for ``q`` = 0 and its
    derivatives in slip ratio, slip angle and both for ``q`` = 1, 2, 3.
    """
    if not fz > 0.0:
        return 0.0, 0.0, 0.0
    fz_c = min(max(fz, zg[0]), zg[zg.shape[0] - 1])
    scale = fz / fz_c
    i0, w0 = locate(kg, kappa)
    i1, w1 = locate(ag, alpha)
    i2, w2 = locate(zg, fz_c)
    i3, w3 = locate(cg, gamma)
    k_low, k_high, k_low_slope, k_high_slope = _hermite_basis(w0, kg[i0 + 1] - kg[i0])
    a_low, a_high, a_low_slope, a_high_slope = _hermite_basis(w1, ag[i1 + 1] - ag[i1])
    fx = 0.0
    fy = 0.0
    mz = 0.0
    for a in range(2):
        value_k = k_high if a else k_low
        slope_k = k_high_slope if a else k_low_slope
        for b in range(2):
            value_a = a_high if b else a_low
            slope_a = a_high_slope if b else a_low_slope
            weights = (value_k * value_a, slope_k * value_a, value_k * slope_a,
                       slope_k * slope_a)
            for c in range(2):
                wc = w2 if c else 1.0 - w2
                for d in range(2):
                    wd = wc * (w3 if d else 1.0 - w3)
                    for q in range(4):
                        w = wd * weights[q]
                        fx += w * table[i0 + a, i1 + b, i2 + c, i3 + d, q, 0]
                        fy += w * table[i0 + a, i1 + b, i2 + c, i3 + d, q, 1]
                        mz += w * table[i0 + a, i1 + b, i2 + c, i3 + d, q, 2]
    return fx * scale, fy * scale, mz * scale


@njit(cache=True)
def table_lookup(kg, ag, zg, cg, table, kappa, alpha, fz, gamma):
    """(Fx [N], Fy [N], Mz [N m]) at one operating point, as an array."""
    out = np.empty(3)
    out[0], out[1], out[2] = lookup(kg, ag, zg, cg, table, kappa, alpha, fz, gamma)
    return out


@njit(cache=True)
def transient_slip(xi_x, xi_y, xid_x, xid_y, sigma_x, sigma_y, vx, tau_low, v_low):
    """Slip ratio and slip angle [rad] from the tyre deflections (no division by speed).

    ``kappa' = (xi_x + tau xi_x') / sigma_x`` and ``tan(alpha') = -(xi_y + tau xi_y') / sigma_y``
    where ``tau = tau_low * max(0, 1 - |vx| / v_low)`` adds carcass damping at low speed.
    """
    tau = tau_low * max(0.0, 1.0 - abs(vx) / v_low)
    kappa = (xi_x + tau * xid_x) / sigma_x
    alpha = np.arctan(-(xi_y + tau * xid_y) / sigma_y)
    return kappa, alpha


@njit(cache=True)
def deflection_rate(xi, slip_velocity, vx, sigma):
    """``d xi / dt = -V_s - |V_x| xi / sigma`` [m/s]: contact point of the stretched string."""
    return -slip_velocity - abs(vx) * xi / sigma


@njit(cache=True)
def deflection_update(xi, slip_velocity, vx, sigma, dt):
    """One step of the deflection equation, implicit in the decay term [m]."""
    return (xi - dt * slip_velocity) / (1.0 + dt * abs(vx) / sigma)


@njit(cache=True)
def _wheel_geometry(vp, i):
    """x, y position [m], side (+1 left), and whether front, of wheel ``i``."""
    front = i < 2
    side = 1.0 if i % 2 == 0 else -1.0
    x = vp[VP_A] if front else -vp[VP_B]
    y = side * 0.5 * (vp[VP_TF] if front else vp[VP_TR])
    return x, y, side, front


@njit(cache=True)
def _contact_velocity(state, x, y, delta):
    """Contact-point velocity in the wheel frame (longitudinal, lateral) [m/s]."""
    vxc = state[S_U] - state[S_R] * y
    vyc = state[S_V] + state[S_R] * x
    c = np.cos(delta)
    s = np.sin(delta)
    return vxc * c + vyc * s, -vxc * s + vyc * c


@njit(cache=True)
def wheel_kinematics(state, vp, i):
    """Inclination, steer, load and contact velocity of wheel ``i`` in one state.

    Returns
    -------
    (float, float, float, float, float)
        Inclination to the road ``gamma`` (ISO) [rad], steer angle with toe ``delta`` [rad],
        vertical load ``Fz`` >= 0 [N], contact-point velocity in the wheel frame (longitudinal,
        lateral) [m/s].
    """
    x, y, side, front = _wheel_geometry(vp, i)
    comp = state[S_ZW + i] - (state[S_Z] + y * state[S_PHI] - x * state[S_TH])
    camber = (vp[VP_CAMF] + vp[VP_CGF] * comp) if front else (vp[VP_CAMR] + vp[VP_CGR] * comp)
    toe = (vp[VP_TOEF] + vp[VP_TGF] * comp) if front else (vp[VP_TOER] + vp[VP_TGR] * comp)
    gamma = -side * camber + state[S_PHI]
    delta = (state[S_DELTA] if front else 0.0) - side * (toe + vp[VP_TOE0 + i])
    fz = vp[VP_FZ0 + i] - vp[VP_KT] * state[S_ZW + i] - vp[VP_CT] * state[S_ZWD + i]
    fz = max(fz, 0.0)
    vxw, vyw = _contact_velocity(state, x, y, delta)
    return gamma, delta, fz, vxw, vyw


@njit(cache=True)
def wheel_inputs(state, vp, hub):
    """What an external tyre model needs of each wheel: fills ``hub`` (4, N_HUB).

    Columns ``H_VX``, ``H_VY``: contact-point velocity over the road in the wheel frame [m/s];
    ``H_OMEGA``: spin [rad/s]; ``H_GAMMA``: inclination (ISO) [rad]; ``H_FZ``: load [N].
    """
    for i in range(4):
        gamma, _, fz, vxw, vyw = wheel_kinematics(state, vp, i)
        hub[i, H_VX] = vxw
        hub[i, H_VY] = vyw
        hub[i, H_OMEGA] = state[S_OM + i]
        hub[i, H_GAMMA] = gamma
        hub[i, H_FZ] = fz


@njit(cache=True)
def rolling_radius(vp, omega):
    """Effective rolling radius [m] at spin ``omega`` [rad/s]: grown by ``VP_GROWTH`` times
    the squared peripheral speed (centrifugal growth of the tread band)."""
    speed = omega * vp[VP_RE]
    return vp[VP_RE] * (1.0 + vp[VP_GROWTH] * speed * speed)


@njit(cache=True)
def _wheel_state(state, t_axle, t_brake, vp, sgz, sgy, sgx, i, wq):
    """Everything of wheel ``i`` in ``wq`` but its tyre forces: kinematics, the transient slip
    of the deflection states, drive and brake torque. Returns (kappa, alpha, fz, gamma)."""
    _, _, _, front = _wheel_geometry(vp, i)
    gamma, delta, fz, vxw, vyw = wheel_kinematics(state, vp, i)
    fz_c = min(max(fz, sgz[0]), sgz[sgz.shape[0] - 1])
    sig_y = np.interp(fz_c, sgz, sgy[i]) * vp[VP_RELAX]
    sig_x = np.interp(fz_c, sgz, sgx[i]) * vp[VP_RELAX]
    radius = rolling_radius(vp, state[S_OM + i])
    xid_x = deflection_rate(state[S_XIX + i], vxw - state[S_OM + i] * radius, vxw, sig_x)
    xid_y = deflection_rate(state[S_XIY + i], vyw, vxw, sig_y)
    kappa, alpha = transient_slip(state[S_XIX + i], state[S_XIY + i], xid_x, xid_y, sig_x,
                                  sig_y, vxw, vp[VP_TAULOW], vp[VP_VLOW])
    wq[i, W_FZ] = fz
    wq[i, W_ALPHA] = alpha
    wq[i, W_KAPPA] = kappa
    wq[i, W_GAMMA] = gamma
    wq[i, W_DELTA] = delta
    wq[i, W_VXW] = vxw
    wq[i, W_VYW] = vyw
    wq[i, W_SIGX] = sig_x
    wq[i, W_SIGY] = sig_y
    wq[i, W_TDRIVE] = 0.5 * t_axle * (vp[VP_DRIVEF] if front else 1.0 - vp[VP_DRIVEF])
    wq[i, W_TBRAKE] = 0.5 * t_brake * (vp[VP_BFRONT] if front else 1.0 - vp[VP_BFRONT])
    wq[i, W_XIDX] = xid_x
    wq[i, W_XIDY] = xid_y
    return kappa, alpha, fz, gamma


@njit(cache=True)
def vehicle_forces(state, t_axle, t_brake, vp, kg, ag, zg, cg, table, sgz, sgy, sgx, wq, acc):
    """Tyre, suspension and chassis forces of one state: fills ``wq`` (4, N_WQ) and ``acc``.

    Parameters
    ----------
    state : float64[N_STATE]
    t_axle : float
        Drive torque on the front axle [N m], split equally by the open differential.
    t_brake : float
        Total brake torque command [N m], split front/rear by ``vp[VP_BFRONT]``.
    vp : float64[N_VP]
        Packed vehicle parameters.
    kg, ag, zg, cg, table : arrays
        Tyre table grids (slip ratio, slip angle, load, camber) and each wheel's (Fx, Fy, Mz)
        values with their slopes, ``table[wheel]`` as :func:`lookup` reads it
        (:meth:`vehicle.tyre.TableTyre.kernel_arrays`).
    sgz, sgy, sgx : arrays
        Load grid and each wheel's lateral, longitudinal relaxation lengths over it
        ``(4, n_fz)`` [N, m, m].
    """
    for i in range(4):
        kappa, alpha, fz, gamma = _wheel_state(state, t_axle, t_brake, vp, sgz, sgy, sgx, i, wq)
        mu = vp[VP_MU]
        if mu == 1.0:
            fx, fy, mz = lookup(kg, ag, zg, cg, table[i], kappa, alpha, fz, gamma)
        else:
            # similarity method: the curves stretched in slip by mu and scaled in force by mu,
            # which keeps the slip stiffnesses and scales the peaks (Pacejka 2012, sec. 4.3.2)
            fx, fy, mz = lookup(kg, ag, zg, cg, table[i], kappa / mu,
                                np.arctan(np.tan(alpha) / mu), fz, gamma)
            fx *= mu
            fy *= mu
            mz *= mu
        wq[i, W_FX] = fx
        wq[i, W_FY] = fy
        wq[i, W_MZ] = mz
        wq[i, W_DFXDOM] = 0.0  # explicit spin: the table's slip is a deflection state
    chassis_forces(state, vp, wq, acc)


@njit(cache=True)
def external_forces(state, t_axle, t_brake, vp, sgz, sgy, sgx, tyre_forces, spin_slope, wq,
                    acc):
    """As :func:`vehicle_forces`, with each wheel's tyre forces given.

    Parameters
    ----------
    tyre_forces : float64[4, 3]
        Fx, Fy [N] (wheel axes, ISO) and Mz [N m] of each wheel, forces of the road on the tyre.
    spin_slope : float64[4]
        ``dFx / d omega`` of each tyre [N s/rad] over the coming step, for the linearly implicit
        spin update of :func:`advance` (0: explicit).

    The deflection states and the slip they give (``W_ALPHA``, ``W_KAPPA``) are kept: they are
    what the table would read, recorded for comparison; they do not act on the car.
    """
    for i in range(4):
        _wheel_state(state, t_axle, t_brake, vp, sgz, sgy, sgx, i, wq)
        wq[i, W_FX] = tyre_forces[i, 0]
        wq[i, W_FY] = tyre_forces[i, 1]
        wq[i, W_MZ] = tyre_forces[i, 2]
        wq[i, W_DFXDOM] = spin_slope[i]
    chassis_forces(state, vp, wq, acc)


@njit(cache=True)
def chassis_forces(state, vp, wq, acc):
    """Body-frame tyre forces and the chassis and suspension accelerations of one state.

    Reads each wheel's ``W_FX``, ``W_FY``, ``W_MZ``, ``W_FZ``, ``W_DELTA`` from ``wq``; writes
    ``W_FXB``, ``W_FYB`` and ``acc``.
    """
    sum_fx = 0.0
    sum_fy = 0.0
    sum_mz = 0.0
    for i in range(4):
        x, y, _, _ = _wheel_geometry(vp, i)
        c = np.cos(wq[i, W_DELTA])
        s = np.sin(wq[i, W_DELTA])
        fx = wq[i, W_FX]
        fy = wq[i, W_FY]
        wq[i, W_FXB] = fx * c - fy * s
        wq[i, W_FYB] = fx * s + fy * c
        sum_fx += wq[i, W_FXB]
        sum_fy += wq[i, W_FYB]
        sum_mz += wq[i, W_MZ] + x * wq[i, W_FYB] - y * wq[i, W_FXB]
    drag = 0.5 * vp[VP_RHO] * vp[VP_CDA] * state[S_U] * abs(state[S_U])
    ax = (sum_fx - drag) / vp[VP_M]
    ay = sum_fy / vp[VP_M]
    # ax, ay: what an accelerometer reads (specific force: the tyres' and the air's forces);
    # the road's grade and bank add gravity's component along it to the motion, which the
    # accelerometer then reads as the difference with the velocities' rates
    acc[A_AX] = ax
    acc[A_AY] = ay
    acc[A_UD] = ax - vp[VP_G] * np.sin(vp[VP_GRADE]) + state[S_V] * state[S_R]
    acc[A_VD] = ay + vp[VP_G] * np.sin(vp[VP_BANK]) - state[S_U] * state[S_R]
    acc[A_RD] = sum_mz / vp[VP_IZZ]
    # suspension: springs, dampers, anti-roll bars, roll-centre (jacking) forces on the body
    heave = 0.0
    roll = 0.0
    pitch = 0.0
    sum_fxp = 0.0
    sum_fyp = 0.0
    m_u_total = 2.0 * (vp[VP_MUF] + vp[VP_MUR])
    wheelbase = vp[VP_A] + vp[VP_B]
    for axle in range(2):
        i_l = 2 * axle
        front = axle == 0
        x, y_l, _, _ = _wheel_geometry(vp, i_l)
        k = vp[VP_KF] if front else vp[VP_KR]
        cdamp = vp[VP_CF] if front else vp[VP_CR]
        kbar = vp[VP_KBF] if front else vp[VP_KBR]
        hrc = vp[VP_HRCF] if front else vp[VP_HRCR]
        m_u = vp[VP_MUF] if front else vp[VP_MUR]
        comp_l = state[S_ZW + i_l] - (state[S_Z] + y_l * state[S_PHI] - x * state[S_TH])
        comp_r = state[S_ZW + i_l + 1] - (state[S_Z] - y_l * state[S_PHI] - x * state[S_TH])
        bar = kbar * (comp_l - comp_r)
        for j in range(2):
            i = i_l + j
            y = y_l if j == 0 else -y_l
            comp = comp_l if j == 0 else comp_r
            rate = state[S_ZWD + i] - (state[S_W] + y * state[S_P] - x * state[S_Q])
            fyp = wq[i, W_FYB] - m_u * ay
            fxp = wq[i, W_FXB] - m_u * ax
            fv = k * comp + cdamp * rate + (bar if j == 0 else -bar) - fyp * hrc / y
            heave += fv
            roll += y * fv
            pitch -= x * fv
            sum_fxp += fxp
            sum_fyp += fyp
            # unsprung inertia couples go straight to the tyres (``direct``: load gained)
            direct = -m_u * ay * vp[VP_RL] / y
            direct += (-1.0 if front else 1.0) * m_u_total * ax * vp[VP_RL] / (2.0 * wheelbase)
            acc[A_ZWDD + i] = (wq[i, W_FZ] - vp[VP_FZ0 + i] - fv - direct) / m_u
    # downforce presses the body at the axles, carried by the springs to the tyres
    dynamic_pressure = 0.5 * vp[VP_RHO] * state[S_U] * state[S_U]
    down_front = dynamic_pressure * vp[VP_LIFT_F]
    down_rear = dynamic_pressure * vp[VP_LIFT_R]
    heave -= down_front + down_rear
    pitch += vp[VP_A] * down_front - vp[VP_B] * down_rear
    h_arm = vp[VP_HS] - vp[VP_HRA]
    acc[A_ZDD] = heave / vp[VP_MS]
    acc[A_PDD] = (roll + vp[VP_HS] * sum_fyp + vp[VP_MS] * vp[VP_G] * h_arm * state[S_PHI]) \
        / vp[VP_IXX]
    acc[A_QDD] = (pitch - vp[VP_HS] * sum_fxp) / vp[VP_IYY]


@njit(cache=True)
def advance(state, wq, acc, vp, dt):
    """Semi-implicit Euler step of the mechanical and tyre states (in place).

    The wheel spin is linearly implicit in the tyre's longitudinal force: with
    ``S = dFx/d omega`` (``W_DFXDOM``) the spin sees the inertia ``I + dt r_l S``, the force the
    tyre will add over the step as the spin changes (0 for the table tyre: explicit).
    """
    state[S_U] += dt * acc[A_UD]
    state[S_V] += dt * acc[A_VD]
    state[S_R] += dt * acc[A_RD]
    state[S_W] += dt * acc[A_ZDD]
    state[S_P] += dt * acc[A_PDD]
    state[S_Q] += dt * acc[A_QDD]
    for i in range(4):
        front = i < 2
        state[S_ZWD + i] += dt * acc[A_ZWDD + i]
        inertia = (vp[VP_IWF] if front else vp[VP_IWR]) + dt * vp[VP_RL] * wq[i, W_DFXDOM]
        om = state[S_OM + i] + dt * (wq[i, W_TDRIVE] - wq[i, W_FX] * vp[VP_RL]) / inertia
        resist = wq[i, W_TBRAKE] + vp[VP_FR] * (1.0 + vp[VP_RR_SPEED] * abs(wq[i, W_VXW])) \
            * wq[i, W_FZ] * vp[VP_RL]
        stop = dt * resist / inertia
        if abs(om) <= stop:
            om = 0.0
        else:
            om -= stop if om > 0.0 else -stop
        state[S_OM + i] = om
    c = np.cos(state[S_PSI])
    s = np.sin(state[S_PSI])
    state[S_X] += dt * (state[S_U] * c - state[S_V] * s)
    state[S_Y] += dt * (state[S_U] * s + state[S_V] * c)
    state[S_PSI] += dt * state[S_R]
    state[S_Z] += dt * state[S_W]
    state[S_PHI] += dt * state[S_P]
    state[S_TH] += dt * state[S_Q]
    for i in range(4):
        state[S_ZW + i] += dt * state[S_ZWD + i]
        x, y, _, _ = _wheel_geometry(vp, i)
        vxw, vyw = _contact_velocity(state, x, y, wq[i, W_DELTA])
        slip_x = vxw - state[S_OM + i] * rolling_radius(vp, state[S_OM + i])
        state[S_XIX + i] = deflection_update(state[S_XIX + i], slip_x, vxw, wq[i, W_SIGX], dt)
        state[S_XIY + i] = deflection_update(state[S_XIY + i], vyw, vxw, wq[i, W_SIGY], dt)


@njit(cache=True)
def _segment_t(px, py, x, y, j):
    """Position of the projection of (x, y) along segment ``j`` (0 start, 1 end)."""
    dx = px[j + 1] - px[j]
    dy = py[j + 1] - py[j]
    return ((x - px[j]) * dx + (y - py[j]) * dy) / (dx * dx + dy * dy)


@njit(cache=True)
def project(ps, px, py, ph, x, y, j):
    """Project (x, y) on the sampled path near segment ``j``.

    Returns
    -------
    (int, float, float, float)
        Segment index, arc length [m], lateral offset (+ left of the path) [m], heading [rad].
    """
    n = ps.shape[0]
    while True:
        t = _segment_t(px, py, x, y, j)
        if t > 1.0 and j < n - 2 and _segment_t(px, py, x, y, j + 1) >= 0.0:
            j += 1
        elif t < 0.0 and j > 0 and _segment_t(px, py, x, y, j - 1) <= 1.0:
            j -= 1
        else:
            break  # on segment j, or in the wedge outside a vertex (t clamped below)
    dx = px[j + 1] - px[j]
    dy = py[j + 1] - py[j]
    seg2 = dx * dx + dy * dy
    seg = np.sqrt(seg2)
    s = ps[j] + t * (ps[j + 1] - ps[j])
    offset = (dx * (y - py[j]) - dy * (x - px[j])) / seg
    heading = ph[j] + min(max(t, 0.0), 1.0) * (ph[j + 1] - ph[j])
    return j, s, offset, heading


@njit(cache=True)
def path_point(ps, px, py, ph, s, j):
    """Point (x, y) [m] at arc length ``s`` (straight extrapolation past the ends)."""
    n = ps.shape[0]
    while j < n - 2 and ps[j + 1] < s:
        j += 1
    while j > 0 and ps[j] > s:
        j -= 1
    if s >= ps[n - 1]:
        d = s - ps[n - 1]
        return px[n - 1] + d * np.cos(ph[n - 1]), py[n - 1] + d * np.sin(ph[n - 1])
    if s <= ps[0]:
        d = s - ps[0]
        return px[0] + d * np.cos(ph[0]), py[0] + d * np.sin(ph[0])
    t = (s - ps[j]) / (ps[j + 1] - ps[j])
    return px[j] + t * (px[j + 1] - px[j]), py[j] + t * (py[j + 1] - py[j])


@njit(cache=True)
def speed_target(ps, pv2, pa, s):
    """Target speed [m/s] (``v**2`` interpolated) and acceleration [m/s^2] at ``s``; 0 past end."""
    n = ps.shape[0]
    if s >= ps[n - 1]:
        return 0.0, 0.0
    j, w = locate(ps, s)
    v2 = pv2[j] + w * (pv2[j + 1] - pv2[j])
    return np.sqrt(max(v2, 0.0)), pa[j]


@njit(cache=True)
def driver(state, ps, px, py, ph, pk, pv2, pa, ff_ay, ff_u, dp, vp, j):
    """Preview steering and speed control.

    Steering: a pure-pursuit arc from the centre of gravity, tangent to its velocity, through
    the path point ``preview_min + preview_time * u`` ahead; road-wheel angle
    ``l kappa_arc + h U(u**2 kappa_arc)``, with ``U(ay)`` the car's steady understeer steer
    (``ff_ay``, ``ff_u``, tabulated for ay >= 0, odd) and ``h`` the share of it the driver
    anticipates, less ``k_iy`` times the time integral of the path offset, plus ``k_r`` times
    the yaw-rate shortfall ``u kappa_arc - r`` (damps the yaw overshoot at a curve entry).
    Speed: the target speed and acceleration ``speed_preview * u`` ahead; force demand
    ``m (a_target + k_p e_v + k_i int e_v) + drag + rolling resistance``.

    Returns
    -------
    tuple
        Steer demand [rad], force demand [N], segment index, arc length s [m], lateral offset [m],
        heading error [rad], target speed [m/s], target acceleration [m/s^2].
    """
    u = state[S_U]
    j, s, offset, heading = project(ps, px, py, ph, state[S_X], state[S_Y], j)
    course = state[S_PSI] + np.arctan2(state[S_V], max(u, 1.0))
    lp = dp[DP_PREVIEW_MIN] + dp[DP_PREVIEW_TIME] * max(u, 0.0)
    xp, yp = path_point(ps, px, py, ph, s + lp, j)
    c = np.cos(course)
    sn = np.sin(course)
    dx = c * (xp - state[S_X]) + sn * (yp - state[S_Y])
    dy = -sn * (xp - state[S_X]) + c * (yp - state[S_Y])
    kappa_arc = 2.0 * dy / (dx * dx + dy * dy)
    if dp[DP_FF_TIME] > 0.0:
        # the same arc from the path point at s along the path heading: what the path itself
        # curves; the car's arc minus it is the correction of the car's error
        x0, y0 = path_point(ps, px, py, ph, s, j)
        c0 = np.cos(heading)
        s0 = np.sin(heading)
        dx0 = c0 * (xp - x0) + s0 * (yp - y0)
        dy0 = -s0 * (xp - x0) + c0 * (yp - y0)
        jj, w = locate(ps, s + dp[DP_FF_TIME] * max(u, 0.0))
        kappa_ff = pk[jj] + w * (pk[jj + 1] - pk[jj])
        kappa_arc = kappa_ff + kappa_arc - 2.0 * dy0 / (dx0 * dx0 + dy0 * dy0)
    wheelbase = vp[VP_A] + vp[VP_B]
    a_cmd = u * u * kappa_arc
    under = np.interp(abs(a_cmd), ff_ay, ff_u)
    steer = wheelbase * kappa_arc + dp[DP_HANDLING] * (under if a_cmd >= 0.0 else -under) \
        - dp[DP_PATH_INT_GAIN] * state[S_IY] \
        + dp[DP_YAW_DAMPING] * (max(u, 0.0) * kappa_arc - state[S_R])
    steer = min(max(steer, -dp[DP_MAX_STEER]), dp[DP_MAX_STEER])
    vt, at = speed_target(ps, pv2, pa, s + dp[DP_SPEED_PREVIEW] * max(u, 0.0))
    ev = vt - u
    resist = 0.5 * vp[VP_RHO] * vp[VP_CDA] * u * abs(u)
    resist += vp[VP_FR] * vp[VP_M] * vp[VP_G] * min(max(u / 0.5, 0.0), 1.0)
    force = vp[VP_M] * (at + dp[DP_SPEED_GAIN] * ev + dp[DP_SPEED_INT_GAIN] * state[S_IV]) \
        + resist
    heading_error = state[S_PSI] - heading
    return steer, force, j, s, offset, heading_error, vt, at


@njit(cache=True)
def actuators(f_cmd, u, om_front, vp):
    """Front-axle drive torque and total brake torque [N m] from a force command [N].

    Drive torque is limited by the axle torque limit and the power at the wheels
    (``P / omega`` only where it is the smaller, so nothing divides by a vanishing speed).
    Returns (drive torque, brake torque, saturated flag).
    """
    if f_cmd >= 0.0:
        torque = f_cmd * vp[VP_RL]
        limit = vp[VP_TMAX]
        if om_front * vp[VP_TMAX] > vp[VP_PMAX]:
            limit = vp[VP_PMAX] / om_front
        if torque > limit:
            return limit, 0.0, True
        return torque, 0.0, False
    torque = -f_cmd * vp[VP_RL]
    if torque > vp[VP_TBMAX]:
        return 0.0, vp[VP_TBMAX], True
    return 0.0, torque, False


@njit(cache=True)
def runaway(state, acc):
    """True when the car's state is no longer finite or it has rolled over (0.5 rad)."""
    return not (np.isfinite(state[S_U]) and np.isfinite(state[S_R])
                and np.isfinite(state[S_PHI]) and np.isfinite(acc[A_RD])
                and abs(state[S_PHI]) < 0.5)


@njit(cache=True)
def simulate(state, vp, dp, kg, ag, zg, cg, table, sgz, sgy, sgx, ps, px, py, ph, pk, pv2,
             pa, psec, road, ff_ay, ff_u, dt, t_max, hold_time, every, record):
    """Drive the car along the path until it has stopped at the end and held for ``hold_time``.

    ``state`` is advanced in place; every ``every`` steps a row of ``record``
    (n_rows, N_RECORD) is filled.

    Returns
    -------
    (int, int, float, float, float, float)
        Status (OK, NOT_FINITE, LEFT_PATH, TIMEOUT), rows written, time [s], arc length [m] and
        path offset [m] at the end, and the time the car came to rest at the end of the path
        (-1 if it did not) [s].
    """
    wq = np.zeros((4, N_WQ))
    acc = np.zeros(N_ACC)
    loop = new_loop()
    n_steps = int(t_max / dt + 0.5)
    status, k = run_steps(0, n_steps + 1, state, vp, dp, kg, ag, zg, cg, table, sgz, sgy, sgx,
                          ps, px, py, ph, pk, pv2, pa, psec, road, ff_ay, ff_u, dt, hold_time,
                          every, record, False, np.zeros((4, 3)), np.zeros(4), loop, wq, acc,
                          np.zeros((4, N_HUB)))
    if status == CONTINUE:
        status = TIMEOUT
    return status, int(loop[L_ROWS]), k * dt, loop[L_S], loop[L_OFFSET], loop[L_T_STOP]


@njit(cache=True)
def new_loop():
    """The loop memory of a run at its start (``L_*``): first segment, no rows, not held."""
    loop = np.zeros(N_LOOP)
    loop[L_T_STOP] = -1.0
    return loop


@njit(cache=True)
def run_steps(k_start, k_end, state, vp, dp, kg, ag, zg, cg, table, sgz, sgy, sgx, ps, px, py,
              ph, pk, pv2, pa, psec, road, ff_ay, ff_u, dt, hold_time, every, record, external,
              tyre_forces, spin_slope, loop, wq, acc, hub):
    """Steps ``k_start`` to ``k_end - 1`` of a run, each: driver, actuators, forces, the recorded
    row, checks, advance. :func:`simulate` runs them all at once; an external tyre model runs
    them one at a time (``k_end = k_start + 1``), giving its forces before each.

    Parameters
    ----------
    k_start, k_end : int
        Step indices; step ``k`` starts at ``t = k dt``.
    external : bool
        Tyre forces from ``tyre_forces`` and ``spin_slope`` (:func:`external_forces`) instead of
        the table; ``hub`` (4, N_HUB) is then filled with the wheels' inputs of the new state
        (:func:`wheel_inputs`), what the tyres need for the next step.
    loop : float64[N_LOOP]
        What the loop carries between steps (:func:`new_loop` at the start); updated.
    wq, acc : arrays
        Work arrays (4, N_WQ) and (N_ACC,); they hold the last step's quantities on return.

    road : float64[n_sections, N_ROAD]
        Grade, bank and friction factor of each path section (``R_*`` columns); the section
        under the car is written into ``vp[VP_GRADE]``, ``vp[VP_BANK]``, ``vp[VP_MU]`` each step.

    Other parameters as :func:`simulate`.

    Returns
    -------
    (int, int)
        ``CONTINUE`` or the status that ends the run (OK, NOT_FINITE, LEFT_PATH), and the last
        step taken; the arc length, path offset and stop time are in ``loop``.
    """
    s_end = ps[ps.shape[0] - 1]
    j = int(loop[L_SEGMENT])
    rows = int(loop[L_ROWS])
    hold = loop[L_HOLD] > 0.0
    t_stop = loop[L_T_STOP]
    status = CONTINUE
    k = k_start
    for k in range(k_start, k_end):
        t = k * dt
        steer_des, force_des, j, s, offset, e_psi, vt, at = driver(
            state, ps, px, py, ph, pk, pv2, pa, ff_ay, ff_u, dp, vp, j)
        loop[L_S] = s
        loop[L_OFFSET] = offset
        here = psec[j]
        vp[VP_GRADE] = road[here, R_GRADE]
        vp[VP_BANK] = road[here, R_BANK]
        vp[VP_MU] = road[here, R_MU]
        if not hold and s >= s_end - 1.0 and abs(state[S_U]) < 0.05:
            hold = True
            t_stop = t
        om_front = 0.5 * (state[S_OM] + state[S_OM + 1])
        if hold:
            t_axle, t_brake, saturated = 0.0, dp[DP_HOLD_BRAKE] * vp[VP_TBMAX], True
        else:
            t_axle, t_brake, saturated = actuators(state[S_FCMD], state[S_U], om_front, vp)
        if external:
            external_forces(state, t_axle, t_brake, vp, sgz, sgy, sgx, tyre_forces, spin_slope,
                            wq, acc)
        else:
            vehicle_forces(state, t_axle, t_brake, vp, kg, ag, zg, cg, table, sgz, sgy, sgx,
                           wq, acc)
        if k % every == 0 and rows < record.shape[0]:
            vt_here, at_here = speed_target(ps, pv2, pa, s)
            _record(record[rows], t, state, wq, acc, s, offset, e_psi, vt_here, at_here, psec,
                    ps, vp)
            rows += 1
        if runaway(state, acc):
            status = NOT_FINITE
            break
        if abs(offset) > dp[DP_PATH_LIMIT] and s < s_end:
            status = LEFT_PATH
            break
        if hold and t - t_stop >= hold_time:
            status = OK
            break
        advance(state, wq, acc, vp, dt)
        # steer compliance: the front lateral force turns the road wheels back against the
        # driver's steer (the recorded steer stays the driver's, see _record)
        lost = vp[VP_STEER_COMP] * (wq[0, W_FY] + wq[1, W_FY])
        state[S_DELTA] += dt / dp[DP_STEER_LAG] * (steer_des - lost - state[S_DELTA])
        state[S_FCMD] += dt / dp[DP_LONG_LAG] * (force_des - state[S_FCMD])
        if not saturated:
            state[S_IV] += dt * (vt - state[S_U])
        if abs(steer_des) < dp[DP_MAX_STEER]:
            state[S_IY] += dt * offset
        if external:
            wheel_inputs(state, vp, hub)
    loop[L_SEGMENT] = j
    loop[L_ROWS] = rows
    loop[L_HOLD] = 1.0 if hold else 0.0
    loop[L_T_STOP] = t_stop
    return status, k


@njit(cache=True)
def _record(row, t, state, wq, acc, s, offset, e_psi, vt, at, psec, ps, vp):
    row[C_T] = t
    row[C_X] = state[S_X]
    row[C_Y] = state[S_Y]
    row[C_YAW] = state[S_PSI]
    row[C_SPEED] = np.sqrt(state[S_U] ** 2 + state[S_V] ** 2)
    row[C_VX] = state[S_U]
    row[C_VY] = state[S_V]
    row[C_AX] = acc[A_AX]
    row[C_AY] = acc[A_AY]
    row[C_R] = state[S_R]
    # the driver's steer: the road wheels' angle plus what the compliance takes back
    row[C_STEER] = state[S_DELTA] + vp[VP_STEER_COMP] * (wq[0, W_FY] + wq[1, W_FY])
    row[C_ROLL] = state[S_PHI]
    row[C_PITCH] = state[S_TH]
    row[C_HEAVE] = state[S_Z]
    row[C_S] = s
    row[C_EY] = offset
    row[C_VT] = vt
    row[C_AT] = at
    row[C_FCMD] = state[S_FCMD]
    jj, _ = locate(ps, s)
    row[C_SECTION] = psec[jj]
    row[C_EPSI] = e_psi
    for i in range(4):
        for c in range(N_WHEEL_CH):
            row[N_CHASSIS + i * N_WHEEL_CH + c] = wq[i, WHEEL_CHANNELS[c]]
        row[C_OMEGA + i] = state[S_OM + i]
