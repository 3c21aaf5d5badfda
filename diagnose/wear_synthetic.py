"""Synthetic wear measurements with a concealed hypothesis, and how well the wear diagnosis
names it: a benchmark of :func:`diagnose.wear.diagnose_wear` on its own.

An analytic wear law over (ax, ay, v) stands for the model; drive cycles are sine
manoeuvres of random speed and severity. The measured wear of each wheel and cycle is the law
integrated over the cycle, times an abrasion factor (log-uniform 0.5-2, the calibration),
times one concealed hypothesis at a value from a realistic range (or none, one case in
four; or, one case in eight, an effect outside the catalogue: both left wheels worn more),
times lognormal noise. The diagnosis sees the measured and predicted wear, the cycles'
severity, speed and (in half the cases) surface labels; it is told the noise level.

    python -m diagnose.wear_synthetic --n 200 --seed 1 --noise 0.05

prints ``RESULT top1=<a> null_false_alarm=<b> unexplained_called_unexplained=<c>
heldout_error_reduction=<d> param_error=<e>``.
"""

from __future__ import annotations

import argparse
from collections import Counter

import numpy as np

from diagnose.wear import diagnose_wear, measurement_noise
from diagnose.wear_hypotheses import WearData

WHEELS = ("LF", "RF", "LR", "RR")
SCALE = {"LF": 2.0e-8, "RF": 2.0e-8, "LR": 1.2e-8, "RR": 1.2e-8}  # kg/m
SIDE = {"LF": 1.0, "RF": -1.0, "LR": 1.0, "RR": -1.0}
A0, V0 = 2.0, 40.0


def law(wheel: str, ax, ay, v):
    """The stand-in model's wear per unit length [kg m-1] of ``wheel`` at (ax, ay, v):
    ``C_w (0.3 + ((1 + s_w / 4) ay)^2 / a0^2 + ax^2 / a0^2) (1 + v / v0)``."""
    ax, ay, v = (np.asarray(x, dtype=float) for x in (ax, ay, v))
    return SCALE[wheel] * (0.3 + ((ay + SIDE[wheel] * 0.25 * ay) ** 2 + ax ** 2) / A0 ** 2) \
        * (1.0 + v / V0)


def motion(speed: float, ax0: float, ay0: float, period: float, duration: float = 240.0,
           step: float = 0.5):
    """(time, v, ax, ay) of a cycle: speed held about ``speed``, sine accelerations."""
    t = np.arange(0.0, duration + step / 2, step)
    w = 2 * np.pi / period
    ax = ax0 * np.sin(0.5 * w * t)
    v = speed - ax0 / (0.5 * w) * np.cos(0.5 * w * t)  # dv/dt = ax
    ay = ay0 * np.sin(w * t)
    return t, v, ax, ay


def true_rate(cycle: tuple) -> np.ndarray:
    """The law integrated over a cycle's distance (trapezoids) [kg m-1], per wheel."""
    t, v, ax, ay = motion(*cycle)
    return np.array([np.trapezoid(law(w, ax, ay, v) * v, t) / np.trapezoid(v, t)
                     for w in WHEELS])


def severity(cycle: tuple) -> float:
    """Distance-weighted mean of hypot(ax, ay) over a cycle [m s-2]."""
    t, v, ax, ay = motion(*cycle)
    return float(np.trapezoid(np.hypot(ax, ay) * v, t) / np.trapezoid(v, t))


CONCEALED = ("none", "wheel_factor", "axle_share", "severity_exponent",
             "surface_abrasiveness", "outside")


