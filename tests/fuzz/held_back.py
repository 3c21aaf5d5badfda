"""A fuzz held back from the test suite: other mutations and other seeds than
``test_fuzz_inputs.py``, for judging whether bad input is handled, not for fitting it.

Two parts:

* the classes of issue 19, each made in several ways (wheel lists, non-finite and huge grid
  rows, non-UTF-8 bytes, extreme section lengths and radii, mileages, friction order, wear
  constant, worker counts, output paths): every one must be refused, with exit 2, before any
  work starts;
* random mutations with a seeded mix (numbers scaled by powers of ten, negated, made
  non-finite; a value's type changed; keys renamed, deleted or duplicated; bytes inserted or
  the file cut short; several at once): each must end in exit 0 or 2, never a traceback or a
  hang.

Files go through ``parrt check`` in this process; command-line cases and a sample of the
rejected files through ``parrt run``, ``drive`` and ``testrig`` in a subprocess, where a case
that is still running after ``--limit`` seconds has started work (accepted nonsense).

    python -m tests.fuzz.held_back --seed 7 --random 400
"""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML

from tests.fuzz.mutations import FILES, ROOT, SCENARIOS, copy_scenarios

Change = Callable[[Path], None]


def _yaml_edit(kind: str, edit: Callable[[Any], Any]) -> Change:
    """A change that loads the ``kind`` file's YAML, edits it and writes it back."""

    def change(run_file: Path) -> None:
        target = run_file.parent / FILES[kind]
        yaml = YAML(typ="rt")
        data = yaml.load(target.read_text(encoding="utf-8"))
        data = edit(data)
        stream = io.StringIO()
        yaml.dump(data, stream)
        target.write_text(stream.getvalue(), encoding="utf-8")

    change.kind = kind
    return change


def _set(kind: str, path: tuple, value: Any) -> Change:
    def edit(data: Any) -> Any:
        node = data
        for step in path[:-1]:
            if isinstance(node, dict) and step not in node:
                node[step] = {}
            node = node[step]
        node[path[-1]] = value
        return data

    return _yaml_edit(kind, edit)


def _bytes(kind: str, transform: Callable[[bytes], bytes]) -> Change:
    def change(run_file: Path) -> None:
        target = run_file.parent / FILES[kind]
        target.write_bytes(transform(target.read_bytes()))

    change.kind = kind
    return change


MILEAGE = {"distance": 160000.0, "interval": 16000.0, "feedback": "footprint"}


def _with_mileage(**values: Any) -> Change:
    return _set("run", ("mileage",), {**MILEAGE, **values})


def _section(index: int, key: str, value: Any) -> Change:
    return _set("track", ("sections", index, key), value)


