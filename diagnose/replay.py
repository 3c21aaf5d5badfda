"""Replay a recording: the scenario's car driven along the recorded path at the recorded speed.

The recorded positions (or, without them, the path dead-reckoned from speed and yaw) become the
path the driver model follows, and the recorded speed its target; the car's own physics then
decides the steer, the pedals, the accelerations, the wheel speeds and the tyre forces, which
are compared with what was recorded at the same distance along the path. Comparing by distance,
not time, keeps a car that is a little early or late from showing as a mismatch everywhere.

The path is cut into sections (straights, left and right turns) from its curvature, so that
residuals can be located on it.
"""

from __future__ import annotations

import time as time_module
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.ndimage import gaussian_filter1d

from diagnose.recording import Recording
from toolbox.inputs import InputError
from vehicle import kernels as vk
from vehicle.driver import DriverParameters, SimulationSettings
from vehicle.effects import AppliedEffect
from vehicle.parameters import VehicleParameters
from vehicle.path import SampledPath
from vehicle.simulation import DriveRun, RunError, run
from vehicle.tyre import TableTyre

#: Sample spacing of the replay path [m].
PATH_STEP = 0.5
#: Width of the Gaussian smoothing of recorded positions along the path [m] (GPS noise).
SMOOTHING = 3.0
#: Length of the road cells a local effect (grade, bank, grip) is resolved on [m].
CELL = 20.0
#: Radius above which the path counts as straight [m].
STRAIGHT_RADIUS = 400.0
#: Shortest section [m]; shorter runs of one kind join a neighbour.
MIN_SECTION = 25.0
#: Width of the Gaussian smoothing of the recorded steer and speed inputs [s].
INPUT_SMOOTHING = 0.08
#: The same for the pedals [s]: their steps are fast, and their noise barely moves the car.
PEDAL_SMOOTHING = 0.02
#: Whether recorded pedals drive the replay (else the speed controller holds the recorded
#: speed alone, and the pedals it needs are compared with the recorded ones).
PEDALS_DRIVE = True
#: Width of the smoothing of the recorded speed the replay holds [s]: its noise,
#: differentiated into the feedforward, would swamp it.
ACCEL_SMOOTHING = 1.0
#: The same when the recorded pedals drive the car and the speed only corrects drift [s].
PEDAL_SPEED_SMOOTHING = 0.5
#: Whether the speed the replay holds fuses the recorded speed with the accelerometer (where
#: both are recorded), which removes the speed sensor's noise below the controller's bandwidth.
FUSE_SPEED = True
#: Speed below which the car counts as at rest [m/s].
MIN_SPEED = 1.5
#: Slowest speed compared [m/s]: the tyres' low-speed transients and a stop are not what
#: the catalogue explains.
COMPARED_SPEED = 5.0
#: Distance at the start left out of the comparison while the car settles [m].
SETTLING = 30.0

#: Channels a replay can be compared on: recording name → how the run gives it.
COMPARED = ("vx", "vy", "ax", "ay", "yaw_rate", "steer", "pedal_force", "wheel_speed",
            "Fx", "Fy", "Fz", "Mz")
_CHASSIS = {"vx": vk.C_VX, "vy": vk.C_VY, "ax": vk.C_AX, "ay": vk.C_AY, "yaw_rate": vk.C_R,
            "steer": vk.C_STEER}
_WHEEL = {"Fx": vk.W_FX, "Fy": vk.W_FY, "Fz": vk.W_FZ, "Mz": vk.W_MZ}


@dataclass(frozen=True)
class Car:
    """The nominal model a recording is replayed on.

    Attributes
    ----------
    vehicle : VehicleParameters
    tyre : TableTyre
    driver : DriverParameters
    settings : SimulationSettings
    name : str
        Scenario name, for the report.
    """

    vehicle: VehicleParameters
    tyre: TableTyre
    driver: DriverParameters
    settings: SimulationSettings
    name: str = ""


