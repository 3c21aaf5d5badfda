"""Wear maps: worn profiles, depth rates, route extrapolation and sensitivity tables."""
