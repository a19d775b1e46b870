"""Prints, as JSON lines, when the head goals were sent and when the ground truth came:

- ``{"goal": S}`` for every head goal: S its header stamp, the sender's ROS time as it
  sent the goal (s);
- ``{"truth": t, "at": A}`` for every ground truth record: t the simulator's time in it,
  A this node's ROS time as it arrived (s);

first ``{"ready": true}`` once subscribed. Usage: ``timing_recorder.py [HEAD_ACTION]
[TRUTH_TOPIC]`` (the simulator's defaults). A test puts the simulator's records on the
ROS clock with the least delayed of them (:func:`truth_clock`), and measures from a
relay's ``back at=T`` (:mod:`relay`) to a goal's stamp or to a record.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping
from typing import Any

HEAD = "/pepper_dcm/Head_controller/follow_joint_trajectory"
TRUTH = "/attention_sim/ground_truth"


def truth_clock(lines: Iterable[Mapping[str, Any]]) -> float:
    """The ROS time of the simulator's t = 0, from the recorded arrivals: the smallest
    arrival minus t, i.e. the record delivered fastest (a loaded machine delays some,
    never all of them; the estimate is late by that one's delivery, a millisecond)."""
    offsets = [float(line["at"]) - float(line["truth"]) for line in lines if "truth" in line]
    if not offsets:
        raise ValueError("truth_clock: no ground truth recorded")
    return min(offsets)


def main() -> None:
    import rospy
    from control_msgs.msg import FollowJointTrajectoryActionGoal
    from std_msgs.msg import String

    rospy.init_node("timing_recorder", anonymous=True, disable_signals=True)
    args = rospy.myargv()[1:]
    head = args[0] if args else HEAD
    truth = args[1] if len(args) > 1 else TRUTH

    def on_goal(msg: FollowJointTrajectoryActionGoal) -> None:
        print(json.dumps({"goal": msg.header.stamp.to_sec()}), flush=True)

    def on_truth(msg: String) -> None:
        at = rospy.get_time()
        print(json.dumps({"truth": json.loads(msg.data)["t"], "at": at}), flush=True)

    rospy.Subscriber(f"{head}/goal", FollowJointTrajectoryActionGoal, on_goal, queue_size=100)
    rospy.Subscriber(truth, String, on_truth, queue_size=100)
    print(json.dumps({"ready": True}), flush=True)
    rospy.spin()


if __name__ == "__main__":
    main()
