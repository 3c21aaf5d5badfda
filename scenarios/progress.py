"""Progress on stderr when a person is watching; silent in CI and in pipes."""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager


def default_workers() -> int:
    """Worker processes a command uses unless told: one per core, at most two (the
    characterisation and the wheels gain little beyond that on a desktop)."""
    return min(2, os.cpu_count() or 1)


WORKERS_HELP = "worker processes"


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


class StageProgress:
    """``progress(stage, done, total)`` for the stages of a run (characterisation, vehicle,
    tyres, mileage, ...): a bar per stage on stderr when a person watches a terminal, else one
    line per stage when it completes, with its time.

    Use as a context manager; the bars are removed when it closes.
    """

    def __init__(self) -> None:
        self._bars = None
        self._tasks: dict[str, int] = {}
        self._started: dict[str, float] = {}
        self._finished: set[str] = set()

    def __enter__(self) -> StageProgress:
        if interactive():
            from rich.console import Console
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

            self._bars = Progress(TextColumn("{task.description:<16}"), BarColumn(),
                                  TextColumn("{task.completed}/{task.total}"),
                                  TimeElapsedColumn(), console=Console(stderr=True),
                                  transient=True)
            self._bars.start()
        return self

    def __exit__(self, *exc) -> None:
        if self._bars is not None:
            self._bars.stop()

    def __call__(self, stage: str, done: int, total: int) -> None:
        now = time.monotonic()
        self._started.setdefault(stage, now)
        if self._bars is not None:
            if stage not in self._tasks:
                self._tasks[stage] = self._bars.add_task(stage, total=total)
            self._bars.update(self._tasks[stage], completed=done, total=total)
        if done >= total and stage not in self._finished:
            self._finished.add(stage)
            line = f"{stage}: {done}/{total} done in {now - self._started[stage]:.1f} s"
            if self._bars is not None:
                self._bars.console.print(line, markup=False, highlight=False)
            else:
                print(line, file=sys.stderr, flush=True)
