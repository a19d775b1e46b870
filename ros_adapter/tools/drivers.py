"""``attention-drivers``: random faces and voices, a fixed pose and a still head, to try
the attention node with no simulator and no robot (D5.3 section 5, option 2: the
original unit_tests package's ``overtAttentionDriver``).

    attention-drivers [--x X --y Y --theta DEG] [--seed N] [--topics FILE]
                      [--no-faces] [--no-sound] [--no-joints]

Publishes on the topics of the topics file (keys FaceDetection, SoundLocalization,
RobotPose, JointStates; default ``config/pepperTopics.dat``):

- faces (``cssr_system/face_detection_msg_file``) at 10 Hz: 1 to 3 faces, each with a
  random centroid inside the 640 x 480 image, depth 0.5-3 m in ``centroids[i].z``, a
  size that shrinks with depth, and random mutual gaze;
- the sound direction (``std_msgs/Float32``) at 5 Hz: degrees relative to the head,
  uniform within +-70 (the microphones' range);
- the robot pose (``geometry_msgs/Pose2D``) at 10 Hz: the command line's x, y (metres)
  and theta (DEGREES, as the wire carries it);
- the head joints (``sensor_msgs/JointState``) at 50 Hz: HeadYaw and HeadPitch fixed
  at the neutral pose, so the node has the head angles it plans from. Nothing executes
  the node's head goals, so the head never moves.

Runs until Ctrl-C or SIGTERM, then exits 0; a missing or bad topics file exits 2.
Relative paths are tried from the working directory, then from the repository root.
"""

from __future__ import annotations

import argparse
import random
import sys
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from attention_bt.model.config import AttentionConfig, ConfigError, TopicMap, load_topics

REPO = Path(__file__).resolve().parents[2]
DEFAULT_TOPICS = "config/pepperTopics.dat"
NODE_NAME = "overtAttentionDriver"

IMAGE_WIDTH = 640
IMAGE_HEIGHT = 480
MAX_FACES = 3
DEPTH_RANGE_M = (0.5, 3.0)
FACE_PIXELS_AT_1M = 84.0
"""Width and height (pixels) of a face 1 m away: a 16 cm face in a 640-pixel, 69.5 deg
image. Farther faces are smaller in proportion."""
SOUND_LIMIT_DEG = 70.0

TICK_HZ = 50.0
"""The loop's rate, that of the joint states; the other streams publish every Nth tick."""
EVERY_N_TICKS = {"joints": 1, "faces": 5, "pose": 5, "sound": 10}
"""50, 10, 10 and 5 Hz."""

_NEUTRAL = AttentionConfig()
NEUTRAL_YAW = _NEUTRAL.neutral_yaw  # radians
NEUTRAL_PITCH = _NEUTRAL.neutral_pitch  # radians, -0.2 (slightly up)


# --- what is published (ROS-free) ------------------------------------------------------


@dataclass(frozen=True)
class Face:
    """One detected face: centroid in pixels, depth in metres, size in pixels."""

    label: str
    x: float
    y: float
    depth: float
    size: float
    mutual_gaze: bool


def random_faces(rng: random.Random, most: int = MAX_FACES) -> list[Face]:
    """1 to ``most`` faces with random centroids in the image, depths and gazes."""
    faces = []
    for i in range(rng.randint(1, most)):
        depth = rng.uniform(*DEPTH_RANGE_M)
        faces.append(
            Face(
                label=str(i + 1),
                x=rng.uniform(0.0, IMAGE_WIDTH - 1.0),
                y=rng.uniform(0.0, IMAGE_HEIGHT - 1.0),
                depth=depth,
                size=FACE_PIXELS_AT_1M / depth,
                mutual_gaze=rng.random() < 0.5,
            )
        )
    return faces


def random_direction(rng: random.Random) -> float:
    """A sound direction of arrival: degrees relative to the head, within +-70."""
    return rng.uniform(-SOUND_LIMIT_DEG, SOUND_LIMIT_DEG)


@dataclass(frozen=True)
class DriverOptions:
    """What the command line asks for. Pose in metres and degrees."""

    x: float = 0.0
    y: float = 0.0
    theta_deg: float = 0.0
    seed: int | None = None
    faces: bool = True
    sound: bool = True
    joints: bool = True


# --- ROS ---------------------------------------------------------------------------------


def faces_msg(faces: Sequence[Face]) -> Any:
    from cssr_system.msg import face_detection_msg_file
    from geometry_msgs.msg import Point

    return face_detection_msg_file(
        face_label_id=[f.label for f in faces],
        centroids=[Point(x=f.x, y=f.y, z=f.depth) for f in faces],
        width=[f.size for f in faces],
        height=[f.size for f in faces],
        mutualGaze=[f.mutual_gaze for f in faces],
    )


