"""Coupled mode (``coupling: coupled``): the four brush tyres inside the vehicle loop.

The two-stage chain drives the car on table tyres and replays each wheel's hub history on the
brush tyre afterwards. Here the brush tyres give the car its forces: each vehicle step hands
every tyre its wheel's contact velocity in the wheel frame, spin, inclination and load
(:func:`vehicle.kernels.wheel_inputs`), the tyre is advanced over the step
(:func:`parrt.stepper.advance`, the step of the test rig and of simulation mode) and its Fx,
Fy, Mz at the end of it act on the car over the step (:func:`vehicle.simulation.run_external`).
The slip angle the tyre sees is that of the chassis motion itself, and the wheel spin balances
the drive and brake torque against the brush tyre's own Fx. ``docs/vehicle.md`` (coupled mode)
gives the reasons and the figures.

The car-loop adapter only: the numerics are in :mod:`vehicle.kernels` and :mod:`parrt.stepper`.
:func:`run_coupled` returns what the two-stage path produces (the vehicle run Dataset, one
chunk Dataset per wheel in the layout of :func:`parrt.simulate.history_dataset`, and each
tyre's final state with its wear map); :mod:`scenarios.coupling_comparison` runs the two-stage
chain on the same inputs and compares the two.
"""

from __future__ import annotations

import dataclasses
import itertools
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import xarray as xr

from parrt.kernels import (
    N_STRUCTURE,
    N_TOTALS,
    PLATE_YAW,
    RING_CAMBER,
    TOTAL_FX,
    TOTAL_FY,
    TOTAL_MZ,
    TOTAL_WEAR_MASS,
)
from parrt.model import TyreModel, TyreState
from parrt.parameters import TyreParameters
from parrt.quasi_steady_loop import HeldContact, loop_inputs
from parrt.ring import longitudinal_stiffness
from parrt.simulate import HubHistory, history_dataset, slip_stiffness_estimate
from parrt.stepper import (
    StepTimes,
    advance,
    footprint_load,
    spin_on_grid,
    start_under_load,
    step_count,
    step_size,
    to_wheel_frame,
)
from scenarios.contacts import CONTACT
from scenarios.schema import DriveScenario
from vehicle import kernels as vk
from vehicle.simulation import WHEELS, TyreBlowUpError


