"""Effects beyond the nominal car: physics a vehicle file leaves out, switched on by name.

Each effect is a registered entry with declared parameters (unit, bounds, source), a one-sentence
statement of its physics, the recorded channels it moves, and whether it acts on the whole run
or on chosen sections of the road. Switched on, an effect writes its coefficients into the packed
vehicle (``kernels.VP_*`` effect slots) or the road table (``kernels.R_*``); every slot is
neutral by default, so a run without effects is the nominal car to the last bit.

They serve two purposes: a scenario switch (a drive with downforce, a banked section) and the
catalogue of hypotheses :mod:`diagnose` fits against recordings.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from toolbox.inputs import InputError
from toolbox.parameter import Parameter
from toolbox.registry import Registry
from vehicle import slots as vk

WHEELS = ("LF", "RF", "LR", "RR")

_GILLESPIE = "Gillespie (1992), Fundamentals of Vehicle Dynamics, SAE"
_PACEJKA = "Pacejka (2012), Tyre and Vehicle Dynamics, 3rd ed."


@dataclass(frozen=True)
class Effect:
    """One effect of the catalogue (see the module docstring).

    Attributes
    ----------
    name : str
        Registry name.
    physics : str
        The physics it adds, in one sentence.
    source : str
        Where the physics and its parameter ranges come from.
    parameters : tuple of Parameter
        Its continuous parameters with their bounds.
    neutral : dict
        The parameter values at which it does nothing.
    local : bool
        Acts on chosen sections of the road (grade, bank, friction) rather than the whole run.
    options : tuple of str
        A discrete choice the effect needs besides its parameters (the wheel of a misaligned
        toe), empty if none.
    shows_in : tuple of str
        Recorded channels (diagnose.channels names) it should move.
    probe : dict
        A typical value of each parameter, inside its realistic range (where a diagnosis
        first looks).
    apply : callable
        ``apply(vp, road, values, sections, option)`` writes the effect into a packed vehicle
        and road table, in place.
    """

    name: str
    physics: str
    source: str
    parameters: tuple[Parameter, ...]
    neutral: dict
    local: bool
    options: tuple[str, ...]
    shows_in: tuple[str, ...]
    apply: Callable[..., None] = field(repr=False)
    probe: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "__doc__", self.physics)

    def parameter(self, name: str) -> Parameter:
        """The declared parameter ``name``."""
        for p in self.parameters:
            if p.name == name:
                return p
        raise KeyError(name)


EFFECTS: Registry[Effect] = Registry("effect")


@dataclass(frozen=True)
class AppliedEffect:
    """An effect switched on: its values, the sections it acts on and its option.

    Attributes
    ----------
    name : str
        Registry name.
    values : dict
        Parameter values [declared units].
    sections : tuple of int
        Path section indices a local effect acts on (ignored by global effects).
    option : str
        The discrete choice (a wheel name) where the effect has one.
    """

    name: str
    values: dict
    sections: tuple[int, ...] = ()
    option: str = ""

    @property
    def effect(self) -> Effect:
        """The registered effect."""
        return EFFECTS.get(self.name)

    def describe(self) -> str:
        """Values in words, e.g. ``grade = 0.04 rad on sections 2, 3``."""
        e = self.effect
        parts = []
        for k, v in self.values.items():
            unit = e.parameter(k).unit
            parts.append(f"{k} = {v:.4g}" + ("" if unit == "1" else f" {unit}"))
        text = ", ".join(parts)
        if self.option:
            text += f" on wheel {self.option}"
        if e.local and self.sections:
            text += " on road cell" + ("s " if len(self.sections) > 1 else " ") \
                + f"{min(self.sections)}-{max(self.sections)}"
        return text


def _register(name: str, physics: str, source: str, parameters: Sequence[Parameter],
              neutral: Mapping[str, float], *, shows_in: Sequence[str], probe: Mapping,
              local: bool = False, options: Sequence[str] = ()
              ) -> Callable[[Callable[..., None]], Callable[..., None]]:
    def wrap(apply: Callable[..., None]) -> Callable[..., None]:
        EFFECTS.register(name)(Effect(name, physics, source, tuple(parameters), dict(neutral),
                                      local, tuple(options), tuple(shows_in), apply,
                                      dict(probe)))
        return apply
    return wrap


def _none(vp: np.ndarray, road: np.ndarray, values: Mapping[str, float],
          sections: Sequence[int], option: str) -> None:
    return None


EFFECTS.register("none")(Effect(
    "none", "Nothing beyond the nominal car.", "-", (), {}, False, (), (), _none, {}))


@_register("aero_downforce",
           "Aerodynamic downforce 0.5 rho v^2 (-C_L A) on each axle, pressed through the "
           "springs onto the tyres, which raises their load and grip with the square of speed.",
           "Katz (1995), Race Car Aerodynamics, ch. 1 and 6; -C_L A from 0 (saloon) to about "
           "4 m2 (single-seater)",
           (Parameter("lift_area_front", "m2", 0.0, 5.0, "downforce area -C_L A of the front "
                      "axle", "Katz (1995), ch. 6"),
            Parameter("lift_area_rear", "m2", 0.0, 5.0, "downforce area -C_L A of the rear "
                      "axle", "Katz (1995), ch. 6")),
           {"lift_area_front": 0.0, "lift_area_rear": 0.0},
           shows_in=("Fz", "ay", "yaw_rate", "ax", "pedal_force", "vx"),
           probe={"lift_area_front": 0.8, "lift_area_rear": 1.2})
def _downforce(vp, road, values, sections, option):
    vp[vk.VP_LIFT_F] = values["lift_area_front"]
    vp[vk.VP_LIFT_R] = values["lift_area_rear"]


@_register("road_grade",
           "A climbing or falling road: gravity's component g sin(grade) along the path, which "
           "the engine or brakes work against, so the accelerometer reads g sin(grade) more "
           "than the speed's rate of change.",
           _GILLESPIE + ", ch. 2 (grade resistance); public roads up to about 0.12 rad",
           (Parameter("grade", "rad", -0.2, 0.2, "road grade, uphill positive", _GILLESPIE),),
           {"grade": 0.0}, shows_in=("pedal_force", "ax", "vx"), local=True,
           probe={"grade": 0.04})
def _grade(vp, road, values, sections, option):
    road[list(sections), vk.R_GRADE] = values["grade"]


@_register("road_bank",
           "A road tilted across the path (bank or crossfall): gravity's component g sin(bank) "
           "sideways, which the tyres need not provide in a turn banked into it, so the "
           "accelerometer reads less than the turn's v^2/R.",
           _GILLESPIE + ", ch. 6 (banked turns); crossfall 0.02-0.05 rad, banked curves to "
           "0.3 rad",
           (Parameter("bank", "rad", -0.3, 0.3, "bank angle, positive when the road falls to "
                      "the car's left", _GILLESPIE),),
           {"bank": 0.0}, shows_in=("ay", "yaw_rate", "steer", "vy"), local=True,
           probe={"bank": 0.05})
def _bank(vp, road, values, sections, option):
    road[list(sections), vk.R_BANK] = values["bank"]


@_register("road_friction",
           "A road whose grip differs from the one the tyre table was measured on: the force "
           "curves scaled in peak by a friction factor with their slip stiffness kept (similarity "
           "method), felt where the tyres work near their limit.",
           _PACEJKA + ", sec. 4.3.2 (similarity method); wet asphalt about 0.6-0.8 of dry",
           (Parameter("friction_factor", "1", 0.2, 1.5, "peak friction of the road against "
                      "the table's", _PACEJKA),),
           {"friction_factor": 1.0}, shows_in=("ay", "yaw_rate", "vy", "steer", "ax"),
           local=True, probe={"friction_factor": 0.7})
def _friction(vp, road, values, sections, option):
    road[list(sections), vk.R_MU] = values["friction_factor"]


@_register("rolling_resistance_speed",
           "Rolling resistance rising with speed, f_r (1 + k v), from the faster hysteresis "
           "cycles of the rolling tyre.",
           _GILLESPIE + ", ch. 4: f_r = 0.01 (1 + V / 160 km/h) for car tyres, k about 0.02 s/m",
           (Parameter("speed_coefficient", "s m-1", 0.0, 0.08, "relative rise of the rolling "
                      "resistance per m/s", _GILLESPIE),),
           {"speed_coefficient": 0.0}, shows_in=("pedal_force", "ax", "vx"),
           probe={"speed_coefficient": 0.02})
def _rolling(vp, road, values, sections, option):
    vp[vk.VP_RR_SPEED] = values["speed_coefficient"]


@_register("toe_misalignment",
           "One wheel's toe set off from the others (a bent track rod or a poor alignment), "
           "which makes the car pull to one side and the driver hold a steady counter-steer.",
           "Gillespie (1992), ch. 8 (toe); alignment tolerance about +-0.002 rad, a knocked "
           "wheel 0.01 rad",
           (Parameter("toe_offset", "rad", -0.02, 0.02, "toe-in added to one wheel",
                      _GILLESPIE),),
           {"toe_offset": 0.0}, shows_in=("yaw_rate", "ay", "vy", "steer", "Fy"),
           options=WHEELS, probe={"toe_offset": 0.003})
def _toe(vp, road, values, sections, option):
    vp[vk.VP_TOE0 + WHEELS.index(option)] = values["toe_offset"]


@_register("steer_compliance",
           "Compliance of the steering system: the front tyres' lateral force turns the road "
           "wheels back against the driver's steer, so the car needs more steer per lateral "
           "acceleration (compliance understeer).",
           _GILLESPIE + ", ch. 8 (steering system compliance); 0.2-1 deg per kN",
           (Parameter("compliance", "rad N-1", 0.0, 3e-5, "road-wheel steer lost per newton of "
                      "front lateral force", _GILLESPIE),),
           {"compliance": 0.0}, shows_in=("yaw_rate", "ay", "steer"),
           probe={"compliance": 8e-6})
def _compliance(vp, road, values, sections, option):
    vp[vk.VP_STEER_COMP] = values["compliance"]


@_register("carcass_lag",
           "A carcass that builds its forces over more (or less) rolled distance than the "
           "table's relaxation lengths (pressure, wear, temperature), which changes how the car "
           "answers a quick steer.",
           _PACEJKA + ", ch. 7 (relaxation length); lengths vary about 0.5-2 times with "
           "pressure and load",
           (Parameter("relaxation_factor", "1", 0.25, 4.0, "factor on the table's lateral and "
                      "longitudinal relaxation lengths", _PACEJKA),),
           {"relaxation_factor": 1.0}, shows_in=("yaw_rate", "ay", "steer", "vy"),
           probe={"relaxation_factor": 2.0})
def _lag(vp, road, values, sections, option):
    vp[vk.VP_RELAX] = values["relaxation_factor"]


@_register("tyre_growth",
           "Centrifugal growth of the tread band: the effective rolling radius rises with the "
           "square of speed, so the wheels spin slower than the nominal radius says.",
           _PACEJKA + ", sec. 9.2 (effective rolling radius); about 1 % at 200 km/h for a car "
           "tyre, several per cent for racing tyres",
           (Parameter("growth", "s2 m-2", 0.0, 3e-5, "relative growth of the rolling radius "
                      "per squared speed", _PACEJKA),),
           {"growth": 0.0}, shows_in=("wheel_speed",), probe={"growth": 1e-5})
def _growth(vp, road, values, sections, option):
    vp[vk.VP_GROWTH] = values["growth"]


def neutral_road(n_sections: int) -> np.ndarray:
    """A level road of the table's grip: ``(n_sections, kernels.N_ROAD)``."""
    road = np.zeros((max(int(n_sections), 1), vk.N_ROAD))
    road[:, vk.R_MU] = 1.0
    return road


