"""Recordings with a concealed effect, for proving the diagnosis (and for its example).

A "true" car, the nominal one with its uncertain parameters perturbed (so calibration is
needed) and with one effect of :mod:`vehicle.effects` switched on (or none), drives a track.
What a logger would hold is then written as a :class:`diagnose.Recording`: channels sampled at
the logger's rate, with sensor noise, accelerometer and gyro bias and a small delay. The truth
(effect, its values, where it acts, the perturbation) is returned apart and never enters the
recording's data or attributes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import xarray as xr

from diagnose.calibration import CALIBRATED, apply
from diagnose.channels import WHEELS, spec
from diagnose.compare import JUDGING_WINDOW
from diagnose.recording import Recording
from diagnose.replay import Car
from tracks import Section, Track
from vehicle import kernels as vk
from vehicle.effects import EFFECTS, AppliedEffect
from vehicle.path import SampledPath, sample
from vehicle.simulation import DriveRun, RunError, prepare, run

#: Routes drawn at most for one recording before giving up.
ATTEMPTS = 8
#: Channels a generated recording holds (vy only when the logger has an optical sensor).
LOGGED = ("position_x", "position_y", "vx", "ax", "ay", "yaw_rate", "steer", "throttle",
          "brake", "wheel_speed")


@dataclass(frozen=True)
class Truth:
    """What the generator concealed; kept apart from the recording.

    Attributes
    ----------
    effect : AppliedEffect or None
        The effect switched on, on the generator's own path sections.
    spans : list of (float, float)
        Stretches of path [m] where the effect moves the recorded channels by more than the
        noise (where a diagnosis should locate it).
    factors : dict
        The calibration factors of the true car against the nominal one.
    size : str
        ``"small"`` or ``"large"``: the lower or upper half of the effect's realistic range.
    noise : float
        Sensor noise as a fraction of each channel's standard deviation.
    track : str
        Name of the track driven.
    """

    effect: AppliedEffect | None
    spans: list
    factors: dict
    size: str
    noise: float
    track: str
    extra: dict = field(default_factory=dict)


def random_track(rng: np.random.Generator, name: str = "generated") -> Track:
    """A handling route: straights with speed changes (12-40 m/s), left and right curves at
    2-7 m/s2, and now and then a lane change; about 1-1.5 km."""
    sections: list[Section] = []
    speed = float(rng.uniform(14.0, 22.0))
    n = int(rng.integers(6, 9))
    for i in range(n):
        label = f"G{i + 1}"
        kind = rng.choice(["straight", "curve", "curve", "lane"]) if i > 0 else "straight"
        if kind == "straight":
            end = float(np.clip(speed + rng.uniform(-6.0, 10.0), 12.0, 40.0))
            length = float(rng.uniform(120.0, 260.0))
            sections.append(Section(label, "straight", length, speed, end))
        elif kind == "curve":
            ay = float(rng.uniform(2.0, 7.0))
            radius = float(np.clip(speed ** 2 / ay, 35.0, 400.0))
            angle = float(rng.uniform(0.6, 2.2))
            sections.append(Section(label, "curve", max(radius * angle, 60.0), speed, speed,
                                    radius=radius, direction=int(rng.choice([-1, 1]))))
            end = speed
        else:
            length = float(rng.uniform(70.0, 110.0))
            shift = float(rng.choice([-1, 1]) * rng.uniform(2.5, 3.5))
            sections.append(Section(label, "double_lane_change", length, speed, speed,
                                    direction=int(np.sign(shift)), lateral_shift=shift))
            end = speed
        speed = end
    # at the end the car slows to a stop at a gentle 2.5 m/s2 (no locked wheels)
    sections.append(Section(f"G{n + 1}", "straight", 60.0, speed, speed))
    sections.append(Section(f"G{n + 2}", "straight", speed ** 2 / 5.0 + 5.0, speed, 0.0))
    return Track(name, tuple(sections), transition_length=20.0)


def _in_range(rng: np.random.Generator, low: float, high: float, large: bool) -> float:
    mid = 0.5 * (low + high)
    return float(rng.uniform(mid, high) if large else rng.uniform(low, mid))


def sample_effect(name: str, rng: np.random.Generator, path: SampledPath, large: bool
                  ) -> AppliedEffect:
    """An effect with values from its realistic range (lower or upper half), on sections of
    ``path`` suited to it (grade on straights, bank and grip on curves)."""
    kinds = {lab: ("curve" if np.mean(np.abs(path.curvature[path.section == k])) > 1 / 400
                   else "straight") for k, lab in enumerate(path.labels)}
    curves = [k for k, lab in enumerate(path.labels) if kinds[lab] == "curve"]
    straights = [k for k, lab in enumerate(path.labels)
                 if kinds[lab] == "straight" and 0 < k < len(path.labels) - 1]
    sign = float(rng.choice([-1.0, 1.0]))
    if name == "aero_downforce":
        total = _in_range(rng, 1.0, 3.5, large)
        front = float(rng.uniform(0.35, 0.5))
        return AppliedEffect(name, {"lift_area_front": total * front,
                                    "lift_area_rear": total * (1.0 - front)})
    if name == "road_grade":
        chosen = tuple(sorted(rng.choice(straights or [1], size=1, replace=False).tolist()))
        return AppliedEffect(name, {"grade": sign * _in_range(rng, 0.02, 0.08, large)}, chosen)
    if name == "road_bank":
        k = int(rng.choice(curves or [1]))
        turn = np.sign(np.mean(path.curvature[path.section == k])) or 1.0
        # a curve banked into the turn (the usual) or, now and then, against it (crossfall)
        into = rng.uniform() < 0.75
        return AppliedEffect(name, {"bank": turn * (1 if into else -1)
                                    * _in_range(rng, 0.03, 0.10, large)}, (k,))
    if name == "road_friction":
        # the curve where the car works its tyres hardest
        k = max(curves or [1], key=lambda c: float(np.max(
            np.abs(path.curvature[path.section == c]) * path.target_v2[path.section == c])))
        return AppliedEffect(name, {"friction_factor": 1.0 - _in_range(rng, 0.25, 0.45, large)},
                             (int(k),))
    if name == "rolling_resistance_speed":
        return AppliedEffect(name, {"speed_coefficient": _in_range(rng, 0.01, 0.05, large)})
    if name == "toe_misalignment":
        return AppliedEffect(name, {"toe_offset": sign * _in_range(rng, 0.002, 0.008, large)},
                             option=str(rng.choice(WHEELS)))
    if name == "steer_compliance":
        return AppliedEffect(name, {"compliance": _in_range(rng, 3e-6, 1.5e-5, large)})
    if name == "carcass_lag":
        return AppliedEffect(name, {"relaxation_factor": _in_range(rng, 1.6, 3.0, large)})
    if name == "tyre_growth":
        return AppliedEffect(name, {"growth": _in_range(rng, 4e-6, 2e-5, large)})
    raise KeyError(name)


def true_factors(rng: np.random.Generator, spread: float) -> dict[str, float]:
    """Calibration factors of a real car against its nominal file, each within +-spread."""
    return {p.name: float(rng.uniform(1.0 - spread, 1.0 + spread)) for p in CALIBRATED}


def drive_track(car: Car, track: Track, effects: Sequence[AppliedEffect] = ()) -> DriveRun:
    """The car over a track at its drivable target, with effects."""
    path = sample(track, 0.5)
    path, findings, _ = prepare(path, car.vehicle, car.tyre, car.driver["planning_margin"])
    return run(path, car.vehicle, car.tyre, car.driver, car.settings, findings=findings,
               effects=effects)


def log(result: DriveRun, rng: np.random.Generator, *, noise: float, rate: float = 50.0,
        delay: float = 0.0, bias: dict | None = None, channels: Sequence[str] = LOGGED,
        sigma: dict | None = None, start: float = 0.0) -> xr.Dataset:
    """What a logger holds of a run: channels at ``rate`` [Hz] from ``start`` [s], delayed by
    ``delay`` [s], with white noise of ``noise`` times each channel's standard deviation over
    the run (its range of use), or of ``sigma[channel]`` [SI] where given, and additive
    ``bias`` per channel."""
    from diagnose.replay import pedals

    record = result.record
    t_run = record[:, vk.C_T]
    moving_end = t_run[-1]
    time = np.arange(start, moving_end, 1.0 / rate)
    bias = bias or {}

    def at(values: np.ndarray, lag: float) -> np.ndarray:
        return np.interp(time - lag, t_run, values)

    data = {}
    columns = {"position_x": vk.C_X, "position_y": vk.C_Y, "vx": vk.C_VX, "vy": vk.C_VY,
               "ax": vk.C_AX, "ay": vk.C_AY, "yaw_rate": vk.C_R, "steer": vk.C_STEER}

    throttle, brake = pedals(record, result.vehicle)
    pedal = {"throttle": throttle, "brake": brake}
    for name in channels:
        declared = spec(name)
        if name in columns:
            values = at(record[:, columns[name]], 0.0 if name.startswith("position") else delay)
        elif name in pedal:
            values = at(pedal[name], delay)
        elif name == "wheel_speed":
            values = np.stack([at(record[:, vk.C_OMEGA + i], delay) for i in range(4)], axis=1)
        else:
            raise KeyError(name)
        if name.startswith("position"):
            scale = 0.05  # m, a differential GNSS receiver
            values = values + rng.normal(0.0, scale, values.shape)
        else:
            spread = float(np.std(values))
            scale = (sigma or {}).get(name, noise * spread)
            values = values + rng.normal(0.0, scale, values.shape) \
                + bias.get(name, 0.0)
        if name in ("throttle", "brake"):
            values = np.clip(values, -0.05, 1.05)
        data[name] = (declared.dims, values, {"units": declared.unit})
    return xr.Dataset(data, coords={"time": ("time", time, {"units": "s"}),
                                    "wheel": ("wheel", list(WHEELS))})


def effect_spans(clean: DriveRun, with_effect: DriveRun, noise: float,
                 channels: Sequence[str]) -> list[tuple[float, float]]:
    """Stretches of path where ``with_effect`` departs from ``clean`` on one of ``channels``
    by more than twice the logger's noise averaged over the diagnosis' judging window (what a
    diagnosis can see), merged across gaps under 20 m.

    The noise is ``noise`` times the channel's standard deviation per sample at 50 Hz; a
    Gaussian window of ``JUDGING_WINDOW`` divides its standard deviation by
    ``sqrt(2 sqrt(pi) w)``, ``w`` the window in samples."""
    from diagnose.replay import simulated_channels

    s = clean.record[:, vk.C_S]
    grid = np.arange(0.0, s[-1], 1.0)

    a = simulated_channels(grid, clean, channels)
    b = simulated_channels(grid, with_effect, channels)
    flagged = np.zeros(grid.size, dtype=bool)
    for name in channels:
        x, y = np.atleast_2d(a[name].T).T, np.atleast_2d(b[name].T).T
        spread = float(np.nanstd(x))
        diff = np.abs(y - x)
        if diff.ndim > 1:
            diff = np.nanmax(diff, axis=1)
        kernel = np.ones(15) / 15.0
        smooth = np.convolve(np.nan_to_num(diff), kernel, mode="same")
        averaged = max(noise, 0.005) * spread / np.sqrt(
            2.0 * np.sqrt(np.pi) * JUDGING_WINDOW * 50.0)
        flagged |= smooth > 2.0 * averaged
    spans: list[tuple[float, float]] = []
    start = None
    for i, f in enumerate(flagged):
        if f and start is None:
            start = grid[i]
        if not f and start is not None:
            spans.append((float(start), float(grid[i])))
            start = None
    if start is not None:
        spans.append((float(start), float(grid[-1])))
    merged: list[tuple[float, float]] = []
    for span in spans:
        if merged and span[0] - merged[-1][1] < 20.0:
            merged[-1] = (merged[-1][0], span[1])
        else:
            merged.append(span)
    return merged


def generate(car: Car, rng: np.random.Generator, effect: str | None, *, noise: float,
             spread: float = 0.1, large: bool | None = None, track: Track | None = None,
             with_vy: bool | None = None, concealed: AppliedEffect | None = None
             ) -> tuple[Recording, Truth]:
    """One recording with one concealed effect (or none, ``effect=None``) and its truth.

    Parameters
    ----------
    car
        The nominal car; the true car is it with its calibration factors perturbed by up to
        ``spread``.
    rng
        Random generator (track, perturbation, effect values, sensors).
    effect
        Registry name of the effect concealed, or None.
    noise
        Sensor noise as a fraction of each channel's standard deviation.
    large
        Effect value from the upper half of its range (default: drawn).
    concealed
        The effect with its values given (instead of ``effect`` drawn from its range).
    """
    given = track
    large = bool(rng.uniform() < 0.5) if large is None else large
    for attempt in range(ATTEMPTS):
        # a drawn route the driver cannot keep to (a slippery curve taken fast) is drawn anew:
        # a recording of a car off the road is not what the catalogue is for
        track = given or random_track(rng)
        factors = true_factors(rng, spread)
        true_car = apply(car, factors)
        path = sample(track, 0.5)
        applied = concealed if concealed is not None else (
            None if effect is None else sample_effect(effect, rng, path, large))
        try:
            clean = drive_track(true_car, track)
            result = drive_track(true_car, track, [applied] if applied else [])
            break
        except RunError:
            if given is not None or attempt == ATTEMPTS - 1:
                raise
    logged = list(LOGGED) + (["vy"] if (with_vy if with_vy is not None
                                       else rng.uniform() < 0.3) else [])
    spans = [] if applied is None else effect_spans(
        clean, result, noise, [c for c in EFFECTS.get(applied.name).shows_in
                               if c in ("ax", "ay", "yaw_rate", "vy", "pedal_force", "vx",
                                        "wheel_speed")] or ["yaw_rate"])
    bias = {"ax": float(rng.normal(0.0, 0.05)), "ay": float(rng.normal(0.0, 0.05)),
            "yaw_rate": float(rng.normal(0.0, 0.002))}
    delay = float(rng.uniform(0.0, 0.02))
    ds = log(result, rng, noise=noise, delay=delay, bias=bias, channels=logged)
    ds.attrs["title"] = f"logged run on {track.name}"
    recording = Recording(ds, source=f"generated ({track.name})")
    truth = Truth(applied, spans, factors, "large" if large else "small", noise, track.name,
                  {"bias": bias, "delay": delay})
    return recording, truth
