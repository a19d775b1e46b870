"""py_trees behaviours for a behaviour controller that talks to a running attention node.

- :class:`SetAttentionMode` calls ``/overtAttention/set_mode`` (RUNNING until the reply,
  which comes on a worker thread, so the controller's tick never blocks).
- :class:`WaitForAttentionStatus` waits for ``/overtAttention/mode`` to show a value,
  with a timeout; :func:`is_mutual_gaze_discovered`, :func:`is_visitor_discovered` and
  :func:`is_visitor_present` are the checks behaviorController makes.
- :class:`WaitForAttentionEvent` waits for an event on ``/overtAttention/events``
  (``attention_msgs/AttentionEvent``: a person tracked or lost, engaged or not, a gaze
  shift started or done, a search's outcome), of one person if asked, with a timeout;
  :func:`wait_for_person_tracked`, :func:`wait_for_person_lost`,
  :func:`wait_for_engaged`, :func:`wait_for_gaze_done` and :func:`wait_for_seek_outcome`
  build the usual ones.

The controller initialises rospy (``rospy.init_node``) before ``tree.setup()``;
``setup()`` raises if the node's service does not appear within its timeout.
See ``docs/behaviour-controller.md`` for an example tree.
"""

from __future__ import annotations

import math
import threading
import time
from collections import deque
from typing import Any

import py_trees
from py_trees.common import Status

from attention_bt.events import (
    ENGAGED,
    GAZE_SHIFT_DONE,
    KINDS,
    PERSON_LOST,
    PERSON_TRACKED,
    SEEK_FAILED,
    SEEK_FOUND,
    AttentionEvent,
)
from attention_bt.model.geometry import HeadAngles

SET_MODE = "/overtAttention/set_mode"
MODE_TOPIC = "/overtAttention/mode"
EVENTS_TOPIC = "/overtAttention/events"


class SetAttentionMode(py_trees.behaviour.Behaviour):
    """Asks the attention node for a mode. SUCCESS when it answers 1, FAILURE on 0,
    on timeout or when the service is gone; the reason is in the feedback message."""

    def __init__(
        self,
        state: str,
        location: tuple[float, float, float] = (0.0, 0.0, 0.0),
        name: str | None = None,
        timeout_s: float = 5.0,
    ) -> None:
        super().__init__(name=name or f"Attention: {state}")
        self.state = state
        self.location = location
        self.timeout_s = timeout_s
        self._proxy: Any = None
        self._lock = threading.Lock()
        self._reply: int | str | None = None
        self._started = 0.0

    def setup(self, **kwargs: Any) -> None:
        import rospy
        from cssr_system.srv import setMode

        timeout = float(kwargs.get("timeout", self.timeout_s) or self.timeout_s)
        try:
            rospy.wait_for_service(SET_MODE, timeout=timeout)
        except rospy.ROSException as err:
            raise RuntimeError(f"{self.name}: {SET_MODE} not available: {err}") from None
        self._proxy = rospy.ServiceProxy(SET_MODE, setMode)

    def initialise(self) -> None:
        with self._lock:
            self._reply = None
        self._started = time.monotonic()
        threading.Thread(target=self._call, daemon=True, name=f"{self.name} call").start()

    def _call(self) -> None:
        try:
            reply: int | str = int(self._proxy(self.state, *self.location).mode_set_success)
        except Exception as err:  # any middleware failure becomes a FAILURE with reason
            reply = f"call failed: {err}"
        with self._lock:
            self._reply = reply

    def update(self) -> Status:
        with self._lock:
            reply = self._reply
        if reply is None:
            if time.monotonic() - self._started > self.timeout_s:
                self.feedback_message = f"no reply within {self.timeout_s:.0f} s"
                return Status.FAILURE
            self.feedback_message = f"asking for {self.state}"
            return Status.RUNNING
        if reply == 1:
            self.feedback_message = f"attention is now {self.state}"
            return Status.SUCCESS
        self.feedback_message = reply if isinstance(reply, str) else f"{self.state} refused (0)"
        return Status.FAILURE


