"""The floor a correct model leaves in a replay: a parametric bootstrap.

Even the right model does not replay noisy inputs exactly: the recorded steer and pedals carry
their noise into what it computes, and the speed correction reacts to the speed's. So that a
mismatch is judged against what a correct model would leave, the calibrated car's own replay
is logged as the recording was (same channels, rate and noise, estimated from the recording)
and replayed again on the same car; its held-out residual energy per series is the floor.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from diagnose.compare import Comparison, noise_level, prepare
from diagnose.hypotheses import Evaluator, heldout_energy
from diagnose.recording import Recording
from diagnose.replay import Car, refine_speed_target, replay_path
from diagnose.synthetic import log
from vehicle.simulation import DriveRun


def replay_floor(rec: Recording, comp: Comparison, result: DriveRun, car: Car, *,
                 seed: int = 0) -> np.ndarray:
    """The held-out residual energy per series a correct model would leave: the calibrated
    car's own run logged as the recording was (same channels, rate and noise, estimated from
    the recording), replayed on the same car (a parametric bootstrap of the replay's floor).

    Parameters
    ----------
    rec, comp
        The recording and its comparison (noise per series).
    result
        The calibrated car's replay of ``rec`` (a :class:`vehicle.simulation.DriveRun`).
    car
        The calibrated car.
    """
    logged = [c for c in ("position_x", "position_y", "vx", "vy", "ax", "ay", "yaw_rate",
                          "steer", "throttle", "brake", "wheel_speed") if rec.has(c)]
    sigma = {}
    for name in logged:
        if name in comp.keys:
            sigma[name] = float(comp.noise[comp.column(name)])
        elif any(k.startswith(name + "[") for k in comp.keys):
            sigma[name] = float(np.mean([comp.noise[j] for j, k in enumerate(comp.keys)
                                         if k.startswith(name + "[")]))
        elif name.startswith("position"):
            sigma[name] = 0.05
        else:
            sigma[name] = noise_level(np.asarray(rec.channel(name), dtype=float))
    step = float(np.median(np.diff(comp.time)))
    ds = log(result, np.random.default_rng(seed), noise=0.0, rate=1.0 / step,
             channels=logged, sigma=sigma, start=float(result.record[0, 0]))
    twin = Recording(ds, source=f"replay floor of {rec.source}")
    replay = refine_speed_target(twin, replay_path(twin), car)
    twin_comp = prepare(twin, replay, comp.channels, car.vehicle)
    if twin_comp.keys == comp.keys:
        twin_comp = replace(twin_comp, noise=comp.noise)
    ev = Evaluator(replay, twin_comp, car)
    res = ev.residual()
    if res is None or twin_comp.keys != comp.keys:
        return np.ones(len(comp.keys))
    return np.nan_to_num(heldout_energy(twin_comp, res), nan=1.0)
