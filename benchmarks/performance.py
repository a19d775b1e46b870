"""End-to-end performance of the attention node on a real ROS master: latency, CPU,
memory and tick jitter.

Run from the repository root as ``.venv/bin/python benchmarks/performance.py``
(about 3 minutes plus any wait for the lock; ``--quick``: ~1 minute, fewer samples).
Results and how to read them: ``docs/performance.md``.

What runs, all against a ``rosmaster --core`` of its own on a free port
(``ros_adapter.tools.launcher``: whatever ends the run, SIGTERM, SIGINT and SIGHUP included,
the master, the node and the helpers are stopped):

- the node under test, ``.venv/bin/attention-node _initialMode:=disabled`` (and the
  detection latencies at 0: this process's faces and voices have none), with its
  default configuration (20 Hz tick, RealSense camera 640x480, saliency strategy);
- a head helper (this file, ``--helper head``): a FollowJointTrajectory action server
  that executes each goal over its duration on the simulator's kinematic head model
  (:class:`attention_bt.sim.head.HeadModel`), honours preemption, and publishes
  ``/joint_states`` from that model at 50 Hz, so the node plans from where the head is
  (all 20 joints of a Pepper in each message, as naoqi_driver publishes them);
- a camera helper (``--helper camera``, the last two phases): 640x480 rgb8 frames at
  30 Hz, the view of a panorama of scikit-image's photographs where the head looks,
  shifted a few pixels each frame so that no two frames are equal;
- this process, a rospy node that publishes faces and sound, timestamps the head goals
  on ``.../follow_joint_trajectory/goal`` and the node's ``/overtAttention/mode``
  (published once a tick) with ``time.monotonic``, and reads the node's CPU time and
  memory from ``/proc/PID/stat`` and ``/proc/PID/status``.

Phases (each measurement holds an exclusive ``flock`` on /tmp/attention-bench.lock, so
that benchmarks of other people on this machine do not run at the same time):

1. idle: mode disabled, no inputs at all (no head server yet): CPU.
2. idle + joints: disabled, head helper up (joint states at 50 Hz, as on the robot).
3. latency: mode social. First sightings: nine times, nobody is reported for 1.2 s
   (social's fixation on the last face ends), then a new person appears at +-12 deg;
   social mode confirms a new face with the second message, so these wait one
   detector period (``latency_first_face_ms_*``, target <= 100 + 50 + 5 = 155 ms).
   Then one face (always the same label: followed, its first sighting a tenth first
   one) jumps between two places +-12 deg of yaw either side of the centre; then the
   voice jumps between +-15 deg (faces gone). A trial publishes the message at the new
   place when the head has settled (measured still over 60 ms, and no goal in the last
   100 ms: a head just sent somewhere has not started yet) at a random phase of the
   tick, and the latency is from ``publish()`` to the arrival of the next head goal,
   both in this process (``latency_ms_*``: followed faces and voices). The stimulus is
   reported at 10 Hz all the time it is there, whatever the benchmark waits for (while
   the head turns and after, as a detector does, from the head's pose of the moment),
   until the next trial 0.45-0.65 s later. A goal's target is checked against the
   place. (The social fixation follows a person by label, so a face that moves is
   followed at once: no parameter change is needed for every message to retarget.)
4. social: 10 people at fixed places (yaw +-14 deg, 0.8-4 m, some with mutual gaze),
   published at 10 Hz as the camera would see them from the current head pose: CPU,
   peak memory, jitter.
4b. social, static: three people who stand still (all in view), reported at a camera's
   30 fps with 1.5 px of detector noise: ``goals_per_min_social_static`` (target <= 60:
   a goal a second at most while nobody moves).
5. scanning: the camera helper's frames at 30 Hz: CPU, peak memory, jitter.
6. disabled + camera: mode disabled while the camera helper goes on streaming: CPU
   (the node subscribes to the camera only in a mode that reads frames, so this should
   cost what idle + joints does: ``cpu_disabled_camera``, target <= 1.2x).

CPU targets (same machine, same run): idle <= 2.5 %, social <= 5 %, scanning <= 12 % of
one core; ``social_vs_idle`` and ``scanning_vs_idle`` give the ratios, which carry from
one machine to another better than the percentages do.

CPU is the node process's (utime + stime) delta over the wall time of the phase, as a
fraction of one core; peak memory is the node's ``VmHWM`` (peak resident set). Jitter
is |period - 50 ms| between consecutive ``/overtAttention/mode`` arrivals, which
includes the transport and this process's scheduling; ``jitter_ms_p99`` pools every
phase. ``--node-wrapper SCRIPT`` runs the node as ``python SCRIPT`` instead (e.g.
``benchmarks/profile_node.py``, under cProfile).

``--py-spy`` records the node with ``py-spy --gil`` in each load phase and prints its
samples by activity (``ros_adapter.tools.stacks``); py-spy pauses the node to sample
it, so that run's CPU figures are inflated: use it for the shares only.

Prints a table, then ONE JSON object as the last line.
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import json
import math
import os
import platform
import random
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ros_adapter.tools.bench_lock import bench_lock
from ros_adapter.tools.launcher import Launcher, Stopped, wait_for
from ros_adapter.tools.proc import cpu_seconds, status_kb

REPO = Path(__file__).resolve().parent.parent
VENV_BIN = REPO / ".venv" / "bin"
HEAD_ACTION = "/pepper_dcm/Head_controller/follow_joint_trajectory"
FACE_TOPIC = "/faceDetection/data"
SOUND_TOPIC = "/soundDetection/direction"
JOINT_TOPIC = "/joint_states"
CAMERA_TOPIC = "/camera/color/image_raw"
MODE_TOPIC = "/overtAttention/mode"
TICK_S = 0.05
# /joint_states as naoqi_driver publishes it on a Pepper: every joint, not just the head
PEPPER_JOINTS = [
    "HeadYaw", "HeadPitch", "HipRoll", "HipPitch", "KneePitch",
    "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw", "LHand",
    "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw", "RHand",
    "WheelFL", "WheelFR", "WheelB",
]  # fmt: skip
OTHER_POSITIONS = [0.0, -0.04, 0.0, 1.55, 0.12, -1.2, -0.52, 0.0, 0.6]
OTHER_POSITIONS += [1.55, -0.12, 1.2, 0.52, 0.0, 0.6, 0.0, 0.0, 0.0]

DETECTOR_PERIOD_S = 0.1
"""The latency trials report their stimulus at 10 Hz, as a face detector does."""

FACE_GONE_S = 1.2
"""Before a first-face trial nobody is reported for this long: longer than social
mode's ``FACE_DROPOUT_S`` (0.5 s), so the fixation on the last face is over."""

