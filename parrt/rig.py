"""Test rig: the tyre on a flat road under imposed hub motion (seed 002, "testrig" mode).

Three solvers share the tyre step of :mod:`parrt.stepper`:

* :func:`simulate` integrates the full tyre (brushes, ring, plate) in time;
* :func:`steady_state` finds the steady rolling state: the brush field of the patch with the
  structure held at its static deflection under the contact forces (one column of brushes
  marched through the patch, :class:`ColumnMarch`, or the whole window marched for more than a
  transit), iterating (Broyden on the plate yaw and ring roll) until structure and contact
  agree;
* :func:`step_response` measures relaxation lengths from a step in slip.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from parrt import kernels, stepper
from parrt.kernels import (
    N_STRUCTURE,
    N_TOTALS,
    PLATE_X,
    PLATE_Y,
    PLATE_YAW,
    RING_CAMBER,
    RING_Z,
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
)
from parrt.model import TyreModel, TyreState
from parrt.stepper import STEPS_PER_PITCH, start_under_load, step_size, to_wheel_frame
from toolbox.inputs import InputError


@dataclass(frozen=True)
class RigCondition:
    """Imposed operating condition of the rig.

    Parameters
    ----------
    speed
        Hub speed over the road [m/s], >= 0.
    slip_angle
        ISO slip angle [rad]: angle from the wheel heading to the hub velocity.
    slip_ratio
        Longitudinal slip ``(Omega r_e - V_x) / V_x`` [-], > -1; positive when driving.
    camber
        Inclination angle [rad] (ISO, positive rotation about x).
    fz
        Vertical load [N], > 0.
    """

    speed: float
    slip_angle: float
    slip_ratio: float
    camber: float
    fz: float

    def __post_init__(self) -> None:
        checks = (
            ("speed", self.speed >= 0.0, "speed >= 0 m/s"),
            ("slip_angle", abs(self.slip_angle) < math.pi / 2, "|slip_angle| < pi/2 rad"),
            ("slip_ratio", self.slip_ratio > -1.0, "slip_ratio > -1"),
            ("camber", abs(self.camber) < math.radians(30.0), "|camber| < 30 deg"),
            ("fz", self.fz > 0.0, "Fz > 0 N"),
        )
        for name, ok, expected in checks:
            value = getattr(self, name)
            if not ok or not math.isfinite(value):
                raise InputError(f"{name} = {value:g} is out of range", key=name,
                                 expected=expected)

    @property
    def hub_velocity(self) -> tuple[float, float]:
        """Hub velocity over the road in the wheel frame [m/s]."""
        return (self.speed * math.cos(self.slip_angle), self.speed * math.sin(self.slip_angle))

    def spin(self, rolling_radius: float) -> float:
        """Wheel spin rate [rad/s] that gives the slip ratio."""
        return self.hub_velocity[0] * (1.0 + self.slip_ratio) / rolling_radius


@dataclass
class RigRun:
    """Time history of a rig run.

    Attributes
    ----------
    time : numpy.ndarray
        End time of each step [s].
    totals : numpy.ndarray
        Brush-layer totals per step, columns as ``parrt.kernels.TOTAL_*``.
    structure : numpy.ndarray
        Ring and plate displacements per step.
    state : TyreState
        State at the end.
    dt : float
        Step [s].
    """

    time: np.ndarray
    totals: np.ndarray
    structure: np.ndarray
    state: TyreState
    dt: float

    def column(self, index: int) -> np.ndarray:
        """One of the totals over time (forces in the plate's axes)."""
        return self.totals[:, index]

    def wheel_forces(self) -> tuple[np.ndarray, np.ndarray]:
        """Fx, Fy over time in the wheel's ISO axes [N] (the plate may be yawed)."""
        return to_wheel_frame(self.totals[:, TOTAL_FX], self.totals[:, TOTAL_FY],
                              self.structure[:, PLATE_YAW])


@dataclass(frozen=True)
class SteadyResult:
    """Steady rolling state: forces of the road on the tyre (ISO, contact centre) and powers.

    Attributes
    ----------
    fx, fy, mz : float
        Longitudinal and lateral force in the wheel's axes [N], aligning moment [N m].
    friction_power, damping_power, exit_power, input_power : float
        Frictional power, brush damper power, elastic energy released at the trailing edge per
        second, and power put in by the motion of the belt over the road [W].
    numerical_power : float
        What the time integration dissipates: the kinetic energy of the brush tips friction
        catches (:func:`parrt.kernels.end_velocity`) [W].
    wear_rate : float
        Mass loss rate [kg/s].
    sliding_fraction : float
        Share of the brushes in contact that slide [-].
    plate_yaw : float
        Yaw of the contact plate relative to the hub [rad].
    converged : bool
        Whether structure and contact agreed to the tolerance.
    state : TyreState
        State at the end, for continuation.
    jacobian : numpy.ndarray or None
        Broyden's estimate of the derivative of the structural residual (plate yaw, ring
        roll) at the end, to start a neighbouring condition's iteration from; None for a
        rigid carcass.
    """

    fx: float
    fy: float
    mz: float
    friction_power: float
    damping_power: float
    exit_power: float
    input_power: float
    numerical_power: float
    wear_rate: float
    sliding_fraction: float
    plate_yaw: float
    converged: bool
    state: TyreState
    jacobian: np.ndarray | None = None


def time_step(model: TyreModel, condition: RigCondition,
              steps_per_pitch: int = STEPS_PER_PITCH) -> float:
    """The tyre's own step under ``condition`` [s] (:func:`parrt.stepper.step_size`): the belt
    moves ``1/steps_per_pitch`` of a brush pitch in it, at most ``MAX_STEP``."""
    return step_size(model, condition.fz, condition.spin(model.rolling_radius(condition.fz)),
                     steps_per_pitch)


def patch_pitch_steps(model: TyreModel, condition: RigCondition, dt: float) -> float:
    """Steps a brush takes to move one pitch through the patch."""
    radius = model.rolling_radius(condition.fz)
    rolling = max(abs(condition.spin(radius)) * radius, 1e-12)
    return radius * 2.0 * math.pi / model.grid.n_theta / (rolling * dt)


def _advance(model: TyreModel, condition: RigCondition, state: TyreState, n_steps: int,
             dt: float, rigid: bool, ring_tilt: float,
             kernel=kernels.advance_tyre, threads: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """:func:`parrt.stepper.advance` under the rig's imposed condition, the ring tilted by
    ``ring_tilt`` [rad]."""
    spin = condition.spin(model.rolling_radius(condition.fz))
    hub_vx, hub_vy = condition.hub_velocity
    return stepper.advance(model, state, n_steps, dt, hub_vx, hub_vy, spin,
                           condition.camber + ring_tilt, condition.fz, rigid=rigid,
                           kernel=kernel, threads=threads)


def simulate(model: TyreModel, condition: RigCondition, duration: float, *,
             dt: float | None = None, state: TyreState | None = None, rigid: bool = False,
             chunk: float = 2e-3, kernel=kernels.advance_tyre, threads: int = 1) -> RigRun:
    """Integrate the whole tyre in time under constant imposed conditions.

    Parameters
    ----------
    model
        The tyre.
    condition
        Imposed hub motion and load.
    duration
        Simulated time [s].
    dt
        Step [s]; default :func:`time_step`.
    state
        Initial state (continued in place); default undeformed, with the structure at its static
        deflection under the load.
    rigid
        Hold the plate fixed to the hub (rigid carcass).
    chunk
        The footprint follows the ring's camber every ``chunk`` seconds.
    kernel
        The time-stepping implementation (:func:`parrt.kernels.advance_tyre`; its numpy twin
        for comparisons).
    threads
        Threads of the brush layer (:func:`parrt.stepper.advance`); the same result.
    """
    dt = time_step(model, condition) if dt is None else dt
    if state is None:
        state = model.new_state()
        if not rigid:
            start_under_load(model, state, condition.fz)
    n_total = max(int(round(duration / dt)), 1)
    per_chunk = max(int(round(chunk / dt)), 1)
    totals, states = [], []
    done = 0
    while done < n_total:
        n = min(per_chunk, n_total - done)
        ring_tilt = 0.0 if rigid else float(state.displacement[RING_CAMBER])
        t, s = _advance(model, condition, state, n, dt, rigid, ring_tilt, kernel, threads)
        totals.append(t)
        states.append(s)
        done += n
    time = dt * np.arange(1, n_total + 1)
    return RigRun(time, np.concatenate(totals), np.concatenate(states), state, dt)


def _structure_force(totals: np.ndarray) -> np.ndarray:
    force = np.zeros(N_STRUCTURE)
    force[PLATE_X] = totals[TOTAL_FX]
    force[PLATE_Y] = totals[TOTAL_FY]
    force[PLATE_YAW] = totals[TOTAL_MZ]
    force[RING_Z] = totals[TOTAL_FZ]
    force[RING_CAMBER] = totals[TOTAL_MX]
    return force


class ColumnMarch:
    """The steady brush field of a frozen structure from one column's passage
    (:func:`parrt.kernels.march_column`), for a condition and step.

    Marches the column to a fixed point of its neighbour behind (at most
    :data:`MAX_MARCHES`, until the mean Fx, Fy move by at most :data:`MARCH_TOLERANCE` of the
    load); the record of the last march is the next call's first guess, so that a structural
    iteration's later calls need fewer marches.

    Parameters
    ----------
    model
        The tyre.
    condition
        The rig's condition.
    dt
        Step [s]; the belt must move a pitch in a whole number of them (:meth:`applies`).
    """

    def __init__(self, model: TyreModel, condition: RigCondition, dt: float) -> None:
        self.model = model
        self.condition = condition
        self.dt = dt
        self.radius = model.rolling_radius(condition.fz)
        self.spin = condition.spin(self.radius)
        self.pitch_angle = 2.0 * math.pi / model.grid.n_theta
        self.pitch_length = self.radius * self.pitch_angle
        per_pitch = self.pitch_length / max(self.spin * self.radius * dt, 1e-300)
        self.steps_per_pitch = int(round(per_pitch))
        self._whole = self.steps_per_pitch >= 1 and abs(per_pitch - self.steps_per_pitch) \
            <= 1e-9 * per_pitch
        self._record: tuple[np.ndarray, np.ndarray] | None = None
        self.marches = 0

    def applies(self) -> bool:
        """Whether the belt rolls forward a pitch in a whole number of steps."""
        return self._whole and self.spin > 0.0

    def mean_totals(self, state: TyreState, tilt: float) -> np.ndarray:
        """The steady patch's mean totals per step (``parrt.kernels.TOTAL_*``) with the
        structure frozen; the window's brushes set to the steady field.

        Parameters
        ----------
        state
            The tyre state: its structure (``displacement``) is the frozen one, its window's
            brushes are set in place (wear and rotation stay as they were).
        tilt
            The ring's roll, added to the condition's camber [rad].
        """
        model, condition, dt = self.model, self.condition, self.dt
        ring_tilt = condition.camber + tilt
        footprint = model.footprint(condition.fz, round(ring_tilt, 4))
        factor = model.factor_grid(footprint)
        layer = stepper.layer_arguments(model, footprint, factor, 1.0, self.radius,
                                        self.spin * self.radius * dt)
        per_pitch = self.steps_per_pitch
        half_count = int(math.ceil(-footprint.x0 / self.pitch_length)) + 1
        front = int(math.floor(state.rotation[0] / self.pitch_angle + 0.5)) + half_count
        x_start = self.radius * (front * self.pitch_angle - state.rotation[0])
        n_steps = 2 * half_count * per_pitch
        n_y = model.grid.n_y
        band_substeps = int(model.tyre.values["trailing_substeps"])
        banded = (model.coupling[0] > 0.0 or model.coupling[1] > 0.0) and band_substeps > 1
        shape = (n_steps + 1, band_substeps if banded else 1, n_y)
        record = self._record
        known = record is not None and record[0].shape[:3] == shape
        if not known:
            record = (np.zeros((*shape, state.kinematics.shape[2])),
                      np.zeros(shape, dtype=np.int8))
        hub_vx, hub_vy = condition.hub_velocity
        totals = np.zeros(N_TOTALS)
        last = None
        for _ in range(MAX_MARCHES):
            history = (np.empty((*shape, state.kinematics.shape[2])),
                       np.empty(shape, dtype=np.int8))
            energy = np.empty((n_steps + 1, n_y))
            kernels.march_column(n_steps, per_pitch, dt, x_start, self.pitch_length,
                                 history[0], history[1], energy, record[0], record[1], known,
                                 *layer, self.radius, hub_vx, hub_vy, self.spin,
                                 model.camber_yaw_rate(self.spin, ring_tilt),
                                 float(state.displacement[PLATE_YAW]), totals)
            self.marches += 1
            mean = totals / per_pitch
            record, known = history, True
            if last is not None and max(abs(mean[TOTAL_FX] - last[TOTAL_FX]),
                                        abs(mean[TOTAL_FY] - last[TOTAL_FY])) \
                    <= MARCH_TOLERANCE * condition.fz:
                break
            last = mean.copy()
        self._record = record
        n_theta = model.grid.n_theta
        for k in range(2 * half_count + 1):
            index = (front - k) % n_theta
            state.kinematics[index] = record[0][k * per_pitch, 0]
            state.flags[index] = record[1][k * per_pitch, 0]
            state.pass_energy[index] = energy[k * per_pitch]
        return mean


# the column march stops when a march moves the mean Fx and Fy by at most this x Fz, or after
# MAX_MARCHES marches: each march shrinks the change about fiftyfold, so the last one is then
# within 1e-7 of the load of the fixed point, below what the structural iteration's
# tolerance moves
MARCH_TOLERANCE = 1e-6
MAX_MARCHES = 6


def steady_state(model: TyreModel, condition: RigCondition, *, state: TyreState | None = None,
                 rigid: bool = False, dt: float | None = None, passes: float = 1.3,
                 window_pitches: int = 4, tolerance: float = 1e-7,
                 max_iterations: int = 12, jacobian: np.ndarray | None = None,
                 repeat_passes: float | None = None, method: str = "column") -> SteadyResult:
    """Steady rolling forces, powers and wear rate under a constant condition.

    The brush layer is run with the structure frozen at a trial static deflection for
    ``passes`` patch transits (every brush in the patch then entered under the current
    deflection), its totals averaged over ``window_pitches`` pitch periods, and the structure set
    to its static deflection under those forces; the plate yaw and the ring roll, the structural
    quantities that change what the brushes see, are iterated by Broyden's method to
    ``tolerance`` [rad]. ``converged`` on the result says whether they got there.

    ``repeat_passes`` (default ``passes``) are the transits run for each iterate after the
    first: the field then already nearly steady for the structure, they need not renew all of
    it.

    ``jacobian`` starts Broyden's method from a neighbouring condition's final estimate
    (``SteadyResult.jacobian``) instead of half the plain substitution: along a slip sweep
    the derivative changes little from point to point, and the iteration then needs about
    half the brush-layer runs.

    ``method`` ``"column"`` (the default) finds the brush field of each structural iterate
    from one column's passage through the patch (:class:`ColumnMarch`: the same field and
    totals, a tenth of the brush updates or less) wherever the belt moves a pitch in a whole
    number of steps, and by the window's march as above elsewhere (``passes``,
    ``window_pitches`` and ``repeat_passes`` apply to that only); ``"march"`` always marches
    the window.
    """
    dt = time_step(model, condition) if dt is None else dt
    state = model.new_state() if state is None else state
    rolling = max(condition.hub_velocity[0] * (1.0 + condition.slip_ratio), 1e-9)
    footprint = model.footprint(condition.fz, condition.camber)
    transit = (footprint.length.max() + 2 * model.grid.pitch) / rolling
    settle_steps = max(int(math.ceil(passes * transit / dt)), 1)
    repeat_steps = settle_steps if repeat_passes is None else max(
        int(math.ceil(repeat_passes * transit / dt)), 1)
    pitch_steps = patch_pitch_steps(model, condition, dt)
    window_steps = max(int(round(window_pitches * pitch_steps)), 1)
    spin = condition.spin(model.rolling_radius(condition.fz))
    structure = model.structure(condition.fz, spin)

    if method not in ("column", "march"):
        raise ValueError(f"method must be 'column' or 'march', not {method!r}")
    column = ColumnMarch(model, condition, dt) if method == "column" else None
    if column is not None and not column.applies():
        column = None

    def evaluate(displacement: np.ndarray, settle: int) -> tuple[np.ndarray, np.ndarray]:
        state.displacement[:] = displacement
        state.velocity[:] = 0.0
        state.acceleration[:] = 0.0
        tilt = 0.0 if rigid else float(displacement[RING_CAMBER])
        if column is not None:
            mean = column.mean_totals(state, tilt)
            return mean, structure.static_deflection(_structure_force(mean))
        _advance(model, condition, state, settle, dt, True, tilt)
        totals, _ = _advance(model, condition, state, window_steps, dt, True, tilt)
        mean = totals.mean(axis=0)
        return mean, structure.static_deflection(_structure_force(mean))

    displacement = np.array(state.displacement) if not rigid else np.zeros(N_STRUCTURE)
    mean, target = evaluate(displacement, settle_steps)
    converged = True
    if not rigid:
        # Broyden's method on the two structural quantities that change what the brushes see:
        # the plate's yaw (slip angle) and the ring's roll (footprint tilt and camber spin)
        keys = [PLATE_YAW, RING_CAMBER]
        x = displacement[keys].copy()
        residual = target[keys] - x
        # first step: half the plain substitution, or where a neighbour's iteration ended
        jacobian = -2.0 * np.eye(2) if jacobian is None else np.array(jacobian, dtype=float)
        converged = False
        for _ in range(max_iterations):
            if np.max(np.abs(residual)) < tolerance:
                converged = True
                break
            step = -np.linalg.solve(jacobian, residual)
            x = x + step
            displacement = target.copy()
            displacement[keys] = x
            mean, target = evaluate(displacement, repeat_steps)
            new_residual = target[keys] - x
            change = new_residual - residual
            jacobian += np.outer(change - jacobian @ step, step) / float(step @ step)
            residual = new_residual
        if not converged and np.max(np.abs(residual)) < 10.0 * tolerance:
            converged = True
        state.displacement[:] = displacement
    contact = max(mean[TOTAL_CONTACT], 1.0)
    fx, fy = to_wheel_frame(mean[TOTAL_FX], mean[TOTAL_FY], float(state.displacement[PLATE_YAW]))
    return SteadyResult(
        fx=float(fx), fy=float(fy), mz=float(mean[TOTAL_MZ]),
        friction_power=float(mean[TOTAL_FRICTION_POWER]),
        damping_power=float(mean[TOTAL_DAMPING_POWER]),
        exit_power=float(mean[TOTAL_EXIT_ENERGY] / dt),
        input_power=float(mean[TOTAL_INPUT_POWER]),
        numerical_power=float(mean[TOTAL_NUMERICAL_POWER]),
        wear_rate=float(mean[TOTAL_WEAR_MASS] / dt),
        sliding_fraction=float(mean[TOTAL_SLIDING] / contact),
        plate_yaw=float(state.displacement[PLATE_YAW]),
        converged=converged,
        state=state,
        jacobian=None if rigid else jacobian)


def relaxation_length(time: np.ndarray, response: np.ndarray, final: float,
                      speed: float) -> float:
    """Distance rolled until a step response first reaches 63.2 % of its final value [m]."""
    if final == 0.0:
        return float("nan")
    fraction = response / final
    above = np.nonzero(fraction >= 1.0 - math.exp(-1.0))[0]
    if above.size == 0:
        return float("nan")
    k = int(above[0])
    if k == 0:
        return float(time[0] * speed)
    f0, f1 = fraction[k - 1], fraction[k]
    t = time[k - 1] + (time[k] - time[k - 1]) * (1.0 - math.exp(-1.0) - f0) / (f1 - f0)
    return float(t * speed)


def step_response(model: TyreModel, base: RigCondition, stepped: RigCondition, *,
                  duration: float | None = None, column: int = TOTAL_FY,
                  dt: float | None = None) -> tuple[float, RigRun, float]:
    """Relaxation length of a step from ``base`` to ``stepped`` (full dynamic tyre).

    Returns
    -------
    (float, RigRun, float)
        Relaxation length [m], the run, and the steady final value of the chosen total.
    """
    dt = time_step(model, base) if dt is None else dt
    start = steady_state(model, base, dt=dt)
    final = steady_state(model, stepped, state=start.state.copy(), dt=dt)
    final_value = {TOTAL_FY: final.fy, TOTAL_FX: final.fx, TOTAL_MZ: final.mz}[column]
    state = start.state
    duration = duration if duration is not None else 4.0 / max(base.speed, 1.0)
    run = simulate(model, stepped, duration, dt=dt, state=state)
    initial_value = {TOTAL_FY: start.fy, TOTAL_FX: start.fx, TOTAL_MZ: start.mz}[column]
    fx, fy = run.wheel_forces()
    series = {TOTAL_FY: fy, TOTAL_FX: fx, TOTAL_MZ: run.column(TOTAL_MZ)}[column]
    response = series - initial_value
    length = relaxation_length(run.time, response, final_value - initial_value, base.speed)
    return length, run, final_value


__all__ = ["RigCondition", "RigRun", "SteadyResult", "relaxation_length", "simulate",
           "steady_state", "step_response", "time_step", "PLATE_X", "PLATE_Y", "TOTAL_FZ",
           "TOTAL_MX"]
