"""The brush tyre's advance under held hub inputs: the one step the rig, simulation mode and
coupled mode share.

Every route that moves the tyre (the test rig, :mod:`parrt.rig`; simulation mode,
:mod:`parrt.simulate`; the brush tyres in the vehicle loop, :mod:`scenarios.coupled`) holds
the hub's inputs over an interval and calls :func:`advance`: the footprint at the load and the
ring's tilt, the stepping matrices of ring and plate, and ``n`` steps of
:func:`parrt.kernels.advance_tyre`. The pieces around it are here too, so that each is written
once: the static start under load (:func:`start_under_load`), the tyre's own step
(:func:`step_size`, :func:`step_count`), the footprint and spin grids on which the expensive
pieces are reused (:func:`footprint_load`, :func:`spin_on_grid`) and the rotation of the
contact forces from the yawed plate to the wheel (:func:`to_wheel_frame`). The rolling radius
is :meth:`parrt.model.TyreModel.rolling_radius`.

Plain functions with SI arguments: the hub's contact velocity in the wheel frame [m/s], the
wheel spin [rad/s], the ring's inclination to the road [rad] and the load [N].
"""

from __future__ import annotations

import math
import time as _time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from parrt import kernels
from parrt.kernels import N_STRUCTURE, N_TOTALS, RING_Z, TOTAL_WEAR_MASS
from parrt.model import TyreModel, TyreState

STEPS_PER_PITCH = 2  # default time resolution: two steps while a brush moves one pitch
# the trailing band advanced together (`trailing_substeps`): two brush pitches in the patch
TRAILING_BAND_PITCHES = 2.0
MAX_STEP = 2e-4  # s: at low speed the structure, not the pitch, limits the step
LOAD_STEP = 50.0  # N: footprints are solved at loads on this grid and scaled in between
SPIN_STEP = 0.5  # rad/s: the ring's gyroscopic terms are evaluated on this grid of spin rates


@dataclass
class StepTimes:
    """Where the wall time of a tyre's steps went [s]."""

    brush: float = 0.0  # inside parrt.kernels.advance_tyre
    footprints: float = 0.0  # footprint look-ups (solves when the load or tilt moved on)
    structure: float = 0.0  # ring and plate stepping matrices
    steps: int = 0  # vehicle steps taken (counted by the caller)


def footprint_load(fz: float) -> float:
    """The load on the ``LOAD_STEP`` grid at which the footprint for load ``fz`` is solved (at
    least one grid step); :func:`advance` scales its pressure to ``fz``.

    Parameters
    ----------
    fz : float
        Load on the tyre [N].

    Returns
    -------
    float
        The nearest load on the grid, at least ``LOAD_STEP`` [N].
    """
    return max(LOAD_STEP * round(fz / LOAD_STEP), LOAD_STEP)


def spin_on_grid(spin: float) -> float:
    """The spin rate on the ``SPIN_STEP`` grid nearest to ``spin``: the ring's gyroscopic terms
    change little over a step of the grid, and stepping matrices on it are reused from step to
    step.

    Parameters
    ----------
    spin : float
        Wheel spin [rad/s].

    Returns
    -------
    float
        The nearest spin rate on the grid [rad/s].
    """
    return SPIN_STEP * round(spin / SPIN_STEP)


def step_size(model: TyreModel, fz: float, spin: float,
              steps_per_pitch: int = STEPS_PER_PITCH) -> float:
    """The tyre's own step: the belt moves ``1/steps_per_pitch`` of a brush pitch at the
    rolling radius, at most ``MAX_STEP``.

    A whole number of steps per pitch makes the steady state exactly periodic in steps, so
    averages over whole pitches carry no phase error.

    Parameters
    ----------
    model : TyreModel
        The tyre (its rolling radius and number of brushes round the belt).
    fz : float
        Load [N], which sets the rolling radius.
    spin : float
        Wheel spin [rad/s]; at standstill the step is ``MAX_STEP / steps_per_pitch``.
    steps_per_pitch : int
        Steps while a brush moves one pitch [-].

    Returns
    -------
    float
        The step [s].
    """
    radius = model.rolling_radius(fz)
    rolling = abs(spin) * radius
    if rolling <= 0.0:
        return MAX_STEP / steps_per_pitch
    patch_pitch = radius * 2.0 * math.pi / model.grid.n_theta
    return min(patch_pitch / (steps_per_pitch * rolling), MAX_STEP)


