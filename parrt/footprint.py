"""Normal contact: the pressure distribution of the footprint, the ``footprint`` slot.

Seed 002 took the footprint from outside (tests or FE); here it is solved inside so that load,
camber, inflation, belt stiffness and the current worn profile all move it. Every model returns a
:class:`Footprint`: nominal pressure on a grid (x along the patch, one column per brush row)
whose integral is the normal load.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from parrt.laws import Law
from parrt.sources import PAPER_002
from toolbox.inputs import InputError
from toolbox.parameter import Parameter
from toolbox.registry import Registry

if TYPE_CHECKING:  # annotations only: the parameters import the law registries
    from parrt.parameters import TyreParameters

FOOTPRINT_MODELS: Registry[type[Law]] = Registry("footprint model")

GRID_STEP = 1.0e-3  # m: footprint abscissa spacing, finer than any brush pitch we use


@dataclass(frozen=True)
class Footprint:
    """Nominal contact pressure on a regular grid.

    Attributes
    ----------
    x0, dx : float
        First abscissa and spacing of the grid along the patch [m].
    pressure : numpy.ndarray
        Nominal pressure [Pa], shape ``(n_x, n_y)``; a brush's normal force is this times its
        nominal area.
    lead, trail, length : numpy.ndarray
        Front and rear ends and contact length of each row [m].
    fz : float
        Normal load the pressure integrates to [N].
    penetration : float
        Rigid-body approach of the crown into the road [m] (0 where not defined).
    """

    x0: float
    dx: float
    pressure: np.ndarray
    lead: np.ndarray
    trail: np.ndarray
    length: np.ndarray
    fz: float
    penetration: float

    @property
    def x(self) -> np.ndarray:
        """Grid abscissae [m]."""
        return self.x0 + self.dx * np.arange(self.pressure.shape[0])

    @property
    def half_length(self) -> float:
        """Half the longest row's contact length [m]."""
        return float(np.max(self.length)) / 2.0 if self.length.size else 0.0


def _finish(x: np.ndarray, pressure: np.ndarray, y_widths: np.ndarray, fz: float,
            penetration: float) -> Footprint:
    """Normalise to ``fz`` and find each row's contact extent."""
    from parrt.kernels.foundation import row_extents

    dx = float(x[1] - x[0])
    total = float(np.sum(pressure * y_widths[None, :]) * dx)
    if fz > 0.0 and total > 0.0:
        pressure = pressure * (fz / total)
    lead, trail = row_extents(x, pressure)
    return Footprint(float(x[0]), dx, pressure, lead, trail, lead - trail, fz, penetration)


def _grid(half_extent: float) -> np.ndarray:
    n = int(np.ceil(half_extent / GRID_STEP))
    return GRID_STEP * np.arange(-n, n + 1)


class FootprintModel(Law):
    """Base of the footprint models: each solves the nominal contact pressure of the tyre."""

    @staticmethod
    def solve(tyre: TyreParameters, values: Mapping[str, float], y_centres: np.ndarray,
              y_widths: np.ndarray, fz: float, tilt: float, worn_rows: np.ndarray | None,
              text: Mapping[str, str]) -> Footprint:
        """Nominal contact pressure under load.

        Parameters
        ----------
        tyre
            The tyre.
        values
            The footprint model's parameter values [SI].
        y_centres, y_widths
            Lateral centres and widths of the rows [m].
        fz
            Vertical load [N].
        tilt
            Tilt of the pressure distribution [rad] (positive lifts the +y side).
        worn_rows
            Worn depth of each row [m]; None for a new tread.
        text
            The model's text parameters (``file`` of ``external``).

        Returns
        -------
        Footprint
            The pressure on its grid and each row's contact extent.
        """
        raise NotImplementedError(f"footprint model {FootprintModel.__name__} is abstract: "
                                  "each registered model defines solve")


@FOOTPRINT_MODELS.register("none")
class NoContact(FootprintModel):
    """No tyre-road contact: a lifted wheel carries no pressure."""

    source = "switch"

    @staticmethod
    def solve(tyre: TyreParameters, values: Mapping[str, float], y_centres: np.ndarray,
              y_widths: np.ndarray, fz: float, tilt: float, worn_rows: np.ndarray | None,
              text: Mapping[str, str]) -> Footprint:
        x = _grid(0.01)
        return _finish(x, np.zeros((x.size, y_centres.size)), y_widths, 0.0, 0.0)


def _same_in_every_row(shape, half_length: float, y_centres: np.ndarray,
                       y_widths: np.ndarray, fz: float) -> Footprint:
    """A footprint whose rows all carry ``shape(x / a)`` over ``|x| < a``."""
    x = _grid(half_length + 2 * GRID_STEP)
    profile = np.clip(shape(x / half_length), 0.0, None)
    return _finish(x, np.repeat(profile[:, None], y_centres.size, axis=1), y_widths, fz, 0.0)


_BRUSH_THEORY = "Pacejka, Tyre and Vehicle Dynamics, brush model chapter"


