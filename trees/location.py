"""The location subtree: turn the base if the head cannot reach, then look, then hold."""

from __future__ import annotations

import py_trees

from attention_bt.behaviours.actions import LookAt
from attention_bt.behaviours.decorators import KeepRunning
from attention_bt.behaviours.location import (
    BeginLocation,
    HoldLocation,
    PlanLocationAim,
    TurnBaseForAim,
)
from attention_bt.blackboard import DEFAULT_NAMESPACE
from attention_bt.model.config import AttentionConfig


def create_location(
    config: AttentionConfig, namespace: str = DEFAULT_NAMESPACE
) -> py_trees.behaviour.Behaviour:
    """Location mode (D5.3 4.4)::

    Location (sequence with memory)
      Begin location         no aim yet (once per request)
      Aim (always running)
        Aim once (sequence with memory; starts over when the robot has moved)
          Plan aim             inverse kinematics from the pose and the point
          Turn base first      only if the head cannot reach
          Plan aim again       from the new heading
          Look at goal
          Hold the point       location/2
    """
    ns = namespace
    aim = py_trees.composites.Sequence(
        "Aim once",
        memory=True,
        children=[
            PlanLocationAim(namespace=ns),
            TurnBaseForAim(config, namespace=ns),
            PlanLocationAim(name="Plan aim again", namespace=ns),
            LookAt(config, namespace=ns),
            HoldLocation(config, namespace=ns),
        ],
    )
    return py_trees.composites.Sequence(
        "Location",
        memory=True,
        children=[BeginLocation(namespace=ns), KeepRunning("Aim", aim)],
    )
