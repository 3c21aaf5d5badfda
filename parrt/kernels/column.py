"""numba kernel of the steady column march: one column of brushes through a steady patch.

Under held hub inputs and a frozen structure the patch's brush field is steady: each column of
brushes (every row at one circumferential index) goes through what the column ahead of it did
one pitch period earlier. The window of :func:`~parrt.kernels.loop.advance_tyre` advances
every column of the patch at every step; at steady state its totals, averaged over a pitch
period, are the sum over one column's whole passage divided by the steps in a pitch period.
:func:`march_column` advances that one column from ahead of the leading edge to behind the
trailing edge, step by step as the window would (the same brush update, edge sub-steps and
trailing band), with its two neighbours around taken from its own passage: the column ahead
is the column itself one pitch period earlier (recorded), the one behind is the column one
pitch period later, taken from the previous march (the caller iterates the march to a fixed
point; the coupling is a few per cent of a brush's stiffness, so it contracts fast).

Twin: ``tests/reference/column_numpy.py``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from parrt.kernels.brush import CLAIM_SLOT, advance_blocks, combine_blocks, layer_work
from parrt.kernels.brush_update import row_constants
from parrt.kernels.layout import (
    N_TOTALS,
    OUT,
    TOTAL_EXIT_ENERGY,
    TOTAL_WEAR_MASS,
)
from parrt.kernels.neighbours import mid_step_neighbours, neighbour_prediction

# slots of the three-column window the march advances: behind, the column, ahead (in the
# window's order, rear to front); slots 0 and 4 stay empty, so that no index wraps round
BEHIND, COLUMN, AHEAD = 1, 2, 3
# a position beyond any footprint [m]: the neighbours sit there while the column's brush
# layer runs, so that it skips them
FAR = 1.0e3


@njit(cache=True)
def _set_neighbour(kinematics, flags, slot, history_kinematics, history_flags, step, stage,
                   n_steps):
    """Put the column's recorded state before ``stage`` of ``step`` into ``slot`` (out of the
    patch and undeformed before the march's first step or after its last)."""
    n_y = kinematics.shape[1]
    if 0 <= step <= n_steps:
        for j in range(n_y):
            flags[slot, j] = history_flags[step, stage, j]
            for q in range(kinematics.shape[2]):
                kinematics[slot, j, q] = history_kinematics[step, stage, j, q]
    else:
        for j in range(n_y):
            flags[slot, j] = OUT
            for q in range(kinematics.shape[2]):
                kinematics[slot, j, q] = 0.0


@njit(cache=True)
def _copy_column(kinematics, flags, source, target):
    for j in range(kinematics.shape[1]):
        flags[target, j] = flags[source, j]
        for q in range(kinematics.shape[2]):
            kinematics[target, j, q] = kinematics[source, j, q]


@njit(inline="always", error_model="numpy")
def _column_layer(state, window, footprint, edge_band, brushes, motion, dt, laws, old, totals,
                  work, part, band, row_terms):
    """:func:`~parrt.kernels.brush.layer_step` with its per-row constants given: a march's
    steps share them, and for one column their computation would be a good share of a
    step's work."""
    claims = work[5]
    claims[CLAIM_SLOT] = 0
    advance_blocks(claims, 0, 0, state, window, footprint, edge_band, brushes, motion, dt, laws,
                   old, work, part, band, row_terms)
    combine_blocks(work[4], dt, totals)