@FOOTPRINT_MODELS.register("parabolic")
class Parabolic(FootprintModel):
    """Parabolic pressure along a patch of given half-length, uniform across it (brush theory)."""

    source = _BRUSH_THEORY
    parameters = (Parameter("half_length", "m", 1e-3, 0.5, "half contact length a", source),)

    @staticmethod
    def solve(tyre, values, y_centres, y_widths, fz, tilt, worn_rows, text):
        return _same_in_every_row(lambda u: 1.0 - u ** 2, values["half_length"], y_centres,
                                  y_widths, fz)


@FOOTPRINT_MODELS.register("uniform")
class Uniform(FootprintModel):
    """Uniform pressure over a rectangle of given half-length."""

    source = "simplest footprint; Archard rigs of seed 001"
    parameters = (Parameter("half_length", "m", 1e-3, 0.5, "half contact length a", source),)

    @staticmethod
    def solve(tyre, values, y_centres, y_widths, fz, tilt, worn_rows, text):
        return _same_in_every_row(lambda u: (np.abs(u) < 1.0 - 1e-12).astype(float),
                                  values["half_length"], y_centres, y_widths, fz)


def crown_gap(x: np.ndarray, y: np.ndarray, radius: float, crown_radius: float, tilt: float,
              worn_rows: np.ndarray | None) -> np.ndarray:
    """Gap [m] between the undeformed (worn) tread surface and its lowest point.

    Circumferential curvature ``1/radius``, transverse crown curvature ``1/crown_radius``, a
    tilt (positive lifts the +y side, as positive ISO camber does) and the worn depth per row.

    Parameters
    ----------
    x
        Abscissae along the patch [m].
    y
        Lateral positions of the rows [m].
    radius
        Unloaded (circumferential) radius [m].
    crown_radius
        Transverse crown radius [m].
    tilt
        Tilt of the tread to the road [rad].
    worn_rows
        Worn depth of each row [m], or None.
    """
    gap = x[:, None] ** 2 / (2.0 * radius) + y[None, :] ** 2 / (2.0 * crown_radius)
    gap = gap + np.tan(tilt) * y[None, :]
    if worn_rows is not None:
        gap = gap + np.asarray(worn_rows, dtype=float)[None, :]
    return gap


@functools.lru_cache(maxsize=64)
def _modulus(core: tuple[float, ...], inflation_exponent: float, y_centres: bytes,
             y_widths: bytes) -> float:
    # the rows come as bytes: a cheap key for a call made at every footprint solve
    K_rz, reference_load, radius, crown_radius, EJ, tread_width, pressure, reference = core
    from scipy.optimize import brentq  # here: reading a tyre file (`parrt check`) needs no scipy

    from parrt.kernels.foundation import carried_load

    gap = np.frombuffer(y_centres) ** 2 / (2.0 * crown_radius)
    widths = np.frombuffer(y_widths)
    approach = reference_load / K_rz

    def excess(log_modulus: float) -> float:
        modulus = np.exp(log_modulus)
        beta = (modulus * tread_width / (4.0 * EJ)) ** 0.25
        return carried_load(approach, gap, widths, radius, modulus, beta) - reference_load

    log_modulus = brentq(excess, np.log(1e3), np.log(1e13), xtol=1e-12)
    return float(np.exp(log_modulus)) * (pressure / reference) ** inflation_exponent


@FOOTPRINT_MODELS.register("foundation")
class Foundation(FootprintModel):
    """Elastic foundation under the crown with the belt as an equivalent beam (EJ).

    The local approach of the crown (circumferential and transverse curvature, camber tilt and
    the current worn profile) loads a Winkler foundation whose modulus makes the footprint's
    secant stiffness at the reference load equal ``K_rz`` and scales with inflation pressure;
    the belt beam shortens the contact and moves load to its leading and trailing edges; the
    tread layer spreads it over its depth; the approach is solved so the pressure integrates to
    Fz.
    """

    source = PAPER_002 + " (K_rz, EJ of Table 1); Hetenyi, Beams on elastic foundation"
    parameters = (
        Parameter("inflation_exponent", "1", 0.0, 2.0,
                  "foundation modulus scales as (p/reference_pressure)**inflation_exponent",
                  "assumption: the crown is carried by the inflation pressure"),
    )

    @staticmethod
    def modulus(tyre: TyreParameters, values: Mapping[str, float], y_centres: np.ndarray,
                y_widths: np.ndarray) -> float:
        """Foundation modulus [Pa/m]: secant ``K_rz`` at the reference load, then inflation.

        Parameters
        ----------
        tyre
            The tyre.
        values
            The footprint model's parameter values.
        y_centres, y_widths
            Lateral centres and widths of the rows [m].
        """
        v = tyre.values
        keys = ("K_rz", "reference_load", "unloaded_radius", "crown_radius", "EJ",
                "tread_width", "inflation_pressure", "reference_pressure")
        return _modulus(tuple(v[k] for k in keys), values["inflation_exponent"],
                        np.asarray(y_centres, dtype=float).tobytes(),
                        np.asarray(y_widths, dtype=float).tobytes())

    @staticmethod
    def solve(tyre, values, y_centres, y_widths, fz, tilt, worn_rows, text):
        from parrt.kernels.foundation import belt_rows, foundation_approach, foundation_pressure

        v = tyre.values
        modulus = Foundation.modulus(tyre, values, y_centres, y_widths)
        radius = v["unloaded_radius"]
        beta = (modulus * v["tread_width"] / (4.0 * v["EJ"])) ** 0.25
        gap = crown_gap(np.zeros(1), y_centres, radius, v["crown_radius"], tilt, worn_rows)[0]
        approach = foundation_approach(gap, np.asarray(y_widths, dtype=float), radius, modulus,
                                       beta, float(fz))
        if not np.isfinite(approach):
            raise InputError(f"the footprint cannot carry Fz = {fz:g} N",
                             key="footprint", expected="a load the crown can carry")
        rows = approach - gap
        half, edge_load, _ = belt_rows(rows, radius, modulus, beta)
        x = _grid(float(np.max(half)) + v["tread_depth"] + 3.0 * GRID_STEP)
        # the tread layer spreads the belt's pressure over about its own thickness
        spread = max(int(round(v["tread_depth"] / GRID_STEP)), 1)
        pressure = foundation_pressure(x, rows, half, edge_load, radius, modulus,
                                       v["tread_depth"], GRID_STEP, spread)
        return _finish(x, pressure, y_widths, fz, approach)


