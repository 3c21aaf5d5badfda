"""The ``parrt`` command line.

Input errors (:class:`toolbox.inputs.InputError`) end with a one-line message on stderr and exit
code 2; numerical blow-ups with exit code 3; an interrupt (Ctrl-C) with 130. Sub-commands live
in their own modules and register themselves on :data:`app`.
"""

from __future__ import annotations

import re
import sys

import typer
from typer.core import TyperCommand, TyperGroup

from toolbox.inputs import InputError


def _paragraphs(text: str | None) -> str | None:
    """Help text with the line breaks of the source joined within each paragraph: the help
    is wrapped to the terminal, never broken where the docstring happened to be."""
    if not text:
        return text
    return re.sub(r"(?<!\n)\n(?!\n)", " ", text)


class _TidyHelp:
    """Help of a command or group as a reader wants it: paragraphs wrapped to the terminal and
    ``--help`` shown as the flag it is (no type placeholder)."""

    def __init__(self, *args, **kwargs) -> None:
        kwargs["help"] = _paragraphs(kwargs.get("help"))
        kwargs["short_help"] = _paragraphs(kwargs.get("short_help"))
        super().__init__(*args, **kwargs)

    def get_help_option(self, ctx):
        option = super().get_help_option(ctx)
        if option is not None:
            # a flag takes no value: an empty metavar keeps the help free of ``<bool>``
            option.metavar = ""
        return option


class _Command(_TidyHelp, TyperCommand):
    pass


class _Group(_TidyHelp, TyperGroup):
    pass


class _App(typer.Typer):
    """:class:`typer.Typer` whose commands have the tidy help of :class:`_TidyHelp`."""

    def command(self, *args, **kwargs):
        kwargs.setdefault("cls", _Command)
        return super().command(*args, **kwargs)


app = _App(add_completion=False, no_args_is_help=True, cls=_Group,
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
    # ``python -m scenarios.cli``: the command modules register on ``scenarios.cli.app``, which
    # is not this ``__main__`` module's copy, so run that module's entry point
    from scenarios.cli import main as _main

    sys.exit(_main())
