"""Simulation mode (seed 002, sections 2 and 6.1): the tyre driven by a wheel's hub history.

The hub's speed, slip angle, camber and vertical load come from the history (a vehicle run or a
recording); the wheel's spin follows the history's slip ratio, optionally corrected so that the
tyre's longitudinal force tracks the history's (the table tyre and this tyre need not share a
rolling radius, and it is the force, not the slip, that does the work). The tyre's own carcass
dynamics and brushes run in between; per-brush wear accumulates on the tyre's state.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from parrt.datasets import global_attributes
from parrt.kernels import (
    N_TOTALS,
    PLATE_YAW,
    RING_CAMBER,
    TOTAL_FRICTION_POWER,
    TOTAL_FX,
    TOTAL_FY,
    TOTAL_FZ,
    TOTAL_MZ,
    TOTAL_WEAR_MASS,
)
from parrt.model import TyreModel, TyreState
from parrt.rig import RigCondition
from parrt.stepper import (
    LOAD_STEP,
    advance,
    footprint_load,
    start_under_load,
    step_count,
    step_size,
    to_wheel_frame,
)
from toolbox.inputs import InputError

SLIP_LIMIT = 0.95  # |slip ratio| the force tracking may command
TRACKING_TIME = 0.02  # s: time constant of the force tracking
# rad: the most the lateral force tracking may add to the history's slip angle; beyond it the
# history asks more lateral force than the tyre has, and the integrator would only wind up
ANGLE_CORRECTION_LIMIT = 0.05


@dataclass(frozen=True)
class HubHistory:
    """What the hub of one wheel does over time (SI, ISO axes).

    Attributes
    ----------
    time : numpy.ndarray
        Increasing times [s].
    speed : numpy.ndarray
        Longitudinal speed of the wheel centre over the road, wheel axes [m/s], >= 0.
    slip_angle, slip_ratio, camber : numpy.ndarray
        Kinematic slip angle [rad], slip ratio [-] and inclination [rad] of the wheel.
    fz : numpy.ndarray
        Vertical load [N] (0 or less: the wheel is off the ground).
    fx, fy : numpy.ndarray or None
        The history's tyre forces [N], to track (fx) and to compare with (both).
    label : str
        Which wheel.
    """

    time: np.ndarray
    speed: np.ndarray
    slip_angle: np.ndarray
    slip_ratio: np.ndarray
    camber: np.ndarray
    fz: np.ndarray
    fx: np.ndarray | None = None
    fy: np.ndarray | None = None
    label: str = "wheel"

    def __post_init__(self) -> None:
        n = np.asarray(self.time).size
        if n < 2 or np.any(np.diff(self.time) <= 0.0):
            raise InputError("time must increase", key=f"{self.label}.time",
                             expected="at least two increasing times")
        for name in ("speed", "slip_angle", "slip_ratio", "camber", "fz", "fx", "fy"):
            values = getattr(self, name)
            if values is None:
                continue
            if np.asarray(values).shape != (n,) or not np.all(np.isfinite(values)):
                raise InputError(f"{n} finite values needed", key=f"{self.label}.{name}",
                                 expected="one finite value per time")
        if np.any(np.asarray(self.speed) < 0.0):
            raise InputError("negative speed", key=f"{self.label}.speed",
                             expected="forward rolling, speed >= 0")

    @classmethod
    def from_vehicle_run(cls, run: xr.Dataset, wheel: str) -> HubHistory:
        """The history of one wheel of a ``vehicle_run.nc`` Dataset."""
        if wheel not in run["wheel"].values:
            raise InputError(f"no wheel {wheel!r}", key="wheel",
                             expected=", ".join(map(str, run["wheel"].values)))
        w = run.sel(wheel=wheel)
        return cls(run["time"].values, np.maximum(w["hub_speed"].values, 0.0),
                   w["slip_angle"].values, w["slip_ratio"].values, w["camber"].values,
                   w["Fz"].values, w["Fx"].values, w["Fy"].values, label=wheel)


def chunk_inputs(history: HubHistory, centres: np.ndarray) -> dict[str, np.ndarray]:
    """The history's inputs at the chunk centres (linear interpolation), once for the lap.

    Parameters
    ----------
    history
        The wheel's hub history.
    centres
        Chunk centre times [s].

    Returns
    -------
    dict of numpy.ndarray
        ``speed`` [m/s], ``slip_angle`` [rad], ``slip_ratio`` [-], ``camber`` [rad], ``fz``
        [N], and ``fx``, ``fy`` [N] where the history has them, one value per chunk.
    """
    return {name: np.interp(centres, history.time, getattr(history, name))
            for name in ("speed", "slip_angle", "slip_ratio", "camber", "fz", "fx", "fy")
            if getattr(history, name) is not None}


def chunk_at(inputs: dict[str, np.ndarray], k: int) -> dict[str, float]:
    """Chunk ``k``'s inputs of :func:`chunk_inputs`, as the floats
    :func:`advance_chunk` takes.

    Parameters
    ----------
    inputs
        :func:`chunk_inputs` of the lap.
    k
        The chunk.
    """
    return {name: float(values[k]) for name, values in inputs.items()}


def simulate_history(model: TyreModel, history: HubHistory, *, chunk: float = 2e-3,
                     track_fx: bool = True, track_fy: bool = True,
                     state: TyreState | None = None,
                     progress: Callable[[float], None] | None = None,
                     threads: int = 1) -> tuple[xr.Dataset, TyreState]:
    """Drive the tyre through a hub history, the transient brush update every step
    (:func:`parrt.quasi_steady.simulate_history_quasi_steady` carries the steady field where
    the inputs hold still).

    Parameters
    ----------
    model
        The tyre.
    history
        Hub motion and load over time.
    chunk
        Inputs are held over chunks of this length [s]; outputs are chunk means.
    track_fx
        Correct the slip ratio so the tyre's Fx follows the history's (when it has Fx).
    track_fy
        Correct the slip angle so the tyre's Fy follows the history's (when it has Fy), by at
        most ``ANGLE_CORRECTION_LIMIT``. Seed 002 (section 6.1) drives the tyre by the hub
        forces of the vehicle simulation: the forces are what the car's motion needed, while
        the slips are those at which the vehicle's table tyre gave them, and a table, which
        interpolates, and the brush tyre never agree exactly.
    state
        Initial state (continued in place, wear included); default a new tyre.
    progress
        Called with the fraction done.
    threads
        Threads of the brush layer (:func:`parrt.stepper.advance`); the same result to the
        bit, default 1.
    Returns
    -------
    (xarray.Dataset, TyreState)
        Chunk means over ``time`` of the forces (ISO wheel axes), load, frictional power and wear
        rate, the differences to the history's forces, and the final state with its wear map.
    """
    state = model.new_state() if state is None else state
    start, end = float(history.time[0]), float(history.time[-1])
    n_chunks = max(int(math.ceil((end - start) / chunk)), 1)
    edges = np.linspace(start, end, n_chunks + 1)
    centres = 0.5 * (edges[1:] + edges[:-1])
    held = chunk_inputs(history, centres)
    means = np.zeros((n_chunks, N_TOTALS))
    extra = np.zeros((n_chunks, 2))  # wheel-frame Fx, Fy
    correction = 0.0
    angle_correction = 0.0
    # brush theory gives the same 2 c_p a^2 for slip ratio and slip angle; the carcass makes
    # the tyre softer than that, so the tracking is, if anything, slower than TRACKING_TIME
    stiffness = slip_stiffness_estimate(model, float(np.max(history.fz)))
    for k in range(n_chunks):
        t0, t1 = edges[k], edges[k + 1]
        inputs = chunk_at(held, k)
        if inputs["fz"] <= 0.0:
            # off the ground: the brushes leave the road, the carcass relaxes
            continue
        means[k], extra[k] = advance_chunk(model, state, history.label, t0, t1, inputs,
                                           correction, angle_correction, threads)
        speed_x = inputs["speed"]
        if track_fx and history.fx is not None and speed_x > 0.5:
            error = inputs["fx"] - extra[k, 0]
            correction += error / stiffness * (t1 - t0) / TRACKING_TIME
        if track_fy and history.fy is not None and speed_x > 0.5:
            # ISO: Fy falls as the slip angle grows
            error = inputs["fy"] - extra[k, 1]
            angle_correction -= error / stiffness * (t1 - t0) / TRACKING_TIME
            angle_correction = min(max(angle_correction, -ANGLE_CORRECTION_LIMIT),
                                   ANGLE_CORRECTION_LIMIT)
        if progress is not None:
            progress((k + 1) / n_chunks)
    return history_dataset(model, history, centres, means, extra), state


def advance_chunk(model: TyreModel, state: TyreState, label: str, t0: float, t1: float,
                  inputs: dict[str, float], correction: float, angle_correction: float,
                  threads: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """The transient update over one chunk of a hub history, its inputs held.

    Parameters
    ----------
    model, state
        The tyre and its state (advanced in place).
    label
        The wheel, for the error message of a blow-up.
    t0, t1
        The chunk's start and end [s].
    inputs
        The history's inputs at the chunk's middle (``speed`` [m/s], ``slip_angle`` [rad],
        ``slip_ratio`` [-], ``camber`` [rad], ``fz`` [N] > 0).
    correction, angle_correction
        The force tracking's slip-ratio [-] and slip-angle [rad] corrections.
    threads
        Threads of the brush layer.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        The chunk's mean totals (``parrt.kernels.TOTAL_*``, the wear as a rate [kg/s]) and
        its mean wheel-frame Fx, Fy [N].
    """
    fz = inputs["fz"]
    speed_x = inputs["speed"]
    alpha = inputs["slip_angle"] + angle_correction
    kappa = float(np.clip(inputs["slip_ratio"] + correction, -SLIP_LIMIT, SLIP_LIMIT))
    condition = RigCondition(speed_x / max(math.cos(alpha), 1e-6), alpha, kappa,
                             inputs["camber"], fz)
    radius = model.rolling_radius(fz)
    spin = condition.spin(radius)
    steps = step_count(t1 - t0, step_size(model, fz, spin), slack=0.0)
    dt = (t1 - t0) / steps
    start_under_load(model, state, fz)
    hub_vx, hub_vy = condition.hub_velocity
    try:
        totals, structure = advance(
            model, state, steps, dt, hub_vx, hub_vy, spin,
            condition.camber + float(state.displacement[RING_CAMBER]), fz,
            footprint_fz=footprint_load(fz), threads=threads)
    except FloatingPointError as blow_up:
        raise FloatingPointError(
            f"tyre {label} blew up at t = {t0:.4f} s: {blow_up}") from blow_up
    means = totals.mean(axis=0)
    means[TOTAL_WEAR_MASS] = totals[:, TOTAL_WEAR_MASS].sum() / (t1 - t0)
    fx, fy = to_wheel_frame(totals[:, TOTAL_FX], totals[:, TOTAL_FY], structure[:, PLATE_YAW])
    return means, np.array((fx.mean(), fy.mean()))


def slip_stiffness_estimate(model: TyreModel, fz: float) -> float:
    """Longitudinal slip stiffness of the brush layer, ``2 c_p a**2`` at load ``fz`` [N]."""
    fz = max(fz, LOAD_STEP)
    footprint = model.footprint(fz)
    patch_pitch = model.rolling_radius(fz) * 2.0 * math.pi / model.grid.n_theta
    return 2.0 * model.grid.stiffness.sum() / patch_pitch * footprint.half_length ** 2


def history_dataset(model: TyreModel, history: HubHistory, time: np.ndarray, means: np.ndarray,
                    wheel_forces: np.ndarray) -> xr.Dataset:
    """Chunk means of a simulation-mode run, with the differences to the history's forces."""
    data = xr.Dataset(
        {
            "Fx": ("time", wheel_forces[:, 0], {"units": "N", "long_name": "longitudinal force"}),
            "Fy": ("time", wheel_forces[:, 1], {"units": "N", "long_name": "lateral force"}),
            "Mz": ("time", means[:, TOTAL_MZ], {"units": "N m", "long_name": "aligning moment"}),
            "Fz": ("time", means[:, TOTAL_FZ], {"units": "N", "long_name": "normal load"}),
            "friction_power": ("time", means[:, TOTAL_FRICTION_POWER],
                               {"units": "W", "long_name": "frictional power of the tread"}),
            "wear_rate": ("time", means[:, TOTAL_WEAR_MASS],
                          {"units": "kg s-1", "long_name": "tread mass loss rate"}),
        },
        coords={"time": ("time", time, {"units": "s", "long_name": "time (chunk centre)"})},
        attrs=global_attributes(model.tyre, wheel=history.label),
    )
    for name in ("fx", "fy"):
        reference = getattr(history, name)
        if reference is not None:
            target = np.interp(time, history.time, reference)
            difference = data[name.capitalize()].values - target
            data[f"{name.capitalize()}_difference"] = (
                "time", difference,
                {"units": "N", "long_name": f"this tyre's {name.capitalize()} minus the history's"})
            data.attrs[f"rms_{name}_difference_N"] = float(np.sqrt(np.mean(difference ** 2)))
            data.attrs[f"rms_{name}_history_N"] = float(np.sqrt(np.mean(target ** 2)))
    return data
