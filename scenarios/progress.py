"""Progress on stderr when a person is watching; silent in CI and in pipes."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager


def default_workers() -> int:
    """Worker processes a command uses unless told: one per core, at most two (the
    characterisation and the wheels gain little beyond that on a desktop)."""
    return min(2, os.cpu_count() or 1)


WORKERS_HELP = "worker processes (at least 1)"


def interactive() -> bool:
    """Whether stderr is a terminal and we are not in CI."""
    return sys.stderr.isatty() and not os.environ.get("CI")


@contextmanager
def progress_bar(description: str, total: int) -> Iterator[Callable[[int], None]]:
    """A rich progress bar on stderr; yields ``advance_to(done)``."""
    if not interactive():
        yield lambda done: None
        return
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    with Progress(TextColumn("{task.description}"), BarColumn(),
                  TextColumn("{task.completed}/{task.total}"), TimeElapsedColumn(),
                  console=Console(stderr=True), transient=True) as progress:
        task = progress.add_task(description, total=total)
        yield lambda done: progress.update(task, completed=done)
