"""Tracks: sections (straight, curve, double lane change) to a path and speed targets.

``load_track(path)`` reads a track file (see ``docs/tracks.md``) into a :class:`Track`, whose
``path(ds)`` is a :class:`TrackPath` (x, y, heading, curvature over arc length, clothoid
transitions) and whose ``speed_target(s)`` follows constant acceleration within each section.
All values are SI; units in files are parsed at the edge (:mod:`tracks.units`).
"""

from tracks.loader import load_track, track_from_dict
from tracks.path import PathPoint, TrackPath
from tracks.sections import SECTION_KINDS, Section
from tracks.track import DEFAULT_TRANSITION_LENGTH, Track
from tracks.units import parse_speed

__all__ = [
    "DEFAULT_TRANSITION_LENGTH",
    "SECTION_KINDS",
    "PathPoint",
    "Section",
    "Track",
    "TrackPath",
    "load_track",
    "parse_speed",
    "track_from_dict",
]
