"""Long mileage: a lap's wear scaled up to update intervals, with the worn profile fed back.

Thousands of laps cannot be simulated one by one. As with the extrapolation factor of seed 003
(section 2.3: ``A`` cycles represented by one simulated cycle), the wear of one simulated lap is
multiplied by the number of laps in an update interval and added to the tyre; the
``profile_feedback`` entry decides what the worn tyre changes before the next interval's lap is
simulated. Seed 002 (section 5) keeps the new tyre throughout and notes that its prediction
drifts with mileage; seed 003 shows the contact evolving as the surface wears.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from toolbox.inputs import InputError
from toolbox.registry import Registry
from wearmaps import maps

if TYPE_CHECKING:  # imported where used: `parrt check` reads this module without xarray
    import xarray as xr


class _Entry:
    """A profile feedback: whether the worn tyre is simulated anew each interval."""

    def __init__(self, updates_tyre: bool, source: str, doc: str) -> None:
        self.updates_tyre = updates_tyre
        self.source = source
        self.__doc__ = doc


PROFILE_FEEDBACK: Registry[_Entry] = Registry("profile feedback")
PROFILE_FEEDBACK.register("none")(_Entry(
    False, "seed 002, section 5",
    "No feedback: every interval wears as the new tyre does (the paper's assumption)."))
PROFILE_FEEDBACK.register("footprint")(_Entry(
    True, "seed 002, section 5 (drift with mileage); seed 003, section 3 (contact evolves)",
    "The worn profile shortens the tread blocks (stiffer in shear, lighter) and moves the "
    "footprint pressure off the worn rows before the next lap."))


@dataclass(frozen=True)
class MileagePlan:
    """Distance to cover, in update intervals, by repeating a lap.

    Attributes
    ----------
    lap_length : float
        Distance of one simulated lap [m].
    distance : float
        Distance to cover [m].
    interval : float
        Distance between updates of the tyre [m]; the last interval may be shorter.
    """

    lap_length: float
    distance: float
    interval: float

    def __post_init__(self) -> None:
        for name in ("lap_length", "distance", "interval"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise InputError(f"{name} = {value!r}", key=f"mileage.{name}",
                                 expected="a positive distance [m]")
        if self.interval < self.lap_length:
            raise InputError(f"interval {self.interval:g} m is shorter than a lap",
                             key="mileage.interval",
                             expected=f"at least one lap, {self.lap_length:g} m")

    def spans(self) -> list[float]:
        """Length of each interval [m]; they add up to ``distance``."""
        n_full = int(self.distance // self.interval)
        spans = [self.interval] * n_full
        rest = self.distance - n_full * self.interval
        if rest > 1e-9 * self.distance:
            spans.append(rest)
        return spans


LapWear = Callable[[Mapping[str, np.ndarray] | None], Mapping[str, np.ndarray]]
"""Simulate one lap: worn depth per row for each wheel (None: new tyres) → lost mass per brush
of each wheel over the lap [kg], ``(theta, y)``."""


def long_mileage(simulate_lap: LapWear, plan: MileagePlan, feedback: str, rho: float,
                 cell_area: np.ndarray, *, progress: Callable[[int, int], None] | None = None
                 ) -> xr.Dataset:
    """Wear over a long distance, updating the tyres every interval.

    Parameters
    ----------
    simulate_lap
        One lap's wear per wheel for given worn profiles (:data:`LapWear`).
    plan
        Lap length, distance and update interval.
    feedback
        Entry of :data:`PROFILE_FEEDBACK`.
    rho
        Tread density [kg/m3].
    cell_area
        Rubber area of a brush in each row [m2], ``(y,)``.
    progress
        Called with (intervals done, intervals total).

    Returns
    -------
    xarray.Dataset
        ``wear_mass`` (wheel, theta, y) after the whole distance [kg]; ``rubber_depth_profile``
        (distance, wheel, y) [m] and ``mass`` (distance, wheel) [kg] after each interval;
        ``extrapolation_factor`` (distance) [-], the laps each simulated lap stood for.
    """
    import xarray as xr

    entry = PROFILE_FEEDBACK.get(feedback, key="mileage.feedback")
    spans = plan.spans()
    lap = {wheel: np.asarray(mass, dtype=float) for wheel, mass in simulate_lap(None).items()}
    wheels = list(lap)
    accumulated = {wheel: np.zeros_like(lap[wheel]) for wheel in wheels}
    profiles, masses, ends, factors = [], [], [], []
    travelled = 0.0
    for k, span in enumerate(spans):
        if entry.updates_tyre and k > 0:
            worn = {wheel: maps.transverse_profile(maps.rubber_depth(accumulated[wheel], rho,
                                                                   cell_area))
                    for wheel in wheels}
            lap = {wheel: np.asarray(mass, dtype=float)
                   for wheel, mass in simulate_lap(worn).items()}
        factor = span / plan.lap_length
        for wheel in wheels:
            accumulated[wheel] = accumulated[wheel] + factor * lap[wheel]
        travelled += span
        ends.append(travelled)
        factors.append(factor)
        profiles.append([maps.transverse_profile(maps.rubber_depth(accumulated[w], rho, cell_area))
                         for w in wheels])
        masses.append([accumulated[w].sum() for w in wheels])
        if progress is not None:
            progress(k + 1, len(spans))
    n_theta, n_y = lap[wheels[0]].shape
    return xr.Dataset(
        {
            "wear_mass": (("wheel", "theta_index", "y_index"),
                          np.stack([accumulated[w] for w in wheels]),
                          {"units": "kg", "long_name": "lost tread mass per brush"}),
            "rubber_depth_profile": (("distance", "wheel", "y_index"), np.array(profiles),
                                     {"units": "m",
                                      "long_name": "worn depth of the rubber across the tread"}),
            "mass": (("distance", "wheel"), np.array(masses),
                     {"units": "kg", "long_name": "lost tread mass"}),
            "extrapolation_factor": ("distance", np.array(factors),
                                     {"units": "1",
                                      "long_name": "laps represented by each simulated lap"}),
        },
        coords={"wheel": wheels,
                "distance": ("distance", np.array(ends),
                             {"units": "m", "long_name": "distance at the end of the interval"}),
                "theta_index": np.arange(n_theta), "y_index": np.arange(n_y)},
        attrs={"profile_feedback": feedback, "lap_length_m": plan.lap_length,
               "update_interval_m": plan.interval},
    )
