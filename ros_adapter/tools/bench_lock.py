"""The machine-wide benchmark lock: one measurement at a time on this machine.

Timing and CPU figures are worth little while another benchmark (or another person's)
loads the same two cores, so every benchmark holds an exclusive ``flock`` on
:data:`LOCK_PATH` while it measures, and waits for it otherwise. A process that dies
drops its lock with its file descriptor: nothing is left behind to clean up.
"""

from __future__ import annotations

import contextlib
import fcntl
import time
from collections.abc import Iterator

LOCK_PATH = "/tmp/attention-bench.lock"


@contextlib.contextmanager
def bench_lock(enabled: bool = True, path: str = LOCK_PATH) -> Iterator[float]:
    """Hold the lock for the block; yields the seconds waited for it (0 when not
    ``enabled``: the tests' short runs, whose figures are not clean anyway)."""
    if not enabled:
        yield 0.0
        return
    with open(path, "a+") as handle:
        t0 = time.monotonic()
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield time.monotonic() - t0
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)