def step_count(interval: float, largest: float, *, slack: float = 1e-9) -> int:
    """The fewest steps, at least one, into which ``interval`` divides with none longer than
    ``largest``.

    Parameters
    ----------
    interval : float
        The time to cover [s].
    largest : float
        The longest step allowed [s], > 0.
    slack : float
        How far ``interval / largest`` may exceed a whole number before another step is added
        [-]: an interval that is a whole number of the largest steps up to round-off then takes
        that number. Simulation mode passes 0 (its chunks, and the figures measured with them,
        take one step more in that case).

    Returns
    -------
    int
        The number of steps, >= 1.
    """
    return max(int(math.ceil(interval / largest - slack)), 1)


def start_under_load(model: TyreModel, state: TyreState, fz: float) -> None:
    """Put a tyre that has never carried load (ring height zero) at its static deflection
    under load ``fz``, at rest; a tyre already under load is left as it is.

    Parameters
    ----------
    model : TyreModel
        The tyre (its ring and plate structure at the load).
    state : TyreState
        The tyre's state; its ring and plate displacements [m, rad] are set in place.
    fz : float
        Load [N].
    """
    if state.displacement[RING_Z] != 0.0:
        return
    force = np.zeros(N_STRUCTURE)
    force[RING_Z] = fz
    state.displacement[:] = model.structure(fz, 0.0).static_deflection(force)


def edge_band(model: TyreModel, travel: float) -> float:
    """Width of the sub-stepped band inside each patch edge.

    Inside an edge the friction limit rises from zero with the pressure: at a distance ``s``
    from the edge it changes by about ``travel / s`` while the belt moves on by ``travel`` in a
    step. The band is where that exceeds ``1 / EDGE_SUBSTEPS``, ``EDGE_SUBSTEPS * travel``
    wide, and never wider than the pressure ramp, twice the tread depth over which the tread
    spreads the belt's edge load (:func:`parrt.footprint.taper`).

    Parameters
    ----------
    model : TyreModel
        The tyre (its tread depth).
    travel : float
        How far the belt moves in one step [m]; its sign does not matter.

    Returns
    -------
    float
        The band's width [m].
    """
    return min(2.0 * model.tyre.values["tread_depth"], kernels.EDGE_SUBSTEPS * abs(travel))


def trailing_band(model: TyreModel, radius: float) -> float:
    """Width of the trailing band that ``trailing_substeps`` advances together:
    ``TRAILING_BAND_PITCHES`` brush pitches in the patch.

    Parameters
    ----------
    model : TyreModel
        The tyre (its number of brushes round the belt).
    radius : float
        Rolling radius [m].

    Returns
    -------
    float
        The band's width [m].
    """
    return TRAILING_BAND_PITCHES * 2.0 * math.pi * radius / model.grid.n_theta


def to_wheel_frame(fx_plate: float | np.ndarray, fy_plate: float | np.ndarray,
                   plate_yaw: float | np.ndarray) -> tuple[float | np.ndarray,
                                                           float | np.ndarray]:
    """Rotate contact forces from the (yawed) plate's axes to the wheel's (ISO W) axes.

    Parameters
    ----------
    fx_plate, fy_plate : float or numpy.ndarray
        Longitudinal and lateral force in the plate's axes [N].
    plate_yaw : float or numpy.ndarray
        The plate's yaw relative to the hub [rad].

    Returns
    -------
    (float or numpy.ndarray, float or numpy.ndarray)
        Longitudinal and lateral force in the wheel's axes [N], scalars or arrays as given.
    """
    cos_yaw, sin_yaw = np.cos(plate_yaw), np.sin(plate_yaw)
    return (fx_plate * cos_yaw - fy_plate * sin_yaw, fx_plate * sin_yaw + fy_plate * cos_yaw)


