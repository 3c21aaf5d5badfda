"""What the replay's speed target leaves in a correct model's residual (docs/diagnose.md, Replay).

A generated handling route is driven by the default car with its calibration factors
perturbed, logged with sensor noise (no effect concealed), and replayed on that same car with
the speed target fused from the speed and the accelerometer (``diagnose.replay.FUSE_SPEED``;
its v r term left to the drifting term, or taken from the car's replay as the diagnosis does
after calibrating) and with the speed smoothed alone. Prints, for each, the target's RMS error
against the true speed and the held-out mean square of the compared series in noise units (1:
the noise alone), then the same replay with a noiseless speed channel (smoothed alone).

    python benchmarks/speed_target.py [--seed 5] [--noise 0.02]
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

SHOWN = ("vx", "ax", "ay", "yaw_rate", "pedal_force")


def replay_energies(result, car, noise: float, fuse: bool, clean_speed: bool,
                    true_speed, refined: bool) -> tuple[float, dict[str, float]]:
    """RMS error of the speed target [m/s] and held-out mean squares of one replay."""
    from diagnose import compare
    from diagnose import replay as replay_module
    from diagnose.diagnosis import INPUTS
    from diagnose.hypotheses import Evaluator, heldout_energy
    from diagnose.recording import Recording
    from diagnose.synthetic import LOGGED, log

    replay_module.FUSE_SPEED = fuse
    sigma = {"vx": 1e-9} if clean_speed else {}
    data = log(result, np.random.default_rng(11), noise=noise, delay=0.0, bias={"ax": 0.05},
               channels=list(LOGGED), sigma=sigma)
    recording = Recording(data, source="speed target study")
    replay = replay_module.replay_path(recording)
    if refined:
        replay = replay_module.refine_speed_target(recording, replay, car)
    error = float(np.sqrt(np.mean((replay.speed - true_speed[replay.first:replay.last]) ** 2)))
    channels = [c for c in replay_module.comparable(recording)
                if not (replay.mode == "inputs" and c in INPUTS)]
    comparison = compare.prepare(recording, replay, channels, car.vehicle)
    evaluator = Evaluator(replay, comparison, car)
    base = evaluator.residual()
    comparison = compare.with_replay_noise(comparison,
                                           comparison.recorded + base.values * comparison.noise)
    evaluator.comparison = comparison
    energy = heldout_energy(comparison, evaluator.residual())
    return error, {k: float(e) for k, e in zip(comparison.keys, energy, strict=True)
                   if k in SHOWN}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=5)
    parser.add_argument("--noise", type=float, default=0.02,
                        help="sensor noise, share of each channel's standard deviation")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    from benchmarks.concealed_effects import nominal_car
    from diagnose.calibration import apply
    from diagnose.recording import Recording
    from diagnose.synthetic import LOGGED, drive_track, log, random_track, true_factors

    rng = np.random.default_rng(args.seed)
    track = random_track(rng)
    car = apply(nominal_car(), true_factors(rng, 0.1))
    result = drive_track(car, track)
    truth = Recording(log(result, np.random.default_rng(1), noise=0.0, delay=0.0, bias={},
                          channels=list(LOGGED)), source="truth")
    true_speed = np.asarray(truth.channel("vx"))
    print(f"{track.name}, noise {args.noise:g}: held-out mean square of the correct car "
          "[noise units]")
    print(f"{'speed target':<34}{'RMS error [m/s]':>16}" + "".join(f"{k:>12}" for k in SHOWN))
    figures = {}
    for label, fuse, clean, refined in (
            ("speed smoothed alone", False, False, False),
            ("fused, v r left to the drift", True, False, False),
            ("fused, v r from the replay", True, False, True),
            ("noiseless speed channel", False, True, False)):
        error, energy = replay_energies(result, car, args.noise, fuse, clean, true_speed,
                                        refined)
        figures[label] = (error, energy)
        print(f"{label:<34}{error:>16.4f}" + "".join(f"{energy.get(k, np.nan):>12.1f}"
                                                      for k in SHOWN))
    smoothed, fused = figures["speed smoothed alone"], figures["fused, v r from the replay"]
    print(f"RESULT target_error_smoothed={smoothed[0]:.4f} target_error_fused={fused[0]:.4f} "
          f"ax_smoothed={smoothed[1]['ax']:.1f} ax_fused={fused[1]['ax']:.1f} "
          f"pedal_force_smoothed={smoothed[1]['pedal_force']:.1f} "
          f"pedal_force_fused={fused[1]['pedal_force']:.1f}")


if __name__ == "__main__":
    main()