class WheelTyre:
    """One wheel's brush tyre: its model, its state, and what its steps reuse.

    Parameters
    ----------
    model
        The tyre (its own instance: the footprints and stepping matrices it keeps for its
        load, tilt and spin are then not evicted by another wheel's).
    contact
        ``transient`` (every step) or ``quasi_steady`` (:mod:`parrt.quasi_steady_loop`).
    steady
        The tyre's steady characteristic for the quasi-steady contact's held steps
        (:class:`parrt.quasi_steady_loop.HeldContact`); None: none.
    """

    def __init__(self, model: TyreModel, contact: str = "transient",
                 steady: Callable[[float, float, float, float],
                                  tuple[float, float, float]] | None = None) -> None:
        self.model = model
        self.state = model.new_state()
        self._slopes: dict[float, tuple[float, float, float]] = {}
        self._totals = np.zeros((0, N_TOTALS))
        self._structure = np.zeros((0, N_STRUCTURE))
        self.times = StepTimes()
        if contact not in CONTACT:
            raise ValueError(f"unknown contact {contact!r}: expected one of "
                             f"{', '.join(CONTACT.names())}")
        self.held = HeldContact(model, self.state, steady=steady) \
            if CONTACT.get(contact).held else None
        # (time, inputs, held) of the step decided by holds() and not yet taken
        self._planned: tuple[float, dict[str, float], bool] | None = None

    def holds(self, time: float, vx: float, vy: float, spin: float, camber: float, fz: float,
              dt: float) -> bool:
        """Whether the quasi-steady contact holds the step over ``[time, time + dt]`` on these
        hub inputs (:meth:`step`'s); False in the transient contact. Decided once a step: a
        hold that ends here is released (:meth:`parrt.quasi_steady_loop.HeldContact.holds`),
        and :meth:`step` at the same ``time`` takes the decision as it stands."""
        if self.held is None:
            return False
        if self._planned is None or self._planned[0] != time:
            inputs = loop_inputs(self.model, vx, vy, spin, camber, fz)
            self._planned = (time, inputs, self.held.holds(time, dt, inputs))
        return self._planned[2]

    def step(self, time: float, vx: float, vy: float, spin: float, camber: float, fz: float,
             dt: float) -> tuple[np.ndarray, float, float, float, float, float]:
        """:meth:`advance` over ``[time, time + dt]``, or with the quasi-steady contact
        (:mod:`parrt.quasi_steady_loop`) the held window's outputs where its indicators
        allow (:meth:`holds`); the same outputs."""
        held = self.held
        if held is None:
            return self.advance(vx, vy, spin, camber, fz, dt)
        holding = self.holds(time, vx, vy, spin, camber, fz, dt)
        inputs = self._planned[1]
        self._planned = None
        if holding:
            return held.hold_step(spin, dt, inputs)
        rows_before = held.row_mass()
        outputs = self.advance(vx, vy, spin, camber, fz, dt)
        held.record(time, dt, inputs, outputs[0], outputs[1:], held.row_mass() - rows_before,
                    spin)
        return outputs

    def finish(self) -> None:
        """End a hold still open (its turn and mass carried into the state)."""
        if self.held is not None:
            self.held.release()

    def advance(self, vx: float, vy: float, spin: float, camber: float, fz: float,
                dt: float) -> tuple[np.ndarray, float, float, float, float, float]:
        """Advance the tyre by ``dt`` [s] on held hub inputs (wheel-frame contact velocity
        [m/s], spin [rad/s], inclination [rad], load [N] > 0).

        :func:`parrt.stepper.advance` with the tyre's own step fitted a whole number of times
        into ``dt`` (:func:`parrt.stepper.step_count`), and the ring and plate matrices on the
        grid of loads of the footprints (:func:`parrt.stepper.footprint_load`) and of spin
        rates (:func:`parrt.stepper.spin_on_grid`), so that they are reused from step to step:
        solving them anew every vehicle step cost more than a coarse grid's brushes.

        Returns
        -------
        (numpy.ndarray, float, float, float, float, float)
            Mean brush totals over the tyre's steps (``parrt.kernels.TOTAL_*``; the wear
            column is the mass lost over ``dt`` [kg]), mean Fx and Fy in the wheel frame [N],
            and Fx, Fy [N], Mz [N m] at the end of ``dt``.

        Raises
        ------
        FloatingPointError
            On a non-finite brush total or carcass state.
        """
        model = self.model
        state = self.state
        n_steps = step_count(dt, step_size(model, fz, spin))
        start_under_load(model, state, fz)
        if self._totals.shape[0] < n_steps:
            self._totals = np.zeros((n_steps, N_TOTALS))
            self._structure = np.zeros((n_steps, N_STRUCTURE))
        load = footprint_load(fz)
        totals, structure = advance(
            model, state, n_steps, dt / n_steps, vx, vy, spin,
            camber + float(state.displacement[RING_CAMBER]), fz, footprint_fz=load,
            structure_at=(load, spin_on_grid(spin)),
            out=(self._totals[:n_steps], self._structure[:n_steps]), times=self.times)
        fx, fy = to_wheel_frame(totals[:, TOTAL_FX], totals[:, TOTAL_FY],
                                structure[:, PLATE_YAW])
        summed = totals.sum(axis=0)
        mean = summed / n_steps
        mean[TOTAL_WEAR_MASS] = summed[TOTAL_WEAR_MASS]
        # sum over n rather than mean(): the same value, and this runs four times a vehicle step
        return (mean, float(fx.sum()) / n_steps, float(fy.sum()) / n_steps, float(fx[-1]),
                float(fy[-1]), float(totals[-1, TOTAL_MZ]))

    def spin_slope(self, fz: float, vx: float, dt: float) -> float:
        """``dFx / d omega`` of the tyre over a step ``dt`` [N s/rad].

        The longitudinal force follows the spin as a first-order (stretched-string) lag,
        ``sigma/|V| dFx/dt + Fx = C_kappa kappa``, i.e. ``dFx/dt = C_kappa/sigma (omega r_e -
        V) - |V|/sigma Fx``; implicit over the step, a change of spin moves the force by
        ``C_kappa r_e dt / (sigma + |V| dt)`` per rad/s: the shear stiffness of patch and
        carcass times the belt travel at rest, the steady ``C_kappa r_e / V`` at speed, and no
        division by speed. ``C_kappa = 2 c_p a**2`` is the brush layer's, the relaxation
        length ``sigma = a + C_kappa / c_x`` that of brushes on a carcass of longitudinal
        stiffness ``c_x`` (Pacejka 2012, ch. 7); for the reference tyre it is within 15 % of
        the test rig's step response (0.24 / 0.36 / 0.46 m against 0.21 / 0.34 / 0.51 m at
        2.5 / 4.5 / 6.5 kN).
        """
        footprint_fz = footprint_load(fz)
        if footprint_fz not in self._slopes:
            model = self.model
            stiffness = slip_stiffness_estimate(model, footprint_fz)
            half_length = model.footprint(footprint_fz).half_length
            relaxation = half_length + stiffness / longitudinal_stiffness(model.tyre,
                                                                          footprint_fz)
            self._slopes[footprint_fz] = (stiffness, relaxation,
                                          model.rolling_radius(footprint_fz))
        stiffness, relaxation, radius = self._slopes[footprint_fz]
        return stiffness * radius * dt / (relaxation + abs(vx) * dt)


