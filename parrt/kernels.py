"""numba kernels of the tyre: friction, wear, the brush layer and the structural step.

Arrays and scalars in, arrays out; no Python objects. Each kernel has a pure-numpy twin in
``tests/reference/`` that the tests compare against. Honest IEEE arithmetic (no fastmath): the
sliding speed near stick is a difference of nearly equal numbers.

Conventions: ISO 8855 axes at the contact centre (x forward, y left, z up); forces are those of
the road on the tyre; SI units throughout.
"""

from __future__ import annotations

import numpy as np
from numba import njit

LN10 = np.log(10.0)
_PRESSURE_FLOOR = 1.0  # Pa: keeps Savkoor's (p/p0)**-k finite at the very edge of the patch

# indices of the per-step totals returned by brush_layer_step
TOTAL_FX, TOTAL_FY, TOTAL_MZ, TOTAL_FZ, TOTAL_MX = 0, 1, 2, 3, 4
TOTAL_FRICTION_POWER, TOTAL_DAMPING_POWER, TOTAL_EXIT_ENERGY = 5, 6, 7
TOTAL_WEAR_MASS, TOTAL_SLIDING, TOTAL_CONTACT, TOTAL_INPUT_POWER = 8, 9, 10, 11
TOTAL_NUMERICAL_POWER = 12
N_TOTALS = 13


@njit(cache=True)
def pressure_factor(code, params, pressure):
    """The pressure-dependent factor of a friction law (computed once per brush and step).

    Savkoor: ``(p/p_0)**-k_p``; Huemer: its numerator ``alpha p**(n-1) + beta`` (p in N/mm2);
    Coulomb and none: 1.
    """
    if code == 1:
        return (max(pressure, _PRESSURE_FLOOR) / params[4]) ** (-params[5])
    if code == 2:
        return params[5] * (max(pressure, _PRESSURE_FLOOR) * 1e-6) ** (params[3] - 1.0) + params[6]
    return 1.0


@njit(cache=True)
def speed_coefficient(code, params, factor, speed):
    """Sliding friction coefficient and its derivative in speed, given the pressure factor.

    Parameters
    ----------
    code : int
        Friction law (0 none, 1 savkoor, 2 huemer, 3 coulomb).
    params : float64[:]
        Law parameters as packed by :meth:`parrt.laws.Law.pack` [SI; Huemer in paper units].
    factor : float
        :func:`pressure_factor` at the brush's pressure.
    speed : float
        Sliding speed, > 0 [m/s].

    Returns
    -------
    (float, float)
        ``mu_d`` [-] and ``d mu_d / d speed`` [s/m].
    """
    if code == 1:
        h2 = params[3] * params[3]
        log_ratio = np.log(speed / params[2]) / LN10
        bell = np.exp(-h2 * log_ratio * log_ratio)
        span = params[1] - params[0]
        mu = factor * (params[0] + span * bell)
        dmu = factor * span * bell * (-2.0 * h2 * log_ratio) / (speed * LN10)
        return mu, dmu
    if code == 2:
        v_paper = speed * 1e3
        b, c, m = params[1], params[2], params[4]
        t1 = v_paper ** (-1.0 / m)
        t2 = t1 * t1
        denominator = params[0] + b * t1 + c * t2
        d_den = -(b * t1 + 2.0 * c * t2) / (m * v_paper)
        return factor / denominator, -factor * d_den / (denominator * denominator) * 1e3
    if code == 3:
        return params[1], 0.0
    return 0.0, 0.0


@njit(cache=True)
def friction_coefficient(code, params, pressure, speed):
    """Sliding friction coefficient ``mu_d(p, v)`` and its derivative in speed.

    Parameters
    ----------
    code : int
        Friction law (0 none, 1 savkoor, 2 huemer, 3 coulomb).
    params : float64[:]
        Packed law parameters.
    pressure : float
        Local contact pressure on the rubber [Pa].
    speed : float
        Sliding speed, > 0 [m/s].
    """
    return speed_coefficient(code, params, pressure_factor(code, params, pressure), speed)


@njit(cache=True)
def static_coefficient(code, params, factor):
    """Static friction coefficient given the pressure factor: ``mu_d`` at ``v -> 0+``."""
    if code == 1:
        return factor * params[0]
    if code == 3:
        return params[0]
    return 0.0


