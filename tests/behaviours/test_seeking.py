"""Seeking: head angles at each heading, 90 degree base turns, stop at mutual gaze."""

from __future__ import annotations

import math

import pytest
from py_trees.common import Status

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import wrap_angle

from .rig import Rig, deg, rad

CONFIG = AttentionConfig()
HALF_VIEW = deg(CONFIG.camera_spec().hfov) / 2.0  # 34.75 deg
LIMIT = 3000  # ticks: a whole circle takes about 40 s (800 ticks)
EYE_LEVEL = deg(CONFIG.seek_pitch)  # where the search holds the head's pitch
# The simulated detector reports mutual gaze for a face that looks at the robot within
# 10 deg of the optical axis and 3 m (attention_bt.sim.world.MUTUAL_GAZE_CONE).


def seeking() -> Rig:
    rig = Rig.attention(CONFIG)
    rig.request("seeking")
    return rig


def running_leaves(rig: Rig, index: int) -> list[str]:
    record = rig.history[index]
    return [
        n.name for n in record.nodes if not n.children and record.visited[n.name] == Status.RUNNING
    ]


def test_seek_finds_gaze_at_the_third_angle_after_one_rotation() -> None:
    rig = seeking()
    # At heading 2 (base +90) the third head angle is +40: the camera then points at
    # 130 deg. Nothing before that comes within 10 deg of it.
    rig.world.add_person(130.0, EYE_LEVEL, depth=1.5, mutual_gaze=True)
    rig.tick_until(lambda: rig.status_pair() == ("seeking", 2), limit=LIMIT, what="seeking/2")
    # seen on the way to +40 or while dwelling there (the detector reports 0.15 s late)
    assert running_leaves(rig, -2) in (["h2 look +40"], ["h2 dwell 3"])
    [rotate] = rig.commands("rotate")
    assert rotate.angle == pytest.approx(rad(90.0))
    assert deg(rig.world.base_heading()) == pytest.approx(90.0, abs=3.0)
    assert rig.head().yaw > rad(130.0 - 90.0 - 10.0)
    assert rig.node("Found: hold").feedback_message == "seeking/2: mutual gaze found"
    said = rig.node("Mutual gaze?").feedback_message
    assert said.startswith("mutual gaze with face 1 at ")  # 1.5 m from where it aims
    assert float(said.split(" at ")[1].removesuffix(" m")) == pytest.approx(1.5, abs=0.15)
    # then the head stays still: a move still under way is cancelled, nothing else is sent
    last = rig.log[-1]
    assert last.kind == "cancel" or running_leaves(rig, -2) == ["h2 dwell 3"]
    commands, head = len(rig.log), rig.head()
    rig.tick(200)
    assert len(rig.log) == commands
    assert rig.head() == head
    assert rig.status_pair() == ("seeking", 2)
    assert rig.node("Hold the outcome").feedback_message == (
        f"seeking/2: mutual gaze found at yaw {deg(head.yaw):+.0f} deg; holding still"
    )


def test_seek_finding_none_turns_four_times_and_ends_at_the_start_heading() -> None:
    rig = seeking()
    rig.world.add_person(0.0, depth=3.5, mutual_gaze=True)  # beyond the engagement distance
    rig.world.add_person(180.0, depth=1.0, mutual_gaze=False)  # near, but not looking
    rig.tick_until(lambda: rig.status_pair() == ("seeking", 3), limit=LIMIT, what="seeking/3")
    rotations = rig.commands("rotate")
    assert [c.angle for c in rotations] == [pytest.approx(rad(90.0))] * 4
    assert wrap_angle(rig.world.base_heading()) == pytest.approx(0.0, abs=rad(3.0))
    head_goals = [deg(c.trajectory.target.yaw) for c in rig.commands("send") if c.trajectory]
    assert head_goals == pytest.approx([-40.0, 0.0, 40.0, 0.0] * 4)
    assert rig.node("Not found").feedback_message == "seeking/3: nobody found"
    commands = len(rig.log)
    rig.tick(200)
    assert rig.node("Hold the outcome").feedback_message == (
        "seeking/3: whole circle without mutual gaze; holding still"
    )
    assert len(rig.log) == commands
    assert rig.status_pair() == ("seeking", 3)


def test_seek_status_is_1_while_searching() -> None:
    rig = seeking()
    seen = set()
    for _ in range(400):  # twenty seconds into the search
        rig.tick()
        seen.add(rig.status_pair())
    assert seen == {("seeking", 1)}
    assert rig.node("Search over?").feedback_message == "seeking/1: still searching"


def test_seek_gaze_at_any_moment_ends_the_search_not_only_after_a_dwell() -> None:
    rig = seeking()
    person = rig.world.add_person(-40.0, EYE_LEVEL, depth=1.0, mutual_gaze=False)
    look = rig.node("h1 look -40")
    near = lambda: rig.head().yaw < rad(-33.0)  # noqa: E731  most of the way there
    rig.tick_until(near, limit=40, what="the head near -40 deg")
    assert look.status == Status.RUNNING  # still moving
    person.mutual_gaze = True
    rig.tick_until(lambda: rig.status_pair() == ("seeking", 2), limit=20, what="seeking/2")
    assert rig.node("h1 dwell 1").status != Status.SUCCESS  # it never waited out the dwell
    assert rig.commands("rotate") == []


