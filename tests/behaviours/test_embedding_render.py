"""The attention tree as a child of a behaviour controller, and its rendering."""

from __future__ import annotations

import json
import math
import operator

import py_trees
import pytest
from py_trees.common import ComparisonExpression, ParallelPolicy, Status

from attention_bt.behaviours.inputs import SetMode
from attention_bt.blackboard import AttentionStatus
from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles
from trees import create_attention_tree
from trees.render import COLOURS, RESET, render, snapshot

from .rig import Rig, rad

# The fake base is the simulator's (NAOqi's ramp, 0.75 rad/s^2): the default
# configuration describes it, so realignment's counter-rotation follows the real base.
CONFIG = AttentionConfig()
NS = "/robot/attention"


def wait_for_status(state: str, value: int) -> py_trees.behaviour.Behaviour:
    return py_trees.behaviours.WaitForBlackboardVariableValue(
        name=f"Wait for {state}/{value}",
        check=ComparisonExpression(f"{NS}/status", AttentionStatus(state, value), operator.eq),
    )


def behaviour_controller(rig: Rig) -> py_trees.behaviour.Behaviour:
    """A visit script next to the attention tree, sharing the blackboard under NS."""
    script = py_trees.composites.Sequence(
        "Visit",
        memory=True,
        children=[
            SetMode("seeking", name="Look for a visitor", namespace=NS),
            wait_for_status("seeking", 2),
            SetMode("social", name="Engage", namespace=NS),
            wait_for_status("social", 2),
            py_trees.behaviours.Running(name="Talk"),
        ],
    )
    assert rig.robot.ports.modes is None
    attention = create_attention_tree(CONFIG, rig.robot.ports, namespace=NS)
    return py_trees.composites.Parallel(
        "Behaviour controller",
        policy=ParallelPolicy.SuccessOnAll(synchronise=False),
        children=[script, attention],
    )


def test_an_embedded_attention_tree_follows_the_mode_a_sibling_sets() -> None:
    rig = Rig(CONFIG, namespace=NS, with_modes=False)
    # where the search's first look goes: mutual gaze once the head gets there
    rig.world.add_person(-40.0, math.degrees(CONFIG.seek_pitch), 1.2, mutual_gaze=True)
    controller = behaviour_controller(rig)
    rig.tree = py_trees.trees.BehaviourTree(controller)
    rig.root = controller
    rig.tree.setup()  # no ports handed over: the factory bound them
    statuses: list[tuple[str, int] | None] = []
    for _ in range(300):
        rig.tick()
        if rig.status_pair() not in statuses:
            statuses.append(rig.status_pair())
    assert statuses == [("seeking", 1), ("seeking", 2), ("social", 2)]
    assert rig.node("Engage").status == Status.SUCCESS
    assert rig.node("Talk").status == Status.RUNNING
    assert rig.read("mode").state == "social"
    assert abs(rig.world.looking().yaw - rad(-40.0)) < rad(3.0)  # looking at the visitor
    storage = py_trees.blackboard.Blackboard.storage
    assert not [k for k in storage if k.startswith("/attention/")]
    assert f"{NS}/status" in storage


def test_an_embedded_tree_without_a_mode_waits_and_commands_nothing() -> None:
    rig = Rig(CONFIG, namespace=NS, with_modes=False)
    attention = create_attention_tree(CONFIG, rig.robot.ports, namespace=NS)
    rig.use_tree(attention)
    rig.tick(20)
    assert rig.log == []
    assert rig.node("No mode").feedback_message == "no mode requested yet"
    assert not [n for n in attention.iterate() if n.name == "ModeRequests2BB"]


# ----------------------------------------------------------------------------------
# rendering
# ----------------------------------------------------------------------------------


def social_scene() -> Rig:
    rig = Rig.attention(CONFIG)
    rig.world.add_person(15.0, depth=1.0, label="ada")
    rig.request("social")
    rig.tick(20)
    return rig