@njit(cache=True)
def static_friction(code, params, pressure):
    """Static friction coefficient ``mu_s(p)``: the limit of ``mu_d`` at vanishing speed [-]."""
    return static_coefficient(code, params, pressure_factor(code, params, pressure))


@njit(cache=True)
def sliding_speed(code, params, factor, normal_force, admittance, drive):
    """Solve ``admittance * s + mu_d(p, s) * normal_force = drive`` for the sliding speed s.

    Newton in ``z = ln s`` (rubber friction laws are smooth in the logarithm of speed) from the
    speed the static coefficient alone would give, kept by bisection inside the bracket
    ``(s_hi e^-60, s_hi]`` with ``s_hi = drive/admittance``, which holds a root whenever the
    brush slides (``drive`` exceeds the static limit). Deterministic, so the numpy twin finds
    the same root.

    Parameters
    ----------
    factor : float
        :func:`pressure_factor` at the brush's pressure.

    Returns
    -------
    float
        Sliding speed [m/s].
    """
    if code == 3 or code == 0:
        mu, _ = speed_coefficient(code, params, factor, 1.0)
        return max((drive - mu * normal_force) / admittance, 0.0)
    hi = np.log(drive / admittance)
    lo = hi - 60.0
    z = hi - 1.0
    start = drive - static_coefficient(code, params, factor) * normal_force
    if start > 0.0:
        z = min(max(np.log(start / admittance), lo + 1.0), hi)
    for _ in range(100):
        s = np.exp(z)
        mu, dmu = speed_coefficient(code, params, factor, s)
        g = admittance * s + mu * normal_force - drive
        if g > 0.0:
            hi = z
        else:
            lo = z
        slope = (admittance + dmu * normal_force) * s
        z_new = z - g / slope if slope > 0.0 else lo - 1.0
        if not (lo < z_new < hi):
            z_new = 0.5 * (lo + hi)
        if abs(z_new - z) <= 1e-10:
            return np.exp(z_new)
        z = z_new
    return np.exp(z)


@njit(cache=True)
def wear_mass_increment(code, params, friction_power, normal_force, area, width, speed,
                        covered_rate, pass_energy, rho, dt):
    """Mass [kg] a brush loses in one step of length dt [s].

    Parameters
    ----------
    code : int
        0 none, 1 power_law (covered area = patch travel), 2 power_law_sliding (eq. 6 of 002
        read literally), 3 energy_rate, 4 energy_rate_evolution, 5 archard.
    friction_power : float
        Frictional power of the brush [W].
    normal_force, area, width : float
        Normal force [N], rubber area [m2] and rubber width [m] of the brush.
    speed : float
        Sliding speed [m/s].
    covered_rate : float
        Road length this brush covers per second of contact [m/s] (cell length x patch speed
        over the road / row contact length).
    pass_energy : float
        Frictional energy the brush has dissipated since it entered the patch [J].
    rho : float
        Tread density [kg/m3].
    """
    if code == 0 or friction_power <= 0.0:
        return 0.0
    power_density = friction_power / area
    if code == 1:
        return params[0] * power_density ** params[1] * width * covered_rate * dt
    if code == 2:
        return params[0] * power_density ** params[1] * width * speed * dt
    if code == 3:
        return rho * area * params[0] * power_density ** params[1] * dt
    if code == 4:
        factor = np.tanh(pass_energy / area * 0.5 * np.log((2.0 - params[3]) / params[3])
                         / params[2])
        return rho * area * params[0] * power_density ** params[1] * factor * dt
    if code == 5:
        return rho * params[0] * normal_force * speed * dt
    return 0.0


# layout of the per-brush kinematic state (last axis of ``kinematics``)
UX, UY, VX, VY = 0, 1, 2, 3
N_KINEMATICS = 4
# contact flags
OUT, IN = 0, 1


