"""Wear maps: worn profiles, depth rates, per-section wear and the wear report."""