def targeted_cases(rng: random.Random) -> list[tuple[str, str, Change]]:
    """``(class, description, change)`` of inputs that are nonsense and must be refused."""
    cases: list[tuple[str, str, Change]] = []

    def add(group: str, text: str, change: Change) -> None:
        cases.append((group, text, change))

    for value in (5, [], {"LF": 1}, {"LF": None, "RF": None}, ["LF", "LF"], ["LF", "XX"],
                  ["lf"], [5], [None], [[]], "LF", "", None, 1e300, ["LF", "RF", "LR", "RR",
                                                                       "LF"]):
        add("wheels", f"wheels: {value!r}", _set("run", ("wheels",), value))
    for kind in FILES:
        for text in (b"42\n", b"- a\n- b\n", b"null\n", b"", b"just a sentence\n", b"[1, 2]\n",
                     b"~\n", b"'text'\n"):
            add("top-level", f"{kind} file is {text!r}", _bytes(kind, lambda _, t=text: t))
    for value in (math.nan, math.inf, -math.inf, 1e300, 1e12, 0, -1, 2.5, "many", True):
        add("grid rows", f"run grid.rows {value!r}", _set("run", ("grid", "rows"), value))
        add("grid rows", f"tyre grid.lateral_rows {value!r}",
            _set("tyre", ("grid", "lateral_rows"), value))
        add("grid rows", f"tyre grid.trailing_substeps {value!r}",
            _set("tyre", ("grid", "trailing_substeps"), value))
    for value in (math.nan, math.inf, 0.0, 1e-300, -0.005, 1e3):
        add("grid pitch", f"run grid.pitch {value!r}", _set("run", ("grid", "pitch"), value))
        add("grid pitch", f"tyre grid.circumferential_pitch {value!r}",
            _set("tyre", ("grid", "circumferential_pitch"), value))
    for kind in FILES:
        for bad in (b"\xff", b"\xe9", b"\xc3\x28", b"\x80\x80", b"\xed\xa0\x80", b"\xfe\xff"):
            def insert(data: bytes, bad: bytes = bad) -> bytes:
                at = rng.randrange(len(data) + 1)
                return data[:at] + bad + data[at:]

            add("non-UTF-8", f"{kind} with {bad!r} inserted", _bytes(kind, insert))
    sections = len(YAML(typ="safe").load((SCENARIOS / FILES["track"]).read_text())["sections"])
    curves = [2, 3, 7, 9]  # 0-based indices of S3, S4, S8, S10
    for value in (1e12, 1e7, 1e15, 1e300, 1e-300, 1e-9, 0.0, -5.0, math.nan, math.inf):
        index = rng.randrange(sections)
        add("section length", f"S{index + 1} length {value!r}", _section(index, "length", value))
    for value in (1e-300, 1e-6, 0.0, -100.0, math.nan, math.inf, 1e300):
        index = rng.choice(curves)
        add("radius", f"S{index + 1} radius {value!r}", _section(index, "radius", value))
    for value in ("1e12 km/h", "-5 km/h", "nan km/h", "inf km/h", "5 furlongs", 1e12):
        index = rng.randrange(1, sections - 1)
        add("speed", f"S{index + 1} final_speed {value!r}",
            _section(index, "final_speed", value))
    add("duplicate", "two sections labelled S3", _section(3, "label", "S3"))
    add("duplicate", "a key twice in the run scenario",
        _bytes("run", lambda d: d + b"\nwheels: [LF]\n"))
    add("duplicate", "a key twice in the tyre",
        _bytes("tyre", lambda d: d.replace(b"  mu_0: 0.90", b"  mu_0: 0.90\n  mu_0: 0.95", 1)))
    for value in (1e15, 1e12, 1e300, math.inf, math.nan, 0.0, -160000.0, 1e-300):
        add("mileage", f"mileage.distance {value!r}", _with_mileage(distance=value))
    for distance, interval in ((16000.0, 160000.0), (160000.0, 1e-300), (160000.0, 0.0),
                               (160000.0, -16000.0), (160000.0, math.nan), (1e9, 1.0)):
        add("mileage", f"mileage interval {interval!r} over {distance!r}",
            _with_mileage(distance=distance, interval=interval))
    for mu_0, mu_m in ((0.9, 0.5), (2.0, 1.2), (1.2, 1.1999), (0.9, -1.0), (-0.1, 1.2),
                       (math.nan, 1.2)):
        def friction(data: Any, mu_0: float = mu_0, mu_m: float = mu_m) -> Any:
            data["friction"]["mu_0"] = mu_0
            data["friction"]["mu_m"] = mu_m
            return data

        add("friction order", f"mu_0 {mu_0!r}, mu_m {mu_m!r}", _yaml_edit("tyre", friction))
    for value in (1.0, 0.0, -3.855e-11, 1e-300, 3.855e-3, 3.855e-19, math.nan, math.inf):
        add("wear constant", f"k_w {value!r}", _set("tyre", ("wear", "k_w"), value))
    for value in (0.0, -1.0, 50.0, math.nan):
        add("wear constant", f"a_w {value!r}", _set("tyre", ("wear", "a_w"), value))
    for value in (0.0, -1.0, 1e-300, 1e12, math.nan):
        add("chunk", f"chunk {value!r}", _set("run", ("chunk",), value))
    for key, value in (("mass", 1e-300), ("mass", 1e12), ("mass", 0.0), ("mass", math.nan),
                       ("track_front", 1e-300), ("track_front", 1e6)):
        def vehicle(data: Any, key: str = key, value: Any = value) -> Any:
            for group in data.values():
                if isinstance(group, dict) and key in group:
                    group[key] = value
                    return data
            data[key] = value
            return data

        add("vehicle", f"vehicle {key} {value!r}", _yaml_edit("vehicle", vehicle))
    return cases


