"""Record a session on the robot, and judge it afterwards: ``attention-record`` and
``attention-quality --bag FILE``.

``attention-record`` writes, with the rosbag Python API, the topics that tell how the
robot attended: its joint states, the face detector's and the sound localiser's
messages, the pose, and the node's status on ``/overtAttention/mode`` (the topic names
of the platform's topics file; no camera frames, which would make the bag huge). With
``--with-truth`` it also keeps the simulator's ground truth (for comparing, in tests,
what the bag alone says with what really happened).

``attention-quality --bag FILE`` reads such a bag into an
:class:`attention_bt.metrics.session.Session` and prints, without any ground truth,
what can be measured (``attention_bt.metrics.session``): time with a face centred while
faces are present, the dwell distribution, the time to orient to a new voice, head
velocity and jerk, joint-limit violations, the mode and status timeline; then one
JSON object as the last line, and plots in ``--out``.
"""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import threading
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from attention_bt.metrics.motion import head_motion
from attention_bt.metrics.session import (
    Session,
    dwells,
    face_centred_share,
    head_limits,
    orient_times,
    status_timeline,
)
from attention_bt.model.config import load_config, load_topics

REPO = Path(__file__).resolve().parents[2]
DEFAULT_CONFIG = REPO / "config" / "overtAttentionConfiguration.ini"
STATUS_TOPIC = "/overtAttention/mode"
TRUTH_TOPIC = "/attention_sim/ground_truth"


def _topics(config_path: Path, platform: str) -> dict[str, str]:
    config = load_config(config_path, {"platform": platform})
    name = config.robot_topics if platform == "robot" else config.simulator_topics
    topics = load_topics(config_path.parent / name)
    return {
        "joints": topics.get("JointStates"),
        "faces": topics.get("FaceDetection"),
        "sound": topics.get("SoundLocalization"),
        "pose": topics.get("RobotPose"),
        "status": STATUS_TOPIC,
    }


# ----------------------------------------------------------------------------------
# recording
# ----------------------------------------------------------------------------------


def record(argv: Sequence[str] | None = None) -> int:
    """``attention-record``: the session's topics into a bag, until Ctrl-C or
    ``--duration``."""
    parser = argparse.ArgumentParser(
        prog="attention-record",
        description=(
            "Record a session into a rosbag (rosbag Python API): joint states, the face "
            "detector's and the sound localiser's messages, the pose and the node's status "
            "on /overtAttention/mode, under the topic names of the platform's topics file "
            "(no camera frames). Stops on Ctrl-C, SIGTERM or after --duration. Judge the "
            "bag afterwards with attention-quality --bag FILE."
        ),
    )
    parser.add_argument(
        "--out", type=Path, default=Path("attention.bag"), help="bag file (attention.bag)"
    )
    parser.add_argument("--duration", type=float, default=None, help="seconds, then stop")
    parser.add_argument(
        "--platform",
        choices=("robot", "simulator"),
        default="robot",
        help="whose topic names to record (robot: config/pepperTopics.dat)",
    )
    parser.add_argument(
        "--config", type=Path, default=DEFAULT_CONFIG, help=f"configuration ({DEFAULT_CONFIG.name})"
    )
    parser.add_argument(
        "--with-truth", action="store_true", help="also the simulator's ground truth"
    )
    import rospy

    args = parser.parse_args(rospy.myargv(list(sys.argv if argv is None else argv))[1:])
    import rosbag
    from cssr_system.msg import Status, face_detection_msg_file
    from geometry_msgs.msg import Pose2D
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float32, String

    topics = _topics(args.config, args.platform)
    types: dict[str, type[Any]] = {
        topics["joints"]: JointState,
        topics["faces"]: face_detection_msg_file,
        topics["sound"]: Float32,
        topics["pose"]: Pose2D,
        STATUS_TOPIC: Status,
    }
    if args.with_truth:
        types[TRUTH_TOPIC] = String
    rospy.init_node("attention_record", anonymous=True, disable_signals=True)
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, lambda *_: stop.set())
    lock = threading.Lock()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    bag = rosbag.Bag(str(args.out), "w")
    counts = dict.fromkeys(types, 0)

    def keep(topic: str) -> Any:
        def on_message(msg: Any) -> None:
            with lock:
                if not stop.is_set():
                    bag.write(topic, msg, rospy.Time.now())
                    counts[topic] += 1

        return on_message

    subscribers = [
        rospy.Subscriber(topic, cls, keep(topic), queue_size=100) for topic, cls in types.items()
    ]
    print(f"attention-record: recording {', '.join(types)} into {args.out}", flush=True)
    stop.wait(args.duration)
    stop.set()
    for sub in subscribers:
        sub.unregister()
    with lock:
        bag.close()
    rospy.signal_shutdown("recorded")
    print(f"attention-record: wrote {args.out}: {json.dumps(counts)}", flush=True)
    return 0


# ----------------------------------------------------------------------------------
# analysis
# ----------------------------------------------------------------------------------


