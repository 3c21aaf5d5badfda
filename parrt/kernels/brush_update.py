"""numba kernels of one brush's update over a step: the per-row constants of the implicit
update, and the arithmetic that closes a brush once its stick/slip state and sliding speed are
known (its new state and its terms of the step's totals), shared by the brushes closed within
the window loop and those closed after the batch solve of
:func:`parrt.kernels.brush.advance_blocks`.

The per-brush functions take and return scalars only and are inlined by numba
(``inline="always"``): an array argument costs a reference count at every call, which at
every brush halves the layer's speed. A brush's terms are a tuple in the order of the
``TOTAL_*`` slots of :mod:`parrt.kernels.layout`: time integrals over the (sub-)step of
forces and moments [N s, N m s] and powers [J], the exit energy [J], the wear mass [kg], the
sliding and contact times [s] and the numerical loss [J].

Conventions: ISO 8855 axes at the contact centre (x forward, y left, z up); forces are those of
the road on the tyre; SI units throughout. Twin: the per-brush update of
``tests/reference/brush_numpy.py``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from parrt.kernels.layout import N_TOTALS, TOTAL_EXIT_ENERGY, TOTAL_WEAR_MASS
from parrt.kernels.patch import end_velocity

# the patch edges, where the pressure changes fastest, are sub-stepped this many times
EDGE_SUBSTEPS = 2


@njit(cache=True, error_model="numpy")
def row_constants(brushes, contact_length, travel_speed, dt, n_y):
    """Per-row constants of a step's implicit update: the neighbour springs (two around, one
    per row beside) and the terms of a whole step.

    Parameters
    ----------
    brushes : tuple
        ``(mass, stiffness, damping, area, width, coupling)`` of
        :func:`parrt.kernels.brush.brush_layer_step` [kg, N/m, N s/m, m2, m, -].
    contact_length : float64[n_y]
        Length of each row's contact [m].
    travel_speed : float
        Speed of the patch over the road [m/s].
    dt : float
        Step [s].
    n_y : int
        Rows.

    Returns
    -------
    tuple of float64[n_y]
        Stiffness to each neighbour around and across [N/m], the total stiffness on the tip
        [N/m], ``m / dt`` [kg/s], the viscous term ``K_total dt / 2 + c`` [N s/m] and the
        rubber area swept per second per unit contact length (the wear laws' coverage) [m/s].
    """
    mass, stiffness, damping, area, width, coupling = brushes
    coupled = coupling[0] > 0.0 or coupling[1] > 0.0
    k_around_row = np.empty(n_y)
    k_across_row = np.empty(n_y)
    k_total_row = np.empty(n_y)
    m_h_row = np.empty(n_y)
    viscous_row = np.empty(n_y)
    covered_row = np.empty(n_y)
    for j in range(n_y):
        k = stiffness[j]
        k_around_row[j] = coupling[0] * k
        k_across_row[j] = coupling[1] * k
        k_total_row[j] = k
        if coupled:
            n_across = (1 if j > 0 else 0) + (1 if j < n_y - 1 else 0)
            k_total_row[j] = k + 2 * k_around_row[j] + n_across * k_across_row[j]
        m_h_row[j] = mass[j] / dt
        viscous_row[j] = 0.5 * k_total_row[j] * dt + damping[j]
        covered_row[j] = 0.0
        if contact_length[j] > 0.0:
            covered_row[j] = (area[j] / width[j]) * travel_speed / contact_length[j]
    return k_around_row, k_across_row, k_total_row, m_h_row, viscous_row, covered_row


@njit(cache=True, error_model="numpy")
def band_limits(part, trail_edge, member_travel, band_width):
    """Bounds of the trailing band over all rows [m]: a window brush whose end-of-step
    position lies outside them is in no row's band (``part`` 2 only; else infinite).

    Parameters
    ----------
    part : int
        Which brushes: 0 all, 1 outside the trailing band, 2 inside it.
    trail_edge : float64[n_y]
        Rear end of each row's contact [m].
    member_travel, band_width : float
        How far behind [m] and before [m] its row's trailing edge a brush is in the band.
    """
    band_low = np.inf
    band_high = -np.inf
    if part == 2:
        for j in range(trail_edge.shape[0]):
            band_low = min(band_low, trail_edge[j] - member_travel)
            band_high = max(band_high, trail_edge[j] + band_width)
    return band_low, band_high


@njit(inline="always", error_model="numpy")
def close_brush(sticks, speed, mu, normal_force, drive_x, drive_y, drive, start, base_x, base_y,
                h, x, y, mass, damping):
    """Close a brush's (sub-)step once its stick/slip state and sliding speed are known: its
    state at the end, its frictional power and its terms of the totals (the wear mass still
    zero: it depends on the pass energy that the power adds, :func:`with_wear`).

    A sticking tip is at rest through the step, held by the force that keeps it stuck; a
    sliding one moves at ``speed`` along the sliding drive, the friction ``mu F_n`` against
    it; either way its deflection grows by ``h`` times its velocity relative to its base, and
    its end velocity is :func:`parrt.kernels.patch.end_velocity`.

    Parameters
    ----------
    sticks : bool
        Whether the tip sticks (then ``speed``, ``mu`` and ``drive`` are unused).
    speed, mu : float
        Sliding speed [m/s] and dynamic friction coefficient [-] of a sliding tip.
    normal_force : float
        The brush's normal force [N].
    drive_x, drive_y, drive : float
        The force that keeps the tip stuck, or, sliding, the sliding drive, and its length [N].
    start : tuple
        ``(u_x, u_y, v_x, v_y)``: the deflection [m] and tip velocity [m/s] at the start.
    base_x, base_y : float
        Velocity of the brush's base over the road [m/s].
    h : float
        The (sub-)step the brush is advanced for [s].
    x, y : float
        Its position at mid-(sub-)step, the lever arms of the moments [m].
    mass, damping : float
        Its tip's modal mass [kg] and damping [N s/m].

    Returns
    -------
    end_state : tuple of float
        ``(u_x, u_y, v_x, v_y)`` at the end [m, m, m/s, m/s].
    power : float
        Frictional power [W].
    terms : tuple of float
        The brush's terms of the totals, in the order of the ``TOTAL_*`` slots.
    """
    u_x, u_y, v_x, v_y = start
    if sticks:
        new_vx = 0.0
        new_vy = 0.0
        force_x = -drive_x
        force_y = -drive_y
        power = 0.0
        sliding = 0.0
    else:
        along_x = drive_x / drive
        along_y = drive_y / drive
        new_vx = speed * along_x
        new_vy = speed * along_y
        force_x = -mu * normal_force * along_x
        force_y = -mu * normal_force * along_y
        power = mu * normal_force * speed
        sliding = h
    rate_x = new_vx - base_x
    rate_y = new_vy - base_y
    rate2 = rate_x * rate_x + rate_y * rate_y
    end_vx, end_vy, lost_kinetic = end_velocity(sticks, new_vx, new_vy, v_x, v_y, base_x,
                                                base_y, mass)
    # the TOTAL_* order: Fx, Fy, Mz, Fz, Mx, friction, damping, exit, wear, sliding, contact,
    # input, numerical; x - y is x + (-y), to the bit
    terms = (force_x * h, force_y * h, (x * force_y - y * force_x) * h, normal_force * h,
             y * normal_force * h, power * h, damping * rate2 * h, 0.0, 0.0, sliding, h,
             -((force_x * base_x + force_y * base_y) * h), lost_kinetic)
    return (u_x + h * rate_x, u_y + h * rate_y, end_vx, end_vy), power, terms


@njit(inline="always", error_model="numpy")
def with_wear(terms, wear_mass):
    """A brush's terms with its wear mass [kg] in the ``TOTAL_WEAR_MASS`` slot.

    Parameters
    ----------
    terms : tuple of float
        The terms, in the order of the ``TOTAL_*`` slots.
    wear_mass : float
        The mass the brush lost in the step [kg].
    """
    return (terms[0], terms[1], terms[2], terms[3], terms[4], terms[5], terms[6], terms[7],
            wear_mass, terms[9], terms[10], terms[11], terms[12])


@njit(inline="always", error_model="numpy")
def add_terms(sums, terms):
    """``sums + terms`` slot by slot, for thirteen running sums kept in registers (an array of
    sums would go through memory on every addition).

    Parameters
    ----------
    sums, terms : tuple of float
        Running sums and a brush's terms, in the order of the ``TOTAL_*`` slots.
    """
    return (sums[0] + terms[0], sums[1] + terms[1], sums[2] + terms[2], sums[3] + terms[3],
            sums[4] + terms[4], sums[5] + terms[5], sums[6] + terms[6], sums[7] + terms[7],
            sums[8] + terms[8], sums[9] + terms[9], sums[10] + terms[10],
            sums[11] + terms[11], sums[12] + terms[12])


@njit(cache=True, error_model="numpy")
def write_totals(sums, exit_energy, dt, totals):
    """The step's totals from the sums of its brushes' terms: time averages over the step,
    but the exit energy [J] and the wear mass [kg], which are the step's own.

    Parameters
    ----------
    sums : tuple of float
        The sums, in the order of the ``TOTAL_*`` slots (the exit energy's slot unused).
    exit_energy : float
        The energy the brushes leaving the patch released [J].
    dt : float
        Step [s].
    totals : float64[N_TOTALS]
        Out: the totals of :func:`parrt.kernels.brush.brush_layer_step`.
    """
    for field in range(N_TOTALS):
        totals[field] = sums[field] / dt
    totals[TOTAL_EXIT_ENERGY] = exit_energy
    totals[TOTAL_WEAR_MASS] = sums[TOTAL_WEAR_MASS]
