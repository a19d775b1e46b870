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
    FaceTheGaze,
    HoldSearchOutcome,
    LatchSeekOutcome,
)
from attention_bt.blackboard import DEFAULT_NAMESPACE, FAILURE, SUCCESS
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, wrap_angle


def _distinct_headings(rotations: int, angle: float) -> list[float]:
    """The headings (rad from the start) the search sweeps: after 0..rotations turns of
    ``angle``, up to the first that faces a heading already swept."""
    headings = [0.0]
    for k in range(1, rotations + 1):
        heading = k * angle
        if any(abs(wrap_angle(heading - h)) < 1e-6 for h in headings):
            break
        headings.append(heading)
    return headings


def create_seeking(
    config: AttentionConfig, namespace: str = DEFAULT_NAMESPACE
) -> py_trees.behaviour.Behaviour:
    """Seeking mode (D5.3 4.6)::

    Seeking (sequence with memory)
      Begin seeking                 a new search (once per request)
      Seek (always running)
        Search or hold (selector)
          Over: search over? -> hold still    latched seeking/2 or /3
          Gaze now (with memory)            at any moment, not only after a dwell
            Mutual gaze?, Face the gaze, Meet the eyes (look back at them), Found
          Search (sequence with memory)
            Heading 1: look -40, dwell, look 0, dwell, look 40, dwell, look 0, dwell
            Turn base 1 (90 deg), heading 2 ... (a sweep at each heading turned to,
                                              each once, up to seekingRotations turns)
            Back to start heading        the short way
            Not found                    seeking/3
    """
    ns = namespace
    steps: list[py_trees.behaviour.Behaviour] = []
    # A sweep at every heading the turns reach, each heading once (4 x 90 deg comes
    # back to the start: the search stops turning there), then back to the start
    # heading the short way. No turn is wasted: each is followed by a sweep, but for
    # that last one home.
    headings = _distinct_headings(config.seek_rotations, config.seek_rotation)
    for k, _ in enumerate(headings):
        if k > 0:
            steps.append(
                RotateBase(config, config.seek_rotation, name=f"Turn base {k}", namespace=ns)
            )
        for i, yaw in enumerate(config.seek_head_angles):
            pose = HeadAngles(yaw, config.seek_pitch)
            label = f"h{k + 1} look {math.degrees(yaw):+.0f}"
            steps.append(LookAt(config, name=label, namespace=ns, target=pose, realign=False))
            dwell = Dwell(lambda: config.seek_dwell_s, name=f"h{k + 1} dwell {i + 1}", namespace=ns)
            steps.append(dwell)
    home = wrap_angle(-headings[-1])
    if abs(home) > 1e-6:
        steps.append(RotateBase(config, home, name="Back to start heading", namespace=ns))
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
            py_trees.composites.Sequence(
                "Gaze now",
                memory=True,  # once seen, meet those eyes even if the next image lost them
                children=[
                    CheckMutualGaze(config, namespace=ns),
                    FaceTheGaze(config, namespace=ns),
                    LookAt(config, name="Meet the eyes", namespace=ns, realign=False),
                    LatchSeekOutcome(SUCCESS, namespace=ns),
                ],
            ),
            py_trees.composites.Sequence("Search", memory=True, children=steps),
        ],
    )
    return py_trees.composites.Sequence(
        "Seeking",
        memory=True,
        children=[BeginSeeking(namespace=ns), KeepRunning("Seek", search_or_hold)],
    )
