"""Live tuning of a running overtAttention node with dynamic_reconfigure, on a real master.

The node runs in its own process (its log to a file), the simulator (an empty room)
serves the head and publishes joint states and the pose. The test process changes the
node's configuration both ways a person would: with the ``dynparam`` command line and
with ``dynamic_reconfigure.client.Client``. The effect is observed from outside, as any
ROS tool sees it: the head goals on actionlib's goal topic (their points' velocities)
after ``peakHeadVelocity`` changed, and what ``dynparam get`` reports.
"""

from __future__ import annotations

import ast
import contextlib
import math
import subprocess
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from .harness import REPO, WAIT_S, RosMaster, wait_for

HEAD = "/pepper_dcm/Head_controller/follow_joint_trajectory"
NODE = "/overtAttention"
VENV_BIN = REPO / ".venv" / "bin"
DYNPARAM = "/usr/lib/dynamic_reconfigure/dynparam"  # Debian's python3-dynamic-reconfigure
SYSTEM_PYTHON = "/usr/bin/python3"  # the interpreter the ROS command-line tools run under
LEFT = (2.0, 2.0 * math.tan(math.radians(40.0)), 1.2)  # 40 deg to the left, within 50
RIGHT = (2.0, -LEFT[1], 1.2)  # 40 deg to the right: an 80 deg gaze shift from LEFT


class Watcher:
    """Statuses and head goals as the test process receives them."""

    def __init__(self) -> None:
        import rospy
        from control_msgs.msg import FollowJointTrajectoryActionGoal
        from cssr_system.msg import Status

        self.lock = threading.Lock()
        self.statuses: list[tuple[float, str, int]] = []
        self.goals: list[tuple[float, Any]] = []
        self.subs = [
            rospy.Subscriber(f"{NODE}/mode", Status, self._status, queue_size=100),
            rospy.Subscriber(
                f"{HEAD}/goal", FollowJointTrajectoryActionGoal, self._goal, queue_size=100
            ),
        ]

    def _status(self, msg: Any) -> None:
        with self.lock:
            self.statuses.append((time.monotonic(), msg.state, msg.value))

    def _goal(self, msg: Any) -> None:
        with self.lock:
            self.goals.append((time.monotonic(), msg.goal.trajectory))

    def status_since(self, t0: float, state: str, value: int) -> bool:
        with self.lock:
            return any(t >= t0 and s == state and v == value for t, s, v in self.statuses)

    def ticks_since(self, t0: float, state: str) -> int:
        """Statuses of ``state`` since ``t0``: the node publishes one a tick."""
        with self.lock:
            return sum(1 for t, s, _ in self.statuses if t >= t0 and s == state)

    def first_goal_since(self, t0: float, side: float = 0.0) -> Any:
        """The first head goal received since ``t0``; with ``side`` (+1 left, -1 right)
        the first that ends on that side: a correction of the previous move, still
        under way, is not the answer to a new request."""
        with self.lock:
            return next(
                (g for t, g in self.goals if t >= t0 and final_yaw_deg(g) * side >= 0.0), None
            )

    def close(self) -> None:
        for sub in self.subs:
            sub.unregister()


def peak_velocity_deg(trajectory: Any) -> float:
    """The fastest joint velocity among a trajectory's points (deg/s)."""
    return max(math.degrees(abs(v)) for p in trajectory.points for v in p.velocities)


