"""The ``parrt`` command line.

Input errors (:class:`toolbox.inputs.InputError`) end with a one-line message on stderr and exit
code 2; numerical blow-ups with exit code 3; an interrupt (Ctrl-C) with 130. Sub-commands live
in their own modules and register themselves on :data:`app`.
"""

from __future__ import annotations

import sys

import typer

from toolbox.inputs import InputError

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="parrt: rigid-ring brush tyre model for tyre wear prediction.")


def _version(value: bool) -> None:
    if value:
        from importlib.metadata import PackageNotFoundError, version

        try:
            number = version("parrt")
        except PackageNotFoundError:  # run from a source tree that was not installed
            number = "unknown (not installed)"
        typer.echo(f"parrt {number}")
        raise typer.Exit(0)


@app.callback()
def _commands(show_version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, metavar="",
        help="print the version and exit")) -> None:
    """parrt: rigid-ring brush tyre model for tyre wear prediction."""

# modules that add commands to ``app`` when imported
COMMAND_MODULES = ("scenarios.testrig_command", "scenarios.drive_command",
                   "scenarios.run_command", "scenarios.route_command", "scenarios.list_command",
                   "scenarios.check_command", "scenarios.sweep_command",
                   "scenarios.diagnose_command")


def _load_commands() -> None:
    import importlib

    for name in COMMAND_MODULES:
        importlib.import_module(name)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script."""
    _load_commands()
    try:
        # outside standalone mode typer returns the exit code of an Exit raised in a command,
        # and 130 for an interrupt (Ctrl-C), instead of exiting
        code = app(args=argv, standalone_mode=False)
    except InputError as exc:
        typer.echo(f"error: {exc}", err=True)
        return 2
    except FloatingPointError as exc:
        typer.echo(f"numerical failure: {exc}", err=True)
        return 3
    except typer.Exit as exc:
        return int(exc.exit_code or 0)
    except Exception as exc:
        # usage errors of the command-line parser carry their own message and exit code
        if hasattr(exc, "show") and isinstance(getattr(exc, "exit_code", None), int):
            exc.show()
            return exc.exit_code
        if type(exc).__name__ == "Abort":
            return 1
        raise
    return code if isinstance(code, int) else 0


if __name__ == "__main__":
    sys.exit(main())
