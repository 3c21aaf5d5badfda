"""Property-based fuzz of the input files and the command line: every generated input ends
in exit 0, or exit 2 with a message naming the file (and key and line where there is one);
never a traceback, never a hang.

The files go through ``parrt check``, which validates every file a run reaches without
running it, so a few hundred cases take seconds.
"""

from __future__ import annotations

import re
import shutil
import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from scenarios.cli import main
from tests.fuzz.mutations import FILES, apply, copy_scenarios, mutation

FUZZ = settings(max_examples=250, deadline=5000, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])


@FUZZ
@given(case=mutation())
def test_mutated_files_end_in_exit_0_or_a_clear_error(case, capsys):
    kind, change = case
    folder = Path(tempfile.mkdtemp(prefix="parrt-fuzz-"))
    try:
        run_file = copy_scenarios(folder)
        changed = apply(run_file, kind, change)
        capsys.readouterr()
        code = main(["check", str(run_file)])
        err = capsys.readouterr().err
        assert code in (0, 2), (code, err)
        if code == 2:
            assert err.startswith("error: "), err
            named = [str(folder / relative) for relative in FILES.values()]
            assert any(name in err for name in named), (change, err)
            # the file that was changed, or one it reaches, carries the line where it has one
            if changed.name in err and change[0] != "garbage":
                assert re.search(re.escape(str(changed)) + r"(:\d+)?: ", err), err
    finally:
        shutil.rmtree(folder, ignore_errors=True)


OPTION_VALUES = st.sampled_from(["0", "-3", "1", "2", "nan", "abc", "", "1e9", "99999999999"])


@settings(max_examples=60, deadline=5000, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(command=st.sampled_from(["run", "drive", "testrig", "route", "check", "wear-map"]),
       option=st.sampled_from(["--workers", "--laps", "--bogus", "-o", "--map"]),
       value=OPTION_VALUES)
def test_command_line_options_end_in_a_usage_error_not_a_traceback(command, option, value,
                                                                      tmp_path, capsys):
    code = main([command, str(tmp_path / "missing.yaml"), option, value])
    assert code in (0, 2), code
