"""The simulated world without ROS: scenarios, projection into the image, gaze, sound."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from attention_bt.model.config import AttentionConfig
from attention_bt.model.geometry import HeadAngles, Pose2D, head_to_base, pixel_to_head, wrap_angle
from attention_bt.model.kinematics import aim_at_point
from attention_bt.sim.world import (
    FACE_SIZE_M,
    Person,
    Scenario,
    ScenarioError,
    Waypoint,
    World,
    ground_truth,
    load_scenario,
    observe,
    scenario_from_dict,
    sound_direction_deg,
    speaker,
    visible_faces,
)

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = REPO / "scenarios"
CAMERA = AttentionConfig().camera_spec("RealSenseCamera")
HOME = Pose2D(0.0, 0.0, 0.0)
LEVEL = HeadAngles(0.0, 0.0)


def person(x: float, y: float, **kw: Any) -> Person:
    return Person(id=str(kw.pop("id", "p")), path=(Waypoint(0.0, x, y),), **kw)


def aimed_head(x: float, y: float, z: float, pose: Pose2D = HOME) -> HeadAngles:
    sol = aim_at_point(x, y, z, pose)
    return HeadAngles(sol.yaw, sol.pitch)


# --- scenario files ------------------------------------------------------------------


@pytest.mark.parametrize(
    "name", ["one_person", "three_talking", "nobody", "behind", "seek_left", "crowd", "demo"]
)
def test_every_shipped_scenario_loads(name: str) -> None:
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    assert scenario.name == name
    assert scenario.source.endswith(f"{name}.yaml")


def test_shipped_scenarios_have_the_people_they_promise() -> None:
    assert len(load_scenario(SCENARIOS / "nobody.yaml").people) == 0
    assert len(load_scenario(SCENARIOS / "crowd.yaml").people) == 10
    three = load_scenario(SCENARIOS / "three_talking.yaml")
    bearings = sorted(
        round(math.degrees(math.atan2(p.path[0].y, p.path[0].x))) for p in three.people
    )
    assert bearings == [-30, 0, 30]
    behind = load_scenario(SCENARIOS / "behind.yaml").people[0]
    assert behind.path[0].x < 0 and not behind.speaks and behind.looking_at_robot(1.0)


def test_scenario_sets_robot_pose_head_and_seed() -> None:
    s = scenario_from_dict(
        {
            "seed": 42,
            "robot": {
                "x": 1.0,
                "y": -2.0,
                "theta_deg": 90,
                "head_yaw_deg": 10,
                "head_pitch_deg": 5,
            },
        },
        "mem.yaml",
    )
    assert s.seed == 42
    assert (s.initial_pose.x, s.initial_pose.y) == (1.0, -2.0)
    assert s.initial_pose.theta == pytest.approx(math.pi / 2)
    assert s.initial_head.yaw == pytest.approx(math.radians(10))
    assert s.initial_head.pitch == pytest.approx(math.radians(5))


@pytest.mark.parametrize(
    ("data", "field", "words"),
    [
        ({"people": [{"id": "a"}]}, "people[0].position", "missing"),
        ({"people": [{"position": [1, "x"]}]}, "people[0].position[1]", "number"),
        ({"people": [{"position": [1, 0], "speaks": [[3, 1]]}]}, "people[0].speaks[0]", "after"),
        ({"people": [{"position": [1, 0], "colour": "red"}]}, "people[0].colour", "unknown"),
        ({"people": [{"position": [1, 0], "leave": 0}]}, "people[0].leave", "after"),
        ({"people": [{"position": [1, 0], "face_height": 9}]}, "people[0].face_height", "2.5"),
        (
            {"people": [{"path": [{"t": 2, "x": 0, "y": 0}, {"t": 1, "x": 0, "y": 0}]}]},
            "people[0].path[1].t",
            "increase",
        ),
        (
            {"people": [{"position": [1, 0]}, {"id": "1", "position": [2, 0]}]},
            "people[1].id",
            "twice",
        ),
        ({"seed": -1}, "seed", "whole number"),
        ({"repeat": 0}, "repeat", "> 0"),
        ({"robot": {"theta": 3}}, "robot.theta", "unknown"),
        ({"people": "everyone"}, "people", "list"),
        ([1, 2], "", "mapping"),
    ],
)
def test_malformed_scenario_names_the_field(data: object, field: str, words: str) -> None:
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict(data, "bad.yaml")
    assert err.value.field == field
    assert words in err.value.reason
    assert "bad.yaml" in str(err.value) and field in str(err.value)


def test_missing_and_unparsable_files_name_the_file(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="cannot read") as err:
        load_scenario(tmp_path / "absent.yaml")
    assert "absent.yaml" in str(err.value)
    broken = tmp_path / "broken.yaml"
    broken.write_text("people: [\n  - {id: 1\n", encoding="utf-8")
    with pytest.raises(ScenarioError, match="not valid YAML"):
        load_scenario(broken)


def test_an_empty_file_is_an_empty_room(tmp_path: Path) -> None:
    empty = tmp_path / "empty.yaml"
    empty.write_text("", encoding="utf-8")
    s = load_scenario(empty)
    assert s.people == () and s.name == "empty"


# --- scripted people -------------------------------------------------------------------


def test_people_appear_leave_and_move_along_their_path() -> None:
    p = Person(
        id="w",
        path=(Waypoint(2.0, 1.0, 0.0), Waypoint(6.0, 1.0, 4.0)),
        appear=1.0,
        leave=8.0,
        speaks=((3.0, 4.0),),
        looking=((5.0, 9.0),),
    )
    assert not p.present(0.5) and p.present(1.0) and not p.present(8.0)
    assert p.position(0.0) == (1.0, 0.0)
    assert p.position(4.0) == pytest.approx((1.0, 2.0))
    assert p.position(10.0) == (1.0, 4.0)
    assert [p.speaking(t) for t in (2.9, 3.0, 3.9, 4.0)] == [False, True, True, False]
    assert not p.looking_at_robot(4.0) and p.looking_at_robot(5.0)
    assert not p.looking_at_robot(8.5)  # gone
    scenario = Scenario("s", (p,))
    assert [len(observe(scenario.people, t, LEVEL, HOME, CAMERA)) for t in (0.5, 2.0, 9.0)] == [
        0,
        1,
        0,
    ]


def test_repeat_folds_time_into_the_period() -> None:
    s = scenario_from_dict(
        {"repeat": 10, "people": [{"position": [1, 0], "speaks": [[1, 2]]}]}, "m"
    )
    assert s.scenario_time(21.5) == pytest.approx(1.5)
    world = World(s, CAMERA, sound_noise_deg=0.0)
    assert speaker(world.observe(21.5, LEVEL, HOME)) is not None
    assert speaker(world.observe(23.0, LEVEL, HOME)) is None


# --- projection ------------------------------------------------------------------------


def test_person_straight_ahead_projects_to_the_image_centre_when_aimed_at() -> None:
    p = person(1.5, 0.0, face_height=1.6)
    head = aimed_head(1.5, 0.0, 1.6)
    assert head.yaw == pytest.approx(0.0)
    (view,) = observe([p], 0.0, head, HOME, CAMERA)
    assert view.visible
    assert view.x_px == pytest.approx(CAMERA.width / 2, abs=0.5)
    assert view.y_px == pytest.approx(CAMERA.height / 2, abs=0.5)


def test_a_face_at_yaw_zero_is_centred_horizontally_and_depth_is_its_distance() -> None:
    (view,) = observe([person(2.0, 0.0)], 0.0, HeadAngles(0.0, -0.2), HOME, CAMERA)
    assert view.x_px == pytest.approx(CAMERA.width / 2)
    cam_x = -0.038 + math.cos(-0.2) * 0.086 + math.sin(-0.2) * 0.1628
    cam_z = 0.9899 - math.sin(-0.2) * 0.086 + math.cos(-0.2) * 0.1628
    assert view.distance == pytest.approx(math.hypot(2.0 - cam_x, 1.6 - cam_z), abs=1e-9)
    expected_width = 2 * math.atan2(FACE_SIZE_M / 2, view.distance) / CAMERA.hfov * CAMERA.width
    assert view.width_px == pytest.approx(expected_width)


@pytest.mark.parametrize("bearing_deg", [-30.0, -12.0, 0.0, 15.0, 30.0])
def test_pixel_to_head_of_the_face_recovers_the_persons_bearing(bearing_deg: float) -> None:
    d = 2.0
    b = math.radians(bearing_deg)
    head = HeadAngles(0.0, -0.2)
    (view,) = observe([person(d * math.cos(b), d * math.sin(b))], 0.0, head, HOME, CAMERA)
    dyaw, dpitch = pixel_to_head(view.x_px, view.y_px, CAMERA)
    absolute = head_to_base(dyaw, dpitch, head)
    assert math.degrees(absolute.yaw) == pytest.approx(bearing_deg, abs=1.0)
    assert abs(math.degrees(wrap_angle(absolute.yaw - view.base_bearing))) < 1.0


def test_the_controllers_inverse_is_exact_for_the_camera_relative_angles() -> None:
    head = HeadAngles(0.3, 0.1)
    pose = Pose2D(0.5, -0.4, 0.7)
    views = observe([person(2.0, 1.5), person(1.8, 0.2, id="q")], 0.0, head, pose, CAMERA)
    for v in views:
        dyaw, dpitch = pixel_to_head(v.x_px, v.y_px, CAMERA)
        assert (dyaw, dpitch) == pytest.approx((v.dyaw, v.dpitch), abs=1e-12)


def test_a_person_to_the_left_projects_left_of_centre_and_right_to_the_right() -> None:
    left, right = observe(
        [person(2.0, 0.6, id="l"), person(2.0, -0.6, id="r")], 0.0, LEVEL, HOME, CAMERA
    )
    assert left.x_px < CAMERA.width / 2 < right.x_px
    assert left.dyaw > 0 > right.dyaw


def test_turning_the_head_toward_a_person_moves_their_face_to_the_centre() -> None:
    p = person(1.5, 0.8)
    before = observe([p], 0.0, LEVEL, HOME, CAMERA)[0]
    after = observe([p], 0.0, HeadAngles(before.base_bearing, 0.0), HOME, CAMERA)[0]
    assert abs(after.x_px - CAMERA.width / 2) < abs(before.x_px - CAMERA.width / 2)
    assert after.x_px == pytest.approx(CAMERA.width / 2, abs=2.0)


def test_the_base_pose_counts_as_much_as_the_head() -> None:
    p = person(0.0, 2.0)  # to the robot's left at the start
    seen_by_head = observe([p], 0.0, HeadAngles(math.pi / 2, 0.0), HOME, CAMERA)[0]
    seen_by_base = observe([p], 0.0, LEVEL, Pose2D(0.0, 0.0, math.pi / 2), CAMERA)[0]
    assert seen_by_head.visible and seen_by_base.visible
    assert seen_by_base.x_px == pytest.approx(CAMERA.width / 2, abs=1.0)


def test_faces_behind_outside_the_image_or_too_far_are_not_detected() -> None:
    people = [
        person(-1.5, 0.0, id="behind"),
        person(0.5, 2.0, id="side"),
        person(7.0, 0.0, id="far"),
        person(5.0, 0.0, id="near-enough"),
    ]
    views = observe(people, 0.0, LEVEL, HOME, CAMERA)
    assert {v.person.id for v in visible_faces(views)} == {"near-enough"}
    assert [v.person.id for v in views] == ["behind", "side", "far", "near-enough"]


def test_visible_faces_come_nearest_first() -> None:
    views = observe([person(3.0, 0.2, id="b"), person(1.5, -0.1, id="a")], 0.0, LEVEL, HOME, CAMERA)
    assert [v.person.id for v in visible_faces(views)] == ["a", "b"]


# --- mutual gaze -------------------------------------------------------------------------


def test_mutual_gaze_only_when_looking_near_the_centre_and_close() -> None:
    x, y, z = 1.5, 0.0, 1.6
    centred = aimed_head(x, y, z)
    looker = person(x, y, face_height=z, looking=((0.0, math.inf),))
    away = person(x, y, face_height=z, looking=())
    assert observe([looker], 0.0, centred, HOME, CAMERA)[0].mutual_gaze
    assert not observe([away], 0.0, centred, HOME, CAMERA)[0].mutual_gaze
    off_centre = HeadAngles(centred.yaw + math.radians(15.0), centred.pitch)
    off = observe([looker], 0.0, off_centre, HOME, CAMERA)[0]
    assert off.visible and not off.mutual_gaze
    far = person(3.5, 0.0, face_height=z)
    assert not observe([far], 0.0, aimed_head(3.5, 0.0, z), HOME, CAMERA)[0].mutual_gaze
    assert observe([person(2.8, 0.0)], 0.0, aimed_head(2.8, 0.0, 1.6), HOME, CAMERA)[0].mutual_gaze


# --- sound -------------------------------------------------------------------------------


def test_sound_comes_from_the_speaker_relative_to_the_head() -> None:
    talker = person(1.0, 1.0, speaks=((0.0, 10.0),), id="t")
    quiet = person(1.0, -1.0, id="q")
    head = HeadAngles(math.radians(20.0), 0.0)
    views = observe([talker, quiet], 1.0, head, HOME, CAMERA)
    direction = sound_direction_deg(views, head)
    assert direction is not None
    bearing = math.degrees(math.atan2(1.0, 1.0 + 0.038))
    assert direction == pytest.approx(bearing - 20.0, abs=1e-6)


def test_sound_is_none_in_silence() -> None:
    views = observe([person(1.0, 0.0, speaks=((5.0, 6.0),))], 1.0, LEVEL, HOME, CAMERA)
    assert sound_direction_deg(views, LEVEL, np.random.default_rng(0), 10.0) is None
    assert sound_direction_deg([], LEVEL) is None


def test_sound_noise_is_seeded_and_about_the_asked_size() -> None:
    s = Scenario("s", (person(2.0, 0.0, speaks=((0.0, math.inf),)),), seed=5)

    def directions(seed: int | None) -> list[float]:
        world = World(s, CAMERA, seed=seed, sound_noise_deg=10.0)
        views = world.observe(1.0, LEVEL, HOME)
        out = [world.sound(views, LEVEL) for _ in range(400)]
        return [d for d in out if d is not None]

    a, b, c = directions(None), directions(None), directions(6)
    assert a == b and a != c
    assert np.mean(a) == pytest.approx(0.0, abs=2.0)
    assert np.std(a) == pytest.approx(10.0, rel=0.15)


def test_the_nearest_speaker_is_heard_when_two_speak() -> None:
    both = ((0.0, 10.0),)
    views = observe(
        [person(3.0, 0.0, speaks=both, id="far"), person(1.0, 0.5, speaks=both, id="near")],
        1.0,
        LEVEL,
        HOME,
        CAMERA,
    )
    who = speaker(views)
    assert who is not None and who.person.id == "near"


# --- ground truth ------------------------------------------------------------------------


def test_ground_truth_record_is_json_ready_and_complete() -> None:
    import json

    p = person(1.5, 0.0, speaks=((0.0, 5.0),), id="1")
    head = HeadAngles(0.1, -0.2)
    pose = Pose2D(0.0, 0.0, 0.5)
    views = observe([p], 1.0, head, pose, CAMERA)
    record = ground_truth(1.0, 1.0, head, pose, views, {"velocity_violations": 0})
    text = json.dumps(record)
    back = json.loads(text)
    assert back["base"]["theta_deg"] == pytest.approx(math.degrees(0.5), abs=1e-3)
    assert back["camera"]["world_yaw_deg"] == pytest.approx(math.degrees(0.6), abs=1e-3)
    assert back["speaking"] == ["1"] and back["heard"] == "1"
    assert back["people"][0]["id"] == "1"
    assert back["velocity_violations"] == 0