@dataclass
class Rig:
    ros: RosMaster
    node: subprocess.Popen[str]
    node_log: Path
    watcher: Watcher

    def node_says(self) -> str:
        if not self.node_log.exists():
            return ""
        return self.node_log.read_text(encoding="utf-8", errors="replace")

    def wait_log(self, text: str, timeout: float = WAIT_S) -> str:
        """The first line of the node's log that contains ``text``."""

        def found() -> str | None:
            return next((line for line in self.node_says().splitlines() if text in line), None)

        return wait_for(f"'{text}' in the node's log", found, timeout)

    def dynparam(self, *args: str) -> subprocess.CompletedProcess[str]:
        done = self.ros.run([SYSTEM_PYTHON, DYNPARAM, *args, "--timeout=10"], timeout=30)
        assert done.returncode == 0, done.stdout + done.stderr
        return done

    def dynparam_get(self) -> dict[str, Any]:
        out = self.dynparam("get", NODE).stdout.strip()
        values: dict[str, Any] = ast.literal_eval(out.splitlines()[-1])
        return values

    def look_at(self, point: tuple[float, float, float]) -> Any:
        """Ask for location mode at ``point``; the first head trajectory it sends, once the head
        holds the point (location/2)."""
        import rospy
        from cssr_system.srv import setMode

        t0 = time.monotonic()
        proxy = rospy.ServiceProxy(f"{NODE}/set_mode", setMode)
        assert proxy("location", *point).mode_set_success == 1
        # the goal first, with time to spare: a loaded machine delivers it late (one
        # second was not always enough), and a location/2 still published from the
        # previous point may arrive before it
        side = math.copysign(1.0, point[1])
        goal = wait_for("a head goal", lambda: self.watcher.first_goal_since(t0, side), 20)
        # held once a location/2 comes after the goal (one from the previous point may
        # still arrive between the request and the goal)
        t1 = time.monotonic()
        wait_for("location/2", lambda: self.watcher.status_since(t1, "location", 2), 20)
        return goal

    def client(self) -> Any:
        import dynamic_reconfigure.client

        return dynamic_reconfigure.client.Client(NODE, timeout=10)


@pytest.fixture(scope="module")
def rig(ros_node: RosMaster) -> Iterator[Rig]:
    import rospy

    with contextlib.suppress(KeyError):
        rospy.delete_param(NODE)  # no earlier node's private parameters
    sim = ros_node.start(
        [str(VENV_BIN / "attention-sim"), "--scenario", str(REPO / "scenarios" / "nobody.yaml")],
        "tuning-sim",
    )
    node = ros_node.start(
        [
            str(VENV_BIN / "attention-node"),
            "_platform:=simulator",
            "_initialMode:=disabled",
            "_socialFixationTime:=2.5",  # a private parameter: the server starts from it
        ],
        "tuning-node",
    )
    rospy.wait_for_service(f"{NODE}/set_mode", timeout=30)
    rospy.wait_for_service(f"{NODE}/set_parameters", timeout=WAIT_S)
    watcher = Watcher()
    try:
        yield Rig(ros_node, node, ros_node.log_dir / "tuning-node.log", watcher)
    finally:
        watcher.close()
        RosMaster.stop_process(node)
        RosMaster.stop_process(sim)
        with contextlib.suppress(KeyError):
            rospy.delete_param(NODE)


def test_dynparam_get_reports_the_running_configuration(rig: Rig) -> None:
    values = rig.dynparam_get()
    assert values["peakHeadVelocity"] == 200.0  # the file's
    assert values["socialFixationTime"] == 2.5  # the private parameter's
    assert values["engagementMode"] == "unengaged"
    assert values["faceStimulus"] is True
    assert "tuned:" not in rig.node_says()  # the server's first callback changed nothing


def test_dynparam_set_a_lower_peak_velocity_slows_the_next_head_move(rig: Rig) -> None:
    rig.look_at(RIGHT)  # start from one side
    fast = peak_velocity_deg(rig.look_at(LEFT))
    rig.dynparam("set", NODE, "peakHeadVelocity", "60")
    rig.wait_log("tuned: peakHeadVelocity 200 -> 60")
    assert rig.dynparam_get()["peakHeadVelocity"] == 60.0
    slow = peak_velocity_deg(rig.look_at(RIGHT))  # the same 80 deg shift back
    assert fast > 150.0  # 200 deg/s: the velocity bounds the 80 deg shift
    assert 50.0 < slow <= 60.0 * 1.01


def test_the_python_client_sets_a_value_that_takes_effect(rig: Rig) -> None:
    reply = rig.client().update_configuration({"peakHeadVelocity": 300.0})
    assert reply["peakHeadVelocity"] == 300.0
    rig.wait_log("tuned: peakHeadVelocity 60 -> 300")
    faster = peak_velocity_deg(rig.look_at(LEFT))
    assert faster > 150.0  # well above the 60 it was


def test_dynparam_zero_for_an_open_low_key_is_refused_with_the_range(rig: Rig) -> None:
    rig.dynparam("set", NODE, "socialFixationTime", "0")  # dynamic_reconfigure's min is 0
    line = rig.wait_log("refused: dynamic_reconfigure: key 'socialFixationTime'")
    assert "expected a number in (0, 10.0] s" in line and "kept socialFixationTime 2.5" in line
    assert rig.dynparam_get()["socialFixationTime"] == 2.5  # reported back: the previous
    assert rig.node.poll() is None


