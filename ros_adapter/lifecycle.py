"""How a long-running tool of this package lives: until SIGINT or SIGTERM, then it
stops cleanly and says so. Shared by ``attention-sim`` and ``attention-drivers``
(``attention-node`` has a shutdown of its own: it centres the head first)."""

from __future__ import annotations

import signal
from collections.abc import Callable
from types import FrameType

import rospy


def serve(program: str, ready: str, run: Callable[[], None], stop: Callable[[], None]) -> int:
    """Print ``ready``, then ``run()`` until it returns; SIGINT and SIGTERM call
    ``stop()`` (which makes ``run`` return). Call after ``rospy.init_node(...,
    disable_signals=True)``. Shuts rospy down and prints ``<program> stopped``; 0."""

    def _stop(signum: int, frame: FrameType | None) -> None:
        stop()

    signal.signal(signal.SIGINT, _stop)
    signal.signal(signal.SIGTERM, _stop)
    print(ready, flush=True)
    try:
        run()
    finally:
        rospy.signal_shutdown(f"{program} stopped")
    print(f"{program} stopped", flush=True)
    return 0