def check_applied(applied: AppliedEffect, n_sections: int, *, file: str | None = None,
                  key: str = "effects") -> None:
    """Raise :class:`InputError` for an unknown effect, value out of bounds or bad section."""
    effect = EFFECTS.get(applied.name, file=file, key=key)
    names = {p.name for p in effect.parameters}
    for name, value in applied.values.items():
        if name not in names:
            raise InputError(f"effect {applied.name} has no parameter '{name}'", file=file,
                             key=f"{key}.{applied.name}.{name}",
                             expected="one of " + ", ".join(sorted(names)))
        effect.parameter(name).check(float(value), file=file, key=f"{key}.{applied.name}.{name}")
    missing = names - set(applied.values)
    if missing:
        raise InputError(f"effect {applied.name} needs {', '.join(sorted(missing))}",
                         file=file, key=f"{key}.{applied.name}")
    if effect.options and applied.option not in effect.options:
        raise InputError(f"effect {applied.name} needs one of {', '.join(effect.options)}",
                         file=file, key=f"{key}.{applied.name}.wheel")
    bad = [s for s in applied.sections if not 0 <= s < n_sections]
    if effect.local and (bad or not applied.sections):
        raise InputError(f"effect {applied.name} acts on sections of the road: "
                         f"{'none given' if not bad else f'no section {bad[0]}'}", file=file,
                         key=f"{key}.{applied.name}.sections",
                         expected=f"section indices 0..{n_sections - 1}")


def packed(vp: np.ndarray, n_sections: int, effects: Sequence[AppliedEffect] = ()
           ) -> tuple[np.ndarray, np.ndarray]:
    """A copy of packed vehicle ``vp`` and a road table with ``effects`` written in.

    Parameters
    ----------
    vp : numpy.ndarray
        Packed vehicle (:func:`vehicle.parameters.pack`).
    n_sections : int
        Sections of the path the road table covers.
    effects : sequence of AppliedEffect
        The effects switched on; checked first.
    """
    out = vp.copy()
    road = neutral_road(n_sections)
    for applied in effects:
        check_applied(applied, n_sections)
        applied.effect.apply(out, road, applied.values, applied.sections, applied.option)
    return out, road