def test_the_snapshot_is_plain_json() -> None:
    rig = social_scene()
    assert rig.root is not None
    snap = snapshot(rig.root)
    text = json.dumps(snap)
    assert json.loads(text) == snap
    assert snap["mode"] == {"state": "social", "seq": 1, "location": None}
    assert snap["status"] == {"state": "social", "value": 2}
    assert snap["goal"]["yaw"] == pytest.approx(rad(15.0), abs=rad(1.5))  # parallax
    # the newest face message describes its image, taken a detection latency ago
    assert snap["input_ages"]["faces"] == pytest.approx(CONFIG.face_detection_latency_s)
    assert snap["input_ages"]["voice"] is None
    assert snap["tick"] == 20
    names = [node["name"] for node in snap["tree"]]
    assert names[0] == "Attention"
    assert "Report engagement" in names


def test_the_rendering_shows_statuses_feedback_mode_target_and_input_ages() -> None:
    rig = social_scene()
    assert rig.root is not None
    text = render(snapshot(rig.root))
    lines = text.splitlines()
    assert lines[0] == "mode: social (request #1)   status: social/2   tick: 20"
    assert lines[1].startswith("target: yaw +15 pitch +0 deg (staying with face 1 'ada'")
    # ada is chosen on her second face message, which arrives at 0.2 s: her 2 s
    # fixation ends at 2.2 s, 1.2 s after tick 20 (1.0 s)
    assert lines[2] == "state: fixating ada for 1.2 s more; 1 recent choice habituated"
    assert lines[3] == (
        f"inputs: faces {CONFIG.face_detection_latency_s:.1f} s ago, voice never, image never, "
        "joints 0.0 s ago, pose 0.0 s ago"
    )
    assert "--> Report engagement [✓] -- social/2: engaged with face 1 at 1.0 m" in text
    assert "--> Voice heard? [✕] -- no voice heard recently" in text
    assert "-^- Social? [*]" in text


def test_the_rendering_folds_subtrees_that_did_not_run() -> None:
    rig = social_scene()
    assert rig.root is not None
    text = render(snapshot(rig.root))
    for guard in ("Scanning?", "Seeking?", "Location?", "Disabled?"):
        assert f"-^- {guard} [-]" in text
    for hidden in ("Select scan target", "h1 look -40", "Plan aim", "Centre head"):
        assert hidden not in text
    assert len(text.splitlines()) < sum(1 for _ in rig.root.iterate())


def test_the_rendering_shows_a_location_request() -> None:
    rig = Rig.attention(CONFIG)
    rig.request("location", 2.0, -1.0, 1.2)
    rig.tick()
    assert rig.root is not None
    first = render(snapshot(rig.root)).splitlines()[0]
    assert first.startswith("mode: location (request #1) at (2.00, -1.00, 1.20) m")


def test_colour_codes_only_when_asked() -> None:
    rig = social_scene()
    assert rig.root is not None
    snap = snapshot(rig.root)
    plain = render(snap, colour=False)
    assert "\033[" not in plain
    coloured = render(snap, colour=True)
    assert COLOURS["SUCCESS"] in coloured and COLOURS["FAILURE"] in coloured
    assert RESET in coloured
    stripped = coloured
    for code in (*COLOURS.values(), RESET):
        stripped = stripped.replace(code, "")
    assert stripped == plain


def test_the_snapshot_reads_the_namespace_it_is_given() -> None:
    rig = Rig(CONFIG, namespace=NS, start=HeadAngles(CONFIG.neutral_yaw, CONFIG.neutral_pitch))
    rig.use_tree(create_attention_tree(CONFIG, rig.robot.ports, namespace=NS))
    rig.request("disabled")
    rig.tick()
    assert rig.root is not None
    assert snapshot(rig.root, namespace=NS)["status"] == {"state": "disabled", "value": 2}
    assert snapshot(rig.root)["status"] is None
