"""The help a newcomer reads: flags shown as flags, sentences never broken by the source."""

from __future__ import annotations

import re

import pytest

from scenarios.cli import _load_commands, app, main


def _commands() -> list[str]:
    _load_commands()
    return [info.name or info.callback.__name__ for info in app.registered_commands]


@pytest.mark.parametrize("command", [[], *([name] for name in _commands())])
def test_help_shows_flags_without_type_placeholder(command, capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "100")
    assert main([*command, "--help"]) == 0
    text = capsys.readouterr().out
    assert "--help" in text
    # a flag takes no value; a placeholder such as <bool> would tell the reader it does
    assert "<bool>" not in text, command
    for line in text.splitlines():
        if re.search(r"--(help|version|strict|plots|quick|cache)\b", line):
            assert not re.search(r"<\w+>", line), line


def test_command_list_breaks_lines_only_where_the_terminal_ends(capsys, monkeypatch):
    # on a terminal wide enough for every summary, each summary is one line: a break inside
    # one would come from the docstring's source layout, not from wrapping
    monkeypatch.setenv("COLUMNS", "400")
    assert main(["--help"]) == 0
    lines = capsys.readouterr().out.splitlines()
    for info in app.registered_commands:
        name = info.name or info.callback.__name__
        row = next(line for line in lines if re.match(rf"\W*{re.escape(name)}\s", line))
        summary = " ".join(info.callback.__doc__.split("\n\n")[0].split())
        assert summary in " ".join(row.split()), (name, row)


# what `parrt check`, `parrt list` and `--help` must not import: each costs a large share of a
# second to import on an idle machine and several under load. (The law registries take their
# codes from parrt.law_codes, so the tyre's kernels, and numba, stay out too.)
HEAVY = ("xarray", "matplotlib", "dask", "pandas", "netCDF4", "scipy.optimize", "numba",
         "parrt.kernels", "vehicle.kernels")

IMPORTS = """
import sys
from scenarios.cli import main
code = main({args!r})
print(code, " ".join(m for m in {heavy!r} if m in sys.modules))
"""


@pytest.mark.parametrize("args", [["check", "scenarios/ideal_track.yaml"],
                                  ["check", "scenarios/ideal_track_mileage.yaml"],
                                  ["list"], ["--help"], ["run", "--help"]])
def test_quick_commands_leave_the_heavy_modules_unimported(args):
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    done = subprocess.run([sys.executable, "-c", IMPORTS.format(args=args, heavy=HEAVY)],
                          cwd=root, capture_output=True, text=True, check=True,
                          env={"PATH": "/usr/bin:/bin", "PYTHONPATH": str(root),
                               "HOME": str(Path.home())})
    code, *imported = done.stdout.split("\n")[-2].split(" ")
    assert code == "0" and not [m for m in imported if m], (args, done.stdout[-300:])
