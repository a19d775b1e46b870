"""Subscribers that cache the newest input: the ROS side of :class:`SensorSource`.

Threading contract (as py_trees_ros): each subscriber callback only converts its
message (:mod:`ros_adapter.conversions`) and stores the newest value under one lock;
:meth:`RosSensorSource.snapshot` copies them out on the tick thread, which alone
writes the blackboard. No domain logic runs in a callback.

Faces and sound are subscribed as ``rospy.AnyMsg`` and decoded by the type in the
connection header, so one subscriber accepts both the current and the older test
driver's types (``cssr_system/face_detection_msg_file`` or
``unit_tests/faceDetection``; ``std_msgs/Float32`` or ``Float64``), and a publisher of
a wrong type is reported instead of being dropped silently by an md5 mismatch. Joint
states come the same way: only the head's two positions are read from the bytes
(:mod:`ros_adapter.node.joint_state_wire`), and an unusual message is decoded whole.

Arrival times are the injected clock's (``rospy.get_time`` on the robot). Each
stimulus is dated back to its capture and given the head and base pose of that
instant by :class:`attention_bt.model.capture.SensorCache`: a face message by
``faceDetectionLatency`` (it has no header), a sound direction by
``soundLocalizationLatency``, a camera frame by its ``header.stamp``.

Problems with incoming data are logged per topic at most once per ``problem_period_s``
(with a count of what was suppressed), never once per message.

The camera is subscribed only while it is needed (:meth:`RosSensorSource.want_camera`,
decided by the node every tick from the mode and ``motionStimulus``:
:func:`camera_needed`), as image_transport
users expect: with no subscriber the driver sends nothing and no frame is decoded. The
subscription changes on a thread of its own, since rospy's registration with the master
blocks (and retries for as long as the master is away): never on the tick thread.

Every arrival is also kept in a short window (:meth:`RosSensorSource.arrival_rate`), for
the rates on ``/diagnostics`` (:mod:`ros_adapter.node.health`).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterable
from typing import Any

import genpy
import rospy
from cssr_system.msg import face_detection_msg_file
from geometry_msgs.msg import Pose2D as Pose2DMsg
from sensor_msgs.msg import Image, JointState
from std_msgs.msg import Float32, Float64

from attention_bt.model.arrivals import ArrivalRecords
from attention_bt.model.capture import SensorCache
from attention_bt.model.config import AttentionConfig, TopicMap
from attention_bt.model.geometry import CameraSpec
from attention_bt.model.latency import LatencyEstimate
from attention_bt.model.percepts import SensorSnapshot
from ros_adapter import conversions
from ros_adapter.node.joint_state_wire import HeadJointReader

REFERENCE_FRAME_BYTES = 640 * 480 * 3
"""One 640x480 rgb8 frame: the image subscriber's buffer holds at least two."""

INPUT_KEYS = ("JointStates", "FaceDetection", "SoundLocalization", "RobotPose")
"""Topic-file keys of the inputs besides the camera (whose key is the configured camera)."""

_SOUND_TYPES: dict[str, type[Any]] = {Float32._type: Float32, Float64._type: Float64}

CAMERA_MODES = frozenset({"scanning"})
"""The modes whose behaviours read camera frames (the ``image`` key: ``UpdateSaliency``)."""

MOTION_CAMERA_MODES = frozenset({"social"})
"""The modes that read camera frames for motion alone (``ChooseMotionTarget``, while
nobody is there to attend): they need the camera only while ``motionStimulus`` is on."""


def camera_needed(states: Iterable[str | None], verbose: bool, motion: bool = False) -> str | None:
    """Why the camera is needed, or None when it is not: one of ``states`` (the newest
    request and the one running) reads frames (scanning; social while ``motion``, the
    configuration's ``motionStimulus``, is on), or verbose mode draws on them
    (``/overtAttention/annotated``).

    Both states count, so a restart of scanning (``running`` is None for one tick) or
    a switch under way never drops the subscription for a tick.
    """
    for state in states:
        if state in CAMERA_MODES:
            return f"{state} reads frames"
        if motion and state in MOTION_CAMERA_MODES:
            return f"{state} watches for motion"
    return "verbose mode draws on them" if verbose else None