@njit(cache=True)
def brush_layer_step(kinematics, flags, pass_energy, wear_mass, theta_index, x_position,
                     y_position, pressure_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
                     trail_edge, contact_length, mass, stiffness, damping, area, width, coupling,
                     slip_x, slip_y, yaw_rate, rolling_speed, travel_speed, dt, friction_code,
                     friction_params, wear_code, wear_params, rho, land_ratio, old, slot,
                     totals):
    """Advance every brush in the patch window by one step and sum the contact forces.

    Each brush tip (modal mass, shear spring and damper to its base, springs to its neighbours)
    is integrated by backward Euler, L-stable for these stiff, light, nearly critically damped
    elements; it dissipates ``K|du|^2/2 + m|dv|^2/2`` per step, first order in the step and
    reported as numerical power so the energy balance closes. Stick/slip is a return mapping on the friction disc: with the tip stuck the
    implicit update gives the force needed to stick; when that exceeds ``mu_s F_n`` the brush
    slides with ``mu_d(p, s) F_n`` opposite the sliding velocity, the speed ``s`` solving the same
    implicit update (:func:`sliding_speed`). Neighbour coupling is implicit in the brush's own
    deflection and explicit (Jacobi, start of step) in its neighbours'. A brush entering the
    patch starts undeformed with its tip moving with its base and is advanced only for the part
    of the step since it crossed the edge; a brush leaving releases its elastic and vibration
    energy (dissipated by its damper after exit) and starts anew.

    Parameters
    ----------
    kinematics : float64[n_theta, n_y, N_KINEMATICS]
        Tip displacement relative to the base [m] and tip velocity over the road [m/s]; updated.
    flags : int8[n_theta, n_y]
        OUT or IN the patch; updated.
    pass_energy, wear_mass : float64[n_theta, n_y]
        Frictional energy of the current pass [J] and accumulated lost mass [kg]; updated.
    theta_index : int64[n_w]
        Circumferential indices of the brushes in the window around the patch.
    x_position : float64[n_w]
        Their positions along the patch at the end of the step [m].
    y_position : float64[n_y]
        Lateral positions of the rows [m].
    pressure_grid : float64[n_x, n_y]
        Nominal contact pressure on the footprint grid [Pa].
    grid_x0, grid_dx : float
        First abscissa and spacing of the footprint grid [m].
    pressure_scale : float
        Multiplies the footprint pressure (current load over footprint load) [-].
    lead_edge, trail_edge, contact_length : float64[n_y]
        Front and rear ends and length of each row's contact [m].
    mass, stiffness, damping, area, width : float64[n_y]
        Per-row brush modal mass [kg], shear stiffness [N/m], damping [N s/m], rubber area [m2]
        and rubber width [m].
    coupling : float
        Neighbour stiffness as a fraction of the brush stiffness [-].
    slip_x, slip_y : float
        Velocity of the belt material at the contact centre over the road [m/s].
    yaw_rate : float
        Yaw rate of the belt in the patch (plate yaw rate plus camber spin) [rad/s].
    rolling_speed : float
        Speed of the belt through the patch (positive rolling forward) [m/s].
    travel_speed : float
        Speed of the patch over the road [m/s].
    dt : float
        Step [s].
    friction_code, wear_code : int
        Law codes; ``friction_params``, ``wear_params`` their packed parameters.
    rho, land_ratio : float
        Tread density [kg/m3]; rubber share of the nominal area [-].
    old : float64[n_w, n_y, 2]
        Work array (start-of-step deflections of the window).
    slot : int64[n_theta]
        Work array, all -1 on entry and on return.
    totals : float64[N_TOTALS]
        Out: Fx, Fy, Mz, Fz, Mx about the contact centre [N, N m], frictional power, damping
        power [W], energy released at exit [J], wear mass of the step [kg], sliding and contact
        counts, and the power the belt's motion puts into the brushes [W].
    """
    n_theta = kinematics.shape[0]
    n_y = kinematics.shape[1]
    n_w = theta_index.shape[0]
    n_x = pressure_grid.shape[0]
    coupled = coupling > 0.0
    if coupled:
        for w in range(n_w):
            i = theta_index[w]
            slot[i] = w
            for j in range(n_y):
                old[w, j, 0] = kinematics[i, j, UX]
                old[w, j, 1] = kinematics[i, j, UY]
    fx = 0.0
    fy = 0.0
    mz = 0.0
    fz = 0.0
    mx = 0.0
    friction_power = 0.0
    damping_power = 0.0
    exit_energy = 0.0
    lost = 0.0
    sliding = 0.0
    contact = 0.0
    input_power = 0.0
    numerical = 0.0
    for w in range(n_w):
        i = theta_index[w]
        x = x_position[w]
        position = (x - grid_x0) / grid_dx
        k_low = int(np.floor(position))
        frac = position - k_low
        inside = 0 <= k_low < n_x - 1
        for j in range(n_y):
            nominal = 0.0
            if inside:
                nominal = pressure_scale * ((1.0 - frac) * pressure_grid[k_low, j]
                                            + frac * pressure_grid[k_low + 1, j])
            y = y_position[j]
            base_x = slip_x - yaw_rate * y
            base_y = slip_y + yaw_rate * x
            k = stiffness[j]
            flag = flags[i, j]
            if nominal <= 0.0:
                if flag != OUT:
                    # the released tip rings down on its own damper after exit
                    ux = kinematics[i, j, UX]
                    uy = kinematics[i, j, UY]
                    rx = kinematics[i, j, VX] - base_x
                    ry = kinematics[i, j, VY] - base_y
                    exit_energy += 0.5 * k * (ux * ux + uy * uy) + 0.5 * mass[j] * (
                        rx * rx + ry * ry)
                    for q in range(N_KINEMATICS):
                        kinematics[i, j, q] = 0.0
                    pass_energy[i, j] = 0.0
                    flags[i, j] = OUT
                continue
            normal_force = nominal * area[j] / land_ratio
            k_n = coupling * k
            sum_x = 0.0
            sum_y = 0.0
            n_neighbours = 0
            if coupled:
                n_neighbours = 2
                if j > 0:
                    n_neighbours += 1
                    sum_x += old[w, j - 1, 0]
                    sum_y += old[w, j - 1, 1]
                if j < n_y - 1:
                    n_neighbours += 1
                    sum_x += old[w, j + 1, 0]
                    sum_y += old[w, j + 1, 1]
                for ii in ((i + n_theta - 1) % n_theta, (i + 1) % n_theta):
                    ww = slot[ii]
                    if ww >= 0:
                        sum_x += old[ww, j, 0]
                        sum_y += old[ww, j, 1]
            k_total = k + n_neighbours * k_n
            u_x = kinematics[i, j, UX]
            u_y = kinematics[i, j, UY]
            v_x = kinematics[i, j, VX]
            v_y = kinematics[i, j, VY]
            h = dt
            if flag == OUT:
                # entered during this step: only the time since it crossed the edge counts
                if rolling_speed > 0.0:
                    h = min(dt, max((lead_edge[j] - x) / rolling_speed, 0.0))
                elif rolling_speed < 0.0:
                    h = min(dt, max((trail_edge[j] - x) / rolling_speed, 0.0))
                h = max(h, 1e-3 * dt)
                u_x = 0.0
                u_y = 0.0
                v_x = base_x
                v_y = base_y
                pass_energy[i, j] = 0.0
            m_h = mass[j] / h
            viscous = k_total * h + damping[j]
            admittance = m_h + viscous
            drive_x = m_h * v_x - k_total * u_x + k_n * sum_x + viscous * base_x
            drive_y = m_h * v_y - k_total * u_y + k_n * sum_y + viscous * base_y
            drive = np.sqrt(drive_x * drive_x + drive_y * drive_y)
            factor = pressure_factor(friction_code, friction_params, nominal / land_ratio)
            limit = static_coefficient(friction_code, friction_params, factor) * normal_force
            if drive <= limit:
                new_vx = 0.0
                new_vy = 0.0
                force_x = -drive_x
                force_y = -drive_y
                speed = 0.0
                power = 0.0
            else:
                speed = sliding_speed(friction_code, friction_params, factor, normal_force,
                                      admittance, drive)
                if speed > 0.0:
                    mu, _ = speed_coefficient(friction_code, friction_params, factor, speed)
                else:
                    mu = static_coefficient(friction_code, friction_params, factor)
                new_vx = speed * drive_x / drive
                new_vy = speed * drive_y / drive
                force_x = -mu * normal_force * drive_x / drive
                force_y = -mu * normal_force * drive_y / drive
                power = mu * normal_force * speed
                sliding += 1.0
            rate_x = new_vx - base_x
            rate_y = new_vy - base_y
            # what backward Euler dissipates on this brush in this step (energy bookkeeping)
            numerical += 0.5 * k_total * h * h * (rate_x * rate_x + rate_y * rate_y) + 0.5 * mass[
                j] * ((new_vx - v_x) ** 2 + (new_vy - v_y) ** 2)
            kinematics[i, j, UX] = u_x + h * rate_x
            kinematics[i, j, UY] = u_y + h * rate_y
            kinematics[i, j, VX] = new_vx
            kinematics[i, j, VY] = new_vy
            flags[i, j] = IN
            pass_energy[i, j] += power * h
            covered = 0.0
            if contact_length[j] > 0.0:
                covered = (area[j] / width[j]) * travel_speed / contact_length[j]
            dm = wear_mass_increment(wear_code, wear_params, power, normal_force, area[j],
                                     width[j], speed, covered, pass_energy[i, j], rho, h)
            wear_mass[i, j] += dm
            share = h / dt  # a brush that entered mid-step acts for part of it
            fx += force_x * share
            fy += force_y * share
            mz += (x * force_y - y * force_x) * share
            fz += normal_force * share
            mx += y * normal_force * share
            friction_power += power * share
            damping_power += damping[j] * (rate_x * rate_x + rate_y * rate_y) * share
            input_power -= (force_x * base_x + force_y * base_y) * share
            lost += dm
            contact += 1.0
    if coupled:
        for w in range(n_w):
            slot[theta_index[w]] = -1
    totals[TOTAL_FX] = fx
    totals[TOTAL_FY] = fy
    totals[TOTAL_MZ] = mz
    totals[TOTAL_FZ] = fz
    totals[TOTAL_MX] = mx
    totals[TOTAL_FRICTION_POWER] = friction_power
    totals[TOTAL_DAMPING_POWER] = damping_power
    totals[TOTAL_EXIT_ENERGY] = exit_energy
    totals[TOTAL_WEAR_MASS] = lost
    totals[TOTAL_SLIDING] = sliding
    totals[TOTAL_CONTACT] = contact
    totals[TOTAL_INPUT_POWER] = input_power
    totals[TOTAL_NUMERICAL_POWER] = numerical / dt


