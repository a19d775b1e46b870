"""Smooth pursuit through a moment without the walker: a detector misses a face now
and then, a few messages in a row at times; people's pursuit outlasts a target's brief
disappearance, and so must the head's. The oracle is the walker's path in the world.
"""

from __future__ import annotations

import math

import py_trees

from attention_bt.model.config import AttentionConfig

from .rig import Delays, Rig, deg

GAP_S = 0.4  # four face messages in a row without the walker
GAP_AT_S = 1.2  # into the crossing, when the head moves with them


def measured_latency_rig() -> Rig:
    """Social mode after 6 s with two people standing at +-15 deg (the node measures
    the detector's latency from its turns between them: a walker is then pursued, not
    led); then they leave."""
    py_trees.blackboard.Blackboard.clear()
    rig = Rig.attention(AttentionConfig(), delays=Delays(0.15, 0.10, 0.03))
    standing = [rig.world.add_person(15.0, label="ana"), rig.world.add_person(-15.0, label="ben")]
    rig.request("social")
    rig.tick(int(6.0 / 0.05))
    assert rig.robot.sensors.cache.face_latency().trusted
    for person in standing:
        rig.world.people.remove(person)
    return rig


def test_a_walker_missed_for_a_moment_is_pursued_through_it() -> None:
    """Crossing 2 m away at 1 m/s (27 deg right to 45 deg left in 3 s); 1.2 s in, the
    detector misses them for 0.4 s. The head keeps turning with them all through the
    gap (it stopped dead at the end of its last plan before), and is on them after it."""
    rig = measured_latency_rig()
    start = rig.robot.clock.now()
    walker = rig.world.add_walker([(start, 2.0, -1.0), (start + 3.0, 2.0, 2.0)], label="walker")
    speeds, after = [], []
    yaw = deg(rig.head().yaw)
    for k in range(int(3.0 / 0.05)):
        t = (k + 1) * 0.05
        if abs(t - GAP_AT_S) < 1e-6:
            rig.world.walkers.remove(walker)
        if abs(t - (GAP_AT_S + GAP_S)) < 1e-6:
            rig.world.walkers.append(walker)
        rig.tick()
        now_yaw = deg(rig.head().yaw)
        if GAP_AT_S <= t <= GAP_AT_S + GAP_S + 0.2:
            speeds.append((now_yaw - yaw) / 0.05)
        if GAP_AT_S + GAP_S + 0.3 <= t <= 2.8:
            truth = math.degrees(math.atan2(-1.0 + t, 2.0))  # where the walker is now
            after.append(abs(now_yaw - truth))
        yaw = now_yaw
    assert min(speeds) > 10.0, f"the head stopped in the gap: {[round(s) for s in speeds]} deg/s"
    assert max(after) <= 5.0, f"{max(after):.1f} deg off the walker after the gap"
