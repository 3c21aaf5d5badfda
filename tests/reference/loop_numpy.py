"""Pure-numpy twin of the time loop, :mod:`parrt.kernels.loop`.

``advance_tyre`` is a Python loop over time steps calling the numpy brush layer and, unless
the carcass is rigid, the numpy Newmark step (staggered: brushes first with the previous plate
velocity, then the structure).
"""

from __future__ import annotations

import math

import numpy as np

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
from tests.reference.brush_numpy import brush_layer_step
from tests.reference.neighbours_numpy import neighbour_prediction
from tests.reference.structure_numpy import newmark_step


def advance_tyre(n_steps, dt, rotation, kinematics, flags, pass_energy, wear_mass, y_position,
                 pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
                 trail_edge, contact_length, edge_band, band_substeps, band_width, mass,
                 stiffness, damping, area, width,
                 coupling, friction_code, friction_params, friction_table, wear_code,
                 wear_params, rho, land_ratio, window_half_length, rolling_radius, hub_vx,
                 hub_vy, hub_spin, camber_yaw_rate, rigid, displacement, velocity, acceleration,
                 mass_matrix, damping_matrix, effective_inverse, totals_record, state_record
                 ) -> None:
    """Advance the tyre on imposed hub motion by ``n_steps`` steps of ``dt``.

    Same arguments and in-place updates as :func:`parrt.kernels.advance_tyre`. Each step: the
    ring spins by ``(hub spin + ring torsion rate) dt`` (hub spin alone if rigid); the window
    holds the ``2 ceil(L / (R pitch)) + 3`` brushes nearest the contact centre, material brush
    ``i`` at ``x = R (i pitch - rotation)``; the hub velocity is turned into the plate's frame
    by the plate yaw; the belt slips over the road at ``hub velocity + plate velocity - belt
    speed``, and yaws at the plate yaw rate plus the camber's ``camber_yaw_rate``; then the
    brush layer steps and, unless rigid, the structure takes a Newmark step under
    ``(Fx, Fy, Mz)`` on the plate and ``(Fz, Mx)`` on the ring.
    """
    n_theta = kinematics.shape[0]
    pitch_angle = 2.0 * np.pi / n_theta
    half_count = int(math.ceil(window_half_length / (rolling_radius * pitch_angle))) + 1
    offsets = np.arange(-half_count, half_count + 1, dtype=np.int64)
    for step in range(n_steps):
        ring_spin = hub_spin if rigid else hub_spin + velocity[RING_TORSION]
        rotation[0] += ring_spin * dt
        centre = int(np.floor(rotation[0] / pitch_angle + 0.5))
        material = centre + offsets
        theta_index = np.mod(material, n_theta)
        x_position = rolling_radius * (material * pitch_angle - rotation[0])
        yaw = displacement[PLATE_YAW]
        # a rigid carcass: the plate keeps its yaw and does not move
        plate_velocity = np.zeros(N_STRUCTURE) if rigid else velocity
        road_x = hub_vx * np.cos(yaw) + hub_vy * np.sin(yaw)
        road_y = hub_vy * np.cos(yaw) - hub_vx * np.sin(yaw)
        rolling_speed = ring_spin * rolling_radius
        slip_x = road_x + plate_velocity[PLATE_X] - rolling_speed
        slip_y = road_y + plate_velocity[PLATE_Y]
        yaw_rate = plate_velocity[PLATE_YAW] + camber_yaw_rate
        footprint = (pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
                     trail_edge, contact_length)
        brushes = (mass, stiffness, damping, area, width, coupling, slip_x, slip_y, yaw_rate,
                   rolling_speed, np.hypot(hub_vx, hub_vy))
        common = (*footprint, edge_band, *brushes)
        laws = (friction_code, friction_params, friction_table, wear_code, wear_params, rho,
                land_ratio)
        if (coupling[0] > 0.0 or coupling[1] > 0.0) and band_substeps > 1:
            # the trailing band in sub-steps, its neighbours predicted anew before each;
            # the rest of the patch in one step, seeing the band at its start-of-step state
            member_travel = abs(rolling_speed) * dt
            h = dt / band_substeps
            band = (x_position, trail_edge, member_travel, band_width)
            rest = neighbour_prediction(kinematics, flags, theta_index,
                                        x_position + 0.5 * rolling_speed * dt, y_position,
                                        slip_x, slip_y, yaw_rate, 0.5 * dt, 0.5 * dt, *band)
            totals = np.zeros(N_TOTALS)
            # rates over a sub-step count for its share of the step; energies as they are
            share = np.full(N_TOTALS, 1.0 / band_substeps)
            share[[TOTAL_EXIT_ENERGY, TOTAL_WEAR_MASS]] = 1.0
            for sub in range(band_substeps):
                x_sub = x_position + rolling_speed * h * (band_substeps - 1 - sub)
                predicted = neighbour_prediction(
                    kinematics, flags, theta_index, x_sub + 0.5 * rolling_speed * h,
                    y_position, slip_x, slip_y, yaw_rate, 0.5 * h, (sub + 0.5) * h, *band)
                # no edge sub-steps within the band's own (but for brushes crossing the edge)
                part = brush_layer_step(
                    kinematics, flags, pass_energy, wear_mass, theta_index, x_sub, y_position,
                    *footprint, 0.0, *brushes, h, *laws, part=2, member_x=x_position,
                    member_travel=member_travel, band_width=band_width, predicted=predicted)
                totals += part * share
            totals += brush_layer_step(
                kinematics, flags, pass_energy, wear_mass, theta_index, x_position, y_position,
                *common, dt, *laws, part=1, member_x=x_position, member_travel=member_travel,
                band_width=band_width, predicted=rest)
        else:
            totals = brush_layer_step(
                kinematics, flags, pass_energy, wear_mass, theta_index, x_position, y_position,
                *common, dt, *laws)
        totals_record[step] = totals
        if not rigid:
            force = np.zeros(N_STRUCTURE)
            force[[PLATE_X, PLATE_Y, PLATE_YAW, RING_Z, RING_CAMBER]] = totals[
                [TOTAL_FX, TOTAL_FY, TOTAL_MZ, TOTAL_FZ, TOTAL_MX]]
            newmark_step(displacement, velocity, acceleration, force, mass_matrix,
                         damping_matrix, effective_inverse, dt)
        state_record[step] = displacement
