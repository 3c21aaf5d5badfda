"""``parrt run SCENARIO.yaml -o DIR``: the end-to-end wear run."""

from __future__ import annotations

from pathlib import Path

import typer

from scenarios.cli import app
from scenarios.progress import WORKERS_HELP, StageProgress, default_workers
from toolbox.files import check_output_directory


@app.command("run")
def run(scenario: Path = typer.Argument(..., help="wear scenario YAML"),
        output: Path = typer.Option(..., "-o", "--output", help="directory for the results"),
        workers: int = typer.Option(default_workers(), min=1, metavar="N",
                                    help=WORKERS_HELP + ", for the tyre table and the wheels"),
        ) -> None:
    """Characterise the tyre (cached), drive the car, run the brush tyre on every wheel (two-stage
    or coupled), optionally over a long mileage, and write results.nc and report.html."""
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from scenarios.pipeline import run_scenario

    check_output_directory(output)
    with StageProgress() as progress:
        results, rows = run_scenario(scenario, output, workers=workers, progress=progress)
    view = Table(title=f"{results.attrs.get('tyre', 'tyre')}: {results.attrs['note_lap']}")
    for column in rows[0]:
        view.add_column(escape(column), justify="right")
    for row in rows:
        view.add_row(*map(escape, row.values()))
    Console().print(view)
    typer.echo(results.attrs["note_wheel_order"])
    if "mileage_mass" in results:
        from wearmaps.report import mileage_rows

        km = results["mileage_distance"].values[-1] / 1e3
        mileage = Table(title=f"after {km:g} km, "
                              f"{results.attrs['mileage_profile_feedback']} feedback")
        lines = mileage_rows(results)
        for column in lines[0]:
            mileage.add_column(escape(column), justify="right")
        for line in lines:
            mileage.add_row(*map(escape, line.values()))
        Console().print(mileage)
    typer.echo(f"wrote {output / 'results.nc'} and {output / 'report.html'}")