TARGETS = {
    "latency_ms_p99": 55.0,  # followed faces and voices: one tick period + 5 ms
    "latency_first_face_ms_p99": 155.0,  # one detector period (the confirmation) + tick + 5
    "cpu_social": 0.05,
    "cpu_idle": 0.025,
    "cpu_scanning": 0.12,
    "disabled_camera_vs_idle_joints": 1.2,  # a mode that reads no frame pays for none
    "goals_per_min_social_static": 60.0,  # three still people: one goal a second at most
}


# ====================================================================================
# Helpers (subprocesses): the head and the camera
# ====================================================================================


def helper_head() -> None:
    """FollowJointTrajectory server on the kinematic head model; joint states at 50 Hz."""
    import actionlib
    import rospy
    from control_msgs.msg import FollowJointTrajectoryAction, FollowJointTrajectoryResult
    from sensor_msgs.msg import JointState

    from attention_bt.sim.head import HeadModel, TrajectoryGoal, TrajectoryPoint

    rospy.init_node("perf_head", anonymous=True, disable_signals=True)
    lock = threading.Lock()
    model = HeadModel(yaw=0.0, pitch=-0.2)
    pub = rospy.Publisher(JOINT_TOPIC, JointState, queue_size=10)

    def execute(goal: Any) -> None:
        traj = goal.trajectory
        points = tuple(
            TrajectoryPoint(p.time_from_start.to_sec(), tuple(p.positions)) for p in traj.points
        )
        with lock:
            check = model.start(TrajectoryGoal(tuple(traj.joint_names), points))
        if not check.ok:
            server.set_aborted(text=check.reason)
            return
        while not rospy.is_shutdown():
            if server.is_preempt_requested():
                with lock:
                    model.stop()
                server.set_preempted()
                return
            with lock:
                busy = model.busy
            if not busy:
                server.set_succeeded(FollowJointTrajectoryResult(error_code=0))
                return
            time.sleep(0.004)

    server = actionlib.SimpleActionServer(
        HEAD_ACTION, FollowJointTrajectoryAction, execute, auto_start=False
    )
    server.start()

    def publish_joints() -> None:
        period = 0.02
        last = time.monotonic()
        deadline = last
        while not rospy.is_shutdown():
            deadline += period
            delay = deadline - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            else:
                deadline = time.monotonic()
            now = time.monotonic()
            with lock:
                model.step(now - last)
                yaw, pitch = model.yaw, model.pitch
            last = now
            msg = JointState(name=PEPPER_JOINTS, position=[yaw, pitch, *OTHER_POSITIONS])
            msg.header.stamp = rospy.Time.now()
            pub.publish(msg)

    threading.Thread(target=publish_joints, daemon=True).start()
    print("ready", flush=True)
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    stop.wait()
    rospy.signal_shutdown("done")


def photograph_panorama(height: int = 720) -> Any:
    """scikit-image's photographs side by side, each scaled to ``height`` rows (rgb8)."""
    import cv2
    import numpy as np
    from skimage import data

    parts = []
    for name in ("astronaut", "coffee", "chelsea", "rocket"):
        try:
            photo = np.asarray(getattr(data, name)())
        except Exception:  # a photograph missing from this scikit-image: skip it
            continue
        if photo.ndim == 2:
            photo = np.stack([photo] * 3, axis=-1)
        photo = photo[:, :, :3]
        width = int(round(photo.shape[1] * height / photo.shape[0]))
        parts.append(cv2.resize(photo, (width, height), interpolation=cv2.INTER_LINEAR))
    return np.ascontiguousarray(np.concatenate(parts, axis=1))


