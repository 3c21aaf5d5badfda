"""The table tyre: ``tyre_table.nc`` read, checked and packed for the vehicle kernels.

The table holds the steady forces of the road on the tyre (ISO 8855, contact centre) over slip
ratio, slip angle, vertical load and camber, and the relaxation lengths over load. Inside the
vehicle loop the slip quantities come from tyre deflection states (first-order lag with the
relaxation lengths), so nothing divides by speed (:func:`vehicle.kernels.vehicle_forces`).

Between the grid points the forces are interpolated by bicubic Hermite polynomials in slip ratio
and slip angle, with the slopes at the points of the shape-preserving piecewise cubic (PCHIP,
Fritsch and Carlson 1980; ``scipy.interpolate.PchipInterpolator``), and linearly in load and
camber. Linear interpolation in slip would cut the chords under the tyre's concave force curves
(1-6 % under the brush tyre's Fy between the default grid's slip angles, up to 4 % of Fz); PCHIP
keeps the error to a few tenths of a per cent of Fz there and, being monotone between monotone
points, adds no wiggle or overshoot past the tabulated peak (docs/vehicle.md).

Outside the grid, slip ratio, slip angle and camber are clamped to the edges. Load is handled in
normalised form: below the lowest and above the highest tabulated load the forces are those of
the edge load scaled by ``Fz / Fz_edge`` (so a lifting wheel loses its force smoothly and an
overloaded one keeps its friction coefficient); a wheel off the ground gives no force.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.interpolate import PchipInterpolator

from toolbox.inputs import InputError
from vehicle import kernels

DIMS = ("slip_ratio", "slip_angle", "fz", "camber")
FORCE_VARIABLES = ("Fx", "Fy", "Mz")
RELAXATION_VARIABLES = ("relaxation_length_lateral", "relaxation_length_longitudinal")


def hermite_table(slip_ratio: np.ndarray, slip_angle: np.ndarray, values: np.ndarray
                  ) -> np.ndarray:
    """Values and PCHIP slopes of a force table for bicubic Hermite interpolation in slip.

    Parameters
    ----------
    slip_ratio, slip_angle : numpy.ndarray
        Strictly increasing grids [-, rad].
    values : numpy.ndarray
        ``(n_slip_ratio, n_slip_angle, ...)`` forces.

    Returns
    -------
    numpy.ndarray
        ``(n_slip_ratio, n_slip_angle, ..., 4, n)``: the values, their slopes in slip ratio and
        in slip angle, and the slope in slip angle of the slope in slip ratio.
    """
    def slopes(grid: np.ndarray, data: np.ndarray, axis: int) -> np.ndarray:
        if grid.size == 2:  # PCHIP needs three points; two give the chord
            chord = np.diff(data, axis=axis) / (grid[1] - grid[0])
            return np.concatenate([chord, chord], axis=axis)
        return PchipInterpolator(grid, data, axis=axis).derivative()(grid)

    d_kappa = slopes(slip_ratio, values, 0)
    d_alpha = slopes(slip_angle, values, 1)
    cross = slopes(slip_angle, d_kappa, 1)
    return np.ascontiguousarray(np.stack([values, d_kappa, d_alpha, cross], axis=-2))


@dataclass(frozen=True, eq=False)
class TableTyre:
    """A tyre table packed for the kernels.

    Attributes
    ----------
    slip_ratio, slip_angle, fz, camber : numpy.ndarray
        Strictly increasing grids [-, rad, N, rad].
    values : numpy.ndarray
        ``(n_slip_ratio, n_slip_angle, n_fz, n_camber, 3)``: Fx [N], Fy [N], Mz [N m].
    hermite : numpy.ndarray
        ``(n_slip_ratio, n_slip_angle, n_fz, n_camber, 4, 3)``: the values, their slopes in
        slip ratio and in slip angle [per unit, per rad] and their cross derivative, as
        :func:`vehicle.kernels.lookup` reads them (:func:`hermite_table`).
    sigma_lateral, sigma_longitudinal : numpy.ndarray
        Relaxation lengths over ``fz`` [m].
    source : str
        Where the table came from (file name or description).
    """

    slip_ratio: np.ndarray
    slip_angle: np.ndarray
    fz: np.ndarray
    camber: np.ndarray
    values: np.ndarray
    sigma_lateral: np.ndarray
    sigma_longitudinal: np.ndarray
    source: str = ""
    hermite: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "hermite",
                           hermite_table(self.slip_ratio, self.slip_angle, self.values))

    @classmethod
    def from_dataset(cls, ds, *, source: str = "") -> TableTyre:
        """Check and pack an xarray Dataset in the layout of ``tyre_table.nc``.

        Raises
        ------
        InputError
            When a variable or dimension is missing, a grid is not increasing, or values are
            not finite.
        """
        where = source or None
        for name in (*FORCE_VARIABLES, *RELAXATION_VARIABLES):
            if name not in ds:
                raise InputError(f"tyre table has no variable '{name}'", file=where,
                                 expected="Fx, Fy, Mz over " + ", ".join(DIMS)
                                 + " and relaxation lengths over fz")
        for name in FORCE_VARIABLES:
            if tuple(ds[name].dims) != DIMS:
                raise InputError(f"tyre table variable '{name}' has dims {ds[name].dims}",
                                 file=where, expected=f"dims {DIMS} in that order")
        for name in RELAXATION_VARIABLES:
            if tuple(ds[name].dims) != ("fz",):
                raise InputError(f"tyre table variable '{name}' has dims {ds[name].dims}",
                                 file=where, expected="dims ('fz',)")
        grids = {}
        for dim in DIMS:
            grid = np.asarray(ds[dim].values, dtype=float)
            if grid.size < 2 or not np.all(np.isfinite(grid)) or np.any(np.diff(grid) <= 0.0):
                raise InputError(f"tyre table grid '{dim}' is not strictly increasing",
                                 file=where, expected="at least two increasing finite values")
            grids[dim] = grid
        if grids["fz"][0] <= 0.0:
            raise InputError("tyre table load grid starts at or below 0 N", file=where,
                             expected="fz > 0 N")
        values = np.stack([np.asarray(ds[n].values, dtype=float) for n in FORCE_VARIABLES],
                          axis=-1)
        sigmas = [np.asarray(ds[n].values, dtype=float) for n in RELAXATION_VARIABLES]
        if not np.all(np.isfinite(values)):
            raise InputError("tyre table has non-finite forces", file=where,
                             expected="finite Fx, Fy, Mz everywhere")
        for name, sigma in zip(RELAXATION_VARIABLES, sigmas, strict=True):
            if not np.all(np.isfinite(sigma)) or np.any(sigma <= 0.0):
                raise InputError(f"tyre table '{name}' is not positive", file=where,
                                 expected="relaxation lengths > 0 m")
        return cls(grids["slip_ratio"], grids["slip_angle"], grids["fz"], grids["camber"],
                   np.ascontiguousarray(values), sigmas[0], sigmas[1], source)

    @classmethod
    def load(cls, path: str | Path) -> TableTyre:
        """Read ``tyre_table.nc`` (netCDF) and pack it."""
        import xarray as xr

        path = Path(path)
        if not path.is_file():
            raise InputError("tyre table file not found", file=path,
                             expected="a netCDF file written by the tyre test rig")
        try:
            with xr.open_dataset(path) as ds:
                ds.load()
                return cls.from_dataset(ds, source=str(path))
        except (OSError, ValueError) as exc:
            if isinstance(exc, InputError):
                raise
            raise InputError(f"cannot read tyre table: {exc}", file=path,
                             expected="a netCDF file") from exc

    def forces(self, slip_ratio: float, slip_angle: float, fz: float, camber: float
               ) -> tuple[float, float, float]:
        """Steady Fx [N], Fy [N], Mz [N m] at one operating point (table lookup)."""
        out = kernels.table_lookup(self.slip_ratio, self.slip_angle, self.fz, self.camber,
                                   self.hermite, float(slip_ratio), float(slip_angle), float(fz),
                                   float(camber))
        return float(out[0]), float(out[1]), float(out[2])

    def kernel_arrays(self) -> tuple[np.ndarray, ...]:
        """The arrays the vehicle kernels take for the table on all four wheels (grids, each
        wheel's values with slopes, load grid with each wheel's relaxation lengths over it)."""
        return WheelTables((self,) * 4).kernel_arrays()

    def relaxation(self, fz: float) -> tuple[float, float]:
        """Lateral and longitudinal relaxation lengths [m] at load ``fz`` [N] (clamped)."""
        return (float(np.interp(fz, self.fz, self.sigma_lateral)),
                float(np.interp(fz, self.fz, self.sigma_longitudinal)))

    def cornering_stiffness(self, fz: float, camber: float = 0.0, step: float = 1e-3) -> float:
        """``-dFy/dalpha`` at zero slip [N/rad] (central difference on the table)."""
        plus = self.forces(0.0, step, fz, camber)[1]
        minus = self.forces(0.0, -step, fz, camber)[1]
        return -(plus - minus) / (2.0 * step)

    def camber_stiffness(self, fz: float, step: float = 1e-3) -> float:
        """``-dFy/dgamma`` at zero slip [N/rad]."""
        plus = self.forces(0.0, 0.0, fz, step)[1]
        minus = self.forces(0.0, 0.0, fz, -step)[1]
        return -(plus - minus) / (2.0 * step)

    def pneumatic_trail(self, fz: float, step: float = 1e-3) -> float:
        """``-Mz/Fy`` at a small slip angle [m]."""
        _, fy, mz = self.forces(0.0, step, fz, 0.0)
        return -mz / fy if fy != 0.0 else 0.0

    def peak_lateral(self, fz: float, slip_ratio: float = 0.0) -> float:
        """Largest ``|Fy|`` over the slip-angle grid at ``fz`` [N] (camber 0)."""
        return max(abs(self.forces(slip_ratio, a, fz, 0.0)[1]) for a in self._fine(self.slip_angle))

    def peak_longitudinal(self, fz: float, sign: float = 1.0) -> float:
        """Largest ``|Fx|`` over driving (``sign`` > 0) or braking slip ratios at ``fz`` [N]."""
        grid = self._fine(self.slip_ratio)
        grid = grid[grid * sign >= 0.0]
        return max(abs(self.forces(k, 0.0, fz, 0.0)[0]) for k in grid)

    def problems(self, tolerance: float = 0.02) -> list[str]:
        """Tabulated curves that are not physical tyre curves (warnings, not errors).

        At zero camber, ``|Fy|`` over positive slip angle (zero slip ratio) and ``|Fx|`` over
        driving slip (zero slip angle) must rise to their peak; a fall of more than
        ``tolerance`` of the peak before it is reported with the load and the grid points.
        """
        c = int(np.argmin(np.abs(self.camber)))
        k0 = int(np.argmin(np.abs(self.slip_ratio)))
        a0 = int(np.argmin(np.abs(self.slip_angle)))
        found = []
        for f, fz in enumerate(self.fz):
            for name, grid, curve, unit in (
                    ("Fy", self.slip_angle, -self.values[k0, :, f, c, 1], "deg"),
                    ("Fx", self.slip_ratio, self.values[:, a0, f, c, 0], "")):
                pos = grid > 0.0
                x, y = grid[pos], curve[pos]
                if y.size < 2:
                    continue
                peak = int(np.argmax(y))
                for i in range(1, peak + 1):
                    if y[i] < y[i - 1] - tolerance * y[peak]:
                        scale = np.degrees if unit == "deg" else (lambda v: v)
                        found.append(
                            f"tyre table {self.source or ''}: |{name}| at fz = {fz:g} N falls "
                            f"from {y[i - 1]:.0f} N at {scale(x[i - 1]):.3g} {unit} to "
                            f"{y[i]:.0f} N at {scale(x[i]):.3g} {unit} before its peak "
                            f"({y[peak]:.0f} N at {scale(x[peak]):.3g} {unit}): not a physical "
                            "tyre curve; check the characterisation at that load")
                        break
        return found

    @staticmethod
    def _fine(grid: np.ndarray) -> np.ndarray:
        return np.linspace(grid[0], grid[-1], 4 * grid.size - 3)


@dataclass(frozen=True, eq=False)
class WheelTables:
    """A table tyre per wheel (LF, RF, LR, RR) on one grid, e.g. each wheel's worn tyre.

    Attributes
    ----------
    tables : tuple of TableTyre
        The four wheels' tables, in the order LF, RF, LR, RR.

    Raises
    ------
    ValueError
        Not four tables, or their slip, load and camber grids differ (the kernels interpolate
        all wheels on one grid).
    """

    tables: tuple[TableTyre, ...]

    def __post_init__(self) -> None:
        if len(self.tables) != 4:
            raise ValueError(f"one table per wheel (LF, RF, LR, RR): got {len(self.tables)}")
        first = self.tables[0]
        for k, table in enumerate(self.tables[1:], start=1):
            for name in ("slip_ratio", "slip_angle", "fz", "camber"):
                if not np.array_equal(getattr(table, name), getattr(first, name)):
                    raise ValueError(f"the table of wheel {k} has another {name} grid than "
                                     "the first: the wheels' tables must share one grid")

    def kernel_arrays(self) -> tuple[np.ndarray, ...]:
        """As :meth:`TableTyre.kernel_arrays`, each wheel on its own table."""
        first = self.tables[0]
        hermite = np.ascontiguousarray(np.stack([t.hermite for t in self.tables]))
        lateral = np.ascontiguousarray(np.stack([t.sigma_lateral for t in self.tables]))
        longitudinal = np.ascontiguousarray(np.stack([t.sigma_longitudinal
                                                      for t in self.tables]))
        return (first.slip_ratio, first.slip_angle, first.fz, first.camber, hermite, first.fz,
                lateral, longitudinal)
