"""Quasi-steady contact for simulation mode: fewer brush updates where the hub inputs change
slowly against the contact's own time scales.

Where a wheel's inputs (slip angle, slip ratio, camber, load, speed) hold nearly still, the
brush field in the patch is the steady one for them: every brush entering the patch goes
through the same history as its predecessor one pitch earlier. The transient update
(:func:`parrt.simulate.advance_chunk`) is then run for one chunk (the *window*) and the next
chunks are *skipped*: the belt is turned on by the whole pitches it rolls over them and the
brush states are carried with it (brush ``i`` takes the state of brush ``i - m`` after ``m``
pitches, which is the steady field again), the ring and plate are held, and the skipped chunks'
forces, powers and wear rates are interpolated linearly between the window before and the one
after (the trapezoidal rule for the lost mass). Each row's skipped mass is shared among the
brushes of the row that rolled through the patch meanwhile, one share per pass.

A span of chunks is skipped only if

* the inputs over the span, the window after it included, stay within :data:`TOLERANCES` of
  the window before (the a-priori indicator: the inputs change slowly over the span, at least
  :data:`MIN_TRANSITS` patch transits long);
* the wheel-frame forces of the last two transient chunks (consecutive, or the windows
  before and after a skipped span), drifting on at their rate over the span, would move by at
  most :data:`FORCE_DRIFT` of the load (the a-posteriori one: the carcass and the brushes
  have settled after the last fast change, which the held structure would not follow, and
  the force tracking is not catching up);
* the wheel rolls at :data:`MIN_SPEED` or more, on the ground.

Anywhere else the chunk is the transient update, which starts from the carried (steady) field
and the held structure. The force tracking of simulation mode updates at the transient chunks,
by the error times the time since its last update (at most :data:`MAX_TRACKING_GAIN` of the
way).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import xarray as xr

from parrt.kernels import N_TOTALS, TOTAL_WEAR_MASS
from parrt.model import TyreModel, TyreState
from parrt.stepper import footprint_load, spin_on_grid

# a span is skipped only if every input stays this close to the window before it
TOLERANCES = {
    "slip_angle": math.radians(0.05),  # rad
    "slip_ratio": 5e-4,  # -
    "camber": math.radians(0.1),  # rad
    "fz": 0.02,  # relative to the window's load
    "speed": 0.02,  # relative to the window's speed
}
# the wheel-frame Fx, Fy of the last two transient chunks, drifting at their rate over the
# span to be skipped, would move by at most this x Fz
FORCE_DRIFT = 0.01
# before a first skip, this many transits of transient chunks (and at least
# MIN_SETTLED_CHUNKS of them) lie within FORCE_DRIFT x Fz of each other
SETTLED_TRANSITS = 2
MIN_SETTLED_CHUNKS = 8
MIN_SPEED = 2.0  # m/s: below it, every chunk is transient
MIN_TRANSITS = 1.0  # a skipped span (window after it included) lasts at least this many transits
MAX_TRACKING_GAIN = 0.5  # the force tracking closes at most this share of its error per update
DEFAULT_INTERVAL = 0.032  # s: the longest span of chunks skipped between two transient runs


def longest_skip(inputs: dict[str, np.ndarray], window: int, n_chunks: int,
                 max_skip: int, lead: int) -> int:
    """How many chunks after ``window`` may be skipped (0: none): at most ``max_skip``, at
    least ``lead`` or none, with every input up to the end of the ``lead`` chunks after them
    (the transient lead-in that sets up the next steady field) within :data:`TOLERANCES` of
    the window's, on the ground and rolling at :data:`MIN_SPEED` or more (the a-priori
    indicator).

    Parameters
    ----------
    inputs
        :func:`parrt.simulate.chunk_inputs` of the lap.
    window
        Index of the transient chunk before the span.
    n_chunks
        Chunks of the history.
    max_skip
        The longest span [chunks].
    lead
        Chunks of the lead-in after the span, >= 1.
    """
    speed, fz = inputs["speed"][window], inputs["fz"][window]
    stop = min(window + max_skip + lead + 1, n_chunks)
    if speed < MIN_SPEED or fz <= 0.0 or stop - window - 1 < 2 * lead:
        return 0
    span = slice(window + 1, stop)
    within = inputs["fz"][span] > 0.0
    for name, tolerance in TOLERANCES.items():
        scale = abs(inputs[name][window]) if name in ("fz", "speed") else 1.0
        within &= np.abs(inputs[name][span] - inputs[name][window]) <= tolerance * scale
    # chunks window+1 ... window+j all within: j - lead chunks skipped, then the lead-in
    good = int(np.argmin(within)) if not within.all() else within.size
    skip = min(good - lead, max_skip)
    return skip if skip >= lead else 0


def settled_skip(extra: np.ndarray, last: int, run_start: int | None, before: int | None,
                 band: int, tolerance: float) -> int:
    """The most chunks after ``last`` over which the wheel-frame forces ``extra`` [N], drifting
    on at their rate, move by at most ``tolerance`` [N] (the a-posteriori indicator).

    After a skipped span (``before``, the window before it) the rate is the windows'; after
    transient chunks from ``run_start`` on, the last ``band`` of them must lie within
    ``tolerance`` of each other, and the rate is their spread over their time (the carcass
    rings: a trend between two of them would be its phase). -1: not settled.

    Parameters
    ----------
    extra
        ``(n_chunks, 2)`` wheel-frame forces Fx, Fy of each chunk [N].
    last
        The last transient chunk run.
    run_start
        First chunk of the transient run ending at ``last`` (None: none).
    before
        The window before the span just skipped (None: none was skipped).
    band
        Transient chunks that must agree after a run [chunks].
    tolerance
        Largest drift of the forces over the span [N].
    """
    if before is not None:
        first = before
    else:
        if run_start is None or last - run_start + 1 < band:
            return -1
        first = last - band + 1
        spread = float(np.max(np.ptp(extra[first:last + 1], axis=0)))
        if spread > tolerance:
            return -1
        drift = spread / (last - first)
        return 1 << 30 if drift == 0.0 else int(tolerance / drift) - 1
    drift = float(np.max(np.abs(extra[last] - extra[first]))) / (last - first)
    return 1 << 30 if drift == 0.0 else int(tolerance / drift) - 1


def carry_brushes(state: TyreState, pitches: int) -> None:
    """Turn the belt on by ``pitches`` whole brush pitches with the steady field carried along:
    brush ``i`` takes the contact state of brush ``i - pitches`` (its wear stays its own).

    Parameters
    ----------
    state
        The tyre state, changed in place.
    pitches
        Whole brush pitches turned [-].
    """
    if pitches == 0:
        return
    n_theta = state.kinematics.shape[0]
    state.rotation[0] += pitches * 2.0 * math.pi / n_theta
    for name in ("kinematics", "flags", "pass_energy"):
        array = getattr(state, name)
        array[...] = np.roll(array, pitches, axis=0)


def settle_structure(model: TyreModel, state: TyreState, totals: np.ndarray, fz: float,
                     spin: float) -> None:
    """Put the ring and plate at rest at their static deflection under the contact forces
    ``totals`` (a window's mean, ``parrt.kernels.TOTAL_*``): the structure a steady state
    holds (:func:`parrt.rig.steady_state`).

    Parameters
    ----------
    model
        The tyre model.
    state
        The tyre state, its structure set in place.
    totals
        Contact totals (``parrt.kernels.TOTAL_*`` layout) the structure carries.
    fz
        Wheel load [N].
    spin
        Wheel spin [rad/s].
    """
    from parrt.rig import _structure_force

    structure = model.structure(footprint_load(fz), spin_on_grid(spin))
    state.displacement[:] = structure.static_deflection(_structure_force(totals))
    state.velocity[:] = 0.0
    state.acceleration[:] = 0.0


def pass_shares(centre: int, pitches: int, n_theta: int) -> np.ndarray:
    """Each brush's share of a row's passes while the belt turns ``pitches`` pitches on from
    the brush ``centre`` at the patch centre [-]: the brushes ``centre + 1 ...`` that roll
    through it, one share each, as many times as they pass; the shares add up to 1.

    Parameters
    ----------
    centre
        Index of the brush at the patch centre before the turn.
    pitches
        Whole pitches turned [-].
    n_theta
        Brushes around the circumference.
    """
    if pitches <= 0:
        return np.zeros(n_theta)
    passing = (centre + 1 + np.arange(pitches)) % n_theta
    return np.bincount(passing, minlength=n_theta) / pitches


def simulate_history_quasi_steady(model: TyreModel, history, *, chunk: float = 2e-3,
                                  track_fx: bool = True, track_fy: bool = True,
                                  state: TyreState | None = None,
                                  progress: Callable[[float], None] | None = None,
                                  threads: int = 1, interval: float = DEFAULT_INTERVAL,
                                  ) -> tuple[xr.Dataset, TyreState]:
    """:func:`parrt.simulate.simulate_history` with the quasi-steady contact (module
    docstring).

    Parameters
    ----------
    model
        The tyre model.
    history
        The wheel's hub history (as :func:`parrt.simulate.simulate_history` takes).
    chunk
        Chunk length [s].
    track_fx, track_fy
        Correct the slip ratio and the slip angle so that the brush tyre's Fx and Fy follow
        the history's (where it has them).
    state
        Starting tyre state (None: a new tyre at rest).
    progress
        ``progress(share)`` as chunks are done.
    threads
        Threads of the brush layer.
    interval
        The longest span of chunks skipped between two transient runs [s].

    Returns
    -------
    (xarray.Dataset, TyreState)
        As :func:`parrt.simulate.simulate_history`, with ``transient_update`` over ``time``
        (1 where the transient update ran) and the attributes ``contact`` and
        ``transient_share``, the share of the chunks it ran on [-].
    """
    from parrt.simulate import (
        ANGLE_CORRECTION_LIMIT,
        TRACKING_TIME,
        advance_chunk,
        chunk_at,
        chunk_inputs,
        history_dataset,
        slip_stiffness_estimate,
    )

    state = model.new_state() if state is None else state
    start, end = float(history.time[0]), float(history.time[-1])
    n_chunks = max(int(math.ceil((end - start) / chunk)), 1)
    edges = np.linspace(start, end, n_chunks + 1)
    centres = 0.5 * (edges[1:] + edges[:-1])
    inputs_all = chunk_inputs(history, centres)
    means = np.zeros((n_chunks, N_TOTALS))
    extra = np.zeros((n_chunks, 2))
    row_rates = np.zeros((n_chunks, state.wear_mass.shape[1]))
    ran = np.zeros(n_chunks, dtype=np.int8)  # 1 where the transient update ran
    correction = angle_correction = 0.0
    stiffness = slip_stiffness_estimate(model, float(np.max(history.fz)))
    max_skip = max(int(round(interval / chunk)) - 1, 0)
    n_theta = model.grid.n_theta
    pitch_angle = 2.0 * math.pi / n_theta
    transit_length = model.footprint(float(max(np.max(history.fz), 1.0))).length.max()
    last: int | None = None  # the last transient chunk run
    run_start: int | None = None  # first chunk of the transient run that ends at last
    before: int | None = None  # the window before the skipped span whose lead-in just ended
    # the skipped span (first, stop), its pass shares and the window before it, waiting for
    # its lead-in to end
    pending: tuple[int, int, np.ndarray, int] | None = None
    lead = 1
    phase = 0.0  # pitches of rotation not yet carried out
    tracked_since = start
    k = 0
    while k < n_chunks:
        if last is not None and last == k - 1 and pending is None:
            # the lead-in after a span covers MIN_TRANSITS patch transits
            lead = max(int(math.ceil(MIN_TRANSITS * transit_length
                                     / max(inputs_all["speed"][last], 1e-3) / chunk)), 1)
            band = max(SETTLED_TRANSITS * lead, MIN_SETTLED_CHUNKS)
            allowed = settled_skip(extra, last, run_start, before, band,
                                   FORCE_DRIFT * inputs_all["fz"][last])
            skip = longest_skip(inputs_all, last, n_chunks, min(allowed, max_skip), lead) \
                if allowed >= lead else 0
            if skip > 0:
                radius = model.rolling_radius(inputs_all["fz"][last])
                spin = inputs_all["speed"][k:k + skip] \
                    * (1.0 + inputs_all["slip_ratio"][k:k + skip] + correction) / radius
                phase += float(np.sum(spin) * chunk) / pitch_angle
                pitches = int(math.floor(phase + 0.5))
                phase -= pitches
                centre = int(math.floor(state.rotation[0] / pitch_angle + 0.5))
                carry_brushes(state, pitches)
                # the structure at rest under the contact forces expected at the lead-in's
                # end: the window's, drifting on at the rate since the window before the
                # last span (after a transient run, whose trend would be the carcass
                # relaxing, not the inputs, the window's own)
                expected = means[last]
                if before is not None:
                    ahead = (centres[min(k + skip + lead - 1, n_chunks - 1)] - centres[last]) \
                        / (centres[last] - centres[before])
                    expected = means[last] + ahead * (means[last] - means[before])
                settle_structure(model, state, expected, inputs_all["fz"][last],
                                 float(spin[-1]))
                pending = (k, k + skip, pass_shares(centre, pitches, n_theta), last)
                k += skip
                continue
        t0, t1 = edges[k], edges[k + 1]
        inputs = chunk_at(inputs_all, k)
        if inputs["fz"] <= 0.0:
            if pending is not None:
                _fill_span(pending, last, centres, edges, means, extra, row_rates, state)
                pending = None
            last = before = run_start = None
            k += 1
            continue
        rows_before = state.wear_mass.sum(axis=0)
        means[k], extra[k] = advance_chunk(model, state, history.label, t0, t1, inputs,
                                           correction, angle_correction, threads)
        row_rates[k] = (state.wear_mass.sum(axis=0) - rows_before) / (t1 - t0)
        ran[k] = 1
        if pending is not None:
            if k - pending[1] + 1 >= lead:  # the lead-in has ended
                _fill_span(pending, k, centres, edges, means, extra, row_rates, state)
                before, run_start, pending = pending[3], pending[1], None
        elif last is not None and last == k - 1:
            before = None
        else:
            before, run_start = None, k
        gain = min((t1 - tracked_since) / TRACKING_TIME, MAX_TRACKING_GAIN)
        tracked_since = t1
        if track_fx and history.fx is not None and inputs["speed"] > 0.5:
            correction += (inputs["fx"] - extra[k, 0]) / stiffness * gain
        if track_fy and history.fy is not None and inputs["speed"] > 0.5:
            angle_correction -= (inputs["fy"] - extra[k, 1]) / stiffness * gain
            angle_correction = min(max(angle_correction, -ANGLE_CORRECTION_LIMIT),
                                   ANGLE_CORRECTION_LIMIT)
        last = k
        if progress is not None:
            progress((k + 1) / n_chunks)
        k += 1
    if pending is not None:
        _fill_span(pending, last, centres, edges, means, extra, row_rates, state)
    data = history_dataset(model, history, centres, means, extra)
    data["transient_update"] = ("time", ran, {
        "long_name": "whether the transient brush update ran in the chunk (else the steady "
                     "field was carried: parrt.quasi_steady)"})
    data.attrs["contact"] = "quasi_steady"
    data.attrs["transient_share"] = float(ran.mean())
    return data, state


def _fill_span(pending: tuple[int, int, np.ndarray, int], after: int | None,
               centres: np.ndarray, edges: np.ndarray, means: np.ndarray, extra: np.ndarray,
               row_rates: np.ndarray, state: TyreState) -> None:
    """The skipped chunks of ``pending`` (its span, pass shares and window before) up to the
    transient chunk ``after`` (the end of its lead-in; None or the window itself: none ran):
    their means interpolated linearly, their mass added to the brushes that passed."""
    first, stop, shares, before = pending
    after = before if after is None else after
    if after == before:
        weight = np.zeros((stop - first, 1))
    else:
        weight = ((centres[first:stop] - centres[before])
                  / (centres[after] - centres[before]))[:, None]
    means[first:stop] = (1.0 - weight) * means[before] + weight * means[after]
    extra[first:stop] = (1.0 - weight) * extra[before] + weight * extra[after]
    rates = (1.0 - weight) * row_rates[before] + weight * row_rates[after]
    row_mass = (rates * np.diff(edges[first:stop + 1])[:, None]).sum(axis=0)
    state.wear_mass += np.outer(shares, row_mass)
    # the totals' wear rate is the rows' sum, so the dataset integrates to the brushes' mass
    means[first:stop, TOTAL_WEAR_MASS] = rates.sum(axis=1)
