"""Social mode with nobody to attend: what moves in the camera image draws the gaze; a
face or a voice wins over it; ``motionStimulus`` false switches it off; the head's own
turns draw none."""

from __future__ import annotations

import pytest
from py_trees.common import Status

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles
from attention_bt.sim.camera import Panorama as PhotoPanorama

from .rig import Panorama, Rig, deg, rad, status_of
from .test_live_tuning import tuned
from .test_scanning import apart, off_axis

MOTION_REASON = "nobody to attend: something moves at pixel"


def social(config: AttentionConfig | None = None, photographs: bool = False) -> Rig:
    rig = Rig.attention(config or AttentionConfig())
    camera = rig.config.camera_spec()
    rig.world.show(PhotoPanorama() if photographs else Panorama(camera))
    rig.request("social")
    return rig


def goal_reason(rig: Rig) -> str:
    goal = rig.read("goal", None)
    return "" if goal is None else str(goal.reason)


def object_direction(rig: Rig, oid: str) -> HeadAngles:
    """The object's direction now, in the base frame (the base does not turn here)."""
    obj = next(o for o in rig.world.objects if o.id == oid)
    return obj.direction(rig.robot.clock.now())


def test_a_moving_thing_draws_the_gaze_when_nobody_is_there() -> None:
    rig = social()
    oid = rig.world.add_object(15.0, 0.0)  # still, in view
    rig.tick(20)
    motion = rig.node("Choose: motion")
    assert motion.status == Status.FAILURE
    assert motion.feedback_message.endswith("nothing moves in view"), motion.feedback_message
    assert rig.node("Nothing: stay still").status == Status.SUCCESS
    assert rig.read("goal") is None and rig.commands("send") == []
    start = rig.robot.clock.now()
    rig.world.move_object(oid, 30.0, 0.0, 1.0)  # 15 deg/s, to the right of the view
    rig.tick_until(lambda: goal_reason(rig).startswith(MOTION_REASON), limit=10, what="a goal")
    assert rig.robot.clock.now() - start <= 0.5
    assert status_of(motion) == Status.SUCCESS
    assert motion.feedback_message.startswith(MOTION_REASON)
    goal = rig.goal_angles()
    assert goal is not None
    assert apart(goal, object_direction(rig, oid)) < rad(5.0), deg(goal.yaw)
    assert rig.commands("send"), "the head turns to it"
    rig.tick_until(lambda: off_axis(rig, oid) < rad(8.0), limit=20, what="the gaze on the disc")
    assert rig.robot.clock.now() - start <= 1.0
    # once it has stopped, the head stays with it a moment, then holds still there
    rig.tick(60)
    assert motion.status == Status.FAILURE
    assert rig.node("Nothing: stay still").status == Status.SUCCESS
    assert off_axis(rig, oid) < rad(8.0)


def test_a_face_wins_over_motion() -> None:
    rig = social()
    rig.world.add_person(-20.0, depth=1.5)
    oid = rig.world.add_object(15.0, 0.0)
    rig.tick(20)
    rig.world.move_object(oid, 30.0, 0.0, 1.0)
    for _ in range(40):
        rig.tick()
        assert not goal_reason(rig).startswith(MOTION_REASON), goal_reason(rig)
        assert "Choose: motion" not in rig.history[-1].visited
    goal = rig.goal_angles()
    assert goal is not None and abs(deg(goal.yaw) + 20.0) < 2.0, goal_reason(rig)


def test_a_voice_wins_over_motion() -> None:
    rig = social()
    oid = rig.world.add_object(15.0, 0.0)
    rig.world.speak_from(-5.0)  # the thing that moves stays in view
    rig.tick(20)
    rig.world.move_object(oid, 30.0, 0.0, 1.0)
    for _ in range(20):
        rig.tick()
        assert not goal_reason(rig).startswith(MOTION_REASON), goal_reason(rig)
    assert "voice" in goal_reason(rig)


def test_motion_when_the_face_has_gone() -> None:
    rig = social()
    person = rig.world.add_person(-20.0, depth=1.5)
    oid = rig.world.add_object(15.0, 0.0)
    rig.tick(40)
    assert "face" in goal_reason(rig)
    person.visible = False
    rig.tick(10)
    assert rig.node("Nothing: stay still").status == Status.SUCCESS
    rig.world.move_object(oid, 30.0, 0.0, 1.0)
    rig.tick_until(lambda: goal_reason(rig).startswith(MOTION_REASON), limit=10, what="a goal")