@dataclass(frozen=True, eq=False)
class ReplayPath:
    """The recorded path and speed, sampled for the vehicle kernels, and where each recorded
    sample lies on it.

    Attributes
    ----------
    path : SampledPath
        Path with the recorded speed as target, a braking tail appended.
    sample_s : numpy.ndarray
        Arc length of each recorded sample [m].
    length : float
        Recorded length of the path [m] (the tail excluded).
    sections : list of (label, kind, s0, s1)
        Straights and turns [m], where residuals are reported.
    cells : numpy.ndarray
        Start of each road cell [m] (the rows of the road table a local effect writes).
    time : numpy.ndarray
        Recorded time of each sample [s].
    compared : numpy.ndarray
        Mask of the samples compared (after the settling distance, before the end, moving).
    first, last : int
        The recording's samples the replay covers, ``first:last`` (the car moving).
    """

    path: SampledPath
    sample_s: np.ndarray
    length: float
    sections: list
    time: np.ndarray
    compared: np.ndarray = field(repr=False)
    first: int = 0
    last: int = -1
    steer: np.ndarray | None = field(default=None, repr=False)
    speed: np.ndarray | None = field(default=None, repr=False)
    throttle: np.ndarray | None = field(default=None, repr=False)
    brake: np.ndarray | None = field(default=None, repr=False)

    @property
    def mode(self) -> str:
        """``"inputs"``: the recorded steer and speed drive the car, compared by time;
        ``"path"``: the driver model follows the recorded path and speed, compared by
        distance (a recording without steer)."""
        return "inputs" if self.steer is not None else "path"

    @property
    def cells(self) -> np.ndarray:
        """Start of each road cell [m]."""
        return np.array([b[1] for b in self.path.bounds])

    def cells_in(self, s0: float, s1: float) -> tuple[int, ...]:
        """Road cells overlapping ``[s0, s1]`` [m]."""
        starts = self.cells
        return tuple(int(i) for i in np.flatnonzero((starts < s1) & (starts + CELL > s0)))

    def section_of(self, s: np.ndarray) -> np.ndarray:
        """Section index of arc lengths ``s`` [m]."""
        starts = np.array([b[2] for b in self.sections])
        return np.clip(np.searchsorted(starts, s, side="right") - 1, 0, len(starts) - 1)


def _finite_interp(t: np.ndarray, values: np.ndarray) -> np.ndarray:
    ok = np.isfinite(values)
    if ok.sum() < 2:
        raise InputError("too few finite samples", expected="a recorded channel")
    return np.interp(t, t[ok], values[ok])


def _positions(rec: Recording) -> tuple[np.ndarray, np.ndarray]:
    """Recorded x, y [m]: positions, else latitude/longitude, else dead reckoning."""
    t = rec.channel("time")
    if rec.has("position_x") and rec.has("position_y"):
        return (_finite_interp(t, rec.channel("position_x")),
                _finite_interp(t, rec.channel("position_y")))
    if rec.has("latitude") and rec.has("longitude"):
        lat = np.radians(_finite_interp(t, rec.channel("latitude")))
        lon = np.radians(_finite_interp(t, rec.channel("longitude")))
        radius = 6_371_000.0  # local equirectangular projection: enough over a few km
        return (radius * np.cos(lat[0]) * (lon - lon[0]), radius * (lat - lat[0]))
    speed = _speed(rec)
    if rec.has("yaw"):
        yaw = _finite_interp(t, rec.channel("yaw"))
    elif rec.has("yaw_rate"):
        rate = _finite_interp(t, rec.channel("yaw_rate"))
        yaw = np.concatenate(([0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))))
    else:
        raise InputError("the recording holds neither positions nor yaw or yaw rate",
                         file=rec.source, key="position_x",
                         expected="position_x and position_y, latitude and longitude, or "
                         "vx with yaw or yaw_rate (dead reckoning)")
    course = yaw
    if rec.has("vy"):
        course = yaw + np.arctan2(_finite_interp(t, rec.channel("vy")), np.maximum(speed, 1.0))
    dt = np.diff(t)
    x = np.concatenate(([0.0], np.cumsum(speed[1:] * np.cos(course[1:]) * dt)))
    y = np.concatenate(([0.0], np.cumsum(speed[1:] * np.sin(course[1:]) * dt)))
    return x, y


def _speed(rec: Recording) -> np.ndarray:
    t = rec.channel("time")
    if rec.has("vx"):
        speed = _finite_interp(t, rec.channel("vx"))
        if rec.has("vy"):
            speed = np.hypot(speed, _finite_interp(t, rec.channel("vy")))
        return speed
    raise InputError("the recording has no vx", file=rec.source, key="vx",
                     expected="the longitudinal speed, which the replay follows")


