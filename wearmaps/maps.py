"""From per-brush lost mass to worn profiles and wear rates (seed 002, section 5)."""

from __future__ import annotations

import numpy as np


def wear_depth(wear_mass: np.ndarray, rho: float, cell_area: np.ndarray) -> np.ndarray:
    """Worn depth of each brush [m]: lost mass over density and rubber area.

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
    """Worn depth across the tread, averaged around the circumference [m], ``(..., y)``."""
    return np.asarray(depth).mean(axis=-2)


def depth_rate(mass: np.ndarray, distance: float, rho: float, radius: float,
               width: float) -> np.ndarray:
    """Total wear depth rate ``(M/L) / (rho 2 pi R d)`` (eq. 7 of seed 002) [mm per 1000 km].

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
