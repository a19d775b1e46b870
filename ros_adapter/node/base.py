"""The base as a geometry_msgs/Twist publisher: the ROS side of :class:`BasePort`.

What a Twist means is configuration (``baseTopicSemantics``):

- ``moveto`` (``/pepper_dcm/cmd_moveto`` on the robot, ALMotion moveTo): one message
  per :meth:`TwistBasePort.rotate`, ``angular.z`` = the relative angle in radians.
- ``velocity`` (``/cmd_vel``): ``angular.z = +-w`` republished at 10 Hz from a
  ``rospy.Timer`` for ``|angle| / w`` seconds (a one-shot timer ends it on time),
  then one zero Twist. :meth:`stop` publishes zero and ends the timers.

The publisher is not latched: a late subscriber (a restarted driver) must never
receive an old displacement and turn the robot again.
"""

from __future__ import annotations

import math
import threading
from typing import Any

import rospy
from geometry_msgs.msg import Twist

from attention_bt.model.config import BASE_SEMANTICS
from ros_adapter.conversions import rotation_duration, twist_for_rotation


class TwistBasePort:
    """Implements :class:`attention_bt.ports.BasePort` by publishing Twists on ``topic``.

    ``__init__`` checks the configuration (ValueError naming the bad value) and touches
    no middleware; :meth:`start` advertises the topic after ``rospy.init_node``.
    """

    def __init__(
        self,
        topic: str,
        semantics: str,
        angular_velocity: float,
        *,
        rate_hz: float = 10.0,
    ) -> None:
        if semantics not in BASE_SEMANTICS:
            raise ValueError(f"TwistBasePort: semantics '{semantics}' (one of {BASE_SEMANTICS})")
        if not (math.isfinite(angular_velocity) and angular_velocity > 0.0):
            raise ValueError(f"TwistBasePort: angular_velocity {angular_velocity!r} must be > 0")
        if not (math.isfinite(rate_hz) and rate_hz > 0.0):
            raise ValueError(f"TwistBasePort: rate_hz {rate_hz!r} must be > 0")
        self.topic = topic
        self.semantics = semantics
        self.angular_velocity = angular_velocity
        self._period = 1.0 / rate_hz
        self._lock = threading.Lock()
        self._pub: Any = None
        self._repeat: Any = None  # rospy.Timer republishing the velocity
        self._finish: Any = None  # one-shot rospy.Timer ending the rotation
        self._generation = 0
        self.last_command = "no rotation yet"

    def start(self) -> TwistBasePort:
        """Advertise the Twist topic; returns self."""
        if self._pub is None:
            self._pub = rospy.Publisher(self.topic, Twist, queue_size=10)
        return self

    @property
    def subscriber_count(self) -> int:
        return 0 if self._pub is None else int(self._pub.get_num_connections())

    @property
    def rotating(self) -> bool:
        """A velocity rotation is under way (always False for ``moveto``)."""
        with self._lock:
            return self._repeat is not None

    # --- BasePort --------------------------------------------------------------------

    def rotate(self, angle: float) -> None:
        """Turn by ``angle`` radians (CCW positive), relative. Non-finite: ignored, logged."""
        if not math.isfinite(angle):
            rospy.logwarn("base rotation %r is not finite: ignored", angle)
            return
        if self._pub is None:
            rospy.logwarn("base port not started: rotation of %.3f rad dropped", angle)
            return
        twist = twist_for_rotation(angle, self.semantics, self.angular_velocity)
        if self.semantics == "moveto":
            self._pub.publish(twist)
            self.last_command = f"moveTo {angle:+.3f} rad"
            return
        duration = rotation_duration(angle, self.angular_velocity)
        with self._lock:
            self._end_timers()
            self._generation += 1
            generation = self._generation
            if duration <= 0.0:
                self._pub.publish(Twist())
                self.last_command = "zero rotation"
                return
            self._pub.publish(twist)
            self._repeat = rospy.Timer(
                rospy.Duration.from_sec(self._period),
                lambda _event: self._republish(generation, twist),
            )
            self._finish = rospy.Timer(
                rospy.Duration.from_sec(duration),
                lambda _event: self._end(generation),
                oneshot=True,
            )
            self.last_command = (
                f"turning {angle:+.3f} rad at {twist.angular.z:+.2f} rad/s for {duration:.2f} s"
            )

    def stop(self) -> None:
        """Stop any base motion: end the timers and publish a zero Twist."""
        with self._lock:
            self._generation += 1
            self._end_timers()
            if self._pub is not None:
                self._pub.publish(Twist())
            self.last_command = "stopped"

    # --- timers ------------------------------------------------------------------------

    def _end_timers(self) -> None:
        """Call with the lock held."""
        for timer in (self._repeat, self._finish):
            if timer is not None:
                timer.shutdown()
        self._repeat = self._finish = None

    def _republish(self, generation: int, twist: Any) -> None:
        with self._lock:
            if generation == self._generation and self._pub is not None:
                self._pub.publish(twist)

    def _end(self, generation: int) -> None:
        with self._lock:
            if generation != self._generation:
                return
            self._end_timers()
            if self._pub is not None:
                self._pub.publish(Twist())
            self.last_command = "rotation done"
