"""numba kernels of the brush layer on one thread: one step of the brushes in the patch window.

Each brush's update is :mod:`parrt.kernels.brush_update`'s, shared with the layer on several
threads (:mod:`parrt.kernels.brush_rows`). Conventions: ISO 8855 axes at the contact centre
(x forward, y left, z up); forces are those of the road on the tyre; SI units throughout.
Twin: ``tests/reference/brush_numpy.py``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from parrt.kernels.brush_update import (
    EDGE_SUBSTEPS,
    add_terms,
    band_limits,
    brush_substep,
    brush_substeps,
    close_slide,
    neighbour_sums,
    row_constants,
    write_totals,
)
from parrt.kernels.friction import log_speed_shape
from parrt.kernels.layout import SLIDE_FIELDS, SOLVE_WORK_FIELDS
from parrt.kernels.neighbours import mid_step_neighbours
from parrt.kernels.solve import solve_sliding_batch

__all__ = ["EDGE_SUBSTEPS", "brush_layer_step", "layer_step", "layer_work"]


@njit(cache=True, error_model="numpy")
def brush_layer_step(kinematics, flags, pass_energy, wear_mass, theta_index, x_position,
                     y_position, pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale,
                     lead_edge,
                     trail_edge, contact_length, edge_band, mass, stiffness, damping, area,
                     width, coupling, slip_x, slip_y, yaw_rate, rolling_speed, travel_speed, dt,
                     friction_code, friction_params, friction_table, wear_code, wear_params, rho,
                     land_ratio, old, totals):
    """Advance every brush in the patch window by one step and sum the contact forces.

    Each brush tip (modal mass, shear spring and damper to its base, springs to its neighbours;
    a nearly critically damped oscillator whose period, about 1 ms, is only a few steps) moves
    at one velocity through the step, found implicitly by the trapezoidal rule: its spring
    acts with the mean of the start and end deflections, and a sliding tip's step velocity is
    the mean of its start and end velocities. A sticking tip is at rest through the step, its
    inertia taken by backward Euler (a tip caught by friction stops at once). Everything the
    step's forces depend on (footprint pressure, friction limit, base velocity, lever arms) is
    taken at the brush's position at mid-step. The update is second order in the step, stores
    the elastic and (sliding) kinetic energy exactly, and loses only the kinetic energy of
    tips that friction catches (:func:`end_velocity`), reported as numerical power so that
    the energy balance closes. Neighbour coupling is implicit in the brush's own
    deflection and explicit in its neighbours' (Jacobi), taken at mid-step as predicted from
    the step's start, ``u + dt/2 (v - v_base)``. Brushes near the patch edges, within
    ``edge_band`` inside a row's leading or trailing edge, are advanced in ``EDGE_SUBSTEPS``
    sub-steps at their own positions: there the friction limit changes within a step, and at
    the trailing edge the brushes snap back. Stick/slip is a return mapping on the friction
    disc: with the tip stuck, the implicit update gives the force needed to stick; when that
    exceeds ``mu_s F_n`` the brush slides with ``mu_d(p, s) F_n`` opposite the sliding
    velocity, the speed ``s`` solving the same implicit update (:func:`sliding_speed`). A
    brush whose mid-step position has entered the patch starts undeformed with its tip moving
    with its base and is advanced only for the time since it crossed the edge (from the middle
    of that time); a brush whose mid-step position has left releases its elastic and vibration
    energy (:func:`release_brush`) and starts anew.

    The brushes of a step are independent (the neighbours enter through their predicted
    deflections), which the evaluation uses: the sliding brushes of whole steps are collected
    and their speeds solved together (:func:`solve_sliding_batch`, the same iteration), then
    finished; the per-row constants of a whole step's implicit update are computed once; and
    a brush out of the patch whose positions in the step all lie beyond its row's ends is
    skipped before any interpolation.

    Parameters
    ----------
    kinematics : float64[n_theta, n_y, N_KINEMATICS]
        Tip displacement relative to the base [m] and tip velocity over the road [m/s]; updated.
    flags : int8[n_theta, n_y]
        OUT or IN the patch; updated.
    pass_energy, wear_mass : float64[n_theta, n_y]
        Frictional energy of the current pass [J] and accumulated lost mass [kg]; updated.
    theta_index : int64[n_w]
        Circumferential indices of the brushes in the window around the patch: consecutive
        around the belt (modulo ``n_theta``), shorter than the belt.
    x_position : float64[n_w]
        Their positions along the patch at the end of the step [m].
    y_position : float64[n_y]
        Lateral positions of the rows [m].
    pressure_grid : float64[n_x, n_y]
        Nominal contact pressure on the footprint grid [Pa].
    factor_grid : float64[n_x, n_y]
        :func:`pressure_factor_grid` of the pressure grid.
    grid_x0, grid_dx : float
        First abscissa and spacing of the footprint grid [m].
    pressure_scale : float
        Multiplies the footprint pressure (current load over footprint load) [-].
    lead_edge, trail_edge, contact_length : float64[n_y]
        Front and rear ends and length of each row's contact [m].
    edge_band : float
        Width of the sub-stepped band at each edge [m].
    mass, stiffness, damping, area, width : float64[n_y]
        Per-row brush modal mass [kg], shear stiffness [N/m], damping [N s/m], rubber area [m2]
        and rubber width [m].
    coupling : float64[2]
        Stiffness of the spring to each neighbour around (index 0) and to each neighbour
        across (index 1), as fractions of the brush's own shear stiffness [-]
        (:func:`parrt.grid.coupling_ratios`).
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
        Law codes (:data:`parrt.kernels.friction.FRICTION_CODES`,
        :data:`parrt.kernels.wear.WEAR_CODES`).
    friction_params, wear_params : float64[:]
        Their packed parameters (:meth:`parrt.laws.Law.pack`).
    friction_table : float64[:, 2]
        :func:`friction_table` of the friction law.
    rho, land_ratio : float
        Tread density [kg/m3]; rubber share of the nominal area [-].
    old : float64[n_w, n_y, 2]
        Work array (start-of-step deflections of the window).
    totals : float64[N_TOTALS]
        Out: Fx, Fy, Mz, Fz, Mx about the contact centre [N, N m], frictional power, damping
        power [W], energy released at exit [J], wear mass of the step [kg], sliding and contact
        counts, the power the belt's motion puts into the brushes and the numerical power [W].
    """
    if coupling[0] > 0.0 or coupling[1] > 0.0:
        mid_step_neighbours(old, kinematics, flags, theta_index, x_position, y_position, slip_x,
                            slip_y, yaw_rate, rolling_speed, dt, trail_edge,
                            np.empty(theta_index.shape[0]))
    layer_step(
        (kinematics, flags, pass_energy, wear_mass), (theta_index, x_position, y_position),
        (pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge, trail_edge,
         contact_length), edge_band, (mass, stiffness, damping, area, width, coupling),
        (slip_x, slip_y, yaw_rate, rolling_speed, travel_speed), dt,
        (friction_code, friction_params, friction_table, wear_code, wear_params, rho,
         land_ratio), old, totals, layer_work(theta_index.shape[0], kinematics.shape[1]), 0,
        (x_position, 0.0, 0.0))


@njit(cache=True, error_model="numpy")
def layer_work(n_w, n_y):
    """Work arrays of :func:`layer_step` for a window of ``n_w`` by ``n_y`` brushes.

    Parameters
    ----------
    n_w
        Brushes of the window around the belt.
    n_y
        Rows.
    """
    capacity = n_w * n_y
    return (np.empty((capacity, 3), dtype=np.int64), np.empty((SLIDE_FIELDS, capacity)),
            np.empty((SOLVE_WORK_FIELDS, capacity)), np.empty(capacity, dtype=np.int64))


@njit(cache=True, error_model="numpy")
def layer_step(state, window, footprint, edge_band, brushes, motion, dt, laws, old, totals,
               work, part, band):
    """:func:`brush_layer_step` with its arguments grouped and its work arrays
    (:func:`layer_work`) given, so that a time loop allocates them once.

    ``part`` 0 advances every brush of the window; 1 only those outside the trailing band, 2
    only those inside it: a brush is in the band when its position at the end of the whole
    step, ``member_x``, lies within ``member_travel`` behind and ``band_width`` before its
    row's trailing edge (:func:`parrt.kernels.loop.advance_tyre` sub-steps the band). The
    neighbours' deflections are those in ``old``
    (:func:`parrt.kernels.neighbours.neighbour_prediction`, by the caller).

    Parameters
    ----------
    state : tuple
        ``(kinematics, flags, pass_energy, wear_mass)`` of :func:`brush_layer_step`; updated.
    window : tuple
        ``(theta_index, x_position, y_position)`` of :func:`brush_layer_step`.
    footprint : tuple
        ``(pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge,
        trail_edge, contact_length)`` of :func:`brush_layer_step`.
    edge_band : float
        Width of the sub-stepped band at each edge [m].
    brushes : tuple
        ``(mass, stiffness, damping, area, width, coupling)`` of :func:`brush_layer_step`.
    motion : tuple
        ``(slip_x, slip_y, yaw_rate, rolling_speed, travel_speed)`` of
        :func:`brush_layer_step` [m/s, m/s, rad/s, m/s, m/s].
    dt : float
        Step [s].
    laws : tuple
        ``(friction_code, friction_params, friction_table, wear_code, wear_params, rho,
        land_ratio)`` of :func:`brush_layer_step`.
    old : float64[n_w, n_y, 2]
        The neighbours' deflections [m].
    totals : float64[N_TOTALS]
        Out: the step's totals, as of :func:`brush_layer_step`.
    work : tuple
        ``(slide_index, slide, solve_work, pending)``, :func:`layer_work`.
    part : int
        Which brushes: 0 all, 1 outside the trailing band, 2 inside it.
    band : tuple
        ``(member_x, member_travel, band_width)``: positions of the window at the end of the
        whole step [m], and how far behind [m] and before [m] its row's trailing edge a brush
        is in the band.
    """
    kinematics, flags, pass_energy, wear_mass = state
    theta_index, x_position, y_position = window
    (pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale, lead_edge, trail_edge,
     contact_length) = footprint
    coupling = brushes[5]
    slip_x, slip_y, yaw_rate, rolling_speed, travel_speed = motion
    friction_code, friction_params, friction_table = laws[0], laws[1], laws[2]
    slide_index, slide, solve_work, pending = work
    member_x, member_travel, band_width = band
    n_y = kinematics.shape[1]
    n_w = theta_index.shape[0]
    coupled = coupling[0] > 0.0 or coupling[1] > 0.0
    rows = row_constants(brushes, contact_length, travel_speed, dt, n_y)
    speed_shape = log_speed_shape(friction_code, friction_params)
    band_low, band_high = band_limits(part, trail_edge, member_travel, band_width)
    edges = (lead_edge, trail_edge, edge_band)
    travel = abs(rolling_speed) * dt
    slides = (slide_index, slide)
    # the brushes' terms summed in registers; the sliding brushes of whole steps are collected
    # and solved together (independent solves overlap in the processor), then closed
    sums = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    n_slide = 0
    for w in range(n_w):
        if part == 2 and not band_low < member_x[w] < band_high:
            continue
        i = theta_index[w]
        x_end = x_position[w]
        for j in range(n_y):
            n_sub = brush_substeps(part, flags[i, j], j, x_end, member_x[w], edges,
                                   (member_travel, band_width), travel)
            if n_sub == 0:
                continue
            h_sub = dt / n_sub
            neighbours = (0.0, 0.0, 0.0, 0.0)
            if coupled:
                neighbours = neighbour_sums(old, w, j, n_w, n_y)
            for sub in range(n_sub):
                # the brush moves through the patch at the rolling speed within the step
                x_step = x_end + rolling_speed * h_sub * (n_sub - 1 - sub)
                deferred, terms = brush_substep(state, footprint, brushes, motion, laws, rows,
                                                neighbours, slides, i, j, w, y_position[j],
                                                x_step, h_sub, n_sub, dt, n_slide, speed_shape)
                if deferred:
                    n_slide += 1
                sums = add_terms(sums, terms)
    solve_sliding_batch(friction_code, friction_params, friction_table, speed_shape[0],
                        speed_shape[1], n_slide, slide, solve_work, pending)
    for b in range(n_slide):
        i, j, w, terms = close_slide(state, brushes, laws, rows[5], slides, solve_work,
                                     y_position, slip_x, yaw_rate, b)
        sums = add_terms(sums, terms)
    write_totals(sums, dt, totals)
