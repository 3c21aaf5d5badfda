"""The tyre model: parameters wired into grid, footprint, structure and laws, and its state.

:class:`TyreModel` validates once and holds what the kernels need as arrays;
:class:`TyreState` is everything that evolves (brush deflections and wear, ring and plate).
The tyre's advance over a step is :mod:`parrt.stepper`; orchestration lives in
:mod:`parrt.rig` (test rig) and :mod:`parrt.simulate` (simulation mode).
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np

from parrt import kernels
from parrt.footprint import FOOTPRINT_MODELS, Footprint, Foundation, roll_stiffness, solve_footprint
from parrt.friction import FRICTION_LAWS
from parrt.grid import BrushGrid, build_grid, coupling_ratios
from parrt.kernels import N_KINEMATICS, N_STRUCTURE, OUT, UX, UY, VX, VY
from parrt.parameters import TyreParameters
from parrt.ring import Structure, StructureBasis, scaled_elements, vertical_stiffness
from parrt.wear import WEAR_LAWS
from toolbox.inputs import InputError

#: Footprints a model keeps, the least recently used dropped (26 kB each at the reference grid)
FOOTPRINT_CACHE = 512


@dataclass
class TyreState:
    """Evolving state of one tyre.

    Attributes
    ----------
    kinematics : numpy.ndarray
        Brush tip displacement [m] and tip velocity over the road [m/s],
        ``(n_theta, n_y, 4)`` laid out as ``parrt.kernels.UX, UY, VX, VY``.
    flags : numpy.ndarray
        Contact flag of each brush (``parrt.kernels.OUT`` or ``IN``).
    pass_energy : numpy.ndarray
        Frictional energy of each brush's current pass [J].
    wear_mass : numpy.ndarray
        Mass each brush has lost [kg], ``(n_theta, n_y)``: the wear map.
    rotation : numpy.ndarray
        Belt spin angle [rad], one element.
    displacement, velocity, acceleration : numpy.ndarray
        Ring and plate state (:mod:`parrt.ring`).
    """

    kinematics: np.ndarray
    flags: np.ndarray
    pass_energy: np.ndarray
    wear_mass: np.ndarray
    rotation: np.ndarray = field(default_factory=lambda: np.zeros(1))
    displacement: np.ndarray = field(default_factory=lambda: np.zeros(N_STRUCTURE))
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(N_STRUCTURE))
    acceleration: np.ndarray = field(default_factory=lambda: np.zeros(N_STRUCTURE))

    @classmethod
    def new(cls, grid: BrushGrid) -> TyreState:
        """Undeformed, unworn tyre at rest."""
        shape = (grid.n_theta, grid.n_y)
        return cls(np.zeros((*shape, N_KINEMATICS)), np.zeros(shape, dtype=np.int8),
                   np.zeros(shape), np.zeros(shape))

    @property
    def deflection(self) -> np.ndarray:
        """Tip displacement relative to the base [m], ``(n_theta, n_y, 2)`` (a view)."""
        return self.kinematics[..., UX:UY + 1]

    @property
    def tip_velocity(self) -> np.ndarray:
        """Tip velocity over the road [m/s], ``(n_theta, n_y, 2)`` (a view)."""
        return self.kinematics[..., VX:VY + 1]

    @property
    def in_contact(self) -> np.ndarray:
        """Whether each brush is in the patch."""
        return self.flags != OUT

    def copy(self) -> TyreState:
        """Independent copy."""
        return TyreState(*(np.array(getattr(self, name)) for name in self.__dataclass_fields__))

    def worn_depth(self, grid: BrushGrid, rho: float) -> np.ndarray:
        """Worn depth of each brush [m]: lost mass over density and rubber area."""
        return self.wear_mass / (rho * grid.area[None, :])


def check_worn_depth(worn_depth: np.ndarray | None, n_rows: int, tread_depth: float
                     ) -> np.ndarray | None:
    """Validate a worn profile: one finite depth per row, ``0 <= depth < 0.9 tread_depth`` [m].

    A tread worn to within a tenth of its depth is past any wear limit (1.6 mm of 8 mm is the
    legal minimum in Europe); the grid would otherwise keep a tenth of the block anyway.
    """
    if worn_depth is None:
        return None
    depth = np.asarray(worn_depth, dtype=float)
    if depth.shape != (n_rows,) or not np.all(np.isfinite(depth)):
        raise InputError(f"worn depth of shape {depth.shape}", key="worn_depth",
                         expected=f"{n_rows} finite depths, one per lateral row [m]")
    worst = float(depth.max(initial=0.0))
    if np.any(depth < 0.0) or worst >= 0.9 * tread_depth:
        limit = 0.9 * tread_depth
        raise InputError(f"worn depth from {depth.min():.3g} to {worst:.3g} m", key="worn_depth",
                         expected=f"0 <= worn depth < 0.9 x tread depth = {limit:.4g} m")
    return depth


class TyreModel:
    """A tyre ready for the kernels.

    Parameters
    ----------
    tyre
        Validated parameters.
    pitch, rows
        Override the grid of the parameter set (convergence studies).
    worn_depth
        Mean worn depth of each lateral row [m], ``(rows,)``: a worn tyre. The tread blocks are
        shorter (stiffer in shear, lighter) and the worn profile moves the footprint pressure
        away from the worn rows. Default new.

    Attributes
    ----------
    coupling : numpy.ndarray
        Neighbour spring stiffness around and across as fractions of a brush's own, for this
        grid (:func:`parrt.grid.coupling_ratios`) [-].
    """

    def __init__(self, tyre: TyreParameters, *, pitch: float | None = None,
                 rows: int | None = None, worn_depth: np.ndarray | None = None) -> None:
        self.tyre = tyre
        n_rows = int(tyre.values["lateral_rows"] if rows is None else rows)
        self.worn_depth = check_worn_depth(worn_depth, n_rows, tyre.values["tread_depth"])
        self.grid = build_grid(tyre, pitch=pitch, rows=rows, worn_depth=self.worn_depth)
        self.coupling = coupling_ratios(tyre, self.grid)
        friction = FRICTION_LAWS.get(tyre.friction.name)
        wear = WEAR_LAWS.get(tyre.wear.name)
        self.friction_code = friction.code
        self.friction_params = friction.pack(tyre.friction.values)
        self.friction_table = kernels.friction_table(self.friction_code, self.friction_params)
        self.wear_code = wear.code
        self.wear_params = wear.pack(tyre.wear.values)
        FOOTPRINT_MODELS.get(tyre.footprint.name)
        # every tyre step asks for the rolling radius: the stiffness behind it is kept
        self._vertical_stiffness = vertical_stiffness(tyre)
        self._structure_basis = StructureBasis.of(tyre)
        self._footprints: OrderedDict[tuple[float, float, bytes], Footprint] = OrderedDict()
        self._factor_key: Footprint | None = None
        self._stepping: dict[tuple[float, float, float], tuple] = {}
        self._factor = np.zeros((0, 0))

    @property
    def rho(self) -> float:
        """Tread density [kg/m3]."""
        return self.tyre.values["rho"]

    def vertical_stiffness(self) -> float:
        """Secant vertical stiffness at the reference load [N/m]."""
        return self._vertical_stiffness

    def rolling_radius(self, fz: float) -> float:
        """Effective rolling radius [m]: unloaded radius less a third of the deflection."""
        return self.tyre.values["unloaded_radius"] - fz / self.vertical_stiffness() / 3.0

    def patch_compression(self, fz: float) -> float:
        """Circumferential compression of the tread in the patch [-]: the belt carries the
        brushes through it at the rolling radius, so their pitch there is ``r_e/R0`` of the
        free pitch, and so is the road area each one covers."""
        return self.rolling_radius(fz) / self.tyre.values["unloaded_radius"]

    def camber_yaw_rate(self, spin: float, inclination: float) -> float:
        """Yaw rate an inclined ring adds to the belt in the patch [rad/s].

        A rigid disc rolling at ``spin`` [rad/s] inclined by ``inclination`` [rad] turns its
        contact path at ``spin sin(inclination)``, the camber spin of brush theory. The belt of
        a radial tyre is stiff in its own plane and keeps the path in the patch nearly
        straight, so only ``1 - camber_reduction`` of that spin reaches the tread (Pacejka's
        camber reduction factor); without it a brush tyre's camber stiffness is about three
        times that of a radial tyre.
        """
        return (1.0 - self.tyre.values["camber_reduction"]) * spin * float(np.sin(inclination))

    def structure(self, fz: float, spin: float) -> Structure:
        """Ring and plate matrices at load ``fz`` [N] and spin [rad/s]."""
        return self._structure_basis.structure(fz, spin)

    def stepping_matrices(self, fz: float, spin: float, dt: float
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mass, damping and Newmark effective-stiffness inverse for a step (cached).

        Keyed by the exact inputs: a key rounded from them would hand a later call the
        matrices of an earlier, slightly different load or spin, and make a run's results
        depend on what the model computed before. Callers that want reuse pass values on a
        grid (:func:`parrt.stepper.footprint_load`, :func:`parrt.stepper.spin_on_grid`).
        """
        key = (float(fz), float(spin), float(dt))
        if key not in self._stepping:
            if len(self._stepping) > 64:
                self._stepping.clear()
            structure = self.structure(fz, spin)
            self._stepping[key] = (structure.mass, structure.damping,
                                   structure.effective_inverse(dt))
        return self._stepping[key]

    def footprint(self, fz: float, tilt: float = 0.0,
                  worn_rows: np.ndarray | None = None) -> Footprint:
        """Footprint at load ``fz`` [N], ring tilt to the road ``tilt`` [rad] and worn rows
        (default the model's worn depth), cached by the exact inputs (as
        :meth:`stepping_matrices`; the callers put load and tilt on grids for reuse)."""
        worn_rows = self.worn_depth if worn_rows is None else worn_rows
        key = (float(fz), float(tilt),
               b"" if worn_rows is None else np.asarray(worn_rows, dtype=float).tobytes())
        if key in self._footprints:
            self._footprints.move_to_end(key)
        else:
            if len(self._footprints) >= FOOTPRINT_CACHE:
                # the least recently used: a lap returns to the loads and tilts it just left
                self._footprints.popitem(last=False)
            self._footprints[key] = solve_footprint(
                self.tyre, self.grid.y_centres, self.grid.y_widths, fz,
                self.footprint_tilt(fz, tilt), worn_rows)
        return self._footprints[key]

    def footprint_tilt(self, fz: float, ring_tilt: float) -> float:
        """Tilt of the pressure distribution for a ring tilted by ``ring_tilt`` [rad].

        The camber residual stiffness ``K_rc`` and the foundation's own roll stiffness share the
        tilt in series: a soft local belt flattens against the road.
        """
        if ring_tilt == 0.0 or self.tyre.footprint.name != "foundation":
            return ring_tilt
        flat = self.footprint(fz, 0.0)  # cached: the untilted footprint at this load
        modulus = Foundation.modulus(self.tyre, self.tyre.footprint.values, self.grid.y_centres,
                                     self.grid.y_widths)
        foundation_roll = roll_stiffness(flat, modulus, self.grid.y_centres, self.grid.y_widths)
        residual = scaled_elements(self.tyre, fz)["K_rc"]
        return ring_tilt * residual / (residual + foundation_roll)

    def factor_grid(self, footprint: Footprint) -> np.ndarray:
        """Pressure factor of the friction law at every node of a footprint."""
        # compare the object itself: an id can be reused once a cached footprint is dropped
        if self._factor_key is not footprint:
            self._factor_key = footprint
            self._factor = kernels.pressure_factor_grid(
                self.friction_code, self.friction_params, footprint.pressure,
                self.tyre.values["land_ratio"])
        return self._factor

    def new_state(self) -> TyreState:
        """Undeformed, unworn state."""
        return TyreState.new(self.grid)