def advance(model: TyreModel, state: TyreState, n_steps: int, dt: float, vx: float, vy: float,
            spin: float, tilt: float, fz: float, *, footprint_fz: float | None = None,
            structure_at: tuple[float, float] | None = None, rigid: bool = False,
            kernel=kernels.advance_tyre, out: tuple[np.ndarray, np.ndarray] | None = None,
            times: StepTimes | None = None, threads: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Advance the tyre ``n_steps`` steps of ``dt`` [s] on held hub inputs.

    Parameters
    ----------
    model, state
        The tyre and its state (updated in place: brushes, wear, ring and plate).
    n_steps, dt
        Steps and step [s].
    vx, vy
        Contact velocity of the hub over the road in the wheel frame [m/s].
    spin
        Wheel spin [rad/s].
    tilt
        Inclination of the ring to the road [rad]: camber plus the ring's own roll. The
        footprint follows it in steps of 1e-4 rad (0.006 deg), so that a steady run reuses it.
    fz
        Load [N], > 0; it sets the rolling radius and the pressure.
    footprint_fz
        Load the footprint is solved at [N] (:func:`footprint_load`), its pressure scaled by
        ``fz / footprint_fz``; default ``fz``.
    structure_at
        ``(load [N], spin [rad/s])`` of the ring and plate stepping matrices; default ``(fz,
        spin)``. Coupled mode puts them on the footprint and spin grids for reuse.
    rigid
        Hold the carcass rigid.
    kernel
        :func:`parrt.kernels.advance_tyre` or its numpy twin.
    out
        Arrays ``(n_steps, N_TOTALS)`` and ``(n_steps, N_STRUCTURE)`` to write into; default
        new ones.
    times
        Where to add the wall time of the footprint, the matrices and the brush kernel.
    threads
        Threads the brush layer's blocks are shared among (:func:`run_threads`): the same
        result to the bit. 1, the default, runs :func:`parrt.kernels.advance_tyre` as it
        is; more needs that kernel.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Brush totals per step (columns ``parrt.kernels.TOTAL_*``, forces in the plate's axes:
        :func:`to_wheel_frame`) and ring and plate displacements per step.

    Raises
    ------
    FloatingPointError
        On a non-finite force, power or wear total, or carcass state.
    """
    footprint_fz = fz if footprint_fz is None else footprint_fz
    structure_fz, structure_spin = (fz, spin) if structure_at is None else structure_at
    clock = _time.perf_counter()
    footprint = model.footprint(footprint_fz, round(tilt, 4))
    factor = model.factor_grid(footprint)
    between = _time.perf_counter()
    matrices = model.stepping_matrices(structure_fz, structure_spin, dt)
    if out is None:
        totals, structure = np.zeros((n_steps, N_TOTALS)), np.zeros((n_steps, N_STRUCTURE))
    else:
        totals, structure = out
    radius = model.rolling_radius(fz)
    started = _time.perf_counter()
    arguments = (
        n_steps, dt, state.rotation, state.kinematics, state.flags, state.pass_energy,
        state.wear_mass,
        *layer_arguments(model, footprint, factor, fz / footprint_fz, radius, spin * radius * dt),
        -footprint.x0, radius, vx, vy, spin,
        model.camber_yaw_rate(spin, tilt), rigid, state.displacement, state.velocity,
        state.acceleration, *matrices, totals, structure)
    if threads < 1:
        raise ValueError(f"threads must be at least 1, not {threads}")
    if threads > 1:
        if kernel is not kernels.advance_tyre:
            raise ValueError("threads > 1 runs the numba kernel only")
        run_threads(arguments, threads)
    else:
        kernel(*arguments)
    if times is not None:
        times.footprints += between - clock
        times.structure += started - between
        times.brush += _time.perf_counter() - started
    _check_finite(totals, structure, vx, vy, spin, tilt, fz)
    return totals, structure


def layer_arguments(model: TyreModel, footprint, factor: np.ndarray, pressure_scale: float,
                    radius: float, travel: float) -> tuple:
    """The brush layer's arguments of :func:`parrt.kernels.advance_tyre`, ``y_position`` to
    ``land_ratio``, for a footprint (:meth:`parrt.model.TyreModel.footprint`) and its friction
    factor grid.

    Parameters
    ----------
    model : TyreModel
        The tyre.
    footprint : parrt.footprint.Footprint
        The footprint.
    factor : numpy.ndarray
        Its friction factor grid (:meth:`parrt.model.TyreModel.factor_grid`).
    pressure_scale : float
        Multiplies its pressure (load over the footprint's load) [-].
    radius : float
        Rolling radius [m].
    travel : float
        Distance the belt moves in a step [m] (:func:`edge_band`).
    """
    grid = model.grid
    values = model.tyre.values
    return (grid.y_centres, footprint.pressure, factor, footprint.x0, footprint.dx,
            pressure_scale, footprint.lead, footprint.trail, footprint.length,
            edge_band(model, travel), int(values["trailing_substeps"]),
            trailing_band(model, radius), grid.mass, grid.stiffness, grid.damping,
            grid.area * (radius / values["unloaded_radius"]), grid.width, model.coupling,
            model.friction_code, model.friction_params, model.friction_table,
            model.wear_code, model.wear_params, model.rho, values["land_ratio"])


_EXECUTORS: dict[int, ThreadPoolExecutor] = {}


def run_threads(arguments: tuple, threads: int) -> None:
    """Run :func:`parrt.kernels.advance_tyre` on ``arguments`` with its brush layer's blocks
    shared among ``threads`` threads (:func:`parrt.kernels.advance_tyre_rank`).

    The calling thread is thread 0; the others come from a pool kept per thread count. The
    kernel holds no GIL, and its threads meet twice a step at a spinning barrier: a thread
    count above the free cores still gives the one-thread result, only slower.

    Parameters
    ----------
    arguments
        The positional arguments of :func:`parrt.kernels.advance_tyre`, all of them.
    threads
        Threads, >= 1.
    """
    if threads < 1:
        raise ValueError(f"threads must be at least 1, not {threads}")
    kinematics = arguments[3]
    window_half_length, radius = arguments[32], arguments[33]
    shared = kernels.threads_work(kinematics.shape[0], kinematics.shape[1],
                                  window_half_length, radius, threads)
    executor = _EXECUTORS.get(threads)
    if executor is None and threads > 1:
        executor = _EXECUTORS[threads] = ThreadPoolExecutor(
            max_workers=threads - 1, thread_name_prefix="parrt-brush")
    others = [executor.submit(kernels.advance_tyre_rank, rank, threads, shared, *arguments)
              for rank in range(1, threads)]
    kernels.advance_tyre_rank(0, threads, shared, *arguments)
    for other in others:
        other.result()


def _check_finite(totals: np.ndarray, structure: np.ndarray, vx: float, vy: float, spin: float,
                  tilt: float, fz: float) -> None:
    # a sum is finite only if every term is: one reduction each on the path every step takes
    if (math.isfinite(float(totals[:, :TOTAL_WEAR_MASS + 1].sum()))
            and math.isfinite(float(structure.sum()))):
        return
    bad = ~(np.isfinite(totals[:, :TOTAL_WEAR_MASS + 1]).all(axis=1)
            & np.isfinite(structure).all(axis=1))
    raise FloatingPointError(
        f"tyre model blew up at step {int(np.argmax(bad))} under vx = {vx:.3g} m/s, "
        f"vy = {vy:.3g} m/s, spin = {spin:.3g} rad/s, tilt = {tilt:.3g} rad, "
        f"Fz = {fz:.0f} N: reduce the time step or check the structural parameters")
