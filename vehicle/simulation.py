"""Orchestration of a vehicle run: pack the inputs, run the kernel, turn failures into errors.

Numerics live in :mod:`vehicle.kernels`; this module wires validated inputs to them and keeps
what the run produced in a :class:`DriveRun`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vehicle import kernels as vk
from vehicle.capability import Limits, steady_steer
from vehicle.driver import DriverParameters, SimulationSettings
from vehicle.feasibility import Finding, check, drivable_target
from vehicle.parameters import VehicleParameters, pack
from vehicle.path import SampledPath
from vehicle.tyre import TableTyre

WHEELS = ("LF", "RF", "LR", "RR")


class RunError(FloatingPointError):
    """The run stopped: numerical blow-up, the driver left the path, or it never finished.

    A :class:`FloatingPointError`, so the command line ends with exit code 3. Carries the time
    [s], the section label and, where one is to blame, the wheel.
    """

    def __init__(self, message: str, *, time: float, section: str, wheel: str | None = None):
        self.time = time
        self.section = section
        self.wheel = wheel
        super().__init__(message)


@dataclass
class DriveRun:
    """What a run produced.

    Attributes
    ----------
    record : numpy.ndarray
        ``(n_time, kernels.N_RECORD)`` recorded channels (``kernels.C_*`` columns).
    path : SampledPath
        The path and the drivable target the driver followed.
    findings : list of Finding
        Sections whose target the car cannot follow, from the check before the run.
    lap_time : float
        Time at which the car came to rest at the end of the path [s].
    wall_time : float
        Seconds spent in the time loop.
    """

    record: np.ndarray
    path: SampledPath
    vehicle: VehicleParameters
    driver: DriverParameters
    settings: SimulationSettings
    tyre: TableTyre
    findings: list[Finding]
    lap_time: float
    wall_time: float = 0.0
    extra: dict = field(default_factory=dict)

    def column(self, index: int) -> np.ndarray:
        """One recorded chassis column (``kernels.C_*``)."""
        return self.record[:, index]

    def wheel(self, channel: int) -> np.ndarray:
        """``(n_time, 4)`` of a per-wheel channel (``kernels.W_*`` in ``WHEEL_CHANNELS``)."""
        c = vk.WHEEL_CHANNELS.index(channel)
        cols = [vk.N_CHASSIS + i * vk.N_WHEEL_CH + c for i in range(4)]
        return self.record[:, cols]

    @property
    def wheel_speed(self) -> np.ndarray:
        """``(n_time, 4)`` spin rates [rad/s]."""
        return self.record[:, vk.C_OMEGA:vk.C_OMEGA + 4]


def prepare(path: SampledPath, vehicle: VehicleParameters, tyre: TableTyre,
            margin: float) -> tuple[SampledPath, list[Finding], Limits]:
    """Check the track against the car and attach the drivable speed target."""
    limits = Limits.of(vehicle, tyre)
    findings = check(path, vehicle, limits)
    v2, acc = drivable_target(path, vehicle, limits, margin)
    return path.with_target(v2, acc), findings, limits


def handling_curve(vehicle: VehicleParameters, tyre: TableTyre,
                   ay_max: float = 12.0, n: int = 49) -> tuple[np.ndarray, np.ndarray]:
    """The car's steady understeer steer ``U(ay)`` [rad] on ``ay`` in [0, ay_max] [m/s2]."""
    ay = np.linspace(0.0, ay_max, n)
    return ay, np.ascontiguousarray(steady_steer(vehicle, tyre, ay))


def initial_state(path: SampledPath, vehicle: VehicleParameters) -> np.ndarray:
    """Static equilibrium at the start of the path, at the target speed, free rolling."""
    state = np.zeros(vk.N_STATE)
    state[vk.S_X] = path.x[0]
    state[vk.S_Y] = path.y[0]
    state[vk.S_PSI] = path.heading[0]
    speed = float(np.sqrt(max(path.target_v2[0], 0.0)))
    state[vk.S_U] = speed
    state[vk.S_OM:vk.S_OM + 4] = speed / vehicle["rolling_radius"]
    return state


