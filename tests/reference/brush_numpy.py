"""Pure-numpy twin of the brush layer, :mod:`parrt.kernels.brush`, from its documented algorithm.

One step of the brushes in the patch window (``brush_layer_step``), vectorised over window
entries and rows. Per brush, as documented:

* the tip (modal mass ``m``, shear spring ``K`` and damper ``c`` to its base, springs
  ``coupling[0] K`` to its two neighbours around and ``coupling[1] K`` to those across) moves
  at one velocity ``v'`` through the step: ``m (v' - v) / h = -K_total u_mid + coupling[0]
  K around_mid + coupling[1] K across_mid - c (v' - v_base) + F`` (``K_total`` the shear
  spring and all neighbour springs) for a stuck
  tip (``v' = 0``, it ends at rest), ``2 m (v' - v) / h = ...`` for a sliding one, whose
  end velocity is ``2 v' - v`` (at rest if that points against ``v'``), with the spring at
  mid-step, ``u_mid = u + h/2 (v' - v_base)``, and ``u`` advanced by ``h (v' - v_base)``;
  the neighbours' deflections are predicted for mid-step from the step's start (Jacobi with
  a predictor: ``u + dt/2 (v - v_base)`` at the neighbour's mid-step position, zero for one
  out of contact), a circumferential neighbour outside the window counting as undeformed;
* pressure, friction factor, base velocity and lever arms are taken at the brush's mid-step
  (or mid-sub-step) position;
* brushes within ``edge_band`` inside a row's edges, or within one step's travel outside them,
  take :data:`EDGE_SUBSTEPS` sub-steps at their own positions, earlier sub-steps further along
  the rolling direction;
* a sub-step at zero footprint pressure (at its mid position) releases a brush in contact
  (its elastic and vibration energy is counted as exit energy) and skips one out of contact;
* a brush out of contact that finds pressure enters undeformed, its tip moving with its base,
  and is advanced only for the time since it crossed the edge (at least 1e-3 of the
  sub-step), at the position half that time before the sub-step's end (skipped if the
  pressure there is zero);
* stick/slip is a return mapping: the force that keeps the tip stuck, ``drive``, is compared
  with ``mu_s F_n``; above it the tip slides along the sliding drive (``drive + m v / h``,
  admittance ``Y + m / h``) at the speed solving ``Y s + mu_d(p, s) F_n = |drive|``;
* the frictional energy of the pass and the wear are accumulated, and the totals (forces,
  moments about the contact centre, powers, counts) are time averages over the step.

All loops are over the (at most four) sub-steps; the brushes of a sub-step are handled with
masks.
"""

from __future__ import annotations

import numpy as np

from parrt.kernels.layout import (
    IN,
    N_TOTALS,
    OUT,
    TOTAL_CONTACT,
    TOTAL_DAMPING_POWER,
    TOTAL_EXIT_ENERGY,
    TOTAL_FRICTION_POWER,
    TOTAL_FX,
    TOTAL_FY,
    TOTAL_FZ,
    TOTAL_INPUT_POWER,
    TOTAL_MX,
    TOTAL_MZ,
    TOTAL_NUMERICAL_POWER,
    TOTAL_SLIDING,
    TOTAL_WEAR_MASS,
    UX,
    UY,
    VX,
    VY,
)
from tests.reference.friction_numpy import static_coefficient
from tests.reference.neighbours_numpy import in_band
from tests.reference.patch_numpy import nominal_pressure, release_energy
from tests.reference.solve_numpy import sliding_speed
from tests.reference.wear_numpy import wear_mass_increment

EDGE_SUBSTEPS = 2
ENTRY_MIN_FRACTION = 1e-3
"""An entering brush is advanced for at least this fraction of its sub-step."""