@njit(cache=True)
def newmark_step(displacement, velocity, acceleration, force, mass_matrix, damping_matrix,
                 effective_inverse, dt):
    """One trapezoidal (Newmark average-acceleration) step of M a + C v + K q = f.

    Unconditionally stable and energy-conserving for the undamped linear system.

    Parameters
    ----------
    displacement, velocity, acceleration : float64[n]
        State at the start of the step; overwritten with the state at its end.
    force : float64[n]
        Generalised force at the end of the step.
    mass_matrix, damping_matrix : float64[n, n]
        M and C (C may hold skew gyroscopic terms).
    effective_inverse : float64[n, n]
        Inverse of ``K + 2 C / dt + 4 M / dt**2``.
    dt : float
        Step [s].
    """
    n = displacement.shape[0]
    c1 = 4.0 / (dt * dt)
    c2 = 4.0 / dt
    c3 = 2.0 / dt
    rhs = force.copy()
    for r in range(n):
        acc = 0.0
        for c in range(n):
            acc += mass_matrix[r, c] * (c1 * displacement[c] + c2 * velocity[c]
                                        + acceleration[c])
            acc += damping_matrix[r, c] * (c3 * displacement[c] + velocity[c])
        rhs[r] += acc
    new = np.zeros(n)
    for r in range(n):
        acc = 0.0
        for c in range(n):
            acc += effective_inverse[r, c] * rhs[c]
        new[r] = acc
    for r in range(n):
        delta = new[r] - displacement[r]
        new_velocity = c3 * delta - velocity[r]
        acceleration[r] = c1 * delta - c2 * velocity[r] - acceleration[r]
        velocity[r] = new_velocity
        displacement[r] = new[r]


