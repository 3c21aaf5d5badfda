"""Proof of the diagnosis on recordings with a concealed effect (or none).

Each case: a generated handling route, the default car with its uncertain parameters perturbed
by up to +-10 % (so calibration is needed) and one effect of the catalogue switched on with a
value from its realistic range (or none); logged at 50 Hz with sensor noise, accelerometer and
gyro offsets and a delay of up to 20 ms (:mod:`diagnose.synthetic`). The recording is written
to a netCDF file and the diagnosis reads only that file; the truth stays in this process.

    python benchmarks/concealed_effects.py --n 40 --seed 1 --noise 0.02 [--workers 2]

Prints the confusion matrix, accuracy by effect size and
``RESULT top1= null_false_alarm= localisation= heldout_error_reduction= param_error=``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "vehicles" / "ideal_track_drive.yaml"


def nominal_car():
    """The default car on the reference tyre's table (characterised once, cached)."""
    from diagnose.replay import Car
    from scenarios.drive_command import load_drive_scenario

    drive = load_drive_scenario(SCENARIO, workers=1, track=False)
    return Car(drive.vehicle, drive.table_tyre, drive.driver, drive.settings, drive.name)


def _diagnose(path: str, always_fit: bool = False) -> dict:
    """In a worker: read the recording file and diagnose it (nothing else crosses over)."""
    import warnings

    from diagnose import load_netcdf
    from diagnose.diagnosis import diagnose

    warnings.simplefilter("ignore")
    rec = load_netcdf(path)
    start = time.perf_counter()
    d = diagnose(rec, nominal_car(), always_fit=always_fit)
    return {"path": path, "mechanism": d.mechanism, "outcome": d.outcome,
            "locations": [(loc.s0, loc.s1) for loc in d.locations],
            "parameters": d.parameters, "before": d.heldout_error_before,
            "after": d.heldout_error_after, "wall": time.perf_counter() - start,
            "length": d.replay.length,
            "evaluations": d.evaluations, "energies": d.energies, "fits": d.fits,
            "mismatching": d.mismatching, "ranking": d.ranking,
            "calibration": d.calibration.factors, "strained": d.strained}


def _overlap(found: list, spans: list, length: float, margin: float = 30.0) -> bool:
    """The located stretches overlap where the effect acts (within ``margin``), and, unless
    the effect acts over most of the route, they do not cover most of it (locating everything
    locates nothing)."""
    if not found or not spans:
        return False
    hit = any(min(b, d + margin) > max(a, c - margin) for a, b in found for c, d in spans)
    covered = sum(b - a for a, b in found)
    acts = sum(d - c for c, d in spans)
    return hit and (covered <= 0.6 * length or acts > 0.6 * length)


def _main_value(effect) -> float:
    """The one number a parameter error is measured on for each effect."""
    if effect.name == "aero_downforce":
        return effect.values["lift_area_front"] + effect.values["lift_area_rear"]
    return float(next(iter(effect.values.values())))