class Drivers:
    """The publishers and the loop. ``__init__`` takes configuration only; ``start``
    advertises (after ``rospy.init_node``); ``run`` publishes until ``stop`` is set."""

    def __init__(self, topics: TopicMap, options: DriverOptions) -> None:
        self.topics = topics
        self.options = options
        self.rng = random.Random(options.seed)
        self._pubs: dict[str, Any] = {}

    def start(self) -> Drivers:
        import rospy
        from cssr_system.msg import face_detection_msg_file
        from geometry_msgs.msg import Pose2D
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Float32

        wanted = {
            "pose": ("RobotPose", Pose2D, True),
            "faces": ("FaceDetection", face_detection_msg_file, self.options.faces),
            "sound": ("SoundLocalization", Float32, self.options.sound),
            "joints": ("JointStates", JointState, self.options.joints),
        }
        for stream, (key, msg_type, on) in wanted.items():
            if on:
                self._pubs[stream] = rospy.Publisher(self.topics.get(key), msg_type, queue_size=10)
        return self

    @property
    def streams(self) -> list[str]:
        """The streams being published (after :meth:`start`)."""
        return sorted(self._pubs)

    def message(self, stream: str) -> Any:
        """The next message of ``stream``: faces, sound, pose or joints."""
        import rospy
        from geometry_msgs.msg import Pose2D
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Float32, Header

        o = self.options
        if stream == "faces":
            return faces_msg(random_faces(self.rng))
        if stream == "sound":
            return Float32(data=random_direction(self.rng))
        if stream == "pose":
            return Pose2D(x=o.x, y=o.y, theta=o.theta_deg)
        if stream == "joints":
            return JointState(
                header=Header(stamp=rospy.Time.now(), frame_id="base_link"),
                name=["HeadYaw", "HeadPitch"],
                position=[NEUTRAL_YAW, NEUTRAL_PITCH],
                velocity=[0.0, 0.0],
            )
        raise ValueError(f"Drivers.message: unknown stream '{stream}'")

    def run(self, stop: threading.Event) -> None:
        import rospy

        period = 1.0 / TICK_HZ
        next_tick = time.monotonic()
        tick = 0
        while not stop.is_set() and not rospy.is_shutdown():
            for stream, every in EVERY_N_TICKS.items():
                if stream in self._pubs and tick % every == 0:
                    self._pubs[stream].publish(self.message(stream))
            tick += 1
            next_tick += period
            now = time.monotonic()
            if next_tick < now:  # fell behind (a loaded machine): skip, do not burst
                next_tick = now + period
            stop.wait(next_tick - now)


# --- command line ------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="attention-drivers",
        description="Random faces and voices, a fixed robot pose and a still head, for "
        "trying the attention node without a simulator.",
    )
    parser.add_argument("--x", type=float, default=0.0, help="robot x, metres (default 0)")
    parser.add_argument("--y", type=float, default=0.0, help="robot y, metres (default 0)")
    parser.add_argument(
        "--theta", type=float, default=0.0, help="robot heading, degrees CCW (default 0)"
    )
    parser.add_argument("--seed", type=int, default=None, help="random seed (default: none)")
    parser.add_argument(
        "--topics", default=DEFAULT_TOPICS, help="topics file (default %(default)s)"
    )
    parser.add_argument("--no-faces", action="store_true", help="publish no faces")
    parser.add_argument("--no-sound", action="store_true", help="publish no sound direction")
    parser.add_argument("--no-joints", action="store_true", help="publish no joint states")
    return parser


def options_from(args: argparse.Namespace) -> DriverOptions:
    return DriverOptions(
        x=args.x,
        y=args.y,
        theta_deg=args.theta,
        seed=args.seed,
        faces=not args.no_faces,
        sound=not args.no_sound,
        joints=not args.no_joints,
    )


def _resolve(path: str) -> Path:
    candidate = Path(path)
    if candidate.is_absolute() or candidate.exists():
        return candidate
    in_repo = REPO / candidate
    return in_repo if in_repo.exists() else candidate


def load_driver_topics(path: str, options: DriverOptions) -> TopicMap:
    """The topics file, checked for the keys the chosen streams need (ConfigError)."""
    topics = load_topics(_resolve(path))
    needed = ["RobotPose"]
    needed += ["FaceDetection"] if options.faces else []
    needed += ["SoundLocalization"] if options.sound else []
    needed += ["JointStates"] if options.joints else []
    for key in needed:
        topics.get(key)
    return topics


def main(argv: Sequence[str] | None = None) -> int:
    import rospy

    from ros_adapter.lifecycle import serve

    raw = rospy.myargv(list(sys.argv if argv is None else ["attention-drivers", *argv]))[1:]
    args = build_parser().parse_args(raw)
    options = options_from(args)
    try:
        topics = load_driver_topics(args.topics, options)
    except ConfigError as err:
        print(f"attention-drivers: error: {err}", file=sys.stderr)
        return 2
    rospy.init_node(NODE_NAME, disable_signals=True)
    stop = threading.Event()
    drivers = Drivers(topics, options).start()
    where = f"({options.x:g} m, {options.y:g} m, {options.theta_deg:g} deg)"
    ready = (
        f"attention-drivers: publishing {', '.join(drivers.streams)}; "
        f"pose {where} on {topics.get('RobotPose')}"
    )
    return serve("attention-drivers", ready, lambda: drivers.run(stop), stop.set)


if __name__ == "__main__":
    sys.exit(main())
