"""Tracks: sections (straight, curve, double lane change) to a path and speed targets."""
