"""The head's joints read from JointState bytes as genpy serializes them (genpy is the
encoder here: the reader must agree with the message it was given)."""

from __future__ import annotations

import io
import math

from sensor_msgs.msg import JointState

from ros_adapter.node.joint_state_wire import HeadJointReader

PEPPER = [
    "HeadPitch",
    "HeadYaw",
    "HipPitch",
    "HipRoll",
    "KneePitch",
    "LElbowRoll",
    "LElbowYaw",
    "LHand",
    "LShoulderPitch",
    "LShoulderRoll",
    "LWristYaw",
    "RElbowRoll",
    "RElbowYaw",
    "RHand",
    "RShoulderPitch",
    "RShoulderRoll",
    "RWristYaw",
]


def wire(names: list[str], positions: list[float], frame: str = "") -> bytes:
    msg = JointState(name=names, position=positions, velocity=[0.0] * len(names))
    msg.header.frame_id = frame
    buff = io.BytesIO()
    msg.serialize(buff)
    return buff.getvalue()


def test_the_head_joints_are_read_wherever_they_are_in_the_list() -> None:
    reader = HeadJointReader()
    positions = [0.01 * k for k in range(len(PEPPER))]
    head = reader.head(wire(PEPPER, positions))
    assert head is not None
    assert head.yaw == positions[PEPPER.index("HeadYaw")]
    assert head.pitch == positions[PEPPER.index("HeadPitch")]


def test_the_next_messages_use_the_same_list_and_a_changed_list_is_read_again() -> None:
    reader = HeadJointReader()
    reader.head(wire(PEPPER, [0.0] * len(PEPPER)))
    later = reader.head(wire(PEPPER, [0.3] + [0.2] * (len(PEPPER) - 1), frame="torso"))
    assert later is not None and (later.yaw, later.pitch) == (0.2, 0.3)
    other = ["HeadYaw", "HeadPitch"]
    head = reader.head(wire(other, [-0.5, 0.25]))
    assert head is not None and (head.yaw, head.pitch) == (-0.5, 0.25)


def test_what_is_not_the_simple_case_is_left_to_genpy() -> None:
    reader = HeadJointReader()
    assert reader.head(wire(["LHand", "RHand"], [0.0, 0.0])) is None  # no head joints
    assert reader.head(wire(PEPPER, [0.0] * 3)) is None  # fewer positions than names
    full = wire(PEPPER, [0.0] * len(PEPPER))
    assert reader.head(full[: len(full) // 2]) is None  # cut short
    assert reader.head(b"") is None
    nan = [0.0] * len(PEPPER)
    nan[PEPPER.index("HeadYaw")] = math.nan
    assert reader.head(wire(PEPPER, nan)) is None