def _smooth_speed(speed: np.ndarray, width: float) -> np.ndarray:
    """The recorded speed smoothed over about ``width`` samples by a local quadratic
    (Savitzky-Golay), which, unlike a plain average, keeps a ramp unbiased up to the ends."""
    from scipy.signal import savgol_filter

    window = int(2 * round(1.5 * width) + 1)
    if window < 5 or speed.size <= window:
        return speed
    return savgol_filter(speed, window, 2, mode="interp")


def _speed_target(rec: Recording, first: int, last: int, speed: np.ndarray,
                  width: float, lateral_velocity: np.ndarray | None = None) -> np.ndarray:
    """The speed the replay holds, samples ``first:last``: the recorded speed fused with the
    accelerometer where one is recorded (:func:`diagnose.speed_fusion.fused_speed`; its v r
    term from the recorded ``vy``, else ``lateral_velocity``, and the yaw rate), else the
    recorded speed smoothed over about ``width`` samples."""
    if not (FUSE_SPEED and rec.has("ax") and rec.has("vx")):
        return _smooth_speed(speed, width)
    from diagnose.recording import noise_level
    from diagnose.speed_fusion import fused_speed

    t = np.asarray(rec.channel("time"), dtype=float)
    vx = np.asarray(rec.channel("vx"), dtype=float)
    ax = _finite_interp(t, np.asarray(rec.channel("ax"), dtype=float))
    lateral = None
    if rec.has("vy"):
        lateral_velocity = _finite_interp(t, np.asarray(rec.channel("vy"), dtype=float))
    if lateral_velocity is not None and rec.has("yaw_rate"):
        lateral = (np.asarray(lateral_velocity, dtype=float)
                   * _finite_interp(t, np.asarray(rec.channel("yaw_rate"), dtype=float)))
        lateral = lateral[first:last]
    fused, _, _ = fused_speed(t[first:last], vx[first:last], ax[first:last],
                              speed_noise=noise_level(vx), accel_noise=noise_level(ax),
                              lateral_term=lateral)
    return fused


def segment(s: np.ndarray, curvature: np.ndarray) -> list[tuple[str, str, float, float]]:
    """Straights and left and right turns along a path, each at least MIN_SECTION long.

    Parameters
    ----------
    s, curvature : numpy.ndarray
        Arc length [m] and curvature [1/m, positive left] on one grid.
    """
    kind = np.where(np.abs(curvature) < 1.0 / STRAIGHT_RADIUS, 0,
                    np.where(curvature > 0.0, 1, -1))
    runs = []  # [kind, s0, s1]
    start = 0
    for i in range(1, kind.size + 1):
        if i == kind.size or kind[i] != kind[start]:
            runs.append([int(kind[start]), float(s[start]), float(s[min(i, kind.size - 1)])])
            start = i
    changed = True
    while changed and len(runs) > 1:
        changed = False
        lengths = [r[2] - r[1] for r in runs]
        i = int(np.argmin(lengths))
        if lengths[i] < MIN_SECTION:
            j = i - 1 if i == len(runs) - 1 or (i > 0 and lengths[i - 1] >= lengths[i + 1]) \
                else i + 1
            lo, hi = min(i, j), max(i, j)
            keep = runs[j][0]
            runs[lo:hi + 1] = [[keep, runs[lo][1], runs[hi][2]]]
            changed = True
        # neighbours of one kind merge
        merged = [runs[0]]
        for r in runs[1:]:
            if r[0] == merged[-1][0]:
                merged[-1][2] = r[2]
                changed = True
            else:
                merged.append(r)
        runs = merged
    names = {0: "straight", 1: "left turn", -1: "right turn"}
    return [(f"S{i + 1}", names[k], a, b) for i, (k, a, b) in enumerate(runs)]


