"""The events a controller waits on: each exactly when the rig's world says it
happens, and once for each time it happens."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import pytest

from attention_bt.events import (
    DISENGAGED,
    ENGAGED,
    GAZE_SHIFT_DONE,
    GAZE_SHIFT_STARTED,
    KINDS,
    PERSON_LOST,
    PERSON_TRACKED,
    SEEK_FAILED,
    SEEK_FOUND,
    AttentionEvent,
    EventWatch,
    TickValues,
)
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles

from .rig import TICK_S, Rig, deg, rad
from .test_location_disabled import off_axis_of_point

CONFIG = AttentionConfig()
LATENCY = CONFIG.face_detection_latency_s  # the rig's faces arrive this late
EYE_LEVEL = deg(CONFIG.seek_pitch)


class Recorder:
    """Ticks a rig and, after each tick, asks an :class:`EventWatch` what happened."""

    def __init__(self, rig: Rig) -> None:
        self.rig = rig
        self.watch = EventWatch(rig.config, rig.namespace)
        self.events: list[AttentionEvent] = []

    def tick(self, n: int = 1) -> None:
        for _ in range(n):
            self.rig.tick_once()
            self.events += self.watch.after_tick()

    def tick_until(self, done: Callable[[], bool], limit: int, what: str) -> None:
        for _ in range(limit):
            self.tick()
            if done():
                return
        raise AssertionError(f"{what} did not happen within {limit} ticks")

    def of(self, *kinds: str) -> list[AttentionEvent]:
        return [e for e in self.events if e.kind in kinds]

    def now(self) -> float:
        """The time of the next tick."""
        return self.rig.robot.clock.now()

    def last_tick(self) -> float:
        return self.rig.history[-1].time


def near(a: float, b: float, degrees: float) -> bool:
    return abs(deg(a) - deg(b)) <= degrees


# -- people ---------------------------------------------------------------------------


def test_a_person_in_view_is_tracked_once_and_lost_one_second_after_the_last_sight() -> None:
    rig = Rig.attention(CONFIG)
    rig.request("disabled")  # the head stays centred: the direction is the world's
    ana = rig.world.add_person(20.0, 0.0, depth=1.5, label="ana")
    rig.world.add_person(120.0, 0.0, depth=1.5, label="ben")  # behind the head's view
    rec = Recorder(rig)
    rec.tick()
    [tracked] = rec.of(PERSON_TRACKED)  # already in view: the first frame shows her
    assert tracked.person == "ana"
    assert near(tracked.direction.yaw, rad(20.0), 1.5)
    assert near(tracked.direction.pitch, 0.0, 1.5)
    rec.tick(100)  # seen in every frame: still one event
    assert [e.person for e in rec.of(PERSON_TRACKED, PERSON_LOST)] == ["ana"]

    last_seen = rec.last_tick()  # the last capture that shows her
    ana.visible = False
    rec.tick_until(lambda: bool(rec.of(PERSON_LOST)), limit=40, what="person_lost")
    [lost] = rec.of(PERSON_LOST)
    assert lost.person == "ana"
    assert lost.stamp == pytest.approx(last_seen + 1.0, abs=TICK_S + 1e-6)
    assert near(lost.direction.yaw, rad(20.0), 1.5)  # where she was last seen
    rec.tick(60)
    assert len(rec.of(PERSON_LOST)) == 1

    back = rec.now()
    ana.visible = True
    rec.tick_until(lambda: len(rec.of(PERSON_TRACKED)) == 2, limit=10, what="tracked again")
    assert rec.last_tick() <= back + LATENCY + 1e-6  # as soon as her face arrives
    assert rec.of(PERSON_TRACKED)[-1].stamp == pytest.approx(back)  # when the image was taken
    rec.tick(60)
    people = rec.of(PERSON_TRACKED, PERSON_LOST)
    assert [e.kind for e in people] == [PERSON_TRACKED, PERSON_LOST, PERSON_TRACKED]
    assert all(e.person == "ana" for e in people), "ben, out of view, was never seen"


def test_a_label_that_flickers_for_less_than_a_second_is_not_lost() -> None:
    rig = Rig.attention(CONFIG)
    rig.request("disabled")
    ana = rig.world.add_person(-10.0, 0.0, depth=1.5, label="ana")
    rec = Recorder(rig)
    rec.tick(10)
    for _ in range(5):  # missed for 0.5 s, seen for 0.5 s
        ana.visible = False
        rec.tick(10)
        ana.visible = True
        rec.tick(10)
    assert [e.kind for e in rec.of(PERSON_TRACKED, PERSON_LOST)] == [PERSON_TRACKED]


# -- engagement -----------------------------------------------------------------------


def test_unengaged_engagement_is_social_2_beginning_and_ending() -> None:
    rig = Rig.attention(CONFIG)  # engagementMode unengaged (D5.3)
    ana = rig.world.add_person(0.0, 0.0, depth=1.2, label="ana")
    rig.world.add_person(10.0, 0.0, depth=4.0, label="far")  # beyond 3 m: never engaged
    ana.visible = False
    rig.request("social")
    rec = Recorder(rig)
    rec.tick(20)
    assert rec.of(ENGAGED, DISENGAGED) == []

    shown = rec.now()
    ana.visible = True
    rec.tick_until(lambda: bool(rec.of(ENGAGED)), limit=10, what="engaged")
    [engaged] = rec.of(ENGAGED)
    assert engaged.stamp <= shown + LATENCY + 1e-6  # her first face message
    assert rig.status_pair() == ("social", 2)
    assert engaged.person == "ana"
    assert near(engaged.direction.yaw, 0.0, 2.0)
    rec.tick(100)  # she stays: one engagement
    assert len(rec.of(ENGAGED, DISENGAGED)) == 1

    hidden = rec.now()
    ana.visible = False
    rec.tick_until(lambda: bool(rec.of(DISENGAGED)), limit=10, what="disengaged")
    [gone] = rec.of(DISENGAGED)
    assert gone.person == "ana"
    assert gone.stamp <= hidden + LATENCY + 1e-6  # the first message without her
    assert rig.status_pair() == ("social", 1)
    rec.tick(60)
    assert [e.kind for e in rec.of(ENGAGED, DISENGAGED)] == [ENGAGED, DISENGAGED]


def test_full_engagement_events_follow_whom_social_mode_is_engaged_with() -> None:
    config = dataclasses.replace(CONFIG, engagement_mode="full", engagement_lost_s=1.0)
    rig = Rig.attention(config)
    ana = rig.world.add_person(0.0, 0.0, depth=1.2, label="ana")
    rig.request("social")
    rec = Recorder(rig)
    rec.tick(20)
    [engaged] = rec.of(ENGAGED)
    assert engaged.person == "ana"
    assert near(engaged.direction.yaw, 0.0, 2.0)

    rig.world.add_person(25.0, 0.0, depth=1.5, label="ben")
    rec.tick(20)  # ben in view: full engagement stays with ana
    assert len(rec.of(ENGAGED, DISENGAGED)) == 1
    hidden = rec.now()
    ana.visible = False
    rec.tick_until(lambda: bool(rec.of(DISENGAGED)), limit=60, what="disengaged")
    [gone] = rec.of(DISENGAGED)
    assert gone.person == "ana"
    # lost once unseen for engagementLost (from her last image): then at once ben
    assert gone.stamp == pytest.approx(hidden + 1.0, abs=LATENCY + 2 * TICK_S)
    rec.tick(5)
    assert [(e.kind, e.person) for e in rec.of(ENGAGED, DISENGAGED)] == [
        (ENGAGED, "ana"),
        (DISENGAGED, "ana"),
        (ENGAGED, "ben"),
    ]
    assert rig.read("social_state").engaged.label == "ben"
    assert near(rec.of(ENGAGED)[-1].direction.yaw, rad(25.0), 2.0)

    rig.request("scanning")  # social mode stops: nobody is engaged any more
    rec.tick(3)
    assert [(e.kind, e.person) for e in rec.of(ENGAGED, DISENGAGED)][-1] == (DISENGAGED, "ben")
    rec.tick(40)
    assert len(rec.of(ENGAGED, DISENGAGED)) == 4


# -- gaze shifts ----------------------------------------------------------------------


def test_a_head_move_starts_when_the_goal_is_sent_and_is_done_when_the_head_is_there() -> None:
    rig = Rig.attention(CONFIG)
    rig.request("location", 2.0, 1.0, 1.0)  # ahead-left: the head alone reaches it
    rec = Recorder(rig)
    rec.tick_until(lambda: bool(rec.of(GAZE_SHIFT_DONE)), limit=200, what="gaze_shift_done")
    [send] = rig.commands("send")
    assert rig.commands("rotate") == []
    [started] = rec.of(GAZE_SHIFT_STARTED)
    assert started.stamp == pytest.approx(send.time)
    assert send.trajectory is not None
    target = send.trajectory.target
    # where the shift said it was going is where the head (the simulator's) came to
    # rest, and from there the camera looks at the point (the simulator's projection)
    rec.tick(20)
    rest = rig.head()
    within = deg(CONFIG.arrival_tolerance)
    assert near(started.direction.yaw, rest.yaw, within)
    assert near(started.direction.pitch, rest.pitch, within)
    assert off_axis_of_point(rig, 2.0, 1.0, 1.0) <= CONFIG.arrival_tolerance + rad(0.5)
    [done] = rec.of(GAZE_SHIFT_DONE)
    assert done.stamp >= send.time + send.trajectory.duration - TICK_S
    assert near(done.direction.yaw, target.yaw, within)  # where the head stopped: there
    assert near(done.direction.pitch, target.pitch, within)
    assert near(rig.head().yaw, target.yaw, within)
    assert rig.status_pair() == ("location", 2)
    rec.tick(100)  # holding the point: no move, no event
    assert len(rig.commands("send")) == 1
    assert [e.kind for e in rec.events] == [GAZE_SHIFT_STARTED, GAZE_SHIFT_DONE]


def test_a_move_cancelled_by_a_mode_switch_is_done_when_cancelled() -> None:
    rig = Rig.attention(CONFIG)
    rig.request("location", 2.0, -1.5, 1.0)
    rec = Recorder(rig)
    rec.tick_until(lambda: bool(rec.of(GAZE_SHIFT_STARTED)), limit=20, what="a move")
    rec.tick(3)  # mid-move
    assert rec.of(GAZE_SHIFT_DONE) == []
    rig.request("disabled")
    rec.tick_until(lambda: bool(rig.commands("cancel")), limit=5, what="the cancel")
    [cancel] = rig.commands("cancel")
    [done] = rec.of(GAZE_SHIFT_DONE)
    assert done.stamp == pytest.approx(cancel.time)
    assert -35.0 < deg(done.direction.yaw) < -1.0  # stopped on the way
    # the same tick, disabled's first move: to the neutral pose
    [_, centring] = rec.of(GAZE_SHIFT_STARTED)
    assert centring.stamp == pytest.approx(cancel.time)
    assert (centring.direction.yaw, centring.direction.pitch) == pytest.approx(
        (CONFIG.neutral_yaw, CONFIG.neutral_pitch)
    )
    rec.tick(100)  # disabled centres the head: a second shift, started and done once
    assert [e.kind for e in rec.events] == [
        GAZE_SHIFT_STARTED,
        GAZE_SHIFT_DONE,
        GAZE_SHIFT_STARTED,
        GAZE_SHIFT_DONE,
    ]
    assert len(rig.commands("send")) == 2
    centre = rec.events[-1].direction
    assert near(centre.yaw, CONFIG.neutral_yaw, deg(CONFIG.arrival_tolerance))


# -- seeking --------------------------------------------------------------------------


def test_seek_found_is_the_status_becoming_seeking_2_with_the_eyes_it_met() -> None:
    rig = Rig.attention(CONFIG)
    rig.world.add_person(-40.0, EYE_LEVEL, depth=1.5, mutual_gaze=True, label="eve")
    rig.request("seeking")
    rec = Recorder(rig)
    before = None
    for _ in range(200):
        before = rig.status_pair()
        rec.tick()
        if rec.of(SEEK_FOUND):
            break
    [found] = rec.of(SEEK_FOUND)
    assert before == ("seeking", 1) and rig.status_pair() == ("seeking", 2)  # this very tick
    assert found.person == "eve"
    assert near(found.direction.yaw, rad(-40.0), 2.0)  # where she stands
    assert near(found.direction.pitch, rad(EYE_LEVEL), 2.0)
    rec.tick(200)  # holding the outcome
    assert len(rec.of(SEEK_FOUND, SEEK_FAILED)) == 1


def test_seek_failed_once_per_search_that_ends_without_mutual_gaze() -> None:
    config = dataclasses.replace(CONFIG, seek_rotations=1, seek_dwell_s=0.2)
    rig = Rig.attention(config)
    rig.request("seeking")
    rec = Recorder(rig)
    rec.tick_until(lambda: bool(rec.of(SEEK_FAILED)), limit=2000, what="seek_failed")
    assert rig.status_pair() == ("seeking", 3)
    assert rec.of(SEEK_FAILED)[0].stamp == rec.last_tick()
    rec.tick(100)
    assert len(rec.of(SEEK_FAILED)) == 1
    rig.request("seeking")  # a new search, failing again: a second occurrence
    rec.tick_until(lambda: len(rec.of(SEEK_FAILED)) == 2, limit=2000, what="seek_failed again")
    assert rec.of(SEEK_FOUND) == []
    failed = rec.of(SEEK_FAILED)[-1]
    assert failed.person == "" and math.isnan(failed.direction.yaw)


# -- the watch itself -----------------------------------------------------------------


def test_before_the_first_tick_there_is_nothing_to_watch() -> None:
    assert EventWatch(CONFIG).after_tick() == []


def test_a_clock_that_jumps_back_neither_loses_nor_re_tracks_anyone() -> None:
    from attention_bt.model.percepts import Face, FaceFrame

    watch = EventWatch(CONFIG)
    frame = FaceFrame((Face(1, 320.0, 240.0, 1.5, False, "ana"),), 99.9, HeadAngles(0.0, 0.0))
    assert [e.kind for e in watch.observe(TickValues(100.0, faces=frame))] == [PERSON_TRACKED]
    assert watch.observe(TickValues(5.0)) == []  # a simulator reset
    again = FaceFrame(frame.faces, 5.05, HeadAngles(0.0, 0.0))
    assert watch.observe(TickValues(5.1, faces=again)) == []
    assert [e.kind for e in watch.observe(TickValues(6.2))] == [PERSON_LOST]


def test_every_kind_is_a_constant_of_the_message() -> None:
    msg = pytest.importorskip("attention_msgs.msg")
    assert {getattr(msg.AttentionEvent, name.upper()) for name in KINDS} == set(KINDS)