# structural degrees of freedom, relative to the hub (ring) and in the hub frame (plate)
RING_X, RING_Y, RING_Z, RING_CAMBER, RING_TORSION, RING_YAW = 0, 1, 2, 3, 4, 5
PLATE_X, PLATE_Y, PLATE_YAW = 6, 7, 8
N_STRUCTURE = 9


@njit(cache=True)
def advance_tyre(n_steps, dt, rotation, kinematics, flags, pass_energy, wear_mass, y_position, pressure_grid, grid_x0, grid_dx, pressure_scale,
                 lead_edge, trail_edge, contact_length, mass, stiffness, damping, area, width,
                 coupling, friction_code, friction_params, wear_code, wear_params, rho,
                 land_ratio, window_half_length, rolling_radius, hub_vx, hub_vy, hub_spin,
                 camber, rigid, displacement, velocity, acceleration, mass_matrix,
                 damping_matrix, effective_inverse, totals_record, state_record):
    """Advance the tyre on imposed hub motion by ``n_steps`` steps of ``dt``.

    The brush layer is stepped first with the plate velocity of the previous step, then the
    structure (ring and plate, :func:`newmark_step`) with the contact forces just found
    (staggered coupling; stable while the steps resolve the plate-brush frequency).

    Parameters
    ----------
    rotation : float64[1]
        Spin angle of the belt [rad]; updated.
    window_half_length : float
        Brushes with ``|x|`` below this are examined for contact [m].
    rolling_radius : float
        Effective rolling radius [m]: belt speed through the patch is spin x this.
    hub_vx, hub_vy : float
        Hub velocity over the road in the wheel frame [m/s].
    hub_spin : float
        Wheel (rim) spin rate [rad/s], positive rolling forward.
    camber : float
        Inclination of the ring to the road [rad]; its spin component adds yaw rate.
    rigid : bool
        Frozen structure: the plate keeps the yaw in ``displacement`` and does not move (all
        zeros: a rigid carcass).
    displacement, velocity, acceleration : float64[N_STRUCTURE]
        Structural state; updated.
    totals_record : float64[n_steps, N_TOTALS]
        Out: the brush totals of each step.
    state_record : float64[n_steps, N_STRUCTURE]
        Out: the structural displacements after each step.

    Other parameters are those of :func:`brush_layer_step` and :func:`newmark_step`.
    """
    n_theta = kinematics.shape[0]
    n_y = kinematics.shape[1]
    pitch_angle = 2.0 * np.pi / n_theta
    half_count = int(np.ceil(window_half_length / (rolling_radius * pitch_angle))) + 1
    n_w = 2 * half_count + 1
    theta_index = np.zeros(n_w, dtype=np.int64)
    x_position = np.zeros(n_w)
    old = np.zeros((n_w, n_y, 2))
    totals = np.zeros(N_TOTALS)
    slot = np.full(n_theta, -1, dtype=np.int64)
    force = np.zeros(N_STRUCTURE)
    for step in range(n_steps):
        ring_spin = hub_spin + (0.0 if rigid else velocity[RING_TORSION])
        rotation[0] += ring_spin * dt
        centre = int(np.floor(rotation[0] / pitch_angle + 0.5))
        for w in range(n_w):
            index = centre - half_count + w
            theta_index[w] = index % n_theta
            # material brush i sits at angle i*pitch; rolling forward carries it rearwards
            x_position[w] = rolling_radius * (index * pitch_angle - rotation[0])
        if rigid:
            # frozen structure: the plate keeps its given yaw and does not move
            plate_yaw = displacement[PLATE_YAW]
            plate_vx = 0.0
            plate_vy = 0.0
            plate_yaw_rate = 0.0
        else:
            plate_yaw = displacement[PLATE_YAW]
            plate_vx = velocity[PLATE_X]
            plate_vy = velocity[PLATE_Y]
            plate_yaw_rate = velocity[PLATE_YAW]
        cos_yaw = np.cos(plate_yaw)
        sin_yaw = np.sin(plate_yaw)
        road_x = hub_vx * cos_yaw + hub_vy * sin_yaw
        road_y = -hub_vx * sin_yaw + hub_vy * cos_yaw
        rolling_speed = ring_spin * rolling_radius
        slip_x = road_x + plate_vx - rolling_speed
        slip_y = road_y + plate_vy
        yaw_rate = plate_yaw_rate + hub_spin * np.sin(camber)
        travel = np.sqrt(hub_vx * hub_vx + hub_vy * hub_vy)
        brush_layer_step(
            kinematics, flags, pass_energy, wear_mass, theta_index, x_position, y_position,
            pressure_grid, grid_x0, grid_dx, pressure_scale, lead_edge, trail_edge,
            contact_length, mass, stiffness, damping, area, width, coupling, slip_x, slip_y,
            yaw_rate, rolling_speed, travel, dt, friction_code, friction_params, wear_code,
            wear_params, rho, land_ratio, old, slot, totals)
        for t in range(N_TOTALS):
            totals_record[step, t] = totals[t]
        if not rigid:
            for r in range(N_STRUCTURE):
                force[r] = 0.0
            force[PLATE_X] = totals[TOTAL_FX]
            force[PLATE_Y] = totals[TOTAL_FY]
            force[PLATE_YAW] = totals[TOTAL_MZ]
            force[RING_Z] = totals[TOTAL_FZ]
            force[RING_CAMBER] = totals[TOTAL_MX]
            newmark_step(displacement, velocity, acceleration, force, mass_matrix,
                         damping_matrix, effective_inverse, dt)
            for r in range(N_STRUCTURE):
                state_record[step, r] = displacement[r]
