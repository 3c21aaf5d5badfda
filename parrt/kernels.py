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
N_TOTALS = 12


@njit(cache=True)
def friction_coefficient(code, params, pressure, speed):
    """Sliding friction coefficient and its derivative in speed.

    Parameters
    ----------
    code : int
        Friction law (0 none, 1 savkoor, 2 huemer, 3 coulomb).
    params : float64[:]
        Law parameters as packed by :meth:`parrt.laws.Law.pack` [SI; Huemer in paper units].
    pressure : float
        Local contact pressure on the rubber [Pa].
    speed : float
        Sliding speed, > 0 [m/s].

    Returns
    -------
    (float, float)
        ``mu_d`` [-] and ``d mu_d / d speed`` [s/m].
    """
    if code == 1:
        p = max(pressure, _PRESSURE_FLOOR)
        scale = (p / params[4]) ** (-params[5])
        h2 = params[3] * params[3]
        log_ratio = np.log(speed / params[2]) / LN10
        bell = np.exp(-h2 * log_ratio * log_ratio)
        span = params[1] - params[0]
        mu = scale * (params[0] + span * bell)
        dmu = scale * span * bell * (-2.0 * h2 * log_ratio) / (speed * LN10)
        return mu, dmu
    if code == 2:
        p_paper = max(pressure, _PRESSURE_FLOOR) * 1e-6
        v_paper = speed * 1e3
        a, b, c, n, m, alpha, beta = (params[0], params[1], params[2], params[3], params[4],
                                      params[5], params[6])
        numerator = alpha * p_paper ** (n - 1.0) + beta
        t1 = v_paper ** (-1.0 / m)
        t2 = t1 * t1
        denominator = a + b * t1 + c * t2
        d_den = -(b * t1 + 2.0 * c * t2) / (m * v_paper)
        return numerator / denominator, -numerator * d_den / (denominator * denominator) * 1e3
    if code == 3:
        return params[1], 0.0
    return 0.0, 0.0


@njit(cache=True)
def static_friction(code, params, pressure):
    """Static friction coefficient ``mu_s(p)``: the limit of ``mu_d`` at vanishing speed [-]."""
    if code == 1:
        p = max(pressure, _PRESSURE_FLOOR)
        return (p / params[4]) ** (-params[5]) * params[0]
    if code == 3:
        return params[0]
    return 0.0


@njit(cache=True)
def sliding_speed(code, params, pressure, normal_force, admittance, drive):
    """Solve ``admittance * s + mu_d(p, s) * normal_force = drive`` for the sliding speed s.

    Safeguarded Newton on the bracket ``(0, drive/admittance]``, which always holds a root when
    the brush slides (``drive`` exceeds the static limit). The iteration is deterministic so the
    numpy twin finds the same root.

    Returns
    -------
    float
        Sliding speed [m/s].
    """
    if code == 3 or code == 0:
        mu, _ = friction_coefficient(code, params, pressure, 1.0)
        return max((drive - mu * normal_force) / admittance, 0.0)
    lo = 0.0
    hi = drive / admittance
    s = 0.5 * hi
    for _ in range(100):
        mu, dmu = friction_coefficient(code, params, pressure, s)
        g = admittance * s + mu * normal_force - drive
        if g > 0.0:
            hi = s
        else:
            lo = s
        slope = admittance + dmu * normal_force
        s_new = s - g / slope if slope > 0.0 else -1.0
        if not (lo < s_new < hi):
            s_new = 0.5 * (lo + hi)
        if abs(s_new - s) <= 1e-15 * (drive / admittance):
            return s_new
        s = s_new
    return s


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


