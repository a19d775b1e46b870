"""The root: inputs first, a guarded subtree per mode, the status; mode switches
preempt at once; every behaviour that runs says why."""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import py_trees
import pytest
from py_trees.common import Status

from attention_bt.behaviours.base import AttentionBehaviour
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles

from .rig import Panorama, Rig, attention_leaves, rad

CONFIG = AttentionConfig()


def test_a_mode_switch_mid_move_cancels_the_move_on_the_very_next_tick() -> None:
    rig = Rig.attention(CONFIG)
    rig.world.add_person(30.0, depth=1.0)
    rig.request("social")
    rig.tick_confirmed()  # the face is chosen on its second message
    sent = rig.history[-1].time
    rig.tick(2)
    assert 0.0 < rig.head().yaw < rad(30.0)  # mid-move
    rig.request("scanning")  # no camera frame yet: scanning itself commands nothing
    rig.tick()
    switch_time = rig.history[-1].time
    assert [(c.kind, c.time) for c in rig.log] == [("send", sent), ("cancel", switch_time)]
    assert rig.status_pair() == ("scanning", 1)
    head = rig.head()
    rig.tick(20)
    assert rig.head() == head  # the head stopped where it was
    assert len(rig.log) == 2


def test_a_switch_to_disabled_cancels_before_centring() -> None:
    rig = Rig.attention(CONFIG)
    rig.world.add_person(30.0, depth=1.0)
    rig.request("social")
    rig.tick_confirmed()
    rig.tick(2)
    rig.request("disabled")
    rig.tick()
    now = rig.history[-1].time
    assert [(c.kind, c.time) for c in rig.log[1:]] == [("cancel", now), ("send", now)]


def test_a_mode_switch_mid_turn_stops_the_base() -> None:
    config = AttentionConfig(seek_head_angles=(0.0,), seek_dwell_s=0.1)
    rig = Rig.attention(config)
    rig.request("seeking")
    rig.tick_until(lambda: bool(rig.commands("rotate")), limit=200, what="a base turn")
    rig.tick(3)
    rig.request("social")
    rig.tick()
    assert [(c.kind, c.time) for c in rig.log[-1:]] == [("stop", rig.history[-1].time)]
    heading = rig.world.base_heading()
    rig.tick(60)  # it brakes (NAOqi's 0.75 rad/s^2) and rests, close to where it stopped
    rested = rig.world.base_heading()
    assert abs(rested - heading) < rad(2.0)
    rig.tick(20)
    assert rig.world.base_heading() == rested


def test_coming_back_to_seeking_searches_afresh() -> None:
    config = AttentionConfig(seek_rotations=1, seek_dwell_s=0.2)
    rig = Rig.attention(config)
    rig.request("seeking")
    rig.tick(30)  # part-way through the first sweep
    rig.request("social")
    rig.tick(10)
    before = len(rig.log)
    rig.request("seeking")
    rig.tick(2)  # a mode that ran before restarts: its guard resets it first
    assert rig.status_pair() == ("seeking", 1)
    fresh = rig.log[before:]
    assert fresh[0].kind == "send" and fresh[0].trajectory is not None
    assert fresh[0].trajectory.target.yaw == pytest.approx(config.seek_head_angles[0])


def test_the_status_names_the_new_mode_on_the_switching_tick() -> None:
    rig = Rig.attention(CONFIG)
    rig.tick()
    assert rig.status_pair() == ("disabled", 1)
    rig.request("location", 2.0, 0.0, 1.0)
    rig.robot.sensors.publish_pose = False  # location cannot start: still location/1
    rig.tick()
    assert rig.status_pair() == ("location", 1)
    assert rig.node("Report status").feedback_message == "location/1"


def test_a_rejected_request_leaves_the_mode_running() -> None:
    rig = Rig.attention(CONFIG)
    rig.request("social")
    rig.tick()
    with pytest.raises(ValueError):
        rig.request("location", math.nan, 0.0, 0.0)
    rig.tick()
    assert rig.read("mode").state == "social"


# ----------------------------------------------------------------------------------
# every behaviour that runs says why
# ----------------------------------------------------------------------------------


@dataclass
class Run:
    """A scripted run of the whole tree: the rig, and changes to the world by tick."""

    rig: Rig
    events: dict[int, Callable[[], object]] = field(default_factory=dict)

    def play(self, ticks: int, before_tick: Callable[[], None] | None = None) -> Iterator[int]:
        """Tick ``ticks`` times, the world's changes first; ``before_tick`` runs just
        before each tick, after the changes."""
        for tick in range(ticks):
            if tick in self.events:
                self.events[tick]()
            if before_tick is not None:
                before_tick()
            self.rig.tick()
            yield tick


