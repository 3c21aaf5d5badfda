"""``parrt list``: the registered laws, models, modes and feedbacks with their one-line physics."""

from __future__ import annotations

import typer

from scenarios.cli import app


@app.command("list")
def list_command() -> None:
    """List every registry slot (friction and wear laws, footprint models, coupling modes,
    profile feedbacks, track section kinds) with each entry's physics and parameters."""
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from scenarios.catalogue import registry_rows

    view = Table(title="registered models (choose them by name in the files below)")
    view.add_column("where")
    view.add_column("name", no_wrap=True)
    view.add_column("physics", ratio=1)
    view.add_column("parameters")
    previous = None
    for slot, name, physics, parameters in registry_rows():
        view.add_row("" if slot == previous else escape(slot), escape(name), escape(physics),
                     escape(parameters))
        previous = slot
    Console().print(view)
    typer.echo("every parameter with unit, bounds and source: docs/parameters.md")