def helper_camera(rate_hz: float) -> None:
    """640x480 rgb8 frames at ``rate_hz``: the panorama where the head looks, jittered."""
    import numpy as np
    import rospy
    from sensor_msgs.msg import Image, JointState

    from ros_adapter.conversions import image_to_msg

    rospy.init_node("perf_camera", anonymous=True, disable_signals=True)
    panorama = photograph_panorama()
    ph, pw = panorama.shape[:2]
    w, h = 640, 480
    px_per_rad = w / math.radians(69.5)
    head = [0.0, -0.2]

    def on_joints(msg: Any) -> None:
        try:
            head[0] = msg.position[list(msg.name).index("HeadYaw")]
            head[1] = msg.position[list(msg.name).index("HeadPitch")]
        except (ValueError, IndexError):
            pass

    rospy.Subscriber(JOINT_TOPIC, JointState, on_joints, queue_size=1)
    pub = rospy.Publisher(CAMERA_TOPIC, Image, queue_size=1)
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    print("ready", flush=True)
    period = 1.0 / rate_hz
    deadline = time.monotonic()
    k = 0
    while not stop.is_set():
        deadline += period
        delay = deadline - time.monotonic()
        if delay > 0:
            stop.wait(delay)
        else:
            deadline = time.monotonic()
        k += 1
        x0 = int(pw / 2 - head[0] * px_per_rad - w / 2) + (k * 7) % 40
        y0 = int(ph / 2 + (head[1] + 0.2) * px_per_rad - h / 2) + (k * 3) % 20
        x0 = min(max(x0, 0), pw - w)
        y0 = min(max(y0, 0), ph - h)
        frame = np.ascontiguousarray(panorama[y0 : y0 + h, x0 : x0 + w])
        pub.publish(image_to_msg(frame, "rgb8", stamp=time.time(), frame_id="camera"))
    rospy.signal_shutdown("done")


# ====================================================================================
# Measuring: /proc, the lock
# ====================================================================================


def all_processes_cpu() -> float:
    """utime + stime of every process now on the machine, seconds (processes that start
    or end within a phase are missed). /proc/stat is not used: it samples at the timer
    tick and misses most of the short wake-ups that this kind of load consists of."""
    total = 0.0
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            with contextlib.suppress(OSError, IndexError, ValueError):
                total += cpu_seconds(int(entry))
    return total


def percentile(values: list[float], q: float) -> float:
    if not values:
        return math.nan
    import numpy as np

    return float(np.percentile(np.asarray(values), q))


# ====================================================================================
# The benchmark's own node
# ====================================================================================


@dataclass
class Phase:
    name: str
    wall_s: float = 0.0
    cpu: float = math.nan
    rss_mb: float = math.nan
    hwm_mb: float = math.nan
    periods_ms: list[float] = field(default_factory=list)
    machine_busy: float = math.nan
    waited_s: float = 0.0
    helpers_cpu: float = math.nan
    goals: int = 0
    late: tuple[int, int] = (0, 0)
    stacks: Counter[str] | None = None  # py-spy's samples by activity (--py-spy)

    def jitter(self) -> list[float]:
        return [abs(p - TICK_S * 1000.0) for p in self.periods_ms]


class Probe:
    """This process's rospy node: the inputs it publishes and what it timestamps."""

    def __init__(self, camera: Any) -> None:
        import rospy
        from control_msgs.msg import FollowJointTrajectoryActionGoal
        from cssr_system.msg import Status, face_detection_msg_file
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Float32

        self.camera = camera
        self.lock = threading.Lock()
        self.modes: list[float] = []
        self.goals: list[tuple[float, float, float]] = []  # (t, yaw, pitch) of the last point
        self.joints: list[tuple[float, float, float]] = []  # recent (t, yaw, pitch)
        self.joint_times: list[float] = []  # every arrival: tells our stalls from the node's
        self.subs = [
            rospy.Subscriber(MODE_TOPIC, Status, self._on_mode, queue_size=100),
            rospy.Subscriber(
                f"{HEAD_ACTION}/goal",
                FollowJointTrajectoryActionGoal,
                self._on_goal,
                queue_size=100,
            ),
            rospy.Subscriber(JOINT_TOPIC, JointState, self._on_joints, queue_size=10),
        ]
        self.faces = rospy.Publisher(FACE_TOPIC, face_detection_msg_file, queue_size=10)
        self.sound = rospy.Publisher(SOUND_TOPIC, Float32, queue_size=10)

    # --- callbacks ------------------------------------------------------------------

    def _on_mode(self, msg: Any) -> None:
        t = time.monotonic()
        with self.lock:
            self.modes.append(t)

    def _on_goal(self, msg: Any) -> None:
        t = time.monotonic()
        traj = msg.goal.trajectory
        names = list(traj.joint_names)
        last = traj.points[-1].positions if traj.points else (math.nan, math.nan)
        yaw = last[names.index("HeadYaw")] if "HeadYaw" in names else math.nan
        pitch = last[names.index("HeadPitch")] if "HeadPitch" in names else math.nan
        with self.lock:
            self.goals.append((t, yaw, pitch))

    def _on_joints(self, msg: Any) -> None:
        t = time.monotonic()
        try:
            names = list(msg.name)
            yaw = msg.position[names.index("HeadYaw")]
            pitch = msg.position[names.index("HeadPitch")]
        except (ValueError, IndexError):
            return
        with self.lock:
            self.joints.append((t, yaw, pitch))
            del self.joints[:-10]
            self.joint_times.append(t)

    # --- reading ----------------------------------------------------------------------

    def head(self) -> tuple[float, float] | None:
        with self.lock:
            return (self.joints[-1][1], self.joints[-1][2]) if self.joints else None

    def settled(self, within: float = 1e-4, quiet_s: float = 0.1) -> bool:
        """The head has not moved over the last 4 joint readings (60 ms), all fresh, and
        no goal went out in the last ``quiet_s``: a head just sent somewhere has not
        started to move yet, and is not settled."""
        now = time.monotonic()
        with self.lock:
            recent = self.joints[-4:]
            last_goal = self.goals[-1][0] if self.goals else -math.inf
        if len(recent) < 4 or now - recent[-1][0] > 0.1 or now - last_goal < quiet_s:
            return False
        return all(
            abs(a[1] - b[1]) < within and abs(a[2] - b[2]) < within
            for a, b in zip(recent, recent[1:], strict=False)
        )

    def goals_since(self, t0: float) -> list[tuple[float, float, float]]:
        with self.lock:
            return [g for g in self.goals if g[0] >= t0]

    def late_ticks(self, t0: float, t1: float, late_ms: float = 10.0) -> tuple[int, int]:
        """Tick periods more than ``late_ms`` off, and how many of them coincide with a
        gap of > 30 ms in the 50 Hz /joint_states from another process (then this
        process, or the whole machine, stalled: not the node alone)."""
        with self.lock:
            ts = [t for t in self.modes if t0 <= t <= t1]
            joints = [t for t in self.joint_times if t0 - 1.0 <= t <= t1 + 1.0]
        gaps = [(a, b) for a, b in zip(joints, joints[1:], strict=False) if b - a > 0.03]
        late = shared = 0
        for a, b in zip(ts, ts[1:], strict=False):
            if abs((b - a) * 1000.0 - TICK_S * 1000.0) <= late_ms:
                continue
            late += 1
            if any(ga < b + 0.005 and gb > a - 0.005 for ga, gb in gaps):
                shared += 1
        return late, shared

    def periods_between(self, t0: float, t1: float) -> list[float]:
        with self.lock:
            ts = [t for t in self.modes if t0 <= t <= t1]
        return [(b - a) * 1000.0 for a, b in zip(ts, ts[1:], strict=False)]

    # --- inputs -------------------------------------------------------------------------

    def face_msg(self, people: list[tuple[str, float, float, float, bool]]) -> Any:
        """People at absolute (yaw, pitch) as the camera sees them from the current head."""
        from cssr_system.msg import face_detection_msg_file
        from geometry_msgs.msg import Point

        from attention_bt.model.geometry import head_to_pixel, in_image, wrap_angle

        head = self.head() or (0.0, -0.2)
        msg = face_detection_msg_file()
        for label, yaw, pitch, depth, gaze in people:
            x, y = head_to_pixel(wrap_angle(yaw - head[0]), pitch - head[1], self.camera)
            if not in_image(x, y, self.camera):
                continue
            msg.face_label_id.append(label)
            msg.centroids.append(Point(x, y, depth))
            msg.width.append(60.0 / depth)
            msg.height.append(80.0 / depth)
            msg.mutualGaze.append(gaze)
        return msg

    def sound_msg(self, yaw: float) -> Any:
        from std_msgs.msg import Float32

        from attention_bt.model.geometry import wrap_angle

        head = self.head() or (0.0, -0.2)
        return Float32(data=math.degrees(wrap_angle(yaw - head[0])))


