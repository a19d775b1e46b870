"""``attention-sim``: the simulated Pepper and world as a ROS node.

    attention-sim --scenario scenarios/one_person.yaml [--camera RealSenseCamera]
        [--topics config/simulatorTopics.dat] [--base-semantics moveto|velocity]
        [--camera-rate 10] [--sound-noise 10] [--log FILE] [--seed N]
        [--truth-topic /attention_sim/ground_truth] [--ideal] [--realism KEY=VALUE ...]

The sensors and the head are the robot's (latency, missed and false detections, label
changes, a lagging head: the scenario's ``realism:``, defaults if it has none);
``--ideal`` switches every such effect off, whatever the scenario says. ``--realism
KEY=VALUE`` (repeatable) sets one ``realism:`` key over those, e.g. ``--realism
fov_scale=1.2 --realism head_fault=abort --realism head_fault_start_s=5
--realism head_fault_duration_s=3`` (the world's numbers: the node's configuration
does not change). A bad key or value exits 2 naming it.

Runs until Ctrl-C (SIGINT) or SIGTERM and then exits 0. A missing or malformed
scenario or topics file exits 2 with a message naming the file and the field. Relative
paths are tried from the working directory first, then from the repository root.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from attention_bt.model.config import CAMERA_NAMES, ConfigError, TopicMap, load_topics
from attention_bt.sim.base import SEMANTICS
from attention_bt.sim.realism import Realism, RealismError, with_overrides
from attention_bt.sim.world import Scenario, ScenarioError, load_scenario
from ros_adapter.sim import GROUND_TRUTH_TOPIC

REPO = Path(__file__).resolve().parents[2]
DEFAULT_TOPICS = "config/simulatorTopics.dat"


def _resolve(path: str) -> Path:
    candidate = Path(path)
    if candidate.is_absolute() or candidate.exists():
        return candidate
    in_repo = REPO / candidate
    return in_repo if in_repo.exists() else candidate


def _rate(text: str) -> float:
    value = float(text)
    if not (math.isfinite(value) and 0.0 < value <= 60.0):
        raise argparse.ArgumentTypeError(f"expected a rate in Hz between 0 and 60, got {text}")
    return value


def _noise(text: str) -> float:
    value = float(text)
    if not (math.isfinite(value) and value >= 0.0):
        raise argparse.ArgumentTypeError(f"expected degrees >= 0, got {text}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="attention-sim",
        description="Simulated Pepper (head, base, camera, face and sound detection) "
        "in a scripted world, for the attention controller.",
    )
    parser.add_argument("--scenario", required=True, help="scenario YAML file")
    parser.add_argument(
        "--camera",
        default="RealSenseCamera",
        choices=CAMERA_NAMES,
        help="camera whose topic, size and field of view are simulated (default %(default)s)",
    )
    parser.add_argument(
        "--topics", default=DEFAULT_TOPICS, help="topics file (default %(default)s)"
    )
    parser.add_argument(
        "--base-semantics",
        default="moveto",
        choices=SEMANTICS,
        help="meaning of the Wheels Twist's angular.z: relative angle (moveto) or rad/s "
        "(velocity) (default %(default)s)",
    )
    parser.add_argument(
        "--camera-rate",
        type=_rate,
        default=10.0,
        help="frames and face detections per second (default %(default)s)",
    )
    parser.add_argument(
        "--sound-noise",
        type=_noise,
        default=10.0,
        help="standard deviation of the sound direction noise, degrees (default %(default)s)",
    )
    parser.add_argument("--log", default=None, help="append the ground truth as JSON lines")
    parser.add_argument(
        "--truth-topic",
        default=GROUND_TRUTH_TOPIC,
        help="topic of the ground truth JSON (default %(default)s)",
    )
    parser.add_argument(
        "--seed", type=int, default=None, help="random seed (default: the scenario's)"
    )
    parser.add_argument(
        "--ideal",
        action="store_true",
        help="no realism: instant, exact sensors and a head that follows its trajectory "
        "exactly, whatever the scenario's realism says",
    )
    parser.add_argument(
        "--realism",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="one realism setting (a key of the scenario's realism:), over the scenario's "
        "or --ideal's; repeatable, applied in order",
    )
    return parser


def load_inputs(scenario_path: str, topics_path: str) -> tuple[Scenario, TopicMap]:
    """Scenario and topics, or ScenarioError / ConfigError naming the file and field."""
    scenario = load_scenario(_resolve(scenario_path))
    topics = load_topics(_resolve(topics_path))
    return scenario, topics


def main(argv: Sequence[str] | None = None) -> int:
    raw = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args([a for a in raw if ":=" not in a])  # ROS remaps pass
    try:
        scenario, topics = load_inputs(args.scenario, args.topics)
        needed = (
            "Head",
            "Wheels",
            "RobotPose",
            "JointStates",
            "FaceDetection",
            "SoundLocalization",
            args.camera,
        )
        for key in needed:
            topics.get(key)
        if not args.truth_topic.startswith("/"):
            raise ConfigError("--truth-topic", "truth-topic", args.truth_topic, "not absolute")
        base = Realism.ideal() if args.ideal else scenario.realism
        with_overrides(base, args.realism)  # refused here, before ROS, naming the key
    except RealismError as err:
        print(f"attention-sim: error: --realism: {err}", file=sys.stderr)
        return 2
    except (ScenarioError, ConfigError) as err:
        print(f"attention-sim: error: {err}", file=sys.stderr)
        return 2

    import rospy

    from ros_adapter.lifecycle import serve
    from ros_adapter.sim.node import SimNode, SimOptions

    options = SimOptions(
        camera=args.camera,
        base_semantics=args.base_semantics,
        camera_rate=args.camera_rate,
        sound_noise_deg=args.sound_noise,
        seed=args.seed,
        log_path=args.log,
        truth_topic=args.truth_topic,
        ideal=args.ideal,
        realism_overrides=tuple(args.realism),
    )
    rospy.init_node("attention_sim", disable_signals=True)
    node = SimNode(scenario, topics, options)
    node.start()
    ready = (
        f"attention-sim ready: scenario '{scenario.name}' ({len(scenario.people)} people), "
        f"camera {args.camera} on {topics.get(args.camera)} at {args.camera_rate:g} Hz, "
        f"base {args.base_semantics} on {topics.get('Wheels')}, "
        f"realism {node.realism.describe()}"
    )
    return serve("attention-sim", ready, node.run, node.stop)


if __name__ == "__main__":
    sys.exit(main())