def _neighbour_sums(start: np.ndarray, theta_index: np.ndarray, n_theta: int
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sums of the start-of-step deflections of each window brush's neighbours around and
    across, and how many lateral neighbour springs it has (the two circumferential ones it
    always has)."""
    n_w, n_y = start.shape[:2]
    around = np.zeros_like(start)
    across = np.zeros_like(start)
    count = np.zeros((n_w, n_y), dtype=np.int64)
    across[:, 1:] += start[:, :-1]
    across[:, :-1] += start[:, 1:]
    count[:, 1:] += 1
    count[:, :-1] += 1
    where_in_window = np.full(n_theta, -1, dtype=np.int64)
    where_in_window[theta_index] = np.arange(n_w)
    for offset in (-1, 1):
        other = where_in_window[(theta_index + offset) % n_theta]
        present = other >= 0
        around[present] += start[other[present]]
    return around, across, count


def brush_layer_step(kinematics, flags, pass_energy, wear_mass, theta_index, x_position,
                     y_position, pressure_grid, factor_grid, grid_x0, grid_dx, pressure_scale,
                     lead_edge, trail_edge, contact_length, edge_band, mass, stiffness, damping,
                     area, width, coupling, slip_x, slip_y, yaw_rate, rolling_speed,
                     travel_speed, dt, friction_code, friction_params, friction_table,
                     wear_code, wear_params, rho, land_ratio, old=None,
                     totals=None, part=0, member_x=None, member_travel=0.0, band_width=0.0,
                     predicted=None) -> np.ndarray:
    """Advance the brushes of the patch window by one step; return the step's totals.

    Same arguments and in-place updates as :func:`parrt.kernels.brush_layer_step` (whose
    docstring lists them); the work array ``old`` is accepted and left alone. ``part``,
    ``member_x``, ``member_travel`` and ``band_width`` select the brushes as in
    :func:`parrt.kernels.layer_step`; ``predicted`` (window x rows x 2), when given, are the
    neighbours' deflections (:func:`neighbour_prediction`) instead of the mid-step ones.
    The window's circumferential indices must be distinct.

    Returns
    -------
    numpy.ndarray
        ``N_TOTALS`` values, also written into ``totals`` when it is given.
    """
    theta_index = np.asarray(theta_index, dtype=np.int64)
    if np.unique(theta_index).size != theta_index.size:
        raise ValueError("the twin needs distinct window indices")
    n_theta, n_y = kinematics.shape[:2]
    n_w = theta_index.size
    shape = (n_w, n_y)
    rows = np.broadcast_to(np.arange(n_y), shape)

    def per_row(values):
        return np.broadcast_to(np.asarray(values, dtype=np.float64)[None, :], shape)

    kin = kinematics[theta_index].astype(np.float64)
    flag = flags[theta_index].astype(np.int64)
    energy = pass_energy[theta_index].astype(np.float64)
    lost = wear_mass[theta_index].astype(np.float64)

    x_end = np.broadcast_to(np.asarray(x_position, dtype=np.float64)[:, None], shape)
    y = per_row(y_position)
    m, k, c = per_row(mass), per_row(stiffness), per_row(damping)
    a, b = per_row(area), per_row(width)
    lead, trail = per_row(lead_edge), per_row(trail_edge)
    length = per_row(contact_length)
    k_around, k_across = coupling[0] * k, coupling[1] * k
    if coupling[0] > 0.0 or coupling[1] > 0.0:
        if predicted is None:
            x_mid = x_end + 0.5 * rolling_speed * dt
            base_mid = np.stack([slip_x - yaw_rate * y, slip_y + yaw_rate * x_mid], axis=-1)
            predicted = np.where((flag != OUT)[..., None],
                                 kin[..., :2] + 0.5 * dt * (kin[..., 2:] - base_mid), 0.0)
        around, across, count = _neighbour_sums(predicted, theta_index, n_theta)
        k_total = k + 2 * k_around + count * k_across
    else:
        around = across = np.zeros((n_w, n_y, 2))
        k_total = k
    # the neighbours' pull on the tip
    neighbours = k_around[..., None] * around + k_across[..., None] * across

    travel = abs(rolling_speed) * dt
    near_edge = (((trail - travel < x_end) & (x_end < trail + edge_band))
                 | ((lead - edge_band < x_end) & (x_end < lead + travel)))
    n_sub = np.where(near_edge, EDGE_SUBSTEPS, 1)
    member = np.ones(shape, dtype=bool)
    if part != 0:
        member = in_band(member_x, trail, member_travel, band_width) == (part == 2)
    h_sub = dt / n_sub
    with np.errstate(divide="ignore", invalid="ignore"):
        covered = np.where(length > 0.0, (a / b) * travel_speed / length, 0.0)
    base_x = slip_x - yaw_rate * y

    acc = np.zeros(N_TOTALS)  # time integrals over the step (exit energy and wear as is)
    for sub in range(EDGE_SUBSTEPS):
        active = (sub < n_sub) & member
        if not active.any():
            break
        x_step = x_end + rolling_speed * h_sub * (n_sub - 1 - sub)
        x = x_step + 0.5 * rolling_speed * h_sub
        nominal = nominal_pressure(pressure_grid, grid_x0, grid_dx, pressure_scale, x, rows)

        leaving = active & (nominal <= 0.0) & (flag != OUT)
        if leaving.any():
            acc[TOTAL_EXIT_ENERGY] += release_energy(
                kin[leaving], k[leaving], m[leaving], base_x[leaving],
                slip_y + yaw_rate * x[leaving]).sum()
            kin[leaving] = 0.0
            energy[leaving] = 0.0
            flag[leaving] = OUT

        # entering brushes count the time since they crossed the edge, from its middle
        entering_all = active & (nominal > 0.0) & (flag == OUT)
        with np.errstate(divide="ignore", invalid="ignore"):
            if rolling_speed > 0.0:
                since_edge = np.minimum(h_sub, np.maximum((lead - x_step) / rolling_speed, 0.0))
            elif rolling_speed < 0.0:
                since_edge = np.minimum(h_sub,
                                        np.maximum((trail - x_step) / rolling_speed, 0.0))
            else:
                since_edge = h_sub
        h_all = np.where(entering_all, np.maximum(since_edge, ENTRY_MIN_FRACTION * h_sub),
                         h_sub)
        partial = entering_all & (h_all < h_sub)
        if partial.any():
            x = np.where(partial, x_step + 0.5 * rolling_speed * h_all, x)
            nominal = np.where(partial, nominal_pressure(pressure_grid, grid_x0, grid_dx,
                                                         pressure_scale, x, rows), nominal)

        on = active & (nominal > 0.0)
        if not on.any():
            continue
        # the brushes in contact in this sub-step, as flat arrays
        xs, bx, by = x[on], base_x[on], slip_y + yaw_rate * x[on]
        normal = nominal[on] * a[on] / land_ratio
        entering = flag[on] == OUT
        state = kin[on]
        h = h_all[on]
        ux = np.where(entering, 0.0, state[:, UX])
        uy = np.where(entering, 0.0, state[:, UY])
        vx = np.where(entering, bx, state[:, VX])
        vy = np.where(entering, by, state[:, VY])
        pass_e = np.where(entering, 0.0, energy[on])

        mj, kt, cj = m[on], np.broadcast_to(k_total, shape)[on], c[on]
        m_h = mj / h
        viscous = 0.5 * kt * h + cj
        admittance = m_h + viscous
        drive_x = m_h * vx - kt * ux + neighbours[on][:, 0] + viscous * bx
        drive_y = m_h * vy - kt * uy + neighbours[on][:, 1] + viscous * by
        drive = np.hypot(drive_x, drive_y)
        factor = nominal_pressure(factor_grid, grid_x0, grid_dx, 1.0, xs, rows[on])
        limit = static_coefficient(friction_code, friction_params, factor) * normal
        slide = drive > limit
        # a sliding tip's inertia by the trapezoidal rule
        drive_x = np.where(slide, drive_x + m_h * vx, drive_x)
        drive_y = np.where(slide, drive_y + m_h * vy, drive_y)
        admittance = np.where(slide, admittance + m_h, admittance)
        drive = np.where(slide, np.hypot(drive_x, drive_y), drive)

        speed = np.zeros(drive.shape)
        mu = np.zeros(drive.shape)
        if slide.any():
            guess = np.where(entering, 0.0, np.hypot(vx, vy))
            speed[slide], mu[slide] = sliding_speed(
                friction_code, friction_params, friction_table, factor[slide], normal[slide],
                admittance[slide], drive[slide], guess[slide])
        with np.errstate(divide="ignore", invalid="ignore"):
            along_x = np.where(slide, drive_x / drive, 0.0)
            along_y = np.where(slide, drive_y / drive, 0.0)
        new_vx = speed * along_x
        new_vy = speed * along_y
        force_x = np.where(slide, -mu * normal * along_x, -drive_x)
        force_y = np.where(slide, -mu * normal * along_y, -drive_y)
        power = mu * normal * speed

        rate_x, rate_y = new_vx - bx, new_vy - by
        rate2 = rate_x ** 2 + rate_y ** 2
        end_x, end_y = 2.0 * new_vx - vx, 2.0 * new_vy - vy
        moving = slide & (end_x * new_vx + end_y * new_vy > 0.0)
        caught = slide & ~moving
        lost_kinetic = np.where(
            slide, 0.0, 0.5 * mj * (vx ** 2 + vy ** 2)) + np.where(
            caught, 0.5 * mj * ((end_x - bx) ** 2 + (end_y - by) ** 2 - bx ** 2 - by ** 2), 0.0)
        end_x, end_y = np.where(moving, end_x, 0.0), np.where(moving, end_y, 0.0)
        acc[TOTAL_NUMERICAL_POWER] += np.sum(lost_kinetic)
        kin[on] = np.column_stack([ux + h * rate_x, uy + h * rate_y, end_x, end_y])
        flag[on] = IN
        pass_e = pass_e + power * h
        energy[on] = pass_e
        dm = wear_mass_increment(wear_code, wear_params, power, normal, a[on], b[on], speed,
                                 covered[on], pass_e, rho, h)
        lost[on] += dm

        acc[TOTAL_FX] += np.sum(force_x * h)
        acc[TOTAL_FY] += np.sum(force_y * h)
        acc[TOTAL_MZ] += np.sum((xs * force_y - y[on] * force_x) * h)
        acc[TOTAL_FZ] += np.sum(normal * h)
        acc[TOTAL_MX] += np.sum(y[on] * normal * h)
        acc[TOTAL_FRICTION_POWER] += np.sum(power * h)
        acc[TOTAL_DAMPING_POWER] += np.sum(cj * rate2 * h)
        acc[TOTAL_INPUT_POWER] -= np.sum((force_x * bx + force_y * by) * h)
        acc[TOTAL_WEAR_MASS] += np.sum(dm)
        acc[TOTAL_SLIDING] += np.sum(h[slide])
        acc[TOTAL_CONTACT] += np.sum(h)

    kinematics[theta_index] = kin
    flags[theta_index] = flag.astype(flags.dtype)
    pass_energy[theta_index] = energy
    wear_mass[theta_index] = lost

    out = acc / dt
    out[TOTAL_EXIT_ENERGY] = acc[TOTAL_EXIT_ENERGY]
    out[TOTAL_WEAR_MASS] = acc[TOTAL_WEAR_MASS]
    if totals is not None:
        totals[:] = out
    return out
