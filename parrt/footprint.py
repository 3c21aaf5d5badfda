"""Normal contact: the pressure distribution of the footprint, the ``footprint`` slot.

Seed 002 took the footprint from outside (tests or FE); here it is solved inside so that load,
camber, inflation, belt stiffness and the current worn profile all move it. Every model returns a
:class:`Footprint`: nominal pressure on a grid (x along the patch, one column per brush row)
whose integral is the normal load.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from parrt.inputs import InputError
from parrt.laws import Law
from parrt.parameters import PAPER_002, Parameter, TyreParameters
from parrt.registry import Registry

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
    dx = float(x[1] - x[0])
    total = float(np.sum(pressure * y_widths[None, :]) * dx)
    if fz > 0.0 and total > 0.0:
        pressure = pressure * (fz / total)
    n_y = pressure.shape[1]
    lead = np.zeros(n_y)
    trail = np.zeros(n_y)
    for j in range(n_y):
        loaded = np.nonzero(pressure[:, j] > 0.0)[0]
        if loaded.size:
            # the last loaded node is followed by a zero node: the edge lies between them
            lead[j] = x[min(loaded[-1] + 1, x.size - 1)]
            trail[j] = x[max(loaded[0] - 1, 0)]
    return Footprint(float(x[0]), dx, pressure, lead, trail, lead - trail, fz, penetration)


def _grid(half_extent: float) -> np.ndarray:
    n = int(np.ceil(half_extent / GRID_STEP))
    return GRID_STEP * np.arange(-n, n + 1)


@FOOTPRINT_MODELS.register("none")
class NoContact(Law):
    """No tyre-road contact: a lifted wheel carries no pressure."""

    source = "switch"

    @staticmethod
    def solve(tyre: TyreParameters, values: Mapping[str, float], y_centres: np.ndarray,
              y_widths: np.ndarray, fz: float, tilt: float, worn_rows: np.ndarray | None,
              text: Mapping[str, str]) -> Footprint:
        x = _grid(0.01)
        return _finish(x, np.zeros((x.size, y_centres.size)), y_widths, 0.0, 0.0)


@FOOTPRINT_MODELS.register("parabolic")
class Parabolic(Law):
    """Parabolic pressure along a patch of given half-length, uniform across it (brush theory)."""

    source = "Pacejka, Tyre and Vehicle Dynamics, brush model chapter"
    parameters = (Parameter("half_length", "m", 1e-3, 0.5, "half contact length a", source),)

    @staticmethod
    def solve(tyre, values, y_centres, y_widths, fz, tilt, worn_rows, text):
        a = values["half_length"]
        x = _grid(a + 2 * GRID_STEP)
        profile = np.clip(1.0 - (x / a) ** 2, 0.0, None)
        return _finish(x, np.repeat(profile[:, None], y_centres.size, axis=1), y_widths, fz,
                       0.0)


@FOOTPRINT_MODELS.register("uniform")
class Uniform(Law):
    """Uniform pressure over a rectangle of given half-length."""

    source = "simplest footprint; Archard rigs of seed 001"
    parameters = (Parameter("half_length", "m", 1e-3, 0.5, "half contact length a", source),)

    @staticmethod
    def solve(tyre, values, y_centres, y_widths, fz, tilt, worn_rows, text):
        a = values["half_length"]
        x = _grid(a + 2 * GRID_STEP)
        profile = (np.abs(x) < a - 1e-12).astype(float)
        return _finish(x, np.repeat(profile[:, None], y_centres.size, axis=1), y_widths, fz,
                       0.0)


def crown_gap(x: np.ndarray, y: np.ndarray, radius: float, crown_radius: float, tilt: float,
              worn_rows: np.ndarray | None) -> np.ndarray:
    """Gap [m] between the undeformed (worn) tread surface and its lowest point.

    Circumferential curvature ``1/radius``, transverse crown curvature ``1/crown_radius``, a
    tilt (positive lifts the +y side, as positive ISO camber does) and the worn depth per row.
    """
    gap = x[:, None] ** 2 / (2.0 * radius) + y[None, :] ** 2 / (2.0 * crown_radius)
    gap = gap + np.tan(tilt) * y[None, :]
    if worn_rows is not None:
        gap = gap + np.asarray(worn_rows, dtype=float)[None, :]
    return gap


def beam_kernel(beta: float, dx: float) -> np.ndarray:
    """Reaction of an elastic foundation under a belt beam loaded at a point, sampled at dx.

    ``G(x) = beta/2 exp(-beta|x|) (cos beta|x| + sin beta|x|)``, integral 1 (Hetenyi).
    """
    n = int(np.ceil(6.0 / (beta * dx)))
    s = np.abs(dx * np.arange(-n, n + 1))
    kernel = 0.5 * beta * np.exp(-beta * s) * (np.cos(beta * s) + np.sin(beta * s))
    return kernel / (np.sum(kernel) * dx)


@FOOTPRINT_MODELS.register("foundation")
class Foundation(Law):
    """Elastic foundation under the crown with the belt as an equivalent beam (EJ).

    The local penetration of the crown (circumferential and transverse curvature, camber tilt
    and the current worn profile) loads a Winkler foundation whose modulus makes the footprint's
    secant stiffness at the reference load equal ``K_rz`` and scales with inflation pressure;
    the belt beam then spreads the load along the patch (beam-on-foundation reaction kernel);
    the approach is solved so the pressure integrates to Fz.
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
        """Foundation modulus [Pa/m] at the tyre's inflation pressure."""
        v = tyre.values
        reference_load = v["reference_load"]
        approach = reference_load / v["K_rz"]
        half = np.sqrt(2.0 * v["unloaded_radius"] * approach) * 1.2 + 0.01
        x = _grid(half)
        gap = crown_gap(x, y_centres, v["unloaded_radius"], v["crown_radius"], 0.0, None)
        volume = np.sum(np.clip(approach - gap, 0.0, None) * y_widths[None, :]) * GRID_STEP
        pressure_ratio = v["inflation_pressure"] / v["reference_pressure"]
        return reference_load / volume * pressure_ratio ** values["inflation_exponent"]

    @staticmethod
    def solve(tyre, values, y_centres, y_widths, fz, tilt, worn_rows, text):
        v = tyre.values
        k_f = Foundation.modulus(tyre, values, y_centres, y_widths)
        radius = v["unloaded_radius"]
        beta = (k_f * v["tread_width"] / (4.0 * v["EJ"])) ** 0.25
        worst = fz / (k_f * v["tread_width"] * 0.01) + abs(np.tan(tilt)) * v["tread_width"]
        half = np.sqrt(2.0 * radius * max(worst, 1e-4)) + 6.0 / beta
        x = _grid(min(half, 0.9 * radius))
        gap = crown_gap(x, y_centres, radius, v["crown_radius"], tilt, worn_rows)

        def excess(approach: float) -> float:
            return k_f * np.sum(np.clip(approach - gap, 0.0, None) * y_widths) * GRID_STEP - fz

        low = float(np.min(gap))
        high = low + 1e-3
        while excess(high) < 0.0:
            high = low + 2.0 * (high - low)
            if high - low > 0.5 * radius:
                raise InputError(f"the footprint cannot carry Fz = {fz:g} N",
                                 key="footprint", expected="a load the crown can carry")
        approach = brentq(excess, low, high, xtol=1e-12)
        local = k_f * np.clip(approach - gap, 0.0, None)
        kernel = beam_kernel(beta, GRID_STEP)
        spread = np.empty_like(local)
        for j in range(local.shape[1]):
            spread[:, j] = np.convolve(local[:, j], kernel, mode="same") * GRID_STEP
        return _finish(x, np.clip(spread, 0.0, None), y_widths, fz, approach)


@FOOTPRINT_MODELS.register("external")
class External(Law):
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
    """Footprint of the tyre's chosen model at load ``fz`` [N] and tilt [rad]."""
    model = FOOTPRINT_MODELS.get(tyre.footprint.name)
    return model.solve(tyre, tyre.footprint.values, y_centres, y_widths, fz, tilt, worn_rows,
                       tyre.footprint.text)


def roll_stiffness(footprint: Footprint, modulus: float, y_centres: np.ndarray,
                   y_widths: np.ndarray) -> float:
    """Roll stiffness of the loaded foundation about the patch centre line [N m/rad]."""
    return float(np.sum(modulus * y_centres ** 2 * y_widths * footprint.length))
