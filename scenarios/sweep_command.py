"""``parrt sweep SCENARIO.yaml -o DIR``: the +-25 % sensitivity of tyre wear (seed 002, 6).

Writes ``DIR/sweep.nc`` (dim ``case``), ``DIR/sensitivity.csv`` (Tables 3-4's shape, redrive
mode), ``DIR/sensitivity_fixed_hubs.csv``, ``DIR/morris.csv`` when asked, the plots and
``DIR/report.html``; ``DIR/cases/`` keeps each finished case for a re-run.
"""

from __future__ import annotations

import base64
import html
from pathlib import Path

import typer

from scenarios.cli import app
from scenarios.progress import WORKERS_HELP, default_workers, interactive
from toolbox.files import atomic_output, check_output_directory

#: Column headings of the side-by-side table for a reader.
DISPLAY = {"wear_change_minus25_pct": "ours, -25 %", "wear_change_plus25_pct": "ours, +25 %",
           "paper_wear_change_minus25_pct": "seed 002, -25 %",
           "paper_wear_change_plus25_pct": "seed 002, +25 %"}


def _rank_text(rho: float, n: int) -> str:
    if n < 3:
        return (f"Spearman rank correlation of |effect| with seed 002: needs 3 parameters that "
                f"both tables hold, {n} here")
    return f"Spearman rank correlation of |effect| with seed 002 over {n} parameters: {rho:.2f}"


def _csv(table, path: Path) -> Path:
    with atomic_output(path) as temporary:
        table.to_csv(temporary, float_format="%.3f")
    return path


def sweep_outputs(sweep, combined, out: Path) -> dict:
    """Tables, plots and the report of a finished sweep; the figures the terminal prints."""
    from toolbox.files import write_netcdf
    from wearmaps.sensitivity import (
        morris_indices,
        morris_plot,
        oat_changes,
        paper_table,
        rank_agreement,
        side_by_side,
        tornado,
    )

    write_netcdf(combined, out / "sweep.nc")
    paper = paper_table()
    summary: dict = {"tables": {}, "images": {}, "files": []}
    for mode in sweep.modes:
        changes = oat_changes(combined, mode)
        if changes.empty:
            continue
        name = "sensitivity.csv" if mode == "redrive" else f"sensitivity_{mode}.csv"
        columns = [c for c in ("wear_change_minus25_pct", "wear_change_plus25_pct")
                   if c in changes] + [c for c in changes if c.startswith("wear_change_x")]
        _csv(changes[columns], out / name)
        summary["files"].append(name)
        rho, n = rank_agreement(changes, paper)
        summary["tables"][mode] = (side_by_side(changes, paper), rho, n)
        png = tornado(changes, paper, out / f"tornado_{mode}.png",
                      f"front tyres' wear, {mode}: ours (bars) and seed 002 (circles)")
        summary["images"][f"Tornado, {mode}"] = png
    if {"redrive", "fixed_hubs"} <= set(summary["tables"]):
        a = summary["tables"]["redrive"][0]
        b = summary["tables"]["fixed_hubs"][0].reindex(a.index)
        gap = (a[["wear_change_minus25_pct", "wear_change_plus25_pct"]]
               - b[["wear_change_minus25_pct", "wear_change_plus25_pct"]]).abs()
        summary["mode_gap"] = (float(gap.max().max()), float(gap.stack().median()),
                               str(gap.max(axis=1).idxmax()))
    if sweep.morris is not None:
        from scenarios.sweep_schema import morris_problem

        indices = morris_indices(combined, morris_problem(sweep.targets),
                                 sweep.morris["trajectories"], sweep.morris["levels"])
        _csv(indices, out / "morris.csv")
        summary["files"].append("morris.csv")
        summary["morris"] = indices
        summary["images"]["Morris screening"] = morris_plot(indices, out / "morris.png")
    _report(sweep, combined, summary, out / "report.html")
    return summary


