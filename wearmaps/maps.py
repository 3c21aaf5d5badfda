"""From per-brush lost mass to worn profiles and wear rates (seed 002, section 5)."""

from __future__ import annotations

import numpy as np


def rubber_depth(wear_mass: np.ndarray, rho: float, cell_area: np.ndarray) -> np.ndarray:
    """Worn depth of the rubber of each brush [m]: lost mass over density and rubber area.

    What a tread-depth gauge on the ribs reads: the rubber of the blocks, not the grooves, is
    what wears, so the depth is 1/land_ratio times the mean over the tread band
    (:func:`band_depth_rate`).

    Parameters
    ----------
    wear_mass
        Lost mass per brush [kg], ``(..., theta, y)``.
    rho
        Tread density [kg/m3].
    cell_area
        Rubber area of a brush in each row [m2], ``(y,)``.
    """
    return np.asarray(wear_mass) / (rho * np.asarray(cell_area))


def transverse_profile(depth: np.ndarray) -> np.ndarray:
    """Worn rubber depth across the tread, averaged around the circumference [m], ``(..., y)``.
    """
    return np.asarray(depth).mean(axis=-2)


def band_depth_rate(mass: np.ndarray, distance: float, rho: float, radius: float,
                    width: float) -> np.ndarray:
    """Mean worn depth over the tread band per distance, ``(M/L) / (rho 2 pi R d)`` (eq. 7 of
    seed 002) [mm per 1000 km].

    The worn volume spread over the whole band, grooves included: land_ratio times the depth
    of the rubber (:func:`rubber_depth_rate`), which is what a tread-depth gauge reads.

    Parameters
    ----------
    mass
        Lost mass [kg].
    distance
        Distance travelled while losing it [m].
    rho
        Tread density [kg/m3].
    radius
        Nominal tyre radius [m].
    width
        Tread width [m].
    """
    metres_per_metre = np.asarray(mass) / distance / (rho * 2.0 * np.pi * radius * width)
    return metres_per_metre * 1e3 * 1e6


def rubber_depth_rate(mass: np.ndarray, distance: float, rho: float,
                      rubber_area: float) -> np.ndarray:
    """Mean worn depth of the rubber per distance [mm per 1000 km]: the depth a tread-depth
    gauge on the ribs reads, ``(M/L) / (rho A_rubber)``.

    Parameters
    ----------
    mass
        Lost mass [kg].
    distance
        Distance travelled while losing it [m].
    rho
        Tread density [kg/m3].
    rubber_area
        Rubber area of the whole tread [m2]: the sum of the brushes' rubber areas.
    """
    return np.asarray(mass) / distance / (rho * rubber_area) * 1e3 * 1e6


def mass_by_section(wear_rate: np.ndarray, chunk: float, section_of_chunk: np.ndarray,
                    n_sections: int) -> np.ndarray:
    """Lost mass in each track section [kg]: wear rates times chunk length, summed by section.

    Parameters
    ----------
    wear_rate
        Mean mass loss rate of each chunk [kg/s].
    chunk
        Chunk length [s].
    section_of_chunk
        Section index of each chunk (0-based).
    n_sections
        Number of sections.
    """
    return np.bincount(np.asarray(section_of_chunk, dtype=int),
                       weights=np.asarray(wear_rate) * chunk, minlength=n_sections)


def left_curve_share(lateral_acceleration: np.ndarray, distance: np.ndarray) -> float:
    """Share of the lateral acceleration over distance, ``int |ay| ds``, in left-hand curves [-].

    Above one half the left-hand curves dominate and the right-hand tyres are the outer ones
    (seed 002, Fig. 4: the outer front tyre of the dominant direction wears most).

    Parameters
    ----------
    lateral_acceleration
        Lateral acceleration of the car, positive to the left (ISO 8855) [m/s2].
    distance
        Distance travelled at the same samples, increasing [m].
    """
    ay = np.asarray(lateral_acceleration, dtype=float)
    ds = np.gradient(np.asarray(distance, dtype=float))
    total = np.sum(np.abs(ay) * ds)
    if not total > 0.0:
        return 0.5
    return float(np.sum(np.where(ay > 0.0, ay, 0.0) * ds) / total)
