"""The channels a recording may hold, declared once: name, unit, dims, plausible range, sign.

Axes are ISO 8855 (x forward, y left, z up), in the vehicle axes for vehicle channels and in
each wheel's axes for wheel channels, with the forces those of the road on the tyre (as
everywhere in parrt). Wheels are labelled LF, RF, LR, RR. The plausible ranges are wide: they
catch a wrong unit or a broken sensor, not an unusual car; each carries its reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from diagnose.units import SI_UNIT
from toolbox.inputs import closest
from toolbox.registry import Registry

#: Wheel labels in schema order.
WHEELS: tuple[str, ...] = ("LF", "RF", "LR", "RR")
#: Maximum fraction of NaN samples a channel (or one wheel of it) may hold; above, an error.
MAX_NAN_FRACTION = 0.2

TIME = ("time",)
TIME_WHEEL = ("time", "wheel")


@dataclass(frozen=True)
class Channel:
    """One channel of the recording schema (a netCDF variable).

    Attributes
    ----------
    name : str
        Variable name in the netCDF file and key in a column map.
    quantity : str or None
        Key of :data:`diagnose.units.UNITS`; None for labels (strings).
    long_name : str
        CF ``long_name``.
    dims : tuple of str
        netCDF dimensions, in order.
    valid_range : tuple of float
        Plausible ``(low, high)`` in the SI unit, inclusive.
    range_reason : str
        Why a value outside the range is not a real measurement.
    sign : str
        Sign convention or meaning of the value.
    standard_name : str or None
        CF standard name where CF has one that matches the meaning and convention.
    """

    name: str
    quantity: str | None
    long_name: str
    dims: tuple[str, ...]
    valid_range: tuple[float, float]
    range_reason: str
    sign: str
    standard_name: str | None = None

    @property
    def unit(self) -> str:
        """SI unit of the channel (``""`` for labels)."""
        return SI_UNIT[self.quantity] if self.quantity else ""


CHANNELS: Registry[Channel] = Registry("channel")

_INF = math.inf
_LABEL = (-_INF, _INF)


_ORDER: list[str] = []


def _declare(*args: object, **kwargs: object) -> None:
    declared = Channel(*args, **kwargs)  # type: ignore[arg-type]
    CHANNELS.register(declared.name)(declared)
    _ORDER.append(declared.name)


# --- coordinates ----------------------------------------------------------------------------
_declare("time", "time", "elapsed time from the recording's origin", TIME, (-_INF, _INF),
         "any origin", "strictly increasing")
_declare("wheel", None, "wheel label", ("wheel",), _LABEL, "labels",
         "LF, RF, LR, RR (left front, right front, left rear, right rear)")
_declare("checkpoint", None, "checkpoint label", ("checkpoint",), _LABEL, "labels",
         "any label or number")
_declare("odometer", "length", "distance driven at the checkpoint", ("checkpoint",),
         (0.0, 1e9), "no vehicle's odometer passes a million km", "increasing with checkpoint")
_declare("y", "length", "lateral position on the tread from its centre", ("y",), (-0.5, 0.5),
         "no tread is 1 m wide", "wheel axes: positive towards the vehicle's left (ISO 8855 y)")
_declare("cycle", None, "drive cycle or route label", ("cycle",), _LABEL, "labels", "any text")
_declare("cycle_track", None, "track file driven in the cycle", ("cycle",), _LABEL, "labels",
         "file name, relative to the recording")
_declare("cycle_distance", "length", "distance driven over the cycle for this measurement",
         ("cycle",), (1.0, 1e9), "a cycle shorter than 1 m measures no wear", "positive")
_declare("cycle_surface", None, "road surface of the cycle", ("cycle",), _LABEL, "labels",
         "any text; cycles with the same label were driven on the same road surface")

# --- vehicle channels -----------------------------------------------------------------------
_declare("position_x", "length", "x position in a local earth-fixed frame", TIME, (-1e6, 1e6),
         "a frame wider than 1000 km is not local (use latitude, longitude)",
         "earth-fixed, horizontal, z up; origin and x direction as recorded")
_declare("position_y", "length", "y position in a local earth-fixed frame", TIME, (-1e6, 1e6),
         "a frame wider than 1000 km is not local (use latitude, longitude)",
         "earth-fixed, horizontal, 90 deg anticlockwise from x (seen from above)")
_declare("latitude", "latitude", "latitude", TIME, (-90.0, 90.0), "geodetic latitude",
         "positive north (WGS 84)", "latitude")
_declare("longitude", "longitude", "longitude", TIME, (-180.0, 360.0), "geodetic longitude",
         "positive east (WGS 84)", "longitude")
_declare("vx", "speed", "longitudinal velocity of the vehicle", TIME, (-20.0, 120.0),
         "reversing is slow; 120 m/s (432 km/h) is beyond any car (km/h read as m/s?)",
         "vehicle axes, positive forward")
_declare("vy", "speed", "lateral velocity of the vehicle", TIME, (-30.0, 30.0),
         "30 m/s sideways is beyond a spinning car", "vehicle axes, positive to the left")
_declare("ax", "acceleration", "longitudinal acceleration of the vehicle", TIME, (-60.0, 60.0),
         "about 6 g, beyond the braking of a downforce race car (about 5 g)",
         "vehicle axes, positive forward (braking negative)")
_declare("ay", "acceleration", "lateral acceleration of the vehicle", TIME, (-60.0, 60.0),
         "about 6 g, beyond the cornering of a downforce race car",
         "vehicle axes, positive to the left (left turn positive)")
_declare("yaw", "angle", "yaw (heading) angle", TIME, (-1e4, 1e4),
         "may be unwrapped over many laps; 1e4 rad is about 1600 turns",
         "anticlockwise from the earth-fixed x axis seen from above (about z up)")
_declare("yaw_rate", "angular_velocity", "yaw rate", TIME, (-6.0, 6.0),
         "about 340 deg/s, a spinning car", "about z up: positive turning left")
_declare("steer", "angle", "road-wheel steering angle", TIME, (-1.0, 1.0),
         "about 57 deg, beyond the full lock of road wheels (35-45 deg)",
         "mean of the front road wheels, positive to the left; derived from steer_hand "
         "when only that is recorded and the attribute steering_ratio is set")
_declare("steer_hand", "angle", "steering-wheel (hand-wheel) angle", TIME, (-20.0, 20.0),
         "about 3.2 turns each way, beyond any steering rack (about 1.5 turns)",
         "positive anticlockwise seen by the driver (steering left); "
         "steer = steer_hand / steering_ratio")
_declare("throttle", "fraction", "accelerator pedal travel", TIME, (-0.05, 1.05),
         "0 released, 1 fully pressed; a few percent beyond for sensor offset", "0 to 1")
_declare("brake", "fraction", "brake pedal travel", TIME, (-0.05, 1.05),
         "0 released, 1 fully pressed; a few percent beyond for sensor offset", "0 to 1")
_declare("brake_pressure", "pressure", "brake line pressure", TIME, (-1e5, 2.5e7),
         "race cars brake at up to about 200 bar; a small negative sensor offset is tolerated",
         "gauge pressure, positive braking")

# --- wheel channels (time x wheel) ----------------------------------------------------------
_declare("wheel_speed", "angular_velocity", "wheel angular speed", TIME_WHEEL,
         (-100.0, 700.0),
         "a 0.3 m wheel at 120 m/s turns at 400 rad/s; spin of a driven wheel adds margin",
         "spin about the wheel axis, positive rolling forward (km/h: use wheel_linear_speed)")
_declare("wheel_linear_speed", "speed", "wheel circumferential speed (omega times rolling "
         "radius)", TIME_WHEEL, (-30.0, 200.0),
         "a spinning wheel may run faster than the car, not 200 m/s",
         "positive rolling forward, as ABS sensors report it")
_declare("Fx", "force", "longitudinal tyre force", TIME_WHEEL, (-3e4, 3e4),
         "beyond a friction coefficient of 2 at 15 kN, the most a race car's wheel carries",
         "road on tyre, wheel axes, positive forward (driving)")
_declare("Fy", "force", "lateral tyre force", TIME_WHEEL, (-3e4, 3e4),
         "beyond a friction coefficient of 2 at 15 kN", "road on tyre, wheel axes, positive "
         "to the left")
_declare("Fz", "force", "vertical tyre force (wheel load)", TIME_WHEEL, (-1e3, 4e4),
         "a van or a downforce race car stays below 40 kN per wheel; a small negative "
         "offset of a lifted wheel is tolerated", "road on tyre, positive up (a load)")
_declare("Mz", "moment", "aligning moment", TIME_WHEEL, (-3e3, 3e3),
         "a pneumatic trail of at most 0.1 m times 30 kN",
         "road on tyre about z up; positive for a positive slip angle")
_declare("slip_angle", "angle", "tyre slip angle", TIME_WHEEL, (-math.pi / 2, math.pi / 2),
         "beyond 90 deg the wheel runs backwards along its heading",
         "from the wheel heading to the contact-centre velocity, positive anticlockwise; "
         "positive slip angle gives negative Fy")
_declare("slip_ratio", "fraction", "longitudinal slip ratio", TIME_WHEEL, (-1.05, 10.0),
         "-1 is a locked wheel; above 10 is a percentage read as a fraction",
         "(omega R_e - vx) / |vx|, positive driving")
_declare("camber", "angle", "inclination angle of the wheel to the road", TIME_WHEEL,
         (-0.35, 0.35), "about 20 deg, beyond any static camber plus roll",
         "ISO 8855 inclination about the wheel x axis: positive with the wheel top leaning "
         "to the right (-y); as parrt's hub histories")
_declare("tread_temperature", "temperature", "tread surface temperature", TIME_WHEEL,
         (230.0, 450.0), "-43 to 177 degC; rubber reverts above about 170 degC",
         "mean over the tread width")
_declare("inflation_pressure", "pressure", "tyre inflation pressure", TIME_WHEEL,
         (-2e4, 1.2e6), "gauge; truck tyres run at up to 9 bar (an absolute reading is 1 bar "
         "higher)", "gauge pressure (above atmospheric)")

# --- wear measurements ----------------------------------------------------------------------
_declare("tread_depth", "length", "remaining tread depth", ("checkpoint", "wheel", "y"),
         (0.0, 0.03), "new treads are 8-9 mm (cars) to 25 mm (trucks)",
         "depth of the tread left at odometer(checkpoint), across the width y")
_declare("mass_loss", "mass", "tread mass lost over the cycle", ("cycle", "wheel"),
         (-0.005, 10.0), "a tyre's whole tread weighs a few kg; weighing noise of a few grams "
         "may read slightly negative on a short cycle", "positive when mass is lost")
_declare("mass_loss_rate", "mass_per_length", "tread mass lost per distance over the cycle",
         ("cycle", "wheel"), (-1e-6, 1e-3),
         "racing tyres lose about 10 g/km; 1 kg/km is a unit error",
         "positive when mass is lost; mass_loss = mass_loss_rate * cycle_distance")

#: Coordinates: dimension labels and per-dimension auxiliary variables.
COORDINATES: tuple[str, ...] = ("time", "wheel", "checkpoint", "odometer", "y", "cycle",
                                "cycle_track", "cycle_distance", "cycle_surface")
#: Variables each dimension needs when it is used.
REQUIRED_FOR_DIM: dict[str, tuple[str, ...]] = {
    "time": ("time",), "wheel": ("wheel",), "checkpoint": ("odometer",), "y": ("y",),
    "cycle": ("cycle_track", "cycle_distance"),
}


def wheel_suggestions(label: str) -> list[str]:
    """Near-miss wheel labels; the front-first spelling (FL, RR as rear right, ...) first."""
    swapped = str(label).upper()[::-1]
    near = closest(str(label), WHEELS)
    return [swapped] + [w for w in near if w != swapped] if swapped in WHEELS else near


def spec(name: str, *, file: str | None = None, key: str | None = None,
         line: int | None = None) -> Channel:
    """The declaration of channel ``name``; an unknown name is an InputError with near misses."""
    return CHANNELS.get(name, file=file, key=key, line=line)


def all_channels() -> list[Channel]:
    """Every declared channel, in declaration order."""
    return [CHANNELS.get(name) for name in _ORDER]


def _number(value: float) -> str:
    if math.isinf(value):
        return "-" if value < 0 else "+"
    return f"{value:g}"


def schema_markdown() -> str:
    """The schema as Markdown tables (docs/recordings.md holds this text)."""
    groups = (("Coordinates", lambda c: c.name in COORDINATES),
              ("Vehicle channels (dims `time`)", lambda c: c.dims == TIME
               and c.name not in COORDINATES),
              ("Wheel channels (dims `time` x `wheel`)", lambda c: c.dims == TIME_WHEEL),
              ("Wear measurements", lambda c: c.dims[0] in ("checkpoint", "cycle")
               and c.name not in COORDINATES))
    lines: list[str] = []
    for title, member in groups:
        lines += [f"#### {title}", "",
                  "| channel | unit | dims | sign convention / meaning | plausible range | why |",
                  "|---|---|---|---|---|---|"]
        for c in all_channels():
            if not member(c):
                continue
            unit = f"`{c.unit}`" if c.quantity else "label"
            low, high = c.valid_range
            span = "" if c.quantity is None or math.isinf(low) and math.isinf(high) \
                else f"[{_number(low)}, {_number(high)}]"
            standard = f" (CF `{c.standard_name}`)" if c.standard_name else ""
            meaning = f"{c.long_name}{standard}: {c.sign}".replace("|", "\\|")
            lines.append(f"| `{c.name}` | {unit} | {' x '.join(c.dims)} | {meaning} | {span} | "
                         f"{c.range_reason if span else ''} |")
        lines.append("")
    return "\n".join(lines)
