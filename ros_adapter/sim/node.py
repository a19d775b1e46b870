"""The simulator's ROS node: the ROS-free models wired to topics and an action server.

One loop thread at 50 Hz steps the head and base models and publishes, each at its
own rate: ``/joint_states`` (50 Hz), the pose (20 Hz), face detections and camera
frames (camera rate, 10 Hz by default; frames only while someone subscribes, with
the scenario's objects drawn in), the sound direction (5 Hz while someone speaks) and
the ground truth (10 Hz, also as JSON lines to ``log_path``; it lists the people and
the objects). Subscriber and action callbacks only hand their message to the
models under one lock.

The robot as it is (:class:`attention_bt.sim.realism.Realism`, from the scenario, or
all off with ``SimOptions.ideal``): face detections, frames and sound directions are
*captured* on the loop's tick (the world, head and base then) and *published* later,
from delay lines: a face message ``face_latency_s`` (+ jitter) after its capture, or
never when the detector model misses it (with false positives and label changes as
that model says); a camera frame is rendered at capture, stamped with the capture time
plus ``frame_stamp_error_s`` (``header.stamp``) and published ``frame_latency_s`` later
(face messages carry no stamp); faces and frames are projected with the world camera's
true fields of view and distortion (``fov_scale``, ``distortion_k1``:
:class:`attention_bt.sim.lens.Lens`), while the node keeps its configured model; a sound direction
``sound_latency_s`` later. The loop wakes for each message's due time, so delays are
not rounded to its period. The head model lags its trajectory by
``head_time_constant_s``; ``/joint_states`` pauses now and then if
``joint_state_pauses``. The ground truth stays the true world now, with a ``realism``
entry: the settings and counters of what was captured, dropped, faked and relabelled.
With every effect off the node behaves as it did before these effects existed.

A head controller that misbehaves (``head_fault``: :mod:`attention_bt.sim.head_faults`)
aborts, rejects or ignores goals during its window, or its action server vanishes
(shut down, then a new one started); the ground truth's ``head_fault`` says when the
window opened and closed and how many goals it spoiled. A goal with every point in the
past is rejected, as joint_trajectory_controller does, and the running goal goes on
(:meth:`attention_bt.sim.head.HeadModel.start`).

Threading contract: ``self._lock`` guards the head and base models and the fault. The action
server's callbacks run holding actionlib's own locks and then take ``self._lock``;
the loop takes actionlib's locks before ``self._lock`` when it finishes a goal, so the
order is always actionlib first.

Topics (keys of the topics file): Head (action server), Wheels (Twist in), RobotPose,
JointStates, FaceDetection, SoundLocalization, and the camera's key for frames; plus
the ground truth, ``/attention_sim/ground_truth`` by default (std_msgs/String, JSON).
TF (``/tf``, tf2_ros.TransformBroadcaster): ``odom`` -> ``base_link`` from the base
model's pose (the pose on RobotPose), at the pose rate with the same stamp; the names
are ``SimOptions.odom_frame`` and ``base_frame``. No head or camera frame: the head
moves, and the node aims from joint states and its own kinematics.
"""

from __future__ import annotations

import json
import math
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

import actionlib
import numpy as np
import numpy.typing as npt
import rospy
import tf2_ros
from control_msgs.msg import (
    FollowJointTrajectoryAction,
    FollowJointTrajectoryFeedback,
    FollowJointTrajectoryResult,
)
from cssr_system.msg import face_detection_msg_file
from geometry_msgs.msg import Point, Pose2D, TransformStamped, Twist
from sensor_msgs.msg import Image, JointState
from std_msgs.msg import Float32, String
from trajectory_msgs.msg import JointTrajectoryPoint

from attention_bt.model.config import AttentionConfig, TopicMap
from attention_bt.sim.base import BaseModel
from attention_bt.sim.camera import Panorama, SimCamera
from attention_bt.sim.head import JOINTS, HeadModel, TrajectoryGoal, TrajectoryPoint
from attention_bt.sim.head_faults import CLOSED, OPENED, RUN, HeadFault
from attention_bt.sim.lens import Lens
from attention_bt.sim.realism import (
    DelayLine,
    Detection,
    FaceDetector,
    JointStatePauses,
    Realism,
    generator,
    with_overrides,
)
from attention_bt.sim.world import ObjectView, PersonView, Scenario, World, ground_truth
from ros_adapter.sim import GROUND_TRUTH_TOPIC