#: Command lines that must be refused before any work; ``{run}`` etc. are the copied files.
def command_cases(folder: Path) -> list[tuple[str, str, list[str]]]:
    existing = folder / "a_file"
    existing.write_text("x")
    unwritable = ("/proc/parrt-out", "/proc/self/parrt-out", "/sys/parrt-out")
    run = str(folder / FILES["run"])
    drive = str(folder / FILES["drive"])
    tyre = str(folder / FILES["tyre"])
    out = str(folder / "out")
    cases = []
    for command, target in (("run", run), ("drive", drive), ("testrig", tyre),
                            ("sweep", run), ("check", run)):
        for workers in ("0", "-3", "nan", "abc", "1.5", ""):
            extra = [] if command == "check" else ["-o", out]
            cases.append(("workers", f"{command} --workers {workers!r}",
                          [command, target, *extra, "--workers", workers]))
        if command == "check":
            continue
        cases.append(("output", f"{command} -o an existing file",
                      [command, target, "-o", str(existing)]))
        cases.append(("output", f"{command} -o under a file",
                      [command, target, "-o", str(existing / "sub" / "dir")]))
        for place in unwritable:
            cases.append(("output", f"{command} -o {place}", [command, target, "-o", place]))
    cases.append(("workers", "route --workers 0",
                  ["route", run, "--map", str(existing), "-o", out, "--workers", "0"]))
    cases.append(("workers", "route --laps 0",
                  ["route", run, "--map", str(existing), "-o", out, "--laps", "0"]))
    return cases


# --------------------------------------------------------------------------- random mix

NUMBER = re.compile(r"(?<![\w.])-?\d+(\.\d+)?([eE][-+]?\d+)?(?![\w.])")


def _numbers(text: str) -> list[tuple[int, int, str]]:
    """``(start, end, text)`` of the numbers of ``text`` outside comments (a changed comment
    changes nothing)."""
    found = []
    offset = 0
    for line in text.split("\n"):
        code = line.split("#", 1)[0]
        found += [(offset + m.start(), offset + m.end(), m.group(0))
                  for m in NUMBER.finditer(code)]
        offset += len(line) + 1
    return found