def run(path: SampledPath, vehicle: VehicleParameters, tyre: TableTyre,
        driver: DriverParameters, settings: SimulationSettings, *,
        findings: list[Finding] | None = None,
        handling: tuple[np.ndarray, np.ndarray] | None = None) -> DriveRun:
    """Drive ``path`` (with its drivable target already attached, see :func:`prepare`).

    Raises
    ------
    RunError
        On a non-finite state, the driver leaving the path by more than its
        ``path_error_limit``, or the car not stopping at the end in time.
    """
    import time as _time

    if handling is None:
        handling = handling_curve(vehicle, tyre)
    state = initial_state(path, vehicle)
    dt = settings["time_step"]
    every = settings.every
    planned = _planned_time(path)
    t_max = settings["time_margin"] * planned + settings["hold_time"] + 5.0
    rows = int(t_max / (dt * every)) + 2
    record = np.zeros((rows, vk.N_RECORD))
    start = _time.perf_counter()
    status, n, t, s, offset, t_stop = vk.simulate(
        state, pack(vehicle), driver.pack(), tyre.slip_ratio, tyre.slip_angle, tyre.fz,
        tyre.camber, tyre.values, tyre.fz, tyre.sigma_lateral, tyre.sigma_longitudinal, path.s,
        path.x, path.y, path.heading, path.curvature, path.target_v2, path.target_a, path.section,
        handling[0], handling[1], dt, t_max,
        settings["hold_time"], every, record)
    wall = _time.perf_counter() - start
    label = path.label_at(s)
    if status == vk.NOT_FINITE:
        wheel = _blamed_wheel(state, record[max(n - 1, 0)])
        raise RunError(
            f"the run blew up at t = {t:.3f} s in section {label} (s = {s:.1f} m)"
            + (f", wheel {wheel}" if wheel else "")
            + ": non-finite or runaway state; reduce simulation.time_step, or check the tyre "
            "table and the vehicle's suspension and tyre stiffnesses", time=t, section=label,
            wheel=wheel)
    if status == vk.LEFT_PATH:
        raise RunError(
            f"the driver left the path at t = {t:.3f} s in section {label} (s = {s:.1f} m): "
            f"{abs(offset):.2f} m {'left' if offset > 0 else 'right'} of it, more than "
            f"driver.path_error_limit = {driver['path_error_limit']} m; lower the speed there, "
            "or retune driver.preview_time and driver.handling_knowledge", time=t,
            section=label)
    if status == vk.TIMEOUT:
        raise RunError(
            f"the car did not stop at the end of the track within {t:.1f} s (it reached "
            f"s = {s:.1f} m of {path.length:.1f} m, section {label}); raise "
            "simulation.time_margin or check the speed target", time=t, section=label)
    return DriveRun(record[:n].copy(), path, vehicle, driver, settings, tyre,
                    list(findings or []), float(t_stop), wall)


def _planned_time(path: SampledPath) -> float:
    """Time [s] the drivable target takes over the path."""
    v = np.sqrt(np.maximum(path.target_v2, 0.0))
    mean = 0.5 * (v[:-1] + v[1:])
    ds = np.diff(path.s)
    with np.errstate(divide="ignore"):
        dt = np.where(mean > 0.0, ds / np.maximum(mean, 1e-12), 0.0)
    # the start from rest: v = sqrt(2 a s) covers the first segment in 2 ds / v1
    return float(np.sum(dt[np.isfinite(dt)]))


def _blamed_wheel(state: np.ndarray, row: np.ndarray) -> str | None:
    for i, name in enumerate(WHEELS):
        values = [state[vk.S_ZW + i], state[vk.S_OM + i], state[vk.S_XIX + i], state[vk.S_XIY + i]]
        if not np.all(np.isfinite(values)):
            return name
    return None
