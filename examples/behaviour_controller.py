"""A behaviour controller, written with py_trees, that drives a running attention node.

It does what CSSR4Africa's behaviorController does around a visitor: scan the room
until someone with mutual gaze is discovered, engage socially and check the visitor is
present, then look for mutual gaze, and finally look at a point (e.g. an exhibit).

    source scripts/env.sh
    attention-demo --scenario scenarios/one_person.yaml --headless &   # or a robot
    python examples/behaviour_controller.py
"""

from __future__ import annotations

import sys

import py_trees

from ros_adapter.clients import (
    SetAttentionMode,
    is_mutual_gaze_discovered,
    is_visitor_discovered,
    is_visitor_present,
)


def create_root() -> py_trees.behaviour.Behaviour:
    return py_trees.composites.Sequence(
        "Visitor",
        memory=True,
        children=[
            SetAttentionMode("scanning"),
            is_visitor_discovered(timeout_s=60.0),
            SetAttentionMode("social"),
            is_visitor_present(timeout_s=10.0),
            SetAttentionMode("seeking"),
            is_mutual_gaze_discovered(timeout_s=90.0),
            SetAttentionMode("location", (2.0, 1.0, 1.2), name="Look at the exhibit"),
        ],
    )


def main() -> int:
    import rospy

    rospy.init_node("behaviour_controller_example", disable_signals=True)
    tree = py_trees.trees.BehaviourTree(create_root())
    tree.setup(timeout=15.0)
    rate = rospy.Rate(10)
    while tree.root.status not in (py_trees.common.Status.SUCCESS, py_trees.common.Status.FAILURE):
        tree.tick()
        print(py_trees.display.unicode_tree(tree.root, show_status=True), flush=True)
        rate.sleep()
    print(f"visitor sequence: {tree.root.status.name}")
    return 0 if tree.root.status == py_trees.common.Status.SUCCESS else 1


if __name__ == "__main__":
    sys.exit(main())