class WaitForAttentionStatus(py_trees.behaviour.Behaviour):
    """RUNNING until ``/overtAttention/mode`` shows ``state`` with a value in ``success``
    (SUCCESS) or in ``failure`` (FAILURE); FAILURE after ``timeout_s``. Only statuses
    published after the behaviour starts count."""

    def __init__(
        self,
        state: str,
        success: tuple[int, ...] = (2,),
        failure: tuple[int, ...] = (),
        timeout_s: float = math.inf,
        name: str | None = None,
    ) -> None:
        super().__init__(name=name or f"Wait for {state}/{'|'.join(map(str, success))}")
        self.state = state
        self.success = success
        self.failure = failure
        self.timeout_s = timeout_s
        self._lock = threading.Lock()
        self._latest: tuple[str, int, float] | None = None
        self._started = 0.0
        self._subscriber: Any = None

    def setup(self, **kwargs: Any) -> None:
        import rospy
        from cssr_system.msg import Status as StatusMsg

        self._subscriber = rospy.Subscriber(MODE_TOPIC, StatusMsg, self._on_status, queue_size=10)

    def _on_status(self, msg: Any) -> None:
        with self._lock:
            self._latest = (str(msg.state), int(msg.value), time.monotonic())

    def initialise(self) -> None:
        self._started = time.monotonic()

    def update(self) -> Status:
        with self._lock:
            latest = self._latest
        waited = time.monotonic() - self._started
        if latest is not None and latest[2] >= self._started:
            state, value, _ = latest
            if state == self.state and value in self.success:
                self.feedback_message = f"{state}/{value} after {waited:.1f} s"
                return Status.SUCCESS
            if state == self.state and value in self.failure:
                self.feedback_message = f"{state}/{value}: failed after {waited:.1f} s"
                return Status.FAILURE
        if waited > self.timeout_s:
            self.feedback_message = f"no {self.state}/{self.success} within {self.timeout_s:.0f} s"
            return Status.FAILURE
        seen = f"{latest[0]}/{latest[1]}" if latest else "nothing yet"
        self.feedback_message = f"waiting ({seen}, {waited:.1f} s)"
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID:
            self.feedback_message = "stopped waiting"


def is_mutual_gaze_discovered(timeout_s: float = 120.0) -> WaitForAttentionStatus:
    """behaviorController's check: seeking/2 is SUCCESS, seeking/3 FAILURE."""
    return WaitForAttentionStatus("seeking", (2,), (3,), timeout_s, "Mutual gaze discovered?")


def is_visitor_discovered(timeout_s: float = math.inf) -> WaitForAttentionStatus:
    """behaviorController's check: scanning/2 (a person with mutual gaze seen)."""
    return WaitForAttentionStatus("scanning", (2,), (), timeout_s, "Visitor discovered?")


def is_visitor_present(timeout_s: float = 10.0) -> WaitForAttentionStatus:
    """behaviorController's check: social/2 within 10 s (engaged with a person)."""
    return WaitForAttentionStatus("social", (2,), (), timeout_s, "Visitor present?")


def event_from_msg(msg: Any) -> AttentionEvent:
    """The core event an ``attention_msgs/AttentionEvent`` carries."""
    stamp = msg.header.stamp.to_sec()
    direction = HeadAngles(float(msg.yaw), float(msg.pitch))
    return AttentionEvent(str(msg.kind), stamp, str(msg.person), direction)


