"""Track sections and the registry of section kinds (``straight``, ``curve``, ...).

A :class:`Section` holds SI values only. Its kind, an entry of :data:`SECTION_KINDS`, says which
extra keys a track file gives it, what nominal curvature it has (joined to its neighbours by
clothoids, :mod:`tracks.geometry`), whether a clothoid may lie inside it, and what heading it
adds on top of that (a lane change).
Value checks are :class:`Problem` lists, shared by the file loader (which adds file and line) and
by tracks built in code.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from toolbox.registry import Registry
from tracks import geometry
from tracks.units import format_speed


@dataclass(frozen=True)
class Section:
    """One section of a track, in SI units.

    Attributes
    ----------
    label : str
        Name of the section (``S1``, ...), unique in its track.
    kind : str
        Entry of :data:`SECTION_KINDS`.
    length : float
        Arc length [m].
    initial_speed, final_speed : float
        Target speed at the start and end [m/s].
    radius : float
        Curve radius [m]; ``inf`` for kinds with no nominal curvature.
    direction : int
        +1 left, -1 right (for a lane change: the side it shifts to), 0 for a straight.
    lateral_shift : float
        Lateral shift at the end [m], + left (ISO 8855); 0 except for lane changes.
    """

    label: str
    kind: str
    length: float
    initial_speed: float
    final_speed: float
    radius: float = math.inf
    direction: int = 0
    lateral_shift: float = 0.0

    @property
    def curvature(self) -> float:
        """Nominal curvature [1/m], + left, before transitions."""
        return SECTION_KINDS.get(self.kind).curvature(self)


#: Plausibility limits of a section [m] and [m/s]; each error says why.
MIN_SECTION_LENGTH = 1.0
MAX_SECTION_LENGTH = 1.0e5
MIN_CURVE_RADIUS = 5.0
MAX_CURVE_RADIUS = 1.0e5
MAX_SPEED = 120.0


class Problem(NamedTuple):
    """A value that cannot be used: ``key`` of the section (or track), message, expected."""

    key: str
    message: str
    expected: str


class KeySpec(NamedTuple):
    """An extra key of a section kind in a track file: value type and what is expected."""

    type: str  # "length", "signed_length" or "direction" (see tracks.loader)
    expected: str


class SectionKind:
    """Base of section kinds: no extra keys, no nominal curvature, no added heading."""

    keys: dict[str, KeySpec] = {}
    #: Whether a clothoid to a neighbour may lie inside the section (see tracks.geometry).
    takes_transitions: bool = True

    @classmethod
    def build(cls, values: dict[str, float]) -> dict[str, float]:
        """Section fields (radius, direction, lateral_shift) from the parsed extra keys."""
        return {}

    @classmethod
    def problems(cls, section: Section) -> list[Problem]:
        """What is wrong with the kind-specific values of ``section``."""
        return []

    @classmethod
    def curvature(cls, section: Section) -> float:
        """Nominal curvature [1/m], constant over the section."""
        return 0.0

    @classmethod
    def added_heading(cls, section: Section, u: np.ndarray) -> np.ndarray:
        """Heading [rad] added at ``u`` [m] from the section start (0 outside the section)."""
        return np.zeros_like(np.asarray(u, dtype=float))

    @classmethod
    def added_curvature(cls, section: Section, u: np.ndarray) -> np.ndarray:
        """Curvature [1/m] added at ``u`` [m] from the section start (0 outside the section)."""
        return np.zeros_like(np.asarray(u, dtype=float))


SECTION_KINDS: Registry[type[SectionKind]] = Registry("section kind")


@SECTION_KINDS.register("straight")
class Straight(SectionKind):
    """A straight line: zero curvature over the section's length."""


