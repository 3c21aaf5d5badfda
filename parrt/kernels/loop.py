"""numba kernels of the time loop: the tyre on imposed hub motion, brush layer (its trailing
band sub-stepped) and structure staggered step by step.

Twin: ``tests/reference/loop_numpy.py``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from parrt.kernels.brush import combine_blocks, layer_step, layer_work
from parrt.kernels.brush_threads import layer_blocks
from parrt.kernels.layout import (
    N_STRUCTURE,
    N_TOTALS,
    PLATE_X,
    PLATE_Y,
    PLATE_YAW,
    RING_CAMBER,
    RING_TORSION,
    RING_Z,
    TOTAL_EXIT_ENERGY,
    TOTAL_FX,
    TOTAL_FY,
    TOTAL_FZ,
    TOTAL_MX,
    TOTAL_MZ,
    TOTAL_WEAR_MASS,
)
from parrt.kernels.neighbours import (
    mid_step_neighbours,
    neighbour_prediction,
)
from parrt.kernels.structure import (
    newmark_step,
)
from parrt.kernels.sync import barrier


@njit(cache=True, error_model="numpy")
def band_step(state, window, footprint, edge_band, band_substeps, band_width, brushes, motion,
              dt, laws, scratch, totals, work):
    """One step of the brush layer with its trailing band sub-stepped (``band_substeps`` of
    :func:`advance_tyre`); ``totals`` as of :func:`~parrt.kernels.brush.layer_step` for the
    whole step.

    The rest of the patch sees the band's brushes as :func:`~parrt.kernels.brush.layer_step`
    sees every neighbour (predicted at mid-step from the step's start); the band's sub-steps
    see the rest at their start-of-step state carried to the sub-step's middle. The band lies
    at ``trail_edge``, where the brushes leave when the belt rolls forward; rolling backwards
    they leave at the leading edge, which is then only edge sub-stepped as usual.

    Parameters
    ----------
    state, window, footprint : tuple
        As of :func:`~parrt.kernels.brush.layer_step`.
    edge_band : float
        Width of the sub-stepped band at each edge, outside the trailing band [m].
    band_substeps : int
        Sub-steps of the trailing band.
    band_width : float
        How far before its row's trailing edge a brush is in the band [m].
    brushes, motion : tuple
        As of :func:`~parrt.kernels.brush.layer_step`.
    dt : float
        Step [s].
    laws : tuple
        As of :func:`~parrt.kernels.brush.layer_step`.
    scratch : tuple
        Work arrays ``(old, old_rest, x_sub, x_mid, band_totals)``: the neighbours'
        deflections the band and the rest see [m], the window's positions at a sub-step's end
        and middle [m], and the band's totals.
    totals : float64[N_TOTALS]
        Out: the step's totals.
    work : tuple
        :func:`~parrt.kernels.brush.layer_work` of the window.
    """
    kinematics, flags = state[0], state[1]
    theta_index, x_position, y_position = window
    trail_edge = footprint[6]
    slip_x, slip_y, yaw_rate, rolling_speed = motion[0], motion[1], motion[2], motion[3]
    old, old_rest, x_sub, x_mid, band_totals = scratch
    n_w = theta_index.shape[0]
    member_travel = abs(rolling_speed) * dt
    band = (x_position, member_travel, band_width)
    sub_window = (theta_index, x_sub, y_position)
    h = dt / band_substeps
    mid_step_neighbours(old_rest, kinematics, flags, theta_index, x_position, y_position,
                        slip_x, slip_y, yaw_rate, rolling_speed, dt, trail_edge, x_mid)
    for t in range(N_TOTALS):
        band_totals[t] = 0.0
    for sub in range(band_substeps):
        for w in range(n_w):
            x_sub[w] = x_position[w] + rolling_speed * h * (band_substeps - 1 - sub)
            x_mid[w] = x_sub[w] + 0.5 * rolling_speed * h
        neighbour_prediction(old, kinematics, flags, theta_index, x_mid, y_position, slip_x,
                             slip_y, yaw_rate, 0.5 * h, (sub + 0.5) * h, x_position,
                             trail_edge, member_travel, band_width, True)
        # the sub-steps resolve the band's ramp themselves: no edge sub-steps within them
        # but for the brushes that cross the edge
        layer_step(state, sub_window, footprint, 0.0, brushes, motion, h, laws, old, totals,
                   work, 2, band)
        for t in range(N_TOTALS):
            # rates over the sub-step count for its share of the step; energies as they are
            if t in (TOTAL_EXIT_ENERGY, TOTAL_WEAR_MASS):
                band_totals[t] += totals[t]
            else:
                band_totals[t] += totals[t] / band_substeps
    layer_step(state, window, footprint, edge_band, brushes, motion, dt, laws, old_rest, totals,
               work, 1, band)
    for t in range(N_TOTALS):
        totals[t] += band_totals[t]


# nogil: coupled mode advances the four tyres of a vehicle step on threads
@njit(cache=True, error_model="numpy", nogil=True)
def advance_tyre(n_steps, dt, rotation, kinematics, flags, pass_energy, wear_mass, y_position,
                 pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
                 trail_edge, contact_length, edge_band, band_substeps, band_width, mass,
                 stiffness, damping, area, width,
                 coupling, friction_code, friction_params, friction_table, wear_code,
                 wear_params, rho, land_ratio, window_half_length, rolling_radius, hub_vx,
                 hub_vy, hub_spin, camber_yaw_rate, rigid, displacement, velocity, acceleration,
                 mass_matrix, damping_matrix, effective_inverse, totals_record, state_record):
    """Advance the tyre on imposed hub motion by ``n_steps`` steps of ``dt``.

    The brush layer is stepped first with the plate velocity of the previous step, then the
    structure (ring and plate, :func:`newmark_step`) with the contact forces just found
    (staggered coupling; stable while the steps resolve the plate-brush frequency).

    Parameters
    ----------
    n_steps : int
        Steps to take.
    dt : float
        Step [s].
    rotation : float64[1]
        Spin angle of the belt [rad]; updated.
    kinematics : float64[n_theta, n_y, N_KINEMATICS]
        Tip displacement relative to the base [m] and tip velocity over the road [m/s] of
        every brush of the belt; updated.
    flags : int8[n_theta, n_y]
        OUT or IN the patch; updated.
    pass_energy, wear_mass : float64[n_theta, n_y]
        Frictional energy of the current pass [J] and accumulated lost mass [kg]; updated.
    y_position : float64[n_y]
        Lateral positions of the rows [m].
    pressure_grid : float64[n_x, n_y]
        Nominal contact pressure on the footprint grid [Pa].
    factor_grid : float64[n_x, n_y]
        :func:`~parrt.kernels.friction.pressure_factor_grid` of the pressure grid [-].
    grid_x0, grid_dx : float
        First abscissa and spacing of the footprint grid [m].
    pressure_scale : float
        Multiplies the footprint pressure (current load over footprint load) [-].
    lead_edge, trail_edge, contact_length : float64[n_y]
        Front and rear ends and length of each row's contact [m].
    edge_band : float
        Width of the sub-stepped band at the patch edges [m].
    band_substeps : int
        With neighbour coupling and more than 1, the brushes within ``band_width`` [m] before
        their row's trailing edge are advanced together in this many sub-steps, their
        neighbours predicted anew before each
        (:func:`~parrt.kernels.neighbours.neighbour_prediction`), and the rest of the patch in
        one step: near the trailing edge the brushes of a row snap out one after another and
        move against their neighbours, which a step that holds the neighbours cannot follow
        (docs/tyre.md, Small slip).
    band_width : float
        Width of that trailing band [m].
    mass, stiffness, damping, area, width : float64[n_y]
        Per-row brush modal mass [kg], shear stiffness [N/m], damping [N s/m], rubber area [m2]
        and rubber width [m].
    coupling : float64[2]
        Neighbour springs around and across as fractions of a brush's own stiffness [-]
        (:func:`parrt.grid.coupling_ratios`).
    friction_code, wear_code : int
        Law codes (:data:`parrt.law_codes.FRICTION_CODES`,
        :data:`parrt.law_codes.WEAR_CODES`).
    friction_params : float64[:]
        Packed friction law parameters (:meth:`parrt.laws.Law.pack`).
    friction_table : float64[:, 2]
        :func:`~parrt.kernels.friction.friction_table` of the friction law.
    wear_params : float64[:]
        Packed wear law parameters.
    rho, land_ratio : float
        Tread density [kg/m3]; rubber share of the nominal area [-].
    window_half_length : float
        Brushes with ``|x|`` below this are examined for contact [m].
    rolling_radius : float
        Effective rolling radius [m]: belt speed through the patch is spin x this.
    hub_vx, hub_vy : float
        Hub velocity over the road in the wheel frame [m/s].
    hub_spin : float
        Wheel (rim) spin rate [rad/s], positive rolling forward.
    camber_yaw_rate : float
        Yaw rate the ring's inclination adds to the belt in the patch [rad/s]
        (:meth:`parrt.model.TyreModel.camber_yaw_rate`).
    rigid : bool
        Frozen structure: the plate keeps the yaw in ``displacement`` and does not move (all
        zeros: a rigid carcass).
    displacement, velocity, acceleration : float64[N_STRUCTURE]
        Structural state; updated.
    mass_matrix, damping_matrix : float64[N_STRUCTURE, N_STRUCTURE]
        M and C of the ring and plate (C with its gyroscopic terms).
    effective_inverse : float64[N_STRUCTURE, N_STRUCTURE]
        Inverse of ``K + 2 C / dt + 4 M / dt**2`` (:meth:`parrt.ring.Structure.effective_inverse`).
    totals_record : float64[n_steps, N_TOTALS]
        Out: the brush totals of each step
        (:func:`~parrt.kernels.brush.brush_layer_step`'s ``totals``).
    state_record : float64[n_steps, N_STRUCTURE]
        Out: the structural displacements after each step.
    """
    n_theta = kinematics.shape[0]
    n_y = kinematics.shape[1]
    pitch_angle = 2.0 * np.pi / n_theta
    half_count = int(np.ceil(window_half_length / (rolling_radius * pitch_angle))) + 1
    n_w = 2 * half_count + 1
    theta_index = np.zeros(n_w, dtype=np.int64)
    x_position = np.zeros(n_w)
    old = np.zeros((n_w, n_y, 2))
    old_rest = np.zeros((n_w, n_y, 2))
    x_sub = np.zeros(n_w)
    x_mid = np.zeros(n_w)
    band_totals = np.zeros(N_TOTALS)
    totals = np.zeros(N_TOTALS)
    force = np.zeros(N_STRUCTURE)
    coupled = coupling[0] > 0.0 or coupling[1] > 0.0
    banded = coupled and band_substeps > 1
    # the brush layer's arguments, grouped as layer_step takes them
    state = (kinematics, flags, pass_energy, wear_mass)
    window = (theta_index, x_position, y_position)
    footprint = (pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
                 trail_edge, contact_length)
    brushes = (mass, stiffness, damping, area, width, coupling)
    laws = (friction_code, friction_params, friction_table, wear_code, wear_params, rho,
            land_ratio)
    scratch = (old, old_rest, x_sub, x_mid, band_totals)
    work = layer_work(n_w, n_y, 1)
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
        yaw_rate = plate_yaw_rate + camber_yaw_rate
        travel = np.sqrt(hub_vx * hub_vx + hub_vy * hub_vy)
        motion = (slip_x, slip_y, yaw_rate, rolling_speed, travel)
        if banded:
            band_step(state, window, footprint, edge_band, band_substeps, band_width, brushes,
                      motion, dt, laws, scratch, totals, work)
        else:
            if coupled:
                mid_step_neighbours(old, kinematics, flags, theta_index, x_position, y_position,
                                    slip_x, slip_y, yaw_rate, rolling_speed, dt, trail_edge,
                                    x_mid)
            layer_step(state, window, footprint, edge_band, brushes, motion, dt, laws, old,
                       totals, work, 0, (x_position, 0.0, 0.0))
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


@njit(cache=True, error_model="numpy")
def threads_work(n_theta, n_y, window_half_length, rolling_radius, n_threads):
    """The arrays the threads of :func:`advance_tyre_rank` share, for a belt of ``n_theta``
    by ``n_y`` brushes.

    Parameters
    ----------
    n_theta, n_y : int
        Brushes around the belt and rows.
    window_half_length, rolling_radius : float
        As of :func:`advance_tyre` [m].
    n_threads : int
        Threads.

    Returns
    -------
    tuple
        ``(sync, theta_index, x_position, old, motion, work, x_sub, old_rest, rest_work)``:
        the barrier's counters and the blocks taken (:func:`~parrt.kernels.sync.barrier`,
        :func:`~parrt.kernels.brush_threads.layer_blocks`), the window, the neighbours'
        predicted deflections, the step's ``(slip_x, slip_y, yaw_rate, rolling_speed,
        travel)`` and the brush layer's work (:func:`~parrt.kernels.brush.layer_work`, a slot
        per thread); with the trailing band sub-stepped, the window's positions at a
        sub-step's end, the deflections the rest of the patch sees and its work
        (:func:`band_step`).
    """
    pitch_angle = 2.0 * np.pi / n_theta
    half_count = int(np.ceil(window_half_length / (rolling_radius * pitch_angle))) + 1
    n_w = 2 * half_count + 1
    return (np.zeros(3, dtype=np.int64), np.zeros(n_w, dtype=np.int64), np.zeros(n_w),
            np.zeros((n_w, n_y, 2)), np.zeros(5), layer_work(n_w, n_y, n_threads),
            np.zeros(n_w), np.zeros((n_w, n_y, 2)), layer_work(n_w, n_y, n_threads))


@njit(cache=True, error_model="numpy", nogil=True)
def advance_tyre_rank(rank, n_threads, shared, n_steps, dt, rotation, kinematics, flags,
                      pass_energy, wear_mass, y_position, pressure_grid, factor_grid, grid_x0,
                      grid_dx, pressure_scale, lead_edge, trail_edge, contact_length,
                      edge_band, band_substeps, band_width, mass, stiffness, damping, area,
                      width, coupling, friction_code, friction_params, friction_table,
                      wear_code, wear_params, rho, land_ratio, window_half_length,
                      rolling_radius, hub_vx, hub_vy, hub_spin, camber_yaw_rate, rigid,
                      displacement, velocity, acceleration, mass_matrix, damping_matrix,
                      effective_inverse, totals_record, state_record):
    """The part of thread ``rank`` of ``n_threads`` in :func:`advance_tyre`, which all of them,
    started together on the same arguments, run to the same result as :func:`advance_tyre`
    on one thread, to the bit.

    Each step thread 0 moves the belt, places the window and predicts the neighbours'
    deflections; at a :func:`~parrt.kernels.sync.barrier` every thread advances the blocks of
    the window it takes as they come (:func:`~parrt.kernels.brush_threads.layer_blocks`);
    at a second, thread 0 adds the blocks' sums in block order
    (:func:`~parrt.kernels.brush.combine_blocks`) and steps the structure, the others already
    waiting for the next step. With the trailing band sub-stepped (``band_substeps`` > 1 and
    coupled brushes) the sequence is :func:`band_step`'s, each of its brush layers shared
    the same way (two barriers a sub-step). Runs without the GIL, from as
    many Python threads (:func:`parrt.stepper.advance`).

    Parameters
    ----------
    rank, n_threads : int
        Which thread, of how many.
    shared : tuple
        :func:`threads_work`, the same for all the threads.
    n_steps, dt, rotation, kinematics, flags, pass_energy, wear_mass, y_position
        As of :func:`advance_tyre`.
    pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge, trail_edge
        As of :func:`advance_tyre`.
    contact_length, edge_band, band_substeps, band_width, mass, stiffness, damping, area
        As of :func:`advance_tyre`.
    width, coupling, friction_code, friction_params, friction_table, wear_code, wear_params
        As of :func:`advance_tyre`.
    rho, land_ratio, window_half_length, rolling_radius, hub_vx, hub_vy, hub_spin
        As of :func:`advance_tyre`.
    camber_yaw_rate, rigid, displacement, velocity, acceleration, mass_matrix
        As of :func:`advance_tyre`.
    damping_matrix, effective_inverse, totals_record, state_record
        As of :func:`advance_tyre`; written by thread 0.
    """
    sync, theta_index, x_position, old, motion_box, work, x_sub, old_rest, rest_work = shared
    phase = 0  # the brush layers this thread has taken part in (layer_blocks)
    n_theta = kinematics.shape[0]
    pitch_angle = 2.0 * np.pi / n_theta
    half_count = int(np.ceil(window_half_length / (rolling_radius * pitch_angle))) + 1
    n_w = 2 * half_count + 1
    x_mid = np.zeros(n_w)
    band_totals = np.zeros(N_TOTALS)
    totals = np.zeros(N_TOTALS)
    force = np.zeros(N_STRUCTURE)
    coupled = coupling[0] > 0.0 or coupling[1] > 0.0
    banded = coupled and band_substeps > 1
    state = (kinematics, flags, pass_energy, wear_mass)
    window = (theta_index, x_position, y_position)
    footprint = (pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
                 trail_edge, contact_length)
    brushes = (mass, stiffness, damping, area, width, coupling)
    laws = (friction_code, friction_params, friction_table, wear_code, wear_params, rho,
            land_ratio)
    band = (x_position, 0.0, 0.0)
    sub_window = (theta_index, x_sub, y_position)
    for step in range(n_steps):
        if rank == 0:
            # as advance_tyre, statement for statement (the tests hold the two to the bit)
            ring_spin = hub_spin + (0.0 if rigid else velocity[RING_TORSION])
            rotation[0] += ring_spin * dt
            centre = int(np.floor(rotation[0] / pitch_angle + 0.5))
            for w in range(n_w):
                index = centre - half_count + w
                theta_index[w] = index % n_theta
                x_position[w] = rolling_radius * (index * pitch_angle - rotation[0])
            if rigid:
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
            motion_box[0] = road_x + plate_vx - rolling_speed
            motion_box[1] = road_y + plate_vy
            motion_box[2] = plate_yaw_rate + camber_yaw_rate
            motion_box[3] = rolling_speed
            motion_box[4] = np.sqrt(hub_vx * hub_vx + hub_vy * hub_vy)
            motion = (motion_box[0], motion_box[1], motion_box[2], motion_box[3],
                      motion_box[4])
            if banded:
                # band_step's sequence, its brush layers shared among the threads
                mid_step_neighbours(old_rest, kinematics, flags, theta_index, x_position,
                                    y_position, motion[0], motion[1], motion[2], motion[3],
                                    dt, trail_edge, x_mid)
                for t in range(N_TOTALS):
                    band_totals[t] = 0.0
            elif coupled:
                mid_step_neighbours(old, kinematics, flags, theta_index, x_position,
                                    y_position, motion[0], motion[1], motion[2], motion[3],
                                    dt, trail_edge, x_mid)
        barrier(sync, n_threads)
        motion = (motion_box[0], motion_box[1], motion_box[2], motion_box[3], motion_box[4])
        if banded:
            rolling_speed = motion[3]
            member_travel = abs(rolling_speed) * dt
            member = (x_position, member_travel, band_width)
            h = dt / band_substeps
            for sub in range(band_substeps):
                if rank == 0:
                    for w in range(n_w):
                        x_sub[w] = x_position[w] + rolling_speed * h * (band_substeps - 1 - sub)
                        x_mid[w] = x_sub[w] + 0.5 * rolling_speed * h
                    neighbour_prediction(old, kinematics, flags, theta_index, x_mid,
                                         y_position, motion[0], motion[1], motion[2], 0.5 * h,
                                         (sub + 0.5) * h, x_position, trail_edge,
                                         member_travel, band_width, True)
                barrier(sync, n_threads)
                layer_blocks(rank, n_threads, sync, phase, state, sub_window, footprint, 0.0,
                             brushes, motion, h, laws, old, work, 2, member)
                phase += 1
                barrier(sync, n_threads)
                if rank == 0:
                    # the others go on to the sub-step's prediction or the rest of the patch,
                    # which sums into rest_work: these block sums are thread 0's until then
                    combine_blocks(work[4], h, totals)
                    for t in range(N_TOTALS):
                        if t in (TOTAL_EXIT_ENERGY, TOTAL_WEAR_MASS):
                            band_totals[t] += totals[t]
                        else:
                            band_totals[t] += totals[t] / band_substeps
            layer_blocks(rank, n_threads, sync, phase, state, window, footprint, edge_band,
                         brushes, motion, dt, laws, old_rest, rest_work, 1, member)
        else:
            layer_blocks(rank, n_threads, sync, phase, state, window, footprint, edge_band,
                         brushes, motion, dt, laws, old, work, 0, band)
        phase += 1
        barrier(sync, n_threads)
        if rank == 0:
            if banded:
                combine_blocks(rest_work[4], dt, totals)
                for t in range(N_TOTALS):
                    totals[t] += band_totals[t]
            else:
                combine_blocks(work[4], dt, totals)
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
