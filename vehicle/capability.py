"""Quasi-static analysis of the car: load transfer, linear handling, and what it can do.

Plain functions with SI arguments. They serve three purposes: the physics tests (static loads,
load transfer, understeer gradient), the check of a track against the car before a run, and the
drivable speed profile the driver plans on where the track asks for more than the car gives.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vehicle.parameters import VehicleParameters
from vehicle.tyre import TableTyre


def roll_gradient(v: VehicleParameters) -> float:
    """Steady roll angle per lateral acceleration [rad s2 m-1] (ISO: + in a left turn)."""
    h_arm = v.sprung_cg_height - v.roll_axis_height
    k_total = v["roll_stiffness_front"] + v["roll_stiffness_rear"]
    return v.sprung_mass * h_arm / (k_total - v.sprung_mass * v["gravity"] * h_arm)


def lateral_load_transfer(v: VehicleParameters, ay: float | np.ndarray) -> tuple:
    """Load moved to the outer wheel of each axle [N] in steady cornering at ``ay`` [m/s2].

    The quasi-static formula (Milliken & Milliken 1995, ch. 18; Gillespie 1992, ch. 7): elastic
    transfer shared by the roll stiffnesses, geometric transfer through the roll centres, direct
    transfer of the unsprung masses::

        dW_f = ay / t_f * (K_f * phi / ay + m_s * b / l * h_f + 2 m_uf * r_l)

    Returns
    -------
    (front, rear)
        Positive values load the right wheels when ``ay`` > 0 (a left turn).
    """
    ay = np.asarray(ay, dtype=float)
    phi = roll_gradient(v) * ay
    a, b, l = v["cg_to_front_axle"], v.cg_to_rear_axle, v["wheelbase"]
    m_s, r_l = v.sprung_mass, v["loaded_radius"]
    front = (v["roll_stiffness_front"] * phi + m_s * ay * b / l * v["roll_centre_height_front"]
             + 2.0 * v["unsprung_mass_front"] * ay * r_l) / v["track_front"]
    rear = (v["roll_stiffness_rear"] * phi + m_s * ay * a / l * v["roll_centre_height_rear"]
            + 2.0 * v["unsprung_mass_rear"] * ay * r_l) / v["track_rear"]
    return front, rear


def wheel_loads(v: VehicleParameters, ax: float | np.ndarray, ay: float | np.ndarray
                ) -> np.ndarray:
    """Quasi-static tyre loads LF, RF, LR, RR [N] under ``ax``, ``ay`` [m/s2] (last axis)."""
    ax = np.asarray(ax, dtype=float)
    ay = np.asarray(ay, dtype=float)
    static = v.static_loads()
    d_long = 0.5 * v["mass"] * ax * v["cg_height"] / v["wheelbase"]
    d_front, d_rear = lateral_load_transfer(v, ay)
    return np.stack([static[0] - d_long - d_front, static[1] - d_long + d_front,
                     static[2] + d_long - d_rear, static[3] + d_long + d_rear], axis=-1)


@dataclass(frozen=True)
class AxleLinear:
    """Linear properties of one axle from the tyre table at static load.

    Attributes
    ----------
    cornering_stiffness : float
        Both tyres [N/rad].
    camber_stiffness : float
        Both tyres [N/rad].
    trail : float
        Pneumatic trail [m].
    roll_steer : float
        Axle steer (+ left) per roll angle [-].
    roll_camber : float
        Inclination (ISO) of each wheel per roll angle [-].
    """

    cornering_stiffness: float
    camber_stiffness: float
    trail: float
    roll_steer: float
    roll_camber: float


def axle_linear(v: VehicleParameters, tyre: TableTyre, axle: str) -> AxleLinear:
    """Linear axle characteristics (``axle`` is ``"front"`` or ``"rear"``)."""
    fz = v.static_loads()[0 if axle == "front" else 2]
    camber = v[f"camber_{axle}"]
    # left wheel inclination -camber, right +camber (ISO): average the two slopes
    c_alpha = tyre.cornering_stiffness(fz, -camber) + tyre.cornering_stiffness(fz, camber)
    c_gamma = 2.0 * tyre.camber_stiffness(fz)
    half_track = 0.5 * v[f"track_{axle}"]
    return AxleLinear(c_alpha, c_gamma, tyre.pneumatic_trail(fz),
                      v[f"toe_gain_{axle}"] * half_track,
                      1.0 + v[f"camber_gain_{axle}"] * half_track)


def understeer_gradient(v: VehicleParameters, tyre: TableTyre) -> float:
    """Linear single-track understeer gradient ``d steer / d ay`` [rad s2 m-1].

    From the axle cornering stiffnesses of the table at static load, with the pneumatic trails
    in the yaw balance, roll steer and roll camber (docs/vehicle.md derives it)::

        K = m (b + t_r) / (l' C_f) - m (a - t_f) / (l' C_r)
            + k_phi (G_f / C_f - G_r / C_r + e_r - e_f),   l' = l + t_r - t_f
    """
    f, r = axle_linear(v, tyre, "front"), axle_linear(v, tyre, "rear")
    a, b, l, m = v["cg_to_front_axle"], v.cg_to_rear_axle, v["wheelbase"], v["mass"]
    l_eff = l + r.trail - f.trail
    tyres = (m * (b + r.trail) / (l_eff * f.cornering_stiffness)
             - m * (a - f.trail) / (l_eff * r.cornering_stiffness))
    g_f = f.camber_stiffness * f.roll_camber
    g_r = r.camber_stiffness * r.roll_camber
    roll = roll_gradient(v) * (g_f / f.cornering_stiffness - g_r / r.cornering_stiffness
                               + r.roll_steer - f.roll_steer)
    return float(tyres + roll)


# ---- what the car can do ---------------------------------------------------------------------
@dataclass(frozen=True)
class Limits:
    """Peak tyre forces over load and the car's resistances, for the capability functions."""

    fz: np.ndarray
    peak_fy: np.ndarray
    peak_fx_drive: np.ndarray
    peak_fx_brake: np.ndarray
    axle_stiffness: tuple[float, float]

    @classmethod
    def of(cls, v: VehicleParameters, tyre: TableTyre) -> Limits:
        """Tabulate the tyre's peak forces at camber 0 over its load grid."""
        fz = tyre.fz
        peak_fy = np.array([tyre.peak_lateral(z) for z in fz])
        drive = np.array([tyre.peak_longitudinal(z, 1.0) for z in fz])
        brake = np.array([tyre.peak_longitudinal(z, -1.0) for z in fz])
        stiff = (axle_linear(v, tyre, "front").cornering_stiffness,
                 axle_linear(v, tyre, "rear").cornering_stiffness)
        return cls(fz, peak_fy, drive, brake, stiff)

    def peak(self, which: np.ndarray, fz: np.ndarray) -> np.ndarray:
        """Peak force [N] at loads ``fz``; beyond the grid the edge friction coefficient."""
        fz = np.maximum(np.asarray(fz, dtype=float), 0.0)
        clamped = np.clip(fz, self.fz[0], self.fz[-1])
        return np.interp(clamped, self.fz, which) * fz / clamped


