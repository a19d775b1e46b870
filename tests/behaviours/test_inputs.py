"""Topics2BB: fresh inputs onto the blackboard (stale ones as None), mode requests
validated and owned by one writer, and SetMode for an embedding controller."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
from py_trees.common import Status

from attention_bt.behaviours.inputs import Inputs2BB, ModeRequests2BB, SetMode
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, Pose2D
from attention_bt.model.modes import ModeInbox, ModeRejected, ModeRequest, validate
from attention_bt.model.percepts import (
    CameraFrame,
    Face,
    FaceFrame,
    SensorSnapshot,
    Stamped,
    VoiceReading,
)
from attention_bt.ports import ManualClock, Ports

from .rig import Rig

CONFIG = AttentionConfig()  # staleness budget 0.5 s


@dataclass
class FixedSensors:
    """Readings with the stamps a test chooses (the fake robot stamps everything now)."""

    reading: SensorSnapshot

    def snapshot(self) -> SensorSnapshot:
        return self.reading


def inputs_on(reading: SensorSnapshot, now: float) -> tuple[Inputs2BB, Rig]:
    rig = Rig()
    clock = ManualClock(now)
    robot = rig.robot
    ports = Ports(robot.head, robot.base, FixedSensors(reading), clock, robot.inbox)
    behaviour = Inputs2BB(CONFIG)
    behaviour.setup(ports=ports)
    return behaviour, rig


FACE = Face(1, 320.0, 240.0, 1.0, False, "")
HEAD = HeadAngles(0.1, -0.1)


def everything_stamped(stamp: float) -> SensorSnapshot:
    return SensorSnapshot(
        faces=FaceFrame((FACE,), stamp, HEAD),
        voice=VoiceReading(0.2, stamp, HEAD),
        joints=Stamped(HEAD, stamp),
        pose=Stamped(Pose2D(1.0, 2.0, 0.5), stamp),
        image=CameraFrame(np.zeros((480, 640, 3), np.uint8), stamp, 7, HEAD),
    )


def test_inputs_copies_fresh_readings_and_counts_ticks() -> None:
    behaviour, rig = inputs_on(everything_stamped(9.8), now=10.0)
    behaviour.tick_once()
    behaviour.tick_once()
    assert behaviour.status == Status.SUCCESS
    assert behaviour.feedback_message == "all inputs fresh"
    assert rig.read("tick") == 2
    assert rig.read("now") == 10.0
    assert rig.read("faces").faces == (FACE,)
    assert rig.read("voice").yaw == 0.2
    assert rig.read("joints") == HEAD
    assert rig.read("pose") == Pose2D(1.0, 2.0, 0.5)
    assert rig.read("image").seq == 7
    assert rig.read("input_ages") == {
        k: pytest.approx(0.2) for k in ("faces", "voice", "image", "joints", "pose")
    }


def test_inputs_older_than_the_staleness_budget_become_none() -> None:
    behaviour, rig = inputs_on(everything_stamped(9.0), now=10.0)  # 1 s old
    behaviour.tick_once()
    assert behaviour.status == Status.SUCCESS
    for name in ("faces", "voice", "image", "joints"):
        assert rig.read(name) is None, name
    assert behaviour.feedback_message == (
        "faces 1.0 s old; voice 1.0 s old; image 1.0 s old; joints 1.0 s old"
    )
    assert rig.read("input_ages")["faces"] == pytest.approx(1.0)


def test_inputs_keep_the_pose_whatever_its_age() -> None:
    reading = SensorSnapshot(pose=Stamped(Pose2D(1.0, 2.0, 0.5), 0.0))
    behaviour, rig = inputs_on(reading, now=60.0)
    behaviour.tick_once()
    assert rig.read("pose") == Pose2D(1.0, 2.0, 0.5)
    assert rig.read("input_ages")["pose"] == pytest.approx(60.0)
    assert "pose" not in behaviour.feedback_message


def test_inputs_just_inside_the_budget_are_fresh() -> None:
    behaviour, rig = inputs_on(everything_stamped(10.0 - CONFIG.staleness_s), now=10.0)
    behaviour.tick_once()
    assert rig.read("faces") is not None
    assert rig.read("joints") is None  # joints have their own, shorter timeout
    assert behaviour.feedback_message == "joints 0.5 s old"


@pytest.mark.parametrize("dated_back", [0.15, 0.30])
@pytest.mark.parametrize(("arrived_ago", "fresh"), [(0.3, True), (0.4, False)])
def test_a_face_message_is_fresh_as_long_after_its_arrival_whatever_its_latency(
    dated_back: float, arrived_ago: float, fresh: bool
) -> None:
    # the budget (0.5 s from capture) leaves a message of the configured latency
    # (0.15 s) 0.35 s after its arrival; one dated back by a measured 0.3 s (a slower
    # detector) has the same 0.35 s, not 0.2 s (less than one missed message at 10 Hz)
    arrived = 10.0 - arrived_ago
    faces = FaceFrame((FACE,), arrived - dated_back, HEAD, received=arrived)
    behaviour, rig = inputs_on(SensorSnapshot(faces=faces), now=10.0)
    behaviour.tick_once()
    assert (rig.read("faces") is not None) is fresh, behaviour.feedback_message


@pytest.mark.parametrize(("older", "kept"), [(-0.01, True), (0.01, False)])
def test_joint_angles_older_than_their_timeout_plan_nothing(older: float, kept: bool) -> None:
    age = CONFIG.joint_state_timeout_s + older
    behaviour, rig = inputs_on(SensorSnapshot(joints=Stamped(HEAD, 10.0 - age)), now=10.0)
    behaviour.tick_once()
    assert rig.read("joints") == (HEAD if kept else None)
    stale = "" if kept else f"; joints {age:.1f} s old"
    assert behaviour.feedback_message == f"no faces; no voice; no image{stale}; no pose"


def test_readings_from_before_a_clock_jump_back_are_not_fresh() -> None:
    behaviour, rig = inputs_on(everything_stamped(30.0), now=10.0)  # stamped in the future
    behaviour.tick_once()
    for name in ("faces", "voice", "image", "joints"):
        assert rig.read(name) is None, name
    assert "faces from 20.0 s in the future (the clock jumped back)" in behaviour.feedback_message


def test_inputs_say_what_never_arrived() -> None:
    behaviour, rig = inputs_on(SensorSnapshot(), now=1.0)
    behaviour.tick_once()
    assert behaviour.status == Status.SUCCESS
    assert behaviour.feedback_message == "no faces; no voice; no image; no joints; no pose"
    assert rig.read("pose") is None
    assert rig.read("input_ages") == dict.fromkeys(("faces", "voice", "image", "joints", "pose"))


# ----------------------------------------------------------------------------------
# Mode requests
# ----------------------------------------------------------------------------------


def test_mode_requests_start_in_the_initial_mode() -> None:
    rig = Rig()
    owner = rig.single(ModeRequests2BB("disabled"), inputs=False)
    rig.tick()
    assert rig.read("mode") == ModeRequest("disabled", 0)
    assert owner.feedback_message == "mode disabled (request #0)"


def test_mode_requests_take_the_newest_request() -> None:
    rig = Rig()
    owner = rig.single(ModeRequests2BB("disabled"), inputs=False)
    rig.tick()
    rig.request("scanning")
    rig.request("location", 1.0, 2.0, 1.2)  # the newest of two pending wins
    rig.tick()
    assert rig.read("mode") == ModeRequest("location", 2, (1.0, 2.0, 1.2))
    assert owner.feedback_message == "new request #2: location"
    rig.tick()
    assert rig.read("mode").seq == 2
    assert owner.feedback_message == "mode location (request #2)"


def test_mode_key_has_a_single_owner() -> None:
    ModeRequests2BB("disabled")
    with pytest.raises(AttributeError, match="mode"):
        ModeRequests2BB("disabled", name="a second owner")


def test_validate_rejects_an_unknown_state() -> None:
    with pytest.raises(ModeRejected, match="unknown state 'seek'"):
        validate("seek")


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_validate_rejects_a_non_finite_location(bad: float) -> None:
    with pytest.raises(ModeRejected, match="is not finite"):
        validate("location", 1.0, bad, 1.0)


def test_validate_keeps_the_location_only_for_location_mode() -> None:
    assert validate("location", 1.0, 2.0, 3.0) == ("location", (1.0, 2.0, 3.0))
    assert validate("social", 1.0, 2.0, 3.0) == ("social", None)


def test_a_refused_request_changes_nothing() -> None:
    inbox = ModeInbox()
    accepted = inbox.put("social")
    with pytest.raises(ModeRejected):
        inbox.put("location", math.nan, 0.0, 0.0)
    with pytest.raises(ModeRejected):
        inbox.put("dance")
    assert inbox.take() == accepted
    assert inbox.take() is None


def test_a_repeated_request_gets_a_new_sequence_number() -> None:
    inbox = ModeInbox()
    first = inbox.put("seeking")
    second = inbox.put("seeking")
    assert (first.state, second.state) == ("seeking", "seeking")
    assert second.seq == first.seq + 1


# ----------------------------------------------------------------------------------
# SetMode
# ----------------------------------------------------------------------------------


def test_set_mode_asks_for_a_mode_with_a_fresh_request() -> None:
    rig = Rig(with_modes=False)
    ask = rig.single(SetMode("seeking"), inputs=False)
    rig.tick()
    assert ask.status == Status.SUCCESS
    assert ask.feedback_message == "asked for seeking (request #1)"
    assert rig.read("mode") == ModeRequest("seeking", 1)
    rig.tick()  # asking again restarts the mode: a new sequence number
    assert rig.read("mode") == ModeRequest("seeking", 2)


def test_set_mode_carries_the_location() -> None:
    rig = Rig(with_modes=False)
    rig.single(SetMode("location", (2.0, -1.0, 1.1)), inputs=False)
    rig.tick()
    assert rig.read("mode") == ModeRequest("location", 1, (2.0, -1.0, 1.1))


def test_set_mode_fails_for_an_unknown_state() -> None:
    rig = Rig(with_modes=False)
    ask = rig.single(SetMode("seek"), inputs=False)
    rig.tick()
    assert ask.status == Status.FAILURE
    assert ask.feedback_message.startswith("unknown state 'seek'")
    assert rig.read("mode", None) is None


def test_set_mode_fails_for_a_non_finite_location() -> None:
    rig = Rig(with_modes=False)
    ask = rig.single(SetMode("location", (math.nan, 0.0, 1.0)), inputs=False)
    rig.tick()
    assert ask.status == Status.FAILURE
    assert ask.feedback_message == "location (nan, 0.0, 1.0) is not finite"
    assert rig.read("mode", None) is None