def build_run(name: str) -> Run:
    if name in ("social", "random social"):
        strategy = "random" if name == "random social" else "saliency"
        config = AttentionConfig(social_attention_mode=strategy)
        rig = Rig.attention(config, rng=random.Random(1))
        near = rig.world.add_person(-20.0, depth=1.2, mutual_gaze=True)
        far = rig.world.add_person(25.0, depth=2.5)
        rig.world.speak_from(10.0)
        rig.request("social")

        def voice_only() -> None:
            near.visible = far.visible = False
            rig.world.speak_from(-100.0)

        return Run(
            rig,
            {
                100: lambda: rig.world.speak_from(None),
                150: voice_only,
                250: lambda: rig.world.speak_from(None),
            },
        )
    if name == "scanning":
        rig = Rig.attention(CONFIG)
        panorama = Panorama(CONFIG.camera_spec())
        for yaw in (-25.0, 0.0, 25.0):
            panorama.add_blob(rad(yaw), rad(-8.0))
        person = rig.world.add_person(5.0, depth=1.0, mutual_gaze=True)
        rig.request("scanning")

        def leave() -> None:
            person.visible = False

        return Run(rig, {5: lambda: rig.world.show(panorama), 100: leave})
    if name == "seeking":
        config = AttentionConfig(seek_rotations=1, seek_dwell_s=0.2)
        rig = Rig.attention(config)
        rig.request("seeking")
        eye_level = math.degrees(config.seek_pitch)
        person = rig.world.add_person(0.0, eye_level, depth=1.0, mutual_gaze=False)

        def again_and_look() -> None:
            rig.request("seeking")
            person.mutual_gaze = True

        return Run(rig, {300: again_and_look})  # after the first search has ended
    if name == "location":
        rig = Rig.attention(CONFIG)
        rig.request("location", -1.5, -1.0, 1.0)
        return Run(rig, {200: lambda: rig.request("location", 1.0, 2.5, 1.0)})
    if name == "disabled":
        return Run(Rig.attention(CONFIG, start=HeadAngles(0.5, 0.2)))
    raise ValueError(name)


RUNS = ("social", "random social", "scanning", "seeking", "location", "disabled")


class Silencer:
    """Clears every node's ``feedback_message`` before a tick, so that what a node shows
    after the tick is what it said during it, not a reason left over from an earlier
    tick. ``restore_unvisited()`` gives back their old reason to the nodes the tick did
    not reach: they still show their last status, and that reason goes with it."""

    def __init__(self, root: py_trees.behaviour.Behaviour) -> None:
        self.root = root
        self.before: dict[object, str] = {}

    def clear(self) -> None:
        self.before = {}
        for node in self.root.iterate():
            self.before[node.id] = node.feedback_message
            node.feedback_message = ""

    def restore_unvisited(self, visited: list[py_trees.behaviour.Behaviour]) -> None:
        ticked = {node.id for node in visited}
        for node in self.root.iterate():
            if node.id not in ticked and not node.feedback_message:
                node.feedback_message = self.before.get(node.id, "")


@pytest.mark.parametrize("name", RUNS)
def test_every_visited_behaviour_says_why_after_every_tick(name: str) -> None:
    run = build_run(name)
    assert run.rig.root is not None
    silencer = Silencer(run.rig.root)
    for tick in run.play(400, before_tick=silencer.clear):
        ticked = run.rig.history[-1].nodes
        visited = [n for n in ticked if isinstance(n, AttentionBehaviour)]
        assert visited, f"nothing ran at tick {tick}"
        for node in visited:
            assert node.feedback_message, (
                f"tick {tick}: {node.name} ({node.status.name}) says nothing this tick"
            )
        silencer.restore_unvisited(ticked)
        for node in attention_leaves(run.rig.root):  # and whatever still shows a status
            if node.status != Status.INVALID:
                assert node.feedback_message, f"tick {tick}: {node.name} shows no reason"


def test_the_runs_reach_every_behaviour_of_the_tree() -> None:
    reached: set[str] = set()
    in_tree: set[str] = set()
    for name in RUNS:
        py_trees.blackboard.Blackboard.clear()  # one attention tree per namespace at a time
        run = build_run(name)
        assert run.rig.root is not None
        in_tree |= {n.name for n in attention_leaves(run.rig.root)}
        for _ in run.play(400):
            reached |= {n.name for n in run.rig.history[-1].nodes}
    missing = {n for n in in_tree - reached if not n.startswith(("h2 ", "h3 ", "h4 "))}
    missing -= {"Turn base 2", "Turn base 3", "Turn base 4", "No mode"}
    assert not missing, f"never ran: {sorted(missing)}"


# ----------------------------------------------------------------------------------
# a mode starts from a clean state, every time
# ----------------------------------------------------------------------------------


def test_a_repeated_request_restarts_the_mode_after_one_tick_of_no_mode() -> None:
    rig = Rig.attention(CONFIG)
    rig.world.add_person(30.0, depth=1.0)
    rig.request("social")
    rig.tick_confirmed()
    rig.tick(2)  # mid-move
    rig.request("social")
    rig.tick()
    assert rig.read("running") is None
    assert rig.node("No mode").feedback_message == "social restarts for request #2"
    assert rig.commands("cancel"), "the move under way is cancelled"
    rig.tick()
    assert rig.read("running").seq == 2
    assert rig.node("Begin social").status == Status.SUCCESS


def test_scanning_again_with_the_camera_gone_sends_nothing_from_its_old_map() -> None:
    rig = Rig.attention(CONFIG)
    panorama = Panorama(CONFIG.camera_spec())
    for yaw in (-25.0, 0.0, 25.0):
        panorama.add_blob(rad(yaw), rad(-8.0))
    rig.world.show(panorama)
    rig.request("scanning")
    rig.tick(100)
    assert rig.commands("send"), "scanning looked around while it could see"
    rig.request("disabled")
    rig.world.show(None)  # the camera stops publishing
    rig.tick(40)
    sent = len(rig.commands("send"))
    rig.request("scanning")
    rig.tick(100)  # five seconds
    assert len(rig.commands("send")) == sent
    assert rig.node("Select scan target").feedback_message == "waiting for the first camera frame"


def test_social_again_forgets_the_fixation() -> None:
    rig = Rig.attention(CONFIG)
    rig.world.add_person(20.0, depth=1.0, label="ada")
    rig.request("social")
    rig.tick(10)
    assert rig.read("social_state").fixation is not None
    rig.request("social")
    rig.tick(2)
    rig.tick_confirmed()  # a fresh state: ada is confirmed by a second message again
    state = rig.read("social_state")
    assert state.selections == 1  # chosen afresh once, not carried over
