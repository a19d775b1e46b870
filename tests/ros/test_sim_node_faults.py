"""The simulator's head controller misbehaving, against a real master: a goal sent in an
``abort`` window is aborted and the head stays put; in an ``ignore`` window it is
reported as succeeded and the head stays put; in a ``reject`` window it is rejected;
the ground truth counts each. The window covers the whole run (opens at 0 s)."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from .harness import WAIT_S, RosMaster, TrajectoryClient, poll
from .test_sim_node import Latest, Sim, head_yaw, start_sim, trajectory_goal

SCENARIO = """
name: faulty_head
seed: 5
realism: ideal
people: []
"""


@pytest.fixture(scope="module")
def scenario_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("faults") / "faulty.yaml"
    path.write_text(SCENARIO, encoding="utf-8")
    return path


@pytest.fixture(params=["abort", "ignore", "reject"])
def faulty(request: Any, ros_node: RosMaster, scenario_file: Path) -> Iterator[tuple[str, Sim]]:
    mode = str(request.param)
    prefix = f"/fault_{mode}"
    sim = start_sim(
        ros_node,
        scenario_file,
        prefix,
        "--realism",
        f"head_fault={mode}",
        "--realism",
        "head_fault_duration_s=600",
    )
    yield prefix, sim
    assert sim.stop() == 0, "".join(sim.lines)[-2000:]


def test_a_goal_in_the_fault_window_meets_the_fault_and_the_head_stays_put(
    faulty: tuple[str, Sim],
) -> None:
    from actionlib_msgs.msg import GoalStatus
    from sensor_msgs.msg import JointState
    from std_msgs.msg import String

    prefix, sim = faulty
    mode = prefix.rsplit("_", 1)[1]
    head = f"{prefix}/pepper_dcm/Head_controller/follow_joint_trajectory"
    joints = Latest(f"{prefix}/joint_states", JointState)
    truth = Latest(f"{prefix}/ground_truth", String)
    client = TrajectoryClient(head)
    try:
        assert client.wait_for_server(WAIT_S)
        assert poll(lambda: joints.msg is not None, WAIT_S)
        start = head_yaw(joints.msg)
        client.send_goal(trajectory_goal([(0.3, 0.0, start + 0.5)]))
        assert client.wait_for_result(WAIT_S)
        want = {
            "abort": GoalStatus.ABORTED,
            "ignore": GoalStatus.SUCCEEDED,
            "reject": GoalStatus.REJECTED,
        }[mode]
        assert client.get_state() == want
        # well after the goal's 0.3 s: the head has not moved
        stamp = joints.msg.header.stamp.to_sec()
        assert poll(lambda: joints.msg.header.stamp.to_sec() > stamp + 0.5, WAIT_S)
        assert abs(head_yaw(joints.msg) - start) < 1e-6
        counted = {"abort": "aborted", "ignore": "ignored", "reject": "rejected"}[mode]

        def recorded() -> bool:
            if truth.msg is None:
                return False
            fault = json.loads(truth.msg.data)["head_fault"]
            return bool(fault[counted] == 1 and fault["started_at"] == 0.0 and fault["active"])

        assert poll(recorded, WAIT_S), truth.msg.data if truth.msg else None
    finally:
        joints.close()
        truth.close()


def test_a_vanishing_server_goes_away_for_its_window_and_comes_back(
    ros_node: RosMaster, scenario_file: Path
) -> None:
    from actionlib_msgs.msg import GoalStatus
    from std_msgs.msg import String

    from ros_adapter.node.head import server_connected

    prefix = "/fault_vanish"
    sim = start_sim(
        ros_node,
        scenario_file,
        prefix,
        "--realism",
        "head_fault=vanish",
        "--realism",
        "head_fault_start_s=2",
        "--realism",
        "head_fault_duration_s=3",
    )
    head = f"{prefix}/pepper_dcm/Head_controller/follow_joint_trajectory"
    truth = Latest(f"{prefix}/ground_truth", String)
    client = TrajectoryClient(head)

    def fault() -> dict[str, Any]:
        return dict(json.loads(truth.msg.data)["head_fault"]) if truth.msg else {}

    try:
        assert poll(lambda: fault().get("active") is True, WAIT_S)
        assert poll(lambda: not server_connected(client.action_client), WAIT_S)
        assert poll(lambda: fault().get("ended_at") == 5.0, WAIT_S)
        assert client.wait_for_server(WAIT_S)
        client.send_goal(trajectory_goal([(0.2, 0.0, 0.1)]))
        assert client.wait_for_result(WAIT_S)
        assert client.get_state() == GoalStatus.SUCCEEDED
    finally:
        truth.close()
        assert sim.stop() == 0, "".join(sim.lines)[-2000:]