def case(rng: np.random.Generator, noise: float, concealed: str | None = None):
    """One synthetic recording: ``(WearData, noise, truth)`` with ``truth`` the concealed
    name, its main value and (for a wheel) its wheel."""
    n = int(rng.integers(5, 11))
    cycles = [(float(rng.uniform(10, 33)), float(rng.uniform(0.1, 1.5)),
               float(rng.uniform(0.3, 3.3)), float(rng.uniform(12, 60))) for _ in range(n)]
    if concealed is None:
        draw = rng.uniform()
        concealed = "none" if draw < 0.25 else "outside" if draw < 0.375 else \
            str(rng.choice(CONCEALED[1:5]))
    predicted = np.stack([true_rate(c) for c in cycles])
    sev = np.array([severity(c) for c in cycles])
    labelled = concealed == "surface_abrasiveness" or rng.uniform() < 0.5
    surfaces = [str(rng.choice(["asphalt", "chip seal"])) for _ in cycles]
    surfaces[:2] = ["asphalt", "chip seal"]
    factor = np.ones_like(predicted)
    truth: dict = {"name": concealed}
    big = rng.uniform() < 0.5
    if concealed == "wheel_factor":
        wheel = int(rng.integers(4))
        value = rng.uniform(1.3, 1.7) if big else rng.uniform(0.6, 0.8)
        factor[:, wheel] = value
        truth.update(value=value, wheel=WHEELS[wheel])
    elif concealed == "axle_share":
        value = rng.uniform(1.3, 1.7) if big else 1.0 / rng.uniform(1.3, 1.7)
        factor[:, :2] = value
        truth.update(value=value)
    elif concealed == "severity_exponent":
        value = rng.uniform(0.5, 1.0) * (1 if big else -1)
        centre = np.exp(np.mean(np.log(sev)))
        factor *= ((sev / centre) ** value)[:, None]
        truth.update(value=value)
    elif concealed == "surface_abrasiveness":
        value = rng.uniform(1.3, 2.0)
        factor[np.array(surfaces) == "chip seal"] = value
        truth.update(value=value)
    elif concealed == "outside":
        factor[:, [0, 2]] = rng.uniform(1.3, 1.6)
    abrasion = float(np.exp(rng.uniform(np.log(0.5), np.log(2.0))))
    measured = predicted * abrasion * factor * np.exp(rng.normal(0.0, noise, predicted.shape))
    distance = 3e6
    n_ = measurement_noise(measured * distance, tuple(str(c) for c in cycles), measured,
                           relative=noise, resolution=0.0)
    data = WearData(tuple(f"c{i}" for i in range(n)), WHEELS, measured, predicted, n_.sigma,
                    sev, np.array([c[0] for c in cycles]),
                    tuple(surfaces) if labelled else None)
    return data, n_, truth


def _main_value(d) -> float | None:
    values = [v["value"] for v in d.parameters.values()]
    return values[0] if values else None


def run(n: int, seed: int, noise: float) -> dict:
    """Diagnose ``n`` synthetic cases; the scores and the confusion counts."""
    rng = np.random.default_rng(seed)
    confusion: Counter = Counter()
    correct, nulls, alarms, outside, caught, reductions, errors = 0, 0, 0, 0, 0, [], []
    for _ in range(n):
        data, noise_, truth = case(rng, noise)
        d = diagnose_wear(data, noise_)
        named = d.mechanism or ("none" if d.outcome == "consistent" else "unexplained")
        confusion[(truth["name"], named)] += 1
        if truth["name"] == "outside":
            outside += 1
            caught += named == "unexplained"
            continue
        if truth["name"] == "none":
            nulls += 1
            alarms += named != "none"
            correct += named == "none"
            continue
        if named == truth["name"] and (truth.get("wheel") is None
                                       or d.parameters and next(iter(d.parameters.values()))
                                       ["wheel"] == truth["wheel"]):
            correct += 1
            reductions.append(1.0 - d.heldout_error_after / d.heldout_error_before)
            errors.append(abs(_main_value(d) - truth["value"]) / abs(truth["value"]))
    named_cases = n - outside
    return {"top1": correct / max(named_cases, 1), "null_false_alarm": alarms / max(nulls, 1),
            "unexplained_called_unexplained": caught / max(outside, 1),
            "heldout_error_reduction": float(np.median(reductions)) if reductions else 0.0,
            "param_error": float(np.median(errors)) if errors else float("nan"),
            "confusion": confusion}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=int, default=200)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--noise", type=float, default=0.05)
    args = parser.parse_args(argv)
    scores = run(args.n, args.seed, args.noise)
    for (truth, named), count in sorted(scores.pop("confusion").items()):
        print(f"{truth:>22} -> {named:<22} {count}")
    print("RESULT " + " ".join(f"{k}={v:.3f}" for k, v in scores.items()))


if __name__ == "__main__":
    main()