def replay_path(rec: Recording, *, deceleration: float = 4.0, inputs: bool = True,
                lateral_velocity: np.ndarray | None = None) -> ReplayPath:
    """The path and speed target of a recording (see the module docstring).

    Parameters
    ----------
    rec
        A recording with time, vx and positions (or yaw or yaw rate).
    deceleration
        Of the braking tail appended after the recording ends [m/s2].
    inputs
        Replay the recorded steer and speed when the steer is recorded (else, or when False,
        the driver model follows the recorded path).
    lateral_velocity
        Lateral speed at the recording's samples [m/s], for the speed target's v r term
        where the recording holds no ``vy`` (:func:`refine_speed_target` takes it from a
        replay).

    Raises
    ------
    InputError
        When the recording lacks what a replay needs, or the car barely moves.
    """
    if not rec.has("time"):
        raise InputError("the recording has no time", file=rec.source, key="time",
                         expected="a time channel (a replay follows the car through time)")
    t = np.asarray(rec.channel("time"), dtype=float)
    speed = _speed(rec)
    x, y = _positions(rec)
    moving = np.flatnonzero(speed > MIN_SPEED)
    if moving.size < 10:
        raise InputError("the car hardly moves in the recording", file=rec.source, key="vx",
                         expected=f"speeds above {MIN_SPEED:g} m/s")
    # the car at rest before it sets off and after it stops adds nothing to a replay
    first, last = int(moving[0]), int(moving[-1]) + 1
    t, speed, x, y = t[first:last], speed[first:last], x[first:last], y[first:last]
    step = np.hypot(np.diff(x), np.diff(y))
    sample_s = np.concatenate(([0.0], np.cumsum(step)))
    length = float(sample_s[-1])
    if length < 4.0 * MIN_SECTION:
        raise InputError(f"the car moves {length:.1f} m in the recording", file=rec.source,
                         key="position_x", expected=f"at least {4 * MIN_SECTION:g} m driven")
    keep = np.concatenate(([True], step > 1e-6))  # samples at rest add no path
    s_grid = np.arange(0.0, length, PATH_STEP)
    sigma = SMOOTHING / PATH_STEP
    xs = gaussian_filter1d(np.interp(s_grid, sample_s[keep], x[keep]), sigma, mode="nearest")
    ys = gaussian_filter1d(np.interp(s_grid, sample_s[keep], y[keep]), sigma, mode="nearest")
    heading = np.unwrap(np.arctan2(np.gradient(ys), np.gradient(xs)))
    curvature = gaussian_filter1d(np.gradient(heading, s_grid), sigma, mode="nearest")
    # the path's own length after smoothing: the samples' arc length rescaled onto it
    s_path = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(xs), np.diff(ys)))))
    sample_s = sample_s * (s_path[-1] / max(length, 1e-9))
    length = float(s_path[-1])
    v_rec = np.interp(s_path, sample_s[keep], speed[keep])
    # a stop on the way would hold the driver there for ever: the target keeps it rolling
    # through (samples that slow are not compared)
    v_rec = np.maximum(gaussian_filter1d(v_rec, sigma, mode="nearest"), MIN_SPEED)
    # braking tail: straight on from the end, down to rest
    v_end = float(max(v_rec[-1], 0.0))
    tail = v_end ** 2 / (2.0 * deceleration) + 10.0
    s_tail = length + np.arange(PATH_STEP, tail + PATH_STEP, PATH_STEP)
    h_end = heading[-1]
    x_all = np.concatenate((xs, xs[-1] + (s_tail - length) * np.cos(h_end)))
    y_all = np.concatenate((ys, ys[-1] + (s_tail - length) * np.sin(h_end)))
    s_all = np.concatenate((s_path, s_tail))
    heading_all = np.concatenate((heading, np.full(s_tail.size, h_end)))
    curvature_all = np.concatenate((curvature, np.zeros(s_tail.size)))
    # 10 m on at the last speed, then braking to rest exactly at the end of the tail
    v2_tail = np.clip(v_end ** 2 - 2.0 * deceleration * (s_tail - length - 10.0), 0.0,
                      v_end ** 2)
    v2 = np.concatenate((v_rec ** 2, v2_tail))
    acc = np.append(0.5 * np.diff(v2) / np.diff(s_all), 0.0)
    sections = segment(s_path, curvature)
    sections[-1] = (*sections[-1][:3], float(s_all[-1]))  # the last section takes the tail
    # the road under the car is resolved in cells of CELL metres (where a local effect acts)
    cell_starts = np.arange(0.0, s_all[-1], CELL)
    section = np.clip(np.searchsorted(cell_starts, s_all, side="right") - 1, 0,
                      cell_starts.size - 1).astype(np.int64)
    labels = tuple(f"C{i + 1}" for i in range(cell_starts.size))
    path = SampledPath(
        np.ascontiguousarray(s_all), np.ascontiguousarray(x_all),
        np.ascontiguousarray(y_all), np.ascontiguousarray(heading_all),
        np.ascontiguousarray(curvature_all), section, labels,
        [(lab, a, a + CELL) for lab, a in zip(labels, cell_starts, strict=True)],
        np.ascontiguousarray(v2),
        np.ascontiguousarray(acc), v2.copy(), acc.copy(), name=f"replay of {rec.source}",
        nominal_lap_time=float(t[-1] - t[0]))
    compared = (sample_s > SETTLING) & (sample_s < length - 5.0) & (speed > COMPARED_SPEED)
    steer = throttle = brake = None
    if rec.has("steer") and inputs:
        # the steer drives the car: sensor noise smoothed over a few samples first
        step_t = float(np.median(np.diff(t)))
        steer = gaussian_filter1d(_finite_interp(rec.channel("time"), rec.channel("steer"))
                                  [first:last], max(INPUT_SMOOTHING / step_t, 0.5))
        # the speed is held by a controller, which must not chase the sensor's noise
        if PEDALS_DRIVE and rec.has("throttle") and rec.has("brake"):
            # with the pedals driving, the speed only corrects slow drift
            speed = _speed_target(rec, first, last, speed, PEDAL_SPEED_SMOOTHING / step_t,
                                  lateral_velocity)
            throttle, brake = (np.clip(gaussian_filter1d(_finite_interp(
                rec.channel("time"), rec.channel(name))[first:last],
                max(PEDAL_SMOOTHING / step_t, 0.5)), -0.05, 1.0)
                for name in ("throttle", "brake"))  # noise about 0 kept: clipping it biases
        else:
            speed = _speed_target(rec, first, last, speed, ACCEL_SMOOTHING / step_t,
                                  lateral_velocity)
    return ReplayPath(path, sample_s, length, sections, t, compared, first, last, steer,
                      speed, throttle, brake)