class WaitForAttentionEvent(py_trees.behaviour.Behaviour):
    """RUNNING until an event of ``kind`` (of ``person``, if given) arrives on
    ``/overtAttention/events`` after the behaviour started: SUCCESS, the event in
    :attr:`event`. An event of a kind in ``failure`` (of that person, if given) first is
    FAILURE (also in :attr:`event`), and so is ``timeout_s`` without either. Events are
    cached by the subscriber's callback under a lock and consumed in ``update()``: a
    tick never waits. Events that arrived before ``initialise()`` do not count.
    """

    CACHE = 200  # events kept between two ticks (the node publishes a few a second)

    def __init__(
        self,
        kind: str,
        person: str | None = None,
        timeout_s: float = math.inf,
        failure: tuple[str, ...] = (),
        name: str | None = None,
    ) -> None:
        unknown = [k for k in (kind, *failure) if k not in KINDS]
        if unknown:
            raise ValueError(f"WaitForAttentionEvent: unknown kind {unknown[0]!r}: not in {KINDS}")
        of = f" of {person}" if person else ""
        super().__init__(name=name or f"Wait for {kind}{of}")
        self.kind = kind
        self.person = person
        self.timeout_s = timeout_s
        self.failure = failure
        self.event: AttentionEvent | None = None
        self._lock = threading.Lock()
        self._cache: deque[tuple[float, AttentionEvent]] = deque(maxlen=self.CACHE)
        self._started = 0.0
        self._seen = 0
        self._last: AttentionEvent | None = None
        self._subscriber: Any = None

    def setup(self, **kwargs: Any) -> None:
        import rospy
        from attention_msgs.msg import AttentionEvent as EventMsg

        self._subscriber = rospy.Subscriber(
            EVENTS_TOPIC, EventMsg, self._on_event, queue_size=self.CACHE
        )

    def _on_event(self, msg: Any) -> None:
        event = event_from_msg(msg)
        with self._lock:
            self._cache.append((time.monotonic(), event))

    def initialise(self) -> None:
        self._started = time.monotonic()
        self.event = None
        self._seen = 0
        self._last = None
        with self._lock:
            self._cache.clear()

    def _concerns(self, event: AttentionEvent) -> bool:
        return self.person is None or event.person == self.person

    def update(self) -> Status:
        with self._lock:
            arrived = [e for t, e in self._cache if t >= self._started]
            self._cache.clear()
        waited = time.monotonic() - self._started
        for event in arrived:
            self._seen += 1
            self._last = event
            if event.kind == self.kind and self._concerns(event):
                self.event = event
                self.feedback_message = f"{event.describe()} after {waited:.1f} s"
                return Status.SUCCESS
            if event.kind in self.failure and self._concerns(event):
                self.event = event
                self.feedback_message = f"{event.describe()} first: failed after {waited:.1f} s"
                return Status.FAILURE
        of = f" of {self.person}" if self.person else ""
        others = f"{self._seen} other event{'' if self._seen == 1 else 's'}"
        if self._last is not None:
            others += f", last {self._last.describe()}"
        if waited > self.timeout_s:
            self.feedback_message = f"no {self.kind}{of} within {self.timeout_s:g} s ({others})"
            return Status.FAILURE
        self.feedback_message = f"waiting for {self.kind}{of} ({waited:.1f} s; {others})"
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID:
            self.feedback_message = "stopped waiting"


def wait_for_person_tracked(
    person: str | None = None, timeout_s: float = math.inf
) -> WaitForAttentionEvent:
    """SUCCESS when a face (``person``'s, if given) is first seen."""
    return WaitForAttentionEvent(PERSON_TRACKED, person, timeout_s, name="Person tracked?")


def wait_for_person_lost(
    person: str | None = None, timeout_s: float = math.inf
) -> WaitForAttentionEvent:
    """SUCCESS when a tracked face (``person``'s, if given) has been unseen for 1 s."""
    return WaitForAttentionEvent(PERSON_LOST, person, timeout_s, name="Person lost?")


def wait_for_engaged(person: str | None = None, timeout_s: float = 10.0) -> WaitForAttentionEvent:
    """SUCCESS when social mode engages with someone (``person``, if given)."""
    return WaitForAttentionEvent(ENGAGED, person, timeout_s, name="Engaged?")


def wait_for_gaze_done(timeout_s: float = 10.0) -> WaitForAttentionEvent:
    """SUCCESS when the next head move ends (arrived, or cancelled by a mode switch)."""
    return WaitForAttentionEvent(GAZE_SHIFT_DONE, None, timeout_s, name="Gaze shift done?")


def wait_for_seek_outcome(timeout_s: float = 120.0) -> WaitForAttentionEvent:
    """Seeking's end: ``seek_found`` SUCCESS, ``seek_failed`` FAILURE."""
    return WaitForAttentionEvent(
        SEEK_FOUND, None, timeout_s, failure=(SEEK_FAILED,), name="Seek found?"
    )