class _ProblemLog:
    """At most one warning per topic per period, saying how many were suppressed."""

    def __init__(self, period_s: float, warn: Callable[[str], None]) -> None:
        self._period = period_s
        self._warn = warn
        self._last: dict[str, float] = {}
        self._suppressed: dict[str, int] = {}
        self._once: set[str] = set()
        self._lock = threading.Lock()
        self.latest: dict[str, list[str]] = {}

    def report(self, topic: str, problems: list[str]) -> None:
        if not problems:
            return
        now = time.monotonic()
        with self._lock:
            self.latest[topic] = list(problems)
            last = self._last.get(topic)
            if last is not None and now - last < self._period:
                self._suppressed[topic] = self._suppressed.get(topic, 0) + 1
                return
            self._last[topic] = now
            suppressed = self._suppressed.pop(topic, 0)
        more = f" (and {suppressed} more such messages)" if suppressed else ""
        self._warn(f"{topic}: rejected or repaired input{more}: {'; '.join(problems)}")

    def latest_problems(self) -> dict[str, list[str]]:
        with self._lock:
            return {topic: list(p) for topic, p in self.latest.items()}

    def once(self, key: str, text: str) -> None:
        with self._lock:
            if key in self._once:
                return
            self._once.add(key)
        self._warn(text)