@njit(cache=True)
def brush_layer_step(deflection, tip_velocity, pass_energy, in_contact, wear_mass,
                     theta_index, x_position, y_position, pressure_grid, grid_x0, grid_dx,
                     pressure_scale, lead_edge, trail_edge, contact_length,
                     mass, stiffness, damping, area, width, coupling,
                     slip_x, slip_y, yaw_rate, rolling_speed, travel_speed, dt,
                     friction_code, friction_params, wear_code, wear_params, rho,
                     land_ratio, brush_force, brush_power):
    """Advance every brush in the patch window by one step and sum the contact forces.

    Stick/slip is a return mapping on the friction disc: backward Euler on the tip's momentum
    with the tip stuck gives the force needed to stick; when it exceeds ``mu_s F_n`` the brush
    slides with ``mu_d(p, s) F_n`` opposite the sliding velocity, the speed ``s`` solving the
    same implicit update. Neighbour coupling is implicit in the brush's own deflection and
    explicit (previous step, Jacobi) in its neighbours'. A brush entering the patch starts
    undeformed with its tip moving with its base, and is advanced only for the part of the step
    it spent in contact; a brush leaving releases its elastic energy and starts anew.

    Parameters
    ----------
    deflection, tip_velocity : float64[n_theta, n_y, 2]
        Tip displacement relative to its base [m] and tip velocity over the road [m/s]; updated.
    pass_energy, wear_mass : float64[n_theta, n_y]
        Frictional energy of the current pass [J] and accumulated lost mass [kg]; updated.
    in_contact : bool[n_theta, n_y]
        Whether each brush was in the patch at the previous step; updated.
    theta_index : int64[n_w]
        Circumferential indices of the brushes in the window around the patch.
    x_position : float64[n_w]
        Their longitudinal positions in the patch at the end of the step [m].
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
        Per-row brush mass [kg], shear stiffness [N/m], damping [N s/m], rubber area [m2] and
        rubber width [m].
    coupling : float
        Neighbour stiffness as a fraction of the brush stiffness [-].
    slip_x, slip_y : float
        Velocity of the contact centre's belt material over the road [m/s].
    yaw_rate : float
        Yaw rate of the belt in the patch (plate yaw rate plus camber spin) [rad/s].
    rolling_speed : float
        Speed of the belt through the patch (positive forward rolling) [m/s].
    travel_speed : float
        Speed of the patch over the road [m/s].
    dt : float
        Step [s].
    friction_code, wear_code : int
        Law codes; ``friction_params``, ``wear_params`` their packed parameters.
    rho, land_ratio : float
        Tread density [kg/m3]; rubber fraction of the nominal area [-].
    brush_force : float64[n_w, n_y, 2]
        Out: force of the road on each brush [N].
    brush_power : float64[n_w, n_y]
        Out: frictional power of each brush [W].

    Returns
    -------
    float64[N_TOTALS]
        Fx, Fy, Mz, Fz, Mx (about the contact centre), frictional power, damping power,
        elastic energy released at exit, wear mass of the step, sliding and contact counts,
        and the power the belt's motion puts into the brushes.
    """
    totals = np.zeros(N_TOTALS)
    n_theta = deflection.shape[0]
    n_y = deflection.shape[1]
    n_w = theta_index.shape[0]
    n_x = pressure_grid.shape[0]
    # Jacobi copy of the window's deflections, so neighbour coupling is independent of order
    old = np.zeros((n_w, n_y, 2))
    slot = np.full(n_theta, -1, dtype=np.int64)
    for w in range(n_w):
        i = theta_index[w]
        slot[i] = w
        for j in range(n_y):
            old[w, j, 0] = deflection[i, j, 0]
            old[w, j, 1] = deflection[i, j, 1]
    for w in range(n_w):
        i = theta_index[w]
        x = x_position[w]
        position = (x - grid_x0) / grid_dx
        k_low = int(np.floor(position))
        frac = position - k_low
        for j in range(n_y):
            brush_force[w, j, 0] = 0.0
            brush_force[w, j, 1] = 0.0
            brush_power[w, j] = 0.0
            nominal = 0.0
            if 0 <= k_low < n_x - 1:
                nominal = pressure_scale * ((1.0 - frac) * pressure_grid[k_low, j]
                                            + frac * pressure_grid[k_low + 1, j])
            normal_force = nominal * area[j] / land_ratio
            k = stiffness[j]
            if normal_force <= 0.0:
                if in_contact[i, j]:
                    ux = deflection[i, j, 0]
                    uy = deflection[i, j, 1]
                    totals[TOTAL_EXIT_ENERGY] += 0.5 * k * (ux * ux + uy * uy)
                    deflection[i, j, 0] = 0.0
                    deflection[i, j, 1] = 0.0
                    tip_velocity[i, j, 0] = 0.0
                    tip_velocity[i, j, 1] = 0.0
                    pass_energy[i, j] = 0.0
                    in_contact[i, j] = False
                continue
            y = y_position[j]
            base_x = slip_x - yaw_rate * y
            base_y = slip_y + yaw_rate * x
            k_n = coupling * k
            sum_x = 0.0
            sum_y = 0.0
            n_neighbours = 0
            for step in (-1, 1):
                jj = j + step
                if 0 <= jj < n_y:
                    n_neighbours += 1
                    sum_x += old[w, jj, 0]
                    sum_y += old[w, jj, 1]
                ii = (i + step) % n_theta
                n_neighbours += 1
                ww = slot[ii]
                if ww >= 0:
                    sum_x += old[ww, j, 0]
                    sum_y += old[ww, j, 1]
            k_total = k + n_neighbours * k_n
            if in_contact[i, j]:
                h = dt
                u_x = deflection[i, j, 0]
                u_y = deflection[i, j, 1]
                v_x = tip_velocity[i, j, 0]
                v_y = tip_velocity[i, j, 1]
            else:
                # entered during this step: only the time since the edge counts
                h = dt
                if rolling_speed > 0.0:
                    h = min(dt, max((lead_edge[j] - x) / rolling_speed, 0.0))
                elif rolling_speed < 0.0:
                    h = min(dt, max((trail_edge[j] - x) / rolling_speed, 0.0))
                if h <= 0.0:
                    h = 1e-3 * dt
                u_x = 0.0
                u_y = 0.0
                v_x = base_x
                v_y = base_y
                pass_energy[i, j] = 0.0
            m_h = mass[j] / h
            admittance = m_h + k_total * h + damping[j]
            drive_x = m_h * v_x - k_total * u_x + k_n * sum_x + (k_total * h + damping[j]) * base_x
            drive_y = m_h * v_y - k_total * u_y + k_n * sum_y + (k_total * h + damping[j]) * base_y
            drive = np.sqrt(drive_x * drive_x + drive_y * drive_y)
            local_pressure = nominal / land_ratio
            limit = static_friction(friction_code, friction_params, local_pressure) * normal_force
            if drive <= limit:
                new_vx = 0.0
                new_vy = 0.0
                force_x = -drive_x
                force_y = -drive_y
                speed = 0.0
                power = 0.0
            else:
                speed = sliding_speed(friction_code, friction_params, local_pressure,
                                      normal_force, admittance, drive)
                if speed > 0.0:
                    mu, _ = friction_coefficient(friction_code, friction_params, local_pressure,
                                                 speed)
                else:
                    mu = static_friction(friction_code, friction_params, local_pressure)
                new_vx = speed * drive_x / drive
                new_vy = speed * drive_y / drive
                force_x = -mu * normal_force * drive_x / drive
                force_y = -mu * normal_force * drive_y / drive
                power = mu * normal_force * speed
                totals[TOTAL_SLIDING] += 1.0
            rate_x = new_vx - base_x
            rate_y = new_vy - base_y
            deflection[i, j, 0] = u_x + h * rate_x
            deflection[i, j, 1] = u_y + h * rate_y
            tip_velocity[i, j, 0] = new_vx
            tip_velocity[i, j, 1] = new_vy
            in_contact[i, j] = True
            energy_before = pass_energy[i, j]
            pass_energy[i, j] = energy_before + power * h
            covered = 0.0
            if contact_length[j] > 0.0:
                covered = (area[j] / width[j]) * travel_speed / contact_length[j]
            dm = wear_mass_increment(wear_code, wear_params, power, normal_force, area[j],
                                     width[j], speed, covered, pass_energy[i, j], rho, h)
            wear_mass[i, j] += dm
            brush_force[w, j, 0] = force_x
            brush_force[w, j, 1] = force_y
            brush_power[w, j] = power
            scale = h / dt  # a brush that entered mid-step acts for part of it
            totals[TOTAL_FX] += force_x * scale
            totals[TOTAL_FY] += force_y * scale
            totals[TOTAL_MZ] += (x * force_y - y * force_x) * scale
            totals[TOTAL_FZ] += normal_force * scale
            totals[TOTAL_MX] += y * normal_force * scale
            totals[TOTAL_FRICTION_POWER] += power * scale
            totals[TOTAL_DAMPING_POWER] += damping[j] * (rate_x * rate_x + rate_y * rate_y) * scale
            totals[TOTAL_INPUT_POWER] += -(force_x * base_x + force_y * base_y) * scale
            totals[TOTAL_WEAR_MASS] += dm
            totals[TOTAL_CONTACT] += 1.0
    return totals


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
def advance_tyre(n_steps, dt, rotation, deflection, tip_velocity, pass_energy, in_contact,
                 wear_mass, y_position, pressure_grid, grid_x0, grid_dx, pressure_scale,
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
    n_theta = deflection.shape[0]
    n_y = deflection.shape[1]
    pitch_angle = 2.0 * np.pi / n_theta
    half_count = int(np.ceil(window_half_length / (rolling_radius * pitch_angle))) + 1
    n_w = 2 * half_count + 1
    theta_index = np.zeros(n_w, dtype=np.int64)
    x_position = np.zeros(n_w)
    brush_force = np.zeros((n_w, n_y, 2))
    brush_power = np.zeros((n_w, n_y))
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
        totals = brush_layer_step(
            deflection, tip_velocity, pass_energy, in_contact, wear_mass, theta_index,
            x_position, y_position, pressure_grid, grid_x0, grid_dx, pressure_scale,
            lead_edge, trail_edge, contact_length, mass, stiffness, damping, area, width,
            coupling, slip_x, slip_y, yaw_rate, rolling_speed, travel, dt, friction_code,
            friction_params, wear_code, wear_params, rho, land_ratio, brush_force,
            brush_power)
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
