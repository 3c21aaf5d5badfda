"""A parent killed outright (kill -9) leaves no worker process and, after the next write, no
temporary file."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from toolbox.files import atomic_output

ROOT = Path(__file__).resolve().parents[2]

PARENT = """
import time
from parrt.processes import worker_pool

pool = worker_pool(2)
futures = [pool.submit(time.sleep, 60) for _ in range(2)]
time.sleep(1.0)  # both workers started and busy
print(" ".join(str(pid) for pid in pool._processes), flush=True)
time.sleep(60)
"""


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie has ended; only its parent (already gone here, so init) has to reap it
    try:
        state = Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0]
    except FileNotFoundError:
        return False
    return state != "Z"


def test_workers_end_within_seconds_of_a_killed_parent():
    parent = subprocess.Popen([sys.executable, "-c", PARENT], cwd=ROOT, stdout=subprocess.PIPE,
                              text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        workers = [int(pid) for pid in parent.stdout.readline().split()]
        assert len(workers) == 2 and all(_alive(pid) for pid in workers)
        parent.send_signal(signal.SIGKILL)
        parent.wait(timeout=10)
        deadline = time.monotonic() + 5.0
        while any(_alive(pid) for pid in workers) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not any(_alive(pid) for pid in workers), "worker outlived its killed parent"
    finally:
        parent.kill()


def test_the_next_write_removes_what_a_killed_writer_left(tmp_path):
    finished = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                              capture_output=True, text=True, check=True)
    dead = int(finished.stdout)
    stale = tmp_path / f".results.{dead}-k3x9q.nc"
    stale.write_bytes(b"half a file")
    mine = tmp_path / f".results.{os.getpid()}-a1b2c.nc"  # a live writer's: kept
    mine.write_bytes(b"being written")
    with atomic_output(tmp_path / "results.nc") as temporary:
        temporary.write_bytes(b"complete")
    assert (tmp_path / "results.nc").read_bytes() == b"complete"
    assert not stale.exists() and mine.exists()