def scaled_tyre(tyre: TableTyre, lateral: float) -> TableTyre:
    """The table with its lateral force and aligning moment scaled by ``lateral`` [-]
    (cornering stiffness and lateral grip together, as a different compound or pressure)."""
    if lateral == 1.0:
        return tyre
    values = tyre.values.copy()
    values[..., 1:] *= lateral
    return TableTyre(tyre.slip_ratio, tyre.slip_angle, tyre.fz, tyre.camber, values,
                     tyre.sigma_lateral, tyre.sigma_longitudinal,
                     tyre.source + f" (lateral x{lateral:.3f})")


#: Replay speed controller: proportional [1/s] and integral [1/s2] gains on the speed error.
REPLAY_GAINS = (4.0, 4.0)
#: With the recorded pedals driving: the correction that holds the replay on the recorded
#: speed [1/s, 1/s2]. Tight, so that a force the model misses shows where it acts, as the
#: correction's share of the pedal force and in the accelerometer, and the lateral response
#: is compared at the recorded speed.
PEDAL_GAINS = (3.0, 2.0)


def drive(replay: ReplayPath, car: Car, effects: Sequence[AppliedEffect] = ()) -> DriveRun:
    """Drive the replay with ``car`` (and ``effects``), in the replay's mode.

    Raises
    ------
    RunError
        As :func:`vehicle.simulation.run`, naming the time and section of a blow-up.
    """
    if replay.mode == "path":
        return run(replay.path, car.vehicle, car.tyre, car.driver, car.settings,
                   effects=effects)
    from diagnose import kernels as dk
    from vehicle.effects import packed
    from vehicle.parameters import pack

    cells = replay.cells
    vp, road = packed(pack(car.vehicle), cells.size, effects)
    starts = np.append(cells, 1e12)
    dt = car.settings["time_step"]
    every = car.settings.every
    t = replay.time
    accel = np.gradient(replay.speed, t)
    if replay.throttle is not None:
        pedal_inputs = (np.ascontiguousarray(replay.throttle), np.ascontiguousarray(replay.brake))
        gains = PEDAL_GAINS
    else:
        pedal_inputs = (np.zeros(0), np.zeros(0))
        gains = REPLAY_GAINS
    state = np.zeros(vk.N_STATE)
    state[vk.S_U] = replay.speed[0]
    state[vk.S_OM:vk.S_OM + 4] = replay.speed[0] / car.vehicle["rolling_radius"]
    rows = int((t[-1] - t[0]) / (dt * every)) + 2
    record = np.zeros((rows, vk.N_RECORD))
    start = time_module.perf_counter()
    status, n, reached = dk.replay(
        state, vp, car.driver.pack(), *car.tyre.kernel_arrays(), starts, road,
        np.ascontiguousarray(t), np.ascontiguousarray(replay.steer),
        np.ascontiguousarray(replay.speed), np.ascontiguousarray(accel),
        *pedal_inputs, np.array(gains), dt, every, record)
    wall = time_module.perf_counter() - start
    if status != vk.OK:
        s = record[max(n - 1, 0), vk.C_S]
        label = replay.sections[int(replay.section_of(np.array([s]))[0])][0]
        raise RunError(f"the replay blew up at t = {reached:.3f} s in section {label} "
                       f"(s = {s:.1f} m): non-finite or runaway state; reduce "
                       "simulation.time_step or check the hypothesis' values",
                       time=reached, section=label)
    return DriveRun(record[:n].copy(), replay.path, car.vehicle, car.driver, car.settings,
                    car.tyre, [], float(reached), wall)


