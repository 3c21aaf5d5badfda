"""numba kernels of the 14-DOF chassis: the wheels' kinematics, the tyre, suspension and chassis
forces of one state, and the semi-implicit Euler step.

Two ways to get the tyre forces share everything else: the table tyre (:func:`vehicle_forces`)
and forces given from outside each step (:func:`external_forces`). Chassis states are in the yaw
frame (small roll and pitch); heave, roll, pitch and wheel travel are deviations from static
equilibrium. Conventions: ISO 8855 (x forward, y left, z up); wheels in the order LF, RF, LR,
RR; SI units. Twin: ``tests/reference/vehicle_numpy.py`` (``wheel_kinematics``,
``vehicle_forces``, ``advance``, ...).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from vehicle.kernels.layout import (
    A_AX,
    A_AY,
    A_PDD,
    A_QDD,
    A_RD,
    A_UD,
    A_VD,
    A_ZDD,
    A_ZWDD,
    H_FZ,
    H_GAMMA,
    H_OMEGA,
    H_VX,
    H_VY,
    S_DELTA,
    S_OM,
    S_P,
    S_PHI,
    S_PSI,
    S_Q,
    S_R,
    S_TH,
    S_U,
    S_V,
    S_W,
    S_X,
    S_XIX,
    S_XIY,
    S_Y,
    S_Z,
    S_ZW,
    S_ZWD,
    VP_A,
    VP_B,
    VP_BANK,
    VP_BFRONT,
    VP_CAMF,
    VP_CAMR,
    VP_CDA,
    VP_CF,
    VP_CGF,
    VP_CGR,
    VP_CR,
    VP_CT,
    VP_DRIVEF,
    VP_FR,
    VP_FZ0,
    VP_G,
    VP_GRADE,
    VP_GROWTH,
    VP_HRA,
    VP_HRCF,
    VP_HRCR,
    VP_HS,
    VP_IWF,
    VP_IWR,
    VP_IXX,
    VP_IYY,
    VP_IZZ,
    VP_KBF,
    VP_KBR,
    VP_KF,
    VP_KR,
    VP_KT,
    VP_LIFT_F,
    VP_LIFT_R,
    VP_M,
    VP_MS,
    VP_MU,
    VP_MUF,
    VP_MUR,
    VP_RE,
    VP_RELAX,
    VP_RHO,
    VP_RL,
    VP_RR_SPEED,
    VP_TAULOW,
    VP_TF,
    VP_TGF,
    VP_TGR,
    VP_TOE0,
    VP_TOEF,
    VP_TOER,
    VP_TR,
    VP_VLOW,
    W_ALPHA,
    W_DELTA,
    W_DFXDOM,
    W_FX,
    W_FXB,
    W_FY,
    W_FYB,
    W_FZ,
    W_GAMMA,
    W_KAPPA,
    W_MZ,
    W_SIGX,
    W_SIGY,
    W_TBRAKE,
    W_TDRIVE,
    W_VXW,
    W_VYW,
    W_XIDX,
    W_XIDY,
)
from vehicle.kernels.table_tyre import deflection_rate, deflection_update, lookup, transient_slip


@njit(cache=True)
def _wheel_geometry(car, i):
    """x, y position [m], side (+1 left), and whether front, of wheel ``i``."""
    front = i < 2
    side = 1.0 if i % 2 == 0 else -1.0
    x = car[VP_A] if front else -car[VP_B]
    y = side * 0.5 * (car[VP_TF] if front else car[VP_TR])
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
def wheel_kinematics(state, car, i):
    """Inclination, steer, load and contact velocity of wheel ``i`` in one state.

    Parameters
    ----------
    state : float64[N_STATE]
        The car's state (``S_*`` slots; SI units, angles [rad]).
    car : float64[N_VP]
        Packed vehicle parameters (``VP_*`` slots, :func:`vehicle.parameters.pack`).
    i : int
        Wheel (0 LF, 1 RF, 2 LR, 3 RR).

    Returns
    -------
    (float, float, float, float, float)
        Inclination to the road ``gamma`` (ISO) [rad], steer angle with toe ``delta`` [rad],
        vertical load ``Fz`` >= 0 [N], contact-point velocity in the wheel frame (longitudinal,
        lateral) [m/s].
    """
    x, y, side, front = _wheel_geometry(car, i)
    comp = state[S_ZW + i] - (state[S_Z] + y * state[S_PHI] - x * state[S_TH])
    camber = (car[VP_CAMF] + car[VP_CGF] * comp) if front else (car[VP_CAMR] + car[VP_CGR] * comp)
    toe = (car[VP_TOEF] + car[VP_TGF] * comp) if front else (car[VP_TOER] + car[VP_TGR] * comp)
    gamma = -side * camber + state[S_PHI]
    delta = (state[S_DELTA] if front else 0.0) - side * (toe + car[VP_TOE0 + i])
    fz = car[VP_FZ0 + i] - car[VP_KT] * state[S_ZW + i] - car[VP_CT] * state[S_ZWD + i]
    fz = max(fz, 0.0)
    vxw, vyw = _contact_velocity(state, x, y, delta)
    return gamma, delta, fz, vxw, vyw


@njit(cache=True)
def wheel_inputs(state, car, hub):
    """What an external tyre model needs of each wheel: fills ``hub`` (4, N_HUB).

    Columns ``H_VX``, ``H_VY``: contact-point velocity over the road in the wheel frame [m/s];
    ``H_OMEGA``: spin [rad/s]; ``H_GAMMA``: inclination (ISO) [rad]; ``H_FZ``: load [N].

    Parameters
    ----------
    state : float64[N_STATE]
        The car's state (``S_*`` slots; SI units, angles [rad]).
    car : float64[N_VP]
        Packed vehicle parameters (``VP_*`` slots, :func:`vehicle.parameters.pack`).
    hub : float64[4, N_HUB]
        Out: the wheels' inputs of an external tyre model (``H_*`` columns).
    """
    for i in range(4):
        gamma, _, fz, vxw, vyw = wheel_kinematics(state, car, i)
        hub[i, H_VX] = vxw
        hub[i, H_VY] = vyw
        hub[i, H_OMEGA] = state[S_OM + i]
        hub[i, H_GAMMA] = gamma
        hub[i, H_FZ] = fz


@njit(cache=True)
def rolling_radius(car, omega):
    """Effective rolling radius [m] at spin ``omega`` [rad/s]: grown by ``VP_GROWTH`` times
    the squared peripheral speed (centrifugal growth of the tread band).

    Parameters
    ----------
    car : float64[N_VP]
        Packed vehicle parameters (``VP_*`` slots, :func:`vehicle.parameters.pack`).
    omega : float
        Wheel spin [rad/s].
    """
    speed = omega * car[VP_RE]
    return car[VP_RE] * (1.0 + car[VP_GROWTH] * speed * speed)


@njit(cache=True)
def _wheel_state(state, t_axle, t_brake, car, relaxation_loads, relaxation_y, relaxation_x, i,
                 wheels):
    """Everything of wheel ``i`` in ``wheels`` but its tyre forces: kinematics, the transient slip
    of the deflection states, drive and brake torque. Returns (kappa, alpha, fz, gamma)."""
    _, _, _, front = _wheel_geometry(car, i)
    gamma, delta, fz, vxw, vyw = wheel_kinematics(state, car, i)
    fz_c = min(max(fz, relaxation_loads[0]), relaxation_loads[relaxation_loads.shape[0] - 1])
    sig_y = np.interp(fz_c, relaxation_loads, relaxation_y[i]) * car[VP_RELAX]
    sig_x = np.interp(fz_c, relaxation_loads, relaxation_x[i]) * car[VP_RELAX]
    radius = rolling_radius(car, state[S_OM + i])
    xid_x = deflection_rate(state[S_XIX + i], vxw - state[S_OM + i] * radius, vxw, sig_x)
    xid_y = deflection_rate(state[S_XIY + i], vyw, vxw, sig_y)
    kappa, alpha = transient_slip(state[S_XIX + i], state[S_XIY + i], xid_x, xid_y, sig_x,
                                  sig_y, vxw, car[VP_TAULOW], car[VP_VLOW])
    wheels[i, W_FZ] = fz
    wheels[i, W_ALPHA] = alpha
    wheels[i, W_KAPPA] = kappa
    wheels[i, W_GAMMA] = gamma
    wheels[i, W_DELTA] = delta
    wheels[i, W_VXW] = vxw
    wheels[i, W_VYW] = vyw
    wheels[i, W_SIGX] = sig_x
    wheels[i, W_SIGY] = sig_y
    wheels[i, W_TDRIVE] = 0.5 * t_axle * (car[VP_DRIVEF] if front else 1.0 - car[VP_DRIVEF])
    wheels[i, W_TBRAKE] = 0.5 * t_brake * (car[VP_BFRONT] if front else 1.0 - car[VP_BFRONT])
    wheels[i, W_XIDX] = xid_x
    wheels[i, W_XIDY] = xid_y
    return kappa, alpha, fz, gamma


@njit(cache=True)
def vehicle_forces(state, t_axle, t_brake, car, slip_ratios, slip_angles, loads, cambers, table,
                   relaxation_loads, relaxation_y, relaxation_x, wheels, acc):
    """Tyre, suspension and chassis forces of one state: fills ``wheels`` (4, N_WQ) and ``acc``.

    Parameters
    ----------
    state : float64[N_STATE]
        The car's state (``S_*`` slots; SI units, angles [rad]).
    t_axle : float
        Drive torque on the front axle [N m], split equally by the open differential.
    t_brake : float
        Total brake torque command [N m], split front/rear by ``car[VP_BFRONT]``.
    car : float64[N_VP]
        Packed vehicle parameters (``VP_*`` slots, :func:`vehicle.parameters.pack`).
    slip_ratios, slip_angles, loads, cambers : float64[:]
        Grids of the force table: slip ratio [-], slip angle [rad], load [N], inclination [rad]
        (:meth:`vehicle.tyre.TableTyre.kernel_arrays`).
    table : float64[...]
        Force table: ``table[k, a, z, c, q, f]`` is force ``f`` (Fx, Fy [N], Mz [N m]) for ``q`` = 0
        and its derivatives in slip ratio, slip angle and both for ``q`` = 1, 2, 3; per wheel (a
        leading axis of 4) where the car's kernels take it.
    relaxation_loads : float64[n_fz]
        Load grid of the relaxation lengths [N].
    relaxation_y, relaxation_x : float64[4, n_fz]
        Each wheel's lateral and longitudinal relaxation lengths over it [m].
    wheels : float64[4, N_WQ]
        Per-wheel work quantities (``W_*`` columns); written.
    acc : float64[N_ACC]
        Accelerations of the chassis and the wheels (``A_*`` slots) [m/s2, rad/s2]; written.
    """
    for i in range(4):
        kappa, alpha, fz, gamma = _wheel_state(state, t_axle, t_brake, car, relaxation_loads,
                                               relaxation_y, relaxation_x, i, wheels)
        mu = car[VP_MU]
        if mu == 1.0:
            fx, fy, mz = lookup(slip_ratios, slip_angles, loads, cambers, table[i], kappa, alpha,
                                fz, gamma)
        else:
            # similarity method: the curves stretched in slip by mu and scaled in force by mu,
            # which keeps the slip stiffnesses and scales the peaks (Pacejka 2012, sec. 4.3.2)
            fx, fy, mz = lookup(slip_ratios, slip_angles, loads, cambers, table[i], kappa / mu,
                                np.arctan(np.tan(alpha) / mu), fz, gamma)
            fx *= mu
            fy *= mu
            mz *= mu
        wheels[i, W_FX] = fx
        wheels[i, W_FY] = fy
        wheels[i, W_MZ] = mz
        wheels[i, W_DFXDOM] = 0.0  # explicit spin: the table's slip is a deflection state
    chassis_forces(state, car, wheels, acc)


@njit(cache=True)
def external_forces(state, t_axle, t_brake, car, relaxation_loads, relaxation_y, relaxation_x,
                    tyre_forces, spin_slope, wheels, acc):
    """As :func:`vehicle_forces`, with each wheel's tyre forces given.

    Parameters
    ----------
    state : float64[N_STATE]
        The car's state (``S_*`` slots; SI units, angles [rad]).
    t_axle : float
        Drive torque on the front axle [N m], split equally by the open differential.
    t_brake : float
        Total brake torque command [N m], split front/rear by ``car[VP_BFRONT]``.
    car : float64[N_VP]
        Packed vehicle parameters (``VP_*`` slots, :func:`vehicle.parameters.pack`).
    relaxation_loads : float64[n_fz]
        Load grid of the relaxation lengths [N].
    relaxation_y, relaxation_x : float64[4, n_fz]
        Each wheel's lateral and longitudinal relaxation lengths over it [m].
    tyre_forces : float64[4, 3]
        Fx, Fy [N] (wheel axes, ISO) and Mz [N m] of each wheel, forces of the road on the tyre.
    spin_slope : float64[4]
        ``dFx / d omega`` of each tyre [N s/rad] over the coming step, for the linearly implicit
        spin update of :func:`~vehicle.kernels.chassis.advance` (0: explicit).
    wheels : float64[4, N_WQ]
        Per-wheel work quantities (``W_*`` columns); written.
    acc : float64[N_ACC]
        Accelerations of the chassis and the wheels (``A_*`` slots) [m/s2, rad/s2]; written.

    The deflection states and the slip they give (``W_ALPHA``, ``W_KAPPA``) are kept: they are
    what the table would read, recorded for comparison; they do not act on the car.
    """
    for i in range(4):
        _wheel_state(state, t_axle, t_brake, car, relaxation_loads, relaxation_y, relaxation_x, i,
                     wheels)
        wheels[i, W_FX] = tyre_forces[i, 0]
        wheels[i, W_FY] = tyre_forces[i, 1]
        wheels[i, W_MZ] = tyre_forces[i, 2]
        wheels[i, W_DFXDOM] = spin_slope[i]
    chassis_forces(state, car, wheels, acc)


@njit(cache=True)
def chassis_forces(state, car, wheels, acc):
    """Body-frame tyre forces and the chassis and suspension accelerations of one state.

    Reads each wheel's ``W_FX``, ``W_FY``, ``W_MZ``, ``W_FZ``, ``W_DELTA`` from ``wheels``; writes
    ``W_FXB``, ``W_FYB`` and ``acc``.

    Parameters
    ----------
    state : float64[N_STATE]
        The car's state (``S_*`` slots; SI units, angles [rad]).
    car : float64[N_VP]
        Packed vehicle parameters (``VP_*`` slots, :func:`vehicle.parameters.pack`).
    wheels : float64[4, N_WQ]
        Per-wheel work quantities (``W_*`` columns); written.
    acc : float64[N_ACC]
        Accelerations of the chassis and the wheels (``A_*`` slots) [m/s2, rad/s2]; written.
    """
    sum_fx = 0.0
    sum_fy = 0.0
    sum_mz = 0.0
    for i in range(4):
        x, y, _, _ = _wheel_geometry(car, i)
        c = np.cos(wheels[i, W_DELTA])
        s = np.sin(wheels[i, W_DELTA])
        fx = wheels[i, W_FX]
        fy = wheels[i, W_FY]
        wheels[i, W_FXB] = fx * c - fy * s
        wheels[i, W_FYB] = fx * s + fy * c
        sum_fx += wheels[i, W_FXB]
        sum_fy += wheels[i, W_FYB]
        sum_mz += wheels[i, W_MZ] + x * wheels[i, W_FYB] - y * wheels[i, W_FXB]
    drag = 0.5 * car[VP_RHO] * car[VP_CDA] * state[S_U] * abs(state[S_U])
    ax = (sum_fx - drag) / car[VP_M]
    ay = sum_fy / car[VP_M]
    # ax, ay: what an accelerometer reads (specific force: the tyres' and the air's forces);
    # the road's grade and bank add gravity's component along it to the motion, which the
    # accelerometer then reads as the difference with the velocities' rates
    acc[A_AX] = ax
    acc[A_AY] = ay
    acc[A_UD] = ax - car[VP_G] * np.sin(car[VP_GRADE]) + state[S_V] * state[S_R]
    acc[A_VD] = ay + car[VP_G] * np.sin(car[VP_BANK]) - state[S_U] * state[S_R]
    acc[A_RD] = sum_mz / car[VP_IZZ]
    # suspension: springs, dampers, anti-roll bars, roll-centre (jacking) forces on the body
    heave = 0.0
    roll = 0.0
    pitch = 0.0
    sum_fxp = 0.0
    sum_fyp = 0.0
    m_u_total = 2.0 * (car[VP_MUF] + car[VP_MUR])
    wheelbase = car[VP_A] + car[VP_B]
    for axle in range(2):
        i_l = 2 * axle
        front = axle == 0
        x, y_l, _, _ = _wheel_geometry(car, i_l)
        k = car[VP_KF] if front else car[VP_KR]
        cdamp = car[VP_CF] if front else car[VP_CR]
        kbar = car[VP_KBF] if front else car[VP_KBR]
        hrc = car[VP_HRCF] if front else car[VP_HRCR]
        m_u = car[VP_MUF] if front else car[VP_MUR]
        comp_l = state[S_ZW + i_l] - (state[S_Z] + y_l * state[S_PHI] - x * state[S_TH])
        comp_r = state[S_ZW + i_l + 1] - (state[S_Z] - y_l * state[S_PHI] - x * state[S_TH])
        bar = kbar * (comp_l - comp_r)
        for j in range(2):
            i = i_l + j
            y = y_l if j == 0 else -y_l
            comp = comp_l if j == 0 else comp_r
            rate = state[S_ZWD + i] - (state[S_W] + y * state[S_P] - x * state[S_Q])
            fyp = wheels[i, W_FYB] - m_u * ay
            fxp = wheels[i, W_FXB] - m_u * ax
            fv = k * comp + cdamp * rate + (bar if j == 0 else -bar) - fyp * hrc / y
            heave += fv
            roll += y * fv
            pitch -= x * fv
            sum_fxp += fxp
            sum_fyp += fyp
            # unsprung inertia couples go straight to the tyres (``direct``: load gained)
            direct = -m_u * ay * car[VP_RL] / y
            direct += (-1.0 if front else 1.0) * m_u_total * ax * car[VP_RL] / (2.0 * wheelbase)
            acc[A_ZWDD + i] = (wheels[i, W_FZ] - car[VP_FZ0 + i] - fv - direct) / m_u
    # downforce presses the body at the axles, carried by the springs to the tyres
    dynamic_pressure = 0.5 * car[VP_RHO] * state[S_U] * state[S_U]
    down_front = dynamic_pressure * car[VP_LIFT_F]
    down_rear = dynamic_pressure * car[VP_LIFT_R]
    heave -= down_front + down_rear
    pitch += car[VP_A] * down_front - car[VP_B] * down_rear
    h_arm = car[VP_HS] - car[VP_HRA]
    acc[A_ZDD] = heave / car[VP_MS]
    acc[A_PDD] = (roll + car[VP_HS] * sum_fyp + car[VP_MS] * car[VP_G] * h_arm * state[S_PHI]) \
        / car[VP_IXX]
    acc[A_QDD] = (pitch - car[VP_HS] * sum_fxp) / car[VP_IYY]


@njit(cache=True)
def advance(state, wheels, acc, car, dt):
    """Semi-implicit Euler step of the mechanical and tyre states (in place).

    The wheel spin is linearly implicit in the tyre's longitudinal force: with
    ``S = dFx/d omega`` (``W_DFXDOM``) the spin sees the inertia ``I + dt r_l S``, the force the
    tyre will add over the step as the spin changes (0 for the table tyre: explicit).

    Parameters
    ----------
    state : float64[N_STATE]
        The car's state (``S_*`` slots; SI units, angles [rad]).
    wheels : float64[4, N_WQ]
        Per-wheel work quantities (``W_*`` columns); written.
    acc : float64[N_ACC]
        Accelerations of the chassis and the wheels (``A_*`` slots) [m/s2, rad/s2]; written.
    car : float64[N_VP]
        Packed vehicle parameters (``VP_*`` slots, :func:`vehicle.parameters.pack`).
    dt : float
        Step [s].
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
        inertia = (car[VP_IWF] if front else car[VP_IWR]) + dt * car[VP_RL] * wheels[i, W_DFXDOM]
        om = state[S_OM + i] + dt * (wheels[i, W_TDRIVE] - wheels[i, W_FX] * car[VP_RL]) / inertia
        resist = wheels[i, W_TBRAKE] + car[VP_FR] * (1.0 + car[VP_RR_SPEED]
                                                     * abs(wheels[i, W_VXW])) \
            * wheels[i, W_FZ] * car[VP_RL]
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
        x, y, _, _ = _wheel_geometry(car, i)
        vxw, vyw = _contact_velocity(state, x, y, wheels[i, W_DELTA])
        slip_x = vxw - state[S_OM + i] * rolling_radius(car, state[S_OM + i])
        state[S_XIX + i] = deflection_update(state[S_XIX + i], slip_x, vxw, wheels[i, W_SIGX], dt)
        state[S_XIY + i] = deflection_update(state[S_XIY + i], vyw, vxw, wheels[i, W_SIGY], dt)


@njit(cache=True)
def runaway(state, acc):
    """True when the car's state is no longer finite or it has rolled over (0.5 rad).

    Parameters
    ----------
    state : float64[N_STATE]
        The car's state (``S_*`` slots; SI units, angles [rad]).
    acc : float64[N_ACC]
        Accelerations of the chassis and the wheels (``A_*`` slots) [m/s2, rad/s2]; written.
    """
    return not (np.isfinite(state[S_U]) and np.isfinite(state[S_R])
                and np.isfinite(state[S_PHI]) and np.isfinite(acc[A_RD])
                and abs(state[S_PHI]) < 0.5)