TICK_HZ = 50.0


@dataclass(frozen=True)
class SimOptions:
    """What ``attention-sim`` is asked for on its command line."""

    camera: str = "RealSenseCamera"
    base_semantics: str = "moveto"
    camera_rate: float = 10.0
    sound_rate: float = 5.0
    sound_noise_deg: float = 10.0
    joint_state_rate: float = 50.0
    pose_rate: float = 20.0
    truth_rate: float = 10.0
    seed: int | None = None
    log_path: str | None = None
    truth_topic: str = GROUND_TRUTH_TOPIC
    odom_frame: str = "odom"
    base_frame: str = "base_link"
    """The TF frames of the pose (``odom``) and of the base (``base_link``)."""
    ideal: bool = False
    """Every realism effect off, whatever the scenario says (``--ideal``)."""
    realism_overrides: tuple[str, ...] = ()
    """``key=value`` realism settings over the scenario's (or over ``--ideal``'s all
    off), in order (``--realism``)."""


def image_msg(frame: npt.NDArray[np.uint8], stamp: Any, frame_id: str) -> Any:
    """An H x W x 3 uint8 RGB array as sensor_msgs/Image (``tobytes``, not numpy_msg)."""
    msg = Image()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.height, msg.width = int(frame.shape[0]), int(frame.shape[1])
    msg.encoding = "rgb8"
    msg.is_bigendian = 0
    msg.step = msg.width * 3
    msg.data = np.ascontiguousarray(frame).tobytes()
    return msg


def faces_msg(faces: Sequence[Detection]) -> Any:
    """The face detector's message for one capture's detections (empty arrays when none)."""
    msg = face_detection_msg_file()
    msg.face_label_id = [d.label for d in faces]
    msg.centroids = [Point(x=d.x_px, y=d.y_px, z=d.depth) for d in faces]
    msg.width = [d.width_px for d in faces]
    msg.height = [d.height_px for d in faces]
    msg.mutualGaze = [d.mutual_gaze for d in faces]
    return msg


LATE_GOAL_S = 1.0
"""A goal stamped further than this from now (either way) has a clock that is not
ours (another machine's, unsynchronised): it starts when it arrives."""


def _goal_offset(stamp: float, ros_now: float, since_step: float) -> float:
    """Seconds from the head model's present (its last step, ``since_step`` ago) to a
    goal's t = 0 (``stamp``, ROS time, 0: none), as :meth:`HeadModel.start` takes it."""
    if stamp <= 0.0:
        return 0.0
    late = ros_now - stamp
    if abs(late) > LATE_GOAL_S:
        rospy.logwarn_throttle(
            5.0, f"attention-sim: a head goal stamped {late:+.2f} s from now: started now"
        )
        return 0.0
    return -(late - since_step)


def goal_from_msg(goal: Any) -> TrajectoryGoal:
    """A FollowJointTrajectoryGoal in model form (times in seconds)."""
    traj = goal.trajectory
    points = tuple(
        TrajectoryPoint(
            time_from_start=float(p.time_from_start.to_sec()),
            positions=tuple(float(v) for v in p.positions),
            velocities=tuple(float(v) for v in p.velocities),
        )
        for p in traj.points
    )
    stamp = float(traj.header.stamp.to_sec())
    return TrajectoryGoal(tuple(str(n) for n in traj.joint_names), points, stamp)


class _Every:
    """Due once per ``period`` seconds of the loop clock; skips rather than bursts."""

    def __init__(self, rate_hz: float, now: float) -> None:
        self.period = 1.0 / rate_hz
        self.next = now

    def due(self, now: float) -> bool:
        if now + 1e-4 < self.next:
            return False
        self.next += self.period
        if self.next < now:
            self.next = now + self.period
        return True