def read_session(
    path: Path, config_path: Path = DEFAULT_CONFIG, platform: str = "robot"
) -> Session:
    """A bag written by ``attention-record`` as a :class:`Session` (the platform's
    topic names; the configured camera and sound latency)."""
    import rosbag

    from ros_adapter.conversions import (
        faces_from_msg,
        head_from_joint_state,
        head_velocity_from_joint_state,
    )

    config = load_config(config_path, {"platform": platform})
    topics = _topics(config_path, platform)
    session = Session(config.camera_spec(), sound_latency_s=config.sound_localization_latency_s)
    with rosbag.Bag(str(path)) as bag:
        for topic, msg, stamp in bag.read_messages():
            t = stamp.to_sec()
            if topic == topics["joints"]:
                head = head_from_joint_state(msg)
                if head is not None:
                    session.joints.append((_stamp_or(msg, t), head.yaw, head.pitch))
                    velocity = head_velocity_from_joint_state(msg)
                    if velocity is not None:
                        session.joint_velocities.append(velocity)
            elif topic == topics["faces"]:
                frame, _ = faces_from_msg(msg, session.camera, t, None)
                session.faces.append((t, frame.faces))
            elif topic == topics["sound"] and math.isfinite(float(msg.data)):
                session.voices.append((t, float(msg.data)))
            elif topic == STATUS_TOPIC:
                session.status.append((t, str(msg.state), int(msg.value)))
    return session


def _stamp_or(msg: Any, received: float) -> float:
    """A message's own ``header.stamp`` (when it was measured), or the time the recorder
    received it when the stamp is zero: a joint state reaches the recorder a varying few
    milliseconds late, which over 20 ms steps reads as velocity."""
    stamp = msg.header.stamp.to_sec()
    return float(stamp) if stamp > 0.0 else received


def summarise_session(session: Session) -> dict[str, Any]:
    """The figures of a session, as one JSON-ready mapping."""
    import statistics

    share = face_centred_share(session)
    rests = dwells(session)
    orients = orient_times(session)
    answered = [o for o in orients if o is not None]
    if len(session.joint_velocities) == len(session.joints):
        motion = head_motion(
            [(*j, *v) for j, v in zip(session.joints, session.joint_velocities, strict=True)]
        )
    else:  # positions over stamps: up to +-10 % at 200 deg/s (see head_motion)
        motion = head_motion(session.joints)
    return {
        "duration_s": round(session.end - session.start, 2),
        "face_centred_share": None if share.share is None else round(share.share, 4),
        "faces_present_s": round(share.with_faces_s, 2),
        "dwells": len(rests),
        "median_dwell_s": round(statistics.median(rests), 3) if rests else None,
        "voices": len(orients),
        "orient_voice_s": round(statistics.median(answered), 3) if answered else None,
        "voices_unanswered": sum(1 for o in orients if o is None),
        "peak_velocity_dps": round(motion.peak_velocity_deg_s, 1),
        "peak_jerk_dps3": round(motion.peak_jerk_deg_s3, 0),
        "limit_violations": head_limits(session),
        "statuses": [
            {"t": round(t - session.start, 2), "state": s, "value": v}
            for t, s, v in status_timeline(session)
        ],
    }


def _plots(session: Session, out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    t0 = session.start
    fig, ax = plt.subplots(figsize=(9, 3.2))
    ax.plot(
        [j[0] - t0 for j in session.joints],
        [math.degrees(j[1]) for j in session.joints],
        label="head yaw",
    )
    if session.voices and session.joints:
        import numpy as np

        joints = np.array(sorted(session.joints))
        heard = [
            (
                t - t0,
                math.degrees(
                    float(np.interp(t - session.sound_latency_s, joints[:, 0], joints[:, 1]))
                )
                + d,
            )
            for t, d in session.voices
        ]
        ax.scatter(
            [h[0] for h in heard], [h[1] for h in heard], s=6, c="tab:red", label="voice heard from"
        )
    ax.set_xlabel("s")
    ax.set_ylabel("deg")
    ax.legend(loc="upper right")
    yaw = out / "session_head_yaw.png"
    fig.tight_layout()
    fig.savefig(yaw, dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(5, 3))
    ax.hist(dwells(session), bins=20)
    ax.set_xlabel("dwell (s)")
    hist = out / "session_dwells.png"
    fig.tight_layout()
    fig.savefig(hist, dpi=110)
    plt.close(fig)
    return [yaw, hist]


def quality(argv: Sequence[str] | None = None) -> int:
    """``attention-quality --bag FILE``: the figures of a recorded session."""
    parser = argparse.ArgumentParser(
        prog="attention-quality",
        description=(
            "The figures of a session recorded with attention-record, with no ground truth: "
            "time with a face within 5 deg of the image centre while faces are present, "
            "the dwell distribution, time to orient to a new voice, head velocity and "
            "jerk, joint-limit violations, the mode and status timeline. Prints a table, "
            "then one JSON object as the last line; plots go to --out."
        ),
    )
    parser.add_argument("--bag", type=Path, required=True, help="the recorded bag")
    parser.add_argument(
        "--platform",
        choices=("robot", "simulator"),
        default="robot",
        help="whose topic names the bag has (as recorded)",
    )
    parser.add_argument(
        "--config", type=Path, default=DEFAULT_CONFIG, help=f"configuration ({DEFAULT_CONFIG.name})"
    )
    parser.add_argument("--out", type=Path, default=None, help="folder for the plots")
    args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    if not args.bag.exists():
        print(f"attention-quality: no such bag: {args.bag}", file=sys.stderr)
        return 2
    session = read_session(args.bag, args.config, args.platform)
    figures = summarise_session(session)
    for name, value in figures.items():
        if name != "statuses":
            print(f"{name:22s} {value}")
    for change in figures["statuses"]:
        print(f"  {change['t']:7.2f} s  {change['state']}/{change['value']}")
    if args.out is not None:
        for path in _plots(session, args.out):
            print(f"plot: {path}")
    print(json.dumps(figures))
    return 0