def log(text: str) -> None:
    """Progress, on stderr (stdout carries the table and the JSON line)."""
    print(text, file=sys.stderr, flush=True)


def set_mode(state: str) -> None:
    import rospy
    from cssr_system.srv import setMode

    rospy.wait_for_service("/overtAttention/set_mode", timeout=20)
    ok = rospy.ServiceProxy("/overtAttention/set_mode", setMode)(state, 0.0, 0.0, 0.0)
    if int(ok.mode_set_success) != 1:
        raise RuntimeError(f"set_mode({state}) refused")


# ====================================================================================
# Phases
# ====================================================================================


def measure(
    name: str,
    seconds: float,
    node_pid: int,
    probe: Probe,
    helper_pids: list[int],
    work: Callable[[float], None] | None = None,
    spy: Path | None = None,
) -> Phase:
    """Hold the lock for ``seconds`` of ``work(deadline)`` (or sleep) and read the node;
    with ``spy`` (a folder), py-spy records the node meanwhile (a phase of fixed length)."""
    from ros_adapter.tools.stacks import record, shares

    phase = Phase(name)
    with bench_lock() as waited:
        phase.waited_s = waited
        spying = None
        if spy is not None and seconds > 0:
            stacks = spy / f"{name.replace(' ', '_').replace('+', '_')}.txt"
            spying = (record(node_pid, seconds, stacks), stacks)
        helpers0 = sum(cpu_seconds(p) for p in helper_pids)
        machine0 = all_processes_cpu()
        cpu0, t0 = cpu_seconds(node_pid), time.monotonic()
        deadline = t0 + seconds
        if work is not None:
            work(deadline)
        remaining = deadline - time.monotonic()
        if remaining > 0:
            time.sleep(remaining)
        cpu1, t1 = cpu_seconds(node_pid), time.monotonic()
        machine1 = all_processes_cpu()
        if spying is not None and spying[0].wait() == 0:
            phase.stacks = shares(spying[1].read_text())
        helpers1 = sum(cpu_seconds(p) for p in helper_pids)
    phase.wall_s = t1 - t0
    phase.cpu = (cpu1 - cpu0) / phase.wall_s
    phase.helpers_cpu = (helpers1 - helpers0) / phase.wall_s
    phase.machine_busy = (machine1 - machine0) / phase.wall_s
    phase.rss_mb = status_kb(node_pid, "VmRSS") / 1024.0
    phase.hwm_mb = status_kb(node_pid, "VmHWM") / 1024.0
    phase.periods_ms = probe.periods_between(t0, t1)
    phase.late = probe.late_ticks(t0, t1)
    phase.goals = len([g for g in probe.goals_since(t0) if g[0] <= t1])
    return phase


@dataclass
class Trial:
    kind: str
    latency_ms: float | None
    target_ok: bool
    extra_goals: int