class SimNode:
    """The simulated Pepper and world on a ROS graph. ``run()`` blocks until stopped."""

    def __init__(
        self,
        scenario: Scenario,
        topics: TopicMap,
        options: SimOptions,
        *,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.scenario = scenario
        self.topics = topics
        self.options = options
        self._clock = clock
        self.camera_spec = AttentionConfig().camera_spec(options.camera)  # the node's model
        base = Realism.ideal() if options.ideal else scenario.realism
        self.realism = with_overrides(base, options.realism_overrides)
        r = self.realism
        self.lens = Lens.of(self.camera_spec, r.fov_scale, r.distortion_k1)  # the true one
        self.world = World(
            scenario,
            self.camera_spec,
            seed=options.seed,
            sound_noise_deg=options.sound_noise_deg,
            lens=self.lens,
        )
        seed = scenario.seed if options.seed is None else options.seed
        self.detector = FaceDetector(
            self.realism,
            self.lens.spec,
            generator(seed, "faces"),
            reserved=[p.id for p in scenario.people],
        )
        self._face_delay_rng = generator(seed, "face_delay")
        self._pauses = (
            JointStatePauses(generator(seed, "joint_state_pauses"))
            if self.realism.joint_state_pauses
            else None
        )
        self._faces_line: DelayLine[Any] = DelayLine()
        self._frames_line: DelayLine[Any] = DelayLine()
        self._sound_line: DelayLine[Any] = DelayLine()
        self._faces_published = 0
        self._joint_states_skipped = 0
        head0 = scenario.initial_head
        self.head = HeadModel(
            yaw=head0.yaw,
            pitch=head0.pitch,
            time_constant_s=self.realism.head_time_constant_s,
        )
        self.base = BaseModel.at(scenario.initial_pose, options.base_semantics)
        self.camera = SimCamera(self.camera_spec, Panorama(), self.lens)
        self._frame_stamp_error = rospy.Duration.from_sec(r.frame_stamp_error_s)
        self.fault = HeadFault.from_realism(self.realism)
        self._t0 = clock()  # the loop's start (run() sets it again): t = 0 of the fault window
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._goal_generation = 0
        self._stepped_at = clock()  # when the head model last stepped (self._clock)
        self._goal_active = False
        self._log: IO[str] | None = None
        self._last_warned = (0, 0)
        self._frames = 0

    # --- wiring ------------------------------------------------------------------------

    def start(self) -> None:
        """Publishers, subscribers and the action server (after ``rospy.init_node``)."""
        t = self.topics
        self.pub_joints = rospy.Publisher(t.get("JointStates"), JointState, queue_size=10)
        self.pub_pose = rospy.Publisher(t.get("RobotPose"), Pose2D, queue_size=10)
        self.tf = tf2_ros.TransformBroadcaster()  # odom -> base_link, with the pose
        self._tf_stamp: Any = None
        self.pub_faces = rospy.Publisher(
            t.get("FaceDetection"), face_detection_msg_file, queue_size=10
        )
        self.pub_sound = rospy.Publisher(t.get("SoundLocalization"), Float32, queue_size=10)
        self.pub_image = rospy.Publisher(t.get(self.options.camera), Image, queue_size=1)
        self.pub_truth = rospy.Publisher(self.options.truth_topic, String, queue_size=10)
        self.sub_wheels = rospy.Subscriber(t.get("Wheels"), Twist, self._on_twist, queue_size=10)
        self.server = self._new_server()
        if self.options.log_path:
            path = Path(self.options.log_path)
            path.parent.mkdir(parents=True, exist_ok=True)
            self._log = path.open("a", encoding="utf-8")

    def _new_server(self) -> Any:
        """The head's action server, started (again after a ``vanish`` fault)."""
        server = actionlib.SimpleActionServer(
            self.topics.get("Head"), FollowJointTrajectoryAction, auto_start=False
        )
        server.register_goal_callback(self._on_goal)
        server.register_preempt_callback(self._on_preempt)
        server.start()
        return server

    def stop(self) -> None:
        self._stop.set()

    # --- callbacks ---------------------------------------------------------------------

    def _on_twist(self, msg: Any) -> None:
        with self._lock:
            ok = self.base.command(float(msg.angular.z))
        if not ok:
            rospy.logwarn_throttle(5.0, f"attention-sim: ignored Twist angular.z={msg.angular.z}")

    def _on_goal(self) -> None:
        """A new goal (actionlib's locks held): accept it, preempting the running one,
        unless the fault window says otherwise or joint_trajectory_controller would
        reject it (every point in the past: the running goal goes on)."""
        peeked = self.server.next_goal.get_goal()
        if peeked is None:
            return
        goal = goal_from_msg(peeked)
        ros_now, now = rospy.get_time(), self._clock()
        with self._lock:
            verdict = self.fault.on_goal(now - self._t0)
            offset = _goal_offset(goal.stamp, ros_now, now - self._stepped_at)
        if verdict == "reject":
            self._reject_next("head controller fault: goal rejected")
            return
        if verdict == "vanish":  # a goal that slipped in as the server went: unanswered
            return
        if verdict != RUN:
            self._on_faulty_goal(verdict, goal, offset)
            return
        with self._lock:
            check = self.head.start(goal, offset)
            if check.ok:
                self._goal_generation += 1
                self._goal_active = True
        if check.past:  # joint_trajectory_controller rejects it; the running goal goes on
            rospy.logwarn(f"attention-sim: head goal rejected: {check.reason}")
            self._reject_next(check.reason)
            return
        if self.server.accept_new_goal() is None:
            return
        if not check.ok:
            with self._lock:
                self.head.stop()
                self._goal_active = False
            rospy.logwarn(f"attention-sim: head goal refused: {check.reason}")
            result = FollowJointTrajectoryResult(
                error_code=FollowJointTrajectoryResult.INVALID_GOAL, error_string=check.reason
            )
            self.server.set_aborted(result, check.reason)
            return
        if check.velocity_violation:
            rospy.logwarn(f"attention-sim: head goal too fast, rate-limited: {check.reason}")
        if self.server.is_preempt_requested():  # cancelled before we got to it
            self._on_preempt()

    def _on_faulty_goal(self, verdict: str, goal: TrajectoryGoal, offset: float) -> None:
        """A goal in the fault window (actionlib's locks held): ``abort`` (accepted, then
        aborted; the head stops) or ``ignore`` (accepted, the head holds; the loop
        reports it succeeded at its end time)."""
        if self.server.accept_new_goal() is None:
            return
        with self._lock:
            if verdict == "ignore":
                self.head.ignore(goal, offset)
                self._goal_generation += 1
                self._goal_active = True
                return
            self.head.stop()
            self._goal_active = False
        reason = "head controller fault: goal aborted"
        result = FollowJointTrajectoryResult(
            error_code=FollowJointTrajectoryResult.PATH_TOLERANCE_VIOLATED, error_string=reason
        )
        self.server.set_aborted(result, reason)

    def _reject_next(self, reason: str) -> None:
        """Reject the goal that has just arrived, without accepting it (actionlib's locks
        held): SimpleActionServer cannot, so its handle is rejected directly and the
        server is put back as it was before the goal came (the running goal goes on)."""
        server = self.server
        handle = server.next_goal
        server.new_goal = False
        server.preempt_request = False  # asked of the running goal when this one came
        server.next_goal = server.current_goal
        result = FollowJointTrajectoryResult(
            error_code=FollowJointTrajectoryResult.INVALID_GOAL, error_string=reason
        )
        handle.set_rejected(result, reason)

    def _on_preempt(self) -> None:
        """Cancel of the running goal, or a new goal on its way (then _on_goal follows)."""
        if self.server.is_new_goal_available():
            return
        with self._lock:
            self.head.stop()
            self._goal_active = False
        result = FollowJointTrajectoryResult(error_code=0, error_string="cancelled")
        self.server.set_preempted(result, "cancelled")

    def _finish_goal(self, generation: int) -> None:
        # Lock order: actionlib's locks, then ours (as in the callbacks).
        with self.server.action_server.lock, self.server.lock, self._lock:
            if not self._goal_active or generation != self._goal_generation:
                return
            self._goal_active = False
            if self.server.is_active():
                self.server.set_succeeded(
                    FollowJointTrajectoryResult(error_code=0, error_string="reached")
                )

    # --- the loop ----------------------------------------------------------------------

    def run(self) -> None:
        """Step and publish until :meth:`stop` or ROS shutdown."""
        o = self.options
        t0 = self._clock()
        with self._lock:
            self._t0 = t0
        last = t0
        every = {
            "joints": _Every(o.joint_state_rate, t0),
            "pose": _Every(o.pose_rate, t0),
            "camera": _Every(o.camera_rate, t0),
            "sound": _Every(o.sound_rate, t0),
            "truth": _Every(o.truth_rate, t0),
            "feedback": _Every(10.0, t0),
        }
        period = 1.0 / max(TICK_HZ, o.camera_rate)
        next_tick = t0
        try:
            while not self._stop.is_set() and not rospy.is_shutdown():
                now = self._clock()
                if now >= next_tick:
                    self._tick(now - t0, now - last, now, every)
                    last = now
                    next_tick += period
                    if next_tick < now:
                        next_tick = now + period
                else:  # woken for a message that is due between ticks
                    self._publish_due(now)
                wake = min(next_tick, self._next_due())
                self._stop.wait(max(0.0, wake - self._clock()))
        finally:
            if self._log is not None:
                self._log.close()
                self._log = None

    def _tick(self, t: float, dt: float, now: float, every: dict[str, _Every]) -> None:
        with self._lock:
            events = self.fault.update(t)
        for event in events:
            self._fault_event(event)
        with self._lock:
            finished = self.head.step(dt)
            self._stepped_at = now
            generation = self._goal_generation
            self.base.step(dt)
            head = self.head.angles
            velocities = (self.head.yaw_velocity, self.head.pitch_velocity)
            pose = self.base.pose
            desired = self.head.desired()
            goal_active = self._goal_active
        if finished:
            self._finish_goal(generation)
        stamp = rospy.Time.now()  # the capture time of whatever this tick captures
        if every["joints"].due(now):
            if self._pauses is not None and self._pauses.paused(t):
                self._joint_states_skipped += 1
            else:
                self.pub_joints.publish(
                    JointState(
                        name=list(JOINTS),
                        position=[head.yaw, head.pitch],
                        velocity=list(velocities),
                        header=_header(stamp, "base_link"),
                    )
                )
        if every["pose"].due(now):
            theta = math.degrees(pose.theta)
            self.pub_pose.publish(Pose2D(x=pose.x, y=pose.y, theta=theta))
            if stamp != self._tf_stamp:  # a repeated stamp (a slow /clock): tf2 refuses it
                self._tf_stamp = stamp
                o = self.options
                self.tf.sendTransform(base_transform(stamp, pose, o.odom_frame, o.base_frame))
        if goal_active and not finished and every["feedback"].due(now):
            self._feedback(stamp, head, desired)
        camera_due = every["camera"].due(now)
        sound_due = every["sound"].due(now)
        truth_due = every["truth"].due(now)
        if not (camera_due or sound_due or truth_due):
            self._publish_due(now)
            return
        views = self.world.observe(t, head, pose)
        objects = self.world.observe_objects(t, head, pose)
        r = self.realism
        if camera_due:
            message = self.detector.detect(views, t)
            if not message.missed:
                delay = r.face_delay(self._face_delay_rng)
                self._faces_line.push(faces_msg(message.detections), now + delay)
            if self.pub_image.get_num_connections() > 0:
                world_yaw = pose.theta + head.yaw
                frame = self.camera.render(world_yaw, head.pitch, views, objects)
                stamped = stamp + self._frame_stamp_error  # the world's stamp error
                self._frames_line.push(image_msg(frame, stamped, "camera"), now + r.frame_latency_s)
        if sound_due:
            direction = self.world.sound(views, head)
            if direction is not None:
                self._sound_line.push(Float32(data=direction), now + r.sound_latency_s)
        self._publish_due(now)
        if truth_due:
            self._publish_truth(t, head, pose, views, objects)

    def _fault_event(self, event: str) -> None:
        """The fault window opens or closes: abort the running goal (``abort``), shut
        the action server down (``vanish``, the head stops) or start a new one."""
        mode = self.fault.mode
        rospy.logwarn(f"attention-sim: head fault '{mode}' window {event}")
        if event == OPENED and mode == "abort":
            with self.server.action_server.lock, self.server.lock, self._lock:
                self.head.stop()
                running = self._goal_active and self.server.is_active()
                self._goal_active = False
                if running:
                    self.fault.counts.aborted += 1
                    reason = "head controller fault: goal aborted"
                    self.server.set_aborted(
                        FollowJointTrajectoryResult(
                            error_code=FollowJointTrajectoryResult.PATH_TOLERANCE_VIOLATED,
                            error_string=reason,
                        ),
                        reason,
                    )
        elif event == OPENED and mode == "vanish":
            with self._lock:
                self.head.stop()
                if self._goal_active:
                    self.fault.counts.vanished += 1
                self._goal_active = False
                self._goal_generation += 1
            self.server.action_server.stop()
        elif event == CLOSED and mode == "vanish":
            self.server = self._new_server()

    def _next_due(self) -> float:
        """The loop-clock time of the next message on its way (inf: none)."""
        dues = [line.next_due for line in (self._faces_line, self._frames_line, self._sound_line)]
        return min((d for d in dues if d is not None), default=math.inf)

    def _publish_due(self, now: float) -> None:
        """Publish every captured message whose delay is over, in capture order."""
        for msg in self._faces_line.pop_due(now):
            self.pub_faces.publish(msg)
            self._faces_published += 1
        for msg in self._frames_line.pop_due(now):
            self.pub_image.publish(msg)
            self._frames += 1
        for msg in self._sound_line.pop_due(now):
            self.pub_sound.publish(msg)

    def _feedback(self, stamp: Any, head: Any, desired: Any) -> None:
        fb = FollowJointTrajectoryFeedback()
        fb.header = _header(stamp, "")
        fb.joint_names = list(JOINTS)
        fb.desired = JointTrajectoryPoint(positions=[desired.yaw, desired.pitch])
        fb.actual = JointTrajectoryPoint(positions=[head.yaw, head.pitch])
        fb.error = JointTrajectoryPoint(
            positions=[desired.yaw - head.yaw, desired.pitch - head.pitch]
        )
        try:
            if self.server.is_active():
                self.server.publish_feedback(fb)
        except Exception as err:  # a goal that ended between the check and the publish
            rospy.logdebug(f"attention-sim: feedback dropped: {err}")

    def _publish_truth(
        self,
        t: float,
        head: Any,
        pose: Any,
        views: list[PersonView],
        objects: Sequence[ObjectView] = (),
    ) -> None:
        with self._lock:
            head_counts = self.head.counters.as_dict()
            base_counts = self.base.counters.as_dict()
            base_velocity = self.base.angular_velocity
        extra: dict[str, object] = {
            "scenario": self.scenario.name,
            "camera_name": self.options.camera,
            "base_semantics": self.options.base_semantics,
            "base_angular_velocity_deg": round(math.degrees(base_velocity), 3),
            "head_goals": head_counts,
            "base_commands": base_counts,
            "velocity_violations": head_counts["velocity_violations"],
            "limit_violations": head_counts["limit_violations"],
            "frames": self._frames,
            "realism": self._realism_record(),
        }
        with self._lock:
            extra["head_fault"] = self.fault.record(t)
        record = ground_truth(
            t, self.scenario.scenario_time(t), head, pose, views, extra, objects=objects
        )
        text = json.dumps(record, separators=(",", ":"))
        self.pub_truth.publish(String(data=text))
        if self._log is not None:
            self._log.write(text + "\n")
            self._log.flush()
        counts = (
            int(str(head_counts["velocity_violations"])),
            int(str(head_counts["limit_violations"])),
        )
        if counts != self._last_warned:
            self._last_warned = counts
            rospy.logwarn(
                f"attention-sim: head violations so far: velocity {counts[0]}, "
                f"limit {counts[1]} ({head_counts['last_violation']})"
            )

    def _realism_record(self) -> dict[str, object]:
        """The ground truth's ``realism`` entry: settings, and what was dropped or faked."""
        counts = self.detector.counts
        return {
            "active": self.realism.active,
            "settings": self.realism.as_dict(),
            "face_messages_captured": counts.messages,
            "face_messages_missed": counts.missed,
            "face_messages_published": self._faces_published,
            "false_positives": counts.false_positives,
            "label_changes": counts.label_changes,
            "labels": self.detector.labels,
            "on_the_way": {
                "faces": len(self._faces_line),
                "frames": len(self._frames_line),
                "sound": len(self._sound_line),
            },
            "true_camera": {
                "hfov_deg": round(math.degrees(self.lens.spec.hfov), 3),
                "vfov_deg": round(math.degrees(self.lens.spec.vfov), 3),
                "distortion_k1": self.lens.k1,
                "frame_stamp_error_s": self.realism.frame_stamp_error_s,
            },
            "joint_state_pauses": 0 if self._pauses is None else self._pauses.started,
            "joint_states_skipped": self._joint_states_skipped,
        }


def base_transform(stamp: Any, pose: Any, parent: str, child: str) -> Any:
    """``parent`` -> ``child`` (TransformStamped) for a planar pose (x, y m; theta rad)."""
    msg = TransformStamped(header=_header(stamp, parent), child_frame_id=child)
    msg.transform.translation.x = float(pose.x)
    msg.transform.translation.y = float(pose.y)
    msg.transform.rotation.z = math.sin(pose.theta / 2.0)
    msg.transform.rotation.w = math.cos(pose.theta / 2.0)
    return msg


def _header(stamp: Any, frame_id: str) -> Any:
    from std_msgs.msg import Header

    return Header(stamp=stamp, frame_id=frame_id)
