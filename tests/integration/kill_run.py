"""kill -9 of a real ``parrt run``, by hand (minutes, so not in the suite; the suite's
tests/integration/test_interrupted.py checks the two mechanisms on their own).

1. During characterisation (an empty tyre-table cache): the parent is killed after
   ``--after`` seconds; every process of its session must be gone within a few seconds.
2. In the write phase: the parent is killed as soon as its temporary ``.results.*.nc``
   appears; no process may remain, and after the next run into the same folder no temporary
   may remain.

    python -m tests.integration.kill_run scenarios/ideal_track.yaml --after 15
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def session_processes(session: int) -> list[int]:
    """Live (not zombie) processes of a session."""
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == session and fields[0] != "Z":
            found.append(int(stat.parent.name))
    return found


def start(args: list[str], **env: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "scenarios.cli", *args], cwd=ROOT,
                            env={**os.environ, "PYTHONPATH": str(ROOT), **env},
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)


def kill(process: subprocess.Popen, label: str, within: float = 5.0) -> bool:
    """kill -9 the parent; whether its session is empty within ``within`` seconds."""
    before = session_processes(process.pid)
    start_time = time.monotonic()
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    left = session_processes(process.pid)
    while left and time.monotonic() - start_time < within:
        time.sleep(0.05)
        left = session_processes(process.pid)
    print(f"{label}: {len(before)} processes at the kill, "
          f"{left or 'none'} left after {time.monotonic() - start_time:.2f} s")
    return not left


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scenario")
    parser.add_argument("--after", type=float, default=15.0,
                        help="seconds into the characterisation to kill at")
    options = parser.parse_args(argv)
    out = Path(tempfile.mkdtemp(prefix="parrt-kill-"))
    cache = Path(tempfile.mkdtemp(prefix="parrt-kill-cache-"))
    process = start(["run", options.scenario, "-o", str(out / "a")], PARRT_CACHE_DIR=str(cache))
    time.sleep(options.after)
    ok = kill(process, "characterisation")
    print(f"  tyre-table cache after the kill: {sorted(p.name for p in cache.iterdir())}")
    process = start(["run", options.scenario, "-o", str(out / "b")])
    began = time.monotonic()
    while not list((out / "b").glob(".results.*")) and process.poll() is None:
        time.sleep(0.005)
    print(f"write phase reached after {time.monotonic() - began:.0f} s")
    ok &= kill(process, "write phase")
    print(f"  output after the kill: {sorted(p.name for p in (out / 'b').iterdir())}")
    again = subprocess.run([sys.executable, "-m", "scenarios.cli", "run", options.scenario,
                            "-o", str(out / "b")], cwd=ROOT, capture_output=True,
                           env={**os.environ, "PYTHONPATH": str(ROOT)})
    left = sorted(p.name for p in (out / "b").iterdir())
    print(f"  next run: exit {again.returncode}, output {left}")
    ok &= again.returncode == 0 and not any(name.startswith(".") for name in left)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