class Stimulus:
    """What a detector reports: the stimulus where it is, again every
    :data:`DETECTOR_PERIOD_S`, whatever else this process waits for (no untimed gaps);
    nothing while it is gone (``place`` None)."""

    def __init__(self, publish: Callable[[str, float], None]) -> None:
        self.publish = publish
        self.label = ""
        self.place: float | None = None
        self.next_report = 0.0
        self.reported_at = math.nan

    def show(self, label: str, place: float | None) -> float:
        """The stimulus is now at ``place`` (None: gone); reported at once. Returns the
        moment of the report (latency counts from it)."""
        self.label, self.place = label, place
        self.next_report = time.monotonic()
        self.report()
        return self.reported_at

    def report(self) -> None:
        if self.place is not None and time.monotonic() >= self.next_report:
            self.reported_at = time.monotonic()
            self.publish(self.label, self.place)
            self.next_report = self.reported_at + DETECTOR_PERIOD_S

    def _pause(self, longest: float) -> None:
        """Sleep until the next report is due, ``longest`` at most (a detector's period
        is kept to a millisecond or two, not to a poll interval)."""
        time.sleep(max(0.0, min(longest, self.next_report - time.monotonic())))

    def until(self, deadline: float) -> None:
        """Go on reporting until ``deadline``."""
        while time.monotonic() < deadline:
            self.report()
            self._pause(min(0.005, deadline - time.monotonic()))

    def wait(self, what: str, ready: Callable[[], Any], timeout: float) -> Any:
        """Go on reporting until ``ready()`` says something; TimeoutError after
        ``timeout``."""
        deadline = time.monotonic() + timeout
        while True:
            self.report()
            value = ready()
            if value:
                return value
            if time.monotonic() > deadline:
                raise TimeoutError(f"timed out after {timeout} s waiting for {what}")
            self._pause(0.002)


def latency_trials(
    probe: Probe,
    kind: str,
    n: int,
    rng: random.Random,
    places: tuple[float, float],
    first: int = 0,
) -> list[Trial]:
    """``n`` jumps of a face (kind 'face') or the voice (kind 'sound') between places.

    Faces: the first trial of the series is its person's first sighting (a trial of
    kind 'first': social mode confirms a new face with a second message), and before
    the series come ``first`` more first sightings, each a new person appearing where
    nobody has been reported for :data:`FACE_GONE_S`.
    """
    from attention_bt.model.geometry import HeadAngles
    from attention_bt.model.limits import clamp_head

    pitch = -0.2
    publish: Callable[[str, float], None]
    if kind == "face":

        def publish(label: str, yaw: float) -> None:
            probe.faces.publish(probe.face_msg([(label, yaw, pitch, 1.5, False)]))
    else:

        def publish(label: str, yaw: float) -> None:
            probe.sound.publish(probe.sound_msg(yaw))

    stimulus = Stimulus(publish)
    trials: list[Trial] = []
    schedule = [(f"visitor-{k + 1}", places[k % 2], True) for k in range(first)]
    schedule += [("person-1", places[i % 2], kind == "face" and i == 0) for i in range(n)]
    for label, yaw, new_person in schedule:
        if new_person:
            stimulus.show(label, None)  # nobody there for a while: the fixation ends
            stimulus.until(time.monotonic() + FACE_GONE_S)
        stimulus.wait("the head to settle", probe.settled, 3.0)
        # a random phase relative to the node's tick (and to the 50 Hz joint states),
        # the stimulus reported all the while
        stimulus.until(time.monotonic() + rng.uniform(0.0, TICK_S))
        t_pub = stimulus.show(label, yaw)  # latency counts from this first message
        end = t_pub + rng.uniform(0.45, 0.65)
        trial_kind = "first" if new_person else kind
        try:
            goals = stimulus.wait("a head goal", functools.partial(probe.goals_since, t_pub), 1.0)
        except TimeoutError:
            trials.append(Trial(trial_kind, None, False, 0))
            continue
        goal = goals[0]
        latency = (goal[0] - t_pub) * 1000.0
        want = clamp_head(HeadAngles(yaw, pitch))
        ok = abs(goal[1] - want.yaw) < math.radians(2.0)
        if kind == "face":
            ok = ok and abs(goal[2] - want.pitch) < math.radians(2.0)
        # the stimulus stays reported while the head turns to it and after, as a
        # detector does (from the head's pose of the moment: no detection latency)
        stimulus.until(end)
        extra = len(probe.goals_since(goal[0] + 1e-6))
        trials.append(Trial(trial_kind, latency, ok, extra))
    return trials


def social_people(rng: random.Random) -> list[tuple[str, float, float, float, bool]]:
    return [
        (
            f"person-{i + 1}",
            math.radians(rng.uniform(-14.0, 14.0)),  # all ten stay in view (69.5 x 42.5 deg)
            math.radians(rng.uniform(-15.0, 2.0)),
            rng.uniform(0.8, 4.0),
            i % 3 == 0,
        )
        for i in range(10)
    ]


STATIC_PEOPLE = (
    ("still-1", math.radians(-9.0), math.radians(-6.0), 1.2, True),
    ("still-2", math.radians(6.0), math.radians(-3.0), 1.8, False),
    ("still-3", math.radians(13.0), math.radians(-8.0), 2.6, False),
)
"""Three people who stand still, all in view from the centre: the goal-flood phase."""


