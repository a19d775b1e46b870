"""The overtAttention node: the attention tree on a Pepper, wire-compatible with the
original C++ node of cssr_system (names and md5sums in ``docs/interfaces.md``).

Threading contract: subscriber callbacks only convert and cache the newest message
under a lock (:mod:`ros_adapter.node.sensors`); the service only validates and queues a
request (:mod:`ros_adapter.node.mode_service`); everything else, the blackboard included,
happens on this module's tick thread at the configured rate.

Run ``attention-node [--config FILE] [--platform robot|simulator]``; private
parameters named like the configuration keys override the file
(``attention-node _tickRate:=10 _verboseMode:=true``).
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
import threading
import time
from pathlib import Path
from typing import Any

from attention_bt.model.config import (
    KEYS,
    AttentionConfig,
    ConfigError,
    TopicMap,
    load_config,
    load_topics,
)
from attention_bt.model.geometry import HeadAngles
from attention_bt.model.motion import minimum_jerk
from attention_bt.ports import Ports

REPO = Path(__file__).resolve().parents[2]
DEFAULT_CONFIG = REPO / "config" / "overtAttentionConfiguration.ini"
NODE_NAME = "overtAttention"
TREE_TOPIC = "/overtAttention/tree"
ROSOUT_TOPICS_PARAM = "/rosout_disable_topics_generation"
HEARTBEAT_S = 10.0
SNAPSHOT_PERIOD_S = 0.2
EVENTS_TOPIC = "/overtAttention/events"


class RosClock:
    """The node's clock: ``rospy.get_time`` (simulated time if /use_sim_time is set).

    On wall-clock ROS time that is ``time.time()``, read here directly: rospy builds a
    genpy ``Time`` to hand back its float, a few microseconds each of the ~150 reads a
    second (every callback's arrival, every tick), 15 % of the idle node's Python time
    by py-spy."""

    def now(self) -> float:
        import rospy

        if rospy.rostime.is_wallclock():
            return time.time()
        return float(rospy.get_time())


class WallRate:
    """``rospy.Rate`` on the monotonic clock, for when ROS time is wall time.

    The same schedule (deadlines one period apart; more than two periods behind, it
    starts again from now) without rospy.Rate's genpy ``Time`` arithmetic, which costs
    ~0.12 ms of CPU a tick, ~0.25 % of a core at 20 Hz (``docs/performance.md``).
    """

    def __init__(self, hz: float) -> None:
        self.period = 1.0 / hz
        self.deadline = time.monotonic() + self.period

    def sleep(self) -> None:
        now = time.monotonic()
        if now - self.deadline > self.period:  # two periods behind (or a clock jump)
            self.deadline = now
        elif self.deadline > now:
            time.sleep(self.deadline - now)
        self.deadline += self.period


def tick_rate(hz: float) -> Any:
    """The tick loop's rate: :class:`WallRate`, or ``rospy.Rate`` under /use_sim_time.

    Simulated time ticks at the rate of ``/clock``; ``reset=True`` makes the rate start
    again, instead of raising, when that clock jumps backwards (a simulator reset).
    """
    import rospy

    return WallRate(hz) if rospy.rostime.is_wallclock() else rospy.Rate(hz, reset=True)


class ClockWatch:
    """Notices the clock jumping backwards (a simulator reset under /use_sim_time).

    Everything stamped before the jump is from the future afterwards: the node then
    forgets its cached readings and restarts the running mode with a fresh request,
    so no timer, fixation or stamp of the old timeline is used.
    """

    TOLERANCE_S = 0.001

    def __init__(self) -> None:
        self.last: float | None = None

    def jumped_back(self, now: float) -> float | None:
        """How far the clock went back since the last call (s), or None."""
        last, self.last = self.last, now
        if last is not None and now < last - self.TOLERANCE_S:
            return last - now
        return None


class InputGaps:
    """Says once when joint states stop being fresh (the head holds) and when they
    return: the log a person on the robot reads, besides the tree's feedback."""

    def __init__(self, timeout_s: float) -> None:
        self.timeout_s = timeout_s
        self.holding = False

    def check(self, joint_age: float | None, ever: bool) -> str | None:
        stale = ever and (joint_age is None or joint_age > self.timeout_s)
        if stale and not self.holding:
            self.holding = True
            age = "never" if joint_age is None else f"{joint_age:.2f} s ago"
            return f"no fresh /joint_states (last {age}): the head holds, nothing is planned"
        if not stale and self.holding:
            self.holding = False
            return "joint states are back: the head moves again"
        return None


class EventPublisher:
    """``/overtAttention/events``: the events :class:`attention_bt.events.EventWatch`
    sees after each tick, as ``attention_msgs/AttentionEvent`` (queue 50, not latched).
    Nothing is logged per event; ``sent`` counts them for the heartbeat."""

    def __init__(self, config: AttentionConfig) -> None:
        from attention_bt.events import EventWatch

        self.watch = EventWatch(config)
        self.sent = 0
        self._pub: Any = None
        self._msg: Any = None
        self._time: Any = None

    def start(self) -> EventPublisher:
        import rospy
        from attention_msgs.msg import AttentionEvent

        self._msg, self._time = AttentionEvent, rospy.Time
        self._pub = rospy.Publisher(EVENTS_TOPIC, AttentionEvent, queue_size=50)
        return self

    def after_tick(self) -> None:
        for event in self.watch.after_tick():
            msg = self._msg(kind=event.kind, person=event.person)
            msg.yaw, msg.pitch = event.direction.yaw, event.direction.pitch
            msg.header.stamp = self._time.from_sec(max(event.stamp, 0.0))
            self._pub.publish(msg)
            self.sent += 1


def load_settings(
    config_path: Path, overrides: dict[str, Any], platform: str | None
) -> tuple[AttentionConfig, TopicMap]:
    """The configuration (file, then ROS parameters) and the platform's topic file."""
    known = {k: v for k, v in overrides.items() if k in KEYS}
    if platform is not None:
        known["platform"] = platform
    config = load_config(config_path, known)
    name = config.robot_topics if config.platform == "robot" else config.simulator_topics
    topics_path = Path(name) if Path(name).is_absolute() else config_path.parent / name
    return config, load_topics(topics_path)


def unknown_parameters(overrides: dict[str, Any]) -> list[str]:
    own = ("config", "platform", "diagnostic_period")  # the last: diagnostic_updater's
    return sorted(k for k in overrides if k not in KEYS and k not in own)


class AttentionNode:
    """Builds the ports and the tree, ticks it, publishes status and snapshots."""

    def __init__(self, config: AttentionConfig, topics: TopicMap) -> None:
        self.config = config
        self.topics = topics

    def start(self) -> None:
        import rospy
        from std_msgs.msg import String

        from attention_bt.model.modes import ModeInbox
        from trees import AttentionTree, create_attention_tree

        from .base import TwistBasePort
        from .diagnostics import DiagnosticPublisher
        from .head import ActionHeadPort
        from .health import NodeHealth
        from .look_at import LookAtInput
        from .mode_service import ModeService, StatusPublisher
        from .sensors import RosSensorSource
        from .tree_topics import TreePublishers
        from .tuning import LiveTuning

        self.clock = RosClock()
        self.inbox = ModeInbox()
        sensors = RosSensorSource(self.topics, self.config, self.clock.now)
        self.sensors = sensors.start(camera=False)  # the camera when needed: _want_camera
        self.head = ActionHeadPort(self.topics.get("Head")).start()
        self.base = TwistBasePort(
            self.topics.get("Wheels"),
            self.config.base_topic_semantics,
            self.config.base_angular_velocity,
        ).start()
        self.service = ModeService(self.inbox).start()
        self.look_at = LookAtInput(self.inbox, self.config.world_frame).start()
        self.status_pub = StatusPublisher().start()
        self.events = EventPublisher(self.config).start()
        self.tree_pub = rospy.Publisher(TREE_TOPIC, String, queue_size=1, latch=True)
        self.diagnostics = DiagnosticPublisher(self.config) if self.config.verbose_mode else None
        ports = Ports(self.head, self.base, self.sensors, self.clock, self.inbox)
        self.root = create_attention_tree(self.config, ports)
        self.tree = AttentionTree(self.root)
        self.tree.setup(timeout=5.0)
        self.tree_topics = TreePublishers(self.clock.now).start()  # for rqt_py_trees
        self.tree.add_visitor(self.tree_topics.visitor)
        self.health = NodeHealth(
            self.config, self.sensors, self.head, self.clock.now, self._blackboard
        )
        self.tuning = LiveTuning(self.config).start()  # dynamic_reconfigure: ~set_parameters
        rospy.loginfo(
            "%s: camera %s, %s strategy, %.0f Hz, head %s, wheels %s (%s)",
            NODE_NAME,
            self.config.camera,
            self.config.social_attention_mode,
            self.config.tick_rate_hz,
            self.topics.get("Head"),
            self.topics.get("Wheels"),
            self.config.base_topic_semantics,
        )

    def run(self, stop: threading.Event) -> None:
        import rospy
        from std_msgs.msg import String

        from trees.render import snapshot

        rate = tick_rate(self.config.tick_rate_hz)
        clock_watch = ClockWatch()
        gaps = InputGaps(self.config.joint_state_timeout_s)
        started = time.monotonic()
        next_beat = started + HEARTBEAT_S
        next_snapshot = 0.0
        tree_sent = False
        next_waiting = started
        ticks = 0
        while not rospy.is_shutdown() and not stop.is_set():
            self.tuning.apply()  # a reconfigure request accepted since the last tick
            back = clock_watch.jumped_back(self.clock.now())
            if back is not None:
                self._restart_after_clock_jump(back)
            self.tree.tick()
            ticks += 1
            self._want_camera()
            self.health.update()  # /diagnostics, at the updater's own period
            self._report_gaps(gaps)
            status = self.root_status()
            if status is not None:
                self.status_pub.publish(status)
            self.events.after_tick()  # /overtAttention/events
            self.look_at.publish(self._blackboard("mode"), status)  # while look_at runs
            wall = time.monotonic()
            if wall >= next_snapshot:
                next_snapshot = wall + SNAPSHOT_PERIOD_S
                if self.tree_pub.get_num_connections() > 0 or not tree_sent:
                    # built only for a listener (0.26 % of a core at 5 Hz for nobody);
                    # once at the start, so that the latched topic has a tree
                    self.tree_pub.publish(String(data=json.dumps(snapshot(self.root))))
                    tree_sent = True
                self.tree_topics.publish(self.root)
                if self.diagnostics is not None:
                    self.diagnostics.publish()
            next_waiting = self._report_waiting(wall, next_waiting)
            if wall >= next_beat:
                next_beat = wall + HEARTBEAT_S
                state = f"{status.state}/{status.value}" if status else "no status"
                events = self.events.sent
                rospy.loginfo(
                    "%s: running (%d ticks, %s, %d events)", NODE_NAME, ticks, state, events
                )
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break

    def _restart_after_clock_jump(self, back: float) -> None:
        """The clock went back: the one place the old timeline ends. The readings and
        pose histories, the arrival records and the health's tick record go together;
        the running mode starts afresh unless a request the service accepted is
        waiting (that one is never dropped)."""
        import rospy

        self.sensors.forget_all()
        self.health.restart()
        mode = self._blackboard("mode")
        state = getattr(mode, "state", None)
        if not isinstance(state, str):
            then = "no mode to restart"
        elif self.inbox.restart(state, getattr(mode, "location", None)) is None:
            then = "the request waiting runs next"
        else:
            then = f"{state} restarted"
        rospy.logwarn(
            "%s: the clock jumped back %.2f s (simulator reset?): readings forgotten, %s",
            NODE_NAME,
            back,
            then,
        )

    def _want_camera(self) -> None:
        """Subscribe to the camera only while the requested or running mode reads frames
        (social only while ``motionStimulus`` is on: tuned live, it counts at once)."""
        from .sensors import camera_needed

        states = [getattr(self._blackboard(k), "state", None) for k in ("mode", "running")]
        why = camera_needed(states, self.config.verbose_mode, self.config.motion_stimulus)
        self.sensors.want_camera(why, states[0] or "no mode")

    def _report_gaps(self, gaps: InputGaps) -> None:
        import rospy

        ages = self._blackboard("input_ages") or {}
        joints_topic = self.topics.get("JointStates")
        ever = self.sensors.first_arrivals().get(joints_topic) is not None
        said = gaps.check(ages.get("joints"), ever)
        if said is not None:
            (rospy.logwarn if gaps.holding else rospy.loginfo)("%s: %s", NODE_NAME, said)

    def _blackboard(self, name: str) -> Any:
        import py_trees

        from attention_bt.blackboard import DEFAULT_NAMESPACE, key

        try:
            return py_trees.blackboard.Blackboard.get(key(DEFAULT_NAMESPACE, name))
        except KeyError:
            return None

    def root_status(self) -> Any:
        return self._blackboard("status")

    def _report_waiting(self, wall: float, next_waiting: float) -> float:
        """Every 2 s, say which inputs are still awaited (the sensors log each arrival)."""
        if wall < next_waiting:
            return next_waiting
        return wall + 2.0 if self.sensors.log_waiting() else float("inf")

    def shutdown(self) -> None:
        """Centre the head (neutral pose), stop the base, withdraw the service."""
        import rospy

        joints = self.sensors.snapshot().joints
        start = joints.value if joints is not None else HeadAngles(0.0, 0.0)
        neutral = HeadAngles(self.config.neutral_yaw, self.config.neutral_pitch)
        assert isinstance(start, HeadAngles)
        try:
            self.base.stop()
            outcome = self.head.neutral(
                minimum_jerk(start, neutral, self.config.peak_head_velocity)
            )
            rospy.loginfo("%s: head back to neutral (%s)", NODE_NAME, outcome.value)
        except Exception as err:  # shutting down: report, never raise
            rospy.logwarn("%s: could not centre the head on shutdown: %s", NODE_NAME, err)
        self.service.shutdown()
        self.tuning.shutdown()
        self.look_at.shutdown()
        self.head.shutdown()


def _settings_or_exit(
    config_path: Path, params: dict[str, Any], platform: str | None
) -> tuple[AttentionConfig, TopicMap] | None:
    try:
        return load_settings(config_path, params, platform)
    except ConfigError as err:
        print(f"attention-node: bad configuration: {err}", file=sys.stderr, flush=True)
        return None


def main(argv: list[str] | None = None) -> int:
    import rospy
    from rospy.client import load_command_line_node_params

    raw = sys.argv if argv is None else argv
    parser = argparse.ArgumentParser(
        prog="attention-node",
        description=(
            "The overtAttention node: the attention tree on a Pepper (social, scanning, "
            "seeking, location and disabled modes), wire-compatible with the original C++ "
            "node of cssr_system: the service /overtAttention/set_mode and the status "
            "topic /overtAttention/mode, with the same names and md5sums "
            "(docs/interfaces.md)."
        ),
        epilog=(
            "Private parameters _key:=value override any configuration key, e.g. "
            "attention-node _tickRate:=10 _engagementMode:=semi _verboseMode:=true. "
            f"Every key, with its unit, default and allowed range: {DEFAULT_CONFIG}. "
            "A bad file, key or value stops start-up with a message naming it."
        ),
    )
    parser.add_argument(
        "--config",
        type=Path,
        default=None,
        help=f"configuration .ini file (default {DEFAULT_CONFIG.name}; or _config:=FILE)",
    )
    parser.add_argument(
        "--platform",
        choices=("robot", "simulator"),
        default=None,
        help="whose topic names to use (default: the file's platform key)",
    )
    args = parser.parse_args(rospy.myargv(raw)[1:])
    # Check the file and the command line's _key:=value parameters before touching ROS,
    # so a bad configuration stops start-up at once (even with no master running).
    cli = load_command_line_node_params(raw)
    config_path = args.config or Path(cli.get("config", DEFAULT_CONFIG))
    if _settings_or_exit(config_path, cli, args.platform or cli.get("platform")) is None:
        return 2
    # Our own signal handling: Ctrl-C ends the tick loop, then the head is centred
    # while rospy can still talk, then rospy shuts down.
    rospy.init_node(NODE_NAME, disable_signals=True)
    if not rospy.has_param(ROSOUT_TOPICS_PARAM):
        # rospy reads it on every log line, from the master unless it is set (each call
        # blocks the logging thread, the tick's when it logs); False is its default
        rospy.set_param(ROSOUT_TOPICS_PARAM, False)
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    params = rospy.get_param("~", {})  # the command line's and a launch file's
    params = params if isinstance(params, dict) else {}
    config_path = args.config or Path(params.get("config", DEFAULT_CONFIG))
    settings = _settings_or_exit(config_path, params, args.platform or params.get("platform"))
    if settings is None:
        rospy.logfatal("%s: bad configuration (see above)", NODE_NAME)
        return 2
    config, topics = settings
    for name in unknown_parameters(params):
        rospy.logwarn("%s: ignoring unknown private parameter ~%s", NODE_NAME, name)
    node = AttentionNode(config, topics)
    node.start()
    try:
        node.run(stop)
    finally:
        node.shutdown()
        rospy.signal_shutdown("attention node stopped")
    return 0


if __name__ == "__main__":
    sys.exit(main())
