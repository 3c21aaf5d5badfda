"""Pure-numpy twin of the steady column march, :mod:`parrt.kernels.column`.

``march_column`` walks one column of brushes through the patch with the numpy brush layer and
neighbour predictor, its neighbours ahead and behind taken from its own record, as the kernel
does; same arguments, same outputs.
"""

from __future__ import annotations

import numpy as np

from parrt.kernels.layout import N_TOTALS, OUT, TOTAL_EXIT_ENERGY, TOTAL_WEAR_MASS
from tests.reference.brush_numpy import brush_layer_step
from tests.reference.neighbours_numpy import neighbour_prediction

BEHIND, COLUMN, AHEAD = 1, 2, 3
FAR = 1.0e3


def _neighbour(kinematics, flags, slot, record_kinematics, record_flags, step, stage, n_steps):
    if 0 <= step <= n_steps:
        kinematics[slot] = record_kinematics[step, stage]
        flags[slot] = record_flags[step, stage]
    else:
        kinematics[slot] = 0.0
        flags[slot] = OUT


def march_column(n_steps, steps_per_pitch, dt, x_start, pitch_length, history_kinematics,
                 history_flags, history_energy, behind_kinematics, behind_flags, behind_known,
                 y_position, pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale,
                 lead_edge, trail_edge, contact_length, edge_band, band_substeps, band_width,
                 mass, stiffness, damping, area, width, coupling, friction_code,
                 friction_params, friction_table, wear_code, wear_params, rho, land_ratio,
                 rolling_radius, hub_vx, hub_vy, hub_spin, camber_yaw_rate, plate_yaw,
                 totals_sum):
    """:func:`parrt.kernels.march_column` (whose docstring lists the arguments)."""
    n_y = y_position.size
    kinematics = np.zeros((5, n_y, history_kinematics.shape[3]))
    flags = np.zeros((5, n_y), dtype=np.int8)
    pass_energy = np.zeros((5, n_y))
    wear_mass = np.zeros((5, n_y))
    theta_index = np.array([BEHIND, COLUMN, AHEAD])
    coupled = coupling[0] > 0.0 or coupling[1] > 0.0
    banded = coupled and band_substeps > 1
    n_stages = band_substeps if banded else 1
    road_x = hub_vx * np.cos(plate_yaw) + hub_vy * np.sin(plate_yaw)
    road_y = hub_vy * np.cos(plate_yaw) - hub_vx * np.sin(plate_yaw)
    rolling_speed = hub_spin * rolling_radius
    slip_x, slip_y, yaw_rate = road_x - rolling_speed, road_y, camber_yaw_rate
    footprint = (pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
                 trail_edge, contact_length)
    brushes = (mass, stiffness, damping, area, width, coupling, slip_x, slip_y, yaw_rate,
               rolling_speed, np.hypot(hub_vx, hub_vy))
    laws = (friction_code, friction_params, friction_table, wear_code, wear_params, rho,
            land_ratio)
    member_travel = abs(rolling_speed) * dt
    share = np.full(N_TOTALS, 1.0 / band_substeps)
    share[[TOTAL_EXIT_ENERGY, TOTAL_WEAR_MASS]] = 1.0
    totals_sum[:] = 0.0
    for step in range(n_steps):
        x_column = x_start - (step + 1) * pitch_length / steps_per_pitch
        x_position = x_column + pitch_length * np.array([-1.0, 0.0, 1.0])
        # the neighbours sit far away while the column's brush layer runs: it skips them
        x_far = np.array([FAR, x_column, FAR])
        history_energy[step] = pass_energy[COLUMN]
        totals = np.zeros(N_TOTALS)
        rest = None
        for stage in range(n_stages):
            history_kinematics[step, stage] = kinematics[COLUMN]
            history_flags[step, stage] = flags[COLUMN]
            if coupled:
                _neighbour(kinematics, flags, AHEAD, history_kinematics, history_flags,
                           step - steps_per_pitch, stage, n_steps)
                if behind_known:
                    _neighbour(kinematics, flags, BEHIND, behind_kinematics, behind_flags,
                               step + steps_per_pitch, stage, n_steps)
                else:
                    kinematics[BEHIND] = kinematics[COLUMN]
                    flags[BEHIND] = flags[COLUMN]
                rest = neighbour_prediction(
                    kinematics, flags, theta_index, x_position + 0.5 * rolling_speed * dt,
                    y_position, slip_x, slip_y, yaw_rate, 0.5 * dt, 0.5 * dt, x_position,
                    trail_edge, member_travel, band_width) if stage == 0 else rest
            if not banded:
                break
            h = dt / band_substeps
            x_sub = x_position + rolling_speed * h * (band_substeps - 1 - stage)
            predicted = neighbour_prediction(
                kinematics, flags, theta_index, x_sub + 0.5 * rolling_speed * h, y_position,
                slip_x, slip_y, yaw_rate, 0.5 * h, (stage + 0.5) * h, x_position, trail_edge,
                member_travel, band_width)
            totals += share * brush_layer_step(
                kinematics, flags, pass_energy, wear_mass, theta_index, x_sub, y_position,
                *footprint, 0.0, *brushes, h, *laws, part=2, member_x=x_far,
                member_travel=member_travel, band_width=band_width, predicted=predicted)
        flags[[BEHIND, AHEAD]] = OUT
        totals += brush_layer_step(
            kinematics, flags, pass_energy, wear_mass, theta_index, x_far, y_position,
            *footprint, edge_band, *brushes, dt, *laws, part=1 if banded else 0,
            member_x=x_far, member_travel=member_travel, band_width=band_width,
            predicted=rest if coupled else None)
        totals_sum += totals
    history_kinematics[n_steps] = kinematics[COLUMN]
    history_flags[n_steps] = flags[COLUMN]
    history_energy[n_steps] = pass_energy[COLUMN]
