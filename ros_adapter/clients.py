"""py_trees behaviours for a behaviour controller that talks to a running attention node.

- :class:`SetAttentionMode` calls ``/overtAttention/set_mode`` (RUNNING until the reply,
  which comes on a worker thread, so the controller's tick never blocks).
- :class:`WaitForAttentionStatus` waits for ``/overtAttention/mode`` to show a value,
  with a timeout; :func:`is_mutual_gaze_discovered`, :func:`is_visitor_discovered` and
  :func:`is_visitor_present` are the checks behaviorController makes.

The controller initialises rospy (``rospy.init_node``) before ``tree.setup()``;
``setup()`` raises if the node's service does not appear within its timeout.
See ``docs/behaviour-controller.md`` for an example tree.
"""

from __future__ import annotations

import math
import threading
import time
from typing import Any

import py_trees
from py_trees.common import Status

SET_MODE = "/overtAttention/set_mode"
MODE_TOPIC = "/overtAttention/mode"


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