def random_change(rng: random.Random) -> tuple[str, str, Change]:
    """One to three random edits of one file, described."""
    kind = rng.choice(sorted(FILES))
    edits = [rng.choice(["scale", "scale", "negate", "nonfinite", "retype", "rename",
                         "delete_line", "duplicate_line", "insert_bytes", "truncate",
                         "swap_lines"]) for _ in range(rng.choice([1, 1, 2, 3]))]
    seed = rng.randrange(2**32)

    def change(run_file: Path) -> None:
        local = random.Random(seed)
        target = run_file.parent / FILES[kind]
        data = target.read_bytes()
        for edit in edits:
            text = data.decode("utf-8", errors="surrogateescape")
            lines = text.split("\n")
            numbers = _numbers(text)
            if edit in ("scale", "negate", "nonfinite") and numbers:
                start, end, number = local.choice(numbers)
                value = float(number)
                if edit == "scale":
                    new = repr(value * 10.0 ** local.choice(
                        [-320, -300, -30, -12, -6, -3, -1, 1, 3, 6, 12, 30, 300]))
                elif edit == "negate":
                    new = repr(-value if value else -1.0)
                else:
                    new = local.choice([".nan", ".inf", "-.inf", "1e999", "-1e999"])
                text = text[:start] + new + text[end:]
            elif edit == "retype" and numbers:
                start, end, _ = local.choice(numbers)
                new = local.choice(["[]", "{}", "[1, 2]", "{a: 1}", "yes", "null", "'12'",
                                    "\"\"", "~", "[[1]]", "0x10", "1_000", "12 m"])
                text = text[:start] + new + text[end:]
            elif edit == "rename":
                keyed = [i for i, line in enumerate(lines) if re.match(r"\s*\w+:", line)]
                if keyed:
                    i = local.choice(keyed)
                    lines[i] = re.sub(r"(\w)(\w*):", lambda m: m.group(2) + m.group(1) + ":",
                                      lines[i], count=1)
                text = "\n".join(lines)
            elif edit in ("delete_line", "duplicate_line", "swap_lines") and len(lines) > 2:
                i = local.randrange(len(lines) - 1)
                if edit == "delete_line":
                    del lines[i]
                elif edit == "duplicate_line":
                    lines.insert(i, lines[i])
                else:
                    lines[i], lines[i + 1] = lines[i + 1], lines[i]
                text = "\n".join(lines)
            elif edit == "insert_bytes":
                raw = text.encode("utf-8", errors="surrogateescape")
                at = local.randrange(len(raw) + 1)
                junk = bytes(local.randrange(256) for _ in range(local.randint(1, 4)))
                data = raw[:at] + junk + raw[at:]
                continue
            elif edit == "truncate":
                raw = text.encode("utf-8", errors="surrogateescape")
                data = raw[:local.randrange(len(raw) + 1)]
                continue
            data = text.encode("utf-8", errors="surrogateescape")
        target.write_bytes(data)

    return "random", f"{kind}: {'+'.join(edits)} (seed {seed})", change


# --------------------------------------------------------------------------- running

def _diff(before: dict[str, bytes], run_file: Path) -> str:
    """The changed lines of the files under ``run_file``'s folder, for a reader."""
    import difflib

    lines = []
    for kind, relative in FILES.items():
        old = before[kind].decode(errors="replace").splitlines()
        new = (run_file.parent / relative).read_bytes().decode(errors="replace").splitlines()
        for line in difflib.unified_diff(old, new, lineterm="", n=0):
            content = line[1:].split("#", 1)[0].strip()
            if not line.startswith(("---", "+++", "@@")) and content:
                lines.append(f"{kind} {line[:150]}")
    return "".join("\n        " + line for line in lines[:6])


class HangError(Exception):
    pass


def _alarm(signum: int, frame: Any) -> None:
    raise HangError


def check_in_process(run_file: Path, limit: float) -> tuple[str, str]:
    """``(outcome, message)`` of ``parrt check``: ok, refused, traceback or hang."""
    from scenarios.cli import main

    err = io.StringIO()
    signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, limit)
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            code = main(["check", str(run_file)])
    except HangError:
        return "hang", f"still checking after {limit} s"
    except BaseException as exc:  # noqa: BLE001 (anything that escapes is a traceback)
        return "traceback", f"{type(exc).__name__}: {exc}"[:300]
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
    message = err.getvalue().strip()
    if code == 0:
        return "ok", message
    if code == 2 and message.startswith("error: "):
        return "refused", message
    return "traceback", f"exit {code}: {message[-300:]}"


