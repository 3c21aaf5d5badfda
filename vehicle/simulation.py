"""Orchestration of a vehicle run: pack the inputs, run the kernel, turn failures into errors.

Numerics live in :mod:`vehicle.kernels`; this module wires validated inputs to them and keeps
what the run produced in a :class:`DriveRun`.
"""

from __future__ import annotations

import time as _time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from vehicle import kernels as vk
from vehicle.capability import Limits, steady_steer
from vehicle.driver import DriverParameters, SimulationSettings
from vehicle.effects import AppliedEffect, packed
from vehicle.feasibility import Finding, check, drivable_target
from vehicle.parameters import VehicleParameters, pack
from vehicle.path import SampledPath
from vehicle.tyre import TableTyre, WheelTables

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


class ExternalTyres(Protocol):
    """Tyre models that run beside the vehicle loop (:func:`run_external`).

    Each step the loop hands over the wheels' inputs and takes back their forces.
    """

    def step(self, time: float, dt: float, hub: np.ndarray, forces: np.ndarray,
             spin_slope: np.ndarray) -> None:
        """Advance the four tyres over the step ``[time, time + dt]`` [s].

        Parameters
        ----------
        hub : numpy.ndarray
            ``(4, kernels.N_HUB)``: each wheel's contact velocity in the wheel frame
            (``H_VX``, ``H_VY``) [m/s], spin ``H_OMEGA`` [rad/s], inclination ``H_GAMMA``
            [rad] and load ``H_FZ`` [N], held over the step.
        forces : numpy.ndarray
            Out, ``(4, 3)``: each tyre's Fx, Fy [N] (wheel axes, ISO) and Mz [N m], held by the
            car over the step. A tyre with memory gives them at the end of its advance: against
            the spin its Fx is a spring, and a force centred earlier in the step feeds the spin
            mode energy (``docs/vehicle.md``, coupled mode).
        spin_slope : numpy.ndarray
            Out, ``(4,)``: each tyre's ``dFx/d omega`` over the step [N s/rad], for the
            linearly implicit spin update (0: explicit).

        Raises
        ------
        TyreBlowUpError
            When a tyre's state is no longer finite.
        """


class TyreBlowUpError(FloatingPointError):
    """A tyre model beside the vehicle loop blew up; ``wheel`` is its index (LF, RF, LR, RR)."""

    def __init__(self, message: str, *, wheel: int):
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
        handling: tuple[np.ndarray, np.ndarray] | None = None,
        wheel_tables: WheelTables | None = None,
        effects: Sequence[AppliedEffect] = ()) -> DriveRun:
    """Drive ``path`` (with its drivable target already attached, see :func:`prepare`).

    ``wheel_tables`` gives each wheel a table of its own (e.g. its worn tyre's); the driver
    still anticipates the car on ``tyre`` (its ``handling`` curve), as a driver who learnt the
    car on those tyres would. ``effects`` switches on physics beyond the nominal car
    (:mod:`vehicle.effects`); the driver does not anticipate them.

    Raises
    ------
    RunError
        On a non-finite state, the driver leaving the path by more than its
        ``path_error_limit``, or the car not stopping at the end in time.
    """
    if handling is None:
        handling = handling_curve(vehicle, tyre)
    state = initial_state(path, vehicle)
    dt = settings["time_step"]
    t_max, record = _time_limit_and_record(path, settings, dt, settings.every)
    start = _time.perf_counter()
    vp, road = packed(pack(vehicle), len(path.labels), effects)
    status, n, t, s, offset, t_stop = vk.simulate(
        state, vp, driver.pack(), *_table_arrays(wheel_tables or tyre),
        *_path_arrays(path), road,
        handling[0], handling[1], dt, t_max, settings["hold_time"], settings.every, record)
    wall = _time.perf_counter() - start
    _raise_for_status(status, state, record[max(n - 1, 0)], t, s, offset, path, driver)
    return DriveRun(record[:n].copy(), path, vehicle, driver, settings, tyre,
                    list(findings or []), float(t_stop), wall)