def refine_speed_target(rec: Recording, replay: ReplayPath, car: Car) -> ReplayPath:
    """``replay`` with its speed target's v r term from ``car``'s replay of it, where the
    recording holds no lateral speed (else ``replay`` itself).

    In a turn the body frame turns under the speed: du/dt = ax + v r, and v r (a few
    hundredths of m/s2 on a handling route) would otherwise be left to the target's slowly
    drifting term, which then has to drift fast and lets the speed sensor's noise through.
    The lateral speed is the model's, so ``car`` should be the calibrated car: the nominal
    car's lateral speed can be 40 % off where the tyres' grip or the centre of gravity are.

    Parameters
    ----------
    rec
        The recording ``replay`` was made from (:func:`replay_path`).
    replay
        Its replay.
    car
        The car whose replay gives the lateral speed.
    """
    if not (FUSE_SPEED and replay.mode == "inputs" and rec.has("ax") and rec.has("yaw_rate")
            and not rec.has("vy")):
        return replay
    try:
        record = drive(replay, car).record
    except RunError:  # the hypotheses' replays will say where; the target stays as it is
        return replay
    t = np.asarray(rec.channel("time"), dtype=float)
    lateral = np.interp(t, record[:, vk.C_T], record[:, vk.C_VY], left=0.0, right=0.0)
    return replay_path(rec, lateral_velocity=lateral)


def replay_channels(replay: ReplayPath, result: DriveRun, wanted: Sequence[str]
                    ) -> dict[str, np.ndarray]:
    """The replay's channels at the recorded samples: by time in ``inputs`` mode, by
    distance in ``path`` mode (:func:`simulated_channels`)."""
    if replay.mode == "path":
        return simulated_channels(replay.sample_s, result, wanted)
    return simulated_channels(replay.time, result, wanted, by="time")


def simulated_channels(at_values: np.ndarray, result: DriveRun,
                       wanted: Sequence[str], by: str = "distance") -> dict[str, np.ndarray]:
    """The run's channels at arc lengths (``by="distance"``) or times (``by="time"``)
    ``at_values`` [m or s].

    Returns
    -------
    dict
        Channel name → ``(n_samples,)`` or, for wheel channels, ``(n_samples, 4)`` in the order
        LF, RF, LR, RR; NaN where the run did not reach.
    """
    record = result.record
    s = record[:, vk.C_S] if by == "distance" else record[:, vk.C_T]
    moving = np.concatenate(([True], np.diff(s) > 1e-9))
    s_run = s[moving]
    rows = record[moving]
    target = at_values
    out: dict[str, np.ndarray] = {}

    def at(values: np.ndarray) -> np.ndarray:
        got = np.interp(target, s_run, values, left=np.nan, right=np.nan)
        return got

    vp = result.vehicle
    for name in wanted:
        if name in _CHASSIS:
            out[name] = at(rows[:, _CHASSIS[name]])
        elif name in _WHEEL:
            c = vk.WHEEL_CHANNELS.index(_WHEEL[name])
            out[name] = np.stack([at(rows[:, vk.N_CHASSIS + i * vk.N_WHEEL_CH + c])
                                  for i in range(4)], axis=1)
        elif name == "wheel_speed":
            out[name] = np.stack([at(rows[:, vk.C_OMEGA + i]) for i in range(4)], axis=1)
        elif name in ("throttle", "brake"):
            out[name] = at(pedals(rows, vp)[0 if name == "throttle" else 1])
        elif name == "pedal_force":
            out[name] = at(pedal_force(*pedals(rows, vp), 0.5 * (rows[:, vk.C_OMEGA]
                                                             + rows[:, vk.C_OMEGA + 1]), vp))
        else:
            raise KeyError(name)
    return out