@SECTION_KINDS.register("curve")
class Curve(SectionKind):
    """A circular arc of constant radius turning left or right, entered and left by clothoids."""

    keys = {
        "radius": KeySpec("length", "the curve radius [m], a number > 0"),
        "direction": KeySpec("direction", "'left' or 'right'"),
    }

    @classmethod
    def build(cls, values: dict[str, float]) -> dict[str, float]:
        return {"radius": values["radius"], "direction": int(values["direction"])}

    @classmethod
    def problems(cls, section: Section) -> list[Problem]:
        found = []
        if not (math.isfinite(section.radius)
                and MIN_CURVE_RADIUS <= section.radius <= MAX_CURVE_RADIUS):
            found.append(Problem("radius", f"radius {section.radius:g} m",
                                 f"{MIN_CURVE_RADIUS:g} m <= radius <= {MAX_CURVE_RADIUS:g} m: "
                                 "a car turns no tighter than about 5 m, and a larger radius "
                                 "is a straight"))
        if section.direction not in (-1, 1):
            found.append(Problem("direction", f"direction {section.direction}",
                                 "'left' (+1) or 'right' (-1)"))
        return found

    @classmethod
    def curvature(cls, section: Section) -> float:
        return section.direction / section.radius


@SECTION_KINDS.register("double_lane_change")
class DoubleLaneChange(SectionKind):
    """A lateral shift with no net heading change: an S-bend whose curvature is a sine period."""

    # Its S-bend runs from end to end: a clothoid inside would change the shift it is given.
    takes_transitions = False
    keys = {
        "lateral_shift": KeySpec("signed_length",
                                 "the lateral shift [m] at the section end, + left, - right, "
                                 "not 0"),
    }

    @classmethod
    def build(cls, values: dict[str, float]) -> dict[str, float]:
        shift = values["lateral_shift"]
        return {"lateral_shift": shift, "direction": int(np.sign(shift))}

    @classmethod
    def problems(cls, section: Section) -> list[Problem]:
        shift = section.lateral_shift
        if not math.isfinite(shift) or shift == 0.0:
            return [Problem("lateral_shift", f"lateral shift {shift} m",
                            "a finite lateral shift [m], + left, - right, not 0")]
        if not (math.isfinite(section.length) and section.length > 0.0):
            return []  # the length itself is reported
        limit = geometry.max_lane_change_shift(section.length)
        if abs(shift) > limit:
            return [Problem("lateral_shift",
                            f"lateral shift {shift} m too large for a {section.length} m section "
                            "(the peak heading would pass 45 deg)",
                            f"|lateral_shift| <= {limit:.4g} m, or a longer section")]
        if section.direction != int(np.sign(shift)):
            return [Problem("direction", f"direction {section.direction}",
                            "the sign of lateral_shift")]
        return []

    @classmethod
    def peak_heading(cls, section: Section) -> float:
        """Largest heading [rad] reached, signed like the shift."""
        return geometry.lane_change_peak_heading(section.lateral_shift, section.length)

    @classmethod
    def added_heading(cls, section: Section, u: np.ndarray) -> np.ndarray:
        return geometry.lane_change_heading(u, section.length, cls.peak_heading(section))

    @classmethod
    def added_curvature(cls, section: Section, u: np.ndarray) -> np.ndarray:
        return geometry.lane_change_curvature(u, section.length, cls.peak_heading(section))


def section_problems(section: Section) -> list[Problem]:
    """What is wrong with ``section``: common values first, then its kind's."""
    found = []
    if section.kind not in SECTION_KINDS:
        return [Problem("kind", f"unknown section kind {section.kind!r}",
                        "one of " + ", ".join(SECTION_KINDS.names()))]
    if not (math.isfinite(section.length)
            and MIN_SECTION_LENGTH <= section.length <= MAX_SECTION_LENGTH):
        found.append(Problem("length", f"length {section.length:g} m",
                             f"{MIN_SECTION_LENGTH:g} m <= length <= {MAX_SECTION_LENGTH:g} m: "
                             "a section shorter than a car covers no manoeuvre, and a route "
                             "longer than 100 km is a list of sections or `parrt route`"))
    for key in ("initial_speed", "final_speed"):
        value = getattr(section, key)
        if not (math.isfinite(value) and 0.0 <= value <= MAX_SPEED):
            found.append(Problem(key, f"{key.replace('_', ' ')} {format_speed(value)}",
                                 f"a speed from 0 to {format_speed(MAX_SPEED)}, the top speed "
                                 "of the fastest road and race cars"))
    if not found and section.initial_speed == 0.0 and section.final_speed == 0.0:
        found.append(Problem("final_speed", "the section starts and ends at rest, so it is "
                             "never covered", "initial_speed or final_speed > 0"))
    return found + SECTION_KINDS.get(section.kind).problems(section)