def _fitted_value(truth, parameters: dict) -> float | None:
    name = truth.name
    values = {k: v for k, v in parameters.items() if k.startswith(name + ".")}
    if not values:
        return None
    if name == "aero_downforce":
        return sum(v["value"] for v in values.values())
    return float(max(values.values(), key=lambda v: abs(v["value"]))["value"])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=40, help="recordings")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--noise", type=float, default=0.02,
                        help="sensor noise, share of each channel's standard deviation")
    parser.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    parser.add_argument("--dump", help="write every recording's diagnosis and truth to this "
                        "JSON-lines file (series energies, every fitted hypothesis)")
    parser.add_argument("--always-fit", action="store_true",
                        help="fit the hypotheses even where nothing mismatches (with --dump: "
                        "a study of the decision rule; the verdicts stay as they are)")
    parser.add_argument("--only", help="diagnose only the recordings whose concealed effect is "
                        "one of these (comma-separated names, 'none' for the nulls); the same "
                        "recordings are generated")
    args = parser.parse_args(argv)

    from diagnose.synthetic import generate
    from vehicle.effects import EFFECTS

    names = [None] + [n for n in EFFECTS.names() if n != "none"]
    car = nominal_car()
    rng = np.random.default_rng(args.seed)
    start = time.perf_counter()
    truths = {}
    with tempfile.TemporaryDirectory() as folder:
        effects = names[1:]
        for i in range(args.n):
            # one recording in four holds no effect: false alarms are counted on those
            effect = None if i % 4 == 3 else effects[(i - i // 4) % len(effects)]
            rec, truth = generate(car, rng, effect, noise=args.noise)
            path = str(Path(folder) / f"recording_{i:03d}.nc")
            rec.to_netcdf(path)
            truths[path] = truth
        generated = time.perf_counter() - start
        if args.only:
            wanted = set(args.only.split(","))
            truths = {p: t for p, t in truths.items()
                      if (t.effect.name if t.effect else "none") in wanted}
        with ProcessPoolExecutor(max_workers=args.workers) as pool:
            results = list(pool.map(_diagnose, sorted(truths),
                                    [args.always_fit] * len(truths)))
    wall = time.perf_counter() - start
    labels = ["none"] + names[1:]
    confusion = {t: {p: 0 for p in labels + ["unexplained"]} for t in labels}
    correct, nulls, false_alarms, localised, reductions, errors = 0, 0, 0, [], [], []
    seen: list[tuple[bool, bool]] = []  # (detectable at this noise, named)
    by_size: dict = {}
    dumped = []
    for r in results:
        truth = truths[r["path"]]
        true_name = truth.effect.name if truth.effect else "none"
        if args.dump:
            dumped.append(json.dumps({**r, "path": Path(r["path"]).stem, "truth": true_name,
                                   "truth_values": truth.effect.values if truth.effect else {},
                                   "size": truth.size, "spans": truth.spans,
                                   "factors": truth.factors}, default=float))
        said = r["mechanism"] or ("unexplained" if r["outcome"] == "unexplained" else "none")
        print(f"{Path(r['path']).stem}: concealed {true_name} "
              f"({truth.effect.describe() if truth.effect else '-'}, {truth.size}, acts on "
              f"{[(round(a), round(b)) for a, b in truth.spans]}); diagnosed {said} "
              f"{[(round(a), round(b)) for a, b in r['locations']]} error "
              f"{r['before']:.2f} -> {r['after']:.2f}; {r['wall']:.0f} s")
        confusion[true_name][said if said in confusion[true_name] else "unexplained"] += 1
        hit = said == true_name
        correct += hit
        if truth.effect is None:
            nulls += 1
            false_alarms += r["outcome"] != "consistent"
            continue
        by_size.setdefault(truth.size, []).append(hit)
        detectable = bool(truth.spans)
        seen.append((detectable, hit))
        if hit:
            localised.append(_overlap(r["locations"], truth.spans, r["length"]) if detectable
                             else not r["locations"])
            reductions.append(1.0 - r["after"] / r["before"] if r["before"] > 0 else 0.0)
            fitted = _fitted_value(truth.effect, r["parameters"])
            true_value = _main_value(truth.effect)
            if fitted is not None and true_value != 0.0:
                errors.append(abs(fitted - true_value) / abs(true_value))
    if args.dump:
        Path(args.dump).write_text("\n".join(dumped) + "\n")
    width = max(len(x) for x in labels + ["unexplained"])
    print(f"{args.n} recordings, noise {args.noise:g}, seed {args.seed}: generated in "
          f"{generated:.0f} s, whole run {wall:.0f} s on {args.workers} workers "
          f"(median diagnosis {np.median([r['wall'] for r in results]):.0f} s, "
          f"{np.median([r['evaluations'] for r in results]):.0f} replays)")
    print("confusion (rows: concealed, columns: diagnosed)")
    columns = labels + ["unexplained"]
    print(" " * (width + 1) + " ".join(f"{c[:6]:>6}" for c in columns))
    for t in labels:
        print(f"{t:>{width}} " + " ".join(f"{confusion[t][c]:>6d}" for c in columns))
    for size, hits in sorted(by_size.items()):
        print(f"top-1 on {size} effects: {np.mean(hits):.2f} ({len(hits)} recordings)")
    n_effects = sum(len(h) for h in by_size.values())
    detected = [hit for detectable, hit in seen if detectable]
    print(f"top-1 on the {len(detected)} effects that move a channel above the judged noise "
          f"(the rest are below what any diagnosis could see at this noise): "
          f"{np.mean(detected) if detected else float('nan'):.2f}")
    top1 = correct / max(len(results), 1)
    print(f"RESULT top1={top1:.3f} null_false_alarm={false_alarms / max(nulls, 1):.3f} "
          f"localisation={np.mean(localised) if localised else float('nan'):.3f} "
          f"heldout_error_reduction={np.median(reductions) if reductions else float('nan'):.3f} "
          f"param_error={np.median(errors) if errors else float('nan'):.3f} "
          f"effects={n_effects} nulls={nulls} wall_s={wall:.0f}")
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.exit(main())
