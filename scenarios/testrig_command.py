"""``parrt testrig TYRE.yaml -o DIR``: characterise a tyre and draw its diagrams."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import typer

from scenarios.cli import app
from scenarios.progress import WORKERS_HELP, default_workers, progress_bar
from toolbox.files import atomic_output, check_output_directory
from toolbox.inputs import InputError

if TYPE_CHECKING:
    import xarray as xr


def table_summary(table: xr.Dataset, vertical_stiffness: float) -> dict[str, float]:
    """Figures a tyre engineer checks first, read off the table at the load nearest 4500 N."""
    f = int(np.argmin(np.abs(table["fz"].values - 4500.0)))
    c = int(np.argmin(np.abs(table["camber"].values)))
    k0 = int(np.argmin(np.abs(table["slip_ratio"].values)))
    angles = table["slip_angle"].values
    fy = table["Fy"].values[k0, :, f, c]
    mz = table["Mz"].values[k0, :, f, c]
    positive = angles > 0
    first = int(np.argmin(np.where(positive, angles, np.inf)))
    fz = float(table["fz"].values[f])
    kappas = table["slip_ratio"].values
    a0 = int(np.argmin(np.abs(angles)))
    k1 = int(np.argmin(np.where(kappas > 0, kappas, np.inf)))
    return {
        "load_N": fz,
        "vertical_stiffness_N_per_m": vertical_stiffness,
        "cornering_stiffness_N_per_rad": float(-fy[first] / angles[first]),
        "longitudinal_slip_stiffness_N": float(table["Fx"].values[k1, a0, f, c] / kappas[k1]),
        "peak_lateral_friction": float(np.max(np.abs(fy)) / fz),
        "peak_longitudinal_friction": float(np.max(np.abs(table["Fx"].values[:, a0, f, c])) / fz),
        "pneumatic_trail_small_slip_m": float(-mz[first] / fy[first]),
        "lateral_relaxation_length_m": float(table["relaxation_length_lateral"].values[f]),
        "longitudinal_relaxation_length_m": float(
            table["relaxation_length_longitudinal"].values[f]),
    }


def parse_loads(text: str) -> tuple[float, ...]:
    """Loads from ``--loads 3000,4500``: positive numbers in newtons."""
    values = []
    for item in text.split(","):
        try:
            value = float(item)
        except ValueError:
            raise InputError(f"got {item.strip()!r}", key="--loads",
                             expected="comma-separated numbers in N") from None
        if not value > 0.0:
            raise InputError(f"Fz = {value:g} N", key="--loads", expected="Fz > 0 N")
        values.append(value)
    return tuple(sorted(values))


@app.command("testrig")
def testrig(
    tyre_file: Path = typer.Argument(..., help="tyre parameter YAML file"),
    output: Path = typer.Option(..., "-o", "--output", help="directory for the results"),
    quick: bool = typer.Option(False, metavar="",
                               help="coarse grid (3 loads, camber 0) for a first look"),
    workers: int = typer.Option(default_workers(), min=1, metavar="N",
                                 help=WORKERS_HELP + ", over the loads"),
    cache: bool = typer.Option(True, metavar="",
                               help="reuse a verified cached table of the same tyre"),
    loads: str = typer.Option("", metavar="FZ,...",
                              help="comma-separated vertical loads [N] instead of the grid's"),
) -> None:
    """Characterise a tyre on the test rig: writes DIR/tyre_table.nc and its diagrams."""
    from parrt.datasets import write_atomic
    from parrt.model import TyreModel
    from parrt.parameters import load_tyre
    from parrt.plots import combined_slip_diagram, pure_slip_curves
    from parrt.testrig import TableGrid, cached_table, characterisation_jobs

    check_output_directory(output)
    tyre = load_tyre(tyre_file)
    grid = TableGrid.quick() if quick else TableGrid()
    if loads:
        grid = dataclasses.replace(grid, fz=parse_loads(loads))
    with progress_bar(f"characterising {tyre.name}",
                      total=len(characterisation_jobs(grid))) as advance:
        table, from_cache = cached_table(tyre, grid, workers=workers, use_cache=cache,
                                         progress=lambda done, total: advance(done))
    output.mkdir(parents=True, exist_ok=True)
    write_atomic(table, output / "tyre_table.nc")
    for name, draw in (("friction_circle.png", lambda p: combined_slip_diagram(table, "Fy", p)),
                       ("mz_fx.png", lambda p: combined_slip_diagram(table, "Mz", p)),
                       ("pure_slip.png", lambda p: pure_slip_curves(table, p))):
        with atomic_output(output / name) as temporary:
            draw(temporary)
    summary = table_summary(table, TyreModel(tyre).vertical_stiffness())
    with atomic_output(output / "summary.json") as temporary:
        temporary.write_text(json.dumps(summary, indent=2) + "\n")
    from rich.console import Console
    from rich.table import Table

    view = Table(title=f"{tyre.name} at {summary['load_N']:.0f} N, "
                       f"{table.attrs['rig_speed']:.0f} m/s"
                       + (" (table from cache)" if from_cache else ""))
    view.add_column("quantity")
    view.add_column("value", justify="right")
    rows = (
        ("vertical stiffness", f"{summary['vertical_stiffness_N_per_m'] / 1e3:.0f} kN/m"),
        ("cornering stiffness", f"{summary['cornering_stiffness_N_per_rad'] / 1e3:.1f} kN/rad"),
        ("longitudinal slip stiffness", f"{summary['longitudinal_slip_stiffness_N'] / 1e3:.0f} kN"),
        ("peak lateral friction", f"{summary['peak_lateral_friction']:.3f}"),
        ("peak longitudinal friction", f"{summary['peak_longitudinal_friction']:.3f}"),
        ("pneumatic trail (small slip)", f"{summary['pneumatic_trail_small_slip_m'] * 1e3:.1f} mm"),
        ("lateral relaxation length", f"{summary['lateral_relaxation_length_m']:.3f} m"),
        ("longitudinal relaxation length", f"{summary['longitudinal_relaxation_length_m']:.3f} m"),
    )
    for name, value in rows:
        view.add_row(name, value)
    Console().print(view)
    typer.echo(f"wrote {output / 'tyre_table.nc'}, friction_circle.png, mz_fx.png, "
               f"pure_slip.png, summary.json")