def test_requesting_seeking_again_restarts_the_search() -> None:
    config = AttentionConfig(seek_rotations=1, seek_dwell_s=0.2)
    rig = Rig.attention(config)
    rig.request("seeking")
    rig.tick_until(lambda: rig.status_pair() == ("seeking", 3), limit=LIMIT, what="seeking/3")
    first_search = len(rig.log)
    turns = len(rig.commands("rotate"))  # +90, then -90 back to the start heading
    assert turns == 2
    rig.tick(20)
    assert len(rig.log) == first_search
    rig.request("seeking")
    rig.tick(3)
    assert rig.status_pair() == ("seeking", 1)
    assert rig.read("mode").seq == 2
    new = rig.log[first_search:]
    assert new and new[0].kind == "send"
    assert new[0].trajectory is not None
    assert deg(new[0].trajectory.target.yaw) == pytest.approx(-40.0)
    rig.tick_until(lambda: rig.status_pair() == ("seeking", 3), limit=LIMIT, what="seeking/3")
    assert len(rig.commands("rotate")) == 2 * turns  # the whole search again


def test_seek_turns_are_configuration() -> None:
    config = AttentionConfig(
        seek_head_angles=(math.radians(-20.0), math.radians(20.0)),
        seek_rotations=3,
        seek_rotation=math.radians(120.0),
        seek_dwell_s=0.1,
    )
    rig = Rig.attention(config)
    rig.request("seeking")
    rig.tick_until(lambda: rig.status_pair() == ("seeking", 3), limit=LIMIT, what="seeking/3")
    assert [deg(c.angle) for c in rig.commands("rotate")] == pytest.approx([120.0] * 3)
    head_goals = [deg(c.trajectory.target.yaw) for c in rig.commands("send") if c.trajectory]
    assert head_goals == pytest.approx([-20.0, 20.0] * 3)
    assert wrap_angle(rig.world.base_heading()) == pytest.approx(0.0, abs=rad(3.0))


def test_a_new_seeking_request_never_reports_the_old_outcome() -> None:
    """behaviorController asks for seeking again and reads the next status it sees."""
    config = AttentionConfig(seek_rotations=1, seek_dwell_s=0.2)
    rig = Rig.attention(config)
    rig.request("seeking")
    rig.tick_until(lambda: rig.status_pair() == ("seeking", 3), limit=LIMIT, what="seeking/3")
    rig.request("seeking")
    seen = []
    for _ in range(5):
        rig.tick()
        seen.append(rig.status_pair())
    assert seen == [("seeking", 1)] * 5


@pytest.mark.parametrize("rotations", [0, 1, 2, 3, 4])  # 5 x 90 deg: a refused configuration
def test_seeking_makes_no_wasted_base_turn(rotations: int) -> None:
    """Every heading a turn reaches gets a sweep; the only turn without one after it is
    the last, back to the start heading, and only when the turns did not close a circle."""
    config = AttentionConfig(
        seek_head_angles=(rad(-30.0), rad(30.0)),
        seek_rotations=rotations,
        seek_dwell_s=0.1,
    )
    rig = Rig.attention(config)
    rig.request("seeking")
    rig.tick_until(lambda: rig.status_pair() == ("seeking", 3), limit=LIMIT, what="seeking/3")
    heading, swept, turns = 0.0, set(), 0
    after_turn: list[int] = []  # head moves made after each turn
    for command in rig.log:
        if command.kind == "rotate":
            heading = (heading + deg(command.angle)) % 360.0
            turns += 1
            after_turn.append(0)
        elif command.kind == "send":
            swept.add(round(heading) % 360)
            if after_turn:
                after_turn[-1] += 1
    faced = {(90 * k) % 360 for k in range(rotations + 1)}  # every heading turned to
    assert swept == faced
    # one turn to each new heading, then one home (none if it never left)
    assert turns == (len(faced) - 1) + (1 if len(faced) > 1 else 0)
    wasted = [i for i, moves in enumerate(after_turn) if moves == 0]
    assert wasted == ([turns - 1] if turns else [])  # only the way home
    assert wrap_angle(rig.world.base_heading()) == pytest.approx(0.0, abs=rad(3.0))


def test_seeking_reports_2_only_once_it_meets_the_eyes_it_saw() -> None:
    """The face message describes the past: the head has swept on by the time it says
    "mutual gaze". The robot turns back to those eyes first, so when it reports
    seeking/2 the simulator really sees the two looking at each other."""
    rig = seeking()
    rig.world.add_person(-15.0, EYE_LEVEL, depth=1.2, mutual_gaze=True)  # passed on the way
    turn_back = rig.node("Face the gaze")
    rig.tick_until(lambda: turn_back.status == Status.SUCCESS, limit=LIMIT, what="a turn back")
    # the sweep's move is cancelled and the turn back sent in the same tick: the head is
    # busy with the new one (the old one's cancel does not say the head is idle)
    assert rig.read("head_busy") is True
    rig.tick_until(lambda: rig.status_pair() == ("seeking", 2), limit=LIMIT, what="seeking/2")
    [(_, _, view)] = rig.world.views(rig.head())
    assert view.mutual_gaze, "the simulator sees the two looking at each other"
    assert math.hypot(view.dyaw, view.dpitch) < rad(3.0)
    assert rig.node("Face the gaze").feedback_message.startswith("turning to face 1 met")