def command(args: list[str], limit: float) -> tuple[str, str, float]:
    """``(outcome, message, seconds)`` of ``parrt ARGS`` in a subprocess: refused (exit 2
    with a one-line message), ok, traceback, or work (still running after ``limit`` s)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    start = time.perf_counter()
    process = subprocess.Popen([sys.executable, "-m", "scenarios.cli", *args], cwd=ROOT, env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               start_new_session=True)
    try:
        _, err = process.communicate(timeout=limit)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        process.communicate()
        return "work", f"still running after {limit} s", limit
    seconds = time.perf_counter() - start
    text = err.decode(errors="replace").strip()
    if "Traceback (most recent call last)" in text:
        return "traceback", text[-400:], seconds
    if process.returncode == 2:
        return "refused", text[-300:], seconds
    return ("ok" if process.returncode == 0 else f"exit {process.returncode}"), text[-300:], seconds


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--random", type=int, default=400, help="random cases")
    parser.add_argument("--limit", type=float, default=10.0, help="seconds before a hang")
    parser.add_argument("--run-sample", type=int, default=40,
                        help="rejected files also given to parrt run/drive/testrig")
    parser.add_argument("--commands", action=argparse.BooleanOptionalAction, default=True)
    options = parser.parse_args(argv)
    rng = random.Random(options.seed)
    counts: Counter = Counter()
    problems: list[str] = []
    accepted_random: list[str] = []
    folder = Path(tempfile.mkdtemp(prefix="parrt-held-back-"))
    try:
        targeted = targeted_cases(rng)
        randoms = [random_change(rng) for _ in range(options.random)]
        refused_files = []
        for group, text, change in [*targeted, *randoms]:
            case = folder / f"case{counts.total()}"
            run_file = copy_scenarios(case)
            before = {k: (run_file.parent / f).read_bytes() for k, f in FILES.items()}
            change(run_file)
            start = time.perf_counter()
            outcome, message = check_in_process(run_file, options.limit)
            seconds = time.perf_counter() - start
            counts[("check", group == "random", outcome)] += 1
            if seconds > 3.0:
                problems.append(f"slow check ({seconds:.1f} s): {text}")
            if outcome in ("traceback", "hang"):
                problems.append(f"{outcome} [check] {text}: {message}")
            elif group != "random" and outcome == "ok":
                problems.append(f"accepted nonsense [check] {text}")
            elif group == "random" and outcome == "ok":
                changed = _diff(before, run_file)
                # a change of comments or blank lines only is no test of the input's checks
                if changed:
                    accepted_random.append(text + changed)
                else:
                    counts[("check", True, "ok, comments only")] += 1
                shutil.rmtree(case)
            elif outcome == "refused" and not any(str(case / f) in message
                                                  for f in FILES.values()):
                problems.append(f"message names no file [check] {text}: {message}")
            if group != "random" and outcome == "refused":
                refused_files.append((text, change.kind, run_file))
            elif outcome != "refused":
                shutil.rmtree(case, ignore_errors=True)
        if options.commands:
            jobs = command_cases(folder)
            for text, kind, run_file in rng.sample(refused_files,
                                                   min(options.run_sample, len(refused_files))):
                target = {"tyre": ("testrig", FILES["tyre"]), "drive": ("drive", FILES["drive"]),
                          "vehicle": ("drive", FILES["drive"]),
                          "track": ("drive", FILES["drive"])}.get(kind, ("run", FILES["run"]))
                jobs.append(("file via " + target[0], text,
                             [target[0], str(run_file.parent / target[1]), "-o",
                              str(run_file.parent / "out")]))
            for _group, text, args in jobs:
                outcome, message, seconds = command(args, options.limit)
                counts[(f"cli {args[0]}", False, outcome)] += 1
                if outcome != "refused":
                    problems.append(f"{outcome} [{' '.join(args[:1])}] {text}: {message}")
                elif seconds > 5.0:
                    problems.append(f"slow refusal ({seconds:.1f} s) [{args[0]}] {text}")
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    print(f"seed {options.seed}: {len(targeted)} targeted nonsense cases, {options.random} "
          "random")
    for (where, is_random, outcome), n in sorted(counts.items()):
        print(f"  {where:8s} {'random' if is_random else 'targeted':8s} {outcome:10s} {n}")
    tracebacks = sum(n for (_, _, o), n in counts.items() if o == "traceback")
    hangs = sum(n for (_, _, o), n in counts.items() if o in ("hang",))
    nonsense = sum(n for (_, r, o), n in counts.items() if not r and o in ("ok", "work"))
    print(f"tracebacks {tracebacks}, hangs {hangs}, accepted nonsense {nonsense}")
    for line in problems:
        print("  " + line)
    if accepted_random:
        print(f"random cases accepted (exit 0), for review: {len(accepted_random)}")
        for line in accepted_random:
            print("    " + line)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