def _resistance(v: VehicleParameters, speed, ay, limits: Limits):
    """Drag, rolling resistance and cornering drag (lateral force times slip angle) [N]."""
    drag = 0.5 * v["air_density"] * v["drag_area"] * speed**2
    rolling = v["rolling_resistance"] * v["mass"] * v["gravity"]
    a, b, l = v["cg_to_front_axle"], v.cg_to_rear_axle, v["wheelbase"]
    f_front = v["mass"] * ay * b / l
    f_rear = v["mass"] * ay * a / l
    cornering = f_front**2 / limits.axle_stiffness[0] + f_rear**2 / limits.axle_stiffness[1]
    return drag + rolling + cornering


def lateral_usage(v: VehicleParameters, limits: Limits, ax, ay) -> np.ndarray:
    """Largest share of an axle's peak lateral force that ``ax``, ``ay`` need [-]."""
    loads = wheel_loads(v, ax, ay)
    a, b, l = v["cg_to_front_axle"], v.cg_to_rear_axle, v["wheelbase"]
    need_f = np.abs(v["mass"] * np.asarray(ay) * b / l)
    need_r = np.abs(v["mass"] * np.asarray(ay) * a / l)
    cap_f = limits.peak(limits.peak_fy, loads[..., 0]) + limits.peak(limits.peak_fy,
                                                                      loads[..., 1])
    cap_r = limits.peak(limits.peak_fy, loads[..., 2]) + limits.peak(limits.peak_fy,
                                                                      loads[..., 3])
    return np.maximum(need_f / cap_f, need_r / cap_r)