def _report(sweep, combined, summary: dict, path: Path) -> Path:
    parts = [f"<h1>Sensitivity of tyre wear: {html.escape(str(sweep.scenario))}</h1>",
             f"<p>{combined.sizes['case']} cases; factors "
             f"{html.escape(combined.attrs['factors'])}; the figure of merit is the front "
             "(driven) tyres' total wear over the lap, as in seed 002, section 6.</p>"]
    if combined.attrs.get("failed_cases"):
        parts.append(f"<p><b>Failed cases:</b> {html.escape(combined.attrs['failed_cases'])}"
                     "</p>")
    for mode, (table, rho, n) in summary["tables"].items():
        parts.append(f"<h2>{html.escape(mode)}: change of the front tyres' wear [%], ours and "
                     f"seed 002's Tables 3-4</h2><p>{html.escape(_rank_text(rho, n))}</p>")
        shown = table.rename(columns=DISPLAY)
        shown.index.name = None
        parts.append(shown.to_html(float_format=lambda v: f"{v:+.1f}", na_rep="n.a."))
    if "mode_gap" in summary:
        top, median, where = summary["mode_gap"]
        parts.append(f"<p>Redrive against fixed hubs: the changes differ by up to {top:.1f} "
                     f"percentage points ({html.escape(where)}), median {median:.2f}.</p>")
    if "morris" in summary:
        parts.append("<h2>Morris screening</h2>"
                     + summary["morris"].to_html(float_format=lambda v: f"{v:.3g}"))
    for title, png in summary["images"].items():
        data = base64.b64encode(Path(png).read_bytes()).decode()
        parts.append(f"<h2>{html.escape(title)}</h2><img src='data:image/png;base64,{data}'/>")
    page = ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>sensitivity</title><style>"
            "body{font-family:sans-serif;max-width:1100px;margin:auto}table{border-collapse:"
            "collapse}td,th{border:1px solid #999;padding:3px 8px;text-align:right}"
            "img{max-width:100%}</style></head><body>" + "".join(parts) + "</body></html>")
    with atomic_output(path) as temporary:
        temporary.write_text(page, encoding="utf-8")
    return path


@app.command("sweep")
def sweep_command(
        scenario: Path = typer.Argument(..., help="run scenario YAML with a sweep: section"),
        output: Path = typer.Option(..., "-o", "--output", help="directory for the results"),
        workers: int = typer.Option(default_workers(), "--workers", min=1, metavar="N",
                                    help=WORKERS_HELP + ", one case each"),
        scheduler: str = typer.Option(None, "--scheduler", metavar="ADDRESS",
                                      help="address of a Dask scheduler (tcp://host:8786) to "
                                      "run the cases on its workers"),
) -> None:
    """Run the one-at-a-time +-25 % sweep (and Morris screening) of a run scenario: every
    virtual tyre re-characterised, the car re-driven, the brush tyre run."""
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from scenarios.sweep_run import combine, run_sweep
    from scenarios.sweep_schema import load_sweep

    check_output_directory(output)
    sweep = load_sweep(scenario)
    lines = interactive()
    last = [-1]

    def progress(done: int, running: int, failed: int, total: int) -> None:
        if done + failed != last[0] and (lines or done + failed == total):
            last[0] = done + failed
            typer.echo(f"cases: {done} done, {running} running, {failed} failed of {total}",
                       err=True)

    cases, failed, where = run_sweep(sweep, output, workers=workers, scheduler=scheduler,
                                     progress=progress)
    if not cases:
        typer.echo("no case finished: " + "; ".join(failed.values()), err=True)
        raise typer.Exit(1)
    combined = combine(sweep, cases, failed)
    summary = sweep_outputs(sweep, combined, output)
    console = Console()
    for mode, (table, rho, n) in summary["tables"].items():
        view = Table(title=f"{mode}: change of the front tyres' wear [%] (seed 002 beside)")
        for column in ("symbol", "-25 %", "+25 %", "seed 002 -25 %", "seed 002 +25 %"):
            view.add_column(column, justify="right")
        for symbol, row in table.iterrows():
            view.add_row(escape(str(symbol)), *(f"{row[c]:+.1f}" if row[c] == row[c] else "n.a."
                                                 for c in table.columns[:4]))
        console.print(view)
        typer.echo(_rank_text(rho, n))
    if "mode_gap" in summary:
        top, median, at = summary["mode_gap"]
        typer.echo(f"redrive and fixed hubs differ by up to {top:.1f} percentage points ({at}), "
                   f"median {median:.2f}")
    tables = ", ".join(str(output / name) for name in summary["files"])
    typer.echo(f"ran on {where}; {len(cases)} cases, {len(failed)} failed; wrote "
               f"{output / 'sweep.nc'}, {tables} and {output / 'report.html'}")
