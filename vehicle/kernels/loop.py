"""numba kernels of the vehicle's time loop: driver, actuators, forces, the recorded row, the
checks and the step, for the whole run (:func:`simulate`) or one step at a time beside an
external tyre model (:func:`run_steps`).

Conventions: ISO 8855 (x forward, y left, z up); SI units. Twin: none of its own; the tests
drive the loop against the twins of its parts (``tests/reference/vehicle_numpy.py``) and the
physics (``tests/vehicle``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from vehicle.kernels.chassis import advance, external_forces, runaway, vehicle_forces, wheel_inputs
from vehicle.kernels.driver import actuators, driver, speed_target
from vehicle.kernels.layout import (
    A_AX,
    A_AY,
    C_AT,
    C_AX,
    C_AY,
    C_EPSI,
    C_EY,
    C_FCMD,
    C_HEAVE,
    C_OMEGA,
    C_PITCH,
    C_R,
    C_ROLL,
    C_S,
    C_SECTION,
    C_SPEED,
    C_STEER,
    C_T,
    C_VT,
    C_VX,
    C_VY,
    C_X,
    C_Y,
    C_YAW,
    CONTINUE,
    DP_HOLD_BRAKE,
    DP_LONG_LAG,
    DP_MAX_STEER,
    DP_PATH_LIMIT,
    DP_STEER_LAG,
    L_HOLD,
    L_OFFSET,
    L_ROWS,
    L_S,
    L_SEGMENT,
    L_T_STOP,
    LEFT_PATH,
    N_ACC,
    N_CHASSIS,
    N_HUB,
    N_LOOP,
    N_WHEEL_CH,
    N_WQ,
    NOT_FINITE,
    OK,
    R_BANK,
    R_GRADE,
    R_MU,
    S_DELTA,
    S_FCMD,
    S_IV,
    S_IY,
    S_OM,
    S_PHI,
    S_PSI,
    S_R,
    S_TH,
    S_U,
    S_V,
    S_X,
    S_Y,
    S_Z,
    TIMEOUT,
    VP_BANK,
    VP_GRADE,
    VP_MU,
    VP_STEER_COMP,
    VP_TBMAX,
    W_FY,
    WHEEL_CHANNELS,
)
from vehicle.kernels.table_tyre import locate


@njit(cache=True)
def simulate(state, car, driver_params, slip_ratios, slip_angles, loads, cambers, table,
             relaxation_loads, relaxation_y, relaxation_x, path_s, path_x, path_y, path_heading,
             path_curvature, target_v2, target_accel, path_section, road, understeer_ay,
             understeer_steer, dt, t_max, hold_time, every, record):
    """Drive the car along the path until it has stopped at the end and held for ``hold_time``.

    ``state`` is advanced in place; every ``every`` steps a row of ``record``
    (n_rows, N_RECORD) is filled.

    Parameters
    ----------
    state : float64[N_STATE]
        The car's state (``S_*`` slots; SI units, angles [rad]).
    car : float64[N_VP]
        Packed vehicle parameters (``VP_*`` slots, :func:`vehicle.parameters.pack`).
    driver_params : float64[N_DP]
        Packed driver parameters (``DP_*`` slots, :meth:`vehicle.driver.DriverParameters.pack`).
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
    path_s, path_x, path_y, path_heading : float64[n_path]
        The sampled path: arc length [m], position [m] and heading [rad] of its points.
    path_curvature : float64[n_path]
        Its curvature [1/m].
    target_v2 : float64[n_path]
        Square of the target speed at each point [m2/s2].
    target_accel : float64[n_path]
        Target acceleration at each point [m/s2].
    path_section : int64[n_path]
        Index of the track section of each point (rows of ``road``).
    road : float64[n_sections, N_ROAD]
        Grade, bank [rad] and friction factor [-] of each section (``R_*`` columns); the section
        under the car is written into ``car[VP_GRADE]``, ``car[VP_BANK]``, ``car[VP_MU]`` each step.
    understeer_ay, understeer_steer : float64[n]
        The car's steady understeer steer [rad] tabulated over lateral acceleration >= 0 [m/s2] (odd
        in it).
    dt : float
        Step [s].
    t_max : float
        Longest simulated time [s].
    hold_time : float
        How long the car is held at rest at the end [s].
    every : int
        Record a row every this many steps.
    record : float64[n_rows, N_RECORD]
        Recorded rows (``C_*`` columns); written.

    Returns
    -------
    (int, int, float, float, float, float)
        Status (OK, NOT_FINITE, LEFT_PATH, TIMEOUT), rows written, time [s], arc length [m] and
        path offset [m] at the end, and the time the car came to rest at the end of the path
        (-1 if it did not) [s].
    """
    wheels = np.zeros((4, N_WQ))
    acc = np.zeros(N_ACC)
    loop = new_loop()
    n_steps = int(t_max / dt + 0.5)
    status, k = run_steps(0, n_steps + 1, state, car, driver_params, slip_ratios, slip_angles,
                          loads, cambers, table, relaxation_loads, relaxation_y, relaxation_x,
                          path_s, path_x, path_y, path_heading, path_curvature, target_v2,
                          target_accel, path_section, road, understeer_ay, understeer_steer, dt,
                          hold_time, every, record, False, np.zeros((4, 3)), np.zeros(4), loop,
                          wheels, acc, np.zeros((4, N_HUB)))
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
def run_steps(k_start, k_end, state, car, driver_params, slip_ratios, slip_angles, loads, cambers,
              table, relaxation_loads, relaxation_y, relaxation_x, path_s, path_x, path_y,
              path_heading, path_curvature, target_v2, target_accel, path_section, road,
              understeer_ay, understeer_steer, dt, hold_time, every, record, external, tyre_forces,
              spin_slope, loop, wheels, acc, hub):
    """Steps ``k_start`` to ``k_end - 1`` of a run, each: driver, actuators, forces, the recorded
    row, checks, advance. :func:`simulate` runs them all at once; an external tyre model runs
    them one at a time (``k_end = k_start + 1``), giving its forces before each.

    Parameters
    ----------
    k_start, k_end : int
        Step indices; step ``k`` starts at ``t = k dt``.
    state, car, driver_params, slip_ratios, slip_angles, loads, cambers, table
        As :func:`simulate`.
    relaxation_loads, relaxation_y, relaxation_x, path_s, path_x, path_y, path_heading
        As :func:`simulate`.
    path_curvature, target_v2, target_accel, path_section, road, understeer_ay
        As :func:`simulate`.
    understeer_steer
        As :func:`simulate`.
    dt : float
        Step [s].
    hold_time : float
        How long the car is held at rest at the end [s].
    every : int
        Record a row every this many steps.
    record : float64[n_rows, N_RECORD]
        Recorded rows (``C_*`` columns); written.
    external : bool
        Tyre forces from ``tyre_forces`` and ``spin_slope``
        (:func:`~vehicle.kernels.chassis.external_forces`) instead of the table; ``hub`` is then
        filled with the wheels' inputs of the new state
        (:func:`~vehicle.kernels.chassis.wheel_inputs`).
    tyre_forces : float64[4, 3]
        Fx, Fy [N] (wheel axes, ISO) and Mz [N m] of each wheel, forces of the road on the tyre.
    spin_slope : float64[4]
        ``dFx / d omega`` of each tyre [N s/rad] over the coming step, for the linearly implicit
        spin update of :func:`~vehicle.kernels.chassis.advance` (0: explicit).
    loop : float64[N_LOOP]
        What the loop carries between steps (:func:`new_loop` at the start); updated.
    wheels : float64[4, N_WQ]
        Per-wheel work quantities (``W_*`` columns); written.
    acc : float64[N_ACC]
        Accelerations of the chassis and the wheels (``A_*`` slots) [m/s2, rad/s2]; written.
    hub : float64[4, N_HUB]
        Out: the wheels' inputs of an external tyre model (``H_*`` columns).

    ``wheels`` and ``acc`` hold the last step's quantities on return.

    Returns
    -------
    (int, int)
        ``CONTINUE`` or the status that ends the run (OK, NOT_FINITE, LEFT_PATH), and the last
        step taken; the arc length, path offset and stop time are in ``loop``.
    """
    s_end = path_s[path_s.shape[0] - 1]
    j = int(loop[L_SEGMENT])
    rows = int(loop[L_ROWS])
    hold = loop[L_HOLD] > 0.0
    t_stop = loop[L_T_STOP]
    status = CONTINUE
    k = k_start
    for k in range(k_start, k_end):
        t = k * dt
        steer_des, force_des, j, s, offset, e_psi, vt, at = driver(
            state, path_s, path_x, path_y, path_heading, path_curvature, target_v2, target_accel,
            understeer_ay, understeer_steer, driver_params, car, j)
        loop[L_S] = s
        loop[L_OFFSET] = offset
        here = path_section[j]
        car[VP_GRADE] = road[here, R_GRADE]
        car[VP_BANK] = road[here, R_BANK]
        car[VP_MU] = road[here, R_MU]
        if not hold and s >= s_end - 1.0 and abs(state[S_U]) < 0.05:
            hold = True
            t_stop = t
        om_front = 0.5 * (state[S_OM] + state[S_OM + 1])
        if hold:
            t_axle, t_brake, saturated = 0.0, driver_params[DP_HOLD_BRAKE] * car[VP_TBMAX], True
        else:
            t_axle, t_brake, saturated = actuators(state[S_FCMD], state[S_U], om_front, car)
        if external:
            external_forces(state, t_axle, t_brake, car, relaxation_loads, relaxation_y,
                            relaxation_x, tyre_forces, spin_slope, wheels, acc)
        else:
            vehicle_forces(state, t_axle, t_brake, car, slip_ratios, slip_angles, loads, cambers,
                           table, relaxation_loads, relaxation_y, relaxation_x, wheels, acc)
        if k % every == 0 and rows < record.shape[0]:
            vt_here, at_here = speed_target(path_s, target_v2, target_accel, s)
            _record(record[rows], t, state, wheels, acc, s, offset, e_psi, vt_here, at_here,
                    path_section, path_s, car)
            rows += 1
        if runaway(state, acc):
            status = NOT_FINITE
            break
        if abs(offset) > driver_params[DP_PATH_LIMIT] and s < s_end:
            status = LEFT_PATH
            break
        if hold and t - t_stop >= hold_time:
            status = OK
            break
        advance(state, wheels, acc, car, dt)
        # steer compliance: the front lateral force turns the road wheels back against the
        # driver's steer (the recorded steer stays the driver's, see _record)
        lost = car[VP_STEER_COMP] * (wheels[0, W_FY] + wheels[1, W_FY])
        state[S_DELTA] += dt / driver_params[DP_STEER_LAG] * (steer_des - lost - state[S_DELTA])
        state[S_FCMD] += dt / driver_params[DP_LONG_LAG] * (force_des - state[S_FCMD])
        if not saturated:
            state[S_IV] += dt * (vt - state[S_U])
        if abs(steer_des) < driver_params[DP_MAX_STEER]:
            state[S_IY] += dt * offset
        if external:
            wheel_inputs(state, car, hub)
    loop[L_SEGMENT] = j
    loop[L_ROWS] = rows
    loop[L_HOLD] = 1.0 if hold else 0.0
    loop[L_T_STOP] = t_stop
    return status, k


@njit(cache=True)
def _record(row, t, state, wheels, acc, s, offset, e_psi, vt, at, path_section, path_s, car):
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
    row[C_STEER] = state[S_DELTA] + car[VP_STEER_COMP] * (wheels[0, W_FY] + wheels[1, W_FY])
    row[C_ROLL] = state[S_PHI]
    row[C_PITCH] = state[S_TH]
    row[C_HEAVE] = state[S_Z]
    row[C_S] = s
    row[C_EY] = offset
    row[C_VT] = vt
    row[C_AT] = at
    row[C_FCMD] = state[S_FCMD]
    jj, _ = locate(path_s, s)
    row[C_SECTION] = path_section[jj]
    row[C_EPSI] = e_psi
    for i in range(4):
        for c in range(N_WHEEL_CH):
            row[N_CHASSIS + i * N_WHEEL_CH + c] = wheels[i, WHEEL_CHANNELS[c]]
        row[C_OMEGA + i] = state[S_OM + i]