def max_lateral(v: VehicleParameters, limits: Limits, ax=0.0) -> float:
    """Largest steady lateral acceleration [m/s2] the axles can hold at ``ax`` (bisection)."""
    lo, hi = 0.0, 3.0 * v["gravity"]
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        if float(lateral_usage(v, limits, ax, mid)) <= 1.0:
            lo = mid
        else:
            hi = mid
    return lo


def _ellipse(usage):
    return np.sqrt(np.clip(1.0 - np.asarray(usage) ** 2, 0.0, 1.0))


def max_drive(v: VehicleParameters, limits: Limits, speed, ay) -> tuple[np.ndarray, np.ndarray]:
    """Largest forward acceleration [m/s2] at ``speed`` [m/s] and ``ay`` [m/s2], and its cause.

    Cause codes: 0 traction (front tyres' friction ellipse), 1 axle torque, 2 power.
    """
    speed = np.asarray(speed, dtype=float)
    ay = np.asarray(ay, dtype=float)
    m = v["mass"]
    resist = _resistance(v, speed, ay, limits)
    power = v["max_power"] * v["driveline_efficiency"]
    torque_force = v["max_axle_torque"] / v["loaded_radius"]
    with np.errstate(divide="ignore"):
        power_force = np.where(speed > 0.0, power / np.maximum(speed, 1e-9), np.inf)
    ax = np.zeros_like(speed + ay)
    share = v["front_drive_share"]
    for _ in range(8):
        loads = wheel_loads(v, ax, ay)
        usage = lateral_usage(v, limits, ax, ay)
        driven = np.zeros_like(ax)
        if share > 0.0:
            driven += (limits.peak(limits.peak_fx_drive, loads[..., 0])
                       + limits.peak(limits.peak_fx_drive, loads[..., 1])) / share
        if share < 1.0:
            rear = (limits.peak(limits.peak_fx_drive, loads[..., 2])
                    + limits.peak(limits.peak_fx_drive, loads[..., 3])) / (1.0 - share)
            driven = rear if share == 0.0 else np.minimum(driven, rear)
        traction = driven * _ellipse(usage)
        force = np.minimum(np.minimum(traction, torque_force), power_force)
        ax = (force - resist) / m
    cause = np.where(force == traction, 0, np.where(force == torque_force, 1, 2))
    return ax, cause


def max_brake(v: VehicleParameters, limits: Limits, speed, ay) -> np.ndarray:
    """Largest deceleration [m/s2, > 0] at ``speed`` and ``ay`` with the fixed brake split."""
    speed = np.asarray(speed, dtype=float)
    ay = np.asarray(ay, dtype=float)
    m = v["mass"]
    beta = v["brake_front_share"]
    resist = _resistance(v, speed, ay, limits)
    torque_force = v["max_brake_torque"] / v["loaded_radius"]
    dec = np.zeros_like(speed + ay)
    for _ in range(8):
        loads = wheel_loads(v, -dec, ay)
        scale = _ellipse(lateral_usage(v, limits, -dec, ay))
        cap_f = (limits.peak(limits.peak_fx_brake, loads[..., 0])
                 + limits.peak(limits.peak_fx_brake, loads[..., 1])) * scale
        cap_r = (limits.peak(limits.peak_fx_brake, loads[..., 2])
                 + limits.peak(limits.peak_fx_brake, loads[..., 3])) * scale
        with np.errstate(divide="ignore"):
            force = np.minimum(np.where(beta > 0, cap_f / max(beta, 1e-12), np.inf),
                               np.where(beta < 1, cap_r / max(1.0 - beta, 1e-12), np.inf))
        force = np.minimum(force, torque_force)
        dec = (force + resist) / m
    return dec


def power_needed(v: VehicleParameters, limits: Limits, speed, ax, ay) -> np.ndarray:
    """Engine power [W] that ``ax`` at ``speed`` and ``ay`` needs."""
    force = v["mass"] * np.asarray(ax) + _resistance(v, speed, ay, limits)
    return force * np.asarray(speed) / v["driveline_efficiency"]
