"""Real round trips over a real master with the generated types, between processes."""

from __future__ import annotations

import re
import subprocess
import time
from pathlib import Path

from .harness import REPO, RosMaster, TrajectoryClient

NODES = Path(__file__).parent / "nodes"


def _wait_for_line(proc: subprocess.Popen[str], pattern: str, timeout: float = 15.0) -> str:
    deadline = time.monotonic() + timeout
    assert proc.stdout is not None
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if re.search(pattern, line):
            return str(line)
        if not line and proc.poll() is not None:
            break
    raise AssertionError(f"no line matching {pattern!r} from the node")


def test_status_published_in_one_process_arrives_in_another(ros_node: RosMaster) -> None:
    import rospy
    from cssr_system.msg import Status

    ros_node.spawn([str(NODES / "status_publisher.py")])
    msg = rospy.wait_for_message("/overtAttention/mode", Status, timeout=15)
    assert (msg.state, msg.value) == ("seeking", 2)


def test_set_mode_service_answers_a_rospy_client(ros_node: RosMaster) -> None:
    import rospy
    from cssr_system.srv import setMode

    ros_node.spawn([str(NODES / "setmode_server.py")])
    rospy.wait_for_service("/overtAttention/set_mode", timeout=15)
    call = rospy.ServiceProxy("/overtAttention/set_mode", setMode)
    assert call("location", 1.0, 2.0, 1.2).mode_set_success == 1
    assert call("seek", 0.0, 0.0, 0.0).mode_set_success == 0
    assert call("location", float("nan"), 0.0, 0.0).mode_set_success == 0


def test_set_mode_through_the_rosservice_command_line(ros_node: RosMaster) -> None:
    import rospy

    ros_node.spawn([str(NODES / "setmode_server.py")])
    rospy.wait_for_service("/overtAttention/set_mode", timeout=15)
    # The original harness parses exactly this text.
    done = ros_node.run(
        ["rosservice", "call", "/overtAttention/set_mode", "seeking", "0", "0", "0"]
    )
    assert done.returncode == 0, done.stderr
    match = re.search(r"mode_set_success:\s*(\d+)", done.stdout)
    assert match is not None, done.stdout
    assert int(match.group(1)) == 1


def test_the_documented_shell_line_resolves_the_types(ros_node: RosMaster) -> None:
    """`source scripts/env.sh` is what the README tells a user to run first."""
    ros_node.spawn([str(NODES / "status_publisher.py")])
    shell = (
        f"source {REPO}/scripts/env.sh && "
        "rostopic echo -n 1 /overtAttention/mode && rossrv show cssr_system/setMode"
    )
    env = {k: v for k, v in ros_node.env.items() if k not in ("PYTHONPATH", "ROS_PACKAGE_PATH")}
    import subprocess

    done = subprocess.run(
        ["bash", "-c", shell], env=env, capture_output=True, text=True, timeout=30, check=False
    )
    assert done.returncode == 0, done.stderr
    assert 'state: "seeking"' in done.stdout or "state: seeking" in done.stdout
    assert "uint8 mode_set_success" in done.stdout


def test_follow_joint_trajectory_goals_through_actionlib(ros_node: RosMaster) -> None:
    """A server that answers at once: every goal still gets its result (the simple
    client's race, ros/actionlib#206, lost one of them in CI)."""
    import rospy
    from control_msgs.msg import FollowJointTrajectoryGoal
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    server = ros_node.spawn([str(NODES / "trajectory_server.py")])
    _wait_for_line(server, "ready")
    client = TrajectoryClient("/pepper_dcm/Head_controller/follow_joint_trajectory")
    assert client.wait_for_server(15)
    for goal_number in range(1, 21):
        points = [
            JointTrajectoryPoint(positions=[0.0, 0.1 * i], time_from_start=rospy.Duration(0.02 * i))
            for i in range(1, goal_number % 3 + 2)
        ]
        goal = FollowJointTrajectoryGoal(
            trajectory=JointTrajectory(joint_names=["HeadPitch", "HeadYaw"], points=points)
        )
        client.send_goal(goal)
        assert client.wait_for_result(15), f"goal {goal_number} got no result"
        assert client.get_result().error_code == 0
        line = _wait_for_line(server, "goal joints")
        assert f"goal joints=HeadPitch,HeadYaw points={len(points)}" in line
