"""Location (turn the base first if the head cannot reach, then look, then hold) and
disabled (centre the head once, then nothing)."""

from __future__ import annotations

import math

import pytest

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, Pose2D, wrap_angle
from attention_bt.sim import world as sim_world

from .rig import Rig, deg, rad, sent_targets

CONFIG = AttentionConfig()


def location(x: float, y: float, z: float) -> Rig:
    rig = Rig.attention(CONFIG)
    rig.request("location", x, y, z)
    return rig


def holding(rig: Rig) -> bool:
    return rig.status_pair() == ("location", 2)


def off_axis_of_point(rig: Rig, x: float, y: float, z: float) -> float:
    """How far (rad) the world point lies from the camera's optical axis, by the
    simulator's projection through Pepper's head (a face placed there)."""
    point = sim_world.Person("p", (sim_world.Waypoint(0.0, x, y),), face_height=z)
    pose = Pose2D(0.0, 0.0, wrap_angle(rig.world.base_heading()))
    (view,) = sim_world.observe([point], 0.0, rig.head(), pose, CONFIG.camera_spec())
    return math.hypot(view.dyaw, view.dpitch)


def test_location_behind_the_robot_turns_the_base_first_then_the_head() -> None:
    # a low point (0.6 m): once the base has turned and come to rest, the head still
    # has to pitch down to it (at 1.2 m it would already be within the tolerance)
    rig = location(-2.0, 0.4, 0.6)
    rig.tick_until(lambda: holding(rig), limit=400, what="location/2")
    kinds = [c.kind for c in rig.log]
    assert kinds[0] == "rotate"
    assert "send" in kinds
    assert kinds.index("rotate") < kinds.index("send")
    assert rig.commands("rotate")[0].angle == pytest.approx(math.atan2(0.4, -2.0))
    # after the turn the camera looks at the point: the simulator's own projection of
    # a face there (its ground truth, not the aim the node computed) is on the axis
    assert off_axis_of_point(rig, -2.0, 0.4, 0.6) <= CONFIG.arrival_tolerance + rad(0.5)


def test_location_holds_the_point_with_status_2_and_no_further_command() -> None:
    rig = location(2.0, 0.5, 0.8)
    rig.tick_until(lambda: holding(rig), limit=400, what="location/2")
    assert rig.commands("rotate") == []  # the head reaches it alone
    assert rig.node("Hold the point").feedback_message.startswith("location/2: holding the point")
    commands = len(rig.log)
    rig.tick(100)
    assert holding(rig)
    assert len(rig.log) == commands


def test_location_reports_1_while_it_is_getting_there() -> None:
    rig = location(-2.0, 0.4, 1.2)
    rig.tick()
    assert rig.status_pair() == ("location", 1)
    assert rig.node("Turn base first").feedback_message.startswith("turning base +169 deg")


def test_location_waits_for_a_pose_without_commanding() -> None:
    rig = location(2.0, 0.0, 1.0)
    rig.robot.sensors.publish_pose = False
    rig.tick(10)
    assert rig.node("Plan aim").feedback_message == "waiting for /robotLocalization/pose"
    assert rig.log == []
    assert rig.status_pair() == ("location", 1)


def test_location_far_to_the_side_realigns_base_and_head() -> None:
    rig = location(0.7, 2.0, 1.2)  # about 70 deg left: the head alone can reach it
    rig.tick_until(lambda: holding(rig), limit=400, what="location/2")
    [rotate] = rig.commands("rotate")
    assert deg(rotate.angle) > deg(CONFIG.realignment_threshold)
    assert abs(rig.head().yaw) < rad(3.0)  # head back over the body, still on the point


def off_axis_at_full_pitch_down(x: float, z: float) -> float:
    """Degrees between the camera's axis, the head pitched fully down (0.6371 rad), and
    a point x m ahead, z m up: Pepper's URDF written out here, a pinhole camera on a
    pivot 0.9899 m up and 0.038 m behind the base, 0.086 m forward, 0.1628 m up of it."""
    p = 0.6371
    cam_x = -0.038 + 0.086 * math.cos(p) + 0.1628 * math.sin(p)
    cam_z = 0.9899 - 0.086 * math.sin(p) + 0.1628 * math.cos(p)
    axis = (math.cos(p), -math.sin(p))
    to = (x - cam_x, z - cam_z)
    cos = (axis[0] * to[0] + axis[1] * to[1]) / math.hypot(*to)
    return math.degrees(math.acos(cos))


def test_location_with_the_pitch_out_of_reach_holds_the_best_it_can_and_says_3() -> None:
    rig = location(0.5, 0.0, 0.0)  # the floor at its feet: pitch is clamped

    def out_of_reach() -> bool:
        return rig.status_pair() == ("location", 3)

    rig.tick_until(out_of_reach, limit=400, what="location/3")
    assert deg(rig.head().pitch) == pytest.approx(deg(0.6371), abs=deg(CONFIG.arrival_tolerance))
    said = rig.node("Hold the point").feedback_message
    assert said.startswith("location/3: out of reach, the best pose leaves the point ")
    off = float(said.split("leaves the point ")[1].split(" deg")[0])
    assert off == pytest.approx(off_axis_at_full_pitch_down(0.5, 0.0), abs=0.1)
    assert off > deg(CONFIG.arrival_tolerance)
    assert len(rig.commands("send")) == 1
    commands = len(rig.log)
    rig.tick(40)
    assert out_of_reach()  # never location/2 for it
    assert len(rig.log) == commands


def test_location_inside_the_cameras_sweep_is_3_with_no_command() -> None:
    rig = location(0.0, 0.0, 1.1)  # 0.11 m above the head pivot: no pose can look at it
    rig.tick(10)
    assert rig.status_pair() == ("location", 3)
    assert rig.node("Plan aim").feedback_message.startswith("location/3: cannot aim at")
    assert rig.log == []


# ----------------------------------------------------------------------------------
# disabled
# ----------------------------------------------------------------------------------


def test_disabled_centres_the_head_once_then_issues_no_command() -> None:
    rig = Rig.attention(CONFIG, start=HeadAngles(0.4, 0.1))  # disabled is the initial mode
    rig.world.add_person(10.0, depth=1.0, mutual_gaze=True)  # nothing makes it look
    rig.world.speak_from(30.0)
    rig.tick(200)
    [only] = rig.log
    assert only.kind == "send" and only.time == 0.0
    assert sent_targets(rig) == [HeadAngles(CONFIG.neutral_yaw, CONFIG.neutral_pitch)]
    assert rig.head() == HeadAngles(CONFIG.neutral_yaw, CONFIG.neutral_pitch)
    assert rig.status_pair() == ("disabled", 2)
    assert rig.node("Hold still").feedback_message == (
        "disabled: head centred, no further commands"
    )


def test_disabled_reports_1_until_the_head_is_centred() -> None:
    rig = Rig.attention(CONFIG, start=HeadAngles(-1.0, 0.3))
    rig.tick()
    assert rig.status_pair() == ("disabled", 1)
    assert rig.node("Centre head").feedback_message.startswith("moving to yaw +0 pitch -11 deg")


def test_disabled_with_the_head_already_centred_sends_nothing() -> None:
    rig = Rig.attention(CONFIG, start=HeadAngles(CONFIG.neutral_yaw, CONFIG.neutral_pitch))
    rig.tick(50)
    assert rig.log == []
    assert rig.status_pair() == ("disabled", 2)
