"""``parrt diagnose RECORDING --scenario SCENARIO.yaml -o DIR``: where a recording and the model
differ, and what physics the model left out.

The scenario is a drive scenario (``parrt drive``): the car, its tyre, the driver and the
simulation settings; its track is not needed, the recording gives the path. Writes
``DIR/diagnosis.json``, ``DIR/diagnosis.nc`` and ``DIR/report.html`` (:mod:`diagnose.report`).

A recording of wear measurements (mass loss per wheel and cycle, no time channel) is
diagnosed against the wear chain instead (:mod:`diagnose.wear_run`, :mod:`diagnose.wear`):
``--wear-map``, ``--wear-prediction``, ``--wear-noise`` and ``--weighing-resolution`` apply
to it, and ``--effects`` names wear hypotheses (:mod:`diagnose.wear_hypotheses`).
"""

from __future__ import annotations

from pathlib import Path

import typer

from scenarios.cli import app
from scenarios.progress import WORKERS_HELP, StageProgress, default_workers
from toolbox.files import check_output_directory


@app.command("diagnose")
def diagnose_command(
        recording: Path = typer.Argument(..., help="recording: netCDF in the schema, CSV "
                                         "(with --column-map) or ASAM MDF4"),
        scenario: Path = typer.Option(..., "--scenario", "-s", metavar="FILE",
                                      help="drive scenario YAML of the car (track optional)"),
        output: Path = typer.Option(..., "-o", "--output", help="directory for the results"),
        column_map: Path = typer.Option(None, "--column-map", metavar="FILE",
                                        help="column map YAML of a CSV or MDF recording"),
        effects: str = typer.Option("", "--effects", metavar="NAME,...",
                                    help="effects to try (default: the whole catalogue; "
                                    "see parrt list)"),
        workers: int = typer.Option(default_workers(), "--workers", min=1,
                                    help=WORKERS_HELP + ", for the tyre table"),
        wear_map: Path = typer.Option(None, "--wear-map", metavar="MAP.nc",
                                      help="wear measurements: the wear-rate map of the car "
                                      "and tyre (parrt wear-map; default: built from the "
                                      "scenario over the wear-map manoeuvres, cached)"),
        wear_prediction: str = typer.Option("map", "--wear-prediction", metavar="map|direct",
                                            help="wear measurements: the map integrated "
                                            "over each cycle, or a direct wear run per cycle"),
        wear_noise: float = typer.Option(None, "--wear-noise", metavar="REL",
                                         help="wear measurements: relative error of a wear "
                                         "rate (default: the recording's, repeated cycles' "
                                         "scatter, else 0.10)"),
        weighing_resolution: float = typer.Option(None, "--weighing-resolution",
                                                  metavar="GRAMS",
                                                  help="wear measurements: weighing error "
                                                  "[g] (default 1 g)"),
) -> None:
    """Replay a recording on the car, calibrate it, locate the mismatch and name the physics
    left out (or say that the catalogue does not explain it)."""
    import json

    from diagnose import load_recording
    from diagnose.diagnosis import diagnose
    from diagnose.replay import Car
    from diagnose.report import write
    from scenarios.drive_command import load_drive_scenario
    from vehicle.effects import EFFECTS

    check_output_directory(output)
    names = None
    if effects.strip():
        names = [n.strip() for n in effects.split(",") if n.strip()]
    rec = load_recording(recording, column_map)
    from diagnose.wear_run import is_wear_recording

    if is_wear_recording(rec):
        _diagnose_wear(rec, recording, scenario, output, names, workers, wear_map,
                       wear_prediction, wear_noise, weighing_resolution)
        return
    for name in names or ():
        EFFECTS.get(name, key="--effects")
    with StageProgress() as progress:
        drive = load_drive_scenario(scenario, workers=workers, progress=progress, track=False)
        car = Car(drive.vehicle, drive.table_tyre, drive.driver, drive.settings, drive.name)
        result = diagnose(rec, car, effects=names, progress=progress)
    for path in write(result, Path(output), recording=str(recording), scenario=str(scenario)):
        typer.echo(f"wrote {path}")
    typer.echo(result.verdict)
    typer.echo(json.dumps({"outcome": result.outcome, "mechanism": result.mechanism,
                           "heldout_error_before": round(result.heldout_error_before, 3),
                           "heldout_error_after": round(result.heldout_error_after, 3),
                           "evaluations": result.evaluations,
                           "wall_time_s": round(result.wall_time, 1)}))


def _diagnose_wear(rec, recording: Path, scenario: Path, output: Path, names, workers: int,
                   wear_map: Path | None, prediction: str, noise: float | None,
                   resolution: float | None) -> None:
    """The wear branch: mass loss per wheel and cycle against the wear chain."""
    import json

    from diagnose.wear import RELATIVE_NOISE, WEIGHING_RESOLUTION
    from diagnose.wear_hypotheses import WEAR_HYPOTHESES
    from diagnose.wear_prediction import PREDICTIONS
    from diagnose.wear_report import write
    from diagnose.wear_run import diagnose_wear_recording
    from scenarios.drive_command import load_drive_scenario
    from toolbox.inputs import InputError

    for name in names or ():
        WEAR_HYPOTHESES.get(name, key="--effects")
    if prediction not in PREDICTIONS:
        raise InputError(f"unknown wear prediction {prediction!r}", key="--wear-prediction",
                         expected="one of " + ", ".join(PREDICTIONS))
    if noise is not None:
        RELATIVE_NOISE.check(noise, key="--wear-noise")
    if resolution is not None:
        resolution = WEIGHING_RESOLUTION.check(resolution * 1e-3, key="--weighing-resolution")
    with StageProgress() as progress:
        drive = load_drive_scenario(scenario, workers=workers, progress=progress, track=False)
        result, predicted, extra = diagnose_wear_recording(
            rec, scenario, drive, wear_map_file=wear_map, method=prediction, relative=noise,
            resolution=resolution, hypotheses=names, workers=workers, progress=progress)
    for note in predicted.notes:
        typer.echo(f"warning: {note}", err=True)
    for path in write(result, predicted, Path(output), recording=str(recording),
                      scenario=str(scenario), extra=extra):
        typer.echo(f"wrote {path}")
    typer.echo(result.verdict)
    typer.echo(json.dumps({"outcome": result.outcome, "mechanism": result.mechanism,
                           "heldout_error_before": round(result.heldout_error_before, 3),
                           "heldout_error_after": round(result.heldout_error_after, 3),
                           # with a verdict, the factor fitted with the mechanism (the one
                           # the verdict quotes); otherwise the calibration's
                           "abrasion_factor": round(result.calibration.get(
                               "abrasion_factor_with_mechanism",
                               result.calibration["abrasion_factor"])["value"], 4),
                           "wall_time_s": extra.get("wall_time_s")}))
