"""The :class:`Track`: named sections with their transitions, path and speed target."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from toolbox.inputs import InputError
from tracks import path as _path
from tracks import speed as _speed
from tracks.sections import SECTION_KINDS, Problem, Section, section_problems
from tracks.units import format_speed

#: Default clothoid length [m]: at the ideal track's 50-130 km/h it takes 0.5-1.5 s to cover,
#: the time a driver takes to wind on steering, and every section of Table 2 can hold the
#: clothoids laid into it.
DEFAULT_TRANSITION_LENGTH = 20.0


def track_problems(sections: tuple[Section, ...],
                   transition_length: float) -> list[tuple[int | None, Problem]]:
    """What is wrong with a track: ``(section index or None for the track, problem)`` pairs."""
    found: list[tuple[int | None, Problem]] = []
    if not (math.isfinite(transition_length) and transition_length > 0.0):
        found.append((None, Problem("transition_length", f"{transition_length} m",
                                    "a finite clothoid length [m] > 0")))
    if not sections:
        return found + [(None, Problem("sections", "no sections", "a list of sections"))]
    found += [(i, p) for i, sec in enumerate(sections) for p in section_problems(sec)]
    if found:
        return found  # the checks below assume sound values
    seen: dict[str, int] = {}
    for i, sec in enumerate(sections):
        if sec.label in seen:
            found.append((i, Problem("label", f"label {sec.label!r} already used by "
                                     f"sections[{seen[sec.label]}]", "a unique label")))
        seen.setdefault(sec.label, i)
        if i and not math.isclose(sec.initial_speed, sections[i - 1].final_speed,
                                  rel_tol=1e-9, abs_tol=1e-9):
            previous = sections[i - 1]
            found.append((i, Problem(
                "initial_speed", f"initial speed {format_speed(sec.initial_speed)} differs "
                f"from the final speed of {previous.label}",
                f"the previous section's final speed, {format_speed(previous.final_speed)}")))
    # A clothoid lies in the gentler section it joins as far as there is room, the rest in the
    # other one, or straddles a reverse-curve boundary: each section must hold what it is given.
    inside = _path.transition_shares(sections, transition_length)
    short = [i for i, sec in enumerate(sections) if sec.length < inside[i] * (1.0 - 1e-12)]
    longest = _longest_transition(sections, transition_length) if short else transition_length
    for i in short:
        sec = sections[i]
        found.append((i, Problem(
            "length", f"{sec.label} ({sec.length} m) is shorter than the clothoid "
            f"transitions laid into it ({inside[i]:g} m)",
            f"length >= {inside[i]:g} m, or transition_length <= {longest:.4g} m")))
    return found


def _longest_transition(sections: tuple[Section, ...], upper: float) -> float:
    """Longest clothoid [m] (below ``upper``) every section has room for (bisection)."""
    lengths = np.array([sec.length for sec in sections])
    low, high = 0.0, upper
    for _ in range(50):
        mid = 0.5 * (low + high)
        if np.all(_path.transition_shares(sections, mid) <= lengths * (1.0 + 1e-12)):
            low = mid
        else:
            high = mid
    return low


@dataclass(frozen=True)
class Track:
    """A track: sections joined by clothoids, with a constant-acceleration speed target.

    Parameters
    ----------
    name
        Human-readable name.
    sections
        Sections in driving order (a tuple; lists are converted).
    transition_length
        Length [m] of the clothoid at each boundary where the curvature changes; it lies in
        the gentler of the two sections (see :mod:`tracks.geometry`).

    Raises
    ------
    InputError
        When a value cannot be used (the loader reports the same with file and line).
    """

    name: str
    sections: tuple[Section, ...]
    transition_length: float = DEFAULT_TRANSITION_LENGTH
    _arrays: dict[str, np.ndarray] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "sections", tuple(self.sections))
        for index, problem in track_problems(self.sections, self.transition_length):
            prefix = "" if index is None else f"sections[{index}]."
            raise InputError(problem.message, key=prefix + problem.key,
                             expected=problem.expected)
        object.__setattr__(self, "_arrays", {
            key: np.array([getattr(sec, key) for sec in self.sections], dtype=float)
            for key in ("length", "initial_speed", "final_speed")})

    @property
    def length(self) -> float:
        """Total length [m], the sum of the section lengths."""
        return float(np.sum(self._arrays["length"]))

    def section_bounds(self) -> list[tuple[str, float, float]]:
        """``(label, s_start, s_end)`` [m] of each section."""
        starts = _path.section_starts(self.sections)
        return [(sec.label, float(a), float(a + sec.length))
                for sec, a in zip(self.sections, starts, strict=True)]

    def transitions(self) -> list[tuple[float, float]]:
        """``(s_start, s_end)`` [m] of each clothoid, in track order."""
        return _path.transitions(self.sections, self.transition_length)

    def section_cores(self) -> list[tuple[str, float, float]]:
        """``(label, s_start, s_end)`` [m] of the part of each section clear of clothoids."""
        return _path.section_cores(self.sections, self.transition_length)

    def curvature_spans(self) -> list[tuple[str, float, float]]:
        """``(label, s_start, s_end)`` [m] of the path whose curvature each section sets."""
        return _path.curvature_spans(self.sections, self.transition_length)

    def path(self, ds: float = 0.5) -> _path.TrackPath:
        """The path sampled every ``ds`` [m] or less (see :class:`tracks.path.TrackPath`)."""
        return _path.build_path(self.sections, self.transition_length, ds)

    def curvature(self, s: np.ndarray | float) -> np.ndarray:
        """Exact path curvature [1/m] (+ left) at arc lengths ``s`` [m]."""
        return _path.curvature_at(s, self.sections, self.transition_length)[()]

    def heading(self, s: np.ndarray | float) -> np.ndarray:
        """Exact path heading [rad] (0 at the start, unwrapped) at arc lengths ``s`` [m]."""
        return _path.heading_at(s, self.sections, self.transition_length)[()]

    def speed_target(self, s: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
        """Target speed [m/s] and longitudinal acceleration [m/s^2] at arc lengths ``s`` [m]."""
        a = self._arrays
        v, acc = _speed.speed_target(s, a["length"], a["initial_speed"], a["final_speed"])
        return v[()], acc[()]

    def nominal_time(self, s: np.ndarray | float) -> np.ndarray:
        """Time [s] the speed target takes from the start to arc lengths ``s`` [m]."""
        a = self._arrays
        return _speed.travel_time(s, a["length"], a["initial_speed"], a["final_speed"])[()]

    def nominal_lap_time(self) -> float:
        """Time [s] to cover the whole track at the speed target."""
        a = self._arrays
        return float(np.sum(_speed.section_times(a["length"], a["initial_speed"],
                                                 a["final_speed"])))

    def lateral_acceleration(self, s: np.ndarray | float) -> np.ndarray:
        """Nominal lateral acceleration ``v**2 kappa`` [m/s^2] (+ left) along the path."""
        speed, _ = self.speed_target(s)
        return speed**2 * self.curvature(s)

    def nominal_lateral_acceleration(self) -> list[tuple[str, float, float]]:
        """``(label, min, max)`` of ``|v**2 kappa|`` [m/s^2] in each section, as in Table 2.

        Straights and curves use their nominal radius (no transitions); a lane change uses its
        own S-bend curvature.
        """
        rows = []
        for (label, start, _), sec in zip(self.section_bounds(), self.sections, strict=True):
            u = np.linspace(0.0, sec.length, 1001)
            kind = SECTION_KINDS.get(sec.kind)
            kappa = abs(sec.curvature) + np.abs(kind.added_curvature(sec, u))
            speed, _ = self.speed_target(start + u)
            ay = speed**2 * kappa
            rows.append((label, float(ay.min()), float(ay.max())))
        return rows

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form in SI (speeds in m/s): :func:`tracks.track_from_dict` reads it back."""
        rows = []
        for sec in self.sections:
            row: dict[str, Any] = {"label": sec.label, "kind": sec.kind, "length": sec.length,
                                   "initial_speed": sec.initial_speed,
                                   "final_speed": sec.final_speed}
            keys = SECTION_KINDS.get(sec.kind).keys
            if "radius" in keys:
                row["radius"] = sec.radius
            if "direction" in keys:
                row["direction"] = "left" if sec.direction > 0 else "right"
            if "lateral_shift" in keys:
                row["lateral_shift"] = sec.lateral_shift
            rows.append(row)
        return {"name": self.name, "transition_length": self.transition_length,
                "sections": rows}