@njit(cache=True, error_model="numpy")
def march_column(n_steps, steps_per_pitch, dt, x_start, pitch_length, history_kinematics,
                 history_flags, history_energy, behind_kinematics, behind_flags, behind_known,
                 y_position, pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale,
                 lead_edge, trail_edge, contact_length, edge_band, band_substeps, band_width,
                 mass, stiffness, damping, area, width, coupling, friction_code,
                 friction_params, friction_table, wear_code, wear_params, rho, land_ratio,
                 rolling_radius, hub_vx, hub_vy, hub_spin, camber_yaw_rate, plate_yaw,
                 totals_sum):
    """March one column of brushes through the steady patch (module docstring).

    The column starts undeformed and out of contact at ``x_start`` and moves rearwards with
    the belt, ``pitch_length / steps_per_pitch`` a step, for ``n_steps`` steps of ``dt``; the
    structure is frozen (the plate at yaw ``plate_yaw``, at rest), as in a rigid run of
    :func:`~parrt.kernels.loop.advance_tyre`. Each (sub-)step its neighbours ahead and behind
    are set to the column's own state ``steps_per_pitch`` steps before (this march's record)
    and after (``behind_*``, the previous march's record; with ``behind_known`` false, the
    column's own present state), at the same stage of the step.

    Parameters
    ----------
    n_steps : int
        Steps of the march.
    steps_per_pitch : int
        Steps while the belt moves one pitch (the belt must move a whole pitch in a whole
        number of steps).
    dt : float
        Step [s].
    x_start : float
        Position of the column before the first step [m] (ahead of every row's contact).
    pitch_length : float
        Brush pitch at the rolling radius [m].
    history_kinematics : float64[n_steps + 1, n_stages, n_y, N_KINEMATICS]
        Out: the column's kinematics before each stage of each step (stage 0: the step's
        start; the trailing band's sub-steps are the stages when it is sub-stepped, else one);
        row ``n_steps`` the state after the last step.
    history_flags : int8[n_steps + 1, n_stages, n_y]
        Out: the contact flags likewise.
    history_energy : float64[n_steps + 1, n_y]
        Out: the frictional energy of the current pass at each step's start [J].
    behind_kinematics, behind_flags
        The previous march's ``history_kinematics`` and ``history_flags``.
    behind_known : bool
        Whether they hold a march.
    y_position, pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge
        As of :func:`~parrt.kernels.loop.advance_tyre`.
    trail_edge, contact_length, edge_band, band_substeps, band_width, mass, stiffness
        As of :func:`~parrt.kernels.loop.advance_tyre`.
    damping, area, width, coupling, friction_code, friction_params, friction_table
        As of :func:`~parrt.kernels.loop.advance_tyre`.
    wear_code, wear_params, rho, land_ratio, rolling_radius, hub_vx, hub_vy, hub_spin
        As of :func:`~parrt.kernels.loop.advance_tyre`.
    camber_yaw_rate : float
        As of :func:`~parrt.kernels.loop.advance_tyre` [rad/s].
    plate_yaw : float
        Yaw of the frozen plate [rad].
    totals_sum : float64[N_TOTALS]
        Out: the column's step totals (:func:`~parrt.kernels.brush.brush_layer_step`'s)
        summed over the march; over ``steps_per_pitch`` they are the steady patch's mean
        totals per step.
    """
    n_y = y_position.shape[0]
    n_kinematics = history_kinematics.shape[3]
    kinematics = np.zeros((5, n_y, n_kinematics))
    flags = np.zeros((5, n_y), dtype=np.int8)
    pass_energy = np.zeros((5, n_y))
    wear_mass = np.zeros((5, n_y))
    theta_index = np.array([BEHIND, COLUMN, AHEAD], dtype=np.int64)
    x_position = np.zeros(3)
    x_far = np.zeros(3)
    member_far = np.zeros(3)
    x_sub = np.zeros(3)
    x_mid = np.zeros(3)
    old = np.zeros((3, n_y, 2))
    old_rest = np.zeros((3, n_y, 2))
    totals = np.zeros(N_TOTALS)
    band_totals = np.zeros(N_TOTALS)
    for t in range(N_TOTALS):
        totals_sum[t] = 0.0
    coupled = coupling[0] > 0.0 or coupling[1] > 0.0
    banded = coupled and band_substeps > 1
    n_stages = band_substeps if banded else 1
    # the frozen structure's motion, as advance_tyre's rigid run has it
    cos_yaw = np.cos(plate_yaw)
    sin_yaw = np.sin(plate_yaw)
    road_x = hub_vx * cos_yaw + hub_vy * sin_yaw
    road_y = -hub_vx * sin_yaw + hub_vy * cos_yaw
    rolling_speed = hub_spin * rolling_radius
    slip_x = road_x - rolling_speed
    slip_y = road_y
    yaw_rate = camber_yaw_rate
    travel = np.sqrt(hub_vx * hub_vx + hub_vy * hub_vy)
    motion = (slip_x, slip_y, yaw_rate, rolling_speed, travel)
    state = (kinematics, flags, pass_energy, wear_mass)
    footprint = (pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
                 trail_edge, contact_length)
    brushes = (mass, stiffness, damping, area, width, coupling)
    laws = (friction_code, friction_params, friction_table, wear_code, wear_params, rho,
            land_ratio)
    work = layer_work(3, n_y, 1)
    step_terms = row_constants(brushes, contact_length, travel, dt, n_y)
    band_terms = row_constants(brushes, contact_length, travel, dt / max(band_substeps, 1), n_y)
    member_travel = abs(rolling_speed) * dt
    # the brush update's parts as run-time integers, not literals: a literal argument would
    # compile the whole update anew for it (parrt.kernels.brush.layer_step)
    band_part = n_steps * 0 + 2
    rest_part = n_steps * 0 + (1 if banded else 0)
    advance = pitch_length / steps_per_pitch
    for step in range(n_steps):
        x_column = x_start - (step + 1) * advance
        for w in range(3):
            x_position[w] = x_column + (w - 1) * pitch_length
            x_far[w] = FAR
            member_far[w] = FAR
        x_far[1] = x_column
        member_far[1] = x_column
        for j in range(n_y):
            history_energy[step, j] = pass_energy[COLUMN, j]
        for stage in range(n_stages):
            for j in range(n_y):
                history_flags[step, stage, j] = flags[COLUMN, j]
                for q in range(n_kinematics):
                    history_kinematics[step, stage, j, q] = kinematics[COLUMN, j, q]
            if coupled:
                _set_neighbour(kinematics, flags, AHEAD, history_kinematics, history_flags,
                               step - steps_per_pitch, stage, n_steps)
                if behind_known:
                    _set_neighbour(kinematics, flags, BEHIND, behind_kinematics, behind_flags,
                                   step + steps_per_pitch, stage, n_steps)
                else:
                    _copy_column(kinematics, flags, COLUMN, BEHIND)
            if not banded:
                break
            h = dt / band_substeps
            if stage == 0:
                mid_step_neighbours(old_rest, kinematics, flags, theta_index, x_position,
                                    y_position, slip_x, slip_y, yaw_rate, rolling_speed, dt,
                                    trail_edge, x_mid)
                for t in range(N_TOTALS):
                    band_totals[t] = 0.0
            for w in range(3):
                x_sub[w] = x_position[w] + rolling_speed * h * (band_substeps - 1 - stage)
                x_mid[w] = x_sub[w] + 0.5 * rolling_speed * h
            neighbour_prediction(old, kinematics, flags, theta_index, x_mid, y_position,
                                 slip_x, slip_y, yaw_rate, 0.5 * h, (stage + 0.5) * h,
                                 x_position, trail_edge, member_travel, band_width, True)
            # the neighbours are only the column's record: its brush layer skips them
            _column_layer(state, (theta_index, x_sub, y_position), footprint, 0.0, brushes,
                          motion, h, laws, old, totals, work, band_part,
                          (member_far, member_travel, band_width), band_terms)
            for t in range(N_TOTALS):
                if t in (TOTAL_EXIT_ENERGY, TOTAL_WEAR_MASS):
                    band_totals[t] += totals[t]
                else:
                    band_totals[t] += totals[t] / band_substeps
        if banded:
            # the rest of the patch sees the band's neighbours at the step's start: the
            # neighbours were set so at stage 0, and old_rest holds their prediction
            neighbours = old_rest
        else:
            if coupled:
                mid_step_neighbours(old, kinematics, flags, theta_index, x_position,
                                    y_position, slip_x, slip_y, yaw_rate, rolling_speed, dt,
                                    trail_edge, x_mid)
            neighbours = old
        for j in range(n_y):
            flags[BEHIND, j] = OUT
            flags[AHEAD, j] = OUT
        _column_layer(state, (theta_index, x_far, y_position), footprint, edge_band, brushes,
                      motion, dt, laws, neighbours, totals, work, rest_part,
                      (member_far, member_travel, band_width), step_terms)
        for t in range(N_TOTALS):
            totals_sum[t] += totals[t] + (band_totals[t] if banded else 0.0)
    for stage in range(n_stages):
        for j in range(n_y):
            history_flags[n_steps, stage, j] = flags[COLUMN, j]
            for q in range(n_kinematics):
                history_kinematics[n_steps, stage, j, q] = kinematics[COLUMN, j, q]
    for j in range(n_y):
        history_energy[n_steps, j] = pass_energy[COLUMN, j]