def pedals(record: np.ndarray, vehicle: VehicleParameters) -> tuple[np.ndarray, np.ndarray]:
    """Throttle and brake pedal shares [-] of recorded rows: the drive torque over what the
    engine could give at that wheel speed, the brake torque over the full-pedal torque (a
    linear pedal map, as the vehicle file declares the car)."""
    def total(channel: int) -> np.ndarray:
        c = vk.WHEEL_CHANNELS.index(channel)
        return sum(record[:, vk.N_CHASSIS + i * vk.N_WHEEL_CH + c] for i in range(4))

    omega = 0.5 * (record[:, vk.C_OMEGA] + record[:, vk.C_OMEGA + 1])
    power = vehicle["max_power"] * vehicle["driveline_efficiency"]
    limit = np.minimum(vehicle["max_axle_torque"], power / np.maximum(omega, 1e-6))
    return total(vk.W_TDRIVE) / limit, total(vk.W_TBRAKE) / vehicle["max_brake_torque"]


def pedal_force(throttle: np.ndarray, brake: np.ndarray, omega_front: np.ndarray,
                vehicle: VehicleParameters) -> np.ndarray:
    """Longitudinal force the pedals ask of the tyres [N]: drive torque less brake torque over
    the loaded radius, through the linear pedal map of :func:`pedals`.

    One signed series rather than two pedals: a correction of either sign shows in it as it
    is, where split over two pedals it would be rectified.
    """
    power = vehicle["max_power"] * vehicle["driveline_efficiency"]
    limit = np.minimum(vehicle["max_axle_torque"], power / np.maximum(omega_front, 1e-6))
    return (throttle * limit - brake * vehicle["max_brake_torque"]) / vehicle["loaded_radius"]


def recorded_channels(rec: Recording, wanted: Sequence[str],
                      vehicle: VehicleParameters | None = None) -> dict[str, np.ndarray]:
    """The recording's channels in the layout of :func:`simulated_channels` (wheel channels
    ``(n, 4)`` LF, RF, LR, RR with NaN for wheels not recorded); ``pedal_force`` is derived
    from the pedals through ``vehicle``'s pedal map."""
    from diagnose.channels import WHEELS, spec

    out: dict[str, np.ndarray] = {}
    for name in wanted:
        if name == "pedal_force":
            t = rec.channel("time")
            if rec.has("wheel_speed") and {"LF", "RF"} <= set(rec.wheels_of("wheel_speed")):
                omega = 0.5 * (_finite_interp(t, rec.channel("wheel_speed", wheel="LF"))
                               + _finite_interp(t, rec.channel("wheel_speed", wheel="RF")))
            else:
                omega = _speed(rec) / vehicle["rolling_radius"]
            out[name] = pedal_force(_finite_interp(t, rec.channel("throttle")),
                                    _finite_interp(t, rec.channel("brake")), omega, vehicle)
        elif "wheel" in spec(name).dims:
            n = rec.channel("time").size
            block = np.full((n, 4), np.nan)
            for wheel in rec.wheels_of(name):
                block[:, WHEELS.index(wheel)] = rec.channel(name, wheel=wheel)
            out[name] = block
        else:
            out[name] = np.array(rec.channel(name), dtype=float)
    return out


def comparable(rec: Recording) -> list[str]:
    """Channels of COMPARED the recording holds (``pedal_force`` when it holds both pedals)."""
    return [name for name in COMPARED
            if (rec.has("throttle") and rec.has("brake") if name == "pedal_force"
                else rec.has(name))]


__all__ = ["COMPARED", "Car", "ReplayPath", "RunError", "comparable", "drive",
           "recorded_channels", "replay_path", "scaled_tyre", "segment", "simulated_channels"]