def stream_faces(
    probe: Probe,
    people: list[Any],
    rate_hz: float,
    counts: list[int] | None = None,
    noise_px: float = 0.0,
    rng: random.Random | None = None,
) -> Callable[[float], None]:
    """Report ``people`` at ``rate_hz`` until the deadline, as the camera sees them from
    the head of the moment; ``noise_px``: a detector's pixel noise on each centroid."""

    def work(deadline: float) -> None:
        period = 1.0 / rate_hz
        t = time.monotonic()
        while t < deadline:
            msg = probe.face_msg(people)
            if noise_px > 0.0 and rng is not None:
                for c in msg.centroids:
                    c.x += rng.gauss(0.0, noise_px)
                    c.y += rng.gauss(0.0, noise_px)
            probe.faces.publish(msg)
            if counts is not None:
                counts.append(len(msg.centroids))
            t += period
            delay = t - time.monotonic()
            if delay > 0:
                time.sleep(delay)

    return work


# ====================================================================================
# Orchestration
# ====================================================================================


def helper(launcher: Launcher, name: str, *args: str) -> subprocess.Popen[str]:
    """Start this file as helper ``name`` and wait until it says it is ready."""
    proc = launcher.start(
        [sys.executable, str(Path(__file__).resolve()), "--helper", *args], log=name
    )
    wait_for(
        f"helper {name}", lambda: "ready" in log_of(launcher, name) or proc.poll() is not None, 30
    )
    if proc.poll() is not None:
        raise RuntimeError(f"helper {name} exited: {log_of(launcher, name)}")
    return proc


