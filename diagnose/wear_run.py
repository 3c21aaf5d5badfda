"""A wear recording diagnosed end to end: cycles read, the model's wear predicted, the
diagnosis made and written (what ``parrt diagnose`` does with a recording of wear per cycle).
"""

from __future__ import annotations

import time as time_module
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from diagnose.recording import Recording
from diagnose.wear import Noise, WearDiagnosis, diagnose_wear, measurement_noise
from diagnose.wear_hypotheses import WearData
from diagnose.wear_prediction import Cycles, Prediction, predict, read_cycles

if TYPE_CHECKING:  # annotations only
    from scenarios.schema import DriveScenario

Progress = Callable[[str, int, int], None]


def is_wear_recording(rec: Recording) -> bool:
    """True for a recording of wear measurements without a time channel."""
    return rec.duration is None and any(
        name in rec.dataset.variables for name in ("mass_loss", "mass_loss_rate",
                                                   "tread_depth"))


def wear_data(cycles: Cycles, prediction: Prediction, *, relative: float | None = None,
              resolution: float | None = None, attributes: dict | None = None
              ) -> tuple[WearData, Noise]:
    """The measured and predicted wear with its noise (:class:`WearData`, the noise)."""
    noise = measurement_noise(cycles.mass, tuple(str(t) for t in cycles.tracks), cycles.rate,
                              relative=relative, resolution=resolution,
                              attributes=attributes)
    measured = np.asarray(cycles.rate, dtype=float)
    # a wheel that read no loss (or a slight gain, weighing noise) is kept at half the
    # weighing resolution over the distance, with the noise that resolution gives
    floor = 0.5 * max(noise.resolution, 1e-9) / cycles.distance[:, None]
    measured = np.where(np.isfinite(measured), np.maximum(measured, floor), np.nan)
    data = WearData(cycles.labels, cycles.wheels, measured, prediction.rate, noise.sigma,
                    prediction.severity, prediction.speed, cycles.surfaces)
    return data, noise


def diagnose_wear_recording(rec: Recording, scenario: Path, drive: DriveScenario, *,
                            wear_map_file: Path | None = None, method: str = "map",
                            relative: float | None = None, resolution: float | None = None,
                            hypotheses: list[str] | None = None, workers: int = 1,
                            progress: Progress | None = None
                            ) -> tuple[WearDiagnosis, Prediction, dict]:
    """Read the cycles, predict their wear with the scenario's car and tyre, diagnose.

    Returns the diagnosis, the prediction and what to add to ``diagnosis.json`` (the map used,
    the wall time).
    """
    from diagnose.wear_prediction import given_map, scenario_map

    started = time_module.perf_counter()
    cycles = read_cycles(rec)
    extra: dict[str, Any] = {}
    wear_map = None
    if method == "map":
        if wear_map_file is not None:
            wear_map = given_map(wear_map_file)
            extra["wear_map"] = str(wear_map_file)
        else:
            wear_map, path, cached = scenario_map(Path(scenario), drive, workers=workers,
                                                  progress=progress)
            extra["wear_map"] = f"{path} ({'cached' if cached else 'built'} from the "\
                "scenario over the wear-map manoeuvres)"
    prediction = predict(cycles, drive, method=method, wear_map=wear_map, workers=workers,
                         progress=progress, source=rec.source,
                         scenario=Path(scenario))
    data, noise = wear_data(cycles, prediction, relative=relative, resolution=resolution,
                            attributes=dict(rec.dataset.attrs))
    result = diagnose_wear(data, noise, hypotheses=hypotheses)
    extra["wall_time_s"] = round(time_module.perf_counter() - started, 1)
    return result, prediction, extra
