"""The brush grid on the rolling surface and each brush's mass, stiffness and damping.

Brushes are Lagrangian: brush ``(i, j)`` belongs to angle ``i * 2 pi / n_theta`` around the
tyre and to row ``j`` across it; it carries its own deflection and wear. The pitch is uniform
around the circumference and, across, the rows may crowd at the shoulders (cosine spacing),
where pressure and wear change fastest (section 2.2 of seed 002).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from parrt.parameters import TyreParameters


@dataclass(frozen=True)
class BrushGrid:
    """Geometry and per-row properties of the brush grid.

    Attributes
    ----------
    n_theta : int
        Brushes around the circumference.
    y_edges, y_centres, y_widths : numpy.ndarray
        Row boundaries, centres and nominal widths across the tread [m].
    pitch : float
        Nominal circumferential pitch [m].
    area, width : numpy.ndarray
        Rubber area [m2] and rubber width [m] of one brush in each row (land ratio applied).
    mass, stiffness, damping : numpy.ndarray
        Per-row brush mass [kg], shear stiffness [N/m] and damping [N s/m].
    """

    n_theta: int
    y_edges: np.ndarray
    y_centres: np.ndarray
    y_widths: np.ndarray
    pitch: float
    area: np.ndarray
    width: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray

    @property
    def n_y(self) -> int:
        """Rows across the tread."""
        return int(self.y_centres.size)

    @property
    def theta(self) -> np.ndarray:
        """Angle of each circumferential brush index [rad]."""
        return np.arange(self.n_theta) * 2.0 * np.pi / self.n_theta


def row_edges(tread_width: float, rows: int, shoulder_refinement: float) -> np.ndarray:
    """Row boundaries across the tread [m], symmetric about the centre line.

    ``shoulder_refinement`` blends uniform spacing (0) with cosine spacing (1), which puts
    narrower rows at the shoulders.

    Parameters
    ----------
    tread_width
        Width of the tread [m].
    rows
        Number of rows.
    shoulder_refinement
        0 for uniform rows to 1 for cosine spacing [-].
    """
    s = np.linspace(-1.0, 1.0, rows + 1)
    cosine = -np.cos(np.pi * (s + 1.0) / 2.0)
    blend = (1.0 - shoulder_refinement) * s + shoulder_refinement * cosine
    return 0.5 * tread_width * blend


def brush_properties(E_prime: float, tan_delta: float, rho: float, frequency: float,
                     area: np.ndarray, height: np.ndarray | float, block_length: float
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass [kg], shear stiffness [N/m] and damping [N s/m] of tread brushes.

    The tread element is an incompressible block (shear modulus ``E'/3``) in shear with the
    bending of a block of length ``block_length`` in series; damping is the loss factor at the
    linearisation frequency, ``c = k tan(delta) / (2 pi f)``; the mass is the block's modal mass
    at the tip, a third of its mass.

    Parameters
    ----------
    E_prime
        Storage modulus [Pa].
    tan_delta
        Loss factor [-].
    rho
        Density [kg/m3].
    frequency
        Linearisation frequency [Hz].
    area
        Rubber area of each brush [m2].
    height
        Current tread height [m] (wear lowers it, which stiffens the brush).
    block_length
        Circumferential block length [m].
    """
    shear_modulus = E_prime / 3.0
    height = np.asarray(height, dtype=float)
    bending_ratio = 4.0 / 3.0 * (height / block_length) ** 2
    stiffness = shear_modulus * area / height / (1.0 + bending_ratio)
    damping = stiffness * tan_delta / (2.0 * np.pi * frequency)
    # a block in shear moves linearly from base to tip: its kinetic energy is that of a third
    # of its mass at the tip velocity
    mass = rho * area * height / 3.0
    return mass, stiffness, damping


def build_grid(tyre: TyreParameters, *, pitch: float | None = None, rows: int | None = None,
               worn_depth: np.ndarray | None = None) -> BrushGrid:
    """Brush grid of a tyre.

    Parameters
    ----------
    tyre
        Tyre parameters.
    pitch, rows
        Override the tyre's grid (for convergence studies).
    worn_depth
        Mean worn depth of each row [m]; lowers the tread height.
    """
    values = tyre.values
    pitch = float(values["circumferential_pitch"] if pitch is None else pitch)
    rows = int(values["lateral_rows"] if rows is None else rows)
    circumference = 2.0 * np.pi * values["unloaded_radius"]
    n_theta = max(int(round(circumference / pitch)), 8)
    pitch = circumference / n_theta
    edges = row_edges(values["tread_width"], rows, values["shoulder_refinement"])
    widths = np.diff(edges)
    centres = 0.5 * (edges[1:] + edges[:-1])
    land = values["land_ratio"]
    width = widths * land
    area = width * pitch
    height = np.full(rows, values["tread_depth"])
    if worn_depth is not None:
        height = np.maximum(height - np.asarray(worn_depth, dtype=float), 0.1 * height)
    mass, stiffness, damping = brush_properties(
        values["E_prime"], values["tan_delta"], values["rho"], values["linearisation_frequency"],
        area, height, values["block_length"])
    return BrushGrid(n_theta, edges, centres, widths, pitch, area, width, mass, stiffness,
                     damping)


def coupling_ratios(tyre: TyreParameters, grid: BrushGrid) -> np.ndarray:
    """Neighbour spring stiffness around and across, as fractions of a brush's own [-].

    The springs stand for the tread rubber between neighbouring elements, which a grid divides
    into elements of its own size: a spring to the neighbour around passes its force through a
    section of the element's width over the pitch, so it scales as width / pitch, while the
    element's shear stiffness scales as its area, width x pitch. Their ratio therefore goes
    as one over the pitch squared around, and as one over the row width squared across.
    ``neighbour_coupling`` is that ratio on the grid of ``coupling_pitch`` and
    ``coupling_rows``; on a grid of pitch ``p`` and ``n`` rows the ratios are

        around = neighbour_coupling (p_ref / p)**2,  across = neighbour_coupling (n / n_ref)**2,

    with both pitches taken as the circumference divides them into whole brushes, so that the
    tyre's own grid keeps exactly ``neighbour_coupling``. A fixed ratio instead would weaken
    the tread's coupling as the grid is refined, and the refined grid would tend to independent
    brushes (docs/tyre.md, Small slip).


    Parameters
    ----------
    tyre
        The tyre (``neighbour_coupling``, ``coupling_pitch``,
        ``coupling_rows``).
    grid
        The brush grid the ratios are for.

    Returns
    -------
    numpy.ndarray
        ``[around, across]``, as :func:`parrt.kernels.advance_tyre` takes them.
    """
    values = tyre.values
    circumference = 2.0 * np.pi * values["unloaded_radius"]
    reference_pitch = circumference / max(int(round(circumference / values["coupling_pitch"])), 8)
    coupling = values["neighbour_coupling"]
    return np.array([coupling * (reference_pitch / grid.pitch) ** 2,
                     coupling * (grid.n_y / values["coupling_rows"]) ** 2])