def run_external(path: SampledPath, vehicle: VehicleParameters, tyre: TableTyre,
                 driver: DriverParameters, settings: SimulationSettings,
                 tyres: ExternalTyres, *, time_step: float | None = None,
                 until: float | None = None, findings: list[Finding] | None = None,
                 handling: tuple[np.ndarray, np.ndarray] | None = None,
                 progress: Callable[[float], None] | None = None,
                 effects: Sequence[AppliedEffect] = ()) -> DriveRun:
    """Drive ``path`` with the tyre forces of ``tyres``, computed beside the vehicle loop.

    The loop alternates one vehicle step (:func:`vehicle.kernels.run_steps`) and one step of
    the four tyres on the wheels' inputs of the current state. The table ``tyre`` still gives
    the driver's handling curve and the relaxation lengths of the recorded transient slip
    (what the table would have read); it gives no forces.

    Parameters
    ----------
    time_step
        Vehicle step [s]; default ``settings["time_step"]``. Must divide the output step.
    until
        Stop after this much simulated time [s] wherever the car is (a piece of the track);
        default: drive to the end, stop and hold.
    progress
        Called now and then with the share of the path covered.
    effects
        Physics beyond the nominal car (:mod:`vehicle.effects`); ``road_friction`` scales the
        table's forces and so does not act on external tyres.

    Raises
    ------
    RunError
        As :func:`run`, and when a tyre blows up (naming the wheel).
    """
    if handling is None:
        handling = handling_curve(vehicle, tyre)
    dt = settings["time_step"] if time_step is None else float(time_step)
    every = int(round(settings["output_step"] / dt))
    if every < 1 or abs(every * dt - settings["output_step"]) > 1e-9 * settings["output_step"]:
        raise ValueError(f"time step {dt:g} s does not divide the output step "
                         f"{settings['output_step']:g} s")
    state = initial_state(path, vehicle)
    t_max, record = _time_limit_and_record(path, settings, dt, every)
    (vp, road), dp = packed(pack(vehicle), len(path.labels), effects), driver.pack()
    table, arrays = _table_arrays(tyre), _path_arrays(path) + (road,)
    loop = vk.new_loop()
    wq = np.zeros((4, vk.N_WQ))
    acc = np.zeros(vk.N_ACC)
    hub = np.zeros((4, vk.N_HUB))
    forces = np.zeros((4, 3))
    slope = np.zeros(4)
    vk.wheel_inputs(state, vp, hub)
    n_steps = int(t_max / dt + 0.5)
    cut = until is not None and until < n_steps * dt
    if cut:
        n_steps = int(until / dt + 0.5)
    hold_time = settings["hold_time"]
    report_every = max(int(round(0.5 / dt)), 1)
    status = vk.CONTINUE
    k = 0
    start = _time.perf_counter()
    for k in range(n_steps + 1):
        try:
            # a car that blew up is reported by the car's own checks, not blamed on a tyre
            if np.isfinite(hub).all():
                tyres.step(k * dt, dt, hub, forces, slope)
        except TyreBlowUpError as error:
            label = path.label_at(loop[vk.L_S])
            wheel = WHEELS[error.wheel]
            raise RunError(
                f"the tyre of wheel {wheel} blew up at t = {k * dt:.3f} s in section {label} "
                f"(s = {loop[vk.L_S]:.1f} m): {error}; reduce the vehicle time step or check "
                "the tyre's structural parameters", time=k * dt, section=label,
                wheel=wheel) from error
        status, _ = vk.run_steps(k, k + 1, state, vp, dp, *table, *arrays, handling[0],
                                 handling[1], dt, hold_time, every, record, True, forces,
                                 slope, loop, wq, acc, hub)
        if status != vk.CONTINUE:
            break
        if progress is not None and k % report_every == 0:
            progress(min(loop[vk.L_S] / path.length, 1.0))
    wall = _time.perf_counter() - start
    if status == vk.CONTINUE:
        status = vk.OK if cut else vk.TIMEOUT
    n = int(loop[vk.L_ROWS])
    _raise_for_status(status, state, record[max(n - 1, 0)], k * dt, loop[vk.L_S],
                      loop[vk.L_OFFSET], path, driver)
    if progress is not None:
        progress(1.0)
    return DriveRun(record[:n].copy(), path, vehicle, driver, settings, tyre,
                    list(findings or []), float(loop[vk.L_T_STOP]), wall,
                    {"time_step": dt, "steps": k + 1})


def _table_arrays(tyre: TableTyre | WheelTables) -> tuple[np.ndarray, ...]:
    return tyre.kernel_arrays()


def _path_arrays(path: SampledPath) -> tuple[np.ndarray, ...]:
    return (path.s, path.x, path.y, path.heading, path.curvature, path.target_v2,
            path.target_a, path.section)


def _time_limit_and_record(path: SampledPath, settings: SimulationSettings, dt: float,
                           every: int) -> tuple[float, np.ndarray]:
    """Longest time the run may take [s] and a record array large enough for it."""
    t_max = settings["time_margin"] * _planned_time(path) + settings["hold_time"] + 5.0
    rows = int(t_max / (dt * every)) + 2
    return t_max, np.zeros((rows, vk.N_RECORD))


def _raise_for_status(status: int, state: np.ndarray, last_row: np.ndarray, t: float, s: float,
                      offset: float, path: SampledPath, driver: DriverParameters) -> None:
    """Turn a failed run's status into a :class:`RunError` naming when, where (and which
    wheel)."""
    label = path.label_at(s)
    if status == vk.NOT_FINITE:
        wheel = _blamed_wheel(state, last_row)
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
