"""Worker processes that end with the process that started them.

A pool's workers wait on a pipe from their parent; if the parent is killed outright
(``kill -9``, the out-of-memory killer) nothing closes that pipe in an orderly way and the
workers would live on, blocked. Each worker therefore asks the kernel to send it SIGTERM when
its parent dies (Linux ``prctl(PR_SET_PDEATHSIG)``) and, where that is not available, watches
its parent's process id from a thread.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor

_PR_SET_PDEATHSIG = 1


def _end_with_parent(parent: int) -> None:
    """Pool initializer: this worker ends when process ``parent`` does."""
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            if libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0) == 0:
                if os.getppid() != parent:  # the parent died before the request took effect
                    os._exit(1)
                return
        except (OSError, AttributeError):
            pass

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True, name="parent-watch").start()


def worker_pool(max_workers: int) -> ProcessPoolExecutor:
    """A process pool whose workers end within about a second of this process's death.

    Parameters
    ----------
    max_workers
        Number of worker processes.
    """
    return ProcessPoolExecutor(max_workers=max_workers, initializer=_end_with_parent,
                               initargs=(os.getpid(),))
