"""Functional core of the speed target: constant acceleration within each section, SI throughout.

Within a section of length ``L`` from ``v0`` to ``v1`` the target is
``v(s) = sqrt(v0**2 + 2 a (s - s0))`` with ``a = (v1**2 - v0**2) / (2 L)``: the longitudinal
acceleration ``dv/dt = v dv/ds = a`` is constant, as in Table 2 of Braghin et al. (2006). The time
to cover the section is ``2 L / (v0 + v1)``. Outside the track the target holds the speed at the
nearest end with zero acceleration.
"""

from __future__ import annotations

import numpy as np


def section_accelerations(lengths: np.ndarray, initial_speeds: np.ndarray,
                          final_speeds: np.ndarray) -> np.ndarray:
    """Longitudinal acceleration [m/s^2] of each section from its length [m] and speeds [m/s]."""
    lengths = np.asarray(lengths, dtype=float)
    v0 = np.asarray(initial_speeds, dtype=float)
    v1 = np.asarray(final_speeds, dtype=float)
    return (v1**2 - v0**2) / (2.0 * lengths)


def section_times(lengths: np.ndarray, initial_speeds: np.ndarray,
                  final_speeds: np.ndarray) -> np.ndarray:
    """Time [s] to cover each section at constant acceleration (speeds not both zero)."""
    lengths = np.asarray(lengths, dtype=float)
    return 2.0 * lengths / (np.asarray(initial_speeds, float) + np.asarray(final_speeds, float))


def _locate(s: np.ndarray, lengths: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Section index, distance into it [m], and whether ``s`` [m] lies on the track."""
    starts = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
    total = float(np.sum(lengths))
    on_track = (s >= 0.0) & (s <= total)
    clipped = np.clip(s, 0.0, total)
    index = np.clip(np.searchsorted(starts, clipped, side="right") - 1, 0, len(lengths) - 1)
    return index, clipped - starts[index], on_track


def speed_target(s: np.ndarray, lengths: np.ndarray, initial_speeds: np.ndarray,
                 final_speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Target speed and longitudinal acceleration at arc lengths ``s``.

    Parameters
    ----------
    s
        Arc length [m] (any shape).
    lengths
        Length of each section [m], in track order.
    initial_speeds, final_speeds
        Speed at the start and end of each section [m/s].

    Returns
    -------
    speed : numpy.ndarray
        Target speed [m/s], shaped like ``s``.
    acceleration : numpy.ndarray
        Target longitudinal acceleration [m/s^2]; a boundary point takes the section it starts.
    """
    s = np.asarray(s, dtype=float)
    v0 = np.asarray(initial_speeds, dtype=float)
    a = section_accelerations(lengths, v0, final_speeds)
    index, u, on_track = _locate(s, np.asarray(lengths, dtype=float))
    # Round-off can take v**2 slightly below zero where a section ends at rest.
    speed = np.sqrt(np.maximum(v0[index] ** 2 + 2.0 * a[index] * u, 0.0))
    return speed, np.where(on_track, a[index], 0.0)


def travel_time(s: np.ndarray, lengths: np.ndarray, initial_speeds: np.ndarray,
                final_speeds: np.ndarray) -> np.ndarray:
    """Time [s] the speed target takes from the start to arc length ``s`` [m] (clipped)."""
    s = np.asarray(s, dtype=float)
    v0 = np.asarray(initial_speeds, dtype=float)
    times = section_times(lengths, v0, final_speeds)
    before = np.concatenate([[0.0], np.cumsum(times)[:-1]])
    index, u, _ = _locate(s, np.asarray(lengths, dtype=float))
    speed, _ = speed_target(np.clip(s, 0.0, np.sum(lengths)), lengths, v0, final_speeds)
    # Mean speed over [s0, s] at constant acceleration is (v0 + v) / 2; 0/0 only at a start
    # from rest, where the time is 0.
    mean = 0.5 * (v0[index] + speed)
    inside = np.divide(u, mean, out=np.zeros_like(u), where=mean > 0.0)
    return before[index] + inside
