"""The seeking subtree: a sequence over head angles and base rotations."""

from __future__ import annotations

import math

import py_trees

from attention_bt.behaviours.actions import Dwell, LookAt, RotateBase
from attention_bt.behaviours.checks import CheckMutualGaze
from attention_bt.behaviours.decorators import KeepRunning
from attention_bt.behaviours.seeking import (
    BeginSeeking,
    CheckSearchOver,
    HoldSearchOutcome,
    LatchSeekOutcome,
)
from attention_bt.blackboard import DEFAULT_NAMESPACE, FAILURE, SUCCESS
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, wrap_angle


def create_seeking(
    config: AttentionConfig, namespace: str = DEFAULT_NAMESPACE
) -> py_trees.behaviour.Behaviour:
    """Seeking mode (D5.3 4.6)::

    Seeking (sequence with memory)
      Begin seeking                 a new search (once per request)
      Seek (always running)
        Search or hold (selector)
          Over: search over? -> hold still    latched seeking/2 or /3
          Gaze now: mutual gaze? -> found     at any moment, not only after a dwell
          Search (sequence with memory)
            Heading 1: look -40, dwell, look 0, dwell, look 40, dwell, look 0, dwell
            Turn base 90
            ... (seekingRotations sweeps and turns in all)
            Back to start heading        a no-op when the turns make whole circles
            Not found                    seeking/3
    """
    ns = namespace
    steps: list[py_trees.behaviour.Behaviour] = []
    # Sweep, turn, sweep, turn ...: after the last of seekingRotations turns the robot
    # faces its start heading again (4 x 90 deg); a final turn squares any remainder.
    for heading in range(max(1, config.seek_rotations)):
        for i, yaw in enumerate(config.seek_head_angles):
            pose = HeadAngles(yaw, config.seek_pitch)
            label = f"h{heading + 1} look {math.degrees(yaw):+.0f}"
            steps.append(LookAt(config, name=label, namespace=ns, target=pose, realign=False))
            steps.append(
                Dwell(config.seek_dwell_s, name=f"h{heading + 1} dwell {i + 1}", namespace=ns)
            )
        if heading < config.seek_rotations:
            steps.append(
                RotateBase(
                    config, config.seek_rotation, name=f"Turn base {heading + 1}", namespace=ns
                )
            )
    turned = config.seek_rotations * config.seek_rotation
    steps.append(
        RotateBase(config, wrap_angle(-turned), name="Back to start heading", namespace=ns)
    )
    steps.append(LatchSeekOutcome(FAILURE, namespace=ns))

    def sequence(
        name: str, *children: py_trees.behaviour.Behaviour
    ) -> py_trees.composites.Sequence:
        return py_trees.composites.Sequence(name, memory=False, children=list(children))

    search_or_hold = py_trees.composites.Selector(
        "Search or hold",
        memory=False,
        children=[
            sequence("Over", CheckSearchOver(namespace=ns), HoldSearchOutcome(namespace=ns)),
            sequence(
                "Gaze now",
                CheckMutualGaze(config.engagement_distance_m, config.unknown_depth_m, namespace=ns),
                LatchSeekOutcome(SUCCESS, namespace=ns),
            ),
            py_trees.composites.Sequence("Search", memory=True, children=steps),
        ],
    )
    return py_trees.composites.Sequence(
        "Seeking",
        memory=True,
        children=[BeginSeeking(namespace=ns), KeepRunning("Seek", search_or_hold)],
    )
