"""``parrt diagnose RECORDING --scenario SCENARIO.yaml -o DIR``: where a recording and the model
differ, and what physics the model left out.

The scenario is a drive scenario (``parrt drive``): the car, its tyre, the driver and the
simulation settings; its track is not needed, the recording gives the path. Writes
``DIR/diagnosis.json``, ``DIR/diagnosis.nc`` and ``DIR/report.html`` (:mod:`diagnose.report`).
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
        for name in names:
            EFFECTS.get(name, key="--effects")
    rec = load_recording(recording, column_map)
    with StageProgress() as progress:
        pieces = load_drive_scenario(scenario, workers=workers, progress=progress, track=False)
        car = Car(pieces["vehicle"], pieces["tyre"], pieces["driver"], pieces["settings"],
                  pieces["name"])
        result = diagnose(rec, car, effects=names, progress=progress)
    for path in write(result, Path(output), recording=str(recording), scenario=str(scenario)):
        typer.echo(f"wrote {path}")
    typer.echo(result.verdict)
    typer.echo(json.dumps({"outcome": result.outcome, "mechanism": result.mechanism,
                           "heldout_error_before": round(result.heldout_error_before, 3),
                           "heldout_error_after": round(result.heldout_error_after, 3),
                           "evaluations": result.evaluations,
                           "wall_time_s": round(result.wall_time, 1)}))