class RosSensorSource:
    """Implements :class:`attention_bt.ports.SensorSource` with rospy subscribers.

    ``__init__`` resolves the topic names (ConfigError naming the key if the topic
    file lacks one) and touches no middleware; :meth:`start` subscribes (after
    ``rospy.init_node``); :meth:`stop` unsubscribes.
    """

    def __init__(
        self,
        topics: TopicMap,
        config: AttentionConfig,
        clock: Callable[[], float] | None = None,
        *,
        problem_period_s: float = 5.0,
    ) -> None:
        self._camera: CameraSpec = config.camera_spec()
        self.topic_of: dict[str, str] = {key: topics.get(key) for key in INPUT_KEYS}
        self.topic_of[config.camera] = topics.get(config.camera)
        self._camera_key = config.camera
        self._clock = clock
        self._lock = threading.Lock()  # guards the camera's wish
        self._cache = SensorCache(
            config.face_detection_latency_s,
            config.sound_localization_latency_s,
            self._camera,
            config.x_offset_to_head_yaw,
        )
        self._arrivals = ArrivalRecords(self.topic_of.values())
        self._subscribers: list[Any] = []
        self._verbose = config.verbose_mode
        self._camera_sub: Any = None
        self._camera_wanted: bool | None = None  # None: not decided yet
        self._camera_mode = ""
        self._camera_switch = threading.Lock()  # serialises (un)subscribing the camera
        self._problems = _ProblemLog(problem_period_s, lambda text: rospy.logwarn(text))
        self.started_at: float | None = None
        self._joint_reader = HeadJointReader()

    # --- lifecycle -----------------------------------------------------------------

    def start(self, *, camera: bool = True) -> RosSensorSource:
        """Subscribe to every input (the camera too unless ``camera`` is False: then
        :meth:`want_camera` decides); returns self. Call once, after ``rospy.init_node``."""
        if self._subscribers:
            return self
        self.started_at = self._now()
        t = self.topic_of
        for key in INPUT_KEYS:
            self._arrivals.subscribed(t[key], self.started_at)
        self._subscribers = [
            rospy.Subscriber(t["JointStates"], rospy.AnyMsg, self._on_joints, queue_size=10),
            rospy.Subscriber(t["FaceDetection"], rospy.AnyMsg, self._on_faces, queue_size=10),
            rospy.Subscriber(t["SoundLocalization"], rospy.AnyMsg, self._on_sound, queue_size=10),
            rospy.Subscriber(t["RobotPose"], Pose2DMsg, self._on_pose, queue_size=10),
        ]
        if camera:
            with self._lock:
                self._camera_wanted = True
            self._apply_camera()
        return self

    def stop(self) -> None:
        """Unsubscribe (the cached values stay readable)."""
        subscribers, self._subscribers = self._subscribers, []
        for sub in subscribers:
            sub.unregister()
        with self._lock:
            self._camera_wanted = False
        self._apply_camera()

    # --- the camera, on demand -------------------------------------------------------

    @property
    def camera_topic(self) -> str:
        return self.topic_of[self._camera_key]

    def camera_wanted(self) -> tuple[bool, str]:
        """Whether the camera is wanted now, and the mode that decided it."""
        with self._lock:
            return bool(self._camera_wanted), self._camera_mode

    def want_camera(self, why: str | None, mode: str) -> None:
        """Subscribe to the camera while it is needed (``why``, from
        :func:`camera_needed`), else unsubscribe; ``mode``: the mode that decided it.

        Cheap when nothing changes (call it every tick); a change is logged once and
        carried out on a short-lived thread (rospy's registration blocks).
        """
        needed = why is not None
        with self._lock:
            self._camera_mode = mode
            if needed == self._camera_wanted:
                return
            self._camera_wanted = needed
        topic = self.camera_topic
        if needed:
            rospy.loginfo("camera %s: subscribing (%s)", topic, why)
        else:
            rospy.loginfo("camera %s: not subscribed (not needed in %s)", topic, mode)
        threading.Thread(target=self._apply_camera, name="camera subscription", daemon=True).start()

    def _apply_camera(self) -> None:
        """Make the camera subscription match the newest wish (one change at a time)."""
        topic = self.camera_topic
        with self._camera_switch:
            with self._lock:
                wanted = bool(self._camera_wanted)
            if wanted and self._camera_sub is None:
                width, height = self._camera.width, self._camera.height
                image_buffer = 2 * max(REFERENCE_FRAME_BYTES, width * height * 4) + 65536
                self._arrivals.subscribed(topic, self._now())
                self._camera_sub = rospy.Subscriber(
                    topic, Image, self._on_image, queue_size=1, buff_size=image_buffer
                )
            elif not wanted and self._camera_sub is not None:
                sub, self._camera_sub = self._camera_sub, None
                self._arrivals.unsubscribed(topic)
                sub.unregister()

    # --- SensorSource ----------------------------------------------------------------

    def face_latency(self) -> LatencyEstimate:
        """The face latency faces are dated with (measured, or the configured one)."""
        return self._cache.face_latency()

    def snapshot(self) -> SensorSnapshot:
        return self._cache.snapshot()

    def forget_all(self) -> None:
        """The clock jumped back: drop every cached reading and pose history, and
        start the arrival records on the new timeline (what is subscribed counts as
        subscribed now; nothing has arrived yet)."""
        self._cache.forget()
        now = self._now()
        self._arrivals.restart(now)
        self.started_at = now

    # --- start-up reporting ----------------------------------------------------------

    def arrivals(self) -> dict[str, float | None]:
        """Topic -> clock time of its latest message (None: nothing yet)."""
        return self._arrivals.newest()

    def first_arrivals(self) -> dict[str, float | None]:
        """Topic -> clock time of its first message (None: nothing yet)."""
        return self._arrivals.first()

    def waiting_for(self) -> list[str]:
        """Topics that have sent nothing yet, in a stable order (the camera only while
        it is wanted)."""
        with self._lock:
            camera_wanted = bool(self._camera_wanted)
        return [
            topic
            for topic, t in self._arrivals.first().items()
            if t is None and (topic != self.camera_topic or camera_wanted)
        ]

    def subscribed_since(self, topic: str) -> float | None:
        """Clock time the topic was (last) subscribed to; None while it is not."""
        return self._arrivals.since(topic)

    def arrival_rate(self, topic: str, now: float, window_s: float = 5.0) -> float:
        """Messages a second over the last ``window_s`` since subscribing
        (:meth:`ArrivalRecords.rate`)."""
        return self._arrivals.rate(topic, now, window_s)

    def log_waiting(self) -> list[str]:
        """Log ``waiting for /a, /b ...`` if anything is still silent; return those topics."""
        missing = self.waiting_for()
        if missing:
            since = self._now() - (self.started_at or self._now())
            rospy.loginfo("waiting for %s (%.1f s so far)", ", ".join(missing), since)
        return missing

    def problems(self) -> dict[str, list[str]]:
        """Topic -> the problems of its latest rejected or repaired message."""
        return self._problems.latest_problems()

    # --- callbacks: convert and cache only ------------------------------------------

    def _now(self) -> float:
        clock = self._clock or rospy.get_time
        return float(clock())

    def _arrived(self, topic: str, now: float) -> None:
        """Record an arrival; log a first one."""
        if self._arrivals.arrived(topic, now):
            start = self._arrivals.since(topic) or self.started_at
            since = now - start if start is not None else 0.0
            rospy.loginfo("got %s after %.1f s", topic, since)

    def _decode(self, topic: str, raw: Any, classes: Iterable[type[Any]]) -> Any | None:
        classes = tuple(classes)
        if not isinstance(raw, rospy.AnyMsg):
            # rospy shares one subscription per topic and process: if a typed
            # subscriber came first, its class decodes for us too.
            if isinstance(raw, classes):
                return raw
            self._problems.report(topic, [f"unexpected message class {type(raw).__name__}"])
            return None
        header = getattr(raw, "_connection_header", None) or {}
        wire_type, md5 = header.get("type", "?"), header.get("md5sum", "?")
        for cls in classes:
            if cls._type == wire_type:
                if cls._md5sum != md5:
                    self._problems.report(
                        topic, [f"type {wire_type} with md5sum {md5}, expected {cls._md5sum}"]
                    )
                    return None
                try:
                    return cls().deserialize(raw._buff)
                except (genpy.DeserializationError, ValueError, TypeError) as err:
                    self._problems.report(topic, [f"cannot decode {wire_type}: {err}"])
                    return None
        names = ", ".join(cls._type for cls in classes)
        self._problems.report(topic, [f"unexpected type {wire_type} (expected {names})"])
        return None

    def _on_faces(self, raw: Any) -> None:
        topic = self.topic_of["FaceDetection"]
        msg = self._decode(topic, raw, (face_detection_msg_file, conversions.legacy_face_class()))
        now = self._now()
        self._arrived(topic, now)
        if msg is None:
            return
        frame, problems = conversions.faces_from_msg(msg, self._camera, now, None)
        self._cache.put_faces(frame.faces, now)
        self._problems.report(topic, problems)

    def _on_sound(self, raw: Any) -> None:
        topic = self.topic_of["SoundLocalization"]
        msg = self._decode(topic, raw, _SOUND_TYPES.values())
        now = self._now()
        self._arrived(topic, now)
        if msg is None:
            return
        voice, problems = conversions.voice_from_msg(msg.data, now, None)
        if voice is not None:
            self._cache.put_voice(voice.yaw, now)
        self._problems.report(topic, problems)

    def _on_joints(self, raw: Any) -> None:
        topic = self.topic_of["JointStates"]
        now = self._now()
        self._arrived(topic, now)
        head = None
        if isinstance(raw, rospy.AnyMsg) and _is_joint_state(raw):
            head = self._joint_reader.head(raw._buff)  # the two joints, not all 20
        if head is None:  # anything unusual: decoded whole, and said what is wrong
            msg = self._decode(topic, raw, (JointState,))
            if msg is None:
                return
            head = conversions.head_from_joint_state(msg)
            if head is None:
                self._problems.report(topic, [conversions.joint_state_problem(msg)])
                return
        self._cache.put_joints(head, now)

    def _on_pose(self, msg: Any) -> None:
        topic = self.topic_of["RobotPose"]
        pose = conversions.pose_from_msg(msg)
        now = self._now()
        self._arrived(topic, now)
        if pose is not None:
            self._cache.put_pose(pose, now)
        else:
            self._problems.report(
                topic, [f"pose ({msg.x}, {msg.y}, {msg.theta} deg) is not finite"]
            )

    def _on_image(self, msg: Any) -> None:
        topic = self.topic_of[self._camera_key]
        pixels, problems = conversions.image_from_msg(msg, self._camera)
        now = self._now()
        self._arrived(topic, now)
        if pixels is not None:
            self._cache.put_image(pixels, now, _stamp_seconds(msg))
        size = conversions.image_size_problem(int(msg.width), int(msg.height), self._camera)
        if pixels is not None and size is not None:
            # A usable frame of another size: said once per size (the caller decides).
            self._problems.once(f"{topic} {msg.width}x{msg.height}", f"{topic}: {size}")
            problems = [p for p in problems if p != size]
        self._problems.report(topic, problems)


def _is_joint_state(raw: Any) -> bool:
    """A raw message's connection says sensor_msgs/JointState with its md5sum."""
    header = getattr(raw, "_connection_header", None) or {}
    return bool(
        header.get("type") == JointState._type and header.get("md5sum") == JointState._md5sum
    )


def _stamp_seconds(msg: Any) -> float | None:
    """The capture time in an image's header (seconds), None if it is unset or bad."""
    try:
        stamp = float(msg.header.stamp.to_sec())
    except (AttributeError, TypeError, ValueError):
        return None
    return stamp if stamp > 0.0 else None