def test_motion_is_ignored_while_the_person_engaged_with_is_only_out_of_sight() -> None:
    config = AttentionConfig(engagement_mode="full")
    rig = social(config)
    person = rig.world.add_person(-10.0, depth=1.5, label="ada")
    oid = rig.world.add_object(15.0, 0.0)
    rig.tick(30)
    assert goal_reason(rig).startswith("fully engaged with ada")
    person.visible = False  # out of sight, not yet lost (engagementLostTime 3 s)
    rig.tick(10)
    rig.world.move_object(oid, 30.0, 0.0, 1.0)
    motion = rig.node("Choose: motion")
    for _ in range(20):
        rig.tick()
        assert not goal_reason(rig).startswith(MOTION_REASON), motion.feedback_message
    assert motion.feedback_message.startswith("engaged with ada (unseen for ")
    assert motion.feedback_message.endswith("s): motion ignored")
    rig.tick_until(lambda: "unseen" not in motion.feedback_message, limit=60, what="ada lost")
    rig.world.move_object(oid, 0.0, 0.0, 1.0)  # nobody engaged now: motion draws the gaze
    rig.tick_until(lambda: goal_reason(rig).startswith(MOTION_REASON), limit=10, what="a goal")


def test_motion_stimulus_off_leaves_the_head_still() -> None:
    config = AttentionConfig(motion_stimulus=False)
    rig = social(config)
    oid = rig.world.add_object(15.0, 0.0)
    rig.tick(20)
    rig.world.move_object(oid, 30.0, 0.0, 1.0)
    rig.tick(30)
    motion = rig.node("Choose: motion")
    assert motion.status == Status.FAILURE
    assert motion.feedback_message == "motion switched off (motionStimulus)"
    assert rig.read("goal") is None and rig.commands("send") == []
    # switched on again: the next thing that moves draws the gaze
    tuned(config, motionStimulus=True)
    rig.world.move_object(oid, 0.0, 0.0, 1.0)
    rig.tick_until(lambda: goal_reason(rig).startswith(MOTION_REASON), limit=10, what="a goal")


def test_motion_switched_off_while_looking_at_it_ends_the_look_on_the_next_tick() -> None:
    config = AttentionConfig()
    rig = social(config)
    oid = rig.world.add_object(15.0, 0.0)
    rig.tick(10)
    rig.world.move_object(oid, 30.0, 0.0, 2.0)
    rig.tick_until(lambda: goal_reason(rig).startswith(MOTION_REASON), limit=10, what="a goal")
    tuned(config, motionStimulus=False)
    rig.tick()
    assert rig.node("Choose: motion").feedback_message == "motion switched off (motionStimulus)"
    assert rig.read("goal") is None


@pytest.mark.parametrize("yaw", [30.0, -28.0])
def test_the_heads_own_turn_over_a_still_room_draws_no_motion(yaw: float) -> None:
    config = AttentionConfig()
    rig = social(config, photographs=True)
    rig.world.add_person(yaw, depth=2.0)  # social turns to them over the photographs...
    rig.tick_confirmed()
    rig.tick()
    tuned(config, faceStimulus=False)  # ...and, the face unseen now, nobody is there
    motion = rig.node("Choose: motion")
    compared_mid_turn = 0
    for _ in range(40):
        before = rig.head()
        rig.tick()
        assert not goal_reason(rig).startswith(MOTION_REASON), motion.feedback_message
        turning = apart(before, rig.head()) > rad(1.0)
        if turning and motion.feedback_message.endswith("nothing moves in view"):
            compared_mid_turn += 1
    # the turn's start and end, the head accelerating, are not compared at all
    # (saccadic suppression); its steady middle is, compensated
    assert compared_mid_turn >= 1, "frames taken while the head turned were compared"
    assert abs(deg(rig.head().yaw) - yaw) < 3.0  # the turn was made


def test_a_motion_gaze_stays_on_the_thing_when_the_pose_is_reported_only_while_moving() -> None:
    """The base faces 60 deg and its localiser has stopped publishing (it reports only
    while the base moves): the capture heading of each frame is the last one reported,
    as the present one is, so the goal follows the disc (it used to jump by the base's
    heading, from +42 to -18 deg, between the first goal and the held gaze)."""
    rig = Rig.attention(AttentionConfig())
    rig.robot.base.model.theta = rad(60.0)
    rig.world.show(Panorama(rig.config.camera_spec()))
    oid = rig.world.add_object(75.0, 0.0)  # 15 deg left of the base's forward axis
    rig.request("social")
    rig.tick(20)
    rig.robot.sensors.publish_pose = False
    rig.tick(10)  # half a second: no pose is newer than the frames now
    rig.world.move_object(oid, 90.0, 0.0, 1.0)  # to 30 deg left of the base, 15 deg/s
    worst = 0.0
    goals = 0
    for _ in range(60):
        rig.tick()
        goal = rig.goal_angles()
        if goal is not None and goal_reason(rig).startswith(MOTION_REASON.split(":")[0]):
            goals += 1
            thing = object_direction(rig, oid)  # world: the base frame is 60 deg round
            worst = max(worst, abs(deg(goal.yaw) - (deg(thing.yaw) - 60.0)))
    assert goals > 0, "the moving disc drew no gaze"
    assert worst < 10.0, f"a goal {worst:.1f} deg off the disc"
    assert off_axis(rig, oid) < rad(8.0)