def log_of(launcher: Launcher, name: str) -> str:
    path = launcher.log_dir / f"{name}.log"
    return path.read_text() if path.exists() else ""


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Every phase on a master of our own; the logs are kept only when the run fails."""
    launcher = Launcher.private()
    try:
        with launcher:
            launcher.start_master()
            out = measure_node(args, launcher)
    except BaseException:
        print(f"--- node log (tail) ---\n{log_of(launcher, 'node')[-4000:]}", file=sys.stderr)
        print(f"logs kept in {launcher.home}", file=sys.stderr)
        raise
    shutil.rmtree(launcher.home, ignore_errors=True)
    return out


def measure_node(args: argparse.Namespace, launcher: Launcher) -> dict[str, Any]:
    from attention_bt.model.config import load_config

    config = load_config(REPO / "config" / "overtAttentionConfiguration.ini", {})
    camera = config.camera_spec()
    rng = random.Random(7)
    for key in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME", "ROS_LOG_DIR"):
        os.environ[key] = launcher.env[key]
    os.environ.pop("ROS_HOSTNAME", None)
    import rospy

    rospy.init_node("attention_performance", anonymous=True, disable_signals=True)
    spy = REPO / "build" / "performance-stacks" if args.py_spy else None
    if spy is not None:
        from ros_adapter.tools.stacks import py_spy

        py_spy()  # installed now, not in the first phase
    probe = Probe(camera)
    node_cmd = [str(VENV_BIN / "attention-node")]
    if args.node_wrapper:  # e.g. a profiling wrapper that calls ros_adapter.node.main.main()
        node_cmd = [sys.executable, str(Path(args.node_wrapper).resolve())]
    # This process's faces and voices are drawn from the head pose of the moment they
    # are published: a detector with no latency. The node is told so; with the robot's
    # 0.15 s it would pose them with the head of 0.15 s before, see them move while the
    # head turns, and retarget with every message.
    node = launcher.start(
        [
            *node_cmd,
            "_initialMode:=disabled",
            "_faceDetectionLatency:=0",
            "_soundLocalizationLatency:=0",
        ],
        log="node",
    )
    rospy.wait_for_service("/overtAttention/set_mode", timeout=30)
    wait_for("the node's face subscriber", lambda: probe.faces.get_num_connections() > 0, 20)
    wait_for("ticks", lambda: len(probe.periods_between(0.0, math.inf)) > 20, 20)
    time.sleep(1.0)
    phases: dict[str, Phase] = {}

    log(f"idle (disabled, no inputs): {args.load_s:.0f} s")
    phases["idle"] = measure("idle", args.load_s, node.pid, probe, [], spy=spy)

    head = helper(launcher, "head", "head")
    wait_for("joint states", probe.settled, 20)
    time.sleep(2.0)  # the disabled tree centres the head once
    log(f"idle with joint states: {args.idle_joints_s:.0f} s")
    phases["idle_joints"] = measure(
        "idle+joints", args.idle_joints_s, node.pid, probe, [head.pid], spy=spy
    )

    set_mode("social")
    time.sleep(0.5)
    trials: list[Trial] = []

    def latency_work(deadline: float) -> None:
        trials.extend(
            latency_trials(
                probe,
                "face",
                args.face_trials,
                rng,
                (math.radians(12), math.radians(-12)),
                first=args.first_face_trials,
            )
        )
        time.sleep(1.0)  # the face goes stale: voice only from now on
        trials.extend(
            latency_trials(
                probe, "sound", args.sound_trials, rng, (math.radians(15), math.radians(-15))
            )
        )

    log(f"latency: {args.face_trials} face and {args.sound_trials} sound trials")
    phases["latency"] = measure("latency", 0.0, node.pid, probe, [head.pid], latency_work)

    people = social_people(rng)
    warm = stream_faces(probe, people, 10.0)
    warm(time.monotonic() + 2.0)
    log(f"social: 10 faces at 10 Hz, {args.load_s:.0f} s")
    in_view: list[int] = []
    phases["social"] = measure(
        "social",
        args.load_s,
        node.pid,
        probe,
        [head.pid],
        stream_faces(probe, people, 10.0, in_view),
        spy=spy,
    )

    # three people standing still, reported at a camera's 30 fps with a detector's
    # pixel noise: how many goals does social send while nobody moves?
    stream_faces(probe, [], 10.0)(time.monotonic() + FACE_GONE_S)  # the ten are gone
    still = stream_faces(probe, list(STATIC_PEOPLE), 30.0, noise_px=1.5, rng=rng)
    still(time.monotonic() + 2.0)
    log(f"social, three still people at 30 fps: {args.load_s:.0f} s")
    phases["social_static"] = measure(
        "social static", args.load_s, node.pid, probe, [head.pid], still, spy=spy
    )

    set_mode("scanning")
    cam = helper(launcher, "camera", "camera", "--rate", "30")
    wait_for("scanning goals", lambda: probe.goals_since(time.monotonic() - 1.0), 20)
    time.sleep(2.0)
    log(f"scanning: 640x480 rgb8 at 30 Hz, {args.load_s:.0f} s")
    phases["scanning"] = measure(
        "scanning", args.load_s, node.pid, probe, [head.pid, cam.pid], spy=spy
    )

    set_mode("disabled")  # the camera helper streams on; the node should stop listening
    time.sleep(2.0)  # the head centres, the camera subscription goes
    log(f"disabled with the camera streaming: {args.load_s:.0f} s")
    phases["disabled_camera"] = measure(
        "disabled+cam", args.load_s, node.pid, probe, [head.pid, cam.pid]
    )
    if node.poll() is not None:
        raise RuntimeError(f"the node exited: {log_of(launcher, 'node')[-3000:]}")
    extras = {"social_faces_in_view_mean": round(sum(in_view) / max(len(in_view), 1), 2)}
    return report(phases, trials, extras)


def report(phases: dict[str, Phase], trials: list[Trial], extras: dict[str, Any]) -> dict[str, Any]:
    lat = [t.latency_ms for t in trials if t.kind != "first" and t.latency_ms is not None]
    first = [t.latency_ms for t in trials if t.kind == "first" and t.latency_ms is not None]
    face = [t.latency_ms for t in trials if t.kind == "face" and t.latency_ms is not None]
    sound = [t.latency_ms for t in trials if t.kind == "sound" and t.latency_ms is not None]
    missing = sum(1 for t in trials if t.latency_ms is None)
    wrong = sum(1 for t in trials if t.latency_ms is not None and not t.target_ok)
    extra = sum(t.extra_goals for t in trials)
    measured = list(phases.values())
    periods = [x for p in measured for x in p.periods_ms]
    jitter = [x for p in measured for x in p.jitter()]
    peak = max(p.hwm_mb for p in phases.values())
    cores = os.cpu_count() or 1
    idle = phases["idle"].cpu
    static = phases["social_static"]

    def vs_idle(cpu: float) -> float:
        return round(cpu / idle, 2) if idle > 0 else math.nan

    out = {
        "latency_ms_p50": round(percentile(lat, 50), 2),
        "latency_ms_p99": round(percentile(lat, 99), 2),
        "tick_period_ms": round(sum(periods) / len(periods), 3) if periods else math.nan,
        "cpu_social": round(phases["social"].cpu, 4),
        "cpu_scanning": round(phases["scanning"].cpu, 4),
        "cpu_disabled_camera": round(phases["disabled_camera"].cpu, 4),
        "cpu_idle": round(idle, 4),
        "social_vs_idle": vs_idle(phases["social"].cpu),
        "scanning_vs_idle": vs_idle(phases["scanning"].cpu),
        "latency_first_face_ms_p50": round(percentile(first, 50), 2),
        "latency_first_face_ms_p99": round(percentile(first, 99), 2),
        "latency_first_face_n": len(first),
        "goals_per_min_social_static": round(static.goals / static.wall_s * 60.0, 1),
        "cpu_social_static": round(static.cpu, 4),
        "jitter_ms_p99": round(percentile(jitter, 99), 2),
        "peak_rss_mb": round(peak, 1),
        "latency_n": len(lat),
        "latency_ms_max": round(max(lat), 2) if lat else math.nan,
        "latency_face_ms_p50": round(percentile(face, 50), 2),
        "latency_face_ms_p99": round(percentile(face, 99), 2),
        "latency_sound_ms_p50": round(percentile(sound, 50), 2),
        "latency_sound_ms_p99": round(percentile(sound, 99), 2),
        "latency_missing_goals": missing,
        "latency_wrong_targets": wrong,
        "latency_extra_goals": extra,
        "cpu_idle_joints": round(phases["idle_joints"].cpu, 4),
        "disabled_camera_vs_idle_joints": round(
            phases["disabled_camera"].cpu / phases["idle_joints"].cpu, 2
        )
        if phases["idle_joints"].cpu > 0
        else math.nan,
        "cpu_latency_phase": round(phases["latency"].cpu, 4),
        "rss_mb_social": round(phases["social"].rss_mb, 1),
        "rss_mb_scanning": round(phases["scanning"].rss_mb, 1),
        "jitter_ms_p99_social": round(percentile(phases["social"].jitter(), 99), 2),
        "jitter_ms_p99_scanning": round(percentile(phases["scanning"].jitter(), 99), 2),
        "tick_period_ms_max": round(max(periods), 2) if periods else math.nan,
        "ticks_n": len(periods),
        "late_ticks": sum(p.late[0] for p in measured),
        "late_ticks_also_on_joints": sum(p.late[1] for p in measured),
        "goals_social": phases["social"].goals,
        "goals_scanning": phases["scanning"].goals,
        **extras,
    }

    print(
        f"\n{'phase':<13} {'wall s':>7} {'node cpu':>9} {'rss MB':>7} {'peak MB':>8} "
        f"{'ticks':>6} {'period ms':>10} {'jit p50':>8} {'jit p99':>8} {'jit max':>8} "
        f"{'late':>6} {'goals':>6} {'helpers':>8} {'machine':>8} {'lock wait':>9}"
    )
    for p in phases.values():
        n = len(p.periods_ms)
        mean = sum(p.periods_ms) / n if n else math.nan
        jit = p.jitter()
        print(
            f"{p.name:<13} {p.wall_s:>7.1f} {p.cpu * 100:>8.2f}% {p.rss_mb:>7.1f} {p.hwm_mb:>8.1f} "
            f"{n:>6} {mean:>10.2f} {percentile(jit, 50):>8.2f} {percentile(jit, 99):>8.2f} "
            f"{max(jit) if jit else math.nan:>8.2f} {f'{p.late[0]}/{p.late[1]}':>6} "
            f"{p.goals:>6} {p.helpers_cpu * 100:>7.1f}% "
            f"{p.machine_busy * 100:>7.0f}% {p.waited_s:>8.1f}s"
        )
    print(
        "  node cpu, helpers (head server, camera): % of one core; machine: every process on\n"
        f"  the machine, % of one core ({cores} cores); jitter: |period - 50 ms|, ms; late:\n"
        "  periods > 10 ms off / of those, how many coincide with a > 30 ms gap in /joint_states\n"
        "  from the head helper (a stall of this process or of the machine, not the node's);\n"
        f"  social: {extras['social_faces_in_view_mean']:.1f} of 10 faces in view per message"
    )
    from ros_adapter.tools.stacks import table

    for p in phases.values():
        if p.stacks:
            print(f"\n{p.name}: py-spy --gil, node CPU {p.cpu * 100:.2f} % (inflated by py-spy)")
            print("\n".join("  " + line for line in table(p.stacks, p.wall_s)))
    print(f"\n{'latency':<8} {'n':>4} {'p50 ms':>8} {'p90 ms':>8} {'p99 ms':>8} {'max ms':>8}")
    for name, values in (
        ("first", first),
        ("face", face),
        ("sound", sound),
        ("followed", lat),
    ):
        print(
            f"{name:<8} {len(values):>4} {percentile(values, 50):>8.2f} "
            f"{percentile(values, 90):>8.2f} {percentile(values, 99):>8.2f} "
            f"{max(values) if values else math.nan:>8.2f}"
        )
    print(
        "  first: a new person's first sighting (confirmed by the second message); face:\n"
        "  a followed face's jump; followed: face and sound together (latency_ms_*)\n"
        f"  goals missing {missing}, wrong target {wrong}, extra goals {extra}"
    )
    print("\ntargets:")
    checks = (
        ("latency p99 <= 55 ms", out["latency_ms_p99"], TARGETS["latency_ms_p99"], "ms"),
        (
            "first face p99 <= 155 ms",
            out["latency_first_face_ms_p99"],
            TARGETS["latency_first_face_ms_p99"],
            "ms",
        ),
        ("cpu idle <= 2.5 %", out["cpu_idle"], TARGETS["cpu_idle"], ""),
        ("cpu social <= 5 %", out["cpu_social"], TARGETS["cpu_social"], ""),
        ("cpu scanning <= 12 %", out["cpu_scanning"], TARGETS["cpu_scanning"], ""),
        (
            "goals/min, 3 still people <= 60",
            out["goals_per_min_social_static"],
            TARGETS["goals_per_min_social_static"],
            "",
        ),
        (
            "disabled+cam <= 1.2x idle+joints",
            out["disabled_camera_vs_idle_joints"],
            TARGETS["disabled_camera_vs_idle_joints"],
            "",
        ),
    )
    for what, value, limit, _unit in checks:
        print(f"  {what:<32} {value:>8} {'ok' if value <= limit else 'MISSED'}")
    print(
        f"\npython {platform.python_version()}, {os.cpu_count()} CPUs, "
        f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}"
    )
    return out


def main() -> None:
    parser = argparse.ArgumentParser(
        description="Latency, CPU, memory and tick jitter of the attention node on a real ROS "
        "master (docs/performance.md)."
    )
    parser.add_argument("--helper", choices=("head", "camera"), help=argparse.SUPPRESS)
    parser.add_argument("--rate", type=float, default=30.0, help=argparse.SUPPRESS)
    parser.add_argument(
        "--node-wrapper",
        metavar="SCRIPT",
        help="run the node as 'python SCRIPT' (a profiling wrapper around the node's main())",
    )
    parser.add_argument("--quick", action="store_true", help="fewer samples (~1 minute)")
    parser.add_argument(
        "--py-spy",
        action="store_true",
        help="py-spy --gil on the node in each load phase: shares by activity (its CPU "
        "figures are then inflated; stacks in build/performance-stacks)",
    )
    parser.add_argument("--load-s", type=float, default=15.0, help="seconds per load phase")
    parser.add_argument("--idle-joints-s", type=float, default=8.0)
    parser.add_argument("--face-trials", type=int, default=110)
    parser.add_argument("--sound-trials", type=int, default=50)
    parser.add_argument(
        "--first-face-trials",
        type=int,
        default=9,
        help="new people appearing before the followed-face series (whose first is one more)",
    )
    args = parser.parse_args()
    if args.helper == "head":
        helper_head()
        return
    if args.helper == "camera":
        helper_camera(args.rate)
        return
    if args.quick:
        args.load_s, args.idle_joints_s, args.face_trials, args.sound_trials = 6.0, 4.0, 30, 16
        args.first_face_trials = 3
    try:
        out = run(args)
    except Stopped as stop:
        log(f"stopped by {stop}: every process it started is stopped")
        sys.exit(stop.exit_code)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
