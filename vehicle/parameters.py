"""Vehicle parameters: each declared once with unit, bounds, description and source.

A vehicle file (``scenarios/vehicles/*.yaml``) gives every value, grouped as in
:data:`GROUPS`, each with a comment saying where the figure comes from. Unknown keys are errors
with the nearest valid name; there are no silent defaults. :func:`pack` turns a validated vehicle
into the float array the kernels read, with the derived quantities (anti-roll bar rates, sprung
mass and its centre-of-gravity height, static loads).

Sign conventions of the file (automotive, per wheel, mirrored left/right): camber is negative
when the top of the wheel leans towards the car; toe is positive for toe-in; gains are the
change per metre of bump (compression) travel.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from toolbox.inputs import InputError, key_line, load_yaml, read_text
from toolbox.parameter import Parameter
from vehicle.schema import read_groups

_SRC = "vehicle model of seed 002, section 6.1 (14 DOF, quasi-static suspension)"


def _p(name: str, unit: str, lower: float, upper: float, description: str,
       source: str = _SRC) -> Parameter:
    return Parameter(name, unit, lower, upper, description, source)


GROUPS: dict[str, tuple[Parameter, ...]] = {
    "mass": (
        _p("mass", "kg", 300.0, 6000.0, "total vehicle mass, load included"),
        _p("cg_to_front_axle", "m", 0.2, 4.0, "longitudinal distance from the centre of "
           "gravity to the front axle"),
        _p("cg_height", "m", 0.15, 2.0, "height of the centre of gravity of the whole car"),
        _p("yaw_inertia", "kg m2", 100.0, 2e4, "moment of inertia of the car about z"),
        _p("roll_inertia", "kg m2", 20.0, 5e3, "moment of inertia of the sprung mass about x "
           "through its centre of gravity"),
        _p("pitch_inertia", "kg m2", 100.0, 2e4, "moment of inertia of the sprung mass about y "
           "through its centre of gravity"),
        _p("unsprung_mass_front", "kg", 5.0, 200.0, "unsprung mass of one front corner"),
        _p("unsprung_mass_rear", "kg", 5.0, 200.0, "unsprung mass of one rear corner"),
    ),
    "geometry": (
        _p("wheelbase", "m", 1.0, 6.0, "distance between the axles"),
        _p("track_front", "m", 0.8, 2.5, "front track width"),
        _p("track_rear", "m", 0.8, 2.5, "rear track width"),
    ),
    "suspension": (
        _p("wheel_rate_front", "N m-1", 1e3, 5e5, "vertical rate of one front suspension "
           "at the wheel centre (ride rate without the tyre)"),
        _p("wheel_rate_rear", "N m-1", 1e3, 5e5, "vertical rate of one rear suspension"),
        _p("roll_stiffness_front", "N m rad-1", 0.0, 1e6, "roll stiffness of the front "
           "suspension, springs and anti-roll bar (tyres not included)"),
        _p("roll_stiffness_rear", "N m rad-1", 0.0, 1e6, "roll stiffness of the rear "
           "suspension, springs and anti-roll bar"),
        _p("damping_front", "N s m-1", 0.0, 5e4, "damping of one front corner at the wheel"),
        _p("damping_rear", "N s m-1", 0.0, 5e4, "damping of one rear corner at the wheel"),
        _p("roll_centre_height_front", "m", -0.3, 0.8, "height of the front roll centre"),
        _p("roll_centre_height_rear", "m", -0.3, 0.8, "height of the rear roll centre"),
        _p("camber_front", "rad", -0.1, 0.1, "static camber of a front wheel (negative: top "
           "leans in)"),
        _p("camber_rear", "rad", -0.1, 0.1, "static camber of a rear wheel"),
        _p("camber_gain_front", "rad m-1", -2.0, 2.0, "camber change per metre of bump, front"),
        _p("camber_gain_rear", "rad m-1", -2.0, 2.0, "camber change per metre of bump, rear"),
        _p("toe_front", "rad", -0.05, 0.05, "static toe of a front wheel (positive: toe-in)"),
        _p("toe_rear", "rad", -0.05, 0.05, "static toe of a rear wheel (positive: toe-in)"),
        _p("toe_gain_front", "rad m-1", -1.0, 1.0, "toe-in change per metre of bump, front "
           "(bump steer)"),
        _p("toe_gain_rear", "rad m-1", -1.0, 1.0, "toe-in change per metre of bump, rear"),
    ),
    "wheels": (
        _p("loaded_radius", "m", 0.15, 0.8, "wheel centre height over the road at static load"),
        _p("rolling_radius", "m", 0.15, 0.8, "effective rolling radius (free-rolling travel "
           "per radian of spin)"),
        _p("tyre_vertical_stiffness", "N m-1", 5e4, 2e6, "radial stiffness of one tyre"),
        _p("tyre_vertical_damping", "N s m-1", 0.0, 1e4, "radial damping of one tyre"),
        _p("spin_inertia_front", "kg m2", 0.1, 20.0, "spin inertia of a front wheel with its "
           "share of the driveline"),
        _p("spin_inertia_rear", "kg m2", 0.1, 20.0, "spin inertia of a rear wheel"),
        _p("rolling_resistance", "1", 0.0, 0.05, "rolling resistance coefficient (moment "
           "over Fz times loaded radius)"),
        _p("low_speed_damping_time", "s", 0.0, 0.1, "carcass damping time of the transient "
           "slip at standstill (faded out with speed)",
           "Pacejka (2012), Tyre and Vehicle Dynamics, sec. 7.2 (low-speed damping)"),
        _p("low_speed_damping_fade", "m s-1", 0.1, 20.0, "speed at which the low-speed "
           "carcass damping has faded out", "Pacejka (2012), sec. 7.2"),
    ),
    "driveline": (
        _p("front_drive_share", "1", 0.0, 1.0, "share of the drive torque on the front axle "
           "(1: front-wheel drive; each axle has an open differential)"),
        _p("max_axle_torque", "N m", 100.0, 2e4, "largest drive torque at the wheels (engine "
           "torque times the first-gear ratio times efficiency)"),
        _p("max_power", "W", 1e4, 1e6, "largest engine power"),
        _p("driveline_efficiency", "1", 0.5, 1.0, "share of the engine power reaching the "
           "wheels"),
    ),
    "brakes": (
        _p("max_brake_torque", "N m", 500.0, 5e4, "total brake torque of the four wheels at "
           "full pedal"),
        _p("brake_front_share", "1", 0.0, 1.0, "share of the brake torque on the front axle"),
    ),
    "environment": (
        _p("drag_area", "m2", 0.0, 10.0, "aerodynamic drag coefficient times frontal area"),
        _p("air_density", "kg m-3", 0.5, 1.5, "density of the air"),
        _p("gravity", "m s-2", 9.7, 9.9, "acceleration of gravity"),
    ),
}
PARAMETERS: dict[str, Parameter] = {p.name: p for ps in GROUPS.values() for p in ps}


@dataclass(frozen=True)
class VehicleParameters:
    """A validated vehicle: name, description and every declared value [SI]."""

    name: str
    values: Mapping[str, float]
    description: str = ""

    def __getitem__(self, name: str) -> float:
        return self.values[name]

    def replace(self, **changes: float) -> VehicleParameters:
        """A copy with values changed, validated again."""
        values = dict(self.values)
        for name, value in changes.items():
            if name not in PARAMETERS:
                raise InputError(f"unknown vehicle parameter '{name}'")
            values[name] = PARAMETERS[name].check(float(value), key=name)
        return VehicleParameters.from_values(self.name, values, self.description)

    @classmethod
    def from_values(cls, name: str, values: Mapping[str, float], description: str = "",
                    file: str | Path | None = None, data=None) -> VehicleParameters:
        """Build from flat values, checking the relations between them."""
        vehicle = cls(name, dict(values), description)
        for key, message, expected in relation_problems(vehicle.values):
            group = next(g for g, ps in GROUPS.items() if any(p.name == key for p in ps))
            line = key_line(data[group], key) if data is not None else None
            raise InputError(message, file=file, key=f"{group}.{key}", line=line,
                             expected=expected)
        return vehicle

    @classmethod
    def from_dict(cls, data: Mapping, *, file: str | Path | None = None) -> VehicleParameters:
        """Validate a mapping as read from a vehicle YAML file."""
        values = read_groups(data, GROUPS, file=file, extra=("name", "description"))
        name = read_text(data, "name", Path(file).stem if file else "vehicle", file=file)
        description = read_text(data, "description", "", file=file, what="a description")
        return cls.from_values(name, values, description, file, data)

    # ---- derived quantities ---------------------------------------------------------------
    @property
    def cg_to_rear_axle(self) -> float:
        """b [m]."""
        return self["wheelbase"] - self["cg_to_front_axle"]

    @property
    def sprung_mass(self) -> float:
        """Sprung mass [kg]."""
        return self["mass"] - 2.0 * (self["unsprung_mass_front"] + self["unsprung_mass_rear"])

    @property
    def sprung_cg_height(self) -> float:
        """Height of the sprung centre of gravity [m] (unsprung masses at the wheel centres)."""
        m_u = 2.0 * (self["unsprung_mass_front"] + self["unsprung_mass_rear"])
        return (self["mass"] * self["cg_height"] - m_u * self["loaded_radius"]) / self.sprung_mass

    @property
    def roll_axis_height(self) -> float:
        """Height of the roll axis under the centre of gravity [m]."""
        a, wb = self["cg_to_front_axle"], self["wheelbase"]
        hf, hr = self["roll_centre_height_front"], self["roll_centre_height_rear"]
        return hf + (hr - hf) * a / wb

    def bar_rate(self, axle: str) -> float:
        """Anti-roll bar rate [N/m] (force per metre of left-right travel difference)."""
        t = self[f"track_{axle}"]
        return (self[f"roll_stiffness_{axle}"] - 0.5 * self[f"wheel_rate_{axle}"] * t * t) / t**2

    def static_loads(self) -> np.ndarray:
        """Static tyre loads LF, RF, LR, RR [N] (left-right symmetric car)."""
        w = self["mass"] * self["gravity"]
        front = 0.5 * w * self.cg_to_rear_axle / self["wheelbase"]
        rear = 0.5 * w * self["cg_to_front_axle"] / self["wheelbase"]
        return np.array([front, front, rear, rear])


def relation_problems(values: Mapping[str, float]) -> list[tuple[str, str, str]]:
    """Relations between values that the bounds cannot express: (key, message, expected)."""
    found = []
    if values["cg_to_front_axle"] >= values["wheelbase"]:
        found.append(("cg_to_front_axle", "the centre of gravity is not between the axles",
                      f"< wheelbase = {values['wheelbase']} m"))
    for axle in ("front", "rear"):
        t = values[f"track_{axle}"]
        springs = 0.5 * values[f"wheel_rate_{axle}"] * t * t
        if values[f"roll_stiffness_{axle}"] < springs:
            found.append((f"roll_stiffness_{axle}",
                          f"{values[f'roll_stiffness_{axle}']:g} N m/rad is less than the "
                          f"springs alone give ({springs:.4g} N m/rad)",
                          f">= wheel_rate * track**2 / 2 = {springs:.4g} N m/rad"))
    m_u = 2.0 * (values["unsprung_mass_front"] + values["unsprung_mass_rear"])
    if m_u >= 0.5 * values["mass"]:
        found.append(("unsprung_mass_front", "unsprung masses are half the car or more",
                      f"4 corners < {0.5 * values['mass']:g} kg"))
    if values["rolling_radius"] < values["loaded_radius"]:
        found.append(("rolling_radius", "rolling radius below the loaded radius",
                      f">= loaded_radius = {values['loaded_radius']} m"))
    return found


def load_vehicle(path: str | Path) -> VehicleParameters:
    """Read and validate a vehicle file.

    Raises
    ------
    InputError
        Naming the file, the key, its line and what was expected.
    """
    return VehicleParameters.from_dict(load_yaml(path), file=path)


def pack(vehicle: VehicleParameters) -> np.ndarray:
    """The float64 array of :mod:`vehicle.kernels` (``VP_*`` indices), derived values included."""
    # the kernel module is imported here: reading a scenario (`parrt check`) needs no numba
    from vehicle import kernels as vk

    v = vehicle
    vp = np.zeros(vk.N_VP)
    vp[vk.VP_M] = v["mass"]
    vp[vk.VP_MS] = v.sprung_mass
    vp[vk.VP_IXX] = v["roll_inertia"]
    vp[vk.VP_IYY] = v["pitch_inertia"]
    vp[vk.VP_IZZ] = v["yaw_inertia"]
    vp[vk.VP_A] = v["cg_to_front_axle"]
    vp[vk.VP_B] = v.cg_to_rear_axle
    vp[vk.VP_HS] = v.sprung_cg_height
    vp[vk.VP_TF] = v["track_front"]
    vp[vk.VP_TR] = v["track_rear"]
    vp[vk.VP_HRCF] = v["roll_centre_height_front"]
    vp[vk.VP_HRCR] = v["roll_centre_height_rear"]
    vp[vk.VP_KF] = v["wheel_rate_front"]
    vp[vk.VP_KR] = v["wheel_rate_rear"]
    vp[vk.VP_KBF] = v.bar_rate("front")
    vp[vk.VP_KBR] = v.bar_rate("rear")
    vp[vk.VP_CF] = v["damping_front"]
    vp[vk.VP_CR] = v["damping_rear"]
    vp[vk.VP_KT] = v["tyre_vertical_stiffness"]
    vp[vk.VP_CT] = v["tyre_vertical_damping"]
    vp[vk.VP_MUF] = v["unsprung_mass_front"]
    vp[vk.VP_MUR] = v["unsprung_mass_rear"]
    vp[vk.VP_RL] = v["loaded_radius"]
    vp[vk.VP_RE] = v["rolling_radius"]
    vp[vk.VP_IWF] = v["spin_inertia_front"]
    vp[vk.VP_IWR] = v["spin_inertia_rear"]
    vp[vk.VP_CAMF] = v["camber_front"]
    vp[vk.VP_CAMR] = v["camber_rear"]
    vp[vk.VP_CGF] = v["camber_gain_front"]
    vp[vk.VP_CGR] = v["camber_gain_rear"]
    vp[vk.VP_TOEF] = v["toe_front"]
    vp[vk.VP_TOER] = v["toe_rear"]
    vp[vk.VP_TGF] = v["toe_gain_front"]
    vp[vk.VP_TGR] = v["toe_gain_rear"]
    vp[vk.VP_TMAX] = v["max_axle_torque"]
    vp[vk.VP_PMAX] = v["max_power"] * v["driveline_efficiency"]
    vp[vk.VP_DRIVEF] = v["front_drive_share"]
    vp[vk.VP_TBMAX] = v["max_brake_torque"]
    vp[vk.VP_BFRONT] = v["brake_front_share"]
    vp[vk.VP_CDA] = v["drag_area"]
    vp[vk.VP_RHO] = v["air_density"]
    vp[vk.VP_FR] = v["rolling_resistance"]
    vp[vk.VP_G] = v["gravity"]
    vp[vk.VP_TAULOW] = v["low_speed_damping_time"]
    vp[vk.VP_VLOW] = v["low_speed_damping_fade"]
    vp[vk.VP_HRA] = v.roll_axis_height
    loads = v.static_loads()
    m_u = np.array([v["unsprung_mass_front"]] * 2 + [v["unsprung_mass_rear"]] * 2)
    vp[vk.VP_FZ0:vk.VP_FZ0 + 4] = loads
    vp[vk.VP_F0:vk.VP_F0 + 4] = loads - m_u * v["gravity"]
    # the effects of vehicle.effects start neutral (zero but for the two factors)
    vp[vk.VP_RELAX] = 1.0
    vp[vk.VP_MU] = 1.0
    return vp
