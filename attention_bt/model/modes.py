"""Mode requests: validation of what ``/overtAttention/set_mode`` receives.

The service answers at once (1 accepted, 0 refused); a refused request changes
nothing. Validation is pure so it is tested without ROS and shared by every caller.
"""

from __future__ import annotations

import itertools
import math
import threading
from dataclasses import dataclass

MODES = ("social", "scanning", "seeking", "location", "disabled")
"""The five attention modes, as ``/overtAttention/set_mode`` names them."""


@dataclass(frozen=True)
class ModeRequest:
    """A validated request from ``/overtAttention/set_mode`` (or a behaviour controller).

    ``seq`` increases with every request, so asking for the mode already running starts
    it afresh (seeking searches again; location re-plans).
    """

    state: str
    seq: int
    location: tuple[float, float, float] | None = None


class ModeRejected(ValueError):
    """A mode request the node refuses (the service answers 0)."""


def validate(
    state: str, x: float = 0.0, y: float = 0.0, z: float = 0.0
) -> tuple[str, tuple[float, float, float] | None]:
    """The request's mode and location, or :class:`ModeRejected` saying why not.

    States are the original's: social, scanning, seeking, location, disabled (note
    ``seeking``, not ``seek``). Location coordinates must be finite for every state
    (the wire carries them always); they are kept only for ``location``.
    """
    if not isinstance(state, str) or state not in MODES:
        raise ModeRejected(f"unknown state '{state}' (expected one of {', '.join(MODES)})")
    coords = (x, y, z)
    if not all(isinstance(c, (int, float)) and math.isfinite(c) for c in coords):
        raise ModeRejected(f"location ({x}, {y}, {z}) is not finite")
    return state, (float(x), float(y), float(z)) if state == "location" else None


class ModeInbox:
    """A thread-safe one-slot inbox of mode requests (the service writes, the tick reads).

    Implements :class:`~attention_bt.ports.ModeSource`. The newest request wins; each
    gets a fresh sequence number so a repeated request restarts its mode.
    """

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._pending: ModeRequest | None = None
        self._seq = itertools.count(1)

    def put(self, state: str, x: float = 0.0, y: float = 0.0, z: float = 0.0) -> ModeRequest:
        """Validate and queue a request; raises :class:`ModeRejected`."""
        mode, location = validate(state, x, y, z)
        with self._lock:
            request = ModeRequest(mode, next(self._seq), location)
            self._pending = request
        return request

    def restart(
        self, state: str, location: tuple[float, float, float] | None = None
    ) -> ModeRequest | None:
        """Start the running mode afresh (the clock jumped back), unless a request is
        already waiting: the service answered 1 to that one, it is newer, and it starts
        its mode afresh anyway, so it is never overwritten. The restart queued, or None.
        Raises :class:`ModeRejected` for a state that is not a mode."""
        mode, where = validate(state, *(location or (0.0, 0.0, 0.0)))
        with self._lock:
            if self._pending is not None:
                return None
            request = ModeRequest(mode, next(self._seq), where)
            self._pending = request
        return request

    def take(self) -> ModeRequest | None:
        with self._lock:
            request, self._pending = self._pending, None
        return request
