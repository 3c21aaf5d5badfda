"""The quasi-steady contact of a tyre stepped in a loop whose next inputs are not known yet
(coupled mode, :mod:`scenarios.coupled`: the car's motion depends on the tyre's forces).

Simulation mode's quasi-steady contact (:mod:`parrt.quasi_steady`) chooses its skipped spans
from the whole hub history and interpolates across them. In the vehicle loop only the inputs
of the step at hand are known, so the choice is made step by step, causally:

* after a run of transient steps whose wheel-frame forces have settled (the last
  :data:`~parrt.quasi_steady.SETTLED_TRANSITS` patch transits of them, at least
  :data:`MIN_SETTLED_STEPS` steps, within :data:`~parrt.quasi_steady.FORCE_DRIFT` of the load
  of each other, their inputs within :data:`~parrt.quasi_steady.TOLERANCES` of the last
  step's), the last step becomes the *window* and the tyre is *held*: the structure is put at
  rest at its static deflection under the window's mean contact forces, and each following
  step hands the car the window's mean forces and adds the window's wear rate of each row,
  while the belt's rotation is counted;
* the hold ends as soon as a step's inputs leave the window's tolerances (or the wheel slows
  below :data:`~parrt.quasi_steady.MIN_SPEED`, or leaves the ground), or after the span
  :data:`~parrt.quasi_steady.DEFAULT_INTERVAL`. The belt is then turned on by the whole
  pitches it rolled, the brush states carried with it (brush ``i`` takes the state of brush
  ``i - m``, the steady field again), each row's held mass shared among the brushes that
  rolled through the patch (:func:`parrt.quasi_steady.pass_shares`), and the transient update
  runs from that field and the held structure;
* after a span ended on time, a lead-in of :data:`~parrt.quasi_steady.MIN_TRANSITS` transit
  of transient steps re-establishes the field; if the forces at its end and the window's,
  drifting on at their rate, would move by at most ``FORCE_DRIFT`` of the load over the next
  span, the tyre is held again at once (the a-posteriori indicator), else it must settle anew.

The car therefore sees the transient tyre wherever an input moves by more than the tolerances
in a step or the forces are still moving, and the steady one in between: the zero-order hold
of a window whose inputs stay within the tolerances. Its error against the transient update on
the ideal track is in ``docs/vehicle.md`` (coupled mode).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from parrt.kernels import TOTAL_MZ, TOTAL_WEAR_MASS
from parrt.model import TyreModel, TyreState
from parrt.quasi_steady import (
    DEFAULT_INTERVAL,
    FORCE_DRIFT,
    MIN_SPEED,
    MIN_TRANSITS,
    SETTLED_TRANSITS,
    TOLERANCES,
    carry_brushes,
    pass_shares,
    settle_structure,
)
from parrt.stepper import footprint_load

# before a first hold, at least this many consecutive transient steps agree (the loop's steps
# are longer than simulation mode's chunks: MIN_SETTLED_CHUNKS of 2 ms is 16 ms)
MIN_SETTLED_STEPS = 16


def loop_inputs(model: TyreModel, vx: float, vy: float, spin: float, camber: float,
                fz: float) -> dict[str, float]:
    """The inputs the indicators compare, from the loop's hub inputs.

    Parameters
    ----------
    model
        The tyre (its rolling radius at the load).
    vx, vy
        Contact velocity of the hub in the wheel frame [m/s].
    spin
        Wheel spin [rad/s].
    camber
        Inclination [rad].
    fz
        Load [N].

    Returns
    -------
    dict
        ``slip_angle`` [rad], ``slip_ratio`` [-], ``camber`` [rad], ``fz`` [N] and ``speed``
        [m/s], as :data:`parrt.quasi_steady.TOLERANCES` names them.
    """
    speed = abs(vx)
    rolling = spin * model.rolling_radius(footprint_load(fz))
    return {"slip_angle": math.atan2(vy, max(speed, 1e-9)),
            "slip_ratio": (rolling - vx) / max(speed, 1e-9), "camber": camber, "fz": fz,
            "speed": speed}


def within(inputs: dict[str, float], reference: dict[str, float]) -> bool:
    """Whether every input lies within :data:`~parrt.quasi_steady.TOLERANCES` of
    ``reference`` (load and speed relative to the reference's).

    Parameters
    ----------
    inputs, reference
        :func:`loop_inputs` of two steps.
    """
    for name, tolerance in TOLERANCES.items():
        scale = abs(reference[name]) if name in ("fz", "speed") else 1.0
        if abs(inputs[name] - reference[name]) > tolerance * scale:
            return False
    return True


@dataclass
class _Window:
    """The transient step a hold repeats: its inputs and what the car and the wear map got."""

    time: float
    inputs: dict[str, float]
    mean: np.ndarray  # mean contact totals over the step (parrt.kernels.TOTAL_*)
    forces: tuple[float, float, float]  # mean Fx, Fy (wheel frame) [N], mean Mz [N m]
    row_rate: np.ndarray  # wear rate of each row [kg/s]
    steady: tuple[float, float, float] = (0.0, 0.0, 0.0)  # the steady Fx, Fy, Mz at inputs


class HeldContact:
    """The causal quasi-steady contact of one tyre (module docstring).

    The loop asks :meth:`holds` before each step; if it answers ``True`` it takes
    :meth:`hold_step`'s outputs instead of running the transient update, else it runs the
    transient update and hands its outputs to :meth:`record`.

    Parameters
    ----------
    model
        The tyre.
    state
        Its state (turned, worn and its structure settled in place).
    interval
        The longest span held [s].
    steady
        ``steady(slip_ratio, slip_angle, fz, camber) -> (Fx, Fy, Mz)``, the tyre's steady
        characteristic (its test-rig table, :meth:`vehicle.tyre.TableTyre.forces`; wheel frame
        [N, N m]); a held step's forces are the window's plus the characteristic's change
        from the window's inputs to the step's, so that the car meets a tyre that still answers
        its slip within the tolerances (a bare hold delays that answer by up to a span, which
        feeds the car's slow modes). None: the window's forces as they are.
    """

    def __init__(self, model: TyreModel, state: TyreState,
                 interval: float = DEFAULT_INTERVAL,
                 steady: Callable[[float, float, float, float],
                                  tuple[float, float, float]] | None = None) -> None:
        if not interval > 0.0:
            raise ValueError(f"interval must be positive [s], not {interval}")
        self.model = model
        self.state = state
        self.interval = interval
        self.steady = steady
        self._recent: deque[tuple[float, float, float, dict[str, float]]] = deque()
        self._window: _Window | None = None
        self._before: _Window | None = None  # the window of the span that ended on time
        self._holding = False
        self._span_end = 0.0  # time up to which the current hold may last [s]
        self._lead_until: float | None = None  # the lead-in after a span lasts until [s]
        self._phase = 0.0  # pitches turned over the span, not yet carried out
        self._held_rows = np.zeros(state.wear_mass.shape[1])
        self.held_steps = 0
        self.transient_steps = 0
        self._lengths: dict[float, float] = {}  # longest row contact at a footprint load [m]
        self._ones = np.ones(state.wear_mass.shape[0])

    def holds(self, time: float, dt: float, inputs: dict[str, float]) -> bool:
        """Whether the step ``[time, time + dt]`` on ``inputs`` (:func:`loop_inputs`) is held;
        a hold that ends here is released first (:meth:`release`).

        Parameters
        ----------
        time
            Start of the step [s].
        dt
            The step [s].
        inputs
            :func:`loop_inputs` of the step.
        """
        if not self._holding:
            return False
        window = self._window
        if (time + dt <= self._span_end + 1e-9 * dt and inputs["fz"] > 0.0
                and inputs["speed"] >= MIN_SPEED and within(inputs, window.inputs)):
            return True
        on_time = time + dt > self._span_end + 1e-9 * dt and within(inputs, window.inputs)
        self.release()
        if on_time:
            self._before = window
            self._lead_until = time + self._transit(inputs)
        return False

    def hold_step(self, spin: float, dt: float, inputs: dict[str, float]
                  ) -> tuple[np.ndarray, float, float, float, float, float]:
        """A held step: the window's outputs (with :attr:`steady`, its forces moved on along
        the steady characteristic), as the transient step returns them (mean totals with the
        step's wear [kg], mean Fx and Fy in the wheel frame [N], and Fx, Fy [N], Mz [N m]
        for the car).

        Parameters
        ----------
        spin
            Wheel spin [rad/s].
        dt
            The step [s].
        inputs
            :func:`loop_inputs` of the step.
        """
        window = self._window
        self._phase += spin * dt * self.model.grid.n_theta / (2.0 * math.pi)
        mass = window.row_rate * dt
        self._held_rows += mass
        mean = window.mean.copy()
        mean[TOTAL_WEAR_MASS] = float(mass.sum())
        self.held_steps += 1
        fx, fy, mz = window.forces
        if self.steady is not None:
            now = self._steady(inputs)
            fx += now[0] - window.steady[0]
            fy += now[1] - window.steady[1]
            mz += now[2] - window.steady[2]
            mean[TOTAL_MZ] = mz
        return mean, fx, fy, fx, fy, mz

    def _steady(self, inputs: dict[str, float]) -> tuple[float, float, float]:
        return self.steady(inputs["slip_ratio"], inputs["slip_angle"], inputs["fz"],
                           inputs["camber"])

    def release(self) -> None:
        """End the hold: the belt turned by the whole pitches rolled with the field carried,
        the held mass shared among the brushes that rolled through the patch."""
        if not self._holding:
            return
        self._holding = False
        state = self.state
        n_theta = state.kinematics.shape[0]
        pitch_angle = 2.0 * math.pi / n_theta
        pitches = int(math.floor(self._phase + 0.5))
        self._phase -= pitches
        centre = int(math.floor(state.rotation[0] / pitch_angle + 0.5))
        carry_brushes(state, pitches)
        if pitches > 0:
            state.wear_mass += np.outer(pass_shares(centre, pitches, n_theta), self._held_rows)
        else:
            # no whole pitch rolled: the mass stays with the brush at the patch centre
            state.wear_mass[centre % n_theta] += self._held_rows
        self._held_rows[:] = 0.0
        self._recent.clear()

    def record(self, time: float, dt: float, inputs: dict[str, float], mean: np.ndarray,
               forces: tuple[float, float, float, float, float], row_mass: np.ndarray,
               spin: float) -> None:
        """Take a transient step's outputs and decide whether the next step may be held.

        Parameters
        ----------
        time
            Start of the step [s].
        dt
            The step [s].
        inputs
            :func:`loop_inputs` of the step.
        mean
            Mean contact totals over the step (``parrt.kernels.TOTAL_*``).
        forces
            Mean Fx, Fy in the wheel frame [N], and Fx, Fy [N], Mz [N m] at the step's end.
        row_mass
            Mass each row lost in the step [kg].
        spin
            Wheel spin [rad/s].
        """
        self.transient_steps += 1
        end = time + dt
        if inputs["fz"] <= 0.0 or inputs["speed"] < MIN_SPEED:
            self._recent.clear()
            self._before = self._lead_until = None
            return
        recent = self._recent
        recent.append((end, forces[0], forces[1], inputs))
        if self._lead_until is not None:
            if end < self._lead_until - 1e-9 * dt:
                return
            self._lead_until = None
            window = self._window_of(end, inputs, mean, forces, row_mass, dt)
            span = self._after_span(window)
            self._before = None
            if span > 0.0:
                self._start(window, span, spin)
            return
        transit = self._transit(inputs)
        band = max(MIN_SETTLED_STEPS, int(math.ceil(SETTLED_TRANSITS * transit / dt)))
        while len(recent) > band:
            recent.popleft()
        if len(recent) < band:
            return
        tolerance = FORCE_DRIFT * inputs["fz"]
        first = recent[0]
        # the band's first step against this one first: it rejects most unsettled bands
        if abs(forces[0] - first[1]) > tolerance or abs(forces[1] - first[2]) > tolerance:
            return
        fx = [r[1] for r in recent]
        fy = [r[2] for r in recent]
        spread = max(max(fx) - min(fx), max(fy) - min(fy))
        if spread > tolerance or not all(within(r[3], inputs) for r in recent):
            return
        elapsed = end - first[0] + dt
        span = self.interval if spread == 0.0 else min(self.interval,
                                                       tolerance * elapsed / spread)
        if span >= transit:
            self._start(self._window_of(end, inputs, mean, forces, row_mass, dt), span, spin)

    def row_mass(self) -> np.ndarray:
        """Mass each row of the tyre has lost so far [kg] (to difference over a step)."""
        return self._ones @ self.state.wear_mass

    @staticmethod
    def _window_of(end: float, inputs: dict[str, float], mean: np.ndarray,
                   forces: tuple[float, ...], row_mass: np.ndarray, dt: float) -> _Window:
        # a held step hands the car the window's means (its end-of-step forces carry the
        # pitch's ripple, which a held field does not have)
        return _Window(end, inputs, np.array(mean),
                       (forces[0], forces[1], float(mean[TOTAL_MZ])),
                       row_mass / dt)

    def _after_span(self, window: _Window) -> float:
        """How long the tyre may be held after the lead-in ending with ``window`` (0: not):
        the forces of the window before the span and this one, drifting on at their rate,
        move by at most ``FORCE_DRIFT`` of the load over it."""
        before = self._before
        if before is None or not within(window.inputs, before.inputs):
            return 0.0
        drift = max(abs(window.forces[0] - before.forces[0]),
                    abs(window.forces[1] - before.forces[1])) / (window.time - before.time)
        tolerance = FORCE_DRIFT * window.inputs["fz"]
        span = self.interval if drift == 0.0 else min(self.interval, tolerance / drift)
        return span if span >= self._transit(window.inputs) else 0.0

    def _start(self, window: _Window, span: float, spin: float) -> None:
        if self.steady is not None:
            window.steady = self._steady(window.inputs)
        self._window = window
        self._holding = True
        self._span_end = window.time + span
        settle_structure(self.model, self.state, window.mean, window.inputs["fz"], spin)

    def _transit(self, inputs: dict[str, float]) -> float:
        """Time of :data:`~parrt.quasi_steady.MIN_TRANSITS` patch transits [s]."""
        load = footprint_load(inputs["fz"])
        length = self._lengths.get(load)
        if length is None:
            length = self._lengths[load] = float(self.model.footprint(load).length.max())
        return MIN_TRANSITS * length / max(inputs["speed"], 1e-3)