@dataclass
class BrushTyres:
    """The four brush tyres of a coupled run (:class:`vehicle.simulation.ExternalTyres`).

    Each step a tyre is advanced over the vehicle step on its wheel's inputs; the car gets its
    forces at the end of the step. (Their mean over the step would be centred half a step
    earlier: against the wheel spin the tyre is a spring, and that lag feeds the spin mode
    energy, ``det = 1 + (omega_n dt)**2 / 2`` per step; the end of the step is the
    symplectic order, neutral for ``omega_n dt < 2``, and the car's integration then stays
    stable on the tyre's own damping.) Outputs are chunk means over all the tyre's steps.

    Parameters
    ----------
    tyre
        Brush tyre parameters (the same tyre on the four wheels).
    chunk
        Outputs are means over chunks of this length [s], a whole number of vehicle steps.
    vehicle_step
        The vehicle's step [s].
    pitch, rows
        Brush grid override (:class:`parrt.model.TyreModel`); default the tyre's own grid.
    spin_implicit
        Hand the vehicle each tyre's ``dFx/d omega`` for a linearly implicit spin update
        (:meth:`WheelTyre.spin_slope`); ``False``: explicit.
    threads
        Threads the four tyres of a step are shared among (each thread takes the next wheel
        not yet taken): each tyre's step is its own, so the result is the one-thread result
        to the bit; the brush kernel runs without the GIL, the Python between them does not.
    contact
        ``transient`` (every step) or ``quasi_steady`` (:mod:`parrt.quasi_steady_loop`).
    steady
        The steady characteristic the held steps follow (:class:`WheelTyre`).
    """

    tyre: TyreParameters
    chunk: float
    vehicle_step: float
    pitch: float | None = None
    rows: int | None = None
    spin_implicit: bool = True
    threads: int = 1
    contact: str = "transient"
    steady: Callable[[float, float, float, float], tuple[float, float, float]] | None = None
    wheels: list[WheelTyre] = field(init=False)

    def __post_init__(self) -> None:
        self.wheels = [WheelTyre(TyreModel(self.tyre, pitch=self.pitch, rows=self.rows),
                                 self.contact, self.steady) for _ in WHEELS]
        self.steps_per_chunk = max(int(round(self.chunk / self.vehicle_step)), 1)
        self.steps = 0
        self._sum = np.zeros((4, N_TOTALS))
        self._sum_wheel = np.zeros((4, 2))
        self._in_chunk = 0
        self._chunks: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        if self.threads < 1:
            raise ValueError(f"threads must be at least 1, not {self.threads}")
        self._executor = None if self.threads == 1 else ThreadPoolExecutor(
            max_workers=self.threads - 1, thread_name_prefix="parrt-wheel")

    @property
    def times(self) -> StepTimes:
        """Wall time of the four tyres' steps, summed."""
        out = StepTimes(steps=self.steps)
        for wheel in self.wheels:
            out.brush += wheel.times.brush
            out.footprints += wheel.times.footprints
            out.structure += wheel.times.structure
        return out

    def step(self, time: float, dt: float, hub: np.ndarray, forces: np.ndarray,
             spin_slope: np.ndarray) -> None:
        """Advance the four tyres over ``[time, time + dt]`` on the wheels' inputs ``hub``.

        See :class:`vehicle.simulation.ExternalTyres`.
        """
        inputs = hub[:, [vk.H_VX, vk.H_VY, vk.H_OMEGA, vk.H_GAMMA, vk.H_FZ]].tolist()
        if self._executor is None:
            for i in range(len(inputs)):
                self._step_wheel(i, time, inputs[i], dt, forces, spin_slope)
        else:
            # held steps (and wheels off the ground) are a little Python each: they run
            # here, and the transient ones are shared among the threads when two or more
            # are left (handing one to a thread costs more than it saves)
            transient = []
            for i, (vx, vy, spin, camber, fz) in enumerate(inputs):
                if fz > 0.0 and not self.wheels[i].holds(time, vx, vy, spin, camber, fz, dt):
                    transient.append(i)
                else:
                    self._step_wheel(i, time, inputs[i], dt, forces, spin_slope)
            if len(transient) < 2:
                for i in transient:
                    self._step_wheel(i, time, inputs[i], dt, forces, spin_slope)
                transient = []
            # each thread takes the next wheel not yet taken (next() on a count is atomic
            # under the GIL): a thread whose tyres step slower, or whose core is slower,
            # takes fewer
            claims = itertools.count()

            def share() -> None:
                while (k := next(claims)) < len(transient):
                    i = transient[k]
                    self._step_wheel(i, time, inputs[i], dt, forces, spin_slope)

            others = [self._executor.submit(share) for _ in range(1, self.threads)] \
                if transient else []
            errors = []
            try:
                share()
            except TyreBlowUpError as error:
                errors.append(error)
            for other in others:
                try:
                    other.result()
                except TyreBlowUpError as error:
                    errors.append(error)
            if errors:
                # the first wheel's, whichever thread met it first
                raise min(errors, key=lambda error: error.wheel)
        self.steps += 1
        self._in_chunk += 1
        if self._in_chunk == self.steps_per_chunk:
            self._chunks.append(self._chunk(dt))
            self._sum = np.zeros((4, N_TOTALS))
            self._sum_wheel = np.zeros((4, 2))
            self._in_chunk = 0

    def _step_wheel(self, i: int, time: float, inputs: list[float], dt: float,
                    forces: np.ndarray, spin_slope: np.ndarray) -> None:
        """Advance wheel ``i`` over the step; its rows of ``forces``, ``spin_slope`` and the
        chunk sums are its own."""
        vx, vy, spin, camber, fz = inputs
        wheel = self.wheels[i]
        if not fz > 0.0:
            # off the ground: no force; the brushes keep their state, as in simulation mode
            wheel.finish()
            forces[i] = 0.0
            spin_slope[i] = 0.0
            return
        try:
            mean, fx_mean, fy_mean, fx, fy, mz = wheel.step(time, vx, vy, spin, camber, fz,
                                                            dt)
        except FloatingPointError as error:
            raise TyreBlowUpError(str(error), wheel=i) from error
        forces[i, 0] = fx
        forces[i, 1] = fy
        forces[i, 2] = mz
        spin_slope[i] = wheel.spin_slope(fz, vx, dt) if self.spin_implicit else 0.0
        self._sum[i] += mean
        self._sum_wheel[i, 0] += fx_mean
        self._sum_wheel[i, 1] += fy_mean

    def close(self) -> None:
        """End the threads (:attr:`threads` > 1) and any hold still open."""
        for wheel in self.wheels:
            wheel.finish()
        if self._executor is not None:
            self._executor.shutdown()
            self._executor = None

    def _chunk(self, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Means of the open chunk; its wear as a rate over a whole chunk, so that rate times
        chunk is the mass lost in it exactly (also for a last, partial chunk); and each
        wheel's transient steps so far (:attr:`WheelTyre.held`; all of them in the transient
        contact)."""
        means = self._sum / self._in_chunk
        means[:, TOTAL_WEAR_MASS] = self._sum[:, TOTAL_WEAR_MASS] / (self.steps_per_chunk * dt)
        transient = np.array([np.nan if w.held is None else w.held.transient_steps
                              for w in self.wheels])
        return means, self._sum_wheel / self._in_chunk, transient

    def chunk_results(self, start: float, dt: float) -> tuple[np.ndarray, np.ndarray,
                                                             np.ndarray, np.ndarray]:
        """Chunk centres [s], totals ``(4, n, N_TOTALS)``, wheel-frame Fx, Fy ``(4, n, 2)``
        and the share of each chunk's steps the transient update ran ``(4, n)`` (NaN in the
        transient contact) of the run so far."""
        chunks = [*self._chunks, self._chunk(dt)] if self._in_chunk else self._chunks
        duration = self.steps_per_chunk * dt
        centres = start + duration * (np.arange(len(chunks)) + 0.5)
        totals = np.stack([c[0] for c in chunks], axis=1)
        wheel = np.stack([c[1] for c in chunks], axis=1)
        counts = np.stack([c[2] for c in chunks], axis=1)
        steps = np.full(len(chunks), float(self.steps_per_chunk))
        if self._in_chunk:
            steps[-1] = self._in_chunk
        transient = np.diff(counts, axis=1, prepend=0.0) / steps
        return centres, totals, wheel, transient


@dataclass
class PipelineRun:
    """The vehicle and brush-tyre runs of one coupling mode.

    Attributes
    ----------
    vehicle_run : xarray.Dataset
        The car's run, in the layout of :func:`vehicle.datasets.to_dataset` (hub histories
        included; in coupled mode its Fx, Fy, Mz are the brush tyres', sampled at the end of
        each vehicle step).
    tyre_runs : list of xarray.Dataset
        One per wheel asked for, in that order: chunk means of the brush tyre in the layout of
        :func:`parrt.simulate.history_dataset` (in coupled mode without the ``*_difference``
        variables: the car drove on these forces).
    states : list of TyreState
        Final state of each of those tyres; ``wear_mass`` is its wear map [kg].
    summary : dict
        ``lap_time_s``, ``nominal_lap_time_s``, ``sections_not_drivable`` (as the two-stage
        drive's summary), ``real_time_factor`` (simulated over wall time, the four tyres
        included), ``wall_s``, ``simulated_s``; in coupled mode also ``vehicle_time_step_s``,
        ``tyre_grid`` and where the wall time of the loop went (``wall_brush_s``,
        ``wall_footprint_s``, ``wall_structure_s``, and ``overhead_share``: everything but the
        brush kernels, as a share of the loop).
    """

    vehicle_run: xr.Dataset
    tyre_runs: list[xr.Dataset]
    states: list[TyreState]
    summary: dict[str, Any]


def run_coupled(drive: DriveScenario, tyre: TyreParameters, wheels: Sequence[str],
                chunk: float, *, time_step: float | None = None, until: float | None = None,
                pitch: float | None = None, rows: int | None = None,
                spin_implicit: bool = True,
                progress: Callable[[str, int, int], None] | None = None,
                echo: Callable[[str], None] | None = None, threads: int = 1,
                contact: str = "transient") -> PipelineRun:
    """Drive the car of a drive scenario with the brush tyres in the loop.

    Parameters
    ----------
    drive
        The drive scenario, :func:`scenarios.drive_command.load_drive_scenario` (car, track,
        driver, settings, the table tyre, scenario text and hash). The table tyre gives the
        driver's handling curve, the check of the track against the car, and the relaxation
        lengths of the recorded transient slip; the forces come from the brush tyres.
    tyre
        The brush tyre, on all four wheels.
    wheels
        Wheels whose tyre runs and states are returned (all four are simulated: the car needs
        them).
    chunk
        Length of the output chunks of the tyre runs [s] (rounded to whole vehicle steps).
    time_step
        Vehicle step [s]; default the drive scenario's ``simulation.time_step``.
    until
        Stop after this much simulated time [s] (a piece of the track); default the whole
        track, the stop and the hold.
    pitch, rows
        Brush grid override; default the tyre's own.
    spin_implicit
        Linearly implicit wheel spin in the brush tyre's Fx (:meth:`WheelTyre.spin_slope`).
    progress
        ``progress(stage, done, total)`` as for :func:`scenarios.pipeline.run_scenario`:
        ``("coupled", percent of the path, 100)``.
    echo
        Where warnings go (sections the car cannot follow); default stderr.
    threads
        Threads the four tyres of a vehicle step are shared among (:class:`BrushTyres`);
        the same result to the bit.
    contact
        ``transient`` or ``quasi_steady`` (:mod:`parrt.quasi_steady_loop`, its held steps
        following the table tyre's steady characteristic; the tyre runs then carry
        ``transient_update``, the share of each chunk's steps the transient update ran, and
        the summary ``transient_share``).

    Returns
    -------
    PipelineRun

    Raises
    ------
    vehicle.simulation.RunError
        A blow-up (of the car or a tyre, naming the wheel), the driver leaving the path or not
        stopping in time, with the time and section.
    """
    from parrt import __version__
    from vehicle.datasets import to_dataset
    from vehicle.simulation import run_external

    check_wheels(wheels)
    path, findings = prepared_path(drive, echo)
    settings = drive.settings
    dt = settings["time_step"] if time_step is None else float(time_step)
    # the held steps of the quasi-steady contact follow the table's steady characteristic
    tyres = BrushTyres(tyre, chunk, dt, pitch=pitch, rows=rows, spin_implicit=spin_implicit,
                       threads=threads, contact=contact, steady=drive.table_tyre.forces)

    def report(share: float) -> None:
        if progress is not None:
            progress("coupled", int(round(100 * share)), 100)

    try:
        run = run_external(path, drive.vehicle, drive.table_tyre, drive.driver, settings,
                           tyres, time_step=dt, until=until, findings=findings,
                           progress=report)
    finally:
        tyres.close()
    grid = tyres.wheels[0].model.grid
    run.extra.update({"tyres": f"brush tyres in the loop ({tyre.name}, {grid.n_theta} x "
                               f"{grid.n_y} brushes)", "coupling": "coupled"})
    vehicle_run = to_dataset(run, scenario=drive.text, scenario_hash=drive.hash,
                             version=__version__)
    start = float(run.record[0, vk.C_T])
    centres, totals, wheel_forces, transient = tyres.chunk_results(start, dt)
    tyre_runs, states = [], []
    for wheel in wheels:
        i = WHEELS.index(wheel)
        history = dataclasses.replace(HubHistory.from_vehicle_run(vehicle_run, wheel),
                                      fx=None, fy=None)
        data = history_dataset(tyres.wheels[i].model, history, centres, totals[i],
                               wheel_forces[i])
        data.attrs.update({"coupling": "coupled", "vehicle_time_step_s": dt,
                           "chunk_s": tyres.steps_per_chunk * dt, "contact": contact})
        if tyres.wheels[i].held is not None:
            data["transient_update"] = ("time", transient[i], {
                "long_name": "share of the chunk's vehicle steps the transient brush update "
                             "ran (else the steady window was held: parrt.quasi_steady_loop)",
                "units": "1"})
            data.attrs["transient_share"] = float(np.mean(transient[i]))
        tyre_runs.append(data)
        states.append(tyres.wheels[i].state)
    times = tyres.times
    simulated = times.steps * dt
    summary = {
        "lap_time_s": round(run.lap_time, 2),
        "nominal_lap_time_s": round(path.nominal_lap_time, 2),
        "sections_not_drivable": [f.section for f in findings],
        "real_time_factor": simulated / run.wall_time,
        "wall_s": run.wall_time,
        "simulated_s": simulated,
        "vehicle_time_step_s": dt,
        "tyre_grid": f"{grid.n_theta} x {grid.n_y}",
        "wall_brush_s": times.brush,
        "wall_footprint_s": times.footprints,
        "wall_structure_s": times.structure,
        "overhead_share": 1.0 - times.brush / run.wall_time,
        "contact": contact,
    }
    if tyres.wheels[0].held is not None:
        summary["transient_share"] = float(np.mean(transient))
    return PipelineRun(vehicle_run, tyre_runs, states, summary)


def check_wheels(wheels: Sequence[str]) -> None:
    """Raise ``ValueError`` on a wheel name that is not one of ``vehicle.simulation.WHEELS``."""
    unknown = [w for w in wheels if w not in WHEELS]
    if unknown:
        raise ValueError(f"unknown wheels {unknown}: expected some of {', '.join(WHEELS)}")


def prepared_path(drive: DriveScenario, echo: Callable[[str], None] | None):
    """The sampled path with the drivable target, and the sections the car cannot follow
    (reported through ``echo``, as ``parrt drive`` does)."""
    import sys

    from vehicle.path import sample
    from vehicle.simulation import prepare

    echo = echo or (lambda text: print(text, file=sys.stderr))
    for problem in drive.table_tyre.problems():
        echo(f"warning: {problem}")
    path = sample(drive.track, 0.5)
    path, findings, _ = prepare(path, drive.vehicle, drive.table_tyre,
                                drive.driver["planning_margin"])
    for finding in findings:
        echo(f"warning: {finding.message()}")
    return path, findings