@FOOTPRINT_MODELS.register("external")
class External(FootprintModel):
    """A measured or FE pressure map read from a file, scaled to the current load."""

    source = PAPER_002 + ", section 2.2 (normal contact solved outside the model)"
    text_parameters = ("file",)

    @staticmethod
    def solve(tyre, values, y_centres, y_widths, fz, tilt, worn_rows, text):
        x_map, y_map, p_map = read_pressure_map(text["file"])
        x = _grid(max(abs(x_map[0]), abs(x_map[-1])))
        pressure = np.zeros((x.size, y_centres.size))
        for j, y in enumerate(y_centres):
            column = np.array([np.interp(y, y_map, p_map[k, :], left=0.0, right=0.0)
                               for k in range(x_map.size)])
            pressure[:, j] = np.interp(x, x_map, column, left=0.0, right=0.0)
        return _finish(x, np.clip(pressure, 0.0, None), y_widths, fz, 0.0)


def read_pressure_map(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read a pressure map: netCDF with variable ``pressure`` over ``x``, ``y`` [m, Pa], or CSV.

    The CSV form has a header row ``x,<y1>,<y2>,...`` and one row per x: the first column is x,
    the others the pressure at each y.

    Parameters
    ----------
    path
        The netCDF or CSV file.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("pressure map not found", file=path, key="footprint.file")
    if path.suffix in (".nc", ".nc4", ".cdf"):
        import xarray as xr

        with xr.open_dataset(path) as data:
            if "pressure" not in data:
                raise InputError("no variable 'pressure'", file=path,
                                 expected="pressure(x, y) in Pa")
            p = data["pressure"].transpose("x", "y")
            return p["x"].values.astype(float), p["y"].values.astype(float), p.values.astype(
                float)
    try:
        table = np.genfromtxt(path, delimiter=",", names=None, dtype=float)
    except ValueError as exc:
        raise InputError(f"cannot read the CSV pressure map: {exc}", file=path) from exc
    if table.ndim != 2 or table.shape[0] < 3 or table.shape[1] < 3:
        raise InputError("too small", file=path,
                         expected="header x,y1,y2,... then rows x,p1,p2,... (m, Pa)")
    y_map = table[0, 1:]
    x_map = table[1:, 0]
    if np.any(np.isnan(y_map)) or np.any(np.isnan(table[1:, :])):
        raise InputError("non-numeric entries", file=path, expected="numbers in every cell")
    return x_map, y_map, table[1:, 1:]


def solve_footprint(tyre: TyreParameters, y_centres: np.ndarray, y_widths: np.ndarray,
                    fz: float, tilt: float = 0.0, worn_rows: np.ndarray | None = None
                    ) -> Footprint:
    """Footprint of the tyre's chosen model at load ``fz`` [N] and tilt [rad].

    Parameters
    ----------
    tyre
        The tyre, with its footprint model.
    y_centres, y_widths
        Lateral centres and widths of the rows [m].
    fz
        Vertical load [N].
    tilt
        Tilt of the pressure distribution [rad] (:meth:`parrt.model.TyreModel.footprint_tilt`).
    worn_rows
        Worn depth of each row [m]; None for a new tread.
    """
    model = FOOTPRINT_MODELS.get(tyre.footprint.name)
    return model.solve(tyre, tyre.footprint.values, y_centres, y_widths, fz, tilt, worn_rows,
                       tyre.footprint.text)


def roll_stiffness(footprint: Footprint, modulus: float, y_centres: np.ndarray,
                   y_widths: np.ndarray) -> float:
    """Roll stiffness of the loaded foundation about the patch centre line [N m/rad].

    Parameters
    ----------
    footprint
        The loaded footprint.
    modulus
        Foundation modulus [Pa/m].
    y_centres, y_widths
        Lateral centres and widths of the rows [m].
    """
    return float(np.sum(modulus * y_centres ** 2 * y_widths * footprint.length))
