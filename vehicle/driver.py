"""Driver and run settings: declared parameters, read from the scenario, packed for the kernel.

The driver (:func:`vehicle.kernels.driver`) steers on a preview point (a pure-pursuit arc from
the centre of gravity through the path point ``preview_distance + preview_time * u`` ahead,
adding ``handling_knowledge`` times the car's steady understeer steer at the arc's lateral
acceleration, with the path's own curvature ``curvature_preview_time`` ahead as feedforward
and a yaw-rate damping term) and works
throttle and brake on the speed target (feedforward of the target acceleration plus PI on the
speed error, through a first-order actuator lag). Every value is given in the scenario.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from toolbox.parameter import Parameter
from vehicle.schema import read_group

_SRC = "driver model of seed 002, section 6.1 (steer on the path, throttle/brake on speed)"
_PP = "pure-pursuit preview steering (Coulter 1992, CMU-RI-TR-92-01)"

DRIVER_PARAMETERS: tuple[Parameter, ...] = (
    Parameter("preview_time", "s", 0.0, 3.0, "look-ahead time of the steering preview point",
              _PP),
    Parameter("preview_distance", "m", 0.5, 50.0, "look-ahead distance at standstill", _PP),
    Parameter("handling_knowledge", "1", 0.0, 1.5, "share of the car's steady understeer "
              "steer (its handling curve) the driver anticipates; 0 steers on geometry only",
              _SRC),
    Parameter("path_integral_gain", "rad m-1 s-1", 0.0, 1.0, "integral gain of the steering "
              "on the path offset (takes out what the understeer estimate misses)", _SRC),
    Parameter("yaw_damping", "s", 0.0, 1.0, "steer per yaw-rate shortfall against the arc "
              "the driver aims on (damps the yaw overshoot when a curve begins)", _SRC),
    Parameter("curvature_preview_time", "s", 0.0, 2.0, "look-ahead time of the path "
              "curvature the driver steers for; 0 steers on the pursuit arc alone", _SRC),
    Parameter("steering_lag", "s", 0.005, 1.0, "first-order lag of the steering", _SRC),
    Parameter("max_steer", "rad", 0.05, 0.8, "largest road-wheel steer angle", _SRC),
    Parameter("speed_gain", "s-1", 0.0, 20.0, "proportional gain on the speed error "
              "(acceleration per speed error)", _SRC),
    Parameter("speed_integral_gain", "s-2", 0.0, 20.0, "integral gain on the speed error",
              _SRC),
    Parameter("longitudinal_lag", "s", 0.005, 1.0, "first-order lag of throttle and brake",
              _SRC),
    Parameter("speed_preview_time", "s", 0.0, 2.0, "look-ahead time of the speed target "
              "(anticipates the actuator lag)", _SRC),
    Parameter("path_error_limit", "m", 0.1, 20.0, "the run stops when the centre of gravity "
              "is further than this from the path", _SRC),
    Parameter("planning_margin", "1", 0.5, 1.0, "share of the car's quasi-static capability "
              "the driver plans on where the track's target asks for more", _SRC),
    Parameter("hold_brake", "1", 0.0, 1.0, "brake pedal share held once stopped at the end",
              _SRC),
)

SIMULATION_PARAMETERS: tuple[Parameter, ...] = (
    Parameter("time_step", "s", 1e-5, 5e-3, "fixed integration step", "docs/vehicle.md"),
    Parameter("output_step", "s", 1e-5, 1.0, "interval of the recorded history (a multiple "
              "of time_step)", "docs/vehicle.md"),
    Parameter("hold_time", "s", 0.0, 60.0, "time held at rest after stopping at the end",
              "docs/vehicle.md"),
    Parameter("time_margin", "1", 1.0, 10.0, "the run stops when the time exceeds this factor "
              "times the nominal lap time plus the hold time", "docs/vehicle.md"),
)


@dataclass(frozen=True)
class DriverParameters:
    """Validated driver values [SI]."""

    values: Mapping[str, float]

    def __getitem__(self, name: str) -> float:
        return self.values[name]

    @classmethod
    def from_dict(cls, data: Mapping, *, file: str | Path | None = None,
                  section: str = "driver.") -> DriverParameters:
        """Validate the scenario's ``driver`` mapping."""
        return cls(read_group(data, DRIVER_PARAMETERS, file=file, section=section))

    def replace(self, **changes: float) -> DriverParameters:
        """A copy with values changed (checked against the bounds)."""
        values = dict(self.values)
        by_name = {p.name: p for p in DRIVER_PARAMETERS}
        for name, value in changes.items():
            values[name] = by_name[name].check(float(value), key=name)
        return DriverParameters(values)

    def pack(self) -> np.ndarray:
        """The float64 array of :mod:`vehicle.kernels` (``DP_*`` indices)."""
        # the kernel module is imported here: reading a scenario (`parrt check`) needs no numba
        from vehicle import kernels as vk

        dp = np.zeros(vk.N_DP)
        dp[vk.DP_PREVIEW_TIME] = self["preview_time"]
        dp[vk.DP_PREVIEW_MIN] = self["preview_distance"]
        dp[vk.DP_HANDLING] = self["handling_knowledge"]
        dp[vk.DP_STEER_LAG] = self["steering_lag"]
        dp[vk.DP_SPEED_GAIN] = self["speed_gain"]
        dp[vk.DP_SPEED_INT_GAIN] = self["speed_integral_gain"]
        dp[vk.DP_LONG_LAG] = self["longitudinal_lag"]
        dp[vk.DP_SPEED_PREVIEW] = self["speed_preview_time"]
        dp[vk.DP_PATH_LIMIT] = self["path_error_limit"]
        dp[vk.DP_MAX_STEER] = self["max_steer"]
        dp[vk.DP_HOLD_BRAKE] = self["hold_brake"]
        dp[vk.DP_PATH_INT_GAIN] = self["path_integral_gain"]
        dp[vk.DP_YAW_DAMPING] = self["yaw_damping"]
        dp[vk.DP_FF_TIME] = self["curvature_preview_time"]
        return dp


@dataclass(frozen=True)
class SimulationSettings:
    """Validated run settings [SI]."""

    values: Mapping[str, float]

    def __getitem__(self, name: str) -> float:
        return self.values[name]

    @classmethod
    def from_dict(cls, data: Mapping, *, file: str | Path | None = None,
                  section: str = "simulation.") -> SimulationSettings:
        """Validate the scenario's ``simulation`` mapping."""
        values = read_group(data, SIMULATION_PARAMETERS, file=file, section=section)
        ratio = values["output_step"] / values["time_step"]
        if ratio < 1.0 - 1e-9 or abs(ratio - round(ratio)) > 1e-6:
            from toolbox.inputs import InputError, key_line

            raise InputError(f"output_step {values['output_step']:g} s is not a whole multiple "
                             f"of time_step {values['time_step']:g} s", file=file,
                             key=section + "output_step", line=key_line(data, "output_step"),
                             expected="output_step = n * time_step, n >= 1")
        return cls(values)

    @property
    def every(self) -> int:
        """Steps between recorded rows."""
        return max(1, int(round(self["output_step"] / self["time_step"])))
