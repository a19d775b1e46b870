"""``/overtAttention/look_at``: look at a ``geometry_msgs/PointStamped`` given in any frame.

The point is transformed with tf2 into the configured ``worldFrame`` (default
``odom``: the frame ``/robotLocalization/pose`` is in) and queued as a location
request, so location mode carries it out exactly as it does a ``set_mode location``
request. A point that cannot be transformed (an empty or unknown frame, no transform
within :data:`TRANSFORM_TIMEOUT_S`, a coordinate that is not finite) is refused: the
reason is logged and nothing changes.

While the running request is the one a look_at point made, the tick thread publishes
its own status on ``/overtAttention/look_at/status`` (``cssr_system/Status``): state
``look_at`` and location mode's value (1 working, 2 on target, 3 cannot aim;
``docs/interfaces.md``). ``/overtAttention/mode`` is untouched: it reports
``location`` as for any location request.

Threading contract, as :mod:`ros_adapter.node.mode_service`: the subscriber callback only
validates, transforms and queues (:meth:`LookAtInput.handle`, on rospy's thread for
this subscriber; the tf2 lookup waits there, never on the tick thread); the tick thread
calls :meth:`LookAtInput.publish` once a tick. The pure parts (:func:`frame_name`,
:func:`finite_point`, :func:`look_at_status`) need no ROS.

Frames: a header's ``frame_id`` may carry tf1's leading ``/`` (dropped). On the robot
naoqi_driver publishes the TF tree (``odom`` -> ``base_link`` -> the head and
cameras); the simulator publishes ``odom`` -> ``base_link`` (:mod:`ros_adapter.sim.node`).
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass
from typing import Any

import rospy
import tf2_geometry_msgs  # noqa: F401  (registers PointStamped with tf2_ros)
import tf2_ros
from cssr_system.msg import Status as StatusMsg
from geometry_msgs.msg import PointStamped
from std_msgs.msg import Header

from attention_bt.blackboard import AttentionStatus
from attention_bt.model.modes import ModeInbox, ModeRejected, ModeRequest

LOOK_AT_TOPIC = "/overtAttention/look_at"
LOOK_AT_STATUS_TOPIC = "/overtAttention/look_at/status"
LOOK_AT_STATE = "look_at"
TRANSFORM_TIMEOUT_S = 0.2
"""How long a point waits for its transform (s): TF at 10 Hz or more arrives in time."""

Point3 = tuple[float, float, float]


class LookAtRefused(ValueError):
    """A look_at point that is not carried out (the reason is the message)."""


# --- the pure parts ----------------------------------------------------------------------


def frame_name(frame_id: object) -> str:
    """A header's ``frame_id`` as tf2 names frames (tf1's leading ``/`` dropped)."""
    name = frame_id.strip().lstrip("/") if isinstance(frame_id, str) else ""
    if not name:
        raise LookAtRefused(f"no frame: header.frame_id is {frame_id!r}")
    if any(c.isspace() for c in name):
        raise LookAtRefused(f"frame {frame_id!r} is not a frame name (it has spaces)")
    return name


def finite_point(x: float, y: float, z: float, frame: str) -> Point3:
    """The point as floats, or :class:`LookAtRefused` if a coordinate is not finite."""
    coords = (x, y, z)
    if not all(isinstance(c, (int, float)) and math.isfinite(c) for c in coords):
        raise LookAtRefused(f"point ({x}, {y}, {z}) in '{frame}' is not finite")
    return float(x), float(y), float(z)


def look_at_status(look_at_seq: int | None, mode: object, status: object) -> AttentionStatus | None:
    """What ``/overtAttention/look_at/status`` carries this tick, or None (nothing).

    Something only while the newest request (``mode``) is the look_at one (its
    sequence number ``look_at_seq``) and the tree reports location mode for it: then
    ``look_at`` with location's value (1 working, 2 on target, 3 cannot aim).
    """
    if look_at_seq is None or not isinstance(mode, ModeRequest) or mode.seq != look_at_seq:
        return None
    if not isinstance(status, AttentionStatus) or status.state != "location":
        return None
    return AttentionStatus(LOOK_AT_STATE, int(status.value))


@dataclass(frozen=True)
class LookAtRequest:
    """An accepted point: where it was given and where it is in the world frame."""

    seq: int
    frame: str
    point: Point3
    world: Point3


def _where(p: Point3) -> str:
    return f"({p[0]:.2f}, {p[1]:.2f}, {p[2]:.2f})"


# --- the ROS side ------------------------------------------------------------------------


class LookAtInput:
    """Subscribes to look_at points, queues them in ``inbox``, publishes their status.

    ``__init__`` takes configuration only; :meth:`start` (after ``rospy.init_node``)
    makes the tf2 buffer and its listener (unless ``buffer`` is given: anything with
    tf2_ros.Buffer's ``transform``), the subscriber and the status publisher;
    :meth:`shutdown` withdraws them.
    """

    def __init__(
        self,
        inbox: ModeInbox,
        world_frame: str,
        *,
        topic: str = LOOK_AT_TOPIC,
        status_topic: str = LOOK_AT_STATUS_TOPIC,
        timeout_s: float = TRANSFORM_TIMEOUT_S,
        buffer: Any = None,
    ) -> None:
        self.inbox = inbox
        self.world_frame = world_frame
        self.topic = topic
        self.status_topic = status_topic
        self.timeout_s = timeout_s
        self._lock = threading.Lock()
        self._seq: int | None = None
        self.last_request: LookAtRequest | None = None
        self.last_refusal: str | None = None
        self._buffer: Any = buffer  # a tf2_ros.Buffer (a test may give its own)
        self._listener: Any = None
        self._sub: Any = None
        self._pub: Any = None

    def start(self) -> LookAtInput:
        if self._sub is None:
            if self._buffer is None:
                self._buffer = tf2_ros.Buffer(debug=False)  # debug: a ~tf2_frames service
                self._listener = tf2_ros.TransformListener(self._buffer)
            self._pub = rospy.Publisher(self.status_topic, StatusMsg, queue_size=10)
            self._sub = rospy.Subscriber(self.topic, PointStamped, self.handle, queue_size=10)
        return self

    def shutdown(self) -> None:
        for handle in (self._sub, self._pub, self._listener):
            if handle is not None:
                handle.unregister()
        self._sub = self._pub = self._listener = None

    def handle(self, msg: Any) -> None:
        """The subscriber callback: transform and queue the point, or log why not."""
        try:
            frame = frame_name(msg.header.frame_id)
            p = msg.point
            point = finite_point(p.x, p.y, p.z, frame)
            world = self._to_world(msg, frame)
            with self._lock:  # the tick reads the sequence number with the request
                request = self.inbox.put("location", *world)
                self._seq = request.seq
        except (LookAtRefused, ModeRejected) as err:
            self.last_refusal = str(err)
            rospy.logwarn("look_at refused: %s", err)
            return
        self.last_request = LookAtRequest(request.seq, frame, point, world)
        rospy.loginfo(
            "look_at %s m in '%s' = %s m in '%s' accepted (request %d)",
            _where(point),
            frame,
            _where(world),
            self.world_frame,
            request.seq,
        )

    def _to_world(self, msg: Any, frame: str) -> Point3:
        header = Header(seq=msg.header.seq, stamp=msg.header.stamp, frame_id=frame)
        stamped = PointStamped(header=header, point=msg.point)
        try:
            out = self._buffer.transform(
                stamped, self.world_frame, timeout=rospy.Duration(self.timeout_s)
            )
        except tf2_ros.TransformException as err:
            detail = " ".join(str(err).split()) or type(err).__name__
            raise LookAtRefused(
                f"no transform from '{frame}' to '{self.world_frame}' within "
                f"{self.timeout_s:g} s: {detail}"
            ) from None
        q = out.point
        return finite_point(q.x, q.y, q.z, self.world_frame)

    def publish(self, mode: object, status: object) -> None:
        """On the tick thread: the look_at status, while the look_at request runs."""
        with self._lock:
            seq = self._seq
        out = look_at_status(seq, mode, status)
        if out is not None and self._pub is not None:
            self._pub.publish(StatusMsg(state=out.state, value=out.value))