def test_the_client_gets_the_previous_values_back_for_an_unknown_enum_string(rig: Rig) -> None:
    reply = rig.client().update_configuration({"engagementMode": "bogus", "glanceTime": 2.0})
    assert reply["engagementMode"] == "unengaged"
    assert reply["glanceTime"] == 1.0  # the whole request is refused
    line = rig.wait_log("key 'engagementMode' = 'bogus'")
    assert "expected one of unengaged, semi, full" in line
    # and the node keeps running: it still moves the head and takes a valid value
    rig.look_at(RIGHT)
    assert rig.client().update_configuration({"glanceTime": 2.0})["glanceTime"] == 2.0
    rig.wait_log("tuned: glanceTime 1 -> 2")
    assert rig.node.poll() is None


def final_yaw_deg(trajectory: Any) -> float:
    """Where a head trajectory (as the watcher keeps them) ends, HeadYaw (deg)."""
    return math.degrees(trajectory.points[-1].positions[trajectory.joint_names.index("HeadYaw")])


def test_a_stimulus_switched_off_at_run_time_is_ignored_and_heeded_again(rig: Rig) -> None:
    """Nobody in the room; this process speaks from 40 deg to the other side of where the
    head is, as the sound localiser would (degrees from the head's heading, 10 Hz)."""
    import rospy
    from cssr_system.srv import setMode
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float32

    voice = rospy.Publisher("/soundDetection/direction", Float32, queue_size=10)
    assert rospy.ServiceProxy(f"{NODE}/set_mode", setMode)("social", 0, 0, 0).mode_set_success
    rig.dynparam("set", NODE, "voiceStimulus", "false")
    rig.wait_log("tuned: voiceStimulus true -> false")
    # a second of social's ticks (20 statuses): its first moves (none: nobody there)
    # are over, counted by the node's own ticks rather than slept
    begun = time.monotonic()
    wait_for("20 social ticks", lambda: rig.watcher.ticks_since(begun, "social") >= 20)
    joints = rospy.wait_for_message("/joint_states", JointState, timeout=WAIT_S)
    head = math.degrees(joints.position[joints.name.index("HeadYaw")])
    target = -40.0 if head > 0.0 else 40.0

    def speak(t0: float, ticks: int | None = None) -> Any:
        """Publish at 10 Hz until a head goal comes (the goal), or, with ``ticks``,
        until the node has ticked that often since ``t0`` in social mode (None)."""
        deadline = time.monotonic() + WAIT_S
        while time.monotonic() < deadline:
            voice.publish(Float32(data=target - head))
            goal = rig.watcher.first_goal_since(t0)
            if goal is not None:
                return goal
            if ticks is not None and rig.watcher.ticks_since(t0, "social") >= ticks:
                return None
            time.sleep(0.1)
        raise AssertionError(f"neither a goal nor {ticks} ticks in {WAIT_S} s")

    # 40 ticks (2 s of the node's) of the voice switched off: the readings arrive at
    # 10 Hz, so it heard about 20 of them, ten times what turns the head when it is on
    assert speak(time.monotonic(), ticks=40) is None, "a voice switched off turned the head"
    rig.dynparam("set", NODE, "voiceStimulus", "true")
    rig.wait_log("tuned: voiceStimulus false -> true")
    goal = speak(time.monotonic())  # until the head turns: however long that takes
    assert goal is not None, "the voice switched on again was not turned to"
    # where it aims depends on the head pose the node dates the reading with (a move
    # left over from an earlier test shifts it: 110 deg seen once); that is tested in
    # tests/behaviours; here only that the switch is heeded: a turn, within the range
    assert abs(final_yaw_deg(goal)) <= 119.5, (head, target)


def test_a_stopped_node_leaves_its_private_parameters_as_it_found_them(rig: Rig) -> None:
    import rospy

    assert (
        rig.client().update_configuration({"socialFixationTime": 4.0})["socialFixationTime"] == 4.0
    )
    assert rospy.get_param(f"{NODE}/socialFixationTime") == 4.0  # dynamic_reconfigure's copy
    RosMaster.stop_process(rig.node)
    assert rospy.get_param(f"{NODE}/socialFixationTime") == 2.5  # as the command line said
    assert not rospy.has_param(f"{NODE}/peakHeadVelocity")  # never given: removed again
