"""The disabled subtree: centre the head once, then issue no further command."""

from __future__ import annotations

import py_trees

from attention_bt.behaviours.actions import HoldStill, LookAt, SetStatus
from attention_bt.behaviours.begin import BeginDisabled
from attention_bt.blackboard import DEFAULT_NAMESPACE
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles


def create_disabled(
    config: AttentionConfig, namespace: str = DEFAULT_NAMESPACE
) -> py_trees.behaviour.Behaviour:
    """Disabled mode (D5.3 4.7)::

    Disabled (sequence with memory)
      Begin disabled        nothing kept from the mode before
      Status disabled/1
      Centre head           neutral pose, once
      Status disabled/2
      Hold still            no further commands
    """
    ns = namespace
    neutral = HeadAngles(config.neutral_yaw, config.neutral_pitch)
    return py_trees.composites.Sequence(
        "Disabled",
        memory=True,
        children=[
            BeginDisabled(namespace=ns),
            SetStatus("disabled", 1, namespace=ns),
            LookAt(config, name="Centre head", namespace=ns, target=neutral, realign=False),
            SetStatus("disabled", 2, namespace=ns),
            HoldStill("disabled: head centred, no further commands", namespace=ns),
        ],
    )
