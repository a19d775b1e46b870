"""The location subtree: turn the base if the head cannot reach, then look, then hold."""

from __future__ import annotations

import py_trees

from attention_bt.behaviours.actions import LookAt, RotateBase
from attention_bt.behaviours.location import HoldLocation, LocationState, PlanLocationAim
from attention_bt.blackboard import DEFAULT_NAMESPACE
from attention_bt.model.config import AttentionConfig


def create_location(
    config: AttentionConfig, namespace: str = DEFAULT_NAMESPACE
) -> py_trees.behaviour.Behaviour:
    """Location mode (D5.3 4.4)::

    Location (sequence with memory; starts over when the robot has moved)
      Plan aim             inverse kinematics from the pose and the point
      Turn base first      only if the head cannot reach
      Plan aim again       from the new heading
      Look at goal
      Hold the point       location/2
    """
    ns = namespace
    state = LocationState()
    return py_trees.composites.Sequence(
        "Location",
        memory=True,
        children=[
            PlanLocationAim(state, namespace=ns),
            RotateBase(
                config, name="Turn base first", namespace=ns, angle_from=state.base_rotation
            ),
            PlanLocationAim(state, name="Plan aim again", namespace=ns),
            LookAt(config, namespace=ns),
            HoldLocation(config, state, namespace=ns),
        ],
    )
