"""When each input arrived: the records the node's health and start-up reports read.

One concept: for every topic, when it was (last) subscribed to, when its first and its
newest message came, and the recent arrival times its rate is measured over, all on
one clock (the node's: ``/clock`` under simulated time). A clock that jumps back
starts a new timeline (:meth:`ArrivalRecords.restart`): every record is of the old
one, so they go together, and a topic still subscribed counts as subscribed at the
jump. Thread-safe: the subscribers' threads write, the tick thread reads.
"""

from __future__ import annotations

import threading
from collections import deque
from collections.abc import Iterable

KEPT = 2048
"""Arrival times kept per topic: 40 s at 50 Hz, more than any rate window."""


class ArrivalRecords:
    """Subscription and arrival times of a fixed set of topics (clock seconds)."""

    def __init__(self, topics: Iterable[str]) -> None:
        self._lock = threading.Lock()
        self._topics = tuple(dict.fromkeys(topics))
        self._since: dict[str, float | None] = dict.fromkeys(self._topics)
        self._first: dict[str, float | None] = dict.fromkeys(self._topics)
        self._last: dict[str, float | None] = dict.fromkeys(self._topics)
        self._times: dict[str, deque[float]] = {t: deque(maxlen=KEPT) for t in self._topics}

    def subscribed(self, topic: str, now: float) -> None:
        """``topic`` is subscribed to from ``now`` on."""
        with self._lock:
            self._since[topic] = now

    def unsubscribed(self, topic: str) -> None:
        with self._lock:
            self._since[topic] = None

    def arrived(self, topic: str, now: float) -> bool:
        """Record a message of ``topic`` at ``now``; True if it is the first (of this
        timeline)."""
        with self._lock:
            self._last[topic] = now
            self._times[topic].append(now)
            first = self._first.get(topic) is None
            if first:
                self._first[topic] = now
        return first

    def restart(self, now: float) -> None:
        """The clock jumped back to ``now``: forget every arrival; what is subscribed
        counts as subscribed from ``now`` (else "subscribed -488 s ago" would follow)."""
        with self._lock:
            for topic in self._topics:
                if self._since[topic] is not None:
                    self._since[topic] = now
                self._first[topic] = None
                self._last[topic] = None
                self._times[topic].clear()

    # --- reading ---------------------------------------------------------------------

    def since(self, topic: str) -> float | None:
        """When ``topic`` was (last) subscribed to; None while it is not."""
        with self._lock:
            return self._since.get(topic)

    def first(self) -> dict[str, float | None]:
        """Topic -> its first message's time (None: nothing yet)."""
        with self._lock:
            return dict(self._first)

    def newest(self) -> dict[str, float | None]:
        """Topic -> its newest message's time (None: nothing yet)."""
        with self._lock:
            return dict(self._last)

    def silent(self) -> list[str]:
        """The subscribed topics that have sent nothing yet, in their given order."""
        with self._lock:
            return [
                t for t in self._topics if self._since[t] is not None and self._first[t] is None
            ]

    def rate(self, topic: str, now: float, window_s: float = 5.0) -> float:
        """Messages a second over the last ``window_s`` since subscribing: the intervals
        from the first of them to ``now`` (so it falls when messages stop); 0 with fewer
        than two, or while not subscribed."""
        with self._lock:
            since = self._since.get(topic)
            times = list(self._times.get(topic, ()))
        if since is None:
            return 0.0
        start = max(now - window_s, since)
        recent = [t for t in times if start <= t <= now]
        if len(recent) < 2 or now <= recent[0]:
            return 0.0
        return (len(recent) - 1) / (now - recent[0])
